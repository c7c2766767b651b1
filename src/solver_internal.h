/*
 * solver_internal.h - what the files of the step share. A step is one
 * pipeline, each stage a file that calls only the stages after it and the
 * linear algebra (docs/reference.md §0 draws it):
 *
 *   admit (solver.c) -> tree (tree.c) -> task velocities (solver.c; svd.c,
 *   or the warm-start stage, warm.c) -> enumerate (enumerate.c, or the
 *   reference method's stage, reference.c; the choice: the inline
 *   sbik_choose below) -> shape (shape.c: step safety, then the motion
 *   rules' stage, motion.c) -> the blocked stage (blocked.c, when enabled)
 *   -> report and commit (solver.c, period.c)
 *
 * The optional stages are reached only through the pointers their enable
 * calls install (sbik_solver_impl: motion, warm_velocity, enumerate,
 * blocked_report), so
 * a program that never enables one links none of it.
 */
#ifndef SBIK_SOLVER_INTERNAL_H
#define SBIK_SOLVER_INTERNAL_H

#include "sbik/sbik_solver.h"
#include <limits.h>
#include <string.h>
#include "sbik/sbik_select.h"
#include "names_internal.h"
#include "select_internal.h"
#include "compiler.h"
#include "real_math.h"
#include "svd_internal.h"

enum { SBIK_KIND_EQUALITY = SBIK_TASK_EQUALITY, SBIK_KIND_SET = SBIK_TASK_SET };

/* The damping law and validity slack of a step (sbik_settings, reference
 * §2, §3.2). */
typedef struct {
    sbik_real eps, lambda_max, tol, vtol;
} sbik_core_params;

/* A set-based task's bounds, thresholds, gain and band (sbik_task_spec). */
typedef struct {
    sbik_real min, max, amin, amax, gain, hyst;
} sbik_set_spec;

/* A task's record. */
typedef struct {
    int kind; /* SBIK_KIND_* */
    int rows;
    int enabled; /* 0: taken out of the steps (sbik_solver_enable_task) */
    sbik_real gain;
    sbik_set_spec set;
    sbik_real J[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS];
    sbik_real error[SBIK_MAX_TASK_ROWS];
    sbik_real ff[SBIK_MAX_TASK_ROWS]; /* the rate fed: an equality task's feed-forward;
                                       * a set-based task's sigma_dot_env in ff[0] */
    sbik_real sigma;
    int fed;       /* given its data since the last step */
    int nonfinite; /* 0, or the status refusing its data (NaN/Inf, range) */
    int side;      /* activation side kept for hysteresis */
    int inclusion; /* a set task included: sbik_inclusion (reference §3.2) */
} sbik_task_record;

/* Per-step tables of the shared-prefix method (enumerate.c), kept in the
 * solver so that a step's stack stays small. */

/* One fold's W^+ W = sum_j coef[j] u_j u_j^T: u_j = s_j v_j (the closed
 * forms) or v_j (the row space, the general SVD), coef[j] = c_j / |u_j|^2
 * with c_j = s_j g(s_j) in (0, 1]. exact: every c_j is 1 (the dropped ones
 * are left out). */
typedef struct {
    int nvec, exact;
    const sbik_real *vec[SBIK_MAX_JOINTS];
    sbik_real coef[SBIK_MAX_JOINTS];
} sbik_fold;

/* The shape of a vector, for the sparse specialisations: all zero, one
 * nonzero entry (at), or more. */
typedef enum { SBIK_SHAPE_ZERO, SBIK_SHAPE_UNIT, SBIK_SHAPE_DENSE } sbik_shape_kind;
typedef struct {
    sbik_shape_kind kind;
    int at; /* SBIK_SHAPE_UNIT: the nonzero entry */
} sbik_vec_shape;

/* The most one-row levels above the first level every candidate walks
 * whose products are cached (enumerate.c, the product cache): each saves
 * its own kernel at every visit and costs two more vectors in every fold
 * above it, so the gain falls with height. */
#define SBIK_CACHED_SET_LEVELS 2

/* Vectors of one buffer of the product cache: the rows and velocity of
 * the first level every candidate walks, the next level's velocity, and
 * SBIK_CACHED_SET_LEVELS levels of one row and a velocity above. */
#define SBIK_CACHE_VECTORS (SBIK_MAX_TASK_ROWS + 2 + 2 * SBIK_CACHED_SET_LEVELS)

