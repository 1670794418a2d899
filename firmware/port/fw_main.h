/*
 * fw_main - the firmware's loop, on any port: receive with a timeout of at
 * most one poll period, hand every frame to fw_app, poll fw_app every
 * millisecond, send what it returns.
 */
#ifndef FW_MAIN_H
#define FW_MAIN_H

#include <stdint.h>

#include "fw_app.h"

#define FW_MAIN_POLL_US 1000u

typedef struct {
    uint32_t frames_in;
    uint32_t frames_out;
    uint32_t send_errors;   /* frames the port could not queue */
    uint32_t recv_errors;
} fw_main_counts_t;

/*
 * Run until fw_port_stop_requested(); returns 0, or -1 when cfg is rejected.
 * `app` and `counts` are the caller's (static storage on a board).
 */
int fw_main_run(fw_app_t *app, fw_main_counts_t *counts);

#endif
