/*
 * method_walk_def.h - the one definition of the method stage's walk
 * (method_walk.c compiles it for the joint counts the configuration
 * specialises, method_walk_any.c for a run-time count, its loops kept as
 * loops): selection by task errors (reference §5.1) and the walk over the
 * candidates of the tree or one candidate of the bounded search, by the
 * lexicographic or the paper's composition (reference §4, §4.1), over
 * walk.h's walk as enumerate.c walks the paper's rules. The composition,
 * the selection and the kind of walk are taken at run time (a test per
 * level or per candidate whose branch is the same for a whole step).
 */
#ifndef SBIK_METHOD_WALK_DEF_H
#define SBIK_METHOD_WALK_DEF_H

#include "method_walk.h"

/* ---- selection by task errors (reference §5.1) ---- */

/* ||x|| of rows values, scaled where the plain sum of squares would
 * overflow (a residual of an extreme input: reference §7.1). */
static sbik_real residual_norm(int rows, const sbik_real *x)
{
    sbik_real sum = 0;
    for (int i = 0; i < rows; i++) sum += x[i] * x[i];
    return sum <= SBIK_REAL_MAX ? sbik_sqrt(sum) : sbik_norm(rows, x);
}

/* Level l's error for candidate qdot (reference §5.1): an active set
 * task's violation of its target, an equality task's residual (a set
 * task's row of one nonzero, a joint limit's, in one product: m->unit). */
static SBIK_ALWAYS_INLINE sbik_real level_error(const sbik_solver_impl *s, const sbik_tree *tree,
                                                int n, int l, const sbik_real *qdot)
{
    const sbik_method_scratch *m = &s->stage;
    int t = tree->level_task[l];
    const sbik_task_record *task = &s->task[t];
    if (m->inequality[l]) {
        int u = m->unit[l];
        sbik_real rate = u >= 0 ? task->J[u] * qdot[u] : sbik_vdot(n, task->J, qdot);
        sbik_real over = (sbik_real)s->step_side[t] * rate - m->target[l];
        return over > 0 ? over : (over <= 0 ? 0 : over); /* (a NaN stays) */
    }
    sbik_real r[SBIK_MAX_TASK_ROWS];
    for (int i = 0; i < task->rows; i++)
        r[i] = sbik_vdot(n, task->J + i * n, qdot) - s->sigma_ref[t][i];
    return residual_norm(task->rows, r);
}

/* The errors of candidate qdot from level `from` on, into s->stage.error. */
static SBIK_ALWAYS_INLINE void errors_from(sbik_solver_impl *s, const sbik_tree *tree, int n,
                                           int from, const sbik_real *qdot)
{
    for (int l = from; l < tree->nlevels; l++) s->stage.error[l] = level_error(s, tree, n, l, qdot);
}

/* Whether the candidate qdot (norm2, mask) ranks before the best by
 * reference §5.1 (sbik_errors_better's order), its errors computed level
 * by level until the first cell that differs from the best's: *computed
 * the levels whose errors are in s->stage.error. */
static SBIK_ALWAYS_INLINE int errors_before_best(sbik_solver_impl *s, const sbik_tree *tree, int n,
                                                 const sbik_real *qdot, sbik_real norm2,
                                                 uint32_t mask, const sbik_outcome *out,
                                                 int *computed)
{
    sbik_method_scratch *m = &s->stage;
    for (int l = 0; l < m->levels; l++) {
        sbik_real e = level_error(s, tree, n, l, qdot);
        m->error[l] = e;
        *computed = l + 1;
        sbik_real c = sbik_cell_at(e, m->inv_width[l]);
        if (c != m->best_cell[l]) {
            if (c > m->best_cell[l]) m->lost_at = l;
            return c < m->best_cell[l];
        }
    }
    return sbik_errors_tie_before(norm2, mask, out->best.norm2, out->best.mask);
}

/* reference §5.1: keep_if_best by the errors rule for candidate qdot. */
/* shared: the velocity is the previous candidate's (walk.h's
 * restart_shares), and of such a run the walked candidate's mask is the
 * smallest: it cannot rank before the best, and its errors are the
 * previous candidate's. */
