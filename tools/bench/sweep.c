/*
 * sweep.c - sbik-bench --sweep: one step of n joints with k set-based tasks,
 * all active, above a 6-row equality task (the shape of an arm's period:
 * limits and distances above a pose), for k = 1..10 and n = 4..30. Each
 * cell times the shared-prefix default (fast) and the reference (naive),
 * medians of repeated solves, and reports the candidates and
 * sbik_solver_work_bound's counts. The rows are fixed smooth functions of
 * their indices (well conditioned, dense), the tasks' values inside their
 * band past the upper activation threshold.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "sbik/sbik.h"
#include "sweep.h"

#define SWEEP_MAX_K 10
#define SWEEP_ROWS 6
#define SWEEP_REPS 2000

static sbik_solver sweep_solver;
static double sweep_samples[SWEEP_REPS];

static double sweep_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_samples(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static sbik_real set_row(int task, int joint)
{
    return (sbik_real)sin(1.3 * (task + 1) * (joint + 1) + 0.5);
}

static sbik_real pose_row(int row, int joint)
{
    return (sbik_real)cos(0.7 * (row + 1) * (joint + 1) + 0.2 * row);
}

/* The tasks of cell (k, n); ids 0..k-1 set-based, k the equality. */
static sbik_status sweep_setup(int k, int n, sbik_method method)
{
    sbik_status st = sbik_solver_init(&sweep_solver, n, NULL);
    if (SBIK_FAILED(st)) return st;
    for (int t = 0; t < k; t++) {
        sbik_set_spec sp = {SBIK_R(-1.0), SBIK_R(1.0), SBIK_R(-0.9), SBIK_R(0.9), SBIK_R(2.0), 0};
        st = sbik_solver_add_set(&sweep_solver, &sp, NULL);
        if (SBIK_FAILED(st)) return st;
    }
    st = sbik_solver_add_equality(&sweep_solver, SWEEP_ROWS, SBIK_R(1.0), NULL);
    if (SBIK_FAILED(st)) return st;
    st = sbik_solver_set_safety(&sweep_solver, 0);
    if (SBIK_FAILED(st)) return st;
    return sbik_solver_set_method(&sweep_solver, method);
}

static sbik_status sweep_feed(int k, int n)
{
    sbik_real row[SBIK_MAX_JOINTS], J[SWEEP_ROWS * SBIK_MAX_JOINTS], err[SWEEP_ROWS];
    for (int t = 0; t < k; t++) {
        for (int j = 0; j < n; j++) row[j] = set_row(t, j);
        sbik_status st = sbik_solver_feed_set(&sweep_solver, t, row, SBIK_R(0.95));
        if (SBIK_FAILED(st)) return st;
    }
    for (int r = 0; r < SWEEP_ROWS; r++) {
        err[r] = (sbik_real)(0.01 * (r + 1));
        for (int j = 0; j < n; j++) J[r * n + j] = pose_row(r, j);
    }
    return sbik_solver_feed_equality(&sweep_solver, k, J, err, NULL);
}

/* Median ns of one step of cell (k, n) by method; its candidates. */
static int sweep_time(int k, int n, sbik_method method, double budget_ns, double *median,
                      int *candidates)
{
    sbik_real qdot[SBIK_MAX_JOINTS];
    sbik_report rep;
    if (SBIK_FAILED(sweep_setup(k, n, method))) return 1;
    double spent = 0;
    int reps = 0;
    while (reps < SWEEP_REPS && (reps < 3 || spent < budget_ns)) {
        if (SBIK_FAILED(sweep_feed(k, n))) return 1;
        double t0 = sweep_now_ns();
        sbik_status st = sbik_solver_step(&sweep_solver, SBIK_R(0.001), qdot, &rep);
        double t1 = sweep_now_ns();
        if (SBIK_FAILED(st)) return 1;
        sweep_samples[reps++] = t1 - t0;
        spent += t1 - t0;
    }
    qsort(sweep_samples, (size_t)reps, sizeof sweep_samples[0], cmp_samples);
    *median = sweep_samples[reps / 2];
    *candidates = rep.candidates;
    return 0;
}

int bench_sweep(double budget_ns)
{
    static const int ns[] = {4, 7, 12, 20, 30};
    printf("# sweep: k active set-based tasks (1-row) above a %d-row equality, n joints;\n"
           "# medians of one step; bound: sbik_solver_work_bound (candidates, pinvs, "
           "projector rows)\n",
           SWEEP_ROWS);
    printf("%3s %3s %12s %12s %7s %6s %18s\n", "k", "n", "fast_ns", "naive_ns", "ratio", "cand.",
           "bound");
    for (int k = 1; k <= SWEEP_MAX_K; k++) {
        for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
            int n = ns[i];
            if (n > SBIK_MAX_JOINTS || k + 1 > SBIK_MAX_TASKS || SWEEP_ROWS > SBIK_MAX_TASK_ROWS) {
                printf("%3d %3d %12s (beyond this build's limits)\n", k, n, "skipped");
                continue;
            }
            double fast, naive;
            int cf, cn;
            if (sweep_time(k, n, SBIK_METHOD_SHARED_PREFIX, budget_ns, &fast, &cf)) return 1;
            sbik_work_bound wb;
            if (SBIK_FAILED(sbik_solver_work_bound(&sweep_solver, &wb))) return 1;
            if (sweep_time(k, n, SBIK_METHOD_REFERENCE, budget_ns, &naive, &cn)) return 1;
            if (cf != cn) return 1;
            char bound[40];
            snprintf(bound, sizeof bound, "%ld/%ld/%ld", wb.candidates, wb.pinvs,
                     wb.projector_rows);
            printf("%3d %3d %12.0f %12.0f %6.1fx %6d %18s%s\n", k, n, fast, naive,
                   fast > 0 ? naive / fast : 0.0, cf, bound,
                   k > SBIK_MAX_ENUMERATED ? " saturated" : "");
        }
    }
    return 0;
}
