/*
 * sf_keystore - the host side's key file and counter files (Linux only).
 *
 * A key file holds one AES-128 key as 32 hex digits on one line (a final
 * newline allowed, nothing else).  It is refused unless it is a regular
 * file that neither its group nor others may read or write (mode 0600 or
 * 0400): a key anyone on the machine can read authenticates nobody.
 *
 * A counter file holds one decimal integer 0..2^32-1 and a newline: the
 * operator's freshness counter (sfop) or the Linux firmware's freshness
 * reservation (satctl's non-volatile memory).  It is replaced atomically
 * (written to a temporary file in the same directory, fsync'ed, renamed),
 * so a crash leaves the old value or the new one, never a torn one.
 */
#ifndef SF_KEYSTORE_H
#define SF_KEYSTORE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* 0 with the key, or -1 with a sentence in err naming the file and what is wrong. */
int sf_keystore_read_key(const char *path, uint8_t key[16], char *err, size_t err_len);

/* A new key from getrandom() into a new file at path (mode 0600, never over an existing one); 0, or -1 with err. */
int sf_keystore_new_key(const char *path, char *err, size_t err_len);

/* 0 with the value (0 when the file does not exist: a new counter), or -1 with err. */
int sf_keystore_read_counter(const char *path, uint32_t *value, char *err, size_t err_len);

/* 0 once the value is durable, or -1 with err. */
int sf_keystore_write_counter(const char *path, uint32_t value, char *err, size_t err_len);

#endif
