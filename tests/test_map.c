/* tests/test_map.c: two-parameter maps (gr_sweep_map_run, gearrig/sweep.h) and `gearrig map`.
 *
 * - The logistic-map flow of test_sweep.c with r = r0 + dr, r0 along x and dr along y:
 *   every grid point has May's period (Nature 261 (1976) 459: 1 below r = 3, 2 up to
 *   1 + sqrt 6, 4 up to 3.5441), the grid kept >= 0.05 from those values; the map is the
 *   same bytes on 1 and 2 threads, each row is gr_sweep_run's sweep at that dr, and a dr
 *   that the setter refuses is a row of failed points naming it.
 * - `gearrig map` on the GMBP config, a 2 x 2 grid of 20 + 32 periods (the command line,
 *   not the dynamics): the CSV's header and rows; usage errors exit 2 naming the value.
 */
#include "testutil.h"
#include "testsys.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/sweep.h"

#include <math.h>
#include <signal.h>

typedef struct {
    double r0, dr;
} logistic2;

static int
rhs(double t, const double *y, double *f, void *user)
{
    const logistic2 *m = user;
    double r = m->r0 + m->dr;
    tsys_map_flow(t, y, f, r * y[0] * (1.0 - y[0]));
    return 0;
}

static int
set_r0(void *user, double v)
{
    ((logistic2 *)user)->r0 = v;
    return GR_OK;
}

static int
set_dr(void *user, double v, void *ctx)
{
    (void)ctx;
    if (v > 0.5)
        return gr_error(GR_EINVAL, "dr too large: '%g'", v);
    ((logistic2 *)user)->dr = v;
    return GR_OK;
}

static const double y0[2] = {0.3, 0.3};

static gr_sweep_map_cfg
map_cfg(void)
{
    gr_sweep_map_cfg c = {.x = {.from = 2.75,
                                .to = 3.35,
                                .steps = 5,
                                .direction = GR_SWEEP_UP,
                                .poincare = {.transient_periods = 200, .sample_periods = 48},
                                .y0 = y0},
                          .y_from = 0.0,
                          .y_to = 0.2,
                          .y_steps = 3,
                          .set_y = set_dr,
                          .y_name = "dr",
                          .threads = 2};
    return c;
}

static int
may_period(double r)
{
    return r < 3.0 ? 1 : r < 1.0 + sqrt(6.0) ? 2 : 4;
}

static void
test_a_logistic_map_grid_has_mays_periods_and_does_not_depend_on_threads(void **state)
{
    (void)state;
    /* r = r0 + dr: r0 = 2.75, 2.9, 3.05, 3.2, 3.35 and dr = 0, 0.02, so r = 2.75 ... 3.37,
     * every value >= 0.05 from r = 3 and from 1 + sqrt 6 (the slowest, 2.92: the fixed
     * point's multiplier -0.92, 0.92^200 = 6e-8 over the transient). */
    gr_system sys = {.n = 2,
                     .rhs = rhs,
                     .next_break = tsys_half_break,
                     .period = 1.0,
                     .set_param = set_r0,
                     .user_size = sizeof(logistic2),
                     .param_name = "r0",
                     .ode = {.method = GR_ODE_BDF, .rtol = 1e-8, .atol = 1e-10}};
    logistic2 m = {0};
    gr_sweep_map_cfg c = map_cfg();
    c.y_to = 0.02;
    c.y_steps = 2;
    gr_sweep_map a, b;
    assert_int_equal(gr_sweep_map_run(&sys, &m, &c, &a), GR_OK);
    assert_int_equal(a.rows, 2);
    for (size_t j = 0; j < a.rows; j++)
        for (size_t k = 0; k < a.row[j].count; k++) {
            const gr_sweep_point *pt = &a.row[j].pts[k];
            assert_int_equal(pt->cls.motion, GR_MOTION_PERIODIC);
            assert_int_equal(pt->cls.period, may_period(pt->param + a.y[j]));
        }
    c.threads = 1;
    assert_int_equal(gr_sweep_map_run(&sys, &m, &c, &b), GR_OK);
    char *dir = tu_tempdir();
    char pa[512], pb[512];
    snprintf(pa, sizeof pa, "%s", tu_path(dir, "a.csv"));
    snprintf(pb, sizeof pb, "%s", tu_path(dir, "b.csv"));
    assert_int_equal(gr_sweep_map_write_csv(&a, pa), GR_OK);
    assert_int_equal(gr_sweep_map_write_csv(&b, pb), GR_OK);
    char *ta = tu_read(pa), *tb = tu_read(pb);
    assert_string_equal(ta, tb);
    tu_assert_contains(ta, "dr,r0,direction,class,period,lambda_max_per_period,");
    /* each row is the one-parameter sweep at its dr */
    logistic2 shifted = {.dr = 0.02};
    gr_sweep s;
    gr_sweep_cfg one = c.x;
    one.threads = 1;
    assert_int_equal(gr_sweep_run(&sys, &shifted, &one, &s), GR_OK);
    for (size_t k = 0; k < s.count; k++) {
        assert_int_equal(s.pts[k].cls.period, a.row[1].pts[k].cls.period);
        tu_assert_near(s.pts[k].y_end[0], a.row[1].pts[k].y_end[0], 0.0);
    }
    gr_sweep_free(&s);
    free(ta);
    free(tb);
    gr_sweep_map_free(&a);
    gr_sweep_map_free(&b);
    tu_rmdir(dir);
}

