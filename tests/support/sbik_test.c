/* sbik_test.c - shared test helpers (see sbik_test.h). */
#include <math.h>
#include <string.h>
#include "sbik_test.h"

void sbik_test_assert_near(double a, double b, double tol, const char *sa, const char *sb,
                           const char *file, int line)
{
    double d = fabs(a - b);
    if (!(d <= tol)) {
        fail_msg("%s:%d: |%s - %s| = |%.17g - %.17g| = %.3g > %.3g", file, line, sa, sb, a, b,
                 d, tol);
    }
}

void sbik_test_assert_vec_near(int n, const sbik_real *a, const sbik_real *b, double tol,
                               const char *sa, const char *sb, const char *file, int line)
{
    for (int i = 0; i < n; i++) {
        double d = fabs((double)a[i] - (double)b[i]);
        if (!(d <= tol)) {
            fail_msg("%s:%d: %s[%d] = %.17g vs %s[%d] = %.17g: diff %.3g > %.3g", file, line,
                     sa, i, (double)a[i], sb, i, (double)b[i], d, tol);
        }
    }
}

void test_rng_seed(test_rng *rng, uint64_t seed)
{
    rng->state = seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull;
    if (rng->state == 0) rng->state = 1;
}

uint64_t test_rng_next(test_rng *rng)
{
    uint64_t x = rng->state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    rng->state = x;
    return x * 0x2545F4914F6CDD1Dull;
}

double test_rng_uniform(test_rng *rng)
{
    return (double)(test_rng_next(rng) >> 11) * (1.0 / 9007199254740992.0);
}

double test_rng_range(test_rng *rng, double lo, double hi)
{
    return lo + (hi - lo) * test_rng_uniform(rng);
}

double test_rng_normal(test_rng *rng)
{
    /* Box-Muller; u1 kept away from 0 so the log is finite. */
    double u1 = (test_rng_uniform(rng) + 1e-300);
    double u2 = test_rng_uniform(rng);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

void *guard_init(unsigned char *raw, size_t size)
{
    memset(raw, GUARD_PATTERN, GUARDED_SIZE(size));
    return raw + GUARD_BYTES;
}

void guard_check_at(const unsigned char *raw, size_t size, const char *file, int line)
{
    for (size_t i = 0; i < GUARD_BYTES; i++) {
        if (raw[i] != GUARD_PATTERN) fail_msg("%s:%d: guard byte %zu before the buffer overwritten", file, line, GUARD_BYTES - i);
        if (raw[GUARD_BYTES + size + i] != GUARD_PATTERN) fail_msg("%s:%d: guard byte %zu after the buffer overwritten", file, line, i);
    }
}
