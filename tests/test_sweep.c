/* tests/test_sweep.c: the sweep engine on systems with known answers.
 *
 * - The logistic-map flow of test_poincare.c (its time-1 map is x -> r x (1 - x) to double
 *   precision) swept over r: the cascade's ranges are closed form or published (May,
 *   Nature 261 (1976) 459): a fixed point below r = 3, period-2 up to 1 + sqrt(6) = 3.4495,
 *   period-4 up to 3.5441. Grid points are kept >= 0.05 away from those values, where the
 *   convergence (multiplier -> +-1) would need far longer transients.
 * - The same sweep with 1 and with 2 threads writes byte-identical CSV files.
 * - On two threads, a thread running a chain runs nothing else until the chain ends (the
 *   order of events, not times).
 * - The Floquet check (gr_sweep_cfg.floquet) on the same flow at r = 2.905-3.095 with a
 *   short transient: the samples alone misread points near r = 3, where the multiplier is
 *   near -1; with the check each point has May's period and the closed-form multiplier
 *   (2 - r, or 4 + 2r - r^2 for the pair) within its own error estimate, or is unsettled
 *   beside the fixed point that has just become unstable, in either sweep direction.
 * - The hardening Duffing oscillator x'' + 2 zeta x' + x + beta x^3 = F cos(W t) swept up
 *   and down in W: inside its bistable range the upward sweep stays on the large branch
 *   and the downward one on the small branch (hysteresis), each matching the harmonic
 *   balance amplitude, A^2 [(1 + 3/4 beta A^2 - W^2)^2 + (2 zeta W)^2] = F^2, solved here by
 *   bisection; one-harmonic balance neglects the third harmonic, ~ beta A^3 / (4 * 8 W^2)
 *   ~ 2 % of A here, so amplitudes are compared within 5 %.
 */
#include "testutil.h"
#include "testsys.h"

#include "gearrig/error.h"
#include "gearrig/hash.h"
#include "gearrig/sweep.h"
#include "gearrig/units.h"

#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* ---- the logistic-map flow ---- */

typedef struct {
    double r;
} logistic;

static int
logistic_rhs(double t, const double *y, double *f, void *user)
{
    const logistic *m = user;
    tsys_map_flow(t, y, f, m->r * y[0] * (1.0 - y[0]));
    return 0;
}

static int
logistic_set(void *user, double value)
{
    if (!(value > 0.0 && value <= 4.0))
        return gr_error(GR_EINVAL, "logistic r out of range (0, 4]: '%g'", value);
    ((logistic *)user)->r = value;
    return GR_OK;
}

static const char *const logistic_names[] = {"x", "y"};
static const char *const logistic_out_names[] = {"g_of_x"};

/* g(x) = r x (1 - x): at a sample it is the next sample's x. */
static int
logistic_out(double t, const double *y, double *out, const void *user)
{
    (void)t;
    const logistic *m = user;
    out[0] = m->r * y[0] * (1.0 - y[0]);
    return 0;
}

static gr_system
logistic_system(void)
{
    return (gr_system){.n = 2,
                       .rhs = logistic_rhs,
                       .next_break = tsys_half_break,
                       .period = 1.0,
                       .set_param = logistic_set,
                       .user_size = sizeof(logistic),
                       .param_name = "r",
                       .time_unit = "iteration",
                       .state_names = logistic_names,
                       .nout = 1,
                       .outputs = logistic_out,
                       .output_names = logistic_out_names,
                       .ode = {.method = GR_ODE_BDF, .rtol = 1e-8, .atol = 1e-10}};
}

static const double logistic_y0[2] = {0.3, 0.3};

static gr_sweep_cfg
logistic_cfg(void)
{
    /* r = 2.75, 2.9, 3.05, 3.2, 3.35, 3.5. The slowest to settle is 3.05: the chain arrives
     * 0.01 from the fixed point, which repels by 1.05 per period (escape in ~50), and the
     * pair attracts by 4 + 2r - r^2 = 0.80 per two periods: 200 periods leave < 1e-8. */
    return (gr_sweep_cfg){.from = 2.75,
                          .to = 3.5,
                          .steps = 6,
                          .direction = GR_SWEEP_UP,
                          .poincare = {.transient_periods = 200, .sample_periods = 48},
                          .threads = 1,
                          .y0 = logistic_y0};
}

static int
expected_period(double r)
{
    return r < 3.0 ? 1 : r < 1.0 + sqrt(6.0) ? 2 : 4;
}

typedef struct {
    size_t calls, last, total;
    bool in_order;
} progress_log;

static void
log_progress(size_t done, size_t total, void *ctx)
{
    progress_log *p = ctx;
    p->in_order = p->in_order && done == p->last + 1;
    p->last = done;
    p->total = total;
    p->calls++;
}

static void
test_logistic_sweep_follows_the_period_doubling_cascade(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = logistic_cfg();
    cfg.direction = GR_SWEEP_BOTH;
    cfg.threads = 2;
    progress_log prog = {.in_order = true};
    cfg.progress = log_progress;
    cfg.progress_ctx = &prog;
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    /* One call per finished point, counting up to the total, serialised across threads.
     * With MPI (two chains here, one per direction) a rank counts its own points. */
    size_t mine = gr_sweep_mpi_size() == 1 ? 12 : gr_sweep_mpi_rank() < 2 ? 6 : 0;
    assert_int_equal(prog.calls, mine);
    assert_int_equal(prog.total, mine);
    assert_true(prog.in_order);
    assert_int_equal(s.count, 12);
    assert_int_equal(s.failed, 0);
    for (size_t k = 0; k < s.count; k++) {
        const gr_sweep_point *pt = &s.pts[k];
        /* Upward points in increasing r, then downward in decreasing r, on the same grid. */
        long i = k < 6 ? (long)k : (long)(11 - k);
        assert_int_equal(pt->index, i);
        assert_int_equal(pt->direction, k < 6 ? 1 : -1);
        tu_assert_near(pt->param, 2.75 + 0.15 * (double)i, 1e-12);
        if (pt->cls.motion != GR_MOTION_PERIODIC || pt->cls.period != expected_period(pt->param))
            fail_msg("r = %g (%s): %s period %d, expected period %d", pt->param,
                     k < 6 ? "up" : "down", gr_poincare_motion_name(pt->cls.motion), pt->cls.period,
                     expected_period(pt->param));
    }
    /* Continuation: each point starts from where its neighbour ended, so its first sample
     * after 200 periods is on its own orbit, and the last point's state is what the next
     * would start from. */
    tu_assert_near(s.pts[5].y_end[0], s.pts[5].samples.pts[2 * 47], 0.0);
    gr_sweep_free(&s);
    /* The user struct was only read. */
    tu_assert_near(m.r, 1.0, 0.0);
}

