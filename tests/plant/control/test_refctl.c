/*
 * The plant's reference controller (plant/control/refctl) on its own: the
 * saturation phenomenon on an ideal, externally excited two-mode system
 * (the paper's Section I, Oueini's experiments) against the first-order
 * averaged solution, FIXED against the continuous law, TRACKING's
 * frequency and slew limit, seeding, clamping, ADAPTIVE's envelope and gain
 * schedule, and bad configurations.
 */
#include "sf_test.h"

#include <math.h>
#include <string.h>

#include "refctl.h"

static refctl_cfg_t base_cfg(double dt)
{
    const refctl_cfg_t cfg = {.dt_s = dt, .mu_c = 2.0, .k3 = 50.0, .wc_fixed = M_PI * 5.0, .v_max = 100.0,
                              .v0 = 1e-3, .wc_rate = 50.0, .f_min_hz = 2.0, .f_max_hz = 30.0, .f_default_hz = 4.9,
                              .hyst_min = 1e-5, .hyst_shift = 2, .k3_max = 150.0, .env_hold_s = 0.4,
                              .v_limit = 100.0};
    return cfg;
}

/*
 * yddot + 2 zeta w ydot + w^2 y = F cos(W t) + aK1 tanh(K2 V^2), W = w = 2 wc,
 * with V from the controller in FIXED at wc = W / 2 (perfect tuning), V held
 * over each 1 ms step as the actuator does; the plant by RK4 in 8 sub-steps.
 * Returns the plant's and V's amplitudes over the last 20 s of 120.
 */
static void forced_two_mode(double force, double *plant_amp, double *v_amp)
{
    const double dt = 1e-3, w = 2.0 * M_PI * 5.0, zeta = 0.02, a_k1 = 10.0, k2 = 1.0;
    refctl_cfg_t cfg = base_cfg(dt);
    cfg.wc_fixed = 0.5 * w;
    refctl_t c;
    char err[256];
    assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
    refctl_set_mode(&c, REFCTL_FIXED);
    double y = 0.0, ydot = 0.0, v = 0.0, lo = 1e9, hi = -1e9, v_peak = 0.0;
    const long steps = 120000;
    for (long n = 0; n < steps; n++) {
        v = refctl_step(&c, y, ydot);
        const double torque = a_k1 * tanh(k2 * v * v), h = dt / 8.0;
        for (int s = 0; s < 8; s++) {
            const double t = (double)n * dt + s * h;
            double k[4][2], sy = y, sv = ydot;
            for (int j = 0; j < 4; j++) {
                const double c_ = (j == 0) ? 0.0 : (j == 3) ? 1.0 : 0.5;
                const double tt = t + c_ * h;
                const double yy = sy + (j ? c_ * h * k[j - 1][0] : 0.0), vv = sv + (j ? c_ * h * k[j - 1][1] : 0.0);
                k[j][0] = vv;
                k[j][1] = -2.0 * zeta * w * vv - w * w * yy + force * cos(w * tt) + torque;
            }
            y = sy + h / 6.0 * (k[0][0] + 2 * k[1][0] + 2 * k[2][0] + k[3][0]);
            ydot = sv + h / 6.0 * (k[0][1] + 2 * k[1][1] + 2 * k[2][1] + k[3][1]);
        }
        if (n >= steps - 20000) {
            lo = fmin(lo, y);
            hi = fmax(hi, y);
            v_peak = fmax(v_peak, fabs(v));
        }
    }
    *plant_amp = 0.5 * (hi - lo);
    *v_amp = v_peak;
}

/*
 * Saturation: averaging Eq. (18) with y = a cos(W t + psi) gives
 * b' = b (-mu_c / 2 + K3 a W sin(gamma) / 4) for V's amplitude b, so a
 * steady b > 0 needs a sin(gamma) = 2 mu_c / (K3 W): with perfect tuning
 * (gamma = pi/2) the plant's amplitude cannot pass a* = 2 mu_c / (K3 W),
 * whatever the forcing; the controller takes the rest (b grows as the
 * forcing does).  Below the threshold F* = 2 zeta w^2 a* the plant answers
 * as a linear oscillator, F / (2 zeta w^2), and V stays near its seed.
 */
