/* panda_bench.c - sbik-bench's Panda periods: chain update, every feed and
 * the step, timed together (panda_scene.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "panda_bench.h"
#include "panda_scene.h"

#define PANDA_BENCH_MAX_REPS 20000

static sbik_solver panda_solver;
static panda_scene panda_sc;
static double panda_samples[PANDA_STEPS + 1 > PANDA_BENCH_MAX_REPS ? PANDA_STEPS + 1
                                                                    : PANDA_BENCH_MAX_REPS];

static double clock_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void print_stats(const char *name, long n, int candidates)
{
    double sum = 0;
    for (long i = 0; i < n; i++) sum += panda_samples[i];
    qsort(panda_samples, (size_t)n, sizeof panda_samples[0], by_value);
    double median = n % 2 ? panda_samples[n / 2]
                          : 0.5 * (panda_samples[n / 2 - 1] + panda_samples[n / 2]);
    printf("%-16s %11.0f %11.0f %11.0f %11.0f %7ld %6d\n", name, median, panda_samples[0],
           panda_samples[n - 1], sum / (double)n, n, candidates);
    printf("bench %s median_ns=%.0f min_ns=%.0f max_ns=%.0f candidates=%d\n", name, median,
           panda_samples[0], panda_samples[n - 1], candidates);
}

static int failed(const char *what, sbik_status st)
{
    fprintf(stderr, "sbik-bench: %s: %s\n", what, sbik_status_str(st));
    return 1;
}

static int time_typical(void)
{
    sbik_real qd[PANDA_DOF];
    sbik_report rep;
    int most = 0;
    sbik_status st = panda_scene_typical(&panda_sc, &panda_solver);
    if (SBIK_FAILED(st)) return failed("panda-typical", st);
    for (long k = 0; k <= PANDA_STEPS; k++) {
        panda_sc.t = panda_time(k);
        double t0 = clock_ns();
        st = panda_scene_period(&panda_sc, &panda_solver, qd, &rep);
        double t1 = clock_ns();
        if (SBIK_FAILED(st)) return failed("panda-typical period", st);
        panda_samples[k] = t1 - t0;
        if (rep.candidates > most) most = rep.candidates;
        sbik_integrate(PANDA_DOF, PANDA_DT, qd, panda_sc.q);
    }
    print_stats("panda-typical", PANDA_STEPS + 1, most);
    return 0;
}

static int time_worst(double budget_ns)
{
    sbik_real qd[PANDA_DOF];
    sbik_report rep;
    double spent = 0;
    long n = 0;
    sbik_status st = panda_scene_worst(&panda_sc, &panda_solver);
    if (SBIK_FAILED(st)) return failed("panda-worst", st);
    while (n < PANDA_BENCH_MAX_REPS && (n < 5 || spent < budget_ns)) {
        double t0 = clock_ns();
        st = panda_scene_period(&panda_sc, &panda_solver, qd, &rep);
        double t1 = clock_ns();
        if (SBIK_FAILED(st)) return failed("panda-worst period", st);
        panda_samples[n++] = t1 - t0;
        spent += t1 - t0;
    }
    printf("# panda-worst: active 0x%x (%d set-based tasks), %d candidates%s\n",
           (unsigned)rep.active, __builtin_popcount(rep.active), rep.candidates,
           rep.saturated ? ", the rest forced in" : "");
    print_stats("panda-worst", n, rep.candidates);
    return 0;
}

int bench_panda(int typical, int worst, double budget_ns)
{
    if (typical && time_typical()) return 1;
    if (worst && time_worst(budget_ns)) return 1;
    return 0;
}
