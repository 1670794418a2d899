/*
 * fw_auth - the receiver of authenticated operator commands, in the manner
 * of AUTOSAR SecOC: a truncated AES-128-CMAC over the command and a
 * freshness value the receiver keeps whole, only its low bits on the wire.
 *
 * Authenticated data (common/sf_secoc.h, shared with the operator's tool):
 * the command's CAN ID (two bytes, big-endian), its eight data bytes as
 * sent, and the full 32-bit freshness value (big-endian); the MAC is the
 * first FW_AUTH_MAC_BYTES of the CMAC tag.
 *
 * Freshness.  `freshness` is the latest value accepted.  A command's value
 * is rebuilt from its low FW_AUTH_LOW_BITS: the candidate with those low
 * bits that is next above `freshness`.  It is taken only when it lies in
 * (freshness, freshness + FW_AUTH_WINDOW] (so up to WINDOW - 1 commands may
 * have been lost in between: that is the resynchronisation) and at or
 * below `durable`, the reservation the port has written to non-volatile
 * memory.  Every value up to `durable` counts as used after a reset: the
 * firmware boots with freshness = durable, so a command recorded before a
 * reset is stale after it, whenever the reset came.  A reservation
 * FW_AUTH_RESERVE ahead is asked for at boot and again once freshness is
 * half-way to it (fw_auth_reserve_due); until the port confirms the write
 * (fw_auth_reserve_written), no value past the old reservation is taken.
 * So the memory is written once per RESERVE / 2 commands and at each boot.
 * A replay of any of the last 65536 - WINDOW commands rebuilds to a value
 * past the window and is stale without a MAC computed; an older one has
 * a wrong MAC.
 *
 * Work: a check that passes the freshness rules costs one CMAC (one AES
 * block: the data is 14 bytes) and a constant-time comparison; at most one
 * is computed per FW_AUTH_VERIFY_US, so a flood of forged frames costs at
 * most one CMAC per that period.  Frames past the limit are counted and
 * dropped unverified.  No key (an unprovisioned board) refuses every
 * command.
 */
#ifndef FW_AUTH_H
#define FW_AUTH_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_cmac.h"
#include "sf_secoc.h"

#define FW_AUTH_MAC_BYTES SF_SECOC_MAC_BYTES
#define FW_AUTH_LOW_BITS SF_SECOC_LOW_BITS
#define FW_AUTH_WINDOW 1024u
#define FW_AUTH_RESERVE 4096u
#define FW_AUTH_FRESHNESS_MAX 0x7fffffffu /* AUTH_STATUS carries 31 bits: 68 years at one command a second */
#define FW_AUTH_VERIFY_US 1000u

typedef enum {
    FW_AUTH_ACCEPTED = 0,
    FW_AUTH_NO_KEY = 1,    /* unprovisioned: nothing is accepted */
    FW_AUTH_STALE = 2,     /* the freshness is not new, or past the window or the reservation */
    FW_AUTH_BAD_MAC = 3,
    FW_AUTH_LIMITED = 4,   /* a verification came sooner than FW_AUTH_VERIFY_US after the last */
} fw_auth_verdict_t;

typedef struct {
    uint32_t bad_mac, stale, limited;     /* saturating */
} fw_auth_counts_t;

typedef struct {
    fw_cmac_t cmac;
    fw_auth_counts_t counts;
    uint32_t freshness;        /* the latest accepted value, 0..FW_AUTH_FRESHNESS_MAX */
    uint32_t durable;          /* the reservation in non-volatile memory */
    uint32_t asked;            /* the reservation asked of the port (== durable when none is pending) */
    uint32_t last_verify_us;
    bool keyed, verified_once;
} fw_auth_t;

/*
 * key: 16 bytes, or NULL for an unprovisioned board; durable: the
 * reservation read from non-volatile memory (0 on a new board).  A
 * reservation past it is asked for at once.
 */
void fw_auth_init(fw_auth_t *self, const uint8_t *key, uint32_t durable);

/*
 * The verdict on command `data` (SF_DLC bytes of CAN ID data_id) with the
 * freshness' low bits and the MAC from its CTRL_AUTH.  On
 * FW_AUTH_ACCEPTED the freshness advances; every other verdict is counted
 * by its cause and changes nothing else.
 */
fw_auth_verdict_t fw_auth_check(fw_auth_t *self, uint32_t data_id, const uint8_t data[8], uint32_t fresh_low,
                                uint32_t mac, uint32_t now_us);

/* true with the value to write when a reservation is waiting for the port. */
bool fw_auth_reserve_due(const fw_auth_t *self, uint32_t *value);

/* The port wrote `value` durably (a value it was not asked for is ignored). */
void fw_auth_reserve_written(fw_auth_t *self, uint32_t value);

#endif
