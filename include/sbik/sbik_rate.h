/*
 * sbik_rate.h - a fixed-rate runner and a controller that drives the solver
 * with it.
 *
 * The runner calls a function once per period on absolute deadlines
 * (release k = origin + k * period, computed in integers, so millions of
 * cycles do not drift), measures every cycle, handles overruns by a chosen
 * policy, and trips a watchdog after too many overruns in a row. It reaches
 * the platform only through port/sbik_port.h, whose functions the
 * application links in (port/posix/, port/cortex-m/, or its own port).
 *
 * The controller is one cycle of closed-loop inverse kinematics on top:
 * update tasks (the user's callback) -> sbik_solver_step -> q_des += dt * qdot
 * -> actuate (the user's callback). A failed update or step actuates a
 * safe stop: qdot = 0 at the unchanged q_des, or, when the solver has
 * acceleration limits (sbik_motion.h), one period of a ramp to rest within
 * them, q_des following it; the runner's watchdog ramps all the way (at
 * most SBIK_RAMP_MAX_PERIODS periods). Whenever the ramp cannot be had (the
 * solver refused, or re-initialised with another number of joints) the
 * stop actuates zeros on the controller's own joints. The safe stop is the
 * control software's best effort, not a certified safety function (README,
 * "Safety"): the robot's own protective and emergency stops stay needed.
 *
 * Nothing here allocates, prints or keeps global state; all memory is the
 * caller's struct. Times are nanoseconds on the port's monotonic clock.
 */
#ifndef SBIK_RATE_H
#define SBIK_RATE_H

#include <stdint.h>
#include "sbik_abi.h"
#include "sbik_solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ */
/* Runner                                                              */
/* ------------------------------------------------------------------ */

/* What happens after a cycle ends past its deadline (an overrun). */
typedef enum {
    /* When a cycle ends past its deadline (or a later sbik_rate_run
     * starts late), drop every release up to that moment and resume on the
     * first one not yet passed, counting the dropped ones in stats.missed
     * (as a timer that counts expirations does). A cycle that met its
     * deadline never causes a drop. Every release that runs is on the
     * original grid and starts on time; the gap between runs grows. */
    SBIK_OVERRUN_SKIP = 0,
    /* Run every release, late ones back to back, until the schedule is
     * caught up. No release is dropped; the late ones may overrun too. */
    SBIK_OVERRUN_CATCH_UP = 1
} sbik_overrun_policy;

/* Largest period of a runner and of a controller's dt, 2^40 ns (about
 * 1,100 s): with a clock below 2^63 ns (292 years since the port's origin)
 * the releases and deadlines of 2^23 periods at this cap (2^43 at 1 ms)
 * fit 64 bits, and a watchdog's ramp (SBIK_RAMP_MAX_PERIODS) always does;
 * a run refuses (SBIK_ERR_RANGE) before a release would wrap. */
#define SBIK_RATE_MAX_PERIOD_NS ((uint64_t)1 << 40)

typedef struct {
    uint64_t period_ns; /* 1 .. SBIK_RATE_MAX_PERIOD_NS */
    sbik_overrun_policy policy;
    /* Trip the watchdog when this many consecutive cycles overran (>= 1);
     * 0 disables it. On tripping, the runner calls the stop callback once
     * (command a safe stop there) and returns. */
    uint32_t watchdog_overruns;
} sbik_rate_config;

/* Why sbik_rate_run returned. */
typedef enum {
    SBIK_RATE_NOT_RUN = 0,  /* not run yet */
    SBIK_RATE_DONE = 1,     /* ran the number of cycles asked for */
    SBIK_RATE_CALLBACK = 2, /* the cycle callback asked to stop */
    SBIK_RATE_WATCHDOG = 3  /* the watchdog tripped; the stop callback was called */
} sbik_rate_outcome;

/* What the cycle callback is told about its cycle. */
typedef struct {
    uint64_t cycle;      /* release index k since the origin (skipped ones count) */
    uint64_t release_ns; /* origin + k * period: when the cycle was due */
    uint64_t start_ns;   /* when the runner entered the callback (>= release_ns) */
    uint64_t elapsed_ns; /* release_ns - origin: the cycle's nominal time */
    uint64_t missed;     /* releases skipped just before this one (SKIP policy) */
} sbik_rate_tick;

/* Measurements since sbik_rate_init. Lateness is start - release of a
 * cycle; compute time is end - start; jitter is how much the time between
 * two consecutive starts differs from the time between their releases. */
