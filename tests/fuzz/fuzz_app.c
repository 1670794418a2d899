/*
 * libFuzzer target for the firmware's frame handling (`make check`): a
 * provisioned fw_app fed any sequence of frames, polls and clock steps.
 * Input: records of 12 bytes - byte 0 picks the ID among the firmware's
 * inputs (or any), byte 1 the time step, bytes 2..9 the payload, byte 10
 * the DLC; when byte 11 is even the CRC byte is made right, so the deep
 * paths (held commands, authenticators, the MAC) run.
 *
 * Invariants: no undefined behaviour or out-of-bounds access (ASan,
 * UBSan); no more frames than FW_APP_TX_MAX a call; and the mode never
 * leaves OFF - a node without the key cannot command the controller,
 * whatever it sends (a forged MAC passes once in 2^32; the fuzzer's
 * records are not authentic).
 */
#include <stdlib.h>
#include <string.h>

#include "fw_app.h"

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size);

static void check(int ok)
{
    if (!ok) {
        abort();
    }
}

static fw_app_cfg_t cfg(void)
{
    const fw_app_cfg_t c = {
        .ctl = {
            .tracker = {.dt_us = 3692, .f_min_mhz = 2000, .f_max_mhz = 30000, .f_default_mhz = 10000,
                        .hyst_min_urad = 100, .hyst_shift = 2},
            .v_max_uv = 1400000, .v0_uv = 14000, .wc_rate_mrad_s2 = 50000, .fade_us = 200000,
            .gains_min = {.wc_fixed_mrad_s = 0, .mu_c_milli_s = 0, .k3_centi_rad = -30000},
            .gains_max = {.wc_fixed_mrad_s = 131070, .mu_c_milli_s = 65535, .k3_centi_rad = 30000},
            .gains_default = {.wc_fixed_mrad_s = 34558, .mu_c_milli_s = 1000, .k3_centi_rad = 3000},
            .adapt_min = {.k3_max_centi_rad = 0, .env_hold_ms = 10, .k3_release_pct = 0, .v_limit_pct = 1,
                          .mu_limit_s = 0, .amp_damping_rad_s = 0},
            .adapt_max = {.k3_max_centi_rad = 32767, .env_hold_ms = 10230, .k3_release_pct = 99,
                          .v_limit_pct = 100, .mu_limit_s = 63, .amp_damping_rad_s = 127},
            .adapt_default = {.k3_max_centi_rad = 6000, .env_hold_ms = 400, .k3_release_pct = 20,
                              .v_limit_pct = 80, .mu_limit_s = 20, .amp_damping_rad_s = 40},
        },
        .stale_periods = 20, .error_streak_max = 5, .sense_max_delta = 3, .telemetry_us = 100000,
    };
    return c;
}

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size)
{
    static const uint32_t ids[] = {SF_ID_WING_SENSE, SF_ID_CTRL_MODE, SF_ID_CTRL_ADAPT, SF_ID_CTRL_AUTH};
    static const uint8_t key[16] = {0x6b, 0xc1, 0xbe, 0xe2, 0x2e, 0x40, 0x9f, 0x96,
                                    0xe9, 0x3d, 0x7e, 0x11, 0x73, 0x93, 0x17, 0x2a};
    static fw_app_t app;
    const fw_app_cfg_t c = cfg();
    check(fw_app_init(&app, &c, 0u) == FW_APP_OK);
    fw_app_provision(&app, key, 0u);
    uint32_t reservation, now = 0u;
    if (fw_app_reserve_due(&app, &reservation)) {
        fw_app_reserve_written(&app, reservation);
    }
    fw_app_tx_t tx;
    for (size_t at = 0; at + 12u <= size; at += 12u) {
        const uint8_t *r = &in[at];
        sf_frame_t frame = {.id = (r[0] < 240u) ? ids[r[0] % 4u] : (uint32_t)r[0] << 3, .dlc = (uint8_t)(r[10] % 9u)};
        memcpy(frame.data, &r[2], 8u);
        if ((r[11] & 1u) == 0u) {
            frame.dlc = 8u;
            frame.data[0] = sf_frame_crc(frame.id, frame.data);
        }
        now += (uint32_t)r[1] * 97u; /* up to 25 ms a record: expiries, the rate limit and telemetry run */
        fw_app_on_frame(&app, &frame, now, &tx);
        check(tx.count <= FW_APP_TX_MAX);
        if (r[1] & 1u) {
            fw_app_poll(&app, now, &tx);
            check(tx.count <= FW_APP_TX_MAX);
        }
        check(app.ctl.mode == FW_CTL_OFF);
    }
    return 0;
}
