#include "sf_secoc.h"

void sf_secoc_data(uint32_t id, const uint8_t data[8], uint32_t freshness, uint8_t out[SF_SECOC_DATA_LEN])
{
    out[0] = (uint8_t)((id >> 8) & 0xffu);
    out[1] = (uint8_t)(id & 0xffu);
    for (uint32_t i = 0u; i < 8u; i++) {
        out[2u + i] = data[i];
    }
    for (uint32_t i = 0u; i < 4u; i++) {
        out[10u + i] = (uint8_t)((freshness >> (24u - 8u * i)) & 0xffu);
    }
}

uint32_t sf_secoc_mac(const uint8_t tag[16])
{
    return (uint32_t)tag[0] << 24 | (uint32_t)tag[1] << 16 | (uint32_t)tag[2] << 8 | (uint32_t)tag[3];
}