typedef struct {
    uint64_t cycles;   /* cycles run (callback calls) */
    uint64_t overruns; /* cycles that ended after release + period */
    uint64_t missed;   /* releases dropped by the SKIP policy */
    uint64_t worst_lateness_ns;
    uint64_t sum_lateness_ns; /* sum over cycles, for the mean */
    uint64_t worst_compute_ns;
    uint64_t worst_jitter_ns;
    uint32_t worst_compute_cycles; /* by sbik_port_cycles; 0 when the port has none */
    uint32_t consecutive_overruns; /* current run of overruns */
    uint32_t worst_consecutive_overruns;
    int watchdog_tripped;      /* 1 once the watchdog has tripped */
    sbik_rate_outcome outcome; /* of the last sbik_rate_run */
} sbik_rate_stats;

/* Bytes of a runner: a bound of the private layout (src/rate_internal.h)
 * from the sizes of its public parts, checked by static assertion in
 * src/rate.c. It depends on no limit. */
#define SBIK_RATE_SIZE                                                                             \
    (sizeof(sbik_rate_config) + sizeof(sbik_rate_stats) + 5 * sizeof(uint64_t) + 4 * sizeof(int) + \
     2 * SBIK_PAD_UNIT)

/* The runner: SBIK_RATE_SIZE bytes of caller-owned storage, aligned for
 * anything. Only the functions below read or write it. */
typedef struct {
    sbik_align storage[(SBIK_RATE_SIZE + sizeof(sbik_align) - 1) / sizeof(sbik_align)];
} sbik_rate;

/* Called once per cycle. Return 0 to go on, nonzero to make sbik_rate_run
 * return (outcome SBIK_RATE_CALLBACK) after this cycle is accounted. */
typedef int (*sbik_rate_cycle_fn)(void *user, const sbik_rate_tick *tick);

/* Called once when the watchdog trips: command the safe stop here. */
typedef void (*sbik_rate_stop_fn)(void *user);

/* Check config (SBIK_ERR_NULL, SBIK_ERR_PARAM for period 0 or an unknown
 * policy, SBIK_ERR_RANGE for a period above SBIK_RATE_MAX_PERIOD_NS) and
 * reset rate: zero statistics, no origin yet. SBIK_ERR_CONFIG when the
 * caller's sbik_rate is not the library's (sbik_abi.h); the runner then
 * stays refused. Init never reads the storage; called from inside the
 * runner's own callbacks it ends the running sbik_rate_run (SBIK_ERR_STATE). */
sbik_status sbik_rate_init_abi(sbik_rate *rate, const sbik_rate_config *config, sbik_abi abi);
#define sbik_rate_init(rate, config) sbik_rate_init_abi((rate), (config), SBIK_ABI_OF(sbik_rate))

/* NULL when config is valid, else what is wrong ("period_ns must be > 0"):
 * the reason behind a refusal of sbik_rate_init. */
const char *sbik_rate_config_why(const sbik_rate_config *config);

/*
 * Run up to cycles cycles of fn (cycles >= 1). The first call sets the
 * origin to the port's current time, so release 0 is due at once; later
 * calls continue the same grid (a gap between calls shows as lateness, and
 * under SKIP as missed releases). stop (may be NULL) is the watchdog's
 * callback; user goes to both. After a trip, further calls return
 * SBIK_ERR_STATE until sbik_rate_init is called again. The callbacks must
 * not use the runner but to read its statistics: inside them every call
 * that changes it (a nested run, sbik_controller_run on it) is refused
 * with SBIK_ERR_STATE, and a sbik_rate_init of it ends the run at once
 * (SBIK_ERR_STATE; the new runner as init made it).
 * Returns SBIK_OK when cycles ran (why they ended: stats.outcome),
 * SBIK_ERR_NULL, SBIK_ERR_SIZE (cycles = 0), SBIK_ERR_STATE (tripped, inside
 * its own run, or never initialised), SBIK_ERR_CONFIG (a runner whose
 * init was refused), SBIK_ERR_RANGE when
 * the next release or its deadline would not fit 64 bits of nanoseconds
 * (a clock near 2^64: the cycles before it ran; nothing wraps).
 */
sbik_status sbik_rate_run(sbik_rate *rate, uint64_t cycles, sbik_rate_cycle_fn fn,
                          sbik_rate_stop_fn stop, void *user);

