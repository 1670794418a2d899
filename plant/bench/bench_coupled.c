/*
 * bench-coupled: the coupled step on the paper's wing (`make bench`):
 * plant/configs/hale.ini at 65 m/s (5x25, 10-chord free wake, its modes,
 * the structure's sub-steps and the iterated coupling as configured), the
 * wake grown to its full length first, then timed over 200 steps.
 *
 * Prints coupled_step_ms, coupled_realtime_factor (simulated over wall
 * time), the load solutions a step (mean, worst) and whether the
 * aeroelastic issue's bar (a real-time factor of at least 0.4) is met.
 */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "aeroelastic.h"
#include "wing_config.h"

#define COUPLED_BAR_REALTIME 0.4
#define COUPLED_TIMED_STEPS 200

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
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
    const double speed = 65.0;
    ae_t *ae;
    if (ae_create(&cfg, speed, cfg.alpha_deg, &ae, err, sizeof err) != 0) {
        fprintf(stderr, "bench-coupled: %s\n", err);
        return 2;
    }
    const long fill = (long)ceil(cfg.wake_chords * cfg.chordwise_panels) + 5;
    for (long k = 0; k < fill; k++) {
        if (ae_step(ae, 0.0) != 0) {
            fprintf(stderr, "bench-coupled: step %ld failed\n", k + 1);
            ae_destroy(ae);
            return 3;
        }
    }
    const unsigned long passes_before = ae->stats.passes, steps_before = ae->stats.steps;
    const double t0 = now_s();
    for (long k = 0; k < COUPLED_TIMED_STEPS; k++) {
        if (ae_step(ae, 0.0) != 0) {
            fprintf(stderr, "bench-coupled: step %ld failed\n", fill + k + 1);
            ae_destroy(ae);
            return 3;
        }
    }
    const double wall = now_s() - t0;
    const double step_ms = 1e3 * wall / COUPLED_TIMED_STEPS, factor = ae->dt * COUPLED_TIMED_STEPS / wall;
    printf("coupled_step_ms=%.2f\n", step_ms);
    printf("coupled_realtime_factor=%.3f\n", factor);
    printf("coupled_dt_ms=%.3f\n", 1e3 * ae->dt);
    printf("coupled_structure_substeps=%zu\n", ae->substeps);
    printf("coupled_load_solutions_mean=%.2f\n",
           (double)(ae->stats.passes - passes_before) / (double)(ae->stats.steps - steps_before));
    printf("coupled_load_solutions_worst=%d\n", ae->stats.worst_passes);
    printf("coupled_bar: real-time factor %.3f >= %.1f: %s\n", factor, COUPLED_BAR_REALTIME,
           factor >= COUPLED_BAR_REALTIME ? "met" : "MISSED");
    ae_destroy(ae);
    return 0;
}
