#include "fw_config.h"

void fw_config_reference(uint16_t dt_us, fw_config_k3_sign_t k3_sign, fw_app_cfg_t *cfg)
{
    *cfg = (fw_app_cfg_t)FW_CONFIG_REFERENCE(dt_us, k3_sign, FW_CONFIG_STALE_PERIODS);
}
