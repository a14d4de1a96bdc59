/* src/cli/cmd_orbit.c: `gearrig orbit`, one parameter value of a sweep looked at closely.
 *
 * After the transient, `periods` mesh periods of the steady motion of the dimensionless
 * model (gearsys.h), sampled `per-period` times a period: the time history of the DTE, its
 * phase portrait (DTE against its rate), the Poincare map (the state once per period) and
 * the spectrum of the DTE in mesh orders (Hann window, amplitude-corrected). CSV files and
 * PNG/SVG plots go to DIR; the paper reads each bifurcation diagram with these (Figs. 11-19).
 */
#include "cli.h"
#include "options.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/outfile.h"
#include "gearrig/plot.h"
#include "gearrig/spectrum.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct {
    const char *param, *dir;
    double value, omega; /* NaN: not given */
    long transient, periods, per;
    bool json, hold_torque;
} options;

static int usage(int status);

#define O(field) offsetof(options, field)
static const cli_option orbit_opts[] = {
    {.name = "param", .kind = CLI_STRING, .offset = O(param), .flags = CLI_HIDDEN},
    {.name = "value", .kind = CLI_REAL, .offset = O(value), .min = -HUGE_VAL, .max = HUGE_VAL,
     .flags = CLI_HIDDEN},
    {.name = "transient-periods", .kind = CLI_INT, .offset = O(transient), .min = 0, .max = 1e9,
     .label = "--transient-periods N", .help = "mesh periods discarded first (default 300)"},
    {.name = "omega", .kind = CLI_REAL, .offset = O(omega), .min = -HUGE_VAL, .max = HUGE_VAL,
     .label = "--omega W", .help = "Omega of the base point (not with --param speed)"},
    /* The record's Poincare samples are classified with the sweep's rules, which need every
     * point of the longest period looked for (16) twice (docs/sweeps.md). */
    {.name = "periods", .kind = CLI_INT, .offset = O(periods), .min = 2 * GR_PERIOD_MAX_DEFAULT,
     .max = 1e7, .label = "--periods N",
     .help = "mesh periods recorded, at least 32 (twice the longest\n"
             "period looked for; default 128)"},
    {.name = "per-period", .kind = CLI_INT, .offset = O(per), .min = 8, .max = 1e7,
     .label = "--per-period M", .help = "samples per mesh period (default 64)"},
    {.name = "output", .short_name = 'o', .kind = CLI_STRING, .offset = O(dir),
     .label = "-o, --output DIR", .help = "where the files go (default: the current folder)"},
    {.name = "constant-torque", .kind = CLI_FLAG, .offset = O(hold_torque),
     .help = "hold the [operating] torque instead of its power"},
    {.name = "json", .kind = CLI_FLAG, .offset = O(json),
     .help = "a summary on stdout as one JSON document"},
};
#undef O

_Static_assert(GR_PERIOD_MAX_DEFAULT == 16, "help text");

static const cli_command orbit_cmd = {"orbit", orbit_opts,
                                      sizeof orbit_opts / sizeof orbit_opts[0], usage};

static int
usage(int status)
{
    if (status != CLI_EXIT_OK)
        return cli_usage_error("orbit", "expected CONFIG, --param and --value");
    printf("usage: gearrig orbit CONFIG --param speed|backlash|damping|bearing-clearance\n"
           "                     --value V [--omega W] [--transient-periods N] [--periods N]\n"
           "                     [--per-period M] [-o DIR] [--json]\n\n"
           "The steady motion of the dimensionless gear model at one parameter value: time\n"
           "history, phase portrait, Poincare map and spectrum of the DTE (delta / b_c), as CSV\n"
           "(orbit.csv, poincare.csv, spectrum.csv) and plots (*.png, *.svg) in DIR.\n\n");
    cli_opts_help(&orbit_cmd, 23);
    return CLI_EXIT_OK;
}

typedef struct {
    size_t n;            /* samples */
    double *tau, *dte, *rate;
    double *poincare;    /* per period: dte, rate, then the states */
    size_t nper;
} orbit;

static void
orbit_free(orbit *o)
{
    free(o->tau);
    free(o->dte);
    free(o->rate);
    free(o->poincare);
}

#define PSTRIDE (2 + GR_DYN_NSTATE)

