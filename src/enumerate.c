/*
 * enumerate.c - the candidates of one step (reference §4) and the a-posteriori
 * choice among them (reference §5).
 *
 * The steps, in the order a reader meets them below:
 *   1. the candidate order (next_candidate), shared by both methods and by
 *      sbik_enumeration_work;
 *   2. the choice (keep_if_best, with sbik_candidate_better of select.c);
 *   3. the shared-prefix method: the plan of the step (make_plan), the
 *      kernels, the tracked head (track_fold, tracked_velocity), a level's
 *      velocity and fold (walk_level, whose specialisations by the data
 *      are chosen in velocity_form_of, analyse_fold and apply_fold only),
 *      the walk over the candidates (walk_candidates);
 *   then the specialisation layer: walk_candidates compiled for a constant
 *   joint count (walk_for_N, SBIK_SPECIALISED_JOINTS), chosen once per step
 *   in enumerate_shared_prefix;
 *   4. the reference method (enumerate_reference).
 *
 * Candidate c (0 <= c < 2^e, e enumerated tasks) includes enumerated task b
 * when bit (e-1-b) of c is set, so that consecutive values of c agree on the
 * decisions of the highest-priority tasks and differ only below the highest
 * bit that changed. The shared-prefix method keeps, per level of the tree,
 * the velocity sum and the projector reached so far, and restarts each
 * candidate at the level of the first decision that changed: every prefix
 * is computed once. The candidate's mask (bit b: task b included) is c with
 * its e bits reversed.
 *
 * The shared-prefix method builds projectors by reference §4's recursive form
 * (see "the shared-prefix method" below for how it is made cheap), and a
 * candidate that restarts under a projector of rank 0 takes the previous
 * candidate's velocity and evaluation, which it shares; where a
 * singular value lies in the damped band (tol < s < eps) it is that form as
 * written, which differs from the stacked reference near singularities, as
 * reference §4 allows. The reference method is reference §4's definition, unchanged.
 */
#include <limits.h>
#include <string.h>
#include "solver_internal.h"
#include "svd_internal.h"
#include "rowspace_internal.h"
#include "real_math.h"
#include "vec.h"
#include "select_internal.h"

/* The hot helpers called from two places that the compiler must still
 * inline (a call per candidate or per level costs more than their body). */
#if defined(__GNUC__)
#define SBIK_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SBIK_ALWAYS_INLINE inline
#endif

/* ---- 1. the candidate order ---- */

/* Index of the lowest set bit of x > 0 (bounded: x has at most 32 bits).
 * GCC and Clang have it as one or two instructions (rbit + clz on a
 * Cortex-M4); the loop is the portable form. Called once per candidate. */
static int lowest_bit(uint32_t x)
{
#if defined(__GNUC__) && UINT_MAX == 0xFFFFFFFFu
    return __builtin_ctz(x);
#else
    int h = 0;
    while (h < 31 && !((x >> h) & 1u)) h++;
    return h;
#endif
}

/* Candidate c > 0 after candidate c - 1, whose mask is *mask: c's bits
 * 0..h flipped (h its lowest set bit), which are the decisions of
 * enumerated tasks e-1-h .. e-1, the top h+1 bits of the mask. Updates
 * *mask and returns the level of the highest decision that changed, where
 * c's walk restarts. */
static int next_candidate(const sbik_tree *tree, uint32_t c, uint32_t *mask)
{
    int e = tree->nenumerated, h = lowest_bit(c);
    *mask ^= (((uint32_t)2 << h) - 1) << (e - 1 - h);
    return tree->branch_level[e - 1 - h];
}

/* Whether level l of tree is included in the candidate of mask. */
static int level_included(const sbik_tree *tree, int l, uint32_t mask)
{
    int b = tree->level_branch[l];
    return b < 0 || ((mask >> b) & 1u);
}

/* ---- 2. the choice ---- */

/* The trace ran sbik_solver_init on s (which cleared `stepping`): the step
 * can no longer mean anything, and the step's end returns SBIK_ERR_STATE.
 * Rather than test for this once per candidate in the hot loops, the loops
 * run to their end harmlessly: the tables init zeroed are made valid again
 * (every saved state a zero velocity under a zero projector, whose rank 0,
 * as init left it, makes every later candidate share the velocity without
 * a walk; zeroed plans and tasks are rows of zeros), and what they compute
 * into the scratch is discarded. */
static void abandon_step(sbik_solver_impl *s, sbik_outcome *out)
{
    out->aborted = 1;
    for (int l = 0; l <= SBIK_MAX_TASKS; l++) {
        s->prefix.saved[l].q = s->level_qdot[0];
        s->prefix.saved[l].N = s->level_N[0];
        s->prefix.saved[l].tracking = SBIK_UNTRACKED;
    }
}

/* reference §5 steps 2-4: keep the candidate of rank (mask, key, norm2)
 * when it beats the best so far (sbik_rank_before: sbik_candidate_better). */
static SBIK_ALWAYS_INLINE void keep_if_best(sbik_solver_impl *s, int n, uint32_t mask, uint32_t key,
                                            uint32_t violated, const sbik_real *qdot,
                                            sbik_real norm2, sbik_outcome *out)
{
    sbik_candidate_rank rank;
    rank.key = key;
    rank.norm2 = norm2;
    rank.mask = mask;
    out->candidates++;
    if (s->trace) {
        s->trace(s->trace_user, mask, n, qdot, sbik_sqrt(norm2), violated);
        if (!s->stepping) abandon_step(s, out);
    }
    if (out->keep_wanted && mask == out->keep_mask) { /* the previous choice (motion.c) */
        out->have_keep = 1;
        out->keep = rank;
        out->keep_violated = violated;
        memcpy(s->motion.kept_qdot, qdot, (size_t)n * sizeof *qdot);
    }
    if (out->have_best && !sbik_rank_before(&rank, &out->best)) return;
    out->have_best = 1;
    out->best = rank;
    out->best_violated = violated;
    memcpy(s->best_qdot, qdot, (size_t)n * sizeof *qdot);
}

/* reference §5 step 1 and the rest: the violation vector of candidate qdot over
 * the active tasks, by their definition (the reference path). */
static void consider(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                     const sbik_real *qdot, sbik_outcome *out)
{
    uint32_t key = 0, violated = 0;
    for (int i = 0; i < tree->nactive; i++) {
        int t = tree->active_task[i];
        sbik_real rate = (sbik_real)s->step_side[t] * sbik_vdot(s->n, s->task[t].J, qdot);
        if (!(rate <= s->params.vtol)) {
            key |= sbik_violation_bit(tree->nactive, i);
            violated |= (uint32_t)1 << t;
        }
    }
    keep_if_best(s, s->n, mask, key, violated, qdot, sbik_vdot(s->n, qdot, qdot), out);
}