/* A consistent copy of the statistics, taken inside the port's critical
 * section (callable from another context than the runner's, and from its
 * own callbacks). SBIK_OK; SBIK_ERR_NULL; SBIK_ERR_STATE or SBIK_ERR_CONFIG
 * for a runner never initialised or refused by the guard (nothing written). */
sbik_status sbik_rate_get_stats(const sbik_rate *rate, sbik_rate_stats *stats);

/* ------------------------------------------------------------------ */
/* Controller                                                          */
/* ------------------------------------------------------------------ */

/*
 * Feed every task of solver for this cycle from the joint positions q (n)
 * (the controller's reference q_des; a callback that reads measured joints
 * may use those instead) at the cycle's time (tick->elapsed_ns). Return
 * SBIK_OK, or an error status to make the cycle actuate qdot = 0.
 */
typedef sbik_status (*sbik_controller_update_fn)(void *user, sbik_solver *solver,
                                                 const sbik_real *q, const sbik_rate_tick *tick);

/* Send the joint reference q_des (n) and velocity qdot (n) to the robot.
 * On a safe stop qdot is all zero (and q_des unchanged), or the ramp's
 * period with acceleration limits. */
typedef void (*sbik_controller_actuate_fn)(void *user, int n, const sbik_real *q_des,
                                           const sbik_real *qdot);

/* Most periods a watchdog's ramp takes (at 1 ms: 100 s). A ramp that has
 * not reached rest after SBIK_RAMP_MAX_PERIODS - 1 periods of the brake
 * (a speed its acceleration limits cannot stop in that time) ends by this
 * rule: reaching zero wins over the acceleration limits, so its last
 * period commands zero (and makes it the solver's previous command), and
 * sbik_controller_run returns SBIK_WARN_STOP_CUT (stops_cut counts them). */
#define SBIK_RAMP_MAX_PERIODS 100000u

/* Bytes of a controller for this configuration: a bound of the private
 * layout (src/controller_internal.h) from the limits and the sizes of public
 * types, checked by static assertion in src/controller.c. */
#define SBIK_CONTROLLER_SIZE                                                       \
    (sizeof(sbik_report) + (2 * (size_t)SBIK_MAX_JOINTS + 1) * sizeof(sbik_real) + \
     4 * sizeof(void *) + 2 * sizeof(uint64_t) + 8 * sizeof(int) + 2 * SBIK_PAD_UNIT)

/* The controller: SBIK_CONTROLLER_SIZE bytes of caller-owned storage,
 * aligned for anything. Only the functions below read or write it; read
 * what it did with sbik_controller_get_info. */
typedef struct {
    sbik_align storage[(SBIK_CONTROLLER_SIZE + sizeof(sbik_align) - 1) / sizeof(sbik_align)];
} sbik_controller;

/* What a controller did, as sbik_controller_get_info copies it. */
typedef struct {
    int n;                            /* joints (the solver's at init) */
    sbik_real dt;                     /* step length, seconds */
    sbik_real q_des[SBIK_MAX_JOINTS]; /* integrated joint reference */
    sbik_real qdot[SBIK_MAX_JOINTS];  /* last commanded velocity */
    sbik_report report;               /* of the last step (report.blocked: whether an equality
                                       * task is blocked, with sbik_solver_enable_blocked on
                                       * the solver, reference §12) */
    sbik_status last_status;          /* of the last update or step */
    uint64_t failures;                /* cycles that actuated a safe stop */
    int safe_stops;                   /* watchdog stops */
    int stops_cut;                    /* of them, ramps cut at SBIK_RAMP_MAX_PERIODS */
} sbik_controller_info;

/*
 * Bind a configured solver (its n joints), the initial reference q0 (n,
 * finite, |q0_i| <= SBIK_INPUT_MAX), the step dt (seconds: the runner's
 * period) and the two callbacks (both required); user goes to both. The
 * solver stays the caller's; the controller keeps a pointer to it and its
 * n, which every cycle compares with the solver's. Init never reads the
 * controller's storage (it may be uninitialised); called from inside the
 * controller's own callbacks it starts the controller afresh and ends the
 * running cycle or run (SBIK_ERR_STATE, nothing more actuated).
 * Returns SBIK_OK, SBIK_ERR_NULL, SBIK_ERR_STATE (solver not initialised,
 * or inside its own step: the trace),
 * for dt SBIK_ERR_NONFINITE (NaN, Inf), SBIK_ERR_DT (<= 0) or SBIK_ERR_RANGE
 * (its nanoseconds, rounded, outside 1 .. SBIK_RATE_MAX_PERIOD_NS), for q0
 * SBIK_ERR_NONFINITE or SBIK_ERR_RANGE, or SBIK_ERR_CONFIG when the caller's
 * sbik_controller (its limits, scalar type) is not the library's, or the
 * solver was refused: nothing is written but the refusal mark, and the
 * controller's later calls return SBIK_ERR_CONFIG too.
 */
