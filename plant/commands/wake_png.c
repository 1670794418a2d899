/*
 * wake_png - the wing and its wake drawn with gnuplot (wake_png.h).
 */
#include "wake_png.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

int wake_png(const char *dir, const uvlm_t *u)
{
    char data[1100], png[1100];
    snprintf(data, sizeof data, "%s/wake.dat", dir);
    snprintf(png, sizeof png, "%s/wake.png", dir);
    FILE *f = fopen(data, "w");
    if (f == NULL) {
        fprintf(stderr, "wingsim: cannot write %s: %s\n", data, strerror(errno));
        return -1;
    }
    /* gnuplot grid blocks: the rings' spanwise lines, then the wake's, both halves */
    for (int side = -1; side <= 1; side += 2) {
        for (size_t i = 0; i <= u->nc; i++) {
            for (size_t j = 0; j <= u->ns; j++) {
                const size_t k = i * (u->ns + 1) + j;
                fprintf(f, "%.6g %.6g %.6g\n", u->rx[k], side * u->ry[k], u->rz[k]);
            }
            fputc('\n', f);
        }
        fputc('\n', f);
        for (size_t r = 0; r <= u->wake_rows && u->wake_rows > 0; r++) {
            for (size_t j = 0; j <= u->ns; j++) {
                const size_t k = r * (u->ns + 1) + j;
                fprintf(f, "%.6g %.6g %.6g\n", u->wx[k], side * u->wy[k], u->wz[k]);
            }
            fputc('\n', f);
        }
        fputc('\n', f);
        if (!u->symmetric) {
            break;
        }
    }
    if (fclose(f) != 0) {
        return -1;
    }
    char script[4096];
    snprintf(script, sizeof script,
             "set terminal pngcairo size 1200,700\nset output '%s'\nset view 60,30\nset view equal xy\n"
             "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]'\nunset key\n"
             "set title 'Bound lattice and free wake, t = %.4g s'\n"
             "splot '%s' with lines lc rgb '#1f4e9c'\n",
             png, u->time_s, data);
    if (cli_gnuplot(script) != 0) {
        fprintf(stderr, "wingsim: gnuplot failed to write %s\n", png);
        return -1;
    }
    return 0;
}
