#include "fw_app.h"

#include <stddef.h>
#include <string.h>

_Static_assert((int)FW_CTL_OFF == SF_MODE_OFF && (int)FW_CTL_FIXED == SF_MODE_FIXED &&
                   (int)FW_CTL_TRACKING == SF_MODE_TRACKING && (int)FW_CTL_FAILSAFE == SF_MODE_FAILSAFE &&
                   (int)FW_CTL_ADAPTIVE == SF_MODE_ADAPTIVE,
               "controller modes are the bus's modes");

#define FW_APP_STEP_MODULO 4096u
#define FW_APP_STEP_MAX_ADVANCE 15u
#define FW_APP_TELEMETRY_MIN_US 10000u
#define FW_APP_TELEMETRY_MAX_US 10000000u
#define FW_APP_F_MAX_MHZ 65535u
#define FW_APP_WC_MAX_MRAD_S 131070u
#define FW_APP_LOOP_MAX_US 25500u /* FW_PERF.loop_max saturates here */
#define FW_APP_SUBJECT_MODE 0
#define FW_APP_SUBJECT_ADAPT 1
_Static_assert((int)SF_ID_CTRL_ADAPT - (int)SF_ID_CTRL_MODE == FW_APP_SUBJECT_ADAPT,
               "CTRL_AUTH.subject is the command's CAN ID less CTRL_MODE's");

/* true once `deadline` is reached on the wrapping microsecond clock */
static bool due(uint32_t now_us, uint32_t deadline_us)
{
    return (now_us - deadline_us) < (UINT32_C(1) << 31);
}

fw_app_status_t fw_app_init(fw_app_t *self, const fw_app_cfg_t *cfg, uint32_t now_us)
{
    if (self == NULL || cfg == NULL || cfg->stale_periods < 2u || cfg->error_streak_max < 1u ||
        cfg->sense_max_delta < 1u || cfg->sense_max_delta > FW_APP_STEP_MAX_ADVANCE ||
        cfg->telemetry_us < FW_APP_TELEMETRY_MIN_US || cfg->telemetry_us > FW_APP_TELEMETRY_MAX_US ||
        !fw_ctl_cfg_valid(&cfg->ctl)) {
        return FW_APP_ERR_ARG;
    }
    (void)memset(self, 0, sizeof *self);
    /* none of these can fail on the configuration checked above: one check for all (&, not &&).
     * CTRL_MODE comes from an operator, whose frames may be far apart: any advance is accepted */
    const bool ctl_ready = fw_ctl_init(&self->ctl, &cfg->ctl) == FW_CTL_OK;
    const bool sense_ready = sf_seq_init(&self->sense_seq, cfg->sense_max_delta) == SF_OK;
    const bool mode_ready = sf_seq_init(&self->mode_seq, SF_ALIVE_MODULO - 1u) == SF_OK;
    const bool adapt_ready = sf_seq_init(&self->adapt_seq, SF_ALIVE_MODULO - 1u) == SF_OK;
    const bool auth_ready = sf_seq_init(&self->auth_seq, SF_ALIVE_MODULO - 1u) == SF_OK;
    if (!(ctl_ready & sense_ready & mode_ready & adapt_ready & auth_ready)) {
        return FW_APP_ERR_ARG;
    }
    fw_auth_init(&self->auth, NULL, 0u); /* unprovisioned until the port says otherwise */
    self->dt_us = cfg->ctl.tracker.dt_us;
    self->stale_us = (uint32_t)cfg->stale_periods * self->dt_us;
    self->telemetry_us = cfg->telemetry_us;
    self->error_streak_max = cfg->error_streak_max;
    self->last_sense_us = now_us;
    self->next_telemetry_us = now_us;
    self->next_idle_cmd_us = now_us;
    self->last_poll_us = now_us;
    return FW_APP_OK;
}

/* Count a frame packed into tx's next slot (status from sf_pack: a saturated
 * field still makes a valid frame; only a caller bug, SF_ERR_ARG, sends nothing). */
static void commit(fw_app_t *self, sf_msg_t msg, sf_status_t packed, fw_app_tx_t *tx)
{
    if (packed != SF_OK && packed != SF_SATURATED) {
        return;
    }
    self->alive[msg] = (uint8_t)((self->alive[msg] + 1u) % SF_ALIVE_MODULO);
    tx->count++;
}

