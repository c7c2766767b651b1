/*
 * sbik_solver.h - the set-based task-priority solver (reference §3-§7).
 *
 * Life of a solver:
 *   configure once:  sbik_solver_init (sbik_settings, NULL: the defaults),
 *                    then tasks in priority order (sbik_solver_add_task,
 *                    sbik_solver_add_joint_limits), optionally the stages
 *                    (sbik_solver_enable_motion, sbik_motion.h;
 *                    _enable_warm_start; _enable_method) and a trace;
 *   every period:    feed every enabled task (sbik_solver_feed,
 *                    _feed_joint_limits), then sbik_solver_step -> qdot
 *                    and a report;
 *   between steps:   sbik_solver_configure, _set_task, _enable_task and
 *                    _set_state change it, effective from the next step.
 * The solver is caller-owned, opaque storage of SBIK_SOLVER_SIZE bytes,
 * sized by sbik_config.h; it holds all the memory a step needs and no
 * pointer to anything outside but the trace callback. Two solvers never
 * interfere. Nothing allocates, prints or blocks. The application and the
 * archive must be compiled with the same limits and scalar type: init and
 * step check it (sbik_abi.h, reference §10) and answer SBIK_ERR_CONFIG
 * otherwise.
 *
 * One rule for every call (reference §7's table): a call that changes the
 * solver is refused from inside the solver's own step (its trace) with
 * SBIK_ERR_STATE; every call validates its input and changes nothing when
 * it refuses; a refused spec or settings struct says why
 * (sbik_settings_why, sbik_task_spec_why, ...). A failed step writes qdot
 * = 0 (a safe stop) and leaves the solver as it was before the step, ready
 * for the next one.
 *
 * Optional stages (motion rules, warm start, the reference method) are
 * reached by a step only through what their enable call installs: a
 * program that never enables one links none of its code.
 */
#ifndef SBIK_SOLVER_H
#define SBIK_SOLVER_H

#include <stdint.h>
#include "sbik_abi.h"
#include "sbik_linalg.h"
#include "sbik_motion.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * The input range of a step (reference §2's badly scaled input, as a contract):
 * every finite value a step uses (Jacobian entries, errors, feed-forwards,
 * gains, sigma, finite bounds and thresholds, hysteresis bands, the
 * joint-limit margin, dt) has magnitude <= SBIK_INPUT_MAX. The checks
 * run where the values come in, the same for both methods: configuration
 * calls refuse with SBIK_ERR_RANGE and change nothing; a feed refuses with
 * it and, as for NaN, makes the next step refuse; a step refuses dt.
 *
 * Singular values at or below SBIK_SINGULAR_MIN count as zero whatever tol
 * is: a step uses max(tol, SBIK_SINGULAR_MIN) and max(eps, SBIK_SINGULAR_MIN)
 * (a difference only for tol or eps below it, 0 included).
 *
 * Inside the range a step is finite by construction. With X the input
 * bound: |sigma_ref| <= X + X^2; a kept singular value is above
 * SBIK_SINGULAR_MIN, so g(s) <= 1/s is bounded; projectors have norm <= 1;
 * so |qdot| <= tasks * rows * 2 X^2 / SBIK_SINGULAR_MIN: about 2e202 in
 * double, 2e35 in float (the largest float is 3.4e38); the closed forms'
 * squares stay normal (SBIK_SINGULAR_MIN^2 is), and in double even |qdot| /
 * SBIK_SINGULAR_MIN (2e302) is finite. The SVD and the damping law scale
 * where a square could overflow or underflow. A last check of qdot
 * stays as a backstop: a step never returns a non-finite qdot with a
 * non-error status (it would return SBIK_ERR_RANGE and qdot = 0).
 */
#ifdef SBIK_USE_FLOAT
#define SBIK_INPUT_MAX 1e8f
#define SBIK_SINGULAR_MIN 1e-17f
#else
#define SBIK_INPUT_MAX 1e50
#define SBIK_SINGULAR_MIN 1e-100
#endif

/* The core settings of a solver (reference §2, §3, §6): the damping law,
 * the validity slack, step safety and the joint speed limits. */
typedef struct {
    sbik_real eps;          /* damping threshold on singular values, >= 0 */
    sbik_real lambda_max;   /* damping at a zero singular value, >= 0 */
    sbik_real tol;          /* singular values <= tol are dropped, 0 <= tol <= eps */
    sbik_real vtol;         /* validity slack of a set-based task: side*(J qdot) <= vtol, >= 0 */
    int safety;             /* reference §6 step safety: 1 on, 0 off (exactly the paper) */
    const sbik_real *qdmax; /* n joint speed limits > 0 (rad/s, may be INFINITY) for
                             * reference §6, or NULL for none; copied by the call.
                             * They act only while safety is on. */
    const sbik_real *joint_weight; /* n joint weights w_i, 1/SBIK_INPUT_MAX <= w_i <=
                                    * SBIK_INPUT_MAX (reference §2): a step's velocities
                                    * minimise sum w_i qdot_i^2, so a heavier joint moves
                                    * less; NULL: all 1 (exactly the unweighted method);
                                    * copied by the call */
} sbik_settings;

