/*
 * hil-jitter [PERIOD_US] [N]: how late a sleeper wakes on this machine: N
 * periods (3692 us, the wing's step, 3000) of an absolute-time sleep and 1 ms
 * of work, the lateness of every wake-up.  make bench runs it inside the UML
 * guest, where the HIL's real-time plant lives (hil/README.md): the floor
 * under the plant's own deadline figures.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static int64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

static int by_value(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    const long period_us = (argc > 1) ? strtol(argv[1], NULL, 10) : 3692;
    const long n = (argc > 2) ? strtol(argv[2], NULL, 10) : 3000;
    if (period_us < 100 || n < 10 || n > 1000000) {
        fprintf(stderr, "usage: hil-jitter [PERIOD_US >= 100] [N in 10..1e6]\n");
        return 2;
    }
    int64_t *late = malloc((size_t)n * sizeof *late);
    if (late == NULL) {
        return 1;
    }
    int64_t next = now_ns();
    volatile double sink = 0.0;
    long quarter = 0;
    for (long k = 0; k < n; k++) {
        next += period_us * 1000;
        const struct timespec ts = {.tv_sec = (time_t)(next / 1000000000), .tv_nsec = (long)(next % 1000000000)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        }
        late[k] = now_ns() - next;
        quarter += late[k] > period_us * 250;
        for (const int64_t until = now_ns() + 1000000; now_ns() < until;) {
            sink += 1.0; /* 1 ms of work, as a plant step */
        }
    }
    qsort(late, (size_t)n, sizeof *late, by_value);
    const long mid = n / 2, p99 = (n * 99) / 100;
    printf("wakeup_late_median_us=%.0f wakeup_late_p99_us=%.0f wakeup_late_max_us=%.0f wakeups_late_over_quarter_period=%ld/%ld\n",
           1e-3 * (double)late[mid], 1e-3 * (double)late[p99], 1e-3 * (double)late[n - 1], quarter, n);
    free(late);
    return 0;
}
