#include "spectrum.h"

#include <math.h>

int spectrum_init(spectrum_t *s, size_t n)
{
    s->n = n;
    s->bins = n / 2 + 1;
    s->in = (n >= 4) ? fftw_malloc(n * sizeof *s->in) : NULL;
    s->out = (s->in != NULL) ? fftw_malloc(s->bins * sizeof *s->out) : NULL;
    if (s->out == NULL) {
        fftw_free(s->in);
        return -1;
    }
    s->plan = fftw_plan_dft_r2c_1d((int)n, s->in, s->out, FFTW_ESTIMATE);
    return 0;
}

size_t spectrum_moduli(spectrum_t *s, const double *x, double *mod)
{
    const size_t n = s->n;
    double mean = 0.0;
    for (size_t k = 0; k < n; k++) {
        mean += x[k];
    }
    mean /= (double)n;
    for (size_t k = 0; k < n; k++) {
        s->in[k] = (x[k] - mean) * 0.5 * (1.0 - cos(2.0 * M_PI * (double)k / (double)(n - 1)));
    }
    fftw_execute(s->plan);
    size_t peak = 1;
    for (size_t b = 0; b < s->bins; b++) {
        mod[b] = 4.0 * hypot(s->out[b][0], s->out[b][1]) / (double)n; /* Hann's coherent gain is 1/2 */
        if (b > 0 && mod[b] > mod[peak]) {
            peak = b;
        }
    }
    return peak;
}

void spectrum_free(spectrum_t *s)
{
    fftw_destroy_plan(s->plan);
    fftw_free(s->in);
    fftw_free(s->out);
}
