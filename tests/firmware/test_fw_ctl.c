/*
 * The saturation controller (firmware/core/fw_ctl): golden runs against the
 * double-precision reference (fw_ref), the K3 sign convention on a model of
 * the fluttering mode, and every mode and transition.
 */
#include "sf_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fw_ctl.h"
#include "fw_golden.h"
#include "fw_ref.h"
#include "fw_test_cfg.h"

#define Q31_ONE 2147483648.0

static fw_ctl_t make_ctl(double fs_hz)
{
    const fw_ctl_cfg_t cfg = fw_test_ctl_cfg(fs_hz);
    fw_ctl_t ctl;
    assert_int_equal(fw_ctl_init(&ctl, &cfg), FW_CTL_OK);
    return ctl;
}

static double v_fs(const fw_ctl_t *ctl)
{
    return ctl->v_q31 / Q31_ONE;
}

/* A fluttering mode-2 signal: 11 Hz wobbling by 0.5 Hz, about a drifting static deflection. */
typedef struct {
    double phase;
} lco_t;

static void lco_sample(lco_t *s, double t, double dt, int32_t *y_urad, int32_t *ydot_urad_s)
{
    const double f = 11.0 + 0.5 * sin(0.5 * t);
    s->phase += 2.0 * M_PI * f * dt;
    const double amp = 5000.0, dc = 2000.0 + 500.0 * sin(0.2 * t);
    *y_urad = (int32_t)lround(dc + amp * sin(s->phase));
    /* on the bus y2dot has a 50 urad/s resolution */
    *ydot_urad_s = 50 * (int32_t)lround(amp * 2.0 * M_PI * f * cos(s->phase) / 50.0);
}

/* A golden run's two controllers at fs_hz, both in TRACKING: the firmware's and its double reference. */
typedef struct {
    fw_ctl_cfg_t cfg;
    double dt;
    fw_ctl_t ctl;
    fw_ref_cfg_t rcfg;
    fw_ref_t ref;
} golden_rig_t;

static void golden_rig(golden_rig_t *g, double fs_hz)
{
    g->cfg = fw_test_ctl_cfg(fs_hz);
    g->dt = g->cfg.tracker.dt_us * 1e-6;
    assert_int_equal(fw_ctl_init(&g->ctl, &g->cfg), FW_CTL_OK);
    g->rcfg = fw_ref_cfg_of(&g->cfg);
    fw_ref_init(&g->ref, &g->rcfg);
    assert_int_equal(fw_ctl_set_mode(&g->ctl, FW_CTL_TRACKING, 0), FW_CTL_OK);
}

static void golden(double fs_hz)
{
    golden_rig_t g;
    golden_rig(&g, fs_hz);
    lco_t sig = {0};
    fw_golden_t gold = {0};
    double v_peak = 0.0;
    const long steps = lround(10.0 / g.dt);
    int clamped = 0;
    for (long n = 0; n < steps; n++) {
        int32_t y, ydot;
        lco_sample(&sig, (double)n * g.dt, g.dt, &y, &ydot);
        (void)fw_ctl_step(&g.ctl, y, ydot, 1, (uint32_t)n * g.cfg.tracker.dt_us);
        const double r = fw_ref_step(&g.ref, y, ydot, 1);
        fw_golden_add(&gold, v_fs(&g.ctl), r);
        v_peak = fmax(v_peak, fabs(r));
        clamped += g.ctl.clamped;
    }
    print_message("ctl golden at %4.0f Hz, 10 s TRACKING: max |V - V_ref| %.2e of full scale, SNR %.1f dB "
                  "(peak |V| %.3f FS, %d clamped steps); wc %u mrad/s, tracked %u mHz\n",
                  fs_hz, gold.err_max, fw_golden_snr_db(&gold), v_peak, clamped, fw_ctl_wc_mrad_s(&g.ctl),
                  fw_ctl_f_flutter_mhz(&g.ctl));
    assert_true(v_peak > 0.05); /* the law did something worth comparing */
    fw_golden_assert(&gold);
}

/*
 * ADAPTIVE against the same reference with its schedule (fw_ref.h): TRACKING
 * for 3 s, then ADAPTIVE while the flutter holds, falls to a tenth and is
 * kicked back to half; the poll's slow work (fw_ctl_poll) runs after
 * every sample, as fw_main's poll does between two.  The same bars as the
 * TRACKING goldens for V, and K3 within 0.5 % of the reference's throughout.
 */
static void test_golden_adaptive(void **state)
{
    (void)state;
    const double fs_hz = 1000.0;
    golden_rig_t g;
    golden_rig(&g, fs_hz);
    lco_t sig = {0};
    fw_golden_t gold = {0};
    double k3_err = 0.0, k3_top = 0.0, v_peak = 0.0;
    int limited = 0;
    const long steps = lround(20.0 / g.dt);
    for (long n = 0; n < steps; n++) {
        const double t = (double)n * g.dt;
        if (n == lround(3.0 / g.dt)) {
            assert_int_equal(fw_ctl_set_mode(&g.ctl, FW_CTL_ADAPTIVE, (uint32_t)n * g.cfg.tracker.dt_us), FW_CTL_OK);
            fw_ref_enter_adaptive(&g.ref);
        }
        const double scale = (t < 6.0) ? 1.0 : (t < 12.0) ? 1.0 - 0.9 * (t - 6.0) / 6.0 : (t < 15.0) ? 0.1 : 0.5;
        int32_t y, ydot;
        lco_sample(&sig, t, g.dt, &y, &ydot);
        y = (int32_t)lround(y * scale);
        ydot = 50 * (int32_t)lround(ydot * scale / 50.0);
        (void)fw_ctl_step(&g.ctl, y, ydot, 1, (uint32_t)n * g.cfg.tracker.dt_us);
        fw_ctl_poll(&g.ctl);
        limited += g.ref.adapting && g.ref.v * g.ref.v + g.ref.u * g.ref.u > g.rcfg.v_limit * g.rcfg.v_limit;
        fw_golden_add(&gold, v_fs(&g.ctl), fw_ref_step(&g.ref, y, ydot, 1));
        v_peak = fmax(v_peak, fabs(g.ref.v));
        const double k3_ref = g.ref.k3_next * 1e8; /* for the next sample, as the firmware's; per urad -> 10^-2 1/rad */
        k3_err = fmax(k3_err, fabs(fw_ctl_k3_centi_rad(&g.ctl) - k3_ref) / k3_ref);
        k3_top = fmax(k3_top, k3_ref);
    }
    print_message("ctl golden ADAPTIVE at 1 kHz, 20 s: max |V - V_ref| %.2e of full scale, SNR %.1f dB; K3 up to "
                  "%.0f 1/rad (from %.0f, ceiling %.0f), worst K3 error %.2e; %u gain updates; peak |V| %.2f FS, "
                  "%d steps past the limiter's %.2f\n",
                  gold.err_max, fw_golden_snr_db(&gold), k3_top * 1e-2, g.cfg.gains_default.k3_centi_rad * 1e-2,
                  g.cfg.adapt_default.k3_max_centi_rad * 1e-2, k3_err, g.ctl.gain_updates, v_peak, limited,
                  g.rcfg.v_limit);
    assert_true(limited > 100); /* the limiter was exercised */
    assert_true(k3_top > 2.0 * g.cfg.gains_default.k3_centi_rad); /* the schedule did climb */
    assert_true(k3_err < 1e-3);
    fw_golden_assert(&gold);
}

