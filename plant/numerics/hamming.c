#include "hamming.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define HM_HISTORY 4      /* y[k] .. y[k-3] */
#define HM_MAX_PASSES 20
#define HM_RK_START 3

struct hm {
    double *block;        /* every array below, one allocation */
    size_t n;
    hm_rhs_t f;
    void *user;
    double t, h;
    int started;          /* hm_init succeeded */
    size_t steps;         /* steps taken since hm_init */
    int max_passes, passes;
    double tol;
    double *y[HM_HISTORY];     /* y[0] = y[k], y[1] = y[k-1], ... */
    double *fy[HM_HISTORY - 1];/* f[k], f[k-1], f[k-2] */
    double *p_prev, *c_prev;   /* p[k], c[k]: the modifier's memory (zero until the first corrected step) */
    /* scratch: the step is built here and committed only when it succeeded */
    double *p, *m, *c, *c_next, *fm, *ynew, *fnew, *k1, *k2, *k3, *k4, *tmp;
};

enum { HM_ARRAYS = HM_HISTORY + (HM_HISTORY - 1) + 2 + 12 };

hm_t *hm_create(size_t n, hm_rhs_t f, void *user)
{
    if (n == 0 || f == NULL) {
        return NULL;
    }
    hm_t *hm = calloc(1, sizeof *hm);
    double *block = calloc((size_t)HM_ARRAYS * n, sizeof *block);
    if (hm == NULL || block == NULL) {
        free(hm);
        free(block);
        return NULL;
    }
    double **arrays[HM_ARRAYS] = {&hm->y[0], &hm->y[1], &hm->y[2], &hm->y[3], &hm->fy[0], &hm->fy[1], &hm->fy[2],
                                  &hm->p_prev, &hm->c_prev, &hm->p, &hm->m, &hm->c, &hm->c_next, &hm->fm,
                                  &hm->ynew, &hm->fnew, &hm->k1, &hm->k2, &hm->k3, &hm->k4, &hm->tmp};
    for (size_t a = 0; a < HM_ARRAYS; a++) {
        *arrays[a] = block + a * n;
    }
    hm->block = block;
    hm->n = n;
    hm->f = f;
    hm->user = user;
    hm->max_passes = 1;
    return hm;
}

void hm_destroy(hm_t *hm)
{
    if (hm != NULL) {
        free(hm->block);
        free(hm);
    }
}

static int all_finite(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            return 0;
        }
    }
    return 1;
}

int hm_init(hm_t *hm, double t0, const double *y0, double h)
{
    if (hm == NULL || y0 == NULL || !(h > 0.0) || !isfinite(h) || !isfinite(t0) || !all_finite(y0, hm->n)) {
        return HM_ERR_ARG;
    }
    const int rc = hm->f(t0, y0, hm->fnew, hm->user);
    if (rc != 0) {
        return rc;
    }
    const size_t bytes = hm->n * sizeof(double);
    memcpy(hm->y[0], y0, bytes);
    memcpy(hm->fy[0], hm->fnew, bytes);
    memset(hm->p_prev, 0, bytes);
    memset(hm->c_prev, 0, bytes);
    hm->t = t0;
    hm->h = h;
    hm->steps = 0;
    hm->passes = 0;
    hm->started = 1;
    return HM_OK;
}

int hm_set_corrections(hm_t *hm, int max_passes, double tol)
{
    if (hm == NULL || max_passes < 1 || max_passes > HM_MAX_PASSES || !(tol >= 0.0)) {
        return HM_ERR_ARG;
    }
    hm->max_passes = max_passes;
    hm->tol = tol;
    return HM_OK;
}

/* Classical RK4 from y[k] into ynew and f(ynew) into fnew. */
static int rk4(hm_t *hm)
{
    const size_t n = hm->n;
    const double h = hm->h, t = hm->t;
    const double *y = hm->y[0];
    int rc;
    memcpy(hm->k1, hm->fy[0], n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
        hm->tmp[i] = y[i] + 0.5 * h * hm->k1[i];
    }
    if ((rc = hm->f(t + 0.5 * h, hm->tmp, hm->k2, hm->user)) != 0) {
        return rc;
    }
    for (size_t i = 0; i < n; i++) {
        hm->tmp[i] = y[i] + 0.5 * h * hm->k2[i];
    }
    if ((rc = hm->f(t + 0.5 * h, hm->tmp, hm->k3, hm->user)) != 0) {
        return rc;
    }
    for (size_t i = 0; i < n; i++) {
        hm->tmp[i] = y[i] + h * hm->k3[i];
    }
    if ((rc = hm->f(t + h, hm->tmp, hm->k4, hm->user)) != 0) {
        return rc;
    }
    for (size_t i = 0; i < n; i++) {
        hm->ynew[i] = y[i] + h / 6.0 * (hm->k1[i] + 2.0 * hm->k2[i] + 2.0 * hm->k3[i] + hm->k4[i]);
    }
    return hm->f(t + h, hm->ynew, hm->fnew, hm->user);
}

