/*
 * test_reentry.c - one precondition per entry point (issue 18 item 2, R2):
 * every public function that changes a solver, a controller or a runner,
 * called from inside that object's own callbacks (the solver: its trace;
 * the controller: its update and actuate; the runner: its cycle and its
 * stop), is refused with SBIK_ERR_STATE and leaves every byte of the
 * object as it was; the functions that only read it work there. An init
 * from inside ends the running call (reference §7's table).
 *
 * The list of functions is not written here: it is the headers'
 * (public_api.h, which the build writes from the headers of include/sbik/ with
 * universal ctags, mk/reentry.mk), and a function "changes" an object
 * when it takes it by a non-const pointer. The table below says how to
 * call each with valid arguments; the test fails naming any function of
 * the headers without its line, so a public function added later is
 * called from inside the callbacks too.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "support/sbik_test.h"
#include "../port/virtual/sbik_port_virtual.h"

/* ---- the headers' functions ---- */

typedef struct {
    const char *name;
    const char *signature;
} api_function;

static const api_function api[] = {
#define SBIK_PUBLIC_FUNCTION(name, signature) {name, signature},
#include "public_api.h"
#undef SBIK_PUBLIC_FUNCTION
};
#define API_COUNT (sizeof api / sizeof api[0])

/* Whether signature takes an `sbik_TYPE *` (const: a reader) or one that
 * is not const (a writer). */
static int takes(const char *signature, const char *type, int want_const)
{
    char pattern[64];
    size_t len = strlen(type);
    const char *p = signature;
    (void)snprintf(pattern, sizeof pattern, "%s * ", type);
    while ((p = strstr(p, pattern)) != NULL) {
        int is_const = p - signature >= 6 && strncmp(p - 6, "const ", 6) == 0;
        int starts = p == signature || p[-1] == '(' || p[-1] == ',' || p[-1] == ' ';
        if (starts && is_const == want_const) return 1;
        p += len;
    }
    return 0;
}

/* ---- the virtual-time port (port/virtual/): the runner's watchdog trips on a budget ---- */

static uint64_t compute_ns;


/* ---- the objects and valid arguments for every call ---- */

#define N 3

static sbik_solver solver, other_solver;
static sbik_chain chain;
static sbik_controller ctl, other_ctl;
static sbik_rate rate, other_rate;

static const sbik_real q0[N] = {SBIK_R(0.1), SBIK_R(-0.2), SBIK_R(0.3)};
static const sbik_real Jeq[N] = {1, 0, 1}, Jset[N] = {0, 1, 1};
static const sbik_real err = SBIK_R(0.2), sigma = SBIK_R(0.8);
static const sbik_rate_config rate_cfg = {1000000u, SBIK_OVERRUN_SKIP, 1};

static sbik_status feed_all(void *user, sbik_solver *s, const sbik_real *q,
                            const sbik_rate_tick *tick);
static void actuate_nothing(void *user, int n, const sbik_real *q_des, const sbik_real *qdot);
static int cycle_nothing(void *user, const sbik_rate_tick *tick);

/* The solver's tasks: 0 equality, 1 set-based (active: sigma past amax),
 * 2..4 the joint limits. */
static void solver_setup(sbik_solver *s)
{
    const sbik_real qmin[N] = {-2, -2, -2}, qmax[N] = {2, 2, 2};
    const sbik_task_spec eq = {.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1};
    const sbik_task_spec set = test_set_spec(-1, 1, SBIK_R(-0.5), SBIK_R(0.5), 1, 0);
    assert_int_equal(sbik_solver_init(s, N, NULL), SBIK_OK);
    assert_int_equal(sbik_solver_add_task(s, &eq, NULL), SBIK_OK);
    assert_int_equal(sbik_solver_add_task(s, &set, NULL), SBIK_OK);
    assert_int_equal(sbik_solver_add_joint_limits(s, qmin, qmax, SBIK_R(0.1), 1, 0, NULL), SBIK_OK);
}

static sbik_status feed_all(void *user, sbik_solver *s, const sbik_real *q,
                            const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    sbik_status st = sbik_solver_feed(s, 0, Jeq, &err, NULL);
    if (st == SBIK_OK) st = sbik_solver_feed(s, 1, Jset, &sigma, NULL);
    if (st == SBIK_OK) st = sbik_solver_feed_joint_limits(s, 2, q);
    return st;
}

