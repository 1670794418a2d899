#include "sf_crc8.h"

#include <stdbool.h>

#define SF_CRC8_POLY 0x1Du
#define SF_CRC8_XOROUT 0xFFu

uint8_t sf_crc8_update(uint8_t crc, const uint8_t *data, size_t len)
{
    for (size_t i = 0; i < len; i++) {
        crc = (uint8_t)(crc ^ data[i]);
        for (unsigned bit = 0; bit < 8u; bit++) {
            const bool msb = (crc & 0x80u) != 0u;
            crc = (uint8_t)(crc << 1);
            if (msb) {
                crc = (uint8_t)(crc ^ SF_CRC8_POLY);
            }
        }
    }
    return crc;
}

uint8_t sf_crc8_final(uint8_t crc)
{
    return (uint8_t)(crc ^ SF_CRC8_XOROUT);
}

uint8_t sf_crc8(const uint8_t *data, size_t len)
{
    return sf_crc8_final(sf_crc8_update(SF_CRC8_INIT, data, len));
}
