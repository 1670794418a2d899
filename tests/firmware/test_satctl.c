/*
 * build/satctl as a process on a real SocketCAN bus (vcan0; run through
 * hil/uml-run): lockstep answers, telemetry, failsafe when the plant falls
 * silent, and a clean stop on SIGTERM.
 */
#include "sf_test.h"

#include <math.h>
#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sf_socketcan.h"

#define IFACE "vcan0"
#define DT_US 1000

/* satctl on the bus with dt 1 ms, and the K3 sign option when k3_sign is not NULL */
static pid_t start_satctl(const char *k3_sign)
{
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (k3_sign != NULL) {
            execl(SF_BUILD_DIR "/satctl", "satctl", "--can", IFACE, "--dt-us", "1000", "--k3-sign", k3_sign,
                  (char *)NULL);
        } else {
            execl(SF_BUILD_DIR "/satctl", "satctl", "--can", IFACE, "--dt-us", "1000", (char *)NULL);
        }
        _exit(127);
    }
    usleep(200000); /* let it open its socket */
    return pid;
}

static int stop_satctl(pid_t pid, double *seconds)
{
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(kill(pid, SIGTERM), 0);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    *seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

static sf_sock_t open_bus(void)
{
    sf_sock_t sock;
    assert_int_equal(sf_sock_open(&sock, IFACE), SF_SOCK_OK);
    const uint32_t ids[] = {SF_ID_CTRL_CMD, SF_ID_CTRL_STATUS};
    assert_int_equal(sf_sock_set_filter(&sock, ids, 2), SF_SOCK_OK);
    return sock;
}

static void send_msg(sf_sock_t *sock, sf_msg_t msg, const void *values, uint8_t *alive)
{
    sf_frame_t frame;
    assert_int_equal(sf_pack(msg, values, *alive, &frame), SF_OK);
    *alive = (uint8_t)((*alive + 1u) % 16u);
    assert_int_equal(sf_sock_send(sock, &frame), SF_SOCK_OK);
}

/* Wait for the CTRL_CMD answering `step` (telemetry frames in between are skipped). */
static int await_cmd(sf_sock_t *sock, sf_seq_t *seq, int32_t step, sf_ctrl_cmd_t *cmd, sf_ctrl_status_t *status,
                     int *status_frames)
{
    for (int tries = 0; tries < 20; tries++) {
        sf_frame_t frame;
        if (sf_sock_recv(sock, &frame, 200, NULL, NULL) != SF_SOCK_OK) {
            return -1;
        }
        if (frame.id == SF_ID_CTRL_STATUS) {
            sf_seq_t any;
            assert_int_equal(sf_seq_init(&any, 15), SF_OK);
            if (sf_unpack_frame(SF_MSG_CTRL_STATUS, &frame, &any, status) == SF_OK) {
                (*status_frames)++;
            }
            continue;
        }
        if (sf_unpack_frame(SF_MSG_CTRL_CMD, &frame, seq, cmd) == SF_OK && cmd->step == step) {
            return 0;
        }
    }
    return -1;
}

static void test_lockstep_telemetry_failsafe_and_clean_stop(void **state)
{
    (void)state;
    sf_sock_t bus = open_bus();
    const pid_t pid = start_satctl("positive");
    uint8_t sense_alive = 0, mode_alive = 0;
    const sf_ctrl_mode_t arm = {.mode = SF_MODE_TRACKING, .wc_fixed_mrad_s = 34558, .mu_c_milli_s = 3000,
                                .k3_centi_rad = 10000};
    send_msg(&bus, SF_MSG_CTRL_MODE, &arm, &mode_alive);
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 15), SF_OK);
    sf_ctrl_cmd_t cmd = {0};
    sf_ctrl_status_t status = {0};
    int status_frames = 0, answered = 0;
    double worst_rtt_us = 0.0, sum_rtt_us = 0.0;
    const int steps = 3000;
    for (int n = 0; n < steps; n++) {
        const double t = n * DT_US * 1e-6, w = 2 * M_PI * 11.0;
        const sf_wing_sense_t sense = {.step = n % 4096, .y2_urad = (int32_t)lround(1000 + 5000 * sin(w * t)),
                                       .y2dot_urad_s = 100 * (int32_t)lround(5000 * w * cos(w * t) / 100)};
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        send_msg(&bus, SF_MSG_WING_SENSE, &sense, &sense_alive);
        if (await_cmd(&bus, &seq, sense.step, &cmd, &status, &status_frames) == 0) {
            clock_gettime(CLOCK_MONOTONIC, &t1);
            const double rtt = 1e6 * (double)(t1.tv_sec - t0.tv_sec) + 1e-3 * (double)(t1.tv_nsec - t0.tv_nsec);
            worst_rtt_us = fmax(worst_rtt_us, rtt);
            sum_rtt_us += rtt;
            answered++;
            assert_int_equal(cmd.mode, SF_MODE_TRACKING);
        }
    }
    print_message("satctl: %d of %d steps answered, round trip mean %.0f us, worst %.0f us; %d CTRL_STATUS, "
                  "tracked %d mHz, wc %d mrad/s\n",
                  answered, steps, sum_rtt_us / answered, worst_rtt_us, status_frames, status.f_flutter_mhz,
                  status.wc_mrad_s);
    assert_int_equal(answered, steps);
    assert_true(status_frames >= 1);
    assert_int_equal(status.tracking_valid, 1);
    assert_int_between(status.f_flutter_mhz, 10950, 11050);

    /* the plant falls silent: FAILSAFE commands fade V to 0 */
    int failsafe_cmds = 0;
    int32_t last_v = cmd.v_uv;
    for (int tries = 0; tries < 2000; tries++) {
        sf_frame_t frame;
        if (sf_sock_recv(&bus, &frame, 100, NULL, NULL) != SF_SOCK_OK) {
            break;
        }
        if (frame.id == SF_ID_CTRL_CMD && sf_unpack_frame(SF_MSG_CTRL_CMD, &frame, &seq, &cmd) == SF_OK) {
            assert_int_equal(cmd.mode, SF_MODE_FAILSAFE);
            failsafe_cmds++;
            last_v = cmd.v_uv;
            if (last_v == 0) {
                break;
            }
        }
    }
    print_message("satctl: silent plant -> %d FAILSAFE commands, last V %d uV\n", failsafe_cmds, last_v);
    assert_true(failsafe_cmds > 0);
    assert_int_equal(last_v, 0);

    double stop_s = 0.0;
    const int rc = stop_satctl(pid, &stop_s);
    print_message("satctl: SIGTERM -> exit %d after %.3f s\n", rc, stop_s);
    assert_int_equal(rc, 0);
    assert_true(stop_s < 1.0);
    sf_sock_close(&bus);
}

