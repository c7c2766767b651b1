/*
 * method_walk.c - the method stage's walk (method_walk_def.h) compiled for
 * each joint count of SBIK_SPECIALISED_JOINTS (walk.h, as enumerate.c's):
 * the tree's and the search's, each with the kind of walk a constant
 * (taken at run time, its tests cost the tree 2.4 % of its instructions
 * on gym-worst), flattened so that the loops over the joints unroll; the
 * other counts take method_walk_any.c's. The step's one dispatch on the
 * joint count.
 *
 * Flash (docs/flash.md): compiling the walk for each call site of the
 * search and each joint count made the stage 209 KB on the Cortex-M4F;
 * here each count has two walks, and the search's moves (method.c) call
 * the one for the step's count once per candidate.
 */
#include "method_walk_def.h"

#define SBIK_METHOD_WALK_FOR(N)                                                                 \
    static SBIK_FLATTEN void method_tree_##N(sbik_solver_impl *s, const sbik_tree *tree,        \
                                             sbik_outcome *out)                                 \
    {                                                                                           \
        (void)method_walk(s, tree, out, N, NULL, 0, 0, 0);                                      \
    }                                                                                           \
    static SBIK_FLATTEN candidate_eval method_one_##N(prefix_walk *w, int start, uint32_t mask) \
    {                                                                                           \
        return method_walk(w->s, w->tree, w->out, N, w, start, mask, 1);                        \
    }
SBIK_EACH_SPECIALISED(SBIK_METHOD_WALK_FOR)

#define SBIK_METHOD_TREE_CASE(N) \
    case N: method_tree_##N(s, tree, out); return;

void sbik_method_walk_tree(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    /* (walk.h's, which the instances call: none where no count is
     * specialised) */
    (void)finish_smallest;
    switch (s->n) {
        SBIK_EACH_SPECIALISED(SBIK_METHOD_TREE_CASE)
    default: break;
    }
    sbik_method_tree_any(s, tree, out);
}

#define SBIK_METHOD_ONE_CASE(N) \
    case N: return method_one_##N(w, start, mask);

candidate_eval sbik_method_walk_one(prefix_walk *w, int start, uint32_t mask)
{
    switch (w->s->n) {
        SBIK_EACH_SPECIALISED(SBIK_METHOD_ONE_CASE)
    default: break;
    }
    return sbik_method_one_any(w, start, mask);
}
