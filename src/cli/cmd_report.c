/* src/cli/cmd_report.c: `gearrig report`, simulation against test for every setup of a session.
 *
 * For each setup of the session file (a gear config, a condition, a test recording): the
 * condition is simulated into a recording (cmd_simulate.c), both recordings are analysed
 * alike (analysis.h) and compared channel by channel (compare.h). The report folder gets
 * index.html (self-contained: figures embedded), summary.json (every number of the report),
 * one spectra CSV per setup, and the figures as PNG and SVG. The claims file named by the
 * session is checked against the summary and shown last. Everything is written into a
 * temporary folder beside the destination, which replaces the previous report only when
 * complete: an interrupted or failed run leaves the previous report as it was. The
 * destination is replaced only when it is empty or a previous report (summary.json with a gearrig
 * generated_by) holding no input of the session, and every input is checked before the
 * first simulation (check_dest, prepare_session). The folder is replaced by replace.h, and
 * the program's signal handler (cleanup.h) removes the temporary folder on a fatal signal.
 */
#define _XOPEN_SOURCE 700

#include "cli.h"

#include "gearrig/vsensor.h"

#include "gearrig/analysis.h"
#include "gearrig/claims.h"
#include "gearrig/compare.h"
#include "gearrig/config.h"
#include "gearrig/datadir.h"
#include "gearrig/denoise.h"
#include "gearrig/error.h"
#include "gearrig/hash.h"
#include "gearrig/html.h"
#include "gearrig/json.h"
#include "gearrig/outfile.h"
#include "gearrig/path.h"
#include "gearrig/replace.h"
#include "gearrig/plot.h"
#include "gearrig/spectrum.h"
#include "gearrig/sweep.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define MAX_SETUPS 16

static const gr_key_spec session_schema[] = {
    {"session", "name", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL, "folder name under reports/"},
    {"session", "title", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL, "the report's title"},
    {"session", "claims", GR_KEY_TEXT, 0, 0, 0, NULL, "claims file, relative to this file"},
    {"session", "sweeps", GR_KEY_TEXT, 0, 0, 0, NULL,
     "bifurcation studies (configs/sweeps.ini), relative to this file"},
    {"setup.*", "label", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL, "what the setup is"},
    {"setup.*", "gear", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL,
     "gear config, relative to this file"},
    {"setup.*", "condition", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL, "its [condition.N]"},
    {"setup.*", "test", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL,
     "the rig recording's sidecar, relative to this file"},
    {"example.*", "label", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL, "what the recording is"},
    {"example.*", "recording", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL,
     "a measured recording from another rig, relative to this file"},
};

#define MAX_EXAMPLES 4
#define MAX_SWEEPS 8
#define MAX_DESIGNS 4

static const gr_key_spec sweeps_schema[] = {
    {"sweeps", "transient_periods", GR_KEY_INT, GR_KEY_REQUIRED, 0, 1e6, NULL,
     "mesh periods discarded at each point"},
    {"sweeps", "sample_periods", GR_KEY_INT, GR_KEY_REQUIRED, 32, 1e6, NULL,
     "Poincare samples at each point"},
    {"sweeps", "lyapunov", GR_KEY_CHOICE, GR_KEY_REQUIRED, 0, 0, "yes|no",
     "estimate lambda_max at every point"},
    {"design.*", "gear", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL,
     "gear config, relative to this file"},
    {"sweep.*", "label", GR_KEY_TEXT, GR_KEY_REQUIRED, 0, 0, NULL, "what is swept"},
    {"sweep.*", "param", GR_KEY_CHOICE, GR_KEY_REQUIRED, 0, 0,
     "speed|backlash|damping|bearing-clearance", "the parameter (gearsys.h)"},
    {"sweep.*", "from", GR_KEY_REAL, GR_KEY_REQUIRED, 0, 1e4, NULL, "first value"},
    {"sweep.*", "to", GR_KEY_REAL, GR_KEY_REQUIRED, 0, 1e4, NULL, "last value"},
    {"sweep.*", "steps", GR_KEY_INT, GR_KEY_REQUIRED, 2, 10000, NULL, "values, ends included"},
    {"sweep.*", "omega", GR_KEY_REAL, GR_KEY_MIN_OPEN, 0, 100, NULL,
     "Omega of the base point (absent: from [operating] speed_rpm)"},
};

/* One sweep of one design, as the report keeps it. */
typedef struct {
    size_t n;
    double *param, *lambda, *dte_lo, *dte_hi; /* per point */
    int *motion, *period;
    double *pts_x, *pts_y;                    /* every Poincare sample: param, DTE */
    size_t npts;
    double chaotic_width;                     /* total parameter width classified chaotic */
} sweep_run;

typedef struct {
    char label[200];
    int param;
    double from, to, omega;
    long steps;
    sweep_run run[MAX_DESIGNS];
} sweep_def;

typedef struct {
    long transient, samples;
    bool lyapunov;
    char gear[MAX_DESIGNS][1024];
    int gear_line[MAX_DESIGNS];   /* of each design's gear key in the sweeps file */
    char name[MAX_DESIGNS][64];
    size_t ndesigns;
    sweep_def sw[MAX_SWEEPS];
    size_t n;
} sweeps;
#define EXAMPLE_ORDERS 4

/* A measured recording from another rig, shown for what a real spectrum looks like. Its
 * rate may be undocumented (fs_hz = 1: cycles per sample), so it is analysed here in one
 * Hann block of the largest power of two it holds, over the whole band to fs/2, rather
 * than by the 4096 Hz path of the setups. */
typedef struct {
    char label[200], path[1024];
    int line;                /* of its recording key in the session file */
    gr_recording rec;
    size_t nfft;
    double df, mesh, shaft;
    gr_harmonics h[GR_REC_MAX_CHANNELS];
    double *spec;            /* nch x (nfft / 2 + 1) peak amplitudes */
} example;

typedef struct {
    char label[200], gear[1024], condition[64], test[1024];
    char section[32];                       /* "setup.N" */
    int gear_line, condition_line, test_line; /* of those keys in the session file */
    gr_gearset gs;
    char hash[17];
    gr_vsensor_run sim;
    gr_recording rec_sim, rec_test;
    gr_analysis *an_sim, *an_test;
    gr_comparison cmp;
    double mesh_hz;
} setup;

typedef struct {
    char name[200], title[200], claims[1024];
    int claims_line, sweeps_line;  /* of those keys in the session file, 0 when absent */
    setup s[MAX_SETUPS];
    size_t n;
    example ex[MAX_EXAMPLES];
    size_t nex;
    char sweeps_path[1024];
    sweeps *sw;                  /* NULL without a sweeps file */
    bool synthetic;          /* some test recording is synthetic */
} session;

static int
load_session(const char *path, session *ss)
{
    gr_config *c = gr_config_load(path, session_schema,
                                  sizeof session_schema / sizeof session_schema[0]);
    if (!c)
        return GR_EFORMAT;
    const char *t;
    gr_config_text(c, "session", "name", &t);
    snprintf(ss->name, sizeof ss->name, "%s", t);
    gr_config_text(c, "session", "title", &t);
    snprintf(ss->title, sizeof ss->title, "%s", t);
    ss->claims[0] = ss->sweeps_path[0] = '\0';
    int rc = GR_OK;
    if (gr_config_has(c, "session", "sweeps")) {
        gr_config_text(c, "session", "sweeps", &t);
        rc = gr_path_beside(path, t, ss->sweeps_path, sizeof ss->sweeps_path);
        ss->sweeps_line = gr_config_line(c, "session", "sweeps");
    }
    if (rc == GR_OK && gr_config_has(c, "session", "claims")) {
        gr_config_text(c, "session", "claims", &t);
        rc = gr_path_beside(path, t, ss->claims, sizeof ss->claims);
        ss->claims_line = gr_config_line(c, "session", "claims");
    }
    const char *names[MAX_SETUPS];
    size_t n = gr_config_family(c, "setup.*", names, MAX_SETUPS);
    if (rc == GR_OK && (n == 0 || n > MAX_SETUPS))
        rc = gr_error(GR_EINVAL, "%s: a session needs 1 to %d [setup.N]: '%zu'", path,
                      MAX_SETUPS, n);
    for (size_t i = 0; i < n && rc == GR_OK; i++) {
        setup *s = &ss->s[i];
        snprintf(s->section, sizeof s->section, "%.31s", names[i]);
        s->gear_line = gr_config_line(c, names[i], "gear");
        s->condition_line = gr_config_line(c, names[i], "condition");
        s->test_line = gr_config_line(c, names[i], "test");
        gr_config_text(c, names[i], "label", &t);
        snprintf(s->label, sizeof s->label, "%s", t);
        gr_config_text(c, names[i], "gear", &t);
        rc = gr_path_beside(path, t, s->gear, sizeof s->gear);
        gr_config_text(c, names[i], "condition", &t);
        snprintf(s->condition, sizeof s->condition, "%s", t);
        gr_config_text(c, names[i], "test", &t);
        if (rc == GR_OK)
            rc = gr_path_beside(path, t, s->test, sizeof s->test);
    }
    ss->n = rc == GR_OK ? n : 0;
    const char *ex[MAX_EXAMPLES];
    size_t ne = rc == GR_OK ? gr_config_family(c, "example.*", ex, MAX_EXAMPLES) : 0;
    if (ne > MAX_EXAMPLES)
        rc = gr_error(GR_EINVAL, "%s: at most %d [example.N]: '%zu'", path, MAX_EXAMPLES, ne);
    for (size_t i = 0; i < ne && rc == GR_OK; i++) {
        gr_config_text(c, ex[i], "label", &t);
        snprintf(ss->ex[i].label, sizeof ss->ex[i].label, "%s", t);
        ss->ex[i].line = gr_config_line(c, ex[i], "recording");
        gr_config_text(c, ex[i], "recording", &t);
        rc = gr_path_beside(path, t, ss->ex[i].path, sizeof ss->ex[i].path);
    }
    ss->nex = rc == GR_OK ? ne : 0;
    gr_config_free(c);
    return rc;
}