/*
 * The poll's slow work is the step's when no poll ran: a controller polled after every sample and one
 * never polled give the same V, bit for bit, through TRACKING's retunes and ADAPTIVE's amplitude damping
 * and limiter (the
 * gain schedule itself is the poll's alone: without polls K3 stays at its base, so both stay in
 * TRACKING's K3 here by giving ADAPTIVE a ceiling equal to its base).
 */
static void test_the_poll_changes_no_sample(void **state)
{
    (void)state;
    fw_ctl_cfg_t cfg = fw_test_ctl_cfg(1000.0);
    cfg.adapt_default.k3_max_centi_rad = (uint16_t)cfg.gains_default.k3_centi_rad;
    fw_ctl_t polled, unpolled;
    assert_int_equal(fw_ctl_init(&polled, &cfg), FW_CTL_OK);
    assert_int_equal(fw_ctl_init(&unpolled, &cfg), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&polled, FW_CTL_ADAPTIVE, 0), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&unpolled, FW_CTL_ADAPTIVE, 0), FW_CTL_OK);
    lco_t a = {0}, b = {0};
    int limited = 0, damped = 0;
    for (long n = 0; n < 10000; n++) {
        int32_t y, ydot;
        lco_sample(&a, (double)n * 1e-3, 1e-3, &y, &ydot);
        const int32_t v1 = fw_ctl_step(&polled, y, ydot, 1, (uint32_t)n * 1000u);
        fw_ctl_poll(&polled);
        const int64_t v_q28 = polled.osc.v_q31 >> 3, u_q28 = polled.osc.u_q28;
        limited += v_q28 * v_q28 + u_q28 * u_q28 > polled.limit_q56;
        damped += polled.amp_g_q31 > 0;
        lco_sample(&b, (double)n * 1e-3, 1e-3, &y, &ydot);
        const int32_t v2 = fw_ctl_step(&unpolled, y, ydot, 1, (uint32_t)n * 1000u);
        assert_int_equal(v1, v2);
    }
    assert_true(limited > 100 && damped > 5000 && polled.zc.accepted > 10u); /* every path was exercised */
}

static void test_golden_330_hz(void **state)
{
    (void)state;
    golden(330.0);
}

static void test_golden_1_khz(void **state)
{
    (void)state;
    golden(1000.0);
}

/*
 * The fluttering mode as a self-excited oscillator with a limit cycle
 * (negative linear damping, amplitude-limited): yddot - e w (1 - (y/A)^2) ydot
 * + w^2 y = a2K1 tanh(K2 V^2), V held over each sample as the actuator does.
 */
typedef struct {
    double y, ydot;
} flutter_mode_t;

static void mode_advance(flutter_mode_t *m, double torque, double dt)
{
    const double w = 2.0 * M_PI * 11.0, e = 0.02, a = 0.01;
    const int sub = 8;
    const double h = dt / sub;
    for (int i = 0; i < sub; i++) {
        double k[4][2];
        double s[2] = {m->y, m->ydot};
        for (int j = 0; j < 4; j++) {
            const double c = (j == 0) ? 0.0 : (j == 3) ? 1.0 : 0.5;
            const double y = m->y + c * h * (j ? k[j - 1][0] : 0.0), yd = m->ydot + c * h * (j ? k[j - 1][1] : 0.0);
            k[j][0] = yd;
            k[j][1] = e * w * (1.0 - (y / a) * (y / a)) * yd - w * w * y + torque;
        }
        s[0] += h / 6.0 * (k[0][0] + 2 * k[1][0] + 2 * k[2][0] + k[3][0]);
        s[1] += h / 6.0 * (k[0][1] + 2 * k[1][1] + 2 * k[2][1] + k[3][1]);
        m->y = s[0];
        m->ydot = s[1];
    }
}

typedef struct {
    double amplitude;      /* half peak-to-peak of y over the last 2 s, rad */
    double clamped_share;  /* of the steps in the last 2 s */
} closed_loop_t;

/* 40 s; control (TRACKING) from t = 5 s unless `control` is false. */
static closed_loop_t closed_loop(double a2k1, int32_t k3_centi, bool control)
{
    const double fs = 1000.0, dt = 1.0 / fs, k2 = 1.0 / 1e12; /* 1/V^2, V in uV */
    fw_ctl_cfg_t cfg = fw_test_ctl_cfg(fs);
    cfg.gains_min.k3_centi_rad = -30000;
    fw_ctl_t ctl;
    assert_int_equal(fw_ctl_init(&ctl, &cfg), FW_CTL_OK);
    const fw_ctl_gains_t gains = {.wc_fixed_mrad_s = 34558, .mu_c_milli_s = 3000, .k3_centi_rad = k3_centi};
    assert_int_equal(fw_ctl_set_gains(&ctl, &gains), FW_CTL_OK);
    flutter_mode_t m = {0.001, 0.0};
    closed_loop_t out = {0};
    double lo = 1e9, hi = -1e9;
    int clamped = 0, counted = 0;
    const long steps = lround(40.0 / dt), on = lround(5.0 / dt);
    for (long n = 0; n < steps; n++) {
        const uint32_t now = (uint32_t)n * 1000u;
        if (n == on && control) {
            assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, now), FW_CTL_OK);
        }
        const int32_t v_uv = fw_ctl_step(&ctl, (int32_t)lround(m.y * 1e6), (int32_t)lround(m.ydot * 1e6), 1, now);
        const double v = v_uv;
        mode_advance(&m, a2k1 * tanh(k2 * v * v), dt);
        if (n >= steps - lround(2.0 / dt)) {
            lo = fmin(lo, m.y);
            hi = fmax(hi, m.y);
            clamped += ctl.clamped;
            counted++;
        }
    }
    out.amplitude = 0.5 * (hi - lo);
    out.clamped_share = (double)clamped / counted;
    return out;
}

