/*
 * The Linux port: the firmware as a process on a SocketCAN interface.
 *
 *   build/satctl --can IFACE --key FILE [--nv FILE] [--dt-us N] [--k3-sign any|positive|negative]
 *                [--stale-periods N]
 *
 * --key FILE is the operator's key (common/sf_keystore.h: 32 hex digits,
 * mode 0600); without it the firmware runs unprovisioned and refuses every
 * command, which it says at start.  --nv FILE is this board's non-volatile
 * memory: the freshness reservation (fw_auth.h), FILE.nv beside the key by
 * default.
 * --stale-periods widens the input timeout (2..255 nominal periods, 20 by
 * default as on the board): a lockstep bench whose plant computes slower
 * than real time would otherwise look stale to the firmware's wall clock.
 * SIGINT and SIGTERM stop it cleanly: the loop ends within a millisecond,
 * the counters go to stderr, the socket is closed, exit status 0.  Exit 2
 * on a usage error, 1 when the interface cannot be opened.
 */
#define _POSIX_C_SOURCE 200809L

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fw_config.h"
#include "fw_main.h"
#include "fw_port.h"
#include "sf_keystore.h"
#include "sf_socketcan.h"
#include "sf_version.h"

static sf_sock_t g_sock;
static fw_app_cfg_t g_cfg;
static volatile sig_atomic_t g_stop;
static uint8_t g_key[16];
static bool g_keyed;
static char g_nv_path[4096];
static uint32_t g_nv_value;

static void on_signal(int signo)
{
    (void)signo;
    g_stop = 1;
}

const fw_app_cfg_t *fw_port_config(void)
{
    return &g_cfg;
}

fw_port_status_t fw_port_can_send(const sf_frame_t *frame)
{
    return (sf_sock_send(&g_sock, frame) == SF_SOCK_OK) ? FW_PORT_OK : FW_PORT_ERR;
}

fw_port_status_t fw_port_can_recv(sf_frame_t *frame, uint32_t timeout_us)
{
    const int timeout_ms = (int)((timeout_us + 999u) / 1000u);
    const sf_sock_status_t status = sf_sock_recv(&g_sock, frame, timeout_ms, NULL, NULL);
    if (status == SF_SOCK_OK) {
        return FW_PORT_OK;
    }
    return (status == SF_SOCK_TIMEOUT) ? FW_PORT_TIMEOUT : FW_PORT_ERR;
}

