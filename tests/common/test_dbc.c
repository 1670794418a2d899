/* The committed common/satflutter.dbc is exactly what the table generates. */
#include "sf_test.h"

#include <stdlib.h>
#include <string.h>

#include "sf_dbc.h"

static char *read_file(const char *path, size_t *len)
{
    FILE *in = fopen(path, "rb");
    if (in == NULL) {
        return NULL;
    }
    char *buf = NULL;
    size_t cap = 0;
    FILE *out = open_memstream(&buf, &cap);
    int c;
    while ((c = fgetc(in)) != EOF) {
        fputc(c, out);
    }
    fclose(in);
    fclose(out);
    *len = cap;
    return buf;
}

/* The DBC as the table generates it, in memory. */
static char *generate(size_t *len)
{
    char *dbc = NULL;
    FILE *out = open_memstream(&dbc, len);
    assert_non_null(out);
    assert_int_equal(sf_dbc_write(out), 0);
    fclose(out);
    return dbc;
}

static void test_committed_dbc_matches_table(void **state)
{
    (void)state;
    size_t generated_len = 0;
    char *generated = generate(&generated_len);
    size_t committed_len = 0;
    char *committed = read_file(SF_SOURCE_DIR "/common/satflutter.dbc", &committed_len);
    if (committed == NULL) {
        fail_msg("cannot read common/satflutter.dbc (run 'make dbc')");
    }
    if (committed_len != generated_len || memcmp(committed, generated, generated_len) != 0) {
        fail_msg("common/satflutter.dbc differs from the message table: run 'make dbc' and commit it");
    }
    free(committed);
    free(generated);
}

static void test_dbc_names_every_message(void **state)
{
    (void)state;
    size_t len = 0;
    char *dbc = generate(&len);
    assert_non_null(strstr(dbc, "BO_ 256 WING_SENSE: 8 PLANT"));
    assert_non_null(strstr(dbc, " SG_ y2 : 24|20@1- (4e-06,0) [-2|2] \"rad\" FW"));
    assert_non_null(strstr(dbc, " SG_ V : 32|32@1- (1e-06,0) [-100|100] \"V\" PLANT"));
    assert_non_null(strstr(dbc, "BO_ 1793 FW_HB: 8 FW"));
    free(dbc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_committed_dbc_matches_table),
        cmocka_unit_test(test_dbc_names_every_message),
    };
    return cmocka_run_group_tests_name("common/dbc", tests, NULL, NULL);
}
