/* Strict line reading: lines as written, and every way a file can fail to be text said at its line. */
#include "sf_test.h"

#include <string.h>

#include "sf_lines.h"

static char g_err[256];

/* Every line of text read with a buffer of `size`; the lines joined by '|' into out; the last status. */
static int read_all(const char *text, size_t len, size_t size, unsigned long long max_bytes, char *out, size_t n)
{
    FILE *f = fmemopen((void *)text, len, "r");
    assert_non_null(f);
    sf_lines_t r;
    sf_lines_init(&r, f, "t.txt", max_bytes);
    char buf[64];
    assert_true(size <= sizeof buf);
    out[0] = '\0';
    int st = 0;
    for (int guard = 0; guard < 100 && (st = sf_lines_next(&r, buf, size, g_err, sizeof g_err)) == 1; guard++) {
        strncat(out, buf, n - strlen(out) - 1);
        strncat(out, "|", n - strlen(out) - 1);
    }
    fclose(f);
    return st;
}

static void test_reads_lines_as_written(void **state)
{
    (void)state;
    char out[256];
    assert_int_equal(read_all("a b\r\n\nlast", 10, 16, 0, out, sizeof out), 0);
    assert_string_equal(out, "a b||last|");
    assert_int_equal(read_all("", 0, 16, 0, out, sizeof out), 0);
    assert_string_equal(out, "");
    /* exactly the buffer: size - 1 characters, with or without the CR */
    assert_int_equal(read_all("abcdefg\nabcdefg\r\n", 17, 8, 0, out, sizeof out), 0);
    assert_string_equal(out, "abcdefg|abcdefg|");
}

static void test_every_non_text_is_an_error_at_its_line(void **state)
{
    (void)state;
    char out[256];
    assert_int_equal(read_all("ok\nabcdefgh\n", 12, 8, 0, out, sizeof out), -1);
    assert_string_equal(g_err, "t.txt:2: longer than 7 characters");
    assert_string_equal(out, "ok|"); /* the long line is not split into two */
    assert_int_equal(read_all("ok\nab\0cd\n", 9, 16, 0, out, sizeof out), -1);
    assert_string_equal(g_err, "t.txt:2: a NUL byte: not a text file");
    assert_int_equal(read_all("1\n2\n3\n4\n", 8, 16, 5, out, sizeof out), -1);
    assert_string_equal(g_err, "t.txt: larger than 5 bytes");
    assert_int_equal(read_all("1\n2\n3\n4\n", 8, 16, 8, out, sizeof out), 0);
}

static void test_devices_and_directories_end(void **state)
{
    (void)state;
    char buf[64];
    sf_lines_t r;
    FILE *zero = fopen("/dev/zero", "r");
    assert_non_null(zero);
    sf_lines_init(&r, zero, "/dev/zero", 0);
    assert_int_equal(sf_lines_next(&r, buf, sizeof buf, g_err, sizeof g_err), -1);
    assert_string_equal(g_err, "/dev/zero:1: a NUL byte: not a text file");
    fclose(zero);
    FILE *dir = fopen(SF_SOURCE_DIR "/common", "r");
    assert_non_null(dir);
    sf_lines_init(&r, dir, "common", 0);
    assert_int_equal(sf_lines_next(&r, buf, sizeof buf, g_err, sizeof g_err), -1);
    assert_string_equal(g_err, "common:1: cannot be read: Is a directory");
    fclose(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reads_lines_as_written),
        cmocka_unit_test(test_every_non_text_is_an_error_at_its_line),
        cmocka_unit_test(test_devices_and_directories_end),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
