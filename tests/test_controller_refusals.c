/*
 * test_controller_refusals.c - the controller's and runner's refusals
 * (issue 11's coverage): every bad argument returns its status and
 * touches nothing; a failed cycle actuates a safe stop (qdot = 0).
 */
#include <math.h>
#include <string.h>
#include "sbik_test.h"
#include "controller_internal.h"

static sbik_solver solver;
static int actuated;
static sbik_real last_qdot[SBIK_MAX_JOINTS];

static sbik_status update_ok(void *user, sbik_solver *s, const sbik_real *q_des,
                             const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    const sbik_real J[2] = {1, 0}, e = 1;
    (void)q_des;
    return sbik_solver_feed(s, 0, J, &e, NULL);
}

static void actuate(void *user, int n, const sbik_real *q_des, const sbik_real *qdot)
{
    (void)user;
    (void)q_des;
    actuated++;
    memcpy(last_qdot, qdot, (size_t)n * sizeof *qdot);
}

static void test_controller_refuses_bad_arguments(void **state)
{
    (void)state;
    sbik_controller ctl;
    static sbik_solver blank;
    const sbik_real q0[2] = {0, 0}, bad_q0[2] = {0, NAN};
    assert_int_equal(sbik_controller_init(NULL, &solver, q0, 1, update_ok, actuate, NULL),
                     SBIK_ERR_NULL);
    assert_int_equal(sbik_controller_init(&ctl, &blank, q0, 1, update_ok, actuate, NULL),
                     SBIK_ERR_STATE);
    assert_int_equal(sbik_solver_init(&solver, 2, NULL), SBIK_OK);
    assert_int_equal(
        sbik_solver_add_task(
            &solver, &(sbik_task_spec){.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1}, NULL),
        SBIK_OK);
    assert_int_equal(sbik_controller_init(&ctl, &solver, q0, 0, update_ok, actuate, NULL),
                     SBIK_ERR_DT);
    assert_int_equal(sbik_controller_init(&ctl, &solver, bad_q0, 1, update_ok, actuate, NULL),
                     SBIK_ERR_NONFINITE);
    sbik_rate_tick tick;
    memset(&tick, 0, sizeof tick);
    assert_int_equal(sbik_controller_cycle(NULL, &tick), SBIK_ERR_NULL);
    assert_int_equal(sbik_controller_run(NULL, NULL, 1), SBIK_ERR_NULL);
    assert_int_equal(sbik_controller_safe_stop(NULL), SBIK_ERR_NULL); /* nothing to stop */
    assert_int_equal(sbik_rate_get_stats(NULL, NULL), SBIK_ERR_NULL);

    memset(&ctl, 0, sizeof ctl);
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_ERR_STATE);

    assert_int_equal(
        sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.01), update_ok, actuate, NULL), SBIK_OK);
    actuated = 0;
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_OK);
    assert_int_equal(actuated, 1);
    assert_near(last_qdot[0], 1, 8 * TEST_EPS);
}

static sbik_status update_refused(void *user, sbik_solver *s, const sbik_real *q_des,
                                  const sbik_rate_tick *tick)
{
    (void)user;
    (void)s;
    (void)q_des;
    (void)tick;
    return SBIK_ERR_MISSING_DATA;
}

/* A 2-joint solver with one 1-row equality task and a controller on it. */
static void ready_controller(sbik_controller *ctl)
{
    const sbik_real q0[2] = {SBIK_R(0.1), SBIK_R(-0.2)};
    memset(ctl, 0, sizeof *ctl); /* padding too: the tests compare whole copies */
    assert_int_equal(sbik_solver_init(&solver, 2, NULL), SBIK_OK);
    assert_int_equal(
        sbik_solver_add_task(
            &solver, &(sbik_task_spec){.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1}, NULL),
        SBIK_OK);
    assert_int_equal(sbik_controller_init(ctl, &solver, q0, SBIK_R(0.01), update_ok, actuate, NULL),
                     SBIK_OK);
}

