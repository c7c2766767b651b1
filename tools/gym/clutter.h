/*
 * clutter.h - the clutter scenario (issue 21, docs/clutter.md): the Franka
 * Panda of panda.h reaching into a shelf compartment past a moving sphere,
 * with two self-collision pairs, the table, the compartment's floor and
 * ceiling boards, and a tool cone about the shelf's depth that tightens
 * from 30 deg to 10 deg mid-run (sbik_solver_set_task) while the
 * orientation task is switched off and back on (sbik_solver_enable_task).
 * 1 kHz for CLUTTER_STEPS periods.
 *
 * A reusable module like panda.c: no stdio, no malloc, no globals. One run:
 *
 *     clutter_world w; sbik_chain c; sbik_solver s; sbik_real q[7], qd[7];
 *     clutter_setup(&w, &c, &s, GYM_MODE_SAFE);
 *     clutter_initial_q(&w, q);
 *     for (k = 0; k <= CLUTTER_STEPS; k++) {
 *         clutter_period(&w, &c, &s, q, k, qd, &report);
 *         ... log row k (clutter_observe for the flange, clearances, ...) ...
 *         sbik_integrate(CLUTTER_DOF, CLUTTER_DT, qd, q);
 *     }
 *
 * or, for a benchmark or another method measured on the same problems,
 * clutter_scene_start and clutter_scene_next (period by period, q kept in
 * the scene).
 *
 * Task indices (the bits of sbik_report's masks), in priority order:
 * 0..6 the joint limits, 7 table, 8 shelf board, 9 the compartment's left
 * wall, 10 forearm-hand (self-collision), 11 forearm-sphere, 12
 * hand-sphere, 13 tool cone, 14 flange position, 15 flange orientation:
 * sixteen tasks (SBIK_MAX_TASKS).
 */
#ifndef SBIK_GYM_CLUTTER_H
#define SBIK_GYM_CLUTTER_H

#include "panda.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CLUTTER_DOF PANDA_DOF
#define CLUTTER_DT PANDA_DT
#define CLUTTER_STEPS 6000 /* rows 0..CLUTTER_STEPS: 6 s */
#define CLUTTER_WAYPOINTS 6

#define CLUTTER_TASK_JOINT1 0
#define CLUTTER_TASK_TABLE 7    /* hand's lowest point above the table top */
#define CLUTTER_TASK_BOARD 8    /* hand's highest point below the shelf board */
#define CLUTTER_TASK_WALL 9     /* hand's leftmost point right of the left wall */
#define CLUTTER_TASK_SELF 10    /* forearm-hand (self-collision) */
#define CLUTTER_TASK_FOREARM 11 /* forearm capsule - sphere */
#define CLUTTER_TASK_HAND 12    /* hand capsule - sphere */
#define CLUTTER_TASK_CONE 13    /* flange z to the shelf's depth (+x) */
#define CLUTTER_TASK_POSITION 14
#define CLUTTER_TASK_ORIENTATION 15
#define CLUTTER_TASKS 16
#define CLUTTER_SET_TASKS 14
#define CLUTTER_SET_MASK 0x3FFFu /* the fourteen set-based tasks */
#define CLUTTER_PLANES 3         /* table, board, wall: tasks CLUTTER_TASK_TABLE.. */

/* The run-time switches, in periods (docs/clutter.md's schedule). */
#define CLUTTER_K_ORIENT_OFF 1000       /* orientation disabled from this period's step */
#define CLUTTER_K_ORIENT_ON 2200        /* and enabled again */
#define CLUTTER_K_TIGHTEN 2500          /* the cone's 30 -> 10 deg spec from here */
#define CLUTTER_CONE_SETTLE SBIK_R(0.5) /* documented time to meet the tight cone, s */

typedef struct {
    gym_mode mode;
    panda_world arm;            /* the Panda's chain, limits and rates (panda_describe) */
    sbik_capsule forearm, hand; /* capsules.h's Panda capsules */
    sbik_capsule self[2];       /* the self-collision pair: forearm, hand */
    /* the sphere: centre(t) = from + s(t) (to - from), s a cosine blend
     * from 0 to 1 over [t0, t1] and back over [t2, t3] */
    sbik_real sphere_radius;
    sbik_real sphere_from[3], sphere_to[3];
    sbik_real sphere_t[4];
    sbik_real clear_min, clear_act; /* sphere clearances: bound, threshold (m) */
    sbik_real self_min, self_act;   /* self clearances (m) */
    /* the planes n . p >= h bounding the hand: table top z = 0.43, the
     * board's underside z = 0.63, the left wall y = 0.17 */
    sbik_real plane_n[CLUTTER_PLANES][3], plane_h[CLUTTER_PLANES];
    sbik_real gap_min, gap_act;           /* the hand's gaps to them: bound, threshold (m) */
    sbik_real cone_dir[3];                /* the shelf's depth, world +x */
    sbik_real tool_axis[3];               /* flange z */
    sbik_real cone_max, cone_act;         /* before CLUTTER_K_TIGHTEN (rad) */
    sbik_real cone_tight, cone_tight_act; /* from it on (rad) */
    sbik_real qmargin;                    /* joint bearing areas (rad) */
    sbik_real q0[CLUTTER_DOF];
    sbik_real R0[9]; /* flange orientation at q0 */
    sbik_real wp_t[CLUTTER_WAYPOINTS];
    sbik_real wp_p[CLUTTER_WAYPOINTS][3];
    sbik_real wp_yaw[CLUTTER_WAYPOINTS], wp_pitch[CLUTTER_WAYPOINTS]; /* rad */
    sbik_real wp_roll[CLUTTER_WAYPOINTS];                             /* rad */
} clutter_world;

