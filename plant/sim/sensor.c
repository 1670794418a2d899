#include "sensor.h"

void sim_sensor_init(sim_sensor_t *s, const ae_t *ae)
{
    s->mode = (ae_modes(ae) > 1) ? 1 : 0;
}

void sim_sensor_read(sim_sensor_t *s, const ae_t *ae, sim_sample_t *out)
{
    out->y2 = ae_q(ae)[s->mode];
    out->y2dot = ae_qdot(ae)[s->mode];
}
