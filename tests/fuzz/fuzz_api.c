/*
 * fuzz_api.c - sequences of calls with the arguments the bytes spell (ids
 * from -1 to past the last task and INT_MIN/INT_MAX, sizes past the caps,
 * any double: NaN, Inf, denormals, 1e308, the range's edges): the solver,
 * including trace callbacks that call back into it, the motion rules
 * (continuity, acceleration and jerk limits, the motion state, the brake),
 * the chain (descriptions, updates, readers, evaluations and feeds into
 * the same solver) and the controller and runner on a virtual-time port
 * (port/virtual/: a clock that moves only when a wait or a cycle moves
 * it). Promises checked after every call:
 *   - a step returns a finite qdot with a non-error status, or an error
 *     with qdot = 0, and writes nothing past n;
 *   - a refused call changes nothing (a refused step: nothing but the fed
 *     flags; a feed refused for its data NaN/Inf/range records that data,
 *     as documented, so only its other refusals are held to this);
 *   - calls from inside the trace are refused (init ends the step);
 *   - a brake moves every joint toward zero (or zeroes qdot when refused
 *     where n is known); the chain's outputs are finite when it says OK, and
 *     never written past what the header names (the outputs are exact heap
 *     blocks: AddressSanitizer);
 *   - every command the controller actuates is finite; after a failed
 *     cycle or in a stop it is zero or on the way to zero from the solver's
 *     previous command, never larger.
 */
#include <limits.h>
#include "fuzz_check.h"
#include "solver_internal.h"                      /* the state a refused call must not change */
#include "../../port/virtual/sbik_port_virtual.h" /* virtual time */


static sbik_solver solver, before;
static fuzz_input *g_in;
static int trace_mode; /* 0 none, 1 counts, 2 calls back, 3 re-inits */
static int reinitialised;

/* The solver's state: everything but the step scratch; fed flags optional. */
static int same_state(const sbik_solver *ha, const sbik_solver *hb, int with_fed)
{
    const sbik_solver_impl *a = sbik_solver_impl_of_const(ha), *b = sbik_solver_impl_of_const(hb);
    if (a->abi_state != b->abi_state) return 0;
    if (a->n != b->n || a->ntasks != b->ntasks || a->enumerate != b->enumerate ||
        a->motion_stage != b->motion_stage || a->warm_velocity != b->warm_velocity ||
        a->safety != b->safety || a->has_speed_limits != b->has_speed_limits ||
        a->trace != b->trace || a->trace_user != b->trace_user || a->stepping != b->stepping ||
        a->warm_every != b->warm_every)
        return 0;
    if (memcmp(&a->params, &b->params, sizeof a->params) != 0) return 0;
    if (memcmp(a->qdmax, b->qdmax, sizeof a->qdmax) != 0) return 0;
    const sbik_motion *ma = &a->motion, *mb = &b->motion;
    if (memcmp(&ma->continuity, &mb->continuity, sizeof ma->continuity) != 0 ||
        ma->has_accel != mb->has_accel || ma->has_jerk != mb->has_jerk ||
        memcmp(ma->qddmax, mb->qddmax, sizeof ma->qddmax) != 0 ||
        memcmp(ma->qdddmax, mb->qdddmax, sizeof ma->qdddmax) != 0 ||
        memcmp(&ma->state, &mb->state, sizeof ma->state) != 0)
        return 0;
    for (int t = 0; t < SBIK_MAX_TASKS; t++) {
        const sbik_task_record *x = &a->task[t], *y = &b->task[t];
        if (x->kind != y->kind || x->rows != y->rows || x->nonfinite != y->nonfinite ||
            x->enabled != y->enabled || x->side != y->side || (with_fed && x->fed != y->fed))
            return 0;
        if (memcmp(&x->gain, &y->gain, sizeof x->gain) != 0 ||
            memcmp(&x->set, &y->set, sizeof x->set) != 0 ||
            memcmp(&x->sigma, &y->sigma, sizeof x->sigma) != 0 ||
            memcmp(x->J, y->J, sizeof x->J) != 0 ||
            memcmp(x->error, y->error, sizeof x->error) != 0 ||
            memcmp(x->ff, y->ff, sizeof x->ff) != 0)
            return 0;
    }
    return 1;
}

