#include "cli.h"

#include <stdio.h>

int cli_load_config(const char *path, wing_config_t *cfg)
{
    char err[2 * WING_PATH_MAX + 256];
    if (wing_config_load(path, cfg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

int cli_gnuplot(const char *script)
{
    /* A fixed command, no user text in it: the shell only finds gnuplot on PATH. */
    FILE *gp = popen("gnuplot", "w"); // NOLINT(cert-env33-c)
    if (gp == NULL) {
        return -1;
    }
    fputs(script, gp);
    return (pclose(gp) == 0) ? 0 : -1;
}

int cli_load_flight(const char *path, wing_config_t *cfg, int have_alpha, double *alpha_deg)
{
    const int rc = cli_load_config(path, cfg);
    if (rc == CLI_EXIT_OK && !have_alpha) {
        *alpha_deg = cfg->alpha_deg;
    }
    return rc;
}
