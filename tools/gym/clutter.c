/*
 * clutter.c - the clutter scenario of docs/clutter.md (see clutter.h). No
 * stdio, no malloc, no globals.
 */
#include <math.h>
#include <string.h>
#include "clutter.h"
#include "../fixtures/capsules.h"

SBIK_STATIC_ASSERT(clutter_fits_tasks, SBIK_MAX_TASKS >= CLUTTER_TASKS);

#ifdef SBIK_USE_FLOAT
#define C_SIN sinf
#define C_COS cosf
#else
#define C_SIN sin
#define C_COS cos
#endif

#define C_PI 3.14159265358979323846
#define C_DEG(x) ((sbik_real)((x) * (C_PI / 180.0)))

/* The start: the arm turned 20 deg to the right, the flange z 10 deg
 * below the shelf's depth in the vertical plane (docs/clutter.md). */
static const double start_q[CLUTTER_DOF] = {-0.35, 0.5, 0.0, -1.5, 0.0, 3.45, 0.785398163397448};

/* The path: flange positions (m), yaw and pitch of R_des (deg) at times (s). */
static const double path_t[CLUTTER_WAYPOINTS] = {0, 0.3, 1.8, 3.2, 4.0, 5.4};
static const double path_p[CLUTTER_WAYPOINTS][3] = {
    {0, 0, 0}, /* both first points: the pose at q0 */
    {0, 0, 0}, {0.62, 0.02, 0.53}, {0.80, 0.04, 0.53}, {0.80, 0.04, 0.53}, {0.70, 0.02, 0.53},
};
static const double path_yaw_deg[CLUTTER_WAYPOINTS] = {0, 0, 20, 20, 20, 20};
static const double path_pitch_deg[CLUTTER_WAYPOINTS] = {0, 0, 0, 0, 0, 0};
static const double path_roll_deg[CLUTTER_WAYPOINTS] = {0, 0, 0, 0, 0, 0};

/* Indices into capsules.h's Panda table. */
#define CAP_FOREARM 5
#define CAP_HAND 8

sbik_real clutter_time(long k)
{
    return (sbik_real)k / SBIK_R(1000.0);
}

void clutter_initial_q(const clutter_world *w, sbik_real q[CLUTTER_DOF])
{
    memcpy(q, w->q0, sizeof w->q0);
}

/* s in [0, 1] and its rate for t in [ta, tb]: docs/gym.md's cosine blend. */
static void blend(sbik_real t, sbik_real ta, sbik_real tb, sbik_real *s, sbik_real *rate)
{
    if (!(t > ta)) {
        *s = 0;
        *rate = 0;
    } else if (!(t < tb)) {
        *s = 1;
        *rate = 0;
    } else {
        sbik_real u = (t - ta) / (tb - ta);
        *s = SBIK_R(0.5) - SBIK_R(0.5) * C_COS((sbik_real)C_PI * u);
        *rate = (sbik_real)(C_PI / 2.0) * C_SIN((sbik_real)C_PI * u) / (tb - ta);
    }
}

void clutter_path(const clutter_world *w, sbik_real t, clutter_target *des)
{
    const int last = CLUTTER_WAYPOINTS - 1;
    int seg = 0;
    while (seg < last - 1 && t > w->wp_t[seg + 1]) seg++;
    sbik_real s, rate;
    blend(t, w->wp_t[seg], w->wp_t[seg + 1], &s, &rate);
    for (int i = 0; i < 3; i++) {
        sbik_real delta = w->wp_p[seg + 1][i] - w->wp_p[seg][i];
        des->p[i] = w->wp_p[seg][i] + s * delta;
        des->v[i] = rate * delta;
    }
    sbik_real dyaw = w->wp_yaw[seg + 1] - w->wp_yaw[seg];
    sbik_real dpitch = w->wp_pitch[seg + 1] - w->wp_pitch[seg];
    des->yaw = w->wp_yaw[seg] + s * dyaw;
    des->yaw_rate = rate * dyaw;
    des->pitch = w->wp_pitch[seg] + s * dpitch;
    des->pitch_rate = rate * dpitch;
    sbik_real droll = w->wp_roll[seg + 1] - w->wp_roll[seg];
    des->roll = w->wp_roll[seg] + s * droll;
    des->roll_rate = rate * droll;
}

