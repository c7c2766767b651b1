/*
 * test_gym.c - the gym (issue 4, docs/gym.md): the arm's kinematics against
 * numbers worked out by hand and finite differences, the path against
 * docs/gym.md's waypoints and formula, the task order of the configuration, then
 * one whole 15 s run per mode and scenario, checked through its CSV (the
 * tool's public output): limits, obstacle bound, speed limits, explicit
 * Euler, header and row count, hysteresis, the block scenario's stop,
 * determinism of the built tool, and the SVG figures (well-formed XML with
 * the expected series).
 *
 * Each simulated run is done once (group setup) and every check reads it:
 * under valgrind a run costs seconds.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "support/sbik_test.h"
#include "../tools/fixtures/gym_arm.h"
#include "../tools/gym/run.h"
#include "../tools/gym/figures.h"

/* docs/gym.md's figures need all six set-based tasks enumerated. */
SBIK_STATIC_ASSERT(test_gym_enumerates_all_set_tasks, GYM_ENUMERATES_ALL);

#define DEG (TEST_PI / 180.0)
#define NCOL 17
#define ROWS (GYM_STEPS + 1)

#ifdef SBIK_USE_FLOAT
#define VTOL 1e-5
#else
#define VTOL 1e-9
#endif

/* ---- kinematics ---- */

static void set_q(sbik_real q[GYM_DOF], double a, double b, double c, double d)
{
    q[0] = (sbik_real)(a * DEG);
    q[1] = (sbik_real)(b * DEG);
    q[2] = (sbik_real)(c * DEG);
    q[3] = (sbik_real)(d * DEG);
}

static void test_forward_start_matches_gym_md(void **state)
{
    sbik_real q[GYM_DOF], p[2], phi;
    (void)state;
    set_q(q, 10, 97, -60, -40);
    gym_forward(q, p, &phi);
    /* docs/gym.md: p0 = p(q0) ~ (1.18349, 0.99159), five decimals. */
    assert_near(p[0], 1.18349, 5e-6 + 1e-6);
    assert_near(p[1], 0.99159, 5e-6 + 1e-6);
    assert_near(phi, 7.0 * DEG, 100 * TEST_EPS);
}

static void test_forward_poses_by_hand(void **state)
{
    sbik_real q[GYM_DOF], p[2], phi, pts[GYM_DOF + 1][2];
    (void)state;
    set_q(q, 0, 0, 0, 0); /* stretched along x: reach 4 * 0.5 */
    gym_forward(q, p, &phi);
    assert_near(p[0], 2.0, 1e-6);
    assert_near(p[1], 0.0, 1e-6);
    set_q(q, 90, 0, 0, 0); /* stretched along y */
    gym_forward(q, p, NULL);
    assert_near(p[0], 0.0, 1e-6);
    assert_near(p[1], 2.0, 1e-6);
    set_q(q, 0, 90, 90, 90); /* a closed square: back at the base, phi = 270 deg */
    gym_forward(q, p, &phi);
    assert_near(p[0], 0.0, 1e-6);
    assert_near(p[1], 0.0, 1e-6);
    assert_near(phi, 270.0 * DEG, 1e-5);
    gym_joints(q, pts); /* corners (0,0) (0.5,0) (0.5,0.5) (0,0.5) */
    assert_near(pts[1][0], 0.5, 1e-6);
    assert_near(pts[1][1], 0.0, 1e-6);
    assert_near(pts[2][0], 0.5, 1e-6);
    assert_near(pts[2][1], 0.5, 1e-6);
    assert_near(pts[3][0], 0.0, 1e-6);
    assert_near(pts[3][1], 0.5, 1e-6);
}

#ifdef SBIK_USE_FLOAT
#define FD_H 3e-3
#define FD_TOL 3e-4
#else
#define FD_H 1e-6
#define FD_TOL 1e-8
#endif

static void test_jacobian_matches_finite_differences(void **state)
{
    test_rng rng;
    int trial, j;
    (void)state;
    test_rng_seed(&rng, 4);
    for (trial = 0; trial < 50; trial++) {
        sbik_real q[GYM_DOF], J[2 * GYM_DOF];
        for (j = 0; j < GYM_DOF; j++) q[j] = (sbik_real)test_rng_range(&rng, -2.0, 2.0);
        gym_jacobian(q, J);
        for (j = 0; j < GYM_DOF; j++) {
            sbik_real qp[GYM_DOF], qm[GYM_DOF], pp[2], pm[2];
            memcpy(qp, q, sizeof qp);
            memcpy(qm, q, sizeof qm);
            qp[j] += (sbik_real)FD_H;
            qm[j] -= (sbik_real)FD_H;
            gym_forward(qp, pp, NULL);
            gym_forward(qm, pm, NULL);
            assert_near(J[j], ((double)pp[0] - (double)pm[0]) / (double)(qp[j] - qm[j]), FD_TOL);
            assert_near(J[GYM_DOF + j], ((double)pp[1] - (double)pm[1]) / (double)(qp[j] - qm[j]),
                        FD_TOL);
        }
    }
}

