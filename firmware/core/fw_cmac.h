/*
 * fw_cmac - AES-CMAC (NIST SP 800-38B, RFC 4493) over short messages.
 *
 * The subkeys K1, K2 are derived once (fw_cmac_init); a tag then costs
 * ceil(len / 16) block encryptions (one for every message under 16 bytes,
 * as SecOC's authenticated data is here: fw_auth).  Messages are bounded by
 * FW_CMAC_MAX_LEN, so every call's work is bounded.  The tag is the full 16
 * bytes; a truncated MAC is its first bytes (SP 800-38B's MSB_Tlen).
 */
#ifndef FW_CMAC_H
#define FW_CMAC_H

#include <stddef.h>
#include <stdint.h>

#include "fw_aes.h"

#define FW_CMAC_MAX_LEN 64u

typedef struct {
    fw_aes_t aes;
    uint8_t k1[FW_AES_BLOCK], k2[FW_AES_BLOCK];
} fw_cmac_t;

void fw_cmac_init(fw_cmac_t *self, const uint8_t key[FW_AES_KEY]);

/* tag = CMAC(key, msg[0..len)); -1 (and no tag) when len > FW_CMAC_MAX_LEN, else 0. */
int fw_cmac(const fw_cmac_t *self, const uint8_t *msg, size_t len, uint8_t tag[FW_AES_BLOCK]);

#endif
