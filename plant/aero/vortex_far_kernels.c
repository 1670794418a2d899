#include "vortex_far_kernels.h"

#include <math.h>
#include <string.h>

#define INV_4PI 0.079577471545947667884

/*
 * Add cell e's expansion (vortex_far.h) at m points.  The body is compiled once for any x86-64 and once for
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

/* a b - c d - minus: one component of a cross product, less a term. */
FAR_AVX512_TARGET static inline __m256d cross_less(__m256d a, __m256d b, __m256d c, __m256d d, __m256d minus)
{
    return _mm256_sub_pd(_mm256_fmsub_pd(a, b, _mm256_mul_pd(c, d)), minus);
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
        const __m256d fu = _mm256_fmadd_pd(cross_less(py, rz, pz, ry, e1x), inv_r3,
                                           _mm256_mul_pd(cross_less(sy, rz, sz, ry, nrx), inv_r5));
        const __m256d fv = _mm256_fmadd_pd(cross_less(pz, rx, px, rz, e1y), inv_r3,
                                           _mm256_mul_pd(cross_less(sz, rx, sx, rz, nry), inv_r5));
        const __m256d fw = _mm256_fmadd_pd(cross_less(px, ry, py, rx, e1z), inv_r3,
                                           _mm256_mul_pd(cross_less(sx, ry, sy, rx, nrz), inv_r5));
        _mm256_storeu_pd(bu + i, _mm256_fmadd_pd(k, fu, _mm256_loadu_pd(bu + i)));
        _mm256_storeu_pd(bv + i, _mm256_fmadd_pd(k, fv, _mm256_loadu_pd(bv + i)));
        _mm256_storeu_pd(bw + i, _mm256_fmadd_pd(k, fw, _mm256_loadu_pd(bw + i)));
    }
}

/*
 * The segments [first, last) of source cell e (seg: FAR_NEAR_ARRAYS arrays of cap, vortex_far.h's
 * single-precision copies) at the m points of a block, in
 * single precision, eight points a vector, added to (bu, bv, bw) once the cell is summed: the sum of
 * one cell's few tens of terms is the only one kept in single precision.  RSQRT and RCP are 1/sqrt
 * and the reciprocal to single precision's rounding.  A point on an end point (a wake node on its own
 * edges) gives 0, as in double: both are the same doubles rounded.
 */
#define NEAR_SINGLE_BODY(RSQRT, RCP)                                                                        \
    const float *ax = seg + FAR_NEAR_AX * cap, *ay = seg + FAR_NEAR_AY * cap, *az = seg + FAR_NEAR_AZ * cap; \
    const float *rx = seg + FAR_NEAR_RX * cap, *ry = seg + FAR_NEAR_RY * cap, *rz = seg + FAR_NEAR_RZ * cap; \
    const float *r0sq = seg + FAR_NEAR_R0SQ * cap, *g = seg + FAR_NEAR_G * cap;                             \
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

FAR_AVX2_TARGET static void near_single_avx2(const float *seg, size_t cap, const double *e, size_t first,
                                             size_t last, size_t m, const double *restrict qx,
                                             const double *restrict qy, const double *restrict qz, double core2,
                                             double *restrict bu, double *restrict bv, double *restrict bw)
{
    NEAR_SINGLE_BODY(rsqrt_avx2, rcp_avx2)
}

FAR_AVX512_TARGET static void near_single_avx512(const float *seg, size_t cap, const double *e, size_t first,
                                                 size_t last, size_t m, const double *restrict qx,
                                                 const double *restrict qy, const double *restrict qz, double core2,
                                                 double *restrict bu, double *restrict bv, double *restrict bw)
{
    NEAR_SINGLE_BODY(rsqrt_avx512, rcp_avx512)
}
#endif

far_kernels_t far_kernels(const char *kernel_name)
{
    static const struct {
        const char *name;
        far_kernels_t kernels;
    } tiers[] = {
#ifdef FAR_HAVE_X86
        {"avx512", {expansion_avx512, near_single_avx512}},
        {"avx2", {expansion_avx2, near_single_avx2}},
#endif
        {"portable", {expansion_portable, NULL}},
    };
    const size_t count = sizeof tiers / sizeof tiers[0];
    for (size_t k = 0; k < count; k++) {
        if (strcmp(tiers[k].name, kernel_name) == 0) {
            return tiers[k].kernels;
        }
    }
    return tiers[count - 1].kernels;
}
