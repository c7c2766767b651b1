/*
 * sbik-kin - forward kinematics and the tool's geometric Jacobian of a
 * chain description (docs/chain.md).
 *
 *   sbik-kin FILE Q1 ... Qn    one block for this q
 *   sbik-kin FILE -            one block per line of standard input (n values)
 *
 * A block: `pose R11 R12 R13 X R21 R22 R23 Y R31 R32 R33 Z` (the tool frame
 * in the base's world frame), then six lines `j` and the n entries of one row
 * of the tool's geometric Jacobian (vx, vy, vz, wx, wy, wz), all %.17g.
 * Exit 0; 2 on a malformed file, a wrong count or a bad value of q
 * (FILE:LINE: reason, or -:LINE: for standard input); 1 on a read error.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "desc.h"

#define KIN_MAX_FILE (1L << 20)

static sbik_chain chain;
static kin_description description;

static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    if (!f) return NULL;
    buf = malloc(KIN_MAX_FILE + 1);
    if (!buf) {
        fclose(f);
        return NULL;
    }
    *len = fread(buf, 1, KIN_MAX_FILE + 1, f);
    if (ferror(f) || *len > KIN_MAX_FILE) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    return buf;
}

/* n finite numbers from words; returns the count read, -1 on a bad word. */
static int parse_q(char **words, int count, sbik_real *q, int n)
{
    if (count != n) return count;
    for (int i = 0; i < count; i++) {
        char *end = NULL;
        double v = strtod(words[i], &end);
        if (end == words[i] || *end != '\0' || !isfinite(v) || !isfinite((sbik_real)v)) return -1;
        q[i] = (sbik_real)v;
    }
    return n;
}

static int print_block(const sbik_real *q, const char *where)
{
    int n = sbik_chain_joints(&chain);
    sbik_real R[9], p[3], J[6 * SBIK_MAX_JOINTS];
    sbik_status st = sbik_chain_update(&chain, q);
    if (st == SBIK_OK) st = sbik_chain_frame(&chain, n + 1, R, p);
    if (st == SBIK_OK) st = sbik_chain_jacobian(&chain, n + 1, J);
    if (st != SBIK_OK) {
        fprintf(stderr, "sbik-kin: %s: q refused: %s\n", where, sbik_status_str(st));
        return 2;
    }
    printf("pose");
    for (int i = 0; i < 3; i++)
        printf(" %.17g %.17g %.17g %.17g", (double)R[i * 3], (double)R[i * 3 + 1],
               (double)R[i * 3 + 2], (double)p[i]);
    printf("\n");
    for (int r = 0; r < 6; r++) {
        printf("j");
        for (int j = 0; j < n; j++) printf(" %.17g", (double)J[r * n + j]);
        printf("\n");
    }
    return 0;
}

static int run_stdin(int n)
{
    char line[4096];
    int lineno = 0;
    while (fgets(line, sizeof line, stdin)) {
        char *words[SBIK_MAX_JOINTS + 1], where[64];
        int count = 0;
        sbik_real q[SBIK_MAX_JOINTS];
        lineno++;
        snprintf(where, sizeof where, "-:%d", lineno);
        if (!strchr(line, '\n') && !feof(stdin)) {
            fprintf(stderr, "sbik-kin: %s: line too long\n", where);
            return 2;
        }
        for (char *t = strtok(line, " \t\r\n"); t; t = strtok(NULL, " \t\r\n")) {
            if (count == SBIK_MAX_JOINTS + 1) break;
            words[count++] = t;
        }
        int got = parse_q(words, count, q, n);
        if (got != n) {
            if (got < 0)
                fprintf(stderr, "sbik-kin: %s: a joint value is not a finite number\n", where);
            else
                fprintf(stderr, "sbik-kin: %s: expected %d joint values, got %s%d\n", where, n,
                        count > SBIK_MAX_JOINTS ? "more than " : "",
                        count > SBIK_MAX_JOINTS ? SBIK_MAX_JOINTS : count);
            return 2;
        }
        int rc = print_block(q, where);
        if (rc) return rc;
    }
    if (ferror(stdin)) {
        fprintf(stderr, "sbik-kin: read error on standard input\n");
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    char message[KIN_MAX_MESSAGE];
    size_t len = 0;
    if (argc < 3) {
        fprintf(stderr, "usage: sbik-kin FILE Q1 ... Qn | sbik-kin FILE -\n");
        return 2;
    }
    char *text = read_file(argv[1], &len);
    if (!text) {
        fprintf(stderr, "sbik-kin: cannot read %s: %s\n", argv[1], strerror(errno));
        return 1;
    }
    int line = kin_parse(text, len, argv[1], &description, message);
    free(text);
    if (line) {
        fprintf(stderr, "sbik-kin: %s\n", message);
        return 2;
    }
    sbik_status st = sbik_chain_init(&chain, &description.desc);
    if (st != SBIK_OK) {
        fprintf(stderr, "sbik-kin: %s:1: the chain is refused: %s\n", argv[1], sbik_status_str(st));
        return 2;
    }
    int n = description.desc.n;
    if (argc == 3 && strcmp(argv[2], "-") == 0) return run_stdin(n);
    sbik_real q[SBIK_MAX_JOINTS];
    int got = parse_q(argv + 2, argc - 2, q, n);
    if (got != n) {
        if (got < 0)
            fprintf(stderr, "sbik-kin: %s: a joint value is not a finite number\n", argv[1]);
        else
            fprintf(stderr, "sbik-kin: %s: expected %d joint values, got %d\n", argv[1], n,
                    argc - 2);
        return 2;
    }
    return print_block(q, argv[1]);
}