/* With no --k3-sign, satctl takes only the reference wing's sign: a CTRL_MODE with K3 < 0 is refused */
static void test_the_default_k3_sign_is_the_reference_wings(void **state)
{
    (void)state;
    sf_sock_t bus = open_bus();
    const pid_t pid = start_satctl(NULL);
    uint8_t sense_alive = 0, mode_alive = 0;
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 15), SF_OK);
    const int32_t k3s[] = {-10000, 10000};
    const int32_t expected[] = {SF_MODE_OFF, SF_MODE_TRACKING};
    for (int i = 0; i < 2; i++) {
        const sf_ctrl_mode_t arm = {.mode = SF_MODE_TRACKING, .wc_fixed_mrad_s = 34558, .mu_c_milli_s = 3000,
                                    .k3_centi_rad = k3s[i]};
        send_msg(&bus, SF_MSG_CTRL_MODE, &arm, &mode_alive);
        const sf_wing_sense_t sense = {.step = i, .y2_urad = 1000, .y2dot_urad_s = 0};
        send_msg(&bus, SF_MSG_WING_SENSE, &sense, &sense_alive);
        sf_ctrl_cmd_t cmd = {0};
        sf_ctrl_status_t status = {0};
        int status_frames = 0;
        assert_int_equal(await_cmd(&bus, &seq, i, &cmd, &status, &status_frames), 0);
        print_message("satctl (default K3 sign): CTRL_MODE TRACKING with K3 %+d/100 1/rad -> mode %d\n", k3s[i],
                      cmd.mode);
        assert_int_equal(cmd.mode, expected[i]);
    }
    double stop_s = 0.0;
    assert_int_equal(stop_satctl(pid, &stop_s), 0);
    sf_sock_close(&bus);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lockstep_telemetry_failsafe_and_clean_stop),
        cmocka_unit_test(test_the_default_k3_sign_is_the_reference_wings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
