/*
 * sbik_port_posix.h - what the POSIX port offers beyond port/sbik_port.h.
 *
 * The port itself (sbik_port_posix.c) implements the contract with
 * CLOCK_MONOTONIC and clock_nanosleep(TIMER_ABSTIME). Real-time behaviour
 * needs more than that, and usually privileges: call
 * sbik_posix_realtime() once from the thread that will run the loop.
 */
#ifndef SBIK_PORT_POSIX_H
#define SBIK_PORT_POSIX_H

#include <stddef.h>
#include "../sbik_port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bits of sbik_posix_realtime's result: what could not be had. */
#define SBIK_POSIX_NO_FIFO 1u  /* SCHED_FIFO refused (no CAP_SYS_NICE / rtprio limit) */
#define SBIK_POSIX_NO_MLOCK 2u /* mlockall refused (no CAP_IPC_LOCK / memlock limit) */

/*
 * Ask for SCHED_FIFO at priority (1..99, clamped to what the system allows)
 * for the calling thread and lock all present and future memory
 * (mlockall), so page faults and normal tasks cannot delay the loop.
 * Neither is fatal: the loop runs without them, with more jitter. Returns
 * 0 when both took effect, else the bits above; msg (may be NULL) receives
 * a one-line explanation of size at most len, naming how to get the
 * privilege.
 */
unsigned sbik_posix_realtime(int priority, char *msg, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* SBIK_PORT_POSIX_H */
