/*
 * enumerate.c - the candidates of one step (reference §4) and the a-posteriori
 * choice among them (reference §5).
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
 * (see "the shared-prefix method" below for how it is made cheap); where a
 * singular value lies in the damped band (tol < s < eps) it is that form as
 * written, which differs from the stacked reference near singularities, as
 * reference §4 allows. The reference method is reference §4's definition, unchanged.
 */
#include <limits.h>
#include <string.h>
#include "solver_internal.h"
#include "svd_internal.h"
#include "real_math.h"
#include "vec.h"

static uint32_t reverse_bits(uint32_t c, int bits)
{
    uint32_t r = 0;
    for (int b = 0; b < bits; b++) r |= ((c >> b) & 1u) << (bits - 1 - b);
    return r;
}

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

/* The level at which candidate c > 0 first differs from c - 1: the
 * decisions at and below its lowest set bit changed, the highest of them is
 * enumerated task e - 1 - lowest_bit(c). */
static int restart_level(const sbik_tree *tree, uint32_t c)
{
    return tree->branch_level[tree->nenumerated - 1 - lowest_bit(c)];
}

/* Whether level l of tree is included in the candidate of mask. */
static int level_included(const sbik_tree *tree, int l, uint32_t mask)
{
    int b = tree->level_branch[l];
    return b < 0 || ((mask >> b) & 1u);
}

/* The trace ran sbik_solver_init on s (which cleared `stepping`): the step
 * can no longer mean anything, and the step's end returns SBIK_ERR_STATE.
 * Rather than test for this once per candidate in the hot loops, the loops
 * run to their end harmlessly: the tables init zeroed are made valid again
 * (every saved velocity a zero vector; projectors NULL are the identity,
 * zeroed plans and tasks are rows of zeros), and what they compute into
 * the scratch is discarded. */
static void abandon_step(sbik_solver_impl *s, sbik_outcome *out)
{
    out->aborted = 1;
    for (int l = 0; l <= SBIK_MAX_TASKS; l++) s->prefix.q_of[l] = s->level_qdot[0];
}

/* reference §5 steps 2-4: keep the candidate of rank (mask, key, norm2)
 * when it beats the best so far (sbik_candidate_better). */
static inline void keep_if_best(sbik_solver_impl *s, uint32_t mask, uint32_t key, uint32_t violated,
                                const sbik_real *qdot, sbik_real norm2, sbik_outcome *out)
{
    int n = s->n;
    sbik_candidate_rank rank;
    rank.key = key;
    rank.norm2 = norm2;
    rank.mask = mask;
    out->candidates++;
    if (s->trace) {
        s->trace(s->trace_user, mask, n, qdot, sbik_sqrt(norm2), violated);
        if (!s->stepping) abandon_step(s, out);
    }
    if (mask == out->keep_mask) { /* the previous choice, for continuity (motion.c) */
        out->have_keep = 1;
        out->keep = rank;
        out->keep_violated = violated;
        memcpy(s->motion.kept_qdot, qdot, (size_t)n * sizeof *qdot);
    }
    if (out->have_best && !sbik_candidate_better(&rank, &out->best)) return;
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
    keep_if_best(s, mask, key, violated, qdot, sbik_vdot(s->n, qdot, qdot), out);
}

/*
 * ---- the shared-prefix method ----
 *
 * Projectors by the recursive form of reference §4, N' = N (I - W^+ W) with
 * W = J N, W^+ W = V diag(c_j) V^T and c_j = s_j g(s_j) the damped gains of
 * W's singular values. Two facts make it cheap:
 *
 * - While every fold so far had each c_j equal to 1 (s_j >= eps, or no
 *   damping) or 0 (dropped), N is the orthogonal projector onto the null
 *   space of the rows folded so far: symmetric and idempotent. The columns
 *   of V lie in the row space of W = J N, which is inside N's range, so
 *   N v_j = v_j and the fold is N' = N - sum_j v_j v_j^T: symmetric rank-one
 *   updates, no product with N. The flag `exact` of a level says N is such
 *   a projector; a damped fold (0 < c_j < 1) clears it for the levels below
 *   it, which then use N' = N - sum_j c_j (N v_j) v_j^T, the recursive form
 *   as written.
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
 * cover the projectors built).
 */

