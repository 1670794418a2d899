/*
 * spectrum (FFTW, Hann window): a sinusoid on a bin reads its amplitude and
 * frequency; two of them are told apart; the mean does not leak in.  And
 * wingsim fft on a history written here finds the same.
 */
#include "sf_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spectrum.h"

#define N 2000
#define DT 0.003692

static void test_a_sinusoid_reads_its_amplitude(void **state)
{
    (void)state;
    spectrum_t s;
    assert_int_equal(spectrum_init(&s, N), 0);
    static double x[N], mod[N / 2 + 1];
    const double df = 1.0 / (N * DT), f1 = 36 * df, f2 = 107 * df; /* 4.875 and 14.49 Hz, on bins */
    for (int k = 0; k < N; k++) {
        x[k] = 0.7 + 0.3 * sin(2 * M_PI * f1 * k * DT) + 0.02 * cos(2 * M_PI * f2 * k * DT);
    }
    const size_t peak = spectrum_moduli(&s, x, mod);
    print_message("spectrum: peak %.6f at bin %zu; second %.6f; at 0 Hz %.2e\n", mod[peak], peak, mod[107], mod[0]);
    assert_int_equal(peak, 36);
    assert_double_near(mod[36], 0.3, 1e-3);   /* Hann on a bin: the amplitude, to the window's end effects */
    assert_double_near(mod[107], 0.02, 1e-4);
    assert_true(mod[0] < 1e-3);               /* the mean is removed */
    assert_true(mod[72] < 1e-4);              /* far from both lines: nothing */
    spectrum_free(&s);
}

static void test_wingsim_fft_on_a_history(void **state)
{
    (void)state;
    assert_int_equal(system("mkdir -p " SF_BUILD_DIR "/test-out/spectrum"), 0);
    const char *path = SF_BUILD_DIR "/test-out/spectrum/history.csv";
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "step,t_s,y1,y2,V\n");
    const double df = 1.0 / (N * DT);
    for (int k = 0; k < 3000; k++) {
        const double t = k * DT, a = (k < 1000) ? 0.0 : 0.5;
        fprintf(f, "%d,%.6f,%.9e,%.9e,0\n", k, t, 0.1 * sin(2 * M_PI * 10 * df * t), a * sin(2 * M_PI * 36 * df * t));
    }
    fclose(f);
    FILE *p = popen(SF_BUILD_DIR "/wingsim fft " SF_BUILD_DIR "/test-out/spectrum/history.csv --from 1000 --to 3000 "
                    "2>/dev/null", "r");
    assert_non_null(p);
    char line[256];
    assert_non_null(fgets(line, sizeof line, p));
    assert_string_equal(line, "frequency_hz,modulus1,modulus2\n");
    double best2 = 0.0, at = 0.0, m1_at_10 = 0.0;
    int rows = 0;
    while (fgets(line, sizeof line, p) != NULL) {
        double fr, m1, m2;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf", &fr, &m1, &m2), 3);
        if (m2 > best2) {
            best2 = m2;
            at = fr;
        }
        if (rows == 10) {
            m1_at_10 = m1;
        }
        rows++;
    }
    assert_int_equal(pclose(p), 0);
    assert_double_near(best2, 0.5, 2e-3);
    assert_double_near(at, 36 * df, 1e-3);
    assert_double_near(m1_at_10, 0.1, 1e-3);
    /* a window past the history's end is refused */
    assert_int_not_equal(system(SF_BUILD_DIR "/wingsim fft " SF_BUILD_DIR "/test-out/spectrum/history.csv --from 2000 "
                                "--to 4000 >/dev/null 2>&1"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_sinusoid_reads_its_amplitude),
        cmocka_unit_test(test_wingsim_fft_on_a_history),
    };
    return cmocka_run_group_tests_name("plant/analysis/spectrum", tests, NULL, NULL);
}
