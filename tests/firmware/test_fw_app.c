/*
 * The firmware application (firmware/core/fw_app): frames in, frames out,
 * and the supervisor's rules - every transition, FAILSAFE timing, bounds on
 * CTRL_MODE, garbage frames.
 */
#include "sf_test.h"

#include <math.h>
#include <string.h>

#include "fw_app.h"
#include "fw_test_cfg.h"
#include "sf_openssl_cmac.h"

#define DT_US 1000u

static fw_app_cfg_t app_cfg(void)
{
    const fw_app_cfg_t cfg = {
        .ctl = fw_test_ctl_cfg(1e6 / DT_US),
        .stale_periods = 20,       /* 20 ms */
        .error_streak_max = 5,
        .sense_max_delta = 3,
        .telemetry_us = 100000,
    };
    return cfg;
}

static const uint8_t OPERATOR_KEY[16] = {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77,
                                         0x88, 0x99, 0xaa, 0xbb, 0xcc, 0xdd, 0xee, 0xff};

typedef struct {
    fw_app_t app;
    fw_app_tx_t tx;
    uint32_t now_us;
    uint32_t step;
    uint32_t freshness;        /* the operator's counter */
    uint8_t sense_alive, mode_alive, adapt_alive, auth_alive;
} rig_t;

/* A provisioned board on `cfg` whose first freshness reservation is written, as the port does at boot. */
static void rig_init_with(rig_t *r, const fw_app_cfg_t *cfg)
{
    memset(r, 0, sizeof *r);
    assert_int_equal(fw_app_init(&r->app, cfg, 0), FW_APP_OK);
    fw_app_provision(&r->app, OPERATOR_KEY, 0u);
    uint32_t reservation;
    assert_true(fw_app_reserve_due(&r->app, &reservation));
    fw_app_reserve_written(&r->app, reservation);
}

static void rig_init(rig_t *r)
{
    const fw_app_cfg_t cfg = app_cfg();
    rig_init_with(r, &cfg);
}

/* The operator's MAC (OpenSSL's CMAC, not the firmware's) over the SecOC data of `command`. */
static uint32_t operator_mac(const uint8_t key[16], const sf_frame_t *command, uint32_t freshness)
{
    uint32_t mac = 0;
    assert_int_equal(sf_openssl_command_mac(key, command->id, command->data, freshness, &mac), 0);
    return mac;
}

/* The CTRL_AUTH for `command` at `freshness` with `mac`. */
static sf_frame_t auth_frame(rig_t *r, const sf_frame_t *command, uint32_t freshness, uint32_t mac)
{
    const sf_ctrl_auth_t auth = {.subject = (int32_t)(command->id - SF_ID_CTRL_MODE),
                                 .fresh_low = (int32_t)(freshness & 0xffffu), .mac_hi = (int32_t)(mac >> 16),
                                 .mac_lo = (int32_t)(mac & 0xffffu)};
    sf_frame_t frame;
    assert_int_equal(sf_pack(SF_MSG_CTRL_AUTH, &auth, r->auth_alive, &frame), SF_OK);
    r->auth_alive = (uint8_t)((r->auth_alive + 1u) % 16u);
    return frame;
}

/* The operator's CTRL_AUTH for `command` with the next freshness value, as sfop signs it. */
static sf_frame_t signed_auth(rig_t *r, const sf_frame_t *command)
{
    r->freshness++;
    return auth_frame(r, command, r->freshness, operator_mac(OPERATOR_KEY, command, r->freshness));
}

static sf_frame_t sense_frame(rig_t *r, int32_t y_urad, int32_t ydot_urad_s)
{
    const sf_wing_sense_t sense = {.step = (int32_t)(r->step % 4096u), .y2_urad = y_urad,
                                   .y2dot_urad_s = ydot_urad_s};
    sf_frame_t frame;
    assert_int_equal(sf_pack(SF_MSG_WING_SENSE, &sense, r->sense_alive, &frame), SF_OK);
    r->sense_alive = (uint8_t)((r->sense_alive + 1u) % 16u);
    r->step++;
    return frame;
}

static sf_frame_t mode_frame(rig_t *r, int32_t mode, int32_t wc_mrad_s, int32_t mu_milli, int32_t k3_centi)
{
    const sf_ctrl_mode_t request = {.mode = mode, .wc_fixed_mrad_s = wc_mrad_s, .mu_c_milli_s = mu_milli,
                                    .k3_centi_rad = k3_centi};
    sf_frame_t frame;
    assert_int_equal(sf_pack(SF_MSG_CTRL_MODE, &request, r->mode_alive, &frame), SF_OK);
    r->mode_alive = (uint8_t)((r->mode_alive + 1u) % 16u);
    return frame;
}

/* One frame as it is; no authenticator follows. */
static void deliver_alone(rig_t *r, const sf_frame_t *frame)
{
    fw_app_on_frame(&r->app, frame, r->now_us, &r->tx);
}

/*
 * One frame as the bus brings it from its sender: an operator's command is
 * followed by its signed CTRL_AUTH (the replies are those of the last frame;
 * a command's own are none).  The rig's time moves on by the verification
 * limit first when the last one was sooner, as an operator's commands are
 * far apart.
 */
