/*
 * controller_internal.h - the private layout of the controller
 * (controller.c) and its one precondition (entry_internal.h).
 */
#ifndef SBIK_CONTROLLER_INTERNAL_H
#define SBIK_CONTROLLER_INTERNAL_H

#include "sbik/sbik_rate.h"
#include "entry_internal.h"

/* The controller behind sbik_controller's storage. */
typedef struct {
    sbik_entry_head head; /* busy while a call of the controller runs */
    sbik_solver *solver;
    int n;
    sbik_real dt;       /* step length, seconds */
    uint64_t period_ns; /* dt in nanoseconds, rounded (the watchdog ramp's period) */
    sbik_controller_update_fn update;
    sbik_controller_actuate_fn actuate;
    void *user;
    sbik_real q_des[SBIK_MAX_JOINTS]; /* integrated joint reference */
    sbik_real qdot[SBIK_MAX_JOINTS];  /* last commanded velocity */
    sbik_report report;               /* of the last step */
    sbik_status last_status;          /* of the last update or step */
    uint64_t failures;                /* cycles that actuated a safe stop */
    int safe_stops;                   /* watchdog stops */
    int stops_cut;                    /* of them, ramps cut at SBIK_RAMP_MAX_PERIODS */
} sbik_controller_impl;

static inline sbik_controller_impl *sbik_controller_impl_of(sbik_controller *ctl)
{
    return (sbik_controller_impl *)(void *)ctl;
}
static inline const sbik_controller_impl *sbik_controller_impl_of_const(const sbik_controller *ctl)
{
    return (const sbik_controller_impl *)(const void *)ctl;
}

/* The read and the enter check (the readers work from the controller's
 * own callbacks). */
static inline sbik_status sbik_controller_read(const sbik_controller_impl *c)
{
    return sbik_entry_check(c ? &c->head : NULL, 0);
}
static inline sbik_status sbik_controller_enter(const sbik_controller_impl *c)
{
    return sbik_entry_check(c ? &c->head : NULL, 1);
}

#endif /* SBIK_CONTROLLER_INTERNAL_H */
