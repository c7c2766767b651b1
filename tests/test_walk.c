/*
 * test_walk.c - enumerate.c's specialisation layer: the walk compiled for a
 * constant joint count gives the generic walk's step to the bit, at every
 * count 2..8 (and the library's max), on random problems that take every
 * path of the walk: joint-limit rows (coordinate projectors), dense rows,
 * near-parallel rows (damped folds, general projectors), more rows than
 * joints (rank-0 projectors, whose candidates share a velocity), frozen
 * and pushed-back tasks. The walk for a constant count also takes the
 * one- and two-row closed forms by their fast paths (walk.h's fold_one_row
 * and fold_two_rows, which push a fold without its record), the generic
 * walk by the general path: the comparison checks the one against the
 * other.
 *
 * (Bit for bit in a build that does not contract a * b + c across
 * statements; see SBIK_FP_CONTRACT below for one that does.)
 *
 * The seam: this binary links two copies of src/enumerate.c under their
 * own names (tests/walk/specialised.c with every count 2..8 specialised,
 * tests/walk/generic.c with none; mk/walk.mk) and defines sbik_enumerate,
 * which the solver calls, as a switch between them. The library's own
 * enumerate.o is then not linked. The two copies are the same source, so
 * what differs is only what the compiler made of a constant count.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sbik_test.h"
#include "solver_internal.h"

void walk_test_specialised_enumerate(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out);
void walk_test_generic_enumerate(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out);

static int use_generic; /* which copy the next step runs */

void sbik_enumerate(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    if (use_generic) {
        walk_test_generic_enumerate(s, tree, out);
    } else {
        walk_test_specialised_enumerate(s, tree, out);
    }
}

#define MAXN (SBIK_MAX_JOINTS < 9 ? SBIK_MAX_JOINTS : 9)
#define MAXC (1 << (SBIK_MAX_ENUMERATED < 7 ? SBIK_MAX_ENUMERATED : 7))

/* Every candidate a step traced, as the trace saw it. */
typedef struct {
    int count;
    uint32_t mask[MAXC], violated[MAXC];
    sbik_real norm[MAXC];
    sbik_real qdot[MAXC][MAXN];
} trace_log;

static void trace(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                  uint32_t violated)
{
    trace_log *log = user;
    if (log->count >= MAXC) return;
    log->mask[log->count] = mask;
    log->violated[log->count] = violated;
    log->norm[log->count] = norm;
    memcpy(log->qdot[log->count], qdot, (size_t)n * sizeof *qdot);
    log->count++;
}

/* Two identical solvers, configured and fed alike. */
static sbik_solver solvers[2];

#ifdef SBIK_FP_CONTRACT
/*
 * A build with contraction across statements (SBIK_FMA=1,
 * -ffp-contract=fast) lets the compiler fuse a * b + c where its unrolled
 * code offers one, so the two walks agree to rounding, not to the bit: the
 * candidates' velocities within CONTRACT_TOL (test_equivalence's margin
 * for the rounding of a few SVDs and products; a few eps are seen), and
 * the same choice but where a near-tie of validity or norm made it a coin
 * toss (counted, and required rare).
 */
#define CONTRACT_TOL(scale) (1e3 * TEST_EPS * (1.0 + (scale)))
static double worst_ratio;
static int choice_differs;

static double norm_inf(int n, const sbik_real *x)
{
    double m = 0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs((double)x[i]));
    return m;
}

static void assert_close(int n, const sbik_real *a, const sbik_real *b)
{
    double tol = CONTRACT_TOL(norm_inf(n, b));
    for (int i = 0; i < n; i++) {
        worst_ratio = fmax(worst_ratio, fabs((double)a[i] - (double)b[i]) / tol);
    }
    assert_vec_near(n, a, b, tol);
}

