/*
 * The Cortex-M port: an STM32F405 running from its 16 MHz HSI oscillator,
 * CAN1 on PA11/PA12 at 500 kbit/s, SysTick at 1 kHz for the microsecond
 * clock.  main() brings the board up and runs fw_main forever.
 */
#include "bxcan.h"
#include "fw_config.h"
#include "fw_main.h"
#include "fw_port.h"
#include "stm32f4_regs.h"

#define CORE_HZ 16000000u
#define TICKS_PER_US (CORE_HZ / 1000000u)
#define SYSTICK_RELOAD (CORE_HZ / 1000u - 1u)
/* 16 MHz / 2 = 8 MHz quanta, 16 per bit (1 + 13 + 2): 500 kbit/s, sample point 87.5 % */
#define CAN_BTR_500K ((2u - 1u) | ((13u - 1u) << 16) | ((2u - 1u) << 20))
#define CAN_INIT_SPINS 100000u

void SysTick_Handler(void);

static volatile uint32_t g_ms;
static fw_app_cfg_t g_cfg;
static fw_app_t g_app;
static fw_main_counts_t g_counts;
static bxcan_counts_t g_can_counts;

void SysTick_Handler(void)
{
    g_ms++;
}

const fw_app_cfg_t *fw_port_config(void)
{
    return &g_cfg;
}

uint32_t fw_port_now_us(void)
{
    /* read the millisecond count on both sides of the counter so a tick in between is seen */
    uint32_t ms, ticks;
    do {
        ms = g_ms;
        ticks = SYST_CVR;
    } while (ms != g_ms);
    return ms * 1000u + (SYSTICK_RELOAD - ticks) / TICKS_PER_US;
}

fw_port_status_t fw_port_can_send(const sf_frame_t *frame)
{
    return bxcan_send(frame, &g_can_counts) ? FW_PORT_OK : FW_PORT_ERR;
}

fw_port_status_t fw_port_can_recv(sf_frame_t *frame, uint32_t timeout_us)
{
    const uint32_t start_us = fw_port_now_us();
    do {
        if (bxcan_recv(frame, &g_can_counts)) {
            return FW_PORT_OK;
        }
    } while (fw_port_now_us() - start_us < timeout_us);
    return FW_PORT_TIMEOUT;
}

bool fw_port_stop_requested(void)
{
    return false;
}

static void board_init(void)
{
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
    RCC_APB1ENR |= RCC_APB1ENR_CAN1EN;
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 22)) | (GPIO_MODE_AF << 22) | (GPIO_MODE_AF << 24);
    GPIOA_OSPEEDR |= (3u << 22) | (3u << 24);
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 12)) | (GPIO_AF_CAN1 << 12) | (GPIO_AF_CAN1 << 16);
    SYST_RVR = SYSTICK_RELOAD;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE_TICKINT_CORE;
}

int main(void)
{
    board_init();
    g_cfg = fw_config_reference(FW_CONFIG_DT_US, FW_CONFIG_K3_REFERENCE);
    if (!bxcan_init(CAN_BTR_500K, CAN_INIT_SPINS)) {
        for (;;) { /* no bus: stay silent, V is never commanded */
        }
    }
    (void)fw_main_run(&g_app, &g_counts);
    return 0;
}