/* The defaults: eps 1e-2, lambda_max 5e-2, tol = vtol = 1e-9 (1e-5 in the
 * float build, where a frozen task's J qdot is zero only to float
 * rounding), safety on, no speed limits, no joint weights. */
void sbik_settings_default(sbik_settings *settings);

/* NULL when settings are valid for n joints (qdmax holds n values), else
 * what is wrong ("tol must be <= eps"): the reason behind a refusal of
 * sbik_solver_init or sbik_solver_configure. Codes (reference §7): NaN or
 * Inf SBIK_ERR_NONFINITE (+INFINITY is a speed limit's "none"), a value
 * outside its domain SBIK_ERR_PARAM (a joint weight <= 0 too), tol > eps
 * SBIK_ERR_BOUNDS, above SBIK_INPUT_MAX SBIK_ERR_RANGE (a joint weight
 * below 1/SBIK_INPUT_MAX too). */
const char *sbik_settings_why(const sbik_settings *settings, int n);

/* The kinds of task (reference §3). */
typedef enum {
    SBIK_TASK_EQUALITY = 0, /* reference §3.1: rows rows, driven to its error */
    SBIK_TASK_SET = 1       /* reference §3.2: one row, kept inside [min, max] */
} sbik_task_kind;

/* How an included set-based task moves (reference §3.2): its spec's
 * inclusion. */
typedef enum {
    SBIK_INCLUSION_DEFAULT = 0,   /* the composition's: pushed back under NSB, held under the
                                   * lexicographic composition (reference §4.1 says why) */
    SBIK_INCLUSION_PUSH_BACK = 1, /* sigma_dot_ref = gain (threshold - sigma) past its threshold */
    SBIK_INCLUSION_HOLD = 2       /* sigma_dot_ref = 0: the paper's freeze */
} sbik_inclusion;

/* A task as it is added or replaced (reference §3). An equality task reads
 * kind, rows and gain; a set-based task all of them. Bounds and thresholds
 * are in the task's own units. */
typedef struct {
    sbik_task_kind kind;
    int rows;       /* equality: 1..SBIK_MAX_TASK_ROWS; set-based: 1 */
    sbik_real gain; /* lambda: equality > 0; set-based >= 0 (0 freezes it when included) */
    sbik_real min;  /* sigma_min, may be -INFINITY */
    sbik_real max;  /* sigma_max, may be +INFINITY; min <= amin < amax <= max */
    sbik_real amin; /* lower activation threshold (= min: no lower bearing area) */
    sbik_real amax; /* upper activation threshold (= max: no upper bearing area) */
    sbik_real hyst; /* hysteresis band h >= 0 */
    sbik_inclusion inclusion; /* set-based: held or pushed back when included (0, the
                               * composition's default, in a zeroed spec) */
} sbik_task_spec;

/* NULL when spec is a valid task, else what is wrong ("amin must be <
 * amax"): the reason behind a refusal of sbik_solver_add_task or
 * _set_task. Codes (reference §7): an unknown kind or inclusion SBIK_ERR_PARAM, rows
 * SBIK_ERR_SIZE, NaN (or an infinite gain or band) SBIK_ERR_NONFINITE, a
 * gain or band outside its domain SBIK_ERR_PARAM, bounds and thresholds
 * out of order SBIK_ERR_BOUNDS, above SBIK_INPUT_MAX SBIK_ERR_RANGE. */
const char *sbik_task_spec_why(const sbik_task_spec *spec);

/* Called once per candidate during a step when set (for explaining and
 * logging; keep it NULL in the control loop). mask: the candidate (bit b: the
 * b-th enumerated active task is included); qdot: its n velocities (before
 * reference §6 scaling); norm: the norm the choice compares (|qdot|, or with
 * joint weights sqrt(sum w_i qdot_i^2)); violated: bit t set when the
 * candidate is not valid for task t (task indices, as in sbik_report). */
typedef void (*sbik_trace_fn)(void *user, uint32_t mask, int n, const sbik_real *qdot,
                              sbik_real norm, uint32_t violated);

/* What bound the step-safety scale alpha of reference §6 (sbik_report.limiter).
 * New limiters take new values; code that switches on it keeps a default. */
typedef enum {
    SBIK_LIMIT_NONE = 0,        /* alpha = 1: nothing limited the step (or safety is off) */
    SBIK_LIMIT_JOINT_SPEED = 1, /* limit_index: the joint whose speed limit set alpha */
    SBIK_LIMIT_TASK_BOUND = 2,  /* limit_index: the set-based task whose bound set alpha
                                 * (with acceleration limits: its braking bound) */
    /* The motion rules (sbik_motion.h), after alpha: the last rule that
     * shortened the command. Selection continuity changes the choice, not
     * the length, and is reported in sbik_report.motion. */
    SBIK_LIMIT_ACCEL = 3,  /* limit_index: the joint whose acceleration limit set beta, or
                            * (with SBIK_MOTION_OVERRIDE) raised gamma past the jerk limit */
    SBIK_LIMIT_JERK = 4,   /* limit_index: the joint whose jerk limit set gamma */
    SBIK_LIMIT_BRAKING = 5 /* limit_index: the set-based task whose braking bound needed
                                 * more change than the limits allow, and got it (a joint
                                 * speed limit that did so reads SBIK_LIMIT_JOINT_SPEED) */
} sbik_limiter;