static void
test_sweep_output_is_identical_with_one_and_two_threads(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = logistic_cfg();
    cfg.direction = GR_SWEEP_BOTH;
    cfg.chains = 2;
    cfg.lyapunov = true;
    /* Shorter runs than above: what is checked here is that the numbers do not depend on
     * the thread count, whatever they are. */
    cfg.poincare.transient_periods = 100;
    cfg.poincare.sample_periods = 32;
    cfg.lyap.periods = 32;
    char *dir = tu_tempdir();
    char *table[2], *points[2];
    for (int mode = 0; mode < 2; mode++) {
        /* Both places a chain may continue from: the last sample, or the end of the
         * transient (where each point's sampling becomes a task of its own). */
        cfg.continue_from = mode ? GR_CONTINUE_TRANSIENT : GR_CONTINUE_SAMPLES;
        for (int threads = 1; threads <= 2; threads++) {
            cfg.threads = threads;
            gr_sweep s;
            assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
            assert_int_equal(s.threads_used, threads);
            const char *tp = tu_path(dir, threads == 1 ? "t1.csv" : "t2.csv");
            const char *pp = tu_path(dir, threads == 1 ? "p1.csv" : "p2.csv");
            assert_int_equal(gr_sweep_write_csv(&s, tp), GR_OK);
            assert_int_equal(gr_sweep_write_points_csv(&s, pp), GR_OK);
            table[threads - 1] = tu_read(tp);
            points[threads - 1] = tu_read(pp);
            assert_non_null(table[threads - 1]);
            assert_non_null(points[threads - 1]);
            /* Every point has an exponent; periodic orbits of the map contract: lambda < 0.
             * The derived output g(x) at sample j is x at sample j + 1 (to e^{-50} and the
             * integrator's 1e-8), which holds only if the output saw the point's own r. */
            for (size_t k = 0; k < s.count; k++) {
                const gr_sweep_point *pt = &s.pts[k];
                assert_true(pt->has_lyap);
                assert_true(pt->lyap.per_period < 0.0);
                for (size_t j = 0; j + 1 < pt->samples.count; j++)
                    tu_assert_near(pt->outputs[j], pt->samples.pts[2 * (j + 1)], 1e-7);
                /* the next point starts from this one's first or last sample, exactly */
                size_t at = mode ? 0 : pt->samples.count - 1;
                tu_assert_near(pt->y_end[0], pt->samples.pts[2 * at], 0.0);
                tu_assert_near(pt->y_end[1], pt->samples.pts[2 * at + 1], 0.0);
            }
            gr_sweep_free(&s);
        }
        assert_string_equal(table[0], table[1]);
        assert_string_equal(points[0], points[1]);
        /* The headers carry the names the issue and the system give. */
        tu_assert_contains(table[0], "r,direction,class,period,lambda_max_per_iteration,"
                                     "lambda_max_per_period,lambda_max_se_per_iteration,");
        tu_assert_contains(table[0], ",forcing_period_iteration,error\n");
        tu_assert_contains(points[0], "r,direction,k,t_iteration,x,y,g_of_x\n");
        tu_assert_contains(table[0], ",up,periodic,2,");
        tu_assert_contains(table[0], ",down,periodic,4,");
        /* 12 points of 32 samples, and one header */
        size_t lines = 0;
        for (const char *c = points[0]; *c; c++)
            lines += *c == '\n';
        assert_int_equal(lines, 12 * 32 + 1);
        for (int i = 0; i < 2; i++) {
            free(table[i]);
            free(points[i]);
        }
    }
    tu_rmdir(dir);
}

/* ---- writing points as they finish, and resuming from them ---- */

typedef struct {
    gr_sweep_point pts[32]; /* deep copies, by position (direction, index) */
    bool have[32];
    size_t calls;
    size_t offer; /* resume: offer the first `offer` points of each direction */
} journal;

static size_t
slot(const gr_sweep_point *pt)
{
    return (pt->direction > 0 ? 0 : 16) + (size_t)pt->index;
}

static double *
dup_array(const double *a, size_t n)
{
    if (!a)
        return NULL;
    double *b = malloc(n * sizeof *b);
    assert_non_null(b);
    memcpy(b, a, n * sizeof *b);
    return b;
}

/* Copy what a journal file would keep (at full precision) into `to`, whose y_end exists. */
static void
copy_point(const gr_system *sys, gr_sweep_point *to, const gr_sweep_point *from)
{
    double *y_end = to->y_end;
    *to = *from;
    to->y_end = y_end ? y_end : dup_array(from->y_end, sys->n);
    if (y_end)
        memcpy(y_end, from->y_end, sys->n * sizeof *y_end);
    const gr_poincare *p = &from->samples;
    to->samples.pts = dup_array(p->pts, p->count * p->n);
    to->samples.extent = dup_array(p->extent, p->n);
    to->samples.peak = dup_array(p->peak, p->n);
    to->outputs = dup_array(from->outputs, p->count * sys->nout);
    to->error = NULL;
}

static void
journal_write(const gr_system *sys, const gr_sweep_point *pt, void *ctx)
{
    journal *jr = ctx;
    assert_int_equal(pt->status, GR_OK);
    copy_point(sys, &jr->pts[slot(pt)], pt);
    jr->have[slot(pt)] = true;
    jr->calls++;
}

static bool
journal_resume(const gr_system *sys, gr_sweep_point *pt, void *ctx)
{
    journal *jr = ctx;
    size_t pos = pt->direction > 0 ? (size_t)pt->index : 5 - (size_t)pt->index;
    if (pos >= jr->offer || !jr->have[slot(pt)])
        return false;
    copy_point(sys, pt, &jr->pts[slot(pt)]);
    return true;
}

