/*
 * test_method.c - issue 20's method stage (method.c): the lexicographic
 * composition of reference §4.1 against the hierarchical QP of
 * tests/hqp_ref.h, candidate by candidate, on random problems.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sbik_test.h"
#include "method_problems.h"
#include "method_internal.h"
#include "real_math.h"

static sbik_solver solver;

/* The rules of a mode: composition, selection, budget; eps, lambda_max
 * of the lexicographic composition. */
static sbik_method_rules rules_of(int composition, int selection, int budget, sbik_real eps,
                                  sbik_real lambda_max)
{
    sbik_method_rules r;
    memset(&r, 0, sizeof r);
    r.composition = composition;
    r.selection = selection;
    r.budget = budget;
    r.search_above = 4;
    r.eps = eps;
    r.lambda_max = lambda_max;
    r.grid = SBIK_METHOD_DEFAULT_GRID;
    return r;
}

/* ---- every candidate of the tree against the equality hierarchy ---- */

typedef struct {
    const hqp_problem *h;
    double rank_tol;
    int checked;
    double worst; /* largest difference over max(1, |qdot|) */
} candidate_check;

static void check_candidate(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                            uint32_t violated)
{
    (void)norm;
    (void)violated;
    candidate_check *c = (candidate_check *)user;
    double x[HQP_MAX_JOINTS], scale = 1, gap = 0;
    /* mask bit b: the b-th active set task, the b-th inequality level */
    assert_int_equal(hqp_equality_hierarchy(c->h, mask, c->rank_tol, x), HQP_OK);
    for (int i = 0; i < n; i++) scale = fabs(x[i]) > scale ? fabs(x[i]) : scale;
    for (int i = 0; i < n; i++) {
        double d = fabs((double)qdot[i] - x[i]) / scale;
        gap = d > gap ? d : gap;
    }
    if (gap > c->worst) c->worst = gap;
    c->checked++;
}

/*
 * Without damping (lambda_max 0) a candidate of the lexicographic
 * composition is the lexicographic least-squares point of its tasks, the
 * included set tasks met as equalities j q = sigma_dot_ref: hqp_ref's
 * equality hierarchy of that choice, whatever the order and rank of the
 * levels. Both methods, every candidate of 1,000 random problems.
 */
static void test_candidates_are_equality_hierarchies(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 4242);
    sbik_settings params;
    sbik_settings_default(&params);
    params.lambda_max = 0;
    /* (float: its rounding through up to nine levels of random, at times
     * badly conditioned, rows: 93 % of the candidates are within 1e-5, 99 %
     * within 1e-4, all within 1e-2; the hierarchy then drops what the
     * build's tol drops) */
    const double tol = TEST_EPS > 1e-10 ? 1e-2 : 1e-8;
    int count = TEST_COUNT(1000, 100), checked = 0;
    double worst = 0;
    for (int trial = 0; trial < count; trial++) {
        mp_problem p;
        hqp_problem h;
        mp_random(&rng, &p, 7, 3, 6);
        mp_to_hqp(&p, 0, &h);
        for (int method = 0; method < 2; method++) {
            assert_int_equal(mp_setup(&p, &solver, &params, SBIK_INCLUSION_PUSH_BACK), SBIK_OK);
            sbik_method_rules r =
                rules_of(SBIK_COMPOSE_LEXICOGRAPHIC, SBIK_SELECT_BY_NORM, 0, SBIK_DEFAULT_TOL, 0);
            r.method = method;
            assert_int_equal(sbik_method_apply(sbik_solver_impl_of(&solver), &r), SBIK_OK);
            candidate_check c = {&h, TEST_EPS > 1e-10 ? 1e-5 : HQP_RANK_TOL, 0, 0};
            assert_int_equal(sbik_solver_set_trace(&solver, check_candidate, &c), SBIK_OK);
            sbik_real qdot[SBIK_MAX_JOINTS];
            sbik_report rep;
            assert_false(SBIK_FAILED(sbik_solver_step(&solver, SBIK_R(0.001), qdot, &rep)));
            assert_int_equal(c.checked, rep.candidates);
            if (!(c.worst <= tol))
                fail_msg("problem %d (method %d): a candidate %.3g from its hierarchy", trial,
                         method, c.worst);
            worst = c.worst > worst ? c.worst : worst;
            checked += c.checked;
        }
    }
    printf("lexicographic candidates: %d of %d problems, both methods, within %.2g of the "
           "equality hierarchy\n",
           checked, count, worst);
}

