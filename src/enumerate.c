/*
 * enumerate.c - the candidates of one step by the shared-prefix method
 * (reference §4) and the a-posteriori choice among them (reference §5):
 * the enumeration stage of the step, given the tree, the tasks' own
 * velocities, the step's damping and the previous period's choice
 * (sbik_outcome), returning the best candidate and the previous choice's.
 * The reference method is a stage of its own (reference.c); the candidate
 * order (sbik_tree_next) and the choice (sbik_choose) are the inline
 * functions of solver_internal.h that both share.
 *
 * The shared-prefix method's parts are the inline functions of walk.h
 * (shared with method.c's walks): the plan of the step, the evaluation of
 * a candidate, a level's fold, the fold stack, the product cache, a level
 * and the walk of a candidate's levels. Here: the walk over the candidates
 * (walk_candidates), then the specialisation layer: walk_candidates
 * compiled for a constant joint count (walk_for_N,
 * SBIK_SPECIALISED_JOINTS), chosen once per step in
 * enumerate_shared_prefix.
 *
 * Candidate c (0 <= c < 2^e, e enumerated tasks) includes enumerated task b
 * when bit (e-1-b) of c is set, so that consecutive values of c agree on the
 * decisions of the highest-priority tasks and differ only below the highest
 * bit that changed. The shared-prefix method keeps, per level of the tree,
 * the velocity sum and the projector reached so far (a depth in the fold
 * stack), and restarts each candidate at the level of the first decision
 * that changed: every prefix is computed once. The candidate's mask (bit
 * b: task b included) is c with its e bits reversed.
 *
 * The shared-prefix method builds projectors by reference §4's recursive form
 * (walk.h's "the shared-prefix method" says how it is made cheap), and a
 * candidate whose decisions from its restart on cannot change its
 * velocity (a projector of rank 0 there, or no level from there on with a
 * velocity: walk.h's restart_shares) takes the previous candidate's
 * velocity and evaluation, which it shares (report.walked counts the
 * others; the trace and the choice still see every candidate); where a
 * singular value lies in the damped band (tol < s < eps) it is that form as
 * written, which differs from the stacked reference near singularities, as
 * reference §4 allows. The reference method (reference.c) is reference §4's
 * definition, unchanged.
 */
#include "walk.h"

/* Every candidate in order, each restarting from the state saved at the
 * level of its first changed decision: a candidate that restarts at l
 * agrees with the previous one above l, and the stack's entries below the
 * saved depth are those of its levels above l. One whose levels from its
 * restart on add nothing (restart_shares) has the previous candidate's
 * velocity and evaluation (only its mask differs, which keep_if_best
 * ranks). */
static SBIK_ALWAYS_INLINE void walk_candidates(sbik_solver_impl *s, const sbik_tree *tree, int n,
                                               sbik_outcome *out)
{
    prefix_walk w;
    start_walk(s, tree, n, out, &w, 0);
    uint32_t count = (uint32_t)1 << tree->nenumerated, mask = 0;
    candidate_eval ev = {0, 0, 0};
    for (uint32_t c = 0; c < count; c++) {
        int start = c > 0 ? sbik_tree_next(tree, c, &mask) : 0;
        sbik_level_state st = s->scratch.prefix.saved[start];
        if (c == 0 || !restart_shares(&w, start, &st)) {
            walk_from(&w, n, start, mask, &st, 0, 0);
            out->walked++;
            ev = evaluate_fast(s, n, w.plan, st.q);
        }
        keep_if_best(s, 1, n, mask, ev.key, ev.violated, st.q, ev.norm2, out);
    }
    finish_smallest(s, &w.seen, out);
    sbik_real min_sv = sbik_sqrt(w.seen.min_s2);
    if (min_sv < out->met.min_singular) out->met.min_singular = min_sv;
}

/*
 * ---- the specialisation layer ----
 *
 * walk_candidates above is the one definition of the walk; walk_for_N is it
 * compiled with the joint count a constant N, for each count of
 * SBIK_SPECIALISED_JOINTS (sbik_config.h), with every helper it calls
 * inlined into it (flatten): the loops over the joints unroll and their
 * counters, tests and index arithmetic go away, which on a small arm is
 * most of what a step costs beside its arithmetic; and a one- or two-row
 * level's fold is pushed without its record (walk.h's fold_one_row,
 * fold_two_rows: SBIK_IS_CONSTANT), which the generic walk leaves to the
 * general path, to keep its flash. The arithmetic, and so
 * every result, is the same to the bit (tests/test_walk.c). Each count
 * costs flash (docs/figures.md); other counts take walk_candidates with n read at
 * run time. Chosen here, once per step. The loops marked SBIK_UNROLL are
 * those whose unrolling was measured to gain (each removed alone: 280 to
 * 1,120 M4F instructions more on gym-worst, or up to 177 a candidate on
 * the 7-joint shape at k = 6; all removed, gym-worst +13 % on the M4F and
 * the shape +13 % on x86).
 */
/* (SBIK_EACH_SPECIALISED, the counts the configuration specialises: walk.h) */
#define SBIK_WALK_FOR(N)                                                              \
    static SBIK_FLATTEN void walk_for_##N(sbik_solver_impl *s, const sbik_tree *tree, \
                                          sbik_outcome *out)                          \
    {                                                                                 \
        walk_candidates(s, tree, N, out);                                             \
    }
SBIK_EACH_SPECIALISED(SBIK_WALK_FOR)

/* The generic walk in a frame of its own too, so that a step's stack holds
 * one walk's frame, not the generic one's under a specialised one. */
static SBIK_NOINLINE void walk_generic(sbik_solver_impl *s, const sbik_tree *tree,
                                       sbik_outcome *out)
{
    walk_candidates(s, tree, s->n, out);
}

/* The walk's one dispatch on the joint count. */
#define SBIK_WALK_CASE(N) \
    case N: walk_for_##N(s, tree, out); return;

static void enumerate_shared_prefix(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    switch (s->n) {
        SBIK_EACH_SPECIALISED(SBIK_WALK_CASE)
    default: break;
    }
    walk_generic(s, tree, out);
}

void sbik_enumerate(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    enumerate_shared_prefix(s, tree, out);
}

void sbik_enumeration_work(const sbik_solver_impl *s, const sbik_tree *tree, long *candidates,
                           long *projector_svds, long *projector_rows)
{
    long svds = 0, rows = 0;
    uint32_t count = (uint32_t)1 << tree->nenumerated, mask = 0;
    for (uint32_t c = 0; c < count; c++) {
        int start = c > 0 ? sbik_tree_next(tree, c, &mask) : 0;
        /* every level but the last has levels after it, which some
         * candidate includes: its projector is counted */
        for (int l = start; l + 1 < tree->nlevels; l++) {
            if (sbik_tree_includes(tree, l, mask)) {
                svds++;
                rows += s->task[tree->level_task[l]].rows;
            }
        }
    }
    *candidates = (long)count;
    *projector_svds = svds;
    *projector_rows = rows;
}
