/*
 * solver.c - the solver object: its settings, init and configuration,
 * what it is (sbik_solver_info), and the orchestration of one step
 * (reference §0, §3, §7): admit, the tree (tree.c), references, per-task
 * pseudoinverses, then the enumeration (enumerate.c), the shape stage
 * (shape.c: step safety, the motion stage), the blocked stage when
 * enabled (blocked.c) and the report. The tasks and their data are
 * task.c's, the previous period (sbik_solver_state) period.c's, each
 * optional stage's enable call its own file's.
 */
#include <string.h>
#include "solver_internal.h"
#include "svd_internal.h"
#include "check.h"
#include "real_math.h"
#include "vec.h"

/* ---- settings ---- */

void sbik_settings_default(sbik_settings *settings)
{
    if (!settings) return;
    settings->eps = SBIK_R(1e-2);
    settings->lambda_max = SBIK_R(5e-2);
    settings->tol = SBIK_DEFAULT_TOL;
    settings->vtol = SBIK_DEFAULT_TOL;
    settings->safety = 1;
    settings->qdmax = NULL;
    settings->joint_weight = NULL;
}

/* settings for n joints by reference §7's rule: SBIK_OK, or the refusal
 * and its reason. */
static sbik_refusal check_settings(const sbik_settings *set, int n)
{
    static const sbik_why3 eps = SBIK_WHY3("eps", ">= 0");
    static const sbik_why3 lambda_max = SBIK_WHY3("lambda_max", ">= 0");
    static const sbik_why3 tol = SBIK_WHY3("tol", ">= 0");
    static const sbik_why3 vtol = SBIK_WHY3("vtol", ">= 0");
    static const sbik_why3 qdmax = {"a speed limit (qdmax) is NaN or -INFINITY",
                                    "a speed limit (qdmax) must be > 0",
                                    "a finite speed limit (qdmax) is above SBIK_INPUT_MAX"};
    /* w^(-1/2) scales a Jacobian's column: within [1/X, X] the scaled
     * entries stay below X^(3/2) and the command within X^(1/2) of the
     * unweighted bound (reference §7.1); a denormal weight would not */
    static const sbik_why3 weight = {
        "a joint weight is NaN or infinite", "a joint weight must be > 0",
        "a joint weight is outside [1/SBIK_INPUT_MAX, SBIK_INPUT_MAX]"};
    const char *why = NULL;
    sbik_status st = sbik_check_value(set->eps, SBIK_DOMAIN_NONNEG, &eps, &why);
    if (st == SBIK_OK)
        st = sbik_check_value(set->lambda_max, SBIK_DOMAIN_NONNEG, &lambda_max, &why);
    if (st == SBIK_OK) st = sbik_check_value(set->tol, SBIK_DOMAIN_NONNEG, &tol, &why);
    if (st == SBIK_OK) st = sbik_check_value(set->vtol, SBIK_DOMAIN_NONNEG, &vtol, &why);
    if (st == SBIK_OK && !(set->tol <= set->eps))
        st = sbik_refuse(SBIK_ERR_BOUNDS, "tol must be <= eps", &why);
    if (st == SBIK_OK) st = sbik_check_switch(set->safety, "safety must be 0 or 1", &why);
    if (st == SBIK_OK && (set->qdmax || set->joint_weight) && (n < 1 || n > SBIK_MAX_JOINTS))
        return sbik_refusal_of(SBIK_ERR_SIZE, "n must be 1..SBIK_MAX_JOINTS");
    if (st == SBIK_OK && set->qdmax)
        st = sbik_check_values(n, set->qdmax, SBIK_DOMAIN_LIMIT, &qdmax, &why);
    for (int i = 0; st == SBIK_OK && set->joint_weight && i < n; i++) {
        sbik_real w = set->joint_weight[i];
        st = sbik_check_value(w, SBIK_DOMAIN_POSITIVE, &weight, &why);
        if (st == SBIK_OK && w < 1 / SBIK_INPUT_MAX)
            st = sbik_refuse(SBIK_ERR_RANGE, weight.range, &why);
    }
    return sbik_refusal_of(st, why);
}