static void test_saturation_plateau(void **state)
{
    (void)state;
    const double w = 2.0 * M_PI * 5.0, zeta = 0.02, a_star = 2.0 * 2.0 / (50.0 * w);
    const double f_star = 2.0 * zeta * w * w * a_star;
    const double ratios[] = {0.5, 2.0, 4.0, 8.0};
    double plateau_lo = 1e9, plateau_hi = 0.0, last_v = 0.0;
    for (size_t i = 0; i < 4; i++) {
        double a, b;
        forced_two_mode(ratios[i] * f_star, &a, &b);
        const double linear = ratios[i] * f_star / (2.0 * zeta * w * w);
        print_message("refctl: forcing %.1f x threshold: plant amplitude %.4e (a* %.4e, linear answer %.4e), "
                      "V amplitude %.4f\n",
                      ratios[i], a, a_star, linear, b);
        if (ratios[i] < 1.0) {
            assert_double_near(a, linear, 0.03 * linear);
            assert_true(b < 0.01);
        } else {
            assert_double_near(a, a_star, 0.01 * a_star); /* first-order averaging: measured 0.1 % */
            plateau_lo = fmin(plateau_lo, a);
            plateau_hi = fmax(plateau_hi, a);
            assert_true(b > last_v); /* the controller takes what the plant no longer does */
            last_v = b;
        }
    }
    assert_true(plateau_hi / plateau_lo < 1.01); /* a plateau: forcing x4, plant amplitude within 1 % */
}

/* FIXED with K3 = 0 is a damped oscillator: V swings at sqrt(wc^2 - mu^2/4) and decays as e^(-mu t/2). */
static void test_fixed_matches_the_continuous_law(void **state)
{
    (void)state;
    refctl_cfg_t cfg = base_cfg(3.692e-3);
    cfg.k3 = 0.0;
    cfg.mu_c = 1.0;
    cfg.wc_fixed = 15.4;
    refctl_t c;
    char err[256];
    assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
    refctl_set_mode(&c, REFCTL_FIXED);
    assert_double_near(c.v, cfg.v0, 0.0);
    const double wd = sqrt(15.4 * 15.4 - 0.25);
    double worst = 0.0;
    for (int n = 1; n <= 2000; n++) {
        const double v = refctl_step(&c, 0.0, 0.0), t = n * cfg.dt_s;
        const double exact = cfg.v0 * exp(-0.5 * t) * (cos(wd * t) + 0.5 / wd * sin(wd * t));
        worst = fmax(worst, fabs(v - exact));
    }
    print_message("refctl: FIXED against the continuous law over 7.4 s: worst %.2e of the seed\n", worst / cfg.v0);
    assert_true(worst <= 1e-6 * cfg.v0);
}

/* TRACKING: wc = pi f for a 4.5 Hz mode-2 tone about an offset, reached at the slew rate, not faster. */
static void test_tracking_follows_half_the_flutter_frequency(void **state)
{
    (void)state;
    refctl_cfg_t cfg = base_cfg(3.692e-3);
    cfg.wc_rate = 2.0;
    refctl_t c;
    char err[256];
    assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
    refctl_set_mode(&c, REFCTL_TRACKING);
    double prev_wc = c.wc, worst_rate = 0.0;
    for (int n = 0; n < 4000; n++) {
        const double t = n * cfg.dt_s, w = 2.0 * M_PI * 4.5;
        (void)refctl_step(&c, 0.02 + 0.005 * sin(w * t), 0.005 * w * cos(w * t));
        worst_rate = fmax(worst_rate, fabs(c.wc - prev_wc) / cfg.dt_s);
        prev_wc = c.wc;
    }
    print_message("refctl: 4.5 Hz tracked as %.5f Hz, wc %.5f rad/s (pi f = %.5f); fastest wc change %.3f rad/s^2\n",
                  refctl_flutter_hz(&c), c.wc, M_PI * 4.5, worst_rate);
    assert_true(c.valid);
    assert_double_near(refctl_flutter_hz(&c), 4.5, 4.5e-3);
    assert_double_near(c.wc, M_PI * 4.5, M_PI * 4.5e-3);
    assert_true(worst_rate <= 2.0 * 1.0001);
}