static void deliver(rig_t *r, const sf_frame_t *frame)
{
    deliver_alone(r, frame);
    if (frame->id == SF_ID_CTRL_MODE || frame->id == SF_ID_CTRL_ADAPT) {
        const fw_auth_t *a = &r->app.auth;
        if (a->verified_once && r->now_us - a->last_verify_us < FW_AUTH_VERIFY_US) {
            r->now_us = a->last_verify_us + FW_AUTH_VERIFY_US;
        }
        const sf_frame_t auth = signed_auth(r, frame);
        deliver_alone(r, &auth);
    }
}

/* One plant step of an 11 Hz LCO: WING_SENSE in, the CTRL_CMD out (checked). */
static sf_ctrl_cmd_t plant_step(rig_t *r)
{
    const double t = r->now_us * 1e-6, w = 2 * M_PI * 11.0;
    const uint32_t step = r->step % 4096u;
    const sf_frame_t frame = sense_frame(r, (int32_t)lround(5000 * sin(w * t)),
                                         50 * (int32_t)lround(5000 * w * cos(w * t) / 50));
    deliver(r, &frame);
    assert_int_equal(r->tx.count, 1);
    sf_ctrl_cmd_t cmd;
    sf_seq_t any;
    assert_int_equal(sf_seq_init(&any, 15), SF_OK);
    assert_int_equal(sf_unpack_frame(SF_MSG_CTRL_CMD, &r->tx.frame[0], &any, &cmd), SF_OK);
    assert_int_equal(cmd.step, step);
    r->now_us += DT_US;
    return cmd;
}

static void poll(rig_t *r)
{
    fw_app_poll(&r->app, r->now_us, &r->tx);
}

static void test_each_wing_sense_gets_one_ctrl_cmd(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    for (int n = 0; n < 100; n++) {
        const sf_ctrl_cmd_t cmd = plant_step(&r);
        assert_int_equal(cmd.mode, SF_MODE_OFF);
        assert_int_equal(cmd.v_uv, 0);
    }
}

static void test_ctrl_mode_arms_and_the_command_carries_v(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    for (int n = 0; n < 500; n++) {
        (void)plant_step(&r);
    }
    const sf_frame_t arm = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver(&r, &arm);
    assert_int_equal(r.tx.count, 0);
    assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);
    double peak = 0.0;
    for (int n = 0; n < 2000; n++) {
        const sf_ctrl_cmd_t cmd = plant_step(&r);
        assert_int_equal(cmd.mode, SF_MODE_TRACKING);
        peak = fmax(peak, fabs((double)cmd.v_uv));
    }
    assert_true(peak > FW_TEST_V0_UV);
    assert_true(peak <= FW_TEST_V_MAX_UV);
}

