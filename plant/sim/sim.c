/*
 * sim - the wing's flight in time, stage by stage (sim.h).
 */
#include "sim.h"

void sim_init(sim_t *sim, ae_t *ae, const sim_disturbance_t *disturbance, sim_controller_t controller)
{
    sim->ae = ae;
    sim->disturbance = disturbance;
    sim->controller = controller;
    sim_sensor_init(&sim->sensor, ae);
    sim_actuator_init(&sim->actuator, ae_config(ae));
    sim->v = 0.0;
}

sim_status_t sim_run(sim_t *sim, long steps, sim_observer_t observer, long *done)
{
    *done = 0;
    for (long k = 1; k <= steps; k++) {
        if (sim->disturbance != NULL && sim_disturbance_apply(sim->disturbance, sim->ae, k) != 0) {
            return SIM_BAD_KICK;
        }
        const int st = ae_step(sim->ae, sim_actuator_torque(&sim->actuator, sim->v));
        if (st != 0) {
            return (st == -1) ? SIM_SINGULAR : SIM_DIVERGED;
        }
        sim_sample_t sample;
        sim_sensor_read(&sim->sensor, sim->ae, &sample);
        sim->v = sim->controller.command(sim->controller.self, k, ae_time(sim->ae), &sample);
        const double wc = sim->controller.frequency(sim->controller.self);
        const int stop = observer.step(observer.self, k, sim->ae, sim->v, wc);
        *done = k;
        if (stop != 0) {
            return SIM_STOPPED;
        }
    }
    return SIM_OK;
}
