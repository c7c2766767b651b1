/*
 * safety.c - SPEC §6 step safety: one scale alpha in [0, 1] for the chosen
 * velocity, so that the discrete step respects the joint speed limits and
 * does not carry any set-based task across a bound (to first order), which
 * the continuous-time method alone cannot promise at a finite dt.
 */
#include "solver_internal.h"
#include "real_math.h"

sbik_real sbik_safety_scale(const sbik_solver *s, const sbik_real *qdot, sbik_real dt)
{
    sbik_real alpha = 1;
    int n = s->n;
    if (s->has_speed_limits) {
        for (int i = 0; i < n; i++) {
            sbik_real speed = sbik_fabs(qdot[i]);
            if (speed > s->qdmax[i]) {
                sbik_real a = s->qdmax[i] / speed;
                if (a < alpha) alpha = a;
            }
        }
    }
    for (int t = 0; t < s->ntasks; t++) {
        const sbik_task_record *task = &s->task[t];
        if (task->kind != SBIK_KIND_SET) continue;
        sbik_real sigma = task->sigma;
        /* A task already outside its set is left to its push-back. */
        if (!(sigma >= task->set.min && sigma <= task->set.max)) continue;
        sbik_real change = dt * sbik_dot(n, task->J, qdot);
        sbik_real room = 0;
        if (change > 0 && isfinite(task->set.max)) {
            room = task->set.max - sigma;
        } else if (change < 0 && isfinite(task->set.min)) {
            room = task->set.min - sigma;
        } else {
            continue;
        }
        sbik_real a = room / change;
        if (a < alpha) alpha = a;
    }
    return alpha > 0 ? alpha : 0;
}
