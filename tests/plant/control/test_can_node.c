/*
 * The plant's CAN node on a real vcan0 (run through hil/uml-run) against a
 * scripted firmware in a child process: the command of each step taken,
 * late, duplicate and corrupted commands counted and ignored, a missing one
 * held or zeroed, the wait bounded, and the real-time clock paced: a stall
 * caught up on an absolute schedule, late frames and overruns counted.
 */
#include "sf_test.h"

#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "can_node.h"
#include "sf_socketcan.h"

#define IFACE "vcan0"

typedef enum { ANSWER, LATE_FIRST, CORRUPT_FIRST, TWICE, SILENT, ANSWER_THEN_MODE, HB_1000US, HB_4000US } script_t;

static void send_cmd(sf_sock_t *bus, int32_t step, double v, uint8_t alive, bool corrupt)
{
    const sf_ctrl_cmd_t cmd = {.mode = SF_MODE_TRACKING, .step = step, .v_uv = (int32_t)lround(v * 1e6)};
    sf_frame_t f;
    assert_int_equal(sf_ctrl_cmd_pack(&cmd, alive, &f), SF_OK);
    if (corrupt) {
        f.data[3] ^= 0x10u;
    }
    assert_int_equal(sf_sock_send(bus, &f), SF_SOCK_OK);
}

/* The child: answers the first n WING_SENSE frames as script[] says, with V = values[]. */
static void fake_firmware(const script_t *script, const double *values, int n)
{
    sf_sock_t bus;
    if (sf_sock_open(&bus, IFACE) != SF_SOCK_OK) {
        _exit(3);
    }
    const uint32_t ids[] = {SF_ID_WING_SENSE};
    if (sf_sock_set_filter(&bus, ids, 1) != SF_SOCK_OK) {
        _exit(3);
    }
    uint8_t alive = 0;
    for (int k = 0; k < n;) {
        sf_frame_t f;
        if (sf_sock_recv(&bus, &f, 5000, NULL, NULL) != SF_SOCK_OK) { /* longer than a hold's 2 s */
            _exit(4);
        }
        sf_seq_t seq;
        sf_wing_sense_t sense;
        if (sf_seq_init(&seq, 15) != SF_OK || sf_wing_sense_unpack(&f, &seq, &sense) != SF_OK) {
            continue;
        }
        switch (script[k]) {
        case ANSWER: send_cmd(&bus, sense.step, values[k], alive++, false); break;
        case LATE_FIRST:
            send_cmd(&bus, (sense.step + 4095) % 4096, 9.0, alive++, false);
            send_cmd(&bus, sense.step, values[k], alive++, false);
            break;
        case CORRUPT_FIRST:
            send_cmd(&bus, sense.step, 9.0, alive, true);
            send_cmd(&bus, sense.step, values[k], alive++, false);
            break;
        case TWICE:
            send_cmd(&bus, sense.step, values[k], alive, false);
            send_cmd(&bus, sense.step, values[k], alive++, false);
            break;
        case SILENT: break;
        case HB_1000US:
        case HB_4000US: { /* the firmware's heartbeat with its sample period, then the step's command */
            const sf_fw_hb_t hb = {.state = SF_NODE_RUNNING, .uptime_ms = 100,
                                   .period_us = (script[k] == HB_1000US) ? 1000 : 4000};
            sf_frame_t h;
            if (sf_pack(SF_MSG_FW_HB, &hb, (uint8_t)k, &h) != SF_OK || sf_sock_send(&bus, &h) != SF_SOCK_OK) {
                _exit(5);
            }
            send_cmd(&bus, sense.step, values[k], alive++, false);
            break;
        }
        case ANSWER_THEN_MODE: { /* the operator's CTRL_MODE and its CTRL_AUTH after the step's command, as sfop */
            send_cmd(&bus, sense.step, values[k], alive++, false);
            const sf_ctrl_mode_t mode = {.mode = SF_MODE_TRACKING, .wc_fixed_mrad_s = 0, .mu_c_milli_s = 1000,
                                         .k3_centi_rad = 50};
            const sf_ctrl_auth_t auth = {.subject = 0, .fresh_low = 1, .mac_hi = 0x1234, .mac_lo = 0x5678};
            sf_frame_t m, a;
            if (sf_pack(SF_MSG_CTRL_MODE, &mode, 0, &m) != SF_OK || sf_sock_send(&bus, &m) != SF_SOCK_OK ||
                sf_pack(SF_MSG_CTRL_AUTH, &auth, 0, &a) != SF_OK || sf_sock_send(&bus, &a) != SF_SOCK_OK) {
                _exit(5);
            }
            break;
        }
        }
        k++;
    }
    sf_sock_close(&bus);
    _exit(0);
}

