/*
 * panda_long.c - make test-long: 10^6 periods of the Panda (tools/gym/panda.c)
 * in its smooth configuration (safety, speed, acceleration and jerk
 * limits, continuity), driven by the controller on the runner over a
 * virtual-time port defined here (the clock moves only when a wait or a
 * cycle moves it), with random flange targets, random jumps of the
 * obstacle, cycles that fail (an update that refuses, a NaN fed) and
 * stalls that trip the watchdog. Checked on every period actuated:
 *   - every command and reference finite;
 *   - no bound violated: joint positions within their limits and speeds
 *     within theirs always (the stops included), and every task-space set
 *     (clearances, table, cone) that a good step starts inside and keeps
 *     valid stays inside to first order, the promise of reference §6 and
 *     §11.3: sigma + dt J qdot, with the J the step was fed, within the
 *     bound up to rounding and the validity slack (an obstacle jump may put
 *     the arm inside it: the check resumes once the task is back in its
 *     set). The true sigma after the step is printed, not held to the
 *     bound: it differs from the first-order one by the chain's curvature
 *     times (dt qdot)^2 / 2 (at most CURVE_TOL here);
 *   - no acceleration over a limit unless the step reports
 *     SBIK_MOTION_OVERRIDE;
 *   - every failed cycle and every period of a stop commands zero or a
 *     ramp toward zero: each joint no faster than before, of the same sign,
 *     down by at most its acceleration limit times dt.
 * Prints one summary line; exits 1 on the first broken promise (and says
 * which), 0 otherwise. Usage: panda_long [PERIODS] [SEED] (10^6 and 22 by
 * default).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sbik/sbik.h"
#include "../../port/virtual/sbik_port_virtual.h"
#include "../../tools/gym/panda.h"
#include "../support/sbik_test_common.h"

#define EPS ((double)SBIK_REAL_EPSILON)
/* the default validity slack (sbik_settings_default): a rate within it of a
 * bound counts as on it */
#ifdef SBIK_USE_FLOAT
#define VTOL 1e-5
#else
#define VTOL 1e-9
#endif
/* m or rad: the second-order term above, with a factor of ten to spare */
#define CURVE_TOL 1e-4


/* ---- the run ---- */
static panda_world world;
static sbik_chain chain, observer;
static sbik_solver solver;
static sbik_controller ctl;
static sbik_rate rate;
static test_rng rng;

static long periods, target_changes, jumps, failed_cycles, watchdog_stops, overrides, stop_periods;
static long bound_checks, stall_left;
static long next_target, next_jump;
static uint64_t seed = 22; /* the default run's */
static int failing;
static double worst_over_unflagged, worst_first_order, worst_curved, worst_joint;
static sbik_real prev_qdot[PANDA_DOF];
static sbik_real before_qdot[PANDA_DOF]; /* the command before prev_qdot */
static sbik_real sigma_before[PANDA_TASKS], J_before[PANDA_TASKS][PANDA_DOF];
static int inside_before[PANDA_TASKS];

static void broken(const char *what, int joint)
{
    printf("test-long (%s, seed %llu): BROKEN at period %ld, joint/task %d: %s\n",
           sizeof(sbik_real) == 4 ? "float" : "double", (unsigned long long)seed, periods, joint,
           what);
    exit(1);
}

/* The task-space set tasks' values and Jacobians at q, evaluated as
 * panda_feed does (on an observer chain, the obstacle now). */
static void observe(const sbik_real *q, sbik_real *sigma, sbik_real J[][PANDA_DOF])
{
    sbik_real Jt[PANDA_DOF];
    sbik_status st = sbik_chain_update(&observer, q);
    for (int i = 0; i < PANDA_CAPSULES && st == SBIK_OK; i++)
        st = sbik_chain_eval_clearance(&observer, &world.capsule[i], &world.obstacle,
                                       &sigma[PANDA_TASK_FOREARM + i],
                                       J ? J[PANDA_TASK_FOREARM + i] : Jt, NULL);
    if (st == SBIK_OK)
        st = sbik_chain_eval_height(&observer, &world.capsule[1], world.table_normal,
                                    &sigma[PANDA_TASK_TABLE], J ? J[PANDA_TASK_TABLE] : Jt);
    if (st == SBIK_OK)
        st = sbik_chain_eval_pointing(&observer, PANDA_DOF + 1, world.tool_axis, world.cone_dir,
                                      &sigma[PANDA_TASK_CONE], J ? J[PANDA_TASK_CONE] : Jt);
    if (st != SBIK_OK) broken("observe", st);
}

static int in_set(int t, sbik_real s)
{
    sbik_real lo, hi, alo, ahi;
    panda_task_bounds(&world, t, &lo, &hi, &alo, &ahi);
    return s >= lo && s <= hi;
}

static double outside_by(int t, sbik_real s)
{
    sbik_real lo, hi, alo, ahi;
    panda_task_bounds(&world, t, &lo, &hi, &alo, &ahi);
    return s < lo ? (double)(lo - s) : s > hi ? (double)(s - hi) : 0;
}

