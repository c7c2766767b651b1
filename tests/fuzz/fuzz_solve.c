/*
 * fuzz_solve.c - the sbik-solve text format (tools/solve) with the solver
 * behind it. Promise checked on every input: exit 0 prints a finite qdot,
 * exit 1 (a refusal) a zero qdot, exit 2 (malformed) nothing on stdout;
 * never a crash, a leak or undefined behaviour (the sanitizers).
 */
#define _POSIX_C_SOURCE 200809L
#include "fuzz_check.h"
#include "problem.h"

/* The numbers after "qdot" on the line that starts with it. */
static int qdot_values(const char *out, double *v, int cap)
{
    const char *p = strstr(out, "\nqdot");
    if (!p) return -1;
    p += 5;
    int n = 0;
    while (*p == ' ' && n < cap) {
        char *end = NULL;
        v[n] = strtod(p, &end);
        if (end == p) return -1;
        n++;
        p = end;
    }
    return n;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) return 0;
    static FILE *sink = NULL;
    if (!sink) sink = fopen("/dev/null", "w");
    FILE *in = fmemopen((void *)(uintptr_t)data, size, "r");
    if (!in) return 0;
    char *out = NULL;
    size_t outlen = 0;
    FILE *o = open_memstream(&out, &outlen);
    int explain = size > 1 && (data[size - 1] & 1);
    int rc = sbik_solve_stream(in, "fuzz", explain, o, sink);
    fclose(o);
    fclose(in);
    FUZZ_CHECK(rc == SBIK_SOLVE_EXIT_OK || rc == SBIK_SOLVE_EXIT_REFUSED ||
               rc == SBIK_SOLVE_EXIT_MALFORMED);
    if (rc == SBIK_SOLVE_EXIT_MALFORMED) {
        FUZZ_CHECK(outlen == 0);
    } else {
        double v[SBIK_MAX_JOINTS + 1];
        int n = qdot_values(out, v, SBIK_MAX_JOINTS + 1);
        FUZZ_CHECK(n >= 1 && n <= SBIK_MAX_JOINTS);
        for (int i = 0; i < n; i++) {
            if (rc == SBIK_SOLVE_EXIT_OK)
                FUZZ_CHECK(isfinite(v[i]));
            else
                FUZZ_CHECK(v[i] == 0);
        }
    }
    free(out);
    return 0;
}
