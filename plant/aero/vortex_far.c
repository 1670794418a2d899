#include "vortex_far.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define INV_4PI 0.079577471545947667884
#define FAR_MAX_CELLS 4096u /* a spread-out set grows the cells rather than the tables */
#define FAR_BLOCK 64u       /* targets swept together: they stay in L1 */
#define NEAR_ARRAYS 8u      /* a, b - a, |b - a|^2, gamma / 4 pi: near_single's copy of a segment */

/* One cell's expansion, laid out for the evaluation below. */
enum {
    C_X, C_Y, C_Z, C_R,      /* centre, radius */
    C_M0 = 4,                /* 3 */
    C_M1 = 7,                /* 9, [l][j] */
    C_E1 = 16,               /* 3 */
    C_T = 19,                /* 3: M2_ljj */
    C_N = 22,                /* 9, [i][k] */
    C_S = 31,                /* 18: M2_l.. symmetric, xx xy xz yy yz zz for each l */
    C_COUNT = 49
};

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
    float *near;            /* 8 * max_segs: the sorted segments in single precision (near_single) */
    bool single_allowed;    /* vortex_far_single; true after create */
    bool single;            /* the near cells are summed in single precision (the AVX2 and AVX-512 kernels) */
    bool single_avx512;     /* ... with AVX-512VL's estimates */
    size_t *pt_cell, *pt_order; /* max_points */
    double *tx, *ty, *tz;   /* the targets, cell by cell */
    size_t direct_evals, expansions;
};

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
    const size_t segs = (max_segs > 0) ? max_segs : 1, pts = (max_points > 0) ? max_points : 1;
    f->seg_cell = malloc(segs * sizeof *f->seg_cell);
    f->count = malloc((FAR_MAX_CELLS + 1) * sizeof *f->count);
    f->src_start = malloc((FAR_MAX_CELLS + 1) * sizeof *f->src_start);
    f->src = malloc((size_t)FAR_MAX_CELLS * C_COUNT * sizeof *f->src);
    f->tgt_start = malloc((FAR_MAX_CELLS + 1) * sizeof *f->tgt_start);
    f->tgt = malloc((size_t)FAR_MAX_CELLS * 4 * sizeof *f->tgt);
    f->pt_cell = malloc(pts * sizeof *f->pt_cell);
    f->pt_order = malloc(pts * sizeof *f->pt_order);
    f->tx = malloc(3 * pts * sizeof *f->tx);
    f->near = malloc(NEAR_ARRAYS * segs * sizeof *f->near);
    if (f->near == NULL || f->seg_cell == NULL || f->count == NULL || f->src_start == NULL || f->src == NULL || f->tgt_start == NULL ||
        f->tgt == NULL || f->pt_cell == NULL || f->pt_order == NULL || f->tx == NULL ||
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
 * a, direction r0 = b - a, |r0|^2 and gamma / 4 pi, each array max_segs long.
 */
static void keep_single(vortex_far_t *f)
{
    const size_t cap = (f->max_segs > 0) ? f->max_segs : 1;
    float *ax = f->near, *ay = ax + cap, *az = ay + cap, *rx = az + cap, *ry = rx + cap, *rz = ry + cap;
    float *r0sq = rz + cap, *g = r0sq + cap;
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
    if (f->single) {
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

/*
 * Add cell e's expansion (header) at m points.  The body is compiled once for any x86-64 and once for
 * AVX2 + FMA (the same expression, four points a vector); the AVX-512 kernel below forms it without
 * the divider.  vortex_kernel_name() picks, as it does for the segments.
 */
#define FAR_EXPANSION_BODY                                                                                   \
    const double *m0 = e + C_M0, *m1 = e + C_M1, *e1 = e + C_E1, *t = e + C_T, *nn = e + C_N;               \
    const double *sx = e + C_S, *sy = e + C_S + 6, *sz = e + C_S + 12;                                      \
    _Pragma("omp simd")                                                                                     \
    for (size_t i = 0; i < m; i++) {                                                                        \
        const double rx = qx[i] - e[C_X], ry = qy[i] - e[C_Y], rz = qz[i] - e[C_Z];                         \
        const double r2 = rx * rx + ry * ry + rz * rz;                                                      \
        const double inv_r2 = 1.0 / r2, inv_r3 = inv_r2 / sqrt(r2), inv_r5 = inv_r3 * inv_r2;               \
        const double xx = rx * rx, xy = rx * ry, xz = rx * rz, yy = ry * ry, yz = ry * rz, zz = rz * rz;    \
        const double ax = m1[0] * rx + m1[1] * ry + m1[2] * rz;                                             \
        const double ay = m1[3] * rx + m1[4] * ry + m1[5] * rz;                                             \
        const double az = m1[6] * rx + m1[7] * ry + m1[8] * rz;                                             \
        const double dx = sx[0] * xx + 2.0 * (sx[1] * xy + sx[2] * xz + sx[4] * yz) + sx[3] * yy + sx[5] * zz; \
        const double dy = sy[0] * xx + 2.0 * (sy[1] * xy + sy[2] * xz + sy[4] * yz) + sy[3] * yy + sy[5] * zz; \
        const double dz = sz[0] * xx + 2.0 * (sz[1] * xy + sz[2] * xz + sz[4] * yz) + sz[3] * yy + sz[5] * zz; \
        const double px_ = m0[0] + 3.0 * ax * inv_r2, py_ = m0[1] + 3.0 * ay * inv_r2;                      \
        const double pz_ = m0[2] + 3.0 * az * inv_r2;                                                       \
        const double qx_ = 7.5 * dx * inv_r2 - 1.5 * t[0], qy_ = 7.5 * dy * inv_r2 - 1.5 * t[1];            \
        const double qz_ = 7.5 * dz * inv_r2 - 1.5 * t[2];                                                  \
        const double nrx = nn[0] * rx + nn[1] * ry + nn[2] * rz;                                            \
        const double nry = nn[3] * rx + nn[4] * ry + nn[5] * rz;                                            \
        const double nrz = nn[6] * rx + nn[7] * ry + nn[8] * rz;                                            \
        bu[i] += INV_4PI * ((py_ * rz - pz_ * ry - e1[0]) * inv_r3 + (qy_ * rz - qz_ * ry - 3.0 * nrx) * inv_r5); \
        bv[i] += INV_4PI * ((pz_ * rx - px_ * rz - e1[1]) * inv_r3 + (qz_ * rx - qx_ * rz - 3.0 * nry) * inv_r5); \
        bw[i] += INV_4PI * ((px_ * ry - py_ * rx - e1[2]) * inv_r3 + (qx_ * ry - qy_ * rx - 3.0 * nrz) * inv_r5); \
    }

typedef void (*expansion_fn)(const double *restrict e, size_t m, const double *restrict qx,
                             const double *restrict qy, const double *restrict qz, double *restrict bu,
                             double *restrict bv, double *restrict bw);

static void expansion_portable(const double *restrict e, size_t m, const double *restrict qx,
                               const double *restrict qy, const double *restrict qz, double *restrict bu,
                               double *restrict bv, double *restrict bw)
{
    FAR_EXPANSION_BODY
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define FAR_HAVE_X86 1
__attribute__((target("avx2,fma"))) static void expansion_avx2(const double *restrict e, size_t m,
                                                            const double *restrict qx, const double *restrict qy,
                                                            const double *restrict qz, double *restrict bu,
                                                            double *restrict bv, double *restrict bw)
{
    FAR_EXPANSION_BODY
}

#define FAR_AVX512_TARGET __attribute__((target("avx2,fma,avx512f,avx512vl")))

/* b c + d f + g h */
FAR_AVX512_TARGET static inline __m256d dot3(__m256d b, __m256d c, __m256d d, __m256d f, __m256d g, __m256d h)
{
    return _mm256_fmadd_pd(b, c, _mm256_fmadd_pd(d, f, _mm256_mul_pd(g, h)));
}

/* Row l of a 3x3 matrix (row-major, broadcast) times (rx, ry, rz). */
FAR_AVX512_TARGET static inline __m256d row_times(const double *a, __m256d rx, __m256d ry, __m256d rz)
{
    return dot3(_mm256_set1_pd(a[0]), rx, _mm256_set1_pd(a[1]), ry, _mm256_set1_pd(a[2]), rz);
}

/* sym . (xx, 2xy, 2xz, yy, 2yz, zz): one component of M2_ljk R_j R_k. */
FAR_AVX512_TARGET static inline __m256d quad_form(const double *sym, __m256d xx, __m256d xy2, __m256d xz2,
                                                  __m256d yy, __m256d yz2, __m256d zz)
{
    return _mm256_fmadd_pd(_mm256_set1_pd(sym[0]), xx,
                           _mm256_fmadd_pd(_mm256_set1_pd(sym[1]), xy2,
                                           _mm256_fmadd_pd(_mm256_set1_pd(sym[2]), xz2,
                                                           dot3(_mm256_set1_pd(sym[3]), yy, _mm256_set1_pd(sym[4]),
                                                                yz2, _mm256_set1_pd(sym[5]), zz))));
}

/*
 * FAR_EXPANSION_BODY four points a vector with 1/|R| from AVX-512VL's 14-bit estimate refined by two
 * Newton steps (to the rounding: 2^-14 squared twice) and its powers by products: the divider and the
 * square root were most of the body's time.
 */
FAR_AVX512_TARGET static void expansion_avx512(const double *restrict e, size_t m, const double *restrict qx,
                                               const double *restrict qy, const double *restrict qz,
                                               double *restrict bu, double *restrict bv, double *restrict bw)
{
    const __m256d cx = _mm256_set1_pd(e[C_X]), cy = _mm256_set1_pd(e[C_Y]), cz = _mm256_set1_pd(e[C_Z]);
    const __m256d half = _mm256_set1_pd(0.5), three_halves = _mm256_set1_pd(1.5), two = _mm256_set1_pd(2.0);
    const __m256d three = _mm256_set1_pd(3.0), fifteen_halves = _mm256_set1_pd(7.5), k = _mm256_set1_pd(INV_4PI);
    const __m256d tx = _mm256_set1_pd(1.5 * e[C_T]), ty = _mm256_set1_pd(1.5 * e[C_T + 1]);
    const __m256d tz = _mm256_set1_pd(1.5 * e[C_T + 2]);
    const __m256d e1x = _mm256_set1_pd(e[C_E1]), e1y = _mm256_set1_pd(e[C_E1 + 1]), e1z = _mm256_set1_pd(e[C_E1 + 2]);
    const __m256d m0x = _mm256_set1_pd(e[C_M0]), m0y = _mm256_set1_pd(e[C_M0 + 1]), m0z = _mm256_set1_pd(e[C_M0 + 2]);
    const size_t lanes = (m + 3u) & ~(size_t)3u; /* padding points: values the caller drops */
    for (size_t i = 0; i < lanes; i += 4) {
        const __m256d rx = _mm256_sub_pd(_mm256_loadu_pd(qx + i), cx);
        const __m256d ry = _mm256_sub_pd(_mm256_loadu_pd(qy + i), cy);
        const __m256d rz = _mm256_sub_pd(_mm256_loadu_pd(qz + i), cz);
        const __m256d r2 = dot3(rx, rx, ry, ry, rz, rz);
        const __m256d half_r2 = _mm256_mul_pd(half, r2);
        __m256d y = _mm256_rsqrt14_pd(r2);
        y = _mm256_mul_pd(y, _mm256_fnmadd_pd(half_r2, _mm256_mul_pd(y, y), three_halves));
        y = _mm256_mul_pd(y, _mm256_fnmadd_pd(half_r2, _mm256_mul_pd(y, y), three_halves));
        const __m256d inv_r2 = _mm256_mul_pd(y, y), inv_r3 = _mm256_mul_pd(inv_r2, y);
        const __m256d inv_r5 = _mm256_mul_pd(inv_r3, inv_r2);
        const __m256d xx = _mm256_mul_pd(rx, rx), yy = _mm256_mul_pd(ry, ry), zz = _mm256_mul_pd(rz, rz);
        const __m256d xy2 = _mm256_mul_pd(two, _mm256_mul_pd(rx, ry)), xz2 = _mm256_mul_pd(two, _mm256_mul_pd(rx, rz));
        const __m256d yz2 = _mm256_mul_pd(two, _mm256_mul_pd(ry, rz));
        const __m256d s3 = _mm256_mul_pd(three, inv_r2), s75 = _mm256_mul_pd(fifteen_halves, inv_r2);
        const __m256d px = _mm256_fmadd_pd(s3, row_times(e + C_M1, rx, ry, rz), m0x);
        const __m256d py = _mm256_fmadd_pd(s3, row_times(e + C_M1 + 3, rx, ry, rz), m0y);
        const __m256d pz = _mm256_fmadd_pd(s3, row_times(e + C_M1 + 6, rx, ry, rz), m0z);
        const __m256d sx = _mm256_fmsub_pd(s75, quad_form(e + C_S, xx, xy2, xz2, yy, yz2, zz), tx);
        const __m256d sy = _mm256_fmsub_pd(s75, quad_form(e + C_S + 6, xx, xy2, xz2, yy, yz2, zz), ty);
        const __m256d sz = _mm256_fmsub_pd(s75, quad_form(e + C_S + 12, xx, xy2, xz2, yy, yz2, zz), tz);
        const __m256d nrx = _mm256_mul_pd(three, row_times(e + C_N, rx, ry, rz));
        const __m256d nry = _mm256_mul_pd(three, row_times(e + C_N + 3, rx, ry, rz));
        const __m256d nrz = _mm256_mul_pd(three, row_times(e + C_N + 6, rx, ry, rz));
        const __m256d fu = _mm256_fmadd_pd(_mm256_sub_pd(_mm256_fmsub_pd(py, rz, _mm256_mul_pd(pz, ry)), e1x), inv_r3,
                                           _mm256_mul_pd(_mm256_sub_pd(_mm256_fmsub_pd(sy, rz, _mm256_mul_pd(sz, ry)), nrx), inv_r5));
        const __m256d fv = _mm256_fmadd_pd(_mm256_sub_pd(_mm256_fmsub_pd(pz, rx, _mm256_mul_pd(px, rz)), e1y), inv_r3,
                                           _mm256_mul_pd(_mm256_sub_pd(_mm256_fmsub_pd(sz, rx, _mm256_mul_pd(sx, rz)), nry), inv_r5));
        const __m256d fw = _mm256_fmadd_pd(_mm256_sub_pd(_mm256_fmsub_pd(px, ry, _mm256_mul_pd(py, rx)), e1z), inv_r3,
                                           _mm256_mul_pd(_mm256_sub_pd(_mm256_fmsub_pd(sx, ry, _mm256_mul_pd(sy, rx)), nrz), inv_r5));
        _mm256_storeu_pd(bu + i, _mm256_fmadd_pd(k, fu, _mm256_loadu_pd(bu + i)));
        _mm256_storeu_pd(bv + i, _mm256_fmadd_pd(k, fv, _mm256_loadu_pd(bv + i)));
        _mm256_storeu_pd(bw + i, _mm256_fmadd_pd(k, fw, _mm256_loadu_pd(bw + i)));
    }
}

/*
 * The segments [first, last) of source cell e (keep_single's copies) at the m points of a block, in
 * single precision, eight points a vector, added to (bu, bv, bw) once the cell is summed: the sum of
 * one cell's few tens of terms is the only one kept in single precision.  RSQRT and RCP are 1/sqrt
 * and the reciprocal to single precision's rounding.  A point on an end point (a wake node on its own
 * edges) gives 0, as in double: both are the same doubles rounded.
 */
#define NEAR_SINGLE_BODY(RSQRT, RCP)                                                                        \
    const size_t cap = (f->max_segs > 0) ? f->max_segs : 1;                                                 \
    const float *ax = f->near, *ay = ax + cap, *az = ay + cap, *rx = az + cap, *ry = rx + cap, *rz = ry + cap; \
    const float *r0sq = rz + cap, *g = r0sq + cap;                                                          \
    const size_t lanes = (m + 7u) & ~(size_t)7u; /* the block's arrays hold FAR_BLOCK, a multiple of 8 */  \
    float px[FAR_BLOCK], py[FAR_BLOCK], pz[FAR_BLOCK];                                                      \
    float su[FAR_BLOCK] = {0}, sv[FAR_BLOCK] = {0}, sw[FAR_BLOCK] = {0};                                    \
    for (size_t i = 0; i < lanes; i++) {                                                                    \
        px[i] = (float)(qx[i] - e[C_X]);                                                                    \
        py[i] = (float)(qy[i] - e[C_Y]);                                                                    \
        pz[i] = (float)(qz[i] - e[C_Z]);                                                                    \
    }                                                                                                       \
    const __m256 zero = _mm256_setzero_ps();                                                                \
    const float core2f = (float)core2;                                                                      \
    for (size_t k = first; k < last; k++) {                                                                 \
        const __m256 sax = _mm256_set1_ps(ax[k]), say = _mm256_set1_ps(ay[k]), saz = _mm256_set1_ps(az[k]); \
        const __m256 r0x = _mm256_set1_ps(rx[k]), r0y = _mm256_set1_ps(ry[k]), r0z = _mm256_set1_ps(rz[k]); \
        const __m256 r0s = _mm256_set1_ps(r0sq[k]), eps = _mm256_set1_ps(core2f * r0sq[k]);                 \
        const __m256 gk = _mm256_set1_ps(g[k]);                                                             \
        for (size_t i = 0; i < lanes; i += 8) {                                                             \
            const __m256 r1x = _mm256_sub_ps(_mm256_loadu_ps(px + i), sax);                                 \
            const __m256 r1y = _mm256_sub_ps(_mm256_loadu_ps(py + i), say);                                 \
            const __m256 r1z = _mm256_sub_ps(_mm256_loadu_ps(pz + i), saz);                                 \
            const __m256 r2x = _mm256_sub_ps(r1x, r0x), r2y = _mm256_sub_ps(r1y, r0y);                      \
            const __m256 r2z = _mm256_sub_ps(r1z, r0z);                                                     \
            const __m256 cx = _mm256_fmsub_ps(r1y, r2z, _mm256_mul_ps(r1z, r2y));                           \
            const __m256 cy = _mm256_fmsub_ps(r1z, r2x, _mm256_mul_ps(r1x, r2z));                           \
            const __m256 cz = _mm256_fmsub_ps(r1x, r2y, _mm256_mul_ps(r1y, r2x));                           \
            const __m256 c2 = _mm256_fmadd_ps(cx, cx, _mm256_fmadd_ps(cy, cy, _mm256_mul_ps(cz, cz)));      \
            const __m256 r1s = _mm256_fmadd_ps(r1x, r1x, _mm256_fmadd_ps(r1y, r1y, _mm256_mul_ps(r1z, r1z))); \
            const __m256 r2s = _mm256_fmadd_ps(r2x, r2x, _mm256_fmadd_ps(r2y, r2y, _mm256_mul_ps(r2z, r2z))); \
            const __m256 d1 = _mm256_fmadd_ps(r0x, r1x, _mm256_fmadd_ps(r0y, r1y, _mm256_mul_ps(r0z, r1z))); \
            const __m256 den = _mm256_add_ps(c2, eps);                                                      \
            const __m256 ok = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(r1s, zero, _CMP_GT_OQ),             \
                                                          _mm256_cmp_ps(r2s, zero, _CMP_GT_OQ)),            \
                                            _mm256_cmp_ps(den, zero, _CMP_GT_OQ));                          \
            const __m256 dot = _mm256_fmsub_ps(d1, RSQRT(r1s), _mm256_mul_ps(_mm256_sub_ps(d1, r0s), RSQRT(r2s))); \
            /* a masked lane's 0 * inf or NaN becomes 0 */                                                  \
            const __m256 kk = _mm256_and_ps(ok, _mm256_mul_ps(_mm256_mul_ps(gk, dot), RCP(den)));           \
            _mm256_storeu_ps(su + i, _mm256_fmadd_ps(kk, cx, _mm256_loadu_ps(su + i)));                     \
            _mm256_storeu_ps(sv + i, _mm256_fmadd_ps(kk, cy, _mm256_loadu_ps(sv + i)));                     \
            _mm256_storeu_ps(sw + i, _mm256_fmadd_ps(kk, cz, _mm256_loadu_ps(sw + i)));                     \
        }                                                                                                   \
    }                                                                                                       \
    for (size_t i = 0; i < m; i++) {                                                                        \
        bu[i] += (double)su[i];                                                                             \
        bv[i] += (double)sv[i];                                                                             \
        bw[i] += (double)sw[i];                                                                             \
    }

#define FAR_AVX2_TARGET __attribute__((target("avx2,fma")))

/* One Newton step for 1/sqrt(x) from y: the relative error e becomes 1.5 e^2. */
FAR_AVX2_TARGET static inline __m256 rsqrt_step(__m256 x, __m256 y)
{
    return _mm256_mul_ps(y, _mm256_fnmadd_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), x), _mm256_mul_ps(y, y),
                                             _mm256_set1_ps(1.5f)));
}

