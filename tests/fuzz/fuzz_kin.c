/*
 * fuzz_kin.c - the chain description parser (tools/kin/desc.c, issue 9)
 * with the chain kinematics behind it. Promises checked: kin_parse never
 * reads past its len bytes (ASan), returns 0 or a line number with a
 * NUL-terminated message naming the file; what parses either initialises
 * a chain or is refused with an error status; an initialised chain's
 * frames and Jacobian are finite at q = 0 and at a q the bytes spell, or
 * the update is refused.
 */
#include "fuzz_check.h"
#include "sbik/sbik_chain.h"
#include "desc.h"

static kin_description desc;
static sbik_chain chain;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* a copy of exactly size bytes: ASan sees any read past it */
    char *text = malloc(size ? size : 1);
    FUZZ_CHECK(text != NULL);
    if (size) memcpy(text, data, size);
    char message[KIN_MAX_MESSAGE];
    memset(message, 'x', sizeof message);
    int line = kin_parse(text, size, "f.chain", &desc, message);
    free(text);
    FUZZ_CHECK(line >= 0);
    if (line > 0) {
        FUZZ_CHECK(memchr(message, '\0', sizeof message) != NULL);
        FUZZ_CHECK(strncmp(message, "f.chain:", 8) == 0);
        return 0;
    }
    FUZZ_CHECK(desc.desc.n >= 1 && desc.desc.n <= SBIK_MAX_JOINTS);
    sbik_status st = sbik_chain_init(&chain, &desc.desc);
    if (st != SBIK_OK) {
        FUZZ_CHECK(SBIK_FAILED(st));
        return 0;
    }
    int n = desc.desc.n;
    sbik_real q[SBIK_MAX_JOINTS] = {0};
    /* the last bytes spell a configuration too (moderate and extreme values) */
    fuzz_input in = {data, size, size > 3 * (size_t)n ? size - 3 * (size_t)n : 0};
    for (int pass = 0; pass < 2; pass++) {
        st = sbik_chain_update(&chain, q);
        if (st == SBIK_OK) {
            sbik_real J[6 * SBIK_MAX_JOINTS], R[9], p[3];
            FUZZ_CHECK(sbik_chain_jacobian(&chain, n + 1, J) == SBIK_OK);
            FUZZ_CHECK(sbik_chain_frame(&chain, n + 1, R, p) == SBIK_OK);
            FUZZ_CHECK(test_all_finite(6 * n, J) && test_all_finite(9, R) && test_all_finite(3, p));
        } else {
            FUZZ_CHECK(SBIK_FAILED(st));
        }
        for (int i = 0; i < n; i++) q[i] = fuzz_real(&in);
    }
    return 0;
}
