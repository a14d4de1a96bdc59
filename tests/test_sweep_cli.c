/* tests/test_sweep_cli.c: what `gearrig sweep` and `gearrig orbit` refuse, and when.
 *
 * Runs the built program ($GEARRIG). Bad counts, ranges and options are usage errors (exit 2)
 * quoting the value at fault, before any computing; an output whose folder is missing fails
 * (exit 1) before the sweep starts; a journal is resumed only by a sweep of the same config,
 * load and settings; stdout holds one output alone. The sweeps here are one or two points
 * with 20-period transients: what is tested is the command line, not the dynamics.
 */
#include "testutil.h"

#include <stdbool.h>
#include <string.h>
#include <time.h>

/* gearrig with args (NULL-terminated, at most 28). */
static tu_result
run_args(const char *const *a)
{
    const char *v[30] = {0};
    for (int i = 0; i < 29 && a[i]; i++)
        v[i] = a[i];
    return tu_run(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12],
                  v[13], v[14], v[15], v[16], v[17], v[18], v[19], v[20], v[21], v[22], v[23],
                  v[24], v[25], v[26], v[27], v[28], NULL);
}

/* A short damping sweep of config, two points, on threads threads, with up to four more
 * arguments (a NULL ends them early). */
static tu_result
sweep_on(const char *config, const char *threads, const char *e1, const char *e2, const char *e3,
         const char *e4)
{
    const char *a[] = {"sweep",
                       config,
                       "--param",
                       "damping",
                       "--from",
                       "0.05",
                       "--to",
                       "0.1",
                       "--steps",
                       "2",
                       "--omega",
                       "1.1",
                       "--transient-periods",
                       "20",
                       "--sample-periods",
                       "32",
                       "--threads",
                       threads,
                       e1,
                       e2,
                       e3,
                       e4,
                       NULL};
    return run_args(a);
}

/* The same on two threads. */
static tu_result
sweep4(const char *config, const char *e1, const char *e2, const char *e3, const char *e4)
{
    return sweep_on(config, "2", e1, e2, e3, e4);
}

/* Exit 2 with the option and the value at fault named, nothing on stdout. */
static void
assert_usage(tu_result r, const char *what)
{
    if (r.status != 2)
        fail_msg("exit %d, expected 2 (%s); stderr: %s", r.status, what, r.err);
    tu_assert_contains(r.err, what);
    assert_string_equal(r.out, "");
    tu_run_free(&r);
}

static void
test_counts_out_of_range_or_not_whole_are_usage_errors_quoting_the_value(void **state)
{
    (void)state;
    const char *g = "configs/gmbp.ini";
    /* libgomp crashed at 100000 threads and failed at 40000; 3e9 overflowed an int. */
    assert_usage(sweep4(g, "--threads", "100000", NULL, NULL), "--threads must be a whole "
                                                               "number from 0 to 1024: '100000'");
    assert_usage(sweep4(g, "--threads", "3e9", NULL, NULL), "--threads");
    assert_usage(sweep4(g, "--threads", "1.7", NULL, NULL), "'1.7'");
    assert_usage(sweep4(g, "--threads", "-1", NULL, NULL), "'-1'");
    assert_usage(sweep4(g, "--transient-periods", "1.5", NULL, NULL),
                 "--transient-periods must be a whole number");
    assert_usage(sweep4(g, "--sample-periods", "32.5", NULL, NULL), "'32.5'");
    /* 2 x 16, the longest period looked for: 31 is one short. */
    assert_usage(sweep4(g, "--sample-periods", "31", NULL, NULL),
                 "--sample-periods must be a whole number from 32");
    assert_usage(sweep4(g, "--sample-periods", "8", NULL, NULL), "'8'");
    assert_usage(sweep4(g, "--lyapunov-periods", "-4", NULL, NULL),
                 "--lyapunov-periods must be a whole number from 0");
    /* steps is given twice: getopt keeps the last. */
    assert_usage(sweep4(g, "--steps", "99999999999", NULL, NULL),
                 "--steps must be a whole number from 1 to 1000000: '99999999999'");
    assert_usage(sweep4(g, "--chains", "5", NULL, NULL), "--chains must be a whole number from "
                                                         "1 to 2: '5'");
}