/* What the levels and active tasks of one step look like, found once per
 * step. */
typedef struct {
    /* per level: the shape of a 1-row J (a zero row or more rows count as
     * dense: the general path), and of y_t */
    sbik_vec_shape row_shape[SBIK_MAX_TASKS];
    sbik_vec_shape y_shape[SBIK_MAX_TASKS];
    int live_end; /* one past the last level whose y_t is not zero; 0: none */
    /* The active tasks for the validity test, split by the shape of their
     * rows: with a single nonzero, the first at each joint j in joint_*
     * (rate = joint_coef[j] * qdot[j]; joint_coef[j] = 0 for none, a rate
     * of 0 that is always valid) and any further one at the same joint in
     * unit_* (rate = unit_coef * qdot[unit_at]), both valid up to vtol;
     * ndense others (rate = side * J . qdot), each valid up to its
     * sbik_valid_limit: the rows of more than one nonzero, and every row
     * whose environment moves (sigma_dot_env != 0, so that the joint and
     * unit tests keep the constant vtol); rows of zeros that do not move
     * are always valid (0 <= vtol) and left out; njoint of them at some
     * joint, 0: the test is skipped. */
    sbik_real joint_coef[SBIK_MAX_JOINTS];
    uint32_t joint_key[SBIK_MAX_JOINTS], joint_task[SBIK_MAX_JOINTS];
    int njoint, nunit, ndense;
    int unit_at[SBIK_MAX_TASKS];
    sbik_real unit_coef[SBIK_MAX_TASKS];                          /* side * the nonzero entry */
    uint32_t unit_key[SBIK_MAX_TASKS], unit_task[SBIK_MAX_TASKS]; /* key bit, task bit */
    const sbik_real *dense_J[SBIK_MAX_TASKS];
    sbik_real dense_side[SBIK_MAX_TASKS];
    sbik_real dense_limit[SBIK_MAX_TASKS]; /* sbik_valid_limit */
    uint32_t dense_key[SBIK_MAX_TASKS], dense_task[SBIK_MAX_TASKS];
    /* The product cache (enumerate.c): the levels cache_from .. cache_end -
     * 1 take their products N x from s->prefix.cache, cache_at[l] the first
     * of level l's vectors there (its rows J^T when it folds, then y when
     * it moves; cache_at[cache_end] = cache_len); cache_x and cache_shape
     * say what vector v is the product N^T x of;
     * a fold at level l writes buffer cache_buffer[l]. cache_end = 0: no
     * cache. cache_start: the level whose walk forms the products from the
     * whole stack (0: the top's, as the walk starts; above 0 for the
     * bounded search's decisions beyond SBIK_MAX_ENUMERATED, enumerate.c's
     * plan_cache). */
    int cache_from, cache_end, cache_len, cache_start;
    int cache_at[SBIK_MAX_TASKS + 1];
    int cache_buffer[SBIK_MAX_TASKS];
    const sbik_real *cache_x[SBIK_CACHE_VECTORS];
    sbik_vec_shape cache_shape[SBIK_CACHE_VECTORS];
} sbik_prefix_plan;

/*
 * A level's projector as a stack of rank-one folds (enumerate.c, reference
 * §4): N = D (I - c_0 u_0 u_0^T) ... (I - c_m-1 u_m-1 u_m-1^T) over the
 * entries e < depth (c_e |u_e|^2 in (0, 1]), D = diag(d) with d of 0s
 * and 1s (the joint-limit rows folded before any other). The state saved
 * at a level is where a later candidate restarts: the entries above depth
 * are then overwritten, the ones below are its own.
 */
typedef struct {
    const sbik_real *q;     /* the velocity sum before the level */
    const sbik_real *d;     /* D's diagonal */
    const sbik_real *cache; /* the cached products under this N (plan.cache_*), or NULL */
    int depth;              /* entries in force */
    int rank;               /* while N is an orthogonal projector: n minus the directions
                     * folded; n once a fold was damped, so 0 means N is zero */
    int orthogonal;         /* every fold so far undamped: N is symmetric */
} sbik_level_state;

/* Entries a fold stack may hold: every fold of a candidate's levels at
 * once, each at most min(rows, n) directions, and the rows of all tasks
 * at most SBIK_MAX_STACK_ROWS (sbik_solver_add_*). */
#define SBIK_FOLD_ENTRIES SBIK_MAX_STACK_ROWS

