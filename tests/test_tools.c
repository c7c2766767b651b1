/*
 * test_tools.c - the command lines of the host tools (issue 10): --help
 * exits 0 and names every option and scenario (every tool of tools/, and
 * every "--option" its own sources spell); an unknown option or
 * scenario exits 2 with a message naming it; sbik-rt exits 3 when its
 * watchdog stopped the loop and its replay line says so; sbik-gym runs
 * the clutter scenario under the method stage's options. Runs the built
 * binaries of $SBIK_BUILD (make check sets it; skipped without it).
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "support/sbik_test.h"

static char out[65536];

/* Runs `tool args` (stdout and stderr together) into out; its exit status. */
static int run_tool(const char *tool, const char *args)
{
    const char *build = getenv("SBIK_BUILD");
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "'%s/%s' %s 2>&1", build, tool, args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t len = fread(out, 1, sizeof out - 1, p);
    out[len] = '\0';
    int st = pclose(p);
    assert_true(WIFEXITED(st));
    return WEXITSTATUS(st);
}

static void need_build(void)
{
    if (getenv("SBIK_BUILD") == NULL) skip();
}

static void expect_words(const char *tool, const char *const *words)
{
    for (; *words; words++) {
        if (!strstr(out, *words)) fail_msg("%s --help lacks '%s':\n%s", tool, *words, out);
    }
}

static void test_every_tool_help_exits_0_listing_its_options(void **state)
{
    (void)state;
    need_build();
    static const char *const gym[] = {"--mode",    "--scenario", "--csv", "--no-csv",
                                      "--summary", "--svg",      "paper", "safe",
                                      "hyst",      "block",      NULL};
    static const char *const rt[] = {"--policy",  "skip",    "catch-up", "--mode",
                                     "paper",     "safe",    "hyst",     "--watchdog",
                                     "--load-us", "--no-rt", NULL};
    static const char *const bench[] = {"--only",   "--budget-ms", "--once", "gym-worst",
                                        "gym-run",  "arm7",        "wide",   "pinv-2x4",
                                        "pinv-6x7", "pinv-6x30",   NULL};
    static const char *const solve[] = {"--explain", "dof", "param", "step", "eq", "set", NULL};
    static const char *const sizes[] = {"usage: sbik-sizes", NULL};
    static const char *const kin[] = {"usage: sbik-kin", "--emit-c", "FILE -", NULL};
    static const char *const urdf[] = {"usage: sbik-urdf", "--base", "--tip", "--exact", NULL};
    static const char *const cycles[] = {"--marker", "--wait-states", "--image", "--tolerance",
                                         NULL};
    const struct {
        const char *tool;
        const char *const *words;
    } tools[] = {{"sbik-gym", gym},     {"sbik-rt", rt},        {"sbik-bench", bench},
                 {"sbik-solve", solve}, {"sbik-sizes", sizes},  {"sbik-kin", kin},
                 {"sbik-urdf", urdf},   {"sbik-cycles", cycles}};
    for (size_t i = 0; i < sizeof tools / sizeof tools[0]; i++) {
        assert_int_equal(run_tool(tools[i].tool, "--help"), 0);
        expect_words(tools[i].tool, tools[i].words);
    }
}

/* The "--word" string literals of one source file into words (count
 * updated, duplicates kept out). */
static void options_of(const char *path, char words[][32], int *count, int cap)
{
    static char text[1 << 17];
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t len = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[len] = '\0';
    for (const char *s = strstr(text, "\"--"); s; s = strstr(s + 1, "\"--")) {
        size_t n = 1;
        while (s[n] == '-' || (s[n] >= 'a' && s[n] <= 'z') || (s[n] >= '0' && s[n] <= '9')) n++;
        if (n < 4 || n - 1 >= 32) continue; /* "--" alone, or not a word */
        char word[32];
        memcpy(word, s + 1, n - 1);
        word[n - 1] = '\0';
        int seen = 0;
        for (int i = 0; i < *count; i++) seen |= strcmp(words[i], word) == 0;
        if (!seen && *count < cap) strcpy(words[(*count)++], word);
    }
}

/* Every tool of tools/ (a folder with main.c, or main.cpp where that tool
 * was built): --help exits 0 and lists every option its sources parse. */
static void test_every_tool_help_lists_every_option_of_its_sources(void **state)
{
    (void)state;
    need_build();
    DIR *tools = opendir("tools");
    assert_non_null(tools);
    int checked = 0, failed = 0;
    for (struct dirent *e; (e = readdir(tools)) != NULL;) {
        char path[512], tool[300], words[64][32];
        int count = 0;
        if (e->d_name[0] == '.') continue;
        snprintf(path, sizeof path, "tools/%s/main.c", e->d_name);
        FILE *c = fopen(path, "rb");
        snprintf(tool, sizeof tool, "sbik-%s", e->d_name);
        if (!c) {
            /* a C++ tool (sbik-eigen) only where it was built */
            char bin[600];
            snprintf(path, sizeof path, "tools/%s/main.cpp", e->d_name);
            snprintf(bin, sizeof bin, "%s/%s", getenv("SBIK_BUILD"), tool);
            FILE *cpp = fopen(path, "rb"), *built = fopen(bin, "rb");
            if (cpp) fclose(cpp);
            if (built) fclose(built);
            if (!cpp || !built) continue;
        } else {
            fclose(c);
        }
        snprintf(path, sizeof path, "tools/%s", e->d_name);
        DIR *src = opendir(path);
        assert_non_null(src);
        for (struct dirent *f; (f = readdir(src)) != NULL;) {
            size_t n = strlen(f->d_name);
            int source = (n > 2 && strcmp(f->d_name + n - 2, ".c") == 0) ||
                         (n > 4 && strcmp(f->d_name + n - 4, ".cpp") == 0);
            if (!source) continue;
            char file[600];
            snprintf(file, sizeof file, "tools/%s/%s", e->d_name, f->d_name);
            options_of(file, words, &count, 64);
        }
        closedir(src);
        int rc = run_tool(tool, "--help");
        if (rc != 0) {
            print_error("%s --help exits %d:\n%s", tool, rc, out);
            failed++;
        }
        for (int i = 0; i < count; i++) {
            if (!strstr(out, words[i])) {
                print_error("%s --help lacks %s:\n%s", tool, words[i], out);
                failed++;
            }
        }
        checked++;
    }
    closedir(tools);
    assert_int_equal(failed, 0);
    print_message("--help of %d tools lists every option of their sources\n", checked);
    assert_true(checked >= 8); /* bench cycles gym kin rt sizes solve urdf */
}

