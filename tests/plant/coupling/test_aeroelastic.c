/*
 * The coupled wing (plant/coupling/aeroelastic) on the paper's configuration: a
 * short impulsive start that must bend the wing up, stay finite, and give
 * the same history twice.  The flutter onset sweep is in `make validate`.
 */
#include "sf_test.h"

#include <math.h>
#include <string.h>

#include "aeroelastic.h"
#include "airless_wing.h"
#include "wing_config.h"

static void test_impulsive_start_bends_the_wing_up(void **state)
{
    (void)state;
    wing_config_t cfg;
    char err[1024];
    assert_int_equal(wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &cfg, err, sizeof err), 0);
    ae_t *a, *b;
    assert_int_equal(ae_create(&cfg, 55.0, cfg.alpha_deg, &a, err, sizeof err), 0);
    assert_int_equal(ae_create(&cfg, 55.0, cfg.alpha_deg, &b, err, sizeof err), 0);
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 150; k++) {
        assert_int_equal(ae_step(a, 0.0), 0);
        assert_int_equal(ae_step(b, 0.0), 0);
        for (size_t j = 0; j < ae_modes(a); j++) {
            assert_true(isfinite(ae_q(a)[j]) && isfinite(ae_qdot(a)[j]));
            assert_true(ae_q(a)[j] == ae_q(b)[j]);
        }
        if (k >= 100) {
            lo = fmin(lo, ae_q(a)[0]);
            hi = fmax(hi, ae_q(a)[0]);
        }
    }
    print_message("aeroelastic: 55 m/s, t = %.2f s: first bending coordinate (tip deflection) %.3f .. %.3f m\n",
                  ae_time(a), lo, hi);
    /* lift bends the wing up, by a fraction of the 5 m span */
    assert_true(lo > 0.05 && hi < 0.5);
    assert_double_near(ae_time(a), 150 * ae_dt(a), 1e-9);
    ae_destroy(a);
    ae_destroy(b);
}

/*
 * The shipped far wake ([aero] far_wake: distant cells of the wake's
 * vorticity expanded when the wake convects) against every velocity summed
 * segment by segment, over an impulsive start that fills the 10-chord wake
 * and truncates it: CL within the 1e-6 `make bench` holds it to at every
 * step, for well under the work.
 */
static void test_the_far_wake_keeps_the_loads(void **state)
{
    (void)state;
    wing_config_t cfg, exact;
    char err[1024];
    assert_int_equal(wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &cfg, err, sizeof err), 0);
    assert_true(cfg.far_wake_theta > 0.0);
    exact = cfg;
    exact.far_wake_theta = 0.0;
    ae_t *far, *full;
    assert_int_equal(ae_create(&cfg, 65.0, cfg.alpha_deg, &far, err, sizeof err), 0);
    assert_int_equal(ae_create(&exact, 65.0, cfg.alpha_deg, &full, err, sizeof err), 0);
    double moved = 0.0;
    for (int k = 0; k < 70; k++) {
        assert_int_equal(ae_step(far, 0.0), 0);
        assert_int_equal(ae_step(full, 0.0), 0);
        moved = fmax(moved, fabs(ae_lift_coefficient(far) - ae_lift_coefficient(full)) / fabs(ae_lift_coefficient(full)));
    }
    const double work = (double)ae_uvlm(far)->seg_evals / (double)ae_uvlm(full)->seg_evals;
    print_message("far wake: CL moved by %.2e at most, %.0f %% of the direct evaluations\n", moved, 100.0 * work);
    assert_true(ae_uvlm(full)->wake_truncated);
    assert_true(moved > 0.0 && moved <= 1e-6);
    assert_true(work < 0.7);
    ae_destroy(far);
    ae_destroy(full);
}

/*
 * [coupling] step_fraction: half the step gives half the dt, twice the wake
 * rows for the same 10 chords, and after the same flight time nearly the
 * same wing (the time-step study of plant/README.md, in miniature).
 */
