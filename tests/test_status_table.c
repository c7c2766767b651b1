/*
 * test_status_table.c - reference §7.3, the table of every public
 * function's refusals and their codes (issue 18 item 3), tested from the
 * table itself: the test reads docs/reference.md (the tests run from the
 * top folder), finds each row here by its function and refusal, makes the
 * call with that one fault, and checks the code the table gives and, where
 * the table says the call leaves nothing, that every byte of the object it
 * was made on is as before. A row of the table without its case here, or
 * a case without its row, fails the test, so the table and the library
 * cannot drift apart. (The same rule for every code: NaN, or an infinity
 * where the domain excludes it, SBIK_ERR_NONFINITE; finite but outside
 * the domain SBIK_ERR_PARAM; a pair out of order SBIK_ERR_BOUNDS; above
 * SBIK_INPUT_MAX or beyond a conversion SBIK_ERR_RANGE; dt <= 0
 * SBIK_ERR_DT.)
 *
 * `build/tests/test_status_table --print` writes the rows as the table's
 * markdown, in this file's order.
 */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "support/sbik_test.h"
#include "../port/virtual/sbik_port_virtual.h"


/* ---- the objects, fresh for every case ---- */

#define N 3
#define BIG (4 * SBIK_INPUT_MAX)

static sbik_solver solver;
static sbik_chain chain;
static sbik_controller ctl;
static sbik_rate rate;
static sbik_svd_work work;

static const sbik_real q0[N] = {SBIK_R(0.1), SBIK_R(-0.2), SBIK_R(0.3)};
static const sbik_real Jeq[N] = {1, 0, 1}, Jset[N] = {0, 1, 1};
static const sbik_real good_err = SBIK_R(0.2), good_sigma = SBIK_R(0.8);

/* The object a case refuses a call on, and its bytes before the call. */
static const void *watched;
static size_t watched_size;
static unsigned char watched_before[sizeof(sbik_solver)];

static void watch(const void *object, size_t size)
{
    watched = object;
    watched_size = size;
    memcpy(watched_before, object, size);
}

/* The solver of every case: 3 joints, task 0 equality (1 row), task 1
 * set-based, tasks 2..4 the joint limits. */
static void fresh_solver(void)
{
    const sbik_real qmin[N] = {-2, -2, -2}, qmax[N] = {2, 2, 2};
    const sbik_task_spec eq = {.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1};
    const sbik_task_spec set = test_set_spec(-1, 1, SBIK_R(-0.5), SBIK_R(0.5), 1, 0);
    memset(&solver, 0, sizeof solver);
    assert_int_equal(sbik_solver_init(&solver, N, NULL), SBIK_OK);
    assert_int_equal(sbik_solver_add_task(&solver, &eq, NULL), SBIK_OK);
    assert_int_equal(sbik_solver_add_task(&solver, &set, NULL), SBIK_OK);
    assert_int_equal(sbik_solver_add_joint_limits(&solver, qmin, qmax, SBIK_R(0.1), 1, 0, NULL),
                     SBIK_OK);
}

static sbik_status feed_all(void *user, sbik_solver *s, const sbik_real *q,
                            const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    sbik_status st = sbik_solver_feed(s, 0, Jeq, &good_err, NULL);
    if (st == SBIK_OK) st = sbik_solver_feed(s, 1, Jset, &good_sigma, NULL);
    if (st == SBIK_OK) st = sbik_solver_feed_joint_limits(s, 2, q);
    return st;
}

static void actuate_nothing(void *user, int n, const sbik_real *q_des, const sbik_real *qdot)
{
    (void)user;
    (void)n;
    (void)q_des;
    (void)qdot;
}

static int cycle_nothing(void *user, const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    return 0;
}

static sbik_chain_desc chain_desc;
static sbik_joint_spec chain_joint[N];

static void good_desc(void)
{
    memset(&chain_desc, 0, sizeof chain_desc);
    for (int i = 0; i < N; i++) {
        sbik_joint_spec_default(&chain_joint[i]);
        chain_joint[i].a = SBIK_R(0.5);
        chain_joint[i].qmin = -2;
        chain_joint[i].qmax = 2;
    }
    chain_desc.n = N;
    chain_desc.joint = chain_joint;
}

static void fresh_chain(void)
{
    good_desc();
    memset(&chain, 0, sizeof chain);
    assert_int_equal(sbik_chain_init(&chain, &chain_desc), SBIK_OK);
    assert_int_equal(sbik_chain_update(&chain, q0), SBIK_OK);
}

static void fresh_controller(void)
{
    fresh_solver();
    memset(&ctl, 0, sizeof ctl);
    assert_int_equal(
        sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.001), feed_all, actuate_nothing, NULL),
        SBIK_OK);
}

static const sbik_rate_config good_cfg = {1000000u, SBIK_OVERRUN_SKIP, 0};

static void fresh_rate(void)
{
    memset(&rate, 0, sizeof rate);
    assert_int_equal(sbik_rate_init(&rate, &good_cfg), SBIK_OK);
}

/* ---- the cases: each makes one call with the row's one fault; arg and
 * x (the row's) say which field and value where a case serves several
 * rows ---- */

typedef sbik_status (*case_fn)(int arg, double x);

/* Settings with field arg (0 eps, 1 lambda_max, 2 tol, 3 vtol, 4 safety,
 * 5 a speed limit, 6 a joint weight) set to x; qdmax holds both arrays. */
static sbik_settings settings_with(int arg, double x, sbik_real *qdmax)
{
    sbik_settings set;
    sbik_settings_default(&set);
    for (int i = 0; i < 2 * N; i++) qdmax[i] = 1;
    switch (arg) {
    case 6:
        qdmax[N + 1] = (sbik_real)x;
        set.joint_weight = qdmax + N;
        break;
    case 0: set.eps = (sbik_real)x; break;
    case 1: set.lambda_max = (sbik_real)x; break;
    case 2: set.tol = (sbik_real)x; break;
    case 3: set.vtol = (sbik_real)x; break;
    case 4: set.safety = (int)x; break;
    default:
        qdmax[1] = (sbik_real)x;
        set.qdmax = qdmax;
        break;
    }
    return set;
}

static sbik_status init_settings(int arg, double x)
{
    sbik_real qdmax[2 * N];
    sbik_settings set = settings_with(arg, x, qdmax);
    fresh_solver();
    watch(&solver, sizeof solver); /* a refused init writes nothing of a matching caller's */
    return sbik_solver_init(&solver, N, &set);
}

static sbik_status configure_settings(int arg, double x)
{
    sbik_real qdmax[2 * N];
    sbik_settings set = settings_with(arg, x, qdmax);
    fresh_solver();
    watch(&solver, sizeof solver);
    return sbik_solver_configure(&solver, &set);
}

static sbik_status init_case(int arg, double x)
{
    (void)x;
    fresh_solver();
    watch(&solver, sizeof solver);
    if (arg == 0) return sbik_solver_init(NULL, N, NULL);
    if (arg == 1) return sbik_solver_init(&solver, 0, NULL);
    if (arg == 2) return sbik_solver_init(&solver, SBIK_MAX_JOINTS + 1, NULL);
    sbik_abi other = SBIK_ABI_OF(sbik_solver);
    other.max_joints += 1;
    watched = NULL; /* (the refusal mark is written) */
    return sbik_solver_init_abi(&solver, N, NULL, other);
}

/* Any call on a solver that is NULL (arg 0), never initialised (1) or
 * refused by the guard (2): the one precondition. */
static sbik_status precondition(int arg, double x)
{
    (void)x;
    fresh_solver();
    if (arg == 1) memset(&solver, 0, sizeof solver);
    if (arg == 2) {
        sbik_abi other = SBIK_ABI_OF(sbik_solver);
        other.max_tasks += 1;
        (void)sbik_solver_init_abi(&solver, N, NULL, other);
    }
    watch(&solver, sizeof solver);
    return sbik_solver_configure(arg == 0 ? NULL : &solver, NULL);
}