/* fw_app_after_frame leaves no slow work for the next step, and the steps answer as they would without it. */
static void test_after_frame_leaves_the_next_step_nothing_to_do(void **state)
{
    (void)state;
    rig_t with, without;
    rig_init(&with);
    rig_init(&without);
    const sf_frame_t arm = mode_frame(&with, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver(&with, &arm);
    const sf_frame_t arm2 = mode_frame(&without, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver(&without, &arm2);
    int pending = 0;
    for (int n = 0; n < 3000; n++) {
        const sf_ctrl_cmd_t a = plant_step(&with), b = plant_step(&without);
        assert_int_equal(a.v_uv, b.v_uv);
        const fw_ctl_t *c = &with.app.ctl;
        pending += c->retune || c->amp_due || c->adapt_due;
        fw_app_after_frame(&with.app);
        assert_false(c->retune || c->amp_due || c->adapt_due);
    }
    assert_true(pending > 10); /* new periods came, and each was done after its frame */
}

static void test_ctrl_mode_outside_the_bounds_is_rejected_and_counted(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    const fw_ctl_gains_t before = r.app.ctl.gains;
    const sf_frame_t too_fast = mode_frame(&r, SF_MODE_FIXED, 130000, 1000, 3000);
    deliver(&r, &too_fast);
    const sf_frame_t wrong_sign = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, -3000);
    deliver(&r, &wrong_sign);
    const sf_frame_t too_much_damping = mode_frame(&r, SF_MODE_TRACKING, 34558, 30000, 3000);
    deliver(&r, &too_much_damping);
    assert_int_equal(r.app.counts.rejected_cmds, 3);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    assert_memory_equal(&r.app.ctl.gains, &before, sizeof before);
    /* a mode the table does not allow (3 = FAILSAFE cannot be requested): range error */
    sf_frame_t failsafe_request = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    failsafe_request.data[1] = (uint8_t)((failsafe_request.data[1] & 0x0Fu) | (SF_MODE_FAILSAFE << 4));
    failsafe_request.data[0] = sf_frame_crc(failsafe_request.id, failsafe_request.data);
    deliver(&r, &failsafe_request);
    assert_int_equal(r.app.counts.rejected_cmds, 4);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
}

static sf_frame_t adapt_frame(rig_t *r, const sf_ctrl_adapt_t *request)
{
    sf_frame_t frame;
    assert_int_equal(sf_pack(SF_MSG_CTRL_ADAPT, request, r->adapt_alive, &frame), SF_OK);
    r->adapt_alive = (uint8_t)((r->adapt_alive + 1u) % 16u);
    return frame;
}

/* CTRL_ADAPT: all six fields into the controller when each is inside its bounds; one outside (here the
 * amplitude damping past a configured ceiling below the table's) changes nothing and is counted. */
static void test_ctrl_adapt_takes_the_whole_schedule_inside_the_bounds(void **state)
{
    (void)state;
    rig_t r;
    fw_app_cfg_t cfg = app_cfg();
    cfg.ctl.adapt_max.amp_damping_rad_s = 60;
    rig_init_with(&r, &cfg);
    sf_ctrl_adapt_t request = {.k3_max_centi_rad = 5000, .env_hold_ms = 300, .k3_release_pct = 10,
                               .v_limit_pct = 70, .mu_limit_s = 15, .amp_damping_rad_s = 35};
    const sf_frame_t inside = adapt_frame(&r, &request);
    deliver(&r, &inside);
    const fw_ctl_adapt_t *a = &r.app.ctl.adapt;
    assert_int_equal(r.app.counts.rejected_cmds, 0);
    assert_int_equal(a->k3_max_centi_rad, 5000);
    assert_int_equal(a->env_hold_ms, 300);
    assert_int_equal(a->k3_release_pct, 10);
    assert_int_equal(a->v_limit_pct, 70);
    assert_int_equal(a->mu_limit_s, 15);
    assert_int_equal(a->amp_damping_rad_s, 35);
    request.amp_damping_rad_s = 61;
    request.k3_max_centi_rad = 6000;
    const sf_frame_t outside = adapt_frame(&r, &request);
    deliver(&r, &outside);
    assert_int_equal(r.app.counts.rejected_cmds, 1);
    assert_int_equal(a->k3_max_centi_rad, 5000);
    assert_int_equal(a->amp_damping_rad_s, 35);
}

static void test_garbage_frames_are_counted_and_never_answered(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    (void)plant_step(&r);
    sf_frame_t bad_crc = sense_frame(&r, 1000, 0);
    bad_crc.data[3] ^= 0x10u;
    deliver(&r, &bad_crc);
    assert_int_equal(r.tx.count, 0);
    sf_frame_t short_frame = sense_frame(&r, 1000, 0);
    short_frame.dlc = 5;
    deliver(&r, &short_frame);
    assert_int_equal(r.tx.count, 0);
    sf_frame_t repeated = sense_frame(&r, 1000, 0);
    deliver(&r, &repeated); /* accepted */
    assert_int_equal(r.tx.count, 1);
    deliver(&r, &repeated); /* the same alive counter again */
    assert_int_equal(r.tx.count, 0);
    const sf_frame_t unknown = {.id = 0x123, .dlc = 8, .data = {0}};
    deliver(&r, &unknown);
    assert_int_equal(r.tx.count, 0);
    sf_frame_t bad_mode = mode_frame(&r, SF_MODE_FIXED, 34558, 1000, 3000);
    bad_mode.data[7] ^= 0x01u;
    deliver(&r, &bad_mode);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    assert_int_equal(r.app.counts.crc_errors, 2);
    assert_int_equal(r.app.counts.format_errors, 1);
    assert_int_equal(r.app.counts.seq_errors, 1);
    assert_int_equal(r.app.counts.ignored_frames, 1);
}

static void arm_and_fly(rig_t *r, int steps)
{
    const sf_frame_t arm = mode_frame(r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver(r, &arm);
    for (int n = 0; n < steps; n++) {
        (void)plant_step(r);
        poll(r);
    }
    assert_int_equal(r->app.ctl.mode, FW_CTL_TRACKING);
}

static void test_stale_input_enters_failsafe_and_fades_to_zero(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    arm_and_fly(&r, 3000);
    assert_true(r.app.last_v_sent_uv != 0);
    /* the plant goes silent: poll every millisecond */
    uint32_t failsafe_at = 0, zero_at = 0;
    int idle_cmds = 0;
    for (int n = 0; n < 1000; n++) {
        r.now_us += DT_US;
        poll(&r);
        if (r.app.ctl.mode == FW_CTL_FAILSAFE && failsafe_at == 0) {
            failsafe_at = r.now_us;
        }
        for (uint8_t i = 0; i < r.tx.count; i++) {
            if (r.tx.frame[i].id == SF_ID_CTRL_CMD) {
                sf_ctrl_cmd_t cmd;
                sf_seq_t any;
                assert_int_equal(sf_seq_init(&any, 15), SF_OK);
                assert_int_equal(sf_unpack_frame(SF_MSG_CTRL_CMD, &r.tx.frame[i], &any, &cmd), SF_OK);
                assert_int_equal(cmd.mode, SF_MODE_FAILSAFE);
                idle_cmds++;
                if (cmd.v_uv == 0 && zero_at == 0) {
                    zero_at = r.now_us;
                }
            }
        }
    }
    const uint32_t last_sense = r.now_us - 1000u * DT_US - DT_US; /* when the last frame went in */
    print_message("app: stale after %u us, V = 0 sent %u us after that, %d idle commands\n",
                  failsafe_at - last_sense, zero_at - failsafe_at, idle_cmds);
    /* 20 periods of silence, then within one poll */
    assert_int_between(failsafe_at - last_sense, 20 * DT_US, 22 * DT_US);
    /* the fade lasts fade_us (200 ms); the zero goes out within one dt of its end */
    assert_int_between(zero_at - failsafe_at, 1, 200000 + DT_US);
    assert_int_equal(r.app.counts.stale_events, 1);
    assert_int_equal(r.app.counts.failsafe_entries, 1);
    assert_int_equal(r.app.last_v_sent_uv, 0);
    /* after that, silence stays silent: no more commands */
    r.now_us += 100 * DT_US;
    poll(&r);
    for (uint8_t i = 0; i < r.tx.count; i++) {
        assert_true(r.tx.frame[i].id != SF_ID_CTRL_CMD);
    }
}

static void test_error_streak_enters_failsafe_and_ctrl_mode_rearms(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    arm_and_fly(&r, 2000);
    /* corrupted frames still use up the sender's alive counter: after two, the
     * next good frame has advanced by 3 = sense_max_delta and is accepted */
    for (int n = 0; n < 2; n++) {
        sf_frame_t bad = sense_frame(&r, 1000, 0);
        bad.data[2] ^= 0x01u;
        deliver(&r, &bad);
    }
    (void)plant_step(&r); /* resets the streak */
    assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);
    assert_int_equal(r.app.sense_seq.lost, 2);
    for (int n = 0; n < 5; n++) {
        /* 2 + 4 bad frames would be a streak of 6 had the good one not reset it */
        assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);
        sf_frame_t bad = sense_frame(&r, 1000, 0);
        bad.data[2] ^= 0x01u;
        deliver(&r, &bad);
    }
    assert_int_equal(r.app.ctl.mode, FW_CTL_FAILSAFE);
    assert_int_equal(r.app.counts.failsafe_entries, 1);
    /* the first good frame after that jumps by 6: dropped, and the stream re-synchronises */
    const sf_frame_t resync = sense_frame(&r, 1000, 0);
    deliver(&r, &resync);
    assert_int_equal(r.tx.count, 0);
    /* good frames again: answered, fading, FAILSAFE held */
    for (int n = 0; n < 300; n++) {
        const sf_ctrl_cmd_t cmd = plant_step(&r);
        assert_int_equal(cmd.mode, SF_MODE_FAILSAFE);
        if (n >= 201) {
            assert_int_equal(cmd.v_uv, 0);
        }
    }
    /* a valid CTRL_MODE re-arms */
    const sf_frame_t arm = mode_frame(&r, SF_MODE_FIXED, 34558, 1000, 3000);
    deliver(&r, &arm);
    assert_int_equal(r.app.ctl.mode, FW_CTL_FIXED);
    const sf_ctrl_cmd_t cmd = plant_step(&r);
    assert_int_equal(cmd.mode, SF_MODE_FIXED);
    assert_true(cmd.v_uv != 0);
}

