/*
 * clutter_run.h - a whole clutter run (clutter.h) recorded in memory, its
 * CSV (the Panda scenario's columns), summary and figures. Host side:
 * allocates and prints.
 */
#ifndef SBIK_GYM_CLUTTER_RUN_H
#define SBIK_GYM_CLUTTER_RUN_H

#include <stdio.h>
#include <stdint.h>
#include "clutter.h"
#include "panda_run.h"

/* The columns are panda_run.h's PANDA_CSV_HEADER: dist the smaller
 * sphere clearance, table the hand's gap above the table top, cone the
 * angle to the shelf's depth; active and chosen the masks of the sixteen
 * tasks (bits 0..13 the set-based ones). */
#define CLUTTER_CSV_HEADER PANDA_CSV_HEADER

typedef struct {
    sbik_real t;
    sbik_real q[CLUTTER_DOF];
    sbik_real qd[CLUTTER_DOF];
    clutter_state st; /* at (q_k, t_k) */
    uint32_t active, included;
    uint32_t violated; /* active tasks the chosen candidate does not keep valid */
    uint32_t lost;     /* tasks whose bound the command was predicted to cross (sbik_report) */
    int candidates, saturated;
    int searched, budget_hit; /* the bounded search decided the row; stopped at its budget */
    sbik_real alpha;
    sbik_status status;
} clutter_row;

typedef struct {
    clutter_world world;
    int has_method;              /* the run took method (clutter_run_with) */
    sbik_method_settings method; /* the method stage's settings */
    long rows;
    clutter_row *row; /* owned: clutter_trace_free */
} clutter_trace;

/* Run rows 0..steps (CLUTTER_STEPS: the whole run). SBIK_ERR_SIZE when out
 * of memory; a failed step is recorded and the run goes on. */
sbik_status clutter_run(gym_mode mode, long steps, clutter_trace *tr);
/* The same with the method stage's settings (NULL: the paper's method),
 * enabled after the scenario's setup (docs/method.md's clutter section). */
sbik_status clutter_run_with(gym_mode mode, long steps, const sbik_method_settings *method,
                             clutter_trace *tr);
void clutter_trace_free(clutter_trace *tr);

int clutter_write_csv(FILE *f, const clutter_trace *tr);

/* Whether row k keeps task's bound in force: every set-based task's
 * bounds at k (clutter_task_bounds), but the cone inside the settling
 * window [CLUTTER_K_TIGHTEN, + CLUTTER_CONE_SETTLE): there its old bound
 * (30 deg) holds while the push-back brings it under the new one. */
int clutter_row_keeps(const clutter_world *w, const clutter_row *r, long k, int task);

typedef struct {
    double margin[CLUTTER_SET_TASKS]; /* smallest distance to a bound (task units) */
    double margin_t[CLUTTER_SET_TASKS];
    long active_rows[CLUTTER_SET_TASKS];
    long chosen_rows[CLUTTER_SET_TASKS];
    long violations[CLUTTER_SET_TASKS];
    int active_max;            /* most set-based tasks active in one row */
    double active_max_t;       /* its first row */
    long active_max_rows;      /* rows with that many */
    long rows_five;            /* rows with five or more active */
    double five_from, five_to; /* the longest stretch of such rows (s) */
    long saturated_rows;       /* rows with more than K active (the rest forced in) */
    double cone_met_t;         /* first time after the tightening from which cone <= 10 deg */
    double cone_at_tighten;    /* deg */
    double err_rms, err_max, rot_err_max;
    double speed_ratio_max;
    double alpha_min;
    int candidates_max;
    double candidates_mean;
    long searched_rows, budget_rows; /* rows the search decided; of them, stopped at the budget */
    long bad_steps, warn_steps;
    int all_ok;
} clutter_summary;

void clutter_summarize(const clutter_trace *tr, clutter_summary *sum);
int clutter_print_summary(FILE *f, const clutter_trace *tr, const clutter_summary *sum);

/* arm.svg, joints.svg, bounds.svg, activation.svg, speed.svg, accel.svg into
 * the existing folder dir. 0, or -1 when a file cannot be written. */
int clutter_write_figures(const clutter_trace *tr, const char *dir);
/* The two halves of clutter_write_figures: the four this scenario draws
 * itself (arm, joints, bounds, activation), and speed.svg and accel.svg
 * (figures.c's gym_write_rate_figure). */
int clutter_write_own_figures(const clutter_trace *tr, const char *dir);
int clutter_write_rate_figures(const clutter_trace *tr, const char *dir);

#endif /* SBIK_GYM_CLUTTER_RUN_H */