/* A task spec: arg 0..8 changes kind, rows, gain, min, max, amin, amax,
 * hyst, inclusion of a valid set-based spec to x; 10..12 kind, rows, gain
 * of an equality one. */
static sbik_task_spec spec_with(int arg, double x)
{
    sbik_task_spec sp = test_set_spec(-1, 1, SBIK_R(-0.5), SBIK_R(0.5), 1, 0);
    if (arg >= 10) {
        sp.kind = SBIK_TASK_EQUALITY;
        arg -= 10;
    }
    sbik_real v = (sbik_real)x;
    switch (arg) {
    case 0: sp.kind = (sbik_task_kind)(int)x; break;
    case 1: sp.rows = (int)x; break;
    case 2: sp.gain = v; break;
    case 3: sp.min = v; break;
    case 4: sp.max = v; break;
    case 5: sp.amin = v; break;
    case 6: sp.amax = v; break;
    case 7: sp.hyst = v; break;
    default: sp.inclusion = (sbik_inclusion)(int)x; break;
    }
    return sp;
}

static sbik_status add_task_spec(int arg, double x)
{
    sbik_task_spec sp = spec_with(arg, x);
    fresh_solver();
    watch(&solver, sizeof solver);
    return sbik_solver_add_task(&solver, &sp, NULL);
}

static sbik_status set_task_spec(int arg, double x)
{
    sbik_task_spec sp = spec_with(arg, x);
    fresh_solver();
    watch(&solver, sizeof solver);
    return sbik_solver_set_task(&solver, 1, &sp);
}

static sbik_status add_task_case(int arg, double x)
{
    (void)x;
    const sbik_task_spec eq = {.kind = SBIK_TASK_EQUALITY, .rows = SBIK_MAX_TASK_ROWS, .gain = 1};
    fresh_solver();
    if (arg == 0) {
        watch(&solver, sizeof solver);
        return sbik_solver_add_task(&solver, NULL, NULL);
    }
    sbik_status st = SBIK_OK;
    if (arg == 1) { /* the task cap */
        while (st == SBIK_OK && test_tasks(&solver) < SBIK_MAX_TASKS) {
            const sbik_task_spec one = {.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1};
            st = sbik_solver_add_task(&solver, &one, NULL);
        }
        watch(&solver, sizeof solver);
        return sbik_solver_add_task(&solver, &eq, NULL);
    }
    (void)st;
    return SBIK_ERR_STATE; /* (no other row) */
}

static sbik_status add_joint_limits_case(int arg, double x)
{
    sbik_real qmin[N] = {-1, -1, -1}, qmax[N] = {1, 1, 1}, margin = SBIK_R(0.1);
    fresh_solver();
    watch(&solver, sizeof solver);
    switch (arg) {
    case 0: return sbik_solver_add_joint_limits(&solver, NULL, qmax, margin, 1, 0, NULL);
    case 1: margin = (sbik_real)x; break;
    case 2: qmin[1] = (sbik_real)x; break;
    case 3: qmax[1] = (sbik_real)x; break;
    default: { /* the task cap */
        sbik_status st = SBIK_OK;
        while (st == SBIK_OK) st = sbik_solver_add_joint_limits(&solver, qmin, qmax, 0, 1, 0, NULL);
        watch(&solver, sizeof solver);
        return sbik_solver_add_joint_limits(&solver, qmin, qmax, 0, 1, 0, NULL);
    }
    }
    return sbik_solver_add_joint_limits(&solver, qmin, qmax, margin, 1, 0, NULL);
}

static sbik_status set_task_case(int arg, double x)
{
    sbik_task_spec eq = {.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1};
    fresh_solver();
    watch(&solver, sizeof solver);
    if (arg == 0) return sbik_solver_set_task(&solver, (int)x, &eq);
    if (arg == 1) return sbik_solver_set_task(&solver, 0, NULL);
    if (arg == 2) return sbik_solver_set_task(&solver, 1, &eq); /* a set-based task */
    eq.rows = 2;
    return sbik_solver_set_task(&solver, 0, &eq);
}

static sbik_status enable_task_case(int arg, double x)
{
    fresh_solver();
    watch(&solver, sizeof solver);
    if (arg == 0) return sbik_solver_enable_task(&solver, (int)x, 0);
    return sbik_solver_enable_task(&solver, 1, (int)x);
}

static sbik_status feed_case(int arg, double x)
{
    sbik_real J[N] = {1, 0, 1}, value = good_err, rate_value = 0;
    fresh_solver();
    watch(&solver, sizeof solver);
    switch (arg) {
    case 0: return sbik_solver_feed(&solver, (int)x, J, &value, NULL);
    case 1: return sbik_solver_feed(&solver, 0, NULL, &value, NULL);
    case 2: return sbik_solver_feed(&solver, 0, J, NULL, NULL);
    case 4: J[1] = (sbik_real)x; break;
    case 5: value = (sbik_real)x; break;
    default: rate_value = (sbik_real)x; break;
    }
    watched = NULL; /* the data is kept: the next step refuses */
    if (arg == 5) return sbik_solver_feed(&solver, 1, J, &value, NULL);        /* a sigma */
    if (arg == 3) return sbik_solver_feed(&solver, 1, J, &value, &rate_value); /* sigma_dot_env */
    return sbik_solver_feed(&solver, 0, J, &value, arg == 6 ? &rate_value : NULL);
}

static sbik_status feed_joint_limits_case(int arg, double x)
{
    sbik_real q[N] = {0, 0, 0};
    fresh_solver();
    watch(&solver, sizeof solver);
    if (arg == 0) return sbik_solver_feed_joint_limits(&solver, (int)x, q);
    if (arg == 1) return sbik_solver_feed_joint_limits(&solver, 0, NULL);
    q[2] = (sbik_real)x;
    watched = NULL; /* the data is kept: the next step refuses */
    return sbik_solver_feed_joint_limits(&solver, 2, q);
}

static sbik_status step_case(int arg, double x)
{
    sbik_real qdot[N];
    sbik_report rep;
    fresh_solver();
    if (arg != 1) assert_int_equal(feed_all(NULL, &solver, q0, NULL), SBIK_OK);
    watched = NULL; /* refused: qdot zeroed, the fed flags cleared */
    switch (arg) {
    case 0: return sbik_solver_step(&solver, (sbik_real)x, qdot, &rep);
    case 1: return sbik_solver_step(&solver, SBIK_R(0.01), qdot, &rep); /* nothing fed */
    case 2: {
        const sbik_real bad[N] = {1, (sbik_real)x, 0};
        assert_true(SBIK_FAILED(sbik_solver_feed(&solver, 0, bad, &good_err, NULL)));
        return sbik_solver_step(&solver, SBIK_R(0.01), qdot, &rep);
    }
    case 3:
        watch(&solver, sizeof solver);
        return sbik_solver_step(&solver, SBIK_R(0.01), NULL, &rep);
    default: {
        sbik_abi other = SBIK_ABI_OF(sbik_report);
        other.object_size += 8;
        return sbik_solver_step_abi(&solver, SBIK_R(0.01), qdot, &rep, other);
    }
    }
}

static sbik_status brake_case(int arg, double x)
{
    sbik_real qdot[N];
    fresh_solver();
    watch(&solver, sizeof solver); /* (qdot zeroed) */
    if (arg == 0) return sbik_solver_brake(&solver, (sbik_real)x, qdot);
    return sbik_solver_brake(&solver, SBIK_R(0.01), NULL);
}

