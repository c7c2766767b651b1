/*
 * rowspace.c - the row space of a wide matrix W (rows x n, rows <= n) by
 * Householder LQ with row pivoting, P W = L Q (rowspace_internal.h): the
 * first step of the fold of a multi-row task (reference §4), which then
 * needs the SVD of the small L only, or none at all. The fold needs W's
 * right singular vectors and values only, which P does not change, so P
 * is not kept.
 *
 * Householder reflections are backward stable row by row: the computed L
 * and Q are the exact factors of W + E, each row of E of the order of
 * (rows + n) eps times that row of W, Q's rows orthonormal to the same
 * order, whatever W's rank or conditioning (no loss of orthogonality as in
 * Gram-Schmidt, no re-orthogonalisation). That is the accuracy of the
 * Jacobi SVD of W itself, so L's singular values are W's to the SVD's own
 * accuracy. Pivoting (the row with the longest tail first) puts rows that
 * are within that rounding of the span of the others last, where they are
 * recognised and taken as zero: the numerical rank.
 */
#include <string.h>
#include "rowspace_internal.h"
#include "real_math.h"
#include "vec.h"

/* The helpers of the LQ, inlined into each of its two instances (see
 * sbik_lq) so that their loops see the instance's sizes. */
#if defined(__GNUC__)
#define LQ_INLINE inline __attribute__((always_inline))
#else
#define LQ_INLINE inline
#endif

/* x (len) -= c v */
static LQ_INLINE void sub_scaled(int len, sbik_real c, const sbik_real *v, sbik_real *x)
{
    for (int k = 0; k < len; k++) x[k] -= c * v[k];
}

static LQ_INLINE void swap_rows(int n, sbik_real *a, sbik_real *b)
{
    for (int k = 0; k < n; k++) {
        sbik_real t = a[k];
        a[k] = b[k];
        b[k] = t;
    }
}

/* Whether x (len) is exactly zero. */
static LQ_INLINE int all_zero(int len, const sbik_real *x)
{
    for (int k = 0; k < len; k++) {
        if (x[k] != 0) return 0;
    }
    return 1;
}

/* ||x||^2 of the len entries of x; -1 when x is not zero but its square
 * left the safe band. */
static LQ_INLINE sbik_real tail_square(int len, const sbik_real *x)
{
    sbik_real x2 = sbik_vdot(len, x, x);
    return sbik_square_is_safe(x2) || all_zero(len, x) ? x2 : -1;
}

/*
 * Reflector i of the LQ: the tail x of row i (coordinates i..n-1 of H, x2
 * = ||x||^2 > 0 in the safe band) becomes v with (I - tau v v^T) x =
 * beta e_1, beta = -sign(x_0) ||x|| (the sign that avoids cancellation in
 * v_0 = x_0 - beta), and is applied to the tails of the rows below, whose
 * squares in tail2 lose their first entry's: tail2[j] - L_ji^2, measured
 * again where that cancels (below a quarter of what it was) or leaves the
 * safe band. Returns 0 when a tail's square does.
 */
static LQ_INLINE int reflect_row(int rows, int n, int i, sbik_real *H, sbik_real *tail2,
                                 sbik_real *tau, sbik_real *beta)
{
    sbik_real *v = H + i * n + i;
    int len = n - i;
    sbik_real norm = sbik_sqrt(tail2[i]);
    *beta = v[0] < 0 ? norm : -norm;
    v[0] -= *beta;                       /* |v_0| = |x_0| + ||x|| */
    *tau = 1 / (norm * sbik_fabs(v[0])); /* 2 / (v . v) */
    for (int j = i + 1; j < rows; j++) {
        sbik_real *h = H + j * n + i;
        sub_scaled(len, *tau * sbik_vdot(len, h, v), v, h);
        sbik_real left = tail2[j] - h[0] * h[0];
        if (!(left >= SBIK_R(0.25) * tail2[j]) || !sbik_square_is_safe(left)) {
            left = tail_square(len - 1, h + 1);
            if (left < 0) return 0;
        }
        tail2[j] = left;
    }
    return 1;
}

