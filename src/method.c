/*
 * method.c - issue 20's method stage: the lexicographic composition of a
 * candidate (reference §4.1), selection by task errors (reference §5.1)
 * and the bounded search (reference §5.2), over the same tree of
 * candidates as the paper's method and by the same two methods (the
 * shared-prefix walk of walk.h, and the stacked definition). The step reaches it only through the pointers
 * sbik_method_apply installs (solver_internal.h), so that a program that
 * never asks for it links none of it.
 *
 * The tree is walked as enumerate.c walks it (its header says how the
 * candidates are ordered and shared); the instance here takes the
 * composition at run time, one test per level, where enumerate.c's is
 * compiled for the paper's composition alone.
 */
#include "method_walk.h"
#include "method_internal.h"
#include "check.h"

/* (the search's instances, after its definition below) */
static void search_shared_prefix(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out);

static void reference_candidate(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                                sbik_real *qdot, sbik_outcome *out);
static candidate_eval reference_consider(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                                         const sbik_real *qdot, sbik_outcome *out);

/*
 * ---- the bounded search (reference §5.2) ----
 *
 * Every active task is a decision (tree.c); a candidate is a mask over
 * them. The search evaluates the candidate that includes every task, then
 * a start: the previous period's choice mapped onto this period's tasks (a
 * task included iff it was), or, cold, the candidates grown from none;
 * then it moves from the current candidate (always the best so far) to the
 * first of its neighbours that ranks before it by the step's rule, until
 * none does (a local optimum of the moves) or the budget of candidates is
 * spent. No mask is walked twice in a step. Every candidate is a walk from
 * the level of its first decision that differs from the last one walked,
 * under the state saved there: saved[] holds that one's states at every
 * decision (a walk overwrites those below its own level), so that a flip
 * near the bottom costs the levels below it only.
 *
 * Where a move includes a violated task, the one violated the most goes
 * first: side J qdot beyond its validity limit over |J| (a rate along the
 * row's unit direction, so that tasks of different units and gains
 * compare), and in the grown start over |J N| (N the projector of the
 * levels above the task in the candidate just walked: the part of the row
 * those levels leave free, the distance an inclusion has to cover), the
 * candidate's own data. Including that task changes the error vector the
 * most, and the tasks it pulls back with it are the ones a smaller
 * violation would have needed a candidate each for. A candidate whose
 * velocity the search knows (it differs from one walked only below a level
 * of projector zero) is not walked. On docs/method.md's cold random
 * problems these take the default budget of 8 from 72.7 % to 92.5 % the
 * tree's answer.
 */

/* Where the search stands. */
typedef struct {
    uint32_t current; /* the current candidate's mask: the best so far */
    uint32_t walked;  /* the last candidate walked: saved[] holds its states at every decision */
    int walks;        /* candidates walked so far */
    int budget;
    uint32_t all;      /* every decision included */
    uint32_t key;      /* the violation key of the last candidate walked */
    uint32_t violated; /* the task bits it violates */
    int most_violated; /* its excluded decision violated the most (most_violated), or -1 */
    uint32_t seen[SBIK_SEARCH_BUDGET];    /* the masks walked (at most the budget) */
    uint32_t decides[SBIK_SEARCH_BUDGET]; /* of each, the decisions its velocity depends on */
    int free_moves; /* moves to a smaller mask of the best's velocity, without a walk */
    int growing;    /* the cold start: most_violated wanted */
} search_state;

/* The highest-priority decision at which masks a and b differ (a != b). */
static int first_difference(uint32_t a, uint32_t b)
{
    uint32_t d = a ^ b;
    int bit = 0;
    while (!((d >> bit) & 1u)) bit++;
    return bit;
}

/* The previous period's choice on this period's decisions, and whether
 * there is one (reference §5.2's warm start). */
static int previous_mask(const sbik_solver_impl *s, const sbik_tree *tree, uint32_t *mask)
{
    const sbik_motion_state *prev = &s->motion.state;
    *mask = 0;
    if (!prev->has_choice) return 0;
    for (int b = 0; b < tree->nenumerated; b++) {
        if ((prev->included >> tree->active_task[b]) & 1u) *mask |= (uint32_t)1 << b;
    }
    return 1;
}

/* How far candidate qdot violates decision b's task: side J qdot beyond
 * its validity limit, over `length` (most_violated). NaN
 * compares as no violation. */
