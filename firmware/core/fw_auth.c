#include "fw_auth.h"

#include <stddef.h>

#include "fw_q31.h"

#define FW_AUTH_LOW_MASK ((UINT32_C(1) << FW_AUTH_LOW_BITS) - 1u)

static uint32_t reservation_after(uint32_t value)
{
    return (value > FW_AUTH_FRESHNESS_MAX - FW_AUTH_RESERVE) ? FW_AUTH_FRESHNESS_MAX : value + FW_AUTH_RESERVE;
}

void fw_auth_init(fw_auth_t *self, const uint8_t *key, uint32_t durable)
{
    *self = (fw_auth_t){0};
    self->keyed = key != NULL;
    if (self->keyed) {
        fw_cmac_init(&self->cmac, key);
    }
    self->durable = (durable > FW_AUTH_FRESHNESS_MAX) ? FW_AUTH_FRESHNESS_MAX : durable;
    self->freshness = self->durable; /* every value up to the reservation may have been used before the reset */
    self->asked = reservation_after(self->durable);
}

/* The full value whose low bits are `low`, next above the latest accepted one (64-bit: no wrap). */
static uint64_t rebuilt(uint32_t latest, uint32_t low)
{
    const uint64_t candidate = ((uint64_t)latest & ~(uint64_t)FW_AUTH_LOW_MASK) | (low & FW_AUTH_LOW_MASK);
    return (candidate > latest) ? candidate : candidate + (UINT64_C(1) << FW_AUTH_LOW_BITS);
}

/* The MAC compared over all its bits whatever they hold, so the time does not say how many match. */
static bool mac_matches(uint32_t expected, uint32_t received)
{
    return (expected ^ received) == 0u;
}

fw_auth_verdict_t fw_auth_check(fw_auth_t *self, uint32_t data_id, const uint8_t data[8], uint32_t fresh_low,
                                uint32_t mac, uint32_t now_us)
{
    if (!self->keyed) {
        return FW_AUTH_NO_KEY;
    }
    const uint64_t fresh = rebuilt(self->freshness, fresh_low);
    if (fresh - self->freshness > FW_AUTH_WINDOW || fresh > self->durable) {
        fw_count_u32(&self->counts.stale);
        return FW_AUTH_STALE;
    }
    if (self->verified_once && (now_us - self->last_verify_us) < FW_AUTH_VERIFY_US) {
        fw_count_u32(&self->counts.limited);
        return FW_AUTH_LIMITED;
    }
    self->verified_once = true;
    self->last_verify_us = now_us;
    uint8_t auth_data[SF_SECOC_DATA_LEN];
    uint8_t tag[FW_AES_BLOCK];
    sf_secoc_data(data_id, data, (uint32_t)fresh, auth_data);
    (void)fw_cmac(&self->cmac, auth_data, sizeof auth_data, tag); /* 14 bytes: within FW_CMAC_MAX_LEN */
    if (!mac_matches(sf_secoc_mac(tag), mac)) {
        fw_count_u32(&self->counts.bad_mac);
        return FW_AUTH_BAD_MAC;
    }
    self->freshness = (uint32_t)fresh;
    if (self->asked == self->durable && self->durable - self->freshness < FW_AUTH_RESERVE / 2u) {
        self->asked = reservation_after(self->durable);
    }
    return FW_AUTH_ACCEPTED;
}

bool fw_auth_reserve_due(const fw_auth_t *self, uint32_t *value)
{
    *value = self->asked;
    return self->asked != self->durable;
}

void fw_auth_reserve_written(fw_auth_t *self, uint32_t value)
{
    if (value == self->asked) {
        self->durable = value;
    }
}
