/* tests/test_report_claims.c: the report's tables of claims over an assumption, recomputed.
 *
 * A two-setup report (GMBP and OSG at condition 1, against the stand-ins of rigdata/) with
 * claim 1 in y, along the line of action (n) and along its tangent (t), each over
 * static_error_um 0 and 20, and the chaos-interval claim over the same values on two small
 * speed sweeps. Every verdict of the page's tables and of summary.json is worked out again
 * here without the claims code: the band power 0-1600 Hz of each direction by a direct DFT
 * of the recordings the summary names (x and y of the output bearing cover rotated here by
 * the working pressure angle acos((r_b1 + r_b2) / a'), the base radii m z cos(alpha) / 2
 * read from the gear configs line by line), and the chaotic widths from the sweeps' points
 * (the chaotic points times the step). The derived channels' band RMS in the summary is
 * held against the DFT's too.
 */
#include "testutil.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/recording.h"

#define PI 3.14159265358979323846

#define CLAIM(id, dir)                                                                             \
    "[claim." id "]\nstatement = GMBP quieter\nwhere = w\nmetric = gmbp_rms_below_osg\n"           \
    "location = output-bearing-cover\ndirection = " dir "\nvary = static_error_um 0 20\n"          \
    "expect_simulation = depends\nexpect_test = fails\nnote = n\n"

/* The session, its claims and sweeps in dir. */
static const char *
session(const char *dir)
{
    char cwd[1024], text[6000];
    assert_non_null(getcwd(cwd, sizeof cwd)); /* the tests run from the repository root */
    snprintf(text, sizeof text,
             "[session]\nname = t\ntitle = test session\nclaims = c.ini\nsweeps = w.ini\n"
             "[setup.1]\nlabel = GMBP 1\ngear = %s/configs/gmbp.ini\ncondition = 1\n"
             "test = %s/rigdata/gmbp-1.ini\n"
             "[setup.2]\nlabel = OSG 1\ngear = %s/configs/osg.ini\ncondition = 1\n"
             "test = %s/rigdata/osg-1.ini\n",
             cwd, cwd, cwd, cwd);
    tu_write(tu_path(dir, "s.ini"), text);
    snprintf(text, sizeof text,
             "[sweeps]\ntransient_periods = 100\nsample_periods = 32\nlyapunov = yes\n"
             "[design.1]\ngear = %s/configs/gmbp.ini\n[design.2]\ngear = %s/configs/osg.ini\n"
             "[sweep.1]\nlabel = speed\nparam = speed\nfrom = 1.0\nto = 2.5\nsteps = 4\n"
             "static_error_um = 0\n"
             "[sweep.2]\nlabel = speed\nparam = speed\nfrom = 1.0\nto = 2.5\nsteps = 4\n"
             "static_error_um = 20\n",
             cwd, cwd);
    tu_write(tu_path(dir, "w.ini"), text);
    tu_write(
        tu_path(dir, "c.ini"),
        "[claims]\nsummary = out/summary.json\ngmbp = GMBP\nosg = OSG\n" CLAIM("1", "y") CLAIM("7",
                                                                                               "n")
            CLAIM("8", "t") "[claim.6]\nstatement = narrower chaos\nwhere = w\nmetric = "
                            "gmbp_chaos_narrower\n"
                            "vary = static_error_um 0 20\nexpect_simulation = depends\nnote = n\n");
    return tu_path(dir, "s.ini");
}

/* The working pressure angle of a gear config [rad]: acos((r_b1 + r_b2) / a'). */
static double
working_angle(const char *config)
{
    double rb = 0;
    const char *gear[2] = {"pinion", "wheel"};
    for (int g = 0; g < 2; g++)
        rb += tu_ini_number(config, gear[g], "module_mm") * tu_ini_number(config, gear[g], "teeth")
              * cos(tu_ini_number(config, gear[g], "pressure_angle_deg") * PI / 180) / 2;
    return acos(rb / tu_ini_number(config, "pair", "center_distance_mm"));
}

/* Band power 0-1600 Hz [(m/s^2)^2] of direction dir ('x', 'y', 'n', 't') at the output
 * bearing cover of a recording: one DFT over the whole record (rectangular, the mean
 * excluded), bins up to 1600 Hz. */