static void compare_steps(int n, sbik_real qd[2][MAXN], const sbik_report rep[2],
                          const trace_log log[2])
{
    assert_int_equal(rep[0].candidates, rep[1].candidates);
    assert_int_equal(log[0].count, log[1].count);
    for (int c = 0; c < log[0].count; c++) {
        assert_int_equal(log[0].mask[c], log[1].mask[c]);
        assert_close(n, log[0].qdot[c], log[1].qdot[c]);
    }
    if (rep[0].mask != rep[1].mask) {
        choice_differs++;
        return;
    }
    assert_close(n, qd[0], qd[1]);
}
#else
/* The same values to the bit (NaN included), not within a tolerance. */
static void assert_same_reals(int count, const sbik_real *a, const sbik_real *b)
{
    assert_memory_equal(a, b, (size_t)count * sizeof *a);
}

static void compare_steps(int n, sbik_real qd[2][MAXN], const sbik_report rep[2],
                          const trace_log log[2])
{
    assert_same_reals(n, qd[0], qd[1]);
    assert_int_equal(rep[0].mask, rep[1].mask);
    assert_int_equal(rep[0].included, rep[1].included);
    assert_int_equal(rep[0].violated, rep[1].violated);
    assert_int_equal(rep[0].candidates, rep[1].candidates);
    assert_int_equal(rep[0].walked, rep[1].walked);
    assert_int_equal(rep[0].damped, rep[1].damped);
    assert_int_equal(rep[0].singular_met, rep[1].singular_met);
    assert_same_reals(1, &rep[0].min_singular, &rep[1].min_singular);
    assert_same_reals(1, &rep[0].alpha, &rep[1].alpha);
    assert_int_equal(log[0].count, log[1].count);
    for (int c = 0; c < log[0].count; c++) {
        assert_int_equal(log[0].mask[c], log[1].mask[c]);
        assert_int_equal(log[0].violated[c], log[1].violated[c]);
        assert_same_reals(1, &log[0].norm[c], &log[1].norm[c]);
        assert_same_reals(n, log[0].qdot[c], log[1].qdot[c]);
    }
}
#endif

/* What the problems met, so that the test can say it took every path. */
typedef struct {
    int steps, damped, shared; /* shared: a candidate with its predecessor's velocity */
} coverage;

/* A random row of n: a joint-limit row (one entry, now and then inside the
 * damped band of the problems' eps), a Gaussian one, or one nearly
 * parallel to prev (when given), which damps its fold. */
static void random_row(test_rng *rng, int n, const sbik_real *prev, sbik_real *row)
{
    double u = test_rng_uniform(rng);
    for (int j = 0; j < n; j++) row[j] = 0;
    if (u < 0.4) {
        sbik_real size = test_rng_uniform(rng) < 0.15 ? SBIK_R(3e-3) : 1;
        row[(int)(test_rng_uniform(rng) * n)] = test_rng_uniform(rng) < 0.5 ? size : -size;
    } else if (u < 0.85 || !prev) {
        for (int j = 0; j < n; j++) row[j] = (sbik_real)test_rng_normal(rng);
    } else {
        for (int j = 0; j < n; j++) row[j] = prev[j] + (sbik_real)(1e-3 * test_rng_normal(rng));
    }
}

/* Adds and feeds one set-based task to both solvers: pushed back past a
 * threshold, frozen in the band (side kept), or inactive. */
static void add_set_task(test_rng *rng, int n, const sbik_real *row)
{
    sbik_task_spec sp = {SBIK_TASK_SET,
                         1,
                         (sbik_real)test_rng_range(rng, 0.5, 3),
                         -1,
                         1,
                         SBIK_R(-0.5),
                         SBIK_R(0.5),
                         SBIK_R(0.2),
                         SBIK_INCLUSION_DEFAULT};
    double u = test_rng_uniform(rng), sgn = test_rng_uniform(rng) < 0.5 ? -1 : 1, sigma;
    int prev = 0;
    if (u < 0.5) {
        sigma = sgn * test_rng_range(rng, 0.52, 0.95);
    } else if (u < 0.85) {
        sigma = sgn * test_rng_range(rng, 0.32, 0.48);
        prev = (int)sgn;
    } else {
        sigma = test_rng_range(rng, -0.25, 0.25);
    }
    for (int k = 0; k < 2; k++) {
        int id;
        assert_int_equal(sbik_solver_add_task(&solvers[k], &sp, &id), SBIK_OK);
        assert_int_equal(test_set_side(&solvers[k], id, prev), SBIK_OK);
        assert_int_equal(
            sbik_solver_feed(&solvers[k], id, row, &(sbik_real){(sbik_real)sigma}, NULL), SBIK_OK);
    }
    (void)n;
}