void clutter_desired_rotation(const clutter_world *w, const clutter_target *des, sbik_real R[9],
                              sbik_real omega[3])
{
    sbik_real cy = C_COS(des->yaw), sy = C_SIN(des->yaw);
    sbik_real cp = C_COS(des->pitch), sp = C_SIN(des->pitch);
    sbik_real cr = C_COS(des->roll), sr = C_SIN(des->roll);
    /* Rz(yaw) Ry(pitch), then R0, then Rz(roll) */
    const sbik_real T[9] = {cy * cp, -sy, cy * sp, sy * cp, cy, sy * sp, -sp, 0, cp};
    const sbik_real Z[9] = {cr, -sr, 0, sr, cr, 0, 0, 0, 1};
    sbik_real M[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            M[3 * i + j] =
                T[3 * i] * w->R0[j] + T[3 * i + 1] * w->R0[3 + j] + T[3 * i + 2] * w->R0[6 + j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = M[3 * i] * Z[j] + M[3 * i + 1] * Z[3 + j] + M[3 * i + 2] * Z[6 + j];
    /* omega = yaw_rate z + pitch_rate Rz(yaw) y + roll_rate (R_des z) */
    omega[0] = -sy * des->pitch_rate + des->roll_rate * R[2];
    omega[1] = cy * des->pitch_rate + des->roll_rate * R[5];
    omega[2] = des->yaw_rate + des->roll_rate * R[8];
}

void clutter_sphere(const clutter_world *w, sbik_real t, sbik_sphere *sphere, sbik_real velocity[3])
{
    sbik_real out, out_rate, back, back_rate;
    blend(t, w->sphere_t[0], w->sphere_t[1], &out, &out_rate);
    blend(t, w->sphere_t[2], w->sphere_t[3], &back, &back_rate);
    memset(sphere, 0, sizeof *sphere);
    for (int i = 0; i < 3; i++) {
        sbik_real delta = w->sphere_to[i] - w->sphere_from[i];
        sphere->centre[i] = w->sphere_from[i] + (out - back) * delta;
        velocity[i] = (out_rate - back_rate) * delta;
        sphere->velocity[i] = velocity[i]; /* the clearances' sigma_dot_env */
    }
    sphere->radius = w->sphere_radius;
}

static void clutter_geometry(clutter_world *w)
{
    const robot_capsules *caps = robot_capsules_of("panda");
    w->forearm = caps->capsule[CAP_FOREARM].capsule;
    w->hand = caps->capsule[CAP_HAND].capsule;
    w->self[0] = w->forearm;
    w->self[1] = w->hand;
    w->sphere_radius = SBIK_R(0.06);
    static const double from[3] = {0.60, -0.35, 0.70}, to[3] = {0.60, 0.35, 0.70};
    static const double times[4] = {1.5, 3.5, 4.4, 6.0};
    for (int i = 0; i < 3; i++) {
        w->sphere_from[i] = (sbik_real)from[i];
        w->sphere_to[i] = (sbik_real)to[i];
    }
    for (int i = 0; i < 4; i++) w->sphere_t[i] = (sbik_real)times[i];
    w->clear_min = SBIK_R(0.03);
    w->clear_act = SBIK_R(0.12);
    w->self_min = SBIK_R(0.02);
    w->self_act = SBIK_R(0.08);
    static const double normal[CLUTTER_PLANES][3] = {{0, 0, 1}, {0, 0, -1}, {0, -1, 0}};
    static const double height[CLUTTER_PLANES] = {0.43, -0.63, -0.17};
    for (int i = 0; i < CLUTTER_PLANES; i++) {
        for (int k = 0; k < 3; k++) w->plane_n[i][k] = (sbik_real)normal[i][k];
        w->plane_h[i] = (sbik_real)height[i];
    }
    w->gap_min = SBIK_R(0.02);
    w->gap_act = SBIK_R(0.08);
    memset(w->cone_dir, 0, sizeof w->cone_dir);
    memset(w->tool_axis, 0, sizeof w->tool_axis);
    w->cone_dir[0] = 1;
    w->tool_axis[2] = 1;
    w->cone_max = C_DEG(30.0);
    w->cone_act = C_DEG(27.0);
    w->cone_tight = C_DEG(10.0);
    w->cone_tight_act = C_DEG(8.0);
    w->qmargin = SBIK_R(0.30);
    for (int i = 0; i < CLUTTER_DOF; i++) w->q0[i] = (sbik_real)start_q[i];
}

static sbik_status clutter_path_setup(clutter_world *w, sbik_chain *c)
{
    sbik_real p0[3];
    sbik_status st = sbik_chain_update(c, w->q0);
    if (st == SBIK_OK) st = sbik_chain_frame(c, CLUTTER_DOF + 1, w->R0, p0);
    if (st != SBIK_OK) return st;
    for (int i = 0; i < CLUTTER_WAYPOINTS; i++) {
        w->wp_t[i] = (sbik_real)path_t[i];
        for (int k = 0; k < 3; k++) w->wp_p[i][k] = i < 2 ? p0[k] : (sbik_real)path_p[i][k];
        w->wp_yaw[i] = C_DEG(path_yaw_deg[i]);
        w->wp_pitch[i] = C_DEG(path_pitch_deg[i]);
        w->wp_roll[i] = C_DEG(path_roll_deg[i]);
    }
    return SBIK_OK;
}

/* A set-based task with a lower bound only. */
static sbik_task_spec lower_spec(sbik_real min, sbik_real act, sbik_real hyst)
{
    sbik_task_spec sp = {SBIK_TASK_SET,         1,   SBIK_R(10.0),        min,
                         (sbik_real)INFINITY,   act, (sbik_real)INFINITY, hyst,
                         SBIK_INCLUSION_DEFAULT};
    return sp;
}

/* The cone: the angle is never negative, so no lower bound (pointing
 * along the depth exactly is not "active"). */
static sbik_task_spec cone_spec(sbik_real max, sbik_real act, sbik_real hyst)
{
    sbik_task_spec sp = {SBIK_TASK_SET,        1,   SBIK_R(10.0), -(sbik_real)INFINITY,  max,
                         -(sbik_real)INFINITY, act, hyst,         SBIK_INCLUSION_DEFAULT};
    return sp;
}

static sbik_real distance_band(gym_mode mode)
{
    /* smooth mode: panda.c's 1 mm band, for the same reason */
    return mode == GYM_MODE_SMOOTH ? PANDA_SMOOTH_HYST : 0;
}

static sbik_status clutter_tasks(const clutter_world *w, const sbik_chain *c, sbik_solver *s)
{
    sbik_real h = distance_band(w->mode);
    sbik_task_spec sp;
    sbik_status st = sbik_chain_add_joint_limits(s, c, w->qmargin, SBIK_R(10.0), 0, NULL);
    /* the planes: sigma = min n . p - radius over the hand, >= h + gap */
    for (int i = 0; i < CLUTTER_PLANES && st == SBIK_OK; i++) {
        sp = lower_spec(w->plane_h[i] + w->gap_min, w->plane_h[i] + w->gap_act, h);
        st = sbik_solver_add_task(s, &sp, NULL);
    }
    if (st == SBIK_OK) {
        sp = lower_spec(w->self_min, w->self_act, h);
        st = sbik_solver_add_task(s, &sp, NULL);
    }
    for (int i = 0; i < 2 && st == SBIK_OK; i++) {
        sp = lower_spec(w->clear_min, w->clear_act, h);
        st = sbik_solver_add_task(s, &sp, NULL);
    }
    if (st == SBIK_OK) {
        sp = cone_spec(w->cone_max, w->cone_act, 0);
        st = sbik_solver_add_task(s, &sp, NULL);
    }
    if (st == SBIK_OK)
        st = sbik_solver_add_task(
            s, &(sbik_task_spec){.kind = SBIK_TASK_EQUALITY, .rows = 3, .gain = SBIK_R(20.0)},
            NULL);
    if (st == SBIK_OK)
        st = sbik_solver_add_task(
            s, &(sbik_task_spec){.kind = SBIK_TASK_EQUALITY, .rows = 3, .gain = SBIK_R(10.0)},
            NULL);
    return st;
}

sbik_status clutter_setup(clutter_world *w, sbik_chain *c, sbik_solver *s, gym_mode mode)
{
    sbik_settings params;
    if (!w || !c || !s) return SBIK_ERR_NULL;
    if (mode != GYM_MODE_SAFE && mode != GYM_MODE_SMOOTH) return SBIK_ERR_PARAM;
    memset(w, 0, sizeof *w);
    w->mode = mode;
    panda_describe(&w->arm);
    clutter_geometry(w);
    sbik_status st = sbik_chain_init(c, &w->arm.desc);
    if (st == SBIK_OK) st = clutter_path_setup(w, c);
    if (st != SBIK_OK) return st;
    sbik_settings_default(&params);
    params.qdmax = w->arm.qdmax;
    st = sbik_solver_init(s, CLUTTER_DOF, &params);
    if (st == SBIK_OK) st = clutter_tasks(w, c, s);
    if (st != SBIK_OK || mode != GYM_MODE_SMOOTH) return st;
    sbik_motion_settings motion = {PANDA_CONTINUITY, w->arm.qddmax, w->arm.qdddmax};
    return sbik_solver_enable_motion(s, &motion);
}

void clutter_cone_bounds(const clutter_world *w, long k, sbik_real *max, sbik_real *amax)
{
    int tight = k >= CLUTTER_K_TIGHTEN;
    *max = tight ? w->cone_tight : w->cone_max;
    *amax = tight ? w->cone_tight_act : w->cone_act;
}

int clutter_orientation_on(long k)
{
    return k < CLUTTER_K_ORIENT_OFF || k >= CLUTTER_K_ORIENT_ON;
}

sbik_status clutter_observe(const clutter_world *w, sbik_chain *c, const sbik_real q[CLUTTER_DOF],
                            sbik_real t, clutter_state *st)
{
    sbik_real J[CLUTTER_DOF], R[9], Rd[9], err[3], omega[3], h;
    sbik_sphere sphere;
    sbik_status rc = sbik_chain_update(c, q);
    if (rc == SBIK_OK) rc = sbik_chain_frame(c, CLUTTER_DOF + 1, R, st->p);
    if (rc != SBIK_OK) return rc;
    clutter_path(w, t, &st->des);
    clutter_sphere(w, t, &sphere, st->sphere_v);
    memcpy(st->sphere, sphere.centre, sizeof st->sphere);
    rc = sbik_chain_eval_clearance(c, &w->forearm, &sphere, &st->clearance[0], J, NULL);
    if (rc == SBIK_OK)
        rc = sbik_chain_eval_clearance(c, &w->hand, &sphere, &st->clearance[1], J, NULL);
    st->dist = st->clearance[0] < st->clearance[1] ? st->clearance[0] : st->clearance[1];
    if (rc == SBIK_OK)
        rc = sbik_chain_eval_self_clearance(c, &w->self[0], &w->self[1], &st->self, J);
    for (int i = 0; i < CLUTTER_PLANES && rc == SBIK_OK; i++) {
        rc = sbik_chain_eval_height(c, &w->hand, w->plane_n[i], &h, J);
        st->gap[i] = h - w->plane_h[i];
    }
    if (rc == SBIK_OK)
        rc = sbik_chain_eval_pointing(c, CLUTTER_DOF + 1, w->tool_axis, w->cone_dir, &st->cone, J);
    clutter_desired_rotation(w, &st->des, Rd, omega);
    sbik_rotation_error(Rd, R, err);
    st->rot_err = sbik_norm(3, err);
    return rc;
}

/* The schedule's switch at period k (docs/clutter.md), before its feeds. */
static sbik_status clutter_switch(const clutter_world *w, sbik_solver *s, long k)
{
    if (k == CLUTTER_K_ORIENT_OFF) return sbik_solver_enable_task(s, CLUTTER_TASK_ORIENTATION, 0);
    if (k == CLUTTER_K_ORIENT_ON) return sbik_solver_enable_task(s, CLUTTER_TASK_ORIENTATION, 1);
    if (k == CLUTTER_K_TIGHTEN) {
        sbik_task_spec sp = cone_spec(w->cone_tight, w->cone_tight_act, 0);
        return sbik_solver_set_task(s, CLUTTER_TASK_CONE, &sp);
    }
    return SBIK_OK;
}

static sbik_status clutter_feed(const clutter_world *w, sbik_chain *c, sbik_solver *s,
                                const sbik_real q[CLUTTER_DOF], long k)
{
    static const sbik_real flange[3] = {0, 0, 0};
    sbik_real t = clutter_time(k), Rd[9], wd[3], velocity[3];
    sbik_sphere sphere;
    clutter_target des;
    clutter_sphere(w, t, &sphere, velocity);
    sbik_status st = sbik_chain_update(c, q);
    if (st == SBIK_OK) st = sbik_solver_feed_joint_limits(s, CLUTTER_TASK_JOINT1, q);
    if (st == SBIK_OK)
        st = sbik_chain_feed_clearance(s, CLUTTER_TASK_FOREARM, c, &w->forearm, &sphere);
    if (st == SBIK_OK) st = sbik_chain_feed_clearance(s, CLUTTER_TASK_HAND, c, &w->hand, &sphere);
    for (int i = 0; i < CLUTTER_PLANES && st == SBIK_OK; i++)
        st = sbik_chain_feed_height(s, CLUTTER_TASK_TABLE + i, c, &w->hand, w->plane_n[i]);
    if (st == SBIK_OK)
        st = sbik_chain_feed_self_clearance(s, CLUTTER_TASK_SELF, c, &w->self[0], &w->self[1]);
    if (st == SBIK_OK)
        st = sbik_chain_feed_pointing(s, CLUTTER_TASK_CONE, c, CLUTTER_DOF + 1, w->tool_axis,
                                      w->cone_dir);
    clutter_path(w, t, &des);
    if (st == SBIK_OK)
        st = sbik_chain_feed_position(s, CLUTTER_TASK_POSITION, c, CLUTTER_DOF + 1, flange, 7u,
                                      des.p, des.v);
    clutter_desired_rotation(w, &des, Rd, wd);
    if (st == SBIK_OK && clutter_orientation_on(k))
        st = sbik_chain_feed_orientation(s, CLUTTER_TASK_ORIENTATION, c, CLUTTER_DOF + 1, Rd, wd);
    return st;
}

sbik_status clutter_prepare(const clutter_world *w, sbik_chain *c, sbik_solver *s,
                            const sbik_real q[CLUTTER_DOF], long k)
{
    sbik_status st = clutter_switch(w, s, k);
    return st == SBIK_OK ? clutter_feed(w, c, s, q, k) : st;
}

sbik_status clutter_period(const clutter_world *w, sbik_chain *c, sbik_solver *s,
                           const sbik_real q[CLUTTER_DOF], long k, sbik_real qdot[CLUTTER_DOF],
                           sbik_report *report)
{
    sbik_status st = clutter_prepare(w, c, s, q, k);
    if (SBIK_FAILED(st)) {
        for (int i = 0; i < CLUTTER_DOF; i++) qdot[i] = 0;
        return st;
    }
    return sbik_solver_step(s, CLUTTER_DT, qdot, report);
}

sbik_real clutter_sigma(const clutter_state *st, const sbik_real q[CLUTTER_DOF], int task)
{
    if (task >= CLUTTER_TASK_JOINT1 && task < CLUTTER_TASK_JOINT1 + CLUTTER_DOF) return q[task];
    if (task == CLUTTER_TASK_FOREARM || task == CLUTTER_TASK_HAND)
        return st->clearance[task - CLUTTER_TASK_FOREARM];
    if (task == CLUTTER_TASK_SELF) return st->self;
    if (task >= CLUTTER_TASK_TABLE && task < CLUTTER_TASK_TABLE + CLUTTER_PLANES)
        return st->gap[task - CLUTTER_TASK_TABLE];
    if (task == CLUTTER_TASK_CONE) return st->cone;
    return 0;
}

void clutter_task_bounds(const clutter_world *w, long k, int task, sbik_real *min, sbik_real *max,
                         sbik_real *amin, sbik_real *amax)
{
    *max = *amax = (sbik_real)INFINITY;
    *min = *amin = -(sbik_real)INFINITY;
    if (task >= CLUTTER_TASK_JOINT1 && task < CLUTTER_TASK_JOINT1 + CLUTTER_DOF) {
        *min = w->arm.qmin[task];
        *max = w->arm.qmax[task];
        *amin = *min + w->qmargin;
        *amax = *max - w->qmargin;
    } else if (task == CLUTTER_TASK_FOREARM || task == CLUTTER_TASK_HAND) {
        *min = w->clear_min;
        *amin = w->clear_act;
    } else if (task == CLUTTER_TASK_SELF) {
        *min = w->self_min;
        *amin = w->self_act;
    } else if (task >= CLUTTER_TASK_TABLE && task < CLUTTER_TASK_TABLE + CLUTTER_PLANES) {
        /* in gap units, as clutter_sigma gives them */
        *min = w->gap_min;
        *amin = w->gap_act;
    } else if (task == CLUTTER_TASK_CONE) {
        clutter_cone_bounds(w, k, max, amax);
    }
}

const char *clutter_task_name(int task)
{
    static const char *const names[CLUTTER_TASKS] = {
        "joint 1", "joint 2", "joint 3",  "joint 4",    "joint 5", "joint 6",
        "joint 7", "table",   "board",    "wall",       "self",    "forearm",
        "hand",    "cone",    "position", "orientation"};
    return task >= 0 && task < CLUTTER_TASKS ? names[task] : "?";
}

sbik_status clutter_scene_start(clutter_scene *sc, sbik_solver *s, gym_mode mode)
{
    sbik_status st = clutter_setup(&sc->world, &sc->chain, s, mode);
    clutter_initial_q(&sc->world, sc->q);
    sc->k = 0;
    return st;
}

sbik_status clutter_scene_at(clutter_scene *sc, sbik_solver *s, gym_mode mode, long k,
                             const sbik_real q[CLUTTER_DOF])
{
    static const long switches[3] = {CLUTTER_K_ORIENT_OFF, CLUTTER_K_ORIENT_ON, CLUTTER_K_TIGHTEN};
    if (k < 0 || k > CLUTTER_STEPS) return SBIK_ERR_PARAM;
    sbik_status st = clutter_scene_start(sc, s, mode);
    /* each switch acts in clutter_prepare at its own period (its feeds are
     * replaced by period k's) */
    for (int i = 0; i < 3 && st == SBIK_OK; i++)
        if (switches[i] < k) st = clutter_prepare(&sc->world, &sc->chain, s, sc->q, switches[i]);
    memcpy(sc->q, q, sizeof sc->q);
    sc->k = k;
    return st;
}

sbik_status clutter_scene_next(clutter_scene *sc, sbik_solver *s, sbik_real qdot[CLUTTER_DOF],
                               sbik_report *report)
{
    if (sc->k > CLUTTER_STEPS) return SBIK_ERR_STATE;
    sbik_status st = clutter_period(&sc->world, &sc->chain, s, sc->q, sc->k, qdot, report);
    sbik_integrate(CLUTTER_DOF, CLUTTER_DT, qdot, sc->q);
    sc->k++;
    return st;
}
