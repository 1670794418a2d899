/*
 * board_clock - the microsecond clock from SysTick, kept monotonic.
 *
 * SysTick counts down from `reload` to 0, then reloads and raises its
 * exception, whose handler adds a millisecond.  Reading the millisecond
 * count and the counter is not atomic: when the counter has reloaded but
 * the handler has not run yet (interrupts masked, or a higher-priority
 * handler running, or simply the instructions between the two reads), the
 * count is one millisecond behind a counter that has started again from the
 * top, and the time read jumps back by up to a millisecond; an unsigned
 * `now - last` then reads ~2^32 us and trips the stale-input failsafe.  The
 * pending bit of the SysTick exception (ICSR.PENDSTSET) says the reload
 * happened; a counter read in the upper half of its range with the bit set
 * was read after that reload, so the millisecond the handler has not yet
 * added is added here (a counter read just before the reload is near 0).
 * That holds while the handler runs less than half a millisecond late; no
 * critical section of this port lasts more than a few microseconds.  Pure
 * arithmetic: tested on the host
 * (tests/firmware/test_board_clock.c).
 */
#ifndef BOARD_CLOCK_H
#define BOARD_CLOCK_H

#include <stdbool.h>
#include <stdint.h>

/*
 * Microseconds from a millisecond count `ms`, the SysTick counter `cvr`
 * (reload..0, read after ms) and the SysTick pending bit (read after cvr),
 * for a counter of reload + 1 ticks a millisecond and ticks_per_us ticks a
 * microsecond.  Wraps at 2^32 us.
 */
static inline uint32_t board_clock_us(uint32_t ms, uint32_t cvr, bool pending, uint32_t reload,
                                      uint32_t ticks_per_us)
{
    const uint32_t whole_ms = (pending && cvr > reload / 2u) ? ms + 1u : ms;
    return whole_ms * 1000u + (reload - cvr) / ticks_per_us;
}

/* Core-clock cycles (SysTick ticks) from the same three reads; wraps at 2^32. */
static inline uint32_t board_clock_cycles(uint32_t ms, uint32_t cvr, bool pending, uint32_t reload)
{
    const uint32_t whole_ms = (pending && cvr > reload / 2u) ? ms + 1u : ms;
    return whole_ms * (reload + 1u) + (reload - cvr);
}

#endif