/* The one factor L of a row-space fold whose SVD, wanted for the step's
 * smallest singular value only, is put off (enumerate.c, hold_smallest). */
typedef struct {
    int held;            /* Lt, rows, low, high hold an L */
    int rows;            /* L is rows x rows, full rank */
    sbik_real low, high; /* its interval (sbik_lq_singular_interval) */
    sbik_real Lt[SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS];
} sbik_held_factor;

/* The state saved at each enumerated level, where later candidates
 * restart, the fold being analysed, a held factor, the fold stack and the
 * diagonals of D. */
typedef struct {
    sbik_prefix_plan plan;
    sbik_level_state saved[SBIK_MAX_TASKS + 1];
    sbik_fold fold;
    sbik_held_factor held;
    sbik_real entry_u[SBIK_FOLD_ENTRIES * SBIK_MAX_JOINTS]; /* entry e's u at e n */
    sbik_real entry_c[SBIK_FOLD_ENTRIES];
    /* a level's rows J N where the closed forms do not turn them in the
     * free entries, and a row-space fold's scratch H and L^T */
    sbik_real rows[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS];
    sbik_real rows_work[SBIK_MAX_TASK_ROWS * (SBIK_MAX_JOINTS + SBIK_MAX_TASK_ROWS)];
    sbik_real diag[SBIK_MAX_TASKS + 1][SBIK_MAX_JOINTS]; /* per level: a D it made */
    /* the product cache, in the buffers of plan.cache_buffer (0: the top's) */
    sbik_real cache[SBIK_MAX_ENUMERATED + 1][SBIK_CACHE_VECTORS * SBIK_MAX_JOINTS];
} sbik_prefix_scratch;

/* The reference method's scratch (enumerate.c): the stacked Jacobian of
 * the tasks above a level and its projector. */
typedef struct {
    sbik_real stack[SBIK_MAX_STACK_ROWS * SBIK_MAX_JOINTS];
    sbik_real N[SBIK_MAX_JOINTS * SBIK_MAX_JOINTS];
    sbik_real rows[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS]; /* J_t N (method.c) */
} sbik_reference_scratch;

/*
 * Issue 20's method stage (method.c, reference §4.1, §5.1, §5.2): the
 * composition of a candidate, the rule that selects among them and the
 * bounded search. solver.c and tree.c read the rules (the damping and the
 * task velocities a composition needs, which tasks are decided); the step
 * reaches the stage's code only through the pointers sbik_method_apply
 * (method.c) installs, so that a program that never asks for it links
 * none of it. All zero (init): the paper's method, enumerate.c.
 */
enum { SBIK_COMPOSE_NSB = 0, SBIK_COMPOSE_LEXICOGRAPHIC = 1 };
enum { SBIK_SELECT_BY_NORM = 0, SBIK_SELECT_BY_ERRORS = 1 };
typedef struct {
    int method;       /* SBIK_METHOD_*: the walk, or every candidate by its definition */
    int composition;  /* SBIK_COMPOSE_* */
    int selection;    /* SBIK_SELECT_BY_* */
    int budget;       /* candidates of the bounded search; 0: the whole tree */
    int search_above; /* with budget > 0: the search decides every active task above this many */
    sbik_real eps;    /* the lexicographic composition's damping (reference §4.1) */
    sbik_real lambda_max;
    sbik_real grid; /* the error grid's relative width (reference §5.1) */
} sbik_method_rules;

struct sbik_solver_impl_s;
/* The stage's worst-case work of a step (sbik_solver_get_info's work, in
 * place of sbik_enumeration_work's tree); its enumeration is the solver's
 * enumerate entry (sbik_enumerate_fn). */
typedef void (*sbik_work_fn)(const struct sbik_solver_impl_s *s, sbik_work_bound *bound);

/* The stage's scratch of a step: per level of the tree, whether its task
 * is an inequality (an active set task), the target of its error and its
 * grid's width (reference §5.1), the errors of the candidate being
 * ranked, of the best so far and of the previous choice (selection
 * continuity), and the best's cells on the grid. */
