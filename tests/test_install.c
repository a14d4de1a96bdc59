/* tests/test_install.c: `make install` into a temporary prefix, used from outside the tree.
 *
 * The group installs once (PREFIX = a fresh temporary folder, with the make variables of
 * the build under test, GEARRIG_MAKE_VARS). Then: every file install writes is in its list
 * and nothing else is; a program of one's own (examples/pair.c, as installed) builds
 * against the installed library with `pkg-config --cflags --libs --static gearrig` and
 * runs, reading the installed data dir compiled into the installed library; the installed
 * gearrig, run in a folder outside the source tree, reads its default session and claims
 * from the data dir, says so, and reads the summary below the current folder; the man page
 * and the bash completion hold what they should; an install under DESTDIR lands there and
 * uninstall removes exactly what install wrote. Nothing here reads the source tree's build
 * but through make. The full report (a minute) is not run: `report -o FILE` is refused only
 * after every input of the session has been opened and checked, which is what is shown.
 */
#include "testutil.h"

/* Paths: the temporary folder's are short (/tmp/gearrig-test.XXXXXX/...); the buffers built
 * from them are sized so that none can be cut. */
#define SHORT 512
#define LONG 2048
static char root[SHORT];
static char *tmp;
static char prefix[SHORT], work[SHORT];

/* Run a shell command; its stdout and stderr together in *out (caller frees), its exit
 * status returned. */
