#include "fw_cmac.h"

#include <stdbool.h>

/* The doubling of SP 800-38B: a left shift by one bit of the 128-bit block, reduced by R128 = 0x87. */
static void dbl(const uint8_t in[FW_AES_BLOCK], uint8_t out[FW_AES_BLOCK])
{
    const uint32_t carry = (uint32_t)in[0] >> 7;
    for (uint32_t i = 0u; i + 1u < FW_AES_BLOCK; i++) {
        out[i] = (uint8_t)(((uint32_t)in[i] << 1 | (uint32_t)in[i + 1u] >> 7) & 0xffu);
    }
    out[FW_AES_BLOCK - 1u] = (uint8_t)((((uint32_t)in[FW_AES_BLOCK - 1u] << 1) ^ (0x87u & (0u - carry))) & 0xffu);
}

void fw_cmac_init(fw_cmac_t *self, const uint8_t key[FW_AES_KEY])
{
    fw_aes_init(&self->aes, key);
    uint8_t l[FW_AES_BLOCK] = {0};
    fw_aes_encrypt(&self->aes, l, l);
    dbl(l, self->k1);
    dbl(self->k1, self->k2);
}

int fw_cmac(const fw_cmac_t *self, const uint8_t *msg, size_t len, uint8_t tag[FW_AES_BLOCK])
{
    if (len > FW_CMAC_MAX_LEN) {
        return -1;
    }
    /* blocks before the last go through plain CBC; the last is complete (K1) or padded (K2) */
    const size_t blocks = (len == 0u) ? 1u : (len + FW_AES_BLOCK - 1u) / FW_AES_BLOCK;
    const size_t last_len = len - (blocks - 1u) * FW_AES_BLOCK;
    const uint8_t *subkey = (last_len == FW_AES_BLOCK) ? self->k1 : self->k2;
    uint8_t x[FW_AES_BLOCK] = {0};
    for (size_t b = 0u; b < blocks; b++) {
        const bool last = (b + 1u == blocks);
        for (size_t i = 0u; i < FW_AES_BLOCK; i++) {
            uint8_t byte;
            if (!last || i < last_len) {
                byte = msg[b * FW_AES_BLOCK + i];
            } else {
                byte = (i == last_len) ? 0x80u : 0x00u;
            }
            x[i] = (uint8_t)(x[i] ^ byte ^ (last ? subkey[i] : 0u));
        }
        fw_aes_encrypt(&self->aes, x, x);
    }
    for (size_t i = 0u; i < FW_AES_BLOCK; i++) {
        tag[i] = x[i];
    }
    return 0;
}
