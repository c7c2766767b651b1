/* problem.c - reference §9: parse one step from text, solve it, print the report. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "problem.h"

#ifdef SBIK_USE_FLOAT
#define NUM_FMT "%.9g"
#else
#define NUM_FMT "%.17g"
#endif

/* ------------------------------------------------------------------ */
/* Parsing                                                             */
/* ------------------------------------------------------------------ */

typedef struct {
    const char *name;
    FILE *err;
    int line;
    int nfields;
    char *field[SBIK_SOLVE_MAX_FIELDS];
    sbik_real value[SBIK_SOLVE_MAX_FIELDS]; /* value[i]: field[i] as a number */
} parser;

/* A keyword of a line and the numbers that follow it. */
typedef struct {
    const char *word;
    int present;
    int first; /* index of its first number in parser.field/value */
    int count;
} group;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static int malformed(const parser *ps, const char *fmt, ...)
{
    va_list ap;
    fprintf(ps->err, "sbik-solve: %s:%d: ", ps->name, ps->line);
    va_start(ap, fmt);
    vfprintf(ps->err, fmt, ap);
    va_end(ap);
    fputc('\n', ps->err);
    return SBIK_SOLVE_EXIT_MALFORMED;
}

enum { NUM_OK = 0, NUM_BAD = 1, NUM_RANGE = 2 };

/* strtod syntax over the whole field (inf, -inf and nan included). A finite
 * field that does not fit sbik_real is out of range. */
static int parse_number(const char *text, sbik_real *out)
{
    char *end = NULL;
    double v;
    int inf_literal;

    errno = 0;
    v = strtod(text, &end);
    if (end == text || *end != '\0') {
        return NUM_BAD;
    }
    inf_literal = strchr(text, 'i') != NULL || strchr(text, 'I') != NULL;
    if (isinf(v) && !inf_literal) {
        return NUM_RANGE; /* 1e999: overflowed to inf */
    }
    if (isfinite(v) && !isfinite((sbik_real)v)) {
        return NUM_RANGE; /* fits double, not float */
    }
    *out = (sbik_real)v;
    return NUM_OK;
}

static group *find_group(group *groups, int ngroups, const char *word)
{
    for (int g = 0; g < ngroups; g++) {
        if (strcmp(groups[g].word, word) == 0) {
            return &groups[g];
        }
    }
    return NULL;
}

/* Fields from `start` on are keywords of `groups`, each followed by its
 * numbers, each keyword at most once, in any order. */
static int scan_groups(parser *ps, int start, group *groups, int ngroups, const char *kind)
{
    int i = start;
    while (i < ps->nfields) {
        group *g = find_group(groups, ngroups, ps->field[i]);
        if (g == NULL) {
            return malformed(ps, "unknown keyword '%s' in a '%s' line", ps->field[i], kind);
        }
        if (g->present) {
            return malformed(ps, "'%s' given twice", g->word);
        }
        g->present = 1;
        g->first = i + 1;
        g->count = 0;
        i++;
        while (i < ps->nfields && find_group(groups, ngroups, ps->field[i]) == NULL) {
            int r = parse_number(ps->field[i], &ps->value[i]);
            if (r == NUM_BAD) {
                if (isalpha((unsigned char)ps->field[i][0])) {
                    return malformed(ps, "unknown keyword '%s' in a '%s' line", ps->field[i],
                                     kind);
                }
                return malformed(ps, "bad number '%s' after '%s'", ps->field[i], g->word);
            }
            if (r == NUM_RANGE) {
                return malformed(ps, "number '%s' after '%s' is out of range", ps->field[i],
                                 g->word);
            }
            g->count++;
            i++;
        }
    }
    return SBIK_SOLVE_EXIT_OK;
}

/* A keyword that must be there. */
static int need(const parser *ps, const group *g, const char *kind)
{
    if (!g->present) {
        return malformed(ps, "'%s' line without '%s'", kind, g->word);
    }
    return SBIK_SOLVE_EXIT_OK;
}

/* A present keyword followed by exactly `count` numbers (count >= 1). */
static int need_count(const parser *ps, const group *g, int count)
{
    if (!g->present) {
        return SBIK_SOLVE_EXIT_OK;
    }
    if (g->count == 0) {
        return malformed(ps, "missing number after '%s'", g->word);
    }
    if (g->count != count) {
        return malformed(ps, "'%s' takes %d number%s, got %d", g->word, count,
                         count == 1 ? "" : "s", g->count);
    }
    return SBIK_SOLVE_EXIT_OK;
}

static void copy_values(const parser *ps, const group *g, sbik_real *out)
{
    for (int k = 0; k < g->count; k++) {
        out[k] = ps->value[g->first + k];
    }
}

static sbik_real group_value(const parser *ps, const group *g, sbik_real absent)
{
    return g->present ? ps->value[g->first] : absent;
}

static int parse_dof(parser *ps, sbik_solve_problem *pb)
{
    group g[1] = {{"dof", 0, 0, 0}};
    int rc = scan_groups(ps, 0, g, 1, "dof");
    sbik_real v;
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need_count(ps, &g[0], 1);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    if (pb->n != 0) {
        return malformed(ps, "'dof' given twice");
    }
    v = ps->value[g[0].first];
    if (!(v >= SBIK_R(1.0) && v <= (sbik_real)SBIK_MAX_JOINTS) || v != (sbik_real)(int)v) {
        return malformed(ps, "dof must be an integer from 1 to SBIK_MAX_JOINTS = %d, got '%s'",
                         SBIK_MAX_JOINTS, ps->field[g[0].first]);
    }
    pb->n = (int)v;
    return SBIK_SOLVE_EXIT_OK;
}