static int fuzz_id(fuzz_input *in)
{
    uint8_t b = fuzz_byte(in);
    if (b == 255) return INT_MAX;
    if (b == 254) return INT_MIN;
    if (b == 253) return INT_MAX - (int)(fuzz_byte(in) % 16);
    return (int)(b % (SBIK_MAX_TASKS + 3)) - 1;
}

static void fuzz_vec(fuzz_input *in, int n, sbik_real *v)
{
    for (int i = 0; i < n; i++) v[i] = fuzz_real(in);
}

/* Settings from the bytes; qdmax and weight (SBIK_MAX_JOINTS values each)
 * are the caller's storage the speed limits and joint weights may point
 * at. */
static void fuzz_params(fuzz_input *in, sbik_settings *p, sbik_real *qdmax, sbik_real *weight)
{
    sbik_settings_default(p);
    uint8_t which = fuzz_byte(in);
    if (which & 1) p->eps = fuzz_real(in);
    if (which & 2) p->lambda_max = fuzz_real(in);
    if (which & 4) p->tol = fuzz_real(in);
    if (which & 8) p->vtol = fuzz_real(in);
    if (which & 16) p->tol = p->eps;
    if (which & 32) p->safety = (int)(fuzz_byte(in) % 3);
    if (which & 64) {
        fuzz_vec(in, SBIK_MAX_JOINTS, qdmax);
        p->qdmax = qdmax;
    }
    if (which & 128) {
        fuzz_vec(in, SBIK_MAX_JOINTS, weight);
        p->joint_weight = weight;
    }
}

/* A task spec from the bytes: mostly of a valid kind and rows. */
static void fuzz_spec(fuzz_input *in, sbik_task_spec *sp)
{
    uint8_t shape = fuzz_byte(in);
    sp->kind = shape & 1 ? SBIK_TASK_SET : SBIK_TASK_EQUALITY;
    if (shape == 255) sp->kind = (sbik_task_kind)(fuzz_byte(in) % 4);
    sp->rows = sp->kind == SBIK_TASK_SET && !(shape & 2)
                   ? 1
                   : (int)(fuzz_byte(in) % (SBIK_MAX_TASK_ROWS + 2));
    sp->gain = fuzz_real(in);
    sp->min = fuzz_real(in);
    sp->max = fuzz_real(in);
    sp->amin = fuzz_real(in);
    sp->amax = fuzz_real(in);
    sp->hyst = fuzz_real(in);
    if (fuzz_byte(in) & 1) { /* ordered, more often accepted */
        sp->min = -INFINITY;
        sp->max = INFINITY;
        sp->amax = sp->amin + 1;
    }
}

static void on_candidate(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                         uint32_t violated)
{
    (void)user;
    (void)mask;
    (void)norm;
    (void)violated;
    FUZZ_CHECK(n >= 1 && n <= SBIK_MAX_JOINTS && qdot != NULL);
    if (trace_mode == 2) {
        sbik_real v[SBIK_MAX_JOINTS * SBIK_MAX_TASK_ROWS] = {0}, e[SBIK_MAX_TASK_ROWS] = {0};
        sbik_settings p;
        sbik_settings_default(&p);
        FUZZ_CHECK(sbik_solver_feed(&solver, 0, v, e, NULL) == SBIK_ERR_STATE);
        FUZZ_CHECK(sbik_solver_configure(&solver, &p) == SBIK_ERR_STATE);
        const sbik_task_spec eq = {.kind = SBIK_TASK_EQUALITY, .rows = 1, .gain = 1};
        FUZZ_CHECK(sbik_solver_add_task(&solver, &eq, NULL) == SBIK_ERR_STATE);
        sbik_real inner[SBIK_MAX_JOINTS];
        FUZZ_CHECK(sbik_solver_step(&solver, 1, inner, NULL) == SBIK_ERR_STATE);
        FUZZ_CHECK(fuzz_all_zero(n, inner));
    } else if (trace_mode == 3 && !reinitialised) {
        reinitialised = 1;
        (void)sbik_solver_init(&solver, 1 + (int)(fuzz_byte(g_in) % SBIK_MAX_JOINTS), NULL);
    }
}

