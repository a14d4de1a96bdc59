/* tests/test_report.c: `gearrig report` and `gearrig claims` end to end.
 *
 * A two-setup session (GMBP and OSG at condition 1, against the stand-ins of rigdata/):
 * every figure the HTML embeds exists beside it, summary.json holds the numbers the HTML
 * shows, the title says the test data are synthetic, and a previous report is replaced
 * whole. The claims: with the expectations the data give, exit 0; with one expectation
 * flipped, exit 1 and that claim named as differing.
 *
 * The destination: only a previous report (its summary.json written by gearrig) is
 * replaced; a file, another folder, or a folder holding an input of the session is refused
 * before anything is computed and left as it was. Sessions that name a missing file, or two
 * setups of one design and condition, are refused at once naming the session's line. The
 * report folder gets the umask's mode, and its recorded command can be pasted into a shell.
 * SVG figures are written only with --svg; progress goes to stderr only when it is a
 * terminal (a pseudo-terminal here), one line per setup and study and the total at the end,
 * and --quiet silences it.
 *
 * The figures (check_figures) are read through the JSON description each writes beside it
 * (plot.h): what is marked, what each panel holds and the ranges drawn, checked against
 * numbers computed here from the gear configs and summary.json.
 */
#define _XOPEN_SOURCE 700 /* posix_openpt */

#include "testutil.h"

#include "gearrig/json.h"
#include "gearrig/replace.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <sys/wait.h>

static const char *
session(const char *dir)
{
    const char *path = tu_path(dir, "s.ini");
    char cwd[1024], text[6000];
    assert_non_null(getcwd(cwd, sizeof cwd)); /* the tests run from the repository root */
    snprintf(text, sizeof text,
             "[session]\nname = t\ntitle = test session\nclaims = c.ini\nsweeps = w.ini\n"
             "[setup.1]\nlabel = GMBP 1\ngear = %s/configs/gmbp.ini\ncondition = 1\n"
             "test = %s/rigdata/gmbp-1.ini\n"
             "[setup.2]\nlabel = OSG 1\ngear = %s/configs/osg.ini\ncondition = 1\n"
             "test = %s/rigdata/osg-1.ini\n",
             cwd, cwd, cwd, cwd);
    tu_write(path, text);
    snprintf(text, sizeof text,
             "[sweeps]\ntransient_periods = 50\nsample_periods = 32\nlyapunov = no\n"
             "[design.1]\ngear = %s/configs/gmbp.ini\n[design.2]\ngear = %s/configs/osg.ini\n"
             "[sweep.1]\nlabel = damping\nparam = damping\nfrom = 0.05\nto = 0.1\nsteps = 2\n"
             "omega = 1.1\n",
             cwd, cwd);
    tu_write(tu_path(dir, "w.ini"), text);
    return strdup(path);
}

static void
claims_file(const char *dir, const char *expect_3)
{
    char text[2000];
    snprintf(text, sizeof text,
             "[claims]\nsummary = out/summary.json\ngmbp = GMBP\nosg = OSG\n"
             "[claim.3]\nstatement = 2x dominates on the GMBP\nwhere = Section 6\n"
             "metric = gmbp_2x_dominates\nlocation = output-bearing-cover\ndirection = y\n"
             "expect_simulation = %s\nnote = test\n",
             expect_3);
    tu_write(tu_path(dir, "c.ini"), text);
}

/* A figure's JSON description, parsed (plot.h). */
static gr_json *
figure_doc(const char *dir, const char *name)
{
    char rel[200];
    snprintf(rel, sizeof rel, "out/%s.json", name);
    char *text = tu_read(tu_path(dir, rel));
    if (!text)
        fail_msg("no description of figure %s", name);
    gr_json *d = gr_json_parse(text);
    free(text);
    assert_non_null(d);
    snprintf(rel, sizeof rel, "%s.png", name);
    assert_string_equal(gr_json_string(gr_json_get(d, "figure")), rel);
    return d;
}

static void
range_of(const gr_json *o, const char *key, double r[2])
{
    const gr_json *a = gr_json_get(o, key);
    assert_int_equal(gr_json_size(a), 2);
    assert_true(gr_json_number(gr_json_at(a, 0), &r[0]));
    assert_true(gr_json_number(gr_json_at(a, 1), &r[1]));
}

/* Every series of every panel lies inside its axis, off the frame. */
static void
assert_series_in_view(const gr_json *d)
{
    const gr_json *ps = gr_json_get(d, "panels");
    assert_true(gr_json_size(ps) >= 1);
    for (size_t p = 0; p < gr_json_size(ps); p++) {
        const gr_json *pn = gr_json_at(ps, p);
        assert_non_null(strchr(gr_json_string(gr_json_get(pn, "ylabel")), '['));
        double yr[2], dr[2];
        range_of(pn, "y_range", yr);
        const gr_json *ss = gr_json_get(pn, "series");
        for (size_t s = 0; s < gr_json_size(ss); s++) {
            range_of(gr_json_at(ss, s), "y_data_range", dr);
            if (!(dr[0] >= yr[0] && dr[1] < yr[1] && (dr[0] > yr[0] || dr[1] > dr[0])))
                fail_msg("series %zu of panel %zu [%g, %g] not inside its axis [%g, %g]", s, p,
                         dr[0], dr[1], yr[0], yr[1]);
        }
    }
}

/* The figures show what they say: the spectra mark every mesh order of the band at k z n /
 * 60 (z pinion teeth and n rpm read here from the gear config) and show the simulation and
 * the test in panels of one scale; GMBP against OSG holds the summary.json levels in dB
 * re 1 um/s^2 (20 log10 of the RMS over 1e-6, a line's RMS its peak / sqrt 2); the time
 * figure's denoised trace is not flat; the bifurcation diagram holds every Poincare sample;
 * the spectrograms reach 1600 Hz; every axis has a unit. */