static int
load_sweeps(const char *path, sweeps *w)
{
    gr_config *c =
        gr_config_load(path, sweeps_schema, sizeof sweeps_schema / sizeof sweeps_schema[0]);
    if (!c)
        return GR_EFORMAT;
    int v, choice;
    gr_config_int(c, "sweeps", "transient_periods", &v);
    w->transient = v;
    gr_config_int(c, "sweeps", "sample_periods", &v);
    w->samples = v;
    gr_config_choice(c, "sweeps", "lyapunov", &choice);
    w->lyapunov = choice == 0;
    const char *names[MAX_SWEEPS > MAX_DESIGNS ? MAX_SWEEPS : MAX_DESIGNS], *t;
    size_t nd = gr_config_family(c, "design.*", names, MAX_DESIGNS);
    int rc = nd >= 1 && nd <= MAX_DESIGNS ? GR_OK
             : gr_error(GR_EINVAL, "%s: 1 to %d [design.N]: '%zu'", path, MAX_DESIGNS, nd);
    for (size_t i = 0; i < nd && rc == GR_OK; i++) {
        gr_config_text(c, names[i], "gear", &t);
        w->gear_line[i] = gr_config_line(c, names[i], "gear");
        rc = gr_path_beside(path, t, w->gear[i], sizeof w->gear[i]);
    }
    w->ndesigns = rc == GR_OK ? nd : 0;
    size_t ns = rc == GR_OK ? gr_config_family(c, "sweep.*", names, MAX_SWEEPS) : 0;
    if (ns > MAX_SWEEPS)
        rc = gr_error(GR_EINVAL, "%s: at most %d [sweep.N]: '%zu'", path, MAX_SWEEPS, ns);
    for (size_t i = 0; i < ns && rc == GR_OK; i++) {
        sweep_def *d = &w->sw[i];
        gr_config_text(c, names[i], "label", &t);
        snprintf(d->label, sizeof d->label, "%s", t);
        gr_config_choice(c, names[i], "param", &d->param);
        gr_config_real(c, names[i], "from", &d->from);
        gr_config_real(c, names[i], "to", &d->to);
        gr_config_int(c, names[i], "steps", &v);
        d->steps = v;
        d->omega = NAN;
        if (gr_config_has(c, names[i], "omega"))
            gr_config_real(c, names[i], "omega", &d->omega);
    }
    w->n = rc == GR_OK ? ns : 0;
    gr_config_free(c);
    return rc;
}

static void
sweep_run_free(sweep_run *r)
{
    free(r->param);
    free(r->lambda);
    free(r->dte_lo);
    free(r->dte_hi);
    free(r->motion);
    free(r->period);
    free(r->pts_x);
    free(r->pts_y);
}

/* Run one sweep of one design and keep what the report shows. */
static int
run_sweep(const sweeps *w, sweep_def *d, size_t di, char *name, size_t name_n)
{
    gr_gearsys_model m;
    int rc = gr_gearsys_model_open(w->gear[di], (gr_gearsys_param)d->param, d->omega, true, &m);
    if (rc != GR_OK)
        return rc;
    snprintf(name, name_n, "%s", m.gs.name);
    double y0[GR_DYN_NSTATE];
    gr_gearsys_start(&m.g, y0);
    gr_sweep_cfg cfg = {.from = d->from, .to = d->to, .steps = d->steps,
                        .direction = GR_SWEEP_UP, .chains = d->steps >= 2 ? 2 : 1,
                        .continue_from = GR_CONTINUE_TRANSIENT,
                        .poincare = {.transient_periods = w->transient,
                                     .sample_periods = w->samples},
                        .lyapunov = w->lyapunov, .threads = 0, .y0 = y0};
    gr_sweep s = {0};
    rc = gr_sweep_run(&m.sys, &m.g, &cfg, &s);
    sweep_run *r = &d->run[di];
    size_t n = rc == GR_OK ? s.count : 0, total = 0;
    for (size_t i = 0; i < n; i++)
        total += s.pts[i].samples.count;
    r->param = calloc(n + 1, sizeof(double));
    r->lambda = calloc(n + 1, sizeof(double));
    r->dte_lo = calloc(n + 1, sizeof(double));
    r->dte_hi = calloc(n + 1, sizeof(double));
    r->motion = calloc(n + 1, sizeof(int));
    r->period = calloc(n + 1, sizeof(int));
    r->pts_x = calloc(total + 1, sizeof(double));
    r->pts_y = calloc(total + 1, sizeof(double));
    if (rc == GR_OK && (!r->param || !r->lambda || !r->dte_lo || !r->dte_hi || !r->motion
                        || !r->period || !r->pts_x || !r->pts_y))
        rc = gr_error(GR_ENOMEM, "out of memory: '%s'", d->label);
    double step = d->steps > 1 ? (d->to - d->from) / (double)(d->steps - 1) : 0.0;
    for (size_t i = 0; i < n && rc == GR_OK; i++) {
        const gr_sweep_point *pt = &s.pts[i];
        r->param[i] = pt->param;
        r->lambda[i] = pt->has_lyap ? pt->lyap.per_period : NAN;
        r->motion[i] = pt->cls.motion;
        r->period[i] = pt->cls.period;
        r->dte_lo[i] = INFINITY;
        r->dte_hi[i] = -INFINITY;
        double *dte = r->pts_y + r->npts; /* this point's samples, in place */
        rc = gr_gearsys_poincare_dte(&m.g, pt->param, &pt->samples, dte, NULL);
        for (size_t k = 0; rc == GR_OK && k < pt->samples.count; k++) {
            r->pts_x[r->npts++] = pt->param;
            r->dte_lo[i] = fmin(r->dte_lo[i], dte[k]);
            r->dte_hi[i] = fmax(r->dte_hi[i], dte[k]);
        }
        /* Each chaotic point stands for one step of the parameter. */
        if (pt->cls.motion == GR_MOTION_CHAOTIC)
            r->chaotic_width += fabs(step);
    }
    r->n = n;
    gr_sweep_free(&s);
    gr_gearsys_model_close(&m);
    return rc;
}

static int
sweep_figures(const char *dir, const sweeps *w, size_t i)
{
    const sweep_def *d = &w->sw[i];
    gr_plot_series bif[MAX_DESIGNS], lam[MAX_DESIGNS];
    size_t nl = 0;
    for (size_t k = 0; k < w->ndesigns; k++) {
        bif[k] = (gr_plot_series){d->run[k].pts_x, d->run[k].pts_y, d->run[k].npts, w->name[k],
                                  true};
        if (w->lyapunov)
            lam[nl++] = (gr_plot_series){d->run[k].param, d->run[k].lambda, d->run[k].n,
                                         w->name[k], false};
    }
    static const char *const xl[] = {"dimensionless mesh frequency Omega",
                                     "dimensionless backlash b / b_c", "mesh damping ratio",
                                     "dimensionless bearing clearance b_b / b_c"};
    char title[300], png[4096], svg[4096];
    snprintf(title, sizeof title, "bifurcation: %s", d->label);
    gr_plot_cfg c = {.title = title, .xlabel = xl[d->param], .ylabel = "DTE delta / b_c, once a "
                     "mesh period", .xmin = NAN, .xmax = NAN, .ymin = NAN, .ymax = NAN};
    snprintf(png, sizeof png, "%s/bifurcation-%zu.png", dir, i);
    snprintf(svg, sizeof svg, "%s/bifurcation-%zu.svg", dir, i);
    int rc = gr_plot_lines(png, svg, &c, bif, w->ndesigns);
    if (rc == GR_OK && nl > 0) {
        snprintf(title, sizeof title, "largest Lyapunov exponent: %s", d->label);
        c.title = title;
        c.ylabel = "lambda_max per mesh period";
        snprintf(png, sizeof png, "%s/lyapunov-%zu.png", dir, i);
        snprintf(svg, sizeof svg, "%s/lyapunov-%zu.svg", dir, i);
        rc = gr_plot_lines(png, svg, &c, lam, nl);
    }
    return rc;
}

