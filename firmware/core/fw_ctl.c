#include "fw_ctl.h"

#include <stddef.h>
#include <string.h>

#define FW_CTL_V_MAX_UV 100000000
#define FW_CTL_RATE_MAX 10000000u
#define FW_CTL_FADE_MIN_US 1000u
#define FW_CTL_FADE_MAX_US 100000000u
#define FW_CTL_D_MAX 15u
#define FW_CTL_K3_MAX 32767
#define FW_CTL_Q31_SCALE (UINT64_C(1) << 31)
#define FW_CTL_SLEW_MAX (INT32_C(1) << 27)
/* the oscillator takes at most d theta = 1/4 rad in one step after lost frames (fw_ctl.h) */
#define FW_CTL_D_THETA_MAX_Q31 (INT64_C(1) << 29)
/* theta_fixed below pi/4 rad: wc dt (mrad/s * us) below pi/4 * 1e9 */
#define FW_CTL_WC_DT_MAX UINT64_C(785398163)
#define FW_CTL_HOLD_MIN_MS 10u
#define FW_CTL_HOLD_MAX_MS 60000u
#define FW_CTL_BUCKET_MAX 65535u
#define FW_CTL_RELEASE_MAX_PCT 99u
#define FW_CTL_LIMIT_MAX_PCT 100u
#define FW_CTL_MU_LIMIT_MAX 63u
#define FW_CTL_AMP_DAMPING_MAX 127u
/* the limiter ramps in over threshold / 2^3 (V's amplitude from V_limit to 1.06 V_limit) */
#define FW_CTL_LIMIT_RAMP_SHIFT 3u
static const fw_scale_t fw_ctl_unity = {.mult = INT32_C(1) << 30, .shift = 30u};

/* FIXED, TRACKING or ADAPTIVE: a bit mask, one test (it runs in every control step) */
#define FW_CTL_ACTIVE_MASK ((1u << FW_CTL_FIXED) | (1u << FW_CTL_TRACKING) | (1u << FW_CTL_ADAPTIVE))
FW_INLINE bool active(fw_ctl_mode_t mode)
{
    return ((FW_CTL_ACTIVE_MASK >> ((uint32_t)mode & 7u)) & 1u) != 0u;
}

static bool gains_inside(const fw_ctl_t *self, const fw_ctl_gains_t *g)
{
    return g->wc_fixed_mrad_s >= self->gains_min.wc_fixed_mrad_s &&
           g->wc_fixed_mrad_s <= self->gains_max.wc_fixed_mrad_s &&
           g->mu_c_milli_s >= self->gains_min.mu_c_milli_s &&
           g->mu_c_milli_s <= self->gains_max.mu_c_milli_s &&
           g->k3_centi_rad >= self->gains_min.k3_centi_rad &&
           g->k3_centi_rad <= self->gains_max.k3_centi_rad;
}

/* K3 dt 2^31 / 1e14: Q31 of g per urad/s of y2dot; false when it cannot be formed.  Inline: its
 * callers sit on the deepest stack path (init), and a frame of its own would stack on theirs. */
FW_INLINE bool k3_factor(int32_t k3_centi_rad, uint16_t dt_us, fw_scale_t *out)
{
    const bool negative = k3_centi_rad < 0;
    const uint64_t k3_magnitude = (uint64_t)(negative ? -(int64_t)k3_centi_rad : (int64_t)k3_centi_rad);
    return fw_scale_make(k3_magnitude * dt_us * FW_CTL_Q31_SCALE, UINT64_C(100000000000000), negative, out);
}

static bool adapt_inside(const fw_ctl_adapt_t *lo, const fw_ctl_adapt_t *hi, const fw_ctl_adapt_t *a)
{
    return a->k3_max_centi_rad >= lo->k3_max_centi_rad && a->k3_max_centi_rad <= hi->k3_max_centi_rad &&
           a->env_hold_ms >= lo->env_hold_ms && a->env_hold_ms <= hi->env_hold_ms &&
           a->k3_release_pct >= lo->k3_release_pct && a->k3_release_pct <= hi->k3_release_pct &&
           a->v_limit_pct >= lo->v_limit_pct && a->v_limit_pct <= hi->v_limit_pct &&
           a->mu_limit_s >= lo->mu_limit_s && a->mu_limit_s <= hi->mu_limit_s &&
           a->amp_damping_rad_s >= lo->amp_damping_rad_s &&
           a->amp_damping_rad_s <= hi->amp_damping_rad_s;
}

