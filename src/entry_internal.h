/*
 * entry_internal.h - the one precondition of the runner (rate.c) and the
 * controller (controller.c), over the head both layouts begin with
 * (issue 18's R2, lwIP's pattern): every public function that changes one
 * of them calls its enter check first, every reader its read check. Its own
 * header, so that neither file includes the other's layout.
 */
#ifndef SBIK_ENTRY_INTERNAL_H
#define SBIK_ENTRY_INTERNAL_H

#include "sbik/sbik_abi.h"
#include "sbik/sbik_types.h"
#include "names_internal.h"

/* The first members of the runner and the controller, which their one
 * check reads: the state word (sbik_abi.h: first, where a refusal can
 * mark it) and whether a call of the object is running (it calls out:
 * the runner's cycle and stop, the controller's update and actuate and
 * what they call), to refuse re-entry. */
typedef struct {
    uint32_t abi_state; /* SBIK_ABI_STATE_* */
    int busy;
} sbik_entry_head;

/* The one check of a runner or a controller (head NULL for a NULL
 * object): SBIK_ERR_NULL, SBIK_ERR_STATE (never initialised),
 * SBIK_ERR_CONFIG (refused by the guard), else SBIK_OK; a call that changes
 * the object (entering) also SBIK_ERR_STATE while a call of it runs. */
static inline sbik_status sbik_entry_check(const sbik_entry_head *head, int entering)
{
    if (!head) return SBIK_ERR_NULL;
    sbik_status st = sbik_abi_state_status(head->abi_state);
    if (st != SBIK_OK || !entering) return st;
    return head->busy ? SBIK_ERR_STATE : SBIK_OK;
}

/* A call that calls out marks the object busy; whether it may go on after
 * a callback (an init from inside started the object afresh, clearing
 * busy, or a mismatched one refused it: the call ends), and its end. */
static inline int sbik_entry_still(const sbik_entry_head *head)
{
    return head->abi_state == SBIK_ABI_STATE_READY && head->busy;
}
static inline void sbik_entry_end(sbik_entry_head *head)
{
    if (sbik_entry_still(head)) head->busy = 0;
}

/* The start of a call that calls out: the enter check, then whether its
 * required argument was given (0: SBIK_ERR_NULL); on SBIK_OK the object is
 * busy until sbik_entry_end. */
static inline sbik_status sbik_entry_begin(sbik_entry_head *head, int given)
{
    sbik_status st = sbik_entry_check(head, 1);
    if (st == SBIK_OK && !given) st = SBIK_ERR_NULL;
    if (st == SBIK_OK) head->busy = 1;
    return st;
}

#endif /* SBIK_ENTRY_INTERNAL_H */
