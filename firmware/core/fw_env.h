/*
 * fw_env - the flutter's envelope: the peak of |x| (x the mode-2 signal
 * about its moving mean, fw_zc) in buckets of a fixed number of samples.
 *
 * ADAPTIVE schedules K3 on it (fw_ctl.h): at the end of each bucket the
 * bucket's peak is latched in `last` and stays there, unchanged, for the
 * whole of the next bucket, so the poll that turns it into a gain (a
 * division, kept off the control step) can run at any time in between.
 * The envelope reported for telemetry is the larger of the latched bucket
 * and the one filling: the peak over the last one to two buckets.
 *
 * Formats: |x| and the peaks in urad Q8 (fw_zc's magnitude_q8: the tracker
 * already forms it, so the envelope costs a compare and a count).  Constant work a sample (a few instructions: it runs in every control
 * step); no division.
 */
#ifndef FW_ENV_H
#define FW_ENV_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_q31.h"

typedef struct {
    uint32_t filling_q8; /* peak of |x| in the bucket filling, urad Q8 */
    uint32_t last_q8;    /* peak of the last bucket completed, urad Q8 */
    uint32_t left;       /* samples until the bucket filling completes, 1..length */
    uint32_t length;     /* samples a bucket, 1..65535 */
} fw_env_t;

/* Empty buckets of length samples (0 is taken as 1). */
void fw_env_init(fw_env_t *self, uint16_t length);

/* Change the bucket length: the bucket filling counts what it already holds against the new length
 * (and completes at the next sample if that is already as much); the peaks are kept. */
void fw_env_set_length(fw_env_t *self, uint16_t length);

/* One sample's |x|; true when it completed a bucket (last_q8 is then its peak).  A count down and a
 * compare on most samples (about ten instructions: it runs in every control step). */
FW_INLINE bool fw_env_step(fw_env_t *self, uint32_t magnitude)
{
    if (magnitude > self->filling_q8) {
        self->filling_q8 = magnitude;
    }
    self->left--;
    if (self->left != 0u) {
        return false;
    }
    self->last_q8 = self->filling_q8;
    self->filling_q8 = 0u;
    self->left = self->length;
    return true;
}

/* The envelope: the peak over the bucket filling and the last one, urad Q8. */
FW_INLINE uint32_t fw_env_peak_q8(const fw_env_t *self)
{
    return (self->filling_q8 > self->last_q8) ? self->filling_q8 : self->last_q8;
}

#endif
