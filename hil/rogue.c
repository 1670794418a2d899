/*
 * hil-rogue --can IFACE off | replay LOG | forge SECONDS [--rate FPS]:
 * a node on the bus without the operator's key (the attack scenario,
 * hil/scenarios/attack; firmware/README.md, the threat model).
 *
 *   off            one CTRL_MODE asking for OFF, with a right CRC and a
 *                  fresh alive counter and no authenticator: what any node
 *                  (or sfop without --key) can send.
 *   replay LOG     every CTRL_MODE, CTRL_ADAPT and CTRL_AUTH of LOG (candump
 *                  -l, as the harness records the bus: authentic commands
 *                  heard earlier in the run) sent again as recorded, in
 *                  order.
 *   forge SECONDS  for SECONDS, pairs of a CTRL_MODE OFF (fresh CRC and
 *                  alive counter) and a CTRL_AUTH naming it with the next
 *                  freshness values and a random MAC, at FPS frames a second
 *                  (4000 by default: a 500 kbit/s bus's worth of 8-byte
 *                  frames).
 *
 * Prints "rogue: ACTION commands=N authenticators=N send_errors=N": every
 * frame it put on the bus, for the verdict to find counted by cause in the
 * firmware.  Exit 0, 1 when the bus or LOG cannot be used, 2 on bad usage.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>

#include "sf_canlog.h"
#include "sf_proto.h"
#include "sf_socketcan.h"

#define ROGUE_LINE_MAX 256

typedef struct {
    unsigned long commands, authenticators, send_errors;
} rogue_counts_t;

static int usage(const char *why)
{
    fprintf(stderr, "hil-rogue: %s\nusage: hil-rogue --can IFACE off | replay LOG | forge SECONDS [--rate FPS]\n",
            why);
    return 2;
}

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void put(sf_sock_t *sock, const sf_frame_t *frame, rogue_counts_t *c)
{
    if (sf_sock_send(sock, frame) != SF_SOCK_OK) {
        c->send_errors++;
    } else if (frame->id == SF_ID_CTRL_AUTH) {
        c->authenticators++;
    } else {
        c->commands++;
    }
}

/* An OFF command as any node can make it. */
static sf_frame_t off_frame(uint8_t alive)
{
    const sf_ctrl_mode_t off = {.mode = SF_MODE_OFF};
    sf_frame_t frame = {0};
    if (sf_ctrl_mode_pack(&off, alive, &frame) != SF_OK) {
        frame.dlc = 0; /* cannot happen for OFF; a frame the firmware counts as malformed if it did */
    }
    return frame;
}

static int replay(sf_sock_t *sock, const char *path, rogue_counts_t *c)
{
    FILE *log = fopen(path, "r");
    if (log == NULL) {
        perror(path);
        return 1;
    }
    char line[ROGUE_LINE_MAX];
    for (long lines = 0; lines < 100000000L && fgets(line, sizeof line, log) != NULL; lines++) {
        int64_t sec;
        int32_t usec;
        char name[SF_CANLOG_IFNAME_MAX];
        sf_frame_t frame;
        if (sf_canlog_parse(line, &sec, &usec, name, &frame) == 0 &&
            (frame.id == SF_ID_CTRL_MODE || frame.id == SF_ID_CTRL_ADAPT || frame.id == SF_ID_CTRL_AUTH)) {
            put(sock, &frame, c);
        }
    }
    fclose(log);
    return 0;
}

static int forge(sf_sock_t *sock, double seconds, double rate, rogue_counts_t *c)
{
    const double start = mono_s(), period = 2.0 / rate; /* a pair of frames each period */
    uint8_t alive = (uint8_t)((unsigned long)(start * 1e3) % 16u);
    uint32_t freshness = 1u;
    for (unsigned long n = 0; n < 100000000UL && mono_s() - start < seconds; n++) {
        const sf_frame_t command = off_frame(alive);
        uint32_t mac = 0;
        if (getrandom(&mac, sizeof mac, 0) != (ssize_t)sizeof mac) {
            mac = (uint32_t)rand();
        }
        const sf_ctrl_auth_t auth = {.subject = 0, .fresh_low = (int32_t)(freshness & 0xffffu),
                                     .mac_hi = (int32_t)(mac >> 16), .mac_lo = (int32_t)(mac & 0xffffu)};
        sf_frame_t frame = {0};
        if (sf_ctrl_auth_pack(&auth, alive, &frame) != SF_OK) {
            frame.dlc = 0; /* every field is in range: cannot happen */
        }
        put(sock, &command, c);
        put(sock, &frame, c);
        alive = (uint8_t)((alive + 1u) % 16u);
        freshness++;
        const double wait = start + (double)(n + 1) * period - mono_s();
        if (wait > 0.0) {
            const struct timespec pause = {.tv_sec = 0, .tv_nsec = (long)(wait * 1e9)};
            nanosleep(&pause, NULL);
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *iface = NULL, *action = NULL, *arg = NULL;
    double rate = 4000.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--can") == 0 && i + 1 < argc) {
            iface = argv[++i];
        } else if (strcmp(argv[i], "--rate") == 0 && i + 1 < argc) {
            char *end = NULL;
            rate = strtod(argv[++i], &end);
            if (end == argv[i] || *end != '\0' || !(rate >= 2.0 && rate <= 100000.0)) {
                return usage("--rate takes 2 to 100000 frames a second");
            }
        } else if (action == NULL && argv[i][0] != '-') {
            action = argv[i];
        } else if (arg == NULL && argv[i][0] != '-') {
            arg = argv[i];
        } else {
            return usage("unknown or incomplete option");
        }
    }
    const bool known = action != NULL && ((strcmp(action, "off") == 0 && arg == NULL) ||
                                          (strcmp(action, "replay") == 0 && arg != NULL) ||
                                          (strcmp(action, "forge") == 0 && arg != NULL));
    if (iface == NULL || !known) {
        return usage("--can IFACE and one of off, replay LOG, forge SECONDS");
    }
    double seconds = 0.0;
    if (strcmp(action, "forge") == 0) {
        char *end = NULL;
        seconds = strtod(arg, &end);
        if (end == arg || *end != '\0' || !(seconds > 0.0 && seconds <= 600.0)) {
            return usage("forge takes 0 to 600 seconds");
        }
    }
    sf_sock_t sock;
    const sf_sock_status_t opened = sf_sock_open(&sock, iface);
    if (opened != SF_SOCK_OK) {
        fprintf(stderr, "hil-rogue: cannot open %s: %s\n", iface, sf_sock_status_name(opened));
        return 1;
    }
    rogue_counts_t c = {0};
    int rc = 0;
    if (strcmp(action, "off") == 0) {
        const sf_frame_t frame = off_frame((uint8_t)((unsigned long)(mono_s() * 1e3) % 16u));
        put(&sock, &frame, &c);
    } else if (strcmp(action, "replay") == 0) {
        rc = replay(&sock, arg, &c);
    } else {
        rc = forge(&sock, seconds, rate, &c);
    }
    sf_sock_close(&sock);
    printf("rogue: %s commands=%lu authenticators=%lu send_errors=%lu\n", action, c.commands, c.authenticators,
           c.send_errors);
    return rc;
}
