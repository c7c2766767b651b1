/*
 * check.h - the target image's own small test framework (cmocka does not
 * build for bare metal): checks that count failures and print where, test
 * functions run by name, and a nonzero exit status when anything failed.
 * Output goes through newlib's stdio to semihosting.
 */
#ifndef SBIK_TARGET_CHECK_H
#define SBIK_TARGET_CHECK_H

#include "sbik/sbik.h"
#include "../support/sbik_test_common.h" /* the random generator, shared with the host tests */

/* Fails unless cond holds. */
#define CHECK(cond) check_true((cond) ? 1 : 0, #cond, __FILE__, __LINE__)
/* Fails unless |a - b| <= tol; NaN fails. */
#define CHECK_NEAR(a, b, tol) \
    check_near((double)(a), (double)(b), (double)(tol), #a, #b, __FILE__, __LINE__)
/* Fails unless the integers are equal. */
#define CHECK_EQ(a, b) check_eq((long)(a), (long)(b), #a, #b, __FILE__, __LINE__)
/* Fails unless every |a[i] - b[i]| <= tol. */
#define CHECK_VEC_NEAR(n, a, b, tol) \
    check_vec_near((n), (a), (b), (double)(tol), #a, #b, __FILE__, __LINE__)

int check_true(int ok, const char *what, const char *file, int line);
int check_near(double a, double b, double tol, const char *sa, const char *sb, const char *file,
               int line);
int check_eq(long a, long b, const char *sa, const char *sb, const char *file, int line);
int check_vec_near(int n, const sbik_real *a, const sbik_real *b, double tol, const char *sa,
                   const char *sb, const char *file, int line);

typedef void (*check_fn)(void);

/* Run one test: prints its name and PASS or FAIL with its failed checks. */
void check_run(const char *name, check_fn fn);
/* Skip one test this image's configuration cannot run: prints its name and
 * why (a skipped test is neither run nor failed). */
void check_skip(const char *name, const char *why);
/* Tests run, failed and skipped so far. */
int check_tests_run(void);
int check_tests_failed(void);
int check_tests_skipped(void);

/* Tolerance scale of the build's scalar (float on the target). */
#define CHECK_EPS ((double)SBIK_REAL_EPSILON)

#endif /* SBIK_TARGET_CHECK_H */
