/*
 * sf_crc8 - CRC-8/SAE-J1850 (AUTOSAR E2E profile 1 polynomial).
 *
 * poly 0x1D, init 0xFF, no reflection, xorout 0xFF; check("123456789") = 0x4B.
 * Table-driven: one lookup a byte in a 256-byte table in flash (const, no
 * RAM).  The bitwise form costs ~8 times the instructions, and the
 * firmware's 600-instruction step budget (decode + encode: two CRCs of 9
 * bytes) cannot afford that.  tests/common/test_crc8.c checks the table
 * entry by entry against the bitwise definition.
 */
#ifndef SF_CRC8_H
#define SF_CRC8_H

#include <stddef.h>
#include <stdint.h>

#define SF_CRC8_INIT 0xFFu

/*
 * Continue a CRC over len bytes.  Start with crc = SF_CRC8_INIT, feed the
 * pieces in order, then finish with sf_crc8_final().  ISR-safe, reentrant,
 * one table lookup per byte.
 */
uint8_t sf_crc8_update(uint8_t crc, const uint8_t *data, size_t len);

/* The table: sf_crc8_table[i] is i shifted through the polynomial 8 times. */
extern const uint8_t sf_crc8_table[256];

/* Apply the final XOR. */
uint8_t sf_crc8_final(uint8_t crc);

/* One-shot CRC of a buffer. */
uint8_t sf_crc8(const uint8_t *data, size_t len);

#endif
