/*
 * rowspace_internal.h - the row space of a wide matrix by Householder LQ
 * (rowspace.c), for the folds of multi-row tasks (enumerate.c, reference
 * §4): W = L Q with L lower triangular (rows x rows) and Q (rows x n) with
 * orthonormal rows. W's singular values are L's, W's right singular
 * vectors are Q^T times L's, and where every singular value is undamped
 * W^+ W is Q^T Q.
 */
#ifndef SBIK_ROWSPACE_INTERNAL_H
#define SBIK_ROWSPACE_INTERNAL_H

#include "sbik/sbik_linalg.h"

/* W (rows x n, row-major, 1 <= rows <= n, rows <= SBIK_SVD_MAX_COLS) = L Q:
 * Q (rows x n, row-major) with orthonormal rows and Lt = L^T (rows x rows,
 * row-major, upper triangular); H (rows x n) is scratch; W is left as it
 * was. Returns 0, with Q and Lt undefined, where the plain formulas cannot
 * be trusted at W's scale: an entry above SBIK_SCALE_HIGH, or a reflected
 * tail that is not zero but whose square is outside the safe band
 * (real_math.h; underflowed to zero included).
 * The caller then takes the SVD of W itself. */
int sbik_lq(int rows, int n, const sbik_real *W, sbik_real *H, sbik_real *Q, sbik_real *Lt);

/* A lower bound of the smallest singular value of L Q (from Lt = L^T, Q's
 * rows n long): (1 - delta) / ||L^-1||_F, where delta covers the rounding
 * of the inverse and of the LQ. 0 when there is no such bound worth the
 * name: a zero pivot, an inverse that overflows, or a condition number
 * beyond 1 / (16 (rows + n) eps). Never NaN. */
sbik_real sbik_lq_min_singular_bound(int rows, int n, const sbik_real *Lt);

/* v (n) = Q^T u for u of length rows. */
void sbik_lq_map(int rows, int n, const sbik_real *Q, const sbik_real *u, sbik_real *v);

#endif /* SBIK_ROWSPACE_INTERNAL_H */
