/*
 * sbik_port_virtual.c - the simulated clock of sbik_port_virtual.h.
 *
 * One clock per program: a port is the platform's, and the runner reads it
 * through free functions (port/sbik_port.h), so its state is file scope.
 */
#include "sbik_port_virtual.h"

static uint64_t virtual_now_ns;

void sbik_port_virtual_set_ns(uint64_t now_ns)
{
    virtual_now_ns = now_ns;
}

void sbik_port_virtual_advance_ns(uint64_t ns)
{
    virtual_now_ns = ns > UINT64_MAX - virtual_now_ns ? UINT64_MAX : virtual_now_ns + ns;
}

int sbik_port_init(void)
{
    return 0;
}

uint64_t sbik_port_now_ns(void)
{
    return virtual_now_ns;
}

void sbik_port_wait_until_ns(uint64_t deadline_ns)
{
    if (virtual_now_ns < deadline_ns) virtual_now_ns = deadline_ns;
}

int sbik_port_cycles(uint32_t *cycles)
{
    (void)cycles;
    return 0;
}

sbik_port_state sbik_port_critical_enter(void)
{
    return 0;
}

void sbik_port_critical_exit(sbik_port_state state)
{
    (void)state;
}
