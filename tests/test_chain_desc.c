/*
 * test_chain_desc.c - the chain description parser (tools/kin/desc.c) and
 * the sbik-kin tool: every form read into the fields it names, every
 * refusal with its line number, and the tool's output against the library.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "sbik_test.h"
#include "sbik/sbik_chain.h"
#include "../tools/kin/desc.h"

static kin_description d;
static char message[KIN_MAX_MESSAGE];

static int parse(const char *text)
{
    return kin_parse(text, strlen(text), "t.chain", &d, message);
}

static void test_every_form_is_read_into_its_fields(void **state)
{
    (void)state;
    const char *text = "# a comment line\n"
                       "base 0.1 0.2 0.3 0.01 0.02 0.03   # trailing comment\n"
                       "\n"
                       "joint revolute dh 0.5 1.5 0.25 0.1 limits -1 2 speed 3\n"
                       "joint prismatic mdh 0.4 -1.5 0.7 0.05 speed 0.5 limits 0 0.3\n"
                       "joint revolute origin 1 2 3 0.1 0.2 0.3 axis 0 0 2\r\n"
                       "\tjoint prismatic origin 0 0 0 0 0 0 axis 1 1 0\n"
                       "tool 0 0 0.107 0 0 0";
    assert_int_equal(parse(text), 0);
    assert_int_equal(d.desc.n, 4);
    assert_ptr_equal(d.desc.joint, d.joint);
    assert_near(d.desc.base.xyz[1], (double)SBIK_R(0.2), 0);
    assert_near(d.desc.base.rpy[2], (double)SBIK_R(0.03), 0);
    assert_near(d.desc.tool.xyz[2], (double)SBIK_R(0.107), 0);
    assert_int_equal(d.joint[0].type, SBIK_JOINT_REVOLUTE);
    assert_int_equal(d.joint[0].form, SBIK_FORM_DH);
    assert_near(d.joint[0].a, 0.5, 0);
    assert_near(d.joint[0].alpha, 1.5, 0);
    assert_near(d.joint[0].fixed, 0.25, 0);
    assert_near(d.joint[0].offset, (double)SBIK_R(0.1), 0);
    assert_near(d.joint[0].qmin, -1, 0);
    assert_near(d.joint[0].qmax, 2, 0);
    assert_near(d.joint[0].qdmax, 3, 0);
    assert_int_equal(d.joint[1].type, SBIK_JOINT_PRISMATIC);
    assert_int_equal(d.joint[1].form, SBIK_FORM_MDH);
    assert_near(d.joint[1].qmax, (double)SBIK_R(0.3), 0);
    assert_near(d.joint[1].qdmax, 0.5, 0);
    assert_int_equal(d.joint[2].form, SBIK_FORM_ORIGIN);
    assert_near(d.joint[2].origin.xyz[2], 3, 0);
    assert_near(d.joint[2].origin.rpy[0], (double)SBIK_R(0.1), 0);
    assert_near(d.joint[2].axis[2], 2, 0);
    assert_true(isinf(d.joint[2].qmax) && d.joint[2].qmax > 0);
    assert_true(isinf(d.joint[2].qdmax));
    assert_int_equal(d.joint[3].type, SBIK_JOINT_PRISMATIC);
    assert_int_equal(sbik_chain_init(&(sbik_chain){0}, &d.desc), SBIK_OK);
}

/* Each bad text is refused at its line, with a message naming it. */
static void test_malformed_text_is_refused_at_its_line(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        int line;
    } bad[] = {
        {"", 1}, /* no joint */
        {"# nothing\n", 1},
        {"joint revolute dh 0 0 0\n", 1},     /* a number short */
        {"joint revolute dh 0 0 0 0 0\n", 1}, /* one too many */
        {"joint revolute dh 0 nan 0 0\n", 1},
        {"joint revolute dh 0 0 inf 0\n", 1},
        {"joint revolute dh 0 0 1e999 0\n", 1},
        {"joint revolute dh 0 0 0x 0\n", 1},
        {"joint revolute dh 0 0 0 0\njoint revolute dh 2e6 0 0 0\n", 2}, /* over 1e6 */
        {"joint revolute dh 0 0 0 0 limits 2 1\n", 1},
        {"joint revolute dh 0 0 0 0 limits 0\n", 1},
        {"joint revolute dh 0 0 0 0 speed 0\n", 1},
        {"joint revolute dh 0 0 0 0 speed -inf\n", 1},
        {"joint revolute dh 0 0 0 0 speed 1 speed 2\n", 1},
        {"joint revolute dh 0 0 0 0\njoint helical dh 0 0 0 0\n", 2},
        {"joint revolute dh 0 0 0 0\njoint revolute xyz 0 0 0 0\n", 2},
        {"joint revolute origin 0 0 0 0 0 0 axis 0 0 0\n", 1},
        {"joint revolute origin 0 0 0 0 0 0 0 0 1\n", 1},
        {"joint revolute dh 0 0 0 0\nbase 0 0 0 0 0 0\n", 2}, /* base after a joint */
        {"base 0 0 0 0 0 0\nbase 0 0 0 0 0 0\n", 2},
        {"joint revolute dh 0 0 0 0\ntool 0 0 0 0 0 0\ntool 0 0 0 0 0 0\n", 3},
        {"joint revolute dh 0 0 0 0\ntool 0 0 0 0 0\n", 2},
        {"joint revolute dh 0 0 0 0\nlink 1\n", 2},
        {"joint revolute dh 0 0 0 0\ntool 0 0 0 0 0 0 extra\n", 2},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int line = parse(bad[i].text);
        if (line != bad[i].line) fail_msg("case %zu: line %d (%s)", i, line, message);
        char want[32];
        snprintf(want, sizeof want, "t.chain:%d: ", bad[i].line);
        assert_true(strncmp(message, want, strlen(want)) == 0);
        assert_true(strlen(message) > strlen(want));
    }
}

