#include "vtk.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int vtk_series_open(vtk_series_t *s, const char *dir)
{
    memset(s, 0, sizeof *s);
    if (snprintf(s->dir, sizeof s->dir, "%s", dir) >= (int)sizeof s->dir) {
        fprintf(stderr, "vtk: folder name too long\n");
        return -1;
    }
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "vtk: cannot create %s: %s\n", dir, strerror(errno));
        return -1;
    }
    s->times = malloc(VTK_MAX_FRAMES * sizeof *s->times);
    if (s->times == NULL) {
        fprintf(stderr, "vtk: out of memory\n");
        return -1;
    }
    return 0;
}

void vtk_series_close(vtk_series_t *s)
{
    free(s->times);
    s->times = NULL;
}

/* rows x ns quads on an (rows+1) x (ns+1) node grid. */
static int write_grid(const char *path, size_t rows, size_t ns, const double *x, const double *y, const double *z,
                      const double *gamma, const double *dp)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "vtk: cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    const size_t nodes = (rows > 0) ? (rows + 1) * (ns + 1) : 0, cells = rows * ns;
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
               "<PolyData>\n<Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
               "NumberOfStrips=\"0\" NumberOfPolys=\"%zu\">\n<Points>\n"
               "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
            nodes, cells);
    for (size_t k = 0; k < nodes; k++) {
        fprintf(f, "%.9g %.9g %.9g\n", x[k], y[k], z[k]);
    }
    fprintf(f, "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (size_t i = 0; i < rows; i++) {
        for (size_t j = 0; j < ns; j++) {
            const size_t a = i * (ns + 1) + j;
            fprintf(f, "%zu %zu %zu %zu\n", a, a + 1, a + ns + 2, a + ns + 1);
        }
    }
    fprintf(f, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (size_t c = 1; c <= cells; c++) {
        fprintf(f, "%zu\n", 4 * c);
    }
    fprintf(f, "</DataArray>\n</Polys>\n<CellData Scalars=\"gamma\">\n"
               "<DataArray type=\"Float64\" Name=\"gamma\" format=\"ascii\">\n");
    for (size_t c = 0; c < cells; c++) {
        fprintf(f, "%.9g\n", gamma[c]);
    }
    fprintf(f, "</DataArray>\n");
    if (dp != NULL) {
        fprintf(f, "<DataArray type=\"Float64\" Name=\"dp\" format=\"ascii\">\n");
        for (size_t c = 0; c < cells; c++) {
            fprintf(f, "%.9g\n", dp[c]);
        }
        fprintf(f, "</DataArray>\n");
    }
    fprintf(f, "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    return (fclose(f) == 0) ? 0 : -1;
}

static int write_pvd(const vtk_series_t *s)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/lattice.pvd", s->dir);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "vtk: cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
    for (size_t k = 0; k < s->frames; k++) {
        fprintf(f, "<DataSet timestep=\"%.9g\" part=\"0\" file=\"wing_%06zu.vtp\"/>\n", s->times[k], k);
        fprintf(f, "<DataSet timestep=\"%.9g\" part=\"1\" file=\"wake_%06zu.vtp\"/>\n", s->times[k], k);
    }
    fprintf(f, "</Collection>\n</VTKFile>\n");
    return (fclose(f) == 0) ? 0 : -1;
}

int vtk_series_write(vtk_series_t *s, const uvlm_t *u)
{
    if (s->frames >= VTK_MAX_FRAMES) {
        fprintf(stderr, "vtk: more than %d frames; use a larger --vtk-every\n", VTK_MAX_FRAMES);
        return -1;
    }
    char path[1100];
    snprintf(path, sizeof path, "%s/wing_%06zu.vtp", s->dir, s->frames);
    if (write_grid(path, u->nc, u->ns, u->rx, u->ry, u->rz, u->gamma, u->dp) != 0) {
        return -1;
    }
    snprintf(path, sizeof path, "%s/wake_%06zu.vtp", s->dir, s->frames);
    if (write_grid(path, u->wake_rows, u->ns, u->wx, u->wy, u->wz, u->wgamma, NULL) != 0) {
        return -1;
    }
    s->times[s->frames++] = u->time_s;
    return write_pvd(s);
}