/* Whether an equality task is blocked (reference §12, the stage of
 * sbik_solver_enable_blocked): the share of its sigma_dot_ref that the
 * included set-based tasks above it and step safety's scale remove, and who
 * removes it.
 *   stalled  1: task is blocked (its share above the threshold while its
 *            error makes no progress, reference §12's rule);
 *   task     the blocked equality task (the highest-priority one when
 *            several are); when none is, the equality task of the largest
 *            share this step; -1: none (the stage off, or no share);
 *   share    task's share, in [0, 1];
 *   by       the set-based task that removes the most of it, -1 for none;
 *   limiter  SBIK_LIMIT_NONE: by removes it as an included task (its
 *            projector); SBIK_LIMIT_TASK_BOUND: by's bound, through alpha. */
typedef struct {
    int stalled;
    int task;
    sbik_real share;
    int by;
    sbik_limiter limiter;
} sbik_blocked_report;

/* What a step did (reference §7). Task masks have bit t for task t (priority
 * order, from 0, the order they were added in). */
typedef struct {
    uint32_t active;        /* active set-based tasks */
    uint32_t included;      /* active tasks included in the chosen candidate */
    uint32_t violated;      /* active tasks the chosen candidate does not keep valid */
    uint32_t mask;          /* chosen candidate over the enumerated tasks */
    int enumerated;         /* min(k, K): active tasks enumerated */
    int candidates;         /* candidates evaluated: 2^enumerated, or those the search walked */
    int walked;             /* of those, the ones whose velocity was computed; the others
                             * were found identical to one computed before and share it */
    int saturated;          /* 1: more than K active tasks; the extras were included */
    sbik_real alpha;        /* reference §6 scale applied (1 when off) */
    sbik_limiter limiter;   /* what set alpha (SBIK_LIMIT_NONE when alpha = 1) */
    int limit_index;        /* the joint or task of limiter; -1 with SBIK_LIMIT_NONE */
    int singular_met;       /* 1: some SVD ran this step, min_singular is its smallest value */
    sbik_real min_singular; /* smallest singular value met by any SVD of the step; 0 and
                            * meaningless when singular_met is 0 (print "none") */
    int damped;             /* 1: some pseudoinverse of the step damped or dropped a value */
    signed char side[SBIK_MAX_TASKS]; /* -1, 0, +1 for set-based tasks; 0 for equality */
    sbik_motion_report motion;        /* what the motion rules did (sbik_motion.h); with them,
                                * violated is recomputed on the final qdot */
    uint32_t lost;  /* set-based tasks step safety protects whose bound the command is
                    * predicted to cross, sigma + dt (J qdot + sigma_dot_env) past it
                    * beyond rounding: their environment closes faster than the limits
                    * let the arm get away (reference §6.1); the step then returns
                    * SBIK_WARN_BOUND_LOST. 0 whenever every sigma_dot_env is 0. */
    int searched;   /* 1: the bounded search decided every active task (reference §5.2),
                     * 0: the tree was walked exhaustively */
    int budget_hit; /* 1: the search stopped at its budget of candidates, not at an optimum */
    sbik_blocked_report blocked; /* the blocked stage's finding (reference §12): with
                                       * the stage off, stalled 0 and the rest "none" */
} sbik_report;

/* A static name for a limiter ("none", "joint speed", "task bound"),
 * "unknown" for other values. */
const char *sbik_limiter_str(sbik_limiter limiter);

/* Worst-case work of a configuration (sbik_solver_info.work): every
 * set-based task active, every pseudoinverse on the general path (its
 * Jacobi SVD, closed forms aside). Multiplied by the per-unit instruction
 * costs of a table (docs/figures.md, "Worst case of a configuration";
 * tools/bench/bound.h) these bound a step's instructions. */
typedef struct {
    long candidates;     /* leaves of the candidate tree */
    long pinvs;          /* pseudoinverses (SVDs) of one step */
    long projector_rows; /* task rows folded into projectors, summed over the tree */
    long pinv_rows;      /* rows of every pseudoinverse (the tasks' own and the
                            * projectors'), summed */
    long svd_pairs;      /* column pairs one Jacobi sweep rotates, summed over the
                            * pseudoinverses: r (r - 1) / 2 for r = min(rows, n); a
                            * step's rotations are at most SBIK_SVD_MAX_SWEEPS times this */
} sbik_work_bound;

/* ---- the solver object ---- */

