/* candump -l log lines: writing, reading back, and refusing malformed lines. */
#include "sf_test.h"

#include <stdlib.h>
#include <string.h>

#include "sf_canlog.h"

static void test_writes_candump_format(void **state)
{
    (void)state;
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len);
    assert_non_null(out);
    const sf_frame_t f = {.id = 0x100, .dlc = 8, .data = {0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF}};
    const sf_frame_t empty = {.id = 0x7, .dlc = 0, .data = {0}};
    assert_int_equal(sf_canlog_write(out, 1700000000, 42, "vcan0", &f), 0);
    assert_int_equal(sf_canlog_write(out, 5, 999999, "can1", &empty), 0);
    fclose(out);
    assert_string_equal(buf, "(1700000000.000042) vcan0 100#0123456789ABCDEF\n"
                             "(5.999999) can1 007#\n");
    free(buf);
}

static void test_parses_what_it_writes(void **state)
{
    (void)state;
    const char *line = "(1700000000.123456) vcan0 1A0#00FF10\n";
    int64_t sec = 0;
    int32_t usec = 0;
    char iface[SF_CANLOG_IFNAME_MAX];
    sf_frame_t f;
    assert_int_equal(sf_canlog_parse(line, &sec, &usec, iface, &f), 0);
    assert_int_equal(sec, 1700000000);
    assert_int_equal(usec, 123456);
    assert_string_equal(iface, "vcan0");
    assert_int_equal(f.id, 0x1A0);
    assert_int_equal(f.dlc, 3);
    assert_int_equal(f.data[1], 0xFF);
    /* lower-case hex as other tools may write it */
    assert_int_equal(sf_canlog_parse("(1.000000) can0 7ff#abcdef", &sec, &usec, iface, &f), 0);
    assert_int_equal(f.id, 0x7FF);
    assert_int_equal(f.data[2], 0xEF);
}

static void test_refuses_malformed_lines(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "",
        "1700000000.123456 vcan0 100#00",        /* no parentheses */
        "(1700000000.12345) vcan0 100#00",       /* 5 decimals */
        "(1700000000.123456)vcan0 100#00",       /* no space */
        "(1700000000.123456) vcan0 10#00",       /* 2-digit ID */
        "(1700000000.123456) vcan0 100:00",      /* no '#' */
        "(1700000000.123456) vcan0 100#0",       /* odd hex digits */
        "(1700000000.123456) vcan0 100#001122334455667788", /* 9 bytes */
        "(1700000000.123456) vcan0 100#00 junk",
        "(1700000000.123456) vcan0 100##0011",   /* CAN FD: not ours */
        "(1700000000.123456) vcan0 100#R",       /* RTR */
        "(1700000000.123456)  100#00",           /* no interface */
    };
    sf_frame_t f = {.id = 0x123, .dlc = 1, .data = {0x77}};
    int64_t sec = -1;
    int32_t usec = -1;
    char iface[SF_CANLOG_IFNAME_MAX] = "keep";
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (sf_canlog_parse(bad[i], &sec, &usec, iface, &f) != -1) {
            fail_msg("accepted malformed line '%s'", bad[i]);
        }
    }
    assert_int_equal(f.id, 0x123);
    assert_int_equal(sec, -1);
    assert_string_equal(iface, "keep");
    const sf_frame_t too_long = {.id = 0x100, .dlc = 9, .data = {0}};
    assert_int_equal(sf_canlog_write(stdout, 0, 0, "vcan0", &too_long), -1);
    const sf_frame_t ok = {.id = 0x100, .dlc = 0, .data = {0}};
    assert_int_equal(sf_canlog_write(stdout, 0, 1000000, "vcan0", &ok), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_writes_candump_format),
        cmocka_unit_test(test_parses_what_it_writes),
        cmocka_unit_test(test_refuses_malformed_lines),
    };
    return cmocka_run_group_tests_name("common/canlog", tests, NULL, NULL);
}
