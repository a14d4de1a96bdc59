/* src/report/plot.c: line plots, stacked panels, bar charts and colour maps with PLplot (the
 * one file that includes it).
 *
 * Each figure is drawn once per device (pngcairo, svgcairo) in a stream of its own, opened
 * and closed here, into memory, then written through gr_outfile (base/outfile.c) as every
 * output is: an exclusive temporary file renamed into place, write errors checked. The colour
 * map is set for print: 0 white (background), 1 near-black (axes, text), then a palette that
 * stays distinct for colour-blind readers (Okabe & Ito 2008). Colour maps use a sequential
 * scale from white through blue to near-black, which prints in grey without reversing.
 *
 * The axis ranges are computed once, before any device, by the same code for every device
 * and for the figure's JSON description, so the description states what was drawn.
 */
#include "gearrig/plot.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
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
#define PAL_COLOUR(k) (2 + ((PLINT)(k)-1) % (NPAL - 2)) /* k >= 1 */
#define MARKER_COLOUR 9
#define MAX_PANELS 4
#define MAX_LEGEND 16

enum kind { LINES, BARS, MAP, HEAT };

typedef struct {
    const gr_plot_cfg *cfg;
    enum kind kind;
    /* lines: panels, each with the range drawn */
    gr_plot_panel panel[MAX_PANELS];
    size_t npanels;
    double x0, x1;
    double y0[MAX_PANELS], y1[MAX_PANELS]; /* in data units (not log10) */
    /* bars */
    const char *const *cat_labels, *const *group_labels;
    size_t ncat, ngroup;
    const double *values;
    /* map */
    const gr_plot_grid *grid;
    double z0, z1;
    /* heat maps: z0, z1 = -zabs, +zabs */
    const gr_plot_heat_panel *heat;
    size_t nheat;
    const gr_plot_heat_scale *heat_scale;
    /* lines: the row of each marker's label (cfg->nvlines; row 0 just under the top of the
     * first panel, each further row one line lower), then (cfg->nvlines more) 1 where the
     * label stands left of its marker, laid out when first drawn so that labels of nearby
     * markers do not overlap nor run off the right edge; NULL: all in row 0, to the right */
    int *label_row;
} figure;

static PLINT
series_colour(const gr_plot_panel *p, size_t i)
{
    return PAL_COLOUR(p->colours && p->colours[i] > 0 ? (size_t)p->colours[i] : i + 1);
}

/* The glyph of series i of a panel: a mark only for a series of points. */
static gr_plot_mark
series_mark(const gr_plot_panel *p, size_t i)
{
    return p->marks && p->series[i].points ? p->marks[i] : GR_PLOT_DOT;
}

/* A margin of frac of the span at each end of a range taken from the data (in log10 on a
 * log axis), so that a curve at its extreme is not drawn on the frame. */
static void
pad(double *lo, double *hi, bool logy, bool lo_given, bool hi_given, double frac)
{
    double a = logy ? log10(*lo) : *lo, b = logy ? log10(*hi) : *hi;
    if (!(b > a)) { /* a flat line still gets an axis */
        double m = logy ? 0.5 : (fabs(a) > 0 ? fabs(a) * 0.1 : 1.0);
        a -= lo_given ? 0 : m;
        b += hi_given ? 0 : m;
        if (!(b > a))
            b = a + m;
    } else {
        double m = frac * (b - a);
        a -= lo_given ? 0 : m;
        b += hi_given ? 0 : m;
    }
    *lo = logy ? pow(10.0, a) : a;
    *hi = logy ? pow(10.0, b) : b;
}

/* The ranges of a line figure: x shared by the panels, y per panel. */
static void
line_ranges(figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    double x0 = INFINITY, x1 = -INFINITY;
    for (size_t p = 0; p < f->npanels; p++) {
        const gr_plot_panel *pn = &f->panel[p];
        double y0 = INFINITY, y1 = -INFINITY;
        for (size_t s = 0; s < pn->nseries; s++)
            for (size_t i = 0; i < pn->series[s].n; i++) {
                double x = pn->series[s].x[i], y = pn->series[s].y[i];
                if (!isfinite(x) || !isfinite(y) || (pn->logy && !(y > 0)))
                    continue;
                if ((!isnan(c->xmin) && x < c->xmin) || (!isnan(c->xmax) && x > c->xmax))
                    continue;
                x0 = fmin(x0, x);
                x1 = fmax(x1, x);
                y0 = fmin(y0, y);
                y1 = fmax(y1, y);
            }
        if (!isfinite(y0)) { /* no finite point: an axis all the same */
            y0 = pn->logy ? 1e-6 : 0.0;
            y1 = pn->logy ? 1.0 : 1.0;
        }
        if (!isnan(pn->ymin))
            y0 = pn->ymin;
        if (!isnan(pn->ymax))
            y1 = pn->ymax;
        pad(&y0, &y1, pn->logy, !isnan(pn->ymin), !isnan(pn->ymax), 0.05);
        f->y0[p] = y0;
        f->y1[p] = y1;
    }
    if (!isfinite(x0)) {
        x0 = 0.0;
        x1 = 1.0;
    }
    if (!isnan(c->xmin))
        x0 = c->xmin;
    if (!isnan(c->xmax))
        x1 = c->xmax;
    if (!(x1 > x0)) {
        double m = fabs(x0) > 0 ? fabs(x0) * 0.1 : 1.0;
        x0 -= m;
        x1 += m;
    }
    f->x0 = x0;
    f->x1 = x1;
}

