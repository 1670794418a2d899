/*
 * The coupled wing (plant/aeroelastic) on the paper's configuration: a
 * short impulsive start that must bend the wing up, stay finite, and give
 * the same history twice.  The flutter onset sweep is in `make validate`.
 */
#include "sf_test.h"

#include <math.h>
#include <string.h>

#include "aeroelastic.h"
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
        for (size_t j = 0; j < a->m; j++) {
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
    assert_double_near(ae_time(a), 150 * a->dt, 1e-9);
    ae_destroy(a);
    ae_destroy(b);
}

static void test_a_step_too_long_for_the_highest_mode_is_refused(void **state)
{
    (void)state;
    wing_config_t cfg;
    char err[1024];
    assert_int_equal(wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &cfg, err, sizeof err), 0);
    ae_t *a = NULL;
    /* 30 m/s: dt 8 ms, mode 3 at 86 rad/s: h w = 0.69, where the integrator goes unstable */
    assert_int_equal(ae_create(&cfg, 30.0, 0.0, &a, err, sizeof err), -1);
    assert_null(a);
    assert_non_null(strstr(err, "fewer modes"));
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
        cmocka_unit_test(test_a_step_too_long_for_the_highest_mode_is_refused),
        cmocka_unit_test(test_bad_configuration_is_reported),
    };
    return cmocka_run_group_tests_name("plant/aeroelastic", tests, NULL, NULL);
}