/*
 * ---- 3. the shared-prefix method ----
 *
 * Projectors by the recursive form of reference §4, N' = N (I - W^+ W) with
 * W = J N, W^+ W = V diag(c_j) V^T and c_j = s_j g(s_j) the damped gains of
 * W's singular values. These facts make it cheap:
 *
 * - While every fold so far had each c_j equal to 1 (s_j >= eps, or no
 *   damping) or 0 (dropped), N is the orthogonal projector onto the null
 *   space of the rows folded so far: symmetric and idempotent. The columns
 *   of V lie in the row space of W = J N, which is inside N's range, so
 *   N v_j = v_j and the fold is N' = N - sum_j v_j v_j^T: symmetric rank-one
 *   updates, no product with N. Such a projector is of kind
 *   SBIK_PROJ_EXACT (or coordinate, below); a damped fold (0 < c_j < 1)
 *   makes the levels below it SBIK_PROJ_GENERAL, which use
 *   N' = N - sum_j c_j (N v_j) v_j^T, the recursive form as written.
 * - The identity with single-entry rows folded (the joint limits, the
 *   usual first tasks) is diag(d), d of 0s and 1s: SBIK_PROJ_COORDINATE,
 *   kept as d, whose products and folds take n operations, not n^2.
 * - An orthogonal projector's rank is n minus the directions folded; at 0
 *   nothing below it moves: its levels are skipped, the fold that made it
 *   is not applied, and the candidates that differ only below it share
 *   one velocity (and evaluation).
 * - The SVD of W has closed forms for the common row counts: one row,
 *   s = ||w||, v = w / s; two rows (n > 2), one Jacobi rotation makes them
 *   orthogonal, and the rotated rows are s_j v_j. Other shapes go through
 *   the general SVD.
 *
 * Rows with a single nonzero entry (joint limits) make J N a scaled row of
 * N; a velocity J_t^+ sigma_ref with a single nonzero (the same tasks) makes
 * N y a scaled column. A level's projector is built only if some later level
 * contributes a nonzero velocity (a frozen task at the bottom needs none,
 * and its singular values are then not met: report.min_singular and damped
 * cover the projectors built); the level just above the last live one
 * keeps its exact fold pending instead of building the projector, and the
 * last live level applies it to its velocity directly (the lazy last fold).
 * The levels every candidate walks below the enumerated ones take their
 * rows J N and velocities N y from products kept up to date by the folds
 * above them (the tracked head, below), not from N.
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

/* Whether some level after l has a velocity: then l needs a projector. */
static int later_level_moves(const sbik_prefix_plan *plan, int l)
{
    return l + 1 < plan->live_end;
}

/* Level l is the last with a velocity of its own. */
static int is_last_live(const sbik_prefix_plan *plan, int l)
{
    return l + 1 == plan->live_end;
}

/* Level l is just above the last live level: its fold may stay pending. */
static int is_above_last_live(const sbik_prefix_plan *plan, int l)
{
    return l + 2 == plan->live_end;
}

/* Where the specialisations of a level's velocity are chosen: what the
 * step's data decide (the walk checks the projector's state on top). */
static sbik_velocity_form plan_form(const sbik_prefix_plan *plan, int l)
{
    if (plan->y_shape[l].kind == SBIK_SHAPE_ZERO) return SBIK_VELOCITY_NONE;
    if (is_last_live(plan, l)) return SBIK_VELOCITY_FOLDED;
    if (later_level_moves(plan, l) && plan->y_shape[l].kind == SBIK_SHAPE_DENSE &&
        plan->row_shape[l].kind == SBIK_SHAPE_DENSE) {
        return SBIK_VELOCITY_AND_ROWS;
    }
    return SBIK_VELOCITY_PLAIN;
}

/* The tracked levels (see "the tracked head" below): the head, the level
 * after the last enumerated one, where it is live or some level after it
 * moves (its rows tracked when it folds), up to SBIK_TRACKED_SET_LEVELS
 * one-row levels just above it, and the next level's velocity when that
 * level is the last live one (under the head's pending fold). */
static void plan_head(const sbik_solver_impl *s, const sbik_tree *tree, sbik_prefix_plan *plan)
{
    int e = tree->nenumerated;
    int head = e > 0 ? tree->branch_level[e - 1] + 1 : 0;
    /* Only a dense row above makes the head's projector dense: under
     * single-joint rows alone (joint limits) it stays a coordinate
     * projector, J N costs rows x n products at the head, less than
     * tracking them through every fold. */
    int dense_above = 0;
    for (int l = 0; l < head && l < tree->nlevels; l++)
        dense_above |= plan->row_shape[l].kind == SBIK_SHAPE_DENSE;
    plan->track_head = e > 0 && head < plan->live_end && dense_above;
    plan->head = head;
    plan->track_from = head;
    while (plan->track_head && plan->track_from > 0 &&
           head - plan->track_from < SBIK_TRACKED_SET_LEVELS &&
           s->task[tree->level_task[plan->track_from - 1]].rows == 1)
        plan->track_from--;
    plan->track_rows = 0;
    if (plan->track_head && later_level_moves(plan, head))
        plan->track_rows = s->task[tree->level_task[head]].rows;
    plan->track_next = plan->track_head && is_last_live(plan, head + 1);
    plan->tail_tracked = plan->track_head && plan->live_end <= head + 2;
    /* Level l writes the track buffer numbered by the enumerated levels
     * at or above it. A state saved at an enumerated level E holds the
     * buffer of a level above E, whose number is below E's, and every
     * level a restart at E walks writes a number of E's or above: no walk
     * overwrites a saved track, and the levels between two enumerated ones
     * update one buffer in place (subtract_along allows it). So the
     * buffers number SBIK_MAX_ENUMERATED + 1, not one per level. */
    int buffer = 0;
    for (int l = 0; l < tree->nlevels; l++) {
        buffer += tree->level_branch[l] >= 0;
        plan->track_buffer[l] = buffer;
    }
}

/* The shapes of the levels' rows and velocities, their velocity forms,
 * the tracked head, and the active rows sorted by shape for the validity
 * test. */
static void make_plan(const sbik_solver_impl *s, const sbik_tree *tree, sbik_prefix_plan *plan)
{
    int n = s->n;
    plan->live_end = 0;
    for (int l = 0; l < tree->nlevels; l++) {
        const sbik_task_record *task = &s->task[tree->level_task[l]];
        sbik_vec_shape row = {SBIK_SHAPE_DENSE, 0};
        if (task->rows == 1) row = shape_of(n, task->J);
        if (row.kind == SBIK_SHAPE_ZERO) row.kind = SBIK_SHAPE_DENSE; /* the general path */
        plan->row_shape[l] = row;
        plan->y_shape[l] = shape_of(n, s->y[tree->level_task[l]]);
        if (plan->y_shape[l].kind != SBIK_SHAPE_ZERO) plan->live_end = l + 1;
    }
    for (int l = 0; l < tree->nlevels; l++) plan->form[l] = plan_form(plan, l);
    plan_head(s, tree, plan);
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
    if (nd > 0 && !(plan->dense_side[0] * r0 <= vtol)) {
        ev.key |= plan->dense_key[0];
        ev.violated |= plan->dense_task[0];
    }
    if (nd > 1 && !(plan->dense_side[1] * r1 <= vtol)) {
        ev.key |= plan->dense_key[1];
        ev.violated |= plan->dense_task[1];
    }
    for (int d = 2; d < nd; d++) {
        if (!(plan->dense_side[d] * sbik_vdot(n, plan->dense_J[d], qdot) <= vtol)) {
            ev.key |= plan->dense_key[d];
            ev.violated |= plan->dense_task[d];
        }
    }
    return ev;
}

/* q_out = q_in + N y for N of kind nkind (sbik_projector_kind); ys the
 * shape of y (not zero). A symmetric N (exact) makes N y a sum of N's rows
 * (independent per entry, no chain of additions per dot product). */
static SBIK_ALWAYS_INLINE void add_velocity(int n, const sbik_real *restrict N, int nkind,
                                            const sbik_real *restrict y, sbik_vec_shape ys,
                                            const sbik_real *restrict q_in,
                                            sbik_real *restrict q_out)
{
    if (nkind == SBIK_PROJ_COORDINATE) {
        for (int i = 0; i < n; i++) q_out[i] = q_in[i] + N[i] * y[i];
    } else if (ys.kind == SBIK_SHAPE_UNIT) {
        sbik_real yk = y[ys.at];
        for (int i = 0; i < n; i++) q_out[i] = q_in[i] + N[i * n + ys.at] * yk;
    } else if (nkind == SBIK_PROJ_EXACT) {
        /* q_out += sum_k y_k N_k (rows of N), four entries at a time */
        int i = 0;
        for (; i + 4 <= n; i += 4) {
            sbik_real a0 = q_in[i], a1 = q_in[i + 1], a2 = q_in[i + 2], a3 = q_in[i + 3];
            for (int k = 0; k < n; k++) {
                const sbik_real *Nk = N + k * n + i;
                sbik_real yk = y[k];
                a0 += Nk[0] * yk;
                a1 += Nk[1] * yk;
                a2 += Nk[2] * yk;
                a3 += Nk[3] * yk;
            }
            q_out[i] = a0;
            q_out[i + 1] = a1;
            q_out[i + 2] = a2;
            q_out[i + 3] = a3;
        }
        for (; i < n; i++) {
            sbik_real a = q_in[i];
            for (int k = 0; k < n; k++) a += N[k * n + i] * y[k];
            q_out[i] = a;
        }
    } else {
        for (int i = 0; i < n; i++) q_out[i] = q_in[i] + sbik_vdot(n, N + i * n, y);
    }
}