static int
run_sweeps(session *ss, const char *dir)
{
    sweeps *w = ss->sw;
    int rc = GR_OK;
    for (size_t i = 0; i < w->n && rc == GR_OK; i++) {
        for (size_t k = 0; k < w->ndesigns && rc == GR_OK; k++)
            rc = run_sweep(w, &w->sw[i], k, w->name[k], sizeof w->name[k]);
        if (rc == GR_OK)
            rc = sweep_figures(dir, w, i);
    }
    return rc;
}

static void
sweeps_json(gr_json *arr, const sweeps *w)
{
    for (size_t i = 0; i < w->n; i++) {
        const sweep_def *d = &w->sw[i];
        gr_json *o = gr_json_add_object(arr, NULL);
        gr_json_add_string(o, "label", d->label);
        gr_json_add_string(o, "param", gr_gearsys_param_label((gr_gearsys_param)d->param));
        gr_json_add_number(o, "omega", d->omega);
        gr_json *ds = gr_json_add_array(o, "designs");
        for (size_t k = 0; k < w->ndesigns; k++) {
            const sweep_run *r = &d->run[k];
            gr_json *e = gr_json_add_object(ds, NULL);
            gr_json_add_string(e, "design", w->name[k]);
            gr_json_add_number(e, "chaotic_width", r->chaotic_width);
            gr_json *pts = gr_json_add_array(e, "points");
            for (size_t j = 0; j < r->n; j++) {
                gr_json *p = gr_json_add_object(pts, NULL);
                gr_json_add_number(p, "param", r->param[j]);
                gr_json_add_string(p, "class", gr_motion_name((gr_motion)r->motion[j]));
                gr_json_add_int(p, "period", r->period[j]);
                gr_json_add_number(p, "lambda_max_per_period", r->lambda[j]);
                gr_json_add_number(p, "dte_bar_min", r->dte_lo[j]);
                gr_json_add_number(p, "dte_bar_max", r->dte_hi[j]);
            }
        }
    }
}

static void
sweeps_html(FILE *f, const char *dir, const sweeps *w, int *rc)
{
    char path[4096];
    fputs("\n<h2>Bifurcation studies (Section 5, Tables 4-7)</h2>\n<p>The dimensionless model "
          "from each design's [operating] point, 200 kW held (the torque follows the speed), "
          "one parameter swept; the DTE sampled once per mesh period after the transient; "
          "lambda_max by two nearby trajectories (docs/sweeps.md).</p>\n", f);
    for (size_t i = 0; i < w->n && *rc == GR_OK; i++) {
        const sweep_def *d = &w->sw[i];
        fputs("<h3>", f);
        gr_html_text(f, d->label);
        fputs("</h3>\n<table><tr><th class=l>design</th><th>points</th><th>periodic</th>"
              "<th>quasi-periodic</th><th>chaotic</th><th>other</th><th>chaotic width</th>"
              "<th class=l>chaotic at</th></tr>\n", f);
        for (size_t k = 0; k < w->ndesigns; k++) {
            const sweep_run *r = &d->run[k];
            size_t cnt[5] = {0};
            for (size_t j = 0; j < r->n; j++)
                cnt[r->motion[j] <= 2 ? r->motion[j] : 3]++;
            fprintf(f, "<tr><td class=l>%s</td><td>%zu</td><td>%zu</td><td>%zu</td><td>%zu</td>"
                       "<td>%zu</td><td>%.4g</td><td class=l>", w->name[k], r->n, cnt[0], cnt[1],
                    cnt[2], cnt[3], r->chaotic_width);
            for (size_t j = 0; j < r->n; j++)
                if (r->motion[j] == GR_MOTION_CHAOTIC)
                    fprintf(f, "%.4g ", r->param[j]);
            fputs("</td></tr>\n", f);
        }
        fputs("</table>\n", f);
        snprintf(path, sizeof path, "%s/bifurcation-%zu.png", dir, i);
        *rc = gr_html_image(f, path, "bifurcation diagram, GMBP and OSG");
        snprintf(path, sizeof path, "%s/lyapunov-%zu.png", dir, i);
        if (*rc == GR_OK && w->lyapunov)
            *rc = gr_html_image(f, path, "largest Lyapunov exponent, GMBP and OSG");
    }
}

static int
run_example(example *e, const char *dir, size_t index)
{
    int rc = gr_recording_open(e->path, &e->rec);
    int teeth = 0;
    double rpm = 0.0;
    if (rc == GR_OK)
        rc = gr_vsensor_recording_speed(&e->rec, &teeth, &rpm);
    if (rc == GR_OK && (teeth <= 0 || !(rpm > 0.0)))
        rc = gr_error(GR_EINVAL, "%s: no mesh frequency (pinion_teeth and speed_rpm): '%s'",
                      e->path, "[recording]");
    if (rc != GR_OK)
        return rc;
    e->shaft = rpm / 60.0;
    e->mesh = teeth * e->shaft;
    size_t n = 1;
    while (2 * n <= (size_t)e->rec.frames && 2 * n <= (1u << 20))
        n *= 2;
    e->nfft = n;
    e->df = e->rec.fs_hz / (double)n;
    size_t bins = n / 2 + 1, nch = e->rec.nch;
    double *frames = malloc(n * nch * sizeof *frames);
    e->spec = malloc(bins * nch * sizeof *e->spec);
    if (!frames || !e->spec) {
        free(frames);
        return gr_error(GR_ENOMEM, "out of memory: '%s'", e->path);
    }
    gr_rec_reader *r = gr_rec_reader_open(&e->rec);
    size_t total = 0, got = 0;
    if (!r)
        rc = GR_EIO;
    while (rc == GR_OK && total < n
           && (rc = gr_rec_reader_read(r, frames + total * nch, n - total, &got)) == GR_OK && got)
        total += got;
    gr_rec_reader_close(r);
    for (size_t c = 0; c < nch && rc == GR_OK; c++) {
        gr_spectrum_cfg sc = {.fs_hz = e->rec.fs_hz, .nfft = n, .overlap = 0.0};
        gr_spectrum *sp = gr_spectrum_create(&sc);
        rc = sp ? gr_spectrum_push(sp, frames + c, n, nch) : GR_EINVAL;
        if (rc == GR_OK)
            rc = gr_spectrum_result(sp, GR_SPEC_AMP_PEAK, e->spec + c * bins, bins);
        gr_spectrum_destroy(sp);
        gr_harmonics_cfg hc = {e->mesh, e->shaft, EXAMPLE_ORDERS, 1, 0.01, e->rec.fs_hz / 2.0};
        if (rc == GR_OK)
            rc = gr_harmonics_find(e->spec + c * bins, bins, e->df, &hc, &e->h[c]);
    }
    free(frames);
    /* One figure: every channel's spectrum, the mesh orders marked. */
    double *freq = rc == GR_OK ? malloc(bins * sizeof *freq) : NULL;
    if (rc == GR_OK && !freq)
        rc = gr_error(GR_ENOMEM, "out of memory: '%s'", e->path);
    gr_plot_series ser[GR_REC_MAX_CHANNELS];
    for (size_t k = 0; rc == GR_OK && k < bins; k++)
        freq[k] = (double)k * e->df;
    for (size_t c = 0; rc == GR_OK && c < nch && c < GR_REC_MAX_CHANNELS; c++) {
        for (size_t k = 0; k < bins; k++)
            e->spec[c * bins + k] = fmax(e->spec[c * bins + k], 1e-9);
        ser[c] = (gr_plot_series){freq, e->spec + c * bins, bins, e->rec.ch[c].name, false};
    }
    if (rc == GR_OK) {
        double vl[EXAMPLE_ORDERS];
        const char *vlab[EXAMPLE_ORDERS] = {"1x", "2x", "3x", "4x"};
        for (int k = 0; k < EXAMPLE_ORDERS; k++)
            vl[k] = (k + 1) * e->mesh;
        char png[4096], svg[4096];
        snprintf(png, sizeof png, "%s/example-%zu.png", dir, index);
        snprintf(svg, sizeof svg, "%s/example-%zu.svg", dir, index);
        bool per_sample = e->rec.fs_hz == 1.0;
        gr_plot_cfg pc = {.title = e->label,
                          .xlabel = per_sample ? "frequency [cycles per sample; fs undocumented]"
                                               : "frequency [Hz]",
                          .ylabel = "acceleration, peak [g]", .note = "MEASURED (another rig)",
                          .xmin = 0.0, .xmax = 4.6 * e->mesh, .ymin = NAN, .ymax = NAN,
                          .logy = true, .vlines = vl, .vlabels = vlab,
                          .nvlines = EXAMPLE_ORDERS};
        rc = gr_plot_lines(png, svg, &pc, ser, nch);
    }
    free(freq);
    return rc;
}

