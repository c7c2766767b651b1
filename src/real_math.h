/* real_math.h - libm functions for sbik_real, so that the float build calls
 * the float functions and nothing is promoted to double behind our back. */
#ifndef SBIK_REAL_MATH_H
#define SBIK_REAL_MATH_H

#include <math.h>
#include "sbik/sbik_types.h"

#ifdef SBIK_USE_FLOAT
static inline sbik_real sbik_sqrt(sbik_real x) { return sqrtf(x); }
static inline sbik_real sbik_fabs(sbik_real x) { return fabsf(x); }
static inline sbik_real sbik_floor(sbik_real x) { return floorf(x); }
#define SBIK_REAL_MIN 1.17549435e-38f /* FLT_MIN */
#else
static inline sbik_real sbik_sqrt(sbik_real x) { return sqrt(x); }
static inline sbik_real sbik_fabs(sbik_real x) { return fabs(x); }
static inline sbik_real sbik_floor(sbik_real x) { return floor(x); }
#define SBIK_REAL_MIN 2.2250738585072014e-308 /* DBL_MIN */
#endif

#endif /* SBIK_REAL_MATH_H */
