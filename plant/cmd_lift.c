/*
 * wingsim lift CONFIG --speed V --alphas A1,A2,... [--steps N]
 *
 * Lift against the root angle of attack, rigid and flexible (the paper's
 * Fig. 2a).  Rigid: the impulsive start marched to a steady state
 * (steady.h).  Flexible: the coupled wing from rest (aeroelastic.h), N
 * steps (2000), its lift averaged over the second half: the static
 * answer below the flutter speed, the mean about the oscillation above it.
 * Prints alpha_deg,lift_rigid_N,lift_flexible_N, a row per angle as done.
 */
#include <stdio.h>
#include <stdlib.h>

#include "aeroelastic.h"
#include "cli.h"
#include "steady.h"

static const char usage[] = "usage: wingsim lift CONFIG --speed V --alphas A1,A2,... [--steps N]\n";

#define LIFT_MAX_ALPHAS 32

int cmd_lift(int argc, char **argv)
{
    const char *config = NULL, *alphas_text = NULL;
    double speed = -1.0;
    long steps = 2000;
    const cli_opt_t opts[] = {
        {"--speed", CLI_DOUBLE, &speed, NULL},
        {"--alphas", CLI_STRING, &alphas_text, NULL},
        {"--steps", CLI_LONG, &steps, NULL},
    };
    if (cli_parse("lift", usage, argc, argv, opts, sizeof opts / sizeof opts[0], &config) != CLI_EXIT_OK) {
        return CLI_EXIT_USAGE;
    }
    double alphas[LIFT_MAX_ALPHAS];
    const int n = cli_parse_list(alphas_text, -45.0, false, 45.0, alphas, LIFT_MAX_ALPHAS);
    if (config == NULL || !(speed > 0.0 && speed <= 1000.0) || n <= 0 || steps < 100) {
        fprintf(stderr, "wingsim lift: need CONFIG, 0 < --speed <= 1000 m/s, --alphas A1,A2,... (-45..45 deg, up to "
                        "%d), --steps >= 100\n%s", LIFT_MAX_ALPHAS, usage);
        return CLI_EXIT_USAGE;
    }
    wing_config_t cfg;
    const int rc = cli_load_config(config, &cfg);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    printf("alpha_deg,lift_rigid_N,lift_flexible_N\n");
    for (int i = 0; i < n; i++) {
        char err[1024];
        steady_result_t rigid;
        ae_mean_t flexible;
        if (steady_solve(&cfg, speed, alphas[i], NULL, NULL, NULL, &rigid, err, sizeof err) != STEADY_OK ||
            ae_mean_over(&cfg, speed, alphas[i], steps, &flexible, err, sizeof err) != 0) {
            fprintf(stderr, "wingsim lift: %s\n", err);
            return CLI_EXIT_NUMERIC;
        }
        printf("%.4g,%.2f,%.2f\n", alphas[i], rigid.lift_n, flexible.lift_n);
        fflush(stdout);
    }
    return CLI_EXIT_OK;
}