static sbik_real violation_size(const sbik_solver_impl *s, const sbik_tree *tree, int n, int b,
                                const sbik_real *qdot, sbik_real length)
{
    int t = tree->active_task[b];
    sbik_real over =
        (sbik_real)s->step_side[t] * sbik_vdot(n, s->task[t].J, qdot) - sbik_valid_limit(s, t);
    return length > 0 ? over / length : over;
}

/* |J| of decision b's task. */
static sbik_real row_length(const sbik_solver_impl *s, const sbik_tree *tree, int n, int b)
{
    return sbik_norm(n, s->task[tree->active_task[b]].J);
}

/* |J N| of decision b's task, N the projector of the levels above it in
 * the candidate just walked (saved[] holds its states at every decision):
 * how far the levels above leave the task free to move. */
static sbik_real free_length(const sbik_solver_impl *s, const sbik_tree *tree, int n, int b)
{
    const sbik_real *J = s->task[tree->active_task[b]].J;
    sbik_vec_shape shape = shape_of(n, J);
    if (shape.kind == SBIK_SHAPE_ZERO) return 0;
    sbik_real JN[SBIK_MAX_JOINTS];
    const sbik_prefix_scratch *fs = &s->scratch.prefix;
    times_projector(n, fs, &fs->saved[tree->branch_level[b]], 0, J, shape, JN);
    return sbik_norm(n, JN);
}

/* The decision of `decisions` that candidate qdot violates the most, or
 * -1 when there is none: the violation over |J N| where the task can move (the grown
 * start: free_length, the distance the levels above the task leave it to
 * be pulled back, the one an inclusion has to cover, in the candidate just
 * walked; a task they leave no freedom, |J N| <= 1e-6 |J|, only where no
 * other is violated), else over |J| (the moves, and the stacked method,
 * which keeps no projectors). */
static int most_violated(const sbik_solver_impl *s, const sbik_tree *tree, int n,
                         uint32_t decisions, const sbik_real *qdot, int over_projected)
{
    int most = -1, most_free = 0;
    sbik_real largest = 0;
    for (int b = 0; b < tree->nenumerated; b++) {
        if (!((decisions >> b) & 1u)) continue;
        sbik_real length = row_length(s, tree, n, b), part = length;
        if (over_projected) part = free_length(s, tree, n, b);
        int is_free = part > SBIK_R(1e-6) * length;
        sbik_real v = violation_size(s, tree, n, b, qdot, is_free ? part : length);
        if (most < 0 || is_free > most_free || (is_free == most_free && v > largest)) {
            most = b;
            most_free = is_free;
            largest = v;
        }
    }
    return most;
}

/* The decisions excluded from mask whose task the last candidate walked
 * violates (reference §3.2's validity: its violated bits). */
static uint32_t walked_violations(const sbik_tree *tree, const search_state *ss, uint32_t mask)
{
    uint32_t decisions = 0;
    for (int b = 0; b < tree->nenumerated; b++) {
        if (!((mask >> b) & 1u) && ((ss->violated >> tree->active_task[b]) & 1u))
            decisions |= (uint32_t)1 << b;
    }
    return decisions;
}

/* The decisions excluded from the current candidate whose task it
 * violates, by the step's rule (a cell above 0 of the set task's error, or
 * reference §3.2's validity). */
static uint32_t current_violations(const sbik_solver_impl *s, const sbik_tree *tree,
                                   const search_state *ss, const sbik_outcome *out, int errors)
{
    uint32_t decisions = 0;
    for (int b = 0; b < tree->nenumerated; b++) {
        if ((ss->current >> b) & 1u) continue;
        int l = tree->branch_level[b];
        int violated = errors ? s->stage.best_cell[l] > 0
                              : (int)((out->best_violated >> tree->level_task[l]) & 1u);
        if (violated) decisions |= (uint32_t)1 << b;
    }
    return decisions;
}

/* One candidate of the search by the shared-prefix walk, from the state
 * saved at level start; *qdot its velocity (valid until the next walk). */
static SBIK_ALWAYS_INLINE candidate_eval search_candidate(prefix_walk *w, int n, int start,
                                                          uint32_t mask, int lexicographic,
                                                          int errors, const sbik_real **qdot)
{
    /* (method_walk.c's instance for the step's joint count and rules) */
    (void)n;
    (void)lexicographic;
    (void)errors;
    candidate_eval ev = sbik_method_walk_one(w, start, mask);
    *qdot = w->qdot;
    return ev;
}

