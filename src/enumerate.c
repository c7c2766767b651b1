/*
 * enumerate.c - the candidates of one step (SPEC §4) and the a-posteriori
 * choice among them (SPEC §5).
 *
 * Candidate c (0 <= c < 2^e, e enumerated tasks) includes enumerated task b
 * when bit (e-1-b) of c is set, so that consecutive values of c agree on the
 * decisions of the highest-priority tasks and differ only below the highest
 * bit that changed. The shared-prefix method keeps, per level of the tree,
 * the velocity sum and the projector reached so far, and restarts each
 * candidate at the level of the first decision that changed: every prefix
 * is computed once. The candidate's mask (bit b: task b included) is c with
 * its e bits reversed.
 */
#include <string.h>
#include "solver_internal.h"
#include "svd_internal.h"
#include "real_math.h"

static uint32_t reverse_bits(uint32_t c, int bits)
{
    uint32_t r = 0;
    for (int b = 0; b < bits; b++) r |= ((c >> b) & 1u) << (bits - 1 - b);
    return r;
}

/* Index of the highest set bit of x > 0. */
static int highest_bit(uint32_t x)
{
    int h = 0;
    while (x >>= 1) h++;
    return h;
}

/* Whether level l of tree is included in the candidate of mask. */
static int level_included(const sbik_tree *tree, int l, uint32_t mask)
{
    int b = tree->level_branch[l];
    return b < 0 || ((mask >> b) & 1u);
}

/* SPEC §5: score the candidate qdot of mask and keep it when it beats the
 * best so far (smaller violation vector, then larger norm, then smaller
 * mask). */
static void consider(sbik_solver *s, const sbik_tree *tree, uint32_t mask,
                     const sbik_real *qdot, sbik_outcome *out)
{
    int n = s->n;
    uint32_t key = 0, violated = 0;
    for (int i = 0; i < tree->nactive; i++) {
        int t = tree->active_task[i];
        sbik_real rate = (sbik_real)s->step_side[t] * sbik_dot(n, s->task[t].J, qdot);
        if (!(rate <= s->params.vtol)) {
            key |= (uint32_t)1 << (tree->nactive - 1 - i);
            violated |= (uint32_t)1 << t;
        }
    }
    sbik_real norm2 = sbik_dot(n, qdot, qdot);
    out->candidates++;
    if (s->trace) s->trace(s->trace_user, mask, n, qdot, sbik_sqrt(norm2), violated);

    int better = !out->have_best || key < out->best_key ||
                 (key == out->best_key &&
                  (norm2 > out->best_norm2 || (norm2 == out->best_norm2 && mask < out->best_mask)));
    if (!better) return;
    out->have_best = 1;
    out->best_key = key;
    out->best_norm2 = norm2;
    out->best_mask = mask;
    out->best_violated = violated;
    memcpy(s->best_qdot, qdot, (size_t)n * sizeof *qdot);
}

/* Nout = Nin (I - W^+ W), W = J Nin (rows x n): the recursive projector of
 * SPEC §4. Nin NULL stands for the identity. */
static void fold_projector(sbik_solver *s, int rows, const sbik_real *J, const sbik_real *Nin,
                           sbik_real *Nout, sbik_outcome *out)
{
    int n = s->n;
    sbik_real *W = s->stack;
    if (Nin) {
        sbik_mat_mul(rows, n, n, J, Nin, W);
    } else {
        memcpy(W, J, (size_t)(rows * n) * sizeof *J);
    }
    sbik_damping d = sbik_solver_damping(s);
    sbik_status st = sbik_svd_factor(rows, n, W, 0, &s->svd, NULL);
    if (st == SBIK_WARN_NOT_CONVERGED) out->not_converged = 1;

    if (Nin) {
        memcpy(Nout, Nin, (size_t)(n * n) * sizeof *Nin);
    } else {
        for (int i = 0; i < n * n; i++) Nout[i] = 0;
        for (int i = 0; i < n; i++) Nout[i * n + i] = 1;
    }
    if (SBIK_FAILED(st)) return;
    for (int j = 0; j < s->svd.cols; j++) {
        sbik_real sv = s->svd.s[j];
        if (sv < out->min_singular) out->min_singular = sv;
        if (sv < d.eps && (!(sv > d.tol) || d.lambda_max > 0)) out->damped = 1;
        sbik_real c = sv * sbik_damping_gain(&d, sv);
        if (c == 0) continue;
        const sbik_real *v = sbik_svd_vcol(&s->svd, j);
        /* Nout -= c (Nin v) v^T */
        sbik_real Nv[SBIK_MAX_JOINTS];
        if (Nin) {
            sbik_mat_vec(n, n, Nin, v, Nv);
        } else {
            memcpy(Nv, v, (size_t)n * sizeof *v);
        }
        for (int i = 0; i < n; i++) {
            sbik_real cNv = c * Nv[i];
            for (int k = 0; k < n; k++) Nout[i * n + k] -= cNv * v[k];
        }
    }
}

