#include "aeroelastic.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define AE_MAX_HW 0.4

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
    /* Hamming's method adds its own negative damping as h w grows (-1e-5 at 0.3, -2.5e-4 at
     * 0.4, unstable beyond ~0.6: VALIDATION.md); the step does not sub-step the structure */
    const double hw = ae->dt * sqrt(ae->beam->omega2[ae->m - 1]);
    if (hw > AE_MAX_HW) {
        snprintf(err, err_size,
                 "aeroelastic: at %.4g m/s the step %.4g s times mode %zu's %.4g rad/s is %.2f, above %.2f, where "
                 "the integrator's own instability would show: keep fewer modes ([structure] modes) or fly faster",
                 speed, ae->dt, ae->m, sqrt(ae->beam->omega2[ae->m - 1]), hw, AE_MAX_HW);
        ae_destroy(ae);
        return -1;
    }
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

/* Half the peak-to-peak of x[from, to). */
static double amplitude(const double *x, size_t from, size_t to)
{
    double lo = x[from], hi = x[from];
    for (size_t k = from; k < to; k++) {
        lo = fmin(lo, x[k]);
        hi = fmax(hi, x[k]);
    }
    return 0.5 * (hi - lo);
}

int ae_growth(const wing_config_t *cfg, double speed, long steps, size_t mode, double *growth_per_s,
              double *frequency_hz)
{
    ae_t *ae;
    char err[1024];
    if (steps < 100 || ae_create(cfg, speed, cfg->alpha_deg, &ae, err, sizeof err) != 0) {
        return -1;
    }
    if (mode >= ae->m) {
        ae_destroy(ae);
        return -1;
    }
    double *y = malloc((size_t)steps * sizeof *y);
    int rc = (y == NULL) ? -1 : 0;
    for (long k = 0; rc == 0 && k < steps; k++) {
        rc = ae_step(ae, 0.0);
        if (rc == 0) {
            y[k] = ae_q(ae)[mode];
        }
    }
    const double dt = ae->dt;
    ae_destroy(ae);
    if (rc != 0) {
        free(y);
        return -1;
    }
    /* two windows after the impulsive start's transient and before a growing motion saturates
     * into a limit cycle (it does within a second or two well above the onset) */
    const size_t n = (size_t)steps, a0 = n / 5, a1 = 2 * n / 5, b0 = n / 2, b1 = 7 * n / 10;
    const double early = amplitude(y, a0, a1), late = amplitude(y, b0, b1);
    const double t_early = 0.5 * (double)(a0 + a1) * dt, t_late = 0.5 * (double)(b0 + b1) * dt;
    *growth_per_s = log(late / early) / (t_late - t_early);
    /* upward crossings of the mean over the late window */
    double mean = 0.0;
    for (size_t k = b0; k < b1; k++) {
        mean += y[k];
    }
    mean /= (double)(b1 - b0);
    double first = -1.0, last = -1.0;
    int crossings = 0;
    for (size_t k = b0 + 1; k < b1; k++) {
        if (y[k - 1] < mean && y[k] >= mean) {
            const double t = ((double)k - 1.0 + (mean - y[k - 1]) / (y[k] - y[k - 1])) * dt;
            first = (first < 0.0) ? t : first;
            last = t;
            crossings++;
        }
    }
    *frequency_hz = (crossings > 1) ? (double)(crossings - 1) / (last - first) : (double)NAN;
    free(y);
    return 0;
}
