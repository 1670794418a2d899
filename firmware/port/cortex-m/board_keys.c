/*
 * The board's key and freshness reservation (fw_port_key, fw_port_fresh_*)
 * for both Cortex-M transports.
 *
 * The key lives in the provisioning record: 32 bytes at the start of the
 * last flash sector (0x080E0000, sector 11, which nothing else uses), erased
 * (all 0xFF) in every build, so a board flashed from the tree is
 * unprovisioned and refuses every command.  firmware/tools/provision writes
 * a key file's key into a copy of the ELF (or of its binary image, for a
 * debug probe) before it is flashed; no key is in the source or the build.
 *
 * The reservation is kept in RAM that the start-up code does not clear
 * (.noinit), as the value and its complement: it survives a watchdog or
 * software reset, not a power cycle.  After a power cycle the board starts
 * from the provisioning record's reservation, so a command recorded since
 * the board was provisioned can be replayed once after a power cycle,
 * until the operator's next command moves past it.  Writing the
 * reservation to flash (a word log in the sector's free part, one word per
 * 2048 commands) closes that; it is not done yet because QEMU's STM32F405
 * does not model the flash interface, so it could not be tested here
 * (firmware/README.md, "Threat model").
 */
#include <stdint.h>

#include "fw_port.h"

#define BOARD_PROVISION_MAGIC 0x314b4653u /* "SFK1" */

typedef struct {
    uint32_t magic;
    uint8_t key[16];
    uint32_t reserved;  /* the freshness reservation at provisioning */
    uint32_t check;     /* ~(magic ^ the key's four words ^ reserved): a half-written record is refused */
    uint32_t spare;
} board_provision_t;

_Static_assert(sizeof(board_provision_t) == 32u, "the provisioning tool writes 32 bytes");

__attribute__((section(".sf_provision"), used)) const board_provision_t board_provision = {
    .magic = 0xffffffffu,
    .key = {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff},
    .reserved = 0xffffffffu,
    .check = 0xffffffffu,
    .spare = 0xffffffffu,
};

__attribute__((section(".noinit"))) static uint32_t g_reservation[2]; /* value, ~value */

static uint32_t word(const uint8_t *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

/* Every read of the record goes through a volatile pointer: the build's erased initialiser is not what
 * the flash holds once provisioned, and the compiler would fold a plain read of a const to it. */
static bool provisioned(void)
{
    const volatile board_provision_t *p = &board_provision;
    const uint8_t *k = (const uint8_t *)p->key;
    const uint32_t sum = p->magic ^ word(&k[0]) ^ word(&k[4]) ^ word(&k[8]) ^ word(&k[12]) ^ p->reserved;
    return p->magic == BOARD_PROVISION_MAGIC && p->check == ~sum;
}

bool fw_port_key(uint8_t key[16])
{
    if (!provisioned()) {
        return false;
    }
    const volatile board_provision_t *p = &board_provision;
    for (uint32_t i = 0u; i < 16u; i++) {
        key[i] = p->key[i];
    }
    return true;
}

uint32_t fw_port_fresh_load(void)
{
    const volatile board_provision_t *p = &board_provision;
    const uint32_t at_provisioning = provisioned() ? p->reserved : 0u;
    const bool kept = g_reservation[0] == ~g_reservation[1];
    return (kept && g_reservation[0] > at_provisioning) ? g_reservation[0] : at_provisioning;
}

bool fw_port_fresh_store(uint32_t value)
{
    g_reservation[0] = value;
    g_reservation[1] = ~value;
    return true;
}