typedef struct {
    int levels;
    int lost_at; /* the level whose cell made the last candidate lose to the best, or -1 */
    int inequality[SBIK_MAX_TASKS];
    int unit[SBIK_MAX_TASKS]; /* a set task's one nonzero entry of its row, or -1 */
    sbik_real target[SBIK_MAX_TASKS];
    sbik_real width[SBIK_MAX_TASKS];
    sbik_real inv_width[SBIK_MAX_TASKS];
    sbik_real error[SBIK_MAX_TASKS];
    sbik_real best_error[SBIK_MAX_TASKS];
    sbik_real best_cell[SBIK_MAX_TASKS];
    sbik_real keep_error[SBIK_MAX_TASKS];
} sbik_method_scratch;
/* The blocked stage's scratch (blocked.c), used after the enumeration and
 * so in the union with the methods' scratch: the orthonormal directions
 * the levels above an equality task take (taken; which task took each:
 * sbik_blocked_state.taken_by), the Gram-Schmidt factor of the set-based
 * ones, the task's image of each, a task-space column, and an orthonormal
 * basis of the images of the free and the taken directions (image; which
 * task each is of: sbik_blocked_state.image_of). */
typedef struct {
    sbik_real taken[SBIK_MAX_JOINTS * SBIK_MAX_JOINTS];
    sbik_real factor[SBIK_MAX_JOINTS * SBIK_MAX_JOINTS];
    sbik_real images_of_taken[SBIK_MAX_JOINTS * SBIK_MAX_TASK_ROWS];
    sbik_real column[SBIK_MAX_TASK_ROWS];
    sbik_real image[SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS];
} sbik_blocked_scratch;

/* What the blocked stage found for one task in one step (blocked.c). */
typedef struct {
    sbik_real share; /* of its reference, removed */
    int by;          /* -1: none */
    sbik_limiter limiter;
} sbik_blocked_finding;

/* The blocked stage's settings and its watch of every equality task
 * (blocked.c): the windows of its error (the lowest error of the current
 * one and of the last, the periods in the current one, 0: no watch;
 * whether a last one is known and whether it made no progress), the age
 * of the task's last share above the threshold (an age: 0 none, else the
 * periods since plus one), of the stretch of such shares and that step's
 * finding, and whether the task is reported stalled (and its lowest error). */
typedef struct {
    sbik_real share, progress, window, reached;
    sbik_real window_min[SBIK_MAX_TASKS], last_min[SBIK_MAX_TASKS];
    sbik_real stall_low[SBIK_MAX_TASKS]; /* the lowest error of the stall's windows */
    int window_age[SBIK_MAX_TASKS];
    int have_last[SBIK_MAX_TASKS];
    int still[SBIK_MAX_TASKS];
    int high_age[SBIK_MAX_TASKS];
    int stretch_age[SBIK_MAX_TASKS];
    sbik_blocked_finding high[SBIK_MAX_TASKS];
    int stalled[SBIK_MAX_TASKS];
    int taken_by[SBIK_MAX_JOINTS]; /* step scratch (sbik_blocked_scratch) */
    int image_of[SBIK_MAX_TASK_ROWS];
} sbik_blocked_state;

/* The previous period's commands and choice (sbik_solver_state; the sides
 * are the task records'), committed by every successful step. */
typedef struct {
    sbik_real qdot[SBIK_MAX_JOINTS];
    sbik_real qdot_before[SBIK_MAX_JOINTS];
    uint32_t included;
    int has_choice;
} sbik_motion_state;

/* Issue 13's rules (motion.c): the stage's settings, and the previous
 * period (the core's: period.c commits it, the brake reads it, with the
 * acceleration limits when the stage has them). */
typedef struct {
    sbik_real continuity; /* 0 off, else in (0, 1) */
    int has_accel, has_jerk;
    sbik_real qddmax[SBIK_MAX_JOINTS];  /* rad/s^2, > 0, may be INFINITY */
    sbik_real qdddmax[SBIK_MAX_JOINTS]; /* rad/s^3 */
    sbik_motion_state state;            /* committed by successful steps */
} sbik_motion;

struct sbik_tree_s;
struct sbik_outcome_s;
struct sbik_limit_s;

/* The motion rules' stage (motion.c), as sbik_solver_enable_motion
 * installs it; shape.c reaches it only through these. */
