/*
 * linear - the coupled wing linearised about its steady state (linear.h).
 */
#include "linear.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aeroelastic.h"
#include "linalg.h"

#define LIN_SETTLE_TOL 1e-10    /* relative change a step of q and Gamma below which the wing is steady */
#define LIN_H_STATE 1e-6        /* central-difference step: of q in its units (tip m, rad), of qdot per omega_j */
#define LIN_H_GAMMA 1e-7        /* one-sided step of a circulation, of U times the panel chord */
#define LIN_MAX_ITERATIONS 60
#define LIN_TOLERANCE 1e-11     /* |lambda(z) - z| / |z| at a root */
#define LIN_GAUSS 8             /* Gauss-Legendre points for the structure's load integrals over a step */

struct lin_s {
    wing_config_t cfg;
    ae_t *ae;
    size_t m, n, nc, ns;        /* modes, panels, chordwise and spanwise panels */
    size_t rows, nw;            /* wake rows R and their rings R ns at the steady state */
    double speed, dt;
    double *omega, *mass;       /* m: the modes' frequencies [rad/s] and modal masses [kg] */
    double *q0;                 /* m: the steady state */
    double *phi;                /* 2m x 2m */
    double *psi[AE_NODES];      /* 2m x m each, for the load nodes at tau = 1, 0, -1, -2 */
    double *gy, *jy;            /* n x 2m, m x 2m */
    double *gw, *jw;            /* n x nw, m x nw */
    double *jp, *jpp;           /* m x n */
    double *f0, *g0, *f1, *g1;  /* scratch: a load solution's m forces and n circulations, twice */
    double *y;                  /* scratch: 2m */
    double *dgamma;             /* scratch: a change of the wake's circulations, nw */
    double *real_block;
    double complex *h, *k;      /* n x ns, m x ns */
    double complex *a, *gam;    /* n x n, n x 2m */
    double complex *qz, *mz;    /* m x 2m, 2m x 2m */
    double complex *w, *vr, *mode;  /* 2m, 2m x 2m, m */
    double complex *complex_block;
    int *pivots;                /* n */
};

void lin_destroy(lin_t *l)
{
    if (l != NULL) {
        ae_destroy(l->ae);
        free(l->real_block);
        free(l->complex_block);
        free(l->pivots);
        free(l);
    }
}

/* The arrays for the wing as l->ae has it (its modes, lattice and wake rows: the config's, at any speed),
 * and the modes' frequencies and masses (the beam's, at any speed). */
static int allocate(lin_t *l)
{
    const uvlm_t *u = ae_lattice(l->ae);
    const size_t m = ae_modes(l->ae), n = u->n, ns = u->ns, nw = u->wake_rows_max * ns;
    l->m = m, l->n = n, l->nc = u->nc, l->ns = ns, l->rows = u->wake_rows_max, l->nw = nw;
    const size_t reals = 3 * m + 4 * m * m + m * m * 2 * AE_NODES + 2 * n * 2 * m + (n + m) * nw + 2 * m * n +
                         2 * (m + n) + 2 * m + nw;
    const size_t complexes = (n + m) * ns + n * n + n * 2 * m + m * 2 * m + 4 * m * m + 2 * m + 4 * m * m + m;
    l->real_block = calloc(reals, sizeof *l->real_block);
    l->complex_block = calloc(complexes, sizeof *l->complex_block);
    l->pivots = calloc(n, sizeof *l->pivots);
    if (l->real_block == NULL || l->complex_block == NULL || l->pivots == NULL) {
        return -1;
    }
    double *p = l->real_block;
    l->omega = p, p += m;
    l->mass = p, p += m;
    l->q0 = p, p += m;
    l->phi = p, p += 4 * m * m;
    for (size_t k = 0; k < AE_NODES; k++) {
        l->psi[k] = p, p += 2 * m * m;
    }
    l->gy = p, p += n * 2 * m;
    l->jy = p, p += m * 2 * m;
    l->gw = p, p += n * nw;
    l->jw = p, p += m * nw;
    l->jp = p, p += m * n;
    l->jpp = p, p += m * n;
    l->f0 = p, p += m;
    l->g0 = p, p += n;
    l->f1 = p, p += m;
    l->g1 = p, p += n;
    l->y = p, p += 2 * m;
    l->dgamma = p;
    double complex *c = l->complex_block;
    l->h = c, c += n * ns;
    l->k = c, c += m * ns;
    l->a = c, c += n * n;
    l->gam = c, c += n * 2 * m;
    l->qz = c, c += m * 2 * m;
    l->mz = c, c += 4 * m * m;
    l->w = c, c += 2 * m;
    l->vr = c, c += 4 * m * m;
    l->mode = c;
    const beam_t *beam = ae_beam(l->ae);
    for (size_t j = 0; j < m; j++) {
        l->omega[j] = sqrt(beam->omega2[j]);
        l->mass[j] = beam->modal_mass[j];
    }
    return 0;
}

