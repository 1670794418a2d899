/*
 * The receiver of authenticated commands (firmware/core/fw_auth): commands
 * signed here with OpenSSL's CMAC (not the firmware's), then replayed,
 * forged, lost, rushed and carried across resets.
 */
#include "sf_test.h"

#include <string.h>

#include "fw_auth.h"
#include "sf_openssl_cmac.h"

static const uint8_t KEY[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
static const uint8_t COMMAND[8] = {0x4c, 0x12, 0x34, 0x56, 0x78, 0x9a, 0xbc, 0xde};
#define COMMAND_ID 0x080u

/* The operator's MAC: OpenSSL's, not the firmware's. */
static uint32_t sign(const uint8_t *key, uint32_t id, const uint8_t data[8], uint32_t freshness)
{
    uint32_t mac = 0;
    assert_int_equal(sf_openssl_command_mac(key, id, data, freshness, &mac), 0);
    return mac;
}

/* The command with freshness `fresh` as the wire carries it, checked at `now`. */
static fw_auth_verdict_t offer(fw_auth_t *a, uint32_t fresh, uint32_t now_us)
{
    return fw_auth_check(a, COMMAND_ID, COMMAND, fresh & 0xffffu, sign(KEY, COMMAND_ID, COMMAND, fresh), now_us);
}

/* A receiver booted from `durable` whose first reservation is written. */
static void booted(fw_auth_t *a, uint32_t durable)
{
    fw_auth_init(a, KEY, durable);
    uint32_t value;
    assert_true(fw_auth_reserve_due(a, &value));
    assert_int_equal(value, durable + FW_AUTH_RESERVE);
    fw_auth_reserve_written(a, value);
    assert_false(fw_auth_reserve_due(a, &value));
}

static void test_layout_is_secoc(void **state)
{
    (void)state;
    uint8_t out[SF_SECOC_DATA_LEN];
    sf_secoc_data(0x081u, COMMAND, 0x01020304u, out);
    static const uint8_t want[] = {0x00, 0x81, 0x4c, 0x12, 0x34, 0x56, 0x78, 0x9a, 0xbc, 0xde, 1, 2, 3, 4};
    assert_memory_equal(out, want, sizeof want);
    const uint8_t tag[16] = {0xde, 0xad, 0xbe, 0xef, 0x11};
    assert_int_equal(sf_secoc_mac(tag), 0xdeadbeefu); /* the first four bytes: SP 800-38B's MSB */
}

static void test_unprovisioned_refuses_everything(void **state)
{
    (void)state;
    fw_auth_t a;
    fw_auth_init(&a, NULL, 0u);
    fw_auth_reserve_written(&a, FW_AUTH_RESERVE);
    for (uint32_t f = 1u; f < 4u; f++) {
        assert_int_equal(offer(&a, f, 10000u * f), FW_AUTH_NO_KEY);
    }
    assert_int_equal(a.freshness, 0u);
}

static void test_fresh_commands_pass_and_replays_do_not(void **state)
{
    (void)state;
    fw_auth_t a;
    fw_auth_init(&a, KEY, 0u);
    assert_int_equal(offer(&a, 1u, 0u), FW_AUTH_STALE); /* nothing before the first reservation is durable */
    uint32_t value;
    assert_true(fw_auth_reserve_due(&a, &value));
    fw_auth_reserve_written(&a, value);
    assert_int_equal(offer(&a, 1u, 0u), FW_AUTH_ACCEPTED);
    assert_int_equal(a.freshness, 1u);
    assert_int_equal(offer(&a, 1u, 5000u), FW_AUTH_STALE); /* the same frame again */
    assert_int_equal(offer(&a, 2u, 10000u), FW_AUTH_ACCEPTED);
    assert_int_equal(offer(&a, 1u, 15000u), FW_AUTH_STALE); /* an older one */
    assert_int_equal(a.counts.stale, 3u);
    assert_int_equal(a.counts.bad_mac, 0u);
    assert_int_equal(a.freshness, 2u);
}

static void test_lost_commands_inside_the_window_resynchronise(void **state)
{
    (void)state;
    fw_auth_t a;
    booted(&a, 100u);
    assert_int_equal(offer(&a, 100u + FW_AUTH_WINDOW + 1u, 0u), FW_AUTH_STALE); /* one past the window */
    assert_int_equal(offer(&a, 100u + FW_AUTH_WINDOW, 0u), FW_AUTH_ACCEPTED);   /* WINDOW - 1 lost */
    assert_int_equal(a.freshness, 100u + FW_AUTH_WINDOW);
    assert_int_equal(offer(&a, a.freshness + 1u, 2000u), FW_AUTH_ACCEPTED);
}

static void test_low_bits_wrap_into_the_next_epoch(void **state)
{
    (void)state;
    fw_auth_t a;
    booted(&a, 0xfff0u);
    for (uint32_t f = 0xfff1u; f <= 0x10010u; f++) { /* the low 16 bits pass 0xffff -> 0 */
        assert_int_equal(offer(&a, f, 1000u * f), FW_AUTH_ACCEPTED);
    }
    assert_int_equal(a.freshness, 0x10010u);
    /* a replay from 65536 commands back rebuilds to a fresh-looking value and fails on its MAC */
    const uint32_t old = a.freshness + 1u - 0x10000u;
    assert_int_equal(fw_auth_check(&a, COMMAND_ID, COMMAND, old & 0xffffu, sign(KEY, COMMAND_ID, COMMAND, old),
                                   UINT32_C(1) << 30),
                     FW_AUTH_BAD_MAC);
}

static void test_forged_macs_change_nothing(void **state)
{
    (void)state;
    fw_auth_t a;
    booted(&a, 0u);
    const uint32_t good = sign(KEY, COMMAND_ID, COMMAND, 1u);
    uint32_t now = 0u;
    for (uint32_t bit = 0u; bit < 32u; bit++, now += FW_AUTH_VERIFY_US) { /* any one bit of the MAC */
        assert_int_equal(fw_auth_check(&a, COMMAND_ID, COMMAND, 1u, good ^ (UINT32_C(1) << bit), now),
                         FW_AUTH_BAD_MAC);
    }
    uint8_t other[8];
    memcpy(other, COMMAND, sizeof other);
    other[7] ^= 1u; /* the same MAC on another command, or from another ID or key */
    assert_int_equal(fw_auth_check(&a, COMMAND_ID, other, 1u, good, now), FW_AUTH_BAD_MAC);
    now += FW_AUTH_VERIFY_US;
    assert_int_equal(fw_auth_check(&a, COMMAND_ID + 1u, COMMAND, 1u, good, now), FW_AUTH_BAD_MAC);
    now += FW_AUTH_VERIFY_US;
    uint8_t wrong_key[16];
    memcpy(wrong_key, KEY, sizeof wrong_key);
    wrong_key[0] ^= 0x80u;
    assert_int_equal(fw_auth_check(&a, COMMAND_ID, COMMAND, 1u, sign(wrong_key, COMMAND_ID, COMMAND, 1u), now),
                     FW_AUTH_BAD_MAC);
    assert_int_equal(a.counts.bad_mac, 35u);
    assert_int_equal(a.freshness, 0u);
    now += FW_AUTH_VERIFY_US;
    assert_int_equal(fw_auth_check(&a, COMMAND_ID, COMMAND, 1u, good, now), FW_AUTH_ACCEPTED);
}

static void test_verifications_are_rate_limited(void **state)
{
    (void)state;
    fw_auth_t a;
    booted(&a, 0u);
    const uint32_t t0 = 0xfffffc00u; /* the limit holds across the microsecond clock's wrap */
    assert_int_equal(fw_auth_check(&a, COMMAND_ID, COMMAND, 1u, 0u, t0), FW_AUTH_BAD_MAC);
    assert_int_equal(offer(&a, 1u, t0 + FW_AUTH_VERIFY_US - 1u), FW_AUTH_LIMITED); /* even a good one */
    assert_int_equal(a.counts.limited, 1u);
    assert_int_equal(offer(&a, 1u, t0 + FW_AUTH_VERIFY_US), FW_AUTH_ACCEPTED);
    assert_int_equal(offer(&a, 1u, t0 + FW_AUTH_VERIFY_US + 1u), FW_AUTH_STALE); /* stale before the limit */
    assert_int_equal(a.counts.limited, 1u);
}

static void test_a_reset_makes_every_recorded_command_stale(void **state)
{
    (void)state;
    fw_auth_t a;
    booted(&a, 0u);
    for (uint32_t f = 1u; f <= 10u; f++) {
        assert_int_equal(offer(&a, f, 1000u * f), FW_AUTH_ACCEPTED);
    }
    uint32_t durable;
    assert_false(fw_auth_reserve_due(&a, &durable));
    durable = a.durable;
    fw_auth_t after; /* the board resets: it boots from what the memory holds */
    booted(&after, durable);
    for (uint32_t f = 1u; f <= 10u; f++) {
        assert_int_equal(offer(&after, f, 1000u * f), FW_AUTH_STALE);
    }
    /* the operator resynchronises from AUTH_STATUS's freshness */
    assert_int_equal(offer(&after, after.freshness + 1u, 20000u), FW_AUTH_ACCEPTED);
}

static void test_the_reservation_is_renewed_before_it_runs_out(void **state)
{
    (void)state;
    fw_auth_t a;
    booted(&a, 0u);
    uint32_t value, now = 0u, f = 0u;
    for (uint32_t n = 0u; n < FW_AUTH_RESERVE / 2u; n++) { /* one command at a time to half-way */
        f += 1u;
        now += FW_AUTH_VERIFY_US;
        assert_int_equal(offer(&a, f, now), FW_AUTH_ACCEPTED);
        assert_int_equal(fw_auth_reserve_due(&a, &value), f > FW_AUTH_RESERVE / 2u);
    }
    f += 1u; /* past half-way: a new reservation is asked */
    now += FW_AUTH_VERIFY_US;
    assert_int_equal(offer(&a, f, now), FW_AUTH_ACCEPTED);
    assert_true(fw_auth_reserve_due(&a, &value));
    assert_int_equal(value, 2u * FW_AUTH_RESERVE);
    /* until it is written, commands go on up to the durable reservation and none past it is taken */
    for (f = a.freshness + 1u; f <= FW_AUTH_RESERVE; f++) {
        now += FW_AUTH_VERIFY_US;
        assert_int_equal(offer(&a, f, now), FW_AUTH_ACCEPTED);
    }
    fw_auth_reserve_written(&a, value + 1u); /* not what was asked: ignored */
    for (uint32_t g = FW_AUTH_RESERVE + 1u; g <= FW_AUTH_RESERVE + FW_AUTH_WINDOW; g++) {
        assert_int_equal(offer(&a, g, now), FW_AUTH_STALE);
    }
    fw_auth_reserve_written(&a, value);
    assert_false(fw_auth_reserve_due(&a, &value));
    assert_int_equal(offer(&a, FW_AUTH_RESERVE + FW_AUTH_WINDOW, now + FW_AUTH_VERIFY_US), FW_AUTH_ACCEPTED);
}

static void test_the_counter_stops_at_its_end(void **state)
{
    (void)state;
    fw_auth_t a;
    fw_auth_init(&a, KEY, UINT32_MAX); /* a corrupt memory reads past the end: taken as the end */
    assert_int_equal(a.freshness, FW_AUTH_FRESHNESS_MAX);
    uint32_t value;
    assert_false(fw_auth_reserve_due(&a, &value));
    assert_int_equal(offer(&a, 0u, 0u), FW_AUTH_STALE);
    fw_auth_init(&a, KEY, FW_AUTH_FRESHNESS_MAX - 100u);
    assert_true(fw_auth_reserve_due(&a, &value));
    assert_int_equal(value, FW_AUTH_FRESHNESS_MAX); /* the last reservation ends at the end */
    fw_auth_reserve_written(&a, value);
    assert_int_equal(offer(&a, FW_AUTH_FRESHNESS_MAX - 99u, 0u), FW_AUTH_ACCEPTED);
    assert_false(fw_auth_reserve_due(&a, &value)); /* nothing past the end to reserve */
    assert_int_equal(offer(&a, FW_AUTH_FRESHNESS_MAX, FW_AUTH_VERIFY_US), FW_AUTH_ACCEPTED);
    assert_int_equal(offer(&a, FW_AUTH_FRESHNESS_MAX + 1u, 2u * FW_AUTH_VERIFY_US), FW_AUTH_STALE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout_is_secoc),
        cmocka_unit_test(test_unprovisioned_refuses_everything),
        cmocka_unit_test(test_fresh_commands_pass_and_replays_do_not),
        cmocka_unit_test(test_lost_commands_inside_the_window_resynchronise),
        cmocka_unit_test(test_low_bits_wrap_into_the_next_epoch),
        cmocka_unit_test(test_forged_macs_change_nothing),
        cmocka_unit_test(test_verifications_are_rate_limited),
        cmocka_unit_test(test_a_reset_makes_every_recorded_command_stale),
        cmocka_unit_test(test_the_reservation_is_renewed_before_it_runs_out),
        cmocka_unit_test(test_the_counter_stops_at_its_end),
    };
    return cmocka_run_group_tests_name("fw_auth", tests, NULL, NULL);
}
