/*
 * sf_lines - strict, bounded line reading (sf_lines.h).
 */
#include "sf_lines.h"

#include <errno.h>
#include <string.h>

void sf_lines_init(sf_lines_t *r, FILE *f, const char *name, unsigned long long max_bytes)
{
    *r = (sf_lines_t){.f = f, .name = name, .line = 0, .bytes = 0, .max_bytes = max_bytes};
}

int sf_lines_next(sf_lines_t *r, char *buf, size_t size, char *err, size_t err_size)
{
    size_t n = 0;
    int c = 0;
    errno = 0;
    while ((c = getc(r->f)) != EOF) {
        r->bytes++;
        if (r->max_bytes > 0 && r->bytes > r->max_bytes) {
            snprintf(err, err_size, "%s: larger than %llu bytes", r->name, r->max_bytes);
            return -1;
        }
        if (c == '\n') {
            break;
        }
        if (c == '\0') {
            snprintf(err, err_size, "%s:%ld: a NUL byte: not a text file", r->name, r->line + 1);
            return -1;
        }
        if (n + 1 >= size) {
            /* one character more than fits, unless it is the CR before the newline */
            const int next = (c == '\r') ? getc(r->f) : EOF;
            if (next == '\n') {
                r->bytes++;
                break;
            }
            snprintf(err, err_size, "%s:%ld: longer than %zu characters", r->name, r->line + 1, size - 1);
            return -1;
        }
        buf[n++] = (char)c;
    }
    if (c == EOF && ferror(r->f)) {
        snprintf(err, err_size, "%s:%ld: cannot be read: %s", r->name, r->line + 1,
                 errno != 0 ? strerror(errno) : "read error");
        return -1;
    }
    if (c == EOF && n == 0) {
        return 0;
    }
    if (n > 0 && buf[n - 1] == '\r') {
        n--;
    }
    buf[n] = '\0';
    r->line++;
    return 1;
}