const char *sbik_settings_why(const sbik_settings *settings, int n)
{
    return settings ? check_settings(settings, n).why : "no settings given";
}

/* The settings a call was given, or the defaults (into *defaults) for NULL. */
static const sbik_settings *given_or_default(const sbik_settings *given, sbik_settings *defaults)
{
    if (given) return given;
    sbik_settings_default(defaults);
    return defaults;
}

/* With joint weights a step's candidates are y = W^(1/2) qdot: the trace
 * the caller set is called through this wrapper, which maps each back to
 * qdot (so the walk's call stays as it was: without weights nothing is
 * added per candidate). */
static void weighted_trace(void *user, uint32_t mask, int n, const sbik_real *y, sbik_real norm,
                           uint32_t violated)
{
    sbik_solver_impl *s = user;
    for (int i = 0; i < n; i++) s->trace_qdot[i] = s->joint_scale[i] * y[i];
    s->user_trace(s->user_trace_user, mask, n, s->trace_qdot, norm, violated);
}

/* The trace a step calls: the caller's, or with weights the wrapper. */
static void install_trace(sbik_solver_impl *s)
{
    int wrap = s->has_weights && s->user_trace;
    s->trace = wrap ? weighted_trace : s->user_trace;
    s->trace_user = wrap ? (void *)s : s->user_trace_user;
}

/* Validated settings into the solver. */
static void apply_settings(sbik_solver_impl *s, const sbik_settings *set)
{
    s->params.eps = set->eps;
    s->params.lambda_max = set->lambda_max;
    s->params.tol = set->tol;
    s->params.vtol = set->vtol;
    s->safety = set->safety;
    s->has_speed_limits = set->qdmax != NULL;
    for (int i = 0; set->qdmax && i < s->n; i++) s->qdmax[i] = set->qdmax[i];
    s->has_weights = set->joint_weight != NULL;
    for (int i = 0; i < s->n; i++)
        s->joint_scale[i] = set->joint_weight ? 1 / sbik_sqrt(set->joint_weight[i]) : 1;
    install_trace(s);
}

/* The public size bounds the private layout, and the storage holds it. */
SBIK_STATIC_ASSERT(solver_size_bounds_layout, sizeof(sbik_solver_impl) <= SBIK_SOLVER_SIZE);
SBIK_STATIC_ASSERT(solver_storage_fits, sizeof(sbik_solver_impl) <= sizeof(sbik_solver));

/* The damping a step uses: tol and eps raised to SBIK_SINGULAR_MIN, below
 * which a singular value counts as zero (sbik_solver.h: what keeps every
 * step finite, and the closed forms' squares normal). */
static sbik_damping step_damping(const sbik_solver_impl *s)
{
    sbik_damping d = {s->params.eps, s->params.lambda_max, s->params.tol};
    /* the lexicographic composition damps by its own law (reference §4.1) */
    if (s->rules.composition == SBIK_COMPOSE_LEXICOGRAPHIC) {
        d.eps = s->rules.eps;
        d.lambda_max = s->rules.lambda_max;
        if (d.tol > d.eps) d.tol = d.eps;
    }
    return sbik_damping_at_least(&d, SBIK_SINGULAR_MIN);
}

/* SBIK_SOLVER_SIZE (sbik_solver.h) counts SBIK_MAX_STACK_ROWS fold entries
 * and SBIK_MAX_TASK_ROWS + 6 cached vectors a buffer. */
SBIK_STATIC_ASSERT(fold_entries_counted, SBIK_FOLD_ENTRIES <= SBIK_MAX_STACK_ROWS);
SBIK_STATIC_ASSERT(cache_counted, SBIK_CACHE_VECTORS <= SBIK_MAX_TASK_ROWS + 6);

/* ---- the object ---- */

/* Init never reads the storage (it may be uninitialised); it starts afresh
 * for a matching caller (which ends a step that called it: `stepping` is
 * cleared), and marks the storage refused for another. */
