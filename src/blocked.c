/*
 * blocked.c - the blocked stage (sbik_solver_enable_blocked, reference
 * §12): after the shape stage, for every equality task of the step, the
 * share of its reference sigma_dot_ref that the included set-based tasks
 * above it and step safety's scale remove, which task removes it, and
 * whether its error has stalled. It only reads the step (the command is
 * the same with it on or off), and keeps one progress watch per task. The
 * step reaches it only through the pointer the enable call installs
 * (sbik_solver_impl.blocked_report).
 */
#include <limits.h>
#include <string.h>
#include "solver_internal.h"
#include "check.h"
#include "real_math.h"
#include "vec.h"

/* The scratch lives in the union with the methods' (the enumeration is
 * over when the stage runs): SBIK_SOLVER_SIZE counts the larger. */

/* What took a joint direction (taken_by), when no set-based task did: an
 * equality task above. */
#define BY_EQUALITY (-1)

/* The vector kernels out of line: the stage runs a few times a step at
 * most, and inlined at every use they took 7 KB of M4F flash (vec.h's
 * forms are tuned for the walk). */
static SBIK_NOINLINE sbik_real dot(int n, const sbik_real *x, const sbik_real *y)
{
    return sbik_vdot(n, x, y);
}
static SBIK_NOINLINE sbik_real norm(int n, const sbik_real *x)
{
    return sbik_vnorm(n, x, NULL);
}

/* Below it (times a scale) a vector's part outside a basis is rounding. */
static sbik_real dependent(void)
{
    return sbik_sqrt(SBIK_REAL_EPSILON);
}

/* v (len values, overwritten) made orthogonal to the count orthonormal
 * vectors of basis and appended to it, normalised, when what is left is
 * above dependent() * scale (else it lies in the basis to the rounding);
 * 1 when appended. Two Gram-Schmidt passes: the second takes off what the
 * first's rounding left ("twice is enough"). coef (NULL: not wanted)
 * receives v's coordinates along the basis and, at [count], what is left. */
static int append_orthonormal(int len, sbik_real *basis, int count, sbik_real *v, sbik_real scale,
                              sbik_real *coef)
{
    if (count >= len) return 0;
    if (coef) memset(coef, 0, (size_t)(count + 1) * sizeof *coef);
    for (int pass = 0; pass < 2; pass++) {
        for (int k = 0; k < count; k++) {
            const sbik_real *b = basis + k * len;
            sbik_real c = dot(len, b, v);
            if (coef) coef[k] += c;
            for (int i = 0; i < len; i++) v[i] -= c * b[i];
        }
    }
    sbik_real left = norm(len, v);
    if (!(left > dependent() * scale) || !isfinite(left)) return 0;
    if (coef) coef[count] = left;
    sbik_real *to = basis + count * len;
    for (int i = 0; i < len; i++) to[i] = v[i] / left;
    return 1;
}

/* Whether the chosen candidate (mask) includes a set-based task above
 * `level`: without one, and without a scale set by a bound, nothing takes
 * a direction from the task there (the common step, kept cheap). */
static int set_included_above(const sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                              int level)
{
    for (int l = 0; l < level; l++) {
        if (s->task[tree->level_task[l]].kind == SBIK_KIND_SET && sbik_tree_includes(tree, l, mask))
            return 1;
    }
    return 0;
}

/* The joint directions that the levels above `level` of the chosen
 * candidate (mask) take, orthonormal in w->taken (which task took each in
 * taken_by): first the equality tasks' rows (what they take is no set
 * task's: BY_EQUALITY), then the included set-based tasks' in priority
 * order, their Gram-Schmidt factor in w->factor (column i: set direction
 * i's row over the set directions 0..i, upper triangular, ks x ks
 * column-major). Returns the count of taken directions, the equality ones
 * in *neq. */
