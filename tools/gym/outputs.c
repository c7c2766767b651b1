/* outputs.c - see outputs.h. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include "outputs.h"

static FILE *open_out(const char *path)
{
    if (strcmp(path, "-") == 0) return stdout;
    return fopen(path, "w");
}

static int close_out(FILE *f)
{
    if (f == stdout) return fflush(f) == 0 && !ferror(f) ? 0 : -1;
    return fclose(f) == 0 ? 0 : -1;
}

int gym_write_outputs(const gym_output_writers *w, const void *trace, const void *sum,
                      const char *csv, const char *summary, const char *svg)
{
    int rc = 0;
    FILE *f;

    if (csv) {
        f = open_out(csv);
        if (!f) {
            fprintf(stderr, "sbik-gym: cannot write %s: %s\n", csv, strerror(errno));
            rc = 1;
        } else if (w->csv(f, trace) != 0 || close_out(f) != 0) {
            fprintf(stderr, "sbik-gym: write error on %s\n", csv);
            rc = 1;
        }
    }
    f = summary ? open_out(summary) : stderr;
    if (!f) {
        fprintf(stderr, "sbik-gym: cannot write %s: %s\n", summary, strerror(errno));
        rc = 1;
    } else {
        if (w->summary(f, trace, sum) != 0) rc = 1;
        if (f != stderr && close_out(f) != 0) rc = 1;
    }
    if (svg) {
        if (mkdir(svg, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "sbik-gym: cannot create %s: %s\n", svg, strerror(errno));
            rc = 1;
        } else if (w->figures(trace, svg) != 0) {
            fprintf(stderr, "sbik-gym: failed writing the figures into %s\n", svg);
            rc = 1;
        }
    }
    return rc;
}
