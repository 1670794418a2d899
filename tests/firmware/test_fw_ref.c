/*
 * The two double-precision references held to each other: fw_ref (tests/
 * firmware/fw_ref.c, the firmware's algorithm written plainly, which the
 * golden tests hold the fixed-point core to) and refctl (plant/control/
 * refctl.c with the firmware's discrete map, which the HIL harness and
 * wingsim replay hold the firmware to over CAN).  They are kept apart on
 * purpose: fw_ref follows the firmware's pipeline to the sample (the
 * crossing estimate's stage delays, the oscillator coefficient slewed in
 * its own space), refctl states the law as the paper's ODE discretised the
 * firmware's way, readable beside Eq. (18).  On the golden tests' flutter
 * signal they differ by those details only: V within 1.8e-2 of V_max at
 * worst and 2.2e-3 RMS over 10 s in TRACKING, 7.5e-3 and 1.0e-3 with
 * ADAPTIVE from 2.2 s (the bars a third above); a change of either law's
 * gains by a tenth moves them 10 to 30 times further apart, and the
 * discretised damping's 1/4 made 1/2 doubles the RMS.  So a commit that
 * changes one law and not the other fails here.
 */
#include "sf_test.h"

#include <math.h>

#include "fw_ref.h"
#include "fw_test_cfg.h"
#include "refctl.h"

#define FS_HZ 270.0
#define ADAPTIVE_FROM 600 /* samples: 2.2 s, the tracker long settled */

typedef struct {
    double worst, rms;
} gap_t;

/* Both references on the golden signal (11 Hz wobbling by 0.5 Hz about a drifting mean, in urad). */
static gap_t fly_both(bool adaptive)
{
    const fw_ctl_cfg_t cfg = fw_test_ctl_cfg(FS_HZ);
    const double dt = cfg.tracker.dt_us * 1e-6, v_max = cfg.v_max_uv * 1e-6;
    const fw_ref_cfg_t rcfg = fw_ref_cfg_of(&cfg);
    const refctl_cfg_t pcfg = { /* the same in SI units: y in rad, V in volts */
        .dt_s = dt, .mu_c = rcfg.mu_c, .k3 = cfg.gains_default.k3_centi_rad * 1e-2,
        .wc_fixed = cfg.gains_default.wc_fixed_mrad_s * 1e-3, .v_max = v_max, .v0 = cfg.v0_uv * 1e-6,
        .wc_rate = rcfg.wc_rate, .f_min_hz = rcfg.f_min_hz, .f_max_hz = rcfg.f_max_hz,
        .f_default_hz = rcfg.f_default_hz, .hyst_min = rcfg.hyst_min * 1e-6, .hyst_shift = rcfg.hyst_shift,
        .firmware_scheme = true, .k3_max = cfg.adapt_default.k3_max_centi_rad * 1e-2,
        .env_hold_s = cfg.adapt_default.env_hold_ms * 1e-3, .k3_release = rcfg.release,
        .v_limit = rcfg.v_limit * v_max, .mu_limit = rcfg.mu_limit,
        .amp_damping = (double)cfg.adapt_default.amp_damping_rad_s,
    };
    fw_ref_t fw;
    fw_ref_init(&fw, &rcfg);
    refctl_t plant;
    char err[256];
    if (refctl_init(&plant, &pcfg, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    refctl_set_mode(&plant, REFCTL_TRACKING);
    gap_t gap = {0.0, 0.0};
    double phase = 0.0, sum2 = 0.0;
    const long steps = lround(10.0 / dt);
    for (long n = 0; n < steps; n++) {
        const double t = (double)n * dt, f = 11.0 + 0.5 * sin(0.5 * t);
        phase += 2.0 * M_PI * f * dt;
        const double amp = 5000.0, dc = 2000.0 + 500.0 * sin(0.2 * t);
        const int32_t y = (int32_t)lround(dc + amp * sin(phase));
        const int32_t ydot = 50 * (int32_t)lround(amp * 2.0 * M_PI * f * cos(phase) / 50.0);
        if (adaptive && n == ADAPTIVE_FROM) {
            fw_ref_enter_adaptive(&fw);
            refctl_set_mode(&plant, REFCTL_ADAPTIVE);
        }
        const double a = fw_ref_step(&fw, y, ydot, 1);
        const double b = refctl_step(&plant, y * 1e-6, ydot * 1e-6) / v_max;
        gap.worst = fmax(gap.worst, fabs(a - b));
        sum2 += (a - b) * (a - b);
    }
    gap.rms = sqrt(sum2 / (double)steps);
    return gap;
}

static void test_the_two_references_fly_the_same_law(void **state)
{
    (void)state;
    const gap_t tracking = fly_both(false), adaptive = fly_both(true);
    print_message("fw_ref vs refctl: TRACKING worst %.1e RMS %.1e, ADAPTIVE worst %.1e RMS %.1e of V_max\n",
                  tracking.worst, tracking.rms, adaptive.worst, adaptive.rms);
    /* deterministic runs: bars a third above what was measured, below what a changed gain or step gives */
    assert_true(tracking.worst <= 2.5e-2 && tracking.rms <= 3e-3);
    assert_true(adaptive.worst <= 1e-2 && adaptive.rms <= 1.5e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_two_references_fly_the_same_law),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
