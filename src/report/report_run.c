/* src/report/report_run.c: the run of a report (report.h): setups, examples, studies.
 *
 * Each setup's condition is simulated into a recording under sim/ (vsensor.h), both it
 * and the test recording are analysed alike (analysis.h) and compared (compare.h). A
 * measured example's rate may be undocumented (fs_hz = 1: cycles per sample), so it is
 * analysed in one Hann block of the largest power of two it holds, over the whole band to
 * fs/2, rather than by the 4096 Hz path of the setups. Each bifurcation study sweeps its
 * parameter for every design (sweep.h), the power held as Tables 4-7 give it. Everything
 * goes into a temporary folder that replaces the destination only when complete
 * (replace.h), checked before the work and again before the move.
 */
#define _XOPEN_SOURCE 700

#include "report_parts.h"

#include "gearrig/detect.h"
#include "gearrig/error.h"
#include "gearrig/gearsys.h"
#include "gearrig/replace.h"
#include "gearrig/spectrum.h"
#include "gearrig/sweep.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* The CPU time of the calling thread [s]: what a job of run_jobs cost, whatever the load. */
static double
thread_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double
now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* One line of progress (report.h: gr_report_cfg.progress), with the time since the start. */
static void
progress(const session *ss, const char *fmt, ...)
{
    if (!ss->progress)
        return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(ss->progress, "gearrig report: [%6.1f s] ", now_s() - ss->t0_s);
    vfprintf(ss->progress, fmt, ap);
    fputc('\n', ss->progress);
    fflush(ss->progress);
    va_end(ap);
}

/* Run one sweep of one design and keep what the report shows. One thread: the report runs
 * its sweeps side by side (build), and a sweep's output does not depend on its threads. */
static int
run_sweep(const char *dir, sweeps *w, size_t study, size_t di, char *name, size_t name_n)
{
    sweep_def *d = &w->sw[study]; /* the job writes only d->run[di] */
    gr_gearsys_model m;
    int rc = gr_gearsys_model_load_at(w->gear[di], (gr_gearsys_param)d->param, true, d->omega, NAN,
                                      &m, NULL);
    if (rc != GR_OK)
        return rc;
    snprintf(name, name_n, "%s", m.gs.name);
    /* A sweep that states its own static transmission error (an assumption varied by a
     * claim, claims.h) replaces the gear config's in the model's copy of the parameters. */
    if (!isnan(d->static_error_um))
        m.g.p.e_mesh_m = d->static_error_um * 1e-6;
    double y0[GR_DYN_NSTATE];
    gr_gearsys_start(&m.g, y0);
    gr_sweep_cfg cfg = {
        .from = d->from,
        .to = d->to,
        .steps = d->steps,
        .direction = GR_SWEEP_UP,
        .chains = d->steps >= 2 ? 2 : 1,
        .continue_from = GR_CONTINUE_TRANSIENT,
        .poincare = {.transient_periods = w->transient, .sample_periods = w->samples},
        .lyapunov = w->lyapunov,
        .floquet = w->floquet,
        .threads = 1,
        .y0 = y0};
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
    if (rc == GR_OK
        && (!r->param || !r->lambda || !r->dte_lo || !r->dte_hi || !r->motion || !r->period
            || !r->pts_x || !r->pts_y))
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
        if (pt->cls.motion == GR_MOTION_UNRESOLVED)
            r->unresolved++;
    }
    r->n = n;
    if (rc == GR_OK)
        rc = report_sweep_floquet(dir, study, name, &s, r);
    gr_sweep_free(&s);
    gr_gearsys_model_free(&m);
    return rc;
}

static int
run_example(example *e)
{
    int rc = gr_recording_load(e->path, &e->rec);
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
    gr_rec_reader *r = gr_recording_reader_open(&e->rec);
    size_t total = 0, got = 0;
    if (!r)
        rc = GR_EIO;
    while (rc == GR_OK && total < n
           && (rc = gr_recording_reader_read(r, frames + total * nch, n - total, &got)) == GR_OK
           && got)
        total += got;
    gr_recording_reader_close(r);
    for (size_t c = 0; c < nch && rc == GR_OK; c++) {
        gr_spectrum_cfg sc = {.fs_hz = e->rec.fs_hz, .nfft = n, .overlap = 0.0};
        gr_spectrum *sp = gr_spectrum_create(&sc);
        rc = sp ? gr_spectrum_push(sp, frames + c, n, nch) : GR_EINVAL;
        if (rc == GR_OK)
            rc = gr_spectrum_result(sp, GR_SPEC_AMP_PEAK, e->spec + c * bins, bins);
        gr_spectrum_destroy(sp);
        /* One block: 2 degrees of freedom per noise bin. */
        gr_harmonics_cfg hc = {e->mesh, e->shaft,       EXAMPLE_ORDERS, 1, 0.01, e->rec.fs_hz / 2.0,
                               2.0,     GR_DETECT_ALPHA};
        if (rc == GR_OK)
            rc = gr_harmonics_find(e->spec + c * bins, bins, e->df, &hc, &e->h[c]);
    }
    free(frames);
    return rc;
}

