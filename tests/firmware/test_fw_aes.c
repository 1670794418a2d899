/*
 * AES-128 (firmware/core/fw_aes) against FIPS-197's worked example and
 * against OpenSSL's AES-128-ECB on random keys and blocks.
 */
#include "sf_test.h"

#include <stdlib.h>
#include <string.h>

#include <openssl/evp.h>

#include "fw_aes.h"

static void openssl_aes(const uint8_t key[16], const uint8_t in[16], uint8_t out[16])
{
    EVP_CIPHER_CTX *ctx = EVP_CIPHER_CTX_new();
    assert_non_null(ctx);
    int len = 0;
    assert_int_equal(EVP_EncryptInit_ex(ctx, EVP_aes_128_ecb(), NULL, key, NULL), 1);
    assert_int_equal(EVP_CIPHER_CTX_set_padding(ctx, 0), 1);
    assert_int_equal(EVP_EncryptUpdate(ctx, out, &len, in, 16), 1);
    assert_int_equal(len, 16);
    EVP_CIPHER_CTX_free(ctx);
}

static void test_fips197_appendix_c1(void **state)
{
    (void)state;
    uint8_t key[16], in[16], want[16], out[16];
    sf_test_hex("000102030405060708090a0b0c0d0e0f", key, 16);
    sf_test_hex("00112233445566778899aabbccddeeff", in, 16);
    sf_test_hex("69c4e0d86a7b0430d8cdb78070b4c55a", want, 16);
    fw_aes_t aes;
    fw_aes_init(&aes, key);
    fw_aes_encrypt(&aes, in, out);
    assert_memory_equal(out, want, 16);
    /* the last round key of FIPS-197 appendix A.1's expansion (key 2b7e1516...) */
    sf_test_hex("2b7e151628aed2a6abf7158809cf4f3c", key, 16);
    sf_test_hex("d014f9a8c9ee2589e13f0cc8b6630ca6", want, 16);
    fw_aes_init(&aes, key);
    assert_memory_equal(&aes.round_key[160], want, 16);
    fw_aes_encrypt(&aes, in, in); /* in place */
    openssl_aes(key, (const uint8_t *)"\x00\x11\x22\x33\x44\x55\x66\x77\x88\x99\xaa\xbb\xcc\xdd\xee\xff", out);
    assert_memory_equal(in, out, 16);
}

static void test_random_blocks_match_openssl(void **state)
{
    (void)state;
    srand(4493);
    for (int n = 0; n < 2000; n++) {
        uint8_t key[16], in[16], ours[16], ref[16];
        for (int i = 0; i < 16; i++) {
            key[i] = (uint8_t)rand();
            in[i] = (uint8_t)rand();
        }
        fw_aes_t aes;
        fw_aes_init(&aes, key);
        fw_aes_encrypt(&aes, in, ours);
        openssl_aes(key, in, ref);
        assert_memory_equal(ours, ref, 16);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fips197_appendix_c1),
        cmocka_unit_test(test_random_blocks_match_openssl),
    };
    return cmocka_run_group_tests_name("fw_aes", tests, NULL, NULL);
}
