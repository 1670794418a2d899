/*
 * byte_ring - the UART driver's two byte queues (received bytes from the
 * interrupt to the main loop, bytes to send from the main loop to the
 * interrupt) as plain data, so the host tests drive them
 * (tests/firmware/test_byte_ring.c).
 *
 * One producer writes only head, one consumer writes only tail; signal
 * fences order the byte against its index (as can_rxring).  Holds
 * BYTE_RING_LEN - 1 bytes.  No allocation; every call is bounded.
 */
#ifndef BYTE_RING_H
#define BYTE_RING_H

#include <stdbool.h>
#include <stdint.h>

/* A power of two: five SLCAN frame lines (22 bytes each) and their acknowledgements fit. */
#define BYTE_RING_LEN 128u

typedef struct {
    uint8_t byte[BYTE_RING_LEN];
    volatile uint8_t head; /* written by the producer only */
    volatile uint8_t tail; /* written by the consumer only */
} byte_ring_t;

/* Producer: add one byte; false (nothing written) when the ring is full. */
bool byte_ring_push(byte_ring_t *r, uint8_t byte);

/* Producer: add all n bytes, or none (false) when they do not fit. */
bool byte_ring_push_all(byte_ring_t *r, const uint8_t *bytes, uint32_t n);

/* Consumer: take the oldest byte; false when the ring is empty. */
bool byte_ring_pop(byte_ring_t *r, uint8_t *byte);

/* Bytes waiting (either side may ask; the answer is a snapshot). */
uint32_t byte_ring_used(const byte_ring_t *r);

#endif