static void
test_a_refused_y_is_a_row_of_failed_points(void **state)
{
    (void)state;
    gr_system sys = {.n = 2,
                     .rhs = rhs,
                     .next_break = tsys_half_break,
                     .period = 1.0,
                     .set_param = set_r0,
                     .user_size = sizeof(logistic2),
                     .param_name = "r0",
                     .ode = {.method = GR_ODE_BDF, .rtol = 1e-8, .atol = 1e-10}};
    logistic2 m = {0};
    gr_sweep_map_cfg c = map_cfg();
    c.x.steps = 2;
    c.y_to = 1.0; /* dr = 0, 0.5, 1: the last is refused */
    gr_sweep_map a;
    assert_int_equal(gr_sweep_map_run(&sys, &m, &c, &a), GR_OK);
    assert_int_equal(gr_sweep_map_failed(&a), 2);
    assert_int_equal(a.row[2].pts[0].cls.motion, GR_MOTION_FAILED);
    tu_assert_contains(a.row[2].pts[1].error, "dr too large: '1'");
    gr_sweep_map_free(&a);
    c.y_from = 1.0;
    c.y_to = 0.0;
    assert_int_equal(gr_sweep_map_run(&sys, &m, &c, &a), GR_EINVAL);
    c.set_y = NULL;
    assert_int_equal(gr_sweep_map_run(&sys, &m, &c, &a), GR_EINVAL);
}

/* A grid point whose exponent is clearly negative (below -max(0.01, 3 se)) is a sink, not a
 * torus: periodic or unresolved, never quasi-periodic (issue 15). The OSG at Omega 3, e = 0
 * with the default 300 + 100 periods read quasi-periodic before (lambda -0.052 +- 0.005);
 * its orbit is period-1 (Newton finds it stable, tests/test_gear_floquet.c), and the
 * measured scatter resolves it so. A GMBP point after a 20-period transient (lambda -0.17,
 * still closing in: its return distances hundreds of tolerances) stays unresolved, and the
 * note on stderr counts it, naming the config. Checked from the CSV's own numbers. */
static void
test_gearrig_map_classes_contracting_points_periodic_or_unresolved(void **state)
{
    (void)state;
    tu_result r = tu_run("map", "configs/osg.ini", "--x-from", "3", "--x-to", "3", "--x-steps", "1",
                         "--y", "static-error", "--y-from", "0", "--y-to", "0", "--y-steps", "1",
                         "--lyapunov", NULL);
    assert_int_equal(r.status, 0);
    const char *row = strchr(r.out, '\n');
    assert_non_null(row);
    double y, x, lambda, se;
    char cls[32];
    int period;
    if (sscanf(row + 1, "%lf,%lf,up,%31[^,],%d,%lf,%lf", &y, &x, cls, &period, &lambda, &se) != 6)
        fail_msg("row: %s", row + 1);
    if (!(lambda < -fmax(0.01, 3 * se)))
        fail_msg("the case no longer contracts (%g +- %g): choose another", lambda, se);
    if (strcmp(cls, "periodic") != 0 || period != 1)
        fail_msg("OSG at Omega 3: %s, period %d, not period-1", cls, period);
    assert_null(strstr(r.err, "unresolved"));
    tu_run_free(&r);
    r = tu_run("map", "configs/gmbp.ini", "--x-from", "1", "--x-to", "1", "--x-steps", "1", "--y",
               "static-error", "--y-from", "0", "--y-to", "0", "--y-steps", "1",
               "--transient-periods", "20", "--sample-periods", "32", "--lyapunov", NULL);
    assert_int_equal(r.status, 0);
    row = strchr(r.out, '\n');
    assert_non_null(row);
    if (sscanf(row + 1, "%lf,%lf,up,%31[^,],%d,%lf,%lf", &y, &x, cls, &period, &lambda, &se) != 6)
        fail_msg("row: %s", row + 1);
    if (!(lambda < -fmax(0.01, 3 * se)))
        fail_msg("the case no longer contracts (%g +- %g): choose another", lambda, se);
    assert_string_equal(cls, "unresolved");
    tu_assert_contains(r.err, "warning: 1 of 1 grid points unresolved (lambda_max clearly "
                              "negative, no period up to 64 within the measured same-point "
                              "tolerance), the first GMBP at Omega = 1");
    tu_assert_contains(r.err, "'configs/gmbp.ini'");
    tu_run_free(&r);
}

