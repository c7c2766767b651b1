/* desc.c - the chain description parser (desc.h). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "desc.h"

#define KIN_MAX_WORDS 32

typedef struct {
    const char *name;
    int line;
    char *message;
    int nwords;
    char *word[KIN_MAX_WORDS];
    int at; /* next word to read */
} line_reader;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static int
fail(line_reader *r, const char *fmt, ...)
{
    va_list ap;
    int used = snprintf(r->message, KIN_MAX_MESSAGE, "%s:%d: ", r->name, r->line);
    if (used < 0) used = 0;
    if (used < KIN_MAX_MESSAGE) {
        va_start(ap, fmt);
        vsnprintf(r->message + used, (size_t)(KIN_MAX_MESSAGE - used), fmt, ap);
        va_end(ap);
    }
    return r->line;
}

static const char *next_word(line_reader *r)
{
    return r->at < r->nwords ? r->word[r->at++] : NULL;
}

/* One finite number over a whole word. */
static int read_number(line_reader *r, const char *what, sbik_real *out)
{
    const char *w = next_word(r);
    char *end = NULL;
    if (!w) return fail(r, "missing %s", what);
    errno = 0;
    double v = strtod(w, &end);
    if (end == w || *end != '\0') return fail(r, "%s: '%s' is not a number", what, w);
    if (!isfinite(v) || !isfinite((sbik_real)v))
        return fail(r, "%s: '%s' is not a finite number", what, w);
    if (!(fabs(v) <= (double)SBIK_CHAIN_MAX_MAGNITUDE))
        return fail(r, "%s: '%s' is out of range (|x| <= %g)", what, w,
                    (double)SBIK_CHAIN_MAX_MAGNITUDE);
    *out = (sbik_real)v;
    return 0;
}

static int read_numbers(line_reader *r, const char *const *what, int count, sbik_real *out)
{
    for (int i = 0; i < count; i++) {
        int rc = read_number(r, what[i], &out[i]);
        if (rc) return rc;
    }
    return 0;
}

static int read_frame(line_reader *r, sbik_frame_spec *f)
{
    static const char *const what[6] = {"X", "Y", "Z", "ROLL", "PITCH", "YAW"};
    sbik_real v[6];
    int rc = read_numbers(r, what, 6, v);
    if (rc) return rc;
    for (int k = 0; k < 3; k++) {
        f->xyz[k] = v[k];
        f->rpy[k] = v[3 + k];
    }
    return 0;
}

/* [limits MIN MAX] [speed V], each at most once, in any order. */
static int read_options(line_reader *r, sbik_joint_spec *j)
{
    int have_limits = 0, have_speed = 0;
    const char *w;
    while ((w = next_word(r)) != NULL) {
        int rc;
        if (strcmp(w, "limits") == 0 && !have_limits) {
            have_limits = 1;
            if ((rc = read_number(r, "limits MIN", &j->qmin)) != 0) return rc;
            if ((rc = read_number(r, "limits MAX", &j->qmax)) != 0) return rc;
            if (!(j->qmin <= j->qmax)) return fail(r, "limits: MIN above MAX");
        } else if (strcmp(w, "speed") == 0 && !have_speed) {
            have_speed = 1;
            if ((rc = read_number(r, "speed", &j->qdmax)) != 0) return rc;
            if (!(j->qdmax > 0)) return fail(r, "speed must be above 0");
        } else {
            return fail(r, "unexpected '%s'", w);
        }
    }
    return 0;
}

