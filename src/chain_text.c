/*
 * chain_text.c - the chain description text read from a buffer
 * (sbik_chain_text.h): one pass over the bytes, a line an item, numbers
 * through decimal.c. Nothing else in the library refers to this file, so
 * only a program that calls sbik_chain_parse links it.
 */
#include <string.h>
#include "chain_text_internal.h"
#include "decimal.h"

/* Limits of the checks, as binary64 bits of positive values (a positive
 * binary64 orders like its bits): 2 pi (1 + 1e-12), the largest angle
 * written without a unit; 10 m, the longest length written without one;
 * SBIK_CHAIN_MAX_MAGNITUDE (1e6, test_chain_text checks that they agree). */
#define TURN_BITS UINT64_C(0x401921fb544448bb)
#define TEN_BITS UINT64_C(0x4024000000000000)
#define MAGNITUDE_BITS UINT64_C(0x412e848000000000)
#define ABS64 UINT64_C(0x7fffffffffffffff)
#define INF64 UINT64_C(0x7ff0000000000000)
#define ABS32 UINT32_C(0x7fffffff)

typedef enum { Q_LENGTH, Q_ANGLE, Q_AXIS, Q_LINEAR_SPEED, Q_ANGULAR_SPEED } quantity;

typedef struct {
    const char *text;
    size_t len, at;
    long line;
    size_t line_start; /* offset of the current line's first byte */
    sbik_parse_error *error;
    sbik_chain_text_number_fn number;
    void *ctx;
} parser;

/* A word: bytes start..start+len-1 of the text (len 0: the line ended). */
typedef struct {
    size_t start, len;
} word;

/* A number as read: the build's value and both formats' bits. */
typedef struct {
    uint64_t bits64;
    sbik_real value;
    uint32_t bits32;
} number;

static sbik_status fail(parser *p, size_t where, sbik_status st, const char *reason,
                        const char *field)
{
    p->error->line = p->line;
    p->error->column = (long)(where - p->line_start) + 1;
    p->error->reason = reason;
    p->error->field = field;
    return st;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/* The next word of the current line (len 0 at its end or at a comment,
 * which is skipped up to the newline; the newline itself is left for
 * next_line). A NUL anywhere and, outside comments, any byte that is not
 * printable ASCII are refused. */
static sbik_status next_word(parser *p, word *w)
{
    while (p->at < p->len && is_blank(p->text[p->at])) p->at++;
    if (p->at < p->len && p->text[p->at] == '#') {
        while (p->at < p->len && p->text[p->at] != '\n') {
            if (p->text[p->at] == '\0')
                return fail(p, p->at, SBIK_ERR_PARAM, "a NUL byte (in a comment)", NULL);
            p->at++;
        }
    }
    w->start = p->at;
    while (p->at < p->len) {
        unsigned char c = (unsigned char)p->text[p->at];
        if (is_blank((char)c) || c == '\n' || c == '#') break;
        if (c == 0) return fail(p, p->at, SBIK_ERR_PARAM, "a NUL byte", NULL);
        if (c < 0x21 || c > 0x7e)
            return fail(p, p->at, SBIK_ERR_PARAM,
                        "a byte that is not printable ASCII (allowed in comments only)", NULL);
        p->at++;
    }
    w->len = p->at - w->start;
    return SBIK_OK;
}

/* The current line must have no word left; then step past its newline. */
static sbik_status end_line(parser *p)
{
    word w;
    sbik_status st = next_word(p, &w);
    if (st != SBIK_OK) return st;
    if (w.len)
        return fail(p, w.start, SBIK_ERR_PARAM, "an unexpected word after the end of the item",
                    NULL);
    if (p->at < p->len) { /* at a newline */
        p->at++;
        p->line++;
        p->line_start = p->at;
    }
    return SBIK_OK;
}

static int word_is(const parser *p, const word *w, const char *s)
{
    size_t n = strlen(s);
    return w->len == n && memcmp(p->text + w->start, s, n) == 0;
}

/* A byte in lower case, as an int (no narrowing). */
static int lower_case(char c)
{
    int u = (unsigned char)c;
    return u >= 'A' && u <= 'Z' ? u - 'A' + 'a' : u;
}

/* [+-]nan, [+-]inf or [+-]infinity in any case. */
static int is_nonfinite_word(const char *s, size_t len)
{
    static const char *const names[] = {"nan", "inf", "infinity"};
    if (len && (s[0] == '+' || s[0] == '-')) {
        s++;
        len--;
    }
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        size_t n = strlen(names[k]), i = 0;
        if (len != n) continue;
        while (i < n && lower_case(s[i]) == (unsigned char)names[k][i]) i++;
        if (i == n) return 1;
    }
    return 0;
}

