/*
 * The flight loop and its stages (plant/sim): the actuator is Eq. (10), the
 * sensor hands the controller the true mode-2 state, each command acts over
 * the next step, kicks land on their step, the reference law comes on the
 * step after --controller-on, and the loop stops where it is told.  A small
 * wing in almost no air (2 x 6 panels, rho 1e-9): the structure alone, so
 * each stage's effect can be told from the physics.
 */
#include "sf_test.h"

#include <math.h>
#include <string.h>

#include "airless_wing.h"
#include "cli.h"
#include "controllers.h"
#include "sim.h"

static void test_the_actuator_is_eq_10(void **state)
{
    (void)state;
    const wing_config_t cfg = airless_wing();
    sim_actuator_t a;
    sim_actuator_init(&a, &cfg);
    assert_double_near(sim_actuator_torque(&a, 0.0), 0.0, 0.0);
    assert_double_near(sim_actuator_torque(&a, -1.3), sim_actuator_torque(&a, 1.3), 0.0);
    assert_double_near(sim_actuator_torque(&a, 1.3), 300.0 * tanh(0.5 * 1.69), 1e-12);
    assert_double_near(sim_actuator_torque(&a, 100.0), 300.0, 1e-9); /* tanh saturates: K1 is the most */
}

static void test_kicks_are_read_strictly(void **state)
{
    (void)state;
    sim_disturbance_t d = {.n = 0};
    char err[256];
    assert_int_equal(sim_disturbance_add(&d, "1:2:0.9", 3, err, sizeof err), 0);
    assert_int_equal(sim_disturbance_add(&d, "5500:3:-2e-3", 3, err, sizeof err), 0);
    assert_int_equal(d.n, 2);
    assert_int_equal(d.kicks[1].step, 5500);
    assert_int_equal(d.kicks[1].mode, 2);
    assert_double_near(d.kicks[1].amp, -2e-3, 0.0);
    static const char *const bad[] = {"1:2",    "0:2:0.9", "1:4:0.9", "1:0:0.9",   "1:2:nan", "1:2:0.9x", "x:2:1",
                                      "1::0.9", "1:2:",    "",        "99999999999999999999:2:1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (sim_disturbance_add(&d, bad[i], 3, err, sizeof err) != -1 || strstr(err, "want STEP:MODE:AMP") == NULL) {
            fail_msg("'%s' was taken", bad[i]);
        }
    }
    assert_int_equal(d.n, 2);
}

/* A controller that answers from a script and keeps what it was shown. */
#define SCRIPT_STEPS 40
typedef struct {
    double v[SCRIPT_STEPS + 1];
    sim_sample_t seen[SCRIPT_STEPS + 1];
    long last_step;
} scripted_t;

static double scripted_command(void *self, long step, double t_s, const sim_sample_t *sample)
{
    (void)t_s;
    scripted_t *s = self;
    s->seen[step] = *sample;
    s->last_step = step;
    return s->v[step];
}

static double scripted_frequency(const void *self)
{
    (void)self;
    return 7.0;
}

/* What the observer saw: the torque acting over each step and the modal state after it. */
typedef struct {
    double torque[SCRIPT_STEPS + 1], q2[SCRIPT_STEPS + 1], q2dot[SCRIPT_STEPS + 1], v[SCRIPT_STEPS + 1];
    double wc;
    long stop_at;
} watched_t;

static int watch(void *self, long step, const ae_t *ae, double v, double wc)
{
    watched_t *w = self;
    w->torque[step] = ae_torque(ae);
    w->q2[step] = ae_q(ae)[1];
    w->q2dot[step] = ae_qdot(ae)[1];
    w->v[step] = v;
    w->wc = wc;
    return step == w->stop_at;
}