static int
run(gr_gearsys_model *m, long transient, long periods, long per, orbit *o)
{
    double y[GR_DYN_NSTATE];
    gr_gearsys_start(&m->g, y);
    double T = gr_system_period(&m->sys, &m->g);
    gr_flow *f = gr_flow_create(&m->sys, &m->g, 0.0, y);
    if (!f)
        return GR_ESOLVER;
    int rc = gr_flow_advance(f, (double)transient * T, y);
    o->n = (size_t)(periods * per);
    o->nper = (size_t)periods;
    o->tau = malloc(o->n * sizeof(double));
    o->dte = malloc(o->n * sizeof(double));
    o->rate = malloc(o->n * sizeof(double));
    o->poincare = malloc(o->nper * PSTRIDE * sizeof(double));
    if (rc == GR_OK && (!o->tau || !o->dte || !o->rate || !o->poincare))
        rc = gr_error(GR_ENOMEM, "out of memory for %zu samples: '%s'", o->n, "orbit");
    double t0 = (double)transient * T;
    for (size_t i = 0; i < o->n && rc == GR_OK; i++) {
        /* Sample i at t0 + i T / per, computed from i (never accumulated). */
        double tau = t0 + (double)i * T / (double)per;
        if (i > 0)
            rc = gr_flow_advance(f, tau, y);
        o->tau[i] = tau;
        o->dte[i] = gr_gearsys_dte(&m->g, tau, y, &o->rate[i]);
        if (i % (size_t)per == 0) {
            double *p = o->poincare + (i / (size_t)per) * PSTRIDE;
            p[0] = o->dte[i];
            p[1] = o->rate[i];
            memcpy(p + 2, y, sizeof y);
        }
    }
    gr_flow_destroy(f);
    return rc;
}

static int
write_csvs(const char *dir, const gr_gearsys_model *m, const orbit *o, const double *spec,
           size_t nbins, double d_order)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/orbit.csv", dir);
    gr_outfile *f = gr_outfile_open(path);
    if (!f)
        return GR_EIO;
    fprintf(gr_outfile_stream(f), "tau,dte_bar,dte_bar_rate\n");
    for (size_t i = 0; i < o->n; i++)
        fprintf(gr_outfile_stream(f), "%.17g,%.17g,%.17g\n", o->tau[i], o->dte[i], o->rate[i]);
    int rc = gr_outfile_commit(f);
    snprintf(path, sizeof path, "%s/poincare.csv", dir);
    if (rc == GR_OK && !(f = gr_outfile_open(path)))
        rc = GR_EIO;
    if (rc == GR_OK) {
        FILE *fp = gr_outfile_stream(f);
        fprintf(fp, "k,dte_bar,dte_bar_rate");
        for (size_t j = 0; j < GR_DYN_NSTATE; j++)
            fprintf(fp, ",%s", m->sys.state_names[j]);
        fputc('\n', fp);
        for (size_t k = 0; k < o->nper; k++) {
            fprintf(fp, "%zu", k);
            for (size_t j = 0; j < PSTRIDE; j++)
                fprintf(fp, ",%.17g", o->poincare[k * PSTRIDE + j]);
            fputc('\n', fp);
        }
        rc = gr_outfile_commit(f);
    }
    snprintf(path, sizeof path, "%s/spectrum.csv", dir);
    if (rc == GR_OK && !(f = gr_outfile_open(path)))
        rc = GR_EIO;
    if (rc == GR_OK) {
        fprintf(gr_outfile_stream(f), "mesh_order,dte_bar_amp_peak\n");
        for (size_t k = 0; k < nbins; k++)
            fprintf(gr_outfile_stream(f), "%.17g,%.17g\n", (double)k * d_order, spec[k]);
        rc = gr_outfile_commit(f);
    }
    return rc;
}

