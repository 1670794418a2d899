#include "fw_scale.h"

#include <stddef.h>

#define FW_SCALE_NORM (UINT64_C(1) << 30)
#define FW_SCALE_LIMIT (UINT64_C(1) << 31)
#define FW_SCALE_MAX_SHIFT 62u

bool fw_scale_make(uint64_t num, uint64_t den, bool negative, fw_scale_t *out)
{
    if (out == NULL || den == 0u || den >= (UINT64_C(1) << 62)) {
        return false;
    }
    uint64_t mult = num / den;
    uint64_t rem = num % den;
    if (mult >= FW_SCALE_LIMIT) {
        return false;
    }
    uint8_t shift = 0u;
    /* long division for the fraction bits until mult holds 31 of them */
    while (mult < FW_SCALE_NORM && shift < FW_SCALE_MAX_SHIFT && (mult | rem) != 0u) {
        rem <<= 1u; /* rem < den < 2^62: no overflow */
        mult <<= 1u;
        if (rem >= den) {
            rem -= den;
            mult |= 1u;
        }
        shift++;
    }
    if ((rem << 1u) >= den) { /* (rem 0 never gets here: den >= 1) */
        mult++; /* round the last bit to nearest */
        if (mult == FW_SCALE_LIMIT) {
            if (shift == 0u) {
                return false;
            }
            mult >>= 1u;
            shift--;
        }
    }
    const int32_t magnitude = (int32_t)mult;
    out->mult = negative ? -magnitude : magnitude;
    out->shift = shift;
    return true;
}
