/*
 * fw_config - the controller configuration for the reference wing
 * (plant/configs/hale.ini: flutter from 36.5 m/s, at 4.8-4.95 Hz),
 * shared by the ports.  A port may change the sample period and narrow the
 * K3 sign.  For that wing alpha_2 (the torsion mode's torque gain) is
 * positive, so K3 takes the sign of K1 K2 (FW_CONFIG_K3_POSITIVE for
 * K1, K2 > 0).
 */
#ifndef FW_CONFIG_H
#define FW_CONFIG_H

#include <stdint.h>

#include "fw_app.h"

/* The paper's mesh: wake panel = chordwise panel, (1.2 m / 5) / 65 m/s. */
#define FW_CONFIG_DT_US 3692u

typedef enum {
    FW_CONFIG_K3_ANY = 0,        /* bounds [-327.67, 327.67] 1/rad: for test stands */
    FW_CONFIG_K3_POSITIVE = 1,   /* a wing with alpha_2 K1 K2 > 0 */
    FW_CONFIG_K3_NEGATIVE = 2,
} fw_config_k3_sign_t;

/* The reference wing's sign (alpha_2 K1 K2 > 0): every port's default.  K3_ANY only on request:
 * a K3 of the wrong sign pumps the flutter (firmware/README.md). */
#define FW_CONFIG_K3_REFERENCE FW_CONFIG_K3_POSITIVE

#define FW_CONFIG_K3_LIMIT 32767
#define FW_CONFIG_STALE_PERIODS 20u /* 74 ms at 3.692 ms: the supervisor's default */

/* The reference wing is plant/configs/hale.ini: its [controller] section
 * and this configuration are one set of numbers, and
 * tests/firmware/test_fw_config fails on any difference between them (the
 * HIL harness checks the firmware against the plant's reference controller,
 * hil/README.md; sfop sends these defaults for a gain left out).
 * It flutters at 4.8-4.9 Hz (plant/README.md), so the default and FIXED
 * frequency are wc = pi * 4.9 Hz; the band 2..30 Hz leaves room either
 * side.  V_max = sqrt(2) V: K2 V_max^2 = 2 for K2 = 1 1/V^2, past which
 * tanh only adds static torque; V0 = 0.1 V seeds the law (K2 V0^2 = 0.01).
 * Default gains mu_c = 1 1/s, K3 = 0.5 1/rad, the wing's (hale.ini);
 * ADAPTIVE's K3_max 8 1/rad, hold 0.2 s (one cycle of the flutter) and
 * release 20 % a half hold, also hale.ini's (plant/README.md: the study).
 *
 * The reference configuration at sample period dt_us (100..65535) with the
 * given K3 sign and stale limit (stale_periods), as a constant initializer: a board keeps it
 * in flash (RAM budget 1 KiB), a host port copies it where it can edit it.
 */
#define FW_CONFIG_REFERENCE(sample_us, sign, stale)                                                          \
    {                                                                                                        \
        .ctl = {                                                                                             \
            .tracker = {.dt_us = (sample_us), .f_min_mhz = 2000, .f_max_mhz = 30000, .f_default_mhz = 4900,  \
                        .hyst_min_urad = 100, .hyst_shift = 2},                                              \
            .v_max_uv = 1414214,                                                                             \
            .v0_uv = 100000,                                                                                 \
            .wc_rate_mrad_s2 = 50000,                                                                        \
            .fade_us = 200000,                                                                               \
            .gains_min = {.wc_fixed_mrad_s = 6000, .mu_c_milli_s = 0,                                        \
                          .k3_centi_rad = ((sign) == FW_CONFIG_K3_POSITIVE) ? 0 : -FW_CONFIG_K3_LIMIT},      \
            .gains_max = {.wc_fixed_mrad_s = 100000, .mu_c_milli_s = 20000,                                  \
                          .k3_centi_rad = ((sign) == FW_CONFIG_K3_NEGATIVE) ? 0 : FW_CONFIG_K3_LIMIT},       \
            .gains_default = {.wc_fixed_mrad_s = 15394, .mu_c_milli_s = 1000,                                \
                              .k3_centi_rad = ((sign) == FW_CONFIG_K3_NEGATIVE) ? -50 : 50},                 \
            .adapt_min = {.k3_max_centi_rad = 0, .env_hold_ms = 10, .k3_release_pct = 0, .v_limit_pct = 1, .mu_limit_s = 0, .amp_damping_rad_s = 0},                    \
            .adapt_max = {.k3_max_centi_rad = 3000, .env_hold_ms = 10000, .k3_release_pct = 99, .v_limit_pct = 100, .mu_limit_s = 63, .amp_damping_rad_s = 127},             \
            .adapt_default = {.k3_max_centi_rad = 800, .env_hold_ms = 200, .k3_release_pct = 20, .v_limit_pct = 80, .mu_limit_s = 20, .amp_damping_rad_s = 60},            \
        },                                                                                                   \
        .stale_periods = (stale),                                                                            \
        .error_streak_max = 5,                                                                               \
        .sense_max_delta = 3,                                                                                \
        .telemetry_us = 100000,                                                                              \
    }

/* The same into *cfg (no struct-sized temporary on the stack: a board's stack budget is 512 B). */
void fw_config_reference(uint16_t dt_us, fw_config_k3_sign_t k3_sign, fw_app_cfg_t *cfg);

#endif
