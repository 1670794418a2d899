/*
 * fw_zc - the flutter frequency, tracked from the zero crossings of the
 * mode-2 signal.
 *
 * Per sample (y, and how many nominal sample periods d have passed since
 * the last one):
 *   1. offset removal: y minus a moving mean.  The wing oscillates about a
 *      deflected shape, and the controller's one-signed torque moves that
 *      shape, so the mean is followed by two cascaded exponential averages
 *      whose time constant follows the tracked period (P/2..P samples:
 *      the ripple it keeps is at the fundamental and shifts every crossing
 *      alike);
 *   2. upward crossings only, re-armed by hysteresis: after a crossing the
 *      signal must go below -h before the next one counts, h being a
 *      fraction (2^-hyst_shift) of the last cycle's peak, never below
 *      hyst_min_urad, so noise near zero cannot make false crossings; while
 *      it waits to re-arm, h decays toward hyst_min_urad with a time
 *      constant of one to two periods, so a flutter that shrinks (what
 *      suppression does) or a single spike cannot freeze the tracker;
 *   3. the crossing instant by linear interpolation between the two samples
 *      around it (one 32/32 division); the previous crossing is moved to the
 *      level the mean has now, along its own slope, so a drifting mean (the
 *      start-up, the controller's torque) does not bias the period;
 *   4. the period between successive crossings, accepted only inside the
 *      configured flutter band; rejected periods are counted;
 *   5. the last five accepted periods without their largest and smallest,
 *      averaged (median-of-5, then smoothing that one outlier cannot pull);
 *      the estimate is valid from the third accepted period on.  Before
 *      that, and whenever crossings stop, the last good (or the configured
 *      default) period is held.
 *
 * The output is theta_q31 = pi / P (P in samples), which is wc T for the
 * controller frequency wc = half the flutter angular frequency: the
 * tracker works in sample time and needs no physical units at run time.
 *
 * Formats: y in micro-radians (int32_t, |y| <= 2e6 as on the bus), held
 * internally in Q8 (y * 256, |.| < 2^29).  Times and periods in samples,
 * Q16.16 (uint32_t): periods up to 65535 samples.
 *
 * Scaling and overflow: offset-removed values differ by < 2^31, so the
 * interpolation's numerator and denominator fit uint32_t; both are halved
 * together until the denominator is below 2^16 (<= 14 halvings), so the
 * numerator shifted by 16 still fits.  The elapsed time saturates at
 * UINT32_MAX, which lies outside any band.  The sum of three periods is
 * below 2^34 and is formed in uint64_t.  pi / P: (pi 2^29) / (P in Q8) is
 * a 32/32 division whose quotient (< 2^21 because P > 4 samples) is
 * shifted left by 10; its relative resolution is better than 1e-4 for
 * P <= 512 samples.
 *
 * Work per sample: constant, plus at most one stage of a crossing's work:
 * the interpolation (one division), the level correction and band check
 * (one), the trimmed mean (one), or pi / P (four): four samples, which the
 * band's four samples a period leave for it.  No heap, no recursion; all loops bounded by constants.
 */
#ifndef FW_ZC_H
#define FW_ZC_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_q31.h"
#include "fw_scale.h"

#define FW_ZC_WINDOW 5u
#define FW_ZC_MIN_PERIODS 3u  /* accepted periods before the estimate is valid */

/* fw_zc_t.stage: where a crossing's work has got to (fw_zc_step) */
#define FW_ZC_STAGE_IDLE 0u
#define FW_ZC_STAGE_ESTIMATE 1u
#define FW_ZC_STAGE_MEAN 2u
#define FW_ZC_STAGE_THETA 3u

typedef struct {
    uint16_t dt_us;            /* nominal sample period, 100..65535 us */
    uint32_t f_min_mhz;        /* flutter band, mHz: periods outside it are rejected */
    uint32_t f_max_mhz;        /* f_max <= 1/(4 dt): at least 4 samples a period */
    uint32_t f_default_mhz;    /* held before the first valid estimate; inside the band */
    int32_t hyst_min_urad;     /* smallest re-arm threshold, > 0: above the sensor noise (~4 sigma),
                                  or noise alone can arm the first crossing at start-up */
    uint8_t hyst_shift;        /* re-arm below -(last peak >> hyst_shift), 1..6 */
} fw_zc_cfg_t;

