#include "disturbance.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int sim_disturbance_add(sim_disturbance_t *d, const char *text, size_t modes, char *err, size_t err_size)
{
    if (d->n == SIM_MAX_KICKS) {
        snprintf(err, err_size, "at most %d disturbances", SIM_MAX_KICKS);
        return -1;
    }
    char *end;
    errno = 0;
    const long step = strtol(text, &end, 10);
    long mode = 0;
    double amp = (double)NAN;
    if (end != text && *end == ':') {
        const char *at = end + 1;
        mode = strtol(at, &end, 10);
        if (end != at && *end == ':') {
            at = end + 1;
            amp = strtod(at, &end);
            amp = (end != at) ? amp : (double)NAN;
        }
    }
    if (*end != '\0' || errno != 0 || step < 1 || mode < 1 || (size_t)mode > modes || !isfinite(amp)) {
        snprintf(err, err_size, "'%s': want STEP:MODE:AMP, STEP >= 1, 1 <= MODE <= %zu, AMP a number", text, modes);
        return -1;
    }
    d->kicks[d->n++] = (sim_kick_t){.step = step, .mode = (size_t)(mode - 1), .amp = amp};
    return 0;
}

int sim_disturbance_apply(const sim_disturbance_t *d, ae_t *ae, long step)
{
    for (size_t i = 0; i < d->n; i++) {
        if (d->kicks[i].step == step && ae_disturb(ae, d->kicks[i].mode, d->kicks[i].amp) != 0) {
            return -1;
        }
    }
    return 0;
}
