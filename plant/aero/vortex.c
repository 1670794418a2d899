#include "vortex.h"

#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define INV_4PI 0.079577471545947667884

/* One block for all seven arrays: all-or-nothing, one free. */
int vortex_segs_init(vortex_segs_t *s, size_t cap)
{
    const size_t m = (cap > 0) ? cap : 1;
    double *block = malloc(7 * m * sizeof *block);
    memset(s, 0, sizeof *s);
    if (block == NULL) {
        return -1;
    }
    double **arrays[7] = {&s->ax, &s->ay, &s->az, &s->bx, &s->by, &s->bz, &s->gamma};
    for (size_t k = 0; k < 7; k++) {
        *arrays[k] = block + k * m;
    }
    s->cap = cap;
    return 0;
}

void vortex_segs_free(vortex_segs_t *s)
{
    free(s->ax);
    s->ax = s->ay = s->az = s->bx = s->by = s->bz = s->gamma = NULL;
    s->n = s->cap = 0;
}

void vortex_segs_add(vortex_segs_t *s, const double a[3], const double b[3], double gamma)
{
    const size_t k = s->n++;
    s->ax[k] = a[0];
    s->ay[k] = a[1];
    s->az[k] = a[2];
    s->bx[k] = b[0];
    s->by[k] = b[1];
    s->bz[k] = b[2];
    s->gamma[k] = gamma;
}

/* One evaluation: two square roots and one divide, no branch (a point on an
 * end point or a degenerate segment selects 0), so loops over points vectorise. */
static inline void kernel(double ax, double ay, double az, double bx, double by, double bz, double gamma,
                          double px, double py, double pz, double core2, double *u, double *v, double *w)
{
    const double r1x = px - ax, r1y = py - ay, r1z = pz - az;
    const double r2x = px - bx, r2y = py - by, r2z = pz - bz;
    const double r0x = bx - ax, r0y = by - ay, r0z = bz - az;
    const double cx = r1y * r2z - r1z * r2y;
    const double cy = r1z * r2x - r1x * r2z;
    const double cz = r1x * r2y - r1y * r2x;
    const double c2 = cx * cx + cy * cy + cz * cz;
    const double r1n = sqrt(r1x * r1x + r1y * r1y + r1z * r1z);
    const double r2n = sqrt(r2x * r2x + r2y * r2y + r2z * r2z);
    const double r0sq = r0x * r0x + r0y * r0y + r0z * r0z;
    const double denom = r1n * r2n * (c2 + core2 * r0sq);
    const double d1 = r0x * r1x + r0y * r1y + r0z * r1z;
    const double dot = d1 * r2n - (d1 - r0sq) * r1n; /* r0.r2 = r0.r1 - |r0|^2, since r2 = r1 - r0 */
    const double safe = (denom > 0.0) ? denom : 1.0; /* selects, not branches: the divide never faults */
    const double k = (denom > 0.0) ? INV_4PI * gamma * dot / safe : 0.0;
    *u += k * cx;
    *v += k * cy;
    *w += k * cz;
}

void vortex_segment_velocity(const double a[3], const double b[3], double gamma, const double p[3],
                             double core2, double v[3])
{
    v[0] = v[1] = v[2] = 0.0;
    kernel(a[0], a[1], a[2], b[0], b[1], b[2], gamma, p[0], p[1], p[2], core2, &v[0], &v[1], &v[2]);
}

/*
 * Points go in blocks that stay in L1 while every segment sweeps over them;
 * the inner loop runs over points (no reduction), which the compiler
 * vectorises without reassociating anything, so every build gives the same
 * sums in the same order.  Each thread takes an equal share of the points
 * (in whole vectors of 4): with blocks handed out one at a time, the wake's
 * 1,326 nodes made 21 blocks for 2 threads and one thread idled for a
 * twenty-first of the step.
 */
#define VORTEX_BLOCK 64

/*
 * Below this many segment-point evaluations (about 20 us of work) a sweep
 * runs on the calling thread alone: a team's start and join cost more than
 * the work, and on a loaded machine, where a team member waits for a core,
 * a scheduler's quantum (the linearisation's re-solves, a few segments at
 * a time, ran 100 times slower with a second process on the cores).  Each
 * point's sum is one thread's in either case, in the same order: the same
 * bits.
 */
