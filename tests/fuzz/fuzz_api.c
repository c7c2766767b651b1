/*
 * fuzz_api.c - sequences of solver calls with the arguments the bytes
 * spell (ids from -1 to past the last task and INT_MIN/INT_MAX, sizes past
 * the caps, any double: NaN, Inf, denormals, 1e308, the range's edges),
 * including trace callbacks that call back into the solver. Promises
 * checked after every call:
 *   - a step returns a finite qdot with a non-error status, or an error
 *     with qdot = 0, and writes nothing past n;
 *   - a refused call changes nothing (a refused step: nothing but the fed
 *     flags; a feed refused for its data NaN/Inf/range records that data,
 *     as documented, so only its other refusals are held to this);
 *   - calls from inside the trace are refused (init ends the step).
 */
#include <limits.h>
#include "fuzz_check.h"
#include "solver_internal.h" /* the state a refused call must not change */

static sbik_solver solver, before;
static fuzz_input *g_in;
static int trace_mode; /* 0 none, 1 counts, 2 calls back, 3 re-inits */
static int reinitialised;

/* The solver's state: everything but the step scratch; fed flags optional. */
static int same_state(const sbik_solver *ha, const sbik_solver *hb, int with_fed)
{
    const sbik_solver_impl *a = sbik_solver_impl_of_const(ha), *b = sbik_solver_impl_of_const(hb);
    if (a->abi_state != b->abi_state) return 0;
    if (a->n != b->n || a->ntasks != b->ntasks || a->method != b->method ||
        a->safety != b->safety || a->has_speed_limits != b->has_speed_limits ||
        a->trace != b->trace || a->trace_user != b->trace_user || a->stepping != b->stepping)
        return 0;
    if (memcmp(&a->params, &b->params, sizeof a->params) != 0) return 0;
    if (memcmp(a->qdmax, b->qdmax, sizeof a->qdmax) != 0) return 0;
    for (int t = 0; t < SBIK_MAX_TASKS; t++) {
        const sbik_task_record *x = &a->task[t], *y = &b->task[t];
        if (x->kind != y->kind || x->rows != y->rows || x->nonfinite != y->nonfinite ||
            x->side != y->side || (with_fed && x->fed != y->fed))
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

static void fuzz_params(fuzz_input *in, sbik_params *p)
{
    sbik_params_default(p);
    uint8_t which = fuzz_byte(in);
    if (which & 1) p->eps = fuzz_real(in);
    if (which & 2) p->lambda_max = fuzz_real(in);
    if (which & 4) p->tol = fuzz_real(in);
    if (which & 8) p->vtol = fuzz_real(in);
    if (which & 16) p->tol = p->eps;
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
        sbik_params p;
        sbik_params_default(&p);
        FUZZ_CHECK(sbik_solver_feed_equality(&solver, 0, v, e, NULL) == SBIK_ERR_STATE);
        FUZZ_CHECK(sbik_solver_set_params(&solver, &p) == SBIK_ERR_STATE);
        FUZZ_CHECK(sbik_solver_add_equality(&solver, 1, 1, NULL) == SBIK_ERR_STATE);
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
    int n = sbik_solver_joints(&solver);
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
    int n = sbik_solver_joints(&solver);
    for (int t = 0; t < sbik_solver_tasks(&solver); t++) {
        sbik_real J[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS], e[SBIK_MAX_TASK_ROWS];
        const sbik_task_record *task = &sbik_solver_impl_of(&solver)->task[t];
        int rows = task->rows;
        fuzz_vec(in, rows * n, J);
        fuzz_vec(in, rows, e);
        if (task->kind == 0)
            (void)sbik_solver_feed_equality(&solver, t, J, e, NULL);
        else
            (void)sbik_solver_feed_set(&solver, t, J, e[0]);
    }
}

static void one_call(fuzz_input *in)
{
    sbik_real a[SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS], b[SBIK_MAX_JOINTS], c[SBIK_MAX_TASK_ROWS];
    sbik_params p;
    sbik_set_spec sp;
    sbik_status st = SBIK_OK;
    int keeps_data_on_refusal = 0; /* a feed: NaN/Inf/range data is recorded */
    uint8_t op = fuzz_byte(in) % 16;
    memcpy(&before, &solver, sizeof solver);
    switch (op) {
    case 0:
        fuzz_params(in, &p);
        st = sbik_solver_init(&solver, (int)(fuzz_byte(in) % (SBIK_MAX_JOINTS + 2)),
                              fuzz_byte(in) & 1 ? &p : NULL);
        break;
    case 1:
        fuzz_params(in, &p);
        st = sbik_solver_set_params(&solver, &p);
        break;
    case 2:
        st = sbik_solver_add_equality(&solver, (int)(fuzz_byte(in) % (SBIK_MAX_TASK_ROWS + 2)),
                                      fuzz_real(in), NULL);
        break;
    case 3:
        sp.min = fuzz_real(in);
        sp.max = fuzz_real(in);
        sp.amin = fuzz_real(in);
        sp.amax = fuzz_real(in);
        sp.gain = fuzz_real(in);
        sp.hyst = fuzz_real(in);
        if (fuzz_byte(in) & 1) { /* ordered, more often accepted */
            sp.min = -INFINITY;
            sp.max = INFINITY;
            sp.amax = sp.amin + 1;
        }
        st = sbik_solver_add_set(&solver, &sp, NULL);
        break;
    case 4:
        fuzz_vec(in, SBIK_MAX_JOINTS, a);
        fuzz_vec(in, SBIK_MAX_JOINTS, b);
        st = sbik_solver_add_joint_limits(&solver, a, b, fuzz_real(in), fuzz_real(in),
                                          fuzz_real(in), NULL);
        break;
    case 5: st = sbik_solver_set_safety(&solver, (int)(fuzz_byte(in) % 3)); break;
    case 6:
        fuzz_vec(in, SBIK_MAX_JOINTS, b);
        st = sbik_solver_set_speed_limits(&solver, fuzz_byte(in) & 1 ? b : NULL);
        break;
    case 7: st = sbik_solver_set_method(&solver, (sbik_method)(fuzz_byte(in) % 3)); break;
    case 8: st = sbik_solver_set_side(&solver, fuzz_id(in), (int)(fuzz_byte(in) % 5) - 2); break;
    case 9:
        trace_mode = fuzz_byte(in) % 4;
        st = sbik_solver_set_trace(&solver, trace_mode ? on_candidate : NULL, NULL);
        break;
    case 10:
        fuzz_vec(in, SBIK_MAX_TASK_ROWS * SBIK_MAX_JOINTS, a);
        fuzz_vec(in, SBIK_MAX_TASK_ROWS, c);
        st = sbik_solver_feed_equality(&solver, fuzz_id(in), a, c, fuzz_byte(in) & 1 ? c : NULL);
        keeps_data_on_refusal = 1;
        break;
    case 11:
        fuzz_vec(in, SBIK_MAX_JOINTS, b);
        st = sbik_solver_feed_set(&solver, fuzz_id(in), b, fuzz_real(in));
        keeps_data_on_refusal = 1;
        break;
    case 12:
        fuzz_vec(in, SBIK_MAX_JOINTS, b);
        st = sbik_solver_feed_joint_limits(&solver, fuzz_id(in), b);
        keeps_data_on_refusal = 1;
        break;
    case 13: st = sbik_solver_reset_sides(&solver); break;
    case 14:
        feed_all(in);
        memcpy(&before, &solver, sizeof solver);
        check_step(in);
        return;
    default: check_step(in); return;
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
    memset(&solver, 0, sizeof solver);
    for (int calls = 0; calls < 64 && in.at < in.size; calls++) one_call(&in);
    return 0;
}