static void test_obstacle_row_matches_finite_differences(void **state)
{
    gym_world w;
    sbik_solver *s = malloc(sizeof *s);
    test_rng rng;
    int trial, j;
    (void)state;
    assert_non_null(s);
    assert_int_equal(gym_setup(&w, s, GYM_SCENARIO_PAPER, GYM_MODE_SAFE), SBIK_OK);
    test_rng_seed(&rng, 5);
    for (trial = 0; trial < 50; trial++) {
        sbik_real q[GYM_DOF], Jd[GYM_DOF], p[2];
        double d, dx, dy;
        for (j = 0; j < GYM_DOF; j++) q[j] = (sbik_real)test_rng_range(&rng, -2.0, 2.0);
        d = (double)gym_obstacle_distance(&w, q, Jd);
        gym_forward(q, p, NULL);
        dx = (double)p[0] - 0.45; /* docs/gym.md: o = (0.45, 1.15) */
        dy = (double)p[1] - 1.15;
        assert_near(d, sqrt(dx * dx + dy * dy), 1e-6);
        if (d < 0.05) continue; /* the gradient is steep near the centre */
        for (j = 0; j < GYM_DOF; j++) {
            sbik_real qp[GYM_DOF], qm[GYM_DOF];
            memcpy(qp, q, sizeof qp);
            memcpy(qm, q, sizeof qm);
            qp[j] += (sbik_real)FD_H;
            qm[j] -= (sbik_real)FD_H;
            assert_near(Jd[j],
                        ((double)gym_obstacle_distance(&w, qp, NULL) -
                         (double)gym_obstacle_distance(&w, qm, NULL)) /
                            (double)(qp[j] - qm[j]),
                        10 * FD_TOL / d);
        }
    }
    free(s);
}

/* ---- the path ---- */

static void test_path_passes_gym_md_waypoints_at_rest(void **state)
{
    gym_world w;
    sbik_solver *s = malloc(sizeof *s);
    sbik_real q0[GYM_DOF], p0[2], pd[2], pv[2];
    const double tol = 1e-6;
    (void)state;
    assert_non_null(s);
    assert_int_equal(gym_setup(&w, s, GYM_SCENARIO_PAPER, GYM_MODE_SAFE), SBIK_OK);
    gym_initial_q(&w, q0);
    gym_forward(q0, p0, NULL);
    gym_path(&w, SBIK_R(0.0), pd, pv);
    assert_near(pd[0], p0[0], tol);
    assert_near(pd[1], p0[1], tol);
    assert_near(pv[0], 0, tol);
    assert_near(pv[1], 0, tol);
    gym_path(&w, SBIK_R(3.0), pd, pv);
    assert_near(pd[0], p0[0], tol);
    assert_near(pd[1], (double)p0[1] + 0.6, tol);
    assert_near(pv[0], 0, tol);
    assert_near(pv[1], 0, tol);
    gym_path(&w, SBIK_R(8.0), pd, pv);
    assert_near(pd[0], -1.5, tol);
    assert_near(pd[1], 0.5, tol);
    assert_near(pv[0], 0, tol);
    assert_near(pv[1], 0, tol);
    gym_path(&w, SBIK_R(15.0), pd, pv);
    assert_near(pd[0], p0[0], tol);
    assert_near(pd[1], p0[1], tol);
    gym_path(&w, SBIK_R(20.0), pd, pv); /* after 15 s: p0 at rest */
    assert_near(pd[0], p0[0], tol);
    assert_near(pd[1], p0[1], tol);
    assert_near(pv[0], 0, 0);
    assert_near(pv[1], 0, 0);
    /* Mid-segment 1 (s = 1/2): half way, speed (pi/2) * 0.6 / 3. */
    gym_path(&w, SBIK_R(1.5), pd, pv);
    assert_near(pd[0], p0[0], tol);
    assert_near(pd[1], (double)p0[1] + 0.3, tol);
    assert_near(pv[0], 0, tol);
    assert_near(pv[1], 0.1 * TEST_PI, tol);
    /* Mid-segment 3 (t = 11.5): half way between (-1.5, 0.5) and p0. */
    gym_path(&w, SBIK_R(11.5), pd, pv);
    assert_near(pd[0], 0.5 * (-1.5 + (double)p0[0]), tol);
    assert_near(pd[1], 0.5 * (0.5 + (double)p0[1]), tol);
    assert_near(pv[0], TEST_PI / 2 * ((double)p0[0] + 1.5) / 7, tol);
    free(s);
}

