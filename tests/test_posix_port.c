/*
 * test_posix_port.c - a short live run of the runner on the POSIX port
 * (port/posix/) at 1 kHz. A shared, noisy machine (valgrind, other jobs) can
 * make any cycle late, so this asserts only what noise cannot break: the
 * clock is monotonic and waits never return early, every release of a
 * CATCH_UP run runs, in order, on the grid, and a stall of 3.5 periods is
 * counted as overruns (and, under SKIP, as at least 3 dropped releases).
 * Noise can only add overruns, so the counts are lower bounds.
 */
#include <string.h>
#include "support/sbik_test.h"
#include "sbik/sbik_rate.h"
#include "../port/posix/sbik_port_posix.h"

#define PERIOD 1000000u /* 1 ms */
#define CYCLES 300
#define STALL_AT 100

typedef struct {
    uint64_t calls;
    uint64_t first_release;
    uint64_t prev_release;
    uint64_t prev_cycle;
    int bad_order;        /* releases not advancing by whole periods */
    int early;            /* a start before its release */
    uint64_t stall_cycle; /* cycle index of the stalled call */
    uint64_t after_stall; /* cycle index of the call after it */
} record;

static int recording_cycle(void *user, const sbik_rate_tick *tick)
{
    record *r = (record *)user;

    if (tick->start_ns < tick->release_ns) {
        r->early = 1;
    }
    if (r->calls == 0) {
        r->first_release = tick->release_ns;
    } else if (tick->cycle <= r->prev_cycle ||
               tick->release_ns - r->prev_release !=
                   (tick->cycle - r->prev_cycle) * (uint64_t)PERIOD) {
        r->bad_order = 1;
    }
    if (r->calls == STALL_AT + 1) {
        r->after_stall = tick->cycle;
    }
    if (r->calls == STALL_AT) {
        r->stall_cycle = tick->cycle;
        sbik_port_wait_until_ns(tick->start_ns + 3 * PERIOD + PERIOD / 2);
    }
    r->prev_release = tick->release_ns;
    r->prev_cycle = tick->cycle;
    r->calls += 1;
    return 0;
}

static void run(sbik_overrun_policy policy, record *r, sbik_rate_stats *st)
{
    sbik_rate rate;
    sbik_rate_config cfg;

    memset(r, 0, sizeof *r);
    cfg.period_ns = PERIOD;
    cfg.policy = policy;
    cfg.watchdog_overruns = 0;
    assert_int_equal(sbik_rate_init(&rate, &cfg), SBIK_OK);
    assert_int_equal(sbik_rate_run(&rate, CYCLES, recording_cycle, NULL, r), SBIK_OK);
    sbik_rate_get_stats(&rate, st);
}

static void test_posix_clock_is_monotonic_and_waits_are_not_early(void **state)
{
    uint64_t t0, t1, t;
    int i;
    (void)state;

    assert_int_equal(sbik_port_init(), 0);
    t0 = sbik_port_now_ns();
    for (i = 0; i < 5; ++i) {
        const uint64_t deadline = sbik_port_now_ns() + 200000u; /* 0.2 ms */
        sbik_port_wait_until_ns(deadline);
        t = sbik_port_now_ns();
        assert_true(t >= deadline);
    }
    t1 = sbik_port_now_ns();
    assert_true(t1 >= t0 + 5 * 200000u);
    /* A deadline in the past returns at once (well, within a second). */
    sbik_port_wait_until_ns(t0);
    assert_true(sbik_port_now_ns() - t1 < 1000000000u);
}

static void test_posix_catch_up_runs_every_cycle_and_counts_the_stall(void **state)
{
    record r;
    sbik_rate_stats st;
    (void)state;

    run(SBIK_OVERRUN_CATCH_UP, &r, &st);
    assert_int_equal(r.calls, CYCLES);
    assert_int_equal(st.cycles, CYCLES);
    assert_int_equal(st.outcome, SBIK_RATE_DONE);
    assert_int_equal(st.missed, 0);
    assert_false(r.early);
    assert_false(r.bad_order);
    /* every release ran: the last one is release CYCLES - 1 */
    assert_int_equal(r.prev_cycle, CYCLES - 1);
    assert_int_equal(r.prev_release - r.first_release, (uint64_t)(CYCLES - 1) * PERIOD);
    /* the stalled cycle ends >= 3.5 periods after its release, so it and the
     * two releases run back to back after it overran their deadlines */
    assert_true(st.overruns >= 3);
    assert_true(st.worst_consecutive_overruns >= 3);
    assert_true(st.worst_compute_ns >= 3 * PERIOD + PERIOD / 2);
    assert_true(st.worst_lateness_ns >= 2 * PERIOD);
}

static void test_posix_skip_drops_the_stalled_releases(void **state)
{
    record r;
    sbik_rate_stats st;
    (void)state;

    run(SBIK_OVERRUN_SKIP, &r, &st);
    assert_int_equal(r.calls, CYCLES);
    assert_int_equal(st.cycles, CYCLES);
    assert_false(r.early);
    assert_false(r.bad_order);
    assert_true(st.overruns >= 1);
    assert_true(st.missed >= 3);
    assert_true(r.after_stall >= r.stall_cycle + 4);
    assert_int_equal(r.prev_release - r.first_release, r.prev_cycle * (uint64_t)PERIOD);
    assert_int_equal(r.prev_cycle, CYCLES - 1 + st.missed);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_posix_clock_is_monotonic_and_waits_are_not_early),
        cmocka_unit_test(test_posix_catch_up_runs_every_cycle_and_counts_the_stall),
        cmocka_unit_test(test_posix_skip_drops_the_stalled_releases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
