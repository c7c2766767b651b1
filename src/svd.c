/*
 * svd.c - bounded one-sided Jacobi SVD (Hestenes), the damped pseudoinverse
 * and the null-space projector of reference §2.
 *
 * One-sided Jacobi rotates pairs of columns of W until every pair is
 * orthogonal to working precision; the column norms are then the singular
 * values. It is short, needs no recursion, is accurate on the small matrices
 * of inverse kinematics, and every sweep costs a known amount, so a cap on
 * the sweeps bounds the work.
 */
#include "sbik/sbik_linalg.h"
#include "svd_internal.h"
#include "real_math.h"
#include "vec.h"

static int dims_ok(int m, int n)
{
    int big = m > n ? m : n;
    int small = m > n ? n : m;
    return small >= 1 && big <= SBIK_SVD_MAX_ROWS && small <= SBIK_SVD_MAX_COLS;
}

static void swap_columns(sbik_real *a, sbik_real *b, int len)
{
    for (int i = 0; i < len; i++) {
        sbik_real t = a[i];
        a[i] = b[i];
        b[i] = t;
    }
}

/* Apply to the pair (p, q) the rotation that makes them orthogonal, given
 * zeta = (|q|^2 - |p|^2) / (2 p . q). Returns 0 when its angle is below
 * the resolution of the scalar type (zeta overflowed or t underflowed):
 * the pair is then as orthogonal as it can be made. */
static int rotate_pair(sbik_real *wp, sbik_real *wq, sbik_real *vp, sbik_real *vq,
                       sbik_real *noise_p, sbik_real *noise_q, int rows, int cols,
                       sbik_real zeta)
{
    /* tan of the rotation angle: the smaller root of t^2 + 2 zeta t - 1 = 0.
     * For huge |zeta| the square would overflow; t -> 1/(2 zeta) there. */
    sbik_real t;
    if (sbik_fabs(zeta) > 1 / SBIK_REAL_EPSILON) {
        t = 1 / (2 * zeta);
    } else {
        t = 1 / (sbik_fabs(zeta) + sbik_sqrt(1 + zeta * zeta));
        if (zeta < 0) t = -t;
    }
    if (t == 0) return 0;
    sbik_real c = 1 / sbik_sqrt(1 + t * t);
    sbik_real s = c * t;
    for (int i = 0; i < rows; i++) {
        sbik_real a = wp[i], b = wq[i];
        wp[i] = c * a - s * b;
        wq[i] = s * a + c * b;
    }
    for (int i = 0; i < cols; i++) {
        sbik_real a = vp[i], b = vq[i];
        vp[i] = c * a - s * b;
        vq[i] = s * a + c * b;
    }
    sbik_real np = *noise_p, nq = *noise_q;
    *noise_p = sbik_fabs(c) * np + sbik_fabs(s) * nq;
    *noise_q = sbik_fabs(s) * np + sbik_fabs(c) * nq;
    return 1;
}

/* The rotation's limit for a column x far shorter than y (|x| < eps |y|):
 * its angle, about cos |x| / |y|, may be below the smallest number while
 * what it takes from x, cos |x| along y, is not. x loses its component
 * along y (Gram-Schmidt); y would change by less than its rounding. */
static void project_out(sbik_real *wx, const sbik_real *wy, sbik_real *vx, const sbik_real *vy,
                        sbik_real *noise_x, const sbik_real *noise_y, int rows, int cols,
                        sbik_real cosine, sbik_real norm_x, sbik_real norm_y)
{
    sbik_real along = cosine * norm_x;          /* x's component along unit y */
    sbik_real coef = (cosine * norm_x) / norm_y; /* the same in units of y: tiny */
    for (int i = 0; i < rows; i++) wx[i] -= along * (wy[i] / norm_y);
    for (int i = 0; i < cols; i++) vx[i] -= coef * vy[i];
    *noise_x += sbik_fabs(coef) * *noise_y + SBIK_REAL_EPSILON * sbik_fabs(along);
}

/* orthogonalise_pair() for columns whose squared norms leave the safe band
 * (a column far smaller than the matrix's largest entry): the angle from
 * the scaled norms and the cosine of unit columns, no square formed. */