typedef enum {
    FW_ZC_OK = 0,
    FW_ZC_ERR_ARG = -1,        /* NULL, or a configuration value out of its range */
} fw_zc_status_t;

typedef struct {
    /* from the configuration (init) */
    uint32_t period_min_q16, period_max_q16; /* accepted band, samples Q16.16 */
    int32_t hyst_min_q8;                     /* urad Q8 */
    uint8_t hyst_shift;
    /* offset removal */
    bool primed;                             /* the first sample has set the mean */
    int32_t mean1_q8, mean2_q8;              /* cascaded averages of y, urad Q8 */
    uint8_t mean_shift;                      /* time constant 2^mean_shift samples */
    /* crossings */
    int32_t prev_q8;                         /* last offset-removed sample, urad Q8 */
    bool armed;                              /* went below -threshold since the last crossing */
    bool have_crossing;                      /* a crossing instant to measure from */
    uint32_t elapsed_q16;                    /* samples since the last crossing, saturating */
    int32_t cross_level_q8;                  /* the mean at the last crossing, urad Q8 */
    int32_t cross_slope_q8;                  /* the rise per sample there, urad Q8, >= 1 */
    int32_t peak_q8;                         /* largest |x| since the last crossing */
    int32_t magnitude_q8;                    /* |x| of the last sample (the envelope's input, fw_env) */
    int32_t threshold_q8;                    /* current re-arm threshold, > 0 */
    /* periods */
    uint32_t window_q16[FW_ZC_WINDOW];       /* last accepted periods, ring */
    uint8_t window_count, window_head;
    /* a crossing's work, one stage a sample (fw_zc_step) */
    uint8_t stage;                           /* FW_ZC_STAGE_* */
    uint32_t raw_period_q16;                 /* crossing to crossing, samples Q16.16 */
    int32_t level_delta_q8;                  /* how far the mean moved over it, urad Q8 */
    int32_t slope_then_q8;                   /* the earlier crossing's slope, urad Q8 per sample */
    uint32_t period_q16;                     /* estimate (or default), samples Q16.16 */
    fw_q31_t theta_q31;                      /* pi / period (one sample behind a new period) */
    bool valid;
    /* counts (saturating) */
    uint32_t crossings;
    uint32_t accepted;
    uint32_t rejected;                       /* periods outside the band */
} fw_zc_t;

/* true when every cfg value lies in its range (NULL: false). */
bool fw_zc_cfg_valid(const fw_zc_cfg_t *cfg);

/* Check cfg, then start with the default period and no mean.  No work beyond a few divisions. */
FW_CHECK_RESULT fw_zc_status_t fw_zc_init(fw_zc_t *self, const fw_zc_cfg_t *cfg);

/*
 * One sample y_urad (|y| <= 1e6), d_samples = nominal periods since the
 * previous sample (1 normally, more after lost frames; 1..4095).  Returns
 * true when theta moved at this sample.  A crossing's work is split over
 * three samples to keep the worst one short: the crossing (interpolation),
 * then the period (level correction, band) and the estimate, then pi / P
 * (and the mean's time constant).  A crossing while that is still under
 * way (< 3 steps after the last, below any band unless frames were lost) is
 * dropped and counted as rejected.
 */
bool fw_zc_step(fw_zc_t *self, int32_t y_urad, uint32_t d_samples);

/* wc T = pi / P for the estimate (or the default), Q31, in (0, pi/4]; one sample behind the period. */
static inline fw_q31_t fw_zc_theta_q31(const fw_zc_t *self)
{
    return self->theta_q31;
}

/* The estimated flutter period in samples, Q16.16. */
static inline uint32_t fw_zc_period_q16(const fw_zc_t *self)
{
    return self->period_q16;
}

static inline bool fw_zc_valid(const fw_zc_t *self)
{
    return self->valid;
}

#endif