#define VORTEX_PARALLEL_MIN 16384

/* This thread's share [first, last) of np points. */
static void vortex_share(size_t np, size_t *first, size_t *last)
{
#ifdef _OPENMP
    const size_t threads = (size_t)omp_get_num_threads(), t = (size_t)omp_get_thread_num();
#else
    const size_t threads = 1, t = 0;
#endif
    const size_t share = ((np + threads - 1) / threads + 3) & ~(size_t)3;
    *first = (t * share < np) ? t * share : np;
    *last = (*first + share < np) ? *first + share : np;
}

/* One block's points (qx.., zero-padded to a whole vector) swept by every segment into bu.. */
typedef void (*sweep_fn)(const vortex_segs_t *s, size_t m, const double *restrict qx, const double *restrict qy,
                         const double *restrict qz, double core2, double *restrict bu, double *restrict bv,
                         double *restrict bw);

static void induce_blocks(sweep_fn sweep, const vortex_segs_t *s, size_t np, const double *restrict px,
                          const double *restrict py, const double *restrict pz, double core2, double *restrict u,
                          double *restrict v, double *restrict w)
{
    _Pragma("omp parallel if (np * s->n >= VORTEX_PARALLEL_MIN)")
    {
        size_t first = 0, last = np;
        vortex_share(np, &first, &last);
        for (size_t start = first; start < last; start += VORTEX_BLOCK) {
            const size_t m = (start + VORTEX_BLOCK < last) ? VORTEX_BLOCK : last - start;
            double qx[VORTEX_BLOCK] = {0}, qy[VORTEX_BLOCK] = {0}, qz[VORTEX_BLOCK] = {0};
            double bu[VORTEX_BLOCK] = {0}, bv[VORTEX_BLOCK] = {0}, bw[VORTEX_BLOCK] = {0};
            memcpy(qx, px + start, m * sizeof(double));
            memcpy(qy, py + start, m * sizeof(double));
            memcpy(qz, pz + start, m * sizeof(double));
            sweep(s, m, qx, qy, qz, core2, bu, bv, bw);
            for (size_t i = 0; i < m; i++) {
                u[start + i] += bu[i];
                v[start + i] += bv[i];
                w[start + i] += bw[i];
            }
        }
    }
}

#define VORTEX_SWEEP_BODY                                                                                    \
    for (size_t k = 0; k < s->n; k++) {                                                                    \
        const double ax = s->ax[k], ay = s->ay[k], az = s->az[k];                                          \
        const double sbx = s->bx[k], sby = s->by[k], sbz = s->bz[k], g = s->gamma[k];                     \
        _Pragma("omp simd")                                                                                \
        for (size_t i = 0; i < m; i++) {                                                                   \
            kernel(ax, ay, az, sbx, sby, sbz, g, qx[i], qy[i], qz[i], core2, &bu[i], &bv[i], &bw[i]);      \
        }                                                                                                  \
    }

static void sweep_portable(const vortex_segs_t *s, size_t m, const double *restrict qx, const double *restrict qy,
                           const double *restrict qz, double core2, double *restrict bu, double *restrict bv,
                           double *restrict bw)
{
    VORTEX_SWEEP_BODY
}