static void
test_a_resumed_sweep_equals_an_uninterrupted_one(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = logistic_cfg();
    cfg.direction = GR_SWEEP_BOTH;
    cfg.lyapunov = true;
    cfg.poincare.transient_periods = 100;
    cfg.poincare.sample_periods = 32;
    cfg.lyap.periods = 32;
    cfg.threads = 2;
    cfg.mpi_off = true; /* on_point and resume are per rank; here one rank does it all */
    static journal jr;  /* large: not on the stack */
    memset(&jr, 0, sizeof jr);
    cfg.on_point = journal_write;
    cfg.on_point_ctx = &jr;
    char *dir = tu_tempdir();
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    assert_int_equal(jr.calls, 12); /* every point, once */
    assert_int_equal(gr_sweep_write_csv(&s, tu_path(dir, "whole.csv")), GR_OK);
    assert_int_equal(gr_sweep_write_points_csv(&s, tu_path(dir, "whole_pts.csv")), GR_OK);
    gr_sweep_free(&s);

    /* "Interrupted" after the first 4 points of each direction: those come back from the
     * journal, the other 2 + 2 are computed from the resumed y_end. */
    journal *done = malloc(sizeof *done);
    assert_non_null(done);
    *done = jr;
    done->offer = 4;
    memset(&jr, 0, sizeof jr);
    cfg.resume = journal_resume;
    cfg.resume_ctx = done;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    assert_int_equal(jr.calls, 4);
    assert_int_equal(gr_sweep_write_csv(&s, tu_path(dir, "resumed.csv")), GR_OK);
    assert_int_equal(gr_sweep_write_points_csv(&s, tu_path(dir, "resumed_pts.csv")), GR_OK);
    gr_sweep_free(&s);
    char *a = tu_read(tu_path(dir, "whole.csv")), *b = tu_read(tu_path(dir, "resumed.csv"));
    char *c = tu_read(tu_path(dir, "whole_pts.csv"));
    char *d = tu_read(tu_path(dir, "resumed_pts.csv"));
    assert_non_null(a);
    assert_non_null(c);
    assert_string_equal(a, b);
    assert_string_equal(c, d);
    free(a);
    free(b);
    free(c);
    free(d);
    for (int pass = 0; pass < 2; pass++) {
        journal *jj = pass ? done : &jr;
        for (size_t k = 0; k < 32; k++) {
            if (!jj->have[k])
                continue;
            gr_poincare_free(&jj->pts[k].samples);
            free(jj->pts[k].outputs);
            free(jj->pts[k].y_end);
        }
    }
    free(done);
    tu_rmdir(dir);
}

/* ---- the journal file ---- */

static size_t
count_lines(const char *text)
{
    size_t n = 0;
    for (const char *c = text; *c; c++)
        n += *c == '\n';
    return n;
}

/* Lines of text that start with prefix. */
static size_t
count_prefixed_lines(const char *text, const char *prefix)
{
    size_t n = 0;
    for (const char *c = text; c && *c; c = strchr(c, '\n'), c = c ? c + 1 : NULL)
        n += strncmp(c, prefix, strlen(prefix)) == 0;
    return n;
}

/* Every record of the journal names its kind, direction and index; none may appear twice
 * (a resumed point journalled again would mean it was computed again). */
static void
assert_each_record_once(const char *text)
{
    char seen[64][32];
    size_t nseen = 0;
    for (const char *c = strchr(text, '\n') + 1; *c; c = strchr(c, '\n') + 1) {
        char key[32];
        int d;
        long i;
        char kind[8];
        assert_int_equal(sscanf(c, "%7s %d %ld", kind, &d, &i), 3);
        snprintf(key, sizeof key, "%s %d %ld", kind, d, i);
        for (size_t k = 0; k < nseen; k++)
            if (strcmp(seen[k], key) == 0)
                fail_msg("journal record journalled twice: %s", key);
        assert_true(nseen < 64);
        snprintf(seen[nseen++], sizeof seen[0], "%s", key);
    }
}

/* Rewrite the hash at the end of a journal line (as a forger would) for the body before it. */
static void
reseal(char *line_start)
{
    char *hash = strstr(line_start, " #");
    assert_non_null(hash);
    uint64_t h = gr_hash_fnv1a(GR_FNV_OFFSET, line_start, (size_t)(hash - line_start));
    char hex[17];
    snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
    memcpy(hash + 2, hex, 16);
}

