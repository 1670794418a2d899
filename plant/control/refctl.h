/*
 * refctl - the built-in reference controller: the paper's law, Eq. (18),
 *
 *     Vddot + mu_c Vdot + wc^2 V = K3 y2dot Vdot,
 *
 * in double precision, with the firmware's rules (firmware/README.md) so
 * that it can check the firmware and stand in for it: V clamped to
 * |V| <= v_max, V seeded with v0 when control starts (V = 0 is an
 * equilibrium), wc slewed at no more than wc_rate, and two modes:
 *   FIXED     wc = wc_fixed (the beating of Figs. 5a/5b);
 *   TRACKING  wc = pi / P, P the period of the mode-2 signal's upward zero
 *             crossings about its moving mean (Fig. 6): hysteresis that
 *             decays toward its floor, interpolated crossing instants, the
 *             flutter band, the mean of the last five periods without their
 *             largest and smallest, valid from the third.
 *   ADAPTIVE  as TRACKING, with K3 scheduled on the flutter's envelope A
 *             (the peak of |y2 - its moving mean| over a bucket of half of
 *             env_hold), at the end of each bucket:
 *                 r = max(A_ref / A, (1 - k3_release) r),   r = 1 at entry,
 *                 K3 = sign(k3) min(|k3_max|, |k3| r),
 *             A_ref the largest A since the mode was entered (the envelope
 *             at entry included), used from the next sample on (the
 *             firmware forms it in its poll, between two samples).  The
 *             averaged analysis puts the suppressed amplitude at a* ~ 2
 *             mu_c / (K3 Omega): raising K3 as A falls keeps lowering a*
 *             until K3 reaches k3_max, which sets the level held; starting
 *             at k3 from the full limit cycle keeps V off the clamp where a
 *             large K3 would drive it at once; the release keeps K3 up
 *             through a gust's short rise of A (firmware/README.md).  V's
 *             amplitude A_V = sqrt(V^2 + (Vdot / wc)^2) adds amp_damping
 *             |K3| (A_V / v_max)^2 to the damping: the energy V has taken
 *             from the flutter is dissipated instead of handed back (the
 *             slow flow's spiral made to contract).  And an amplitude
 *             limiter: past v_limit, V's amplitude
 *             sqrt(V^2 + (Vdot / wc)^2) adds mu_limit to the law's damping,
 *             ramped in over an eighth of v_limit^2 (V stays a sinusoid
 *             below the clamp instead of being pinned to it, where its
 *             torque turns static).
 * It shares no code with the firmware (the plant never includes firmware
 * headers): an independent implementation of the same rules.
 *
 * One refctl_step per plant step, the seam the firmware uses over CAN: the
 * sample (y2, y2dot) of step k in, V for step k+1 out, held over the step.
 * Over the step Eq. (18) is advanced by four RK4 sub-steps with y2dot held
 * (the controller only knows the sample); the clamp acts on V after each
 * and leaves Vdot to the law, as the firmware's does.  Or, with
 * firmware_scheme, by the firmware's own map of the step (firmware/README.md:
 * symplectic Euler on (V, u = Vdot/wc) with the coefficient 2 sin(wc T/2)
 * (1 - mu_c T/4) and the coupling g = T (K3 y2dot - mu_c) taken to first
 * order), in double precision: the same orbit as the firmware where the
 * continuous law takes another (hil/README.md: at g ~ 0.2 a step the
 * paper's law ends its transient on a different orbit of its slow flow).
 * No allocation; constant work a step.
 */
#ifndef REFCTL_H
#define REFCTL_H

#include <stdbool.h>
#include <stddef.h>

typedef enum { REFCTL_OFF = 0, REFCTL_FIXED = 1, REFCTL_TRACKING = 2, REFCTL_ADAPTIVE = 3 } refctl_mode_t;