static void test_a_shorter_step_keeps_the_wake_and_the_answer(void **state)
{
    (void)state;
    wing_config_t cfg, fine;
    char err[1024];
    assert_int_equal(wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &cfg, err, sizeof err), 0);
    fine = cfg;
    fine.step_fraction = 0.5;
    ae_t *a, *b;
    assert_int_equal(ae_create(&cfg, 55.0, cfg.alpha_deg, &a, err, sizeof err), 0);
    assert_int_equal(ae_create(&fine, 55.0, cfg.alpha_deg, &b, err, sizeof err), 0);
    assert_double_near(ae_dt(b), 0.5 * ae_dt(a), 1e-15);
    assert_int_equal(ae_uvlm(b)->wake_rows_max, 2 * ae_uvlm(a)->wake_rows_max);
    for (int k = 0; k < 60; k++) {
        assert_int_equal(ae_step(a, 0.0), 0);
        assert_int_equal(ae_step(b, 0.0), 0);
        assert_int_equal(ae_step(b, 0.0), 0);
    }
    assert_double_near(ae_time(b), ae_time(a), 1e-12);
    double wa, ta, wb, tb;
    ae_tip(a, &wa, &ta);
    ae_tip(b, &wb, &tb);
    print_message("step_fraction 1 / 0.5 after %.3f s: tip %.5f / %.5f m, CL %.5f / %.5f\n", ae_time(a), wa, wb,
                  ae_lift_coefficient(a), ae_lift_coefficient(b));
    assert_true(fabs(wb - wa) < 0.02 * fabs(wa));
    assert_true(fabs(ae_lift_coefficient(b) - ae_lift_coefficient(a)) < 0.02 * fabs(ae_lift_coefficient(a)));
    ae_destroy(a);
    ae_destroy(b);
}

/*
 * The structure's integration alone (rho ~ 0: no loads to speak of): every
 * kept mode, kicked, keeps its energy to 1e-4 in amplitude per cycle of its
 * own, with 2, 3 and 4 modes, at the lowest and highest speeds of the
 * flutter searches (the paper's wing 30..80 m/s, Goland 120..200 m/s).  At
 * 30 m/s the paper's wing's step times its mode 3 is 0.69: one step a step
 * would fake flutter (docs/VALIDATION.md); the sub-steps keep h w <= 0.2.
 */
static void test_every_kept_mode_keeps_its_energy(void **state)
{
    (void)state;
    const char *configs[] = {"hale.ini", "goland.ini"};
    const double speeds[2][2] = {{30.0, 80.0}, {120.0, 200.0}};
    for (size_t c = 0; c < 2; c++) {
        for (int modes = 2; modes <= 4; modes++) {
            for (size_t v = 0; v < 2; v++) {
                wing_config_t cfg;
                char err[1024], path[512];
                snprintf(path, sizeof path, "%s/plant/configs/%s", SF_SOURCE_DIR, configs[c]);
                assert_int_equal(wing_config_load(path, &cfg, err, sizeof err), 0);
                cfg.modes = modes;
                cfg.rho = 1e-9;
                cfg.chordwise_panels = 2;
                cfg.spanwise_panels = 6;
                cfg.wake_chords = 1.0;
                ae_t *ae;
                assert_int_equal(ae_create(&cfg, speeds[c][v], 0.0, &ae, err, sizeof err), 0);
                for (size_t j = 0; j < ae_modes(ae); j++) {
                    assert_int_equal(ae_disturb(ae, j, 1e-3), 0);
                }
                double e0[4], e1[4];
                const double *w2 = ae_beam(ae)->omega2;
                for (size_t j = 0; j < ae_modes(ae); j++) {
                    e0[j] = ae_qdot(ae)[j] * ae_qdot(ae)[j] + w2[j] * ae_q(ae)[j] * ae_q(ae)[j];
                }
                /* four cycles of the slowest mode */
                const long steps = lround(4.0 * 2.0 * M_PI / sqrt(w2[0]) / ae_dt(ae));
                for (long k = 0; k < steps; k++) {
                    assert_int_equal(ae_step(ae, 0.0), 0);
                }
                double worst = 0.0;
                for (size_t j = 0; j < ae_modes(ae); j++) {
                    e1[j] = ae_qdot(ae)[j] * ae_qdot(ae)[j] + w2[j] * ae_q(ae)[j] * ae_q(ae)[j];
                    const double cycles = ae_time(ae) * sqrt(w2[j]) / (2.0 * M_PI);
                    worst = fmax(worst, fabs(pow(e1[j] / e0[j], 0.5 / cycles) - 1.0));
                }
                print_message("aeroelastic: %s, %d modes at %.0f m/s: %zu sub-steps (h w %.3f); worst amplitude "
                              "change per cycle %.1e\n",
                              configs[c], modes, speeds[c][v], ae_substeps(ae), ae_hw(ae), worst);
                assert_true(ae_hw(ae) <= 0.2);
                assert_true(worst <= 1e-4);
                ae_destroy(ae);
            }
        }
    }
}