static double
band_power(const char *sidecar, char dir, double a_rad)
{
    gr_recording rec;
    assert_int_equal(gr_recording_load(sidecar, &rec), GR_OK);
    int xi = -1, yi = -1;
    for (size_t c = 0; c < rec.nch; c++)
        if (!strcmp(rec.ch[c].location, "output-bearing-cover")) {
            if (!strcmp(rec.ch[c].direction, "x"))
                xi = (int)c;
            if (!strcmp(rec.ch[c].direction, "y"))
                yi = (int)c;
        }
    assert_true(xi >= 0 && yi >= 0);
    size_t n = (size_t)rec.frames;
    double *fr = malloc(n * rec.nch * sizeof *fr), *v = malloc(n * sizeof *v);
    assert_non_null(fr);
    assert_non_null(v);
    gr_rec_reader *r = gr_recording_reader_open(&rec);
    size_t total = 0, got;
    while (total < n && gr_recording_reader_read(r, fr + total * rec.nch, n - total, &got) == GR_OK
           && got)
        total += got;
    gr_recording_reader_close(r);
    assert_int_equal(total, n);
    double g = rec.ch[xi].unit == GR_UNIT_G ? 9.80665 : 1.0, mean = 0;
    for (size_t i = 0; i < n; i++) {
        double ax = g * fr[i * rec.nch + xi], ay = g * fr[i * rec.nch + yi];
        v[i] = dir == 'x'   ? ax
               : dir == 'y' ? ay
               : dir == 'n' ? ax * sin(a_rad) - ay * cos(a_rad)
                            : ax * cos(a_rad) + ay * sin(a_rad);
        mean += v[i] / (double)n;
    }
    double *cs = malloc(n * sizeof *cs), *sn = malloc(n * sizeof *sn);
    assert_non_null(cs);
    assert_non_null(sn);
    for (size_t i = 0; i < n; i++) {
        cs[i] = cos(2 * PI * (double)i / (double)n);
        sn[i] = sin(2 * PI * (double)i / (double)n);
    }
    size_t kmax = (size_t)floor(1600.0 * (double)n / rec.fs_hz);
    double p = 0;
    for (size_t k = 1; k <= kmax; k++) {
        double re = 0, im = 0;
        for (size_t i = 0, idx = 0; i < n; i++, idx = (idx + k) % n) {
            re += (v[i] - mean) * cs[idx];
            im -= (v[i] - mean) * sn[idx];
        }
        p += 2 * (re * re + im * im) / ((double)n * (double)n);
    }
    free(cs);
    free(sn);
    free(fr);
    free(v);
    return p;
}

/* The entry of array arr (a summary's setups or assumed_setups) of design, with the
 * assumption e (NAN: none asked). */
static const gr_json *
entry(const gr_json *arr, const char *design, double e)
{
    for (size_t i = 0; i < gr_json_size(arr); i++) {
        const gr_json *o = gr_json_at(arr, i);
        double v;
        if (strcmp(gr_json_string(gr_json_get(o, "design")), design))
            continue;
        if (isnan(e)
            || (gr_json_number(gr_json_get(gr_json_get(o, "assumptions"), "static_error_um"), &v)
                && v == e))
            return o;
    }
    fail_msg("no entry of %s at e = %g", design, e);
    return NULL;
}

/* The summary's band RMS of the derived channel dir of a setup's source object. */
static double
summary_band_rms(const gr_json *src, const char *dir)
{
    const gr_json *chs = gr_json_get(src, "channels");
    for (size_t i = 0; i < gr_json_size(chs); i++) {
        const gr_json *c = gr_json_at(chs, i);
        double v;
        if (!strcmp(gr_json_string(gr_json_get(c, "location")), "output-bearing-cover")
            && !strcmp(gr_json_string(gr_json_get(c, "direction")), dir)
            && gr_json_number(gr_json_get(c, "band_rms_m_s2"), &v))
            return v;
    }
    fail_msg("no %s channel", dir);
    return NAN;
}

