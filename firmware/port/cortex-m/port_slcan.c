/*
 * The SLCAN transport (build/arm/satctl-slcan.elf): the same firmware with
 * its CAN frames carried as Lawicel ASCII lines (port/slcan/slcan.h) over
 * USART1, for a board without a CAN transceiver, and for QEMU's
 * netduinoplus2, which models the STM32F405's USARTs and not its bxCAN.
 * On the far end of the serial line `slcand` makes the link a SocketCAN
 * interface (hil/loop --firmware elf).
 *
 * 460800 baud: a CTRL_CMD line is 22 bytes, 0.48 ms of the 3.7 ms step,
 * and a telemetry burst (4 lines) 1.9 ms; the baud-rate error is 0.8 % on
 * the 16 MHz HSI (BRR 35) and 0.16 % on the 72 MHz APB2 (BRR 156).  QEMU
 * ignores the rate.
 *
 * Between interrupts the loop sleeps (WFI): the check for waiting bytes
 * and the sleep run with interrupts masked, so a byte arriving between them
 * still wakes the core (ARMv7-M wakes from WFI on a pending interrupt
 * whatever PRIMASK says), and SysTick wakes it every millisecond anyway.
 * Under QEMU's -icount sleep=on a sleeping core lets virtual time follow
 * real time; a busy-waiting one would run its clock at the emulator's
 * speed.
 *
 * Input timeout: this is the bench build, flown in lockstep against a
 * plant that computes each 3.7 ms step in ~50 ms; as the Linux process
 * gets --stale-periods 255 there, this build's timeout is 255 periods
 * (0.94 s) instead of the board's 20.  Nothing else differs.
 */
#include "board.h"
#include "byte_ring.h"
#include "fw_config.h"
#include "fw_main.h"
#include "fw_port.h"
#include "slcan.h"
#include "usart.h"

#define SLCAN_BAUD 460800u
#define SLCAN_STALE_PERIODS 255u

/* the bench build: a stop of the QEMU guest holds the samples, so the supervisor waits longer */
static const fw_app_cfg_t g_cfg = FW_CONFIG_REFERENCE(FW_CONFIG_DT_US, FW_CONFIG_K3_REFERENCE, SLCAN_STALE_PERIODS);
static fw_app_t g_app;
static fw_app_tx_t g_tx;
static fw_main_counts_t g_counts;
static slcan_link_t g_link;

const fw_app_cfg_t *fw_port_config(void)
{
    return &g_cfg;
}

fw_port_status_t fw_port_can_send(const sf_frame_t *frame)
{
    if (!g_link.open) {
        return FW_PORT_ERR; /* no channel, no bus: as a closed adapter, the frame goes nowhere */
    }
    char line[SLCAN_FRAME_CHARS_MAX];
    const uint8_t n = slcan_encode(frame, line);
    return usart_write((const uint8_t *)line, n) ? FW_PORT_OK : FW_PORT_ERR;
}

static void sleep_until_interrupt(void)
{
    __asm__ volatile("cpsid i" ::: "memory");
    if (!usart_rx_waiting()) {
        __asm__ volatile("dsb\n\twfi" ::: "memory");
    }
    __asm__ volatile("cpsie i" ::: "memory");
}

/* Parse what has arrived, at most one ring's worth a pass; true once a frame is complete. */
static bool take_bytes(sf_frame_t *frame)
{
    uint8_t byte;
    for (uint32_t left = BYTE_RING_LEN; left > 0u && usart_read(&byte); left--) {
        slcan_reply_t reply;
        const bool got = slcan_rx(&g_link, byte, frame, &reply);
        if (reply.len > 0u) {
            (void)usart_write((const uint8_t *)reply.text, reply.len); /* a refused reply is counted there */
        }
        if (got) {
            return true;
        }
    }
    return false;
}

fw_port_status_t fw_port_can_recv(sf_frame_t *frame, uint32_t timeout_us)
{
    const uint32_t start_us = fw_port_now_us();
    for (;;) { /* bounded by timeout_us: SysTick ends every sleep within a millisecond */
        if (take_bytes(frame)) {
            return FW_PORT_OK;
        }
        if (fw_port_now_us() - start_us >= timeout_us) {
            return FW_PORT_TIMEOUT;
        }
        sleep_until_interrupt();
    }
}

uint32_t fw_port_link_losses(void)
{
    const usart_counts_t c = usart_counts();
    return c.rx_overruns + c.rx_errors + c.rx_ring_full + c.tx_ring_full + g_link.counts.bad_lines;
}

void board_transport_silence(void)
{
    usart_silence();
}

int main(void)
{
    const board_clocks_t clocks = board_init();
    slcan_init(&g_link);
    usart_init(clocks.apb2_hz, SLCAN_BAUD);
    board_watchdog_start();
    (void)fw_main_run(&g_app, &g_tx, &g_counts);
    return 0;
}