static void test_nul_bytes_long_lines_and_too_many_joints_are_refused(void **state)
{
    (void)state;
    static char text[8 * KIN_MAX_LINE];
    const char nul[] = "joint revolute dh 0 0 0 0\njoint revolute dh 0\0 0 0 0\n";
    assert_int_equal(kin_parse(nul, sizeof nul - 1, "t.chain", &d, message), 2);
    assert_non_null(strstr(message, "NUL"));
    memset(text, ' ', KIN_MAX_LINE + 1);
    memcpy(text, "joint revolute dh 0 0 0 0", 25);
    assert_int_equal(kin_parse(text, KIN_MAX_LINE + 1, "t.chain", &d, message), 1);
    assert_int_equal(kin_parse(text, KIN_MAX_LINE, "t.chain", &d, message), 0);
    text[0] = '\0';
    for (int i = 0; i <= SBIK_MAX_JOINTS; i++) strcat(text, "joint revolute dh 0.1 0 0 0\n");
    assert_int_equal(parse(text), SBIK_MAX_JOINTS + 1);
    assert_non_null(strstr(message, "more than"));
}

/* Random texts: lines of the format's own shapes with random numbers, one
 * token in a few replaced by a stray word (NaN, Inf, overflow, hex, bytes,
 * keywords out of place). The parser returns 0 or a line within the text
 * with a message; a text it accepts the library accepts or refuses with a
 * status, and then gives finite frames (valgrind watches the reads). */
static void test_random_texts_parse_or_fail_cleanly(void **state)
{
    (void)state;
    static const char *const shapes[] = {"joint revolute dh N N N N",
                                         "joint prismatic mdh N N N N limits N N speed N",
                                         "joint revolute origin N N N N N N axis N N N speed N",
                                         "joint prismatic dh N N N N",
                                         "joint revolute mdh N N N N limits N N",
                                         "base N N N N N N",
                                         "tool N N N N N N",
                                         "# a comment N",
                                         ""};
    static const char *const numbers[] = {"0", "0.1", "-0.5", "1", "2.5", "-3", "1e-3", "0.333"};
    static const char *const stray[] = {"nan",   "inf",    "-inf",   "1e999", "0x1p3", "1e7",
                                        "\xff",  "limits", "axis",   "joint", "base",  "tool",
                                        "speed", "-0",     "1e-320", "",      "3 4",   "#"};
    static char text[8192];
    static sbik_chain chain;
    test_rng rng;
    int accepted = 0;
    test_rng_seed(&rng, 11);
    for (int trial = 0; trial < 3000; trial++) {
        size_t len = 0;
        int lines = (int)(1 + test_rng_next(&rng) % 10);
        for (int l = 0; l < lines; l++) {
            const char *shape = shapes[test_rng_next(&rng) % (sizeof shapes / sizeof shapes[0])];
            for (const char *c = shape; *c && len + 40 < sizeof text; c++) {
                const char *tok = NULL;
                if (*c == 'N') tok = numbers[test_rng_next(&rng) % 8];
                if (test_rng_uniform(&rng) < 0.01)
                    tok = stray[test_rng_next(&rng) % (sizeof stray / sizeof stray[0])];
                if (!tok) {
                    text[len++] = *c;
                    continue;
                }
                memcpy(text + len, tok, strlen(tok));
                len += strlen(tok);
                if (*c != 'N') text[len++] = *c;
            }
            text[len++] = '\n';
        }
        int line = kin_parse(text, len, "r.chain", &d, message);
        assert_true(line >= 0 && line <= lines + 1);
        if (line) {
            assert_true(strncmp(message, "r.chain:", 8) == 0);
            continue;
        }
        accepted++;
        assert_true(d.desc.n >= 1 && d.desc.n <= SBIK_MAX_JOINTS);
        sbik_status st = sbik_chain_init(&chain, &d.desc);
        if (st != SBIK_OK) {
            assert_true(SBIK_FAILED(st));
            continue;
        }
        sbik_real q[SBIK_MAX_JOINTS] = {0}, J[6 * SBIK_MAX_JOINTS], p[3];
        assert_int_equal(sbik_chain_update(&chain, q), SBIK_OK);
        assert_int_equal(sbik_chain_jacobian(&chain, d.desc.n + 1, J), SBIK_OK);
        assert_int_equal(sbik_chain_frame(&chain, d.desc.n + 1, NULL, p), SBIK_OK);
        for (int k = 0; k < 3; k++) assert_true(isfinite(p[k]));
        for (int k = 0; k < 6 * d.desc.n; k++) assert_true(isfinite(J[k]));
    }
    /* the texts reach past the parser often enough to mean something */
    if (accepted < 300 || accepted > 2990) fail_msg("%d of 3000 texts parsed", accepted);
}

