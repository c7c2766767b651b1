/* clutter_run.c - record a clutter run, write its CSV, summarise it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "clutter_run.h"
#include "csv.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

sbik_status clutter_run(gym_mode mode, long steps, clutter_trace *tr)
{
    return clutter_run_with(mode, steps, NULL, tr);
}

sbik_status clutter_run_with(gym_mode mode, long steps, const sbik_method_settings *method,
                             clutter_trace *tr)
{
    sbik_solver *s = malloc(sizeof *s);
    sbik_chain *c = malloc(sizeof *c);
    sbik_real q[CLUTTER_DOF];
    memset(tr, 0, sizeof *tr);
    tr->row = calloc((size_t)(steps + 1), sizeof *tr->row);
    sbik_status st = s && c && tr->row ? clutter_setup(&tr->world, c, s, mode) : SBIK_ERR_SIZE;
    if (!SBIK_FAILED(st) && method) {
        st = sbik_solver_enable_method(s, method);
        tr->has_method = 1;
        tr->method = *method;
    }
    if (SBIK_FAILED(st)) {
        free(tr->row);
        tr->row = NULL;
        free(s);
        free(c);
        return st;
    }
    tr->rows = steps + 1;
    clutter_initial_q(&tr->world, q);
    for (long k = 0; k <= steps; k++) {
        clutter_row *r = &tr->row[k];
        sbik_report rep;
        memset(&rep, 0, sizeof rep);
        r->t = clutter_time(k);
        memcpy(r->q, q, sizeof q);
        (void)clutter_observe(&tr->world, c, q, r->t, &r->st);
        r->status = clutter_period(&tr->world, c, s, q, k, r->qd, &rep);
        r->active = rep.active;
        r->included = SBIK_FAILED(r->status) ? 0 : rep.included;
        r->violated = SBIK_FAILED(r->status) ? 0 : rep.violated;
        r->lost = SBIK_FAILED(r->status) ? 0 : rep.lost;
        r->candidates = rep.candidates;
        r->saturated = rep.saturated;
        r->searched = rep.searched;
        r->budget_hit = rep.budget_hit;
        r->alpha = SBIK_FAILED(r->status) ? 0 : rep.alpha;
        sbik_integrate(CLUTTER_DOF, CLUTTER_DT, r->qd, q);
    }
    free(s);
    free(c);
    return SBIK_OK;
}

void clutter_trace_free(clutter_trace *tr)
{
    free(tr->row);
    tr->row = NULL;
    tr->rows = 0;
}

static int clutter_csv_row(FILE *f, const void *trace, long k)
{
    const clutter_row *r = &((const clutter_trace *)trace)->row[k];
    const sbik_real bounds[3] = {r->st.dist, r->st.gap[0], r->st.cone};
    gym_csv_joints(f, r->t, CLUTTER_DOF, r->q, r->qd);
    gym_csv_values(f, 3, r->st.p);
    gym_csv_values(f, 3, r->st.des.p);
    gym_csv_values(f, 3, bounds);
    return gym_csv_masks(f, r->active, r->included);
}

int clutter_write_csv(FILE *f, const clutter_trace *tr)
{
    return gym_csv_write(f, CLUTTER_CSV_HEADER, tr->rows, clutter_csv_row, tr);
}

static long settle_end(void)
{
    return CLUTTER_K_TIGHTEN + (long)((double)CLUTTER_CONE_SETTLE / (double)CLUTTER_DT + 0.5);
}

/* The bounds row k is held to (clutter_row_keeps). */
static void bounds_in_force(const clutter_world *w, long k, int task, sbik_real *lo, sbik_real *hi)
{
    sbik_real alo, ahi;
    clutter_task_bounds(w, k, task, lo, hi, &alo, &ahi);
    if (task == CLUTTER_TASK_CONE && k >= CLUTTER_K_TIGHTEN && k < settle_end()) *hi = w->cone_max;
}

int clutter_row_keeps(const clutter_world *w, const clutter_row *r, long k, int task)
{
    sbik_real lo, hi, sg = clutter_sigma(&r->st, r->q, task);
    bounds_in_force(w, k, task, &lo, &hi);
    return sg >= lo && sg <= hi;
}

