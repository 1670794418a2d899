/*
 * The Cortex-M port: an STM32F405 with an 8 MHz crystal (HSE), the core at
 * 144 MHz from the PLL, CAN1 on PA11/PA12 at 500 kbit/s from the 36 MHz
 * APB1 clock, SysTick at 1 kHz for the microsecond clock, the independent
 * watchdog, and a HardFault handler that leaves the bus.  main() brings the
 * board up and runs fw_main forever.
 *
 * CAN bit timing (board_can_timing.h; CiA 301 recommends a sample point of
 * 87.5 % at 500 kbit/s): 36 MHz / 3 = 12 MHz quanta, 24 a bit = 1 + 20 + 3,
 * sample point 87.5 %, SJW 3.  The oscillator tolerance this allows (ISO 11898 / CiA
 * 601: df <= min(PS1, PS2) / (2 (13 N - PS2)) and df <= SJW / (20 N)) is
 * 0.49 %: a crystal (+-50 ppm) is 100 times inside it; the 16 MHz HSI
 * (+-1 % at room temperature, more over temperature) is not.
 *
 * Bring-up never hangs: every wait for the hardware is bounded.  A board
 * whose crystal does not start (or QEMU, which models no RCC: its ready
 * bits read 0) stays on the HSI at 16 MHz with CAN at 500 kbit/s from 2 x 8
 * quanta (1 + 13 + 2, SJW 2, tolerance 0.49 %: enough against another
 * HSI-clocked node on a bench, not against a crystal-clocked bus) and
 * records it in g_board.clock_fallback, which a debugger reads.
 */
#include "board_can_timing.h"
#include "board_clock.h"
#include "bxcan.h"
#include "fw_config.h"
#include "fw_main.h"
#include "fw_port.h"
#include "stm32f4_regs.h"

#define HSI_HZ 16000000u
#define PLL_HZ 144000000u
/* PLL: 8 MHz / M 4 = 2 MHz, x N 144 = 288 MHz VCO, / P 2 = 144 MHz core, / Q 6 = 48 MHz */
#define PLLCFGR_144MHZ (4u | (144u << 6) | (0u << 16) | RCC_PLLCFGR_SRC_HSE | (6u << 24))
#define CLOCK_SPINS 200000u   /* HSE start-up is ~2 ms; this is > 10 ms at 16 MHz */
#define CAN_INIT_SPINS 100000u
/* watchdog: LSI ~32 kHz / 32 = 1 kHz, reload 100: a loop that stops turning resets in ~100 ms */
#define IWDG_PRESCALER_32 3u
#define IWDG_RELOAD_MS 100u
#define FAULT_MAGIC 0xFA017u

void SysTick_Handler(void);
void HardFault_Handler(void);

/* What a HardFault leaves for the next boot: not zeroed at reset (.noinit). */
typedef struct {
    uint32_t magic;        /* FAULT_MAGIC once a record was written */
    uint32_t count;        /* faults since power-up */
    uint32_t cfsr, hfsr;   /* the fault status registers at the fault */
} board_fault_t;

__attribute__((section(".noinit"))) static board_fault_t g_fault_record;

static struct {
    uint32_t core_hz;
    uint32_t ticks_per_us, systick_reload;
    bool clock_fallback;          /* the crystal or the PLL did not come up: running on the HSI */
    bool watchdog_reset;          /* the last reset came from the watchdog */
    board_fault_t last_fault;     /* the previous boot's HardFault record (magic 0: none) */
} g_board;

static volatile uint32_t g_ms;
static fw_app_cfg_t g_cfg;
static fw_app_t g_app;
static fw_main_counts_t g_counts;

void SysTick_Handler(void)
{
    g_ms++;
}

void HardFault_Handler(void)
{
    /* stop commanding V first: off the bus, the plant's command timeout holds or zeroes the actuator */
    bxcan_silence();
    const uint32_t faults = (g_fault_record.magic == FAULT_MAGIC) ? g_fault_record.count : 0u;
    g_fault_record.cfsr = SCB_CFSR;
    g_fault_record.hfsr = SCB_HFSR;
    g_fault_record.count = faults + 1u;
    g_fault_record.magic = FAULT_MAGIC;
    for (;;) { /* the watchdog, no longer fed, resets the board */
    }
}