static void test_path_velocity_is_the_derivative_and_continuous(void **state)
{
    gym_world w;
    sbik_solver *s = malloc(sizeof *s);
#ifdef SBIK_USE_FLOAT
    const double h = 1e-2; /* float positions: rounding / h must stay small */
#else
    const double h = 1e-3;
#endif
    long k;
    (void)state;
    assert_non_null(s);
    assert_int_equal(gym_setup(&w, s, GYM_SCENARIO_PAPER, GYM_MODE_SAFE), SBIK_OK);
    /* Step 7 ms: crosses every waypoint's neighbourhood, stays fast. */
    for (k = 1; k < 15000; k += 7) {
        double t = (double)k * 1e-3;
        sbik_real a[2], b[2], c[2], v[2];
        sbik_real ta = (sbik_real)(t - h), tc = (sbik_real)(t + h);
        int i;
        gym_path(&w, ta, a, NULL);
        gym_path(&w, (sbik_real)t, b, v);
        gym_path(&w, tc, c, NULL);
        for (i = 0; i < 2; i++) {
            /* central difference over the times actually used; error
             * ~ h^2 |p'''| < 1e-6 */
            double fd = ((double)c[i] - (double)a[i]) / ((double)tc - (double)ta);
            /* except across a waypoint (0, 3, 8, 15 s), where p'' jumps */
            if (t > h && fabs(t - 3.0) > h && fabs(t - 8.0) > h && fabs(t - 15.0) > h)
                assert_near(v[i], fd, 1e-4 + 1e3 * TEST_EPS);
            /* continuity: a step of h moves at most max speed * h (0.92 m/s) */
            assert_true(fabs((double)c[i] - (double)b[i]) <= 0.92 * h + 1e-5);
        }
    }
    free(s);
}

/* ---- configuration ---- */

static void test_setup_orders_tasks_as_gym_md(void **state)
{
    gym_world w;
    sbik_solver *s = malloc(sizeof *s);
    sbik_real q[GYM_DOF], qd[GYM_DOF];
    sbik_report rep;
    (void)state;
    assert_non_null(s);
    assert_int_equal(gym_setup(&w, s, GYM_SCENARIO_PAPER, GYM_MODE_PAPER), SBIK_OK);
    gym_initial_q(&w, q);
    assert_false(SBIK_FAILED(gym_step(&w, s, q, SBIK_R(0.0), qd, &rep)));
    /* docs/gym.md: at q0 only joint 2 (97 deg, threshold 95) is in a bearing area;
     * d = 0.75 m > 0.35, phi = 7 deg inside 40. Task 2 is bit 1. */
    assert_int_equal(rep.active, 0x2u);
    /* Included (the larger norm of two valid candidates), it pushes q2 back
     * at gain 2: qd2 = 2 (95 - 97) deg/s. Nothing else asks for motion at
     * t = 0 (p_des = p, no feed-forward), so the other joints stay. */
    assert_int_equal(rep.included, 0x2u);
    assert_near(qd[1], 2 * (95.0 - 97.0) * DEG, 1e-5);
    assert_near(qd[0], 0, 1e-5);
    assert_near(qd[2], 0, 1e-5);
    assert_near(qd[3], 0, 1e-5);
    assert_int_equal(gym_setup(&w, s, GYM_SCENARIO_PAPER, (gym_mode)7), SBIK_ERR_PARAM);
    assert_int_equal(gym_setup(&w, s, (gym_scenario)7, GYM_MODE_SAFE), SBIK_ERR_PARAM);
    free(s);
}

/* The block scenario's premise: every joint starts in a bearing area, and
 * the first path segment's direction u moves the e.e. only by moving each
 * joint (alone) further toward its limit. */
static void test_block_starts_in_bearing_areas_pulled_outward(void **state)
{
    gym_world w;
    sbik_solver *s = malloc(sizeof *s);
    sbik_real q[GYM_DOF], J[2 * GYM_DOF], a[2], b[2];
    int j;
    (void)state;
    assert_non_null(s);
    assert_int_equal(gym_setup(&w, s, GYM_SCENARIO_BLOCK, GYM_MODE_SAFE), SBIK_OK);
    gym_initial_q(&w, q);
    gym_jacobian(q, J);
    gym_path(&w, SBIK_R(0.0), a, NULL);
    gym_path(&w, SBIK_R(1.5), b, NULL);
    for (j = 0; j < GYM_DOF; j++) {
        int side = q[j] > 0 ? 1 : -1;
        double u = ((double)b[0] - (double)a[0]) * (double)J[j] +
                   ((double)b[1] - (double)a[1]) * (double)J[GYM_DOF + j];
        if (side > 0)
            assert_true(q[j] >= w.qmax[j] - w.qmargin && q[j] <= w.qmax[j]);
        else
            assert_true(q[j] <= w.qmin[j] + w.qmargin && q[j] >= w.qmin[j]);
        assert_true(side * u > 0);
    }
    free(s);
}

