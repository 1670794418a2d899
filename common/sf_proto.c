/*
 * sf_proto.c - one generic engine driven by descriptor tables expanded from
 * sf_msg_table.h.  Bit fields are handled in a 64-bit little-endian word, so
 * no signal needs special casing at byte boundaries.
 */
#include "sf_proto.h"

#include <string.h>

#include "sf_crc8.h"

#define SF_SIGNALS_START_BIT 12u

/* Layout checks at compile time: every signal inside bits 12..63 and its
 * [min,max] representable in its raw width. */
#define SF_RAW_MAX(bits, sgn) ((sgn) ? ((1LL << ((bits) - 1)) - 1) : ((1LL << (bits)) - 1))
#define SF_RAW_MIN(bits, sgn) ((sgn) ? -(1LL << ((bits) - 1)) : 0LL)
#define SF_X_CHECK(type, field, dbc_name, start, bits, sgn, scale, exp, unit, min, max, comment)                     \
    _Static_assert((start) >= SF_SIGNALS_START_BIT && (start) + (bits) <= 64 && (bits) <= 32,     \
                   #field ": outside bits 12..63 or wider than 32 bits");                       \
    _Static_assert((scale) >= 1 && (min) <= (max), #field ": bad scale or range");              \
    _Static_assert((max) / (scale) <= SF_RAW_MAX(bits, sgn) &&                                   \
                       (min) / (scale) >= SF_RAW_MIN(bits, sgn),                                 \
                   #field ": range does not fit the raw width");
#define SF_X_MSG_CHECK(NAME, name, id, tx, rx, cycle, comment) \
    SF_SIGNALS_##NAME(SF_X_CHECK, sf_##name##_t)               \
    _Static_assert((id) <= 0x7FFu, #NAME ": not an 11-bit ID");
SF_MESSAGES(SF_X_MSG_CHECK)
#undef SF_X_MSG_CHECK
#undef SF_X_CHECK

/* Descriptor tables. */
#define SF_X_SIGNAL(type, field, dbc_name, start, bits, sgn, scale, exp, unit, min, max, comment)  \
    {#field, (uint16_t)offsetof(type, field), (uint8_t)(start), (uint8_t)(bits), (sgn) != 0, \
     (int32_t)(scale), (int8_t)(exp), (int32_t)(min), (int32_t)(max)},
#define SF_X_SIGNAL_TABLE(NAME, name, id, tx, rx, cycle, comment) \
    static const sf_signal_t sf_signals_##name[] = {SF_SIGNALS_##NAME(SF_X_SIGNAL, sf_##name##_t)};
SF_MESSAGES(SF_X_SIGNAL_TABLE)
#undef SF_X_SIGNAL_TABLE
#undef SF_X_SIGNAL

#define SF_X_DESC(NAME, name, id, tx, rx, cycle, comment)                              \
    {sf_signals_##name, (id), (uint8_t)(sizeof sf_signals_##name / sizeof(sf_signal_t)), \
     (uint8_t)sizeof(sf_##name##_t)},
static const sf_msg_desc_t sf_msgs[SF_MSG_COUNT] = {SF_MESSAGES(SF_X_DESC)};
#undef SF_X_DESC

#define SF_X_NAME(NAME, name, id, tx, rx, cycle, comment) #NAME,
static const char *const sf_msg_names[SF_MSG_COUNT] = {SF_MESSAGES(SF_X_NAME)};
#undef SF_X_NAME

sf_status_t sf_seq_init(sf_seq_t *seq, uint8_t max_delta)
{
    if (seq == NULL || max_delta < 1u || max_delta >= SF_ALIVE_MODULO) {
        return SF_ERR_ARG;
    }
    seq->max_delta = max_delta;
    seq->last_alive = 0u;
    seq->synced = false;
    seq->lost = 0u;
    return SF_OK;
}

const sf_msg_desc_t *sf_msg_desc(sf_msg_t msg)
{
    return ((unsigned)msg < (unsigned)SF_MSG_COUNT) ? &sf_msgs[msg] : NULL;
}

sf_msg_t sf_msg_from_id(uint32_t id)
{
    for (unsigned i = 0; i < (unsigned)SF_MSG_COUNT; i++) {
        if (sf_msgs[i].id == id) {
            return (sf_msg_t)i;
        }
    }
    return SF_MSG_COUNT;
}

uint32_t sf_msg_id(sf_msg_t msg)
{
    const sf_msg_desc_t *d = sf_msg_desc(msg);
    return (d != NULL) ? d->id : 0u;
}

const char *sf_msg_name(sf_msg_t msg)
{
    return ((unsigned)msg < (unsigned)SF_MSG_COUNT) ? sf_msg_names[msg] : "UNKNOWN";
}

const char *sf_status_name(sf_status_t status)
{
    switch (status) {
    case SF_OK: return "SF_OK";
    case SF_SATURATED: return "SF_SATURATED";
    case SF_ERR_ARG: return "SF_ERR_ARG";
    case SF_ERR_ID: return "SF_ERR_ID";
    case SF_ERR_DLC: return "SF_ERR_DLC";
    case SF_ERR_CRC: return "SF_ERR_CRC";
    case SF_ERR_REPEAT: return "SF_ERR_REPEAT";
    case SF_ERR_JUMP: return "SF_ERR_JUMP";
    case SF_ERR_RANGE: return "SF_ERR_RANGE";
    default: return "SF_ERR_UNKNOWN";
    }
}

uint8_t sf_frame_crc(uint32_t id, const uint8_t data[SF_DLC])
{
    const uint8_t id_bytes[2] = {(uint8_t)(id & 0xFFu), (uint8_t)((id >> 8) & 0xFFu)};
    uint8_t crc = sf_crc8_update(SF_CRC8_INIT, id_bytes, sizeof id_bytes);
    crc = sf_crc8_update(crc, &data[1], SF_DLC - 1u);
    return sf_crc8_final(crc);
}

static uint64_t sf_mask(uint8_t bits)
{
    return (bits >= 64u) ? UINT64_MAX : ((1ULL << bits) - 1u);
}

static int32_t sf_field_get(const void *values, uint16_t offset)
{
    int32_t v;
    memcpy(&v, (const uint8_t *)values + offset, sizeof v);
    return v;
}

static void sf_field_set(void *values, uint16_t offset, int32_t v)
{
    memcpy((uint8_t *)values + offset, &v, sizeof v);
}

/* Nearest multiple, ties away from zero.  In 32-bit unsigned magnitudes
 * (|v| + scale/2 <= 2^31 + 2^30 fits): a hardware UDIV on Cortex-M, where
 * a 64-bit divide would be a library call. */
static int64_t sf_round_div(int32_t v, int32_t scale)
{
    const uint32_t mag = (v >= 0) ? (uint32_t)v : (uint32_t)(-(int64_t)v);
    const uint32_t q = (mag + (uint32_t)scale / 2u) / (uint32_t)scale;
    return (v >= 0) ? (int64_t)q : -(int64_t)q;
}

sf_status_t sf_pack(sf_msg_t msg, const void *values, uint8_t alive, sf_frame_t *out)
{
    const sf_msg_desc_t *d = sf_msg_desc(msg);
    if (d == NULL || values == NULL || out == NULL) {
        return SF_ERR_ARG;
    }
    sf_status_t status = SF_OK;
    uint64_t word = (uint64_t)(alive & 0x0Fu) << 8;
    for (uint8_t i = 0; i < d->n_signals; i++) {
        const sf_signal_t *s = &d->signals[i];
        int32_t v = sf_field_get(values, s->offset);
        if (v < s->min) {
            v = s->min;
            status = SF_SATURATED;
        } else if (v > s->max) {
            v = s->max;
            status = SF_SATURATED;
        }
        const int64_t raw = sf_round_div(v, s->scale);
        word |= ((uint64_t)raw & sf_mask(s->bits)) << s->start_bit;
    }
    out->id = d->id;
    out->dlc = (uint8_t)SF_DLC;
    for (unsigned b = 0; b < SF_DLC; b++) {
        out->data[b] = (uint8_t)(word >> (8u * b));
    }
    out->data[0] = sf_frame_crc(d->id, out->data);
    return status;
}

/* Alive-counter check; see sf_unpack() for what happens to seq. */
static sf_status_t sf_seq_check(sf_seq_t *seq, uint8_t alive)
{
    if (!seq->synced) {
        seq->synced = true;
        seq->last_alive = alive;
        return SF_OK;
    }
    const uint8_t delta = (uint8_t)((alive - seq->last_alive) & 0x0Fu);
    if (delta == 0u) {
        return SF_ERR_REPEAT;
    }
    seq->last_alive = alive;
    if (delta > seq->max_delta) {
        return SF_ERR_JUMP;
    }
    const uint32_t lost = (uint32_t)delta - 1u;
    seq->lost = (seq->lost > UINT32_MAX - lost) ? UINT32_MAX : seq->lost + lost;
    return SF_OK;
}

sf_status_t sf_unpack(sf_msg_t msg, uint32_t id, const uint8_t *data, size_t dlc, sf_seq_t *seq,
                      void *values)
{
    const sf_msg_desc_t *d = sf_msg_desc(msg);
    if (d == NULL || seq == NULL || values == NULL || (data == NULL && dlc != 0u)) {
        return SF_ERR_ARG;
    }
    if (id != d->id) {
        return SF_ERR_ID;
    }
    if (dlc != SF_DLC) {
        return SF_ERR_DLC;
    }
    if (data[0] != sf_frame_crc(id, data)) {
        return SF_ERR_CRC;
    }
    uint64_t word = 0u;
    for (unsigned b = 0; b < SF_DLC; b++) {
        word |= (uint64_t)data[b] << (8u * b);
    }
    const sf_status_t seq_status = sf_seq_check(seq, (uint8_t)((word >> 8) & 0x0Fu));
    if (seq_status != SF_OK) {
        return seq_status;
    }

    /* Decode into a scratch copy so that a range error leaves values as is. */
    int32_t scratch[8];
    _Static_assert(sizeof scratch >= sizeof(sf_ctrl_mode_t), "scratch too small");
    if (d->struct_size > sizeof scratch) {
        return SF_ERR_ARG;
    }
    memcpy(scratch, values, d->struct_size);
    for (uint8_t i = 0; i < d->n_signals; i++) {
        const sf_signal_t *s = &d->signals[i];
        const uint64_t u = (word >> s->start_bit) & sf_mask(s->bits);
        int64_t raw = (int64_t)u;
        if (s->is_signed && ((u >> (s->bits - 1u)) & 1u) != 0u) {
            raw -= (int64_t)(1ULL << s->bits);
        }
        const int64_t v = raw * s->scale;
        if (v < s->min || v > s->max) {
            return SF_ERR_RANGE;
        }
        sf_field_set(scratch, s->offset, (int32_t)v);
    }
    memcpy(values, scratch, d->struct_size);
    return SF_OK;
}

sf_status_t sf_unpack_frame(sf_msg_t msg, const sf_frame_t *frame, sf_seq_t *seq, void *values)
{
    if (frame == NULL || frame->dlc > SF_DLC) {
        return (frame == NULL) ? SF_ERR_ARG : SF_ERR_DLC;
    }
    return sf_unpack(msg, frame->id, frame->data, frame->dlc, seq, values);
}