typedef enum { U_NONE, U_M, U_MM, U_RAD, U_DEG, U_M_S, U_MM_S, U_RAD_S, U_DEG_S, U_UNKNOWN } unit;

static unit unit_of(const char *s, size_t len)
{
    static const char *const names[] = {"",    "m",    "mm",    "rad",  "deg",
                                        "m/s", "mm/s", "rad/s", "deg/s"};
    for (int k = 0; k < U_UNKNOWN; k++) {
        if (strlen(names[k]) == len && memcmp(names[k], s, len) == 0) return (unit)k;
    }
    return U_UNKNOWN;
}

/* Why a unit does not fit a quantity, or NULL when it does. */
static const char *unit_misfit(quantity q, unit u)
{
    switch (q) {
    case Q_LENGTH:
        return u == U_NONE || u == U_M || u == U_MM ? NULL : "a length's unit is m or mm";
    case Q_ANGLE:
        return u == U_NONE || u == U_RAD || u == U_DEG ? NULL : "an angle's unit is rad or deg";
    case Q_AXIS: return u == U_NONE ? NULL : "an axis component takes no unit";
    case Q_LINEAR_SPEED:
        return u == U_NONE || u == U_M_S || u == U_MM_S ? NULL
                                                        : "a linear speed's unit is m/s or mm/s";
    case Q_ANGULAR_SPEED:
        return u == U_NONE || u == U_RAD_S || u == U_DEG_S
                   ? NULL
                   : "an angular speed's unit is rad/s or deg/s";
    }
    return "no unit fits here";
}

static sbik_real real_of(uint64_t bits64, uint32_t bits32)
{
    sbik_real r;
    if (sizeof r == sizeof bits32)
        memcpy(&r, &bits32, sizeof r);
    else
        memcpy(&r, &bits64, sizeof r);
    return r;
}

/* One number of quantity q (field names it for messages) into *out. */
static sbik_status read_number(parser *p, quantity q, const char *field, sbik_real *member,
                               number *out)
{
    word w;
    sbik_status st = next_word(p, &w);
    if (st != SBIK_OK) return st;
    if (w.len == 0) return fail(p, w.start, SBIK_ERR_PARAM, "a number is missing", field);
    const char *s = p->text + w.start;
    if (is_nonfinite_word(s, w.len))
        return fail(p, w.start, SBIK_ERR_NONFINITE,
                    "NaN and infinity are not numbers here (no limits or speed: leave them out)",
                    field);
    sbik_decimal d;
    size_t used = sbik_decimal_read(s, w.len, &d);
    if (used == 0) return fail(p, w.start, SBIK_ERR_PARAM, "not a number", field);
    unit u = unit_of(s + used, w.len - used);
    if (u == U_UNKNOWN)
        return fail(p, w.start + used, SBIK_ERR_PARAM,
                    "an unknown unit or stray characters after the number (units: m, mm, rad, "
                    "deg; speeds m/s, mm/s, rad/s, deg/s)",
                    field);
    const char *misfit = unit_misfit(q, u);
    if (misfit) return fail(p, w.start + used, SBIK_ERR_PARAM, misfit, field);
    if (u == U_MM || u == U_MM_S) d.exp10 -= 3; /* exact: 107mm is 0.107 */
    sbik_decimal_scale scale =
        u == U_DEG || u == U_DEG_S ? SBIK_DECIMAL_DEGREES : SBIK_DECIMAL_AS_IS;
    uint64_t b64 = sbik_decimal_binary64(&d, scale);
    if ((b64 & ABS64) >= INF64)
        return fail(p, w.start, SBIK_ERR_RANGE, "too large to be a number", field);
    if (u == U_NONE && q == Q_ANGLE && (b64 & ABS64) > TURN_BITS)
        return fail(p, w.start, SBIK_ERR_PARAM,
                    "an angle above 2 pi without a unit: degrees? write deg (90deg); a "
                    "multi-turn angle in radians is written with rad (12.5rad)",
                    field);
    if (u == U_NONE && q == Q_LENGTH && (b64 & ABS64) > TEN_BITS)
        return fail(p, w.start, SBIK_ERR_PARAM,
                    "a length above 10 m without a unit: millimetres? write mm (1200mm); "
                    "metres are written with m (12m)",
                    field);
    if ((b64 & ABS64) > MAGNITUDE_BITS)
        return fail(p, w.start, SBIK_ERR_RANGE, "above 1e6 in magnitude (SBIK_CHAIN_MAX_MAGNITUDE)",
                    field);
    out->bits64 = b64;
    out->bits32 = sbik_decimal_binary32(&d, scale);
    out->value = real_of(out->bits64, out->bits32);
    *member = out->value;
    if (p->number) p->number(p->ctx, member, out->bits64, out->bits32);
    return SBIK_OK;
}

