#include "vortex_far.h"
#include "vortex_far_kernels.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define INV_4PI 0.079577471545947667884
#define FAR_MAX_CELLS 4096u /* a spread-out set grows the cells rather than the tables */

typedef struct {
    double x0, y0, z0, h;
    size_t nx, ny, nz;
} far_grid_t;

struct vortex_far {
    size_t max_segs, max_points;
    double cell, theta;
    far_grid_t grid;
    vortex_segs_t sorted;   /* the clustered segments, cell by cell */
    vortex_segs_t direct;   /* segments longer than a cell */
    size_t *seg_cell;       /* max_segs */
    size_t *count;          /* FAR_MAX_CELLS + 1: counting sort */
    size_t src_cells;       /* cells holding segments */
    size_t *src_start;      /* FAR_MAX_CELLS + 1: their ranges in sorted */
    double *src;            /* FAR_MAX_CELLS * C_COUNT */
    size_t tgt_cells;
    size_t *tgt_start;      /* FAR_MAX_CELLS + 1: ranges in the sorted targets */
    double *tgt;            /* FAR_MAX_CELLS * 4: centre, radius */
    float *near;            /* FAR_NEAR_ARRAYS * max_segs: the sorted segments in single precision */
    bool single_allowed;    /* vortex_far_single; true after create */
    far_kernels_t kernels;  /* the last call's (vortex_kernel_name()); with single precision not allowed, no near */
    size_t *pt_cell, *pt_order; /* max_points */
    double *tx, *ty, *tz;   /* the targets, cell by cell */
    size_t direct_evals, expansions;
};

/* Entries in the per-segment arrays (at least one, so that an empty set still allocates). */
static size_t seg_room(size_t max_segs)
{
    return (max_segs > 0) ? max_segs : 1;
}

vortex_far_t *vortex_far_create(size_t max_segs, size_t max_points, double cell, double theta)
{
    if (!(cell > 0.0) || !(theta > 0.0 && theta < 1.0)) {
        return NULL;
    }
    vortex_far_t *f = calloc(1, sizeof *f);
    if (f == NULL) {
        return NULL;
    }
    f->max_segs = max_segs;
    f->max_points = max_points;
    f->cell = cell;
    f->theta = theta;
    f->single_allowed = true;
    const size_t segs = seg_room(max_segs), pts = (max_points > 0) ? max_points : 1;
    f->seg_cell = malloc(segs * sizeof *f->seg_cell);
    f->count = malloc((FAR_MAX_CELLS + 1) * sizeof *f->count);
    f->src_start = malloc((FAR_MAX_CELLS + 1) * sizeof *f->src_start);
    f->src = malloc((size_t)FAR_MAX_CELLS * C_COUNT * sizeof *f->src);
    f->tgt_start = malloc((FAR_MAX_CELLS + 1) * sizeof *f->tgt_start);
    f->tgt = malloc((size_t)FAR_MAX_CELLS * 4 * sizeof *f->tgt);
    f->pt_cell = malloc(pts * sizeof *f->pt_cell);
    f->pt_order = malloc(pts * sizeof *f->pt_order);
    f->tx = malloc(3 * pts * sizeof *f->tx);
    f->near = malloc(FAR_NEAR_ARRAYS * segs * sizeof *f->near);
    if (f->near == NULL || f->seg_cell == NULL || f->count == NULL || f->src_start == NULL || f->src == NULL ||
        f->tgt_start == NULL || f->tgt == NULL || f->pt_cell == NULL || f->pt_order == NULL || f->tx == NULL ||
        vortex_segs_init(&f->sorted, segs) != 0 || vortex_segs_init(&f->direct, segs) != 0) {
        vortex_far_destroy(f);
        return NULL;
    }
    f->ty = f->tx + pts;
    f->tz = f->ty + pts;
    return f;
}

