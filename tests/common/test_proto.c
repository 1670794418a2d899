/* The protocol engine: round trips, scaling, and every rejection path. */
#include "sf_test.h"

#include <math.h>
#include <string.h>

#include "sf_proto.h"

/* A value inside a signal's range, picked by k (0 = min, 1 = max, ...). */
static int32_t sample_value(const sf_signal_t *s, unsigned k)
{
    const int64_t span = (int64_t)s->max - s->min;
    const int64_t picks[] = {0, span, span / 2, span / 3, span / 7, 1};
    int64_t v = s->min + picks[k % 6u];
    v -= v % s->scale; /* exact multiples survive the round trip unchanged */
    if (v < s->min) {
        v += s->scale;
    }
    return (int32_t)v;
}

static void fill(const sf_msg_desc_t *d, int32_t *values, unsigned k)
{
    for (uint8_t i = 0; i < d->n_signals; i++) {
        values[d->signals[i].offset / sizeof(int32_t)] = sample_value(&d->signals[i], k + i);
    }
}

static void test_every_message_round_trips(void **state)
{
    (void)state;
    for (unsigned m = 0; m < (unsigned)SF_MSG_COUNT; m++) {
        const sf_msg_desc_t *d = sf_msg_desc((sf_msg_t)m);
        assert_non_null(d);
        sf_seq_t seq;
        assert_int_equal(sf_seq_init(&seq, 1), SF_OK);
        for (unsigned k = 0; k < 40u; k++) {
            int32_t in[8] = {0};
            int32_t out[8] = {0};
            fill(d, in, k);
            sf_frame_t f;
            assert_int_equal(sf_pack((sf_msg_t)m, in, (uint8_t)k, &f), SF_OK);
            assert_int_equal(f.id, d->id);
            assert_int_equal(f.dlc, 8);
            assert_int_equal(f.data[1] & 0x0F, k % 16u);
            assert_int_equal(sf_unpack_frame((sf_msg_t)m, &f, &seq, out), SF_OK);
            assert_memory_equal(in, out, d->struct_size);
        }
    }
}

static void test_typed_wrappers_and_rounding(void **state)
{
    (void)state;
    const sf_wing_sense_t in = {.step = 4095, .y2_urad = 6, .y2dot_urad_s = -148};
    sf_frame_t f;
    assert_int_equal(sf_wing_sense_pack(&in, 5, &f), SF_OK);
    sf_wing_sense_t out;
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 1), SF_OK);
    assert_int_equal(sf_wing_sense_unpack(&f, &seq, &out), SF_OK);
    assert_int_equal(out.step, 4095);
    assert_int_equal(out.y2_urad, 8);         /* 6 urad / 4 = 1.5 LSB: ties away from zero */
    assert_int_equal(out.y2dot_urad_s, -100); /* -148 / 100 = -1.48 LSB -> -1 */
}

static void test_out_of_range_fields_saturate(void **state)
{
    (void)state;
    const sf_wing_sense_t in = {.step = 5000, .y2_urad = -3000000, .y2dot_urad_s = INT32_MAX};
    sf_frame_t f;
    assert_int_equal(sf_wing_sense_pack(&in, 0, &f), SF_SATURATED);
    sf_wing_sense_t out;
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 1), SF_OK);
    assert_int_equal(sf_wing_sense_unpack(&f, &seq, &out), SF_OK);
    assert_int_equal(out.step, 4095);
    assert_int_equal(out.y2_urad, -2000000);
    assert_int_equal(out.y2dot_urad_s, 52000000);
}

/* A packed CTRL_MODE frame and a sentinel output that must never change. */
typedef struct {
    sf_frame_t frame;
    sf_seq_t seq;
    sf_ctrl_mode_t out;
    sf_ctrl_mode_t sentinel;
} fixture_t;

static void make_fixture(fixture_t *fx)
{
    const sf_ctrl_mode_t cmd = {.mode = SF_MODE_TRACKING, .wc_fixed_mrad_s = 34600,
                                .mu_c_milli_s = 500, .k3_centi_rad = -150};
    assert_int_equal(sf_ctrl_mode_pack(&cmd, 3, &fx->frame), SF_OK);
    assert_int_equal(sf_seq_init(&fx->seq, 1), SF_OK);
    memset(&fx->sentinel, 0xA5, sizeof fx->sentinel);
    fx->out = fx->sentinel;
}