static void
check_figures(const char *dir, const gr_json *doc)
{
    char cwd[1024], gear[1200];
    assert_non_null(getcwd(cwd, sizeof cwd));
    static const char *const slug[2] = {"gmbp-1", "osg-1"}, *const cfg[2] = {"gmbp", "osg"};
    for (int k = 0; k < 2; k++) {
        snprintf(gear, sizeof gear, "%s/configs/%s.ini", cwd, cfg[k]);
        double mesh_hz = tu_ini_number(gear, "pinion", "teeth")
                         * tu_ini_number(gear, "condition.1", "speed_rpm") / 60.0;
        size_t orders = (size_t)floor(1600.0 / mesh_hz);
        assert_true(orders >= 4); /* 375 Hz and 351.5 Hz: 1x-4x in the band */
        for (int ch = 0; ch < 4; ch++) {
            char name[64];
            snprintf(name, sizeof name, "spectrum-%s-%d", slug[k], ch);
            gr_json *d = figure_doc(dir, name);
            tu_assert_contains(gr_json_string(gr_json_get(d, "xlabel")), "[Hz]");
            tu_assert_contains(gr_json_string(gr_json_get(d, "note")), "SYNTHETIC STAND-IN");
            const gr_json *mk = gr_json_get(d, "markers");
            assert_int_equal(gr_json_size(mk), orders);
            for (size_t j = 0; j < orders; j++) {
                double x = NAN;
                char label[32];
                assert_true(gr_json_number(gr_json_get(gr_json_at(mk, j), "x"), &x));
                assert_true(fabs(x - (double)(j + 1) * mesh_hz) < 1e-9 * mesh_hz);
                snprintf(label, sizeof label, "%zux", j + 1);
                assert_string_equal(gr_json_string(gr_json_get(gr_json_at(mk, j), "label")), label);
            }
            /* Two panels, simulation then test, one scale, each in its own colour. */
            const gr_json *ps = gr_json_get(d, "panels");
            assert_int_equal(gr_json_size(ps), 2);
            double r0[2], r1[2];
            range_of(gr_json_at(ps, 0), "y_range", r0);
            range_of(gr_json_at(ps, 1), "y_range", r1);
            assert_true(r0[0] == r1[0] && r0[1] == r1[1]);
            const gr_json *s0 = gr_json_at(gr_json_get(gr_json_at(ps, 0), "series"), 0);
            const gr_json *s1 = gr_json_at(gr_json_get(gr_json_at(ps, 1), "series"), 0);
            assert_string_equal(gr_json_string(gr_json_get(s0, "label")), "simulation");
            assert_string_equal(gr_json_string(gr_json_get(s1, "label")), "test");
            double c0 = 0, c1 = 0;
            assert_true(gr_json_number(gr_json_get(s0, "colour_index"), &c0));
            assert_true(gr_json_number(gr_json_get(s1, "colour_index"), &c1));
            assert_true(c0 != c1);
            assert_series_in_view(d);
            gr_json_destroy(d);
        }
        /* The time signals: three panels in ms; the denoised trace spans at least half the
         * raw one's range (it was drawn flat at 0 once). */
        char name[64];
        snprintf(name, sizeof name, "time-%s", slug[k]);
        gr_json *d = figure_doc(dir, name);
        tu_assert_contains(gr_json_string(gr_json_get(d, "xlabel")), "[ms]");
        tu_assert_contains(gr_json_string(gr_json_get(d, "note")), "denoising removed");
        const gr_json *ps = gr_json_get(d, "panels");
        assert_int_equal(gr_json_size(ps), 3);
        double raw[2], den[2];
        range_of(gr_json_at(gr_json_get(gr_json_at(ps, 0), "series"), 0), "y_data_range", raw);
        range_of(gr_json_at(gr_json_get(gr_json_at(ps, 1), "series"), 0), "y_data_range", den);
        assert_true(raw[1] - raw[0] > 0);
        assert_true(den[1] - den[0] > 0.5 * (raw[1] - raw[0]));
        assert_series_in_view(d);
        gr_json_destroy(d);
        for (int src = 0; src < 2; src++) {
            snprintf(name, sizeof name, "spectrogram-%s-%s", slug[k], src ? "test" : "sim");
            d = figure_doc(dir, name);
            double yr[2], nx = 0;
            range_of(d, "y_range", yr);
            assert_true(yr[1] >= 1600.0 && yr[1] < 1620.0);
            assert_true(gr_json_number(gr_json_get(d, "nx"), &nx) && nx >= 10);
            tu_assert_contains(gr_json_string(gr_json_get(d, "zlabel")), "dB re 1");
            tu_assert_contains(gr_json_string(gr_json_get(d, "ylabel")), "[Hz]");
            gr_json_destroy(d);
        }
    }
    /* GMBP against OSG, condition 1: groups GMBP sim, OSG sim, GMBP test, OSG test. */
    gr_json *d = figure_doc(dir, "designs-1");
    tu_assert_contains(gr_json_string(gr_json_get(d, "ylabel")), "dB re 1");
    const gr_json *groups = gr_json_get(d, "groups");
    assert_int_equal(gr_json_size(groups), 4);
    for (size_t g = 0; g < 4; g++) {
        const char *want_design = g % 2 ? "OSG" : "GMBP", *src = g < 2 ? "simulation" : "test";
        char label[64];
        snprintf(label, sizeof label, "%s, %s", want_design, src);
        assert_string_equal(gr_json_string(gr_json_get(gr_json_at(groups, g), "label")), label);
        const gr_json *c = NULL;
        for (size_t i = 0; i < gr_json_size(gr_json_get(doc, "setups")); i++) {
            const gr_json *st = gr_json_at(gr_json_get(doc, "setups"), i);
            if (strcmp(gr_json_string(gr_json_get(st, "design")), want_design))
                continue;
            const gr_json *chs = gr_json_get(gr_json_get(st, src), "channels");
            for (size_t j = 0; j < gr_json_size(chs); j++)
                if (!strcmp(gr_json_string(gr_json_get(gr_json_at(chs, j), "location")),
                            "output-bearing-cover")
                    && !strcmp(gr_json_string(gr_json_get(gr_json_at(chs, j), "direction")), "y"))
                    c = gr_json_at(chs, j);
        }
        assert_non_null(c);
        const gr_json *vals = gr_json_get(gr_json_at(groups, g), "values");
        assert_true(gr_json_size(vals) >= 5); /* band RMS and 1x-4x at least */
        for (size_t k = 0; k < gr_json_size(vals); k++) {
            double v = NAN, a = NAN;
            assert_true(gr_json_number(gr_json_at(vals, k), &v));
            if (k == 0)
                assert_true(gr_json_number(gr_json_get(c, "band_rms_m_s2"), &a));
            else { /* a line by its band power where found, else its peak (compare.h) */
                const gr_json *hk = gr_json_at(gr_json_get(c, "harmonics"), k - 1);
                bool found = false;
                double band_rms = NAN;
                assert_true(gr_json_number(gr_json_get(hk, "amp_peak_m_s2"), &a));
                a /= sqrt(2.0);
                if (gr_json_bool(gr_json_get(hk, "found"), &found) && found
                    && gr_json_number(gr_json_get(hk, "amp_band_rms_m_s2"), &band_rms)
                    && band_rms > 0)
                    a = band_rms;
            }
            if (fabs(v - 20.0 * log10(a / 1e-6)) > 1e-9)
                fail_msg("designs-1 group %zu bar %zu: %.12g dB, summary.json gives %.12g", g, k, v,
                         20.0 * log10(a / 1e-6));
        }
    }
    gr_json_destroy(d);
    /* The bifurcation diagram: every Poincare sample, 2 steps x 32 samples a design, inside
     * the axis whose range the summary's extremes give. */
    d = figure_doc(dir, "bifurcation-0");
    const gr_json *ps = gr_json_get(d, "panels");
    assert_int_equal(gr_json_size(ps), 1); /* lyapunov = no: no lambda panel */
    const gr_json *des = gr_json_get(gr_json_at(gr_json_get(doc, "sweeps"), 0), "designs");
    for (size_t k = 0; k < 2; k++) {
        const gr_json *s = gr_json_at(gr_json_get(gr_json_at(ps, 0), "series"), k);
        double n = 0, dr[2], lo = INFINITY, hi = -INFINITY;
        assert_true(gr_json_number(gr_json_get(s, "n"), &n));
        assert_true(n == 2 * 32);
        const gr_json *pts = gr_json_get(gr_json_at(des, k), "points");
        for (size_t j = 0; j < gr_json_size(pts); j++) {
            double a, b;
            assert_true(gr_json_number(gr_json_get(gr_json_at(pts, j), "dte_bar_min"), &a));
            assert_true(gr_json_number(gr_json_get(gr_json_at(pts, j), "dte_bar_max"), &b));
            lo = fmin(lo, a);
            hi = fmax(hi, b);
        }
        range_of(s, "y_data_range", dr);
        assert_true(dr[0] == lo && dr[1] == hi);
    }
    assert_series_in_view(d);
    gr_json_destroy(d);
}

/* The coarse map (report_map.c): map.csv holds 6 x 5 grid points for each of the two
 * designs; summary.json's counts per class are those of the CSV's rows, counted here from
 * its class and period columns; the page shows the section and the figure, whose
 * description has the grid's shape for both designs. */
