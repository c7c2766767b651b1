/*
 * measure.c - instruction counts and stack depth on the target.
 *
 * Instruction counts: under QEMU's -icount shift=0 the virtual clock moves
 * exactly 1 ns per instruction, and the Cortex-M port's clock is SysTick on
 * the 25 MHz processor clock (1 tick = 40 ns = 40 instructions), extended
 * to 64 bits by its 1 kHz interrupt. So port nanoseconds around a call are
 * its instruction count, to 40 instructions (plus the tick handler's few
 * instructions per 10^6). They are not cycle counts of a real M4, where
 * loads, branches, divisions and FP operations take more than one cycle.
 */
#include "../../port/sbik_port.h"
#include "t_suites.h"

/* 50,000 iterations of two instructions (subs, bne): 100,000 instructions. */
static void loop_100k(void)
{
    __asm__ volatile("ldr r0, =50000\n"
                     "1: subs r0, r0, #1\n"
                     "bne 1b\n"
                     :
                     :
                     : "r0", "cc");
}

uint64_t measure_init(void)
{
    uint64_t t0, t1;
    (void)sbik_port_init();
    t0 = sbik_port_now_ns();
    loop_100k();
    t1 = sbik_port_now_ns();
    return t1 - t0 - measure_overhead();
}

uint64_t measure_overhead(void)
{
    const uint64_t t0 = sbik_port_now_ns();
    const uint64_t t1 = sbik_port_now_ns();
    return t1 - t0;
}

#define PAINT_BYTES 8192u
#define PAINT_WORD 0xC5A5A5C5u

/* noinline: its own frame must sit above the painted area. */
__attribute__((noinline)) static uint32_t paint_call_scan(measure_fn fn, void *ctx)
{
    uint32_t sp;
    volatile uint32_t *lo, *hi, *p;

    __asm__ volatile("mov %0, sp" : "=r"(sp));
    lo = (volatile uint32_t *)(uintptr_t)(sp - PAINT_BYTES);
    hi = (volatile uint32_t *)(uintptr_t)sp;
    for (p = lo; p < hi; ++p) {
        *p = PAINT_WORD;
    }
    fn(ctx);
    for (p = lo; p < hi && *p == PAINT_WORD; ++p) {
    }
    return (uint32_t)(sp - (uint32_t)(uintptr_t)p);
}

uint32_t measure_stack(measure_fn fn, void *ctx)
{
    const sbik_port_state state = sbik_port_critical_enter();
    const uint32_t used = paint_call_scan(fn, ctx);
    sbik_port_critical_exit(state);
    return used;
}
