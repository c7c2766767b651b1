/*
 * The Panda user of issue 19 (make flash): the arm from its emitted C table
 * (sbik-kin --emit-c, no parser), its joint limits, the hand's position and
 * orientation, a clearance from one obstacle, stepped once per period.
 * Built for the Cortex-M4F with 7 joints and linked with --gc-sections.
 * FLASH_STAGE_METHOD enables issue 20's method stage on top (the
 * lexicographic mode with the bounded search), whose walk is specialised
 * for 7 joints here (and for 4, which the configuration specialises too).
 */
#include <math.h>

#include "sbik/sbik.h"

#define N 7

extern const sbik_chain_desc panda;

static sbik_solver solver;
static sbik_chain chain;
static volatile sbik_real sensor[N + 6];
static volatile sbik_real command[N];
static volatile int failed;

int main(void)
{
    const sbik_task_spec clearance = {SBIK_TASK_SET,
                                      1,
                                      1,
                                      SBIK_R(0.05),
                                      (sbik_real)INFINITY,
                                      SBIK_R(0.1),
                                      (sbik_real)INFINITY,
                                      0,
                                      SBIK_INCLUSION_DEFAULT};
    const sbik_task_spec position = {.kind = SBIK_TASK_EQUALITY, .rows = 3, .gain = 1};
    const sbik_task_spec orientation = {.kind = SBIK_TASK_EQUALITY, .rows = 3, .gain = 1};
    const sbik_capsule forearm = {5, {0, 0, SBIK_R(-0.25)}, {0, 0, 0}, SBIK_R(0.07)};
    const sbik_real tip[3] = {0, 0, 0};
    int first = 0, away = 0, at = 0, facing = 0;
    if (sbik_chain_init(&chain, &panda) != SBIK_OK) return 1;
    if (sbik_solver_init(&solver, N, NULL) != SBIK_OK) return 1;
    failed |= sbik_chain_add_joint_limits(&solver, &chain, SBIK_R(0.1), 1, 0, &first) != 0;
    failed |= sbik_solver_add_task(&solver, &clearance, &away) != SBIK_OK;
    failed |= sbik_solver_add_task(&solver, &position, &at) != SBIK_OK;
    failed |= sbik_solver_add_task(&solver, &orientation, &facing) != SBIK_OK;
#if defined(FLASH_STAGE_METHOD)
    sbik_method_settings method;
    sbik_method_settings_default(&method);
    method.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
    method.selection = SBIK_SELECTION_ERRORS;
    method.search = SBIK_SEARCH_BOUNDED;
    failed |= sbik_solver_enable_method(&solver, &method) != SBIK_OK;
#endif
    for (;;) {
        sbik_real q[N], qdot[N], p_des[3], R_des[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        sbik_sphere obstacle = {{0, 0, 0}, SBIK_R(0.1), {0, 0, 0}};
        for (int i = 0; i < N; i++) q[i] = sensor[i];
        for (int k = 0; k < 3; k++) {
            p_des[k] = sensor[N + k];
            obstacle.centre[k] = sensor[N + 3 + k];
        }
        failed |= sbik_chain_update(&chain, q) != SBIK_OK;
        failed |= sbik_solver_feed_joint_limits(&solver, first, q) != SBIK_OK;
        failed |= sbik_chain_feed_clearance(&solver, away, &chain, &forearm, &obstacle) != SBIK_OK;
        failed |= sbik_chain_feed_position(&solver, at, &chain, N + 1, tip, 7u, p_des, NULL) != 0;
        failed |= sbik_chain_feed_orientation(&solver, facing, &chain, N + 1, R_des, NULL) != 0;
        if (sbik_solver_step(&solver, SBIK_R(0.001), qdot, NULL) < 0) failed = 1;
        for (int i = 0; i < N; i++) command[i] = qdot[i];
    }
}
