#include "can_queue.h"

#include <stdatomic.h>
#include <stddef.h>

bool can_txq_put(can_txq_t *q, const sf_frame_t *frame)
{
    for (uint32_t i = 0u; i < CAN_TXQ_LEN; i++) {
        if (!q->used[i]) {
            q->frame[i] = *frame;
            q->used[i] = true;
            return true;
        }
    }
    return false;
}

int can_txq_next(const can_txq_t *q, uint32_t free_mailboxes, uint32_t urgent_id)
{
    int best = -1;
    for (uint32_t i = 0u; i < CAN_TXQ_LEN; i++) {
        if (q->used[i] && (best < 0 || q->frame[i].id < q->frame[(uint32_t)best].id)) {
            best = (int)i;
        }
    }
    if (best < 0 || free_mailboxes == 0u || (free_mailboxes == 1u && q->frame[(uint32_t)best].id > urgent_id)) {
        return -1;
    }
    return best;
}

sf_frame_t can_txq_take(can_txq_t *q, int i)
{
    q->used[(uint32_t)i] = false;
    return q->frame[(uint32_t)i];
}

bool can_rxring_push(can_rxring_t *r, const sf_frame_t *frame)
{
    const uint8_t head = r->head;
    const uint8_t next = (uint8_t)((head + 1u) & (CAN_RXRING_LEN - 1u));
    if (next == r->tail) {
        return false;
    }
    r->slot[head] = *frame;
    atomic_signal_fence(memory_order_release); /* the frame is written before it is published */
    r->head = next;
    return true;
}

bool can_rxring_pop(can_rxring_t *r, sf_frame_t *frame)
{
    const uint8_t tail = r->tail;
    if (tail == r->head) {
        return false;
    }
    atomic_signal_fence(memory_order_acquire); /* read the frame only after seeing it published */
    *frame = r->slot[tail];
    atomic_signal_fence(memory_order_release); /* and before handing its slot back */
    r->tail = (uint8_t)((tail + 1u) & (CAN_RXRING_LEN - 1u));
    return true;
}