static void
check_map(const char *dir, const gr_json *doc, const char *html)
{
    tu_assert_contains(html, "<h2>Chaos map: Omega x static transmission error (coarse)</h2>");
    char *csv = tu_read(tu_path(dir, "out/map.csv"));
    assert_non_null(csv);
    const gr_json *ds = gr_json_get(gr_json_get(doc, "map"), "designs");
    assert_int_equal(gr_json_size(ds), 2);
    for (size_t d = 0; d < 2; d++) {
        const char *name = gr_json_string(gr_json_get(gr_json_at(ds, d), "design"));
        assert_non_null(name);
        static const char *const cats[] = {"period-1",       "period-2", "period-3 or more",
                                           "quasi-periodic", "chaotic",  "unsettled",
                                           "unresolved",     "failed"};
        long count[8] = {0}, rows = 0;
        for (const char *line = strchr(csv, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
            char design[16], cls[32];
            double y, x;
            int period;
            assert_int_equal(
                sscanf(line, "%15[^,],%lf,%lf,up,%31[^,],%d,", design, &y, &x, cls, &period), 5);
            if (strcmp(design, name) != 0)
                continue;
            rows++;
            int c = strcmp(cls, "periodic") == 0         ? (period == 1   ? 0
                                                            : period == 2 ? 1
                                                                          : 2)
                    : strcmp(cls, "quasi-periodic") == 0 ? 3
                    : strcmp(cls, "chaotic") == 0        ? 4
                    : strcmp(cls, "unsettled") == 0      ? 5
                    : strcmp(cls, "unresolved") == 0     ? 6
                                                         : 7;
            count[c]++;
        }
        assert_int_equal(rows, 6 * 5);
        const gr_json *pts = gr_json_get(gr_json_at(ds, d), "points");
        for (size_t c = 0; c < 8; c++) {
            double v = -1;
            assert_true(gr_json_number(gr_json_get(pts, cats[c]), &v));
            assert_true(v == (double)count[c]);
        }
    }
    char *desc = tu_read(tu_path(dir, "out/map.json"));
    gr_json *fig = gr_json_parse(desc);
    assert_non_null(fig);
    const gr_json *panels = gr_json_get(fig, "panels");
    assert_int_equal(gr_json_size(panels), 2);
    for (size_t p = 0; p < 2; p++) {
        double nx = 0, ny = 0;
        assert_true(gr_json_number(gr_json_get(gr_json_at(panels, p), "nx"), &nx) && nx == 6);
        assert_true(gr_json_number(gr_json_get(gr_json_at(panels, p), "ny"), &ny) && ny == 5);
    }
    gr_json_destroy(fig);
    free(desc);
    free(csv);
}

static void
test_report_writes_every_figure_and_its_numbers_and_claims_guard_the_verdicts(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *s = session(dir);
    claims_file(dir, "holds");
    char out[600];
    snprintf(out, sizeof out, "%s/out", dir);
    /* A previous report in the way (recognised by its summary.json) is replaced whole. */
    assert_int_equal(mkdir(out, 0755), 0);
    tu_write(tu_path(dir, "out/summary.json"), "{\"generated_by\": \"gearrig 0.0.1\"}");
    tu_write(tu_path(dir, "out/stale.txt"), "old");
    tu_result r = tu_run("report", s, "-o", out, NULL);
    if (r.status != 0)
        fail_msg("report failed: %s", r.err);
    tu_assert_contains(r.out, "SYNTHETIC STAND-IN");
    /* No progress: stderr is a pipe here, not a terminal. */
    assert_null(strstr(r.err, "gearrig report: ["));
    tu_run_free(&r);
    assert_null(tu_read(tu_path(dir, "out/stale.txt")));
    char *html = tu_read(tu_path(dir, "out/index.html"));
    assert_non_null(html);
    tu_assert_contains(html, "<title>SYNTHETIC STAND-IN: test session</title>");
    /* 2 setups x 4 channels of spectra, 2 time signals, 2 x 2 spectrograms, GMBP against
     * OSG for condition 1, one bifurcation diagram (no Lyapunov panel: lyapunov = no): all
     * embedded. */
    size_t images = 0;
    for (const char *p = html; (p = strstr(p, "data:image/png;base64,")); p++)
        images++;
    assert_int_equal(images, 2 * 4 + 2 + 4 + 1 + 1 + 1 /* the coarse map */);
    tu_assert_contains(html, "Bifurcation studies");
    const char *files[] = {"out/summary.json",          "out/spectra-gmbp-1.csv",
                           "out/spectra-osg-1.csv",     "out/designs-1.png",
                           "out/spectrum-gmbp-1-3.png", "out/time-osg-1.png"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char *b = tu_read(tu_path(dir, files[i]));
        if (!b)
            fail_msg("missing %s", files[i]);
        free(b);
    }
    /* No SVG without --svg: the page embeds PNG. */
    assert_null(tu_read(tu_path(dir, "out/designs-1.svg")));
    assert_null(tu_read(tu_path(dir, "out/spectrum-gmbp-1-3.svg")));
    /* The summary's numbers are the ones the HTML table shows (printed to 4 digits). */
    char *text = tu_read(tu_path(dir, "out/summary.json"));
    gr_json *doc = gr_json_parse(text);
    assert_non_null(doc);
    const gr_json *setup = gr_json_at(gr_json_get(doc, "setups"), 0);
    const gr_json *ch = gr_json_at(gr_json_get(gr_json_get(setup, "simulation"), "channels"), 3);
    double rms = NAN;
    assert_true(gr_json_number(gr_json_get(ch, "band_rms"), &rms));
    char cell[64];
    snprintf(cell, sizeof cell, "<td>%.4g</td>", rms);
    tu_assert_contains(html, cell);
    /* Keys with units beside the old ones: m/s^2, or g times standard gravity. */
    const char *unit = gr_json_string(gr_json_get(ch, "amp_unit"));
    assert_non_null(unit);
    double rms_si = NAN, g_n = strcmp(unit, "g") == 0 ? 9.80665 : 1.0;
    assert_true(gr_json_number(gr_json_get(ch, "band_rms_m_s2"), &rms_si));
    assert_true(fabs(rms_si - g_n * rms) <= 1e-12 * rms_si);
    assert_non_null(gr_json_get(ch, "rms_m_s2"));
    assert_non_null(gr_json_get(gr_json_at(gr_json_get(ch, "harmonics"), 0), "amp_peak_m_s2"));
    /* The summary first: GMBP against OSG recomputed here, 20 log10 of the ratio of the
     * setups' own band RMS and mesh lines on the output bearing cover y, and the quieter
     * design named in the page accordingly. */
    double band[2][2], amp[2][2][2]; /* [design][source], amp [..][order 1, 2] */
    for (size_t i = 0; i < 2; i++) {
        const gr_json *st = gr_json_at(gr_json_get(doc, "setups"), i);
        int d = strcmp(gr_json_string(gr_json_get(st, "design")), "OSG") == 0;
        for (int src = 0; src < 2; src++) {
            const gr_json *chs =
                gr_json_get(gr_json_get(st, src ? "test" : "simulation"), "channels");
            const gr_json *c = NULL;
            for (size_t k = 0; k < gr_json_size(chs); k++) {
                const gr_json *e = gr_json_at(chs, k);
                if (!strcmp(gr_json_string(gr_json_get(e, "location")), "output-bearing-cover")
                    && !strcmp(gr_json_string(gr_json_get(e, "direction")), "y"))
                    c = e;
            }
            assert_non_null(c);
            assert_true(gr_json_number(gr_json_get(c, "band_rms_m_s2"), &band[d][src]));
            /* A line is compared by its band power, as a sine's peak (sqrt 2 its RMS), where
             * it stands above its floor, else by its peak (compare.h). */
            for (size_t k = 0; k < 2; k++) {
                const gr_json *hk = gr_json_at(gr_json_get(c, "harmonics"), k);
                bool found = false;
                assert_true(gr_json_bool(gr_json_get(hk, "found"), &found));
                double band_rms = NAN;
                assert_true(gr_json_number(gr_json_get(hk, "amp_peak_m_s2"), &amp[d][src][k]));
                if (found && gr_json_number(gr_json_get(hk, "amp_band_rms_m_s2"), &band_rms)
                    && band_rms > 0)
                    amp[d][src][k] = sqrt(2.0) * band_rms;
            }
        }
    }
    const gr_json *cond = gr_json_at(gr_json_get(gr_json_get(doc, "summary"), "conditions"), 0);
    assert_string_equal(gr_json_string(gr_json_get(cond, "condition")), "1");
    for (int src = 0; src < 2; src++) {
        const gr_json *o = gr_json_get(cond, src ? "test" : "simulation");
        double db = NAN, want = 20 * log10(band[0][src] / band[1][src]);
        assert_true(gr_json_number(gr_json_get(o, "gmbp_vs_osg_band_rms_db"), &db));
        assert_true(fabs(db - want) < 1e-9);
        assert_string_equal(gr_json_string(gr_json_get(o, "quieter")), want < 0 ? "GMBP" : "OSG");
        for (size_t k = 0; k < 2; k++) {
            assert_true(gr_json_number(
                gr_json_get(gr_json_at(gr_json_get(o, "orders"), k), "gmbp_vs_osg_db"), &db));
            assert_true(fabs(db - 20 * log10(amp[0][src][k] / amp[1][src][k])) < 1e-9);
        }
        char line[200];
        snprintf(line, sizeof line,
                 "Condition 1, %s: <b class=\"quieter\">%s is quieter</b> by "
                 "%.1f dB",
                 src ? "test" : "simulation", want < 0 ? "GMBP" : "OSG", fabs(want));
        tu_assert_contains(html, line);
    }
    /* The summary comes before anything else of the page. */
    assert_true(strstr(html, "<section id=\"summary\">") < strstr(html, "<h2>What was run"));
    /* Verdict colours are the verdicts': claim 3 holds, as expected, so green, unmarked. */
    tu_assert_contains(html, "<span class=\"v-holds\" data-verdict=\"holds\">holds</span>");
    const gr_json *sw = gr_json_at(gr_json_get(doc, "sweeps"), 0);
    assert_int_equal(gr_json_size(gr_json_get(sw, "designs")), 2);
    assert_int_equal(gr_json_size(gr_json_get(gr_json_at(gr_json_get(sw, "designs"), 0), "points")),
                     2);
    bool synthetic = false;
    assert_true(gr_json_bool(gr_json_get(doc, "synthetic"), &synthetic));
    assert_true(synthetic);
    check_figures(dir, doc);
    check_map(dir, doc, html);
    gr_json_destroy(doc);
    free(text);
    /* Nothing missing: every image is embedded, every link names a file of the report. */
    assert_null(strstr(html, "<img alt=\"spectrum, simulation and test\" src=\"spectrum"));
    for (const char *p = html; (p = strstr(p, "href=\""));) {
        p += 6;
        const char *q = strchr(p, '"');
        assert_non_null(q);
        char name[256], rel[300];
        snprintf(name, sizeof name, "%.*s", (int)(q - p), p);
        snprintf(rel, sizeof rel, "out/%s", name);
        char *b = tu_read(tu_path(dir, rel));
        if (!b)
            fail_msg("broken link in index.html: %s", name);
        free(b);
    }
    free(html);
    /* Claims: the verdict the data give passes; the flipped expectation fails. */
    r = tu_run("claims", tu_path(dir, "c.ini"), NULL);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    claims_file(dir, "fails");
    r = tu_run("claims", tu_path(dir, "c.ini"), "--json", NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.out, "\"verdict\":\t\"holds\"");
    tu_assert_contains(r.err, "differ from their expectation");
    tu_run_free(&r);
    free((void *)(uintptr_t)s);
    tu_rmdir(dir);
}

static void
test_missing_summary_and_bad_session_are_errors(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    claims_file(dir, "holds");
    tu_result r = tu_run("claims", tu_path(dir, "c.ini"), NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "run `gearrig report` first");
    tu_run_free(&r);
    tu_write(tu_path(dir, "bad.ini"), "[session]\nname = x\n");
    r = tu_run("report", tu_path(dir, "bad.ini"), NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "missing required key");
    tu_run_free(&r);
    tu_rmdir(dir);
}

/* A summary with one GMBP setup whose 1x and 2x lines are given. */
static void
summary_with(const char *path, double a1, double a2)
{
    char text[1200];
    snprintf(text, sizeof text,
             "{\"setups\": [{\"design\": \"GMBP\", \"condition\": \"1\", \"simulation\": "
             "{\"channels\": [{\"location\": \"output-bearing-cover\", \"direction\": \"y\", "
             "\"band_rms\": 1.0, \"share_1x_2x\": 0.5, \"harmonics\": [{\"order\": 1, "
             "\"amp_peak\": %g}, {\"order\": 2, \"amp_peak\": %g}]}]}}]}",
             a1, a2);
    tu_write(path, text);
}

static void
test_changing_the_data_flips_the_verdict_and_the_exit_status(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    claims_file(dir, "holds");
    const char *sum = strdup(tu_path(dir, "sum.json"));
    summary_with(sum, 0.1, 0.3); /* 2x above 1x: holds, as expected */
    tu_result r = tu_run("claims", tu_path(dir, "c.ini"), "--summary", sum, NULL);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    summary_with(sum, 0.3, 0.1); /* the same claim on data where 1x is the larger */
    r = tu_run("claims", tu_path(dir, "c.ini"), "--summary", sum, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.out, "DIFFERS");
    tu_run_free(&r);
    free((void *)(uintptr_t)sum);
    tu_rmdir(dir);
}

/* ---- the destination and the session checked before computing ---- */

/* The text of [setup.N] for design ("gmbp", "osg") at condition 1, with absolute paths;
 * gear and test may be replaced (NULL: the shipped ones). 5 lines: section, label, gear,
 * condition, test. */
static void
setup_text(char *out, size_t n, int index, const char *design, const char *gear, const char *test)
{
    char cwd[512], g[600], t[600];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(g, sizeof g, "%s/configs/%s.ini", cwd, design);
    snprintf(t, sizeof t, "%s/rigdata/%s-1.ini", cwd, design);
    snprintf(out, n, "[setup.%d]\nlabel = %s %d\ngear = %s\ncondition = 1\ntest = %s\n", index,
             design, index, gear ? gear : g, test ? test : t);
}

/* A session at path: 3 lines of [session] (name, title), then extra and the setups. */
static void
write_session(const char *path, const char *extra, const char *setups)
{
    char text[8000];
    snprintf(text, sizeof text, "[session]\nname = t\ntitle = check\n%s%s", extra, setups);
    tu_write(path, text);
}

/* Entries of dir whose name contains part (temporary folders left behind). */
static size_t
count_containing(const char *dir, const char *part)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strstr(e->d_name, part) != NULL;
    closedir(d);
    return n;
}

