/* search_rows.c - the bounded search against the tree (search_rows.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "search_rows.h"
#include "../gym/run.h"
#include "../gym/panda_run.h"
#include "../gym/clutter_run.h"
#include "shape67.h"

static sbik_solver tree_solver, search_solver;

/* 1 when a and b (n) agree to the build's tolerance, relative to max(1, |a|). */
static int same_velocity(int n, const sbik_real *a, const sbik_real *b)
{
#ifdef SBIK_USE_FLOAT
    const double tol = 1e-4;
#else
    const double tol = 1e-9;
#endif
    double scale = 1, gap = 0;
    for (int i = 0; i < n; i++) scale = fmax(scale, fabs((double)a[i]));
    for (int i = 0; i < n; i++) gap = fmax(gap, fabs((double)a[i] - (double)b[i]));
    return gap <= tol * scale;
}

static int bits(uint32_t x)
{
    int c = 0;
    for (; x; x &= x - 1) c++;
    return c;
}

/* One row of both solvers, fed already: stepped and compared into out. */
static int compare_row(int n, bench_search_agreement *out)
{
    sbik_real qt[SBIK_MAX_JOINTS], qs[SBIK_MAX_JOINTS];
    sbik_report rt, rs;
    sbik_status a = sbik_solver_step(&tree_solver, SBIK_R(0.001), qt, &rt);
    sbik_status b = sbik_solver_step(&search_solver, SBIK_R(0.001), qs, &rs);
    if (SBIK_FAILED(a) || SBIK_FAILED(b)) {
        fprintf(stderr, "sbik-bench: search rows: a step failed (%s, %s)\n", sbik_status_str(a),
                sbik_status_str(b));
        return 1;
    }
    out->rows++;
    out->searched += rs.searched;
    out->agree += same_velocity(n, qt, qs);
    out->more_violations += bits(rs.violated) > bits(rt.violated);
    out->budget_hit += rs.budget_hit;
    out->candidates += rs.candidates;
    out->tree_candidates += rt.candidates;
    int active = bits(rt.active);
    if (active > out->most_active) {
        out->most_active = active;
        out->worst_rows = out->worst_candidates = out->worst_tree_candidates = 0;
    }
    if (active == out->most_active) {
        out->worst_rows++;
        out->worst_candidates += rs.candidates;
        out->worst_tree_candidates += rt.candidates;
    }
    return 0;
}

/* The joints of a solver that took its setup. */
static int joints_of(const sbik_solver *s)
{
    sbik_solver_info info;
    return SBIK_FAILED(sbik_solver_get_info(s, &info)) ? 0 : info.joints;
}

int bench_search_rows(const bench_rows *rows, const sbik_method_settings *tree,
                      const sbik_method_settings *search, bench_search_agreement *out)
{
    memset(out, 0, sizeof *out);
    sbik_status st = rows->setup(rows->ctx, &tree_solver);
    if (!SBIK_FAILED(st)) st = sbik_solver_enable_method(&tree_solver, tree);
    if (!SBIK_FAILED(st)) st = rows->setup(rows->ctx, &search_solver);
    if (!SBIK_FAILED(st)) st = sbik_solver_enable_method(&search_solver, search);
    for (long k = 0; k < rows->rows && !SBIK_FAILED(st); k++) {
        st = rows->feed(rows->ctx, &tree_solver, k);
        if (!SBIK_FAILED(st)) st = rows->feed(rows->ctx, &search_solver, k);
        if (!SBIK_FAILED(st) && compare_row(joints_of(&tree_solver), out)) return 1;
    }
    if (SBIK_FAILED(st)) {
        fprintf(stderr, "sbik-bench: %s rows: %s\n", rows->name, sbik_status_str(st));
        return 1;
    }
    return 0;
}

/* ---- cold random problems ---- */

typedef struct {
    unsigned long long x;
} lcg;

static double uniform(lcg *g)
{
    g->x = g->x * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(g->x >> 11) / 9007199254740992.0;
}

static double normal(lcg *g)
{
    double u = uniform(g), v = uniform(g);
    return sqrt(-2 * log(u > 1e-300 ? u : 1e-300)) * cos(6.283185307179586 * v);
}

