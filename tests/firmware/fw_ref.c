#include "fw_ref.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The mean's time constant 2^k, 2^k in (P/2, P]. */
static int mean_shift_of(double period)
{
    int log2 = 0;
    for (double p = floor(period); p > 1.0; p = floor(p / 2.0)) {
        log2++;
    }
    return log2 < 1 ? 1 : log2 > 9 ? 9 : log2;
}

fw_ref_cfg_t fw_ref_cfg_of(const fw_ctl_cfg_t *cfg)
{
    const double dt = cfg->tracker.dt_us * 1e-6;
    const fw_ref_cfg_t rcfg = {
        .dt_s = dt, .f_min_hz = cfg->tracker.f_min_mhz / 1000.0, .f_max_hz = cfg->tracker.f_max_mhz / 1000.0,
        .f_default_hz = cfg->tracker.f_default_mhz / 1000.0,
        .hyst_min = cfg->tracker.hyst_min_urad, .hyst_shift = cfg->tracker.hyst_shift,
        .v_max = cfg->v_max_uv, .v0 = cfg->v0_uv, .wc_rate = cfg->wc_rate_mrad_s2 * 1e-3,
        .k3 = cfg->gains_default.k3_centi_rad * 1e-2 * 1e-6, /* per urad */
        .mu_c = cfg->gains_default.mu_c_milli_s * 1e-3,
        .bucket = (int)lround(cfg->adapt_default.env_hold_ms * 1e-3 / (2.0 * dt)),
        .k3_max = cfg->adapt_default.k3_max_centi_rad * 1e-2 * 1e-6,
        .release = cfg->adapt_default.k3_release_pct * 1e-2,
        .v_limit = cfg->adapt_default.v_limit_pct * 1e-2, .mu_limit = cfg->adapt_default.mu_limit_s,
        .amp_damping = cfg->adapt_default.amp_damping_rad_s * 1e6, /* per 1/urad of K3 */
    };
    return rcfg;
}

void fw_ref_init(fw_ref_t *r, const fw_ref_cfg_t *cfg)
{
    memset(r, 0, sizeof *r);
    r->cfg = *cfg;
    r->threshold = cfg->hyst_min;
    r->period = 1.0 / (cfg->f_default_hz * cfg->dt_s);
    r->mean_shift = mean_shift_of(r->period);
    r->theta_target = M_PI / r->period;
    r->theta = 2.0 * sin(0.5 * r->theta_target) * (1.0 - 0.25 * cfg->mu_c * cfg->dt_s);
    r->v = cfg->v0 / cfg->v_max;
    r->env_left = cfg->bucket;
    r->ratio = 1.0;
    r->k3 = r->k3_next = cfg->k3;
}

static bool accept_period(fw_ref_t *r, double period)
{
    const double p_min = 1.0 / (r->cfg.f_max_hz * r->cfg.dt_s), p_max = 1.0 / (r->cfg.f_min_hz * r->cfg.dt_s);
    if (period < p_min || period > p_max) {
        return false;
    }
    r->window[r->head] = period;
    r->head = (r->head + 1) % 5;
    r->count = r->count < 5 ? r->count + 1 : 5;
    return r->count >= 3;
}

/* The trimmed mean of the window (as the firmware: drop the largest and the smallest). */
static void estimate(fw_ref_t *r)
{
    double sum = 0.0, lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < r->count; i++) {
        sum += r->window[i];
        lo = fmin(lo, r->window[i]);
        hi = fmax(hi, r->window[i]);
    }
    r->period = (sum - lo - hi) / (r->count - 2);
    r->valid = true;
}