static SBIK_ALWAYS_INLINE void keep_by_errors(sbik_solver_impl *s, const sbik_tree *tree,
                                              int walking, int n, uint32_t mask, uint32_t key,
                                              uint32_t violated, const sbik_real *qdot,
                                              sbik_real norm2, int shared, sbik_outcome *out)
{
    sbik_method_scratch *m = &s->stage;
    out->candidates++;
    if (s->trace) {
        s->trace(s->trace_user, mask, n, qdot, sbik_sqrt(norm2), violated);
        if (!s->stepping) {
            out->aborted = 1;
            if (walking) abandon_step(s);
        }
    }
    int keep = out->keep_wanted && mask == out->keep_mask; /* the previous choice */
    m->lost_at = -1;
    if (shared && !keep) return;
    int computed = 0, before = !shared;
    if (out->have_best && before)
        before = errors_before_best(s, tree, n, qdot, norm2, mask, out, &computed);
    if (!before && !keep) return;
    errors_from(s, tree, n, computed, qdot);
    if (keep) {
        out->have_keep = 1;
        out->keep.key = key;
        out->keep.norm2 = norm2;
        out->keep.mask = mask;
        out->keep_violated = violated;
        memcpy(s->kept_qdot, qdot, (size_t)n * sizeof *qdot);
        memcpy(m->keep_error, m->error, (size_t)m->levels * sizeof *m->error);
        out->keep_qdot = s->kept_qdot;
    }
    if (!before) return;
    out->have_best = 1;
    out->best.key = key;
    out->best.norm2 = norm2;
    out->best.mask = mask;
    out->best_violated = violated;
    for (int l = 0; l < m->levels; l++) {
        m->best_error[l] = m->error[l];
        m->best_cell[l] = sbik_cell_at(m->error[l], m->inv_width[l]);
    }
    memcpy(s->best_qdot, qdot, (size_t)n * sizeof *qdot);
    out->best_qdot = s->best_qdot;
}

/* The candidate qdot (its violations and norm in ev) ranked by the step's
 * rule; errors: by reference §5.1, else §5. */
static SBIK_ALWAYS_INLINE void consider_candidate(sbik_solver_impl *s, const sbik_tree *tree,
                                                  int walking, int n, uint32_t mask,
                                                  candidate_eval ev, const sbik_real *qdot,
                                                  int errors, int shared, sbik_outcome *out)
{
    if (errors) {
        keep_by_errors(s, tree, walking, n, mask, ev.key, ev.violated, qdot, ev.norm2, shared, out);
    } else {
        keep_if_best(s, walking, n, mask, ev.key, ev.violated, qdot, ev.norm2, out);
    }
}


/* ---- the walk ---- */

/*
 * The tree's candidates in order (search NULL: enumerate.c's
 * walk_candidates, from the walk's start to the step's smallest singular
 * value), or the one candidate mask of the bounded search from the state
 * saved at level start, in the search's walk (every_decision: its states
 * saved at every decision, the cache's products formed at its start). One
 * definition for both.
 */
static SBIK_ALWAYS_INLINE candidate_eval method_walk(sbik_solver_impl *s, const sbik_tree *tree,
                                                     sbik_outcome *out, int n, prefix_walk *search,
                                                     int start, uint32_t mask, int every_decision)
{
    int lexicographic = s->rules.composition == SBIK_COMPOSE_LEXICOGRAPHIC;
    int errors = s->rules.selection == SBIK_SELECT_BY_ERRORS;
    prefix_walk walk;
    /* cppcheck-suppress uninitvar ; false positive: its address is taken,
     * and start_walk sets it before any read (the tree's walk) */
    prefix_walk *w = search ? search : &walk;
    if (!search) start_walk(s, tree, n, out, w, lexicographic);
    uint32_t count = search ? 1 : (uint32_t)1 << tree->nenumerated;
    candidate_eval ev = {0, 0, 0};
    for (uint32_t c = 0; c < count; c++) {
        int at = c > 0 ? sbik_tree_next(tree, c, &mask) : start;
        sbik_level_state st = s->scratch.prefix.saved[at];
        int shared = c > 0 && restart_shares(w, at, &st);
        if (!shared) {
            walk_from(w, n, at, mask, &st, lexicographic, every_decision);
            out->walked++;
            ev = evaluate_fast(s, n, w->plan, st.q);
        }
        consider_candidate(s, tree, 1, n, mask, ev, st.q, errors, shared, out);
        w->qdot = st.q;
    }
    if (!search) {
        finish_smallest(s, &w->seen, out);
        sbik_real min_sv = sbik_sqrt(w->seen.min_s2);
        if (min_sv < out->met.min_singular) out->met.min_singular = min_sv;
    }
    return ev;
}

#endif /* SBIK_METHOD_WALK_DEF_H */
