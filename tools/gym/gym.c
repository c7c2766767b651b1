/*
 * gym.c - the planar 4-DOF arm of docs/gym.md, its seven tasks, path and
 * solver configuration. No stdio, no malloc, no globals (see gym.h).
 */
#include <math.h>
#include <stddef.h>
#include "gym.h"

/* docs/gym.md enumerates all six set-based tasks (K >= 6). */
SBIK_STATIC_ASSERT(gym_k_covers_all_set_tasks, SBIK_MAX_ENUMERATED >= 6);
SBIK_STATIC_ASSERT(gym_fits_joints, SBIK_MAX_JOINTS >= GYM_DOF);
SBIK_STATIC_ASSERT(gym_fits_tasks, SBIK_MAX_TASKS >= GYM_TASKS);

#ifdef SBIK_USE_FLOAT
#define GYM_SIN sinf
#define GYM_COS cosf
#define GYM_SQRT sqrtf
#else
#define GYM_SIN sin
#define GYM_COS cos
#define GYM_SQRT sqrt
#endif

#define GYM_PI 3.14159265358979323846
/* Degrees (a double constant expression) to sbik_real radians, rounded once. */
#define GYM_DEG(x) ((sbik_real)((x) * (GYM_PI / 180.0)))

void gym_forward(const sbik_real q[GYM_DOF], sbik_real p[2], sbik_real *phi)
{
    sbik_real pts[GYM_DOF + 1][2];
    sbik_real theta = SBIK_R(0.0);
    int i;
    gym_joints(q, pts);
    for (i = 0; i < GYM_DOF; i++)
        theta += q[i];
    if (p) {
        p[0] = pts[GYM_DOF][0];
        p[1] = pts[GYM_DOF][1];
    }
    if (phi)
        *phi = theta;
}

void gym_joints(const sbik_real q[GYM_DOF], sbik_real pts[GYM_DOF + 1][2])
{
    sbik_real theta = SBIK_R(0.0);
    int i;
    pts[0][0] = SBIK_R(0.0);
    pts[0][1] = SBIK_R(0.0);
    for (i = 0; i < GYM_DOF; i++) {
        theta += q[i];
        pts[i + 1][0] = pts[i][0] + GYM_LINK * GYM_COS(theta);
        pts[i + 1][1] = pts[i][1] + GYM_LINK * GYM_SIN(theta);
    }
}

void gym_jacobian(const sbik_real q[GYM_DOF], sbik_real J[2 * GYM_DOF])
{
    sbik_real c[GYM_DOF], s[GYM_DOF];
    sbik_real theta = SBIK_R(0.0);
    sbik_real sx = SBIK_R(0.0), sy = SBIK_R(0.0);
    int i;
    for (i = 0; i < GYM_DOF; i++) {
        theta += q[i];
        c[i] = GYM_COS(theta);
        s[i] = GYM_SIN(theta);
    }
    /* dp/dq_j = sum_{i >= j} l (-sin theta_i, cos theta_i): a suffix sum. */
    for (i = GYM_DOF - 1; i >= 0; i--) {
        sx += GYM_LINK * s[i];
        sy += GYM_LINK * c[i];
        J[i] = -sx;
        J[GYM_DOF + i] = sy;
    }
}

sbik_real gym_obstacle_distance(const gym_world *w, const sbik_real q[GYM_DOF],
                                sbik_real Jrow[GYM_DOF])
{
    sbik_real p[2], J[2 * GYM_DOF];
    sbik_real dx, dy, d;
    int j;
    gym_forward(q, p, NULL);
    dx = p[0] - w->obstacle[0];
    dy = p[1] - w->obstacle[1];
    d = GYM_SQRT(dx * dx + dy * dy);
    if (Jrow) {
        gym_jacobian(q, J);
        for (j = 0; j < GYM_DOF; j++)
            Jrow[j] = d > SBIK_R(0.0) ? (dx * J[j] + dy * J[GYM_DOF + j]) / d : SBIK_R(0.0);
    }
    return d;
}

sbik_real gym_time(long k)
{
    return (sbik_real)k / SBIK_R(1000.0);
}