/* The small wing at 65 m/s, at rest. */
static ae_t *small_ae(void)
{
    const wing_config_t cfg = airless_wing();
    char err[1024];
    ae_t *ae;
    if (ae_create(&cfg, 65.0, 0.0, &ae, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    return ae;
}

/* Kicks from their command-line texts (NULL ends the list early). */
static sim_disturbance_t kicks(const char *first, const char *second)
{
    sim_disturbance_t d = {.n = 0};
    char err[256];
    const char *texts[] = {first, second};
    for (size_t i = 0; i < 2 && texts[i] != NULL; i++) {
        if (sim_disturbance_add(&d, texts[i], 3, err, sizeof err) != 0) {
            fail_msg("%s", err);
        }
    }
    return d;
}

/* steps of the loop with this controller, every step into *w (stopping at w->stop_at); *done the last. */
static sim_status_t fly(ae_t *ae, const sim_disturbance_t *d, sim_controller_t controller, long steps, watched_t *w,
                        long *done)
{
    sim_t sim;
    sim_init(&sim, ae, d, controller);
    return sim_run(&sim, steps, (sim_observer_t){.self = w, .step = watch}, done);
}

static void test_each_command_acts_over_the_next_step(void **state)
{
    (void)state;
    ae_t *ae = small_ae();
    static scripted_t script;
    for (long k = 0; k <= SCRIPT_STEPS; k++) {
        script.v[k] = 0.05 * (double)k * ((k % 2) ? 1.0 : -1.0);
    }
    static watched_t seen;
    seen.stop_at = 25;
    long done = -1;
    const sim_controller_t scripted = {.self = &script, .command = scripted_command, .frequency = scripted_frequency};
    assert_int_equal(fly(ae, NULL, scripted, SCRIPT_STEPS, &seen, &done), SIM_STOPPED);
    assert_int_equal(done, 25);
    assert_int_equal(script.last_step, 25);
    assert_double_near(seen.wc, 7.0, 0.0);
    assert_double_near(seen.torque[1], 0.0, 0.0); /* from rest: nothing commanded before step 1 */
    for (long k = 1; k <= 25; k++) {
        /* the sensor: the true mode-2 state after the step, exactly */
        assert_double_near(script.seen[k].y2, seen.q2[k], 0.0);
        assert_double_near(script.seen[k].y2dot, seen.q2dot[k], 0.0);
        assert_double_near(seen.v[k], script.v[k], 0.0);
        if (k > 1) { /* the actuator: step k's torque is Eq. (10) of step k-1's command */
            assert_double_near(seen.torque[k], 300.0 * tanh(0.5 * script.v[k - 1] * script.v[k - 1]), 1e-12);
        }
    }
    ae_destroy(ae);
}

static void test_kicks_land_on_their_step(void **state)
{
    (void)state;
    ae_t *calm = small_ae(), *kicked = small_ae();
    const sim_disturbance_t d = kicks("10:2:0.01", NULL);
    static watched_t wa, wb;
    wa.stop_at = wb.stop_at = -1;
    long done;
    assert_int_equal(fly(calm, NULL, sim_controller_none(), 12, &wa, &done), SIM_OK);
    assert_int_equal(fly(kicked, &d, sim_controller_none(), 12, &wb, &done), SIM_OK);
    assert_int_equal(done, 12);
    for (long k = 1; k < 10; k++) {
        assert_double_near(wb.q2[k], wa.q2[k], 0.0);
    }
    /* added before step 10, then one step of the mode's own motion: within a step's swing of 0.01 */
    const double omega2 = sqrt(ae_beam(kicked)->omega2[1]), dt = ae_dt(kicked);
    assert_double_near(wb.q2[10] - wa.q2[10], 0.01 * cos(omega2 * dt), 1e-3 * 0.01);
    assert_double_near(wa.v[5], 0.0, 0.0); /* none: no command, ever */
    assert_double_near(wa.wc, 0.0, 0.0);
    ae_destroy(calm);
    ae_destroy(kicked);
}

/* The reference law behind the interface: off up to step `on`, then the law itself on the samples shown. */
static void test_the_reference_law_comes_on_after_its_step(void **state)
{
    (void)state;
    ae_t *ae = small_ae();
    const sim_disturbance_t d = kicks("1:2:0.05", NULL);
    refctl_cfg_t law_cfg = cli_controller_cfg(ae_config(ae), ae_dt(ae)); /* hale.ini's [controller] */
    law_cfg.f_max_hz = 20.0; /* the 2-panel wing's 9 ms step: below 1/(4 dt) */
    refctl_t law, twin;
    char err[256];
    if (refctl_init(&law, &law_cfg, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    assert_int_equal(refctl_init(&twin, &law_cfg, err, sizeof err), 0);
    sim_refctl_t reference = {.law = &law, .mode = REFCTL_TRACKING, .on = 20};
    static watched_t seen;
    seen.stop_at = -1;
    long done;
    assert_int_equal(fly(ae, &d, sim_controller_refctl(&reference), SCRIPT_STEPS, &seen, &done), SIM_OK);
    /* the twin, driven by hand on the same samples, entering TRACKING before step 21's sample */
    for (long k = 1; k <= SCRIPT_STEPS; k++) {
        if (k == 21) {
            refctl_set_mode(&twin, REFCTL_TRACKING);
        }
        const double v = refctl_step(&twin, seen.q2[k], seen.q2dot[k]);
        assert_double_near(seen.v[k], v, 0.0);
        if (k <= 20) {
            assert_double_near(v, 0.0, 0.0);
        }
    }
    assert_true(fabs(seen.v[21]) > 0.0);
    assert_double_near(seen.wc, twin.wc, 0.0);
    ae_destroy(ae);
}

static void test_a_diverging_wing_stops_the_loop(void **state)
{
    (void)state;
    ae_t *ae = small_ae();
    const sim_disturbance_t d = kicks("3:1:1e300", "4:1:1e300");
    static watched_t seen;
    seen.stop_at = -1;
    long done = -1;
    const sim_status_t st = fly(ae, &d, sim_controller_none(), 10, &seen, &done);
    print_message("sim: kicks of 1e300: status %d after step %ld\n", st, done);
    assert_true(st == SIM_DIVERGED || st == SIM_SINGULAR); /* a lattice gone to 1e300 m may be either first */
    assert_true(done >= 2 && done < 10);
    ae_destroy(ae);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_actuator_is_eq_10),
        cmocka_unit_test(test_kicks_are_read_strictly),
        cmocka_unit_test(test_each_command_acts_over_the_next_step),
        cmocka_unit_test(test_kicks_land_on_their_step),
        cmocka_unit_test(test_the_reference_law_comes_on_after_its_step),
        cmocka_unit_test(test_a_diverging_wing_stops_the_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
