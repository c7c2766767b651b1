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
    /* Selection continuity (motion.c): the candidate of keep_mask (the
     * previous choice; SBIK_NO_MASK when the rule is off) as the
     * enumeration met it, its qdot in s->motion.kept_qdot. */
    uint32_t keep_mask;
    int have_keep;
    uint32_t keep_key, keep_violated;
    sbik_real keep_norm2;
} sbik_outcome;

#define SBIK_NO_MASK 0xFFFFFFFFu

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

/* ---- motion.c: issue 13's rules, hooked into the step ---- */

/* The previous choice mapped onto tree's enumerated tasks, or SBIK_NO_MASK. */
uint32_t sbik_motion_keep_mask(const sbik_solver *s, const sbik_tree *tree);

/* Continuity: replace out's best by the kept candidate when it is close
 * enough; returns 1 when it did. */
int sbik_motion_select(sbik_solver *s, sbik_outcome *out);

/* The room of a hard bound at distance room >= 0 along a task row J that
 * one step of dt may use: room itself without acceleration limits, else
 * dt times the largest speed the limits can still stop within room. */
sbik_real sbik_motion_room(const sbik_solver *s, const sbik_real *J, sbik_real room,
                           sbik_real dt);

/* Acceleration and jerk limits on qdot (in: SPEC §6's result, out: the
 * command), the hard bounds of the tasks but violated (task bits) and the
 * speed limits winning when safety is on. */
void sbik_motion_limit(sbik_solver *s, sbik_real dt, uint32_t violated, sbik_real *qdot,
                       sbik_motion_report *rep);

/* Active tasks of tree that qdot does not keep valid (task bits). */
uint32_t sbik_motion_violated(const sbik_solver *s, const sbik_tree *tree,
                              const sbik_real *qdot);

/* A successful step's command and choice become the previous period. */
void sbik_motion_commit(sbik_solver *s, const sbik_real *qdot, uint32_t included);

#endif /* SBIK_SOLVER_INTERNAL_H */
