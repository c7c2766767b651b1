/*
 * test_kernels.c - the small dense kernels of sbik_linalg.h: products on
 * small integer matrices (exact in both scalar types, so the expected values
 * are worked out by hand), the overflow-safe norm, the finiteness scan.
 */
#include <math.h>
#include "support/sbik_test.h"

static void test_mat_vec_integer_example(void **state)
{
    (void)state;
    /* [1 2 3; 4 5 6] [1 0 -1]^T = [-2 -2] */
    const sbik_real A[6] = {1, 2, 3, 4, 5, 6};
    const sbik_real x[3] = {1, 0, -1};
    sbik_real y[4] = {99, 99, 99, 99};
    sbik_mat_vec(2, 3, A, x, y);
    assert_near(y[0], -2, 0);
    assert_near(y[1], -2, 0);
    assert_near(y[2], 99, 0); /* nothing past m */
    /* a row vector and a column vector */
    const sbik_real r[4] = {1, -1, 2, -2}, ones[4] = {1, 1, 1, 1};
    sbik_mat_vec(1, 4, r, ones, y);
    assert_near(y[0], 0, 0);
    sbik_mat_vec(4, 1, r, ones, y);
    assert_near(y[0], 1, 0);
    assert_near(y[3], -2, 0);
}

static void test_mat_mul_integer_example(void **state)
{
    (void)state;
    /* [1 2; 3 4; 5 6] [7 8 9; 10 11 12] */
    const sbik_real A[6] = {1, 2, 3, 4, 5, 6};
    const sbik_real B[6] = {7, 8, 9, 10, 11, 12};
    const sbik_real expect[9] = {27, 30, 33, 61, 68, 75, 95, 106, 117};
    sbik_real C[10];
    C[9] = 99;
    sbik_mat_mul(3, 2, 3, A, B, C);
    assert_vec_near(9, C, expect, 0);
    assert_near(C[9], 99, 0);
    /* (1 x 3)(3 x 1): a dot product; (3 x 1)(1 x 3): an outer product */
    const sbik_real u[3] = {1, 2, 3}, v[3] = {4, -5, 6};
    sbik_mat_mul(1, 3, 1, u, v, C);
    assert_near(C[0], 12, 0);
    sbik_mat_mul(3, 1, 3, u, v, C);
    const sbik_real outer[9] = {4, -5, 6, 8, -10, 12, 12, -15, 18};
    assert_vec_near(9, C, outer, 0);
}

static void test_dot_and_norm_small_examples(void **state)
{
    (void)state;
    const sbik_real x[4] = {1, 2, 3, 4}, y[4] = {-1, 1, -1, 1};
    assert_near(sbik_dot(4, x, y), 2, 0);
    assert_near(sbik_dot(0, x, y), 0, 0);
    const sbik_real p[2] = {3, -4};
    assert_near(sbik_norm(2, p), 5, 2 * TEST_EPS * 5);
    const sbik_real z[3] = {0, 0, 0};
    assert_near(sbik_norm(3, z), 0, 0);
    assert_near(sbik_norm(0, x), 0, 0);
    const sbik_real neg = SBIK_R(-2.5);
    assert_near(sbik_norm(1, &neg), 2.5, 0);
}

/* Entries whose squares overflow the scalar type: 3k and 4k give 5k. */
static void test_norm_does_not_overflow(void **state)
{
    (void)state;
#ifdef SBIK_USE_FLOAT
    const double big = 1e30; /* (1e30)^2 overflows float */
#else
    const double big = 1e200;
#endif
    const sbik_real p[3] = {(sbik_real)(3 * big), 0, (sbik_real)(-4 * big)};
    double n = (double)sbik_norm(3, p);
    assert_true(isfinite(n));
    assert_near(n, 5 * big, 4 * TEST_EPS * 5 * big);
}

/* Against a double reference on random vectors of every length to 96. */
static void test_norm_matches_reference(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 21);
    sbik_real x[96];
    for (int n = 1; n <= 96; n++) {
        double scale = pow(10.0, test_rng_range(&rng, -8, 8)), acc = 0.0;
        for (int i = 0; i < n; i++) {
            x[i] = (sbik_real)(scale * test_rng_normal(&rng));
            acc += (double)x[i] * (double)x[i];
        }
        assert_near(sbik_norm(n, x), sqrt(acc), 2.0 * n * TEST_EPS * sqrt(acc));
    }
}

static void test_all_finite_finds_every_position(void **state)
{
    (void)state;
    sbik_real x[17];
    for (int i = 0; i < 17; i++) x[i] = (sbik_real)i - 8;
    assert_int_equal(sbik_all_finite(17, x), 1);
    assert_int_equal(sbik_all_finite(0, x), 1);
    const sbik_real bad[3] = {(sbik_real)NAN, (sbik_real)INFINITY, -(sbik_real)INFINITY};
    for (int pos = 0; pos < 17; pos++) {
        sbik_real keep = x[pos];
        for (int b = 0; b < 3; b++) {
            x[pos] = bad[b];
            assert_int_equal(sbik_all_finite(17, x), 0);
            /* a bad value past n is not looked at */
            assert_int_equal(sbik_all_finite(pos, x), 1);
        }
        x[pos] = keep;
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mat_vec_integer_example),
        cmocka_unit_test(test_mat_mul_integer_example),
        cmocka_unit_test(test_dot_and_norm_small_examples),
        cmocka_unit_test(test_norm_does_not_overflow),
        cmocka_unit_test(test_norm_matches_reference),
        cmocka_unit_test(test_all_finite_finds_every_position),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
