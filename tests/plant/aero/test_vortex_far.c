/*
 * vortex_far against the direct Biot-Savart sum: the expansion's error
 * falls with distance at the order its truncation says (a wrong or missing
 * moment changes the order), the near cells stay exact, the answer does
 * not depend on how the work is split, and bad sizes are refused.
 */
#include "sf_test.h"

#include <math.h>
#include <omp.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "vortex.h"
#include "vortex_far.h"

#define SEGS 40

/* A fixed pseudo-random stream in [-1, 1) (no libc rand: the same numbers everywhere). */
static double uniform(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (double)(*state >> 8) / (double)(1u << 23) - 1.0;
}

/* SEGS random segments of random circulation inside a ball of radius ~0.3 about the origin. */
static void random_cluster(vortex_segs_t *s, unsigned seed, bool closed)
{
    unsigned st = seed;
    s->n = 0;
    for (size_t k = 0; k < SEGS; k++) {
        const double a[3] = {0.15 * uniform(&st), 0.15 * uniform(&st), 0.15 * uniform(&st)};
        const double b[3] = {a[0] + 0.1 * uniform(&st), a[1] + 0.1 * uniform(&st), a[2] + 0.1 * uniform(&st)};
        const double g = uniform(&st);
        vortex_segs_add(s, a, b, g);
        if (closed) { /* back along a bent path: a closed triangle, no monopole */
            const double c[3] = {a[0] + 0.05, a[1] - 0.05, a[2] + 0.02};
            vortex_segs_add(s, b, c, g);
            vortex_segs_add(s, c, a, g);
        }
    }
}

/* The largest error of the expansion, relative to the largest direct speed, at points D away in 6 directions. */
static double far_error(const vortex_segs_t *s, double distance)
{
    const double dirs[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.6, 0.8, 0}, {0, -0.6, 0.8}, {-0.48, 0.6, 0.64}};
    double px[6], py[6], pz[6];
    for (size_t i = 0; i < 6; i++) {
        px[i] = distance * dirs[i][0];
        py[i] = distance * dirs[i][1];
        pz[i] = distance * dirs[i][2];
    }
    double u[6] = {0}, v[6] = {0}, w[6] = {0}, ue[6] = {0}, ve[6] = {0}, we[6] = {0};
    vortex_far_t *f = vortex_far_create(3 * SEGS, 6, 1.0, 0.5);
    assert_non_null(f);
    assert_int_equal(vortex_far_induce(f, s, 6, px, py, pz, 0.0, u, v, w), 0);
    size_t direct, expansions;
    vortex_far_counts(f, &direct, &expansions);
    assert_int_equal(direct, 0); /* every point took the expansions (of one or two cells: the grid may split the cluster) */
    assert_true(expansions >= 6);
    vortex_far_destroy(f);
    vortex_induce(s, 6, px, py, pz, 0.0, ue, ve, we);
    double err = 0.0, scale = 0.0;
    for (size_t i = 0; i < 6; i++) {
        err = fmax(err, sqrt(pow(u[i] - ue[i], 2) + pow(v[i] - ve[i], 2) + pow(w[i] - we[i], 2)));
        scale = fmax(scale, sqrt(ue[i] * ue[i] + ve[i] * ve[i] + we[i] * we[i]));
    }
    return err / scale;
}

/* Open segments: the field starts at the monopole (1/D^2), the first term left out is 1/D^5: 3 orders down. */
static void test_open_segments_error_falls_as_distance_cubed(void **state)
{
    (void)state;
    vortex_segs_t s;
    assert_int_equal(vortex_segs_init(&s, 3 * SEGS), 0);
    random_cluster(&s, 7u, false);
    const double e2 = far_error(&s, 2.0), e4 = far_error(&s, 4.0), e8 = far_error(&s, 8.0);
    print_message("# open cluster, relative error at D = 2, 4, 8: %.2e %.2e %.2e\n", e2, e4, e8);
    assert_true(e2 < 2e-3);
    assert_true(e2 / e4 > 6.0 && e2 / e4 < 11.0); /* 2^3 */
    assert_true(e4 / e8 > 6.0 && e4 / e8 < 11.0);
    vortex_segs_free(&s);
}

