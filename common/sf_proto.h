/*
 * sf_proto - pack and unpack the satflutter CAN messages (sf_msg_table.h).
 *
 * Integer-only, allocation-free, no libc beyond <string.h>: the firmware
 * links this file unchanged.  Every function is reentrant and ISR-safe, and
 * its work is bounded by the largest message (8 signals, 9 CRC bytes).
 *
 * Decoder invariants (tested, and fuzzed by `make check`; see README.md):
 *   - unpack reads at most dlc bytes of data, and none when dlc != 8;
 *   - on any status other than SF_OK the output struct is left untouched;
 *   - SF_OK is returned only when the ID, DLC, CRC and alive counter are
 *     right and every field lies inside its [min, max] from the table.
 */
#ifndef SF_PROTO_H
#define SF_PROTO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sf_msg_table.h"

#if defined(__GNUC__)
#define SF_CHECK_RESULT __attribute__((warn_unused_result))
#else
#define SF_CHECK_RESULT
#endif

#define SF_DLC 8u
#define SF_ALIVE_MODULO 16u

/* Message indices and CAN IDs: SF_MSG_WING_SENSE, SF_ID_WING_SENSE, ... */
#define SF_X_ENUM(NAME, name, id, tx, rx, cycle, comment) SF_MSG_##NAME,
typedef enum { SF_MESSAGES(SF_X_ENUM) SF_MSG_COUNT } sf_msg_t;
#undef SF_X_ENUM

#define SF_X_ID(NAME, name, id, tx, rx, cycle, comment) SF_ID_##NAME = id,
enum sf_msg_id { SF_MESSAGES(SF_X_ID) };
#undef SF_X_ID

/* One struct per message, one int32_t field per signal (units in the name). */
#define SF_X_FIELD(type, field, dbc_name, start, bits, sgn, scale, exp, unit, min, max, comment) int32_t field;
#define SF_X_STRUCT(NAME, name, id, tx, rx, cycle, comment) \
    typedef struct {                                        \
        SF_SIGNALS_##NAME(SF_X_FIELD, ~)                    \
    } sf_##name##_t;
SF_MESSAGES(SF_X_STRUCT)
#undef SF_X_STRUCT
#undef SF_X_FIELD

typedef enum {
    SF_OK = 0,
    SF_SATURATED = 1,      /* pack: a field was outside [min,max] and was clamped */
    SF_ERR_ARG = -1,       /* caller mistake: NULL pointer or unknown message */
    SF_ERR_ID = -2,        /* frame ID is not the message's ID */
    SF_ERR_DLC = -3,       /* DLC is not 8 */
    SF_ERR_CRC = -4,       /* CRC byte does not match */
    SF_ERR_REPEAT = -5,    /* alive counter equals the last accepted one */
    SF_ERR_JUMP = -6,      /* alive counter advanced by more than max_delta */
    SF_ERR_RANGE = -7,     /* a decoded field lies outside [min,max] */
} sf_status_t;

/* A classic CAN frame, independent of any OS or driver. */
typedef struct {
    uint32_t id;              /* 11-bit standard identifier */
    uint8_t dlc;              /* 0..8 */
    uint8_t data[SF_DLC];
} sf_frame_t;

/*
 * Receiver-side sequence state of one message stream (caller-owned).
 * max_delta: the largest alive-counter advance accepted (1 = no frame may be
 * lost; AUTOSAR E2E's MaxDeltaCounter).  lost counts frames skipped inside
 * that window.  The first frame after sf_seq_init() is accepted as is.
 */
typedef struct {
    uint8_t max_delta;        /* 1..15 */
    uint8_t last_alive;       /* 0..15, valid when synced */
    bool synced;
    uint32_t lost;            /* frames lost inside max_delta, saturating */
} sf_seq_t;

