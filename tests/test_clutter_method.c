/*
 * test_clutter_method.c - the clutter scenario (docs/clutter.md) under
 * issue 20's method stage (docs/method.md's clutter section): the
 * lexicographic mode (lexicographic composition, selection by errors) by
 * the whole tree and by the bounded search at the default budget.
 *   - every row of both runs stepped and finite, every joint speed within
 *     its limit; the tree's run keeps every bound of the scenario (the
 *     summary's test of every row, the cone's old bound while the new one
 *     settles); in the search's run a bound is crossed only where a step
 *     let its task go (its chosen candidate violated it, or its bound was
 *     lost to the moving sphere: reference §6, §6.1): step safety protects
 *     every other;
 *   - the search decides exactly the rows with more than search_above set
 *     tasks active and walks at most its budget there;
 *   - along the tree's run, a searcher fed the same rows (warm from its
 *     own previous period) returns the tree's velocity wherever reference
 *     §5.2 says its optimum is the tree's: the search stopped at an optimum
 *     (not at its budget), nothing of the tree's step was damped or
 *     dropped, and the tree's choice is valid. That needs the undamped
 *     mode (the default damping acts in every row of this 7-joint arm):
 *     the undamped mode's own run. The default mode's agreement is printed;
 *   - clutter_scene_at at a period of the run steps as the run did there.
 * make test runs the first TEST_COUNT rows of the tree's runs (the search's
 * own run whole), make test-long every row.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sbik_test.h"
#include "real_math.h"
#include "../tools/gym/clutter_run.h"

static sbik_method_settings lexicographic_mode(int budget)
{
    sbik_method_settings set;
    sbik_method_settings_default(&set);
    set.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
    set.selection = SBIK_SELECTION_ERRORS;
    if (budget > 0) {
        set.search = SBIK_SEARCH_BOUNDED;
        set.budget = budget;
    }
    return set;
}

/* The mode undamped: eps at the step's tol, no value damped, those at or
 * below tol dropped (as test_method_runs' exact solver). */
static sbik_method_settings undamped(sbik_method_settings set)
{
    set.lambda_max = 0;
    set.eps = SBIK_DEFAULT_TOL;
    return set;
}

/* 1 when a and b (n) agree to the build's tolerance, relative to max(1, |a|)
 * (sbik-bench --search-table's). */
static int same_velocity(int n, const sbik_real *a, const sbik_real *b)
{
    const double tol = TEST_EPS > 1e-10 ? 1e-4 : 1e-9;
    double scale = 1, gap = 0;
    for (int i = 0; i < n; i++) scale = fmax(scale, fabs((double)a[i]));
    for (int i = 0; i < n; i++) gap = fmax(gap, fabs((double)a[i] - (double)b[i]));
    return gap <= tol * scale;
}

/* Every row stepped, finite, within the speed limits. */
static void check_rows(const clutter_trace *tr)
{
    for (long k = 0; k < tr->rows; k++) {
        const clutter_row *r = &tr->row[k];
        assert_false(SBIK_FAILED(r->status));
        assert_true(test_all_finite(CLUTTER_DOF, r->qd));
        for (int i = 0; i < CLUTTER_DOF; i++)
            assert_true(fabs((double)r->qd[i]) <= (double)tr->world.arm.qdmax[i] * (1 + 1e-6));
    }
}

/* A bound crossed only by a step that let its task go: wherever row k
 * breaks task t's bound in force and row k - 1 kept it, step k - 1 chose a
 * candidate violating t or lost t's bound; at the end of the cone's
 * settling window (its bound tightens there, no step crosses it) the cone
 * must have been let go earlier. Returns the rows broken. */
static long check_let_go(const clutter_trace *tr)
{
    const long settle_end = CLUTTER_K_TIGHTEN + (long)((double)CLUTTER_CONE_SETTLE * 1000 + 0.5);
    long broken = 0;
    for (int t = 0; t < CLUTTER_SET_TASKS; t++) {
        const uint32_t bit = 1u << t;
        long let_go = -1;
        for (long k = 1; k < tr->rows; k++) {
            const clutter_row *r = &tr->row[k], *prev = &tr->row[k - 1];
            if ((prev->violated | prev->lost) & bit) let_go = k - 1;
            if (clutter_row_keeps(&tr->world, r, k, t)) continue;
            broken++;
            if (!clutter_row_keeps(&tr->world, prev, k - 1, t) && k != settle_end) continue;
            if (k == settle_end ? let_go < 0 : !((prev->violated | prev->lost) & bit))
                fail_msg("%s crossed its bound at row %ld with no step that let it go",
                         clutter_task_name(t), k);
        }
    }
    return broken;
}

