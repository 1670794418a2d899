/*
 * The board's CAN pieces that are plain data (firmware/port/cortex-m):
 * the transmit queue's order and its mailbox reserved for CTRL_CMD, the
 * receive ring, and the bit timing's rate, sample point and oscillator
 * tolerance.  The registers around them are built and budget-checked for
 * the STM32F405; QEMU has no bxCAN to run them against.
 */
#include "sf_test.h"

#include <string.h>

#include "board_can_timing.h"
#include "can_queue.h"

static sf_frame_t frame_with_id(uint32_t id, uint8_t tag)
{
    sf_frame_t f = {.id = id, .dlc = 8, .data = {tag}};
    return f;
}

/*
 * One control period's four frames (CTRL_CMD 0x110 and the telemetry
 * 0x200, 0x201, 0x701) with telemetry queued first: telemetry may take two
 * mailboxes, never the third; CTRL_CMD takes it, then the rest in
 * identifier order.  In request order (the old driver) CTRL_CMD waited
 * behind three telemetry frames.
 */
static void test_ctrl_cmd_never_waits_behind_telemetry(void **state)
{
    (void)state;
    can_txq_t q;
    memset(&q, 0, sizeof q);
    const uint32_t urgent = SF_ID_CTRL_CMD;
    assert_true(can_txq_put(&q, &(sf_frame_t){.id = SF_ID_FW_HB}));
    assert_true(can_txq_put(&q, &(sf_frame_t){.id = SF_ID_CTRL_FAULTS}));
    assert_true(can_txq_put(&q, &(sf_frame_t){.id = SF_ID_CTRL_STATUS}));
    uint32_t free = 3u;
    uint32_t loaded[4];
    int n = 0;
    for (int i; (i = can_txq_next(&q, free, urgent)) >= 0; free--) {
        loaded[n++] = can_txq_take(&q, i).id;
    }
    assert_int_equal(n, 2); /* the third mailbox stays free */
    assert_int_equal(loaded[0], SF_ID_CTRL_STATUS);
    assert_int_equal(loaded[1], SF_ID_CTRL_FAULTS);
    assert_true(can_txq_put(&q, &(sf_frame_t){.id = SF_ID_CTRL_CMD}));
    const int i = can_txq_next(&q, free, urgent);
    assert_true(i >= 0);
    assert_int_equal(can_txq_take(&q, i).id, SF_ID_CTRL_CMD);
    assert_int_equal(can_txq_next(&q, 0u, urgent), -1); /* no mailbox: nothing */
    assert_int_equal(can_txq_take(&q, can_txq_next(&q, 2u, urgent)).id, SF_ID_FW_HB);
    assert_int_equal(can_txq_next(&q, 3u, urgent), -1); /* empty */
}

static void test_a_full_queue_refuses_and_changes_nothing(void **state)
{
    (void)state;
    can_txq_t q;
    memset(&q, 0, sizeof q);
    for (uint8_t k = 0; k < CAN_TXQ_LEN; k++) {
        assert_true(can_txq_put(&q, &(sf_frame_t){.id = 0x300u + k}));
    }
    const can_txq_t before = q;
    assert_false(can_txq_put(&q, &(sf_frame_t){.id = 0x100u}));
    assert_memory_equal(&q, &before, sizeof q);
    /* drained in identifier order, two at a time as the reservation allows */
    for (uint32_t k = 0; k < CAN_TXQ_LEN; k++) {
        const int i = can_txq_next(&q, 3u, SF_ID_CTRL_CMD);
        assert_true(i >= 0);
        assert_int_equal(can_txq_take(&q, i).id, 0x300u + k);
    }
}

/* The ring keeps order, holds CAN_RXRING_LEN - 1 frames, refuses the next and recovers. */
static void test_receive_ring(void **state)
{
    (void)state;
    can_rxring_t r;
    memset(&r, 0, sizeof r);
    sf_frame_t out;
    assert_false(can_rxring_pop(&r, &out));
    for (int round = 0; round < 3; round++) {
        for (uint8_t k = 0; k < CAN_RXRING_LEN - 1u; k++) {
            const sf_frame_t f = frame_with_id(0x100u + k, (uint8_t)(round * 16 + k));
            assert_true(can_rxring_push(&r, &f));
        }
        const sf_frame_t extra = frame_with_id(0x7FFu, 0xEE);
        assert_false(can_rxring_push(&r, &extra));
        for (uint8_t k = 0; k < CAN_RXRING_LEN - 1u; k++) {
            assert_true(can_rxring_pop(&r, &out));
            assert_int_equal(out.id, 0x100u + k);
            assert_int_equal(out.data[0], round * 16 + k);
        }
        assert_false(can_rxring_pop(&r, &out));
    }
}

/*
 * 500 kbit/s exactly on both clocks, the sample point at CiA 301's 87.5 %,
 * and a tolerance of at least 0.45 %: a crystal (50 ppm) is far inside it.
 * The old timing (16 MHz HSI, SJW 1) allowed 0.31 %: below the bar, and the
 * HSI's own +-1 % far outside either.
 */
static void test_bit_timing(void **state)
{
    (void)state;
    const board_can_timing_t timings[] = {BOARD_CAN_TIMING_HSE, BOARD_CAN_TIMING_HSI};
    for (size_t i = 0; i < 2; i++) {
        const board_can_timing_t t = timings[i];
        print_message("can: %u Hz / %u, %u quanta (1 + %u + %u), SJW %u: %u bit/s, sample point %u per mille, "
                      "tolerance %u ppm\n",
                      (unsigned)t.clock_hz, (unsigned)t.brp, (unsigned)board_can_quanta(t), (unsigned)t.ts1,
                      (unsigned)t.ts2, (unsigned)t.sjw, (unsigned)board_can_bitrate(t),
                      (unsigned)board_can_sample_permille(t), (unsigned)board_can_tolerance_ppm(t));
        assert_int_equal(t.clock_hz % (t.brp * board_can_quanta(t)), 0);
        assert_int_equal(board_can_bitrate(t), 500000u);
        assert_int_equal(board_can_sample_permille(t), 875u);
        assert_true(board_can_tolerance_ppm(t) >= 4500u);
        assert_true(t.sjw <= t.ts2);
    }
    assert_int_equal(board_can_btr(BOARD_CAN_TIMING_HSE), 2u | (19u << 16) | (2u << 20) | (2u << 24));
    const board_can_timing_t old = {.clock_hz = 16000000u, .brp = 2u, .ts1 = 13u, .ts2 = 2u, .sjw = 1u};
    assert_true(board_can_tolerance_ppm(old) < 4500u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ctrl_cmd_never_waits_behind_telemetry),
        cmocka_unit_test(test_a_full_queue_refuses_and_changes_nothing),
        cmocka_unit_test(test_receive_ring),
        cmocka_unit_test(test_bit_timing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