sbik_status sbik_solver_init_abi(sbik_solver *handle, int n, const sbik_settings *settings,
                                 sbik_abi abi)
{
    sbik_solver_impl *solver = sbik_solver_impl_of(handle);
    sbik_settings defaults;
    const sbik_settings *set = given_or_default(settings, &defaults);
    if (!solver) return SBIK_ERR_NULL;
    if (sbik_abi_check(&abi, sizeof(sbik_solver)) != SBIK_OK) {
        sbik_abi_mark_refused(handle, &abi);
        return SBIK_ERR_CONFIG;
    }
    if (n < 1 || n > SBIK_MAX_JOINTS) return SBIK_ERR_SIZE;
    sbik_status st = check_settings(set, n).status;
    if (st != SBIK_OK) return st;
    memset(solver, 0, sizeof *solver);
    solver->abi_state = SBIK_ABI_STATE_READY;
    solver->n = n;
    apply_settings(solver, set);
    return SBIK_OK;
}

sbik_status sbik_solver_configure(sbik_solver *handle, const sbik_settings *settings)
{
    sbik_solver_impl *solver = sbik_solver_impl_of(handle);
    sbik_settings defaults;
    const sbik_settings *set = given_or_default(settings, &defaults);
    sbik_status st = sbik_solver_enter(solver);
    if (st == SBIK_OK) st = check_settings(set, solver->n).status;
    if (st == SBIK_OK) apply_settings(solver, set);
    return st;
}

sbik_status sbik_solver_status(const sbik_solver *handle)
{
    return sbik_solver_read(sbik_solver_impl_of_const(handle));
}

sbik_status sbik_solver_set_trace(sbik_solver *handle, sbik_trace_fn fn, void *user)
{
    sbik_solver_impl *solver = sbik_solver_impl_of(handle);
    sbik_status st = sbik_solver_enter(solver);
    if (st != SBIK_OK) return st;
    solver->user_trace = fn;
    solver->user_trace_user = user;
    install_trace(solver);
    return SBIK_OK;
}

/* ---- the step ---- */

/* sigma_dot_ref of a task that takes part (reference §3.1, §3.2). */
static void reference_velocity(sbik_solver_impl *s, int t)
{
    const sbik_task_record *task = &s->task[t];
    sbik_real *ref = s->sigma_ref[t];
    if (task->kind == SBIK_KIND_EQUALITY) {
        for (int i = 0; i < task->rows; i++) ref[i] = task->ff[i] + task->gain * task->error[i];
        return;
    }
    /* Push back to the threshold when past it, freeze inside the band;
     * the arm's share is that less what the environment does toward the
     * bound by itself (J qdot = sigma_dot_ref - sigma_dot_env: a held task
     * stays put as its obstacle closes). An environment moving away is
     * not followed: it carries sigma into the set, which is valid, and
     * the task lets go when sigma leaves its band. A task held (the
     * lexicographic composition's default, reference §3.2) takes no push
     * back, the environment's share alone. */
    int hold = task->inclusion == SBIK_INCLUSION_HOLD ||
               (task->inclusion == SBIK_INCLUSION_DEFAULT &&
                s->rules.composition == SBIK_COMPOSE_LEXICOGRAPHIC);
    sbik_real past =
        s->step_side[t] > 0 ? task->set.amax - task->sigma : task->set.amin - task->sigma;
    sbik_real env = sbik_env_rate(task);
    if (s->step_side[t] > 0) {
        sbik_real push = hold ? 0 : task->gain * (past < 0 ? past : 0);
        ref[0] = push - (env > 0 ? env : 0);
    } else {
        sbik_real push = hold ? 0 : task->gain * (past > 0 ? past : 0);
        ref[0] = push - (env < 0 ? env : 0);
    }
}

/* y_t = J_t^+ sigma_ref,t (reference §2), once per step: a multi-row task's
 * from the warm-start stage when it is enabled (warm.c). */
static void task_velocity(sbik_solver_impl *s, int t, sbik_outcome *out)
{
    const sbik_task_record *task = &s->task[t];
    if (s->warm_velocity && task->rows > 1) {
        s->warm_velocity(s, t, out);
        return;
    }
    sbik_pinv_times(task->rows, s->n, task->J, &out->damping, s->sigma_ref[t], s->y[t], &s->svd,
                    &out->met);
}

