/*
 * sbik_select.h - the a-posteriori choice among the candidates of a step
 * (reference §5), as one rule that the solver and the tools share.
 *
 * A candidate's rank is what reference §5 compares: its violation vector
 * over the active set-based tasks j_1 .. j_k in priority order (j_1 the
 * highest), written as a key whose most significant of k bits is j_1; the
 * squared norm of its velocity; its mask (bit b: enumerated task b
 * included). A candidate is better than another when its key is smaller
 * (an integer comparison of the keys is the lexicographic comparison of
 * the violation vectors), then when its norm is larger, then when its mask
 * is smaller.
 */
#ifndef SBIK_SELECT_H
#define SBIK_SELECT_H

#include <stdint.h>
#include "sbik_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint32_t key;    /* violation vector: sbik_violation_bit of each violated active task */
    sbik_real norm2; /* |qdot|^2, >= 0; a NaN ranks below every number */
    uint32_t mask;   /* bit b: enumerated task b included */
} sbik_candidate_rank;

/* The key bit of the active task at priority position i (0 for j_1, the
 * highest) of nactive active tasks: bit nactive - 1 - i. 0 when nactive is
 * outside 1..32 or i outside 0..nactive-1. */
uint32_t sbik_violation_bit(int nactive, int i);

/* 1 when a ranks strictly before b by reference §5 (fewer violations of the
 * higher priorities, then the larger norm, then the smaller mask), else 0.
 * Both NULL-free; a candidate is not better than itself. */
int sbik_candidate_better(const sbik_candidate_rank *a, const sbik_candidate_rank *b);

#ifdef __cplusplus
}
#endif

#endif /* SBIK_SELECT_H */