/* The candidate walked in this step whose velocity is mask's, or -1: a
 * mask walked, or one that differs from it only in decisions below a
 * level where its projector was zero (those levels add nothing: the tree
 * shares such a candidate's velocity without a walk, search_decides). */
static int search_seen(const search_state *ss, uint32_t mask)
{
    for (int i = 0; i < ss->walks; i++)
        if (((ss->seen[i] ^ mask) & ss->decides[i]) == 0) return i;
    return -1;
}

/* The decisions the velocity of the candidate just walked depends on:
 * those above the first decision whose level starts under a projector of
 * rank 0 (saved[] holds that candidate's states at every decision), or
 * every one by the stacked method (reference), which keeps no states. */
static uint32_t search_decides(const sbik_solver_impl *s, const sbik_tree *tree, uint32_t all,
                               int reference)
{
    if (reference) return all;
    for (int b = 0; b < tree->nenumerated; b++) {
        if (s->scratch.prefix.saved[tree->branch_level[b]].rank == 0)
            return b == 0 ? 0 : ((uint32_t)1 << b) - 1;
    }
    return all;
}

/* Evaluate mask unless it was walked already or the budget is spent (0),
 * walked from the first decision at which it differs from the last
 * candidate walked (whose states saved[] holds), and move to it if it is
 * the new best; returns 1 when it moved. reference: the stacked method. */
static SBIK_ALWAYS_INLINE int search_try(prefix_walk *w, int n, search_state *ss, uint32_t mask,
                                         int lexicographic, int errors, int reference)
{
    const sbik_tree *tree = w->tree;
    sbik_outcome *out = w->out;
    if (out->candidates >= ss->budget || out->aborted || ss->walks >= SBIK_SEARCH_BUDGET) return 0;
    int same = search_seen(ss, mask);
    if (same >= 0 && (ss->seen[same] == mask || !out->keep_wanted || mask != out->keep_mask)) {
        /* its velocity, errors and norm are a walked one's: it ranks
         * before the best only where that one is the best and its mask is
         * larger (reference §5.1's last rule), and then it is the best
         * without a walk (the previous choice is walked all the same: the
         * continuity of reference §11 keeps it by its mask) */
        if (ss->seen[same] != ss->current || mask > ss->current ||
            ss->free_moves >= SBIK_SEARCH_BUDGET)
            return 0;
        ss->free_moves++;
        out->best.mask = mask;
        ss->current = mask;
        return 1;
    }
    int start = 0;
    if (ss->walks > 0 && mask != ss->walked)
        start = tree->branch_level[first_difference(mask, ss->walked)];
    candidate_eval ev;
    const sbik_real *qdot;
    if (reference) {
        qdot = w->s->level_qdot[0];
        reference_candidate(w->s, tree, mask, w->s->level_qdot[0], out);
        ev = reference_consider(w->s, tree, mask, qdot, out);
    } else {
        ev = search_candidate(w, n, start, mask, lexicographic, errors, &qdot);
    }
    ss->walked = mask;
    ss->decides[ss->walks] = search_decides(w->s, tree, ss->all, reference);
    ss->seen[ss->walks++] = mask;
    ss->key = ev.key;
    ss->violated = ev.violated;
    /* (a task at or below a level of projector zero is not helped by its
     * inclusion: not a candidate) */
    ss->most_violated = -1;
    if (ss->growing) {
        uint32_t helped = walked_violations(tree, ss, mask) & ss->decides[ss->walks - 1];
        ss->most_violated = most_violated(w->s, tree, n, helped, qdot, !reference);
    }
    if (out->best.mask != mask) return 0;
    ss->current = mask;
    return 1;
}

/* The decision of the set task whose violation made the last candidate
 * lose to the best (the first level where it was worse, or by the paper's
 * rule the highest-priority task it violates and the best does not), or
 * -1 when it lost otherwise. */
static int blocking_decision(const sbik_solver_impl *s, const sbik_tree *tree,
                             const search_state *ss, const sbik_outcome *out, int errors)
{
    if (errors) {
        int l = s->stage.lost_at;
        return l >= 0 && s->stage.inequality[l] ? tree->level_branch[l] : -1;
    }
    uint32_t differ = ss->key ^ out->best.key;
    if (!differ) return -1;
    int top = 31;
    while (!((differ >> top) & 1u)) top--;
    if (!((ss->key >> top) & 1u)) return -1;
    return tree->nactive - 1 - top; /* (sbik_violation_bit: decision b is active task b) */
}

/* One round of moves from the current candidate (search_walk); returns 1
 * when one moved. */
