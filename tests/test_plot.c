/* tests/test_plot.c: figures are written whole, at their size, and bad data is refused.
 *
 * A PNG starts with its 8-byte signature and an IHDR chunk whose width and height are
 * big-endian at bytes 16-23 (PNG specification, ISO/IEC 15948); an SVG is an XML document
 * with an <svg root. The ranges drawn, the markers and the series are read from the JSON
 * description a figure writes beside it (plot.h), against values worked out by hand here.
 * What a figure looks like is checked by eye in the report.
 */
#include "testutil.h"

#include "tmpfs.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/outfile.h"
#include "gearrig/plot.h"

#include <dirent.h>

static unsigned
be32(const unsigned char *p)
{
    return (unsigned)p[0] << 24 | (unsigned)p[1] << 16 | (unsigned)p[2] << 8 | p[3];
}

static gr_plot_cfg
line_cfg(void)
{
    return (gr_plot_cfg){.title = "t",
                         .xlabel = "frequency [Hz]",
                         .ylabel = "a [m/s^2]",
                         .xmin = NAN,
                         .xmax = NAN,
                         .ymin = NAN,
                         .ymax = NAN,
                         .width_px = 800,
                         .height_px = 400};
}

static void
test_line_plot_writes_png_of_its_size_and_svg(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    double x[50], y[50];
    for (int i = 0; i < 50; i++) {
        x[i] = i;
        y[i] = 1.0 + i % 7;
    }
    gr_plot_series s = {x, y, 50, "series", false};
    double vl = 10.0;
    const char *vlab = "1x";
    gr_plot_cfg c = line_cfg();
    c.vlines = &vl;
    c.vlabels = &vlab;
    c.nvlines = 1;
    c.logy = true;
    char png[600], svg[600];
    snprintf(png, sizeof png, "%s/a.png", dir);
    snprintf(svg, sizeof svg, "%s/a.svg", dir);
    assert_int_equal(gr_plot_lines(png, svg, &c, &s, 1), GR_OK);
    FILE *f = fopen(png, "rb");
    assert_non_null(f);
    unsigned char h[24];
    assert_int_equal(fread(h, 1, 24, f), 24);
    fclose(f);
    assert_memory_equal(h, "\x89PNG\r\n\x1a\n", 8);
    assert_memory_equal(h + 12, "IHDR", 4);
    assert_int_equal(be32(h + 16), 800);
    assert_int_equal(be32(h + 20), 400);
    char *text = tu_read(svg);
    assert_non_null(text);
    tu_assert_contains(text, "<svg");
    free(text);
    tu_rmdir(dir);
}

static void
test_bar_chart_is_written(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *cats[2] = {"1x", "2x"}, *groups[2] = {"GMBP", "OSG"};
    double v[4] = {1, 2, 3, 4};
    gr_plot_cfg c = line_cfg();
    char png[600];
    snprintf(png, sizeof png, "%s/b.png", dir);
    assert_int_equal(gr_plot_bars(png, NULL, &c, cats, 2, groups, 2, v), GR_OK);
    char *bytes = tu_read(png);
    assert_non_null(bytes);
    free(bytes);
    v[1] = -1.0;
    assert_int_equal(gr_plot_bars(png, NULL, &c, cats, 2, groups, 2, v), GR_EINVAL);
    tu_rmdir(dir);
}

static void
test_bad_data_and_unwritable_folder_are_refused(void **state)
{
    (void)state;
    double x[3] = {1, 2, 3}, y[3] = {1, 0, 2};
    gr_plot_series s = {x, y, 3, "with a zero", false};
    gr_plot_cfg c = line_cfg();
    c.logy = true;
    assert_int_equal(gr_plot_lines("/tmp/never.png", NULL, &c, &s, 1), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "log axis");
    assert_int_equal(gr_plot_lines("/tmp/never.png", NULL, &c, &s, 0), GR_EINVAL);
    c.logy = false;
    assert_int_equal(gr_plot_lines("/nonexistent/dir/a.png", NULL, &c, &s, 1), GR_EIO);
    tu_assert_contains(gr_error_msg(), "'/nonexistent/dir/a.png'");
}