static void
test_a_journal_resumes_an_interrupted_sweep_to_the_same_bytes(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg base = logistic_cfg();
    base.direction = GR_SWEEP_BOTH;
    base.lyapunov = true;
    base.poincare.transient_periods = 100;
    base.poincare.sample_periods = 32;
    base.lyap.periods = 32;
    base.threads = 2;
    base.mpi_off = true; /* with MPI each rank would journal its own points */
    char *dir = tu_tempdir();
    const char *jpath = tu_path(dir, "sweep.journal");
    char *csv[3];
    for (int run = 0; run < 3; run++) {
        size_t want_whole = run == 0 ? 0 : 12, want_parts = 0;
        if (run == 1) {
            /* The interruption: keep the settings line and 5 records, and half of a 6th. */
            char *text = tu_read(jpath);
            assert_non_null(text);
            /* the settings, then a chain part and the whole point for each of the 12 */
            assert_int_equal(count_lines(text), 25);
            char *c = text;
            for (int l = 0; l < 6; l++)
                c = strchr(c, '\n') + 1;
            size_t half = (size_t)(strchr(c, '\n') - c) / 2;
            c[half] = '\0';
            tu_write(jpath, text);
            /* what the 5 whole records give back: points, and chain parts of other points */
            c[0] = '\0';
            want_whole = count_prefixed_lines(text, "point ");
            want_parts = count_prefixed_lines(text, "chain ") - want_whole;
            free(text);
        }
        gr_sweep_cfg cfg = base;
        gr_sweep_journal *jr = gr_sweep_journal_open(jpath, &sys, &cfg);
        if (!jr)
            fail_msg("%s", gr_error_msg());
        assert_int_equal(gr_sweep_journal_resumed(jr), want_whole);
        assert_int_equal(gr_sweep_journal_resumed_parts(jr), want_parts);
        gr_sweep s;
        assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
        assert_int_equal(gr_sweep_journal_close(jr), GR_OK);
        const char *out = tu_path(dir, "table.csv");
        assert_int_equal(gr_sweep_write_csv(&s, out), GR_OK);
        csv[run] = tu_read(out);
        gr_sweep_free(&s);
        /* the journal holds the settings and each record once, whole lines only */
        char *text = tu_read(jpath);
        assert_int_equal(count_lines(text), 25);
        assert_int_equal(count_prefixed_lines(text, "point "), 12);
        assert_each_record_once(text);
        assert_true(text[strlen(text) - 1] == '\n');
        free(text);
    }
    assert_string_equal(csv[0], csv[1]);
    assert_string_equal(csv[0], csv[2]);
    for (int i = 0; i < 3; i++)
        free(csv[i]);

    /* Settings the run refuses make no journal: one made for them would refuse the
     * corrected run after ("other settings"). */
    gr_sweep_cfg huge = base;
    huge.lyapunov = true;
    huge.lyap.periods = GR_POINCARE_MAX_PERIODS;
    const char *hpath = tu_path(dir, "huge.journal");
    assert_null(gr_sweep_journal_open(hpath, &sys, &huge));
    tu_assert_contains(gr_error_msg(), "twice the Lyapunov periods");
    assert_int_equal(access(hpath, F_OK), -1);

    /* A journal of other settings is refused, naming its first line; so is a bad line. */
    gr_sweep_cfg other = base;
    other.poincare.transient_periods = 101;
    assert_null(gr_sweep_journal_open(jpath, &sys, &other));
    tu_assert_contains(gr_error_msg(), "sweep.journal:1: journal written by a sweep with other");
    tu_assert_contains(gr_error_msg(), "first difference at transient");
    /* What the settings cannot see (the caller's model: its config, its load) is compared
     * as well: the same settings with another journal_tag are refused, naming the field. */
    gr_sweep_cfg tagged = base;
    tagged.journal_tag = "model=other";
    assert_null(gr_sweep_journal_open(jpath, &sys, &tagged));
    tu_assert_contains(gr_error_msg(), "sweep.journal:1: journal written by a sweep with other");
    tu_assert_contains(gr_error_msg(), "first difference at model");
    /* Found by QA (issue 18, item 5): a digit changed in a record still parsed and changed a
     * result silently. Each line carries its checksum: the changed line is refused by
     * number. */
    char *text = tu_read(jpath);
    char *third = strchr(strchr(text, '\n') + 1, '\n') + 1;
    char *digit = third + strcspn(third, "0123456789");
    digit = strchr(digit + 1, ' ') + 1; /* the index: 0..5, a digit that stays a number */
    *digit = *digit == '1' ? '2' : '1';
    tu_write(jpath, text);
    gr_sweep_cfg same = base;
    assert_null(gr_sweep_journal_open(jpath, &sys, &same));
    tu_assert_contains(gr_error_msg(), "sweep.journal:3: journal line fails its checksum");
    /* a line with a good checksum that does not parse is still refused as malformed */
    third[6] = 'x';
    reseal(third);
    tu_write(jpath, text);
    assert_null(gr_sweep_journal_open(jpath, &sys, &same));
    tu_assert_contains(gr_error_msg(), "sweep.journal:3: malformed journal line");
    free(text);
    tu_rmdir(dir);
}

/* Found by QA (issue 18, item 5): a header cut before its newline (killed at the first
 * write) left a journal that every resume refused. A file holding only the start of the
 * header is started afresh; a one-line file that is not a journal is refused, untouched. */
static void
test_a_journal_cut_inside_its_header_starts_afresh(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg base = logistic_cfg();
    base.mpi_off = true;
    char *dir = tu_tempdir();
    const char *jpath = tu_path(dir, "j");
    gr_sweep_cfg cfg = base;
    gr_sweep_journal *jr = gr_sweep_journal_open(jpath, &sys, &cfg);
    assert_non_null(jr);
    assert_int_equal(gr_sweep_journal_close(jr), GR_OK);
    char *text = tu_read(jpath);
    text[strlen(text) / 2] = '\0';
    tu_write(jpath, text);
    free(text);
    cfg = base;
    jr = gr_sweep_journal_open(jpath, &sys, &cfg);
    if (!jr)
        fail_msg("%s", gr_error_msg());
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    assert_int_equal(gr_sweep_journal_close(jr), GR_OK);
    gr_sweep_free(&s);
    text = tu_read(jpath);
    assert_int_equal(count_lines(text), 7);
    tu_assert_contains(text, "gearrig-sweep-journal 2 ");
    free(text);
    tu_write(jpath, "my notes, no newline");
    cfg = base;
    assert_null(gr_sweep_journal_open(jpath, &sys, &cfg));
    tu_assert_contains(gr_error_msg(), "j:1: not a sweep journal");
    text = tu_read(jpath);
    assert_string_equal(text, "my notes, no newline");
    free(text);
    tu_rmdir(dir);
}

/* Found by QA (issue 18, item 5): two sweeps on one journal interleaved their lines. The
 * journal is locked for the run: a second open is refused while the first holds it, and
 * taken once it is closed. */
static void
test_a_journal_in_use_is_refused(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    char *dir = tu_tempdir();
    const char *jpath = tu_path(dir, "j");
    gr_sweep_cfg a = logistic_cfg(), b = logistic_cfg();
    gr_sweep_journal *first = gr_sweep_journal_open(jpath, &sys, &a);
    assert_non_null(first);
    /* another process, as a second `gearrig sweep` would be */
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        gr_sweep_journal *second = gr_sweep_journal_open(jpath, &sys, &b);
        _exit(second ? 1 : strstr(gr_error_msg(), "in use by another sweep") ? 0 : 2);
    }
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
    /* and in this process too (an open file description lock) */
    assert_null(gr_sweep_journal_open(jpath, &sys, &b));
    tu_assert_contains(gr_error_msg(), "the journal is in use by another sweep");
    assert_int_equal(gr_sweep_journal_close(first), GR_OK);
    b = logistic_cfg();
    gr_sweep_journal *again = gr_sweep_journal_open(jpath, &sys, &b);
    assert_non_null(again);
    assert_int_equal(gr_sweep_journal_close(again), GR_OK);
    tu_rmdir(dir);
}

