/*
 * reference.c - the reference method's stage (SBIK_METHOD_REFERENCE,
 * sbik_solver_enable_method): every candidate of a step from scratch by
 * reference §4's definition, and the choice among them (sbik_choose, as
 * the shared-prefix walk's), under the paper's rules (NSB, the norm; the
 * other rules' reference path is method.c's). The step reaches it only
 * through the pointer sbik_reference_install sets
 * (sbik_solver_impl.enumerate), which sbik_solver_enable_method
 * (method.c) calls.
 */
#include <string.h>
#include "solver_internal.h"
#include "check.h"
#include "vec.h"

/* reference §5 step 1 and the rest: the violation vector of candidate qdot over
 * the active tasks, by their definition (the reference path). */
static void consider(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                     const sbik_real *qdot, sbik_outcome *out)
{
    uint32_t key = 0, violated = 0;
    out->walked++; /* (every candidate from scratch) */
    for (int i = 0; i < tree->nactive; i++) {
        int t = tree->active_task[i];
        sbik_real rate = (sbik_real)s->step_side[t] * sbik_vdot(s->n, s->task[t].J, qdot);
        if (!(rate <= sbik_valid_limit(s, t))) {
            key |= sbik_violation_bit(tree->nactive, i);
            violated |= (uint32_t)1 << t;
        }
    }
    /* (no tables to mend: the reference method keeps no state between
     * candidates) */
    sbik_choose(s, s->n, mask, key, violated, qdot, sbik_vdot(s->n, qdot, qdot), out, NULL);
}

/* reference §4 by its definition, every candidate from scratch: at each level the
 * stacked Jacobian of the included tasks above it, its projector, and the
 * task's own pseudoinverse. */
static void enumerate_reference(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    int n = s->n, e = tree->nenumerated;
    const sbik_damping *d = &out->damping;
    sbik_real *qdot = s->level_qdot[0];
    sbik_real *N = s->scratch.reference.N, *stack = s->scratch.reference.stack;
    sbik_real *y = s->level_qdot[1];
    uint32_t count = (uint32_t)1 << e, mask = 0;
    for (uint32_t c = 0; c < count; c++) {
        if (c > 0) sbik_tree_next(tree, c, &mask);
        int stacked = 0;
        for (int i = 0; i < n; i++) qdot[i] = 0;
        for (int l = 0; l < tree->nlevels; l++) {
            if (!sbik_tree_includes(tree, l, mask)) continue;
            int t = tree->level_task[l];
            const sbik_task_record *task = &s->task[t];
            sbik_pinv_info info;
            sbik_status st = sbik_nullspace_of(stacked, n, stack, d, N, &info, &s->svd);
            if (st == SBIK_WARN_NOT_CONVERGED) out->met.not_converged = 1;
            if (stacked > 0 && info.min_singular < out->met.min_singular) {
                out->met.min_singular = info.min_singular;
            }
            if (info.damped) out->met.damped = 1;
            /* (the SVD even of one row: the definition, as written) */
            st = sbik_svd_factor(task->rows, n, task->J, 0, &s->svd, NULL);
            sbik_pinv_times_factor(task->rows, n, &s->svd, st, d, s->sigma_ref[t], y, &out->met);
            for (int i = 0; i < n; i++) qdot[i] += sbik_vdot(n, N + i * n, y);
            memcpy(stack + stacked * n, task->J, (size_t)(task->rows * n) * sizeof *task->J);
            stacked += task->rows;
        }
        consider(s, tree, mask, qdot, out);
    }
}

void sbik_reference_install(sbik_solver_impl *s)
{
    s->enumerate = enumerate_reference;
}