static void chain_setup(void)
{
    sbik_joint_spec joint[N];
    for (int i = 0; i < N; i++) {
        sbik_joint_spec_default(&joint[i]);
        joint[i].a = SBIK_R(0.5);
        joint[i].qmin = -2;
        joint[i].qmax = 2;
    }
    sbik_chain_desc desc = {N, joint, {{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}};
    assert_int_equal(sbik_chain_init(&chain, &desc), SBIK_OK);
    assert_int_equal(sbik_chain_update(&chain, q0), SBIK_OK);
}

/* One function of the headers with a way to call it. */
typedef struct {
    const char *name;
    sbik_status (*call)(void);
} caller;

/* ---- the callers: every public function that takes a writable solver,
 * controller or runner, with valid arguments ---- */

static sbik_status c_solver_init(void)
{
    return sbik_solver_init(&solver, N, NULL);
}
static sbik_status c_configure(void)
{
    return sbik_solver_configure(&solver, NULL);
}
static sbik_status c_add_task(void)
{
    const sbik_task_spec eq = {.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1};
    return sbik_solver_add_task(&solver, &eq, NULL);
}
static sbik_status c_add_joint_limits(void)
{
    const sbik_real qmin[N] = {-1, -1, -1}, qmax[N] = {1, 1, 1};
    return sbik_solver_add_joint_limits(&solver, qmin, qmax, 0, 1, 0, NULL);
}
static sbik_status c_set_task(void)
{
    const sbik_task_spec set = test_set_spec(-1, 1, SBIK_R(-0.4), SBIK_R(0.4), 2, 0);
    return sbik_solver_set_task(&solver, 1, &set);
}
static sbik_status c_enable_task(void)
{
    return sbik_solver_enable_task(&solver, 1, 0);
}
static sbik_status c_feed(void)
{
    return sbik_solver_feed(&solver, 0, Jeq, &err, NULL);
}
static sbik_status c_feed_joint_limits(void)
{
    return sbik_solver_feed_joint_limits(&solver, 2, q0);
}
static sbik_status c_step(void)
{
    sbik_real qdot[N] = {7, 7, 7};
    sbik_status st = sbik_solver_step(&solver, SBIK_R(0.01), qdot, NULL);
    for (int i = 0; i < N; i++) assert_true(qdot[i] == 0); /* a refused step zeroes qdot */
    return st;
}
static sbik_status c_brake(void)
{
    sbik_real qdot[N] = {7, 7, 7};
    sbik_status st = sbik_solver_brake(&solver, SBIK_R(0.01), qdot);
    for (int i = 0; i < N; i++) assert_true(qdot[i] == 0);
    return st;
}
static sbik_status c_set_trace(void)
{
    return sbik_solver_set_trace(&solver, NULL, NULL);
}
static sbik_status c_set_state(void)
{
    sbik_solver_state state;
    memset(&state, 0, sizeof state);
    return sbik_solver_set_state(&solver, &state);
}
static sbik_status c_enable_motion(void)
{
    const sbik_real lim[N] = {10, 10, 10};
    const sbik_motion_settings m = {SBIK_R(0.2), lim, NULL};
    return sbik_solver_enable_motion(&solver, &m);
}
static sbik_status c_enable_warm_start(void)
{
    sbik_warm_settings w;
    sbik_warm_settings_default(&w);
    return sbik_solver_enable_warm_start(&solver, &w);
}
static sbik_status c_enable_method(void)
{
    const sbik_method_settings m = {.method = SBIK_METHOD_REFERENCE};
    return sbik_solver_enable_method(&solver, &m);
}
static sbik_status c_enable_blocked(void)
{
    sbik_blocked_settings b;
    sbik_blocked_settings_default(&b);
    return sbik_solver_enable_blocked(&solver, &b);
}
static sbik_status c_chain_feed_position(void)
{
    const sbik_real point[3] = {0, 0, 0}, p_des[3] = {1, 0, 0};
    return sbik_chain_feed_position(&solver, 0, &chain, N + 1, point, 1u, p_des, NULL);
}
static sbik_status c_chain_feed_orientation(void)
{
    const sbik_real R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    return sbik_chain_feed_orientation(&solver, 0, &chain, N + 1, R, NULL);
}
static sbik_status c_chain_feed_pose(void)
{
    const sbik_real p[3] = {1, 0, 0}, R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    return sbik_chain_feed_pose(&solver, 0, &chain, N + 1, p, R, NULL);
}
static sbik_status c_chain_feed_pointing(void)
{
    const sbik_real axis[3] = {0, 0, 1}, dir[3] = {1, 0, 0};
    return sbik_chain_feed_pointing(&solver, 1, &chain, N + 1, axis, dir);
}
static sbik_status c_chain_feed_clearance(void)
{
    const sbik_capsule cap = {N, {0, 0, 0}, {SBIK_R(0.1), 0, 0}, SBIK_R(0.05)};
    const sbik_sphere ball = {{0, 1, 0}, SBIK_R(0.1), {0, 0, 0}};
    return sbik_chain_feed_clearance(&solver, 1, &chain, &cap, &ball);
}
static sbik_status c_chain_feed_self_clearance(void)
{
    const sbik_capsule first = {1, {0, 0, 0}, {SBIK_R(0.1), 0, 0}, SBIK_R(0.05)};
    const sbik_capsule second = {N, {0, 0, 0}, {SBIK_R(0.1), 0, 0}, SBIK_R(0.05)};
    return sbik_chain_feed_self_clearance(&solver, 1, &chain, &first, &second);
}
static sbik_status c_chain_feed_height(void)
{
    const sbik_capsule cap = {N, {0, 0, 0}, {SBIK_R(0.1), 0, 0}, SBIK_R(0.05)};
    const sbik_real up[3] = {0, 0, 1};
    return sbik_chain_feed_height(&solver, 1, &chain, &cap, up);
}
static sbik_status c_chain_feed_posture(void)
{
    return sbik_chain_feed_posture(&solver, 0, &chain, 1u, q0);
}
static sbik_status c_chain_add_joint_limits(void)
{
    return sbik_chain_add_joint_limits(&solver, &chain, SBIK_R(0.1), 1, 0, NULL);
}
static sbik_status c_controller_init(void)
{
    return sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.001), feed_all, actuate_nothing, NULL);
}
static sbik_status c_controller_init_other(void)
{
    /* binding the solver of a running step: refused by the solver's check */
    return sbik_controller_init(&other_ctl, &solver, q0, SBIK_R(0.001), feed_all, actuate_nothing,
                                NULL);
}
static sbik_status c_controller_cycle(void)
{
    sbik_rate_tick tick;
    memset(&tick, 0, sizeof tick);
    return sbik_controller_cycle(&ctl, &tick);
}
static sbik_status c_controller_safe_stop(void)
{
    return sbik_controller_safe_stop(&ctl);
}
static sbik_status c_controller_resync(void)
{
    return sbik_controller_resync(&ctl, q0, NULL);
}
static sbik_status c_controller_run(void)
{
    return sbik_controller_run(&ctl, &other_rate, 1);
}
static sbik_status c_controller_run_other(void)
{
    /* another controller on the running runner: refused by the runner's check */
    return sbik_controller_run(&other_ctl, &rate, 1);
}
static sbik_status c_rate_init(void)
{
    return sbik_rate_init(&rate, &rate_cfg);
}
static sbik_status c_rate_run(void)
{
    return sbik_rate_run(&rate, 1, cycle_nothing, NULL, NULL);
}