/* What the journal held when the chains moved on: set_param is called by a chain for the
 * next point only after it has passed the one before, so by then that point's record must be
 * in the file (issue 18, item 4: with the exponent tasks run after the chains, nothing was
 * journalled for most of the run). */
typedef struct {
    const char *jpath;
    double r_prev_up; /* the parameter of the point before, going up */
    int checked, missing;
} journal_probe;

static journal_probe probe;

static int
probing_set(void *user, double value)
{
    long i = lround((value - 2.75) / 0.15);
    if (probe.jpath && i != 0 && i != 3) { /* the first point of each block has no neighbour */
        char *text = tu_read(probe.jpath);
        char want[32];
        snprintf(want, sizeof want, "\nchain 1 %ld ", i - 1);
        char want2[32];
        snprintf(want2, sizeof want2, "\npoint 1 %ld ", i - 1);
#pragma omp critical(probe)
        {
            probe.checked++;
            if (!text || (!strstr(text, want) && !strstr(text, want2)))
                probe.missing++;
        }
        free(text);
    }
    return logistic_set(user, value);
}

static void
test_each_point_is_journalled_once_its_chain_has_passed_it(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    sys.set_param = probing_set;
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = logistic_cfg();
    cfg.chains = 2; /* blocks 0-2 and 3-5, on two threads: the exponent tasks wait */
    cfg.lyapunov = true;
    cfg.poincare.transient_periods = 100;
    cfg.poincare.sample_periods = 32;
    cfg.threads = 2;
    cfg.mpi_off = true;
    char *dir = tu_tempdir();
    char *jpath = strdup(tu_path(dir, "j"));
    gr_sweep_journal *jr = gr_sweep_journal_open(jpath, &sys, &cfg);
    assert_non_null(jr);
    probe = (journal_probe){.jpath = jpath};
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    probe.jpath = NULL;
    assert_int_equal(gr_sweep_journal_close(jr), GR_OK);
    assert_int_equal(s.failed, 0);
    gr_sweep_free(&s);
    assert_true(probe.checked >= 5);
    if (probe.missing)
        fail_msg("%d of %d points were not in the journal when their chain moved on", probe.missing,
                 probe.checked);
    free(jpath);
    tu_rmdir(dir);
}

/* Who ran what, in order: a chain sets a point's parameter first (its transient), the
 * point's sampling sets it again, on whichever thread takes it. */
#define ORDER_POINTS 300
typedef struct {
    long seq;                         /* calls so far */
    int calls[ORDER_POINTS];          /* per point */
    long chain_seq[ORDER_POINTS];     /* the chain's call */
    int chain_thread[ORDER_POINTS];   /* its thread */
    long other_seq[2 * ORDER_POINTS]; /* every other call (samplings) */
    int other_thread[2 * ORDER_POINTS];
    long nother;
    bool bad_index;
} order_log;

static order_log order;

static int
ordering_set(void *user, double value)
{
    long i = lround((value - 2.75) / (0.7 / (ORDER_POINTS - 1)));
    int th = 0;
#ifdef _OPENMP
    th = omp_get_thread_num();
#endif
#pragma omp critical(order_log)
    {
        long s = order.seq++;
        if (i < 0 || i >= ORDER_POINTS) {
            order.bad_index = true;
        } else if (order.calls[i]++ == 0) {
            order.chain_seq[i] = s;
            order.chain_thread[i] = th;
        } else if (order.nother < 2 * ORDER_POINTS) {
            order.other_seq[order.nother] = s;
            order.other_thread[order.nother++] = th;
        }
    }
    return logistic_set(user, value);
}

/* A thread that runs a chain runs nothing else until the chain ends: the chains are the
 * sweep's critical path. 300 points in two chains on two threads hand on 300 samplings
 * while both chains run; OpenMP tasks ran many of them inline on the chains' own threads
 * once more than 64 per thread were queued (libgomp), which made the longer chain of the
 * 400-point gear sweep later by the samplings it ran (issue 19). Checked on the order of
 * events, not on times. */
static void
test_a_chain_thread_runs_nothing_else_until_its_chain_ends(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    sys.set_param = ordering_set;
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = logistic_cfg();
    cfg.to = 3.45;
    cfg.steps = ORDER_POINTS;
    cfg.chains = 2;
    cfg.continue_from = GR_CONTINUE_TRANSIENT;
    cfg.poincare.transient_periods = 4;
    cfg.poincare.sample_periods = 32;
    cfg.threads = 2;
    cfg.mpi_off = true;
    memset(&order, 0, sizeof order);
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    assert_int_equal(s.failed, 0);
    gr_sweep_free(&s);
    assert_false(order.bad_index);
    /* every point set twice: its chain's transient, then its sampling */
    for (int i = 0; i < ORDER_POINTS; i++)
        assert_int_equal(order.calls[i], 2);
    assert_int_equal(order.nother, ORDER_POINTS);
    for (int c = 0; c < 2; c++) {
        int lo = c * ORDER_POINTS / 2, hi = (c + 1) * ORDER_POINTS / 2 - 1;
        int th = order.chain_thread[lo];
        for (int i = lo; i <= hi; i++)
            assert_int_equal(order.chain_thread[i], th); /* a chain stays on its thread */
        int inside = 0;
        for (long k = 0; k < order.nother; k++)
            inside += order.other_thread[k] == th && order.other_seq[k] > order.chain_seq[lo]
                      && order.other_seq[k] < order.chain_seq[hi];
        if (inside)
            fail_msg("chain %d's thread ran %d samplings while the chain ran", c, inside);
    }
}

/* ---- MPI ---- */