void gym_path(const gym_world *w, sbik_real t, sbik_real p_des[2], sbik_real pd_des[2])
{
    int last = w->waypoints - 1;
    int i, seg;
    sbik_real ta, tb, s, blend, rate;

    if (!(t > w->wp_t[0]) || last < 1 || !(t <= w->wp_t[last])) {
        /* At or before the start, or after the end: at rest on an end point
         * (NaN t lands here too and yields the last point at rest). */
        int at = (t <= w->wp_t[0] || last < 1) ? 0 : last;
        for (i = 0; i < 2; i++) {
            p_des[i] = w->wp_p[at][i];
            if (pd_des)
                pd_des[i] = SBIK_R(0.0);
        }
        return;
    }
    /* The first segment whose end t_b >= t. */
    for (seg = 0; seg < last - 1; seg++)
        if (w->wp_t[seg + 1] >= t)
            break;
    ta = w->wp_t[seg];
    tb = w->wp_t[seg + 1];
    s = (t - ta) / (tb - ta);
    blend = SBIK_R(0.5) - SBIK_R(0.5) * GYM_COS((sbik_real)GYM_PI * s);
    rate = (sbik_real)(GYM_PI / 2.0) * GYM_SIN((sbik_real)GYM_PI * s) / (tb - ta);
    for (i = 0; i < 2; i++) {
        sbik_real delta = w->wp_p[seg + 1][i] - w->wp_p[seg][i];
        p_des[i] = w->wp_p[seg][i] + blend * delta;
        if (pd_des)
            pd_des[i] = rate * delta;
    }
}

void gym_observe(const gym_world *w, const sbik_real q[GYM_DOF], sbik_real t, gym_state *st)
{
    gym_forward(q, st->p, &st->phi);
    gym_path(w, t, st->p_des, st->pd_des);
    st->dist = gym_obstacle_distance(w, q, NULL);
}

void gym_initial_q(const gym_world *w, sbik_real q[GYM_DOF])
{
    int i;
    for (i = 0; i < GYM_DOF; i++)
        q[i] = w->q0[i];
}

/* Waypoint i at time t (s), point (x, y). */
static void set_waypoint(gym_world *w, int i, sbik_real t, sbik_real x, sbik_real y)
{
    w->wp_t[i] = t;
    w->wp_p[i][0] = x;
    w->wp_p[i][1] = y;
}

/* docs/gym.md's run. */
static void world_paper(gym_world *w)
{
    sbik_real p0[2];
    w->q0[0] = GYM_DEG(10.0);
    w->q0[1] = GYM_DEG(97.0);
    w->q0[2] = GYM_DEG(-60.0);
    w->q0[3] = GYM_DEG(-40.0);
    gym_forward(w->q0, p0, NULL);
    w->waypoints = 4;
    set_waypoint(w, 0, SBIK_R(0.0), p0[0], p0[1]);
    set_waypoint(w, 1, SBIK_R(3.0), p0[0], p0[1] + SBIK_R(0.6));
    set_waypoint(w, 2, SBIK_R(8.0), SBIK_R(-1.5), SBIK_R(0.5));
    set_waypoint(w, 3, SBIK_R(15.0), p0[0], p0[1]);
}

/*
 * The block scenario (tools/gym/README.md): every joint starts 1 deg inside
 * its bearing area, at the upper side for joints 1, 2 and the lower side for
 * joints 3, 4. From there a move of the e.e. along u = (-1, -2)/sqrt(5) needs
 * every joint to go further toward its own limit (u . dp/dq_i has the sign
 * of the joint's side for each i), so the path first pulls along u, holds,
 * then comes back and goes the other way, which lets the arm go.
 */