static void assert_untouched(const fixture_t *fx)
{
    assert_memory_equal(&fx->out, &fx->sentinel, sizeof fx->out);
}

static void test_rejects_wrong_id(void **state)
{
    (void)state;
    fixture_t fx;
    make_fixture(&fx);
    fx.frame.id = SF_ID_WING_SENSE;
    assert_int_equal(sf_ctrl_mode_unpack(&fx.frame, &fx.seq, &fx.out), SF_ERR_ID);
    assert_untouched(&fx);
    assert_false(fx.seq.synced);
}

static void test_rejects_wrong_dlc(void **state)
{
    (void)state;
    fixture_t fx;
    make_fixture(&fx);
    for (uint8_t dlc = 0; dlc < 8u; dlc++) {
        assert_int_equal(sf_unpack(SF_MSG_CTRL_MODE, fx.frame.id, fx.frame.data, dlc, &fx.seq, &fx.out),
                         SF_ERR_DLC);
    }
    assert_int_equal(sf_unpack(SF_MSG_CTRL_MODE, fx.frame.id, fx.frame.data, 9, &fx.seq, &fx.out),
                     SF_ERR_DLC);
    fx.frame.dlc = 15; /* CAN FD lengths are not ours */
    assert_int_equal(sf_ctrl_mode_unpack(&fx.frame, &fx.seq, &fx.out), SF_ERR_DLC);
    assert_untouched(&fx);
}

static void test_rejects_every_single_bit_error(void **state)
{
    (void)state;
    fixture_t fx;
    make_fixture(&fx);
    for (unsigned bit = 0; bit < 64u; bit++) {
        fx.frame.data[bit / 8u] ^= (uint8_t)(1u << (bit % 8u));
        assert_int_equal(sf_ctrl_mode_unpack(&fx.frame, &fx.seq, &fx.out), SF_ERR_CRC);
        fx.frame.data[bit / 8u] ^= (uint8_t)(1u << (bit % 8u));
    }
    assert_untouched(&fx);
    assert_false(fx.seq.synced);
}

static void test_crc_covers_the_id(void **state)
{
    (void)state;
    /* The same payload under another message's ID must fail its CRC. */
    fixture_t fx;
    make_fixture(&fx);
    sf_wing_sense_t ws;
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 1), SF_OK);
    fx.frame.id = SF_ID_WING_SENSE;
    assert_int_equal(sf_wing_sense_unpack(&fx.frame, &seq, &ws), SF_ERR_CRC);
}

static void test_rejects_repeated_counter(void **state)
{
    (void)state;
    fixture_t fx;
    make_fixture(&fx);
    assert_int_equal(sf_ctrl_mode_unpack(&fx.frame, &fx.seq, &fx.out), SF_OK);
    fx.sentinel = fx.out;
    fx.out.mode = 99;
    fx.sentinel.mode = 99;
    const sf_seq_t before = fx.seq;
    assert_int_equal(sf_ctrl_mode_unpack(&fx.frame, &fx.seq, &fx.out), SF_ERR_REPEAT);
    assert_untouched(&fx);
    assert_memory_equal(&before, &fx.seq, sizeof before);
}

static void test_rejects_jumped_counter_then_recovers(void **state)
{
    (void)state;
    const sf_ctrl_mode_t cmd = {.mode = SF_MODE_OFF};
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 2), SF_OK);
    sf_frame_t f;
    sf_ctrl_mode_t out;
    assert_int_equal(sf_ctrl_mode_pack(&cmd, 14, &f), SF_OK);
    assert_int_equal(sf_ctrl_mode_unpack(&f, &seq, &out), SF_OK);
    assert_int_equal(sf_ctrl_mode_pack(&cmd, 0, &f), SF_OK); /* 14 -> 0: delta 2, wraps */
    assert_int_equal(sf_ctrl_mode_unpack(&f, &seq, &out), SF_OK);
    assert_int_equal(seq.lost, 1);
    assert_int_equal(sf_ctrl_mode_pack(&cmd, 3, &f), SF_OK); /* delta 3 > max_delta 2 */
    memset(&out, 0x5A, sizeof out);
    sf_ctrl_mode_t sentinel = out;
    assert_int_equal(sf_ctrl_mode_unpack(&f, &seq, &out), SF_ERR_JUMP);
    assert_memory_equal(&out, &sentinel, sizeof out);
    assert_int_equal(sf_ctrl_mode_pack(&cmd, 4, &f), SF_OK); /* resynchronised at 3 */
    assert_int_equal(sf_ctrl_mode_unpack(&f, &seq, &out), SF_OK);
    assert_int_equal(seq.lost, 1);
}