/* W (rows x n) = J N for N of kind nkind; row: the shape of a 1-row J
 * (dense for more rows). */
static SBIK_ALWAYS_INLINE void project_rows(int n, int rows, const sbik_real *restrict J,
                                            sbik_vec_shape row, const sbik_real *restrict N,
                                            int nkind, sbik_real *restrict W)
{
    if (nkind == SBIK_PROJ_COORDINATE) {
        for (int r = 0; r < rows; r++) {
            for (int i = 0; i < n; i++) W[r * n + i] = J[r * n + i] * N[i];
        }
        return;
    }
    if (row.kind == SBIK_SHAPE_UNIT) {
        sbik_real a = J[row.at];
        const sbik_real *Nk = N + row.at * n;
        for (int i = 0; i < n; i++) W[i] = a * Nk[i];
        return;
    }
    for (int r = 0; r < rows; r++) {
        const sbik_real *Jr = J + r * n;
        sbik_real *Wr = W + r * n;
        for (int i = 0; i < n; i++) Wr[i] = Jr[0] * N[i];
        for (int k = 1; k < n; k++) {
            sbik_real a = Jr[k];
            const sbik_real *Nk = N + k * n;
            for (int i = 0; i < n; i++) Wr[i] += a * Nk[i];
        }
    }
}

/* The most rows velocity_and_rows fuses into its pass. */
#define FUSED_ROWS 2

/* velocity_and_rows for R <= FUSED_ROWS rows, R a constant where it is
 * inlined, so that the compiler keeps the 4 (R + 1) sums in registers:
 * the one definition of the 1-row and 2-row forms. */
static SBIK_ALWAYS_INLINE void fused_pass(int n, int R, const sbik_real *restrict N,
                                          const sbik_real *restrict y, const sbik_real *restrict J,
                                          const sbik_real *restrict q_in, sbik_real *restrict q_out,
                                          sbik_real *restrict W)
{
    int i = 0;
    for (; i + 4 <= n; i += 4) { /* four columns at a time */
        sbik_real q0 = q_in[i], q1 = q_in[i + 1], q2 = q_in[i + 2], q3 = q_in[i + 3];
        sbik_real u0[FUSED_ROWS], u1[FUSED_ROWS], u2[FUSED_ROWS], u3[FUSED_ROWS];
        for (int r = 0; r < R; r++) u0[r] = u1[r] = u2[r] = u3[r] = 0;
        for (int k = 0; k < n; k++) {
            const sbik_real *Nk = N + k * n + i;
            sbik_real yk = y[k], n0 = Nk[0], n1 = Nk[1], n2 = Nk[2], n3 = Nk[3];
            q0 += n0 * yk;
            q1 += n1 * yk;
            q2 += n2 * yk;
            q3 += n3 * yk;
            for (int r = 0; r < R; r++) {
                sbik_real jrk = J[r * n + k];
                u0[r] += jrk * n0;
                u1[r] += jrk * n1;
                u2[r] += jrk * n2;
                u3[r] += jrk * n3;
            }
        }
        q_out[i] = q0;
        q_out[i + 1] = q1;
        q_out[i + 2] = q2;
        q_out[i + 3] = q3;
        for (int r = 0; r < R; r++) {
            sbik_real *Wr = W + r * n + i;
            Wr[0] = u0[r];
            Wr[1] = u1[r];
            Wr[2] = u2[r];
            Wr[3] = u3[r];
        }
    }
    for (; i < n; i++) {
        sbik_real q = q_in[i], u[FUSED_ROWS];
        for (int r = 0; r < R; r++) u[r] = 0;
        for (int k = 0; k < n; k++) {
            sbik_real nk = N[k * n + i];
            q += nk * y[k];
            for (int r = 0; r < R; r++) u[r] += J[r * n + k] * nk;
        }
        q_out[i] = q;
        for (int r = 0; r < R; r++) W[r * n + i] = u[r];
    }
}

/* The level's velocity and the rows of its fold in one pass over the
 * symmetric N: q_out = q_in + N y and W (rows x n) = J N. */