typedef struct {
    /* continuity: replace out's best by the kept candidate when it is close
     * enough; 1 when it did */
    int (*select)(const struct sbik_solver_impl_s *s, struct sbik_outcome_s *out);
    /* the room of a hard bound at distance room >= 0 along a task row J
     * that one step of dt may use: dt times the largest speed the
     * acceleration limits can still stop within room (room itself without
     * them) */
    sbik_real (*room)(const struct sbik_solver_impl_s *s, const sbik_real *J, sbik_real room,
                      sbik_real dt);
    /* acceleration and jerk limits on qdot (in: reference §6's result,
     * out: the command), the hard bounds of the tasks but violated (task
     * bits) and the speed limits winning when safety is on; limit (in:
     * what set alpha) becomes the last rule that shortened the command */
    void (*limit)(const struct sbik_solver_impl_s *s, sbik_real dt, uint32_t violated,
                  sbik_real *qdot, sbik_motion_report *rep, struct sbik_limit_s *limit);
} sbik_motion_stage;

/* y_t of a multi-row task t (the warm-start stage, warm.c). */
typedef void (*sbik_task_velocity_fn)(struct sbik_solver_impl_s *s, int t,
                                      struct sbik_outcome_s *out);

/* Every candidate of a step's tree and the choice among them (the
 * reference method's stage, reference.c). */
typedef void (*sbik_enumerate_fn)(struct sbik_solver_impl_s *s, const struct sbik_tree_s *tree,
                                  struct sbik_outcome_s *out);

struct sbik_shaped_s;

/* The blocked stage (blocked.c), after the shape stage: what the step did
 * to each equality task, into rep. */
typedef void (*sbik_blocked_fn)(struct sbik_solver_impl_s *s, const struct sbik_tree_s *tree,
                                const struct sbik_outcome_s *out,
                                const struct sbik_shaped_s *shaped, sbik_real dt,
                                sbik_blocked_report *rep);

/* The solver behind sbik_solver's storage. SBIK_SOLVER_SIZE (sbik_solver.h)
 * bounds it: solver.c asserts that it is large enough. */
typedef struct sbik_solver_impl_s {
    uint32_t abi_state; /* SBIK_ABI_STATE_*: first, where a refusal can mark it */
    int n;              /* joints */
    int ntasks;
    sbik_core_params params;
    /* the optional stages installed (NULL: not enabled) */
    const sbik_motion_stage *motion_stage;
    sbik_task_velocity_fn warm_velocity;
    sbik_enumerate_fn enumerate; /* NULL: the shared-prefix walk (enumerate.c) */
    sbik_work_fn work;           /* NULL: the tree's (sbik_enumeration_work) */
    sbik_blocked_fn blocked_report;
    int safety;
    int has_speed_limits;
    int stepping; /* 1 while a step runs: refuse re-entry from the trace */
    sbik_real qdmax[SBIK_MAX_JOINTS];
    sbik_trace_fn trace;
    void *trace_user;
    sbik_task_record task[SBIK_MAX_TASKS];

    /* step scratch: everything a step needs, so the stack stays small */
    signed char step_side[SBIK_MAX_TASKS];                   /* sides of this step */
    sbik_real sigma_ref[SBIK_MAX_TASKS][SBIK_MAX_TASK_ROWS]; /* sigma_dot_ref,t */
    sbik_real y[SBIK_MAX_TASKS][SBIK_MAX_JOINTS];            /* J_t^+ sigma_ref,t */
    sbik_real level_qdot[SBIK_MAX_TASKS + 1][SBIK_MAX_JOINTS];
    sbik_real best_qdot[SBIK_MAX_JOINTS]; /* the choice's candidates (sbik_outcome) */
    sbik_real kept_qdot[SBIK_MAX_JOINTS];
    union { /* a step runs one method */
        sbik_prefix_scratch prefix;
        sbik_reference_scratch reference;
        sbik_blocked_scratch blocked; /* after the enumeration */
    } scratch;
    sbik_svd_work svd;
    sbik_motion motion; /* issue 13's rules: motion.c; the previous period */
    /* The warm-start stage (warm.c): per task the previous factor warm_q
     * (warm_cols x warm_cols, column-major, as sbik_svd_work.v), warm_cols
     * 0 when there is none, and the periods since it was last
     * re-orthonormalised. */
    int warm_every; /* sbik_warm_settings.reorthonormalise_every */
    int warm_cols[SBIK_MAX_TASKS];
    int warm_age[SBIK_MAX_TASKS];
    sbik_real warm_q[SBIK_MAX_TASKS][SBIK_MAX_TASK_ROWS * SBIK_MAX_TASK_ROWS];
    /* Issue 20's method stage (its entries are enumerate and work above):
     * its rules and its scratch. */
    sbik_method_rules rules;
    sbik_method_scratch stage;
    sbik_blocked_state blocked; /* the blocked stage (blocked.c) */
    /* Joint weights (sbik_settings.joint_weight, reference §2): a step
     * solves for y = W^(1/2) qdot with every enabled task's J scaled to J
     * W^(-1/2) (solver.c, at admit) and maps the choice back, qdot = W^(-1/2)
     * y, before the shape stage. joint_scale holds w_i^(-1/2). Last, so
     * that the step's other members keep their offsets (and the M4F's
     * short address forms). */
    int has_weights;
    sbik_real joint_scale[SBIK_MAX_JOINTS];
    /* With weights the trace the caller set (user_trace, user_trace_user)
     * is called through solver.c's weighted_trace, which maps each
     * candidate's y back into trace_qdot: trace and trace_user above are
     * what the step calls. */
    sbik_trace_fn user_trace;
    void *user_trace_user;
    sbik_real trace_qdot[SBIK_MAX_JOINTS];
} sbik_solver_impl;