int lin_create(const wing_config_t *cfg, lin_t **out, char *err, size_t err_size)
{
    *out = NULL;
    lin_t *l = calloc(1, sizeof *l);
    if (l == NULL) {
        snprintf(err, err_size, "linear: out of memory");
        return -1;
    }
    l->cfg = *cfg;
    if (ae_create(cfg, cfg->speed, cfg->alpha_deg, &l->ae, err, err_size) != 0) {
        lin_destroy(l);
        return -1;
    }
    if (allocate(l) != 0) {
        snprintf(err, err_size, "linear: out of memory");
        lin_destroy(l);
        return -1;
    }
    l->speed = cfg->speed;
    l->dt = ae_dt(l->ae);
    *out = l;
    return 0;
}

/* The load solution at y = (q, qdot): modal forces into f, circulations into g. */
static int solve_at(lin_t *l, const double *y, double *f, double *g)
{
    const int rc = ae_solve_loads(l->ae, y, y + l->m, f);
    if (rc == 0) {
        memcpy(g, ae_lattice(l->ae)->gamma, l->n * sizeof *g);
    }
    return rc;
}

static double max_abs(const double *x, size_t n)
{
    double v = 0.0;
    for (size_t i = 0; i < n; i++) {
        v = fmax(v, fabs(x[i]));
    }
    return v;
}

/* Hold the wing in static equilibrium with its loads while the wake convects, until nothing moves. */
static int settle(lin_t *l, char *err, size_t err_size)
{
    const size_t m = l->m, n = l->n;
    const beam_t *beam = ae_beam(l->ae);
    uvlm_t *u = ae_lattice(l->ae);
    uvlm_single_precision(u, false); /* its noise floor, a few 1e-10 a step, is above the tolerance */
    double *y = l->y, *f = l->f0, *g = l->g0, *g_before = l->g1;
    memset(y, 0, 2 * m * sizeof *y);
    memset(g_before, 0, n * sizeof *g_before);
    const long max_steps = 40 * (long)l->rows + 400;
    long quiet = 0, k = 0;
    double dq = 0.0, dg = 0.0;
    for (; k < max_steps && quiet < (long)l->rows + 2; k++) {
        const int rc = solve_at(l, y, f, g);
        if (rc != 0) {
            snprintf(err, err_size, "%.4g m/s: the load solution failed at step %ld of the steady state (%s)",
                     l->speed, k + 1, rc == -1 ? "singular influence matrix" : "not finite");
            return -1;
        }
        dq = 0.0;
        for (size_t j = 0; j < m; j++) {
            const double q = f[j] / (beam->modal_mass[j] * beam->omega2[j]);
            dq = fmax(dq, fabs(q - y[j]));
            y[j] = q;
        }
        dq /= 1.0 + max_abs(y, m);
        dg = 0.0;
        for (size_t p = 0; p < n; p++) {
            dg = fmax(dg, fabs(g[p] - g_before[p]));
        }
        dg /= fmax(max_abs(g, n), 1e-300);
        memcpy(g_before, g, n * sizeof *g);
        if (ae_advance_wake(l->ae) != 0) {
            snprintf(err, err_size, "%.4g m/s: the wake is no longer finite at step %ld of the steady state",
                     l->speed, k + 1);
            return -1;
        }
        const int full = u->wake_rows == l->rows;
        quiet = (full && dq <= LIN_SETTLE_TOL && dg <= LIN_SETTLE_TOL) ? quiet + 1 : 0;
    }
    if (quiet < (long)l->rows + 2) {
        snprintf(err, err_size, "%.4g m/s: no steady state in %ld steps (a step still moves q by %.2g and the "
                                "circulations by %.2g of themselves): the wing diverges statically or its wake "
                                "does not settle", l->speed, k, dq, dg);
        return -1;
    }
    memcpy(l->q0, y, m * sizeof *y);
    return 0;
}

