#include "can_node.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <time.h>

#define CAN_NODE_HB_PERIOD_S 0.1
#define CAN_NODE_STEP_MODULO 4096L
#define CAN_NODE_MAX_BEHIND 10 /* periods behind the wall clock before the schedule starts again */
/* A hold waits for the operator this long, whatever the command timeout: an operator on a loaded machine
 * took more than 100 ms to react once (make test beside two compilers: TRACKING landed 24 steps late) */
#define CAN_NODE_HOLD_WAIT_MS 2000

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* The clock the kernel stamps received frames with (SO_TIMESTAMP). */
static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void sleep_until_us(int64_t when_us)
{
    const struct timespec ts = {.tv_sec = (time_t)(when_us / 1000000), .tv_nsec = (long)(when_us % 1000000) * 1000};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        /* a signal (SIGINT ends the run after this step): sleep the rest */
    }
}

static void send_or_count(can_node_t *node, const sf_frame_t *frame)
{
    if (sf_sock_send(&node->sock, frame) != SF_SOCK_OK) {
        node->stats.send_errors++;
    }
}

int can_node_open(can_node_t *node, const can_node_cfg_t *cfg, char *err, size_t err_size)
{
    memset(node, 0, sizeof *node);
    if (cfg->iface == NULL || !(cfg->dt_s > 0.0) || cfg->timeout_ms < 1 || cfg->timeout_ms > 10000 ||
        cfg->deadline_us < 100 || cfg->steps < 1) {
        snprintf(err, err_size, "the CAN node needs an interface, dt > 0, a timeout of 1..10000 ms, a deadline "
                                ">= 100 us and the step count");
        return -1;
    }
    node->cfg = *cfg;
    node->rtt_cap = (size_t)cfg->steps;
    node->rtt_us = malloc(node->rtt_cap * sizeof *node->rtt_us);
    if (node->rtt_us == NULL) {
        snprintf(err, err_size, "out of memory for %zu round trips", node->rtt_cap);
        return -1;
    }
    const sf_sock_status_t opened = sf_sock_open(&node->sock, cfg->iface);
    if (opened != SF_SOCK_OK) {
        snprintf(err, err_size, "cannot open CAN interface %s: %s%s", cfg->iface, sf_sock_status_name(opened),
                 opened == SF_SOCK_ERR_IFACE ? " (is it up? hil/uml-run brings up vcan0 where the host has no CAN)"
                                             : "");
        free(node->rtt_us);
        node->rtt_us = NULL;
        return -1;
    }
    node->is_open = true;
    node->stats.fw_period_us = -1;
    const uint32_t ids[] = {SF_ID_CTRL_CMD, SF_ID_CTRL_MODE, SF_ID_CTRL_AUTH, SF_ID_FW_HB};
    /* every advance of the firmware's counter is taken (a restarted firmware starts anywhere); a repeat is a duplicate */
    if (sf_sock_set_filter(&node->sock, ids, 4) != SF_SOCK_OK || sf_seq_init(&node->cmd_seq, 15u) != SF_OK) {
        snprintf(err, err_size, "cannot set the receive filter on %s", cfg->iface);
        can_node_close(node);
        return -1;
    }
    return 0;
}

static void heartbeat(can_node_t *node, double t_s, int state)
{
    const sf_plant_hb_t hb = {.state = state, .uptime_ms = (int32_t)fmin(t_s * 1000.0, 2147483647.0),
                              .step_us = (int32_t)lround(fmin(node->cfg.dt_s * 1e6, 65535.0))};
    sf_frame_t frame;
    if (sf_plant_hb_pack(&hb, node->alive_hb++, &frame) >= SF_OK) {
        send_or_count(node, &frame);
    }
}

/* x in millionths, rounded, held inside int32 (pack then saturates it to the signal's range) */
static int32_t micro(double x)
{
    return (int32_t)lrint(fmax(-2e9, fmin(2e9, x * 1e6)));
}

/*
 * REALTIME: wait for this step's tick, t0 + k dt.  The schedule is absolute: after a stall the
 * steps run back to back until the plant is on time again (the guest's own timer wakes a sleeper
 * up to ~10 ms late now and then, hil/README.md), and only a plant more than CAN_NODE_MAX_BEHIND
 * periods behind starts the schedule again from now (an overrun: it cannot keep up).
 */