/* The callers of each object's writers; init is the object's own init
 * (it is tested apart: it ends the running call). A writer of two objects
 * has a line in each table, called on the object the table is about. */
static const caller solver_writers[] = {
    {"sbik_solver_init_abi", c_solver_init},
    {"sbik_solver_configure", c_configure},
    {"sbik_solver_add_task", c_add_task},
    {"sbik_solver_add_joint_limits", c_add_joint_limits},
    {"sbik_solver_set_task", c_set_task},
    {"sbik_solver_enable_task", c_enable_task},
    {"sbik_solver_feed", c_feed},
    {"sbik_solver_feed_joint_limits", c_feed_joint_limits},
    {"sbik_solver_step_abi", c_step},
    {"sbik_solver_brake", c_brake},
    {"sbik_solver_set_trace", c_set_trace},
    {"sbik_solver_set_state_abi", c_set_state},
    {"sbik_solver_enable_motion", c_enable_motion},
    {"sbik_solver_enable_warm_start", c_enable_warm_start},
    {"sbik_solver_enable_method", c_enable_method},
    {"sbik_solver_enable_blocked", c_enable_blocked},
    {"sbik_chain_feed_position", c_chain_feed_position},
    {"sbik_chain_feed_orientation", c_chain_feed_orientation},
    {"sbik_chain_feed_pose", c_chain_feed_pose},
    {"sbik_chain_feed_pointing", c_chain_feed_pointing},
    {"sbik_chain_feed_clearance", c_chain_feed_clearance},
    {"sbik_chain_feed_self_clearance", c_chain_feed_self_clearance},
    {"sbik_chain_feed_height", c_chain_feed_height},
    {"sbik_chain_feed_posture", c_chain_feed_posture},
    {"sbik_chain_add_joint_limits", c_chain_add_joint_limits},
    {"sbik_controller_init_abi", c_controller_init_other},
};
static const caller controller_writers[] = {
    {"sbik_controller_init_abi", c_controller_init},
    {"sbik_controller_cycle", c_controller_cycle},
    {"sbik_controller_safe_stop", c_controller_safe_stop},
    {"sbik_controller_resync", c_controller_resync},
    {"sbik_controller_run", c_controller_run},
};
static const caller rate_writers[] = {
    {"sbik_rate_init_abi", c_rate_init},
    {"sbik_rate_run", c_rate_run},
    {"sbik_controller_run", c_controller_run_other},
};