/*
 * Bytes of a solver for this configuration: a bound of the private layout
 * (src/solver_internal.h) from the limits alone, which src/solver.c checks
 * by static assertion (and `make sizes` prints with its slack). With J
 * joints, T tasks, R rows a task, K enumerated, S stacked rows:
 *   scalars  the tasks (T (R J + 2 R + 8): Jacobians, errors, feed-forwards,
 *            specs), the references, velocities and levels (T R + (2 T + 5) J),
 *            the method's scratch (the larger of the shared-prefix walk's
 *            fold stack and cache, S J + S + (K + 1)(R + 6) J + 2 R J + 2 R^2
 *            + (T + 3) J + 3 T + 2, and the reference method's S J + J^2
 *            + R J), the warm start's factors T R^2, the method stage's
 *            rules and error tables 7 T + 3, the limits and the joint
 *            weights' scales and traced velocity 6 J + 5 (the methods'
 *            scratch shares its place with the blocked stage's, 2 J^2 +
 *            R (J + R + 1), which runs after them);
 *   ints     25 T + 2 J + 2 R + 47; pointers 4 T + J + R + 19; the SVD's
 *            scratch (sbik_svd_work); T sides; padding, at most two units
 *            a task and 16 besides;
 *   the blocked stage (SBIK_SOLVER_BLOCKED_): its settings, 4 scalars,
 *            its watch of each task, 4 scalars and 8 ints, J + R ints of
 *            scratch, and its pointer.
 */
#define SBIK_SOLVER_WALK_REALS_                                                       \
    ((size_t)SBIK_MAX_STACK_ROWS * (SBIK_MAX_JOINTS + 1) +                            \
     (size_t)(SBIK_MAX_ENUMERATED + 1) * (SBIK_MAX_TASK_ROWS + 6) * SBIK_MAX_JOINTS + \
     2 * (size_t)SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS +                               \
     2 * (size_t)SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS +                            \
     (size_t)(SBIK_MAX_TASKS + 3) * SBIK_MAX_JOINTS + 3 * (size_t)SBIK_MAX_TASKS + 2)
#define SBIK_SOLVER_REFERENCE_REALS_                                                             \
    ((size_t)SBIK_MAX_STACK_ROWS * SBIK_MAX_JOINTS + (size_t)SBIK_MAX_JOINTS * SBIK_MAX_JOINTS + \
     (size_t)SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS)
/* a step's scratch: one method's, then the blocked stage's */
#define SBIK_SOLVER_BLOCKED_SCRATCH_REALS_           \
    (2 * (size_t)SBIK_MAX_JOINTS * SBIK_MAX_JOINTS + \
     (size_t)SBIK_MAX_TASK_ROWS * (SBIK_MAX_JOINTS + SBIK_MAX_TASK_ROWS + 1))
#define SBIK_SOLVER_METHOD_REALS_                                                     \
    (SBIK_SOLVER_WALK_REALS_ > SBIK_SOLVER_REFERENCE_REALS_ ? SBIK_SOLVER_WALK_REALS_ \
                                                            : SBIK_SOLVER_REFERENCE_REALS_)
#define SBIK_SOLVER_SCRATCH_REALS_                                  \
    (SBIK_SOLVER_METHOD_REALS_ > SBIK_SOLVER_BLOCKED_SCRATCH_REALS_ \
         ? SBIK_SOLVER_METHOD_REALS_                                \
         : SBIK_SOLVER_BLOCKED_SCRATCH_REALS_)
#define SBIK_SOLVER_BLOCKED_                                                             \
    (sizeof(sbik_real) * (4 * (size_t)SBIK_MAX_TASKS + 4) +                              \
     sizeof(int) * (8 * (size_t)SBIK_MAX_TASKS + SBIK_MAX_JOINTS + SBIK_MAX_TASK_ROWS) + \
     sizeof(void *))
#define SBIK_SOLVER_SIZE                                                                           \
    (sizeof(sbik_real) * ((size_t)SBIK_MAX_TASKS *                                                 \
                              (SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS + 2 * SBIK_MAX_TASK_ROWS + 8 + \
                               SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS) +                          \
                          (size_t)SBIK_MAX_TASKS * SBIK_MAX_TASK_ROWS +                            \
                          (2 * (size_t)SBIK_MAX_TASKS + 11) * SBIK_MAX_JOINTS +                    \
                          7 * (size_t)SBIK_MAX_TASKS + 8 + SBIK_SOLVER_SCRATCH_REALS_) +           \
     sizeof(int) * (25 * (size_t)SBIK_MAX_TASKS + 2 * (size_t)SBIK_MAX_JOINTS +                    \
                    2 * (size_t)SBIK_MAX_TASK_ROWS + 47) +                                         \
     sizeof(void *) * (4 * (size_t)SBIK_MAX_TASKS + SBIK_MAX_JOINTS + SBIK_MAX_TASK_ROWS + 19) +   \
     sizeof(sbik_svd_work) + SBIK_MAX_TASKS + SBIK_PAD_UNIT * (2 * (size_t)SBIK_MAX_TASKS + 16) +  \
     SBIK_SOLVER_BLOCKED_)

/* The solver: SBIK_SOLVER_SIZE bytes of caller-owned storage, aligned for
 * anything (keep it in a static or in your own struct, as FreeRTOS's
 * StaticTask_t). Only the functions below read or write it. */