static int read_joint(line_reader *r, sbik_joint_spec *j)
{
    const char *type = next_word(r), *form = next_word(r);
    sbik_joint_spec_default(j);
    if (!type || !form) return fail(r, "joint needs a type and a form");
    if (strcmp(type, "revolute") == 0)
        j->type = SBIK_JOINT_REVOLUTE;
    else if (strcmp(type, "prismatic") == 0)
        j->type = SBIK_JOINT_PRISMATIC;
    else
        return fail(r, "unknown joint type '%s' (revolute, prismatic)", type);
    int rc;
    if (strcmp(form, "dh") == 0 || strcmp(form, "mdh") == 0) {
        const char *what[4] = {"A", "ALPHA", j->type == SBIK_JOINT_REVOLUTE ? "D" : "THETA",
                               "OFFSET"};
        sbik_real v[4];
        j->form = form[0] == 'd' ? SBIK_FORM_DH : SBIK_FORM_MDH;
        if ((rc = read_numbers(r, what, 4, v)) != 0) return rc;
        j->a = v[0];
        j->alpha = v[1];
        j->fixed = v[2];
        j->offset = v[3];
    } else if (strcmp(form, "origin") == 0) {
        static const char *const what[3] = {"AX", "AY", "AZ"};
        const char *w;
        j->form = SBIK_FORM_ORIGIN;
        if ((rc = read_frame(r, &j->origin)) != 0) return rc;
        if (!(w = next_word(r)) || strcmp(w, "axis") != 0) return fail(r, "expected 'axis'");
        if ((rc = read_numbers(r, what, 3, j->axis)) != 0) return rc;
        if (j->axis[0] == 0 && j->axis[1] == 0 && j->axis[2] == 0) return fail(r, "zero axis");
    } else {
        return fail(r, "unknown joint form '%s' (dh, mdh, origin)", form);
    }
    return read_options(r, j);
}

/* Cut one line (comment removed) into words, in place. */
static int split(line_reader *r, char *s)
{
    char *hash = strchr(s, '#');
    if (hash) *hash = '\0';
    r->nwords = 0;
    r->at = 0;
    for (char *tok = strtok(s, " \t\r\f\v"); tok; tok = strtok(NULL, " \t\r\f\v")) {
        if (r->nwords == KIN_MAX_WORDS) return fail(r, "too many words");
        r->word[r->nwords++] = tok;
    }
    return 0;
}

typedef struct {
    int have_base, have_tool;
} parse_state;

static int parse_line(line_reader *r, parse_state *ps, kin_description *out)
{
    const char *w = next_word(r);
    sbik_chain_desc *d = &out->desc;
    if (!w) return 0;
    if (strcmp(w, "base") == 0) {
        if (ps->have_base) return fail(r, "a second base");
        if (d->n > 0) return fail(r, "base after a joint");
        ps->have_base = 1;
        int rc = read_frame(r, &d->base);
        if (rc) return rc;
    } else if (strcmp(w, "tool") == 0) {
        if (ps->have_tool) return fail(r, "a second tool");
        ps->have_tool = 1;
        int rc = read_frame(r, &d->tool);
        if (rc) return rc;
    } else if (strcmp(w, "joint") == 0) {
        if (d->n == SBIK_MAX_JOINTS) return fail(r, "more than %d joints", SBIK_MAX_JOINTS);
        int rc = read_joint(r, &out->joint[d->n]);
        if (rc) return rc;
        d->n++;
        return 0;
    } else {
        return fail(r, "unknown item '%s' (base, joint, tool)", w);
    }
    if (r->at < r->nwords) return fail(r, "unexpected '%s'", r->word[r->at]);
    return 0;
}

int kin_parse(const char *text, size_t len, const char *name, kin_description *out,
              char message[KIN_MAX_MESSAGE])
{
    char buf[KIN_MAX_LINE + 1];
    line_reader r;
    parse_state ps = {0, 0};
    size_t pos = 0;

    memset(&r, 0, sizeof r);
    memset(out, 0, sizeof *out);
    out->desc.joint = out->joint;
    r.name = name ? name : "-";
    r.message = message;
    message[0] = '\0';
    while (pos < len) {
        size_t end = pos;
        while (end < len && text[end] != '\n') end++;
        r.line++;
        if (end - pos > KIN_MAX_LINE) return fail(&r, "line longer than %d bytes", KIN_MAX_LINE);
        if (memchr(text + pos, '\0', end - pos)) return fail(&r, "NUL byte");
        memcpy(buf, text + pos, end - pos);
        buf[end - pos] = '\0';
        pos = end + 1;
        int rc = split(&r, buf);
        if (rc == 0) rc = parse_line(&r, &ps, out);
        if (rc) return rc;
    }
    if (out->desc.n == 0) {
        r.line = r.line > 0 ? r.line : 1;
        return fail(&r, "no joint");
    }
    return 0;
}