static void
test_ranges_given_downward_or_outside_the_domain_are_usage_errors(void **state)
{
    (void)state;
    /* "up" names the way from --from to --to: a range given the other way round would
     * label a decreasing parameter "up". */
    const char *down[] = {
        "sweep", "configs/gmbp.ini", "--param", "speed",       "--from", "2", "--to",
        "1",     "--steps",          "4",       "--direction", "both",   NULL};
    assert_usage(run_args(down), "--from must not exceed --to");
    /* Wholly outside the domain: Omega > 0, damping ratio in [0, 1]. */
    const char *speed[] = {"sweep", "configs/gmbp.ini", "--param", "speed", "--from", "-2", "--to",
                           "-1",    "--steps",          "3",       NULL};
    assert_usage(run_args(speed), "Omega must lie in (0, 100)");
    const char *damp[] = {
        "sweep", "configs/gmbp.ini", "--param", "damping", "--from", "1.2", "--to",
        "1.5",   "--steps",          "3",       NULL};
    assert_usage(run_args(damp), "damping ratio must lie in [0, 1]");
    /* --omega: its range, and no --omega where --param speed sweeps it. */
    const char *om[] = {"sweep", "configs/gmbp.ini", "--param", "damping", "--from", "0.05", "--to",
                        "0.1",   "--steps",          "2",       "--omega", "-3",     NULL};
    assert_usage(run_args(om), "--omega: Omega must lie in (0, 100): '-3'");
    const char *oms[] = {"sweep", "configs/gmbp.ini", "--param", "speed",   "--from", "1", "--to",
                         "2",     "--steps",          "2",       "--omega", "1.5",    NULL};
    assert_usage(run_args(oms), "--omega sets the base speed");
    /* Two outputs cannot share stdout (--csv - beside --json: test_cli.c). */
    assert_usage(sweep4("configs/gmbp.ini", "--points", "-", "--json", NULL), "stdout");
}

/* A base Omega from the config's [operating] speed_rpm outside the (0, 100) that --omega
 * takes is refused before the sweep, naming the config (#18, item 12: 999999 rpm gives
 * Omega about 104 on the GMBP); --omega sets the base point instead, and then it runs. */
static void
test_a_config_speed_outside_the_omega_range_is_refused_naming_it(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *text = tu_read("configs/gmbp.ini"), *cfg = strdup(tu_path(dir, "fast.ini"));
    assert_non_null(text);
    FILE *f = fopen(cfg, "w");
    assert_non_null(f);
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n"))
        fprintf(f, "%s\n", strncmp(line, "speed_rpm", 9) == 0 ? "speed_rpm = 999999" : line);
    assert_int_equal(fclose(f), 0);
    const char *a[] = {"sweep", cfg,   "--param", "damping", "--from", "0.05",
                       "--to",  "0.1", "--steps", "2",       NULL};
    tu_result r = run_args(a);
    if (r.status != 1)
        fail_msg("exit %d, expected 1; stderr: %s", r.status, r.err);
    tu_assert_contains(r.err, "[operating] speed_rpm gives Omega = ");
    tu_assert_contains(r.err, "outside the (0, 100)");
    tu_assert_contains(r.err, cfg);
    tu_run_free(&r);
    r = sweep4(cfg, NULL, NULL, NULL, NULL);
    if (r.status != 0)
        fail_msg("with --omega: exit %d; stderr: %s", r.status, r.err);
    tu_run_free(&r);
    free(text);
    free(cfg);
    tu_rmdir(dir);
}

/* An output in a missing folder fails at once, naming it, not after the sweep. The sweep
 * asked for (2 x 3000 periods at about 1200 steps each) would take tens of seconds. */
static void
test_an_output_in_a_missing_folder_fails_before_the_sweep(void **state)
{
    (void)state;
    const char *opts[] = {"--csv", "--points", "--journal"};
    for (int i = 0; i < 3; i++) {
        const char *a[] = {"sweep",
                           "configs/gmbp.ini",
                           "--param",
                           "damping",
                           "--from",
                           "0.05",
                           "--to",
                           "0.1",
                           "--steps",
                           "2",
                           "--transient-periods",
                           "3000",
                           "--sample-periods",
                           "32",
                           opts[i],
                           "/nonexistent-gr/x.csv",
                           NULL};
        time_t t0 = time(NULL);
        tu_result r = run_args(a);
        assert_int_equal(r.status, 1);
        tu_assert_contains(r.err, "output folder does not exist: '/nonexistent-gr/x.csv'");
        assert_true(time(NULL) - t0 < 5);
        tu_run_free(&r);
    }
    /* A regular file where the folder should be. */
    const char *a[] = {"sweep",   "configs/gmbp.ini",
                       "--param", "damping",
                       "--from",  "0.05",
                       "--to",    "0.1",
                       "--steps", "2",
                       "--csv",   "configs/gmbp.ini/x.csv",
                       NULL};
    tu_result r = run_args(a);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "not a folder: 'configs/gmbp.ini/x.csv'");
    tu_run_free(&r);
}