static void test_lost_frames_advance_the_step(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    arm_and_fly(&r, 100);
    (void)sense_frame(&r, 0, 0); /* lost on the bus: alive and step advance by 2 */
    /* the controller takes that sample as two periods: the same as a controller handed d = 2 */
    fw_ctl_t twin = r.app.ctl;
    const sf_frame_t frame = sense_frame(&r, 1234, -56789);
    sf_wing_sense_t sent;
    sf_seq_t any;
    assert_int_equal(sf_seq_init(&any, 15), SF_OK);
    assert_int_equal(sf_wing_sense_unpack(&frame, &any, &sent), SF_OK);
    (void)fw_ctl_step(&twin, sent.y2_urad, sent.y2dot_urad_s, 2, r.now_us);
    deliver(&r, &frame);
    assert_int_equal(r.tx.count, 1);
    assert_int_equal(r.app.sense_seq.lost, 1);
    assert_int_equal(r.app.counts.seq_errors, 0);
    assert_memory_equal(&twin, &r.app.ctl, sizeof twin);
    r.now_us += DT_US;
    /* a plant restart (step jumps) re-synchronises, counted */
    r.step += 1000;
    (void)plant_step(&r); /* alive advanced by 1, step by 1001 */
    assert_int_equal(r.app.counts.seq_errors, 1);
    /* the edge: an advance of 15 steps is a long gap, 16 a re-synchronisation */
    r.step += 14;
    (void)plant_step(&r);
    assert_int_equal(r.app.counts.seq_errors, 1);
    r.step += 15;
    (void)plant_step(&r);
    assert_int_equal(r.app.counts.seq_errors, 2);
}

/* OFF is never refused: from any state, whatever gains come with it (the review found gains 0 rejected) */
static void test_off_is_always_accepted(void **state)
{
    (void)state;
    const int32_t modes[] = {SF_MODE_FIXED, SF_MODE_TRACKING};
    for (size_t i = 0; i < 2; i++) {
        rig_t r;
        rig_init(&r);
        const sf_frame_t arm = mode_frame(&r, modes[i], 34558, 1000, 3000);
        deliver(&r, &arm);
        for (int n = 0; n < 100; n++) {
            (void)plant_step(&r);
        }
        assert_int_equal(r.app.ctl.mode, (fw_ctl_mode_t)modes[i]);
        const sf_frame_t off = mode_frame(&r, SF_MODE_OFF, 0, 0, 0); /* every gain outside its bounds */
        deliver(&r, &off);
        assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
        assert_int_equal(r.app.counts.rejected_cmds, 0);
        assert_true(r.app.ctl.fading);
    }
    /* and from FAILSAFE: OFF leaves it for rest */
    rig_t r;
    rig_init(&r);
    const sf_frame_t arm = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver(&r, &arm);
    fw_ctl_failsafe(&r.app.ctl, r.now_us);
    const sf_frame_t off = mode_frame(&r, SF_MODE_OFF, 0, 0, -30000);
    deliver(&r, &off);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    assert_int_equal(r.app.counts.rejected_cmds, 0);
}