/* Run the report of session into out; it must fail naming want, with nothing computed. */
static void
assert_refused(const char *dir, const char *session, const char *out, const char *want)
{
    tu_result r = tu_run("report", session, "-o", out, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, want);
    tu_run_free(&r);
    assert_int_equal(count_containing(dir, ".tmp."), 0);
}

static void
test_report_refuses_to_replace_a_file_or_a_folder_that_is_not_a_report(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char su[2000], path[600], want[800];
    setup_text(su, sizeof su, 1, "gmbp", NULL, NULL);
    write_session(tu_path(dir, "s.ini"), "", su);
    snprintf(path, sizeof path, "%s/plain.txt", dir);
    tu_write(path, "keep");
    snprintf(want, sizeof want, "refusing to replace a file with a report: '%s'", path);
    assert_refused(dir, tu_path(dir, "s.ini"), path, want);
    char *b = tu_read(path);
    assert_string_equal(b, "keep");
    free(b);
    /* A folder of one's own (no summary.json, or one that gearrig did not write). */
    snprintf(path, sizeof path, "%s/thesis", dir);
    assert_int_equal(mkdir(path, 0755), 0);
    tu_write(tu_path(dir, "thesis/thesis.tex"), "\\documentclass{book}");
    snprintf(want, sizeof want,
             "is not a gearrig report (no summary.json written by gearrig): "
             "'%s'",
             path);
    assert_refused(dir, tu_path(dir, "s.ini"), path, want);
    tu_write(tu_path(dir, "thesis/summary.json"), "{\"generated_by\": \"latexmk\"}");
    assert_refused(dir, tu_path(dir, "s.ini"), path, want);
    b = tu_read(tu_path(dir, "thesis/thesis.tex"));
    assert_string_equal(b, "\\documentclass{book}");
    free(b);
    tu_rmdir(dir);
}

