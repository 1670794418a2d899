/*
 * uvlm - the general unsteady nonlinear vortex-lattice method (Katz &
 * Plotkin ch. 13; Konstadinopoulos et al.) with a free wake.
 *
 * Frame: the wing's body axes (docs/DESIGN.md: x aft, y spanwise from the root,
 * z up); the air moves past at the free-stream velocity given to each step.
 * The half wing y >= 0 is modelled; with `symmetric` its mirror image about
 * y = 0 is added to every velocity (image segments carry -Gamma).
 *
 * Spacing: uniform, or (`spacing = cosine`) cosine in chord and half-cosine
 * in span (dense at leading edge, trailing edge and tip).
 *
 * Lattice: vortex rings on the camber surface, each a quarter panel aft of
 * its panel (so its leading segment lies on the panel's quarter chord and
 * the last row's trailing segment a quarter panel behind the trailing edge);
 * control points at the centroid of each ring's corners (on a uniform
 * lattice the panel's 3/4 chord), normals from the ring diagonals, pointing
 * up.  A positive Gamma
 * runs LE-left -> LE-right -> TE-right -> TE-left and lifts.
 *
 * The shed line ([aero] shed_offset = s): the trailing segments of the last
 * row of rings, where the wake attaches, lie s times the step's travel of
 * the flow (the local velocity there, less the trailing edge's own motion)
 * behind those rings' trailing line; their control points, normals, areas
 * and tangents stay the rings'.  The spanwise vortex on that line carries
 * Gamma_TE(now) - Gamma_TE(step before): the vorticity shed over the step
 * just ending, which in the flow is spread over one step's travel.  Each
 * older row is one more step's travel behind, so row m's lump sits at
 * m + s steps' travel against its centroid's m + 1/2: s = 1/2 is the
 * midpoint rule and second order in dt at a fixed lattice; s = 0 (the
 * rings' own line, the default) lags the wake by half a step, first order,
 * but spaces the wake's lumps like the wing's when the step is a panel's
 * transit, which is what the validated lattices rely on (plant/README.md,
 * "Which part of the step is first order").
 *
 * Each step: rebuild the influence matrix on the current surface and solve
 * it (LAPACKE LU) for the bound circulations that cancel the normal
 * velocity of free stream, surface motion and wake at every control point;
 * loads by the unsteady Bernoulli equation (surface gradient of Gamma,
 * BDF2 dGamma/dt, force on the ring's area); convect every wake node with
 * the local velocity (free-wake, force-free; Adams-Bashforth 2, or explicit
 * Euler with wake_ab2 off); shed a new wake row at the
 * trailing edge carrying the trailing-edge rings' circulation (Kutta); drop
 * rows beyond `wake_rows_max`.
 *
 * Far wake ([aero] far_wake = theta > 0): the velocities that convect the
 * wake's nodes take distant cells of segments, UVLM_FAR_CELL panel chords
 * on a side, from their multipole expansion (vortex_far.h), and on AVX2 and
 * AVX-512 the near cells' segments in single precision (2e-7 of the field;
 * uvlm_single_precision).  The wing's
 * own solve (influence matrix, the wake's velocity at the control points)
 * stays exact: there an expansion's error enters the loads directly (CL
 * moved 1e-4 at theta 0.3), while in the wake it only moves distant nodes
 * a little (2.7e-7 at 0.3; `make bench` holds it to 1e-6).
 *
 * Cores (vortex.h): rc_bound = 1e-6 panel chords at control points (the
 * singular law, only guarded), rc_wake = 0.1 panel chord for wake-node
 * velocities, where vortex lines meet nodes; 0.05-0.3 is the usual range.
 */
#ifndef UVLM_H
#define UVLM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "airfoil.h"
#include "linalg.h"
#include "vortex.h"
#include "vortex_far.h"
#include "wing_config.h"

#define UVLM_CORE_BOUND 1e-6 /* panel chords */
#define UVLM_CORE_WAKE 0.1   /* panel chords */
#define UVLM_FAR_CELL 4.0    /* panel chords: vortex_far's cells */