static void new_target(void)
{
    world.wp_p[0][0] = world.wp_p[1][0] = (sbik_real)test_rng_range(&rng, 0.25, 0.6);
    world.wp_p[0][1] = world.wp_p[1][1] = (sbik_real)test_rng_range(&rng, -0.35, 0.35);
    world.wp_p[0][2] = world.wp_p[1][2] = (sbik_real)test_rng_range(&rng, 0.15, 0.65);
    world.wp_yaw[0] = world.wp_yaw[1] = (sbik_real)test_rng_range(&rng, -2.0, 2.0);
    world.wp_tilt[0] = world.wp_tilt[1] = (sbik_real)test_rng_range(&rng, -0.6, 0.6);
    next_target = periods + 200 + (long)(test_rng_uniform(&rng) * 1800);
    target_changes++;
}

static void new_obstacle(void)
{
    world.obstacle.centre[0] = (sbik_real)test_rng_range(&rng, 0.3, 0.7);
    world.obstacle.centre[1] = (sbik_real)test_rng_range(&rng, -0.4, 0.4);
    world.obstacle.centre[2] = (sbik_real)test_rng_range(&rng, 0.1, 0.6);
    next_jump = periods + 300 + (long)(test_rng_uniform(&rng) * 2700);
    jumps++;
}

static sbik_status update(void *user, sbik_solver *s, const sbik_real *q,
                          const sbik_rate_tick *tick)
{
    (void)user;
    (void)tick;
    if (periods >= next_target) new_target();
    if (periods >= next_jump) new_obstacle();
    if (stall_left > 0) { /* an overrunning cycle: the watchdog counts it */
        sbik_port_virtual_advance_ns(1500000u);
        stall_left--;
    } else if (test_rng_uniform(&rng) < 2e-5) {
        stall_left = 3;
    }
    observe(q, sigma_before, J_before);
    for (int t = 0; t < PANDA_TASKS; t++) inside_before[t] = in_set(t, sigma_before[t]);
    double u = test_rng_uniform(&rng);
    failing = u < 1e-3;
    if (failing) return SBIK_ERR_MISSING_DATA;
    sbik_status st = panda_feed(&world, &chain, s, q, (sbik_real)periods * PANDA_DT);
    if (st == SBIK_OK && u < 1.5e-3) { /* a NaN fed: the step refuses */
        const sbik_real J[PANDA_DOF] = {0};
        failing = 1;
        st = sbik_solver_feed(s, PANDA_TASK_TABLE, J, &(sbik_real){(sbik_real)NAN}, NULL);
        if (st != SBIK_ERR_NONFINITE) broken("a NaN feed was not refused", -1);
        return SBIK_OK; /* the update succeeded; the step must refuse */
    }
    return st;
}

/* A stop's period: every joint toward zero by at most its limit. */
static void check_toward_zero(const sbik_real *qdot, const char *what)
{
    for (int i = 0; i < PANDA_DOF; i++) {
        double now = (double)qdot[i], was = (double)prev_qdot[i];
        if (!(fabs(now) <= fabs(was)) || now * was < 0) broken(what, i);
        if (!(fabs(was) - fabs(now) <=
              (double)world.qddmax[i] * (double)PANDA_DT * (1 + 1e3 * EPS)))
            broken("a stop decelerated over the limit", i);
    }
}

