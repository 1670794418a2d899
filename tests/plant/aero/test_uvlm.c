/*
 * The vortex-lattice method against the classics (docs/VALIDATION.md).  Longer
 * sweeps live in `make validate`; these take seconds.
 */
#include "sf_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "classics.h"
#include "steady.h"
#include "uvlm.h"
#include "vortex.h"

static wing_config_t flat_wing(double aspect_ratio, int nc, int ns, bool symmetric)
{
    wing_config_t c = classics_flat_wing(aspect_ratio, nc, ns);
    c.symmetric = symmetric;
    return c;
}

static double cl_alpha(const wing_config_t *c, double alpha_deg)
{
    const double a = classics_cl_alpha(c, alpha_deg);
    if (!isfinite(a)) {
        fail_msg("steady_solve failed");
    }
    return a;
}

static void test_biot_savart_infinite_line_limit(void **state)
{
    (void)state;
    /* A long straight segment gives G/(2 pi h) at its middle, perpendicular to both. */
    const double a[3] = {0, -1e4, 0}, b[3] = {0, 1e4, 0}, p[3] = {0.5, 0, 0};
    double v[3];
    vortex_segment_velocity(a, b, 2.0, p, 0.0, v);
    assert_double_near(v[2], -2.0 / (2 * M_PI * 0.5), 1e-8);
    assert_double_near(v[0], 0.0, 1e-15);
    /* on the axis and at an end point: zero, not NaN */
    const double on_axis[3] = {0, 2e4, 0};
    vortex_segment_velocity(a, b, 1.0, on_axis, 0.0, v);
    assert_true(v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0);
    vortex_segment_velocity(a, b, 1.0, a, 0.0, v);
    assert_true(v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0);
    /* the core: finite inside, unchanged far outside (relative (rc/h)^2) */
    const double near[3] = {1e-3, 0, 0};
    vortex_segment_velocity(a, b, 1.0, near, 0.01 * 0.01, v);
    assert_true(isfinite(v[2]) && fabs(v[2]) < 1.0 / (2 * M_PI * 0.01));
    vortex_segment_velocity(a, b, 1.0, p, 1e-3 * 1e-3, v);
    assert_double_near(v[2] * (2 * M_PI * 0.5), -1.0, 5e-6);
}

static void test_simd_kernel_matches_portable(void **state)
{
    (void)state;
    /* The AVX2 kernel (FMA contraction, reordered dot product) and the
     * portable one agree to 1e-12 of the field's scale on scattered points,
     * some of them on segment end points and axes. */
    enum { NSEG = 300, NP = 203 };
    vortex_segs_t s;
    assert_int_equal(vortex_segs_init(&s, NSEG), 0);
    unsigned seed = 12345u;
    double px[NP], py[NP], pz[NP];
    for (int k = 0; k < NSEG; k++) {
        double a[3], b[3];
        for (int d = 0; d < 3; d++) {
            seed = seed * 1103515245u + 12345u;
            a[d] = (double)(seed >> 16) / 65536.0 * 4.0 - 2.0;
            seed = seed * 1103515245u + 12345u;
            b[d] = a[d] + (double)(seed >> 16) / 65536.0 - 0.5;
        }
        vortex_segs_add(&s, a, b, 1.0 + 0.01 * k);
    }
    for (int i = 0; i < NP; i++) {
        seed = seed * 1103515245u + 12345u;
        px[i] = (double)(seed >> 16) / 65536.0 * 4.0 - 2.0;
        seed = seed * 1103515245u + 12345u;
        py[i] = (double)(seed >> 16) / 65536.0 * 4.0 - 2.0;
        seed = seed * 1103515245u + 12345u;
        pz[i] = (double)(seed >> 16) / 65536.0 * 4.0 - 2.0;
    }
    px[0] = s.ax[3], py[0] = s.ay[3], pz[0] = s.az[3]; /* an end point */
    px[1] = 0.5 * (s.ax[4] + s.bx[4]), py[1] = 0.5 * (s.ay[4] + s.by[4]), pz[1] = 0.5 * (s.az[4] + s.bz[4]);
    double u1[NP] = {0}, v1[NP] = {0}, w1[NP] = {0}, u2[NP] = {0}, v2[NP] = {0}, w2[NP] = {0};
    const double core2 = 1e-4;
    assert_int_equal(vortex_induce_on("portable", &s, NP, px, py, pz, core2, u1, v1, w1), 0);
    if (vortex_induce_on("avx2", &s, NP, px, py, pz, core2, u2, v2, w2) != 0) {
        print_message("no AVX2+FMA here: only the portable kernel runs\n");
        vortex_segs_free(&s);
        return;
    }
    double scale = 0.0, worst = 0.0;
    for (int i = 0; i < NP; i++) {
        scale = fmax(scale, fabs(u1[i]) + fabs(v1[i]) + fabs(w1[i]));
    }
    for (int i = 0; i < NP; i++) {
        worst = fmax(worst, fabs(u1[i] - u2[i]) + fabs(v1[i] - v2[i]) + fabs(w1[i] - w2[i]));
    }
    print_message("avx2 vs portable: max difference %.2e of a field scale %.3g\n", worst / scale, scale);
    assert_true(worst <= 1e-12 * scale);

    /* The AVX-512VL kernel (refined 1/sqrt and reciprocal estimates): within
     * 1e-6 of the portable kernel at every point, 1e-9 of the field's scale. */
    double u3[NP] = {0}, v3[NP] = {0}, w3[NP] = {0};
    if (vortex_induce_on("avx512", &s, NP, px, py, pz, core2, u3, v3, w3) != 0) {
        print_message("no AVX-512VL here: its kernel is not checked\n");
        vortex_segs_free(&s);
        return;
    }
    double worst_scale = 0.0, worst_point = 0.0;
    for (int i = 0; i < NP; i++) {
        const double diff = fabs(u1[i] - u3[i]) + fabs(v1[i] - v3[i]) + fabs(w1[i] - w3[i]);
        const double size = fabs(u1[i]) + fabs(v1[i]) + fabs(w1[i]);
        worst_scale = fmax(worst_scale, diff / scale);
        if (size > 1e-3 * scale) { /* relative to a value that is not itself a cancellation residue */
            worst_point = fmax(worst_point, diff / size);
        }
        assert_true(isfinite(u3[i]) && isfinite(v3[i]) && isfinite(w3[i]));
    }
    print_message("avx512 vs portable: max difference %.2e of the field scale, %.2e pointwise\n", worst_scale,
                  worst_point);
    assert_true(worst_scale <= 1e-9);
    assert_true(worst_point <= 1e-6);
    vortex_segs_free(&s);
}