typedef struct {
    sbik_align storage[(SBIK_SOLVER_SIZE + sizeof(sbik_align) - 1) / sizeof(sbik_align)];
} sbik_solver;

/* ---- configuration ---- */

/* Start a solver for n joints (1..SBIK_MAX_JOINTS) with settings (NULL:
 * the defaults), no tasks and no optional stage. SBIK_ERR_CONFIG
 * (sbik_abi.h) when the caller was compiled with other limits, scalar type
 * or version than the library: nothing is written but the refusal mark,
 * and every later call on that storage returns SBIK_ERR_CONFIG too, steps
 * included, until an init by a matching caller starts it afresh. Init
 * never reads the storage (it may be uninitialised); called from inside
 * the solver's own step (the trace) it ends that step (SBIK_ERR_STATE,
 * qdot = 0), leaving the new solver as init made it. To say which
 * parameter differs:
 *   sbik_abi mine = SBIK_ABI_OF(sbik_solver); char why[80];
 *   sbik_abi_explain(&mine, 0, why, sizeof why);  ("SBIK_MAX_JOINTS: application 4, library 12") */
sbik_status sbik_solver_init_abi(sbik_solver *solver, int n, const sbik_settings *settings,
                                 sbik_abi abi);
#define sbik_solver_init(solver, n, settings) \
    sbik_solver_init_abi((solver), (n), (settings), SBIK_ABI_OF(sbik_solver))

/* Replace the settings (NULL: the defaults), validated as
 * sbik_settings_why says; effective from the next step. */
sbik_status sbik_solver_configure(sbik_solver *solver, const sbik_settings *settings);

/* Append a task (reference §3) below the others. id (may be NULL)
 * receives its index, the task's bit in every mask. Refusals as
 * sbik_task_spec_why, and SBIK_ERR_TOO_MANY_TASKS (SBIK_MAX_TASKS),
 * SBIK_ERR_SIZE (the rows of all tasks above SBIK_MAX_STACK_ROWS). */
sbik_status sbik_solver_add_task(sbik_solver *solver, const sbik_task_spec *spec, int *id);

/* Append n joint-limit set-based tasks, joint 0 first: bounds qmin[i] <=
 * qmax[i], bearing areas of width margin (>= 0, thresholds qmin+margin and
 * qmax-margin, which must stay ordered), gain and hysteresis for all.
 * Either all are added or none. first_id (may be NULL) receives the index of
 * joint 0's task; feed them with sbik_solver_feed_joint_limits. */
sbik_status sbik_solver_add_joint_limits(sbik_solver *solver, const sbik_real *qmin,
                                         const sbik_real *qmax, sbik_real margin, sbik_real gain,
                                         sbik_real hyst, int *first_id);

/* Replace task id's spec between steps (its bounds, thresholds, gain and
 * band; kind and rows are fixed: another kind SBIK_ERR_TASK_ID, other rows
 * SBIK_ERR_SIZE), validated as sbik_task_spec_why says; effective from the
 * next step. The task keeps its data and its side (the hysteresis then
 * reads the new thresholds); a bound moved past the task's value leaves
 * it outside its set, where its push-back brings it back at its gain,
 * step safety never scales the step for it (it cannot freeze the arm) and
 * validity keeps it from getting worse (reference §3.3). */
sbik_status sbik_solver_set_task(sbik_solver *solver, int id, const sbik_task_spec *spec);

/* Take task id out of the steps (enabled 0) or back in (1, as after
 * add): a disabled task takes no part in a step (it needs no feed, is
 * never active, step safety does not protect it) and keeps its spec; it
 * comes back with side 0 and must be fed before the next step. Effective
 * from the next step (reference §3.3). */
sbik_status sbik_solver_enable_task(sbik_solver *solver, int id, int enabled);

/* Per-candidate callback, or NULL (the default). The callback must not use
 * the solver but to read it: while a step runs every call that changes it
 * (configuration, feeds, a nested step, a brake) is refused with
 * SBIK_ERR_STATE and changes nothing, and a sbik_solver_init of it ends the
 * running step (SBIK_ERR_STATE, qdot = 0), leaving the new solver as init
 * made it. */
sbik_status sbik_solver_set_trace(sbik_solver *solver, sbik_trace_fn fn, void *user);

/* SBIK_OK for an initialised solver, SBIK_ERR_CONFIG for one refused by
 * the configuration guard, SBIK_ERR_STATE for storage never initialised,
 * SBIK_ERR_NULL. */
sbik_status sbik_solver_status(const sbik_solver *solver);

/* What a solver is: its joints and tasks, and the worst-case work of one
 * step of this configuration (every set-based task active), for reasoning
 * about the WCET before the robot moves. */
typedef struct {
    int joints;
    int tasks;
    sbik_work_bound work;
} sbik_solver_info;

/* Fill info (every byte). SBIK_OK; SBIK_ERR_NULL; the solver's refusal
 * (sbik_solver_status) with nothing written. */
sbik_status sbik_solver_get_info(const sbik_solver *solver, sbik_solver_info *info);

/* ---- the previous period ---- */

