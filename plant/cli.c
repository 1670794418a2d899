#include "cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

int cli_parse(const char *command, const char *usage, int argc, char **argv, const cli_opt_t *opts, size_t n_opts,
              const char **config)
{
    for (int i = 0; i < argc; i++) {
        const cli_opt_t *opt = NULL;
        for (size_t k = 0; k < n_opts && opt == NULL; k++) {
            if (strcmp(argv[i], opts[k].name) == 0 && (opts[k].kind == CLI_FLAG || i + 1 < argc)) {
                opt = &opts[k];
            }
        }
        if (opt == NULL) {
            if (argv[i][0] != '-' && *config == NULL) {
                *config = argv[i];
                continue;
            }
            fprintf(stderr, "wingsim %s: unexpected argument '%s'\n%s", command, argv[i], usage);
            return CLI_EXIT_USAGE;
        }
        char *end = NULL;
        switch (opt->kind) {
        case CLI_FLAG: *(int *)opt->value = 1; break;
        case CLI_DOUBLE: *(double *)opt->value = strtod(argv[++i], &end); break;
        case CLI_LONG: *(long *)opt->value = strtol(argv[++i], &end, 10); break;
        case CLI_STRING: *(const char **)opt->value = argv[++i]; break;
        }
        if (end != NULL && *end != '\0') {
            fprintf(stderr, "wingsim %s: '%s' is not a number\n", command, argv[i]);
            return CLI_EXIT_USAGE;
        }
        if (opt->given != NULL) {
            *opt->given = 1;
        }
    }
    return CLI_EXIT_OK;
}