void fw_ref_track(fw_ref_t *r, double y, int d)
{
    if (!r->primed) {
        r->mean1 = r->mean2 = y;
        r->primed = true;
        return;
    }
    /* the firmware's pipeline: one stage of a crossing's work per sample */
    switch (r->stage) {
    case 1:
        r->stage = accept_period(r, r->raw_period - r->level_delta / r->slope_then) ? 2 : 0;
        break;
    case 2:
        estimate(r);
        r->stage = 3;
        break;
    case 3:
        r->mean_shift = mean_shift_of(r->period);
        r->tracked_wt = M_PI / r->period;
        r->retune = true;
        r->stage = 0;
        break;
    default: break;
    }
    const double a = ldexp(1.0, -r->mean_shift);
    r->mean1 += (y - r->mean1) * a;
    r->mean2 += (r->mean1 - r->mean2) * a;
    const double x = y - r->mean2;
    r->elapsed += d;
    if (r->armed && r->prev < 0.0 && x >= 0.0) {
        const double after = d * (1.0 - (-r->prev) / (x - r->prev));
        if (r->have_crossing && r->stage == 0) {
            r->raw_period = r->elapsed - after;
            r->level_delta = r->mean2 - r->cross_level;
            r->slope_then = r->cross_slope;
            r->stage = 1;
        }
        r->cross_slope = (x - r->prev) / d;
        r->cross_level = r->mean2;
        r->have_crossing = true;
        r->elapsed = after;
        r->armed = false;
        r->threshold = fmax(r->cfg.hyst_min, ldexp(r->peak, -r->cfg.hyst_shift));
        r->peak = 0.0;
    }
    if (fabs(x) > r->peak) {
        r->peak = fabs(x);
        if (!r->have_crossing) {
            r->threshold = fmax(r->threshold, ldexp(r->peak, -r->cfg.hyst_shift));
        }
    }
    if (!r->armed) {
        r->threshold = fmax(r->cfg.hyst_min, r->threshold - ldexp(r->threshold, -(r->mean_shift + 1)));
        r->armed = x < -r->threshold;
    }
    r->prev = x;
}

/* The envelope of the offset-removed signal in buckets; at the end of each, ADAPTIVE's next K3. */
static void follow_envelope(fw_ref_t *r)
{
    r->env_filling = fmax(r->env_filling, fabs(r->prev));
    if (--r->env_left > 0) {
        return;
    }
    r->env_left = r->cfg.bucket;
    const double a = r->env_filling;
    r->env_last = a;
    r->env_filling = 0.0;
    if (!r->adapting) {
        return;
    }
    const double ratio_max = fabs(r->cfg.k3_max / r->cfg.k3);
    r->a_ref = fmax(r->a_ref, a);
    r->ratio = fmin(ratio_max, fmax((a > 0.0) ? r->a_ref / a : ratio_max, (1.0 - r->cfg.release) * r->ratio));
    r->k3_next = copysign(fmin(r->cfg.k3_max, fabs(r->cfg.k3) * r->ratio), r->cfg.k3);
}

void fw_ref_enter_adaptive(fw_ref_t *r)
{
    r->adapting = true;
    r->a_ref = fmax(r->env_filling, r->env_last);
    r->ratio = 1.0;
    r->k3 = r->k3_next = r->cfg.k3;
}

double fw_ref_step(fw_ref_t *r, double y, double ydot, int d)
{
    if (r->retune) { /* the controller takes a new period one sample after the tracker (fw_ctl.c) */
        r->theta_target = r->tracked_wt;
        r->retune = false;
    }
    r->k3 = r->k3_next;
    fw_ref_track(r, y, d);
    follow_envelope(r);
    const double dt = r->cfg.dt_s;
    /* slewed as the firmware does, on the coefficient at which the scheme runs at the continuous
     * frequency (fw_osc.h): sin exact here, a series there */
    const double target = 2.0 * sin(0.5 * r->theta_target) * (1.0 - 0.25 * r->cfg.mu_c * dt);
    const double slew = r->cfg.wc_rate * dt * dt * d;
    r->theta += fmax(-slew, fmin(slew, target - r->theta));
    int d_osc = d; /* one step spans at most d theta = 1/4 (fw_ctl.h) */
    while (d_osc > 1 && r->theta * d_osc > 0.25) {
        d_osc--;
    }
    const double lim2 = r->cfg.v_limit * r->cfg.v_limit;
    const double over = r->adapting ? (r->v * r->v + r->u * r->u - lim2) / (0.125 * lim2) : 0.0;
    const double quadratic = r->adapting ? r->cfg.amp_damping * fabs(r->k3) * (r->v * r->v + r->u * r->u) : 0.0;
    const double mu = r->cfg.mu_c + quadratic + r->cfg.mu_limit * fmax(0.0, fmin(1.0, over));
    const double theta = r->theta * d_osc, g = d_osc * dt * (r->k3 * ydot - mu);
    r->u = r->u - theta * r->v + g * r->u;
    r->v = r->v + theta * r->u;
    r->clamped = fabs(r->v) > 1.0;
    r->v = fmax(-1.0, fmin(1.0, r->v));
    return r->v;
}