static void
test_gearrig_map_writes_the_grid_and_refuses_bad_ranges(void **state)
{
    (void)state;
    tu_result r = tu_run("map", "configs/gmbp.ini", "--x-from", "1.0", "--x-to", "1.2", "--x-steps",
                         "2", "--y", "static-error", "--y-from", "0", "--y-to", "10", "--y-steps",
                         "2", "--transient-periods", "20", "--sample-periods", "32", "--floquet",
                         "--threads", "2", NULL);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "static_error_um,Omega,direction,class,period,");
    size_t rows = 0;
    for (const char *p = r.out; *p; p++)
        rows += *p == '\n';
    assert_int_equal(rows, 1 + 4);
    tu_assert_contains(r.out, "\n10,1.2,up,");
    assert_null(strstr(r.err, "clearly negative")); /* no exponents, no such warning */
    tu_run_free(&r);
    r = tu_run("map", "configs/gmbp.ini", "--x-from", "1.2", "--x-to", "1.0", "--x-steps", "2",
               "--y", "damping", "--y-from", "0.05", "--y-to", "0.1", "--y-steps", "2", NULL);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "must not exceed its end: '1.2'");
    tu_run_free(&r);
    r = tu_run("map", "configs/gmbp.ini", "--x-from", "1", "--x-to", "1.2", "--x-steps", "2", "--y",
               "mass", "--y-from", "0", "--y-to", "1", "--y-steps", "2", NULL);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "'mass'");
    tu_run_free(&r);
    r = tu_run("map", "no-such.ini", "--x-from", "1", "--x-to", "1.2", "--x-steps", "2", "--y",
               "backlash", "--y-from", "1", "--y-to", "2", "--y-steps", "2", NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "no-such.ini");
    tu_run_free(&r);
    r = tu_run("map", "configs/gmbp.ini", "configs/gmbp.ini", "--x-from", "1", "--x-to", "1.2",
               "--x-steps", "2", "--y", "backlash", "--y-from", "1", "--y-to", "2", "--y-steps",
               "2", NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "the two configs are of the same design: 'GMBP'");
    tu_run_free(&r);
    r = tu_run("map", "configs/gmbp.ini", "--x-from", "1", "--x-to", "1.2", "--x-steps", "2", "--y",
               "backlash", "--y-from", "1", "--y-to", "2", "--y-steps", "2", "--journal", "-",
               NULL);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "--journal and --plot need a file: '-'");
    tu_run_free(&r);
}

static gr_system
logistic_sys(void)
{
    gr_system sys = {.n = 2,
                     .rhs = rhs,
                     .next_break = tsys_half_break,
                     .period = 1.0,
                     .set_param = set_r0,
                     .user_size = sizeof(logistic2),
                     .param_name = "r0",
                     .ode = {.method = GR_ODE_BDF, .rtol = 1e-8, .atol = 1e-10}};
    return sys;
}

/* Run c with a journal at jpath and write its CSV at csv; the points read back from the
 * journal in *resumed. */
