/*
 * board - the STM32F405 board under either transport: clock, SysTick (the
 * microsecond clock and the cycle counter), watchdog, fault record and the
 * firmware's configuration (board_stm32f4.c).  The transport
 * (port_bxcan.c: CAN1; port_slcan.c: SLCAN over USART1) adds the frame
 * functions of fw_port.h and main().
 */
#ifndef BOARD_H
#define BOARD_H

#include <stdint.h>

#include "fw_app.h"

typedef enum {
    BOARD_CLOCK_PLL = 0,      /* the 8 MHz crystal through the PLL: 144 MHz */
    BOARD_CLOCK_HSI = 1,      /* the crystal or the PLL did not come up: the 16 MHz HSI */
    BOARD_CLOCK_NO_RCC = 2,   /* no RCC answers (an emulator): its fixed core clock assumed */
} board_clock_t;

/*
 * QEMU 7.2's netduinoplus2 models no RCC (its registers read 0) and clocks
 * the core and SysTick at a fixed 168 MHz.  On silicon RCC_CR.HSIRDY reads
 * 1 from reset (the HSI is the reset clock), so a 0 there can only mean
 * there is no RCC, and the board takes this rate instead of the HSI's.
 */
#define BOARD_NO_RCC_CORE_HZ 168000000u

typedef struct {
    board_clock_t clock;
    uint32_t core_hz, apb1_hz, apb2_hz;
    uint32_t can_btr;         /* the CAN1 bit timing for this clock (board_can_timing.h) */
} board_clocks_t;

/* Reset cause, fault record, clock (bounded waits), SysTick at 1 kHz.  The transport defines
 * fw_port_config: the reference configuration (fw_config.h) as a constant, in flash. */
board_clocks_t board_init(void);

/* The independent watchdog: ~100 ms without fw_port_loop_alive resets the board. */
void board_watchdog_start(void);

/* Provided by the transport: stop sending at once (the HardFault handler calls it).  No waiting. */
void board_transport_silence(void);

#endif