/* The limiter's threshold on V^2 + u^2: L = (pct 2^28 / 100)^2, Q56 of V_max^2. */
static int64_t limit_of(const fw_ctl_adapt_t *a)
{
    const int64_t limit_q28 = ((int64_t)a->v_limit_pct << 28) / 100; /* 2^28 / 100 .. 2^28 */
    return limit_q28 * limit_q28;
}

/*
 * The slope of the limiter's ramp, when the schedule is set (a division): mu_limit dt over the excess
 * L / 8, applied to the excess >> 26 (<= L / 8 >> 26 <= 2^27).  Cannot fail: mu_limit dt 2^29 < 2^60
 * over L >= (2^28 / 100)^2 is a factor below 2^18.
 */
static void shape_limiter(fw_ctl_t *self)
{
    const fw_q31_t mu_limit_t = fw_scale_apply_call(self->q31_per_milli, (int32_t)self->adapt.mu_limit_s * 1000);
    if (!fw_scale_make((uint64_t)mu_limit_t << (26u + FW_CTL_LIMIT_RAMP_SHIFT), (uint64_t)limit_of(&self->adapt), false,
                       &self->limit_slope)) {
        self->limit_slope = (fw_scale_t){.mult = 0, .shift = 0u}; /* unreachable (above): no added damping */
    }
}

/* The limiter in force: ADAPTIVE's threshold, else off (INT64_MAX: V^2 + u^2 - L is never positive). */
static void arm_limiter(fw_ctl_t *self)
{
    self->limit_q56 = (self->mode == FW_CTL_ADAPTIVE) ? limit_of(&self->adapt) : INT64_MAX;
    self->amp_g_q31 = 0;
    self->amp_due = self->limit_q56 != INT64_MAX;
}

/*
 * ADAPTIVE's amplitude damping (Q31 of g) for the oscillator's state now, from V^2 + u^2 in Q56 (|V| <= 1,
 * |u| < 8: below 2^63): amp_damping |K3| dt (V^2 + u^2), and past the limiter's threshold mu_limit dt
 * ramped in over an eighth of it (continuous, as the reference's).  The quadratic term is K3's own factor
 * applied to amp_damping 10^6 (V^2 + u^2), the "y2dot" that would give that damping: no factor of its own
 * to keep (RAM), one integer product for the rest.  The poll's work between samples (fw_ctl_poll);
 * ~60 instructions.
 */
static fw_q31_t amplitude_damping(fw_ctl_t *self)
{
    self->amp_due = false;
    const int32_t v_q28 = self->osc.v_q31 >> 3, u_q28 = self->osc.u_q28; /* 32 x 32 -> 64: SMULL, SMLAL */
    const int64_t amp2_q56 = (int64_t)v_q28 * v_q28 + (int64_t)u_q28 * u_q28;
    const int64_t amp2_wide_q25 = amp2_q56 >> 31;
    const int32_t amp2_q25 = (amp2_wide_q25 > INT32_MAX) ? INT32_MAX : (int32_t)amp2_wide_q25; /* u near 8 */
    /* amp_damping 10^6 (V^2 + u^2) in urad/s (SMULL): below 2^31 while V^2 + u^2 < 16, saturated past it,
     * where the damping it gives is far beyond one step's (g saturates at 1: V's rate is stopped, not
     * reversed) */
    const int32_t kappa_e6 = (int32_t)self->adapt.amp_damping_rad_s * INT32_C(1000000); /* <= 1.27e8 */
    const fw_q31_t as_rate = fw_q31_sat(((int64_t)amp2_q25 * kappa_e6) >> 25);
    const fw_q31_t by_k3 = fw_scale_apply(self->k3_use_t, as_rate);
    const fw_q31_t quadratic = (by_k3 < 0) ? (fw_q31_t)(-(int64_t)by_k3) : by_k3; /* |K3|: >= -(2^31 - 1) */
    const int64_t excess_q56 = amp2_q56 - self->limit_q56;
    if (excess_q56 <= 0) {
        return quadratic;
    }
    const int64_t ramp_q56 = self->limit_q56 >> FW_CTL_LIMIT_RAMP_SHIFT;
    const int64_t ramped = (excess_q56 < ramp_q56) ? excess_q56 : ramp_q56;
    return fw_q31_add(quadratic, fw_scale_apply_call(self->limit_slope, (int32_t)(ramped >> 26)));
}