static int parse_param(parser *ps, sbik_solve_problem *pb, int *seen)
{
    group g[4] = {{"eps", 0, 0, 0}, {"lambda", 0, 0, 0}, {"tol", 0, 0, 0}, {"vtol", 0, 0, 0}};
    int rc = scan_groups(ps, 1, g, 4, "param");
    for (int k = 0; k < 4 && rc == SBIK_SOLVE_EXIT_OK; k++) {
        rc = need_count(ps, &g[k], 1);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    if (*seen) {
        return malformed(ps, "'param' given twice");
    }
    *seen = 1;
    pb->params.eps = group_value(ps, &g[0], pb->params.eps);
    pb->params.lambda_max = group_value(ps, &g[1], pb->params.lambda_max);
    pb->params.tol = group_value(ps, &g[2], pb->params.tol);
    pb->params.vtol = group_value(ps, &g[3], pb->params.vtol);
    return SBIK_SOLVE_EXIT_OK;
}

static int parse_step(parser *ps, sbik_solve_problem *pb)
{
    group g[2] = {{"dt", 0, 0, 0}, {"qdmax", 0, 0, 0}};
    int rc;
    if (pb->n == 0) {
        return malformed(ps, "'step' before 'dof'");
    }
    rc = scan_groups(ps, 1, g, 2, "step");
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[0], "step");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need_count(ps, &g[0], 1);
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need_count(ps, &g[1], pb->n);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    if (pb->has_step) {
        return malformed(ps, "'step' given twice");
    }
    pb->has_step = 1;
    pb->dt = ps->value[g[0].first];
    pb->has_qdmax = g[1].present;
    if (g[1].present) {
        copy_values(ps, &g[1], pb->qdmax);
    }
    return SBIK_SOLVE_EXIT_OK;
}

static int parse_motion(parser *ps, sbik_solve_problem *pb)
{
    group g[3] = {{"continuity", 0, 0, 0}, {"qddmax", 0, 0, 0}, {"qdddmax", 0, 0, 0}};
    int rc;
    if (pb->n == 0) {
        return malformed(ps, "'motion' before 'dof'");
    }
    rc = scan_groups(ps, 1, g, 3, "motion");
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need_count(ps, &g[0], 1);
    }
    for (int k = 1; k < 3 && rc == SBIK_SOLVE_EXIT_OK; k++) {
        rc = need_count(ps, &g[k], pb->n);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    if (pb->has_motion) {
        return malformed(ps, "'motion' given twice");
    }
    pb->has_motion = 1;
    pb->continuity = group_value(ps, &g[0], SBIK_R(0.0));
    pb->has_qddmax = g[1].present;
    pb->has_qdddmax = g[2].present;
    if (g[1].present) {
        copy_values(ps, &g[1], pb->qddmax);
    }
    if (g[2].present) {
        copy_values(ps, &g[2], pb->qdddmax);
    }
    return SBIK_SOLVE_EXIT_OK;
}

static int parse_previous(parser *ps, sbik_solve_problem *pb)
{
    group g[3] = {{"qdot", 0, 0, 0}, {"before", 0, 0, 0}, {"included", 0, 0, 0}};
    sbik_motion_state *st = &pb->previous;
    int rc;
    if (pb->n == 0) {
        return malformed(ps, "'previous' before 'dof'");
    }
    rc = scan_groups(ps, 1, g, 3, "previous");
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[0], "previous");
    }
    for (int k = 0; k < 2 && rc == SBIK_SOLVE_EXIT_OK; k++) {
        rc = need_count(ps, &g[k], pb->n);
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need_count(ps, &g[2], 1);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    if (pb->has_previous) {
        return malformed(ps, "'previous' given twice");
    }
    pb->has_previous = 1;
    copy_values(ps, &g[0], st->qdot);
    copy_values(ps, &g[g[1].present ? 1 : 0], st->qdot_before);
    st->has_choice = g[2].present;
    if (g[2].present) {
        double mask = (double)ps->value[g[2].first];
        if (!(mask >= 0 && mask <= 4294967295.0) || mask != floor(mask)) {
            return malformed(ps, "included must be a task mask (an integer 0 .. 2^32-1), got '%s'",
                             ps->field[g[2].first]);
        }
        st->included = (uint32_t)mask;
    }
    return SBIK_SOLVE_EXIT_OK;
}

/* The part of eq and set lines that is common: room, dof, gain and J. */
static int start_task(const parser *ps, const sbik_solve_problem *pb, const char *kind)
{
    if (pb->n == 0) {
        return malformed(ps, "'%s' task before 'dof'", kind);
    }
    if (pb->ntasks >= SBIK_MAX_TASKS) {
        return malformed(ps, "more tasks than SBIK_MAX_TASKS = %d", SBIK_MAX_TASKS);
    }
    return SBIK_SOLVE_EXIT_OK;
}

static int check_J(const parser *ps, const group *J, int rows, int n)
{
    if (J->count == 0) {
        return malformed(ps, "missing number after 'J'");
    }
    if (J->count != rows * n) {
        return malformed(ps, "'J' has %d numbers, expected %d (%d row%s x dof %d)", J->count,
                         rows * n, rows, rows == 1 ? "" : "s", n);
    }
    return SBIK_SOLVE_EXIT_OK;
}

