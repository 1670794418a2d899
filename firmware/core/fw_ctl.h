/*
 * fw_ctl - the saturation controller: Eq. (18) driven by the tracked (or a
 * fixed) frequency, with its modes.
 *
 *     Vddot + mu_c Vdot + wc^2 V = K3 y2dot Vdot        (physical time)
 *
 * One fw_ctl_step() per sensor sample.  The sample period is d * dt: dt the
 * configured nominal period, d the number of plant steps the sample
 * advanced (1, or more after lost frames).  The oscillator (fw_osc) takes
 * theta = 2 sin(wc dt / 2) (1 - mu_c dt / 4) (at which its scheme runs at
 * the continuous law's frequency, fw_osc.h) and g = dt (K3 y2dot - mu_c).
 *
 * Lost frames: after d - 1 lost frames the oscillator takes one step of
 * d theta and d g instead of d steps of theta and g.  Against the d true
 * steps that is off by about (d^2 - d) theta^2 / 2 of the state (and
 * (d^2 - d) g^2 / 2 from the damping; measured: 0.34 % for d = 2 and 2.1 %
 * for d = 4 at the reference wing's theta = 0.057), and it stops being
 * stable as d theta nears 2.  So one step takes at most d theta = 1/4 rad
 * (an error below 3.1 %); the rest of a longer gap is skipped, a phase slip
 * of the controller, while the tracker still counts the whole gap.  d itself
 * is at most 15 (fw_app re-synchronises beyond that).
 *
 * Modes:
 *   OFF       V = 0; the tracker still runs, so it is warm when control starts.
 *   FIXED     wc from the gains (reproduces the paper's Fig. 5 beating).
 *   TRACKING  wc = pi / (tracked flutter period): half the flutter angular
 *             frequency (Fig. 6); the configured default before the tracker
 *             is valid.
 *   FAILSAFE  V ramps linearly to 0 within fade_us, then stays 0 until a
 *             new mode is set (fw_ctl_set_mode re-arms).
 *   ADAPTIVE  TRACKING with K3 scheduled on the flutter's envelope A (fw_env:
 *             the peak of |y2 - its moving mean| over a bucket of half the
 *             configured hold), once a bucket:
 *                 r = max(A_ref / A, (1 - K3_release) r),
 *                 K3 = sign(K3) min(K3_max, |K3| r),
 *             A_ref the largest envelope since ADAPTIVE was entered (at
 *             entry, the limit cycle's): K3 rises as fast as the flutter
 *             falls, and falls slowly when a gust raises it.  V's amplitude
 *             A_V = sqrt(V^2 + u^2) (u = Vdot / wc) adds amp_damping |K3|
 *             (A_V / V_max)^2 to the damping: V's energy, once it has
 *             taken the flutter's, is dissipated instead of handed back
 *             (the slow flow's focus made to contract).  And past V_limit
 *             A_V adds mu_limit, ramped in over an eighth of V_limit^2: V
 *             stays a sinusoid below its clamp instead of being pinned to
 *             it.  firmware/README.md derives both from the slow flow.
 *             The step only marks a completed bucket; fw_ctl_poll,
 *             called from the poll, forms the new factor (the ratio
 *             A_ref / A is a division) and the step after it uses it:
 *             with the poll every millisecond and samples 3.7 ms apart, the
 *             sample right after the bucket's end.
 * Entering an active mode from rest seeds V with v0 (V = 0 is an
 * equilibrium of Eq. 18: control would never start), or with the value V
 * is still fading from when that is larger.  Leaving an active mode for OFF
 * fades like FAILSAFE.  Switching between FIXED, TRACKING and ADAPTIVE keeps
 * the state and slews wc at the configured rate: no step in V or in its
 * frequency; K3 restarts from the configured gain.
 *
 * Sign convention for K3: energy flows from the flutter mode into the
 * controller only when K3 has the sign of alpha_2 K1 K2 (alpha_2: the
 * actuator torque's projection on mode 2, Eq. 14; K1, K2: Eq. 10).  With
 * the other sign the coupling pumps the flutter and V runs to its clamp;
 * tests/firmware/test_fw_ctl.c shows both on a reference model.  The
 * firmware cannot know alpha_2, so the configured K3 bounds carry the sign
 * (a one-signed interval rejects a K3 of the wrong sign).
 *
 * V is clamped to |V| <= v_max (configure it where K2 V_max^2 ~ 2, past
 * which tanh saturates and V could run away); clamping is normal operation,
 * reported and counted, not a fault.
 *
 * Formats: V in Q31 of v_max; theta, g in Q31 (fw_osc); gains arrive as
 * integers in the bus's units (mrad/s, 10^-3 1/s, 10^-2 1/rad) and become
 * fw_scale factors when they are set:
 *   theta_fixed = 2 sin(wc dt / 2) (1 - mu_c dt / 4) 2^31, from wc dt 2^31 / 1e9
 *   mu_t = mu_c dt 2^31 / 1e9
 *   g_K3 = y2dot_urad_s * (K3_centi dt_us 2^31 / 1e14)
 * so the step does three multiplies and no division.  ADAPTIVE's K3 factor
 * is g_K3 times the ratio r (fw_scale_times), or the factor of K3_max
 * once r reaches K3_max / |K3|; r is an fw_scale factor in [1, 32767].
 *
 * Scaling and overflow: the factors are formed in uint64_t (K3 dt 2^31 <
 * 32767 * 65535 * 2^31 < 2^63) and fw_scale_apply saturates its result to
 * Q31, so an extreme y2dot gives |g| -> 1, not a wrap.  g = g_K3 - mu_t and
 * the d-fold theta and g are saturating (theta then stays below 1 as fw_osc
 * requires; theta_fixed <= pi/4 by the configured bounds).  The slew per
 * sample, rate dt^2 2^31 / 1e15, is clamped to [1, 2^27] so d <= 15 slews
 * fit int32_t; theta and its target lie in [0, 2^31), so their difference
 * does too.  V in uV = V_q31 * v_max_uv / 2^31 is exact in int64_t (< 2^58).
 * The fade factor 1 - elapsed / fade_us is a Q31 product, saturating.
 *
 * Time: now_us is a free-running microsecond clock from the caller
 * (uint32_t, wraps after 71 min; differences are taken modulo 2^32, so fades
 * shorter than 35 min are measured right).  fw_ctl never reads a clock.
 * No heap, no recursion; every call does a bounded amount of work.
 */