/* The private layout of the storage a caller hands in. */
static inline sbik_solver_impl *sbik_solver_impl_of(sbik_solver *solver)
{
    return (sbik_solver_impl *)(void *)solver;
}
static inline const sbik_solver_impl *sbik_solver_impl_of_const(const sbik_solver *solver)
{
    return (const sbik_solver_impl *)(const void *)solver;
}

/*
 * The one precondition of the solver (issue 18's R2, lwIP's pattern), for
 * every module that takes a solver: the read check of the calls that only
 * read it (SBIK_ERR_NULL; SBIK_ERR_CONFIG for a solver refused by the
 * guard, for good; SBIK_ERR_STATE for storage never initialised), and the
 * enter check of every call that may change it: readable, and not inside
 * its own step (the trace calling back: SBIK_ERR_STATE). Init alone takes
 * neither: it never reads the storage (reference §7's table).
 */
static inline sbik_status sbik_solver_read(const sbik_solver_impl *s)
{
    if (!s) return SBIK_ERR_NULL;
    sbik_status st = sbik_abi_state_status(s->abi_state);
    if (st != SBIK_OK) return st;
    return s->n >= 1 && s->n <= SBIK_MAX_JOINTS ? SBIK_OK : SBIK_ERR_STATE;
}
static inline sbik_status sbik_solver_enter(const sbik_solver_impl *s)
{
    sbik_status st = sbik_solver_read(s);
    if (st != SBIK_OK) return st;
    return s->stepping ? SBIK_ERR_STATE : SBIK_OK;
}

/* The enter check, then the status of the call's checked argument: the
 * first refusal (an enable call's: settings ? its check : accepted). */
static inline sbik_status sbik_solver_enter_with(const sbik_solver_impl *s, sbik_status checked)
{
    sbik_status st = sbik_solver_enter(s);
    return st != SBIK_OK ? st : checked;
}

/* Whether the step safety (and the braking bound) protects task t: an
 * enabled set-based task that the chosen candidate does not violate
 * (violated: task bits; shape.c says why). */
static inline int sbik_protects(const sbik_solver_impl *s, int t, uint32_t violated)
{
    const sbik_task_record *task = &s->task[t];
    return task->kind == SBIK_KIND_SET && task->enabled && !((violated >> t) & 1u);
}

/* A set-based task's environment rate sigma_dot_env (sbik_solver_feed's
 * rate; +0 when none). */
static inline sbik_real sbik_env_rate(const sbik_task_record *task)
{
    return task->ff[0];
}

/* reference §5's validity of an active task t in one form for every
 * method: side (J qdot + sigma_dot_env) <= vtol, written as side (J qdot)
 * <= vtol - side sigma_dot_env, this bound (vtol itself, bit for bit, when
 * sigma_dot_env is 0), so that the tests on the rows (enumerate.c's sorted
 * by shape) compare with a constant of the step. */
static inline sbik_real sbik_valid_limit(const sbik_solver_impl *s, int t)
{
    return s->params.vtol - (sbik_real)s->step_side[t] * sbik_env_rate(&s->task[t]);
}

/* The shape of one step's candidate tree: the tasks that take part (every
 * equality task and every active set-based task) in priority order, and
 * which of them are enumerated. */
