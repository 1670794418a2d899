#include "aeroelastic.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct ae_s {
    wing_config_t cfg;
    beam_t *beam;
    uvlm_t *uvlm;
    hm_t *hm;
    transfer_t *nodes;        /* surface nodes (geometry) */
    transfer_t *cps;          /* control points: their velocities enter the no-penetration condition */
    transfer_t *loads;        /* rings' bound-segment midpoints: where the panel forces act */
    size_t m;                 /* modes */
    hm_t *hm_saved;           /* the structure at the step's start, for each pass */
    size_t substeps;          /* structural steps per aerodynamic step */
    double hw;                /* their h times the highest kept modal frequency */
    double *f_node[AE_NODES]; /* modal loads at t_k + dt (the end node, iterated), t_k, t_k - dt, t_k - 2 dt */
    size_t nodes_known;       /* solved nodes at t_k and before, 1..3 */
    double t_node;            /* t_k */
    double *f_solved;         /* scratch: the latest load solution */
    double *y_iter;           /* the modal state after the previous pass */
    double *f_block;
    ae_stats_t stats;
    double vinf[3], dt;
    double torque_nm_m;       /* the actuator's torque per unit span during the step */
    double *x0, *y0, *z0;     /* surface nodes at rest */
    double *ux, *uy, *uz;     /* scratch: node displacements */
    double *q_force;          /* scratch: modal aerodynamic forces */
    double *block;
};

/*
 * Put the grid where the modal state (q, qdot) says, solve the loads with the wake frozen, and
 * bring them back to modal forces (Eqs. 19, 20).  pass counts the step's coupling passes from 0:
 * after the first the wake behind its first row is kept, after the second the influence matrix as
 * well (uvlm_solve_again; by then the surface moves by the iteration's last correction only).
 */
static int solve_loads(ae_t *ae, const double *q, const double *qdot, double *force, int pass)
{
    uvlm_t *u = ae->uvlm;
    const size_t nodes = (u->nc + 1) * (u->ns + 1);
    transfer_displacements(ae->nodes, q, ae->ux, ae->uy, ae->uz);
    for (size_t k = 0; k < nodes; k++) {
        u->sx[k] = ae->x0[k] + ae->ux[k];
        u->sy[k] = ae->y0[k] + ae->uy[k];
        u->sz[k] = ae->z0[k] + ae->uz[k];
    }
    transfer_displacements(ae->cps, qdot, u->mvx, u->mvy, u->mvz);
    const int rc = (pass == 0) ? uvlm_solve(u, ae->vinf, ae->dt)
                               : uvlm_solve_again(u, ae->vinf, ae->dt, (pass == 1) ? UVLM_KEEP_WAKE : UVLM_KEEP_MATRIX);
    if (rc != 0) {
        return rc; /* -1 singular, -2 not finite */
    }
    transfer_modal_forces(ae->loads, u->fx, u->fy, u->fz, force);
    return 0;
}

int ae_solve_loads(ae_t *ae, const double *q, const double *qdot, double *force)
{
    return solve_loads(ae, q, qdot, force, 0);
}

void ae_load_weights(double tau, double w[AE_NODES])
{
    w[0] = (tau + 2.0) * (tau + 1.0) * tau / 6.0;
    w[1] = -(tau + 2.0) * (tau + 1.0) * (tau - 1.0) / 2.0;
    w[2] = (tau + 2.0) * tau * (tau - 1.0) / 2.0;
    w[3] = -(tau + 1.0) * tau * (tau - 1.0) / 6.0;
}

/*
 * The modal forces at time t inside the step: the Lagrange polynomial
 * through the last (up to three) solved nodes and the step's end node.
 * tau = (t - t_k) / dt; the nodes sit at tau = 1 (the end), 0, -1, -2.
 */
