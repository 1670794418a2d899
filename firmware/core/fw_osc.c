#include "fw_osc.h"

void fw_osc_init(fw_osc_t *self, fw_q31_t v0_q31)
{
    self->v_q31 = v0_q31;
    self->u_q31 = 0;
    self->clamped = false;
}

fw_q31_t fw_osc_step(fw_osc_t *self, fw_q31_t theta_q31, fw_q31_t g_q31)
{
    /* u' = (u - theta V) + g u: two roundings, each saturating (see header) */
    const fw_q31_t restoring =
        fw_q31_from_q62(fw_q31_to_q62(self->u_q31) - fw_q31_mul_q62(theta_q31, self->v_q31));
    const fw_q31_t u_next = fw_q31_add(restoring, fw_q31_mul(g_q31, self->u_q31));
    /* V' = V + theta u' */
    const int64_t v_q62 = fw_q31_to_q62(self->v_q31) + fw_q31_mul_q62(theta_q31, u_next);
    const int64_t v_wide = (v_q62 + FW_Q31_HALF_LSB) >> 31;
    self->clamped = v_wide > (int64_t)FW_Q31_MAX || v_wide < (int64_t)FW_Q31_MIN;
    self->v_q31 = fw_q31_sat(v_wide);
    self->u_q31 = u_next;
    return self->v_q31;
}
