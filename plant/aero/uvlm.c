#include "uvlm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NODE(u, i, j) ((i) * ((u)->ns + 1) + (j))
#define PANEL(u, i, j) ((i) * (u)->ns + (j))

/* Camber surface of the planform at rest: chord, sweep (quarter chord),
 * linear twist about the quarter chord, camber line scaled by the chord. */
static void build_surface(uvlm_t *u, const wing_config_t *cfg, const airfoil_t *af)
{
    const bool cosine = cfg->cosine_spacing;
    for (size_t j = 0; j <= u->ns; j++) {
        /* cosine: the half-wing's share of a full-span cosine spacing, dense at the tip */
        const double eta = cosine ? sin(0.5 * M_PI * (double)j / (double)u->ns) : (double)j / (double)u->ns;
        const wing_section_t section = wing_config_section(cfg, eta);
        for (size_t i = 0; i <= u->nc; i++) {
            const double xi = cosine ? 0.5 * (1.0 - cos(M_PI * (double)i / (double)u->nc)) : (double)i / (double)u->nc;
            const size_t k = NODE(u, i, j);
            wing_section_point(&section, xi, section.chord_m * airfoil_camber_at(af, xi), &u->sx[k], &u->sz[k]);
            u->sy[k] = cfg->semi_span_m * eta;
        }
    }
}

static void corner(const double *x, const double *y, const double *z, size_t k, double p[3])
{
    p[0] = x[k];
    p[1] = y[k];
    p[2] = z[k];
}

/* Rings, control points, normals and areas from the current surface. */
static void update_geometry(uvlm_t *u)
{
    const size_t nc = u->nc, ns = u->ns;
    for (size_t j = 0; j <= ns; j++) {
        for (size_t i = 0; i <= nc; i++) {
            const size_t k = NODE(u, i, j);
            /* a quarter of the way to the next node; past the trailing edge, a quarter of the last panel */
            const size_t a = (i < nc) ? k : NODE(u, nc - 1, j);
            const size_t b = (i < nc) ? NODE(u, i + 1, j) : k;
            u->rx[k] = u->sx[k] + 0.25 * (u->sx[b] - u->sx[a]);
            u->ry[k] = u->sy[k] + 0.25 * (u->sy[b] - u->sy[a]);
            u->rz[k] = u->sz[k] + 0.25 * (u->sz[b] - u->sz[a]);
        }
    }
    for (size_t i = 0; i < nc; i++) {
        for (size_t j = 0; j < ns; j++) {
            const size_t p = PANEL(u, i, j);
            const size_t A = NODE(u, i, j), B = NODE(u, i, j + 1), C = NODE(u, i + 1, j + 1), D = NODE(u, i + 1, j);
            u->cx[p] = 0.25 * (u->rx[A] + u->rx[B] + u->rx[C] + u->rx[D]);
            u->cy[p] = 0.25 * (u->ry[A] + u->ry[B] + u->ry[C] + u->ry[D]);
            u->cz[p] = 0.25 * (u->rz[A] + u->rz[B] + u->rz[C] + u->rz[D]);
            /* n = (C - A) x (B - D), normalised: up for a wing lying in the x-y plane */
            const double d1x = u->rx[C] - u->rx[A], d1y = u->ry[C] - u->ry[A], d1z = u->rz[C] - u->rz[A];
            const double d2x = u->rx[B] - u->rx[D], d2y = u->ry[B] - u->ry[D], d2z = u->rz[B] - u->rz[D];
            double nx = d1y * d2z - d1z * d2y, ny = d1z * d2x - d1x * d2z, nz = d1x * d2y - d1y * d2x;
            const double len = sqrt(nx * nx + ny * ny + nz * nz);
            nx /= len;
            ny /= len;
            nz /= len;
            u->nx[p] = nx;
            u->ny[p] = ny;
            u->nz[p] = nz;
            /* area of the ring (its diagonals' cross product / 2): the pressure jump
             * comes from the ring's own Gamma differences over the ring's lengths, so
             * dp * ring area is the Kutta-Joukowski force of its bound segment on any
             * spacing (on a uniform lattice it equals the panel's area) */
            const double ax = d1y * d2z - d1z * d2y, ay = d1z * d2x - d1x * d2z, az = d1x * d2y - d1y * d2x;
            u->area[p] = 0.5 * sqrt(ax * ax + ay * ay + az * az);
        }
    }
}

/*
 * The bound lattice as vortices for a step of dt: the rings, with their
 * trailing line moved back to the shed line (uvlm.h).  Before the first
 * step the flow there is the free stream and the trailing edge has not moved.
 */