static int split_joint_space(const sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                             int level, sbik_blocked_scratch *w, int *taken_by, int *neq)
{
    int n = s->n, count = 0;
    sbik_real v[SBIK_MAX_JOINTS], coef[SBIK_MAX_JOINTS + 1];
    *neq = 0;
    for (int kind = SBIK_KIND_EQUALITY; kind <= SBIK_KIND_SET; kind++) {
        for (int l = 0; l < level && count < n; l++) {
            int t = tree->level_task[l];
            const sbik_task_record *task = &s->task[t];
            if (task->kind != kind || !sbik_tree_includes(tree, l, mask)) continue;
            for (int r = 0; r < task->rows && count < n; r++) {
                memcpy(v, task->J + r * n, (size_t)n * sizeof *v);
                sbik_real scale = norm(n, v);
                if (!append_orthonormal(n, w->taken, count, v, scale, coef)) continue;
                if (kind == SBIK_KIND_SET) {
                    int i = count - *neq, ks = n - *neq; /* (a column of at most ks) */
                    for (int j = 0; j <= i; j++) w->factor[i * ks + j] = coef[*neq + j];
                } else {
                    (*neq)++;
                }
                taken_by[count++] = kind == SBIK_KIND_SET ? t : BY_EQUALITY;
            }
        }
    }
    return count;
}

/*
 * Which included set-based task removes the most of task t's shortfall
 * `missing` (its part `projected` removed): for each, what lifting it alone
 * would give back. Its row made orthogonal to every other direction taken
 * above t is, in the set directions' basis, y with R^T y = e_i (R the
 * factor of split_joint_space: y is orthogonal to every other set row, and
 * the basis to the equality rows); its image J_t Q y = sum y_j (J_t q_j),
 * made orthogonal to the nfree image vectors of the free directions
 * (w->image), carries the gain: the shortfall along it. The largest gain
 * wins (the first in priority order among equals); where no task alone
 * gives back a rounding's worth (they block only together), the
 * highest-priority one of the sequential split (coef: the shortfall along
 * the nset set-based image vectors after the free ones, in priority order,
 * of the tasks image_of) with at least its even part.
 */
static int main_remover(const sbik_solver_impl *s, int t, int neq, int ks, const int *taken_by,
                        int nfree, int nset, const sbik_real *missing, sbik_real projected,
                        sbik_blocked_scratch *w, const int *image_of, const sbik_real *coef)
{
    const sbik_task_record *task = &s->task[t];
    int m = task->rows, by = -1, stride = s->n - neq;
    sbik_real best = dependent() * projected, scale = norm(m * s->n, task->J);
    sbik_real y[SBIK_MAX_JOINTS], u[SBIK_MAX_TASK_ROWS];
    const sbik_real *R = w->factor;
    for (int i = 0; i < ks; i++) {
        /* forward substitution on R^T (lower triangular, nonzero diagonal) */
        for (int j = 0; j < ks; j++) {
            sbik_real acc = j == i ? 1 : 0;
            for (int k = 0; k < j; k++) acc -= R[j * stride + k] * y[k];
            y[j] = acc / R[j * stride + j];
        }
        sbik_real ynorm = norm(ks, y);
        for (int r = 0; r < m; r++) {
            sbik_real acc = 0;
            for (int j = 0; j < ks; j++) acc += y[j] * w->images_of_taken[(neq + j) * m + r];
            u[r] = acc;
        }
        /* its image beyond the free directions' (in the slot after them) */
        sbik_real *slot = w->image + nfree * m, saved[SBIK_MAX_TASK_ROWS];
        memcpy(saved, slot, (size_t)m * sizeof *saved);
        sbik_real gain = 0;
        if (append_orthonormal(m, w->image, nfree, u, scale * ynorm, NULL))
            gain = sbik_fabs(dot(m, slot, missing));
        memcpy(slot, saved, (size_t)m * sizeof *saved);
        if (gain > best) {
            best = gain;
            by = taken_by[neq + i];
        }
    }
    if (by >= 0) return by;
    for (int k = nfree; k < nfree + nset; k++) {
        if (coef[k] * coef[k] * (sbik_real)nset >= projected * projected) return image_of[k];
    }
    return -1;
}

/* Task t's space as an orthonormal basis w->image: the images of the free
 * directions first (the columns of J_t (I - Q Q^T)), then those of the
 * taken set-based directions in priority order (image_of: whose; nfree of
 * the free, nset of the set-based); returns how many. */
