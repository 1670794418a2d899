#define _POSIX_C_SOURCE 200809L

#include "sf_keystore.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#define SF_KEYSTORE_MAX_BYTES 64 /* the longest file either kind may be: read no further */

/* The file's first bytes (up to SF_KEYSTORE_MAX_BYTES, NUL-terminated) and whether it was longer. */
static int slurp(int fd, char *buf, size_t *len, bool *longer)
{
    size_t got = 0;
    for (int reads = 0; reads < SF_KEYSTORE_MAX_BYTES + 1 && got <= SF_KEYSTORE_MAX_BYTES; reads++) {
        const ssize_t n = read(fd, buf + got, SF_KEYSTORE_MAX_BYTES + 1 - got);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0) {
            return -1;
        }
        if (n == 0) {
            break;
        }
        got += (size_t)n;
    }
    *longer = got > SF_KEYSTORE_MAX_BYTES;
    *len = *longer ? SF_KEYSTORE_MAX_BYTES : got;
    buf[*len] = '\0';
    return 0;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

/* What read_small found wrong, when it is not an open's errno (positive). */
#define SF_KEYSTORE_NOT_REGULAR (-1)
#define SF_KEYSTORE_UNREADABLE (-2)

/* A regular file's first bytes (slurp) and its mode: 0, an open's errno, or one of the two above. */
static int read_small(const char *path, char *buf, size_t *len, bool *longer, mode_t *mode)
{
    const int fd = open(path, O_RDONLY | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        return errno;
    }
    struct stat st;
    int rc = 0;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        rc = SF_KEYSTORE_NOT_REGULAR;
    } else if (slurp(fd, buf, len, longer) != 0) {
        rc = SF_KEYSTORE_UNREADABLE;
    } else {
        *mode = st.st_mode;
    }
    close(fd);
    return rc;
}

int sf_keystore_read_key(const char *path, uint8_t key[16], char *err, size_t err_len)
{
    char buf[SF_KEYSTORE_MAX_BYTES + 1];
    size_t len = 0;
    bool longer = false;
    mode_t mode = 0;
    const int rc = read_small(path, buf, &len, &longer, &mode);
    if (rc > 0) {
        snprintf(err, err_len, "%s: cannot open the key file: %s", path, strerror(rc));
        return -1;
    }
    if (rc == SF_KEYSTORE_NOT_REGULAR) {
        snprintf(err, err_len, "%s: the key file is not a regular file", path);
        return -1;
    }
    if (rc == SF_KEYSTORE_UNREADABLE) {
        snprintf(err, err_len, "%s: cannot read the key file", path);
        return -1;
    }
    if ((mode & (S_IRWXG | S_IRWXO)) != 0) {
        snprintf(err, err_len, "%s: the key file is open to others (mode %03o): chmod 600 it", path,
                 (unsigned)(mode & 0777));
        return -1;
    }
    const bool newline = len == 33 && buf[32] == '\n';
    if (longer || !(len == 32 || newline)) {
        snprintf(err, err_len, "%s: a key file holds 32 hex digits on one line (this one has %s%zu bytes)", path,
                 longer ? "more than " : "", len);
        return -1;
    }
    for (size_t i = 0; i < 16; i++) {
        const int hi = hexval(buf[2 * i]), lo = hexval(buf[2 * i + 1]);
        if (hi < 0 || lo < 0) {
            snprintf(err, err_len, "%s: the key file holds a character that is not a hex digit at column %zu",
                     path, (hi < 0 ? 2 * i : 2 * i + 1) + 1);
            return -1;
        }
        key[i] = (uint8_t)(hi << 4 | lo);
    }
    return 0;
}

int sf_keystore_read_counter(const char *path, uint32_t *value, char *err, size_t err_len)
{
    char buf[SF_KEYSTORE_MAX_BYTES + 1];
    size_t len = 0;
    bool longer = false;
    mode_t mode = 0;
    const int rc = read_small(path, buf, &len, &longer, &mode);
    if (rc == ENOENT) {
        *value = 0;
        return 0;
    }
    if (rc > 0) {
        snprintf(err, err_len, "%s: cannot open the counter file: %s", path, strerror(rc));
        return -1;
    }
    unsigned long long v = 0;
    size_t digits = 0;
    while (rc == 0 && digits < len && buf[digits] >= '0' && buf[digits] <= '9' && v <= UINT32_MAX) {
        v = v * 10u + (unsigned)(buf[digits] - '0');
        digits++;
    }
    if (rc != 0 || longer || digits == 0 || v > UINT32_MAX || digits + 1 != len || buf[digits] != '\n') {
        snprintf(err, err_len, "%s: a counter file holds one integer from 0 to 4294967295 and a newline", path);
        return -1;
    }
    *value = (uint32_t)v;
    return 0;
}

int sf_keystore_write_counter(const char *path, uint32_t value, char *err, size_t err_len)
{
    char tmp[4096];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp) {
        snprintf(err, err_len, "%s: the counter file's path is too long", path);
        return -1;
    }
    const int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_NOCTTY, 0600);
    if (fd < 0) {
        snprintf(err, err_len, "%s: cannot write the counter file: %s", tmp, strerror(errno));
        return -1;
    }
    char text[16];
    const int n = snprintf(text, sizeof text, "%u\n", (unsigned)value);
    const bool written = write(fd, text, (size_t)n) == n && fsync(fd) == 0;
    if (close(fd) != 0 || !written || rename(tmp, path) != 0) {
        snprintf(err, err_len, "%s: cannot write the counter file: %s", path, strerror(errno));
        (void)unlink(tmp);
        return -1;
    }
    /* the rename is durable once the directory is */
    char *slash = strrchr(tmp, '/');
    if (slash != NULL) {
        *(slash == tmp ? slash + 1 : slash) = '\0';
    }
    const int dir = open(slash != NULL ? tmp : ".", O_RDONLY | O_DIRECTORY);
    const bool synced = dir >= 0 && fsync(dir) == 0;
    if (dir >= 0) {
        close(dir);
    }
    if (!synced) {
        snprintf(err, err_len, "%s: cannot make the counter file durable: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

int sf_keystore_new_key(const char *path, char *err, size_t err_len)
{
    uint8_t key[16];
    if (getrandom(key, sizeof key, 0) != (ssize_t)sizeof key) {
        snprintf(err, err_len, "no random bytes from the kernel: %s", strerror(errno));
        return -1;
    }
    const int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY, 0600);
    if (fd < 0) {
        snprintf(err, err_len, "%s: cannot create the key file: %s", path, strerror(errno));
        return -1;
    }
    char text[34];
    for (size_t i = 0; i < sizeof key; i++) {
        snprintf(&text[2 * i], 3, "%02x", key[i]);
    }
    text[32] = '\n';
    memset(key, 0, sizeof key);
    const bool written = write(fd, text, 33) == 33 && fsync(fd) == 0;
    memset(text, 0, sizeof text);
    if (close(fd) != 0 || !written) {
        snprintf(err, err_len, "%s: cannot write the key file: %s", path, strerror(errno));
        (void)unlink(path);
        return -1;
    }
    return 0;
}