static int orthogonalise_pair_scaled(sbik_real *wp, sbik_real *wq, sbik_real *vp, sbik_real *vq,
                                     sbik_real *noise_p, sbik_real *noise_q, int rows, int cols,
                                     sbik_real threshold)
{
    sbik_real norm_p = sbik_norm(rows, wp), norm_q = sbik_norm(rows, wq);
    if (!(norm_p > *noise_p) || !(norm_q > *noise_q)) return 0;
    sbik_real cosine = 0;
    for (int i = 0; i < rows; i++) cosine += (wp[i] / norm_p) * (wq[i] / norm_q);
    if (!(sbik_fabs(cosine) > threshold)) return 0;
    /* zeta = (|q|^2 - |p|^2) / (2 |p| |q| cos) = (r - 1/r) / (2 cos), r = |q| / |p| */
    sbik_real ratio = norm_q / norm_p;
    if (ratio < SBIK_REAL_EPSILON) {
        project_out(wq, wp, vq, vp, noise_q, noise_p, rows, cols, cosine, norm_q, norm_p);
        return 1;
    }
    if (ratio > 1 / SBIK_REAL_EPSILON) {
        project_out(wp, wq, vp, vq, noise_p, noise_q, rows, cols, cosine, norm_p, norm_q);
        return 1;
    }
    sbik_real zeta = (ratio - 1 / ratio) / (2 * cosine);
    return rotate_pair(wp, wq, vp, vq, noise_p, noise_q, rows, cols, zeta);
}

/* Rotate the column pair (p, q) so that they become orthogonal. Returns 0
 * when they already are, to working precision, or when either column is no
 * more than its own rounding error (its direction is noise: rotating it
 * would only chase that noise through every sweep). */
static int orthogonalise_pair(sbik_real *wp, sbik_real *wq, sbik_real *vp, sbik_real *vq,
                              sbik_real *noise_p, sbik_real *noise_q, int rows, int cols,
                              sbik_real threshold)
{
    sbik_real alpha = sbik_vdot(rows, wp, wp);
    sbik_real beta = sbik_vdot(rows, wq, wq);
    if (!sbik_square_is_safe(alpha) || !sbik_square_is_safe(beta)) {
        return orthogonalise_pair_scaled(wp, wq, vp, vq, noise_p, noise_q, rows, cols, threshold);
    }
    sbik_real norm_p = sbik_sqrt(alpha), norm_q = sbik_sqrt(beta);
    if (!(norm_p > *noise_p) || !(norm_q > *noise_q)) return 0;
    sbik_real gamma = sbik_vdot(rows, wp, wq);
    if (!(sbik_fabs(gamma) > threshold * norm_p * norm_q)) return 0;
    sbik_real zeta = (beta - alpha) / (2 * gamma);
    return rotate_pair(wp, wq, vp, vq, noise_p, noise_q, rows, cols, zeta);
}

/*
 * W = A (m >= n) or A^T, column-major, scaled by 2^-e when A's largest
 * entry is outside [SBIK_SCALE_LOW, SBIK_SCALE_HIGH] (real_math.h): then the largest entry
 * of W is in [1/2, 1), so no column's square overflows and a matrix of
 * denormals keeps all its bits. A power of two scales exactly (but for
 * entries that fall below the smallest normal, far under eps of the
 * largest). Returns e (0: not scaled, the common case, one pass).
 */
static int load_scaled(int m, int n, const sbik_real *A, int transposed, sbik_real *w)
{
    int rows = transposed ? n : m;
    sbik_real largest = 0;
    if (transposed) {
        for (int i = 0; i < m * n; i++) {
            w[i] = A[i];
            sbik_real a = sbik_fabs(A[i]);
            if (a > largest) largest = a;
        }
    } else {
        for (int i = 0; i < m; i++) {
            for (int j = 0; j < n; j++) {
                sbik_real x = A[i * n + j];
                w[j * rows + i] = x;
                sbik_real a = sbik_fabs(x);
                if (a > largest) largest = a;
            }
        }
    }
    if (largest == 0 || (largest >= SBIK_SCALE_LOW && largest <= SBIK_SCALE_HIGH)) return 0;
    int e = 0;
    (void)sbik_frexp(largest, &e);
    for (int i = 0; i < m * n; i++) w[i] = sbik_ldexp(w[i], -e);
    return e;
}