/* The description a figure writes beside it (plot.h), parsed. */
static gr_json *
described(const char *path)
{
    char *t = tu_read(path);
    assert_non_null(t);
    gr_json *d = gr_json_parse(t);
    free(t);
    assert_non_null(d);
    return d;
}

static void
pair_of(const gr_json *o, const char *key, double r[2])
{
    const gr_json *a = gr_json_get(o, key);
    assert_int_equal(gr_json_size(a), 2);
    assert_true(gr_json_number(gr_json_at(a, 0), &r[0]));
    assert_true(gr_json_number(gr_json_at(a, 1), &r[1]));
}

/* lyapunov-1.png drew two nearly constant curves on the frame lines. A range taken from the
 * data now gets 5 % of its span at each end (of decades on a log axis), a flat line 10 % of
 * its value: here [-0.082, -0.067] becomes [-0.08275, -0.06625], 1e-3..1e1 becomes
 * 10^-3.2..10^1.2, and 2..2 becomes 1.8..2.2. */
static void
test_a_range_from_the_data_keeps_every_curve_off_the_frame(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *png = strdup(tu_path(dir, "l.png")), *js = strdup(tu_path(dir, "l.json"));
    double x[4] = {0, 1, 2, 3}, a[4] = {-0.082, -0.082, -0.082, -0.082},
           b[4] = {-0.067, -0.067, -0.067, -0.067};
    gr_plot_series s[2] = {{x, a, 4, "GMBP", false}, {x, b, 4, "OSG", false}};
    gr_plot_cfg c = line_cfg();
    c.describe = js;
    assert_int_equal(gr_plot_lines(png, NULL, &c, s, 2), GR_OK);
    gr_json *d = described(js);
    double r[2];
    pair_of(gr_json_at(gr_json_get(d, "panels"), 0), "y_range", r);
    assert_true(fabs(r[0] - (-0.082 - 0.05 * 0.015)) < 1e-12);
    assert_true(fabs(r[1] - (-0.067 + 0.05 * 0.015)) < 1e-12);
    gr_json_destroy(d);
    double y[4] = {1e-3, 1e-1, 1e0, 1e1};
    gr_plot_series l = {x, y, 4, "log", false};
    c.logy = true;
    assert_int_equal(gr_plot_lines(png, NULL, &c, &l, 1), GR_OK);
    d = described(js);
    pair_of(gr_json_at(gr_json_get(d, "panels"), 0), "y_range", r);
    assert_true(fabs(log10(r[0]) + 3.2) < 1e-12 && fabs(log10(r[1]) - 1.2) < 1e-12);
    gr_json_destroy(d);
    double f[4] = {2, 2, 2, 2};
    gr_plot_series flat = {x, f, 4, "flat", false};
    c.logy = false;
    assert_int_equal(gr_plot_lines(png, NULL, &c, &flat, 1), GR_OK);
    d = described(js);
    pair_of(gr_json_at(gr_json_get(d, "panels"), 0), "y_range", r);
    assert_true(fabs(r[0] - 1.8) < 1e-12 && fabs(r[1] - 2.2) < 1e-12);
    gr_json_destroy(d);
    free(png);
    free(js);
    tu_rmdir(dir);
}

/* Panels share one x axis (the union of their data) and keep their own y; a missing value
 * breaks a line instead of being refused on a log axis; a marker outside the axis is listed
 * and said not drawn; the PNG has the size asked for. */