static void check_step(fuzz_input *in)
{
    sbik_real dt = fuzz_byte(in) < 200 ? SBIK_R(0.01) : fuzz_real(in);
    int n = test_joints(&solver);
    sbik_real qdot[SBIK_MAX_JOINTS + 4];
    for (int i = 0; i < SBIK_MAX_JOINTS + 4; i++) qdot[i] = 1234;
    sbik_report rep;
    reinitialised = 0;
    sbik_status st = sbik_solver_step(&solver, dt, qdot, fuzz_byte(in) & 1 ? &rep : NULL);
    for (int i = n; i < SBIK_MAX_JOINTS + 4; i++) FUZZ_CHECK(qdot[i] == 1234);
    if (SBIK_FAILED(st)) {
        FUZZ_CHECK(fuzz_all_zero(n, qdot));
        if (reinitialised)
            FUZZ_CHECK(st == SBIK_ERR_STATE);
        else
            FUZZ_CHECK(same_state(&before, &solver, 0));
    } else {
        FUZZ_CHECK(!reinitialised);
        FUZZ_CHECK(test_all_finite(n, qdot));
    }
}

/* Feed every task with data from the bytes (the common prelude of a step). */
static void feed_all(fuzz_input *in)
{
    int n = test_joints(&solver);
    for (int t = 0; t < test_tasks(&solver); t++) {
        sbik_real J[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS], e[SBIK_MAX_TASK_ROWS];
        const sbik_task_record *task = &sbik_solver_impl_of(&solver)->task[t];
        int rows = task->rows;
        fuzz_vec(in, rows * n, J);
        fuzz_vec(in, rows, e);
        if (task->kind == 0) {
            (void)sbik_solver_feed(&solver, t, J, e, NULL);
        } else {
            /* a moving environment's rate, now and then */
            sbik_real env = fuzz_byte(in) & 1 ? fuzz_real(in) : 0;
            (void)sbik_solver_feed(&solver, t, J, &e[0], env != 0 ? &env : NULL);
        }
    }
}

/* ---- the motion rules ---- */

/* Each joint of now on the way to zero from before: not larger, not of the
 * other sign. */
static int toward_zero(int n, const sbik_real *before, const sbik_real *now)
{
    for (int i = 0; i < n; i++) {
        if (!(fabs((double)now[i]) <= fabs((double)before[i]))) return 0;
        if ((double)now[i] * (double)before[i] < 0) return 0;
    }
    return 1;
}

static void check_brake(fuzz_input *in)
{
    sbik_real dt = fuzz_byte(in) < 200 ? SBIK_R(0.001) : fuzz_real(in);
    sbik_real qdot[SBIK_MAX_JOINTS + 4];
    sbik_solver_state was;
    int n = test_joints(&solver);
    int known = sbik_solver_get_state(&solver, &was) == SBIK_OK;
    for (int i = 0; i < SBIK_MAX_JOINTS + 4; i++) qdot[i] = 1234;
    sbik_status st = sbik_solver_brake(&solver, dt, qdot);
    for (int i = n; i < SBIK_MAX_JOINTS + 4; i++) FUZZ_CHECK(qdot[i] == 1234);
    if (SBIK_FAILED(st)) {
        if (known) FUZZ_CHECK(fuzz_all_zero(n, qdot));
        if (!known) FUZZ_CHECK(qdot[0] == 1234);
        FUZZ_CHECK(same_state(&before, &solver, 1));
        return;
    }
    FUZZ_CHECK(known && test_all_finite(n, qdot) && toward_zero(n, was.qdot, qdot));
}

static void motion_call(fuzz_input *in, uint8_t op)
{
    sbik_real v[SBIK_MAX_JOINTS];
    sbik_solver_state ms;
    sbik_status st = SBIK_OK;
    switch (op) {
    case 0: st = sbik_solver_enable_motion(&solver, NULL); break;
    case 1:
    case 2: {
        sbik_real w[SBIK_MAX_JOINTS];
        sbik_motion_settings m;
        sbik_motion_settings_default(&m);
        if (fuzz_byte(in) & 1) m.continuity = fuzz_real(in);
        fuzz_vec(in, SBIK_MAX_JOINTS, v);
        fuzz_vec(in, SBIK_MAX_JOINTS, w);
        uint8_t which = fuzz_byte(in);
        if (which & 1) m.qddmax = v;
        if (which & 2) m.qdddmax = w;
        st = sbik_solver_enable_motion(&solver, &m);
        break;
    }
    case 3:
        memset(&ms, 0, sizeof ms);
        if (sbik_solver_get_state(&solver, &ms) == SBIK_OK)
            FUZZ_CHECK(test_all_finite(test_joints(&solver), ms.qdot));
        if (fuzz_byte(in) & 1) {
            fuzz_vec(in, SBIK_MAX_JOINTS, ms.qdot);
        } else {
            for (int i = 0; i < SBIK_MAX_JOINTS; i++) ms.qdot[i] *= (sbik_real)(fuzz_byte(in) % 7);
        }
        memcpy(ms.qdot_before, ms.qdot, sizeof ms.qdot);
        if (fuzz_byte(in) & 1) fuzz_vec(in, SBIK_MAX_JOINTS, ms.qdot_before);
        ms.included = fuzz_u32(in) & (fuzz_byte(in) & 1 ? 0xFu : 0xFFFFFFFFu);
        ms.has_choice = (int)(fuzz_byte(in) % 3);
        st = sbik_solver_set_state(&solver, &ms);
        break;
    default: check_brake(in); return;
    }
    if (SBIK_FAILED(st)) FUZZ_CHECK(same_state(&before, &solver, 1));
}