/* Build a frame with arbitrary raw bits and a valid CRC. */
static sf_frame_t raw_frame(uint32_t id, uint64_t word)
{
    sf_frame_t f = {.id = id, .dlc = 8, .data = {0}};
    for (unsigned b = 0; b < 8u; b++) {
        f.data[b] = (uint8_t)(word >> (8u * b));
    }
    f.data[0] = sf_frame_crc(id, f.data);
    return f;
}

static void test_rejects_out_of_range_values(void **state)
{
    (void)state;
    /* CTRL_MODE.mode is 4 bits wide but only 0..4 are modes (3, FAILSAFE, is the firmware's to refuse). */
    sf_ctrl_mode_t out;
    memset(&out, 0x3C, sizeof out);
    const sf_ctrl_mode_t sentinel = out;
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 1), SF_OK);
    sf_frame_t f = raw_frame(SF_ID_CTRL_MODE, (uint64_t)5u << 12);
    assert_int_equal(sf_ctrl_mode_unpack(&f, &seq, &out), SF_ERR_RANGE);
    assert_memory_equal(&out, &sentinel, sizeof out);
    /* WING_SENSE.y2 raw -524288 (x 4 urad) is below -2 rad. */
    sf_wing_sense_t ws;
    assert_int_equal(sf_seq_init(&seq, 1), SF_OK);
    f = raw_frame(SF_ID_WING_SENSE, (uint64_t)0x80000u << 24);
    assert_int_equal(sf_wing_sense_unpack(&f, &seq, &ws), SF_ERR_RANGE);
    /* The same frame with y2 = -2 rad exactly is accepted. */
    f = raw_frame(SF_ID_WING_SENSE, ((uint64_t)(0x100000u - 500000u) << 24) | (1u << 8));
    assert_int_equal(sf_wing_sense_unpack(&f, &seq, &ws), SF_OK);
    assert_int_equal(ws.y2_urad, -2000000);
}

/* The 32-bit fields (CTRL_CMD.V, the heartbeats' uptime) are range-checked on both sides too. */
static void test_rejects_out_of_range_wide_fields(void **state)
{
    (void)state;
    sf_seq_t seq;
    sf_ctrl_cmd_t cmd;
    assert_int_equal(sf_seq_init(&seq, 15), SF_OK);
    sf_frame_t f = raw_frame(SF_ID_CTRL_CMD, (uint64_t)0x7FFFFFFFu << 32); /* V = +2147 V > 100 V */
    assert_int_equal(sf_ctrl_cmd_unpack(&f, &seq, &cmd), SF_ERR_RANGE);
    f = raw_frame(SF_ID_CTRL_CMD, ((uint64_t)0x80000000u << 32) | (1u << 8)); /* -2147 V */
    assert_int_equal(sf_ctrl_cmd_unpack(&f, &seq, &cmd), SF_ERR_RANGE);
    f = raw_frame(SF_ID_CTRL_CMD, ((uint64_t)100000000u << 32) | (2u << 8)); /* +100 V exactly */
    assert_int_equal(sf_ctrl_cmd_unpack(&f, &seq, &cmd), SF_OK);
    assert_int_equal(cmd.v_uv, 100000000);
    sf_fw_hb_t hb;
    assert_int_equal(sf_seq_init(&seq, 15), SF_OK);
    f = raw_frame(SF_ID_FW_HB, (uint64_t)0xFFFFFFFFu << 16); /* uptime above 2^31 - 1 ms */
    assert_int_equal(sf_fw_hb_unpack(&f, &seq, &hb), SF_ERR_RANGE);
}

