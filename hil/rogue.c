/*
 * hil-rogue --can IFACE off | replay LOG | forge SECONDS [--rate FPS] [--dt-us DT]:
 * a node on the bus without the operator's key (the attack scenario,
 * hil/scenarios/attack; firmware/README.md, the threat model).
 *
 *   off            one CTRL_MODE asking for OFF, with a right CRC and a
 *                  fresh alive counter and no authenticator: what any node
 *                  (or sfop without --key) can send.
 *   replay LOG     every CTRL_MODE, CTRL_ADAPT and CTRL_AUTH of LOG (candump
 *                  -l, as the harness records the bus: authentic commands
 *                  heard earlier in the run) sent again as recorded, in
 *                  order, at FPS.
 *   forge SECONDS  for SECONDS, pairs of a CTRL_MODE OFF (fresh CRC and
 *                  alive counter) and a CTRL_AUTH naming it with the next
 *                  freshness values and a random MAC, at FPS frames a second
 *                  (4000 by default: a 500 kbit/s bus's worth of 8-byte
 *                  frames).
 * With --dt-us DT the seconds and the rate are the flight's (the plant's
 * step DT): FPS x DT frames after each WING_SENSE heard (pacer_t says why).
 *
 * Prints "rogue: ACTION commands=N authenticators=N send_errors=N": every
 * frame it put on the bus, for the verdict to find counted by cause in the
 * firmware.  Exit 0, 1 when the bus or LOG cannot be used, 2 on bad usage.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>

#include "sf_canlog.h"
#include "sf_lines.h"
#include "sf_proto.h"
#include "sf_socketcan.h"

#define ROGUE_LINE_MAX 256

typedef struct {
    unsigned long commands, authenticators, send_errors;
} rogue_counts_t;

static int usage(const char *why)
{
    fprintf(stderr,
            "hil-rogue: %s\nusage: hil-rogue --can IFACE off | replay LOG | forge SECONDS [--rate FPS] [--dt-us DT]\n",
            why);
    return 2;
}

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/*
 * What keeps a rogue to a bus's rate: by the wall clock, or (dt_us > 0) by
 * the flight, rate x dt frames after each WING_SENSE heard.  A lockstep
 * bench's clock is the plant's steps, not the wall's, and a rogue paced by
 * the wall in a one-CPU guest would take the processor from the plant and
 * the firmware, which a node on a real bus cannot; a rogue that sent
 * faster than the bus carries would fill the kernel's queues and starve
 * the sensor stream, which on a real bus is arbitration's business (a
 * higher-priority flood that takes the whole bus starves WING_SENSE, and
 * the firmware fails safe: out of scope, firmware/README.md).
 */
typedef struct {
    sf_sock_t *sock;
    double rate, per_sense, credit, start_s;
    long dt_us, sent, senses_heard;
    bool ended;          /* the plant fell silent for 5 s */
} pacer_t;

static int pacer_init(pacer_t *p, sf_sock_t *sock, double rate, long dt_us)
{
    *p = (pacer_t){.sock = sock, .rate = rate, .dt_us = dt_us, .per_sense = rate * (double)dt_us * 1e-6,
                   .start_s = mono_s()};
    const uint32_t ids[] = {SF_ID_WING_SENSE};
    if (dt_us > 0 && sf_sock_set_filter(sock, ids, 1) != SF_SOCK_OK) {
        fprintf(stderr, "hil-rogue: cannot set the receive filter\n");
        return -1;
    }
    return 0;
}

/* Wait until one more frame may go out; false once the plant has stopped. */
static bool pace(pacer_t *p)
{
    if (p->dt_us == 0) {
        const double wait = p->start_s + (double)p->sent / p->rate - mono_s();
        if (wait > 0.0) {
            const struct timespec pause = {.tv_sec = (time_t)wait, .tv_nsec = (long)((wait - floor(wait)) * 1e9)};
            nanosleep(&pause, NULL);
        }
    }
    for (int waits = 0; p->dt_us > 0 && p->credit < 1.0 && !p->ended;) {
        sf_frame_t in;
        if (sf_sock_recv(p->sock, &in, 100, NULL, NULL) == SF_SOCK_OK) {
            p->credit += p->per_sense;
            p->senses_heard++;
            waits = 0;
        } else if (++waits >= 50) {
            p->ended = true;
        }
    }
    p->credit -= 1.0;
    p->sent++;
    return !p->ended;
}

