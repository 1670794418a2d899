/*
 * sf_msg_table.h - the satflutter CAN protocol, defined once.
 *
 * Everything about the bus comes from these two lists: CAN IDs, C structs,
 * pack/unpack descriptors (sf_proto.c), printable names and the DBC file
 * (sf_dbc.c, `make dbc`).  Edit here, then run `make dbc`; a test fails when
 * common/satflutter.dbc no longer matches this table.
 *
 * Frame layout shared by every message (classic CAN, 11-bit ID, DLC 8,
 * signals little-endian / Intel, bit 0 = LSB of byte 0):
 *   bits 0..7   crc    CRC-8/SAE-J1850 over the two ID bytes (ID & 0xFF,
 *                      ID >> 8, as AUTOSAR E2E's data ID) then bytes 1..7
 *   bits 8..11  alive  4-bit counter, +1 per frame sent, modulo 16
 * The signals below start at bit 12.
 *
 * X(NAME, name, id, sender, receiver, cycle_ms, comment)
 *   cycle_ms 0 means "event driven" (WING_SENSE/CTRL_CMD run once per plant
 *   step; CTRL_MODE is sent by the operator when needed).
 *
 * S(T, field, dbc_name, start_bit, bits, signed, scale, unit_exp, unit, min, max, comment)
 *   T is the message's struct type (for offsetof).  The C struct field is an
 *   int32_t in units of 10^unit_exp SI `unit` (unit_exp -6 with "rad" is
 *   micro-radians: field y2_urad).  On the wire raw = field / scale, rounded
 *   to nearest, so the DBC factor is scale * 10^unit_exp.  dbc_name is the
 *   signal's name in the DBC, whose values are in SI units (y2 in rad).
 *   min..max bound the field (not the raw value): pack saturates to them,
 *   unpack rejects values outside them.
 *
 * Resolution and range (the reference wing, plant/configs/hale.ini): its
 * mode-2 limit cycle is 0.56-1.42 rad (y2 reads as tip twist: mode shapes
 * scaled to unit peak) at 4.9 Hz between 60 and 75 m/s, so y2 spans +-2 rad
 * in 4 urad and y2dot +-52 rad/s in 100 urad/s; the smallest oscillation
 * that matters, the suppressed flutter (1/20 of the smallest LCO, 28 mrad),
 * keeps 14,000 LSB peak to peak in y2 and 8,600 in y2dot: above 12 bits.
 * (The first table, 2 urad and 50 urad/s for the paper's 5 mrad at 11 Hz,
 * clipped y2dot at 26 rad/s on this wing's 29 rad/s limit cycle.)
 * tests/common/test_proto.c checks these figures against the table.
 */
#ifndef SF_MSG_TABLE_H
#define SF_MSG_TABLE_H

#define SF_MESSAGES(X)                                                                        \
    X(CTRL_MODE, ctrl_mode, 0x080u, "OPERATOR", "FW", 0u,                                     \
      "Operator command: controller mode and gains, accepted only inside the firmware bounds") \
    X(CTRL_ADAPT, ctrl_adapt, 0x081u, "OPERATOR", "FW", 0u,                                    \
      "Operator command: ADAPTIVE's gain schedule, accepted only inside the firmware bounds")  \
    X(CTRL_AUTH, ctrl_auth, 0x082u, "OPERATOR", "FW", 0u,                                      \
      "Operator command's authenticator: freshness and truncated AES-CMAC of the command before it") \
    X(WING_SENSE, wing_sense, 0x100u, "PLANT", "FW", 0u,                                      \
      "Mode-2 (fluttering mode) coordinate and rate, once per plant step")                    \
    X(CTRL_CMD, ctrl_cmd, 0x110u, "FW", "PLANT", 0u,                                          \
      "Actuator voltage for the step named by step, with the controller mode")               \
    X(CTRL_STATUS, ctrl_status, 0x200u, "FW", "OPERATOR", 100u,                               \
      "Controller telemetry: tracked flutter frequency, controller frequency, mode")          \
    X(CTRL_FAULTS, ctrl_faults, 0x201u, "FW", "OPERATOR", 100u,                               \
      "Firmware rejection and fault counters (free-running, wrap at their width)")           \
    X(FW_PERF, fw_perf, 0x202u, "FW", "OPERATOR", 100u,                                       \
      "Firmware load since the last report: control-step cost, longest loop turn, link losses") \
    X(ADAPT_STATUS, adapt_status, 0x203u, "FW", "OPERATOR", 100u,                             \
      "ADAPTIVE telemetry: the scheduled K3, the flutter envelope it follows")                 \
    X(AUTH_STATUS, auth_status, 0x204u, "FW", "OPERATOR", 100u,                               \
      "Command authentication: the latest accepted freshness, rejections by cause")           \
    X(PLANT_HB, plant_hb, 0x700u, "PLANT", "FW", 100u, "Plant heartbeat")                      \
    X(FW_HB, fw_hb, 0x701u, "FW", "PLANT", 100u, "Firmware heartbeat")