static void send(fw_app_t *self, sf_msg_t msg, const void *values, fw_app_tx_t *tx)
{
    if (tx->count < FW_APP_TX_MAX) { /* always: no call queues more than FW_APP_TX_MAX frames */
        commit(self, msg, sf_pack(msg, values, self->alive[msg], &tx->frame[tx->count]), tx);
    }
}

static void send_cmd(fw_app_t *self, int32_t v_uv, fw_app_tx_t *tx)
{
    const sf_ctrl_cmd_t cmd = {
        .mode = (int32_t)self->ctl.mode,
        .step = (int32_t)self->last_step,
        .clamped = self->ctl.clamped ? 1 : 0,
        .v_uv = v_uv,
    };
    if (tx->count < FW_APP_TX_MAX) { /* the control step's one frame: typed, no dispatch */
        commit(self, SF_MSG_CTRL_CMD, sf_ctrl_cmd_pack(&cmd, self->alive[SF_MSG_CTRL_CMD], &tx->frame[tx->count]),
               tx);
    }
    self->last_v_sent_uv = v_uv;
}

static void enter_failsafe(fw_app_t *self, uint32_t now_us)
{
    if (fw_ctl_active(&self->ctl)) {
        fw_ctl_failsafe(&self->ctl, now_us);
        fw_count_u32(&self->counts.failsafe_entries);
        self->next_idle_cmd_us = now_us;
    }
}

static void on_bad_sense(fw_app_t *self, sf_status_t status, uint32_t now_us)
{
    if (status == SF_ERR_CRC) {
        fw_count_u32(&self->counts.crc_errors);
    } else if (status == SF_ERR_REPEAT || status == SF_ERR_JUMP) {
        fw_count_u32(&self->counts.seq_errors);
    } else {
        fw_count_u32(&self->counts.format_errors);
    }
    if (self->error_streak < UINT8_MAX) {
        self->error_streak++;
    }
    if (self->error_streak >= self->error_streak_max) {
        enter_failsafe(self, now_us);
    }
}

static void on_sense(fw_app_t *self, const sf_frame_t *frame, uint32_t now_us, fw_app_tx_t *tx)
{
    sf_wing_sense_t sense;
    const sf_status_t status = sf_wing_sense_unpack(frame, &self->sense_seq, &sense);
    if (status != SF_OK) {
        on_bad_sense(self, status, now_us);
        return;
    }
    self->error_streak = 0u;
    self->last_sense_us = now_us;
    const uint32_t step = (uint32_t)sense.step;
    uint32_t d = self->have_step ? (step - self->last_step) % FW_APP_STEP_MODULO : 1u;
    if (d > FW_APP_STEP_MAX_ADVANCE) {
        fw_count_u32(&self->counts.seq_errors);
        d = 1u; /* the plant restarted or many frames were lost: re-synchronise */
    }
    self->have_step = true;
    self->last_step = step;
    const int32_t v_uv = (d == 0u) ? fw_ctl_v_uv(&self->ctl)
                                   : fw_ctl_step(&self->ctl, sense.y2_urad, sense.y2dot_urad_s, d, now_us);
    send_cmd(self, v_uv, tx);
}

/* An operator frame's unpack status counted where it belongs; true when the frame is good. */
static bool operator_frame_ok(fw_app_t *self, sf_status_t status)
{
    if (status == SF_ERR_CRC) {
        fw_count_u32(&self->counts.crc_errors);
    } else if (status == SF_ERR_REPEAT || status == SF_ERR_JUMP) {
        fw_count_u32(&self->counts.seq_errors);
    } else if (status != SF_OK) {
        fw_count_u32(&self->counts.rejected_cmds);
    } else {
        return true;
    }
    return false;
}

/* A command frame that passed its CRC, counter and ranges waits for its CTRL_AUTH; one it replaces
 * before its authenticator came is a command refused (counted: every frame that changes nothing is). */
static void hold(fw_app_t *self, fw_app_pending_t *pending, const sf_frame_t *frame, uint32_t now_us)
{
    if (pending->held) {
        fw_count_u32(&self->counts.rejected_cmds);
    }
    pending->frame = *frame;
    pending->at_us = now_us;
    pending->held = true;
}

