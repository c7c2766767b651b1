/*
 * rate_internal.h - the private layout of the runner (rate.c) and its one
 * precondition (entry_internal.h).
 */
#ifndef SBIK_RATE_INTERNAL_H
#define SBIK_RATE_INTERNAL_H

#include "sbik/sbik_rate.h"
#include "entry_internal.h"

/* The runner behind sbik_rate's storage. */
typedef struct {
    sbik_entry_head head; /* busy while sbik_rate_run calls out */
    sbik_rate_config config;
    int started;            /* the origin is set */
    uint64_t origin_ns;     /* release 0 */
    uint64_t next;          /* index of the next release */
    uint64_t last_start_ns; /* start of the previous cycle, for jitter */
    uint64_t last_release_ns;
    uint64_t last_index; /* the last release whose deadline fits 64 bits */
    int have_last;
    sbik_rate_stats stats;
} sbik_rate_impl;

static inline sbik_rate_impl *sbik_rate_impl_of(sbik_rate *rate)
{
    return (sbik_rate_impl *)(void *)rate;
}
static inline const sbik_rate_impl *sbik_rate_impl_of_const(const sbik_rate *rate)
{
    return (const sbik_rate_impl *)(const void *)rate;
}
/* The read and the enter check (the readers work from the runner's own
 * callbacks). */
/* The read and the enter check of each (the readers work from the
 * object's own callbacks). */
static inline sbik_status sbik_rate_read(const sbik_rate_impl *r)
{
    return sbik_entry_check(r ? &r->head : NULL, 0);
}
static inline sbik_status sbik_rate_enter(const sbik_rate_impl *r)
{
    return sbik_entry_check(r ? &r->head : NULL, 1);
}
#endif /* SBIK_RATE_INTERNAL_H */
