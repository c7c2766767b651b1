/*
 * rowspace.c - the row space of a wide matrix W (rows x n, rows <= n) by
 * Householder LQ, W = L Q (rowspace_internal.h): the first step of the fold
 * of a multi-row task (reference §4), which then needs the SVD of the small
 * L only, or none at all.
 *
 * Householder reflections are backward stable: the computed L and Q are the
 * exact factors of W + E with ||E|| of the order of (rows + n) eps ||W||, Q's
 * rows orthonormal to the same order, whatever W's rank or conditioning (no
 * loss of orthogonality as in Gram-Schmidt, no re-orthogonalisation). That
 * is the accuracy of the Jacobi SVD of W itself, so L's singular values are
 * W's to the SVD's own accuracy.
 */
#include "rowspace_internal.h"
#include "real_math.h"
#include "vec.h"

/* x (len) -= c v */
static void sub_scaled(int len, sbik_real c, const sbik_real *v, sbik_real *x)
{
    for (int k = 0; k < len; k++) x[k] -= c * v[k];
}

/*
 * Reflector i of the LQ: the tail x of row i (coordinates i..n-1 of H)
 * becomes v with (I - tau v v^T) x = beta e_1, beta = -sign(x_0) ||x|| (the
 * sign that avoids cancellation in v_0 = x_0 - beta), and is applied to
 * the tails of the rows below. A zero tail needs none (tau = 0). Returns
 * 0 when x is not zero but ||x||^2 is outside the safe band (underflowed
 * to zero included).
 */
static int reflect_row(int rows, int n, int i, sbik_real *H, sbik_real *tau, sbik_real *beta)
{
    sbik_real *v = H + i * n + i;
    int len = n - i;
    sbik_real x2 = sbik_vdot(len, v, v);
    *tau = 0;
    *beta = 0;
    if (!sbik_square_is_safe(x2)) { /* zero tails only, not squares that underflowed */
        for (int k = 0; k < len; k++) {
            if (v[k] != 0) return 0;
        }
        return 1;
    }
    sbik_real norm = sbik_sqrt(x2);
    *beta = v[0] < 0 ? norm : -norm;
    v[0] -= *beta;                       /* |v_0| = |x_0| + ||x|| */
    *tau = 1 / (norm * sbik_fabs(v[0])); /* 2 / (v . v) */
    for (int j = i + 1; j < rows; j++) {
        sbik_real *h = H + j * n + i;
        sub_scaled(len, *tau * sbik_vdot(len, h, v), v, h);
    }
    return 1;
}

int sbik_lq(int rows, int n, const sbik_real *W, sbik_real *H, sbik_real *Q, sbik_real *Lt)
{
    sbik_real tau[SBIK_MAX_TASK_ROWS], beta[SBIK_MAX_TASK_ROWS];
    if (rows < 1 || rows > n || rows > SBIK_MAX_TASK_ROWS) return 0;
    for (int i = 0; i < rows * n; i++) {
        if (!(sbik_fabs(W[i]) <= SBIK_SCALE_HIGH)) return 0;
        H[i] = W[i];
    }
    for (int i = 0; i < rows; i++) {
        if (!reflect_row(rows, n, i, H, &tau[i], &beta[i])) return 0;
    }
    /* W H_0 ... H_(rows-1) = [L 0], so W = L Q with Q the first rows of
     * H_(rows-1) ... H_0: the unit rows e_a reflected from the last
     * reflector up. H_i touches coordinates i.. only, where e_a (a < i) is
     * still zero, so it reflects rows a >= i only. */
    for (int i = 0; i < rows * n; i++) Q[i] = 0;
    for (int a = 0; a < rows; a++) Q[a * n + a] = 1;
    for (int i = rows - 1; i >= 0; i--) {
        if (tau[i] == 0) continue;
        const sbik_real *v = H + i * n + i;
        for (int a = i; a < rows; a++) {
            sbik_real *q = Q + a * n + i;
            sub_scaled(n - i, tau[i] * sbik_vdot(n - i, q, v), v, q);
        }
    }
    /* L's column i: beta_i on the diagonal, below it what reflector i left
     * at coordinate i of the rows below (the later ones do not touch it). */
    for (int i = 0; i < rows; i++) {
        for (int j = 0; j < rows; j++) {
            sbik_real l_ji = j > i ? H[j * n + i] : 0;
            Lt[i * rows + j] = j == i ? beta[i] : l_ji;
        }
    }
    return 1;
}

/*
 * ||L^-1||_F >= ||L^-1||_2 = 1 / s_min, so 1 / ||L^-1||_F <= s_min, and
 * since ||L^-1||_F <= sqrt(rows) ||L^-1||_2 it is within sqrt(rows) of it.
 * The columns of X = (L^T)^-1 (upper triangular) by back substitution.
 * Rounding: the computed X is within about rows eps cond(L) of the exact
 * one (a triangular inverse, Higham, "Accuracy and Stability of Numerical
 * Algorithms", ch. 8), and L's singular values within about (rows + n) eps
 * ||W|| = (rows + n) eps cond(L) s_min of W's; delta = 4 (rows + n) eps
 * cond(L), with cond(L) <= ||L||_F ||L^-1||_F, covers both.
 */
sbik_real sbik_lq_min_singular_bound(int rows, int n, const sbik_real *Lt)
{
    sbik_real x[SBIK_MAX_TASK_ROWS], inv2 = 0, l2 = 0;
    if (rows < 1 || rows > SBIK_MAX_TASK_ROWS) return 0;
    for (int j = 0; j < rows; j++) {
        if (Lt[j * rows + j] == 0) return 0;
        for (int i = 0; i <= j; i++) l2 += Lt[i * rows + j] * Lt[i * rows + j];
    }
    for (int j = 0; j < rows; j++) {
        x[j] = 1 / Lt[j * rows + j];
        inv2 += x[j] * x[j];
        for (int i = j - 1; i >= 0; i--) {
            sbik_real acc = 0;
            for (int k = i + 1; k <= j; k++) acc += Lt[i * rows + k] * x[k];
            x[i] = -acc / Lt[i * rows + i];
            inv2 += x[i] * x[i];
        }
    }
    if (!(inv2 > 0 && inv2 <= SBIK_REAL_MAX && l2 <= SBIK_REAL_MAX)) return 0;
    sbik_real inv = sbik_sqrt(inv2);
    sbik_real delta = 4 * (sbik_real)(rows + n) * SBIK_REAL_EPSILON * (sbik_sqrt(l2) * inv);
    if (!(delta <= SBIK_R(0.25))) return 0;
    return (1 - delta) / inv;
}

void sbik_lq_map(int rows, int n, const sbik_real *Q, const sbik_real *u, sbik_real *v)
{
    for (int k = 0; k < n; k++) v[k] = 0;
    for (int a = 0; a < rows; a++) {
        sbik_real ua = u[a];
        const sbik_real *q = Q + a * n;
        for (int k = 0; k < n; k++) v[k] += ua * q[k];
    }
}
