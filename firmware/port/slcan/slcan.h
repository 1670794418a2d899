/*
 * slcan - the firmware's end of a serial-line CAN link (Lawicel ASCII, as
 * Linux's slcan line discipline and slcand speak it), so a board without a
 * CAN transceiver (or QEMU's STM32F405, which models the USARTs and no
 * bxCAN) sits on a SocketCAN bus through `slcand`.  Pure logic: bytes in,
 * frames and replies out, no registers, no clock, no allocation; the
 * UART port (port/cortex-m/port_slcan.c) moves the bytes.
 *
 * The firmware plays the adapter and the node behind it: the link is its
 * bus.  Lines, each ended by '\r' (a '\n' before a line is skipped):
 *   tIIILDD..   standard data frame: 3 hex ID digits, DLC 0..8, 2 hex a byte
 *   TIIIIIIIILDD..  extended data frame; rIIIL / RIIIIIIIIL remote frames
 *               Frames are taken only while the channel is open; the
 *               firmware's protocol is standard data frames only, so
 *               extended and remote frames are acknowledged and not handed
 *               on (counted ignored: an extended ID 0x100 is not WING_SENSE).
 *   O / C       open / close the channel (C while closed, O while open: BEL)
 *   Sn / sXXYY  bit rate (preset 0..8 / BTR0 BTR1), only while closed;
 *               stored and otherwise meaningless: the link is the bus
 *   F  V  N     status flags (none), version, serial number
 * Replies as the Lawicel CANUSB gives them: '\r' for a command done, BEL
 * (0x07) for one refused or malformed, "z\r" / "Z\r" for a standard /
 * extended frame taken.  Frames out: "tIIIL" then the data, upper-case
 * hex, '\r'.  No timestamps (Z1 is refused).
 */
#ifndef SLCAN_H
#define SLCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "sf_proto.h"

/* 'T' + 8 ID digits + DLC + 16 data digits + '\r': the longest line */
#define SLCAN_LINE_MAX 27u
/* "tIIIL" + 16 data digits + '\r' */
#define SLCAN_FRAME_CHARS_MAX 22u
#define SLCAN_REPLY_MAX 6u

typedef struct {
    uint32_t frames;           /* standard data frames handed to the firmware */
    uint32_t ignored;          /* extended or remote frames, acknowledged, not ours */
    uint32_t closed_frames;    /* frames that arrived while the channel was closed (refused) */
    uint32_t refused;          /* well-formed commands the channel's state does not allow (O open, C closed, S open) */
    uint32_t bad_lines;        /* malformed, over-long or unknown lines (refused): corruption on the link */
} slcan_counts_t;

typedef struct {
    char line[SLCAN_LINE_MAX];
    uint8_t len;               /* characters in line */
    bool overlong;             /* the line outgrew the buffer: refused at its '\r' */
    bool open;                 /* the channel: frames flow only while open */
    uint8_t bitrate;           /* the last Sn preset, 0..8 (6: 500 kbit/s, slcand -s6) */
    slcan_counts_t counts;
} slcan_link_t;

typedef struct {
    uint8_t len;
    char text[SLCAN_REPLY_MAX];
} slcan_reply_t;

/* A closed channel at 500 kbit/s, nothing counted. */
void slcan_init(slcan_link_t *link);

/*
 * One received byte.  Returns true when it ended a standard data frame on
 * the open channel, which is then in *frame.  reply->len is set to the
 * number of bytes to send back (0 while a line is incomplete).
 */
bool slcan_rx(slcan_link_t *link, uint8_t byte, sf_frame_t *frame, slcan_reply_t *reply);

/* The line for one frame (standard ID, DLC 0..8) into out; returns its length. */
uint8_t slcan_encode(const sf_frame_t *frame, char out[SLCAN_FRAME_CHARS_MAX]);

#endif