/* ---- the chain ---- */

static sbik_chain chain;
static sbik_joint_spec joints[SBIK_MAX_JOINTS + 1];

static void fuzz_frame_spec(fuzz_input *in, sbik_frame_spec *f)
{
    memset(f, 0, sizeof *f);
    if (fuzz_byte(in) & 1) return;
    fuzz_vec(in, 3, f->xyz);
    fuzz_vec(in, 3, f->rpy);
}

static void chain_init_call(fuzz_input *in)
{
    sbik_chain_desc desc;
    int n = (int)(fuzz_byte(in) % (SBIK_MAX_JOINTS + 2));
    memset(&desc, 0, sizeof desc);
    for (int i = 0; i < n && i < SBIK_MAX_JOINTS; i++) {
        sbik_joint_spec *j = &joints[i];
        uint8_t how = fuzz_byte(in);
        sbik_joint_spec_default(j);
        j->type = (sbik_joint_type)(how & 1);
        j->form = (sbik_joint_form)((how >> 1) % 4);
        if (how & 8) { /* raw values, often refused */
            j->a = fuzz_real(in);
            j->alpha = fuzz_real(in);
            j->fixed = fuzz_real(in);
            j->offset = fuzz_real(in);
            fuzz_vec(in, 3, j->axis);
            j->qmin = fuzz_real(in);
            j->qmax = fuzz_real(in);
            j->qdmax = fuzz_real(in);
        } else { /* moderate ones, mostly accepted */
            j->a = (sbik_real)(fuzz_byte(in) % 9) / 10;
            j->alpha = (sbik_real)(fuzz_byte(in) % 7) - 3;
            j->fixed = (sbik_real)(fuzz_byte(in) % 5) / 10;
            j->axis[0] = (sbik_real)(fuzz_byte(in) % 3) - 1;
            if (how & 16) j->axis[1] = fuzz_real(in);
        }
        fuzz_frame_spec(in, &j->origin);
    }
    desc.n = n;
    desc.joint = fuzz_byte(in) == 255 ? NULL : joints;
    fuzz_frame_spec(in, &desc.base);
    fuzz_frame_spec(in, &desc.tool);
    sbik_status st = sbik_chain_init(&chain, &desc);
    FUZZ_CHECK(st == SBIK_OK || SBIK_FAILED(st));
    FUZZ_CHECK(sbik_chain_joints(&chain) == (st == SBIK_OK ? n : 0));
}

/* An exactly sized heap copy of count reals from the bytes (AddressSanitizer
 * sees a read past it), or NULL now and then. */
static sbik_real *heap_reals(fuzz_input *in, int count, int may_be_null)
{
    if (may_be_null && fuzz_byte(in) == 0) return NULL;
    sbik_real *v = malloc((size_t)count * sizeof *v);
    FUZZ_CHECK(v != NULL);
    fuzz_vec(in, count, v);
    return v;
}

