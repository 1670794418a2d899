/*
 * The UART driver's byte queues (firmware/port/cortex-m/byte_ring): order,
 * capacity, all-or-nothing messages and the wrap of the indices.
 */
#include "sf_test.h"

#include <string.h>

#include "byte_ring.h"

static void test_order_capacity_and_wrap(void **state)
{
    (void)state;
    byte_ring_t r;
    memset(&r, 0, sizeof r);
    uint8_t out;
    assert_false(byte_ring_pop(&r, &out));
    for (uint32_t round = 0; round < 5u; round++) { /* five rounds: the indices wrap four times */
        for (uint32_t k = 0; k < BYTE_RING_LEN - 1u; k++) {
            assert_true(byte_ring_push(&r, (uint8_t)(round * 7 + k)));
        }
        assert_int_equal(byte_ring_used(&r), BYTE_RING_LEN - 1u);
        assert_false(byte_ring_push(&r, 0xEE));
        for (uint32_t k = 0; k < BYTE_RING_LEN - 1u; k++) {
            assert_true(byte_ring_pop(&r, &out));
            assert_int_equal(out, (uint8_t)(round * 7 + k));
        }
        assert_false(byte_ring_pop(&r, &out));
        assert_int_equal(byte_ring_used(&r), 0);
    }
}

/* A message goes in whole or not at all: a half-sent SLCAN line would corrupt the next. */
static void test_messages_are_all_or_nothing(void **state)
{
    (void)state;
    byte_ring_t r;
    memset(&r, 0, sizeof r);
    uint8_t line[22];
    for (uint8_t i = 0; i < sizeof line; i++) {
        line[i] = (uint8_t)('A' + i);
    }
    const uint32_t fit = (BYTE_RING_LEN - 1u) / sizeof line;
    uint8_t out;
    assert_true(byte_ring_push(&r, 'x')); /* start off the ring's origin, so the copy wraps */
    assert_true(byte_ring_pop(&r, &out));
    for (uint32_t k = 0; k < fit; k++) {
        assert_true(byte_ring_push_all(&r, line, sizeof line));
    }
    const byte_ring_t before = r;
    assert_false(byte_ring_push_all(&r, line, sizeof line));
    assert_memory_equal(&r, &before, sizeof r);
    const uint32_t room = BYTE_RING_LEN - 1u - byte_ring_used(&r);
    assert_true(byte_ring_push_all(&r, line, room)); /* exactly the room left fits */
    assert_false(byte_ring_push_all(&r, line, 1u));
    for (uint32_t k = 0; k < fit; k++) {
        for (uint8_t i = 0; i < sizeof line; i++) {
            assert_true(byte_ring_pop(&r, &out));
            assert_int_equal(out, line[i]);
        }
    }
    for (uint32_t i = 0; i < room; i++) {
        assert_true(byte_ring_pop(&r, &out));
        assert_int_equal(out, line[i]);
    }
    assert_false(byte_ring_pop(&r, &out));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_capacity_and_wrap),
        cmocka_unit_test(test_messages_are_all_or_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
