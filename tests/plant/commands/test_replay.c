/*
 * wingsim replay on logs written here: a controller that is the reference
 * law itself (refctl, its V sent as CTRL_CMD) agrees one step at a time to
 * the backward difference's error (5.6e-5 of V_max); the same commands one step late, or
 * with V scaled by 1 %, are found.  The log is candump -l, as hil/run
 * records it, with the mode-2 signal of a 4.9 Hz limit cycle, and the
 * operator's command signed with the test's key.  With --key the replay
 * takes what the firmware took: a rogue's OFF with a forged authenticator
 * in the log changes nothing (without the key it is taken, and found), and
 * a log whose TRACKING was never authentic is found.
 */
#include "sf_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "cli.h"
#include "fw_cmac.h"
#include "refctl.h"
#include "sf_canlog.h"
#include "sf_proto.h"
#include "sf_secoc.h"

#define OUT SF_BUILD_DIR "/test-out/replay"
#define CONFIG SF_SOURCE_DIR "/plant/configs/hale.ini"
#define KEY_FILE OUT "/operator.key"
#define STEPS 1500

/* SAME, LATE, SCALED: the firmware's commands; FORGED: its TRACKING came with a wrong MAC (the firmware
 * of this log took it: only a replay with the key can tell); ROGUE: an OFF with a forged MAC at step 600
 * that the firmware refused. */
typedef enum { SAME, LATE, SCALED, FORGED, ROGUE } fault_t;

static const uint8_t KEY[16] = {0x60, 0x3d, 0xeb, 0x10, 0x15, 0xca, 0x71, 0xbe,
                                0x2b, 0x73, 0xae, 0xf0, 0x85, 0x7d, 0x77, 0x81};

static void write_key(void)
{
    FILE *f = fopen(KEY_FILE, "w");
    assert_non_null(f);
    assert_int_equal(chmod(KEY_FILE, 0600), 0);
    for (int i = 0; i < 16; i++) {
        fprintf(f, "%02x", KEY[i]);
    }
    fputc('\n', f);
    assert_int_equal(fclose(f), 0);
}

/* The CTRL_AUTH for `command` at `freshness`, its MAC XORed with `flip`. */
static sf_frame_t authenticator(const sf_frame_t *command, uint32_t freshness, uint32_t flip)
{
    fw_cmac_t cmac;
    fw_cmac_init(&cmac, KEY);
    uint8_t data[SF_SECOC_DATA_LEN], tag[16];
    sf_secoc_data(command->id, command->data, freshness, data);
    assert_int_equal(fw_cmac(&cmac, data, sizeof data, tag), 0);
    const uint32_t mac = sf_secoc_mac(tag) ^ flip;
    const sf_ctrl_auth_t auth = {.subject = 0, .fresh_low = (int32_t)freshness, .mac_hi = (int32_t)(mac >> 16),
                                 .mac_lo = (int32_t)(mac & 0xffffu)};
    sf_frame_t frame;
    assert_int_equal(sf_ctrl_auth_pack(&auth, (uint8_t)freshness, &frame), SF_OK);
    return frame;
}

static void write_frame(FILE *f, long k, const sf_frame_t *frame)
{
    assert_int_equal(sf_canlog_write(f, 1700000000 + k / 1000, (int32_t)(k % 1000) * 1000, "vcan0", frame), 0);
}

