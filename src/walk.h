/*
 * walk.h - the shared-prefix walk of reference §4 (enumerate.c's method),
 * as inline functions for the files that walk candidates: enumerate.c
 * (the paper's rules over the whole tree: the default) and method.c (the
 * lexicographic composition, selection by task errors and the bounded
 * search of reference §4.1, §5.1 and §5.2, linked only when
 * sbik_solver_enable_method asks for them). Each file compiles its own
 * instances, the rules that do not change between the candidates of a
 * step given as constants where it can: enumerate.c's instance is the
 * walk of the paper's rules alone.
 *
 * In the order a reader meets them (the candidate order is
 * solver_internal.h's sbik_tree_next): the choice (keep_if_best:
 * sbik_choose, with sbik_candidate_better of select.c), the
 * plan of a step (make_plan, with the product cache's levels), the
 * evaluation of a candidate (evaluate_fast), a level's fold
 * (analyse_fold: the closed forms, the row space, the SVD), the fold stack
 * that holds the projectors (fold_step, the one kernel), the product
 * cache, a level (walk_level) and the walk of a candidate's levels
 * (walk_from). enumerate.c's header says how the candidates are ordered
 * and shared.
 */
#ifndef SBIK_WALK_H
#define SBIK_WALK_H

#include <limits.h>
#include <string.h>
#include "solver_internal.h"
#include "svd_internal.h"
#include "rowspace_internal.h"
#include "real_math.h"
#include "vec.h"
#include "select_internal.h"
#include "compiler.h"

/* ---- 2. the choice ---- */

/* The trace ran sbik_solver_init on s (which cleared `stepping`): the step
 * can no longer mean anything, and the step's end returns SBIK_ERR_STATE.
 * Rather than test for this once per candidate in the hot loops, the loops
 * run to their end harmlessly: the tables init zeroed are made valid again
 * (every saved state a zero velocity under a projector of rank 0, as init
 * left it, which makes every later candidate share the velocity without a
 * walk; zeroed plans and tasks are rows of zeros), and what they compute
 * into the scratch is discarded. */
static void abandon_step(sbik_solver_impl *s)
{
    for (int l = 0; l <= SBIK_MAX_TASKS; l++) {
        s->scratch.prefix.saved[l].q = s->level_qdot[0];
        s->scratch.prefix.saved[l].d = s->level_qdot[0];
    }
}

/* reference §5 steps 2-4 for a candidate (sbik_choose); walking: called
 * by the shared-prefix walk (a constant at each call), whose tables are
 * repaired when the trace re-initialised the solver (the reference method
 * keeps no state between candidates). */
static SBIK_ALWAYS_INLINE void keep_if_best(sbik_solver_impl *s, int walking, int n, uint32_t mask,
                                            uint32_t key, uint32_t violated, const sbik_real *qdot,
                                            sbik_real norm2, sbik_outcome *out)
{
    sbik_choose(s, n, mask, key, violated, qdot, norm2, out, walking ? abandon_step : NULL);
}

/*
 * ---- 3. the shared-prefix method ----
 *
 * Projectors by the recursive form of reference §4, N' = N (I - W^+ W) with
 * W = J N and W^+ W = sum_j c_j v_j v_j^T, c_j = s_j g(s_j) the damped
 * gains of W's singular values and v_j its right singular vectors,
 * orthonormal: so I - W^+ W is the product of the factors I - c_j v_j
 * v_j^T, and a level's projector is the identity times the factors of
 * every fold above it, in order. The walk keeps them as a stack of
 * entries (c, v) (below, "the fold stack"): a level's projector is a depth
 * in the stack, a fold pushes its directions, and a candidate that
 * restarts at a level truncates the stack to the depth saved there. The
 * one kernel, a factor applied to a vector, gives the rows J N and the
 * velocities N y alike, exact fold or damped. These facts make it cheap:
 *
 * - The identity with single-entry rows folded (the joint limits, the
 *   usual first tasks) is diag(d), d of 0s and 1s: kept as d, not as
 *   entries, so that their folds and products take n operations.
 * - While every fold so far was undamped (each c_j 1 or 0), N is an
 *   orthogonal projector: symmetric, so N y is N^T y, the rows' product;
 *   and its rank is n minus the directions folded. At rank 0 nothing below
 *   it moves: its levels are skipped, the fold that made it is not pushed,
 *   and the candidates that differ only below it share one velocity (and
 *   evaluation).
 * - The SVD of W has closed forms for the common row counts: one row,
 *   s = ||w||, v = w / s; two rows (n > 2), one Jacobi rotation makes them
 *   orthogonal, and the rotated rows are s_j v_j. Three rows or more (and
 *   fewer than n) go through the row space (fold_by_rowspace), other
 *   shapes through the general SVD. The directions are found where they
 *   are pushed (the stack's free entries), so pushing them copies nothing.
 * - Rows with a single nonzero entry (joint limits) and velocities J_t^+
 *   sigma_ref with a single nonzero (the same tasks) make the kernel's
 *   first dot product one product.
 * - The levels every candidate walks (below the enumerated ones) take
 *   their products from a cache kept up to date by the pushes above them
 *   (the product cache, below), not from the whole stack at every leaf.
 * - A level's fold is found only if some later level contributes a
 *   nonzero velocity (a frozen task at the bottom needs none, and its
 *   singular values are then not met: report.min_singular and damped
 *   cover the folds found).
 *
 * This replaced (issue 18) per-level n x n projectors of three kinds,
 * products tracked only under orthogonal projectors, a fold kept pending
 * above the last live level and a second walk of a candidate where a
 * tracked walk met a damped fold: the stack is one representation for
 * every case, 21 % of the default double solver's memory less.
 */
static sbik_vec_shape shape_of(int n, const sbik_real *x)
{
    sbik_vec_shape shape = {SBIK_SHAPE_ZERO, 0};
    for (int i = 0; i < n; i++) {
        if (x[i] == 0) continue;
        if (shape.kind != SBIK_SHAPE_ZERO) {
            shape.kind = SBIK_SHAPE_DENSE;
            return shape;
        }
        shape.kind = SBIK_SHAPE_UNIT;
        shape.at = i;
    }
    return shape;
}

/* Whether some level after l has a velocity: then l needs its fold. */
static int later_level_moves(const sbik_prefix_plan *plan, int l)
{
    return l + 1 < plan->live_end;
}

/* The levels whose products the cache keeps (see "the product cache"):
 * from the first level every candidate walks (the head, after the last
 * enumerated one) down as far as a buffer holds their vectors, and up to
 * SBIK_CACHED_SET_LEVELS one-row levels above it. Only where a dense row
 * above the head makes its projector more than D: under joint-limit rows
 * alone a product costs n operations, less than keeping it. With more
 * decisions than SBIK_MAX_ENUMERATED (the bounded search, method.c) the
 * cache starts below the top: at the level after the last decision but K
 * (cache_start), where the walk forms its products from the whole stack
 * (walk_from), so that the decisions it spans take K + 1 buffers. */
