/*
 * libFuzzer target for the wing configuration reader (`make check`),
 * seeded with the shipped configs: any bytes as a config file.
 *
 * Invariants: no undefined behaviour or out-of-bounds access (ASan, UBSan);
 * a refusal names the file first; and a config that is accepted has no line
 * past libinih's buffer (199 characters) and no NUL byte - the reader must
 * refuse such a file rather than hand libinih the pieces, where a long
 * comment's tail once became a setting.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "wing_config.h"

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size);

static void check(int ok)
{
    if (!ok) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size)
{
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("fuzz.ini", 0);
        check(fd >= 0);
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    check(ftruncate(fd, 0) == 0 && pwrite(fd, in, size, 0) == (ssize_t)size);
    static wing_config_t cfg;
    char err[4096];
    if (wing_config_load(path, &cfg, err, sizeof err) != 0) {
        check(strncmp(err, path, strlen(path)) == 0);
        return 0;
    }
    size_t run = 0;
    for (size_t i = 0; i < size; i++) {
        check(in[i] != '\0');
        run = (in[i] == '\n') ? 0 : run + 1;
        check(run <= 199 + 1); /* 199 characters and the CR of a CRLF line */
    }
    check(cfg.semi_span_m >= 0.05 && cfg.root_chord_m >= 0.005 && cfg.chordwise_panels >= 1 &&
          cfg.wake_chords >= 1.0);
    return 0;
}
