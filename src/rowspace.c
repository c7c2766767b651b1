/*
 * rowspace.c - the row space of a wide matrix W (rows x n, rows <= n) by
 * Gram-Schmidt with row pivoting, P W = L Q (rowspace_internal.h): the
 * first step of the fold of a multi-row task (reference §4), which then
 * needs the SVD of the small L only, or none at all. The fold needs W's
 * right singular vectors and values only, which P does not change, so P
 * is not kept.
 *
 * Row i of Q is what is left of a row of W once its components along Q's
 * rows 0..i-1 are taken out, normalised; those components are row i of L.
 * Each row is reconstructed to rounding of its own length (w = sum_a L_a
 * q_a + the rest, every product bounded by ||w||), whatever W's rank or
 * conditioning. Gram-Schmidt's one weakness is orthogonality: the rest
 * carries the projections' rounding, about eps ||w||, so a rest much
 * shorter than its row leans towards the rows before it, by about
 * eps ||w|| / ||rest||. Where the passes took away more than 7/8 of a
 * row's square (SECOND_PASS_BELOW), the row is therefore taken against
 * Q's rows once more; after that second pass its rest is
 * orthogonal to them to working precision (Kahan and Parlett's "twice is
 * enough": Parlett, The Symmetric Eigenvalue Problem, §6.9; Giraud,
 * Langou and Rozloznik, Comput. Math. Appl. 50, 2005); a rest with at
 * least an eighth of its row's square left leans by at most sqrt(8) times
 * a pass's rounding, which one pass leaves. L and Q are then
 * the factors of W + E, each row of E of the order of (rows + n) eps times
 * that row of W, Q's rows orthonormal to the same order: the accuracy
 * class of Householder reflections and of the Jacobi SVD of W itself, so
 * L's singular values are W's to the SVD's own accuracy, at about half
 * the work of reflections with Q formed from them. Pivoting (the row with
 * the longest rest first) puts rows that are within that rounding of the
 * span of the others last, where they are recognised and taken as zero:
 * the numerical rank.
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

/* The steps of the LQ, unrolled in an instance of known size (GCC's
 * peel-loops stops at a body this long): each step's loops then have
 * constant bounds and indices. */
#if defined(__GNUC__) && !defined(__clang__)
#define LQ_UNROLL_STEPS _Pragma("GCC unroll 8")
#else
#define LQ_UNROLL_STEPS
#endif

/* x (len) = y - c v, for v apart from x and y (a row of Q; x may be y) */
static LQ_INLINE void sub_scaled(int len, sbik_real c, const sbik_real *restrict v,
                                 const sbik_real *y, sbik_real *x)
{
    for (int k = 0; k < len; k++) x[k] = y[k] - c * v[k];
}