/* The verdict the summary's claims give claim id on source for setup text. */
static const char *
summary_verdict(const gr_json *doc, const char *id, const char *source, const char *setup)
{
    const gr_json *cl = gr_json_get(doc, "claims");
    for (size_t i = 0; i < gr_json_size(cl); i++) {
        const gr_json *c = gr_json_at(cl, i);
        if (!strcmp(gr_json_string(gr_json_get(c, "id")), id)
            && !strcmp(gr_json_string(gr_json_get(c, "source")), source)
            && !strcmp(gr_json_string(gr_json_get(c, "setup")), setup))
            return gr_json_string(gr_json_get(c, "verdict"));
    }
    fail_msg("no verdict of claim %s on %s, %s", id, source, setup);
    return NULL;
}

/* The data-verdict values of the page's table of claim id, in order (into v, up to 8). */
static size_t
page_verdicts(const char *html, const char *id, char v[][16])
{
    char head[80];
    snprintf(head, sizeof head, "<table class=\"assumed\" data-claim=\"%s\">", id);
    const char *p = strstr(html, head);
    if (!p)
        fail_msg("no table of claim %s on the page", id);
    const char *end = strstr(p, "</table>");
    size_t n = 0;
    while ((p = strstr(p, "data-verdict=\"")) && p < end && n < 8) {
        p += strlen("data-verdict=\"");
        sscanf(p, "%15[a-z]", v[n++]);
    }
    return n;
}

static const char *
overall(const char *a, const char *b)
{
    return strcmp(a, b) ? "depends" : a;
}