/* count numbers of the quantities q into members. */
static sbik_status read_numbers(parser *p, int count, const quantity *q, const char *const *fields,
                                sbik_real *const *members, number *out)
{
    for (int i = 0; i < count; i++) {
        sbik_status st = read_number(p, q[i], fields[i], members[i], &out[i]);
        if (st != SBIK_OK) return st;
    }
    return SBIK_OK;
}

/* X Y Z ROLL PITCH YAW. */
static sbik_status read_frame(parser *p, sbik_frame_spec *f)
{
    static const quantity q[6] = {Q_LENGTH, Q_LENGTH, Q_LENGTH, Q_ANGLE, Q_ANGLE, Q_ANGLE};
    static const char *const fields[6] = {"X", "Y", "Z", "ROLL", "PITCH", "YAW"};
    sbik_real *const members[6] = {&f->xyz[0], &f->xyz[1], &f->xyz[2],
                                   &f->rpy[0], &f->rpy[1], &f->rpy[2]};
    number v[6];
    return read_numbers(p, 6, q, fields, members, v);
}

/* Ordered like the values: a signed integer of a binary64's bits. */
static int64_t ordered(uint64_t bits)
{
    int64_t magnitude = (int64_t)(bits & ABS64);
    return (bits >> 63) ? -magnitude : magnitude;
}

/* [limits MIN MAX] [speed V], each at most once, in either order. */
static sbik_status read_options(parser *p, sbik_joint_spec *j)
{
    const quantity jq = j->type == SBIK_JOINT_REVOLUTE ? Q_ANGLE : Q_LENGTH;
    const quantity sq = j->type == SBIK_JOINT_REVOLUTE ? Q_ANGULAR_SPEED : Q_LINEAR_SPEED;
    int have_limits = 0, have_speed = 0;
    for (;;) {
        word w;
        sbik_status st = next_word(p, &w);
        if (st != SBIK_OK) return st;
        if (w.len == 0) return SBIK_OK;
        if (word_is(p, &w, "limits")) {
            number lo, hi;
            if (have_limits) return fail(p, w.start, SBIK_ERR_PARAM, "a second limits", NULL);
            have_limits = 1;
            size_t at = p->at;
            if ((st = read_number(p, jq, "limits MIN", &j->qmin, &lo)) != SBIK_OK) return st;
            if ((st = read_number(p, jq, "limits MAX", &j->qmax, &hi)) != SBIK_OK) return st;
            if (ordered(lo.bits64) > ordered(hi.bits64)) {
                while (at < p->len && is_blank(p->text[at])) at++;
                return fail(p, at, SBIK_ERR_BOUNDS, "limits MIN is above MAX", "limits MIN");
            }
        } else if (word_is(p, &w, "speed")) {
            number v;
            if (have_speed) return fail(p, w.start, SBIK_ERR_PARAM, "a second speed", NULL);
            have_speed = 1;
            size_t at = p->at;
            if ((st = read_number(p, sq, "speed", &j->qdmax, &v)) != SBIK_OK) return st;
            /* above 0 in both formats, so that the float build accepts it too */
            if ((v.bits64 >> 63) || (v.bits64 & ABS64) == 0 || (v.bits32 & ABS32) == 0) {
                while (at < p->len && is_blank(p->text[at])) at++;
                return fail(p, at, SBIK_ERR_PARAM, "a speed must be above 0 (in float too)",
                            "speed");
            }
        } else {
            return fail(p, w.start, SBIK_ERR_PARAM,
                        "an unexpected word (limits MIN MAX, speed V or the end of the line)",
                        NULL);
        }
    }
}