/* Predict, modify, correct (one or more passes), finalise into ynew / fnew. */
static int predictor_corrector(hm_t *hm)
{
    const size_t n = hm->n;
    const double h = hm->h, t1 = hm->t + hm->h;
    const double *y0 = hm->y[0], *y2 = hm->y[2], *y3 = hm->y[3];
    const double *f0 = hm->fy[0], *f1 = hm->fy[1], *f2 = hm->fy[2];
    const int modify = hm->steps > HM_RK_START; /* c[k] - p[k] exists only after a corrected step */
    for (size_t i = 0; i < n; i++) {
        hm->p[i] = y3[i] + (4.0 * h / 3.0) * (2.0 * f0[i] - f1[i] + 2.0 * f2[i]);
        hm->m[i] = modify ? hm->p[i] + (112.0 / 121.0) * (hm->c_prev[i] - hm->p_prev[i]) : hm->p[i];
    }
    const double *at = hm->m;
    int pass = 0;
    for (;;) {
        const int rc = hm->f(t1, at, hm->fm, hm->user);
        if (rc != 0) {
            return rc;
        }
        double change = 0.0, size = 0.0;
        for (size_t i = 0; i < n; i++) {
            hm->c_next[i] = (9.0 * y0[i] - y2[i] + 3.0 * h * (hm->fm[i] + 2.0 * f0[i] - f1[i])) / 8.0;
            change = fmax(change, fabs(hm->c_next[i] - at[i]));
            size = fmax(size, fabs(hm->c_next[i]));
        }
        memcpy(hm->c, hm->c_next, n * sizeof(double));
        pass++;
        if (pass >= hm->max_passes || (pass > 1 && change <= hm->tol * (1.0 + size))) {
            break;
        }
        at = hm->c;
    }
    hm->passes = pass;
    for (size_t i = 0; i < n; i++) {
        hm->ynew[i] = hm->c[i] + (9.0 / 121.0) * (hm->p[i] - hm->c[i]);
    }
    return hm->f(t1, hm->ynew, hm->fnew, hm->user);
}

int hm_step(hm_t *hm, double *y_out)
{
    if (hm == NULL) {
        return HM_ERR_ARG;
    }
    if (!hm->started) {
        return HM_ERR_NOT_STARTED;
    }
    const int passes_before = hm->passes;
    const int rc = (hm->steps < HM_RK_START) ? rk4(hm) : predictor_corrector(hm);
    if (rc != 0) {
        hm->passes = passes_before;
        return rc;
    }
    if (!all_finite(hm->ynew, hm->n) || !all_finite(hm->fnew, hm->n)) {
        hm->passes = passes_before;
        return HM_ERR_NONFINITE;
    }
    /* commit: shift the history by one */
    const size_t bytes = hm->n * sizeof(double);
    double *oldest_y = hm->y[HM_HISTORY - 1], *oldest_f = hm->fy[HM_HISTORY - 2];
    for (size_t k = HM_HISTORY - 1; k > 0; k--) {
        hm->y[k] = hm->y[k - 1];
    }
    for (size_t k = HM_HISTORY - 2; k > 0; k--) {
        hm->fy[k] = hm->fy[k - 1];
    }
    hm->y[0] = oldest_y;
    hm->fy[0] = oldest_f;
    memcpy(hm->y[0], hm->ynew, bytes);
    memcpy(hm->fy[0], hm->fnew, bytes);
    if (hm->steps >= HM_RK_START) {
        memcpy(hm->p_prev, hm->p, bytes);
        memcpy(hm->c_prev, hm->c, bytes);
    } else {
        hm->passes = 0;
    }
    hm->t += hm->h;
    hm->steps++;
    if (y_out != NULL) {
        memcpy(y_out, hm->y[0], bytes);
    }
    return HM_OK;
}

int hm_copy(hm_t *dst, const hm_t *src)
{
    if (dst == NULL || src == NULL || dst->n != src->n || dst->f != src->f || dst->user != src->user) {
        return HM_ERR_ARG;
    }
    memcpy(dst->block, src->block, (size_t)HM_ARRAYS * src->n * sizeof(double));
    /* the history's rotating pointers land on the same slots of dst's own block */
    for (size_t k = 0; k < HM_HISTORY; k++) {
        dst->y[k] = dst->block + (src->y[k] - src->block);
    }
    for (size_t k = 0; k < HM_HISTORY - 1; k++) {
        dst->fy[k] = dst->block + (src->fy[k] - src->block);
    }
    dst->t = src->t;
    dst->h = src->h;
    dst->started = src->started;
    dst->steps = src->steps;
    dst->max_passes = src->max_passes;
    dst->passes = src->passes;
    dst->tol = src->tol;
    return HM_OK;
}

double hm_time(const hm_t *hm)
{
    return hm->t;
}

const double *hm_state(const hm_t *hm)
{
    return hm->y[0];
}

int hm_passes(const hm_t *hm)
{
    return hm->passes;
}