/* The readers, which work from inside the callbacks too. */
static sbik_status c_solver_status(void)
{
    return sbik_solver_status(&solver);
}
static sbik_status c_solver_get_info(void)
{
    sbik_solver_info info;
    return sbik_solver_get_info(&solver, &info);
}
static sbik_status c_solver_get_state(void)
{
    sbik_solver_state state;
    return sbik_solver_get_state(&solver, &state);
}
static sbik_status c_controller_get_info(void)
{
    sbik_controller_info info;
    return sbik_controller_get_info(&ctl, &info);
}
static sbik_status c_rate_get_stats(void)
{
    sbik_rate_stats stats;
    return sbik_rate_get_stats(&rate, &stats);
}
static const caller solver_readers[] = {
    {"sbik_solver_status", c_solver_status},
    {"sbik_solver_get_info", c_solver_get_info},
    {"sbik_solver_get_state_abi", c_solver_get_state},
};
static const caller controller_readers[] = {
    {"sbik_controller_get_info_abi", c_controller_get_info}};
static const caller rate_readers[] = {{"sbik_rate_get_stats", c_rate_get_stats}};

/* One object's tables: the writers and readers the headers give for its
 * type, each with its caller, and the object's own init. */
typedef struct {
    const char *type; /* "sbik_solver", ... */
    const char *init; /* its init */
    const caller *writers;
    size_t nwriters;
    const caller *readers;
    size_t nreaders;
    void *object;
    size_t size;
} object_tables;

static const object_tables objects[] = {
    {"sbik_solver", "sbik_solver_init_abi", solver_writers,
     sizeof solver_writers / sizeof solver_writers[0], solver_readers,
     sizeof solver_readers / sizeof solver_readers[0], &solver, sizeof solver},
    {"sbik_controller", "sbik_controller_init_abi", controller_writers,
     sizeof controller_writers / sizeof controller_writers[0], controller_readers,
     sizeof controller_readers / sizeof controller_readers[0], &ctl, sizeof ctl},
    {"sbik_rate", "sbik_rate_init_abi", rate_writers, sizeof rate_writers / sizeof rate_writers[0],
     rate_readers, sizeof rate_readers / sizeof rate_readers[0], &rate, sizeof rate},
};
enum { SOLVER = 0, CONTROLLER = 1, RATE = 2 };

static const caller *find(const caller *table, size_t count, const char *name)
{
    for (size_t i = 0; i < count; i++) {
        if (strcmp(table[i].name, name) == 0) return &table[i];
    }
    return NULL;
}