static int parse_eq(parser *ps, sbik_solve_problem *pb)
{
    enum { GAIN, ERROR, FF, JAC, NG };
    group g[NG] = {{"gain", 0, 0, 0}, {"error", 0, 0, 0}, {"ff", 0, 0, 0}, {"J", 0, 0, 0}};
    sbik_solve_task *t;
    int rows;
    int rc = start_task(ps, pb, "eq");
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = scan_groups(ps, 1, g, NG, "eq");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[GAIN], "eq");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[ERROR], "eq");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[JAC], "eq");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need_count(ps, &g[GAIN], 1);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    rows = g[ERROR].count;
    if (rows == 0) {
        return malformed(ps, "missing number after 'error'");
    }
    if (rows > SBIK_MAX_TASK_ROWS) {
        return malformed(ps, "'error' has %d numbers: more rows than SBIK_MAX_TASK_ROWS = %d",
                         rows, SBIK_MAX_TASK_ROWS);
    }
    rc = need_count(ps, &g[FF], rows);
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = check_J(ps, &g[JAC], rows, pb->n);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    t = &pb->task[pb->ntasks++];
    memset(t, 0, sizeof(*t));
    t->line = ps->line;
    t->kind = SBIK_SOLVE_EQ;
    t->rows = rows;
    t->gain = ps->value[g[GAIN].first];
    copy_values(ps, &g[ERROR], t->error);
    t->has_ff = g[FF].present;
    if (t->has_ff) {
        copy_values(ps, &g[FF], t->ff);
    }
    copy_values(ps, &g[JAC], t->J);
    return SBIK_SOLVE_EXIT_OK;
}

static int parse_set(parser *ps, sbik_solve_problem *pb)
{
    enum { GAIN, SIGMA, MIN, MAX, AMIN, AMAX, HYST, PREV, JAC, NG };
    group g[NG] = {{"gain", 0, 0, 0}, {"sigma", 0, 0, 0}, {"min", 0, 0, 0},
                   {"max", 0, 0, 0},  {"amin", 0, 0, 0},  {"amax", 0, 0, 0},
                   {"hyst", 0, 0, 0}, {"prev", 0, 0, 0},  {"J", 0, 0, 0}};
    sbik_solve_task *t;
    sbik_real prev;
    int rc = start_task(ps, pb, "set");
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = scan_groups(ps, 1, g, NG, "set");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[GAIN], "set");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[SIGMA], "set");
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = need(ps, &g[JAC], "set");
    }
    for (int k = GAIN; k < JAC && rc == SBIK_SOLVE_EXIT_OK; k++) {
        rc = need_count(ps, &g[k], 1);
    }
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = check_J(ps, &g[JAC], 1, pb->n);
    }
    if (rc != SBIK_SOLVE_EXIT_OK) {
        return rc;
    }
    prev = group_value(ps, &g[PREV], SBIK_R(0.0));
    if (!(prev == SBIK_R(-1.0) || prev == SBIK_R(0.0) || prev == SBIK_R(1.0))) {
        return malformed(ps, "'prev' must be -1, 0 or 1, got '%s'", ps->field[g[PREV].first]);
    }
    t = &pb->task[pb->ntasks++];
    memset(t, 0, sizeof(*t));
    t->line = ps->line;
    t->kind = SBIK_SOLVE_SET;
    t->rows = 1;
    t->gain = ps->value[g[GAIN].first];
    t->sigma = ps->value[g[SIGMA].first];
    t->set.gain = t->gain;
    t->set.min = group_value(ps, &g[MIN], (sbik_real)-INFINITY);
    t->set.max = group_value(ps, &g[MAX], (sbik_real)INFINITY);
    t->set.amin = group_value(ps, &g[AMIN], (sbik_real)-INFINITY);
    t->set.amax = group_value(ps, &g[AMAX], (sbik_real)INFINITY);
    t->set.hyst = group_value(ps, &g[HYST], SBIK_R(0.0));
    t->prev = (int)prev;
    copy_values(ps, &g[JAC], t->J);
    return SBIK_SOLVE_EXIT_OK;
}

/* Split buf into blank-separated fields, up to a '#'. */
static int split_fields(parser *ps, char *buf)
{
    char *p = buf;
    ps->nfields = 0;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == '\v' || *p == '\f') {
            p++;
        }
        if (*p == '\0' || *p == '#') {
            return SBIK_SOLVE_EXIT_OK;
        }
        if (ps->nfields >= SBIK_SOLVE_MAX_FIELDS) {
            return malformed(ps, "more than %d fields on one line", SBIK_SOLVE_MAX_FIELDS);
        }
        ps->field[ps->nfields++] = p;
        while (*p != '\0' && *p != '#' && *p != ' ' && *p != '\t' && *p != '\r' &&
               *p != '\n' && *p != '\v' && *p != '\f') {
            p++;
        }
        if (*p == '#') {
            *p = '\0';
            return SBIK_SOLVE_EXIT_OK;
        }
        if (*p != '\0') {
            *p++ = '\0';
        }
    }
}