/* y = (q0, 0): the steady state. */
static void steady_state(const lin_t *l, double *y)
{
    memcpy(y, l->q0, l->m * sizeof *y);
    memset(y + l->m, 0, l->m * sizeof *y);
}

/* The Jacobians of the load solution about the steady state (linear.h). */
static int jacobians(lin_t *l)
{
    const size_t m = l->m, n = l->n, nw = l->nw;
    uvlm_t *u = ae_lattice(l->ae);
    double *y = l->y;
    for (size_t c = 0; c < 2 * m; c++) {
        const double h = LIN_H_STATE * ((c < m) ? fmax(1.0, fabs(l->q0[c])) : l->omega[c - m]);
        double *gcol = l->gy + c * n, *jcol = l->jy + c * m;
        for (int side = -1; side <= 1; side += 2) {
            steady_state(l, y);
            y[c] += side * h;
            if (solve_at(l, y, l->f1, l->g1) != 0) {
                return -1;
            }
            for (size_t p = 0; p < n; p++) {
                gcol[p] += side * l->g1[p] / (2.0 * h);
            }
            for (size_t j = 0; j < m; j++) {
                jcol[j] += side * l->f1[j] / (2.0 * h);
            }
        }
    }
    steady_state(l, y);
    if (solve_at(l, y, l->f0, l->g0) != 0) {
        return -1;
    }
    const double h = LIN_H_GAMMA * l->speed * u->panel_chord;
    /* a circulation's column: of the wake's rings (G_w, J_w), then of Gamma^n and Gamma^(n-1) (J_p, J_pp),
     * each re-solved on the steady state's grid and factors */
    double *dgamma = l->dgamma;
    memset(dgamma, 0, nw * sizeof *dgamma);
    for (size_t c = 0; c < nw + 2 * n; c++) {
        double *slot = (c < nw) ? &dgamma[c] : (c < nw + n) ? &u->gamma_prev[c - nw] : &u->gamma_prev2[c - nw - n];
        const double kept = *slot;
        *slot = kept + h;
        const int rc = ae_resolve_loads(l->ae, (c < nw) ? dgamma : NULL, l->f1);
        *slot = kept;
        if (rc != 0) {
            return -1;
        }
        double *jcol = (c < nw) ? l->jw + c * m : (c < nw + n) ? l->jp + (c - nw) * m : l->jpp + (c - nw - n) * m;
        for (size_t j = 0; j < m; j++) {
            jcol[j] = (l->f1[j] - l->f0[j]) / h;
        }
        for (size_t p = 0; c < nw && p < n; p++) {
            l->gw[c * n + p] = (u->gamma[p] - l->g0[p]) / h;
        }
    }
    return 0;
}

/* Phi and Psi_k: each mode's exact transition over dt, the load the cubic through its four nodes. */
static void structure_matrices(lin_t *l)
{
    static const double x[LIN_GAUSS] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                        -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                        0.7966664774136267,  0.9602898564975363};
    static const double wt[LIN_GAUSS] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                         0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                         0.2223810344533745, 0.1012285362903763};
    const size_t m = l->m, n2 = 2 * m;
    const double dt = l->dt;
    memset(l->phi, 0, n2 * n2 * sizeof *l->phi);
    for (size_t k = 0; k < AE_NODES; k++) {
        memset(l->psi[k], 0, n2 * m * sizeof *l->psi[k]);
    }
    for (size_t j = 0; j < m; j++) {
        const double om = l->omega[j], c = cos(om * dt), s = sin(om * dt);
        l->phi[j + j * n2] = c;
        l->phi[j + (m + j) * n2] = s / om;
        l->phi[(m + j) + j * n2] = -om * s;
        l->phi[(m + j) + (m + j) * n2] = c;
        for (size_t i = 0; i < LIN_GAUSS; i++) {
            const double tau = 0.5 * (x[i] + 1.0), left = dt * (1.0 - tau); /* the load at tau acts for dt - t */
            double node[AE_NODES];
            ae_load_weights(tau, node);
            for (size_t k = 0; k < AE_NODES; k++) {
                const double scale = 0.5 * wt[i] * dt * node[k] / l->mass[j];
                l->psi[k][j + j * n2] += scale * sin(om * left) / om;
                l->psi[k][(m + j) + j * n2] += scale * cos(om * left);
            }
        }
    }
}