/* Controller modes on the wire (CTRL_MODE.mode, CTRL_CMD.mode, CTRL_STATUS.mode). */
#define SF_MODE_OFF 0
#define SF_MODE_FIXED 1
#define SF_MODE_TRACKING 2
#define SF_MODE_FAILSAFE 3 /* entered by the firmware only: a CTRL_MODE asking for it is rejected */
#define SF_MODE_ADAPTIVE 4

/* Node states in the heartbeats. */
#define SF_NODE_INIT 0
#define SF_NODE_RUNNING 1
#define SF_NODE_STOPPING 2
#define SF_NODE_FAULT 3

#define SF_SIGNALS_CTRL_MODE(S, T)                                                                 \
    S(T, mode, mode, 12, 4, 0, 1, 0, "", 0, 4, "Requested mode: 0 OFF, 1 FIXED, 2 TRACKING, 4 ADAPTIVE")  \
    S(T, wc_fixed_mrad_s, wc_fixed, 16, 16, 0, 2, -3, "rad/s", 0, 131070,                                    \
      "Controller frequency for FIXED mode")                                                    \
    S(T, mu_c_milli_s, mu_c, 32, 16, 0, 1, -3, "1/s", 0, 65535, "Controller damping mu_c")               \
    S(T, k3_centi_rad, K3, 48, 16, 1, 1, -2, "1/rad", -32767, 32767,                                   \
      "Quadratic coupling gain K3 (sign convention: see firmware)")

/*
 * CTRL_ADAPT: ADAPTIVE's schedule (firmware/README.md): every half hold,
 *     K3 = sign(K3) min(K3_max, max(|K3| A_ref / A, (1 - K3_release) |K3 now|)),
 * A the peak of the mode-2 signal about its mean over the half hold, A_ref
 * the largest A since ADAPTIVE was entered; and the law's damping is mu_c +
 * amp_damping |K3| (A_V / V_max)^2, A_V = sqrt(V^2 + (Vdot / wc)^2) V's
 * amplitude, plus mu_limit while A_V exceeds V_limit.  K3_max is a
 * magnitude: the sign is CTRL_MODE's K3.  The hold travels in 10 ms.
 */
#define SF_SIGNALS_CTRL_ADAPT(S, T)                                                                \
    S(T, k3_max_centi_rad, K3_max, 12, 15, 0, 1, -2, "1/rad", 0, 32767, "Largest |K3| the schedule reaches") \
    S(T, env_hold_ms, envelope_hold, 27, 10, 0, 10, -3, "s", 10, 10230, "The envelope's peak-hold window") \
    S(T, k3_release_pct, K3_release, 37, 7, 0, 1, -2, "", 0, 99, "Most K3 may fall in one half hold") \
    S(T, v_limit_pct, V_limit, 44, 7, 0, 1, -2, "", 1, 100, "V amplitude past which the limiter damps, of V_max") \
    S(T, mu_limit_s, mu_limit, 51, 6, 0, 1, 0, "1/s", 0, 63, "The amplitude limiter's added damping") \
    S(T, amp_damping_rad_s, amp_damping, 57, 7, 0, 1, 0, "rad/s", 0, 127,                            \
      "Damping per |K3| at V's amplitude V_max")

