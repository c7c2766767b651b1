/* shape67_table.h - sbik-bench --shape67 and --once arm7-kN (shape67_table.c). */
#ifndef SBIK_BENCH_SHAPE67_TABLE_H
#define SBIK_BENCH_SHAPE67_TABLE_H

/* The table over k, budget_ns of solving per k and method; 0 on success. */
int bench_shape67(double budget_ns);

/* One step of NAME = arm7-kN or arm7-kN-naive, printed: 0 done, 1 failed,
 * -1 NAME is not of that form. */
int bench_shape67_once(const char *name);

#endif /* SBIK_BENCH_SHAPE67_TABLE_H */