static void place_shed_line(uvlm_t *u, const double vinf[3], double dt)
{
    const size_t nc = u->nc, ns = u->ns;
    const size_t nodes = (nc + 1) * (ns + 1);
    memcpy(u->bx, u->rx, nodes * sizeof *u->bx);
    memcpy(u->by, u->ry, nodes * sizeof *u->by);
    memcpy(u->bz, u->rz, nodes * sizeof *u->bz);
    const double s = u->shed_offset;
    const bool first = (u->steps == 0);
    for (size_t j = 0; j <= ns; j++) {
        const size_t k = NODE(u, nc, j);
        const double vx = first ? vinf[0] : u->te_u[j], vy = first ? vinf[1] : u->te_v[j];
        const double vz = first ? vinf[2] : u->te_w[j];
        const double mx = first ? 0.0 : u->rx[k] - u->te_x[j], my = first ? 0.0 : u->ry[k] - u->te_y[j];
        const double mz = first ? 0.0 : u->rz[k] - u->te_z[j];
        u->bx[k] += s * (vx * dt - mx);
        u->by[k] += s * (vy * dt - my);
        u->bz[k] += s * (vz * dt - mz);
    }
    if (u->symmetric) {
        u->by[NODE(u, nc, 0)] = 0.0; /* the root's node stays on the symmetry plane */
    }
}

/* A segment and, with symmetry, its mirror image about y = 0 carrying -gamma. */
static void add_segment(vortex_segs_t *s, bool symmetric, const double a[3], const double b[3], double gamma)
{
    if (gamma == 0.0) {
        return;
    }
    vortex_segs_add(s, a, b, gamma);
    if (symmetric) {
        const double ai[3] = {a[0], -a[1], a[2]}, bi[3] = {b[0], -b[1], b[2]};
        vortex_segs_add(s, ai, bi, -gamma);
    }
}

/* Which of a lattice's edges: all; the chordwise (trailing) ones; those on its first row of nodes (the wake's
 * edges that follow the trailing edge within a step); the rest. */
typedef enum { LATTICE_ALL, LATTICE_TRAILING, LATTICE_NEAR, LATTICE_FAR } lattice_part_t;

static bool lattice_keeps(lattice_part_t part, size_t node_row, bool chordwise)
{
    switch (part) {
    case LATTICE_TRAILING: return chordwise;
    case LATTICE_NEAR: return node_row == 0;
    case LATTICE_FAR: return node_row > 0;
    default: return true;
    }
}

/*
 * Edge-based segments of a lattice of rows x ns rings with nodes (x,y,z)
 * and ring strengths g: each edge once, with the net circulation of the
 * rings on both sides; `part` picks which edges (a chordwise edge by the
 * node row it starts from).
 */
static void add_lattice(vortex_segs_t *s, bool symmetric, size_t rows, size_t ns, const double *x, const double *y,
                        const double *z, const double *g, lattice_part_t part)
{
    double a[3], b[3];
    for (size_t i = 0; i <= rows; i++) {
        for (size_t j = 0; j < ns && lattice_keeps(part, i, false); j++) {
            const double ahead = (i > 0) ? g[(i - 1) * ns + j] : 0.0;
            const double here = (i < rows) ? g[i * ns + j] : 0.0;
            corner(x, y, z, i * (ns + 1) + j, a);
            corner(x, y, z, i * (ns + 1) + j + 1, b);
            add_segment(s, symmetric, a, b, here - ahead);
        }
    }
    for (size_t i = 0; i < rows; i++) {
        for (size_t j = 0; j <= ns && lattice_keeps(part, i, true); j++) {
            const double left = (j > 0) ? g[i * ns + j - 1] : 0.0;
            const double right = (j < ns) ? g[i * ns + j] : 0.0;
            corner(x, y, z, i * (ns + 1) + j, a);
            corner(x, y, z, (i + 1) * (ns + 1) + j, b);
            add_segment(s, symmetric, a, b, left - right);
        }
    }
}

/*
 * The wake as segments.  Until its first row is dropped, its far end is the
 * starting vortex, as it should be.  After that the rows dropped behind it
 * are represented by their trailing vorticity only: the last row's
 * chordwise edges continue as straight legs along the free stream (a
 * horseshoe lattice's semi-infinite legs), and its closing edge, which
 * would act as an artificial starting vortex wake_chords behind the wing
 * (it costs AR 20 about 1 % of its lift at 10 chords), is left out.
 */
