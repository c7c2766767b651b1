/*
 * sbik_config.h - compile-time limits of sbik.
 *
 * Every buffer of the library is sized from these numbers, so they are the
 * whole memory budget: change them with -D on the compiler command line or
 * by naming a header of your own in SBIK_USER_CONFIG (it is included first).
 * Contradictions stop the build.
 */
#ifndef SBIK_CONFIG_H
#define SBIK_CONFIG_H

#ifdef SBIK_USER_CONFIG
#include SBIK_USER_CONFIG
#endif

/*
 * An installed sbik (make install) carries the configuration its archive
 * was built with in sbik_installed_double.h / sbik_installed_float.h; the
 * installed copy of this header defines SBIK_INSTALLED, so those values
 * are the defaults of every program compiled against it. A limit given
 * with -D still wins, and the library then refuses the program's objects
 * (SBIK_ERR_CONFIG, sbik_abi.h); define SBIK_CHECK_CONFIG_AT_COMPILE_TIME to
 * make that a compile error instead.
 */
/* make install: the installed configuration goes here */
#if defined(SBIK_INSTALLED) && !defined(SBIK_NO_INSTALLED_CONFIG)
#ifdef SBIK_USE_FLOAT
#include "sbik_installed_float.h"
#else
#include "sbik_installed_double.h"
#endif
#endif

/* Largest number of joints (degrees of freedom) a solver can have. */
#ifndef SBIK_MAX_JOINTS
#define SBIK_MAX_JOINTS 12
#endif

/* Largest number of tasks (equality and set-based together) of a solver. */
#ifndef SBIK_MAX_TASKS
#define SBIK_MAX_TASKS 16
#endif

/* Largest number of rows of one equality task (a set-based task has one). */
#ifndef SBIK_MAX_TASK_ROWS
#define SBIK_MAX_TASK_ROWS 6
#endif

/*
 * K of reference §5: at most this many active set-based tasks are enumerated
 * (2^K candidates); further active ones are always included. Bounds the
 * worst-case work of a step.
 */
#ifndef SBIK_MAX_ENUMERATED
#define SBIK_MAX_ENUMERATED 8
#endif

/*
 * The bounded search of reference §5.2 (issue 20's method stage, off by
 * default): with more than SBIK_SEARCH_ABOVE active set-based tasks a step
 * that asks for it walks at most SBIK_SEARCH_BUDGET candidates (a run-time
 * budget may be lower), deciding every active task, instead of the 2^K
 * tree; at or below the threshold it walks the tree. A threshold above K
 * is a configuration error: below it the tree must hold every task.
 */
#ifndef SBIK_SEARCH_BUDGET
#define SBIK_SEARCH_BUDGET 24
#endif
#ifndef SBIK_SEARCH_ABOVE
#define SBIK_SEARCH_ABOVE (SBIK_MAX_ENUMERATED < 4 ? SBIK_MAX_ENUMERATED : 4)
#endif

/* Largest number of rows of a stacked Jacobian (reference §4's J_<t); the SVD's
 * row cap. The default is every row of every task. */
#ifndef SBIK_MAX_STACK_ROWS
#define SBIK_MAX_STACK_ROWS (SBIK_MAX_TASKS * SBIK_MAX_TASK_ROWS)
#endif

/* Cap on the sweeps of the one-sided Jacobi SVD: bounds its work. Small
 * matrices converge in well under ten sweeps. */
#ifndef SBIK_SVD_MAX_SWEEPS
#define SBIK_SVD_MAX_SWEEPS 30
#endif

