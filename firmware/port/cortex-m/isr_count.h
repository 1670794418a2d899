/*
 * isr_count - a saturating counter that an interrupt handler increments
 * and the main loop reads (the drivers' loss counters).
 */
#ifndef ISR_COUNT_H
#define ISR_COUNT_H

#include <stdint.h>

static inline void isr_count(volatile uint32_t *counter)
{
    if (*counter < UINT32_MAX) {
        *counter = *counter + 1u;
    }
}

#endif