/* -2: all n entries of x are zero; k >= 0: only x[k] is nonzero; -1: more. */
static int single_nonzero(int n, const sbik_real *x)
{
    int at = -2;
    for (int i = 0; i < n; i++) {
        if (x[i] == 0) continue;
        if (at != -2) return -1;
        at = i;
    }
    return at;
}

/* The per-step tables (sbik_prefix_plan, sbik_fold) live in the solver,
 * not on the stack: see sbik_solver.h. */

static void make_plan(const sbik_solver_impl *s, const sbik_tree *tree, sbik_prefix_plan *plan)
{
    int n = s->n;
    plan->last_live = -1;
    for (int l = 0; l < tree->nlevels; l++) {
        const sbik_task_record *task = &s->task[tree->level_task[l]];
        plan->row_single[l] = task->rows == 1 ? single_nonzero(n, task->J) : -1;
        if (plan->row_single[l] == -2) plan->row_single[l] = -1; /* zero row: general path */
        plan->y_single[l] = single_nonzero(n, s->y[tree->level_task[l]]);
        if (plan->y_single[l] != -2) plan->last_live = l;
    }
    plan->nunit = 0;
    plan->ndense = 0;
    for (int i = 0; i < tree->nactive; i++) {
        int t = tree->active_task[i];
        const sbik_real *J = s->task[t].J;
        sbik_real side = (sbik_real)s->step_side[t];
        uint32_t key = sbik_violation_bit(tree->nactive, i), task = (uint32_t)1 << t;
        int at = single_nonzero(n, J);
        if (at >= 0) {
            int u = plan->nunit++;
            plan->unit_at[u] = at;
            plan->unit_coef[u] = side * J[at];
            plan->unit_key[u] = key;
            plan->unit_task[u] = task;
        } else if (at == -1) {
            int d = plan->ndense++;
            plan->dense_J[d] = J;
            plan->dense_side[d] = side;
            plan->dense_key[d] = key;
            plan->dense_task[d] = task;
        }
    }
}

/* consider() with the rows classified by the plan: the first two dense
 * rows' rates share the pass of the norm. */
static void consider_fast(sbik_solver_impl *s, const sbik_prefix_plan *plan, uint32_t mask,
                          const sbik_real *restrict qdot, sbik_outcome *out)
{
    int n = s->n, nd = plan->ndense;
    sbik_real vtol = s->params.vtol;
    const sbik_real *J0 = nd > 0 ? plan->dense_J[0] : qdot;
    const sbik_real *J1 = nd > 1 ? plan->dense_J[1] : qdot;
    sbik_real norm2 = 0, r0 = 0, r1 = 0;
    for (int j = 0; j < n; j++) {
        sbik_real qj = qdot[j];
        norm2 += qj * qj;
        r0 += J0[j] * qj;
        r1 += J1[j] * qj;
    }
    uint32_t key = 0, violated = 0;
    for (int u = 0; u < plan->nunit; u++) {
        if (!(plan->unit_coef[u] * qdot[plan->unit_at[u]] <= vtol)) {
            key |= plan->unit_key[u];
            violated |= plan->unit_task[u];
        }
    }
    if (nd > 0 && !(plan->dense_side[0] * r0 <= vtol)) {
        key |= plan->dense_key[0];
        violated |= plan->dense_task[0];
    }
    if (nd > 1 && !(plan->dense_side[1] * r1 <= vtol)) {
        key |= plan->dense_key[1];
        violated |= plan->dense_task[1];
    }
    for (int d = 2; d < nd; d++) {
        if (!(plan->dense_side[d] * sbik_vdot(n, plan->dense_J[d], qdot) <= vtol)) {
            key |= plan->dense_key[d];
            violated |= plan->dense_task[d];
        }
    }
    keep_if_best(s, mask, key, violated, qdot, norm2, out);
}

/* q_out = q_in + N y; N NULL is the identity; ys is single_nonzero(y) != -2;
 * sym: N is symmetric, so N y is a sum of N's rows (independent per entry,
 * no chain of additions per dot product). */