/* Every function of the headers that writes (reads) the object has its
 * caller, and every caller names such a function. */
static void test_every_public_function_has_its_caller(void **state)
{
    (void)state;
    int missing = 0;
    assert_true(API_COUNT > 50); /* the list was made (ctags found the headers) */
    for (size_t o = 0; o < sizeof objects / sizeof objects[0]; o++) {
        const object_tables *ob = &objects[o];
        for (int reading = 0; reading < 2; reading++) {
            const caller *table = reading ? ob->readers : ob->writers;
            size_t count = reading ? ob->nreaders : ob->nwriters, named = 0;
            for (size_t i = 0; i < API_COUNT; i++) {
                /* a writer takes the object writable; a reader only const */
                int writes = takes(api[i].signature, ob->type, 0);
                int reads = takes(api[i].signature, ob->type, 1) && !writes;
                if (!(reading ? reads : writes)) continue;
                named++;
                if (!find(table, count, api[i].name)) {
                    print_error("%s takes %s %s * but has no caller in test_reentry.c\n",
                                api[i].name, reading ? "a const" : "a writable", ob->type);
                    missing++;
                }
            }
            if (named != count) {
                print_error("%s: %zu %s functions in the headers, %zu callers here\n", ob->type,
                            named, reading ? "reading" : "writing", count);
                missing++;
            }
        }
    }
    assert_int_equal(missing, 0);
}

/* ---- calling them from inside the callbacks ---- */

static unsigned char before_bytes[sizeof(sbik_solver)];
static int failures, tried;

/* From inside object o's callback: every writer (but its init) refused
 * with SBIK_ERR_STATE and every byte of the object kept; every reader
 * accepted, the bytes kept too. */
static void call_all_from_inside(int o)
{
    const object_tables *ob = &objects[o];
    for (size_t i = 0; i < ob->nwriters + ob->nreaders; i++) {
        int reader = i >= ob->nwriters;
        const caller *c = reader ? &ob->readers[i - ob->nwriters] : &ob->writers[i];
        if (strcmp(c->name, ob->init) == 0) continue;
        memcpy(before_bytes, ob->object, ob->size);
        sbik_status st = c->call();
        tried++;
        if (st != (reader ? SBIK_OK : SBIK_ERR_STATE)) {
            print_error("%s from inside %s's callback: %s\n", c->name, ob->type,
                        sbik_status_str(st));
            failures++;
        }
        if (memcmp(before_bytes, ob->object, ob->size) != 0) {
            print_error("%s from inside %s's callback changed it\n", c->name, ob->type);
            failures++;
        }
    }
}

static int trace_calls;
static void trace_reenters(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                           uint32_t violated)
{
    (void)user;
    (void)mask;
    (void)n;
    (void)qdot;
    (void)norm;
    (void)violated;
    if (trace_calls++ == 0) call_all_from_inside(SOLVER);
}

static void test_solver_writers_refused_from_its_trace(void **state)
{
    (void)state;
    for (int method = 0; method < 2; method++) {
        sbik_real plain[N], qdot[N];
        solver_setup(&solver);
        chain_setup();
        const sbik_method_settings m = {.method = (sbik_method)method};
        assert_int_equal(sbik_solver_enable_method(&solver, &m), SBIK_OK);
        assert_int_equal(feed_all(NULL, &solver, q0, NULL), SBIK_OK);
        assert_int_equal(sbik_solver_step(&solver, SBIK_R(0.01), plain, NULL), SBIK_OK);

        solver_setup(&solver);
        assert_int_equal(sbik_solver_enable_method(&solver, &m), SBIK_OK);
        assert_int_equal(sbik_solver_set_trace(&solver, trace_reenters, NULL), SBIK_OK);
        assert_int_equal(feed_all(NULL, &solver, q0, NULL), SBIK_OK);
        failures = tried = trace_calls = 0;
        assert_int_equal(sbik_solver_step(&solver, SBIK_R(0.01), qdot, NULL), SBIK_OK);
        assert_true(trace_calls >= 2);
        assert_int_equal(tried, (int)(objects[SOLVER].nwriters + objects[SOLVER].nreaders - 1));
        assert_int_equal(failures, 0);
        assert_vec_near(N, qdot, plain, 0); /* and the step was as without them */
    }
}

