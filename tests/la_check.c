/* la_check.c - reference linear algebra for the tests (see la_check.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "la_check.h"

int la_shape_ok(int m, int n)
{
    int lo = m < n ? m : n, hi = m < n ? n : m;
    return lo >= 1 && lo <= SBIK_SVD_MAX_COLS && hi <= SBIK_SVD_MAX_ROWS;
}

void la_gaussian(test_rng *rng, int m, int n, double *A)
{
    for (int i = 0; i < m * n; i++) A[i] = test_rng_normal(rng);
}

void la_orthogonal(test_rng *rng, int n, double *Q)
{
    double v[LA_MAX];
    for (int i = 0; i < n * n; i++) Q[i] = 0.0;
    for (int i = 0; i < n; i++) Q[i * n + i] = 1.0;
    /* Up to 16 reflections: enough to mix every column the tests use (at
     * most SBIK_SVD_MAX_COLS of them), cheap under valgrind at n = 96. */
    int count = n < 16 ? n : 16;
    for (int h = 0; h < count; h++) {
        double vv = 0.0;
        for (int i = 0; i < n; i++) {
            v[i] = test_rng_normal(rng);
            vv += v[i] * v[i];
        }
        if (!(vv > 0.0)) continue;
        double f = 2.0 / vv;
        /* Q <- Q (I - 2 v v^T / v^T v) */
        for (int i = 0; i < n; i++) {
            double qv = 0.0;
            for (int k = 0; k < n; k++) qv += Q[i * n + k] * v[k];
            qv *= f;
            for (int k = 0; k < n; k++) Q[i * n + k] -= qv * v[k];
        }
    }
}

void la_compose(int m, int n, int k, const double *Q1, const double *s, const double *Q2, double *A)
{
    for (int i = 0; i < m; i++) {
        for (int j = 0; j < n; j++) {
            double acc = 0.0;
            for (int t = 0; t < k; t++) acc += Q1[i * m + t] * s[t] * Q2[j * n + t];
            A[i * n + j] = acc;
        }
    }
}

void la_mul(int m, int n, int p, const double *A, const double *B, double *C)
{
    for (int i = 0; i < m; i++) {
        for (int j = 0; j < p; j++) {
            double acc = 0.0;
            for (int k = 0; k < n; k++) acc += A[i * n + k] * B[k * p + j];
            C[i * p + j] = acc;
        }
    }
}

void la_round(int count, const double *a, sbik_real *out)
{
    for (int i = 0; i < count; i++) out[i] = (sbik_real)a[i];
}

void la_widen(int count, const sbik_real *a, double *out)
{
    for (int i = 0; i < count; i++) out[i] = (double)a[i];
}

double la_frob(int count, const double *a)
{
    double acc = 0.0;
    for (int i = 0; i < count; i++) acc += a[i] * a[i];
    return sqrt(acc);
}

double la_frob_real(int count, const sbik_real *a)
{
    double acc = 0.0;
    for (int i = 0; i < count; i++) acc += (double)a[i] * (double)a[i];
    return sqrt(acc);
}

double la_frob_diff(int count, const double *a, const double *b)
{
    double acc = 0.0;
    for (int i = 0; i < count; i++) acc += (a[i] - b[i]) * (a[i] - b[i]);
    return sqrt(acc);
}

double la_orth_err(int rows, int cols, const sbik_real *Q)
{
    double worst = 0.0;
    for (int i = 0; i < cols; i++) {
        for (int j = 0; j < cols; j++) {
            double acc = 0.0;
            for (int k = 0; k < rows; k++) acc += (double)Q[k * cols + i] * (double)Q[k * cols + j];
            double e = fabs(acc - (i == j ? 1.0 : 0.0));
            if (!(e <= worst)) worst = e; /* NaN propagates */
        }
    }
    return worst;
}

double la_recon_err(int m, int n, const sbik_real *A, const sbik_real *U, const sbik_real *s,
                    const sbik_real *V)
{
    int r = m < n ? m : n;
    double acc = 0.0;
    for (int i = 0; i < m; i++) {
        for (int j = 0; j < n; j++) {
            double x = 0.0;
            for (int k = 0; k < r; k++)
                x += (double)U[i * r + k] * (double)s[k] * (double)V[j * r + k];
            double d = x - (double)A[i * n + j];
            acc += d * d;
        }
    }
    return sqrt(acc);
}

double la_asym(int n, const double *X)
{
    double acc = 0.0;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            double d = X[i * n + j] - X[j * n + i];
            acc += d * d;
        }
    }
    return sqrt(acc);
}

double la_gain(double eps, double lambda_max, double tol, double s)
{
    if (s <= tol) return 0.0;
    if (s >= eps) return 1.0 / s;
    double l2 = (1.0 - (s / eps) * (s / eps)) * lambda_max * lambda_max;
    return s / (s * s + l2);
}

void *la_guard_alloc(la_guarded *g, size_t size)
{
    g->raw = malloc(GUARDED_SIZE(size));
    g->size = size;
    assert_non_null(g->raw);
    return guard_init(g->raw, size);
}

void la_guard_check_at(const la_guarded *g, const char *file, int line)
{
    guard_check_at(g->raw, g->size, file, line);
}

void la_guard_free(la_guarded *g)
{
    free(g->raw);
    g->raw = NULL;
}
