/*
 * search_rows.h - the bounded search (reference §5.2) against the whole
 * tree over a scenario's rows (sbik-bench --search-table): two solvers fed
 * the same rows, one walking the tree, one searching, each warm from its
 * own previous period; per row, whether the search returned the tree's
 * velocity (1e-9 relative; float 1e-4) and whether it violated more tasks.
 *
 * A scenario is given by its rows: a setup of a solver (its tasks and
 * settings, the method stage's taken after it) and a feed of row k (the
 * tasks' data at that row: the state of a recorded run). The gym's and
 * the Panda's and the clutter scenario's runs are given here
 * (bench_gym_rows, bench_panda_rows, bench_clutter_rows).
 */
#ifndef SBIK_BENCH_SEARCH_ROWS_H
#define SBIK_BENCH_SEARCH_ROWS_H

#include "sbik/sbik.h"

typedef struct {
    const char *name;
    long rows;
    void *ctx;
    sbik_status (*setup)(void *ctx, sbik_solver *s);
    sbik_status (*feed)(void *ctx, sbik_solver *s, long k);
} bench_rows;

typedef struct {
    long rows;            /* rows stepped */
    long searched;        /* rows where the search decided (more active tasks than the threshold) */
    long agree;           /* rows where the search returned the tree's velocity */
    long more_violations; /* rows where it violated more tasks than the tree's answer */
    long budget_hit;      /* rows where it stopped at its budget */
    long candidates;      /* candidates the search walked, all rows */
    long tree_candidates; /* and the tree */
    int most_active;      /* the most active set tasks of a row */
    long worst_rows;      /* rows with that many */
    long worst_candidates, worst_tree_candidates; /* the search's and the tree's over them */
} bench_search_agreement;

/* The rows of rows by tree (the method stage's settings, an exhaustive
 * search) and by search (a bounded one), compared. Returns 0, or 1 after a
 * message when a setup or step failed. */
int bench_search_rows(const bench_rows *rows, const sbik_method_settings *tree,
                      const sbik_method_settings *search, bench_search_agreement *out);

/* Cold: count random problems (up to 7 joints, 1-3 equality tasks, more
 * set-based tasks than search->search_above and at most max_set), each
 * stepped once by tree and by search, compared. */
int bench_search_random(int count, int max_set, const sbik_method_settings *tree,
                        const sbik_method_settings *search, bench_search_agreement *out);

/* The rows of the gym's paper scenario and of the Panda's, recorded by a
 * run with tree's settings in mode (a gym_mode); *rows valid until
 * bench_rows_free. */
int bench_gym_rows(int mode, int block, const sbik_method_settings *tree, bench_rows *rows);
int bench_panda_rows(int mode, const sbik_method_settings *tree, bench_rows *rows);
/* The clutter scenario's (docs/clutter.md; mode safe or smooth): row k's
 * feed is clutter_prepare's at the recorded q, so the schedule's switches
 * (orientation off and on, the cone tightened) act on each solver at their
 * period: the rows must be fed in order from 0, as bench_search_rows does. */
int bench_clutter_rows(int mode, const sbik_method_settings *tree, bench_rows *rows);
/* The 7-joint shape with k active set tasks along a smooth path of
 * periods rows (free its ctx). */
int bench_shape67_rows(int k, long periods, bench_rows *rows);
void bench_rows_free(bench_rows *rows);

/* sbik-bench --search-table: budgets against agreement, both rule sets. */
int bench_search_table(void);

#endif /* SBIK_BENCH_SEARCH_ROWS_H */