static void
test_report_refuses_a_folder_that_holds_an_input_of_the_session(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char su[2000], sess[600], out[600], gear[600], want[1400];
    setup_text(su, sizeof su, 1, "gmbp", NULL, NULL);
    snprintf(out, sizeof out, "%s/s2", dir);
    assert_int_equal(mkdir(out, 0755), 0);
    snprintf(sess, sizeof sess, "%s/s2/sess.ini", dir);
    write_session(sess, "", su);
    /* The folder of the session, with a trailing slash too, and its parent. */
    snprintf(want, sizeof want, "holds an input of the session (%s): '%s'", sess, out);
    assert_refused(dir, sess, out, want);
    strcat(out, "/");
    assert_refused(dir, sess, out, want);
    snprintf(want, sizeof want, "holds an input of the session (%s): '%s'", sess, dir);
    assert_refused(dir, sess, dir, want);
    /* A previous report that now holds an input (a gear config copied into it). */
    snprintf(out, sizeof out, "%s/rep", dir);
    assert_int_equal(mkdir(out, 0755), 0);
    tu_write(tu_path(dir, "rep/summary.json"), "{\"generated_by\": \"gearrig 0.1.0\"}");
    char *g = tu_read("configs/gmbp.ini");
    assert_non_null(g);
    snprintf(gear, sizeof gear, "%s/rep/g.ini", dir);
    tu_write(gear, g);
    setup_text(su, sizeof su, 1, "gmbp", gear, NULL);
    write_session(tu_path(dir, "s3.ini"), "", su);
    snprintf(want, sizeof want, "holds an input of the session (%s): '%s'", gear, out);
    assert_refused(dir, tu_path(dir, "s3.ini"), out, want);
    char *after = tu_read(gear);
    assert_string_equal(after, g);
    free(after);
    free(g);
    tu_rmdir(dir);
}

/* #18 item 6: the gear config named by a test sidecar's `gear =` line is an input too. A
 * previous report holding that config (the sidecar elsewhere, pointing into the report) is
 * refused before anything is computed, and the config survives. Before the fix the report
 * ran, replaced the folder and deleted the config. */
static void
test_report_refuses_a_folder_that_holds_the_gear_config_of_a_test_sidecar(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char cwd[512], out[600], gear[700], side[700], text[2000], su[2000], want[1600];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(out, sizeof out, "%s/rep", dir);
    assert_int_equal(mkdir(out, 0755), 0);
    tu_write(tu_path(dir, "rep/summary.json"), "{\"generated_by\": \"gearrig 0.1.0\"}");
    char *g = tu_read("configs/gmbp.ini");
    assert_non_null(g);
    snprintf(gear, sizeof gear, "%s/rep/gmbp.ini", dir);
    tu_write(gear, g);
    /* The rig stand-in's sidecar, its recording named absolutely, its gear in rep/. */
    snprintf(text, sizeof text,
             "[recording]\nfile = %s/rigdata/gmbp-1.wav\nprovenance = "
             "synthetic\nsource = test\nfs_hz = 4096\ngear = rep/gmbp.ini\ncondition = 1\n"
             "[channel.4]\nname = wheel-y\nlocation = output-bearing-cover\ndirection = y\n"
             "unit = m/s^2\nscale = 490.33249999999998\n",
             cwd);
    snprintf(side, sizeof side, "%s/test.ini", dir);
    tu_write(side, text);
    setup_text(su, sizeof su, 1, "gmbp", NULL, side);
    write_session(tu_path(dir, "s.ini"), "", su);
    snprintf(want, sizeof want, "holds an input of the session (%s): '%s'", gear, out);
    assert_refused(dir, tu_path(dir, "s.ini"), out, want);
    char *after = tu_read(gear);
    assert_non_null(after);
    assert_string_equal(after, g);
    free(after);
    free(g);
    tu_rmdir(dir);
}

/* #18 item 9: the temporary and set-aside folders that killed reports left beside the
 * destination are removed by the next report when their process is gone, and kept when it
 * lives (pid 1). Before the fix they piled up (up to 13 MB each). */
static void
test_a_report_removes_the_leftovers_of_killed_reports_only(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char su[2000], dead_tmp[400], dead_old[400], live[400], out[300];
    fflush(NULL);
    pid_t pid = fork(); /* a process id that is surely gone once reaped */
    assert_true(pid >= 0);
    if (pid == 0)
        _exit(0);
    assert_int_equal(waitpid(pid, NULL, 0), pid);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(dead_tmp, sizeof dead_tmp, "%s.tmp.%ld.AbC123", out, (long)pid);
    snprintf(dead_old, sizeof dead_old, "%s.old.%ld", out, (long)pid);
    snprintf(live, sizeof live, "%s.old.1", out);
    const char *folders[3] = {dead_tmp, dead_old, live};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(mkdir(folders[i], 0755), 0);
        tu_write(tu_path(folders[i], "summary.json"), "{\"generated_by\": \"gearrig 0.1.0\"}");
    }
    setup_text(su, sizeof su, 1, "gmbp", NULL, NULL);
    write_session(tu_path(dir, "s.ini"), "", su);
    tu_result r = tu_run("report", tu_path(dir, "s.ini"), "-o", out, NULL);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    struct stat st;
    assert_int_not_equal(stat(dead_tmp, &st), 0);
    assert_int_not_equal(stat(dead_old, &st), 0);
    assert_int_equal(stat(live, &st), 0);
    assert_int_equal(stat(tu_path(out, "index.html"), &st), 0);
    gr_replace_remove_tree(dir);
    free(dir);
}

static void
test_two_setups_of_one_design_and_condition_are_refused_naming_the_line(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char a[2000], b[2000], both[4000], want[200];
    setup_text(a, sizeof a, 1, "gmbp", NULL, NULL);
    setup_text(b, sizeof b, 2, "gmbp", NULL, NULL);
    snprintf(both, sizeof both, "%s%s", a, b);
    write_session(tu_path(dir, "s.ini"), "", both);
    /* [setup.2] starts on line 3 + 5 + 1 = 9; its condition is its 4th line, 12. */
    snprintf(want, sizeof want,
             "s.ini:12: [setup.2] repeats the design and condition of "
             "[setup.1] (their outputs would both be named gmbp-1)");
    assert_refused(dir, tu_path(dir, "s.ini"), tu_path(dir, "out"), want);
    tu_rmdir(dir);
}

