/*
 * vortex_far - the induced velocity of many segments at many points, with
 * distant groups of segments replaced by their multipole expansion (a
 * one-level Barnes-Hut): what makes the free wake's self-induction cheap.
 *
 * The segments are binned by midpoint into cubic cells of edge `cell`; each
 * cell keeps its centre c, its radius r (the farthest end point) and the
 * moments of its vorticity about c,
 *
 *     M0_l = sum G d_l,   M1_lj = sum G d_l m_j,
 *     M2_ljk = sum G d_l (m_j m_k + d_j d_k / 12)
 *
 * (segment d = b - a, midpoint c + m: the exact integrals of dl, dl x and
 * dl x x along a straight segment).  The targets are binned the same way.
 * A target cell at distance D from a segment cell, with radius r_t, takes
 * that cell's field from the expansion when D - r_t > r / theta, else
 * segment by segment (vortex.h, with its core).  Biot-Savart's kernel
 * K(R) = R / |R|^3 expanded to second order about c gives, with R = P - c,
 *
 *     v = 1/(4 pi) { [(M0 + 3 a / R^2) x R - E1] / R^3
 *                  + [(7.5 d / R^2 - 1.5 t) x R - 3 N R] / R^5 },
 *
 * a_l = M1_lj R_j, d_l = M2_ljk R_j R_k, t_l = M2_ljj, E1_i = e_ilm M1_lm,
 * N_ik = e_ilm M2_lmk (e the permutation symbol).  The error is the next
 * order: relative (r / D)^3 of the cell's monopole, (r / D)^2 of the dipole
 * a cell of closed rings starts with; test_vortex_far measures both.  Cores
 * do not enter: a far cell is r / theta away, many cores.
 *
 * Segments longer than a cell (a truncated wake's semi-infinite legs) are
 * always summed directly.  The sums for one target run in a fixed order on
 * one thread, so the answer does not depend on the thread count.
 */
#ifndef VORTEX_FAR_H
#define VORTEX_FAR_H

#include <stdbool.h>
#include <stddef.h>

#include "vortex.h"

typedef struct vortex_far vortex_far_t;

/*
 * Room for up to max_segs segments and max_points targets, cells of edge
 * `cell` m (grown when a spread-out set would need more than a fixed number
 * of cells), acceptance theta in (0, 1).  NULL when out of memory or the
 * arguments are out of range.
 */
vortex_far_t *vortex_far_create(size_t max_segs, size_t max_points, double cell, double theta);
void vortex_far_destroy(vortex_far_t *f);

/*
 * vortex_induce() with the far cells' expansions: the velocity of all of
 * s's segments (at most max_segs) at np points (at most max_points) added
 * to (u, v, w).  0, or -1 when s or np exceed the room (nothing added).
 */
int vortex_far_induce(vortex_far_t *f, const vortex_segs_t *s, size_t np, const double *px, const double *py,
                      const double *pz, double core2, double *u, double *v, double *w);

/*
 * Whether the near cells may be summed in single precision where the kernel has it (AVX2, AVX-512: the
 * default; each cell's sum relative to its centre, added in double, 2e-7 of the field).  false: in
 * double, for a calculation that must settle below single precision's floor.
 */
void vortex_far_single(vortex_far_t *f, bool allowed);

/* Segment evaluations the last call made directly, and cell expansions it evaluated instead. */
void vortex_far_counts(const vortex_far_t *f, size_t *direct, size_t *expansions);

#endif
