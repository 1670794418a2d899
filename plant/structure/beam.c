#include "beam.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"

/* 4-point Gauss-Legendre on [0, 1]: exact to degree 7, which covers the
 * consistent mass (cubic x cubic x linear property) exactly. */
static const double gauss_x[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                  0.9305681557970263};
static const double gauss_w[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                  0.1739274225687269};

/* Hermite cubics on [0,1] for an element of length h: value and d2/dy2. */
static void hermite(double xi, double h, double n[4], double d1[4], double d2[4])
{
    n[0] = 1.0 - 3.0 * xi * xi + 2.0 * xi * xi * xi;
    n[1] = h * (xi - 2.0 * xi * xi + xi * xi * xi);
    n[2] = 3.0 * xi * xi - 2.0 * xi * xi * xi;
    n[3] = h * (-xi * xi + xi * xi * xi);
    d1[0] = (-6.0 * xi + 6.0 * xi * xi) / h;
    d1[1] = 1.0 - 4.0 * xi + 3.0 * xi * xi;
    d1[2] = (6.0 * xi - 6.0 * xi * xi) / h;
    d1[3] = -2.0 * xi + 3.0 * xi * xi;
    d2[0] = (-6.0 + 12.0 * xi) / (h * h);
    d2[1] = (-4.0 + 6.0 * xi) / h;
    d2[2] = (6.0 - 12.0 * xi) / (h * h);
    d2[3] = (-2.0 + 6.0 * xi) / h;
}

/* Global DOF of local index (node-major [w_a w'_a alpha_a w_b w'_b alpha_b]); -1 at the clamped root. */
static long global_dof(size_t elem, int local)
{
    const long node = (long)elem + (local >= 3 ? 1 : 0);
    return (node == 0) ? -1 : 3 * (node - 1) + (local % 3);
}

static const int bend_local[4] = {0, 1, 3, 4}; /* w_a, w'_a, w_b, w'_b */
static const int tors_local[2] = {2, 5};       /* alpha_a, alpha_b */

static void add(double *a, size_t n, long i, long j, double v)
{
    if (i >= 0 && j >= 0) {
        a[(size_t)i + (size_t)j * n] += v;
    }
}

/* Each shape-function product is formed once (x*y == y*x exactly), so the
 * (i,j) and (j,i) entries receive bit-identical sums: M and K are exactly
 * symmetric, as dsygvd assumes. */
static void assemble(const wing_config_t *cfg, size_t n_elem, double *M, double *K)
{
    const size_t n = 3 * n_elem;
    const double L = cfg->semi_span_m;
    const double h = L / (double)n_elem;
    for (size_t e = 0; e < n_elem; e++) {
        for (int g = 0; g < 4; g++) {
            const double xi = gauss_x[g];
            const double eta = ((double)e + xi) / (double)n_elem;
            const double wq = gauss_w[g] * h;
            const double EI = span_prop_at(cfg->EI, eta), GJ = span_prop_at(cfg->GJ, eta);
            const double mu = span_prop_at(cfg->mass, eta), Ip = span_prop_at(cfg->Ip, eta);
            const double rx = span_prop_at(cfg->rx, eta);
            double H[4], dH[4], d2H[4];
            hermite(xi, h, H, dH, d2H);
            const double T[2] = {1.0 - xi, xi};
            const double dT[2] = {-1.0 / h, 1.0 / h};
            for (int a = 0; a < 4; a++) {
                const long ia = global_dof(e, bend_local[a]);
                for (int b = 0; b < 4; b++) {
                    const long ib = global_dof(e, bend_local[b]);
                    add(K, n, ia, ib, wq * EI * (d2H[a] * d2H[b]));
                    add(M, n, ia, ib, wq * mu * (H[a] * H[b]));
                }
                for (int b = 0; b < 2; b++) {
                    const long ib = global_dof(e, tors_local[b]);
                    const double c = -wq * mu * rx * H[a] * T[b];
                    add(M, n, ia, ib, c);
                    add(M, n, ib, ia, c);
                }
            }
            for (int a = 0; a < 2; a++) {
                const long ia = global_dof(e, tors_local[a]);
                for (int b = 0; b < 2; b++) {
                    const long ib = global_dof(e, tors_local[b]);
                    add(K, n, ia, ib, wq * GJ * (dT[a] * dT[b]));
                    add(M, n, ia, ib, wq * Ip * (T[a] * T[b]));
                }
            }
        }
    }
}

