/*
 * wingsim flutter CONFIG --vmin A --vmax B [--mode J] [--steps N] [--alpha DEG] [--tol DV]
 *
 * The flutter speed from time-domain growth rates (aeroelastic.h,
 * ae_growth): mode J (2 by default) must decay at A and grow at B; the
 * bracket is then narrowed by regula falsi (Illinois) until it is narrower
 * than DV (1 m/s) or eight runs have been made.  Prints
 * flutter_speed_m_s,flutter_frequency_hz (the zero of the growth rate,
 * interpolated in the last bracket).  Each run is N steps (1300) of the
 * coupled wing from rest: tens of seconds.  A symmetric section at 0 deg
 * carries no load, so nothing starts moving: give --alpha.
 */
#include <math.h>
#include <stdio.h>

#include "aeroelastic.h"
#include "cli.h"

static const char usage[] =
    "usage: wingsim flutter CONFIG --vmin A --vmax B [--mode J] [--steps N] [--alpha DEG] [--tol DV]\n";

#define FLUTTER_MAX_RUNS 8

typedef struct {
    double speed, growth, frequency;
} sample_t;

static int sample(const wing_config_t *cfg, double speed, long steps, size_t mode, sample_t *s)
{
    s->speed = speed;
    if (ae_growth(cfg, speed, steps, mode, &s->growth, &s->frequency) != 0 || !isfinite(s->growth)) {
        fprintf(stderr, "wingsim flutter: the run at %.4g m/s failed\n", speed);
        return -1;
    }
    fprintf(stderr, "wingsim flutter: %.4g m/s: mode %zu growth %+.5f 1/s at %.3f Hz\n", speed, mode + 1, s->growth,
            s->frequency);
    return 0;
}

int cmd_flutter(int argc, char **argv)
{
    const char *config = NULL;
    double vmin = -1.0, vmax = -1.0, alpha = 0.0, tol = 1.0;
    long steps = 1300, mode = 2;
    int have_alpha = 0;
    const cli_opt_t opts[] = {
        {"--vmin", CLI_DOUBLE, &vmin, NULL},   {"--vmax", CLI_DOUBLE, &vmax, NULL},
        {"--mode", CLI_LONG, &mode, NULL},     {"--steps", CLI_LONG, &steps, NULL},
        {"--alpha", CLI_DOUBLE, &alpha, &have_alpha}, {"--tol", CLI_DOUBLE, &tol, NULL},
    };
    if (cli_parse("flutter", usage, argc, argv, opts, sizeof opts / sizeof opts[0], &config) != CLI_EXIT_OK) {
        return CLI_EXIT_USAGE;
    }
    if (config == NULL || !(vmin > 0.0 && vmin < vmax && vmax <= 1000.0) || mode < 1 || steps < 100 ||
        !(tol > 0.0) || !(alpha >= -45.0 && alpha <= 45.0)) {
        fprintf(stderr, "wingsim flutter: need CONFIG, 0 < --vmin < --vmax <= 1000 m/s, --mode >= 1, "
                        "--steps >= 100, --tol > 0\n%s", usage);
        return CLI_EXIT_USAGE;
    }
    wing_config_t cfg;
    const int rc = cli_load_flight(config, &cfg, have_alpha, &alpha);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    if (mode > cfg.modes) {
        fprintf(stderr, "wingsim flutter: --mode %ld, but %s keeps %d modes\n", mode, config, cfg.modes);
        return CLI_EXIT_USAGE;
    }
    cfg.alpha_deg = alpha;
    const size_t j = (size_t)(mode - 1);
    sample_t lo, hi;
    if (sample(&cfg, vmin, steps, j, &lo) != 0 || sample(&cfg, vmax, steps, j, &hi) != 0) {
        return CLI_EXIT_NUMERIC;
    }
    if (!(lo.growth < 0.0 && hi.growth > 0.0)) {
        fprintf(stderr, "wingsim flutter: mode %ld %s at both %.4g and %.4g m/s: no onset in between\n", mode,
                lo.growth >= 0.0 ? "grows" : "decays", vmin, vmax);
        return CLI_EXIT_NUMERIC;
    }
    int kept_lo = 0, kept_hi = 0; /* Illinois: halve the weight of an end kept twice */
    double w_lo = 1.0, w_hi = 1.0;
    for (int runs = 2; runs < FLUTTER_MAX_RUNS && hi.speed - lo.speed > tol; runs++) {
        const double ga = w_lo * lo.growth, gb = w_hi * hi.growth;
        sample_t mid;
        if (sample(&cfg, lo.speed + (hi.speed - lo.speed) * (-ga) / (gb - ga), steps, j, &mid) != 0) {
            return CLI_EXIT_NUMERIC;
        }
        if (mid.growth < 0.0) {
            lo = mid;
            w_lo = 1.0;
            w_hi = (++kept_hi >= 2) ? 0.5 * w_hi : w_hi;
            kept_lo = 0;
        } else {
            hi = mid;
            w_hi = 1.0;
            w_lo = (++kept_lo >= 2) ? 0.5 * w_lo : w_lo;
            kept_hi = 0;
        }
    }
    const double s = -lo.growth / (hi.growth - lo.growth);
    printf("flutter_speed_m_s,flutter_frequency_hz\n");
    printf("%.4f,%.4f\n", lo.speed + s * (hi.speed - lo.speed), lo.frequency + s * (hi.frequency - lo.frequency));
    return CLI_EXIT_OK;
}
