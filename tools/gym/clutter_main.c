/* clutter_main.c - sbik-gym --scenario clutter: the run, its CSV, summary
 * and figures, with the output rules of every scenario (outputs.h). */
#include "panda_main.h"
#include "clutter_run.h"
#include "outputs.h"

static int write_csv(FILE *f, const void *tr)
{
    return clutter_write_csv(f, tr);
}

static int print_summary(FILE *f, const void *tr, const void *sum)
{
    return clutter_print_summary(f, tr, sum);
}

static int write_figures(const void *tr, const char *dir)
{
    return clutter_write_figures(tr, dir);
}

int clutter_main(gym_mode mode, const sbik_method_settings *method, const char *csv,
                 const char *summary, const char *svg)
{
    static const gym_output_writers writers = {write_csv, print_summary, write_figures};
    clutter_trace tr;
    clutter_summary sum;
    if (mode != GYM_MODE_SAFE && mode != GYM_MODE_SMOOTH) {
        fprintf(stderr, "sbik-gym: the clutter scenario runs in --mode safe or smooth\n");
        return 2;
    }
    sbik_status st = clutter_run_with(mode, CLUTTER_STEPS, method, &tr);
    if (SBIK_FAILED(st)) {
        fprintf(stderr, "sbik-gym: setup failed: %s\n", sbik_status_str(st));
        return 1;
    }
    clutter_summarize(&tr, &sum);
    int rc = gym_write_outputs(&writers, &tr, &sum, csv, summary, svg);
    clutter_trace_free(&tr);
    return rc;
}