/* Step i's pivot: the row j >= i whose tail (squares in tail2) is longest
 * among those above their noise floor2[j]; -1 when none is (every tail
 * left is rounding). */
static LQ_INLINE int pick_pivot(int rows, int i, const sbik_real *floor2, const sbik_real *tail2)
{
    int p = -1;
    for (int j = i; j < rows; j++) {
        if (tail2[j] > floor2[j] && (p < 0 || tail2[j] > tail2[p])) p = j;
    }
    return p;
}

/* Q's first k rows: e_a reflected by H_(k-1) ... H_0 (W H_0 ... = [L 0],
 * so W = L Q). H_i touches coordinates i.. only, where e_a (a < i) is
 * still zero, so it reflects rows a >= i only, and row i is still e_i
 * when H_i meets it: e_i - tau v_0 v. */
static LQ_INLINE void form_q(int k, int n, const sbik_real *H, const sbik_real *tau, sbik_real *Q)
{
    for (int i = k - 1; i >= 0; i--) {
        const sbik_real *v = H + i * n + i;
        sbik_real *qi = Q + i * n;
        sbik_real c = tau[i] * v[0];
        for (int m = 0; m < i; m++) qi[m] = 0;
        for (int m = 0; m < n - i; m++) qi[i + m] = -c * v[m];
        qi[i] += 1;
        for (int a = i + 1; a < k; a++) {
            sbik_real *q = Q + a * n + i;
            sub_scaled(n - i, tau[i] * sbik_vdot(n - i, q, v), v, q);
        }
    }
}

static LQ_INLINE int lq_of(int rows, int n, const sbik_real *W, sbik_real *H, sbik_real *Q,
                           sbik_real *Lt, sbik_real *noise2)
{
    sbik_real tau[SBIK_MAX_TASK_ROWS], beta[SBIK_MAX_TASK_ROWS];
    sbik_real floor2[SBIK_MAX_TASK_ROWS], tail2[SBIK_MAX_TASK_ROWS];
    if (rows < 1 || rows > n || rows > SBIK_MAX_TASK_ROWS) return -1;
    /* Rows whose squares are in the safe band bound every product below
     * (a tail times a reflector is at most twice a row's square); a row
     * is rounding once its tail is within the LQ's own rounding of it. */
    sbik_real c = 4 * (sbik_real)(rows + n) * SBIK_REAL_EPSILON;
    for (int j = 0; j < rows; j++) {
        tail2[j] = tail_square(n, W + j * n);
        if (tail2[j] < 0) return -1;
        floor2[j] = c * c * tail2[j];
    }
    memcpy(H, W, (size_t)(rows * n) * sizeof *W);
    int k = 0;
    for (; k < rows; k++) {
        int p = pick_pivot(rows, k, floor2, tail2);
        if (p < 0) break;
        if (p != k) {
            swap_rows(n, H + p * n, H + k * n);
            sbik_real f = floor2[p], t = tail2[p];
            floor2[p] = floor2[k];
            tail2[p] = tail2[k];
            floor2[k] = f;
            tail2[k] = t;
        }
        if (!reflect_row(rows, n, k, H, tail2, &tau[k], &beta[k])) return -1;
    }
    *noise2 = 0;
    for (int j = k; j < rows; j++) *noise2 += tail2[j];
    form_q(k, n, H, tau, Q);
    /* L's column i < k: beta_i on the diagonal, below it what reflector i
     * left at coordinate i of the rows below; the columns from k on (the
     * rounding tails) are zero. */
    for (int i = 0; i < rows * rows; i++) Lt[i] = 0;
    for (int i = 0; i < k; i++) {
        Lt[i * rows + i] = beta[i];
        for (int j = i + 1; j < rows; j++) Lt[i * rows + j] = H[j * n + i];
    }
    return k;
}

/* One definition, two instances: a 3-row task (position, orientation) on
 * 7 joints, the fold of every 7-DOF arm's period, with its sizes known to
 * the compiler, and every other size. */