/* After the sweeps: the singular values are the column norms of W, sorted
 * descending with their columns (selection sort: at most
 * SBIK_SVD_MAX_COLS), W's columns normalised, and the values taken back to
 * A's scale (2^shift). Returns 0 when one exceeds the largest finite
 * number (only for entries near it). */
static int collect_values(sbik_svd_work *work, int shift)
{
    int rows = work->rows, cols = work->cols;
    sbik_real *w = work->w, *v = work->v, *noise = work->noise;
    /* A column down to its rounding error is a zero singular value. */
    sbik_real *s = work->s;
    for (int j = 0; j < cols; j++) {
        s[j] = sbik_vnorm(rows, w + j * rows, NULL);
        if (!(s[j] > noise[j])) s[j] = 0;
    }
    for (int j = 0; j < cols - 1; j++) {
        int best = j;
        for (int k = j + 1; k < cols; k++) {
            if (s[k] > s[best]) best = k;
        }
        if (best != j) {
            sbik_real t = s[j];
            s[j] = s[best];
            s[best] = t;
            swap_columns(w + j * rows, w + best * rows, rows);
            swap_columns(v + j * cols, v + best * cols, cols);
        }
    }
    for (int j = 0; j < cols; j++) {
        if (s[j] > SBIK_REAL_MIN) {
            sbik_real inv = 1 / s[j];
            for (int i = 0; i < rows; i++) w[j * rows + i] *= inv;
        } else {
            s[j] = 0;
            for (int i = 0; i < rows; i++) w[j * rows + i] = 0;
        }
    }
    if (shift != 0) {
        /* Back to A's scale; only a matrix with entries near the largest
         * finite number has a singular value beyond it. */
        for (int j = 0; j < cols; j++) s[j] = sbik_ldexp(s[j], shift);
        if (!isfinite(s[0])) return 0;
    }
    return 1;
}

/* W <- W Q and v <- Q for the cols x cols orthonormal Q (column-major, as
 * v): Jacobi then starts from A's factor in Q's basis. */
static void start_from(sbik_svd_work *work, const sbik_real *Q)
{
    int rows = work->rows, cols = work->cols;
    sbik_real *w = work->w;
    sbik_real row[SBIK_SVD_MAX_COLS];
    for (int i = 0; i < rows; i++) {
        for (int j = 0; j < cols; j++) {
            sbik_real acc = 0;
            for (int k = 0; k < cols; k++) acc += w[k * rows + i] * Q[j * cols + k];
            row[j] = acc;
        }
        for (int j = 0; j < cols; j++) w[j * rows + i] = row[j];
    }
    for (int i = 0; i < cols * cols; i++) work->v[i] = Q[i];
}

/* Sweeps until no pair rotates or max_sweeps; returns whether the last
 * sweep still rotated, the count into *sweeps. */
static int run_sweeps(sbik_svd_work *work, int max_sweeps, int *sweeps)
{
    int rows = work->rows, cols = work->cols;
    sbik_real *w = work->w, *v = work->v, *noise = work->noise;
    /* A pair counts as orthogonal when |cos| of its angle is below this; the
     * factor rows allows for the rounding of a dot product of that length. */
    sbik_real threshold = SBIK_REAL_EPSILON * (sbik_real)rows;
    int sweep = 0;
    int rotated = 1;
    while (rotated && sweep < max_sweeps) {
        rotated = 0;
        sweep++;
        for (int p = 0; p < cols - 1; p++) {
            for (int q = p + 1; q < cols; q++) {
                rotated |= orthogonalise_pair(w + p * rows, w + q * rows, v + p * cols,
                                              v + q * cols, noise + p, noise + q, rows, cols,
                                              threshold);
            }
        }
    }
    *sweeps = sweep;
    return rotated;
}

