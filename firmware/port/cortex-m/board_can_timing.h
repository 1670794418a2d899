/*
 * board_can_timing - the bxCAN bit timing as numbers the host can check
 * (tests/firmware/test_can_queue.c): the BTR register value, the bit rate,
 * the sample point and the oscillator tolerance it allows.
 *
 * A bit is 1 + ts1 + ts2 time quanta of brp / clock_hz each; the sample
 * point is after 1 + ts1 of them.  The tolerance is ISO 11898-1's / CiA
 * 601's pair of conditions for resynchronisation with a one-bit phase
 * error budget: df <= sjw / (20 N) and df <= min(ts1, ts2) / (2 (13 N -
 * ts2)), N the quanta a bit (the node's oscillator against every other
 * node's, each allowed df).
 */
#ifndef BOARD_CAN_TIMING_H
#define BOARD_CAN_TIMING_H

#include <stdint.h>

typedef struct {
    uint32_t clock_hz;  /* the CAN peripheral's clock (APB1) */
    uint32_t brp;       /* prescaler, 1..1024 */
    uint32_t ts1, ts2;  /* quanta before and after the sample point (ts1 includes the propagation segment) */
    uint32_t sjw;       /* resynchronisation jump width, 1..4, <= ts2 */
} board_can_timing_t;

/* 500 kbit/s from the 36 MHz APB1 of the HSE/PLL clock: 3 x 24 quanta, sample point 87.5 %, SJW 3. */
#define BOARD_CAN_TIMING_HSE ((board_can_timing_t){.clock_hz = 36000000u, .brp = 3u, .ts1 = 20u, .ts2 = 3u, .sjw = 3u})
/* The fallback on the 16 MHz HSI: 2 x 16 quanta, sample point 87.5 %, SJW 2. */
#define BOARD_CAN_TIMING_HSI ((board_can_timing_t){.clock_hz = 16000000u, .brp = 2u, .ts1 = 13u, .ts2 = 2u, .sjw = 2u})

static inline uint32_t board_can_btr(board_can_timing_t t)
{
    return (t.brp - 1u) | ((t.ts1 - 1u) << 16) | ((t.ts2 - 1u) << 20) | ((t.sjw - 1u) << 24);
}

static inline uint32_t board_can_quanta(board_can_timing_t t)
{
    return 1u + t.ts1 + t.ts2;
}

/* Bits a second (exact when the division is). */
static inline uint32_t board_can_bitrate(board_can_timing_t t)
{
    return t.clock_hz / (t.brp * board_can_quanta(t));
}

/* The sample point, per mille of the bit. */
static inline uint32_t board_can_sample_permille(board_can_timing_t t)
{
    return 1000u * (1u + t.ts1) / board_can_quanta(t);
}

/* The oscillator tolerance the timing allows, ppm (the smaller of the two conditions, rounded down). */
static inline uint32_t board_can_tolerance_ppm(board_can_timing_t t)
{
    const uint32_t n = board_can_quanta(t);
    const uint32_t phase = (t.ts1 < t.ts2) ? t.ts1 : t.ts2;
    const uint32_t by_sjw = 1000000u * t.sjw / (20u * n);
    const uint32_t by_phase = 1000000u * phase / (2u * (13u * n - t.ts2));
    return (by_sjw < by_phase) ? by_sjw : by_phase;
}

#endif
