/*
 * fw_scale - multiply an integer by a constant real factor, in integers.
 *
 * A factor c is held as mult * 2^-shift with mult normalised to
 * [2^30, 2^31) (or 0), so it keeps 31 significant bits whatever its
 * magnitude (CMSIS's scaleFract + shift).  Factors are made once, from a
 * ratio of integers, where a 64-bit division is affordable (init, a new
 * CTRL_MODE); applying one in the control step is a multiply and a shift.
 *
 * Scaling and overflow: apply forms x * mult exactly in int64_t (|x| <=
 * 2^31, |mult| < 2^31, so |product| <= 2^62), adds half an LSB of the
 * shift (< 2^61) and shifts arithmetically, rounding to nearest (ties toward
 * +infinity); the result is saturated to int32_t.  make() rejects factors of
 * 2^31 or more (they would not fit mult with shift 0) and denominators of
 * 2^62 or more (the remainder doubling must not overflow).
 */
#ifndef FW_SCALE_H
#define FW_SCALE_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_q31.h"

#if defined(__GNUC__)
#define FW_CHECK_RESULT __attribute__((warn_unused_result))
#else
#define FW_CHECK_RESULT
#endif

typedef struct {
    int32_t mult;   /* +-[2^30, 2^31) or 0: the factor's 31 significant bits, signed */
    uint8_t shift;  /* 0..62: the factor is mult * 2^-shift */
} fw_scale_t;

/*
 * c = (negative ? -1 : 1) * num / den, rounded to 31 significant bits.
 * false (and *out untouched) when den is 0 or >= 2^62, or c >= 2^31.
 * Work: one 64/64 division and at most 62 shift-subtract steps.
 */
FW_CHECK_RESULT bool fw_scale_make(uint64_t num, uint64_t den, bool negative, fw_scale_t *out);

/*
 * The product a * b of two factors, rounded to 31 significant bits (a
 * factor of a factor: ADAPTIVE's K3 as the base K3's factor times the
 * envelope's ratio).  false (and *out untouched) when it is 2^31 or more or
 * needs a shift beyond 62.  Constant work: one 32 x 32 multiply.
 */
FW_CHECK_RESULT bool fw_scale_times(fw_scale_t a, fw_scale_t b, fw_scale_t *out);

/* round(x * c), saturated to int32_t.  Constant time (SMULL, adds, a shift). */
FW_INLINE int32_t fw_scale_apply(fw_scale_t c, int32_t x)
{
    const int64_t product = (int64_t)x * (int64_t)c.mult;
    if (c.shift > 32u) {
        /* the rounding bit and the shift both fall in the high word: 32-bit work, the
         * same result (|high| <= 2^30, so adding 2^(shift-33) < 2^29 cannot overflow) */
        const int32_t high = (int32_t)(product >> 32);
        return (high + (INT32_C(1) << (c.shift - 33u))) >> (c.shift - 32u);
    }
    if (c.shift == 0u) {
        return fw_q31_sat(product);
    }
    return fw_q31_sat((product + (INT64_C(1) << (c.shift - 1u))) >> c.shift);
}

/* The same, out of line: for the slow paths (set-up, telemetry, the limiter's rare excess), where the
 * flash of an inline copy counts for more than a call's few cycles. */
int32_t fw_scale_apply_call(fw_scale_t c, int32_t x);

#endif