/* Runs cmd, returns its exit status; its standard output into out. */
static int run(const char *cmd, char *out, size_t size)
{
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t len = fread(out, 1, size - 1, p);
    out[len] = '\0';
    int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* sbik-kin prints the library's pose and Jacobian of the tool, %.17g (so
 * the double build's numbers round-trip exactly), and exits 2 on bad input. */
static void test_sbik_kin_prints_the_library_pose_and_jacobian(void **state)
{
    (void)state;
    const char *build = getenv("SBIK_BUILD");
    static char cmd[512], out[1 << 14];
    static sbik_chain chain;
    static char text[1 << 14];
    if (!build) build = "build";
    FILE *f = fopen("robots/panda.chain", "rb");
    assert_non_null(f);
    size_t len = fread(text, 1, sizeof text, f);
    fclose(f);
    assert_int_equal(kin_parse(text, len, "panda", &d, message), 0);
    assert_int_equal(sbik_chain_init(&chain, &d.desc), SBIK_OK);
    const sbik_real q[7] = {SBIK_R(0.1), SBIK_R(-0.5), SBIK_R(0.2), SBIK_R(-2.1),
                            SBIK_R(0.3), SBIK_R(1.7),  SBIK_R(0.4)};
    sbik_real R[9], p[3], J[42];
    assert_int_equal(sbik_chain_update(&chain, q), SBIK_OK);
    assert_int_equal(sbik_chain_frame(&chain, 8, R, p), SBIK_OK);
    assert_int_equal(sbik_chain_jacobian(&chain, 8, J), SBIK_OK);
    snprintf(cmd, sizeof cmd, "%s/sbik-kin robots/panda.chain 0.1 -0.5 0.2 -2.1 0.3 1.7 0.4",
             build);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    char *s = out;
    assert_true(strncmp(s, "pose ", 5) == 0);
    s += 5;
    for (int i = 0; i < 12; i++) {
        double v = strtod(s, &s);
        double want = (double)(i % 4 == 3 ? p[i / 4] : R[(i / 4) * 3 + i % 4]);
        assert_near(v, want, 0);
    }
    for (int r = 0; r < 6; r++) {
        s = strchr(s, 'j');
        assert_non_null(s);
        s++;
        for (int j = 0; j < 7; j++) assert_near(strtod(s, &s), J[r * 7 + j], 0);
    }
    /* standard input: one block per line */
    snprintf(cmd, sizeof cmd,
             "printf '0 0 0 -1 0 1 0\\n0.1 -0.5 0.2 -2.1 0.3 1.7 0.4\\n' | %s/sbik-kin "
             "robots/panda.chain - | grep -c '^pose'",
             build);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    assert_int_equal(atoi(out), 2);
    /* wrong counts, bad values and bad files: exit 2, FILE:LINE: on stderr */
    snprintf(cmd, sizeof cmd, "%s/sbik-kin robots/panda.chain 0 0 0 2>/dev/null", build);
    assert_int_equal(run(cmd, out, sizeof out), 2);
    snprintf(cmd, sizeof cmd, "%s/sbik-kin robots/panda.chain 0 0 0 nan 0 0 0 2>/dev/null", build);
    assert_int_equal(run(cmd, out, sizeof out), 2);
    snprintf(cmd, sizeof cmd, "echo '0 0' | %s/sbik-kin robots/panda.chain - 2>&1 >/dev/null",
             build);
    assert_int_equal(run(cmd, out, sizeof out), 2);
    assert_non_null(strstr(out, "-:1: "));
    snprintf(cmd, sizeof cmd,
             "printf 'joint revolute dh 0 0 0 0\\njoint revolute dh 0 0 x 0\\n' > %s/bad.chain && "
             "%s/sbik-kin %s/bad.chain 0 0 2>&1 >/dev/null",
             build, build, build);
    assert_int_equal(run(cmd, out, sizeof out), 2);
    assert_non_null(strstr(out, "bad.chain:2: "));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_form_is_read_into_its_fields),
        cmocka_unit_test(test_malformed_text_is_refused_at_its_line),
        cmocka_unit_test(test_nul_bytes_long_lines_and_too_many_joints_are_refused),
        cmocka_unit_test(test_random_texts_parse_or_fail_cleanly),
        cmocka_unit_test(test_sbik_kin_prints_the_library_pose_and_jacobian),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