/* The title and the note above the (top) viewport; a long one in smaller letters, so that
 * it stays clear of the legend beside the plot. */
static void
titles(const gr_plot_cfg *c)
{
    plcol0(1);
    const char *t = c->title ? c->title : "";
    plschr(0.0, strlen(t) > 64 ? 0.75 : 0.9);
    plmtex("t", 2.4, 0.5, 0.5, t);
    if (c->note) {
        plschr(0.0, strlen(c->note) > 64 ? 0.75 : 0.9);
        plmtex("t", 0.9, 0.5, 0.5, c->note);
    }
    plschr(0.0, 0.9);
}

/* Per mark (gr_plot_mark), the Hershey glyphs: filled, then its outline (NULL: none). A dot
 * is Hershey 840 in the legend, as before; the marks are drawn larger than the dots. */
static const char *const mark_glyph[][2] = {
    {"#(840)", NULL}, {"#(851)", "#(841)"}, {"#(852)", "#(842)"}, {"#(850)", "#(840)"}};
static const char *const mark_name[] = {"dot", "square", "triangle", "circle"};

/* A large marker at (x, y): the filled glyph in the current colour, its outline in black. */
static void
draw_mark(gr_plot_mark m, PLFLT x, PLFLT y, PLINT colour)
{
    plschr(0.0, m == GR_PLOT_CIRCLE ? 3.0 : 1.5); /* 850 is a small disc: scaled to 840 */
    plcol0(colour);
    plstring(1, &x, &y, mark_glyph[m][0]);
    plschr(0.0, 1.5);
    plcol0(1);
    plwidth(1.5);
    plstring(1, &x, &y, mark_glyph[m][1]);
    plwidth(1.2);
    plschr(0.0, 0.9);
}

/* dots: per entry, a dot instead of a line (a series of points); NULL: none. marks: per
 * entry its gr_plot_mark (NULL: dots). */
static void
legend(size_t n, const char *const *text, const PLINT *colour, const bool *dots,
       const gr_plot_mark *marks, bool boxes, double y)
{
    if (n == 0)
        return;
    PLINT opt[MAX_LEGEND], tcol[MAX_LEGEND], col[MAX_LEGEND], sty[MAX_LEGEND], pat[MAX_LEGEND];
    PLFLT wid[MAX_LEGEND], scale[MAX_LEGEND];
    PLINT nsym[MAX_LEGEND];
    const char *txt[MAX_LEGEND], *sym[MAX_LEGEND];
    if (n > MAX_LEGEND)
        n = MAX_LEGEND;
    for (size_t i = 0; i < n; i++) {
        opt[i] = boxes ? PL_LEGEND_COLOR_BOX : dots && dots[i] ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
        nsym[i] = 1;
        sym[i] = marks ? mark_glyph[marks[i]][0] : mark_glyph[GR_PLOT_DOT][0];
        tcol[i] = 1;
        col[i] = colour[i];
        sty[i] = 1;
        pat[i] = 0;
        wid[i] = 2.0;
        scale[i] = marks && marks[i] == GR_PLOT_CIRCLE ? 2.5 : 1.0; /* 850: a small disc */
        txt[i] = text[i] ? text[i] : "";
    }
    PLFLT lw, lh;
    /* Two entries fit above the panel's top right corner; more went off the top of the
     * figure there (the four channels of an example), so they sit beside the panel,
     * centred on its right side, as the bars' legend does. */
    bool corner = !boxes && n <= 2;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | (corner ? PL_POSITION_TOP : 0), 0.01, y,
             0.06, 0, 1, 1, 0, 0, (PLINT)n, opt, 0.6, 0.7, 1.8, 0.0, tcol, txt, col, pat, scale,
             wid, col, sty, wid, col, scale, nsym, sym);
}

/* A line through the finite points of a series, broken where a value is missing. */
static void
broken_line(const PLFLT *x, const PLFLT *y, size_t n)
{
    size_t i = 0;
    while (i < n) {
        while (i < n && !(isfinite(x[i]) && isfinite(y[i])))
            i++;
        size_t j = i;
        while (j < n && isfinite(x[j]) && isfinite(y[j]))
            j++;
        if (j - i >= 2)
            plline((PLINT)(j - i), x + i, y + i);
        else if (j - i == 1)
            plpoin(1, x + i, y + i, 17);
        i = j;
    }
}

/* The glyphs a PLplot label draws: "#gl" is one (a Greek letter), "#d" and "#u" none, "##"
 * one. */
static size_t
glyphs(const char *s)
{
    size_t n = 0;
    for (; *s; s++) {
        if (s[0] == '#' && s[1]) {
            s++;
            if (*s == 'g' && s[1])
                s++, n++;
            else if (*s == '#')
                n++;
            continue;
        }
        n += ((unsigned char)*s & 0xc0) != 0x80; /* UTF-8: lead bytes only */
    }
    return n;
}

/* Lay out the markers' labels of the first panel (in its world coordinates, set): each label
 * spans [x + 0.15 L, x + 1.15 L] (drawn with just = -0.15), or [x - 1.15 L, x - 0.15 L]
 * (just = 1.15) where it would run past the right edge, L its length from the character
 * height (a glyph taken as 0.75 of it, wide for a proportional font, plus half a glyph of
 * gap); a label takes the first row where it overlaps no label already placed. Before, all
 * sat in one row, and two designs' lambda = 0 markers a few hundredths apart printed their
 * labels over each other. */
