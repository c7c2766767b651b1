/*
 * sbik_port_virtual.h - a port whose clock is simulated.
 *
 * Time moves only when the runner waits (sbik_port_wait_until_ns jumps the
 * clock to the deadline at once) or when the application moves it
 * (sbik_port_virtual_advance_ns: the compute time a simulated period
 * takes). A run with this port is the same on every machine and at any
 * speed, which is what software-in-the-loop simulation, the replay of a
 * logged run and the tests of a watchdog need: an overrun is one call
 * away, not a race with the host's scheduler. It has no cycle counter and
 * its critical sections do nothing (one context reads the statistics).
 */
#ifndef SBIK_PORT_VIRTUAL_H
#define SBIK_PORT_VIRTUAL_H

#include <stdint.h>
#include "../sbik_port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Set the clock (at start, or to restart a simulation from a known time).
 * The clock may go backwards only here: the runner expects the same of a
 * real clock after the application re-initialises it. */
void sbik_port_virtual_set_ns(uint64_t now_ns);

/* Move the clock on by ns, saturating at UINT64_MAX (it never wraps). */
void sbik_port_virtual_advance_ns(uint64_t ns);

#ifdef __cplusplus
}
#endif

#endif /* SBIK_PORT_VIRTUAL_H */