static int parse_line(parser *ps, sbik_solve_problem *pb, int *param_seen)
{
    const char *kw = ps->field[0];
    if (strcmp(kw, "dof") == 0) {
        return parse_dof(ps, pb);
    }
    if (strcmp(kw, "param") == 0) {
        return parse_param(ps, pb, param_seen);
    }
    if (strcmp(kw, "step") == 0) {
        return parse_step(ps, pb);
    }
    if (strcmp(kw, "eq") == 0) {
        return parse_eq(ps, pb);
    }
    if (strcmp(kw, "set") == 0) {
        return parse_set(ps, pb);
    }
    if (strcmp(kw, "motion") == 0) {
        return parse_motion(ps, pb);
    }
    if (strcmp(kw, "previous") == 0) {
        return parse_previous(ps, pb);
    }
    return malformed(ps,
                     "unknown keyword '%s' (expected dof, param, step, eq, set, motion or previous)",
                     kw);
}

/* fgets that also says whether the line holds a NUL byte: reads up to a
 * newline or cap - 1 characters into buf (NUL-terminated), *len of them.
 * Returns 0 at end of input with nothing read. */
static int read_line(FILE *in, char *buf, size_t cap, size_t *len, int *nul)
{
    size_t n = 0;
    int c = 0;
    *nul = 0;
    while (n + 1 < cap && (c = getc(in)) != EOF) {
        if (c == '\0') *nul = 1;
        buf[n++] = (char)c;
        if (c == '\n') break;
    }
    buf[n] = '\0';
    *len = n;
    return n > 0;
}

int sbik_solve_parse(FILE *in, const char *name, sbik_solve_problem *problem, FILE *err)
{
    static const size_t cap = SBIK_SOLVE_MAX_LINE;
    parser *ps = malloc(sizeof(*ps));
    char *buf = malloc(cap);
    int param_seen = 0;
    int rc = SBIK_SOLVE_EXIT_OK;

    if (ps == NULL || buf == NULL) {
        free(ps);
        free(buf);
        fprintf(err, "sbik-solve: %s: out of memory\n", name);
        return SBIK_SOLVE_EXIT_MALFORMED;
    }
    memset(problem, 0, sizeof(*problem));
    sbik_params_default(&problem->params);
    problem->dt = SBIK_R(1.0);
    ps->name = name;
    ps->err = err;
    ps->line = 0;

    size_t len = 0;
    int nul = 0;
    while (rc == SBIK_SOLVE_EXIT_OK && read_line(in, buf, cap, &len, &nul)) {
        ps->line++;
        if (nul) {
            /* strlen and strtod would stop at it and take the line's
             * start for all of it */
            rc = malformed(ps, "NUL byte in the line");
            break;
        }
        if (len == cap - 1 && buf[len - 1] != '\n' && !feof(in)) {
            rc = malformed(ps, "line longer than %d characters", SBIK_SOLVE_MAX_LINE - 2);
            break;
        }
        rc = split_fields(ps, buf);
        if (rc == SBIK_SOLVE_EXIT_OK && ps->nfields > 0) {
            rc = parse_line(ps, problem, &param_seen);
        }
    }
    if (rc == SBIK_SOLVE_EXIT_OK && ferror(in)) {
        rc = malformed(ps, "read error");
    }
    if (rc == SBIK_SOLVE_EXIT_OK && problem->n == 0) {
        rc = malformed(ps, "end of input without a 'dof' line");
    }
    free(buf);
    free(ps);
    return rc;
}

/* ------------------------------------------------------------------ */
/* Running                                                             */
/* ------------------------------------------------------------------ */

#define LOG_SLOTS (1L << SBIK_MAX_ENUMERATED)

/* The commented account lists candidates one by one up to this many. */
#define EXPLAIN_LIST_MAX 16

/* Every candidate the solver traced, at the slot of its mask. */
typedef struct {
    int filled[LOG_SLOTS];
    sbik_real qdot[LOG_SLOTS][SBIK_MAX_JOINTS];
    sbik_real norm[LOG_SLOTS];
    uint32_t violated[LOG_SLOTS];
    int extra; /* traced masks out of range (should not happen) */
} candidate_log;

typedef struct {
    sbik_solver solver;
    candidate_log log;
} run_state;

static void on_candidate(void *user, uint32_t mask, int n, const sbik_real *qdot, sbik_real norm,
                         uint32_t violated)
{
    candidate_log *log = user;
    if (mask >= (uint32_t)LOG_SLOTS || n < 1 || n > SBIK_MAX_JOINTS) {
        log->extra++;
        return;
    }
    log->filled[mask] = 1;
    for (int i = 0; i < n; i++) {
        log->qdot[mask][i] = qdot[i];
    }
    log->norm[mask] = norm;
    log->violated[mask] = violated;
}

static void print_vec(FILE *out, int n, const sbik_real *v)
{
    for (int i = 0; i < n; i++) {
        fprintf(out, " " NUM_FMT, (double)v[i]);
    }
}

/* The refusal report: the status and a safe stop. */
static int refuse(const sbik_solve_problem *pb, const char *name, int line, const char *what,
                  sbik_status st, FILE *out, FILE *err)
{
    fprintf(out, "status %s\nqdot", sbik_status_str(st));
    for (int i = 0; i < pb->n; i++) {
        fprintf(out, " 0");
    }
    fputc('\n', out);
    if (line > 0) {
        fprintf(err, "sbik-solve: %s:%d: the solver refuses %s: %s\n", name, line, what,
                sbik_status_str(st));
    } else {
        fprintf(err, "sbik-solve: %s: the solver refuses %s: %s\n", name, what,
                sbik_status_str(st));
    }
    return SBIK_SOLVE_EXIT_REFUSED;
}

