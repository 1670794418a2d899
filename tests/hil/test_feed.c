/*
 * build/hil-feed on a real vcan0 (through hil/uml-run): a run of
 * build/satctl is recorded here (a CTRL_MODE, then 600 steps of a 4.9 Hz
 * mode-2 oscillation, each answered before the next), then fed back into a
 * fresh satctl.  The same firmware on the same inputs must answer with the
 * recorded bytes (the check hil/loop --firmware elf makes of the ELF), and
 * the comparison must see one changed byte and one command too many.
 */
#include "sf_test.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sf_canlog.h"
#include "sf_socketcan.h"

#define IFACE "vcan0"
#define OUT SF_BUILD_DIR "/test-out/feed"
#define STEPS 600
#define DT_S 0.003692

static pid_t satctl_start(void)
{
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        execl(SF_BUILD_DIR "/satctl", "satctl", "--can", IFACE, "--dt-us", "3692", "--stale-periods", "255",
              (char *)NULL);
        _exit(127);
    }
    usleep(300000); /* its socket open */
    return pid;
}

static void satctl_stop(pid_t pid)
{
    assert_int_equal(kill(pid, SIGTERM), 0);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
}

static void log_frame(FILE *log, const sf_frame_t *frame, long k)
{
    assert_int_equal(sf_canlog_write(log, 1700000000 + k / 1000, (int32_t)(k % 1000) * 1000, IFACE, frame), 0);
}

/* The recording: every frame of the run, in bus order, as hil/loop's logger writes it. */
static void record(const char *path)
{
    const pid_t fw = satctl_start();
    sf_sock_t sock;
    assert_int_equal(sf_sock_open(&sock, IFACE), SF_SOCK_OK);
    const uint32_t ids[] = {SF_ID_CTRL_CMD};
    assert_int_equal(sf_sock_set_filter(&sock, ids, 1), SF_SOCK_OK);
    FILE *log = fopen(path, "w");
    assert_non_null(log);
    long k = 0;
    const sf_ctrl_mode_t mode = {.mode = SF_MODE_TRACKING, .wc_fixed_mrad_s = 15394, .mu_c_milli_s = 1000,
                                 .k3_centi_rad = 50};
    sf_frame_t frame;
    assert_int_equal(sf_ctrl_mode_pack(&mode, 0, &frame), SF_OK);
    assert_int_equal(sf_sock_send(&sock, &frame), SF_SOCK_OK);
    log_frame(log, &frame, k++);
    const double w = 2.0 * M_PI * 4.9;
    for (int32_t step = 1; step <= STEPS; step++) {
        const double t = step * DT_S;
        const sf_wing_sense_t sense = {.step = step % 4096, .y2_urad = (int32_t)lround(5e5 * sin(w * t)),
                                       .y2dot_urad_s = (int32_t)lround(5e5 * w * cos(w * t))};
        assert_int_equal(sf_wing_sense_pack(&sense, (uint8_t)((step - 1) % 16), &frame), SF_OK);
        assert_int_equal(sf_sock_send(&sock, &frame), SF_SOCK_OK);
        log_frame(log, &frame, k++);
        sf_frame_t answer;
        assert_int_equal(sf_sock_recv(&sock, &answer, 1000, NULL, NULL), SF_SOCK_OK);
        log_frame(log, &answer, k++);
    }
    fclose(log);
    sf_sock_close(&sock);
    satctl_stop(fw);
}

/* hil-feed on LOG against a fresh satctl; its exit status, its summary line in `summary`. */
static int feed(const char *log, char *summary, size_t size)
{
    const pid_t fw = satctl_start();
    char cmd[512];
    snprintf(cmd, sizeof cmd, SF_BUILD_DIR "/hil-feed --can " IFACE " %s > " OUT "/feed.txt 2>" OUT "/feed.err", log);
    const int rc = system(cmd);
    satctl_stop(fw);
    FILE *f = fopen(OUT "/feed.txt", "r");
    assert_non_null(f);
    summary[0] = '\0';
    assert_non_null(fgets(summary, (int)size, f));
    fclose(f);
    printf("%s", summary);
    return WEXITSTATUS(rc);
}

/* A copy of `from` with the CTRL_CMD number `nth` changed in one byte, or left out (drop). */
static void edit(const char *from, const char *to, int nth, int drop)
{
    FILE *in = fopen(from, "r"), *out = fopen(to, "w");
    assert_non_null(in);
    assert_non_null(out);
    char line[256];
    int seen = 0;
    while (fgets(line, sizeof line, in) != NULL) {
        char *id = strstr(line, " 110#");
        if (id != NULL && seen++ == nth) {
            if (drop) {
                continue;
            }
            char *last = id + strlen(" 110#") + 15; /* the low digit of the last byte (V's top byte) */
            *last = (*last == '0') ? '1' : '0';
        }
        fputs(line, out);
    }
    fclose(in);
    fclose(out);
}

static void test_the_same_firmware_answers_with_the_same_bytes(void **state)
{
    (void)state;
    char summary[256];
    assert_int_equal(feed(OUT "/run.log", summary, sizeof summary), 0);
    assert_non_null(strstr(summary, "sense=600 answers=600 compared=600 mismatches=0 missing=0 extra=0"));
}

static void test_one_changed_byte_is_one_mismatch(void **state)
{
    (void)state;
    edit(OUT "/run.log", OUT "/changed.log", 300, 0);
    char summary[256];
    assert_int_equal(feed(OUT "/changed.log", summary, sizeof summary), 1);
    assert_non_null(strstr(summary, "compared=600 mismatches=1 missing=0 extra=0"));
}

static void test_a_command_the_recording_lacks_is_extra(void **state)
{
    (void)state;
    edit(OUT "/run.log", OUT "/short.log", STEPS - 1, 1);
    char summary[256];
    assert_int_equal(feed(OUT "/short.log", summary, sizeof summary), 1);
    assert_non_null(strstr(summary, "compared=599 mismatches=0 missing=0 extra=1"));
}

static int setup(void **state)
{
    (void)state;
    if (system("rm -rf " OUT " && mkdir -p " OUT) != 0) {
        return -1;
    }
    record(OUT "/run.log");
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_same_firmware_answers_with_the_same_bytes),
        cmocka_unit_test(test_one_changed_byte_is_one_mismatch),
        cmocka_unit_test(test_a_command_the_recording_lacks_is_extra),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
