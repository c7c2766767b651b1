/*
 * gym.h - the paper's 4-DOF planar case study (docs/gym.md) as a reusable
 * module: arm kinematics, the seven tasks, the obstacle, the desired path and
 * the solver configuration of each mode, plus a second scenario ("block",
 * tools/gym/README.md).
 *
 * No stdio, no malloc, no globals: gym.c links into host tools (sbik-gym,
 * sbik-bench, sbik-rt) and could run on the Cortex-M target as well.
 *
 * One run, as docs/gym.md defines it:
 *
 *     gym_world w; sbik_solver s; sbik_real q[GYM_DOF], qd[GYM_DOF];
 *     gym_setup(&w, &s, GYM_SCENARIO_PAPER, GYM_MODE_SAFE);
 *     gym_initial_q(&w, q);
 *     for (k = 0; k <= GYM_STEPS; k++) {
 *         sbik_real t = gym_time(k);
 *         gym_step(&w, &s, q, t, qd, &report);   // feed every task, one step
 *         ... log row k: (t, q, qd, report) ...
 *         sbik_integrate(GYM_DOF, GYM_DT, qd, q);
 *     }
 *
 * Task indices (and so the bits of sbik_report's masks) are fixed by the
 * order of docs/gym.md's table: 0..3 the joint limits, 4 the obstacle, 5 the
 * end-effector position, 6 its orientation. Units: metres, radians, seconds.
 */
#ifndef SBIK_GYM_H
#define SBIK_GYM_H

#include "sbik/sbik.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GYM_DOF 4                 /* joints */
#define GYM_TASKS 7               /* tasks, in priority order */
#define GYM_STEPS 15000           /* steps of a run: rows 0..GYM_STEPS */
#define GYM_DT SBIK_R(0.001)      /* control period, s */
#define GYM_LINK SBIK_R(0.5)      /* every link length, m */
#define GYM_MAX_WAYPOINTS 8

/* Task indices (bit t of a report mask is task t). */
#define GYM_TASK_JOINT1 0         /* joint i (0-based) is GYM_TASK_JOINT1 + i */
#define GYM_TASK_OBSTACLE 4
#define GYM_TASK_POSITION 5
#define GYM_TASK_ORIENTATION 6
#define GYM_JOINT_MASK 0x0Fu      /* the four joint-limit tasks */
#define GYM_ABOVE_POSITION_MASK 0x1Fu /* set-based tasks above the position task */

/* docs/gym.md's modes: reference §6 safety, joint speed limit, hysteresis. */
typedef enum {
    GYM_MODE_PAPER = 0,           /* safety off, no speed limit, h = 0: the paper exactly */
    GYM_MODE_SAFE = 1,            /* safety on, 4 rad/s, h = 0 (the default) */
    GYM_MODE_HYST = 2             /* safety on, 4 rad/s, h = 1 deg (joints, orientation), 0.01 m (obstacle) */
} gym_mode;

typedef enum {
    GYM_SCENARIO_PAPER = 0,       /* docs/gym.md's run */
    GYM_SCENARIO_BLOCK = 1        /* all joints in their bearing areas, path pulling outward (README.md) */
} gym_scenario;

/* A scenario: start, obstacle, limits, path. Filled by gym_setup; read-only
 * afterwards (every gym_* function takes it const). */
typedef struct {
    gym_scenario scenario;
    gym_mode mode;
    sbik_real q0[GYM_DOF];            /* start, rad */
    sbik_real qmin[GYM_DOF];          /* joint limits, rad */
    sbik_real qmax[GYM_DOF];
    sbik_real qmargin;                /* bearing area width of the joints, rad (5 deg) */
    sbik_real obstacle[2];            /* obstacle centre o, m */
    sbik_real dmin;                   /* obstacle distance bound, m (0.30) */
    sbik_real dact;                   /* its activation threshold, m (0.35) */
    sbik_real phimax;                 /* orientation bound +-, rad (45 deg) */
    sbik_real phiact;                 /* its threshold +-, rad (40 deg) */
    sbik_real qdmax;                  /* joint speed limit, rad/s (INFINITY in paper mode) */
    int waypoints;                    /* path: straight segments through these */
    sbik_real wp_t[GYM_MAX_WAYPOINTS];     /* times, s, increasing, first 0 */
    sbik_real wp_p[GYM_MAX_WAYPOINTS][2];  /* points, m */
} gym_world;