static void
test_mpi_ranks_compute_what_one_process_computes(void **state)
{
    (void)state;
    /* In the plain build, or run without mpirun, there is one rank and this holds
     * trivially; under `mpirun -np 2 build/mpi/tests/test_sweep` the four chains (two
     * blocks per direction) are split over the ranks and broadcast back. */
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = logistic_cfg();
    cfg.direction = GR_SWEEP_BOTH;
    cfg.chains = 2;
    cfg.lyapunov = true;
    cfg.poincare.transient_periods = 100;
    cfg.poincare.sample_periods = 32;
    cfg.lyap.periods = 32;
    char *dir = tu_tempdir();
    char *table[2], *points[2];
    for (int split = 0; split < 2; split++) {
        cfg.mpi_off = !split;
        gr_sweep s;
        assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
        assert_int_equal(s.count, 12);
        const char *tp = tu_path(dir, split ? "t_mpi.csv" : "t_one.csv");
        const char *pp = tu_path(dir, split ? "p_mpi.csv" : "p_one.csv");
        assert_int_equal(gr_sweep_write_csv(&s, tp), GR_OK);
        assert_int_equal(gr_sweep_write_points_csv(&s, pp), GR_OK);
        table[split] = tu_read(tp);
        points[split] = tu_read(pp);
        gr_sweep_free(&s);
    }
    assert_non_null(table[0]);
    assert_non_null(points[0]);
    assert_string_equal(table[0], table[1]);
    assert_string_equal(points[0], points[1]);
    for (int i = 0; i < 2; i++) {
        free(table[i]);
        free(points[i]);
    }
    tu_rmdir(dir);
}

/* ---- hysteresis of the hardening Duffing oscillator ---- */

typedef struct {
    double zeta, beta, force, big_w;
} duffing;

static int
duffing_rhs(double t, const double *y, double *f, void *user)
{
    const duffing *d = user;
    f[0] = y[1];
    f[1] =
        d->force * cos(d->big_w * t) - 2.0 * d->zeta * y[1] - y[0] - d->beta * y[0] * y[0] * y[0];
    return 0;
}

static double
duffing_period(const void *user)
{
    return 2.0 * GR_PI / ((const duffing *)user)->big_w;
}

static int
duffing_set(void *user, double value)
{
    if (!(value > 0.0))
        return gr_error(GR_EINVAL, "forcing frequency must be positive: '%g'", value);
    ((duffing *)user)->big_w = value;
    return GR_OK;
}

/* The harmonic balance residual A^2 [(1 + 3/4 beta A^2 - W^2)^2 + (2 zeta W)^2] - F^2. */
static double
hb(const duffing *d, double w, double a)
{
    double k = 1.0 + 0.75 * d->beta * a * a - w * w, c = 2.0 * d->zeta * w;
    return a * a * (k * k + c * c) - d->force * d->force;
}

/* A root of hb in [lo, hi] by bisection (hb changes sign there). */
static double
hb_root(const duffing *d, double w, double lo, double hi)
{
    double flo = hb(d, w, lo);
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi), fm = hb(d, w, mid);
        if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static void
test_duffing_sweeps_up_and_down_show_hysteresis_on_the_harmonic_balance_branches(void **state)
{
    (void)state;
    duffing d = {.zeta = 0.02, .beta = 0.5, .force = 0.1, .big_w = 1.0};
    gr_system sys = {.n = 2,
                     .rhs = duffing_rhs,
                     .period_of = duffing_period,
                     .set_param = duffing_set,
                     .user_size = sizeof d,
                     .param_name = "W",
                     .ode = {.method = GR_ODE_ADAMS, .rtol = 1e-9, .atol = 1e-10}};
    const double y0[2] = {0.0, 0.0};
    /* W = 1.0, 1.05, ..., 1.6; the free motion decays by e^{-zeta t} = e^{-0.02 * 2 pi / W
     * * 250} < e^{-19} in the transient. */
    gr_sweep_cfg cfg = {.from = 1.0,
                        .to = 1.6,
                        .steps = 13,
                        .direction = GR_SWEEP_BOTH,
                        .poincare = {.transient_periods = 250, .sample_periods = 32},
                        .threads = 2,
                        .y0 = y0};
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &d, &cfg, &s), GR_OK);
    assert_int_equal(s.failed, 0);
    /* W = 1.3 (index 6): the three harmonic balance amplitudes are bracketed by the sign
     * changes of hb at A = 0, 0.3, 1.35, 3 (checked here): the small, the middle (unstable)
     * and the large one. At A = 1.35, 1 + 3/8 A^2 - W^2 = -0.007, so hb = 1.82 * 0.0027
     * - 0.01 < 0; at 0.3 it is 0.09 * 0.433 - 0.01 > 0. */
    const double w = 1.3;
    assert_true(hb(&d, w, 0.0) < 0 && hb(&d, w, 0.3) > 0 && hb(&d, w, 1.35) < 0
                && hb(&d, w, 3.0) > 0);
    double small = hb_root(&d, w, 0.0, 0.3), large = hb_root(&d, w, 1.35, 3.0);
    const gr_sweep_point *up = &s.pts[6], *down = &s.pts[13 + 6];
    tu_assert_near(up->param, w, 1e-12);
    tu_assert_near(down->param, w, 1e-12);
    double a_up = hypot(up->samples.pts[0], up->samples.pts[1] / w);
    double a_down = hypot(down->samples.pts[0], down->samples.pts[1] / w);
    assert_int_equal(up->cls.motion, GR_MOTION_PERIODIC);
    assert_int_equal(up->cls.period, 1);
    assert_int_equal(down->cls.motion, GR_MOTION_PERIODIC);
    assert_int_equal(down->cls.period, 1);
    tu_assert_near(a_up, large, 0.05 * large);
    tu_assert_near(a_down, small, 0.05 * small);
    gr_sweep_free(&s);
}

/* ---- a two-frequency torus: the weakly forced van der Pol oscillator ---- */

typedef struct {
    double mu, force, big_w;
} vdpol;

static int
vdpol_rhs(double t, const double *y, double *f, void *user)
{
    const vdpol *v = user;
    f[0] = y[1];
    f[1] = v->mu * (1.0 - y[0] * y[0]) * y[1] - y[0] + v->force * cos(v->big_w * t);
    return 0;
}

static double
vdpol_period(const void *user)
{
    return 2.0 * GR_PI / ((const vdpol *)user)->big_w;
}

