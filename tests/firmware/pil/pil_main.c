/*
 * Processor-in-the-loop: the firmware core run over golden scenarios, on the
 * host and on a Cortex-M4 (QEMU mps2-an386, semihosting), bit for bit.
 *
 * Every scenario drives fw_app with CAN frames built from integer-only
 * signals (a magic-circle oscillator), so the inputs are the same bits on
 * both machines, and folds every frame the firmware sends into an FNV-1a
 * hash.  The host build prints the hashes (`--emit`: a C header); the
 * target build is compiled with that header and compares.  Each scenario
 * also checks a few things it must do whatever the hash (V bounded, the
 * tracked frequency, the failsafe reaching 0).
 *
 * On the target the WING_SENSE handling is timed with SysTick under QEMU's
 * -icount shift=0 (one instruction per ns; mps2's SysTick runs at 25 MHz,
 * so one tick is 40 instructions, and the two reads add a few): a coarse
 * cross-check of the exact count firmware/tools/fw_icount.py takes from a
 * single-stepped trace of this same program (`make bench`).
 *
 * Output: one line per scenario, then "N passed, N failed"; the exit status
 * is the number failed.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fw_app.h"
#include "fw_cmac.h"
#include "sf_secoc.h"

#if defined(__arm__)
#include "pil_expected.h"
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define PIL_INSTRUCTIONS_PER_TICK 40u
static const uint32_t expected_hash[] = PIL_EXPECTED;
#endif

/* ---- integer-only signals ------------------------------------------------------------- */

/* x' = x - e y, y' = y + e x': a sinusoid of angular step ~e, amplitude kept exactly */
typedef struct {
    int64_t x, y;        /* urad Q16 */
    int64_t e_q31;       /* angle per sample, Q31 */
} pil_gen_t;

static int64_t angle_q31(uint32_t f_mhz, uint32_t dt_us)
{
    /* 2 pi 2^31 = 13493037705 (rounded); times f dt / 1e9 */
    return (INT64_C(13493037705) * (int64_t)f_mhz * (int64_t)dt_us) / INT64_C(1000000000);
}

static void gen_init(pil_gen_t *g, int32_t amplitude_urad, uint32_t f_mhz, uint32_t dt_us)
{
    g->x = 0;
    g->y = (int64_t)amplitude_urad * 65536;
    g->e_q31 = angle_q31(f_mhz, dt_us);
}

static void gen_step(pil_gen_t *g)
{
    g->x -= (g->e_q31 * g->y) / (INT64_C(1) << 31);
    g->y += (g->e_q31 * g->x) / (INT64_C(1) << 31);
}

/* ---- frames ---------------------------------------------------------------------------- */

typedef struct {
    fw_app_t app;
    fw_app_tx_t tx;
    uint32_t now_us, dt_us;
    uint32_t step;
    uint8_t sense_alive, mode_alive, adapt_alive, auth_alive;
    fw_cmac_t signer;    /* the operator's, with the rig's key */
    uint32_t freshness;  /* the operator's counter */
    uint32_t hash;
    int32_t v_max_seen;
    int32_t last_v;
    uint8_t last_mode;
    bool broken;         /* the harness could not pack a frame: the scenario fails */
    /* timing of WING_SENSE handling and of CTRL_AUTH (a MAC verified, and the command applied) (target only) */
    uint32_t steps_timed;
    uint64_t instructions_sum;
    uint32_t instructions_max;
    uint32_t auth_instructions_max;
} pil_rig_t;

/* The rig's key: RFC 4493's example key, a published test vector, not anyone's secret. */
static const uint8_t PIL_KEY[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                    0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};