/* The controller's update and actuate. */
static int update_calls, actuate_calls, reenter_in; /* 1 update, 2 actuate */

static sbik_status update_reenters(void *user, sbik_solver *s, const sbik_real *q,
                                   const sbik_rate_tick *tick)
{
    update_calls++;
    if (reenter_in == 1) call_all_from_inside(CONTROLLER);
    return feed_all(user, s, q, tick);
}

static void actuate_reenters(void *user, int n, const sbik_real *q_des, const sbik_real *qdot)
{
    (void)user;
    (void)n;
    (void)q_des;
    (void)qdot;
    actuate_calls++;
    if (reenter_in == 2) call_all_from_inside(CONTROLLER);
}

static void actuate_nothing(void *user, int n, const sbik_real *q_des, const sbik_real *qdot)
{
    (void)user;
    (void)n;
    (void)q_des;
    (void)qdot;
}

static void test_controller_writers_refused_from_its_callbacks(void **state)
{
    (void)state;
    for (reenter_in = 1; reenter_in <= 2; reenter_in++) {
        solver_setup(&solver);
        solver_setup(&other_solver);
        assert_int_equal(sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.001), update_reenters,
                                              actuate_reenters, NULL),
                         SBIK_OK);
        assert_int_equal(sbik_rate_init(&other_rate, &rate_cfg), SBIK_OK);
        sbik_rate_tick tick;
        memset(&tick, 0, sizeof tick);
        failures = tried = update_calls = actuate_calls = 0;
        assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_OK);
        assert_int_equal(update_calls, 1);
        assert_int_equal(actuate_calls, 1);
        assert_int_equal(tried,
                         (int)(objects[CONTROLLER].nwriters + objects[CONTROLLER].nreaders - 1));
        assert_int_equal(failures, 0);
        /* the same from inside a run and a safe stop */
        failures = tried = 0;
        assert_int_equal(sbik_controller_run(&ctl, &other_rate, 2), SBIK_OK);
        assert_int_equal(sbik_controller_safe_stop(&ctl), SBIK_OK);
        assert_int_equal(failures, 0);
        assert_true(tried > 0);
    }
}

/* The runner's cycle and stop. */
static int cycle_calls, stop_calls;

static int cycle_nothing(void *user, const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    return 0;
}

static int cycle_reenters(void *user, const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    cycle_calls++;
    call_all_from_inside(RATE);
    sbik_port_virtual_advance_ns(compute_ns); /* an overrun trips the watchdog */
    return 0;
}

static void stop_reenters(void *user)
{
    (void)user;
    stop_calls++;
    call_all_from_inside(RATE);
}

static void test_runner_writers_refused_from_its_callbacks(void **state)
{
    (void)state;
    solver_setup(&other_solver);
    assert_int_equal(sbik_controller_init(&other_ctl, &other_solver, q0, SBIK_R(0.001), feed_all,
                                          actuate_nothing, NULL),
                     SBIK_OK);
    sbik_port_virtual_set_ns(1000);
    compute_ns = 0;
    assert_int_equal(sbik_rate_init(&rate, &rate_cfg), SBIK_OK);
    failures = tried = cycle_calls = stop_calls = 0;
    assert_int_equal(sbik_rate_run(&rate, 3, cycle_reenters, stop_reenters, NULL), SBIK_OK);
    assert_int_equal(cycle_calls, 3);
    compute_ns = 3 * rate_cfg.period_ns; /* the next cycle overruns: the stop */
    assert_int_equal(sbik_rate_run(&rate, 3, cycle_reenters, stop_reenters, NULL), SBIK_OK);
    assert_int_equal(stop_calls, 1);
    assert_int_equal(tried, (cycle_calls + stop_calls) *
                                (int)(objects[RATE].nwriters + objects[RATE].nreaders - 1));
    assert_int_equal(failures, 0);
}

/* ---- an init from inside ends the running call ---- */

static sbik_status init_count;

static void trace_inits(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                        uint32_t violated)
{
    (void)user;
    (void)mask;
    (void)n;
    (void)qdot;
    (void)norm;
    (void)violated;
    if (trace_calls++ == 0) init_count = sbik_solver_init(&solver, 2, NULL);
}