/*
 * The actuator in the loop (Eqs. 10, 14): with no air, a voltage held from
 * rest makes each mode oscillate about its static answer
 * torque_gain_j K1 tanh(K2 V^2) / omega_j^2 (the midpoint of its swing),
 * even in V, zero at V = 0.
 */
static void test_the_actuator_torque_reaches_the_modes(void **state)
{
    (void)state;
    const wing_config_t cfg = airless_wing();
    char err[1024];
    const double volts[] = {0.0, 1.3, -2.0};
    for (size_t i = 0; i < 3; i++) {
        const double torque = 300.0 * tanh(0.5 * volts[i] * volts[i]); /* Eq. (10), as plant/sim/actuator.h */
        ae_t *ae;
        assert_int_equal(ae_create(&cfg, 65.0, 0.0, &ae, err, sizeof err), 0);
        double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
        const long steps = lround(2.0 * 2.0 * M_PI / sqrt(ae_beam(ae)->omega2[0]) / ae_dt(ae));
        for (long k = 0; k < steps; k++) {
            assert_int_equal(ae_step(ae, torque), 0);
            for (size_t j = 0; j < 3; j++) {
                lo[j] = fmin(lo[j], ae_q(ae)[j]);
                hi[j] = fmax(hi[j], ae_q(ae)[j]);
            }
        }
        for (size_t j = 0; j < 3; j++) {
            const double expected = ae_beam(ae)->torque_gain[j] * torque / ae_beam(ae)->omega2[j];
            print_message("aeroelastic: V %+.1f, T %.1f N m/m: mode %zu swings about %.4e, static answer %.4e\n",
                          volts[i], torque, j + 1, 0.5 * (lo[j] + hi[j]), expected);
            assert_double_near(0.5 * (lo[j] + hi[j]), expected, 1e-3 * fabs(ae_beam(ae)->torque_gain[1] * 300.0 /
                                                                             ae_beam(ae)->omega2[j]) + 1e-12);
        }
        ae_destroy(ae);
    }
}

static void test_bad_configuration_is_reported(void **state)
{
    (void)state;
    wing_config_t cfg;
    char err[1024];
    assert_int_equal(wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &cfg, err, sizeof err), 0);
    cfg.airfoil = AIRFOIL_FILE;
    snprintf(cfg.airfoil_path, sizeof cfg.airfoil_path, "/nonexistent/airfoil.dat");
    ae_t *a = NULL;
    assert_int_equal(ae_create(&cfg, 55.0, 0.0, &a, err, sizeof err), -1);
    assert_null(a);
    assert_true(err[0] != '\0');
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_impulsive_start_bends_the_wing_up),
        cmocka_unit_test(test_the_far_wake_keeps_the_loads),
        cmocka_unit_test(test_a_shorter_step_keeps_the_wake_and_the_answer),
        cmocka_unit_test(test_every_kept_mode_keeps_its_energy),
        cmocka_unit_test(test_the_actuator_torque_reaches_the_modes),
        cmocka_unit_test(test_bad_configuration_is_reported),
    };
    return cmocka_run_group_tests_name("plant/coupling/aeroelastic", tests, NULL, NULL);
}