static int task_space_basis(const sbik_task_record *task, int n, int m, int taken, int neq,
                            sbik_blocked_scratch *w, const int *taken_by, int *image_of, int *nfree,
                            int *nset)
{
    /* J_t q_k for every taken direction (column k, m values) */
    for (int k = 0; k < taken; k++) {
        for (int r = 0; r < m; r++)
            w->images_of_taken[k * m + r] = dot(n, task->J + r * n, w->taken + k * n);
    }
    /* the task space: the free directions' image first (the columns of
     * J_t (I - Q Q^T)), then the taken set-based directions', in priority
     * order */
    sbik_real scale = norm(m * n, task->J);
    int nimage = 0;
    *nset = 0;
    for (int j = 0; j < n && nimage < m; j++) {
        for (int r = 0; r < m; r++) {
            sbik_real acc = task->J[r * n + j];
            for (int k = 0; k < taken; k++)
                acc -= w->images_of_taken[k * m + r] * w->taken[k * n + j];
            w->column[r] = acc;
        }
        if (append_orthonormal(m, w->image, nimage, w->column, scale, NULL))
            image_of[nimage++] = BY_EQUALITY; /* (free: no task) */
    }
    *nfree = nimage;
    for (int k = neq; k < taken && nimage < m; k++) {
        memcpy(w->column, w->images_of_taken + k * m, (size_t)m * sizeof *w->column);
        if (append_orthonormal(m, w->image, nimage, w->column, scale, NULL)) {
            image_of[nimage++] = taken_by[k];
            (*nset)++;
        }
    }

    return nimage;
}

/*
 * Task t's share (reference §12.1): e = sigma_dot_ref - J_t qdot_c, the
 * part of its reference the chosen velocity qdot_c does not deliver; of
 * it, the part that the joint directions taken by the included set-based
 * tasks above t could deliver and the directions still free to t cannot
 * (e projected on the images of the taken directions, made orthogonal to
 * the free directions' image); with alpha set by a task bound, (1 - alpha)
 * J_t qdot_c too. Share: |their sum| / |sigma_dot_ref|, at most 1.
 */
static sbik_blocked_finding task_share(sbik_solver_impl *s, const sbik_tree *tree,
                                       const sbik_outcome *out, const sbik_shaped *shaped, int t,
                                       int level)
{
    sbik_blocked_finding f = {0, -1, SBIK_LIMIT_NONE};
    sbik_blocked_scratch *w = &s->scratch.blocked;
    const sbik_task_record *task = &s->task[t];
    const sbik_real *ref = s->sigma_ref[t], *qdot = out->best_qdot;
    int n = s->n, m = task->rows;
    int by_bound = shaped->alpha_limit.kind == SBIK_LIMIT_TASK_BOUND && shaped->alpha < 1;
    if (!by_bound && !set_included_above(s, tree, out->best.mask, level)) return f;
    sbik_real ref_norm = norm(m, ref);
    if (!(ref_norm > 0) || !isfinite(ref_norm)) return f;

    int *taken_by = s->blocked.taken_by, *image_of = s->blocked.image_of, neq;
    int taken = split_joint_space(s, tree, out->best.mask, level, w, taken_by, &neq);
    int nfree, nset;
    int nimage = task_space_basis(task, n, m, taken, neq, w, taken_by, image_of, &nfree, &nset);

    /* the shortfall, its removed part and who removes most */
    sbik_real missing[SBIK_MAX_TASK_ROWS], delivered[SBIK_MAX_TASK_ROWS];
    sbik_real removed[SBIK_MAX_TASK_ROWS], coef[SBIK_MAX_TASK_ROWS], removed2 = 0;
    for (int r = 0; r < m; r++) {
        delivered[r] = dot(n, task->J + r * n, qdot);
        missing[r] = ref[r] - delivered[r];
        removed[r] = 0;
    }
    for (int k = nfree; k < nimage; k++) {
        coef[k] = dot(m, w->image + k * m, missing);
        removed2 += coef[k] * coef[k];
        for (int r = 0; r < m; r++) removed[r] += coef[k] * w->image[k * m + r];
    }
    sbik_real projected = sbik_sqrt(removed2);
    if (removed2 > 0)
        f.by = main_remover(s, t, neq, taken - neq, taken_by, nfree, nset, missing, projected, w,
                            image_of, coef);
    if (by_bound) {
        sbik_real cut = 1 - shaped->alpha, cut2 = 0;
        for (int r = 0; r < m; r++) {
            sbik_real c = cut * delivered[r];
            removed[r] += c;
            cut2 += c * c;
        }
        if (sbik_sqrt(cut2) > projected) {
            f.by = shaped->alpha_limit.index;
            f.limiter = SBIK_LIMIT_TASK_BOUND;
        }
    }
    sbik_real share = norm(m, removed) / ref_norm;
    if (!(share >= 0)) return (sbik_blocked_finding){0, -1, SBIK_LIMIT_NONE}; /* overflow */
    f.share = share < 1 ? share : 1;
    if (f.share == 0) f.by = -1;
    return f;
}

