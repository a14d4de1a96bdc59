/* src/report/report_html.c: the report's index.html, self-contained (figures embedded).
 *
 * The title (marked when the test data are synthetic stand-ins), the summary first (which
 * design is quieter, by how many dB; the verdicts one line each), what was run, per setup
 * the comparison of simulation and test channel by channel (a small table each, one row
 * per line: band RMS, 1x-5x, the dominant line; sim, test, dB) with its spectra and time
 * signals and the spectrograms of its recordings, GMBP against OSG per condition on one
 * axis, the bifurcation studies (with lambda_max below each), the measured examples and the claims'
 * verdicts.
 */
#include "report_parts.h"

#include "gearrig/error.h"
#include "gearrig/html.h"
#include "gearrig/outfile.h"
#include "gearrig/poincare.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static void
html_head(FILE *f, const session *ss)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>", f);
    if (ss->synthetic)
        fputs("SYNTHETIC STAND-IN: ", f);
    gr_html_text(f, ss->title);
    fputs("</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 "
          "0.5em;color:#222}"
          "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
          "text-align:right}th{background:#eee}td.l,th.l{text-align:left}img{max-width:100%}"
          "table{max-width:100%}td.l{overflow-wrap:anywhere}caption{font-weight:bold}"
          ".tables{display:flex;flex-wrap:wrap;gap:0 1.5em}"
          ".pair{display:grid;grid-template-columns:1fr 1fr;gap:0.5em}.pair img{width:100%}"
          ".study{min-width:0}.study h3{font-size:1em}.study table{font-size:0.8em}"
          ".warn{background:#fff3cd;border:1px solid #e0c060;padding:0.6em}"
          "details.more{margin:0.5em 0 1.5em}details.more summary{cursor:pointer;color:#1a4a8a}"
          ".note{font-size:0.85em;color:#444}"
          /* a setup's four channel tables in one row at 1000 px */
          ".tables{gap:0 0.6em}.tables table{font-size:0.76em;margin:0.4em 0}"
          ".tables td,.tables th{padding:1px 5px}"
          ".ok{color:#176317}.bad{color:#a0101a;font-weight:bold}"
          /* A verdict's colour is the verdict; differing from its expectation is a mark of
           * its own. */
          ".v-holds{background:#c6e9c6;color:#145214}.v-fails{background:#f4c2c2;color:#8a1010}"
          ".v-missing,.v-undecided{background:#e6e6e6;color:#444}"
          ".v-depends{background:#fbe3b8;color:#7a4a00}"
          ".differs{border:2px solid #000;font-weight:bold}"
          "#summary{border:2px solid #446;padding:0.4em 1em;margin:1em 0}"
          "@media print{@page{size:A4 landscape;margin:12mm}body{max-width:none;margin:0;"
          "font-size:10pt}img{max-width:100%;page-break-inside:avoid}table{page-break-inside:"
          "avoid}}</style></head><body>\n<h1>",
          f);
    if (ss->synthetic)
        fputs("SYNTHETIC STAND-IN: ", f);
    gr_html_text(f, ss->title);
    fputs("</h1>\n", f);
}

