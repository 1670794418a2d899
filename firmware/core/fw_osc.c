#include "fw_osc.h"

void fw_osc_init(fw_osc_t *self, fw_q31_t v0_q31)
{
    self->v_q31 = v0_q31;
    self->u_q30 = 0;
    self->clamped = false;
}

/* x / 2^shift rounded to nearest (ties toward +infinity); arithmetic shift, no overflow for |x| < 2^62. */
static int64_t round_shift(int64_t x, unsigned shift)
{
    return (x + (INT64_C(1) << (shift - 1u))) >> shift;
}

fw_q31_t fw_osc_step(fw_osc_t *self, fw_q31_t theta_q31, fw_q31_t g_q31)
{
    /* u' = (u - theta V) + g u in Q30, each sum saturated (see header) */
    const int64_t restoring = (int64_t)self->u_q30 - round_shift(fw_q31_mul_q62(theta_q31, self->v_q31), 32u);
    const int32_t after_restoring = fw_q31_sat(restoring);
    const int64_t damped = (int64_t)after_restoring + round_shift(fw_q31_mul_q62(g_q31, self->u_q30), 31u);
    const int32_t u_next = fw_q31_sat(damped);
    /* V' = V + theta u': V in Q61 is V * 2^30 (a multiply: V may be negative) */
    const int64_t v_q61 = (int64_t)self->v_q31 * (INT64_C(1) << 30) + fw_q31_mul_q62(theta_q31, u_next);
    const int64_t v_wide = round_shift(v_q61, 30u);
    self->clamped = v_wide > (int64_t)FW_Q31_MAX || v_wide < (int64_t)FW_Q31_MIN;
    self->v_q31 = fw_q31_sat(v_wide);
    self->u_q30 = u_next;
    return self->v_q31;
}