static void pace(can_node_t *node, long step)
{
    const int64_t now = mono_us();
    const int64_t dt_us = llround(node->cfg.dt_s * 1e6);
    if (step <= 1 || node->next_tick_us == 0) {
        node->next_tick_us = now;
        return;
    }
    node->next_tick_us += dt_us;
    if (now - node->next_tick_us > CAN_NODE_MAX_BEHIND * dt_us) {
        node->stats.overruns++;
        node->next_tick_us = now;
    } else if (now < node->next_tick_us) {
        sleep_until_us(node->next_tick_us);
    }
}

/* REALTIME: the sensor frame went out `late_us` after its tick; more than a quarter period is a miss. */
static void note_lateness(can_node_t *node, int64_t late_us)
{
    const double late_s = 1e-6 * (double)late_us;
    node->stats.max_late_s = fmax(node->stats.max_late_s, late_s);
    if (late_s > 0.25 * node->cfg.dt_s) {
        node->stats.deadline_misses++;
    }
}

/* 1 when `frame` is the command for `step` (V and the mode taken), 0 when it is something else (counted). */
static int take_command(can_node_t *node, const sf_frame_t *frame, long step, int64_t sent_us, int64_t rx_us)
{
    sf_ctrl_cmd_t cmd;
    const sf_status_t st = sf_ctrl_cmd_unpack(frame, &node->cmd_seq, &cmd);
    if (st == SF_ERR_REPEAT) {
        node->stats.duplicates++;
        return 0;
    }
    if (st != SF_OK) {
        node->stats.bad++;
        return 0;
    }
    const bool for_this_step = cmd.step == (int32_t)(step % CAN_NODE_STEP_MODULO);
    /* the firmware fading V out while its input is gone names the last step it saw: the actuator
     * follows the fade all the same */
    if (for_this_step || cmd.mode == SF_MODE_FAILSAFE) {
        node->v = 1e-6 * (double)cmd.v_uv;
    }
    if (!for_this_step) {
        node->stats.late++;
        return 0;
    }
    if (cmd.mode == SF_MODE_FAILSAFE) {
        node->stats.failsafe++;
    }
    if (node->n_rtt < node->rtt_cap) {
        node->rtt_us[node->n_rtt++] = (int32_t)((rx_us - sent_us > INT32_MAX) ? INT32_MAX : rx_us - sent_us);
    }
    return 1;
}

static bool is_hold(const can_node_t *node, long step)
{
    for (size_t i = 0; i < node->cfg.n_hold; i++) {
        if (node->cfg.hold_steps[i] == step) {
            return true;
        }
    }
    return false;
}

/*
 * A frame that is not a command for a step: an operator's (its command is complete once its CTRL_AUTH is on
 * the bus: the firmware acts then) or the firmware's heartbeat, whose period is checked against the step.
 */
static bool side_frame(can_node_t *node, const sf_frame_t *in)
{
    if (in->id == (uint32_t)SF_ID_CTRL_AUTH) {
        node->mode_seen = true; /* for a hold; the firmware judges the command */
    }
    sf_seq_t any = sf_seq_any();
    sf_fw_hb_t hb;
    if (in->id == (uint32_t)SF_ID_FW_HB && sf_fw_hb_unpack(in, &any, &hb) == SF_OK) {
        node->stats.fw_period_us = hb.period_us;
        node->stats.period_mismatches += (hb.period_us != llround(node->cfg.dt_s * 1e6));
    }
    return in->id == (uint32_t)SF_ID_CTRL_AUTH || in->id == (uint32_t)SF_ID_CTRL_MODE ||
           in->id == (uint32_t)SF_ID_FW_HB;
}

/* A hold step: the operator's command before the next step, within the hold's wait (or the command timeout,
 * when that is longer); commands meanwhile are late. */
static void wait_for_operator(can_node_t *node)
{
    const int wait_ms = (node->cfg.timeout_ms > CAN_NODE_HOLD_WAIT_MS) ? node->cfg.timeout_ms : CAN_NODE_HOLD_WAIT_MS;
    const int64_t give_up = mono_us() + (int64_t)wait_ms * 1000;
    /* bounded: every pass either takes a frame or ends at the deadline */
    for (int64_t now = mono_us(); !node->mode_seen && now < give_up; now = mono_us()) {
        sf_frame_t in;
        const sf_sock_status_t st = sf_sock_recv(&node->sock, &in, (int)((give_up - now + 999) / 1000), NULL, NULL);
        if (st == SF_SOCK_OK && side_frame(node, &in)) {
            continue;
        } else if (st == SF_SOCK_OK) {
            node->stats.late++; /* a second command for a step already answered */
        } else if (st != SF_SOCK_TIMEOUT) {
            node->stats.bad++;
        }
    }
    if (node->mode_seen) {
        node->stats.held++;
    } else {
        node->stats.hold_timeouts++;
    }
}

