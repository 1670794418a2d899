#define _POSIX_C_SOURCE 200809L

#include "op_auth.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include <openssl/crypto.h>

#include "sf_keystore.h"
#include "sf_openssl_cmac.h"
#include "sf_secoc.h"

int op_auth_open(op_auth_t *self, const char *key_path, char *err, size_t err_len)
{
    memset(self, 0, sizeof *self);
    if (sf_keystore_read_key(key_path, self->key, err, err_len) != 0) {
        return -1;
    }
    const int n = snprintf(self->counter_path, sizeof self->counter_path, "%s.fresh", key_path);
    if (n < 0 || (size_t)n >= sizeof self->counter_path) {
        snprintf(err, err_len, "%s: the key file's path is too long", key_path);
        return -1;
    }
    return sf_keystore_read_counter(self->counter_path, &self->counter, err, err_len);
}

void op_auth_seen(op_auth_t *self, const sf_frame_t *frame)
{
    sf_seq_t any = sf_seq_any();
    sf_auth_status_t status;
    if (frame->id == SF_ID_AUTH_STATUS && sf_auth_status_unpack(frame, &any, &status) == SF_OK &&
        (uint32_t)status.freshness > self->seen) {
        self->seen = (uint32_t)status.freshness;
    }
}

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int op_auth_send(op_auth_t *self, sf_sock_t *sock, const sf_frame_t *command, uint32_t *used, char *err,
                 size_t err_len)
{
    const double wait_s = self->last_sent_s + 1e-6 * OP_AUTH_SPACING_US - mono_s();
    if (self->last_sent_s > 0.0 && wait_s > 0.0) {
        const struct timespec pause = {.tv_sec = 0, .tv_nsec = (long)(wait_s * 1e9)};
        nanosleep(&pause, NULL);
    }
    const uint32_t last = (self->seen > self->counter) ? self->seen : self->counter;
    if (last >= 0x7fffffffu) {
        snprintf(err, err_len, "the freshness counter is at its end: provision a new key");
        return -1;
    }
    const uint32_t fresh = last + 1u;
    if (sf_keystore_write_counter(self->counter_path, fresh, err, err_len) != 0) {
        return -1;
    }
    self->counter = fresh;
    uint32_t mac = 0;
    if (sf_openssl_command_mac(self->key, command->id, command->data, fresh, &mac) != 0) {
        snprintf(err, err_len, "OpenSSL could not compute the CMAC");
        return -1;
    }
    const sf_ctrl_auth_t auth = {
        .subject = (int32_t)(command->id - SF_ID_CTRL_MODE),
        .fresh_low = (int32_t)(fresh & 0xffffu),
        .mac_hi = (int32_t)(mac >> 16),
        .mac_lo = (int32_t)(mac & 0xffffu),
    };
    sf_frame_t frame;
    /* the firmware refuses a repeated alive counter: the freshness' low bits never repeat back to back */
    if (sf_ctrl_auth_pack(&auth, (uint8_t)(fresh & 0x0fu), &frame) != SF_OK) {
        snprintf(err, err_len, "CTRL_AUTH could not be packed");
        return -1;
    }
    if (sf_sock_send(sock, command) != SF_SOCK_OK || sf_sock_send(sock, &frame) != SF_SOCK_OK) {
        snprintf(err, err_len, "the command or its CTRL_AUTH could not be sent");
        return -1;
    }
    self->last_sent_s = mono_s();
    *used = fresh;
    return 0;
}

void op_auth_close(op_auth_t *self)
{
    OPENSSL_cleanse(self->key, sizeof self->key);
}