static int
analyse(const gr_recording *rec, double mesh_hz, double shaft_hz, gr_analysis **out)
{
    gr_analysis_cfg cfg = GR_ANALYSIS_DEFAULTS(mesh_hz, shaft_hz);
    return gr_analysis_create(rec, &cfg, out);
}

/* Simulate, analyse and compare one setup (prepared); its simulated recording goes to
 * simdir. */
static int
run_setup(setup *s, const char *simdir)
{
    gr_vsensor_cfg o = {.config = s->gear, .outdir = simdir};
    memcpy(o.hash, s->hash, sizeof o.hash);
    /* Provenance text only: a config path too long for it is cut (at 400 bytes), not
     * refused. */
    snprintf(o.command, sizeof o.command, "gearrig report (simulate %.400s --condition %s)",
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
    if (rc == GR_OK) /* the line of action and its tangent, from x and y */
        rc = report_setup_directions(s, simdir);
    return rc;
}

/* The computations of a report, independent of each other: a setup (simulated, analysed,
 * compared), an example (analysed), one design's sweep of a study. */
typedef enum { JOB_SETUP, JOB_EXAMPLE, JOB_SWEEP, JOB_ASSUMED } job_kind;

typedef struct {
    job_kind kind;
    size_t i, k; /* the setup, the example, or the study; k: the sweep's design */
    double cost; /* a rough estimate, for the order the jobs are started in */
    int rc;
    double cpu_s;   /* its thread's CPU time */
    char msg[1024]; /* gr_error_msg() of its thread when rc != GR_OK */
    char name[64];  /* a sweep's design name */
} job;

static void
run_job(session *ss, const char *simdir, job *j)
{
    double t0 = thread_cpu_s();
    switch (j->kind) {
    case JOB_SETUP: j->rc = run_setup(&ss->s[j->i], simdir); break;
    case JOB_EXAMPLE: j->rc = run_example(&ss->ex[j->i]); break;
    case JOB_SWEEP: j->rc = run_sweep(ss->dir, ss->sw, j->i, j->k, j->name, sizeof j->name); break;
    case JOB_ASSUMED: j->rc = report_assumed_run(ss, j->i, simdir); break;
    }
    if (j->rc != GR_OK)
        snprintf(j->msg, sizeof j->msg, "%s", gr_error_msg());
    j->cpu_s = thread_cpu_s() - t0;
}

/* The order the jobs start in: the dearest first, so that the cheap ones fill the end. */
static int
by_cost(const void *a, const void *b)
{
    const job *x = *(job *const *)a, *y = *(job *const *)b;
    if (x->cost != y->cost)
        return x->cost < y->cost ? 1 : -1;
    return x < y ? -1 : x > y; /* ties in the order of the report */
}

/* Every job of the report, side by side on OpenMP's threads (dynamic: their costs differ by
 * ten times). Each one computes into its own part of the session; what is shared (the
 * figures, plotted through PLplot, and the progress lines) comes afterwards, in the
 * report's order, as do the errors: the first failure in that order is the one reported,
 * as when the jobs ran one after the other, and a job after a failed one is skipped. */
static int
run_jobs(session *ss, const char *simdir, job *jobs, size_t n)
{
    job **order = malloc((n + 1) * sizeof *order);
    if (!order)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", ss->path);
    for (size_t q = 0; q < n; q++)
        order[q] = &jobs[q];
    qsort(order, n, sizeof *order, by_cost);
    size_t first_failed = n; /* index into jobs */
#pragma omp parallel for schedule(dynamic, 1) default(none)                                        \
    shared(ss, simdir, jobs, order, n, first_failed)
    for (size_t q = 0; q < n; q++) {
        size_t idx = (size_t)(order[q] - jobs), stop;
#pragma omp atomic read
        stop = first_failed;
        if (idx > stop) {
            order[q]->rc = GR_EINVAL; /* not run: an earlier one failed */
            continue;
        }
        run_job(ss, simdir, order[q]);
        if (order[q]->rc != GR_OK) {
#pragma omp critical(gr_report_failed)
            if (idx < first_failed)
                first_failed = idx;
        }
    }
    free(order);
    return GR_OK;
}

/* A job's failure, raised again on this thread with its own message. */
static int
job_failed(const job *j)
{
    return gr_error(j->rc, "%s", j->msg);
}

/* Everything of the report into the folder tmp, which will become dest. */
static int
build(session *ss, const char *tmp, const char *dest, const char *command, gr_json *root)
{
    char simdir[4200];
    snprintf(simdir, sizeof simdir, "%s/sim", tmp);
    ss->dir = tmp;
    int rc = GR_OK;
    if (mkdir(simdir, 0777) != 0)
        rc = gr_error(GR_EIO, "cannot create (%s): '%s/sim'", strerror(errno), dest);
    sweeps *w = ss->sw;
    if (rc == GR_OK)
        rc = report_assumed_plan(ss); /* the setups again under the claims' assumptions */
    size_t nsweep = w ? w->n * w->ndesigns : 0, n = ss->n + ss->nex + nsweep + ss->nas;
    job *jobs = rc == GR_OK ? calloc(n + 1, sizeof *jobs) : NULL;
    if (rc == GR_OK && !jobs)
        rc = gr_error(GR_ENOMEM, "out of memory: '%s'", ss->path);
    size_t q = 0;
    for (size_t i = 0; jobs && i < ss->n; i++) /* a setup: 2 s of record, 65536 samples/s */
        jobs[q++] = (job){.kind = JOB_SETUP, .i = i, .cost = 1.0};
    for (size_t i = 0; jobs && i < ss->nex; i++)
        jobs[q++] = (job){.kind = JOB_EXAMPLE, .i = i, .cost = 0.1};
    for (size_t i = 0; jobs && w && i < w->n; i++) /* a point costs about a setup's half */
        for (size_t k = 0; k < w->ndesigns; k++)
            jobs[q++] =
                (job){.kind = JOB_SWEEP, .i = i, .k = k, .cost = 0.5 * (double)w->sw[i].steps};
    for (size_t i = 0; jobs && i < ss->nas; i++) /* a setup's simulation again */
        jobs[q++] = (job){.kind = JOB_ASSUMED, .i = i, .cost = ss->as[i].same ? 0.0 : 1.0};
    if (rc == GR_OK)
        rc = run_jobs(ss, simdir, jobs, n);
    if (rc == GR_OK && n) {
        /* What the machine's load cannot change: the jobs' CPU, and the least wall time
         * they can take on this many threads (the longest job, or the CPU shared out). */
        double sum = 0, longest = 0;
        for (size_t i = 0; i < n; i++) {
            sum += jobs[i].cpu_s;
            longest = fmax(longest, jobs[i].cpu_s);
        }
        int threads = 1;
#ifdef _OPENMP
        threads = omp_get_max_threads();
#endif
        progress(ss,
                 "%zu jobs computed: %.1f s CPU in all, the longest %.1f s: at least %.1f s "
                 "on %d thread(s)",
                 n, sum, longest, fmax(longest, sum / threads), threads);
    }
    q = 0;
    for (size_t i = 0; i < ss->n && rc == GR_OK; i++) {
        setup *s = &ss->s[i];
        const job *j = &jobs[q++];
        if (j->rc != GR_OK) {
            rc = job_failed(j);
            gr_error_prefix(rc, "%s [%s]", ss->path, s->label);
            break;
        }
        ss->synthetic = ss->synthetic || s->rec_test.provenance == GR_PROVENANCE_SYNTHETIC;
        char slug[96];
        report_setup_slug(s, slug, sizeof slug);
        rc = report_spectra(tmp, s, slug, ss->svg);
        if (rc == GR_OK)
            rc = report_time_figure(tmp, s, slug, ss->svg, &s->has_time);
        if (rc == GR_OK)
            progress(ss, "setup %zu/%zu (%s) simulated, analysed and compared (%.1f s CPU)", i + 1,
                     ss->n, s->label, j->cpu_s);
    }
    for (size_t i = 0; i < ss->nex && rc == GR_OK; i++) {
        const job *j = &jobs[q++];
        rc = j->rc != GR_OK ? job_failed(j) : GR_OK;
        if (rc == GR_OK)
            rc = report_example_figure(tmp, &ss->ex[i], i, ss->svg);
        if (rc == GR_OK)
            progress(ss, "example %zu/%zu (%s) analysed", i + 1, ss->nex, ss->ex[i].label);
        if (rc != GR_OK)
            gr_error_prefix(rc, "%s [%s]", ss->path, ss->ex[i].label);
    }
    if (rc == GR_OK && (rc = report_order_maps(tmp, ss, ss->svg)) == GR_OK)
        progress(ss,
                 "speed profiles of %zu run-up(s) and %zu test recording(s) checked for "
                 "order maps",
                 ss->nru, ss->n);
    for (size_t i = 0; w && i < w->n && rc == GR_OK; i++) {
        for (size_t k = 0; k < w->ndesigns && rc == GR_OK; k++) {
            const job *j = &jobs[q++];
            rc = j->rc != GR_OK ? job_failed(j) : GR_OK;
            if (rc == GR_OK) {
                memcpy(w->name[k], j->name, sizeof w->name[k]);
                progress(ss, "study %zu/%zu (%s) swept for %s: %zu points (%.1f s CPU)", i + 1,
                         w->n, w->sw[i].label, w->name[k], w->sw[i].run[k].n, j->cpu_s);
            }
        }
        if (rc == GR_OK)
            rc = report_sweep_figures(tmp, w, i, ss->svg);
        if (rc != GR_OK)
            gr_error_prefix(rc, "%s", ss->sweeps_path);
    }
    for (size_t i = 0; i < ss->nas && rc == GR_OK; i++) {
        const job *j = &jobs[q++];
        rc = j->rc != GR_OK ? job_failed(j) : GR_OK;
        if (rc == GR_OK && !ss->as[i].same)
            progress(ss, "setup %s simulated again at static_error_um = %g (%.1f s CPU)",
                     ss->s[ss->as[i].setup].label, ss->as[i].value, j->cpu_s);
    }
    free(jobs);
    if (rc == GR_OK)
        rc = report_map(tmp, ss); /* the coarse Omega x static error map, report_map.c */
    if (rc == GR_OK)
        rc = report_bars_figure(tmp, ss, ss->svg);
    if (rc == GR_OK) {
        report_summary(root, ss, command, tmp, dest);
        report_claims(root, ss);
        rc = report_write_summary(tmp, root);
    }
    if (rc == GR_OK)
        rc = report_write_html(tmp, ss, command);
    if (rc == GR_OK)
        progress(ss, "summary.json and index.html written; verdicts: %zu", ss->ncr);
    return rc;
}

/* The destination may be replaced only when it is absent, empty, or a previous report that
 * holds no input of the session: the move into place removes the old folder whole. */
static int
check_dest(const session *ss, const char *dest)
{
    const char *in[MAX_INPUTS];
    size_t n = gr_session_inputs(ss, in, sizeof in / sizeof in[0]);
    return gr_replace_check(dest, in, n);
}

int
gr_report_run(gr_session *ss, const gr_report_cfg *cfg, gr_report *out)
{
    memset(out, 0, sizeof *out);
    ss->t0_s = now_s();
    ss->svg = cfg->svg;
    ss->progress = cfg->progress;
    if (ss->sw)
        report_sweeps_density(ss->sw, cfg->dense);
    char dest[2048], tmp[2100];
    int len = cfg->dest ? snprintf(dest, sizeof dest, "%s", cfg->dest)
                        : snprintf(dest, sizeof dest, "reports/%s", ss->name);
    if (len < 0 || (size_t)len >= sizeof dest)
        return gr_error(GR_EINVAL, "the report folder's name is too long: '%s'", dest);
    /* "out/" is "out": rename() would otherwise be asked to move out/ into itself. */
    for (size_t n = strlen(dest); n > 1 && dest[n - 1] == '/'; n--)
        dest[n - 1] = '\0';
    const char *command = cfg->command ? cfg->command : "";
    int rc = check_dest(ss, dest);
    /* The default destination's folder, reports/, is made where there is none. */
    if (rc == GR_OK && !cfg->dest && mkdir("reports", 0777) != 0 && errno != EEXIST)
        rc = gr_error(GR_EIO, "cannot create the reports folder (%s): '%s'", strerror(errno),
                      "reports");
    if (rc == GR_OK)
        rc = gr_replace_begin(dest, tmp, sizeof tmp);
    if (rc != GR_OK)
        return rc;
    out->summary = gr_json_object();
    rc = build(ss, tmp, dest, command, out->summary);
    /* Checked again: the folder may have changed in the minutes the report took. */
    if (rc == GR_OK)
        rc = check_dest(ss, dest);
    if (rc == GR_OK)
        rc = gr_replace_commit(tmp, dest);
    else
        gr_replace_abort(tmp);
    if (rc == GR_OK && !(out->dest = strdup(dest)))
        rc = gr_error(GR_ENOMEM, "out of memory: '%s'", dest);
    if (rc == GR_OK) { /* the page's weight: what a reader downloads */
        char page[2100];
        struct stat st;
        snprintf(page, sizeof page, "%s/index.html", dest);
        out->page_bytes = stat(page, &st) == 0 ? (size_t)st.st_size : 0;
    }
    out->elapsed_s = now_s() - ss->t0_s;
    out->title = ss->title;
    out->synthetic = ss->synthetic;
    out->nsetups = ss->n;
    out->nclaims = ss->ncr;
    for (size_t i = 0; i < ss->ncr; i++)
        out->claims_differ += gr_claims_result_differs(&ss->cr[i]) != 0;
    return rc;
}

void
gr_report_free(gr_report *r)
{
    gr_json_destroy(r->summary);
    free(r->dest);
    r->summary = NULL;
    r->dest = NULL;
}
