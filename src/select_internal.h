/*
 * select_internal.h - reference §5's order as an inline function, so that
 * the enumeration's once-per-candidate comparison is not a call; the public
 * sbik_candidate_better (select.c) is its out-of-line form.
 */
#ifndef SBIK_SELECT_INTERNAL_H
#define SBIK_SELECT_INTERNAL_H

#include "sbik/sbik_select.h"
#include "real_math.h"

static inline int sbik_rank_before(const sbik_candidate_rank *a, const sbik_candidate_rank *b)
{
    if (a->key != b->key) return a->key < b->key;
    if (a->norm2 > b->norm2) return 1;
    if (a->norm2 < b->norm2) return 0;
    /* equal, or unordered: a NaN ranks below every number */
    int a_nan = isnan(a->norm2) != 0, b_nan = isnan(b->norm2) != 0;
    if (a_nan != b_nan) return b_nan;
    return a->mask < b->mask;
}

#endif /* SBIK_SELECT_INTERNAL_H */
