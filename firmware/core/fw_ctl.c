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

static bool active(fw_ctl_mode_t mode)
{
    return mode == FW_CTL_FIXED || mode == FW_CTL_TRACKING;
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

/* K3 dt 2^31 / 1e14: Q31 of g per urad/s of y2dot; false when it cannot be formed. */
static bool k3_factor(const fw_ctl_gains_t *g, uint16_t dt_us, fw_scale_t *out)
{
    const bool negative = g->k3_centi_rad < 0;
    const uint64_t k3_magnitude = (uint64_t)(negative ? -(int64_t)g->k3_centi_rad : (int64_t)g->k3_centi_rad);
    return fw_scale_make(k3_magnitude * dt_us * FW_CTL_Q31_SCALE, UINT64_C(100000000000000), negative, out);
}

static void apply_gains(fw_ctl_t *self, const fw_ctl_gains_t *g, fw_scale_t k3_t)
{
    self->gains = *g;
    self->k3_t = k3_t;
    self->mu_t_q31 = fw_scale_apply(self->q31_per_milli, (int32_t)g->mu_c_milli_s);
    self->theta_fixed_q31 =
        fw_osc_theta_q31(fw_scale_apply(self->q31_per_milli, (int32_t)g->wc_fixed_mrad_s), self->mu_t_q31);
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
           def->k3_centi_rad >= lo->k3_centi_rad && def->k3_centi_rad <= hi->k3_centi_rad;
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
    /* pi ~ 355/113 (8.5e-8 relative) for the flutter frequency f = wc / pi.  None of these can
     * fail on a configuration fw_ctl_cfg_valid accepts (dt, fade and K3 in their ranges): one
     * check for all, every factor formed either way (&, not &&) */
    const bool formed = fw_scale_make(dt * FW_CTL_Q31_SCALE, UINT64_C(1000000000), false, &q31_per_milli) &
                        fw_scale_make(FW_CTL_Q31_SCALE, cfg->fade_us, false, &fade) &
                        fw_scale_make(UINT64_C(1000000000), dt * FW_CTL_Q31_SCALE, false, &wc_per_q31) &
                        fw_scale_make(UINT64_C(113000000000), 355u * dt * FW_CTL_Q31_SCALE, false, &f_per_q31) &
                        fw_scale_make(dt * dt * FW_CTL_Q31_SCALE, UINT64_C(1000000000000000), false, &slew) &
                        k3_factor(&cfg->gains_default, cfg->tracker.dt_us, &k3_t);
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
    const int32_t slew_q31 = fw_scale_apply(slew, (int32_t)cfg->wc_rate_mrad_s2);
    /* at least 1 LSB a sample; at most 2^27 (a 6 % jump of theta's range: no limit at all) so d slews fit */
    self->slew_q31 = (slew_q31 < 1) ? 1 : (slew_q31 > FW_CTL_SLEW_MAX) ? FW_CTL_SLEW_MAX : slew_q31;
    self->fade_us = cfg->fade_us;
    self->q31_per_milli = q31_per_milli;
    self->fade_q31_per_us = fade;
    self->wc_mrad_s_per_q31 = wc_per_q31;
    self->f_mhz_per_q31 = f_per_q31;
    self->gains_min = cfg->gains_min;
    self->gains_max = cfg->gains_max;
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
    if (!gains_inside(self, gains) || !k3_factor(gains, self->dt_us, &k3_t)) {
        return FW_CTL_ERR_BOUNDS;
    }
    apply_gains(self, gains, k3_t);
    return FW_CTL_OK;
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
        self->mode = mode; /* FIXED <-> TRACKING (slewed), or no change */
    }
    return FW_CTL_OK;
}

void fw_ctl_failsafe(fw_ctl_t *self, uint32_t now_us)
{
    if (self->mode != FW_CTL_FAILSAFE) {
        start_fade(self, now_us);
        self->mode = FW_CTL_FAILSAFE;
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
     * crossing's work, kept off the sample that divides (fw_zc.h) */
    if (self->retune) {
        self->theta_track_q31 = fw_osc_theta_q31(fw_zc_theta_q31(&self->zc), self->mu_t_q31);
    }
    self->retune = fw_zc_step(&self->zc, y2_urad, d);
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

    const fw_q31_t g_q31 = fw_q31_sub(fw_scale_apply(self->k3_t, y2dot_urad_s), self->mu_t_q31);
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
    return active(self->mode) ? (uint32_t)fw_scale_apply(self->wc_mrad_s_per_q31, fw_osc_wt_q31(self->theta_q31, self->mu_t_q31))
                              : 0u;
}

uint32_t fw_ctl_f_flutter_mhz(const fw_ctl_t *self)
{
    return (uint32_t)fw_scale_apply(self->f_mhz_per_q31, fw_zc_theta_q31(&self->zc));
}

bool fw_ctl_output_live(const fw_ctl_t *self)
{
    return active(self->mode) || self->fading;
}
