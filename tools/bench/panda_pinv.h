/*
 * panda_pinv.h - the 6x7 pseudoinverse along the Panda scenario's path
 * (issue 12's warm-start bench, sbik-bench --panda-pinv and the Cortex-M4F
 * image): the scenario's safe run (panda_scene_typical) moves the arm, and
 * at every period a second solver with one 6-row pose task of the flange
 * (the Panda's geometric Jacobian, the scenario's desired position and
 * orientation and their rates as feed-forward) steps at the run's q. No
 * stdio, no malloc. One period:
 *
 *     panda_scene_period(&scene, &scene_solver, qd, NULL);   the run's step at q_k
 *     panda_pinv_feed(&scene.world, &scene.chain, scene.t, &pinv_solver);
 *     panda_pinv_step(&pinv_solver, qdot, NULL);             the measured step
 *     sbik_integrate(PANDA_DOF, PANDA_DT, qd, scene.q);
 */
#ifndef SBIK_BENCH_PANDA_PINV_H
#define SBIK_BENCH_PANDA_PINV_H

#include "panda_scene.h"

/* s: 7 joints, the one 6-row pose task (gain 2, as the scenario's
 * posture), safety off, the warm start of its pseudoinverse on or off. */
sbik_status panda_pinv_setup(sbik_solver *s, int warm);

/* Feed s's pose task from the chain's last update and the scenario's
 * desired flange motion at t. */
sbik_status panda_pinv_feed(const panda_world *w, const sbik_chain *c, sbik_real t, sbik_solver *s);

/* sbik_solver_step of PANDA_DT (report may be NULL): a function of its own,
 * called from other files, so that callgrind counts it alone
 * (--toggle-collect=panda_pinv_step) while the run's own steps go on. */
sbik_status panda_pinv_step(sbik_solver *s, sbik_real qdot[PANDA_DOF], sbik_report *report);

#endif /* SBIK_BENCH_PANDA_PINV_H */
