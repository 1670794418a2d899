#include "airfoil.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sf_lines.h"

/* a coordinate file is a few kilobytes */
#define AIRFOIL_MAX_BYTES (1024ULL * 1024ULL)
/* the thickest sections are a fifth of their chord; anything past its chord is a typing error */
#define AIRFOIL_MAX_Z 1.0
/* upper and lower surfaces must both reach most of the chord */
#define AIRFOIL_MIN_EXTENT 0.5

void airfoil_flat(airfoil_t *af)
{
    af->naca4 = 0;
    af->n = 0;
}

int airfoil_naca4(airfoil_t *af, int digits)
{
    if (digits < 0 || digits > 9999) {
        return -1;
    }
    af->naca4 = digits;
    af->n = 0;
    return 0;
}

/* Linear interpolation in a table with x ascending or descending. */
static double interp(const double *x, const double *z, size_t n, double xq)
{
    const int ascending = x[n - 1] > x[0];
    for (size_t i = 0; i + 1 < n; i++) {
        const double a = x[i], b = x[i + 1];
        const int inside = ascending ? (xq >= a && xq <= b) : (xq <= a && xq >= b);
        if (inside) {
            const double t = (b != a) ? (xq - a) / (b - a) : 0.0;
            return z[i] + t * (z[i + 1] - z[i]);
        }
    }
    /* outside the table: the nearer end */
    return (fabs(xq - x[0]) < fabs(xq - x[n - 1])) ? z[0] : z[n - 1];
}

/*
 * The file at path for reading, if it is a regular file: a pipe, a terminal or a device could keep the
 * reader waiting for ever (a fuzzed config's relative path, resolved under its own /proc/self/fd/N, once
 * named the fuzzer's pipe to its symbolizer and took its answer).  Opened without blocking, so that a
 * FIFO with no writer is refused too.  NULL with "PATH:0: why" in err.
 */
static FILE *open_regular(const char *path, char *err, size_t err_size)
{
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, err_size, "%s:0: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    struct stat st;
    FILE *in = NULL;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, err_size, "%s:0: not a regular file (a pipe, a device or a directory)", path);
    } else if ((in = fdopen(fd, "r")) == NULL) {
        snprintf(err, err_size, "%s:0: cannot open: %s", path, strerror(errno));
    }
    if (in == NULL) {
        close(fd);
    }
    return in;
}

int airfoil_load_selig(airfoil_t *af, const char *path, char *err, size_t err_size)
{
    FILE *in = open_regular(path, err, err_size);
    if (in == NULL) {
        return -1;
    }
    double xs[AIRFOIL_MAX_POINTS * 2], zs[AIRFOIL_MAX_POINTS * 2];
    size_t n = 0;
    char line[256];
    int lineno = 0;
    int status = 0;
    sf_lines_t lines;
    sf_lines_init(&lines, in, path, AIRFOIL_MAX_BYTES);
    int got = 0;
    while (status == 0 && (got = sf_lines_next(&lines, line, sizeof line, err, err_size)) == 1) {
        lineno = (int)lines.line;
        if (lineno == 1) {
            continue; /* the airfoil's name */
        }
        char *p = line;
        while (*p == ' ' || *p == '\t') {
            p++;
        }
        if (*p == '\n' || *p == '\r' || *p == '\0') {
            continue;
        }
        char *end1, *end2;
        errno = 0;
        const double x = strtod(p, &end1);
        const double z = strtod(end1, &end2);
        while (*end2 == ' ' || *end2 == '\t' || *end2 == '\r' || *end2 == '\n') {
            end2++;
        }
        if (end1 == p || end2 == end1 || *end2 != '\0' || errno != 0 || !isfinite(x) || !isfinite(z)) {
            snprintf(err, err_size, "%s:%d: expected two numbers \"x/c z/c\"", path, lineno);
            status = -1;
        } else if (x < -1e-6 || x > 1.0 + 1e-6) {
            snprintf(err, err_size, "%s:%d: x/c = %g outside [0, 1]", path, lineno, x);
            status = -1;
        } else if (fabs(z) > AIRFOIL_MAX_Z) {
            snprintf(err, err_size, "%s:%d: z/c = %g outside [-%g, %g]: a section, not a tower", path, lineno, z,
                     AIRFOIL_MAX_Z, AIRFOIL_MAX_Z);
            status = -1;
        } else if (n >= sizeof xs / sizeof xs[0]) {
            snprintf(err, err_size, "%s:%d: more than %d points", path, lineno, 2 * AIRFOIL_MAX_POINTS);
            status = -1;
        } else {
            xs[n] = x;
            zs[n] = z;
            n++;
        }
    }
    fclose(in);
    if (status != 0 || got < 0) {
        return -1; /* err says where */
    }
    /* Split at the leading edge (smallest x). */
    size_t le = 0;
    for (size_t i = 1; i < n; i++) {
        if (xs[i] < xs[le]) {
            le = i;
        }
    }
    const size_t n_upper = le + 1, n_lower = n - le;
    if (n < 5 || n_upper < 3 || n_lower < 3) {
        snprintf(err, err_size, "%s:%d: need at least 3 points on each surface (Selig order: TE, upper, LE, lower, TE)",
                 path, lineno);
        return -1;
    }
    for (size_t i = 0; i + 1 < n; i++) {
        const int upper = i < le;
        if ((upper && xs[i + 1] > xs[i]) || (!upper && xs[i + 1] < xs[i])) {
            snprintf(err, err_size, "%s: x/c not monotonic on the %s surface near point %zu", path,
                     upper ? "upper" : "lower", i + 2);
            return -1;
        }
    }
    /* The mean line at AIRFOIL_MAX_POINTS stations, far more than any table has. */
    const size_t m = AIRFOIL_MAX_POINTS;
    const double x0 = xs[le];
    const double x1 = fmin(xs[0], xs[n - 1]);
    if (x1 - x0 < AIRFOIL_MIN_EXTENT) {
        snprintf(err, err_size, "%s: both surfaces span x/c only from %g to %g: a section runs from its leading "
                 "edge (0) to its trailing edge (1)", path, x0, x1);
        return -1;
    }
    for (size_t k = 0; k < m; k++) {
        /* cosine spacing: dense at both ends, where the surfaces curve most */
        const double t = 0.5 * (1.0 - cos(M_PI * (double)k / (double)(m - 1)));
        const double x = x0 + (x1 - x0) * t;
        const double zu = interp(xs, zs, n_upper, x);
        const double zl = interp(xs + le, zs + le, n_lower, x);
        af->x[k] = (x - x0) / (x1 - x0);
        af->camber[k] = 0.5 * (zu + zl);
    }
    af->n = m;
    af->naca4 = 0;
    return 0;
}

double airfoil_camber_at(const airfoil_t *af, double x)
{
    x = fmin(1.0, fmax(0.0, x));
    if (af->naca4 > 0) {
        const int max_camber_pct = af->naca4 / 1000;            /* first digit: % chord */
        const int max_camber_pos = (af->naca4 / 100) % 10;       /* second: tenths of chord */
        const double mc = 0.01 * (double)max_camber_pct;
        const double pc = 0.1 * (double)max_camber_pos;
        if (mc == 0.0 || pc == 0.0) {
            return 0.0;
        }
        return (x < pc) ? mc / (pc * pc) * (2.0 * pc * x - x * x)
                        : mc / ((1.0 - pc) * (1.0 - pc)) * ((1.0 - 2.0 * pc) + 2.0 * pc * x - x * x);
    }
    if (af->n == 0) {
        return 0.0;
    }
    return interp(af->x, af->camber, af->n, x);
}
