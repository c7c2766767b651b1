/* clock.h - what every sbik-bench timing loop shares: the monotonic clock,
 * the loop that repeats a call within a budget, and the median of its
 * samples. */
#ifndef SBIK_BENCH_CLOCK_H
#define SBIK_BENCH_CLOCK_H

#include "sbik/sbik.h"

/* CLOCK_MONOTONIC in ns. */
double bench_now_ns(void);

/* One call of a timing loop, or what prepares it: 0, or nonzero to stop
 * the loop as failed. */
typedef int (*bench_call)(void *ctx);

/* Time call(ctx) alone, each time after prepare(ctx) (outside the timed
 * span; NULL for none), until the timed calls have taken budget_ns, at
 * least min_reps and at most cap calls: their times in samples[0..*count).
 * Returns 0, or 1 as soon as prepare or call failed. */
int bench_repeat(bench_call prepare, bench_call call, void *ctx, double budget_ns, long min_reps,
                 long cap, double *samples, long *count);

/* bench_repeat, then the median of its samples into *median (sorting them). */
int bench_repeat_median(bench_call prepare, bench_call call, void *ctx, double budget_ns,
                        long min_reps, long cap, double *samples, double *median);

/* A solver step as a bench_call: bench_step_call steps solver (dt 1 ms)
 * into qdot and report; status holds the step's status, or the feed's
 * where a prepare function writes it there. */
typedef struct {
    sbik_solver *solver;
    sbik_real *qdot;
    sbik_report *report;
    sbik_status status;
} bench_step;
int bench_step_call(void *step);

/* The median of samples[0..count) (count > 0), sorting them in place:
 * samples[0] and samples[count - 1] are then the least and the largest. */
double bench_median(double *samples, long count);

#endif /* SBIK_BENCH_CLOCK_H */
