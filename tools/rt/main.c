/*
 * sbik-rt - the gym controller (shared/GYM.md) live at 1 kHz on the POSIX
 * port: the fixed-rate runner calls the controller every millisecond on
 * absolute deadlines; the "robot" is the integrated reference itself.
 * Prints how well the loop kept time (period error, lateness, overruns),
 * the gym's invariants over the run, and whether the live run matches an
 * offline replay of the same steps bit for bit.
 *
 *   sbik-rt [SECONDS] [--policy skip|catch-up] [--mode paper|safe|hyst]
 *           [--watchdog N] [--no-rt]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sbik/sbik.h"
#include "sbik/sbik_rate.h"
#include "../../port/posix/sbik_port_posix.h"
#include "../gym/gym.h"

#define PERIOD_NS 1000000u

typedef struct {
    gym_world world;
    uint64_t cycle_start;     /* start of the cycle being run */
    uint64_t prev_start;
    uint64_t prev_release;
    int have_prev;
    double period_err_sum;    /* |gap - nominal gap|, ns */
    double period_err_worst;
    uint64_t gaps;
    double compute_sum;       /* update + step + integrate, ns */
    uint64_t computes;
    double min_dist;
    double worst_joint_margin; /* smallest distance to a joint limit, rad */
    int failures;
} rt_state;

static sbik_status rt_update(void *user, sbik_solver *solver, const sbik_real *q,
                             const sbik_rate_tick *tick)
{
    rt_state *rt = (rt_state *)user;

    rt->cycle_start = tick->start_ns;
    if (rt->have_prev) {
        const double gap = (double)(tick->start_ns - rt->prev_start);
        const double nominal = (double)(tick->release_ns - rt->prev_release);
        const double err = fabs(gap - nominal);
        rt->period_err_sum += err;
        if (err > rt->period_err_worst) {
            rt->period_err_worst = err;
        }
        rt->gaps += 1;
    }
    rt->prev_start = tick->start_ns;
    rt->prev_release = tick->release_ns;
    rt->have_prev = 1;
    return gym_feed(&rt->world, solver, q, gym_time((long)tick->cycle));
}

static void rt_actuate(void *user, int n, const sbik_real *q_des, const sbik_real *qdot)
{
    rt_state *rt = (rt_state *)user;
    sbik_real d;
    int i;

    (void)qdot;
    rt->compute_sum += (double)(sbik_port_now_ns() - rt->cycle_start);
    rt->computes += 1;
    d = gym_obstacle_distance(&rt->world, q_des, NULL);
    if ((double)d < rt->min_dist) {
        rt->min_dist = (double)d;
    }
    for (i = 0; i < n; ++i) {
        const double m = fmin((double)(q_des[i] - rt->world.qmin[i]),
                              (double)(rt->world.qmax[i] - q_des[i]));
        if (m < rt->worst_joint_margin) {
            rt->worst_joint_margin = m;
        }
    }
}

static void usage(FILE *f)
{
    fprintf(f, "usage: sbik-rt [SECONDS] [--policy skip|catch-up] [--mode paper|safe|hyst]\n"
               "               [--watchdog N] [--no-rt]\n"
               "Runs the gym controller live at 1 kHz for SECONDS (default 3) and prints\n"
               "period error, lateness, overruns and the gym's invariants.\n");
}

/* Replays the same number of steps offline; 1 when q matches bit for bit. */
static int replay_matches(gym_mode mode, uint64_t steps, const sbik_real *q_live)
{
    static sbik_solver s;
    gym_world w;
    sbik_real q[GYM_DOF], qd[GYM_DOF];
    uint64_t k;

    if (gym_setup(&w, &s, GYM_SCENARIO_PAPER, mode) != SBIK_OK) {
        return 0;
    }
    gym_initial_q(&w, q);
    for (k = 0; k < steps; ++k) {
        if (SBIK_FAILED(gym_step(&w, &s, q, gym_time((long)k), qd, NULL))) {
            return 0;
        }
        sbik_integrate(GYM_DOF, GYM_DT, qd, q);
    }
    return memcmp(q, q_live, sizeof q) == 0;
}