static void fold(pil_rig_t *r)
{
    for (uint8_t i = 0u; i < r->tx.count; i++) {
        const sf_frame_t *f = &r->tx.frame[i];
        uint8_t bytes[11] = {(uint8_t)f->id, (uint8_t)(f->id >> 8), f->dlc};
        memcpy(&bytes[3], f->data, 8u);
        for (unsigned k = 0; k < sizeof bytes; k++) {
            r->hash = (r->hash ^ bytes[k]) * 16777619u;
        }
        if (f->id == SF_ID_CTRL_CMD) {
            sf_ctrl_cmd_t cmd;
            sf_seq_t any;
            if (sf_seq_init(&any, 15u) == SF_OK && sf_unpack_frame(SF_MSG_CTRL_CMD, f, &any, &cmd) == SF_OK) {
                const int32_t magnitude = cmd.v_uv < 0 ? -cmd.v_uv : cmd.v_uv;
                r->v_max_seen = magnitude > r->v_max_seen ? magnitude : r->v_max_seen;
                r->last_v = cmd.v_uv;
                r->last_mode = (uint8_t)cmd.mode;
            }
        }
    }
}

static fw_app_cfg_t rig_cfg(uint32_t dt_us)
{
    const fw_app_cfg_t cfg = {
        .ctl = {
            .tracker = {.dt_us = (uint16_t)dt_us, .f_min_mhz = 2000, .f_max_mhz = 30000, .f_default_mhz = 10000,
                        .hyst_min_urad = 100, .hyst_shift = 2},
            .v_max_uv = 1400000, .v0_uv = 14000, .wc_rate_mrad_s2 = 50000, .fade_us = 200000,
            .gains_min = {.wc_fixed_mrad_s = 5000, .mu_c_milli_s = 0, .k3_centi_rad = 0},
            .gains_max = {.wc_fixed_mrad_s = 120000, .mu_c_milli_s = 20000, .k3_centi_rad = 30000},
            .gains_default = {.wc_fixed_mrad_s = 34558, .mu_c_milli_s = 1000, .k3_centi_rad = 3000},
            .adapt_min = {.k3_max_centi_rad = 0, .env_hold_ms = 10, .k3_release_pct = 0, .v_limit_pct = 1, .mu_limit_s = 0, .amp_damping_rad_s = 0},
            .adapt_max = {.k3_max_centi_rad = 30000, .env_hold_ms = 10000, .k3_release_pct = 99, .v_limit_pct = 100, .mu_limit_s = 63, .amp_damping_rad_s = 127},
            .adapt_default = {.k3_max_centi_rad = 6000, .env_hold_ms = 400, .k3_release_pct = 20, .v_limit_pct = 80, .mu_limit_s = 20, .amp_damping_rad_s = 40},
        },
        .stale_periods = 20, .error_streak_max = 5, .sense_max_delta = 3, .telemetry_us = 100000,
    };
    return cfg;
}

static bool rig_init(pil_rig_t *r, uint32_t dt_us)
{
    memset(r, 0, sizeof *r);
    r->dt_us = dt_us;
    r->hash = 2166136261u;
    const fw_app_cfg_t cfg = rig_cfg(dt_us);
    if (fw_app_init(&r->app, &cfg, 0u) != FW_APP_OK) {
        return false;
    }
    fw_app_provision(&r->app, PIL_KEY, 0u);
    uint32_t reservation;
    if (fw_app_reserve_due(&r->app, &reservation)) {
        fw_app_reserve_written(&r->app, reservation); /* the port's first write at boot */
    }
    fw_cmac_init(&r->signer, PIL_KEY);
    return true;
}

static void deliver(pil_rig_t *r, const sf_frame_t *frame, bool timed)
{
#if defined(__arm__)
    const uint32_t before = SYST_CVR;
#endif
    fw_app_on_frame(&r->app, frame, r->now_us, &r->tx);
#if defined(__arm__)
    const uint32_t after = SYST_CVR;
    const uint32_t instructions = ((before - after) & 0xFFFFFFu) * PIL_INSTRUCTIONS_PER_TICK;
    if (timed) {
        r->instructions_sum += instructions;
        r->instructions_max = instructions > r->instructions_max ? instructions : r->instructions_max;
        r->steps_timed++;
    } else if (frame->id == SF_ID_CTRL_AUTH) {
        r->auth_instructions_max = instructions > r->auth_instructions_max ? instructions : r->auth_instructions_max;
    }
#else
    (void)timed;
#endif
    fold(r);
}

