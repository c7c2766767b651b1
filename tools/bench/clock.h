/* clock.h - what every sbik-bench timing loop shares: the monotonic clock
 * and the median of its samples. */
#ifndef SBIK_BENCH_CLOCK_H
#define SBIK_BENCH_CLOCK_H

/* CLOCK_MONOTONIC in ns. */
double bench_now_ns(void);

/* The median of samples[0..count) (count > 0), sorting them in place:
 * samples[0] and samples[count - 1] are then the least and the largest. */
double bench_median(double *samples, long count);

#endif /* SBIK_BENCH_CLOCK_H */
