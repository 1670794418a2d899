/*
 * sf_dbc - write the protocol table as a Vector DBC file (host tools only).
 */
#ifndef SF_DBC_H
#define SF_DBC_H

#include <stdio.h>

/* Write the DBC for sf_msg_table.h to `out`; 0 on success, -1 on a write error. */
int sf_dbc_write(FILE *out);

#endif