static void force_at(const ae_t *ae, double t, double *force)
{
    const double tau = (t - ae->t_node) / ae->dt;
    double w[AE_NODES] = {0};
    if (ae->nodes_known >= 3) { /* cubic through tau = 1, 0, -1, -2 */
        ae_load_weights(tau, w);
    } else if (ae->nodes_known == 2) { /* quadratic through 1, 0, -1 */
        w[0] = tau * (tau + 1.0) / 2.0;
        w[1] = 1.0 - tau * tau;
        w[2] = tau * (tau - 1.0) / 2.0;
    } else { /* linear through 1, 0 */
        w[0] = tau;
        w[1] = 1.0 - tau;
    }
    for (size_t j = 0; j < ae->m; j++) {
        double f = 0.0;
        for (size_t k = 0; k < AE_NODES; k++) {
            f += w[k] * ae->f_node[k][j];
        }
        force[j] = f;
    }
}

/* The structure's right side: Eq. (9) with the loads a known function of time over the step. */
static int structure_rhs(double t, const double *y, double *ydot, void *user)
{
    ae_t *ae = user;
    const size_t m = ae->m;
    const double *q = y, *qdot = y + m;
    force_at(ae, t, ae->q_force);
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
    /* rows of step_fraction panel chords each (the free stream's travel in a step) make wake_chords */
    const size_t rows = (size_t)ceil(cfg->wake_chords * cfg->chordwise_panels / cfg->step_fraction - 1e-9);
    if (uvlm_create(cfg, &af, rows, &ae->uvlm, err, err_size) != 0) {
        ae_destroy(ae);
        return -1;
    }
    uvlm_t *u = ae->uvlm;
    u->induced_drag = false; /* the coupled wing uses the loads, not the drag: half the solve's Biot-Savart work */
    ae->m = ae->beam->n_modes;
    const size_t nodes = (u->nc + 1) * (u->ns + 1), n = u->n;
    ae->block = calloc(6 * nodes + ae->m + 3 * n, sizeof *ae->block);
    ae->hm = hm_create(2 * ae->m, structure_rhs, ae);
    ae->hm_saved = hm_create(2 * ae->m, structure_rhs, ae);
    ae->f_block = calloc((AE_NODES + 1) * ae->m + 4 * ae->m, sizeof *ae->f_block);
    if (ae->block == NULL || ae->hm == NULL || ae->hm_saved == NULL || ae->f_block == NULL) {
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
    for (size_t k = 0; k < AE_NODES; k++) {
        ae->f_node[k] = ae->f_block + k * ae->m;
    }
    ae->y_iter = ae->f_block + AE_NODES * ae->m;   /* 2m */
    ae->f_solved = ae->y_iter + 2 * ae->m;         /* m */
    double *lx = p, *ly = p + n, *lz = p + 2 * n;
    memcpy(ae->x0, u->sx, nodes * sizeof *u->sx);
    memcpy(ae->y0, u->sy, nodes * sizeof *u->sy);
    memcpy(ae->z0, u->sz, nodes * sizeof *u->sz);
    const double a = alpha_deg * M_PI / 180.0;
    ae->vinf[0] = speed * cos(a);
    ae->vinf[1] = 0.0;
    ae->vinf[2] = speed * sin(a);
    ae->dt = wing_config_step(cfg, speed);
    /* Hamming's method adds its own damping as h w grows (+1.6e-7 at 0.1, -1e-5 at 0.3, -2.5e-4
     * at 0.4: docs/VALIDATION.md): the structure takes as many sub-steps of the aerodynamic step as keep
     * h w <= max_hw for the highest kept mode, whatever the speed */
    const double w_top = sqrt(ae->beam->omega2[ae->m - 1]);
    ae->substeps = (size_t)ceil(ae->dt * w_top / cfg->max_hw - 1e-9);
    ae->substeps = (ae->substeps < 1) ? 1 : ae->substeps;
    ae->hw = ae->dt * w_top / (double)ae->substeps;
    if (hm_set_corrections(ae->hm, 1, 0.0) != HM_OK) {
        snprintf(err, err_size, "aeroelastic: the integrator refused its settings");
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
    /* the loads on the wing at rest: the first node of the load history */
    double *y0 = calloc(2 * ae->m, sizeof *y0);
    int rc = (y0 == NULL) ? -1 : ae_solve_loads(ae, y0, y0 + ae->m, ae->f_node[1]);
    if (rc == 0) {
        memcpy(ae->f_node[0], ae->f_node[1], ae->m * sizeof(double));
        ae->nodes_known = 1;
        ae->t_node = 0.0;
        rc = hm_init(ae->hm, 0.0, y0, ae->dt / (double)ae->substeps);
    }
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
    hm_destroy(ae->hm_saved);
    free(ae->f_block);
    transfer_destroy(ae->nodes);
    transfer_destroy(ae->cps);
    transfer_destroy(ae->loads);
    uvlm_destroy(ae->uvlm);
    beam_destroy(ae->beam);
    free(ae->block);
    free(ae);
}

/* The end node's first guess: the polynomial through the known nodes, one step on. */
static void extrapolate_end_node(ae_t *ae)
{
    for (size_t j = 0; j < ae->m; j++) {
        const double f0 = ae->f_node[1][j], f1 = ae->f_node[2][j], f2 = ae->f_node[3][j];
        ae->f_node[0][j] = (ae->nodes_known >= 3)   ? 3.0 * f0 - 3.0 * f1 + f2
                           : (ae->nodes_known == 2) ? 2.0 * f0 - f1
                                                    : f0;
    }
}

/* The structure over one aerodynamic step from the saved start, with the current end node. */
static int advance_structure(ae_t *ae)
{
    if (hm_copy(ae->hm, ae->hm_saved) != HM_OK) {
        return -2;
    }
    for (size_t s = 0; s < ae->substeps; s++) {
        if (hm_step(ae->hm, NULL) != HM_OK) {
            return -2;
        }
    }
    return 0;
}

int ae_step(ae_t *ae, double torque_nm_m)
{
    const size_t m = ae->m, n = 2 * m;
    ae->torque_nm_m = torque_nm_m;
    extrapolate_end_node(ae);
    if (hm_copy(ae->hm_saved, ae->hm) != HM_OK) {
        return -2;
    }
    /* the paper's Section IV: move the structure with the loads, solve the loads on where it got
     * to, and again, until the modal state stops moving; the wake stays frozen meanwhile */
    int pass = 0;
    double change = (double)INFINITY;
    while (pass < ae->cfg.coupling_max_passes) {
        int rc = advance_structure(ae);
        const double *y = hm_state(ae->hm);
        if (rc == 0) {
            rc = solve_loads(ae, y, y + m, ae->f_solved, pass);
        }
        if (rc != 0) {
            hm_copy(ae->hm, ae->hm_saved); /* the state of the last good step */
            return (rc == -1) ? -1 : -2;
        }
        pass++;
        double size = 0.0;
        change = 0.0;
        for (size_t i = 0; i < n; i++) {
            change = fmax(change, fabs(y[i] - ae->y_iter[i]));
            size = fmax(size, fabs(y[i]));
        }
        change = (pass > 1) ? change / (1.0 + size) : (double)INFINITY;
        memcpy(ae->y_iter, y, n * sizeof(double));
        memcpy(ae->f_node[0], ae->f_solved, m * sizeof(double));
        if (change <= ae->cfg.coupling_tol) {
            break;
        }
    }
    ae->stats.steps++;
    ae->stats.passes += (unsigned long)pass;
    ae->stats.worst_passes = (pass > ae->stats.worst_passes) ? pass : ae->stats.worst_passes;
    if (!(change <= ae->cfg.coupling_tol)) {
        ae->stats.unconverged++;
    }
    /* the end node becomes the newest known one */
    double *oldest = ae->f_node[AE_NODES - 1];
    for (size_t k = AE_NODES - 1; k > 0; k--) {
        ae->f_node[k] = ae->f_node[k - 1];
    }
    ae->f_node[0] = oldest;
    memcpy(ae->f_node[0], ae->f_node[1], m * sizeof(double));
    ae->nodes_known = (ae->nodes_known < AE_NODES - 1) ? ae->nodes_known + 1 : AE_NODES - 1;
    ae->t_node += ae->dt;
    /* the last solution was at the final state: the wake convects from there */
    return uvlm_advance(ae->uvlm, ae->vinf, ae->dt);
}

int ae_disturb(ae_t *ae, size_t mode, double dq)
{
    if (mode >= ae->m || !isfinite(dq)) {
        return -1;
    }
    double *y = ae->y_iter; /* free between steps */
    memcpy(y, hm_state(ae->hm), 2 * ae->m * sizeof(double));
    y[mode] += dq;
    /* a jump in the state breaks the multistep history: restart it (Runge-Kutta) from here */
    return (hm_init(ae->hm, hm_time(ae->hm), y, ae->dt / (double)ae->substeps) == HM_OK) ? 0 : -1;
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

void ae_tip(const ae_t *ae, double *deflection_m, double *twist_rad)
{
    beam_deformation_at(ae->beam, ae_q(ae), ae->beam->span_m, deflection_m, twist_rad);
}

int ae_mean_over(const wing_config_t *cfg, double speed, double alpha_deg, long steps, ae_mean_t *out,
                 double *q_mean, char *err, size_t err_size)
{
    ae_t *ae;
    if (steps < 2 || ae_create(cfg, speed, alpha_deg, &ae, err, err_size) != 0) {
        if (steps < 2) {
            snprintf(err, err_size, "aeroelastic: at least 2 steps to average over");
        }
        return -1;
    }
    ae_mean_t sum = {0};
    long counted = 0;
    if (q_mean != NULL) {
        memset(q_mean, 0, ae->m * sizeof *q_mean);
    }
    for (long k = 0; k < steps; k++) {
        if (ae_step(ae, 0.0) != 0) {
            snprintf(err, err_size, "%.4g m/s, %.3g deg: step %ld: the state is no longer finite", speed, alpha_deg,
                     k + 1);
            ae_destroy(ae);
            return -1;
        }
        if (k >= steps / 2) {
            double w, a;
            ae_tip(ae, &w, &a);
            sum.lift_n += ae->uvlm->lift_n;
            sum.cl += ae->uvlm->cl;
            sum.tip_deflection_m += w;
            sum.tip_twist_rad += a;
            for (size_t j = 0; q_mean != NULL && j < ae->m; j++) {
                q_mean[j] += ae_q(ae)[j];
            }
            counted++;
        }
    }
    const double n = (double)counted;
    for (size_t j = 0; q_mean != NULL && j < ae->m; j++) {
        q_mean[j] /= n;
    }
    ae_destroy(ae);
    out->lift_n = sum.lift_n / n;
    out->cl = sum.cl / n;
    out->tip_deflection_m = sum.tip_deflection_m / n;
    out->tip_twist_rad = sum.tip_twist_rad / n;
    return 0;
}

size_t ae_modes(const ae_t *ae)
{
    return ae->m;
}

double ae_dt(const ae_t *ae)
{
    return ae->dt;
}

double ae_torque(const ae_t *ae)
{
    return ae->torque_nm_m;
}

double ae_lift_coefficient(const ae_t *ae)
{
    return ae->uvlm->cl;
}

const ae_stats_t *ae_stats(const ae_t *ae)
{
    return &ae->stats;
}

size_t ae_substeps(const ae_t *ae)
{
    return ae->substeps;
}

double ae_hw(const ae_t *ae)
{
    return ae->hw;
}

const wing_config_t *ae_config(const ae_t *ae)
{
    return &ae->cfg;
}

const beam_t *ae_beam(const ae_t *ae)
{
    return ae->beam;
}

const uvlm_t *ae_uvlm(const ae_t *ae)
{
    return ae->uvlm;
}

void ae_set_gust(ae_t *ae, uvlm_gust_t gust)
{
    uvlm_set_gust(ae->uvlm, gust);
}

double ae_speed(const ae_t *ae)
{
    return sqrt(ae->vinf[0] * ae->vinf[0] + ae->vinf[1] * ae->vinf[1] + ae->vinf[2] * ae->vinf[2]);
}

double ae_root_moment(const ae_t *ae)
{
    return ae->uvlm->root_moment_nm;
}

int ae_resolve_loads(ae_t *ae, const double *dgamma, double *force)
{
    const int rc = uvlm_resolve(ae->uvlm, ae->vinf, ae->dt, dgamma);
    if (rc == 0) {
        transfer_modal_forces(ae->loads, ae->uvlm->fx, ae->uvlm->fy, ae->uvlm->fz, force);
    }
    return rc;
}

int ae_advance_wake(ae_t *ae)
{
    return uvlm_advance(ae->uvlm, ae->vinf, ae->dt);
}

uvlm_t *ae_lattice(ae_t *ae)
{
    return ae->uvlm;
}