/*
 * The influence matrix's normal velocities, with the mirror image, as each kernel forms them: the AVX-512
 * kernel (estimates refined to the rounding) and the AVX2 one agree with the portable one to 1e-13 of
 * each coefficient's scale, on 203 points (a partial last vector: its loads and stores are masked, and
 * nothing is written past the last row).
 */
static void test_every_kernel_forms_the_same_influence(void **state)
{
    (void)state;
    enum { NSEG = 60, NP = 203 };
    vortex_segs_t s;
    assert_int_equal(vortex_segs_init(&s, NSEG), 0);
    unsigned seed = 777u;
    double px[NP], py[NP], pz[NP], nx[NP], ny[NP], nz[NP];
    for (int k = 0; k < NSEG; k++) {
        double a[3], b[3];
        for (int d = 0; d < 3; d++) {
            seed = seed * 1103515245u + 12345u;
            a[d] = (double)(seed >> 16) / 65536.0 * 2.0 + (d == 1 ? 0.1 : -1.0);
            seed = seed * 1103515245u + 12345u;
            b[d] = a[d] + (double)(seed >> 16) / 65536.0 * 0.5 - 0.25;
        }
        vortex_segs_add(&s, a, b, 1.0);
    }
    for (int i = 0; i < NP; i++) {
        seed = seed * 1103515245u + 12345u;
        px[i] = (double)(seed >> 16) / 65536.0 * 2.0 - 1.0;
        seed = seed * 1103515245u + 12345u;
        py[i] = (double)(seed >> 16) / 65536.0 * 2.0 + 0.05;
        seed = seed * 1103515245u + 12345u;
        pz[i] = (double)(seed >> 16) / 65536.0 * 2.0 - 1.0;
        const double len = sqrt(px[i] * px[i] + py[i] * py[i] + pz[i] * pz[i]) + 1.0;
        nx[i] = px[i] / len, ny[i] = py[i] / len, nz[i] = sqrt(1.0 - nx[i] * nx[i] - ny[i] * ny[i]);
    }
    px[0] = s.ax[5], py[0] = s.ay[5], pz[0] = s.az[5]; /* an end point: 0 from that segment */
    const size_t cells = (size_t)NSEG * NP;
    double *out = calloc(4 * (cells + 4), sizeof *out);
    assert_non_null(out);
    const char *chosen = vortex_kernel_name(), *names[] = {"portable", "avx2", "avx512"};
    bool ran[3] = {false, false, false};
    for (size_t k = 0; k < 3; k++) {
        double *mine = out + k * (cells + 4);
        mine[cells] = 42.0; /* past the last row */
        if (vortex_use_kernel(names[k]) != 0) {
            print_message("no %s here: its influence is not checked\n", names[k]);
            continue;
        }
        vortex_normal_influence(&s, NP, px, py, pz, nx, ny, nz, 1e-6, true, mine);
        assert_true(mine[cells] == 42.0);
        ran[k] = true;
    }
    assert_int_equal(vortex_use_kernel(chosen), 0);
    for (size_t k = 1; k < 3; k++) {
        const double *mine = out + k * (cells + 4);
        double worst = 0.0;
        for (size_t c = 0; c < cells && ran[k]; c++) {
            worst = fmax(worst, fabs(mine[c] - out[c]) / (1.0 + fabs(out[c])));
        }
        print_message("%s vs portable influence: worst %.2e\n", names[k], worst);
        assert_true(worst <= 1e-13);
    }
    /* the mirror is in: without it the coefficients differ by more than that */
    double *lone = out + 3 * (cells + 4), far = 0.0;
    vortex_normal_influence(&s, NP, px, py, pz, nx, ny, nz, 1e-6, false, lone);
    for (size_t c = 0; c < cells; c++) {
        far = fmax(far, fabs(lone[c] - out[c]));
    }
    assert_true(far > 1e-3);
    free(out);
    vortex_segs_free(&s);
}

