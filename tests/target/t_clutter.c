/*
 * t_clutter.c - the clutter scenario (tools/gym/clutter.c, docs/clutter.md)
 * on the target: the whole safe run, every set-based bound checked on
 * every row (the cone's old bound while the tightened one settles), and
 * the instruction count of every period (its switch, the chain update,
 * every feed, the step): the median over the run and over the periods
 * with the most set-based tasks active, and the largest. And the run's
 * worst period under issue 20's bounded search (default budget) against
 * the whole tree, both rule sets, from the state the run has there (no
 * run before it, so that the cycles mode times it too: docs/method.md).
 */
#include <math.h>
#include <stdio.h>
#include "check.h"
#include "t_suites.h"
#include "../../tools/gym/clutter.h"

SBIK_STATIC_ASSERT(clutter_counts_fit, TARGET_COUNTS >= CLUTTER_STEPS + 1);

static sbik_solver *const solver = &target_solvers[0];
static clutter_scene scene;
static uint8_t active_of[CLUTTER_STEPS + 1];

typedef struct {
    sbik_real *qd;
    sbik_report *report;
    sbik_status status;
} period_call;

static void period_thunk(void *ctx)
{
    period_call *call = ctx;
    call->status = clutter_scene_next(&scene, solver, call->qd, call->report);
}

/* Rows that broke each set-based task's bound. */
static long broken_rows[CLUTTER_SET_TASKS];

/* Bounds that do not hold at (q, t_k): the cone's old bound within the
 * documented settling time after its tightening. */
static int broken_bounds(long k)
{
    const clutter_world *w = &scene.world;
    clutter_state st;
    int broken = 0;
    if (clutter_observe(w, &scene.chain, scene.q, clutter_time(k), &st) != SBIK_OK) return 1;
    for (int task = 0; task < CLUTTER_SET_TASKS; task++) {
        sbik_real lo, hi, alo, ahi, sigma = clutter_sigma(&st, scene.q, task);
        clutter_task_bounds(w, k, task, &lo, &hi, &alo, &ahi);
        if (task == CLUTTER_TASK_CONE && k >= CLUTTER_K_TIGHTEN &&
            (double)(k - CLUTTER_K_TIGHTEN) < (double)CLUTTER_CONE_SETTLE * 1000)
            hi = w->cone_max;
        if (!(sigma >= lo && sigma <= hi)) {
            broken++;
            broken_rows[task]++;
        }
    }
    return broken;
}

static void clutter_run_measured(void)
{
    sbik_real qd[CLUTTER_DOF];
    sbik_report rep;
    period_call call = {qd, &rep, SBIK_OK};
    int failures = 0, broken = 0, most = 0;
    uint32_t largest = 0;
    long worst = 0;

    CHECK_EQ(clutter_scene_start(&scene, solver, GYM_MODE_SAFE), SBIK_OK);
    for (long k = 0; k <= CLUTTER_STEPS; ++k) {
        measure_count c = measure_run(NULL, period_thunk, &call);
        target_counts[k] = (uint32_t)c.instructions;
        if (target_counts[k] > largest) largest = target_counts[k];
        if (SBIK_FAILED(call.status)) failures += 1;
        active_of[k] = (uint8_t)__builtin_popcount(rep.active);
        if (active_of[k] > most) most = active_of[k];
        broken += broken_bounds(k + 1);
    }
    CHECK_EQ(failures, 0);
    CHECK(most >= 8);
    if (SBIK_MAX_ENUMERATED >= most) {
        CHECK_EQ(broken, 0);
    } else {
        /* below the active count the extra tasks are forced in (reference
         * §5): the scenario's promise is made at K = 8 (docs/clutter.md) */
        printf("skip clutter bounds at K = %d (%d active: %d forced in): rows broken by task:",
               SBIK_MAX_ENUMERATED, most, most - SBIK_MAX_ENUMERATED);
        for (int task = 0; task < CLUTTER_SET_TASKS; task++)
            if (broken_rows[task]) printf(" %s %ld", clutter_task_name(task), broken_rows[task]);
        printf("\n");
    }
    const uint32_t median = target_median(target_counts, CLUTTER_STEPS + 1);
    /* the periods with the most active, gathered at the front */
    for (long k = 0; k <= CLUTTER_STEPS; ++k)
        if (active_of[k] == most) target_counts[worst++] = target_counts[k];
    const uint32_t worst_median = target_median(target_counts, worst);
    printf("measure: clutter period (switch, update, feeds, step): median %lu instructions, "
           "largest %lu, over %d periods; the %ld periods with %d set tasks active (K = %d): "
           "median %lu\n",
           (unsigned long)median, (unsigned long)largest, CLUTTER_STEPS + 1, worst, most,
           SBIK_MAX_ENUMERATED, (unsigned long)worst_median);
}