static void plan_cache(const sbik_solver_impl *s, const sbik_tree *tree, sbik_prefix_plan *plan,
                       int lexicographic)
{
    int e = tree->nenumerated, head = e > 0 ? tree->branch_level[e - 1] + 1 : 0;
    int dense_above = 0;
    plan->cache_from = plan->cache_end = plan->cache_len = 0;
    plan->cache_start = 0;
    for (int l = 0; l < head && l < tree->nlevels; l++)
        dense_above |= plan->row_shape[l].kind == SBIK_SHAPE_DENSE;
    if (!(e > 0 && head < plan->live_end && dense_above)) return;
    int from = head, len = 0, l;
    while (from > 0 && head - from < SBIK_CACHED_SET_LEVELS &&
           s->task[tree->level_task[from - 1]].rows == 1)
        from--;
    int start = e > SBIK_MAX_ENUMERATED ? tree->branch_level[e - SBIK_MAX_ENUMERATED - 1] + 1 : 0;
    if (start > from) return; /* (K < 2: no cache beside the search's decisions) */
    for (l = from; l < plan->live_end; l++) {
        int t = tree->level_task[l];
        /* (the lexicographic composition folds every level, the last for its velocity) */
        int rows = lexicographic || later_level_moves(plan, l) ? s->task[t].rows : 0;
        int moves = plan->y_shape[l].kind != SBIK_SHAPE_ZERO;
        if (len + rows + moves > SBIK_CACHE_VECTORS) break;
        plan->cache_at[l] = len;
        for (int r = 0; r < rows; r++, len++) {
            sbik_vec_shape dense = {SBIK_SHAPE_DENSE, 0};
            plan->cache_x[len] = s->task[t].J + r * s->n;
            plan->cache_shape[len] = rows == 1 ? plan->row_shape[l] : dense;
        }
        if (moves) {
            plan->cache_x[len] = s->y[t];
            plan->cache_shape[len] = plan->y_shape[l];
            len++;
        }
    }
    plan->cache_from = from;
    plan->cache_end = l;
    plan->cache_at[l] = len;
    plan->cache_len = len;
    /* Level l writes the buffer numbered by the enumerated levels at or
     * above it. A state saved at an enumerated level E holds the buffer of
     * a level above E, whose number is below E's, and every level a
     * restart at E walks writes a number of E's or above: no walk
     * overwrites a saved buffer, and the levels between two enumerated
     * ones update one buffer in place. So the buffers number
     * SBIK_MAX_ENUMERATED + 1, not one per level (the levels above a
     * cache_start write none, and the buffer made at cache_start is 0). */
    int buffer = 0;
    for (int k = 0; k < tree->nlevels; k++) {
        buffer += tree->level_branch[k] >= 0 && k >= start;
        plan->cache_buffer[k] = buffer;
    }
    plan->cache_start = start;
}

/* The shapes of the levels' rows and velocities, and the active rows
 * sorted by shape for the validity test. lexicographic: the composition of
 * reference §4.1, where a level's velocity is what its fold makes of the
 * residual, so that every level may move (y_t is not used: zero shapes). */
static void make_plan(const sbik_solver_impl *s, const sbik_tree *tree, sbik_prefix_plan *plan,
                      int lexicographic)
{
    int n = s->n;
    plan->live_end = 0;
    for (int l = 0; l < tree->nlevels; l++) {
        const sbik_task_record *task = &s->task[tree->level_task[l]];
        sbik_vec_shape row = {SBIK_SHAPE_DENSE, 0};
        if (task->rows == 1) row = shape_of(n, task->J);
        if (row.kind == SBIK_SHAPE_ZERO) row.kind = SBIK_SHAPE_DENSE; /* the general path */
        plan->row_shape[l] = row;
        if (lexicographic) {
            sbik_vec_shape none = {SBIK_SHAPE_ZERO, 0};
            plan->y_shape[l] = none;
            plan->live_end = l + 1;
            continue;
        }
        plan->y_shape[l] = shape_of(n, s->y[tree->level_task[l]]);
        if (plan->y_shape[l].kind != SBIK_SHAPE_ZERO) plan->live_end = l + 1;
    }
    plan_cache(s, tree, plan, lexicographic);
    plan->njoint = 0;
    plan->nunit = 0;
    plan->ndense = 0;
    for (int j = 0; j < n; j++) {
        plan->joint_coef[j] = 0;
        plan->joint_key[j] = 0;
        plan->joint_task[j] = 0;
    }
    for (int i = 0; i < tree->nactive; i++) {
        int t = tree->active_task[i];
        const sbik_real *J = s->task[t].J;
        sbik_real side = (sbik_real)s->step_side[t];
        uint32_t key = sbik_violation_bit(tree->nactive, i), task = (uint32_t)1 << t;
        sbik_vec_shape shape = shape_of(n, J);
        if (sbik_env_rate(&s->task[t]) != 0) shape.kind = SBIK_SHAPE_DENSE; /* (the plan) */
        if (shape.kind == SBIK_SHAPE_UNIT && plan->joint_task[shape.at] == 0) {
            plan->njoint++;
            plan->joint_coef[shape.at] = side * J[shape.at];
            plan->joint_key[shape.at] = key;
            plan->joint_task[shape.at] = task;
        } else if (shape.kind == SBIK_SHAPE_UNIT) {
            int u = plan->nunit++;
            plan->unit_at[u] = shape.at;
            plan->unit_coef[u] = side * J[shape.at];
            plan->unit_key[u] = key;
            plan->unit_task[u] = task;
        } else if (shape.kind == SBIK_SHAPE_DENSE) {
            int d = plan->ndense++;
            plan->dense_J[d] = J;
            plan->dense_side[d] = side;
            plan->dense_limit[d] = sbik_valid_limit(s, t);
            plan->dense_key[d] = key;
            plan->dense_task[d] = task;
        }
    }
}

/* What reference §5 reads of one candidate's velocity. */
typedef struct {
    uint32_t key, violated; /* violation key, violated task bits */
    sbik_real norm2;        /* |qdot|^2 */
} candidate_eval;

/* The violations and norm of qdot (consider() with the rows classified by
 * the plan): the first two dense rows' rates share the pass of the norm. */
static SBIK_ALWAYS_INLINE candidate_eval evaluate_fast(const sbik_solver_impl *s, int n,
                                                       const sbik_prefix_plan *plan,
                                                       const sbik_real *restrict qdot)
{
    int nd = plan->ndense;
    sbik_real vtol = s->params.vtol;
    const sbik_real *J0 = nd > 0 ? plan->dense_J[0] : qdot;
    const sbik_real *J1 = nd > 1 ? plan->dense_J[1] : qdot;
    sbik_real r0 = 0, r1 = 0;
    int joints = plan->njoint > 0;
    candidate_eval ev = {0, 0, 0};
    SBIK_UNROLL
    for (int j = 0; j < n; j++) {
        sbik_real qj = qdot[j];
        ev.norm2 += qj * qj;
        r0 += J0[j] * qj;
        r1 += J1[j] * qj;
        if (joints && !(plan->joint_coef[j] * qj <= vtol)) {
            ev.key |= plan->joint_key[j];
            ev.violated |= plan->joint_task[j];
        }
    }
    for (int u = 0; u < plan->nunit; u++) {
        if (!(plan->unit_coef[u] * qdot[plan->unit_at[u]] <= vtol)) {
            ev.key |= plan->unit_key[u];
            ev.violated |= plan->unit_task[u];
        }
    }
    if (nd > 0 && !(plan->dense_side[0] * r0 <= plan->dense_limit[0])) {
        ev.key |= plan->dense_key[0];
        ev.violated |= plan->dense_task[0];
    }
    if (nd > 1 && !(plan->dense_side[1] * r1 <= plan->dense_limit[1])) {
        ev.key |= plan->dense_key[1];
        ev.violated |= plan->dense_task[1];
    }
    for (int d = 2; d < nd; d++) {
        if (!(plan->dense_side[d] * sbik_vdot(n, plan->dense_J[d], qdot) <= plan->dense_limit[d])) {
            ev.key |= plan->dense_key[d];
            ev.violated |= plan->dense_task[d];
        }
    }
    return ev;
}

/* What a projector's singular value does to its fold: c = s g(s) is 0
 * (dropped), exactly 1 (not damped) or in (0, 1) (damped). */
typedef enum { GAIN_DROPPED, GAIN_ONE, GAIN_DAMPED } gain_kind;

/* The step's damping parameters and the squares of its thresholds, which
 * the closed forms compare with: found once per step. */
typedef struct {
    sbik_damping d;
    sbik_real drop2, eps2; /* tol^2 (tol >= SBIK_SINGULAR_MIN), eps^2 */
} fold_limits;

/* What the walk knows of the step's smallest singular value beside
 * out->met.min_singular: the smallest square of the closed forms, and the
 * held factor (in the solver, off the stack). */
typedef struct {
    sbik_real min_s2;
    sbik_held_factor *held;
} smallest_seen;

/* Within the input range (sbik_solver.h) the squares of the closed forms
 * need no scaling. Above: a projected row is at most its Jacobian row,
 * n * SBIK_INPUT_MAX^2, far inside the safe band. Below: the step's tol is
 * at least SBIK_SINGULAR_MIN, whose square is normal, and a square at or
 * below tol^2 is dropped, so 1/s and every sum of squares kept stay
 * normal and finite. */

