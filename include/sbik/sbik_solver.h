/*
 * sbik_solver.h - the set-based task-priority solver (SPEC §3-§7).
 *
 * Life of a solver:
 *   configure once:  sbik_solver_init, then tasks in priority order
 *                    (sbik_solver_add_equality / _add_set / _add_joint_limits),
 *                    optionally _set_safety, _set_speed_limits, _set_trace;
 *   every period:    feed every task (sbik_solver_feed_*), then
 *                    sbik_solver_step -> qdot and a report.
 * The solver is a caller-owned struct sized by sbik_config.h; it holds all
 * the memory a step needs and no pointer to anything outside but the trace
 * callback. Two solvers never interfere. Nothing allocates, prints or blocks.
 *
 * Every configuration call validates its input and changes nothing when it
 * refuses. A failed step writes qdot = 0 (a safe stop) and leaves the solver
 * as it was before the step, ready for the next one.
 */
#ifndef SBIK_SOLVER_H
#define SBIK_SOLVER_H

#include <stdint.h>
#include "sbik_linalg.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Solver parameters (SPEC §2-§3). */
typedef struct {
    sbik_real eps;        /* damping threshold on singular values, >= 0 */
    sbik_real lambda_max; /* damping at a zero singular value, >= 0 */
    sbik_real tol;        /* singular values <= tol are dropped, 0 <= tol <= eps */
    sbik_real vtol;       /* validity slack of a set-based task: side*(J qdot) <= vtol, >= 0 */
} sbik_params;

/*
 * The input range of a step (SPEC §2's badly scaled input, as a contract):
 * every finite value a step uses (Jacobian entries, errors, feed-forwards,
 * gains, sigma, finite bounds and thresholds, hysteresis bands, the
 * joint-limit margin, dt) has magnitude <= SBIK_INPUT_MAX, and every
 * nonzero Jacobian entry has magnitude >= SBIK_JACOBIAN_MIN. The checks
 * run where the values come in, the same for both methods: configuration
 * calls refuse with SBIK_ERR_RANGE and change nothing; a feed refuses with
 * it and, as for NaN, makes the next step refuse; a step refuses dt.
 *
 * Inside the range a step is finite by construction. With X the input
 * bound: |sigma_ref| <= X + X^2; a kept singular value of a task's J is
 * above its rounding noise, >= eps_mach * SBIK_JACOBIAN_MIN, so g(s) <= 1/s
 * is bounded; projectors have norm <= 1; so |qdot| <= tasks * rows * 2 X^2 /
 * (eps_mach * SBIK_JACOBIAN_MIN): about 1e168 in double, 2e35 in float (the
 * largest float is 3.4e38). The SVD, the damping law and the closed forms
 * scale where a square could overflow or underflow. A last check of qdot
 * stays as a backstop: a step never returns a non-finite qdot with a
 * non-error status (it would return SBIK_ERR_RANGE and qdot = 0).
 */
#ifdef SBIK_USE_FLOAT
#define SBIK_INPUT_MAX 1e8f
#define SBIK_JACOBIAN_MIN 1e-10f
#else
#define SBIK_INPUT_MAX 1e50
#define SBIK_JACOBIAN_MIN 1e-50
#endif

/* Defaults: eps 1e-2, lambda_max 5e-2, tol = vtol = 1e-9 (1e-5 in the float
 * build, where a frozen task's J qdot is zero only to float rounding). */
void sbik_params_default(sbik_params *params);

/* A scalar set-based task (SPEC §3.2): hard bounds, activation thresholds,
 * gain and hysteresis band, all in the task's own units. */
typedef struct {
    sbik_real min;   /* sigma_min, may be -INFINITY */
    sbik_real max;   /* sigma_max, may be +INFINITY; min <= amin < amax <= max */
    sbik_real amin;  /* lower activation threshold (= min: no lower bearing area) */
    sbik_real amax;  /* upper activation threshold (= max: no upper bearing area) */
    sbik_real gain;  /* lambda >= 0; 0 freezes the task when it is included */
    sbik_real hyst;  /* hysteresis band h >= 0 */
} sbik_set_spec;