/* The report of a step that chose nothing: zero, its indices "none". */
static void empty_report(sbik_report *report)
{
    memset(report, 0, sizeof *report);
    report->limit_index = -1;
    report->blocked.task = -1;
    report->blocked.by = -1;
}

static void fail_step(sbik_solver_impl *s, sbik_real *qdot, sbik_report *report)
{
    for (int i = 0; i < s->n; i++) qdot[i] = 0;
    if (report) empty_report(report);
}

static void clear_fed(sbik_solver_impl *s)
{
    for (int t = 0; t < s->ntasks; t++) s->task[t].fed = 0;
}

/* First error among the inputs of a step, or SBIK_OK. */
static sbik_status validate_step(const sbik_solver_impl *s, sbik_real dt)
{
    sbik_status st = sbik_check_dt(dt);
    if (st != SBIK_OK) return st;
    for (int t = 0; t < s->ntasks; t++) {
        if (s->task[t].enabled && !s->task[t].fed) return SBIK_ERR_MISSING_DATA;
    }
    for (int t = 0; t < s->ntasks; t++) {
        if (s->task[t].enabled && s->task[t].nonfinite) return (sbik_status)s->task[t].nonfinite;
    }
    return SBIK_OK;
}

/* A step refused before it could start: zero what has a known length and
 * layout (nothing for SBIK_ERR_CONFIG or a caller whose sbik_report is not
 * the library's; qdot only where the solver gives n). */
static sbik_status refuse_call(const sbik_solver_impl *s, sbik_real *qdot, sbik_report *report,
                               int report_ok, sbik_status st)
{
    if (st == SBIK_ERR_CONFIG) return st;
    if (report && report_ok) empty_report(report);
    if (qdot && sbik_solver_read(s) == SBIK_OK) {
        for (int i = 0; i < s->n; i++) qdot[i] = 0;
    }
    return st;
}

/*
 * Joint weights (reference §2): the change of variables qdot = W^(-1/2) y.
 * Once the step is admitted every enabled task's J becomes J W^(-1/2)
 * (column i times w_i^(-1/2)), so that the tree, the task velocities and
 * either method's enumeration solve for y as they are: a candidate's |y|
 * is its weighted norm, and J W^(-1/2) y = J qdot makes its validity the
 * same test. The data is the step's own (every task is fed again before
 * the next), so it is scaled in place, and back (back = 1, to rounding)
 * before the shape stage (unweigh_choice).
 */
static void weigh_jacobians(sbik_solver_impl *s, int back)
{
    int n = s->n;
    for (int t = 0; t < s->ntasks; t++) {
        sbik_task_record *task = &s->task[t];
        if (!task->enabled) continue;
        for (sbik_real *row = task->J; row < task->J + task->rows * n; row += n) {
            for (int i = 0; i < n; i++)
                row[i] = back ? row[i] / s->joint_scale[i] : row[i] * s->joint_scale[i];
        }
    }
}

/* The choice and the kept candidate back to qdot = W^(-1/2) y, and every J
 * back to the fed one, so that the shape stage (step safety, speed limits,
 * the motion rules) acts on qdot as without weights. */
static void unweigh_choice(sbik_solver_impl *s)
{
    for (int i = 0; i < s->n; i++) {
        s->best_qdot[i] *= s->joint_scale[i];
        s->kept_qdot[i] *= s->joint_scale[i];
    }
    weigh_jacobians(s, 1);
}

/* The guards of a step's call: NULL, the solver's state, the caller's
 * configuration (a caller whose sbik_report or limits differ is refused,
 * and so is the solver from then on; nothing is written), then the step's
 * inputs; with joint weights, the Jacobians into weighted coordinates.
 * SBIK_OK when the step may run. */
static sbik_status admit_step(sbik_solver_impl *s, sbik_real dt, sbik_real *qdot,
                              sbik_report *report, const sbik_abi *abi)
{
    int abi_ok = sbik_abi_check(abi, sizeof(sbik_report)) == SBIK_OK;
    if (!s || !qdot) return refuse_call(s, qdot, report, abi_ok, SBIK_ERR_NULL);
    sbik_status guard = sbik_solver_enter(s);
    if (guard == SBIK_OK && !abi_ok) {
        s->abi_state = SBIK_ABI_STATE_REFUSED;
        guard = SBIK_ERR_CONFIG;
    }
    if (guard != SBIK_OK) return refuse_call(s, qdot, report, abi_ok, guard);
    sbik_status st = validate_step(s, dt);
    if (st != SBIK_OK) {
        fail_step(s, qdot, report);
        clear_fed(s);
    } else if (s->has_weights) {
        weigh_jacobians(s, 0);
    }
    return st;
}