void beam_destroy(beam_t *beam)
{
    if (beam == NULL) {
        return;
    }
    free(beam->M);
    free(beam->K);
    free(beam->phi);
    free(beam->omega2);
    free(beam->modal_mass);
    free(beam->torque_gain);
    free(beam->kind);
    free(beam->bending_share);
    free(beam);
}

/* Scale mode columns to unit peak physical DOF and fill the per-mode data. */
static void reduce(beam_t *b, const double *vectors, double *f)
{
    const size_t n = b->n_dof;
    /* consistent nodal torques of a uniform unit torque per span */
    memset(f, 0, n * sizeof *f);
    for (size_t node = 1; node <= b->n_elem; node++) {
        f[3 * (node - 1) + BEAM_DOF_ALPHA] = (node == b->n_elem) ? 0.5 * b->elem_len_m : b->elem_len_m;
    }
    for (size_t j = 0; j < b->n_modes; j++) {
        const double *x = vectors + j * n;
        size_t peak = 0;
        for (size_t i = 0; i < n; i++) {
            if (i % 3 != BEAM_DOF_SLOPE && fabs(x[i]) > fabs(x[peak])) {
                peak = i;
            }
        }
        const double s = 1.0 / x[peak];
        double *phi = b->phi + j * n;
        for (size_t i = 0; i < n; i++) {
            phi[i] = s * x[i];
        }
        /* X^T M X = I, so the scaled mode's modal mass is s^2 */
        b->modal_mass[j] = s * s;
        double e_bend = 0.0, e_tors = 0.0, load = 0.0;
        for (size_t r = 0; r < n; r++) {
            for (size_t c = 0; c < n; c++) {
                const double term = phi[r] * b->M[r + c * n] * phi[c];
                const int r_alpha = r % 3 == BEAM_DOF_ALPHA, c_alpha = c % 3 == BEAM_DOF_ALPHA;
                if (!r_alpha && !c_alpha) {
                    e_bend += term;
                } else if (r_alpha && c_alpha) {
                    e_tors += term;
                }
            }
            load += phi[r] * f[r];
        }
        b->bending_share[j] = e_bend / (e_bend + e_tors);
        b->kind[j] = (e_bend >= e_tors) ? BEAM_MODE_BENDING : BEAM_MODE_TORSION;
        b->torque_gain[j] = load / b->modal_mass[j];
    }
}