static void test_k3_with_the_sign_of_alpha2_k1_k2_suppresses_flutter(void **state)
{
    (void)state;
    const double signs[] = {1.0, -1.0};
    for (int i = 0; i < 2; i++) {
        const double a2k1 = 50.0 * signs[i];
        const closed_loop_t open = closed_loop(a2k1, 0, false);
        const closed_loop_t right = closed_loop(a2k1, (int32_t)(10000 * signs[i]), true);
        const closed_loop_t wrong = closed_loop(a2k1, (int32_t)(-10000 * signs[i]), true);
        print_message("ctl on the mode model, alpha2 K1 %+.0f: LCO %.2f mrad uncontrolled; K3 %+d: %.2f mrad "
                      "(V clamped %.0f %%), K3 %+d: %.2f mrad (V clamped %.0f %%)\n",
                      a2k1, 1e3 * open.amplitude, (int)(100 * signs[i]), 1e3 * right.amplitude,
                      100 * right.clamped_share, (int)(-100 * signs[i]), 1e3 * wrong.amplitude,
                      100 * wrong.clamped_share);
        assert_true(right.amplitude < 0.6 * open.amplitude);
        assert_true(wrong.amplitude > open.amplitude);
        assert_true(wrong.clamped_share > 0.2);
    }
}

static void run_tone(fw_ctl_t *ctl, double fs, double f_hz, double seconds, uint32_t *now)
{
    const uint32_t dt_us = ctl->dt_us;
    for (long n = 0; n < lround(seconds * fs); n++) {
        const double t = *now * 1e-6;
        (void)fw_ctl_step(ctl, (int32_t)lround(1000.0 + 5000.0 * sin(2 * M_PI * f_hz * t)),
                          (int32_t)lround(5000.0 * 2 * M_PI * f_hz * cos(2 * M_PI * f_hz * t)), 1, *now);
        *now += dt_us;
    }
}

static void test_off_outputs_zero_while_the_tracker_runs(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    uint32_t now = 0;
    for (int n = 0; n < 3000; n++) {
        const double t = n * 1e-3;
        assert_int_equal(fw_ctl_step(&ctl, (int32_t)lround(5000 * sin(2 * M_PI * 11.3 * t)), 1000, 1, now), 0);
        now += 1000u;
    }
    assert_int_equal(ctl.mode, FW_CTL_OFF);
    assert_true(fw_zc_valid(&ctl.zc));
    assert_int_between(fw_ctl_f_flutter_mhz(&ctl), 11289, 11311); /* 11.3 Hz within 0.1 % */
    assert_int_equal(fw_ctl_wc_mrad_s(&ctl), 0);
}

static void test_activation_seeds_v0(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_FIXED, 0), FW_CTL_OK);
    assert_int_equal(fw_ctl_v_uv(&ctl), FW_TEST_V0_UV);
    assert_int_equal(fw_ctl_wc_mrad_s(&ctl), 34558);
}

/*
 * FIXED mode against the continuous Eq. (18) with K3 = 0, Vddot + mu Vdot +
 * wc^2 V = 0: V oscillates at w_d = sqrt(wc^2 - mu^2/4) and its envelope
 * decays as e^(-mu t / 2).  At wc T = 0.36 (120 rad/s at 330 Hz) the
 * uncompensated scheme ran theta^2/24 = 0.55 % fast, and mu T / 4 more with
 * damping; with theta = 2 sin(wc T / 2) (1 - mu T / 4) the frequency is
 * right to the series' truncation and the Q31 rounding.  The decay is
 * first-order in T (the step's damping factor is 1 - mu T): within mu T of
 * the continuous rate.  Frequency from interpolated upward zero crossings,
 * decay from the RMS over the first and the last ten periods.
 */
static void test_fixed_mode_matches_the_continuous_law(void **state)
{
    (void)state;
    const double fs = 330.0;
    const double wcs[] = {31.416, 120.0, 120.0}, mus[] = {0.0, 2.0, 6.0}; /* mu T up to 0.018 */
    enum { STEPS = 990 };
    for (size_t i = 0; i < 3; i++) {
        const fw_ctl_gains_t gains = {.wc_fixed_mrad_s = (uint32_t)lround(wcs[i] * 1e3),
                                      .mu_c_milli_s = (uint32_t)lround(mus[i] * 1e3), .k3_centi_rad = 0};
        fw_ctl_t ctl = make_ctl(fs);
        const double dt = ctl.dt_us * 1e-6;
        assert_int_equal(fw_ctl_set_gains(&ctl, &gains), FW_CTL_OK);
        assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_FIXED, 0), FW_CTL_OK);
        static double v[STEPS + 1];
        v[0] = v_fs(&ctl);
        double first = -1.0, last = -1.0;
        int crossings = 0;
        /* a run of at most e^-6 of decay: further, V nears its Q31 resolution */
        const int steps = (mus[i] > 0.0) ? (int)fmin(STEPS, 12.0 / mus[i] / dt) : STEPS;
        for (int n = 1; n <= steps; n++) {
            (void)fw_ctl_step(&ctl, 0, 0, 1, (uint32_t)n * ctl.dt_us);
            v[n] = v_fs(&ctl);
            if (v[n - 1] < 0 && v[n] >= 0) {
                const double t = (n - 1 + (-v[n - 1]) / (v[n] - v[n - 1])) * dt;
                first = (first < 0) ? t : first;
                last = t;
                crossings++;
            }
        }
        const double w_d = sqrt(wcs[i] * wcs[i] - 0.25 * mus[i] * mus[i]);
        const double w = 2 * M_PI * (crossings - 1) / (last - first);
        const int window = (int)lround(10.0 * 2.0 * M_PI / w_d / dt);
        double early = 0.0, late = 0.0;
        for (int n = 0; n < window; n++) {
            early += v[n] * v[n];
            late += v[steps - window + n] * v[steps - window + n];
        }
        const double decay = -log(sqrt(late / early)) / ((steps - window) * dt);
        print_message("ctl: FIXED wc %.3f rad/s (wc T %.3f), mu %4.1f: w %.6f against the continuous %.6f (%+.1e); "
                      "envelope decays at %.4f 1/s against %.4f\n",
                      wcs[i], wcs[i] * dt, mus[i], w, w_d, w / w_d - 1.0, decay, 0.5 * mus[i]);
        assert_true(crossings > 10);
        assert_double_near(w / w_d, 1.0, 6e-5); /* fw_osc.h's claim */
        assert_double_near(decay, 0.5 * mus[i], 0.5 * mus[i] * mus[i] * dt + 2e-3);
    }
}

