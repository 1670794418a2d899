/*
 * wingsim steady CONFIG --speed V [--alpha DEG] [--rigid] [--history FILE]
 *
 * Impulsive start, marched until CL settles (steady.h).  Prints
 * speed_m_s,alpha_deg,CL,CDi,lift_N,tip_deflection_m,tip_twist_deg.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "steady.h"

static const char usage[] = "usage: wingsim steady CONFIG --speed V [--alpha DEG] [--rigid] [--history FILE]\n";

int cmd_steady(int argc, char **argv)
{
    const char *config = NULL, *history_path = NULL;
    double speed = -1.0, alpha = 0.0;
    int have_alpha = 0, rigid = 0;
    for (int i = 0; i < argc; i++) {
        char *end = NULL;
        if (strcmp(argv[i], "--speed") == 0 && i + 1 < argc) {
            speed = strtod(argv[++i], &end);
        } else if (strcmp(argv[i], "--alpha") == 0 && i + 1 < argc) {
            alpha = strtod(argv[++i], &end);
            have_alpha = 1;
        } else if (strcmp(argv[i], "--rigid") == 0) {
            rigid = 1;
        } else if (strcmp(argv[i], "--history") == 0 && i + 1 < argc) {
            history_path = argv[++i];
        } else if (argv[i][0] != '-' && config == NULL) {
            config = argv[i];
        } else {
            fprintf(stderr, "wingsim steady: unexpected argument '%s'\n%s", argv[i], usage);
            return CLI_EXIT_USAGE;
        }
        if (end != NULL && *end != '\0') {
            fprintf(stderr, "wingsim steady: '%s' is not a number\n", argv[i]);
            return CLI_EXIT_USAGE;
        }
    }
    if (config == NULL || !(speed > 0.0 && speed <= 1000.0) || !(alpha >= -45.0 && alpha <= 45.0)) {
        fprintf(stderr, "wingsim steady: need CONFIG and 0 < --speed <= 1000 m/s, |--alpha| <= 45 deg\n%s", usage);
        return CLI_EXIT_USAGE;
    }
    wing_config_t cfg;
    int rc = cli_load_config(config, &cfg);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    if (!have_alpha) {
        alpha = cfg.alpha_deg;
    }
    if (!rigid) {
        fputs("wingsim steady: the flexible wing needs the aeroelastic coupling, not built yet: use --rigid\n",
              stderr);
        return CLI_EXIT_USAGE;
    }
    FILE *history = NULL;
    if (history_path != NULL && (history = fopen(history_path, "w")) == NULL) {
        perror(history_path);
        return CLI_EXIT_USAGE;
    }
    steady_result_t res;
    char err[1024];
    const steady_status_t st = steady_solve(&cfg, speed, alpha, history, &res, err, sizeof err);
    if (history != NULL) {
        fclose(history);
    }
    if (st != STEADY_OK) {
        fprintf(stderr, "wingsim steady: %s\n", err);
        return (st == STEADY_ERR_SETUP) ? CLI_EXIT_USAGE : CLI_EXIT_NUMERIC;
    }
    fprintf(stderr, "wingsim steady: converged after %zu steps (%.1f chords)\n", res.steps, res.chords);
    printf("speed_m_s,alpha_deg,CL,CDi,lift_N,tip_deflection_m,tip_twist_deg\n");
    printf("%.6g,%.6g,%.6f,%.6f,%.3f,%.6f,%.6f\n", speed, alpha, res.cl, res.cdi, res.lift_n, 0.0, 0.0);
    return CLI_EXIT_OK;
}