static SBIK_ALWAYS_INLINE void velocity_and_rows(int n, int rows, const sbik_real *restrict N,
                                                 const sbik_real *restrict y,
                                                 const sbik_real *restrict J,
                                                 const sbik_real *restrict q_in,
                                                 sbik_real *restrict q_out, sbik_real *restrict W)
{
    sbik_vec_shape dense = {SBIK_SHAPE_DENSE, 0};
    if (rows == 1) {
        fused_pass(n, 1, N, y, J, q_in, q_out, W);
    } else if (rows == 2) {
        fused_pass(n, 2, N, y, J, q_in, q_out, W);
    } else {
        add_velocity(n, N, SBIK_PROJ_EXACT, y, dense, q_in, q_out);
        project_rows(n, rows, J, dense, N, SBIK_PROJ_EXACT, W);
    }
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
 * out->min_singular: the smallest square of the closed forms, and the
 * held factor (in the solver, off the stack). */
typedef struct {
    sbik_real min_s2;
    sbik_held_factor *held;
} smallest_seen;


/* Within the input range (sbik_solver.h) the squares of the closed forms
 * need no scaling. Above: a projected row is at most its Jacobian row,
 * n * SBIK_INPUT_MAX^2, far inside the safe band. Below: the step's tol is
 * at least SBIK_SINGULAR_MIN, whose square is normal, and a square at or
 * below tol^2 is dropped, so 1/s2 and every sum of squares kept stay
 * normal and finite. */

/* The gain kind of a singular value x given against thresholds drop (tol)
 * and one (eps) in the same power: x = s with (tol, eps) for the general
 * SVD, x = s^2 with (tol^2, eps^2) for the closed forms, which need no
 * square root. Sets out's damped flag as sbik_apply_pinv does. */
static SBIK_ALWAYS_INLINE gain_kind classify_gain(const sbik_damping *d, sbik_real x,
                                                  sbik_real drop, sbik_real one, sbik_outcome *out)
{
    if (!(x > drop)) {
        out->damped = 1;
        return GAIN_DROPPED;
    }
    if (x >= one || d->lambda_max == 0) return GAIN_ONE;
    out->damped = 1;
    return GAIN_DAMPED;
}

/* Nout = Nin - sum_j coef[j] u_j u_j^T for a symmetric Nin, given as its
 * diagonal when coordinate. Entry (i, k) subtracts coef[j] * (u_j[i] *
 * u_j[k]), the same rounded number as entry (k, i), so each entry above
 * the diagonal is computed once and stored at both places: Nout is exactly
 * symmetric too. One vector (the common fold) has its own loop. */
static SBIK_ALWAYS_INLINE void update_exact(int n, const sbik_real *restrict Nin, int coordinate,
                                            const sbik_fold *f, sbik_real *restrict Nout)
{
    if (f->nvec == 1) {
        const sbik_real *u = f->vec[0];
        sbik_real c = f->coef[0];
        for (int i = 0; i < n; i++) {
            sbik_real ui = u[i];
            sbik_real *Oi = Nout + i * n;
            if (!coordinate) {
                const sbik_real *Ni = Nin + i * n;
                Oi[i] = Ni[i] - c * (ui * ui);
                for (int k = i + 1; k < n; k++) {
                    sbik_real v = Ni[k] - c * (ui * u[k]);
                    Oi[k] = v;
                    Nout[k * n + i] = v;
                }
            } else {
                Oi[i] = Nin[i] - c * (ui * ui);
                for (int k = i + 1; k < n; k++) {
                    sbik_real v = 0 - c * (ui * u[k]);
                    Oi[k] = v;
                    Nout[k * n + i] = v;
                }
            }
        }
        return;
    }
    for (int i = 0; i < n; i++) {
        for (int k = i; k < n; k++) {
            sbik_real v = !coordinate ? Nin[i * n + k] : i == k ? Nin[i] : 0;
            for (int j = 0; j < f->nvec; j++) v -= f->coef[j] * (f->vec[j][i] * f->vec[j][k]);
            Nout[i * n + k] = v;
            Nout[k * n + i] = v;
        }
    }
}

/* The exact fold of the single-entry row (at) on the coordinate projector
 * diag(d): the projected row is a multiple of e_at, so the new projector
 * is diag(d) with d_at = 0 (unchanged when the row was dropped), again a
 * coordinate projector: no product, and exactly 0 where the product would
 * leave rounding. */
static SBIK_ALWAYS_INLINE void update_coordinate(int n, const sbik_real *d, int at,
                                                 const sbik_fold *f, sbik_real *dout)
{
    for (int i = 0; i < n; i++) dout[i] = d[i];
    if (f->nvec > 0) dout[at] = 0;
}

/* M (n x n) = diag(d), for update_general. */
static const sbik_real *dense_of_coordinate(int n, const sbik_real *d, sbik_real *M)
{
    for (int i = 0; i < n * n; i++) M[i] = 0;
    for (int i = 0; i < n; i++) M[i * n + i] = d[i];
    return M;
}

/* Nout = Nin - sum_j coef[j] (Nin u_j) u_j^T (Nin NULL: identity): the
 * recursive form as written, for a damped fold or one below it. */
static void update_general(int n, const sbik_real *Nin, const sbik_fold *f, sbik_real *Nout)
{
    if (Nin) {
        memcpy(Nout, Nin, (size_t)(n * n) * sizeof *Nin);
    } else {
        for (int i = 0; i < n * n; i++) Nout[i] = 0;
        for (int i = 0; i < n; i++) Nout[i * n + i] = 1;
    }
    for (int j = 0; j < f->nvec; j++) {
        const sbik_real *u = f->vec[j];
        sbik_real Nu[SBIK_MAX_JOINTS];
        for (int i = 0; i < n; i++) Nu[i] = Nin ? sbik_vdot(n, Nin + i * n, u) : u[i];
        for (int i = 0; i < n; i++) {
            sbik_real cNu = f->coef[j] * Nu[i];
            for (int k = 0; k < n; k++) Nout[i * n + k] -= cNu * u[k];
        }
    }
}

/* Make the rows a, b (length n) orthogonal by one plane rotation, the
 * closed-form SVD of a 2-row matrix (one step of one-sided Jacobi, as in
 * svd.c, whose threshold it shares); their squared norms into a2, b2.
 * (No scaling: see classify_gain.) */
static SBIK_ALWAYS_INLINE void orthogonalise_rows(int n, sbik_real *restrict a,
                                                  sbik_real *restrict b, sbik_real *a2,
                                                  sbik_real *b2)
{
    sbik_real alpha = 0, beta = 0, gamma = 0;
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
    alpha = 0;
    beta = 0;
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

/* Adds vector u with its gain to the fold f (nothing for a dropped one). */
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
    return low < out->min_singular && low * low < seen->min_s2;
}

/* The smallest singular value of the full-rank L (L^T in Lt, rows x rows)
 * by the SVD of reference §2, into out: what the SVD of W reports, to its
 * accuracy. */
static void report_smallest_of(sbik_solver_impl *s, int rows, const sbik_real *Lt,
                               sbik_outcome *out)
{
    sbik_status st = sbik_svd_factor(rows, rows, Lt, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->not_converged = 1;
    if (SBIK_FAILED(st)) return; /* cannot happen: L is finite and in range */
    for (int j = 0; j < rows; j++) {
        if (s->svd.s[j] < out->min_singular) out->min_singular = s->svd.s[j];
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

/* Whether s->stack holds a row-space fold's scratch, 3 rows x n + rows^2
 * (a constant for the largest sizes, which the limits usually allow). */
static int rowspace_fits(int rows, int n)
{
    return 3 * rows * n + rows * rows <= SBIK_MAX_STACK_ROWS * SBIK_MAX_JOINTS;
}

/*
 * The fold of a wide W (3 <= rows < n, row-major: the first rows x n of
 * s->stack, or apart from s->stack, whose rest is the scratch) by its row space
 * (rowspace.c, reference §4): P W = L Q, Q's rows orthonormal, W's
 * singular values L's, the k rows found within rounding of the span of
 * the others zero singular values (dropped, when tol shows it). Where the
 * bound of L's smallest singular value shows the k others undamped, the
 * fold is Q's k rows with coefficient 1 (W^+ W = Q^T Q) and no SVD runs
 * (where the fold may lower the step's smallest singular value, L is
 * held for that value: hold_smallest); otherwise
 * the SVD of the small L^T, its values classified as W's would be, and the
 * vectors Q^T u_j (Q's rows again when all are undamped). Returns 0 (f
 * untouched) where the LQ cannot be trusted at W's scale, the rounding
 * rows cannot be shown dropped, or the scratch is short: the caller then
 * takes the SVD of W.
 */
#if defined(__GNUC__)
__attribute__((noinline)) /* kept out of the walk it would crowd (registers, code) */
#endif
static int
fold_by_rowspace(sbik_solver_impl *s, const sbik_damping *d, int rows, const sbik_real *W,
                 smallest_seen *seen, sbik_fold *f, sbik_outcome *out)
{
    int n = s->n;
    sbik_real *Q = s->stack + rows * n, *H = Q + rows * n, *Lt = H + rows * n, noise2, low;
    if (!rowspace_fits(SBIK_MAX_TASK_ROWS, SBIK_MAX_JOINTS) && !rowspace_fits(rows, n)) return 0;
    if (rows >= n) return 0;
    int k = sbik_lq_bounded(rows, n, W, H, Q, Lt, &noise2, &low);
    if (k < 0 || !(noise2 <= d->tol * d->tol)) return 0;
    if (k == 0) low = d->eps; /* nothing to damp */
    if (k < rows) {           /* the rounding rows: zero singular values, dropped */
        out->min_singular = 0;
        out->damped = 1;
    }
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
        return 1;
    }
    sbik_status st = sbik_svd_factor(rows, rows, Lt, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->not_converged = 1;
    if (SBIK_FAILED(st)) return 0; /* cannot happen: L is finite and in range */
    /* the rows past k were taken as zero: L has rank k, its values past k
     * are 0 (whatever rounding the Jacobi left there) */
    for (int j = k; j < rows; j++) s->svd.s[j] = 0;
    int ones = 0;
    for (int j = 0; j < rows; j++) {
        sbik_real sv = s->svd.s[j];
        if (sv < out->min_singular) out->min_singular = sv;
        ones += classify_gain(d, sv, d->tol, d->eps, out) == GAIN_ONE;
    }
    for (int j = 0; j < rows; j++) {
        sbik_real sv = s->svd.s[j];
        gain_kind kind = classify_gain(d, sv, d->tol, d->eps, out);
        sbik_real *v = ones == k ? Q + j * n : H + j * n;
        if (ones < k && kind != GAIN_DROPPED) sbik_lq_map(k, n, Q, sbik_svd_ucol(&s->svd, j), v);
        fold_add(f, v, kind, 1, kind == GAIN_DAMPED ? sbik_damping_fraction(d, sv) : 0);
    }
    return 1;
}

/* The fold of a level: W = J Nin (rows x n, Nin of kind nkind) into
 * s->stack unless have_W points to it (velocity_and_rows made it there, or
 * for three rows or more it is in the track), its singular values
 * (recorded in out; the smallest square of the closed forms and a held L
 * in *seen)
 * and W^+ W into f. The vectors live in s->stack or s->svd until the next
 * fold. The closed forms for one and two rows are chosen here. */
static SBIK_ALWAYS_INLINE void analyse_fold(sbik_solver_impl *s, int n, const fold_limits *lim,
                                            int rows, const sbik_real *J, sbik_vec_shape row,
                                            const sbik_real *Nin, int nkind,
                                            const sbik_real *have_W, sbik_fold *f,
                                            smallest_seen *seen, sbik_outcome *out)
{
    const sbik_damping *d = &lim->d;
    sbik_real *W = s->stack;
    f->nvec = 0;
    f->exact = 1;
    if (!have_W) project_rows(n, rows, J, row, Nin, nkind, W);
    const sbik_real *rows_J_N = have_W ? have_W : W;

    if (rows <= 2 && rows < n) {
        /* Closed forms: the (rotated) rows are s_j v_j, coef c_j / s_j^2. */
        sbik_real norm2[2] = {0, 0}; /* (all set below; gcc -fanalyzer cannot tell) */
        if (rows == 2) {
            orthogonalise_rows(n, W, W + n, &norm2[0], &norm2[1]);
        } else {
            norm2[0] = sbik_vdot(n, W, W);
        }
        for (int r = 0; r < rows; r++) {
            sbik_real s2 = norm2[r];
            if (s2 < seen->min_s2) seen->min_s2 = s2;
            gain_kind kind = classify_gain(d, s2, lim->drop2, lim->eps2, out);
            sbik_real damped =
                kind == GAIN_DAMPED ? sbik_damping_fraction(d, sbik_sqrt(s2)) / s2 : 0;
            fold_add(f, W + r * n, kind, 1 / s2, damped);
        }
        return;
    }

    if (fold_by_rowspace(s, d, rows, rows_J_N, seen, f, out)) return;
    sbik_status st = sbik_svd_factor(rows, n, rows_J_N, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->not_converged = 1;
    if (SBIK_FAILED(st)) return; /* cannot happen: sizes, finiteness and range are checked */
    for (int j = 0; j < s->svd.cols; j++) {
        sbik_real sv = s->svd.s[j];
        if (sv < out->min_singular) out->min_singular = sv;
        gain_kind kind = classify_gain(d, sv, d->tol, d->eps, out);
        sbik_real damped = kind == GAIN_DAMPED ? sbik_damping_fraction(d, sv) : 0;
        fold_add(f, sbik_svd_vcol(&s->svd, j), kind, 1, damped);
    }
}

/* Whether the exact fold f of a unit row on a coordinate projector keeps
 * it one (apply_fold, track_fold). */
static int folds_coordinate(const sbik_fold *f, int nkind, sbik_vec_shape row)
{
    return f->exact && nkind == SBIK_PROJ_COORDINATE && row.kind == SBIK_SHAPE_UNIT;
}

/* Nout = Nin (I - W^+ W) from f, for Nin of kind nkind and the level's row
 * shape; kind is Nout's (folded_kind): where Nin is an orthogonal
 * projector and the fold exact, Nout is one too. scratch (n x n) holds a
 * coordinate Nin written out for the general form. */
static SBIK_ALWAYS_INLINE int folded_kind(const sbik_fold *f, int nkind, sbik_vec_shape row)
{
    if (folds_coordinate(f, nkind, row)) return SBIK_PROJ_COORDINATE;
    if (f->exact && nkind != SBIK_PROJ_GENERAL) return SBIK_PROJ_EXACT;
    return SBIK_PROJ_GENERAL;
}

static SBIK_ALWAYS_INLINE void apply_fold(int n, const sbik_real *Nin, int nkind, int kind,
                                          sbik_vec_shape row, const sbik_fold *f,
                                          sbik_real *scratch, sbik_real *Nout)
{
    switch (kind) {
    case SBIK_PROJ_COORDINATE: update_coordinate(n, Nin, row.at, f, Nout); return;
    case SBIK_PROJ_EXACT: update_exact(n, Nin, nkind == SBIK_PROJ_COORDINATE, f, Nout); return;
    default: break;
    }
    if (nkind == SBIK_PROJ_COORDINATE) Nin = dense_of_coordinate(n, Nin, scratch);
    update_general(n, Nin, f, Nout);
}

/* x_out = x_in - coef (u . x_in) u given uy = u . x_in: one direction of a
 * fold taken out of x (x_out may be x_in). */
static SBIK_ALWAYS_INLINE void subtract_along(int n, sbik_real coef, const sbik_real *restrict u,
                                              sbik_real uy, const sbik_real *x_in, sbik_real *x_out)
{
    sbik_real a = coef * uy;
    /* coef (u.y) ~ |y| / |u| can overflow in float inside the input range
     * (|y| up to 2e35, |u| down to SBIK_SINGULAR_MIN): the other
     * grouping, (coef u_i) ~ 1/|u| times (u.y) ~ |u| |y|, does not. In
     * double the bound is 2e202 / 1e-100, finite, and the test
     * compiles away. */
    if (SBIK_REAL_IS_FLOAT && !isfinite(a)) {
        for (int i = 0; i < n; i++) x_out[i] = x_in[i] - (coef * u[i]) * uy;
        return;
    }
    for (int i = 0; i < n; i++) x_out[i] = x_in[i] - a * u[i];
}

/* q -= sum_j coef[j] u_j u_j^T y for a fold f of an orthogonal projector N
 * (coordinate or exact) not applied yet, after q += N y: the last live
 * level needs only (N - sum_j coef[j] u_j u_j^T) y, not the projector. */
static SBIK_ALWAYS_INLINE void subtract_pending(int n, const sbik_fold *f, const sbik_real *y,
                                                sbik_vec_shape ys, sbik_real *q)
{
    for (int j = 0; j < f->nvec; j++) {
        const sbik_real *u = f->vec[j];
        sbik_real uy = ys.kind == SBIK_SHAPE_UNIT ? u[ys.at] * y[ys.at] : sbik_vdot(n, u, y);
        subtract_along(n, f->coef[j], u, uy, q, q);
    }
}

/*
 * ---- the tracked head ----
 *
 * Every candidate walks the head (the level after the last enumerated
 * one) and the levels after it, under a projector N that only the
 * enumerated levels above changed; computing the head's rows J N (a full
 * n x n product per row) and its velocity N y at every leaf costs more
 * than keeping them up to date along the prefix. An exact fold of an
 * orthogonal N, N' = N - sum_j c_j u_j u_j^T with N u_j = u_j, gives
 * J N' = J N - sum_j c_j (J N u_j) u_j^T and N' y = N y - sum_j c_j
 * (u_j . N y) u_j: each tracked vector x (a row of J N, or N y) becomes
 * x - sum_j c_j (u_j . x) u_j, 2 n operations per vector and direction
 * instead of n^2 per vector and leaf. The coordinate fold of a unit row
 * (d_at = 0) zeroes entry at of each. The same holds for the one-row
 * levels just above the head (visited half and a quarter as often): they
 * skip their own pass over N. The level after the head, when it is the
 * last live one, tracks its velocity and applies the head's fold pending
 * (damped or not); then no tracked level reads N, and the levels from
 * the one above the first tracked level on do not build it. The products
 * are tracked while the projector stays orthogonal; below a damped fold
 * (a general projector, where N u_j != u_j) the levels form them from N as
 * before, and where that N was not built the candidate is walked again
 * without the track (walk_candidate).
 */

/* Where level l's tracked vectors start (its rows, then its velocity),
 * in vectors: the one-row levels above the head hold two each, then the
 * head's, then the next level's velocity (l = head + 1). 0 above the
 * tracked levels, whose folds update them all. */
static int track_vector(const sbik_prefix_plan *plan, int l)
{
    if (l <= plan->track_from) return 0;
    if (l <= plan->head) return 2 * (l - plan->track_from);
    return 2 * (plan->head - plan->track_from) + plan->track_rows + 1;
}

/* The tracked rows of level l: one above the head, the head's own. */
static int tracked_rows(const sbik_prefix_plan *plan, int l)
{
    if (l < plan->head) return 1;
    return l == plan->head ? plan->track_rows : 0;
}

/* Entries of the tracked products. */
static int track_len(const sbik_prefix_plan *plan, int n)
{
    return (track_vector(plan, plan->head + 1) + plan->track_next) * n;
}

/* The tracked products from under level l's projector, of kind nkind,
 * into the state st of level l + 1, after the fold f (row: the level's row
 * shape) made st's projector: the tracking ends at the head, and below a
 * general projector. */
static SBIK_ALWAYS_INLINE void track_fold(sbik_solver_impl *s, int n, int l, int nkind,
                                          sbik_vec_shape row, const sbik_fold *f,
                                          sbik_level_state *st)
{
    const sbik_prefix_plan *plan = &s->prefix.plan;
    if (st->tracking == SBIK_UNTRACKED) return;
    if (l >= plan->head || st->kind == SBIK_PROJ_GENERAL) {
        st->tracking = SBIK_UNTRACKED;
        return;
    }
    /* the vectors of the levels after l (those of l and above are read) */
    int first = track_vector(plan, l + 1) * n, len = track_len(plan, n);
    sbik_real *to = s->prefix.track[plan->track_buffer[l]];
    const sbik_real *from = st->track;
    st->track = to;
    if (folds_coordinate(f, nkind, row)) { /* (f has its one direction: walk_level) */
        for (int i = first; i < len; i++) to[i] = from[i];
        for (int i = first + row.at; i < len; i += n) to[i] = 0;
        return;
    }
    /* The first direction from the level's products, the others in place.
     * u and coef u are copied where the stores into the track cannot reach
     * them, so that a walk for a constant n keeps them in registers over
     * the vectors; x - (coef u) (u . x) is subtract_along's safe grouping,
     * here for every vector (|coef u_i| <= 1 / |u|, and u . x <= |u| |x|):
     * no test per vector. */
    for (int j = 0; j < f->nvec; j++) {
        sbik_real u[SBIK_MAX_JOINTS], cu[SBIK_MAX_JOINTS];
        for (int i = 0; i < n; i++) {
            u[i] = f->vec[j][i];
            cu[i] = f->coef[j] * u[i];
        }
        const sbik_real *x = j == 0 ? from : to;
        for (int i = first; i < len; i += n) {
            sbik_real uy = sbik_vdot(n, u, x + i);
            for (int k = 0; k < n; k++) to[i + k] = x[i + k] - cu[k] * uy;
        }
    }
}

/* Whether level l (under state st) takes its N y from the track. */
static int takes_tracked_velocity(const sbik_prefix_plan *plan, int l, const sbik_level_state *st)
{
    return st->tracking != SBIK_UNTRACKED && l >= plan->track_from &&
           (l <= plan->head || (l == plan->head + 1 && plan->track_next));
}

/* q_out = q_in + z. */
static SBIK_ALWAYS_INLINE void add_vector(int n, const sbik_real *restrict z,
                                          const sbik_real *restrict q_in, sbik_real *restrict q_out)
{
    for (int i = 0; i < n; i++) q_out[i] = q_in[i] + z[i];
}

/* The walk of one step over its candidates: what every level reads. */
typedef struct {
    sbik_solver_impl *s;
    const sbik_tree *tree;
    const sbik_prefix_plan *plan;
    fold_limits lim;
    smallest_seen seen; /* the closed forms' smallest square, a held L */
    sbik_fold *fold;    /* the fold being built */
    sbik_fold *pending; /* the exact fold above the last live level, not applied */
    int pending_live;   /* pending holds the fold the last live level needs */
    sbik_outcome *out;
} prefix_walk;

/* The velocity form of level l for the state st: the plan's choice
 * (plan_form) where the state allows it. */
static SBIK_ALWAYS_INLINE sbik_velocity_form velocity_form_of(const prefix_walk *w, int l,
                                                              const sbik_level_state *st)
{
    sbik_velocity_form form = w->plan->form[l];
    if (form == SBIK_VELOCITY_FOLDED && !w->pending_live) return SBIK_VELOCITY_PLAIN;
    if (form == SBIK_VELOCITY_AND_ROWS && st->kind != SBIK_PROJ_EXACT) return SBIK_VELOCITY_PLAIN;
    return form;
}

/* Level l's velocity (of the form `form`) from the track: N y is there,
 * and but for the next level the rows J N of its fold; returns where
 * those rows are, or NULL: in the track, which the fold of three rows or
 * more reads in place, or copied into s->stack for the closed forms of
 * one or two rows (analyse_fold), which turn them in place. */
static SBIK_ALWAYS_INLINE const sbik_real *tracked_velocity(prefix_walk *w, int n, int l,
                                                            sbik_velocity_form form,
                                                            sbik_level_state *st)
{
    sbik_solver_impl *s = w->s;
    const sbik_prefix_plan *plan = w->plan;
    int rows = tracked_rows(plan, l);
    const sbik_real *track = st->track + track_vector(plan, l) * n;
    if (form != SBIK_VELOCITY_NONE) {
        const sbik_real *y = s->y[w->tree->level_task[l]];
        sbik_real *q_next = s->level_qdot[l + 1];
        add_vector(n, track + rows * n, st->q, q_next);
        if (form == SBIK_VELOCITY_FOLDED)
            subtract_pending(n, w->pending, y, plan->y_shape[l], q_next);
        st->q = q_next;
    }
    if (rows == 0) return NULL;
    if (rows > 2) return track;
    memcpy(s->stack, track, (size_t)(rows * n) * sizeof *s->stack);
    return s->stack;
}

/* Level l's velocity into st->q; returns where the fold's rows J N are
 * when it made them too (s->stack or the track), else NULL. */
static SBIK_ALWAYS_INLINE const sbik_real *level_velocity(prefix_walk *w, int n, int l,
                                                          sbik_level_state *st)
{
    sbik_solver_impl *s = w->s;
    int t = w->tree->level_task[l];
    const sbik_task_record *task = &s->task[t];
    sbik_vec_shape ys = w->plan->y_shape[l];
    sbik_real *q_next = s->level_qdot[l + 1];
    const sbik_real *have_W = NULL;
    sbik_velocity_form form = velocity_form_of(w, l, st);
    if (takes_tracked_velocity(w->plan, l, st)) return tracked_velocity(w, n, l, form, st);
    switch (form) {
    case SBIK_VELOCITY_NONE: return NULL;
    case SBIK_VELOCITY_FOLDED:
        add_velocity(n, st->N, st->kind, s->y[t], ys, st->q, q_next);
        subtract_pending(n, w->pending, s->y[t], ys, q_next);
        break;
    case SBIK_VELOCITY_AND_ROWS:
        velocity_and_rows(n, task->rows, st->N, s->y[t], task->J, st->q, q_next, s->stack);
        have_W = s->stack;
        break;
    case SBIK_VELOCITY_PLAIN: add_velocity(n, st->N, st->kind, s->y[t], ys, st->q, q_next); break;
    }
    st->q = q_next;
    return have_W;
}

/* Whether the fold just found at level l, just above the last live level,
 * stays pending (w->pending, w->pending_live) for that level to apply to
 * its velocity alone, N y - sum_j coef_j (u_j . y) u_j: right wherever
 * N u_j = u_j, as for every fold (damped too) of an orthogonal N, whose
 * u_j lie in the row space of J N. An exact one always does; a damped one
 * where that level takes N y from the track (the folded projector, the
 * general kind, is then never needed). */
static SBIK_ALWAYS_INLINE int keep_pending(prefix_walk *w, int l, sbik_level_state *st)
{
    w->pending_live = st->kind != SBIK_PROJ_GENERAL &&
                      (w->fold->exact || (st->tracking != SBIK_UNTRACKED && l == w->plan->head &&
                                          w->plan->track_next));
    if (!w->pending_live) return 0;
    sbik_fold *swap = w->pending;
    w->pending = w->fold;
    w->fold = swap;
    /* the rank of N with an exact pending fold, which the last live level
     * applies: 0 skips it as any rank-0 level (a damped fold leaves N
     * nonzero) */
    if (w->pending->exact) st->rank -= w->pending->nvec;
    return 1;
}

/* Level l's fold w->fold applied into the state st of level l + 1: its
 * projector and the tracked products. Above the head of a tracked tail
 * the projector is built only where a level reads it: the tracked levels
 * read the track, which stays on below an orthogonal kind, and st->N is
 * then a projector above (SBIK_TRACKED_ONLY). Returns 0, st as it was, where
 * the fold is damped over such a projector, which it then needs
 * (walk_candidate walks the candidate again without the track).
 * (level_N[SBIK_MAX_TASKS] holds no level's projector: the last level
 * builds none.) */
static SBIK_ALWAYS_INLINE int fold_level(prefix_walk *w, int n, int l, sbik_vec_shape row,
                                         sbik_level_state *st)
{
    sbik_solver_impl *s = w->s;
    const sbik_prefix_plan *plan = w->plan;
    int nkind = st->kind, kind = folded_kind(w->fold, nkind, row);
    int tracked = st->tracking != SBIK_UNTRACKED;
    int read =
        !(tracked && plan->tail_tracked && l + 1 >= plan->track_from && kind != SBIK_PROJ_GENERAL);
    if (read && st->tracking == SBIK_TRACKED_ONLY) return 0;
    if (read) {
        apply_fold(n, st->N, nkind, kind, row, w->fold, s->level_N[SBIK_MAX_TASKS],
                   s->level_N[l + 1]);
        st->N = s->level_N[l + 1];
    }
    if (tracked) st->tracking = read ? SBIK_TRACKED : SBIK_TRACKED_ONLY;
    st->kind = kind;
    /* the rank is known while the projector is orthogonal; 0 only then */
    st->rank = kind != SBIK_PROJ_GENERAL ? st->rank - w->fold->nvec : n;
    track_fold(s, n, l, nkind, row, w->fold, st);
    return 1;
}

/* An included level: its velocity, then (when a later level moves) its
 * fold, applied into the projector of the next level or kept pending.
 * Under an exact projector of rank 0 (the rows above span every joint)
 * the level and all below it have nothing left to move: N is zero but for
 * rounding, so they add nothing and build nothing. */
static SBIK_ALWAYS_INLINE int walk_level(prefix_walk *w, int n, int l, sbik_level_state *st)
{
    sbik_solver_impl *s = w->s;
    const sbik_task_record *task = &s->task[w->tree->level_task[l]];
    if (st->rank == 0) return 1;
    int builds = later_level_moves(w->plan, l);
    const sbik_real *have_W = level_velocity(w, n, l, st);
    if (!builds) return 1; /* nothing below moves: no projector needed */
    sbik_vec_shape row = w->plan->row_shape[l];
    analyse_fold(s, n, &w->lim, task->rows, task->J, row, st->N, st->kind, have_W, w->fold,
                 &w->seen, w->out);
    int orthogonal = st->kind != SBIK_PROJ_GENERAL;
    if (orthogonal && w->fold->exact && w->fold->nvec == st->rank) {
        st->rank = 0; /* the fold leaves a zero projector, which no level below reads */
        return 1;
    }
    if (is_above_last_live(w->plan, l) && keep_pending(w, l, st)) return 1;
    /* every direction dropped (a row within rounding of the span of those
     * above): N (I - 0) = N, whatever its kind, and the track holds */
    if (w->fold->nvec == 0) return 1;
    return fold_level(w, n, l, row, st);
}

/* The tracked products under the identity: each tracked level's rows J
 * and y, and the next level's y. */
static void start_track(sbik_solver_impl *s, const sbik_tree *tree, int n,
                        const sbik_prefix_plan *plan)
{
    if (!plan->track_head) return;
    int last = plan->head + plan->track_next;
    for (int l = plan->track_from; l <= last; l++) {
        int t = tree->level_task[l], rows = tracked_rows(plan, l);
        sbik_real *track = s->prefix.track[0] + track_vector(plan, l) * n;
        memcpy(track, s->task[t].J, (size_t)(rows * n) * sizeof *track);
        memcpy(track + rows * n, s->y[t], (size_t)n * sizeof *track);
    }
}

static SBIK_ALWAYS_INLINE void start_walk(sbik_solver_impl *s, const sbik_tree *tree, int n,
                                          sbik_outcome *out, prefix_walk *w)
{
    make_plan(s, tree, &s->prefix.plan);
    w->s = s;
    w->tree = tree;
    w->plan = &s->prefix.plan;
    w->lim.d = sbik_solver_damping(s);
    w->lim.drop2 = w->lim.d.tol * w->lim.d.tol;
    w->lim.eps2 = w->lim.d.eps * w->lim.d.eps;
    w->seen.min_s2 = out->min_singular * out->min_singular;
    w->seen.held = &s->prefix.held;
    w->seen.held->held = 0;
    w->fold = &s->prefix.folds[0];
    w->pending = &s->prefix.folds[1];
    w->pending_live = 0;
    w->out = out;
    /* the top projector is the identity, diag(1 .. 1), in level_N[0] */
    for (int i = 0; i < n; i++) {
        s->level_qdot[0][i] = 0;
        s->level_N[0][i] = 1;
    }
    sbik_level_state top = {s->level_qdot[0],
                            s->level_N[0],
                            s->prefix.track[0],
                            SBIK_PROJ_COORDINATE,
                            n,
                            w->plan->track_head ? SBIK_TRACKED : SBIK_UNTRACKED};
    start_track(s, tree, n, w->plan);
    s->prefix.saved[0] = top;
}

/* Candidate mask's levels from start, whose state st is saved there: an
 * excluded level passes the state on, and is where a later candidate
 * restarts (with that level included), so its state is saved. Below start
 * every enumerated level is excluded (the candidate order), so the
 * included ones are start itself, saved already, and the levels always
 * included. */
static SBIK_ALWAYS_INLINE int walk_from(prefix_walk *w, int n, int start, uint32_t mask,
                                        sbik_level_state *st)
{
    const sbik_tree *tree = w->tree;
    sbik_level_state *saved = w->s->prefix.saved;
    for (int l = start; l < tree->nlevels; l++) {
        int b = tree->level_branch[l];
        if (b >= 0 && !((mask >> b) & 1u)) {
            saved[l] = *st;
            if (is_above_last_live(w->plan, l)) w->pending_live = 0;
            continue;
        }
        if (!walk_level(w, n, l, st)) return 0;
    }
    return 1;
}

/* Candidate mask from start (state st), and where walk_from met a damped
 * fold over a projector it had not built (fold_level), again from the top
 * without the track: the second pass builds every projector, and so does
 * every walk after it, whose saved states it wrote, so this happens once
 * per step at most. What the first pass recorded (singular values,
 * damping) the second records again, to the same least and flags. */
static SBIK_ALWAYS_INLINE void walk_candidate(prefix_walk *w, int n, int start, uint32_t mask,
                                              sbik_level_state *st)
{
    for (int pass = 0; pass < 2; pass++) {
        if (walk_from(w, n, start, mask, st)) return;
        w->s->prefix.saved[0].tracking = SBIK_UNTRACKED;
        *st = w->s->prefix.saved[0];
        start = 0;
    }
}

/* Every candidate in order, each restarting from the state saved at the
 * level of its first changed decision: a candidate that restarts at l
 * agrees with the previous one above l. One that restarts under a
 * projector of rank 0 adds nothing to the velocity there, so its velocity
 * is the previous candidate's, and so is its evaluation (only its mask
 * differs, which keep_if_best ranks). */
static SBIK_ALWAYS_INLINE void walk_candidates(sbik_solver_impl *s, const sbik_tree *tree, int n,
                                               sbik_outcome *out)
{
    prefix_walk w;
    start_walk(s, tree, n, out, &w);
    uint32_t count = (uint32_t)1 << tree->nenumerated, mask = 0;
    candidate_eval ev = {0, 0, 0};
    for (uint32_t c = 0; c < count; c++) {
        int start = c > 0 ? next_candidate(tree, c, &mask) : 0;
        sbik_level_state st = s->prefix.saved[start];
        if (c == 0 || st.rank > 0) {
            walk_candidate(&w, n, start, mask, &st);
            ev = evaluate_fast(s, n, w.plan, st.q);
        }
        keep_if_best(s, n, mask, ev.key, ev.violated, st.q, ev.norm2, out);
    }
    finish_smallest(s, &w.seen, out);
    sbik_real min_sv = sbik_sqrt(w.seen.min_s2);
    if (min_sv < out->min_singular) out->min_singular = min_sv;
}

/*
 * ---- the specialisation layer ----
 *
 * walk_candidates above is the one definition of the walk; walk_for_N is it
 * compiled with the joint count a constant N, for each count of
 * SBIK_SPECIALISED_JOINTS (sbik_config.h), with every helper it calls
 * inlined into it (flatten): the loops over the joints unroll and their
 * counters, tests and index arithmetic go away, which on a small arm is
 * most of what a step costs beside its arithmetic. The arithmetic, and so
 * every result, is the same to the bit (tests/test_walk.c). Each count
 * costs flash (README); other counts take walk_candidates with n read at
 * run time. Chosen here, once per step.
 */
#if defined(__GNUC__) && !defined(__clang__)
/* peel-loops: GCC's -O2 unrolls a loop of constant count only where that
 * does not grow the code; a walk for 4 joints would keep its 4-step loops */
#define SBIK_FLATTEN __attribute__((flatten, noinline, optimize("peel-loops")))
#elif defined(__GNUC__)
#define SBIK_FLATTEN __attribute__((flatten, noinline))
#else
#define SBIK_FLATTEN
#endif
/* The generic walk in a frame of its own too, so that a step's stack holds
 * one walk's frame, not the generic one's under a specialised one. */
#if defined(__GNUC__)
#define SBIK_NOINLINE __attribute__((noinline))
#else
#define SBIK_NOINLINE
#endif
#define SBIK_SPECIALISES(N) ((N) <= SBIK_MAX_JOINTS && ((SBIK_SPECIALISED_JOINTS >> (N)) & 1))
#define SBIK_WALK_FOR(N)                                                              \
    static SBIK_FLATTEN void walk_for_##N(sbik_solver_impl *s, const sbik_tree *tree, \
                                          sbik_outcome *out)                          \
    {                                                                                 \
        walk_candidates(s, tree, N, out);                                             \
    }
#if SBIK_SPECIALISES(2)
SBIK_WALK_FOR(2)
#endif
#if SBIK_SPECIALISES(3)
SBIK_WALK_FOR(3)
#endif
#if SBIK_SPECIALISES(4)
SBIK_WALK_FOR(4)
#endif
#if SBIK_SPECIALISES(5)
SBIK_WALK_FOR(5)
#endif
#if SBIK_SPECIALISES(6)
SBIK_WALK_FOR(6)
#endif
#if SBIK_SPECIALISES(7)
SBIK_WALK_FOR(7)
#endif
#if SBIK_SPECIALISES(8)
SBIK_WALK_FOR(8)
#endif

/* A count that is not specialised is not compiled at all (the preprocessor
 * drops it, at every optimisation level: -O0 and coverage builds too). */
#define SBIK_WALK_CASE(N) \
    case N: walk_for_##N(s, tree, out); return;

static SBIK_NOINLINE void walk_generic(sbik_solver_impl *s, const sbik_tree *tree,
                                       sbik_outcome *out)
{
    walk_candidates(s, tree, s->n, out);
}

static void enumerate_shared_prefix(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    switch (s->n) {
#if SBIK_SPECIALISES(2)
        SBIK_WALK_CASE(2)
#endif
#if SBIK_SPECIALISES(3)
        SBIK_WALK_CASE(3)
#endif
#if SBIK_SPECIALISES(4)
        SBIK_WALK_CASE(4)
#endif
#if SBIK_SPECIALISES(5)
        SBIK_WALK_CASE(5)
#endif
#if SBIK_SPECIALISES(6)
        SBIK_WALK_CASE(6)
#endif
#if SBIK_SPECIALISES(7)
        SBIK_WALK_CASE(7)
#endif
#if SBIK_SPECIALISES(8)
        SBIK_WALK_CASE(8)
#endif
    default: break;
    }
    walk_generic(s, tree, out);
}

/* ---- 4. the reference method ---- */

/* reference §4 by its definition, every candidate from scratch: at each level the
 * stacked Jacobian of the included tasks above it, its projector, and the
 * task's own pseudoinverse. */
static SBIK_NOINLINE void enumerate_reference(sbik_solver_impl *s, const sbik_tree *tree,
                                              sbik_outcome *out)
{
    int n = s->n, e = tree->nenumerated;
    sbik_damping d = sbik_solver_damping(s);
    sbik_real *qdot = s->level_qdot[0];
    sbik_real *N = s->level_N[0];
    sbik_real *y = s->level_qdot[1];
    uint32_t count = (uint32_t)1 << e, mask = 0;
    for (uint32_t c = 0; c < count; c++) {
        if (c > 0) next_candidate(tree, c, &mask);
        int stacked = 0;
        for (int i = 0; i < n; i++) qdot[i] = 0;
        for (int l = 0; l < tree->nlevels; l++) {
            if (!level_included(tree, l, mask)) continue;
            int t = tree->level_task[l];
            const sbik_task_record *task = &s->task[t];
            sbik_pinv_info info;
            sbik_status st = sbik_nullspace_of(stacked, n, s->stack, &d, N, &info, &s->svd);
            if (st == SBIK_WARN_NOT_CONVERGED) out->not_converged = 1;
            if (stacked > 0 && info.min_singular < out->min_singular) {
                out->min_singular = info.min_singular;
            }
            if (info.damped) out->damped = 1;
            sbik_apply_pinv(s, task->rows, task->J, s->sigma_ref[t], y, out);
            for (int i = 0; i < n; i++) qdot[i] += sbik_vdot(n, N + i * n, y);
            memcpy(s->stack + stacked * n, task->J, (size_t)(task->rows * n) * sizeof *task->J);
            stacked += task->rows;
        }
        consider(s, tree, mask, qdot, out);
    }
}

void sbik_enumerate(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    if (s->method == SBIK_METHOD_REFERENCE) {
        enumerate_reference(s, tree, out);
    } else {
        enumerate_shared_prefix(s, tree, out);
    }
}

void sbik_enumeration_work(const sbik_solver_impl *s, const sbik_tree *tree, long *candidates,
                           long *projector_svds, long *projector_rows)
{
    long svds = 0, rows = 0;
    uint32_t count = (uint32_t)1 << tree->nenumerated, mask = 0;
    for (uint32_t c = 0; c < count; c++) {
        int start = c > 0 ? next_candidate(tree, c, &mask) : 0;
        /* every level but the last has levels after it, which some
         * candidate includes: its projector is counted */
        for (int l = start; l + 1 < tree->nlevels; l++) {
            if (level_included(tree, l, mask)) {
                svds++;
                rows += s->task[tree->level_task[l]].rows;
            }
        }
    }
    /* and the one candidate a step may walk again from the top
     * (walk_candidate): every level but the last once more */
    for (int l = 0; l + 1 < tree->nlevels; l++) {
        svds++;
        rows += s->task[tree->level_task[l]].rows;
    }
    *candidates = (long)count;
    *projector_svds = svds;
    *projector_rows = rows;
}