static int
vdpol_set(void *user, double value)
{
    if (!(value > 0.0))
        return gr_error(GR_EINVAL, "forcing frequency must be positive: '%g'", value);
    ((vdpol *)user)->big_w = value;
    return GR_OK;
}

static void
test_a_forced_van_der_pol_torus_stays_quasi_periodic_with_its_exponent(void **state)
{
    (void)state;
    /* x'' - mu (1 - x^2) x' + x = F cos(W t), mu 0.2, F 0.02, W = (1 + sqrt 5) / 2. The free
     * limit cycle (amplitude 2, frequency 1 - mu^2 / 16 = 0.9975) attracts at about mu per
     * unit time; the forced response F / (W^2 - 1) = 0.012 is too weak to lock it: the
     * 1:1 tongue is ~F / 2 = 0.01 wide about W = 1, and the tongues near the golden ratio
     * (p:q of high order) narrow as F^q. So the motion is a two-frequency torus: its
     * section a closed curve of radius ~2, its largest exponent 0 (the free phase is
     * neutral). The rotation number per period, 0.9975 / 1.618 = 0.6165, returns nowhere
     * within 64 periods closer than 1 % of a turn (p = 60: 0.6165 * 60 = 36.989; p = 13:
     * 8.014), 0.13 on a curve of radius 2, 10^4 times the same-point tolerance (1e-5 of 2).
     * The exponent's estimate over 400 periods must lie within max(0.01, 3 se) of 0,
     * and the class stay quasi-periodic (the sink rule must not touch it). */
    vdpol v = {.mu = 0.2, .force = 0.02, .big_w = 1.0};
    gr_system sys = {.n = 2,
                     .rhs = vdpol_rhs,
                     .period_of = vdpol_period,
                     .set_param = vdpol_set,
                     .user_size = sizeof v,
                     .param_name = "W",
                     .ode = {.method = GR_ODE_ADAMS, .rtol = 1e-9, .atol = 1e-10}};
    const double y0[2] = {2.0, 0.0};
    const double golden = 0.5 * (1.0 + sqrt(5.0));
    gr_sweep_cfg cfg = {.from = golden,
                        .to = golden,
                        .steps = 1,
                        .direction = GR_SWEEP_UP,
                        .poincare = {.transient_periods = 100, .sample_periods = 128},
                        .lyapunov = true,
                        .lyap = {.periods = 400},
                        .threads = 1,
                        .y0 = y0};
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &v, &cfg, &s), GR_OK);
    assert_int_equal(s.failed, 0);
    const gr_sweep_point *pt = &s.pts[0];
    assert_true(pt->has_lyap);
    double bar = fmax(0.01, 3.0 * pt->lyap.se_per_period);
    print_message("van der Pol torus: lambda %.4g +- %.2g per period, %s\n", pt->lyap.per_period,
                  pt->lyap.se_per_period, gr_poincare_motion_name(pt->cls.motion));
    assert_true(fabs(pt->lyap.per_period) <= bar);
    assert_int_equal(pt->cls.motion, GR_MOTION_QUASIPERIODIC);
    /* the section is the limit cycle's closed curve: its x spans about +-2 */
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < pt->samples.count; k++) {
        lo = fmin(lo, pt->samples.pts[2 * k]);
        hi = fmax(hi, pt->samples.pts[2 * k]);
    }
    assert_true(lo < -1.8 && hi > 1.8);
    gr_sweep_free(&s);
}

static void
test_bad_sweeps_are_refused_and_bad_points_recorded(void **state)
{
    (void)state;
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = logistic_cfg();
    gr_sweep s;
    cfg.steps = 0;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_EINVAL);
    cfg = logistic_cfg();
    cfg.chains = 9;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "chains out of range");
    /* More threads than GR_SWEEP_THREADS_MAX are refused before OpenMP tries to start
     * them (libgomp crashed at 100000). */
    cfg = logistic_cfg();
    cfg.threads = GR_SWEEP_THREADS_MAX + 1;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "threads out of range [0, 1024]: '1025'");
    gr_system fixed = sys;
    fixed.set_param = NULL;
    cfg = logistic_cfg();
    assert_int_equal(gr_sweep_run(&fixed, &m, &cfg, &s), GR_EINVAL);
    /* r beyond 4 is refused by the system: that point fails with its message, the others
     * are computed. */
    cfg = logistic_cfg();
    cfg.from = 3.2;
    cfg.to = 4.2;
    cfg.steps = 2;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    assert_int_equal(s.failed, 1);
    assert_int_equal(s.pts[0].status, GR_OK);
    assert_int_equal(s.pts[1].cls.motion, GR_MOTION_FAILED);
    tu_assert_contains(s.pts[1].error, "r = 4.2");
    tu_assert_contains(s.pts[1].error, "out of range");
    gr_sweep_free(&s);
}

/* The period and the largest multiplier modulus of the attractor at r, closed form (May
 * 1976): the fixed point below r = 3 with 2 - r, the period-2 orbit above with
 * 4 + 2r - r^2 (valid below 1 + sqrt 6). */
static void
logistic_truth(double r, int *period, double *modulus)
{
    *period = r < 3.0 ? 1 : 2;
    *modulus = r < 3.0 ? fabs(2.0 - r) : fabs(4.0 + 2.0 * r - r * r);
}

/* Every point of a sweep with the Floquet check has May's period and multiplier, or,
 * past r = 3 where the chain arrives at the fixed point that has just lost its stability,
 * is unsettled beside that orbit: unstable through -1 with |2 - r| within the 0.05 band
 * (the samples are still leaving it, at 1.005-1.045 a period). No point has a wrong
 * definite class. Returns the number of unsettled points. */