/* Samples a bucket, half the hold: round(hold / (2 dt)), 1..65535. */
static uint16_t bucket_length(uint32_t hold_ms, uint16_t dt_us)
{
    const uint32_t samples = (hold_ms * 1000u + dt_us) / (2u * (uint32_t)dt_us); /* hold <= 6e7 us */
    return (uint16_t)((samples < 1u) ? 1u : (samples > FW_CTL_BUCKET_MAX) ? FW_CTL_BUCKET_MAX : samples);
}

/* The schedule's factors for these gains: sign(K3) K3_max, K3_max / |K3| (1 for K3 = 0: K3 stays 0),
 * 1 - K3_release. */
typedef struct {
    fw_scale_t k3_max_t, ratio_max_t, keep_t;
} schedule_t;

static bool schedule_factors(const fw_ctl_gains_t *g, const fw_ctl_adapt_t *a, uint16_t dt_us, schedule_t *out)
{
    const int32_t magnitude = (int32_t)a->k3_max_centi_rad; /* <= 32767 by the bounds */
    const uint64_t k3 = (uint64_t)((g->k3_centi_rad < 0) ? -(int64_t)g->k3_centi_rad : (int64_t)g->k3_centi_rad);
    out->ratio_max_t = fw_ctl_unity;
    return k3_factor((g->k3_centi_rad < 0) ? -magnitude : magnitude, dt_us, &out->k3_max_t) &
           ((k3 == 0u) || fw_scale_make((uint64_t)a->k3_max_centi_rad, k3, false, &out->ratio_max_t)) &
           fw_scale_make(100u - (uint64_t)a->k3_release_pct, 100u, false, &out->keep_t);
}

/* K3 back to the configured gain: every mode but ADAPTIVE, and ADAPTIVE until its first bucket. */
static void unschedule(fw_ctl_t *self)
{
    self->k3_use_t = self->k3_t;
    self->ratio_t = fw_ctl_unity;
    self->adapt_due = false;
}

static void apply_gains(fw_ctl_t *self, const fw_ctl_gains_t *g, fw_scale_t k3_t)
{
    self->gains = *g;
    self->k3_t = k3_t;
    unschedule(self);
    self->mu_t_q31 = fw_scale_apply_call(self->q31_per_milli, (int32_t)g->mu_c_milli_s);
    self->theta_fixed_q31 =
        fw_osc_theta_q31(fw_scale_apply_call(self->q31_per_milli, (int32_t)g->wc_fixed_mrad_s), self->mu_t_q31);
    self->theta_track_q31 = fw_osc_theta_q31(fw_zc_theta_q31(&self->zc), self->mu_t_q31);
}

static bool bounds_valid(const fw_ctl_cfg_t *cfg)
{
    const fw_ctl_gains_t *lo = &cfg->gains_min, *hi = &cfg->gains_max, *def = &cfg->gains_default;
    return lo->wc_fixed_mrad_s <= hi->wc_fixed_mrad_s && lo->mu_c_milli_s <= hi->mu_c_milli_s &&
           lo->k3_centi_rad <= hi->k3_centi_rad && lo->k3_centi_rad >= -FW_CTL_K3_MAX &&
           hi->k3_centi_rad <= FW_CTL_K3_MAX && hi->mu_c_milli_s <= (uint32_t)INT32_MAX &&
           (uint64_t)hi->wc_fixed_mrad_s * cfg->tracker.dt_us < FW_CTL_WC_DT_MAX &&
           def->wc_fixed_mrad_s >= lo->wc_fixed_mrad_s && def->wc_fixed_mrad_s <= hi->wc_fixed_mrad_s &&
           def->mu_c_milli_s >= lo->mu_c_milli_s && def->mu_c_milli_s <= hi->mu_c_milli_s &&
           def->k3_centi_rad >= lo->k3_centi_rad && def->k3_centi_rad <= hi->k3_centi_rad &&
           cfg->adapt_min.env_hold_ms >= FW_CTL_HOLD_MIN_MS && cfg->adapt_max.env_hold_ms <= FW_CTL_HOLD_MAX_MS &&
           cfg->adapt_max.k3_max_centi_rad <= (uint32_t)FW_CTL_K3_MAX &&
           cfg->adapt_max.k3_release_pct <= FW_CTL_RELEASE_MAX_PCT && cfg->adapt_min.v_limit_pct >= 1u &&
           cfg->adapt_max.v_limit_pct <= FW_CTL_LIMIT_MAX_PCT && cfg->adapt_max.mu_limit_s <= FW_CTL_MU_LIMIT_MAX &&
           cfg->adapt_max.amp_damping_rad_s <= FW_CTL_AMP_DAMPING_MAX &&
           adapt_inside(&cfg->adapt_min, &cfg->adapt_max, &cfg->adapt_default);
}