static void test_tracking_wc_is_half_the_flutter_frequency(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(330.0);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, 0), FW_CTL_OK);
    uint32_t now = 0;
    run_tone(&ctl, 330.0, 12.7, 5.0, &now);
    const double expected = M_PI * 12.7 * 1e3; /* wc = (2 pi f) / 2, mrad/s */
    print_message("ctl: 12.7 Hz tracked as %u mHz, wc %u mrad/s (expected %.0f)\n", fw_ctl_f_flutter_mhz(&ctl),
                  fw_ctl_wc_mrad_s(&ctl), expected);
    assert_double_near(fw_ctl_wc_mrad_s(&ctl) / expected, 1.0, 1e-3);
}

static void test_fixed_to_tracking_is_bumpless_and_slewed(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    const fw_ctl_gains_t gains = {.wc_fixed_mrad_s = 25000, .mu_c_milli_s = 0, .k3_centi_rad = 0};
    assert_int_equal(fw_ctl_set_gains(&ctl, &gains), FW_CTL_OK);
    uint32_t now = 0;
    run_tone(&ctl, 1000.0, 11.0, 2.0, &now); /* the tracker warms up in OFF */
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_FIXED, now), FW_CTL_OK);
    run_tone(&ctl, 1000.0, 11.0, 1.0, &now);
    double biggest_step_before = 0.0, prev = v_fs(&ctl);
    for (int n = 0; n < 500; n++) {
        run_tone(&ctl, 1000.0, 11.0, 1e-3, &now);
        biggest_step_before = fmax(biggest_step_before, fabs(v_fs(&ctl) - prev));
        prev = v_fs(&ctl);
    }
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, now), FW_CTL_OK);
    uint32_t wc_prev = fw_ctl_wc_mrad_s(&ctl);
    double biggest_step_after = 0.0;
    const double max_wc_change = 50.0 * 1e-3 * 1e3 + 2.0; /* 50 rad/s^2 over 1 ms, in mrad/s, + rounding */
    for (int n = 0; n < 2000; n++) {
        run_tone(&ctl, 1000.0, 11.0, 1e-3, &now);
        biggest_step_after = fmax(biggest_step_after, fabs(v_fs(&ctl) - prev));
        prev = v_fs(&ctl);
        const uint32_t wc = fw_ctl_wc_mrad_s(&ctl);
        assert_true(fabs((double)wc - (double)wc_prev) <= max_wc_change);
        wc_prev = wc;
    }
    print_message("ctl: FIXED -> TRACKING: largest |dV| a step %.2e before, %.2e after; wc %u mrad/s\n",
                  biggest_step_before, biggest_step_after, wc_prev);
    assert_true(biggest_step_after <= 1.6 * biggest_step_before); /* wc 25 -> 34.6 rad/s raises |dV| by 1.4 */
    assert_double_near(wc_prev / (M_PI * 11e3), 1.0, 1e-3);
}

static void fade_check(fw_ctl_t *ctl, uint32_t start_us, bool failsafe)
{
    const double from = fabs(v_fs(ctl));
    assert_true(from > 0.0);
    uint32_t now = start_us;
    if (failsafe) {
        fw_ctl_failsafe(ctl, now);
        assert_int_equal(ctl->mode, FW_CTL_FAILSAFE);
    } else {
        assert_int_equal(fw_ctl_set_mode(ctl, FW_CTL_OFF, now), FW_CTL_OK);
    }
    const uint32_t fade_us = 200000;
    for (int n = 0; n < 400; n++) {
        now += 1000u;
        (void)fw_ctl_step(ctl, 0, 0, 1, now);
        const double elapsed = (now - start_us) * 1e-6;
        /* linear in time from where V was: no step, no overshoot, and not faster */
        const double line = from * fmax(0.0, 1.0 - elapsed / (fade_us * 1e-6));
        assert_true(fabs(v_fs(ctl)) <= line + 1e-9);
        assert_true(fabs(v_fs(ctl)) >= line - 1e-6);
        if (now - start_us >= fade_us) {
            assert_int_equal(fw_ctl_v_uv(ctl), 0);
        }
    }
    assert_false(fw_ctl_output_live(ctl));
}

static void test_failsafe_fades_to_zero_in_bounded_time_and_stays(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    uint32_t now = 0;
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, now), FW_CTL_OK);
    run_tone(&ctl, 1000.0, 11.0, 3.0, &now);
    fade_check(&ctl, now, true);
    /* idle (no samples) keeps it at 0 */
    assert_int_equal(fw_ctl_idle(&ctl, now + 5000000u), 0);
    assert_int_equal(ctl.mode, FW_CTL_FAILSAFE);
    /* re-armed by a new mode, seeded again */
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, now), FW_CTL_OK);
    assert_int_equal(fw_ctl_v_uv(&ctl), FW_TEST_V0_UV);
}

