/*
 * test_panda_smooth.c - the Panda scenario's smooth mode (issue 13): the
 * whole 10 s run with the Panda's published acceleration limits (15, 7.5,
 * 10, 12.5, 15, 20, 20 rad/s^2) and jerk limit (7,500 rad/s^3) keeps every
 * bound of the scenario in every row, changes no joint speed by more than
 * its limit times dt between rows, needs no safety override, and tracks
 * the flange path about as well as the safe run. The accelerations and
 * jerks are recomputed here from the recorded rows.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sbik_test.h"
#include "../tools/gym/panda_run.h"

static panda_trace safe_tr, smooth_tr;
static panda_summary safe_sum, smooth_sum;

static int runs_setup(void **state)
{
    (void)state;
    if (panda_run(GYM_MODE_SAFE, PANDA_STEPS, &safe_tr) != SBIK_OK ||
        panda_run(GYM_MODE_SMOOTH, PANDA_STEPS, &smooth_tr) != SBIK_OK)
        return -1;
    panda_summarize(&safe_tr, &safe_sum);
    panda_summarize(&smooth_tr, &smooth_sum);
    return 0;
}

static int runs_teardown(void **state)
{
    (void)state;
    panda_trace_free(&safe_tr);
    panda_trace_free(&smooth_tr);
    return 0;
}

static void test_panda_smooth_keeps_every_bound(void **state)
{
    const panda_trace *tr = &smooth_tr;
    const panda_world *w = &tr->world;
    (void)state;
    for (long k = 0; k < tr->rows; k++) {
        const panda_row *r = &tr->row[k];
        assert_false(SBIK_FAILED(r->status));
        for (int i = 0; i < PANDA_DOF; i++) {
            if (!(r->q[i] >= w->qmin[i] && r->q[i] <= w->qmax[i]))
                fail_msg("row %ld: joint %d outside its limits", k, i + 1);
            if (!(fabs((double)r->qd[i]) <= (double)w->qdmax[i] * (1 + 16 * TEST_EPS)))
                fail_msg("row %ld: joint %d over its speed limit", k, i + 1);
        }
        for (int t = 0; t < PANDA_TASKS; t++) {
            sbik_real lo, hi, alo, ahi, sg;
            if (!(PANDA_SET_MASK & (1u << t))) continue;
            panda_task_bounds(w, t, &lo, &hi, &alo, &ahi);
            sg = panda_sigma(&r->st, r->q, t);
            if (!(sg >= lo && sg <= hi))
                fail_msg("row %ld: task %d at %g outside [%g, %g]", k, t, (double)sg, (double)lo,
                         (double)hi);
        }
    }
    assert_true(smooth_sum.all_ok);
}

static void test_panda_smooth_accelerations_and_jerk_within_the_published_limits(void **state)
{
    const panda_trace *tr = &smooth_tr;
    const double dt = (double)PANDA_DT;
    double jerk_max = 0;
    (void)state;
    for (long k = 1; k < tr->rows; k++) {
        const panda_row *r = &tr->row[k], *p = &tr->row[k - 1];
        for (int i = 0; i < PANDA_DOF; i++) {
            double a = (double)r->qd[i], b = (double)p->qd[i];
            /* slack: the rounding of the two speeds */
            if (!(fabs(a - b) <=
                  (double)tr->world.qddmax[i] * dt + 4 * TEST_EPS * (fabs(a) + fabs(b))))
                fail_msg("row %ld: joint %d accelerates at %g rad/s^2 (limit %g)", k, i + 1,
                         fabs(a - b) / dt, (double)tr->world.qddmax[i]);
            if (k > 1) {
                double c = (double)tr->row[k - 2].qd[i];
                jerk_max = fmax(jerk_max, fabs(a - 2 * b + c) / (dt * dt) /
                                              (1 + 8 * TEST_EPS * (fabs(a) + fabs(b) + fabs(c)) /
                                                       (7500 * dt * dt)));
            }
        }
    }
    assert_int_equal(smooth_sum.override_rows, 0);
    assert_int_equal(smooth_sum.acc_over_rows, 0);
    if (!(jerk_max <= 7500 * (1 + 1e-6)))
        fail_msg("largest jerk %g rad/s^3 over the Panda's 7,500", jerk_max);
    /* the limits do act: the safe run is far over them */
    assert_true(safe_sum.acc_ratio_max > 2);
    assert_true(safe_sum.jerk_max > 10 * 7500);
}

static void test_panda_smooth_tracks_close_to_safe(void **state)
{
    (void)state;
    /* within 1.5 times the safe run's error, rms and max */
    if (!(smooth_sum.err_rms <= 1.5 * safe_sum.err_rms &&
          smooth_sum.err_max <= 1.5 * safe_sum.err_max))
        fail_msg("smooth %.3f / %.3f mm, safe %.3f / %.3f mm (rms / max)", smooth_sum.err_rms * 1e3,
                 smooth_sum.err_max * 1e3, safe_sum.err_rms * 1e3, safe_sum.err_max * 1e3);
    assert_true(smooth_sum.chosen_changes_total <= safe_sum.chosen_changes_total);
}

int main(void)
{
    const struct CMUnitTest runs[] = {
        cmocka_unit_test(test_panda_smooth_keeps_every_bound),
        cmocka_unit_test(test_panda_smooth_accelerations_and_jerk_within_the_published_limits),
        cmocka_unit_test(test_panda_smooth_tracks_close_to_safe),
    };
    return cmocka_run_group_tests_name("panda smooth mode", runs, runs_setup, runs_teardown);
}
