/*
 * airless_wing.h - the reference wing on a 2 x 6 lattice in almost no air
 * (rho 1e-9) with a 300 N m/m actuator: the structure alone, for the
 * suites that tell the actuator's and the loop's effects from the physics.
 */
#ifndef AIRLESS_WING_H
#define AIRLESS_WING_H

#include "wing_config.h"

static inline wing_config_t airless_wing(void)
{
    wing_config_t cfg;
    char err[1024];
    if (wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &cfg, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    cfg.rho = 1e-9;
    cfg.chordwise_panels = 2;
    cfg.spanwise_panels = 6;
    cfg.wake_chords = 1.0;
    cfg.K1 = 300.0; /* N m/m */
    cfg.K2 = 0.5;   /* 1/V^2 */
    return cfg;
}

#endif
