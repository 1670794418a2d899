#include "bxcan.h"

#include "can_queue.h"
#include "isr_count.h"
#include "stm32f4_regs.h"

#define BXCAN_MAILBOXES 3u

static struct {
    can_rxring_t rx;
    can_txq_t tx;
    uint32_t urgent_id;
    volatile bxcan_counts_t counts;
} g_can;

static uint32_t bytes_to_word(const uint8_t *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) | ((uint32_t)b[3] << 24);
}

static void word_to_bytes(uint32_t w, uint8_t *b)
{
    b[0] = (uint8_t)w;
    b[1] = (uint8_t)(w >> 8);
    b[2] = (uint8_t)(w >> 16);
    b[3] = (uint8_t)(w >> 24);
}

bool bxcan_init(uint32_t btr, uint32_t urgent_id, uint32_t spins)
{
    g_can.urgent_id = urgent_id;
    CAN_MCR = (CAN_MCR & ~CAN_MCR_SLEEP) | CAN_MCR_INRQ;
    uint32_t left = spins;
    while ((CAN_MSR & CAN_MSR_INAK) == 0u && left > 0u) {
        left--;
    }
    if ((CAN_MSR & CAN_MSR_INAK) == 0u) {
        return false;
    }
    /* automatic bus-off recovery; mailboxes leave in identifier order (TXFP clear) */
    CAN_MCR = (CAN_MCR | CAN_MCR_ABOM) & ~CAN_MCR_TXFP;
    CAN_BTR = btr;
    /* filter bank 0: one 32-bit mask filter with mask 0, i.e. everything, to FIFO 0 */
    CAN_FMR |= CAN_FMR_FINIT;
    CAN_FA1R &= ~1u;
    CAN_FS1R |= 1u;
    CAN_FM1R &= ~1u;
    CAN_FFA1R &= ~1u;
    CAN_F0R1 = 0u;
    CAN_F0R2 = 0u;
    CAN_FA1R |= 1u;
    CAN_FMR &= ~CAN_FMR_FINIT;
    CAN_MCR &= ~CAN_MCR_INRQ;
    left = spins;
    while ((CAN_MSR & CAN_MSR_INAK) != 0u && left > 0u) {
        left--;
    }
    if ((CAN_MSR & CAN_MSR_INAK) != 0u) {
        return false;
    }
    CAN_IER = CAN_IER_TMEIE | CAN_IER_FMPIE0 | CAN_IER_FOVIE0;
    NVIC_ISER0 = (1u << IRQ_CAN1_TX) | (1u << IRQ_CAN1_RX0);
    return true;
}

static uint32_t free_mailboxes(void)
{
    const uint32_t tsr = CAN_TSR;
    uint32_t free = 0u;
    for (uint32_t box = 0u; box < BXCAN_MAILBOXES; box++) {
        free += (tsr >> (CAN_TSR_TME_SHIFT + box)) & 1u;
    }
    return free;
}

static void load_mailbox(const sf_frame_t *frame)
{
    const uint32_t tsr = CAN_TSR;
    for (uint32_t box = 0u; box < BXCAN_MAILBOXES; box++) {
        if ((tsr & (1u << (CAN_TSR_TME_SHIFT + box))) != 0u) {
            CAN_TDTR(box) = frame->dlc & 0xFu;
            CAN_TDLR(box) = bytes_to_word(&frame->data[0]);
            CAN_TDHR(box) = bytes_to_word(&frame->data[4]);
            CAN_TIR(box) = ((frame->id & 0x7FFu) << CAN_ID_SHIFT) | CAN_TIR_TXRQ;
            return;
        }
    }
}

/* Queued frames into free mailboxes (can_txq_next's order and reservation). */
static void refill(void)
{
    for (uint32_t round = 0u; round < BXCAN_MAILBOXES; round++) {
        const int next = can_txq_next(&g_can.tx, free_mailboxes(), g_can.urgent_id);
        if (next < 0) {
            return;
        }
        const sf_frame_t frame = can_txq_take(&g_can.tx, next);
        load_mailbox(&frame);
    }
}

bool bxcan_send(const sf_frame_t *frame)
{
    NVIC_ICER0 = 1u << IRQ_CAN1_TX; /* the queue is the TX ISR's too */
    const bool taken = can_txq_put(&g_can.tx, frame);
    if (!taken) {
        isr_count(&g_can.counts.tx_queue_full);
    }
    refill();
    NVIC_ISER0 = 1u << IRQ_CAN1_TX;
    return taken;
}

void CAN1_TX_IRQHandler(void)
{
    CAN_TSR = CAN_TSR_RQCP_ALL; /* write 1 to clear the request-completed flags */
    refill();
}

void CAN1_RX0_IRQHandler(void)
{
    if ((CAN_RF0R & CAN_RF0R_FOVR0) != 0u) {
        CAN_RF0R = CAN_RF0R_FOVR0; /* write 1 to clear */
        isr_count(&g_can.counts.rx_overruns);
    }
    for (uint32_t slot = 0u; slot < 3u && (CAN_RF0R & CAN_RF0R_FMP0) != 0u; slot++) { /* the FIFO holds 3 */
        const uint32_t rir = CAN_RI0R;
        const uint32_t dlc = CAN_RDT0R & 0xFu;
        const uint32_t low = CAN_RDL0R, high = CAN_RDH0R;
        CAN_RF0R = CAN_RF0R_RFOM0; /* release the FIFO slot */
        if ((rir & (CAN_RIR_IDE | CAN_RIR_RTR)) != 0u) {
            isr_count(&g_can.counts.rx_ignored);
            continue;
        }
        sf_frame_t frame = {.id = rir >> CAN_ID_SHIFT, .dlc = (uint8_t)((dlc > SF_DLC) ? SF_DLC : dlc)};
        word_to_bytes(low, &frame.data[0]);
        word_to_bytes(high, &frame.data[4]);
        if (!can_rxring_push(&g_can.rx, &frame)) {
            isr_count(&g_can.counts.rx_ring_full);
        }
    }
}

bool bxcan_recv(sf_frame_t *frame)
{
    return can_rxring_pop(&g_can.rx, frame);
}

bxcan_counts_t bxcan_counts(void)
{
    const bxcan_counts_t copy = {
        .rx_overruns = g_can.counts.rx_overruns,
        .rx_ring_full = g_can.counts.rx_ring_full,
        .rx_ignored = g_can.counts.rx_ignored,
        .tx_queue_full = g_can.counts.tx_queue_full,
    };
    return copy;
}

void bxcan_silence(void)
{
    CAN_IER = 0u;
    CAN_MCR |= CAN_MCR_INRQ; /* initialisation mode: the node leaves the bus after the current frame */
}