/* The window in periods of dt, at least one. */
static int window_periods(sbik_real window, sbik_real dt)
{
    sbik_real periods = window / dt + SBIK_R(0.5);
    if (!(periods < (sbik_real)(INT_MAX / 2))) return INT_MAX / 2;
    return periods >= 1 ? (int)periods : 1;
}

/* An age one period older (ages: 0 none, else the periods since plus one). */
static int older(int age)
{
    return age > 0 && age < INT_MAX ? age + 1 : age;
}

/*
 * Task t's stall after this step's error norm and finding f, `needed`
 * periods making a window. The error is watched in consecutive windows:
 * a window made no progress when its lowest error is not the progress
 * fraction below the last window's lowest (an error that grows, or stays,
 * makes none; the first window is measured from the watch's first
 * error). An error at the goal (at most `reached`) ends the watch.
 * The shares above the threshold make a stretch while no gap between them
 * lasts a window (a choice that leaves the blocking task out for a few
 * periods, as it chatters at its threshold, does not break it).
 * A stall starts when the last window made no progress, the stretch has
 * lasted a window and this step's share is above the threshold. It ends
 * when the stretch does, at the goal, or when a window's lowest error is
 * the progress fraction below every earlier window's of the stall: a task
 * that chatters at its bound, lunging a little towards the goal and pushed
 * back, stays stalled; one that gets away from the block makes new
 * lows. A step of a lower share in a stall reports the last blocking
 * step's finding.
 */
static int stall(sbik_blocked_state *b, int t, sbik_real error, const sbik_blocked_finding *f,
                 int needed)
{
    int high = f->share > b->share;
    if (high) {
        int gap = b->high_age[t] == 0 || b->high_age[t] > needed;
        b->stretch_age[t] = gap ? 1 : older(b->stretch_age[t]);
        b->high_age[t] = 1;
        b->high[t] = *f;
    } else {
        b->high_age[t] = older(b->high_age[t]);
        if (b->high_age[t] > needed) b->stretch_age[t] = 0;
        b->stretch_age[t] = older(b->stretch_age[t]);
    }
    int ended = 0; /* a window ended at this step, its lowest error in ended_min */
    sbik_real ended_min = 0;
    if (!(error > b->reached)) {
        b->window_age[t] = 0;
        b->have_last[t] = 0;
        b->still[t] = 0;
    } else {
        if (!b->have_last[t]) { /* the watch starts: its first error stands for a last window */
            b->last_min[t] = error;
            b->have_last[t] = 1;
        }
        if (b->window_age[t] == 0 || error < b->window_min[t]) b->window_min[t] = error;
        if (++b->window_age[t] >= needed) {
            ended = 1;
            ended_min = b->window_min[t];
            b->still[t] = !(ended_min <= (1 - b->progress) * b->last_min[t]);
            b->last_min[t] = ended_min;
            b->window_age[t] = 0;
        }
    }
    sbik_real low = b->stall_low[t];
    if (b->stalled[t]) {
        if (!(error > b->reached) || b->stretch_age[t] == 0 ||
            (ended && ended_min <= (1 - b->progress) * low)) {
            b->stalled[t] = 0;
        } else if (ended && ended_min < low) {
            b->stall_low[t] = ended_min;
        }
    }
    /* a stretch age above `needed`: begun `needed` periods ago or more */
    if (!b->stalled[t] && high && b->still[t] && b->stretch_age[t] > needed) {
        b->stalled[t] = 1;
        b->stall_low[t] = error < b->last_min[t] ? error : b->last_min[t];
    }
    return b->stalled[t];
}

