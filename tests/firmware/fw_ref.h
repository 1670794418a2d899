/*
 * fw_ref - a double-precision reference of the firmware's tracker and
 * control law (firmware/core/fw_zc, fw_ctl): the same algorithm, written
 * for clarity, without fixed point.  The golden tests hold the firmware to it;
 * test_fw_ref holds it to the plant's reference (plant/control/refctl.c), so
 * the two double references cannot drift apart.
 */
#ifndef FW_REF_H
#define FW_REF_H

#include <stdbool.h>

#include "fw_ctl.h"

typedef struct {
    double dt_s;                 /* nominal sample period */
    double f_min_hz, f_max_hz, f_default_hz;
    double hyst_min;             /* same units as y */
    int hyst_shift;
    double v_max;                /* V in units of v_max: the law runs on V / v_max */
    double v0;
    double wc_rate;              /* rad/s^2 */
    double k3, mu_c;             /* 1/(unit of y), 1/s */
    /* ADAPTIVE, once entered: every bucket of `bucket` samples r = max(A_ref / A, (1 - release) r),
     * K3 = sign(k3) min(k3_max, |k3| r), from the next sample (fw_ctl.h) */
    int bucket;
    double k3_max, release;
    double v_limit, mu_limit;    /* the amplitude limiter: past v_limit (of v_max) mu_limit more damping, ramped
                                    in over v_limit^2 / 8 */
    double amp_damping;          /* damping |k3| amp_damping (V / v_max)^2 (V's amplitude): 1/s per 1/(unit of
                                    y) of k3 */
} fw_ref_cfg_t;

typedef struct {
    fw_ref_cfg_t cfg;
    /* tracker */
    bool primed, armed, have_crossing, valid;
    int stage;                   /* the firmware's crossing pipeline: 0 idle, 1 period, 2 estimate, 3 theta */
    double raw_period, level_delta, slope_then;
    double mean1, mean2, prev, elapsed, peak, threshold, cross_level, cross_slope;
    int mean_shift;
    double window[5];
    int count, head;
    double period;               /* samples */
    /* law */
    double tracked_wt;           /* pi / period, one sample behind a new period (as the tracker) */
    bool retune;                 /* tracked_wt moved: theta_target follows at the next sample */
    double theta_target;         /* wc T the law heads for: tracked_wt one sample later (as fw_ctl) */
    double theta;                /* the oscillator's coefficient in use, slewed (fw_osc_theta_q31) */
    double v, u;                 /* in units of v_max */
    bool clamped;
    /* ADAPTIVE */
    bool adapting;
    double env_filling, env_last, a_ref, ratio, k3, k3_next;
    int env_left;
} fw_ref_t;

/* The reference configured as the firmware is by cfg (y in urad, V in units of v_max), ADAPTIVE's schedule
 * included. */
fw_ref_cfg_t fw_ref_cfg_of(const fw_ctl_cfg_t *cfg);

void fw_ref_init(fw_ref_t *r, const fw_ref_cfg_t *cfg);

/* ADAPTIVE from the next sample: A_ref the envelope now, K3 from the configured gain. */
void fw_ref_enter_adaptive(fw_ref_t *r);

/* One sample in TRACKING (or, once entered, ADAPTIVE) mode; returns V / v_max. */
double fw_ref_step(fw_ref_t *r, double y, double ydot, int d);

/* The tracker alone. */
void fw_ref_track(fw_ref_t *r, double y, int d);

#endif