int lin_at_speed(lin_t *l, double speed, char *err, size_t err_size)
{
    ae_destroy(l->ae);
    l->ae = NULL;
    l->speed = speed;
    if (ae_create(&l->cfg, speed, l->cfg.alpha_deg, &l->ae, err, err_size) != 0) {
        return -1;
    }
    l->dt = ae_dt(l->ae);
    memset(l->gy, 0, l->n * 2 * l->m * sizeof *l->gy);
    memset(l->jy, 0, l->m * 2 * l->m * sizeof *l->jy);
    if (settle(l, err, err_size) != 0) {
        return -1;
    }
    if (jacobians(l) != 0) {
        snprintf(err, err_size, "%.4g m/s: a load solution about the steady state failed", speed);
        return -1;
    }
    structure_matrices(l);
    return 0;
}

/* The panel of spanwise strip j's trailing-edge ring: the circulation its wake row sheds. */
static size_t te_panel(const lin_t *l, size_t j)
{
    return (l->nc - 1) * l->ns + j;
}

/* M(z) = Phi + P(z) Q(z) into l->mz (linear.h). */
static int frozen_matrix(lin_t *l, double complex z)
{
    const size_t m = l->m, n = l->n, ns = l->ns, n2 = 2 * m;
    const double complex zi = 1.0 / z;
    /* H(z), K(z) by Horner's rule in 1/z over the rows, the oldest first */
    memset(l->h, 0, n * ns * sizeof *l->h);
    memset(l->k, 0, m * ns * sizeof *l->k);
    for (size_t r = l->rows; r-- > 0;) {
        for (size_t j = 0; j < ns; j++) {
            const size_t ring = r * ns + j;
            for (size_t p = 0; p < n; p++) {
                l->h[j * n + p] = l->h[j * n + p] * zi + l->gw[ring * n + p];
            }
            for (size_t i = 0; i < m; i++) {
                l->k[j * m + i] = l->k[j * m + i] * zi + l->jw[ring * m + i];
            }
        }
    }
    /* (z I - H(z) E) Gamma = z G_y: E picks the trailing-edge panels' circulations */
    memset(l->a, 0, n * n * sizeof *l->a);
    for (size_t p = 0; p < n; p++) {
        l->a[p + p * n] = z;
    }
    for (size_t j = 0; j < ns; j++) {
        double complex *col = l->a + te_panel(l, j) * n;
        for (size_t p = 0; p < n; p++) {
            col[p] -= l->h[j * n + p];
        }
    }
    for (size_t c = 0; c < n * n2; c++) {
        l->gam[c] = z * l->gy[c];
    }
    if (la_zsolve(n, l->a, l->gam, n2, l->pivots) != LA_OK) {
        return -1;
    }
    /* Q(z) = J_y + (K(z) E + J_p + J_pp / z) Gamma / z */
    for (size_t c = 0; c < n2; c++) {
        const double complex *g = l->gam + c * n;
        for (size_t i = 0; i < m; i++) {
            double complex acc = 0.0;
            for (size_t j = 0; j < ns; j++) {
                acc += l->k[j * m + i] * g[te_panel(l, j)];
            }
            for (size_t p = 0; p < n; p++) {
                acc += (l->jp[p * m + i] + l->jpp[p * m + i] * zi) * g[p];
            }
            l->qz[i + c * m] = l->jy[i + c * m] + acc * zi;
        }
    }
    /* M = Phi + P(z) Q(z) */
    const double complex powers[AE_NODES] = {z, 1.0, zi, zi * zi};
    for (size_t c = 0; c < n2; c++) {
        for (size_t r = 0; r < n2; r++) {
            double complex acc = l->phi[r + c * n2];
            for (size_t k = 0; k < AE_NODES; k++) {
                for (size_t j = 0; j < m; j++) {
                    acc += powers[k] * l->psi[k][r + j * n2] * l->qz[j + c * m];
                }
            }
            l->mz[r + c * n2] = acc;
        }
    }
    return 0;
}