bool fw_ctl_cfg_valid(const fw_ctl_cfg_t *cfg)
{
    return cfg != NULL && cfg->v_max_uv >= 1 && cfg->v_max_uv <= FW_CTL_V_MAX_UV && cfg->v0_uv >= 1 &&
           cfg->v0_uv <= cfg->v_max_uv && cfg->wc_rate_mrad_s2 >= 1u && cfg->wc_rate_mrad_s2 <= FW_CTL_RATE_MAX &&
           cfg->fade_us >= FW_CTL_FADE_MIN_US && cfg->fade_us <= FW_CTL_FADE_MAX_US && bounds_valid(cfg) &&
           fw_zc_cfg_valid(&cfg->tracker);
}

fw_ctl_status_t fw_ctl_init(fw_ctl_t *self, const fw_ctl_cfg_t *cfg)
{
    if (self == NULL || !fw_ctl_cfg_valid(cfg)) {
        return FW_CTL_ERR_ARG;
    }
    const uint64_t dt = cfg->tracker.dt_us;
    fw_scale_t q31_per_milli, fade, wc_per_q31, f_per_q31, slew;
    fw_scale_t k3_t;
    schedule_t schedule;
    /* pi ~ 355/113 (8.5e-8 relative) for the flutter frequency f = wc / pi.  None of these can
     * fail on a configuration fw_ctl_cfg_valid accepts (dt, fade and K3 in their ranges): one
     * check for all, every factor formed either way (&, not &&) */
    const bool formed = fw_scale_make(dt * FW_CTL_Q31_SCALE, UINT64_C(1000000000), false, &q31_per_milli) &
                        fw_scale_make(FW_CTL_Q31_SCALE, cfg->fade_us, false, &fade) &
                        fw_scale_make(UINT64_C(1000000000), dt * FW_CTL_Q31_SCALE, false, &wc_per_q31) &
                        fw_scale_make(UINT64_C(113000000000), 355u * dt * FW_CTL_Q31_SCALE, false, &f_per_q31) &
                        fw_scale_make(dt * dt * FW_CTL_Q31_SCALE, UINT64_C(1000000000000000), false, &slew) &
                        k3_factor(cfg->gains_default.k3_centi_rad, cfg->tracker.dt_us, &k3_t) &
                        schedule_factors(&cfg->gains_default, &cfg->adapt_default, cfg->tracker.dt_us, &schedule);
    if (!formed) {
        return FW_CTL_ERR_ARG;
    }
    (void)memset(self, 0, sizeof *self);
    if (fw_zc_init(&self->zc, &cfg->tracker) != FW_ZC_OK) {
        return FW_CTL_ERR_ARG; /* cannot happen: fw_ctl_cfg_valid checked the tracker's cfg */
    }
    self->mode = FW_CTL_OFF;
    self->dt_us = cfg->tracker.dt_us;
    self->v_max_uv = cfg->v_max_uv;
    self->v0_q31 = fw_q31_sat((int64_t)cfg->v0_uv * (INT64_C(1) << 31) / cfg->v_max_uv);
    const int32_t slew_q31 = fw_scale_apply_call(slew, (int32_t)cfg->wc_rate_mrad_s2);
    /* at least 1 LSB a sample; at most 2^27 (a 6 % jump of theta's range: no limit at all) so d slews fit */
    self->slew_q31 = (slew_q31 < 1) ? 1 : (slew_q31 > FW_CTL_SLEW_MAX) ? FW_CTL_SLEW_MAX : slew_q31;
    self->fade_us = cfg->fade_us;
    self->q31_per_milli = q31_per_milli;
    self->fade_q31_per_us = fade;
    self->wc_mrad_s_per_q31 = wc_per_q31;
    self->f_mhz_per_q31 = f_per_q31;
    self->gains_min = cfg->gains_min;
    self->gains_max = cfg->gains_max;
    self->adapt_min = cfg->adapt_min;
    self->adapt_max = cfg->adapt_max;
    self->adapt = cfg->adapt_default;
    fw_env_init(&self->env, bucket_length(cfg->adapt_default.env_hold_ms, self->dt_us));
    shape_limiter(self);
    arm_limiter(self);
    apply_gains(self, &cfg->gains_default, k3_t);
    fw_osc_init(&self->osc, 0);
    return FW_CTL_OK;
}

