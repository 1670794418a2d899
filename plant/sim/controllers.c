#include "controllers.h"

static double none_command(void *self, long step, double t_s, const sim_sample_t *sample)
{
    (void)self;
    (void)step;
    (void)t_s;
    (void)sample;
    return 0.0;
}

static double no_frequency(const void *self)
{
    (void)self;
    return 0.0;
}

sim_controller_t sim_controller_none(void)
{
    return (sim_controller_t){.self = NULL, .command = none_command, .frequency = no_frequency};
}

static double refctl_command(void *self, long step, double t_s, const sim_sample_t *sample)
{
    (void)t_s;
    sim_refctl_t *r = self;
    if (step == r->on + 1 && r->mode != REFCTL_OFF) {
        refctl_set_mode(r->law, r->mode);
    }
    return refctl_step(r->law, sample->y2, sample->y2dot);
}

static double refctl_frequency(const void *self)
{
    const sim_refctl_t *r = self;
    return (r->law->mode == REFCTL_OFF) ? 0.0 : r->law->wc;
}

sim_controller_t sim_controller_refctl(sim_refctl_t *r)
{
    return (sim_controller_t){.self = r, .command = refctl_command, .frequency = refctl_frequency};
}

static double can_command(void *self, long step, double t_s, const sim_sample_t *sample)
{
    return can_node_exchange(self, step, t_s, sample->y2, sample->y2dot);
}

sim_controller_t sim_controller_can(can_node_t *node)
{
    return (sim_controller_t){.self = node, .command = can_command, .frequency = no_frequency};
}
