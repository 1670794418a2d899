/*
 * libFuzzer target for the decoder (`make check`).  Input: byte 0 picks the
 * message, bytes 1..2 the CAN ID, byte 3 the DLC, the rest is the payload
 * (copied into a buffer of exactly DLC bytes so that ASan sees any read past
 * it).  Holds the invariants written in common/README.md.
 */
#include <stdlib.h>
#include <string.h>

#include "sf_proto.h"

static void check(int ok)
{
    if (!ok) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *in, size_t size)
{
    if (size < 4u) {
        return 0;
    }
    const sf_msg_t msg = (sf_msg_t)(in[0] % (SF_MSG_COUNT + 1u));
    uint32_t id = (uint32_t)in[1] | ((uint32_t)in[2] << 8);
    /* Bias half the inputs to the message's own ID so the deep paths run. */
    if ((in[1] & 1u) == 0u && msg != SF_MSG_COUNT) {
        id = sf_msg_id(msg);
    }
    const size_t dlc = in[3] % 10u;
    const size_t avail = size - 4u;
    const size_t n = (dlc < avail) ? dlc : avail;
    uint8_t *data = malloc(n > 0u ? n : 1u);
    check(data != NULL);
    memcpy(data, in + 4, n);
    /* Give a valid CRC to a quarter of the full-length inputs. */
    if (n == SF_DLC && (in[3] & 0x30u) == 0u) {
        data[0] = sf_frame_crc(id, data);
    }
    sf_seq_t seq;
    check(sf_seq_init(&seq, 1) == SF_OK);
    int32_t values[8];
    int32_t sentinel[8];
    memset(values, 0xA5, sizeof values);
    memcpy(sentinel, values, sizeof values);
    const sf_status_t st = sf_unpack(msg, id, data, n, &seq, values);
    const sf_msg_desc_t *d = sf_msg_desc(msg);
    if (st == SF_OK) {
        check(d != NULL && n == SF_DLC && id == d->id && data[0] == sf_frame_crc(id, data));
        for (uint8_t i = 0; i < d->n_signals; i++) {
            const int32_t v = values[d->signals[i].offset / sizeof(int32_t)];
            check(v >= d->signals[i].min && v <= d->signals[i].max);
        }
        /* A decoded message packs again without saturation. */
        sf_frame_t f;
        check(sf_pack(msg, values, 0, &f) == SF_OK);
    } else {
        check(memcmp(values, sentinel, sizeof values) == 0);
    }
    free(data);
    return 0;
}