fw_ctl_status_t fw_ctl_set_gains(fw_ctl_t *self, const fw_ctl_gains_t *gains)
{
    if (self == NULL || gains == NULL) {
        return FW_CTL_ERR_ARG;
    }
    fw_scale_t k3_t;
    schedule_t schedule;
    if (!gains_inside(self, gains) || !k3_factor(gains->k3_centi_rad, self->dt_us, &k3_t) ||
        !schedule_factors(gains, &self->adapt, self->dt_us, &schedule)) {
        return FW_CTL_ERR_BOUNDS;
    }
    apply_gains(self, gains, k3_t);
    return FW_CTL_OK;
}

fw_ctl_status_t fw_ctl_set_adapt(fw_ctl_t *self, const fw_ctl_adapt_t *adapt)
{
    if (self == NULL || adapt == NULL) {
        return FW_CTL_ERR_ARG;
    }
    schedule_t schedule;
    if (!adapt_inside(&self->adapt_min, &self->adapt_max, adapt) ||
        !schedule_factors(&self->gains, adapt, self->dt_us, &schedule)) {
        return FW_CTL_ERR_BOUNDS;
    }
    self->adapt = *adapt;
    shape_limiter(self);
    arm_limiter(self);
    fw_env_set_length(&self->env, bucket_length(adapt->env_hold_ms, self->dt_us));
    return FW_CTL_OK;
}

/* a < b for factors >= 0 (normalised: a larger value has the smaller shift, or the same and a larger mult) */
static bool factor_less(fw_scale_t a, fw_scale_t b)
{
    if (a.mult == 0 || b.mult == 0) {
        return a.mult < b.mult;
    }
    return (a.shift > b.shift) || (a.shift == b.shift && a.mult < b.mult);
}

/* A new period's coefficient: a series (fw_osc_theta_q31), ~100 instructions. */
static void retune(fw_ctl_t *self)
{
    self->theta_track_q31 = fw_osc_theta_q31(fw_zc_theta_q31(&self->zc), self->mu_t_q31);
    self->retune = false;
}

/* ADAPTIVE's gain for a completed bucket: one division, two factor products. */
static void adapt(fw_ctl_t *self)
{
    self->adapt_due = false;
    if (self->mode != FW_CTL_ADAPTIVE) {
        return;
    }
    const uint32_t a_q8 = self->env.last_q8;
    self->a_ref_q8 = (a_q8 > self->a_ref_q8) ? a_q8 : self->a_ref_q8;
    /* the ceiling and the release, formed here (RAM is scarcer than the poll's time); they cannot fail
     * on gains and a schedule set_gains and set_adapt accepted */
    schedule_t f;
    if (!schedule_factors(&self->gains, &self->adapt, self->dt_us, &f)) {
        return;
    }
    /* A_ref / A (>= 1), or the ceiling when there is no envelope to divide by */
    fw_scale_t ratio;
    if (a_q8 == 0u || !fw_scale_make(self->a_ref_q8, a_q8, false, &ratio)) {
        ratio = f.ratio_max_t;
    }
    fw_scale_t kept; /* (1 - K3_release) r: r <= 32767, so it cannot fail */
    if (fw_scale_times(self->ratio_t, f.keep_t, &kept) && factor_less(ratio, kept)) {
        ratio = kept;
    }
    fw_scale_t k3_use_t;
    if (!factor_less(ratio, f.ratio_max_t) || !fw_scale_times(self->k3_t, ratio, &k3_use_t)) {
        self->ratio_t = f.ratio_max_t;
        self->k3_use_t = f.k3_max_t;
    } else {
        self->ratio_t = ratio;
        self->k3_use_t = k3_use_t;
    }
    fw_count_u32(&self->gain_updates);
}

