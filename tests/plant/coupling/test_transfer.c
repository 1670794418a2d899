/*
 * Structure to aerodynamic grid and back (plant/coupling/transfer), Eqs. (19)-(20):
 * the kinematics of the rigid links, power conservation, and a uniform
 * torque that must come back as the beam's own Eq. (14) gain.
 */
#include "sf_test.h"

#include <math.h>
#include <stdlib.h>

#include "beam.h"
#include "transfer.h"
#include "wing_config.h"

static beam_t *beam;
static wing_config_t cfg;

static int setup(void **state)
{
    (void)state;
    char err[512];
    if (wing_config_load(SF_SOURCE_DIR "/plant/configs/hale.ini", &cfg, err, sizeof err) != 0 ||
        beam_create(&cfg, &beam, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    beam_destroy(beam);
    return 0;
}

/* The elastic axis at span station y (on the chord line, with sweep and twist). */
static void elastic_axis(double y, double *x, double *z)
{
    const wing_section_t s = wing_config_section(&cfg, y / cfg.semi_span_m);
    wing_section_point(&s, cfg.elastic_axis, 0.0, x, z);
}

static void test_links_move_points_as_eq19_says(void **state)
{
    (void)state;
    const double ys[3] = {0.7, 2.9, 5.0};
    double px[9], py[9], pz[9];
    for (int k = 0; k < 3; k++) {
        double xe, ze;
        elastic_axis(ys[k], &xe, &ze);
        /* on the axis, 0.3 m aft of it, 0.05 m above it */
        px[3 * k] = xe, py[3 * k] = ys[k], pz[3 * k] = ze;
        px[3 * k + 1] = xe + 0.3, py[3 * k + 1] = ys[k], pz[3 * k + 1] = ze;
        px[3 * k + 2] = xe, py[3 * k + 2] = ys[k], pz[3 * k + 2] = ze + 0.05;
    }
    transfer_t *tr;
    char err[256];
    assert_int_equal(transfer_create(beam, &cfg, px, py, pz, 9, &tr, err, sizeof err), 0);
    for (size_t j = 0; j < beam->n_modes; j++) {
        double q[8] = {0};
        q[j] = 1.0;
        double ux[9], uy[9], uz[9];
        transfer_displacements(tr, q, ux, uy, uz);
        for (int k = 0; k < 3; k++) {
            double w, slope, alpha;
            beam_shape_at(beam, j, ys[k], &w, &slope, &alpha);
            /* on the axis: only the deflection */
            assert_double_near(ux[3 * k], 0.0, 1e-15);
            assert_double_near(uy[3 * k], 0.0, 1e-15);
            assert_double_near(uz[3 * k], w, 1e-15);
            /* aft: a nose-up twist takes it down */
            assert_double_near(uz[3 * k + 1], w - 0.3 * alpha, 1e-15);
            /* above: the twist moves it aft, the bending slope toward the root */
            assert_double_near(ux[3 * k + 2], 0.05 * alpha, 1e-15);
            assert_double_near(uy[3 * k + 2], -0.05 * slope, 1e-15);
        }
    }
    transfer_destroy(tr);
}

static void test_small_twist_is_a_rigid_rotation_of_the_section(void **state)
{
    (void)state;
    /* a point aft and above the axis, turned exactly by the mode's twist: T q agrees to O(alpha^2) */
    const double y = 4.0;
    double xe, ze;
    elastic_axis(y, &xe, &ze);
    const double px = xe + 0.5, py = y, pz = ze + 0.02;
    transfer_t *tr;
    char err[256];
    assert_int_equal(transfer_create(beam, &cfg, &px, &py, &pz, 1, &tr, err, sizeof err), 0);
    for (size_t j = 0; j < beam->n_modes; j++) {
        double w, slope, alpha;
        beam_shape_at(beam, j, y, &w, &slope, &alpha);
        const double amp = 1e-4 / fmax(fabs(alpha), 1e-3); /* twist ~1e-4 rad */
        double q[8] = {0}, ux, uy, uz;
        q[j] = amp;
        transfer_displacements(tr, q, &ux, &uy, &uz);
        const double a = amp * alpha, dx = px - xe, dz = pz - ze;
        const double exact_ux = dx * cos(a) + dz * sin(a) - dx, exact_uz = amp * w - dx * sin(a) + dz * cos(a) - dz;
        assert_double_near(ux, exact_ux, 1e-8);
        assert_double_near(uz, exact_uz, 1e-8);
    }
    transfer_destroy(tr);
}

static void test_power_is_conserved(void **state)
{
    (void)state;
    enum { NP = 200 };
    double px[NP], py[NP], pz[NP], fx[NP], fy[NP], fz[NP], ux[NP], uy[NP], uz[NP];
    unsigned seed = 7u;
    for (int p = 0; p < NP; p++) {
        seed = seed * 1103515245u + 12345u;
        py[p] = cfg.semi_span_m * (seed >> 16) / 65536.0 * ((p % 7 == 0) ? -1.0 : 1.0); /* some mirrored */
        seed = seed * 1103515245u + 12345u;
        px[p] = 1.2 * (seed >> 16) / 65536.0;
        pz[p] = 0.01 * (p % 5);
        fx[p] = sin(0.3 * p), fy[p] = cos(0.7 * p), fz[p] = sin(1.1 * p + 0.2);
    }
    transfer_t *tr;
    char err[256];
    assert_int_equal(transfer_create(beam, &cfg, px, py, pz, NP, &tr, err, sizeof err), 0);
    const double qdot[3] = {0.3, -1.7, 0.9};
    double Q[8];
    transfer_displacements(tr, qdot, ux, uy, uz);
    transfer_modal_forces(tr, fx, fy, fz, Q);
    double grid = 0.0, modal = 0.0;
    for (int p = 0; p < NP; p++) {
        grid += fx[p] * ux[p] + fy[p] * uy[p] + fz[p] * uz[p];
    }
    for (size_t j = 0; j < beam->n_modes; j++) {
        modal += Q[j] * qdot[j];
    }
    print_message("transfer: power on the grid %.15f, on the modes %.15f\n", grid, modal);
    assert_double_near(grid, modal, 1e-12 * fabs(grid));
    transfer_destroy(tr);
}

static void test_uniform_torque_comes_back_as_eq14(void **state)
{
    (void)state;
    /* couples of vertical forces on strips, 8 strips an element: a uniform nose-up torque of 1 N m/m */
    const size_t per_elem = 8, strips = per_elem * beam->n_elem;
    const double width = cfg.semi_span_m / (double)strips, d = 0.2;
    double *px = malloc(2 * strips * sizeof *px), *py = malloc(2 * strips * sizeof *py);
    double *pz = calloc(2 * strips, sizeof *pz), *fx = calloc(2 * strips, sizeof *fx);
    double *fy = calloc(2 * strips, sizeof *fy), *fz = malloc(2 * strips * sizeof *fz);
    assert_non_null(px);
    assert_non_null(fz);
    for (size_t s = 0; s < strips; s++) {
        const double y = ((double)s + 0.5) * width;
        double xe, ze;
        elastic_axis(y, &xe, &ze);
        const double f = 1.0 * width / (2.0 * d);
        px[2 * s] = xe - d, py[2 * s] = y, pz[2 * s] = ze, fz[2 * s] = f;              /* ahead, up */
        px[2 * s + 1] = xe + d, py[2 * s + 1] = y, pz[2 * s + 1] = ze, fz[2 * s + 1] = -f; /* behind, down */
    }
    transfer_t *tr;
    char err[256];
    assert_int_equal(transfer_create(beam, &cfg, px, py, pz, 2 * strips, &tr, err, sizeof err), 0);
    double Q[8];
    transfer_modal_forces(tr, fx, fy, fz, Q);
    for (size_t j = 0; j < beam->n_modes; j++) {
        const double gain = Q[j] / beam->modal_mass[j];
        print_message("transfer: mode %zu: torque couples give %.12g, the beam's Eq. (14) gain %.12g\n", j + 1, gain,
                      beam->torque_gain[j]);
        assert_double_near(gain, beam->torque_gain[j], 1e-9 * fabs(beam->torque_gain[j]) + 1e-15);
    }
    transfer_destroy(tr);
    free(px), free(py), free(pz), free(fx), free(fy), free(fz);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    transfer_t *tr = NULL;
    char err[256];
    const double p = 0.0;
    assert_int_equal(transfer_create(beam, &cfg, &p, &p, &p, 0, &tr, err, sizeof err), -1);
    assert_int_equal(transfer_create(NULL, &cfg, &p, &p, &p, 1, &tr, err, sizeof err), -1);
    assert_null(tr);
    transfer_destroy(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_links_move_points_as_eq19_says),
        cmocka_unit_test(test_small_twist_is_a_rigid_rotation_of_the_section),
        cmocka_unit_test(test_power_is_conserved),
        cmocka_unit_test(test_uniform_torque_comes_back_as_eq14),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests_name("plant/coupling/transfer", tests, setup, teardown);
}
