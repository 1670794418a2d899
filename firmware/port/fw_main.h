/*
 * fw_main - the firmware's loop, on any port: receive with a timeout of at
 * most one poll period, hand every frame to fw_app, poll fw_app every
 * millisecond, send what it returns.  Each control step runs between
 * fw_port_step_begin and _end (interrupts masked on a board) and is timed
 * with the port's cycle counter (less the counter's own cost), as is each
 * loop turn, for fw_app's FW_PERF.
 */
#ifndef FW_MAIN_H
#define FW_MAIN_H

#include <stdint.h>

#include "fw_app.h"

#define FW_MAIN_POLL_US 1000u
#define FW_MAIN_OVERHEAD_READS 8u

typedef struct {
    uint32_t frames_in;
    uint32_t frames_out;
    uint32_t send_errors;   /* frames the port could not queue */
    uint32_t recv_errors;
} fw_main_counts_t;

/*
 * Run until fw_port_stop_requested(); returns 0, or -1 when cfg is rejected.
 * `app`, `tx` (the frames of one call, five) and `counts` are the caller's
 * (static storage on a board, off the 512-byte stack).
 */
int fw_main_run(fw_app_t *app, fw_app_tx_t *tx, fw_main_counts_t *counts);

#endif
