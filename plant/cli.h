/*
 * cli - what every wingsim subcommand shares: exit codes, loading the
 * configuration with its error report, and running gnuplot.
 */
#ifndef CLI_H
#define CLI_H

#include "wing_config.h"

enum {
    CLI_EXIT_OK = 0,
    CLI_EXIT_USAGE = 2,      /* bad usage or configuration */
    CLI_EXIT_NUMERIC = 3,    /* numerical failure */
};

/* Load CONFIG; on error print "FILE:LINE: key: ..." to stderr and return CLI_EXIT_USAGE. */
int cli_load_config(const char *path, wing_config_t *cfg);

/* cli_load_config, then the root angle: the command line's when given (have_alpha), else CONFIG's. */
int cli_load_flight(const char *path, wing_config_t *cfg, int have_alpha, double *alpha_deg);

/* Pipe a gnuplot script; 0 when gnuplot ran and succeeded. */
int cli_gnuplot(const char *script);

int cmd_modes(int argc, char **argv);
int cmd_steady(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_flutter(int argc, char **argv);

#endif
