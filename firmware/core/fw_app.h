/*
 * fw_app - the firmware's application: CAN frames in, CAN frames out,
 * around the controller (fw_ctl), with the supervisor's rules.
 *
 * Reactive and portable: the port calls fw_app_on_frame() for every frame
 * it receives and fw_app_poll() at least every millisecond, passing the
 * time; each call fills a caller-owned buffer with the frames to send.
 * Nothing here blocks, reads a clock or allocates.
 *
 * Frames handled (common/sf_msg_table.h):
 *   WING_SENSE  one controller step; answered by one CTRL_CMD carrying the
 *               same step number.  The step counter's advance d (1..15)
 *               is the sample period in nominal periods; d = 0 (the same
 *               step again) is answered without stepping; a larger jump
 *               re-synchronises with d = 1 and counts a sequence error.
 *   CTRL_MODE   mode and gains; held until its CTRL_AUTH, then applied
 *               only when the gains lie inside the configured bounds, else
 *               counted (rejected_cmds) and nothing changes.  Any
 *               authenticated CTRL_MODE re-arms from FAILSAFE.  An
 *               authenticated OFF is always applied, from any state, and
 *               its gains are ignored: turning the controller off must
 *               never be refused to the operator.
 *   CTRL_ADAPT  ADAPTIVE's schedule (K3_max, envelope hold), held and
 *               applied like CTRL_MODE's gains: only inside the bounds.
 *   CTRL_AUTH   the authenticator of the command held (fw_auth.h: MAC and
 *               freshness); nothing an operator sends acts without one.  A
 *               command whose authenticator does not come within
 *               FW_APP_AUTH_WAIT_US, or that another replaces first, is
 *               counted (rejected_cmds), as is an authenticator for none.
 *   other IDs   ignored and counted.
 * Sent: CTRL_CMD (per WING_SENSE; while the inputs are stale, every dt
 * until the failsafe fade reaches 0), and every telemetry period
 * CTRL_STATUS, CTRL_FAULTS, FW_PERF, ADAPT_STATUS, AUTH_STATUS and FW_HB.  FW_PERF reports what the port
 * measured (fw_app_note_step, fw_app_note_loop, fw_app_note_link_losses)
 * since the previous report.
 *
 * Supervisor: FAILSAFE (V fades to 0 within the configured time, then
 * stays 0 until a valid CTRL_MODE) is entered from an active mode when
 *   - no valid WING_SENSE arrived for stale_periods nominal periods, or
 *   - error_streak_max WING_SENSE frames in a row were bad (CRC, counter,
 *     DLC, range).
 * Counters are free-running (saturating here, wrapping at their width on
 * the bus).
 *
 * Work per call: bounded by one controller step, one unpack and one CMAC
 * (fw_auth: at most one a millisecond), or six packs;
 * a poll also runs the controller's slow work (fw_ctl_poll).
 */
#ifndef FW_APP_H
#define FW_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_auth.h"
#include "fw_ctl.h"
#include "sf_proto.h"

#define FW_APP_TX_MAX 7u /* a poll's CTRL_CMD and six telemetry frames */
#define FW_APP_AUTH_WAIT_US 100000u /* the longest a command waits for its CTRL_AUTH */

/* Frames for the port to send, in order. */
typedef struct {
    sf_frame_t frame[FW_APP_TX_MAX];
    uint8_t count;
} fw_app_tx_t;

typedef struct {
    fw_ctl_cfg_t ctl;
    uint8_t stale_periods;     /* 2..255 nominal periods without a valid WING_SENSE */
    uint8_t error_streak_max;  /* 1..255 bad WING_SENSE frames in a row */
    uint8_t sense_max_delta;   /* 1..15: WING_SENSE alive-counter advance accepted */
    uint32_t telemetry_us;     /* 10 000..10 000 000 us */
} fw_app_cfg_t;

typedef enum {
    FW_APP_OK = 0,
    FW_APP_ERR_ARG = -1,       /* NULL or a configuration value out of range */
} fw_app_status_t;

