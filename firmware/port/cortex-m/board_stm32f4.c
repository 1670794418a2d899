/*
 * The Cortex-M port: an STM32F405 with an 8 MHz crystal (HSE), the core at
 * 144 MHz from the PLL, CAN1 on PA11/PA12 at 500 kbit/s from the 36 MHz
 * APB1 clock, SysTick at 1 kHz for the microsecond clock, the independent
 * watchdog, and a HardFault handler that leaves the bus.  The transport
 * (port_bxcan.c or port_slcan.c) has main(): it brings the board up here
 * and runs fw_main forever.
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
 * records it in g_board.clocks.clock, which a debugger reads.  Where no RCC
 * answers at all (QEMU's netduinoplus2: HSIRDY, set on silicon from reset,
 * reads 0) the board takes the emulator's fixed 168 MHz (board.h).
 */
#include "board.h"
#include "board_can_timing.h"
#include "board_clock.h"
#include "fw_port.h"
#include "stm32f4_regs.h"

#define HSI_HZ 16000000u
#define PLL_HZ 144000000u
/* PLL: 8 MHz / M 4 = 2 MHz, x N 144 = 288 MHz VCO, / P 2 = 144 MHz core, / Q 6 = 48 MHz */
#define PLLCFGR_144MHZ (4u | (144u << 6) | (0u << 16) | RCC_PLLCFGR_SRC_HSE | (6u << 24))
#define CLOCK_SPINS 200000u   /* HSE start-up is ~2 ms; this is > 10 ms at 16 MHz */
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
    board_clocks_t clocks;
    uint32_t ticks_per_us, systick_reload;
    bool watchdog_reset;          /* the last reset came from the watchdog */
    board_fault_t last_fault;     /* the previous boot's HardFault record (magic 0: none) */
} g_board;

static volatile uint32_t g_ms;

void SysTick_Handler(void)
{
    g_ms++;
}

void HardFault_Handler(void)
{
    /* stop commanding V first: off the bus, the plant's command timeout holds or zeroes the actuator */
    board_transport_silence();
    const uint32_t faults = (g_fault_record.magic == FAULT_MAGIC) ? g_fault_record.count : 0u;
    g_fault_record.cfsr = SCB_CFSR;
    g_fault_record.hfsr = SCB_HFSR;
    g_fault_record.count = faults + 1u;
    g_fault_record.magic = FAULT_MAGIC;
    for (;;) { /* the watchdog, no longer fed, resets the board */
    }
}

typedef struct {
    uint32_t ms, cvr;
    bool pending;
} systick_read_t;

static systick_read_t systick_read(void)
{
    systick_read_t r;
    do { /* a tick between the reads of ms is seen and the reads repeated (bounded: one tick a ms) */
        r.ms = g_ms;
        r.cvr = SYST_CVR;
        r.pending = (SCB_ICSR & SCB_ICSR_PENDSTSET) != 0u;
    } while (r.ms != g_ms);
    return r;
}

uint32_t fw_port_now_us(void)
{
    const systick_read_t r = systick_read();
    return board_clock_us(r.ms, r.cvr, r.pending, g_board.systick_reload, g_board.ticks_per_us);
}

uint32_t fw_port_cycles(void)
{
    const systick_read_t r = systick_read();
    return board_clock_cycles(r.ms, r.cvr, r.pending, g_board.systick_reload);
}

void fw_port_step_begin(void)
{
    __asm__ volatile("cpsid i" ::: "memory");
}

void fw_port_step_end(void)
{
    __asm__ volatile("cpsie i" ::: "memory");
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

static board_clocks_t clocks_hsi(void)
{
    return (board_clocks_t){.clock = BOARD_CLOCK_HSI, .core_hz = HSI_HZ, .apb1_hz = HSI_HZ, .apb2_hz = HSI_HZ,
                            .can_btr = board_can_btr(BOARD_CAN_TIMING_HSI)};
}

/* HSE -> PLL -> 144 MHz, APB1 36 MHz, APB2 72 MHz; the HSI where that fails. */
static board_clocks_t clock_init(void)
{
    if ((RCC_CR & RCC_CR_HSIRDY) == 0u) { /* no RCC at all: nothing to set up, the rate is the machine's */
        return (board_clocks_t){.clock = BOARD_CLOCK_NO_RCC, .core_hz = BOARD_NO_RCC_CORE_HZ,
                                .apb1_hz = BOARD_NO_RCC_CORE_HZ / 4u, .apb2_hz = BOARD_NO_RCC_CORE_HZ / 2u,
                                .can_btr = board_can_btr(BOARD_CAN_TIMING_HSI)};
    }
    RCC_CR |= RCC_CR_HSEON;
    if (!wait_set(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY, CLOCK_SPINS)) {
        RCC_CR &= ~RCC_CR_HSEON;
        return clocks_hsi();
    }
    RCC_PLLCFGR = PLLCFGR_144MHZ;
    RCC_CR |= RCC_CR_PLLON;
    if (!wait_set(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY, CLOCK_SPINS)) {
        RCC_CR &= ~(RCC_CR_PLLON | RCC_CR_HSEON);
        return clocks_hsi();
    }
    FLASH_ACR = FLASH_ACR_LATENCY_4WS | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    RCC_CFGR = RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2 | RCC_CFGR_SW_PLL;
    if (!wait_set(&RCC_CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLL, CLOCK_SPINS)) {
        RCC_CFGR = 0u; /* back to the HSI, undivided */
        return clocks_hsi();
    }
    return (board_clocks_t){.clock = BOARD_CLOCK_PLL, .core_hz = PLL_HZ, .apb1_hz = PLL_HZ / 4u,
                            .apb2_hz = PLL_HZ / 2u, .can_btr = board_can_btr(BOARD_CAN_TIMING_HSE)};
}

void board_watchdog_start(void)
{
    IWDG_KR = IWDG_KEY_UNLOCK;
    IWDG_PR = IWDG_PRESCALER_32;
    IWDG_RLR = IWDG_RELOAD_MS;
    IWDG_KR = IWDG_KEY_FEED;
    IWDG_KR = IWDG_KEY_START;
}

board_clocks_t board_init(void)
{
    g_board.watchdog_reset = (RCC_CSR & RCC_CSR_IWDGRSTF) != 0u;
    RCC_CSR |= RCC_CSR_RMVF;
    g_board.last_fault = g_fault_record;
    if (g_fault_record.magic != FAULT_MAGIC) {
        g_fault_record = (board_fault_t){0};
    }
    g_board.clocks = clock_init();
    g_board.ticks_per_us = g_board.clocks.core_hz / 1000000u;
    g_board.systick_reload = g_board.clocks.core_hz / 1000u - 1u;
    SYST_RVR = g_board.systick_reload;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE_TICKINT_CORE;
    return g_board.clocks;
}
