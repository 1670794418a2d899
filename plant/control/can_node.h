/*
 * can_node - the plant on a SocketCAN bus: once a step, the mode-2 sample
 * out as WING_SENSE and V back from the controller's CTRL_CMD.
 *
 * The same seam as the built-in controller (refctl_step): the sample of
 * step k in, V for step k+1 out.  CiA 301 SYNC semantics: WING_SENSE k is
 * the SYNC, the CTRL_CMD that names step k applies to the next step.
 *
 * Two clocks:
 *   LOCKSTEP  after WING_SENSE k the plant waits for CTRL_CMD k at most
 *             timeout_ms; the run never hangs and its result does not
 *             depend on the machine's speed (tests, `make run`);
 *   REALTIME  step k starts at t0 + k dt on the wall clock; the command
 *             must arrive within deadline_us of the sensor frame (the rest
 *             of the period is the plant's own step).  A sensor frame sent
 *             more than a quarter period after its tick is a deadline miss;
 *             after a stall the plant catches up, and more than 10 periods
 *             behind it starts the schedule again (an overrun).
 * A command that does not come in time is counted (missing) and V holds
 * its last value or drops to 0 (on_miss).  A command for an earlier step is
 * late; a repeated alive counter is a duplicate; a wrong CRC, DLC or range
 * is bad: each is counted and ignored, except that a late command from
 * FAILSAFE still sets V (the firmware fades V out naming the last step it
 * saw, and the actuator must follow the fade).  PLANT_HB goes out every 100 ms of
 * simulated time.
 *
 * Operator holds (LOCKSTEP): at each of hold_steps, once the step's
 * command is in, the plant also waits (2 s at most, or timeout_ms when longer) for a CTRL_AUTH
 * on the bus (the end of the operator's command: the firmware acts on it),
 * the operator's answer to that step's WING_SENSE, before it
 * computes the next step.  The firmware then takes the mode change before
 * the next sample whatever the machines' speeds: without the hold a plant
 * that stepped faster than the operator reacted put a TRACKING activation 3
 * steps late, on another orbit than the reference's.
 *
 * Periods: PLANT_HB carries the plant's step; each FW_HB's sample period is
 * compared with it, and every one that differs is counted (a firmware
 * started at another period tracks the wrong frequency).
 *
 * Round trip: kernel receive time of CTRL_CMD k minus the time WING_SENSE k
 * was handed to the kernel, microseconds, kept for every answered step.
 */
#ifndef CAN_NODE_H
#define CAN_NODE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sf_socketcan.h"

typedef enum { CAN_NODE_LOCKSTEP = 0, CAN_NODE_REALTIME = 1 } can_node_clock_t;
typedef enum { CAN_NODE_MISS_HOLD = 0, CAN_NODE_MISS_ZERO = 1 } can_node_miss_t;

typedef struct {
    const char *iface;
    can_node_clock_t clock;
    can_node_miss_t on_miss;
    double dt_s;               /* the plant step */
    int timeout_ms;            /* LOCKSTEP: wait for a command at most this long (1..10000) */
    int deadline_us;           /* REALTIME: a command later than this after its sensor frame is missing */
    long steps;                /* the run's length, to size the round-trip record */
    const long *hold_steps;    /* LOCKSTEP: steps that wait for the operator's command (above); may be NULL */
    size_t n_hold;
} can_node_cfg_t;

typedef struct {
    unsigned long sensed;      /* WING_SENSE sent */
    unsigned long answered;    /* steps whose CTRL_CMD came in time */
    unsigned long missing;     /* steps without one: V held or zeroed */
    unsigned long late;        /* CTRL_CMD for an earlier step */
    unsigned long duplicates;  /* CTRL_CMD with a repeated alive counter */
    unsigned long bad;         /* CTRL_CMD with a wrong CRC, DLC or field */
    unsigned long saturated;   /* samples outside WING_SENSE's range (sent clamped) */
    unsigned long failsafe;    /* answered steps whose command came from FAILSAFE */
    unsigned long send_errors;
    unsigned long deadline_misses; /* REALTIME: sensor frames sent more than dt/4 after their tick */
    unsigned long overruns;    /* REALTIME: the schedule started again, more than 10 periods behind */
    double max_late_s;         /* REALTIME: the latest sensor frame, after its tick */
    double wall_s;             /* from the first exchange to the last */
    unsigned long held;        /* hold steps whose command came */
    unsigned long hold_timeouts; /* hold steps that went on without one */
    long fw_period_us;         /* the firmware's sample period, from its last FW_HB; -1 before one */
    unsigned long period_mismatches; /* FW_HB frames whose period is not the plant's step */
} can_node_stats_t;

typedef struct {
    can_node_cfg_t cfg;
    sf_sock_t sock;
    bool is_open;
    sf_seq_t cmd_seq;
    uint8_t alive_sense, alive_hb;
    double v;                  /* the V in force */
    double next_hb_s, last_t_s;
    int64_t t0_us, next_tick_us; /* REALTIME schedule, CLOCK_MONOTONIC */
    int64_t first_us, last_us;
    int32_t *rtt_us;           /* one per answered step */
    size_t n_rtt, rtt_cap;
    bool mode_seen;            /* an operator's CTRL_AUTH since the last WING_SENSE */
    can_node_stats_t stats;
} can_node_t;

/* Open the interface; 0, or -1 with the reason in err (nothing stays open). */
int can_node_open(can_node_t *node, const can_node_cfg_t *cfg, char *err, size_t err_size);

/*
 * Step `step` (>= 1) has been computed at simulated time t_s: send its
 * sample, wait for its command as the clock says, return the V for the
 * next step.  Never blocks longer than the timeout or the deadline.
 */
double can_node_exchange(can_node_t *node, long step, double t_s, double y2, double y2dot);

/* Round-trip percentile p in [0, 100] over the answered steps, microseconds; -1 without any. */
double can_node_rtt_percentile(const can_node_t *node, double p);

/* Tell the bus the plant stops (PLANT_HB STOPPING), close the socket, free the record. */
void can_node_close(can_node_t *node);

#endif
