/*
 * controller.c - one cycle of closed-loop inverse kinematics (paper eq. 4):
 * update tasks -> solver step -> q_des += dt * qdot -> actuate, and its
 * binding to the fixed-rate runner.
 */
#include <stddef.h>
#include <string.h>
#include "controller_internal.h"
#include "solver_internal.h"
#include "../port/sbik_port.h"

/* The public storage must hold the private layout. */
SBIK_STATIC_ASSERT(controller_size_bounds_layout,
                   sizeof(sbik_controller_impl) <= SBIK_CONTROLLER_SIZE);
SBIK_STATIC_ASSERT(controller_storage_fits,
                   sizeof(sbik_controller_impl) <= sizeof(sbik_controller));

/* A configuration value within the input range (sbik_solver.h): NaN and Inf
 * SBIK_ERR_NONFINITE, finite above SBIK_INPUT_MAX SBIK_ERR_RANGE. */
static sbik_status check_values(int n, const sbik_real *x)
{
    int i;
    if (!sbik_all_finite(n, x)) {
        return SBIK_ERR_NONFINITE;
    }
    for (i = 0; i < n; ++i) {
        if (!(x[i] <= SBIK_INPUT_MAX && x[i] >= -SBIK_INPUT_MAX)) {
            return SBIK_ERR_RANGE;
        }
    }
    return SBIK_OK;
}

/* dt's nanoseconds into *ns, range-checked before the conversion (which is
 * undefined for a value a uint64_t cannot hold): the status rule of
 * reference §7 for dt, then 1 ns .. SBIK_RATE_MAX_PERIOD_NS after rounding. */
static sbik_status period_of(sbik_real dt, uint64_t *ns)
{
    sbik_real x;
    if (!sbik_all_finite(1, &dt)) {
        return SBIK_ERR_NONFINITE;
    }
    if (!(dt > 0)) {
        return SBIK_ERR_DT;
    }
    x = dt * SBIK_R(1e9) + SBIK_R(0.5);
    if (!(x >= SBIK_R(1.0) && x < (sbik_real)SBIK_RATE_MAX_PERIOD_NS + SBIK_R(0.5))) {
        return SBIK_ERR_RANGE;
    }
    *ns = (uint64_t)x;
    return SBIK_OK;
}

/* Init never reads the controller's storage (it may be uninitialised): a
 * matching caller starts afresh (which ends a cycle or run that called it:
 * `busy` is cleared), another one is refused and the storage marked so. The
 * solver is taken for stepping: its enter check, as every call that may
 * change it makes. */
sbik_status sbik_controller_init_abi(sbik_controller *handle, sbik_solver *solver,
                                     const sbik_real *q0, sbik_real dt,
                                     sbik_controller_update_fn update,
                                     sbik_controller_actuate_fn actuate, void *user, sbik_abi abi)
{
    sbik_controller_impl *ctl = sbik_controller_impl_of(handle);
    int n;
    uint64_t period_ns = 0;
    sbik_status st;

    if (ctl == NULL || solver == NULL || q0 == NULL || update == NULL || actuate == NULL) {
        return SBIK_ERR_NULL;
    }
    st = sbik_solver_enter(sbik_solver_impl_of(solver));
    if (sbik_abi_check(&abi, sizeof(sbik_controller)) != SBIK_OK || st == SBIK_ERR_CONFIG) {
        sbik_abi_mark_refused(handle, &abi);
        return SBIK_ERR_CONFIG;
    }
    if (st != SBIK_OK) {
        return st;
    }
    n = sbik_solver_impl_of(solver)->n;
    st = period_of(dt, &period_ns);
    if (st == SBIK_OK) {
        st = check_values(n, q0);
    }
    if (st != SBIK_OK) {
        return st;
    }
    /* the binding; the counters, the command and the report zero */
    *ctl = (sbik_controller_impl){.head = {SBIK_ABI_STATE_READY, 0},
                                  .solver = solver,
                                  .n = n,
                                  .dt = dt,
                                  .period_ns = period_ns,
                                  .update = update,
                                  .actuate = actuate,
                                  .user = user,
                                  .last_status = SBIK_OK};
    memset(&ctl->report, 0, sizeof ctl->report); /* every byte: it is copied out whole */
    memcpy(ctl->q_des, q0, (size_t)n * sizeof *q0);
    return SBIK_OK;
}


/* The solver as the controller bound it: usable (its refusal otherwise)
 * and of the controller's n joints (SBIK_ERR_STATE otherwise: it was
 * re-initialised, and its velocities are another configuration's). */
