/*
 * sf_crc8 - CRC-8/SAE-J1850 (AUTOSAR E2E profile 1 polynomial).
 *
 * poly 0x1D, init 0xFF, no reflection, xorout 0xFF; check("123456789") = 0x4B.
 * Table-free bitwise form: 8 shifts a byte, no RAM, ~60 bytes of code, which
 * suits the firmware better than a 256-byte table for 9-byte messages.
 */
#ifndef SF_CRC8_H
#define SF_CRC8_H

#include <stddef.h>
#include <stdint.h>

#define SF_CRC8_INIT 0xFFu

/*
 * Continue a CRC over len bytes.  Start with crc = SF_CRC8_INIT, feed the
 * pieces in order, then finish with sf_crc8_final().  ISR-safe, reentrant,
 * worst case 8 iterations per byte.
 */
uint8_t sf_crc8_update(uint8_t crc, const uint8_t *data, size_t len);

/* Apply the final XOR. */
uint8_t sf_crc8_final(uint8_t crc);

/* One-shot CRC of a buffer. */
uint8_t sf_crc8(const uint8_t *data, size_t len);

#endif