/* V never leaves |V| <= v_max, and a clamped step says so; OFF gives 0 and re-seeds on the next start. */
static void test_clamp_and_modes(void **state)
{
    (void)state;
    refctl_cfg_t cfg = base_cfg(1e-3);
    cfg.v_max = 0.5;
    cfg.v_limit = 0.5;
    cfg.v0 = 0.1;
    cfg.mu_c = 0.0;
    refctl_t c;
    char err[256];
    assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
    refctl_set_mode(&c, REFCTL_FIXED);
    int clamped = 0;
    for (int n = 0; n < 5000; n++) {
        const double t = n * 1e-3, w = 2.0 * M_PI * 5.0;
        const double v = refctl_step(&c, 0.01 * sin(w * t), 0.01 * w * cos(w * t) + 0.5); /* pumps V up */
        assert_true(fabs(v) <= cfg.v_max);
        clamped += c.clamped;
        if (c.clamped) {
            assert_double_near(fabs(v), cfg.v_max, 0.0);
        }
    }
    assert_true(clamped > 100);
    refctl_set_mode(&c, REFCTL_OFF);
    assert_double_near(refctl_step(&c, 0.0, 0.0), 0.0, 0.0);
    refctl_set_mode(&c, REFCTL_TRACKING);
    assert_double_near(c.v, cfg.v0, 0.0);
}

/*
 * ADAPTIVE: the envelope is the peak of the oscillation about its mean over
 * a half-hold bucket, and once a bucket the ratio r = K3 / k3 becomes
 * max(A_ref / A, (1 - release) r), K3 = sign(k3) min(|k3_max|, |k3| r): a
 * 5 Hz tone of 0.2 rad on a 1 rad offset, ADAPTIVE entered, then the tone
 * drops to 0.05 and 0.01 rad, and a gust brings it back to 0.1 rad: K3
 * climbs 0.5 -> 2 -> 3 (capped), and falls back to 1 no faster than 20 % a
 * bucket.
 */
static void test_adaptive_schedules_k3_on_the_envelope(void **state)
{
    (void)state;
    const double signs[] = {1.0, -1.0};
    for (int s = 0; s < 2; s++) {
        refctl_cfg_t cfg = base_cfg(1e-3);
        cfg.k3 = 0.5 * signs[s];
        cfg.k3_max = 3.0;
        cfg.k3_release = 0.2;
        refctl_t c;
        char err[256];
        assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
        const double w = 2.0 * M_PI * 5.0;
        const double amp[] = {0.2, 0.05, 0.01, 0.1};
        const double want_k3[] = {0.5, 2.0, 3.0, 1.0}; /* x 4 = 2; x 20 = 10, capped at 3; x 2 = 1 */
        for (int phase = 0; phase < 4; phase++) {
            for (int n = 0; n < 3000; n++) { /* 3 s: the mean settles, then a few holds */
                const double t = (phase * 3000 + n) * 1e-3;
                (void)refctl_step(&c, 1.0 + amp[phase] * sin(w * t), amp[phase] * w * cos(w * t));
                if (phase == 3 && n == 250) { /* one bucket (200 samples) into the gust: one release */
                    assert_in_range(lround(fabs(c.k3) * 1e3), 2350, 2450);
                }
            }
            /* about the tracker's moving mean, whose own ripple at the tone adds up to 6 % */
            assert_double_near(refctl_envelope(&c), amp[phase], 0.06 * amp[phase]);
            if (phase == 0) {
                assert_double_near(c.k3, cfg.k3, 0.0); /* not entered yet: the configured gain */
                refctl_set_mode(&c, REFCTL_ADAPTIVE);
                assert_double_near(c.a_ref, 0.2, 0.012);
            } else {
                assert_double_near(c.k3, signs[s] * want_k3[phase], 0.06 * want_k3[phase]);
            }
        }
        refctl_set_mode(&c, REFCTL_TRACKING); /* leaving ADAPTIVE gives the configured gain back */
        (void)refctl_step(&c, 1.0, 0.0);
        assert_double_near(c.k3, cfg.k3, 0.0);
    }
}