sbik_status sbik_svd_factor_from(int m, int n, const sbik_real *A, const sbik_real *Q,
                                 int max_sweeps, sbik_svd_work *work, int *sweeps)
{
    if (!A || !work) return SBIK_ERR_NULL;
    if (!dims_ok(m, n)) return SBIK_ERR_SIZE;
    if (max_sweeps == 0) max_sweeps = SBIK_SVD_MAX_SWEEPS;
    if (max_sweeps < 1 || max_sweeps > SBIK_SVD_MAX_SWEEPS) return SBIK_ERR_PARAM;
    if (!sbik_all_finite(m * n, A)) return SBIK_ERR_NONFINITE;

    int transposed = m < n;
    int rows = transposed ? n : m;
    int cols = transposed ? m : n;
    sbik_real *v = work->v;
    work->m = m;
    work->n = n;
    work->rows = rows;
    work->cols = cols;
    work->transposed = transposed;

    /* W column-major: for m < n, column j of A^T is row j of A, so W is A's
     * storage as it stands. */
    int shift = load_scaled(m, n, A, transposed, work->w);
    if (Q) {
        start_from(work, Q);
    } else {
        for (int i = 0; i < cols * cols; i++) v[i] = 0;
        for (int j = 0; j < cols; j++) v[j * cols + j] = 1;
    }
    sbik_real *noise = work->noise;
    for (int j = 0; j < cols; j++) {
        noise[j] = SBIK_REAL_EPSILON * sbik_vnorm(rows, work->w + j * rows, NULL);
    }
    int sweep;
    int rotated = run_sweeps(work, max_sweeps, &sweep);
    if (!collect_values(work, shift)) return SBIK_ERR_RANGE;
    if (sweeps) *sweeps = sweep;
    return rotated ? SBIK_WARN_NOT_CONVERGED : SBIK_OK;
}

sbik_status sbik_svd_factor(int m, int n, const sbik_real *A, int max_sweeps,
                            sbik_svd_work *work, int *sweeps)
{
    return sbik_svd_factor_from(m, n, A, NULL, max_sweeps, work, sweeps);
}

/* Q (cols x cols, column-major) <- its columns made orthonormal again by
 * modified Gram-Schmidt, twice (the rounding of a period's rotations would
 * otherwise add up over a long run). A column that has lost its length
 * (cannot happen for a product of rotations) makes the whole Q the
 * identity. */
void sbik_svd_reorthonormalise(int cols, sbik_real *Q)
{
    for (int pass = 0; pass < 2; pass++) {
        for (int j = 0; j < cols; j++) {
            sbik_real *qj = Q + j * cols;
            for (int k = 0; k < j; k++) {
                const sbik_real *qk = Q + k * cols;
                sbik_real d = sbik_vdot(cols, qk, qj);
                for (int i = 0; i < cols; i++) qj[i] -= d * qk[i];
            }
            sbik_real len = sbik_vnorm(cols, qj, NULL);
            if (!(len > SBIK_R(0.5))) {
                for (int i = 0; i < cols * cols; i++) Q[i] = 0;
                for (int i = 0; i < cols; i++) Q[i * cols + i] = 1;
                return;
            }
            for (int i = 0; i < cols; i++) qj[i] /= len;
        }
    }
}

/* Column j of W <- the coordinate vector e with the columns before j
 * taken out (Gram-Schmidt, twice for accuracy); returns its length. */
static sbik_real residual_of(sbik_svd_work *work, int j, int e)
{
    int rows = work->rows;
    sbik_real *u = work->w + j * rows;
    for (int i = 0; i < rows; i++) u[i] = (i == e) ? 1 : 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int k = 0; k < j; k++) {
            const sbik_real *b = work->w + k * rows;
            sbik_real d = sbik_vdot(rows, b, u);
            for (int i = 0; i < rows; i++) u[i] -= d * b[i];
        }
    }
    return sbik_norm(rows, u);
}

/* Replace the zero columns of W (those of zero singular values, at the end)
 * by unit vectors orthogonal to all the others: the first coordinate
 * vector whose residual keeps more than half its length, else the one that
 * keeps the most (the squared residuals of all of them sum to the
 * complement's dimension, so the best keeps at least 1/sqrt(rows)). */