static void
test_a_missing_input_is_refused_before_computing_naming_the_session_line(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char su[2000], want[800], gone[600];
    const char *s = strdup(tu_path(dir, "s.ini"));
    setup_text(su, sizeof su, 1, "gmbp", NULL, NULL);
    /* The extra key is line 4. */
    write_session(s, "claims = nosuch.ini\n", su);
    snprintf(want, sizeof want,
             "s.ini:4: cannot open the claims file (No such file or "
             "directory): '%s/nosuch.ini'",
             dir);
    assert_refused(dir, s, tu_path(dir, "out"), want);
    write_session(s, "sweeps = nosuch.ini\n", su);
    snprintf(want, sizeof want,
             "s.ini:4: cannot open the sweeps file (No such file or "
             "directory): '%s/nosuch.ini'",
             dir);
    assert_refused(dir, s, tu_path(dir, "out"), want);
    /* The setup's gear is line 4 + 3 = 7 and its test 9 (no extra key: 6 and 8). */
    snprintf(gone, sizeof gone, "%s/gone.ini", dir);
    setup_text(su, sizeof su, 1, "gmbp", NULL, gone);
    write_session(s, "", su);
    snprintf(want, sizeof want,
             "s.ini:8: cannot open the recording sidecar (No such file or "
             "directory): '%s'",
             gone);
    assert_refused(dir, s, tu_path(dir, "out"), want);
    setup_text(su, sizeof su, 1, "gmbp", gone, NULL);
    write_session(s, "", su);
    snprintf(want, sizeof want,
             "s.ini:6: cannot open the gear config (No such file or "
             "directory): '%s'",
             gone);
    assert_refused(dir, s, tu_path(dir, "out"), want);
    /* An example after the setup: its recording key is line 3 + 5 + 3 = 11. */
    setup_text(su, sizeof su, 1, "gmbp", NULL, NULL);
    strcat(su, "[example.1]\nlabel = x\nrecording = gone.ini\n");
    write_session(s, "", su);
    snprintf(want, sizeof want,
             "s.ini:11: cannot open the example recording's sidecar (No such "
             "file or directory): '%s'",
             gone);
    assert_refused(dir, s, tu_path(dir, "out"), want);
    free((void *)(uintptr_t)s);
    tu_rmdir(dir);
}

/* The words a POSIX shell makes of line, one a line (sh's printf). */
static char *
shell_words(const char *dir, const char *line)
{
    char script[9000];
    snprintf(script, sizeof script, "printf '%%s\\n' %s\n", line);
    tu_write(tu_path(dir, "words.sh"), script);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "sh '%s' > '%s'", tu_path(dir, "words.sh"),
             tu_path(dir, "words.txt"));
    assert_int_equal(system(cmd), 0);
    return tu_read(tu_path(dir, "words.txt"));
}

static void
test_the_report_folder_follows_the_umask_and_its_command_can_be_pasted_back(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char su[2000], sdir[400], sess[500], odir[256], out[400], want[3000];
    snprintf(sdir, sizeof sdir, "%s/s\xc3\xbc ses", dir); /* "sü ses" */
    assert_int_equal(mkdir(sdir, 0755), 0);
    snprintf(sess, sizeof sess, "%s/sess.ini", sdir);
    setup_text(su, sizeof su, 1, "gmbp", NULL, NULL);
    write_session(sess, "", su);
    snprintf(odir, sizeof odir, "%s/sp ace 'q' \xc3\xbc", dir);
    assert_int_equal(mkdir(odir, 0755), 0);
    /* Over a previous report, named with a trailing slash. */
    snprintf(out, sizeof out, "%s/out", odir);
    assert_int_equal(mkdir(out, 0700), 0);
    snprintf(want, sizeof want, "%s/summary.json", out);
    tu_write(want, "{\"generated_by\": \"gearrig 0.0.1\"}");
    strcat(out, "/");
    mode_t old = umask(027);
    tu_result r = tu_run("report", sess, "-o", out, NULL);
    umask(old);
    if (r.status != 0)
        fail_msg("report failed: %s", r.err);
    tu_run_free(&r);
    struct stat st;
    assert_int_equal(stat(out, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0777 & ~027); /* as mkdir under umask 027 */
    /* An empty folder made beforehand (mkdir out && gearrig report -o out) has nothing to
     * lose: it is taken like an absent one (found by QA on 2026-12-14). */
    char empty[450];
    snprintf(empty, sizeof empty, "%s/empty", odir);
    assert_int_equal(mkdir(empty, 0755), 0);
    r = tu_run("report", sess, "-o", empty, NULL);
    if (r.status != 0)
        fail_msg("report into an empty folder failed: %s", r.err);
    tu_run_free(&r);
    snprintf(want, sizeof want, "%s/summary.json", empty);
    char *made = tu_read(want);
    assert_non_null(made);
    free(made);
    assert_int_equal(count_containing(odir, ".tmp."), 0);
    assert_int_equal(count_containing(odir, ".old."), 0);
    char *text = tu_read(tu_path(odir, "out/summary.json"));
    gr_json *doc = gr_json_parse(text);
    assert_non_null(doc);
    const char *command = gr_json_string(gr_json_get(doc, "command"));
    assert_non_null(command);
    char *words = shell_words(dir, command);
    snprintf(want, sizeof want, "gearrig\nreport\n%s\n-o\n%s\n", sess, out);
    assert_string_equal(words, want);
    free(words);
    gr_json_destroy(doc);
    free(text);
    tu_rmdir(dir);
}

/* A test recording in g: the report's spectra CSV and figures say m/s^2, so its values
 * must be 9.80665 times the g values `gearrig analyze` reads from the same recording
 * (reference: standard gravity, ISO 80000-3). The stand-in gmbp-1 is re-described in g with
 * its scale divided by 9.80665 (490.3325 / 9.80665 = 50 exactly), the same samples. */
static void
test_a_g_recording_is_shown_in_m_s2_in_the_spectra_csv(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char cwd[1024], text[4000];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(text, sizeof text,
             "[recording]\nfile = %s/rigdata/gmbp-1.wav\nprovenance = synthetic\nsource = t\n"
             "fs_hz = 4096\ngear = %s/configs/gmbp.ini\ncondition = 1\n"
             "[channel.1]\nname = px\nlocation = input-bearing-cover\ndirection = x\nunit = g\n"
             "scale = 50\n",
             cwd, cwd);
    tu_write(tu_path(dir, "g.ini"), text);
    snprintf(text, sizeof text,
             "[session]\nname = t\ntitle = t\n[setup.1]\nlabel = GMBP 1\n"
             "gear = %s/configs/gmbp.ini\ncondition = 1\ntest = %s\n",
             cwd, tu_path(dir, "g.ini"));
    tu_write(tu_path(dir, "s.ini"), text);
    char out[600], s_ini[600], g_ini[600], csv[600];
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(s_ini, sizeof s_ini, "%s", tu_path(dir, "s.ini"));
    snprintf(g_ini, sizeof g_ini, "%s", tu_path(dir, "g.ini"));
    snprintf(csv, sizeof csv, "%s", tu_path(dir, "g.csv"));
    tu_result r = tu_run("report", s_ini, "-o", out, NULL);
    if (r.status != 0)
        fail_msg("report failed: %s", r.err);
    tu_run_free(&r);
    r = tu_run("analyze", g_ini, "--csv", csv, NULL);
    assert_int_equal(r.status, 0);
    tu_run_free(&r);
    char *rep = tu_read(tu_path(dir, "out/spectra-gmbp-1.csv")), *ana = tu_read(csv);
    assert_non_null(rep);
    assert_non_null(ana);
    tu_assert_contains(rep, "test_input-bearing-cover_x_amp_peak_m_s2");
    tu_assert_contains(ana, "px_amp_peak_g");
    /* Row by row: report "f,sim,test" against analyze "f,g". */
    char *p = strchr(rep, '\n') + 1, *q = strchr(ana, '\n') + 1;
    size_t rows = 0;
    while (*p && *q) {
        double f1, sim, test, f2, g;
        if (sscanf(p, "%lf,%lf,%lf", &f1, &sim, &test) != 3 || sscanf(q, "%lf,%lf", &f2, &g) != 2)
            break;
        tu_assert_near(f1, f2, 1e-6);
        if (fabs(test - 9.80665 * g) > 1e-7 * 9.80665 * g + 1e-30)
            fail_msg("%g Hz: %.9g m/s^2 in the report, %.9g g in analyze (x 9.80665 = %.9g)", f1,
                     test, g, 9.80665 * g);
        rows++;
        p = strchr(p, '\n');
        q = strchr(q, '\n');
        if (!p || !q)
            break;
        p++;
        q++;
    }
    assert_int_equal(rows, 3201);
    free(rep);
    free(ana);
    tu_rmdir(dir);
}

/* Run `gearrig report session -o out [flag]` with stderr on a pseudo-terminal; what the
 * terminal received, and the exit status in *status. */
static char *
report_on_a_terminal(const char *session, const char *out, const char *flag, int *status)
{
    int m = posix_openpt(O_RDWR | O_NOCTTY);
    assert_true(m >= 0);
    assert_int_equal(grantpt(m), 0);
    assert_int_equal(unlockpt(m), 0);
    const char *name = ptsname(m);
    assert_non_null(name);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int sl = open(name, O_RDWR | O_NOCTTY);
        int nul = open("/dev/null", O_RDWR);
        if (sl < 0 || nul < 0 || dup2(sl, 2) < 0 || dup2(nul, 1) < 0 || dup2(nul, 0) < 0)
            _exit(126);
        close(m);
        execl(tu_program(), tu_program(), "report", session, "-o", out, flag, (char *)NULL);
        _exit(127);
    }
    size_t len = 0, cap = 1 << 16;
    char *buf = malloc(cap);
    assert_non_null(buf);
    for (;;) { /* until the terminal's last writer closes it (EIO on Linux) */
        ssize_t k = read(m, buf + len, cap - 1 - len);
        if (k <= 0 && !(k < 0 && errno == EINTR))
            break;
        if (k > 0)
            len += (size_t)k;
        assert_true(len < cap - 1);
    }
    buf[len] = '\0';
    close(m);
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    *status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return buf;
}

