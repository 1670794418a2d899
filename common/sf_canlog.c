#include "sf_canlog.h"

#include <ctype.h>
#include <string.h>

#define SF_CAN_SFF_MAX 0x7FFu
#define SF_CAN_EFF_MAX 0x1FFFFFFFu

int sf_canlog_write(FILE *out, int64_t sec, int32_t usec, const char *iface, const sf_frame_t *frame)
{
    if (out == NULL || iface == NULL || frame == NULL || frame->dlc > SF_DLC || usec < 0 ||
        usec > 999999 || frame->id > SF_CAN_EFF_MAX) {
        return -1;
    }
    const int id_digits = (frame->id > SF_CAN_SFF_MAX) ? 8 : 3;
    fprintf(out, "(%lld.%06ld) %s %0*X#", (long long)sec, (long)usec, iface, id_digits,
            (unsigned)frame->id);
    for (unsigned i = 0; i < frame->dlc; i++) {
        fprintf(out, "%02X", frame->data[i]);
    }
    fputc('\n', out);
    return ferror(out) ? -1 : 0;
}

static int sf_hex_value(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    c = (char)toupper((unsigned char)c);
    return (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
}

int sf_canlog_parse(const char *line, int64_t *sec, int32_t *usec, char iface[SF_CANLOG_IFNAME_MAX],
                    sf_frame_t *frame)
{
    if (line == NULL || sec == NULL || usec == NULL || iface == NULL || frame == NULL) {
        return -1;
    }
    const char *p = line;
    if (*p++ != '(') {
        return -1;
    }
    int64_t s = 0;
    int digits = 0;
    while (isdigit((unsigned char)*p) && digits < 18) {
        s = s * 10 + (*p++ - '0');
        digits++;
    }
    if (digits == 0 || *p++ != '.') {
        return -1;
    }
    int32_t us = 0;
    for (int i = 0; i < 6; i++) {
        if (!isdigit((unsigned char)*p)) {
            return -1;
        }
        us = us * 10 + (*p++ - '0');
    }
    if (*p++ != ')' || *p++ != ' ') {
        return -1;
    }
    char name[SF_CANLOG_IFNAME_MAX];
    size_t n = 0;
    while (*p != ' ' && *p != '\0' && n < SF_CANLOG_IFNAME_MAX - 1u) {
        name[n++] = *p++;
    }
    name[n] = '\0';
    if (n == 0 || *p++ != ' ') {
        return -1;
    }
    const char *id_start = p;
    uint32_t id = 0;
    while (sf_hex_value(*p) >= 0 && p - id_start < 8) {
        id = (id << 4) | (uint32_t)sf_hex_value(*p++);
    }
    const long id_len = (long)(p - id_start);
    if ((id_len != 3 && id_len != 8) || *p++ != '#' || id > SF_CAN_EFF_MAX) {
        return -1;
    }
    sf_frame_t f = {.id = id, .dlc = 0, .data = {0}};
    while (sf_hex_value(p[0]) >= 0 && sf_hex_value(p[1]) >= 0) {
        if (f.dlc >= SF_DLC) {
            return -1;
        }
        f.data[f.dlc++] = (uint8_t)((sf_hex_value(p[0]) << 4) | sf_hex_value(p[1]));
        p += 2;
    }
    if (*p == '\r') {
        p++;
    }
    if (*p != '\n' && *p != '\0') {
        return -1;
    }
    *sec = s;
    *usec = us;
    memcpy(iface, name, n + 1u);
    *frame = f;
    return 0;
}