static int sh(char **out, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int
sh(char **out, const char *fmt, ...)
{
    char cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    int len = vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    assert_true(len > 0 && (size_t)len < sizeof cmd - 8);
    strcat(cmd, " 2>&1");
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t cap = 4096, n = 0, got;
    char *buf = malloc(cap);
    assert_non_null(buf);
    while ((got = fread(buf + n, 1, cap - n - 1, p)) > 0)
        if ((n += got) == cap - 1) {
            cap *= 2;
            buf = realloc(buf, cap);
            assert_non_null(buf);
        }
    buf[n] = '\0';
    int st = pclose(p);
    *out = buf;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

/* make TARGET with the variables of the build under test, outside the make that runs the
 * tests (its MAKEFLAGS would hand over a job server this process does not hold). The
 * installed copy is linked in this test's own folder (INST), not in $(BUILD)/install: two
 * `make check` of one tree at once (make check-stress) would otherwise link it together. */
static int
make(char **out, const char *target, const char *vars)
{
    const char *build = getenv("GEARRIG_MAKE_VARS");
    return sh(out,
              "cd '%s' && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s %s INST='%s/inst' %s %s",
              root, build ? build : "", tmp, target, vars);
}

static int
group_setup(void **state)
{
    (void)state;
    if (!getcwd(root, sizeof root))
        return -1;
    tmp = tu_tempdir();
    snprintf(prefix, sizeof prefix, "%s/usr", tmp);
    snprintf(work, sizeof work, "%s/work", tmp);
    if (mkdir(work, 0755) != 0)
        return -1;
    char vars[LONG], *out;
    snprintf(vars, sizeof vars, "PREFIX='%s'", prefix);
    int rc = make(&out, "install", vars);
    if (rc != 0)
        fprintf(stderr, "make install failed (%d):\n%s\n", rc, out);
    free(out);
    return rc == 0 ? 0 : -1;
}

static int
group_teardown(void **state)
{
    (void)state;
    char *out;
    sh(&out, "rm -rf '%s'", tmp);
    free(out);
    free(tmp);
    return 0;
}

/* The regular files under dir, one path a line, sorted. */
static char *
files_under(const char *dir)
{
    char *out;
    assert_int_equal(sh(&out, "cd '%s' && find . -type f | LC_ALL=C sort", dir), 0);
    return out;
}

static void
test_install_writes_what_it_lists_and_nothing_else(void **state)
{
    (void)state;
    const char *expect[] = {"bin/gearrig",
                            "lib/libgearrig.a",
                            "include/gearrig/gearset.h",
                            "include/gearrig/datadir.h",
                            "lib/pkgconfig/gearrig.pc",
                            "share/man/man1/gearrig.1",
                            "share/bash-completion/completions/gearrig",
                            "share/gearrig/configs/cl100.ini",
                            "share/gearrig/configs/claims.ini",
                            "share/gearrig/rigdata/gmbp-1.wav",
                            "share/gearrig/rigdata/spectraquest/ATTRIBUTION.md",
                            "share/gearrig/examples/pair.c"};
    for (size_t i = 0; i < sizeof expect / sizeof expect[0]; i++) {
        struct stat st;
        char path[LONG];
        snprintf(path, sizeof path, "%s/%s", prefix, expect[i]);
        if (stat(path, &st) != 0 || !S_ISREG(st.st_mode))
            fail_msg("not installed: %s", expect[i]);
    }
    /* The list names each file found there once, and only those (the list aside). */
    char *found = files_under(prefix), *listed;
    assert_int_equal(sh(&listed,
                        "sed 's|^%s|.|' '%s/share/gearrig/installed-files' | "
                        "(cat; echo ./share/gearrig/installed-files) | LC_ALL=C sort",
                        prefix, prefix),
                     0);
    assert_string_equal(found, listed);
    free(found);
    free(listed);
    /* The headers are include/gearrig's, byte for byte. */
    char *out;
    assert_int_equal(sh(&out, "diff -r '%s/include/gearrig' '%s/include/gearrig'", root, prefix),
                     0);
    free(out);
}

static void
test_a_program_builds_against_the_installed_library_with_pkg_config(void **state)
{
    (void)state;
    char *out;
    int rc = sh(&out,
                "cd '%s' && PKG_CONFIG_PATH='%s/lib/pkgconfig' && export PKG_CONFIG_PATH && "
                "cc -std=c11 -Wall -Wextra -Werror '%s/share/gearrig/examples/pair.c' "
                "$(pkg-config --cflags --libs --static gearrig) -o pair",
                work, prefix, prefix);
    if (rc != 0)
        fail_msg("the example did not build against the installed library:\n%s", out);
    free(out);
    /* No argument: configs/gmbp.ini of the data dir compiled into the installed library. */
    rc = sh(&out, "cd '%s' && env -u GEARRIG_DATADIR ./pair", work);
    if (rc != 0)
        fail_msg("pair failed: %s", out);
    char path[LONG];
    snprintf(path, sizeof path, "GMBP (%s/share/gearrig/configs/gmbp.ini)", prefix);
    tu_assert_contains(out, path);
    /* Base pitch p_b = pi m cos(alpha) of the GMBP pinion, Table 1: m = 2.8040 mm,
     * alpha = 25.8268 deg; printed to 1e-6 mm. */
    const char *pb = strstr(out, "base_pitch_mm ");
    assert_non_null(pb);
    double pi = acos(-1.0), expect_mm = pi * 2.8040 * cos(25.8268 * pi / 180.0);
    assert_true(fabs(strtod(pb + 14, NULL) - expect_mm) < 1e-6);
    free(out);
    /* A config that does not exist is named, as the library names it. */
    rc = sh(&out, "cd '%s' && ./pair no-such.ini", work);
    assert_int_equal(rc, 1);
    tu_assert_contains(out, "'no-such.ini'");
    free(out);
}

static void
test_installed_gearrig_reads_the_installed_defaults_from_any_folder(void **state)
{
    (void)state;
    char *out, expect[LONG], file[LONG];
    /* claims: the data dir's claims file; its summary below the current folder. */
    int rc = sh(&out, "cd '%s' && env -u GEARRIG_DATADIR '%s/bin/gearrig' claims", work, prefix);
    assert_int_equal(rc, 1);
    snprintf(expect, sizeof expect,
             "claims file of the data dir: '%s/share/gearrig/configs/claims.ini'", prefix);
    tu_assert_contains(out, expect);
    tu_assert_contains(out, "(run `gearrig report` first?)");
    tu_assert_contains(out, "'reports/cl100/summary.json'");
    free(out);
    /* A summary there (with no setups: every verdict's data missing) is judged against every
     * claim of the installed claims file, whose statements are those of configs/claims.ini. */
    assert_int_equal(sh(&out,
                        "mkdir -p '%s/reports/cl100' && echo '{\"setups\": []}' >"
                        "'%s/reports/cl100/summary.json'",
                        work, work),
                     0);
    free(out);
    rc = sh(&out, "cd '%s' && env -u GEARRIG_DATADIR '%s/bin/gearrig' claims", work, prefix);
    assert_int_equal(rc, 1);
    tu_assert_contains(out, "differ from their expectation");
    char *claims = tu_read("configs/claims.ini");
    assert_non_null(claims);
    size_t nclaims = 0;
    for (const char *p = claims; (p = strstr(p, "\nstatement = ")); nclaims++) {
        p += 13;
        char statement[400];
        snprintf(statement, sizeof statement, "%.*s", (int)strcspn(p, "\n"), p);
        tu_assert_contains(out, statement);
    }
    assert_true(nclaims >= 1);
    free(claims);
    free(out);
    /* report: the data dir's session, every input of it opened and checked (gear configs,
     * recordings, claims, sweeps) before the destination, a file, is refused. */
    snprintf(file, sizeof file, "%s/a-file", work);
    tu_write(file, "not a report\n");
    rc = sh(&out, "cd '%s' && env -u GEARRIG_DATADIR '%s/bin/gearrig' report -o a-file", work,
            prefix);
    assert_int_equal(rc, 1);
    snprintf(expect, sizeof expect, "session of the data dir: '%s/share/gearrig/configs/cl100.ini'",
             prefix);
    tu_assert_contains(out, expect);
    tu_assert_contains(out, "refusing to replace a file with a report: 'a-file'");
    free(out);
    /* GEARRIG_DATADIR replaces the compiled-in folder. */
    rc = sh(&out, "cd '%s' && GEARRIG_DATADIR=/nonexistent '%s/bin/gearrig' report", work, prefix);
    assert_int_equal(rc, 1);
    tu_assert_contains(out, "'/nonexistent/configs/cl100.ini'");
    free(out);
    /* --help names the data dir. */
    rc = sh(&out, "env -u GEARRIG_DATADIR '%s/bin/gearrig' --help", prefix);
    assert_int_equal(rc, 0);
    snprintf(expect, sizeof expect, "Data dir: %s/share/gearrig ", prefix);
    tu_assert_contains(out, expect);
    free(out);
}

static void
test_the_man_page_and_the_completion_describe_the_commands(void **state)
{
    (void)state;
    char path[LONG];
    snprintf(path, sizeof path, "%s/share/man/man1/gearrig.1", prefix);
    char *man = tu_read(path);
    assert_non_null(man);
    tu_assert_contains(man, ".TH GEARRIG \"1\"");
    tu_assert_contains(man, ".SH ENVIRONMENT");
    tu_assert_contains(man, "GEARRIG_DATADIR");
    tu_assert_contains(man, ".SS \"gearrig sweep\""); /* each command's --help */
    char dd[LONG];
    snprintf(dd, sizeof dd, "%s/share/gearrig", prefix);
    tu_assert_contains(man, dd);
    free(man);
    /* Completion of a subcommand, an option, and an option's words (sweep --help lists
     * --param speed|backlash|damping|bearing-clearance). */
    char *out;
    int rc =
        sh(&out,
           "bash -c '. \"%s/share/bash-completion/completions/gearrig\"; "
           "COMP_WORDS=(gearrig rep); COMP_CWORD=1; _gearrig; echo \"1:${COMPREPLY[*]}\"; "
           "COMP_WORDS=(gearrig claims --su); COMP_CWORD=2; _gearrig; echo \"2:${COMPREPLY[*]}\"; "
           "COMP_WORDS=(gearrig sweep c.ini --param b); COMP_CWORD=4; _gearrig; "
           "echo \"3:${COMPREPLY[*]}\"'",
           prefix);
    assert_int_equal(rc, 0);
    tu_assert_contains(out, "1:report\n");
    tu_assert_contains(out, "2:--summary\n");
    tu_assert_contains(out, "3:backlash bearing-clearance\n");
    free(out);
}

static void
test_destdir_and_uninstall_remove_exactly_what_install_wrote(void **state)
{
    (void)state;
    /* Under DESTDIR, with the same PREFIX (nothing to rebuild): the files land below it, and
     * the list and gearrig.pc name them as they will be once moved into place. */
    char vars[LONG], stage[SHORT + 8], *out;
    snprintf(stage, sizeof stage, "%s/stage", tmp);
    snprintf(vars, sizeof vars, "PREFIX='%s' DESTDIR='%s'", prefix, stage);
    int rc = make(&out, "install", vars);
    if (rc != 0)
        fail_msg("make install DESTDIR failed: %s", out);
    free(out);
    char path[3 * LONG];
    snprintf(path, sizeof path, "%s%s/lib/pkgconfig/gearrig.pc", stage, prefix);
    char *pc = tu_read(path);
    assert_non_null(pc);
    char line[LONG];
    snprintf(line, sizeof line, "prefix=%s\n", prefix);
    tu_assert_contains(pc, line);
    free(pc);
    snprintf(path, sizeof path, "%s%s/share/gearrig/installed-files", stage, prefix);
    char *list = tu_read(path);
    assert_non_null(list);
    snprintf(line, sizeof line, "%s/bin/gearrig\n", prefix);
    tu_assert_contains(list, line);
    free(list);
    rc = make(&out, "uninstall", vars);
    assert_int_equal(rc, 0);
    free(out);
    char *left = files_under(stage);
    assert_string_equal(left, "");
    free(left);
    /* Without DESTDIR: a file added by hand under share/gearrig stays, and nothing else. */
    snprintf(path, sizeof path, "%s/share/gearrig/rigdata/mine.ini", prefix);
    tu_write(path, "[recording]\n");
    snprintf(vars, sizeof vars, "PREFIX='%s'", prefix);
    rc = make(&out, "uninstall", vars);
    assert_int_equal(rc, 0);
    free(out);
    left = files_under(prefix);
    assert_string_equal(left, "./share/gearrig/rigdata/mine.ini\n");
    free(left);
    snprintf(path, sizeof path, "%s/include/gearrig", prefix);
    struct stat st;
    assert_int_not_equal(stat(path, &st), 0); /* gearrig's own folder, emptied, is gone */
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_install_writes_what_it_lists_and_nothing_else),
        cmocka_unit_test(test_a_program_builds_against_the_installed_library_with_pkg_config),
        cmocka_unit_test(test_installed_gearrig_reads_the_installed_defaults_from_any_folder),
        cmocka_unit_test(test_the_man_page_and_the_completion_describe_the_commands),
        cmocka_unit_test(test_destdir_and_uninstall_remove_exactly_what_install_wrote),
    };
    return cmocka_run_group_tests_name("install", tests, group_setup, group_teardown);
}