static void world_block(gym_world *w)
{
    sbik_real p0[2];
    sbik_real ux = (sbik_real)(-1.0 / 2.2360679774997896964);
    sbik_real uy = (sbik_real)(-2.0 / 2.2360679774997896964);
    w->q0[0] = GYM_DEG(86.0);
    w->q0[1] = GYM_DEG(96.0);
    w->q0[2] = GYM_DEG(-86.0);
    w->q0[3] = GYM_DEG(-116.0);
    gym_forward(w->q0, p0, NULL);
    w->waypoints = 5;
    set_waypoint(w, 0, SBIK_R(0.0), p0[0], p0[1]);
    set_waypoint(w, 1, SBIK_R(3.0), p0[0] + SBIK_R(0.2) * ux, p0[1] + SBIK_R(0.2) * uy);
    set_waypoint(w, 2, SBIK_R(6.0), p0[0] + SBIK_R(0.2) * ux, p0[1] + SBIK_R(0.2) * uy);
    set_waypoint(w, 3, SBIK_R(11.0), p0[0] - SBIK_R(0.2) * ux, p0[1] - SBIK_R(0.2) * uy);
    set_waypoint(w, 4, SBIK_R(15.0), p0[0] - SBIK_R(0.2) * ux, p0[1] - SBIK_R(0.2) * uy);
}

sbik_status gym_setup(gym_world *w, sbik_solver *s, gym_scenario sc, gym_mode mode)
{
    static const double lim_deg[GYM_DOF] = { 90.0, 100.0, 90.0, 120.0 };
    sbik_params params;
    sbik_set_spec spec;
    sbik_real qdmax[GYM_DOF];
    sbik_real h_angle, h_dist;
    sbik_status st;
    int i;

    if (!w || !s)
        return SBIK_ERR_NULL;
    if (sc != GYM_SCENARIO_PAPER && sc != GYM_SCENARIO_BLOCK)
        return SBIK_ERR_PARAM;
    if (mode != GYM_MODE_PAPER && mode != GYM_MODE_SAFE && mode != GYM_MODE_HYST)
        return SBIK_ERR_PARAM;

    w->scenario = sc;
    w->mode = mode;
    for (i = 0; i < GYM_DOF; i++) {
        w->qmax[i] = GYM_DEG(lim_deg[i]);
        w->qmin[i] = -w->qmax[i];
    }
    w->qmargin = GYM_DEG(5.0);
    w->obstacle[0] = SBIK_R(0.45);
    w->obstacle[1] = SBIK_R(1.15);
    w->dmin = SBIK_R(0.30);
    w->dact = SBIK_R(0.35);
    w->phimax = GYM_DEG(45.0);
    w->phiact = GYM_DEG(40.0);
    w->qdmax = mode == GYM_MODE_PAPER ? (sbik_real)INFINITY : SBIK_R(4.0);
    for (i = 0; i < GYM_MAX_WAYPOINTS; i++)
        set_waypoint(w, i, SBIK_R(0.0), SBIK_R(0.0), SBIK_R(0.0));
    if (sc == GYM_SCENARIO_PAPER)
        world_paper(w);
    else
        world_block(w);

    h_angle = mode == GYM_MODE_HYST ? GYM_DEG(1.0) : SBIK_R(0.0);
    h_dist = mode == GYM_MODE_HYST ? SBIK_R(0.01) : SBIK_R(0.0);

    params.eps = SBIK_R(1e-2);
    params.lambda_max = SBIK_R(5e-2);
#ifdef SBIK_USE_FLOAT
    params.tol = SBIK_R(1e-5);
    params.vtol = SBIK_R(1e-5);
#else
    params.tol = 1e-9;
    params.vtol = 1e-9;
#endif
    st = sbik_solver_init(s, GYM_DOF, &params);
    if (SBIK_FAILED(st))
        return st;

    /* Tasks 0..3: joint limits, gain 2, bearing areas of 5 deg. */
    st = sbik_solver_add_joint_limits(s, w->qmin, w->qmax, w->qmargin, SBIK_R(2.0), h_angle,
                                      NULL);
    if (SBIK_FAILED(st))
        return st;

    /* Task 4: obstacle distance, lower side only. */
    spec.min = w->dmin;
    spec.amin = w->dact;
    spec.max = (sbik_real)INFINITY;
    spec.amax = (sbik_real)INFINITY;
    spec.gain = SBIK_R(2.0);
    spec.hyst = h_dist;
    st = sbik_solver_add_set(s, &spec, NULL);
    if (SBIK_FAILED(st))
        return st;

    /* Task 5: e.e. position, gain 500. */
    st = sbik_solver_add_equality(s, 2, SBIK_R(500.0), NULL);
    if (SBIK_FAILED(st))
        return st;

    /* Task 6: orientation, gain 0.1. */
    spec.min = -w->phimax;
    spec.max = w->phimax;
    spec.amin = -w->phiact;
    spec.amax = w->phiact;
    spec.gain = SBIK_R(0.1);
    spec.hyst = h_angle;
    st = sbik_solver_add_set(s, &spec, NULL);
    if (SBIK_FAILED(st))
        return st;

    if (mode == GYM_MODE_PAPER) {
        st = sbik_solver_set_safety(s, 0);
        if (SBIK_FAILED(st))
            return st;
        return sbik_solver_set_speed_limits(s, NULL);
    }
    st = sbik_solver_set_safety(s, 1);
    if (SBIK_FAILED(st))
        return st;
    for (i = 0; i < GYM_DOF; i++)
        qdmax[i] = w->qdmax;
    return sbik_solver_set_speed_limits(s, qdmax);
}