typedef struct sbik_tree_s {
    int nlevels;
    int level_task[SBIK_MAX_TASKS];   /* task index of each level */
    int level_branch[SBIK_MAX_TASKS]; /* enumerated index b, or -1: always included */
    int branch_level[SBIK_MAX_TASKS]; /* (the bounded search decides up to every task) */
    int nactive;                      /* k */
    int active_task[SBIK_MAX_TASKS];  /* A = (j_1 .. j_k), task indices */
    int nenumerated;                  /* min(k, K); k when the bounded search decides */
    int searched;                     /* 1: the bounded search decides every active task */
} sbik_tree;

/* ---- tree.c: the candidate tree ---- */

/* The tree of this step from the tasks' values: the activation sides into
 * s->step_side (reference §3.2), then the levels and the active list. */
void sbik_tree_build(sbik_solver_impl *s, sbik_tree *tree);

/* The tree of the worst case: every set-based task active. */
void sbik_tree_worst(const sbik_solver_impl *s, sbik_tree *tree);

/* The tasks the candidate of mask includes (task bits): the enumerated
 * ones its bits name and every active one past K. */
uint32_t sbik_tree_chosen_tasks(const sbik_tree *tree, uint32_t mask);

/* The mask over tree's enumerated tasks of a choice of tasks (task bits):
 * an enumerated task is included iff included names it (selection
 * continuity's previous choice: a task that has just become active was
 * not in the previous stack). */
uint32_t sbik_tree_mask_of(const sbik_tree *tree, uint32_t included);

/* The candidate order, shared by both methods and by the work count. */

/* Index of the lowest set bit of x > 0 (bounded: x has at most 32 bits).
 * GCC and Clang have it as one or two instructions (rbit + clz on a
 * Cortex-M4); the loop is the portable form. Called once per candidate. */
static inline int sbik_lowest_bit(uint32_t x)
{
#if defined(__GNUC__) && UINT_MAX == 0xFFFFFFFFu
    return __builtin_ctz(x);
#else
    int h = 0;
    while (h < 31 && !((x >> h) & 1u)) h++;
    return h;
#endif
}

/* Candidate c > 0 after candidate c - 1, whose mask is *mask: c's bits
 * 0..h flipped (h its lowest set bit), which are the decisions of
 * enumerated tasks e-1-h .. e-1, the top h+1 bits of the mask. Updates
 * *mask and returns the level of the highest decision that changed, where
 * c's walk restarts. */
static inline int sbik_tree_next(const sbik_tree *tree, uint32_t c, uint32_t *mask)
{
    int e = tree->nenumerated, h = sbik_lowest_bit(c);
    *mask ^= (((uint32_t)2 << h) - 1) << (e - 1 - h);
    return tree->branch_level[e - 1 - h];
}

/* Whether level l of tree is included in the candidate of mask. */
static inline int sbik_tree_includes(const sbik_tree *tree, int l, uint32_t mask)
{
    int b = tree->level_branch[l];
    return b < 0 || ((mask >> b) & 1u);
}

/* The enumeration stage of a step (enumerate.c, reference §4, §5): what
 * it is given and what it returns. */
typedef struct sbik_outcome_s {
    /* in: the step's damping law (sbik_solver.h: tol and eps at least
     * SBIK_SINGULAR_MIN), and the previous period's choice mapped onto
     * the tree (selection continuity, reference §11) when keep_wanted */
    sbik_damping damping;
    int keep_wanted;
    uint32_t keep_mask;
    /* out: the best candidate by reference §5 (its rank, the tasks its
     * velocity violates, the velocity) and, when have_keep, the candidate
     * of keep_mask as the enumeration met it; the velocities in the
     * solver's step scratch (best_qdot, kept_qdot) */
    int have_best;
    sbik_candidate_rank best;
    uint32_t best_violated; /* task bits */
    const sbik_real *best_qdot;
    int have_keep;
    sbik_candidate_rank keep;
    uint32_t keep_violated;
    const sbik_real *keep_qdot;
    int candidates;
    int walked;   /* candidates whose velocity was computed, not shared */
    sbik_met met; /* the singular values met, with the tasks' own (solver.c) */
    int aborted;  /* the trace re-initialised the solver: stop */
    /* the bounded search stopped at its budget (method.c) */
    int budget_hit;
    /* The selection rule's test of selection continuity (reference §11.2):
     * whether the kept candidate is close enough to the best for c; NULL:
     * the paper's rule (motion.c). Set by the enumeration that ranked. */
    int (*keep_close)(const struct sbik_solver_impl_s *s, const struct sbik_outcome_s *out,
                      sbik_real c);
} sbik_outcome;