/* The journal's first line holds the config's hash, the load held and the base point: a
 * journal of the power-held sweep does not resume a constant-torque one, nor one of a
 * config with another bearing damping; the same sweep on other threads resumes it. */
static void
test_a_journal_resumes_only_the_same_config_and_load(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *jpath = strdup(tu_path(dir, "j")), *a = strdup(tu_path(dir, "a.csv"));
    char *b = strdup(tu_path(dir, "b.csv")), *cfg2 = strdup(tu_path(dir, "g2.ini"));
    tu_result r = sweep4("configs/gmbp.ini", "--journal", jpath, "--csv", a);
    if (r.status != 0)
        fail_msg("sweep failed: %s", r.err);
    tu_run_free(&r);
    char where[600];
    snprintf(where, sizeof where, "%s:1: journal written by a sweep with other settings", jpath);
    /* A speed sweep from the config's own speed: power held or torque held start from the
     * same static state (the torques agree at the base speed) and part at every point. */
    char *jspeed = strdup(tu_path(dir, "js"));
    const char *sp[] = {"sweep",
                        "configs/gmbp.ini",
                        "--param",
                        "speed",
                        "--from",
                        "1",
                        "--to",
                        "1.2",
                        "--steps",
                        "2",
                        "--transient-periods",
                        "20",
                        "--sample-periods",
                        "32",
                        "--journal",
                        jspeed,
                        "--csv",
                        b,
                        NULL};
    r = run_args(sp);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    const char *ct[] = {"sweep",
                        "configs/gmbp.ini",
                        "--param",
                        "speed",
                        "--from",
                        "1",
                        "--to",
                        "1.2",
                        "--steps",
                        "2",
                        "--transient-periods",
                        "20",
                        "--sample-periods",
                        "32",
                        "--journal",
                        jspeed,
                        "--constant-torque",
                        NULL};
    r = run_args(ct);
    assert_int_equal(r.status, 1);
    char wheres[600];
    snprintf(wheres, sizeof wheres, "%s:1: journal written by a sweep with other settings", jspeed);
    tu_assert_contains(r.err, wheres);
    tu_assert_contains(r.err, "first difference at load");
    tu_run_free(&r);
    free(jspeed);
    /* The same config with one value changed. */
    char *text = tu_read("configs/gmbp.ini");
    assert_non_null(text);
    char *p = strstr(text, "\nbearing_damping_ratio");
    assert_non_null(p);
    char *eol = strchr(p + 1, '\n');
    size_t head = (size_t)(p - text) + 1;
    char *changed = malloc(strlen(text) + 64);
    snprintf(changed, strlen(text) + 64, "%.*sbearing_damping_ratio = 0.2%s", (int)head, text,
             eol ? eol : "\n");
    tu_write(cfg2, changed);
    free(changed);
    free(text);
    r = sweep4(cfg2, "--journal", jpath, NULL, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, where);
    tu_assert_contains(r.err, "first difference at config_fnv1a64");
    tu_run_free(&r);
    /* The thread count decides nothing: resumed, to the same bytes. */
    r = sweep_on("configs/gmbp.ini", "1", "--journal", jpath, "--csv", b);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    char *ta = tu_read(a), *tb = tu_read(b);
    assert_non_null(ta);
    assert_non_null(tb);
    assert_string_equal(ta, tb);
    free(ta);
    free(tb);
    free(jpath);
    free(a);
    free(b);
    free(cfg2);
    tu_rmdir(dir);
}