/* What a step carries to the next: the activation sides (hysteresis,
 * reference §3.2) and, for the motion rules and the brake (sbik_motion.h),
 * the previous commands and choice. After sbik_solver_init: every side 0,
 * at rest (both commands zero), no previous choice. */
typedef struct {
    signed char side[SBIK_MAX_TASKS];       /* -1, 0, +1 for set-based tasks; 0 for others */
    sbik_real qdot[SBIK_MAX_JOINTS];        /* the command of the previous period (rad/s) */
    sbik_real qdot_before[SBIK_MAX_JOINTS]; /* the command of the period before it; the
                                             * previous acceleration is
                                             * (qdot - qdot_before) / dt */
    uint32_t included;                      /* tasks included in the previous choice (task bits) */
    int has_choice;                         /* 0: no previous choice, continuity does not act */
} sbik_solver_state;

/* Read or replace the previous period, e.g. to replay a logged step, to
 * start from (or resynchronise to) a measured velocity (qdot_before =
 * qdot: no previous acceleration). set validates every field first and
 * changes nothing when it refuses: a side other than -1, 0, +1
 * SBIK_ERR_PARAM, a nonzero side or an included bit of no set-based task
 * SBIK_ERR_TASK_ID, NaN or Inf SBIK_ERR_NONFINITE, above SBIK_INPUT_MAX
 * SBIK_ERR_RANGE, has_choice other than 0 or 1 SBIK_ERR_PARAM. The state
 * is sized by the limits: a caller whose limits differ from the library's
 * is refused with SBIK_ERR_CONFIG (sbik_abi.h), its state neither read nor
 * written, the solver unchanged. */
sbik_status sbik_solver_get_state_abi(const sbik_solver *solver, sbik_solver_state *state,
                                      sbik_abi abi);
#define sbik_solver_get_state(solver, state) \
    sbik_solver_get_state_abi((solver), (state), SBIK_ABI_OF(sbik_solver_state))
sbik_status sbik_solver_set_state_abi(sbik_solver *solver, const sbik_solver_state *state,
                                      sbik_abi abi);
#define sbik_solver_set_state(solver, state) \
    sbik_solver_set_state_abi((solver), (state), SBIK_ABI_OF(sbik_solver_state))

/* ---- every period ---- */

/*
 * Task id's data for the next step, copied: its Jacobian J (rows x n,
 * row-major) and
 *   equality: value = the error sigma_des - sigma (rows values), rate =
 *             the feed-forward sigma_dot_des (rows) or NULL for zero;
 *   set-based: value = &sigma (its value), rate = &sigma_dot_env, the rate
 *             at which sigma changes by itself while the joints stand still
 *             (a moving obstacle's, in the task's units per second), or
 *             NULL for 0. The step then predicts sigma's rate as J qdot +
 *             sigma_dot_env: an included task holds it against an
 *             environment closing toward its bound (J qdot = sigma_dot_ref
 *             - sigma_dot_env; one moving away is not followed), validity
 *             and step safety
 *             read it (reference §3.2, §5, §6.1), and a bound that the
 *             limits cannot keep is reported (SBIK_WARN_BOUND_LOST).
 * NaN or Inf SBIK_ERR_NONFINITE and a value above SBIK_INPUT_MAX
 * SBIK_ERR_RANGE (Jacobian, value or rate): the data is kept and makes the
 * next step refuse too. SBIK_ERR_TASK_ID for no such task; SBIK_ERR_NULL.
 */
sbik_status sbik_solver_feed(sbik_solver *solver, int id, const sbik_real *J,
                             const sbik_real *value, const sbik_real *rate);

/* The n joint-limit tasks starting at first_id: J = unit rows, sigma = q[i]. */
sbik_status sbik_solver_feed_joint_limits(sbik_solver *solver, int first_id, const sbik_real *q);

/*
 * One control step of length dt > 0 (seconds; used by reference §6). Writes the
 * n joint velocities to qdot and fills report (may be NULL).
 * Returns SBIK_OK, SBIK_WARN_NOT_CONVERGED (an SVD hit its cap; the
 * result is still used) or SBIK_WARN_BOUND_LOST (report->lost: a moving
 * environment wins this period, reference §6.1; the command is still the
 * best step safety has, and takes precedence over not converged); on SBIK_ERR_* qdot is all zero, the report says
 * nothing was chosen, and the solver is unchanged but for the fed flags:
 * every enabled task must be fed again before the next step. (With a NULL
 * or uninitialised solver there is no n: the report is zeroed, qdot is not
 * written.) For dt: NaN or Inf SBIK_ERR_NONFINITE, <= 0 SBIK_ERR_DT, above
 * SBIK_INPUT_MAX SBIK_ERR_RANGE. SBIK_ERR_MISSING_DATA: an enabled task
 * not fed; a feed's refusal of its data; SBIK_ERR_RANGE too for (the
 * backstop, never expected) a non-finite qdot. SBIK_ERR_CONFIG (a caller
 * whose sbik_report or limits differ from the library's, or a solver
 * refused before) writes nothing, and the solver stays refused.
 */