/* sbik_rate.h: every missing argument is SBIK_ERR_NULL; dt by the status
 * rule (reference §7): NaN or Inf SBIK_ERR_NONFINITE, <= 0 SBIK_ERR_DT, and
 * SBIK_ERR_RANGE where its nanoseconds do not fit the runner's periods
 * (above SBIK_RATE_MAX_PERIOD_NS, 1e20 s was accepted and its conversion
 * to uint64_t undefined, or below half a nanosecond); a non-finite q0
 * SBIK_ERR_NONFINITE, one above SBIK_INPUT_MAX SBIK_ERR_RANGE; none of them
 * writes a byte of the controller. */
static void test_controller_init_refusals_write_nothing(void **state)
{
    (void)state;
    sbik_controller ctl;
    const sbik_real q0[2] = {0, 0}, inf_q0[2] = {INFINITY, 0};
    const struct {
        sbik_real dt;
        sbik_status st;
    } bad_dt[] = {{0, SBIK_ERR_DT},
                  {-1, SBIK_ERR_DT},
                  {NAN, SBIK_ERR_NONFINITE},
                  {INFINITY, SBIK_ERR_NONFINITE},
                  {SBIK_R(1e20), SBIK_ERR_RANGE},
                  {SBIK_R(1.1) * (sbik_real)SBIK_RATE_MAX_PERIOD_NS * SBIK_R(1e-9), SBIK_ERR_RANGE},
                  {SBIK_R(4e-10), SBIK_ERR_RANGE}};
    const sbik_real far_q0[2] = {0, -4 * SBIK_INPUT_MAX};
    assert_int_equal(sbik_solver_init(&solver, 2, NULL), SBIK_OK);
    assert_int_equal(
        sbik_solver_add_task(
            &solver, &(sbik_task_spec){.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1}, NULL),
        SBIK_OK);
    test_poison(&ctl, sizeof ctl);
    assert_int_equal(sbik_controller_init(&ctl, NULL, q0, 1, update_ok, actuate, NULL),
                     SBIK_ERR_NULL);
    assert_int_equal(sbik_controller_init(&ctl, &solver, NULL, 1, update_ok, actuate, NULL),
                     SBIK_ERR_NULL);
    assert_int_equal(sbik_controller_init(&ctl, &solver, q0, 1, NULL, actuate, NULL),
                     SBIK_ERR_NULL);
    assert_int_equal(sbik_controller_init(&ctl, &solver, q0, 1, update_ok, NULL, NULL),
                     SBIK_ERR_NULL);
    for (size_t i = 0; i < sizeof bad_dt / sizeof bad_dt[0]; i++) {
        assert_int_equal(
            sbik_controller_init(&ctl, &solver, q0, bad_dt[i].dt, update_ok, actuate, NULL),
            bad_dt[i].st);
    }
    assert_int_equal(sbik_controller_init(&ctl, &solver, inf_q0, 1, update_ok, actuate, NULL),
                     SBIK_ERR_NONFINITE);
    assert_int_equal(sbik_controller_init(&ctl, &solver, far_q0, 1, update_ok, actuate, NULL),
                     SBIK_ERR_RANGE);
    assert_true(test_untouched(&ctl, sizeof ctl));
}

/* resync: NULL and non-finite inputs change nothing; q alone moves the
 * reference and keeps the command, qdot alone the reverse, and qdot
 * becomes the solver's previous command with no previous acceleration. */
