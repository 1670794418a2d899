#include "byte_ring.h"

#include <stdatomic.h>

#define RING_MASK (BYTE_RING_LEN - 1u)

uint32_t byte_ring_used(const byte_ring_t *r)
{
    return (uint32_t)(r->head - r->tail) & RING_MASK;
}

bool byte_ring_push(byte_ring_t *r, uint8_t byte)
{
    const uint8_t head = r->head;
    const uint8_t next = (uint8_t)((head + 1u) & RING_MASK);
    if (next == r->tail) {
        return false;
    }
    r->byte[head] = byte;
    atomic_signal_fence(memory_order_release); /* the byte is written before it is published */
    r->head = next;
    return true;
}

bool byte_ring_push_all(byte_ring_t *r, const uint8_t *bytes, uint32_t n)
{
    if (n > RING_MASK - byte_ring_used(r)) { /* the consumer only frees space: this stays true below */
        return false;
    }
    uint8_t head = r->head;
    for (uint32_t i = 0u; i < n; i++) {
        r->byte[head] = bytes[i];
        head = (uint8_t)((head + 1u) & RING_MASK);
    }
    atomic_signal_fence(memory_order_release); /* the bytes are written before they are published */
    r->head = head;
    return true;
}

bool byte_ring_pop(byte_ring_t *r, uint8_t *byte)
{
    const uint8_t tail = r->tail;
    if (tail == r->head) {
        return false;
    }
    atomic_signal_fence(memory_order_acquire); /* read the byte only after seeing it published */
    *byte = r->byte[tail];
    atomic_signal_fence(memory_order_release); /* and before handing its slot back */
    r->tail = (uint8_t)((tail + 1u) & RING_MASK);
    return true;
}
