#include "fw_main.h"

#include "fw_port.h"

static void send_all(const fw_app_tx_t *tx, fw_main_counts_t *counts)
{
    for (uint8_t i = 0u; i < tx->count; i++) {
        if (fw_port_can_send(&tx->frame[i]) == FW_PORT_OK) {
            fw_count_u32(&counts->frames_out);
        } else {
            fw_count_u32(&counts->send_errors);
        }
    }
}

/* What reading the cycle counter itself costs: the least of a few back-to-back reads. */
static uint32_t cycles_overhead(void)
{
    uint32_t least = UINT32_MAX;
    for (uint32_t i = 0u; i < FW_MAIN_OVERHEAD_READS; i++) {
        const uint32_t first = fw_port_cycles();
        const uint32_t spent = fw_port_cycles() - first;
        least = (spent < least) ? spent : least;
    }
    return least;
}

/* The port's key and reservation into the app; a frame of its own, off the init's deep path. */
FW_NOINLINE static void provision(fw_app_t *app)
{
    uint8_t key[16];
    const bool keyed = fw_port_key(key);
    fw_app_provision(app, keyed ? key : NULL, fw_port_fresh_load());
    volatile uint8_t *wipe = key; /* the expanded schedule is all the firmware keeps */
    for (uint32_t i = 0u; i < sizeof key; i++) {
        wipe[i] = 0u;
    }
}

int fw_main_run(fw_app_t *app, fw_app_tx_t *tx, fw_main_counts_t *counts)
{
    *counts = (fw_main_counts_t){0};
    if (fw_app_init(app, fw_port_config(), fw_port_now_us()) != FW_APP_OK) {
        return -1;
    }
    provision(app);
    const uint32_t overhead = cycles_overhead();
    uint32_t next_poll_us = fw_port_now_us();
    uint32_t last_turn_us = next_poll_us;
    while (!fw_port_stop_requested()) {
        const uint32_t now_us = fw_port_now_us();
        const uint32_t until_poll_us = next_poll_us - now_us;
        const uint32_t timeout_us = (until_poll_us > FW_MAIN_POLL_US) ? 0u : until_poll_us;
        sf_frame_t frame;
        const fw_port_status_t status = fw_port_can_recv(&frame, timeout_us);
        if (status == FW_PORT_OK) {
            fw_count_u32(&counts->frames_in);
            const uint32_t arrived_us = fw_port_now_us();
            fw_port_step_begin();
            const uint32_t start = fw_port_cycles();
            fw_app_on_frame(app, &frame, arrived_us, tx);
            const uint32_t spent = fw_port_cycles() - start;
            fw_port_step_end();
            if (frame.id == (uint32_t)SF_ID_WING_SENSE) {
                fw_app_note_step(app, (spent > overhead) ? spent - overhead : 0u);
            }
            send_all(tx, counts);
            fw_app_after_frame(app); /* the answer is out: the slow work now, not in the next step */
        } else if (status == FW_PORT_ERR) {
            fw_count_u32(&counts->recv_errors);
        } else {
            /* FW_PORT_TIMEOUT: nothing arrived before the poll is due */
        }
        const uint32_t after_us = fw_port_now_us();
        if ((after_us - next_poll_us) < (UINT32_C(1) << 31)) { /* the poll is due */
            fw_app_note_link_losses(app, fw_port_link_losses()); /* read once a poll, not once a turn */
            fw_app_poll(app, after_us, tx);
            send_all(tx, counts);
            next_poll_us = after_us + FW_MAIN_POLL_US;
        }
        uint32_t reservation;
        if (fw_app_reserve_due(app, &reservation) && fw_port_fresh_store(reservation)) {
            fw_app_reserve_written(app, reservation);
        }
        const uint32_t turn_us = fw_port_now_us();
        fw_app_note_loop(app, turn_us - last_turn_us);
        last_turn_us = turn_us;
        fw_port_loop_alive();
    }
    return 0;
}
