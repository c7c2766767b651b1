/* clock.c - sbik-bench's clock and median (clock.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <time.h>
#include "clock.h"

double bench_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

int bench_repeat(bench_call prepare, bench_call call, void *ctx, double budget_ns, long min_reps,
                 long cap, double *samples, long *count)
{
    double spent = 0;
    *count = 0;
    while (*count < cap && (*count < min_reps || spent < budget_ns)) {
        if (prepare && prepare(ctx)) return 1;
        const double t0 = bench_now_ns();
        const int failed = call(ctx);
        const double t1 = bench_now_ns();
        if (failed) return 1;
        samples[(*count)++] = t1 - t0;
        spent += t1 - t0;
    }
    return 0;
}

int bench_repeat_median(bench_call prepare, bench_call call, void *ctx, double budget_ns,
                        long min_reps, long cap, double *samples, double *median)
{
    long count;
    if (bench_repeat(prepare, call, ctx, budget_ns, min_reps, cap, samples, &count)) return 1;
    *median = bench_median(samples, count);
    return 0;
}

int bench_step_call(void *step)
{
    bench_step *b = (bench_step *)step;
    b->status = sbik_solver_step(b->solver, SBIK_R(0.001), b->qdot, b->report);
    return SBIK_FAILED(b->status);
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_median(double *samples, long count)
{
    qsort(samples, (size_t)count, sizeof samples[0], compare_doubles);
    return count % 2 ? samples[count / 2] : 0.5 * (samples[count / 2 - 1] + samples[count / 2]);
}
