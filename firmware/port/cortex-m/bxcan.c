#include "bxcan.h"

#include "stm32f4_regs.h"

#define BXCAN_MAILBOXES 3u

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

bool bxcan_init(uint32_t btr, uint32_t spins)
{
    CAN_MCR = (CAN_MCR & ~CAN_MCR_SLEEP) | CAN_MCR_INRQ;
    uint32_t left = spins;
    while ((CAN_MSR & CAN_MSR_INAK) == 0u && left > 0u) {
        left--;
    }
    if ((CAN_MSR & CAN_MSR_INAK) == 0u) {
        return false;
    }
    /* automatic bus-off recovery; transmit in request order, not by ID */
    CAN_MCR |= CAN_MCR_ABOM | CAN_MCR_TXFP;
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
    return (CAN_MSR & CAN_MSR_INAK) == 0u;
}

bool bxcan_send(const sf_frame_t *frame, bxcan_counts_t *counts)
{
    for (uint32_t box = 0u; box < BXCAN_MAILBOXES; box++) {
        if ((CAN_TSR & (1u << (CAN_TSR_TME_SHIFT + box))) != 0u) {
            CAN_TDTR(box) = frame->dlc & 0xFu;
            CAN_TDLR(box) = bytes_to_word(&frame->data[0]);
            CAN_TDHR(box) = bytes_to_word(&frame->data[4]);
            CAN_TIR(box) = ((frame->id & 0x7FFu) << CAN_ID_SHIFT) | CAN_TIR_TXRQ;
            return true;
        }
    }
    if (counts->tx_full < UINT32_MAX) {
        counts->tx_full++;
    }
    return false;
}

bool bxcan_recv(sf_frame_t *frame, bxcan_counts_t *counts)
{
    if ((CAN_RF0R & CAN_RF0R_FOVR0) != 0u) {
        CAN_RF0R = CAN_RF0R_FOVR0; /* write 1 to clear */
        if (counts->rx_overruns < UINT32_MAX) {
            counts->rx_overruns++;
        }
    }
    if ((CAN_RF0R & CAN_RF0R_FMP0) == 0u) {
        return false;
    }
    const uint32_t rir = CAN_RI0R;
    const uint32_t dlc = CAN_RDT0R & 0xFu;
    const uint32_t low = CAN_RDL0R, high = CAN_RDH0R;
    CAN_RF0R = CAN_RF0R_RFOM0; /* release the FIFO slot */
    if ((rir & (CAN_RIR_IDE | CAN_RIR_RTR)) != 0u) {
        if (counts->rx_ignored < UINT32_MAX) {
            counts->rx_ignored++;
        }
        return false;
    }
    frame->id = rir >> CAN_ID_SHIFT;
    frame->dlc = (uint8_t)((dlc > SF_DLC) ? SF_DLC : dlc);
    word_to_bytes(low, &frame->data[0]);
    word_to_bytes(high, &frame->data[4]);
    return true;
}