static void
test_stacked_panels_share_x_and_keep_their_own_y(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *png = strdup(tu_path(dir, "p.png")), *js = strdup(tu_path(dir, "p.json"));
    double x1[3] = {0, 1, 2}, y1[3] = {1, NAN, 100}, x2[3] = {1, 2, 5}, y2[3] = {-1, 0, 1};
    gr_plot_series s1 = {x1, y1, 3, "top", false}, s2 = {x2, y2, 3, "bottom", true};
    static const int red = 2;
    gr_plot_panel p[2] = {{.series = &s1,
                           .nseries = 1,
                           .ylabel = "a [m/s^2]",
                           .ymin = NAN,
                           .ymax = NAN,
                           .logy = true},
                          {.series = &s2,
                           .nseries = 1,
                           .ylabel = "b [-]",
                           .ymin = NAN,
                           .ymax = NAN,
                           .colours = &red}};
    double vl[2] = {1.5, 7.0};
    const char *vlab[2] = {"1x", "2x"};
    gr_plot_cfg c = line_cfg();
    c.describe = js;
    c.vlines = vl;
    c.vlabels = vlab;
    c.nvlines = 2;
    c.height_px = 600;
    assert_int_equal(gr_plot_panels(png, NULL, &c, p, 2), GR_OK);
    FILE *f = fopen(png, "rb");
    assert_non_null(f);
    unsigned char h[24];
    assert_int_equal(fread(h, 1, 24, f), 24);
    fclose(f);
    assert_int_equal(be32(h + 16), 800);
    assert_int_equal(be32(h + 20), 600);
    gr_json *d = described(js);
    double r[2];
    pair_of(d, "x_range", r);
    assert_true(r[0] == 0 && r[1] == 5);
    const gr_json *ps = gr_json_get(d, "panels");
    assert_int_equal(gr_json_size(ps), 2);
    const gr_json *top = gr_json_at(gr_json_get(gr_json_at(ps, 0), "series"), 0);
    double n = 0;
    assert_true(gr_json_number(gr_json_get(top, "n_in_view"), &n) && n == 2);
    pair_of(top, "y_data_range", r);
    assert_true(r[0] == 1 && r[1] == 100);
    pair_of(gr_json_at(ps, 1), "y_range", r);
    assert_true(fabs(r[0] + 1.1) < 1e-12 && fabs(r[1] - 1.1) < 1e-12);
    double ci = 0, cj = 0;
    assert_true(gr_json_number(gr_json_get(top, "colour_index"), &ci));
    assert_true(gr_json_number(
        gr_json_get(gr_json_at(gr_json_get(gr_json_at(ps, 1), "series"), 0), "colour_index"), &cj));
    assert_true(ci == 2 && cj == 3); /* by position; palette colour 2 asked for */
    const gr_json *mk = gr_json_get(d, "markers");
    bool drawn = false;
    assert_true(gr_json_bool(gr_json_get(gr_json_at(mk, 0), "drawn"), &drawn) && drawn);
    assert_true(gr_json_bool(gr_json_get(gr_json_at(mk, 1), "drawn"), &drawn) && !drawn);
    gr_json_destroy(d);
    assert_int_equal(gr_plot_panels(png, NULL, &c, p, 0), GR_EINVAL);
    assert_int_equal(gr_plot_panels(png, NULL, &c, p, 5), GR_EINVAL);
    free(png);
    free(js);
    tu_rmdir(dir);
}

/* Markers' labels do not overlap (the report's bifurcation figures: two designs' lambda = 0
 * markers a few hundredths apart printed their labels over each other). On x 0-3 in a
 * 720 px figure the plot is about 0.63 * 720 = 450 px wide, so a 10-glyph label (about 7 px
 * a glyph at the figure's character height) spans some 70 px = 0.47 in x: markers at 1.00
 * and 1.05 must take two rows, a third at 1.08 a third row, and one at 2.6 (1.5 away, three
 * label lengths) the first row again, its label left of it (to the right it would end at
 * 2.6 + 1.15 * 0.4 = 3.06, past the edge). The rows are read from the figure's description.
 * The GEARRIG_TEST_KEEP_FIGURE variable names a file to copy the PNG to, to look at it. */
