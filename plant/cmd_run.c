/*
 * wingsim run CONFIG --speed V --steps N --out DIR [--alpha DEG]
 *
 * The flexible wing in the time domain (aeroelastic.h), from rest and an
 * impulsive start.  Writes DIR/history.csv (step,t_s,y1..ym,V,torque), a
 * row a step, flushed as it goes, so a run that diverges keeps everything
 * it computed.  Prints the last row's modal coordinates.  Without a
 * controller on the bus V and the torque are 0.
 */
#include <errno.h>
#include <stdio.h>
#include <sys/stat.h>

#include "aeroelastic.h"
#include "cli.h"

static const char usage[] = "usage: wingsim run CONFIG --speed V --steps N --out DIR [--alpha DEG]\n";

static void write_row(FILE *f, size_t step, const ae_t *ae, double v, double torque)
{
    fprintf(f, "%zu,%.6f", step, ae_time(ae));
    for (size_t j = 0; j < ae->m; j++) {
        fprintf(f, ",%.9e", ae_q(ae)[j]);
    }
    fprintf(f, ",%.6g,%.6g\n", v, torque);
}

int cmd_run(int argc, char **argv)
{
    const char *config = NULL, *out_dir = NULL;
    double speed = -1.0, alpha = 0.0;
    long steps = -1;
    int have_alpha = 0;
    const cli_opt_t opts[] = {
        {"--speed", CLI_DOUBLE, &speed, NULL},
        {"--alpha", CLI_DOUBLE, &alpha, &have_alpha},
        {"--steps", CLI_LONG, &steps, NULL},
        {"--out", CLI_STRING, &out_dir, NULL},
    };
    if (cli_parse("run", usage, argc, argv, opts, sizeof opts / sizeof opts[0], &config) != CLI_EXIT_OK) {
        return CLI_EXIT_USAGE;
    }
    if (config == NULL || out_dir == NULL || !(speed > 0.0 && speed <= 1000.0) || steps < 1 ||
        !(alpha >= -45.0 && alpha <= 45.0)) {
        fprintf(stderr, "wingsim run: need CONFIG, 0 < --speed <= 1000 m/s, --steps >= 1, --out DIR\n%s", usage);
        return CLI_EXIT_USAGE;
    }
    wing_config_t cfg;
    int rc = cli_load_flight(config, &cfg, have_alpha, &alpha);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    if (mkdir(out_dir, 0777) != 0 && errno != EEXIST) {
        perror(out_dir);
        return CLI_EXIT_USAGE;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/history.csv", out_dir);
    FILE *history = fopen(path, "w");
    if (history == NULL) {
        perror(path);
        return CLI_EXIT_USAGE;
    }
    ae_t *ae;
    char err[1024];
    if (ae_create(&cfg, speed, alpha, &ae, err, sizeof err) != 0) {
        fprintf(stderr, "wingsim run: %s\n", err);
        fclose(history);
        return CLI_EXIT_USAGE;
    }
    fprintf(history, "step,t_s");
    for (size_t j = 0; j < ae->m; j++) {
        fprintf(history, ",y%zu", j + 1);
    }
    fprintf(history, ",V,torque\n");
    write_row(history, 0, ae, 0.0, 0.0);
    rc = CLI_EXIT_OK;
    long done = 0;
    for (long k = 1; k <= steps; k++) {
        const int st = ae_step(ae, 0.0); /* no controller yet: V = 0 */
        if (st != 0) {
            fprintf(stderr, "wingsim run: step %ld (t = %.4f s): %s\n", k, ae_time(ae),
                    st == -1 ? "the influence matrix is singular" : "the modal state or the wake is no longer finite");
            rc = CLI_EXIT_NUMERIC;
            break;
        }
        write_row(history, (size_t)k, ae, 0.0, 0.0);
        fflush(history);
        done = k;
    }
    fclose(history);
    fprintf(stderr, "wingsim run: %ld steps of %.6f s at %.4g m/s: %s\n", done, ae->dt, speed, path);
    fprintf(stderr,
            "wingsim run: structure %zu sub-steps a step (h w %.3f); load solutions a step: mean %.2f, worst %d, "
            "%lu steps ended unconverged at tol %.1e\n",
            ae->substeps, ae->hw, ae->stats.steps ? (double)ae->stats.passes / (double)ae->stats.steps : 0.0,
            ae->stats.worst_passes, ae->stats.unconverged, ae->cfg.coupling_tol);
    printf("step,t_s");
    for (size_t j = 0; j < ae->m; j++) {
        printf(",y%zu", j + 1);
    }
    printf("\n");
    printf("%ld,%.6f", done, ae_time(ae));
    for (size_t j = 0; j < ae->m; j++) {
        printf(",%.9e", ae_q(ae)[j]);
    }
    printf("\n");
    ae_destroy(ae);
    return rc;
}