static int
analyse(const gr_recording *rec, double mesh_hz, double shaft_hz, gr_analysis **out)
{
    gr_analysis_cfg cfg = GR_ANALYSIS_DEFAULTS(mesh_hz, shaft_hz);
    return gr_analysis_run(rec, &cfg, out);
}

/* An input named at file:line must be there before anything is computed; what names the
 * kind of file, so that a missing sidecar does not read as a missing config. */
static int
check_input(const char *file, int line, const char *what, const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return gr_error(GR_EIO, "%s:%d: cannot open the %s (%s): '%s'", file, line, what,
                        strerror(errno), path);
    if (S_ISDIR(st.st_mode))
        return gr_error(GR_EIO, "%s:%d: the %s is a folder: '%s'", file, line, what, path);
    return GR_OK;
}

/* Load what a setup names (gear config, condition, test recording) and check they agree:
 * cheap, so done for every setup before the first simulation. */
static int
prepare_setup(setup *s, const char *session_path)
{
    int rc = check_input(session_path, s->gear_line, "gear config", s->gear);
    if (rc == GR_OK)
        rc = check_input(session_path, s->test_line, "recording sidecar", s->test);
    if (rc != GR_OK)
        return rc;
    if ((rc = gr_gearset_load(s->gear, &s->gs)) == GR_OK)
        rc = gr_hash_file(s->gear, s->hash);
    if (rc != GR_OK)
        return gr_error_prefix(rc, "%s:%d", session_path, s->gear_line);
    if (!gr_gearset_condition(&s->gs, s->condition))
        return gr_error(GR_EINVAL, "%s:%d: %s has no [condition.%s]: '%s'", session_path,
                        s->condition_line, s->gear, s->condition, s->label);
    rc = gr_recording_open(s->test, &s->rec_test);
    int teeth = 0;
    double rpm = 0.0;
    if (rc == GR_OK)
        rc = gr_vsensor_recording_speed(&s->rec_test, &teeth, &rpm);
    if (rc == GR_OK) {
        double speed = gr_gearset_condition(&s->gs, s->condition)->speed_rpm;
        s->mesh_hz = s->gs.spec.pinion.teeth * speed / 60.0;
        if (teeth > 0 && fabs(teeth * rpm / 60.0 - s->mesh_hz) > 1e-6 * s->mesh_hz)
            rc = gr_error(GR_EINVAL, "the test recording runs at another mesh frequency (%.4f "
                          "Hz) than its setup (%.4f Hz): '%s'", teeth * rpm / 60.0, s->mesh_hz,
                          s->test);
    }
    return rc == GR_OK ? rc : gr_error_prefix(rc, "%s:%d", session_path, s->test_line);
}

/* Simulate, analyse and compare one setup (prepared); its simulated recording goes to
 * simdir. */
static int
run_setup(setup *s, const char *simdir)
{
    gr_vsensor_cfg o = {.config = s->gear, .outdir = simdir};
    memcpy(o.hash, s->hash, sizeof o.hash);
    snprintf(o.command, sizeof o.command, "gearrig report (simulate %s --condition %s)",
             s->gear, s->condition);
    int rc = gr_vsensor_simulate(&s->gs, &o, s->condition, &s->sim);
    if (rc == GR_OK)
        s->rec_sim = s->sim.rec;
    if (rc == GR_OK)
        rc = analyse(&s->rec_sim, s->mesh_hz, s->mesh_hz / s->gs.spec.pinion.teeth, &s->an_sim);
    if (rc == GR_OK)
        rc = analyse(&s->rec_test, s->mesh_hz, s->mesh_hz / s->gs.spec.pinion.teeth, &s->an_test);
    if (rc == GR_OK)
        rc = gr_compare(&s->rec_sim, gr_analysis_get(s->an_sim), &s->rec_test,
                        gr_analysis_get(s->an_test), &s->cmp);
    return rc;
}

static void
setup_slug(const setup *s, char *out, size_t n)
{
    char design[32];
    size_t i = 0;
    for (; s->gs.name[i] && i + 1 < sizeof design; i++)
        design[i] = (s->gs.name[i] >= 'A' && s->gs.name[i] <= 'Z') ? (char)(s->gs.name[i] + 32)
                                                                   : s->gs.name[i];
    design[i] = '\0';
    snprintf(out, n, "%.31s-%.31s", design, s->condition);
}

static void
channel_json(gr_json *o, const gr_recording *rec, const gr_analysis_result *a, size_t ch)
{
    const gr_harmonics *h = &a->raw[ch];
    gr_json_add_string(o, "name", rec->ch[ch].name);
    gr_json_add_string(o, "location", rec->ch[ch].location);
    gr_json_add_string(o, "direction", rec->ch[ch].direction);
    gr_json_add_string(o, "unit", gr_accel_unit_name(rec->ch[ch].unit));
    gr_json_add_number(o, "rms", a->rms_raw[ch]);
    gr_json_add_number(o, "band_rms", h->band_rms);
    gr_json_add_number(o, "share_1x_2x", h->share_1x_2x);
    gr_json_add_string(o, "dominant",
                       h->dominant == 1   ? "1x"
                       : h->dominant == 2 ? "2x"
                                          : "unknown");
    gr_json *hs = gr_json_add_array(o, "harmonics");
    for (size_t k = 0; k < h->n; k++) {
        gr_json *e = gr_json_add_object(hs, NULL);
        gr_json_add_int(e, "order", h->h[k].order);
        gr_json_add_number(e, "freq_hz", h->h[k].found ? h->h[k].freq_hz : NAN);
        gr_json_add_number(e, "amp_peak", h->h[k].found ? h->h[k].amp_peak : NAN);
    }
}

static void
source_json(gr_json *o, const gr_recording *rec, const gr_analysis *an, const char *tmp,
            const char *dest)
{
    const gr_analysis_result *a = gr_analysis_get(an);
    /* A recording made in the temporary folder is named where it will be once the report
     * is in place: the temporary name is random, and would make summary.json differ from
     * run to run (and name a folder that no longer exists). */
    size_t nt = strlen(tmp);
    char where[GR_REC_PATH_MAX + 2048];
    if (strncmp(rec->sidecar, tmp, nt) == 0 && rec->sidecar[nt] == '/')
        snprintf(where, sizeof where, "%s%s", dest, rec->sidecar + nt);
    else
        snprintf(where, sizeof where, "%s", rec->sidecar);
    gr_json_add_string(o, "recording", where);
    gr_json_add_string(o, "provenance",
                       rec->provenance == GR_PROVENANCE_SYNTHETIC ? "synthetic" : "measured");
    gr_json_add_string(o, "source", rec->source);
    gr_json_add_number(o, "fs_hz", a->fs_hz);
    gr_json_add_number(o, "df_hz", a->df_hz);
    gr_json_add_int(o, "averages", (long)a->averages);
    gr_json *chs = gr_json_add_array(o, "channels");
    for (size_t c = 0; c < rec->nch; c++)
        channel_json(gr_json_add_object(chs, NULL), rec, a, c);
}

