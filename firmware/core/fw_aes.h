/*
 * fw_aes - the AES-128 block cipher (FIPS-197), encryption only: all CMAC
 * needs.
 *
 * Allocation-free, no recursion, every loop bounded by the block (16 bytes)
 * or the rounds (10).  The key is expanded once into caller-owned state;
 * encrypting a block then reads that state only.
 *
 * Timing: the rounds have no branch on data; the one data-dependent memory
 * access is SubBytes' lookup in a 256-byte table (no T-tables).  That table
 * is placed in RAM (fw_aes.c says how): the Cortex-M4 has no data cache in
 * front of its SRAM, so a lookup costs the same at every index there, while
 * a table in flash would sit behind the STM32F4's ART cache, whose hits and
 * misses depend on the index.  On a host with a data cache the lookups leak
 * the usual cache timing (Bernstein's attack on table AES); the host build
 * is a test vehicle on a trusted machine, not a place the key must be
 * defended (firmware/README.md, the threat model).
 */
#ifndef FW_AES_H
#define FW_AES_H

#include <stdint.h>

#define FW_AES_BLOCK 16u
#define FW_AES_KEY 16u
#define FW_AES_ROUNDS 10u

typedef struct {
    uint8_t round_key[(FW_AES_ROUNDS + 1u) * FW_AES_BLOCK]; /* the expanded key schedule, 176 bytes */
} fw_aes_t;

/* Expand a 128-bit key. */
void fw_aes_init(fw_aes_t *self, const uint8_t key[FW_AES_KEY]);

/* out = AES-128(key, in); in and out may be the same buffer. */
void fw_aes_encrypt(const fw_aes_t *self, const uint8_t in[FW_AES_BLOCK], uint8_t out[FW_AES_BLOCK]);

#endif
