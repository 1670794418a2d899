/*
 * The bxCAN transport (build/arm/satctl.elf): CAN1 on PA11/PA12 at
 * 500 kbit/s, the board's real bus.
 */
#include "board.h"
#include "bxcan.h"
#include "fw_config.h"
#include "fw_main.h"
#include "fw_port.h"
#include "stm32f4_regs.h"

#define CAN_INIT_SPINS 100000u

static const fw_app_cfg_t g_cfg = FW_CONFIG_REFERENCE(FW_CONFIG_DT_US, FW_CONFIG_K3_REFERENCE, FW_CONFIG_STALE_PERIODS);
static fw_app_t g_app;
static fw_app_tx_t g_tx;
static fw_main_counts_t g_counts;

const fw_app_cfg_t *fw_port_config(void)
{
    return &g_cfg;
}

fw_port_status_t fw_port_can_send(const sf_frame_t *frame)
{
    return bxcan_send(frame) ? FW_PORT_OK : FW_PORT_ERR;
}

fw_port_status_t fw_port_can_recv(sf_frame_t *frame, uint32_t timeout_us)
{
    const uint32_t start_us = fw_port_now_us();
    do {
        if (bxcan_recv(frame)) {
            return FW_PORT_OK;
        }
    } while (fw_port_now_us() - start_us < timeout_us);
    return FW_PORT_TIMEOUT;
}

uint32_t fw_port_link_losses(void)
{
    const bxcan_counts_t c = bxcan_counts();
    return c.rx_overruns + c.rx_ring_full + c.tx_queue_full;
}

void board_transport_silence(void)
{
    bxcan_silence();
}

int main(void)
{
    const board_clocks_t clocks = board_init();
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
    RCC_APB1ENR |= RCC_APB1ENR_CAN1EN;
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 22)) | (GPIO_MODE_AF << 22) | (GPIO_MODE_AF << 24);
    GPIOA_OSPEEDR |= (3u << 22) | (3u << 24);
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 12)) | (GPIO_AF_CAN1 << 12) | (GPIO_AF_CAN1 << 16);
    if (!bxcan_init(clocks.can_btr, (uint32_t)SF_ID_CTRL_CMD, CAN_INIT_SPINS)) {
        for (;;) { /* no bus: stay silent, V is never commanded (no watchdog: nothing to restart into) */
        }
    }
    board_watchdog_start();
    (void)fw_main_run(&g_app, &g_tx, &g_counts);
    return 0;
}