static void chain_read_call(fuzz_input *in)
{
    int n = sbik_chain_joints(&chain), cols = n > 0 ? n : 1;
    int frame = (int)(fuzz_byte(in) % (SBIK_MAX_JOINTS + 4)) - 1;
    sbik_real *out = malloc((size_t)(6 * cols + 9 + 3 + 1) * sizeof(sbik_real));
    sbik_real *J = out, *R = out + 6 * cols, *p = R + 9, *sigma = p + 3;
    sbik_real *a = heap_reals(in, 3, 1), *b = heap_reals(in, 3, 1);
    sbik_capsule cap;
    sbik_sphere sphere;
    sbik_status st = SBIK_OK;
    int outputs = 0;
    FUZZ_CHECK(out != NULL);
    memset(&cap, 0, sizeof cap);
    cap.frame = frame;
    if (a) memcpy(cap.a, a, sizeof cap.a);
    if (b) memcpy(cap.b, b, sizeof cap.b);
    cap.radius = fuzz_real(in);
    memset(&sphere, 0, sizeof sphere);
    if (b) memcpy(sphere.centre, b, sizeof sphere.centre);
    sphere.radius = fuzz_real(in);
    if (a) memcpy(sphere.velocity, a, sizeof sphere.velocity);
    sbik_capsule other = cap; /* the self-clearance's second: b to the sphere's centre */
    other.frame = (int)(fuzz_byte(in) % (SBIK_MAX_JOINTS + 4)) - 1;
    memcpy(other.a, other.b, sizeof other.a);
    memcpy(other.b, sphere.centre, sizeof other.b);
    other.radius = sphere.radius;
    switch (fuzz_byte(in) % 10) {
    case 0: {
        sbik_real *q = heap_reals(in, cols, 1);
        st = sbik_chain_update(&chain, q);
        free(q);
        break;
    }
    case 1:
        st = sbik_chain_frame(&chain, frame, R, p);
        outputs = 12;
        if (st == SBIK_OK) FUZZ_CHECK(test_all_finite(9, R) && test_all_finite(3, p));
        break;
    case 2:
        st = sbik_chain_jacobian(&chain, frame, J);
        if (st == SBIK_OK) FUZZ_CHECK(test_all_finite(6 * n, J));
        break;
    case 3:
        st = a ? sbik_chain_point(&chain, frame, a, p, J) : SBIK_ERR_NULL;
        if (st == SBIK_OK) FUZZ_CHECK(test_all_finite(3, p) && test_all_finite(3 * n, J));
        break;
    case 4:
        st = sbik_chain_eval_pointing(&chain, frame, a, b, sigma, J);
        if (st == SBIK_OK) FUZZ_CHECK(test_all_finite(1, sigma) && test_all_finite(n, J));
        break;
    case 5: {
        int rate = fuzz_byte(in) & 1; /* the sphere's own rate into p[0] */
        st = sbik_chain_eval_clearance(&chain, &cap, &sphere, sigma, J, rate ? p : NULL);
        if (st == SBIK_OK)
            FUZZ_CHECK(test_all_finite(1, sigma) && test_all_finite(n, J) &&
                       (!rate || test_all_finite(1, p)));
        break;
    }
    case 6:
        st = sbik_chain_eval_height(&chain, &cap, a, sigma, J);
        if (st == SBIK_OK) FUZZ_CHECK(test_all_finite(1, sigma) && test_all_finite(n, J));
        break;
    case 7: {
        sbik_real *Rd = heap_reals(in, 9, 0), *Rr = heap_reals(in, 9, 0);
        sbik_rotation_error(Rd, Rr, p);
        if (test_all_finite(9, Rd) && test_all_finite(9, Rr)) {
            double len = sqrt((double)p[0] * (double)p[0] + (double)p[1] * (double)p[1] +
                              (double)p[2] * (double)p[2]);
            FUZZ_CHECK(test_all_finite(3, p) && len <= 3.1416);
        }
        free(Rd);
        free(Rr);
        break;
    }
    case 8: {
        int want_J = fuzz_byte(in) & 1;
        st = sbik_chain_eval_self_clearance(&chain, &cap, &other, sigma, want_J ? J : NULL);
        if (st == SBIK_OK)
            FUZZ_CHECK(test_all_finite(1, sigma) && (!want_J || test_all_finite(n, J)));
        break;
    }
    default: st = sbik_chain_limits(&chain, J, J + cols, J + 2 * cols); break;
    }
    (void)outputs;
    FUZZ_CHECK(st == SBIK_OK || SBIK_FAILED(st));
    free(out);
    free(a);
    free(b);
}

/* A chain feed into the fuzzed solver: whatever the ids, rows and
 * arguments, a status and nothing read or written outside the arrays. */
