/*
 * The build notices a moved header.  In a scratch copy of the tree an
 * object is built against a header in plant/aero/; then the header "moves"
 * to plant/wing/ with a new layout, the old copy left behind, and plant.mk
 * drops plant/aero from the include path.  The object's .d file still
 * names the old copy, unchanged, so only the object's dependence on the
 * build's fragments (Makefile, BUILD_FRAGMENTS) can tell make to rebuild:
 * the rebuilt object must carry the new layout.
 */
#include "sf_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#define SCRATCH SF_BUILD_DIR "/test-out/rebuild"
#define OBJECT "build/plant/commands/probe.o"

static int sh(const char *cmd)
{
    char line[4096];
    snprintf(line, sizeof line, "cd " SCRATCH " && %s", cmd);
    const int status = system(line);
    return (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
}

static void write_file(const char *rel, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, SCRATCH "/%s", rel);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void test_a_moved_header_rebuilds_its_objects(void **state)
{
    (void)state;
    /* the tree without its build and history, and the stamp that says the packages are there */
    assert_int_equal(system("rm -rf " SCRATCH " && mkdir -p " SCRATCH "/build && cd " SF_SOURCE_DIR
                            " && tar --exclude=./build --exclude=./.git -cf - . | tar -C " SCRATCH " -xf - && cp "
                            SF_BUILD_DIR "/.deps-* " SCRATCH "/build/"),
                     0);
    write_file("plant/aero/probe.h", "#define PROBE_LAYOUT \"layout-old\"\n");
    write_file("plant/commands/probe.c", "#include \"probe.h\"\nconst char probe_layout[] = PROBE_LAYOUT;\n");
    assert_int_equal(sh("make -s " OBJECT " >/dev/null 2>&1"), 0);
    assert_int_equal(sh("make -q " OBJECT), 0); /* up to date */
    assert_int_equal(sh("grep -q layout-old " OBJECT), 0);

    /* the move: a new layout in plant/wing/, the old copy left, plant/aero out of the include path */
    write_file("plant/wing/probe.h", "#define PROBE_LAYOUT \"layout-new\"\n");
    assert_int_equal(sh("sed -i 's/^\\(PLANT_DIRS *:=.*\\) aero /\\1 /' plant/plant.mk && "
                        "! grep -q '^PLANT_DIRS.* aero ' plant/plant.mk"),
                     0);
    assert_int_equal(sh("make -q " OBJECT), 1); /* make sees it is stale */
    assert_int_equal(sh("make -s " OBJECT " >/dev/null 2>&1"), 0);
    assert_int_equal(sh("grep -q layout-new " OBJECT), 0);
    assert_int_equal(system("rm -rf " SCRATCH), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_moved_header_rebuilds_its_objects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
