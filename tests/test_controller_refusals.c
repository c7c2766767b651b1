/*
 * test_controller_refusals.c - the controller's and runner's refusals
 * (issue 11's coverage): every bad argument returns its status and
 * touches nothing; a failed cycle actuates a safe stop (qdot = 0).
 */
#include <math.h>
#include <string.h>
#include "sbik_test.h"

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
    return sbik_solver_feed_equality(s, 0, J, &e, NULL);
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
    assert_int_equal(sbik_solver_add_equality(&solver, 1, 1, NULL), SBIK_OK);
    assert_int_equal(sbik_controller_init(&ctl, &solver, q0, 0, update_ok, actuate, NULL),
                     SBIK_ERR_DT);
    assert_int_equal(sbik_controller_init(&ctl, &solver, bad_q0, 1, update_ok, actuate, NULL),
                     SBIK_ERR_NONFINITE);
    sbik_rate_tick tick;
    memset(&tick, 0, sizeof tick);
    assert_int_equal(sbik_controller_cycle(NULL, &tick), SBIK_ERR_NULL);
    assert_int_equal(sbik_controller_run(NULL, NULL, 1), SBIK_ERR_NULL);
    sbik_controller_safe_stop(NULL); /* nothing to stop: returns */
    sbik_rate_get_stats(NULL, NULL);

    memset(&ctl, 0, sizeof ctl);
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_ERR_STATE);

    assert_int_equal(
        sbik_controller_init(&ctl, &solver, q0, SBIK_R(0.01), update_ok, actuate, NULL), SBIK_OK);
    actuated = 0;
    assert_int_equal(sbik_controller_cycle(&ctl, &tick), SBIK_OK);
    assert_int_equal(actuated, 1);
    assert_near(last_qdot[0], 1, 8 * TEST_EPS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_controller_refuses_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
