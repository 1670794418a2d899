/*
 * fw_port - what the firmware needs from the platform it runs on, and no
 * more (the role of tinyusb's dcd.h).  A port is chosen at link time:
 *   port/linux/     a Linux process on a SocketCAN interface (build/satctl)
 *   port/cortex-m/  an STM32F405 with its bxCAN peripheral (build/arm/satctl.elf),
 *                   or with CAN carried as SLCAN over USART1 (build/arm/satctl-slcan.elf)
 *   port/template/  compiles and does nothing: the contract, to copy from
 * fw_main.c runs the firmware on top of these thirteen functions.
 */
#ifndef FW_PORT_H
#define FW_PORT_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_app.h"
#include "sf_proto.h"

typedef enum {
    FW_PORT_OK = 0,
    FW_PORT_TIMEOUT = 1,   /* recv: nothing arrived in time */
    FW_PORT_ERR = -1,      /* the bus or the driver failed; the caller counts it and goes on */
} fw_port_status_t;

/* The firmware's configuration for this board (gains bounds, dt, ...). */
const fw_app_cfg_t *fw_port_config(void);

/* Queue one frame for sending; never blocks for long (a full queue is FW_PORT_ERR). */
fw_port_status_t fw_port_can_send(const sf_frame_t *frame);

/* Wait at most timeout_us for one received frame. */
fw_port_status_t fw_port_can_recv(sf_frame_t *frame, uint32_t timeout_us);

/* A free-running microsecond clock (wraps at 2^32). */
uint32_t fw_port_now_us(void);

/*
 * A free-running cycle counter (wraps at 2^32), read twice around each
 * control step for FW_PERF: the core clock's cycles on a board,
 * nanoseconds on Linux.
 */
uint32_t fw_port_cycles(void);

/*
 * Bracket one control step (fw_app_on_frame): a board masks its
 * interrupts, so that the step runs whole and its cycle count is its own
 * (about 4 us at 144 MHz: less than a byte lasts in the USART at 460800
 * baud (21.7 us), or three frames in the bxCAN FIFO; SysTick's late tick
 * is the board clock's business).  Nothing to do on Linux.
 */
void fw_port_step_begin(void);
void fw_port_step_end(void);

/*
 * What the transport lost or found corrupted so far (free-running): frames
 * or bytes dropped by a full queue or an overrun, malformed serial lines.
 * 0 where the transport cannot lose anything unseen.
 */
uint32_t fw_port_link_losses(void);

/*
 * The operator's key, provisioned outside the source tree (firmware/README.md,
 * "Keys"): true with its 16 bytes, false on an unprovisioned board (which
 * then refuses every command).
 */
bool fw_port_key(uint8_t key[16]);

/*
 * The freshness reservation (fw_auth.h) in non-volatile memory: the value
 * last stored (0 on a new board), and a store that returns true only once
 * the value is durable (it will be read back after any reset).  Called at
 * boot and once per 2048 commands, from the main loop.
 */
uint32_t fw_port_fresh_load(void);
bool fw_port_fresh_store(uint32_t value);

/* true once the firmware should stop (SIGINT/SIGTERM on Linux; never on a board). */
bool fw_port_stop_requested(void);

/*
 * The loop made a full turn (it received or timed out, and polled when the
 * poll was due): a board feeds its watchdog here and only here, so a loop
 * that stops turning resets the board.  Nothing to do on Linux.
 */
void fw_port_loop_alive(void);

#endif
