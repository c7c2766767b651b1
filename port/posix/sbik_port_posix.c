/*
 * sbik_port_posix.c - port/sbik_port.h for POSIX systems (Linux, the BSDs):
 * CLOCK_MONOTONIC for time, clock_nanosleep(TIMER_ABSTIME) for waits, a
 * mutex for the critical section. No cycle counter: there is no portable
 * one, and the monotonic clock's nanoseconds already time a solve.
 */
/* the feature-test macro POSIX defines for its 2008 interfaces (a reserved
 * name by definition: the suppression is a BEGIN/END block so that no
 * reflowing of the line can move the macro out of it) */
/* NOLINTBEGIN(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) */
#define _POSIX_C_SOURCE 200809L
/* NOLINTEND(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) */
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include "sbik_port_posix.h"

static pthread_mutex_t stats_lock = PTHREAD_MUTEX_INITIALIZER;

int sbik_port_init(void)
{
    struct timespec ts;
    return clock_gettime(CLOCK_MONOTONIC, &ts) == 0 ? 0 : 1;
}

uint64_t sbik_port_now_ns(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

void sbik_port_wait_until_ns(uint64_t deadline_ns)
{
    struct timespec ts;
    int rc;

    ts.tv_sec = (time_t)(deadline_ns / 1000000000u);
    ts.tv_nsec = (long)(deadline_ns % 1000000000u);
    /* An absolute sleep interrupted by a signal is simply repeated: the
     * deadline does not move, unlike a relative sleep's remaining time. */
    do {
        rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
    } while (rc == EINTR);
}

int sbik_port_cycles(uint32_t *cycles)
{
    (void)cycles;
    return 0;
}

sbik_port_state sbik_port_critical_enter(void)
{
    (void)pthread_mutex_lock(&stats_lock);
    return 0;
}

void sbik_port_critical_exit(sbik_port_state state)
{
    (void)state;
    (void)pthread_mutex_unlock(&stats_lock);
}

unsigned sbik_posix_realtime(int priority, char *msg, size_t len)
{
    unsigned missing = 0;
    struct sched_param sp;
    int lo = sched_get_priority_min(SCHED_FIFO);
    int hi = sched_get_priority_max(SCHED_FIFO);
    int rc;
    char fifo_text[160] = "";
    char lock_text[160] = "";

    if (priority < lo) priority = lo;
    if (priority > hi) priority = hi;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = priority;
    rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc != 0) {
        missing |= SBIK_POSIX_NO_FIFO;
        (void)snprintf(fifo_text, sizeof fifo_text,
                 "SCHED_FIFO %d refused (%s): run as root, or grant CAP_SYS_NICE or an rtprio limit",
                 priority, strerror(rc));
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        missing |= SBIK_POSIX_NO_MLOCK;
        (void)snprintf(lock_text, sizeof lock_text,
                 "mlockall refused (%s): grant CAP_IPC_LOCK or raise the memlock limit",
                 strerror(errno));
    }
    if (msg != NULL && len > 0) {
        if (missing == 0) {
            (void)snprintf(msg, len, "SCHED_FIFO priority %d, memory locked", priority);
        } else {
            (void)snprintf(msg, len, "%s%s%s; running without them", fifo_text,
                     (fifo_text[0] && lock_text[0]) ? "; " : "", lock_text);
        }
    }
    return missing;
}