static void complete_basis(sbik_svd_work *work)
{
    int rows = work->rows;
    for (int j = 0; j < work->cols; j++) {
        if (work->s[j] > 0) continue;
        int best = 0;
        sbik_real best_len = -1, len = 0;
        for (int e = 0; e < rows; e++) {
            len = residual_of(work, j, e);
            if (len > SBIK_R(0.5)) break;
            if (len > best_len) {
                best_len = len;
                best = e;
            }
        }
        if (!(len > SBIK_R(0.5))) len = residual_of(work, j, best);
        sbik_real *u = work->w + j * rows;
        for (int i = 0; i < rows; i++) u[i] /= len;
    }
}

sbik_status sbik_svd_abi(int m, int n, const sbik_real *A, int max_sweeps,
                         sbik_real *U, sbik_real *s, sbik_real *V,
                         int *sweeps, sbik_svd_work *work, sbik_abi abi)
{
    if (sbik_abi_check(&abi, sizeof(sbik_svd_work)) != SBIK_OK) return SBIK_ERR_CONFIG;
    if (!s) return SBIK_ERR_NULL;
    sbik_status st = sbik_svd_factor(m, n, A, max_sweeps, work, sweeps);
    if (SBIK_FAILED(st)) return st;
    complete_basis(work);
    int r = work->cols;
    for (int j = 0; j < r; j++) {
        s[j] = work->s[j];
        const sbik_real *u = sbik_svd_ucol(work, j);
        const sbik_real *v = sbik_svd_vcol(work, j);
        if (U) {
            for (int i = 0; i < m; i++) U[i * r + j] = u[i];
        }
        if (V) {
            for (int i = 0; i < n; i++) V[i * r + j] = v[i];
        }
    }
    return st;
}

sbik_status sbik_damping_check(const sbik_damping *d)
{
    if (!d) return SBIK_ERR_NULL;
    if (!(d->eps >= 0) || !isfinite(d->eps)) return SBIK_ERR_PARAM;
    if (!(d->lambda_max >= 0) || !isfinite(d->lambda_max)) return SBIK_ERR_PARAM;
    if (!(d->tol >= 0) || !(d->tol <= d->eps)) return SBIK_ERR_PARAM;
    return SBIK_OK;
}

/* Inside the damped band (tol < s < eps, so eps > 0): g(s) and s g(s) from
 * s and l(s) = lambda_max sqrt(1 - (s/eps)^2). While s^2 + l^2 is in the
 * safe band the plain quotients; otherwise both terms are divided by the
 * larger first, so nothing overflows or underflows on the way. */
static void damped_band(const sbik_damping *d, sbik_real s, sbik_real *gain,
                        sbik_real *fraction)
{
    sbik_real ratio = s / d->eps;
    sbik_real s2 = s * s;
    sbik_real den = s2 + (1 - ratio * ratio) * d->lambda_max * d->lambda_max;
    if (sbik_square_is_safe(den)) {
        *gain = s / den;
        *fraction = s2 / den;
        return;
    }
    sbik_real l = d->lambda_max * sbik_sqrt((1 - ratio) * (1 + ratio));
    sbik_real big = s > l ? s : l;
    sbik_real a = s / big, b = l / big;
    sbik_real sum = a * a + b * b; /* in [1, 2] */
    *gain = a / (big * sum);
    *fraction = a * a / sum;
}

sbik_real sbik_damping_gain(const sbik_damping *d, sbik_real s)
{
    if (!(s > d->tol)) return 0;
    if (s >= d->eps || d->lambda_max == 0) return 1 / s;
    sbik_real g, c;
    damped_band(d, s, &g, &c);
    return g;
}

sbik_real sbik_damping_fraction(const sbik_damping *d, sbik_real s)
{
    if (!(s > d->tol)) return 0;
    if (s >= d->eps || d->lambda_max == 0) return 1;
    sbik_real g, c;
    damped_band(d, s, &g, &c);
    return c;
}

int sbik_damping_acts(const sbik_damping *d, sbik_real s)
{
    return s < d->eps && (!(s > d->tol) || d->lambda_max > 0);
}

