/*
 * compiler.h - the library's one set of compiler hints, each a plain
 * no-op where the compiler does not know it (C99 has none of them): what
 * it asks for, and why the hot path wants it, is said where it is used.
 *
 *   SBIK_ALWAYS_INLINE  a helper of a hot loop inlined whatever the
 *                       compiler's size limits say (a call per candidate
 *                       or per level costs more than the body)
 *   SBIK_NOINLINE       a function kept in a frame of its own (stack depth,
 *                       registers of the caller)
 *   SBIK_FLATTEN        every call inside inlined into it, the function
 *                       itself out of line: an instance of the walk for a
 *                       constant joint count (enumerate.c)
 *   SBIK_IS_CONSTANT    whether a value is a constant once inlined: the
 *                       fast paths of a walk for a constant joint count
 *   SBIK_UNROLL         the next loop unrolled completely where its count
 *                       is a small constant (the joint count of such an
 *                       instance, a 3x7 LQ's rows): GCC's -O2 unrolls a
 *                       constant loop only where that does not grow the
 *                       code, and a 4- or 7-step loop over the joints
 *                       would keep its counter, test and branch. Where the
 *                       count is known only at run time the loop is
 *                       unrolled eight times with a remainder (code, not
 *                       speed): a file that compiles code for such sizes
 *                       alone defines SBIK_NO_UNROLL before including this
 *                       header (rowspace_any.c). Kept on the loops where
 *                       the unrolling was measured to gain (enumerate.c's
 *                       specialisation layer and rowspace.c say how much).
 *
 * and the instances themselves: SBIK_SPECIALISES(N), whether code is
 * compiled for N joints as a constant (sbik_config.h's
 * SBIK_SPECIALISED_JOINTS: the walk of enumerate.c, and for 7 the 3x7 LQ of
 * rowspace.c).
 */
#ifndef SBIK_COMPILER_H
#define SBIK_COMPILER_H

#include "sbik/sbik_config.h"

#if defined(__GNUC__)
#define SBIK_ALWAYS_INLINE inline __attribute__((always_inline))
#define SBIK_NOINLINE __attribute__((noinline))
#define SBIK_FLATTEN __attribute__((flatten, noinline))
#else
#define SBIK_ALWAYS_INLINE inline
#define SBIK_NOINLINE
#define SBIK_FLATTEN
#endif
#if defined(__GNUC__) && !defined(SBIK_NO_UNROLL)
#define SBIK_UNROLL _Pragma("GCC unroll 8")
#else
#define SBIK_UNROLL
#endif

/* Whether n is a constant where the compiler sees it (inside a walk for a
 * constant joint count, once inlined): code worth its flash only there.
 * 0 without GCC's builtin, and at -O0. */
#if defined(__GNUC__)
#define SBIK_IS_CONSTANT(n) __builtin_constant_p(n)
#else
#define SBIK_IS_CONSTANT(n) 0
#endif

#define SBIK_SPECIALISES(N) ((N) <= SBIK_MAX_JOINTS && ((SBIK_SPECIALISED_JOINTS >> (N)) & 1))

#endif /* SBIK_COMPILER_H */
