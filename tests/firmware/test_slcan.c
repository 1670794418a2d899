/*
 * The firmware's serial-line CAN link (firmware/port/slcan): the lines
 * slcand and Linux's slcan driver exchange with it.  The reference lines
 * are what the kernel itself produced and took in the UML guest (issue
 * #12's measurement): "t12381122334455667788\r" arrived on slcan0 as ID
 * 0x123 with those 8 bytes, and a frame sent on slcan0 as ID 0x321,
 * DLC 2, AB CD came out as "t3212ABCD\r".
 */
#include "sf_test.h"

#include <string.h>

#include "slcan.h"

typedef struct {
    int frames;
    sf_frame_t last;
    char replies[256];
    size_t reply_len;
} feed_result_t;

/* Feed a string byte by byte, collecting frames and replies. */
static feed_result_t feed(slcan_link_t *link, const char *text)
{
    feed_result_t r = {0};
    const size_t n = strlen(text);
    for (size_t i = 0; i < n; i++) {
        slcan_reply_t reply;
        sf_frame_t frame;
        if (slcan_rx(link, (uint8_t)text[i], &frame, &reply)) {
            r.frames++;
            r.last = frame;
        }
        assert_true(r.reply_len + reply.len < sizeof r.replies);
        memcpy(r.replies + r.reply_len, reply.text, reply.len);
        r.reply_len += reply.len;
    }
    r.replies[r.reply_len] = '\0';
    return r;
}

static slcan_link_t opened(void)
{
    slcan_link_t link;
    slcan_init(&link);
    const feed_result_t r = feed(&link, "C\rS6\rO\r");
    assert_string_equal(r.replies, "\a\r\r"); /* C while closed is refused, as a CANUSB does */
    assert_true(link.open);
    return link;
}

/* slcand -o -c -s6: "C\rS6\r" then "O\r"; at its end "C\r". */
static void test_slcand_opens_and_closes_the_channel(void **state)
{
    (void)state;
    slcan_link_t link = opened();
    assert_int_equal(link.bitrate, 6);
    assert_int_equal(link.counts.refused, 1); /* the first C: a state refusal, not corruption */
    assert_int_equal(link.counts.bad_lines, 0);
    feed_result_t r = feed(&link, "S4\rO\r");   /* neither is allowed on an open channel */
    assert_string_equal(r.replies, "\a\a");
    assert_int_equal(link.bitrate, 6);
    assert_int_equal(link.counts.refused, 3);
    r = feed(&link, "C\r");
    assert_string_equal(r.replies, "\r");
    assert_false(link.open);
    r = feed(&link, "t1000\r");
    assert_int_equal(r.frames, 0);
    assert_string_equal(r.replies, "\a");
    assert_int_equal(link.counts.closed_frames, 1);
    r = feed(&link, "s031C\rO\rF\rV\rN\r");
    assert_string_equal(r.replies, "\r\rF00\rV1010\rNSF01\r");
}

static void test_the_kernels_lines(void **state)
{
    (void)state;
    slcan_link_t link = opened();
    feed_result_t r = feed(&link, "t12381122334455667788\r");
    assert_int_equal(r.frames, 1);
    assert_string_equal(r.replies, "z\r");
    assert_int_equal(r.last.id, 0x123);
    assert_int_equal(r.last.dlc, 8);
    const uint8_t want[8] = {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88};
    assert_memory_equal(r.last.data, want, 8);
    char out[SLCAN_FRAME_CHARS_MAX + 1];
    const sf_frame_t f = {.id = 0x321, .dlc = 2, .data = {0xAB, 0xCD}};
    const uint8_t n = slcan_encode(&f, out);
    out[n] = '\0';
    assert_string_equal(out, "t3212ABCD\r");
    r = feed(&link, "t7ff0\r\nt0fF2abCd\r\n"); /* lower-case hex, CR LF line ends, DLC 0 */
    assert_int_equal(r.frames, 2);
    assert_int_equal(r.last.id, 0x0FF);
    assert_int_equal(r.last.data[0], 0xAB);
    assert_int_equal(r.last.data[1], 0xCD);
    assert_int_equal(link.counts.bad_lines, 0);
}