static sbik_status chain_feed_call(fuzz_input *in, int *keeps_data)
{
    int id = fuzz_id(in), frame = (int)(fuzz_byte(in) % (SBIK_MAX_JOINTS + 4)) - 1;
    int n = sbik_chain_joints(&chain);
    sbik_real *p3 = heap_reals(in, 3, 1), *v3 = heap_reals(in, 3, 1), *R = heap_reals(in, 9, 1);
    sbik_real *six = heap_reals(in, 6, 1), *qr = heap_reals(in, n > 0 ? n : 1, 1);
    sbik_capsule cap;
    sbik_sphere sphere;
    sbik_status st;
    memset(&cap, 0, sizeof cap);
    memset(&sphere, 0, sizeof sphere);
    cap.frame = frame;
    cap.b[2] = (sbik_real)(fuzz_byte(in) % 4) / 10;
    cap.radius = fuzz_byte(in) & 1 ? fuzz_real(in) : SBIK_R(0.05);
    if (v3) memcpy(sphere.centre, v3, sizeof sphere.centre);
    sphere.radius = fuzz_byte(in) & 1 ? fuzz_real(in) : SBIK_R(0.1);
    if (p3 && fuzz_byte(in) & 1) memcpy(sphere.velocity, p3, sizeof sphere.velocity);
    *keeps_data = 1; /* the solver's feed may record NaN/Inf/range data */
    sbik_capsule other = cap;
    other.frame = (int)(fuzz_byte(in) % (SBIK_MAX_JOINTS + 4)) - 1;
    if (p3) memcpy(other.a, p3, sizeof other.a);
    switch (fuzz_byte(in) % 9) {
    case 0:
        st = sbik_chain_feed_position(&solver, id, &chain, frame, p3, fuzz_byte(in) % 9u, v3, p3);
        break;
    case 1: st = sbik_chain_feed_orientation(&solver, id, &chain, frame, R, v3); break;
    case 2: st = sbik_chain_feed_pose(&solver, id, &chain, frame, p3, R, six); break;
    case 3: st = sbik_chain_feed_pointing(&solver, id, &chain, frame, p3, v3); break;
    case 4: st = sbik_chain_feed_clearance(&solver, id, &chain, &cap, &sphere); break;
    case 5: st = sbik_chain_feed_height(&solver, id, &chain, &cap, v3); break;
    case 6: st = sbik_chain_feed_posture(&solver, id, &chain, fuzz_u32(in), qr); break;
    case 7: st = sbik_chain_feed_self_clearance(&solver, id, &chain, &cap, &other); break;
    default:
        *keeps_data = 0;
        st = sbik_chain_add_joint_limits(&solver, &chain, fuzz_real(in), fuzz_real(in),
                                         fuzz_real(in), NULL);
        break;
    }
    free(p3);
    free(v3);
    free(R);
    free(six);
    free(qr);
    return st;
}

/* ---- the controller and the runner, on virtual time ---- */

static sbik_controller ctl;
static sbik_rate rate;
static fuzz_input *ctl_in;
static sbik_real last_command[SBIK_MAX_JOINTS];
static sbik_real committed[SBIK_MAX_JOINTS]; /* the solver's command before the cycle */
static int have_committed, actuations, stops_before;
static uint64_t compute_ns;

static sbik_status ctl_update(void *user, sbik_solver *s, const sbik_real *q,
                              const sbik_rate_tick *tick)
{
    (void)user;
    (void)q;
    (void)tick;
    FUZZ_CHECK(s == &solver);
    sbik_port_virtual_advance_ns(compute_ns * (uint64_t)(fuzz_byte(ctl_in) % 4));
    if (fuzz_byte(ctl_in) == 7) return SBIK_ERR_MISSING_DATA;
    feed_all(ctl_in);
    return SBIK_OK;
}

/* What was actuated: finite, and on a stop (a failed cycle, the watchdog's
 * ramp) zero or on the way to zero from the solver's previous command. */
static void ctl_actuate(void *user, int n, const sbik_real *q_des, const sbik_real *qdot)
{
    (void)user;
    FUZZ_CHECK(n == test_controller_info(&ctl).n && test_all_finite(n, q_des) &&
               test_all_finite(n, qdot));
    /* inside the watchdog's stop (its count went up during this run) every
     * period is zero or on the way to zero from the one before */
    if (test_controller_info(&ctl).safe_stops > stops_before && actuations > 0)
        FUZZ_CHECK(fuzz_all_zero(n, qdot) || toward_zero(n, last_command, qdot));
    memcpy(last_command, qdot, (size_t)n * sizeof *qdot);
    actuations++;
}