/* The active tasks in priority order; returns their count. */
static int active_list(uint32_t active, int ntasks, int *list)
{
    int k = 0;
    for (int t = 0; t < ntasks; t++) {
        if ((active >> t) & 1u) {
            list[k++] = t;
        }
    }
    return k;
}

/* Candidate mask over enumerated tasks -> task-line bits (the extras beyond
 * K are always included). */
static uint32_t task_bits(uint32_t mask, const int *act, int k, int enumerated)
{
    uint32_t bits = 0;
    for (int b = 0; b < k; b++) {
        if (b >= enumerated || ((mask >> b) & 1u)) {
            bits |= 1u << act[b];
        }
    }
    return bits;
}

/* Lexicographic comparison of two violation vectors over act (priority
 * order): <0, 0, >0. */
static int compare_violations(uint32_t a, uint32_t b, const int *act, int k)
{
    for (int i = 0; i < k; i++) {
        int va = (int)((a >> act[i]) & 1u);
        int vb = (int)((b >> act[i]) & 1u);
        if (va != vb) {
            return va - vb;
        }
    }
    return 0;
}

/* A set of tasks, "{1,4}". */
static void print_task_list(FILE *out, uint32_t bits, int ntasks)
{
    int any = 0;
    fputc('{', out);
    for (int t = 0; t < ntasks; t++) {
        if ((bits >> t) & 1u) {
            fprintf(out, "%s%d", any ? "," : "", t);
            any = 1;
        }
    }
    fputc('}', out);
}

static void explain_task(FILE *out, const sbik_solve_problem *pb, const sbik_report *rep, int t,
                         const int *act, int k)
{
    const sbik_solve_task *task = &pb->task[t];
    int side = rep->side[t];
    int pos = -1;

    if (task->kind == SBIK_SOLVE_EQ) {
        fprintf(out, "#   task %d (line %d): eq, %d row%s, gain %g\n", t, task->line, task->rows,
                task->rows == 1 ? "" : "s", (double)task->gain);
        return;
    }
    fprintf(out, "#   task %d (line %d): set, sigma %g in [%g, %g], thresholds %g / %g: ", t,
            task->line, (double)task->sigma, (double)task->set.min, (double)task->set.max,
            (double)task->set.amin, (double)task->set.amax);
    if (side == 0) {
        fprintf(out, "inactive\n");
        return;
    }
    if (side > 0) {
        fprintf(out, "active, side +1 (%s)", task->sigma >= task->set.amax
                                                  ? "sigma >= amax"
                                                  : "held by hysteresis: prev +1, sigma > amax - hyst");
    } else {
        fprintf(out, "active, side -1 (%s)", task->sigma <= task->set.amin
                                                  ? "sigma <= amin"
                                                  : "held by hysteresis: prev -1, sigma < amin + hyst");
    }
    for (int i = 0; i < k; i++) {
        if (act[i] == t) {
            pos = i;
        }
    }
    if (pos >= 0 && pos < rep->enumerated) {
        fprintf(out, ", candidate bit %d\n", pos);
    } else {
        fprintf(out, ", beyond K = %d: always included\n", SBIK_MAX_ENUMERATED);
    }
}

/* What bound the step-safety scale (sbik_report's limiter), one line. */
static void explain_limiter(FILE *out, const sbik_report *rep)
{
    switch (rep->limiter) {
    case SBIK_LIMIT_NONE:
        fprintf(out, "# limiter none\n");
        break;
    case SBIK_LIMIT_JOINT_SPEED:
        fprintf(out, "# limiter joint speed %d (joint %d's speed limit set the scale)\n",
                rep->limit_index, rep->limit_index);
        break;
    case SBIK_LIMIT_TASK_BOUND:
        fprintf(out, "# limiter task bound %d (task %d, bit %d of the masks, would cross a bound)\n",
                rep->limit_index, rep->limit_index, rep->limit_index);
        break;
    default:
        fprintf(out, "# limiter %s %d\n", sbik_limiter_str(rep->limiter), rep->limit_index);
        break;
    }
}

/* What the motion rules of reference §11 did, when they are on. */
static void explain_motion(FILE *out, const sbik_solve_problem *pb, const sbik_report *rep)
{
    unsigned acted = rep->motion.acted;
    if (!pb->has_motion && !pb->has_previous) {
        return;
    }
    if (acted & SBIK_MOTION_KEPT) {
        fprintf(out, "# continuity kept the previous choice (candidate %lu of the enumerated"
                     " tasks) over reference §5's best\n", (unsigned long)rep->mask);
    }
    fprintf(out, "# acceleration scale beta %g%s, jerk scale gamma %g%s\n",
            (double)rep->motion.accel_scale, (acted & SBIK_MOTION_ACCEL) ? " (limited)" : "",
            (double)rep->motion.jerk_scale, (acted & SBIK_MOTION_JERK) ? " (limited)" : "");
    if (acted & SBIK_MOTION_OVERRIDE) {
        fprintf(out, "# a hard bound needed more change than the limits allow and got it"
                     " (see the limiter)\n");
    }
}

