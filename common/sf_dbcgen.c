/* sf-dbcgen: print the protocol's DBC to stdout (`make dbc`). */
#include <stdio.h>

#include "sf_dbc.h"

int main(void)
{
    if (sf_dbc_write(stdout) != 0) {
        fputs("sf-dbcgen: write error\n", stderr);
        return 1;
    }
    return 0;
}