static sbik_status state_case(int arg, double x)
{
    sbik_solver_state st;
    fresh_solver();
    assert_int_equal(sbik_solver_get_state(&solver, &st), SBIK_OK);
    watch(&solver, sizeof solver);
    switch (arg) {
    case 0: return sbik_solver_set_state(&solver, NULL);
    case 1: st.side[1] = (signed char)x; break;    /* task 1: set-based */
    case 2: st.side[0] = 1; break;                 /* task 0: equality */
    case 3: st.included = (uint32_t)1 << 0; break; /* an equality task included */
    case 4: st.qdot[1] = (sbik_real)x; break;
    case 5: st.qdot_before[1] = (sbik_real)x; break;
    case 6: st.has_choice = (int)x; break;
    default: {
        sbik_abi other = SBIK_ABI_OF(sbik_solver_state);
        other.max_joints += 1;
        return sbik_solver_set_state_abi(&solver, &st, other);
    }
    }
    return sbik_solver_set_state(&solver, &st);
}

static sbik_status get_case(int arg, double x)
{
    (void)x;
    fresh_solver();
    watch(&solver, sizeof solver);
    if (arg == 0) return sbik_solver_get_info(&solver, NULL);
    if (arg == 1) return sbik_solver_get_state(&solver, NULL);
    sbik_solver_state st;
    sbik_abi other = SBIK_ABI_OF(sbik_solver_state);
    other.max_joints += 1;
    return sbik_solver_get_state_abi(&solver, &st, other);
}

/* Motion settings: arg 0 continuity, 1 an acceleration limit, 2 a jerk
 * limit set to x. */
static sbik_status motion_case(int arg, double x)
{
    sbik_real acc[N] = {10, 10, 10}, jerk[N] = {100, 100, 100};
    sbik_motion_settings m = {0, acc, jerk};
    if (arg == 0) m.continuity = (sbik_real)x;
    if (arg == 1) acc[1] = (sbik_real)x;
    if (arg == 2) jerk[1] = (sbik_real)x;
    fresh_solver();
    watch(&solver, sizeof solver);
    return sbik_solver_enable_motion(&solver, &m);
}

static sbik_status stage_case(int arg, double x)
{
    fresh_solver();
    watch(&solver, sizeof solver);
    if (arg == 0) {
        const sbik_warm_settings w = {(int)x};
        return sbik_solver_enable_warm_start(&solver, &w);
    }
    const sbik_method_settings m = {.method = (sbik_method)(int)x};
    return sbik_solver_enable_method(&solver, &m);
}

/* The method stage's settings: the lexicographic rules with the bounded
 * search (the defaults otherwise), arg 0..7 composition, selection,
 * search, budget, search_above, eps, lambda_max, grid set to x. */
static sbik_status method_case(int arg, double x)
{
    sbik_method_settings m;
    sbik_method_settings_default(&m);
    m.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
    m.selection = SBIK_SELECTION_ERRORS;
    m.search = SBIK_SEARCH_BOUNDED;
    sbik_real v = (sbik_real)x;
    switch (arg) {
    case 0: m.composition = (sbik_composition)(int)x; break;
    case 1: m.selection = (sbik_selection)(int)x; break;
    case 2: m.search = (sbik_search)(int)x; break;
    case 3: m.budget = (int)x; break;
    case 4: m.search_above = (int)x; break;
    case 5: m.eps = v; break;
    case 6: m.lambda_max = v; break;
    default: m.grid = v; break;
    }
    fresh_solver();
    watch(&solver, sizeof solver);
    return sbik_solver_enable_method(&solver, &m);
}

/* The blocked stage's settings: field arg (0 share, 1 progress, 2 window,
 * 3 reached) set to x. */
static sbik_status blocked_case(int arg, double x)
{
    sbik_blocked_settings b;
    sbik_blocked_settings_default(&b);
    sbik_real *field[4] = {&b.share, &b.progress, &b.window, &b.reached};
    *field[arg] = (sbik_real)x;
    fresh_solver();
    watch(&solver, sizeof solver);
    return sbik_solver_enable_blocked(&solver, &b);
}

/* The linear algebra: arg 0 NULL, 1 a size, 2 NaN, 3 max_sweeps, 4 a
 * singular value beyond the largest finite number; x the damping's tol. */
static sbik_status svd_case(int arg, double x)
{
    sbik_real A[6] = {1, 2, 3, 4, 5, 7}, s[2], P[6];
    (void)x;
    watched = NULL;
    if (arg == 0) return sbik_svd(2, 3, NULL, 0, NULL, s, NULL, NULL, &work);
    if (arg == 1) return sbik_svd(0, 3, A, 0, NULL, s, NULL, NULL, &work);
    if (arg == 2) A[4] = (sbik_real)NAN;
    if (arg == 3) return sbik_svd(2, 3, A, -1, NULL, s, NULL, NULL, &work);
    if (arg == 4) {
        const sbik_real largest =
            sizeof(sbik_real) == sizeof(float) ? (sbik_real)3.4e38f : (sbik_real)1.7e308;
        for (int i = 0; i < 6; i++) A[i] = largest;
        A[5] = -largest;
        return sbik_svd(2, 3, A, 0, NULL, s, NULL, NULL, &work);
    }
    (void)P;
    return sbik_svd(2, 3, A, 0, NULL, s, NULL, NULL, &work);
}

static sbik_status damping_case(int arg, double x)
{
    sbik_damping d = {SBIK_R(1e-2), SBIK_R(5e-2), SBIK_R(1e-9)};
    sbik_real A[6] = {1, 2, 3, 4, 5, 7}, P[6];
    watched = NULL;
    if (arg == 0) d.eps = (sbik_real)x;
    if (arg == 1) d.lambda_max = (sbik_real)x;
    if (arg == 2) d.tol = (sbik_real)x;
    return sbik_pinv(2, 3, A, &d, P, NULL, &work);
}

/* The chain's description: arg 0 NULL, 1 n, 2 a joint's a, 3 qmin, 4 qdmax,
 * 5 the type, 6 the form, 7 an ORIGIN joint's zero axis, 8 the tool's rpy. */
static sbik_status chain_init_case(int arg, double x)
{
    good_desc();
    memset(&chain, 0, sizeof chain);
    watched = NULL; /* a refused description leaves the chain unusable */
    switch (arg) {
    case 0: assert_non_null(sbik_chain_desc_why(NULL)); return sbik_chain_init(&chain, NULL);
    case 1: chain_desc.n = (int)x; break;
    case 2: chain_joint[1].a = (sbik_real)x; break;
    case 3: chain_joint[1].qmin = (sbik_real)x; break;
    case 4: chain_joint[1].qdmax = (sbik_real)x; break;
    case 5: chain_joint[1].type = (sbik_joint_type)(int)x; break;
    case 6: chain_joint[1].form = (sbik_joint_form)(int)x; break;
    case 7:
        chain_joint[1].form = SBIK_FORM_ORIGIN;
        chain_joint[1].axis[2] = 0;
        break;
    default: chain_desc.tool.rpy[1] = (sbik_real)x; break;
    }
    assert_non_null(sbik_chain_desc_why(&chain_desc)); /* and the reason */
    return sbik_chain_init(&chain, &chain_desc);
}

