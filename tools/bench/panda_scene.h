/*
 * panda_scene.h - the Panda periods sbik-bench and the Cortex-M4F image
 * time (issue 9): a whole period is the chain update, every task's feed
 * and the step (panda_step). No stdio, no malloc.
 *
 *   panda-typical  every period of the safe run (tools/gym/panda.c); the
 *                  median is the figure
 *   panda-worst    one fixed period with all eleven set-based tasks active,
 *                  by synthetic values no pose of the run reaches together:
 *                  every joint 0.07 rad inside its bearing area, the sphere
 *                  moved to 0.06-0.075 m of both capsules, the table's normal
 *                  tilted so that the hand is 0.035 m above it, the cone's
 *                  direction 28.5 deg from the flange axis. K = 8 of the
 *                  eleven are enumerated (256 candidates), three forced in.
 */
#ifndef SBIK_BENCH_PANDA_SCENE_H
#define SBIK_BENCH_PANDA_SCENE_H

#include "../gym/panda.h"

typedef struct {
    panda_world world;
    sbik_chain chain;
    sbik_real q[PANDA_DOF];
    sbik_real t;
} panda_scene;

/* The run's setup (safe mode) at its start. */
sbik_status panda_scene_typical(panda_scene *sc, sbik_solver *s);

/* The synthetic all-active period. */
sbik_status panda_scene_worst(panda_scene *sc, sbik_solver *s);

/* One whole period at (sc->q, sc->t). */
sbik_status panda_scene_period(panda_scene *sc, sbik_solver *s, sbik_real qdot[PANDA_DOF],
                               sbik_report *report);

#endif /* SBIK_BENCH_PANDA_SCENE_H */
