/*
 * wake_png - DIR/wake.png: the bound lattice and its free wake in 3D, both
 * halves of a symmetric wing, through gnuplot (the data beside it in
 * DIR/wake.dat), for users without ParaView (wingsim run and steady --vtk).
 */
#ifndef WAKE_PNG_H
#define WAKE_PNG_H

#include "uvlm.h"

/* 0, or -1 with the reason on stderr. */
int wake_png(const char *dir, const uvlm_t *u);

#endif
