/*
 * sbik-gym - run docs/gym.md's case study (or the block scenario of
 * tools/gym/README.md): CSV, summary, SVG figures.
 *
 *   sbik-gym [--mode paper|safe|hyst|smooth] [--scenario paper|block|panda|clutter]
 *            [--composition nsb|lexicographic] [--select norm|errors] [--search N]
 *            [--csv FILE] [--summary FILE] [--svg DIR] [--no-csv]
 *
 * CSV to standard output unless --csv names a file ("-" is standard output);
 * the summary to standard error unless --summary names a file, so it never
 * mixes with the CSV. Exit 0 on success, 1 when the run or a write fails,
 * 2 on a bad command line.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "run.h"
#include "figures.h"
#include "panda_main.h"
#include "outputs.h"

static void usage(FILE *f)
{
    fputs("usage: sbik-gym [--mode paper|safe|hyst|smooth]\n"
          "                [--scenario paper|block|panda|clutter]\n"
          "                [--composition nsb|lexicographic] [--select norm|errors] [--search N]\n"
          "                [--csv FILE|-] [--no-csv] [--summary FILE|-] [--svg DIR]\n"
          "       sbik-gym --help\n"
          "  --mode      docs/gym.md's mode (default safe)\n"
          "  --scenario  paper: docs/gym.md's run (default); block: tools/gym/README.md;\n"
          "              panda: the Franka Panda (docs/panda.md);\n"
          "              clutter: the Panda in a shelf (docs/clutter.md; safe, smooth)\n"
          "  --composition  nsb (the paper's, default) or lexicographic (reference §4.1)\n"
          "  --select    norm (the paper's, default) or errors (reference §5.1)\n"
          "  --search    N > 0: the bounded search of reference §5.2 with a budget of N\n"
          "              candidates; 0: the whole tree (default)\n"
          "  --csv       write the CSV there (default: standard output)\n"
          "  --no-csv    write no CSV\n"
          "  --summary   write the summary there (default: standard error)\n"
          "  --svg       write the figures into DIR (created if missing)\n",
          f);
}

static int write_csv(FILE *f, const void *tr)
{
    return gym_write_csv(f, tr);
}

static int print_summary(FILE *f, const void *tr, const void *sum)
{
    return gym_print_summary(f, tr, sum);
}

static int write_figures(const void *tr, const char *dir)
{
    return gym_write_figures(tr, dir);
}

int main(int argc, char **argv)
{
    static const gym_output_writers writers = {write_csv, print_summary, write_figures};
    gym_mode mode = GYM_MODE_SAFE;
    gym_scenario sc = GYM_SCENARIO_PAPER;
    const char *csv = "-", *summary = NULL, *svg = NULL;
    gym_trace tr;
    gym_summary sum;
    sbik_status st;
    int i, rc = 0, panda = 0, clutter = 0, has_method = 0;
    sbik_method_settings method;
    sbik_method_settings_default(&method);

    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--no-csv") == 0) {
            csv = NULL;
            continue;
        }
        if (!v) {
            fprintf(stderr, "sbik-gym: %s needs a value\n", a);
            usage(stderr);
            return 2;
        }
        if (strcmp(a, "--mode") == 0) {
            if (strcmp(v, "paper") == 0)
                mode = GYM_MODE_PAPER;
            else if (strcmp(v, "safe") == 0)
                mode = GYM_MODE_SAFE;
            else if (strcmp(v, "hyst") == 0)
                mode = GYM_MODE_HYST;
            else if (strcmp(v, "smooth") == 0)
                mode = GYM_MODE_SMOOTH;
            else {
                fprintf(stderr, "sbik-gym: unknown mode '%s'\n", v);
                return 2;
            }
        } else if (strcmp(a, "--scenario") == 0) {
            if (strcmp(v, "paper") == 0)
                sc = GYM_SCENARIO_PAPER;
            else if (strcmp(v, "block") == 0)
                sc = GYM_SCENARIO_BLOCK;
            else if (strcmp(v, "panda") == 0)
                panda = 1;
            else if (strcmp(v, "clutter") == 0)
                clutter = 1;
            else {
                fprintf(stderr, "sbik-gym: unknown scenario '%s'\n", v);
                return 2;
            }
        } else if (strcmp(a, "--composition") == 0) {
            if (strcmp(v, "nsb") == 0)
                method.composition = SBIK_COMPOSITION_NSB;
            else if (strcmp(v, "lexicographic") == 0)
                method.composition = SBIK_COMPOSITION_LEXICOGRAPHIC;
            else {
                fprintf(stderr, "sbik-gym: unknown composition '%s' (nsb or lexicographic)\n", v);
                return 2;
            }
            has_method = 1;
        } else if (strcmp(a, "--select") == 0) {
            if (strcmp(v, "norm") == 0)
                method.selection = SBIK_SELECTION_NORM;
            else if (strcmp(v, "errors") == 0)
                method.selection = SBIK_SELECTION_ERRORS;
            else {
                fprintf(stderr, "sbik-gym: unknown selection '%s' (norm or errors)\n", v);
                return 2;
            }
            has_method = 1;
        } else if (strcmp(a, "--search") == 0) {
            char *end;
            long budget = strtol(v, &end, 10);
            if (*end != '\0' || budget < 0 || budget > SBIK_SEARCH_BUDGET) {
                fprintf(stderr, "sbik-gym: --search takes 0 .. SBIK_SEARCH_BUDGET = %d, not '%s'\n",
                        SBIK_SEARCH_BUDGET, v);
                return 2;
            }
            method.search = budget > 0 ? SBIK_SEARCH_BOUNDED : SBIK_SEARCH_EXHAUSTIVE;
            if (budget > 0) method.budget = (int)budget;
            has_method = 1;
        } else if (strcmp(a, "--csv") == 0) {
            csv = v;
        } else if (strcmp(a, "--summary") == 0) {
            summary = v;
        } else if (strcmp(a, "--svg") == 0) {
            svg = v;
        } else {
            fprintf(stderr, "sbik-gym: unknown option '%s'\n", a);
            usage(stderr);
            return 2;
        }
        i++;
    }

    if (panda) return panda_main(mode, has_method ? &method : NULL, csv, summary, svg);
    if (clutter) return clutter_main(mode, has_method ? &method : NULL, csv, summary, svg);
    st = gym_run_with(sc, mode, has_method ? &method : NULL, &tr);
    if (SBIK_FAILED(st)) {
        fprintf(stderr, "sbik-gym: setup failed: %s\n", sbik_status_str(st));
        return 1;
    }

    gym_summarize(&tr, &sum);
    rc = gym_write_outputs(&writers, &tr, &sum, csv, summary, svg);
    gym_trace_free(&tr);
    return rc;
}
