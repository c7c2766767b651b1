/* sweep.h - sbik-bench --sweep: the cost of a step over k active set-based
 * tasks and n joints (sweep.c). */
#ifndef SBIK_BENCH_SWEEP_H
#define SBIK_BENCH_SWEEP_H

/* Prints the table to standard output; budget_ns of solving per cell and
 * method. Cells beyond the build's limits are listed as skipped. 0 on
 * success. */
int bench_sweep(double budget_ns);

#endif /* SBIK_BENCH_SWEEP_H */
