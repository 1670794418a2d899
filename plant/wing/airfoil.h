/*
 * airfoil - mean camber lines: flat plate, NACA 4-digit, or a Selig-format
 * coordinate file (the UIUC database's layout: a name line, then x/c z/c
 * pairs from the trailing edge over the upper surface to the leading edge
 * and back along the lower surface).  The lattice lies on the camber line;
 * thickness is not modelled by the vortex-lattice method.
 */
#ifndef AIRFOIL_H
#define AIRFOIL_H

#include <stddef.h>

#define AIRFOIL_MAX_POINTS 512

typedef struct airfoil_s {
    int naca4;                       /* > 0: NACA digits; 0: table or flat */
    size_t n;                        /* table points (0 for flat or NACA) */
    double x[AIRFOIL_MAX_POINTS];    /* x/c ascending, 0..1 */
    double camber[AIRFOIL_MAX_POINTS]; /* z/c of the mean line at x */
} airfoil_t;

void airfoil_flat(airfoil_t *af);

/* NACA MPXX: digits 0000..9999 (thickness digits ignored); -1 when out of range. */
int airfoil_naca4(airfoil_t *af, int digits);

/*
 * Read a Selig file.  0 on success; -1 with "PATH:LINE: what is wrong" in
 * err (fewer than 3 points a surface, a bad number, x outside [0, 1], a
 * surface that does not run monotonically, more than AIRFOIL_MAX_POINTS).
 */
int airfoil_load_selig(airfoil_t *af, const char *path, char *err, size_t err_size);

/* Camber z/c at x/c in [0, 1] (clamped), linear between table points. */
double airfoil_camber_at(const airfoil_t *af, double x_over_c);

#endif
