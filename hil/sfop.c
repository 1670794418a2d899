/*
 * sfop - the operator's node on the satflutter bus.
 *
 *   sfop send --can IFACE [--key FILE] off|fixed|tracking|adaptive [--wc RAD_S] [--mu-c PER_S] [--k3 PER_RAD]
 *             [--k3-max PER_RAD] [--hold S] [--release FRACTION] [--v-limit FRACTION] [--mu-limit PER_S]
 *             [--amp-damping RAD_S]
 *   sfop send --can IFACE [--key FILE] adapt --k3-max ... (ADAPTIVE's schedule alone)
 *       One CTRL_MODE with its CRC and a fresh alive counter (kept in
 *       $SFOP_STATE_DIR or /tmp, one file per interface and stream: the
 *       firmware takes any advance and refuses a repeat) and its CTRL_AUTH,
 *       signed with the key (hil/op_auth.h: the freshness counter in
 *       FILE.fresh, moved past the firmware's AUTH_STATUS first).  With
 *       ADAPTIVE's schedule (the options from --k3-max on: CTRL_ADAPT's
 *       K3_max, envelope_hold, K3_release, V_limit, mu_limit, amp_damping)
 *       a CTRL_ADAPT and its CTRL_AUTH go first; `adapt` sends that alone.
 *       The words are read as a scenario's "at STEP mode ..." and "at STEP
 *       adapt ..." (hil/scenario.h), with the same bounds.  Then telemetry
 *       for at most 2 s, until CTRL_STATUS shows the mode asked for and
 *       AUTH_STATUS has passed the commands' freshness with CTRL_FAULTS
 *       after it, to say whether the firmware took them.  Without --key the
 *       commands go out unauthenticated, as any node could send them, and
 *       the firmware refuses them.  What is left out is the firmware's
 *       default (firmware/port/fw_config.h: the reference wing's).
 *   sfop monitor --can IFACE [--seconds S] [--every N]
 *       Every frame decoded with the DBC's signal names and SI units;
 *       WING_SENSE and CTRL_CMD only every Nth (27: ~10 a second at the
 *       wing's 3.7 ms step).  A frame that fails its checks is shown with
 *       the reason.
 *   sfop scenario --can IFACE FILE --log CAN_LOG [--dt-us DT] [--key FILE]
 *       The harness's operator and logger: every frame on the bus, ours
 *       included, to CAN_LOG in candump -l format with the kernel's receive
 *       time; the scenario's (hil/scenario.h: read whole and strictly, a bad
 *       line an error at its file and line, exit 2) "at STEP mode ..." and
 *       "at STEP adapt ..." lines sent when the plant reaches STEP (signed
 *       with --key), and every "at STEP ..." line printed to stdout as
 *       "event STEP ACTION..." for the harness to carry out (hil/loop).
 *       The step is WING_SENSE's, or with --dt-us the simulated time of
 *       PLANT_HB over DT when that is further on: a scenario that cuts the
 *       sensor frames must still reach the step that restores them.
 *       Ends when the plant says STOPPING, or on SIGINT/SIGTERM.
 *
 *   sfop keygen FILE
 *       A new operator's key from the kernel's random source, as 32 hex
 *       digits in FILE, created with mode 0600 (an existing FILE is never
 *       overwritten).
 *
 * Exit 0; 1 the bus or a file cannot be used, or `send` saw no reply or its
 * command not taken; 2 usage.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fw_config.h"
#include "op_auth.h"
#include "scenario.h"
#include "sf_canlog.h"
#include "sf_keystore.h"
#include "sf_proto.h"
#include "sf_socketcan.h"
#include "sf_version.h"

#define SFOP_STEP_MODULO 4096L
#define SFOP_MAX_ADVANCE 64L /* steps between two sensor frames the loop can lose (netem's 20 %: a few) */

/* What goes out for a gain left out: the firmware's own defaults, the reference wing's (firmware/port/fw_config.h,
 * which tests/firmware/test_fw_config holds to plant/configs/hale.ini [controller]). */
static const fw_app_cfg_t g_reference = FW_CONFIG_REFERENCE(FW_CONFIG_DT_US, FW_CONFIG_K3_REFERENCE,
                                                            FW_CONFIG_STALE_PERIODS);