/* The CTRL_AUTH for `command` at `freshness`, its MAC XORed with `flip` (0: the operator's own). */
static sf_frame_t auth_for(pil_rig_t *r, const sf_frame_t *command, uint32_t freshness, uint32_t flip)
{
    uint8_t data[SF_SECOC_DATA_LEN], tag[FW_AES_BLOCK];
    sf_secoc_data(command->id, command->data, freshness, data);
    if (fw_cmac(&r->signer, data, sizeof data, tag) != 0) {
        r->broken = true;
    }
    const uint32_t mac = sf_secoc_mac(tag) ^ flip;
    const sf_ctrl_auth_t auth = {.subject = (int32_t)(command->id - SF_ID_CTRL_MODE),
                                 .fresh_low = (int32_t)(freshness & 0xffffu), .mac_hi = (int32_t)(mac >> 16),
                                 .mac_lo = (int32_t)(mac & 0xffffu)};
    sf_frame_t frame;
    if (sf_pack(SF_MSG_CTRL_AUTH, &auth, r->auth_alive, &frame) != SF_OK) {
        r->broken = true;
    }
    r->auth_alive = (uint8_t)((r->auth_alive + 1u) % 16u);
    return frame;
}

/* A command and its signed CTRL_AUTH, as the operator sends them (a verification's time apart from the last). */
static void deliver_signed(pil_rig_t *r, const sf_frame_t *command)
{
    deliver(r, command, false);
    r->now_us += FW_AUTH_VERIFY_US;
    r->freshness++;
    const sf_frame_t auth = auth_for(r, command, r->freshness, 0u);
    deliver(r, &auth, false);
}

static sf_frame_t sense_frame(pil_rig_t *r, int32_t y_urad, int32_t ydot_urad_s)
{
    const sf_wing_sense_t sense = {.step = (int32_t)(r->step % 4096u), .y2_urad = y_urad,
                                   .y2dot_urad_s = ydot_urad_s};
    sf_frame_t frame;
    if (sf_pack(SF_MSG_WING_SENSE, &sense, r->sense_alive, &frame) != SF_OK) {
        r->broken = true;
    }
    r->sense_alive = (uint8_t)((r->sense_alive + 1u) % 16u);
    r->step++;
    return frame;
}

static void send_mode(pil_rig_t *r, int32_t mode)
{
    const sf_ctrl_mode_t request = {.mode = mode, .wc_fixed_mrad_s = 34558, .mu_c_milli_s = 1000,
                                    .k3_centi_rad = 3000};
    sf_frame_t frame;
    if (sf_pack(SF_MSG_CTRL_MODE, &request, r->mode_alive, &frame) != SF_OK) {
        r->broken = true;
    }
    r->mode_alive = (uint8_t)((r->mode_alive + 1u) % 16u);
    deliver_signed(r, &frame);
}

static void send_adapt(pil_rig_t *r, int32_t k3_max_centi_rad, int32_t hold_ms, int32_t release_pct)
{
    const sf_ctrl_adapt_t request = {.k3_max_centi_rad = k3_max_centi_rad, .env_hold_ms = hold_ms,
                                     .k3_release_pct = release_pct, .v_limit_pct = 80, .mu_limit_s = 20,
                                     .amp_damping_rad_s = 40};
    sf_frame_t frame;
    if (sf_pack(SF_MSG_CTRL_ADAPT, &request, r->adapt_alive, &frame) != SF_OK) {
        r->broken = true;
    }
    r->adapt_alive = (uint8_t)((r->adapt_alive + 1u) % 16u);
    deliver_signed(r, &frame);
}

static void poll(pil_rig_t *r)
{
    fw_app_poll(&r->app, r->now_us, &r->tx);
    fold(r);
}

/* One plant step of the generator's signal, times gain/256, about a drifting deflection. */
static void plant_step_scaled(pil_rig_t *r, pil_gen_t *g, int32_t dc_urad, int32_t gain_q8)
{
    gen_step(g);
    const int32_t y = dc_urad + (int32_t)(g->y / 65536 * gain_q8 / 256);
    /* ydot = x e / dt, rounded to the bus's 50 urad/s */
    const int64_t ydot =
        (g->x / 65536 * gain_q8 / 256) * g->e_q31 / (INT64_C(1) << 31) * 1000000 / (int64_t)r->dt_us;
    const sf_frame_t frame = sense_frame(r, y, (int32_t)(ydot / 50 * 50));
    deliver(r, &frame, true);
    r->now_us += r->dt_us;
    poll(r);
}

