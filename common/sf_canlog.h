/*
 * sf_canlog - CAN logs in can-utils' `candump -l` format, so that candump,
 * canplayer, log2asc and python-can read what we write (host tools only).
 *
 *   (1700000000.123456) vcan0 100#0102030405060708
 *
 * One frame a line: timestamp in seconds with exactly 6 decimals, interface
 * name, 3 hex digits of standard ID (8 for extended), '#', 2 hex digits a
 * data byte, upper case.
 */
#ifndef SF_CANLOG_H
#define SF_CANLOG_H

#include <stdint.h>
#include <stdio.h>

#include "sf_proto.h"

#define SF_CANLOG_IFNAME_MAX 16

/* Write one frame; 0 on success, -1 on a write error or a bad frame. */
int sf_canlog_write(FILE *out, int64_t sec, int32_t usec, const char *iface, const sf_frame_t *frame);

/*
 * Parse one log line (trailing newline allowed).  0 on success, -1 for a
 * line that is not a classic-CAN candump -l record; outputs untouched then.
 * iface receives at most SF_CANLOG_IFNAME_MAX-1 characters.
 */
int sf_canlog_parse(const char *line, int64_t *sec, int32_t *usec, char iface[SF_CANLOG_IFNAME_MAX],
                    sf_frame_t *frame);

#endif
