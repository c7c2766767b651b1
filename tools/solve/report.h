/*
 * report.h - what sbik-solve prints (reference §9), inside tools/solve: the
 * result lines of a solved step, the refusal, and for --explain the solver's
 * trace of every candidate with the commented account of the choice.
 */
#ifndef SBIK_SOLVE_REPORT_H
#define SBIK_SOLVE_REPORT_H

#include <stdint.h>
#include <stdio.h>
#include "problem.h"

/* One slot per candidate mask the solver can enumerate. */
#define SBIK_SOLVE_LOG_SLOTS (1L << SBIK_MAX_ENUMERATED)

/* Every candidate the solver traced, at the slot of its mask. */
typedef struct {
    int filled[SBIK_SOLVE_LOG_SLOTS];
    sbik_real qdot[SBIK_SOLVE_LOG_SLOTS][SBIK_MAX_JOINTS];
    sbik_real norm[SBIK_SOLVE_LOG_SLOTS];
    uint32_t violated[SBIK_SOLVE_LOG_SLOTS];
    int extra; /* traced masks out of range (should not happen) */
} sbik_solve_log;

/* The solver's trace callback (sbik_solver_set_trace); user is the
 * sbik_solve_log that records the candidate. */
void sbik_solve_log_candidate(void *user, uint32_t mask, int n, const sbik_real *qdot,
                              sbik_real norm, uint32_t violated);

/* The refusal report: `status NAME` and a zero qdot on out, which call
 * refused on err (with the task's line when line > 0). Returns
 * SBIK_SOLVE_EXIT_REFUSED. */
int sbik_solve_refuse(const sbik_solve_problem *pb, const char *name, int line, const char *what,
                      sbik_status st, FILE *out, FILE *err);

/* The report of a solved step (status st, qdot, rep) on out; with a log
 * (--explain) also a line per traced candidate and the account. */
void sbik_solve_print(FILE *out, const sbik_solve_problem *pb, sbik_status st,
                      const sbik_real *qdot, const sbik_report *rep, const sbik_solve_log *log);

#endif /* SBIK_SOLVE_REPORT_H */