void fw_ctl_poll(fw_ctl_t *self)
{
    if (self == NULL) {
        return;
    }
    if (self->retune) {
        retune(self);
    }
    if (self->amp_due) {
        self->amp_g_q31 = amplitude_damping(self);
    }
    if (self->adapt_due) {
        adapt(self);
    }
}

static fw_q31_t theta_target(const fw_ctl_t *self)
{
    return (self->mode == FW_CTL_FIXED) ? self->theta_fixed_q31 : self->theta_track_q31;
}

static void start_fade(fw_ctl_t *self, uint32_t now_us)
{
    self->fade_from_q31 = self->v_q31; /* a fade under way restarts from where it got to */
    self->fading = self->v_q31 != 0;
    self->fade_start_us = now_us;
}

fw_ctl_status_t fw_ctl_set_mode(fw_ctl_t *self, fw_ctl_mode_t mode, uint32_t now_us)
{
    if (self == NULL || (mode != FW_CTL_OFF && !active(mode))) {
        return FW_CTL_ERR_ARG;
    }
    if (mode == FW_CTL_ADAPTIVE && self->mode != FW_CTL_ADAPTIVE) {
        self->a_ref_q8 = fw_env_peak_q8(&self->env); /* the schedule's reference: the flutter now */
    }
    if (mode != self->mode) {
        unschedule(self); /* ADAPTIVE starts from the configured K3, the others keep to it */
    }
    if (active(mode) && !active(self->mode)) {
        /* from rest: seed V (bumpless when a fade is still under way and larger) */
        const fw_q31_t left = self->v_q31;
        const fw_q31_t left_magnitude = (left < 0) ? (fw_q31_t)(-(int64_t)left) : left;
        fw_osc_init(&self->osc, (left_magnitude > self->v0_q31) ? left : self->v0_q31);
        self->fading = false;
        self->mode = mode;
        self->theta_q31 = theta_target(self);
        self->v_q31 = self->osc.v_q31;
    } else if (mode == FW_CTL_OFF && self->mode != FW_CTL_OFF) {
        start_fade(self, now_us);
        self->mode = FW_CTL_OFF;
    } else {
        self->mode = mode; /* between active modes (slewed), or no change */
    }
    arm_limiter(self);
    return FW_CTL_OK;
}

void fw_ctl_failsafe(fw_ctl_t *self, uint32_t now_us)
{
    if (self->mode != FW_CTL_FAILSAFE) {
        start_fade(self, now_us);
        self->mode = FW_CTL_FAILSAFE;
        arm_limiter(self); /* off: outside ADAPTIVE it forms no threshold, so no multiply on a sample's path */
    }
}

/* V along the fade: fade_from (1 - elapsed / fade_us), 0 at the end. */
static void advance_fade(fw_ctl_t *self, uint32_t now_us)
{
    if (!self->fading) {
        self->v_q31 = 0;
        return;
    }
    const uint32_t elapsed_us = now_us - self->fade_start_us; /* modulo 2^32 */
    if (elapsed_us >= self->fade_us) {
        self->fading = false;
        self->v_q31 = 0;
        return;
    }
    const fw_q31_t done_q31 = fw_scale_apply(self->fade_q31_per_us, (int32_t)elapsed_us);
    self->v_q31 = fw_q31_mul(self->fade_from_q31, fw_q31_sub(FW_Q31_MAX, done_q31));
}

static fw_q31_t times_d(fw_q31_t x, uint32_t d)
{
    return fw_q31_sat((int64_t)x * (int64_t)d);
}