typedef struct {
    int count;
    uint32_t mask[256];
    sbik_real qdot[256][SBIK_MAX_JOINTS];
} candidate_log;

static void log_candidate(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                          uint32_t violated)
{
    (void)norm;
    (void)violated;
    candidate_log *log = (candidate_log *)user;
    if (log->count >= 256) return;
    log->mask[log->count] = mask;
    memcpy(log->qdot[log->count], qdot, (size_t)n * sizeof *qdot);
    log->count++;
}

/*
 * With the lexicographic composition's damping (eps = lambda_max = 0.15)
 * the two methods still agree candidate by candidate: the projectors are
 * exact (reference §4.1), so the recursive one is the stacked one, and the
 * damped W^+ is the same law on the same W. (Under NSB they differ near
 * singularities by design: reference §4.)
 */
static void test_methods_agree_under_damping(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 31);
    static candidate_log logs[2];
    int count = TEST_COUNT(500, 50), compared = 0;
    double worst = 0;
    for (int trial = 0; trial < count; trial++) {
        mp_problem p;
        mp_random(&rng, &p, 7, 3, 6);
        for (int method = 0; method < 2; method++) {
            sbik_method_rules r = rules_of(SBIK_COMPOSE_LEXICOGRAPHIC, SBIK_SELECT_BY_ERRORS, 0,
                                           SBIK_METHOD_DEFAULT_EPS, SBIK_METHOD_DEFAULT_EPS);
            sbik_settings params;
            sbik_settings_default(&params);
            assert_int_equal(mp_setup(&p, &solver, &params, SBIK_INCLUSION_DEFAULT), SBIK_OK);
            r.method = method;
            assert_int_equal(sbik_method_apply(sbik_solver_impl_of(&solver), &r), SBIK_OK);
            logs[method].count = 0;
            assert_int_equal(sbik_solver_set_trace(&solver, log_candidate, &logs[method]), SBIK_OK);
            sbik_real qdot[SBIK_MAX_JOINTS];
            sbik_report rep;
            assert_false(SBIK_FAILED(sbik_solver_step(&solver, SBIK_R(0.001), qdot, &rep)));
        }
        assert_int_equal(logs[0].count, logs[1].count);
        for (int c = 0; c < logs[0].count; c++) {
            assert_int_equal(logs[0].mask[c], logs[1].mask[c]);
            double scale = 1, gap = 0;
            for (int i = 0; i < p.n; i++) scale = fmax(scale, fabs((double)logs[1].qdot[c][i]));
            for (int i = 0; i < p.n; i++)
                gap = fmax(gap, fabs((double)logs[0].qdot[c][i] - (double)logs[1].qdot[c][i]));
            worst = fmax(worst, gap / scale);
            compared++;
        }
    }
    printf("lexicographic, damped: %d candidates of both methods within %.2g\n", compared, worst);
    assert_true(worst <= (TEST_EPS > 1e-10 ? 1e-2 : 1e-8));
}

/* ---- selection by task errors against the HQP (reference §5.1) ---- */

/* The relative gap max |a - b| / max(1, |b|). */
static double relative_gap(int n, const sbik_real *a, const double *b)
{
    double scale = 1, gap = 0;
    for (int i = 0; i < n; i++) scale = fabs(b[i]) > scale ? fabs(b[i]) : scale;
    for (int i = 0; i < n; i++) {
        double d = fabs((double)a[i] - b[i]);
        gap = d > gap ? d : gap;
    }
    return gap / scale;
}