sbik_status sbik_controller_init_abi(sbik_controller *ctl, sbik_solver *solver, const sbik_real *q0,
                                     sbik_real dt, sbik_controller_update_fn update,
                                     sbik_controller_actuate_fn actuate, void *user, sbik_abi abi);
#define sbik_controller_init(ctl, solver, q0, dt, update, actuate, user)               \
    sbik_controller_init_abi((ctl), (solver), (q0), (dt), (update), (actuate), (user), \
                             SBIK_ABI_OF(sbik_controller))

/* One cycle: update, step, integrate, actuate. Returns the update's or the
 * step's status (after SBIK_FAILED ones a safe stop was actuated), the
 * solver's refusal, or SBIK_ERR_STATE when the solver now has another
 * number of joints than the controller (both with zeros actuated on the
 * controller's n joints), or SBIK_ERR_CONFIG / SBIK_ERR_STATE for a
 * refused or uninitialised controller (nothing actuated).
 * The callbacks must not use the controller: from inside them (and from
 * what they call: the solver's trace) every call that changes it (a
 * nested cycle, a safe stop, a resync, a run) is refused with
 * SBIK_ERR_STATE and changes nothing; sbik_controller_get_info reads it. */
sbik_status sbik_controller_cycle(sbik_controller *ctl, const sbik_rate_tick *tick);

/* One period of a safe stop: sbik_solver_brake's ramp from the last
 * command (each joint toward zero by at most q̈max_i dt; zero at once
 * without acceleration limits), q_des += dt * qdot, actuate. The ramp
 * becomes the solver's previous command, so that the next good step goes
 * on from it within the limits. When the brake is refused (the solver
 * refused or not initialised) or the solver has another number of joints,
 * zeros are actuated on the controller's n joints. Returns SBIK_OK when
 * it actuated; SBIK_ERR_NULL, SBIK_ERR_STATE (never initialised, or inside
 * its own callbacks) or SBIK_ERR_CONFIG with nothing actuated. */
sbik_status sbik_controller_safe_stop(sbik_controller *ctl);

/* Start from, or resynchronise to, a measured state: q (n, or NULL to keep
 * q_des) becomes the reference, qdot (n, or NULL to keep) the previous
 * command of the solver's motion rules, with no previous acceleration; the
 * previous choice is kept. Returns SBIK_OK, SBIK_ERR_NULL,
 * SBIK_ERR_NONFINITE or SBIK_ERR_RANGE (a value above SBIK_INPUT_MAX;
 * nothing changed), SBIK_ERR_STATE (the solver has another number of
 * joints) or the solver's refusal. */
sbik_status sbik_controller_resync(sbik_controller *ctl, const sbik_real *q, const sbik_real *qdot);

/* Run the controller on rate for up to cycles cycles. When the watchdog
 * trips, the stop ramps to rest (safe stops one period apart on the
 * controller's dt, waiting on the port's clock; with no acceleration
 * limits that is one stop; at most SBIK_RAMP_MAX_PERIODS) before this
 * returns. Statuses as sbik_rate_run, and SBIK_WARN_STOP_CUT when the
 * watchdog's ramp was cut at SBIK_RAMP_MAX_PERIODS (its last period
 * commanded zero). */
sbik_status sbik_controller_run(sbik_controller *ctl, sbik_rate *rate, uint64_t cycles);

/* A copy of what the controller did (sbik_controller_info; every byte
 * written). Readable from its own callbacks. SBIK_OK; SBIK_ERR_NULL;
 * SBIK_ERR_STATE or SBIK_ERR_CONFIG for a controller never initialised or
 * refused; SBIK_ERR_CONFIG too when the caller's sbik_controller_info (its
 * limits, scalar type) is not the library's (sbik_abi.h): nothing written. */
sbik_status sbik_controller_get_info_abi(const sbik_controller *ctl, sbik_controller_info *info,
                                         sbik_abi abi);
#define sbik_controller_get_info(ctl, info) \
    sbik_controller_get_info_abi((ctl), (info), SBIK_ABI_OF(sbik_controller_info))

#ifdef __cplusplus
}
#endif

#endif /* SBIK_RATE_H */