static void test_off_from_an_active_mode_fades(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    uint32_t now = 0;
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_FIXED, now), FW_CTL_OK);
    run_tone(&ctl, 1000.0, 11.0, 3.0, &now);
    fade_check(&ctl, now, false);
}

static void test_rearm_during_a_fade_is_bumpless(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    uint32_t now = 0;
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, now), FW_CTL_OK);
    run_tone(&ctl, 1000.0, 11.0, 3.0, &now);
    for (int n = 0; n < 5000 && fabs(v_fs(&ctl)) < 0.05; n++) { /* wait for a sizeable V (bounded) */
        run_tone(&ctl, 1000.0, 11.0, 1e-3, &now);
    }
    assert_true(fabs(v_fs(&ctl)) >= 0.05);
    fw_ctl_failsafe(&ctl, now);
    run_tone(&ctl, 1000.0, 11.0, 0.02, &now);
    const int32_t fading = fw_ctl_v_uv(&ctl);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, now), FW_CTL_OK);
    assert_int_equal(fw_ctl_v_uv(&ctl), fading);
}

static void test_gains_outside_the_bounds_change_nothing(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    const fw_ctl_t before = ctl;
    const fw_ctl_gains_t bad[] = {
        {.wc_fixed_mrad_s = 4999, .mu_c_milli_s = 1000, .k3_centi_rad = 3000},
        {.wc_fixed_mrad_s = 120001, .mu_c_milli_s = 1000, .k3_centi_rad = 3000},
        {.wc_fixed_mrad_s = 30000, .mu_c_milli_s = 20001, .k3_centi_rad = 3000},
        {.wc_fixed_mrad_s = 30000, .mu_c_milli_s = 1000, .k3_centi_rad = -1}, /* wrong sign for this wing */
        {.wc_fixed_mrad_s = 30000, .mu_c_milli_s = 1000, .k3_centi_rad = 30001},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(fw_ctl_set_gains(&ctl, &bad[i]), FW_CTL_ERR_BOUNDS);
        assert_memory_equal(&ctl, &before, sizeof ctl);
    }
    const fw_ctl_gains_t good = {.wc_fixed_mrad_s = 120000, .mu_c_milli_s = 0, .k3_centi_rad = 30000};
    assert_int_equal(fw_ctl_set_gains(&ctl, &good), FW_CTL_OK);
    assert_int_equal(ctl.gains.k3_centi_rad, 30000);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_FAILSAFE, 0), FW_CTL_ERR_ARG);
    assert_int_equal(fw_ctl_set_mode(&ctl, (fw_ctl_mode_t)7, 0), FW_CTL_ERR_ARG);
}

static void test_clamping_is_counted_and_bounded(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    const fw_ctl_gains_t hard = {.wc_fixed_mrad_s = 34558, .mu_c_milli_s = 0, .k3_centi_rad = 30000};
    assert_int_equal(fw_ctl_set_gains(&ctl, &hard), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, 0), FW_CTL_OK);
    uint32_t now = 0;
    uint32_t flagged = 0;
    for (int n = 0; n < 5000; n++) {
        run_tone(&ctl, 1000.0, 11.0, 1e-3, &now);
        if (ctl.clamped) {
            flagged++;
            /* a clamped step holds V at the clamp itself, not somewhere below it */
            assert_int_equal(abs(fw_ctl_v_uv(&ctl)), FW_TEST_V_MAX_UV);
        }
    }
    print_message("ctl: K3 300 1/rad: %u of 5000 steps clamped\n", (unsigned)flagged);
    assert_true(flagged > 100u);
    assert_int_equal(ctl.clamp_steps, flagged);
}

/*
 * After d - 1 lost frames one step of d theta stands for d steps (fw_ctl.h):
 * against the d true steps its state is off by about (d^2 - d) theta^2 / 2.
 * Measured here on FIXED (K3 = 0, mu = 0) at the reference wing's wc T =
 * 0.057: every fourth sample only (d = 4) against every sample, the state
 * after each gap compared with the one that saw all samples, restarted from
 * it each time.  And past the bound (d theta > 1/4, where one step is no
 * longer stable near d theta = 2): at wc T = 0.36 a run of d = 15 gaps keeps
 * V bounded and never clamps; one unbounded step of 15 theta = 5.4 rad would
 * have amplified V at every gap.
 */
static void test_lost_frames_one_step_error_and_bound(void **state)
{
    (void)state;
    const double fs = 1e6 / 3692.0;
    const int ds[] = {2, 3, 4};
    for (size_t i = 0; i < 3; i++) {
        fw_ctl_t every = make_ctl(fs);
        const double theta = 0.057, dt = every.dt_us * 1e-6;
        const fw_ctl_gains_t gains = {.wc_fixed_mrad_s = (uint32_t)lround(theta / dt * 1e3), .mu_c_milli_s = 0,
                                      .k3_centi_rad = 0};
        assert_int_equal(fw_ctl_set_gains(&every, &gains), FW_CTL_OK);
        assert_int_equal(fw_ctl_set_mode(&every, FW_CTL_FIXED, 0), FW_CTL_OK);
        double worst = 0.0;
        uint32_t now = 0;
        for (int gap = 0; gap < 200; gap++) {
            fw_ctl_t gapped = every;
            for (int k = 0; k < ds[i]; k++) {
                now += every.dt_us;
                (void)fw_ctl_step(&every, 0, 0, 1, now);
            }
            (void)fw_ctl_step(&gapped, 0, 0, (uint32_t)ds[i], now);
            const double dv = (gapped.osc.v_q31 - every.osc.v_q31) / Q31_ONE;
            const double du = 8.0 * (gapped.osc.u_q28 - every.osc.u_q28) / Q31_ONE;
            const double size = hypot(every.osc.v_q31 / Q31_ONE, 8.0 * every.osc.u_q28 / Q31_ONE);
            worst = fmax(worst, hypot(dv, du) / size);
        }
        const double d = ds[i], predicted = (d * d - d) * theta * theta / 2.0;
        print_message("ctl: d = %d at wc T %.3f: one step off d true steps by %.2e of the state (predicted %.2e)\n",
                      ds[i], theta, worst, predicted);
        assert_true(worst <= 1.25 * predicted);
        assert_true(worst >= 0.5 * predicted); /* it is one step of d theta, not d steps */
    }
    /* past the bound: at wc T = 0.36, gaps of d = 15 (15 theta = 5.4 rad; unbounded, the
     * saturating product makes that a step of theta ~ 1, whose map stretches the state: 41 %
     * measured) keep the state's size within 16 % of the seed (the scheme's own tilted ellipse
     * at this theta, with the 1/4 rad steps: +-10 % measured) */
    fw_ctl_t ctl = make_ctl(330.0);
    const fw_ctl_gains_t fast = {.wc_fixed_mrad_s = 120000, .mu_c_milli_s = 0, .k3_centi_rad = 0};
    assert_int_equal(fw_ctl_set_gains(&ctl, &fast), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_FIXED, 0), FW_CTL_OK);
    const double seed = v_fs(&ctl);
    double lo = 1.0, hi = 1.0;
    for (int gap = 0; gap < 300; gap++) {
        (void)fw_ctl_step(&ctl, 0, 0, 15, (uint32_t)gap * 15u * ctl.dt_us);
        const double size = hypot(v_fs(&ctl), 8.0 * ctl.osc.u_q28 / Q31_ONE) / seed;
        lo = fmin(lo, size);
        hi = fmax(hi, size);
    }
    print_message("ctl: 300 gaps of d = 15 at wc T 0.36: the state's size between %.4f and %.4f of the seed, "
                  "%u clamped steps\n",
                  lo, hi, (unsigned)ctl.clamp_steps);
    assert_true(lo >= 1.0 - 0.16 && hi <= 1.0 + 0.16);
    assert_int_equal(ctl.clamp_steps, 0);
}

