/*
 * sf_secoc - the authenticated data of an operator command, as the
 * operator's tool signs it and the firmware checks it (firmware/core/fw_auth.h,
 * hil/sfop.c): AUTOSAR SecOC's data ID, payload and freshness value laid out
 * in one buffer, and the truncated MAC read from a CMAC tag.
 */
#ifndef SF_SECOC_H
#define SF_SECOC_H

#include <stdint.h>

#define SF_SECOC_DATA_LEN 14u  /* CAN ID (2) + the command frame (8) + freshness (4) */
#define SF_SECOC_MAC_BYTES 4u  /* the first four bytes of the tag */
#define SF_SECOC_LOW_BITS 16u  /* of the freshness, on the wire */

/* out = id (big-endian, 2 bytes) | data (8 bytes) | freshness (big-endian, 4 bytes). */
void sf_secoc_data(uint32_t id, const uint8_t data[8], uint32_t freshness, uint8_t out[SF_SECOC_DATA_LEN]);

/* The truncated MAC of a tag, its first four bytes read big-endian. */
uint32_t sf_secoc_mac(const uint8_t tag[16]);

#endif
