#include "fw_config.h"

#define FW_CONFIG_K3_LIMIT 32767

void fw_config_reference(uint16_t dt_us, fw_config_k3_sign_t k3_sign, fw_app_cfg_t *cfg)
{
    /* K3 = 100 1/rad, mu_c = 3 1/s suppress a 20 mrad LCO to ~3 mrad on the
     * mode model of tests/firmware/test_fw_ctl.c.  The reference wing flutters
     * at 4.8-4.9 Hz (plant/README.md), so the default and FIXED frequency
     * are wc = pi * 4.9 Hz; the band 2..30 Hz leaves room either side. */
    const int32_t k3_default = (k3_sign == FW_CONFIG_K3_NEGATIVE) ? INT32_C(-10000) : INT32_C(10000);
    *cfg = (fw_app_cfg_t){
        .ctl = {
            .tracker = {.dt_us = dt_us, .f_min_mhz = 2000, .f_max_mhz = 30000, .f_default_mhz = 4900,
                        .hyst_min_urad = 100, .hyst_shift = 2},
            .v_max_uv = 1400000,   /* K2 V_max^2 ~ 2 for K2 = 1 1/V^2 */
            .v0_uv = 14000,        /* 1 % of V_max */
            .wc_rate_mrad_s2 = 50000,
            .fade_us = 200000,
            .gains_min = {.wc_fixed_mrad_s = 6000, .mu_c_milli_s = 0,
                          .k3_centi_rad = (k3_sign == FW_CONFIG_K3_POSITIVE) ? 0 : -FW_CONFIG_K3_LIMIT},
            .gains_max = {.wc_fixed_mrad_s = 100000, .mu_c_milli_s = 20000,
                          .k3_centi_rad = (k3_sign == FW_CONFIG_K3_NEGATIVE) ? 0 : FW_CONFIG_K3_LIMIT},
            .gains_default = {.wc_fixed_mrad_s = 15394, .mu_c_milli_s = 3000, .k3_centi_rad = k3_default},
        },
        .stale_periods = 20,
        .error_streak_max = 5,
        .sense_max_delta = 3,
        .telemetry_us = 100000,
    };
}