#define UVLM_FAR_WAKE 1e4 /* panel chords: the legs' length, "infinite" */
static void add_wake(uvlm_t *u, const double vinf[3], const double *wgamma, lattice_part_t part)
{
    const size_t rows = u->wake_rows, ns = u->ns;
    if (rows == 0) {
        return;
    }
    if (!u->wake_truncated) {
        add_lattice(&u->segs, u->symmetric, rows, ns, u->wx, u->wy, u->wz, wgamma, part);
        return;
    }
    /* all edges but the closing one: the lattice of rows-1 rings, plus the last row's own edges */
    add_lattice(&u->segs, u->symmetric, rows - 1, ns, u->wx, u->wy, u->wz, wgamma, part);
    if (!lattice_keeps(part, rows - 1, false)) {
        return; /* the last row's edges and legs start on node row rows - 1 */
    }
    const double speed = sqrt(vinf[0] * vinf[0] + vinf[1] * vinf[1] + vinf[2] * vinf[2]);
    const double far = UVLM_FAR_WAKE * u->panel_chord / speed;
    const double *g = wgamma + (rows - 1) * ns;
    double a[3], b[3];
    for (size_t j = 0; j < ns; j++) {
        /* the last row's front edge is in the lattice above as a back edge; fix its net value */
        corner(u->wx, u->wy, u->wz, (rows - 1) * (ns + 1) + j, a);
        corner(u->wx, u->wy, u->wz, (rows - 1) * (ns + 1) + j + 1, b);
        add_segment(&u->segs, u->symmetric, a, b, g[j]);
    }
    for (size_t j = 0; j <= ns; j++) {
        const double left = (j > 0) ? g[j - 1] : 0.0;
        const double right = (j < ns) ? g[j] : 0.0;
        corner(u->wx, u->wy, u->wz, (rows - 1) * (ns + 1) + j, a);
        corner(u->wx, u->wy, u->wz, rows * (ns + 1) + j, b);
        add_segment(&u->segs, u->symmetric, a, b, left - right);
        const double c[3] = {b[0] + far * vinf[0], b[1] + far * vinf[1], b[2] + far * vinf[2]};
        add_segment(&u->segs, u->symmetric, b, c, left - right);
    }
}

static size_t lattice_segments(size_t rows, size_t ns)
{
    return (rows + 1) * ns + rows * (ns + 1);
}

void uvlm_destroy(uvlm_t *u)
{
    if (u == NULL) {
        return;
    }
    free(u->block);
    vortex_far_destroy(u->far);
    la_lu_destroy(u->lu);
    vortex_segs_free(&u->segs);
    free(u);
}

int uvlm_create(const wing_config_t *cfg, const airfoil_t *airfoil, size_t wake_rows_max, uvlm_t **out,
                char *err, size_t err_size)
{
    *out = NULL;
    uvlm_t *u = calloc(1, sizeof *u);
    if (u == NULL) {
        snprintf(err, err_size, "uvlm: out of memory");
        return -1;
    }
    u->nc = (size_t)cfg->chordwise_panels;
    u->ns = (size_t)cfg->spanwise_panels;
    u->n = u->nc * u->ns;
    u->symmetric = cfg->symmetric;
    u->induced_drag = true;
    u->rho = cfg->rho;
    u->panel_chord = wing_config_panel_chord(cfg);
    u->ref_area = (u->symmetric ? 2.0 : 1.0) * 0.5 * (cfg->root_chord_m + cfg->tip_chord_m) * cfg->semi_span_m;
    u->wake_rows_max = wake_rows_max;
    u->far_solved_at = SIZE_MAX; /* no solve yet: uvlm_solve_again sums the whole wake */
    u->shed_offset = cfg->shed_offset;
    u->wake_ab2 = cfg->wake_ab2;
    const size_t nodes = (u->nc + 1) * (u->ns + 1), n = u->n;
    const size_t wake_nodes = (wake_rows_max + 1) * (u->ns + 1);
    /* Every array in one zeroed block, carved up: allocation is all-or-nothing. */
    struct {
        double **p;
        size_t count;
    } arrays[] = {{&u->sx, nodes}, {&u->sy, nodes}, {&u->sz, nodes}, {&u->rx, nodes}, {&u->ry, nodes},
                  {&u->rz, nodes}, {&u->bx, nodes}, {&u->by, nodes}, {&u->bz, nodes}, {&u->te_x, u->ns + 1},
                  {&u->te_y, u->ns + 1}, {&u->te_z, u->ns + 1}, {&u->te_u, u->ns + 1}, {&u->te_v, u->ns + 1},
                  {&u->te_w, u->ns + 1}, {&u->mvx, n}, {&u->mvy, n}, {&u->mvz, n}, {&u->cx, n}, {&u->cy, n},
                  {&u->cz, n}, {&u->nx, n}, {&u->ny, n}, {&u->nz, n}, {&u->area, n}, {&u->gamma, n},
                  {&u->gamma_prev, n}, {&u->gamma_prev2, n}, {&u->dp, n}, {&u->fx, n}, {&u->fy, n}, {&u->fz, n},
                  {&u->wx, wake_nodes}, {&u->wy, wake_nodes}, {&u->wz, wake_nodes}, {&u->wpu, wake_nodes},
                  {&u->wpv, wake_nodes}, {&u->wpw, wake_nodes},
                  {&u->wgamma, wake_rows_max * u->ns + 1}, {&u->A, n * n}, {&u->rhs, n}, {&u->gw, n}, {&u->cpu, n}, {&u->cpv, n}, {&u->cpw, n}, {&u->cfu, n}, {&u->cfv, n}, {&u->cfw, n}, {&u->edge_infl, lattice_segments(u->nc, u->ns) * n},
                  {&u->vu, wake_nodes + 2 * n}, {&u->vv, wake_nodes + 2 * n}, {&u->vw, wake_nodes + 2 * n}};
    const size_t n_arrays = sizeof arrays / sizeof arrays[0];
    size_t total = 0;
    for (size_t k = 0; k < n_arrays; k++) {
        total += arrays[k].count;
    }
    u->block = calloc(total, sizeof(double));
    const size_t max_segs = 2 * (lattice_segments(u->nc, u->ns) + lattice_segments(wake_rows_max, u->ns) +
                                 3 * u->ns + 2);
    u->lu = la_lu_create(n);
    if (cfg->far_wake_theta > 0.0) {
        u->far = vortex_far_create(max_segs, (wake_nodes > n) ? wake_nodes : n, UVLM_FAR_CELL * u->panel_chord,
                                   cfg->far_wake_theta);
    }
    if (u->block == NULL || u->lu == NULL || vortex_segs_init(&u->segs, max_segs) != 0 ||
        (cfg->far_wake_theta > 0.0 && u->far == NULL)) {
        snprintf(err, err_size, "uvlm: out of memory for %zu panels and %zu wake rows", n, wake_rows_max);
        uvlm_destroy(u);
        return -1;
    }
    double *next = u->block;
    for (size_t k = 0; k < n_arrays; k++) {
        *arrays[k].p = next;
        next += arrays[k].count;
    }
    build_surface(u, cfg, airfoil);
    update_geometry(u);
    u->le_x = u->sx[0];
    u->le_z = u->sz[0];
    *out = u;
    return 0;
}