/* The lost-frame count stops at UINT32_MAX. */
static void test_lost_count_saturates(void **state)
{
    (void)state;
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 15), SF_OK);
    sf_frame_t f = raw_frame(SF_ID_WING_SENSE, 0u);
    sf_wing_sense_t ws;
    assert_int_equal(sf_wing_sense_unpack(&f, &seq, &ws), SF_OK);
    seq.lost = UINT32_MAX - 1u;
    f = raw_frame(SF_ID_WING_SENSE, (uint64_t)5u << 8); /* 4 frames lost */
    assert_int_equal(sf_wing_sense_unpack(&f, &seq, &ws), SF_OK);
    assert_int_equal(seq.lost, UINT32_MAX);
}

static void test_rejects_bad_arguments(void **state)
{
    (void)state;
    fixture_t fx;
    make_fixture(&fx);
    assert_int_equal(sf_unpack(SF_MSG_COUNT, fx.frame.id, fx.frame.data, 8, &fx.seq, &fx.out), SF_ERR_ARG);
    assert_int_equal(sf_unpack(SF_MSG_CTRL_MODE, fx.frame.id, NULL, 8, &fx.seq, &fx.out), SF_ERR_ARG);
    assert_int_equal(sf_unpack(SF_MSG_CTRL_MODE, fx.frame.id, fx.frame.data, 8, NULL, &fx.out), SF_ERR_ARG);
    assert_int_equal(sf_unpack(SF_MSG_CTRL_MODE, fx.frame.id, fx.frame.data, 8, &fx.seq, NULL), SF_ERR_ARG);
    assert_int_equal(sf_unpack_frame(SF_MSG_CTRL_MODE, NULL, &fx.seq, &fx.out), SF_ERR_ARG);
    sf_frame_t long_frame = fx.frame;
    long_frame.dlc = 9;
    assert_int_equal(sf_unpack_frame(SF_MSG_CTRL_MODE, &long_frame, &fx.seq, &fx.out), SF_ERR_DLC);
    assert_int_equal(sf_msg_id(SF_MSG_COUNT), 0u);
    assert_null(sf_msg_desc(SF_MSG_COUNT));
    /* every typed codec refuses NULL arguments */
    sf_frame_t scratch;
    assert_int_equal(sf_wing_sense_pack(NULL, 0, &scratch), SF_ERR_ARG);
    assert_int_equal(sf_ctrl_cmd_pack(NULL, 0, &scratch), SF_ERR_ARG);
    sf_ctrl_cmd_t cmd;
    assert_int_equal(sf_ctrl_cmd_pack(&cmd, 0, NULL), SF_ERR_ARG);
    assert_int_equal(sf_ctrl_cmd_unpack(NULL, &fx.seq, &cmd), SF_ERR_ARG);
    assert_int_equal(sf_ctrl_cmd_unpack(&fx.frame, NULL, &cmd), SF_ERR_ARG);
    assert_int_equal(sf_ctrl_cmd_unpack(&fx.frame, &fx.seq, NULL), SF_ERR_ARG);
    assert_int_equal(sf_wing_sense_unpack(&long_frame, &fx.seq, (sf_wing_sense_t *)&cmd), SF_ERR_ID);
    assert_int_equal(sf_pack(SF_MSG_COUNT, &fx.out, 0, &fx.frame), SF_ERR_ARG);
    assert_int_equal(sf_pack(SF_MSG_CTRL_MODE, NULL, 0, &fx.frame), SF_ERR_ARG);
    assert_int_equal(sf_pack(SF_MSG_CTRL_MODE, &fx.out, 0, NULL), SF_ERR_ARG);
    assert_untouched(&fx);
    sf_seq_t seq;
    assert_int_equal(sf_seq_init(&seq, 0), SF_ERR_ARG);
    assert_int_equal(sf_seq_init(&seq, 16), SF_ERR_ARG);
    assert_int_equal(sf_seq_init(NULL, 1), SF_ERR_ARG);
}