static void test_symmetry_equals_explicit_full_wing(void **state)
{
    (void)state;
    /* half wing + image vs the whole span meshed explicitly, same lattice */
    const wing_config_t half = flat_wing(6.0, 3, 6, true);
    wing_config_t full = flat_wing(12.0, 3, 12, false);
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *h, *f;
    char err[256];
    assert_int_equal(uvlm_create(&half, &af, 20, &h, err, sizeof err), 0);
    assert_int_equal(uvlm_create(&full, &af, 20, &f, err, sizeof err), 0);
    const size_t nodes = (f->nc + 1) * (f->ns + 1);
    for (size_t k = 0; k < nodes; k++) {
        f->sy[k] -= 3.0; /* span -3 .. 3 */
    }
    const double a = 4.0 * M_PI / 180.0, vinf[3] = {10.0 * cos(a), 0.0, 10.0 * sin(a)};
    for (int step = 0; step < 15; step++) {
        assert_int_equal(uvlm_step(h, vinf, 0.1 / 3.0), 0);
        assert_int_equal(uvlm_step(f, vinf, 0.1 / 3.0), 0);
    }
    double worst = 0.0;
    for (size_t i = 0; i < h->nc; i++) {
        for (size_t j = 0; j < h->ns; j++) {
            const double gh = h->gamma[i * h->ns + j];
            const double gf = f->gamma[i * f->ns + f->ns / 2 + j];
            const double gm = f->gamma[i * f->ns + f->ns / 2 - 1 - j]; /* its mirror */
            worst = fmax(worst, fmax(fabs(gh - gf), fabs(gh - gm)) / fabs(gh));
        }
    }
    print_message("symmetric half wing vs full wing: max relative Gamma difference %.2e\n", worst);
    assert_true(worst < 1e-10);
    assert_double_near(h->cl, f->cl, 1e-10 * fabs(f->cl));
    uvlm_destroy(h);
    uvlm_destroy(f);
}

static void test_rectangular_cl_alpha(void **state)
{
    (void)state;
    /* docs/VALIDATION.md converged lifting-surface values; coarse grids converge from above */
    const double ar[3] = {4.0, 8.0, 20.0}, ref[3] = {3.609, 4.585, 5.433};
    for (int k = 0; k < 3; k++) {
        const wing_config_t fine = flat_wing(ar[k], 5, 25, true);
        const wing_config_t coarse = flat_wing(ar[k], 5, 10, true);
        const double a_fine = cl_alpha(&fine, 2.0), a_coarse = cl_alpha(&coarse, 2.0);
        print_message("AR %4.1f: CL_alpha %.4f (5x25), %.4f (5x10), reference %.3f: error %+.2f %%\n", ar[k], a_fine,
                      a_coarse, ref[k], 100 * (a_fine / ref[k] - 1));
        assert_double_near(a_fine / ref[k], 1.0, 0.04);
        assert_true(fabs(a_fine - ref[k]) < fabs(a_coarse - ref[k])); /* refining the span helps */
    }
}

static void test_cosine_spacing(void **state)
{
    (void)state;
    /* The same wing on a cosine lattice: as accurate (within the 4 % bar) and
     * a genuinely different lattice (not the uniform answer). */
    wing_config_t uni = flat_wing(8.0, 5, 25, true);
    wing_config_t cos_ = uni;
    cos_.cosine_spacing = true;
    const double a_uni = cl_alpha(&uni, 2.0), a_cos = cl_alpha(&cos_, 2.0);
    print_message("AR 8 CL_alpha: uniform %.4f, cosine %.4f (reference 4.585)\n", a_uni, a_cos);
    assert_double_near(a_cos / 4.585, 1.0, 0.04);
    assert_true(fabs(a_cos - a_uni) > 1e-4);
}

static void test_bertin_cummings_swept_wing(void **state)
{
    (void)state;
    /* AR 5, taper 1, 45 deg quarter-chord sweep, 1 x 4 per semi-span: the
     * horseshoe VLM gives 3.443 /rad.  Rings with a long, nearly flat wake
     * (small alpha, 60 chords) are the same lattice. */
    wing_config_t c = flat_wing(5.0, 1, 4, true);
    c.sweep_deg = 45.0;
    c.wake_chords = 60.0;
    const double a = cl_alpha(&c, 0.5);
    print_message("Bertin & Cummings: CL_alpha %.4f /rad (reference 3.443): error %+.3f %%\n", a,
                  100 * (a / 3.443 - 1));
    assert_double_near(a / 3.443, 1.0, 0.005);
}

static void test_impulsive_start_shape(void **state)
{
    (void)state;
    /* K&P 13.12: a first-step spike (never tested), a minimum near
     * Ut/c = 0.5-1, then a monotonic rise; at Ut/c = 10 within 3 % of steady.
     * The wake holds 30 chords: the rise is checked while the whole wake,
     * starting vortex included, is still there. */
    const double ar[3] = {4.0, 8.0, 20.0};
    for (int k = 0; k < 3; k++) {
        wing_config_t c = flat_wing(ar[k], 5, 13, true);
        airfoil_t af;
        airfoil_flat(&af);
        uvlm_t *u;
        char err[256];
        assert_int_equal(uvlm_create(&c, &af, 150, &u, err, sizeof err), 0);
        const double a = 5.0 * M_PI / 180.0, vinf[3] = {cos(a), 0.0, sin(a)};
        const double dt = 0.2; /* 1/5 chord a step */
        double cl[201];
        for (int s = 1; s <= 200; s++) {
            assert_int_equal(uvlm_step(u, vinf, dt), 0);
            cl[s] = u->cl;
        }
        int min_at = 2;
        for (int s = 2; s <= 50; s++) {
            if (cl[s] < cl[min_at]) {
                min_at = s;
            }
        }
        const double min_s = min_at * dt;
        for (int s = min_at; s < 150; s++) {
            if (cl[s + 1] < cl[s] - 1e-9) {
                fail_msg("AR %g: CL falls at Ut/c = %.1f", ar[k], (s + 1) * dt);
            }
        }
        const double ratio = cl[50] / cl[200];
        print_message("AR %4.1f: CL minimum %.4f at Ut/c = %.1f, CL(10)/CL(40) = %.4f, CL(30) %.5f -> CL(40) %.5f\n",
                      ar[k], cl[min_at], min_s, ratio, cl[150], cl[200]);
        assert_true(min_s >= 0.2 && min_s <= 1.0);
        assert_true(ratio > 0.97 && ratio < 1.0);
        uvlm_destroy(u);
    }
}