static void test_controller_resync_keeps_what_it_is_not_given(void **state)
{
    (void)state;
    sbik_controller ctl;
    sbik_solver_state before, after;
    const sbik_real q[2] = {SBIK_R(0.5), SBIK_R(0.25)}, qdot[2] = {SBIK_R(0.3), SBIK_R(-0.4)};
    const sbik_real nan_q[2] = {0, NAN}, inf_qdot[2] = {INFINITY, 0};
    ready_controller(&ctl);
    assert_int_equal(sbik_controller_resync(NULL, q, qdot), SBIK_ERR_NULL);

    sbik_controller copy;
    memcpy(&copy, &ctl, sizeof ctl);
    assert_int_equal(sbik_solver_get_state(&solver, &before), SBIK_OK);
    assert_int_equal(sbik_controller_resync(&ctl, nan_q, qdot), SBIK_ERR_NONFINITE);
    assert_int_equal(sbik_controller_resync(&ctl, q, inf_qdot), SBIK_ERR_NONFINITE);
    /* inside the input range (1e300 rad/s, 1e10 in float, was accepted) */
    const sbik_real far[2] = {4 * SBIK_INPUT_MAX, 0};
    assert_int_equal(sbik_controller_resync(&ctl, q, far), SBIK_ERR_RANGE);
    assert_int_equal(sbik_controller_resync(&ctl, far, qdot), SBIK_ERR_RANGE);
    assert_memory_equal(&copy, &ctl, sizeof ctl);
    assert_int_equal(sbik_solver_get_state(&solver, &after), SBIK_OK);
    assert_memory_equal(&before, &after, sizeof before);

    sbik_controller_info was, info;
    assert_int_equal(sbik_controller_get_info(&copy, &was), SBIK_OK);
    assert_int_equal(sbik_controller_resync(&ctl, q, NULL), SBIK_OK);
    assert_int_equal(sbik_controller_get_info(&ctl, &info), SBIK_OK);
    assert_memory_equal(info.q_des, q, sizeof q);
    assert_memory_equal(info.qdot, was.qdot, 2 * sizeof(sbik_real));
    assert_int_equal(sbik_solver_get_state(&solver, &after), SBIK_OK);
    assert_memory_equal(after.qdot, before.qdot, sizeof before.qdot);

    assert_int_equal(sbik_controller_resync(&ctl, NULL, qdot), SBIK_OK);
    assert_int_equal(sbik_controller_get_info(&ctl, &info), SBIK_OK);
    assert_memory_equal(info.q_des, q, sizeof q);
    assert_memory_equal(info.qdot, qdot, sizeof qdot);
    assert_int_equal(sbik_solver_get_state(&solver, &after), SBIK_OK);
    assert_memory_equal(after.qdot, qdot, sizeof qdot);
    assert_memory_equal(after.qdot_before, qdot, sizeof qdot);
}

/* A controller never initialised, or whose solver is no longer usable,
 * is refused by every call, and nothing is actuated. */
static void test_controller_unusable_is_refused_without_actuating(void **state)
{
    (void)state;
    sbik_controller blank, ctl;
    sbik_rate_tick tick;
    const sbik_real q[2] = {0, 0};
    memset(&tick, 0, sizeof tick);
    memset(&blank, 0, sizeof blank);
    actuated = 0;
    assert_int_equal(sbik_controller_resync(&blank, q, q), SBIK_ERR_STATE);
    assert_int_equal(sbik_controller_run(&blank, NULL, 1), SBIK_ERR_STATE);
    assert_int_equal(sbik_controller_safe_stop(&blank), SBIK_ERR_STATE);
    assert_int_equal(actuated, 0);

    ready_controller(&ctl);
    assert_int_equal(sbik_controller_cycle(&ctl, NULL), SBIK_ERR_NULL);
    assert_int_equal(actuated, 0);
    /* the solver's storage wiped under the controller: its refusal passes on */
    memset(&solver, 0, sizeof solver);
    assert_int_equal(sbik_controller_resync(&ctl, q, q), SBIK_ERR_STATE);
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_ERR_STATE);
    assert_int_equal(actuated, 1); /* the stop: zeros on the controller's joints */
    assert_true(last_qdot[0] == 0 && last_qdot[1] == 0);
}

/* A refused update skips the step: its status is the cycle's, qdot = 0 is
 * actuated and the failure counted. */
static void test_controller_refused_update_stops(void **state)
{
    (void)state;
    sbik_controller ctl;
    sbik_rate_tick tick;
    memset(&tick, 0, sizeof tick);
    ready_controller(&ctl);
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_OK);
    sbik_controller_impl_of(&ctl)->update = update_refused; /* (white box: a later refusal) */
    actuated = 0;
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_ERR_MISSING_DATA);
    assert_int_equal(actuated, 1);
    assert_true(last_qdot[0] == 0 && last_qdot[1] == 0);
    sbik_controller_info info;
    assert_int_equal(sbik_controller_get_info(&ctl, &info), SBIK_OK);
    assert_int_equal((int)info.failures, 1);
    assert_int_equal(info.last_status, SBIK_ERR_MISSING_DATA);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_controller_refuses_bad_arguments),
        cmocka_unit_test(test_controller_init_refusals_write_nothing),
        cmocka_unit_test(test_controller_resync_keeps_what_it_is_not_given),
        cmocka_unit_test(test_controller_unusable_is_refused_without_actuating),
        cmocka_unit_test(test_controller_refused_update_stops),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
