/*
 * t_method.c - issue 20's method stage on the target: the instructions of
 * the lexicographic mode (lexicographic composition, selection by errors)
 * beside the paper's method per candidate (gym-worst, the 7-joint shape at
 * k = 6), and the bounded search's worst periods (the shape at k = 8, 9,
 * 10, the Panda's eleven active tasks) at the default budget against the
 * whole tree, both rule sets, against a 1 kHz period of a 168 MHz part
 * (make target-cycles gives their estimated cycles).
 *
 * The stage is reached through a pointer (sbik_solver_enable_method), an
 * absolute address: in the cycles mode a measured window runs from the
 * mirror of the image (measure.c), and measure_run moves every pool
 * solver's stage pointers there for the window (pool.c).
 */
#include <stdio.h>
#include "check.h"
#include "t_suites.h"
#include "solver_internal.h"
#include "../../tools/fixtures/gym_arm.h"
#include "../../tools/bench/shape67.h"
#include "../../tools/bench/panda_scene.h"
#include "../../tools/bench/scenarios.h"

/* (the image at a K below 6 runs none of it: make target-panda-k) */
#if SBIK_MAX_ENUMERATED >= 6 && SBIK_MAX_TASKS >= 14
static sbik_solver *const solver = &target_solvers[0];
static shape67_scene shape;
static panda_scene panda;
static bench_scene gym_scene;

#define PERIOD_BUDGET 168000u

typedef struct {
    int kind; /* 0 a step of the solver as fed, 1 a whole Panda period */
    sbik_real qd[PANDA_DOF];
    sbik_report report;
    sbik_status status;
} method_call;

static void call_thunk(void *ctx)
{
    method_call *call = ctx;
    if (call->kind == 1) {
        call->status = panda_scene_period(&panda, solver, call->qd, &call->report);
    } else {
        call->status = sbik_solver_step(solver, SBIK_R(0.001), call->qd, &call->report);
    }
}

/* One measured call (measure_run moves the stage's pointer to the mirror
 * in the cycles mode). */
static measure_count measured(const char *window, method_call *call)
{
    return measure_run(window, call_thunk, call);
}

static sbik_method_settings rules(int lexicographic, int budget)
{
    sbik_method_settings set;
    sbik_method_settings_default(&set);
    if (lexicographic) {
        set.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
        set.selection = SBIK_SELECTION_ERRORS;
    }
    if (budget > 0) {
        set.search = SBIK_SEARCH_BOUNDED;
        set.budget = budget;
    }
    return set;
}

/* The lexicographic mode per candidate beside the paper's method. */
static void per_candidate(void)
{
    static const char *const window[2][2] = {{"method-gym-worst-nsb", "method-gym-worst-lex"},
                                             {"method-shape67-k6-nsb", "method-shape67-k6-lex"}};
    for (int scene = 0; scene < 2; scene++) {
        unsigned long per[2] = {0, 0};
        for (int lex = 0; lex < 2; lex++) {
            method_call call = {0, {0}, {0}, SBIK_OK};
            if (scene == 0) {
                CHECK_EQ(bench_setup(&gym_scene, solver, BENCH_GYM_WORST), SBIK_OK);
            } else {
                CHECK_EQ(shape67_setup(&shape, solver, 6), SBIK_OK);
            }
            sbik_method_settings set = rules(lex, 0);
            CHECK_EQ(sbik_solver_enable_method(solver, &set), SBIK_OK);
            if (scene == 0) {
                CHECK_EQ(bench_feed(&gym_scene, solver), SBIK_OK);
            } else {
                CHECK_EQ(shape67_feed(&shape, solver), SBIK_OK);
            }
            const measure_count c = measured(window[scene][lex], &call);
            CHECK(!SBIK_FAILED(call.status));
            CHECK_EQ(call.report.candidates, 64);
            per[lex] = (unsigned long)c.instructions / 64u;
            printf("measure: method %s: %lu instructions, %lu per candidate\n", window[scene][lex],
                   (unsigned long)c.instructions, per[lex]);
        }
        printf("measure: method %s: lexicographic / nsb per candidate %.2f\n",
               scene == 0 ? "gym-worst" : "shape67-k6", (double)per[1] / (double)per[0]);
    }
}

/* One worst period of scene (0 the shape at k tasks, 1 the Panda's
 * all-active period) by the rules (lex, budget: 0 the whole tree), its
 * instructions printed under window; the call's report into *call. */
static unsigned long worst_period(const char *window, int scene, int k, int lex, int budget,
                                  method_call *call)
{
    method_call fresh = {scene, {0}, {0}, SBIK_OK};
    *call = fresh;
    if (scene == 0) {
        CHECK_EQ(shape67_setup(&shape, solver, k), SBIK_OK);
    } else {
        CHECK_EQ(panda_scene_worst(&panda, solver), SBIK_OK);
    }
    sbik_method_settings set = rules(lex, budget);
    CHECK_EQ(sbik_solver_enable_method(solver, &set), SBIK_OK);
    if (scene == 0) CHECK_EQ(shape67_feed(&shape, solver), SBIK_OK);
    const measure_count c = measured(window, call);
    CHECK(!SBIK_FAILED(call->status));
    CHECK(sbik_all_finite(scene == 0 ? SHAPE67_DOF : PANDA_DOF, call->qd));
    CHECK_EQ(call->report.searched, budget > 0);
    if (budget > 0) CHECK(call->report.candidates <= budget);
    printf("measure: method %s (%s, %d candidates): %lu instructions%s\n", window,
           budget > 0 ? "search" : "tree", call->report.candidates, (unsigned long)c.instructions,
           c.instructions <= PERIOD_BUDGET ? "" : " (over 168000)");
    return (unsigned long)c.instructions;
}

/* The search's worst periods at the default budget against the whole tree
 * (2^K candidates, the tasks past K included), both rule sets: the shape
 * at k = 8, 9, 10 active set tasks, the Panda's period with its eleven. */
static void search_periods(void)
{
    static const char *const rule_name[2] = {"nsb", "lex"};
    static const char *const scene_name[4] = {"shape67-k8", "shape67-k9", "shape67-k10",
                                              "panda-worst"};
    sbik_method_settings def;
    sbik_method_settings_default(&def);
    for (int row = 0; row < 4; row++) {
        int scene = row == 3, k = 8 + row;
        if (scene == 0 && k + 2 > SBIK_MAX_TASKS) continue;
        for (int lex = 0; lex < 2; lex++) {
            char window[2][48];
            method_call call;
            snprintf(window[0], sizeof window[0], "method-search-%s-%s", scene_name[row],
                     rule_name[lex]);
            snprintf(window[1], sizeof window[1], "method-tree-%s-%s", scene_name[row],
                     rule_name[lex]);
            unsigned long search = worst_period(window[0], scene, k, lex, def.budget, &call);
            unsigned long tree = worst_period(window[1], scene, k, lex, 0, &call);
            printf("measure: method %s %s: search / tree %.3f (budget %d)\n", scene_name[row],
                   rule_name[lex], (double)search / (double)tree, def.budget);
        }
    }
}

#endif

void suite_method(void)
{
#if SBIK_MAX_ENUMERATED >= 6 && SBIK_MAX_TASKS >= 14
    check_run("method: the lexicographic mode per candidate beside nsb", per_candidate);
    check_run("method: the bounded search's worst periods", search_periods);
#else
    check_skip("method: the lexicographic mode per candidate beside nsb", "needs K >= 6");
    check_skip("method: the bounded search's worst periods", "needs K >= 6");
#endif
}