/* One Newton step for 1/x from r: e becomes e^2. */
FAR_AVX2_TARGET static inline __m256 rcp_step(__m256 x, __m256 r)
{
    return _mm256_mul_ps(r, _mm256_fnmadd_ps(x, r, _mm256_set1_ps(2.0f)));
}

/* AVX's 12-bit estimates: two steps for 1/sqrt (one leaves 2e-7, which dot's cancellation between its two
 * terms magnifies tens of times), one for the reciprocal. */
FAR_AVX2_TARGET static inline __m256 rsqrt_avx2(__m256 x)
{
    return rsqrt_step(x, rsqrt_step(x, _mm256_rsqrt_ps(x)));
}

FAR_AVX2_TARGET static inline __m256 rcp_avx2(__m256 x)
{
    return rcp_step(x, _mm256_rcp_ps(x));
}

/* AVX-512VL's 14-bit estimates: one step each reaches single precision's rounding. */
FAR_AVX512_TARGET static inline __m256 rsqrt_avx512(__m256 x)
{
    return rsqrt_step(x, _mm256_rsqrt14_ps(x));
}

FAR_AVX512_TARGET static inline __m256 rcp_avx512(__m256 x)
{
    return rcp_step(x, _mm256_rcp14_ps(x));
}

typedef void (*near_fn)(const vortex_far_t *f, const double *e, size_t first, size_t last, size_t m,
                        const double *restrict qx, const double *restrict qy, const double *restrict qz,
                        double core2, double *restrict bu, double *restrict bv, double *restrict bw);

