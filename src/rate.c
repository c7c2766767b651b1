/*
 * rate.c - the fixed-rate runner: absolute deadlines, overrun policies,
 * statistics, watchdog. Platform independent; time comes from the port
 * contract only.
 */
#include <stddef.h>
#include <string.h>
#include "rate_internal.h"
#include "../port/sbik_port.h"

/* The public storage must hold the private layout. */
SBIK_STATIC_ASSERT(rate_size_bounds_layout, sizeof(sbik_rate_impl) <= SBIK_RATE_SIZE);
SBIK_STATIC_ASSERT(rate_storage_fits, sizeof(sbik_rate_impl) <= sizeof(sbik_rate));

/* Init never reads the storage (it may be uninitialised): a matching caller
 * starts afresh (which ends a run that called it: `busy` is cleared),
 * another one is refused and the storage marked so. */
/* config by reference §7's rule: SBIK_OK, or the refusal and *why. */
static sbik_status check_config(const sbik_rate_config *config, const char **why)
{
    if (config->period_ns == 0) {
        *why = "period_ns must be > 0";
        return SBIK_ERR_PARAM;
    }
    if (config->policy != SBIK_OVERRUN_SKIP && config->policy != SBIK_OVERRUN_CATCH_UP) {
        *why = "policy must be SBIK_OVERRUN_SKIP or SBIK_OVERRUN_CATCH_UP";
        return SBIK_ERR_PARAM;
    }
    if (config->period_ns > SBIK_RATE_MAX_PERIOD_NS) {
        *why = "period_ns is above SBIK_RATE_MAX_PERIOD_NS";
        return SBIK_ERR_RANGE;
    }
    return SBIK_OK;
}

const char *sbik_rate_config_why(const sbik_rate_config *config)
{
    const char *why = NULL;
    if (config == NULL) {
        return "no configuration given";
    }
    (void)check_config(config, &why);
    return why;
}

sbik_status sbik_rate_init_abi(sbik_rate *handle, const sbik_rate_config *config, sbik_abi abi)
{
    sbik_rate_impl *rate = sbik_rate_impl_of(handle);
    const char *why;
    sbik_status st;
    if (rate == NULL || config == NULL) {
        return SBIK_ERR_NULL;
    }
    if (sbik_abi_check(&abi, sizeof(sbik_rate)) != SBIK_OK) {
        sbik_abi_mark_refused(handle, &abi);
        return SBIK_ERR_CONFIG;
    }
    st = check_config(config, &why);
    if (st != SBIK_OK) {
        return st;
    }
    rate->config = *config;
    rate->head.abi_state = SBIK_ABI_STATE_READY;
    rate->head.busy = 0;
    rate->started = 0;
    rate->origin_ns = 0;
    rate->next = 0;
    rate->last_start_ns = 0;
    rate->last_release_ns = 0;
    rate->last_index = 0;
    rate->have_last = 0;
    memset(&rate->stats, 0, sizeof rate->stats);
    return SBIK_OK;
}

static uint64_t diff_or_zero(uint64_t later, uint64_t earlier)
{
    return later > earlier ? later - earlier : 0;
}

/* Everything a finished cycle changes in the statistics, done inside the
 * port's critical section so that a reader never sees half of it. */
static void account(sbik_rate_impl *rate, const sbik_rate_tick *tick, uint64_t end_ns,
                    int have_cycles, uint32_t cycles_used, int overrun)
{
    sbik_rate_stats *s = &rate->stats;
    const uint64_t lateness = diff_or_zero(tick->start_ns, tick->release_ns);
    const uint64_t compute = diff_or_zero(end_ns, tick->start_ns);
    sbik_port_state state = sbik_port_critical_enter();

    s->cycles += 1;
    s->missed += tick->missed;
    s->sum_lateness_ns += lateness;
    if (lateness > s->worst_lateness_ns) {
        s->worst_lateness_ns = lateness;
    }
    if (compute > s->worst_compute_ns) {
        s->worst_compute_ns = compute;
    }
    if (have_cycles && cycles_used > s->worst_compute_cycles) {
        s->worst_compute_cycles = cycles_used;
    }
    if (rate->have_last) {
        /* The gap between starts against the gap between their releases:
         * the same formula whether or not releases were skipped between. */
        const uint64_t gap = tick->start_ns - rate->last_start_ns;
        const uint64_t nominal = tick->release_ns - rate->last_release_ns;
        const uint64_t jitter = gap > nominal ? gap - nominal : nominal - gap;
        if (jitter > s->worst_jitter_ns) {
            s->worst_jitter_ns = jitter;
        }
    }
    if (overrun) {
        s->overruns += 1;
        s->consecutive_overruns += 1;
        if (s->consecutive_overruns > s->worst_consecutive_overruns) {
            s->worst_consecutive_overruns = s->consecutive_overruns;
        }
    } else {
        s->consecutive_overruns = 0;
    }
    sbik_port_critical_exit(state);

    rate->last_start_ns = tick->start_ns;
    rate->last_release_ns = tick->release_ns;
    rate->have_last = 1;
}

static void set_outcome(sbik_rate_impl *rate, sbik_rate_outcome outcome, int tripped)
{
    sbik_port_state state = sbik_port_critical_enter();
    rate->stats.outcome = outcome;
    if (tripped) {
        rate->stats.watchdog_tripped = 1;
    }
    sbik_port_critical_exit(state);
}

/* The release of the next cycle. Under SKIP, when the previous cycle ended
 * past it (or the caller paused between runs), resume on the first release
 * not yet passed, as a timer counting expirations would, and count the
 * releases dropped in *missed. The decision uses the cycle's end, not a
 * fresh clock read, so a cycle that met its deadline never causes a drop. */
