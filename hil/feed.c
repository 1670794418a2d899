/*
 * hil-feed --can IFACE LOG [--timeout-ms N]: play a recorded run's inputs
 * into a firmware node and compare its answers with the recorded ones.
 *
 * Every WING_SENSE, CTRL_MODE, CTRL_ADAPT and CTRL_AUTH of LOG (candump -l, as hil/loop records
 * the bus) goes out on IFACE as recorded (CRC and alive counter as they
 * were), in the log's order, each WING_SENSE only once the node has
 * answered the previous one (at most --timeout-ms, 1000, each): the node
 * computes the recorded run's steps whatever its own speed.  Its CTRL_CMD
 * frames are then compared with LOG's, in order, all eight bytes (CRC and
 * alive counter included): the same firmware built for another target
 * must send the same bytes for the same inputs (hil/loop --firmware elf
 * replays the ELF's run into the Linux process).  Meaningful for runs
 * whose every sensor frame reached the node (no injected loss).
 *
 * Prints "feed: sense=N answers=N compared=N mismatches=N missing=N extra=N"
 * and the first mismatches; exit 0 when every recorded command was matched
 * exactly, 1 when not (or the bus or LOG cannot be used), 2 on bad usage.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_canlog.h"
#include "sf_lines.h"
#include "sf_proto.h"
#include "sf_socketcan.h"

#define FEED_LINE_MAX 256
#define FEED_SHOWN_MAX 5

typedef struct {
    sf_frame_t *frame;
    size_t count, cap;
} frames_t;

static int append(frames_t *list, const sf_frame_t *frame)
{
    if (list->count == list->cap) {
        const size_t cap = list->cap ? 2 * list->cap : 4096;
        sf_frame_t *grown = realloc(list->frame, cap * sizeof *grown);
        if (grown == NULL) {
            return -1;
        }
        list->frame = grown;
        list->cap = cap;
    }
    list->frame[list->count++] = *frame;
    return 0;
}

static int usage(const char *why)
{
    fprintf(stderr, "hil-feed: %s\nusage: hil-feed --can IFACE LOG [--timeout-ms N]\n", why);
    return 2;
}

/* The step a CTRL_CMD answers, or -1 when it does not decode. */
static long cmd_step(const sf_frame_t *frame)
{
    sf_seq_t seq = sf_seq_any();
    sf_ctrl_cmd_t cmd;
    return (sf_ctrl_cmd_unpack(frame, &seq, &cmd) == SF_OK) ? (long)cmd.step : -1L;
}

static long sense_step(const sf_frame_t *frame)
{
    sf_seq_t seq = sf_seq_any();
    sf_wing_sense_t sense;
    return (sf_wing_sense_unpack(frame, &seq, &sense) == SF_OK) ? (long)sense.step : -1L;
}

/* Wait for the node's CTRL_CMD for `step`, keeping every CTRL_CMD that arrives; -1 on a bus error. */
static int await_answer(sf_sock_t *sock, long step, int timeout_ms, frames_t *answers)
{
    for (int waited = 0; waited < timeout_ms; waited += 10) {
        sf_frame_t frame;
        const sf_sock_status_t st = sf_sock_recv(sock, &frame, 10, NULL, NULL);
        if (st == SF_SOCK_TIMEOUT) {
            continue;
        }
        if (st != SF_SOCK_OK || append(answers, &frame) != 0) {
            return -1;
        }
        if (cmd_step(&frame) == step) {
            return 0;
        }
    }
    return 0; /* no answer: counted as missing by the comparison */
}

static void show(const char *what, const sf_frame_t *f)
{
    fprintf(stderr, " %s", what);
    for (uint8_t i = 0; i < f->dlc; i++) {
        fprintf(stderr, " %02X", f->data[i]);
    }
}