/* reference §5 steps 2-4 for one candidate of rank (mask, key, norm2) and
 * velocity qdot (n; with joint weights y = W^(1/2) qdot, whose norm2 is
 * the weighted one, and the trace a wrapper that maps y back): counted,
 * traced, kept when it beats the best so far
 * (sbik_rank_before: sbik_candidate_better) and when it is the previous
 * choice's (out->keep_mask). Inline: the walk calls it once per candidate.
 * When the trace re-initialised the solver (`stepping` cleared) out->aborted
 * is set and repair (a constant at each call, or NULL) mends the caller's
 * own tables. */
static SBIK_ALWAYS_INLINE void sbik_choose(sbik_solver_impl *s, int n, uint32_t mask, uint32_t key,
                                           uint32_t violated, const sbik_real *qdot,
                                           sbik_real norm2, sbik_outcome *out,
                                           void (*repair)(sbik_solver_impl *s))
{
    sbik_candidate_rank rank;
    rank.key = key;
    rank.norm2 = norm2;
    rank.mask = mask;
    out->candidates++;
    if (s->trace) {
        s->trace(s->trace_user, mask, n, qdot, sbik_sqrt(norm2), violated);
        if (!s->stepping) {
            out->aborted = 1;
            if (repair) repair(s);
        }
    }
    if (out->keep_wanted && mask == out->keep_mask) { /* the previous choice */
        out->have_keep = 1;
        out->keep = rank;
        out->keep_violated = violated;
        memcpy(s->kept_qdot, qdot, (size_t)n * sizeof *qdot);
        out->keep_qdot = s->kept_qdot;
    }
    if (out->have_best && !sbik_rank_before(&rank, &out->best)) return;
    out->have_best = 1;
    out->best = rank;
    out->best_violated = violated;
    memcpy(s->best_qdot, qdot, (size_t)n * sizeof *qdot);
    out->best_qdot = s->best_qdot;
}

/* ---- reference.c: the reference method's stage ---- */

/* Install it on s: every later step's candidates by reference §4's
 * definition, under the paper's rules (sbik_solver_enable_method). */
void sbik_reference_install(sbik_solver_impl *s);

/* ---- enumerate.c: the shared-prefix walk ---- */

/* Every candidate of tree by the shared-prefix method, the choice in out. */
void sbik_enumerate(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out);

/* Counts of the shared-prefix enumeration of tree without computing it:
 * every fold of an included level with a level after it, per prefix of
 * decisions (the folds a step skips, under a rank-0 projector or above
 * levels that do not move, are not subtracted: the count is never below
 * what a step does). */
void sbik_enumeration_work(const sbik_solver_impl *s, const sbik_tree *tree, long *candidates,
                           long *projector_svds, long *projector_rows);

/* ---- shape.c: the command from the chosen velocity (reference §6, §11) ---- */

/* What bound the step-safety scale: a limiter of sbik_report and its joint
 * or task (-1 for none). */
typedef struct sbik_limit_s {
    sbik_limiter kind;
    int index;
} sbik_limit;

/* What set the scale: the limiter kind of its joint or task index. */
static inline void sbik_limit_by(sbik_limit *limit, sbik_limiter kind, int index)
{
    limit->kind = kind;
    limit->index = index;
}

/* What the shape stage made of the choice. */
typedef struct sbik_shaped_s {
    sbik_real alpha;           /* reference §6's scale applied (1 with safety off) */
    sbik_limit alpha_limit;    /* what set alpha (before the motion rules) */
    sbik_limit limit;          /* what limited the command last */
    sbik_motion_report motion; /* what the motion rules did */
    uint32_t violated;         /* active tasks the command does not keep valid (task bits) */
    uint32_t lost;             /* protected tasks whose bound the command is predicted to
                                * cross (sbik_report.lost) */
} sbik_shaped;

/* The stage's one entry: continuity (the motion stage's select), reference
 * §6's scale alpha of the chosen velocity when safety is on, then the
 * motion stage's limits, into qdot (n); what it did into shaped. */
void sbik_shape(const sbik_solver_impl *s, const sbik_tree *tree, sbik_real dt, sbik_outcome *out,
                sbik_real *qdot, sbik_shaped *shaped);

/* ---- period.c: the previous period ---- */

/* A successful step's sides, command and choice become the previous period. */
void sbik_period_commit(sbik_solver_impl *s, const sbik_real *qdot, uint32_t included);

#endif /* SBIK_SOLVER_INTERNAL_H */