/* One problem on both solvers: its tasks added and fed. */
static sbik_status random_problem(lcg *g, int max_set, int above, sbik_solver *a, sbik_solver *b)
{
    int n = 2 + (int)(uniform(g) * 6), neq = 1 + (int)(uniform(g) * 3);
    int nset = above + 1 + (int)(uniform(g) * (max_set - above)), levels = neq + nset;
    int kind[SBIK_MAX_TASKS];
    if (levels > SBIK_MAX_TASKS) return SBIK_ERR_TOO_MANY_TASKS;
    for (int i = 0; i < levels; i++) kind[i] = i < neq ? 0 : 1;
    for (int i = levels - 1; i > 0; i--) {
        int j = (int)(uniform(g) * (i + 1)), t = kind[i];
        kind[i] = kind[j];
        kind[j] = t;
    }
    static const sbik_task_spec spec = {
        SBIK_TASK_SET, 1, 1, -1, 1, SBIK_R(-0.5), SBIK_R(0.5), 0, SBIK_INCLUSION_DEFAULT};
    sbik_task_spec eq = {SBIK_TASK_EQUALITY, 1, 1, 0, 0, 0, 0, 0, SBIK_INCLUSION_DEFAULT};
    sbik_settings set;
    sbik_settings_default(&set);
    set.safety = 0;
    sbik_solver *s[2] = {a, b};
    sbik_status st = SBIK_OK;
    for (int k = 0; k < 2 && !SBIK_FAILED(st); k++) st = sbik_solver_init(s[k], n, &set);
    for (int t = 0; t < levels && !SBIK_FAILED(st); t++) {
        sbik_real J[3 * SBIK_MAX_JOINTS], e[3];
        int rows = kind[t] ? 1 : 1 + (int)(uniform(g) * (n < 3 ? n : 3));
        for (int i = 0; i < rows * n; i++) J[i] = (sbik_real)normal(g);
        for (int i = 0; i < rows; i++) e[i] = (sbik_real)normal(g);
        int side = uniform(g) < 0.5 ? 1 : -1;
        sbik_real past = uniform(g) < 1.0 / 3 ? 0 : (sbik_real)(0.3 * uniform(g));
        sbik_real sigma = side > 0 ? SBIK_R(0.5) + past : SBIK_R(-0.5) - past;
        for (int k = 0; k < 2 && !SBIK_FAILED(st); k++) {
            if (kind[t]) {
                st = sbik_solver_add_task(s[k], &spec, NULL);
                if (!SBIK_FAILED(st)) st = sbik_solver_feed(s[k], t, J, &sigma, NULL);
            } else {
                eq.rows = rows;
                st = sbik_solver_add_task(s[k], &eq, NULL);
                if (!SBIK_FAILED(st)) st = sbik_solver_feed(s[k], t, J, e, NULL);
            }
        }
    }
    return st;
}

int bench_search_random(int count, int max_set, const sbik_method_settings *tree,
                        const sbik_method_settings *search, bench_search_agreement *out)
{
    lcg g = {77};
    memset(out, 0, sizeof *out);
    for (int c = 0; c < count; c++) {
        sbik_status st =
            random_problem(&g, max_set, search->search_above, &tree_solver, &search_solver);
        if (!SBIK_FAILED(st)) st = sbik_solver_enable_method(&tree_solver, tree);
        if (!SBIK_FAILED(st)) st = sbik_solver_enable_method(&search_solver, search);
        if (SBIK_FAILED(st)) {
            fprintf(stderr, "sbik-bench: random problems: %s\n", sbik_status_str(st));
            return 1;
        }
        if (compare_row(joints_of(&tree_solver), out)) return 1;
    }
    return 0;
}

/* ---- the gym's, the Panda's and the clutter scenario's recorded runs ---- */

typedef enum { RECORDED_GYM, RECORDED_PANDA, RECORDED_CLUTTER } recorded_kind;

typedef struct {
    recorded_kind kind;
    gym_trace gym;
    panda_trace arm;
    clutter_trace clutter;
    sbik_chain chain;
} recorded;

static sbik_status gym_rows_setup(void *ctx, sbik_solver *s)
{
    recorded *r = (recorded *)ctx;
    gym_world w;
    return gym_setup(&w, s, r->gym.world.scenario, r->gym.world.mode);
}

static sbik_status gym_rows_feed(void *ctx, sbik_solver *s, long k)
{
    const recorded *r = (const recorded *)ctx;
    return gym_feed(&r->gym.world, s, r->gym.row[k].q, r->gym.row[k].t);
}

