/*
 * transfer - structure to aerodynamic grid and back, Eqs. (19)-(20).
 *
 * Each aerodynamic point hangs on a rigid link, perpendicular to the span,
 * from the elastic axis at its own span station y: the point (x_ea, y,
 * z_ea) on the section's chord line at the configured elastic-axis
 * fraction, with the section's sweep and twist (wing_config_section).
 * With x, z the point's offsets from there, Eq. (19) with the structural
 * DOFs {theta1 = w', theta2 = alpha, u3 = w} interpolated along the beam
 * (Hermite cubics for w, linear for alpha: beam_shape_at) gives
 *
 *     u_x = z alpha,    u_y = -z w',    u_z = w - x alpha,
 *
 * and, per modal coordinate, the matrix T (3 n_points x n_modes) with
 * u_A = T q.  Loads go back by its transpose, Q = T^T F (Eq. 20), so the
 * power of the aerodynamic loads on the grid equals the power of the modal
 * forces on the modal velocities: F . (T qdot) = (T^T F) . qdot, exactly.
 *
 * Small displacements (the structure is linear): T is formed once, for the
 * grid at rest.  Points at negative y (a mirror image) take |y|'s section.
 */
#ifndef TRANSFER_H
#define TRANSFER_H

#include <stddef.h>

#include "beam.h"
#include "wing_config.h"

typedef struct {
    size_t n_points, n_modes;
    double *t;   /* row-major: t[(3 p + d) * n_modes + j] = displacement d (x, y, z) of point p per unit q_j */
} transfer_t;

/*
 * T for the points (x, y, z) [m] at rest.  Returns 0; -1 with a message in
 * err when memory runs out or an argument is bad.
 */
int transfer_create(const beam_t *beam, const wing_config_t *cfg, const double *x, const double *y,
                    const double *z, size_t n_points, transfer_t **out, char *err, size_t err_size);
void transfer_destroy(transfer_t *tr);

/* u = T q: the points' displacements [m] for modal coordinates q (n_modes). */
void transfer_displacements(const transfer_t *tr, const double *q, double *ux, double *uy, double *uz);

/* Q = T^T F: the modal forces for forces (fx, fy, fz) [N] at the points. */
void transfer_modal_forces(const transfer_t *tr, const double *fx, const double *fy, const double *fz, double *Q);

#endif