#ifndef FW_CTL_H
#define FW_CTL_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_env.h"
#include "fw_osc.h"
#include "fw_q31.h"
#include "fw_scale.h"
#include "fw_zc.h"

typedef enum {
    FW_CTL_OFF = 0,
    FW_CTL_FIXED = 1,
    FW_CTL_TRACKING = 2,
    FW_CTL_FAILSAFE = 3,
    FW_CTL_ADAPTIVE = 4,
} fw_ctl_mode_t;

typedef enum {
    FW_CTL_OK = 0,
    FW_CTL_ERR_ARG = -1,       /* NULL, a bad mode, or a configuration value out of range */
    FW_CTL_ERR_BOUNDS = -2,    /* gains outside the configured bounds: nothing changed */
} fw_ctl_status_t;

/* The controller's gains, in the bus's integer units. */
typedef struct {
    uint32_t wc_fixed_mrad_s;  /* wc in FIXED mode, mrad/s */
    uint32_t mu_c_milli_s;     /* mu_c, 10^-3 1/s */
    int32_t k3_centi_rad;      /* K3, 10^-2 1/rad (signed: see the convention above) */
} fw_ctl_gains_t;

/* ADAPTIVE's schedule, in the bus's units. */
typedef struct {
    uint16_t k3_max_centi_rad; /* the largest |K3| the schedule reaches, 10^-2 1/rad, <= 32767 */
    uint16_t env_hold_ms;      /* the envelope's hold, 10..60000 ms: buckets of half of it */
    uint8_t k3_release_pct;    /* the most |K3| may fall in one bucket, percent, 0..99 */
    uint8_t v_limit_pct;       /* V's amplitude past which the limiter damps, percent of V_max, 1..100 */
    uint8_t mu_limit_s;        /* the limiter's added damping, 1/s, 0..63 */
    uint8_t amp_damping_rad_s; /* damping per |K3| at V's amplitude V_max, rad/s, 0..127 */
} fw_ctl_adapt_t;