int32_t fw_ctl_step(fw_ctl_t *self, int32_t y2_urad, int32_t y2dot_urad_s, uint32_t d_samples,
                    uint32_t now_us)
{
    const uint32_t d = (d_samples < 1u) ? 1u : (d_samples > FW_CTL_D_MAX) ? FW_CTL_D_MAX : d_samples;
    /* a new period's coefficient one sample after the tracker's pi / P: the last stage of a
     * crossing's work, kept off the sample that divides (fw_zc.h), and formed by the poll
     * between the two samples when there is one (fw_ctl_poll) */
    if (self->retune) {
        retune(self); /* no poll since the tracker moved: the step does it (fw_ctl_poll) */
    }
    self->retune = fw_zc_step(&self->zc, y2_urad, d);
    /* a completed bucket is fw_ctl_poll's work (in ADAPTIVE; it checks) */
    if (fw_env_step(&self->env, (uint32_t)self->zc.magnitude_q8)) { /* |x| >= 0 */
        self->adapt_due = true;
    }
    if (!active(self->mode)) {
        self->clamped = false;
        advance_fade(self, now_us);
        return fw_ctl_v_uv(self);
    }
    /* slew theta toward its target, at most d slews this sample; theta and its
     * target lie in [0, 2^31), so their difference fits int32_t */
    const int32_t max_change = self->slew_q31 * (int32_t)d; /* slew_q31 <= 2^27, d <= 15 */
    int32_t change = theta_target(self) - self->theta_q31;
    change = (change > max_change) ? max_change : (change < -max_change) ? -max_change : change;
    self->theta_q31 += change;

    if (self->amp_due) {
        self->amp_g_q31 = amplitude_damping(self); /* no poll since the last sample: the step does it */
    }
    const fw_q31_t g_q31 =
        fw_q31_sub(fw_q31_sub(fw_scale_apply(self->k3_use_t, y2dot_urad_s), self->mu_t_q31), self->amp_g_q31);
    if (d == 1u) {
        self->v_q31 = fw_osc_step(&self->osc, self->theta_q31, g_q31);
    } else {
        /* one step of d theta for d lost samples, d theta <= 1/4 (the rest of the gap is skipped) */
        uint32_t d_osc = d;
        while (d_osc > 1u && (int64_t)self->theta_q31 * (int64_t)d_osc > FW_CTL_D_THETA_MAX_Q31) {
            d_osc--; /* at most FW_CTL_D_MAX - 1 passes */
        }
        self->v_q31 = fw_osc_step(&self->osc, times_d(self->theta_q31, d_osc), times_d(g_q31, d_osc));
    }
    self->amp_due = self->limit_q56 != INT64_MAX; /* the amplitude damping for the new state: the poll's */
    self->clamped = self->osc.clamped;
    if (self->clamped) {
        fw_count_u32(&self->clamp_steps);
    }
    return fw_ctl_v_uv(self);
}

int32_t fw_ctl_idle(fw_ctl_t *self, uint32_t now_us)
{
    if (!active(self->mode)) {
        advance_fade(self, now_us);
    }
    return fw_ctl_v_uv(self);
}

int32_t fw_ctl_v_uv(const fw_ctl_t *self)
{
    /* |V q31 * v_max| < 2^31 * 1e8 < 2^58: exact in int64_t, rounded */
    return (int32_t)(((int64_t)self->v_q31 * self->v_max_uv + FW_Q31_HALF_LSB) >> 31);
}

uint32_t fw_ctl_wc_mrad_s(const fw_ctl_t *self)
{
    return active(self->mode) ? (uint32_t)fw_scale_apply_call(self->wc_mrad_s_per_q31, fw_osc_wt_q31(self->theta_q31, self->mu_t_q31))
                              : 0u;
}

uint32_t fw_ctl_f_flutter_mhz(const fw_ctl_t *self)
{
    return (uint32_t)fw_scale_apply_call(self->f_mhz_per_q31, fw_zc_theta_q31(&self->zc));
}

int32_t fw_ctl_k3_centi_rad(const fw_ctl_t *self)
{
    /* K3 r: r is 1 outside ADAPTIVE, and K3_max / |K3| at the ceiling (to 31 bits: exact in 0.01 1/rad) */
    return fw_scale_apply_call(self->ratio_t, self->gains.k3_centi_rad);
}

int32_t fw_ctl_envelope_urad(const fw_ctl_t *self)
{
    const uint32_t urad = fw_env_peak_q8(&self->env) >> 8u; /* < 2^24 */
    return (int32_t)urad;
}

bool fw_ctl_active(const fw_ctl_t *self)
{
    return active(self->mode);
}

bool fw_ctl_output_live(const fw_ctl_t *self)
{
    return active(self->mode) || self->fading;
}