static sbik_status solver_fits(const sbik_controller_impl *ctl)
{
    const sbik_solver_impl *s = sbik_solver_impl_of_const(ctl->solver);
    sbik_status st = sbik_solver_read(s);
    if (st != SBIK_OK) {
        return st;
    }
    return s->n == ctl->n ? SBIK_OK : SBIK_ERR_STATE;
}

/* The stop's command of one period into ctl->qdot: the solver's ramp from
 * its committed command (sbik_solver_brake: zero at once without
 * acceleration limits), or zeros on the controller's n joints whenever
 * that ramp cannot be had. Returns 1 while some joint still moves. */
static int brake_period(sbik_controller_impl *ctl)
{
    int i, moving = 0;
    if (solver_fits(ctl) != SBIK_OK ||
        SBIK_FAILED(sbik_solver_brake(ctl->solver, ctl->dt, ctl->qdot))) {
        for (i = 0; i < ctl->n; ++i) {
            ctl->qdot[i] = SBIK_R(0.0);
        }
    }
    for (i = 0; i < ctl->n; ++i) {
        moving |= ctl->qdot[i] != SBIK_R(0.0);
    }
    return moving;
}

/* q_des following the stop's command, then actuate it. */
static void actuate_stop(sbik_controller_impl *ctl, int moving)
{
    if (moving) {
        sbik_integrate(ctl->n, ctl->dt, ctl->qdot, ctl->q_des);
    }
    ctl->actuate(ctl->user, ctl->n, ctl->q_des, ctl->qdot);
}

/* The cut rule of SBIK_RAMP_MAX_PERIODS (sbik_rate.h): zeros, which become
 * the solver's previous command (at rest, no previous acceleration), so
 * that the next good step starts from what was actuated. */
static void cut_to_zero(sbik_controller_impl *ctl)
{
    sbik_solver_state state;
    int i;
    for (i = 0; i < ctl->n; ++i) {
        ctl->qdot[i] = SBIK_R(0.0);
    }
    if (solver_fits(ctl) == SBIK_OK && sbik_solver_get_state(ctl->solver, &state) == SBIK_OK) {
        for (i = 0; i < ctl->n; ++i) {
            state.qdot[i] = SBIK_R(0.0);
            state.qdot_before[i] = SBIK_R(0.0);
        }
        (void)sbik_solver_set_state(ctl->solver, &state);
    }
    ctl->stops_cut += 1;
}

sbik_status sbik_controller_safe_stop(sbik_controller *handle)
{
    sbik_controller_impl *ctl = sbik_controller_impl_of(handle);
    sbik_status st = sbik_entry_begin(ctl ? &ctl->head : NULL, 1);
    if (st == SBIK_OK) {
        actuate_stop(ctl, brake_period(ctl));
        sbik_entry_end(&ctl->head);
    }
    return st;
}

sbik_status sbik_controller_resync(sbik_controller *handle, const sbik_real *q,
                                   const sbik_real *qdot)
{
    sbik_controller_impl *ctl = sbik_controller_impl_of(handle);
    sbik_solver_state state;
    sbik_status st = sbik_controller_enter(ctl);
    int i;

    if (st != SBIK_OK) {
        return st;
    }
    st = q != NULL ? check_values(ctl->n, q) : SBIK_OK;
    if (st == SBIK_OK && qdot != NULL) {
        st = check_values(ctl->n, qdot);
    }
    if (st == SBIK_OK) {
        st = solver_fits(ctl);
    }
    if (st == SBIK_OK) {
        st = sbik_solver_get_state(ctl->solver, &state);
    }
    if (SBIK_FAILED(st)) {
        return st;
    }
    /* The choice is kept: only the motion is measured. */
    for (i = 0; i < ctl->n && qdot != NULL; ++i) {
        state.qdot[i] = qdot[i];
        state.qdot_before[i] = qdot[i];
    }
    st = sbik_solver_set_state(ctl->solver, &state);
    if (SBIK_FAILED(st)) {
        return st;
    }
    for (i = 0; i < ctl->n; ++i) {
        if (q != NULL) {
            ctl->q_des[i] = q[i];
        }
        if (qdot != NULL) {
            ctl->qdot[i] = qdot[i];
        }
    }
    return SBIK_OK;
}

/* One cycle of an admitted controller (busy set). */
static sbik_status admitted_cycle(sbik_controller_impl *ctl, const sbik_rate_tick *tick)
{
    /* A solver refused, or re-initialised with another n since the last
     * cycle, is not stepped: its qdot would not be this controller's. */
    sbik_status st = solver_fits(ctl);
    if (st == SBIK_OK) {
        st = ctl->update(ctl->user, ctl->solver, ctl->q_des, tick);
        if (!sbik_entry_still(&ctl->head)) {
            return SBIK_ERR_STATE; /* re-initialised by its update */
        }
    }
    if (!SBIK_FAILED(st)) {
        /* The step's status replaces a warning of the update: it is the
         * one that says whether qdot is usable. */
        st = sbik_solver_step(ctl->solver, ctl->dt, ctl->qdot, &ctl->report);
    }
    ctl->last_status = st;
    if (SBIK_FAILED(st)) {
        ctl->failures += 1;
        actuate_stop(ctl, brake_period(ctl));
        return st;
    }
    sbik_integrate(ctl->n, ctl->dt, ctl->qdot, ctl->q_des);
    ctl->actuate(ctl->user, ctl->n, ctl->q_des, ctl->qdot);
    return st;
}