/* The tolerance of "equal" (issue 20: 1e-6 relative in double; float: its
 * rounding through the levels, 2e-3, see test_candidates_...). */
#define EQUAL_TOL (TEST_EPS > 1e-10 ? 2e-3 : 1e-6)

/*
 * Reference §8's example (its own damping: none) with the lexicographic
 * composition and selection by errors: the candidate that excludes b meets
 * every task, the third exactly, x = (-0.03, -0.07, 0.04) (test_hqp_ref
 * finds it by hand), where both of the paper's candidates leave c an
 * error; held or pushed back alike (b does not bind), by both methods.
 */
static void test_paper_example_meets_the_third_task(void **state)
{
    (void)state;
    const sbik_real a[3] = {1, 0, 1}, b[3] = {0, 1, 0}, c[3] = {1, 1, 0};
    const sbik_real ea = SBIK_R(0.01), ec = SBIK_R(-0.1),
                    want[3] = {SBIK_R(-0.03), SBIK_R(-0.07), SBIK_R(0.04)};
    const sbik_task_spec eq = {SBIK_TASK_EQUALITY, 1, 1, 0, 0, 0, 0, 0, SBIK_INCLUSION_DEFAULT};
    for (int held = 0; held < 2; held++) {
        const sbik_task_spec spec = {
            SBIK_TASK_SET, 1,           1,
            -INFINITY,     SBIK_R(1.1), -INFINITY,
            SBIK_R(1.0),   0,           held ? SBIK_INCLUSION_HOLD : SBIK_INCLUSION_PUSH_BACK};
        for (int method = 0; method < 2; method++) {
            sbik_settings params;
            sbik_settings_default(&params);
            params.lambda_max = 0;
            params.safety = 0;
            assert_int_equal(sbik_solver_init(&solver, 3, &params), SBIK_OK);
            assert_int_equal(sbik_solver_add_task(&solver, &eq, NULL), SBIK_OK);
            assert_int_equal(sbik_solver_add_task(&solver, &spec, NULL), SBIK_OK);
            assert_int_equal(sbik_solver_add_task(&solver, &eq, NULL), SBIK_OK);
            sbik_method_rules r =
                rules_of(SBIK_COMPOSE_LEXICOGRAPHIC, SBIK_SELECT_BY_ERRORS, 0, SBIK_DEFAULT_TOL, 0);
            sbik_solver_impl *impl = sbik_solver_impl_of(&solver);
            r.method = method;
            assert_int_equal(sbik_method_apply(impl, &r), SBIK_OK);
            const sbik_real sigma = SBIK_R(1.005);
            assert_int_equal(sbik_solver_feed(&solver, 0, a, &ea, NULL), SBIK_OK);
            assert_int_equal(sbik_solver_feed(&solver, 1, b, &sigma, NULL), SBIK_OK);
            assert_int_equal(sbik_solver_feed(&solver, 2, c, &ec, NULL), SBIK_OK);
            sbik_real qdot[3];
            sbik_report rep;
            assert_int_equal(sbik_solver_step(&solver, 1, qdot, &rep), SBIK_OK);
            assert_vec_near(3, qdot, want, 20 * TEST_EPS);
            assert_int_equal(rep.mask, 0u);
            assert_int_equal(rep.candidates, 2);
            assert_int_equal(rep.violated, 0u);
            assert_near(qdot[0] + qdot[1], ec, 20 * TEST_EPS); /* the third task, met */
        }
    }
}

typedef struct {
    int problems, equal, equal_undamped_rows, undamped_rows, worse, binding;
    double worst_equal_gap;
} hqp_tally;

/* One random problem, one way: the step against the HQP's answer (itself
 * KKT-checked by the caller). */
