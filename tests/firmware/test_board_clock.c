/*
 * The board's microsecond clock (firmware/port/cortex-m/board_clock.h)
 * across SysTick reloads: a model of the counter and its exception, read at
 * every interleaving the hardware allows (the reload between the two reads,
 * the handler late by up to half a millisecond), never goes backwards and
 * is never more than one tick off the true time; the cycle count read the
 * same way is the true tick.  The review found the old
 * reading (no pending bit) stepping back by a millisecond at a reload.
 */
#include "sf_test.h"

#include "board_clock.h"

#define RELOAD 143999u   /* 144 MHz, 1 ms */
#define TICKS_PER_US 144u

/* The old reading, for contrast: the pending bit ignored. */
static uint32_t naive_us(uint32_t ms, uint32_t cvr)
{
    return ms * 1000u + (RELOAD - cvr) / TICKS_PER_US;
}

static void test_monotonic_across_reloads(void **state)
{
    (void)state;
    uint32_t last = 0u, last_naive = 0u;
    int naive_backwards = 0;
    /* the true time in ticks; ms_isr lags the reloads by `lag` ticks (the handler runs late) */
    /* up to half a millisecond late (board_clock.h); no critical section of the port lasts a microsecond */
    const uint32_t lags[] = {0u, 1u, 50u, 1000u, RELOAD / 2u};
    for (size_t l = 0; l < sizeof lags / sizeof lags[0]; l++) {
        last = 0u;
        last_naive = 0u;
        for (uint64_t tick = 0; tick < 5u * (RELOAD + 1u); tick += 97u) {
            const uint64_t reloads = tick / (RELOAD + 1u);          /* reloads so far */
            const uint32_t cvr = RELOAD - (uint32_t)(tick % (RELOAD + 1u));
            const uint64_t since_reload = tick % (RELOAD + 1u);
            /* the handler for the latest reload has run once `lag` ticks have passed */
            const bool handled = since_reload >= lags[l];
            const uint32_t ms = (uint32_t)(handled ? reloads : (reloads > 0 ? reloads - 1u : 0u));
            const bool pending = !handled && reloads > 0;
            const uint32_t now = board_clock_us(ms, cvr, pending, RELOAD, TICKS_PER_US);
            const uint32_t truth = (uint32_t)(tick / TICKS_PER_US);
            /* the cycle counter (FW_PERF) reads the true tick exactly, from the same three reads */
            assert_int_equal(board_clock_cycles(ms, cvr, pending, RELOAD), (uint32_t)tick);
            assert_true(now >= last);
            assert_true(now <= truth + 1u && now + 1u >= truth);
            last = now;
            const uint32_t naive = naive_us(ms, cvr);
            naive_backwards += naive < last_naive;
            last_naive = naive;
        }
    }
    print_message("board clock: the old reading went back %d times over the same reads; the new one never\n",
                  naive_backwards);
    assert_true(naive_backwards > 0); /* the model does reach the case the fix is for */
}

static void test_the_32_bit_wrap_is_modular(void **state)
{
    (void)state;
    /* 2^32 us = 4294967.296 ms: across it the difference of two readings stays right */
    const uint32_t ms = 4294967u;
    const uint32_t before = board_clock_us(ms, RELOAD, false, RELOAD, TICKS_PER_US);
    const uint32_t after = board_clock_us(ms + 1u, RELOAD - 144u * 10u, false, RELOAD, TICKS_PER_US);
    assert_int_equal(after - before, 1010u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_monotonic_across_reloads),
        cmocka_unit_test(test_the_32_bit_wrap_is_modular),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