static void test_free_wake_rolls_up_and_stays_finite(void **state)
{
    (void)state;
    wing_config_t c = flat_wing(8.0, 5, 25, true);
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *u;
    char err[256];
    assert_int_equal(uvlm_create(&c, &af, 50, &u, err, sizeof err), 0);
    const double a = 8.0 * M_PI / 180.0, vinf[3] = {10.0 * cos(a), 0.0, 10.0 * sin(a)};
    for (int s = 0; s < 300; s++) {
        assert_int_equal(uvlm_step(u, vinf, 0.02), 0);
    }
    /* 30 rows (6 chords) downstream the tip line has moved inboard and up past the sheet */
    const size_t ns = u->ns, row = 30;
    const double tip_y = u->wy[row * (ns + 1) + ns], tip_z = u->wz[row * (ns + 1) + ns];
    const double mid_z = u->wz[row * (ns + 1) + ns / 2];
    print_message("wake row %zu: tip node y = %.3f (span %.1f), z = %.3f above the mid-span sheet\n", row, tip_y,
                  c.semi_span_m, tip_z - mid_z);
    assert_true(tip_y < c.semi_span_m - 0.05);
    assert_true(tip_z > mid_z + 0.05);
    uvlm_destroy(u);
}

static void test_solve_leaves_the_wake_and_history_alone(void **state)
{
    (void)state;
    /* a coupled solver solves on predicted and corrected shapes before it advances:
     * solving twice changes nothing, and solve + advance is exactly a step */
    const wing_config_t cfg = flat_wing(8.0, 3, 8, true);
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *a, *b;
    char err[256];
    assert_int_equal(uvlm_create(&cfg, &af, 40, &a, err, sizeof err), 0);
    assert_int_equal(uvlm_create(&cfg, &af, 40, &b, err, sizeof err), 0);
    const double vinf[3] = {10.0 * cos(0.05), 0.0, 10.0 * sin(0.05)}, dt = 0.1 / 3.0;
    for (int k = 0; k < 30; k++) {
        assert_int_equal(uvlm_step(a, vinf, dt), 0);
        assert_int_equal(uvlm_solve(b, vinf, dt), 0);
        const double cl_once = b->cl;
        const double wake_node = b->wz[b->wake_rows * (b->ns + 1)];
        assert_int_equal(uvlm_solve(b, vinf, dt), 0);
        assert_true(b->cl == cl_once);
        assert_true(b->wz[b->wake_rows * (b->ns + 1)] == wake_node);
        assert_int_equal(uvlm_advance(b, vinf, dt), 0);
        assert_true(a->cl == b->cl);
    }
    assert_memory_equal(a->wz, b->wz, (a->wake_rows + 1) * (a->ns + 1) * sizeof *a->wz);
    uvlm_destroy(a);
    uvlm_destroy(b);
}

/*
 * The solve_again tests' wing: a flat 8 x 3 wing after 20 steps, its surface (x0, z0) and the
 * circulations of a uvlm_solve on it (g0); g0 has room for `arrays` sets of circulations.
 */
typedef struct {
    uvlm_t *u;
    double vinf[3], dt;
    size_t n, nodes;
    double *g0, *x0, *z0;
} again_wing_t;

static void again_wing(again_wing_t *w, size_t arrays)
{
    const wing_config_t cfg = flat_wing(8.0, 3, 8, true);
    airfoil_t af;
    airfoil_flat(&af);
    char err[256];
    assert_int_equal(uvlm_create(&cfg, &af, 40, &w->u, err, sizeof err), 0);
    w->vinf[0] = 10.0 * cos(0.05), w->vinf[1] = 0.0, w->vinf[2] = 10.0 * sin(0.05);
    w->dt = 0.1 / 3.0;
    w->n = w->u->n;
    w->nodes = (w->u->nc + 1) * (w->u->ns + 1);
    w->g0 = malloc(arrays * w->n * sizeof *w->g0);
    w->x0 = malloc(2 * w->nodes * sizeof *w->x0);
    assert_non_null(w->g0);
    assert_non_null(w->x0);
    w->z0 = w->x0 + w->nodes;
    for (int k = 0; k < 20; k++) {
        assert_int_equal(uvlm_step(w->u, w->vinf, w->dt), 0);
    }
    memcpy(w->x0, w->u->sx, w->nodes * sizeof *w->x0);
    memcpy(w->z0, w->u->sz, w->nodes * sizeof *w->z0);
    assert_int_equal(uvlm_solve(w->u, w->vinf, w->dt), 0);
    memcpy(w->g0, w->u->gamma, w->n * sizeof *w->g0);
}