/* Enabled set-based tasks whose value is outside their set (task bits): a
 * bound moved past it, or a task enabled there (reference §3.3). */
static uint32_t outside_set(const sbik_solver_impl *s)
{
    uint32_t bits = 0;
    for (int t = 0; t < s->ntasks; t++) {
        const sbik_task_record *task = &s->task[t];
        if (task->kind != SBIK_KIND_SET || !task->enabled) continue;
        if (!(task->sigma >= task->set.min && task->sigma <= task->set.max))
            bits |= (uint32_t)1 << t;
    }
    return bits;
}

/* reference §3-§5: the tree, every task's own velocity, the candidates and
 * the choice (the best, and the previous period's for continuity: wanted
 * while the motion stage keeps a continuity and there is a previous
 * choice), into out. The previous choice is mapped with every task outside
 * its set included: a task that has just become active maps to excluded,
 * and kept so, a valid candidate that does not move it would hold it
 * outside its set for as long as the tasks below it move (reference §3.3). */
static void choose_candidate(sbik_solver_impl *s, sbik_tree *tree, sbik_outcome *out)
{
    const sbik_motion *m = &s->motion;
    sbik_tree_build(s, tree);
    memset(out, 0, sizeof *out);
    out->damping = step_damping(s);
    out->met.min_singular = SBIK_REAL_MAX;
    out->keep_wanted = s->motion_stage && m->continuity > 0 && m->state.has_choice;
    if (out->keep_wanted)
        out->keep_mask = sbik_tree_mask_of(tree, m->state.included | outside_set(s));
    /* (the lexicographic composition takes no task velocity J_t^+ sigma_ref) */
    int own_velocities = s->rules.composition == SBIK_COMPOSE_NSB;
    for (int l = 0; l < tree->nlevels; l++) {
        int t = tree->level_task[l];
        reference_velocity(s, t);
        if (own_velocities) task_velocity(s, t, out);
    }
    if (s->enumerate) {
        s->enumerate(s, tree, out); /* the method stage (method.c, reference.c) */
    } else {
        sbik_enumerate(s, tree, out);
    }
}

/* What a successful step reports. */
static void write_report(const sbik_solver_impl *s, const sbik_tree *tree, const sbik_outcome *out,
                         uint32_t included, const sbik_shaped *shaped,
                         const sbik_blocked_report *blocked, sbik_report *report)
{
    const sbik_limit *limit = &shaped->limit;
    const sbik_motion_report *motion = &shaped->motion;
    memset(report, 0, sizeof *report);
    for (int i = 0; i < tree->nactive; i++) report->active |= (uint32_t)1 << tree->active_task[i];
    report->included = included;
    for (int t = 0; t < s->ntasks; t++) report->side[t] = s->step_side[t];
    report->violated = shaped->violated;
    report->mask = out->best.mask;
    report->enumerated = tree->nenumerated;
    report->candidates = out->candidates;
    report->walked = out->walked;
    report->saturated = tree->nactive > tree->nenumerated;
    report->alpha = shaped->alpha;
    report->limiter = limit->kind;
    report->limit_index = limit->index;
    report->singular_met = out->met.min_singular < SBIK_REAL_MAX;
    report->min_singular = report->singular_met ? out->met.min_singular : 0;
    report->damped = out->met.damped;
    report->searched = tree->searched;
    report->budget_hit = out->budget_hit;
    /* field by field: a struct copy would bring the padding of the step's
     * automatic motion report, and a report must compare equal to another
     * of the same step byte for byte */
    report->motion.acted = motion->acted;
    report->motion.accel_scale = motion->accel_scale;
    report->motion.jerk_scale = motion->jerk_scale;
    report->lost = shaped->lost;
    report->blocked.stalled = blocked->stalled;
    report->blocked.task = blocked->task;
    report->blocked.share = blocked->share;
    report->blocked.by = blocked->by;
    report->blocked.limiter = blocked->limiter;
}

