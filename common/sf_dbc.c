/*
 * sf_dbc.c - DBC emitted from the same X-macro table as the C code, so the
 * two cannot drift apart (tests/common/test_dbc.c compares this output with
 * the committed common/satflutter.dbc byte for byte).
 */
#include "sf_dbc.h"

#include <math.h>
#include <stdbool.h>

#include "sf_proto.h"

/* Every frame's CRC and alive counter, in front of the table's signals. */
static void sf_dbc_header_signals(FILE *out, const char *receiver)
{
    fprintf(out, " SG_ crc : 0|8@1+ (1,0) [0|255] \"\" %s\n", receiver);
    fprintf(out, " SG_ alive : 8|4@1+ (1,0) [0|15] \"\" %s\n", receiver);
}

static void sf_dbc_signal(FILE *out, const char *name, int start, int bits, bool is_signed,
                          long scale, int unit_exp, const char *unit, long min, long max,
                          const char *receiver)
{
    const double factor = (double)scale * pow(10.0, unit_exp);
    const double unit_si = pow(10.0, unit_exp);
    fprintf(out, " SG_ %s : %d|%d@1%c (%.10g,0) [%.10g|%.10g] \"%s\" %s\n", name, start, bits,
            is_signed ? '-' : '+', factor, (double)min * unit_si, (double)max * unit_si, unit,
            receiver);
}

int sf_dbc_write(FILE *out)
{
    fputs("VERSION \"satflutter\"\n\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\n"
          "BS_:\n\nBU_: PLANT FW OPERATOR\n",
          out);

#define SF_X_SIG(T, field, dbc_name, start, bits, sgn, scale, exp, unit, min, max, comment) \
    sf_dbc_signal(out, #dbc_name, start, bits, (sgn) != 0, scale, exp, unit, min, max, rx);
#define SF_X_MSG(NAME, name, id, tx, rx_node, cycle, comment)           \
    {                                                                   \
        const char *rx = rx_node;                                       \
        fprintf(out, "\nBO_ %u %s: 8 %s\n", (unsigned)(id), #NAME, tx); \
        sf_dbc_header_signals(out, rx);                                 \
        SF_SIGNALS_##NAME(SF_X_SIG, ~)                                  \
    }
    SF_MESSAGES(SF_X_MSG)
#undef SF_X_MSG
#undef SF_X_SIG

    fputs("\n\n", out);
#define SF_X_SIG_CM(T, field, dbc_name, start, bits, sgn, scale, exp, unit, min, max, comment) \
    fprintf(out, "CM_ SG_ %u %s \"%s\";\n", (unsigned)msg_id, #dbc_name, comment);
#define SF_X_MSG_CM(NAME, name, id, tx, rx, cycle, comment)                  \
    {                                                                        \
        const unsigned msg_id = (unsigned)(id);                              \
        fprintf(out, "CM_ BO_ %u \"%s\";\n", msg_id, comment);               \
        fprintf(out, "CM_ SG_ %u crc \"CRC-8/SAE-J1850 over ID and bytes 1..7\";\n", msg_id); \
        fprintf(out, "CM_ SG_ %u alive \"Alive counter, +1 per frame\";\n", msg_id);          \
        SF_SIGNALS_##NAME(SF_X_SIG_CM, ~)                                    \
    }
    SF_MESSAGES(SF_X_MSG_CM)
#undef SF_X_MSG_CM
#undef SF_X_SIG_CM

    fputs("BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n"
          "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n",
          out);
#define SF_X_MSG_BA(NAME, name, id, tx, rx, cycle, comment) \
    fprintf(out, "BA_ \"GenMsgCycleTime\" BO_ %u %u;\n", (unsigned)(id), (unsigned)(cycle));
    SF_MESSAGES(SF_X_MSG_BA)
#undef SF_X_MSG_BA

    /* Value tables for the enumerations. */
#define SF_X_VAL_MODE(id, sig) \
    fprintf(out, "VAL_ %u %s 0 \"OFF\" 1 \"FIXED\" 2 \"TRACKING\" 3 \"FAILSAFE\" 4 \"ADAPTIVE\" ;\n", (unsigned)(id), sig);
#define SF_X_VAL_STATE(id, sig) \
    fprintf(out, "VAL_ %u %s 0 \"INIT\" 1 \"RUNNING\" 2 \"STOPPING\" 3 \"FAULT\" ;\n", (unsigned)(id), sig);
    SF_X_VAL_MODE(SF_ID_CTRL_MODE, "mode")
    SF_X_VAL_MODE(SF_ID_CTRL_CMD, "mode")
    SF_X_VAL_MODE(SF_ID_CTRL_STATUS, "mode")
    SF_X_VAL_STATE(SF_ID_PLANT_HB, "state")
    SF_X_VAL_STATE(SF_ID_FW_HB, "state")
#undef SF_X_VAL_MODE
#undef SF_X_VAL_STATE

    fflush(out);
    return ferror(out) ? -1 : 0;
}
