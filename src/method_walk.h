/*
 * method_walk.h - the method stage's shared-prefix walk (method_walk.c,
 * method_walk_any.c) as method.c's search and entries call it: the walk
 * of the tree or of one candidate of the bounded search, compiled for each
 * joint count the configuration specialises and for a run-time count, by
 * the composition and the selection the step's rules name.
 */
#ifndef SBIK_METHOD_WALK_H
#define SBIK_METHOD_WALK_H

#include "walk.h"

/* Selection by task errors (reference §5.1) for the step: each level's
 * kind, target and cell width, and the continuity rule of §11.2 in out. */
void sbik_method_plan_errors(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out);

/* Every candidate of the tree in order, by the step's composition and
 * selection (enumerate.c's walk_candidates under reference §4.1, §5.1). */
void sbik_method_walk_tree(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out);

/* One candidate of the bounded search (the walk w of start_walk): mask's
 * levels from start under the state saved there, its state saved at
 * every decision; evaluated and ranked by the step's rules. */
candidate_eval sbik_method_walk_one(prefix_walk *w, int start, uint32_t mask);

/* The same by the generic instance (method_walk_any.c), for the joint
 * counts that method_walk.c has no instance of. */
void sbik_method_tree_any(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out);
candidate_eval sbik_method_one_any(prefix_walk *w, int start, uint32_t mask);

/* A candidate of the reference method (qdot, its violations and norm in
 * ev) ranked by the step's rules. */
void sbik_method_consider(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                          candidate_eval ev, const sbik_real *qdot, sbik_outcome *out);

#endif /* SBIK_METHOD_WALK_H */