void clutter_summarize(const clutter_trace *tr, clutter_summary *sum)
{
    const clutter_world *w = &tr->world;
    double err2 = 0, cand = 0;
    long run = 0, run_start = 0, best_run = 0;
    memset(sum, 0, sizeof *sum);
    for (int i = 0; i < CLUTTER_SET_TASKS; i++) sum->margin[i] = INFINITY;
    sum->alpha_min = 1;
    sum->cone_met_t = -1;
    for (long k = 0; k < tr->rows; k++) {
        const clutter_row *r = &tr->row[k];
        double e2 = 0;
        for (int i = 0; i < 3; i++) {
            double d = (double)(r->st.des.p[i] - r->st.p[i]);
            e2 += d * d;
        }
        err2 += e2;
        if (sqrt(e2) > sum->err_max) sum->err_max = sqrt(e2);
        if (clutter_orientation_on(k) && (double)r->st.rot_err > sum->rot_err_max)
            sum->rot_err_max = (double)r->st.rot_err;
        for (int i = 0; i < CLUTTER_DOF; i++) {
            double v = fabs((double)r->qd[i]) / (double)w->arm.qdmax[i];
            if (v > sum->speed_ratio_max) sum->speed_ratio_max = v;
        }
        for (int i = 0; i < CLUTTER_SET_TASKS; i++) {
            sbik_real lo, hi, sg = clutter_sigma(&r->st, r->q, i);
            bounds_in_force(w, k, i, &lo, &hi);
            double m = fmin((double)(sg - lo), (double)(hi - sg));
            if (m < sum->margin[i]) {
                sum->margin[i] = m;
                sum->margin_t[i] = (double)r->t;
            }
            if (r->active & (1u << i)) sum->active_rows[i]++;
            if (r->included & (1u << i)) sum->chosen_rows[i]++;
            if (!clutter_row_keeps(w, r, k, i)) sum->violations[i]++;
        }
        int na = __builtin_popcount(r->active & CLUTTER_SET_MASK);
        if (na > sum->active_max) {
            sum->active_max = na;
            sum->active_max_t = (double)r->t;
            sum->active_max_rows = 0;
        }
        if (na == sum->active_max) sum->active_max_rows++;
        if (na >= 5) {
            sum->rows_five++;
            if (run++ == 0) run_start = k;
            if (run > best_run) {
                best_run = run;
                sum->five_from = (double)tr->row[run_start].t;
                sum->five_to = (double)r->t;
            }
        } else {
            run = 0;
        }
        if (r->saturated) sum->saturated_rows++;
        if (k == CLUTTER_K_TIGHTEN) sum->cone_at_tighten = (double)r->st.cone * RAD2DEG;
        if (k >= CLUTTER_K_TIGHTEN) {
            if (r->st.cone > w->cone_tight)
                sum->cone_met_t = -1;
            else if (sum->cone_met_t < 0)
                sum->cone_met_t = (double)r->t;
        }
        if ((double)r->alpha < sum->alpha_min) sum->alpha_min = (double)r->alpha;
        cand += r->candidates;
        if (r->candidates > sum->candidates_max) sum->candidates_max = r->candidates;
        sum->searched_rows += r->searched;
        sum->budget_rows += r->searched && r->budget_hit;
        if (SBIK_FAILED(r->status))
            sum->bad_steps++;
        else if (r->status != SBIK_OK)
            sum->warn_steps++;
    }
    sum->all_ok = sum->bad_steps == 0 && sum->speed_ratio_max <= 1 + 1e-6;
    for (int i = 0; i < CLUTTER_SET_TASKS; i++)
        if (sum->violations[i]) sum->all_ok = 0;
    if (tr->rows > 0) {
        sum->err_rms = sqrt(err2 / (double)tr->rows);
        sum->candidates_mean = cand / (double)tr->rows;
    }
}

int clutter_print_summary(FILE *f, const clutter_trace *tr, const clutter_summary *sum)
{
    const clutter_world *w = &tr->world;
    fprintf(f, "sbik-gym: scenario clutter, mode %s, %ld rows (%.3f s, dt %g s), K = %d\n",
            gym_mode_name(w->mode), tr->rows, tr->rows > 0 ? (double)tr->row[tr->rows - 1].t : 0.0,
            (double)CLUTTER_DT, SBIK_MAX_ENUMERATED);
    if (tr->has_method) gym_print_method(f, &tr->method);
    fprintf(f,
            "  active set-based    max %d (%ld rows, the first at t = %.3f s); %ld rows with 5 or"
            " more, longest stretch %.3f-%.3f s\n",
            sum->active_max, sum->active_max_rows, sum->active_max_t, sum->rows_five,
            sum->five_from, sum->five_to);
    fprintf(f, "                      %ld rows with more than K active (the rest forced in)\n",
            sum->saturated_rows);
    fprintf(f,
            "  cone                %.2f deg at the tightening (t = %.3f s), under %.0f deg"
            " from t = %.3f s (documented: within %.2f s)\n",
            sum->cone_at_tighten, (double)CLUTTER_K_TIGHTEN * (double)CLUTTER_DT,
            (double)w->cone_tight * RAD2DEG, sum->cone_met_t, (double)CLUTTER_CONE_SETTLE);
    fprintf(f, "  orientation         off %.3f-%.3f s; max error while on %.3f deg\n",
            (double)CLUTTER_K_ORIENT_OFF * (double)CLUTTER_DT,
            (double)CLUTTER_K_ORIENT_ON * (double)CLUTTER_DT, sum->rot_err_max * RAD2DEG);
    fprintf(f, "  tracking error      rms %.3f mm, max %.3f mm\n", sum->err_rms * 1e3,
            sum->err_max * 1e3);
    fprintf(f, "  joint speed         max %.3f of its limit\n", sum->speed_ratio_max);
    fprintf(f, "  step safety         alpha min %.4f\n", sum->alpha_min);
    fprintf(f, "  candidates/step     mean %.3f, max %d\n", sum->candidates_mean,
            sum->candidates_max);
    if (tr->has_method && tr->method.search == SBIK_SEARCH_BOUNDED)
        fprintf(f,
                "  bounded search      %ld rows searched (more than %d active), %ld of them"
                " stopped at the budget\n",
                sum->searched_rows, tr->method.search_above, sum->budget_rows);
    fprintf(f, "  set-based tasks     %-12s %8s %8s %10s %9s %10s\n", "task", "active", "chosen",
            "margin", "at (s)", "violated");
    for (int i = 0; i < CLUTTER_SET_TASKS; i++)
        fprintf(f, "                      %-12s %8ld %8ld %10.4f %9.3f %10ld\n",
                clutter_task_name(i), sum->active_rows[i], sum->chosen_rows[i], sum->margin[i],
                sum->margin_t[i], sum->violations[i]);
    fprintf(f, "  solver              %ld failed steps, %ld with warnings\n", sum->bad_steps,
            sum->warn_steps);
    fprintf(f, "  every bound kept    %s\n", sum->all_ok ? "yes" : "NO");
    return ferror(f) ? -1 : 0;
}