/*
 * ADAPTIVE's amplitude limiter: a tone that pumps V (K3 y2dot well above
 * mu_c at twice V's frequency) drives TRACKING's V onto its clamp; in
 * ADAPTIVE the added damping past v_limit holds V's amplitude near v_limit,
 * a sinusoid below the clamp.
 */
static void test_adaptive_limits_the_amplitude_of_v(void **state)
{
    (void)state;
    const refctl_mode_t modes[] = {REFCTL_TRACKING, REFCTL_ADAPTIVE};
    double peak[2] = {0.0, 0.0};
    bool clamped[2] = {false, false};
    for (int m = 0; m < 2; m++) {
        refctl_cfg_t cfg = base_cfg(1e-3);
        cfg.k3_max = cfg.k3; /* the schedule held at K3: only the limiter differs */
        cfg.v_limit = 40.0;
        cfg.mu_limit = 60.0;
        refctl_t c;
        char err[256];
        assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
        const double w = 2.0 * M_PI * 5.0;
        for (int n = 0; n < 20000; n++) {
            const double t = n * 1e-3;
            if (n == 2000) {
                refctl_set_mode(&c, modes[m]);
            }
            const double v = refctl_step(&c, 0.01 * sin(w * t), 0.01 * w * cos(w * t));
            clamped[m] = clamped[m] || c.clamped;
            if (n >= 15000) {
                peak[m] = fmax(peak[m], fabs(v));
            }
        }
    }
    print_message("refctl: pumped V, last 5 s: TRACKING peak %.1f (clamp 100), ADAPTIVE peak %.1f (limit 40)\n",
                  peak[0], peak[1]);
    assert_true(clamped[0] && peak[0] >= 99.0);
    assert_false(clamped[1]);
    assert_in_range(lround(peak[1]), 30, 48);
}

/* A CTRL_ADAPT the firmware took, into the reference: all six fields, or none when one is out of range. */
static void test_set_schedule_takes_the_whole_frame(void **state)
{
    (void)state;
    const refctl_cfg_t cfg = base_cfg(1e-3);
    refctl_t c;
    char err[256];
    assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
    refctl_set_schedule(&c, 70.0, 0.3, 0.1, 60.0, 25.0, 3.5);
    assert_double_near(c.cfg.k3_max, 70.0, 0.0);
    assert_double_near(c.cfg.env_hold_s, 0.3, 0.0);
    assert_double_near(c.cfg.k3_release, 0.1, 0.0);
    assert_double_near(c.cfg.v_limit, 60.0, 0.0);
    assert_double_near(c.cfg.mu_limit, 25.0, 0.0);
    assert_double_near(c.cfg.amp_damping, 3.5, 0.0);
    assert_int_equal(c.env_len, 150);
    refctl_set_schedule(&c, 80.0, 0.3, 0.1, 200.0, 25.0, 3.5); /* V_limit past V_max: nothing changes */
    assert_double_near(c.cfg.k3_max, 70.0, 0.0);
    assert_double_near(c.cfg.v_limit, 60.0, 0.0);
    refctl_set_schedule(&c, 80.0, 0.3, 0.1, 60.0, 25.0, -1.0); /* a negative amp_damping: nothing changes */
    assert_double_near(c.cfg.k3_max, 70.0, 0.0);
    assert_double_near(c.cfg.amp_damping, 3.5, 0.0);
}

/*
 * ADAPTIVE's amplitude damping against the continuous equation: with no flutter (y2dot = 0) V rings
 * down under mu = mu_c + amp_damping |K3| (A_V / v_max)^2, and averaging the law over a cycle gives
 * for w = A_V^2 the logistic decay w' = -mu_c w - beta w^2, beta = amp_damping |K3| / v_max^2:
 *     w(t) = mu_c w0 e^(-mu_c t) / (mu_c + beta w0 (1 - e^(-mu_c t))).
 * Without the term the decay would be e^(-mu_c t / 2) alone.
 */