static SBIK_ALWAYS_INLINE int search_move(prefix_walk *w, int n, search_state *ss,
                                          int lexicographic, int errors, int reference)
{
    sbik_solver_impl *s = w->s;
    const sbik_tree *tree = w->tree;
    sbik_outcome *out = w->out;
    int e = tree->nenumerated;
    /* (at most SBIK_MAX_TASKS <= 32 decisions: the analyzers do not see it) */
    if (e < 0 || e > SBIK_MAX_TASKS) return 0;
    uint32_t current = ss->current;
    /* include an excluded task the current candidate violates, the one
     * violated the most first (a primal step) */
    for (uint32_t left = current_violations(s, tree, ss, out, errors); left;) {
        int b = most_violated(s, tree, n, left, out->best_qdot, 0);
        if (b < 0) break;
        left &= ~((uint32_t)1 << b);
        if (search_try(w, n, ss, current | ((uint32_t)1 << b), lexicographic, errors, reference))
            return 1;
    }
    /* release an included task, the lowest-priority one first (each walk
     * then starts at the released level: the highest-priority one first
     * met the tree's answer as often at budget 8 on docs/method.md's cold
     * problems, with fewer more violations, but each failed release was a
     * walk from the top, and the Panda's worst period no longer fitted its
     * 1 kHz period); where the release loses by a lower task it makes
     * violated, release it and include that one instead (a dual step and
     * its blocking constraint) */
    for (int b = e - 1; b >= 0; b--) {
        if (!((current >> b) & 1u)) continue;
        uint32_t released = current & ~((uint32_t)1 << b);
        int walked = ss->walks;
        if (search_try(w, n, ss, released, lexicographic, errors, reference)) return 1;
        if (ss->walks == walked) continue; /* (seen before, or no budget: nothing learnt) */
        int c = blocking_decision(s, tree, ss, out, errors);
        if (c <= b || ((released >> c) & 1u)) continue;
        if (search_try(w, n, ss, released | ((uint32_t)1 << c), lexicographic, errors, reference))
            return 1;
    }
    /* exchange an included task for an excluded one: the lowest-priority
     * included first, with the highest-priority excluded first */
    for (int b = e - 1; b >= 0; b--) {
        if (!((current >> b) & 1u)) continue;
        for (int c = 0; c < e; c++) {
            if ((current >> c) & 1u) continue;
            uint32_t swapped = (current & ~((uint32_t)1 << b)) | ((uint32_t)1 << c);
            if (search_try(w, n, ss, swapped, lexicographic, errors, reference)) return 1;
        }
    }
    return 0;
}

/*
 * The search of reference §5.2 (tree: every active task decided). Its
 * starts: the candidate that includes every task, then the previous
 * period's choice, or (cold) the candidates grown from none, each with the
 * task it violates the most included next. Its moves, an active-set
 * method's, in this order: include an excluded task that the current
 * candidate violates, the one violated the most first (a primal step);
 * else release an included task, the lowest-priority one first, and
 * where the release makes a lower task violated that the current one kept,
 * release it and include that one instead (a dual step and its blocking
 * constraint); else exchange an included task for an excluded one. The
 * first move to a better candidate is taken and the search goes on from
 * there; it stops where no move is better (an optimum of these moves) or
 * at the budget.
 */
static SBIK_ALWAYS_INLINE void search_walk(sbik_solver_impl *s, const sbik_tree *tree, int n,
                                           sbik_outcome *out, int reference)
{
    int lexicographic = s->rules.composition == SBIK_COMPOSE_LEXICOGRAPHIC;
    int errors = s->rules.selection == SBIK_SELECT_BY_ERRORS;
    int e = tree->nenumerated;
    /* (at most SBIK_MAX_TASKS <= 32 decisions: the analyzers do not see it) */
    if (e < 0 || e > SBIK_MAX_TASKS) e = 0;
    prefix_walk w;
    if (!reference) {
        start_walk(s, tree, n, out, &w, lexicographic);
    } else {
        /* (the stacked method reads no table of the walk) */
        memset(&w, 0, sizeof w);
        w.s = s;
        w.tree = tree;
        w.out = out;
    }
    search_state ss;
    memset(&ss, 0, sizeof ss);
    ss.all = e >= 32 ? 0xFFFFFFFFu : ((uint32_t)1 << e) - 1;
    ss.current = ss.all;
    ss.budget = s->rules.budget;
    /* the candidate that includes every task first: a step always has an
     * answer (ranked as any other: it need not be valid) */
    (void)search_try(&w, n, &ss, ss.all, lexicographic, errors, reference);
    uint32_t warm;
    if (previous_mask(s, tree, &warm)) {
        (void)search_try(&w, n, &ss, warm, lexicographic, errors, reference);
    } else {
        /* cold: grow from no task included, the task each candidate
         * violates the most included next (primal steps) */
        uint32_t grown = 0;
        ss.growing = 1;
        while (grown != ss.all) {
            int walked = ss.walks;
            (void)search_try(&w, n, &ss, grown, lexicographic, errors, reference);
            if (ss.walks == walked || ss.most_violated < 0) break;
            grown |= (uint32_t)1 << ss.most_violated;
        }
        ss.growing = 0;
    }
    while (search_move(&w, n, &ss, lexicographic, errors, reference)) {
    }
    out->budget_hit = out->candidates >= ss.budget;
    if (!reference) {
        finish_smallest(s, &w.seen, out);
        sbik_real min_sv = sbik_sqrt(w.seen.min_s2);
        if (min_sv < out->met.min_singular) out->met.min_singular = min_sv;
    }
}