sbik_status sbik_solver_step_abi(sbik_solver *solver, sbik_real dt, sbik_real *qdot,
                                 sbik_report *report, sbik_abi abi);
#define sbik_solver_step(solver, dt, qdot, report) \
    sbik_solver_step_abi((solver), (dt), (qdot), (report), SBIK_ABI_OF(sbik_report))

/* One period of a ramped stop from the committed command: every joint
 * moves toward zero by q̈max_i dt (the motion stage's acceleration limits,
 * sbik_motion.h; zero at once without them, or for a joint whose limit is
 * INFINITY; a speed left within the step's rounding counts as stopped);
 * the result goes to qdot (n) and becomes the committed command, the
 * choice is kept. Every period makes progress: where q̈max_i dt is below
 * half the speed's ulp (above 2^24 q̈max_i dt in float, 2^53 in double:
 * 1e8 rad/s at 10 rad/s^2 and 1 ms in float), the speed goes down by one
 * ulp instead, the smallest change the type has. The jerk limits are not
 * kept by a stop.
 * Returns SBIK_OK; SBIK_ERR_NULL; for dt SBIK_ERR_NONFINITE (NaN, Inf),
 * SBIK_ERR_DT (<= 0), SBIK_ERR_RANGE (above SBIK_INPUT_MAX); SBIK_ERR_STATE
 * from inside the solver's own step: qdot zeroed (n values) on each of
 * these. On a solver never initialised (SBIK_ERR_STATE) or refused by the
 * guard (SBIK_ERR_CONFIG) there is no n, and qdot is not written: the
 * caller zeroes its own (sbik_controller does). */
sbik_status sbik_solver_brake(sbik_solver *solver, sbik_real dt, sbik_real *qdot);

/* ---- optional stages ----
 * Each has a settings struct, its defaults and its reasons; one enable call
 * installs it (NULL disables it; enabling again restarts its own state) and
 * is validated as its _why says, changing nothing when it refuses. */

/* The motion rules (sbik_motion.h): install the stage with settings (NULL:
 * remove it, as if never enabled), effective from the next step. The
 * previous period (sbik_solver_state) is the solver's and is kept: the
 * stage has no state of its own. */
sbik_status sbik_solver_enable_motion(sbik_solver *solver, const sbik_motion_settings *settings);

/* Warm start of each multi-row task's own pseudoinverse J_t^+ (reference
 * §2's Jacobi SVD, on J_t^T): a task's factorisation starts from the
 * previous step's right factor of the transpose (one small matrix per
 * task, kept in the solver and re-orthonormalised every
 * reorthonormalise_every steps) and so needs fewer sweeps while J_t moves
 * little; the sweep cap and so the worst case are unchanged, the result
 * equals the cold start's to the SVD's accuracy (not bit for bit; a choice
 * at a near-tie may differ). Off by default (reference §2 says why): then
 * a step depends only on its inputs and the previous period, so one logged
 * step replays alone (sbik-solve). With it on a step depends on the
 * history of factorisations since the stage was enabled too: a logged run
 * replays exactly when the replay enables it (or inits) at the same period
 * and steps through the same inputs. Enabling again forgets the kept
 * factors. Candidates' projected SVDs and the reference method always
 * start cold. */
typedef struct {
    int reorthonormalise_every; /* steps between Gram-Schmidt passes of a kept factor, >= 1 */
} sbik_warm_settings;

/* reorthonormalise_every 4: a kept factor drifts from orthonormal by about
 * 2 eps a step, so it stays within 8 eps of it, for a quarter of the cost
 * of a pass every step. */
void sbik_warm_settings_default(sbik_warm_settings *settings);
/* NULL when valid, else what is wrong (SBIK_ERR_PARAM: below 1). */
const char *sbik_warm_settings_why(const sbik_warm_settings *settings);
sbik_status sbik_solver_enable_warm_start(sbik_solver *solver, const sbik_warm_settings *settings);

/* How candidates are built (reference §4). */
typedef enum {
    /* Depth-first over the priority list, sharing every prefix; projectors by
     * the recursive form N' = N (I - (J N)^+ (J N)). The default. */
    SBIK_METHOD_SHARED_PREFIX = 0,
    /* Every candidate from scratch by reference §4's definition: the stacked
     * Jacobian J_<t and its SVD at every level. Slow; the reference. */
    SBIK_METHOD_REFERENCE = 1
} sbik_method;

/* How a candidate's levels compose (reference §4, §4.1). */
typedef enum {
    SBIK_COMPOSITION_NSB = 0,          /* q += N J_t^+ sigma_ref: the paper's (the default) */
    SBIK_COMPOSITION_LEXICOGRAPHIC = 1 /* q += (J_t N)^+ (sigma_ref - J_t q), exact projectors */
} sbik_composition;

/* How the choice among candidates is made (reference §5, §5.1). */
typedef enum {
    SBIK_SELECTION_NORM = 0, /* fewest violations, then the largest norm: the paper's */
    SBIK_SELECTION_ERRORS =
        1 /* the smallest task errors in priority order, then the smallest norm */
} sbik_selection;