static void plant_step(pil_rig_t *r, pil_gen_t *g, int32_t dc_urad)
{
    plant_step_scaled(r, g, dc_urad, 256);
}

/* ---- scenarios ---------------------------------------------------------------------------- */

/* 10 s of an 11 Hz LCO wobbling by +-0.5 Hz about a drifting deflection, TRACKING from the start. */
static bool golden(pil_rig_t *r, uint32_t dt_us)
{
    if (!rig_init(r, dt_us)) {
        return false;
    }
    send_mode(r, SF_MODE_TRACKING);
    pil_gen_t g;
    gen_init(&g, 5000, 11000u, dt_us);
    const uint32_t steps = 10000000u / dt_us;
    for (uint32_t n = 0u; n < steps; n++) {
        const uint32_t phase = n % 4000u; /* a slow triangle in the frequency and the deflection */
        const int32_t tri = (int32_t)(phase < 2000u ? phase : 4000u - phase) - 1000;
        g.e_q31 = angle_q31((uint32_t)(11000 + tri / 2), dt_us);
        plant_step(r, &g, 2000 + tri / 2);
    }
    const uint32_t f_mhz = fw_ctl_f_flutter_mhz(&r->app.ctl);
    return r->last_mode == SF_MODE_TRACKING && r->v_max_seen <= 1400000 && r->v_max_seen > 14000 &&
           f_mhz > 10000u && f_mhz < 12000u && fw_zc_valid(&r->app.ctl.zc);
}

static bool golden_330hz(pil_rig_t *r)
{
    return golden(r, 3030u);
}

static bool golden_1khz(pil_rig_t *r)
{
    return golden(r, 1000u);
}

/* Garbage, an error streak, re-arming, then a silent plant. */
static bool supervisor(pil_rig_t *r)
{
    if (!rig_init(r, 1000u)) {
        return false;
    }
    send_mode(r, SF_MODE_TRACKING);
    pil_gen_t g;
    gen_init(&g, 5000, 11000u, 1000u);
    for (int n = 0; n < 2000; n++) {
        plant_step(r, &g, 0);
    }
    for (int n = 0; n < 5; n++) { /* CRC errors */
        sf_frame_t bad = sense_frame(r, 0, 0);
        bad.data[4] ^= 0x20u;
        deliver(r, &bad, false);
    }
    const bool failed_safe = r->app.ctl.mode == FW_CTL_FAILSAFE;
    const sf_frame_t unknown = {.id = 0x321u, .dlc = 8u, .data = {1, 2, 3, 4, 5, 6, 7, 8}};
    deliver(r, &unknown, false);
    for (int n = 0; n < 400; n++) {
        plant_step(r, &g, 0);
    }
    const bool faded = r->last_v == 0 && r->last_mode == SF_MODE_FAILSAFE;
    send_mode(r, SF_MODE_FIXED);
    for (int n = 0; n < 1000; n++) {
        plant_step(r, &g, 0);
    }
    const bool rearmed = r->last_mode == SF_MODE_FIXED && r->last_v != 0;
    for (int n = 0; n < 400; n++) { /* silence */
        r->now_us += 1000u;
        poll(r);
    }
    return failed_safe && faded && rearmed && r->last_v == 0 && r->last_mode == SF_MODE_FAILSAFE &&
           r->app.counts.crc_errors == 5u && r->app.counts.ignored_frames == 1u && r->app.counts.stale_events == 1u;
}

/* ADAPTIVE entered on a steady flutter (TRACKING until then) that then decays to a tenth and is kicked
 * back to half: the schedule climbs to K3_max (90 1/rad from 30) while it decays, and after the kick falls
 * back to K3 A_ref / A = 60 1/rad. */