static void test_the_amplitude_damping_rings_v_down_as_averaged(void **state)
{
    (void)state;
    refctl_cfg_t cfg = base_cfg(1e-3);
    cfg.k3_max = cfg.k3; /* K3 stays 50 through the schedule's buckets */
    cfg.mu_c = 1.0;
    cfg.amp_damping = 0.1; /* at A_V = 50 of 100: 1.25 1/s more than mu_c */
    cfg.f_default_hz = 25.0; /* wc = 78.5 rad/s >> mu: sqrt(V^2 + (Vdot / wc)^2) is the amplitude within 1 % */
    refctl_t c;
    char err[256];
    assert_int_equal(refctl_init(&c, &cfg, err, sizeof err), 0);
    refctl_set_mode(&c, REFCTL_ADAPTIVE);
    refctl_set_state(&c, 50.0, 0.0);
    const double beta = cfg.amp_damping * fabs(cfg.k3) / (cfg.v_max * cfg.v_max), w0 = 2500.0;
    double worst = 0.0, a_end = 0.0;
    for (long n = 1; n <= 3000; n++) {
        (void)refctl_step(&c, 0.0, 0.0);
        if (n % 250 == 0) {
            const double decay = exp(-cfg.mu_c * (double)n * cfg.dt_s);
            const double w = cfg.mu_c * w0 * decay / (cfg.mu_c + beta * w0 * (1.0 - decay));
            a_end = sqrt(c.v * c.v + (c.vdot / c.wc) * (c.vdot / c.wc));
            worst = fmax(worst, fabs(a_end / sqrt(w) - 1.0));
        }
    }
    const double undamped_end = 50.0 * exp(-0.5 * cfg.mu_c * 3.0);
    print_message("refctl: amplitude damping ring-down over 3 s: worst |A_V / averaged - 1| %.2e; A_V %.3f at the "
                  "end, %.3f without the term\n", worst, a_end, undamped_end);
    assert_true(worst < 1e-2);
    assert_true(a_end < 0.8 * undamped_end);
}

static void test_bad_configurations_are_named(void **state)
{
    (void)state;
    refctl_t c;
    char err[256];
    const refctl_cfg_t good = base_cfg(1e-3);
    refctl_cfg_t bad[12];
    for (int i = 0; i < 12; i++) {
        bad[i] = good;
    }
    bad[0].dt_s = 0.0;
    bad[1].v0 = 200.0;
    bad[2].f_max_hz = 300.0;
    bad[3].f_default_hz = 1.0;
    bad[4].hyst_shift = 0;
    bad[5].mu_c = -1.0;
    bad[6].k3_max = 10.0; /* below |K3| = 50 */
    bad[7].env_hold_s = 1e-3;
    bad[8].k3_release = 1.0;
    bad[9].v_limit = 200.0;
    bad[10].mu_limit = -1.0;
    bad[11].amp_damping = -1.0;
    const char *names[] = {"dt", "V0", "band", "default", "hyst_shift", "mu_c", "K3_max", "envelope hold", "release",
                           "V_limit", "mu_limit", "amp_damping"};
    for (int i = 0; i < 12; i++) {
        assert_int_equal(refctl_init(&c, &bad[i], err, sizeof err), -1);
        assert_non_null(strstr(err, names[i]));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_saturation_plateau),
        cmocka_unit_test(test_the_amplitude_damping_rings_v_down_as_averaged),
        cmocka_unit_test(test_fixed_matches_the_continuous_law),
        cmocka_unit_test(test_tracking_follows_half_the_flutter_frequency),
        cmocka_unit_test(test_clamp_and_modes),
        cmocka_unit_test(test_adaptive_schedules_k3_on_the_envelope),
        cmocka_unit_test(test_adaptive_limits_the_amplitude_of_v),
        cmocka_unit_test(test_set_schedule_takes_the_whole_frame),
        cmocka_unit_test(test_bad_configurations_are_named),
    };
    return cmocka_run_group_tests_name("plant/control/refctl", tests, NULL, NULL);
}