/* ---- whole runs ---- */

typedef struct {
    gym_trace tr;
    char *csv; /* the CSV text */
    size_t csv_len;
    double *v; /* parsed rows: ROWS x NCOL */
    long rows;
    int header_ok;
    int fields_ok;
} run_data;

static run_data safe_run, hyst_run, block_run;

/* The rest of stream f from its start, NUL-terminated, and closes f; NULL
 * if it cannot be read. */
static char *read_stream(FILE *f, size_t *len)
{
    char *buf;
    long size;
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    rewind(f);
    buf = size < 0 ? NULL : malloc((size_t)size + 1);
    if (buf && fread(buf, 1, (size_t)size, f) != (size_t)size) {
        free(buf);
        buf = NULL;
    }
    if (buf) buf[size] = '\0';
    *len = size < 0 ? 0 : (size_t)size;
    fclose(f);
    return buf;
}

static char *write_csv_text(const gym_trace *tr, size_t *len)
{
    FILE *f = tmpfile();
    if (!f) return NULL;
    if (gym_write_csv(f, tr) != 0 || fflush(f) != 0) {
        fclose(f);
        return NULL;
    }
    return read_stream(f, len);
}

/* Parse the CSV text: exact header, then rows of NCOL numbers. */
static void parse_csv(run_data *r)
{
    char *line = r->csv, *next;
    long cap = ROWS + 10;
    r->v = malloc((size_t)cap * NCOL * sizeof *r->v);
    r->rows = 0;
    r->fields_ok = 1;
    next = strchr(line, '\n');
    if (!next || !r->v) {
        r->header_ok = 0;
        return;
    }
    *next = '\0';
    r->header_ok = strcmp(line, GYM_CSV_HEADER) == 0;
    *next = '\n';
    line = next + 1;
    while (*line) {
        char *p = line, *end;
        int c;
        next = strchr(line, '\n');
        if (!next) {
            r->fields_ok = 0; /* the last line must end with a newline */
            break;
        }
        if (r->rows >= cap) {
            r->fields_ok = 0;
            break;
        }
        for (c = 0; c < NCOL; c++) {
            double x = strtod(p, &end);
            if (end == p || (c < NCOL - 1 ? *end != ',' : end != next)) r->fields_ok = 0;
            r->v[r->rows * NCOL + c] = x;
            p = end + 1;
        }
        r->rows++;
        line = next + 1;
    }
}

static int do_run(run_data *r, gym_scenario sc, gym_mode mode)
{
    memset(r, 0, sizeof *r);
    if (gym_run(sc, mode, &r->tr) != SBIK_OK) return -1;
    r->csv = write_csv_text(&r->tr, &r->csv_len);
    if (!r->csv) return -1;
    parse_csv(r);
    return r->v ? 0 : -1;
}

static void free_run(run_data *r)
{
    gym_trace_free(&r->tr);
    free(r->csv);
    free(r->v);
    memset(r, 0, sizeof *r);
}

static int runs_setup(void **state)
{
    (void)state;
    if (do_run(&safe_run, GYM_SCENARIO_PAPER, GYM_MODE_SAFE) != 0 ||
        do_run(&hyst_run, GYM_SCENARIO_PAPER, GYM_MODE_HYST) != 0 ||
        do_run(&block_run, GYM_SCENARIO_BLOCK, GYM_MODE_SAFE) != 0)
        return -1;
    return 0;
}

static int runs_teardown(void **state)
{
    (void)state;
    free_run(&safe_run);
    free_run(&hyst_run);
    free_run(&block_run);
    return 0;
}

#define V(r, k, c) ((r)->v[(k)*NCOL + (c)])
/* columns */
enum { C_T = 0, C_Q = 1, C_QD = 5, C_X = 9, C_Y, C_XD, C_YD, C_DIST, C_PHI, C_ACTIVE, C_CHOSEN };

static const double qlim_deg[GYM_DOF] = {90, 100, 90, 120};

static void check_csv_shape(const run_data *r)
{
    long k;
    assert_true(r->header_ok);
    assert_true(r->fields_ok);
    assert_int_equal(r->rows, ROWS);
    for (k = 0; k < r->rows; k++)
        assert_near(V(r, k, C_T), (double)k / 1000.0, 1e-12 + 2 * TEST_EPS * (double)k / 1000.0);
}