static void
journalled_run(const gr_system *sys, gr_sweep_map_cfg c, const char *jpath, const char *csv,
               size_t *resumed)
{
    logistic2 m = {0};
    gr_sweep_journal *jr = gr_sweep_map_journal_open(jpath, sys, &c);
    assert_non_null(jr);
    *resumed = gr_sweep_journal_resumed(jr);
    gr_sweep_map a;
    assert_int_equal(gr_sweep_map_run(sys, &m, &c, &a), GR_OK);
    assert_int_equal(gr_sweep_journal_close(jr), GR_OK);
    assert_int_equal(gr_sweep_map_write_csv(&a, csv), GR_OK);
    gr_sweep_map_free(&a);
}

/* An interruption leaves a journal holding the records written so far and perhaps a line cut
 * short. Made here from a whole journal: its header, the first k records and half of the
 * next. Resumed from it, the map's CSV is the uninterrupted run's byte for byte, with the
 * whole points of those k records read back and none of them journalled again; a journal of
 * another y range is refused, naming its first line and the field that differs. */
static void
test_a_map_resumes_from_the_first_records_of_its_journal_to_the_same_bytes(void **state)
{
    (void)state;
    gr_system sys = logistic_sys();
    gr_sweep_map_cfg c = map_cfg();
    c.x.lyapunov = true; /* a chain part and a whole point per grid point */
    c.x.lyap.periods = 32;
    char *dir = tu_tempdir();
    char *full = strdup(tu_path(dir, "full.journal")), *part = strdup(tu_path(dir, "part.journal"));
    char *ref = strdup(tu_path(dir, "ref.csv")), *got = strdup(tu_path(dir, "got.csv"));
    char *plain = strdup(tu_path(dir, "plain.csv"));
    size_t resumed = 0;
    journalled_run(&sys, c, full, ref, &resumed);
    assert_int_equal(resumed, 0);
    /* the journal does not change the numbers: the same map without one */
    logistic2 m = {0};
    gr_sweep_map a;
    assert_int_equal(gr_sweep_map_run(&sys, &m, &c, &a), GR_OK);
    assert_int_equal(gr_sweep_map_write_csv(&a, plain), GR_OK);
    gr_sweep_map_free(&a);
    char *want = tu_read(ref), *want_plain = tu_read(plain);
    assert_string_equal(want, want_plain);
    char *text = tu_read(full);
    assert_non_null(text);
    size_t lines = 0;
    for (const char *q = text; *q; q++)
        lines += *q == '\n';
    assert_int_equal(lines, 1 + 2 * 15); /* header, 3 x 5 points with a chain part each */
    for (size_t k = 1; k < lines - 1; k += 7) {
        /* header + k records + half a line */
        const char *end = text;
        size_t wholes = 0;
        for (size_t l = 0; l < 1 + k; l++)
            end = strchr(end, '\n') + 1;
        for (const char *q = strchr(text, '\n') + 1; q < end; q = strchr(q, '\n') + 1) {
            /* "row J point ..." or "row J chain ..." */
            assert_int_equal(strncmp(q, "row ", 4), 0);
            const char *kind = strchr(q + 4, ' ') + 1;
            wholes += strncmp(kind, "point ", 6) == 0;
        }
        const char *next_nl = strchr(end, '\n');
        size_t keep = (size_t)(end - text) + (size_t)(next_nl - end) / 2;
        char *cut = strndup(text, keep);
        tu_write(part, cut);
        free(cut);
        journalled_run(&sys, c, part, got, &resumed);
        assert_int_equal(resumed, wholes);
        char *have = tu_read(got);
        assert_string_equal(have, want);
        free(have);
        /* every record once: the resumed ones were not journalled again */
        char *j = tu_read(part);
        size_t jl = 0;
        for (const char *q = j; *q; q++)
            jl += *q == '\n';
        assert_int_equal(jl, lines);
        free(j);
    }
    /* another y range: refused, naming the journal's first line and the field */
    c.y_to = 0.3;
    assert_null(gr_sweep_map_journal_open(full, &sys, &c));
    assert_int_equal(gr_error_code(), GR_EFORMAT);
    tu_assert_contains(gr_error_msg(), ":1: journal written by a sweep with other settings");
    tu_assert_contains(gr_error_msg(), "first difference at y_to");
    /* a sweep's journal is not a map's */
    gr_sweep_cfg one = map_cfg().x;
    char *sj = strdup(tu_path(dir, "sweep.journal"));
    gr_sweep_journal *jr = gr_sweep_journal_open(sj, &sys, &one);
    assert_non_null(jr);
    assert_int_equal(gr_sweep_journal_close(jr), GR_OK);
    c = map_cfg();
    assert_null(gr_sweep_map_journal_open(sj, &sys, &c));
    tu_assert_contains(gr_error_msg(), "first difference at map");
    free(sj);
    free(text);
    free(want);
    free(want_plain);
    free(full);
    free(part);
    free(ref);
    free(got);
    free(plain);
    tu_rmdir(dir);
}