static void
sweeps_html(FILE *f, const char *dir, const sweeps *w, int *rc)
{
    char path[4096];
    fputs("\n<h2>Bifurcation studies (Section 5, Tables 4-7)</h2>\n<p>The dimensionless model "
          "from each design's [operating] point, 200 kW held (the torque follows the speed), "
          "one parameter swept; the DTE sampled once per mesh period after the transient; "
          "lambda_max by two nearby trajectories (docs/sweeps.md). Two studies to a row.</p>\n",
          f);
    report_density_html(f, w);
    fputs("<div class=\"pair\">\n", f);
    for (size_t i = 0; i < w->n && *rc == GR_OK; i++) {
        const sweep_def *d = &w->sw[i];
        fputs("<div class=\"study\"><h3>", f);
        gr_html_text(f, d->label);
        if (!isnan(d->static_error_um)) /* the sweep's own e of Eq. (9), an assumption */
            fprintf(f, ", static error e = %g um (assumed)", d->static_error_um);
        fputs("</h3>\n<table><tr><th class=l>design</th><th>points</th><th>periodic</th>"
              "<th>quasi</th><th>chaotic</th><th>unresolved</th><th>other</th>"
              "<th>chaotic width</th><th class=l>chaotic at</th></tr>\n",
              f);
        for (size_t k = 0; k < w->ndesigns; k++) {
            const sweep_run *r = &d->run[k];
            size_t cnt[4] = {0}; /* periodic, quasi-periodic, chaotic, other */
            for (size_t j = 0; j < r->n; j++)
                if (r->motion[j] != GR_MOTION_UNRESOLVED)
                    cnt[r->motion[j] <= 2 ? r->motion[j] : 3]++;
            fprintf(f,
                    "<tr><td class=l>%s</td><td>%zu</td><td>%zu</td><td>%zu</td><td>%zu</td>"
                    "<td>%zu</td><td>%zu</td><td>%.4g</td><td class=l>",
                    w->name[k], r->n, cnt[0], cnt[1], cnt[2], r->unresolved, cnt[3],
                    r->chaotic_width);
            for (size_t j = 0; j < r->n; j++)
                if (r->motion[j] == GR_MOTION_CHAOTIC)
                    fprintf(f, "%.4g ", r->param[j]);
            fputs("</td></tr>\n", f);
        }
        fputs("</table>\n", f);
        report_floquet_html(f, w, i);
        snprintf(path, sizeof path, "%s/bifurcation-%zu.png", dir, i);
        *rc = gr_html_image(f, path,
                            w->lyapunov ? "bifurcation diagram and largest Lyapunov "
                                          "exponent, GMBP and OSG"
                                        : "bifurcation diagram, GMBP and OSG");
        fputs("</div>\n", f);
    }
    fputs("</div>\n", f);
}

/* A dB figure and, for a pair of levels, the word for it. */
static void
db_cell(FILE *f, double db)
{
    if (isnan(db))
        fputs("<td>n/a</td>", f);
    else
        fprintf(f, "<td>%+.1f</td>", db);
}

/* The answer first: per condition which design is quieter and by how much, per setup how
 * far the simulation is from its test, then the verdicts one line each. The same numbers
 * as summary.json's `summary` (report_summary.c). */
