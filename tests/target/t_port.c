/*
 * t_port.c - the Cortex-M port's clock on the target. Every measurement in
 * this image is a difference of two clock readings, so: over many readings
 * at every phase of the SysTick period, including readings that fall at a
 * wrap (between the counter reaching 0, its reload and its interrupt), the
 * 64-bit clock never goes back and never jumps.
 */
#include <stdio.h>
#include "check.h"
#include "t_suites.h"
#include "../../port/sbik_port.h"

/* A delay of (iterations + 1) two-instruction loop turns: varying it moves
 * the next reading through every phase of the tick. */
static void spin(uint32_t iterations)
{
    __asm__ volatile("1: subs %0, %0, #1\n"
                     "bcs 1b\n"
                     : "+r"(iterations)
                     :
                     : "cc");
}

static void clock_monotonic_across_wraps(void)
{
    /* Readings at most ~300 instructions apart (the longest spin and two
     * clock reads, with a retry): 2,000 ns is a jump, a tick is 10^6. */
    const uint64_t jump_ns = 2000u;
    const uint64_t first = sbik_port_now_ns();
    uint64_t prev = first;
    long backwards = 0, jumps = 0, i;

    for (i = 0; i < 300000; ++i) {
        uint64_t now;
        spin((uint32_t)(i % 97));
        now = sbik_port_now_ns();
        backwards += now < prev;
        jumps += now >= prev && now - prev > jump_ns;
        prev = now;
    }
    printf("    %ld readings over %lu ticks: %ld went back, %ld jumped\n", i,
           (unsigned long)((prev - first) / 1000000u), backwards, jumps);
    CHECK((prev - first) / 1000000u >= 40u); /* many wraps crossed */
    CHECK_EQ(backwards, 0);
    CHECK_EQ(jumps, 0);
}

void suite_port(void)
{
    check_run("port: the clock never goes back or jumps across SysTick wraps",
              clock_monotonic_across_wraps);
}