/* ---- the reference method ---- */

/*
 * The velocity of candidate mask by the definitions (reference §4, §4.1),
 * from scratch: at each included level the stacked Jacobian of the included
 * tasks above, its projector N (damped under NSB, exact under the
 * lexicographic composition); then NSB: q += N J_t^+ sigma_ref (y_t,
 * solver.c), or lexicographic: q += (J_t N)^+ (sigma_ref - J_t q), the SVD
 * of J_t N as computed.
 */
static void reference_candidate(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                                sbik_real *qdot, sbik_outcome *out)
{
    int n = s->n, lexicographic = s->rules.composition == SBIK_COMPOSE_LEXICOGRAPHIC;
    const sbik_damping *d = &out->damping;
    /* (the lexicographic composition's projectors are exact: every
     * direction above tol, reference §4.1) */
    sbik_damping exact = {d->tol, 0, d->tol};
    const sbik_damping *projector = lexicographic ? &exact : d;
    sbik_real *N = s->scratch.reference.N, *stack = s->scratch.reference.stack;
    sbik_real *y = s->level_qdot[1], *W = s->scratch.reference.rows;
    int stacked = 0;
    out->walked++;
    for (int i = 0; i < n; i++) qdot[i] = 0;
    for (int l = 0; l < tree->nlevels; l++) {
        if (!sbik_tree_includes(tree, l, mask)) continue;
        int t = tree->level_task[l];
        const sbik_task_record *task = &s->task[t];
        sbik_pinv_info info;
        sbik_status st = sbik_nullspace_of(stacked, n, stack, projector, N, &info, &s->svd);
        if (st == SBIK_WARN_NOT_CONVERGED) out->met.not_converged = 1;
        if (stacked > 0 && info.min_singular < out->met.min_singular) {
            out->met.min_singular = info.min_singular;
        }
        if (info.damped) out->met.damped = 1;
        if (lexicographic) {
            sbik_real residual[SBIK_MAX_TASK_ROWS];
            for (int r = 0; r < task->rows; r++) {
                const sbik_real *J = task->J + r * n;
                residual[r] = s->sigma_ref[t][r] - sbik_vdot(n, J, qdot);
                for (int j = 0; j < n; j++) {
                    sbik_real acc = 0;
                    for (int i = 0; i < n; i++) acc += J[i] * N[i * n + j];
                    W[r * n + j] = acc;
                }
            }
            st = sbik_svd_factor(task->rows, n, W, 0, &s->svd, NULL);
            if (st == SBIK_WARN_NOT_CONVERGED) out->met.not_converged = 1;
            sbik_pinv_times_factor(task->rows, n, &s->svd, st, d, residual, y, &out->met);
            for (int i = 0; i < n; i++) qdot[i] += y[i];
        } else {
            st = sbik_svd_factor(task->rows, n, task->J, 0, &s->svd, NULL);
            sbik_pinv_times_factor(task->rows, n, &s->svd, st, d, s->sigma_ref[t], y, &out->met);
            for (int i = 0; i < n; i++) qdot[i] += sbik_vdot(n, N + i * n, y);
        }
        memcpy(stack + stacked * n, task->J, (size_t)(task->rows * n) * sizeof *task->J);
        stacked += task->rows;
    }
}

/* reference §5 step 1 and the rest for candidate qdot (the reference
 * path): its violations and errors by their definitions, then the
 * choice; returns its violations and norm. */