static void note_committed(void)
{
    sbik_solver_state ms;
    have_committed = test_joints(&solver) == test_controller_info(&ctl).n &&
                     sbik_solver_get_state(&solver, &ms) == SBIK_OK;
    if (have_committed) memcpy(committed, ms.qdot, sizeof committed);
}

static void check_stop_command(void)
{
    if (have_committed)
        FUZZ_CHECK(toward_zero(test_controller_info(&ctl).n, committed, last_command));
    else
        FUZZ_CHECK(fuzz_all_zero(test_controller_info(&ctl).n, last_command));
}

static void controller_call(fuzz_input *in)
{
    ctl_in = in;
    uint8_t what = fuzz_byte(in) % 4;
    sbik_controller_info info;
    if (what == 0 || sbik_controller_get_info(&ctl, &info) != SBIK_OK) {
        sbik_real q0[SBIK_MAX_JOINTS] = {0};
        sbik_real dt = fuzz_byte(in) < 200 ? SBIK_R(0.001) : fuzz_real(in);
        if (fuzz_byte(in) & 1) fuzz_vec(in, SBIK_MAX_JOINTS, q0);
        sbik_status st = sbik_controller_init(&ctl, &solver, q0, dt, ctl_update, ctl_actuate, NULL);
        FUZZ_CHECK(st == SBIK_OK || SBIK_FAILED(st));
        return;
    }
    compute_ns = (uint64_t)(fuzz_byte(in) % 5) * 400000u;
    if (what == 1) {
        sbik_rate_tick tick;
        memset(&tick, 0, sizeof tick);
        note_committed();
        actuations = 0;
        sbik_status st = sbik_controller_cycle(&ctl, &tick);
        if (st == SBIK_ERR_CONFIG || (st == SBIK_ERR_STATE && actuations == 0)) return;
        FUZZ_CHECK(actuations == 1);
        if (SBIK_FAILED(st)) check_stop_command();
    } else if (what == 2) {
        sbik_real q[SBIK_MAX_JOINTS], qd[SBIK_MAX_JOINTS];
        fuzz_vec(in, SBIK_MAX_JOINTS, q);
        fuzz_vec(in, SBIK_MAX_JOINTS, qd);
        (void)sbik_controller_resync(&ctl, fuzz_byte(in) & 1 ? q : NULL,
                                     fuzz_byte(in) & 1 ? qd : NULL);
        note_committed();
        actuations = 0;
        sbik_status st = sbik_controller_safe_stop(&ctl);
        FUZZ_CHECK((st == SBIK_OK) == (actuations == 1));
        if (actuations) check_stop_command();
    } else {
        sbik_rate_config cfg = {(uint64_t)(fuzz_byte(in) % 4 + 1) * 500000u,
                                (sbik_overrun_policy)(fuzz_byte(in) % 2),
                                (uint32_t)(fuzz_byte(in) % 4)};
        if (fuzz_byte(in) == 9)
            sbik_port_virtual_set_ns(UINT64_MAX - (uint64_t)fuzz_byte(in) * cfg.period_ns);
        if (sbik_rate_init(&rate, &cfg) != SBIK_OK) return;
        stops_before = test_controller_info(&ctl).safe_stops;
        actuations = 0;
        sbik_status st = sbik_controller_run(&ctl, &rate, 1 + fuzz_byte(in) % 16u);
        FUZZ_CHECK(st == SBIK_OK || st == SBIK_WARN_STOP_CUT || SBIK_FAILED(st));
        if (st == SBIK_WARN_STOP_CUT ||
            (st == SBIK_OK && test_controller_info(&ctl).safe_stops > 0 && actuations > 0))
            FUZZ_CHECK(test_all_finite(test_controller_info(&ctl).n, last_command));
        if (st == SBIK_WARN_STOP_CUT)
            FUZZ_CHECK(fuzz_all_zero(test_controller_info(&ctl).n, last_command));
    }
}