static void
test_tables_match_the_recordings_and_sweeps_at_each_value(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *s = session(dir);
    char out[600], cwd[1024];
    snprintf(out, sizeof out, "%s/out", dir);
    tu_result r = tu_run("report", s, "-o", out, NULL);
    if (r.status != 0)
        fail_msg("report failed: %s", r.err);
    tu_run_free(&r);
    char *text = tu_read(tu_path(dir, "out/summary.json"));
    char *html = tu_read(tu_path(dir, "out/index.html"));
    assert_non_null(text);
    assert_non_null(html);
    gr_json *doc = gr_json_parse(text);
    assert_non_null(doc);
    assert_non_null(getcwd(cwd, sizeof cwd));
    char cfg[2][1100];
    snprintf(cfg[0], sizeof cfg[0], "%s/configs/gmbp.ini", cwd);
    snprintf(cfg[1], sizeof cfg[1], "%s/configs/osg.ini", cwd);
    const double a[2] = {working_angle(cfg[0]), working_angle(cfg[1])};
    const char *design[2] = {"GMBP", "OSG"}, *ids[3] = {"1", "7", "8"}, dirs[3] = {'y', 'n', 't'};
    const double e[2] = {0, 20};
    const gr_json *as = gr_json_get(doc, "assumed_setups");
    assert_int_equal(gr_json_size(as), 4);
    for (int d = 0; d < 3; d++) {
        const char *verdict[2];
        for (int k = 0; k < 2; k++) {
            double p[2];
            for (int g = 0; g < 2; g++) {
                const gr_json *sim = gr_json_get(entry(as, design[g], e[k]), "simulation");
                p[g] = band_power(gr_json_string(gr_json_get(sim, "recording")), dirs[d], a[g]);
                /* The derived (or measured y) channel's band RMS agrees with the DFT's. */
                char ds[2] = {dirs[d], 0};
                tu_assert_near(summary_band_rms(sim, ds), sqrt(p[g]), 0.03 * sqrt(p[g]));
            }
            /* The verdict must not hang on the difference between the two estimates. */
            assert_true(fabs(sqrt(p[0]) - sqrt(p[1])) > 0.06 * fmax(sqrt(p[0]), sqrt(p[1])));
            verdict[k] = p[0] < p[1] ? "holds" : "fails";
            char setup[80];
            snprintf(setup, sizeof setup, "condition 1, static_error_um = %g", e[k]);
            assert_string_equal(summary_verdict(doc, ids[d], "simulation", setup), verdict[k]);
        }
        assert_string_equal(summary_verdict(doc, ids[d], "simulation", "condition 1"),
                            overall(verdict[0], verdict[1]));
        /* The test recordings, judged once. */
        double pt[2];
        for (int g = 0; g < 2; g++) {
            const gr_json *t =
                gr_json_get(entry(gr_json_get(doc, "setups"), design[g], NAN), "test");
            pt[g] = band_power(gr_json_string(gr_json_get(t, "recording")), dirs[d], a[g]);
        }
        assert_true(fabs(sqrt(pt[0]) - sqrt(pt[1])) > 0.06 * fmax(sqrt(pt[0]), sqrt(pt[1])));
        const char *vt = pt[0] < pt[1] ? "holds" : "fails";
        assert_string_equal(summary_verdict(doc, ids[d], "test", "condition 1"), vt);
        /* The page's table: at 0, at 20, overall; then the test's row. */
        char pv[8][16];
        assert_int_equal(page_verdicts(html, ids[d], pv), 4);
        assert_string_equal(pv[0], verdict[0]);
        assert_string_equal(pv[1], verdict[1]);
        assert_string_equal(pv[2], overall(verdict[0], verdict[1]));
        assert_string_equal(pv[3], vt);
    }
    /* The chaos interval over e: the widths from the points' classes. */
    const gr_json *sw = gr_json_get(doc, "sweeps");
    const char *sv[2];
    for (int k = 0; k < 2; k++) {
        double width[2] = {0, 0};
        bool found = false;
        for (size_t i = 0; i < gr_json_size(sw); i++) {
            const gr_json *o = gr_json_at(sw, i);
            double v;
            if (!gr_json_number(gr_json_get(gr_json_get(o, "assumptions"), "static_error_um"), &v)
                || v != e[k])
                continue;
            found = true;
            const gr_json *ds = gr_json_get(o, "designs");
            for (size_t j = 0; j < gr_json_size(ds); j++) {
                const gr_json *pts = gr_json_get(gr_json_at(ds, j), "points");
                int g = !strcmp(gr_json_string(gr_json_get(gr_json_at(ds, j), "design")), "OSG");
                assert_int_equal(gr_json_size(pts), 4);
                double unresolved = 0, said = -1;
                for (size_t q = 0; q < gr_json_size(pts); q++) {
                    const char *cls = gr_json_string(gr_json_get(gr_json_at(pts, q), "class"));
                    if (!strcmp(cls, "chaotic"))
                        width[g] += 0.5; /* (2.5 - 1.0) / 3 */
                    unresolved += !strcmp(cls, "unresolved");
                }
                /* the count the claims quote beside the verdict is the points' own */
                assert_true(
                    gr_json_number(gr_json_get(gr_json_at(ds, j), "unresolved_points"), &said));
                assert_true(said == unresolved);
            }
        }
        assert_true(found);
        sv[k] = width[0] == 0 && width[1] == 0 ? "undecided"
                : width[0] < width[1]          ? "holds"
                                               : "fails";
        char setup[80];
        snprintf(setup, sizeof setup, "speed, static_error_um = %g", e[k]);
        assert_string_equal(summary_verdict(doc, "6", "simulation", setup), sv[k]);
    }
    assert_string_equal(summary_verdict(doc, "6", "simulation", "speed"), overall(sv[0], sv[1]));
    char pv[8][16];
    assert_int_equal(page_verdicts(html, "6", pv), 3);
    assert_string_equal(pv[0], sv[0]);
    assert_string_equal(pv[1], sv[1]);
    assert_string_equal(pv[2], overall(sv[0], sv[1]));
    /* The value the gear configs have (0) reuses the setup's own simulation. */
    const gr_json *e0 = entry(as, "GMBP", 0);
    bool same = false;
    assert_true(gr_json_bool(gr_json_get(e0, "same_as_setup"), &same) && same);
    const gr_json *s0 = gr_json_get(entry(gr_json_get(doc, "setups"), "GMBP", NAN), "simulation");
    assert_string_equal(gr_json_string(gr_json_get(gr_json_get(e0, "simulation"), "recording")),
                        gr_json_string(gr_json_get(s0, "recording")));
    gr_json_destroy(doc);
    free(text);
    free(html);
    tu_rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tables_match_the_recordings_and_sweeps_at_each_value),
    };
    return cmocka_run_group_tests_name("report_claims", tests, NULL, NULL);
}