/* The desired flange motion: R_des = Rz(yaw) Ry(pitch) R0 Rz(roll) (yaw
 * and pitch about world axes, roll about the flange's own z). */
typedef struct {
    sbik_real p[3], v[3];
    sbik_real yaw, yaw_rate, pitch, pitch_rate, roll, roll_rate;
} clutter_target;

/* What an observer logs at (q, t). */
typedef struct {
    sbik_real p[3]; /* flange position */
    clutter_target des;
    sbik_real sphere[3], sphere_v[3]; /* the sphere's centre and velocity */
    sbik_real clearance[2];           /* forearm, hand to the sphere (m) */
    sbik_real dist;                   /* their minimum */
    sbik_real self;                   /* forearm-hand clearance (m) */
    sbik_real gap[CLUTTER_PLANES];    /* the hand's gaps to the table, board, wall (m) */
    sbik_real cone;                   /* rad */
    sbik_real rot_err;                /* |orientation error| (rad) */
} clutter_state;

/* Fill w, set c up and configure s (GYM_MODE_SAFE or GYM_MODE_SMOOTH;
 * SBIK_ERR_PARAM for any other mode). Returns the first failing status. */
sbik_status clutter_setup(clutter_world *w, sbik_chain *c, sbik_solver *s, gym_mode mode);

void clutter_initial_q(const clutter_world *w, sbik_real q[CLUTTER_DOF]);
sbik_real clutter_time(long k);

/* The desired flange motion and the sphere at t. */
void clutter_path(const clutter_world *w, sbik_real t, clutter_target *des);
void clutter_desired_rotation(const clutter_world *w, const clutter_target *des, sbik_real R[9],
                              sbik_real omega[3]);
void clutter_sphere(const clutter_world *w, sbik_real t, sbik_sphere *sphere,
                    sbik_real velocity[3]);

/* The cone's bounds in force at period k. */
void clutter_cone_bounds(const clutter_world *w, long k, sbik_real *max, sbik_real *amax);
/* Whether the orientation task takes part in period k's step. */
int clutter_orientation_on(long k);

/* Update c at q and fill st. */
sbik_status clutter_observe(const clutter_world *w, sbik_chain *c, const sbik_real q[CLUTTER_DOF],
                            sbik_real t, clutter_state *st);

/* Period k up to its step: the schedule's switch for k (set_task,
 * enable_task) when k is one, then every enabled task fed at q and t_k.
 * Periods must come in order from 0 (a switch acts once, at its period).
 * For a loop that steps itself (sbik_controller's update callback). */
sbik_status clutter_prepare(const clutter_world *w, sbik_chain *c, sbik_solver *s,
                            const sbik_real q[CLUTTER_DOF], long k);

/* clutter_prepare, then one step of CLUTTER_DT (qdot zero on a failed
 * switch or feed). */
sbik_status clutter_period(const clutter_world *w, sbik_chain *c, sbik_solver *s,
                           const sbik_real q[CLUTTER_DOF], long k, sbik_real qdot[CLUTTER_DOF],
                           sbik_report *report);

/* sigma of set-based task `task` in st / q, and its bounds at period k. */
sbik_real clutter_sigma(const clutter_state *st, const sbik_real q[CLUTTER_DOF], int task);
void clutter_task_bounds(const clutter_world *w, long k, int task, sbik_real *min, sbik_real *max,
                         sbik_real *amin, sbik_real *amax);

/* "joint 1", ..., "table", "board", "wall", "self", "forearm", "hand",
 * "cone", "position", "orientation"; "?" otherwise. */
const char *clutter_task_name(int task);

/* The scenario period by period, for sbik-bench and for other methods
 * measured on its problems (issue 20): start sets the solver up in mode
 * (the caller may then change its method), next runs period sc->k at
 * sc->q (clutter_period), integrates q and advances k. next returns
 * SBIK_ERR_STATE after the last period (CLUTTER_STEPS). */
typedef struct {
    clutter_world world;
    sbik_chain chain;
    sbik_real q[CLUTTER_DOF];
    long k;
} clutter_scene;

sbik_status clutter_scene_start(clutter_scene *sc, sbik_solver *s, gym_mode mode);
/* The scene set up in mode as a run has it at period k with the arm at q
 * (a state recorded from a run): the schedule's switches of the periods
 * before k applied to s, sc->q = q, sc->k = k; next runs period k. For a
 * measurement of one period without the run before it (the target's
 * cycles mode). SBIK_ERR_PARAM for k outside 0..CLUTTER_STEPS. */
sbik_status clutter_scene_at(clutter_scene *sc, sbik_solver *s, gym_mode mode, long k,
                             const sbik_real q[CLUTTER_DOF]);
sbik_status clutter_scene_next(clutter_scene *sc, sbik_solver *s, sbik_real qdot[CLUTTER_DOF],
                               sbik_report *report);

#ifdef __cplusplus
}
#endif

#endif /* SBIK_GYM_CLUTTER_H */