/*
 * The influence matrix, edge by edge: each lattice edge's normal velocity
 * at every control point is evaluated once (vectorised over the points),
 * then every ring's column is its four edges with their senses:
 * front (i, j->j+1) +, back (i+1, j->j+1) -, right chordwise (i->i+1, j+1) +,
 * left chordwise (i->i+1, j) -.
 */
static void build_influence(uvlm_t *u, double core2)
{
    const size_t nc = u->nc, ns = u->ns, n = u->n;
    const size_t spanwise = (nc + 1) * ns;
    double a[3], b[3];
    u->segs.n = 0;
    for (size_t i = 0; i <= nc; i++) {
        for (size_t j = 0; j < ns; j++) {
            corner(u->bx, u->by, u->bz, NODE(u, i, j), a);
            corner(u->bx, u->by, u->bz, NODE(u, i, j + 1), b);
            vortex_segs_add(&u->segs, a, b, 1.0);
        }
    }
    for (size_t i = 0; i < nc; i++) {
        for (size_t j = 0; j <= ns; j++) {
            corner(u->bx, u->by, u->bz, NODE(u, i, j), a);
            corner(u->bx, u->by, u->bz, NODE(u, i + 1, j), b);
            vortex_segs_add(&u->segs, a, b, 1.0);
        }
    }
    vortex_normal_influence(&u->segs, n, u->cx, u->cy, u->cz, u->nx, u->ny, u->nz, core2, u->symmetric,
                            u->edge_infl);
    u->seg_evals += (uint64_t)u->segs.n * n * (u->symmetric ? 2u : 1u);
    for (size_t i = 0; i < nc; i++) {
        for (size_t j = 0; j < ns; j++) {
            const double *front = u->edge_infl + (i * ns + j) * n;
            const double *back = u->edge_infl + ((i + 1) * ns + j) * n;
            const double *left = u->edge_infl + (spanwise + i * (ns + 1) + j) * n;
            const double *right = left + n;
            double *col = u->A + PANEL(u, i, j) * n;
            for (size_t q = 0; q < n; q++) {
                col[q] = front[q] - back[q] + right[q] - left[q];
            }
        }
    }
}

static int all_finite(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            return 0;
        }
    }
    return 1;
}

void uvlm_single_precision(uvlm_t *u, bool allowed)
{
    if (u->far != NULL) {
        vortex_far_single(u->far, allowed);
    }
}

void uvlm_set_gust(uvlm_t *u, uvlm_gust_t gust)
{
    u->gust = gust;
}

/* The gust at (x, z) at time t [m/s], normal to vinf (uvlm_gust_t); 0 in still air. */
static double gust_at(const uvlm_t *u, const double vinf[3], double speed, double t, double x, double z)
{
    if (u->gust.at == NULL) {
        return 0.0;
    }
    const double downstream = ((x - u->le_x) * vinf[0] + (z - u->le_z) * vinf[2]) / speed;
    return u->gust.at(u->gust.self, t - downstream / speed);
}