static LQ_INLINE void swap_entries(sbik_real *a, sbik_real *b)
{
    sbik_real t = *a;
    *a = *b;
    *b = t;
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
static LQ_INLINE sbik_real rest_square(int len, const sbik_real *x)
{
    sbik_real x2 = sbik_vdot(len, x, x);
    return sbik_square_is_safe(x2) || all_zero(len, x) ? x2 : -1;
}

/* Where the LQ stands while it works. Row r of W is at place at[r] of
 * P W (a place below the current step: not taken yet); the rows keep
 * their own slots in H and in the arrays here, and only the places move.
 * Row r's rest (row r of W less its components along Q's rows so far) is
 * row r of H once a pass has touched it, W's own row before; its square
 * rest2[r], its row's row2[r], its noise floor floor2[r], and trust2[r],
 * above which an updated square is trusted (project_rows_below). The components
 * found so far of the row at place j are L's row j (column j of Lt). */
typedef struct {
    int rows, n;
    const sbik_real *W;
    sbik_real *H, *Q, *Lt;
    int row_at[SBIK_MAX_TASK_ROWS]; /* the row of W at place j */
    sbik_real row2[SBIK_MAX_TASK_ROWS], rest2[SBIK_MAX_TASK_ROWS];
    sbik_real floor2[SBIK_MAX_TASK_ROWS], trust2[SBIK_MAX_TASK_ROWS];
} lq_state;

/* The rest of the row at place j before step i's pass. */
static LQ_INLINE const sbik_real *rest_before(const lq_state *st, int i, int j)
{
    return (i == 0 ? st->W : st->H) + st->row_at[j] * st->n;
}

/* Step i's pivot: the place j >= i whose row's rest is longest among
 * those above their noise floor; -1 when none is (every rest left is
 * rounding). */
static LQ_INLINE int pick_pivot(const lq_state *st, int i)
{
    int p = -1;
    sbik_real longest = 0;
    for (int j = i; j < st->rows; j++) {
        int r = st->row_at[j];
        if (st->rest2[r] > st->floor2[r] && (p < 0 || st->rest2[r] > longest)) {
            p = j;
            longest = st->rest2[r];
        }
    }
    return p;
}

/* Places i and p exchange their rows, with the components found so far
 * (L_ia and L_pa, a < i). */
static LQ_INLINE void swap_places(lq_state *st, int i, int p)
{
    int rows = st->rows, r = st->row_at[p];
    st->row_at[p] = st->row_at[i];
    st->row_at[i] = r;
    for (int a = 0; a < i; a++) swap_entries(&st->Lt[a * rows + p], &st->Lt[a * rows + i]);
}

/* The share of its row's square below which a pivot's rest gets its
 * second pass. 1/2 is the classic choice; 1/8 lets a rest lean by up to
 * sqrt(8) pass roundings instead of sqrt(2): |Q Q^T - I| at most 11 eps
 * over test_rowspace's 3,000 matrices in double and 12 in float (4 and 5
 * with 1/2, 14 with Householder reflections), and about a third fewer
 * second passes on a 7-joint arm's position rows (make bench-shape67). */
#define SECOND_PASS_BELOW SBIK_R(0.125)

/* Q's row i from the longest rest above its floor, its row moved to
 * place i: 1, or 0 when every rest left is rounding. Where the passes so
 * far took away more than 7/8 of its row's square, the rest is taken
 * against Q's rows 0..i-1 once more and its square measured afresh;
 * otherwise rest2 is exact enough: with at least an eighth of the square
 * left, its i updates, each off by at most 4 (rows + n) eps ||w||^2
 * (project_rows_below), leave it within 32 rows (rows + n) eps of it. Returns -1 when the
 * measured square left the safe band or fell to the floor: the first
 * pass's rounding is well below the floor, so a rest above it is not
 * rounding, and a second pass that finds it is leaves the rank in doubt
 * (the caller takes the SVD of W). */
static LQ_INLINE int take_pivot(lq_state *st, int i)
{
    int p = pick_pivot(st, i);
    if (p < 0) return 0;
    if (p != i) swap_places(st, i, p);
    int rows = st->rows, n = st->n, row = st->row_at[i];
    const sbik_real *r = rest_before(st, i, i);
    sbik_real *restrict q = st->Q + i * n;
    sbik_real r2 = st->rest2[row];
    if (r2 < SECOND_PASS_BELOW * st->row2[row]) { /* (never at step 0) */
        sbik_real *h = st->H + row * n;
        for (int a = 0; a < i; a++) {
            sbik_real c = sbik_vdot(n, h, st->Q + a * n);
            sub_scaled(n, c, st->Q + a * n, h, h);
            st->Lt[a * rows + i] += c;
        }
        r2 = sbik_vdot(n, h, h);
        if (!(r2 > st->floor2[row]) || !sbik_square_is_safe(r2)) return -1;
    }
    sbik_real norm = sbik_sqrt(r2), inv = 1 / norm;
    for (int k = 0; k < n; k++) q[k] = r[k] * inv;
    st->Lt[i * rows + i] = norm;
    return 1;
}

/* The rows at the places below i lose their components along Q's row i
 * (L_ji), their squares the component's: rest2 - L_ji^2. Each such update
 * is off the square of the rest it stands for by at most about
 * 4 (rows + n) eps ||w||^2 (the rounding of L_ji, of ||q_i|| and of the
 * subtraction), so after the at most rows - 1 updates of a row by rows
 * times that; above trust2, 16 times it, the square is within 1/16 of its
 * rest's, as close as the pivot's choice needs. No root is taken of such a
 * square: one that cancelled is below an eighth of its row's, so take_pivot's
 * second pass measures it again. Below trust2, near the floor the rank
 * hangs on, or out of the safe band it is measured again. Returns 0 when
 * a measured square is not in the band. */
static LQ_INLINE int project_rows_below(lq_state *st, int i)
{
    int rows = st->rows, n = st->n;
    const sbik_real *q = st->Q + i * n;
    for (int j = i + 1; j < rows; j++) {
        int row = st->row_at[j];
        sbik_real *h = st->H + row * n;
        const sbik_real *before = rest_before(st, i, j);
        sbik_real c = sbik_vdot(n, before, q);
        sub_scaled(n, c, q, before, h);
        st->Lt[i * rows + j] = c;
        sbik_real left = st->rest2[row] - c * c;
        /* (left <= rest2: only the band's bottom can be left) */
        if (!(left >= st->trust2[row] && left >= SBIK_SQUARE_MIN)) {
            left = rest_square(n, h);
            if (left < 0) return 0;
        }
        st->rest2[row] = left;
    }
    return 1;
}

/* Step i: Q's row i and the rows below taken against it. 1, or 0 when
 * every rest left is rounding, -1 when the LQ cannot go on (take_pivot,
 * project_rows_below). */
static LQ_INLINE int lq_step(lq_state *st, int i)
{
    int taken = take_pivot(st, i);
    if (taken <= 0) return taken;
    return project_rows_below(st, i) ? 1 : -1;
}

/* The steps, up to rows of them: their number (the rank), or -1. One
 * definition, two forms: unrolled (LQ_UNROLL_STEPS) for the instance
 * whose rows is a constant, a loop for the general one (unrolled there,
 * it would be code for eight steps of a count unknown until it runs). */
#define LQ_DEFINE_STEPS(name, unroll)                                                       \
    static LQ_INLINE int name(lq_state *st)                                                 \
    {                                                                                       \
        int k = 0, step = 1;                                                                \
        unroll for (; k < st->rows; k++) /* NOLINT(bugprone-macro-parentheses): a pragma */ \
        {                                                                                   \
            if ((step = lq_step(st, k)) <= 0) break;                                        \
        }                                                                                   \
        return step < 0 ? -1 : k;                                                           \
    }
LQ_DEFINE_STEPS(lq_steps_unrolled, LQ_UNROLL_STEPS)
LQ_DEFINE_STEPS(lq_steps_looped, )

/* The LQ's start: st set up for W (rows x n), every row measured (their
 * squares in the safe band, else 0: refused) and L cleared (its rows, the
 * columns of Lt, fill as the rows are taken against Q's; its columns from
 * the rank on stay zero). */
static LQ_INLINE int lq_begin(lq_state *st, int rows, int n, const sbik_real *W, sbik_real *H,
                              sbik_real *Q, sbik_real *Lt)
{
    if (rows < 1 || rows > n || rows > SBIK_MAX_TASK_ROWS) return 0;
    st->rows = rows;
    st->n = n;
    st->W = W;
    st->H = H;
    st->Q = Q;
    st->Lt = Lt;
    /* Rows whose squares are in the safe band bound every product below
     * (a component or a rest is at most its row); a rest is rounding once
     * it is within the LQ's own rounding of its row's length. */
    sbik_real c = 4 * (sbik_real)(rows + n) * SBIK_REAL_EPSILON;
    for (int j = 0; j < rows; j++) {
        st->row_at[j] = j;
        st->row2[j] = rest_square(n, W + j * n);
        if (st->row2[j] < 0) return 0;
        st->rest2[j] = st->row2[j];
        st->floor2[j] = c * c * st->row2[j];
        st->trust2[j] = 16 * (sbik_real)rows * c * st->row2[j];
    }
    for (int i = 0; i < rows * rows; i++) Lt[i] = 0;
    return 1;
}

/* The LQ's end after k steps (-1: refused): the rests left, rounding,
 * into *noise2; returns k. */
static LQ_INLINE int lq_end(const lq_state *st, int k, sbik_real *noise2)
{
    if (k < 0) return -1;
    *noise2 = 0;
    for (int j = k; j < st->rows; j++) *noise2 += st->rest2[st->row_at[j]];
    return k;
}

/* One definition, two instances: a 3-row task (position, orientation) on
 * 7 joints, the fold of every 7-DOF arm's period, with its sizes known to
 * the compiler, and every other size. */
#if defined(__GNUC__) && !defined(__clang__)
/* peel-loops: GCC's -O2 unrolls a loop of constant count only where that
 * does not grow the code; the 3-row LQ's loops (rows 7 long, 3 of them)
 * would stay loops with their counters and tests; no-tree-loop-distribute-
 * patterns: it would make the clearing of L (9 stores) a call of memset,
 * 48 instructions on the Cortex-M4F */
#define LQ_UNROLLED \
    __attribute__((noinline, optimize("peel-loops", "no-tree-loop-distribute-patterns")))
#elif defined(__GNUC__)
#define LQ_UNROLLED __attribute__((noinline))
#else
#define LQ_UNROLLED
#endif
/* The instance for every other size, out of line too, so that the
 * dispatch that picks an instance is a test and a jump (inlined, the
 * general instance's prologue would run on the 3x7 path as well). */
#if defined(__GNUC__)
#define LQ_OUT_OF_LINE __attribute__((noinline))
#else
#define LQ_OUT_OF_LINE
#endif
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

/* rho = ||X^T X||_F / ||X||_F^2 for X (k x k, row-major, upper
 * triangular, ||X||_F = norm > 0 finite): with X's singular values x_i,
 * sqrt(sum x_i^4) / sum x_i^2, in [1 / sqrt(k), 1], and x_1^2 <= rho
 * ||X||_F^2. X is scaled by 1 / ||X||_F first, so that no product over-
 * or underflows but for terms far below eps of the sum. */
static LQ_INLINE sbik_real gram_ratio(int k, const sbik_real *X, sbik_real norm)
{
    sbik_real scale = 1 / norm, sum = 0;
    for (int a = 0; a < k; a++) {
        for (int b = a; b < k; b++) { /* (X^T X)_ab / ||X||_F^2: rows 0..a of X */
            sbik_real m = 0;
            for (int i = 0; i <= a; i++) m += (X[i * k + a] * scale) * (X[i * k + b] * scale);
            sum += (a == b ? SBIK_R(1.0) : SBIK_R(2.0)) * (m * m);
        }
    }
    return sbik_sqrt(sum);
}

/*
 * ||L^-1||_F >= ||L^-1||_2 = 1 / s_min, so 1 / ||L^-1||_F <= s_min, and
 * since ||L^-1||_F <= sqrt(k) ||L^-1||_2 it is within sqrt(k) of it.
 * Above (the interval's top): s_min = 1 / ||L^-1||_2 <= 1 / e for the estimate e
 * of norm2_estimate, usually within a few per cent. Rounding: the computed
 * X is within about k eps cond(L) of the exact one (a triangular inverse,
 * Higham, "Accuracy and Stability of Numerical Algorithms", ch. 8), and
 * L's singular values (and the Jacobi's values of L) within about (k + n)
 * eps ||W|| = (k + n) eps cond(L) s_min of W's; delta = 4 (k + n) eps
 * cond(L), with cond(L) <= ||L||_F ||L^-1||_F, covers both, on either side.
 */
typedef struct {
    sbik_real X[SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS]; /* (L^T)^-1, k x k */
    int c;                                                /* its longest column */
    sbik_real delta;                                      /* the rounding covered */
    sbik_real inv;                                        /* ||X||_F */
} bound_work;

/* *low = the bound (1 - delta) / ||L^-1||_F; returns 1, or 0 (and *low =
 * 0) where none is claimed. X, c and delta into bw for the interval's
 * top. */
static LQ_INLINE int bound_of(int k, int ld, int n, const sbik_real *Lt, bound_work *bw,
                              sbik_real *low)
{
    sbik_real l2;
    *low = 0;
    sbik_real inv2 = inverse_of(k, ld, Lt, bw->X, &bw->c, &l2);
    if (!(inv2 > 0 && inv2 <= SBIK_REAL_MAX && l2 <= SBIK_REAL_MAX)) return 0;
    sbik_real inv = sbik_sqrt(inv2);
    bw->inv = inv;
    bw->delta = 4 * (sbik_real)(k + n) * SBIK_REAL_EPSILON * (sbik_sqrt(l2) * inv);
    if (!(bw->delta <= SBIK_R(0.25))) return 0;
    *low = (1 - bw->delta) / inv;
    return 1;
}

/* [*low, *high] from the Gram's norm and the estimate; [0,
 * SBIK_REAL_MAX] (true of any matrix) where no bound is claimed. */
static LQ_INLINE void interval_of(int k, int ld, int n, const sbik_real *Lt, sbik_real *low,
                                  sbik_real *high)
{
    /* (all set where read; gcc -fanalyzer cannot tell. X's k x k only: an
     * initialiser of the whole would be a call of memset, 100 Cortex-M4F
     * instructions) */
    bound_work bw;
    for (int i = 0; i < k * k; i++) bw.X[i] = 0;
    bw.c = 0;
    bw.delta = bw.inv = 0;
    *high = SBIK_REAL_MAX;
    if (!bound_of(k, ld, n, Lt, &bw, low)) return;
    /* the bottom from the Gram's norm, within k^(1/4) of s_min (the bound
     * is within sqrt(k)): fewer intervals overlap, so fewer L need their
     * SVD (hold_smallest); rho's rounding, (k + 2) eps, is taken off */
    sbik_real rho = gram_ratio(k, bw.X, bw.inv);
    sbik_real gram =
        (1 - bw.delta - (sbik_real)(k + 2) * SBIK_REAL_EPSILON) / (bw.inv * sbik_sqrt(rho));
    if (gram > *low) *low = gram; /* (not where rho is 1 to rounding) */
    /* e >= ||X e_c|| >= ||X||_F / sqrt(k): normal and finite where the
     * bound is; tested all the same, so that no NaN can reach the
     * comparisons of the interval (a failed estimate claims no top) */
    sbik_real e = norm2_estimate(k, bw.X, bw.c);
    if (e > 0 && e <= SBIK_REAL_MAX) *high = (1 + bw.delta) / e;
}

/* The bound of sbik_lq_min_singular_bound for the rank-k L of the 3x7 LQ
 * (ld 3, n 7), an instance of known size for each k: every fold asks for
 * it right after its LQ. */
static LQ_INLINE sbik_real bound_of_rank_3x7(int k, const sbik_real *Lt)
{
    bound_work bw;
    sbik_real low = 0;
    switch (k) {
    case 3: (void)bound_of(3, 3, 7, Lt, &bw, &low); break;
    case 2: (void)bound_of(2, 3, 7, Lt, &bw, &low); break;
    case 1: (void)bound_of(1, 3, 7, Lt, &bw, &low); break;
    default: break;
    }
    return low;
}

static LQ_OUT_OF_LINE sbik_real bound_any(int k, int ld, int n, const sbik_real *Lt)
{
    bound_work bw;
    sbik_real low;
    (void)bound_of(k, ld, n, Lt, &bw, &low);
    return low;
}

static LQ_OUT_OF_LINE int lq_any(int rows, int n, const sbik_real *restrict W,
                                 sbik_real *restrict H, sbik_real *restrict Q,
                                 sbik_real *restrict Lt, sbik_real *restrict noise2)
{
    lq_state st;
    if (!lq_begin(&st, rows, n, W, H, Q, Lt)) return -1;
    return lq_end(&st, lq_steps_looped(&st), noise2);
}

/* The dispatch, with the 3x7 instance in it: every other size is passed
 * on (a test and a jump), the 3x7 costs no second call. The general LQ
 * and its bound are called one after the other, so that their frames
 * share the stack's depth (make stack). */
LQ_UNROLLED int sbik_lq_bounded(int rows, int n, const sbik_real *restrict W, sbik_real *restrict H,
                                sbik_real *restrict Q, sbik_real *restrict Lt,
                                sbik_real *restrict noise2, sbik_real *restrict low)
{
    if (rows != 3 || n != 7) {
        int k = lq_any(rows, n, W, H, Q, Lt, noise2);
        if (low && k >= 0) *low = k > 0 ? bound_any(k, rows, n, Lt) : 0;
        return k;
    }
    lq_state st;
    if (!lq_begin(&st, 3, 7, W, H, Q, Lt)) return -1;
    int k = lq_end(&st, lq_steps_unrolled(&st), noise2);
    if (low && k >= 0) *low = bound_of_rank_3x7(k, Lt);
    return k;
}

int sbik_lq(int rows, int n, const sbik_real *W, sbik_real *H, sbik_real *Q, sbik_real *Lt,
            sbik_real *noise2)
{
    return sbik_lq_bounded(rows, n, W, H, Q, Lt, noise2, NULL);
}

/* The full-rank 3-row L of the 3x7 LQ with its sizes known, as the LQ:
 * the bound alone (the folds take it from sbik_lq_bounded; this one
 * serves the callers of sbik_lq_min_singular_bound, the bound's cost
 * table among them), and the interval of a held factor. */
static LQ_UNROLLED sbik_real bound_3x7(const sbik_real *Lt)
{
    bound_work bw;
    sbik_real low;
    (void)bound_of(3, 3, 7, Lt, &bw, &low);
    return low;
}

static LQ_UNROLLED void interval_3x7(const sbik_real *Lt, sbik_real *low, sbik_real *high)
{
    interval_of(3, 3, 7, Lt, low, high);
}

sbik_real sbik_lq_min_singular_bound(int k, int ld, int n, const sbik_real *Lt)
{
    if (k == 3 && ld == 3 && n == 7) return bound_3x7(Lt);
    if (k < 1 || k > SBIK_MAX_TASK_ROWS || ld < k) return 0;
    return bound_any(k, ld, n, Lt);
}

static LQ_OUT_OF_LINE void interval_any(int k, int ld, int n, const sbik_real *Lt, sbik_real *low,
                                        sbik_real *high)
{
    interval_of(k, ld, n, Lt, low, high);
}

void sbik_lq_singular_interval(int k, int ld, int n, const sbik_real *Lt, sbik_real *low,
                               sbik_real *high)
{
    *low = 0;
    *high = SBIK_REAL_MAX;
    if (k == 3 && ld == 3 && n == 7) {
        interval_3x7(Lt, low, high);
    } else if (k >= 1 && k <= SBIK_MAX_TASK_ROWS && ld >= k) {
        interval_any(k, ld, n, Lt, low, high);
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