static void test_csv_has_header_and_15001_rows(void **state)
{
    (void)state;
    check_csv_shape(&safe_run);
    check_csv_shape(&hyst_run);
    check_csv_shape(&block_run);
}

/* q_{k+1} = q_k + dt * qd_k, recomputed in the build's scalar from the
 * printed numbers (which round-trip exactly). */
static void check_euler(const run_data *r)
{
    long k;
    int j;
    for (k = 0; k + 1 < r->rows; k++)
        for (j = 0; j < GYM_DOF; j++) {
            sbik_real q = (sbik_real)V(r, k, C_Q + j), qd = (sbik_real)V(r, k, C_QD + j);
            sbik_real next = q + GYM_DT * qd;
            double q1 = V(r, k + 1, C_Q + j);
            if (!(fabs(q1 - (double)next) <= 2 * TEST_EPS * (fabs(q1) + 1e-3)))
                fail_msg("row %ld joint %d: q_{k+1} = %.17g, q_k + dt qd_k = %.17g", k, j + 1, q1,
                         (double)next);
        }
}

static void test_rows_are_explicit_euler(void **state)
{
    (void)state;
    check_euler(&safe_run);
    check_euler(&hyst_run);
    check_euler(&block_run);
}

static void check_limits(const run_data *r, const char *name)
{
    long k;
    int j;
    for (k = 0; k < r->rows; k++) {
        for (j = 0; j < GYM_DOF; j++) {
            double q = V(r, k, C_Q + j), lim = (double)(sbik_real)(qlim_deg[j] * DEG);
            double qd = V(r, k, C_QD + j);
            if (!(q >= -lim && q <= lim))
                fail_msg("%s row %ld: q%d = %.17g outside +-%.17g", name, k, j + 1, q, lim);
            if (!(fabs(qd) <= 4.0 * (1 + 16 * TEST_EPS)))
                fail_msg("%s row %ld: |qd%d| = %.17g > 4 rad/s", name, k, j + 1, qd);
        }
        if (!(V(r, k, C_DIST) >= 0.30 * (1 - 16 * TEST_EPS)))
            fail_msg("%s row %ld: obstacle distance %.17g < 0.30", name, k, V(r, k, C_DIST));
    }
}

static void test_safe_and_hyst_keep_limits_distance_and_speeds(void **state)
{
    (void)state;
    check_limits(&safe_run, "safe");
    check_limits(&hyst_run, "hyst");
}

static long activation_changes(const run_data *r)
{
    long k, n = 0;
    for (k = 1; k < r->rows; k++) {
        unsigned long a = (unsigned long)V(r, k, C_ACTIVE),
                      b = (unsigned long)V(r, k - 1, C_ACTIVE);
        unsigned long x = a ^ b;
        while (x) {
            n += (long)(x & 1u);
            x >>= 1;
        }
    }
    return n;
}

static void test_hyst_changes_activation_no_more_than_safe(void **state)
{
    long safe_n = activation_changes(&safe_run), hyst_n = activation_changes(&hyst_run);
    (void)state;
    assert_true(safe_n > 0); /* the run does switch tasks */
    if (!(hyst_n <= safe_n)) fail_msg("hyst: %ld activation changes, safe: %ld", hyst_n, safe_n);
}

static void test_block_stops_the_arm_while_pulled_outward(void **state)
{
    const run_data *r = &block_run;
    long k, blocked = 0, pulled = 0, released = -1;
    int j;
    (void)state;
    check_limits(r, "block");
    for (k = 0; k < r->rows; k++) {
        unsigned long act = (unsigned long)V(r, k, C_ACTIVE);
        sbik_real q[GYM_DOF], J[2 * GYM_DOF];
        double ex = V(r, k, C_XD) - V(r, k, C_X), ey = V(r, k, C_YD) - V(r, k, C_Y);
        int outward = 1;
        if ((act & GYM_JOINT_MASK) != GYM_JOINT_MASK) {
            if (blocked > 0 && released < 0) released = k;
            continue;
        }
        blocked++;
        for (j = 0; j < GYM_DOF; j++) q[j] = (sbik_real)V(r, k, C_Q + j);
        gym_jacobian(q, J);
        for (j = 0; j < GYM_DOF; j++) {
            double side = q[j] > 0 ? 1.0 : -1.0;
            double qd = V(r, k, C_QD + j);
            /* moving joint j alone to reduce the error goes toward its limit */
            if (!(side * (ex * (double)J[j] + ey * (double)J[GYM_DOF + j]) > 0)) outward = 0;
            /* never toward the limit: zero or back inside, to rounding */
            if (!(side * qd <= 2 * VTOL))
                fail_msg("block row %ld: joint %d moves toward its limit (qd %.3g)", k, j + 1, qd);
        }
        pulled += outward && sqrt(ex * ex + ey * ey) > 0.01;
    }
    /* The scenario does what it is for: a long stop under an outward pull
     * (seconds, not a few rows), then the path lets the arm go and it
     * tracks again (tracking error at the end below 1 mm). */
    assert_true(blocked >= 3000);
    assert_true(pulled >= 3000);
    assert_true(released > 0);
    {
        long last = r->rows - 1;
        double ex = V(r, last, C_XD) - V(r, last, C_X), ey = V(r, last, C_YD) - V(r, last, C_Y);
        assert_true(sqrt(ex * ex + ey * ey) < 1e-3);
    }
}

