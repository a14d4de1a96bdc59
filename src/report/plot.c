/* src/report/plot.c: line plots and bar charts with PLplot (the one file that includes it).
 *
 * Each figure is drawn once per device (pngcairo, svgcairo) in a stream of its own, opened
 * and closed here, into memory, then written through gr_outfile (base/outfile.c) as every
 * output is: an exclusive temporary file renamed into place, write errors checked. The colour map is set
 * for print: 0 white (background), 1 near-black (axes, text), then a palette that stays
 * distinct for colour-blind readers (Okabe & Ito 2008).
 */
#include "gearrig/plot.h"

#include "gearrig/error.h"
#include "gearrig/outfile.h"

#include <plplot/plplot.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* white, black, then Okabe-Ito: blue, vermillion, bluish green, orange, reddish purple,
 * sky blue, yellow, grey. */
static const PLINT pal_r[] = {255, 20, 0, 213, 0, 230, 204, 86, 240, 120};
static const PLINT pal_g[] = {255, 20, 114, 94, 158, 159, 121, 180, 228, 120};
static const PLINT pal_b[] = {255, 20, 178, 0, 115, 0, 167, 233, 66, 120};
#define NPAL ((PLINT)(sizeof pal_r / sizeof pal_r[0]))
#define SERIES_COLOUR(i) (2 + (PLINT)(i) % (NPAL - 2))
#define MARKER_COLOUR 9

typedef struct {
    const gr_plot_cfg *cfg;
    /* lines */
    const gr_plot_series *series;
    size_t nseries;
    /* bars */
    const char *const *cat_labels, *const *group_labels;
    size_t ncat, ngroup;
    const double *values;
} figure;

static void
data_range(const figure *f, double *x0, double *x1, double *y0, double *y1)
{
    *x0 = *y0 = INFINITY;
    *x1 = *y1 = -INFINITY;
    for (size_t s = 0; s < f->nseries; s++)
        for (size_t i = 0; i < f->series[s].n; i++) {
            double x = f->series[s].x[i], y = f->series[s].y[i];
            if (!isfinite(x) || !isfinite(y))
                continue;
            if (!isnan(f->cfg->xmin) && x < f->cfg->xmin)
                continue;
            if (!isnan(f->cfg->xmax) && x > f->cfg->xmax)
                continue;
            *x0 = fmin(*x0, x);
            *x1 = fmax(*x1, x);
            *y0 = fmin(*y0, y);
            *y1 = fmax(*y1, y);
        }
    if (!isnan(f->cfg->xmin))
        *x0 = f->cfg->xmin;
    if (!isnan(f->cfg->xmax))
        *x1 = f->cfg->xmax;
    if (!isnan(f->cfg->ymin))
        *y0 = f->cfg->ymin;
    if (!isnan(f->cfg->ymax))
        *y1 = f->cfg->ymax;
    if (!(*y1 > *y0)) { /* a flat line still gets an axis */
        double m = fabs(*y0) > 0 ? fabs(*y0) * 0.1 : 1.0;
        *y0 -= m;
        *y1 += m;
    }
}

static void
frame(const gr_plot_cfg *c, double x0, double x1, double y0, double y1, bool logy)
{
    plvpor(0.09, 0.74, 0.13, 0.86);
    plwind(x0, x1, y0, y1);
    plwidth(0.5);
    plcol0(MARKER_COLOUR); /* a light grid under dark axes */
    plbox("g", 0.0, 0, logy ? "gl" : "g", 0.0, 0);
    plcol0(1);
    plwidth(1.0);
    plbox("bcnst", 0.0, 0, logy ? "bcnstlv" : "bcnstv", 0.0, 0);
    pllab(c->xlabel ? c->xlabel : "", c->ylabel ? c->ylabel : "", "");
    plmtex("t", 2.2, 0.5, 0.5, c->title ? c->title : "");
    if (c->note)
        plmtex("t", 0.8, 0.5, 0.5, c->note);
}