static void add_velocity(int n, const sbik_real *restrict N, int sym,
                         const sbik_real *restrict y, int ys, const sbik_real *restrict q_in,
                         sbik_real *restrict q_out)
{
    if (!N) {
        for (int i = 0; i < n; i++) q_out[i] = q_in[i] + y[i];
    } else if (ys >= 0) {
        sbik_real yk = y[ys];
        for (int i = 0; i < n; i++) q_out[i] = q_in[i] + N[i * n + ys] * yk;
    } else if (sym) {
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

/* W (rows x n) = J N; N NULL is the identity; single: the only nonzero of
 * a 1-row J, or -1. */
static void project_rows(int n, int rows, const sbik_real *restrict J, int single,
                         const sbik_real *restrict N, sbik_real *restrict W)
{
    if (!N) {
        memcpy(W, J, (size_t)(rows * n) * sizeof *J);
        return;
    }
    if (single >= 0) {
        sbik_real a = J[single];
        const sbik_real *Nk = N + single * n;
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

/* The level's velocity and the rows of its fold in one pass over the
 * symmetric N: q_out = q_in + N y and W (rows x n) = J N. */
static void velocity_and_rows(int n, int rows, const sbik_real *restrict N,
                              const sbik_real *restrict y, const sbik_real *restrict J,
                              const sbik_real *restrict q_in, sbik_real *restrict q_out,
                              sbik_real *restrict W)
{
    int i = 0;
    if (rows == 1) {
        /* four columns at a time, in registers: q_out, W's row */
        for (; i + 4 <= n; i += 4) {
            sbik_real q0 = q_in[i], q1 = q_in[i + 1], q2 = q_in[i + 2], q3 = q_in[i + 3];
            sbik_real u0 = 0, u1 = 0, u2 = 0, u3 = 0;
            for (int k = 0; k < n; k++) {
                const sbik_real *Nk = N + k * n + i;
                sbik_real yk = y[k], ja = J[k];
                sbik_real n0 = Nk[0], n1 = Nk[1], n2 = Nk[2], n3 = Nk[3];
                q0 += n0 * yk;
                q1 += n1 * yk;
                q2 += n2 * yk;
                q3 += n3 * yk;
                u0 += ja * n0;
                u1 += ja * n1;
                u2 += ja * n2;
                u3 += ja * n3;
            }
            q_out[i] = q0;
            q_out[i + 1] = q1;
            q_out[i + 2] = q2;
            q_out[i + 3] = q3;
            W[i] = u0;
            W[i + 1] = u1;
            W[i + 2] = u2;
            W[i + 3] = u3;
        }
        for (; i < n; i++) {
            sbik_real q = q_in[i], u = 0;
            for (int k = 0; k < n; k++) {
                sbik_real nk = N[k * n + i];
                q += nk * y[k];
                u += J[k] * nk;
            }
            q_out[i] = q;
            W[i] = u;
        }
        return;
    }
    if (rows == 2) {
        /* four columns at a time: q_out, W's two rows */
        const sbik_real *J1 = J + n;
        sbik_real *W1 = W + n;
        for (; i + 4 <= n; i += 4) {
            sbik_real q0 = q_in[i], q1 = q_in[i + 1], q2 = q_in[i + 2], q3 = q_in[i + 3];
            sbik_real u0 = 0, u1 = 0, u2 = 0, u3 = 0, v0 = 0, v1 = 0, v2 = 0, v3 = 0;
            for (int k = 0; k < n; k++) {
                const sbik_real *Nk = N + k * n + i;
                sbik_real yk = y[k], ja = J[k], jb = J1[k];
                sbik_real n0 = Nk[0], n1 = Nk[1], n2 = Nk[2], n3 = Nk[3];
                q0 += n0 * yk;
                q1 += n1 * yk;
                q2 += n2 * yk;
                q3 += n3 * yk;
                u0 += ja * n0;
                u1 += ja * n1;
                u2 += ja * n2;
                u3 += ja * n3;
                v0 += jb * n0;
                v1 += jb * n1;
                v2 += jb * n2;
                v3 += jb * n3;
            }
            q_out[i] = q0;
            q_out[i + 1] = q1;
            q_out[i + 2] = q2;
            q_out[i + 3] = q3;
            W[i] = u0;
            W[i + 1] = u1;
            W[i + 2] = u2;
            W[i + 3] = u3;
            W1[i] = v0;
            W1[i + 1] = v1;
            W1[i + 2] = v2;
            W1[i + 3] = v3;
        }
        for (; i < n; i++) {
            sbik_real q = q_in[i], u = 0, v = 0;
            for (int k = 0; k < n; k++) {
                sbik_real nk = N[k * n + i];
                q += nk * y[k];
                u += J[k] * nk;
                v += J1[k] * nk;
            }
            q_out[i] = q;
            W[i] = u;
            W1[i] = v;
        }
        return;
    }
    add_velocity(n, N, 1, y, -1, q_in, q_out);
    project_rows(n, rows, J, -1, N, W);
}

/* Record singular value sv of a projector in out and say what its gain
 * c = sv g(sv) is: 0 (dropped), 1 (exactly one: not damped) or 2 (damped,
 * 0 < c < 1). The damped flag as sbik_apply_pinv sets it. */
static int classify(const sbik_damping *d, sbik_real sv, sbik_outcome *out)
{
    if (sv < out->min_singular) out->min_singular = sv;
    if (!(sv > d->tol)) {
        out->damped = 1;
        return 0;
    }
    if (sv >= d->eps || d->lambda_max == 0) return 1;
    out->damped = 1;
    return 2;
}

/* The step's damping parameters and the squares of its thresholds, which
 * the closed forms compare with: found once per step. */
typedef struct {
    sbik_damping d;
    sbik_real drop2, eps2;  /* tol^2 (tol >= SBIK_SINGULAR_MIN), eps^2 */
} fold_limits;

/* Within the input range (sbik_solver.h) the squares of the closed forms
 * need no scaling. Above: a projected row is at most its Jacobian row,
 * n * SBIK_INPUT_MAX^2, far inside the safe band. Below: the step's tol is
 * at least SBIK_SINGULAR_MIN, whose square is normal, and a square at or
 * below tol^2 is dropped, so 1/s2 and every sum of squares kept stay
 * normal and finite. */

/* classify() for a singular value given by its square s2 (the closed forms):
 * no square root on the way; the smallest square met goes to *min_s2 (its
 * root joins out->min_singular at the end of the step). */
static int classify_squared(const fold_limits *lim, sbik_real s2, sbik_real *min_s2,
                            sbik_outcome *out)
{
    if (s2 < *min_s2) *min_s2 = s2;
    if (!(s2 > lim->drop2)) {
        out->damped = 1;
        return 0;
    }
    if (s2 >= lim->eps2 || lim->d.lambda_max == 0) return 1;
    out->damped = 1;
    return 2;
}


/* Nout = Nin - sum_j coef[j] u_j u_j^T for a symmetric Nin (NULL: the
 * identity). Entry (i, k) subtracts coef[j] * (u_j[i] * u_j[k]), the same
 * rounded number as entry (k, i), so each entry above the diagonal is
 * computed once and stored at both places: Nout is exactly symmetric too.
 * One vector (the common fold) has its own loop. */
static void update_exact(int n, const sbik_real *restrict Nin, const sbik_fold *f,
                         sbik_real *restrict Nout)
{
    if (f->nvec == 1) {
        const sbik_real *u = f->vec[0];
        sbik_real c = f->coef[0];
        for (int i = 0; i < n; i++) {
            sbik_real ui = u[i];
            sbik_real *Oi = Nout + i * n;
            if (Nin) {
                const sbik_real *Ni = Nin + i * n;
                Oi[i] = Ni[i] - c * (ui * ui);
                for (int k = i + 1; k < n; k++) {
                    sbik_real v = Ni[k] - c * (ui * u[k]);
                    Oi[k] = v;
                    Nout[k * n + i] = v;
                }
            } else {
                Oi[i] = 1 - c * (ui * ui);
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
            sbik_real v = Nin ? Nin[i * n + k] : (sbik_real)(i == k);
            for (int j = 0; j < f->nvec; j++) v -= f->coef[j] * (f->vec[j][i] * f->vec[j][k]);
            Nout[i * n + k] = v;
            Nout[k * n + i] = v;
        }
    }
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
 * (No scaling: see classify_squared.) */
static void orthogonalise_rows(int n, sbik_real *restrict a, sbik_real *restrict b,
                              sbik_real *a2, sbik_real *b2)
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
     * rounding noise, dropped by classify_squared): keep it finite */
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

/* The fold of a level: W = J Nin (rows x n, Nin NULL the identity) into
 * s->stack, its singular values (recorded in out) and W^+ W into f. The
 * vectors live in s->stack or s->svd until the next fold. */
static void analyse_fold(sbik_solver_impl *s, const fold_limits *lim, int rows, const sbik_real *J,
                         int single, const sbik_real *Nin, int have_W, sbik_fold *f,
                         sbik_real *min_s2, sbik_outcome *out)
{
    int n = s->n;
    const sbik_damping *d = &lim->d;
    sbik_real *W = s->stack;
    f->nvec = 0;
    f->exact = 1;
    if (!have_W) project_rows(n, rows, J, single, Nin, W);

    if (rows <= 2 && rows < n) {
        /* Closed forms: the (rotated) rows are s_j v_j. */
        sbik_real norm2[2];
        if (rows == 2) {
            orthogonalise_rows(n, W, W + n, &norm2[0], &norm2[1]);
        } else {
            norm2[0] = sbik_vdot(n, W, W);
        }
        for (int r = 0; r < rows; r++) {
            sbik_real *w = W + r * n;
            sbik_real s2 = norm2[r];
            int kind = classify_squared(lim, s2, min_s2, out);
            if (kind == 0) continue;
            f->vec[f->nvec] = w;
            f->coef[f->nvec] = kind == 1 ? 1 / s2
                                         : sbik_damping_fraction(d, sbik_sqrt(s2)) / s2;
            if (kind == 2) f->exact = 0;
            f->nvec++;
        }
        return;
    }

    sbik_status st = sbik_svd_factor(rows, n, W, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->not_converged = 1;
    if (SBIK_FAILED(st)) return; /* cannot happen: sizes, finiteness and range are checked */
    for (int j = 0; j < s->svd.cols; j++) {
        sbik_real sv = s->svd.s[j];
        int kind = classify(d, sv, out);
        if (kind == 0) continue;
        f->vec[f->nvec] = sbik_svd_vcol(&s->svd, j);
        f->coef[f->nvec] = kind == 1 ? 1 : sbik_damping_fraction(d, sv);
        if (kind == 2) f->exact = 0;
        f->nvec++;
    }
}

/* Nout = Nin (I - W^+ W) from f; exact: Nin is an orthogonal projector.
 * Returns whether Nout is one. */
static int apply_fold(int n, const sbik_real *Nin, int exact, const sbik_fold *f,
                      sbik_real *Nout)
{
    if (exact && f->exact) {
        update_exact(n, Nin, f, Nout);
        return 1;
    }
    update_general(n, Nin, f, Nout);
    return 0;
}

/* q_out = q_in + (N - sum_j coef[j] u_j u_j^T) y for the exact projector N
 * (symmetric, NULL the identity) and an exact fold f of it not applied yet:
 * the last live level needs only this product, not the projector. */
static void add_velocity_folded(int n, const sbik_real *N, const sbik_fold *f,
                                const sbik_real *y, int ys, const sbik_real *q_in,
                                sbik_real *q_out)
{
    add_velocity(n, N, 1, y, ys, q_in, q_out);
    for (int j = 0; j < f->nvec; j++) {
        const sbik_real *u = f->vec[j];
        sbik_real uy = ys >= 0 ? u[ys] * y[ys] : sbik_vdot(n, u, y);
        sbik_real a = f->coef[j] * uy;
        /* coef (u.y) ~ |y| / |u| can overflow in float inside the input range
         * (|y| up to 2e35, |u| down to SBIK_SINGULAR_MIN): the other
         * grouping, (coef u_i) ~ 1/|u| times (u.y) ~ |u| |y|, does not. In
         * double the bound is 2e202 / 1e-100, finite, and the test
         * compiles away. */
        if (SBIK_REAL_IS_FLOAT && !isfinite(a)) {
            for (int i = 0; i < n; i++) q_out[i] -= (f->coef[j] * u[i]) * uy;
            continue;
        }
        for (int i = 0; i < n; i++) q_out[i] -= a * u[i];
    }
}

static void enumerate_shared_prefix(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    int n = s->n, e = tree->nenumerated, nlevels = tree->nlevels;
    sbik_prefix_plan *plan = &s->prefix.plan;
    make_plan(s, tree, plan);
    int last = plan->last_live;
    fold_limits lim;
    lim.d = sbik_solver_damping(s);
    lim.drop2 = lim.d.tol * lim.d.tol;
    lim.eps2 = lim.d.eps * lim.d.eps;
    sbik_real min_s2 = out->min_singular * out->min_singular;
    /* What is in force before the current level: q the velocity sum, N the
     * projector (NULL = identity), exact whether that is an orthogonal
     * projector; an excluded level passes them on unchanged. They are saved
     * at each branch level (q_of[l], N_of[l], exact_of[l]), where later
     * candidates restart: a candidate that restarts at l agrees with the
     * previous one above l. The level just above the last live one keeps
     * an exact fold in pending instead of building the projector
     * (pending_live). */
    const sbik_real **q_of = s->prefix.q_of;
    const sbik_real **N_of = s->prefix.N_of;
    int *exact_of = s->prefix.exact_of;
    sbik_fold *fold = &s->prefix.folds[0], *pending = &s->prefix.folds[1];
    int pending_live = 0;
    for (int i = 0; i < n; i++) s->level_qdot[0][i] = 0;
    q_of[0] = s->level_qdot[0];
    N_of[0] = NULL;
    exact_of[0] = 1;
    uint32_t count = (uint32_t)1 << e;
    uint32_t mask = 0;
    for (uint32_t c = 0; c < count; c++) {
        int start = 0;
        if (c > 0) {
            /* c's bits 0..h flipped (h its lowest set bit): mask's top h+1 of e */
            int h = lowest_bit(c);
            mask ^= (((uint32_t)2 << h) - 1) << (e - 1 - h);
            start = tree->branch_level[e - 1 - h];
        }
        const sbik_real *q = q_of[start], *N = N_of[start];
        int exact = exact_of[start];
        for (int l = start; l < nlevels; l++) {
            int b = tree->level_branch[l];
            if (b >= 0) {
                q_of[l] = q;
                N_of[l] = N;
                exact_of[l] = exact;
                if (!((mask >> b) & 1u)) {
                    if (l + 1 == last) pending_live = 0;
                    continue;
                }
            }
            int t = tree->level_task[l];
            const sbik_task_record *task = &s->task[t];
            int ys = plan->y_single[l];
            int builds = l < last, have_W = 0;
            sbik_real *q_next = s->level_qdot[l + 1];
            if (ys == -2) {
                /* no velocity of its own: q passes */
            } else if (l == last && pending_live) {
                add_velocity_folded(n, N, pending, s->y[t], ys, q, q_next);
                q = q_next;
            } else if (builds && N && exact && ys == -1 && plan->row_single[l] == -1) {
                velocity_and_rows(n, task->rows, N, s->y[t], task->J, q, q_next, s->stack);
                have_W = 1;
                q = q_next;
            } else {
                add_velocity(n, N, exact, s->y[t], ys, q, q_next);
                q = q_next;
            }
            if (!builds) continue; /* nothing below moves: no projector needed */
            analyse_fold(s, &lim, task->rows, task->J, plan->row_single[l], N, have_W, fold,
                         &min_s2, out);
            if (l + 1 == last) {
                pending_live = exact && fold->exact;
                if (pending_live) {
                    sbik_fold *swap = pending;
                    pending = fold;
                    fold = swap;
                    continue;
                }
            }
            exact = apply_fold(n, N, exact, fold, s->level_N[l + 1]);
            N = s->level_N[l + 1];
        }
        consider_fast(s, plan, mask, q, out);
    }
    sbik_real min_sv = sbik_sqrt(min_s2);
    if (min_sv < out->min_singular) out->min_singular = min_sv;
}

/* reference §4 by its definition, every candidate from scratch: at each level the
 * stacked Jacobian of the included tasks above it, its projector, and the
 * task's own pseudoinverse. */
static void enumerate_reference(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    int n = s->n, e = tree->nenumerated;
    sbik_damping d = sbik_solver_damping(s);
    sbik_real *qdot = s->level_qdot[0];
    sbik_real *N = s->level_N[0];
    sbik_real *y = s->level_qdot[1];
    uint32_t count = (uint32_t)1 << e;
    for (uint32_t mask = 0; mask < count; mask++) {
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

/* Whether level l has levels after it (every level is included in some
 * candidate: an equality task always, an active task in half of them). */
static int has_later_level(const sbik_tree *tree, int l)
{
    return l + 1 < tree->nlevels;
}

void sbik_enumeration_work(const sbik_solver_impl *s, const sbik_tree *tree, long *candidates,
                           long *projector_svds, long *projector_rows)
{
    int e = tree->nenumerated;
    long svds = 0, rows = 0;
    uint32_t count = (uint32_t)1 << e;
    for (uint32_t c = 0; c < count; c++) {
        int start = 0;
        if (c > 0) start = restart_level(tree, c);
        uint32_t mask = reverse_bits(c, e);
        for (int l = start; l < tree->nlevels; l++) {
            if (level_included(tree, l, mask) && has_later_level(tree, l)) {
                svds++;
                rows += s->task[tree->level_task[l]].rows;
            }
        }
    }
    *candidates = (long)count;
    *projector_svds = svds;
    *projector_rows = rows;
}
