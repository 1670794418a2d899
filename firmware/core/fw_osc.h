/*
 * fw_osc - the controller's second-order ODE, Eq. (18) of the paper,
 *
 *     Vddot + mu_c Vdot + wc^2 V = K3 y2dot Vdot,
 *
 * advanced one sample at a time by semi-implicit (symplectic) Euler on the
 * scaled state u = Vdot / wc:
 *
 *     u[n+1] = u[n] - theta V[n] + g[n] u[n]
 *     V[n+1] = V[n] + theta u[n+1]
 *
 * with theta = wc T and g = T (K3 y2dot - mu_c) for the sample period T.
 * Retuning wc is a change of the single coefficient theta; the state stays
 * continuous.  With g = 0 the scheme keeps the amplitude (no numerical
 * damping) and its frequency is 2 asin(theta/2) / T, i.e. theta/T (1 +
 * theta^2/24 + ...): up to 2.6 % fast at the band's top (theta = pi/4).  The
 * damping moves it too: with g = -mu T the step's eigenvalues turn by phi,
 * phi^2 ~ theta^2 (1 + mu T / 2) - (mu T)^2 / 4, about mu T / 4 fast of the
 * continuous w_d = sqrt(wc^2 - mu^2 / 4).  So the caller does not pass
 * wc T but fw_osc_theta_q31(wc T, mu T) = 2 sin(wc T / 2) (1 - mu T / 4),
 * for which the scheme runs at the continuous Eq. (18)'s frequency (to
 * 6e-5 for mu T <= 0.02, wc T <= pi/4; the test measures it).  The K3 term
 * is left out: it is the coupling, not a property of the oscillator.
 *
 * Formats: V in Q31 of the configured V_max (full scale = V_max, so
 * |V| <= V_max is the Q31 range itself and clamping is saturation, which is
 * reported, not a fault); u in Q28 of V_max (range +-8 V_max): while V sits
 * on its clamp the law keeps driving u, and a strong coupling pumps it far
 * past V_max (4.4 V_max measured in the HIL loop at K3 2/rad on the
 * wing's limit cycle; Q30's +-2 saturated there and the firmware left the
 * law, hil/README.md); theta in Q31 (0 < theta < 1: wc T < 1 rad); g in Q31
 * (|g| < 1).  The caller forms theta and g (fw_osc does not know gains or
 * units).
 *
 * Scaling and overflow: u[n+1] = (u - theta V) + g u.  theta V is a Q62
 * product, brought to u's Q28 by a rounded shift of 34; g u is a Q59
 * product brought to Q28 by a rounded shift of 31; each sum is saturated
 * to the Q28 range (|u| < 8).  V[n+1] = V + theta u' is one sum in Q59
 * (V << 28 below 2^59 plus the Q59 product theta u' below 2^62, so the sum
 * and the rounding offset stay below 2^63), rounded once to Q31; saturation
 * there is the V_max clamp and sets `clamped`.
 *
 * No heap, no recursion, constant time: 3 multiplies, a few adds.
 */
#ifndef FW_OSC_H
#define FW_OSC_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_q31.h"

typedef struct {
    fw_q31_t v_q31;   /* V / V_max */
    int32_t u_q28;    /* (dV/dt) / (wc V_max), Q28: range +-8 */
    bool clamped;     /* the last step saturated V */
} fw_osc_t;

/*
 * theta = 2 sin(wt / 2) (1 - mu_t / 4) for wt = wc T in [0, pi/4] and
 * mu_t = mu_c T in [0, 1), Q31: the coefficient at which the scheme
 * oscillates at the continuous frequency.  Series wt - wt^3/24 + wt^5/1920
 * (truncation below 4e-6 relative at pi/4); five multiplies.
 */
fw_q31_t fw_osc_theta_q31(fw_q31_t wt_q31, fw_q31_t mu_t_q31);

/* Its inverse, wc T, to (mu T)^2 (telemetry: the wc in force), Q31; five multiplies. */
fw_q31_t fw_osc_wt_q31(fw_q31_t theta_q31, fw_q31_t mu_t_q31);

/* Start at V = v0_q31 (the seed that lets control start: V = 0 is an equilibrium), u = 0. */
void fw_osc_init(fw_osc_t *self, fw_q31_t v0_q31);

/*
 * One sample: theta_q31 = wc T in (0, 1), g_q31 = T (K3 y2dot - mu_c).
 * Returns the new V in Q31 of V_max.
 */
fw_q31_t fw_osc_step(fw_osc_t *self, fw_q31_t theta_q31, fw_q31_t g_q31);

#endif