static void again_wing_free(again_wing_t *w)
{
    free(w->g0);
    free(w->x0);
    uvlm_destroy(w->u);
}

/*
 * uvlm_solve_again keeps the velocity of the wake behind its first node row at the control points: on the
 * same surface it is uvlm_solve to roundoff; on a surface twisted by 1e-3 rad it takes nearly all of the
 * circulations' change (what it leaves is the kept rows' velocity gradient times the control points'
 * move); after an advance it sums the whole wake again.
 */
static void test_solve_again_keeps_only_the_wake_behind_its_first_row(void **state)
{
    (void)state;
    again_wing_t w;
    again_wing(&w, 3);
    uvlm_t *u = w.u;
    const double *vinf = w.vinf, dt = w.dt, *g0 = w.g0, *x0 = w.x0, *z0 = w.z0;
    const size_t n = w.n, nodes = w.nodes;
    double *exact = w.g0 + n, *again = exact + n;
    assert_int_equal(uvlm_solve_again(u, vinf, dt, UVLM_KEEP_WAKE), 0);
    for (size_t p = 0; p < n; p++) {
        assert_double_near(u->gamma[p], g0[p], 1e-13 * fabs(g0[p]) + 1e-15);
    }
    for (size_t k = 0; k < nodes; k++) { /* nose-up 1e-3 rad about the quarter chord */
        u->sz[k] = z0[k] - 1e-3 * (x0[k] - 0.025);
    }
    assert_int_equal(uvlm_solve_again(u, vinf, dt, UVLM_KEEP_WAKE), 0);
    memcpy(again, u->gamma, n * sizeof *again);
    assert_int_equal(uvlm_solve(u, vinf, dt), 0);
    memcpy(exact, u->gamma, n * sizeof *exact);
    double moved = 0.0, missed = 0.0;
    for (size_t p = 0; p < n; p++) {
        moved = fmax(moved, fabs(exact[p] - g0[p]));
        missed = fmax(missed, fabs(again[p] - exact[p]));
    }
    print_message("twisted 1e-3 rad: the circulations move by %.3e, solve_again misses %.3e of it\n", moved, missed);
    assert_true(moved > 0.0);
    assert_true(missed < 1e-3 * moved);
    assert_int_equal(uvlm_advance(u, vinf, dt), 0);
    assert_int_equal(uvlm_solve_again(u, vinf, dt, UVLM_KEEP_WAKE), 0); /* a new step: the whole wake is summed */
    memcpy(again, u->gamma, n * sizeof *again);
    assert_int_equal(uvlm_solve(u, vinf, dt), 0);
    for (size_t p = 0; p < n; p++) {
        assert_double_near(again[p], u->gamma[p], 1e-13 * fabs(u->gamma[p]) + 1e-15);
    }
    again_wing_free(&w);
}

/*
 * uvlm_solve_again with UVLM_KEEP_MATRIX solves on the last solve's factored matrix: on a surface twisted
 * by 1e-6 rad (a converged pass's correction is ~1e-6 of the state) it takes all but 1e-3 of the
 * circulations' change, and the matrix is kept (it differs from UVLM_KEEP_WAKE's, which builds the
 * matrix on the twisted surface, by 5e-8 of the change here); after an advance it builds anew.
 */
static void test_solve_again_on_the_kept_matrix(void **state)
{
    (void)state;
    again_wing_t w;
    again_wing(&w, 4);
    uvlm_t *u = w.u;
    const double *vinf = w.vinf, dt = w.dt, *g0 = w.g0, *x0 = w.x0, *z0 = w.z0;
    const size_t n = w.n, nodes = w.nodes;
    double *exact = w.g0 + n, *kept = exact + n, *rebuilt = kept + n;
    for (size_t k = 0; k < nodes; k++) {
        u->sz[k] = z0[k] - 1e-6 * (x0[k] - 0.025);
    }
    assert_int_equal(uvlm_solve_again(u, vinf, dt, UVLM_KEEP_MATRIX), 0);
    memcpy(kept, u->gamma, n * sizeof *kept);
    assert_int_equal(uvlm_solve_again(u, vinf, dt, UVLM_KEEP_WAKE), 0);
    memcpy(rebuilt, u->gamma, n * sizeof *rebuilt);
    assert_int_equal(uvlm_solve(u, vinf, dt), 0);
    memcpy(exact, u->gamma, n * sizeof *exact);
    double moved = 0.0, missed = 0.0, matrix = 0.0;
    for (size_t p = 0; p < n; p++) {
        moved = fmax(moved, fabs(exact[p] - g0[p]));
        missed = fmax(missed, fabs(kept[p] - exact[p]));
        matrix = fmax(matrix, fabs(kept[p] - rebuilt[p]));
    }
    print_message("twisted 1e-6 rad: the circulations move by %.3e, the kept matrix misses %.3e of it (%.3e its "
                  "own)\n", moved, missed, matrix);
    assert_true(moved > 0.0);
    assert_true(missed < 1e-3 * moved);
    assert_true(matrix > 1e-9 * moved && matrix < 1e-4 * moved); /* above roundoff, far below the change */
    assert_int_equal(uvlm_advance(u, vinf, dt), 0);
    for (size_t k = 0; k < nodes; k++) { /* a new step, on a surface the last matrix was not built on */
        u->sz[k] = z0[k] + 1e-3 * (x0[k] - 0.025);
    }
    assert_int_equal(uvlm_solve_again(u, vinf, dt, UVLM_KEEP_MATRIX), 0);
    memcpy(kept, u->gamma, n * sizeof *kept);
    assert_int_equal(uvlm_solve(u, vinf, dt), 0);
    for (size_t p = 0; p < n; p++) {
        assert_double_near(kept[p], u->gamma[p], 1e-13 * fabs(u->gamma[p]) + 1e-15);
    }
    again_wing_free(&w);
}