static int
plots(const char *dir, const char *title, const orbit *o, const double *order,
      const double *spec, size_t nbins)
{
    char png[4096], svg[4096];
    int rc = GR_OK;
    /* Time history: the last 8 periods at most. */
    size_t show = o->n < 8 * (o->n / o->nper) ? o->n : 8 * (o->n / o->nper);
    gr_plot_series hist = {o->tau + (o->n - show), o->dte + (o->n - show), show, "DTE", false};
    gr_plot_cfg c = {.title = title, .xlabel = "dimensionless time tau = w_n t",
                     .ylabel = "DTE delta / b_c", .xmin = NAN, .xmax = NAN, .ymin = NAN,
                     .ymax = NAN};
    snprintf(png, sizeof png, "%s/time.png", dir);
    snprintf(svg, sizeof svg, "%s/time.svg", dir);
    rc = gr_plot_lines(png, svg, &c, &hist, 1);
    gr_plot_series phase = {o->dte, o->rate, o->n, "trajectory", false};
    double *px = malloc(o->nper * sizeof *px), *py = malloc(o->nper * sizeof *py);
    if (!px || !py) {
        free(px);
        free(py);
        return gr_error(GR_ENOMEM, "out of memory: '%s'", "orbit");
    }
    for (size_t k = 0; k < o->nper; k++) {
        px[k] = o->poincare[k * PSTRIDE];
        py[k] = o->poincare[k * PSTRIDE + 1];
    }
    gr_plot_series pmap[2] = {phase, {px, py, o->nper, "Poincare points", true}};
    c.xlabel = "DTE delta / b_c";
    c.ylabel = "DTE rate d(delta / b_c) / d tau";
    snprintf(png, sizeof png, "%s/phase.png", dir);
    snprintf(svg, sizeof svg, "%s/phase.svg", dir);
    if (rc == GR_OK)
        rc = gr_plot_lines(png, svg, &c, pmap, 2);
    snprintf(png, sizeof png, "%s/poincare.png", dir);
    snprintf(svg, sizeof svg, "%s/poincare.svg", dir);
    if (rc == GR_OK && o->nper >= 2)
        rc = gr_plot_lines(png, svg, &c, pmap + 1, 1);
    free(px);
    free(py);
    double *sp = malloc(nbins * sizeof *sp);
    if (!sp)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", "orbit");
    for (size_t k = 0; k < nbins; k++)
        sp[k] = fmax(spec[k], 1e-12); /* a log axis: the floor is far below any line */
    gr_plot_series s = {order, sp, nbins, "DTE spectrum", false};
    c.xlabel = "frequency / mesh frequency";
    c.ylabel = "DTE amplitude, peak [b_c]";
    c.logy = true;
    c.xmax = 4.0;
    c.xmin = 0.0;
    snprintf(png, sizeof png, "%s/spectrum.png", dir);
    snprintf(svg, sizeof svg, "%s/spectrum.svg", dir);
    if (rc == GR_OK)
        rc = gr_plot_lines(png, svg, &c, &s, 1);
    free(sp);
    return rc;
}

