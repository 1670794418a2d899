/*
 * sensor - what the controller sees of the wing: the fluttering mode's
 * coordinate and rate (the paper's feedback, Eq. 18: y2 and its rate; mode
 * 2, the first torsion, or mode 1 of a one-mode wing).  Today the true
 * state, exactly; noise, delay and quantisation belong here.
 */
#ifndef SENSOR_H
#define SENSOR_H

#include <stddef.h>

#include "aeroelastic.h"

typedef struct {
    double y2;      /* the measured modal coordinate (rad of tip twist for mode 2) */
    double y2dot;   /* its rate, per second */
} sim_sample_t;

typedef struct {
    size_t mode;    /* the modal coordinate measured, 0-based */
} sim_sensor_t;

void sim_sensor_init(sim_sensor_t *s, const ae_t *ae);

/* The sample of ae's state after its last step. */
void sim_sensor_read(sim_sensor_t *s, const ae_t *ae, sim_sample_t *out);

#endif
