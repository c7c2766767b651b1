/*
 * select.c - reference §5's order of candidates (sbik_select.h).
 */
#include "sbik/sbik_select.h"
#include "real_math.h"

uint32_t sbik_violation_bit(int nactive, int i)
{
    if (nactive < 1 || nactive > 32 || i < 0 || i >= nactive) return 0;
    return (uint32_t)1 << (nactive - 1 - i);
}

int sbik_candidate_better(const sbik_candidate_rank *a, const sbik_candidate_rank *b)
{
    if (a->key != b->key) return a->key < b->key;
    if (a->norm2 > b->norm2) return 1;
    if (a->norm2 < b->norm2) return 0;
    /* equal, or unordered: a NaN ranks below every number */
    int a_nan = isnan(a->norm2) != 0, b_nan = isnan(b->norm2) != 0;
    if (a_nan != b_nan) return b_nan;
    return a->mask < b->mask;
}