static sbik_status update_inits(void *user, sbik_solver *s, const sbik_real *q,
                                const sbik_rate_tick *tick)
{
    update_calls++;
    init_count = sbik_controller_init(&ctl, &other_solver, q0, SBIK_R(0.002), feed_all,
                                      actuate_reenters, NULL);
    return feed_all(user, s, q, tick);
}

static int cycle_inits(void *user, const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    cycle_calls++;
    init_count = sbik_rate_init(&rate, &rate_cfg);
    return 0;
}

static void test_init_from_inside_ends_the_running_call(void **state)
{
    (void)state;
    /* the solver: the step ends with SBIK_ERR_STATE and qdot = 0 */
    for (int method = 0; method < 2; method++) {
        solver_setup(&solver);
        const sbik_method_settings m = {.method = (sbik_method)method};
        assert_int_equal(sbik_solver_enable_method(&solver, &m), SBIK_OK);
        assert_int_equal(sbik_solver_set_trace(&solver, trace_inits, NULL), SBIK_OK);
        assert_int_equal(feed_all(NULL, &solver, q0, NULL), SBIK_OK);
        sbik_real qdot[N] = {7, 7, 7};
        sbik_report rep;
        memset(&rep, 0x5A, sizeof rep);
        trace_calls = 0;
        assert_int_equal(sbik_solver_step(&solver, SBIK_R(0.01), qdot, &rep), SBIK_ERR_STATE);
        assert_int_equal(init_count, SBIK_OK);
        for (int i = 0; i < N; i++) assert_true(qdot[i] == 0);
        assert_int_equal(rep.candidates, 0);
        assert_int_equal(test_joints(&solver), 2); /* as init left it */
        assert_int_equal(test_tasks(&solver), 0);
    }
    /* the controller: the cycle ends with SBIK_ERR_STATE, nothing actuated;
     * a run ends there too */
    solver_setup(&solver);
    solver_setup(&other_solver);
    assert_int_equal(sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.001), update_inits,
                                          actuate_reenters, NULL),
                     SBIK_OK);
    sbik_rate_tick tick;
    memset(&tick, 0, sizeof tick);
    update_calls = actuate_calls = 0;
    reenter_in = 0;
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_ERR_STATE);
    assert_int_equal(init_count, SBIK_OK);
    assert_int_equal(update_calls, 1);
    assert_int_equal(actuate_calls, 0);
    sbik_controller_info info = test_controller_info(&ctl);
    assert_true(info.dt == SBIK_R(0.002) && info.failures == 0); /* as init made it */
    assert_int_equal(sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.001), update_inits,
                                          actuate_reenters, NULL),
                     SBIK_OK);
    assert_int_equal(sbik_rate_init(&other_rate, &rate_cfg), SBIK_OK);
    update_calls = 0;
    assert_int_equal(sbik_controller_run(&ctl, &other_rate, 5), SBIK_ERR_STATE);
    assert_int_equal(update_calls, 1);
    /* the runner: the run ends with SBIK_ERR_STATE, its statistics fresh */
    sbik_port_virtual_set_ns(1000);
    assert_int_equal(sbik_rate_init(&rate, &rate_cfg), SBIK_OK);
    cycle_calls = 0;
    assert_int_equal(sbik_rate_run(&rate, 5, cycle_inits, NULL, NULL), SBIK_ERR_STATE);
    assert_int_equal(init_count, SBIK_OK);
    assert_int_equal(cycle_calls, 1);
    sbik_rate_stats stats;
    assert_int_equal(sbik_rate_get_stats(&rate, &stats), SBIK_OK);
    assert_true(stats.cycles == 0 && stats.outcome == SBIK_RATE_NOT_RUN);
    /* and it runs again */
    assert_int_equal(sbik_rate_run(&rate, 2, cycle_nothing, NULL, NULL), SBIK_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_public_function_has_its_caller),
        cmocka_unit_test(test_solver_writers_refused_from_its_trace),
        cmocka_unit_test(test_controller_writers_refused_from_its_callbacks),
        cmocka_unit_test(test_runner_writers_refused_from_its_callbacks),
        cmocka_unit_test(test_init_from_inside_ends_the_running_call),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
