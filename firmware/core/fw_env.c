#include "fw_env.h"

#include <string.h>

void fw_env_init(fw_env_t *self, uint16_t length)
{
    (void)memset(self, 0, sizeof *self);
    fw_env_set_length(self, length); /* nothing done yet: a whole bucket left */
}

void fw_env_set_length(fw_env_t *self, uint16_t length)
{
    const uint32_t samples = length;
    const uint32_t done = self->length - self->left; /* samples already in the bucket filling */
    self->length = (samples < 1u) ? 1u : samples;
    self->left = (done < self->length) ? self->length - done : 1u;
}
