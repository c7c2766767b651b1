/*
 * sweep_scene.h - the cells of sbik-bench --sweep (sweep.c), shared with
 * the Cortex-M4F image (tests/target/t_bound.c): one step of n joints with
 * k set-based tasks of one row, all active, above a 6-row equality task
 * (the shape of an arm's period: limits and distances above a pose). The
 * rows are fixed smooth functions of their indices (well conditioned,
 * dense), the tasks' values inside their band past the upper activation
 * threshold. No stdio, no malloc.
 */
#ifndef SBIK_BENCH_SWEEP_SCENE_H
#define SBIK_BENCH_SWEEP_SCENE_H

#include "sbik/sbik.h"

#define SWEEP_ROWS 6

/* Whether cell (k, n) fits this build's limits. */
int sweep_scene_fits(int k, int n);

/* The tasks of cell (k, n) on s: ids 0..k-1 set-based, k the equality;
 * safety off, the given method. */
sbik_status sweep_scene_setup(sbik_solver *s, int k, int n, sbik_method method);

/* Every task's data for one step of cell (k, n). */
sbik_status sweep_scene_feed(sbik_solver *s, int k, int n);

#endif /* SBIK_BENCH_SWEEP_SCENE_H */