static void explain(FILE *out, const sbik_solve_problem *pb, const sbik_report *rep,
                    const candidate_log *log, const int *act, int k)
{
    uint32_t chosen = rep->mask;
    uint32_t active = rep->active;
    int slots = rep->candidates;
    int kept = 0;
    int follows = 1;
    int nties = 0; /* kept candidates with the chosen norm, the chosen aside */

    if (slots > LOG_SLOTS) {
        slots = (int)LOG_SLOTS;
    }
    fprintf(out, "# tasks in priority order; task i is the i-th task line, bit i of a MASK:\n");
    for (int t = 0; t < pb->ntasks; t++) {
        explain_task(out, pb, rep, t, act, k);
    }
    if (k == 0) {
        fprintf(out, "# no active set-based task: one candidate, plain NSB (reference §4)\n");
    } else {
        fprintf(out, "# %d candidate%s over the active set-based task%s ", rep->candidates,
                rep->candidates == 1 ? "" : "s", k == 1 ? "" : "s");
        print_task_list(out, active, pb->ntasks);
        fprintf(out, "; valid for a task when side*(J qdot) <= vtol = %g:\n",
                (double)pb->params.vtol);
    }
    for (int m = 0; m < slots; m++) {
        uint32_t bits;
        if (!log->filled[m]) {
            continue;
        }
        if (slots > EXPLAIN_LIST_MAX) {
            fprintf(out, "#   (%d candidates: see the candidate lines above)\n", rep->candidates);
            break;
        }
        bits = task_bits((uint32_t)m, act, k, rep->enumerated);
        fprintf(out, "#   candidate %lu: includes ", (unsigned long)bits);
        print_task_list(out, bits, pb->ntasks);
        fprintf(out, ", excludes ");
        print_task_list(out, active & ~bits, pb->ntasks);
        if ((log->violated[m] & active) == 0) {
            fprintf(out, ": valid");
        } else {
            fprintf(out, ": violates tasks ");
            print_task_list(out, log->violated[m] & active, pb->ntasks);
        }
        fprintf(out, ", norm %.6g\n", (double)log->norm[m]);
    }
    if (chosen >= (uint32_t)slots || !log->filled[chosen]) {
        fprintf(out, "# the chosen candidate was not traced\n");
        return;
    }
    for (int m = 0; m < slots; m++) {
        int c;
        if (!log->filled[m]) {
            continue;
        }
        c = compare_violations(log->violated[m], log->violated[chosen], act, k);
        if (c < 0) {
            follows = 0;
        }
        if (c == 0) {
            kept++;
            if (log->norm[m] > log->norm[chosen]) {
                follows = 0;
            }
            if ((uint32_t)m != chosen && log->norm[m] == log->norm[chosen]) {
                nties++;
                if ((uint32_t)m < chosen) {
                    follows = 0;
                }
            }
        }
    }
    fprintf(out, "# chosen candidate %lu: ",
            (unsigned long)task_bits(chosen, act, k, rep->enumerated));
    if ((log->violated[chosen] & active) == 0) {
        fprintf(out, "valid for every active task, as %d of the %d candidates are;\n", kept,
                rep->candidates);
    } else {
        fprintf(out, "no candidate is valid for every active task; its violations are the\n"
                     "#   lexicographically smallest (higher-priority tasks kept valid first),"
                     " shared by %d candidate%s;\n", kept, kept == 1 ? "" : "s");
    }
    if (kept == 1) {
        fprintf(out, "#   it is the only one, norm %.6g\n", (double)log->norm[chosen]);
    } else {
        fprintf(out, "#   the largest norm among them wins: %.6g", (double)log->norm[chosen]);
        if (nties > 0) {
            int listed = 0;
            fprintf(out, " (tied with candidate%s", nties == 1 ? "" : "s");
            for (int m = 0; m < slots && listed < EXPLAIN_LIST_MAX; m++) {
                if (log->filled[m] && (uint32_t)m != chosen &&
                    compare_violations(log->violated[m], log->violated[chosen], act, k) == 0 &&
                    log->norm[m] == log->norm[chosen]) {
                    fprintf(out, "%s %lu", listed == 0 ? "" : ",",
                            (unsigned long)task_bits((uint32_t)m, act, k, rep->enumerated));
                    listed++;
                }
            }
            if (nties > listed) {
                fprintf(out, " and %d more", nties - listed);
            }
            fprintf(out, ";\n#   the smallest mask wins)");
        }
        fputc('\n', out);
    }
    if (!follows) {
        fprintf(out, "# note: by the traced numbers this choice does not follow reference §5\n");
    }
    if (rep->saturated) {
        fprintf(out, "# saturated: %d active tasks, only K = %d enumerated; the rest were"
                     " always included\n", k, SBIK_MAX_ENUMERATED);
    }
    if (!pb->has_step) {
        fprintf(out, "# reference §6 safety off (no step line): qdot is the chosen candidate\n");
    } else if (rep->alpha < SBIK_R(1.0)) {
        fprintf(out, "# reference §6 safety scaled the chosen candidate by %.9g (dt %g)\n",
                (double)rep->alpha, (double)pb->dt);
    } else {
        fprintf(out, "# reference §6 safety on (dt %g): no scaling needed\n", (double)pb->dt);
    }
    explain_limiter(out, rep);
    explain_motion(out, pb, rep);
    if (rep->singular_met) {
        fprintf(out, "# smallest singular value met: %g (eps %g, lambda %g, tol %g)%s\n",
                (double)rep->min_singular, (double)pb->params.eps,
                (double)pb->params.lambda_max, (double)pb->params.tol,
                rep->damped ? "; some pseudoinverse was damped" : "");
    } else {
        fprintf(out, "# smallest singular value met: none (no task took part)\n");
    }
}

/* The motion and previous lines, after the tasks (the previous choice
 * names tasks). */