/* One problem at n joints: an equality task of 1..3 rows among up to
 * seven set-based tasks (at most K enumerated), stepped by both walks. */
static void random_problem(test_rng *rng, int n, coverage *cov)
{
    sbik_settings p;
    sbik_settings_default(&p);
    p.eps = SBIK_R(1e-2);
    p.lambda_max = SBIK_R(5e-2);
    for (int k = 0; k < 2; k++) {
        p.safety = 0;
        assert_int_equal(sbik_solver_init(&solvers[k], n, &p), SBIK_OK);
    }
    int nset = 1 + (int)(test_rng_uniform(rng) * (MAXC > 64 ? 6 : 5));
    int eq_at = (int)(test_rng_uniform(rng) * (nset + 1));
    sbik_real prev[MAXN], row[3 * MAXN];
    int have_prev = 0;
    for (int i = 0; i <= nset; i++) {
        if (i == eq_at) {
            int rows = 1 + (int)(test_rng_uniform(rng) * 3), id;
            if (rows > SBIK_MAX_TASK_ROWS) rows = SBIK_MAX_TASK_ROWS;
            sbik_real err[3];
            for (int r = 0; r < rows; r++) {
                random_row(rng, n, r > 0 ? row + (r - 1) * n : NULL, row + r * n);
                err[r] = (sbik_real)test_rng_range(rng, -0.1, 0.1);
            }
            for (int k = 0; k < 2; k++) {
                assert_int_equal(
                    sbik_solver_add_task(
                        &solvers[k],
                        &(sbik_task_spec){.kind = SBIK_TASK_EQUALITY, .rows = rows, .gain = 2},
                        &id),
                    SBIK_OK);
                assert_int_equal(sbik_solver_feed(&solvers[k], id, row, err, NULL), SBIK_OK);
            }
            continue;
        }
        random_row(rng, n, have_prev ? prev : NULL, row);
        memcpy(prev, row, (size_t)n * sizeof *row);
        have_prev = 1;
        add_set_task(rng, n, row);
    }

    sbik_real qd[2][MAXN];
    sbik_report rep[2];
    trace_log log[2];
    for (int k = 0; k < 2; k++) {
        log[k].count = 0;
        assert_int_equal(sbik_solver_set_trace(&solvers[k], trace, &log[k]), SBIK_OK);
        use_generic = k;
        assert_false(SBIK_FAILED(sbik_solver_step(&solvers[k], SBIK_R(0.001), qd[k], &rep[k])));
    }
    compare_steps(n, qd, rep, log);
    cov->steps++;
    cov->damped += rep[0].damped;
    /* a candidate whose velocity is not its predecessor's to the bit was
     * walked: the walks are at least those, and at most every candidate */
    int differs = log[0].count > 0;
    for (int c = 1; c < log[0].count; c++) {
        differs += memcmp(log[0].qdot[c], log[0].qdot[c - 1], (size_t)n * sizeof(sbik_real)) != 0;
    }
    assert_true(rep[0].walked >= differs && rep[0].walked <= rep[0].candidates);
    if (rep[0].walked < rep[0].candidates) cov->shared++;
}

static void test_specialised_walks_equal_the_generic_walk(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 12);
    for (int n = 2; n <= MAXN; n++) {
        coverage cov = {0, 0, 0};
        for (int i = 0; i < 150; i++) random_problem(&rng, n, &cov);
        printf("n = %d: %d steps compared (%d damped, %d with a shared velocity)\n", n, cov.steps,
               cov.damped, cov.shared);
        /* the problems reach the damped folds and the rank-0 sharing */
        assert_true(cov.damped > 0);
        assert_true(cov.shared > 0);
    }