typedef struct {
    fw_zc_cfg_t tracker;           /* band, default, hysteresis; tracker.dt_us is the sample period */
    int32_t v_max_uv;              /* V_max: full scale and clamp, 1..1e8 uV */
    int32_t v0_uv;                 /* seed on entering an active mode, 1..v_max_uv */
    uint32_t wc_rate_mrad_s2;      /* slew limit on wc, 1..1e7 mrad/s^2 */
    uint32_t fade_us;              /* V ramps to 0 in this time (OFF, FAILSAFE), 1e3..1e8 us */
    fw_ctl_gains_t gains_min;      /* CTRL_MODE gains accepted inside [min, max], each field */
    fw_ctl_gains_t gains_max;      /* wc_fixed_max dt < pi/4 rad; |K3| <= 32767 */
    fw_ctl_gains_t gains_default;  /* in force until set_gains; inside the bounds */
    fw_ctl_adapt_t adapt_min, adapt_max, adapt_default; /* as the gains, for CTRL_ADAPT */
} fw_ctl_cfg_t;

typedef struct {
    fw_zc_t zc;
    fw_osc_t osc;
    fw_ctl_mode_t mode;
    /* from the configuration */
    uint16_t dt_us;
    int32_t v_max_uv;
    fw_q31_t v0_q31;               /* seed, Q31 of v_max */
    fw_q31_t slew_q31;             /* largest change of theta per sample */
    uint32_t fade_us;
    fw_scale_t q31_per_milli;      /* Q31 of (x dt) per 10^-3 unit/s: dt 2^31 / 1e9 */
    fw_scale_t fade_q31_per_us;    /* 2^31 / fade_us */
    fw_scale_t wc_mrad_s_per_q31;  /* 1e9 / (dt 2^31): theta back to wc for telemetry */
    fw_scale_t f_mhz_per_q31;      /* 1e9 / (pi dt 2^31): theta to the flutter frequency */
    fw_ctl_gains_t gains_min, gains_max;
    /* the gains in force, with their factors */
    fw_ctl_gains_t gains;
    fw_q31_t theta_fixed_q31;      /* the oscillator's coefficient for wc_fixed (fw_osc_theta_q31) */
    fw_q31_t mu_t_q31;             /* mu_c dt */
    fw_scale_t k3_t;               /* Q31 of g per urad/s of y2dot: K3 dt 2^31 / 1e14 */
    /* ADAPTIVE */
    fw_ctl_adapt_t adapt_min, adapt_max, adapt;
    fw_scale_t ratio_t;            /* the scheduled K3 / K3 in force (1 outside ADAPTIVE) */
    fw_scale_t k3_use_t;           /* the factor the step uses: k3_t, or ADAPTIVE's scheduled one */
    int64_t limit_q56;             /* the limiter's threshold on V^2 + u^2 (Q56 of V_max^2), INT64_MAX off */
    fw_scale_t limit_slope;        /* Q31 of g per (excess >> 26): mu_limit dt over the ramp (threshold / 8) >> 26 */
    fw_q31_t amp_g_q31;            /* the amplitude damping and the limiter's for the next sample (Q31 of g),
                                      0 outside ADAPTIVE */
    bool amp_due;                  /* a sample moved the state: amp_g follows (fw_ctl_poll, or the next step) */
    fw_env_t env;                  /* the envelope, every mode (warm when ADAPTIVE starts) */
    uint32_t a_ref_q8;             /* the largest envelope since ADAPTIVE was entered, urad Q8 */
    bool adapt_due;                /* a bucket completed: fw_ctl_poll has ADAPTIVE's work */
    uint32_t gain_updates;         /* schedule updates, saturating */
    /* running state */
    fw_q31_t theta_track_q31;      /* the coefficient for wc = pi / (P dt), P the tracked period */
    bool retune;                   /* the tracker moved: theta_track follows at the next sample */
    fw_q31_t theta_q31;            /* the coefficient in use (slewed toward the target) */
    fw_q31_t v_q31;                /* the output V, Q31 of v_max */
    bool clamped;                  /* the last step clamped V to v_max */
    bool fading;
    fw_q31_t fade_from_q31;        /* V when the fade began */
    uint32_t fade_start_us;
    uint32_t clamp_steps;          /* steps with V clamped, saturating */
} fw_ctl_t;