/*
 * CTRL_AUTH follows each CTRL_MODE and CTRL_ADAPT (its `subject`: the
 * command's CAN ID less 0x080) and authenticates the command's eight bytes
 * as they were sent, in the manner of AUTOSAR SecOC: the MAC is the first
 * 32 bits of AES-128-CMAC over the command's ID, its bytes and the full
 * 32-bit freshness value (common/sf_secoc.h), of which the frame carries
 * the low 16 bits.  A command without its CTRL_AUTH is never applied.
 */
#define SF_SIGNALS_CTRL_AUTH(S, T)                                                                 \
    S(T, subject, subject, 12, 4, 0, 1, 0, "", 0, 1, "The command authenticated: 0 CTRL_MODE, 1 CTRL_ADAPT") \
    S(T, fresh_low, freshness_low, 16, 16, 0, 1, 0, "", 0, 65535, "Freshness value, its low 16 bits")  \
    S(T, mac_hi, mac_hi, 32, 16, 0, 1, 0, "", 0, 65535, "Truncated CMAC, bits 31..16")                  \
    S(T, mac_lo, mac_lo, 48, 16, 0, 1, 0, "", 0, 65535, "Truncated CMAC, bits 15..0")

#define SF_SIGNALS_WING_SENSE(S, T)                                                                \
    S(T, step, step, 12, 12, 0, 1, 0, "", 0, 4095, "Plant step counter, modulo 4096")                    \
    S(T, y2_urad, y2, 24, 20, 1, 4, -6, "rad", -2000000, 2000000,                                      \
      "Mode-2 coordinate (reads as tip twist: mode shapes scaled to unit peak)")               \
    S(T, y2dot_urad_s, y2dot, 44, 20, 1, 100, -6, "rad/s", -52000000, 52000000, "Mode-2 coordinate rate")

#define SF_SIGNALS_CTRL_CMD(S, T)                                                                  \
    S(T, mode, mode, 12, 4, 0, 1, 0, "", 0, 4, "Controller mode that produced V")                        \
    S(T, step, step, 16, 12, 0, 1, 0, "", 0, 4095, "WING_SENSE.step this command answers")               \
    S(T, clamped, clamped, 28, 1, 0, 1, 0, "", 0, 1, "1 when V was clamped to the configured V_max")        \
    S(T, v_uv, V, 32, 32, 1, 1, -6, "V", -100000000, 100000000, "Actuator voltage V")

#define SF_SIGNALS_CTRL_STATUS(S, T)                                                               \
    S(T, mode, mode, 12, 4, 0, 1, 0, "", 0, 4, "Controller mode: 0 OFF, 1 FIXED, 2 TRACKING, 3 FAILSAFE, 4 ADAPTIVE")\
    S(T, f_flutter_mhz, f_flutter, 16, 16, 0, 1, -3, "Hz", 0, 65535, "Tracked flutter frequency")             \
    S(T, wc_mrad_s, wc, 32, 16, 0, 2, -3, "rad/s", 0, 131070, "Controller frequency in use")           \
    S(T, tracking_valid, tracking_valid, 48, 1, 0, 1, 0, "", 0, 1, "1 once the tracker has accepted a period")     \
    S(T, clamped, clamped, 49, 1, 0, 1, 0, "", 0, 1, "1 when V was clamped in the last step")      \
    S(T, failsafe_entries, failsafe_entries, 50, 6, 0, 1, 0, "", 0, 63, "Entries into FAILSAFE, any cause")      \
    S(T, band_rejects, band_rejects, 56, 8, 0, 1, 0, "", 0, 255, "Measured periods outside the flutter band")

#define SF_SIGNALS_CTRL_FAULTS(S, T)                                                               \
    S(T, crc_errors, crc_errors, 16, 8, 0, 1, 0, "", 0, 255, "Frames rejected for CRC")                        \
    S(T, seq_errors, seq_errors, 24, 8, 0, 1, 0, "", 0, 255, "Frames rejected for a repeated or jumped counter") \
    S(T, stale_events, stale_events, 32, 8, 0, 1, 0, "", 0, 255, "Entries into FAILSAFE for stale input")        \
    S(T, rejected_cmds, rejected_cmds, 40, 8, 0, 1, 0, "", 0, 255, "CTRL_MODE frames rejected (bounds, range)")   \
    S(T, format_errors, format_errors, 48, 8, 0, 1, 0, "", 0, 255, "WING_SENSE rejected for DLC or range")       \
    S(T, clamp_steps, clamp_steps, 56, 8, 0, 1, 0, "", 0, 255, "Steps with V clamped to V_max")