static void compute_loads(uvlm_t *u, const double vinf[3], double dt)
{
    const size_t nc = u->nc, ns = u->ns;
    const double speed = sqrt(vinf[0] * vinf[0] + vinf[1] * vinf[1] + vinf[2] * vinf[2]);
    const double dx = vinf[0] / speed, dz = vinf[2] / speed; /* drag direction (in x-z) */
    const double lx = -dz, lz = dx;                           /* lift direction: d x y */
    const double gx = lx, gz = lz;                            /* the gust's: normal to the stream, up */
    /* Downwash for CDi: the bound rings' chordwise (trailing) edges, their
     * trailing-edge segments and the whole wake.  The trailing-edge segment
     * and the wake's first spanwise edge coincide and nearly cancel; leaving
     * either out would put a bound vortex half a panel behind the last
     * control points. */
    double *du = u->vu + u->n, *dv = u->vv + u->n, *dw = u->vw + u->n;
    memset(du, 0, u->n * sizeof *du);
    memset(dv, 0, u->n * sizeof *dv);
    memset(dw, 0, u->n * sizeof *dw);
    if (u->induced_drag) {
        u->segs.n = 0;
        add_lattice(&u->segs, u->symmetric, nc, ns, u->bx, u->by, u->bz, u->gamma, LATTICE_TRAILING);
        for (size_t j = 0; j < ns; j++) {
            double a[3], b[3];
            corner(u->bx, u->by, u->bz, NODE(u, nc, j), a);
            corner(u->bx, u->by, u->bz, NODE(u, nc, j + 1), b);
            add_segment(&u->segs, u->symmetric, a, b, -u->gamma[PANEL(u, nc - 1, j)]);
        }
        add_wake(u, vinf, u->wgamma, LATTICE_ALL);
        const double core2 = pow(UVLM_CORE_BOUND * u->panel_chord, 2);
        vortex_induce(&u->segs, u->n, u->cx, u->cy, u->cz, core2, du, dv, dw);
        u->seg_evals += (uint64_t)u->segs.n * u->n;
    }
    double lift = 0.0, drag = 0.0, moment = 0.0;
    for (size_t i = 0; i < nc; i++) {
        for (size_t j = 0; j < ns; j++) {
            const size_t p = PANEL(u, i, j);
            const size_t A = NODE(u, i, j), B = NODE(u, i, j + 1), C = NODE(u, i + 1, j + 1), D = NODE(u, i + 1, j);
            /* chordwise and spanwise tangents of the ring */
            const double tix = 0.5 * (u->rx[D] + u->rx[C] - u->rx[A] - u->rx[B]);
            const double tiy = 0.5 * (u->ry[D] + u->ry[C] - u->ry[A] - u->ry[B]);
            const double tiz = 0.5 * (u->rz[D] + u->rz[C] - u->rz[A] - u->rz[B]);
            const double tjx = 0.5 * (u->rx[B] + u->rx[C] - u->rx[A] - u->rx[D]);
            const double tjy = 0.5 * (u->ry[B] + u->ry[C] - u->ry[A] - u->ry[D]);
            const double tjz = 0.5 * (u->rz[B] + u->rz[C] - u->rz[A] - u->rz[D]);
            const double dc = sqrt(tix * tix + tiy * tiy + tiz * tiz);
            const double db = sqrt(tjx * tjx + tjy * tjy + tjz * tjz);
            /* local kinematic + gust + wake-induced velocity (K&P eq. 13.148) */
            const double qx = vinf[0] + u->gw[p] * gx - u->mvx[p] + u->vu[p];
            const double qy = vinf[1] - u->mvy[p] + u->vv[p];
            const double qz = vinf[2] + u->gw[p] * gz - u->mvz[p] + u->vw[p];
            const double g = u->gamma[p];
            const double g_ahead = (i > 0) ? u->gamma[PANEL(u, i - 1, j)] : 0.0;
            /* Gamma's derivatives along the ring's two directions: backward
             * chordwise (the panel's own bound vortex), central spanwise (a
             * chordwise edge is shared by its two neighbours), 0 past the tip,
             * the mirror image across a symmetry plane. */
            const double g_in = (j > 0) ? u->gamma[PANEL(u, i, j - 1)] : (u->symmetric ? g : 0.0);
            const double g_out = (j + 1 < ns) ? u->gamma[PANEL(u, i, j + 1)] : 0.0;
            const double d1 = (g - g_ahead) / dc;
            const double d2 = 0.5 * (g_out - g_in) / db;
            /* The surface gradient G from its components along the two
             * (possibly skewed, on swept panels) directions: G.ti = d1,
             * G.tj = d2.  K&P's (Q.ti) d1 + (Q.tj) d2 holds only for
             * orthogonal directions; on a 45 deg swept lattice it is 1.7 %
             * off the Kutta-Joukowski lift. */
            const double cij = (tix * tjx + tiy * tjy + tiz * tjz) / (dc * db);
            const double ga = (d1 - cij * d2) / (1.0 - cij * cij);
            const double gb = (d2 - cij * d1) / (1.0 - cij * cij);
            const double q_grad = ga * (qx * tix + qy * tiy + qz * tiz) / dc + gb * (qx * tjx + qy * tjy + qz * tjz) / db;
            /* second-order backward difference once two past values exist (BDF2): the
             * first-order one lags by dt/2 and, in harmonic motion, overstates the
             * lift by several per cent at 40 steps a period */
            const double dgdt = (u->steps >= 2)
                                    ? (3.0 * g - 4.0 * u->gamma_prev[p] + u->gamma_prev2[p]) / (2.0 * dt)
                                    : (g - u->gamma_prev[p]) / dt;
            const double dp = u->rho * (q_grad + dgdt);
            u->dp[p] = dp;
            u->fx[p] = dp * u->area[p] * u->nx[p];
            u->fy[p] = dp * u->area[p] * u->ny[p];
            u->fz[p] = dp * u->area[p] * u->nz[p];
            lift += u->fx[p] * lx + u->fz[p] * lz;
            moment += (u->fx[p] * lx + u->fz[p] * lz) * u->cy[p];
            /* K&P eq. 13.149: downwash of the trailing lines times the chordwise vortex, plus the unsteady term */
            const double w_ind = du[p] * lx + dw[p] * lz;
            const double sin_a = u->nx[p] * dx + u->nz[p] * dz;
            drag += u->rho * (-w_ind * (g - g_ahead) * db + dgdt * u->area[p] * sin_a);
        }
    }
    const double halves = u->symmetric ? 2.0 : 1.0;
    const double q_ref = 0.5 * u->rho * speed * speed * u->ref_area;
    u->lift_n = halves * lift;
    u->root_moment_nm = moment;
    u->drag_n = u->induced_drag ? halves * drag : (double)NAN;
    u->cl = u->lift_n / q_ref;
    u->cdi = u->drag_n / q_ref;
}