static void compare_with_hqp(const mp_problem *p, const hqp_problem *h, const hqp_solution *hs,
                             int held, int method, sbik_real lambda_max, hqp_tally *tally)
{
    sbik_settings params;
    sbik_settings_default(&params);
    assert_int_equal(
        mp_setup(p, &solver, &params, held ? SBIK_INCLUSION_HOLD : SBIK_INCLUSION_PUSH_BACK),
        SBIK_OK);
    sbik_real eps = lambda_max > 0 ? SBIK_METHOD_DEFAULT_EPS : SBIK_DEFAULT_TOL;
    sbik_method_rules r =
        rules_of(SBIK_COMPOSE_LEXICOGRAPHIC, SBIK_SELECT_BY_ERRORS, 0, eps, lambda_max);
    r.method = method;
    assert_int_equal(sbik_method_apply(sbik_solver_impl_of(&solver), &r), SBIK_OK);
    sbik_real qdot[SBIK_MAX_JOINTS], hq[SBIK_MAX_JOINTS];
    sbik_report rep;
    assert_false(SBIK_FAILED(sbik_solver_step(&solver, SBIK_R(0.001), qdot, &rep)));
    assert_true(test_all_finite(p->n, qdot));
    for (int i = 0; i < p->n; i++) hq[i] = (sbik_real)hs->qdot[i];
    double gap = relative_gap(p->n, qdot, hs->qdot);
    int equal = gap <= EQUAL_TOL;
    tally->problems++;
    tally->equal += equal;
    if (equal && gap > tally->worst_equal_gap) tally->worst_equal_gap = gap;
    /* where no pseudoinverse of the step damped a value, the answer is the
     * exact one's, whatever the law */
    if (!rep.damped) {
        tally->undamped_rows++;
        tally->equal_undamped_rows += equal;
    }
    /* errors never lexicographically worse than the HQP's beyond the grid */
    tally->worse += hqp_compare_real(h, qdot, hq, (double)SBIK_METHOD_DEFAULT_GRID) > 0;
}

/*
 * 2,000 random problems of up to 7 joints with 1-3 equality tasks and 1-6
 * active set tasks, each against hqp_ref's answer (checked against the KKT
 * conditions), held and pushed back, by both methods. Without damping
 * (lambda_max 0) the step is the HQP's answer in at least 98 % of them
 * (issue 20) and its errors never lexicographically worse on the grid;
 * with the lexicographic composition's own damping (eps = lambda_max =
 * 0.15) it is wherever the step damped nothing, and the rest is the damped
 * law's own answer (reference §4.1): the share is printed.
 */
static void test_random_problems_equal_the_hqp(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 2020);
    hqp_tally exact = {0}, damped = {0};
    int count = TEST_COUNT(2000, 200), kkt_binding = 0;
    for (int trial = 0; trial < count; trial++) {
        mp_problem p;
        mp_random(&rng, &p, 7, 3, 6);
        for (int held = 0; held < 2; held++) {
            hqp_problem h;
            hqp_solution hs;
            hqp_kkt_report kkt;
            mp_to_hqp(&p, held, &h);
            assert_int_equal(hqp_solve(&h, NULL, &hs), HQP_OK);
            assert_true(hqp_check_kkt(&h, hs.qdot, HQP_KKT_TOL, &kkt));
            kkt_binding += kkt.binding_rows;
            for (int method = 0; method < 2; method++) {
                compare_with_hqp(&p, &h, &hs, held, method, 0, &exact);
                compare_with_hqp(&p, &h, &hs, held, method, SBIK_METHOD_DEFAULT_EPS, &damped);
            }
        }
    }
    printf("lexicographic, select errors, %d random problems held and pushed back, both methods:\n"
           "  undamped: %d of %d equal the HQP (%.2f %%, within %.2g), %d with worse errors\n"
           "  damped (eps = lambda_max = 0.15): %d of %d equal (%.2f %%); %d of the %d where "
           "nothing was damped; %d with worse errors\n",
           count, exact.equal, exact.problems, 100.0 * exact.equal / exact.problems,
           exact.worst_equal_gap, exact.worse, damped.equal, damped.problems,
           100.0 * damped.equal / damped.problems, damped.equal_undamped_rows, damped.undamped_rows,
           damped.worse);
    assert_true(kkt_binding >= count / 4);
    assert_true(exact.equal * 100 >= 98 * exact.problems);
    /* (float: a candidate's errors carry its rounding, up to 1e-4 of its
     * reference on these problems, near a cell's edge on either side: 1 %
     * of them) */
    if (TEST_EPS > 1e-10) {
        assert_true(exact.worse * 50 <= exact.problems);
        assert_true(damped.equal_undamped_rows * 50 >= damped.undamped_rows * 49);
    } else {
        assert_int_equal(exact.worse, 0);
        assert_int_equal(damped.equal_undamped_rows, damped.undamped_rows);
    }
}