/* The eigenvalue of M(z) of positive frequency whose mode is most like `like`, its modal part into l->mode
 * and that likeness into *likeness: 0; -2 when no root oscillates; -1 when a solver failed. */
static int pick_root(lin_t *l, double complex z, const double complex *like, double complex *lambda, double *likeness)
{
    const size_t m = l->m, n2 = 2 * m;
    if (frozen_matrix(l, z) != 0 || la_zgeev(n2, l->mz, l->w, l->vr) != LA_OK) {
        return -1;
    }
    double best = -1.0;
    for (size_t r = 0; r < n2; r++) {
        if (!(cimag(l->w[r]) > 0.0)) {
            continue;
        }
        const double here = vg_likeness(l->vr + r * n2, like, m);
        if (here > best) {
            best = here;
            *lambda = l->w[r];
            memcpy(l->mode, l->vr + r * n2, m * sizeof *l->mode);
        }
    }
    *likeness = best;
    return (best >= 0.0) ? 0 : -2;
}

int lin_root(lin_t *l, double omega_start, double g_start, const double complex *like, vg_root_t *out, char *err,
             size_t err_size)
{
    const double complex p0 = omega_start * CMPLX(0.5 * g_start, 1.0);
    double complex z = cexp(p0 * l->dt), z_before = z, resid_before = 0.0, lambda = z;
    out->converged = 0;
    out->oscillating = 1;
    for (int it = 0; it < LIN_MAX_ITERATIONS; it++) {
        const int rc = pick_root(l, z, like, &lambda, &out->likeness);
        if (rc == -1) {
            snprintf(err, err_size, "the linear solve or the eigen solver failed");
            return -1;
        }
        if (rc == -2) { /* every root real: overdamped, or the wing diverges statically */
            out->oscillating = 0;
            out->omega = out->g = NAN;
            return 0;
        }
        const double complex resid = lambda - z;
        if (cabs(resid) <= LIN_TOLERANCE * cabs(z)) {
            out->converged = 1;
            break;
        }
        /* the secant on lambda(z) - z once two iterates exist: p-k's plain iteration, accelerated */
        const double complex slope = (it > 0) ? (resid - resid_before) / (z - z_before) : 0.0;
        z_before = z;
        resid_before = resid;
        z = (it > 0 && cabs(slope) > 1e-6) ? z - resid / slope : lambda;
        if (!(cabs(z) > 0.0) || !isfinite(creal(z)) || !isfinite(cimag(z))) {
            z = lambda;
        }
    }
    const double complex p = clog(lambda) / l->dt;
    out->omega = cimag(p);
    out->g = 2.0 * creal(p) / cimag(p);
    memcpy(out->vector, l->mode, l->m * sizeof *l->mode);
    vg_normalise(out->vector, l->m);
    return 0;
}

static int lin_at(void *self, double speed, char *err, size_t err_size)
{
    return lin_at_speed(self, speed, err, err_size);
}

static int lin_root_of(void *self, double speed, const vg_point_t *start, const double complex *like, vg_root_t *out,
                       char *err, size_t err_size)
{
    (void)speed;
    return lin_root(self, start->omega, start->g, like, out, err, err_size);
}

vg_solver_t lin_solver(lin_t *l)
{
    return (vg_solver_t){.m = l->m, .omega0 = l->omega, .self = l, .at_speed = lin_at, .root = lin_root_of};
}

double lin_dt(const lin_t *l)
{
    return l->dt;
}

size_t lin_state_size(const lin_t *l)
{
    return 5 * l->m + 2 * l->n + l->nw;
}

/* Row j of F^(n+1)'s part that does not pass through y^(n+1), column c of x^n (Gamma^n from G0 on, then
 * Gamma^(n-1), then W^n): J_p, J_pp, J_w; 0 for y and the loads. */
static double load_direct(const lin_t *l, size_t G0, size_t c, size_t j)
{
    const size_t n = l->n, m = l->m;
    if (c < G0) {
        return 0.0;
    }
    c -= G0;
    return (c < n) ? l->jp[c * m + j] : (c < 2 * n) ? l->jpp[(c - n) * m + j] : l->jw[(c - 2 * n) * m + j];
}