static void
test_progress_on_a_terminal_unless_quiet_and_svg_only_when_asked(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *s = session(dir);
    claims_file(dir, "holds");
    char out[600];
    snprintf(out, sizeof out, "%s/out", dir);
    int status = -1;
    char *tty = report_on_a_terminal(s, out, "--svg", &status);
    if (status != 0)
        fail_msg("report failed: %s", tty);
    /* One line per setup and per design of the study, in order, then the total. */
    const char *want[] = {"setup 1/2 (GMBP 1) simulated, analysed and compared",
                          "setup 2/2 (OSG 1) simulated, analysed and compared",
                          "study 1/1 (damping) swept for GMBP: 2 points",
                          "study 1/1 (damping) swept for OSG: 2 points",
                          "summary.json and index.html written; verdicts: 1",
                          "gearrig report: done in "};
    const char *at = tty;
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const char *p = strstr(at, want[i]);
        if (!p)
            fail_msg("not on the terminal, or out of order: '%s' in\n%s", want[i], tty);
        at = p;
    }
    /* The page weight is index.html's size, in MB to 2 decimals. */
    struct stat st;
    assert_int_equal(stat(tu_path(dir, "out/index.html"), &st), 0);
    char weight[64];
    snprintf(weight, sizeof weight, "index.html %.2f MB", (double)st.st_size / 1e6);
    tu_assert_contains(tty, weight);
    free(tty);
    char *b = tu_read(tu_path(dir, "out/designs-1.svg")); /* --svg: beside the PNG */
    assert_non_null(b);
    tu_assert_contains(b, "</svg>");
    free(b);
    b = tu_read(tu_path(dir, "out/spectrum-gmbp-1-3.svg"));
    assert_non_null(b);
    free(b);
    tty = report_on_a_terminal(s, out, "--quiet", &status);
    assert_int_equal(status, 0);
    assert_string_equal(tty, "");
    free(tty);
    free((void *)(uintptr_t)s);
    tu_rmdir(dir);
}

/* ---- the Floquet crossings of a study (docs/report.md) ---- */

/* One CSV row's fields, split in place at the commas (the report's sweep CSV quotes only
 * its last field, the error, which these rows leave empty). */
static size_t
csv_fields(char *line, char **f, size_t max)
{
    size_t n = 0;
    for (char *p = line; n < max;) {
        f[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
    }
    return n;
}

static size_t
csv_column(char **head, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(head[i], name))
            return i;
    fail_msg("no column %s in the sweep CSV", name);
    return 0;
}

typedef struct {
    double x;
    char type[32];
} crossing;

/* The crossings of a sweep CSV by the rule of docs/report.md (gearrig/bifurcation.h), worked
 * here from the CSV's own floquet_* columns: between neighbouring rows of one direction with
 * a decided verdict (stable, weakly-stable, unstable; undecided rows stepped over, a row
 * without a verdict breaking the run), the same floquet_period with the verdict changing
 * between stable and unstable (placed where the moduli's line reaches 1, typed by the
 * unstable row), or periods p and 2p both not unstable with the p row period-doubling
 * (midway). */
static size_t
crossings_of_csv(const char *path, crossing *out, size_t max, size_t *rows_out)
{
    char *text = tu_read(path);
    if (!text)
        fail_msg("no sweep CSV %s", path);
    char *save = NULL, *line = strtok_r(text, "\n", &save);
    char *head[40];
    size_t nh = csv_fields(line, head, 40);
    size_t c_x = 0, c_dir = csv_column(head, nh, "direction"),
           c_mod = csv_column(head, nh, "floquet_max_modulus"),
           c_typ = csv_column(head, nh, "floquet_crossing"),
           c_ver = csv_column(head, nh, "floquet_verdict"),
           c_per = csv_column(head, nh, "floquet_period");
    size_t n = 0, rows = 0;
    bool have = false;
    double px = 0, pm = 0;
    int pp = 0;
    bool pu = false;
    char pdir[8] = "", ptyp[32] = "";
    while ((line = strtok_r(NULL, "\n", &save))) {
        char *f[40];
        size_t nf = csv_fields(line, f, 40);
        assert_true(nf >= nh);
        rows++;
        if (!f[c_ver][0]) { /* no summary: the run breaks */
            have = false;
            continue;
        }
        if (!strcmp(f[c_ver], "undecided") || !f[c_mod][0])
            continue;
        double x = strtod(f[c_x], NULL), m = strtod(f[c_mod], NULL);
        int per = atoi(f[c_per]);
        bool u = !strcmp(f[c_ver], "unstable");
        if (have && !strcmp(pdir, f[c_dir]) && n < max) {
            if (per == pp && u != pu) {
                out[n].x = px + (x - px) * (1.0 - pm) / (m - pm);
                snprintf(out[n].type, sizeof out[n].type, "%s", u ? f[c_typ] : ptyp);
                n++;
            } else if (!u && !pu && (per == 2 * pp || pp == 2 * per)
                       && !strcmp(per < pp ? f[c_typ] : ptyp, "period-doubling")) {
                out[n].x = 0.5 * (px + x);
                snprintf(out[n].type, sizeof out[n].type, "period-doubling");
                n++;
            }
        }
        have = true;
        px = x;
        pm = m;
        pp = per;
        pu = u;
        snprintf(pdir, sizeof pdir, "%s", f[c_dir]);
        snprintf(ptyp, sizeof ptyp, "%s", f[c_typ]);
    }
    free(text);
    *rows_out = rows;
    return n;
}