static void
test_nearby_markers_labels_take_separate_rows(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *png = strdup(tu_path(dir, "v.png")), *js = strdup(tu_path(dir, "v.json"));
    double x[4] = {0, 1, 2, 3}, y[4] = {0.5, -0.2, 0.1, -0.4};
    gr_plot_series s = {x, y, 4, "GMBP", false};
    gr_plot_panel p[2] = {{.series = &s, .nseries = 1, .ylabel = "DTE", .ymin = NAN, .ymax = NAN},
                          {.series = &s, .nseries = 1, .ylabel = "#gl", .ymin = NAN, .ymax = NAN}};
    double vl[4] = {1.0, 1.05, 1.08, 2.6};
    const char *vlab[4] = {"GMBP #gl=0", "OSG #gl=0", "GMBP #gl=0", "OSG #gl=0"};
    gr_plot_cfg c = line_cfg();
    c.describe = js;
    c.vlines = vl;
    c.vlabels = vlab;
    c.nvlines = 4;
    c.width_px = 720;
    c.height_px = 600;
    assert_int_equal(gr_plot_panels(png, NULL, &c, p, 2), GR_OK);
    const char *keep = getenv("GEARRIG_TEST_KEEP_FIGURE");
    if (keep) {
        char cmd[8192];
        snprintf(cmd, sizeof cmd, "cp '%s' '%s'", png, keep);
        assert_int_equal(system(cmd), 0);
    }
    gr_json *d = described(js);
    const gr_json *mk = gr_json_get(d, "markers");
    assert_int_equal(gr_json_size(mk), 4);
    double row[4];
    for (size_t i = 0; i < 4; i++)
        assert_true(gr_json_number(gr_json_get(gr_json_at(mk, i), "label_row"), &row[i]));
    assert_true(row[0] == 0 && row[1] == 1 && row[2] == 2 && row[3] == 0);
    assert_string_equal(gr_json_string(gr_json_get(gr_json_at(mk, 0), "label_side")), "right");
    assert_string_equal(gr_json_string(gr_json_get(gr_json_at(mk, 3), "label_side")), "left");
    gr_json_destroy(d);
    free(png);
    free(js);
    tu_rmdir(dir);
}

/* Bars stand on a baseline (dB levels) and refuse a value below it; a colour map is written
 * at its size, its scale from the data, and refuses a grid without cells. */
static void
test_bars_on_a_baseline_and_a_colour_map(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *png = strdup(tu_path(dir, "m.png")), *js = strdup(tu_path(dir, "m.json"));
    const char *cats[2] = {"band RMS", "1x"}, *groups[2] = {"GMBP", "OSG"};
    double v[4] = {125.6, 89.4, 124.9, 93.1};
    gr_plot_cfg c = line_cfg();
    c.ymin = 80.0;
    c.value_format = "%.1f";
    c.describe = js;
    assert_int_equal(gr_plot_bars(png, NULL, &c, cats, 2, groups, 2, v), GR_OK);
    gr_json *d = described(js);
    double r[2];
    pair_of(d, "y_range", r);
    assert_true(r[0] == 80.0 && fabs(r[1] - (125.6 + 0.12 * 45.6)) < 1e-9);
    gr_json_destroy(d);
    v[1] = 79.0;
    assert_int_equal(gr_plot_bars(png, NULL, &c, cats, 2, groups, 2, v), GR_EINVAL);
    double z[12];
    for (int i = 0; i < 12; i++)
        z[i] = 60.0 + i;
    gr_plot_grid g = {.z = z,
                      .nx = 3,
                      .ny = 4,
                      .x0 = 0,
                      .x1 = 3,
                      .y0 = 0,
                      .y1 = 1600,
                      .zmin = NAN,
                      .zmax = NAN,
                      .zlabel = "level [dB]"};
    gr_plot_cfg mc = line_cfg();
    mc.describe = js;
    assert_int_equal(gr_plot_map(png, NULL, &mc, &g), GR_OK);
    d = described(js);
    pair_of(d, "z_range", r);
    assert_true(r[0] == 60.0 && r[1] == 71.0);
    gr_json_destroy(d);
    unsigned char *bytes = (unsigned char *)tu_read(png);
    assert_non_null(bytes);
    assert_memory_equal(bytes, "\x89PNG\r\n\x1a\n", 8);
    assert_int_equal(be32(bytes + 16), 800);
    free(bytes);
    g.ny = 1;
    assert_int_equal(gr_plot_map(png, NULL, &mc, &g), GR_EINVAL);
    free(png);
    free(js);
    tu_rmdir(dir);
}

/* Heat maps side by side: the scale is +-max |z| over both panels (here 0.3 from the second),
 * a NaN cell is null in the description, each cell's category is its label, the PNG has the
 * size asked for; a category beyond the legend and an empty panel are refused. */