static void blocked_report(sbik_solver_impl *s, const sbik_tree *tree, const sbik_outcome *out,
                           const sbik_shaped *shaped, sbik_real dt, sbik_blocked_report *rep)
{
    sbik_blocked_state *b = &s->blocked;
    int needed = window_periods(b->window, dt);
    uint32_t watched = 0;
    sbik_real best = 0;
    for (int l = 0; l < tree->nlevels; l++) {
        int t = tree->level_task[l];
        const sbik_task_record *task = &s->task[t];
        if (task->kind != SBIK_KIND_EQUALITY) continue;
        watched |= (uint32_t)1 << t;
        sbik_blocked_finding f = task_share(s, tree, out, shaped, t, l);
        int stalled = stall(b, t, norm(task->rows, task->error), &f, needed);
        if (stalled) f = b->high[t];
        if (rep->stalled || !(stalled || f.share > best)) continue;
        best = f.share;
        rep->stalled = stalled;
        rep->task = t;
        rep->share = f.share;
        rep->by = f.by;
        rep->limiter = f.limiter;
    }
    /* a task that took no part (disabled, or set-based) starts afresh */
    for (int t = 0; t < s->ntasks; t++) {
        if ((watched >> t) & 1u) continue;
        b->window_age[t] = 0;
        b->have_last[t] = 0;
        b->still[t] = 0;
        b->high_age[t] = 0;
        b->stretch_age[t] = 0;
        b->stalled[t] = 0;
    }
}

void sbik_blocked_settings_default(sbik_blocked_settings *settings)
{
    if (!settings) return;
    settings->share = SBIK_R(0.5);
    settings->progress = SBIK_R(0.01);
    settings->window = SBIK_R(0.2);
    settings->reached = SBIK_DEFAULT_TOL;
}

static sbik_refusal check_blocked(const sbik_blocked_settings *set)
{
    static const sbik_why3 share = SBIK_WHY3("share", "in [0, 1)");
    static const sbik_why3 progress = SBIK_WHY3("progress", "in (0, 1)");
    static const sbik_why3 window = SBIK_WHY3("window", "> 0");
    static const sbik_why3 reached = SBIK_WHY3("reached", ">= 0");
    const char *why = NULL;
    sbik_status st = sbik_check_value(set->share, SBIK_DOMAIN_NONNEG, &share, &why);
    if (st == SBIK_OK && !(set->share < 1)) st = sbik_refuse(SBIK_ERR_PARAM, share.domain, &why);
    if (st == SBIK_OK) st = sbik_check_value(set->progress, SBIK_DOMAIN_POSITIVE, &progress, &why);
    if (st == SBIK_OK && !(set->progress < 1))
        st = sbik_refuse(SBIK_ERR_PARAM, progress.domain, &why);
    if (st == SBIK_OK) st = sbik_check_value(set->window, SBIK_DOMAIN_POSITIVE, &window, &why);
    if (st == SBIK_OK) st = sbik_check_value(set->reached, SBIK_DOMAIN_NONNEG, &reached, &why);
    return sbik_refusal_of(st, why);
}

const char *sbik_blocked_settings_why(const sbik_blocked_settings *settings)
{
    return settings ? check_blocked(settings).why : "no settings given";
}

sbik_status sbik_solver_enable_blocked(sbik_solver *handle, const sbik_blocked_settings *settings)
{
    sbik_solver_impl *solver = sbik_solver_impl_of(handle);
    sbik_status st =
        sbik_solver_enter_with(solver, settings ? check_blocked(settings).status : SBIK_OK);
    if (st != SBIK_OK) return st;
    sbik_blocked_state *b = &solver->blocked;
    memset(b, 0, sizeof *b); /* enabling again forgets every watch */
    if (settings) {
        b->share = settings->share;
        b->progress = settings->progress;
        b->window = settings->window;
        b->reached = settings->reached;
    }
    solver->blocked_report = settings ? blocked_report : NULL;
    return SBIK_OK;
}
