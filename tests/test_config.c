/*
 * test_config.c - the compile-time configuration (sbik_config.h, issue 2):
 * the limits agree with each other and with the documented bounds,
 * and the scalar type is the one the build folder says (so that `make test`
 * really runs a float build). mk/linalg_tests.mk checks that contradictory
 * limits stop the build.
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include "support/sbik_test.h"

static void test_config_limits_are_consistent(void **state)
{
    (void)state;
    assert_true(SBIK_MAX_JOINTS >= 1);
    assert_true(SBIK_MAX_TASKS >= 1 && SBIK_MAX_TASKS <= 32);
    assert_true(SBIK_MAX_TASK_ROWS >= 1);
    /* reference §5 / issue 2: K at most 16 and never more than the tasks */
    assert_true(SBIK_MAX_ENUMERATED >= 0 && SBIK_MAX_ENUMERATED <= 16);
    assert_true(SBIK_MAX_ENUMERATED <= SBIK_MAX_TASKS);
    assert_true(SBIK_MAX_STACK_ROWS >= SBIK_MAX_TASK_ROWS);
    assert_true(SBIK_SVD_MAX_SWEEPS >= 1);
    /* the SVD takes any stacked Jacobian (rows x joints) and its transpose */
    assert_true(SBIK_SVD_MAX_ROWS >= SBIK_MAX_STACK_ROWS);
    assert_true(SBIK_SVD_MAX_ROWS >= SBIK_MAX_JOINTS);
    assert_true(SBIK_SVD_MAX_COLS >= SBIK_MAX_JOINTS);
    /* the SVD scratch holds a full matrix of the caps */
    assert_true(sizeof(((sbik_svd_work *)0)->w) >=
                sizeof(sbik_real) * (size_t)(SBIK_SVD_MAX_ROWS * SBIK_SVD_MAX_COLS));
    print_message("limits: joints %d, tasks %d, rows/task %d, stack rows %d, K %d, sweeps %d; "
                  "sizeof(sbik_svd_work) = %zu bytes\n",
                  SBIK_MAX_JOINTS, SBIK_MAX_TASKS, SBIK_MAX_TASK_ROWS, SBIK_MAX_STACK_ROWS,
                  SBIK_MAX_ENUMERATED, SBIK_SVD_MAX_SWEEPS, sizeof(sbik_svd_work));
}

static void test_config_scalar_matches_build(void **state)
{
    (void)state;
    const char *build = getenv("SBIK_BUILD");
    int want_float = build && strstr(build, "float") != NULL;
#ifdef SBIK_USE_FLOAT
    assert_true(sizeof(sbik_real) == sizeof(float));
    assert_true(SBIK_REAL_EPSILON == FLT_EPSILON);
    assert_true(want_float || !build);
#else
    assert_true(sizeof(sbik_real) == sizeof(double));
    assert_true(SBIK_REAL_EPSILON == DBL_EPSILON);
    assert_false(want_float);
#endif
    /* literals have the scalar's type */
    assert_true(sizeof(SBIK_R(0.1)) == sizeof(sbik_real));
    sbik_real one = 1;
    assert_true(one + SBIK_REAL_EPSILON > one);
    assert_true(one + SBIK_REAL_EPSILON / 2 == one);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_limits_are_consistent),
        cmocka_unit_test(test_config_scalar_matches_build),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
