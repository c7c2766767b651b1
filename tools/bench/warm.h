/* warm.h - sbik-bench --path67 and --panda-pinv: the warm-started
 * pseudoinverse on a smooth 7-joint path (warm.c). */
#ifndef SBIK_BENCH_WARM_H
#define SBIK_BENCH_WARM_H

/* periods steps of a 6-row pose task on a smooth 7-joint path; mode
 * "cold", "warm" (one solver, for instruction counts per period) or
 * "both" (the two side by side: their largest difference, the drift test).
 * 0 on success, 1 on failure or a difference beyond the SVD's accuracy. */
int bench_path67(long periods, const char *mode);

/* The same for the 6-row pose task of panda_pinv.h along the Panda
 * scenario's run (played back and forth past its 10 s). */
int bench_panda_pinv(long periods, const char *mode);

#endif /* SBIK_BENCH_WARM_H */