static pid_t start_firmware(const script_t *script, const double *values, int n)
{
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        fake_firmware(script, values, n);
    }
    usleep(100000); /* its socket is open before the first frame */
    return pid;
}

static void open_node(can_node_t *node, can_node_clock_t clock, can_node_miss_t on_miss, double dt_s)
{
    const can_node_cfg_t cfg = {.iface = IFACE, .clock = clock, .on_miss = on_miss, .dt_s = dt_s,
                                .timeout_ms = 50, .deadline_us = 4000, .steps = 100};
    char err[256];
    assert_int_equal(can_node_open(node, &cfg, err, sizeof err), 0);
}

static double seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void test_each_step_takes_its_own_command_and_counts_the_rest(void **state)
{
    (void)state;
    const script_t script[] = {ANSWER, LATE_FIRST, CORRUPT_FIRST, TWICE, SILENT, ANSWER};
    const double values[] = {0.5, 0.6, 0.7, 0.8, 0.0, -0.3};
    const double expect[] = {0.5, 0.6, 0.7, 0.8, 0.8, -0.3}; /* step 5's is missing: the last V holds */
    const pid_t pid = start_firmware(script, values, 6);
    can_node_t node;
    open_node(&node, CAN_NODE_LOCKSTEP, CAN_NODE_MISS_HOLD, 0.004);
    double silent_wait = 0.0;
    for (int k = 0; k < 6; k++) {
        const double t0 = seconds();
        const double v = can_node_exchange(&node, k + 1, 0.004 * (k + 1), 0.01, 0.1);
        if (script[k] == SILENT) {
            silent_wait = seconds() - t0;
        }
        assert_double_near(v, expect[k], 1e-9);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    const can_node_stats_t *s = &node.stats;
    print_message("can_node: answered %lu, missing %lu, late %lu, duplicates %lu, bad %lu; silent step waited %.0f ms\n",
                  s->answered, s->missing, s->late, s->duplicates, s->bad, 1e3 * silent_wait);
    assert_int_equal(s->sensed, 6);
    assert_int_equal(s->answered, 5);
    assert_int_equal(s->missing, 1);
    assert_int_equal(s->late, 1);
    assert_int_equal(s->bad, 1);
    assert_int_equal(s->duplicates, 1);
    assert_true(silent_wait >= 0.045 && silent_wait < 0.5); /* the 50 ms timeout, then on */
    assert_true(can_node_rtt_percentile(&node, 50.0) > 0.0);
    can_node_close(&node);
}

/* Lockstep holds: step 2 waits for the operator's CTRL_MODE and gets it; step 4 has none and goes on after the
 * hold's wait (2 s: an operator on a loaded machine is slower than the firmware's command timeout). */
static void test_a_hold_waits_for_the_operator(void **state)
{
    (void)state;
    const script_t script[] = {ANSWER, ANSWER_THEN_MODE, ANSWER, ANSWER, ANSWER};
    const double values[] = {0.1, 0.2, 0.3, 0.4, 0.5};
    const pid_t pid = start_firmware(script, values, 5);
    const long holds[] = {2, 4};
    const can_node_cfg_t cfg = {.iface = IFACE, .clock = CAN_NODE_LOCKSTEP, .on_miss = CAN_NODE_MISS_HOLD,
                                .dt_s = 0.004, .timeout_ms = 50, .deadline_us = 4000, .steps = 100,
                                .hold_steps = holds, .n_hold = 2};
    can_node_t node;
    char err[256];
    assert_int_equal(can_node_open(&node, &cfg, err, sizeof err), 0);
    double waited[5];
    for (int k = 0; k < 5; k++) {
        const double t0 = seconds();
        assert_double_near(can_node_exchange(&node, k + 1, 0.004 * (k + 1), 0.01, 0.1), values[k], 1e-9);
        waited[k] = seconds() - t0;
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    print_message("can_node: hold with the operator %.1f ms, without %.1f ms\n", 1e3 * waited[1], 1e3 * waited[3]);
    assert_int_equal(node.stats.held, 1);
    assert_int_equal(node.stats.hold_timeouts, 1);
    assert_int_equal(node.stats.answered, 5);
    assert_int_equal(node.stats.bad + node.stats.late + node.stats.duplicates, 0);
    assert_true(waited[1] < 0.045);                       /* the mode came: no timeout */
    assert_true(waited[3] >= 1.95 && waited[3] < 2.5); /* none: the hold's 2 s (not the 50 ms timeout), then on */
    can_node_close(&node);
}

static void test_a_missing_command_zeroes_v_when_asked(void **state)
{
    (void)state;
    const script_t script[] = {ANSWER, SILENT};
    const double values[] = {0.5, 0.0};
    const pid_t pid = start_firmware(script, values, 2);
    can_node_t node;
    open_node(&node, CAN_NODE_LOCKSTEP, CAN_NODE_MISS_ZERO, 0.004);
    assert_double_near(can_node_exchange(&node, 1, 0.004, 0.0, 0.0), 0.5, 1e-9);
    assert_double_near(can_node_exchange(&node, 2, 0.008, 0.0, 0.0), 0.0, 0.0);
    assert_int_equal(waitpid(pid, NULL, 0), pid);
    can_node_close(&node);
}

/* 20 steps of 5 ms with one long pause after step `pause_at`; the node's stats and the wall time. */
static double realtime_run(can_node_t *node, int pause_at, useconds_t pause_us)
{
    enum { STEPS = 20 };
    script_t script[STEPS];
    double values[STEPS];
    for (int k = 0; k < STEPS; k++) {
        script[k] = ANSWER;
        values[k] = 0.01 * k;
    }
    const pid_t pid = start_firmware(script, values, STEPS);
    const double dt = 0.005;
    open_node(node, CAN_NODE_REALTIME, CAN_NODE_MISS_HOLD, dt);
    const double t0 = seconds();
    for (int k = 0; k < STEPS; k++) {
        (void)can_node_exchange(node, k + 1, dt * (k + 1), 0.0, 0.0);
        if (k == pause_at) {
            usleep(pause_us); /* one step of plant work far longer than its period */
        }
    }
    const double wall = seconds() - t0;
    assert_int_equal(waitpid(pid, NULL, 0), pid);
    print_message("can_node: %d steps of %.0f ms in %.1f ms: %lu late, %lu overruns, latest %.1f ms, %lu answered\n",
                  STEPS, 1e3 * dt, 1e3 * wall, node->stats.deadline_misses, node->stats.overruns,
                  1e3 * node->stats.max_late_s, node->stats.answered);
    /* a command later than the 4 ms deadline counts missing: the guest's scheduler allows two */
    assert_int_equal(node->stats.answered + node->stats.missing, STEPS);
    assert_true(node->stats.answered >= STEPS - 2);
    return wall;
}

static void test_realtime_keeps_the_wall_clock_and_catches_up(void **state)
{
    (void)state;
    /* The pause makes two frames late by construction (7 and 2 ms after their ticks, the dt/4 bar being
     * 1.25 ms); the machine's scheduler may add one or two more.  The count is a property of the
     * machine as much as of the node (five in two runs of a loaded one, four the bar), so the run is
     * made at most three times and the count and the wall time must hold in one of them; no overrun and
     * the pause's lateness, every time. */
    enum { ATTEMPTS = 3 };
    unsigned long misses[ATTEMPTS] = {0};
    double walls[ATTEMPTS] = {0};
    bool held = false;
    for (int a = 0; a < ATTEMPTS && !held; a++) {
        can_node_t node;
        walls[a] = realtime_run(&node, 10, 12000);
        assert_int_equal(node.stats.overruns, 0);
        assert_true(node.stats.max_late_s >= 0.006);
        misses[a] = node.stats.deadline_misses;
        /* paced, not flat out; the 12 ms pause is caught up (the schedule is absolute): ~20 periods; the
         * frames after the pause went out late, and no more than those (the machine may add two) */
        held = walls[a] >= 19 * 0.005 * 0.98 && walls[a] < 19 * 0.005 + 0.012 && misses[a] >= 1 && misses[a] <= 4;
        can_node_close(&node);
    }
    if (!held) {
        fail_msg("three runs: %lu, %lu, %lu late frames in %.1f, %.1f, %.1f ms; the bars are 1 to 4 and 93.1 to "
                 "107 ms", misses[0], misses[1], misses[2], 1e3 * walls[0], 1e3 * walls[1], 1e3 * walls[2]);
    }
}

static void test_realtime_far_behind_starts_again(void **state)
{
    (void)state;
    can_node_t node;
    const double wall = realtime_run(&node, 10, 80000); /* 16 periods: past the 10 it may catch up */
    assert_int_equal(node.stats.overruns, 1);
    assert_true(wall >= 19 * 0.005 + 0.06); /* the lost time is not made up */
    can_node_close(&node);
}

/* The firmware's heartbeat names its sample period: the node keeps it and counts each that is not its step. */
static void test_the_firmwares_period_is_checked(void **state)
{
    (void)state;
    const script_t script[] = {HB_4000US, ANSWER, HB_1000US, HB_4000US};
    const double values[] = {0.1, 0.2, 0.3, 0.4};
    const pid_t pid = start_firmware(script, values, 4);
    can_node_t node;
    open_node(&node, CAN_NODE_LOCKSTEP, CAN_NODE_MISS_HOLD, 0.004);
    assert_int_equal(node.stats.fw_period_us, -1);
    long seen[4];
    for (int k = 0; k < 4; k++) {
        assert_double_near(can_node_exchange(&node, k + 1, 0.004 * (k + 1), 0.01, 0.1), values[k], 1e-9);
        seen[k] = node.stats.fw_period_us;
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    print_message("can_node: firmware periods %ld %ld %ld %ld us against a 4000 us step: %lu mismatched\n", seen[0],
                  seen[1], seen[2], seen[3], node.stats.period_mismatches);
    assert_int_equal(seen[0], 4000);
    assert_int_equal(seen[2], 1000);
    assert_int_equal(node.stats.period_mismatches, 1);
    assert_int_equal(node.stats.answered, 4); /* a heartbeat is not a command, nor a late one */
    assert_int_equal(node.stats.late, 0);
    can_node_close(&node);
}

/* wingsim run --can with no controller on the bus flies open loop: it says so and exits 4, not 0. */
static void test_a_run_nobody_answers_fails(void **state)
{
    (void)state;
    const char *dir = SF_BUILD_DIR "/test-out/can-node";
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "mkdir -p %s && sed -e 's|file:../data/fx60126.dat|flat|' -e 's|^chordwise_panels = .*|chordwise_panels = 3|' "
             "-e 's|^spanwise_panels = .*|spanwise_panels = 4|' -e 's|^wake_chords = .*|wake_chords = 1|' "
             SF_SOURCE_DIR "/plant/configs/hale.ini > %s/tiny.ini && " SF_BUILD_DIR "/wingsim run %s/tiny.ini --speed 65 "
             "--steps 5 --out %s --can " IFACE " --cmd-timeout-ms 5 > %s/run.out 2>&1",
             dir, dir, dir, dir, dir);
    const int status = system(cmd);
    snprintf(cmd, sizeof cmd, "grep -q 'no controller on " IFACE " answered any of the 5 steps' %s/run.out", dir);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 4);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_step_takes_its_own_command_and_counts_the_rest),
        cmocka_unit_test(test_a_hold_waits_for_the_operator),
        cmocka_unit_test(test_a_missing_command_zeroes_v_when_asked),
        cmocka_unit_test(test_realtime_keeps_the_wall_clock_and_catches_up),
        cmocka_unit_test(test_realtime_far_behind_starts_again),
        cmocka_unit_test(test_the_firmwares_period_is_checked),
        cmocka_unit_test(test_a_run_nobody_answers_fails),
    };
    return cmocka_run_group_tests_name("plant/control/can_node", tests, NULL, NULL);
}
