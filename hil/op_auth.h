/*
 * op_auth - the operator's side of command authentication: the key, the
 * freshness counter and the signed send of a command (firmware/core/fw_auth.h
 * is the receiver).
 *
 * The key file is common/sf_keystore.h's (32 hex digits, mode 0600); the
 * counter lives in KEY.fresh beside it.  Each signed command takes the
 * next value above both the counter and the freshness the firmware last
 * reported (AUTH_STATUS, op_auth_seen): after either side restarted, or
 * after commands were lost, the next command is fresh again.  The counter
 * is written durably before the frames go out, so no value is ever used
 * twice, whatever stops the tool.  Two signed commands go out at least
 * OP_AUTH_SPACING_US apart: the firmware checks at most one MAC a
 * millisecond and drops what comes sooner (fw_auth.h).  The MAC is OpenSSL's AES-128-CMAC: an
 * implementation independent of the firmware's, so every command the
 * firmware takes checks one against the other.
 */
#ifndef OP_AUTH_H
#define OP_AUTH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sf_proto.h"
#include "sf_socketcan.h"

#define OP_AUTH_SPACING_US 2000

typedef struct {
    uint8_t key[16];
    double last_sent_s;    /* monotonic time of the last signed command, 0 before the first */
    char counter_path[4096];
    uint32_t counter;      /* the last freshness value used */
    uint32_t seen;         /* the largest the firmware reported */
} op_auth_t;

/* Read the key and its counter; 0, or -1 with a sentence in err. */
int op_auth_open(op_auth_t *self, const char *key_path, char *err, size_t err_len);

/* A frame from the bus: AUTH_STATUS's freshness is remembered. */
void op_auth_seen(op_auth_t *self, const sf_frame_t *frame);

/*
 * The command frame and its CTRL_AUTH, in that order, on sock; `used` is
 * the freshness value taken.  0, or -1 with err (the counter could not be
 * made durable, the MAC not computed, or a frame not sent).
 */
int op_auth_send(op_auth_t *self, sf_sock_t *sock, const sf_frame_t *command, uint32_t *used, char *err,
                 size_t err_len);

void op_auth_close(op_auth_t *self);

#endif