void vortex_far_destroy(vortex_far_t *f)
{
    if (f == NULL) {
        return;
    }
    free(f->seg_cell);
    free(f->count);
    free(f->src_start);
    free(f->src);
    free(f->tgt_start);
    free(f->tgt);
    free(f->pt_cell);
    free(f->pt_order);
    free(f->tx);
    free(f->near);
    vortex_segs_free(&f->sorted);
    vortex_segs_free(&f->direct);
    free(f);
}

void vortex_far_single(vortex_far_t *f, bool allowed)
{
    f->single_allowed = allowed;
}

void vortex_far_counts(const vortex_far_t *f, size_t *direct, size_t *expansions)
{
    *direct = f->direct_evals;
    *expansions = f->expansions;
}

static double seg_length(const vortex_segs_t *s, size_t k)
{
    const double dx = s->bx[k] - s->ax[k], dy = s->by[k] - s->ay[k], dz = s->bz[k] - s->az[k];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* A grid of cubic cells over the short segments' midpoints and the targets, at most FAR_MAX_CELLS of them;
 * seg_cell marks the segments longer than a cell (SIZE_MAX). */
static void lay_grid(vortex_far_t *f, const vortex_segs_t *s, size_t np, const double *px, const double *py,
                     const double *pz)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t k = 0; k < s->n; k++) {
        f->seg_cell[k] = (seg_length(s, k) > f->cell) ? SIZE_MAX : 0u; /* the long ones: always direct */
        if (f->seg_cell[k] != SIZE_MAX) {
            const double m[3] = {0.5 * (s->ax[k] + s->bx[k]), 0.5 * (s->ay[k] + s->by[k]),
                                 0.5 * (s->az[k] + s->bz[k])};
            for (int c = 0; c < 3; c++) {
                lo[c] = fmin(lo[c], m[c]);
                hi[c] = fmax(hi[c], m[c]);
            }
        }
    }
    for (size_t i = 0; i < np; i++) {
        const double p[3] = {px[i], py[i], pz[i]};
        for (int c = 0; c < 3; c++) {
            lo[c] = fmin(lo[c], p[c]);
            hi[c] = fmax(hi[c], p[c]);
        }
    }
    double h = f->cell;
    size_t n[3] = {1, 1, 1};
    for (int grow = 0; grow < 64; grow++) {
        for (int c = 0; c < 3; c++) {
            n[c] = (hi[c] > lo[c]) ? (size_t)floor((hi[c] - lo[c]) / h) + 1 : 1;
        }
        const double cells = (double)n[0] * (double)n[1] * (double)n[2];
        if (cells <= FAR_MAX_CELLS) {
            break;
        }
        h *= 1.01 * cbrt(cells / FAR_MAX_CELLS);
    }
    f->grid = (far_grid_t){lo[0], lo[1], lo[2], h, n[0], n[1], n[2]};
}

static size_t axis_index(double x, double x0, double h, size_t n)
{
    const double t = floor((x - x0) / h);
    return (t <= 0.0) ? 0 : ((t >= (double)(n - 1)) ? n - 1 : (size_t)t);
}

static size_t cell_of(const far_grid_t *g, double x, double y, double z)
{
    return (axis_index(z, g->z0, g->h, g->nz) * g->ny + axis_index(y, g->y0, g->h, g->ny)) * g->nx +
           axis_index(x, g->x0, g->h, g->nx);
}

