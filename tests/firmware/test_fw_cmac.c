/*
 * AES-CMAC (firmware/core/fw_cmac) against RFC 4493's four examples and
 * subkeys, and against OpenSSL's CMAC over random keys and messages of every
 * length up to the bound.
 */
#include "sf_test.h"

#include <stdlib.h>
#include <string.h>

#include "fw_cmac.h"
#include "sf_openssl_cmac.h"

static const char *const RFC_MESSAGE = "6bc1bee22e409f96e93d7e117393172aae2d8a571e03ac9c9eb76fac45af8e51"
                                       "30c81c46a35ce411e5fbc1191a0a52eff69f2445df4f9b17ad2b417be66c3710";

static void test_rfc4493_examples(void **state)
{
    (void)state;
    uint8_t key[16], msg[64], want[16], tag[16];
    sf_test_hex("2b7e151628aed2a6abf7158809cf4f3c", key, 16);
    sf_test_hex(RFC_MESSAGE, msg, 64);
    fw_cmac_t cmac;
    fw_cmac_init(&cmac, key);
    sf_test_hex("fbeed618357133667c85e08f7236a8de", want, 16);
    assert_memory_equal(cmac.k1, want, 16);
    sf_test_hex("f7ddac306ae266ccf90bc11ee46d513b", want, 16);
    assert_memory_equal(cmac.k2, want, 16);
    static const struct {
        size_t len;
        const char *tag;
    } examples[] = {
        {0, "bb1d6929e95937287fa37d129b756746"},
        {16, "070a16b46b4d4144f79bdd9dd04a287c"},
        {40, "dfa66747de9ae63030ca32611497c827"},
        {64, "51f0bebf7e3b9d92fc49741779363cfe"},
    };
    for (size_t e = 0; e < sizeof examples / sizeof examples[0]; e++) {
        sf_test_hex(examples[e].tag, want, 16);
        assert_int_equal(fw_cmac(&cmac, msg, examples[e].len, tag), 0);
        assert_memory_equal(tag, want, 16);
    }
    assert_int_equal(fw_cmac(&cmac, NULL, 0, tag), 0); /* the empty message reads nothing */
    sf_test_hex("bb1d6929e95937287fa37d129b756746", want, 16);
    assert_memory_equal(tag, want, 16);
}

static void test_random_messages_match_openssl(void **state)
{
    (void)state;
    srand(38);
    for (int n = 0; n < 1300; n++) {
        uint8_t key[16], msg[FW_CMAC_MAX_LEN], ours[16], ref[16];
        const size_t len = (size_t)n % (FW_CMAC_MAX_LEN + 1u); /* every length 0..64, 20 times */
        for (int i = 0; i < 16; i++) {
            key[i] = (uint8_t)rand();
        }
        for (size_t i = 0; i < len; i++) {
            msg[i] = (uint8_t)rand();
        }
        fw_cmac_t cmac;
        fw_cmac_init(&cmac, key);
        assert_int_equal(fw_cmac(&cmac, msg, len, ours), 0);
        assert_int_equal(sf_openssl_cmac(key, msg, len, ref), 0);
        assert_memory_equal(ours, ref, 16);
    }
}

static void test_longer_messages_are_refused(void **state)
{
    (void)state;
    uint8_t key[16] = {0}, msg[FW_CMAC_MAX_LEN + 1u] = {0}, tag[16];
    memset(tag, 0x5a, sizeof tag);
    fw_cmac_t cmac;
    fw_cmac_init(&cmac, key);
    assert_int_equal(fw_cmac(&cmac, msg, sizeof msg, tag), -1);
    for (size_t i = 0; i < 16; i++) {
        assert_int_equal(tag[i], 0x5a); /* no tag written */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rfc4493_examples),
        cmocka_unit_test(test_random_messages_match_openssl),
        cmocka_unit_test(test_longer_messages_are_refused),
    };
    return cmocka_run_group_tests_name("fw_cmac", tests, NULL, NULL);
}