static bool adaptive(pil_rig_t *r)
{
    if (!rig_init(r, 3030u)) {
        return false;
    }
    send_adapt(r, 9000, 200, 20);
    send_mode(r, SF_MODE_TRACKING);
    pil_gen_t g;
    gen_init(&g, 5000, 11000u, 3030u);
    int32_t k3_top = 0;
    for (int32_t n = 0; n < 3300; n++) {
        if (n == 660) {
            send_mode(r, SF_MODE_ADAPTIVE);
        }
        /* 2 s at full, 2 s more in ADAPTIVE, 4 s down to 1/10, 1 s there, then half */
        const int32_t gain_q8 = (n < 1320)   ? 256
                                : (n < 2640) ? 256 - (n - 1320) * 230 / 1320
                                : (n < 2970) ? 26
                                             : 128;
        plant_step_scaled(r, &g, 1000, gain_q8);
        if (n < 2970) {
            const int32_t k3 = fw_ctl_k3_centi_rad(&r->app.ctl);
            k3_top = (k3 > k3_top) ? k3 : k3_top;
        }
    }
    const int32_t k3_after_kick = fw_ctl_k3_centi_rad(&r->app.ctl);
    return r->last_mode == SF_MODE_ADAPTIVE && k3_top == 9000 && k3_after_kick > 5500 && k3_after_kick < 6500 &&
           r->app.ctl.gain_updates > 20u && r->v_max_seen <= 1400000 && r->app.counts.rejected_cmds == 0u;
}

/*
 * Authentication under attack: TRACKING, then for 500 steps an unsigned OFF
 * and forged authenticators with every sensor frame, and the recorded
 * authentic TRACKING played back; the mode holds, every step is answered,
 * each cause is counted; the operator's OFF at the end is taken.
 */
static bool auth(pil_rig_t *r)
{
    if (!rig_init(r, 1000u)) {
        return false;
    }
    const sf_ctrl_mode_t arm = {.mode = SF_MODE_TRACKING, .wc_fixed_mrad_s = 34558, .mu_c_milli_s = 1000,
                                .k3_centi_rad = 3000};
    const sf_ctrl_mode_t off = {.mode = SF_MODE_OFF};
    sf_frame_t armed;
    if (sf_pack(SF_MSG_CTRL_MODE, &arm, r->mode_alive++, &armed) != SF_OK) {
        return false;
    }
    deliver_signed(r, &armed);
    const sf_frame_t recorded = auth_for(r, &armed, r->freshness, 0u);
    pil_gen_t g;
    gen_init(&g, 5000, 11000u, 1000u);
    uint32_t answered = 0u;
    for (uint32_t n = 0u; n < 500u; n++) {
        const uint32_t before = r->app.counts.crc_errors;
        plant_step(r, &g, 0);
        answered += (r->last_mode == SF_MODE_TRACKING && r->app.counts.crc_errors == before) ? 1u : 0u;
        sf_frame_t forged_off;
        if (sf_pack(SF_MSG_CTRL_MODE, &off, (uint8_t)(r->mode_alive++ % 16u), &forged_off) != SF_OK) {
            return false;
        }
        deliver(r, &forged_off, false);
        for (uint32_t k = 1u; k <= 4u; k++) {
            const sf_frame_t forged = auth_for(r, &forged_off, r->freshness + 1u, k * 0x01010101u + n);
            deliver(r, &forged, false);
        }
        if (n % 100u == 50u) {
            deliver(r, &armed, false);
            deliver(r, &recorded, false);
        }
    }
    const fw_auth_counts_t *c = &r->app.auth.counts;
    const bool held = r->last_mode == SF_MODE_TRACKING && answered == 500u && c->bad_mac >= 400u &&
                      c->bad_mac + c->limited == 2000u + 0u && c->stale == 5u;
    sf_frame_t real_off;
    if (sf_pack(SF_MSG_CTRL_MODE, &off, (uint8_t)(r->mode_alive++ % 16u), &real_off) != SF_OK) {
        return false;
    }
    deliver_signed(r, &real_off);
    plant_step(r, &g, 0);
    return held && r->last_mode == SF_MODE_OFF;
}

