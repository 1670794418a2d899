/*
 * fw_test_cfg - the controller configuration the firmware suites share: the
 * paper's wing (flutter near 11 Hz, a 2..30 Hz band) sampled at fs.
 */
#ifndef FW_TEST_CFG_H
#define FW_TEST_CFG_H

#include <math.h>

#include "fw_ctl.h"

#define FW_TEST_V_MAX_UV 1400000   /* K2 V_max^2 ~ 2 for K2 = 1 1/V^2 */
#define FW_TEST_V0_UV 14000        /* 1 % of V_max */

/* ADAPTIVE's amplitude damping 1 rad/s, the bus's least: with this signal's K3 (30..90 1/rad, ten times
 * the wing's) it damps V by up to 90/s at full amplitude, and the limiter from 40 % of V_max, which V
 * still reaches, so the goldens exercise both. */
static inline fw_ctl_cfg_t fw_test_ctl_cfg(double fs_hz)
{
    const fw_ctl_cfg_t cfg = {
        .tracker = {.dt_us = (uint16_t)lround(1e6 / fs_hz), .f_min_mhz = 2000, .f_max_mhz = 30000,
                    .f_default_mhz = 10000, .hyst_min_urad = 100, .hyst_shift = 2},
        .v_max_uv = FW_TEST_V_MAX_UV,
        .v0_uv = FW_TEST_V0_UV,
        .wc_rate_mrad_s2 = 50000,
        .fade_us = 200000,
        .gains_min = {.wc_fixed_mrad_s = 5000, .mu_c_milli_s = 0, .k3_centi_rad = 0},
        .gains_max = {.wc_fixed_mrad_s = 120000, .mu_c_milli_s = 20000, .k3_centi_rad = 30000},
        .gains_default = {.wc_fixed_mrad_s = 34558, .mu_c_milli_s = 1000, .k3_centi_rad = 3000},
        .adapt_min = {.k3_max_centi_rad = 0, .env_hold_ms = 10, .k3_release_pct = 0, .v_limit_pct = 1, .mu_limit_s = 0, .amp_damping_rad_s = 0},
        .adapt_max = {.k3_max_centi_rad = 30000, .env_hold_ms = 10000, .k3_release_pct = 99, .v_limit_pct = 100, .mu_limit_s = 63, .amp_damping_rad_s = 127},
        .adapt_default = {.k3_max_centi_rad = 9000, .env_hold_ms = 200, .k3_release_pct = 20, .v_limit_pct = 40, .mu_limit_s = 20, .amp_damping_rad_s = 1},
    };
    return cfg;
}

#endif