/* ---- the bounded search (reference §5.2) ---- */

/* A random problem with at least `sets` set tasks (the search decides
 * them all above SBIK_SEARCH_ABOVE). */
static void random_with_sets(test_rng *rng, mp_problem *p, int sets, int max_set)
{
    for (;;) {
        mp_random(rng, p, 7, 3, max_set);
        int count = 0;
        for (int l = 0; l < p->levels; l++) count += p->level[l].kind == HQP_INEQUALITY;
        if (count >= sets) return;
    }
}

/* The masks of the candidates a step walked, in order (a trace). */
typedef struct {
    int count;
    uint32_t mask[SBIK_SEARCH_BUDGET];
} walked_masks;

static void record_mask(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                        uint32_t violated)
{
    (void)n;
    (void)qdot;
    (void)norm;
    (void)violated;
    walked_masks *w = (walked_masks *)user;
    if (w->count < SBIK_SEARCH_BUDGET) w->mask[w->count] = mask;
    w->count++;
}

/* One step of p by rules (the search's budget in them); walked, when
 * given, records the candidates the step walked. */
static void step_with(const mp_problem *p, const sbik_method_rules *r, int method, sbik_real *qdot,
                      sbik_report *rep, walked_masks *walked)
{
    sbik_settings params;
    sbik_settings_default(&params);
    assert_int_equal(mp_setup(p, &solver, &params, SBIK_INCLUSION_DEFAULT), SBIK_OK);
    sbik_method_rules rules = *r;
    rules.method = method;
    assert_int_equal(sbik_method_apply(sbik_solver_impl_of(&solver), &rules), SBIK_OK);
    if (walked) {
        walked->count = 0;
        assert_int_equal(sbik_solver_set_trace(&solver, record_mask, walked), SBIK_OK);
    }
    assert_false(SBIK_FAILED(sbik_solver_step(&solver, SBIK_R(0.001), qdot, rep)));
    if (walked) assert_int_equal(sbik_solver_set_trace(&solver, NULL, NULL), SBIK_OK);
}

typedef struct {
    uint32_t mask;
    int found;
    sbik_real qdot[SBIK_MAX_JOINTS];
} mask_probe;

static void probe_mask(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                       uint32_t violated)
{
    (void)norm;
    (void)violated;
    mask_probe *probe = (mask_probe *)user;
    if (mask != probe->mask) return;
    probe->found = 1;
    memcpy(probe->qdot, qdot, (size_t)n * sizeof *qdot);
}

/*
 * Cold random problems with more active set tasks than the threshold: the
 * search decides every one (none forced in), walks at most its budget,
 * and what it returns is the tree's candidate of the same mask (to
 * rounding: a walk from a saved state is the tree's walk); with the
 * lexicographic rules it returns the exhaustive tree's velocity (1e-9) in
 * at least 95 % of them (issue 20). Both methods.
 */