static void test_telemetry_every_period(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    int status_frames = 0;
    sf_ctrl_status_t status = {0};
    sf_ctrl_faults_t faults = {0};
    sf_fw_hb_t hb = {0};
    sf_seq_t s1, s2, s3;
    assert_int_equal(sf_seq_init(&s1, 1), SF_OK);
    assert_int_equal(sf_seq_init(&s2, 1), SF_OK);
    assert_int_equal(sf_seq_init(&s3, 1), SF_OK);
    const sf_frame_t arm = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver(&r, &arm);
    sf_frame_t bad = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, -3000);
    deliver(&r, &bad);
    for (int n = 0; n < 1000; n++) { /* 1 s */
        (void)plant_step(&r);
        poll(&r);
        for (uint8_t i = 0; i < r.tx.count; i++) {
            const sf_frame_t *f = &r.tx.frame[i];
            if (f->id == SF_ID_CTRL_STATUS) {
                assert_int_equal(sf_unpack_frame(SF_MSG_CTRL_STATUS, f, &s1, &status), SF_OK);
                status_frames++;
            } else if (f->id == SF_ID_CTRL_FAULTS) {
                assert_int_equal(sf_unpack_frame(SF_MSG_CTRL_FAULTS, f, &s2, &faults), SF_OK);
            } else if (f->id == SF_ID_FW_HB) {
                assert_int_equal(sf_unpack_frame(SF_MSG_FW_HB, f, &s3, &hb), SF_OK);
            }
        }
    }
    assert_int_between(status_frames, 10, 11);
    assert_int_equal(status.mode, SF_MODE_TRACKING);
    assert_int_equal(status.tracking_valid, 1);
    assert_int_between(status.f_flutter_mhz, 10989, 11011);
    assert_int_between(status.wc_mrad_s, 34500, 34620);
    assert_int_equal(faults.rejected_cmds, 1);
    assert_int_between(hb.uptime_ms, 900, 1000);
    assert_int_equal(hb.state, SF_NODE_RUNNING);
    assert_int_equal(hb.period_us, app_cfg().ctl.tracker.dt_us); /* the plant checks it against its step */
}

/* FW_PERF carries the port's measurements of one telemetry period, then starts a new window. */
static void test_perf_reports_each_window(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 1), SF_OK);
    const uint32_t cycles[][3] = {{100u, 300u, 200u}, {70000u, 10u, 10u}, {0u, 0u, 0u}};
    const uint32_t turns_us[] = {900u, 40000u, 200u}; /* on the wire in 100 us */
    const uint32_t losses[] = {3u, 258u, 258u};
    const int32_t want_max[] = {300, 65535, 0}, want_mean[] = {200, 23340, 0}, want_loop[] = {900, 25500, 200};
    const int32_t want_losses[] = {3, 2, 2};
    for (int w = 0; w < 3; w++) {
        for (int k = 0; k < 3; k++) {
            fw_app_note_step(&r.app, cycles[w][k]);
        }
        if (w == 2) {
            r.app.perf.steps = 0u; /* a window without a control step reads 0, not a division by zero */
        }
        fw_app_note_loop(&r.app, turns_us[w]);
        fw_app_note_loop(&r.app, turns_us[w] / 2u);
        fw_app_note_link_losses(&r.app, losses[w]);
        r.now_us += 100000u;
        poll(&r);
        sf_fw_perf_t perf = {0};
        int found = 0;
        for (uint8_t i = 0; i < r.tx.count; i++) {
            if (r.tx.frame[i].id == SF_ID_FW_PERF) {
                assert_int_equal(sf_unpack_frame(SF_MSG_FW_PERF, &r.tx.frame[i], &seq, &perf), SF_OK);
                found++;
            }
        }
        assert_int_equal(found, 1);
        assert_int_equal(perf.step_cycles_max, want_max[w]);
        assert_int_equal(perf.step_cycles_mean, want_mean[w]);
        assert_int_equal(perf.loop_max_us, want_loop[w]);
        assert_int_equal(perf.link_losses, want_losses[w]);
    }
}

static void test_stale_input_in_off_is_not_a_fault(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    for (int n = 0; n < 500; n++) { /* no plant at all */
        r.now_us += DT_US;
        poll(&r);
        for (uint8_t i = 0; i < r.tx.count; i++) {
            assert_true(r.tx.frame[i].id != SF_ID_CTRL_CMD); /* nothing to command */
        }
    }
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    assert_int_equal(r.app.counts.stale_events, 0);
}

static void test_every_commanded_transition(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    /* OFF -> FIXED -> TRACKING -> FIXED -> OFF (fading) -> TRACKING -> FAILSAFE -> OFF -> FIXED */
    const int32_t sequence[] = {SF_MODE_FIXED, SF_MODE_TRACKING, SF_MODE_FIXED, SF_MODE_OFF, SF_MODE_TRACKING};
    const fw_ctl_mode_t expect[] = {FW_CTL_FIXED, FW_CTL_TRACKING, FW_CTL_FIXED, FW_CTL_OFF, FW_CTL_TRACKING};
    for (size_t i = 0; i < sizeof sequence / sizeof sequence[0]; i++) {
        const sf_frame_t f = mode_frame(&r, sequence[i], 34558, 1000, 3000);
        deliver(&r, &f);
        assert_int_equal(r.app.ctl.mode, expect[i]);
        for (int n = 0; n < 300; n++) {
            const sf_ctrl_cmd_t cmd = plant_step(&r);
            assert_int_equal(cmd.mode, (int32_t)expect[i]);
        }
    }
    /* the plant falls silent -> FAILSAFE; then OFF is a valid re-arm too */
    for (int n = 0; n < 50; n++) {
        r.now_us += DT_US;
        poll(&r);
    }
    assert_int_equal(r.app.ctl.mode, FW_CTL_FAILSAFE);
    const sf_frame_t off = mode_frame(&r, SF_MODE_OFF, 34558, 1000, 3000);
    deliver(&r, &off);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    const sf_frame_t fixed = mode_frame(&r, SF_MODE_FIXED, 34558, 1000, 3000);
    deliver(&r, &fixed);
    assert_int_equal(r.app.ctl.mode, FW_CTL_FIXED);
    assert_int_equal(plant_step(&r).mode, SF_MODE_FIXED);
    assert_int_equal(r.app.counts.rejected_cmds, 0);
}