/* The newest wake row lies on the shed line. */
static void attach_wake_to_trailing_edge(uvlm_t *u)
{
    for (size_t j = 0; j <= u->ns; j++) {
        const size_t k = NODE(u, u->nc, j);
        u->wx[j] = u->bx[k];
        u->wy[j] = u->by[k];
        u->wz[j] = u->bz[k];
    }
}

/* What the next step's shed line starts from: where the trailing edge is and the flow's velocity there
 * (row 0's front nodes, on the shed line, as the convection has just taken them in vu, vv, vw). */
static void remember_trailing_edge(uvlm_t *u)
{
    for (size_t j = 0; j <= u->ns; j++) {
        const size_t k = NODE(u, u->nc, j);
        u->te_x[j] = u->rx[k];
        u->te_y[j] = u->ry[k];
        u->te_z[j] = u->rz[k];
        u->te_u[j] = u->vu[j];
        u->te_v[j] = u->vv[j];
        u->te_w[j] = u->vw[j];
    }
}

/* The velocity of u->segs (wing and wake) at the np wake nodes, added to (vu, vv, vw): the far cells
 * expanded when the config asks for it. */
static void induce_at_wake(uvlm_t *u, size_t np, double core2)
{
    if (u->far != NULL && vortex_far_induce(u->far, &u->segs, np, u->wx, u->wy, u->wz, core2, u->vu, u->vv, u->vw) == 0) {
        size_t direct, expansions;
        vortex_far_counts(u->far, &direct, &expansions);
        u->seg_evals += direct;
        return;
    }
    vortex_induce(&u->segs, np, u->wx, u->wy, u->wz, core2, u->vu, u->vv, u->vw);
    u->seg_evals += (uint64_t)u->segs.n * np;
}