static size_t
check_floquet_sweep(const gr_sweep *s)
{
    size_t unsettled = 0;
    for (size_t k = 0; k < s->count; k++) {
        const gr_sweep_point *pt = &s->pts[k];
        int p;
        double mod;
        logistic_truth(pt->param, &p, &mod);
        assert_int_equal(pt->status, GR_OK);
        assert_true(pt->has_floquet);
        assert_true(pt->floquet.converged);
        /* The modulus within its own error estimate: rtol 1e-8 over the step cbrt(1e-8) =
         * 2e-3 gives 5e-6 of noise, and the period-2 map's truncation about 1e-4. */
        if (pt->cls.motion == GR_MOTION_UNSETTLED) {
            unsettled++;
            assert_true(pt->param > 3.0);
            assert_int_equal(pt->floquet.period, 1);
            tu_assert_near(pt->floquet.max_modulus, pt->param - 2.0,
                           3.0 * pt->floquet.modulus_err + 1e-5);
            assert_true(pt->floquet.max_modulus < 1.05);
            assert_int_equal(pt->floquet.verdict, GR_FLOQUET_UNSTABLE);
            assert_int_equal(pt->floquet.crossing, GR_FLOQUET_FLIP);
            continue;
        }
        assert_int_equal(pt->cls.motion, GR_MOTION_PERIODIC);
        assert_int_equal(pt->cls.period, p);
        assert_int_equal(pt->floquet.period, p);
        tu_assert_near(pt->floquet.max_modulus, mod, 3.0 * pt->floquet.modulus_err + 1e-5);
        /* 0.05 band: weakly-stable above |mu| = 0.95 (no grid point within 0.004 of it) */
        assert_int_equal(pt->floquet.verdict, mod > 0.95 ? GR_FLOQUET_NEAR : GR_FLOQUET_STABLE);
        /* the fixed point's multiplier is negative (a flip ahead at r = 3); the pair's,
         * 4 + 2r - r^2, positive below 1 + sqrt 5 */
        assert_int_equal(pt->floquet.crossing, p == 1 ? GR_FLOQUET_FLIP : GR_FLOQUET_FOLD);
    }
    return unsettled;
}

static void
test_floquet_check_classifies_a_slow_period_doubling_whatever_the_range(void **state)
{
    (void)state;
    /* r = 2.905 ... 3.095 in steps of 0.01 with a 40-period transient: near r = 3 the
     * slowest multiplier is within 0.01 of -1 (x0.99 per period, or per two on the
     * period-2 side), so after 40 + 48 periods a neighbour's 1e-3 has shrunk to only 4e-4,
     * far above the 1e-5 same-point tolerance: the samples alone cannot give the period
     * there. With the check every point has May's period and multiplier. */
    gr_system sys = logistic_system();
    logistic m = {.r = 1.0};
    gr_sweep_cfg cfg = {.from = 2.905,
                        .to = 3.095,
                        .steps = 20,
                        .direction = GR_SWEEP_UP,
                        .poincare = {.transient_periods = 40, .sample_periods = 48},
                        .threads = 2,
                        .y0 = logistic_y0};
    gr_sweep s;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    size_t misread = 0;
    for (size_t k = 0; k < s.count; k++) {
        int p;
        double mod;
        logistic_truth(s.pts[k].param, &p, &mod);
        misread += s.pts[k].cls.motion != GR_MOTION_PERIODIC || s.pts[k].cls.period != p;
        assert_false(s.pts[k].has_floquet);
    }
    assert_true(misread > 0); /* the case the check is for */
    gr_sweep_free(&s);

    cfg.floquet = true;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    assert_true(check_floquet_sweep(&s) < s.count / 2);
    size_t corrected = 0;
    for (size_t k = 0; k < s.count; k++)
        corrected += s.pts[k].cls.motion == GR_MOTION_PERIODIC
                     && s.pts[k].sampled_period != s.pts[k].cls.period;
    assert_true(corrected > 0);
    /* The CSV says both: the period the samples gave and the one the orbit has. */
    char *dir = tu_tempdir();
    const char *csv = tu_path(dir, "floquet.csv");
    assert_int_equal(gr_sweep_write_csv(&s, csv), GR_OK);
    char *text = tu_read(csv);
    tu_assert_contains(text, ",sampled_period,floquet_max_modulus,floquet_modulus_err,"
                             "floquet_crossing,floquet_verdict,floquet_period,"
                             "forcing_period_iteration,");
    tu_assert_contains(text, ",period-doubling,weakly-stable,");
    free(text);
    gr_sweep_free(&s);

    /* Another range, downward in two chains, from other starts: the same classes. */
    cfg.from = 2.935;
    cfg.to = 3.085;
    cfg.steps = 16;
    cfg.direction = GR_SWEEP_DOWN;
    cfg.chains = 2;
    assert_int_equal(gr_sweep_run(&sys, &m, &cfg, &s), GR_OK);
    assert_true(check_floquet_sweep(&s) < s.count / 2);
    gr_sweep_free(&s);
    tu_rmdir(dir);
}

int
main(int argc, char **argv)
{
    /* MPI starts here in the MPI build (a no-op otherwise): every rank runs every test,
     * and each sweep is a collective call. */
    if (gr_sweep_mpi_init(&argc, &argv) != GR_OK)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_logistic_sweep_follows_the_period_doubling_cascade),
        cmocka_unit_test(test_sweep_output_is_identical_with_one_and_two_threads),
        cmocka_unit_test(test_a_resumed_sweep_equals_an_uninterrupted_one),
        cmocka_unit_test(test_a_journal_resumes_an_interrupted_sweep_to_the_same_bytes),
        cmocka_unit_test(test_a_journal_cut_inside_its_header_starts_afresh),
        cmocka_unit_test(test_a_journal_in_use_is_refused),
        cmocka_unit_test(test_each_point_is_journalled_once_its_chain_has_passed_it),
        cmocka_unit_test(test_a_chain_thread_runs_nothing_else_until_its_chain_ends),
        cmocka_unit_test(test_mpi_ranks_compute_what_one_process_computes),
        cmocka_unit_test(
            test_duffing_sweeps_up_and_down_show_hysteresis_on_the_harmonic_balance_branches),
        cmocka_unit_test(test_a_forced_van_der_pol_torus_stays_quasi_periodic_with_its_exponent),
        cmocka_unit_test(test_bad_sweeps_are_refused_and_bad_points_recorded),
        cmocka_unit_test(test_floquet_check_classifies_a_slow_period_doubling_whatever_the_range),
    };
    int failed = cmocka_run_group_tests_name("sweep", tests, NULL, NULL);
    gr_sweep_mpi_finalize();
    return failed;
}
