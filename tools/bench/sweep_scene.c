/* sweep_scene.c - the cells of sbik-bench --sweep (sweep_scene.h). */
#include <math.h>
#include "sweep_scene.h"

static sbik_real set_row(int task, int joint)
{
    return (sbik_real)sin(1.3 * (task + 1) * (joint + 1) + 0.5);
}

static sbik_real pose_row(int row, int joint)
{
    return (sbik_real)cos(0.7 * (row + 1) * (joint + 1) + 0.2 * row);
}

int sweep_scene_fits(int k, int n)
{
    return n <= SBIK_MAX_JOINTS && k + 1 <= SBIK_MAX_TASKS && SWEEP_ROWS <= SBIK_MAX_TASK_ROWS;
}

sbik_status sweep_scene_setup(sbik_solver *s, int k, int n, sbik_method method)
{
    sbik_status st = sbik_solver_init(s, n, NULL);
    if (SBIK_FAILED(st)) return st;
    for (int t = 0; t < k; t++) {
        sbik_set_spec sp = {SBIK_R(-1.0), SBIK_R(1.0), SBIK_R(-0.9), SBIK_R(0.9), SBIK_R(2.0), 0};
        st = sbik_solver_add_set(s, &sp, NULL);
        if (SBIK_FAILED(st)) return st;
    }
    st = sbik_solver_add_equality(s, SWEEP_ROWS, SBIK_R(1.0), NULL);
    if (SBIK_FAILED(st)) return st;
    st = sbik_solver_set_safety(s, 0);
    if (SBIK_FAILED(st)) return st;
    return sbik_solver_set_method(s, method);
}

sbik_status sweep_scene_feed(sbik_solver *s, int k, int n)
{
    sbik_real row[SBIK_MAX_JOINTS], J[SWEEP_ROWS * SBIK_MAX_JOINTS], err[SWEEP_ROWS];
    for (int t = 0; t < k; t++) {
        for (int j = 0; j < n; j++) row[j] = set_row(t, j);
        sbik_status st = sbik_solver_feed_set(s, t, row, SBIK_R(0.95));
        if (SBIK_FAILED(st)) return st;
    }
    for (int r = 0; r < SWEEP_ROWS; r++) {
        err[r] = (sbik_real)(0.01 * (r + 1));
        for (int j = 0; j < n; j++) J[r * n + j] = pose_row(r, j);
    }
    return sbik_solver_feed_equality(s, k, J, err, NULL);
}