/* Every configuration field just outside its range is refused (and the good one taken). */
static void test_init_rejects_bad_configurations(void **state)
{
    (void)state;
    fw_app_t app;
    const fw_app_cfg_t good = app_cfg();
    assert_int_equal(fw_app_init(&app, &good, 0), FW_APP_OK);
    assert_int_equal(fw_app_init(NULL, &good, 0), FW_APP_ERR_ARG);
    assert_int_equal(fw_app_init(&app, NULL, 0), FW_APP_ERR_ARG);
    fw_app_cfg_t bad[7];
    for (size_t i = 0; i < 7; i++) {
        bad[i] = good;
    }
    bad[0].stale_periods = 1;
    bad[1].error_streak_max = 0;
    bad[2].sense_max_delta = 0;
    bad[3].sense_max_delta = 16;
    bad[4].telemetry_us = 9999;
    bad[5].telemetry_us = 10000001;
    bad[6].ctl.v_max_uv = 0;
    for (size_t i = 0; i < 7; i++) {
        assert_int_equal(fw_app_init(&app, &bad[i], 0), FW_APP_ERR_ARG);
    }
}

/* The same step again (a repeated WING_SENSE with a fresh alive counter) is answered, not stepped. */
static void test_a_repeated_step_is_answered_without_stepping(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    arm_and_fly(&r, 50);
    r.step--; /* the plant sends its last step again */
    const fw_ctl_t before = r.app.ctl;
    const sf_ctrl_cmd_t cmd = plant_step(&r);
    assert_memory_equal(&before, &r.app.ctl, sizeof before);
    assert_int_equal(cmd.v_uv, fw_ctl_v_uv(&before));
}

/* A CTRL_MODE with a repeated alive counter is a sequence error, not a command. */
static void test_a_repeated_ctrl_mode_is_a_sequence_error(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    const sf_frame_t arm = mode_frame(&r, SF_MODE_FIXED, 34558, 1000, 3000);
    deliver(&r, &arm);
    const sf_frame_t off = mode_frame(&r, SF_MODE_OFF, 0, 0, 0);
    r.mode_alive = (uint8_t)((r.mode_alive + 15u) % 16u);
    const sf_frame_t replay = mode_frame(&r, SF_MODE_OFF, 0, 0, 0); /* the alive counter of `off` again */
    deliver(&r, &off);
    deliver(&r, &replay);
    assert_int_equal(r.app.counts.seq_errors, 1);
}

/*
 * While the input is stale, FAILSAFE commands go out once a dt, not at every
 * poll, and stop once V has reached 0 and been sent.
 */
static void test_stale_commands_once_a_period_until_zero_is_sent(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    arm_and_fly(&r, 200);
    int sent = 0, polls = 0;
    for (int n = 0; n < 2000; n++) { /* 1 s of polls every 250 us, no sensor frames */
        r.now_us += 250u;
        poll(&r);
        polls++;
        for (uint8_t i = 0; i < r.tx.count; i++) {
            sent += r.tx.frame[i].id == SF_ID_CTRL_CMD;
        }
    }
    print_message("app: stale input, %d polls: %d CTRL_CMD (fade 200 ms at dt 1 ms)\n", polls, sent);
    /* stale after 20 ms, then one a millisecond until the 200 ms fade is over and 0 was sent */
    assert_int_between(sent, 190, 215);
    assert_false(fw_ctl_output_live(&r.app.ctl));
    assert_int_equal(r.app.last_v_sent_uv, 0);
}

/* The error streak saturates at 255 instead of wrapping to 0 (which would end a FAILSAFE streak). */
static void test_the_error_streak_saturates(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    arm_and_fly(&r, 20);
    for (int n = 0; n < 300; n++) {
        sf_frame_t bad = sense_frame(&r, 1000, 0);
        bad.data[2] ^= 0x01u;
        deliver(&r, &bad);
    }
    assert_int_equal(r.app.error_streak, 255);
    assert_int_equal(r.app.ctl.mode, FW_CTL_FAILSAFE);
}


/* ---- authentication: nothing an operator sends acts without its CTRL_AUTH (fw_auth.h) ---- */