/*
 * A vertical gust frozen in the air (Taylor's hypothesis): at(self, tau) is the gust [m/s] that passed
 * the root's leading edge (at rest) at time tau [s]; a point d metres downstream of it along the free
 * stream meets that air d / U later, so at time t it sees at(self, t - d / U).  The gust's velocity is
 * normal to the free stream in the x-z plane, upward.  It enters the no-penetration condition and the
 * local velocity of the loads at every control point, and the velocity that convects every wake node:
 * the wake is carried by the air it was shed into, gust and all.
 */
typedef struct {
    double (*at)(void *self, double tau_s);   /* NULL: still air (no gust term is evaluated) */
    void *self;                               /* at may draw the record further as time goes on */
} uvlm_gust_t;

typedef struct uvlm {
    size_t nc, ns;            /* chordwise, spanwise panels of the half wing */
    size_t n;                 /* nc * ns panels; panel (i,j) at index i*ns + j */
    bool symmetric;
    double rho;
    double ref_area;          /* planform area of the whole wing (both halves when symmetric), m^2 */
    double panel_chord;       /* root chord / nc: the length scale of cores and the default step */

    /* Surface (panel corner) nodes, (nc+1)*(ns+1), node (i,j) at i*(ns+1)+j.
     * The caller may move them (deformation) before a step. */
    double *sx, *sy, *sz;
    /* Velocity of each control point due to surface motion (caller's; zero for a rigid wing). */
    double *mvx, *mvy, *mvz;

    /* Derived each step from the surface. */
    double *rx, *ry, *rz;     /* ring corners, same layout as the surface nodes */
    double *cx, *cy, *cz;     /* control points, n */
    double *nx, *ny, *nz;     /* unit normals, n */
    double *area;             /* ring areas, n */

    /* The bound lattice as vortices: the rings' corners, but for the trailing line, the shed line
     * (above).  The trailing edge's place at the last uvlm_advance and the flow's velocity there. */
    double shed_offset;
    double *bx, *by, *bz;
    double *te_x, *te_y, *te_z, *te_u, *te_v, *te_w;

    double *gamma, *gamma_prev, *gamma_prev2;  /* bound circulations now and 1, 2 steps ago, n */
    double *dp;               /* pressure jump lower - upper, Pa, n */
    uvlm_gust_t gust;         /* the caller's (uvlm_set_gust); still air after uvlm_create */
    double le_x, le_z;        /* the root's leading edge at rest, where the gust's time is counted */
    double *gw;               /* the gust at each control point in the last solve, m/s, n */
    double *cpu, *cpv, *cpw;  /* the wake's velocity at each control point in the last uvlm_solve, m/s, n */
    double *cfu, *cfv, *cfw;  /* its part from the edges off the wake's first node row, m/s, n */
    size_t far_solved_at;     /* `steps` when that part was last summed (uvlm_solve_again) */
    double *fx, *fy, *fz;     /* panel forces (dp * area * normal), N, n */

    /* Wake: rows of rings behind the trailing edge, row 0 the newest. */
    size_t wake_rows, wake_rows_max;
    bool wake_truncated;      /* rows have been dropped: the far end is semi-infinite legs */
    double *wx, *wy, *wz;     /* nodes, (wake_rows_max+1)*(ns+1) */
    double *wgamma;           /* rings, wake_rows_max*ns */
    /* Convection ([aero] wake_ab2): each node's velocity of the last step, kept for the first
     * wake_prev_rows rows of nodes, so that a node moves by Adams-Bashforth 2, dt (3 v - v_prev) / 2
     * (explicit Euler, dt v, where it has no past yet or wake_ab2 is off). */
    bool wake_ab2;
    size_t wake_prev_rows;
    double *wpu, *wpv, *wpw;  /* (wake_rows_max+1)*(ns+1) */

    /* Totals of the last step (whole wing).  drag_n and cdi need the trailing lines' downwash at
     * every control point, as much Biot-Savart work as the solve itself: with induced_drag
     * false (the coupled wing, which does not use them) they are NaN and the work is skipped. */
    bool induced_drag;        /* true after uvlm_create */
    double lift_n, drag_n, cl, cdi;
    double root_moment_nm;    /* the half wing's lift about the root (x axis at y = 0), N m, up-bending positive */
    double time_s;
    size_t steps;
    uint64_t seg_evals;       /* Biot-Savart evaluations so far (the cost measure of `make bench`) */

    /* workspace */
    double *A, *rhs, *vu, *vv, *vw;
    double *edge_infl;        /* per lattice edge, its normal velocity at every control point */
    double *block;            /* the one allocation every array above lives in */
    la_lu_t *lu;
    vortex_segs_t segs;
    vortex_far_t *far;        /* [aero] far_wake > 0: the wake's velocities with far cells expanded */
} uvlm_t;