/* A held command whose authenticator has not come within FW_APP_AUTH_WAIT_US is dropped and counted. */
static void expire(fw_app_t *self, fw_app_pending_t *pending, uint32_t now_us)
{
    if (pending->held && (now_us - pending->at_us) > FW_APP_AUTH_WAIT_US) {
        pending->held = false;
        fw_count_u32(&self->counts.rejected_cmds);
    }
}

static void on_mode_frame(fw_app_t *self, const sf_frame_t *frame, uint32_t now_us)
{
    sf_ctrl_mode_t request;
    if (operator_frame_ok(self, sf_ctrl_mode_unpack(frame, &self->mode_seq, &request))) {
        self->mode_request = request;
        hold(self, &self->pending[FW_APP_SUBJECT_MODE], frame, now_us);
    }
}

static void on_adapt_frame(fw_app_t *self, const sf_frame_t *frame, uint32_t now_us)
{
    sf_ctrl_adapt_t request;
    if (operator_frame_ok(self, sf_ctrl_adapt_unpack(frame, &self->adapt_seq, &request))) {
        self->adapt_request = request;
        hold(self, &self->pending[FW_APP_SUBJECT_ADAPT], frame, now_us);
    }
}

static void apply_mode(fw_app_t *self, const sf_ctrl_mode_t *request, uint32_t now_us)
{
    const fw_ctl_gains_t gains = {
        .wc_fixed_mrad_s = (uint32_t)request->wc_fixed_mrad_s, /* the table bounds these to >= 0 */
        .mu_c_milli_s = (uint32_t)request->mu_c_milli_s,
        .k3_centi_rad = request->k3_centi_rad,
    };
    /* turning the controller off is accepted from any state, whatever gains come with it */
    const bool off = request->mode == SF_MODE_OFF;
    if (!off && fw_ctl_set_gains(&self->ctl, &gains) != FW_CTL_OK) {
        fw_count_u32(&self->counts.rejected_cmds);
        return;
    }
    const bool was_active = fw_ctl_active(&self->ctl);
    /* the table bounds mode to 0..4; set_mode refuses 3, FAILSAFE, which only the supervisor enters */
    if (fw_ctl_set_mode(&self->ctl, (fw_ctl_mode_t)request->mode, now_us) != FW_CTL_OK) {
        fw_count_u32(&self->counts.rejected_cmds);
        return;
    }
    if (!was_active) {
        self->last_sense_us = now_us; /* the stale clock starts at arming */
        self->error_streak = 0u;
    }
}

static void apply_adapt(fw_app_t *self, const sf_ctrl_adapt_t *request)
{
    const fw_ctl_adapt_t adapt = { /* the table bounds each field to its type's range (sf_msg_table.h) */
        .k3_max_centi_rad = (uint16_t)request->k3_max_centi_rad,
        .env_hold_ms = (uint16_t)request->env_hold_ms,
        .k3_release_pct = (uint8_t)request->k3_release_pct,
        .v_limit_pct = (uint8_t)request->v_limit_pct,
        .mu_limit_s = (uint8_t)request->mu_limit_s,
        .amp_damping_rad_s = (uint8_t)request->amp_damping_rad_s,
    };
    if (fw_ctl_set_adapt(&self->ctl, &adapt) != FW_CTL_OK) {
        fw_count_u32(&self->counts.rejected_cmds);
    }
}

/*
 * A CTRL_AUTH: the command it names is applied when it is held, no older
 * than FW_APP_AUTH_WAIT_US, and fw_auth takes the MAC and the freshness.
 * An authenticator for nothing (or for a command that waited too long),
 * or on an unprovisioned board, counts as a rejected command; fw_auth
 * counts its own causes.  A rejected authenticator leaves the command
 * held: the operator's own may follow.
 */