int main(int argc, char **argv)
{
    static sbik_solver solver;
    static rt_state rt;
    sbik_controller ctl;
    sbik_rate rate;
    sbik_rate_config cfg;
    sbik_rate_stats st;
    sbik_real q0[GYM_DOF];
    double seconds = 3.0;
    gym_mode mode = GYM_MODE_SAFE;
    int want_rt = 1;
    int bad = 0;
    char msg[400];
    uint64_t cycles;
    sbik_status status;
    int i;

    cfg.period_ns = PERIOD_NS;
    cfg.policy = SBIK_OVERRUN_SKIP;
    cfg.watchdog_overruns = 0;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--policy") == 0 && i + 1 < argc) {
            ++i;
            if (strcmp(argv[i], "skip") == 0) {
                cfg.policy = SBIK_OVERRUN_SKIP;
            } else if (strcmp(argv[i], "catch-up") == 0) {
                cfg.policy = SBIK_OVERRUN_CATCH_UP;
            } else {
                usage(stderr);
                return 2;
            }
        } else if (strcmp(argv[i], "--mode") == 0 && i + 1 < argc) {
            ++i;
            if (strcmp(argv[i], "paper") == 0) {
                mode = GYM_MODE_PAPER;
            } else if (strcmp(argv[i], "safe") == 0) {
                mode = GYM_MODE_SAFE;
            } else if (strcmp(argv[i], "hyst") == 0) {
                mode = GYM_MODE_HYST;
            } else {
                usage(stderr);
                return 2;
            }
        } else if (strcmp(argv[i], "--watchdog") == 0 && i + 1 < argc) {
            cfg.watchdog_overruns = (uint32_t)strtoul(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--no-rt") == 0) {
            want_rt = 0;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] != '-') {
            char *end;
            seconds = strtod(argv[i], &end);
            if (*end != '\0' || !(seconds > 0) || seconds > 86400) {
                usage(stderr);
                return 2;
            }
        } else {
            usage(stderr);
            return 2;
        }
    }
    cycles = (uint64_t)(seconds * 1000.0 + 0.5);
    if (cycles == 0) {
        cycles = 1;
    }

    if (sbik_port_init() != 0) {
        fprintf(stderr, "sbik-rt: no monotonic clock\n");
        return 1;
    }
    status = gym_setup(&rt.world, &solver, GYM_SCENARIO_PAPER, mode);
    if (status != SBIK_OK) {
        fprintf(stderr, "sbik-rt: gym setup: %s\n", sbik_status_str(status));
        return 1;
    }
    gym_initial_q(&rt.world, q0);
    rt.min_dist = INFINITY;
    rt.worst_joint_margin = INFINITY;
    status = sbik_controller_init(&ctl, &solver, q0, GYM_DT, rt_update, rt_actuate, &rt);
    if (status == SBIK_OK) {
        status = sbik_rate_init(&rate, &cfg);
    }
    if (status != SBIK_OK) {
        fprintf(stderr, "sbik-rt: setup: %s\n", sbik_status_str(status));
        return 1;
    }

    printf("sbik-rt: gym (%s mode) live at 1000 Hz for %llu cycles, policy %s, watchdog %u\n",
           gym_mode_name(mode), (unsigned long long)cycles,
           cfg.policy == SBIK_OVERRUN_SKIP ? "skip" : "catch-up",
           (unsigned)cfg.watchdog_overruns);
    if (want_rt) {
        (void)sbik_posix_realtime(80, msg, sizeof msg);
        printf("realtime: %s\n", msg);
    } else {
        printf("realtime: not requested (--no-rt)\n");
    }
    fflush(stdout);

    status = sbik_controller_run(&ctl, &rate, cycles);
    sbik_rate_get_stats(&rate, &st);
    if (status != SBIK_OK) {
        fprintf(stderr, "sbik-rt: run: %s\n", sbik_status_str(status));
        return 1;
    }

    printf("cycles %llu  overruns %llu  missed %llu  worst overrun streak %u  watchdog %s\n",
           (unsigned long long)st.cycles, (unsigned long long)st.overruns,
           (unsigned long long)st.missed, (unsigned)st.worst_consecutive_overruns,
           st.watchdog_tripped ? "TRIPPED (safe stop sent)" : "quiet");
    printf("period error (start-to-start vs. nominal): mean %.1f us, worst %.1f us\n",
           rt.gaps ? rt.period_err_sum / (double)rt.gaps / 1e3 : 0.0,
           rt.period_err_worst / 1e3);
    printf("lateness (start - release): mean %.1f us, worst %.1f us\n",
           st.cycles ? (double)st.sum_lateness_ns / (double)st.cycles / 1e3 : 0.0,
           (double)st.worst_lateness_ns / 1e3);
    printf("compute (feed + step + integrate): mean %.1f us, worst %.1f us of %.0f us\n",
           rt.computes ? rt.compute_sum / (double)rt.computes / 1e3 : 0.0,
           (double)st.worst_compute_ns / 1e3, (double)PERIOD_NS / 1e3);
    printf("solver failures %llu\n", (unsigned long long)ctl.failures);
    printf("invariants: min obstacle distance %.4f m (bound %.2f), closest joint limit %.2f deg\n",
           rt.min_dist, (double)rt.world.dmin, rt.worst_joint_margin * 180.0 / 3.14159265358979);
    if (mode != GYM_MODE_PAPER &&
        (!(rt.min_dist >= (double)rt.world.dmin) || !(rt.worst_joint_margin >= 0))) {
        printf("invariants: VIOLATED\n");
        bad = 1;
    }
    if (st.missed == 0 && ctl.failures == 0 && !st.watchdog_tripped) {
        const int same = replay_matches(mode, st.cycles, ctl.q_des);
        printf("offline replay of %llu steps: %s\n", (unsigned long long)st.cycles,
               same ? "bit-identical" : "DIFFERENT");
        bad |= !same;
    } else {
        printf("offline replay: not comparable (releases dropped or steps failed)\n");
    }
    return bad;
}