static sbik_status chain_case(int arg, double x)
{
    sbik_real q[N] = {0, 0, 0}, R[9], p[3], J[6 * N], sigma;
    const sbik_real point[3] = {0, 0, 0};
    fresh_chain();
    watch(&chain, sizeof chain);
    switch (arg) {
    case 0:
        q[1] = (sbik_real)x;
        watched = NULL; /* the frames are unusable until a good update */
        return sbik_chain_update(&chain, q);
    case 1: return sbik_chain_frame(&chain, (int)x, R, p);
    case 2: return sbik_chain_point(&chain, N, NULL, p, J);
    case 3: {
        const sbik_real far[3] = {0, (sbik_real)x, 0};
        return sbik_chain_point(&chain, N, far, p, J);
    }
    case 4:
        memset(&chain, 0, sizeof chain);
        watch(&chain, sizeof chain);
        return sbik_chain_update(&chain, q);
    case 5: {
        const sbik_real axis[3] = {0, 0, 0}, dir[3] = {1, 0, 0};
        return sbik_chain_eval_pointing(&chain, N + 1, axis, dir, &sigma, J);
    }
    case 6: {
        const sbik_capsule cap = {N, {0, 0, 0}, {SBIK_R(0.1), 0, 0}, (sbik_real)x};
        const sbik_sphere ball = {{0, 1, 0}, SBIK_R(0.1), {0, 0, 0}};
        return sbik_chain_eval_clearance(&chain, &cap, &ball, &sigma, J, NULL);
    }
    default: {
        const sbik_capsule cap = {N, {0, 0, 0}, {SBIK_R(0.1), 0, 0}, SBIK_R(0.05)};
        const sbik_sphere ball = {{0, 1, 0}, SBIK_R(0.1), {0, (sbik_real)x, 0}};
        sbik_real env;
        return sbik_chain_eval_clearance(&chain, &cap, &ball, &sigma, J, &env);
    }
    }
    (void)point;
}

static sbik_status chain_feed_case(int arg, double x)
{
    static sbik_solver four;
    const sbik_real p_des[3] = {1, 0, 0}, point[3] = {0, 0, 0};
    (void)x;
    fresh_chain();
    fresh_solver();
    watch(&solver, sizeof solver);
    switch (arg) {
    case 0:
        assert_int_equal(sbik_solver_init(&four, N + 1, NULL), SBIK_OK);
        watch(&four, sizeof four);
        return sbik_chain_feed_position(&four, 0, &chain, N + 1, point, 1u, p_des, NULL);
    case 1: return sbik_chain_feed_position(&solver, 0, &chain, N + 1, point, 0u, p_des, NULL);
    default: return sbik_chain_feed_posture(&solver, 0, &chain, 0u, q0);
    }
}

static sbik_status controller_case(int arg, double x)
{
    sbik_real q[N] = {0, 0, 0};
    fresh_solver();
    memset(&ctl, 0, sizeof ctl);
    watch(&ctl, sizeof ctl);
    switch (arg) {
    case 0:
        return sbik_controller_init(&ctl, &solver, q0, (sbik_real)x, feed_all, actuate_nothing,
                                    NULL);
    case 1:
        q[1] = (sbik_real)x;
        return sbik_controller_init(&ctl, &solver, q, SBIK_R(0.001), feed_all, actuate_nothing,
                                    NULL);
    case 2:
        return sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.001), NULL, actuate_nothing, NULL);
    case 3:
        memset(&solver, 0, sizeof solver);
        return sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.001), feed_all, actuate_nothing,
                                    NULL);
    default: {
        sbik_abi other = SBIK_ABI_OF(sbik_controller);
        other.max_joints += 1;
        watched = NULL; /* (the refusal mark) */
        return sbik_controller_init_abi(&ctl, &solver, q0, SBIK_R(0.001), feed_all, actuate_nothing,
                                        NULL, other);
    }
    }
}

static sbik_status controller_call_case(int arg, double x)
{
    sbik_real q[N] = {0, 0, 0};
    sbik_rate_tick tick;
    memset(&tick, 0, sizeof tick);
    fresh_controller();
    watch(&ctl, sizeof ctl);
    switch (arg) {
    case 0: return sbik_controller_cycle(&ctl, NULL);
    case 1: q[1] = (sbik_real)x; return sbik_controller_resync(&ctl, q, NULL);
    case 2:
        memset(&ctl, 0, sizeof ctl);
        watch(&ctl, sizeof ctl);
        return sbik_controller_safe_stop(&ctl);
    case 3: return sbik_controller_run(&ctl, NULL, 1);
    case 4: {
        sbik_controller_info info;
        sbik_abi other = SBIK_ABI_OF(sbik_controller_info);
        other.max_joints += 1;
        return sbik_controller_get_info_abi(&ctl, &info, other);
    }
    default: return sbik_controller_get_info(&ctl, NULL);
    }
}

static sbik_status rate_case(int arg, double x)
{
    sbik_rate_config cfg = good_cfg;
    sbik_rate_stats stats;
    memset(&rate, 0, sizeof rate);
    watch(&rate, sizeof rate);
    switch (arg) {
    case 0: cfg.period_ns = (uint64_t)x; return sbik_rate_init(&rate, &cfg);
    case 1: cfg.policy = (sbik_overrun_policy)(int)x; return sbik_rate_init(&rate, &cfg);
    case 2: return sbik_rate_init(&rate, NULL);
    case 3: return sbik_rate_run(&rate, 1, cycle_nothing, NULL, NULL); /* never initialised */
    case 4:
        fresh_rate();
        watch(&rate, sizeof rate);
        return sbik_rate_run(&rate, 0, cycle_nothing, NULL, NULL);
    case 5:
        fresh_rate();
        watch(&rate, sizeof rate);
        return sbik_rate_run(&rate, 1, NULL, NULL, NULL);
    default: return sbik_rate_get_stats(&rate, &stats);
    }
}

/* ---- the rows ---- */

typedef struct {
    const char *function;
    const char *refusal;
    sbik_status status;
    const char *leaves; /* "nothing": the call leaves every byte of its object */
    case_fn run;
    int arg;
    double x;
} row;

#define NOTHING "nothing"
#define MARK "the refusal mark: refused for good"
#define DATA "the data; the next step refuses"
#define STEP_ZERO "qdot = 0; every task to be fed again"
#define ACCEPTED "(accepted)"
#define NO_OUTPUT "no output written"
#define UNUSABLE "an unusable chain"
#define FRAMES "no usable frames until a good update"
static const double nan_ = (double)NAN, inf_ = (double)INFINITY;