static void on_auth(fw_app_t *self, const sf_frame_t *frame, uint32_t now_us)
{
    sf_ctrl_auth_t auth;
    if (!operator_frame_ok(self, sf_ctrl_auth_unpack(frame, &self->auth_seq, &auth))) {
        return;
    }
    fw_app_pending_t *pending = &self->pending[auth.subject]; /* the table bounds subject to 0..1 */
    expire(self, pending, now_us);
    if (!pending->held) {
        fw_count_u32(&self->counts.rejected_cmds);
        return;
    }
    const uint32_t mac = (uint32_t)auth.mac_hi << 16 | (uint32_t)auth.mac_lo;
    const fw_auth_verdict_t verdict = fw_auth_check(&self->auth, pending->frame.id, pending->frame.data,
                                                    (uint32_t)auth.fresh_low, mac, now_us);
    if (verdict == FW_AUTH_NO_KEY) {
        fw_count_u32(&self->counts.rejected_cmds);
    }
    if (verdict != FW_AUTH_ACCEPTED) {
        return;
    }
    pending->held = false;
    if (auth.subject == FW_APP_SUBJECT_MODE) {
        apply_mode(self, &self->mode_request, now_us);
    } else {
        apply_adapt(self, &self->adapt_request);
    }
}

void fw_app_on_frame(fw_app_t *self, const sf_frame_t *frame, uint32_t now_us, fw_app_tx_t *tx)
{
    tx->count = 0u;
    if (frame->id == (uint32_t)SF_ID_WING_SENSE) {
        on_sense(self, frame, now_us, tx);
    } else if (frame->id == (uint32_t)SF_ID_CTRL_AUTH) {
        on_auth(self, frame, now_us);
    } else if (frame->id == (uint32_t)SF_ID_CTRL_MODE) {
        on_mode_frame(self, frame, now_us);
    } else if (frame->id == (uint32_t)SF_ID_CTRL_ADAPT) {
        on_adapt_frame(self, frame, now_us);
    } else {
        fw_count_u32(&self->counts.ignored_frames);
    }
}

static int32_t at_most(uint32_t value, uint32_t limit)
{
    const uint32_t bounded = (value > limit) ? limit : value;
    return (int32_t)bounded; /* limit <= INT32_MAX at every call */
}

/* A free-running counter as the bus carries it: modulo its field's width. */
static int32_t wrapped(uint32_t value, uint32_t modulo)
{
    const uint32_t low = value % modulo;
    return (int32_t)low;
}

FW_NOINLINE static void send_telemetry(fw_app_t *self, fw_app_tx_t *tx)
{
    const fw_app_counts_t *c = &self->counts;
    const sf_ctrl_status_t status = {
        .mode = (int32_t)self->ctl.mode,
        .f_flutter_mhz = at_most(fw_ctl_f_flutter_mhz(&self->ctl), FW_APP_F_MAX_MHZ),
        .wc_mrad_s = at_most(fw_ctl_wc_mrad_s(&self->ctl), FW_APP_WC_MAX_MRAD_S),
        .tracking_valid = fw_zc_valid(&self->ctl.zc) ? 1 : 0,
        .clamped = self->ctl.clamped ? 1 : 0,
        .failsafe_entries = wrapped(c->failsafe_entries, 64u),
        .band_rejects = wrapped(self->ctl.zc.rejected, 256u),
    };
    const sf_ctrl_faults_t faults = {
        .crc_errors = wrapped(c->crc_errors, 256u),
        .seq_errors = wrapped(c->seq_errors, 256u),
        .stale_events = wrapped(c->stale_events, 256u),
        .rejected_cmds = wrapped(c->rejected_cmds, 256u),
        .format_errors = wrapped(c->format_errors, 256u),
        .clamp_steps = wrapped(self->ctl.clamp_steps, 256u),
    };
    const fw_app_perf_t *p = &self->perf;
    const sf_fw_perf_t perf = {
        .step_cycles_max = at_most(p->step_cycles_max, UINT16_MAX),
        .step_cycles_mean = at_most((p->steps > 0u) ? p->step_cycles_sum / p->steps : 0u, UINT16_MAX),
        .loop_max_us = at_most(p->loop_us_max, FW_APP_LOOP_MAX_US),
        .link_losses = wrapped(p->link_losses, 256u),
    };
    const sf_adapt_status_t adapt = {
        .k3_centi_rad = fw_ctl_k3_centi_rad(&self->ctl),
        .envelope_urad = fw_ctl_envelope_urad(&self->ctl),
        .gain_updates = wrapped(self->ctl.gain_updates, 65536u),
    };
    const fw_auth_counts_t *a = &self->auth.counts;
    const sf_auth_status_t auth = {
        .freshness = (int32_t)self->auth.freshness, /* <= FW_AUTH_FRESHNESS_MAX = INT32_MAX */
        .bad_mac = wrapped(a->bad_mac, 128u),
        .stale = wrapped(a->stale, 128u),
        .limited = wrapped(a->limited, 128u),
    };
    const sf_fw_hb_t heartbeat = {
        .state = SF_NODE_RUNNING,
        .uptime_ms = at_most(self->uptime_ms, (uint32_t)INT32_MAX),
        .period_us = (int32_t)self->dt_us, /* the tracker's dt_us, a uint16_t */
    };
    send(self, SF_MSG_CTRL_STATUS, &status, tx);
    send(self, SF_MSG_CTRL_FAULTS, &faults, tx);
    send(self, SF_MSG_FW_PERF, &perf, tx);
    send(self, SF_MSG_ADAPT_STATUS, &adapt, tx);
    send(self, SF_MSG_AUTH_STATUS, &auth, tx);
    send(self, SF_MSG_FW_HB, &heartbeat, tx);
    self->perf = (fw_app_perf_t){.link_losses = p->link_losses}; /* a new window */
}