static void
test_heat_maps_side_by_side_describe_every_cell(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *png = strdup(tu_path(dir, "h.png")), *js = strdup(tu_path(dir, "h.json"));
    double za[6] = {-0.2, -0.1, 0.0, 0.05, NAN, 0.1}, zb[6] = {-0.3, 0.2, 0.1, 0.0, -0.05, 0.25};
    int ca[6] = {0, 0, 1, 2, -1, 2}, cb[6] = {0, 2, 2, 1, 0, 2};
    const char *labels[3] = {"period-1", "quasi-periodic", "chaotic"};
    gr_plot_heat_panel p[2] = {
        {.title = "A", .nx = 3, .ny = 2, .x0 = 0, .x1 = 3, .y0 = -5, .y1 = 15, .z = za, .cat = ca},
        {.title = "B", .nx = 3, .ny = 2, .x0 = 0, .x1 = 3, .y0 = -5, .y1 = 15, .z = zb, .cat = cb}};
    gr_plot_heat_scale sc = {.zabs = NAN, .zlabel = "lambda", .cat_labels = labels, .ncat = 3};
    gr_plot_cfg c = line_cfg();
    c.width_px = 1000;
    c.height_px = 700;
    c.describe = js;
    assert_int_equal(gr_plot_heatmaps(png, NULL, &c, p, 2, &sc), GR_OK);
    gr_json *d = described(js);
    double r[2];
    pair_of(d, "z_range", r);
    assert_true(r[0] == -0.3 && r[1] == 0.3);
    const gr_json *pa = gr_json_at(gr_json_get(d, "panels"), 0);
    assert_string_equal(gr_json_string(gr_json_get(pa, "title")), "A");
    double v = 1;
    assert_false(gr_json_number(gr_json_at(gr_json_get(pa, "z"), 4), &v)); /* null */
    assert_true(gr_json_number(gr_json_at(gr_json_get(pa, "z"), 3), &v) && v == 0.05);
    assert_string_equal(gr_json_string(gr_json_at(gr_json_get(pa, "category"), 3)), "chaotic");
    assert_null(gr_json_string(gr_json_at(gr_json_get(pa, "category"), 4)));
    gr_json_destroy(d);
    unsigned char *bytes = (unsigned char *)tu_read(png);
    assert_non_null(bytes);
    assert_int_equal(be32(bytes + 16), 1000);
    assert_int_equal(be32(bytes + 20), 700);
    free(bytes);
    cb[5] = 3;
    assert_int_equal(gr_plot_heatmaps(png, NULL, &c, p, 2, &sc), GR_EINVAL);
    cb[5] = 2;
    p[1].nx = 0;
    assert_int_equal(gr_plot_heatmaps(png, NULL, &c, p, 2, &sc), GR_EINVAL);
    free(png);
    free(js);
    tu_rmdir(dir);
}

/* A small line plot to path (PNG or SVG by the name's end). */
static int
plot_to(const char *png, const char *svg)
{
    double x[50], y[50];
    for (int i = 0; i < 50; i++) {
        x[i] = i;
        y[i] = 1.0 + i % 7;
    }
    gr_plot_series s = {x, y, 50, "series", false};
    gr_plot_cfg c = line_cfg();
    return gr_plot_lines(png, svg, &c, &s, 1);
}

static int
count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* Found by QA (issue 18, item 1): the figure went to <fig>.tmp.<pid> through a plain fopen, a
 * name anyone who can write the folder could guess and point at a file of theirs. The link
 * planted there, and every other name of that form, must be left alone. */
static void
test_a_link_at_a_guessable_temporary_name_is_not_followed(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *victim = strdup(tu_path(dir, "victim.txt")), *png = strdup(tu_path(dir, "fig.png"));
    char *svg = strdup(tu_path(dir, "fig.svg"));
    tu_write(victim, "precious\n");
    char link[700];
    snprintf(link, sizeof link, "%s.tmp.%ld", png, (long)getpid());
    assert_int_equal(symlink(victim, link), 0);
    snprintf(link, sizeof link, "%s.tmp.%ld", svg, (long)getpid());
    assert_int_equal(symlink(victim, link), 0);
    assert_int_equal(plot_to(png, svg), GR_OK);
    char *t = tu_read(victim);
    assert_string_equal(t, "precious\n");
    free(t);
    unsigned char *bytes = (unsigned char *)tu_read(png);
    assert_non_null(bytes);
    assert_memory_equal(bytes, "\x89PNG\r\n\x1a\n", 8);
    free(bytes);
    /* victim, the two links (untouched), the two figures, no temporary file */
    assert_int_equal(count_entries(dir), 5);
    free(victim);
    free(png);
    free(svg);
    tu_rmdir(dir);
}