static void
summary_html(FILE *f, const session *ss)
{
    static const char *const src_name[2] = {"simulation", "test"};
    report_pair pairs[MAX_SETUPS];
    size_t np = report_conditions(ss, pairs, MAX_SETUPS);
    const char *gn = report_design_name(ss, 0), *on = report_design_name(ss, 1);
    fputs("<section id=\"summary\">\n<h2>Summary</h2>\n", f);
    fprintf(f, "<p>On the reference channel (%s, %s), in m/s&sup2;; dB = 20 log10(",
            REPORT_REF_LOCATION, REPORT_REF_DIRECTION);
    gr_html_text(f, gn);
    fputs(" / ", f);
    gr_html_text(f, on);
    fputs("): negative means the first is quieter.</p>\n<ul>\n", f);
    int orders = 0;
    for (size_t i = 0; i < np; i++)
        for (int src = 0; src < 2; src++) {
            report_levels g, o;
            fprintf(f,
                    "<li class=\"verdict-line\" data-condition=\"%s\" data-source=\"%s\">"
                    "Condition %s, %s: ",
                    pairs[i].condition, src_name[src], pairs[i].condition, src_name[src]);
            if (!pairs[i].gmbp || !pairs[i].osg || !report_reference(pairs[i].gmbp, src, &g)
                || !report_reference(pairs[i].osg, src, &o)) {
                fputs("no pair of designs to compare.</li>\n", f);
                continue;
            }
            double db = gr_compare_db_ratio(g.band_rms_m_s2, o.band_rms_m_s2);
            if (isnan(db) || db == 0) {
                fputs("neither design is quieter", f);
            } else {
                fputs("<b class=\"quieter\">", f);
                gr_html_text(f, db < 0 ? gn : on);
                fprintf(f, " is quieter</b> by %.1f dB", fabs(db));
            }
            fprintf(f, " in band RMS (%.4g against %.4g m/s&sup2;).</li>\n", g.band_rms_m_s2,
                    o.band_rms_m_s2);
            orders = g.orders > orders ? g.orders : orders;
        }
    fputs("</ul>\n", f);
    /* One row per order: fits 1000 px whatever the number of conditions. */
    fputs("<table class=\"summary-orders\"><tr><th class=l>line</th>", f);
    for (size_t i = 0; i < np; i++)
        fprintf(f, "<th>cond. %s sim, dB</th><th>cond. %s test, dB</th>", pairs[i].condition,
                pairs[i].condition);
    fputs("</tr>\n", f);
    for (int k = -1; k < orders; k++) {
        if (k < 0)
            fputs("<tr><td class=l>band RMS</td>", f);
        else
            fprintf(f, "<tr><td class=l>%dx</td>", k + 1);
        for (size_t i = 0; i < np; i++)
            for (int src = 0; src < 2; src++) {
                report_levels g, o;
                if (!pairs[i].gmbp || !pairs[i].osg || !report_reference(pairs[i].gmbp, src, &g)
                    || !report_reference(pairs[i].osg, src, &o)) {
                    db_cell(f, NAN);
                    continue;
                }
                db_cell(f, k < 0 ? gr_compare_db_ratio(g.band_rms_m_s2, o.band_rms_m_s2)
                           : k < g.orders && k < o.orders
                               ? gr_compare_db_ratio(g.amp_peak_m_s2[k], o.amp_peak_m_s2[k])
                               : NAN);
            }
        fputs("</tr>\n", f);
    }
    fputs("</table>\n<p>Simulation against test, 20 log10(sim / test):</p>\n"
          "<table class=\"summary-sim-test\"><tr><th class=l>setup</th><th>band RMS, dB</th>",
          f);
    for (int k = 0; k < orders; k++)
        fprintf(f, "<th>%dx, dB</th>", k + 1);
    fputs("</tr>\n", f);
    for (size_t i = 0; i < ss->n; i++) {
        report_levels a, b;
        if (!report_reference(&ss->s[i], 0, &a) || !report_reference(&ss->s[i], 1, &b))
            continue;
        fputs("<tr><td class=l>", f);
        gr_html_text(f, ss->s[i].label);
        fputs("</td>", f);
        db_cell(f, gr_compare_db_ratio(a.band_rms_m_s2, b.band_rms_m_s2));
        for (int k = 0; k < orders; k++)
            db_cell(f, k < a.orders ? gr_compare_db_ratio(a.amp_peak_m_s2[k], b.amp_peak_m_s2[k])
                                    : NAN);
        fputs("</tr>\n", f);
    }
    fputs("</table>\n", f);
    if (ss->ncr) {
        fputs("<p>Claims of the paper:</p>\n<ul class=\"claims-brief\">\n", f);
        for (size_t i = 0; i < ss->ncr; i++) {
            const gr_claim_result *r = &ss->cr[i];
            const char *v = gr_claims_verdict_name(r->verdict);
            fprintf(f,
                    "<li>claim %s (%s, %s): <span class=\"v-%s%s\" data-verdict=\"%s\">%s"
                    "</span>%s ",
                    r->claim->id, gr_claims_source_name(r->source), r->setup, v,
                    gr_claims_result_differs(r) ? " differs" : "", v, v,
                    gr_claims_result_differs(r) ? " (differs from its expectation)" : "");
            gr_html_text(f, r->claim->statement);
            fputs("</li>\n", f);
        }
        fputs("</ul>\n", f);
    }
    fputs("</section>\n", f);
}