/* The tracker alone on tones: 2, 7.77 and 29 Hz at 1 kHz. */
static bool tracker(pil_rig_t *r)
{
    const uint32_t tones_mhz[] = {2000u, 7770u, 29000u}; /* inside the 2..30 Hz band */
    memset(r, 0, sizeof *r);
    r->hash = 2166136261u;
    bool ok = true;
    for (unsigned i = 0; i < 3u; i++) {
        const fw_app_cfg_t cfg = rig_cfg(1000u);
        fw_zc_t zc;
        if (fw_zc_init(&zc, &cfg.ctl.tracker) != FW_ZC_OK) {
            return false;
        }
        pil_gen_t g;
        gen_init(&g, 5000, tones_mhz[i], 1000u);
        for (int n = 0; n < 8000; n++) {
            gen_step(&g);
            if (fw_zc_step(&zc, 1500 + (int32_t)(g.y / 65536), 1u)) {
                const uint32_t p = fw_zc_period_q16(&zc);
                const uint8_t bytes[4] = {(uint8_t)p, (uint8_t)(p >> 8), (uint8_t)(p >> 16), (uint8_t)(p >> 24)};
                for (unsigned k = 0; k < 4u; k++) {
                    r->hash = (r->hash ^ bytes[k]) * 16777619u;
                }
            }
        }
        /* the magic circle runs 2 asin(e/2) above e: compare within 1 % (the host tests hold 0.1 %) */
        const uint64_t expected_q16 = (UINT64_C(1000000) << 16) / tones_mhz[i]; /* 1e9 / (f dt) samples */
        const uint64_t got = fw_zc_period_q16(&zc);
        ok = ok && fw_zc_valid(&zc) && got * 100u > expected_q16 * 99u && got * 100u < expected_q16 * 101u;
    }
    return ok;
}

typedef struct {
    const char *name;
    bool (*run)(pil_rig_t *r);
} pil_scenario_t;

static const pil_scenario_t scenarios[] = {
    {"golden_330hz", golden_330hz},
    {"golden_1khz", golden_1khz},
    {"supervisor", supervisor},
    {"tracker", tracker},
    {"adaptive", adaptive},
    {"auth", auth},
};
#define PIL_SCENARIOS (sizeof scenarios / sizeof scenarios[0])

static pil_rig_t rig;

int main(int argc, char **argv)
{
    const bool emit = argc > 1 && strcmp(argv[1], "--emit") == 0;
#if defined(__arm__)
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enable, core clock, no interrupt */
    uint32_t worst = 0u, timed = 0u, auth_worst = 0u;
    uint64_t sum = 0u;
#endif
    unsigned passed = 0u, failed = 0u;
    if (emit) {
        printf("/* generated by the host build of tests/firmware/pil/pil_main.c --emit */\n#define PIL_EXPECTED {");
    }
    for (unsigned i = 0u; i < PIL_SCENARIOS; i++) {
        const bool checks = scenarios[i].run(&rig) && !rig.broken;
        bool ok = checks;
#if defined(__arm__)
        const bool same = rig.hash == expected_hash[i];
        ok = ok && same;
        printf("pil: %-13s hash %08lx %s, checks %s\n", scenarios[i].name, (unsigned long)rig.hash,
               same ? "= host" : "!= host", checks ? "ok" : "FAILED");
        worst = rig.instructions_max > worst ? rig.instructions_max : worst;
        auth_worst = rig.auth_instructions_max > auth_worst ? rig.auth_instructions_max : auth_worst;
        sum += rig.instructions_sum;
        timed += rig.steps_timed;
#else
        if (emit) {
            printf("%s0x%08lxu", i ? ", " : "", (unsigned long)rig.hash);
        } else {
            printf("pil: %-13s hash %08lx, checks %s\n", scenarios[i].name, (unsigned long)rig.hash,
                   checks ? "ok" : "FAILED");
        }
#endif
        if (ok) {
            passed++;
        } else {
            failed++;
        }
    }
    if (emit) {
        printf("}\n");
        return (int)failed;
    }
#if defined(__arm__)
    printf("fw_systick_instructions_per_step_max=%lu\nfw_systick_instructions_per_step_mean=%lu\n"
           "fw_systick_steps_timed=%lu\nfw_systick_instructions_per_ctrl_auth_max=%lu\n",
           (unsigned long)worst, (unsigned long)(timed ? sum / timed : 0u), (unsigned long)timed,
           (unsigned long)auth_worst);
#endif
    printf("%u passed, %u failed\n", passed, failed);
    return (int)failed;
}
