/*
 * vec.h - the vector kernels that the library's loops inline (the public
 * sbik_dot and sbik_norm of linalg.c are their out-of-line forms).
 */
#ifndef SBIK_VEC_H
#define SBIK_VEC_H

#include "sbik/sbik_linalg.h"
#include "real_math.h"

/* x . y over n, with two accumulators so that the additions of a short
 * dot product are not one chain of dependent latencies. They start from
 * the first two products, not from 0: GCC may not drop an added 0 (0 + -0
 * is +0), which cost two instructions per dot on the Cortex-M4F. The one
 * difference is the sign of an exactly zero dot (-0 where all products
 * are -0), which nothing reads: comparisons take -0 as 0, no dot is a
 * divisor unless tested nonzero first, and the one reader of a sign, the
 * pointing angle's atan2 (chain_tasks.c), gets unit vectors whose dot and
 * cross product are never both zero. */
static inline sbik_real sbik_vdot(int n, const sbik_real *x, const sbik_real *y)
{
    if (n < 2) return n == 1 ? x[0] * y[0] : 0;
    sbik_real a0 = x[0] * y[0], a1 = x[1] * y[1];
    int i = 2;
    for (; i + 1 < n; i += 2) {
        a0 += x[i] * y[i];
        a1 += x[i + 1] * y[i + 1];
    }
    if (i < n) a0 += x[i] * y[i];
    return a0 + a1;
}

/* ||x||: sqrt(x . x) while the square is in the safe band (real_math.h; a
 * Jacobian row or a column of the small matrices met here, in any sane
 * units), sbik_norm's scaling only where it could over- or underflow.
 * plain (may be NULL) receives whether the plain form was used. */
static inline sbik_real sbik_vnorm(int n, const sbik_real *x, int *plain)
{
    sbik_real x2 = sbik_vdot(n, x, x);
    int safe = sbik_square_is_safe(x2);
    if (plain) *plain = safe;
    return safe ? sbik_sqrt(x2) : sbik_norm(n, x);
}

#endif /* SBIK_VEC_H */