static const row rows[] = {
    /* the solver's precondition, every call that changes it (sbik_solver_configure here) */
    {"any call that changes a solver", "solver `NULL`", SBIK_ERR_NULL, NOTHING, precondition, 0, 0},
    {"any call that changes a solver", "never initialised", SBIK_ERR_STATE, NOTHING, precondition,
     1, 0},
    {"any call that changes a solver", "refused by the guard before", SBIK_ERR_CONFIG, NOTHING,
     precondition, 2, 0},
    /* init and configure */
    {"sbik_solver_init", "storage `NULL`", SBIK_ERR_NULL, NOTHING, init_case, 0, 0},
    {"sbik_solver_init", "n = 0", SBIK_ERR_SIZE, NOTHING, init_case, 1, 0},
    {"sbik_solver_init", "n > SBIK_MAX_JOINTS", SBIK_ERR_SIZE, NOTHING, init_case, 2, 0},
    {"sbik_solver_init", "caller's limits differ", SBIK_ERR_CONFIG, MARK, init_case, 3, 0},
    {"sbik_solver_init", "eps NaN", SBIK_ERR_NONFINITE, NOTHING, init_settings, 0, nan_},
    {"sbik_solver_init", "eps +Inf", SBIK_ERR_NONFINITE, NOTHING, init_settings, 0, inf_},
    {"sbik_solver_init", "eps < 0", SBIK_ERR_PARAM, NOTHING, init_settings, 0, -1},
    {"sbik_solver_init", "tol > eps", SBIK_ERR_BOUNDS, NOTHING, init_settings, 2, 0.5},
    {"sbik_solver_init", "vtol > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, init_settings, 3,
     (double)BIG},
    {"sbik_solver_init", "safety = 2", SBIK_ERR_PARAM, NOTHING, init_settings, 4, 2},
    {"sbik_solver_init", "a qdmax NaN", SBIK_ERR_NONFINITE, NOTHING, init_settings, 5, nan_},
    {"sbik_solver_init", "a qdmax -Inf", SBIK_ERR_NONFINITE, NOTHING, init_settings, 5, -inf_},
    {"sbik_solver_init", "a qdmax <= 0", SBIK_ERR_PARAM, NOTHING, init_settings, 5, 0},
    {"sbik_solver_init", "a finite qdmax > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, init_settings,
     5, (double)BIG},
    {"sbik_solver_init", "a qdmax +Inf (no limit)", SBIK_OK, ACCEPTED, init_settings, 5, inf_},
    {"sbik_solver_init", "a joint_weight NaN", SBIK_ERR_NONFINITE, NOTHING, init_settings, 6, nan_},
    {"sbik_solver_init", "a joint_weight +Inf", SBIK_ERR_NONFINITE, NOTHING, init_settings, 6,
     inf_},
    {"sbik_solver_init", "a joint_weight <= 0", SBIK_ERR_PARAM, NOTHING, init_settings, 6, 0},
    {"sbik_solver_init", "a joint_weight > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, init_settings,
     6, (double)BIG},
    {"sbik_solver_init", "a joint_weight < 1/SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING,
     init_settings, 6, 1 / (double)BIG},
    {"sbik_solver_configure", "lambda_max NaN", SBIK_ERR_NONFINITE, NOTHING, configure_settings, 1,
     nan_},
    {"sbik_solver_configure", "lambda_max < 0", SBIK_ERR_PARAM, NOTHING, configure_settings, 1, -1},
    {"sbik_solver_configure", "tol < 0", SBIK_ERR_PARAM, NOTHING, configure_settings, 2, -1},
    {"sbik_solver_configure", "tol > eps", SBIK_ERR_BOUNDS, NOTHING, configure_settings, 2, 0.5},
    {"sbik_solver_configure", "vtol +Inf", SBIK_ERR_NONFINITE, NOTHING, configure_settings, 3,
     inf_},
    {"sbik_solver_configure", "a qdmax <= 0", SBIK_ERR_PARAM, NOTHING, configure_settings, 5, -1},
    {"sbik_solver_configure", "a joint_weight NaN", SBIK_ERR_NONFINITE, NOTHING, configure_settings,
     6, nan_},
    {"sbik_solver_configure", "a joint_weight <= 0", SBIK_ERR_PARAM, NOTHING, configure_settings, 6,
     -1},
    {"sbik_solver_configure", "a joint_weight < 1/SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING,
     configure_settings, 6, 1 / (double)BIG},
    /* tasks */
    {"sbik_solver_add_task", "spec `NULL`", SBIK_ERR_NULL, NOTHING, add_task_case, 0, 0},
    {"sbik_solver_add_task", "unknown kind", SBIK_ERR_PARAM, NOTHING, add_task_spec, 0, 7},
    {"sbik_solver_add_task", "equality rows 0", SBIK_ERR_SIZE, NOTHING, add_task_spec, 11, 0},
    {"sbik_solver_add_task", "equality rows > SBIK_MAX_TASK_ROWS", SBIK_ERR_SIZE, NOTHING,
     add_task_spec, 11, SBIK_MAX_TASK_ROWS + 1},
    {"sbik_solver_add_task", "set-based rows 2", SBIK_ERR_SIZE, NOTHING, add_task_spec, 1, 2},
    {"sbik_solver_add_task", "equality gain 0", SBIK_ERR_PARAM, NOTHING, add_task_spec, 12, 0},
    {"sbik_solver_add_task", "equality gain NaN", SBIK_ERR_NONFINITE, NOTHING, add_task_spec, 12,
     nan_},
    {"sbik_solver_add_task", "equality gain +Inf", SBIK_ERR_NONFINITE, NOTHING, add_task_spec, 12,
     inf_},
    {"sbik_solver_add_task", "gain > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, add_task_spec, 12,
     (double)BIG},
    {"sbik_solver_add_task", "set-based gain < 0", SBIK_ERR_PARAM, NOTHING, add_task_spec, 2, -1},
    {"sbik_solver_add_task", "hyst < 0", SBIK_ERR_PARAM, NOTHING, add_task_spec, 7, -1},
    {"sbik_solver_add_task", "hyst +Inf", SBIK_ERR_NONFINITE, NOTHING, add_task_spec, 7, inf_},
    {"sbik_solver_add_task", "unknown inclusion", SBIK_ERR_PARAM, NOTHING, add_task_spec, 8, 3},
    {"sbik_solver_add_task", "a bound or threshold NaN", SBIK_ERR_NONFINITE, NOTHING, add_task_spec,
     5, nan_},
    {"sbik_solver_add_task", "min > amin", SBIK_ERR_BOUNDS, NOTHING, add_task_spec, 3, -0.25},
    {"sbik_solver_add_task", "amin >= amax", SBIK_ERR_BOUNDS, NOTHING, add_task_spec, 5, 0.5},
    {"sbik_solver_add_task", "amax > max", SBIK_ERR_BOUNDS, NOTHING, add_task_spec, 6, 2},
    {"sbik_solver_add_task", "a finite bound > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING,
     add_task_spec, 4, (double)BIG},
    {"sbik_solver_add_task", "min = amin = -Inf (unbounded)", SBIK_OK, ACCEPTED, add_task_spec, 3,
     -inf_},
    {"sbik_solver_add_task", "SBIK_MAX_TASKS tasks already", SBIK_ERR_TOO_MANY_TASKS, NOTHING,
     add_task_case, 1, 0},
    {"sbik_solver_add_joint_limits", "qmin or qmax `NULL`", SBIK_ERR_NULL, NOTHING,
     add_joint_limits_case, 0, 0},
    {"sbik_solver_add_joint_limits", "margin NaN", SBIK_ERR_NONFINITE, NOTHING,
     add_joint_limits_case, 1, nan_},
    {"sbik_solver_add_joint_limits", "margin < 0", SBIK_ERR_PARAM, NOTHING, add_joint_limits_case,
     1, -0.1},
    {"sbik_solver_add_joint_limits", "margin > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING,
     add_joint_limits_case, 1, (double)BIG},
    {"sbik_solver_add_joint_limits", "a qmin NaN", SBIK_ERR_NONFINITE, NOTHING,
     add_joint_limits_case, 2, nan_},
    {"sbik_solver_add_joint_limits", "a qmin > its qmax", SBIK_ERR_BOUNDS, NOTHING,
     add_joint_limits_case, 2, 2},
    {"sbik_solver_add_joint_limits", "margins that cross (qmin + margin >= qmax - margin)",
     SBIK_ERR_BOUNDS, NOTHING, add_joint_limits_case, 3, -0.9},
    {"sbik_solver_add_joint_limits", "n more tasks than SBIK_MAX_TASKS allows",
     SBIK_ERR_TOO_MANY_TASKS, NOTHING, add_joint_limits_case, 4, 0},
    {"sbik_solver_set_task", "id < 0 or >= the tasks added", SBIK_ERR_TASK_ID, NOTHING,
     set_task_case, 0, 5},
    {"sbik_solver_set_task", "spec `NULL`", SBIK_ERR_NULL, NOTHING, set_task_case, 1, 0},
    {"sbik_solver_set_task", "another kind than the task's", SBIK_ERR_TASK_ID, NOTHING,
     set_task_case, 2, 0},
    {"sbik_solver_set_task", "other rows than the task's", SBIK_ERR_SIZE, NOTHING, set_task_case, 3,
     0},
    {"sbik_solver_set_task", "amin >= amax", SBIK_ERR_BOUNDS, NOTHING, set_task_spec, 6, -0.5},
    {"sbik_solver_set_task", "gain NaN", SBIK_ERR_NONFINITE, NOTHING, set_task_spec, 2, nan_},
    {"sbik_solver_set_task", "unknown inclusion", SBIK_ERR_PARAM, NOTHING, set_task_spec, 8, 3},
    {"sbik_solver_enable_task", "id < 0 or >= the tasks added", SBIK_ERR_TASK_ID, NOTHING,
     enable_task_case, 0, -1},
    {"sbik_solver_enable_task", "enabled other than 0 or 1", SBIK_ERR_PARAM, NOTHING,
     enable_task_case, 1, 2},
    /* every period */
    {"sbik_solver_feed", "id < 0 or >= the tasks added", SBIK_ERR_TASK_ID, NOTHING, feed_case, 0,
     INT_MAX},
    {"sbik_solver_feed", "J `NULL`", SBIK_ERR_NULL, NOTHING, feed_case, 1, 0},
    {"sbik_solver_feed", "value `NULL`", SBIK_ERR_NULL, NOTHING, feed_case, 2, 0},
    {"sbik_solver_feed", "a J entry NaN or Inf", SBIK_ERR_NONFINITE, DATA, feed_case, 4, inf_},
    {"sbik_solver_feed", "an error or sigma NaN", SBIK_ERR_NONFINITE, DATA, feed_case, 5, nan_},
    {"sbik_solver_feed", "a set-based task's rate (sigma_dot_env) NaN or Inf", SBIK_ERR_NONFINITE,
     DATA, feed_case, 3, nan_},
    {"sbik_solver_feed", "a feed-forward > SBIK_INPUT_MAX", SBIK_ERR_RANGE, DATA, feed_case, 6,
     (double)BIG},
    {"sbik_solver_feed", "a set-based task's rate > SBIK_INPUT_MAX", SBIK_ERR_RANGE, DATA,
     feed_case, 3, (double)BIG},
    {"sbik_solver_feed_joint_limits", "first_id + n beyond the tasks (first_id = INT_MAX)",
     SBIK_ERR_TASK_ID, NOTHING, feed_joint_limits_case, 0, INT_MAX},
    {"sbik_solver_feed_joint_limits", "not n set-based tasks from first_id", SBIK_ERR_TASK_ID,
     NOTHING, feed_joint_limits_case, 0, 0},
    {"sbik_solver_feed_joint_limits", "q `NULL`", SBIK_ERR_NULL, NOTHING, feed_joint_limits_case, 1,
     0},
    {"sbik_solver_feed_joint_limits", "a q > SBIK_INPUT_MAX", SBIK_ERR_RANGE, DATA,
     feed_joint_limits_case, 2, (double)BIG},
    {"sbik_solver_step", "qdot `NULL`", SBIK_ERR_NULL, NOTHING, step_case, 3, 0},
    {"sbik_solver_step", "dt NaN", SBIK_ERR_NONFINITE, STEP_ZERO, step_case, 0, nan_},
    {"sbik_solver_step", "dt +Inf", SBIK_ERR_NONFINITE, STEP_ZERO, step_case, 0, inf_},
    {"sbik_solver_step", "dt = 0", SBIK_ERR_DT, STEP_ZERO, step_case, 0, 0},
    {"sbik_solver_step", "dt < 0", SBIK_ERR_DT, STEP_ZERO, step_case, 0, -0.01},
    {"sbik_solver_step", "dt > SBIK_INPUT_MAX", SBIK_ERR_RANGE, STEP_ZERO, step_case, 0,
     (double)BIG},
    {"sbik_solver_step", "an enabled task not fed", SBIK_ERR_MISSING_DATA, STEP_ZERO, step_case, 1,
     0},
    {"sbik_solver_step", "data fed NaN or Inf", SBIK_ERR_NONFINITE, STEP_ZERO, step_case, 2, nan_},
    {"sbik_solver_step", "data fed > SBIK_INPUT_MAX", SBIK_ERR_RANGE, STEP_ZERO, step_case, 2,
     (double)BIG},
    {"sbik_solver_step", "caller's sbik_report differs", SBIK_ERR_CONFIG, MARK, step_case, 4, 0},
    {"sbik_solver_brake", "qdot `NULL`", SBIK_ERR_NULL, NOTHING, brake_case, 1, 0},
    {"sbik_solver_brake", "dt NaN", SBIK_ERR_NONFINITE, NOTHING, brake_case, 0, nan_},
    {"sbik_solver_brake", "dt = 0", SBIK_ERR_DT, NOTHING, brake_case, 0, 0},
    {"sbik_solver_brake", "dt > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, brake_case, 0,
     (double)BIG},
    /* the previous period and what a solver is */
    {"sbik_solver_set_state", "state `NULL`", SBIK_ERR_NULL, NOTHING, state_case, 0, 0},
    {"sbik_solver_set_state", "a side other than -1, 0, +1", SBIK_ERR_PARAM, NOTHING, state_case, 1,
     2},
    {"sbik_solver_set_state", "a nonzero side of a task that is not set-based", SBIK_ERR_TASK_ID,
     NOTHING, state_case, 2, 0},
    {"sbik_solver_set_state", "an included bit of no set-based task", SBIK_ERR_TASK_ID, NOTHING,
     state_case, 3, 0},
    {"sbik_solver_set_state", "a previous command NaN or Inf", SBIK_ERR_NONFINITE, NOTHING,
     state_case, 4, inf_},
    {"sbik_solver_set_state", "a previous command > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING,
     state_case, 5, (double)-BIG},
    {"sbik_solver_set_state", "has_choice other than 0 or 1", SBIK_ERR_PARAM, NOTHING, state_case,
     6, 2},
    {"sbik_solver_set_state", "caller's limits differ", SBIK_ERR_CONFIG, NOTHING, state_case, 7, 0},
    {"sbik_solver_get_state", "state `NULL`", SBIK_ERR_NULL, NOTHING, get_case, 1, 0},
    {"sbik_solver_get_state", "caller's limits differ", SBIK_ERR_CONFIG, NOTHING, get_case, 2, 0},
    {"sbik_solver_get_info", "info `NULL`", SBIK_ERR_NULL, NOTHING, get_case, 0, 0},
    /* the optional stages */
    {"sbik_solver_enable_motion", "continuity NaN or Inf", SBIK_ERR_NONFINITE, NOTHING, motion_case,
     0, nan_},
    {"sbik_solver_enable_motion", "continuity outside [0, 1)", SBIK_ERR_PARAM, NOTHING, motion_case,
     0, 1},
    {"sbik_solver_enable_motion", "a qddmax NaN or -Inf", SBIK_ERR_NONFINITE, NOTHING, motion_case,
     1, -inf_},
    {"sbik_solver_enable_motion", "a qddmax <= 0", SBIK_ERR_PARAM, NOTHING, motion_case, 1, 0},
    {"sbik_solver_enable_motion", "a finite qddmax > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING,
     motion_case, 1, (double)BIG},
    {"sbik_solver_enable_motion", "a qddmax +Inf (no limit)", SBIK_OK, ACCEPTED, motion_case, 1,
     inf_},
    {"sbik_solver_enable_motion", "a qdddmax <= 0", SBIK_ERR_PARAM, NOTHING, motion_case, 2, -5},
    {"sbik_solver_enable_warm_start", "reorthonormalise_every < 1", SBIK_ERR_PARAM, NOTHING,
     stage_case, 0, 0},
    {"sbik_solver_enable_method", "unknown method", SBIK_ERR_PARAM, NOTHING, stage_case, 1, 7},
    {"sbik_solver_enable_method", "unknown composition", SBIK_ERR_PARAM, NOTHING, method_case, 0,
     2},
    {"sbik_solver_enable_method", "unknown selection", SBIK_ERR_PARAM, NOTHING, method_case, 1, 2},
    {"sbik_solver_enable_method", "unknown search", SBIK_ERR_PARAM, NOTHING, method_case, 2, 2},
    {"sbik_solver_enable_method", "search budget 0", SBIK_ERR_PARAM, NOTHING, method_case, 3, 0},
    {"sbik_solver_enable_method", "search budget > SBIK_SEARCH_BUDGET", SBIK_ERR_PARAM, NOTHING,
     method_case, 3, SBIK_SEARCH_BUDGET + 1},
    {"sbik_solver_enable_method", "search_above > SBIK_MAX_ENUMERATED", SBIK_ERR_PARAM, NOTHING,
     method_case, 4, SBIK_MAX_ENUMERATED + 1},
    {"sbik_solver_enable_method", "eps < 0", SBIK_ERR_PARAM, NOTHING, method_case, 5, -1},
    {"sbik_solver_enable_method", "eps NaN or Inf", SBIK_ERR_NONFINITE, NOTHING, method_case, 5,
     nan_},
    {"sbik_solver_enable_method", "eps > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, method_case, 5,
     (double)BIG},
    {"sbik_solver_enable_method", "lambda_max < 0", SBIK_ERR_PARAM, NOTHING, method_case, 6, -1},
    {"sbik_solver_enable_method", "grid <= 0 (select errors)", SBIK_ERR_PARAM, NOTHING, method_case,
     7, 0},
    {"sbik_solver_enable_method", "grid +Inf (select errors)", SBIK_ERR_NONFINITE, NOTHING,
     method_case, 7, inf_},
    {"sbik_solver_enable_blocked", "share NaN", SBIK_ERR_NONFINITE, NOTHING, blocked_case, 0, nan_},
    {"sbik_solver_enable_blocked", "share outside [0, 1)", SBIK_ERR_PARAM, NOTHING, blocked_case, 0,
     1},
    {"sbik_solver_enable_blocked", "progress outside (0, 1)", SBIK_ERR_PARAM, NOTHING, blocked_case,
     1, 0},
    {"sbik_solver_enable_blocked", "window +Inf", SBIK_ERR_NONFINITE, NOTHING, blocked_case, 2,
     inf_},
    {"sbik_solver_enable_blocked", "window <= 0", SBIK_ERR_PARAM, NOTHING, blocked_case, 2, 0},
    {"sbik_solver_enable_blocked", "window > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, blocked_case,
     2, (double)BIG},
    {"sbik_solver_enable_blocked", "reached < 0", SBIK_ERR_PARAM, NOTHING, blocked_case, 3, -1},
    /* the linear algebra */
    {"sbik_svd, sbik_pinv, sbik_nullspace", "A or work `NULL`", SBIK_ERR_NULL, NO_OUTPUT, svd_case,
     0, 0},
    {"sbik_svd, sbik_pinv, sbik_nullspace", "m or n 0 or over the SVD's caps", SBIK_ERR_SIZE,
     NO_OUTPUT, svd_case, 1, 0},
    {"sbik_svd, sbik_pinv, sbik_nullspace", "an entry NaN or Inf", SBIK_ERR_NONFINITE, NO_OUTPUT,
     svd_case, 2, 0},
    {"sbik_svd", "max_sweeps < 0 or > SBIK_SVD_MAX_SWEEPS", SBIK_ERR_PARAM, NO_OUTPUT, svd_case, 3,
     0},
    {"sbik_svd, sbik_pinv, sbik_nullspace", "a singular value beyond the largest number",
     SBIK_ERR_RANGE, NO_OUTPUT, svd_case, 4, 0},
    {"sbik_pinv, sbik_nullspace (sbik_damping_check)", "eps, lambda_max or tol NaN or Inf",
     SBIK_ERR_NONFINITE, NO_OUTPUT, damping_case, 1, inf_},
    {"sbik_pinv, sbik_nullspace (sbik_damping_check)", "eps, lambda_max or tol < 0", SBIK_ERR_PARAM,
     NO_OUTPUT, damping_case, 2, -1},
    {"sbik_pinv, sbik_nullspace (sbik_damping_check)", "tol > eps", SBIK_ERR_BOUNDS, NO_OUTPUT,
     damping_case, 0, 1e-12},
    /* the chain */
    {"sbik_chain_init", "desc `NULL`", SBIK_ERR_NULL, UNUSABLE, chain_init_case, 0, 0},
    {"sbik_chain_init", "n = 0 or > SBIK_MAX_JOINTS", SBIK_ERR_SIZE, UNUSABLE, chain_init_case, 1,
     0},
    {"sbik_chain_init", "a length, angle or offset NaN or Inf", SBIK_ERR_NONFINITE, UNUSABLE,
     chain_init_case, 2, nan_},
    {"sbik_chain_init", "a length, angle or offset > SBIK_CHAIN_MAX_MAGNITUDE", SBIK_ERR_RANGE,
     UNUSABLE, chain_init_case, 8, 1e7},
    {"sbik_chain_init", "qmin > qmax", SBIK_ERR_BOUNDS, MARK, chain_init_case, 3, 3},
    {"sbik_chain_init", "qdmax <= 0", SBIK_ERR_PARAM, UNUSABLE, chain_init_case, 4, 0},
    {"sbik_chain_init", "qdmax NaN", SBIK_ERR_NONFINITE, UNUSABLE, chain_init_case, 4, nan_},
    {"sbik_chain_init", "unknown type or form", SBIK_ERR_PARAM, UNUSABLE, chain_init_case, 6, 9},
    {"sbik_chain_init", "an ORIGIN joint's axis zero", SBIK_ERR_PARAM, UNUSABLE, chain_init_case, 7,
     0},
    {"sbik_chain_update", "a q NaN or Inf", SBIK_ERR_NONFINITE, FRAMES, chain_case, 0, nan_},
    {"sbik_chain_update", "a q > SBIK_CHAIN_MAX_MAGNITUDE", SBIK_ERR_RANGE, FRAMES, chain_case, 0,
     1e7},
    {"sbik_chain_update", "chain never initialised", SBIK_ERR_STATE, NOTHING, chain_case, 4, 0},
    {"sbik_chain_frame, _point, _jacobian", "frame outside 0 .. n + 1", SBIK_ERR_SIZE, NOTHING,
     chain_case, 1, 9},
    {"sbik_chain_point", "point `NULL`", SBIK_ERR_NULL, NOTHING, chain_case, 2, 0},
    {"sbik_chain_point", "a point coordinate > SBIK_CHAIN_MAX_MAGNITUDE", SBIK_ERR_RANGE, NOTHING,
     chain_case, 3, 1e7},
    {"sbik_chain_eval_pointing, _feed_pointing", "axis or dir zero", SBIK_ERR_PARAM, NOTHING,
     chain_case, 5, 0},
    {"sbik_chain_eval_clearance, _feed_clearance", "a radius < 0", SBIK_ERR_PARAM, NOTHING,
     chain_case, 6, -0.1},
    {"sbik_chain_eval_clearance, _feed_clearance", "a sphere's velocity NaN or Inf",
     SBIK_ERR_NONFINITE, NOTHING, chain_case, 7, inf_},
    {"sbik_chain_eval_clearance, _feed_clearance",
     "a sphere's velocity component > SBIK_CHAIN_MAX_MAGNITUDE", SBIK_ERR_RANGE, NOTHING,
     chain_case, 7, 1e7},
    {"sbik_chain_feed_*", "a solver of another number of joints", SBIK_ERR_SIZE, NOTHING,
     chain_feed_case, 0, 0},
    {"sbik_chain_feed_position", "axes 0 or > 7", SBIK_ERR_PARAM, NOTHING, chain_feed_case, 1, 0},
    {"sbik_chain_feed_posture", "mask 0 or naming no joint", SBIK_ERR_PARAM, NOTHING,
     chain_feed_case, 2, 0},
    /* the controller */
    {"sbik_controller_init", "dt NaN or Inf", SBIK_ERR_NONFINITE, NOTHING, controller_case, 0,
     nan_},
    {"sbik_controller_init", "dt <= 0", SBIK_ERR_DT, NOTHING, controller_case, 0, 0},
    {"sbik_controller_init", "dt's nanoseconds outside 1 .. SBIK_RATE_MAX_PERIOD_NS",
     SBIK_ERR_RANGE, NOTHING, controller_case, 0, 1e20},
    {"sbik_controller_init", "a q0 NaN or Inf", SBIK_ERR_NONFINITE, NOTHING, controller_case, 1,
     inf_},
    {"sbik_controller_init", "a q0 > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING, controller_case, 1,
     (double)BIG},
    {"sbik_controller_init", "update or actuate `NULL`", SBIK_ERR_NULL, NOTHING, controller_case, 2,
     0},
    {"sbik_controller_init", "solver never initialised", SBIK_ERR_STATE, NOTHING, controller_case,
     3, 0},
    {"sbik_controller_init", "caller's limits differ", SBIK_ERR_CONFIG, MARK, controller_case, 4,
     0},
    {"sbik_controller_cycle", "tick `NULL`", SBIK_ERR_NULL, NOTHING, controller_call_case, 0, 0},
    {"sbik_controller_resync", "a q or qdot > SBIK_INPUT_MAX", SBIK_ERR_RANGE, NOTHING,
     controller_call_case, 1, (double)BIG},
    {"sbik_controller_resync", "a q or qdot NaN or Inf", SBIK_ERR_NONFINITE, NOTHING,
     controller_call_case, 1, nan_},
    {"sbik_controller_safe_stop", "controller never initialised", SBIK_ERR_STATE, NOTHING,
     controller_call_case, 2, 0},
    {"sbik_controller_run", "rate `NULL`", SBIK_ERR_NULL, NOTHING, controller_call_case, 3, 0},
    {"sbik_controller_get_info", "info `NULL`", SBIK_ERR_NULL, NOTHING, controller_call_case, 5, 0},
    {"sbik_controller_get_info", "caller's limits differ", SBIK_ERR_CONFIG, NOTHING,
     controller_call_case, 4, 0},
    /* the runner */
    {"sbik_rate_init", "config `NULL`", SBIK_ERR_NULL, NOTHING, rate_case, 2, 0},
    {"sbik_rate_init", "period_ns = 0", SBIK_ERR_PARAM, NOTHING, rate_case, 0, 0},
    {"sbik_rate_init", "period_ns > SBIK_RATE_MAX_PERIOD_NS", SBIK_ERR_RANGE, NOTHING, rate_case, 0,
     2.0e12},
    {"sbik_rate_init", "unknown policy", SBIK_ERR_PARAM, NOTHING, rate_case, 1, 5},
    {"sbik_rate_run", "runner never initialised", SBIK_ERR_STATE, NOTHING, rate_case, 3, 0},
    {"sbik_rate_run", "cycles = 0", SBIK_ERR_SIZE, NOTHING, rate_case, 4, 0},
    {"sbik_rate_run", "fn `NULL`", SBIK_ERR_NULL, NOTHING, rate_case, 5, 0},
    {"sbik_rate_get_stats", "runner never initialised", SBIK_ERR_STATE, NOTHING, rate_case, 6, 0},
};
#define ROWS (sizeof rows / sizeof rows[0])

