/*
 * bench-coupled: the coupled step on the paper's wing (`make bench`):
 * plant/configs/hale.ini at 65 m/s (5x25, 10-chord free wake, its modes,
 * the structure's sub-steps and the iterated coupling as configured), the
 * wake grown to its full length first, then timed over 200 steps.
 *
 * The same run is made twice in one process: as configured (the far wake
 * expanded, [aero] far_wake) and with every wake velocity summed segment by
 * segment.  Prints coupled_step_ms and coupled_realtime_factor (simulated
 * over wall time) for both, the load solutions a step (mean, worst), how
 * far the far wake moves CL (the largest relative difference over every
 * step of the run) and whether the aeroelastic issue's bars are met: a
 * real-time factor of at least 0.4, CL moved by at most 1e-6.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "aeroelastic.h"
#include "wing_config.h"

#define COUPLED_BAR_REALTIME 0.4
#define COUPLED_BAR_FAR_CL 1e-6
#define COUPLED_TIMED_STEPS 200

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct {
    double step_ms, factor, dt, passes_mean;
    int passes_worst;
    size_t substeps;
} timing_t;

/* Fill the wake, then time COUPLED_TIMED_STEPS steps; CL after every step into cl (fill + timed). 0 or 3. */
static int run(const wing_config_t *cfg, long fill, double *cl, timing_t *out)
{
    const double speed = 65.0;
    char err[2048];
    ae_t *ae;
    if (ae_create(cfg, speed, cfg->alpha_deg, &ae, err, sizeof err) != 0) {
        fprintf(stderr, "bench-coupled: %s\n", err);
        return 3;
    }
    for (long k = 0; k < fill; k++) {
        if (ae_step(ae, 0.0) != 0) {
            fprintf(stderr, "bench-coupled: step %ld failed\n", k + 1);
            ae_destroy(ae);
            return 3;
        }
        cl[k] = ae_lift_coefficient(ae);
    }
    const unsigned long passes_before = ae_stats(ae)->passes, steps_before = ae_stats(ae)->steps;
    const double t0 = now_s();
    for (long k = 0; k < COUPLED_TIMED_STEPS; k++) {
        if (ae_step(ae, 0.0) != 0) {
            fprintf(stderr, "bench-coupled: step %ld failed\n", fill + k + 1);
            ae_destroy(ae);
            return 3;
        }
        cl[fill + k] = ae_lift_coefficient(ae);
    }
    const double wall = now_s() - t0;
    *out = (timing_t){1e3 * wall / COUPLED_TIMED_STEPS, ae_dt(ae) * COUPLED_TIMED_STEPS / wall, ae_dt(ae),
                      (double)(ae_stats(ae)->passes - passes_before) / (double)(ae_stats(ae)->steps - steps_before),
                      ae_stats(ae)->worst_passes, ae_substeps(ae)};
    ae_destroy(ae);
    return 0;
}

int main(int argc, char **argv)
{
    const char *config = (argc > 1) ? argv[1] : "plant/configs/hale.ini";
    wing_config_t cfg;
    char err[2048];
    if (wing_config_load(config, &cfg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    const long fill = (long)ceil(cfg.wake_chords * cfg.chordwise_panels) + 5, steps = fill + COUPLED_TIMED_STEPS;
    double *cl = calloc(2 * (size_t)steps, sizeof *cl);
    if (cl == NULL) {
        fprintf(stderr, "bench-coupled: out of memory\n");
        return 3;
    }
    wing_config_t exact = cfg;
    exact.far_wake_theta = 0.0;
    timing_t t, te;
    if (run(&cfg, fill, cl, &t) != 0 || run(&exact, fill, cl + steps, &te) != 0) {
        free(cl);
        return 3;
    }
    double moved = 0.0;
    for (long k = 0; k < steps; k++) {
        moved = fmax(moved, fabs(cl[k] - cl[steps + k]) / fabs(cl[steps + k]));
    }
    free(cl);
    printf("coupled_step_ms=%.2f\n", t.step_ms);
    printf("coupled_realtime_factor=%.3f\n", t.factor);
    printf("coupled_far_wake_theta=%g\n", cfg.far_wake_theta);
    printf("coupled_step_ms_exact_wake=%.2f\n", te.step_ms);
    printf("coupled_realtime_factor_exact_wake=%.3f\n", te.factor);
    printf("coupled_dt_ms=%.3f\n", 1e3 * t.dt);
    printf("coupled_structure_substeps=%zu\n", t.substeps);
    printf("coupled_load_solutions_mean=%.2f\n", t.passes_mean);
    printf("coupled_load_solutions_worst=%d\n", t.passes_worst);
    printf("coupled_far_wake_cl_rel_diff=%.2e\n", moved);
    printf("coupled_bar: real-time factor %.3f >= %.1f: %s\n", t.factor, COUPLED_BAR_REALTIME,
           t.factor >= COUPLED_BAR_REALTIME ? "met" : "MISSED");
    printf("coupled_bar: the far wake moves CL by %.2e <= %.0e over %ld steps: %s\n", moved, COUPLED_BAR_FAR_CL,
           steps, moved <= COUPLED_BAR_FAR_CL ? "met" : "MISSED");
    return 0;
}