/* The spectra of the matched channels of a setup, simulation and test, as one CSV. */
static int
write_spectra(const char *dir, const setup *s, const char *slug)
{
    const gr_analysis_result *a = gr_analysis_get(s->an_sim), *b = gr_analysis_get(s->an_test);
    size_t n = a->lines + 1 < b->lines + 1 ? a->lines + 1 : b->lines + 1;
    double *sa = malloc(n * GR_REC_MAX_CHANNELS * sizeof *sa);
    double *sb = malloc(n * GR_REC_MAX_CHANNELS * sizeof *sb);
    int rc = sa && sb ? GR_OK : gr_error(GR_ENOMEM, "out of memory: '%s'", slug);
    for (size_t i = 0; i < s->cmp.n && rc == GR_OK; i++) {
        rc = gr_analysis_spectrum(s->an_sim, s->cmp.ch[i].ch_a, false, GR_SPEC_AMP_PEAK,
                                  sa + i * n, n);
        if (rc == GR_OK)
            rc = gr_analysis_spectrum(s->an_test, s->cmp.ch[i].ch_b, false, GR_SPEC_AMP_PEAK,
                                      sb + i * n, n);
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/spectra-%s.csv", dir, slug);
    gr_outfile *f = rc == GR_OK ? gr_outfile_open(path) : NULL;
    if (rc == GR_OK && !f)
        rc = GR_EIO;
    if (rc == GR_OK) {
        FILE *fp = gr_outfile_stream(f);
        fprintf(fp, "freq_hz");
        for (size_t i = 0; i < s->cmp.n; i++)
            fprintf(fp, ",sim_%s_%s_amp_peak_m_s2,test_%s_%s_amp_peak_m_s2", s->cmp.ch[i].location,
                    s->cmp.ch[i].direction, s->cmp.ch[i].location, s->cmp.ch[i].direction);
        fputc('\n', fp);
        for (size_t k = 0; k < n; k++) {
            fprintf(fp, "%.6f", (double)k * a->df_hz);
            for (size_t i = 0; i < s->cmp.n; i++)
                fprintf(fp, ",%.9g,%.9g", sa[i * n + k], sb[i * n + k]);
            fputc('\n', fp);
        }
        rc = gr_outfile_commit(f);
    }
    /* One figure per matched channel: both spectra, 1x and 2x marked. */
    double *freq = malloc(n * sizeof *freq);
    if (rc == GR_OK && !freq)
        rc = gr_error(GR_ENOMEM, "out of memory: '%s'", slug);
    for (size_t k = 0; rc == GR_OK && k < n; k++)
        freq[k] = (double)k * a->df_hz;
    for (size_t i = 0; i < s->cmp.n && rc == GR_OK; i++) {
        for (size_t k = 0; k < n; k++) { /* a floor for the log axis, far below the lines */
            sa[i * n + k] = fmax(sa[i * n + k], 1e-6);
            sb[i * n + k] = fmax(sb[i * n + k], 1e-6);
        }
        gr_plot_series ser[2] = {{freq, sa + i * n, n, "simulation", false},
                                 {freq, sb + i * n, n, "test", false}};
        double vl[2] = {s->mesh_hz, 2 * s->mesh_hz};
        const char *vlab[2] = {"1x", "2x"};
        char title[400], png[4096], svg[4096];
        snprintf(title, sizeof title, "%s: %s %s", s->label, s->cmp.ch[i].location,
                 s->cmp.ch[i].direction);
        gr_plot_cfg c = {.title = title, .xlabel = "frequency [Hz]",
                         .ylabel = "acceleration, peak [m/s#u2#d]",
                         .note = s->rec_test.provenance == GR_PROVENANCE_SYNTHETIC
                                     ? "test: SYNTHETIC STAND-IN (rigdata, make rigdata)" : NULL,
                         .xmin = 0, .xmax = 1600, .ymin = 1e-5, .ymax = NAN, .logy = true,
                         .vlines = vl, .vlabels = vlab, .nvlines = 2};
        snprintf(png, sizeof png, "%s/spectrum-%s-%zu.png", dir, slug, i);
        snprintf(svg, sizeof svg, "%s/spectrum-%s-%zu.svg", dir, slug, i);
        rc = gr_plot_lines(png, svg, &c, ser, 2);
    }
    free(freq);
    free(sa);
    free(sb);
    return rc;
}

/* Read the first n frames of channel ch of a recording. */
static int
read_channel(const gr_recording *rec, size_t ch, double *out, size_t n)
{
    gr_rec_reader *r = gr_rec_reader_open(rec);
    if (!r)
        return GR_EIO;
    double frames[1024 * GR_REC_MAX_CHANNELS];
    size_t got = 0, total = 0;
    int rc = GR_OK;
    while (total < n && (rc = gr_rec_reader_read(r, frames, 1024, &got)) == GR_OK && got > 0)
        for (size_t i = 0; i < got && total < n; i++)
            out[total++] = frames[i * rec->nch + ch];
    gr_rec_reader_close(r);
    if (rc == GR_OK && total < n)
        rc = gr_error(GR_EFORMAT, "recording shorter than %zu frames: '%s'", n, rec->sidecar);
    return rc;
}

/* Time signals of the output bearing cover, y (Figs. 29-32): test raw and wavelet-denoised,
 * and the simulation, over the first 0.1 s. */
static int
time_figure(const char *dir, const setup *s, const char *slug, bool *made)
{
    *made = false;
    size_t ca = (size_t)-1, cb = 0;
    for (size_t i = 0; i < s->cmp.n; i++)
        if (!strcmp(s->cmp.ch[i].location, "output-bearing-cover") &&
            !strcmp(s->cmp.ch[i].direction, "y")) {
            ca = s->cmp.ch[i].ch_a;
            cb = s->cmp.ch[i].ch_b;
        }
    if (ca == (size_t)-1)
        return GR_OK;
    size_t n = 8192, show = 410; /* 0.1 s at 4096 Hz */
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z);
    double *t = malloc(show * sizeof *t);
    int rc = x && y && z && t ? GR_OK : gr_error(GR_ENOMEM, "out of memory: '%s'", slug);
    if (rc == GR_OK)
        rc = read_channel(&s->rec_test, cb, x, n);
    if (rc == GR_OK)
        rc = read_channel(&s->rec_sim, ca, z, n);
    gr_denoise_cfg dc = GR_DENOISE_DEFAULTS;
    gr_denoise_info info;
    if (rc == GR_OK)
        rc = gr_denoise(&dc, x, n, y, &info);
    for (size_t i = 0; rc == GR_OK && i < show; i++)
        t[i] = (double)i / s->rec_test.fs_hz;
    if (rc == GR_OK) {
        gr_plot_series ser[3] = {{t, x, show, "test, raw", false},
                                 {t, y, show, "test, wavelet-denoised", false},
                                 {t, z, show, "simulation", false}};
        char title[400], png[4096], svg[4096];
        snprintf(title, sizeof title, "%s: output bearing cover y, time signal", s->label);
        gr_plot_cfg c = {.title = title, .xlabel = "time [s]", .ylabel = "acceleration [m/s#u2#d]",
                         .note = s->rec_test.provenance == GR_PROVENANCE_SYNTHETIC
                                     ? "test: SYNTHETIC STAND-IN" : NULL,
                         .xmin = NAN, .xmax = NAN, .ymin = NAN, .ymax = NAN};
        snprintf(png, sizeof png, "%s/time-%s.png", dir, slug);
        snprintf(svg, sizeof svg, "%s/time-%s.svg", dir, slug);
        rc = gr_plot_lines(png, svg, &c, ser, 3);
        *made = rc == GR_OK;
    }
    free(x);
    free(y);
    free(z);
    free(t);
    return rc;
}

static void
html_head(FILE *f, const session *ss)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>", f);
    if (ss->synthetic)
        fputs("SYNTHETIC STAND-IN: ", f);
    gr_html_text(f, ss->title);
    fputs("</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
          "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
          "text-align:right}th{background:#eee}td.l,th.l{text-align:left}img{max-width:100%}"
          ".warn{background:#fff3cd;border:1px solid #e0c060;padding:0.6em}"
          ".ok{color:#176317}.bad{color:#a0101a;font-weight:bold}</style></head><body>\n<h1>", f);
    if (ss->synthetic)
        fputs("SYNTHETIC STAND-IN: ", f);
    gr_html_text(f, ss->title);
    fputs("</h1>\n", f);
}