static void actuate(void *user, int n, const sbik_real *q_des, const sbik_real *qdot)
{
    (void)user;
    const sbik_controller_info info = test_controller_info(&ctl);
    const int stopping = info.safe_stops > watchdog_stops;
    if (n != PANDA_DOF) broken("actuated another number of joints", n);
    if (!test_all_finite(n, qdot) || !test_all_finite(n, q_des)) broken("non-finite command", -1);
    for (int i = 0; i < n; i++) {
        /* a joint limit's row is linear and its braking bound exact: the
         * reference stays inside up to the rounding the braking bound's
         * test allows, 4 eps (|sigma| + |bound|) (motion.c: rounding never
         * reads as a conflict; 3e-6 rad at 3 rad in float) */
        const double big = fmax(fabs((double)world.qmin[i]), fabs((double)world.qmax[i]));
        const sbik_real tol = (sbik_real)(16 * EPS * (1 + big));
        if (!(q_des[i] >= world.qmin[i] - tol && q_des[i] <= world.qmax[i] + tol))
            broken("joint outside its limits", i);
        worst_joint = fmax(worst_joint, fmax((double)(world.qmin[i] - q_des[i]),
                                             (double)(q_des[i] - world.qmax[i])));
        if (!(fabs((double)qdot[i]) <= (double)world.qdmax[i] * (1 + 16 * EPS)))
            broken("joint over its speed limit", i);
    }
    if (stopping) {
        stop_periods++;
        check_toward_zero(qdot, "the watchdog's stop did not ramp toward zero");
    } else if (SBIK_FAILED(info.last_status)) {
        if (!failing) broken("a cycle failed that was not made to", info.last_status);
        failed_cycles++;
        check_toward_zero(qdot, "a failed cycle did not command zero or a ramp to it");
    } else {
        const unsigned acted = info.report.motion.acted;
        if (failing) broken("a cycle made to fail succeeded", -1);
        if (acted & SBIK_MOTION_OVERRIDE) overrides++;
        for (int i = 0; i < n; i++) {
            double change = fabs((double)qdot[i] - (double)prev_qdot[i]);
            /* the rounding the rules allow themselves (motion.c's
             * accel_floor: 4 eps (|prev| + |base| + |target|)): the jerk
             * rule's base, 2 prev - before, carries the previous period's
             * acceleration, itself within q̈max dt up to its own rounding */
            double allowed = (double)world.qddmax[i] * (double)PANDA_DT +
                             4 * EPS *
                                 (fabs((double)qdot[i]) + 2 * fabs((double)prev_qdot[i]) +
                                  fabs((double)before_qdot[i]));
            if (change > allowed && !(acted & SBIK_MOTION_OVERRIDE)) {
                if (change / allowed > worst_over_unflagged)
                    worst_over_unflagged = change / allowed;
                broken("acceleration over its limit without SBIK_MOTION_OVERRIDE", i);
            }
        }
        /* the task-space sets a good step kept valid, from inside */
        sbik_real sigma[PANDA_TASKS];
        observe(q_des, sigma, NULL);
        for (int t = PANDA_TASK_FOREARM; t <= PANDA_TASK_CONE; t++) {
            if (!inside_before[t] || ((info.report.violated >> t) & 1u)) continue;
            double along = 0, size = 0;
            for (int i = 0; i < n; i++) {
                along += (double)J_before[t][i] * (double)qdot[i];
                size += fabs((double)J_before[t][i] * (double)qdot[i]);
            }
            double dt = (double)PANDA_DT, s0 = (double)sigma_before[t];
            double first = outside_by(t, (sbik_real)(s0 + dt * along));
            double slack = VTOL * dt + 64 * EPS * (fabs(s0) + 1 + dt * size);
            double curved = outside_by(t, sigma[t]);
            bound_checks++;
            if (first > worst_first_order) worst_first_order = first;
            if (curved > worst_curved) worst_curved = curved;
            if (first > slack) broken("a task-space bound crossed to first order", t);
            if (curved > CURVE_TOL) broken("a task-space bound crossed beyond the curvature", t);
        }
    }
    memcpy(before_qdot, prev_qdot, sizeof before_qdot);
    memcpy(prev_qdot, qdot, sizeof prev_qdot);
    periods++;
}

int main(int argc, char **argv)
{
    long want = argc > 1 ? atol(argv[1]) : 1000000;
    if (argc > 2) seed = (uint64_t)atoll(argv[2]);
    sbik_rate_config cfg = {1000000u, SBIK_OVERRUN_SKIP, 3};
    sbik_real q0[PANDA_DOF];
    test_rng_seed(&rng, seed);
    sbik_port_virtual_set_ns(1000000u);
    if (panda_setup(&world, &chain, &solver, GYM_MODE_SMOOTH) != SBIK_OK) broken("setup", -1);
    sbik_joint_spec joints[PANDA_DOF];
    memcpy(joints, world.joint, sizeof joints);
    world.desc.joint = joints;
    if (sbik_chain_init(&observer, &world.desc) != SBIK_OK) broken("observer", -1);
    world.waypoints = 2; /* a path that holds one point: the random targets */
    world.wp_t[0] = 0;
    world.wp_t[1] = (sbik_real)1e9;
    new_target();
    new_obstacle();
    target_changes = jumps = 0;
    panda_initial_q(&world, q0);
    if (sbik_controller_init(&ctl, &solver, q0, PANDA_DT, update, actuate, NULL) != SBIK_OK)
        broken("controller", -1);
    while (periods < want) {
        if (sbik_rate_init(&rate, &cfg) != SBIK_OK) broken("rate", -1);
        sbik_status st = sbik_controller_run(&ctl, &rate, (uint64_t)(want - periods));
        if (st != SBIK_OK) broken("the run's status", st);
        if (test_controller_info(&ctl).safe_stops > watchdog_stops) {
            /* the watchdog's stop ramped to rest: go on from there */
            watchdog_stops = test_controller_info(&ctl).safe_stops;
            for (int i = 0; i < PANDA_DOF; i++)
                if (prev_qdot[i] != 0) broken("the watchdog's stop ended moving", i);
            stall_left = 0;
        } else if (periods < want) {
            broken("the run returned early", -1);
        }
    }
    printf(
        "test-long (%s, seed %llu): %ld periods: %ld targets, %ld obstacle jumps, %ld failed cycles, "
        "%ld watchdog stops (%ld stop periods), %ld overrides, %ld bound checks (largest "
        "excess %.3g to first order, %.3g with the curvature; joints %.3g rad), "
        "no broken promise\n",
        sizeof(sbik_real) == 4 ? "float" : "double", (unsigned long long)seed, periods,
        target_changes, jumps, failed_cycles, watchdog_stops, stop_periods, overrides, bound_checks,
        worst_first_order, worst_curved, worst_joint > 0 ? worst_joint : 0.0);
    return 0;
}
