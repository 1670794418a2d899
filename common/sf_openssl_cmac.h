/*
 * sf_openssl_cmac.h - OpenSSL's AES-128-CMAC, for the host side only (link
 * -lcrypto): the operator's signer (hil/op_auth.c) and the suites' reference,
 * against which the firmware's own (firmware/core/fw_cmac) is checked: an
 * implementation independent of the one the firmware flies.
 */
#ifndef SF_OPENSSL_CMAC_H
#define SF_OPENSSL_CMAC_H

#include <stddef.h>
#include <stdint.h>

#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include "sf_secoc.h"

/* tag = AES-128-CMAC(key, msg[0..len)); 0, or -1 when OpenSSL fails. */
static inline int sf_openssl_cmac(const uint8_t key[16], const uint8_t *msg, size_t len, uint8_t tag[16])
{
    EVP_MAC *mac = EVP_MAC_fetch(NULL, "CMAC", NULL);
    EVP_MAC_CTX *ctx = (mac != NULL) ? EVP_MAC_CTX_new(mac) : NULL;
    char cipher[] = "AES-128-CBC";
    const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_CIPHER, cipher, 0),
                                 OSSL_PARAM_construct_end()};
    size_t out = 0;
    const int ok = ctx != NULL && EVP_MAC_init(ctx, key, 16, params) == 1 && EVP_MAC_update(ctx, msg, len) == 1 &&
                   EVP_MAC_final(ctx, tag, &out, 16) == 1 && out == 16;
    EVP_MAC_CTX_free(ctx);
    EVP_MAC_free(mac);
    return ok ? 0 : -1;
}

/* The truncated MAC of the SecOC data of a command (CAN ID, its eight bytes) at `freshness`; 0, or -1. */
static inline int sf_openssl_command_mac(const uint8_t key[16], uint32_t id, const uint8_t data[8],
                                         uint32_t freshness, uint32_t *mac)
{
    uint8_t msg[SF_SECOC_DATA_LEN], tag[16];
    sf_secoc_data(id, data, freshness, msg);
    if (sf_openssl_cmac(key, msg, sizeof msg, tag) != 0) {
        return -1;
    }
    *mac = sf_secoc_mac(tag);
    return 0;
}

#endif