typedef struct {
    double dt_s;              /* the plant step: the sample period */
    double mu_c;              /* 1/s */
    double k3;                /* 1/rad (y2 reads as a twist in rad); sign: that of alpha_2 K1 K2 */
    double wc_fixed;          /* rad/s, FIXED */
    double v_max;             /* V: the clamp (K2 v_max^2 ~ 2 past which tanh only adds static torque) */
    double v0;                /* V: the seed, 0 < v0 <= v_max */
    double wc_rate;           /* rad/s^2: the slew limit on wc */
    double f_min_hz, f_max_hz, f_default_hz; /* the tracker's band and its value before the first estimate */
    double hyst_min;          /* rad: the crossings' re-arm floor, above the signal's noise */
    int hyst_shift;           /* re-arm below -(peak / 2^hyst_shift) */
    bool firmware_scheme;     /* the firmware's discrete map of a step instead of RK4 on Eq. (18) */
    double k3_max;            /* 1/rad, ADAPTIVE: the largest |K3| the schedule reaches (>= |k3|) */
    double env_hold_s;        /* s, ADAPTIVE: the envelope's peak-hold window */
    double k3_release;        /* ADAPTIVE: the most |K3| falls in one bucket, 0 .. 0.99 */
    double v_limit;           /* V, ADAPTIVE: the amplitude past which the limiter damps, 0 < v_limit <= v_max */
    double mu_limit;          /* 1/s, ADAPTIVE: the limiter's added damping (0: none) */
    double amp_damping;       /* rad/s, ADAPTIVE: V's amplitude A_V adds amp_damping |K3| (A_V / v_max)^2 */
} refctl_cfg_t;

typedef struct {
    refctl_cfg_t cfg;
    refctl_mode_t mode;
    double v, vdot;           /* the law's state */
    double u;                 /* firmware_scheme: Vdot / wc, staggered half a step as the firmware's */
    double wc;                /* in use, rad/s (slewed) */
    bool clamped;             /* the last step clamped V */
    /* tracker (samples as the time unit) */
    bool primed, armed, have_crossing, valid;
    double mean1, mean2, prev, threshold, peak, elapsed, cross_level, cross_slope;
    double window[5];
    int count, head;
    double period;            /* samples */
    unsigned long crossings, rejected;
    /* the envelope (every mode) and ADAPTIVE's gain */
    double env_cur, env_prev; /* peaks of |y2 - mean| in this and the last half-hold bucket */
    int env_count, env_len;   /* samples into this bucket, samples a bucket */
    double a_ref;             /* the largest envelope since ADAPTIVE was entered */
    double ratio;             /* ADAPTIVE's K3 / k3 */
    double k3;                /* in use: cfg.k3, or ADAPTIVE's scheduled value */
    double k3_next;           /* from the next sample */
} refctl_t;

/* Check cfg (every value in range, else -1 and a message naming it), start in OFF. */
int refctl_init(refctl_t *c, const refctl_cfg_t *cfg, char *err, size_t err_size);

/* OFF, FIXED, TRACKING or ADAPTIVE; entering an active mode from OFF seeds V with v0. */
void refctl_set_mode(refctl_t *c, refctl_mode_t mode);

/* The sample of this step in, V for the next step out (0 in OFF; the tracker runs in every mode). */
double refctl_step(refctl_t *c, double y2, double y2dot);

/* ADAPTIVE's schedule and damping from now on (a CTRL_ADAPT the firmware took: |K3_max|, the hold,
 * the release, V_limit in V, mu_limit, amp_damping); a value out of its range leaves everything as it
 * was.  The bucket filling keeps its samples. */
void refctl_set_schedule(refctl_t *c, double k3_max, double env_hold_s, double k3_release, double v_limit,
                         double mu_limit, double amp_damping);

/* Put the law's state (V, Vdot) where another controller's is: a one-step check of that controller. */
void refctl_set_state(refctl_t *c, double v, double vdot);

/* The flutter's envelope now: the peak of |y2 - mean| over the last env_hold seconds. */
double refctl_envelope(const refctl_t *c);

/* The tracked flutter frequency [Hz] (the default until valid). */
double refctl_flutter_hz(const refctl_t *c);

#endif