#ifdef SBIK_FP_CONTRACT
    printf("contracting build: worst difference %.3g of the tolerance, %d choices differ\n",
           worst_ratio, choice_differs);
    assert_true(choice_differs <= 150 * (MAXN - 1) / 50);
#endif
}

/*
 * Candidates that differ only at and below the last level with a velocity
 * of its own: a one-row equality task above two set-based tasks frozen in
 * their bands (their velocities are zero, reference §3). Nothing below the
 * equality task moves, so the four candidates are one velocity, the
 * equality task's; the walk computes it once (report.walked 1 of 4), the
 * trace still sees all four, and the choice is the reference method's,
 * which builds each candidate from scratch: of four equal candidates the
 * smallest mask, none.
 */
static void test_candidates_below_the_last_moving_level_share(void **state)
{
    (void)state;
    const int n = 3;
    static const sbik_real J_eq[3] = {1, 2, -1}, err = SBIK_R(0.05);
    static const sbik_real rows[2][3] = {{0, 1, 0}, {1, 0, 1}};
    sbik_real qd[2][MAXN];
    sbik_report rep[2];
    trace_log log[2];
    for (int k = 0; k < 2; k++) {
        sbik_settings p;
        sbik_settings_default(&p);
        p.safety = 0;
        assert_int_equal(sbik_solver_init(&solvers[k], n, &p), SBIK_OK);
        int id;
        assert_int_equal(sbik_solver_add_task(
                             &solvers[k],
                             &(sbik_task_spec){.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 2},
                             &id),
                         SBIK_OK);
        assert_int_equal(sbik_solver_feed(&solvers[k], id, J_eq, &err, NULL), SBIK_OK);
        for (int t = 0; t < 2; t++) {
            sbik_task_spec sp = {.kind = SBIK_TASK_SET,
                                 .rows = 1,
                                 .gain = 1,
                                 .min = -1,
                                 .max = 1,
                                 .amin = SBIK_R(-0.5),
                                 .amax = SBIK_R(0.5),
                                 .hyst = SBIK_R(0.2)};
            assert_int_equal(sbik_solver_add_task(&solvers[k], &sp, &id), SBIK_OK);
            /* in the band above amax, its side kept: frozen */
            assert_int_equal(test_set_side(&solvers[k], id, 1), SBIK_OK);
            assert_int_equal(
                sbik_solver_feed(&solvers[k], id, rows[t], &(sbik_real){SBIK_R(0.4)}, NULL),
                SBIK_OK);
        }
        if (k == 1) {
            sbik_method_settings m;
            sbik_method_settings_default(&m);
            m.method = SBIK_METHOD_REFERENCE;
            assert_int_equal(sbik_solver_enable_method(&solvers[k], &m), SBIK_OK);
        }
        log[k].count = 0;
        assert_int_equal(sbik_solver_set_trace(&solvers[k], trace, &log[k]), SBIK_OK);
        use_generic = 0;
        assert_false(SBIK_FAILED(sbik_solver_step(&solvers[k], SBIK_R(0.001), qd[k], &rep[k])));
    }
    assert_int_equal(rep[0].enumerated, 2);
    assert_int_equal(rep[0].candidates, 4);
    assert_int_equal(log[0].count, 4);
    assert_int_equal(rep[0].walked, 1);
    assert_int_equal(rep[1].walked, 4); /* the reference method: every one from scratch */
    for (int c = 1; c < 4; c++)
        assert_memory_equal(log[0].qdot[c], log[0].qdot[0], (size_t)n * sizeof(sbik_real));
    /* the equality task's own velocity, J^+ (gain err) */
    double scale = 2 * (double)err / 6.0;
    for (int j = 0; j < n; j++)
        assert_near((double)qd[0][j], scale * (double)J_eq[j], 1e3 * TEST_EPS);
    assert_int_equal(rep[0].mask, rep[1].mask);
    assert_int_equal(rep[0].mask, 0);
    assert_vec_near(n, qd[0], qd[1], 1e3 * TEST_EPS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_specialised_walks_equal_the_generic_walk),
        cmocka_unit_test(test_candidates_below_the_last_moving_level_share),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
