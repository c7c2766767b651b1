/*
 * select.c - reference §5's order of candidates (sbik_select.h); the rule
 * itself is sbik_rank_before (select_internal.h).
 */
#include "select_internal.h"

uint32_t sbik_violation_bit(int nactive, int i)
{
    if (nactive < 1 || nactive > 32 || i < 0 || i >= nactive) return 0;
    return (uint32_t)1 << (nactive - 1 - i);
}

int sbik_candidate_better(const sbik_candidate_rank *a, const sbik_candidate_rank *b)
{
    return sbik_rank_before(a, b);
}