static void test_search_finds_the_tree_answer_cold(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 77);
    int count = TEST_COUNT(1000, 60), agree = 0, more_violations = 0;
    for (int trial = 0; trial < count; trial++) {
        mp_problem p;
        random_with_sets(&rng, &p, SBIK_SEARCH_ABOVE + 1, 6);
        for (int method = 0; method < 2; method++) {
            sbik_method_rules tree = rules_of(SBIK_COMPOSE_LEXICOGRAPHIC, SBIK_SELECT_BY_ERRORS, 0,
                                              SBIK_METHOD_DEFAULT_EPS, SBIK_METHOD_DEFAULT_EPS);
            sbik_method_rules search = tree;
            search.budget = SBIK_SEARCH_BUDGET;
            search.search_above = SBIK_SEARCH_ABOVE;
            sbik_real qt[SBIK_MAX_JOINTS], qs[SBIK_MAX_JOINTS];
            sbik_report rt, rs;
            walked_masks walked;
            step_with(&p, &tree, method, qt, &rt, NULL);
            step_with(&p, &search, method, qs, &rs, &walked);
            assert_int_equal(rt.searched, 0);
            assert_int_equal(rs.searched, 1);
            assert_int_equal(rs.saturated, 0);
            assert_int_equal(rs.enumerated, rt.enumerated);
            assert_true(rs.candidates >= 1 && rs.candidates <= SBIK_SEARCH_BUDGET);
            assert_int_equal(rs.budget_hit, rs.candidates == SBIK_SEARCH_BUDGET);
            /* the candidates walked are the report's, the one that includes
             * every task first, and no mask twice */
            assert_int_equal(walked.count, rs.candidates);
            uint32_t all = rs.enumerated >= 32 ? 0xFFFFFFFFu : ((uint32_t)1 << rs.enumerated) - 1;
            assert_int_equal(walked.mask[0], all);
            for (int i = 0; i < walked.count; i++)
                for (int j = 0; j < i; j++) assert_int_not_equal(walked.mask[i], walked.mask[j]);
            /* the search's answer is the tree's candidate of its mask */
            mask_probe probe = {rs.mask, 0, {0}};
            assert_int_equal(sbik_solver_set_trace(&solver, probe_mask, &probe), SBIK_OK);
            sbik_report rp;
            sbik_real qp[SBIK_MAX_JOINTS];
            tree.budget = 0;
            assert_int_equal(mp_feed(&p, &solver), SBIK_OK);
            tree.method = method;
            assert_int_equal(sbik_method_apply(sbik_solver_impl_of(&solver), &tree), SBIK_OK);
            assert_false(SBIK_FAILED(sbik_solver_step(&solver, SBIK_R(0.001), qp, &rp)));
            assert_true(probe.found);
            double scale = 1, gap = 0, tgap = 0;
            for (int i = 0; i < p.n; i++)
                scale = fabs((double)qt[i]) > scale ? fabs((double)qt[i]) : scale;
            for (int i = 0; i < p.n; i++) {
                gap = fmax(gap, fabs((double)qs[i] - (double)probe.qdot[i]));
                tgap = fmax(tgap, fabs((double)qs[i] - (double)qt[i]));
            }
            assert_true(gap <= 64 * TEST_EPS * scale);
            agree += tgap <= (TEST_EPS > 1e-10 ? 1e-4 : 1e-9) * scale;
            more_violations += __builtin_popcount(rs.violated) > __builtin_popcount(rt.violated);
        }
    }
    printf("search, lexicographic rules, budget %d, cold: %d of %d problems with more than %d "
           "active set tasks return the tree's velocity, %d with more violations\n",
           SBIK_SEARCH_BUDGET, agree, 2 * count, SBIK_SEARCH_ABOVE, more_violations);
    /* (the 60 problems of make test are a small sample of the 1,000) */
    assert_true(agree * 100 >= (test_long() ? 95 : 85) * 2 * count);
}

/* ---- the settings (sbik_solver_enable_method) ---- */

