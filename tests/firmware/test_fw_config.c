/*
 * The firmware's reference configuration (firmware/port/fw_config.h) is the
 * reference wing's [controller] (plant/configs/hale.ini) in the firmware's
 * units: one set of numbers written twice, in C constants a board keeps in
 * flash and in the INI file the plant reads.  Each value is compared here to
 * the resolution of its firmware field, so a change to either that is not
 * made to the other fails.
 */
#include "sf_test.h"

#include <math.h>

#include "fw_config.h"
#include "wing_config.h"

/* The paper's flight speed, at which FW_CONFIG_DT_US is the plant's step (fw_config.h). */
#define PAPER_SPEED_M_S 65.0

#define assert_field(fw_value, ini_value, per_unit)                                                       \
    do {                                                                                                 \
        const long sf_ini_ = lround((ini_value) * (per_unit));                                           \
        if ((long)(fw_value) != sf_ini_) {                                                               \
            fail_msg("fw_config.h %s = %ld, hale.ini %s gives %ld", #fw_value, (long)(fw_value), #ini_value, \
                     sf_ini_);                                                                           \
        }                                                                                                \
    } while (0)

static void test_the_firmwares_reference_is_hale_ini(void **state)
{
    (void)state;
    wing_config_t ini;
    char err[512];
    if (wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &ini, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    static fw_app_cfg_t fw;
    fw_config_reference(FW_CONFIG_DT_US, FW_CONFIG_K3_REFERENCE, &fw);
    const fw_ctl_cfg_t *c = &fw.ctl;

    assert_field(FW_CONFIG_DT_US, wing_config_step(&ini, PAPER_SPEED_M_S), 1e6);
    assert_field(c->tracker.dt_us, wing_config_step(&ini, PAPER_SPEED_M_S), 1e6);
    assert_field(c->tracker.f_min_mhz, ini.ctl_f_min, 1e3);
    assert_field(c->tracker.f_max_mhz, ini.ctl_f_max, 1e3);
    assert_field(c->tracker.f_default_mhz, ini.ctl_f_default, 1e3);
    assert_field(c->tracker.hyst_min_urad, ini.ctl_hyst_min, 1e6);
    assert_field(c->tracker.hyst_shift, ini.ctl_hyst_shift, 1);
    assert_field(c->v_max_uv, ini.ctl_v_max, 1e6);
    assert_field(c->v0_uv, ini.ctl_v0, 1e6);
    assert_field(c->wc_rate_mrad_s2, ini.ctl_wc_rate, 1e3);

    assert_field(c->gains_default.mu_c_milli_s, ini.ctl_mu_c, 1e3);
    assert_field(c->gains_default.k3_centi_rad, ini.ctl_k3, 1e2);
    /* wc_fixed = 0 in hale.ini: pi f_default, half the flutter frequency (refctl.h) */
    const double wc_fixed = (ini.ctl_wc_fixed > 0.0) ? ini.ctl_wc_fixed : M_PI * ini.ctl_f_default;
    assert_field(c->gains_default.wc_fixed_mrad_s, wc_fixed, 1e3);
    /* the sign every port defaults to is the wing's: K3 of the sign of alpha_2 K1 K2 */
    assert_int_equal(FW_CONFIG_K3_REFERENCE, (ini.ctl_k3 > 0.0) ? FW_CONFIG_K3_POSITIVE : FW_CONFIG_K3_NEGATIVE);

    assert_field(c->adapt_default.k3_max_centi_rad, ini.ctl_k3_max, 1e2);
    assert_field(c->adapt_default.env_hold_ms, ini.ctl_env_hold, 1e3);
    assert_field(c->adapt_default.k3_release_pct, ini.ctl_k3_release, 1e2);
    assert_field(c->adapt_default.v_limit_pct, ini.ctl_v_limit / ini.ctl_v_max, 1e2);
    assert_field(c->adapt_default.mu_limit_s, ini.ctl_mu_limit, 1);
    assert_field(c->adapt_default.amp_damping_rad_s, ini.ctl_amp_damping, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_firmwares_reference_is_hale_ini),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