/* How candidates are built (SPEC §4). */
typedef enum {
    /* Depth-first over the priority list, sharing every prefix; projectors by
     * the recursive form N' = N (I - (J N)^+ (J N)). The default. */
    SBIK_METHOD_SHARED_PREFIX = 0,
    /* Every candidate from scratch by SPEC §4's definition: the stacked
     * Jacobian J_<t and its SVD at every level. Slow; the reference. */
    SBIK_METHOD_REFERENCE = 1
} sbik_method;

/* Called once per candidate during a step when set (for explaining and
 * logging; keep it NULL in the control loop). mask: the candidate (bit b: the
 * b-th enumerated active task is included); qdot: its n velocities (before
 * SPEC §6 scaling); violated: bit t set when the candidate is not valid for
 * task t (task indices, as in sbik_report). */
typedef void (*sbik_trace_fn)(void *user, uint32_t mask, int n, const sbik_real *qdot,
                              sbik_real norm, uint32_t violated);

/* What a step did (SPEC §7). Task masks have bit t for task t (priority
 * order, from 0, the order they were added in). */
typedef struct {
    uint32_t active;       /* active set-based tasks */
    uint32_t included;     /* active tasks included in the chosen candidate */
    uint32_t violated;     /* active tasks the chosen candidate does not keep valid */
    uint32_t mask;         /* chosen candidate over the enumerated tasks */
    int enumerated;        /* min(k, K): active tasks enumerated */
    int candidates;        /* candidates evaluated, 2^enumerated */
    int saturated;         /* 1: more than K active tasks; the extras were included */
    sbik_real alpha;       /* SPEC §6 scale applied (1 when off) */
    sbik_real min_singular;/* smallest singular value met by any SVD of the step */
    int damped;            /* 1: some pseudoinverse of the step damped or dropped a value */
    signed char side[SBIK_MAX_TASKS]; /* -1, 0, +1 for set-based tasks; 0 for equality */
} sbik_report;

/* Worst-case work of a configuration: every set-based task active. */
typedef struct {
    long candidates;       /* leaves of the candidate tree */
    long pinvs;            /* pseudoinverses (SVDs) of one step */
    long projector_rows;   /* task rows folded into projectors, summed over the tree */
} sbik_work_bound;

/* ---- private: a task's record (fields may change; use the functions) ---- */
typedef struct {
    int kind;                       /* 0 equality, 1 set-based */
    int rows;
    sbik_real gain;
    sbik_set_spec set;
    sbik_real J[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS];
    sbik_real error[SBIK_MAX_TASK_ROWS];
    sbik_real ff[SBIK_MAX_TASK_ROWS];
    sbik_real sigma;
    int fed;                        /* given its data since the last step */
    int nonfinite;                  /* 0, or the status refusing its data (NaN/Inf, range) */
    int side;                       /* activation side kept for hysteresis */
} sbik_task_record;

/* ---- private: per-step tables of the shared-prefix method (enumerate.c),
 * kept in the solver so that a step's stack stays small ---- */

/* One fold's W^+ W = sum_j coef[j] u_j u_j^T: u_j = s_j v_j (the closed
 * forms) or v_j (the general SVD), coef[j] = c_j / |u_j|^2. exact: every
 * c_j is 1 (the dropped ones are left out). */
typedef struct {
    int nvec, exact;
    const sbik_real *vec[SBIK_MAX_JOINTS];
    sbik_real coef[SBIK_MAX_JOINTS];
} sbik_fold;

/* What the levels and active tasks of one step look like, found once per
 * step. */
