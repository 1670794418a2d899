/*
 * bxcan - an interrupt-driven driver for the STM32F4's CAN1 (classic CAN,
 * standard IDs).  Register-level, no allocation; every call is bounded.
 *
 * Receive: the FIFO 0 interrupt moves every frame into a static ring of
 * CAN_RXRING_LEN frames (can_queue.h); bxcan_recv takes them in order.  A full FIFO
 * (hardware) or a full ring (the loop fell behind) loses frames, counted.
 *
 * Transmit: frames wait in a static queue of CAN_TXQ_LEN (can_queue.h) and go to the
 * three mailboxes lowest identifier first, the mailboxes themselves in
 * identifier priority (TXFP = 0), refilled from the mailbox-empty
 * interrupt.  The last free mailbox is kept for frames with an identifier
 * up to `urgent_id` (CTRL_CMD): telemetry can never make the control
 * command wait behind it.  A full queue refuses the frame, counted.
 *
 * Single producer, single consumer: the ISRs and the main loop.  The main
 * loop's queue work masks only the CAN1 TX interrupt, for a few dozen
 * instructions.
 */
#ifndef BXCAN_H
#define BXCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "sf_proto.h"


typedef struct {
    uint32_t rx_overruns;      /* FIFO 0 overflowed: frames lost in hardware */
    uint32_t rx_ring_full;     /* the ring was full: frames lost because the loop fell behind */
    uint32_t rx_ignored;       /* extended or remote frames: not ours */
    uint32_t tx_queue_full;    /* frames refused: the queue was full */
} bxcan_counts_t;

/*
 * Leave sleep, set bit timing (btr: the BTR register value), accept every
 * standard frame into FIFO 0, enable the receive and mailbox-empty
 * interrupts, join the bus.  false when the peripheral did not leave
 * initialisation within `spins` polls (the interrupts then stay off).
 */
bool bxcan_init(uint32_t btr, uint32_t urgent_id, uint32_t spins);

/* Queue a frame; false (counted) when the queue is full.  At most BXCAN_TX_QUEUE compares. */
bool bxcan_send(const sf_frame_t *frame);

/* Take the oldest received frame; false when the ring is empty. */
bool bxcan_recv(sf_frame_t *frame);

/* The counters (a copy). */
bxcan_counts_t bxcan_counts(void);

/* Leave the bus at once (fault handler): no further frame goes out.  No waiting. */
void bxcan_silence(void);

/* Interrupt handlers (the vector table names them). */
void CAN1_TX_IRQHandler(void);
void CAN1_RX0_IRQHandler(void);

#endif