static int
write_html(const char *dir, const session *ss, const char *command, const gr_claim_result *cr,
           size_t ncr, const bool *has_time)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/index.html", dir);
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    int rc = GR_OK;
    html_head(f, ss);
    if (ss->synthetic)
        fputs("<p class=\"warn\">The test recordings of this report are <b>synthetic "
              "stand-ins</b> (provenance = synthetic): simulations passed through a stated "
              "measurement chain (docs/rigdata.md), not measurements of the CL-100 rig. Put real "
              "recordings in rigdata/ to compare with the rig.</p>\n", f);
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
    fputs("</table>\n<p>Spectra: Hann window, 4096 Hz, 8192 points, 3200 lines (0-1600 Hz, "
          "0.5 Hz), amplitude-corrected peak values. Ratios are simulation / test, differences "
          "20 log10(simulation / test) in dB.</p>\n", f);
    for (size_t i = 0; i < ss->n && rc == GR_OK; i++) {
        const setup *s = &ss->s[i];
        char slug[96];
        setup_slug(s, slug, sizeof slug);
        fputs("<h2>", f);
        gr_html_text(f, s->label);
        fprintf(f, "</h2>\n<p>mesh frequency %.4f Hz</p>\n<table><tr><th class=l>channel</th>"
                   "<th>band RMS sim</th><th>band RMS test</th><th>dB</th>", s->mesh_hz);
        for (int k = 1; k <= 5; k++)
            fprintf(f, "<th>%dx sim</th><th>%dx test</th><th>ratio</th><th>dB</th>", k, k);
        fputs("<th>dominant sim / test</th></tr>\n", f);
        for (size_t c = 0; c < s->cmp.n; c++) {
            const gr_compare_channel *cc = &s->cmp.ch[c];
            fprintf(f, "<tr><td class=l>%s %s</td><td>%.4g</td><td>%.4g</td><td>%+.2f</td>",
                    cc->location, cc->direction, cc->band_rms_a, cc->band_rms_b, cc->band_rms_db);
            for (int k = 0; k < 5; k++) {
                bool in = k < cc->orders;
                fprintf(f, "<td>%.4g</td><td>%.4g</td><td>%.3f</td><td>%+.2f</td>",
                        in ? cc->amp_a[k] : NAN, in ? cc->amp_b[k] : NAN, in ? cc->ratio[k] : NAN,
                        in ? cc->diff_db[k] : NAN);
            }
            /* 0: neither line stands above its noise floor (analysis.h). */
            static const char *const dom[] = {"unknown", "1x", "2x"};
            fprintf(f, "<td>%s / %s</td></tr>\n", dom[cc->dominant_a == 1 || cc->dominant_a == 2
                                                           ? cc->dominant_a : 0],
                    dom[cc->dominant_b == 1 || cc->dominant_b == 2 ? cc->dominant_b : 0]);
        }
        fputs("</table><p>Amplitudes in m/s&sup2; (peak); band RMS over 0-1600 Hz.</p>\n", f);
        for (size_t w = 0; w < s->cmp.nwarnings; w++) { /* converted units, bands that differ */
            fputs("<p class=warn>", f);
            gr_html_text(f, s->cmp.warnings[w]);
            fputs("</p>\n", f);
        }
        for (size_t c = 0; c < s->cmp.n && rc == GR_OK; c++) {
            snprintf(path, sizeof path, "%s/spectrum-%s-%zu.png", dir, slug, c);
            rc = gr_html_image(f, path, "spectrum, simulation and test");
            fputs("\n", f);
        }
        if (rc == GR_OK && has_time[i]) {
            snprintf(path, sizeof path, "%s/time-%s.png", dir, slug);
            rc = gr_html_image(f, path, "time signal, raw and wavelet-denoised");
            fputs("<p>Wavelet denoising as the paper prescribes it (universal threshold, noise "
                  "level from the finest level's median absolute deviation) takes the 3x-4x mesh "
                  "lines of 1125-1500 Hz, which fall in that finest level (1024-2048 Hz), for "
                  "noise; where they dominate it removes most of the signal. The raw signal is "
                  "the one compared (docs/signal.md).</p>\n", f);
        }
        fprintf(f, "\n<p>Spectra as numbers: <a href=\"spectra-%s.csv\">spectra-%s.csv</a></p>\n",
                slug, slug);
    }
    if (rc == GR_OK) {
        fputs("<h2>GMBP against OSG: 1x and 2x mesh lines, output bearing cover y</h2>\n", f);
        snprintf(path, sizeof path, "%s/bars.png", dir);
        if (access(path, R_OK) == 0)
            rc = gr_html_image(f, path, "1x and 2x amplitudes of each setup");
    }
    if (rc == GR_OK && ss->sw)
        sweeps_html(f, dir, ss->sw, &rc);
    for (size_t i = 0; i < ss->nex && rc == GR_OK; i++) {
        const example *e = &ss->ex[i];
        fputs("\n<h2>A measured example from another rig: ", f);
        gr_html_text(f, e->label);
        fputs("</h2>\n<p>Source: ", f);
        gr_html_text(f, e->rec.source);
        fputs(" (provenance = measured; see the ATTRIBUTION.md beside the recording). Not a "
              "CL-100 recording: it shows what a real gearbox spectrum looks like beside the "
              "stand-ins.", f);
        if (e->rec.fs_hz == 1.0)
            fputs(" Its sampling rate is undocumented: frequencies are in cycles per sample, and "
                  "the tooth count and speed are inferred from the spectrum.", f);
        fprintf(f, "</p>\n<table><tr><th class=l>channel</th>");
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
        fputs("</table>\n", f);
        snprintf(path, sizeof path, "%s/example-%zu.png", dir, i);
        rc = gr_html_image(f, path, "spectrum of the measured example");
    }
    fputs("\n<h2>Claims of the paper</h2>\n<table><tr><th class=l>claim</th><th class=l>"
          "statement</th><th class=l>source</th><th class=l>setup</th><th class=l>values</th>"
          "<th class=l>verdict</th><th class=l>expected</th><th class=l>note</th></tr>\n", f);
    for (size_t i = 0; i < ncr; i++) {
        const gr_claim_result *r = &cr[i];
        fprintf(f, "<tr><td class=l>%s</td><td class=l>", r->claim->id);
        gr_html_text(f, r->claim->statement);
        fprintf(f, "</td><td class=l>%s</td><td class=l>%s</td><td class=l>",
                gr_claim_source_name(r->source), r->setup);
        for (size_t k = 0; k < r->nvalues; k++)
            fprintf(f, "%s %.4g<br>", r->value_names[k], r->values[k]);
        fprintf(f, "</td><td class=\"l %s\">%s</td><td class=l>%s</td><td class=l>",
                r->verdict == r->expect ? "ok" : "bad", gr_claim_verdict_name(r->verdict),
                gr_claim_verdict_name(r->expect));
        gr_html_text(f, r->claim->note);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n<p>All the numbers: <a href=\"summary.json\">summary.json</a>.</p>\n"
          "</body></html>\n", f);
    if (rc != GR_OK) {
        gr_outfile_abort(o);
        return rc;
    }
    return gr_outfile_commit(o);
}

static int
bars_figure(const char *dir, const session *ss)
{
    /* Per setup, the output bearing cover y: 1x and 2x of simulation and test. */
    const char *cats[MAX_SETUPS];
    char labels[MAX_SETUPS][96];
    double v[4 * MAX_SETUPS];
    size_t nc = 0;
    for (size_t i = 0; i < ss->n; i++) {
        const setup *s = &ss->s[i];
        for (size_t c = 0; c < s->cmp.n; c++) {
            const gr_compare_channel *cc = &s->cmp.ch[c];
            if (strcmp(cc->location, "output-bearing-cover") || strcmp(cc->direction, "y")
                || cc->orders < 2)
                continue;
            setup_slug(s, labels[nc], sizeof labels[nc]);
            cats[nc] = labels[nc];
            v[0 * ss->n + nc] = fmax(cc->amp_a[0], 0.0);
            v[1 * ss->n + nc] = fmax(cc->amp_a[1], 0.0);
            v[2 * ss->n + nc] = fmax(cc->amp_b[0], 0.0);
            v[3 * ss->n + nc] = fmax(cc->amp_b[1], 0.0);
            nc++;
        }
    }
    if (nc == 0)
        return GR_OK;
    /* Compact the groups to nc categories each. */
    double w[4 * MAX_SETUPS];
    for (size_t g = 0; g < 4; g++)
        for (size_t k = 0; k < nc; k++)
            w[g * nc + k] = isnan(v[g * ss->n + k]) ? 0.0 : v[g * ss->n + k];
    const char *groups[4] = {"1x simulation", "2x simulation", "1x test", "2x test"};
    char png[4096], svg[4096];
    snprintf(png, sizeof png, "%s/bars.png", dir);
    snprintf(svg, sizeof svg, "%s/bars.svg", dir);
    gr_plot_cfg c = {.title = "mesh lines on the output bearing cover, y",
                     .ylabel = "acceleration, peak [m/s#u2#d]",
                     .note = ss->synthetic ? "test: SYNTHETIC STAND-IN" : NULL,
                     .xmin = NAN, .xmax = NAN, .ymin = NAN, .ymax = NAN};
    return gr_plot_bars(png, svg, &c, cats, nc, groups, 4, w);
}