static candidate_eval reference_consider(sbik_solver_impl *s, const sbik_tree *tree, uint32_t mask,
                                         const sbik_real *qdot, sbik_outcome *out)
{
    candidate_eval ev = {0, 0, sbik_vdot(s->n, qdot, qdot)};
    for (int i = 0; i < tree->nactive; i++) {
        int t = tree->active_task[i];
        sbik_real rate = (sbik_real)s->step_side[t] * sbik_vdot(s->n, s->task[t].J, qdot);
        if (!(rate <= sbik_valid_limit(s, t))) {
            ev.key |= sbik_violation_bit(tree->nactive, i);
            ev.violated |= (uint32_t)1 << t;
        }
    }
    sbik_method_consider(s, tree, mask, ev, qdot, out);
    return ev;
}

static SBIK_NOINLINE void walk_reference(sbik_solver_impl *s, const sbik_tree *tree,
                                         sbik_outcome *out)
{
    sbik_real *qdot = s->level_qdot[0];
    uint32_t count = (uint32_t)1 << tree->nenumerated, mask = 0;
    for (uint32_t c = 0; c < count; c++) {
        if (c > 0) sbik_tree_next(tree, c, &mask);
        reference_candidate(s, tree, mask, qdot, out);
        reference_consider(s, tree, mask, qdot, out);
    }
}

/* The search's instances: its moves once, each candidate's walk
 * method_walk.c's for the step's joint count. */
static SBIK_NOINLINE void search_shared_prefix(sbik_solver_impl *s, const sbik_tree *tree,
                                               sbik_outcome *out)
{
    search_walk(s, tree, s->n, out, 0);
}

static SBIK_NOINLINE void search_reference(sbik_solver_impl *s, const sbik_tree *tree,
                                           sbik_outcome *out)
{
    search_walk(s, tree, s->n, out, 1);
}

/* ---- the stage's entries ---- */

static void method_enumerate(sbik_solver_impl *s, const sbik_tree *tree, sbik_outcome *out)
{
    if (s->rules.selection == SBIK_SELECT_BY_ERRORS) {
        sbik_method_plan_errors(s, tree, out);
    }
    int reference = s->rules.method == SBIK_METHOD_REFERENCE;
    if (tree->searched) {
        if (reference) {
            search_reference(s, tree, out);
        } else {
            search_shared_prefix(s, tree, out);
        }
    } else if (reference) {
        walk_reference(s, tree, out);
    } else {
        sbik_method_walk_tree(s, tree, out);
    }
}

/* The work of tree walked exhaustively: every fold of an included level
 * per prefix of decisions, the last level's too under the lexicographic
 * composition (it takes its velocity from its fold), and the tasks' own
 * pseudoinverses under NSB. */
static void tree_work(const sbik_solver_impl *s, const sbik_tree *tree, int lexicographic,
                      sbik_work_bound *bound)
{
    long svds = 0, rows = 0, pairs = 0;
    uint32_t count = (uint32_t)1 << tree->nenumerated, mask = 0;
    for (uint32_t c = 0; c < count; c++) {
        int start = c > 0 ? sbik_tree_next(tree, c, &mask) : 0;
        for (int l = start; l < tree->nlevels; l++) {
            if (!sbik_tree_includes(tree, l, mask) || (!lexicographic && l + 1 == tree->nlevels))
                continue;
            int r = s->task[tree->level_task[l]].rows, cols = r < s->n ? r : s->n;
            svds++;
            rows += r;
            pairs += (long)cols * (cols - 1) / 2;
        }
    }
    long own = 0, own_rows = 0, own_pairs = 0;
    for (int l = 0; !lexicographic && l < tree->nlevels; l++) {
        int r = s->task[tree->level_task[l]].rows, cols = r < s->n ? r : s->n;
        own++;
        own_rows += r;
        own_pairs += (long)cols * (cols - 1) / 2;
    }
    bound->candidates = (long)count;
    bound->pinvs = own + svds;
    bound->projector_rows = rows;
    bound->pinv_rows = own_rows + rows;
    bound->svd_pairs = own_pairs + pairs;
}

/* The work of the search over tree (every set task active and decided):
 * at most budget candidates, each a walk of every level (the one that
 * includes every task), with nothing shared. */