/* A command alone, or with a forged, replayed, late or orphan authenticator, changes nothing. */
static void test_no_command_acts_without_its_authenticator(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    (void)plant_step(&r);
    const sf_frame_t arm = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver_alone(&r, &arm); /* what `sfop send` without --key sends */
    for (int n = 0; n < 200; n++) {
        (void)plant_step(&r);
    }
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    const sf_frame_t late = signed_auth(&r, &arm); /* 200 ms later: the command no longer waits */
    deliver_alone(&r, &late);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    assert_int_equal(r.app.counts.rejected_cmds, 2); /* the command dropped, and its authenticator */
    const sf_frame_t orphan = signed_auth(&r, &arm); /* nothing held: an authenticator for nothing */
    deliver_alone(&r, &orphan);
    assert_int_equal(r.app.counts.rejected_cmds, 3);
    const sf_frame_t unsigned_off = mode_frame(&r, SF_MODE_OFF, 0, 0, 0); /* never authenticated */
    deliver_alone(&r, &unsigned_off);
    const sf_frame_t replaced = mode_frame(&r, SF_MODE_OFF, 0, 0, 0); /* replaces the first unauthenticated */
    deliver_alone(&r, &replaced);
    assert_int_equal(r.app.counts.rejected_cmds, 4);
    r.now_us += FW_APP_AUTH_WAIT_US + 1u;
    poll(&r); /* the second one expires */
    assert_int_equal(r.app.counts.rejected_cmds, 5);

    /* forged: one MAC bit wrong, then the right MAC on the wrong bytes */
    const sf_frame_t again = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver_alone(&r, &again);
    const uint32_t mac = operator_mac(OPERATOR_KEY, &again, r.freshness + 1u);
    const sf_frame_t forged = auth_frame(&r, &again, r.freshness + 1u, mac ^ 0x00010000u);
    deliver_alone(&r, &forged);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    assert_int_equal(r.app.auth.counts.bad_mac, 1);
    /* the operator's own authenticator after the forged one still finds the command held */
    r.now_us += FW_AUTH_VERIFY_US;
    r.freshness++;
    const sf_frame_t genuine = auth_frame(&r, &again, r.freshness, mac);
    deliver_alone(&r, &genuine);
    assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);

    /* the recorded pair played back after the operator's next command: the command is held again (its
     * alive counter is not the last one), its freshness is old */
    const sf_frame_t fixed = mode_frame(&r, SF_MODE_FIXED, 34558, 1000, 3000);
    deliver(&r, &fixed);
    assert_int_equal(r.app.ctl.mode, FW_CTL_FIXED);
    r.now_us += FW_AUTH_VERIFY_US;
    deliver_alone(&r, &again);
    deliver_alone(&r, &genuine);
    assert_int_equal(r.app.ctl.mode, FW_CTL_FIXED);
    assert_int_equal(r.app.auth.counts.stale, 1);
    /* the real OFF is taken at once */
    const sf_frame_t off = mode_frame(&r, SF_MODE_OFF, 0, 0, 0);
    deliver(&r, &off);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
}

/* Operator frames that fail their CRC or repeat their counter are counted there and hold nothing. */
static void test_bad_operator_frames_are_counted_and_hold_nothing(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    const sf_ctrl_adapt_t request = {.k3_max_centi_rad = 5000, .env_hold_ms = 300, .k3_release_pct = 10,
                                     .v_limit_pct = 70, .mu_limit_s = 15, .amp_damping_rad_s = 35};
    sf_frame_t adapt = adapt_frame(&r, &request);
    adapt.data[5] ^= 0x01u; /* the CRC no longer matches */
    deliver_alone(&r, &adapt);
    assert_false(r.app.pending[1].held);
    assert_int_equal(r.app.counts.crc_errors, 1);
    const sf_frame_t arm = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver_alone(&r, &arm);
    sf_frame_t auth = signed_auth(&r, &arm);
    sf_frame_t corrupt = auth;
    corrupt.data[6] ^= 0x80u;
    deliver_alone(&r, &corrupt); /* its CRC fails: the command stays held, unapplied */
    assert_int_equal(r.app.counts.crc_errors, 2);
    assert_true(r.app.pending[0].held);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    deliver_alone(&r, &auth); /* the real one */
    assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);
    deliver_alone(&r, &auth); /* again: its alive counter repeats */
    assert_int_equal(r.app.counts.seq_errors, 1);
    assert_int_equal(r.app.auth.counts.stale, 0); /* the E2E layer caught it before the freshness did */
    assert_int_equal(r.app.counts.rejected_cmds, 0);
    sf_frame_t short_auth = signed_auth(&r, &arm);
    short_auth.dlc = 7u; /* malformed: a command rejected */
    deliver_alone(&r, &short_auth);
    sf_frame_t other_subject = signed_auth(&r, &arm);
    other_subject.data[1] = (uint8_t)((other_subject.data[1] & 0x0fu) | 0x20u); /* subject 2: no such command */
    other_subject.data[0] = sf_frame_crc(other_subject.id, other_subject.data);
    deliver_alone(&r, &other_subject);
    assert_int_equal(r.app.counts.rejected_cmds, 2);
    assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);
}

/* A command under another key, or on a board with no key, is refused and counted. */
static void test_other_keys_and_unprovisioned_boards_refuse(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    uint8_t other[16];
    memcpy(other, OPERATOR_KEY, sizeof other);
    other[15] ^= 1u;
    const sf_frame_t arm = mode_frame(&r, SF_MODE_FIXED, 34558, 1000, 3000);
    deliver_alone(&r, &arm);
    const sf_frame_t wrong = auth_frame(&r, &arm, 1u, operator_mac(other, &arm, 1u));
    deliver_alone(&r, &wrong);
    assert_int_equal(r.app.ctl.mode, FW_CTL_OFF);
    assert_int_equal(r.app.auth.counts.bad_mac, 1);

    fw_app_t bare; /* never provisioned */
    const fw_app_cfg_t cfg = app_cfg();
    assert_int_equal(fw_app_init(&bare, &cfg, 0), FW_APP_OK);
    fw_app_tx_t tx;
    fw_app_on_frame(&bare, &arm, 0u, &tx);
    const sf_frame_t right = auth_frame(&r, &arm, 1u, operator_mac(OPERATOR_KEY, &arm, 1u));
    fw_app_on_frame(&bare, &right, 0u, &tx);
    assert_int_equal(bare.ctl.mode, FW_CTL_OFF);
    assert_int_equal(bare.counts.rejected_cmds, 1);
}