int main(int argc, char **argv)
{
    const char *iface = NULL, *log_path = NULL;
    long timeout_ms = 1000;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--can") == 0 && i + 1 < argc) {
            iface = argv[++i];
        } else if (strcmp(argv[i], "--timeout-ms") == 0 && i + 1 < argc) {
            char *end = NULL;
            timeout_ms = strtol(argv[++i], &end, 10);
            if (end == NULL || *end != '\0' || timeout_ms < 10 || timeout_ms > 60000) {
                return usage("--timeout-ms takes 10..60000");
            }
        } else if (argv[i][0] != '-' && log_path == NULL) {
            log_path = argv[i];
        } else {
            return usage("unknown argument");
        }
    }
    if (iface == NULL || log_path == NULL) {
        return usage("IFACE and LOG are needed");
    }
    FILE *log = fopen(log_path, "r");
    if (log == NULL) {
        fprintf(stderr, "hil-feed: cannot read %s\n", log_path);
        return 1;
    }
    sf_sock_t sock;
    const uint32_t ids[] = {SF_ID_CTRL_CMD};
    if (sf_sock_open(&sock, iface) != SF_SOCK_OK || sf_sock_set_filter(&sock, ids, 1) != SF_SOCK_OK) {
        fprintf(stderr, "hil-feed: cannot open %s\n", iface);
        fclose(log);
        return 1;
    }
    frames_t recorded = {0}, answers = {0};
    long senses = 0;
    int rc = 0;
    char line[FEED_LINE_MAX], why[512];
    sf_lines_t lines;
    sf_lines_init(&lines, log, log_path, 0);
    int got = 1;
    while (rc == 0 && (got = sf_lines_next(&lines, line, sizeof line, why, sizeof why)) == 1) {
        int64_t sec;
        int32_t usec;
        char name[SF_CANLOG_IFNAME_MAX];
        sf_frame_t frame;
        if (sf_canlog_parse(line, &sec, &usec, name, &frame) != 0) {
            continue;
        }
        if (frame.id == SF_ID_CTRL_CMD) {
            rc = append(&recorded, &frame);
        } else if (frame.id == SF_ID_CTRL_MODE || frame.id == SF_ID_CTRL_ADAPT || frame.id == SF_ID_CTRL_AUTH) {
            rc = (sf_sock_send(&sock, &frame) == SF_SOCK_OK) ? 0 : -1;
        } else if (frame.id == SF_ID_WING_SENSE) {
            senses++;
            rc = (sf_sock_send(&sock, &frame) == SF_SOCK_OK) ? await_answer(&sock, sense_step(&frame), (int)timeout_ms,
                                                                              &answers)
                                                              : -1;
        }
    }
    fclose(log);
    sf_sock_close(&sock);
    if (got < 0 || rc != 0) {
        if (got < 0) {
            fprintf(stderr, "hil-feed: %s\n", why);
        } else {
            fprintf(stderr, "hil-feed: the bus failed after %ld sensor frames\n", senses);
        }
        free(recorded.frame);
        free(answers.frame);
        return 1;
    }
    const size_t n = (recorded.count < answers.count) ? recorded.count : answers.count;
    size_t mismatches = 0;
    for (size_t i = 0; i < n; i++) {
        const sf_frame_t *a = &recorded.frame[i], *b = &answers.frame[i];
        if (a->dlc != b->dlc || memcmp(a->data, b->data, a->dlc) != 0) {
            if (mismatches++ < FEED_SHOWN_MAX) {
                fprintf(stderr, "hil-feed: command %zu (step %ld):", i, cmd_step(a));
                show("recorded", a);
                show("| node", b);
                fputc('\n', stderr);
            }
        }
    }
    const size_t missing = recorded.count - n, extra = answers.count - n;
    printf("feed: sense=%ld answers=%zu compared=%zu mismatches=%zu missing=%zu extra=%zu\n", senses, answers.count, n,
           mismatches, missing, extra);
    free(recorded.frame);
    free(answers.frame);
    return (mismatches == 0 && missing == 0 && extra == 0 && n > 0) ? 0 : 1;
}