/* Read a whole file; NULL if it cannot be read. */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    return read_stream(f, len);
}

/* The summary says why "every set satisfied" is NO: the orientation task
 * (lowest priority) leaves its set at the first row whose printed phi is
 * outside +-phimax, found here from the CSV, and the chosen candidates had
 * let it go; the block scenario, which keeps every set, gives no reason. */
static void summary_text(const run_data *r, gym_summary *sum, char **text)
{
    size_t len = 0;
    FILE *f = open_memstream(text, &len);
    assert_non_null(f);
    gym_summarize(&r->tr, sum);
    assert_int_equal(gym_print_summary(f, &r->tr, sum), 0);
    fclose(f);
}

static void test_summary_says_why_sets_were_not_satisfied(void **state)
{
    (void)state;
    const run_data *r = &safe_run;
    double phimax = (double)r->tr.world.phimax;
    long first = -1;
    for (long k = 0; k < r->rows && first < 0; k++) {
        if (!(fabs(V(r, k, C_PHI)) <= phimax)) first = k;
    }
    assert_true(first > 0);
    gym_summary sum;
    char *text = NULL;
    summary_text(r, &sum, &text);
    assert_int_equal(sum.all_sets_ok, 0);
    char want[96];
    snprintf(want, sizeof want, "because orientation left its set at t = %.3f s", V(r, first, C_T));
    if (!strstr(text, want)) fail_msg("summary lacks '%s':\n%s", want, text);
    assert_non_null(strstr(text, "let go by the priorities"));
    assert_true(sum.let_go_t[GYM_TASK_ORIENTATION] >= 0 &&
                sum.let_go_t[GYM_TASK_ORIENTATION] <= (double)r->tr.row[first].t);
    free(text);

    summary_text(&block_run, &sum, &text);
    assert_non_null(strstr(text, "every set satisfied yes"));
    assert_null(strstr(text, "because"));
    free(text);
}

static void test_tool_runs_are_byte_identical(void **state)
{
    const char *build = getenv("SBIK_BUILD");
    char dir[] = "/tmp/sbik_gym_det_XXXXXX";
    char cmd[2048], a_path[128], b_path[128];
    char *a, *b;
    size_t alen = 0, blen = 0;
    (void)state;
    if (!build) build = "build";
    assert_non_null(mkdtemp(dir));
    snprintf(a_path, sizeof a_path, "%s/a.csv", dir);
    snprintf(b_path, sizeof b_path, "%s/b.csv", dir);
    /* The second run writes to standard output: the summary (standard
     * error) must not get into it. */
    snprintf(cmd, sizeof cmd,
             "'%s/sbik-gym' --mode safe --csv '%s' 2>/dev/null && "
             "'%s/sbik-gym' > '%s' 2>/dev/null",
             build, a_path, build, b_path);
    assert_int_equal(system(cmd), 0);
    a = slurp(a_path, &alen);
    b = slurp(b_path, &blen);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(alen, blen);
    assert_memory_equal(a, b, alen);
    /* and the tool writes what the in-process run of this build wrote */
    assert_int_equal(alen, safe_run.csv_len);
    assert_memory_equal(a, safe_run.csv, alen);
    free(a);
    free(b);
    remove(a_path);
    remove(b_path);
    rmdir(dir);
}

/* ---- SVG ---- */

/* A small XML well-formedness check: one root element, tags nested and
 * closed in order, attributes name="value" (no '<' inside), entities among
 * the five predefined and numeric ones, comments and the prolog skipped.
 * Returns NULL when well formed, else a static message. */