/* Everything the session names, loaded and checked before the first simulation, so that a
 * missing or wrong file is refused at once with the session file and line (a full session
 * takes minutes). Two setups of one design and condition are refused: their outputs
 * (spectra CSV, sim/ recordings, figures) are named design-condition and would overwrite
 * each other, and the claims would read only the first. */
static int
prepare_session(session *ss, const char *path, gr_claims *claims)
{
    int rc = GR_OK;
    for (size_t i = 0; i < ss->n && rc == GR_OK; i++)
        rc = prepare_setup(&ss->s[i], path);
    for (size_t i = 0; i < ss->n && rc == GR_OK; i++) {
        char a[96], b[96];
        setup_slug(&ss->s[i], a, sizeof a);
        for (size_t k = 0; k < i && rc == GR_OK; k++) {
            setup_slug(&ss->s[k], b, sizeof b);
            if (strcmp(a, b) == 0)
                rc = gr_error(GR_EINVAL, "%s:%d: [%s] repeats the design and condition of [%s] "
                              "(their outputs would both be named %s): '%s'", path,
                              ss->s[i].condition_line, ss->s[i].section, ss->s[k].section, a,
                              ss->s[i].label);
        }
    }
    for (size_t i = 0; i < ss->nex && rc == GR_OK; i++) {
        example *e = &ss->ex[i];
        rc = check_input(path, e->line, "example recording's sidecar", e->path);
        if (rc == GR_OK && (rc = gr_recording_open(e->path, &e->rec)) != GR_OK)
            gr_error_prefix(rc, "%s:%d", path, e->line);
    }
    if (rc == GR_OK && ss->claims[0]) {
        rc = check_input(path, ss->claims_line, "claims file", ss->claims);
        if (rc == GR_OK && (rc = gr_claims_load(ss->claims, claims)) != GR_OK)
            gr_error_prefix(rc, "%s:%d", path, ss->claims_line);
    }
    if (rc == GR_OK && ss->sweeps_path[0]) {
        rc = check_input(path, ss->sweeps_line, "sweeps file", ss->sweeps_path);
        if (rc == GR_OK && !(ss->sw = calloc(1, sizeof *ss->sw)))
            rc = gr_error(GR_ENOMEM, "out of memory: '%s'", ss->sweeps_path);
        if (rc == GR_OK && (rc = load_sweeps(ss->sweeps_path, ss->sw)) != GR_OK)
            gr_error_prefix(rc, "%s:%d", path, ss->sweeps_line);
        for (size_t k = 0; rc == GR_OK && k < ss->sw->ndesigns; k++)
            rc = check_input(ss->sweeps_path, ss->sw->gear_line[k], "gear config",
                             ss->sw->gear[k]);
    }
    return rc;
}

/* The inputs of the session, in the order a refusal names the first in a folder. */
static size_t
session_inputs(const session *ss, const char *session_path, const char **in, size_t max)
{
    size_t n = 0;
#define ADD(p)                                                                              \
    do {                                                                                    \
        if (n < max)                                                                        \
            in[n++] = (p);                                                                  \
    } while (0)
    if (strcmp(session_path, "-") != 0)
        ADD(session_path);
    for (size_t i = 0; i < ss->n; i++) {
        ADD(ss->s[i].gear);
        ADD(ss->s[i].test);
        ADD(ss->s[i].rec_test.path);
    }
    for (size_t i = 0; i < ss->nex; i++) {
        ADD(ss->ex[i].path);
        ADD(ss->ex[i].rec.path);
    }
    if (ss->claims[0])
        ADD(ss->claims);
    if (ss->sw) {
        ADD(ss->sweeps_path);
        for (size_t k = 0; k < ss->sw->ndesigns; k++)
            ADD(ss->sw->gear[k]);
    }
#undef ADD
    return n;
}

/* The destination may be replaced only when it is absent, empty, or a previous report that
 * holds no input of the session: the move into place removes the old folder whole. */
static int
check_dest(const session *ss, const char *session_path, const char *dest)
{
    const char *in[1 + 3 * MAX_SETUPS + 2 * MAX_EXAMPLES + 2 + MAX_DESIGNS];
    size_t n = session_inputs(ss, session_path, in, sizeof in / sizeof in[0]);
    return gr_replace_check(dest, in, n);
}

/* Append word to the command line cmd (n bytes), single-quoted when the shell would split
 * or expand it, so that the recorded command can be pasted back. */