/*
 * FW_PERF: measured on the target.  A cycle is one tick of the port's cycle
 * counter (fw_port_cycles: the core clock on a board, so under QEMU's
 * -icount shift=0 a tick of its 168 MHz STM32F405 is 1e9 / 168e6 = 5.95
 * instructions; nanoseconds on Linux).  The control step is the handling of
 * one WING_SENSE (decode, track, integrate, encode).  The loop turn is the
 * time between two watchdog feeds (fw_port_loop_alive); the watchdog
 * resets at 100 ms.  link_losses counts what the transport lost or found
 * corrupted (overruns, full queues, malformed serial lines), free-running.
 */
#define SF_SIGNALS_FW_PERF(S, T)                                                                   \
    S(T, step_cycles_max, step_cycles_max, 16, 16, 0, 1, 0, "", 0, 65535, "Longest control step, cycles")  \
    S(T, step_cycles_mean, step_cycles_mean, 32, 16, 0, 1, 0, "", 0, 65535, "Mean control step, cycles")   \
    S(T, loop_max_us, loop_max, 48, 8, 0, 100, -6, "s", 0, 25500,                                        \
      "Longest main-loop turn (25.5 ms reads past a quarter of the watchdog)")                  \
    S(T, link_losses, link_losses, 56, 8, 0, 1, 0, "", 0, 255, "Transport losses and corrupted lines")

#define SF_SIGNALS_ADAPT_STATUS(S, T)                                                              \
    S(T, k3_centi_rad, K3, 12, 16, 1, 1, -2, "1/rad", -32767, 32767, "K3 in use (ADAPTIVE: scheduled)")      \
    S(T, envelope_urad, envelope, 28, 20, 0, 4, -6, "rad", 0, 2000000, "Mode-2 envelope over the hold")      \
    S(T, gain_updates, gain_updates, 48, 16, 0, 1, 0, "", 0, 65535, "K3 updates by the schedule (free-running)")

#define SF_SIGNALS_AUTH_STATUS(S, T)                                                               \
    S(T, freshness, freshness, 12, 31, 0, 1, 0, "", 0, 2147483647,                                      \
      "The latest accepted freshness value (the operator resynchronises past it)")              \
    S(T, bad_mac, bad_mac, 43, 7, 0, 1, 0, "", 0, 127, "CTRL_AUTH rejected for a wrong MAC")             \
    S(T, stale, stale, 50, 7, 0, 1, 0, "", 0, 127, "CTRL_AUTH rejected for an old or out-of-window freshness") \
    S(T, limited, limited, 57, 7, 0, 1, 0, "", 0, 127, "CTRL_AUTH dropped unverified by the rate limit")

/*
 * The heartbeats carry each node's period, so that each side can check the
 * other's: a firmware started at another sample period than the plant's
 * step tracks the wrong frequency and ages its input on the wrong clock.
 */
#define SF_SIGNALS_PLANT_HB(S, T)                                                                  \
    S(T, state, state, 12, 4, 0, 1, 0, "", 0, 3, "0 INIT, 1 RUNNING, 2 STOPPING, 3 FAULT")                \
    S(T, uptime_ms, uptime, 16, 32, 0, 1, -3, "s", 0, 2147483647, "Simulated time")                     \
    S(T, step_us, step, 48, 16, 0, 1, -6, "s", 0, 65535, "The plant's time step")

#define SF_SIGNALS_FW_HB(S, T)                                                                     \
    S(T, state, state, 12, 4, 0, 1, 0, "", 0, 3, "0 INIT, 1 RUNNING, 2 STOPPING, 3 FAULT")                \
    S(T, uptime_ms, uptime, 16, 32, 0, 1, -3, "s", 0, 2147483647, "Time since firmware start")         \
    S(T, period_us, period, 48, 16, 0, 1, -6, "s", 0, 65535, "The firmware's sample period")

#endif