/* The moments of sorted segments [first, last) about their midpoints' mean. */
static void cell_moments(const vortex_segs_t *s, size_t first, size_t last, double *e)
{
    double c[3] = {0};
    for (size_t k = first; k < last; k++) {
        c[0] += 0.5 * (s->ax[k] + s->bx[k]);
        c[1] += 0.5 * (s->ay[k] + s->by[k]);
        c[2] += 0.5 * (s->az[k] + s->bz[k]);
    }
    const double inv = 1.0 / (double)(last - first);
    memset(e, 0, C_COUNT * sizeof *e);
    e[C_X] = c[0] * inv;
    e[C_Y] = c[1] * inv;
    e[C_Z] = c[2] * inv;
    double m2[3][3][3] = {{{0}}};
    double r2max = 0.0;
    for (size_t k = first; k < last; k++) {
        const double a[3] = {s->ax[k] - e[C_X], s->ay[k] - e[C_Y], s->az[k] - e[C_Z]};
        const double b[3] = {s->bx[k] - e[C_X], s->by[k] - e[C_Y], s->bz[k] - e[C_Z]};
        const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double m[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
        const double g = s->gamma[k];
        r2max = fmax(r2max, fmax(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
        for (int l = 0; l < 3; l++) {
            e[C_M0 + l] += g * d[l];
            for (int j = 0; j < 3; j++) {
                e[C_M1 + 3 * l + j] += g * d[l] * m[j];
                for (int q = 0; q < 3; q++) {
                    m2[l][j][q] += g * d[l] * (m[j] * m[q] + d[j] * d[q] / 12.0);
                }
            }
        }
    }
    e[C_R] = sqrt(r2max);
    const double *m1 = e + C_M1;
    e[C_E1 + 0] = m1[3 * 1 + 2] - m1[3 * 2 + 1];
    e[C_E1 + 1] = m1[3 * 2 + 0] - m1[3 * 0 + 2];
    e[C_E1 + 2] = m1[3 * 0 + 1] - m1[3 * 1 + 0];
    for (int l = 0; l < 3; l++) {
        e[C_T + l] = m2[l][0][0] + m2[l][1][1] + m2[l][2][2];
        double *sym = e + C_S + (ptrdiff_t)6 * l;
        sym[0] = m2[l][0][0];
        sym[1] = m2[l][0][1];
        sym[2] = m2[l][0][2];
        sym[3] = m2[l][1][1];
        sym[4] = m2[l][1][2];
        sym[5] = m2[l][2][2];
    }
    for (int q = 0; q < 3; q++) {
        e[C_N + 0 * 3 + q] = m2[1][2][q] - m2[2][1][q];
        e[C_N + 1 * 3 + q] = m2[2][0][q] - m2[0][2][q];
        e[C_N + 2 * 3 + q] = m2[0][1][q] - m2[1][0][q];
    }
}

/*
 * count[c + 1] holds the items of cell c: turn it into each cell's first
 * index (count[c]) and list the cells that hold any by their first index
 * in start (start[n] = the total).  The number of those cells, n.
 */
static size_t cell_ranges(size_t *count, size_t cells, size_t *start)
{
    for (size_t c = 0; c < cells; c++) {
        count[c + 1] += count[c];
    }
    size_t n = 0;
    for (size_t c = 0; c < cells; c++) {
        if (count[c + 1] > count[c]) {
            start[n++] = count[c];
        }
    }
    start[n] = count[cells];
    return n;
}

/*
 * The sorted segments in single precision, each relative to its own cell's centre (so that the figures
 * that reach single precision are a few cells across, not the wing's distance from its origin): start
 * a, direction r0 = b - a, |r0|^2 and gamma / 4 pi, laid out as vortex_far_kernels.h says.
 */
static void keep_single(vortex_far_t *f)
{
    const size_t cap = seg_room(f->max_segs);
    float *ax = f->near + FAR_NEAR_AX * cap, *ay = f->near + FAR_NEAR_AY * cap, *az = f->near + FAR_NEAR_AZ * cap;
    float *rx = f->near + FAR_NEAR_RX * cap, *ry = f->near + FAR_NEAR_RY * cap, *rz = f->near + FAR_NEAR_RZ * cap;
    float *r0sq = f->near + FAR_NEAR_R0SQ * cap, *g = f->near + FAR_NEAR_G * cap;
    const vortex_segs_t *s = &f->sorted;
    for (size_t c = 0; c < f->src_cells; c++) {
        const double *e = f->src + c * C_COUNT;
        for (size_t k = f->src_start[c]; k < f->src_start[c + 1]; k++) {
            const double dx = s->bx[k] - s->ax[k], dy = s->by[k] - s->ay[k], dz = s->bz[k] - s->az[k];
            ax[k] = (float)(s->ax[k] - e[C_X]);
            ay[k] = (float)(s->ay[k] - e[C_Y]);
            az[k] = (float)(s->az[k] - e[C_Z]);
            rx[k] = (float)dx;
            ry[k] = (float)dy;
            rz[k] = (float)dz;
            r0sq[k] = (float)(dx * dx + dy * dy + dz * dz);
            g[k] = (float)(INV_4PI * s->gamma[k]);
        }
    }
}

/* Bin the short segments by cell (counting sort into f->sorted) and form each cell's expansion. */
static void bin_segments(vortex_far_t *f, const vortex_segs_t *s)
{
    const size_t cells = f->grid.nx * f->grid.ny * f->grid.nz;
    memset(f->count, 0, (cells + 1) * sizeof *f->count);
    f->direct.n = 0;
    for (size_t k = 0; k < s->n; k++) {
        if (f->seg_cell[k] == SIZE_MAX) {
            const double a[3] = {s->ax[k], s->ay[k], s->az[k]}, b[3] = {s->bx[k], s->by[k], s->bz[k]};
            vortex_segs_add(&f->direct, a, b, s->gamma[k]);
        } else {
            f->seg_cell[k] = cell_of(&f->grid, 0.5 * (s->ax[k] + s->bx[k]), 0.5 * (s->ay[k] + s->by[k]),
                                     0.5 * (s->az[k] + s->bz[k]));
            f->count[f->seg_cell[k] + 1]++;
        }
    }
    f->src_cells = cell_ranges(f->count, cells, f->src_start);
    f->sorted.n = f->count[cells];
    for (size_t k = 0; k < s->n; k++) {
        if (f->seg_cell[k] != SIZE_MAX) {
            const size_t at = f->count[f->seg_cell[k]]++;
            f->sorted.ax[at] = s->ax[k];
            f->sorted.ay[at] = s->ay[k];
            f->sorted.az[at] = s->az[k];
            f->sorted.bx[at] = s->bx[k];
            f->sorted.by[at] = s->by[k];
            f->sorted.bz[at] = s->bz[k];
            f->sorted.gamma[at] = s->gamma[k];
        }
    }
    for (size_t c = 0; c < f->src_cells; c++) {
        cell_moments(&f->sorted, f->src_start[c], f->src_start[c + 1], f->src + c * C_COUNT);
    }
    if (f->kernels.near != NULL) {
        keep_single(f);
    }
}

/* Bin the targets the same way; each target cell's centre and radius. */
static void bin_targets(vortex_far_t *f, size_t np, const double *px, const double *py, const double *pz)
{
    const size_t cells = f->grid.nx * f->grid.ny * f->grid.nz;
    memset(f->count, 0, (cells + 1) * sizeof *f->count);
    for (size_t i = 0; i < np; i++) {
        f->pt_cell[i] = cell_of(&f->grid, px[i], py[i], pz[i]);
        f->count[f->pt_cell[i] + 1]++;
    }
    f->tgt_cells = cell_ranges(f->count, cells, f->tgt_start);
    for (size_t i = 0; i < np; i++) {
        const size_t at = f->count[f->pt_cell[i]]++;
        f->pt_order[at] = i;
        f->tx[at] = px[i];
        f->ty[at] = py[i];
        f->tz[at] = pz[i];
    }
    for (size_t c = 0; c < f->tgt_cells; c++) {
        double *t = f->tgt + 4 * c;
        const size_t first = f->tgt_start[c], last = f->tgt_start[c + 1];
        t[0] = t[1] = t[2] = 0.0;
        for (size_t i = first; i < last; i++) {
            t[0] += f->tx[i];
            t[1] += f->ty[i];
            t[2] += f->tz[i];
        }
        const double inv = 1.0 / (double)(last - first);
        t[0] *= inv;
        t[1] *= inv;
        t[2] *= inv;
        double r2 = 0.0;
        for (size_t i = first; i < last; i++) {
            const double dx = f->tx[i] - t[0], dy = f->ty[i] - t[1], dz = f->tz[i] - t[2];
            r2 = fmax(r2, dx * dx + dy * dy + dz * dz);
        }
        t[3] = sqrt(r2);
    }
}

/* The segments [first, last) of the sorted set, as a set of their own (no copy). */
static vortex_segs_t sorted_range(const vortex_segs_t *s, size_t first, size_t last)
{
    return (vortex_segs_t){last - first, last - first, s->ax + first, s->ay + first, s->az + first,
                           s->bx + first, s->by + first, s->bz + first, s->gamma + first};
}

/* Source cell sc's segments at a block's m points, one by one, added to (bu, bv, bw). */
static void sum_near(const vortex_far_t *f, size_t sc, size_t m, const double *qx, const double *qy,
                     const double *qz, double core2, double *bu, double *bv, double *bw)
{
    const size_t first = f->src_start[sc], last = f->src_start[sc + 1];
    if (f->kernels.near != NULL) {
        f->kernels.near(f->near, seg_room(f->max_segs), f->src + sc * C_COUNT, first, last, m, qx, qy, qz, core2,
                        bu, bv, bw);
        return;
    }
    const vortex_segs_t near = sorted_range(&f->sorted, first, last);
    vortex_sweep_block(&near, m, qx, qy, qz, core2, bu, bv, bw);
}

int vortex_far_induce(vortex_far_t *f, const vortex_segs_t *s, size_t np, const double *px, const double *py,
                      const double *pz, double core2, double *u, double *v, double *w)
{
    if (s->n > f->max_segs || np > f->max_points) {
        return -1;
    }
    f->direct_evals = f->expansions = 0;
    if (np == 0 || s->n == 0) {
        return 0;
    }
    f->kernels = far_kernels(vortex_kernel_name());
    if (!f->single_allowed) {
        f->kernels.near = NULL;
    }
    lay_grid(f, s, np, px, py, pz);
    bin_segments(f, s);
    bin_targets(f, np, px, py, pz);
    size_t direct = 0, expansions = 0;
    const double inv_theta = 1.0 / f->theta;
    _Pragma("omp parallel for schedule(dynamic, 1) reduction(+ : direct, expansions)")
    for (size_t tc = 0; tc < f->tgt_cells; tc++) {
        const double *t = f->tgt + 4 * tc;
        const size_t last = f->tgt_start[tc + 1];
        for (size_t start = f->tgt_start[tc]; start < last; start += FAR_BLOCK) {
            const size_t m = (last - start < FAR_BLOCK) ? last - start : FAR_BLOCK;
            double qx[FAR_BLOCK] = {0}, qy[FAR_BLOCK] = {0}, qz[FAR_BLOCK] = {0};
            double bu[FAR_BLOCK] = {0}, bv[FAR_BLOCK] = {0}, bw[FAR_BLOCK] = {0};
            memcpy(qx, f->tx + start, m * sizeof(double));
            memcpy(qy, f->ty + start, m * sizeof(double));
            memcpy(qz, f->tz + start, m * sizeof(double));
            for (size_t sc = 0; sc < f->src_cells; sc++) {
                const double *e = f->src + sc * C_COUNT;
                const double dx = e[C_X] - t[0], dy = e[C_Y] - t[1], dz = e[C_Z] - t[2];
                const double gap = sqrt(dx * dx + dy * dy + dz * dz) - t[3];
                if (gap > e[C_R] * inv_theta) {
                    f->kernels.expansion(e, m, qx, qy, qz, bu, bv, bw);
                    expansions += m;
                } else {
                    sum_near(f, sc, m, qx, qy, qz, core2, bu, bv, bw);
                    direct += (f->src_start[sc + 1] - f->src_start[sc]) * m;
                }
            }
            vortex_sweep_block(&f->direct, m, qx, qy, qz, core2, bu, bv, bw);
            direct += f->direct.n * m;
            /* cppcheck-suppress knownConditionTrueFalse ; m >= 1: the loop runs only while start < last */
            for (size_t i = 0; i < m; i++) {
                const size_t k = f->pt_order[start + i];
                u[k] += bu[i];
                v[k] += bv[i];
                w[k] += bw[i];
            }
        }
    }
    f->direct_evals = direct;
    f->expansions = expansions;
    return 0;
}