uint32_t fw_port_now_us(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    const uint64_t us = (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
    return (uint32_t)us; /* modulo 2^32, as the contract says */
}

uint32_t fw_port_cycles(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    const uint64_t ns = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
    return (uint32_t)ns;
}

void fw_port_step_begin(void)
{
    /* a process is preempted whatever it asks: nothing to mask */
}

void fw_port_step_end(void)
{
}

uint32_t fw_port_link_losses(void)
{
    return 0u; /* the kernel's socket counts its own drops (ip -s link) */
}

bool fw_port_key(uint8_t key[16])
{
    memcpy(key, g_key, sizeof g_key);
    memset(g_key, 0, sizeof g_key); /* handed over once: the firmware keeps only its expanded schedule */
    return g_keyed;
}

uint32_t fw_port_fresh_load(void)
{
    return g_nv_value;
}

bool fw_port_fresh_store(uint32_t value)
{
    char err[4200];
    if (g_nv_path[0] == '\0' || sf_keystore_write_counter(g_nv_path, value, err, sizeof err) != 0) {
        static bool told;
        if (!told) {
            fprintf(stderr, "satctl: %s\n", g_nv_path[0] == '\0' ? "no --nv file to reserve freshness in" : err);
            told = true;
        }
        return false;
    }
    return true;
}

bool fw_port_stop_requested(void)
{
    return g_stop != 0;
}

void fw_port_loop_alive(void)
{
    /* no watchdog: the process is supervised by whoever started it */
}

static const char usage_text[] =
    "usage: satctl --can IFACE --key FILE [--nv FILE] [--dt-us N] [--k3-sign any|positive|negative]\n"
    "              [--stale-periods N]\n"
    "       satctl --help | --version\n";

static int usage(const char *why)
{
    fprintf(stderr, "satctl: %s\n%s", why, usage_text);
    return 2;
}

/* An integer from lo to hi, or -1. */
static long parse_int(const char *text, long lo, long hi)
{
    char *end = NULL;
    const long value = strtol(text, &end, 10);
    return (end == text || *end != '\0' || value < lo || value > hi) ? -1 : value;
}

int main(int argc, char **argv)
{
    const char *iface = NULL, *key_path = NULL, *nv_path = NULL;
    uint16_t dt_us = FW_CONFIG_DT_US;
    long stale_periods = 0;
    fw_config_k3_sign_t k3_sign = FW_CONFIG_K3_REFERENCE;
    for (int i = 1; i < argc; i++) {
        const char *value = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs("satctl: the saturation controller on SocketCAN\n", stdout);
            fputs(usage_text, stdout);
            return 0;
        } else if (strcmp(argv[i], "--version") == 0) {
            printf("satctl %s\n", SF_VERSION);
            return 0;
        } else if (strcmp(argv[i], "--can") == 0 && value != NULL) {
            iface = value;
        } else if (strcmp(argv[i], "--key") == 0 && value != NULL) {
            key_path = value;
        } else if (strcmp(argv[i], "--nv") == 0 && value != NULL) {
            nv_path = value;
        } else if (strcmp(argv[i], "--dt-us") == 0 && value != NULL) {
            const long dt = parse_int(value, 100, 65535);
            if (dt < 0) {
                return usage("--dt-us takes an integer from 100 to 65535 (us)");
            }
            dt_us = (uint16_t)dt;
        } else if (strcmp(argv[i], "--stale-periods") == 0 && value != NULL) {
            stale_periods = parse_int(value, 2, 255);
            if (stale_periods < 0) {
                return usage("--stale-periods takes an integer from 2 to 255");
            }
        } else if (strcmp(argv[i], "--k3-sign") == 0 && value != NULL) {
            if (strcmp(value, "any") == 0) {
                k3_sign = FW_CONFIG_K3_ANY;
            } else if (strcmp(value, "positive") == 0) {
                k3_sign = FW_CONFIG_K3_POSITIVE;
            } else if (strcmp(value, "negative") == 0) {
                k3_sign = FW_CONFIG_K3_NEGATIVE;
            } else {
                return usage("--k3-sign takes any, positive or negative");
            }
        } else {
            return usage("unknown or incomplete option");
        }
        i++;
    }
    if (iface == NULL) {
        return usage("--can IFACE is required");
    }
    if (k3_sign == FW_CONFIG_K3_ANY) {
        fprintf(stderr, "satctl: warning: --k3-sign any accepts a K3 of either sign; with the wrong one (not the sign "
                        "of alpha_2 K1 K2) the coupling pumps the flutter instead of absorbing it\n");
    }
    if (key_path == NULL && nv_path != NULL) {
        return usage("--nv is the memory of a provisioned board: it needs --key");
    }
    if (key_path != NULL) {
        char err[4200];
        if (sf_keystore_read_key(key_path, g_key, err, sizeof err) != 0) {
            fprintf(stderr, "satctl: %s\n", err);
            return 1;
        }
        g_keyed = true;
        const int n = (nv_path != NULL) ? snprintf(g_nv_path, sizeof g_nv_path, "%s", nv_path)
                                        : snprintf(g_nv_path, sizeof g_nv_path, "%s.nv", key_path);
        if (n < 0 || (size_t)n >= sizeof g_nv_path) {
            return usage("the --nv path is too long");
        }
        if (sf_keystore_read_counter(g_nv_path, &g_nv_value, err, sizeof err) != 0) {
            fprintf(stderr, "satctl: %s\n", err);
            return 1;
        }
    } else {
        fprintf(stderr, "satctl: warning: no --key: the firmware is unprovisioned and refuses every command\n");
    }
    fw_config_reference(dt_us, k3_sign, &g_cfg);
    if (stale_periods > 0) {
        g_cfg.stale_periods = (uint8_t)stale_periods;
    }

    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = on_signal;
    (void)sigaction(SIGINT, &action, NULL);
    (void)sigaction(SIGTERM, &action, NULL);

    const sf_sock_status_t opened = sf_sock_open(&g_sock, iface);
    if (opened != SF_SOCK_OK) {
        fprintf(stderr, "satctl: cannot open %s: %s\n", iface, sf_sock_status_name(opened));
        return 1;
    }
    const uint32_t ids[] = {SF_ID_WING_SENSE, SF_ID_CTRL_MODE, SF_ID_CTRL_ADAPT, SF_ID_CTRL_AUTH};
    if (sf_sock_set_filter(&g_sock, ids, sizeof ids / sizeof ids[0]) != SF_SOCK_OK) {
        fprintf(stderr, "satctl: cannot set the receive filter on %s\n", iface);
        sf_sock_close(&g_sock);
        return 1;
    }
    fprintf(stderr, "satctl: running on %s, dt %u us\n", iface, (unsigned)dt_us);
    static fw_app_t app;
    fw_app_tx_t tx;
    fw_main_counts_t counts;
    const int rc = fw_main_run(&app, &tx, &counts);
    const fw_app_counts_t *c = &app.counts;
    fprintf(stderr,
            "satctl: stopped; frames in %u, out %u, send errors %u; crc %u, seq %u, format %u, rejected cmds %u, "
            "stale %u, failsafe %u, clamped steps %u; auth: bad mac %u, stale %u, limited %u, freshness %u; "
            "kernel drops %llu\n",
            counts.frames_in, counts.frames_out, counts.send_errors, c->crc_errors, c->seq_errors, c->format_errors,
            c->rejected_cmds, c->stale_events, c->failsafe_entries, app.ctl.clamp_steps, app.auth.counts.bad_mac,
            app.auth.counts.stale, app.auth.counts.limited, app.auth.freshness,
            (unsigned long long)g_sock.rx_overflows);
    sf_sock_close(&g_sock);
    if (rc != 0) {
        fprintf(stderr, "satctl: the configuration was rejected\n");
        return 1;
    }
    return 0;
}