/* The defaults are the paper's method: enabling them (or NULL) installs
 * nothing, and a step is the default solver's to the bit. */
static void test_default_settings_are_the_papers_method(void **state)
{
    (void)state;
    sbik_method_settings set;
    sbik_method_settings_default(&set);
    assert_null(sbik_method_settings_why(&set));
    assert_int_equal(set.method, SBIK_METHOD_SHARED_PREFIX);
    assert_int_equal(set.composition, SBIK_COMPOSITION_NSB);
    assert_int_equal(set.selection, SBIK_SELECTION_NORM);
    assert_int_equal(set.search, SBIK_SEARCH_EXHAUSTIVE);
    assert_int_equal(set.budget, SBIK_SEARCH_BUDGET < 8 ? SBIK_SEARCH_BUDGET : 8);
    assert_int_equal(set.search_above, SBIK_SEARCH_ABOVE);
    test_rng rng;
    test_rng_seed(&rng, 8);
    for (int trial = 0; trial < 20; trial++) {
        mp_problem p;
        mp_random(&rng, &p, 7, 3, 6);
        sbik_real plain[SBIK_MAX_JOINTS], enabled[SBIK_MAX_JOINTS];
        sbik_report rp, re;
        assert_int_equal(mp_setup(&p, &solver, NULL, SBIK_INCLUSION_DEFAULT), SBIK_OK);
        assert_false(SBIK_FAILED(sbik_solver_step(&solver, SBIK_R(0.001), plain, &rp)));
        for (int twice = 0; twice < 2; twice++) {
            assert_int_equal(mp_setup(&p, &solver, NULL, SBIK_INCLUSION_DEFAULT), SBIK_OK);
            assert_int_equal(sbik_solver_enable_method(&solver, twice ? NULL : &set), SBIK_OK);
            assert_null(sbik_solver_impl_of(&solver)->enumerate);
            assert_null(sbik_solver_impl_of(&solver)->work);
            assert_false(SBIK_FAILED(sbik_solver_step(&solver, SBIK_R(0.001), enabled, &re)));
            assert_memory_equal(plain, enabled, (size_t)p.n * sizeof *plain);
            assert_memory_equal(&rp, &re, sizeof rp);
        }
    }
}

/* Every refusal of the house's table: its status and why text, nothing
 * changed (the solver keeps the method it had). */