/* ---- the table in the reference ---- */

#define TABLE_START "<!-- the status table: tests/test_status_table.c checks every row -->"
#define TABLE_END "<!-- end of the status table -->"

static const char *status_name(sbik_status st)
{
    switch (st) {
    case SBIK_OK: return "SBIK_OK";
    case SBIK_ERR_NULL: return "SBIK_ERR_NULL";
    case SBIK_ERR_SIZE: return "SBIK_ERR_SIZE";
    case SBIK_ERR_NONFINITE: return "SBIK_ERR_NONFINITE";
    case SBIK_ERR_BOUNDS: return "SBIK_ERR_BOUNDS";
    case SBIK_ERR_PARAM: return "SBIK_ERR_PARAM";
    case SBIK_ERR_TOO_MANY_TASKS: return "SBIK_ERR_TOO_MANY_TASKS";
    case SBIK_ERR_TASK_ID: return "SBIK_ERR_TASK_ID";
    case SBIK_ERR_MISSING_DATA: return "SBIK_ERR_MISSING_DATA";
    case SBIK_ERR_DT: return "SBIK_ERR_DT";
    case SBIK_ERR_STATE: return "SBIK_ERR_STATE";
    case SBIK_ERR_CONFIG: return "SBIK_ERR_CONFIG";
    case SBIK_ERR_RANGE: return "SBIK_ERR_RANGE";
    default: return "?";
    }
}