typedef struct {
    int row_single[SBIK_MAX_TASKS];   /* per level: single_nonzero of a 1-row J, else -1 */
    int y_single[SBIK_MAX_TASKS];     /* per level: single_nonzero of y_t */
    int last_live;                    /* last level whose y_t is not zero, -1 if none */
    /* The active tasks for the validity test, split by the shape of their
     * rows: nunit with a single nonzero (rate = unit_coef * qdot[unit_at]),
     * ndense others (rate = side * J . qdot); rows of zeros are always
     * valid (0 <= vtol) and left out. */
    int nunit, ndense;
    int unit_at[SBIK_MAX_TASKS];
    sbik_real unit_coef[SBIK_MAX_TASKS];    /* side * the nonzero entry */
    uint32_t unit_key[SBIK_MAX_TASKS], unit_task[SBIK_MAX_TASKS]; /* key bit, task bit */
    const sbik_real *dense_J[SBIK_MAX_TASKS];
    sbik_real dense_side[SBIK_MAX_TASKS];
    uint32_t dense_key[SBIK_MAX_TASKS], dense_task[SBIK_MAX_TASKS];
} sbik_prefix_plan;

/* Per level l, what is in force before it: the velocity sum, the projector
 * (NULL = identity) and whether that is an orthogonal projector. */
typedef struct {
    sbik_prefix_plan plan;
    const sbik_real *q_of[SBIK_MAX_TASKS + 1];
    const sbik_real *N_of[SBIK_MAX_TASKS + 1];
    int exact_of[SBIK_MAX_TASKS + 1];
    sbik_fold folds[2];
} sbik_prefix_scratch;

/* The solver. Treat every field as private. */
typedef struct {
    int n;                          /* joints; 0 = not initialised */
    int ntasks;
    sbik_params params;
    int method;
    int safety;
    int has_speed_limits;
    sbik_real qdmax[SBIK_MAX_JOINTS];
    sbik_trace_fn trace;
    void *trace_user;
    int stepping;                   /* 1 while a step runs: refuse re-entry from the trace */
    sbik_task_record task[SBIK_MAX_TASKS];

    /* step scratch: everything a step needs, so the stack stays small */
    signed char step_side[SBIK_MAX_TASKS];                  /* sides of this step */
    sbik_real sigma_ref[SBIK_MAX_TASKS][SBIK_MAX_TASK_ROWS];/* sigma_dot_ref,t */
    sbik_real y[SBIK_MAX_TASKS][SBIK_MAX_JOINTS];           /* J_t^+ sigma_ref,t */
    sbik_real level_qdot[SBIK_MAX_TASKS + 1][SBIK_MAX_JOINTS];
    sbik_real level_N[SBIK_MAX_TASKS + 1][SBIK_MAX_JOINTS * SBIK_MAX_JOINTS];
    sbik_real best_qdot[SBIK_MAX_JOINTS];
    sbik_real stack[SBIK_MAX_STACK_ROWS * SBIK_MAX_JOINTS];  /* stacked / projected Jacobian */
    sbik_prefix_scratch prefix;
    sbik_svd_work svd;
} sbik_solver;

/* ---- configuration ---- */

/* Start a solver for n joints (1..SBIK_MAX_JOINTS) with params (NULL: the
 * defaults), no tasks, safety on, no speed limits, the shared-prefix method. */
sbik_status sbik_solver_init(sbik_solver *solver, int n, const sbik_params *params);

/* Replace the parameters (validated as in sbik_params). */
sbik_status sbik_solver_set_params(sbik_solver *solver, const sbik_params *params);

/* Append an equality task of rows (1..SBIK_MAX_TASK_ROWS) rows with gain > 0
 * (SPEC §3.1). id (may be NULL) receives its task index. */
sbik_status sbik_solver_add_equality(sbik_solver *solver, int rows, sbik_real gain, int *id);

/* Append a scalar set-based task (SPEC §3.2). id may be NULL. */
sbik_status sbik_solver_add_set(sbik_solver *solver, const sbik_set_spec *spec, int *id);

/* Append n joint-limit set-based tasks, joint 0 first: bounds qmin[i] <=
 * qmax[i], bearing areas of width margin (>= 0, thresholds qmin+margin and
 * qmax-margin, which must stay ordered), gain and hysteresis for all.
 * Either all are added or none. first_id (may be NULL) receives the index of
 * joint 0's task; feed them with sbik_solver_feed_joint_limits. */
sbik_status sbik_solver_add_joint_limits(sbik_solver *solver, const sbik_real *qmin,
                                         const sbik_real *qmax, sbik_real margin,
                                         sbik_real gain, sbik_real hyst, int *first_id);