/* A failed point has no samples: its DTE columns read "-", never "inf -inf". */
static void
test_a_failed_point_shows_dashes_for_its_dte_range(void **state)
{
    (void)state;
    const char *a[] = {"sweep",
                       "configs/gmbp.ini",
                       "--param",
                       "damping",
                       "--from",
                       "1",
                       "--to",
                       "1.1",
                       "--steps",
                       "2",
                       "--omega",
                       "1.1",
                       "--transient-periods",
                       "20",
                       "--sample-periods",
                       "32",
                       "--threads",
                       "1",
                       "--allow-failed",
                       NULL};
    tu_result r = run_args(a);
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.out, "inf"));
    const char *row = strstr(r.out, "\n         1.1   up failed");
    assert_non_null(row);
    /* period 0, then "-" for the minimum, the maximum and the exponent */
    tu_assert_contains(row, "failed               0            -            -              -");
    tu_run_free(&r);
}

/* --csv -: stdout holds the CSV alone (the text table would break a reader of it). */
static void
test_a_csv_on_stdout_is_alone_there(void **state)
{
    (void)state;
    tu_result r = sweep4("configs/gmbp.ini", "--csv", "-", NULL, NULL);
    assert_int_equal(r.status, 0);
    assert_memory_equal(r.out, "damping_ratio,direction,class,", 30);
    assert_null(strstr(r.out, "GMBP: sweep"));
    int lines = 0;
    for (const char *p = r.out; (p = strchr(p, '\n')); p++)
        lines++;
    assert_int_equal(lines, 3); /* header and two points */
    tu_run_free(&r);
}

/* The default is two chains, whatever the threads: the same table as --chains 2 on one
 * thread, and a one-step sweep (which cannot hold two) runs as one chain. */
static void
test_the_default_is_two_chains_and_one_for_one_step(void **state)
{
    (void)state;
    const char *g = "configs/gmbp.ini";
    tu_result a = sweep4(g, "--csv", "-", NULL, NULL);
    tu_result b = sweep4(g, "--csv", "-", "--chains", "2");
    assert_int_equal(a.status, 0);
    assert_int_equal(b.status, 0);
    assert_string_equal(a.out, b.out);
    const char *one[] = {"sweep",
                         g,
                         "--param",
                         "damping",
                         "--from",
                         "0.05",
                         "--to",
                         "0.05",
                         "--steps",
                         "1",
                         "--omega",
                         "1.1",
                         "--transient-periods",
                         "20",
                         "--sample-periods",
                         "32",
                         "--csv",
                         "-",
                         NULL};
    tu_result c = run_args(one);
    assert_int_equal(c.status, 0);
    tu_assert_contains(c.out, "0.050000000000000003,up,");
    tu_run_free(&a);
    tu_run_free(&b);
    tu_run_free(&c);
}

/* With a 20-period transient the GMBP at Omega 1 is still contracting: lambda_max about
 * -0.17 per period, far beyond its standard error, while its section does not repeat (its
 * return distances hundreds of tolerances, measured scatter included). A torus has
 * lambda_max = 0, so it is no torus: unresolved, never quasi-periodic (issue 15), and a
 * one-line note counts it. */
static void
test_a_point_with_a_clearly_negative_exponent_and_no_period_is_unresolved(void **state)
{
    (void)state;
    const char *a[] = {"sweep",
                       "configs/gmbp.ini",
                       "--param",
                       "speed",
                       "--from",
                       "1",
                       "--to",
                       "1",
                       "--steps",
                       "1",
                       "--transient-periods",
                       "20",
                       "--sample-periods",
                       "32",
                       "--lyapunov",
                       "--json",
                       NULL};
    tu_result r = run_args(a);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "\"unresolved\"");
    assert_null(strstr(r.out, "quasi-periodic"));
    tu_assert_contains(r.err, "gearrig: warning: 1 of 1 sweep points unresolved (lambda_max "
                              "clearly negative, no period up to 64 within the measured "
                              "same-point tolerance), the first at speed = 1");
    tu_run_free(&r);
}

static tu_result
orbit3(const char *param, const char *e1, const char *e2, const char *e3, const char *e4)
{
    const char *a[] = {"orbit",
                       "configs/gmbp.ini",
                       "--param",
                       param,
                       "--value",
                       "0.7",
                       "--transient-periods",
                       "10",
                       e1,
                       e2,
                       e3,
                       e4,
                       NULL};
    return run_args(a);
}