/* The gain kind of a singular value x given against thresholds drop (tol)
 * and one (eps) in the same power: x = s with (tol, eps) for the general
 * SVD, x = s^2 with (tol^2, eps^2) for the closed forms, whose dropped
 * rows need no square root. Sets out's damped flag as sbik_pinv_times
 * does. */
static SBIK_ALWAYS_INLINE gain_kind classify_gain(const sbik_damping *d, sbik_real x,
                                                  sbik_real drop, sbik_real one, sbik_outcome *out)
{
    if (!(x > drop)) {
        out->met.damped = 1;
        return GAIN_DROPPED;
    }
    if (x >= one || d->lambda_max == 0) return GAIN_ONE;
    out->met.damped = 1;
    return GAIN_DAMPED;
}

/* Make the rows a, b (length n) orthogonal by one plane rotation, the
 * closed-form SVD of a 2-row matrix (one step of one-sided Jacobi, as in
 * svd.c, whose threshold it shares); their squared norms into a2, b2, and
 * (rot not NULL) the rotation's cosine and sine into rot[0], rot[1]: the
 * rows become (c a - s b, s a + c b). (No scaling: see classify_gain.) */
static SBIK_ALWAYS_INLINE void orthogonalise_rows(int n, sbik_real *restrict a,
                                                  sbik_real *restrict b, sbik_real *a2,
                                                  sbik_real *b2, sbik_real *rot)
{
    if (rot) {
        rot[0] = 1;
        rot[1] = 0;
    }
    sbik_real alpha = 0, beta = 0, gamma = 0;
    SBIK_UNROLL
    for (int i = 0; i < n; i++) {
        alpha += a[i] * a[i];
        beta += b[i] * b[i];
        gamma += a[i] * b[i];
    }
    *a2 = alpha;
    *b2 = beta;
    sbik_real threshold = SBIK_REAL_EPSILON * (sbik_real)n;
    /* (alpha * beta is in the safe band's square) */
    if (!(sbik_fabs(gamma) > threshold * sbik_sqrt(alpha * beta))) return;
    /* tan of the angle, the smaller root of t^2 + 2 zeta t - 1 = 0 with
     * zeta = (beta - alpha) / (2 gamma), written without the quotient zeta:
     * t = sign(zeta) |2 gamma| / (|beta - alpha| + sqrt((beta - alpha)^2 + (2 gamma)^2)). */
    sbik_real dif = beta - alpha, g2 = 2 * gamma;
    sbik_real t = sbik_fabs(g2) / (sbik_fabs(dif) + sbik_sqrt(dif * dif + g2 * g2));
    /* |t| <= 1; more only when the squares underflowed (two rows of
     * rounding noise, dropped by classify_gain): keep it finite */
    if (t > 1) t = 1;
    if ((dif < 0) != (g2 < 0)) t = -t;
    sbik_real c = 1 / sbik_sqrt(1 + t * t);
    sbik_real sn = c * t;
    if (rot) {
        rot[0] = c;
        rot[1] = sn;
    }
    alpha = 0;
    beta = 0;
    SBIK_UNROLL
    for (int i = 0; i < n; i++) {
        sbik_real x = a[i], y = b[i];
        sbik_real ra = c * x - sn * y, rb = sn * x + c * y;
        a[i] = ra;
        b[i] = rb;
        alpha += ra * ra;
        beta += rb * rb;
    }
    *a2 = alpha;
    *b2 = beta;
}

/* The gain kind with which a direction enters its fold: as its value's,
 * but whole (one) for a damped value under the lexicographic composition
 * (apply not NULL), whose projectors are exact: reference §4.1 says why. */
static SBIK_ALWAYS_INLINE gain_kind whole_fold(gain_kind kind, const sbik_real *apply)
{
    return apply && kind == GAIN_DAMPED ? GAIN_ONE : kind;
}

/* Adds vector u with its coefficient to the fold f (nothing for a dropped
 * one): one_coef where its gain is 1, damped_coef where it is damped. */
static SBIK_ALWAYS_INLINE void fold_add(sbik_fold *f, const sbik_real *u, gain_kind kind,
                                        sbik_real one_coef, sbik_real damped_coef)
{
    if (kind == GAIN_DROPPED) return;
    f->vec[f->nvec] = u;
    f->coef[f->nvec] = kind == GAIN_ONE ? one_coef : damped_coef;
    if (kind == GAIN_DAMPED) f->exact = 0;
    f->nvec++;
}

/* Whether a singular value of at least low may still lower what the step
 * reports. */
static int may_lower(const smallest_seen *seen, sbik_real low, const sbik_outcome *out)
{
    return low < out->met.min_singular && low * low < seen->min_s2;
}

/* The smallest singular value of the full-rank L (L^T in Lt, rows x rows)
 * by the SVD of reference §2, into out: what the SVD of W reports, to its
 * accuracy. */
