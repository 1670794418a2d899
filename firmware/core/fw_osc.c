#include "fw_osc.h"

void fw_osc_init(fw_osc_t *self, fw_q31_t v0_q31)
{
    self->v_q31 = v0_q31;
    self->u_q28 = 0;
    self->clamped = false;
}

#define FW_OSC_INV_24_Q31 INT32_C(89478485)      /* 2^31 / 24, rounded */
#define FW_OSC_INV_1920_Q31 INT32_C(1118481)     /* 2^31 / 1920 */
#define FW_OSC_3_OVER_640_Q31 INT32_C(10066330)  /* 3 2^31 / 640 */

/* x + c3 x^3 + c5 x^5 in Q31 (|x| < 1, so every power and term stays in range) */
static fw_q31_t odd_series(fw_q31_t x, fw_q31_t c3, fw_q31_t c5)
{
    const fw_q31_t x2 = fw_q31_mul(x, x);
    const fw_q31_t x3 = fw_q31_mul(x2, x);
    const fw_q31_t x5 = fw_q31_mul(x3, x2);
    return fw_q31_add(fw_q31_add(x, fw_q31_mul(x3, c3)), fw_q31_mul(x5, c5));
}

fw_q31_t fw_osc_theta_q31(fw_q31_t wt_q31, fw_q31_t mu_t_q31)
{
    const fw_q31_t detune = fw_q31_sub(FW_Q31_MAX, mu_t_q31 / 4); /* 1 - mu T / 4 */
    return fw_q31_mul(odd_series(wt_q31, -FW_OSC_INV_24_Q31, FW_OSC_INV_1920_Q31), detune);
}

fw_q31_t fw_osc_wt_q31(fw_q31_t theta_q31, fw_q31_t mu_t_q31)
{
    /* theta / (1 - x) = theta (1 + x) to x^2 (1 + x itself does not fit Q31) */
    const fw_q31_t undone = fw_q31_add(theta_q31, fw_q31_mul(theta_q31, mu_t_q31 / 4));
    return odd_series(undone, FW_OSC_INV_24_Q31, FW_OSC_3_OVER_640_Q31);
}

/* x / 2^shift rounded to nearest (ties toward +infinity); arithmetic shift, no overflow for |x| < 2^62. */
static int64_t round_shift(int64_t x, unsigned shift)
{
    return (x + (INT64_C(1) << (shift - 1u))) >> shift;
}

fw_q31_t fw_osc_step(fw_osc_t *self, fw_q31_t theta_q31, fw_q31_t g_q31)
{
    /* u' = (u - theta V) + g u in Q28, each sum saturated (see header) */
    const int64_t restoring = (int64_t)self->u_q28 - round_shift(fw_q31_mul_q62(theta_q31, self->v_q31), 34u);
    const int32_t after_restoring = fw_q31_sat(restoring);
    const int64_t damped = (int64_t)after_restoring + round_shift(fw_q31_mul_q62(g_q31, self->u_q28), 31u);
    const int32_t u_next = fw_q31_sat(damped);
    /* V' = V + theta u': V in Q59 is V * 2^28 (a multiply: V may be negative) */
    const int64_t v_q59 = (int64_t)self->v_q31 * (INT64_C(1) << 28) + fw_q31_mul_q62(theta_q31, u_next);
    const int64_t v_wide = round_shift(v_q59, 28u);
    self->clamped = v_wide > (int64_t)FW_Q31_MAX || v_wide < (int64_t)FW_Q31_MIN;
    self->v_q31 = fw_q31_sat(v_wide);
    self->u_q28 = u_next;
    return self->v_q31;
}