static sf_ctrl_mode_t default_mode(void)
{
    const fw_ctl_gains_t *g = &g_reference.ctl.gains_default;
    return (sf_ctrl_mode_t){.wc_fixed_mrad_s = (int32_t)g->wc_fixed_mrad_s, .mu_c_milli_s = (int32_t)g->mu_c_milli_s,
                            .k3_centi_rad = g->k3_centi_rad};
}

static sf_ctrl_adapt_t default_adapt(void)
{
    const fw_ctl_adapt_t *a = &g_reference.ctl.adapt_default;
    return (sf_ctrl_adapt_t){.k3_max_centi_rad = a->k3_max_centi_rad, .env_hold_ms = a->env_hold_ms,
                             .k3_release_pct = a->k3_release_pct, .v_limit_pct = a->v_limit_pct,
                             .mu_limit_s = a->mu_limit_s, .amp_damping_rad_s = a->amp_damping_rad_s};
}

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static const char usage_text[] =
    "usage: sfop send --can IFACE [--key FILE] off|fixed|tracking|adaptive [--wc RAD_S] [--mu-c PER_S]\n"
    "                 [--k3 PER_RAD] [--k3-max PER_RAD] [--hold S] [--release FRACTION] [--v-limit FRACTION]\n"
    "                 [--mu-limit PER_S] [--amp-damping RAD_S]\n"
    "       sfop send --can IFACE [--key FILE] adapt [--k3-max PER_RAD] ... [--amp-damping RAD_S]\n"
    "       sfop monitor --can IFACE [--seconds S] [--every N]\n"
    "       sfop scenario --can IFACE FILE --log CAN_LOG [--dt-us DT] [--key FILE]\n"
    "       sfop keygen FILE\n"
    "       sfop --help | --version\n";

static int usage(const char *why)
{
    fprintf(stderr, "sfop: %s\n%s", why, usage_text);
    return 2;
}

/* --help, -h or --version anywhere on the line: answered on stdout, whatever else is there. */
static bool answered(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(usage_text, stdout);
            return true;
        }
        if (strcmp(argv[i], "--version") == 0) {
            printf("sfop %s\n", SF_VERSION);
            return true;
        }
    }
    return false;
}