static void test_two_half_runs_equal_one_run(void **state)
{
    (void)state;
    fw_ctl_t whole = make_ctl(330.0), half = make_ctl(330.0);
    assert_int_equal(fw_ctl_set_mode(&whole, FW_CTL_TRACKING, 0), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&half, FW_CTL_TRACKING, 0), FW_CTL_OK);
    uint32_t t_whole = 0, t_half = 0;
    run_tone(&whole, 330.0, 11.0, 4.0, &t_whole);
    run_tone(&half, 330.0, 11.0, 2.0, &t_half);
    fw_ctl_t resumed;
    memcpy(&resumed, &half, sizeof resumed);
    run_tone(&resumed, 330.0, 11.0, 2.0, &t_half);
    assert_memory_equal(&whole, &resumed, sizeof whole);
}

/* Every configuration field just outside its range is refused. */
static void test_init_rejects_bad_configurations(void **state)
{
    (void)state;
    fw_ctl_t ctl;
    const fw_ctl_cfg_t good = fw_test_ctl_cfg(1000.0);
    assert_int_equal(fw_ctl_init(&ctl, &good), FW_CTL_OK);
    assert_int_equal(fw_ctl_init(NULL, &good), FW_CTL_ERR_ARG);
    assert_int_equal(fw_ctl_init(&ctl, NULL), FW_CTL_ERR_ARG);
    enum { N_BAD = 22 };
    fw_ctl_cfg_t bad[N_BAD];
    for (size_t i = 0; i < N_BAD; i++) {
        bad[i] = good;
    }
    bad[0].v0_uv = good.v_max_uv + 1;
    bad[1].v0_uv = 0;
    bad[2].v_max_uv = 0;
    bad[3].v_max_uv = 100000001;
    bad[4].wc_rate_mrad_s2 = 0;
    bad[5].wc_rate_mrad_s2 = 10000001;
    bad[6].fade_us = 999;
    bad[7].fade_us = 100000001;
    bad[8].gains_default.k3_centi_rad = -5;            /* below its own bounds */
    bad[9].gains_default.k3_centi_rad = 30001;         /* above them */
    bad[10].gains_max.wc_fixed_mrad_s = 800000;        /* wc dt above pi/4 */
    bad[11].gains_min.wc_fixed_mrad_s = 130000;        /* min above max */
    bad[12].gains_min.mu_c_milli_s = 30000;
    bad[13].gains_min.k3_centi_rad = 31000;
    bad[14].gains_min.k3_centi_rad = -32768;           /* beyond the bus field */
    bad[15].gains_max.k3_centi_rad = 32768;
    bad[16].gains_max.mu_c_milli_s = 0x80000000u;      /* above INT32_MAX */
    bad[17].gains_default.wc_fixed_mrad_s = 4999;
    bad[18].gains_default.wc_fixed_mrad_s = 120001;
    bad[19].gains_default.mu_c_milli_s = 20001;
    bad[20].gains_min.mu_c_milli_s = 2000;             /* above the default's 1000 */
    bad[21].gains_min.mu_c_milli_s = 1; /* the default mu_c (1000) stays inside: this one is fine */
    fw_ctl_cfg_t no_tracker = good;
    no_tracker.tracker.f_min_mhz = 0;
    assert_int_equal(fw_ctl_init(&ctl, &no_tracker), FW_CTL_ERR_ARG);
    for (size_t i = 0; i < N_BAD - 1; i++) {
        assert_int_equal(fw_ctl_init(&ctl, &bad[i]), FW_CTL_ERR_ARG);
    }
    assert_int_equal(fw_ctl_init(&ctl, &bad[N_BAD - 1]), FW_CTL_OK);
    /* and each gain bound at set_gains, from both sides */
    const fw_ctl_gains_t outside[] = {
        {.wc_fixed_mrad_s = 30000, .mu_c_milli_s = 0, .k3_centi_rad = 3000},     /* mu below 1 */
        {.wc_fixed_mrad_s = 30000, .mu_c_milli_s = 20001, .k3_centi_rad = 3000},
    };
    for (size_t i = 0; i < 2; i++) {
        assert_int_equal(fw_ctl_set_gains(&ctl, &outside[i]), FW_CTL_ERR_BOUNDS);
    }
    assert_int_equal(fw_ctl_set_gains(NULL, &outside[0]), FW_CTL_ERR_ARG);
    assert_int_equal(fw_ctl_set_gains(&ctl, NULL), FW_CTL_ERR_ARG);
    assert_int_equal(fw_ctl_set_mode(NULL, FW_CTL_OFF, 0), FW_CTL_ERR_ARG);
}