static uint64_t next_release(sbik_rate_impl *rate, uint64_t last_end, uint64_t *missed)
{
    const uint64_t period = rate->config.period_ns;
    uint64_t release = rate->origin_ns + rate->next * period;

    *missed = 0;
    if (rate->config.policy == SBIK_OVERRUN_SKIP && last_end > release) {
        /* the first release at or after last_end, rounded up without the
         * sum that could wrap */
        const uint64_t since = last_end - rate->origin_ns;
        const uint64_t k = since / period + (since % period != 0);
        *missed = k - rate->next;
        rate->next = k;
        release = rate->origin_ns + k * period;
    }
    return release;
}


/* One cycle at release: wait for it, call fn, account for it. Returns
 * whether fn asked to stop (1 or 0; -1, nothing accounted, when fn
 * re-initialised the runner); *end is when it ended, *overrun whether it
 * ended past its deadline. */
static int run_cycle(sbik_rate_impl *rate, uint64_t release, uint64_t missed, sbik_rate_cycle_fn fn,
                     void *user, uint64_t *end, int *overrun)
{
    sbik_rate_tick tick;
    uint32_t c0 = 0, c1 = 0;
    int have_cycles;
    int stop_asked;

    sbik_port_wait_until_ns(release);
    tick.missed = missed;
    tick.cycle = rate->next;
    tick.release_ns = release;
    tick.elapsed_ns = release - rate->origin_ns;
    tick.start_ns = sbik_port_now_ns();
    have_cycles = sbik_port_cycles(&c0);

    stop_asked = fn(user, &tick) != 0;
    if (!sbik_entry_still(&rate->head)) {
        return -1;
    }

    *end = sbik_port_now_ns();
    if (have_cycles) {
        have_cycles = sbik_port_cycles(&c1);
    }
    *overrun = *end > release + rate->config.period_ns;
    account(rate, &tick, *end, have_cycles, c1 - c0, *overrun);
    rate->next += 1;
    return stop_asked;
}

/* sbik_rate_run once admitted (rate->head.busy set). */
static sbik_status run_admitted(sbik_rate_impl *rate, uint64_t cycles, sbik_rate_cycle_fn fn,
                                sbik_rate_stop_fn stop, void *user)
{
    uint64_t done;
    uint64_t last_end;

    if (rate->stats.watchdog_tripped) {
        return SBIK_ERR_STATE;
    }
    if (cycles == 0) {
        return SBIK_ERR_SIZE;
    }
    if (!rate->started) {
        rate->origin_ns = sbik_port_now_ns();
        rate->next = 0;
        rate->started = 1;
        /* origin + (k + 1) period <= 2^64 - 1 for every k up to it */
        rate->last_index = (UINT64_MAX - rate->origin_ns) / rate->config.period_ns;
        last_end = rate->origin_ns;
    } else {
        /* Resuming: the time since the previous call counts as if the last
         * cycle had run until now. */
        last_end = sbik_port_now_ns();
    }

    for (done = 0; done < cycles; ++done) {
        uint64_t missed;
        uint64_t release;
        int overrun;
        int stop_asked;
        release = next_release(rate, last_end, &missed);
        /* a release whose deadline would not fit 64 bits is never run (the
         * clock is near 2^64 ns, 584 years): nothing wraps, the unsigned
         * product above included, whose value is then not used */
        if (rate->next >= rate->last_index) {
            return SBIK_ERR_RANGE;
        }
        stop_asked = run_cycle(rate, release, missed, fn, user, &last_end, &overrun);
        if (stop_asked < 0) {
            return SBIK_ERR_STATE;
        }

        if (overrun && rate->config.watchdog_overruns > 0 &&
            rate->stats.consecutive_overruns >= rate->config.watchdog_overruns) {
            set_outcome(rate, SBIK_RATE_WATCHDOG, 1);
            if (stop != NULL) {
                stop(user);
            }
            return sbik_entry_still(&rate->head) ? SBIK_OK : SBIK_ERR_STATE;
        }
        if (stop_asked) {
            set_outcome(rate, SBIK_RATE_CALLBACK, 0);
            return SBIK_OK;
        }
    }
    set_outcome(rate, SBIK_RATE_DONE, 0);
    return SBIK_OK;
}

sbik_status sbik_rate_run(sbik_rate *handle, uint64_t cycles, sbik_rate_cycle_fn fn,
                          sbik_rate_stop_fn stop, void *user)
{
    sbik_rate_impl *rate = sbik_rate_impl_of(handle);
    sbik_status st = sbik_entry_begin(rate ? &rate->head : NULL, fn != NULL);
    if (st == SBIK_OK) {
        st = run_admitted(rate, cycles, fn, stop, user);
        sbik_entry_end(&rate->head);
    }
    return st;
}

sbik_status sbik_rate_get_stats(const sbik_rate *handle, sbik_rate_stats *stats)
{
    const sbik_rate_impl *rate = sbik_rate_impl_of_const(handle);
    sbik_port_state state;
    sbik_status st = sbik_rate_read(rate);

    if (st != SBIK_OK) {
        return st;
    }
    if (stats == NULL) {
        return SBIK_ERR_NULL;
    }
    state = sbik_port_critical_enter();
    /* every byte, padding included: the runner's statistics were cleared
     * whole by sbik_rate_init (memcpy, not a struct copy that may skip it) */
    memcpy(stats, &rate->stats, sizeof *stats);
    sbik_port_critical_exit(state);
    return SBIK_OK;
}