static void one_call(fuzz_input *in)
{
    sbik_real a[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS], b[SBIK_MAX_JOINTS], c[SBIK_MAX_TASK_ROWS];
    sbik_real rate[SBIK_MAX_TASK_ROWS];
    sbik_settings p;
    sbik_task_spec sp;
    sbik_status st = SBIK_OK;
    int keeps_data_on_refusal = 0; /* a feed: NaN/Inf/range data is recorded */
    uint8_t op = fuzz_byte(in) % 28;
    memcpy(&before, &solver, sizeof solver);
    switch (op) {
    case 0:
        fuzz_params(in, &p, b, a);
        st = sbik_solver_init(&solver, (int)(fuzz_byte(in) % (SBIK_MAX_JOINTS + 2)),
                              fuzz_byte(in) & 1 ? &p : NULL);
        break;
    case 1:
        fuzz_params(in, &p, b, a);
        st = sbik_solver_configure(&solver, &p);
        break;
    case 2:
    case 3:
        fuzz_spec(in, &sp);
        st = sbik_solver_add_task(&solver, &sp, NULL);
        break;
    case 4:
        fuzz_vec(in, SBIK_MAX_JOINTS, a);
        fuzz_vec(in, SBIK_MAX_JOINTS, b);
        st = sbik_solver_add_joint_limits(&solver, a, b, fuzz_real(in), fuzz_real(in),
                                          fuzz_real(in), NULL);
        break;
    case 5:
        fuzz_spec(in, &sp);
        st = sbik_solver_set_task(&solver, fuzz_id(in), &sp);
        break;
    case 6: st = sbik_solver_enable_task(&solver, fuzz_id(in), (int)(fuzz_byte(in) % 3)); break;
    case 7:
        st = sbik_solver_enable_method(
            &solver, &(sbik_method_settings){.method = (sbik_method)(fuzz_byte(in) % 3)});
        break;
    case 8: st = test_set_side(&solver, fuzz_id(in), (int)(fuzz_byte(in) % 5) - 2); break;
    case 9:
        trace_mode = fuzz_byte(in) % 4;
        st = sbik_solver_set_trace(&solver, trace_mode ? on_candidate : NULL, NULL);
        break;
    case 10:
        fuzz_vec(in, SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS, a);
        fuzz_vec(in, SBIK_MAX_TASK_ROWS, c);
        st = sbik_solver_feed(&solver, fuzz_id(in), a, c, fuzz_byte(in) & 1 ? c : NULL);
        keeps_data_on_refusal = 1;
        break;
    case 11: /* a set-based task's feed (storage for the largest task all the same) */
        fuzz_vec(in, SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS, a);
        fuzz_vec(in, SBIK_MAX_TASK_ROWS, c);
        /* a rate (sigma_dot_env, or an equality task's feed-forward: rows
         * values) from the bytes, now and then */
        fuzz_vec(in, SBIK_MAX_TASK_ROWS, rate);
        st = sbik_solver_feed(&solver, fuzz_id(in), a, c, fuzz_byte(in) & 1 ? rate : NULL);
        keeps_data_on_refusal = 1;
        break;
    case 12:
        fuzz_vec(in, SBIK_MAX_JOINTS, b);
        st = sbik_solver_feed_joint_limits(&solver, fuzz_id(in), b);
        keeps_data_on_refusal = 1;
        break;
    case 13: {
        sbik_warm_settings ws = {(int)(fuzz_byte(in) % 6) - 1};
        st = sbik_solver_enable_warm_start(&solver, fuzz_byte(in) & 1 ? &ws : NULL);
        break;
    }
    case 14:
        feed_all(in);
        memcpy(&before, &solver, sizeof solver);
        check_step(in);
        return;
    case 15: check_step(in); return;
    case 16:
    case 17:
    case 18:
    case 19:
    case 20: motion_call(in, (uint8_t)(op - 16)); return;
    case 21: chain_init_call(in); return;
    case 22:
    case 23: chain_read_call(in); return;
    case 24: st = chain_feed_call(in, &keeps_data_on_refusal); break;
    default: controller_call(in); return;
    }
    if (!SBIK_FAILED(st)) return;
    if (keeps_data_on_refusal && (st == SBIK_ERR_NONFINITE || st == SBIK_ERR_RANGE)) return;
    FUZZ_CHECK(same_state(&before, &solver, 1));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    g_in = &in;
    trace_mode = 0;
    sbik_port_virtual_set_ns(1000000u);
    memset(&solver, 0, sizeof solver);
    memset(&chain, 0, sizeof chain);
    memset(&ctl, 0, sizeof ctl);
    memset(&rate, 0, sizeof rate);
    for (int calls = 0; calls < 64 && in.at < in.size; calls++) one_call(&in);
    return 0;
}