/* joint TYPE FORM ... (the word "joint" read). */
static sbik_status read_joint(parser *p, size_t joint_at, sbik_joint_spec *j)
{
    word type, form;
    sbik_status st = next_word(p, &type);
    sbik_joint_spec_default(j);
    if (st != SBIK_OK) return st;
    if (type.len == 0)
        return fail(p, joint_at, SBIK_ERR_PARAM, "a joint needs a type (revolute, prismatic)",
                    NULL);
    if (word_is(p, &type, "revolute")) {
        j->type = SBIK_JOINT_REVOLUTE;
    } else if (word_is(p, &type, "prismatic")) {
        j->type = SBIK_JOINT_PRISMATIC;
    } else {
        return fail(p, type.start, SBIK_ERR_PARAM, "an unknown joint type (revolute, prismatic)",
                    NULL);
    }
    if ((st = next_word(p, &form)) != SBIK_OK) return st;
    const quantity jq = j->type == SBIK_JOINT_REVOLUTE ? Q_ANGLE : Q_LENGTH;
    if (word_is(p, &form, "dh") || word_is(p, &form, "mdh")) {
        /* the fixed one of d and theta: d for a revolute joint */
        const int revolute = j->type == SBIK_JOINT_REVOLUTE;
        const quantity q[4] = {Q_LENGTH, Q_ANGLE, revolute ? Q_LENGTH : Q_ANGLE, jq};
        const char *const fields[4] = {"A", "ALPHA", revolute ? "D" : "THETA", "OFFSET"};
        sbik_real *const members[4] = {&j->a, &j->alpha, &j->fixed, &j->offset};
        number v[4];
        j->form = word_is(p, &form, "dh") ? SBIK_FORM_DH : SBIK_FORM_MDH;
        if ((st = read_numbers(p, 4, q, fields, members, v)) != SBIK_OK) return st;
    } else if (word_is(p, &form, "origin")) {
        static const quantity q[3] = {Q_AXIS, Q_AXIS, Q_AXIS};
        static const char *const fields[3] = {"AX", "AY", "AZ"};
        sbik_real *const members[3] = {&j->axis[0], &j->axis[1], &j->axis[2]};
        number v[3];
        word axis;
        j->form = SBIK_FORM_ORIGIN;
        if ((st = read_frame(p, &j->origin)) != SBIK_OK) return st;
        if ((st = next_word(p, &axis)) != SBIK_OK) return st;
        if (!word_is(p, &axis, "axis"))
            return fail(p, axis.start, SBIK_ERR_PARAM,
                        "expected axis AX AY AZ after the origin's six numbers", NULL);
        if ((st = read_numbers(p, 3, q, fields, members, v)) != SBIK_OK) return st;
        /* nonzero in both formats */
        if (((v[0].bits64 | v[1].bits64 | v[2].bits64) & ABS64) == 0 ||
            ((v[0].bits32 | v[1].bits32 | v[2].bits32) & ABS32) == 0)
            return fail(p, axis.start, SBIK_ERR_PARAM, "a zero axis (in float too)", "AX");
    } else if (form.len == 0) {
        return fail(p, form.start, SBIK_ERR_PARAM, "a joint needs a form (dh, mdh, origin)", NULL);
    } else {
        return fail(p, form.start, SBIK_ERR_PARAM, "an unknown joint form (dh, mdh, origin)", NULL);
    }
    return read_options(p, j);
}