/* true when every cfg value lies in its range, the tracker's included (NULL: false). */
bool fw_ctl_cfg_valid(const fw_ctl_cfg_t *cfg);

/* Check every cfg value, then start in OFF with the default gains. */
FW_CHECK_RESULT fw_ctl_status_t fw_ctl_init(fw_ctl_t *self, const fw_ctl_cfg_t *cfg);

/* New gains, applied from the next step; FW_CTL_ERR_BOUNDS leaves everything as it was. */
FW_CHECK_RESULT fw_ctl_status_t fw_ctl_set_gains(fw_ctl_t *self, const fw_ctl_gains_t *gains);

/* ADAPTIVE's schedule, from the next bucket; FW_CTL_ERR_BOUNDS leaves everything as it was. */
FW_CHECK_RESULT fw_ctl_status_t fw_ctl_set_adapt(fw_ctl_t *self, const fw_ctl_adapt_t *adapt);

/*
 * The slow work between two samples, if any: a new tracked period's
 * oscillator coefficient (a series) and ADAPTIVE's limiter damping for the
 * state the last sample left (two 64-bit products and a scale), both of
 * which the next step does itself when no poll ran in between, so the law
 * is the same either way; and ADAPTIVE's gain for a completed bucket (a
 * division: only here).  Bounded: ~500 instructions at most.
 */
void fw_ctl_poll(fw_ctl_t *self);

/* OFF, FIXED, TRACKING or ADAPTIVE (FAILSAFE only through fw_ctl_failsafe); re-arms from FAILSAFE. */
FW_CHECK_RESULT fw_ctl_status_t fw_ctl_set_mode(fw_ctl_t *self, fw_ctl_mode_t mode, uint32_t now_us);

/* Enter FAILSAFE: V fades to 0 within fade_us from now_us. */
void fw_ctl_failsafe(fw_ctl_t *self, uint32_t now_us);

/*
 * One sample: y2 (urad, |.| <= 1e6), y2dot (urad/s), d_samples (1..15: plant
 * steps since the last sample).  Returns V in uV.  Constant work.
 */
int32_t fw_ctl_step(fw_ctl_t *self, int32_t y2_urad, int32_t y2dot_urad_s, uint32_t d_samples,
                    uint32_t now_us);

/* Advance a fade without a sample (inputs stale); returns V in uV. */
int32_t fw_ctl_idle(fw_ctl_t *self, uint32_t now_us);

/* The output V, uV. */
int32_t fw_ctl_v_uv(const fw_ctl_t *self);

/* wc in use (0 when no active mode), mrad/s. */
uint32_t fw_ctl_wc_mrad_s(const fw_ctl_t *self);

/* The tracked flutter frequency (the default until valid), mHz. */
uint32_t fw_ctl_f_flutter_mhz(const fw_ctl_t *self);

/* The K3 the step uses, 10^-2 1/rad. */
int32_t fw_ctl_k3_centi_rad(const fw_ctl_t *self);

/* The flutter's envelope (fw_env_peak_q8), urad. */
int32_t fw_ctl_envelope_urad(const fw_ctl_t *self);

/* true in FIXED, TRACKING or ADAPTIVE. */
bool fw_ctl_active(const fw_ctl_t *self);

/* true while V is not at rest: fading toward 0 or an active mode. */
bool fw_ctl_output_live(const fw_ctl_t *self);

#endif