static void report_smallest_of(sbik_solver_impl *s, int rows, const sbik_real *Lt,
                               sbik_outcome *out)
{
    sbik_status st = sbik_svd_factor(rows, rows, Lt, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->met.not_converged = 1;
    if (SBIK_FAILED(st)) return; /* cannot happen: L is finite and in range */
    for (int j = 0; j < rows; j++) {
        if (s->svd.s[j] < out->met.min_singular) out->met.min_singular = s->svd.s[j];
    }
}

/*
 * An undamped fold's full-rank L, whose smallest singular value lies in
 * [low, high] (sbik_lq_singular_interval) and may be the step's least: only that value is wanted (the
 * fold is Q's rows either way), and most such L are beaten by a later
 * candidate's, which folds more rows above. So one L is held, its SVD put
 * off: a new one whose interval lies above the held one's cannot be the
 * least and is forgotten, one below replaces it, and where they overlap
 * the new one's SVD runs now and the held one stays while it may still be
 * the least. finish_smallest runs the held one's SVD at the step's end.
 * The step reports the value it reported with every such SVD run at once:
 * the least L is SVD'd, or beaten by one that is.
 */
static void hold_smallest(sbik_solver_impl *s, int rows, const sbik_real *Lt, smallest_seen *seen,
                          sbik_outcome *out)
{
    sbik_held_factor *h = seen->held;
    sbik_real low, high;
    sbik_lq_singular_interval(rows, rows, s->n, Lt, &low, &high);
    if (h->held && low >= h->high) return;
    if (h->held && h->low < high) {
        report_smallest_of(s, rows, Lt, out);
        h->held = may_lower(seen, h->low, out);
        return;
    }
    h->held = 1;
    h->rows = rows;
    h->low = low;
    h->high = high;
    memcpy(h->Lt, Lt, (size_t)(rows * rows) * sizeof *Lt);
}

/* The held L's SVD, where it may still lower the step's least value. */
static void finish_smallest(sbik_solver_impl *s, const smallest_seen *seen, sbik_outcome *out)
{
    const sbik_held_factor *h = seen->held;
    if (h->held && may_lower(seen, h->low, out)) report_smallest_of(s, h->rows, h->Lt, out);
}

/*
 * W^+ r = Q^T z for the undamped row-space fold P W = L Q of rank k, from
 * P r (placed, rows): z = L^-1 P r by forward substitution where L has
 * full rank (L_ja is Lt[a rows + j]); for k < rows, the least-squares
 * solution of M z = P r with M = L's first k columns (rows x k, full
 * column rank: the rows past k are W's rows within rounding of the span
 * of the others), by modified Gram-Schmidt on M's columns, M = U R, z =
 * R^-1 U^T P r. Singular values of M are at least those of L's leading
 * k x k block, which the fold's bound shows undamped.
 */
static SBIK_NOINLINE void rowspace_apply(int rows, int k, const sbik_real *Lt,
                                         const sbik_real *placed, sbik_real *z)
{
    if (k == rows) {
        for (int j = 0; j < k; j++) {
            sbik_real acc = placed[j];
            for (int a = 0; a < j; a++) acc -= Lt[a * rows + j] * z[a];
            z[j] = acc / Lt[j * rows + j];
        }
        return;
    }
    sbik_real U[SBIK_MAX_TASK_ROWS][SBIK_MAX_TASK_ROWS], R[SBIK_MAX_TASK_ROWS][SBIK_MAX_TASK_ROWS];
    for (int a = 0; a < k; a++)
        for (int j = 0; j < rows; j++) U[a][j] = Lt[a * rows + j];
    for (int a = 0; a < k; a++) {
        sbik_real norm = sbik_sqrt(sbik_vdot(rows, U[a], U[a]));
        R[a][a] = norm;
        for (int j = 0; j < rows; j++) U[a][j] /= norm;
        for (int b = a + 1; b < k; b++) {
            sbik_real c = sbik_vdot(rows, U[a], U[b]);
            R[a][b] = c;
            for (int j = 0; j < rows; j++) U[b][j] -= c * U[a][j];
        }
    }
    for (int a = k - 1; a >= 0; a--) {
        sbik_real acc = sbik_vdot(rows, U[a], placed);
        for (int b = a + 1; b < k; b++) acc -= R[a][b] * z[b];
        z[a] = acc / R[a][a];
    }
}

/*
 * The damped fold of a rank-deficient row-space W = P^T M Q (rank k <
 * rows, M = L's first k columns, rows x k) and W^+ r, for the
 * lexicographic composition: by the SVD of the small M = U S V^T (k
 * columns, where L^T's SVD would rotate rows), W's right singular
 * vectors Q^T V's columns, its left ones P^T U's, so that W^+ r =
 * sum_j g(s_j) (Q^T v_j) (u_j . P r); the fold, exact (the composition's
 * projector), Q's rows with the sum spread over them where no value is
 * dropped.
 */
static SBIK_NOINLINE int fold_of_columns(sbik_solver_impl *s, const sbik_damping *d, int rows,
                                         int k, const sbik_real *Lt, const sbik_real *Q,
                                         sbik_real *H, const sbik_real *placed, sbik_fold *f,
                                         sbik_outcome *out, sbik_real *apply)
{
    int n = s->n;
    sbik_real M[SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS];
    for (int j = 0; j < rows; j++)
        for (int a = 0; a < k; a++) M[j * k + a] = Lt[a * rows + j];
    sbik_status st = sbik_svd_factor(rows, k, M, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->met.not_converged = 1;
    if (SBIK_FAILED(st)) return 0; /* cannot happen: M is finite and in range */
    int kept = 0;
    for (int j = 0; j < k; j++) {
        sbik_real sv = s->svd.s[j];
        if (sv < out->met.min_singular) out->met.min_singular = sv;
        kept += classify_gain(d, sv, d->tol, d->eps, out) != GAIN_DROPPED;
    }
    for (int a = 0; kept == k && a < k; a++) apply[a] = 0;
    for (int j = 0; j < k; j++) {
        sbik_real sv = s->svd.s[j];
        gain_kind kind = classify_gain(d, sv, d->tol, d->eps, out);
        if (kind == GAIN_DROPPED) continue;
        sbik_real fraction = kind == GAIN_DAMPED ? sbik_damping_fraction(d, sv) : 0;
        sbik_real along = (kind == GAIN_ONE ? 1 : fraction) / sv *
                          sbik_vdot(rows, sbik_svd_ucol(&s->svd, j), placed);
        const sbik_real *v = sbik_svd_vcol(&s->svd, j);
        if (kept == k) {
            for (int a = 0; a < k; a++) apply[a] += along * v[a];
            continue;
        }
        sbik_real *u = H + j * n;
        sbik_lq_map(k, n, Q, v, u);
        apply[f->nvec] = along;
        fold_add(f, u, GAIN_ONE, 1, fraction);
    }
    if (kept == k) {
        for (int j = 0; j < k; j++) {
            f->vec[j] = Q + j * n;
            f->coef[j] = 1;
        }
        f->nvec = k;
    }
    return 1;
}

/*
 * The fold of a wide W (3 <= rows < n, row-major), with Q (rows x n) into
 * the fold stack's free entries (slots), by its row space
 * (rowspace.c, reference §4): P W = L Q, Q's rows orthonormal, W's
 * singular values L's, the k rows found within rounding of the span of
 * the others zero singular values (dropped, when tol shows it). Where the
 * bound of L's smallest singular value shows the k others undamped, the
 * fold is Q's k rows with coefficient 1 (W^+ W = Q^T Q) and no SVD runs
 * (where the fold may lower the step's smallest singular value, L is
 * held for that value: hold_smallest); otherwise
 * the SVD of the small L^T, its values classified as W's would be, and the
 * vectors Q^T u_j (Q's rows again when all are undamped). Returns 0 (f
 * untouched) where the LQ cannot be trusted at W's scale or the rounding
 * rows cannot be shown dropped: the caller then takes the SVD of W.
 * residual, apply: as analyse_fold's (NULL: W^+ W alone). W^+ residual is
 * Q^T L^-1 P residual where every value is undamped and L has full rank;
 * otherwise it takes L's SVD (L = V S U^T from that of L^T: W's left
 * singular vectors are P^T V's columns).
 */
/* (out of line: kept out of the walk it would crowd, registers and code) */
static SBIK_NOINLINE int fold_by_rowspace(sbik_solver_impl *s, const sbik_damping *d, int rows,
                                          const sbik_real *W, sbik_real *slots, smallest_seen *seen,
                                          sbik_fold *f, sbik_outcome *out,
                                          const sbik_real *residual, sbik_real *apply)
{
    int n = s->n, place_row[SBIK_MAX_TASK_ROWS];
    sbik_real *Q = slots, *H = s->scratch.prefix.rows_work, *Lt = H + rows * n, noise2, low;
    /* (rows above SBIK_MAX_TASK_ROWS cannot come: said, so that the
     * compiler bounds the loops over placed[] at small limits too) */
    if (rows >= n || rows > SBIK_MAX_TASK_ROWS) return 0;
    int k = sbik_lq_bounded(rows, n, W, H, Q, Lt, &noise2, &low, apply ? place_row : NULL);
    if (k < 0 || !(noise2 <= d->tol * d->tol)) return 0;
    if (k == 0) low = d->eps; /* nothing to damp */
    if (k < rows) {           /* the rounding rows: zero singular values, dropped */
        out->met.min_singular = 0;
        out->met.damped = 1;
    }
    /* the residual in L's order of rows, P residual */
    sbik_real placed[SBIK_MAX_TASK_ROWS];
    for (int j = 0; apply && j < rows; j++) placed[j] = residual[place_row[j]];
    /* (low >= eps first: the common case, with no call) */
    if (low >= d->eps || !sbik_damping_acts(d, low)) {
        /* (k < rows set the least to 0, which nothing lowers) */
        if (k == rows && may_lower(seen, low, out)) hold_smallest(s, rows, Lt, seen, out);
        /* (f is empty: analyse_fold) */
        for (int j = 0; j < k; j++) {
            f->vec[j] = Q + j * n;
            f->coef[j] = 1;
        }
        f->nvec = k;
        if (apply) rowspace_apply(rows, k, Lt, placed, apply);
        return 1;
    }
    if (apply && k < rows) return fold_of_columns(s, d, rows, k, Lt, Q, H, placed, f, out, apply);
    sbik_status st = sbik_svd_factor(rows, rows, Lt, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->met.not_converged = 1;
    if (SBIK_FAILED(st)) return 0; /* cannot happen: L is finite and in range */
    /* the rows past k were taken as zero: L has rank k, its values past k
     * are 0 (whatever rounding the Jacobi left there) */
    for (int j = k; j < rows; j++) s->svd.s[j] = 0;
    /* ones: the values whose directions the fold takes whole (undamped;
     * under the lexicographic composition every one kept: its projector
     * is exact, apply below) */
    int ones = 0;
    for (int j = 0; j < rows; j++) {
        sbik_real sv = s->svd.s[j];
        if (sv < out->met.min_singular) out->met.min_singular = sv;
        gain_kind kind = classify_gain(d, sv, d->tol, d->eps, out);
        ones += kind == GAIN_ONE || (apply && kind == GAIN_DAMPED);
    }
    for (int j = 0; apply && ones == k && j < k; j++) apply[j] = 0;
    for (int j = 0; j < rows; j++) {
        sbik_real sv = s->svd.s[j];
        gain_kind kind = classify_gain(d, sv, d->tol, d->eps, out);
        sbik_real *v = ones == k ? Q + j * n : H + j * n;
        if (ones < k && kind != GAIN_DROPPED) sbik_lq_map(k, n, Q, sbik_svd_ucol(&s->svd, j), v);
        sbik_real fraction = kind == GAIN_DAMPED ? sbik_damping_fraction(d, sv) : 0;
        if (apply && kind != GAIN_DROPPED) {
            /* g(s) (v_j . P r): along Q^T u_j, or (every value undamped)
             * spread over Q's rows by u_j */
            sbik_real along = (kind == GAIN_ONE ? 1 : fraction) / sv *
                              sbik_vdot(rows, sbik_svd_vcol(&s->svd, j), placed);
            const sbik_real *u = sbik_svd_ucol(&s->svd, j);
            if (ones == k) {
                for (int a = 0; a < k; a++) apply[a] += along * u[a];
            } else {
                apply[f->nvec] = along;
            }
        }
        fold_add(f, v, whole_fold(kind, apply), 1, fraction);
    }
    return 1;
}

/* Whether a fold of rows x n takes the closed forms, which turn its rows
 * in place. */
static int closed_form(int rows, int n)
{
    return rows <= 2 && rows < n;
}

/* The fold of a level from its rows W = J N (rows x n: in slots, the fold
 * stack's free entries, for the closed forms, which turn them there; else
 * in the walk's rows or the cache): its singular values (recorded in out;
 * the smallest square of the closed forms and a held L in *seen) and W^+
 * W into f. The directions live in slots, the walk's rows_work or s->svd
 * until the fold is pushed. The closed forms for one and two rows are
 * chosen here. */
static SBIK_ALWAYS_INLINE void analyse_fold(sbik_solver_impl *s, int n, const fold_limits *lim,
                                            int rows, const sbik_real *W, sbik_real *slots,
                                            sbik_fold *f, smallest_seen *seen, sbik_outcome *out,
                                            const sbik_real *residual, sbik_real *apply)
{
    const sbik_damping *d = &lim->d;
    f->nvec = 0;
    f->exact = 1;

    if (closed_form(rows, n)) {
        /* Closed forms: the (rotated) rows are s_j v_j, coef c_j / s_j^2;
         * W = R^T (the rotated rows), so W^+ r takes the coefficient of
         * each times (R r)_j: g(s_j) / s_j (s_j v_j) (R r)_j. */
        sbik_real norm2[2] = {0, 0}; /* (all set below; gcc -fanalyzer cannot tell) */
        sbik_real rot[2], turned[2];
        if (rows == 2) {
            orthogonalise_rows(n, slots, slots + n, &norm2[0], &norm2[1], apply ? rot : NULL);
            if (apply) {
                turned[0] = rot[0] * residual[0] - rot[1] * residual[1];
                turned[1] = rot[1] * residual[0] + rot[0] * residual[1];
            }
        } else {
            norm2[0] = sbik_vdot(n, slots, slots);
            if (apply) turned[0] = residual[0];
        }
        for (int r = 0; r < rows; r++) {
            /* rows <= 2 (closed_form), which clang's analyzer does not see */
            sbik_real s2 = norm2[r]; /* NOLINT(clang-analyzer-core.uninitialized.Assign) */
            if (s2 < seen->min_s2) seen->min_s2 = s2;
            gain_kind kind = classify_gain(d, s2, lim->drop2, lim->eps2, out);
            sbik_real damped =
                kind == GAIN_DAMPED ? sbik_damping_fraction(d, sbik_sqrt(s2)) / s2 : 0;
            if (apply && kind != GAIN_DROPPED)
                apply[f->nvec] = (kind == GAIN_ONE ? 1 / s2 : damped) * turned[r];
            fold_add(f, slots + r * n, whole_fold(kind, apply), 1 / s2, damped);
        }
        return;
    }

    if (fold_by_rowspace(s, d, rows, W, slots, seen, f, out, residual, apply)) return;
    sbik_status st = sbik_svd_factor(rows, n, W, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->met.not_converged = 1;
    if (SBIK_FAILED(st)) return; /* cannot happen: sizes, finiteness and range are checked */
    for (int j = 0; j < s->svd.cols; j++) {
        sbik_real sv = s->svd.s[j];
        if (sv < out->met.min_singular) out->met.min_singular = sv;
        gain_kind kind = classify_gain(d, sv, d->tol, d->eps, out);
        sbik_real damped = kind == GAIN_DAMPED ? sbik_damping_fraction(d, sv) : 0;
        /* W^+ r = sum_j g(s_j) v_j (u_j . r) */
        if (apply && kind != GAIN_DROPPED)
            apply[f->nvec] = (kind == GAIN_ONE ? 1 : damped) / sv *
                             sbik_vdot(rows, sbik_svd_ucol(&s->svd, j), residual);
        fold_add(f, sbik_svd_vcol(&s->svd, j), whole_fold(kind, apply), 1, damped);
    }
}

/*
 * ---- the fold stack ----
 *
 * A level's projector is N = D (I - c_0 u_0 u_0^T) ... (I - c_m-1 u_m-1
 * u_m-1^T) (sbik_level_state): the entries e < depth of the walk's
 * entry_u and entry_c, pushed by the folds of the levels above it in
 * order (a fold's directions are
 * orthonormal, so its factor I - sum_j c_j u_j u_j^T is the product of
 * its entries'), and D = diag(d). Products with N^T, which the rows J N
 * are (N^T J^T), take D and then the factors in push order; products with
 * N take them in the other order, but where N is an orthogonal projector
 * (every fold undamped) it is symmetric, and then N y is N^T y too. Either
 * way one kernel, fold_step, over the entries, each dot taken with what
 * the factors before it left (modified Gram-Schmidt's order: what is left
 * along a folded direction is the rounding of one step, not of the whole
 * product).
 */

/* One factor: out = in - c (u . in) u, c = c_j / |u|^2 (sbik_fold), cu =
 * c u (scaled_entry: once per entry where one factor applies to several
 * vectors); ins the shape of in (a unit in makes the dot one product).
 * Grouped as (c u_i) (u . in): |c u_i| <= 1 / |u| and |u . in| <= |u| |in|, so no
 * product leaves in's range, whatever |u| (tol at the least), where c (u
 * . in) ~ |in| / |u| can overflow in float; and c u_i carries the
 * rounding of c, which with u as the fold found it (a row, not scaled to
 * 1) leaves along u less of what a factor takes out (on a 7-joint arm
 * with 7 set tasks, a third fewer row-space folds find a rank in doubt
 * and take an SVD of L). (out may be in.) */
/* GCC (12, -O2) warns that cu may be used uninitialised where the walk
 * for a run-time n inlines this at SBIK_MAX_JOINTS of 2 to 8: it cannot see
 * that every caller's scaled_entry wrote the n entries read here. Zeroing
 * cu costs the 7-joint walk about 1 % of its instructions, so the one false
 * warning is silenced here instead, on this function alone. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
static SBIK_ALWAYS_INLINE void fold_step(int n, const sbik_real *restrict cu,
                                         const sbik_real *restrict u, const sbik_real *in,
                                         sbik_vec_shape ins, sbik_real *out)
{
    sbik_real dot = ins.kind == SBIK_SHAPE_UNIT ? u[ins.at] * in[ins.at] : sbik_vdot(n, u, in);
    SBIK_UNROLL
    for (int i = 0; i < n; i++) out[i] = in[i] - cu[i] * dot;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/* cu = c u for entry e, fold_step's first vector. */
static SBIK_ALWAYS_INLINE void scaled_entry(int n, const sbik_prefix_scratch *fs, int e,
                                            sbik_real *restrict cu)
{
    sbik_real c = fs->entry_c[e];
    const sbik_real *u = fs->entry_u + e * n;
    SBIK_UNROLL
    for (int i = 0; i < n; i++) cu[i] = c * u[i];
}

/* out = N^T x, or N x (backward) for the projector of state st, x of
 * shape xs (not zero). */
static SBIK_ALWAYS_INLINE void times_projector(int n, const sbik_prefix_scratch *fs,
                                               const sbik_level_state *st, int backward,
                                               const sbik_real *restrict x, sbik_vec_shape xs,
                                               sbik_real *restrict out)
{
    const sbik_real *d = st->d;
    if (xs.kind == SBIK_SHAPE_UNIT) {
        SBIK_UNROLL
        for (int i = 0; i < n; i++) out[i] = 0;
        out[xs.at] = d[xs.at] * x[xs.at];
    } else {
        SBIK_UNROLL
        for (int i = 0; i < n; i++) out[i] = d[i] * x[i];
    }
    /* (D commutes with every factor: each u lies in D's range) */
    for (int k = 0; k < st->depth; k++) {
        int e = backward ? st->depth - 1 - k : k;
        sbik_real cu[SBIK_MAX_JOINTS];
        scaled_entry(n, fs, e, cu);
        fold_step(n, cu, fs->entry_u + e * n, out, xs, out);
        xs.kind = SBIK_SHAPE_DENSE;
    }
}

/*
 * ---- the product cache ----
 *
 * Every candidate walks the head (the level after the last enumerated
 * one) and the levels after it, and computing their products at every
 * leaf costs depth x 4n per vector, while the folds above change N only
 * by the entries they push. So the products of those levels' vectors (and
 * of up to SBIK_CACHED_SET_LEVELS one-row levels above the head, visited
 * half and a quarter as often) are kept along the prefix: each push at
 * level l applies its new entries to the cached products of the levels
 * after l, 4n operations per vector and entry, shared by every candidate
 * below. The products are N^T x, whose factors come in push order, so an
 * update takes the kernel's own steps in its order from where the cache
 * stood: a cached product is the kernel's to the bit, and the cache
 * changes no result. A cached velocity N y is read only while N is
 * symmetric; under a damped fold's general N the level takes N y by the
 * kernel (the rows stay cached).
 */

/* The cached products of the levels after l, from st->cache into the
 * buffer of level l, once st's projector has its new entries from depth
 * m0 on (or its new D, at depth 0: the products are D x afresh). */
static SBIK_ALWAYS_INLINE void update_cache(int n, sbik_prefix_scratch *fs, int l, int m0,
                                            sbik_level_state *st)
{
    const sbik_prefix_plan *plan = &fs->plan;
    if (!st->cache || l + 1 >= plan->cache_end) return;
    int first = l + 1 > plan->cache_from ? plan->cache_at[l + 1] : 0;
    sbik_real *to = fs->cache[plan->cache_buffer[l]];
    const sbik_real *from = st->cache;
    st->cache = to;
    if (st->depth == 0) {
        for (int v = first; v < plan->cache_len; v++)
            times_projector(n, fs, st, 0, plan->cache_x[v], plan->cache_shape[v], to + v * n);
        return;
    }
    /* entry by entry, each over every vector: a walk for a constant n
     * keeps the entry in registers; only a first entry (e = 0) meets the
     * vectors' shapes, which times_projector's first step reads too */
    sbik_vec_shape dense = {SBIK_SHAPE_DENSE, 0};
    for (int e = m0; e < st->depth; e++) {
        const sbik_real *in = (e == m0 ? from : to) + first * n, *u = fs->entry_u + e * n;
        sbik_real *out = to + first * n, cu[SBIK_MAX_JOINTS];
        scaled_entry(n, fs, e, cu);
        for (int v = first; v < plan->cache_len; v++, in += n, out += n)
            fold_step(n, cu, u, in, e > 0 ? dense : plan->cache_shape[v], out);
    }
}

/* The fold f of level l (row: its row shape) pushed onto st's stack: N'
 * = N (I - sum_j c_j u_j u_j^T); the cache follows. The exact fold of a
 * joint-limit row on N = D zeroes its entry of d (a D of its own, the
 * walk's diag[l + 1]: the states saved above l keep theirs) and pushes
 * nothing. */
static SBIK_ALWAYS_INLINE void push_fold(sbik_solver_impl *s, int n, int l, sbik_vec_shape row,
                                         const sbik_fold *f, sbik_level_state *st)
{
    sbik_prefix_scratch *fs = &s->scratch.prefix;
    int m0 = st->depth;
    if (st->depth == 0 && f->exact && row.kind == SBIK_SHAPE_UNIT) {
        sbik_real *d = fs->diag[l + 1];
        for (int i = 0; i < n; i++) d[i] = st->d[i];
        d[row.at] = 0;
        st->d = d;
        st->rank -= f->nvec;
        update_cache(n, fs, l, m0, st);
        return;
    }
    /* (a direction may be in its entry already, or in a later one: the
     * fold's rows were found in the free entries) */
    for (int j = 0; j < f->nvec; j++) {
        const sbik_real *v = f->vec[j];
        sbik_real *u = fs->entry_u + (m0 + j) * n;
        if (v != u) {
            SBIK_UNROLL
            for (int i = 0; i < n; i++) u[i] = v[i];
        }
        fs->entry_c[m0 + j] = f->coef[j];
    }
    st->depth += f->nvec;
    /* the rank is known while N is an orthogonal projector; a damped fold
     * leaves it general */
    if (st->orthogonal && f->exact) {
        st->rank -= f->nvec;
    } else {
        st->orthogonal = 0;
        st->rank = n;
    }
    update_cache(n, fs, l, m0, st);
}

/* q_out = st->q + N y, y of shape ys (not zero); Ny: N y where the cache
 * has it (read while N is symmetric), or NULL. Under N = D alone it is
 * one pass (or, for a unit y, one entry). */
static SBIK_ALWAYS_INLINE void add_velocity(int n, const sbik_prefix_scratch *fs,
                                            const sbik_level_state *st, const sbik_real *Ny,
                                            const sbik_real *restrict y, sbik_vec_shape ys,
                                            sbik_real *restrict q_out)
{
    const sbik_real *q_in = st->q;
    if (Ny && st->orthogonal) {
        SBIK_UNROLL
        for (int i = 0; i < n; i++) q_out[i] = Ny[i] + q_in[i];
    } else if (st->depth > 0) {
        times_projector(n, fs, st, !st->orthogonal, y, ys, q_out);
        SBIK_UNROLL
        for (int i = 0; i < n; i++) q_out[i] += q_in[i];
    } else if (ys.kind == SBIK_SHAPE_UNIT) {
        SBIK_UNROLL
        for (int i = 0; i < n; i++) q_out[i] = q_in[i];
        q_out[ys.at] += st->d[ys.at] * y[ys.at];
    } else {
        SBIK_UNROLL
        for (int i = 0; i < n; i++) q_out[i] = st->d[i] * y[i] + q_in[i];
    }
}

/* ---- the walk ---- */

/* The walk of one step over its candidates: what every level reads. */
typedef struct {
    sbik_solver_impl *s;
    const sbik_tree *tree;
    const sbik_prefix_plan *plan;
    fold_limits lim;
    smallest_seen seen; /* the closed forms' smallest square, a held L */
    sbik_outcome *out;
    const sbik_real *qdot; /* the last candidate's velocity (the search's: method_walk_def.h) */
} prefix_walk;

/* The rows W = J N of level l (task): where the closed forms turn them
 * (the free entries slots, where they stay), or where they are (the
 * cache: cached), or in the scratch. */
static SBIK_ALWAYS_INLINE const sbik_real *level_rows(sbik_solver_impl *s, int n,
                                                      const sbik_level_state *st,
                                                      const sbik_task_record *task,
                                                      sbik_vec_shape row, const sbik_real *cached,
                                                      sbik_real *slots)
{
    int rows = task->rows;
    const sbik_real *W = cached;
    if (!cached || closed_form(rows, n)) {
        sbik_real *to = closed_form(rows, n) ? slots : s->scratch.prefix.rows;
        if (cached) {
            for (int i = 0; i < rows * n; i++) to[i] = cached[i];
        } else {
            for (int r = 0; r < rows; r++)
                times_projector(n, &s->scratch.prefix, st, 0, task->J + r * n, row, to + r * n);
        }
        W = to;
    }
    return W;
}

/*
 * An included level by the lexicographic composition (reference §4.1):
 * q' = q + W^+ (sigma_ref - J q) with W = J N and §2's damping law on W,
 * which the fold of W gives as it gives W^+ W (analyse_fold's apply); then
 * the fold pushed when a level follows. Every level may move (the residual
 * is what the levels above left of the task, whatever its reference), so
 * the last level takes its fold too, for its velocity. Under an orthogonal
 * projector of rank 0, W is zero and the level moves nothing.
 */
static SBIK_ALWAYS_INLINE void walk_level_lexicographic(prefix_walk *w, int n, int l,
                                                        sbik_level_state *st)
{
    sbik_solver_impl *s = w->s;
    const sbik_prefix_plan *plan = w->plan;
    int t = w->tree->level_task[l];
    const sbik_task_record *task = &s->task[t];
    if (st->rank == 0) return;
    const sbik_real *cached = st->cache && l >= plan->cache_from && l < plan->cache_end
                                  ? st->cache + plan->cache_at[l] * n
                                  : NULL;
    sbik_vec_shape row = plan->row_shape[l];
    int rows = task->rows;
    /* the residual: what the levels above left of the task's reference */
    sbik_real residual[SBIK_MAX_TASK_ROWS], apply[SBIK_MAX_TASK_ROWS];
    for (int r = 0; r < rows; r++) {
        const sbik_real *J = task->J + r * n;
        sbik_real rate =
            row.kind == SBIK_SHAPE_UNIT ? J[row.at] * st->q[row.at] : sbik_vdot(n, J, st->q);
        residual[r] = s->sigma_ref[t][r] - rate;
    }
    sbik_real *slots = s->scratch.prefix.entry_u + st->depth * n;
    const sbik_real *W = level_rows(s, n, st, task, row, cached, slots);
    sbik_fold *f = &s->scratch.prefix.fold;
    analyse_fold(s, n, &w->lim, rows, W, slots, f, &w->seen, w->out, residual, apply);
    /* every direction dropped: W^+ = 0, and N (I - 0) = N */
    if (f->nvec == 0) return;
    sbik_real *q_next = s->level_qdot[l + 1];
    const sbik_real *q = st->q;
    SBIK_UNROLL
    for (int i = 0; i < n; i++) q_next[i] = q[i];
    for (int j = 0; j < f->nvec; j++) {
        const sbik_real *v = f->vec[j];
        sbik_real a = apply[j];
        SBIK_UNROLL
        for (int i = 0; i < n; i++) q_next[i] += a * v[i];
    }
    st->q = q_next;
    if (l + 1 >= w->tree->nlevels) return; /* no level below: no fold to push */
    if (st->orthogonal && f->exact && f->nvec == st->rank) {
        st->rank = 0;
        return;
    }
    push_fold(s, n, l, row, f, st);
}

/* The fold of a one-row level (the closed form: 1 < n) pushed straight
 * onto st's stack, as analyse_fold and push_fold would push it but without
 * the fold's record: W = J N into the stack's free entry (level_rows),
 * |W|^2 = W . W, and where its gain is one the entry (W, 1 / |W|^2), or
 * (rank 1 before it) the projector of rank 0 that walk_level would make.
 * A row with one nonzero entry (a joint limit's, at row.at) under N = D
 * is not formed: W = d_at J_at e_at, |W|^2 = (d_at J_at)^2 to the bit (the
 * row's other products are zeros, which add nothing to the sum), and its
 * exact fold zeroes d_at (push_fold's D). Dropped, the fold is empty.
 * Returns 0 for a damped value, having changed nothing but the free
 * entry: the general path then takes the level. */
static SBIK_ALWAYS_INLINE int fold_one_row(prefix_walk *w, int n, int l,
                                           const sbik_task_record *task, sbik_vec_shape row,
                                           const sbik_real *cached, sbik_level_state *st)
{
    sbik_prefix_scratch *fs = &w->s->scratch.prefix;
    const fold_limits *lim = &w->lim;
    int joint = row.kind == SBIK_SHAPE_UNIT && st->depth == 0;
    sbik_real *slot = fs->entry_u + st->depth * n, s2;
    if (joint) {
        sbik_real x = st->d[row.at] * task->J[row.at];
        s2 = x * x;
    } else {
        level_rows(w->s, n, st, task, row, cached, slot);
        s2 = sbik_vdot(n, slot, slot);
    }
    int dropped = !(s2 > lim->drop2);
    if (!dropped && !(s2 >= lim->eps2 || lim->d.lambda_max == 0)) return 0;
    if (s2 < w->seen.min_s2) w->seen.min_s2 = s2;
    if (dropped) { /* (classify_gain) */
        w->out->met.damped = 1;
        return 1;
    }
    if (st->orthogonal && st->rank == 1) {
        st->rank = 0; /* (walk_level) */
        return 1;
    }
    int m0 = st->depth;
    if (joint) {
        sbik_real *d = fs->diag[l + 1];
        for (int i = 0; i < n; i++) d[i] = st->d[i];
        d[row.at] = 0;
        st->d = d;
    } else {
        fs->entry_c[m0] = 1 / s2;
        st->depth++;
    }
    if (st->orthogonal) st->rank -= 1;
    update_cache(n, fs, l, m0, st);
    return 1;
}

/* The fold of a two-row level (the closed form: 2 < n) pushed straight
 * onto st's stack where both of its values have a gain of one, as
 * analyse_fold and push_fold would push it: the rows W = J N into the
 * stack's two free entries, turned orthogonal there (orthogonalise_rows),
 * the entries (u_j, 1 / |u_j|^2) of the rows not dropped, or (as many as
 * the rank before it) the projector of rank 0 that walk_level would make.
 * Returns 0 where a value is damped, having changed nothing but the free
 * entries: the general path then takes the level. */
static SBIK_ALWAYS_INLINE int fold_two_rows(prefix_walk *w, int n, int l,
                                            const sbik_task_record *task, sbik_vec_shape row,
                                            const sbik_real *cached, sbik_level_state *st)
{
    sbik_prefix_scratch *fs = &w->s->scratch.prefix;
    const fold_limits *lim = &w->lim;
    int m0 = st->depth;
    sbik_real *slots = fs->entry_u + m0 * n, a2, b2;
    level_rows(w->s, n, st, task, row, cached, slots);
    orthogonalise_rows(n, slots, slots + n, &a2, &b2, NULL);
    int one = lim->d.lambda_max == 0, keep_a = a2 > lim->drop2, keep_b = b2 > lim->drop2;
    if ((keep_a && !(one || a2 >= lim->eps2)) || (keep_b && !(one || b2 >= lim->eps2))) return 0;
    if (a2 < w->seen.min_s2) w->seen.min_s2 = a2;
    if (b2 < w->seen.min_s2) w->seen.min_s2 = b2;
    int kept = keep_a + keep_b;
    if (kept < 2) w->out->met.damped = 1; /* (classify_gain) */
    if (st->orthogonal && kept == st->rank) {
        st->rank = 0; /* (walk_level) */
        return 1;
    }
    if (kept == 0) return 1;
    if (!keep_a) { /* (push_fold: the direction into the first free entry) */
        SBIK_UNROLL
        for (int i = 0; i < n; i++) slots[i] = slots[n + i];
    }
    fs->entry_c[m0] = 1 / (keep_a ? a2 : b2);
    if (kept == 2) fs->entry_c[m0 + 1] = 1 / b2;
    st->depth += kept;
    if (st->orthogonal) st->rank -= kept;
    update_cache(n, fs, l, m0, st);
    return 1;
}

/* An included level: its velocity q + N y, then (when a later level
 * moves) its fold pushed. Under an orthogonal projector of rank 0 (the
 * rows above span every joint) the level and all below it have nothing
 * left to move: N is zero but for rounding, so they add nothing and fold
 * nothing. lexicographic: walk_level_lexicographic instead. */
static SBIK_ALWAYS_INLINE void walk_level(prefix_walk *w, int n, int l, sbik_level_state *st,
                                          int lexicographic)
{
    if (lexicographic) {
        walk_level_lexicographic(w, n, l, st);
        return;
    }
    sbik_solver_impl *s = w->s;
    const sbik_prefix_plan *plan = w->plan;
    int t = w->tree->level_task[l];
    const sbik_task_record *task = &s->task[t];
    if (st->rank == 0) return;
    /* (the products of a cached level are in the cache: its rows, then N y) */
    const sbik_real *cached = st->cache && l >= plan->cache_from && l < plan->cache_end
                                  ? st->cache + plan->cache_at[l] * n
                                  : NULL;
    int folds = later_level_moves(plan, l);
    if (plan->y_shape[l].kind != SBIK_SHAPE_ZERO) {
        sbik_real *q_next = s->level_qdot[l + 1];
        add_velocity(n, &s->scratch.prefix, st,
                     cached ? cached + (folds ? task->rows : 0) * n : NULL, s->y[t],
                     plan->y_shape[l], q_next);
        st->q = q_next;
    }
    if (!folds) return; /* nothing below moves: no fold needed */
    sbik_vec_shape row = plan->row_shape[l];
    int rows = task->rows;
    /* (in a walk for a constant joint count: the generic walk keeps to
     * the general path, which is smaller, and tests/test_walk.c checks
     * the two against each other to the bit) */
    if (SBIK_IS_CONSTANT(n)) {
        if (rows == 1 && closed_form(1, n) && fold_one_row(w, n, l, task, row, cached, st)) return;
        if (rows == 2 && closed_form(2, n) && fold_two_rows(w, n, l, task, row, cached, st)) return;
    }
    sbik_real *slots = s->scratch.prefix.entry_u + st->depth * n;
    const sbik_real *W = level_rows(s, n, st, task, row, cached, slots);
    sbik_fold *f = &s->scratch.prefix.fold;
    analyse_fold(s, n, &w->lim, rows, W, slots, f, &w->seen, w->out, NULL, NULL);
    if (st->orthogonal && f->exact && f->nvec == st->rank) {
        st->rank = 0; /* the fold leaves a zero projector, which no level below reads */
        return;
    }
    /* every direction dropped (a row within rounding of the span of those
     * above): N (I - 0) = N */
    if (f->nvec == 0) return;
    push_fold(s, n, l, row, f, st);
}

/* The cache's products formed from the whole stack of st (the walk at
 * plan->cache_start > 0), into buffer 0. */
static SBIK_ALWAYS_INLINE void start_cache(int n, sbik_prefix_scratch *fs, sbik_level_state *st)
{
    const sbik_prefix_plan *plan = &fs->plan;
    for (int v = 0; v < plan->cache_len; v++)
        times_projector(n, fs, st, 0, plan->cache_x[v], plan->cache_shape[v], fs->cache[0] + v * n);
    st->cache = fs->cache[0];
}

/* The walk's start: the plan, the step's limits, the top state (saved[0])
 * with the cache's first products when the cache starts at the top. */
static SBIK_ALWAYS_INLINE void start_walk(sbik_solver_impl *s, const sbik_tree *tree, int n,
                                          sbik_outcome *out, prefix_walk *w, int lexicographic)
{
    make_plan(s, tree, &s->scratch.prefix.plan, lexicographic);
    w->s = s;
    w->tree = tree;
    w->plan = &s->scratch.prefix.plan;
    w->lim.d = out->damping;
    w->lim.drop2 = w->lim.d.tol * w->lim.d.tol;
    w->lim.eps2 = w->lim.d.eps * w->lim.d.eps;
    w->seen.min_s2 = out->met.min_singular * out->met.min_singular;
    w->seen.held = &s->scratch.prefix.held;
    w->seen.held->held = 0;
    w->out = out;
    /* the top projector is the identity: D = I, no entries */
    for (int i = 0; i < n; i++) {
        s->level_qdot[0][i] = 0;
        s->scratch.prefix.diag[0][i] = 1;
    }
    sbik_level_state top = {s->level_qdot[0], s->scratch.prefix.diag[0], NULL, 0, n, 1};
    /* the cache's first products, D x with D = I */
    const sbik_prefix_plan *plan = w->plan;
    if (plan->cache_start == 0) {
        for (int v = 0; v < plan->cache_len; v++) {
            times_projector(n, &s->scratch.prefix, &top, 0, plan->cache_x[v], plan->cache_shape[v],
                            s->scratch.prefix.cache[0] + v * n);
        }
        if (plan->cache_len > 0) top.cache = s->scratch.prefix.cache[0];
    }
    s->scratch.prefix.saved[0] = top;
}

/* Candidate mask's levels from start, whose state st is saved there: an
 * excluded level passes the state on, and is where a later candidate
 * restarts (with that level included), so its state is saved. Below start
 * every enumerated level is excluded (the candidate order), so the
 * included ones are start itself, saved already, and the levels always
 * included. every_decision (the bounded search, method.c): the state is
 * saved at every decision, included or not, since a neighbour may restart
 * at any of them, and the cache's products are formed at its
 * cache_start. */
static SBIK_ALWAYS_INLINE void walk_from(prefix_walk *w, int n, int start, uint32_t mask,
                                         sbik_level_state *st, int lexicographic,
                                         int every_decision)
{
    const sbik_tree *tree = w->tree;
    sbik_level_state *saved = w->s->scratch.prefix.saved;
    for (int l = start; l < tree->nlevels; l++) {
        int b = tree->level_branch[l];
        if (every_decision && l == w->plan->cache_start && l > 0 && w->plan->cache_len > 0 &&
            !st->cache)
            start_cache(n, &w->s->scratch.prefix, st);
        if (every_decision && b >= 0) saved[l] = *st;
        if (b >= 0 && !((mask >> b) & 1u)) {
            if (!every_decision) saved[l] = *st;
            continue;
        }
        walk_level(w, n, l, st, lexicographic);
    }
}

/* Whether candidate c > 0, restarting at level start from the state st
 * saved there, is the previous candidate's velocity and evaluation, which
 * it then shares without a walk (only its mask differs): when no level
 * from start on can add to the velocity, whatever is decided there. Under
 * an orthogonal projector of rank 0 (the rows above span every joint)
 * nothing below moves; at or below the last level with a velocity of its
 * own (plan->live_end) no level moves and none needs a fold. The candidate
 * before it agrees with it above start and met the same: its velocity is
 * st's too. Of a run of candidates that share, the first (walked) has the
 * smallest mask, so a tie goes as if every one were walked. */
static SBIK_ALWAYS_INLINE int restart_shares(const prefix_walk *w, int start,
                                             const sbik_level_state *st)
{
    return st->rank == 0 || start >= w->plan->live_end;
}

/* The counts 2..8 that the configuration specialises, as one list: X(N)
 * for each. A count that is not specialised is not compiled at all (the
 * preprocessor drops it, at every optimisation level: -O0 and coverage
 * builds too). */
#if SBIK_SPECIALISES(2)
#define SBIK_IF_SPECIALISED_2(x) x
#else
#define SBIK_IF_SPECIALISED_2(x)
#endif
#if SBIK_SPECIALISES(3)
#define SBIK_IF_SPECIALISED_3(x) x
#else
#define SBIK_IF_SPECIALISED_3(x)
#endif
#if SBIK_SPECIALISES(4)
#define SBIK_IF_SPECIALISED_4(x) x
#else
#define SBIK_IF_SPECIALISED_4(x)
#endif
#if SBIK_SPECIALISES(5)
#define SBIK_IF_SPECIALISED_5(x) x
#else
#define SBIK_IF_SPECIALISED_5(x)
#endif
#if SBIK_SPECIALISES(6)
#define SBIK_IF_SPECIALISED_6(x) x
#else
#define SBIK_IF_SPECIALISED_6(x)
#endif
#if SBIK_SPECIALISES(7)
#define SBIK_IF_SPECIALISED_7(x) x
#else
#define SBIK_IF_SPECIALISED_7(x)
#endif
#if SBIK_SPECIALISES(8)
#define SBIK_IF_SPECIALISED_8(x) x
#else
#define SBIK_IF_SPECIALISED_8(x)
#endif
#define SBIK_EACH_SPECIALISED(X) \
    SBIK_IF_SPECIALISED_2(X(2))  \
    SBIK_IF_SPECIALISED_3(X(3))  \
    SBIK_IF_SPECIALISED_4(X(4))  \
    SBIK_IF_SPECIALISED_5(X(5))  \
    SBIK_IF_SPECIALISED_6(X(6)) SBIK_IF_SPECIALISED_7(X(7)) SBIK_IF_SPECIALISED_8(X(8))

#endif /* SBIK_WALK_H */