/* A base or tool line (w its first word): at most one of each, the base
 * before any joint. */
static sbik_status read_base_or_tool(parser *p, const word *w, sbik_chain_desc *d, int *have_base,
                                     int *have_tool)
{
    const int base = word_is(p, w, "base");
    if (base && *have_base) return fail(p, w->start, SBIK_ERR_PARAM, "a second base", NULL);
    if (base && d->n > 0)
        return fail(p, w->start, SBIK_ERR_PARAM, "a base after a joint (base comes first)", NULL);
    if (!base && *have_tool) return fail(p, w->start, SBIK_ERR_PARAM, "a second tool", NULL);
    *(base ? have_base : have_tool) = 1;
    return read_frame(p, base ? &d->base : &d->tool);
}

sbik_status sbik_chain_parse_traced(const char *text, size_t len, sbik_chain_parsed *out,
                                    sbik_parse_error *error, sbik_chain_text_number_fn number_fn,
                                    void *ctx)
{
    sbik_parse_error ignored;
    parser p;
    int have_base = 0, have_tool = 0;
    if (!error) error = &ignored;
    memset(error, 0, sizeof *error);
    memset(&p, 0, sizeof p);
    p.error = error;
    p.line = 1;
    if (!out || (!text && len > 0)) {
        error->reason = !out ? "no storage for the chain given" : "no text given";
        return SBIK_ERR_NULL;
    }
    memset(out, 0, sizeof *out);
    out->desc.joint = out->joint;
    p.text = text;
    p.len = len;
    p.number = number_fn;
    p.ctx = ctx;
    if (len > SBIK_CHAIN_TEXT_MAX) {
        error->reason = "a text longer than SBIK_CHAIN_TEXT_MAX bytes";
        return SBIK_ERR_SIZE;
    }
    /* a UTF-8 byte-order mark, as some editors write */
    if (len >= 3 && memcmp(text, "\xef\xbb\xbf", 3) == 0) p.at = p.line_start = 3;
    sbik_status st = SBIK_OK;
    while (st == SBIK_OK && p.at < p.len) {
        word w;
        sbik_chain_desc *d = &out->desc;
        if ((st = next_word(&p, &w)) != SBIK_OK) break;
        if (w.len == 0) {
            /* blank or comment line */
        } else if (word_is(&p, &w, "joint")) {
            if (d->n == SBIK_MAX_JOINTS) {
                st = fail(&p, w.start, SBIK_ERR_SIZE, "more joints than SBIK_MAX_JOINTS", NULL);
                break;
            }
            if ((st = read_joint(&p, w.start, &out->joint[d->n])) != SBIK_OK) break;
            d->n++;
        } else if (word_is(&p, &w, "base") || word_is(&p, &w, "tool")) {
            if ((st = read_base_or_tool(&p, &w, d, &have_base, &have_tool)) != SBIK_OK) break;
        } else {
            st = fail(&p, w.start, SBIK_ERR_PARAM, "an unknown item (base, joint, tool)", NULL);
            break;
        }
        st = end_line(&p);
    }
    if (st == SBIK_OK && out->desc.n == 0) {
        /* at the last line (a final newline starts none) */
        error->line = p.line > 1 && p.line_start == p.len ? p.line - 1 : p.line;
        error->column = 1;
        error->reason = "no joint";
        st = SBIK_ERR_SIZE;
    }
    if (st != SBIK_OK) out->desc.n = 0;
    return st;
}

sbik_status sbik_chain_parse_abi(const char *text, size_t len, sbik_chain_parsed *out,
                                 sbik_parse_error *error, sbik_abi abi)
{
    if (sbik_abi_check(&abi, sizeof(sbik_chain_parsed)) != SBIK_OK) {
        if (error) {
            memset(error, 0, sizeof *error);
            error->reason = "the caller was built with other limits, scalar type or version than "
                            "the library (sbik_abi_explain says which)";
        }
        return SBIK_ERR_CONFIG;
    }
    return sbik_chain_parse_traced(text, len, out, error, NULL, NULL);
}
