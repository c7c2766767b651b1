/*
 * shape67.h - the shape of every 7-DOF arm's period (issue 12), for
 * sbik-bench --shape67 and the Cortex-M4F image: k active set-based tasks
 * of one row each (clearances of points of the arm along fixed directions,
 * k = 1..SHAPE67_MAX_K) above a 3-row position and a 3-row orientation task
 * of the arm7 geometry (tools/bench/scenarios.c), 7 joints, safety off.
 * All k tasks are active (each value sits inside its upper bearing area),
 * so a step has 2^min(k, K) candidates. No stdio, no malloc.
 */
#ifndef SBIK_BENCH_SHAPE67_H
#define SBIK_BENCH_SHAPE67_H

#include "sbik/sbik.h"

#define SHAPE67_DOF 7
#define SHAPE67_MAX_K 10

typedef struct {
    int k; /* set-based tasks, ids 0..k-1 */
    sbik_real row[SHAPE67_MAX_K][SHAPE67_DOF];
    sbik_real value[SHAPE67_MAX_K];
    sbik_real J[6 * SHAPE67_DOF]; /* rows 0-2 position, 3-5 orientation */
    sbik_real err[6];
} shape67_scene;

/* Configure s for k set-based tasks (1 <= k <= SHAPE67_MAX_K, and within
 * the build's SBIK_MAX_TASKS) and fill sc. */
sbik_status shape67_setup(shape67_scene *sc, sbik_solver *s, int k);

/* Feed every task of the scene (before every step). */
sbik_status shape67_feed(const shape67_scene *sc, sbik_solver *s);

#endif /* SBIK_BENCH_SHAPE67_H */