static void
layout_labels(const figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    if (!f->label_row || !c->vlabels)
        return;
    PLFLT def_mm, ht_mm, sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1;
    plgchr(&def_mm, &ht_mm);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    double view_mm = (sx1 - sx0) * (vx1 - vx0), span = f->x1 - f->x0;
    double x_per_mm = view_mm > 0.0 && span > 0.0 ? span / view_mm : 0.0;
    double lo[64], hi[64];
    int row_of[64];
    size_t placed = 0;
    for (size_t i = 0; i < c->nvlines; i++) {
        f->label_row[i] = 0;
        f->label_row[c->nvlines + i] = 0;
        if (!c->vlabels[i] || !(c->vlines[i] >= f->x0 && c->vlines[i] <= f->x1))
            continue;
        double len = ((double)glyphs(c->vlabels[i]) + 0.5) * 0.75 * ht_mm * x_per_mm;
        double a = c->vlines[i] + 0.15 * len, b = a + len;
        if (b > f->x1 && c->vlines[i] - 1.15 * len >= f->x0) {
            f->label_row[c->nvlines + i] = 1;
            b = c->vlines[i] - 0.15 * len;
            a = b - len;
        }
        int row = 0;
        for (bool clash = true; clash; row += clash) {
            clash = false;
            for (size_t k = 0; k < placed && !clash; k++)
                clash = row_of[k] == row && a < hi[k] && lo[k] < b;
        }
        f->label_row[i] = row;
        if (placed < sizeof lo / sizeof lo[0]) {
            lo[placed] = a;
            hi[placed] = b;
            row_of[placed++] = row;
        }
    }
}

static void
draw_panels(const figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    const double top = 0.86, bottom = 0.13, gap = 0.03;
    double h = (top - bottom - gap * (double)(f->npanels - 1)) / (double)f->npanels;
    /* room for the tick labels and the y label: about 100 px, whatever the width */
    double left = fmax(0.11, 100.0 / (c->width_px > 0 ? c->width_px : 960));
    for (size_t p = 0; p < f->npanels; p++) {
        const gr_plot_panel *pn = &f->panel[p];
        bool last = p + 1 == f->npanels;
        double vt = top - (double)p * (h + gap), vb = vt - h;
        double y0 = pn->logy ? log10(f->y0[p]) : f->y0[p];
        double y1 = pn->logy ? log10(f->y1[p]) : f->y1[p];
        plvpor(left, 0.74, vb, vt);
        plwind(f->x0, f->x1, y0, y1);
        plwidth(0.5);
        plcol0(MARKER_COLOUR); /* a light grid under dark axes */
        plbox("g", 0.0, 0, pn->logy ? "gl" : "g", 0.0, 0);
        plcol0(1);
        plwidth(1.0);
        plbox(last ? "bcnst" : "bcst", 0.0, 0, pn->logy ? "bcnstlv" : "bcnstv", 0.0, 0);
        plmtex("l", 6.2, 0.5, 0.5, pn->ylabel ? pn->ylabel : "");
        if (last)
            plmtex("b", 3.2, 0.5, 0.5, c->xlabel ? c->xlabel : "");
        if (p == 0)
            titles(c);
        if (p == 0)
            layout_labels(f);
        /* a label row is 1.4 character heights, in this panel's world units */
        PLFLT def_mm, ht_mm, sx0, sx1, sy0, sy1;
        plgchr(&def_mm, &ht_mm);
        plgspa(&sx0, &sx1, &sy0, &sy1);
        double row_h = (sy1 - sy0) * (vt - vb) > 0.0
                           ? 1.4 * ht_mm * (y1 - y0) / ((sy1 - sy0) * (vt - vb))
                           : 0.07 * (y1 - y0);
        for (size_t i = 0; i < c->nvlines; i++) {
            if (!(c->vlines[i] >= f->x0 && c->vlines[i] <= f->x1))
                continue;
            PLFLT vx[2] = {c->vlines[i], c->vlines[i]}, vy[2] = {y0, y1};
            plcol0(MARKER_COLOUR);
            pllsty(2);
            plline(2, vx, vy);
            pllsty(1);
            plcol0(1);
            if (p == 0 && c->vlabels && c->vlabels[i])
                plptex(c->vlines[i],
                       y1 - 0.06 * (y1 - y0) - (f->label_row ? f->label_row[i] : 0) * row_h, 0.0,
                       0.0, f->label_row && f->label_row[c->nvlines + i] ? 1.15 : -0.15,
                       c->vlabels[i]);
        }
        const char *names[MAX_LEGEND];
        PLINT cols[MAX_LEGEND];
        bool dots[MAX_LEGEND];
        gr_plot_mark marks[MAX_LEGEND];
        for (size_t s = 0; s < pn->nseries; s++) {
            const gr_plot_series *ser = &pn->series[s];
            PLFLT *yy = malloc(ser->n * sizeof *yy);
            if (!yy)
                continue;
            for (size_t i = 0; i < ser->n; i++)
                yy[i] = pn->logy ? (ser->y[i] > 0 ? log10(ser->y[i]) : NAN) : ser->y[i];
            plcol0(series_colour(pn, s));
            plwidth(1.2);
            gr_plot_mark mk = series_mark(pn, s);
            if (mk != GR_PLOT_DOT) {
                for (size_t i = 0; i < ser->n; i++)
                    if (isfinite(ser->x[i]) && isfinite(yy[i]))
                        draw_mark(mk, ser->x[i], yy[i], series_colour(pn, s));
            } else if (ser->points) {
                plssym(0.0, 0.8);
                for (size_t i = 0; i < ser->n; i++)
                    if (isfinite(ser->x[i]) && isfinite(yy[i]))
                        plpoin(1, &ser->x[i], &yy[i], 17); /* 17: a filled dot */
            } else {
                broken_line(ser->x, yy, ser->n);
            }
            free(yy);
            if (s < MAX_LEGEND) {
                names[s] = ser->label;
                cols[s] = series_colour(pn, s);
                dots[s] = ser->points;
                marks[s] = mk;
            }
        }
        plcol0(1);
        legend(pn->nseries, names, cols, dots, marks, false, 0.0);
    }
}

