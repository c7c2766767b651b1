/* panda_bench.c - sbik-bench's Panda periods (panda_bench.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
#include "panda_bench.h"
#include "method_opt.h"
#include "clock.h"
#include "panda_scene.h"
#include "../gym/clutter.h"

static sbik_solver panda_solver;
static panda_scene panda_sc;

static int failed(const char *what, sbik_status st)
{
    fprintf(stderr, "sbik-bench: %s: %s\n", what, sbik_status_str(st));
    return 1;
}

int panda_bench_typical(double *samples, long cap, long *count, int *candidates)
{
    sbik_real qd[PANDA_DOF];
    sbik_report rep;
    if (cap < PANDA_STEPS + 1) return failed("panda-typical", SBIK_ERR_SIZE);
    sbik_status st = panda_scene_typical(&panda_sc, &panda_solver);
    if (!SBIK_FAILED(st)) st = bench_method_apply(&panda_solver, SBIK_METHOD_SHARED_PREFIX);
    if (SBIK_FAILED(st)) return failed("panda-typical", st);
    *candidates = 0;
    for (long k = 0; k <= PANDA_STEPS; k++) {
        panda_sc.t = panda_time(k);
        double t0 = bench_now_ns();
        st = panda_scene_period(&panda_sc, &panda_solver, qd, &rep);
        double t1 = bench_now_ns();
        if (SBIK_FAILED(st)) return failed("panda-typical period", st);
        samples[k] = t1 - t0;
        if (rep.candidates > *candidates) *candidates = rep.candidates;
        sbik_integrate(PANDA_DOF, PANDA_DT, qd, panda_sc.q);
    }
    *count = PANDA_STEPS + 1;
    return 0;
}

/* One whole period (update, feeds, step) as a bench_call. */
static int panda_period_call(void *step)
{
    bench_step *b = (bench_step *)step;
    b->status = panda_scene_period(&panda_sc, b->solver, b->qdot, b->report);
    return SBIK_FAILED(b->status);
}

int panda_bench_worst(double budget_ns, double *samples, long cap, long *count, int *candidates)
{
    sbik_real qd[PANDA_DOF];
    sbik_report rep;
    sbik_status st = panda_scene_worst(&panda_sc, &panda_solver);
    if (!SBIK_FAILED(st)) st = bench_method_apply(&panda_solver, SBIK_METHOD_SHARED_PREFIX);
    if (SBIK_FAILED(st)) return failed("panda-worst", st);
    bench_step step = {&panda_solver, qd, &rep, SBIK_OK};
    long n;
    if (bench_repeat(NULL, panda_period_call, &step, budget_ns, 5, cap, samples, &n))
        return failed("panda-worst period", step.status);
    printf("# panda-worst: active 0x%x (%d set-based tasks), %d candidates%s\n",
           (unsigned)rep.active, __builtin_popcount(rep.active), rep.candidates,
           rep.saturated ? ", the rest forced in" : "");
    *count = n;
    *candidates = rep.candidates;
    return 0;
}

int panda_bench_once(void)
{
    sbik_real qd[PANDA_DOF];
    sbik_report rep;
    sbik_status st = panda_scene_worst(&panda_sc, &panda_solver);
    if (!SBIK_FAILED(st)) st = bench_method_apply(&panda_solver, SBIK_METHOD_SHARED_PREFIX);
    if (!SBIK_FAILED(st)) st = panda_scene_period(&panda_sc, &panda_solver, qd, &rep);
    if (SBIK_FAILED(st)) return failed("panda-worst", st);
    printf("panda-worst: status %s candidates %d mask 0x%x%s qdot", sbik_status_str(st),
           rep.candidates, (unsigned)rep.mask,
           rep.searched ? (rep.budget_hit ? " (searched, budget hit)" : " (searched)") : "");
    for (int j = 0; j < PANDA_DOF; j++) printf(" %.17g", (double)qd[j]);
    printf("\n");
    return 0;
}

static sbik_solver clutter_solver;
static clutter_scene clutter_sc;

int clutter_bench_run(int worst, double *samples, long cap, long *count, int *candidates)
{
    const char *name = worst ? "clutter-worst" : "clutter-typical";
    sbik_real qd[CLUTTER_DOF];
    sbik_report rep;
    int most = 0;
    if (cap < CLUTTER_STEPS + 1) return failed(name, SBIK_ERR_SIZE);
    /* the worst periods are those of the run with the most set-based tasks
     * active: one pass to count them, the timed pass keeps those */
    for (int pass = worst ? 0 : 1; pass < 2; pass++) {
        sbik_status st = clutter_scene_start(&clutter_sc, &clutter_solver, GYM_MODE_SAFE);
        if (!SBIK_FAILED(st)) st = bench_method_apply(&clutter_solver, SBIK_METHOD_SHARED_PREFIX);
        if (SBIK_FAILED(st)) return failed(name, st);
        *count = 0;
        *candidates = 0;
        while (clutter_sc.k <= CLUTTER_STEPS) {
            double t0 = bench_now_ns();
            st = clutter_scene_next(&clutter_sc, &clutter_solver, qd, &rep);
            double t1 = bench_now_ns();
            if (SBIK_FAILED(st)) return failed(name, st);
            int active = __builtin_popcount(rep.active);
            if (pass == 0 && active > most) most = active;
            if (pass == 1 && (!worst || active == most)) {
                samples[(*count)++] = t1 - t0;
                if (rep.candidates > *candidates) *candidates = rep.candidates;
            }
        }
    }
    if (worst)
        printf("# clutter-worst: the %ld periods of the safe run with %d set-based tasks active\n",
               *count, most);
    return 0;
}
