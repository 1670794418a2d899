/*
 * aeroelastic - the wing as one dynamic system (the paper's Sections II-IV):
 * the beam's modes, Eq. (9),
 *
 *     qddot_j + omega_j^2 q_j = (Phi_j^T (F_A + F_C)) / m_j,
 *
 * with F_A the vortex-lattice loads on the deformed grid brought back by
 * Eq. (20) and F_C the actuator's uniform torque (Eqs. 10, 14: its modal
 * acceleration is torque_gain_j times the torque).  The modal state is
 * advanced by Hamming's predictor-corrector; every evaluation of the right
 * side moves the grid to the state it is asked about (Eq. 19: positions
 * from q, control-point velocities from qdot) and solves the loads there
 * with the wake frozen (uvlm_solve); after the step the wake convects and
 * sheds (uvlm_advance).  The run starts from the undeformed wing and an
 * impulsive start: the wing finds its deflected equilibrium, or flutters
 * about it.
 *
 * The time step is the UVLM's: wake panel length = chordwise panel length,
 * dt = panel chord / speed.  The structure is not sub-stepped, so dt times
 * the highest kept modal frequency must stay at or below 0.4 (where
 * Hamming's own damping is -2.5e-4, against aerodynamic damping of order
 * 1e-2); ae_create refuses a speed that breaks that, and says why.
 */
#ifndef AEROELASTIC_H
#define AEROELASTIC_H

#include <stddef.h>

#include "airfoil.h"
#include "beam.h"
#include "hamming.h"
#include "transfer.h"
#include "uvlm.h"
#include "wing_config.h"

typedef struct {
    wing_config_t cfg;
    beam_t *beam;
    uvlm_t *uvlm;
    hm_t *hm;
    transfer_t *nodes;        /* surface nodes (geometry) */
    transfer_t *cps;          /* control points: their velocities enter the no-penetration condition */
    transfer_t *loads;        /* rings' bound-segment midpoints: where the panel forces act */
    size_t m;                 /* modes */
    double vinf[3], dt;
    double torque_nm_m;       /* the actuator's torque per unit span during the step */
    double *x0, *y0, *z0;     /* surface nodes at rest */
    double *ux, *uy, *uz;     /* scratch: node displacements */
    double *q_force;          /* scratch: modal aerodynamic forces */
    double *block;
} ae_t;

/*
 * The system for cfg at the given speed [m/s] and root angle of attack
 * [deg], at rest.  0, or -1 with a message in err.
 */
int ae_create(const wing_config_t *cfg, double speed, double alpha_deg, ae_t **out, char *err, size_t err_size);
void ae_destroy(ae_t *ae);

/*
 * One step of dt with the actuator's torque held at torque_nm_m [N m/m,
 * nose-up].  0; -1 when the influence matrix is singular; -2 when the
 * state is no longer finite (diverged); the state is then that of the
 * last good step.
 */
int ae_step(ae_t *ae, double torque_nm_m);

/* Modal coordinates q (m values) and their rates, after the last step. */
const double *ae_q(const ae_t *ae);
const double *ae_qdot(const ae_t *ae);
double ae_time(const ae_t *ae);

/*
 * The flexible wing of `cfg` from rest at `speed` for `steps` steps
 * (aeroelastic.h): the growth rate [1/s] of mode `mode`'s oscillation about
 * its mean, from its amplitude over the run's second to fourth tenths
 * against the sixth and seventh (after the start's transient, before a
 * limit cycle caps the growth), and its frequency [Hz] there.  0, or -1 on
 * failure.
 */
int ae_growth(const wing_config_t *cfg, double speed, long steps, size_t mode, double *growth_per_s,
              double *frequency_hz);

#endif