/* Levels after l that are included in some candidate (every level is: an
 * equality task always, an active task in half of them). */
static int has_later_level(const sbik_tree *tree, int l)
{
    return l + 1 < tree->nlevels;
}

static void enumerate_shared_prefix(sbik_solver *s, const sbik_tree *tree, sbik_outcome *out)
{
    int n = s->n, e = tree->nenumerated;
    /* level_N_of[l]: the projector in force before level l, NULL = identity.
     * An excluded level passes its projector on unchanged. */
    const sbik_real *N_of[SBIK_MAX_TASKS + 1];
    N_of[0] = NULL;
    for (int i = 0; i < n; i++) s->level_qdot[0][i] = 0;
    uint32_t count = (uint32_t)1 << e;
    for (uint32_t c = 0; c < count; c++) {
        int start = 0;
        if (c > 0) start = tree->branch_level[e - 1 - highest_bit(c ^ (c - 1))];
        uint32_t mask = reverse_bits(c, e);
        for (int l = start; l < tree->nlevels; l++) {
            int t = tree->level_task[l];
            const sbik_real *N = N_of[l];
            sbik_real *q_in = s->level_qdot[l];
            sbik_real *q_out = s->level_qdot[l + 1];
            if (!level_included(tree, l, mask)) {
                memcpy(q_out, q_in, (size_t)n * sizeof *q_in);
                N_of[l + 1] = N;
                continue;
            }
            /* q_out = q_in + N y_t */
            const sbik_real *y = s->y[t];
            if (N) {
                for (int i = 0; i < n; i++) q_out[i] = q_in[i] + sbik_dot(n, N + i * n, y);
            } else {
                for (int i = 0; i < n; i++) q_out[i] = q_in[i] + y[i];
            }
            if (has_later_level(tree, l)) {
                fold_projector(s, s->task[t].rows, s->task[t].J, N, s->level_N[l + 1], out);
                N_of[l + 1] = s->level_N[l + 1];
            }
        }
        consider(s, tree, mask, s->level_qdot[tree->nlevels], out);
    }
}

/* SPEC §4 by its definition, every candidate from scratch: at each level the
 * stacked Jacobian of the included tasks above it, its projector, and the
 * task's own pseudoinverse. */
static void enumerate_reference(sbik_solver *s, const sbik_tree *tree, sbik_outcome *out)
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
            sbik_status st = sbik_nullspace(stacked, n, s->stack, &d, N, &info, &s->svd);
            if (st == SBIK_WARN_NOT_CONVERGED) out->not_converged = 1;
            if (stacked > 0 && info.min_singular < out->min_singular) {
                out->min_singular = info.min_singular;
            }
            if (info.damped) out->damped = 1;
            sbik_apply_pinv(s, task->rows, task->J, s->sigma_ref[t], y, out);
            for (int i = 0; i < n; i++) qdot[i] += sbik_dot(n, N + i * n, y);
            memcpy(s->stack + stacked * n, task->J, (size_t)(task->rows * n) * sizeof *task->J);
            stacked += task->rows;
        }
        consider(s, tree, mask, qdot, out);
    }
}

void sbik_enumerate(sbik_solver *s, const sbik_tree *tree, sbik_outcome *out)
{
    if (s->method == SBIK_METHOD_REFERENCE) {
        enumerate_reference(s, tree, out);
    } else {
        enumerate_shared_prefix(s, tree, out);
    }
}

void sbik_enumeration_work(const sbik_solver *s, const sbik_tree *tree, long *candidates,
                           long *projector_svds, long *projector_rows)
{
    int e = tree->nenumerated;
    long svds = 0, rows = 0;
    uint32_t count = (uint32_t)1 << e;
    for (uint32_t c = 0; c < count; c++) {
        int start = 0;
        if (c > 0) start = tree->branch_level[e - 1 - highest_bit(c ^ (c - 1))];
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