static sbik_status panda_rows_setup(void *ctx, sbik_solver *s)
{
    recorded *r = (recorded *)ctx;
    panda_world w;
    return panda_setup(&w, &r->chain, s, r->arm.world.mode);
}

static sbik_status panda_rows_feed(void *ctx, sbik_solver *s, long k)
{
    recorded *r = (recorded *)ctx;
    return panda_feed(&r->arm.world, &r->chain, s, r->arm.row[k].q, r->arm.row[k].t);
}

static sbik_status clutter_rows_setup(void *ctx, sbik_solver *s)
{
    recorded *r = (recorded *)ctx;
    clutter_world w;
    return clutter_setup(&w, &r->chain, s, r->clutter.world.mode);
}

static sbik_status clutter_rows_feed(void *ctx, sbik_solver *s, long k)
{
    recorded *r = (recorded *)ctx;
    return clutter_prepare(&r->clutter.world, &r->chain, s, r->clutter.row[k].q, k);
}

int bench_gym_rows(int mode, int block, const sbik_method_settings *tree, bench_rows *rows)
{
    recorded *r = calloc(1, sizeof *r);
    if (!r) return 1;
    sbik_status st = gym_run_with(block ? GYM_SCENARIO_BLOCK : GYM_SCENARIO_PAPER, (gym_mode)mode,
                                  tree, &r->gym);
    if (SBIK_FAILED(st)) {
        free(r);
        fprintf(stderr, "sbik-bench: gym run: %s\n", sbik_status_str(st));
        return 1;
    }
    rows->name = block ? "gym block" : "gym";
    rows->rows = r->gym.rows;
    rows->ctx = r;
    rows->setup = gym_rows_setup;
    rows->feed = gym_rows_feed;
    return 0;
}

int bench_panda_rows(int mode, const sbik_method_settings *tree, bench_rows *rows)
{
    recorded *r = calloc(1, sizeof *r);
    if (!r) return 1;
    r->kind = RECORDED_PANDA;
    sbik_status st = panda_run_with((gym_mode)mode, PANDA_STEPS, tree, &r->arm);
    if (SBIK_FAILED(st)) {
        free(r);
        fprintf(stderr, "sbik-bench: Panda run: %s\n", sbik_status_str(st));
        return 1;
    }
    rows->name = "Panda";
    rows->rows = r->arm.rows;
    rows->ctx = r;
    rows->setup = panda_rows_setup;
    rows->feed = panda_rows_feed;
    return 0;
}

int bench_clutter_rows(int mode, const sbik_method_settings *tree, bench_rows *rows)
{
    recorded *r = calloc(1, sizeof *r);
    if (!r) return 1;
    r->kind = RECORDED_CLUTTER;
    sbik_status st = clutter_run_with((gym_mode)mode, CLUTTER_STEPS, tree, &r->clutter);
    if (SBIK_FAILED(st)) {
        free(r);
        fprintf(stderr, "sbik-bench: clutter run: %s\n", sbik_status_str(st));
        return 1;
    }
    rows->name = "clutter";
    rows->rows = r->clutter.rows;
    rows->ctx = r;
    rows->setup = clutter_rows_setup;
    rows->feed = clutter_rows_feed;
    return 0;
}

void bench_rows_free(bench_rows *rows)
{
    recorded *r = (recorded *)rows->ctx;
    if (!r) return;
    if (r->kind == RECORDED_PANDA) {
        panda_trace_free(&r->arm);
    } else if (r->kind == RECORDED_CLUTTER) {
        clutter_trace_free(&r->clutter);
    } else {
        gym_trace_free(&r->gym);
    }
    free(r);
    rows->ctx = NULL;
}

/* The 7-joint shape with k active set tasks (shape67.h) along a smooth
 * path: each clearance 0.035-0.065 m (inside its bearing area), the pose
 * errors turning, over `periods` rows. */
typedef struct {
    int k;
    shape67_scene base;
} shape_path;

static sbik_status shape_rows_setup(void *ctx, sbik_solver *s)
{
    shape_path *p = (shape_path *)ctx;
    return shape67_setup(&p->base, s, p->k);
}

