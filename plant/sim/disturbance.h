/*
 * disturbance - what the air or the test engineer does to the wing that no
 * controller asked for: today modal kicks (wingsim run --disturb
 * STEP:MODE:AMP, a scenario's "disturb" lines), each adding AMP to one
 * modal coordinate before its step; gusts and turbulence belong here.
 */
#ifndef DISTURBANCE_H
#define DISTURBANCE_H

#include <stddef.h>

#include "aeroelastic.h"

#define SIM_MAX_KICKS 16

typedef struct {
    long step;      /* applied before this step, >= 1 */
    size_t mode;    /* 0-based */
    double amp;     /* m of tip deflection or rad of tip twist: the modes' scaling */
} sim_kick_t;

typedef struct {
    sim_kick_t kicks[SIM_MAX_KICKS];
    size_t n;
} sim_disturbance_t;

/* One more kick from "STEP:MODE:AMP" (MODE 1-based, at most modes); 0, or -1 with the reason in err. */
int sim_disturbance_add(sim_disturbance_t *d, const char *text, size_t modes, char *err, size_t err_size);

/* The kicks due at step; 0, or -1 when one could not be applied. */
int sim_disturbance_apply(const sim_disturbance_t *d, ae_t *ae, long step);

#endif
