/*
 * wingsim - the wing simulator's command line: `wingsim SUBCOMMAND CONFIG
 * [options]`.  CSV on stdout (header first), diagnostics on stderr; exit 0
 * ok, 2 bad usage or configuration, 3 numerical failure (DESIGN.md).
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: wingsim SUBCOMMAND CONFIG [options]\n"
    "  modes CONFIG [--shapes FILE [--plot]]   natural modes: mode,frequency_hz,kind,torque_gain\n"
    "  steady CONFIG --speed V [--alpha DEG] [--rigid] [--steps N] [--history FILE]\n"
    "                                          impulsive start to steady state, rigid or flexible\n"
    "  run CONFIG --speed V --steps N --out DIR [--alpha DEG] [--controller none|fixed|tracking]\n"
    "      [--controller-on STEP] [--mu-c X] [--k3 X] [--wc-fixed X] [--disturb STEP:MODE:AMP]... [--plot]\n"
    "      [--can IFACE [--lockstep|--realtime] [--cmd-timeout-ms N] [--deadline-us N] [--on-miss hold|zero]]\n"
    "                                          the flexible wing in time: DIR/history.csv\n"
    "  fft HISTORY --from A --to B [--out FILE] [--fmax HZ]\n"
    "                                          FFT moduli of every mode over steps A..B-1 (Figs. 6b/6c)\n"
    "  replay CONFIG --log CAN_LOG --speed V [--out FILE]\n"
    "                                          a recorded sensor stream through the reference controller\n"
    "  flutter CONFIG --vmin A --vmax B [--steps N] [--alpha DEG] [--tol DV] [--runs R]\n"
    "                                          flutter speed from time-domain growth rates\n"
    "  sweep CONFIG --speeds V1,V2,... --out DIR [--steps N] [--alpha DEG]\n"
    "                                          limit cycles and FFT moduli across speeds (Fig. 3)\n"
    "  lift CONFIG --speed V --alphas A1,A2,... [--steps N]\n"
    "                                          lift against angle of attack, rigid and flexible (Fig. 2a)\n";

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs(usage, argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_EXIT_USAGE : CLI_EXIT_OK;
    }
    if (strcmp(argv[1], "modes") == 0) {
        return cmd_modes(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "steady") == 0) {
        return cmd_steady(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "run") == 0) {
        return cmd_run(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "fft") == 0) {
        return cmd_fft(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "replay") == 0) {
        return cmd_replay(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "flutter") == 0) {
        return cmd_flutter(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "sweep") == 0) {
        return cmd_sweep(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "lift") == 0) {
        return cmd_lift(argc - 2, argv + 2);
    }
    fprintf(stderr, "wingsim: unknown subcommand '%s'\n%s", argv[1], usage);
    return CLI_EXIT_USAGE;
}
