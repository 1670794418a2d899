#include "slcan.h"

#include "fw_q31.h"

#define CHAR_CR '\r'
#define CHAR_LF '\n'
#define CHAR_BEL '\a'
#define STD_ID_DIGITS 3u
#define EXT_ID_DIGITS 8u
#define STD_ID_MAX 0x7FFu
#define EXT_ID_MAX 0x1FFFFFFFu
#define BITRATE_PRESET_MAX 8u
#define BITRATE_500K 6u

static const char HEX_UPPER[16] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};

void slcan_init(slcan_link_t *link)
{
    *link = (slcan_link_t){.bitrate = BITRATE_500K};
}

static int hex_value(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

/* digits hex characters of line from `at` into *value; false on a non-hex character */
static bool parse_hex(const char *line, uint8_t at, uint8_t digits, uint32_t *value)
{
    uint32_t v = 0u;
    for (uint8_t i = 0u; i < digits; i++) {
        const int d = hex_value(line[at + i]);
        if (d < 0) {
            return false;
        }
        v = (v << 4) | (uint32_t)d;
    }
    *value = v;
    return true;
}

static bool is_frame_line(char kind)
{
    switch (kind) {
    case 't':
    case 'T':
    case 'r':
    case 'R': return true;
    default: return false;
    }
}

static void reply_set(slcan_reply_t *reply, const char *text, uint8_t len)
{
    for (uint8_t i = 0u; i < len; i++) {
        reply->text[i] = text[i];
    }
    reply->len = len;
}

static void refuse(uint32_t *counter, slcan_reply_t *reply)
{
    fw_count_u32(counter);
    reply_set(reply, "\a", 1u);
}

/*
 * A frame line (t, T, r, R): the ID and DLC digits, then for data frames
 * exactly 2 * DLC data digits and nothing more.  Returns true for a
 * standard data frame, in *frame.
 */
static bool take_frame(slcan_link_t *link, sf_frame_t *frame, slcan_reply_t *reply)
{
    const char kind = link->line[0];
    const bool extended = (kind == 'T' || kind == 'R');
    const bool remote = (kind == 'r' || kind == 'R');
    const uint8_t id_digits = extended ? EXT_ID_DIGITS : STD_ID_DIGITS;
    uint32_t id, dlc;
    if (link->len < 1u + id_digits + 1u || !parse_hex(link->line, 1u, id_digits, &id) ||
        id > (extended ? EXT_ID_MAX : STD_ID_MAX) || !parse_hex(link->line, (uint8_t)(1u + id_digits), 1u, &dlc) ||
        dlc > SF_DLC) {
        refuse(&link->counts.bad_lines, reply);
        return false;
    }
    const uint8_t data_at = (uint8_t)(1u + id_digits + 1u);
    const uint8_t data_digits = remote ? 0u : (uint8_t)(2u * dlc);
    if (link->len != data_at + data_digits) {
        refuse(&link->counts.bad_lines, reply);
        return false;
    }
    sf_frame_t f = {.id = id, .dlc = (uint8_t)dlc};
    for (uint8_t i = 0u; i < data_digits / 2u; i++) {
        uint32_t byte;
        if (!parse_hex(link->line, (uint8_t)(data_at + 2u * i), 2u, &byte)) {
            refuse(&link->counts.bad_lines, reply);
            return false;
        }
        f.data[i] = (uint8_t)byte;
    }
    if (!link->open) {
        refuse(&link->counts.closed_frames, reply);
        return false;
    }
    reply_set(reply, extended ? "Z\r" : "z\r", 2u);
    if (extended || remote) {
        fw_count_u32(&link->counts.ignored);
        return false;
    }
    fw_count_u32(&link->counts.frames);
    *frame = f;
    return true;
}

/* A command line: O, C, S, s, F, V, N. */
static void take_command(slcan_link_t *link, slcan_reply_t *reply)
{
    const char cmd = link->line[0];
    uint32_t value;
    bool done = false;
    bool allowed = true; /* in this channel state */
    if (cmd == 'O' && link->len == 1u) {
        allowed = !link->open;
        link->open = true;
        done = true;
    } else if (cmd == 'C' && link->len == 1u) {
        allowed = link->open;
        link->open = false;
        done = true;
    } else if (cmd == 'S' && link->len == 2u && parse_hex(link->line, 1u, 1u, &value) && value <= BITRATE_PRESET_MAX) {
        allowed = !link->open;
        link->bitrate = allowed ? (uint8_t)value : link->bitrate;
        done = true;
    } else if (cmd == 's' && link->len == 5u && parse_hex(link->line, 1u, 4u, &value)) {
        allowed = !link->open; /* BTR0/BTR1: accepted and meaningless, the link is the bus */
        done = true;
    } else if (cmd == 'F' && link->len == 1u) {
        reply_set(reply, "F00\r", 4u); /* no error flags: the link has no controller to fail */
        return;
    } else if (cmd == 'V' && link->len == 1u) {
        reply_set(reply, "V1010\r", 6u);
        return;
    } else if (cmd == 'N' && link->len == 1u) {
        reply_set(reply, "NSF01\r", 6u);
        return;
    } else {
        /* unknown or malformed */
    }
    if (done && allowed) {
        reply_set(reply, "\r", 1u);
    } else if (done) {
        refuse(&link->counts.refused, reply);
    } else {
        refuse(&link->counts.bad_lines, reply);
    }
}

bool slcan_rx(slcan_link_t *link, uint8_t byte, sf_frame_t *frame, slcan_reply_t *reply)
{
    reply->len = 0u;
    const char c = (char)byte;
    if (c != CHAR_CR) {
        if (c == CHAR_LF && link->len == 0u && !link->overlong) {
            return false;
        }
        if (link->len < SLCAN_LINE_MAX) {
            link->line[link->len] = c;
            link->len++;
        } else {
            link->overlong = true;
        }
        return false;
    }
    bool got_frame = false;
    if (link->overlong) {
        refuse(&link->counts.bad_lines, reply);
    } else if (link->len == 0u) {
        /* an empty line: nothing to do, nothing to say */
    } else if (is_frame_line(link->line[0])) {
        got_frame = take_frame(link, frame, reply);
    } else {
        take_command(link, reply);
    }
    link->len = 0u;
    link->overlong = false;
    return got_frame;
}

uint8_t slcan_encode(const sf_frame_t *frame, char out[SLCAN_FRAME_CHARS_MAX])
{
    uint8_t dlc = frame->dlc;
    if (dlc > SF_DLC) {
        dlc = (uint8_t)SF_DLC;
    }
    const uint32_t id = frame->id & STD_ID_MAX;
    out[0] = 't';
    out[1] = HEX_UPPER[(id >> 8) & 0xFu];
    out[2] = HEX_UPPER[(id >> 4) & 0xFu];
    out[3] = HEX_UPPER[id & 0xFu];
    out[4] = HEX_UPPER[dlc];
    for (uint8_t i = 0u; i < dlc; i++) {
        out[5u + 2u * i] = HEX_UPPER[frame->data[i] >> 4];
        out[6u + 2u * i] = HEX_UPPER[frame->data[i] & 0xFu];
    }
    const uint8_t n = (uint8_t)(5u + 2u * dlc);
    out[n] = CHAR_CR;
    return (uint8_t)(n + 1u);
}