int beam_create(const wing_config_t *cfg, beam_t **out, char *err, size_t err_size)
{
    *out = NULL;
    const size_t n_elem = (size_t)cfg->elements;
    const size_t n = 3 * n_elem;
    const size_t m = (size_t)cfg->modes;
    beam_t *b = calloc(1, sizeof *b);
    if (b == NULL) {
        snprintf(err, err_size, "beam: out of memory");
        return -1;
    }
    b->n_elem = n_elem;
    b->n_dof = n;
    b->n_modes = m;
    b->span_m = cfg->semi_span_m;
    b->elem_len_m = cfg->semi_span_m / (double)n_elem;
    b->M = calloc(n * n, sizeof *b->M);
    b->K = calloc(n * n, sizeof *b->K);
    b->phi = calloc(n * m, sizeof *b->phi);
    b->omega2 = calloc(m, sizeof *b->omega2);
    b->modal_mass = calloc(m, sizeof *b->modal_mass);
    b->torque_gain = calloc(m, sizeof *b->torque_gain);
    b->kind = calloc(m, sizeof *b->kind);
    b->bending_share = calloc(m, sizeof *b->bending_share);
    double *a = malloc(n * n * sizeof *a);
    double *bm = malloc(n * n * sizeof *bm);
    double *lambda = malloc(n * sizeof *lambda);
    double *torque = malloc(n * sizeof *torque);
    int status = 0;
    if (b->M == NULL || b->K == NULL || b->phi == NULL || b->omega2 == NULL || b->modal_mass == NULL ||
        b->torque_gain == NULL || b->kind == NULL || b->bending_share == NULL || a == NULL || bm == NULL ||
        lambda == NULL || torque == NULL) {
        snprintf(err, err_size, "beam: out of memory for %zu DOFs", n);
        status = -1;
    } else {
        assemble(cfg, n_elem, b->M, b->K);
        memcpy(a, b->K, n * n * sizeof *a);
        memcpy(bm, b->M, n * n * sizeof *bm);
        const la_status_t st = la_sygv(n, a, bm, lambda);
        if (st != LA_OK) {
            snprintf(err, err_size, "beam: eigenproblem K x = w^2 M x failed: %s", la_status_name(st));
            status = -1;
        } else if (lambda[0] <= 0.0) {
            snprintf(err, err_size, "beam: stiffness matrix not positive definite (lambda_1 = %g)", lambda[0]);
            status = -1;
        } else {
            memcpy(b->omega2, lambda, m * sizeof *lambda);
            reduce(b, a, torque);
        }
    }
    free(a);
    free(bm);
    free(lambda);
    free(torque);
    if (status != 0) {
        beam_destroy(b);
        return -1;
    }
    *out = b;
    return 0;
}

double beam_frequency_hz(const beam_t *beam, size_t mode)
{
    return sqrt(beam->omega2[mode]) / (2.0 * M_PI);
}

void beam_shape_at(const beam_t *beam, size_t mode, double y_m, double *w, double *slope, double *alpha)
{
    const double y = fmin(beam->span_m, fmax(0.0, y_m));
    size_t e = (size_t)(y / beam->elem_len_m);
    if (e >= beam->n_elem) {
        e = beam->n_elem - 1;
    }
    const double xi = y / beam->elem_len_m - (double)e;
    double H[4], dH[4], d2H[4];
    hermite(xi, beam->elem_len_m, H, dH, d2H);
    const double T[2] = {1.0 - xi, xi};
    const double *phi = beam->phi + mode * beam->n_dof;
    double sw = 0.0, ss = 0.0, sa = 0.0;
    for (int a = 0; a < 4; a++) {
        const long i = global_dof(e, bend_local[a]);
        if (i >= 0) {
            sw += H[a] * phi[i];
            ss += dH[a] * phi[i];
        }
    }
    for (int a = 0; a < 2; a++) {
        const long i = global_dof(e, tors_local[a]);
        if (i >= 0) {
            sa += T[a] * phi[i];
        }
    }
    *w = sw;
    *slope = ss;
    *alpha = sa;
}

int beam_static(const beam_t *beam, const double *f, double *x)
{
    la_lu_t *lu = la_lu_create(beam->n_dof);
    if (lu == NULL) {
        return -1;
    }
    int status = -1;
    if (la_lu_factor(lu, beam->K) == LA_OK) {
        memcpy(x, f, beam->n_dof * sizeof *x);
        status = (la_lu_solve(lu, x, 1) == LA_OK) ? 0 : -1;
    }
    la_lu_destroy(lu);
    return status;
}

void beam_deformation_at(const beam_t *beam, const double *q, double y_m, double *w, double *alpha)
{
    double w_sum = 0.0, alpha_sum = 0.0;
    for (size_t j = 0; j < beam->n_modes; j++) {
        double wj, slope, alpha_j;
        beam_shape_at(beam, j, y_m, &wj, &slope, &alpha_j);
        w_sum += q[j] * wj;
        alpha_sum += q[j] * alpha_j;
    }
    *w = w_sum;
    *alpha = alpha_sum;
}
