/*
 * bxcan - a polled driver for the STM32F4's CAN1 (classic CAN, standard IDs).
 * Register-level, no interrupts, no allocation; every call is bounded.
 */
#ifndef BXCAN_H
#define BXCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "sf_proto.h"

typedef struct {
    uint32_t rx_overruns;      /* FIFO 0 overflowed: frames lost in hardware */
    uint32_t rx_ignored;       /* extended or remote frames: not ours */
    uint32_t tx_full;          /* all three mailboxes busy */
} bxcan_counts_t;

/*
 * Leave sleep, set bit timing (btr: the BTR register value), accept every
 * standard frame into FIFO 0, join the bus.  false when the peripheral did
 * not leave initialisation within `spins` polls.
 */
bool bxcan_init(uint32_t btr, uint32_t spins);

/* Queue a frame in a free mailbox; false when all three are busy. */
bool bxcan_send(const sf_frame_t *frame, bxcan_counts_t *counts);

/* Take one frame from FIFO 0 if there is one; false when it is empty. */
bool bxcan_recv(sf_frame_t *frame, bxcan_counts_t *counts);

#endif
