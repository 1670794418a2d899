#include "fw_zc.h"

#include <stddef.h>
#include <string.h>

#define FW_ZC_Y_MAX_URAD 2000000
#define FW_ZC_D_MAX 4095u
#define FW_ZC_ONE_Q16 (UINT32_C(1) << 16)
#define FW_ZC_PERIOD_MIN_SAMPLES 4u
#define FW_ZC_PERIOD_MAX_SAMPLES 1024u
#define FW_ZC_PI_Q30 UINT32_C(3373259426) /* pi * 2^30, rounded */
#define FW_ZC_MEAN_SHIFT_MAX 9u

/* 2^16 * 1e9 / (f dt): the period of f_mhz in samples of dt_us, Q16.16 (64-bit, init only). */
static uint64_t period_q16_of(uint32_t f_mhz, uint16_t dt_us)
{
    return ((UINT64_C(1000000000) << 16) + (uint64_t)f_mhz * dt_us / 2u) / ((uint64_t)f_mhz * dt_us);
}

/*
 * pi / P in Q31 = floor(pi 2^47 / P_q16), by long division in 32-bit steps:
 * pi 2^30 / P, then 17 more quotient bits in chunks of 6 (the remainder is
 * below P < 2^26, so remainder << 6 fits 32 bits).  Four UDIVs, exact.
 */
static fw_q31_t theta_of(uint32_t period_q16)
{
    uint32_t quotient = FW_ZC_PI_Q30 / period_q16;
    uint32_t remainder = FW_ZC_PI_Q30 % period_q16;
    uint32_t shifted = remainder << 6;
    quotient = (quotient << 6) + shifted / period_q16;
    remainder = shifted % period_q16;
    shifted = remainder << 6;
    quotient = (quotient << 6) + shifted / period_q16;
    remainder = shifted % period_q16;
    shifted = remainder << 5;
    quotient = (quotient << 5) + shifted / period_q16;
    remainder = shifted % period_q16;
    if (remainder >= period_q16 - remainder) {
        quotient++; /* round to nearest */
    }
    return (fw_q31_t)quotient;
}

/* Mean time constant 2^k with 2^k in (P/2, P]: k = floor(log2 P), at most FW_ZC_MEAN_SHIFT_MAX. */
static uint8_t mean_shift_of(uint32_t period_q16)
{
    /* every period held (the default, a trimmed mean of accepted ones) is inside the band:
     * >= 4 samples, so k >= 2 and the clz of a nonzero value */
    const uint32_t k = 31u - fw_clz32(period_q16 >> 16);
    return (uint8_t)((k > FW_ZC_MEAN_SHIFT_MAX) ? FW_ZC_MEAN_SHIFT_MAX : k);
}

static void set_period(fw_zc_t *self, uint32_t period_q16)
{
    self->period_q16 = period_q16;
    self->theta_q31 = theta_of(period_q16);
    self->mean_shift = mean_shift_of(period_q16);
}

bool fw_zc_cfg_valid(const fw_zc_cfg_t *cfg)
{
    if (cfg == NULL || cfg->dt_us < 100u || cfg->f_min_mhz == 0u ||
        cfg->f_min_mhz >= cfg->f_max_mhz || cfg->f_default_mhz < cfg->f_min_mhz ||
        cfg->f_default_mhz > cfg->f_max_mhz || cfg->hyst_min_urad <= 0 ||
        cfg->hyst_min_urad > FW_ZC_Y_MAX_URAD || cfg->hyst_shift < 1u || cfg->hyst_shift > 6u) {
        return false;
    }
    /* the band must span 4..1024 samples a period */
    return period_q16_of(cfg->f_max_mhz, cfg->dt_us) >= ((uint64_t)FW_ZC_PERIOD_MIN_SAMPLES << 16) &&
           period_q16_of(cfg->f_min_mhz, cfg->dt_us) <= ((uint64_t)FW_ZC_PERIOD_MAX_SAMPLES << 16);
}

fw_zc_status_t fw_zc_init(fw_zc_t *self, const fw_zc_cfg_t *cfg)
{
    if (self == NULL || !fw_zc_cfg_valid(cfg)) {
        return FW_ZC_ERR_ARG;
    }
    (void)memset(self, 0, sizeof *self);
    self->period_min_q16 = (uint32_t)period_q16_of(cfg->f_max_mhz, cfg->dt_us);
    self->period_max_q16 = (uint32_t)period_q16_of(cfg->f_min_mhz, cfg->dt_us);
    self->hyst_min_q8 = cfg->hyst_min_urad * 256;
    self->hyst_shift = cfg->hyst_shift;
    self->threshold_q8 = self->hyst_min_q8;
    set_period(self, (uint32_t)period_q16_of(cfg->f_default_mhz, cfg->dt_us));
    return FW_ZC_OK;
}

FW_INLINE uint32_t min_u32(uint32_t a, uint32_t b)
{
    return (a < b) ? a : b;
}

