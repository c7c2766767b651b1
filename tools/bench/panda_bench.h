/* panda_bench.h - sbik-bench's Panda periods (panda_scene.h): chain update,
 * every feed and the step, timed together. */
#ifndef SBIK_BENCH_PANDA_BENCH_H
#define SBIK_BENCH_PANDA_BENCH_H

/* panda-typical: every period of the safe run into samples (ns; cap must
 * hold PANDA_STEPS + 1), their count and the most candidates met. */
int panda_bench_typical(double *samples, long cap, long *count, int *candidates);

/* panda-worst: the fixed all-active period repeated until budget_ns of it
 * or cap repetitions (at least 5). Prints one '#' line on what is active. */
int panda_bench_worst(double budget_ns, double *samples, long cap, long *count, int *candidates);

/* --once panda-worst: one whole all-active period, printed (for
 * instruction counts). Exit status. */
int panda_bench_once(void);

/* The clutter scenario's whole periods (tools/gym/clutter.h, safe mode):
 * clutter-typical (worst 0) every period of the run, clutter-worst (1) the
 * periods of the same run with the most set-based tasks active (a first,
 * untimed pass finds how many), with the command line's method stage
 * (--composition, --select, --search). Samples in ns (cap >= CLUTTER_STEPS
 * + 1), their count, the most candidates met. */
int clutter_bench_run(int worst, double *samples, long cap, long *count, int *candidates);

#endif /* SBIK_BENCH_PANDA_BENCH_H */