static void test_diverging_input_is_reported_not_propagated(void **state)
{
    (void)state;
    /* A surface node gone bad (as a diverging structure would make it):
     * the step says so instead of returning NaN loads as if they were fine. */
    wing_config_t c = flat_wing(6.0, 3, 6, true);
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *u;
    char err[256];
    assert_int_equal(uvlm_create(&c, &af, 10, &u, err, sizeof err), 0);
    const double vinf[3] = {10.0, 0.0, 1.0};
    assert_int_equal(uvlm_step(u, vinf, 0.03), 0);
    u->sz[7] = NAN;
    assert_int_equal(uvlm_step(u, vinf, 0.03), -2);
    uvlm_destroy(u);
}

/* The lift of a flat wing at t = 4 chord transits of a plunge that starts
 * at rest with every derivative up to the third (h = h0 sin^4(w t / 2),
 * k = 0.5), at a fixed lattice: only the step changes. */
static double plunge_cl_at(double shed_offset, double steps_per_panel)
{
    wing_config_t c = flat_wing(8.0, 4, 6, true);
    c.shed_offset = shed_offset;
    airfoil_t af;
    airfoil_flat(&af);
    const double U = 1.0, h0 = 0.02, omega = 1.0, dt = 0.25 / steps_per_panel, t_end = 4.0;
    const int steps = (int)lround(t_end / dt);
    uvlm_t *u;
    char err[256];
    assert_int_equal(uvlm_create(&c, &af, (size_t)steps + 1, &u, err, sizeof err), 0);
    const size_t nodes = (u->nc + 1) * (u->ns + 1);
    double *z0 = malloc(nodes * sizeof *z0);
    assert_non_null(z0);
    memcpy(z0, u->sz, nodes * sizeof *z0);
    const double vinf[3] = {U, 0.0, 0.0};
    for (int n = 1; n <= steps; n++) {
        const double t = n * dt, sn = sin(0.5 * omega * t), cs = cos(0.5 * omega * t);
        const double h = h0 * pow(sn, 4), hdot = 2.0 * omega * h0 * pow(sn, 3) * cs;
        for (size_t q = 0; q < nodes; q++) {
            u->sz[q] = z0[q] + h;
        }
        for (size_t q = 0; q < u->n; q++) {
            u->mvz[q] = hdot;
        }
        assert_int_equal(uvlm_step(u, vinf, dt), 0);
    }
    const double cl = u->cl;
    free(z0);
    uvlm_destroy(u);
    return cl;
}

static void test_shed_line_makes_the_step_second_order(void **state)
{
    (void)state;
    /* The observed order in dt of the lift from three steps (1, 1/2, 1/4 of
     * a panel's transit).  Shedding on the rings' own trailing line (shed
     * offset 0) lags the wake by half a step: first order.  On the shed line
     * half a step's travel behind it: second order. */
    const double offsets[2] = {0.0, 0.5}, lo[2] = {0.8, 1.8}, hi[2] = {1.3, 2.6};
    for (int k = 0; k < 2; k++) {
        const double c1 = plunge_cl_at(offsets[k], 1.0), c2 = plunge_cl_at(offsets[k], 2.0);
        const double c4 = plunge_cl_at(offsets[k], 4.0);
        const double order = log2((c1 - c2) / (c2 - c4));
        print_message("shed offset %.1f: CL %.6f %.6f %.6f at 1, 1/2, 1/4 panel transits: order %.2f\n", offsets[k],
                      c1, c2, c4, order);
        assert_true(order > lo[k] && order < hi[k]);
    }
}

/* A rigid wing after 20 steps, climbing at w in a stream U (moving), or held still in the stream
 * (U, 0, -w) that it sees (still): the shed line's offset from the rings' trailing line, node j. */
static void shed_offsets(bool moving, double dx[], double dz[], size_t *ns)
{
    const double U = 10.0, w = 2.0, dt = 0.02;
    wing_config_t c = flat_wing(8.0, 3, 8, true);
    c.shed_offset = 0.5;
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *u;
    char err[256];
    assert_int_equal(uvlm_create(&c, &af, 40, &u, err, sizeof err), 0);
    const size_t nodes = (u->nc + 1) * (u->ns + 1);
    const double vinf[3] = {U, 0.0, moving ? 0.0 : -w};
    for (int n = 1; n <= 20; n++) {
        for (size_t q = 0; moving && q < nodes; q++) {
            u->sz[q] += w * dt;
        }
        for (size_t q = 0; moving && q < u->n; q++) {
            u->mvz[q] = w;
        }
        assert_int_equal(uvlm_step(u, vinf, dt), 0);
    }
    *ns = u->ns;
    for (size_t j = 0; j <= u->ns; j++) {
        const size_t te = u->nc * (u->ns + 1) + j;
        dx[j] = u->bx[te] - u->rx[te];
        dz[j] = u->bz[te] - u->rz[te];
        assert_true(u->wx[j] == u->bx[te] && u->wz[j] == u->bz[te]); /* the newest wake row hangs from it */
    }
    uvlm_destroy(u);
}