/* What was run: the program, the command, each setup's inputs. */
static void
run_html(FILE *f, const session *ss, const char *command)
{
    fputs("<h2>What was run</h2>\n<table><tr><th class=l>item</th><th class=l>value</th></tr>", f);
    fprintf(f, "<tr><td class=l>program</td><td class=l>gearrig %s</td></tr>", GR_VERSION);
    fputs("<tr><td class=l>command</td><td class=l>", f);
    gr_html_text(f, command);
    fputs("</td></tr>", f);
    for (size_t i = 0; i < ss->n; i++) {
        fputs("<tr><td class=l>", f);
        gr_html_text(f, ss->s[i].label);
        fputs("</td><td class=l>", f);
        gr_html_text(f, ss->s[i].gear);
        fprintf(f, " (fnv1a-64 %s), condition %s; test ", ss->s[i].hash, ss->s[i].condition);
        gr_html_text(f, ss->s[i].test);
        fprintf(f, " (%s)</td></tr>", ss->s[i].rec_test.provenance ? "synthetic" : "measured");
    }
    report_order_maps_run_rows(f, ss);
    fputs("</table>\n<p>Spectra: Hann window, 4096 Hz, 8192 points, 3200 lines (0-1600 Hz, "
          "0.5 Hz), amplitude-corrected peak values. Ratios are simulation / test, differences "
          "20 log10(simulation / test) in dB.</p>\n",
          f);
}

/* A setup's figures, for a page read in a minute: the reference channel's spectra and the
 * time signals side by side (sim and test are in each), the other channels' spectra and
 * the spectrograms in a collapsed <details> (embedded all the same; the PDF prints them
 * open, mk/report-pdf.sh). */
static int
setup_figures_html(FILE *f, const char *dir, const setup *s, const char *slug)
{
    char path[4096];
    int rc = GR_OK;
    size_t ref = s->cmp.n;
    for (size_t c = 0; c < s->cmp.n; c++)
        if (!strcmp(s->cmp.ch[c].location, REPORT_REF_LOCATION)
            && !strcmp(s->cmp.ch[c].direction, REPORT_REF_DIRECTION))
            ref = c;
    fputs("<div class=\"pair\">", f);
    if (ref < s->cmp.n) {
        snprintf(path, sizeof path, "%s/spectrum-%s-%zu.png", dir, slug, ref);
        rc = gr_html_image(f, path, "spectrum, simulation and test");
        fputs("\n", f);
    }
    if (rc == GR_OK && s->has_time) {
        snprintf(path, sizeof path, "%s/time-%s.png", dir, slug);
        rc = gr_html_image(f, path, "time signal, raw and wavelet-denoised");
    }
    fputs("</div>\n", f);
    if (rc == GR_OK && s->has_time)
        fputs("<p class=\"note\">Wavelet denoising (db10, hard universal threshold; the noise "
              "level from the Welch spectrum's median over fs/4-fs/2, so that the 3x-4x mesh "
              "lines in the finest level are not taken for noise, docs/signal.md) keeps the "
              "mesh lines and removes the broadband noise: the share of the RMS it removed is "
              "on the figure. The raw signal is the one compared.</p>\n",
              f);
    fputs("<details class=\"more\"><summary>The other channels' spectra and the spectrograms"
          "</summary>\n<div class=\"pair\">",
          f);
    for (size_t c = 0; c < s->cmp.n && rc == GR_OK; c++) {
        if (c == ref)
            continue;
        snprintf(path, sizeof path, "%s/spectrum-%s-%zu.png", dir, slug, c);
        rc = gr_html_image(f, path, "spectrum, simulation and test");
        fputs("\n", f);
    }
    for (int src = 0; src < 2 && rc == GR_OK; src++) {
        snprintf(path, sizeof path, "%s/spectrogram-%s-%s.png", dir, slug, src ? "test" : "sim");
        if (access(path, R_OK) == 0)
            rc = gr_html_image(f, path,
                               src ? "spectrogram of the test recording"
                                   : "spectrogram of the simulated recording");
    }
    fputs("</div></details>\n", f);
    return rc;
}

