/*
 * test_abi.c - the configuration guard of sbik_abi.h: a caller that agrees
 * with the archive passes; one differing field (each of them in turn) is
 * refused and named; the message carries both values; the refusal mark
 * never writes past the caller's object. The consumer built with other
 * limits and the other scalar type is tests/abi/ (make check-abi).
 */
#include <stdio.h>
#include <string.h>
#include "support/sbik_test.h"

static void test_abi_matching_caller_passes(void **state)
{
    (void)state;
    sbik_abi mine = SBIK_ABI_OF(sbik_report);
    assert_int_equal(sbik_abi_check(&mine, sizeof(sbik_report)), SBIK_OK);
    assert_null(sbik_abi_mismatch(&mine, sizeof(sbik_report)));
    char msg[80];
    assert_string_equal(sbik_abi_explain(&mine, sizeof(sbik_report), msg, sizeof msg),
                        "configuration matches");
    assert_int_equal(sbik_abi_check(NULL, 1), SBIK_ERR_NULL);
}

/* Every field, changed alone, is refused under its own name; the library's
 * value in the message is the one sbik_abi_library reports. */
static void test_abi_each_field_is_refused_and_named(void **state)
{
    (void)state;
    const struct {
        size_t offset;
        const char *name;
    } fields[] = {
        {offsetof(sbik_abi, version), "version"},
        {offsetof(sbik_abi, scalar), "scalar type (SBIK_USE_FLOAT)"},
        {offsetof(sbik_abi, scalar_size), "sizeof(sbik_real)"},
        {offsetof(sbik_abi, pointer_size), "pointer size"},
        {offsetof(sbik_abi, max_joints), "SBIK_MAX_JOINTS"},
        {offsetof(sbik_abi, max_tasks), "SBIK_MAX_TASKS"},
        {offsetof(sbik_abi, max_task_rows), "SBIK_MAX_TASK_ROWS"},
        {offsetof(sbik_abi, max_enumerated), "SBIK_MAX_ENUMERATED"},
        {offsetof(sbik_abi, max_stack_rows), "SBIK_MAX_STACK_ROWS"},
        {offsetof(sbik_abi, svd_max_sweeps), "SBIK_SVD_MAX_SWEEPS"},
        {offsetof(sbik_abi, object_size), "object size"},
    };
    assert_int_equal(sizeof fields / sizeof fields[0], sizeof(sbik_abi) / sizeof(uint32_t));
    for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++) {
        sbik_abi abi = SBIK_ABI_OF(sbik_svd_work);
        uint32_t *field = (uint32_t *)(void *)((unsigned char *)&abi + fields[f].offset);
        uint32_t was = *field;
        *field = was + 3u;
        assert_int_equal(sbik_abi_check(&abi, sizeof(sbik_svd_work)), SBIK_ERR_CONFIG);
        assert_string_equal(sbik_abi_mismatch(&abi, sizeof(sbik_svd_work)), fields[f].name);
        char msg[120], want[120];
        snprintf(want, sizeof want, "%s: application %lu, library %lu", fields[f].name,
                 (unsigned long)(was + 3u), (unsigned long)was);
        assert_string_equal(sbik_abi_explain(&abi, sizeof(sbik_svd_work), msg, sizeof msg), want);
    }
}

static void test_abi_library_matches_these_headers(void **state)
{
    (void)state;
    sbik_abi lib = sbik_abi_library();
    assert_int_equal(lib.max_joints, SBIK_MAX_JOINTS);
    assert_int_equal(lib.max_tasks, SBIK_MAX_TASKS);
    assert_int_equal(lib.scalar_size, sizeof(sbik_real));
    assert_int_equal(lib.version, SBIK_VERSION_NUMBER);
    assert_int_equal(lib.object_size, 0);
}

static void test_abi_explain_truncates_and_terminates(void **state)
{
    (void)state;
    sbik_abi abi = SBIK_ABI_OF(sbik_report);
    abi.max_joints = 4000000000u;
    unsigned char raw[GUARDED_SIZE(12)];
    char *msg = guard_init(raw, 12);
    sbik_abi_explain(&abi, sizeof(sbik_report), msg, 12);
    guard_check(raw, 12);
    assert_int_equal(strlen(msg), 11);
    assert_memory_equal(msg, "SBIK_MAX_JO", 11);
    assert_null(sbik_abi_explain(&abi, 1, NULL, 5));
}

/* The mark goes into the first word only, and only when the caller's
 * object holds it. */
static void test_abi_refusal_mark_stays_inside_the_object(void **state)
{
    (void)state;
    unsigned char raw[GUARDED_SIZE(8)];
    unsigned char *obj = guard_init(raw, 8);
    sbik_abi abi = sbik_abi_here(8);
    sbik_abi_mark_refused(obj, &abi);
    guard_check(raw, 8);
    uint32_t word;
    memcpy(&word, obj, sizeof word);
    assert_int_equal(word, SBIK_ABI_STATE_REFUSED);
    assert_int_equal(sbik_abi_state_status(word), SBIK_ERR_CONFIG);
    for (size_t i = 4; i < 8; i++) assert_int_equal(obj[i], GUARD_PATTERN);

    unsigned char *tiny = guard_init(raw, 2);
    abi.object_size = 2;
    sbik_abi_mark_refused(tiny, &abi);
    guard_check(raw, 2);
    assert_int_equal(tiny[0], GUARD_PATTERN);
    assert_int_equal(tiny[1], GUARD_PATTERN);

    assert_int_equal(sbik_abi_state_status(SBIK_ABI_STATE_READY), SBIK_OK);
    assert_int_equal(sbik_abi_state_status(0), SBIK_ERR_STATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_abi_matching_caller_passes),
        cmocka_unit_test(test_abi_each_field_is_refused_and_named),
        cmocka_unit_test(test_abi_library_matches_these_headers),
        cmocka_unit_test(test_abi_explain_truncates_and_terminates),
        cmocka_unit_test(test_abi_refusal_mark_stays_inside_the_object),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