sbik_status sbik_controller_cycle(sbik_controller *handle, const sbik_rate_tick *tick)
{
    sbik_controller_impl *ctl = sbik_controller_impl_of(handle);
    sbik_status st = sbik_entry_begin(ctl ? &ctl->head : NULL, tick != NULL);
    if (st == SBIK_OK) {
        st = admitted_cycle(ctl, tick);
        sbik_entry_end(&ctl->head);
    }
    return st;
}

static int controller_cycle_fn(void *user, const sbik_rate_tick *tick)
{
    sbik_controller_impl *ctl = (sbik_controller_impl *)user;
    /* A failed cycle has already actuated a safe stop; the loop goes on so
     * the next good cycle resumes control, unless a callback re-initialised
     * the controller: that ends the run. */
    (void)admitted_cycle(ctl, tick);
    return !sbik_entry_still(&ctl->head);
}

/* The watchdog's stop: the ramp to rest on a grid of the controller's
 * period from now, at most SBIK_RAMP_MAX_PERIODS periods, the last of
 * which commands zero if the ramp has not got there (sbik_rate.h). The
 * grid fits 64 bits for any clock below 2^63 ns (the period is at most
 * SBIK_RATE_MAX_PERIOD_NS); nearer 2^64 its deadlines saturate, never wrap. */
static void controller_stop_fn(void *user)
{
    sbik_controller_impl *ctl = (sbik_controller_impl *)user;
    uint64_t origin = sbik_port_now_ns();
    uint32_t k;
    if (!sbik_entry_still(&ctl->head)) {
        return;
    }
    ctl->safe_stops += 1;
    for (k = 1;; ++k) {
        int moving = brake_period(ctl);
        if (moving && k == SBIK_RAMP_MAX_PERIODS) {
            cut_to_zero(ctl);
            moving = 0;
        }
        actuate_stop(ctl, moving);
        if (!moving || !sbik_entry_still(&ctl->head)) {
            return;
        }
        {
            const uint64_t offset = k * ctl->period_ns;
            sbik_port_wait_until_ns(offset <= UINT64_MAX - origin ? origin + offset : UINT64_MAX);
        }
    }
}

sbik_status sbik_controller_run(sbik_controller *handle, sbik_rate *rate, uint64_t cycles)
{
    sbik_controller_impl *ctl = sbik_controller_impl_of(handle);
    int cut_before;
    sbik_status st = sbik_entry_begin(ctl ? &ctl->head : NULL, 1);
    if (st != SBIK_OK) {
        return st;
    }
    cut_before = ctl->stops_cut;
    st = sbik_rate_run(rate, cycles, controller_cycle_fn, controller_stop_fn, ctl);
    if (!sbik_entry_still(&ctl->head)) {
        return SBIK_ERR_STATE; /* re-initialised from inside: the run ended there */
    }
    ctl->head.busy = 0;
    return st == SBIK_OK && ctl->stops_cut != cut_before ? SBIK_WARN_STOP_CUT : st;
}

sbik_status sbik_controller_get_info_abi(const sbik_controller *handle, sbik_controller_info *info,
                                         sbik_abi abi)
{
    const sbik_controller_impl *ctl = sbik_controller_impl_of_const(handle);
    sbik_status st = sbik_controller_read(ctl);
    if (st != SBIK_OK) {
        return st;
    }
    if (info == NULL) {
        return SBIK_ERR_NULL;
    }
    if (sbik_abi_check(&abi, sizeof(sbik_controller_info)) != SBIK_OK) {
        return SBIK_ERR_CONFIG;
    }
    memset(info, 0, sizeof *info); /* every byte, padding included */
    info->n = ctl->n;
    info->dt = ctl->dt;
    memcpy(info->q_des, ctl->q_des, sizeof info->q_des);
    memcpy(info->qdot, ctl->qdot, sizeof info->qdot);
    memcpy(&info->report, &ctl->report, sizeof info->report);
    info->last_status = ctl->last_status;
    info->failures = ctl->failures;
    info->safe_stops = ctl->safe_stops;
    info->stops_cut = ctl->stops_cut;
    return SBIK_OK;
}