/* One setup: its comparison table, warnings, spectra and time figure. */
static int
setup_html(FILE *f, const char *dir, const setup *s)
{
    int rc = GR_OK;
    char slug[96];
    report_setup_slug(s, slug, sizeof slug);
    fputs("<h2>", f);
    gr_html_text(f, s->label);
    /* One small table per channel, one row per line (sim / test / dB): each fits a narrow
     * column, and they wrap side by side, so the page fits 1000 px and A4 landscape. */
    fprintf(f, "</h2>\n<p>mesh frequency %.4f Hz</p>\n<div class=\"tables\">\n", s->mesh_hz);
    for (size_t c = 0; c < s->cmp.n; c++) {
        const gr_compare_channel *cc = &s->cmp.ch[c];
        fprintf(f,
                "<table class=\"channel\"><caption>%s %s</caption><tr><th class=l>line</th>"
                "<th>sim</th><th>test</th><th>dB</th></tr>\n<tr><td class=l>band RMS</td>"
                "<td>%.4g</td><td>%.4g</td><td>%+.2f</td></tr>\n",
                cc->location, cc->direction, cc->band_rms_a, cc->band_rms_b, cc->band_rms_db);
        for (int k = 0; k < cc->orders && k < 5; k++)
            fprintf(f, "<tr><td class=l>%dx</td><td>%.4g</td><td>%.4g</td><td>%+.2f</td></tr>\n",
                    k + 1, cc->amp_a[k], cc->amp_b[k], cc->diff_db[k]);
        /* 0: neither line stands above its noise floor (analysis.h). */
        static const char *const dom[] = {"unknown", "1x", "2x"};
        fprintf(f, "<tr><td class=l>dominant</td><td>%s</td><td>%s</td><td></td></tr></table>\n",
                dom[cc->dominant_a == 1 || cc->dominant_a == 2 ? cc->dominant_a : 0],
                dom[cc->dominant_b == 1 || cc->dominant_b == 2 ? cc->dominant_b : 0]);
    }
    fputs("</div><p>Amplitudes in m/s&sup2; (peak); band RMS over 0-1600 Hz; dB = 20 "
          "log10(sim / test).</p>\n",
          f);
    for (size_t w = 0; w < s->cmp.nwarnings; w++) { /* converted units, bands that differ */
        fputs("<p class=warn>", f);
        gr_html_text(f, s->cmp.warnings[w]);
        fputs("</p>\n", f);
    }
    rc = setup_figures_html(f, dir, s, slug);
    fprintf(f, "\n<p>Spectra as numbers: <a href=\"spectra-%s.csv\">spectra-%s.csv</a></p>\n", slug,
            slug);
    return rc;
}

/* A measured example from another rig: its source, mesh lines and spectrum. */
static int
example_html(FILE *f, const char *dir, const example *e, size_t i)
{
    char path[4096];
    fputs("\n<h2>A measured example from another rig: ", f);
    gr_html_text(f, e->label);
    fputs("</h2>\n<p>Source: ", f);
    gr_html_text(f, e->rec.source);
    fputs(" (provenance = measured; see the ATTRIBUTION.md beside the recording). Not a "
          "CL-100 recording: it shows what a real gearbox spectrum looks like beside the "
          "stand-ins.",
          f);
    if (e->rec.fs_hz == 1.0)
        fputs(" Its sampling rate is undocumented: frequencies are in cycles per sample, and "
              "the tooth count and speed are inferred from the spectrum.",
              f);
    /* Its table beside its figure: one row of the page. */
    fprintf(f, "</p>\n<div class=\"pair\"><div><table><tr><th class=l>channel</th>");
    for (int k = 1; k <= EXAMPLE_ORDERS; k++)
        fprintf(f, "<th>%dx</th>", k);
    fputs("</tr>\n", f);
    for (size_t c = 0; c < e->rec.nch; c++) {
        fputs("<tr><td class=l>", f);
        gr_html_text(f, e->rec.ch[c].name);
        fputs("</td>", f);
        for (size_t k = 0; k < e->h[c].n; k++)
            fprintf(f, "<td>%.4g</td>", e->h[c].h[k].found ? e->h[c].h[k].amp_peak : NAN);
        fputs("</tr>\n", f);
    }
    fputs("</table></div>\n", f);
    snprintf(path, sizeof path, "%s/example-%zu.png", dir, i);
    int rc = gr_html_image(f, path, "spectrum of the measured example");
    fputs("</div>\n", f);
    return rc;
}