#define MAP_ARGS(csvp)                                                                             \
    "map", "configs/gmbp.ini", "--x-from", "1.0", "--x-to", "1.4", "--x-steps", "3", "--y",        \
        "static-error", "--y-from", "0", "--y-to", "10", "--y-steps", "2", "--transient-periods",  \
        "20", "--sample-periods", "32", "--lyapunov", "--threads", "2", "--csv", csvp

/* `gearrig map --journal`, stopped by GEARRIG_JOURNAL_STOP_AFTER=3 right after its third
 * journal line (SIGSTOP: the test acts on that event, not on a time) and killed there, then
 * run again: the CSV is the uninterrupted run's byte for byte, and the journal keeps each
 * record once. A journal of another y range is refused, exit 1, naming its first line. */
static void
test_gearrig_map_killed_resumes_from_its_journal_to_the_same_csv(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *ref = strdup(tu_path(dir, "ref.csv")), *csv = strdup(tu_path(dir, "got.csv"));
    char *jpath = strdup(tu_path(dir, "map.journal")), *err = strdup(tu_path(dir, "err"));
    tu_result r = tu_run(MAP_ARGS(ref), NULL);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    const char *argv[] = {tu_program(), MAP_ARGS(csv), "--journal", jpath, NULL};
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int null = open("/dev/null", O_RDWR), fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(null, 0);
        dup2(null, 1);
        dup2(fe, 2);
        setenv("GEARRIG_JOURNAL_STOP_AFTER", "3", 1);
        execv(argv[0], (char *const *)(uintptr_t)argv);
        _exit(127);
    }
    int st = 0;
    assert_int_equal(waitpid(pid, &st, WUNTRACED), pid);
    assert_true(WIFSTOPPED(st)); /* not finished: stopped after its third record */
    assert_int_equal(kill(pid, SIGKILL), 0);
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFSIGNALED(st));
    char *j = tu_read(jpath);
    size_t lines = 0;
    for (const char *q = j; *q; q++)
        lines += *q == '\n';
    assert_int_equal(lines, 1 + 3);
    free(j);
    assert_null(tu_read(csv)); /* the table comes whole at the end, or not at all */
    r = tu_run(MAP_ARGS(csv), "--journal", jpath, NULL);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    char *want = tu_read(ref), *got = tu_read(csv);
    assert_non_null(got);
    assert_string_equal(got, want);
    j = tu_read(jpath);
    lines = 0;
    for (const char *q = j; *q; q++)
        lines += *q == '\n';
    assert_int_equal(lines, 1 + 2 * 6); /* a chain part and a whole point per grid point */
    free(j);
    r = tu_run("map", "configs/gmbp.ini", "--x-from", "1.0", "--x-to", "1.4", "--x-steps", "3",
               "--y", "static-error", "--y-from", "0", "--y-to", "20", "--y-steps", "2",
               "--transient-periods", "20", "--sample-periods", "32", "--lyapunov", "--csv", csv,
               "--journal", jpath, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "map.journal:1: journal written by a sweep with other settings");
    tu_assert_contains(r.err, "first difference at y_to");
    tu_run_free(&r);
    free(want);
    free(got);
    free(ref);
    free(csv);
    free(jpath);
    free(err);
    tu_rmdir(dir);
}

/* The figure's category of a CSV row, from the class and period columns. */
static const char *
category_of(const char *cls, int period)
{
    if (strcmp(cls, "periodic") == 0)
        return period == 1 ? "period-1" : period == 2 ? "period-2" : "period-3 or more";
    return cls; /* quasi-periodic, chaotic, unsettled, failed: the same words */
}

/* `gearrig map A B --plot f.png`: both designs side by side; f.json gives for each panel its
 * design, the cell edges (half a step beyond the grid: 1.0 - 0.1 to 1.4 + 0.1 and -5 to 15)
 * and every cell's lambda_max and class, which must be the CSV's values exactly (the CSV's
 * %.17g read back), cell by cell. */