typedef struct {
    uint32_t crc_errors;       /* frames with a wrong CRC */
    uint32_t seq_errors;       /* repeated or jumped alive counters, step jumps */
    uint32_t format_errors;    /* WING_SENSE with a wrong DLC or a field out of range */
    uint32_t rejected_cmds;    /* commands not applied: DLC, range, gain bounds, never or wrongly authenticated */
    uint32_t stale_events;     /* FAILSAFE entries for stale input */
    uint32_t failsafe_entries; /* all FAILSAFE entries */
    uint32_t ignored_frames;   /* IDs the firmware does not take */
} fw_app_counts_t;

/* The load since the last FW_PERF, as the port measured it. */
typedef struct {
    uint32_t step_cycles_max, step_cycles_sum, steps;  /* control steps, in cycles of fw_port_cycles */
    uint32_t loop_us_max;                              /* longest main-loop turn */
    uint32_t link_losses;                              /* the transport's free-running count */
} fw_app_perf_t;

/* A command frame waiting for its authenticator. */
typedef struct {
    sf_frame_t frame;              /* as received: the MAC covers its eight bytes */
    uint32_t at_us;
    bool held;
} fw_app_pending_t;

typedef struct {
    fw_ctl_t ctl;
    fw_auth_t auth;
    fw_app_perf_t perf;
    fw_app_counts_t counts;
    fw_app_pending_t pending[2];   /* CTRL_MODE, CTRL_ADAPT: CTRL_AUTH.subject */
    sf_ctrl_mode_t mode_request;   /* the held frames, decoded */
    sf_ctrl_adapt_t adapt_request;
    sf_seq_t sense_seq, mode_seq, adapt_seq, auth_seq;
    uint8_t alive[SF_MSG_COUNT];   /* next alive counter of each message sent */
    uint32_t stale_us, telemetry_us, dt_us;
    uint8_t error_streak_max, error_streak;
    bool have_step;
    uint32_t last_step;            /* 0..4095 */
    uint32_t last_sense_us;        /* last valid WING_SENSE, or the arming time */
    uint32_t next_telemetry_us;
    uint32_t next_idle_cmd_us;     /* next CTRL_CMD while the inputs are stale */
    int32_t last_v_sent_uv;
    uint32_t last_poll_us, uptime_ms, uptime_rem_us;
} fw_app_t;

/* Check cfg, start in OFF with the default gains; the first telemetry is due at once. */
FW_CHECK_RESULT fw_app_status_t fw_app_init(fw_app_t *self, const fw_app_cfg_t *cfg, uint32_t now_us);

/*
 * Give the firmware its key (16 bytes; NULL leaves it unprovisioned: every
 * command refused) and the freshness reservation its non-volatile memory
 * holds (fw_auth.h).  The port calls this once, after fw_app_init and
 * before any frame; the key is expanded and may be wiped by the caller.
 */
void fw_app_provision(fw_app_t *self, const uint8_t *key, uint32_t durable);

/* A freshness reservation for the port to write durably (true, with its value), then to confirm. */
bool fw_app_reserve_due(const fw_app_t *self, uint32_t *value);
void fw_app_reserve_written(fw_app_t *self, uint32_t value);

/* Handle one received frame; tx is reset, then filled with the replies. */
void fw_app_on_frame(fw_app_t *self, const sf_frame_t *frame, uint32_t now_us, fw_app_tx_t *tx);

/* Time-driven work (stale input, failsafe commands, telemetry); tx as above. */
void fw_app_poll(fw_app_t *self, uint32_t now_us, fw_app_tx_t *tx);

/*
 * The controller's slow work a frame left (a new period's coefficient, the
 * limiter's damping, ADAPTIVE's gain: fw_ctl_poll), for the port to run as
 * soon as the frame's replies are out, so that the next control step finds
 * it done however soon that step comes.  A step that finds it pending does
 * it itself (the same output either way), at a cost past its budget:
 * frames that arrived back to back, with no poll between, put 623
 * instructions into the ELF's worst step in the loop.
 */
void fw_app_after_frame(fw_app_t *self);

/* The cost of one control step (a WING_SENSE handled), in the port's cycles. */
void fw_app_note_step(fw_app_t *self, uint32_t cycles);

/* One main-loop turn of turn_us. */
void fw_app_note_loop(fw_app_t *self, uint32_t turn_us);

/* The transport's free-running loss count, before each poll (FW_PERF reports the latest). */
void fw_app_note_link_losses(fw_app_t *self, uint32_t link_losses);

#endif
