/*
 * fuzz_check.h - what the libFuzzer harnesses share (tests/fuzz/, make
 * fuzz): a check that aborts, so that a broken promise is a finding, and a
 * reader of the fuzzer's bytes; the tests' framework-free helpers
 * (tests/support/sbik_test_common.h) come with it. A new harness is one file
 * tests/fuzz/fuzz_NAME.c defining LLVMFuzzerTestOneInput, with its seeds in
 * tests/fuzz/corpus/NAME/ and optionally tests/fuzz/NAME.dict; sources it
 * needs beyond the library go in one line FUZZ_EXTRA_NAME of
 * mk/reliability.mk.
 */
#ifndef SBIK_FUZZ_CHECK_H
#define SBIK_FUZZ_CHECK_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sbik/sbik.h"
#include "../support/sbik_test_common.h" /* test_all_finite, test_poison, test_untouched */

#define FUZZ_CHECK(cond)                                                               \
    do {                                                                               \
        if (!(cond)) {                                                                 \
            fprintf(stderr, "%s:%d: broken promise: %s\n", __FILE__, __LINE__, #cond); \
            abort();                                                                   \
        }                                                                              \
    } while (0)

/* The fuzzer's bytes, consumed from the front; zeros once used up. */
typedef struct {
    const uint8_t *data;
    size_t size, at;
} fuzz_input;

static inline uint8_t fuzz_byte(fuzz_input *in)
{
    return in->at < in->size ? in->data[in->at++] : 0;
}

static inline uint32_t fuzz_u32(fuzz_input *in)
{
    uint32_t v = 0;
    for (int i = 0; i < 4; i++) v = (v << 8) | fuzz_byte(in);
    return v;
}

/* A scalar: one byte picks a class, so that the interesting values (zero,
 * tiny, huge, denormal, NaN, Inf, the range's edges) come often and raw bit
 * patterns cover the rest. */
static inline sbik_real fuzz_real(fuzz_input *in)
{
    static const double special[] = {
        0.0,   1.0,    -1.0, 0.5,   1e-300, -1e300, 1e300, 4.9e-324, -1.0e-310, 1e38, 1.2e-38,
        1e-45, 3.4e38, 1e19, 1e154, 1e-154, 1e50,   1e-50, 1e8,      1e-10,     2e8,  2e50};
    uint8_t kind = fuzz_byte(in);
    if (kind < 96) {
        /* a moderate value: sign, 8 bits of mantissa, an exponent near 0 */
        int e = (int)(fuzz_byte(in) % 41) - 20;
        double m = (double)fuzz_byte(in) / 16.0;
        return (sbik_real)((kind & 1 ? -m : m) * pow(2.0, e));
    }
    if (kind < 160) return (sbik_real)special[kind % (sizeof special / sizeof special[0])];
    if (kind < 176) return (sbik_real)(kind & 1 ? NAN : (kind & 2 ? -INFINITY : INFINITY));
    sbik_real x;
    uint8_t raw[sizeof x];
    for (size_t i = 0; i < sizeof x; i++) raw[i] = fuzz_byte(in);
    memcpy(&x, raw, sizeof x);
    return x;
}

static inline int fuzz_all_zero(int n, const sbik_real *x)
{
    for (int i = 0; i < n; i++) {
        if (x[i] != 0) return 0;
    }
    return 1;
}

#endif /* SBIK_FUZZ_CHECK_H */
