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

bool fw_scale_times(fw_scale_t a, fw_scale_t b, fw_scale_t *out)
{
    if (out == NULL) {
        return false;
    }
    if (a.mult == 0 || b.mult == 0) {
        *out = (fw_scale_t){.mult = 0, .shift = 0u};
        return true;
    }
    const bool negative = (a.mult < 0) != (b.mult < 0);
    const uint64_t ma = (uint64_t)((a.mult < 0) ? -(int64_t)a.mult : (int64_t)a.mult);
    const uint64_t mb = (uint64_t)((b.mult < 0) ? -(int64_t)b.mult : (int64_t)b.mult);
    const uint64_t product = ma * mb; /* [2^60, 2^62) */
    /* keep 31 bits: drop 31 when the product reaches 2^61, else 30 */
    uint32_t drop = 30u;
    if (product >= (UINT64_C(1) << 61)) {
        drop = 31u;
    }
    uint64_t mult = (product + (UINT64_C(1) << (drop - 1u))) >> drop;
    if (mult == FW_SCALE_LIMIT) { /* rounded up to 2^31: one bit fewer */
        mult >>= 1u;
        drop++;
    }
    const int shift = (int)a.shift + (int)b.shift - (int)drop;
    if (shift < 0 || shift > (int)FW_SCALE_MAX_SHIFT) {
        return false;
    }
    const int32_t magnitude = (int32_t)mult;
    out->mult = negative ? -magnitude : magnitude;
    out->shift = (uint8_t)shift;
    return true;
}

int32_t fw_scale_apply_call(fw_scale_t c, int32_t x)
{
    return fw_scale_apply(c, x);
}
