/*
 * vortex_far_kernels - the sums vortex_far makes for one block of targets and one cell, on each of the
 * Biot-Savart kernel's tiers (vortex_kernel_name(): "portable", "avx2", "avx512"): a far cell's
 * multipole expansion, and a near cell's segments one by one in single precision.  Internal to
 * vortex_far (vortex_far.h says what the sums are and why single precision is allowed there).
 */
#ifndef VORTEX_FAR_KERNELS_H
#define VORTEX_FAR_KERNELS_H

#include <stddef.h>

#define FAR_BLOCK 64u       /* targets swept together: they stay in L1 (a multiple of 8) */

/* A segment's single-precision copy for the near kernels: array k of cap entries at seg + k cap. */
enum {
    FAR_NEAR_AX, FAR_NEAR_AY, FAR_NEAR_AZ, /* the start, relative to its cell's centre */
    FAR_NEAR_RX, FAR_NEAR_RY, FAR_NEAR_RZ, /* b - a */
    FAR_NEAR_R0SQ,                         /* |b - a|^2 */
    FAR_NEAR_G,                            /* gamma / 4 pi */
    FAR_NEAR_ARRAYS
};

/* One cell's expansion, laid out for the evaluation (vortex_far.h's moments). */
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

/*
 * Add cell e's expansion at m points (qx.., FAR_BLOCK long; the values past m are the caller's to
 * drop) to (bu, bv, bw).
 */
typedef void (*far_expansion_fn)(const double *restrict e, size_t m, const double *restrict qx,
                                 const double *restrict qy, const double *restrict qz, double *restrict bu,
                                 double *restrict bv, double *restrict bw);

/*
 * Add the segments [first, last) of the near cell e, in single precision, at the same m points: seg holds
 * FAR_NEAR_ARRAYS arrays of cap entries (each segment relative to its cell's centre, e[C_X..C_Z]); each
 * cell's sum is formed in single precision and added in double.
 */
typedef void (*far_near_fn)(const float *seg, size_t cap, const double *e, size_t first, size_t last, size_t m,
                            const double *restrict qx, const double *restrict qy, const double *restrict qz,
                            double core2, double *restrict bu, double *restrict bv, double *restrict bw);

/* A tier's kernels: its expansion (the portable one for a name this build lacks) and its single-precision
 * near cells (NULL where there are none: on the portable tier the near cells stay in double). */
typedef struct {
    far_expansion_fn expansion;
    far_near_fn near;
} far_kernels_t;

far_kernels_t far_kernels(const char *kernel_name);

#endif
