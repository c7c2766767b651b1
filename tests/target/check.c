/* check.c - see check.h. */
#include <math.h>
#include <stdio.h>
#include "check.h"

static int current_failures;
static int tests_run;
static int tests_failed;
static int tests_skipped;

static void failed(void)
{
    current_failures += 1;
}

int check_true(int ok, const char *what, const char *file, int line)
{
    if (!ok) {
        printf("    %s:%d: check failed: %s\n", file, line, what);
        failed();
    }
    return ok;
}

int check_near(double a, double b, double tol, const char *sa, const char *sb, const char *file,
               int line)
{
    const double d = fabs(a - b);
    if (!(d <= tol)) {
        printf("    %s:%d: |%s - %s| = |%.9g - %.9g| = %.3g > %.3g\n", file, line, sa, sb, a, b, d,
               tol);
        failed();
        return 0;
    }
    return 1;
}

int check_eq(long a, long b, const char *sa, const char *sb, const char *file, int line)
{
    if (a != b) {
        printf("    %s:%d: %s = %ld, %s = %ld\n", file, line, sa, a, sb, b);
        failed();
        return 0;
    }
    return 1;
}

int check_vec_near(int n, const sbik_real *a, const sbik_real *b, double tol, const char *sa,
                   const char *sb, const char *file, int line)
{
    int i;
    for (i = 0; i < n; ++i) {
        const double d = fabs((double)a[i] - (double)b[i]);
        if (!(d <= tol)) {
            printf("    %s:%d: %s[%d] = %.9g, %s[%d] = %.9g: diff %.3g > %.3g\n", file, line, sa, i,
                   (double)a[i], sb, i, (double)b[i], d, tol);
            failed();
            return 0;
        }
    }
    return 1;
}

void check_run(const char *name, check_fn fn)
{
    current_failures = 0;
    fn();
    tests_run += 1;
    if (current_failures > 0) {
        tests_failed += 1;
        printf("FAIL %s (%d failed checks)\n", name, current_failures);
    } else {
        printf("ok   %s\n", name);
    }
}

void check_skip(const char *name, const char *why)
{
    tests_skipped += 1;
    printf("skip %s: %s\n", name, why);
}

int check_tests_run(void)
{
    return tests_run;
}

int check_tests_failed(void)
{
    return tests_failed;
}

int check_tests_skipped(void)
{
    return tests_skipped;
}
