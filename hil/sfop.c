/*
 * sfop - the operator's node on the satflutter bus.
 *
 *   sfop send --can IFACE [--key FILE] off|fixed|tracking|adaptive [--wc RAD_S] [--mu-c PER_S] [--k3 PER_RAD]
 *       One CTRL_MODE with its CRC and a fresh alive counter (kept in
 *       $SFOP_STATE_DIR or /tmp, one file per interface: the firmware takes
 *       any advance and refuses a repeat) and its CTRL_AUTH, signed with
 *       the key (hil/op_auth.h: the freshness counter in FILE.fresh, moved
 *       past the firmware's AUTH_STATUS first), then telemetry until
 *       CTRL_STATUS shows the mode asked for (at most 2 s) to say whether
 *       the firmware took it.  Without --key the
 *       command goes out unauthenticated, as any node could send it, and
 *       the firmware refuses it.  Gains left out are the reference wing's
 *       (plant/configs/hale.ini [controller]).
 *   sfop monitor --can IFACE [--seconds S] [--every N]
 *       Every frame decoded with the DBC's signal names and SI units;
 *       WING_SENSE and CTRL_CMD only every Nth (27: ~10 a second at the
 *       wing's 3.7 ms step).  A frame that fails its checks is shown with
 *       the reason.
 *   sfop scenario --can IFACE FILE --log CAN_LOG [--dt-us DT] [--key FILE]
 *       The harness's operator and logger: every frame on the bus, ours
 *       included, to CAN_LOG in candump -l format with the kernel's receive
 *       time; the scenario's "at STEP mode ..." lines sent when the plant
 *       reaches STEP (signed with --key); its other "at STEP ..." lines printed to stdout as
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

#include "op_auth.h"
#include "sf_canlog.h"
#include "sf_keystore.h"
#include "sf_proto.h"
#include "sf_socketcan.h"
#include "sf_version.h"

#define SFOP_MAX_ACTIONS 64
#define SFOP_LINE_MAX 256
#define SFOP_STEP_MODULO 4096L
#define SFOP_MAX_ADVANCE 64L /* steps between two sensor frames the loop can lose (netem's 20 %: a few) */

/* The reference wing's gains (plant/configs/hale.ini, firmware/port/fw_config.c). */
#define SFOP_DEFAULT_WC 15.394 /* rad/s: pi x 4.9 Hz */
#define SFOP_DEFAULT_MU_C 1.0
#define SFOP_DEFAULT_K3 0.5

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static const char usage_text[] =
    "usage: sfop send --can IFACE [--key FILE] off|fixed|tracking|adaptive [--wc RAD_S] [--mu-c PER_S]\n"
    "                 [--k3 PER_RAD]\n"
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

/* ---- CTRL_MODE -------------------------------------------------------------- */

static int parse_mode(const char *name)
{
    return (strcmp(name, "off") == 0)        ? SF_MODE_OFF
           : (strcmp(name, "fixed") == 0)    ? SF_MODE_FIXED
           : (strcmp(name, "tracking") == 0) ? SF_MODE_TRACKING
           : (strcmp(name, "adaptive") == 0) ? SF_MODE_ADAPTIVE
                                             : -1;
}

/* The CTRL_MODE fields from SI gains; -1 when one does not fit the message. */
static int make_mode(int mode, double wc, double mu_c, double k3, sf_ctrl_mode_t *m)
{
    if (!(wc >= 0.0 && wc <= 131.07) || !(mu_c >= 0.0 && mu_c <= 65.535) || !(fabs(k3) <= 327.67)) {
        return -1;
    }
    *m = (sf_ctrl_mode_t){.mode = mode, .wc_fixed_mrad_s = (int32_t)lrint(wc * 1e3),
                          .mu_c_milli_s = (int32_t)lrint(mu_c * 1e3), .k3_centi_rad = (int32_t)lrint(k3 * 1e2)};
    return 0;
}