/* The claims' verdicts, each with its evidence. */
static void
claims_html(FILE *f, const session *ss)
{
    fputs("\n<h2>Claims of the paper</h2>\n<table><tr><th class=l>claim</th><th class=l>"
          "statement</th><th class=l>source</th><th class=l>setup</th><th class=l>values</th>"
          "<th class=l>verdict</th><th class=l>expected</th><th class=l>note</th></tr>\n",
          f);
    for (size_t i = 0; i < ss->ncr; i++) {
        const gr_claim_result *r = &ss->cr[i];
        fprintf(f, "<tr><td class=l>%s</td><td class=l>", r->claim->id);
        gr_html_text(f, r->claim->statement);
        fprintf(f, "</td><td class=l>%s</td><td class=l>", gr_claims_source_name(r->source));
        gr_html_text(f, r->setup); /* a sweep's label, whole (claims.h) */
        fputs("</td><td class=l>", f);
        for (size_t k = 0; k < r->nvalues; k++)
            fprintf(f, "%s %.4g<br>", r->value_names[k], r->values[k]);
        const char *v = gr_claims_verdict_name(r->verdict);
        fprintf(f,
                "</td><td class=\"l v-%s%s\" data-verdict=\"%s\">%s%s</td><td class=l>%s"
                "</td><td class=l>",
                v, gr_claims_result_differs(r) ? " differs" : "", v, v,
                gr_claims_result_differs(r) ? " &ne; expected" : "",
                gr_claims_verdict_name(r->expect));
        gr_html_text(f, r->claim->note);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
    report_assumed_claims_html(f, ss); /* the claims judged over an assumption */
    fputs("<p>All the numbers: <a href=\"summary.json\">summary.json</a>.</p>\n"
          "</body></html>\n",
          f);
}

int
report_write_html(const char *dir, const session *ss, const char *command)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/index.html", dir);
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    int rc = GR_OK;
    html_head(f, ss);
    summary_html(f, ss);
    if (ss->synthetic)
        fputs("<p class=\"warn\">The test recordings of this report are <b>synthetic "
              "stand-ins</b> (provenance = synthetic): simulations passed through a stated "
              "measurement chain (docs/rigdata.md), not measurements of the CL-100 rig. Put real "
              "recordings in rigdata/ to compare with the rig.</p>\n",
              f);
    for (size_t i = 0; i < ss->n && rc == GR_OK; i++)
        rc = setup_html(f, dir, &ss->s[i]);
    if (rc == GR_OK) {
        fputs("<h2>GMBP against OSG, output bearing cover y</h2>\n<p>Per condition, both "
              "designs on one axis: band RMS and each mesh order (a line's RMS is its peak / "
              "&radic;2), simulation and test, in dB re 1 &micro;m/s&sup2; (ISO 1683); the "
              "summary's numbers.</p>\n",
              f);
        report_pair pairs[MAX_SETUPS];
        size_t np = report_conditions(ss, pairs, MAX_SETUPS);
        fputs("<div class=\"pair\">", f); /* two conditions to a row */
        for (size_t i = 0; i < np && rc == GR_OK; i++) {
            snprintf(path, sizeof path, "%s/designs-%s.png", dir, pairs[i].condition);
            if (access(path, R_OK) == 0)
                rc = gr_html_image(f, path, "GMBP against OSG: band RMS and mesh orders");
        }
        fputs("</div>\n", f);
    }
    if (rc == GR_OK && ss->sw)
        sweeps_html(f, dir, ss->sw, &rc);
    report_map_html(f, dir, ss, &rc); /* report_map.c */
    for (size_t i = 0; i < ss->nex && rc == GR_OK; i++)
        rc = example_html(f, dir, &ss->ex[i], i);
    report_order_maps_html(f, dir, ss, &rc);
    run_html(f, ss, command); /* for the record, after the results */
    claims_html(f, ss);
    if (rc != GR_OK) {
        gr_outfile_abort(o);
        return rc;
    }
    return gr_outfile_commit(o);
}
