/*
 * sf_lines - a text file read line by line, strictly, for the host tools'
 * readers (scenarios, wing configs, airfoils, histories, CAN logs).  A line
 * longer than the caller's buffer, a NUL byte, a file past its size bound
 * and a read error each end the reading with "NAME:LINE: why", where fgets
 * would split the line in two (and a comment's tail become a setting), stop
 * short at the NUL, or read /dev/zero forever.  A signal interrupts a read
 * that blocks (a FIFO): without SA_RESTART it ends as a read error.
 */
#ifndef SF_LINES_H
#define SF_LINES_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    const char *name;                 /* for messages: the path as the user gave it */
    long line;                        /* the line last returned, 1-based */
    unsigned long long bytes;         /* read so far */
    unsigned long long max_bytes;     /* the file's bound; 0: none */
} sf_lines_t;

void sf_lines_init(sf_lines_t *r, FILE *f, const char *name, unsigned long long max_bytes);

/*
 * The next line into buf (size >= 2), without its newline or a CR before
 * it: 1; 0 at the end of the file; -1 with the reason in err ("NAME:LINE:
 * longer than N characters", "... a NUL byte", "NAME: larger than N bytes",
 * "NAME:LINE: cannot be read: ...").  A last line without a newline counts.
 */
int sf_lines_next(sf_lines_t *r, char *buf, size_t size, char *err, size_t err_size);

#endif