static void
legend(size_t n, const char *const *text, bool boxes)
{
    if (n == 0)
        return;
    PLINT opt[16], tcol[16], col[16], sty[16], pat[16];
    PLFLT wid[16], scale[16];
    const char *txt[16];
    if (n > 16)
        n = 16;
    for (size_t i = 0; i < n; i++) {
        opt[i] = boxes ? PL_LEGEND_COLOR_BOX : PL_LEGEND_LINE;
        tcol[i] = 1;
        col[i] = SERIES_COLOUR(i);
        sty[i] = 1;
        pat[i] = 0;
        wid[i] = 2.0;
        scale[i] = 1.0;
        txt[i] = text[i] ? text[i] : "";
    }
    PLFLT lw, lh;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.01, 0.0, 0.06, 0, 1,
             1, 0, 0, (PLINT)n, opt, 0.6, 0.7, 1.8, 0.0, tcol, txt, col, pat, scale, wid, col,
             sty, wid, NULL, NULL, NULL, NULL);
}

static void
draw_lines(const figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    double x0, x1, y0, y1;
    data_range(f, &x0, &x1, &y0, &y1);
    if (c->logy) {
        y0 = log10(y0);
        y1 = log10(y1);
        if (!(y1 > y0))
            y1 = y0 + 1.0;
    }
    frame(c, x0, x1, y0, y1, c->logy);
    for (size_t i = 0; i < c->nvlines; i++) {
        PLFLT vx[2] = {c->vlines[i], c->vlines[i]}, vy[2] = {y0, y1};
        plcol0(MARKER_COLOUR);
        pllsty(2);
        plline(2, vx, vy);
        pllsty(1);
        if (c->vlabels && c->vlabels[i])
            plptex(c->vlines[i], y1 - 0.04 * (y1 - y0), 0.0, 0.0, -0.1, c->vlabels[i]);
    }
    const char *names[16];
    for (size_t s = 0; s < f->nseries; s++) {
        const gr_plot_series *ser = &f->series[s];
        PLFLT *yy = malloc(ser->n * sizeof *yy);
        if (!yy)
            continue;
        for (size_t i = 0; i < ser->n; i++)
            yy[i] = c->logy ? log10(fmax(ser->y[i], 1e-300)) : ser->y[i];
        plcol0(SERIES_COLOUR(s));
        plwidth(1.2);
        if (ser->points) {
            plssym(0.0, 0.6);
            plpoin((PLINT)ser->n, ser->x, yy, 17); /* 17: a filled dot */
        } else {
            plline((PLINT)ser->n, ser->x, yy);
        }
        free(yy);
        if (s < 16)
            names[s] = ser->label;
    }
    legend(f->nseries < 16 ? f->nseries : 16, names, false);
}

static void
draw_bars(const figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    double top = 0.0;
    for (size_t i = 0; i < f->ncat * f->ngroup; i++)
        top = fmax(top, f->values[i]);
    if (!(top > 0.0))
        top = 1.0;
    double y1 = isnan(c->ymax) ? 1.12 * top : c->ymax;
    plvpor(0.09, 0.74, 0.13, 0.86);
    plwind(0.0, (double)f->ncat, 0.0, y1);
    plcol0(MARKER_COLOUR);
    plbox("", 0.0, 0, "g", 0.0, 0);
    plcol0(1);
    plbox("bc", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(c->xlabel ? c->xlabel : "", c->ylabel ? c->ylabel : "", "");
    plmtex("t", 2.2, 0.5, 0.5, c->title ? c->title : "");
    if (c->note)
        plmtex("t", 0.8, 0.5, 0.5, c->note);
    double w = 0.8 / (double)f->ngroup;
    for (size_t k = 0; k < f->ncat; k++) {
        plcol0(1);
        plmtex("b", 1.2, ((double)k + 0.5) / (double)f->ncat, 0.5, f->cat_labels[k]);
        for (size_t g = 0; g < f->ngroup; g++) {
            double v = f->values[g * f->ncat + k];
            double xa = (double)k + 0.1 + w * (double)g, xb = xa + w * 0.92;
            PLFLT bx[4] = {xa, xa, xb, xb}, by[4] = {0.0, v, v, 0.0};
            plcol0(SERIES_COLOUR(g));
            plfill(4, bx, by);
            plcol0(1);
            plline(4, bx, by);
        }
    }
    legend(f->ngroup, f->group_labels, true);
}

/* Whether a rendered figure is whole: a PNG ends with its IEND chunk (length 0, type, CRC:
 * 12 bytes), an SVG with its closing tag. PLplot ignores the status cairo gives when its
 * output stream fails, so this is the only sign of a figure cut short. */
static bool
figure_complete(const char *dev, const char *buf, size_t len)
{
    static const char iend[12] = "\0\0\0\0IEND\xae\x42\x60\x82";
    if (strcmp(dev, "pngcairo") == 0)
        return len >= 8 + 12 && memcmp(buf, "\x89PNG\r\n\x1a\n", 8) == 0
               && memcmp(buf + len - 12, iend, 12) == 0;
    while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == ' '))
        len--;
    return len >= 6 && memcmp(buf + len - 6, "</svg>", 6) == 0;
}