/* Closed loops (a wake of rings): the field starts at the dipole (1/D^3), the error is 1/D^5: 2 orders down. */
static void test_closed_loops_error_falls_as_distance_squared(void **state)
{
    (void)state;
    vortex_segs_t s;
    assert_int_equal(vortex_segs_init(&s, 3 * SEGS), 0);
    random_cluster(&s, 11u, true);
    const double e2 = far_error(&s, 2.0), e4 = far_error(&s, 4.0), e8 = far_error(&s, 8.0);
    print_message("# closed loops, relative error at D = 2, 4, 8: %.2e %.2e %.2e\n", e2, e4, e8);
    assert_true(e2 < 0.15);
    assert_true(e2 / e4 > 3.0 && e2 / e4 < 6.0); /* 2^2 */
    assert_true(e4 / e8 > 3.0 && e4 / e8 < 6.0);
    vortex_segs_free(&s);
}

/* A sheet of rings 10 x 20 on a side (s allocated here) with targets among and beyond it: near cells are summed
 * directly. */
static void sheet(vortex_segs_t *s, double *px, double *py, double *pz, size_t *np)
{
    unsigned st = 3u;
    assert_int_equal(vortex_segs_init(s, 800), 0);
    *np = 0;
    for (size_t i = 0; i < 10; i++) {
        for (size_t j = 0; j < 20; j++) {
            const double x = 0.3 * (double)i, y = 0.3 * (double)j, z = 0.02 * uniform(&st), g = uniform(&st);
            const double c[4][3] = {{x, y, z}, {x, y + 0.3, z}, {x + 0.3, y + 0.3, z}, {x + 0.3, y, z}};
            for (size_t k = 0; k < 4; k++) {
                vortex_segs_add(s, c[k], c[(k + 1) % 4], g);
            }
            px[*np] = x + 0.1;
            py[*np] = y + 0.2;
            pz[*np] = 0.05 * uniform(&st);
            (*np)++;
        }
    }
}

static void test_the_sheet_near_and_far_against_the_direct_sum(void **state)
{
    (void)state;
    vortex_segs_t s;
    double px[200], py[200], pz[200];
    size_t np;
    sheet(&s, px, py, pz, &np);
    const double core2 = 1e-4;
    double ue[200] = {0}, ve[200] = {0}, we[200] = {0};
    vortex_induce(&s, np, px, py, pz, core2, ue, ve, we);
    double scale = 0.0;
    for (size_t i = 0; i < np; i++) {
        scale = fmax(scale, sqrt(ue[i] * ue[i] + ve[i] * ve[i] + we[i] * we[i]));
    }
    const double thetas[3] = {0.1, 0.2, 0.4};
    double errs[3];
    for (size_t t = 0; t < 3; t++) {
        vortex_far_t *f = vortex_far_create(800, 200, 0.9, thetas[t]);
        assert_non_null(f);
        double u[200] = {0}, v[200] = {0}, w[200] = {0};
        assert_int_equal(vortex_far_induce(f, &s, np, px, py, pz, core2, u, v, w), 0);
        size_t direct, expansions;
        vortex_far_counts(f, &direct, &expansions);
        assert_true(direct > 0 && direct < s.n * np); /* both kinds of cell */
        assert_true(expansions > 0);
        errs[t] = 0.0;
        for (size_t i = 0; i < np; i++) {
            errs[t] = fmax(errs[t], sqrt(pow(u[i] - ue[i], 2) + pow(v[i] - ve[i], 2) + pow(w[i] - we[i], 2)));
        }
        errs[t] /= scale;
        vortex_far_destroy(f);
    }
    print_message("# sheet, relative error at theta 0.1, 0.2, 0.4: %.2e %.2e %.2e\n", errs[0], errs[1], errs[2]);
    assert_true(errs[0] < errs[1] && errs[1] < errs[2]);
    assert_true(errs[0] < 1e-4);
    assert_true(errs[2] < 1e-2);
    vortex_segs_free(&s);
}

/* Each target's sums run on one thread in a fixed order: one thread and two give the same bits. */
static void test_the_answer_does_not_depend_on_the_threads(void **state)
{
    (void)state;
    vortex_segs_t s;
    double px[200], py[200], pz[200];
    size_t np;
    sheet(&s, px, py, pz, &np);
    double u1[200] = {0}, v1[200] = {0}, w1[200] = {0}, u2[200] = {0}, v2[200] = {0}, w2[200] = {0};
    vortex_far_t *f = vortex_far_create(800, 200, 0.9, 0.3);
    assert_non_null(f);
    omp_set_num_threads(1);
    assert_int_equal(vortex_far_induce(f, &s, np, px, py, pz, 1e-4, u1, v1, w1), 0);
    omp_set_num_threads(2);
    assert_int_equal(vortex_far_induce(f, &s, np, px, py, pz, 1e-4, u2, v2, w2), 0);
    assert_memory_equal(u1, u2, sizeof u1);
    assert_memory_equal(v1, v2, sizeof v1);
    assert_memory_equal(w1, w2, sizeof w1);
    vortex_far_destroy(f);
    vortex_segs_free(&s);
}

