/* panda_main.c - sbik-gym --scenario panda: the run, its CSV, summary and
 * figures, with the same output rules as the planar scenarios (main.c). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include "panda_main.h"
#include "panda_run.h"

static FILE *open_out(const char *path)
{
    return strcmp(path, "-") == 0 ? stdout : fopen(path, "w");
}

static int close_out(FILE *f)
{
    if (f == stdout) return fflush(f) == 0 && !ferror(f) ? 0 : -1;
    return fclose(f) == 0 ? 0 : -1;
}

int panda_main(gym_mode mode, const char *csv, const char *summary, const char *svg)
{
    panda_trace tr;
    panda_summary sum;
    int rc = 0;
    sbik_status st = panda_run(mode, PANDA_STEPS, &tr);
    if (SBIK_FAILED(st)) {
        fprintf(stderr, "sbik-gym: setup failed: %s\n", sbik_status_str(st));
        return 1;
    }
    if (csv) {
        FILE *f = open_out(csv);
        if (!f) {
            fprintf(stderr, "sbik-gym: cannot write %s: %s\n", csv, strerror(errno));
            rc = 1;
        } else if (panda_write_csv(f, &tr) != 0 || close_out(f) != 0) {
            fprintf(stderr, "sbik-gym: write error on %s\n", csv);
            rc = 1;
        }
    }
    panda_summarize(&tr, &sum);
    FILE *f = summary ? open_out(summary) : stderr;
    if (!f) {
        fprintf(stderr, "sbik-gym: cannot write %s: %s\n", summary, strerror(errno));
        rc = 1;
    } else {
        if (panda_print_summary(f, &tr, &sum) != 0) rc = 1;
        if (f != stderr && close_out(f) != 0) rc = 1;
    }
    if (svg) {
        if (mkdir(svg, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "sbik-gym: cannot create %s: %s\n", svg, strerror(errno));
            rc = 1;
        } else if (panda_write_figures(&tr, svg) != 0) {
            fprintf(stderr, "sbik-gym: failed writing the figures into %s\n", svg);
            rc = 1;
        }
    }
    panda_trace_free(&tr);
    return rc;
}
