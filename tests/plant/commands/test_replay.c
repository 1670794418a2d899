/*
 * wingsim replay on logs written here: a controller that is the reference
 * law itself (refctl, its V sent as CTRL_CMD) agrees one step at a time to
 * the backward difference's error (5.6e-5 of V_max); the same commands one step late, or
 * with V scaled by 1 %, are found.  The log is candump -l, as hil/run
 * records it, with the mode-2 signal of a 4.9 Hz limit cycle.
 */
#include "sf_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "refctl.h"
#include "sf_canlog.h"
#include "sf_proto.h"

#define OUT SF_BUILD_DIR "/test-out/replay"
#define CONFIG SF_SOURCE_DIR "/plant/configs/hale.ini"
#define STEPS 1500

typedef enum { SAME, LATE, SCALED } fault_t;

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
            refctl_set_mode(&ctl, REFCTL_TRACKING);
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

/* replay_max_error_rel of `wingsim replay` on the log with `fault`. */
static double replay(fault_t fault)
{
    char log[256], cmd[1024], line[1024];
    snprintf(log, sizeof log, OUT "/can-%d.log", (int)fault);
    write_log(log, fault);
    snprintf(cmd, sizeof cmd, SF_BUILD_DIR "/wingsim replay " CONFIG " --log %s --speed 65", log);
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
    const double same = replay(SAME), late = replay(LATE), scaled = replay(SCALED);
    print_message("replay: the law itself %.1e, one step late %.1e, 1 %% scale %.1e of V_max\n", same, late, scaled);
    assert_true(same < 1e-4);
    assert_true(late > 1e-2);
    assert_true(scaled > 1e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_law_itself_agrees_and_a_delay_or_a_scale_does_not),
    };
    return cmocka_run_group_tests_name("plant/replay", tests, NULL, NULL);
}
