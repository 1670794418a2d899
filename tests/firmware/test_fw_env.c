/*
 * The flutter's envelope (firmware/core/fw_env): the peak of |x| over
 * fixed buckets, latched at each bucket's end, against a direct
 * recomputation from the same samples; length changes mid-bucket.
 */
#include "sf_test.h"

#include <stdlib.h>

#include "fw_env.h"

/* The peak of |x| over samples [from, to) of a sequence, recomputed directly. */
static uint32_t peak_of(const uint32_t *m, int from, int to)
{
    uint32_t peak = 0u;
    for (int i = from; i < to; i++) {
        peak = (m[i] > peak) ? m[i] : peak;
    }
    return peak;
}

static void test_buckets_latch_their_peaks(void **state)
{
    (void)state;
    enum { N = 1000 };
    static uint32_t m[N];
    srand(7);
    for (int i = 0; i < N; i++) {
        m[i] = (uint32_t)rand() % 100000u;
    }
    m[3] = UINT32_C(1) << 31; /* INT32_MIN's magnitude fits */
    const uint16_t lengths[] = {1u, 2u, 27u, 54u, 999u};
    for (size_t l = 0; l < 5; l++) {
        fw_env_t env;
        fw_env_init(&env, lengths[l]);
        int completed = 0;
        for (int i = 0; i < N; i++) {
            const bool ended = fw_env_step(&env, m[i]);
            const bool expected = (i + 1) % lengths[l] == 0;
            assert_int_equal(ended, expected);
            if (ended) {
                completed++;
                assert_int_equal(env.last_q8, peak_of(m, i + 1 - lengths[l], i + 1));
                assert_int_equal(env.filling_q8, 0u);
            }
            /* the envelope: the bucket filling and the last one */
            const int start = (i + 1) - (i + 1) % lengths[l] - (completed > 0 ? lengths[l] : 0);
            assert_int_equal(fw_env_peak_q8(&env), peak_of(m, start, i + 1));
        }
        assert_int_equal(completed, N / lengths[l]);
    }
}

static void test_length_changes_mid_bucket(void **state)
{
    (void)state;
    fw_env_t env;
    fw_env_init(&env, 0u); /* taken as 1 */
    assert_int_equal(env.length, 1u);
    assert_true(fw_env_step(&env, 5u));
    fw_env_set_length(&env, 10u);
    for (int i = 0; i < 3; i++) {
        assert_false(fw_env_step(&env, 7u)); /* a new bucket, counted against the new length */
    }
    fw_env_set_length(&env, 2u); /* it already holds 3: it completes at the next sample */
    assert_true(fw_env_step(&env, 9u));
    assert_int_equal(env.last_q8, 9u); /* the peaks are kept across the change */
    assert_true(!fw_env_step(&env, 4u) && fw_env_step(&env, 3u));
    assert_int_equal(env.last_q8, 4u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_buckets_latch_their_peaks),
        cmocka_unit_test(test_length_changes_mid_bucket),
    };
    return cmocka_run_group_tests_name("fw_env", tests, NULL, NULL);
}
