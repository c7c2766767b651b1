/*
 * solver_internal.h - what solver.c (configuration, validation, the step's
 * orchestration), enumerate.c (candidates and selection) and safety.c
 * (SPEC §6) share.
 */
#ifndef SBIK_SOLVER_INTERNAL_H
#define SBIK_SOLVER_INTERNAL_H

#include "sbik/sbik_solver.h"

enum { SBIK_KIND_EQUALITY = 0, SBIK_KIND_SET = 1 };

/* The shape of one step's candidate tree: the tasks that take part (every
 * equality task and every active set-based task) in priority order, and
 * which of them are enumerated. */
typedef struct {
    int nlevels;
    int level_task[SBIK_MAX_TASKS];   /* task index of each level */
    int level_branch[SBIK_MAX_TASKS]; /* enumerated index b, or -1: always included */
    int branch_level[SBIK_MAX_ENUMERATED > 0 ? SBIK_MAX_ENUMERATED : 1];
    int nactive;                      /* k */
    int active_task[SBIK_MAX_TASKS];  /* A = (j_1 .. j_k), task indices */
    int nenumerated;                  /* min(k, K) */
} sbik_tree;

/* What the enumeration found, and what the step met on the way. */
typedef struct {
    int have_best;
    uint32_t best_key;      /* violation vector, j_1 most significant */
    sbik_real best_norm2;
    uint32_t best_mask;
    uint32_t best_violated; /* task bits */
    int candidates;
    sbik_real min_singular;
    int damped;
    int not_converged;
    int aborted;            /* the trace re-initialised the solver: stop */
} sbik_outcome;

/* Damping parameters of the solver as the linalg module wants them. */
sbik_damping sbik_solver_damping(const sbik_solver *s);

/* y = J^+ rhs for the rows x n matrix J (SPEC §2), recording what the SVD met. */
void sbik_apply_pinv(sbik_solver *s, int rows, const sbik_real *J, const sbik_real *rhs,
                     sbik_real *y, sbik_outcome *out);

/* Build every candidate of tree by the solver's method and keep the best
 * (SPEC §5) in s->best_qdot and out. */
void sbik_enumerate(sbik_solver *s, const sbik_tree *tree, sbik_outcome *out);

/* Counts of the shared-prefix enumeration of tree without computing it. */
void sbik_enumeration_work(const sbik_solver *s, const sbik_tree *tree, long *candidates,
                           long *projector_svds, long *projector_rows);

/* SPEC §6: the largest alpha in [0, 1] keeping qdot within the speed limits
 * and every set-based task but the violated ones (task bits) inside its
 * bounds to first order over dt; safety.c says how its text is read. */
sbik_real sbik_safety_scale(const sbik_solver *s, const sbik_real *qdot, sbik_real dt,
                            uint32_t violated);

#endif /* SBIK_SOLVER_INTERNAL_H */