/* What an observer logs at (q, t): e.e. position, desired position and
 * velocity, obstacle distance, orientation. */
typedef struct {
    sbik_real p[2];
    sbik_real p_des[2];
    sbik_real pd_des[2];
    sbik_real dist;
    sbik_real phi;
} gym_state;

/* Fill w for scenario sc and configure s as docs/gym.md says: sbik_solver_init
 * (4 joints; eps 1e-2, lambda_max 5e-2, tol = vtol = 1e-9, 1e-5 in the float
 * build), the seven tasks in order with their gains, bounds and the mode's
 * hysteresis, safety and speed limits of the mode. Returns the first failing
 * solver status (then s must not be used) or SBIK_OK; SBIK_ERR_PARAM for an
 * unknown scenario or mode. */
sbik_status gym_setup(gym_world *w, sbik_solver *s, gym_scenario sc, gym_mode mode);

/* The start configuration of the scenario. */
void gym_initial_q(const gym_world *w, sbik_real q[GYM_DOF]);

/* t of row k: k * dt, computed as k / 1000 (correctly rounded). */
sbik_real gym_time(long k);

/* Desired e.e. position and velocity at time t (docs/gym.md's cosine-blended
 * segments; before 0 the first point, after the last waypoint the last one,
 * both at rest). */
void gym_path(const gym_world *w, sbik_real t, sbik_real p_des[2], sbik_real pd_des[2]);

/* Forward kinematics: e.e. position p (m) and orientation phi (rad); either
 * output may be NULL. */
void gym_forward(const sbik_real q[GYM_DOF], sbik_real p[2], sbik_real *phi);

/* Joint positions: pts[0] the base (origin), pts[i] the end of link i,
 * pts[GYM_DOF] the end effector. For drawing. */
void gym_joints(const sbik_real q[GYM_DOF], sbik_real pts[GYM_DOF + 1][2]);

/* Position Jacobian dp/dq, 2 x 4 row-major. */
void gym_jacobian(const sbik_real q[GYM_DOF], sbik_real J[2 * GYM_DOF]);

/* Obstacle distance d = ||p - o|| and its Jacobian row (p - o)^T / d * dp/dq
 * (zero when d = 0); Jrow may be NULL. */
sbik_real gym_obstacle_distance(const gym_world *w, const sbik_real q[GYM_DOF],
                                sbik_real Jrow[GYM_DOF]);

/* Everything an observer logs at (q, t). */
void gym_observe(const gym_world *w, const sbik_real q[GYM_DOF], sbik_real t, gym_state *st);

/* Evaluate the seven tasks at q for the desired point p_des and velocity
 * pd_des (pd_des may be NULL: zero) and feed them all to s. Returns the first
 * failing feed status or SBIK_OK. */
sbik_status gym_feed_target(const gym_world *w, sbik_solver *s, const sbik_real q[GYM_DOF],
                            const sbik_real p_des[2], const sbik_real pd_des[2]);

/* gym_path(t), then gym_feed_target. */
sbik_status gym_feed(const gym_world *w, sbik_solver *s, const sbik_real q[GYM_DOF],
                     sbik_real t);

/* gym_feed, then one sbik_solver_step of GYM_DT: qdot and report (may be
 * NULL) as sbik_solver_step writes them. Does not integrate. */
sbik_status gym_step(const gym_world *w, sbik_solver *s, const sbik_real q[GYM_DOF],
                     sbik_real t, sbik_real qdot[GYM_DOF], sbik_report *report);

/* Static names: "paper", "safe", "hyst"; "paper", "block". "?" if unknown. */
const char *gym_mode_name(gym_mode mode);
const char *gym_scenario_name(gym_scenario sc);

/* Static short task names ("joint 1", ..., "obstacle", "position",
 * "orientation"); "?" outside 0..GYM_TASKS-1. */
const char *gym_task_name(int task);

#ifdef __cplusplus
}
#endif

#endif /* SBIK_GYM_H */