static void
draw_bars(const figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    double base = f->y0[0], y1 = f->y1[0];
    plvpor(0.09, 0.74, 0.13, 0.86);
    plwind(0.0, (double)f->ncat, base, y1);
    plcol0(MARKER_COLOUR);
    plbox("", 0.0, 0, "g", 0.0, 0);
    plcol0(1);
    plbox("bc", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(c->xlabel ? c->xlabel : "", c->ylabel ? c->ylabel : "", "");
    titles(c);
    double w = 0.8 / (double)f->ngroup;
    for (size_t k = 0; k < f->ncat; k++) {
        plcol0(1);
        plmtex("b", 1.2, ((double)k + 0.5) / (double)f->ncat, 0.5, f->cat_labels[k]);
        for (size_t g = 0; g < f->ngroup; g++) {
            double v = f->values[g * f->ncat + k];
            double xa = (double)k + 0.1 + w * (double)g, xb = xa + w * 0.92;
            PLFLT bx[4] = {xa, xa, xb, xb}, by[4] = {base, v, v, base};
            plcol0(PAL_COLOUR(g + 1));
            plfill(4, bx, by);
            plcol0(1);
            plline(4, bx, by);
            if (c->value_format) {
                char t[32];
                snprintf(t, sizeof t, c->value_format, v);
                plschr(0.0, 0.6);
                plptex(0.5 * (xa + xb), v + 0.01 * (y1 - base), 0.0, 1.0, 0.0, t);
                plschr(0.0, 0.9);
            }
        }
    }
    const char *names[MAX_LEGEND];
    PLINT cols[MAX_LEGEND];
    for (size_t g = 0; g < f->ngroup && g < MAX_LEGEND; g++) {
        names[g] = f->group_labels[g];
        cols[g] = PAL_COLOUR(g + 1);
    }
    legend(f->ngroup, names, cols, NULL, NULL, true, 0.0);
}

/* A colour map's vertical markers (an order map's mesh orders): a short orange tick at
 * the foot and at the head of the frame, labelled inside the top, so that a line of the
 * data lying on the marker stays in view (a marker drawn across the map hid it). */
static void
map_markers(const gr_plot_cfg *c, const gr_plot_grid *g)
{
    double tick = 0.05 * (g->y1 - g->y0);
    for (size_t i = 0; i < c->nvlines; i++) {
        if (!(c->vlines[i] >= g->x0 && c->vlines[i] <= g->x1))
            continue;
        PLFLT vx[2] = {c->vlines[i], c->vlines[i]}, foot[2] = {g->y0, g->y0 + tick},
              head[2] = {g->y1 - tick, g->y1};
        plcol0(PAL_COLOUR(4));
        plwidth(2.0);
        plline(2, vx, foot);
        plline(2, vx, head);
        plwidth(1.0);
        plcol0(1);
        if (c->vlabels && c->vlabels[i])
            plptex(c->vlines[i], g->y1 - 0.05 * (g->y1 - g->y0), 0.0, 0.0, -0.25, c->vlabels[i]);
    }
}

static void
draw_map(const figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    const gr_plot_grid *g = f->grid;
    /* white, light blue, blue, dark blue, near-black: one hue, lightness falling */
    PLFLT pos[] = {0.0, 0.25, 0.5, 0.75, 1.0}, r[] = {1.0, 0.62, 0.13, 0.03, 0.05},
          gg[] = {1.0, 0.80, 0.44, 0.19, 0.05}, b[] = {1.0, 0.92, 0.71, 0.42, 0.10};
    plscmap1n(256);
    plscmap1l(1, 5, pos, r, gg, b, NULL);
    plvpor(0.09, 0.80, 0.13, 0.86);
    plwind(g->x0, g->x1, g->y0, g->y1);
    /* plimage takes rows of pointers; a copy keeps the caller's const data its own. */
    PLFLT **z = malloc(g->nx * sizeof *z), *cells = malloc(g->nx * g->ny * sizeof *cells);
    if (z && cells) {
        for (size_t i = 0; i < g->nx; i++) {
            z[i] = cells + i * g->ny;
            for (size_t j = 0; j < g->ny; j++) /* clipped: a cell beyond the scale saturates */
                z[i][j] = fmin(fmax(g->z[i * g->ny + j], f->z0), f->z1);
        }
        plimage((PLFLT_MATRIX)z, (PLINT)g->nx, (PLINT)g->ny, g->x0, g->x1, g->y0, g->y1, f->z0,
                f->z1, g->x0, g->x1, g->y0, g->y1);
    }
    free(z);
    free(cells);
    plcol0(1);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(c->xlabel ? c->xlabel : "", c->ylabel ? c->ylabel : "", "");
    titles(c);
    map_markers(c, g);
    PLFLT cw, chh, vals[2] = {f->z0, f->z1};
    const PLFLT *vp[1] = {vals};
    PLINT nv[1] = {2}, lopt[1] = {PL_COLORBAR_LABEL_RIGHT}, sub[1] = {0};
    PLFLT ticks[1] = {0.0};
    const char *lab[1] = {g->zlabel ? g->zlabel : ""}, *ax[1] = {"bcvtm"};
    plcolorbar(&cw, &chh, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02, 0.0,
               0.03, 0.73, 0, 1, 1, 0.0, 0.0, 0, 0.0, 1, lopt, lab, 1, ax, ticks, sub, nv, vp);
}

/* One panel's cells as filled rectangles: colour(k) gives cell k's cmap0 index, or -1 to
 * use cmap1 at the fraction *frac. */
static void
fill_cells(const gr_plot_heat_panel *p, const figure *f, bool categories)
{
    double dx = (p->x1 - p->x0) / (double)p->nx, dy = (p->y1 - p->y0) / (double)p->ny;
    for (size_t iy = 0; iy < p->ny; iy++)
        for (size_t ix = 0; ix < p->nx; ix++) {
            size_t k = iy * p->nx + ix;
            if (categories) {
                int c = p->cat[k];
                if (c < 0)
                    continue; /* white: the background */
                plcol0(PAL_COLOUR(c + 1));
            } else if (isfinite(p->z[k])) {
                double v = fmin(fmax(p->z[k], f->z0), f->z1);
                plcol1((v - f->z0) / (f->z1 - f->z0));
            } else {
                plcol0(MARKER_COLOUR); /* grey: not computed */
            }
            PLFLT xs[4] = {p->x0 + dx * (double)ix, p->x0 + dx * (double)(ix + 1),
                           p->x0 + dx * (double)(ix + 1), p->x0 + dx * (double)ix};
            PLFLT ys[4] = {p->y0 + dy * (double)iy, p->y0 + dy * (double)iy,
                           p->y0 + dy * (double)(iy + 1), p->y0 + dy * (double)(iy + 1)};
            plfill(4, xs, ys);
        }
}

/* The left edge of the last panel (its column). */
static double
xl_last(double left, double w, double gap, size_t n)
{
    return left + (w + gap) * (double)(n - 1);
}

static void
draw_heat(const figure *f)
{
    const gr_plot_cfg *c = f->cfg;
    const gr_plot_heat_scale *sc = f->heat_scale;
    /* diverging: blue (negative, contracting), white at 0, red (positive, chaotic) */
    PLFLT pos[] = {0.0, 0.5, 1.0}, r[] = {0.13, 1.0, 0.80}, g[] = {0.40, 1.0, 0.15},
          b[] = {0.67, 1.0, 0.15};
    plscmap1n(256);
    plscmap1l(1, 3, pos, r, g, b, NULL);
    const double left = 0.08, right = 0.82, gap = 0.05;
    const double w = (right - left - gap * (double)(f->nheat - 1)) / (double)f->nheat;
    for (size_t i = 0; i < f->nheat; i++) {
        const gr_plot_heat_panel *p = &f->heat[i];
        double xl = left + (w + gap) * (double)i;
        for (int row = 0; row < 2; row++) {
            if (row == 0)
                plvpor(xl, xl + w, 0.51, 0.81);
            else
                plvpor(xl, xl + w, 0.10, 0.40);
            plwind(p->x0, p->x1, p->y0, p->y1);
            fill_cells(p, f, row == 1);
            plcol0(1);
            plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
            char head[160];
            snprintf(head, sizeof head, "%s: %s", p->title ? p->title : "",
                     row == 0 ? "lambda_max" : "class");
            plmtex("t", 0.6, 0.5, 0.5, head);
            if (row == 1) /* the x axis is the same above: its label once, below */
                plmtex("b", 2.8, 0.5, 0.5, c->xlabel ? c->xlabel : "");
        }
    }
    /* the y label once, along both rows */
    plvpor(left, right, 0.10, 0.81);
    plwind(0, 1, 0, 1);
    plcol0(1);
    plmtex("l", 4.0, 0.5, 0.5, c->ylabel ? c->ylabel : "");
    /* the title over the whole figure */
    plvpor(left, right, 0.51, 0.81);
    plwind(0, 1, 0, 1);
    plcol0(1);
    const char *t = c->title ? c->title : "";
    plschr(0.0, strlen(t) > 64 ? 0.75 : 0.9);
    plmtex("t", c->note ? 4.6 : 3.0, 0.5, 0.5, t);
    if (c->note)
        plmtex("t", 2.9, 0.5, 0.5, c->note);
    plschr(0.0, 0.9);
    /* the colour bar beside the top row, the legend of the categories beside the bottom */
    plvpor(xl_last(left, w, gap, f->nheat), right, 0.51, 0.81);
    PLFLT cw, chh, vals[2] = {f->z0, f->z1};
    const PLFLT *vp[1] = {vals};
    PLINT nv[1] = {2}, lopt[1] = {PL_COLORBAR_LABEL_RIGHT}, sub[1] = {0};
    PLFLT ticks[1] = {0.0};
    const char *lab[1] = {sc->zlabel ? sc->zlabel : ""}, *ax[1] = {"bcvtm"};
    plcolorbar(&cw, &chh, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02, 0.0,
               0.025, 0.9, 0, 1, 1, 0.0, 0.0, 0, 0.0, 1, lopt, lab, 1, ax, ticks, sub, nv, vp);
    plvpor(xl_last(left, w, gap, f->nheat), right, 0.10, 0.40);
    PLINT cols[MAX_LEGEND];
    size_t n = sc->ncat < MAX_LEGEND ? sc->ncat : MAX_LEGEND;
    for (size_t k = 0; k < n; k++)
        cols[k] = PAL_COLOUR(k + 1);
    legend(n, sc->cat_labels, cols, NULL, NULL, true, 0.0);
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
render(const figure *f, const char *dev, const char *path)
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
    /* PNG lines and fills without anti-aliasing (text keeps it): a dense spectrum's
     * anti-aliased edges made every figure's PNG 2.7 times larger for a page that shows
     * it at half its width anyway (docs/report.md: the page's weight). */
    if (strcmp(dev, "pngcairo") == 0)
        plsetopt("drvopt", "graphics_anti_aliasing=1"); /* CAIRO_ANTIALIAS_NONE */
    plscmap0(pal_r, pal_g, pal_b, NPAL);
    plinit();
    pladv(0);
    plschr(0.0, 0.9);
    /* Labels in plain decimals up to 6 digits: without this PLplot writes 0.02 as 2 with a
     * "(x10^-2)" beside the axis, which readers miss (issue 17). */
    plsxax(6, 0);
    plsyax(6, 0);
    if (f->kind == BARS)
        draw_bars(f);
    else if (f->kind == MAP)
        draw_map(f);
    else if (f->kind == HEAT)
        draw_heat(f);
    else
        draw_panels(f);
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

static void
add_range(gr_json *o, const char *key, double a, double b)
{
    double r[2] = {a, b};
    gr_json_add_numbers(o, key, r, 2);
}

/* The figure's JSON description (plot.h): what was drawn, in data units. */
static int
describe(const figure *f, const char *png)
{
    const gr_plot_cfg *c = f->cfg;
    if (!c->describe)
        return GR_OK;
    static const char *const kinds[] = {"lines", "bars", "map", "heatmaps"};
    gr_json *d = gr_json_object();
    const char *base = strrchr(png, '/'); /* the file's own name: the folder is moved */
    gr_json_add_string(d, "figure", base ? base + 1 : png);
    gr_json_add_string(d, "kind", kinds[f->kind]);
    gr_json_add_string(d, "title", c->title);
    gr_json_add_string(d, "note", c->note);
    gr_json_add_string(d, "xlabel", c->xlabel);
    gr_json *mk = gr_json_add_array(d, "markers");
    for (size_t i = 0; i < c->nvlines; i++) {
        gr_json *m = gr_json_add_object(mk, NULL);
        gr_json_add_number(m, "x", c->vlines[i]);
        gr_json_add_string(m, "label", c->vlabels ? c->vlabels[i] : NULL);
        if (f->kind == LINES && f->label_row) { /* where its label was drawn (row 0: the top) */
            gr_json_add_int(m, "label_row", f->label_row[i]);
            gr_json_add_string(m, "label_side", f->label_row[c->nvlines + i] ? "left" : "right");
        }
        gr_json_add_bool(
            m, "drawn",
            (f->kind == LINES && c->vlines[i] >= f->x0 && c->vlines[i] <= f->x1)
                || (f->kind == MAP && c->vlines[i] >= f->grid->x0 && c->vlines[i] <= f->grid->x1));
    }
    if (f->kind == LINES) {
        add_range(d, "x_range", f->x0, f->x1);
        gr_json *ps = gr_json_add_array(d, "panels");
        for (size_t p = 0; p < f->npanels; p++) {
            const gr_plot_panel *pn = &f->panel[p];
            gr_json *po = gr_json_add_object(ps, NULL);
            gr_json_add_string(po, "ylabel", pn->ylabel);
            gr_json_add_bool(po, "logy", pn->logy);
            add_range(po, "y_range", f->y0[p], f->y1[p]);
            gr_json *ss = gr_json_add_array(po, "series");
            for (size_t s = 0; s < pn->nseries; s++) {
                const gr_plot_series *ser = &pn->series[s];
                double lo = INFINITY, hi = -INFINITY;
                size_t nf = 0;
                for (size_t i = 0; i < ser->n; i++)
                    if (isfinite(ser->y[i]) && isfinite(ser->x[i]) && ser->x[i] >= f->x0
                        && ser->x[i] <= f->x1) {
                        lo = fmin(lo, ser->y[i]);
                        hi = fmax(hi, ser->y[i]);
                        nf++;
                    }
                gr_json *so = gr_json_add_object(ss, NULL);
                gr_json_add_string(so, "label", ser->label);
                gr_json_add_int(so, "colour_index", (long)series_colour(pn, s)); /* PLplot cmap0 */
                gr_json_add_bool(so, "points", ser->points);
                gr_json_add_int(so, "n", (long)ser->n);
                gr_json_add_int(so, "n_in_view", (long)nf);
                add_range(so, "y_data_range", lo, hi);
                if (series_mark(pn, s) != GR_PLOT_DOT) { /* a few points: each of them */
                    gr_json_add_string(so, "mark", mark_name[series_mark(pn, s)]);
                    gr_json_add_numbers(so, "x", ser->x, ser->n);
                    gr_json_add_numbers(so, "y", ser->y, ser->n);
                }
            }
        }
    } else if (f->kind == BARS) {
        gr_json_add_string(d, "ylabel", c->ylabel);
        add_range(d, "y_range", f->y0[0], f->y1[0]);
        gr_json *gs = gr_json_add_array(d, "groups");
        for (size_t g = 0; g < f->ngroup; g++) {
            gr_json *go = gr_json_add_object(gs, NULL);
            gr_json_add_string(go, "label", f->group_labels[g]);
            gr_json_add_numbers(go, "values", f->values + g * f->ncat, f->ncat);
        }
        gr_json *cs = gr_json_add_array(d, "categories");
        for (size_t k = 0; k < f->ncat; k++)
            gr_json_add_string(cs, NULL, f->cat_labels[k]);
    } else if (f->kind == HEAT) {
        const gr_plot_heat_scale *sc = f->heat_scale;
        gr_json_add_string(d, "ylabel", c->ylabel);
        gr_json_add_string(d, "zlabel", sc->zlabel);
        add_range(d, "z_range", f->z0, f->z1);
        gr_json *cs = gr_json_add_array(d, "categories");
        for (size_t k = 0; k < sc->ncat; k++)
            gr_json_add_string(cs, NULL, sc->cat_labels[k]);
        gr_json *ps = gr_json_add_array(d, "panels");
        for (size_t i = 0; i < f->nheat; i++) {
            const gr_plot_heat_panel *p = &f->heat[i];
            gr_json *po = gr_json_add_object(ps, NULL);
            gr_json_add_string(po, "title", p->title);
            gr_json_add_int(po, "nx", (long)p->nx);
            gr_json_add_int(po, "ny", (long)p->ny);
            add_range(po, "x_range", p->x0, p->x1);
            add_range(po, "y_range", p->y0, p->y1);
            /* row by row from the lowest y; a value not computed is null */
            gr_json_add_numbers(po, "z", p->z, p->nx * p->ny);
            gr_json *cats = gr_json_add_array(po, "category");
            for (size_t k = 0; k < p->nx * p->ny; k++)
                gr_json_add_string(cats, NULL,
                                   p->cat[k] >= 0 && (size_t)p->cat[k] < sc->ncat
                                       ? sc->cat_labels[p->cat[k]]
                                       : NULL);
        }
    } else {
        gr_json_add_string(d, "ylabel", c->ylabel);
        gr_json_add_string(d, "zlabel", f->grid->zlabel);
        add_range(d, "x_range", f->grid->x0, f->grid->x1);
        add_range(d, "y_range", f->grid->y0, f->grid->y1);
        add_range(d, "z_range", f->z0, f->z1);
        gr_json_add_int(d, "nx", (long)f->grid->nx);
        gr_json_add_int(d, "ny", (long)f->grid->ny);
        /* Each column's largest value as given (before clipping to the colour scale), and
         * each row's: where the map's ridges lie, for a test to find without pixels. */
        const gr_plot_grid *g = f->grid;
        double *mx = malloc((g->nx + g->ny) * sizeof *mx);
        if (mx) {
            for (size_t i = 0; i < g->nx + g->ny; i++)
                mx[i] = -INFINITY;
            for (size_t i = 0; i < g->nx; i++)
                for (size_t j = 0; j < g->ny; j++) {
                    double z = g->z[i * g->ny + j];
                    if (isfinite(z)) {
                        mx[i] = fmax(mx[i], z);
                        mx[g->nx + j] = fmax(mx[g->nx + j], z);
                    }
                }
            gr_json_add_numbers(d, "z_max_per_x", mx, g->nx);
            gr_json_add_numbers(d, "z_max_per_y", mx + g->nx, g->ny);
            free(mx);
        }
    }
    gr_outfile *o = gr_outfile_open(c->describe);
    int rc = o ? gr_json_write_named(d, gr_outfile_stream(o), c->describe) : GR_EIO;
    if (o && rc == GR_OK)
        rc = gr_outfile_commit(o);
    else if (o)
        gr_outfile_abort(o);
    gr_json_destroy(d);
    return rc;
}

static int
draw_all(const figure *f, const char *png, const char *svg)
{
    int rc = render(f, "pngcairo", png);
    if (rc == GR_OK)
        rc = render(f, "svgcairo", svg);
    if (rc == GR_OK)
        rc = describe(f, png ? png : svg);
    return rc;
}

static int
check_panel(const gr_plot_cfg *cfg, const gr_plot_panel *p)
{
    if (p->nseries == 0)
        return gr_error(GR_EINVAL, "a plot needs at least one series: '%s'", cfg->title);
    for (size_t s = 0; s < p->nseries; s++) {
        bool marked = series_mark(p, s) != GR_PLOT_DOT;
        if (p->series[s].n < (marked ? 1u : 2u))
            return gr_error(GR_EINVAL, "a series needs at least %d points: '%s'", marked ? 1 : 2,
                            p->series[s].label);
        for (size_t i = 0; p->logy && i < p->series[s].n; i++)
            if (!(p->series[s].y[i] > 0.0) && !isnan(p->series[s].y[i]))
                return gr_error(GR_EINVAL,
                                "a log axis needs positive values (%g at point %zu "
                                "of '%s'): '%s'",
                                p->series[s].y[i], i, p->series[s].label, cfg->title);
    }
    return GR_OK;
}

int
gr_plot_panels(const char *png, const char *svg, const gr_plot_cfg *cfg,
               const gr_plot_panel *panels, size_t npanels)
{
    if (npanels == 0 || npanels > MAX_PANELS)
        return gr_error(GR_EINVAL, "a figure has 1 to %d panels, not %zu: '%s'", MAX_PANELS,
                        npanels, cfg->title);
    figure f = {.cfg = cfg, .kind = LINES, .npanels = npanels};
    for (size_t p = 0; p < npanels; p++) {
        int rc = check_panel(cfg, &panels[p]);
        if (rc != GR_OK)
            return rc;
        f.panel[p] = panels[p];
    }
    line_ranges(&f);
    if (cfg->nvlines && !(f.label_row = calloc(2 * cfg->nvlines, sizeof *f.label_row)))
        return gr_error(GR_ENOMEM, "out of memory for a figure: '%s'", cfg->title);
    int rc = draw_all(&f, png, svg);
    free(f.label_row);
    return rc;
}

int
gr_plot_lines(const char *png, const char *svg, const gr_plot_cfg *cfg,
              const gr_plot_series *series, size_t nseries)
{
    gr_plot_panel p = {.series = series,
                       .nseries = nseries,
                       .ylabel = cfg->ylabel,
                       .ymin = cfg->ymin,
                       .ymax = cfg->ymax,
                       .logy = cfg->logy};
    return gr_plot_panels(png, svg, cfg, &p, 1);
}

int
gr_plot_bars(const char *png, const char *svg, const gr_plot_cfg *cfg,
             const char *const *cat_labels, size_t ncat, const char *const *group_labels,
             size_t ngroup, const double *values)
{
    if (ncat == 0 || ngroup == 0)
        return gr_error(GR_EINVAL, "a bar chart needs categories and groups: '%s'", cfg->title);
    double base = isnan(cfg->ymin) ? 0.0 : cfg->ymin, top = base;
    for (size_t i = 0; i < ncat * ngroup; i++) {
        if (!(values[i] >= base) || !isfinite(values[i]))
            return gr_error(GR_EINVAL, "bar values must be finite and >= %g (%g): '%s'", base,
                            values[i], cfg->title);
        top = fmax(top, values[i]);
    }
    figure f = {.cfg = cfg,
                .kind = BARS,
                .cat_labels = cat_labels,
                .ncat = ncat,
                .group_labels = group_labels,
                .ngroup = ngroup,
                .values = values};
    f.y0[0] = base;
    f.y1[0] = isnan(cfg->ymax) ? (top > base ? top + 0.12 * (top - base) : base + 1.0) : cfg->ymax;
    return draw_all(&f, png, svg);
}

int
gr_plot_map(const char *png, const char *svg, const gr_plot_cfg *cfg, const gr_plot_grid *g)
{
    if (g->nx < 1 || g->ny < 2 || !(g->x1 > g->x0) || !(g->y1 > g->y0))
        return gr_error(GR_EINVAL, "a colour map needs cells and ranges: '%s'", cfg->title);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < g->nx * g->ny; i++)
        if (isfinite(g->z[i])) {
            lo = fmin(lo, g->z[i]);
            hi = fmax(hi, g->z[i]);
        }
    if (!isnan(g->zmin))
        lo = g->zmin;
    if (!isnan(g->zmax))
        hi = g->zmax;
    if (!isfinite(lo) || !isfinite(hi))
        return gr_error(GR_EINVAL, "a colour map needs finite values: '%s'", cfg->title);
    if (!(hi > lo))
        hi = lo + 1.0;
    figure f = {.cfg = cfg, .kind = MAP, .grid = g, .z0 = lo, .z1 = hi};
    return draw_all(&f, png, svg);
}

int
gr_plot_heatmaps(const char *png, const char *svg, const gr_plot_cfg *cfg,
                 const gr_plot_heat_panel *panels, size_t npanels, const gr_plot_heat_scale *scale)
{
    if (npanels < 1 || npanels > MAX_PANELS || scale->ncat < 1 || scale->ncat > MAX_LEGEND)
        return gr_error(GR_EINVAL, "heat maps need 1 to %d panels and 1 to %d categories: '%s'",
                        MAX_PANELS, MAX_LEGEND, cfg->title);
    double zabs = 0.0;
    for (size_t i = 0; i < npanels; i++) {
        const gr_plot_heat_panel *p = &panels[i];
        if (p->nx < 1 || p->ny < 1 || !(p->x1 > p->x0) || !(p->y1 > p->y0) || !p->z || !p->cat)
            return gr_error(GR_EINVAL, "a heat map needs cells and ranges: '%s'",
                            p->title ? p->title : cfg->title);
        for (size_t k = 0; k < p->nx * p->ny; k++) {
            if (isfinite(p->z[k]))
                zabs = fmax(zabs, fabs(p->z[k]));
            if (p->cat[k] >= (int)scale->ncat)
                return gr_error(GR_EINVAL, "a heat map cell's category is out of range (%d): '%s'",
                                p->cat[k], p->title ? p->title : cfg->title);
        }
    }
    if (!isnan(scale->zabs))
        zabs = scale->zabs;
    if (!(zabs > 0.0) || !isfinite(zabs))
        zabs = 1.0; /* all zero or none computed: the scale still has a span */
    figure f = {.cfg = cfg,
                .kind = HEAT,
                .heat = panels,
                .nheat = npanels,
                .heat_scale = scale,
                .z0 = -zabs,
                .z1 = zabs};
    return draw_all(&f, png, svg);
}
