/*
 * can_queue - the bxCAN driver's two queues as plain data structures, with
 * no register in sight, so the host tests can drive them
 * (tests/firmware/test_can_queue.c).
 *
 * can_txq: frames waiting for a transmit mailbox.  can_txq_next picks the
 * one to load next: the lowest identifier first (the bus's own priority),
 * and the last free mailbox only for a frame with an identifier up to
 * urgent_id.  So telemetry can fill two mailboxes at most, and a CTRL_CMD
 * never waits behind it.
 *
 * can_rxring: received frames from the interrupt to the main loop.  One
 * producer (the ISR) writes only head, one consumer writes only tail;
 * signal fences order the slot against its index.
 *
 * No allocation; every call is bounded by the queue's length.
 */
#ifndef CAN_QUEUE_H
#define CAN_QUEUE_H

#include <stdbool.h>
#include <stdint.h>

#include "sf_proto.h"

#define CAN_TXQ_LEN 8u
#define CAN_RXRING_LEN 8u /* a power of two */

typedef struct {
    sf_frame_t frame[CAN_TXQ_LEN];
    bool used[CAN_TXQ_LEN];
} can_txq_t;

typedef struct {
    sf_frame_t slot[CAN_RXRING_LEN];
    volatile uint8_t head; /* written by the producer only */
    volatile uint8_t tail; /* written by the consumer only */
} can_rxring_t;

/* Queue a copy of frame; false when the queue is full (nothing changes). */
bool can_txq_put(can_txq_t *q, const sf_frame_t *frame);

/*
 * The index of the frame to load into one of `free_mailboxes` empty
 * mailboxes, or -1: none queued, no mailbox free, or only the last one
 * free and the lowest queued identifier above urgent_id.
 */
int can_txq_next(const can_txq_t *q, uint32_t free_mailboxes, uint32_t urgent_id);

/* Remove entry i (from can_txq_next) and return its frame. */
sf_frame_t can_txq_take(can_txq_t *q, int i);

/* Producer: add a frame; false (nothing written) when the ring is full. */
bool can_rxring_push(can_rxring_t *r, const sf_frame_t *frame);

/* Consumer: take the oldest frame; false when the ring is empty. */
bool can_rxring_pop(can_rxring_t *r, sf_frame_t *frame);

#endif