double can_node_exchange(can_node_t *node, long step, double t_s, double y2, double y2dot)
{
    if (node->cfg.clock == CAN_NODE_REALTIME) {
        pace(node, step);
    }
    node->last_t_s = t_s;
    if (t_s >= node->next_hb_s) {
        heartbeat(node, t_s, SF_NODE_RUNNING);
        node->next_hb_s = t_s + CAN_NODE_HB_PERIOD_S;
    }
    const sf_wing_sense_t sense = {
        .step = (int32_t)(step % CAN_NODE_STEP_MODULO),
        .y2_urad = micro(y2),
        .y2dot_urad_s = micro(y2dot),
    };
    sf_frame_t frame;
    const sf_status_t packed = sf_wing_sense_pack(&sense, node->alive_sense++, &frame);
    if (packed == SF_SATURATED) {
        node->stats.saturated++;
    }
    const int64_t sent_mono = mono_us(), sent_wall = wall_us();
    if (node->stats.sensed == 0) {
        node->first_us = sent_mono;
    }
    node->mode_seen = false;
    send_or_count(node, &frame);
    node->stats.sensed++;
    if (node->cfg.clock == CAN_NODE_REALTIME && step > 1) {
        note_lateness(node, sent_mono - node->next_tick_us);
    }

    const int64_t wait_us = (node->cfg.clock == CAN_NODE_REALTIME) ? node->cfg.deadline_us
                                                                   : (int64_t)node->cfg.timeout_ms * 1000;
    const int64_t give_up = sent_mono + wait_us;
    int answered = 0;
    /* bounded: every pass either takes a frame or ends at the deadline */
    for (int64_t now = sent_mono; !answered && now < give_up; now = mono_us()) {
        sf_frame_t in;
        int64_t sec = 0;
        int32_t usec = 0;
        const int timeout_ms = (int)((give_up - now + 999) / 1000);
        const sf_sock_status_t st = sf_sock_recv(&node->sock, &in, timeout_ms, &sec, &usec);
        if (st == SF_SOCK_OK && side_frame(node, &in)) {
            continue;
        } else if (st == SF_SOCK_OK) {
            answered = take_command(node, &in, step, sent_wall, sec * 1000000 + usec);
        } else if (st != SF_SOCK_TIMEOUT) {
            node->stats.bad++;
        }
    }
    if (node->cfg.clock == CAN_NODE_LOCKSTEP && is_hold(node, step)) {
        wait_for_operator(node);
    }
    if (answered) {
        node->stats.answered++;
    } else {
        node->stats.missing++;
        if (node->cfg.on_miss == CAN_NODE_MISS_ZERO) {
            node->v = 0.0;
        }
    }
    node->last_us = mono_us();
    node->stats.wall_s = 1e-6 * (double)(node->last_us - node->first_us);
    return node->v;
}

static int by_value(const void *a, const void *b)
{
    const int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
    return (x > y) - (x < y);
}

double can_node_rtt_percentile(const can_node_t *node, double p)
{
    if (node->n_rtt == 0 || !(p >= 0.0 && p <= 100.0)) {
        return -1.0;
    }
    int32_t *sorted = malloc(node->n_rtt * sizeof *sorted);
    if (sorted == NULL) {
        return -1.0;
    }
    memcpy(sorted, node->rtt_us, node->n_rtt * sizeof *sorted);
    qsort(sorted, node->n_rtt, sizeof *sorted, by_value);
    const size_t i = (size_t)llround(p / 100.0 * (double)(node->n_rtt - 1));
    const double value = sorted[i];
    free(sorted);
    return value;
}

void can_node_close(can_node_t *node)
{
    if (node->is_open) {
        heartbeat(node, node->last_t_s, SF_NODE_STOPPING);
        sf_sock_close(&node->sock);
        node->is_open = false;
    }
    free(node->rtt_us);
    node->rtt_us = NULL;
}
