/*
 * fw_config - the controller configuration for the reference wing
 * (plant/configs/hale.ini: flutter from 36.5 m/s, at 4.8-4.95 Hz),
 * shared by the ports.  A port may change the sample period and narrow the
 * K3 sign.  For that wing alpha_2 (the torsion mode's torque gain) is
 * positive, so K3 takes the sign of K1 K2 (FW_CONFIG_K3_POSITIVE for
 * K1, K2 > 0).
 */
#ifndef FW_CONFIG_H
#define FW_CONFIG_H

#include <stdint.h>

#include "fw_app.h"

/* The paper's mesh: wake panel = chordwise panel, (1.2 m / 5) / 65 m/s. */
#define FW_CONFIG_DT_US 3692u

typedef enum {
    FW_CONFIG_K3_ANY = 0,        /* bounds [-327.67, 327.67] 1/rad: for test stands */
    FW_CONFIG_K3_POSITIVE = 1,   /* a wing with alpha_2 K1 K2 > 0 */
    FW_CONFIG_K3_NEGATIVE = 2,
} fw_config_k3_sign_t;

/* The reference wing's sign (alpha_2 K1 K2 > 0): every port's default.  K3_ANY only on request:
 * a K3 of the wrong sign pumps the flutter (firmware/README.md). */
#define FW_CONFIG_K3_REFERENCE FW_CONFIG_K3_POSITIVE

/*
 * The reference configuration at sample period dt_us (100..65535) with the
 * given K3 sign, written into *cfg (no struct-sized temporary on the stack:
 * a board's stack budget is 512 B).
 */
void fw_config_reference(uint16_t dt_us, fw_config_k3_sign_t k3_sign, fw_app_cfg_t *cfg);

#endif