/* Move every wake node with the local velocity, then shed a new row at the trailing edge. */
static void convect_and_shed(uvlm_t *u, const double vinf[3], double dt)
{
    const size_t ns = u->ns, rows = u->wake_rows;
    const size_t nodes = (rows + 1) * (ns + 1);
    const double speed = sqrt(vinf[0] * vinf[0] + vinf[1] * vinf[1] + vinf[2] * vinf[2]);
    const double gx = -vinf[2] / speed, gz = vinf[0] / speed, t = u->time_s + dt; /* the solution's time */
    if (rows > 0) {
        u->segs.n = 0;
        add_lattice(&u->segs, u->symmetric, u->nc, ns, u->bx, u->by, u->bz, u->gamma, LATTICE_ALL);
        add_wake(u, vinf, u->wgamma, LATTICE_ALL);
        for (size_t k = 0; k < nodes; k++) {
            const double w = gust_at(u, vinf, speed, t, u->wx[k], u->wz[k]);
            u->vu[k] = vinf[0] + w * gx;
            u->vv[k] = vinf[1];
            u->vw[k] = vinf[2] + w * gz;
        }
        const double core2 = pow(UVLM_CORE_WAKE * u->panel_chord, 2);
        induce_at_wake(u, nodes, core2);
        remember_trailing_edge(u);
        const size_t with_past = u->wake_ab2 ? u->wake_prev_rows * (ns + 1) : 0;
        for (size_t k = 0; k < nodes; k++) {
            const double cu = (k < with_past) ? 1.5 * u->vu[k] - 0.5 * u->wpu[k] : u->vu[k];
            const double cv = (k < with_past) ? 1.5 * u->vv[k] - 0.5 * u->wpv[k] : u->vv[k];
            const double cw = (k < with_past) ? 1.5 * u->vw[k] - 0.5 * u->wpw[k] : u->vw[k];
            u->wx[k] += cu * dt;
            u->wy[k] += cv * dt;
            u->wz[k] += cw * dt;
        }
        if (u->symmetric) {
            /* nodes on the symmetry plane stay on it */
            for (size_t r = 0; r <= rows; r++) {
                u->wy[r * (ns + 1)] = 0.0;
            }
        }
    } else {
        /* the first row: the shed line convected by the free stream alone */
        for (size_t j = 0; j <= ns; j++) {
            const size_t k = NODE(u, u->nc, j);
            const double w = gust_at(u, vinf, speed, t, u->bx[k], u->bz[k]);
            u->vu[j] = vinf[0] + w * gx;
            u->vv[j] = vinf[1];
            u->vw[j] = vinf[2] + w * gz;
            u->wx[j] = u->bx[k] + u->vu[j] * dt;
            u->wy[j] = u->by[k] + u->vv[j] * dt;
            u->wz[j] = u->bz[k] + u->vw[j] * dt;
        }
        remember_trailing_edge(u);
    }
    /* shift rows back by one (dropping the oldest when full) and attach row 0 at the trailing edge */
    const size_t keep_rings = (rows + 1 > u->wake_rows_max) ? u->wake_rows_max - 1 : rows;
    if (keep_rings < rows) {
        u->wake_truncated = true;
    }
    const size_t keep_node_rows = (rows == 0) ? 1 : keep_rings + 1;
    memmove(u->wx + (ns + 1), u->wx, keep_node_rows * (ns + 1) * sizeof *u->wx);
    memmove(u->wy + (ns + 1), u->wy, keep_node_rows * (ns + 1) * sizeof *u->wy);
    memmove(u->wz + (ns + 1), u->wz, keep_node_rows * (ns + 1) * sizeof *u->wz);
    /* each node's velocity moves with it; the new row 0 takes the old row 0's (the flow at the
     * trailing edge a step ago) */
    memcpy(u->wpu + (ns + 1), u->vu, keep_node_rows * (ns + 1) * sizeof *u->wpu);
    memcpy(u->wpv + (ns + 1), u->vv, keep_node_rows * (ns + 1) * sizeof *u->wpv);
    memcpy(u->wpw + (ns + 1), u->vw, keep_node_rows * (ns + 1) * sizeof *u->wpw);
    memcpy(u->wpu, u->vu, (ns + 1) * sizeof *u->wpu);
    memcpy(u->wpv, u->vv, (ns + 1) * sizeof *u->wpv);
    memcpy(u->wpw, u->vw, (ns + 1) * sizeof *u->wpw);
    u->wake_prev_rows = keep_node_rows + 1;
    memmove(u->wgamma + ns, u->wgamma, keep_rings * ns * sizeof *u->wgamma);
    attach_wake_to_trailing_edge(u);
    for (size_t j = 0; j < ns; j++) {
        u->wgamma[j] = u->gamma[PANEL(u, u->nc - 1, j)]; /* Kutta: the trailing-edge circulation sheds */
    }
    u->wake_rows = (rows == 0) ? 1 : keep_rings + 1;
}

/* The circulations that cancel the normal velocity (free stream, gust gw, surface motion, the wake's vu, vv,
 * vw at the control points) with the factored influence matrix, and their loads. */
static int solve_and_load(uvlm_t *u, const double vinf[3], double dt)
{
    const size_t n = u->n;
    const double speed = sqrt(vinf[0] * vinf[0] + vinf[1] * vinf[1] + vinf[2] * vinf[2]);
    const double gx = -vinf[2] / speed, gz = vinf[0] / speed;
    for (size_t q = 0; q < n; q++) {
        const double vx = vinf[0] + u->gw[q] * gx - u->mvx[q] + u->vu[q];
        const double vy = vinf[1] - u->mvy[q] + u->vv[q];
        const double vz = vinf[2] + u->gw[q] * gz - u->mvz[q] + u->vw[q];
        u->rhs[q] = -(vx * u->nx[q] + vy * u->ny[q] + vz * u->nz[q]);
    }
    memcpy(u->gamma, u->rhs, n * sizeof *u->gamma);
    if (la_lu_solve(u->lu, u->gamma, 1) != LA_OK) {
        return -1;
    }
    if (!all_finite(u->gamma, n)) {
        return -2;
    }
    compute_loads(u, vinf, dt);
    return 0;
}

/* uvlm_solve, or with far_again the velocity of the wake's rows behind its first at the control points kept
 * from the last uvlm_solve, and with matrix_again its factored influence matrix too (uvlm_solve_again). */