FAR_AVX2_TARGET static void near_single_avx2(const vortex_far_t *f, const double *e, size_t first, size_t last,
                                             size_t m, const double *restrict qx, const double *restrict qy,
                                             const double *restrict qz, double core2, double *restrict bu,
                                             double *restrict bv, double *restrict bw)
{
    NEAR_SINGLE_BODY(rsqrt_avx2, rcp_avx2)
}

FAR_AVX512_TARGET static void near_single_avx512(const vortex_far_t *f, const double *e, size_t first,
                                                 size_t last, size_t m, const double *restrict qx,
                                                 const double *restrict qy, const double *restrict qz,
                                                 double core2, double *restrict bu, double *restrict bv,
                                                 double *restrict bw)
{
    NEAR_SINGLE_BODY(rsqrt_avx512, rcp_avx512)
}
#endif

/* The expansion kernel of the Biot-Savart kernel vortex_induce runs (vortex_kernel_name()). */
static expansion_fn expansion_kernel(void)
{
    const char *name = vortex_kernel_name();
#ifdef FAR_HAVE_X86
    if (strcmp(name, "avx512") == 0) {
        return expansion_avx512;
    }
    if (strcmp(name, "avx2") == 0) {
        return expansion_avx2;
    }
#endif
    (void)name;
    return expansion_portable;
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
#ifdef FAR_HAVE_X86
    if (f->single) {
        const near_fn near = f->single_avx512 ? near_single_avx512 : near_single_avx2;
        near(f, f->src + sc * C_COUNT, first, last, m, qx, qy, qz, core2, bu, bv, bw);
        return;
    }
#endif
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
    f->single_avx512 = (strcmp(vortex_kernel_name(), "avx512") == 0);
    f->single = f->single_allowed && (f->single_avx512 || strcmp(vortex_kernel_name(), "avx2") == 0);
    lay_grid(f, s, np, px, py, pz);
    bin_segments(f, s);
    bin_targets(f, np, px, py, pz);
    size_t direct = 0, expansions = 0;
    const double inv_theta = 1.0 / f->theta;
    const expansion_fn add_expansion = expansion_kernel();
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
                    add_expansion(e, m, qx, qy, qz, bu, bv, bw);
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