/* The flight time a pacer has covered, s. */
static double paced_s(const pacer_t *p)
{
    return (p->dt_us > 0) ? (double)p->senses_heard * (double)p->dt_us * 1e-6 : mono_s() - p->start_s;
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

/* The commands and authenticators of LOG as it is now, at the pacer's rate. */
static int replay(pacer_t *p, const char *path, rogue_counts_t *c)
{
    FILE *log = fopen(path, "r");
    if (log == NULL) {
        perror(path);
        return 1;
    }
    char line[ROGUE_LINE_MAX], why[512];
    sf_lines_t lines;
    sf_lines_init(&lines, log, path, 0);
    int got;
    while ((got = sf_lines_next(&lines, line, sizeof line, why, sizeof why)) == 1) {
        int64_t sec;
        int32_t usec;
        char name[SF_CANLOG_IFNAME_MAX];
        sf_frame_t frame;
        if (sf_canlog_parse(line, &sec, &usec, name, &frame) == 0 &&
            (frame.id == SF_ID_CTRL_MODE || frame.id == SF_ID_CTRL_ADAPT || frame.id == SF_ID_CTRL_AUTH)) {
            if (!pace(p)) {
                break;
            }
            put(p->sock, &frame, c);
        }
    }
    fclose(log);
    if (got < 0) {
        fprintf(stderr, "hil-rogue: %s\n", why);
        return 1;
    }
    return 0;
}

/* For `seconds`, pairs of an OFF and an authenticator naming it with a random MAC, at the pacer's rate. */
static int forge(pacer_t *p, double seconds, rogue_counts_t *c)
{
    uint8_t alive = (uint8_t)((unsigned long)(mono_s() * 1e3) % 16u);
    uint32_t freshness = 1u;
    for (unsigned long n = 0; n < 100000000UL && paced_s(p) < seconds; n++) {
        const sf_frame_t command = off_frame(alive);
        uint32_t mac = 0;
        if (getrandom(&mac, sizeof mac, 0) != (ssize_t)sizeof mac) {
            mac = freshness * 0x9e3779b9u; /* no entropy: a MAC the firmware still cannot expect */
        }
        const sf_ctrl_auth_t auth = {.subject = 0, .fresh_low = (int32_t)(freshness & 0xffffu),
                                     .mac_hi = (int32_t)(mac >> 16), .mac_lo = (int32_t)(mac & 0xffffu)};
        sf_frame_t frame = {0};
        if (sf_ctrl_auth_pack(&auth, alive, &frame) != SF_OK) {
            frame.dlc = 0; /* every field is in range: cannot happen */
        }
        if (!pace(p)) {
            break;
        }
        put(p->sock, &command, c);
        if (!pace(p)) {
            break;
        }
        put(p->sock, &frame, c);
        alive = (uint8_t)((alive + 1u) % 16u);
        freshness++;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *iface = NULL, *action = NULL, *arg = NULL;
    double rate = 4000.0;
    long dt_us = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--can") == 0 && i + 1 < argc) {
            iface = argv[++i];
        } else if (strcmp(argv[i], "--rate") == 0 && i + 1 < argc) {
            char *end = NULL;
            rate = strtod(argv[++i], &end);
            if (end == argv[i] || *end != '\0' || !(rate >= 2.0 && rate <= 100000.0)) {
                return usage("--rate takes 2 to 100000 frames a second");
            }
        } else if (strcmp(argv[i], "--dt-us") == 0 && i + 1 < argc) {
            char *end = NULL;
            dt_us = strtol(argv[++i], &end, 10);
            if (end == argv[i] || *end != '\0' || dt_us < 100 || dt_us > 1000000) {
                return usage("--dt-us takes the plant's step, 100 to 1000000 us");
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
    } else {
        pacer_t pacer;
        rc = pacer_init(&pacer, &sock, rate, dt_us) != 0 ? 1
             : (strcmp(action, "replay") == 0) ? replay(&pacer, arg, &c)
                                               : forge(&pacer, seconds, &c);
    }
    sf_sock_close(&sock);
    printf("rogue: %s commands=%lu authenticators=%lu send_errors=%lu\n", action, c.commands, c.authenticators,
           c.send_errors);
    return rc;
}
