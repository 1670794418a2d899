#include "fw_config.h"

#define FW_CONFIG_K3_LIMIT 32767

void fw_config_reference(uint16_t dt_us, fw_config_k3_sign_t k3_sign, fw_app_cfg_t *cfg)
{
    /* The reference wing is plant/configs/hale.ini: its [controller] section
     * and this configuration are one set of numbers (the HIL harness checks
     * the firmware against the plant's reference controller, hil/README.md).
     * It flutters at 4.8-4.9 Hz (plant/README.md), so the default and FIXED
     * frequency are wc = pi * 4.9 Hz; the band 2..30 Hz leaves room either
     * side.  V_max = sqrt(2) V: K2 V_max^2 = 2 for K2 = 1 1/V^2, past which
     * tanh only adds static torque; V0 = 0.1 V seeds the law (K2 V0^2 = 0.01).
     * Default gains mu_c = 1 1/s, K3 = 0.5 1/rad, the wing's (hale.ini). */
    const int32_t k3_default = (k3_sign == FW_CONFIG_K3_NEGATIVE) ? INT32_C(-50) : INT32_C(50);
    *cfg = (fw_app_cfg_t){
        .ctl = {
            .tracker = {.dt_us = dt_us, .f_min_mhz = 2000, .f_max_mhz = 30000, .f_default_mhz = 4900,
                        .hyst_min_urad = 100, .hyst_shift = 2},
            .v_max_uv = 1414214,
            .v0_uv = 100000,
            .wc_rate_mrad_s2 = 50000,
            .fade_us = 200000,
            .gains_min = {.wc_fixed_mrad_s = 6000, .mu_c_milli_s = 0,
                          .k3_centi_rad = (k3_sign == FW_CONFIG_K3_POSITIVE) ? 0 : -FW_CONFIG_K3_LIMIT},
            .gains_max = {.wc_fixed_mrad_s = 100000, .mu_c_milli_s = 20000,
                          .k3_centi_rad = (k3_sign == FW_CONFIG_K3_NEGATIVE) ? 0 : FW_CONFIG_K3_LIMIT},
            .gains_default = {.wc_fixed_mrad_s = 15394, .mu_c_milli_s = 1000, .k3_centi_rad = k3_default},
        },
        .stale_periods = 20,
        .error_streak_max = 5,
        .sense_max_delta = 3,
        .telemetry_us = 100000,
    };
}