#if defined(__x86_64__) && defined(__GNUC__)
#define VORTEX_HAVE_AVX2 1
__attribute__((target("avx2,fma"))) static void sweep_avx2(const vortex_segs_t *s, size_t m,
                                                        const double *restrict qx, const double *restrict qy,
                                                        const double *restrict qz, double core2,
                                                        double *restrict bu, double *restrict bv,
                                                        double *restrict bw)
{
    VORTEX_SWEEP_BODY
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VORTEX_HAVE_AVX512 1
/*
 * The same sum with the two square roots and the divide off the divider:
 * AVX-512VL's 14-bit estimates on 256-bit vectors, refined by Newton steps
 * (two for 1/sqrt, one for the reciprocal: each step squares the relative
 * error, so 2^-14 becomes ~1e-17 and ~4e-9).  The divider was the limit:
 * without it the loop ran twice as fast.  Written as
 *     k = gamma / 4 pi  (d1 / |r1| - d2 / |r2|) / (|r1 x r2|^2 + core2 |r0|^2),
 * the same expression as kernel() divided through by |r1| |r2|.  A point on
 * an end point or a degenerate segment gives 0, selected by mask.
 * test_uvlm holds it to the portable kernel within 1e-6 pointwise.
 */
#define VORTEX_AVX512_TARGET __attribute__((target("avx2,fma,avx512f,avx512vl")))

VORTEX_AVX512_TARGET static inline __m256d rsqrt_refined(__m256d x)
{
    const __m256d half_x = _mm256_mul_pd(_mm256_set1_pd(0.5), x), three_halves = _mm256_set1_pd(1.5);
    __m256d y = _mm256_rsqrt14_pd(x);
    y = _mm256_mul_pd(y, _mm256_fnmadd_pd(half_x, _mm256_mul_pd(y, y), three_halves));
    y = _mm256_mul_pd(y, _mm256_fnmadd_pd(half_x, _mm256_mul_pd(y, y), three_halves));
    return y;
}

VORTEX_AVX512_TARGET static inline __m256d rcp_refined(__m256d d)
{
    const __m256d r = _mm256_rcp14_pd(d);
    return _mm256_mul_pd(r, _mm256_fnmadd_pd(d, r, _mm256_set1_pd(2.0)));
}

/* Segment k of s broadcast to four lanes: its start a, r0 = b - a, |r0|^2 and core2 |r0|^2. */
typedef struct {
    __m256d ax, ay, az, r0x, r0y, r0z, r0sq, eps;
} segment_lanes_t;

VORTEX_AVX512_TARGET static inline segment_lanes_t segment_lanes(const vortex_segs_t *s, size_t k, double core2)
{
    const double r0x = s->bx[k] - s->ax[k], r0y = s->by[k] - s->ay[k], r0z = s->bz[k] - s->az[k];
    const double r0sq = r0x * r0x + r0y * r0y + r0z * r0z;
    return (segment_lanes_t){_mm256_set1_pd(s->ax[k]), _mm256_set1_pd(s->ay[k]), _mm256_set1_pd(s->az[k]),
                             _mm256_set1_pd(r0x),      _mm256_set1_pd(r0y),      _mm256_set1_pd(r0z),
                             _mm256_set1_pd(r0sq),     _mm256_set1_pd(core2 * r0sq)};
}

/*
 * kernel() of segment g at four points p, written as above: r1 x r2 into (cx, cy, cz) and the returned
 * factor scale * (d1 / |r1| - d2 / |r2|) / (|r1 x r2|^2 + core2 |r0|^2), 0 where kernel() gives 0.  The
 * reciprocal is refined once (4e-9: the sweeps) or, with twice, to the rounding (the influence matrix).
 */
VORTEX_AVX512_TARGET static inline __m256d segment4(const segment_lanes_t *g, __m256d px, __m256d py, __m256d pz,
                                                    __m256d scale, bool twice, __m256d *cx, __m256d *cy,
                                                    __m256d *cz)
{
    const __m256d ax = g->ax, ay = g->ay, az = g->az, r0x = g->r0x, r0y = g->r0y, r0z = g->r0z;
    const __m256d r0sq = g->r0sq, eps = g->eps;
    const __m256d zero = _mm256_setzero_pd();
    const __m256d r1x = _mm256_sub_pd(px, ax), r1y = _mm256_sub_pd(py, ay), r1z = _mm256_sub_pd(pz, az);
    const __m256d r2x = _mm256_sub_pd(r1x, r0x), r2y = _mm256_sub_pd(r1y, r0y), r2z = _mm256_sub_pd(r1z, r0z);
    *cx = _mm256_fmsub_pd(r1y, r2z, _mm256_mul_pd(r1z, r2y));
    *cy = _mm256_fmsub_pd(r1z, r2x, _mm256_mul_pd(r1x, r2z));
    *cz = _mm256_fmsub_pd(r1x, r2y, _mm256_mul_pd(r1y, r2x));
    const __m256d c2 = _mm256_fmadd_pd(*cx, *cx, _mm256_fmadd_pd(*cy, *cy, _mm256_mul_pd(*cz, *cz)));
    const __m256d r1s = _mm256_fmadd_pd(r1x, r1x, _mm256_fmadd_pd(r1y, r1y, _mm256_mul_pd(r1z, r1z)));
    const __m256d r2s = _mm256_fmadd_pd(r2x, r2x, _mm256_fmadd_pd(r2y, r2y, _mm256_mul_pd(r2z, r2z)));
    const __m256d d1 = _mm256_fmadd_pd(r0x, r1x, _mm256_fmadd_pd(r0y, r1y, _mm256_mul_pd(r0z, r1z)));
    const __m256d e = _mm256_add_pd(c2, eps);
    const __mmask8 ok = _mm256_cmp_pd_mask(r1s, zero, _CMP_GT_OQ) & _mm256_cmp_pd_mask(r2s, zero, _CMP_GT_OQ) &
                        _mm256_cmp_pd_mask(e, zero, _CMP_GT_OQ);
    const __m256d dot = _mm256_fmsub_pd(d1, rsqrt_refined(r1s),
                                        _mm256_mul_pd(_mm256_sub_pd(d1, r0sq), rsqrt_refined(r2s)));
    __m256d rcp = rcp_refined(e);
    if (twice) {
        rcp = _mm256_mul_pd(rcp, _mm256_fnmadd_pd(e, rcp, _mm256_set1_pd(2.0)));
    }
    return _mm256_maskz_mul_pd(ok, _mm256_mul_pd(scale, dot), rcp);
}

VORTEX_AVX512_TARGET static void sweep_avx512(const vortex_segs_t *s, size_t m, const double *restrict qx,
                                              const double *restrict qy, const double *restrict qz, double core2,
                                              double *restrict bu, double *restrict bv, double *restrict bw)
{
    const size_t lanes = (m + 3u) & ~(size_t)3u; /* padding points at 0 give 0 or are dropped */
    for (size_t k = 0; k < s->n; k++) {
        const segment_lanes_t seg = segment_lanes(s, k, core2);
        const __m256d g = _mm256_set1_pd(INV_4PI * s->gamma[k]);
        for (size_t i = 0; i < lanes; i += 4) {
            __m256d cx, cy, cz;
            const __m256d kk = segment4(&seg, _mm256_loadu_pd(qx + i), _mm256_loadu_pd(qy + i),
                                        _mm256_loadu_pd(qz + i), g, false, &cx, &cy, &cz);
            _mm256_storeu_pd(bu + i, _mm256_fmadd_pd(kk, cx, _mm256_loadu_pd(bu + i)));
            _mm256_storeu_pd(bv + i, _mm256_fmadd_pd(kk, cy, _mm256_loadu_pd(bv + i)));
            _mm256_storeu_pd(bw + i, _mm256_fmadd_pd(kk, cz, _mm256_loadu_pd(bw + i)));
        }
    }
}
#endif

/*
 * Normal-velocity influence of unit segments, one segment a thread at a
 * time and the points vectorised: out[k*np + i] = v_k(p_i) . n_i, where
 * v_k is the velocity of segment k with unit circulation plus, with
 * mirror, that of its image about y = 0 (mirrored, circulation -1), which
 * equals the mirror of segment k's own field at p_i's image.
 */
#define VORTEX_NORMAL_BODY                                                                                   \
    _Pragma("omp parallel for schedule(static) if (np * s->n >= VORTEX_PARALLEL_MIN)")                      \
    for (size_t k = 0; k < s->n; k++) {                                                                    \
        const double ax = s->ax[k], ay = s->ay[k], az = s->az[k];                                          \
        const double sbx = s->bx[k], sby = s->by[k], sbz = s->bz[k];                                      \
        double *row = out + k * np;                                                                        \
        _Pragma("omp simd")                                                                                \
        for (size_t i = 0; i < np; i++) {                                                                  \
            double vu = 0.0, vv = 0.0, vw = 0.0;                                                           \
            kernel(ax, ay, az, sbx, sby, sbz, 1.0, px[i], py[i], pz[i], core2, &vu, &vv, &vw);             \
            if (mirror) {                                                                                  \
                double mu = 0.0, mv = 0.0, mw = 0.0;                                                       \
                kernel(ax, ay, az, sbx, sby, sbz, 1.0, px[i], -py[i], pz[i], core2, &mu, &mv, &mw);        \
                vu += mu;                                                                                  \
                vv -= mv;                                                                                  \
                vw += mw;                                                                                  \
            }                                                                                              \
            row[i] = vu * nx[i] + vv * ny[i] + vw * nz[i];                                                 \
        }                                                                                                  \
    }

static void normal_portable(const vortex_segs_t *s, size_t np, const double *restrict px, const double *restrict py,
                            const double *restrict pz, const double *restrict nx, const double *restrict ny,
                            const double *restrict nz, double core2, bool mirror, double *restrict out)
{
    VORTEX_NORMAL_BODY
}

#ifdef VORTEX_HAVE_AVX2
__attribute__((target("avx2,fma"))) static void normal_avx2(const vortex_segs_t *s, size_t np,
                                                         const double *restrict px, const double *restrict py,
                                                         const double *restrict pz, const double *restrict nx,
                                                         const double *restrict ny, const double *restrict nz,
                                                         double core2, bool mirror, double *restrict out)
{
    VORTEX_NORMAL_BODY
}
#endif

#ifdef VORTEX_HAVE_AVX512
/* VORTEX_NORMAL_BODY on four points a vector; the last vector's missing points are masked off, in and out. */
VORTEX_AVX512_TARGET static void normal_avx512(const vortex_segs_t *s, size_t np, const double *restrict px,
                                               const double *restrict py, const double *restrict pz,
                                               const double *restrict nx, const double *restrict ny,
                                               const double *restrict nz, double core2, bool mirror,
                                               double *restrict out)
{
    _Pragma("omp parallel for schedule(static) if (np * s->n >= VORTEX_PARALLEL_MIN)")
    for (size_t k = 0; k < s->n; k++) {
        const segment_lanes_t seg = segment_lanes(s, k, core2);
        const __m256d unit = _mm256_set1_pd(INV_4PI);
        double *row = out + k * np;
        for (size_t i = 0; i < np; i += 4) {
            const __mmask8 in = (__mmask8)((np - i >= 4) ? 0xFu : (1u << (np - i)) - 1u);
            const __m256d x = _mm256_maskz_loadu_pd(in, px + i), y = _mm256_maskz_loadu_pd(in, py + i);
            const __m256d z = _mm256_maskz_loadu_pd(in, pz + i);
            __m256d cx, cy, cz;
            const __m256d f = segment4(&seg, x, y, z, unit, true, &cx, &cy, &cz);
            __m256d vu = _mm256_mul_pd(f, cx), vv = _mm256_mul_pd(f, cy), vw = _mm256_mul_pd(f, cz);
            if (mirror) {
                const __m256d km = segment4(&seg, x, _mm256_sub_pd(_mm256_setzero_pd(), y), z, unit, true, &cx, &cy,
                                            &cz);
                vu = _mm256_fmadd_pd(km, cx, vu);
                vv = _mm256_fnmadd_pd(km, cy, vv);
                vw = _mm256_fmadd_pd(km, cz, vw);
            }
            const __m256d dn = _mm256_fmadd_pd(vu, _mm256_maskz_loadu_pd(in, nx + i),
                                               _mm256_fmadd_pd(vv, _mm256_maskz_loadu_pd(in, ny + i),
                                                               _mm256_mul_pd(vw, _mm256_maskz_loadu_pd(in, nz + i))));
            _mm256_mask_storeu_pd(row + i, in, dn);
        }
    }
}
#endif

/* The kernels this build has, the fastest first; `usable` says whether this CPU runs one. */
typedef void (*normal_fn)(const vortex_segs_t *s, size_t np, const double *restrict px, const double *restrict py,
                          const double *restrict pz, const double *restrict nx, const double *restrict ny,
                          const double *restrict nz, double core2, bool mirror, double *restrict out);

typedef struct {
    const char *name;
    sweep_fn sweep;
    normal_fn normal; /* cppcheck-suppress unusedStructMember ; read as chosen_kernel()->normal */
    bool (*usable)(void);
} vortex_kernel_t;

static bool always(void)
{
    return true;
}

#ifdef VORTEX_HAVE_AVX2
static bool cpu_avx2(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

static bool cpu_avx512(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
}
#endif

static const vortex_kernel_t kernels[] = {
#ifdef VORTEX_HAVE_AVX512
    {"avx512", sweep_avx512, normal_avx512, cpu_avx512},
#endif
#ifdef VORTEX_HAVE_AVX2
    {"avx2", sweep_avx2, normal_avx2, cpu_avx2},
#endif
    {"portable", sweep_portable, normal_portable, always},
};
#define VORTEX_KERNELS (sizeof kernels / sizeof kernels[0])

/* The named kernel, or NULL when this build or CPU has none by that name. */
static const vortex_kernel_t *kernel_named(const char *name)
{
    for (size_t k = 0; k < VORTEX_KERNELS; k++) {
        if (strcmp(kernels[k].name, name) == 0) {
            return kernels[k].usable() ? &kernels[k] : NULL;
        }
    }
    return NULL;
}

/* The fastest the CPU runs, except inside the UML guest (only SSE state
 * survives its context switches, see hil/uml_launch.c) or where
 * SF_NO_AVX512 / SF_NO_AVX2 say otherwise; the choice is made once. */
static const vortex_kernel_t *select_kernel(void)
{
    const bool vector_ok = getenv("SF_UML_GUEST") == NULL && getenv("SF_NO_AVX2") == NULL;
    const char *preferred[] = {"avx512", "avx2"};
    for (size_t k = 0; vector_ok && k < 2; k++) {
        const vortex_kernel_t *found = kernel_named(preferred[k]);
        if (found != NULL && (k > 0 || getenv("SF_NO_AVX512") == NULL)) {
            return found;
        }
    }
    return kernel_named("portable");
}

static const vortex_kernel_t *g_chosen; /* the kernel vortex_induce runs, chosen on first use */

static const vortex_kernel_t *chosen_kernel(void)
{
    if (g_chosen == NULL) {
        g_chosen = select_kernel();
    }
    return g_chosen;
}

const char *vortex_kernel_name(void)
{
    return chosen_kernel()->name;
}

void vortex_normal_influence(const vortex_segs_t *s, size_t np, const double *px, const double *py,
                             const double *pz, const double *nx, const double *ny, const double *nz, double core2,
                             bool mirror, double *out)
{
    chosen_kernel()->normal(s, np, px, py, pz, nx, ny, nz, core2, mirror, out);
}

int vortex_induce_on(const char *kernel_name, const vortex_segs_t *s, size_t np, const double *px,
                     const double *py, const double *pz, double core2, double *u, double *v, double *w)
{
    const vortex_kernel_t *found = kernel_named(kernel_name);
    if (found == NULL) {
        return -1;
    }
    induce_blocks(found->sweep, s, np, px, py, pz, core2, u, v, w);
    return 0;
}

void vortex_sweep_block(const vortex_segs_t *s, size_t m, const double *qx, const double *qy, const double *qz,
                        double core2, double *u, double *v, double *w)
{
    chosen_kernel()->sweep(s, m, qx, qy, qz, core2, u, v, w);
}

void vortex_induce(const vortex_segs_t *s, size_t np, const double *px, const double *py, const double *pz,
                   double core2, double *u, double *v, double *w)
{
    induce_blocks(chosen_kernel()->sweep, s, np, px, py, pz, core2, u, v, w);
}

int vortex_use_kernel(const char *kernel_name)
{
    const vortex_kernel_t *found = kernel_named(kernel_name);
    if (found == NULL) {
        return -1;
    }
    g_chosen = found;
    return 0;
}
