/*
 * controller.c - one cycle of closed-loop inverse kinematics (paper eq. 4):
 * update tasks -> solver step -> q_des += dt * qdot -> actuate, and its
 * binding to the fixed-rate runner.
 */
#include <stddef.h>
#include "sbik/sbik_rate.h"
#include "../port/sbik_port.h"

/* Most periods the watchdog's ramp waits through (at 1 ms: 100 s). */
#define SBIK_RAMP_MAX_PERIODS 100000u

sbik_status sbik_controller_init_abi(sbik_controller *ctl, sbik_solver *solver, const sbik_real *q0,
                                     sbik_real dt, sbik_controller_update_fn update,
                                     sbik_controller_actuate_fn actuate, void *user, sbik_abi abi)
{
    int i;
    int n;

    if (ctl == NULL || solver == NULL || q0 == NULL || update == NULL || actuate == NULL) {
        return SBIK_ERR_NULL;
    }
    if (sbik_abi_check(&abi, sizeof(sbik_controller)) != SBIK_OK ||
        sbik_solver_status(solver) == SBIK_ERR_CONFIG) {
        sbik_abi_mark_refused(ctl, &abi);
        return SBIK_ERR_CONFIG;
    }
    n = sbik_solver_joints(solver);
    if (n < 1 || n > SBIK_MAX_JOINTS) {
        return SBIK_ERR_STATE;
    }
    if (!(dt > 0) || !sbik_all_finite(1, &dt)) {
        return SBIK_ERR_DT;
    }
    if (!sbik_all_finite(n, q0)) {
        return SBIK_ERR_NONFINITE;
    }
    ctl->abi_state = SBIK_ABI_STATE_READY;
    ctl->solver = solver;
    ctl->n = n;
    ctl->dt = dt;
    ctl->update = update;
    ctl->actuate = actuate;
    ctl->user = user;
    for (i = 0; i < SBIK_MAX_JOINTS; ++i) {
        ctl->q_des[i] = i < n ? q0[i] : SBIK_R(0.0);
        ctl->qdot[i] = SBIK_R(0.0);
    }
    ctl->last_status = SBIK_OK;
    ctl->failures = 0;
    ctl->safe_stops = 0;
    {
        sbik_report zero = {0};
        ctl->report = zero;
    }
    return SBIK_OK;
}

/* One period of the stop: the solver's ramp from its committed command
 * (sbik_solver_brake: zero at once without acceleration limits), q_des
 * following it. Returns 1 while some joint still moves. */
static int stop_period(sbik_controller *ctl)
{
    int i, moving = 0;
    (void)sbik_solver_brake(ctl->solver, ctl->dt, ctl->qdot); /* zero on any refusal */
    for (i = 0; i < ctl->n; ++i) {
        moving |= ctl->qdot[i] != SBIK_R(0.0);
    }
    if (moving) {
        sbik_integrate(ctl->n, ctl->dt, ctl->qdot, ctl->q_des);
    }
    ctl->actuate(ctl->user, ctl->n, ctl->q_des, ctl->qdot);
    return moving;
}

void sbik_controller_safe_stop(sbik_controller *ctl)
{
    if (ctl == NULL || ctl->abi_state != SBIK_ABI_STATE_READY || ctl->actuate == NULL) {
        return;
    }
    (void)stop_period(ctl);
}

sbik_status sbik_controller_resync(sbik_controller *ctl, const sbik_real *q, const sbik_real *qdot)
{
    sbik_motion_state state;
    sbik_status st;
    int i;

    if (ctl == NULL) {
        return SBIK_ERR_NULL;
    }
    if (sbik_abi_state_status(ctl->abi_state) != SBIK_OK) {
        return sbik_abi_state_status(ctl->abi_state);
    }
    if ((q != NULL && !sbik_all_finite(ctl->n, q)) ||
        (qdot != NULL && !sbik_all_finite(ctl->n, qdot))) {
        return SBIK_ERR_NONFINITE;
    }
    st = sbik_solver_get_motion_state(ctl->solver, &state);
    if (SBIK_FAILED(st)) {
        return st;
    }
    /* The choice is kept: only the motion is measured. */
    for (i = 0; i < ctl->n && qdot != NULL; ++i) {
        state.qdot[i] = qdot[i];
        state.qdot_before[i] = qdot[i];
    }
    st = sbik_solver_set_motion_state(ctl->solver, &state);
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

sbik_status sbik_controller_cycle(sbik_controller *ctl, const sbik_rate_tick *tick)
{
    sbik_status st;

    if (ctl == NULL || tick == NULL) {
        return SBIK_ERR_NULL;
    }
    if (sbik_abi_state_status(ctl->abi_state) != SBIK_OK) {
        return sbik_abi_state_status(ctl->abi_state);
    }
    if (ctl->solver == NULL) {
        return SBIK_ERR_STATE;
    }
    st = ctl->update(ctl->user, ctl->solver, ctl->q_des, tick);
    if (!SBIK_FAILED(st)) {
        /* The step's status replaces a warning of the update: it is the
         * one that says whether qdot is usable. */
        st = sbik_solver_step(ctl->solver, ctl->dt, ctl->qdot, &ctl->report);
    }
    ctl->last_status = st;
    if (SBIK_FAILED(st)) {
        ctl->failures += 1;
        sbik_controller_safe_stop(ctl);
        return st;
    }
    sbik_integrate(ctl->n, ctl->dt, ctl->qdot, ctl->q_des);
    ctl->actuate(ctl->user, ctl->n, ctl->q_des, ctl->qdot);
    return st;
}

static int controller_cycle_fn(void *user, const sbik_rate_tick *tick)
{
    /* A failed cycle has already actuated qdot = 0; the loop goes on so the
     * next good cycle resumes control. */
    (void)sbik_controller_cycle((sbik_controller *)user, tick);
    return 0;
}

/* The watchdog's stop: the ramp to rest on a grid of the controller's
 * period from now, bounded by SBIK_RAMP_MAX_PERIODS (a ramp within finite
 * limits ends long before). */
static void controller_stop_fn(void *user)
{
    sbik_controller *ctl = (sbik_controller *)user;
    uint64_t period_ns = (uint64_t)(ctl->dt * SBIK_R(1e9) + SBIK_R(0.5));
    uint64_t origin = sbik_port_now_ns();
    uint32_t k;
    ctl->safe_stops += 1;
    if (ctl->abi_state != SBIK_ABI_STATE_READY || ctl->actuate == NULL) {
        return;
    }
    for (k = 1; stop_period(ctl) && k < SBIK_RAMP_MAX_PERIODS; ++k) {
        sbik_port_wait_until_ns(origin + k * period_ns);
    }
}

sbik_status sbik_controller_run(sbik_controller *ctl, sbik_rate *rate, uint64_t cycles)
{
    if (ctl == NULL) {
        return SBIK_ERR_NULL;
    }
    if (sbik_abi_state_status(ctl->abi_state) != SBIK_OK) {
        return sbik_abi_state_status(ctl->abi_state);
    }
    return sbik_rate_run(rate, cycles, controller_cycle_fn, controller_stop_fn, ctl);
}