/* Every standard frame survives encode then decode, for all IDs and DLCs. */
static void test_round_trip(void **state)
{
    (void)state;
    slcan_link_t link = opened();
    uint32_t lcg = 12345u;
    for (uint32_t id = 0; id <= 0x7FFu; id += 7u) {
        for (uint8_t dlc = 0; dlc <= SF_DLC; dlc++) {
            sf_frame_t f = {.id = id, .dlc = dlc};
            for (uint8_t i = 0; i < dlc; i++) {
                lcg = lcg * 1103515245u + 12345u;
                f.data[i] = (uint8_t)(lcg >> 24);
            }
            char line[SLCAN_FRAME_CHARS_MAX + 1];
            const uint8_t n = slcan_encode(&f, line);
            assert_int_equal(n, 6 + 2 * dlc);
            line[n] = '\0';
            const feed_result_t r = feed(&link, line);
            assert_int_equal(r.frames, 1);
            assert_int_equal(r.last.id, id);
            assert_int_equal(r.last.dlc, dlc);
            assert_memory_equal(r.last.data, f.data, dlc);
        }
    }
    assert_int_equal(link.counts.bad_lines, 0);
    assert_int_equal(link.counts.frames, (0x7FF / 7 + 1) * (SF_DLC + 1));
}

/* Each malformed line is refused with BEL and counted; the next good line still decodes. */
static void test_malformed_lines_are_refused_and_the_link_resyncs(void **state)
{
    (void)state;
    const char *bad[] = {
        "t12",                     /* too short for an ID and a DLC */
        "t1239",                   /* DLC 9 */
        "t12381122",               /* fewer data digits than the DLC says */
        "t1231112233",             /* more */
        "t12G0",                   /* not hex */
        "t8000",                   /* an 11-bit ID past 0x7FF */
        "T2000000000",             /* a 29-bit ID past 0x1FFFFFFF */
        "t1238112233445566778899", /* data past the DLC */
        "t12381122334455667788112233445566", /* longer than any line */
        "X",                       /* no such command */
        "Z1",                      /* timestamps: not offered */
        "S9",                      /* no such preset (refused even if closed) */
        "O1",
    };
    slcan_link_t link = opened();
    const uint32_t before = link.counts.bad_lines;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char line[64];
        snprintf(line, sizeof line, "%s\r", bad[i]);
        const feed_result_t r = feed(&link, line);
        if (r.frames != 0 || strcmp(r.replies, "\a") != 0) {
            fail_msg("\"%s\": %d frames, reply \"%s\"", bad[i], r.frames, r.replies);
        }
        assert_int_equal(link.counts.bad_lines, before + i + 1u);
        const feed_result_t good = feed(&link, "t1101AA\r");
        assert_int_equal(good.frames, 1);
        assert_int_equal(good.last.data[0], 0xAA);
    }
    assert_true(link.open);
}

/* Extended and remote frames are acknowledged and never handed on: extended 0x100 is not WING_SENSE. */
static void test_extended_and_remote_frames_are_not_ours(void **state)
{
    (void)state;
    slcan_link_t link = opened();
    const feed_result_t r = feed(&link, "T000001008112233445566778\r" "T0000010081122334455667788\rr1000\rR000001000\r");
    assert_int_equal(r.frames, 0);
    assert_string_equal(r.replies, "\aZ\rz\rZ\r");
    assert_int_equal(link.counts.ignored, 3);
    assert_int_equal(link.counts.frames, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slcand_opens_and_closes_the_channel),
        cmocka_unit_test(test_the_kernels_lines),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_malformed_lines_are_refused_and_the_link_resyncs),
        cmocka_unit_test(test_extended_and_remote_frames_are_not_ours),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