#if SBIK_MAX_ENUMERATED >= 8
/*
 * The safe run's first period with eight set-based tasks active (row 5065,
 * t = 5.065 s: joint 6, table, board, wall, self, forearm, hand, cone) and
 * the one before it, as the double build's run has them (the CSV of
 * `build/sbik-gym --scenario clutter --mode safe`): the arm's q, inputs of
 * the measurement. Period 5064 warms the solver (the search starts from
 * the previous period's choice), period 5065 is counted.
 */
#define WORST_K 5065L
static const double worst_q[2][CLUTTER_DOF] = {
    {-0.11631328928522404, 0.47042529190713445, 0.10645420273004086, -1.557535203214331,
     -0.058317314540225137, 3.4525029575839907, 0.789554068478447},
    {-0.11622736112930644, 0.46968445278647275, 0.10634585636036156, -1.5585634117947547,
     -0.057934664133089897, 3.4525029280081507, 0.78944252117889757}};

#define PERIOD_BUDGET 168000u

static sbik_method_settings worst_rules(int lexicographic, int budget)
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

/* Period WORST_K by the rules (budget 0: the whole tree), warm from period
 * WORST_K - 1; its instructions under window. */
static unsigned long worst_period(const char *window, int lexicographic, int budget)
{
    sbik_real q[CLUTTER_DOF], qd[CLUTTER_DOF];
    sbik_report rep;
    period_call call = {qd, &rep, SBIK_OK};
    for (int i = 0; i < CLUTTER_DOF; i++) q[i] = (sbik_real)worst_q[0][i];
    CHECK_EQ(clutter_scene_at(&scene, solver, GYM_MODE_SAFE, WORST_K - 1, q), SBIK_OK);
    sbik_method_settings set = worst_rules(lexicographic, budget);
    CHECK_EQ(sbik_solver_enable_method(solver, &set), SBIK_OK);
    CHECK(!SBIK_FAILED(clutter_scene_next(&scene, solver, qd, &rep)));
    for (int i = 0; i < CLUTTER_DOF; i++) scene.q[i] = (sbik_real)worst_q[1][i];
    const measure_count c = measure_run(window, period_thunk, &call);
    CHECK(!SBIK_FAILED(call.status));
    CHECK(sbik_all_finite(CLUTTER_DOF, qd));
    CHECK_EQ(__builtin_popcount(rep.active), 8);
    CHECK_EQ(rep.searched, budget > 0);
    if (budget > 0) CHECK(rep.candidates <= budget);
    printf("measure: clutter %s (%s, %d candidates%s): %lu instructions%s\n", window,
           budget > 0 ? "search" : "tree", rep.candidates, rep.budget_hit ? ", budget hit" : "",
           (unsigned long)c.instructions, c.instructions <= PERIOD_BUDGET ? "" : " (over 168000)");
    return (unsigned long)c.instructions;
}

/* The worst period at the default budget and by the tree, both rule sets. */
static void clutter_worst_periods(void)
{
    static const char *const rule_name[2] = {"nsb", "lex"};
    sbik_method_settings def;
    sbik_method_settings_default(&def);
    for (int lex = 0; lex < 2; lex++) {
        char window[2][48];
        snprintf(window[0], sizeof window[0], "method-search-clutter-worst-%s", rule_name[lex]);
        snprintf(window[1], sizeof window[1], "method-tree-clutter-worst-%s", rule_name[lex]);
        unsigned long search = worst_period(window[0], lex, def.budget);
        unsigned long tree = worst_period(window[1], lex, 0);
        printf("measure: method clutter-worst %s: search / tree %.3f (budget %d)\n", rule_name[lex],
               (double)search / (double)tree, def.budget);
    }
}

#endif /* SBIK_MAX_ENUMERATED >= 8: the tree of the eight */

void suite_clutter(void)
{
    /* the whole run has no window of the cycles mode (make target-cycles):
     * not run there */
    if (measure_cycles_mode()) {
        check_skip("clutter", "no window of the cycles mode");
    } else {
        check_run("clutter: the whole safe run keeps its bounds, every period counted",
                  clutter_run_measured);
    }
#if SBIK_MAX_ENUMERATED >= 8
    check_run("clutter: the worst period, the bounded search against the tree",
              clutter_worst_periods);
#else
    check_skip("clutter: the worst period, the bounded search against the tree", "needs K >= 8");
#endif
}