static sbik_status configure_motion(sbik_solver *s, const sbik_solve_problem *pb)
{
    sbik_status st = SBIK_OK;
    if (pb->has_motion) {
        st = sbik_solver_set_continuity(s, pb->continuity);
        if (!SBIK_FAILED(st) && pb->has_qddmax) {
            st = sbik_solver_set_accel_limits(s, pb->qddmax);
        }
        if (!SBIK_FAILED(st) && pb->has_qdddmax) {
            st = sbik_solver_set_jerk_limits(s, pb->qdddmax);
        }
    }
    if (!SBIK_FAILED(st) && pb->has_previous) {
        st = sbik_solver_set_motion_state(s, &pb->previous);
    }
    return st;
}

int sbik_solve_run(const sbik_solve_problem *pb, const char *name, int explain_flag, FILE *out,
                   FILE *err)
{
    run_state *rs = calloc(1, sizeof(*rs));
    sbik_solver *s;
    sbik_report rep;
    sbik_real qdot[SBIK_MAX_JOINTS];
    int act[SBIK_MAX_TASKS];
    int k;
    int rc = SBIK_SOLVE_EXIT_OK;
    sbik_status st;

    if (rs == NULL) {
        return refuse(pb, name, 0, "to start (out of memory)", SBIK_ERR_STATE, out, err);
    }
    s = &rs->solver;
    st = sbik_solver_init(s, pb->n, &pb->params);
    if (SBIK_FAILED(st)) {
        char what[160];
        sbik_abi mine = SBIK_ABI_OF(sbik_solver);
        char why[96];
        const char *reason = st == SBIK_ERR_CONFIG ? sbik_abi_explain(&mine, 0, why, sizeof why)
                                                   : sbik_params_why(&pb->params);
        snprintf(what, sizeof what, "the dof or the parameters (%s)",
                 reason ? reason : "dof out of range");
        rc = refuse(pb, name, 0, what, st, out, err);
        goto done;
    }
    /* Without a step line: exactly the paper's algorithm. */
    st = sbik_solver_set_safety(s, pb->has_step ? 1 : 0);
    if (!SBIK_FAILED(st) && pb->has_qdmax) {
        st = sbik_solver_set_speed_limits(s, pb->qdmax);
    }
    if (SBIK_FAILED(st)) {
        rc = refuse(pb, name, 0, "the step line", st, out, err);
        goto done;
    }
    for (int t = 0; t < pb->ntasks; t++) {
        const sbik_solve_task *task = &pb->task[t];
        int id = -1;
        if (task->kind == SBIK_SOLVE_EQ) {
            st = sbik_solver_add_equality(s, task->rows, task->gain, &id);
        } else {
            st = sbik_solver_add_set(s, &task->set, &id);
            if (!SBIK_FAILED(st) && task->prev != 0) {
                st = sbik_solver_set_side(s, id, task->prev);
            }
        }
        if (!SBIK_FAILED(st) && id != t) {
            st = SBIK_ERR_TASK_ID; /* masks below assume index = line order */
        }
        if (SBIK_FAILED(st)) {
            rc = refuse(pb, name, task->line, "this task", st, out, err);
            goto done;
        }
    }
    st = configure_motion(s, pb);
    if (SBIK_FAILED(st)) {
        rc = refuse(pb, name, 0, "the motion or previous line", st, out, err);
        goto done;
    }
    if (explain_flag) {
        st = sbik_solver_set_trace(s, on_candidate, &rs->log);
        if (SBIK_FAILED(st)) {
            rc = refuse(pb, name, 0, "the trace", st, out, err);
            goto done;
        }
    }
    for (int t = 0; t < pb->ntasks; t++) {
        const sbik_solve_task *task = &pb->task[t];
        if (task->kind == SBIK_SOLVE_EQ) {
            st = sbik_solver_feed_equality(s, t, task->J, task->error,
                                           task->has_ff ? task->ff : NULL);
        } else {
            st = sbik_solver_feed_set(s, t, task->J, task->sigma);
        }
        if (SBIK_FAILED(st)) {
            rc = refuse(pb, name, task->line, "this task's data", st, out, err);
            goto done;
        }
    }
    memset(&rep, 0, sizeof(rep));
    st = sbik_solver_step(s, pb->dt, qdot, &rep);
    if (SBIK_FAILED(st)) {
        rc = refuse(pb, name, 0, "the step", st, out, err);
        goto done;
    }

    fprintf(out, "status %s\nqdot", sbik_status_str(st));
    print_vec(out, pb->n, qdot);
    /* Masks in decimal; bit i is the i-th task line (= solver task index). */
    fprintf(out, "\nactive %lu\nincluded %lu\ncandidates %d\nscale " NUM_FMT "\nsaturated %d\n",
            (unsigned long)rep.active, (unsigned long)rep.included, rep.candidates,
            (double)rep.alpha, rep.saturated ? 1 : 0);
    if (pb->has_motion || pb->has_previous) {
        fprintf(out, "motion %u accel " NUM_FMT " jerk " NUM_FMT "\n", rep.motion.acted,
                (double)rep.motion.accel_scale, (double)rep.motion.jerk_scale);
    }
    if (!explain_flag) {
        goto done;
    }
    k = active_list(rep.active, pb->ntasks, act);
    for (long m = 0; m < LOG_SLOTS && m < rep.candidates; m++) {
        const candidate_log *log = &rs->log;
        if (!log->filled[m]) {
            continue;
        }
        fprintf(out, "candidate %lu qdot",
                (unsigned long)task_bits((uint32_t)m, act, k, rep.enumerated));
        print_vec(out, pb->n, log->qdot[m]);
        fprintf(out, " norm " NUM_FMT " violations", (double)log->norm[m]);
        for (int i = 0; i < k; i++) {
            fprintf(out, " %u", (unsigned)((log->violated[m] >> act[i]) & 1u));
        }
        fprintf(out, " %s\n", (uint32_t)m == rep.mask ? "chosen" : "-");
    }
    explain(out, pb, &rep, &rs->log, act, k);

done:
    free(rs);
    return rc;
}