int
cmd_orbit(int argc, char **argv)
{
    options opt = {.dir = ".", .value = NAN, .omega = NAN, .transient = 300, .periods = 128,
                   .per = 64};
    int first, bad = cli_opts_parse(&orbit_cmd, argc, argv, &opt, &first);
    if (bad != CLI_OPTS_GO)
        return bad;
    if (argc - first != 1 || !opt.param || isnan(opt.value))
        return usage(CLI_EXIT_USAGE);
    if (opt.periods * opt.per > 10000000L)
        return cli_usage_error("orbit", "--periods times --per-period must be at most 1e7 "
                               "samples: '%ld'", opt.per);
    const char *param = opt.param, *dir = opt.dir;
    double value = opt.value, omega = opt.omega;
    double transient = (double)opt.transient, periods = (double)opt.periods;
    double per = (double)opt.per;
    bool json = opt.json, hold_torque = opt.hold_torque;
    gr_gearsys_param which;
    if (gr_gearsys_param_parse(param, &which) != GR_OK)
        return cli_usage_error("orbit", "%s", gr_errmsg());
    if (which == GR_GEARSYS_SPEED && !isnan(omega))
        return cli_usage_error("orbit", "--omega sets the base speed; with --param speed, "
                               "--value is Omega: '%g'", omega);
    struct stat st;
    if (stat(dir, &st) != 0) {
        gr_error(GR_EIO, "output folder does not exist: '%s'", dir);
        return cli_fail();
    }
    if (!S_ISDIR(st.st_mode)) {
        gr_error(GR_EIO, "output is not a folder: '%s'", dir);
        return cli_fail();
    }
    gr_gearsys_model m;
    if (gr_gearsys_model_open(argv[first], which, NAN, !hold_torque, &m) != GR_OK)
        return cli_fail();
    if (!isnan(omega) && gr_gearsys_set(&m.g, GR_GEARSYS_SPEED, omega) != GR_OK) {
        gr_gearsys_model_close(&m);
        return cli_usage_error("orbit", "--omega: %s", gr_errmsg());
    }
    if (gr_gearsys_set(&m.g, which, value) != GR_OK) {
        gr_gearsys_model_close(&m);
        return cli_usage_error("orbit", "--value: %s", gr_errmsg());
    }
    int rc = GR_OK;
    orbit o = {0};
    if (rc == GR_OK)
        rc = run(&m, (long)transient, (long)periods, (long)per, &o);
    /* Spectrum of the DTE over the whole record: one block, Hann, amplitude-corrected. */
    double *spec = NULL, *order = NULL;
    size_t nbins = 0;
    double d_order = 1.0 / periods;
    if (rc == GR_OK) {
        gr_spectrum_cfg sc = {.fs_hz = per, .nfft = o.n, .overlap = 0.0};
        gr_spectrum *s = gr_spectrum_create(&sc); /* fs in samples per mesh period */
        if (!s)
            rc = GR_EINVAL;
        if (rc == GR_OK)
            rc = gr_spectrum_push(s, o.dte, o.n, 1);
        nbins = s ? gr_spectrum_bins(s) : 0;
        spec = malloc(nbins * sizeof *spec);
        order = malloc(nbins * sizeof *order);
        if (rc == GR_OK && (!spec || !order))
            rc = gr_error(GR_ENOMEM, "out of memory: '%s'", "orbit");
        if (rc == GR_OK)
            rc = gr_spectrum_result(s, GR_SPEC_AMP_PEAK, spec, nbins);
        for (size_t k = 0; rc == GR_OK && k < nbins; k++)
            order[k] = (double)k * d_order;
        gr_spectrum_destroy(s);
    }
    gr_poincare pts = {0};
    gr_class cls = {0};
    if (rc == GR_OK) {
        /* Classify the Poincare samples of the record with the sweep's rules. */
        pts.n = GR_DYN_NSTATE;
        pts.count = o.nper;
        pts.period = gr_system_period(&m.sys, &m.g);
        pts.t_first = o.tau[0];
        pts.pts = malloc(o.nper * GR_DYN_NSTATE * sizeof(double));
        pts.extent = calloc(GR_DYN_NSTATE, sizeof(double));
        pts.peak = calloc(GR_DYN_NSTATE, sizeof(double));
        if (!pts.pts || !pts.extent || !pts.peak)
            rc = gr_error(GR_ENOMEM, "out of memory: '%s'", "orbit");
        for (size_t k = 0; rc == GR_OK && k < o.nper; k++)
            memcpy(pts.pts + k * GR_DYN_NSTATE, o.poincare + k * PSTRIDE + 2,
                   GR_DYN_NSTATE * sizeof(double));
        gr_poincare_cfg pc = {.transient_periods = (long)transient,
                              .sample_periods = (long)periods};
        if (rc == GR_OK) { /* o.nper >= 2 period_max: checked with the options */
            /* The extent of each state over the record scales the same-point tolerance. */
            for (size_t j = 0; j < GR_DYN_NSTATE; j++) {
                double lo = INFINITY, hi = -INFINITY;
                for (size_t k = 0; k < o.nper; k++) {
                    lo = fmin(lo, pts.pts[k * GR_DYN_NSTATE + j]);
                    hi = fmax(hi, pts.pts[k * GR_DYN_NSTATE + j]);
                }
                pts.extent[j] = hi - lo;
                pts.peak[j] = fmax(fabs(lo), fabs(hi));
            }
            rc = gr_poincare_cfg_check(&pc);
            if (rc == GR_OK)
                rc = gr_classify(&pts, &m.sys, &pc, NAN, NAN, &cls);
        }
    }
    char title[256];
    if (which == GR_GEARSYS_SPEED)
        snprintf(title, sizeof title, "%s, Omega = %g", m.gs.name, value);
    else
        snprintf(title, sizeof title, "%s, %s = %g (Omega %.4g)", m.gs.name,
                 gr_gearsys_param_label(which), value, gr_gearsys_get(&m.g, GR_GEARSYS_SPEED));
    if (rc == GR_OK)
        rc = write_csvs(dir, &m, &o, spec, nbins, d_order);
    if (rc == GR_OK)
        rc = plots(dir, title, &o, order, spec, nbins);
    if (rc == GR_OK) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < o.n; i++) {
            lo = fmin(lo, o.dte[i]);
            hi = fmax(hi, o.dte[i]);
        }
        if (json) {
            gr_json *root = gr_json_object();
            gr_json_add_string(root, "design", m.gs.name);
            gr_json_add_string(root, "param", param);
            gr_json_add_number(root, "value", value);
            gr_json_add_number(root, "omega", gr_gearsys_get(&m.g, GR_GEARSYS_SPEED));
            gr_json_add_string(root, "class", gr_motion_name(cls.motion));
            gr_json_add_int(root, "period", cls.period);
            gr_json_add_number(root, "dte_bar_min", lo);
            gr_json_add_number(root, "dte_bar_max", hi);
            gr_json_add_int(root, "periods", (long)periods);
            gr_json_add_int(root, "samples", (long)o.n);
            gr_json_add_string(root, "output", dir);
            rc = gr_json_write(root, stdout);
            gr_json_free(root);
        } else {
            printf("%s: %s, period %d; DTE %.6f to %.6f b_c over %ld mesh periods -> %s/\n",
                   title, gr_motion_name(cls.motion), cls.period, lo, hi, (long)periods, dir);
        }
    }
    free(pts.pts);
    free(pts.extent);
    free(pts.peak);
    free(spec);
    free(order);
    orbit_free(&o);
    gr_gearsys_model_close(&m);
    return rc == GR_OK ? CLI_EXIT_OK : cli_fail();
}
