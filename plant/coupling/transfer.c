#include "transfer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int transfer_create(const beam_t *beam, const wing_config_t *cfg, const double *x, const double *y,
                    const double *z, size_t n_points, transfer_t **out, char *err, size_t err_size)
{
    if (beam == NULL || cfg == NULL || x == NULL || y == NULL || z == NULL || out == NULL || n_points == 0 ||
        beam->n_modes == 0) {
        snprintf(err, err_size, "transfer: no points, no modes or a missing argument");
        return -1;
    }
    const size_t m = beam->n_modes;
    transfer_t *tr = malloc(sizeof *tr);
    double *t = malloc(3 * n_points * m * sizeof *t);
    if (tr == NULL || t == NULL) {
        free(tr);
        free(t);
        snprintf(err, err_size, "transfer: out of memory for %zu points x %zu modes", n_points, m);
        return -1;
    }
    for (size_t p = 0; p < n_points; p++) {
        const double span_y = fabs(y[p]);
        const double eta = fmin(span_y / cfg->semi_span_m, 1.0);
        const wing_section_t section = wing_config_section(cfg, eta);
        double x_ea, z_ea;
        wing_section_point(&section, cfg->elastic_axis, 0.0, &x_ea, &z_ea);
        const double dx = x[p] - x_ea, dz = z[p] - z_ea;
        for (size_t j = 0; j < m; j++) {
            double w, slope, alpha;
            beam_shape_at(beam, j, span_y, &w, &slope, &alpha);
            t[(3 * p + 0) * m + j] = dz * alpha;
            t[(3 * p + 1) * m + j] = -dz * slope;
            t[(3 * p + 2) * m + j] = w - dx * alpha;
        }
    }
    tr->n_points = n_points;
    tr->n_modes = m;
    tr->t = t;
    *out = tr;
    return 0;
}

void transfer_destroy(transfer_t *tr)
{
    if (tr != NULL) {
        free(tr->t);
        free(tr);
    }
}

void transfer_displacements(const transfer_t *tr, const double *q, double *ux, double *uy, double *uz)
{
    const size_t m = tr->n_modes;
    double *out[3] = {ux, uy, uz};
    for (size_t p = 0; p < tr->n_points; p++) {
        for (size_t d = 0; d < 3; d++) {
            const double *row = tr->t + (3 * p + d) * m;
            double s = 0.0;
            for (size_t j = 0; j < m; j++) {
                s += row[j] * q[j];
            }
            out[d][p] = s;
        }
    }
}

void transfer_modal_forces(const transfer_t *tr, const double *fx, const double *fy, const double *fz, double *Q)
{
    const size_t m = tr->n_modes;
    const double *in[3] = {fx, fy, fz};
    for (size_t j = 0; j < m; j++) {
        Q[j] = 0.0;
    }
    for (size_t p = 0; p < tr->n_points; p++) {
        for (size_t d = 0; d < 3; d++) {
            const double *row = tr->t + (3 * p + d) * m;
            const double f = in[d][p];
            for (size_t j = 0; j < m; j++) {
                Q[j] += row[j] * f;
            }
        }
    }
}