static void search_work(const sbik_solver_impl *s, const sbik_tree *tree, int lexicographic,
                        long budget, sbik_work_bound *bound)
{
    long folds = 0, rows = 0, pairs = 0, own = 0, own_rows = 0, own_pairs = 0;
    for (int l = 0; l < tree->nlevels; l++) {
        int r = s->task[tree->level_task[l]].rows, cols = r < s->n ? r : s->n;
        long p = (long)cols * (cols - 1) / 2;
        if (!lexicographic) {
            own++;
            own_rows += r;
            own_pairs += p;
        }
        if (!lexicographic && l + 1 == tree->nlevels) continue;
        folds++;
        rows += r;
        pairs += p;
    }
    bound->candidates = budget;
    bound->pinvs = own + budget * folds;
    bound->projector_rows = budget * rows;
    bound->pinv_rows = own_rows + budget * rows;
    bound->svd_pairs = own_pairs + budget * pairs;
}

static long larger(long a, long b)
{
    return a > b ? a : b;
}

/* The worst case of a step under the rules (sbik_solver_get_info's work): every
 * set-based task active; with the search, the larger of its budget's
 * walks and the tree of the threshold's count of active tasks (the
 * highest-priority ones, whose decisions multiply the most levels). */
static void method_work(const sbik_solver_impl *s, sbik_work_bound *bound)
{
    int lexicographic = s->rules.composition == SBIK_COMPOSE_LEXICOGRAPHIC;
    sbik_tree tree;
    sbik_tree_worst(s, &tree);
    if (s->rules.budget == 0 || tree.nactive <= s->rules.search_above) {
        tree_work(s, &tree, lexicographic, bound);
        return;
    }
    /* every active task decided */
    for (int b = 0, l = 0; l < tree.nlevels; l++) {
        if (s->task[tree.level_task[l]].kind != SBIK_KIND_SET) continue;
        tree.level_branch[l] = b;
        tree.branch_level[b++] = l;
    }
    tree.nenumerated = tree.nactive;
    search_work(s, &tree, lexicographic, s->rules.budget, bound);
    /* the tree of the first search_above set tasks, the others inactive */
    sbik_tree below;
    memset(&below, 0, sizeof below);
    for (int t = 0; t < s->ntasks; t++) {
        int set = s->task[t].kind == SBIK_KIND_SET;
        if (set && below.nactive >= s->rules.search_above) continue;
        below.level_branch[below.nlevels] = -1;
        if (set) {
            below.active_task[below.nactive++] = t;
            below.level_branch[below.nlevels] = below.nenumerated;
            below.branch_level[below.nenumerated++] = below.nlevels;
        }
        below.level_task[below.nlevels++] = t;
    }
    sbik_work_bound exhaustive;
    tree_work(s, &below, lexicographic, &exhaustive);
    bound->candidates = larger(bound->candidates, exhaustive.candidates);
    bound->pinvs = larger(bound->pinvs, exhaustive.pinvs);
    bound->projector_rows = larger(bound->projector_rows, exhaustive.projector_rows);
    bound->pinv_rows = larger(bound->pinv_rows, exhaustive.pinv_rows);
    bound->svd_pairs = larger(bound->svd_pairs, exhaustive.svd_pairs);
}

sbik_status sbik_method_apply(sbik_solver_impl *s, const sbik_method_rules *rules)
{
    s->rules = *rules;
    int paper = rules->composition == SBIK_COMPOSE_NSB && rules->selection == SBIK_SELECT_BY_NORM &&
                rules->budget == 0;
    s->work = paper ? NULL : method_work;
    if (!paper) {
        s->enumerate = method_enumerate;
    } else if (rules->method == SBIK_METHOD_REFERENCE) {
        sbik_reference_install(s); /* the paper's rules by the reference method */
    } else {
        s->enumerate = NULL; /* the core's walk (enumerate.c) */
    }
    return SBIK_OK;
}

/* ---- the settings (sbik_solver.h) ---- */

void sbik_method_settings_default(sbik_method_settings *settings)
{
    if (!settings) return;
    settings->method = SBIK_METHOD_SHARED_PREFIX;
    settings->composition = SBIK_COMPOSITION_NSB;
    settings->selection = SBIK_SELECTION_NORM;
    settings->search = SBIK_SEARCH_EXHAUSTIVE;
    /* the budget whose worst periods (the 7-joint shape at k = 8, the
     * Panda's eleven active tasks) fit a 1 kHz period of a 168 MHz M4F
     * under the lexicographic rules (reference §5.2's table); the cap
     * SBIK_SEARCH_BUDGET allows more */
    settings->budget = SBIK_SEARCH_BUDGET < 8 ? SBIK_SEARCH_BUDGET : 8;
    settings->search_above = SBIK_SEARCH_ABOVE;
    settings->eps = SBIK_METHOD_DEFAULT_EPS;
    settings->lambda_max = SBIK_METHOD_DEFAULT_EPS;
    settings->grid = SBIK_METHOD_DEFAULT_GRID;
}

