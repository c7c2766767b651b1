/*
 * The minimal planar user of issue 19 (make flash): a 4-joint arm with its
 * joint limits, one set-based task and one 2-row equality task, stepped
 * once per period. Built for the Cortex-M4F with the gym's limits and
 * linked with --gc-sections, so the image holds exactly what such a
 * program needs of sbik. FLASH_STAGE names one optional stage to enable on
 * top (motion, warm, method, blocked): the difference is what the stage
 * costs.
 */
#include <math.h>

#include "sbik/sbik.h"

#define N 4

static sbik_solver solver;
/* volatile: the inputs come from outside, so nothing is folded away */
static volatile sbik_real sensor[N + 4];
static volatile sbik_real command[N];
static volatile int failed;

static void enable_stage(void)
{
#if defined(FLASH_STAGE_MOTION)
    sbik_motion_settings motion;
    static const sbik_real qddmax[N] = {10, 10, 10, 10};
    sbik_motion_settings_default(&motion);
    motion.qddmax = qddmax;
    failed |= sbik_solver_enable_motion(&solver, &motion) != SBIK_OK;
#elif defined(FLASH_STAGE_WARM)
    sbik_warm_settings warm;
    sbik_warm_settings_default(&warm);
    failed |= sbik_solver_enable_warm_start(&solver, &warm) != SBIK_OK;
#elif defined(FLASH_STAGE_METHOD)
    /* issue 20's lexicographic mode with the bounded search (any settings
     * link the same: one call installs every rule the settings may name) */
    sbik_method_settings method;
    sbik_method_settings_default(&method);
    method.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
    method.selection = SBIK_SELECTION_ERRORS;
    method.search = SBIK_SEARCH_BOUNDED;
    failed |= sbik_solver_enable_method(&solver, &method) != SBIK_OK;
#elif defined(FLASH_STAGE_BLOCKED)
    sbik_blocked_settings blocked;
    sbik_blocked_settings_default(&blocked);
    failed |= sbik_solver_enable_blocked(&solver, &blocked) != SBIK_OK;
#endif
}

int main(void)
{
    static const sbik_real qmin[N] = {-2, -2, -2, -2}, qmax[N] = {2, 2, 2, 2};
    const sbik_task_spec clearance = {SBIK_TASK_SET,
                                      1,
                                      1,
                                      SBIK_R(0.1),
                                      (sbik_real)INFINITY,
                                      SBIK_R(0.15),
                                      (sbik_real)INFINITY,
                                      0,
                                      SBIK_INCLUSION_DEFAULT};
    const sbik_task_spec hand = {.kind = SBIK_TASK_EQUALITY, .rows = 2, .gain = 1};
    int first = 0, set = 0, eq = 0;
    if (sbik_solver_init(&solver, N, NULL) != SBIK_OK) return 1;
    failed |= sbik_solver_add_joint_limits(&solver, qmin, qmax, SBIK_R(0.1), 1, 0, &first) != 0;
    failed |= sbik_solver_add_task(&solver, &clearance, &set) != SBIK_OK;
    failed |= sbik_solver_add_task(&solver, &hand, &eq) != SBIK_OK;
    enable_stage();
    for (;;) {
        sbik_real q[N], J[2 * N], e[2], qdot[N], sigma = sensor[N];
        for (int i = 0; i < N; i++) q[i] = sensor[i];
        for (int i = 0; i < 2 * N; i++) J[i] = sensor[i % (N + 4)];
        e[0] = sensor[N + 1];
        e[1] = sensor[N + 2];
        failed |= sbik_solver_feed_joint_limits(&solver, first, q) != SBIK_OK;
        failed |= sbik_solver_feed(&solver, set, J, &sigma, NULL) != SBIK_OK;
        failed |= sbik_solver_feed(&solver, eq, J, e, NULL) != SBIK_OK;
        if (sbik_solver_step(&solver, SBIK_R(0.001), qdot, NULL) < 0) failed = 1;
        for (int i = 0; i < N; i++) command[i] = qdot[i];
    }
}
