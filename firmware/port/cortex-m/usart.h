/*
 * usart - an interrupt-driven driver for the STM32F4's USART1 (PA9 TX,
 * PA10 RX, 8N1, no flow control).  Register-level, no allocation; every
 * call is bounded.
 *
 * Receive: the RXNE interrupt moves each byte into a static ring
 * (byte_ring.h); usart_read takes them in order.  A byte lost in hardware
 * (overrun) or to a full ring, or received with a framing, noise or
 * parity error, is counted and dropped.
 *
 * Transmit: usart_write queues a whole message or nothing.  The main loop
 * starts the transmission itself (it writes DR while TXE is set) and the
 * TXE interrupt carries on until the ring is empty.  Starting it by hand
 * costs a byte or two on silicon and is what makes it work on QEMU's
 * model (7.2), which sends every byte synchronously, keeps TXE set and
 * raises no TXE interrupt.  The main loop's part masks only the USART1
 * interrupt, for the length of the copy.
 */
#ifndef USART_H
#define USART_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint32_t rx_overruns;      /* ORE: a byte lost in hardware, the interrupt came too late */
    uint32_t rx_errors;        /* framing, noise or parity error: the byte dropped */
    uint32_t rx_ring_full;     /* the loop fell behind: the byte dropped */
    uint32_t tx_ring_full;     /* a message refused: the ring had no room for it */
} usart_counts_t;

/* Pins, clock, baud rate (from the APB2 clock pclk_hz), receiver and its interrupt on. */
void usart_init(uint32_t pclk_hz, uint32_t baud);

/* Take the oldest received byte; false when none is waiting. */
bool usart_read(uint8_t *byte);

/* true while received bytes wait (the loop must not sleep then). */
bool usart_rx_waiting(void);

/* Queue all n bytes and start sending them; false (counted, nothing queued) when they do not fit. */
bool usart_write(const uint8_t *bytes, uint32_t n);

/* The counters (a copy). */
usart_counts_t usart_counts(void);

/* Stop transmitting at once (fault handler): no further byte goes out.  No waiting. */
void usart_silence(void);

/* The interrupt handler (the vector table names it). */
void USART1_IRQHandler(void);

#endif