/* ADAPTIVE's bounds: every field of CTRL_ADAPT just outside the configured bounds, from either side,
 * is refused at set_adapt; every configured bound outside the documented range (fw_ctl.h) at init. */
static void test_adaptive_bounds_are_each_checked(void **state)
{
    (void)state;
    fw_ctl_cfg_t cfg = fw_test_ctl_cfg(1000.0);
    cfg.adapt_min = (fw_ctl_adapt_t){.k3_max_centi_rad = 100, .env_hold_ms = 50, .k3_release_pct = 5,
                                     .v_limit_pct = 10, .mu_limit_s = 5, .amp_damping_rad_s = 5};
    cfg.adapt_max = (fw_ctl_adapt_t){.k3_max_centi_rad = 20000, .env_hold_ms = 5000, .k3_release_pct = 90,
                                     .v_limit_pct = 90, .mu_limit_s = 50, .amp_damping_rad_s = 100};
    cfg.adapt_default = (fw_ctl_adapt_t){.k3_max_centi_rad = 9000, .env_hold_ms = 200, .k3_release_pct = 20,
                                         .v_limit_pct = 40, .mu_limit_s = 20, .amp_damping_rad_s = 60};
    fw_ctl_t ctl;
    assert_int_equal(fw_ctl_init(&ctl, &cfg), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_adapt(&ctl, &cfg.adapt_min), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_adapt(&ctl, &cfg.adapt_max), FW_CTL_OK);
    enum { N_FIELDS = 6 };
    for (int side = 0; side < 2; side++) {
        for (int field = 0; field < N_FIELDS; field++) {
            fw_ctl_adapt_t a = cfg.adapt_default;
            const fw_ctl_adapt_t *edge = (side == 0) ? &cfg.adapt_min : &cfg.adapt_max;
            const int step = (side == 0) ? -1 : 1;
            switch (field) {
            case 0: a.k3_max_centi_rad = (uint16_t)(edge->k3_max_centi_rad + step); break;
            case 1: a.env_hold_ms = (uint16_t)(edge->env_hold_ms + step); break;
            case 2: a.k3_release_pct = (uint8_t)(edge->k3_release_pct + step); break;
            case 3: a.v_limit_pct = (uint8_t)(edge->v_limit_pct + step); break;
            case 4: a.mu_limit_s = (uint8_t)(edge->mu_limit_s + step); break;
            default: a.amp_damping_rad_s = (uint8_t)(edge->amp_damping_rad_s + step); break;
            }
            if (fw_ctl_set_adapt(&ctl, &a) != FW_CTL_ERR_BOUNDS) {
                fail_msg("field %d %s its bound was accepted", field, side == 0 ? "below" : "above");
            }
        }
    }
    assert_int_equal(fw_ctl_set_adapt(NULL, &cfg.adapt_default), FW_CTL_ERR_ARG);
    assert_int_equal(fw_ctl_set_adapt(&ctl, NULL), FW_CTL_ERR_ARG);
    /* the configured bounds themselves, each just outside what fw_ctl.h documents */
    enum { N_BAD = 9 };
    fw_ctl_cfg_t bad[N_BAD];
    for (size_t i = 0; i < N_BAD; i++) {
        bad[i] = cfg;
    }
    bad[0].adapt_min.env_hold_ms = 9;
    bad[1].adapt_max.env_hold_ms = 60001;
    bad[2].adapt_max.k3_max_centi_rad = 32768;
    bad[3].adapt_max.k3_release_pct = 100;
    bad[4].adapt_min.v_limit_pct = 0;
    bad[5].adapt_max.v_limit_pct = 101;
    bad[6].adapt_max.mu_limit_s = 64;
    bad[7].adapt_max.amp_damping_rad_s = 128;
    bad[8].adapt_default.amp_damping_rad_s = 101; /* the default outside its own bounds */
    for (size_t i = 0; i < N_BAD; i++) {
        if (fw_ctl_init(&ctl, &bad[i]) != FW_CTL_ERR_ARG) {
            fail_msg("configuration %zu was accepted", i);
        }
    }
}

/* OFF when already OFF, FAILSAFE when already in it, and idle in an active mode change nothing. */
static void test_repeated_transitions_change_nothing(void **state)
{
    (void)state;
    fw_ctl_t ctl = make_ctl(1000.0);
    const fw_ctl_t at_rest = ctl;
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_OFF, 5), FW_CTL_OK);
    assert_memory_equal(&ctl, &at_rest, sizeof ctl);
    assert_false(fw_ctl_output_live(&ctl));
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_TRACKING, 0), FW_CTL_OK);
    assert_true(fw_ctl_output_live(&ctl));
    const int32_t v = fw_ctl_v_uv(&ctl);
    assert_int_equal(fw_ctl_idle(&ctl, 123456), v); /* no sample, active: V holds */
    fw_ctl_failsafe(&ctl, 1000);
    const fw_ctl_t failing = ctl;
    fw_ctl_failsafe(&ctl, 90000); /* a second entry does not restart the fade */
    assert_memory_equal(&ctl, &failing, sizeof ctl);
}


/* ADAPTIVE's edges: a bucket shorter than a sample or longer than 65535 of them is clamped; entering
 * ADAPTIVE again keeps its reference; with no flutter to divide by the schedule goes to K3_max; a poll
 * with no controller does nothing. */