/* Initialise a sequence state; SF_ERR_ARG when max_delta is not in 1..15. */
SF_CHECK_RESULT sf_status_t sf_seq_init(sf_seq_t *seq, uint8_t max_delta);

/* A fresh state that takes any advance but a repeat: for reading logs frame by frame, not as a stream. */
sf_seq_t sf_seq_any(void);

/*
 * Pack `values` (pointer to the message's sf_<name>_t) into `out` with the
 * given alive counter (taken modulo 16).  Fields outside [min,max] are
 * saturated and SF_SATURATED is returned (the frame is still valid);
 * fields are rounded to the nearest multiple of their scale.
 */
SF_CHECK_RESULT sf_status_t sf_pack(sf_msg_t msg, const void *values, uint8_t alive, sf_frame_t *out);

/*
 * Check and decode one frame of message `msg`.  Checks, in order: ID, DLC,
 * CRC, alive counter against `seq`, then every field's range.  On SF_OK the
 * fields are written to `values`; on any error `values` is untouched.
 * `seq` changes only for a frame whose CRC is right: a repeat leaves it
 * as is, a jump re-synchronises it to the frame's counter (so the stream
 * recovers on the next frame), an accepted counter advances it.
 */
SF_CHECK_RESULT sf_status_t sf_unpack(sf_msg_t msg, uint32_t id, const uint8_t *data, size_t dlc,
                                      sf_seq_t *seq, void *values);

/* The same for a frame struct. */
SF_CHECK_RESULT sf_status_t sf_unpack_frame(sf_msg_t msg, const sf_frame_t *frame, sf_seq_t *seq,
                                            void *values);

/* The message with CAN ID `id`, or SF_MSG_COUNT when there is none. */
sf_msg_t sf_msg_from_id(uint32_t id);

/* CAN ID of a message (0 for an unknown one). */
uint32_t sf_msg_id(sf_msg_t msg);

/* Printable names: "WING_SENSE", "SF_ERR_CRC", ...; never NULL. */
const char *sf_msg_name(sf_msg_t msg);
const char *sf_status_name(sf_status_t status);

/* The CRC a frame must carry in byte 0 (over the ID and bytes 1..7). */
uint8_t sf_frame_crc(uint32_t id, const uint8_t data[SF_DLC]);

/*
 * Typed forms, one pair per message (what the firmware calls: the message
 * is known at compile time, so no dispatch):
 *   sf_wing_sense_pack(&msg, alive, &frame), sf_wing_sense_unpack(&frame, &seq, &msg), ...
 * Same checks and results as sf_pack / sf_unpack_frame.
 */
#define SF_X_TYPED(NAME, name, id, tx, rx, cycle, comment)                                              \
    SF_CHECK_RESULT sf_status_t sf_##name##_pack(const sf_##name##_t *m, uint8_t alive, sf_frame_t *out); \
    SF_CHECK_RESULT sf_status_t sf_##name##_unpack(const sf_frame_t *frame, sf_seq_t *seq, sf_##name##_t *m);
SF_MESSAGES(SF_X_TYPED)
#undef SF_X_TYPED

/* Description of one signal, for generic tools (DBC writer, tests, fuzzer). */
typedef struct {
    const char *name;
    uint16_t offset;          /* of the int32_t field in the message struct */
    uint8_t start_bit;        /* 12..63 */
    uint8_t bits;             /* 1..32 */
    bool is_signed;
    int32_t scale;            /* field units per raw LSB, >= 1 */
    int8_t unit_exp;          /* field unit = 10^unit_exp SI unit */
    int32_t min;              /* field units */
    int32_t max;
} sf_signal_t;

typedef struct {
    const sf_signal_t *signals;
    uint32_t id;
    uint8_t n_signals;
    uint8_t struct_size;      /* bytes */
} sf_msg_desc_t;

/* The descriptor of a message, or NULL for an unknown one. */
const sf_msg_desc_t *sf_msg_desc(sf_msg_t msg);

#endif