/* The search decided the rows above its threshold, within its budget. */
static void check_search_rows(const clutter_trace *tr)
{
    const sbik_method_settings *m = &tr->method;
    for (long k = 0; k < tr->rows; k++) {
        const clutter_row *r = &tr->row[k];
        int active = __builtin_popcount(r->active);
        assert_int_equal(r->searched, active > m->search_above);
        if (r->searched) assert_true(r->candidates <= m->budget);
        if (!r->searched) assert_int_equal(r->candidates, 1 << active);
        assert_int_equal(r->saturated, 0);
    }
}

/* The search's own run at the default budget: the rows, the let-go rule,
 * the rows it decided. */
static void test_search_run_lets_go_only_by_priority(void **state)
{
    (void)state;
    sbik_method_settings def, set;
    sbik_method_settings_default(&def);
    set = lexicographic_mode(def.budget);
    clutter_trace tr;
    clutter_summary sum;
    assert_int_equal(clutter_run_with(GYM_MODE_SAFE, CLUTTER_STEPS, &set, &tr), SBIK_OK);
    check_rows(&tr);
    check_search_rows(&tr);
    long broken = check_let_go(&tr);
    clutter_summarize(&tr, &sum);
    printf("clutter, lexicographic search (budget %d), own run: %ld rows searched, %ld at the "
           "budget; most active %d; %ld rows outside a bound (cone %ld), each after a step "
           "that let its task go\n",
           set.budget, sum.searched_rows, sum.budget_rows, sum.active_max, broken,
           sum.violations[CLUTTER_TASK_CONE]);
    clutter_trace_free(&tr);
}

typedef struct {
    long rows, searched, agree, more_violations, budget_hit, optimum_rows;
    int most_active;
} agreement;

static sbik_solver tree_solver, search_solver;
static sbik_chain chain;

static int bits(uint32_t x)
{
    return __builtin_popcount(x);
}

/*
 * The tree's own run (rules tree, rows 0..steps) with a searcher (rules
 * search) fed every row's data beside it, warm from its own previous
 * period: their velocities compared row by row; where reference §5.2
 * promises the tree's answer (the search stopped at an optimum, the tree's
 * step undamped, its choice valid) they must be equal. At row at, the
 * tree's q and velocity into q_at, qd_at.
 */
static void tree_beside_search(const sbik_method_settings *tree, const sbik_method_settings *search,
                               long steps, long at, sbik_real *q_at, sbik_real *qd_at, agreement *a)
{
    clutter_world w;
    sbik_real q[CLUTTER_DOF];
    memset(a, 0, sizeof *a);
    assert_int_equal(clutter_setup(&w, &chain, &tree_solver, GYM_MODE_SAFE), SBIK_OK);
    assert_int_equal(clutter_setup(&w, &chain, &search_solver, GYM_MODE_SAFE), SBIK_OK);
    assert_int_equal(sbik_solver_enable_method(&tree_solver, tree), SBIK_OK);
    assert_int_equal(sbik_solver_enable_method(&search_solver, search), SBIK_OK);
    clutter_initial_q(&w, q);
    for (long k = 0; k <= steps; k++) {
        sbik_real qt[CLUTTER_DOF], qs[CLUTTER_DOF];
        sbik_report rt, rs;
        assert_int_equal(clutter_prepare(&w, &chain, &tree_solver, q, k), SBIK_OK);
        assert_int_equal(clutter_prepare(&w, &chain, &search_solver, q, k), SBIK_OK);
        assert_false(SBIK_FAILED(sbik_solver_step(&tree_solver, CLUTTER_DT, qt, &rt)));
        assert_false(SBIK_FAILED(sbik_solver_step(&search_solver, CLUTTER_DT, qs, &rs)));
        assert_true(test_all_finite(CLUTTER_DOF, qt));
        assert_true(test_all_finite(CLUTTER_DOF, qs));
        int same = same_velocity(CLUTTER_DOF, qt, qs);
        a->rows++;
        a->searched += rs.searched;
        a->agree += same;
        a->more_violations += bits(rs.violated) > bits(rt.violated);
        a->budget_hit += rs.budget_hit;
        if (bits(rt.active) > a->most_active) a->most_active = bits(rt.active);
        if (rs.searched && !rs.budget_hit && !rt.damped && rt.violated == 0) {
            a->optimum_rows++;
            if (!same)
                fail_msg("row %ld: the search's optimum (mask 0x%x) is not the tree's (0x%x)", k,
                         (unsigned)rs.mask, (unsigned)rt.mask);
        }
        if (k == at) {
            memcpy(q_at, q, sizeof q);
            memcpy(qd_at, qt, sizeof qt);
        }
        sbik_integrate(CLUTTER_DOF, CLUTTER_DT, qt, q);
    }
}