/* A whole number in [lo, hi] from text, or -1 (and *out untouched). */
static int parse_long(const char *text, long lo, long hi, long *out)
{
    char *end = NULL;
    errno = 0;
    const long v = (text != NULL) ? strtol(text, &end, 0) : 0;
    if (text == NULL || end == text || *end != '\0' || errno != 0 || v < lo || v > hi) {
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_double(const char *text, double *out)
{
    char *end = NULL;
    const double v = (text != NULL) ? strtod(text, &end) : 0.0;
    if (text == NULL || end == text || *end != '\0' || !isfinite(v)) {
        return -1;
    }
    *out = v;
    return 0;
}

/* ---- decoding with the DBC's names ------------------------------------------ */

typedef struct {
    const char *name, *unit;
    int unit_exp;
} dbc_signal_t;

#define SFOP_SIG(T, field, dbc_name, start, bits, sgn, scale, exp, unit, min, max, comment) {#dbc_name, unit, exp},
#define SFOP_SIG_TABLE(NAME, name, id, tx, rx, cycle, comment) \
    static const dbc_signal_t dbc_##name[] = {SF_SIGNALS_##NAME(SFOP_SIG, ~)};
SF_MESSAGES(SFOP_SIG_TABLE)
#undef SFOP_SIG_TABLE
#undef SFOP_SIG
#define SFOP_SIG_PTR(NAME, name, id, tx, rx, cycle, comment) dbc_##name,
static const dbc_signal_t *const dbc_signals[SF_MSG_COUNT] = {SF_MESSAGES(SFOP_SIG_PTR)};
#undef SFOP_SIG_PTR

static const char *mode_name(int32_t mode)
{
    static const char *const names[] = {"OFF", "FIXED", "TRACKING", "FAILSAFE", "ADAPTIVE"};
    return (mode >= 0 && mode <= 4) ? names[mode] : "?";
}

/* "WING_SENSE step=12 y2=0.001234 rad ..." into line; the frame's checks but no sequence. */
static void decode(const sf_frame_t *frame, char *line, size_t size)
{
    const sf_msg_t msg = sf_msg_from_id(frame->id);
    if (msg == SF_MSG_COUNT) {
        snprintf(line, size, "%03X (not ours)", (unsigned)frame->id);
        return;
    }
    sf_seq_t seq = sf_seq_any();
    int32_t fields[8] = {0};
    const sf_status_t st = sf_unpack_frame(msg, frame, &seq, fields);
    int n = snprintf(line, size, "%-11s", sf_msg_name(msg));
    if (st != SF_OK) {
        snprintf(line + n, size - (size_t)n, " rejected: %s", sf_status_name(st));
        return;
    }
    const sf_msg_desc_t *desc = sf_msg_desc(msg);
    for (uint8_t i = 0; i < desc->n_signals && n > 0 && (size_t)n < size; i++) {
        const dbc_signal_t *sig = &dbc_signals[msg][i];
        const int32_t raw = fields[desc->signals[i].offset / sizeof(int32_t)];
        if (strcmp(sig->name, "mode") == 0) {
            n += snprintf(line + n, size - (size_t)n, " mode=%s", mode_name(raw));
        } else if (sig->unit_exp == 0) {
            n += snprintf(line + n, size - (size_t)n, " %s=%ld%s%s", sig->name, (long)raw, *sig->unit ? " " : "",
                          sig->unit);
        } else {
            n += snprintf(line + n, size - (size_t)n, " %s=%.6g %s", sig->name, raw * pow(10.0, sig->unit_exp),
                          sig->unit);
        }
    }
}

/* ---- commands --------------------------------------------------------------- */

/* One command frame, followed by its CTRL_AUTH when there is a key (auth not NULL); used: its freshness. */
static int send_command(sf_sock_t *sock, op_auth_t *auth, const sf_frame_t *frame, uint32_t *used)
{
    *used = 0u;
    if (auth == NULL) {
        return (sf_sock_send(sock, frame) == SF_SOCK_OK) ? 0 : -1;
    }
    char err[4200];
    if (op_auth_send(auth, sock, frame, used, err, sizeof err) != 0) {
        fprintf(stderr, "sfop: %s\n", err);
        return -1;
    }
    return 0;
}

/* A scenario's CTRL_MODE or CTRL_ADAPT (the gains left out the firmware's defaults), packed with alive. */
static int pack_action(const scenario_action_t *a, uint8_t alive, sf_frame_t *frame)
{
    if (a->verb == SCENARIO_MODE) {
        const sf_ctrl_mode_t defaults = default_mode();
        const sf_ctrl_mode_t m = scenario_mode_command(&a->law, &defaults);
        return (sf_ctrl_mode_pack(&m, alive, frame) == SF_OK) ? 0 : -1;
    }
    const sf_ctrl_adapt_t defaults = default_adapt();
    const sf_ctrl_adapt_t adapt = scenario_adapt_command(&a->adapt, &defaults);
    return (sf_ctrl_adapt_pack(&adapt, alive, frame) == SF_OK) ? 0 : -1;
}

/* The operator's key from --key, or none (a warning: the firmware will refuse what is sent). */
static int open_key(const char *key_path, op_auth_t *auth, op_auth_t **use)
{
    *use = NULL;
    if (key_path == NULL) {
        fprintf(stderr, "sfop: warning: no --key: commands go out unauthenticated and the firmware refuses them\n");
        return 0;
    }
    char err[4200];
    if (op_auth_open(auth, key_path, err, sizeof err) != 0) {
        fprintf(stderr, "sfop: %s\n", err);
        return -1;
    }
    *use = auth;
    return 0;
}

static int open_bus(sf_sock_t *sock, const char *iface)
{
    const sf_sock_status_t st = sf_sock_open(sock, iface);
    if (st != SF_SOCK_OK) {
        fprintf(stderr, "sfop: cannot open %s: %s\n", iface, sf_sock_status_name(st));
        return -1;
    }
    return 0;
}

/* The next alive counter of one command stream ("mode", "adapt") on iface, remembered between calls. */
static uint8_t next_alive(const char *iface, const char *stream)
{
    const char *dir = getenv("SFOP_STATE_DIR");
    char path[512];
    snprintf(path, sizeof path, "%s/sfop-%s%s%s.alive", (dir != NULL && *dir) ? dir : "/tmp", iface,
             strcmp(stream, "mode") == 0 ? "" : "-", strcmp(stream, "mode") == 0 ? "" : stream);
    long last = 15;
    FILE *f = fopen(path, "r");
    if (f != NULL) {
        char text[16] = "";
        if (fgets(text, sizeof text, f) == NULL || parse_long(strtok(text, "\n"), 0, 15, &last) != 0) {
            last = 15;
        }
        fclose(f);
    }
    const uint8_t alive = (uint8_t)((last + 1) % (long)SF_ALIVE_MODULO);
    f = fopen(path, "w");
    if (f != NULL) {
        fprintf(f, "%u\n", (unsigned)alive);
        fclose(f);
    }
    return alive;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/*
 * send's command line as scenario actions ("adapt ..." first, then "mode ..."), so that the tool and a
 * scenario take the same words with the same bounds (hil/scenario.h); 0, or -1 with the reason printed.
 */
static int send_actions(int argc, char **argv, const char **iface, const char **key_path, scenario_t *s)
{
    static const struct {
        const char *option, *key;
        bool adapt;
    } options[] = {
        {"--wc", "wc", false},           {"--mu-c", "mu_c", false},        {"--k3", "K3", false},
        {"--k3-max", "K3_max", true},    {"--hold", "envelope_hold", true}, {"--release", "K3_release", true},
        {"--v-limit", "V_limit", true},  {"--mu-limit", "mu_limit", true}, {"--amp-damping", "amp_damping", true},
    };
    char mode_line[SCENARIO_LINE_MAX + 1] = "", adapt_line[SCENARIO_LINE_MAX + 1] = "at 1 adapt";
    const char *mode = NULL;
    size_t n_mode = 0, n_adapt = strlen(adapt_line);
    int adapt_given = 0;
    for (int i = 0; i < argc && argv[i] != NULL; i++) {
        const char *value = (i + 1 < argc) ? argv[i + 1] : NULL;
        size_t k = 0;
        while (k < sizeof options / sizeof options[0] && strcmp(argv[i], options[k].option) != 0) {
            k++;
        }
        if (strcmp(argv[i], "--can") == 0 && value != NULL) {
            *iface = argv[++i];
        } else if (strcmp(argv[i], "--key") == 0 && value != NULL) {
            *key_path = argv[++i];
        } else if (k < sizeof options / sizeof options[0] && value != NULL) {
            if (value[0] == '\0' || strpbrk(value, " \t#") != NULL) {
                fprintf(stderr, "sfop: %s '%s' is not a number\n", argv[i], value);
                return -1;
            }
            char *line = options[k].adapt ? adapt_line : mode_line;
            size_t *n = options[k].adapt ? &n_adapt : &n_mode;
            *n += (size_t)snprintf(line + *n, sizeof mode_line - *n, " %s=%s", options[k].key, value);
            adapt_given |= options[k].adapt;
            i++;
        } else if (mode == NULL && argv[i][0] != '-') {
            mode = argv[i];
        } else {
            fprintf(stderr, "sfop: '%s': an unknown or incomplete option\n", argv[i]);
            return -1;
        }
    }
    if (*iface == NULL || mode == NULL) {
        fprintf(stderr, "sfop: send needs --can IFACE and off|fixed|tracking|adaptive|adapt\n");
        return -1;
    }
    const bool adapt_only = strcmp(mode, "adapt") == 0;
    if ((adapt_given && !adapt_only && strcmp(mode, "adaptive") != 0) || (adapt_only && n_mode > 0)) {
        fprintf(stderr, "sfop: ADAPTIVE's schedule (--k3-max ... --amp-damping) goes with 'adaptive' or 'adapt', "
                        "the gains (--wc, --mu-c, --k3) with a mode\n");
        return -1;
    }
    char text[2 * SCENARIO_LINE_MAX + 64];
    const int n = snprintf(text, sizeof text, "%s%s%s%s%s\n", (adapt_given || adapt_only) ? adapt_line : "",
                           (adapt_given || adapt_only) ? "\n" : "", adapt_only ? "" : "at 1 mode ",
                           adapt_only ? "" : mode, mode_line);
    char err[512];
    if (n < 0 || (size_t)n >= sizeof text ||
        scenario_parse("sfop send", text, (size_t)n, s, err, sizeof err) != 0) {
        fprintf(stderr, "sfop: %s\n", (n < 0 || (size_t)n >= sizeof text) ? "the command line is too long" : err);
        return -1;
    }
    return 0;
}

/* The firmware's telemetry after a send: what it says about the commands sent (the freshness it took is
 * op_auth's, from the same frames). */
typedef struct {
    int statuses;          /* CTRL_STATUS frames */
    int32_t mode_now;      /* their last mode, -1 before one */
    bool auth_heard;       /* an AUTH_STATUS came */
    int32_t rejected;      /* CTRL_FAULTS' rejected_cmds, -1 before one */
    bool rejected_after;   /* a CTRL_FAULTS came after AUTH_STATUS passed the commands' freshness */
} telemetry_t;

/* One frame of telemetry; `passed`: the firmware's freshness is past the commands' (op_auth's seen). */
static void take_telemetry(const sf_frame_t *frame, bool passed, telemetry_t *t)
{
    sf_seq_t any = sf_seq_any();
    sf_ctrl_status_t status;
    sf_ctrl_faults_t faults;
    if (frame->id == SF_ID_CTRL_STATUS && sf_ctrl_status_unpack(frame, &any, &status) == SF_OK) {
        t->statuses++;
        t->mode_now = status.mode;
    } else if (frame->id == SF_ID_CTRL_FAULTS && sf_ctrl_faults_unpack(frame, &any, &faults) == SF_OK) {
        t->rejected_after = passed;
        t->rejected = faults.rejected_cmds;
    } else if (frame->id == SF_ID_AUTH_STATUS) {
        t->auth_heard = true;
    }
}

static int cmd_send(int argc, char **argv)
{
    const char *iface = NULL, *key_path = NULL;
    static scenario_t s;
    if (send_actions(argc, argv, &iface, &key_path, &s) != 0) {
        return usage("send: see above");
    }
    const scenario_action_t *mode_action = NULL;
    for (size_t i = 0; i < s.n_actions; i++) {
        mode_action = (s.actions[i].verb == SCENARIO_MODE) ? &s.actions[i] : mode_action;
    }
    static op_auth_t key;
    op_auth_t *auth;
    if (open_key(key_path, &key, &auth) != 0) {
        return 1;
    }
    sf_sock_t sock;
    if (open_bus(&sock, iface) != 0) {
        return 1;
    }
    const uint32_t ids[] = {SF_ID_CTRL_STATUS, SF_ID_CTRL_FAULTS, SF_ID_AUTH_STATUS};
    if (sf_sock_set_filter(&sock, ids, 3) != SF_SOCK_OK) {
        fprintf(stderr, "sfop: cannot set the receive filter on %s\n", iface);
        sf_sock_close(&sock);
        return 1;
    }
    /* the firmware's freshness (AUTH_STATUS, every 100 ms: after a restart of either side the command must be
     * past it) and its count of refused commands, before anything is sent */
    telemetry_t before = {.mode_now = -1, .rejected = -1};
    for (const double end = now_s() + 0.5; now_s() < end && !(before.auth_heard && before.rejected >= 0);) {
        sf_frame_t frame;
        if (sf_sock_recv(&sock, &frame, 100, NULL, NULL) == SF_SOCK_OK) {
            if (auth != NULL) {
                op_auth_seen(auth, &frame);
            }
            take_telemetry(&frame, false, &before);
        }
    }
    uint32_t last_used = 0u;
    for (size_t i = 0; i < s.n_actions; i++) {
        const scenario_action_t *a = &s.actions[i];
        sf_frame_t frame;
        if (pack_action(a, next_alive(iface, a->verb == SCENARIO_MODE ? "mode" : "adapt"), &frame) != 0 ||
            send_command(&sock, auth, &frame, &last_used) != 0) {
            fprintf(stderr, "sfop: the %s frame could not be sent on %s\n",
                    a->verb == SCENARIO_MODE ? "CTRL_MODE" : "CTRL_ADAPT", iface);
            sf_sock_close(&sock);
            return 1;
        }
        printf("sent %s %s%s\n", a->verb == SCENARIO_MODE ? "CTRL_MODE" : "CTRL_ADAPT", a->text,
               auth != NULL ? ", signed" : ", unauthenticated");
        /* the next only once AUTH_STATUS has passed this one (1 s at most): a firmware that reads both from
         * its queue in one turn checks one MAC and drops the other as rate-limited */
        for (const double end = now_s() + 1.0; auth != NULL && i + 1 < s.n_actions && auth->seen < last_used &&
                                               now_s() < end;) {
            sf_frame_t seen;
            if (sf_sock_recv(&sock, &seen, 100, NULL, NULL) == SF_SOCK_OK) {
                op_auth_seen(auth, &seen);
            }
        }
    }
    /* telemetry comes every 100 ms: a CTRL_STATUS in the mode asked for, and (with a key) AUTH_STATUS past the
     * commands' freshness with a CTRL_FAULTS after it, say what was taken; two seconds of others that it was not
     * (on a loaded machine the first one or two may predate the commands) */
    telemetry_t after = {.mode_now = -1, .rejected = -1};
    const int32_t asked = (mode_action != NULL) ? mode_action->law.mode : -1;
    bool done = false;
    for (const double end = now_s() + 2.0; now_s() < end && !done;) {
        sf_frame_t frame;
        if (sf_sock_recv(&sock, &frame, 100, NULL, NULL) == SF_SOCK_OK) {
            char line[512];
            decode(&frame, line, sizeof line);
            printf("%s\n", line);
            if (auth != NULL) {
                op_auth_seen(auth, &frame);
            }
            take_telemetry(&frame, auth != NULL && auth->seen >= last_used, &after);
        }
        const bool mode_known = mode_action == NULL || (after.statuses >= 2 || after.mode_now == asked);
        const bool auth_known = auth == NULL || after.rejected_after;
        done = mode_known && auth_known;
    }
    sf_sock_close(&sock);
    const bool authenticated = auth != NULL && auth->seen >= last_used;
    if (auth != NULL) {
        op_auth_close(auth);
    }
    const bool refused = before.rejected >= 0 && after.rejected_after &&
                         ((after.rejected - before.rejected) & 0xFF) != 0;
    if (mode_action != NULL && after.statuses == 0) {
        fprintf(stderr, "sfop: no CTRL_STATUS within 2 s: is the firmware on %s?\n", iface);
        return 1;
    }
    if (mode_action != NULL) {
        printf("the firmware is in %s\n", mode_name(after.mode_now));
    }
    const bool taken = authenticated && !refused && (mode_action == NULL || after.mode_now == asked);
    if (!taken) {
        printf("sfop: the command%s not taken (%s)\n", s.n_actions > 1 ? "s were" : " was",
               auth == NULL        ? "unauthenticated"
               : !authenticated    ? "AUTH_STATUS never passed its freshness: AUTH_STATUS's counts say why"
               : refused           ? "CTRL_FAULTS counts it refused: outside the firmware's bounds"
                                   : "the mode did not change");
    }
    return taken ? 0 : 1;
}

static int cmd_monitor(int argc, char **argv)
{
    const char *iface = NULL;
    double seconds = 0.0;
    long every = 27;
    for (int i = 0; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--can") == 0) {
            iface = argv[i + 1];
        } else if (strcmp(argv[i], "--seconds") == 0) {
            if (parse_double(argv[i + 1], &seconds) != 0) {
                return usage("--seconds takes a number");
            }
        } else if (strcmp(argv[i], "--every") == 0) {
            if (parse_long(argv[i + 1], 1, 1000000, &every) != 0) {
                return usage("--every takes a whole number from 1");
            }
        } else {
            return usage("unknown option");
        }
    }
    if (iface == NULL || (argc % 2) != 0 || every < 1 || seconds < 0.0) {
        return usage("monitor needs --can IFACE; --every N >= 1, --seconds S >= 0");
    }
    sf_sock_t sock;
    if (open_bus(&sock, iface) != 0) {
        return 1;
    }
    long seen[SF_MSG_COUNT] = {0};
    const double end = now_s() + seconds;
    while (!g_stop && (seconds == 0.0 || now_s() < end)) {
        sf_frame_t frame;
        int64_t sec = 0;
        int32_t usec = 0;
        if (sf_sock_recv(&sock, &frame, 100, &sec, &usec) != SF_SOCK_OK) {
            continue;
        }
        const sf_msg_t msg = sf_msg_from_id(frame.id);
        const int periodic = (msg == SF_MSG_WING_SENSE || msg == SF_MSG_CTRL_CMD);
        if (msg != SF_MSG_COUNT && periodic && (seen[msg]++ % every) != 0) {
            continue;
        }
        char line[512];
        decode(&frame, line, sizeof line);
        printf("(%lld.%06ld) %s\n", (long long)sec, (long)usec, line);
        fflush(stdout);
    }
    sf_sock_close(&sock);
    return 0;
}

/* ---- scenario ---------------------------------------------------------------- */

static int cmd_scenario(int argc, char **argv)
{
    const char *iface = NULL, *file = NULL, *log_path = NULL, *key_path = NULL;
    long dt_us = 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--can") == 0 && i + 1 < argc) {
            iface = argv[++i];
        } else if (strcmp(argv[i], "--dt-us") == 0 && i + 1 < argc) {
            if (parse_long(argv[++i], 1, 10000000, &dt_us) != 0) {
                return usage("--dt-us takes the plant's step in microseconds");
            }
        } else if (strcmp(argv[i], "--log") == 0 && i + 1 < argc) {
            log_path = argv[++i];
        } else if (strcmp(argv[i], "--key") == 0 && i + 1 < argc) {
            key_path = argv[++i];
        } else if (file == NULL && argv[i][0] != '-') {
            file = argv[i];
        } else {
            return usage("unknown or incomplete option");
        }
    }
    if (iface == NULL || file == NULL || log_path == NULL) {
        return usage("scenario needs --can IFACE, FILE and --log CAN_LOG");
    }
    static scenario_t s;
    char err[512];
    if (scenario_load(file, &s, err, sizeof err) != 0) {
        fprintf(stderr, "sfop: %s\n", err);
        return 2;
    }
    const size_t n_actions = s.n_actions;
    static op_auth_t key;
    op_auth_t *auth;
    if (open_key(key_path, &key, &auth) != 0) {
        return 1;
    }
    FILE *log = fopen(log_path, "w");
    if (log == NULL) {
        fprintf(stderr, "sfop: %s: %s\n", log_path, strerror(errno));
        return 1;
    }
    sf_sock_t sock;
    if (open_bus(&sock, iface) != 0 || sf_sock_recv_own(&sock, 1) != SF_SOCK_OK) {
        fclose(log);
        return 1;
    }
    printf("ready\n");
    fflush(stdout);
    size_t next = 0;
    int rc = 0;
    uint8_t alive[2] = {0, 0}; /* CTRL_MODE's and CTRL_ADAPT's streams */
    long step = 0, sensed_step = 0, last_raw = -1, pending_raw = -1; /* step: the further of WING_SENSE's and PLANT_HB's */
    unsigned long frames = 0;
    while (!g_stop) {
        sf_frame_t frame;
        int64_t sec = 0;
        int32_t usec = 0;
        const sf_sock_status_t st = sf_sock_recv(&sock, &frame, 100, &sec, &usec);
        if (st == SF_SOCK_TIMEOUT) {
            continue;
        }
        if (st != SF_SOCK_OK) {
            fprintf(stderr, "sfop: receive failed on %s: %s\n", iface, sf_sock_status_name(st));
            rc = 1;
            break;
        }
        frames++;
        if (auth != NULL) {
            op_auth_seen(auth, &frame);
        }
        if (sf_canlog_write(log, sec, usec, iface, &frame) != 0) {
            fprintf(stderr, "sfop: cannot write %s\n", log_path);
            rc = 1;
            break;
        }
        sf_seq_t any = sf_seq_any();
        if (frame.id == SF_ID_WING_SENSE) {
            sf_wing_sense_t sense;
            if (sf_wing_sense_unpack(&frame, &any, &sense) == SF_OK) {
                /* the step counter wraps at 4096: count its advance.  A jump of more than
                 * SFOP_MAX_ADVANCE is taken only when the next frame follows it (a third node's
                 * garbage passes the CRC once in 256 frames and must not move the scenario on) */
                const long advance = (last_raw < 0) ? sense.step
                                                    : (sense.step - last_raw + SFOP_STEP_MODULO) % SFOP_STEP_MODULO;
                const bool follows = pending_raw >= 0 && (sense.step - pending_raw + SFOP_STEP_MODULO) %
                                                                 SFOP_STEP_MODULO == 1;
                if (last_raw < 0 || advance <= SFOP_MAX_ADVANCE || follows) {
                    sensed_step += follows ? (pending_raw - last_raw + SFOP_STEP_MODULO) % SFOP_STEP_MODULO + 1
                                           : advance;
                    last_raw = sense.step;
                    pending_raw = -1;
                    step = (sensed_step > step) ? sensed_step : step;
                } else {
                    pending_raw = sense.step;
                }
            }
        } else if (frame.id == SF_ID_PLANT_HB) {
            sf_plant_hb_t hb;
            if (sf_plant_hb_unpack(&frame, &any, &hb) == SF_OK && hb.state == SF_NODE_STOPPING) {
                break;
            }
            const long hb_step = (dt_us > 0) ? (long)((int64_t)hb.uptime_ms * 1000 / dt_us) : 0;
            step = (hb_step > step) ? hb_step : step;
        }
        for (; next < n_actions && s.actions[next].step <= step; next++) {
            const scenario_action_t *a = &s.actions[next];
            if (a->verb == SCENARIO_MODE || a->verb == SCENARIO_ADAPT) {
                uint8_t *stream = &alive[a->verb == SCENARIO_ADAPT];
                sf_frame_t command;
                uint32_t used;
                if (pack_action(a, (*stream)++, &command) != 0 || send_command(&sock, auth, &command, &used) != 0) {
                    fprintf(stderr, "sfop: step %ld: '%s' could not be sent\n", step, a->text);
                }
            }
            printf("event %ld %s\n", step, a->text);
            fflush(stdout);
        }
    }
    fflush(log);
    fclose(log);
    sf_sock_close(&sock);
    if (auth != NULL) {
        op_auth_close(auth);
    }
    fprintf(stderr, "sfop: %lu frames logged to %s up to step %ld, %zu of %zu actions done\n", frames, log_path,
            step, next, n_actions);
    return rc;
}

static int cmd_keygen(int argc, char **argv)
{
    if (argc != 1 || argv[0][0] == '-') {
        return usage("keygen takes the new key file's path");
    }
    char err[4200];
    if (sf_keystore_new_key(argv[0], err, sizeof err) != 0) {
        fprintf(stderr, "sfop: %s\n", err);
        return 1;
    }
    printf("sfop: a new key in %s (mode 0600): give it to the firmware (satctl --key, firmware/tools/provision)\n",
           argv[0]);
    return 0;
}

int main(int argc, char **argv)
{
    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = on_signal;
    (void)sigaction(SIGINT, &action, NULL);
    (void)sigaction(SIGTERM, &action, NULL);
    if (answered(argc, argv)) {
        return 0;
    }
    if (argc < 2) {
        return usage("a command is needed");
    }
    if (strcmp(argv[1], "send") == 0) {
        return cmd_send(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "monitor") == 0) {
        return cmd_monitor(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "scenario") == 0) {
        return cmd_scenario(argc - 2, argv + 2);
    }
    if (strcmp(argv[1], "keygen") == 0) {
        return cmd_keygen(argc - 2, argv + 2);
    }
    return usage("unknown command");
}