FW_INLINE uint32_t max_u32(uint32_t a, uint32_t b)
{
    return (a > b) ? a : b;
}

/*
 * The mean of the window without its largest and smallest entries
 * (median-of-5, then smoothing; the median of 3 while the window fills).
 * Written out for each fill (3, 4, 5), so every case is straight-line code
 * on the worst step's path.
 */
static uint32_t trimmed_mean(const fw_zc_t *self)
{
    const uint32_t *w = self->window_q16; /* sums <= 5 * 2^26: periods are at most 1024 samples */
    const uint32_t lo4 = min_u32(min_u32(w[0], w[1]), min_u32(w[2], w[3]));
    const uint32_t hi4 = max_u32(max_u32(w[0], w[1]), max_u32(w[2], w[3]));
    const uint32_t sum4 = w[0] + w[1] + w[2] + w[3];
    if (self->window_count == FW_ZC_WINDOW) {
        return (sum4 + w[4] - min_u32(lo4, w[4]) - max_u32(hi4, w[4]) + 1u) / 3u;
    }
    if (self->window_count == 4u) {
        return (sum4 - lo4 - hi4 + 1u) / 2u;
    }
    const uint32_t sum3 = w[0] + w[1] + w[2];
    return sum3 - min_u32(min_u32(w[0], w[1]), w[2]) - max_u32(max_u32(w[0], w[1]), w[2]);
}

/* A measured period into the window, if inside the band; true when an estimate can be formed. */
static bool accept_period(fw_zc_t *self, uint32_t period_q16)
{
    if (period_q16 < self->period_min_q16 || period_q16 > self->period_max_q16) {
        fw_count_u32(&self->rejected);
        return false;
    }
    fw_count_u32(&self->accepted);
    self->window_q16[self->window_head] = period_q16;
    self->window_head = (self->window_head + 1u < FW_ZC_WINDOW) ? (uint8_t)(self->window_head + 1u) : 0u;
    if (self->window_count < FW_ZC_WINDOW) {
        self->window_count++;
    }
    return self->window_count >= FW_ZC_MIN_PERIODS;
}

/* Fraction of the way from prev (< 0) to x (>= 0) where the line crosses 0, Q16. */
static uint32_t crossing_fraction_q16(int32_t prev_q8, int32_t x_q8)
{
    const uint32_t num = (uint32_t)(-(int64_t)prev_q8);
    const int64_t span = (int64_t)x_q8 - (int64_t)prev_q8; /* >= num > 0, < 2^31 */
    const uint32_t den = (uint32_t)span;
    /* halve both until den < 2^16, so num << 16 fits (one CLZ, no loop) */
    const uint32_t bits = 32u - fw_clz32(den);
    const uint32_t shift = (bits > 16u) ? bits - 16u : 0u;
    /* den >= num > 0, so d >= 1 (>= 2^15 once halved); the max(d, 1) only keeps that visible
     * to a checker, without a branch */
    const uint32_t n = num >> shift, d = den >> shift;
    const uint32_t divisor = d | ((d - 1u) >> 31); /* d < 2^17: 1 when d is 0, else d */
    return ((n << 16) + divisor / 2u) / divisor;
}

/*
 * How much later a rising edge of this slope (Q8 per sample) crosses a level
 * delta_q8 higher, in samples Q16: delta 2^16 / slope.  Both are halved
 * together until |delta| < 2^15, so delta 2^16 fits int32_t; a shift that
 * still does not fit saturates (the period it corrects then leaves the band).
 */
static int32_t level_shift_q16(int32_t delta_q8, int32_t slope_q8)
{
    const uint32_t magnitude = (delta_q8 < 0) ? (uint32_t)(-(int64_t)delta_q8) : (uint32_t)delta_q8;
    const uint32_t bits = 32u - fw_clz32(magnitude);
    const uint32_t shift = (bits > 15u) ? bits - 15u : 0u;
    const int32_t den = slope_q8 >> shift; /* slope_q8 >= 1 */
    if (den < 1) {
        return (delta_q8 > 0) ? INT32_MAX : -INT32_MAX;
    }
    const uint32_t reduced = magnitude >> shift; /* < 2^15 */
    const int32_t num = (int32_t)reduced;
    const int32_t shift_q16 = (num * 65536) / den;
    return (delta_q8 < 0) ? -shift_q16 : shift_q16;
}

/*
 * The rest of a crossing's work, one stage a sample so no sample does it
 * all: the period's level correction and band check, then the estimate
 * (trimmed mean), then pi / P and the mean's time constant.  Returns true
 * when theta moved.
 */
