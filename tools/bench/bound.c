/*
 * bound.c - the per-unit M4F instruction costs (bound.h) and the bound.
 *
 * Each cost is the largest instructions-per-unit that tests/target/t_bound.c
 * measures for that unit over the sizes it tries (n = 2..12, rows 1..6),
 * rounded up; make target-test prints the measured maxima beside the table
 * and fails when a measurement exceeds it, so a kernel made slower needs a
 * new table, and a kernel made faster leaves the bound valid (and looser).
 *   pair, pair_entry   sbik_svd at one and two sweeps on dense random
 *                      matrices (every pair rotates): the second sweep's
 *                      instructions per pair, split into a fixed part and a
 *                      part per column entry
 *   pinv, pinv_entry   the one-sweep SVD minus that sweep: the set-up, loads
 *                      and values, per matrix and per entry
 *   fold, fold_entry, fold_square, task_entry
 *                      steps of a chain of 1-row equality tasks of random
 *                      dense rows (closed-form folds, no SVD), one level
 *                      more each time: the increment per n^2, and the
 *                      general path's update (4 passes over N per vector
 *                      against the closed form's 2) counted twice
 *   step, candidate, candidate_entry
 *                      steps of k random 1-row set-based tasks, all active,
 *                      with no task below (2^k candidates): the increment
 *                      per candidate once the folds are counted out
 */
#include "bound.h"

const bound_costs bound_m4f = {
    /* step */ 3000,
    /* task_entry */ 40,
    /* pinv */ 1800,
    /* pinv_entry */ 45,
    /* pair */ 230,
    /* pair_entry */ 30,
    /* fold */ 250,
    /* fold_entry */ 20,
    /* fold_square */ 10,
    /* candidate */ 300,
    /* candidate_entry */ 10,
};

double bound_instructions(const bound_costs *c, const sbik_work_bound *wb, int n, int ntasks)
{
    const int col_len = n + (SBIK_MAX_TASK_ROWS < n ? SBIK_MAX_TASK_ROWS : n);
    const double n2 = (double)n * n;
    const double task_rows = (double)(wb->pinv_rows - wb->projector_rows);
    const double projectors = (double)(wb->pinvs - ntasks);
    double b = (double)c->step;
    b += (double)c->task_entry * task_rows * n;
    b += (double)c->pinv * (double)wb->pinvs + (double)c->pinv_entry * (double)wb->pinv_rows * n;
    b += (double)SBIK_SVD_MAX_SWEEPS * (double)wb->svd_pairs *
         ((double)c->pair + (double)c->pair_entry * col_len);
    b += (double)c->fold_entry * (double)wb->projector_rows * n2;
    b += projectors * ((double)c->fold + (double)c->fold_square * n2);
    b += (double)wb->candidates * ((double)c->candidate + (double)c->candidate_entry * ntasks * n);
    return b;
}

double bound_of_solver(const bound_costs *c, const sbik_solver *solver)
{
    sbik_work_bound wb;
    if (SBIK_FAILED(sbik_solver_work_bound(solver, &wb))) return 0;
    return bound_instructions(c, &wb, sbik_solver_joints(solver), sbik_solver_tasks(solver));
}
