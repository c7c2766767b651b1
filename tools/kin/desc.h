/*
 * desc.h - the chain description file of docs/chain.md, parsed from a
 * buffer of bytes into an sbik_chain_desc. Tool side (no I/O of its own: the
 * caller reads the file and prints the message), reentrant, never exits,
 * so a fuzz harness can call kin_parse directly.
 *
 *   base X Y Z ROLL PITCH YAW
 *   joint revolute|prismatic dh|mdh A ALPHA D|THETA OFFSET [limits MIN MAX] [speed V]
 *   joint revolute|prismatic origin X Y Z ROLL PITCH YAW axis AX AY AZ
 *         [limits MIN MAX] [speed V]
 *   tool X Y Z ROLL PITCH YAW
 *
 * One item a line, '#' to the end of a line is a comment, blank lines are
 * skipped; `base` before the first joint, `base` and `tool` at most once.
 */
#ifndef SBIK_KIN_DESC_H
#define SBIK_KIN_DESC_H

#include <stddef.h>
#include "sbik/sbik_chain.h"

#define KIN_MAX_LINE 1024 /* bytes of a line, without its newline */
#define KIN_MAX_MESSAGE 256

typedef struct {
    sbik_joint_spec joint[SBIK_MAX_JOINTS];
    sbik_chain_desc desc; /* desc.joint points into joint[] */
} kin_description;

/*
 * Parse len bytes of text (need not end in a newline or a NUL). name is the
 * file's name for messages. Returns 0 and fills *out (then sbik_chain_init
 * may still refuse values outside the library's ranges), or the 1-based line
 * number of the first problem with message "NAME:LINE: reason" (no
 * newline). Refused: NUL bytes, lines over KIN_MAX_LINE, unknown words, a
 * wrong count of numbers, NaN / Inf / overflowing numbers, magnitudes over
 * SBIK_CHAIN_MAX_MAGNITUDE, more than
 * SBIK_MAX_JOINTS joints, no joint, a zero axis, limits out of order, a
 * speed <= 0, base after a joint, a second base or tool.
 */
int kin_parse(const char *text, size_t len, const char *name, kin_description *out,
              char message[KIN_MAX_MESSAGE]);

#endif /* SBIK_KIN_DESC_H */
