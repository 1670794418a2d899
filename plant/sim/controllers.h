/*
 * controllers - the three controllers the flight loop (sim.h) can run, each
 * behind sim_controller_t:
 *
 *   none      V = 0 on every step (the open-loop wing);
 *   refctl    the plant's reference law (refctl.h), switched to its mode
 *             on the step after `on` (wingsim run --controller-on);
 *   can       a node on the bus (can_node.h): the sample goes out as
 *             WING_SENSE, V comes back in CTRL_CMD.
 *
 * Each adapter keeps a pointer to caller-owned state, which must outlive
 * the loop.
 */
#ifndef CONTROLLERS_H
#define CONTROLLERS_H

#include "can_node.h"
#include "refctl.h"
#include "sim.h"

sim_controller_t sim_controller_none(void);

typedef struct {
    refctl_t *law;
    refctl_mode_t mode;   /* entered before the command of step on + 1 */
    long on;
} sim_refctl_t;

sim_controller_t sim_controller_refctl(sim_refctl_t *r);

sim_controller_t sim_controller_can(can_node_t *node);

#endif
