/* panda_bench.h - sbik-bench's Panda rows (panda_scene.h). */
#ifndef SBIK_BENCH_PANDA_BENCH_H
#define SBIK_BENCH_PANDA_BENCH_H

/* Time panda-typical (every period of the run) and panda-worst (one fixed
 * period repeated for budget_ns) when asked; print their table rows and
 * `bench NAME ...` lines. Returns 0, or 1 on a failure. */
int bench_panda(int typical, int worst, double budget_ns);

#endif /* SBIK_BENCH_PANDA_BENCH_H */
