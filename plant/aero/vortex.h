/*
 * vortex - straight vortex segments and the Biot-Savart law with a finite
 * core, the kernel every velocity in the vortex-lattice method comes from.
 *
 * Core model: Scully (Vatistas n = 1).  A segment A->B of circulation G
 * induces at P, with r1 = P - A, r2 = P - B, r0 = B - A,
 *
 *   v = G/(4 pi) * (r1 x r2) / (|r1 x r2|^2 + rc^2 |r0|^2) * r0.(r1/|r1| - r2/|r2|)
 *
 * which is the classic singular law far from the segment (distance h >> rc:
 * relative change (rc/h)^2) and goes smoothly to zero on its axis.  A point
 * at either end point gets zero.  Segments are stored structure-of-arrays
 * with their net circulation, so a lattice edge shared by two rings is one
 * segment evaluated once.
 */
#ifndef VORTEX_H
#define VORTEX_H

#include <stdbool.h>
#include <stddef.h>

typedef struct {
    size_t n, cap;
    double *ax, *ay, *az;   /* start points */
    double *bx, *by, *bz;   /* end points */
    double *gamma;          /* net circulation, m^2/s */
} vortex_segs_t;

/* Allocate room for cap segments; 0 or -1 (out of memory, nothing kept). */
int vortex_segs_init(vortex_segs_t *s, size_t cap);
void vortex_segs_free(vortex_segs_t *s);

/* Append one segment (no allocation: the caller sized cap). */
void vortex_segs_add(vortex_segs_t *s, const double a[3], const double b[3], double gamma);

/* Velocity induced at p by one segment of circulation gamma. */
void vortex_segment_velocity(const double a[3], const double b[3], double gamma, const double p[3],
                             double core2, double v[3]);

/*
 * Add the velocity induced by all segments at np points (px, py, pz) to
 * (u, v, w).  core2 = rc^2 in m^2.  Work: s->n * np segment evaluations,
 * spread over the OpenMP threads.  The output arrays must not alias the
 * inputs.
 */
void vortex_induce(const vortex_segs_t *s, size_t np, const double *px, const double *py, const double *pz,
                   double core2, double *u, double *v, double *w);

/*
 * vortex_induce()'s inner work on the calling thread, for callers that
 * split the points themselves (vortex_far): the velocity of every segment
 * at m points added to (u, v, w).  Every array holds m rounded up to a
 * multiple of 4 entries (the vector kernels read whole vectors; padding
 * points give values the caller drops).
 */
void vortex_sweep_block(const vortex_segs_t *s, size_t m, const double *qx, const double *qy, const double *qz,
                        double core2, double *u, double *v, double *w);

/*
 * out[k*np + i] = (velocity of segment k with unit circulation, plus with
 * mirror that of its image about y = 0 carrying -1, at point i) . normal i.
 * Work: s->n * np evaluations (twice with mirror), over the OpenMP threads.
 */
void vortex_normal_influence(const vortex_segs_t *s, size_t np, const double *px, const double *py,
                             const double *pz, const double *nx, const double *ny, const double *nz, double core2,
                             bool mirror, double *out);

/*
 * vortex_induce() on a named kernel ("portable", "avx2", "avx512"), whatever the
 * automatic choice: for tests that hold the kernels to each other.  -1 when
 * this machine cannot run it.
 */
int vortex_induce_on(const char *kernel_name, const vortex_segs_t *s, size_t np, const double *px,
                     const double *py, const double *pz, double core2, double *u, double *v, double *w);

/*
 * "avx512", "avx2" or "portable": the kernel vortex_induce() runs on this
 * machine (the fastest it has; SF_NO_AVX512 / SF_NO_AVX2 in the environment
 * or the UML guest, SF_UML_GUEST, step down).
 */
const char *vortex_kernel_name(void);

/* Run `kernel_name` from now on ("portable", "avx2", "avx512"); -1 when this CPU lacks it. */
int vortex_use_kernel(const char *kernel_name);

#endif
