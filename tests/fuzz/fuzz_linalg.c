/*
 * fuzz_linalg.c - sbik_svd, sbik_pinv, sbik_nullspace and the damping law
 * on any matrix the bytes spell (any bit pattern: NaN, Inf, denormals,
 * 1e308, sizes out of the caps). Promises checked: a refusal writes no
 * output; an accepted SVD has finite singular values in descending order,
 * orthonormal factors and reconstructs A to a small multiple of eps ||A||
 * (checked in a wider type); an accepted pseudoinverse and projector are
 * finite, the projector's entries within [-1, 1] up to rounding.
 */
#include <float.h>
#include "fuzz_check.h"

#ifdef SBIK_USE_FLOAT
typedef double wide;
#else
typedef long double wide;
#endif

#define R SBIK_SVD_MAX_ROWS
#define C SBIK_SVD_MAX_COLS

static sbik_real A[R * C], U[R * C + 8], V[C * C + 8], s[C + 8], P[R * C + 8], N[R * R + 8];
static sbik_svd_work work;

static void check_svd(int m, int n, sbik_status st)
{
    int r = m < n ? m : n;
    if (SBIK_FAILED(st)) {
        FUZZ_CHECK(test_untouched(s, sizeof s) && test_untouched(U, sizeof U) &&
                   test_untouched(V, sizeof V));
        return;
    }
    FUZZ_CHECK(test_untouched(s + r, sizeof s - sizeof *s * (size_t)r));
    FUZZ_CHECK(test_untouched(U + m * r, sizeof U - sizeof *U * (size_t)(m * r)));
    FUZZ_CHECK(test_untouched(V + n * r, sizeof V - sizeof *V * (size_t)(n * r)));
    for (int i = 0; i < r; i++) {
        FUZZ_CHECK(isfinite(s[i]) && s[i] >= 0);
        if (i > 0) FUZZ_CHECK(s[i] <= s[i - 1]);
    }
    if (st == SBIK_WARN_NOT_CONVERGED) return;
    const wide eps = (wide)SBIK_REAL_EPSILON;
    const int big = m > n ? m : n;
    for (int a = 0; a < r; a++) {
        for (int b = 0; b < r; b++) {
            wide uu = 0, vv = 0;
            for (int i = 0; i < m; i++) uu += (wide)U[i * r + a] * U[i * r + b];
            for (int i = 0; i < n; i++) vv += (wide)V[i * r + a] * V[i * r + b];
            wide one = a == b ? 1 : 0;
            FUZZ_CHECK(fabsl((long double)(uu - one)) <= (long double)(64 * big * eps));
            FUZZ_CHECK(fabsl((long double)(vv - one)) <= (long double)(64 * big * eps));
        }
    }
    wide norm2 = 0, err2 = 0;
    for (int i = 0; i < m; i++) {
        for (int j = 0; j < n; j++) {
            wide x = 0;
            for (int k = 0; k < r; k++) x += (wide)U[i * r + k] * s[k] * V[j * r + k];
            wide a = A[i * n + j];
            norm2 += a * a;
            err2 += (x - a) * (x - a);
        }
    }
    /* denormal entries carry absolute rounding of the smallest denormal */
    wide tiny = (wide)(sizeof(sbik_real) == sizeof(float) ? 1.4e-45 : 4.9e-324);
    wide allowed = 128 * big * eps * sqrtl((long double)norm2) + 16 * big * tiny;
    FUZZ_CHECK(sqrtl((long double)err2) <= (long double)allowed);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    int m = fuzz_byte(&in) % 9, n = fuzz_byte(&in) % 9; /* 0 and 8 too: sizes refused or at caps */
    if (fuzz_byte(&in) == 255) m = R + 1;
    for (int i = 0; i < R * C; i++) A[i] = 0;
    int count = m * n <= R * C ? m * n : 0;
    for (int i = 0; i < count; i++) A[i] = fuzz_real(&in);
    sbik_damping d = {fuzz_real(&in), fuzz_real(&in), fuzz_real(&in)};
    if (fuzz_byte(&in) & 1) d.tol = d.eps * (fuzz_byte(&in) / (sbik_real)255);

    test_poison(U, sizeof U);
    test_poison(V, sizeof V);
    test_poison(s, sizeof s);
    int sweeps = -1;
    sbik_status st = sbik_svd(m, n, A, 0, U, s, V, &sweeps, &work);
    check_svd(m, n, st);

    test_poison(P, sizeof P);
    sbik_pinv_info info;
    st = sbik_pinv(m, n, A, &d, P, &info, &work);
    if (SBIK_FAILED(st)) {
        FUZZ_CHECK(test_untouched(P, sizeof P));
    } else {
        FUZZ_CHECK(test_all_finite(m * n, P));
        FUZZ_CHECK(test_untouched(P + m * n, sizeof P - sizeof *P * (size_t)(m * n)));
        FUZZ_CHECK(isfinite(info.min_singular) && info.min_singular >= 0);
    }
    test_poison(N, sizeof N);
    st = sbik_nullspace(m, n, A, &d, N, &info, &work);
    if (SBIK_FAILED(st)) {
        FUZZ_CHECK(test_untouched(N, sizeof N));
    } else {
        FUZZ_CHECK(test_all_finite(n * n, N));
        for (int i = 0; i < n * n; i++) {
            FUZZ_CHECK(fabs((double)N[i]) <= 1 + 1e3 * (double)SBIK_REAL_EPSILON * (double)n);
        }
    }
    if (sbik_damping_check(&d) == SBIK_OK) {
        sbik_real x = fuzz_real(&in);
        if (x >= 0 && isfinite(x)) {
            sbik_real g = sbik_damping_gain(&d, x);
            FUZZ_CHECK(g >= 0);
            /* g <= 1/s, finite wherever 1/s is */
            if (isfinite(1 / x))
                FUZZ_CHECK(isfinite(g) && g <= 1 / x * (1 + 4 * SBIK_REAL_EPSILON));
        }
    }
    return 0;
}