/* A log of STEPS samples, TRACKING from step 100, the commands from refctl with `fault`. */
static void write_log(const char *path, fault_t fault)
{
    wing_config_t cfg;
    assert_int_equal(cli_load_config(CONFIG, &cfg), CLI_EXIT_OK);
    const double dt = wing_config_panel_chord(&cfg) / 65.0;
    refctl_cfg_t rc = cli_controller_cfg(&cfg, dt);
    rc.mu_c = 3.0;
    rc.k3 = 2.0;
    refctl_t ctl;
    char err[256];
    assert_int_equal(refctl_init(&ctl, &rc, err, sizeof err), 0);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    sf_frame_t frame;
    double previous = 0.0;
    for (long k = 1; k <= STEPS; k++) {
        const double w = 2.0 * M_PI * 4.9, t = (double)k * dt, amp = 0.6 * exp(-0.2 * t);
        const sf_wing_sense_t sense = {.step = (int32_t)(k % 4096), .y2_urad = (int32_t)lround(amp * sin(w * t) * 1e6),
                                       .y2dot_urad_s = (int32_t)lround(amp * w * cos(w * t) * 1e6)};
        sf_frame_t sense_frame;
        assert_true(sf_wing_sense_pack(&sense, (uint8_t)k, &sense_frame) >= SF_OK);
        write_frame(f, k, &sense_frame);
        if (k == 100) {
            const sf_ctrl_mode_t mode = {.mode = SF_MODE_TRACKING, .wc_fixed_mrad_s = 15394, .mu_c_milli_s = 3000,
                                         .k3_centi_rad = 200};
            assert_int_equal(sf_ctrl_mode_pack(&mode, 0, &frame), SF_OK);
            write_frame(f, k, &frame);
            const sf_frame_t auth = authenticator(&frame, 1u, fault == FORGED ? 0x00800000u : 0u);
            write_frame(f, k, &auth);
            refctl_set_mode(&ctl, REFCTL_TRACKING);
        }
        if (k == 600 && fault == ROGUE) {
            const sf_ctrl_mode_t off = {.mode = SF_MODE_OFF};
            assert_int_equal(sf_ctrl_mode_pack(&off, 1, &frame), SF_OK);
            write_frame(f, k, &frame);
            const sf_frame_t auth = authenticator(&frame, 2u, 0x1234u);
            write_frame(f, k, &auth);
        }
        /* the command answers the sample it has just seen, as the firmware's does */
        sf_seq_t seq;
        sf_wing_sense_t seen;
        assert_int_equal(sf_seq_init(&seq, 15), SF_OK);
        assert_int_equal(sf_wing_sense_unpack(&sense_frame, &seq, &seen), SF_OK);
        const double v = refctl_step(&ctl, 1e-6 * seen.y2_urad, 1e-6 * seen.y2dot_urad_s);
        const double sent = (fault == LATE) ? previous : (fault == SCALED) ? 1.01 * v : v;
        previous = v;
        const sf_ctrl_cmd_t cmd = {.mode = (k >= 100) ? SF_MODE_TRACKING : SF_MODE_OFF, .step = sense.step,
                                   .clamped = ctl.clamped, .v_uv = (int32_t)lround(sent * 1e6)};
        assert_int_equal(sf_ctrl_cmd_pack(&cmd, (uint8_t)k, &frame), SF_OK);
        write_frame(f, k, &frame);
    }
    fclose(f);
}

/* replay_max_error_rel of `wingsim replay` on the log with `fault`, with the key or without. */
static double replay(fault_t fault, bool with_key)
{
    char log[256], cmd[1024], line[1024];
    snprintf(log, sizeof log, OUT "/can-%d.log", (int)fault);
    write_log(log, fault);
    snprintf(cmd, sizeof cmd, SF_BUILD_DIR "/wingsim replay " CONFIG " --log %s --speed 65%s 2>/dev/null", log,
             with_key ? " --key " KEY_FILE : "");
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    double rel = NAN;
    while (fgets(line, sizeof line, p) != NULL) {
        const char *at = strstr(line, "replay_max_error_rel=");
        if (at != NULL) {
            rel = strtod(at + strlen("replay_max_error_rel="), NULL);
        }
    }
    assert_int_equal(pclose(p), 0);
    return rel;
}

static void test_the_law_itself_agrees_and_a_delay_or_a_scale_does_not(void **state)
{
    (void)state;
    assert_int_equal(system("mkdir -p " OUT), 0);
    write_key();
    const double same = replay(SAME, true), late = replay(LATE, true), scaled = replay(SCALED, true);
    print_message("replay: the law itself %.1e, one step late %.1e, 1 %% scale %.1e of V_max\n", same, late, scaled);
    assert_true(same < 1e-4);
    assert_true(late > 1e-2);
    assert_true(scaled > 1e-3);
}

static void test_the_key_decides_which_commands_are_taken(void **state)
{
    (void)state;
    assert_int_equal(system("mkdir -p " OUT), 0);
    write_key();
    const double rogue_keyed = replay(ROGUE, true), rogue_blind = replay(ROGUE, false);
    const double forged_keyed = replay(FORGED, true), forged_blind = replay(FORGED, false);
    print_message("replay: a rogue's forged OFF %.1e with the key, %.1e without; an unauthentic TRACKING %.1e with "
                  "the key, %.1e without\n",
                  rogue_keyed, rogue_blind, forged_keyed, forged_blind);
    assert_true(rogue_keyed < 1e-4);  /* refused, as the firmware refused it */
    assert_true(rogue_blind > 1e-2);  /* taken blind: the reference switched off */
    assert_true(forged_keyed > 1e-2); /* the firmware of this log took what the key refuses */
    assert_true(forged_blind < 1e-4);
}

/* A log that is not text ends the replay at once with its reason (it read /dev/zero forever once). */
static void test_a_log_that_is_not_text_is_refused(void **state)
{
    (void)state;
    FILE *p = popen("timeout 20 " SF_BUILD_DIR "/wingsim replay " CONFIG " --log /dev/zero --speed 65 2>&1", "r");
    assert_non_null(p);
    char out[1024];
    const size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    const int status = pclose(p);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 2);
    assert_non_null(strstr(out, "/dev/zero:1: a NUL byte: not a text file"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_law_itself_agrees_and_a_delay_or_a_scale_does_not),
        cmocka_unit_test(test_the_key_decides_which_commands_are_taken),
        cmocka_unit_test(test_a_log_that_is_not_text_is_refused),
    };
    return cmocka_run_group_tests_name("plant/replay", tests, NULL, NULL);
}
