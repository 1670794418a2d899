/*
 * The port contract with nothing behind it: copy this file to start a new
 * port.  It compiles in `make firmware`, so the contract stays whole.
 */
#include "fw_port.h"

#include <stddef.h>

const fw_app_cfg_t *fw_port_config(void)
{
    return NULL; /* a real port returns its board's configuration */
}

fw_port_status_t fw_port_can_send(const sf_frame_t *frame)
{
    (void)frame;
    return FW_PORT_ERR;
}

fw_port_status_t fw_port_can_recv(sf_frame_t *frame, uint32_t timeout_us)
{
    (void)frame;
    (void)timeout_us;
    return FW_PORT_TIMEOUT;
}

uint32_t fw_port_now_us(void)
{
    return 0u;
}

uint32_t fw_port_cycles(void)
{
    return 0u; /* a real port returns its core clock's cycle count */
}

void fw_port_step_begin(void)
{
    /* a real port masks its interrupts */
}

void fw_port_step_end(void)
{
}

uint32_t fw_port_link_losses(void)
{
    return 0u;
}

bool fw_port_key(uint8_t key[16])
{
    (void)key;
    return false; /* a new port starts unprovisioned: it refuses every command */
}

uint32_t fw_port_fresh_load(void)
{
    return 0u;
}

bool fw_port_fresh_store(uint32_t value)
{
    (void)value;
    return false;
}

bool fw_port_stop_requested(void)
{
    return true;
}

void fw_port_loop_alive(void)
{
    /* no watchdog to feed */
}
