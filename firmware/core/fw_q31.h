/*
 * fw_q31 - Q31 fixed-point arithmetic for the controller core.
 *
 * Q31: an int32_t x stands for x / 2^31, range [-1, 1 - 2^-31].  Every
 * routine saturates instead of wrapping.
 *
 * Scaling and overflow: products are formed exactly in int64_t (Q62, 63
 * bits hold any product of two Q31 values), rounded to nearest by adding
 * 2^30 and shifted right by 31.  The only product outside the Q31 range is
 * (-1) * (-1), which saturates to the largest value.  Sums of two Q31 values
 * are formed in int64_t (no guard bits needed) and saturated.  Right shifts
 * of negative int64_t values are arithmetic on every compiler we build with
 * (GCC, Clang, arm-none-eabi-gcc); a static assertion checks it.  Nothing
 * here left-shifts a negative value.
 *
 * All functions are pure, reentrant and ISR-safe; worst case a few
 * instructions (SMULL + adds on Cortex-M4).
 */
#ifndef FW_Q31_H
#define FW_Q31_H

#include <stdint.h>

typedef int32_t fw_q31_t;

/*
 * The helpers below are a few instructions each and sit on the control
 * step's path; under -Os GCC would sometimes call them out of line, which
 * costs more than their bodies.  FW_INLINE forces them inline.  The
 * coverage build (FW_COVERAGE, make coverage) leaves them functions, so a
 * helper's branches count once, not once per expansion with constant
 * arguments.
 */
#if defined(__GNUC__) && !defined(FW_COVERAGE)
#define FW_INLINE static inline __attribute__((always_inline))
#else
#define FW_INLINE static inline
#endif

/* The opposite, for a function whose frame must not stack on its caller's callees (a board's stack
 * budget is 512 B: fw_app's telemetry, five messages' worth of locals, beside the poll's gain update). */
#if defined(__GNUC__)
#define FW_NOINLINE __attribute__((noinline))
#else
#define FW_NOINLINE
#endif

#define FW_Q31_MAX INT32_MAX
#define FW_Q31_MIN INT32_MIN
#define FW_Q31_HALF_LSB (INT64_C(1) << 30)

_Static_assert((INT64_C(-3) >> 1) == INT64_C(-2), "fw_q31 needs arithmetic right shifts");
_Static_assert((INT32_C(-3) >> 1) == INT32_C(-2), "fw_q31 needs arithmetic right shifts");

/* Saturate a 64-bit value to the Q31 range. */
FW_INLINE fw_q31_t fw_q31_sat(int64_t x)
{
    if (x > (int64_t)FW_Q31_MAX) {
        return FW_Q31_MAX;
    }
    if (x < (int64_t)FW_Q31_MIN) {
        return FW_Q31_MIN;
    }
    return (fw_q31_t)x;
}

FW_INLINE fw_q31_t fw_q31_add(fw_q31_t a, fw_q31_t b)
{
    return fw_q31_sat((int64_t)a + (int64_t)b);
}

FW_INLINE fw_q31_t fw_q31_sub(fw_q31_t a, fw_q31_t b)
{
    return fw_q31_sat((int64_t)a - (int64_t)b);
}

/* a * b rounded to nearest (ties toward +infinity), saturated. */
FW_INLINE fw_q31_t fw_q31_mul(fw_q31_t a, fw_q31_t b)
{
    return fw_q31_sat(((int64_t)a * (int64_t)b + FW_Q31_HALF_LSB) >> 31);
}

/* The Q62 product, for sums of several products rounded once (fw_q31_from_q62). */
FW_INLINE int64_t fw_q31_mul_q62(fw_q31_t a, fw_q31_t b)
{
    return (int64_t)a * (int64_t)b;
}

/* x as Q62 (x * 2^31: a multiply, so negative values are never shifted left). */
FW_INLINE int64_t fw_q31_to_q62(fw_q31_t x)
{
    return (int64_t)x * (INT64_C(1) << 31);
}

/*
 * A Q62 accumulator back to Q31, rounded and saturated.  The accumulator
 * must not have overflowed int64_t: a sum of at most two Q62 products of
 * Q31 values is safe (|each| <= 2^62).
 */
FW_INLINE fw_q31_t fw_q31_from_q62(int64_t acc)
{
    const int64_t rounded = (acc > INT64_MAX - FW_Q31_HALF_LSB) ? INT64_MAX : acc + FW_Q31_HALF_LSB;
    return fw_q31_sat(rounded >> 31);
}

/* a + b, stopping at UINT32_MAX. */
FW_INLINE uint32_t fw_u32_add_sat(uint32_t a, uint32_t b)
{
    return (a > UINT32_MAX - b) ? UINT32_MAX : a + b;
}

/* counter + 1, stopping at UINT32_MAX (event counters never wrap back to 0). */
FW_INLINE void fw_count_u32(uint32_t *counter)
{
    *counter = fw_u32_add_sat(*counter, 1u);
}

/*
 * Leading zero bits of a nonzero 32-bit value (31 for 1).  One CLZ
 * instruction on Cortex-M3/M4 through the compiler builtin; a bounded loop
 * elsewhere.  x = 0 gives 32.
 */
FW_INLINE uint32_t fw_clz32(uint32_t x)
{
#if defined(__GNUC__)
    return (x == 0u) ? 32u : (uint32_t)__builtin_clz(x);
#else
    uint32_t n = 0u;
    while (n < 32u && (x & (UINT32_C(1) << (31u - n))) == 0u) {
        n++;
    }
    return n;
#endif
}

#endif