#if defined(__GNUC__) && !defined(__clang__)
/* peel-loops: GCC's -O2 unrolls a loop of constant count only where that
 * does not grow the code; the 3-row LQ's loops (3 reflections, tails 7, 6
 * and 5 long) would stay loops with their counters and tests */
#define LQ_UNROLLED __attribute__((noinline, optimize("peel-loops")))
#elif defined(__GNUC__)
#define LQ_UNROLLED __attribute__((noinline))
#else
#define LQ_UNROLLED
#endif
static LQ_UNROLLED int lq_3x7(const sbik_real *W, sbik_real *H, sbik_real *Q, sbik_real *Lt,
                              sbik_real *noise2)
{
    return lq_of(3, 7, W, H, Q, Lt, noise2);
}

int sbik_lq(int rows, int n, const sbik_real *W, sbik_real *H, sbik_real *Q, sbik_real *Lt,
            sbik_real *noise2)
{
    if (rows == 3 && n == 7) return lq_3x7(W, H, Q, Lt, noise2);
    return lq_of(rows, n, W, H, Q, Lt, noise2);
}

/*
 * X = (L^T)^-1 (k x k, row-major, upper triangular: the inverse of L
 * transposed, of the same norms) by back substitution, column by column;
 * returns ||X||_F^2 and the longest column into *c, and ||L||_F^2 into
 * *l2. 0, X undefined, at a zero pivot.
 */
static LQ_INLINE sbik_real inverse_of(int k, int ld, const sbik_real *Lt, sbik_real *X, int *c,
                                      sbik_real *l2)
{
    sbik_real inv2 = 0, longest = 0;
    *l2 = 0;
    *c = 0;
    for (int j = 0; j < k; j++) {
        if (Lt[j * ld + j] == 0) return 0;
        for (int i = 0; i <= j; i++) *l2 += Lt[i * ld + j] * Lt[i * ld + j];
    }
    for (int j = 0; j < k; j++) {
        sbik_real col2 = 0;
        for (int i = j + 1; i < k; i++) X[i * k + j] = 0;
        for (int i = j; i >= 0; i--) {
            sbik_real acc = i == j ? 1 : 0;
            for (int m = i + 1; m <= j; m++) acc -= Lt[i * ld + m] * X[m * k + j];
            X[i * k + j] = acc / Lt[i * ld + i];
            col2 += X[i * k + j] * X[i * k + j];
        }
        inv2 += col2;
        if (col2 > longest) {
            longest = col2;
            *c = j;
        }
    }
    return inv2;
}

/*
 * A lower estimate of ||X||_2 for X (k x k, row-major, upper triangular,
 * its squares finite) from its longest column c: ||X X^T z|| / ||X^T z||
 * with z = X e_c / ||X e_c||, one step of the power iteration on X X^T.
 * It is ||X u|| for a unit u, so never above ||X||_2, and close to it
 * unless X's two largest singular values are close. The vectors are
 * normalised so that no square overflows.
 */
static LQ_INLINE sbik_real norm2_estimate(int k, const sbik_real *X, int c)
{
    sbik_real z[SBIK_MAX_TASK_ROWS], w[SBIK_MAX_TASK_ROWS], z2 = 0, w2 = 0, v2 = 0;
    for (int i = 0; i < k; i++) {
        z[i] = X[i * k + c];
        z2 += z[i] * z[i];
    }
    sbik_real zs = 1 / sbik_sqrt(z2);
    for (int j = 0; j < k; j++) { /* w = X^T z */
        sbik_real acc = 0;
        for (int i = 0; i <= j; i++) acc += X[i * k + j] * (z[i] * zs);
        w[j] = acc;
        w2 += acc * acc;
    }
    sbik_real ws = 1 / sbik_sqrt(w2);
    for (int i = 0; i < k; i++) { /* X w */
        sbik_real acc = 0;
        for (int j = i; j < k; j++) acc += X[i * k + j] * (w[j] * ws);
        v2 += acc * acc;
    }
    return sbik_sqrt(v2);
}

