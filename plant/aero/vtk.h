/*
 * vtk - the bound lattice and the wake as ParaView files.
 *
 * Each frame writes DIR/wing_NNNNNN.vtp and DIR/wake_NNNNNN.vtp (XML
 * PolyData, ASCII): vortex rings as quads with cell data gamma [m^2/s] and,
 * on the wing, dp [Pa].  DIR/lattice.pvd lists every frame with its time and
 * is rewritten after each one, so an interrupted run leaves a readable
 * series.  The half wing is written as modelled; ParaView's Reflect filter
 * (plane Y) shows the image.  For users without ParaView, wingsim draws
 * the wake with gnuplot (plant/commands/wake_png.h).
 */
#ifndef VTK_H
#define VTK_H

#include <stddef.h>

#include "uvlm.h"

#define VTK_MAX_FRAMES 100000

typedef struct {
    char dir[1024];
    size_t frames;
    double *times;        /* VTK_MAX_FRAMES */
} vtk_series_t;

/* Create DIR if needed; 0, or -1 with a message on stderr. */
int vtk_series_open(vtk_series_t *s, const char *dir);
void vtk_series_close(vtk_series_t *s);

/* Write the lattice's current state as the next frame; 0 or -1 (message on stderr). */
int vtk_series_write(vtk_series_t *s, const uvlm_t *u);

#endif