/* A row as the table writes it. */
static void format_row(const row *r, char *buf, size_t len)
{
    (void)snprintf(buf, len, "| `%s` | %s | `%s` | %s |", r->function, r->refusal,
                   status_name(r->status), r->leaves);
}

static char *read_reference(void)
{
    FILE *f = fopen("docs/reference.md", "rb");
    if (!f) return NULL;
    static char text[1 << 20];
    size_t got = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[got] = '\0';
    return text;
}

/* Every row of the table is a case here and every case a row, in this
 * order. */
static void test_the_table_is_the_cases(void **state)
{
    (void)state;
    char *text = read_reference();
    assert_non_null(text);
    char *start = strstr(text, TABLE_START), *end = start ? strstr(start, TABLE_END) : NULL;
    assert_non_null(start);
    assert_non_null(end);
    *end = '\0';
    size_t next = 0;
    int bad = 0;
    char want[512];
    for (char *line = strtok(start, "\n"); line; line = strtok(NULL, "\n")) {
        if (strncmp(line, "| `", 3) != 0) continue; /* the header, the rule, prose */
        if (next >= ROWS) {
            print_error("reference §7.3 has a row without its case: %s\n", line);
            bad++;
            continue;
        }
        format_row(&rows[next], want, sizeof want);
        if (strcmp(line, want) != 0) {
            print_error("reference §7.3 row %zu:\n  %s\nthe case says:\n  %s\n", next + 1, line,
                        want);
            bad++;
        }
        next++;
    }
    if (next != ROWS) {
        print_error("reference §7.3 has %zu rows, the cases %zu\n", next, (size_t)ROWS);
        bad++;
    }
    assert_int_equal(bad, 0);
}

/* Every row's call gives the row's code, and leaves its object as the row
 * says. */
static void test_every_row_refuses_with_its_code(void **state)
{
    (void)state;
    int bad = 0;
    for (size_t i = 0; i < ROWS; i++) {
        const row *r = &rows[i];
        watched = NULL;
        sbik_status st = r->run(r->arg, r->x);
        if (st != r->status) {
            print_error("%s, %s: %s, the table says %s\n", r->function, r->refusal, status_name(st),
                        status_name(r->status));
            bad++;
        }
        int nothing = strcmp(r->leaves, NOTHING) == 0;
        if (nothing && (!watched || memcmp(watched, watched_before, watched_size) != 0)) {
            print_error("%s, %s: the object changed\n", r->function, r->refusal);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--print") == 0) {
        char buf[512];
        printf("| function | refusal | status | leaves |\n|---|---|---|---|\n");
        for (size_t i = 0; i < ROWS; i++) {
            format_row(&rows[i], buf, sizeof buf);
            printf("%s\n", buf);
        }
        return 0;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_row_refuses_with_its_code),
        cmocka_unit_test(test_the_table_is_the_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
