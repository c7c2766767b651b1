/*
 * outputs.h - where sbik-gym writes a run, the same for every scenario: the
 * CSV ("-" is standard output), the summary (NULL: standard error, so that
 * it never mixes with a CSV on standard output), the SVG figures into a
 * folder (created if missing).
 */
#ifndef SBIK_GYM_OUTPUTS_H
#define SBIK_GYM_OUTPUTS_H

#include <stdio.h>

/* A scenario's writers, each returning 0 or -1 on a write error; trace and
 * sum are the scenario's own trace and summary. */
typedef struct {
    int (*csv)(FILE *f, const void *trace);
    int (*summary)(FILE *f, const void *trace, const void *sum);
    int (*figures)(const void *trace, const char *dir);
} gym_output_writers;

/* The CSV when csv is not NULL, the summary, the figures when svg is not
 * NULL; each failure named on standard error. Returns 0, or 1 when
 * something could not be written. */
int gym_write_outputs(const gym_output_writers *w, const void *trace, const void *sum,
                      const char *csv, const char *summary, const char *svg);

#endif /* SBIK_GYM_OUTPUTS_H */