int lin_state_matrix(const lin_t *l, double *a)
{
    const size_t m = l->m, n = l->n, n2 = 2 * m, ns = l->ns, dim = lin_state_size(l);
    /* where each part of x sits */
    const size_t Y = 0, F0 = n2, F1 = F0 + m, F2 = F1 + m, G0 = F2 + m, G1 = G0 + n, W = G1 + n;
    double *lhs = calloc(n2 * n2 + n2 * dim, sizeof *lhs);
    la_lu_t *lu = la_lu_create(n2);
    if (lhs == NULL || lu == NULL) {
        free(lhs);
        la_lu_destroy(lu);
        return -1;
    }
    double *ny = lhs + n2 * n2; /* y^(n+1) as rows over x^n: n2 x dim */
    /* (I - Psi_1 J_y) y^(n+1) = Phi y + Psi_0 F^n + Psi_-1 F^(n-1) + Psi_-2 F^(n-2) + Psi_1 (J_w W + J_p G + J_pp G') */
    for (size_t c = 0; c < n2; c++) {
        for (size_t r = 0; r < n2; r++) {
            double acc = (r == c) ? 1.0 : 0.0;
            for (size_t j = 0; j < m; j++) {
                acc -= l->psi[0][r + j * n2] * l->jy[j + c * m];
            }
            lhs[r + c * n2] = acc;
            ny[r + (Y + c) * n2] = l->phi[r + c * n2];
        }
    }
    for (size_t j = 0; j < m; j++) {
        for (size_t r = 0; r < n2; r++) {
            ny[r + (F0 + j) * n2] = l->psi[1][r + j * n2];
            ny[r + (F1 + j) * n2] = l->psi[2][r + j * n2];
            ny[r + (F2 + j) * n2] = l->psi[3][r + j * n2];
        }
    }
    /* the load's part without y^(n+1): J_p, J_pp on Gamma^n, Gamma^(n-1), J_w on W^n */
    for (size_t r = 0; r < n2; r++) {
        for (size_t c = 0; c < n + n + l->nw; c++) {
            double acc = 0.0;
            for (size_t j = 0; j < m; j++) {
                acc += l->psi[0][r + j * n2] * load_direct(l, G0, G0 + c, j);
            }
            ny[r + (G0 + c) * n2] = acc;
        }
    }
    if (la_lu_factor(lu, lhs) != LA_OK || la_lu_solve(lu, ny, dim) != LA_OK) {
        free(lhs);
        la_lu_destroy(lu);
        return -1;
    }
    memset(a, 0, dim * dim * sizeof *a);
    for (size_t c = 0; c < dim; c++) {
        double *col = a + c * dim;
        for (size_t r = 0; r < n2; r++) {
            col[Y + r] = ny[r + c * n2];
        }
        /* F^(n+1) = J_y y^(n+1) + (J_w W + J_p G + J_pp G'); Gamma^(n+1) = G_y y^(n+1) + G_w W */
        for (size_t j = 0; j < m; j++) {
            double acc = 0.0;
            for (size_t r = 0; r < n2; r++) {
                acc += l->jy[j + r * m] * ny[r + c * n2];
            }
            col[F0 + j] = acc + load_direct(l, G0, c, j);
        }
        for (size_t p = 0; p < n; p++) {
            double acc = 0.0;
            for (size_t r = 0; r < n2; r++) {
                acc += l->gy[p + r * n] * ny[r + c * n2];
            }
            acc += (c >= W) ? l->gw[(c - W) * n + p] : 0.0;
            col[G0 + p] = acc;
        }
        /* the shifts: F^n, F^(n-1) one slot older, Gamma^n to Gamma^(n-1), the wake's rows one row back */
        for (size_t j = 0; j < m; j++) {
            col[F1 + j] = (c == F0 + j) ? 1.0 : 0.0;
            col[F2 + j] = (c == F1 + j) ? 1.0 : 0.0;
        }
        for (size_t p = 0; p < n; p++) {
            col[G1 + p] = (c == G0 + p) ? 1.0 : 0.0;
        }
        for (size_t ring = ns; ring < l->nw; ring++) {
            col[W + ring] = (c == W + ring - ns) ? 1.0 : 0.0;
        }
        for (size_t j = 0; j < ns; j++) {
            col[W + j] = col[G0 + te_panel(l, j)]; /* row 0 sheds the new trailing-edge circulation */
        }
    }
    free(lhs);
    la_lu_destroy(lu);
    return 0;
}