/* One CTRL_MODE, followed by its CTRL_AUTH when there is a key (auth not NULL). */
static int send_mode(sf_sock_t *sock, op_auth_t *auth, const sf_ctrl_mode_t *m, uint8_t alive)
{
    sf_frame_t frame;
    if (sf_ctrl_mode_pack(m, alive, &frame) != SF_OK) {
        return -1;
    }
    if (auth == NULL) {
        return (sf_sock_send(sock, &frame) == SF_SOCK_OK) ? 0 : -1;
    }
    char err[4200];
    uint32_t used;
    if (op_auth_send(auth, sock, &frame, &used, err, sizeof err) != 0) {
        fprintf(stderr, "sfop: %s\n", err);
        return -1;
    }
    return 0;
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

/* The next alive counter for CTRL_MODE on iface, remembered between calls. */
static uint8_t next_alive(const char *iface)
{
    const char *dir = getenv("SFOP_STATE_DIR");
    char path[512];
    snprintf(path, sizeof path, "%s/sfop-%s.alive", (dir != NULL && *dir) ? dir : "/tmp", iface);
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

static int cmd_send(int argc, char **argv)
{
    const char *iface = NULL, *key_path = NULL;
    int mode = -1;
    double wc = SFOP_DEFAULT_WC, mu_c = SFOP_DEFAULT_MU_C, k3 = SFOP_DEFAULT_K3;
    for (int i = 0; i < argc && argv[i] != NULL; i++) {
        const char *value = (i + 1 < argc) ? argv[i + 1] : NULL;
        double *target = (strcmp(argv[i], "--wc") == 0) ? &wc
                         : (strcmp(argv[i], "--mu-c") == 0) ? &mu_c
                         : (strcmp(argv[i], "--k3") == 0) ? &k3 : NULL;
        if (strcmp(argv[i], "--can") == 0 && value != NULL) {
            iface = argv[++i];
        } else if (strcmp(argv[i], "--key") == 0 && value != NULL) {
            key_path = argv[++i];
        } else if (target != NULL && value != NULL) {
            if (parse_double(value, target) != 0) {
                return usage("a gain is not a number");
            }
            i++;
        } else if (mode < 0 && parse_mode(argv[i]) >= 0) {
            mode = parse_mode(argv[i]);
        } else {
            return usage("unknown or incomplete option");
        }
    }
    sf_ctrl_mode_t m;
    if (iface == NULL || mode < 0) {
        return usage("send needs --can IFACE and a mode");
    }
    if (make_mode(mode, wc, mu_c, k3, &m) != 0) {
        return usage("gains: 0 <= wc <= 131.07 rad/s, 0 <= mu_c <= 65.535 1/s, |K3| <= 327.67 1/rad");
    }
    op_auth_t key, *auth;
    if (open_key(key_path, &key, &auth) != 0) {
        return 1;
    }
    sf_sock_t sock;
    if (open_bus(&sock, iface) != 0) {
        return 1;
    }
    const uint32_t ids[] = {SF_ID_CTRL_STATUS, SF_ID_CTRL_FAULTS, SF_ID_AUTH_STATUS};
    int rc = 1;
    if (sf_sock_set_filter(&sock, ids, 3) != SF_SOCK_OK) {
        fprintf(stderr, "sfop: cannot set the receive filter on %s\n", iface);
        sf_sock_close(&sock);
        return 1;
    }
    /* the firmware's freshness first (AUTH_STATUS, every 100 ms): after a restart of either side the
     * command must be past it */
    bool heard = false;
    for (const double end = now_s() + 0.5; auth != NULL && now_s() < end && !heard;) {
        sf_frame_t frame;
        if (sf_sock_recv(&sock, &frame, 100, NULL, NULL) == SF_SOCK_OK) {
            op_auth_seen(auth, &frame);
            heard = frame.id == SF_ID_AUTH_STATUS;
        }
    }
    if (send_mode(&sock, auth, &m, next_alive(iface)) != 0) {
        fprintf(stderr, "sfop: the CTRL_MODE frame could not be sent on %s\n", iface);
    } else {
        printf("sent CTRL_MODE mode=%s wc_fixed=%.3f rad/s mu_c=%.3f 1/s K3=%.2f 1/rad%s\n", mode_name(mode),
               m.wc_fixed_mrad_s * 1e-3, m.mu_c_milli_s * 1e-3, m.k3_centi_rad * 1e-2,
               auth != NULL ? ", signed" : ", unauthenticated");
        /* telemetry comes every 100 ms: the first CTRL_STATUS in the mode asked for says it was taken; two
         * seconds of others say it was not (on a loaded machine the first one or two may predate it) */
        int statuses = 0;
        int32_t mode_now = -1;
        for (const double end = now_s() + 2.0; now_s() < end && (statuses < 2 || mode_now != mode);) {
            sf_frame_t frame;
            if (sf_sock_recv(&sock, &frame, 100, NULL, NULL) == SF_SOCK_OK) {
                char line[512];
                decode(&frame, line, sizeof line);
                printf("%s\n", line);
                sf_seq_t any = sf_seq_any();
                sf_ctrl_status_t status;
                if (frame.id == SF_ID_CTRL_STATUS && sf_ctrl_status_unpack(&frame, &any, &status) == SF_OK) {
                    statuses++;
                    mode_now = status.mode;
                }
            }
        }
        if (statuses == 0) {
            fprintf(stderr, "sfop: no CTRL_STATUS within 2 s: is the firmware on %s?\n", iface);
        } else {
            printf("the firmware is in %s%s\n", mode_name(mode_now),
                   mode_now == mode ? "" : ": the command was not taken (AUTH_STATUS and CTRL_FAULTS say why)");
            rc = (mode_now == mode) ? 0 : 1;
        }
    }
    sf_sock_close(&sock);
    if (auth != NULL) {
        op_auth_close(auth);
    }
    return rc;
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

typedef struct {
    long step;
    int is_mode;              /* 1: a CTRL_MODE this program sends; 0: an event for the harness */
    sf_ctrl_mode_t mode;
    char text[SFOP_LINE_MAX]; /* the action as written, for events */
} action_t;

/* "mode tracking mu_c=1 K3=0.5 wc=15.4" after "at STEP"; 0 or -1. */
static int parse_mode_action(char *words, sf_ctrl_mode_t *m)
{
    char *save = NULL;
    const char *name = strtok_r(words, " \t", &save);
    const int mode = (name != NULL) ? parse_mode(name) : -1;
    double wc = SFOP_DEFAULT_WC, mu_c = SFOP_DEFAULT_MU_C, k3 = SFOP_DEFAULT_K3;
    for (char *kv = strtok_r(NULL, " \t", &save); kv != NULL; kv = strtok_r(NULL, " \t", &save)) {
        char *eq = strchr(kv, '=');
        char *end = NULL;
        if (eq == NULL) {
            return -1;
        }
        *eq = '\0';
        const double value = strtod(eq + 1, &end);
        if (end == eq + 1 || *end != '\0') {
            return -1;
        }
        if (strcmp(kv, "wc") == 0) {
            wc = value;
        } else if (strcmp(kv, "mu_c") == 0) {
            mu_c = value;
        } else if (strcmp(kv, "K3") == 0) {
            k3 = value;
        } else {
            return -1;
        }
    }
    return (mode >= 0) ? make_mode(mode, wc, mu_c, k3, m) : -1;
}

/* The "at STEP ..." lines of FILE, in step order as written; count or -1 (the line is named). */
static int load_actions(const char *path, action_t *actions, int max)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "sfop: %s: %s\n", path, strerror(errno));
        return -1;
    }
    char line[SFOP_LINE_MAX];
    int n = 0, lineno = 0, bad = 0;
    long last_step = 0;
    while (!bad && fgets(line, sizeof line, f) != NULL) {
        lineno++;
        char *hash = strchr(line, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        line[strcspn(line, "\r\n")] = '\0';
        char *what = line;
        while (*what == ' ' || *what == '\t') {
            what++;
        }
        if (strncmp(what, "at ", 3) != 0 && strncmp(what, "at\t", 3) != 0) {
            continue; /* the plant's and the harness's lines */
        }
        char *end = NULL;
        const long step = strtol(what + 3, &end, 10);
        what = end;
        while (*what == ' ' || *what == '\t') {
            what++;
        }
        action_t *a = &actions[(n < max) ? n : max - 1]; /* a line past the last is reported, not kept */
        snprintf(a->text, sizeof a->text, "%s", what);
        a->step = step;
        a->is_mode = (strncmp(what, "mode ", 5) == 0);
        if (n == max || step < last_step || step < 1 || *what == '\0' ||
            (a->is_mode && parse_mode_action(what + 5, &a->mode) != 0)) {
            fprintf(stderr, "sfop: %s:%d: want 'at STEP ACTION' with steps in order (at most %d), and 'mode "
                            "off|fixed|tracking [wc=RAD_S] [mu_c=PER_S] [K3=PER_RAD]'\n",
                    path, lineno, max);
            bad = 1;
        }
        last_step = step;
        n++;
    }
    fclose(f);
    return bad ? -1 : n;
}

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
    static action_t actions[SFOP_MAX_ACTIONS];
    const int n_actions = load_actions(file, actions, SFOP_MAX_ACTIONS);
    if (n_actions < 0) {
        return 2;
    }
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
    int next = 0, rc = 0;
    uint8_t alive = 0;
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
        for (; next < n_actions && actions[next].step <= step; next++) {
            if (actions[next].is_mode) {
                if (send_mode(&sock, auth, &actions[next].mode, alive++) != 0) {
                    fprintf(stderr, "sfop: step %ld: the CTRL_MODE could not be sent\n", step);
                }
            }
            printf("event %ld %s\n", step, actions[next].text);
            fflush(stdout);
        }
    }
    fflush(log);
    fclose(log);
    sf_sock_close(&sock);
    if (auth != NULL) {
        op_auth_close(auth);
    }
    fprintf(stderr, "sfop: %lu frames logged to %s up to step %ld, %d of %d actions done\n", frames, log_path, step,
            next, n_actions);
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