/* settings by reference §7's rule: SBIK_OK, or the refusal and its reason.
 * A field that the chosen rules do not read is not checked (the budget and
 * the threshold without the search, the grid without selection by errors),
 * so that settings zeroed but for the method (the paper's rules) are
 * valid. */
static sbik_refusal check_method(const sbik_method_settings *set)
{
    static const sbik_why3 eps = SBIK_WHY3("eps", ">= 0");
    static const sbik_why3 lambda_max = SBIK_WHY3("lambda_max", ">= 0");
    static const sbik_why3 grid = SBIK_WHY3("grid", "> 0");
    const char *why = NULL;
    sbik_status st = SBIK_OK;
    if (set->method != SBIK_METHOD_SHARED_PREFIX && set->method != SBIK_METHOD_REFERENCE)
        st = sbik_refuse(SBIK_ERR_PARAM,
                         "method must be SBIK_METHOD_SHARED_PREFIX or SBIK_METHOD_REFERENCE", &why);
    else if (set->composition != SBIK_COMPOSITION_NSB &&
             set->composition != SBIK_COMPOSITION_LEXICOGRAPHIC)
        st = sbik_refuse(
            SBIK_ERR_PARAM,
            "composition must be SBIK_COMPOSITION_NSB or SBIK_COMPOSITION_LEXICOGRAPHIC", &why);
    else if (set->selection != SBIK_SELECTION_NORM && set->selection != SBIK_SELECTION_ERRORS)
        st = sbik_refuse(SBIK_ERR_PARAM,
                         "selection must be SBIK_SELECTION_NORM or SBIK_SELECTION_ERRORS", &why);
    else if (set->search != SBIK_SEARCH_EXHAUSTIVE && set->search != SBIK_SEARCH_BOUNDED)
        st = sbik_refuse(SBIK_ERR_PARAM,
                         "search must be SBIK_SEARCH_EXHAUSTIVE or SBIK_SEARCH_BOUNDED", &why);
    else if (set->search == SBIK_SEARCH_BOUNDED &&
             (set->budget < 1 || set->budget > SBIK_SEARCH_BUDGET))
        st = sbik_refuse(SBIK_ERR_PARAM, "budget must be within 1..SBIK_SEARCH_BUDGET", &why);
    else if (set->search == SBIK_SEARCH_BOUNDED &&
             (set->search_above < 0 || set->search_above > SBIK_MAX_ENUMERATED))
        st = sbik_refuse(SBIK_ERR_PARAM, "search_above must be within 0..SBIK_MAX_ENUMERATED (K)",
                         &why);
    if (st == SBIK_OK) st = sbik_check_value(set->eps, SBIK_DOMAIN_NONNEG, &eps, &why);
    if (st == SBIK_OK)
        st = sbik_check_value(set->lambda_max, SBIK_DOMAIN_NONNEG, &lambda_max, &why);
    if (st == SBIK_OK && set->selection == SBIK_SELECTION_ERRORS)
        st = sbik_check_value(set->grid, SBIK_DOMAIN_POSITIVE, &grid, &why);
    return sbik_refusal_of(st, why);
}

const char *sbik_method_settings_why(const sbik_method_settings *settings)
{
    return settings ? check_method(settings).why : "no settings given";
}

sbik_status sbik_solver_enable_method(sbik_solver *handle, const sbik_method_settings *settings)
{
    sbik_solver_impl *s = sbik_solver_impl_of(handle);
    sbik_method_settings set;
    sbik_method_settings_default(&set);
    if (settings) set = *settings;
    sbik_status st = sbik_solver_enter_with(s, settings ? check_method(settings).status : SBIK_OK);
    if (st != SBIK_OK) return st;
    sbik_method_rules rules;
    rules.method = (int)set.method;
    rules.composition = (int)set.composition;
    rules.selection = (int)set.selection;
    rules.budget = set.search == SBIK_SEARCH_BOUNDED ? set.budget : 0;
    rules.search_above = set.search_above;
    rules.eps = set.eps;
    rules.lambda_max = set.lambda_max;
    rules.grid = set.grid;
    return sbik_method_apply(s, &rules);
}