/*
 * A flood of forged authenticators, one with every sensor frame and nine
 * more between: every WING_SENSE is still answered, at most one MAC is
 * computed a millisecond, the rest are counted as limited, and the
 * controller keeps the mode it was given.
 */
static void test_a_flood_of_forgeries_neither_changes_the_mode_nor_starves_the_step(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    const sf_frame_t arm = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver(&r, &arm);
    assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);
    uint32_t forged_frames = 0;
    for (int n = 0; n < 500; n++) {
        const sf_ctrl_cmd_t cmd = plant_step(&r); /* checks that the step is answered */
        assert_int_equal(cmd.mode, SF_MODE_TRACKING);
        const sf_frame_t off = mode_frame(&r, SF_MODE_OFF, 0, 0, 0);
        deliver_alone(&r, &off);
        for (uint32_t k = 0; k < 10u; k++) {
            const sf_frame_t forged = auth_frame(&r, &off, r.freshness + 1u, (uint32_t)n * 7919u + k);
            deliver_alone(&r, &forged);
            forged_frames++;
        }
    }
    const fw_auth_counts_t *c = &r.app.auth.counts;
    assert_int_equal(r.app.ctl.mode, FW_CTL_TRACKING);
    assert_int_equal(c->bad_mac + c->limited, forged_frames);
    assert_int_between(c->bad_mac, 499, 501); /* one a millisecond: the plant's step here */
    assert_int_equal(r.app.auth.freshness, 1u);
}

/* AUTH_STATUS carries the freshness and each cause's count, every telemetry period. */
static void test_auth_status_reports_freshness_and_rejections(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    const sf_frame_t arm = mode_frame(&r, SF_MODE_FIXED, 34558, 1000, 3000);
    deliver(&r, &arm);
    const sf_frame_t held = mode_frame(&r, SF_MODE_TRACKING, 34558, 1000, 3000);
    deliver_alone(&r, &held);
    const sf_frame_t replay = auth_frame(&r, &held, r.freshness, operator_mac(OPERATOR_KEY, &held, r.freshness));
    deliver_alone(&r, &replay); /* stale */
    r.now_us += FW_AUTH_VERIFY_US;
    const sf_frame_t forged = auth_frame(&r, &held, r.freshness + 1u, 0u);
    deliver_alone(&r, &forged); /* bad MAC */
    const sf_frame_t rushed = auth_frame(&r, &held, r.freshness + 1u, 1u);
    deliver_alone(&r, &rushed); /* limited */
    r.now_us += 200000u;
    poll(&r);
    sf_auth_status_t status = {0};
    bool seen = false;
    for (uint8_t i = 0; i < r.tx.count; i++) {
        sf_seq_t any = sf_seq_any();
        if (r.tx.frame[i].id == SF_ID_AUTH_STATUS) {
            assert_int_equal(sf_unpack_frame(SF_MSG_AUTH_STATUS, &r.tx.frame[i], &any, &status), SF_OK);
            seen = true;
        }
    }
    assert_true(seen);
    assert_int_equal(status.freshness, 1);
    assert_int_equal(status.stale, 1);
    assert_int_equal(status.bad_mac, 1);
    assert_int_equal(status.limited, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_wing_sense_gets_one_ctrl_cmd),
        cmocka_unit_test(test_ctrl_mode_arms_and_the_command_carries_v),
        cmocka_unit_test(test_after_frame_leaves_the_next_step_nothing_to_do),
        cmocka_unit_test(test_ctrl_mode_outside_the_bounds_is_rejected_and_counted),
        cmocka_unit_test(test_ctrl_adapt_takes_the_whole_schedule_inside_the_bounds),
        cmocka_unit_test(test_garbage_frames_are_counted_and_never_answered),
        cmocka_unit_test(test_stale_input_enters_failsafe_and_fades_to_zero),
        cmocka_unit_test(test_error_streak_enters_failsafe_and_ctrl_mode_rearms),
        cmocka_unit_test(test_lost_frames_advance_the_step),
        cmocka_unit_test(test_off_is_always_accepted),
        cmocka_unit_test(test_telemetry_every_period),
        cmocka_unit_test(test_perf_reports_each_window),
        cmocka_unit_test(test_stale_input_in_off_is_not_a_fault),
        cmocka_unit_test(test_every_commanded_transition),
        cmocka_unit_test(test_init_rejects_bad_configurations),
        cmocka_unit_test(test_a_repeated_step_is_answered_without_stepping),
        cmocka_unit_test(test_a_repeated_ctrl_mode_is_a_sequence_error),
        cmocka_unit_test(test_the_error_streak_saturates),
        cmocka_unit_test(test_stale_commands_once_a_period_until_zero_is_sent),
        cmocka_unit_test(test_no_command_acts_without_its_authenticator),
        cmocka_unit_test(test_other_keys_and_unprovisioned_boards_refuse),
        cmocka_unit_test(test_bad_operator_frames_are_counted_and_hold_nothing),
        cmocka_unit_test(test_a_flood_of_forgeries_neither_changes_the_mode_nor_starves_the_step),
        cmocka_unit_test(test_auth_status_reports_freshness_and_rejections),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