/* SPEC §6 step safety on (1, the default) or off (0: exactly the paper).
 * The scale protects every set-based task that the chosen candidate keeps
 * valid (inactive ones included) and ignores rates within vtol; a task the
 * chosen candidate violates was let go by the priorities and does not stop
 * the tasks above it (src/safety.c says why). */
sbik_status sbik_solver_set_safety(sbik_solver *solver, int enabled);

/* Joint speed limits for SPEC §6 (n values > 0, may be INFINITY), or NULL
 * for none. Act only while safety is on. */
sbik_status sbik_solver_set_speed_limits(sbik_solver *solver, const sbik_real *qdmax);

/* Candidate construction (sbik_method). */
sbik_status sbik_solver_set_method(sbik_solver *solver, sbik_method method);

/* Per-candidate callback, or NULL (the default). The callback must not use
 * the solver: while a step runs every call that changes it (configuration,
 * feeds, a nested step) is refused with SBIK_ERR_STATE, and a
 * sbik_solver_init of it ends the running step with SBIK_ERR_STATE and
 * qdot = 0, leaving the new solver as init made it. */
sbik_status sbik_solver_set_trace(sbik_solver *solver, sbik_trace_fn fn, void *user);

/* Seed the hysteresis state of set-based task id (-1, 0, +1), e.g. to replay
 * a logged step. sbik_solver_reset_sides clears every side to 0. */
sbik_status sbik_solver_set_side(sbik_solver *solver, int id, int side);
sbik_status sbik_solver_reset_sides(sbik_solver *solver);

/* Number of joints of an initialised solver (0 for NULL or uninitialised),
 * and of tasks added so far. */
int sbik_solver_joints(const sbik_solver *solver);
int sbik_solver_tasks(const sbik_solver *solver);

/* Worst-case work of one step of this configuration (every set-based task
 * active), for reasoning about the WCET before the robot moves. */
sbik_status sbik_solver_work_bound(const sbik_solver *solver, sbik_work_bound *bound);

/* ---- every period ---- */

/* Equality task id: J (rows x n, row-major), error sigma_des - sigma (rows),
 * feed-forward sigma_dot_des (rows) or NULL for zero. The data is copied.
 * NaN or Inf returns SBIK_ERR_NONFINITE and makes the next step refuse too. */
sbik_status sbik_solver_feed_equality(sbik_solver *solver, int id, const sbik_real *J,
                                      const sbik_real *error, const sbik_real *ff);

/* Set-based task id: its Jacobian row J (n) and value sigma. */
sbik_status sbik_solver_feed_set(sbik_solver *solver, int id, const sbik_real *J,
                                 sbik_real sigma);

/* The n joint-limit tasks starting at first_id: J = unit rows, sigma = q[i]. */
sbik_status sbik_solver_feed_joint_limits(sbik_solver *solver, int first_id,
                                          const sbik_real *q);

/*
 * One control step of length dt > 0 (seconds; used by SPEC §6). Writes the
 * n joint velocities to qdot and fills report (may be NULL).
 * Returns SBIK_OK or SBIK_WARN_NOT_CONVERGED (an SVD hit its cap; the
 * result is still used); on SBIK_ERR_* qdot is all zero, the report says
 * nothing was chosen, and the solver is unchanged but for the fed flags:
 * every task must be fed again before the next step. (With a NULL or
 * uninitialised solver there is no n: the report is zeroed, qdot is not
 * written.) SBIK_ERR_RANGE: dt above SBIK_INPUT_MAX, data fed out of the
 * range, or (the backstop, never expected) a non-finite qdot.
 */
sbik_status sbik_solver_step(sbik_solver *solver, sbik_real dt, sbik_real *qdot,
                             sbik_report *report);

/* q <- q + dt * qdot over n joints (explicit Euler, paper eq. 4's integral). */
void sbik_integrate(int n, sbik_real dt, const sbik_real *qdot, sbik_real *q);

#ifdef __cplusplus
}
#endif

#endif /* SBIK_SOLVER_H */
