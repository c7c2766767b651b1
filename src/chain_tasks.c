/*
 * chain_tasks.c - the ready-made tasks of sbik_chain.h: each evaluates its
 * value or error and Jacobian from the chain's last update and feeds one
 * solver task. Jacobians live on the stack (6 x SBIK_MAX_JOINTS at most).
 */
#include <string.h>
#include "chain_internal.h"
#include "solver_internal.h"
#include "real_math.h"
#include "vec.h"

static void cross(const sbik_real a[3], const sbik_real b[3], sbik_real c[3])
{
    /* cppcheck-suppress ctuArrayIndex ; false positive: every caller passes
     * three-element arrays, fully set (any_normal's e included) */
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* u = x / |x| for any finite size; 0 when x is zero or not finite. */
static sbik_real normalise(const sbik_real x[3], sbik_real u[3])
{
    return sbik_chain_unit3(x, u);
}

/* A unit vector normal to the unit d: d x e, e the world axis least aligned
 * with d (so |d x e| >= sqrt(2/3)). */
static void any_normal(const sbik_real d[3], sbik_real nrm[3])
{
    sbik_real e[3] = {0, 0, 0}, c[3];
    int k = 0;
    if (sbik_fabs(d[1]) < sbik_fabs(d[k])) k = 1;
    if (sbik_fabs(d[2]) < sbik_fabs(d[k])) k = 2;
    e[k] = 1;
    cross(d, e, c);
    (void)normalise(c, nrm);
}

/* J (1 x n) = g^T Jrows (3 x n). */
static void project_rows(int n, const sbik_real g[3], const sbik_real *Jrows, sbik_real *J)
{
    for (int j = 0; j < n; j++)
        J[j] = g[0] * Jrows[j] + g[1] * Jrows[n + j] + g[2] * Jrows[2 * n + j];
}

/* J (n, NULL: not wanted) = dir^T J_p of the point `point` fixed in frame:
 * the Jacobian of a distance along the unit direction dir. */
static sbik_status jacobian_along(const sbik_chain *chain, int frame, const sbik_real point[3],
                                  const sbik_real dir[3], sbik_real *J)
{
    sbik_real p[3], Jp[3 * SBIK_MAX_JOINTS];
    if (!J) return SBIK_OK;
    sbik_status st = sbik_chain_point(chain, frame, point, p, Jp);
    if (st == SBIK_OK) project_rows(sbik_chain_joints(chain), dir, Jp, J);
    return st;
}

static sbik_status ready_state(const sbik_chain *chain, const sbik_chain_state **c)
{
    return sbik_chain_ready(chain, c);
}

/* Rows of the feeds' buffers: all a task of the solver may have (the solver
 * reads as many rows as the task was added with), at least the six of a
 * pose. Zeroed, so that a task added with more rows than the feed names
 * gets rows of zeros, never unwritten memory. */
/* (an enum: one place for clang-tidy's branch-clone, whose arms are equal
 * at the default limits by design; a BEGIN/END block, which no reflowing of
 * the line can move the enum out of) */
/* NOLINTBEGIN(bugprone-branch-clone) */
enum { FEED_ROWS = SBIK_MAX_TASK_ROWS > 6 ? SBIK_MAX_TASK_ROWS : 6 };
/* NOLINTEND(bugprone-branch-clone) */

/* The caller's feed-forward (count values, NULL: zero) in buf, zeros after
 * it up to FEED_ROWS: the solver reads as many as the task has rows, the
 * caller gave count. */
static const sbik_real *padded(int count, const sbik_real *given, sbik_real buf[FEED_ROWS])
{
    for (int i = 0; i < FEED_ROWS; i++) buf[i] = given && i < count ? given[i] : 0;
    return buf;
}

/* Common guard of the feeds: the solver's precondition first (a feed
 * changes it), a usable chain, and a solver of as many joints (the solver
 * reads n entries per row; a narrower chain would leave some unwritten). */
static sbik_status check_feed(const sbik_solver *solver, const sbik_chain *chain)
{
    const sbik_solver_impl *s = sbik_solver_impl_of_const(solver);
    const sbik_chain_state *c;
    sbik_status st = sbik_solver_enter(s);
    if (st != SBIK_OK) return st;
    st = ready_state(chain, &c);
    if (st != SBIK_OK) return st;
    return s->n == c->n ? SBIK_OK : SBIK_ERR_SIZE;
}

sbik_status sbik_chain_feed_position(sbik_solver *solver, int id, const sbik_chain *chain,
                                     int frame, const sbik_real point[3], unsigned axes,
                                     const sbik_real p_des[3], const sbik_real v_des[3])
{
    sbik_status guard = check_feed(solver, chain);
    if (guard != SBIK_OK) return guard;
    sbik_real J[FEED_ROWS * SBIK_MAX_JOINTS] = {0}, p[3];
    sbik_real err[FEED_ROWS] = {0}, ff[FEED_ROWS] = {0};
    if (!p_des) return SBIK_ERR_NULL;
    if (axes == 0 || axes > 7u) return SBIK_ERR_PARAM;
    sbik_status st = sbik_chain_point(chain, frame, point, p, J);
    if (st != SBIK_OK) return st;
    int n = sbik_chain_joints(chain), rows = 0;
    for (int k = 0; k < 3; k++) {
        if (!(axes & (1u << k))) continue;
        /* rows pack downward: row `rows` <= k, so nothing unread is overwritten */
        memmove(J + rows * n, J + k * n, (size_t)n * sizeof *J);
        err[rows] = p_des[k] - p[k];
        ff[rows] = v_des ? v_des[k] : 0;
        rows++;
    }
    memset(J + rows * n, 0, (size_t)((3 - rows) * n) * sizeof *J);
    return sbik_solver_feed(solver, id, J, err, ff);
}

/* The unit axis u and angle of R_e = R_des R^T: angle from atan2(|v|, c)
 * with v = vee(R_e - R_e^T) / 2 = sin(angle) u. Past pi/2 the axis comes
 * from the symmetric part (R_e + R_e^T) / 2 - c I = (1 - c) u u^T, which
 * stays accurate where v vanishes; v only picks its sign. */
/* M scaled by the power of two that brings its largest entry into [1/2, 1)
 * when that entry is above 2 (never for a rotation, whose entries are at
 * most 1 and which is used as it is), so that products of two such
 * matrices stay finite. Returns M itself or out. */
static const sbik_real *tamed(const sbik_real M[9], sbik_real out[9])
{
    sbik_real largest = 0;
    int e;
    for (int k = 0; k < 9; k++)
        if (sbik_fabs(M[k]) > largest) largest = sbik_fabs(M[k]);
    if (!(largest > 2) || !isfinite(largest)) return M;
    (void)sbik_frexp(largest, &e);
    for (int k = 0; k < 9; k++) out[k] = sbik_ldexp(M[k], -e);
    return out;
}

void sbik_rotation_error(const sbik_real R_des_in[9], const sbik_real R_in[9], sbik_real err[3])
{
    sbik_real E[9], v[3], u[3], Ds[9], Rs[9];
    const sbik_real *R_des = tamed(R_des_in, Ds), *R = tamed(R_in, Rs);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            E[i * 3 + j] = R_des[i * 3] * R[j * 3] + R_des[i * 3 + 1] * R[j * 3 + 1] +
                           R_des[i * 3 + 2] * R[j * 3 + 2];
    v[0] = (E[7] - E[5]) / 2;
    v[1] = (E[2] - E[6]) / 2;
    v[2] = (E[3] - E[1]) / 2;
    sbik_real c = (E[0] + E[4] + E[8] - 1) / 2;
    sbik_real s = sbik_norm(3, v);
    sbik_real angle = sbik_atan2(s, c);
    if (!(c < 0)) {
        /* angle <= pi/2: v / s is the axis; angle / s -> 1 as s -> 0. (For
         * a matrix that is not a rotation s may be subnormal and angle / s
         * overflow: then the unit v / s first.) */
        sbik_real k = s > 0 ? angle / s : 1;
        for (int i = 0; i < 3; i++) err[i] = isfinite(k) ? k * v[i] : angle * (v[i] / s);
        return;
    }
    int m = 0;
    if (E[4] > E[m * 4]) m = 1;
    if (E[8] > E[m * 4]) m = 2;
    /* column m of (1 - c) u u^T is (1 - c) u_m u; its diagonal (1 - c) u_m^2
     * is the largest, >= (1 - c) / 3 > 0. */
    sbik_real col[3];
    for (int i = 0; i < 3; i++) col[i] = (E[i * 3 + m] + E[m * 3 + i]) / 2 - (i == m ? c : 0);
    if (normalise(col, u) == 0) {
        for (int i = 0; i < 3; i++) err[i] = 0;
        return;
    }
    if (sbik_vdot(3, u, v) < 0)
        for (int i = 0; i < 3; i++) u[i] = -u[i];
    for (int i = 0; i < 3; i++) err[i] = angle * u[i];
}

/* Error and 6 x n Jacobian of a frame's pose. */
static sbik_status pose_rows(const sbik_chain *chain, int frame, const sbik_real R_des[9],
                             sbik_real *J, sbik_real p[3], sbik_real rot_err[3])
{
    sbik_real R[9];
    if (!R_des) return SBIK_ERR_NULL;
    for (int k = 0; k < 9; k++)
        if (!isfinite(R_des[k])) return SBIK_ERR_NONFINITE;
    sbik_status st = sbik_chain_jacobian(chain, frame, J);
    if (st != SBIK_OK) return st;
    (void)sbik_chain_frame(chain, frame, R, p);
    sbik_rotation_error(R_des, R, rot_err);
    return SBIK_OK;
}

sbik_status sbik_chain_feed_orientation(sbik_solver *solver, int id, const sbik_chain *chain,
                                        int frame, const sbik_real R_des[9],
                                        const sbik_real w_des[3])
{
    sbik_status guard = check_feed(solver, chain);
    if (guard != SBIK_OK) return guard;
    sbik_real J[FEED_ROWS * SBIK_MAX_JOINTS] = {0}, p[3], err[FEED_ROWS] = {0}, ff[FEED_ROWS];
    sbik_status st = pose_rows(chain, frame, R_des, J, p, err);
    if (st != SBIK_OK) return st;
    /* the angular rows first, zeros after */
    int n = sbik_chain_joints(chain);
    memmove(J, J + 3 * n, (size_t)(3 * n) * sizeof *J);
    memset(J + 3 * n, 0, (size_t)(3 * n) * sizeof *J);
    return sbik_solver_feed(solver, id, J, err, padded(3, w_des, ff));
}

sbik_status sbik_chain_feed_pose(sbik_solver *solver, int id, const sbik_chain *chain, int frame,
                                 const sbik_real p_des[3], const sbik_real R_des[9],
                                 const sbik_real twist_des[6])
{
    sbik_status guard = check_feed(solver, chain);
    if (guard != SBIK_OK) return guard;
    sbik_real J[FEED_ROWS * SBIK_MAX_JOINTS] = {0}, p[3], err[FEED_ROWS] = {0}, ff[FEED_ROWS];
    if (!p_des) return SBIK_ERR_NULL;
    sbik_status st = pose_rows(chain, frame, R_des, J, p, err + 3);
    if (st != SBIK_OK) return st;
    for (int k = 0; k < 3; k++) err[k] = p_des[k] - p[k];
    return sbik_solver_feed(solver, id, J, err, padded(6, twist_des, ff));
}

sbik_status sbik_chain_eval_pointing(const sbik_chain *chain, int frame, const sbik_real axis[3],
                                     const sbik_real dir[3], sbik_real *sigma, sbik_real *J)
{
    sbik_real Jall[6 * SBIK_MAX_JOINTS], R[9], u[3], a[3], d[3], m[3], g[3];
    if (!axis || !dir || !sigma) return SBIK_ERR_NULL;
    if (normalise(axis, u) == 0 || normalise(dir, d) == 0) return SBIK_ERR_PARAM;
    sbik_status st = sbik_chain_jacobian(chain, frame, Jall);
    if (st != SBIK_OK) return st;
    (void)sbik_chain_frame(chain, frame, R, NULL);
    int n = sbik_chain_joints(chain);
    for (int k = 0; k < 3; k++) a[k] = R[k * 3] * u[0] + R[k * 3 + 1] * u[1] + R[k * 3 + 2] * u[2];
    cross(a, d, m);
    sbik_real s = sbik_norm(3, m), c = sbik_vdot(3, a, d);
    *sigma = sbik_atan2(s, c);
    /* d(angle) = -w . (a x d) / |a x d|. Where |a x d| is at rounding level
     * its direction is noise: at the apex (c > 0) the gradient is taken as
     * zero; opposite (c < 0) any normal to d turns a back at unit rate. */
    if (s > sbik_sqrt(SBIK_REAL_EPSILON)) {
        for (int k = 0; k < 3; k++) g[k] = -m[k] / s;
    } else if (c > 0) {
        g[0] = g[1] = g[2] = 0;
    } else {
        any_normal(d, g);
        for (int k = 0; k < 3; k++) g[k] = -g[k];
    }
    if (J) project_rows(n, g, Jall + 3 * n, J);
    return SBIK_OK;
}

sbik_status sbik_chain_feed_pointing(sbik_solver *solver, int id, const sbik_chain *chain,
                                     int frame, const sbik_real axis[3], const sbik_real dir[3])
{
    sbik_real J[SBIK_MAX_JOINTS], sigma;
    sbik_status st = check_feed(solver, chain);
    if (st == SBIK_OK) st = sbik_chain_eval_pointing(chain, frame, axis, dir, &sigma, J);
    return st == SBIK_OK ? sbik_solver_feed(solver, id, J, &sigma, NULL) : st;
}

/* A length of a capsule or sphere (a point's coordinate or a radius):
 * finite, within the chain's range (SBIK_CHAIN_MAX_MAGNITUDE: a distance
 * minus two radii stays finite and keeps its digits), a radius >= 0. */
static sbik_status check_length(sbik_real x, int radius)
{
    if (!isfinite(x)) return SBIK_ERR_NONFINITE;
    if (radius && !(x >= 0)) return SBIK_ERR_PARAM;
    return sbik_fabs(x) <= SBIK_CHAIN_MAX_MAGNITUDE ? SBIK_OK : SBIK_ERR_RANGE;
}

/* The first refusal among a point's three coordinates and a radius, NaN
 * and Inf before the others. */
static sbik_status check_ball(const sbik_real p[3], sbik_real radius)
{
    sbik_status st = SBIK_OK;
    for (int k = 0; k < 4; k++) {
        sbik_status sk = check_length(k < 3 ? p[k] : radius, k == 3);
        if (sk == SBIK_ERR_NONFINITE) return sk;
        if (st == SBIK_OK) st = sk;
    }
    return st;
}

static sbik_status check_capsule(const sbik_capsule *cap)
{
    if (!cap) return SBIK_ERR_NULL;
    sbik_status a = check_ball(cap->a, cap->radius), b = check_ball(cap->b, 0);
    if (a == SBIK_ERR_NONFINITE || b == SBIK_ERR_NONFINITE) return SBIK_ERR_NONFINITE;
    return a != SBIK_OK ? a : b;
}

/* a + t (b - a), t in [0, 1], kept inside the box of a and b: rounding
 * cannot carry an end that sits at SBIK_CHAIN_MAX_MAGNITUDE past it (then
 * sbik_chain_point would refuse the point of a valid capsule). */
static void segment_point(const sbik_real a[3], const sbik_real b[3], sbik_real t, sbik_real p[3])
{
    for (int k = 0; k < 3; k++) {
        sbik_real lo = a[k] < b[k] ? a[k] : b[k], hi = a[k] < b[k] ? b[k] : a[k];
        sbik_real x = a[k] + t * (b[k] - a[k]);
        p[k] = x < lo ? lo : (x > hi ? hi : x);
    }
}

/* A sphere's velocity: each component finite and at most
 * SBIK_CHAIN_MAX_MAGNITUDE (as a length: then -n^T v stays far inside the
 * solver's input range), NaN and Inf first. */
static sbik_status check_velocity(const sbik_real v[3])
{
    sbik_status st = SBIK_OK;
    for (int k = 0; k < 3; k++) {
        if (!isfinite(v[k])) return SBIK_ERR_NONFINITE;
        if (!(sbik_fabs(v[k]) <= SBIK_CHAIN_MAX_MAGNITUDE)) st = SBIK_ERR_RANGE;
    }
    return st;
}

sbik_status sbik_chain_eval_clearance(const sbik_chain *chain, const sbik_capsule *capsule,
                                      const sbik_sphere *sphere, sbik_real *sigma, sbik_real *J,
                                      sbik_real *rate)
{
    const sbik_chain_state *c;
    sbik_real A[3], B[3], ab[3], w[3], diff[3], nrm[3], local[3];
    sbik_status st = ready_state(chain, &c);
    if (st == SBIK_OK) st = check_capsule(capsule);
    if (st != SBIK_OK) return st;
    if (!sphere || !sigma) return SBIK_ERR_NULL;
    st = check_ball(sphere->centre, sphere->radius);
    sbik_status moving = check_velocity(sphere->velocity);
    if (moving == SBIK_ERR_NONFINITE || st == SBIK_OK) st = moving;
    if (st != SBIK_OK) return st;
    st = sbik_chain_point(chain, capsule->frame, capsule->a, A, NULL);
    if (st == SBIK_OK) st = sbik_chain_point(chain, capsule->frame, capsule->b, B, NULL);
    if (st != SBIK_OK) return st;
    for (int k = 0; k < 3; k++) {
        ab[k] = B[k] - A[k];
        diff[k] = sphere->centre[k] - A[k];
    }
    /* The nearest point of the segment, t in [0, 1] (0 for a point). */
    sbik_real len2 = sbik_vdot(3, ab, ab), t = 0;
    if (len2 > 0) {
        t = sbik_vdot(3, diff, ab) / len2;
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
    }
    for (int k = 0; k < 3; k++) {
        w[k] = A[k] + t * ab[k];
        diff[k] = w[k] - sphere->centre[k];
    }
    segment_point(capsule->a, capsule->b, t, local);
    sbik_real dist = normalise(diff, nrm);
    if (dist == 0) {
        /* Centre on the segment: push out normal to it. */
        sbik_real dir[3] = {0, 0, 1};
        if (normalise(ab, dir) == 0) dir[2] = 1;
        any_normal(dir, nrm);
    }
    *sigma = dist - capsule->radius - sphere->radius;
    /* The centre moving at v moves the distance along the normal from it
     * to w at -n^T v, the capsule held still (w moves too, but
     * perpendicular to n while it is the nearest point, so to first order
     * not the distance). */
    if (rate) *rate = 0 - sbik_vdot(3, nrm, sphere->velocity); /* (+0 at rest) */
    return jacobian_along(chain, capsule->frame, local, nrm, J);
}

sbik_status sbik_chain_feed_clearance(sbik_solver *solver, int id, const sbik_chain *chain,
                                      const sbik_capsule *capsule, const sbik_sphere *sphere)
{
    sbik_real J[SBIK_MAX_JOINTS], sigma, rate;
    sbik_status st = check_feed(solver, chain);
    if (st == SBIK_OK) st = sbik_chain_eval_clearance(chain, capsule, sphere, &sigma, J, &rate);
    return st == SBIK_OK ? sbik_solver_feed(solver, id, J, &sigma, &rate) : st;
}

/* ---- capsule against capsule ---- */

static sbik_real clamp01(sbik_real x)
{
    return x > 0 ? (x < 1 ? x : 1) : 0; /* (NaN: 0, never reached) */
}

/* The closest pair of the segments P(s) = p0 + s (p1 - p0) and Q(t) = q0 +
 * t (q1 - q0), s, t in [0, 1] (world points; p0 = p1 or q0 = q1: a
 * point), and the unit normal n along which the pair separates.
 *
 * Everything is computed on the three difference vectors scaled by the
 * power of two that brings their largest entry into [1/2, 1) (exact), so
 * that no square or product of squares over- or underflows whatever the
 * size of the pair; the distance is scaled back at the end. With a, e the
 * squared lengths and c = d1 . r, f = d2 . r (r = p0 - q0):
 *   - both proper and not parallel: the pair of the two lines, s from the
 *     cross-product form (d1 x d2) . (d2 x r) / |d1 x d2|^2 (the product
 *     of the cross products, not a e - b^2, so that the angle is resolved
 *     down to rounding), clamped to [0, 1]; t the projection of P(s) on
 *     the second segment; where t leaves [0, 1] it is clamped and s
 *     re-projected (the minimum of a convex function over the square);
 *   - parallel (sine of the angle at most ROUNDING_LEVEL, where the cross
 *     product is rounding: a few ulps of the scaled vectors' size, with a
 *     margin of four): every s of the overlap of the second segment's
 *     projection onto the first gives the same distance; its midpoint is
 *     taken, which moves continuously as the segments slide and becomes
 *     the nearest end where the overlap closes;
 *   - a point on either side: its projection on the other segment.
 * n is (P - Q) / |P - Q|, except where that direction is rounding (|P - Q|
 * at most ROUNDING_LEVEL of the scaled size) or where the pair lies inside
 * both segments (then P - Q is along d1 x d2 in exact arithmetic): there it
 * is the structural normal, unit d1 x d2 for segments that are not parallel,
 * a normal to the one direction otherwise, the world y axis for two points,
 * signed along P - Q (+ on zero). Moving either segment along n separates
 * them at unit rate in each of these cases. */
#define ROUNDING_LEVEL (16 * SBIK_REAL_EPSILON)

typedef struct {
    sbik_real s, t; /* the pair's parameters, in [0, 1] */
    sbik_real dist; /* |P(s) - Q(t)|, world units */
    sbik_real n[3]; /* unit, from Q(t) towards P(s) */
} segment_pair;

/* r = p0 - q0, d1 = p1 - p0, d2 = q1 - q0, all divided by the power of two
 * 2^e (returned) that brings the largest of them into [1/2, 1), so that
 * the products of closest_pair neither overflow nor underflow. */
static int scaled_differences(const sbik_real p0[3], const sbik_real p1[3], const sbik_real q0[3],
                              const sbik_real q1[3], sbik_real r[3], sbik_real d1[3],
                              sbik_real d2[3])
{
    sbik_real largest = 0;
    int e = 0;
    for (int k = 0; k < 3; k++) {
        r[k] = p0[k] - q0[k];
        d1[k] = p1[k] - p0[k];
        d2[k] = q1[k] - q0[k];
        sbik_real m = sbik_fabs(r[k]) > sbik_fabs(d1[k]) ? sbik_fabs(r[k]) : sbik_fabs(d1[k]);
        if (sbik_fabs(d2[k]) > m) m = sbik_fabs(d2[k]);
        if (m > largest) largest = m;
    }
    if (largest > 0) {
        (void)sbik_frexp(largest, &e);
        for (int k = 0; k < 3; k++) {
            r[k] = sbik_ldexp(r[k], -e);
            d1[k] = sbik_ldexp(d1[k], -e);
            d2[k] = sbik_ldexp(d2[k], -e);
        }
    }
    return e;
}

static void closest_pair(const sbik_real p0[3], const sbik_real p1[3], const sbik_real q0[3],
                         const sbik_real q1[3], segment_pair *out)
{
    sbik_real r[3], d1[3], d2[3];
    int e = scaled_differences(p0, p1, q0, q1, r, d1, d2);
    sbik_real a = sbik_vdot(3, d1, d1), ee = sbik_vdot(3, d2, d2), b = sbik_vdot(3, d1, d2);
    sbik_real c = sbik_vdot(3, d1, r), f = sbik_vdot(3, d2, r), cr[3], s = 0, t = 0;
    cross(d1, d2, cr);
    sbik_real cr2 = sbik_vdot(3, cr, cr);
    int proper = a > 0 && ee > 0;
    int parallel = proper && cr2 <= ROUNDING_LEVEL * ROUNDING_LEVEL * a * ee;
    int inside = 0;
    if (proper && !parallel) {
        sbik_real d2r[3];
        cross(d2, r, d2r);
        s = clamp01(sbik_vdot(3, cr, d2r) / cr2);
        t = (b * s + f) / ee;
        if (t < 0) {
            t = 0;
            s = clamp01(-c / a);
        } else if (t > 1) {
            t = 1;
            s = clamp01((b - c) / a);
        } else {
            inside = s > 0 && s < 1 && t > 0 && t < 1;
        }
    } else if (parallel) {
        /* the second segment's ends projected on the first, in its s */
        sbik_real s0 = -c / a, s1 = (b - c) / a;
        sbik_real lo = s0 < s1 ? s0 : s1, hi = s0 < s1 ? s1 : s0;
        lo = lo > 0 ? lo : 0;
        hi = hi < 1 ? hi : 1;
        s = clamp01((lo + hi) / 2);
        t = clamp01((b * s + f) / ee);
    } else if (a > 0) {
        s = clamp01(-c / a);
    } else if (ee > 0) {
        t = clamp01(f / ee);
    }
    sbik_real diff[3], u[3];
    for (int k = 0; k < 3; k++) diff[k] = r[k] + s * d1[k] - t * d2[k];
    sbik_real dist = sbik_chain_unit3(diff, u);
    if (inside || !(dist > ROUNDING_LEVEL)) {
        if (proper && !parallel) {
            (void)normalise(cr, u);
        } else {
            sbik_real dir[3] = {0, 0, 1};
            if (a > 0) (void)normalise(d1, dir);
            if (!(a > 0) && ee > 0) (void)normalise(d2, dir);
            any_normal(dir, u);
        }
        if (sbik_vdot(3, u, diff) < 0)
            for (int k = 0; k < 3; k++) u[k] = -u[k];
    }
    out->s = s;
    out->t = t;
    out->dist = sbik_ldexp(dist, e);
    memcpy(out->n, u, sizeof u);
}

/* Whether x comes first of the pair: the lower frame, then by the values of
 * the points and radius in turn (finite: checked before). Evaluating in
 * this order whatever the caller's makes swapping the two capsules give
 * the same bits; capsules equal in every value give the same ones either
 * way. */
static int capsule_first(const sbik_capsule *x, const sbik_capsule *y)
{
    if (x->frame != y->frame) return x->frame < y->frame;
    const sbik_real vx[7] = {x->a[0], x->a[1], x->a[2], x->b[0], x->b[1], x->b[2], x->radius};
    const sbik_real vy[7] = {y->a[0], y->a[1], y->a[2], y->b[0], y->b[1], y->b[2], y->radius};
    for (int k = 0; k < 7; k++)
        if (vx[k] != vy[k]) return vx[k] < vy[k];
    return 1;
}

sbik_status sbik_chain_eval_self_clearance(const sbik_chain *chain, const sbik_capsule *first,
                                           const sbik_capsule *second, sbik_real *sigma,
                                           sbik_real *J)
{
    const sbik_chain_state *c;
    sbik_real P0[3], P1[3], Q0[3], Q1[3], local[3], w[3], g[3], Jp[3 * SBIK_MAX_JOINTS];
    sbik_status st = ready_state(chain, &c);
    if (st != SBIK_OK) return st;
    if (!first || !second || !sigma) return SBIK_ERR_NULL;
    sbik_status sx = check_capsule(first), sy = check_capsule(second);
    if (sx == SBIK_ERR_NONFINITE || sy == SBIK_ERR_NONFINITE) return SBIK_ERR_NONFINITE;
    if (sx != SBIK_OK || sy != SBIK_OK) return sx != SBIK_OK ? sx : sy;
    const sbik_capsule *x = capsule_first(first, second) ? first : second;
    const sbik_capsule *y = x == first ? second : first;
    st = sbik_chain_point(chain, x->frame, x->a, P0, NULL);
    if (st == SBIK_OK) st = sbik_chain_point(chain, x->frame, x->b, P1, NULL);
    if (st == SBIK_OK) st = sbik_chain_point(chain, y->frame, y->a, Q0, NULL);
    if (st == SBIK_OK) st = sbik_chain_point(chain, y->frame, y->b, Q1, NULL);
    if (st != SBIK_OK) return st;
    segment_pair pair;
    closest_pair(P0, P1, Q0, Q1, &pair);
    *sigma = pair.dist - x->radius - y->radius;
    if (!J) return SBIK_OK;
    /* d dist = n . (v_P - v_Q). The joints before x's frame move both
     * capsules rigidly: their columns are exactly zero. The others move y's
     * alone (x's frame is the lower): J = -n^T J_p(Q) there. */
    segment_point(y->a, y->b, pair.t, local);
    st = sbik_chain_point(chain, y->frame, local, w, Jp);
    if (st != SBIK_OK) return st;
    for (int k = 0; k < 3; k++) g[k] = -pair.n[k];
    project_rows(c->n, g, Jp, J);
    for (int j = 0; j < sbik_chain_joints_moving(c, x->frame); j++) J[j] = 0;
    return SBIK_OK;
}

sbik_status sbik_chain_feed_self_clearance(sbik_solver *solver, int id, const sbik_chain *chain,
                                           const sbik_capsule *first, const sbik_capsule *second)
{
    sbik_real J[SBIK_MAX_JOINTS], sigma;
    sbik_status st = check_feed(solver, chain);
    if (st == SBIK_OK) st = sbik_chain_eval_self_clearance(chain, first, second, &sigma, J);
    return st == SBIK_OK ? sbik_solver_feed(solver, id, J, &sigma, NULL) : st;
}

sbik_status sbik_chain_eval_height(const sbik_chain *chain, const sbik_capsule *capsule,
                                   const sbik_real normal[3], sbik_real *sigma, sbik_real *J)
{
    const sbik_chain_state *c;
    sbik_real nrm[3], A[3], B[3];
    sbik_status st = ready_state(chain, &c);
    if (st == SBIK_OK) st = check_capsule(capsule);
    if (st != SBIK_OK) return st;
    if (!normal || !sigma) return SBIK_ERR_NULL;
    for (int k = 0; k < 3; k++)
        if (!isfinite(normal[k])) return SBIK_ERR_NONFINITE;
    if (normalise(normal, nrm) == 0) return SBIK_ERR_PARAM;
    st = sbik_chain_point(chain, capsule->frame, capsule->a, A, NULL);
    if (st == SBIK_OK) st = sbik_chain_point(chain, capsule->frame, capsule->b, B, NULL);
    if (st != SBIK_OK) return st;
    sbik_real ha = sbik_vdot(3, nrm, A), hb = sbik_vdot(3, nrm, B);
    const sbik_real *lowest = hb < ha ? capsule->b : capsule->a;
    *sigma = (hb < ha ? hb : ha) - capsule->radius;
    return jacobian_along(chain, capsule->frame, lowest, nrm, J);
}

sbik_status sbik_chain_feed_height(sbik_solver *solver, int id, const sbik_chain *chain,
                                   const sbik_capsule *capsule, const sbik_real normal[3])
{
    sbik_real J[SBIK_MAX_JOINTS], sigma;
    sbik_status st = check_feed(solver, chain);
    if (st == SBIK_OK) st = sbik_chain_eval_height(chain, capsule, normal, &sigma, J);
    return st == SBIK_OK ? sbik_solver_feed(solver, id, J, &sigma, NULL) : st;
}

sbik_status sbik_chain_feed_posture(sbik_solver *solver, int id, const sbik_chain *chain,
                                    uint32_t mask, const sbik_real *q_rest)
{
    sbik_status guard = check_feed(solver, chain);
    if (guard != SBIK_OK) return guard;
    const sbik_chain_state *c;
    sbik_real J[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS] = {0}, err[SBIK_MAX_TASK_ROWS] = {0};
    sbik_status st = ready_state(chain, &c);
    if (st != SBIK_OK) return st;
    if (!q_rest) return SBIK_ERR_NULL;
    int n = c->n, rows = 0;
    if (mask == 0 || (n < 32 && (mask >> n) != 0)) return SBIK_ERR_PARAM;
    for (int j = 0; j < n; j++) {
        if (!(mask & (1u << j))) continue;
        if (rows == SBIK_MAX_TASK_ROWS) return SBIK_ERR_SIZE;
        for (int k = 0; k < n; k++) J[rows * n + k] = k == j ? 1 : 0;
        err[rows] = q_rest[j] - c->q[j];
        rows++;
    }
    return sbik_solver_feed(solver, id, J, err, NULL);
}

sbik_status sbik_chain_add_joint_limits(sbik_solver *solver, const sbik_chain *chain,
                                        sbik_real margin, sbik_real gain, sbik_real hyst,
                                        int *first_id)
{
    sbik_real qmin[SBIK_MAX_JOINTS], qmax[SBIK_MAX_JOINTS];
    const sbik_solver_impl *s = sbik_solver_impl_of_const(solver);
    sbik_status st = sbik_solver_enter(s);
    if (st != SBIK_OK) return st;
    st = sbik_chain_limits(chain, qmin, qmax, NULL);
    if (st != SBIK_OK) return st;
    if (s->n != sbik_chain_joints(chain)) return SBIK_ERR_SIZE;
    return sbik_solver_add_joint_limits(solver, qmin, qmax, margin, gain, hyst, first_id);
}
