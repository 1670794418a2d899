/*
 * The plant computes the same numbers inside the User-mode Linux guest as
 * on the host (hil/uml-run).  Only SSE state survives a context switch in
 * the guest, so OpenBLAS's AVX2 kernels give wrong answers there unless
 * uml-run pins them (OPENBLAS_CORETYPE); measured without the pin: mode
 * coordinates 7.7 % off after 10 steps of the paper's wing.  Here: 10 steps
 * of `wingsim run` on plant/configs/hale.ini on the host and in the guest,
 * every modal coordinate within 1e-6 relative (measured 1e-9: the guest
 * runs the portable Biot-Savart kernel, the host a vector one).
 */
#include "sf_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define OUT SF_BUILD_DIR "/test-out/uml-numbers"

/* The modal coordinates of every row of a history (3 modes), into q[rows][3]; the row count. */
static int read_history(const char *path, double q[][3], int max_rows)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, f));
    int rows = 0;
    while (rows < max_rows && fgets(line, sizeof line, f) != NULL) {
        long step;
        double t;
        assert_int_equal(sscanf(line, "%ld,%lf,%lf,%lf,%lf", &step, &t, &q[rows][0], &q[rows][1], &q[rows][2]), 5);
        rows++;
    }
    fclose(f);
    return rows;
}

static void test_guest_equals_host(void **state)
{
    (void)state;
    const char *run = SF_BUILD_DIR "/wingsim run " SF_SOURCE_DIR "/plant/configs/hale.ini --speed 65 --steps 10";
    char cmd[2048];
    assert_int_equal(system("rm -rf " OUT " && mkdir -p " OUT), 0);
    snprintf(cmd, sizeof cmd, "%s --out " OUT "/host > /dev/null 2>&1", run);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "cd " SF_SOURCE_DIR " && hil/uml-run %s --out " OUT "/guest > " OUT "/guest.log 2>&1", run);
    assert_int_equal(system(cmd), 0);
    static double host[16][3], guest[16][3];
    const int n_host = read_history(OUT "/host/history.csv", host, 16);
    const int n_guest = read_history(OUT "/guest/history.csv", guest, 16);
    assert_int_equal(n_host, 11);
    assert_int_equal(n_guest, 11);
    double worst = 0.0;
    for (int r = 1; r < n_host; r++) {
        for (int j = 0; j < 3; j++) {
            worst = fmax(worst, fabs(guest[r][j] - host[r][j]) / fmax(1e-12, fabs(host[r][j])));
        }
    }
    print_message("uml: 10 steps of the paper's wing, guest against host: worst relative difference %.2e\n", worst);
    assert_true(worst <= 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_guest_equals_host),
    };
    return cmocka_run_group_tests_name("hil/uml numbers", tests, NULL, NULL);
}