/*
 * The joint counts whose candidate walk (src/enumerate.c) is also compiled
 * with the count as a constant, which unrolls its loops over the joints:
 * bit n set for n joints (2 <= n <= 8 and n <= SBIK_MAX_JOINTS are used).
 * Other counts take the generic walk; the results are the same to the bit.
 * Each count costs flash (docs/flash.md: about 9 KB on a Cortex-M4F for 4
 * joints, more for 7, which also brings the 3x7 instance of the row-space
 * LQ, src/rowspace.c; and where the method stage is enabled its two walks,
 * src/method_walk.c, about 22 KB more); 0 keeps only the generic walk,
 * (1 << 6) only a 6-joint arm's.
 *
 * The default is the count the configuration names: SBIK_MAX_JOINTS itself
 * where it is 2..8 (a firmware sizes its limits to its robot, since they
 * are its whole memory budget, and then carries that arm's walk and no
 * other). A larger maximum names no count the walk can take as a constant
 * (the default 12 is a host's general build: the tools, the gym and the
 * benches, whose arms are the gym's planar 4 and the Panda's 7), so it
 * keeps those two.
 */
#ifndef SBIK_SPECIALISED_JOINTS
#if SBIK_MAX_JOINTS >= 2 && SBIK_MAX_JOINTS <= 8
#define SBIK_SPECIALISED_JOINTS (1 << SBIK_MAX_JOINTS)
#else
#define SBIK_SPECIALISED_JOINTS ((1 << 4) | (1 << 7))
#endif
#endif

/* C99 compile-time assertion. */
#define SBIK_STATIC_ASSERT(name, cond) typedef char sbik_check_##name[(cond) ? 1 : -1]

#if SBIK_MAX_JOINTS < 1
#error "SBIK_MAX_JOINTS must be at least 1"
#endif
#if SBIK_MAX_TASKS < 1 || SBIK_MAX_TASKS > 32
#error "SBIK_MAX_TASKS must be within 1..32 (task masks are 32-bit)"
#endif
#if SBIK_MAX_TASK_ROWS < 1
#error "SBIK_MAX_TASK_ROWS must be at least 1"
#endif
#if SBIK_MAX_ENUMERATED < 0 || SBIK_MAX_ENUMERATED > 16
#error "SBIK_MAX_ENUMERATED (K) must be within 0..16"
#endif
#if SBIK_MAX_ENUMERATED > SBIK_MAX_TASKS
#error "SBIK_MAX_ENUMERATED cannot exceed SBIK_MAX_TASKS"
#endif
#if SBIK_SEARCH_BUDGET < 1
#error "SBIK_SEARCH_BUDGET must be at least 1"
#endif
#if SBIK_SEARCH_ABOVE < 0 || SBIK_SEARCH_ABOVE > SBIK_MAX_ENUMERATED
#error "SBIK_SEARCH_ABOVE must be within 0..SBIK_MAX_ENUMERATED"
#endif
#if SBIK_MAX_STACK_ROWS < SBIK_MAX_TASK_ROWS
#error "SBIK_MAX_STACK_ROWS must hold at least one task"
#endif
#if SBIK_SVD_MAX_SWEEPS < 1
#error "SBIK_SVD_MAX_SWEEPS must be at least 1"
#endif

#if defined(SBIK_CHECK_CONFIG_AT_COMPILE_TIME) && defined(SBIK_ARCHIVE_MAX_JOINTS)
#if SBIK_MAX_JOINTS != SBIK_ARCHIVE_MAX_JOINTS || SBIK_MAX_TASKS != SBIK_ARCHIVE_MAX_TASKS || \
    SBIK_MAX_TASK_ROWS != SBIK_ARCHIVE_MAX_TASK_ROWS ||                                       \
    SBIK_MAX_ENUMERATED != SBIK_ARCHIVE_MAX_ENUMERATED ||                                     \
    SBIK_MAX_STACK_ROWS != SBIK_ARCHIVE_MAX_STACK_ROWS ||                                     \
    SBIK_SVD_MAX_SWEEPS != SBIK_ARCHIVE_SVD_MAX_SWEEPS
#error "sbik limits differ from the installed archive's (sbik_installed_*.h)"
#endif
#endif

#endif /* SBIK_CONFIG_H */