/* How the candidates are searched (reference §5, §5.2). */
typedef enum {
    SBIK_SEARCH_EXHAUSTIVE = 0, /* the tree of 2^min(k, K) candidates (the default) */
    SBIK_SEARCH_BOUNDED = 1     /* above search_above active tasks, at most budget candidates */
} sbik_search;

/* The method stage's settings. */
typedef struct {
    sbik_method method;           /* SBIK_METHOD_SHARED_PREFIX or SBIK_METHOD_REFERENCE */
    sbik_composition composition; /* SBIK_COMPOSITION_NSB or _LEXICOGRAPHIC */
    sbik_selection selection;     /* SBIK_SELECTION_NORM or _ERRORS */
    sbik_search search;           /* SBIK_SEARCH_EXHAUSTIVE or _BOUNDED */
    int budget;           /* the bounded search's candidates a step, 1..SBIK_SEARCH_BUDGET */
    int search_above;     /* the bounded search decides every active set-based task when more
                       * than this many are active, 0..SBIK_MAX_ENUMERATED; the tree below */
    sbik_real eps;        /* the lexicographic composition's damping (reference §2's law on
                           * J_t N): threshold, finite, >= 0 (the step's tol is at most it) */
    sbik_real lambda_max; /* and its damping at a zero singular value, finite, >= 0 */
    sbik_real grid;       /* selection by errors: a level's cells are grid * max(1, |target|)
                           * wide (sbik_error_width), finite, > 0 */
} sbik_method_settings;

/* The paper's method: the shared-prefix method, NSB, the norm, the whole
 * tree; for a bounded search a budget of 8 (at most SBIK_SEARCH_BUDGET:
 * the worst periods of reference §5.2's table fit a 1 kHz period of a 168
 * MHz Cortex-M4F) and search_above SBIK_SEARCH_ABOVE; the lexicographic
 * composition's eps = lambda_max = 0.15 (its gain is then s / eps^2 below
 * eps, never above 1 / eps: reference §4.1 says why); grid 1e-9 (1e-3 in
 * the float build, above the rounding of a candidate's errors). */
void sbik_method_settings_default(sbik_method_settings *settings);

/* NULL when settings are valid, else the rule they break ("budget must be
 * within 1..SBIK_SEARCH_BUDGET"): the reason behind a refusal of
 * sbik_solver_enable_method. */
const char *sbik_method_settings_why(const sbik_method_settings *settings);

/*
 * The method of every later step (NULL: the defaults). Refusals change
 * nothing: NULL solver SBIK_ERR_NULL; an unknown method, composition,
 * selection or search, a budget outside 1..SBIK_SEARCH_BUDGET (a bounded
 * search), a search_above outside 0..SBIK_MAX_ENUMERATED, a negative eps
 * or lambda_max or a grid <= 0 SBIK_ERR_PARAM; a NaN or infinite eps,
 * lambda_max or grid SBIK_ERR_NONFINITE; one above SBIK_INPUT_MAX
 * SBIK_ERR_RANGE; from inside a step SBIK_ERR_STATE. NULL or the
 * defaults are the core's shared-prefix walk; the reference method
 * (reference.c) and the other rules (method.c) are stages of their own,
 * installed here: a program that never asks for them links none of
 * their code. Enabling again replaces the rules (the stage keeps no state
 * between steps but the previous period's choice, which is the core's).
 */
sbik_status sbik_solver_enable_method(sbik_solver *solver, const sbik_method_settings *settings);

/* The blocked report (reference §12): when an equality task's error is not
 * being reduced because included set-based tasks above it or step safety's
 * scale take the directions it needs. Off by default; reported in
 * sbik_report.blocked. The stage only reads the step: qdot is the same
 * with it on or off. */
typedef struct {
    sbik_real share;    /* a share above it is a blocking one, in [0, 1) */
    sbik_real progress; /* the fraction of its error a task must lose within the window
                         * to count as moving, in (0, 1) */
    sbik_real window;   /* seconds, > 0: a blocking share with less progress than that for
                         * this long is a stall (counted in periods of the step's dt) */
    sbik_real reached;  /* an error norm at or below it (task units, >= 0) is the goal
                         * reached to the arithmetic: never blocked */
} sbik_blocked_settings;

/* share 0.5, progress 0.01 (1 %), window 0.2 s, reached 1e-9 (1e-5 in the
 * float build, the default tol). */
void sbik_blocked_settings_default(sbik_blocked_settings *settings);
/* NULL when valid, else what is wrong: NaN or Inf SBIK_ERR_NONFINITE, a
 * value outside its domain SBIK_ERR_PARAM, a window or reached above
 * SBIK_INPUT_MAX SBIK_ERR_RANGE. */
const char *sbik_blocked_settings_why(const sbik_blocked_settings *settings);
/* Install the stage with settings (NULL: remove it), effective from the
 * next step; enabling again forgets every task's progress watch. */
sbik_status sbik_solver_enable_blocked(sbik_solver *solver, const sbik_blocked_settings *settings);

#ifdef __cplusplus
}
#endif

#endif /* SBIK_SOLVER_H */