/* The GMBP with a static transmission error of 10 um has a period doubling near Omega 2.5
 * (docs/sweeps.md, measured: period 2 at 2.4-2.5, period 1 from 2.55), so a study over
 * 2.4-2.6 has a crossing to mark. The figure's markers, summary.json's list and the page
 * must give exactly the crossings the sweep CSV's own floquet columns give by the rule
 * (crossings_of_csv, above), each marker drawn inside the diagram's DTE range, with the
 * glyph of its type. The study must have a crossing for the test to mean anything: it says
 * so when it has none. */
static void
test_the_bifurcation_figure_marks_the_floquet_crossings_the_sweep_csv_gives(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char cwd[1024], text[4000];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(text, sizeof text,
             "[session]\nname = t\ntitle = floquet\nsweeps = w.ini\n"
             "[setup.1]\nlabel = GMBP 1\ngear = %s/configs/gmbp.ini\ncondition = 1\n"
             "test = %s/rigdata/gmbp-1.ini\n",
             cwd, cwd);
    tu_write(tu_path(dir, "s.ini"), text);
    snprintf(text, sizeof text,
             "[sweeps]\ntransient_periods = 300\nsample_periods = 64\nlyapunov = no\n"
             "floquet = yes\n[design.1]\ngear = %s/configs/gmbp.ini\n"
             "[sweep.1]\nlabel = speed, e = 10 um\nparam = speed\nfrom = 2.4\nto = 2.6\n"
             "steps = 2\ndense_steps = 5\nstatic_error_um = 10\n",
             cwd);
    tu_write(tu_path(dir, "w.ini"), text);
    char out[600];
    snprintf(out, sizeof out, "%s/out", dir);
    /* --dense: the study at its dense_steps, 5, not its steps, 2. */
    tu_result r = tu_run("report", tu_path(dir, "s.ini"), "-o", out, "--dense", NULL);
    if (r.status != 0)
        fail_msg("report failed: %s", r.err);
    tu_run_free(&r);

    crossing want[32];
    size_t rows = 0;
    size_t nw = crossings_of_csv(tu_path(dir, "out/sweep-0-gmbp.csv"), want, 32, &rows);
    assert_int_equal(rows, 5);
    if (nw == 0)
        fail_msg("the study has no Floquet crossing to check (sweep-0-gmbp.csv)");

    static const char *const types[3] = {"fold", "period-doubling", "neimark-sacker"};
    static const char *const legends[3] = {"fold", "flip", "N-S"};
    static const char *const glyphs[3] = {"square", "triangle", "circle"};
    gr_json *d = figure_doc(dir, "bifurcation-0");
    const gr_json *ss = gr_json_get(gr_json_at(gr_json_get(d, "panels"), 0), "series");
    double dots[2];
    range_of(gr_json_at(ss, 0), "y_data_range", dots); /* the GMBP's samples */
    size_t got = 0;
    for (size_t s = 1; s < gr_json_size(ss); s++) {
        const gr_json *m = gr_json_at(ss, s);
        const char *label = gr_json_string(gr_json_get(m, "label"));
        int t = -1;
        for (int k = 0; k < 3; k++) {
            char full[64];
            snprintf(full, sizeof full, "GMBP %s", legends[k]);
            if (!strcmp(label, full))
                t = k;
        }
        if (t < 0)
            fail_msg("series %zu of the diagram is not a crossing: '%s'", s, label);
        assert_string_equal(gr_json_string(gr_json_get(m, "mark")), glyphs[t]);
        const gr_json *xs = gr_json_get(m, "x"), *ys = gr_json_get(m, "y");
        for (size_t j = 0; j < gr_json_size(xs); j++, got++) {
            double x = NAN, y = NAN;
            assert_true(gr_json_number(gr_json_at(xs, j), &x));
            assert_true(gr_json_number(gr_json_at(ys, j), &y));
            bool found = false;
            for (size_t w = 0; w < nw && !found; w++)
                found = !strcmp(want[w].type, types[t]) && fabs(want[w].x - x) < 1e-9;
            if (!found)
                fail_msg("the figure marks a %s at Omega %.6f that the CSV does not give", types[t],
                         x);
            assert_true(y >= dots[0] && y <= dots[1]);
        }
    }
    assert_int_equal(got, nw);
    tu_assert_contains(gr_json_string(gr_json_get(d, "note")), "triangle flip = period doubling");
    assert_series_in_view(d);
    gr_json_destroy(d);

    /* summary.json lists the same, and the page names each. */
    char *js = tu_read(tu_path(dir, "out/summary.json"));
    gr_json *doc = gr_json_parse(js);
    free(js);
    const gr_json *st = gr_json_at(gr_json_get(doc, "sweeps"), 0);
    double steps = 0;
    assert_true(gr_json_number(gr_json_get(st, "steps"), &steps) && steps == 5);
    tu_assert_contains(gr_json_string(gr_json_get(doc, "command")), "--dense");
    const gr_json *e = gr_json_at(gr_json_get(st, "designs"), 0);
    assert_string_equal(gr_json_string(gr_json_get(e, "csv")), "sweep-0-gmbp.csv");
    const gr_json *fc = gr_json_get(e, "floquet_crossings");
    assert_int_equal(gr_json_size(fc), nw);
    for (size_t w = 0; w < nw; w++) {
        double x = NAN;
        assert_true(gr_json_number(gr_json_get(gr_json_at(fc, w), "param"), &x));
        assert_true(fabs(x - want[w].x) < 1e-9);
        assert_string_equal(gr_json_string(gr_json_get(gr_json_at(fc, w), "type")), want[w].type);
    }
    gr_json_destroy(doc);
    char *html = tu_read(tu_path(dir, "out/index.html"));
    tu_assert_contains(html, "Density: <b>dense</b>, the studies of Tables 4-7 at 5 parameter");
    tu_assert_contains(html, "Floquet crossings: GMBP ");
    tu_assert_contains(html, "<a href=\"sweep-0-gmbp.csv\">");
    free(html);
    tu_rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_g_recording_is_shown_in_m_s2_in_the_spectra_csv),
        cmocka_unit_test(
            test_report_writes_every_figure_and_its_numbers_and_claims_guard_the_verdicts),
        cmocka_unit_test(test_missing_summary_and_bad_session_are_errors),
        cmocka_unit_test(test_changing_the_data_flips_the_verdict_and_the_exit_status),
        cmocka_unit_test(test_report_refuses_to_replace_a_file_or_a_folder_that_is_not_a_report),
        cmocka_unit_test(test_report_refuses_a_folder_that_holds_an_input_of_the_session),
        cmocka_unit_test(test_report_refuses_a_folder_that_holds_the_gear_config_of_a_test_sidecar),
        cmocka_unit_test(test_a_report_removes_the_leftovers_of_killed_reports_only),
        cmocka_unit_test(test_two_setups_of_one_design_and_condition_are_refused_naming_the_line),
        cmocka_unit_test(test_a_missing_input_is_refused_before_computing_naming_the_session_line),
        cmocka_unit_test(
            test_the_report_folder_follows_the_umask_and_its_command_can_be_pasted_back),
        cmocka_unit_test(test_progress_on_a_terminal_unless_quiet_and_svg_only_when_asked),
        cmocka_unit_test(
            test_the_bifurcation_figure_marks_the_floquet_crossings_the_sweep_csv_gives),
    };
    return cmocka_run_group_tests_name("report", tests, NULL, NULL);
}
