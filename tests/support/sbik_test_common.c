/* sbik_test_common.c - framework-free test helpers (see sbik_test_common.h). */
#include <math.h>
#include <string.h>
#include "sbik_test_common.h"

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
    return sqrt(-2.0 * log(u1)) * cos(2.0 * TEST_PI * u2);
}

int test_all_finite(int count, const sbik_real *x)
{
    for (int i = 0; i < count; i++)
        if (!isfinite(x[i])) return 0;
    return 1;
}

void test_poison(void *p, size_t size)
{
    memset(p, TEST_UNTOUCHED, size);
}

int test_untouched(const void *p, size_t size)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < size; i++)
        if (b[i] != TEST_UNTOUCHED) return 0;
    return 1;
}
