/*
 * scenarios.h - the problems sbik-bench times (issue 6), shared with the
 * tests that check them (tests/test_bench_scenarios.c, test_equivalence.c).
 *
 * A scene is one fixed step: configure a solver with bench_setup, then, before
 * every sbik_solver_step, bench_feed (the step clears the fed flags). No
 * stdio, no malloc: the same code could run on a target.
 *
 *   gym-worst  docs/gym.md's arm and tasks at q = (87, 97, 87, 117) deg, the
 *              obstacle 0.32 m from the end effector along +x, a position
 *              error (-0.05, 0.02) m, no feed-forward, safety off: all six
 *              set-based tasks active, 64 candidates.
 *   arm7       a 7-joint spatial arm (standard DH, geometric Jacobian): seven
 *              active joint-limit tasks, a 6-row pose task below: 128
 *              candidates.
 *   wide       a 30-joint spatial chain: 16 active joint-limit tasks (K = 8
 *              of them enumerated, 256 candidates, the rest forced in), a
 *              6-row pose task below. Needs SBIK_MAX_JOINTS >= 30 and
 *              SBIK_MAX_TASKS >= 17; bench_setup returns SBIK_ERR_SIZE
 *              otherwise.
 */
#ifndef SBIK_BENCH_SCENARIOS_H
#define SBIK_BENCH_SCENARIOS_H

#include "sbik/sbik.h"
#include "../fixtures/gym_arm.h"

/* Degrees to radians, for the scenarios' postures. */
#define BENCH_PI 3.14159265358979323846
#define BENCH_DEG(x) ((sbik_real)((x) * (BENCH_PI / 180.0)))

#define BENCH_ARM_MAX_DOF 30
#define BENCH_WIDE_DOF 30
#define BENCH_WIDE_LIMITS 16
#define BENCH_ARM7_DOF 7

typedef enum { BENCH_GYM_WORST = 0, BENCH_ARM7 = 1, BENCH_WIDE = 2 } bench_id;

typedef struct {
    bench_id id;
    gym_world world;                    /* gym-worst */
    sbik_real q[BENCH_ARM_MAX_DOF];     /* joint positions, rad */
    sbik_real p_des[2];                 /* gym-worst: desired e.e. position */
    int n;                              /* joints */
    int nlimits;                        /* arm scenes: joint-limit tasks 0..nlimits-1 */
    int pose_id;                        /* arm scenes: the pose task's index */
    sbik_real J[6 * BENCH_ARM_MAX_DOF]; /* arm scenes: pose Jacobian, 6 x n */
    sbik_real err[6];                   /* arm scenes: pose error */
} bench_scene;

/* Configure s for scene id (safety off in every scene: reference §6 is not part
 * of what is timed) and fill sc. Returns the first failing status. */
sbik_status bench_setup(bench_scene *sc, sbik_solver *s, bench_id id);

/* Feed every task of the scene. */
sbik_status bench_feed(const bench_scene *sc, sbik_solver *s);

/* "gym-worst", "arm7", "wide". */
const char *bench_name(bench_id id);

/* Geometric Jacobian (6 x n, rows: linear velocity, then angular) of the
 * standard-DH chain of n joints with parameters a, d, alpha (m, m, rad) at q.
 * Exposed for the tests. */
void bench_dh_jacobian(int n, const sbik_real *a, const sbik_real *d, const sbik_real *alpha,
                       const sbik_real *q, sbik_real *J);

#endif /* SBIK_BENCH_SCENARIOS_H */
