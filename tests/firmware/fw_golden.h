/*
 * fw_golden - the golden-vector metric the firmware suites share (CMSIS-DSP
 * style): the largest absolute error and the SNR of the fixed-point output
 * against its double reference, with the bars of the firmware issue.
 */
#ifndef FW_GOLDEN_H
#define FW_GOLDEN_H

#include <math.h>

#define FW_GOLDEN_MAX_ERROR 1e-3 /* of full scale */
#define FW_GOLDEN_MIN_SNR_DB 60.0

typedef struct {
    double err_max, signal, noise;
} fw_golden_t;

static inline void fw_golden_add(fw_golden_t *g, double fixed, double reference)
{
    const double e = fixed - reference;
    g->err_max = fmax(g->err_max, fabs(e));
    g->signal += reference * reference;
    g->noise += e * e;
}

static inline double fw_golden_snr_db(const fw_golden_t *g)
{
    return 10.0 * log10(g->signal / fmax(g->noise, 1e-300));
}

/* Both bars, after the caller has printed the figures. */
#define fw_golden_assert(g)                                         \
    do {                                                            \
        assert_true((g)->err_max <= FW_GOLDEN_MAX_ERROR);           \
        assert_true(fw_golden_snr_db(g) >= FW_GOLDEN_MIN_SNR_DB);   \
    } while (0)

#endif