static void test_unknown_options_and_scenarios_exit_2_naming_them(void **state)
{
    (void)state;
    need_build();
    const struct {
        const char *tool, *args, *named;
    } cases[] = {
        {"sbik-gym", "--frobnicate 1", "--frobnicate"},
        {"sbik-gym", "--scenario moon --no-csv", "moon"},
        {"sbik-gym", "--mode turbo --no-csv", "turbo"},
        {"sbik-rt", "--frobnicate", "--frobnicate"},
        {"sbik-rt", "--mode turbo", "turbo"},
        {"sbik-rt", "--policy sometimes", "sometimes"},
        {"sbik-rt", "--watchdog many", "many"},
        {"sbik-rt", "--watchdog", "--watchdog"},
        {"sbik-bench", "--frobnicate", "--frobnicate"},
        {"sbik-bench", "--only gym-worst,moon", "moon"},
        {"sbik-bench", "--once moon", "moon"},
        {"sbik-solve", "--frobnicate x", "--frobnicate"},
        {"sbik-sizes", "--frobnicate", "--frobnicate"},
        {"sbik-kin", "--frobnicate", "--frobnicate"},
        {"sbik-kin", "--emit-c arm", "--emit-c"},
        {"sbik-urdf", "robots/ur5e.urdf --base a --tip b --frobnicate", "--frobnicate"},
        {"sbik-urdf", "robots/ur5e.urdf --tip b", "--base"},
        {"sbik-cycles", "--frobnicate", "--frobnicate"},
        {"sbik-cycles", "--marker 0x100 --wait-states 0,99", "0,99"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run_tool(cases[i].tool, cases[i].args);
        if (rc != 2 || !strstr(out, cases[i].named)) {
            fail_msg("%s %s: exit %d, output:\n%s", cases[i].tool, cases[i].args, rc, out);
        }
    }
}

/* The clutter scenario takes --composition, --select and --search N like
 * the other scenarios (docs/method.md's clutter section): the summary names
 * the method, and a search the rows it decided; its modes stay safe and
 * smooth. (Two whole runs of 6,001 periods: about 0.5 s natively.) */
static void test_gym_clutter_runs_under_the_method_stage(void **state)
{
    (void)state;
    need_build();
    int rc = run_tool("sbik-gym", "--scenario clutter --mode safe --composition lexicographic "
                                  "--select errors --search 8 --summary - --no-csv");
    if (rc != 0) fail_msg("exit %d:\n%s", rc, out);
    assert_non_null(strstr(out, "composition lexicographic, select errors, search 8"));
    assert_non_null(strstr(out, "bounded search"));
    rc = run_tool("sbik-gym", "--scenario clutter --mode safe --composition lexicographic "
                              "--select errors --search 0 --summary - --no-csv");
    if (rc != 0) fail_msg("exit %d:\n%s", rc, out);
    assert_non_null(strstr(out, "composition lexicographic, select errors, search 0"));
    assert_null(strstr(out, "bounded search"));
    rc = run_tool("sbik-gym", "--scenario clutter --mode paper --composition lexicographic "
                              "--no-csv");
    if (rc != 2 || !strstr(out, "smooth")) fail_msg("--mode paper: exit %d:\n%s", rc, out);
}

/* Every cycle busy for 2 ms against a 1 ms period: two overruns in a row
 * trip a watchdog of 2 at the second cycle. */
static void test_rt_watchdog_stop_exits_3_and_replay_says_why(void **state)
{
    (void)state;
    need_build();
    int rc = run_tool("sbik-rt", "0.05 --watchdog 2 --load-us 2000 --no-rt");
    if (rc != 3) fail_msg("exit %d:\n%s", rc, out);
    assert_non_null(strstr(out, "watchdog TRIPPED"));
    assert_non_null(strstr(out, "offline replay: not comparable (the watchdog stopped the loop "
                                "after 2 of 50 cycles"));
    /* Without the load the run ends normally (a shared machine may still
     * drop a release, which the replay line must then name). */
    rc = run_tool("sbik-rt", "0.02 --no-rt");
    if (rc != 0) fail_msg("a quiet run exits %d:\n%s", rc, out);
    assert_true(strstr(out, "offline replay of 20 steps: bit-identical") ||
                strstr(out, "releases dropped by the skip policy"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_tool_help_exits_0_listing_its_options),
        cmocka_unit_test(test_every_tool_help_lists_every_option_of_its_sources),
        cmocka_unit_test(test_unknown_options_and_scenarios_exit_2_naming_them),
        cmocka_unit_test(test_rt_watchdog_stop_exits_3_and_replay_says_why),
        cmocka_unit_test(test_gym_clutter_runs_under_the_method_stage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