static void test_shed_line_follows_the_flow_less_the_edge_s_motion(void **state)
{
    (void)state;
    /* Galilean invariance: relative to the wing, the flow is the same in both
     * cases, so the shed line must be too.  The moving wing's trailing edge
     * climbs s w dt (2 cm here) while the vorticity leaves it; leaving that
     * motion out of the offset would put its shed line that much higher.  The
     * only difference allowed is the first step's, where the moving wing's
     * edge velocity is not yet known (measured: 2e-4 m). */
    double mdx[64], mdz[64], sdx[64], sdz[64];
    size_t ns;
    shed_offsets(true, mdx, mdz, &ns);
    shed_offsets(false, sdx, sdz, &ns);
    double worst = 0.0;
    for (size_t j = 0; j <= ns; j++) {
        worst = fmax(worst, fmax(fabs(mdx[j] - sdx[j]), fabs(mdz[j] - sdz[j])));
    }
    print_message("shed line at mid-span: %.4f m behind, %+.4f m above the rings' line; moving against still: %.1e m\n",
                  sdx[ns / 2], sdz[ns / 2], worst);
    assert_true(worst < 0.05 * 0.5 * 2.0 * 0.02);
}

/* Where the wake's tip node released at Ut/c = 1 is at Ut/c = 2 behind an impulsively started wing. */
static double tip_node_z(double dt, bool ab2)
{
    wing_config_t c = flat_wing(4.0, 2, 4, true);
    c.wake_ab2 = ab2;
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *u;
    char err[256];
    const int steps = (int)lround(2.0 / dt), row = (int)lround(1.0 / dt);
    assert_int_equal(uvlm_create(&c, &af, (size_t)steps + 1, &u, err, sizeof err), 0);
    const double a = 8.0 * M_PI / 180.0, vinf[3] = {cos(a), 0.0, sin(a)};
    for (int n = 0; n < steps; n++) {
        assert_int_equal(uvlm_step(u, vinf, dt), 0);
    }
    const double z = u->wz[(size_t)row * (u->ns + 1) + u->ns];
    uvlm_destroy(u);
    return z;
}

static void test_adams_bashforth_convects_the_tip_vortex_closer(void **state)
{
    (void)state;
    /* The tip vortex rolls up in the wing's own field, where explicit Euler's
     * error is first order: halving the step halves it.  Against a run at an
     * eighth of the step, Adams-Bashforth 2 at the coarse step (0.1 chord)
     * is closer than Euler at a quarter of it (measured: 7.6e-5 against
     * 2.0e-4 of a chord). */
    const double ref = tip_node_z(0.0125, true);
    const double euler1 = tip_node_z(0.1, false) - ref, euler2 = tip_node_z(0.05, false) - ref;
    const double euler4 = tip_node_z(0.025, false) - ref, ab2 = tip_node_z(0.1, true) - ref;
    print_message("tip node z error: Euler %.2e %.2e %.2e at 0.1, 0.05, 0.025 chords a step; AB2 %.2e at 0.1\n",
                  euler1, euler2, euler4, ab2);
    assert_true(euler1 / euler2 > 1.6 && euler1 / euler2 < 2.6);
    assert_true(fabs(ab2) < fabs(euler4));
}

static void test_wagner_indicial_lift_at_midspan(void **state)
{
    (void)state;
    /* AR 40 started impulsively: the midspan section's lift, over the 2D
     * steady 2 pi alpha, grows as Wagner's function phi(s), s = 2Ut/c.
     * Checked for s in [2, 20] (before that the start is an added-mass
     * spike).  Measured: 1.2 % high at s = 2 (steps of 0.25 in s), less
     * further on; Jones' form itself is within 1.2 % of the exact function. */
    double at_s;
    const double worst = classics_wagner_worst(20.0, &at_s);
    print_message("Wagner (AR 40 midspan): worst |l/l_2D / phi(s) - 1| = %.2f %% at s = %.2f\n", 100 * worst, at_s);
    assert_true(worst < 0.03);
}

/* A gust the same everywhere, always: the air's velocity relative to the wing is the free stream turned. */
static double uniform_gust(void *self, double tau)
{
    (void)tau;
    return *(const double *)self;
}

static double sharp_gust(void *self, double tau)
{
    return (tau > 0.0) ? *(const double *)self : 0.0;
}

static void test_a_uniform_gust_is_the_stream_turned(void **state)
{
    (void)state;
    /* U along x with an upward gust w everywhere, against the stream (U, 0, w) itself: the same flow at every
     * control point and wake node, so the same circulations, step after step */
    const wing_config_t cfg = flat_wing(8.0, 4, 8, true);
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *gusty, *turned;
    char err[256];
    assert_int_equal(uvlm_create(&cfg, &af, 40, &gusty, err, sizeof err), 0);
    assert_int_equal(uvlm_create(&cfg, &af, 40, &turned, err, sizeof err), 0);
    double w = 0.5;
    uvlm_set_gust(gusty, (uvlm_gust_t){.at = uniform_gust, .self = &w});
    const double along[3] = {10.0, 0.0, 0.0}, stream[3] = {10.0, 0.0, 0.5}, dt = 0.025;
    for (int k = 0; k < 30; k++) {
        assert_int_equal(uvlm_step(gusty, along, dt), 0);
        assert_int_equal(uvlm_step(turned, stream, dt), 0);
        for (size_t p = 0; p < gusty->n; p++) {
            assert_double_near(gusty->gamma[p], turned->gamma[p], 1e-12 * fabs(turned->gamma[p]) + 1e-15);
        }
    }
    assert_true(gusty->gamma[0] > 0.0); /* an upward gust lifts */
    const size_t wake_nodes = (gusty->wake_rows + 1) * (gusty->ns + 1);
    for (size_t k = 0; k < wake_nodes; k++) {
        assert_double_near(gusty->wz[k], turned->wz[k], 1e-12); /* the wake rides the gust */
    }
    uvlm_destroy(gusty);
    uvlm_destroy(turned);
}