sbik_status gym_feed_target(const gym_world *w, sbik_solver *s, const sbik_real q[GYM_DOF],
                            const sbik_real p_des[2], const sbik_real pd_des[2])
{
    static const sbik_real ones[GYM_DOF] = { SBIK_R(1.0), SBIK_R(1.0), SBIK_R(1.0),
                                             SBIK_R(1.0) };
    sbik_real p[2], phi, J[2 * GYM_DOF], Jd[GYM_DOF], err[2];
    sbik_real d;
    sbik_status st;

    st = sbik_solver_feed_joint_limits(s, GYM_TASK_JOINT1, q);
    if (SBIK_FAILED(st))
        return st;
    d = gym_obstacle_distance(w, q, Jd);
    st = sbik_solver_feed_set(s, GYM_TASK_OBSTACLE, Jd, d);
    if (SBIK_FAILED(st))
        return st;
    gym_forward(q, p, &phi);
    gym_jacobian(q, J);
    err[0] = p_des[0] - p[0];
    err[1] = p_des[1] - p[1];
    st = sbik_solver_feed_equality(s, GYM_TASK_POSITION, J, err, pd_des);
    if (SBIK_FAILED(st))
        return st;
    return sbik_solver_feed_set(s, GYM_TASK_ORIENTATION, ones, phi);
}

sbik_status gym_feed(const gym_world *w, sbik_solver *s, const sbik_real q[GYM_DOF],
                     sbik_real t)
{
    sbik_real p_des[2], pd_des[2];
    gym_path(w, t, p_des, pd_des);
    return gym_feed_target(w, s, q, p_des, pd_des);
}

sbik_status gym_step(const gym_world *w, sbik_solver *s, const sbik_real q[GYM_DOF],
                     sbik_real t, sbik_real qdot[GYM_DOF], sbik_report *report)
{
    sbik_status st = gym_feed(w, s, q, t);
    if (SBIK_FAILED(st)) {
        int i;
        for (i = 0; i < GYM_DOF; i++)
            qdot[i] = SBIK_R(0.0);
        return st;
    }
    return sbik_solver_step(s, GYM_DT, qdot, report);
}

const char *gym_mode_name(gym_mode mode)
{
    switch (mode) {
    case GYM_MODE_PAPER: return "paper";
    case GYM_MODE_SAFE: return "safe";
    case GYM_MODE_HYST: return "hyst";
    }
    return "?";
}

const char *gym_scenario_name(gym_scenario sc)
{
    switch (sc) {
    case GYM_SCENARIO_PAPER: return "paper";
    case GYM_SCENARIO_BLOCK: return "block";
    }
    return "?";
}

const char *gym_task_name(int task)
{
    static const char *const names[GYM_TASKS] = {
        "joint 1", "joint 2", "joint 3", "joint 4", "obstacle", "position", "orientation"
    };
    return task >= 0 && task < GYM_TASKS ? names[task] : "?";
}
