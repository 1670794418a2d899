#include "refctl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define REFCTL_SUBSTEPS 4

/* Samples an envelope bucket: half the hold, at least one. */
static int bucket_length(const refctl_cfg_t *cfg)
{
    return (int)fmax(1.0, round(0.5 * cfg->env_hold_s / cfg->dt_s));
}

int refctl_init(refctl_t *c, const refctl_cfg_t *cfg, char *err, size_t err_size)
{
    const char *bad = !(cfg->dt_s > 0.0)                                  ? "dt must be > 0"
                      : !(cfg->mu_c >= 0.0)                               ? "mu_c must be >= 0"
                      : !isfinite(cfg->k3)                                ? "K3 must be finite"
                      : !(cfg->wc_fixed > 0.0 && cfg->wc_fixed * cfg->dt_s < 0.5 * M_PI)
                                                                          ? "wc_fixed must be in (0, pi / (2 dt))"
                      : !(cfg->v_max > 0.0)                               ? "V_max must be > 0"
                      : !(cfg->v0 > 0.0 && cfg->v0 <= cfg->v_max)         ? "V0 must be in (0, V_max]"
                      : !(cfg->wc_rate > 0.0)                             ? "the wc slew rate must be > 0"
                      : !(cfg->f_min_hz > 0.0 && cfg->f_min_hz < cfg->f_max_hz && cfg->f_max_hz * cfg->dt_s <= 0.25)
                          ? "the band needs 0 < f_min < f_max <= 1 / (4 dt)"
                      : !(cfg->f_default_hz >= cfg->f_min_hz && cfg->f_default_hz <= cfg->f_max_hz)
                          ? "the default frequency must lie inside the band"
                      : !(cfg->hyst_min > 0.0)                            ? "the hysteresis floor must be > 0"
                      : (cfg->hyst_shift < 1 || cfg->hyst_shift > 6)      ? "hyst_shift must be 1..6"
                      : !(fabs(cfg->k3_max) >= fabs(cfg->k3) && isfinite(cfg->k3_max))
                          ? "K3_max must be finite and at least |K3|"
                      : !(cfg->env_hold_s >= 2.0 * cfg->dt_s && cfg->env_hold_s <= 100.0)
                          ? "the envelope hold must be 2 dt .. 100 s"
                      : !(cfg->k3_release >= 0.0 && cfg->k3_release <= 0.99) ? "the K3 release must be 0 .. 0.99"
                      : !(cfg->v_limit > 0.0 && cfg->v_limit <= cfg->v_max) ? "V_limit must be in (0, V_max]"
                      : !(cfg->mu_limit >= 0.0 && cfg->mu_limit <= 1e3) ? "mu_limit must be 0 .. 1000 1/s"
                      : !(cfg->amp_damping >= 0.0 && cfg->amp_damping <= 1e3) ? "amp_damping must be 0 .. 1000 rad/s"
                                                                          : NULL;
    if (bad != NULL) {
        snprintf(err, err_size, "reference controller: %s", bad);
        return -1;
    }
    memset(c, 0, sizeof *c);
    c->cfg = *cfg;
    c->mode = REFCTL_OFF;
    c->threshold = cfg->hyst_min;
    c->period = 1.0 / (cfg->f_default_hz * cfg->dt_s);
    c->wc = M_PI / (c->period * cfg->dt_s);
    c->env_len = bucket_length(cfg);
    c->k3 = c->k3_next = cfg->k3;
    c->ratio = 1.0;
    return 0;
}

double refctl_envelope(const refctl_t *c)
{
    return fmax(c->env_cur, c->env_prev);
}

void refctl_set_mode(refctl_t *c, refctl_mode_t mode)
{
    if (mode != REFCTL_OFF && c->mode == REFCTL_OFF) {
        c->v = c->cfg.v0;
        c->vdot = 0.0;
        c->u = 0.0;
        c->wc = (mode == REFCTL_FIXED) ? c->cfg.wc_fixed : M_PI / (c->period * c->cfg.dt_s);
    }
    if (mode == REFCTL_ADAPTIVE && c->mode != REFCTL_ADAPTIVE) {
        c->a_ref = refctl_envelope(c);
    }
    c->k3 = c->k3_next = c->cfg.k3; /* ADAPTIVE starts from it */
    c->ratio = 1.0;
    if (mode == REFCTL_OFF) {
        c->v = 0.0;
        c->vdot = 0.0;
        c->u = 0.0;
    }
    c->mode = mode;
}