static void test_a_gust_front_crosses_the_chord_with_the_air(void **state)
{
    (void)state;
    /* a sharp-edged gust whose front is at the leading edge at t = 0: at the end of step k it has travelled
     * U k dt, and a control point sees the gust exactly when it lies behind the front (Taylor) */
    const wing_config_t cfg = flat_wing(8.0, 8, 4, true);
    airfoil_t af;
    airfoil_flat(&af);
    uvlm_t *u;
    char err[256];
    assert_int_equal(uvlm_create(&cfg, &af, 40, &u, err, sizeof err), 0);
    double w = 0.2;
    uvlm_set_gust(u, (uvlm_gust_t){.at = sharp_gust, .self = &w});
    const double vinf[3] = {10.0, 0.0, 0.0}, dt = 0.3 * u->panel_chord / 10.0;
    int saw_both = 0;
    for (int k = 1; k <= 30; k++) {
        assert_int_equal(uvlm_step(u, vinf, dt), 0);
        const double front = 10.0 * k * dt;
        int in = 0, out = 0;
        for (size_t p = 0; p < u->n; p++) {
            const double want = (u->cx[p] - u->le_x < front) ? w : 0.0;
            assert_double_near(u->gw[p], want, 0.0);
            in += want > 0.0;
            out += want == 0.0;
        }
        saw_both += in > 0 && out > 0;
    }
    assert_true(saw_both >= 10); /* the front was seen inside the chord for several steps */
    uvlm_destroy(u);
}

static void test_kussner_gust_lift_at_midspan(void **state)
{
    (void)state;
    /* AR 40 flying into a sharp-edged gust: the midspan section's lift, over the 2D steady lift in the
     * gust, grows as Kussner's function psi(s).  From s = 3 (the front a chord and a half past the trailing
     * edge: before, each control point the front crosses jumps the lift) to s = 12, where AR 40's own
     * trailing vortices have taken 1.5 % off (4 % in the end); measured worst 1.7 % (make validate). */
    double at_s, e;
    const double worst = classics_kussner_worst(3.0, 12.0, &at_s, &e);
    print_message("Kussner (AR 40 midspan): worst |l/l_2D - psi(s)| = %.4f (%+.4f) at s = %.2f\n", worst, e, at_s);
    assert_true(worst < 0.02);
}

static void test_fx60126_zero_lift_angle(void **state)
{
    (void)state;
    /* docs/VALIDATION.md: thin-airfoil theory on the FX 60-126 mean line gives
     * -4.68 deg; an AR 40 cambered lattice must land within 0.3 deg. */
    wing_config_t c = flat_wing(40.0, 10, 20, true);
    c.wake_chords = 5.0; /* the zero-lift angle hardly depends on the wake: it carries little there */
    c.airfoil = AIRFOIL_FILE;
    snprintf(c.airfoil_path, sizeof c.airfoil_path, "%s", SF_SOURCE_DIR "/plant/data/fx60126.dat");
    const double alpha0 = classics_zero_lift_deg(&c);
    print_message("FX 60-126 at AR 40: zero-lift angle %.3f deg (reference -4.68)\n", alpha0);
    assert_double_near(alpha0, -4.68, 0.3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_biot_savart_infinite_line_limit),
        cmocka_unit_test(test_simd_kernel_matches_portable),
        cmocka_unit_test(test_every_kernel_forms_the_same_influence),
        cmocka_unit_test(test_symmetry_equals_explicit_full_wing),
        cmocka_unit_test(test_rectangular_cl_alpha),
        cmocka_unit_test(test_cosine_spacing),
        cmocka_unit_test(test_bertin_cummings_swept_wing),
        cmocka_unit_test(test_impulsive_start_shape),
        cmocka_unit_test(test_free_wake_rolls_up_and_stays_finite),
        cmocka_unit_test(test_solve_leaves_the_wake_and_history_alone),
        cmocka_unit_test(test_solve_again_keeps_only_the_wake_behind_its_first_row),
        cmocka_unit_test(test_solve_again_on_the_kept_matrix),
        cmocka_unit_test(test_diverging_input_is_reported_not_propagated),
        cmocka_unit_test(test_wagner_indicial_lift_at_midspan),
        cmocka_unit_test(test_shed_line_makes_the_step_second_order),
        cmocka_unit_test(test_shed_line_follows_the_flow_less_the_edge_s_motion),
        cmocka_unit_test(test_adams_bashforth_convects_the_tip_vortex_closer),
        cmocka_unit_test(test_fx60126_zero_lift_angle),
        cmocka_unit_test(test_a_uniform_gust_is_the_stream_turned),
        cmocka_unit_test(test_a_gust_front_crosses_the_chord_with_the_air),
        cmocka_unit_test(test_kussner_gust_lift_at_midspan),
    };
    return cmocka_run_group_tests_name("plant/aero/uvlm", tests, NULL, NULL);
}
