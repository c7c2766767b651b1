/*
 * method_walk_any.c - the method stage's walk (method_walk_def.h) for a
 * joint count known at run time, its loops kept as loops (SBIK_NO_UNROLL:
 * unrolled eight times with a remainder they were 10 KB more on the
 * Cortex-M4F), one instance for the tree and the search; and the parts of
 * selection by task errors that run once per step or per reference
 * candidate.
 */
#define SBIK_NO_UNROLL
#include "method_walk_def.h"

/* Each level's kind, target and width on the grid, once per step: an
 * equality task's target is ||sigma_dot_ref||, an active set task's is
 * side sigma_dot_ref (0 for a held one, whose reference is 0). */
static void plan_errors(sbik_solver_impl *s, const sbik_tree *tree)
{
    sbik_method_scratch *m = &s->stage;
    m->levels = tree->nlevels;
    for (int l = 0; l < tree->nlevels; l++) {
        int t = tree->level_task[l];
        const sbik_task_record *task = &s->task[t];
        sbik_real target;
        m->inequality[l] = task->kind == SBIK_KIND_SET;
        m->unit[l] = -1;
        if (m->inequality[l]) {
            target = (sbik_real)s->step_side[t] * s->sigma_ref[t][0];
            int nonzero = 0;
            for (int i = 0; i < s->n; i++) {
                if (task->J[i] == 0) continue;
                nonzero++;
                m->unit[l] = i;
            }
            if (nonzero != 1) m->unit[l] = -1;
        } else {
            target = sbik_norm(task->rows, s->sigma_ref[t]);
        }
        m->target[l] = target;
        m->width[l] = sbik_error_width(target, s->rules.grid);
        m->inv_width[l] = 1 / m->width[l];
    }
}

/*
 * Selection continuity under the errors rule (reference §11.2): the
 * previous choice is kept while no set task is worse on the grid and each
 * equality task's error is within c of its reference's norm (plus a cell)
 * of the best's.
 */
static int errors_keep_close(const sbik_solver_impl *s, const sbik_outcome *out, sbik_real c)
{
    const sbik_method_scratch *m = &s->stage;
    (void)out;
    for (int l = 0; l < m->levels; l++) {
        if (m->inequality[l]) {
            if (sbik_cell_at(m->keep_error[l], m->inv_width[l]) > m->best_cell[l]) return 0;
        } else if (!(m->keep_error[l] <= m->best_error[l] + c * m->target[l] + m->width[l])) {
            return 0;
        }
    }
    return 1;
}

static SBIK_NOINLINE candidate_eval method_walk_generic(sbik_solver_impl *s, const sbik_tree *tree,
                                                        sbik_outcome *out, prefix_walk *search,
                                                        int start, uint32_t mask)
{
    return method_walk(s, tree, out, s->n, search, start, mask, search != NULL);
}

void sbik_method_tree_any(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    (void)method_walk_generic(s, tree, out, NULL, 0, 0);
}

candidate_eval sbik_method_one_any(prefix_walk *w, int start, uint32_t mask)
{
    return method_walk_generic(w->s, w->tree, w->out, w, start, mask);
}

void sbik_method_plan_errors(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    plan_errors(s, tree);
    out->keep_close = errors_keep_close;
}

void sbik_method_consider(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                          candidate_eval ev, const sbik_real *qdot, sbik_outcome *out)
{
    int errors = s->rules.selection == SBIK_SELECT_BY_ERRORS;
    consider_candidate(s, tree, 0, s->n, mask, ev, qdot, errors, 0, out);
}