/* The CSV's floquet_verdict column of every row, 0-based field k of the header's names. */
static void
assert_verdicts(const char *csv, bool want)
{
    const char *nl = strchr(csv, '\n');
    assert_non_null(nl);
    int col = -1, k = 0;
    for (const char *p = csv; p < nl; k++) {
        size_t n = strcspn(p, ",\n");
        if (n == strlen("floquet_verdict") && strncmp(p, "floquet_verdict", n) == 0)
            col = k;
        p += n + (p[n] == ',');
        if (p[-1] != ',')
            break;
    }
    assert_true(col >= 0);
    int rows = 0;
    for (const char *row = nl + 1; *row; rows++) {
        const char *f = row;
        for (int i = 0; i < col; i++)
            f = strchr(f, ',') + 1;
        size_t n = strcspn(f, ",\n");
        if (want) {
            bool named = false;
            const char *names[] = {"stable", "weakly-stable", "unstable", "undecided"};
            for (size_t i = 0; i < 4; i++)
                named = named || (n == strlen(names[i]) && strncmp(f, names[i], n) == 0);
            if (!named)
                fail_msg("row %d: floquet_verdict '%.*s'", rows, (int)n, f);
        } else {
            assert_int_equal(n, 0);
        }
        row = strchr(row, '\n');
        row = row ? row + 1 : "";
    }
    assert_int_equal(rows, 2);
}

static void
test_floquet_fills_the_verdict_of_every_point_and_only_when_asked(void **state)
{
    (void)state;
    tu_result r = sweep4("configs/gmbp.ini", "--floquet", "--csv", "-", NULL);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_verdicts(r.out, true);
    tu_run_free(&r);
    r = sweep4("configs/gmbp.ini", "--csv", "-", NULL, NULL);
    assert_int_equal(r.status, 0);
    assert_verdicts(r.out, false);
    tu_run_free(&r);
}

static void
test_orbit_refuses_too_few_periods_and_names_each_option(void **state)
{
    (void)state;
    /* 16 periods classified as "unsettled, period 0" what 32 call period 1: 32 = 2 x 16 is
     * the least for the longest period looked for. */
    assert_usage(orbit3("damping", "--periods", "16", NULL, NULL),
                 "--periods must be a whole number from 32");
    assert_usage(orbit3("damping", "--periods", "3", NULL, NULL), "'3'");
    /* The message names the option at fault, not always --periods. */
    assert_usage(orbit3("damping", "--per-period", "4", NULL, NULL),
                 "--per-period must be a whole number from 8 to 10000000: '4'");
    assert_usage(orbit3("damping", "--transient-periods", "1.5", NULL, NULL),
                 "--transient-periods must be a whole number");
    assert_usage(orbit3("damping", "--periods", "1000", "--per-period", "100000"),
                 "--periods times --per-period");
    assert_usage(orbit3("damping", "--omega", "-3", NULL, NULL), "--omega: Omega must lie in");
    assert_usage(orbit3("speed", "--omega", "1.2", NULL, NULL), "--omega sets the base speed");
    assert_usage(orbit3("damping", "--value", "1.5", NULL, NULL), "--value: damping ratio");
    /* -o naming a regular file: not a folder, rather than a missing one (the words of
     * simulate's -o); a missing one is said to be missing. */
    tu_result r = orbit3("damping", "-o", "configs/gmbp.ini", NULL, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "output path is not a folder: 'configs/gmbp.ini'");
    tu_run_free(&r);
    r = orbit3("damping", "-o", "configs/no-such-folder", NULL, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "output folder does not exist: 'configs/no-such-folder'");
    tu_run_free(&r);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counts_out_of_range_or_not_whole_are_usage_errors_quoting_the_value),
        cmocka_unit_test(test_ranges_given_downward_or_outside_the_domain_are_usage_errors),
        cmocka_unit_test(test_a_config_speed_outside_the_omega_range_is_refused_naming_it),
        cmocka_unit_test(test_an_output_in_a_missing_folder_fails_before_the_sweep),
        cmocka_unit_test(test_a_journal_resumes_only_the_same_config_and_load),
        cmocka_unit_test(test_a_failed_point_shows_dashes_for_its_dte_range),
        cmocka_unit_test(test_a_csv_on_stdout_is_alone_there),
        cmocka_unit_test(test_the_default_is_two_chains_and_one_for_one_step),
        cmocka_unit_test(test_a_point_with_a_clearly_negative_exponent_and_no_period_is_unresolved),
        cmocka_unit_test(test_floquet_fills_the_verdict_of_every_point_and_only_when_asked),
        cmocka_unit_test(test_orbit_refuses_too_few_periods_and_names_each_option),
    };
    return cmocka_run_group_tests_name("sweep_cli", tests, NULL, NULL);
}