/* Draw f to path on device dev. PLplot writes to a FILE* of ours (plsfile) and closes it
 * itself when the stream ends (plCloseFile), so it gets a memory stream; the bytes then go
 * out through gr_outfile like every other output: a temporary file made exclusively with a
 * random name (never a name a link could wait at), the guard on the run's inputs, every
 * write error checked, and a rename into place only when all of them succeeded. */
static int
render(const figure *f, const char *dev, const char *path, bool bars)
{
    if (!path)
        return GR_OK;
    /* Open the output first: a folder that takes no file, or an input of the run, is
     * refused before anything is drawn. */
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    if (!mem) {
        gr_outfile_abort(o);
        return gr_error(GR_ENOMEM, "out of memory for a figure: '%s'", path);
    }
    PLINT cur = 0, strm = 0;
    plgstrm(&cur);
    plmkstrm(&strm);
    plsstrm(strm);
    plsdev(dev);
    plsfile(mem);
    char geom[32];
    snprintf(geom, sizeof geom, "%dx%d", f->cfg->width_px > 0 ? f->cfg->width_px : 960,
             f->cfg->height_px > 0 ? f->cfg->height_px : 480);
    plsetopt("geometry", geom);
    plscmap0(pal_r, pal_g, pal_b, NPAL);
    plinit();
    pladv(0);
    plschr(0.0, 0.9);
    if (bars)
        draw_bars(f);
    else
        draw_lines(f);
    plend1(); /* finishes the figure and fcloses mem: buf and len are final */
    plsstrm(cur);
    int rc = GR_OK;
    if (!buf || !figure_complete(dev, buf, len)) {
        gr_outfile_abort(o);
        rc = gr_error(GR_EIO, "the plotting library did not finish the figure: '%s'", path);
    } else {
        FILE *out = gr_outfile_stream(o);
        if (fwrite(buf, 1, len, out) != len) {
            int e = errno;
            gr_outfile_abort(o);
            rc = gr_error(GR_EIO, "cannot write figure (%s): '%s'", strerror(e), path);
        } else {
            rc = gr_outfile_commit(o); /* GR_EIO naming path when the flush or close fails */
        }
    }
    free(buf);
    return rc;
}

int
gr_plot_lines(const char *png, const char *svg, const gr_plot_cfg *cfg,
              const gr_plot_series *series, size_t nseries)
{
    if (nseries == 0)
        return gr_error(GR_EINVAL, "a plot needs at least one series: '%s'", cfg->title);
    for (size_t s = 0; s < nseries; s++) {
        if (series[s].n < 2)
            return gr_error(GR_EINVAL, "a series needs at least 2 points: '%s'", series[s].label);
        for (size_t i = 0; cfg->logy && i < series[s].n; i++)
            if (!(series[s].y[i] > 0.0))
                return gr_error(GR_EINVAL, "a log axis needs positive values (%g at point %zu "
                                "of '%s'): '%s'", series[s].y[i], i, series[s].label, cfg->title);
    }
    figure f = {.cfg = cfg, .series = series, .nseries = nseries};
    int rc = render(&f, "pngcairo", png, false);
    if (rc == GR_OK)
        rc = render(&f, "svgcairo", svg, false);
    return rc;
}

int
gr_plot_bars(const char *png, const char *svg, const gr_plot_cfg *cfg,
             const char *const *cat_labels, size_t ncat, const char *const *group_labels,
             size_t ngroup, const double *values)
{
    if (ncat == 0 || ngroup == 0)
        return gr_error(GR_EINVAL, "a bar chart needs categories and groups: '%s'", cfg->title);
    for (size_t i = 0; i < ncat * ngroup; i++)
        if (!(values[i] >= 0.0) || !isfinite(values[i]))
            return gr_error(GR_EINVAL, "bar values must be finite and >= 0 (%g): '%s'", values[i],
                            cfg->title);
    figure f = {.cfg = cfg, .cat_labels = cat_labels, .ncat = ncat, .group_labels = group_labels,
                .ngroup = ngroup, .values = values};
    int rc = render(&f, "pngcairo", png, true);
    if (rc == GR_OK)
        rc = render(&f, "svgcairo", svg, true);
    return rc;
}
