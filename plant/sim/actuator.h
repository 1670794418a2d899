/*
 * actuator - the controller's voltage V into the torque on the wing, Eq.
 * (10): T = K1 tanh(K2 V^2) [N m/m, nose-up], uniform along the elastic
 * axis (Eq. 14), with [actuator] K1, K2.  Today instantaneous; a lag and
 * a rate limit belong here.
 */
#ifndef ACTUATOR_H
#define ACTUATOR_H

#include "wing_config.h"

typedef struct {
    double k1;      /* N m/m */
    double k2;      /* 1/V^2 */
} sim_actuator_t;

void sim_actuator_init(sim_actuator_t *a, const wing_config_t *cfg);

/* The torque for the command v [V] held over the next step. */
double sim_actuator_torque(sim_actuator_t *a, double v);

#endif
