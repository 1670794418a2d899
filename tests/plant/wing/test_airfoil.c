/* Mean camber lines: NACA 4-digit formula and the FX 60-126 table. */
#include "sf_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "airfoil.h"

static void max_camber(const airfoil_t *af, double *value, double *at)
{
    *value = -1.0;
    for (int i = 0; i <= 2000; i++) {
        const double x = i / 2000.0;
        const double z = airfoil_camber_at(af, x);
        if (z > *value) {
            *value = z;
            *at = x;
        }
    }
}

static void test_naca4(void **state)
{
    (void)state;
    airfoil_t af;
    assert_int_equal(airfoil_naca4(&af, 2412), 0);
    double z, x;
    max_camber(&af, &z, &x);
    assert_double_near(z, 0.02, 1e-9);
    assert_double_near(x, 0.4, 1e-9);
    assert_double_near(airfoil_camber_at(&af, 0.0), 0.0, 1e-15);
    assert_double_near(airfoil_camber_at(&af, 1.0), 0.0, 1e-15);
    assert_int_equal(airfoil_naca4(&af, 12), 0); /* NACA 0012: symmetric */
    max_camber(&af, &z, &x);
    assert_double_near(z, 0.0, 0.0);
    assert_int_equal(airfoil_naca4(&af, 10000), -1);
}

static void test_fx60126_mean_line(void **state)
{
    (void)state;
    airfoil_t af;
    char err[512];
    if (airfoil_load_selig(&af, SF_SOURCE_DIR "/plant/data/fx60126.dat", err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    double z, x;
    max_camber(&af, &z, &x);
    print_message("FX 60-126 max camber %.4f %% at x/c %.3f\n", 100 * z, x);
    /* docs/VALIDATION.md: 3.56 % at x/c 0.565 (quoted to 3 digits); measured
     * 3.564 % at 0.566 with linear interpolation between the table's points. */
    assert_double_near(z, 0.0356, 1e-4);
    assert_double_near(x, 0.565, 0.01);
    assert_double_near(airfoil_camber_at(&af, 0.0), 0.0, 1e-6);
    assert_double_near(airfoil_camber_at(&af, 1.0), 0.0, 1e-6);
}

static void test_flat(void **state)
{
    (void)state;
    airfoil_t af;
    airfoil_flat(&af);
    assert_double_near(airfoil_camber_at(&af, 0.3), 0.0, 0.0);
}

/* Every file that is not a section's coordinates is refused at its line, with why. */
static void test_bad_files_are_refused_at_their_line(void **state)
{
    (void)state;
    static char long_line[400];
    memset(long_line, ' ', sizeof long_line);
    memcpy(long_line, "name\n1.0 0.0", 12);
    strcpy(long_line + 300, "\n");
    static const char nul_line[] = "name\n\0 1.0 0.0\n";
    static const struct {
        const char *text;
        size_t len;
        const char *says;
    } bad[] = {
        {"name\n1.0 0.0\n0.5 abc\n", 0, ":3: expected two numbers"},
        {"name\n1.5 0.0\n", 0, ":2: x/c = 1.5 outside [0, 1]"},
        {"name\n1.0 1e300\n", 0, ":2: z/c = 1e+300 outside [-1, 1]: a section, not a tower"},
        {"name\n1.0 0.0\n0.5 0.05\n0.0 0.0\n0.0 -0.01\n0.0 -0.02\n0.0 0.0\n", 0,
         ": both surfaces span x/c only from 0 to 0"},
        {"name\n1.0 0.0\n0.0 0.0\n1.0 0.0\n", 0, "need at least 3 points on each surface"},
        {long_line, 0, ":2: longer than 255 characters"},
        {nul_line, sizeof nul_line - 1, ":2: a NUL byte: not a text file"},
    };
    const char *path = SF_BUILD_DIR "/test-out/bad-airfoil.dat";
    assert_int_equal(system("mkdir -p " SF_BUILD_DIR "/test-out"), 0);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        FILE *f = fopen(path, "wb");
        assert_non_null(f);
        const size_t len = bad[i].len ? bad[i].len : strlen(bad[i].text);
        assert_int_equal(fwrite(bad[i].text, 1, len, f), len);
        fclose(f);
        airfoil_t af;
        char err[1024] = "";
        if (airfoil_load_selig(&af, path, err, sizeof err) != -1 || strstr(err, bad[i].says) == NULL) {
            fail_msg("case %zu: '%s', want '%s'", i, err, bad[i].says);
        }
    }
    airfoil_t af;
    char err[1024];
    assert_int_equal(airfoil_load_selig(&af, "/dev/zero", err, sizeof err), -1); /* it never ended once */
    assert_string_equal(err, "/dev/zero:0: not a regular file (a pipe, a device or a directory)");
    /* a pipe with a writer that never writes (as a fuzzed config's "file:N" under /proc/self/fd met the
     * fuzzer's symbolizer): refused at once, not read for ever */
    int ends[2];
    assert_int_equal(pipe(ends), 0);
    char pipe_path[64];
    snprintf(pipe_path, sizeof pipe_path, "/proc/self/fd/%d", ends[0]);
    assert_int_equal(airfoil_load_selig(&af, pipe_path, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a regular file"));
    close(ends[0]);
    close(ends[1]);
    assert_int_equal(airfoil_load_selig(&af, SF_SOURCE_DIR "/plant/data", err, sizeof err), -1);
    assert_non_null(strstr(err, "not a regular file"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_naca4),
        cmocka_unit_test(test_fx60126_mean_line),
        cmocka_unit_test(test_flat),
        cmocka_unit_test(test_bad_files_are_refused_at_their_line),
    };
    return cmocka_run_group_tests_name("plant/wing/airfoil", tests, NULL, NULL);
}