static void test_settings_refusals(void **state)
{
    (void)state;
    static const struct {
        int field;
        double value;
        sbik_status status;
    } bad[] = {
        {0, 2, SBIK_ERR_PARAM},
        {0, -1, SBIK_ERR_PARAM},
        {1, 2, SBIK_ERR_PARAM},
        {2, 7, SBIK_ERR_PARAM},
        {3, 2, SBIK_ERR_PARAM},
        {4, 0, SBIK_ERR_PARAM},
        {4, -3, SBIK_ERR_PARAM},
        {4, SBIK_SEARCH_BUDGET + 1, SBIK_ERR_PARAM},
        {5, -1, SBIK_ERR_PARAM},
        {5, SBIK_MAX_ENUMERATED + 1, SBIK_ERR_PARAM},
        {6, -0.1, SBIK_ERR_PARAM},
        {6, NAN, SBIK_ERR_NONFINITE},
        {6, INFINITY, SBIK_ERR_NONFINITE},
        {6, 1e51, SBIK_ERR_RANGE},
        {7, -1, SBIK_ERR_PARAM},
        {7, -INFINITY, SBIK_ERR_NONFINITE},
        {8, 0, SBIK_ERR_PARAM},
        {8, -1e-9, SBIK_ERR_PARAM},
        {8, NAN, SBIK_ERR_NONFINITE},
        {8, 1e300, SBIK_ERR_RANGE},
    };
    mp_problem p;
    test_rng rng;
    test_rng_seed(&rng, 9);
    mp_random(&rng, &p, 5, 2, 4);
    assert_int_equal(mp_setup(&p, &solver, NULL, SBIK_INCLUSION_DEFAULT), SBIK_OK);
    sbik_method_settings good;
    sbik_method_settings_default(&good);
    good.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
    good.selection = SBIK_SELECTION_ERRORS;
    good.search = SBIK_SEARCH_BOUNDED;
    assert_int_equal(sbik_solver_enable_method(&solver, &good), SBIK_OK);
    sbik_solver_impl *impl = sbik_solver_impl_of(&solver);
    sbik_method_rules before = impl->rules;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sbik_method_settings set = good;
        sbik_real v = (sbik_real)bad[i].value;
        /* (1e51 is beyond float: the float build's range test is 1e9) */
        if (bad[i].status == SBIK_ERR_RANGE && TEST_EPS > 1e-10) v = SBIK_R(1e9);
        switch (bad[i].field) {
        case 0: set.method = (sbik_method)(int)bad[i].value; break;
        case 1: set.composition = (sbik_composition)(int)bad[i].value; break;
        case 2: set.selection = (sbik_selection)(int)bad[i].value; break;
        case 3: set.search = (sbik_search)(int)bad[i].value; break;
        case 4: set.budget = (int)bad[i].value; break;
        case 5: set.search_above = (int)bad[i].value; break;
        case 6: set.eps = v; break;
        case 7: set.lambda_max = v; break;
        default: set.grid = v; break;
        }
        assert_non_null(sbik_method_settings_why(&set));
        assert_int_equal(sbik_solver_enable_method(&solver, &set), bad[i].status);
        assert_memory_equal(&impl->rules, &before, sizeof before);
    }
    /* a budget out of range is no refusal for the whole tree, which has none */
    sbik_method_settings tree = good;
    tree.search = SBIK_SEARCH_EXHAUSTIVE;
    tree.budget = 0;
    assert_null(sbik_method_settings_why(&tree));
    /* nor a grid for the norm, which reads none: settings zeroed but for
     * the method are the paper's rules */
    sbik_method_settings zeroed;
    memset(&zeroed, 0, sizeof zeroed);
    zeroed.method = SBIK_METHOD_REFERENCE;
    assert_null(sbik_method_settings_why(&zeroed));
    assert_string_equal(sbik_method_settings_why(NULL), "no settings given");
    assert_int_equal(sbik_solver_enable_method(NULL, &good), SBIK_ERR_NULL);
    /* inclusion (the task spec's): a known value */
    int set_id = -1;
    for (int t = 0; t < p.levels; t++) {
        if (p.level[t].kind == HQP_INEQUALITY) set_id = t;
    }
    sbik_task_spec spec = {SBIK_TASK_SET,    1, 1, -1, 1, SBIK_R(-0.5), SBIK_R(0.5), 0,
                           (sbik_inclusion)3};
    assert_non_null(sbik_task_spec_why(&spec));
    assert_int_equal(sbik_solver_set_task(&solver, set_id, &spec), SBIK_ERR_PARAM);
    assert_int_equal(sbik_solver_add_task(&solver, &spec, NULL), SBIK_ERR_PARAM);
    spec.inclusion = SBIK_INCLUSION_HOLD;
    assert_null(sbik_task_spec_why(&spec));
    assert_int_equal(sbik_solver_set_task(&solver, set_id, &spec), SBIK_OK);
    assert_int_equal(impl->task[set_id].inclusion, SBIK_INCLUSION_HOLD);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_settings_are_the_papers_method),
        cmocka_unit_test(test_settings_refusals),
        cmocka_unit_test(test_candidates_are_equality_hierarchies),
        cmocka_unit_test(test_methods_agree_under_damping),
        cmocka_unit_test(test_paper_example_meets_the_third_task),
        cmocka_unit_test(test_random_problems_equal_the_hqp),
        cmocka_unit_test(test_search_finds_the_tree_answer_cold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