static void test_adaptive_edges(void **state)
{
    (void)state;
    fw_ctl_cfg_t slow = fw_test_ctl_cfg(1000.0);
    slow.tracker.dt_us = 65535; /* 15 Hz: the band's top must fall under a quarter of it */
    slow.tracker.f_min_mhz = 200;
    slow.tracker.f_max_mhz = 3000;
    slow.tracker.f_default_mhz = 1000;
    slow.gains_min.wc_fixed_mrad_s = 1000; /* wc T < 1 rad at this step */
    slow.gains_default.wc_fixed_mrad_s = 5000;
    slow.gains_max.wc_fixed_mrad_s = 10000;
    fw_ctl_t ctl;
    assert_int_equal(fw_ctl_init(&ctl, &slow), FW_CTL_OK);
    fw_ctl_adapt_t a = slow.adapt_default;
    a.env_hold_ms = 10; /* 10 ms against a 65.5 ms sample: a bucket of one sample */
    assert_int_equal(fw_ctl_set_adapt(&ctl, &a), FW_CTL_OK);
    assert_int_equal(ctl.env.length, 1);

    fw_ctl_cfg_t fast = fw_test_ctl_cfg(1000.0);
    fast.tracker.dt_us = 100; /* 10 kHz: the band's bottom within the tracker's longest period */
    fast.tracker.f_min_mhz = 20000;
    fast.tracker.f_max_mhz = 30000;
    fast.tracker.f_default_mhz = 25000;
    fast.adapt_max.env_hold_ms = 10000;
    assert_int_equal(fw_ctl_init(&ctl, &fast), FW_CTL_OK);
    a = fast.adapt_default;
    a.env_hold_ms = 10000; /* 50,000 samples a bucket: inside */
    assert_int_equal(fw_ctl_set_adapt(&ctl, &a), FW_CTL_OK);
    assert_int_equal(ctl.env.length, 50000);
    fast.adapt_max.env_hold_ms = 60000;
    fast.adapt_default.env_hold_ms = 60000; /* 300,000 samples: clamped to the counter's 65535 */
    assert_int_equal(fw_ctl_init(&ctl, &fast), FW_CTL_OK);
    assert_int_equal(ctl.env.length, 65535);

    /* no flutter at all: the envelope is 0, so the schedule takes K3 to its ceiling */
    const fw_ctl_cfg_t cfg = fw_test_ctl_cfg(1000.0);
    assert_int_equal(fw_ctl_init(&ctl, &cfg), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_ADAPTIVE, 0), FW_CTL_OK);
    const uint32_t reference = ctl.a_ref_q8;
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_ADAPTIVE, 0), FW_CTL_OK); /* again: the reference stays */
    assert_int_equal(ctl.a_ref_q8, reference);
    for (uint32_t n = 1; n <= 1000u; n++) { /* 1 s of silence: five buckets of 100 ms */
        (void)fw_ctl_step(&ctl, 0, 0, 1, n * 1000u);
        fw_ctl_poll(&ctl);
    }
    assert_true(ctl.gain_updates > 0u);
    assert_int_equal(fw_ctl_k3_centi_rad(&ctl), (int32_t)cfg.adapt_default.k3_max_centi_rad);
    fw_ctl_poll(NULL);

    /* a negative K3 (the other sign convention): the schedule and the amplitude damping keep to |K3|,
     * the K3 in use keeps its sign, and the damping it adds is a damping (V stays bounded) */
    fw_ctl_cfg_t neg = fw_test_ctl_cfg(1000.0);
    neg.gains_min.k3_centi_rad = -30000;
    neg.gains_default.k3_centi_rad = -3000;
    assert_int_equal(fw_ctl_init(&ctl, &neg), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_ADAPTIVE, 0), FW_CTL_OK);
    int32_t v_peak = 0;
    for (uint32_t n = 1; n <= 2000u; n++) {
        const double t = n * 1e-3, w = 2 * M_PI * 11.0;
        const int32_t v = fw_ctl_step(&ctl, (int32_t)lround(5000 * sin(w * t)), (int32_t)lround(5000 * w * cos(w * t)),
                                      1, n * 1000u);
        fw_ctl_poll(&ctl);
        v_peak = (abs(v) > v_peak) ? abs(v) : v_peak;
        assert_true(fw_ctl_k3_centi_rad(&ctl) < 0);
    }
    assert_true(ctl.amp_g_q31 != 0);
    assert_true(v_peak <= FW_TEST_V_MAX_UV);

    /* K3 = 0: no coupling to schedule; ADAPTIVE keeps it 0 whatever the envelope does */
    assert_int_equal(fw_ctl_init(&ctl, &cfg), FW_CTL_OK);
    const fw_ctl_gains_t uncoupled = {.wc_fixed_mrad_s = 34558, .mu_c_milli_s = 1000, .k3_centi_rad = 0};
    assert_int_equal(fw_ctl_set_gains(&ctl, &uncoupled), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_adapt(&ctl, &cfg.adapt_default), FW_CTL_OK);
    assert_int_equal(fw_ctl_set_mode(&ctl, FW_CTL_ADAPTIVE, 0), FW_CTL_OK);
    for (uint32_t n = 1; n <= 1000u; n++) {
        const int32_t y = (n < 500u) ? (int32_t)lround(5000 * sin(0.069 * n)) : 0; /* the flutter, then none */
        (void)fw_ctl_step(&ctl, y, 0, 1, n * 1000u);
        fw_ctl_poll(&ctl);
        assert_int_equal(fw_ctl_k3_centi_rad(&ctl), 0);
    }
    assert_true(ctl.gain_updates > 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden_330_hz),
        cmocka_unit_test(test_golden_1_khz),
        cmocka_unit_test(test_golden_adaptive),
        cmocka_unit_test(test_the_poll_changes_no_sample),
        cmocka_unit_test(test_k3_with_the_sign_of_alpha2_k1_k2_suppresses_flutter),
        cmocka_unit_test(test_off_outputs_zero_while_the_tracker_runs),
        cmocka_unit_test(test_activation_seeds_v0),
        cmocka_unit_test(test_fixed_mode_matches_the_continuous_law),
        cmocka_unit_test(test_tracking_wc_is_half_the_flutter_frequency),
        cmocka_unit_test(test_fixed_to_tracking_is_bumpless_and_slewed),
        cmocka_unit_test(test_failsafe_fades_to_zero_in_bounded_time_and_stays),
        cmocka_unit_test(test_off_from_an_active_mode_fades),
        cmocka_unit_test(test_rearm_during_a_fade_is_bumpless),
        cmocka_unit_test(test_gains_outside_the_bounds_change_nothing),
        cmocka_unit_test(test_clamping_is_counted_and_bounded),
        cmocka_unit_test(test_lost_frames_one_step_error_and_bound),
        cmocka_unit_test(test_two_half_runs_equal_one_run),
        cmocka_unit_test(test_init_rejects_bad_configurations),
        cmocka_unit_test(test_adaptive_bounds_are_each_checked),
        cmocka_unit_test(test_adaptive_edges),
        cmocka_unit_test(test_repeated_transitions_change_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
