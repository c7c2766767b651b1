/*
 * warm.c - sbik-bench --path67 PERIODS MODE: one 6-row pose task (the
 * arm7 scenario's Jacobian) along a smooth joint path, at 1 kHz, with the
 * warm start of the task's pseudoinverse off, on, or both side by side.
 * "both" prints the largest difference of the two commands relative to
 * their size, every 10^5 periods and at the end, so that a drift of the
 * kept factor over a long run shows; valgrind is not needed:
 *
 *   build/sbik-bench --path67 1000000 both
 *
 * Per-period instruction counts: valgrind --tool=callgrind
 * --toggle-collect=sbik_solver_step_abi build/sbik-bench --path67 1000 warm
 * (and cold), total / 1000.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "scenarios.h"
#include "warm.h"

static sbik_solver path_solver[2];

/* The arm7 geometry (scenarios.c's setup_arm7) at time t along a slow
 * sinusoidal path through its bent posture. */
static void path_jacobian(double t, sbik_real *J)
{
    static const double qdeg[BENCH_ARM7_DOF] = {10, 40, -20, -70, 30, 50, 15};
    static const double alphadeg[BENCH_ARM7_DOF] = {-90, 90, 90, -90, -90, 90, 0};
    static const double dm[BENCH_ARM7_DOF] = {0.34, 0, 0.40, 0, 0.40, 0, 0.126};
    sbik_real a[BENCH_ARM7_DOF], d[BENCH_ARM7_DOF], alpha[BENCH_ARM7_DOF], q[BENCH_ARM7_DOF];
    for (int i = 0; i < BENCH_ARM7_DOF; i++) {
        a[i] = 0;
        d[i] = (sbik_real)dm[i];
        alpha[i] = BENCH_DEG(alphadeg[i]);
        q[i] = BENCH_DEG(qdeg[i] + 25.0 * sin(0.5 * t + 0.7 * i));
    }
    bench_dh_jacobian(BENCH_ARM7_DOF, a, d, alpha, q, J);
}

static int path_setup(sbik_solver *s, int warm)
{
    if (SBIK_FAILED(sbik_solver_init(s, BENCH_ARM7_DOF, NULL))) return 1;
    if (SBIK_FAILED(sbik_solver_add_equality(s, 6, SBIK_R(1.0), NULL))) return 1;
    if (SBIK_FAILED(sbik_solver_set_safety(s, 0))) return 1;
    return SBIK_FAILED(sbik_solver_set_warm_start(s, warm));
}

int bench_path67(long periods, const char *mode)
{
    int both = strcmp(mode, "both") == 0, warm = strcmp(mode, "warm") == 0;
    if (!both && !warm && strcmp(mode, "cold") != 0) return 1;
    int nsolvers = both ? 2 : 1;
    for (int k = 0; k < nsolvers; k++) {
        if (path_setup(&path_solver[k], both ? k : warm)) return 1;
    }
    static const sbik_real err[6] = {SBIK_R(0.002), SBIK_R(-0.001), SBIK_R(0.003),
                                     SBIK_R(0.005), SBIK_R(-0.002), SBIK_R(0.001)};
    sbik_real J[6 * BENCH_ARM7_DOF], qdot[2][BENCH_ARM7_DOF];
    double worst = 0;
    for (long p = 0; p < periods; p++) {
        path_jacobian(0.001 * (double)p, J);
        for (int k = 0; k < nsolvers; k++) {
            if (SBIK_FAILED(sbik_solver_feed_equality(&path_solver[k], 0, J, err, NULL))) return 1;
            if (SBIK_FAILED(sbik_solver_step(&path_solver[k], SBIK_R(0.001), qdot[k], NULL))) {
                return 1;
            }
        }
        if (!both) continue;
        double size = 0, diff = 0;
        for (int i = 0; i < BENCH_ARM7_DOF; i++) {
            size = fmax(size, fabs((double)qdot[0][i]));
            diff = fmax(diff, fabs((double)qdot[0][i] - (double)qdot[1][i]));
        }
        worst = fmax(worst, diff / (size > 0 ? size : 1));
        if ((p + 1) % 100000 == 0 || p + 1 == periods) {
            printf("path67: %ld periods, largest |warm - cold| / |cold| = %.3g (%.1f eps)\n", p + 1,
                   worst, worst / (double)SBIK_REAL_EPSILON);
        }
    }
    /* the SVD's accuracy on this path (condition ~10) is well inside 1e4 eps */
    return both && worst > 1e4 * (double)SBIK_REAL_EPSILON;
}
