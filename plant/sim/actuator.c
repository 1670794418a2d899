#include "actuator.h"

#include <math.h>

void sim_actuator_init(sim_actuator_t *a, const wing_config_t *cfg)
{
    a->k1 = cfg->K1;
    a->k2 = cfg->K2;
}

double sim_actuator_torque(sim_actuator_t *a, double v)
{
    return a->k1 * tanh(a->k2 * v * v);
}