static void test_layout_has_no_overlaps(void **state)
{
    (void)state;
    for (unsigned m = 0; m < (unsigned)SF_MSG_COUNT; m++) {
        const sf_msg_desc_t *d = sf_msg_desc((sf_msg_t)m);
        uint64_t used = 0xFFFu; /* crc and alive */
        for (uint8_t i = 0; i < d->n_signals; i++) {
            const sf_signal_t *s = &d->signals[i];
            const uint64_t bits = ((s->bits >= 64u) ? UINT64_MAX : ((1ULL << s->bits) - 1u)) << s->start_bit;
            if ((used & bits) != 0u) {
                fail_msg("%s.%s overlaps another signal", sf_msg_name((sf_msg_t)m), s->name);
            }
            used |= bits;
        }
        assert_int_equal(d->struct_size, d->n_signals * sizeof(int32_t));
        assert_int_equal(sf_msg_from_id(d->id), m);
        assert_int_equal(sf_msg_id((sf_msg_t)m), d->id);
    }
    assert_int_equal(sf_msg_from_id(0x7FF), SF_MSG_COUNT);
    assert_null(sf_msg_desc(SF_MSG_COUNT));
}

static const sf_signal_t *find_signal(sf_msg_t msg, const char *name)
{
    const sf_msg_desc_t *d = sf_msg_desc(msg);
    for (uint8_t i = 0; i < d->n_signals; i++) {
        if (strcmp(d->signals[i].name, name) == 0) {
            return &d->signals[i];
        }
    }
    fail_msg("no signal %s", name);
    return NULL;
}

/* The reference wing's suppressed flutter (1/20 of its smallest LCO, 0.56 rad at 4.9 Hz) keeps >= 12 bits,
 * and the largest LCO of its sweep (1.42 rad at 75 m/s) fits the range (common/sf_msg_table.h). */
static void test_sensor_resolution_at_least_12_bits(void **state)
{
    (void)state;
    const double amplitude_rad = 0.56 / 20.0, largest_rad = 1.42;
    const double omega = 2.0 * M_PI * 4.9;
    const sf_signal_t *y2 = find_signal(SF_MSG_WING_SENSE, "y2_urad");
    const sf_signal_t *y2dot = find_signal(SF_MSG_WING_SENSE, "y2dot_urad_s");
    const double lsb_y2 = y2->scale * pow(10.0, y2->unit_exp);
    const double lsb_y2dot = y2dot->scale * pow(10.0, y2dot->unit_exp);
    assert_true(2.0 * amplitude_rad / lsb_y2 >= 4096.0);
    assert_true(2.0 * amplitude_rad * omega / lsb_y2dot >= 4096.0);
    assert_true(y2->max * pow(10.0, y2->unit_exp) >= largest_rad);
    assert_true(y2dot->max * pow(10.0, y2dot->unit_exp) >= largest_rad * omega);
}

static void test_names(void **state)
{
    (void)state;
    assert_string_equal(sf_msg_name(SF_MSG_WING_SENSE), "WING_SENSE");
    assert_string_equal(sf_msg_name(SF_MSG_COUNT), "UNKNOWN");
    assert_string_equal(sf_status_name(SF_ERR_CRC), "SF_ERR_CRC");
    assert_string_equal(sf_status_name((sf_status_t)42), "SF_ERR_UNKNOWN");
    for (int s = SF_ERR_RANGE; s <= SF_SATURATED; s++) {
        assert_string_not_equal(sf_status_name((sf_status_t)s), "SF_ERR_UNKNOWN");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_message_round_trips),
        cmocka_unit_test(test_typed_wrappers_and_rounding),
        cmocka_unit_test(test_out_of_range_fields_saturate),
        cmocka_unit_test(test_rejects_wrong_id),
        cmocka_unit_test(test_rejects_wrong_dlc),
        cmocka_unit_test(test_rejects_every_single_bit_error),
        cmocka_unit_test(test_crc_covers_the_id),
        cmocka_unit_test(test_rejects_repeated_counter),
        cmocka_unit_test(test_rejects_jumped_counter_then_recovers),
        cmocka_unit_test(test_rejects_out_of_range_values),
        cmocka_unit_test(test_rejects_out_of_range_wide_fields),
        cmocka_unit_test(test_lost_count_saturates),
        cmocka_unit_test(test_rejects_bad_arguments),
        cmocka_unit_test(test_layout_has_no_overlaps),
        cmocka_unit_test(test_sensor_resolution_at_least_12_bits),
        cmocka_unit_test(test_names),
    };
    return cmocka_run_group_tests_name("common/proto", tests, NULL, NULL);
}
