/*
 * la_check.h - reference linear algebra for the SVD / pseudoinverse tests,
 * computed in double whatever the build's scalar, so that every expected
 * value comes from a construction in the test and not from the library.
 *
 * Matrices are row-major like the library's: (i, j) of an m x n at [i*n + j].
 */
#ifndef LA_CHECK_H
#define LA_CHECK_H

#include <stddef.h>
#include "support/sbik_test.h"

/* Largest dimension any test matrix has (rows of the SVD cap). */
#define LA_MAX SBIK_SVD_MAX_ROWS

/* 1 when the SVD accepts an m x n matrix (sbik_linalg.h's caps). */
int la_shape_ok(int m, int n);

/* Random matrices, in double. */
void la_gaussian(test_rng *rng, int m, int n, double *A);
/* A random n x n orthogonal matrix: a product of min(n, 16) Householder reflections. */
void la_orthogonal(test_rng *rng, int n, double *Q);
/* A (m x n) = sum_{i<k} s[i] Q1(:, i) Q2(:, i)^T, Q1 m x m, Q2 n x n orthogonal. */
void la_compose(int m, int n, int k, const double *Q1, const double *s, const double *Q2,
                double *A);
/* C (m x p) = A (m x n) B (n x p), in double. */
void la_mul(int m, int n, int p, const double *A, const double *B, double *C);

/* Conversions between the build's scalar and double. */
void la_round(int count, const double *a, sbik_real *out);
void la_widen(int count, const sbik_real *a, double *out);

/* Frobenius norm of count values, in double. */
double la_frob(int count, const double *a);
double la_frob_real(int count, const sbik_real *a);
/* Frobenius norm of a - b. */
double la_frob_diff(int count, const double *a, const double *b);
/* max over i, j of |(Q^T Q)_ij - delta_ij| for a rows x cols Q. */
double la_orth_err(int rows, int cols, const sbik_real *Q);
/* || U diag(s) V^T - A ||_F with U m x r, V n x r, r = min(m, n). */
double la_recon_err(int m, int n, const sbik_real *A, const sbik_real *U, const sbik_real *s,
                    const sbik_real *V);
/* || X - X^T ||_F of an n x n matrix. */
double la_asym(int n, const double *X);

/* The damping law of reference §2, written from docs/reference.md, in double. */
double la_gain(double eps, double lambda_max, double tol, double s);

/* Heap buffers with guard bytes on both sides (see sbik_test.h). */
typedef struct {
    unsigned char *raw;
    size_t size;
} la_guarded;
void *la_guard_alloc(la_guarded *g, size_t size);
void la_guard_check_at(const la_guarded *g, const char *file, int line);
#define la_guard_check(g) la_guard_check_at((g), __FILE__, __LINE__)
void la_guard_free(la_guarded *g);

#endif /* LA_CHECK_H */