const fw_app_cfg_t *fw_port_config(void)
{
    return &g_cfg;
}

uint32_t fw_port_now_us(void)
{
    uint32_t ms, ticks;
    bool pending;
    do { /* a tick between the reads of ms is seen and the reads repeated (bounded: one tick a ms) */
        ms = g_ms;
        ticks = SYST_CVR;
        pending = (SCB_ICSR & SCB_ICSR_PENDSTSET) != 0u;
    } while (ms != g_ms);
    return board_clock_us(ms, ticks, pending, g_board.systick_reload, g_board.ticks_per_us);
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

bool fw_port_stop_requested(void)
{
    return false;
}

void fw_port_loop_alive(void)
{
    IWDG_KR = IWDG_KEY_FEED;
}

static bool wait_set(volatile const uint32_t *reg, uint32_t mask, uint32_t value, uint32_t spins)
{
    for (uint32_t left = spins; left > 0u; left--) {
        if ((*reg & mask) == value) {
            return true;
        }
    }
    return false;
}

/* HSE -> PLL -> 144 MHz, APB1 36 MHz; the CAN bit timing for the clock obtained. */
static uint32_t clock_init(void)
{
    g_board.core_hz = HSI_HZ;
    g_board.clock_fallback = true;
    RCC_CR |= RCC_CR_HSEON;
    if (!wait_set(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY, CLOCK_SPINS)) {
        RCC_CR &= ~RCC_CR_HSEON;
        return board_can_btr(BOARD_CAN_TIMING_HSI);
    }
    RCC_PLLCFGR = PLLCFGR_144MHZ;
    RCC_CR |= RCC_CR_PLLON;
    if (!wait_set(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY, CLOCK_SPINS)) {
        RCC_CR &= ~(RCC_CR_PLLON | RCC_CR_HSEON);
        return board_can_btr(BOARD_CAN_TIMING_HSI);
    }
    FLASH_ACR = FLASH_ACR_LATENCY_4WS | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    RCC_CFGR = RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2 | RCC_CFGR_SW_PLL;
    if (!wait_set(&RCC_CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLL, CLOCK_SPINS)) {
        RCC_CFGR = 0u; /* back to the HSI, undivided */
        return board_can_btr(BOARD_CAN_TIMING_HSI);
    }
    g_board.core_hz = PLL_HZ;
    g_board.clock_fallback = false;
    return board_can_btr(BOARD_CAN_TIMING_HSE);
}

static void watchdog_start(void)
{
    IWDG_KR = IWDG_KEY_UNLOCK;
    IWDG_PR = IWDG_PRESCALER_32;
    IWDG_RLR = IWDG_RELOAD_MS;
    IWDG_KR = IWDG_KEY_FEED;
    IWDG_KR = IWDG_KEY_START;
}

static uint32_t board_init(void)
{
    g_board.watchdog_reset = (RCC_CSR & RCC_CSR_IWDGRSTF) != 0u;
    RCC_CSR |= RCC_CSR_RMVF;
    g_board.last_fault = g_fault_record;
    if (g_fault_record.magic != FAULT_MAGIC) {
        g_fault_record = (board_fault_t){0};
    }
    const uint32_t btr = clock_init();
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
    RCC_APB1ENR |= RCC_APB1ENR_CAN1EN;
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 22)) | (GPIO_MODE_AF << 22) | (GPIO_MODE_AF << 24);
    GPIOA_OSPEEDR |= (3u << 22) | (3u << 24);
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 12)) | (GPIO_AF_CAN1 << 12) | (GPIO_AF_CAN1 << 16);
    g_board.ticks_per_us = g_board.core_hz / 1000000u;
    g_board.systick_reload = g_board.core_hz / 1000u - 1u;
    SYST_RVR = g_board.systick_reload;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE_TICKINT_CORE;
    return btr;
}

int main(void)
{
    const uint32_t btr = board_init();
    fw_config_reference(FW_CONFIG_DT_US, FW_CONFIG_K3_REFERENCE, &g_cfg);
    if (!bxcan_init(btr, (uint32_t)SF_ID_CTRL_CMD, CAN_INIT_SPINS)) {
        for (;;) { /* no bus: stay silent, V is never commanded (no watchdog: nothing to restart into) */
        }
    }
    watchdog_start();
    (void)fw_main_run(&g_app, &g_counts);
    return 0;
}