/*
 * The expansions as each kernel forms them (the portable and AVX2 bodies' divides and square root, the
 * AVX-512 body's refined estimates) agree to the rounding: a cluster seen only from afar (every point
 * takes the expansions, no segment is summed directly), 37 points, so that the last vector is a partial one.
 */
static void test_every_kernel_forms_the_same_expansions(void **state)
{
    (void)state;
    enum { NP = 37 };
    vortex_segs_t s;
    assert_int_equal(vortex_segs_init(&s, 3 * SEGS), 0);
    random_cluster(&s, 7u, false);
    unsigned st = 99u;
    double px[NP], py[NP], pz[NP];
    for (size_t i = 0; i < NP; i++) {
        px[i] = 4.0 + 0.3 * uniform(&st);
        py[i] = -3.0 + 0.3 * uniform(&st);
        pz[i] = 2.0 + 0.3 * uniform(&st);
    }
    const char *chosen = vortex_kernel_name(), *names[] = {"portable", "avx2", "avx512"};
    double u[3][NP] = {{0}}, v[3][NP] = {{0}}, w[3][NP] = {{0}};
    bool ran[3] = {false, false, false};
    vortex_far_t *f = vortex_far_create(3 * SEGS, NP, 1.0, 0.5);
    assert_non_null(f);
    for (size_t k = 0; k < 3; k++) {
        if (vortex_use_kernel(names[k]) != 0) {
            print_message("no %s here: its expansions are not checked\n", names[k]);
            continue;
        }
        assert_int_equal(vortex_far_induce(f, &s, NP, px, py, pz, 0.0, u[k], v[k], w[k]), 0);
        size_t direct, expansions;
        vortex_far_counts(f, &direct, &expansions);
        assert_int_equal(direct, 0);
        assert_true(expansions >= NP);
        ran[k] = true;
    }
    assert_int_equal(vortex_use_kernel(chosen), 0);
    double scale = 0.0;
    for (size_t i = 0; i < NP; i++) {
        scale = fmax(scale, fabs(u[0][i]) + fabs(v[0][i]) + fabs(w[0][i]));
    }
    assert_true(scale > 0.0);
    for (size_t k = 1; k < 3; k++) {
        double worst = 0.0;
        for (size_t i = 0; i < NP && ran[k]; i++) {
            worst = fmax(worst, fabs(u[k][i] - u[0][i]) + fabs(v[k][i] - v[0][i]) + fabs(w[k][i] - w[0][i]));
        }
        print_message("%s vs portable expansions: %.2e of the field\n", names[k], worst / scale);
        assert_true(worst <= 1e-13 * scale);
    }
    vortex_far_destroy(f);
    vortex_segs_free(&s);
}

/*
 * With the AVX2 and AVX-512 kernels the near cells are summed in single precision (relative to each
 * cell's centre, each cell's sum added in double).  Against the same sums in double (the portable
 * kernel: its expansions are the same to the rounding, above): within 5e-7 of the field's scale and
 * 6e-6 at every point that is not itself a cancellation residue (2.3e-7 and 3-4e-6 seen: single
 * precision's 6e-8, magnified where the two ends' terms of a distant segment nearly cancel; one Newton
 * step short on AVX2's 1/sqrt gives 9.5e-6), far below the expansions' own error at this theta (1e-4
 * against the direct sum); a target on a ring's corner, an end point of four segments, stays finite.
 */