static void
append_word(char *cmd, size_t n, const char *word)
{
    static const char plain[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                "0123456789_./=:,+@%-";
    size_t len = strlen(cmd);
    bool quote = *word == '\0';
    for (const char *p = word; *p && !quote; p++)
        quote = !strchr(plain, *p);
    if (len && len + 1 < n)
        cmd[len++] = ' ';
    if (quote && len + 1 < n)
        cmd[len++] = '\'';
    for (const char *p = word; *p && len + 4 < n; p++) {
        if (quote && *p == '\'') { /* ' ends the quote, \' is a quote, ' opens again */
            memcpy(cmd + len, "'\\''", 4);
            len += 4;
        } else {
            cmd[len++] = *p;
        }
    }
    if (quote && len + 1 < n)
        cmd[len++] = '\'';
    cmd[len < n ? len : n - 1] = '\0';
}

static int
usage(int status)
{
    if (status != CLI_EXIT_OK)
        return cli_usage_error("report", "expected at most one SESSION file");
    printf("usage: gearrig report [SESSION.ini] [-o DIR] [--json]\n\n"
           "Simulate every setup of the session (default configs/cl100.ini here, else in\n"
           "the data dir: `gearrig --help`), analyse its simulated and its test recording\n"
           "alike, compare them, and write DIR (default reports/<session name>, reports/\n"
           "made when absent): index.html with every figure embedded, summary.json,\n"
           "spectra-*.csv and the figures as PNG and SVG. The session's claims are checked\n"
           "and listed at the end. DIR is replaced only when the new report is complete,\n"
           "and only when it is absent or a previous report (its summary.json written by\n"
           "gearrig) that holds none of the session's inputs; anything else is refused.\n\n"
           "  -o, --output DIR   where the report goes\n"
           "  --json             print summary.json on stdout as well\n");
    return CLI_EXIT_OK;
}

int
cmd_report(int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'}, {"json", no_argument, NULL, 'j'},
        {"help", no_argument, NULL, 'h'},         {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    const char *out = NULL, *path = "configs/cl100.ini";
    bool json = false;
    int ch;
    optind = 1;
    opterr = 0;
    while ((ch = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
        switch (ch) {
        case 'o': out = optarg; break;
        case 'j': json = true; break;
        case 'h': return usage(CLI_EXIT_OK);
        case 'V': return cli_version();
        case ':': return cli_usage_error("report", "option needs a value: '%s'", argv[optind - 1]);
        default:  return cli_usage_error("report", "unknown option: '%s'", argv[optind - 1]);
        }
    }
    if (argc - optind > 1)
        return usage(CLI_EXIT_USAGE);
    char found[4096];
    bool in_datadir = false;
    if (argc - optind == 1)
        path = argv[optind];
    else if (gr_datadir_find(path, found, sizeof found, &in_datadir) != GR_OK)
        return cli_fail();
    else /* the default: say which one (datadir.h) */
        fprintf(stderr, "gearrig report: session %s: '%s'\n",
                in_datadir ? "of the data dir" : "of the current folder", path = found);
    session *ss = calloc(1, sizeof *ss);
    if (!ss) {
        gr_error(GR_ENOMEM, "out of memory: '%s'", "report");
        return cli_fail();
    }
    gr_claims *claims = calloc(1, sizeof *claims);
    gr_claim_result *cr = calloc(4 * GR_MAX_CLAIMS * 8, sizeof *cr);
    size_t ncr = 0;
    int rc = claims && cr ? load_session(path, ss) : gr_error(GR_ENOMEM, "out of memory: '%s'",
                                                              "claims");
    if (rc == GR_OK)
        rc = prepare_session(ss, path, claims);
    char dest[2048], tmp[2100], simdir[2200], command[8192] = "";
    if (rc == GR_OK) {
        int len = out ? snprintf(dest, sizeof dest, "%s", out)
                      : snprintf(dest, sizeof dest, "reports/%s", ss->name);
        if (len < 0 || (size_t)len >= sizeof dest)
            rc = gr_error(GR_EINVAL, "the report folder's name is too long: '%s'", dest);
        /* "out/" is "out": rename() would otherwise be asked to move out/ into itself. */
        for (size_t n = strlen(dest); n > 1 && dest[n - 1] == '/'; n--)
            dest[n - 1] = '\0';
    }
    if (rc == GR_OK)
        rc = check_dest(ss, path, dest);
    /* The default destination's folder, reports/, is made where there is none. */
    if (rc == GR_OK && !out && mkdir("reports", 0777) != 0 && errno != EEXIST)
        rc = gr_error(GR_EIO, "cannot create the reports folder (%s): '%s'", strerror(errno),
                      "reports");
    if (rc == GR_OK) {
        rc = gr_replace_begin(dest, tmp, sizeof tmp);
        append_word(command, sizeof command, "gearrig");
        append_word(command, sizeof command, "report");
        append_word(command, sizeof command, path);
        if (out) {
            append_word(command, sizeof command, "-o");
            append_word(command, sizeof command, out);
        }
    }
    bool made_tmp = rc == GR_OK;
    if (rc == GR_OK) {
        snprintf(simdir, sizeof simdir, "%s/sim", tmp);
        if (mkdir(simdir, 0777) != 0)
            rc = gr_error(GR_EIO, "cannot create (%s): '%s/sim'", strerror(errno), dest);
    }
    bool has_time[MAX_SETUPS] = {false};
    for (size_t i = 0; i < ss->n && rc == GR_OK; i++) {
        setup *s = &ss->s[i];
        rc = run_setup(s, simdir);
        if (rc != GR_OK) {
            gr_error_prefix(rc, "%s [%s]", path, s->label);
            break;
        }
        ss->synthetic = ss->synthetic || s->rec_test.provenance == GR_PROVENANCE_SYNTHETIC;
        char slug[96];
        setup_slug(s, slug, sizeof slug);
        rc = write_spectra(tmp, s, slug);
        if (rc == GR_OK)
            rc = time_figure(tmp, s, slug, &has_time[i]);
    }
    for (size_t i = 0; i < ss->nex && rc == GR_OK; i++)
        if ((rc = run_example(&ss->ex[i], tmp, i)) != GR_OK)
            gr_error_prefix(rc, "%s [%s]", path, ss->ex[i].label);
    if (rc == GR_OK && ss->sw && (rc = run_sweeps(ss, tmp)) != GR_OK)
        gr_error_prefix(rc, "%s", ss->sweeps_path);
    if (rc == GR_OK)
        rc = bars_figure(tmp, ss);
    /* summary.json */
    gr_json *root = gr_json_object();
    if (rc == GR_OK) {
        char title[300];
        snprintf(title, sizeof title, "%s%s", ss->synthetic ? "SYNTHETIC STAND-IN: " : "",
                 ss->title);
        gr_json_add_string(root, "title", title);
        gr_json_add_bool(root, "synthetic", ss->synthetic);
        gr_json_add_string(root, "generated_by", "gearrig " GR_VERSION);
        gr_json_add_string(root, "command", command);
        gr_json_add_string(root, "session", path);
        gr_json *setups = gr_json_add_array(root, "setups");
        for (size_t i = 0; i < ss->n; i++) {
            const setup *s = &ss->s[i];
            gr_json *o = gr_json_add_object(setups, NULL);
            char slug[96];
            setup_slug(s, slug, sizeof slug);
            gr_json_add_string(o, "name", slug);
            gr_json_add_string(o, "label", s->label);
            gr_json_add_string(o, "design", s->gs.name);
            gr_json_add_string(o, "condition", s->condition);
            gr_json_add_string(o, "config", s->gear);
            gr_json_add_string(o, "config_fnv1a64", s->hash);
            gr_json_add_number(o, "mesh_freq_hz", s->mesh_hz);
            source_json(gr_json_add_object(o, "simulation"), &s->rec_sim, s->an_sim, tmp, dest);
            source_json(gr_json_add_object(o, "test"), &s->rec_test, s->an_test, tmp, dest);
            gr_json *cmp = gr_json_add_array(o, "comparison");
            for (size_t c = 0; c < s->cmp.n; c++) {
                const gr_compare_channel *cc = &s->cmp.ch[c];
                gr_json *e = gr_json_add_object(cmp, NULL);
                gr_json_add_string(e, "location", cc->location);
                gr_json_add_string(e, "direction", cc->direction);
                gr_json_add_number(e, "band_rms_diff_db", cc->band_rms_db);
                gr_json_add_numbers(e, "harmonics_ratio", cc->ratio, (size_t)cc->orders);
                gr_json_add_numbers(e, "harmonics_diff_db", cc->diff_db, (size_t)cc->orders);
            }
        }
        if (ss->sw)
            sweeps_json(gr_json_add_array(root, "sweeps"), ss->sw);
        gr_json *exs = gr_json_add_array(root, "examples");
        for (size_t i = 0; i < ss->nex; i++) {
            const example *e = &ss->ex[i];
            gr_json *o = gr_json_add_object(exs, NULL);
            gr_json_add_string(o, "label", e->label);
            gr_json_add_string(o, "recording", e->rec.sidecar);
            gr_json_add_string(o, "provenance", e->rec.provenance ? "synthetic" : "measured");
            gr_json_add_string(o, "source", e->rec.source);
            gr_json_add_number(o, "fs_hz", e->rec.fs_hz);
            gr_json_add_int(o, "nfft", (long)e->nfft);
            gr_json_add_number(o, "mesh_freq", e->mesh);
            gr_json_add_number(o, "shaft_freq", e->shaft);
            gr_json *chs = gr_json_add_array(o, "channels");
            for (size_t c = 0; c < e->rec.nch; c++) {
                gr_json *cj = gr_json_add_object(chs, NULL);
                gr_json_add_string(cj, "name", e->rec.ch[c].name);
                gr_json_add_string(cj, "unit", gr_accel_unit_name(e->rec.ch[c].unit));
                gr_json *hs = gr_json_add_array(cj, "harmonics");
                for (size_t k = 0; k < e->h[c].n; k++) {
                    gr_json *h = gr_json_add_object(hs, NULL);
                    gr_json_add_int(h, "order", e->h[c].h[k].order);
                    gr_json_add_number(h, "freq", e->h[c].h[k].found ? e->h[c].h[k].freq_hz : NAN);
                    gr_json_add_number(h, "amp_peak",
                                       e->h[c].h[k].found ? e->h[c].h[k].amp_peak : NAN);
                }
            }
        }
        if (ss->claims[0]) { /* loaded by prepare_session */
            ncr = gr_claims_evaluate(claims, root, cr, 4 * GR_MAX_CLAIMS * 8);
            gr_claims_json(gr_json_add_array(root, "claims"), cr, ncr);
        }
    }
    if (rc == GR_OK) {
        char sp[2200];
        snprintf(sp, sizeof sp, "%s/summary.json", tmp);
        gr_outfile *f = gr_outfile_open(sp);
        rc = f ? gr_json_write(root, gr_outfile_stream(f)) : GR_EIO;
        if (f && rc == GR_OK)
            rc = gr_outfile_commit(f);
        else if (f)
            gr_outfile_abort(f);
    }
    if (rc == GR_OK)
        rc = write_html(tmp, ss, command, cr, ncr, has_time);
    /* Checked again: the folder may have changed in the minutes the report took. */
    if (rc == GR_OK)
        rc = check_dest(ss, path, dest);
    /* Into place, or the temporary folder removed. */
    if (rc == GR_OK)
        rc = gr_replace_commit(tmp, dest);
    else if (made_tmp)
        gr_replace_abort(tmp);
    if (rc == GR_OK && json)
        rc = gr_json_write(root, stdout);
    if (rc == GR_OK && !json) {
        printf("%s%s: %zu setups -> %s/index.html\n", ss->synthetic ? "SYNTHETIC STAND-IN: " : "",
               ss->title, ss->n, dest);
        size_t bad = 0;
        for (size_t i = 0; i < ncr; i++)
            bad += cr[i].verdict != cr[i].expect;
        printf("claims: %zu verdicts, %zu differ from their expectation (gearrig claims)\n", ncr,
               bad);
    }
    gr_json_free(root);
    free(claims);
    free(cr);
    for (size_t i = 0; i < ss->nex; i++)
        free(ss->ex[i].spec);
    if (ss->sw) {
        for (size_t i = 0; i < ss->sw->n; i++)
            for (size_t k = 0; k < ss->sw->ndesigns; k++)
                sweep_run_free(&ss->sw->sw[i].run[k]);
        free(ss->sw);
    }
    for (size_t i = 0; i < ss->n; i++) {
        gr_vsensor_run_free(&ss->s[i].sim);
        gr_analysis_free(ss->s[i].an_sim);
        gr_analysis_free(ss->s[i].an_test);
    }
    free(ss);
    return rc == GR_OK ? CLI_EXIT_OK : cli_fail();
}