sbik_status sbik_solver_step_abi(sbik_solver *handle, sbik_real dt, sbik_real *qdot,
                                 sbik_report *report, sbik_abi abi)
{
    sbik_solver_impl *s = sbik_solver_impl_of(handle);
    sbik_status st = admit_step(s, dt, qdot, report, &abi);
    if (st != SBIK_OK) return st;

    int n = s->n; /* the caller's length of qdot, whatever the trace does */
    s->stepping = 1;
    sbik_tree tree;
    sbik_outcome out;
    choose_candidate(s, &tree, &out);
    if (out.aborted) {
        /* The trace re-initialised the solver: it is not this step's any more. */
        for (int i = 0; i < n; i++) qdot[i] = 0;
        if (report) empty_report(report);
        return SBIK_ERR_STATE;
    }
    s->stepping = 0;
    if (s->has_weights) unweigh_choice(s);

    sbik_shaped shaped;
    sbik_shape(s, &tree, dt, &out, qdot, &shaped);
    if (!sbik_all_finite(n, qdot)) {
        /* The backstop: inside the input range this cannot happen. */
        fail_step(s, qdot, report);
        clear_fed(s);
        return SBIK_ERR_RANGE;
    }
    uint32_t included = sbik_tree_chosen_tasks(&tree, out.best.mask);
    sbik_blocked_report blocked = {0, -1, 0, -1, SBIK_LIMIT_NONE};
    if (s->blocked_report) s->blocked_report(s, &tree, &out, &shaped, dt, &blocked);

    /* The step succeeded: keep its sides for the hysteresis of the next,
     * its command and choice for the motion rules. */
    sbik_period_commit(s, qdot, included);
    clear_fed(s);
    if (report) write_report(s, &tree, &out, included, &shaped, &blocked, report);
    if (shaped.lost) return SBIK_WARN_BOUND_LOST; /* the more urgent of the warnings */
    return out.met.not_converged ? SBIK_WARN_NOT_CONVERGED : SBIK_OK;
}

/* Worst-case work of one step of this configuration: every task enabled
 * and every set-based one active. */
static void work_bound(const sbik_solver_impl *solver, sbik_work_bound *bound)
{
    if (solver->work) { /* the method stage's own (method.c) */
        solver->work(solver, bound);
        return;
    }
    sbik_tree tree;
    sbik_tree_worst(solver, &tree);
    long svds = 0, rows = 0, candidates = 0;
    sbik_enumeration_work(solver, &tree, &candidates, &svds, &rows);
    bound->candidates = candidates;
    bound->pinvs = (long)tree.nlevels + svds;
    bound->projector_rows = rows;
    bound->pinv_rows = rows;
    bound->svd_pairs = 0;
    /* Level l's own pseudoinverse once; its fold (when a level follows)
     * once per decision of the enumerated levels above it, 2^above times
     * (sbik_enumeration_work). */
    long above = 1;
    for (int l = 0; l < tree.nlevels; l++) {
        int r = solver->task[tree.level_task[l]].rows;
        int cols = r < solver->n ? r : solver->n;
        long pairs = (long)cols * (cols - 1) / 2;
        bound->pinv_rows += r;
        bound->svd_pairs += (l + 1 < tree.nlevels ? 1 + above : 1) * pairs;
        if (tree.level_branch[l] >= 0) above *= 2;
    }
}

sbik_status sbik_solver_get_info(const sbik_solver *handle, sbik_solver_info *info)
{
    const sbik_solver_impl *solver = sbik_solver_impl_of_const(handle);
    sbik_status st = sbik_solver_read(solver);
    if (st != SBIK_OK) return st;
    if (!info) return SBIK_ERR_NULL;
    memset(info, 0, sizeof *info); /* every byte, padding included */
    info->joints = solver->n;
    info->tasks = solver->ntasks;
    work_bound(solver, &info->work);
    return SBIK_OK;
}
