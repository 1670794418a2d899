/*
 * Key files and counter files (common/sf_keystore): what is refused, and
 * why, for a key anyone may read, a line of the wrong length or with a
 * character that is not a hex digit, a directory; counters that are not one
 * integer; new keys that would overwrite a file.
 */
#include "sf_test.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sf_keystore.h"

#define DIR SF_BUILD_DIR "/test-out/keystore"

static void write_file(const char *path, const char *text, mode_t mode)
{
    (void)unlink(path);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(chmod(path, mode), 0);
}

static int read_key(const char *text, mode_t mode, uint8_t key[16], char *err, size_t n)
{
    write_file(DIR "/k", text, mode);
    return sf_keystore_read_key(DIR "/k", key, err, n);
}

static void test_a_key_file_is_32_hex_digits_no_one_else_may_read(void **state)
{
    (void)state;
    assert_int_equal(system("mkdir -p " DIR), 0);
    uint8_t key[16];
    char err[512];
    assert_int_equal(read_key("000102030405060708090A0b0c0d0e0f\n", 0600, key, err, sizeof err), 0);
    for (int i = 0; i < 16; i++) {
        assert_int_equal(key[i], i);
    }
    assert_int_equal(read_key("000102030405060708090a0b0c0d0e0f", 0400, key, err, sizeof err), 0); /* no newline */
    static const struct {
        const char *text;
        mode_t mode;
        const char *why;
    } bad[] = {
        {"000102030405060708090a0b0c0d0e0f\n", 0644, "open to others (mode 644)"},
        {"000102030405060708090a0b0c0d0e0f\n", 0640, "open to others (mode 640)"},
        {"000102030405060708090a0b0c0d0e\n", 0600, "this one has 31 bytes"},
        {"000102030405060708090a0b0c0d0e0f0\n", 0600, "this one has 34 bytes"},
        {"000102030405060708090a0b0c0d0e0f\n\n", 0600, "this one has 34 bytes"},
        {"00010203040506070809 a0b0c0d0e0f\n", 0600, "not a hex digit at column 21"},
        {"0001020304050607080g0a0b0c0d0e0f\n", 0600, "not a hex digit at column 20"},
        {"", 0600, "this one has 0 bytes"},
        {"000102030405060708090a0b0c0d0e0f000102030405060708090a0b0c0d0e0f00\n", 0600, "more than 64 bytes"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        assert_int_equal(read_key(bad[i].text, bad[i].mode, key, err, sizeof err), -1);
        if (strstr(err, bad[i].why) == NULL) {
            fail_msg("case %zu: '%s' does not say '%s'", i, err, bad[i].why);
        }
        assert_non_null(strstr(err, DIR "/k")); /* the message names the file */
    }
    assert_int_equal(sf_keystore_read_key(DIR, key, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a regular file"));
    assert_int_equal(sf_keystore_read_key(DIR "/none", key, err, sizeof err), -1);
    assert_non_null(strstr(err, "No such file"));
}

static void test_counters_are_one_integer_and_replaced_whole(void **state)
{
    (void)state;
    assert_int_equal(system("mkdir -p " DIR), 0);
    char err[512];
    uint32_t v = 7;
    (void)unlink(DIR "/c");
    assert_int_equal(sf_keystore_read_counter(DIR "/c", &v, err, sizeof err), 0); /* a new counter */
    assert_int_equal(v, 0);
    assert_int_equal(sf_keystore_write_counter(DIR "/c", 4294967295u, err, sizeof err), 0);
    assert_int_equal(sf_keystore_read_counter(DIR "/c", &v, err, sizeof err), 0);
    assert_int_equal(v, 4294967295u);
    assert_int_equal(access(DIR "/c.tmp", F_OK), -1); /* no temporary left behind */
    static const char *const bad[] = {"", "\n", "12", "12\n13\n", "-1\n", "4294967296\n", "12a\n", " 12\n",
                                      "99999999999999999999\n"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        write_file(DIR "/c", bad[i], 0600);
        err[0] = '\0';
        v = 5;
        assert_int_equal(sf_keystore_read_counter(DIR "/c", &v, err, sizeof err), -1);
        assert_non_null(strstr(err, "one integer"));
        assert_int_equal(v, 5);
    }
    assert_int_equal(sf_keystore_write_counter(DIR "/no/such/dir/c", 1u, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot write"));
}

static void test_a_new_key_is_private_and_never_overwrites(void **state)
{
    (void)state;
    assert_int_equal(system("mkdir -p " DIR), 0);
    char err[512];
    (void)unlink(DIR "/new");
    assert_int_equal(sf_keystore_new_key(DIR "/new", err, sizeof err), 0);
    struct stat st;
    assert_int_equal(stat(DIR "/new", &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);
    uint8_t a[16], b[16];
    assert_int_equal(sf_keystore_read_key(DIR "/new", a, err, sizeof err), 0);
    assert_int_equal(sf_keystore_new_key(DIR "/new", err, sizeof err), -1);
    assert_non_null(strstr(err, "File exists"));
    assert_int_equal(sf_keystore_read_key(DIR "/new", b, err, sizeof err), 0);
    assert_memory_equal(a, b, 16); /* the first key is still there */
    (void)unlink(DIR "/new2");
    assert_int_equal(sf_keystore_new_key(DIR "/new2", err, sizeof err), 0);
    assert_int_equal(sf_keystore_read_key(DIR "/new2", b, err, sizeof err), 0);
    assert_memory_not_equal(a, b, 16); /* 2^-128 to fail by chance */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_key_file_is_32_hex_digits_no_one_else_may_read),
        cmocka_unit_test(test_counters_are_one_integer_and_replaced_whole),
        cmocka_unit_test(test_a_new_key_is_private_and_never_overwrites),
    };
    return cmocka_run_group_tests_name("common/keystore", tests, NULL, NULL);
}