void fw_app_note_step(fw_app_t *self, uint32_t cycles)
{
    fw_app_perf_t *p = &self->perf;
    p->step_cycles_max = (cycles > p->step_cycles_max) ? cycles : p->step_cycles_max;
    p->step_cycles_sum = (cycles > UINT32_MAX - p->step_cycles_sum) ? UINT32_MAX : p->step_cycles_sum + cycles;
    fw_count_u32(&p->steps);
}

void fw_app_note_loop(fw_app_t *self, uint32_t turn_us)
{
    fw_app_perf_t *p = &self->perf;
    p->loop_us_max = (turn_us > p->loop_us_max) ? turn_us : p->loop_us_max;
}

void fw_app_note_link_losses(fw_app_t *self, uint32_t link_losses)
{
    self->perf.link_losses = link_losses;
}

void fw_app_provision(fw_app_t *self, const uint8_t *key, uint32_t durable)
{
    fw_auth_init(&self->auth, key, durable);
}

bool fw_app_reserve_due(const fw_app_t *self, uint32_t *value)
{
    return fw_auth_reserve_due(&self->auth, value);
}

void fw_app_reserve_written(fw_app_t *self, uint32_t value)
{
    fw_auth_reserve_written(&self->auth, value);
}

void fw_app_after_frame(fw_app_t *self)
{
    fw_ctl_poll(&self->ctl);
}

void fw_app_poll(fw_app_t *self, uint32_t now_us, fw_app_tx_t *tx)
{
    tx->count = 0u;
    fw_ctl_poll(&self->ctl); /* the slow work (a new period's coefficient, ADAPTIVE's gain) off the step */
    expire(self, &self->pending[FW_APP_SUBJECT_MODE], now_us);
    expire(self, &self->pending[FW_APP_SUBJECT_ADAPT], now_us);
    const uint32_t since_poll_us = now_us - self->last_poll_us;
    self->last_poll_us = now_us;
    self->uptime_rem_us += since_poll_us % 1000u;
    self->uptime_ms += since_poll_us / 1000u + self->uptime_rem_us / 1000u;
    self->uptime_rem_us %= 1000u;

    const bool stale = (now_us - self->last_sense_us) > self->stale_us;
    if (stale) {
        self->last_sense_us = now_us - self->stale_us - 1u; /* stays stale however long, never wraps back */
    }
    if (stale && fw_ctl_active(&self->ctl)) {
        fw_count_u32(&self->counts.stale_events);
        enter_failsafe(self, now_us);
    }
    /* no sample to answer: keep the actuator informed until V has reached 0 */
    if (stale && (fw_ctl_output_live(&self->ctl) || self->last_v_sent_uv != 0) &&
        due(now_us, self->next_idle_cmd_us)) {
        send_cmd(self, fw_ctl_idle(&self->ctl, now_us), tx);
        self->next_idle_cmd_us = now_us + self->dt_us;
    }
    if (due(now_us, self->next_telemetry_us)) {
        send_telemetry(self, tx);
        self->next_telemetry_us = now_us + self->telemetry_us;
    }
}
