/* CRC-8/SAE-J1850: the published check vectors (AUTOSAR SWS CRC Library). */
#include "sf_test.h"

#include <string.h>

#include "sf_crc8.h"

static void test_autosar_vectors(void **state)
{
    (void)state;
    static const struct {
        uint8_t data[9];
        size_t len;
        uint8_t crc;
    } vectors[] = {
        {{0x00, 0x00, 0x00, 0x00}, 4, 0x59},
        {{0xF2, 0x01, 0x83}, 3, 0x37},
        {{0x0F, 0xAA, 0x00, 0x55}, 4, 0x79},
        {{0x00, 0xFF, 0x55, 0x11}, 4, 0xB8},
        {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 9, 0xCB},
        {{0x92, 0x6B, 0x55}, 3, 0x8C},
        {{0xFF, 0xFF, 0xFF, 0xFF}, 4, 0x74},
    };
    for (size_t i = 0; i < sizeof vectors / sizeof vectors[0]; i++) {
        assert_int_equal(sf_crc8(vectors[i].data, vectors[i].len), vectors[i].crc);
    }
}

static void test_check_string(void **state)
{
    (void)state;
    const char *check = "123456789";
    assert_int_equal(sf_crc8((const uint8_t *)check, strlen(check)), 0x4B);
}

static void test_incremental_equals_one_shot(void **state)
{
    (void)state;
    const uint8_t data[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
    for (size_t split = 0; split <= sizeof data; split++) {
        uint8_t crc = sf_crc8_update(SF_CRC8_INIT, data, split);
        crc = sf_crc8_update(crc, data + split, sizeof data - split);
        assert_int_equal(sf_crc8_final(crc), 0xCB);
    }
}

static void test_every_single_bit_error_detected(void **state)
{
    (void)state;
    uint8_t data[8] = {0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE, 0xF0};
    const uint8_t good = sf_crc8(data, sizeof data);
    for (unsigned bit = 0; bit < 64u; bit++) {
        data[bit / 8u] ^= (uint8_t)(1u << (bit % 8u));
        assert_int_not_equal(sf_crc8(data, sizeof data), good);
        data[bit / 8u] ^= (uint8_t)(1u << (bit % 8u));
    }
}

/* The table against the definition: each entry is its index through 8 MSB-first shifts by 0x1D. */
static void test_table_matches_the_bitwise_definition(void **state)
{
    (void)state;
    for (unsigned i = 0; i < 256u; i++) {
        unsigned crc = i;
        for (unsigned bit = 0; bit < 8u; bit++) {
            crc = (crc & 0x80u) ? ((crc << 1) ^ 0x1Du) & 0xFFu : (crc << 1) & 0xFFu;
        }
        assert_int_equal(sf_crc8_table[i], crc);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_autosar_vectors),
        cmocka_unit_test(test_check_string),
        cmocka_unit_test(test_incremental_equals_one_shot),
        cmocka_unit_test(test_every_single_bit_error_detected),
        cmocka_unit_test(test_table_matches_the_bitwise_definition),
    };
    return cmocka_run_group_tests_name("common/crc8", tests, NULL, NULL);
}