void refctl_set_schedule(refctl_t *c, double k3_max, double env_hold_s, double k3_release, double v_limit,
                         double mu_limit, double amp_damping)
{
    if (!(k3_max >= 0.0 && env_hold_s >= 2.0 * c->cfg.dt_s && env_hold_s <= 100.0 && k3_release >= 0.0 &&
          k3_release <= 0.99 && v_limit > 0.0 && v_limit <= c->cfg.v_max && mu_limit >= 0.0 && mu_limit <= 1e3 &&
          amp_damping >= 0.0 && amp_damping <= 1e3)) {
        return;
    }
    c->cfg.amp_damping = amp_damping;
    c->cfg.k3_max = copysign(k3_max, c->cfg.k3);
    c->cfg.env_hold_s = env_hold_s;
    c->cfg.k3_release = k3_release;
    c->cfg.v_limit = v_limit;
    c->cfg.mu_limit = mu_limit;
    c->env_len = bucket_length(&c->cfg);
}

void refctl_set_state(refctl_t *c, double v, double vdot)
{
    c->v = v;
    c->vdot = vdot;
    c->u = (c->wc > 0.0) ? vdot / c->wc : 0.0;
}

double refctl_flutter_hz(const refctl_t *c)
{
    return 1.0 / (c->period * c->cfg.dt_s);
}

/* The mean of the last five accepted periods without their largest and smallest (of three: the middle). */
static double trimmed_mean(const refctl_t *c)
{
    double sum = 0.0, lo = c->window[0], hi = c->window[0];
    for (int i = 0; i < c->count; i++) {
        sum += c->window[i];
        lo = fmin(lo, c->window[i]);
        hi = fmax(hi, c->window[i]);
    }
    return (sum - lo - hi) / (double)(c->count - 2);
}

/* One sample into the zero-crossing tracker (fw_zc's rules, in samples and double precision); y about its mean. */
static double track(refctl_t *c, double y)
{
    if (!c->primed) {
        c->mean1 = c->mean2 = y;
        c->primed = true;
        return 0.0;
    }
    /* two cascaded averages with a time constant between P/2 and P samples */
    const double a = 1.0 / ldexp(1.0, (int)fmin(9.0, floor(log2(c->period))));
    c->mean1 += (y - c->mean1) * a;
    c->mean2 += (c->mean1 - c->mean2) * a;
    const double x = y - c->mean2;
    c->elapsed += 1.0;
    if (c->armed && c->prev < 0.0 && x >= 0.0) {
        const double after = 1.0 - (-c->prev) / (x - c->prev); /* the crossing is this far before now */
        if (c->have_crossing) {
            /* the earlier crossing moved to today's mean along its own slope */
            const double period = (c->elapsed - after) - (c->mean2 - c->cross_level) / c->cross_slope;
            if (period >= 1.0 / (c->cfg.f_max_hz * c->cfg.dt_s) && period <= 1.0 / (c->cfg.f_min_hz * c->cfg.dt_s)) {
                c->window[c->head] = period;
                c->head = (c->head + 1) % 5;
                c->count = (c->count < 5) ? c->count + 1 : 5;
                if (c->count >= 3) {
                    c->period = trimmed_mean(c);
                    c->valid = true;
                }
            } else {
                c->rejected++;
            }
        }
        c->cross_slope = fmax(x - c->prev, 1e-300);
        c->cross_level = c->mean2;
        c->have_crossing = true;
        c->elapsed = after;
        c->crossings++;
        c->armed = false;
        c->threshold = fmax(c->cfg.hyst_min, ldexp(c->peak, -c->cfg.hyst_shift));
        c->peak = 0.0;
    }
    if (fabs(x) > c->peak) {
        c->peak = fabs(x);
        if (!c->have_crossing) {
            c->threshold = fmax(c->threshold, ldexp(c->peak, -c->cfg.hyst_shift));
        }
    }
    if (!c->armed) {
        /* the threshold follows a shrinking envelope down to its floor, time constant P..2P */
        c->threshold = fmax(c->cfg.hyst_min, c->threshold * (1.0 - 0.5 * a));
        c->armed = x < -c->threshold;
    }
    c->prev = x;
    return x;
}