static sbik_status shape_rows_feed(void *ctx, sbik_solver *s, long k)
{
    const shape_path *p = (const shape_path *)ctx;
    shape67_scene sc = p->base;
    double t = 0.001 * (double)k;
    for (int i = 0; i < sc.k; i++)
        sc.value[i] = (sbik_real)(0.05 + 0.015 * sin(2.0 * t * (1.0 + 0.37 * i) + i));
    for (int r = 0; r < 6; r++)
        sc.err[r] = (sbik_real)((double)p->base.err[r] * (1.0 + 0.8 * cos(1.5 * t + r)));
    return shape67_feed(&sc, s);
}

int bench_shape67_rows(int k, long periods, bench_rows *rows)
{
    shape_path *p = calloc(1, sizeof *p);
    if (!p) return 1;
    p->k = k;
    sbik_solver probe;
    sbik_status st = shape67_setup(&p->base, &probe, k);
    if (SBIK_FAILED(st)) {
        free(p);
        fprintf(stderr, "sbik-bench: shape67 rows: %s\n", sbik_status_str(st));
        return 1;
    }
    rows->name = "shape67 path";
    rows->rows = periods;
    rows->ctx = p;
    rows->setup = shape_rows_setup;
    rows->feed = shape_rows_feed;
    return 0;
}

/* ---- the table ---- */

static double per_row(long total, long rows)
{
    return rows ? (double)total / (double)rows : 0.0;
}

static void print_agreement(const char *what, const bench_search_agreement *a)
{
    printf("  %-26s %6ld rows, %6ld searched (at most %2d active), %6.2f %% the tree's, %5ld "
           "more violations, %5ld at the budget, %.1f candidates/row (the tree %.1f; %.1f and "
           "%.1f over the %ld rows with %d)\n",
           what, a->rows, a->searched, a->most_active, 100.0 * per_row(a->agree, a->rows),
           a->more_violations, a->budget_hit, per_row(a->candidates, a->rows),
           per_row(a->tree_candidates, a->rows), per_row(a->worst_candidates, a->worst_rows),
           per_row(a->worst_tree_candidates, a->worst_rows), a->worst_rows, a->most_active);
}

int bench_search_table(void)
{
    static const int budgets[] = {8, 10, 12, 16, 24};
    for (int rules = 0; rules < 2; rules++) {
        sbik_method_settings tree;
        sbik_method_settings_default(&tree);
        if (rules == 0) {
            tree.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
            tree.selection = SBIK_SELECTION_ERRORS;
        }
        printf("# bounded search against the tree, %s rules\n",
               rules == 0 ? "lexicographic (lexicographic, errors)" : "the paper's (nsb, norm)");
        bench_rows gym, block, panda, shape, clutter;
        if (bench_gym_rows(1, 0, &tree, &gym) || bench_gym_rows(1, 1, &tree, &block) ||
            bench_panda_rows(1, &tree, &panda) || bench_shape67_rows(8, 2000, &shape) ||
            bench_clutter_rows(1, &tree, &clutter))
            return 1;
        for (size_t b = 0;
             b < sizeof budgets / sizeof budgets[0] && budgets[b] <= SBIK_SEARCH_BUDGET; b++) {
            sbik_method_settings search = tree;
            search.search = SBIK_SEARCH_BOUNDED;
            search.budget = budgets[b];
            printf("budget %d (search above %d active set tasks; warm: 0, every active task)\n",
                   budgets[b], search.search_above);
            bench_search_agreement a;
            if (bench_search_random(1000, 8, &tree, &search, &a)) return 1;
            print_agreement("cold random (5-8 active)", &a);
            search.search_above = 0;
            if (bench_search_rows(&gym, &tree, &search, &a)) return 1;
            print_agreement("gym safe, warm", &a);
            if (bench_search_rows(&block, &tree, &search, &a)) return 1;
            print_agreement("gym block safe, warm", &a);
            if (bench_search_rows(&panda, &tree, &search, &a)) return 1;
            print_agreement("Panda safe, warm", &a);
            search.search_above = tree.search_above;
            if (bench_search_rows(&shape, &tree, &search, &a)) return 1;
            print_agreement("shape67 k = 8 path, warm", &a);
            /* clutter: 3 to 8 active, above the default threshold from 5 */
            if (bench_search_rows(&clutter, &tree, &search, &a)) return 1;
            print_agreement("clutter safe, warm", &a);
        }
        bench_rows_free(&gym);
        bench_rows_free(&block);
        bench_rows_free(&panda);
        bench_rows_free(&clutter);
        free(shape.ctx);
    }
    return 0;
}