static const char *xml_check(const char *s)
{
    static char msg[128];
    const char *stack[256];
    size_t stack_len[256];
    int depth = 0, roots = 0;
    const char *p = s;

    while (*p) {
        if (*p == '&') {
            const char *e = strchr(p, ';');
            if (!e || (strncmp(p, "&amp;", 5) && strncmp(p, "&lt;", 4) && strncmp(p, "&gt;", 4) &&
                       strncmp(p, "&quot;", 6) && strncmp(p, "&apos;", 6) && p[1] != '#'))
                return "bad entity";
            p = e + 1;
            continue;
        }
        if (*p == '>') return "stray '>'";
        if (*p != '<') {
            if (depth == 0 && !(*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t'))
                return "text outside the root element";
            p++;
            continue;
        }
        if (strncmp(p, "<?", 2) == 0) {
            const char *e = strstr(p, "?>");
            if (!e) return "unclosed processing instruction";
            p = e + 2;
            continue;
        }
        if (strncmp(p, "<!--", 4) == 0) {
            const char *e = strstr(p, "-->");
            if (!e) return "unclosed comment";
            p = e + 3;
            continue;
        }
        if (p[1] == '/') {
            const char *n = p + 2, *e = n;
            while (*e && *e != '>' && *e != ' ') e++;
            if (depth == 0 || (size_t)(e - n) != stack_len[depth - 1] ||
                strncmp(n, stack[depth - 1], stack_len[depth - 1]) != 0) {
                snprintf(msg, sizeof msg, "mismatched closing tag at offset %ld", (long)(p - s));
                return msg;
            }
            while (*e == ' ') e++;
            if (*e != '>') return "bad closing tag";
            depth--;
            p = e + 1;
            continue;
        }
        {
            const char *n = p + 1, *e = n;
            while ((*e >= 'a' && *e <= 'z') || (*e >= 'A' && *e <= 'Z') ||
                   (*e >= '0' && *e <= '9') || *e == '-' || *e == ':' || *e == '_')
                e++;
            if (e == n) return "empty tag name";
            if (depth == 0 && ++roots > 1) return "more than one root element";
            if (depth >= 256) return "too deep";
            stack[depth] = n;
            stack_len[depth] = (size_t)(e - n);
            /* attributes */
            for (;;) {
                while (*e == ' ' || *e == '\n' || *e == '\t') e++;
                if (*e == '>') {
                    depth++;
                    p = e + 1;
                    break;
                }
                if (e[0] == '/' && e[1] == '>') {
                    p = e + 2;
                    break;
                }
                if (!((*e >= 'a' && *e <= 'z') || (*e >= 'A' && *e <= 'Z')))
                    return "bad attribute name";
                while ((*e >= 'a' && *e <= 'z') || (*e >= 'A' && *e <= 'Z') || *e == '-' ||
                       *e == ':' || *e == '_' || (*e >= '0' && *e <= '9'))
                    e++;
                if (e[0] != '=' || e[1] != '"') return "attribute without =\"value\"";
                e += 2;
                while (*e && *e != '"') {
                    if (*e == '<') return "'<' in an attribute value";
                    e++;
                }
                if (*e != '"') return "unterminated attribute value";
                e++;
            }
        }
    }
    if (depth != 0) return "unclosed element";
    if (roots != 1) return "no root element";
    return NULL;
}

static void test_xml_checker_rejects_broken_xml(void **state)
{
    (void)state;
    /* the checker itself, on constructions with a known answer */
    assert_null(xml_check("<?xml version=\"1.0\"?>\n<a x=\"1\"><b/>t &amp; u</a>\n"));
    assert_non_null(xml_check("<a><b></a></b>"));
    assert_non_null(xml_check("<a x=1></a>"));
    assert_non_null(xml_check("<a>&nbsp;</a>"));
    assert_non_null(xml_check("<a></a><b></b>"));
    assert_non_null(xml_check("<a>"));
    assert_non_null(xml_check("<a x=\"<\"></a>"));
}

/* Number of points of the polylines inside the element with id="id". */
static long series_points(const char *svg, const char *id)
{
    char key[64];
    const char *g, *end, *p;
    long n = 0;
    snprintf(key, sizeof key, "id=\"%s\"", id);
    g = strstr(svg, key);
    if (!g) return -1;
    end = strstr(g, "</g>");
    if (!end) return -1;
    for (p = g; (p = strstr(p, "points=\"")) != NULL && p < end; p++) {
        const char *q = p + 8;
        while (*q && *q != '"') {
            if (*q == ',') n++;
            q++;
        }
    }
    return n;
}

static void test_svg_figures_are_well_formed_with_their_series(void **state)
{
    static const struct {
        const char *file;
        const char *ids[12];
        int series; /* the first ids that are curves (polylines with enough points) */
    } figs[] = {
        {"arm.svg", {"desired-path-1", "actual-path-1", "actual-path-4", "obstacle", NULL}, 2},
        {"activation.svg",
         {"alpha", "candidates", "active-1", "included-1", "active-5", "included-7", "equality-6",
          NULL},
         2},
        {"joints.svg",
         {"q1", "q2", "q3", "q4", "q1-limit-max", "q4-limit-min", "q2-threshold-max",
          "q3-threshold-min", NULL},
         4},
        {"distance.svg", {"dist", "dist-bound", "dist-threshold", NULL}, 1},
        {"position.svg", {"x", "xd", "y", "yd", "error", "held-back", NULL}, 5},
        {"anim.svg", {"actual-path", "desired-path", "arm", "target", "progress", NULL}, 2},
        {"speed.svg", {"qd1", "qd2", "qd3", "qd4", "qd1-limit-max", "qd4-limit-min", NULL}, 4},
        {"accel.svg", {"qdd1", "qdd2", "qdd3", "qdd4", NULL}, 4},
    };
    char dir[] = "/tmp/sbik_gym_svg_XXXXXX";
    int xmllint = system("command -v xmllint > /dev/null 2>&1") == 0;
    size_t i;
    (void)state;
    assert_non_null(mkdtemp(dir));
    assert_int_equal(gym_write_figures(&safe_run.tr, dir), 0);
    for (i = 0; i < sizeof figs / sizeof figs[0]; i++) {
        char path[256], cmd[512];
        size_t len;
        char *svg;
        const char *err;
        int k;
        snprintf(path, sizeof path, "%s/%s", dir, figs[i].file);
        svg = slurp(path, &len);
        assert_non_null(svg);
        err = xml_check(svg);
        if (err) fail_msg("%s: %s", figs[i].file, err);
        assert_non_null(strstr(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert_non_null(strstr(svg, "<title>"));
        assert_non_null(strstr(svg, "<text")); /* titles, ticks, labels */
        for (k = 0; figs[i].ids[k]; k++) {
            char key[64];
            snprintf(key, sizeof key, "id=\"%s\"", figs[i].ids[k]);
            if (!strstr(svg, key)) fail_msg("%s: no element %s", figs[i].file, key);
            /* a time series has a point per half pixel column at least;
             * a path is decimated to 0.7 px steps and may be short */
            if (k < figs[i].series &&
                series_points(svg, figs[i].ids[k]) < (figs[i].file[1] == 'r' ? 20 : 100))
                fail_msg("%s: series %s has %ld points", figs[i].file, figs[i].ids[k],
                         series_points(svg, figs[i].ids[k]));
        }
        if (strcmp(figs[i].file, "anim.svg") == 0)
            assert_non_null(strstr(svg, "<animate attributeName=\"x1\""));
        if (strcmp(figs[i].file, "arm.svg") == 0)
            assert_non_null(strstr(svg, "class=\"snapshot\""));
        if (xmllint) {
            snprintf(cmd, sizeof cmd, "xmllint --noout '%s'", path);
            assert_int_equal(system(cmd), 0);
        }
        free(svg);
        remove(path);
    }
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest unit[] = {
        cmocka_unit_test(test_forward_start_matches_gym_md),
        cmocka_unit_test(test_forward_poses_by_hand),
        cmocka_unit_test(test_jacobian_matches_finite_differences),
        cmocka_unit_test(test_obstacle_row_matches_finite_differences),
        cmocka_unit_test(test_path_passes_gym_md_waypoints_at_rest),
        cmocka_unit_test(test_path_velocity_is_the_derivative_and_continuous),
        cmocka_unit_test(test_setup_orders_tasks_as_gym_md),
        cmocka_unit_test(test_block_starts_in_bearing_areas_pulled_outward),
        cmocka_unit_test(test_xml_checker_rejects_broken_xml),
    };
    const struct CMUnitTest runs[] = {
        cmocka_unit_test(test_csv_has_header_and_15001_rows),
        cmocka_unit_test(test_rows_are_explicit_euler),
        cmocka_unit_test(test_safe_and_hyst_keep_limits_distance_and_speeds),
        cmocka_unit_test(test_hyst_changes_activation_no_more_than_safe),
        cmocka_unit_test(test_block_stops_the_arm_while_pulled_outward),
        cmocka_unit_test(test_summary_says_why_sets_were_not_satisfied),
        cmocka_unit_test(test_tool_runs_are_byte_identical),
        cmocka_unit_test(test_svg_figures_are_well_formed_with_their_series),
    };
    int failed = cmocka_run_group_tests_name("gym kinematics and setup", unit, NULL, NULL);
    failed += cmocka_run_group_tests_name("gym runs", runs, runs_setup, runs_teardown);
    return failed ? 1 : 0;
}
