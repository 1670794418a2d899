#include "aeroelastic.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Hamming's right side: the modal accelerations with the loads solved on the grid moved to y. */
static int rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    ae_t *ae = user;
    uvlm_t *u = ae->uvlm;
    const size_t m = ae->m, nodes = (u->nc + 1) * (u->ns + 1);
    const double *q = y, *qdot = y + m;
    transfer_displacements(ae->nodes, q, ae->ux, ae->uy, ae->uz);
    for (size_t k = 0; k < nodes; k++) {
        u->sx[k] = ae->x0[k] + ae->ux[k];
        u->sy[k] = ae->y0[k] + ae->uy[k];
        u->sz[k] = ae->z0[k] + ae->uz[k];
    }
    transfer_displacements(ae->cps, qdot, u->mvx, u->mvy, u->mvz);
    const int rc = uvlm_solve(u, ae->vinf, ae->dt);
    if (rc != 0) {
        return rc; /* -1 singular, -2 not finite: fatal for the step */
    }
    transfer_modal_forces(ae->loads, u->fx, u->fy, u->fz, ae->q_force);
    const beam_t *b = ae->beam;
    for (size_t j = 0; j < m; j++) {
        ydot[j] = qdot[j];
        ydot[m + j] = ae->q_force[j] / b->modal_mass[j] - b->omega2[j] * q[j] + b->torque_gain[j] * ae->torque_nm_m;
    }
    return 0;
}

int ae_create(const wing_config_t *cfg, double speed, double alpha_deg, ae_t **out, char *err, size_t err_size)
{
    ae_t *ae = calloc(1, sizeof *ae);
    if (ae == NULL) {
        snprintf(err, err_size, "aeroelastic: out of memory");
        return -1;
    }
    ae->cfg = *cfg;
    airfoil_t af;
    if (wing_config_airfoil(cfg, &af, err, err_size) != 0 || beam_create(cfg, &ae->beam, err, err_size) != 0) {
        ae_destroy(ae);
        return -1;
    }
    const size_t rows = (size_t)ceil(cfg->wake_chords * cfg->chordwise_panels);
    if (uvlm_create(cfg, &af, rows, &ae->uvlm, err, err_size) != 0) {
        ae_destroy(ae);
        return -1;
    }
    uvlm_t *u = ae->uvlm;
    ae->m = ae->beam->n_modes;
    const size_t nodes = (u->nc + 1) * (u->ns + 1), n = u->n;
    ae->block = calloc(6 * nodes + ae->m + 3 * n, sizeof *ae->block);
    ae->hm = hm_create(2 * ae->m, rhs, ae);
    if (ae->block == NULL || ae->hm == NULL) {
        snprintf(err, err_size, "aeroelastic: out of memory");
        ae_destroy(ae);
        return -1;
    }
    double *p = ae->block;
    ae->x0 = p, p += nodes;
    ae->y0 = p, p += nodes;
    ae->z0 = p, p += nodes;
    ae->ux = p, p += nodes;
    ae->uy = p, p += nodes;
    ae->uz = p, p += nodes;
    ae->q_force = p, p += ae->m;
    double *lx = p, *ly = p + n, *lz = p + 2 * n;
    memcpy(ae->x0, u->sx, nodes * sizeof *u->sx);
    memcpy(ae->y0, u->sy, nodes * sizeof *u->sy);
    memcpy(ae->z0, u->sz, nodes * sizeof *u->sz);
    const double a = alpha_deg * M_PI / 180.0;
    ae->vinf[0] = speed * cos(a);
    ae->vinf[1] = 0.0;
    ae->vinf[2] = speed * sin(a);
    ae->dt = u->panel_chord / speed;
    /* one solve at rest lays out the rings and control points (it moves no wake) */
    if (uvlm_solve(u, ae->vinf, ae->dt) != 0) {
        snprintf(err, err_size, "aeroelastic: the lattice at rest cannot be solved");
        ae_destroy(ae);
        return -1;
    }
    /* a ring's force acts on its leading (bound) segment, on the panel's quarter chord:
     * the Kutta-Joukowski point, where a 2D flat plate puts its centre of pressure */
    for (size_t i = 0; i < u->nc; i++) {
        for (size_t j = 0; j < u->ns; j++) {
            const size_t pnl = i * u->ns + j, left = i * (u->ns + 1) + j, right = left + 1;
            lx[pnl] = 0.5 * (u->rx[left] + u->rx[right]);
            ly[pnl] = 0.5 * (u->ry[left] + u->ry[right]);
            lz[pnl] = 0.5 * (u->rz[left] + u->rz[right]);
        }
    }
    if (transfer_create(ae->beam, cfg, u->sx, u->sy, u->sz, nodes, &ae->nodes, err, err_size) != 0 ||
        transfer_create(ae->beam, cfg, u->cx, u->cy, u->cz, n, &ae->cps, err, err_size) != 0 ||
        transfer_create(ae->beam, cfg, lx, ly, lz, n, &ae->loads, err, err_size) != 0) {
        ae_destroy(ae);
        return -1;
    }
    double *y0 = calloc(2 * ae->m, sizeof *y0);
    const int rc = (y0 == NULL) ? -1 : hm_init(ae->hm, 0.0, y0, ae->dt);
    free(y0);
    if (rc != 0) {
        snprintf(err, err_size, "aeroelastic: the first load evaluation failed (%d)", rc);
        ae_destroy(ae);
        return -1;
    }
    *out = ae;
    return 0;
}

void ae_destroy(ae_t *ae)
{
    if (ae == NULL) {
        return;
    }
    hm_destroy(ae->hm);
    transfer_destroy(ae->nodes);
    transfer_destroy(ae->cps);
    transfer_destroy(ae->loads);
    uvlm_destroy(ae->uvlm);
    beam_destroy(ae->beam);
    free(ae->block);
    free(ae);
}

int ae_step(ae_t *ae, double torque_nm_m)
{
    ae->torque_nm_m = torque_nm_m;
    const int rc = hm_step(ae->hm, NULL);
    if (rc != 0) {
        return (rc == -1) ? -1 : -2;
    }
    /* the step's last evaluation was at the new state: the wake convects from there */
    return uvlm_advance(ae->uvlm, ae->vinf, ae->dt);
}

const double *ae_q(const ae_t *ae)
{
    return hm_state(ae->hm);
}

const double *ae_qdot(const ae_t *ae)
{
    return hm_state(ae->hm) + ae->m;
}

double ae_time(const ae_t *ae)
{
    return hm_time(ae->hm);
}