static bool advance_pipeline(fw_zc_t *self)
{
    if (self->stage == FW_ZC_STAGE_ESTIMATE) {
        /* both ends of the period at the level of the later crossing: the mean moved in between */
        const int64_t period = (int64_t)self->raw_period_q16 -
                               (int64_t)level_shift_q16(self->level_delta_q8, self->slope_then_q8);
        const uint32_t clamped = (period < 0) ? 0u : (period > (int64_t)UINT32_MAX) ? UINT32_MAX : (uint32_t)period;
        if (!accept_period(self, clamped)) {
            self->stage = (uint8_t)FW_ZC_STAGE_IDLE;
            return false;
        }
        self->stage = (uint8_t)FW_ZC_STAGE_MEAN;
        return false;
    }
    if (self->stage == FW_ZC_STAGE_MEAN) {
        self->period_q16 = trimmed_mean(self);
        self->stage = (uint8_t)FW_ZC_STAGE_THETA;
        return false;
    }
    if (self->stage == FW_ZC_STAGE_THETA) {
        self->mean_shift = mean_shift_of(self->period_q16);
        self->theta_q31 = theta_of(self->period_q16);
        self->valid = true;
        self->stage = (uint8_t)FW_ZC_STAGE_IDLE;
        return true;
    }
    return false;
}

bool fw_zc_step(fw_zc_t *self, int32_t y_urad, uint32_t d_samples)
{
    const int32_t y = (y_urad > FW_ZC_Y_MAX_URAD) ? FW_ZC_Y_MAX_URAD
                      : (y_urad < -FW_ZC_Y_MAX_URAD) ? -FW_ZC_Y_MAX_URAD : y_urad;
    const uint32_t d = (d_samples < 1u) ? 1u : (d_samples > FW_ZC_D_MAX) ? FW_ZC_D_MAX : d_samples;
    const int32_t y_q8 = y * 256;
    if (!self->primed) {
        self->mean1_q8 = y_q8;
        self->mean2_q8 = y_q8;
        self->prev_q8 = 0;
        self->primed = true;
        return false;
    }
    const bool moved = advance_pipeline(self);
    self->mean1_q8 += (y_q8 - self->mean1_q8) >> self->mean_shift;
    self->mean2_q8 += (self->mean1_q8 - self->mean2_q8) >> self->mean_shift;
    const int32_t x = y_q8 - self->mean2_q8;
    self->elapsed_q16 = fw_u32_add_sat(self->elapsed_q16, d << 16);

    if (self->armed && self->prev_q8 < 0 && x >= 0) {
        const uint32_t after_q16 = d * (FW_ZC_ONE_Q16 - crossing_fraction_q16(self->prev_q8, x));
        if (self->have_crossing && self->stage == FW_ZC_STAGE_IDLE) {
            /* the period; its level correction and the estimate follow at the next sample */
            self->raw_period_q16 = self->elapsed_q16 - after_q16; /* elapsed includes this sample's d */
            self->level_delta_q8 = self->mean2_q8 - self->cross_level_q8;
            self->slope_then_q8 = self->cross_slope_q8;
            self->stage = (uint8_t)FW_ZC_STAGE_ESTIMATE;
        } else if (self->have_crossing) {
            /* the last period's estimate is still under way: < 4 steps apart, i.e. below
             * the band unless frames were lost; dropped and counted */
            fw_count_u32(&self->rejected);
        } else {
            /* the first crossing: nothing to measure from yet */
        }
        const int32_t rise = x - self->prev_q8; /* > 0, < 2^31 */
        const uint32_t rise_q8 = (uint32_t)rise;
        const int32_t slope_q8 = (int32_t)((d == 1u) ? rise_q8 : rise_q8 / d);
        self->cross_slope_q8 = (slope_q8 < 1) ? 1 : slope_q8;
        self->cross_level_q8 = self->mean2_q8;
        self->have_crossing = true;
        self->elapsed_q16 = after_q16;
        fw_count_u32(&self->crossings);
        self->armed = false;
        const int32_t from_peak = self->peak_q8 >> self->hyst_shift;
        self->threshold_q8 = (from_peak > self->hyst_min_q8) ? from_peak : self->hyst_min_q8;
        self->peak_q8 = 0;
    }
    const int32_t magnitude = (x < 0) ? -x : x;
    self->magnitude_q8 = magnitude;
    if (magnitude > self->peak_q8) {
        self->peak_q8 = magnitude;
        if (!self->have_crossing && (magnitude >> self->hyst_shift) > self->threshold_q8) {
            self->threshold_q8 = magnitude >> self->hyst_shift; /* no cycle seen yet: running peak */
        }
    }
    if (!self->armed) {
        /* the threshold follows a shrinking envelope down to the floor (time constant
         * 2^(mean_shift+1) samples, P..2P): set from one cycle's peak only, a drop of more
         * than 2^hyst_shift, or one spike, would never re-arm, and suppression is such a drop */
        const int32_t decayed = self->threshold_q8 - (self->threshold_q8 >> (self->mean_shift + 1u));
        self->threshold_q8 = (decayed > self->hyst_min_q8) ? decayed : self->hyst_min_q8;
        self->armed = x < -self->threshold_q8;
    }
    self->prev_q8 = x;
    return moved;
}
