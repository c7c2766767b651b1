/*
 * test_virtual_port.c - the simulated clock of port/virtual/: the port
 * contract (port/sbik_port.h) on it, and the runner on it measuring exactly
 * what the contract's definitions say, since no host noise reaches it.
 */
#include <stdint.h>
#include "support/sbik_test.h"
#include "sbik/sbik_rate.h"
#include "../port/virtual/sbik_port_virtual.h"

#define PERIOD 1000000u /* 1 ms */

static void test_the_clock_moves_only_when_told(void **state)
{
    (void)state;
    assert_int_equal(sbik_port_init(), 0);
    sbik_port_virtual_set_ns(5000);
    assert_true(sbik_port_now_ns() == 5000);
    assert_true(sbik_port_now_ns() == 5000); /* reading takes no time */
    sbik_port_wait_until_ns(4000);           /* passed: returns at once */
    assert_true(sbik_port_now_ns() == 5000);
    sbik_port_wait_until_ns(9000); /* never before the deadline, and no later */
    assert_true(sbik_port_now_ns() == 9000);
    sbik_port_virtual_advance_ns(250);
    assert_true(sbik_port_now_ns() == 9250);
    sbik_port_virtual_set_ns(100); /* a restart may go back */
    assert_true(sbik_port_now_ns() == 100);
}

static void test_advance_saturates(void **state)
{
    (void)state;
    sbik_port_virtual_set_ns(UINT64_MAX - 10);
    sbik_port_virtual_advance_ns(11);
    assert_true(sbik_port_now_ns() == UINT64_MAX);
    sbik_port_virtual_advance_ns(UINT64_MAX);
    assert_true(sbik_port_now_ns() == UINT64_MAX);
    sbik_port_wait_until_ns(UINT64_MAX);
    assert_true(sbik_port_now_ns() == UINT64_MAX);
}

static void test_no_cycle_counter_and_empty_sections(void **state)
{
    uint32_t cycles = 77;
    (void)state;
    assert_int_equal(sbik_port_cycles(&cycles), 0);
    assert_int_equal(cycles, 77); /* "leave *cycles alone" */
    sbik_port_critical_exit(sbik_port_critical_enter());
}

/* A cycle that computes for compute_ns[calls] of simulated time. */
typedef struct {
    uint64_t compute_ns[8];
    int calls;
} workload;

static int computing_cycle(void *user, const sbik_rate_tick *tick)
{
    workload *w = (workload *)user;
    (void)tick;
    sbik_port_virtual_advance_ns(w->compute_ns[w->calls]);
    w->calls += 1;
    return 0;
}

/* sbik_rate.h's definitions on an exact clock: a cycle overruns when it
 * ends after release + period; CATCH_UP runs every release, late ones back
 * to back; the run's releases are origin + k period. One cycle of 3.5
 * periods at k = 2 overruns, and so do the two late releases it pushes
 * past their own deadlines (they end at origin + 5.5 P, after 4 P and 5 P),
 * the next (due 5 P, ends 5.5 P, before 6 P) does not: 3 overruns, none
 * dropped, 3 consecutive at worst. */
static void test_the_runner_measures_the_contract_exactly(void **state)
{
    sbik_rate rate;
    sbik_rate_stats st;
    workload w = {{0, 0, 3 * PERIOD + PERIOD / 2, 0, 0, 0, 0, 0}, 0};
    const sbik_rate_config cfg = {PERIOD, SBIK_OVERRUN_CATCH_UP, 0};
    (void)state;
    sbik_port_virtual_set_ns(1000);
    assert_int_equal(sbik_rate_init(&rate, &cfg), SBIK_OK);
    assert_int_equal(sbik_rate_run(&rate, 8, computing_cycle, NULL, &w), SBIK_OK);
    assert_int_equal(sbik_rate_get_stats(&rate, &st), SBIK_OK);
    assert_int_equal(w.calls, 8);
    assert_true(st.cycles == 8);
    assert_true(st.overruns == 3);
    assert_true(st.missed == 0);
    assert_int_equal(st.worst_consecutive_overruns, 3);
    assert_true(st.worst_compute_ns == 3 * PERIOD + PERIOD / 2);
    assert_int_equal(st.worst_compute_cycles, 0);
    assert_int_equal(st.outcome, SBIK_RATE_DONE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_clock_moves_only_when_told),
        cmocka_unit_test(test_advance_saturates),
        cmocka_unit_test(test_no_cycle_counter_and_empty_sections),
        cmocka_unit_test(test_the_runner_measures_the_contract_exactly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
