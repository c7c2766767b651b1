/*
 * abi.c - the configuration guard (include/sbik/sbik_abi.h): the archive's
 * own configuration and the one comparison every guarded call makes.
 */
#include "sbik/sbik_abi.h"

/* The archive's configuration, fixed when this file was compiled. */
static const sbik_abi library_abi = {(uint32_t)SBIK_VERSION_NUMBER,
                                     (uint32_t)SBIK_SCALAR,
                                     (uint32_t)sizeof(sbik_real),
                                     (uint32_t)sizeof(void *),
                                     (uint32_t)SBIK_MAX_JOINTS,
                                     (uint32_t)SBIK_MAX_TASKS,
                                     (uint32_t)SBIK_MAX_TASK_ROWS,
                                     (uint32_t)SBIK_MAX_ENUMERATED,
                                     (uint32_t)SBIK_MAX_STACK_ROWS,
                                     (uint32_t)SBIK_SVD_MAX_SWEEPS,
                                     0u};

sbik_abi sbik_abi_library(void)
{
    return library_abi;
}

/* One field of sbik_abi: the name a user would change, and where it is. */
typedef struct {
    const char *name;
    size_t offset;
} abi_field;

static const abi_field abi_fields[] = {
    {"version", offsetof(sbik_abi, version)},
    {"scalar type (SBIK_USE_FLOAT)", offsetof(sbik_abi, scalar)},
    {"sizeof(sbik_real)", offsetof(sbik_abi, scalar_size)},
    {"pointer size", offsetof(sbik_abi, pointer_size)},
    {"SBIK_MAX_JOINTS", offsetof(sbik_abi, max_joints)},
    {"SBIK_MAX_TASKS", offsetof(sbik_abi, max_tasks)},
    {"SBIK_MAX_TASK_ROWS", offsetof(sbik_abi, max_task_rows)},
    {"SBIK_MAX_ENUMERATED", offsetof(sbik_abi, max_enumerated)},
    {"SBIK_MAX_STACK_ROWS", offsetof(sbik_abi, max_stack_rows)},
    {"SBIK_SVD_MAX_SWEEPS", offsetof(sbik_abi, svd_max_sweeps)},
};
#define ABI_NFIELDS (sizeof abi_fields / sizeof abi_fields[0])

static uint32_t field_value(const sbik_abi *abi, size_t i)
{
    return *(const uint32_t *)(const void *)((const unsigned char *)abi + abi_fields[i].offset);
}

/* Index of the first differing field, ABI_NFIELDS for the object size,
 * ABI_NFIELDS + 1 when everything agrees. */
static size_t first_difference(const sbik_abi *caller, const sbik_abi *library,
                               size_t library_object_size)
{
    for (size_t i = 0; i < ABI_NFIELDS; i++) {
        if (field_value(caller, i) != field_value(library, i)) return i;
    }
    if (library_object_size != 0 && (size_t)caller->object_size != library_object_size) {
        return ABI_NFIELDS;
    }
    return ABI_NFIELDS + 1;
}

/* Called on every guarded call, a step included: one pass of word
 * comparisons against the constant configuration, no table walk. */
sbik_status sbik_abi_check(const sbik_abi *caller, size_t library_object_size)
{
    if (!caller) return SBIK_ERR_NULL;
    const sbik_abi *lib = &library_abi;
    uint32_t differ =
        (caller->version ^ lib->version) | (caller->scalar ^ lib->scalar) |
        (caller->scalar_size ^ lib->scalar_size) | (caller->pointer_size ^ lib->pointer_size) |
        (caller->max_joints ^ lib->max_joints) | (caller->max_tasks ^ lib->max_tasks) |
        (caller->max_task_rows ^ lib->max_task_rows) |
        (caller->max_enumerated ^ lib->max_enumerated) |
        (caller->max_stack_rows ^ lib->max_stack_rows) |
        (caller->svd_max_sweeps ^ lib->svd_max_sweeps);
    int size_differs =
        library_object_size != 0 && (size_t)caller->object_size != library_object_size;
    return differ == 0 && !size_differs ? SBIK_OK : SBIK_ERR_CONFIG;
}

const char *sbik_abi_mismatch(const sbik_abi *caller, size_t library_object_size)
{
    if (!caller) return "no configuration given";
    sbik_abi library = sbik_abi_library();
    size_t i = first_difference(caller, &library, library_object_size);
    if (i < ABI_NFIELDS) return abi_fields[i].name;
    return i == ABI_NFIELDS ? "object size" : NULL;
}

/* Append text to buf[*at..len-1], keeping room for the terminator. */
static void put_text(char *buf, size_t len, size_t *at, const char *text)
{
    while (*text && *at + 1 < len) buf[(*at)++] = *text++;
}

static void put_uint(char *buf, size_t len, size_t *at, unsigned long value)
{
    char digits[24];
    int nd = 0;
    do {
        digits[nd++] = (char)('0' + (int)(value % 10u));
        value /= 10u;
    } while (value > 0 && nd < (int)sizeof digits);
    while (nd > 0 && *at + 1 < len) buf[(*at)++] = digits[--nd];
}

/* A field's value as the user knows it: the scalar type by name. */
static void put_value(char *buf, size_t len, size_t *at, size_t field, unsigned long value)
{
    if (field < ABI_NFIELDS && abi_fields[field].offset == offsetof(sbik_abi, scalar) &&
        (value == SBIK_SCALAR_FLOAT || value == SBIK_SCALAR_DOUBLE)) {
        put_text(buf, len, at, value == SBIK_SCALAR_FLOAT ? "float" : "double");
        return;
    }
    put_uint(buf, len, at, value);
}

char *sbik_abi_explain(const sbik_abi *caller, size_t library_object_size, char *buf, size_t len)
{
    if (!buf || len == 0) return buf;
    size_t at = 0;
    sbik_abi library = sbik_abi_library();
    size_t i = caller ? first_difference(caller, &library, library_object_size) : 0;
    if (!caller) {
        put_text(buf, len, &at, "no configuration given");
    } else if (i > ABI_NFIELDS) {
        put_text(buf, len, &at, "configuration matches");
    } else {
        unsigned long mine = i < ABI_NFIELDS ? field_value(caller, i) : caller->object_size;
        unsigned long theirs =
            i < ABI_NFIELDS ? field_value(&library, i) : (unsigned long)library_object_size;
        put_text(buf, len, &at, i < ABI_NFIELDS ? abi_fields[i].name : "object size");
        put_text(buf, len, &at, ": application ");
        put_value(buf, len, &at, i, mine);
        put_text(buf, len, &at, ", library ");
        put_value(buf, len, &at, i, theirs);
    }
    buf[at] = '\0';
    return buf;
}

void sbik_abi_mark_refused(void *object, const sbik_abi *caller)
{
    if (!object || !caller || caller->object_size < sizeof(uint32_t)) return;
    uint32_t refused = SBIK_ABI_STATE_REFUSED;
    unsigned char *dst = (unsigned char *)object;
    const unsigned char *src = (const unsigned char *)&refused;
    for (size_t i = 0; i < sizeof refused; i++) dst[i] = src[i];
}

sbik_status sbik_abi_state_status(uint32_t state)
{
    if (state == SBIK_ABI_STATE_READY) return SBIK_OK;
    if (state == SBIK_ABI_STATE_REFUSED) return SBIK_ERR_CONFIG;
    return SBIK_ERR_STATE;
}