/*
 * ||L^-1||_F >= ||L^-1||_2 = 1 / s_min, so 1 / ||L^-1||_F <= s_min, and
 * since ||L^-1||_F <= sqrt(k) ||L^-1||_2 it is within sqrt(k) of it.
 * Above (want_high): s_min = 1 / ||L^-1||_2 <= 1 / e for the estimate e
 * of norm2_estimate, usually within a few per cent. Rounding: the computed
 * X is within about k eps cond(L) of the exact one (a triangular inverse,
 * Higham, "Accuracy and Stability of Numerical Algorithms", ch. 8), and
 * L's singular values (and the Jacobi's values of L) within about (k + n)
 * eps ||W|| = (k + n) eps cond(L) s_min of W's; delta = 4 (k + n) eps
 * cond(L), with cond(L) <= ||L||_F ||L^-1||_F, covers both, on either side.
 */
static LQ_INLINE void interval_of(int k, int ld, int n, const sbik_real *Lt, int want_high,
                                  sbik_real *low, sbik_real *high)
{
    sbik_real X[SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS], l2;
    int c;
    *low = 0;
    *high = SBIK_REAL_MAX; /* true of any matrix: no bound claimed */
    sbik_real inv2 = inverse_of(k, ld, Lt, X, &c, &l2);
    if (!(inv2 > 0 && inv2 <= SBIK_REAL_MAX && l2 <= SBIK_REAL_MAX)) return;
    sbik_real inv = sbik_sqrt(inv2);
    sbik_real delta = 4 * (sbik_real)(k + n) * SBIK_REAL_EPSILON * (sbik_sqrt(l2) * inv);
    if (!(delta <= SBIK_R(0.25))) return;
    *low = (1 - delta) / inv;
    /* e >= ||X e_c|| >= ||X||_F / sqrt(k): normal and finite where inv2
     * is; tested all the same, so that no NaN can reach the comparisons
     * of the interval (a failed estimate claims no top) */
    sbik_real e = want_high ? norm2_estimate(k, X, c) : 0;
    if (e > 0 && e <= SBIK_REAL_MAX) *high = (1 + delta) / e;
}

/* The full-rank 3-row L of lq_3x7 with its sizes known, as the LQ: the
 * bound alone (the fold of every candidate needs it), and the interval. */
static LQ_UNROLLED sbik_real bound_3x7(const sbik_real *Lt)
{
    sbik_real low, high;
    interval_of(3, 3, 7, Lt, 0, &low, &high);
    return low;
}

static LQ_UNROLLED void interval_3x7(const sbik_real *Lt, sbik_real *low, sbik_real *high)
{
    interval_of(3, 3, 7, Lt, 1, low, high);
}

sbik_real sbik_lq_min_singular_bound(int k, int ld, int n, const sbik_real *Lt)
{
    sbik_real low, high;
    if (k < 1 || k > SBIK_MAX_TASK_ROWS || ld < k) return 0;
    if (k == 3 && ld == 3 && n == 7) return bound_3x7(Lt);
    interval_of(k, ld, n, Lt, 0, &low, &high);
    return low;
}

void sbik_lq_singular_interval(int k, int ld, int n, const sbik_real *Lt, sbik_real *low,
                               sbik_real *high)
{
    *low = 0;
    *high = SBIK_REAL_MAX;
    if (k == 3 && ld == 3 && n == 7) {
        interval_3x7(Lt, low, high);
    } else if (k >= 1 && k <= SBIK_MAX_TASK_ROWS && ld >= k) {
        interval_of(k, ld, n, Lt, 1, low, high);
    }
}

void sbik_lq_map(int k, int n, const sbik_real *Q, const sbik_real *u, sbik_real *v)
{
    for (int i = 0; i < n; i++) v[i] = 0;
    for (int a = 0; a < k; a++) {
        sbik_real ua = u[a];
        const sbik_real *q = Q + a * n;
        for (int i = 0; i < n; i++) v[i] += ua * q[i];
    }
}