/* The envelope's buckets; at the end of each, ADAPTIVE's gain for the next (the one division, once a bucket). */
static void follow_envelope(refctl_t *c, double x)
{
    c->env_cur = fmax(c->env_cur, fabs(x));
    if (++c->env_count < c->env_len) {
        return;
    }
    c->env_prev = c->env_cur;
    c->env_cur = 0.0;
    c->env_count = 0;
    if (c->mode == REFCTL_ADAPTIVE) {
        const double a = c->env_prev;
        const double ratio_max = (c->cfg.k3 != 0.0) ? fabs(c->cfg.k3_max / c->cfg.k3) : 1.0;
        c->a_ref = fmax(c->a_ref, a);
        const double ratio = fmax((a > 0.0) ? c->a_ref / a : ratio_max, (1.0 - c->cfg.k3_release) * c->ratio);
        c->ratio = fmin(ratio, ratio_max);
        c->k3_next = copysign(fmin(fabs(c->cfg.k3_max), fabs(c->cfg.k3) * c->ratio), c->cfg.k3);
    }
}

/* The law's damping at (V, Vdot): mu_c, plus ADAPTIVE's amplitude damping amp_damping |K3| (A_V /
 * v_max)^2 and its limiter past v_limit, ramped in over REFCTL_LIMIT_RAMP of v_limit^2 (continuous: a
 * switch would make two implementations of it part ways wherever one sample lands on either side of
 * the threshold). */
#define REFCTL_LIMIT_RAMP 0.125
static double damping(const refctl_t *c, double v, double vdot)
{
    if (c->mode != REFCTL_ADAPTIVE) {
        return c->cfg.mu_c;
    }
    const double u = vdot / c->wc, amp2 = v * v + u * u, lim2 = c->cfg.v_limit * c->cfg.v_limit;
    const double over = (amp2 - lim2) / (REFCTL_LIMIT_RAMP * lim2);
    const double quadratic = c->cfg.amp_damping * fabs(c->k3) * amp2 / (c->cfg.v_max * c->cfg.v_max);
    return c->cfg.mu_c + quadratic + c->cfg.mu_limit * fmax(0.0, fmin(1.0, over));
}

/* Eq. (18) as a first-order system, y2dot held. */
static void law(const refctl_t *c, double y2dot, const double s[2], double ds[2])
{
    ds[0] = s[1];
    ds[1] = -damping(c, s[0], s[1]) * s[1] - c->wc * c->wc * s[0] + c->k3 * y2dot * s[1];
}

double refctl_step(refctl_t *c, double y2, double y2dot)
{
    c->k3 = c->k3_next; /* a bucket's gain from the sample after it */
    follow_envelope(c, track(c, y2));
    c->clamped = false;
    if (c->mode == REFCTL_OFF) {
        return 0.0;
    }
    const double target = (c->mode == REFCTL_FIXED) ? c->cfg.wc_fixed : M_PI / (c->period * c->cfg.dt_s);
    const double slew = c->cfg.wc_rate * c->cfg.dt_s;
    c->wc += fmax(-slew, fmin(slew, target - c->wc));
    if (c->cfg.firmware_scheme) {
        const double t = c->cfg.dt_s;
        const double theta = 2.0 * sin(0.5 * c->wc * t) * (1.0 - 0.25 * c->cfg.mu_c * t);
        c->u = c->u - theta * c->v + t * (c->k3 * y2dot - damping(c, c->v, c->u * c->wc)) * c->u;
        c->v += theta * c->u;
        c->vdot = c->u * c->wc;
        if (fabs(c->v) > c->cfg.v_max) {
            c->v = copysign(c->cfg.v_max, c->v);
            c->clamped = true;
        }
        return c->v;
    }
    const double h = c->cfg.dt_s / REFCTL_SUBSTEPS;
    for (int i = 0; i < REFCTL_SUBSTEPS; i++) {
        double s[2] = {c->v, c->vdot}, k[4][2], t[2];
        law(c, y2dot, s, k[0]);
        t[0] = s[0] + 0.5 * h * k[0][0], t[1] = s[1] + 0.5 * h * k[0][1];
        law(c, y2dot, t, k[1]);
        t[0] = s[0] + 0.5 * h * k[1][0], t[1] = s[1] + 0.5 * h * k[1][1];
        law(c, y2dot, t, k[2]);
        t[0] = s[0] + h * k[2][0], t[1] = s[1] + h * k[2][1];
        law(c, y2dot, t, k[3]);
        c->v = s[0] + h / 6.0 * (k[0][0] + 2.0 * k[1][0] + 2.0 * k[2][0] + k[3][0]);
        c->vdot = s[1] + h / 6.0 * (k[0][1] + 2.0 * k[1][1] + 2.0 * k[2][1] + k[3][1]);
        if (fabs(c->v) > c->cfg.v_max) {
            c->v = copysign(c->cfg.v_max, c->v); /* the clamp on V alone, as the firmware's: Vdot follows the law */
            c->clamped = true;
        }
    }
    return c->v;
}