static void print_agreement(const char *what, const agreement *a)
{
    printf("clutter, %s: %ld rows (at most %d active), %ld searched, %ld (%.2f %%) the tree's "
           "velocity, %ld with more violations, %ld at the budget; %ld rows where the search's "
           "optimum is the tree's (reference 5.2), all equal\n",
           what, a->rows, a->most_active, a->searched, a->agree,
           100.0 * (double)a->agree / (double)a->rows, a->more_violations, a->budget_hit,
           a->optimum_rows);
}

/* The lexicographic tree's own run: every row stepped and finite, a bound
 * crossed only where a step let its task go; in the double build every
 * bound kept (the float build lets the cone go: docs/method.md). */
static void test_tree_run_keeps_every_bound(void **state)
{
    (void)state;
    sbik_method_settings set = lexicographic_mode(0);
    clutter_trace tr;
    clutter_summary sum;
    long steps = TEST_COUNT(CLUTTER_STEPS, 3000);
    assert_int_equal(clutter_run_with(GYM_MODE_SAFE, steps, &set, &tr), SBIK_OK);
    check_rows(&tr);
    long broken = check_let_go(&tr);
    clutter_summarize(&tr, &sum);
    for (long k = 0; k < tr.rows; k++) assert_int_equal(tr.row[k].searched, 0);
    printf("clutter, lexicographic tree, own run: %ld rows, most active %d (%ld rows), %ld rows "
           "outside a bound (cone %ld), each after a step that let its task go\n",
           tr.rows, sum.active_max, sum.active_max_rows, broken, sum.violations[CLUTTER_TASK_CONE]);
    if (TEST_EPS < 1e-10) {
        for (int t = 0; t < CLUTTER_SET_TASKS; t++)
            if (sum.violations[t])
                fail_msg("the tree's run left %s's bound in %ld rows", clutter_task_name(t),
                         sum.violations[t]);
        assert_true(sum.all_ok);
    }
    clutter_trace_free(&tr);
}

/*
 * The undamped mode: every active task decided by the search (threshold 0)
 * along the tree's run, equal where §5.2 promises it; the default mode's
 * agreement at the default threshold printed. Then clutter_scene_at at a
 * row after every switch steps as the run did there.
 */
static void test_search_beside_the_tree(void **state)
{
    (void)state;
    sbik_method_settings def;
    sbik_method_settings_default(&def);
    sbik_method_settings tree = undamped(lexicographic_mode(0));
    /* (the cap: at the default budget of 8 the search certifies an optimum
     * in few of the undamped rows, having 1 + 1 + k candidates to walk) */
    sbik_method_settings search = undamped(lexicographic_mode(SBIK_SEARCH_BUDGET));
    search.search_above = 0;
    long steps = TEST_COUNT(CLUTTER_STEPS, 3000), at = CLUTTER_K_TIGHTEN + 100;
    sbik_real q_at[CLUTTER_DOF], qd_at[CLUTTER_DOF];
    agreement a;
    tree_beside_search(&tree, &search, steps, at, q_at, qd_at, &a);
    print_agreement("undamped lexicographic, threshold 0, budget SBIK_SEARCH_BUDGET", &a);
    assert_true(a.optimum_rows >= 100); /* the promise is tested, not vacuous */

    /* the scene at row `at` of that run steps as the run did */
    static clutter_scene sc;
    sbik_real qd[CLUTTER_DOF];
    sbik_report rep;
    assert_int_equal(clutter_scene_at(&sc, &tree_solver, GYM_MODE_SAFE, at, q_at), SBIK_OK);
    assert_int_equal(sbik_solver_enable_method(&tree_solver, &tree), SBIK_OK);
    assert_int_equal(sc.k, at);
    assert_false(SBIK_FAILED(clutter_scene_next(&sc, &tree_solver, qd, &rep)));
    assert_true(same_velocity(CLUTTER_DOF, qd_at, qd));
    assert_int_equal(clutter_scene_at(&sc, &tree_solver, GYM_MODE_SAFE, -1, q_at), SBIK_ERR_PARAM);
    assert_int_equal(clutter_scene_at(&sc, &tree_solver, GYM_MODE_SAFE, CLUTTER_STEPS + 1, q_at),
                     SBIK_ERR_PARAM);

    if (!test_long()) return; /* (a third whole run: make test-long) */
    sbik_method_settings lex = lexicographic_mode(0), lex_search = lexicographic_mode(def.budget);
    tree_beside_search(&lex, &lex_search, CLUTTER_STEPS, -1, q_at, qd_at, &a);
    print_agreement("lexicographic (default damping)", &a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tree_run_keeps_every_bound),
        cmocka_unit_test(test_search_run_lets_go_only_by_priority),
        cmocka_unit_test(test_search_beside_the_tree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