static void test_single_precision_near_cells_agree_with_double(void **state)
{
    (void)state;
    vortex_segs_t s;
    double px[200], py[200], pz[200];
    size_t np;
    sheet(&s, px, py, pz, &np);
    px[0] = s.ax[40], py[0] = s.ay[40], pz[0] = s.az[40];
    const char *chosen = vortex_kernel_name(), *names[3] = {"portable", "avx2", "avx512"};
    double u[3][200] = {{0}}, v[3][200] = {{0}}, w[3][200] = {{0}};
    bool ran[3] = {false, false, false};
    vortex_far_t *f = vortex_far_create(800, 200, 0.9, 0.3);
    assert_non_null(f);
    for (size_t k = 0; k < 3; k++) {
        if (vortex_use_kernel(names[k]) != 0) {
            print_message("no %s here: its near cells are not checked\n", names[k]);
            continue;
        }
        assert_int_equal(vortex_far_induce(f, &s, np, px, py, pz, 1e-4, u[k], v[k], w[k]), 0);
        size_t direct, expansions;
        vortex_far_counts(f, &direct, &expansions);
        assert_true(direct > 0 && expansions > 0);
        ran[k] = true;
    }
    assert_int_equal(vortex_use_kernel(chosen), 0);
    double scale = 0.0;
    for (size_t i = 0; i < np; i++) {
        scale = fmax(scale, fabs(u[0][i]) + fabs(v[0][i]) + fabs(w[0][i]));
    }
    for (size_t k = 1; k < 3; k++) {
        double worst = 0.0, worst_point = 0.0;
        for (size_t i = 0; i < np && ran[k]; i++) {
            assert_true(isfinite(u[k][i]) && isfinite(v[k][i]) && isfinite(w[k][i]));
            const double diff = fabs(u[k][i] - u[0][i]) + fabs(v[k][i] - v[0][i]) + fabs(w[k][i] - w[0][i]);
            const double size = fabs(u[0][i]) + fabs(v[0][i]) + fabs(w[0][i]);
            worst = fmax(worst, diff / scale);
            if (size > 1e-3 * scale) {
                worst_point = fmax(worst_point, diff / size);
            }
        }
        print_message("%s's single-precision near cells vs double: %.2e of the field, %.2e pointwise\n", names[k],
                      worst, worst_point);
        assert_true(worst <= 5e-7);
        assert_true(worst_point <= 6e-6);
    }
    /* vortex_far_single(f, false): double on every kernel (AVX-512's double sweeps: 4e-9 at a point) */
    vortex_far_single(f, false);
    for (size_t k = 1; k < 3; k++) {
        double ud[200] = {0}, vd[200] = {0}, wd[200] = {0}, worst = 0.0;
        if (!ran[k]) {
            continue;
        }
        assert_int_equal(vortex_use_kernel(names[k]), 0);
        assert_int_equal(vortex_far_induce(f, &s, np, px, py, pz, 1e-4, ud, vd, wd), 0);
        for (size_t i = 0; i < np; i++) {
            worst = fmax(worst, (fabs(ud[i] - u[0][i]) + fabs(vd[i] - v[0][i]) + fabs(wd[i] - w[0][i])) / scale);
        }
        print_message("%s with single precision off: %.2e of the field\n", names[k], worst);
        assert_true(worst <= 1e-8);
    }
    assert_int_equal(vortex_use_kernel(chosen), 0);
    vortex_far_destroy(f);
    vortex_segs_free(&s);
}

static void test_sizes_past_the_room_are_refused(void **state)
{
    (void)state;
    vortex_segs_t s;
    double px[200], py[200], pz[200];
    size_t np;
    sheet(&s, px, py, pz, &np);
    double u[200] = {0}, v[200] = {0}, w[200] = {0};
    vortex_far_t *few_segs = vortex_far_create(799, 200, 0.9, 0.3), *few_points = vortex_far_create(800, 199, 0.9, 0.3);
    assert_int_equal(vortex_far_induce(few_segs, &s, np, px, py, pz, 1e-4, u, v, w), -1);
    assert_int_equal(vortex_far_induce(few_points, &s, np, px, py, pz, 1e-4, u, v, w), -1);
    for (size_t i = 0; i < np; i++) {
        assert_true(u[i] == 0.0 && v[i] == 0.0 && w[i] == 0.0); /* nothing added */
    }
    assert_null(vortex_far_create(10, 10, 0.0, 0.3));
    assert_null(vortex_far_create(10, 10, 1.0, 1.0));
    assert_null(vortex_far_create(10, 10, 1.0, 0.0));
    vortex_far_destroy(few_segs);
    vortex_far_destroy(few_points);
    vortex_segs_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_segments_error_falls_as_distance_cubed),
        cmocka_unit_test(test_closed_loops_error_falls_as_distance_squared),
        cmocka_unit_test(test_the_sheet_near_and_far_against_the_direct_sum),
        cmocka_unit_test(test_the_answer_does_not_depend_on_the_threads),
        cmocka_unit_test(test_every_kernel_forms_the_same_expansions),
        cmocka_unit_test(test_single_precision_near_cells_agree_with_double),
        cmocka_unit_test(test_sizes_past_the_room_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