static void
test_gearrig_map_plot_draws_the_csv_values_of_both_designs(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *csv = strdup(tu_path(dir, "m.csv")), *png = strdup(tu_path(dir, "m.png"));
    char *js = strdup(tu_path(dir, "m.json"));
    tu_result r = tu_run("map", "configs/osg.ini", "configs/gmbp.ini", "--x-from", "1.0", "--x-to",
                         "1.4", "--x-steps", "3", "--y", "static-error", "--y-from", "0", "--y-to",
                         "10", "--y-steps", "2", "--transient-periods", "20", "--sample-periods",
                         "32", "--lyapunov", "--threads", "2", "--csv", csv, "--plot", png, NULL);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    char *text = tu_read(csv), *desc = tu_read(js), *img = tu_read(png);
    assert_non_null(text);
    assert_non_null(desc);
    assert_non_null(img);
    assert_int_equal(memcmp(img, "\x89PNG", 4), 0);
    gr_json *d = gr_json_parse(desc);
    assert_non_null(d);
    assert_string_equal(gr_json_string(gr_json_get(d, "kind")), "heatmaps");
    const gr_json *panels = gr_json_get(d, "panels");
    assert_int_equal(gr_json_size(panels), 2);
    const char *names[2] = {"OSG", "GMBP"};
    for (size_t p = 0; p < 2; p++) {
        const gr_json *po = gr_json_at(panels, p);
        assert_string_equal(gr_json_string(gr_json_get(po, "title")), names[p]);
        double v;
        assert_true(gr_json_number(gr_json_get(po, "nx"), &v) && v == 3);
        assert_true(gr_json_number(gr_json_get(po, "ny"), &v) && v == 2);
        const gr_json *xr = gr_json_get(po, "x_range"), *yr = gr_json_get(po, "y_range");
        assert_true(gr_json_number(gr_json_at(xr, 0), &v));
        tu_assert_near(v, 0.9, 1e-12);
        assert_true(gr_json_number(gr_json_at(xr, 1), &v));
        tu_assert_near(v, 1.5, 1e-12);
        assert_true(gr_json_number(gr_json_at(yr, 0), &v));
        tu_assert_near(v, -5.0, 1e-12);
        assert_true(gr_json_number(gr_json_at(yr, 1), &v));
        tu_assert_near(v, 15.0, 1e-12);
    }
    assert_non_null(strstr(text, "design,static_error_um,Omega,direction,class,period,"
                                 "lambda_max_per_period,"));
    size_t seen[2] = {0, 0};
    for (const char *line = strchr(text, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
        char design[16], cls[32];
        double y, x, lambda;
        int period;
        /* design,y,Omega,direction,class,period,lambda,... */
        assert_int_equal(sscanf(line, "%15[^,],%lf,%lf,up,%31[^,],%d,%lf,", design, &y, &x, cls,
                                &period, &lambda),
                         6);
        size_t p = strcmp(design, "OSG") == 0 ? 0 : 1;
        assert_string_equal(design, names[p]);
        const gr_json *po = gr_json_at(panels, p);
        size_t k = seen[p]++; /* the CSV lists the cells row by row, as the figure does */
        double z;
        assert_true(gr_json_number(gr_json_at(gr_json_get(po, "z"), k), &z));
        assert_true(z == lambda);
        assert_string_equal(gr_json_string(gr_json_at(gr_json_get(po, "category"), k)),
                            category_of(cls, period));
    }
    assert_int_equal(seen[0], 6);
    assert_int_equal(seen[1], 6);
    gr_json_destroy(d);
    free(text);
    free(desc);
    free(img);
    free(csv);
    free(png);
    free(js);
    tu_rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_logistic_map_grid_has_mays_periods_and_does_not_depend_on_threads),
        cmocka_unit_test(test_a_refused_y_is_a_row_of_failed_points),
        cmocka_unit_test(test_gearrig_map_writes_the_grid_and_refuses_bad_ranges),
        cmocka_unit_test(test_gearrig_map_classes_contracting_points_periodic_or_unresolved),
        cmocka_unit_test(
            test_a_map_resumes_from_the_first_records_of_its_journal_to_the_same_bytes),
        cmocka_unit_test(test_gearrig_map_killed_resumes_from_its_journal_to_the_same_csv),
        cmocka_unit_test(test_gearrig_map_plot_draws_the_csv_values_of_both_designs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