static int solve_surface(uvlm_t *u, const double vinf[3], double dt, bool far_again, bool matrix_again)
{
    const size_t n = u->n;
    const size_t nodes = (u->nc + 1) * (u->ns + 1);
    if (!all_finite(u->sx, nodes) || !all_finite(u->sy, nodes) || !all_finite(u->sz, nodes) ||
        !all_finite(u->mvx, n) || !all_finite(u->mvy, n) || !all_finite(u->mvz, n)) {
        return -2; /* a diverged structure: say so before it turns into a "singular" matrix */
    }
    update_geometry(u);
    place_shed_line(u, vinf, dt);
    if (u->wake_rows > 0) {
        attach_wake_to_trailing_edge(u); /* the trailing edge may have moved since it shed */
    }
    const double core2 = pow(UVLM_CORE_BOUND * u->panel_chord, 2);
    if (!matrix_again) {
        build_influence(u, core2);
        if (la_lu_factor(u->lu, u->A) != LA_OK) {
            return -1;
        }
    }
    /* wake-induced velocity at the control points: the edges off the first node row (they do not move
     * within a step), then the first row's, which follow the trailing edge */
    if (!far_again) {
        u->far_solved_at = u->steps;
        u->segs.n = 0;
        add_wake(u, vinf, u->wgamma, LATTICE_FAR);
        memset(u->cfu, 0, n * sizeof *u->cfu);
        memset(u->cfv, 0, n * sizeof *u->cfv);
        memset(u->cfw, 0, n * sizeof *u->cfw);
        vortex_induce(&u->segs, n, u->cx, u->cy, u->cz, core2, u->cfu, u->cfv, u->cfw);
        u->seg_evals += (uint64_t)u->segs.n * n;
    }
    memcpy(u->vu, u->cfu, n * sizeof *u->vu);
    memcpy(u->vv, u->cfv, n * sizeof *u->vv);
    memcpy(u->vw, u->cfw, n * sizeof *u->vw);
    u->segs.n = 0;
    add_wake(u, vinf, u->wgamma, LATTICE_NEAR);
    vortex_induce(&u->segs, n, u->cx, u->cy, u->cz, core2, u->vu, u->vv, u->vw);
    u->seg_evals += (uint64_t)u->segs.n * n;
    memcpy(u->cpu, u->vu, n * sizeof *u->cpu);
    memcpy(u->cpv, u->vv, n * sizeof *u->cpv);
    memcpy(u->cpw, u->vw, n * sizeof *u->cpw);
    const double speed = sqrt(vinf[0] * vinf[0] + vinf[1] * vinf[1] + vinf[2] * vinf[2]);
    for (size_t q = 0; q < n; q++) {
        u->gw[q] = gust_at(u, vinf, speed, u->time_s + dt, u->cx[q], u->cz[q]);
    }
    return solve_and_load(u, vinf, dt);
}

int uvlm_solve(uvlm_t *u, const double vinf[3], double dt)
{
    return solve_surface(u, vinf, dt, false, false);
}

int uvlm_solve_again(uvlm_t *u, const double vinf[3], double dt, uvlm_keep_t keep)
{
    const bool this_step = (u->far_solved_at == u->steps);
    return solve_surface(u, vinf, dt, this_step, this_step && keep == UVLM_KEEP_MATRIX);
}

int uvlm_resolve(uvlm_t *u, const double vinf[3], double dt, const double *dgamma)
{
    const size_t n = u->n;
    memcpy(u->vu, u->cpu, n * sizeof *u->vu);
    memcpy(u->vv, u->cpv, n * sizeof *u->vv);
    memcpy(u->vw, u->cpw, n * sizeof *u->vw);
    if (dgamma != NULL) {
        u->segs.n = 0;
        add_wake(u, vinf, dgamma, LATTICE_ALL);
        vortex_induce(&u->segs, n, u->cx, u->cy, u->cz, pow(UVLM_CORE_BOUND * u->panel_chord, 2), u->vu, u->vv,
                      u->vw);
        u->seg_evals += (uint64_t)u->segs.n * n;
    }
    return solve_and_load(u, vinf, dt);
}

int uvlm_advance(uvlm_t *u, const double vinf[3], double dt)
{
    convect_and_shed(u, vinf, dt);
    memcpy(u->gamma_prev2, u->gamma_prev, u->n * sizeof *u->gamma);
    memcpy(u->gamma_prev, u->gamma, u->n * sizeof *u->gamma);
    u->time_s += dt;
    u->steps++;
    const size_t wake_nodes = (u->wake_rows + 1) * (u->ns + 1);
    if (!all_finite(u->wx, wake_nodes) || !all_finite(u->wy, wake_nodes) || !all_finite(u->wz, wake_nodes)) {
        return -2;
    }
    return 0;
}

int uvlm_step(uvlm_t *u, const double vinf[3], double dt)
{
    const int rc = uvlm_solve(u, vinf, dt);
    return (rc != 0) ? rc : uvlm_advance(u, vinf, dt);
}

double uvlm_strip_lift(const uvlm_t *u, size_t j, const double vinf[3])
{
    const double speed = sqrt(vinf[0] * vinf[0] + vinf[1] * vinf[1] + vinf[2] * vinf[2]);
    const double lx = -vinf[2] / speed, lz = vinf[0] / speed;
    double lift = 0.0;
    for (size_t i = 0; i < u->nc; i++) {
        const size_t p = PANEL(u, i, j);
        lift += u->fx[p] * lx + u->fz[p] * lz;
    }
    const double width = u->sy[NODE(u, 0, j + 1)] - u->sy[NODE(u, 0, j)];
    return lift / width;
}