/* Fill info from the factorisation in work and turn st into the pinv's status. */
static sbik_status summarise(const sbik_damping *d, const sbik_svd_work *work, int sweeps,
                             sbik_status st, sbik_pinv_info *info)
{
    int damped = 0;
    for (int j = 0; j < work->cols; j++) damped |= sbik_damping_acts(d, work->s[j]);
    if (info) {
        info->min_singular = work->s[work->cols - 1];
        info->damped = damped;
        info->sweeps = sweeps;
    }
    if (st == SBIK_OK && damped) st = SBIK_WARN_DAMPED;
    return st;
}

sbik_status sbik_pinv_abi(int m, int n, const sbik_real *A, const sbik_damping *d,
                          sbik_real *Aplus, sbik_pinv_info *info, sbik_svd_work *work,
                          sbik_abi abi)
{
    if (sbik_abi_check(&abi, sizeof(sbik_svd_work)) != SBIK_OK) return SBIK_ERR_CONFIG;
    if (!Aplus) return SBIK_ERR_NULL;
    sbik_status st = sbik_damping_check(d);
    if (SBIK_FAILED(st)) return st;
    int sweeps = 0;
    st = sbik_svd_factor(m, n, A, 0, work, &sweeps);
    if (SBIK_FAILED(st)) return st;
    /* |entry| <= sum_j g(s_j) (unit u_j, v_j): when that sum is finite so is
     * every entry; otherwise A^+ has no finite representation (singular
     * values near the smallest numbers and no tol to drop them). */
    sbik_real bound = 0;
    for (int j = 0; j < work->cols; j++) bound += sbik_damping_gain(d, work->s[j]);
    if (!isfinite(bound)) return SBIK_ERR_RANGE;

    /* A^+ = sum_j g(s_j) v_j u_j^T, n x m. */
    for (int i = 0; i < n * m; i++) Aplus[i] = 0;
    for (int j = 0; j < work->cols; j++) {
        sbik_real g = sbik_damping_gain(d, work->s[j]);
        if (g == 0) continue;
        const sbik_real *u = sbik_svd_ucol(work, j);
        const sbik_real *v = sbik_svd_vcol(work, j);
        for (int i = 0; i < n; i++) {
            sbik_real gv = g * v[i];
            for (int k = 0; k < m; k++) Aplus[i * m + k] += gv * u[k];
        }
    }
    return summarise(d, work, sweeps, st, info);
}

sbik_status sbik_nullspace_abi(int m, int n, const sbik_real *A, const sbik_damping *d,
                               sbik_real *N, sbik_pinv_info *info, sbik_svd_work *work,
                               sbik_abi abi)
{
    if (sbik_abi_check(&abi, sizeof(sbik_svd_work)) != SBIK_OK) return SBIK_ERR_CONFIG;
    return sbik_nullspace_of(m, n, A, d, N, info, work);
}

sbik_status sbik_nullspace_of(int m, int n, const sbik_real *A, const sbik_damping *d,
                              sbik_real *N, sbik_pinv_info *info, sbik_svd_work *work)
{
    if (!N || !work) return SBIK_ERR_NULL;
    sbik_status st = sbik_damping_check(d);
    if (SBIK_FAILED(st)) return st;
    if (m == 0 && n >= 1 && n <= SBIK_SVD_MAX_ROWS) {
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++) N[i * n + j] = (i == j) ? 1 : 0;
        }
        if (info) {
            info->min_singular = 0;
            info->damped = 0;
            info->sweeps = 0;
        }
        return SBIK_OK;
    }
    int sweeps = 0;
    st = sbik_svd_factor(m, n, A, 0, work, &sweeps);
    if (SBIK_FAILED(st)) return st;

    /* N = I - V diag(s_j g(s_j)) V^T. */
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < n; k++) N[i * n + k] = (i == k) ? 1 : 0;
    }
    for (int j = 0; j < work->cols; j++) {
        sbik_real c = sbik_damping_fraction(d, work->s[j]);
        if (c == 0) continue;
        const sbik_real *v = sbik_svd_vcol(work, j);
        for (int i = 0; i < n; i++) {
            sbik_real cv = c * v[i];
            for (int k = 0; k < n; k++) N[i * n + k] -= cv * v[k];
        }
    }
    return summarise(d, work, sweeps, st, info);
}
