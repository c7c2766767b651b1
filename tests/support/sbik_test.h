/*
 * sbik_test.h - what every test file shares: a tolerance assert that fails
 * on NaN, guard bytes around output buffers, a seeded random generator that
 * gives the same numbers on every machine, and tolerances scaled to the
 * scalar type. Include after <cmocka.h>'s prerequisites.
 */
#ifndef SBIK_TEST_H
#define SBIK_TEST_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include "sbik/sbik.h"

/* Machine epsilon of the build's scalar, as double. */
#define TEST_EPS ((double)SBIK_REAL_EPSILON)

/* Fails unless |a - b| <= tol; NaN in a, b or tol fails (cmocka 1.1's own
 * float assert lets NaN through). */
#define assert_near(a, b, tol) \
    sbik_test_assert_near((double)(a), (double)(b), (double)(tol), #a, #b, __FILE__, __LINE__)
void sbik_test_assert_near(double a, double b, double tol, const char *sa, const char *sb,
                           const char *file, int line);

/* Fails unless every |a[i] - b[i]| <= tol. */
#define assert_vec_near(n, a, b, tol) \
    sbik_test_assert_vec_near((n), (a), (b), (double)(tol), #a, #b, __FILE__, __LINE__)
void sbik_test_assert_vec_near(int n, const sbik_real *a, const sbik_real *b, double tol,
                               const char *sa, const char *sb, const char *file, int line);

/* Deterministic generator (xorshift64*), independent of libc's rand. */
typedef struct { uint64_t state; } test_rng;
void test_rng_seed(test_rng *rng, uint64_t seed);
uint64_t test_rng_next(test_rng *rng);
double test_rng_uniform(test_rng *rng);             /* [0, 1) */
double test_rng_range(test_rng *rng, double lo, double hi);
double test_rng_normal(test_rng *rng);              /* standard normal */

/* Guard bytes: a buffer of `size` bytes with GUARD_BYTES of pattern on both
 * sides. guard_init fills everything with the pattern and returns the usable
 * middle; guard_check fails the test if a pattern byte changed. */
#define GUARD_BYTES 64
#define GUARD_PATTERN 0xA5
void *guard_init(unsigned char *raw, size_t size);
void guard_check_at(const unsigned char *raw, size_t size, const char *file, int line);
#define guard_check(raw, size) guard_check_at((raw), (size), __FILE__, __LINE__)
#define GUARDED_SIZE(size) ((size) + 2 * GUARD_BYTES)

#endif /* SBIK_TEST_H */