/*
 * Build the lattice of cfg's planform and airfoil at rest.  The wake may
 * hold wake_rows_max rows.  0, or -1 with a message in err.
 */
int uvlm_create(const wing_config_t *cfg, const airfoil_t *airfoil, size_t wake_rows_max, uvlm_t **out,
                char *err, size_t err_size);
void uvlm_destroy(uvlm_t *u);

/*
 * Advance one step of dt seconds in the free stream vinf (m/s, body axes):
 * uvlm_solve, then uvlm_advance.  Returns 0; -1 when the influence matrix
 * is singular; -2 when a surface node or velocity given, a circulation or a
 * wake node is not finite (the state is kept as it is for the caller to
 * report).
 */
int uvlm_step(uvlm_t *u, const double vinf[3], double dt);

/*
 * The circulations and loads for the surface as it is now (sx.., mvx..),
 * the end of a step of dt from the last uvlm_advance: the wake and the
 * circulation history are left alone, so a coupled solver may call this
 * again and again on predicted and corrected shapes (the paper's Section
 * IV: the wake is frozen within a step).  Returns as uvlm_step.
 */
int uvlm_solve(uvlm_t *u, const double vinf[3], double dt);

/*
 * Close the step: convect the wake with the last solution's velocities,
 * shed the trailing-edge row, keep the circulations as the history of the
 * next step, advance the time.  0, or -2 when a wake node is not finite.
 */
int uvlm_advance(uvlm_t *u, const double vinf[3], double dt);

/*
 * uvlm_solve again within the same step on a surface the caller has moved
 * a little (a coupling pass after the first): the velocity at the control
 * points of every wake edge off the wake's first node row is the last
 * uvlm_solve's, summed where the control points were then.  Those rows do
 * not move within a step and the control points move by a pass's
 * correction only; the first row,
 * which follows the trailing edge, and everything on the wing are solved
 * anew.  It saves the whole wake's sum at every pass but the first (the
 * coupled step on the paper's wing: plant/README.md).  With keep
 * UVLM_KEEP_MATRIX the factored influence matrix of the last solve is used
 * as well (the right-hand side is still the moved surface's): for a pass
 * whose surface has moved by the coupling's last correction only, which
 * changes the matrix's coefficients by that correction over a panel.  A
 * uvlm_solve since the last advance is its condition; without one it is
 * uvlm_solve.  Returns as uvlm_solve.
 */
typedef enum { UVLM_KEEP_WAKE, UVLM_KEEP_MATRIX } uvlm_keep_t;
int uvlm_solve_again(uvlm_t *u, const double vinf[3], double dt, uvlm_keep_t keep);

/*
 * The linearisation's re-solve: uvlm_solve's circulations and loads again on the last uvlm_solve's
 * surface, influence matrix and wake velocity at the control points, with the wake's circulations
 * changed by dgamma (wake_rows * ns values; NULL: unchanged) and the circulation history gamma_prev,
 * gamma_prev2 as it is now.  The velocity is linear in the circulations: the change's own velocity is
 * added to the last solve's, a few segments' work instead of the whole wake's.  wgamma is not touched.
 * Returns as uvlm_solve.
 */
int uvlm_resolve(uvlm_t *u, const double vinf[3], double dt, const double *dgamma);

/*
 * Whether the far wake's near cells may be summed in single precision (vortex_far_single; true after
 * uvlm_create).  The linearisation's steady state, settled to 1e-10 a step, asks for double: single
 * precision leaves a noise of a few 1e-10 a step in the settled wake.
 */
void uvlm_single_precision(uvlm_t *u, bool allowed);

/* From the next solve on, the air carries this gust (gust.at NULL: still air again). */
void uvlm_set_gust(uvlm_t *u, uvlm_gust_t gust);

/* Spanwise section lift per unit span at the centre of spanwise strip j, N/m. */
double uvlm_strip_lift(const uvlm_t *u, size_t j, const double vinf[3]);

#endif