/* Found by QA (issue 18, item 2): on a full disk the figures came out empty or cut short and
 * the call said GR_OK. A tmpfs of 64 KiB, filled, then freed: the first plot fails naming
 * the figure and leaves the previous one whole; the second, with room, succeeds. */
static void
test_a_full_disk_fails_the_figure_and_keeps_the_previous_one(void **state)
{
    (void)state;
    char *mnt = tt_tmpfs_mount(256);
    if (!mnt)
        skip();
    char *png = strdup(tu_path(mnt, "fig.png")), *svg = strdup(tu_path(mnt, "fig.svg"));
    assert_int_equal(plot_to(png, svg), GR_OK);
    char *old_png = tu_read(png), *old_svg = tu_read(svg);
    assert_non_null(old_png);
    assert_non_null(old_svg);
    const char *filler = tu_path(mnt, "filler");
    assert_true(tt_fill(filler) > 0);
    /* a new PNG does not fit: its write fails, and the message names it */
    assert_int_equal(plot_to(png, NULL), GR_EIO);
    tu_assert_contains(gr_error_msg(), png);
    char *now = tu_read(png);
    assert_memory_equal(now, old_png, strlen(old_png) + 1);
    free(now);
    assert_int_equal(plot_to(NULL, svg), GR_EIO);
    tu_assert_contains(gr_error_msg(), svg);
    now = tu_read(svg);
    assert_string_equal(now, old_svg);
    free(now);
    /* no temporary file left beside them: fig.png, fig.svg, filler */
    assert_int_equal(count_entries(mnt), 3);
    unlink(tu_path(mnt, "filler"));
    assert_int_equal(plot_to(png, svg), GR_OK);
    free(old_png);
    free(old_svg);
    free(png);
    free(svg);
    tt_tmpfs_unmount(mnt);
}

/* Found by QA (issue 18, item 1): `orbit DIR/time.png ... -o DIR` replaced the config it had
 * read with a figure, because figures skipped the guard on inputs. Last in the group: the
 * guard, once on, stays on. */
static void
test_a_figure_is_never_written_over_an_input(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    char *in = strdup(tu_path(dir, "time.png"));
    tu_write(in, "[gear]\nmodule_mm = 2\n");
    gr_outfile_protect(in);
    gr_outfile_guard_inputs();
    assert_int_equal(plot_to(in, NULL), GR_EIO);
    tu_assert_contains(gr_error_msg(), "refusing to write over an input of this run");
    tu_assert_contains(gr_error_msg(), in);
    char *t = tu_read(in);
    assert_string_equal(t, "[gear]\nmodule_mm = 2\n");
    free(t);
    assert_int_equal(count_entries(dir), 1);
    free(in);
    tu_rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line_plot_writes_png_of_its_size_and_svg),
        cmocka_unit_test(test_bar_chart_is_written),
        cmocka_unit_test(test_bad_data_and_unwritable_folder_are_refused),
        cmocka_unit_test(test_a_range_from_the_data_keeps_every_curve_off_the_frame),
        cmocka_unit_test(test_stacked_panels_share_x_and_keep_their_own_y),
        cmocka_unit_test(test_nearby_markers_labels_take_separate_rows),
        cmocka_unit_test(test_bars_on_a_baseline_and_a_colour_map),
        cmocka_unit_test(test_heat_maps_side_by_side_describe_every_cell),
        cmocka_unit_test(test_a_link_at_a_guessable_temporary_name_is_not_followed),
        cmocka_unit_test(test_a_full_disk_fails_the_figure_and_keeps_the_previous_one),
        cmocka_unit_test(test_a_figure_is_never_written_over_an_input), /* last: guard on */
    };
    return cmocka_run_group_tests_name("plot", tests, NULL, NULL);
}