int sbik_solve_stream(FILE *in, const char *name, int explain_flag, FILE *out, FILE *err)
{
    sbik_solve_problem *pb = malloc(sizeof(*pb));
    int rc;
    if (pb == NULL) {
        fprintf(err, "sbik-solve: out of memory\n");
        return SBIK_SOLVE_EXIT_MALFORMED;
    }
    rc = sbik_solve_parse(in, name, pb, err);
    if (rc == SBIK_SOLVE_EXIT_OK) {
        rc = sbik_solve_run(pb, name, explain_flag, out, err);
    }
    free(pb);
    return rc;
}

/* ------------------------------------------------------------------ */
/* Command line                                                        */
/* ------------------------------------------------------------------ */

static void usage(FILE *f)
{
    fprintf(f,
"usage: sbik-solve [--explain] FILE|-\n"
"       sbik-solve --help\n"
"Solve one sbik step described in FILE (- reads standard input).\n"
"\n"
"Input, one item per line, '#' starts a comment, numbers in strtod syntax\n"
"(inf, -inf, nan included); keywords of a line in any order, each once:\n"
"  dof N                                   required, before step and tasks\n"
"  param [eps E] [lambda L] [tol T] [vtol V]   optional, over the defaults\n"
"  step dt DT [qdmax v1 .. vN]             optional: reference §6 safety on\n"
"  eq  gain G error e1 .. em [ff f1 .. fm] J j11 .. jmN   (row-major)\n"
"  set gain G sigma S [min A] [max B] [amin C] [amax D] [hyst H] [prev P]\n"
"      J j1 .. jN                          (min/amin -inf, max/amax inf,\n"
"                                           hyst 0, prev -1|0|1 default 0)\n"
"  motion [continuity C] [qddmax a1 .. aN] [qdddmax j1 .. jN]\n"
"                                          optional: the motion rules\n"
"  previous qdot v1 .. vN [before w1 .. wN] [included MASK]\n"
"                                          optional: the previous period\n"
"                                          (before = qdot, no choice by default)\n"
"Tasks in priority order, at most %d, equality rows at most %d, dof at most %d.\n"
"Without a step line safety is off (the paper's algorithm) and dt = 1.\n"
"\n"
"Output: status, qdot, active MASK, included MASK, candidates, scale,\n"
"saturated (then 'motion ACTED accel BETA jerk GAMMA' with a motion or\n"
"previous line); MASKs are decimal, bit i = the i-th task line. --explain adds\n"
"one 'candidate MASK qdot .. norm X violations V.. chosen|-' line per\n"
"candidate (violations: one 0/1 per active task in priority order) and a\n"
"commented ('#') account of the choice, with what limited the step\n"
"('# limiter none|joint speed J|task bound T') and the smallest singular\n"
"value met (or none). The format is docs/reference.md section 9.\n"
"\n"
"Exit: 0 solved (status ok or a warning); 1 the solver refused the data\n"
"(status NAME and a zero qdot are printed); 2 malformed input or usage.\n",
            SBIK_MAX_TASKS, SBIK_MAX_TASK_ROWS, SBIK_MAX_JOINTS);
}

int sbik_solve_main(int argc, char **argv, FILE *in, FILE *out, FILE *err)
{
    int explain_flag = 0;
    const char *path = NULL;
    int options_done = 0;
    FILE *f;
    int rc;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!options_done && strcmp(a, "--help") == 0) {
            usage(out);
            return SBIK_SOLVE_EXIT_OK;
        }
        if (!options_done && strcmp(a, "--explain") == 0) {
            explain_flag = 1;
        } else if (!options_done && strcmp(a, "--") == 0) {
            options_done = 1;
        } else if (!options_done && a[0] == '-' && a[1] != '\0') {
            fprintf(err, "sbik-solve: unknown option '%s'\n", a);
            usage(err);
            return SBIK_SOLVE_EXIT_MALFORMED;
        } else if (path != NULL) {
            fprintf(err, "sbik-solve: more than one input file ('%s', '%s')\n", path, a);
            usage(err);
            return SBIK_SOLVE_EXIT_MALFORMED;
        } else {
            path = a;
        }
    }
    if (path == NULL) {
        fprintf(err, "sbik-solve: no input file (use - for standard input)\n");
        usage(err);
        return SBIK_SOLVE_EXIT_MALFORMED;
    }
    if (strcmp(path, "-") == 0) {
        return sbik_solve_stream(in, "<stdin>", explain_flag, out, err);
    }
    f = fopen(path, "r");
    if (f == NULL) {
        fprintf(err, "sbik-solve: %s: %s\n", path, strerror(errno));
        return SBIK_SOLVE_EXIT_MALFORMED;
    }
    rc = sbik_solve_stream(f, path, explain_flag, out, err);
    fclose(f);
    return rc;
}
