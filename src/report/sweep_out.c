/* src/report/sweep_out.c: the text, JSON and CSV outputs of a gear-model sweep (sweep_out.h).
 *
 * One row per point (gr_sweep_out_row_of) feeds both the table and the JSON, so that they
 * cannot disagree on a value; the table rounds it for reading (%.6f, %.4g), the JSON keeps
 * it whole. The writing of the files waits out a full disk (issue 18: a disk full for a
 * moment lost a whole sweep, computed and in memory).
 */
#include "gearrig/sweep_out.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/outfile.h"
#include "gearrig/progress.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The extent of the DTE over a point's Poincare samples (inf, -inf when it has none). */
static void
dte_range(const gr_sweep_point *pt, const gr_gearsys *base, double *lo, double *hi)
{
    size_t n = pt->samples.count;
    double *dte = malloc((n + 1) * sizeof *dte);
    *lo = INFINITY;
    *hi = -INFINITY;
    if (dte && gr_gearsys_poincare_dte(base, pt->param, &pt->samples, dte, NULL) == GR_OK)
        for (size_t k = 0; k < n; k++) {
            *lo = fmin(*lo, dte[k]);
            *hi = fmax(*hi, dte[k]);
        }
    free(dte);
}

void
gr_sweep_out_row_of(const gr_sweep_point *pt, const gr_gearsys *base, gr_sweep_out_row *r)
{
    r->param = pt->param;
    r->direction = pt->direction > 0 ? "up" : "down";
    r->cls = gr_poincare_motion_name(pt->cls.motion);
    r->period = pt->cls.period;
    r->has_lyap = pt->has_lyap;
    dte_range(pt, base, &r->dte_min, &r->dte_max);
    r->lambda_per_tau = pt->has_lyap ? pt->lyap.per_time : NAN;
    r->lambda_per_period = pt->has_lyap ? pt->lyap.per_period : NAN;
    r->error = pt->error;
}

void
gr_sweep_out_table(FILE *f, const gr_sweep_out_info *in, const gr_sweep *s)
{
    const gr_gearsys *g = in->base;
    const char *label = gr_gearsys_param_label(in->which);
    fprintf(f,
            "%s: sweep of %s (%s) from %g to %g, %ld steps; base Omega %.4g, backlash %.4g "
            "b_c, damping %.4g, bearing clearance %.4g b_c\n",
            in->design, in->param, label, in->from, in->to, in->steps,
            gr_gearsys_get(g, GR_GEARSYS_SPEED), gr_gearsys_get(g, GR_GEARSYS_BACKLASH),
            gr_gearsys_get(g, GR_GEARSYS_DAMPING), gr_gearsys_get(g, GR_GEARSYS_BEARING_CLEARANCE));
    fprintf(f, "%12s %4s %-15s %6s %12s %12s %14s\n", label, "dir", "class", "period",
            "dte_bar_min", "dte_bar_max", "lambda/period");
    for (size_t i = 0; i < s->count; i++) {
        gr_sweep_out_row r;
        gr_sweep_out_row_of(&s->pts[i], g, &r);
        char lam[32] = "-", slo[32] = "-", shi[32] = "-";
        if (r.has_lyap)
            snprintf(lam, sizeof lam, "%.4g", r.lambda_per_period);
        if (r.dte_min <= r.dte_max) { /* a point without samples (failed) has no DTE range */
            snprintf(slo, sizeof slo, "%.6f", r.dte_min);
            snprintf(shi, sizeof shi, "%.6f", r.dte_max);
        }
        fprintf(f, "%12.6g %4s %-15s %6d %12s %12s %14s%s%s\n", r.param, r.direction, r.cls,
                r.period, slo, shi, lam, r.error ? "  " : "", r.error ? r.error : "");
    }
}

int
gr_sweep_out_json(FILE *f, const gr_sweep_out_info *in, const gr_sweep *s)
{
    const gr_gearsys *g = in->base;
    gr_json *root = gr_json_object();
    gr_json_add_string(root, "design", in->design);
    gr_json_add_string(root, "config", in->config);
    gr_json_add_string(root, "param", in->param);
    gr_json_add_string(root, "param_label", gr_gearsys_param_label(in->which));
    gr_json_add_number(root, "omega_base", gr_gearsys_get(g, GR_GEARSYS_SPEED));
    gr_json_add_number(root, "backlash_bar_base", gr_gearsys_get(g, GR_GEARSYS_BACKLASH));
    gr_json_add_number(root, "damping_ratio_base", gr_gearsys_get(g, GR_GEARSYS_DAMPING));
    gr_json_add_number(root, "bearing_clearance_bar_base",
                       gr_gearsys_get(g, GR_GEARSYS_BEARING_CLEARANCE));
    gr_json_add_number(root, "wn_rad_s", in->wn_rad_s);
    gr_json_add_string(root, "lyapunov_units",
                       "per unit of dimensionless time tau = w_n t, "
                       "and per mesh period");
    gr_json_add_int(root, "failed", (long)s->failed);
    gr_json *arr = gr_json_add_array(root, "points");
    for (size_t i = 0; i < s->count; i++) {
        gr_sweep_out_row r;
        gr_sweep_out_row_of(&s->pts[i], g, &r);
        gr_json *o = gr_json_add_object(arr, NULL);
        gr_json_add_number(o, "param", r.param);
        gr_json_add_string(o, "direction", r.direction);
        gr_json_add_string(o, "class", r.cls);
        gr_json_add_int(o, "period", r.period);
        gr_json_add_number(o, "dte_bar_min", r.dte_min);
        gr_json_add_number(o, "dte_bar_max", r.dte_max);
        gr_json_add_number(o, "lambda_max_per_tau", r.lambda_per_tau);
        gr_json_add_number(o, "lambda_max_per_period", r.lambda_per_period);
        gr_json_add_string(o, "error", r.error);
    }
    int rc = gr_json_write(root, f);
    gr_json_destroy(root);
    return rc;
}

/* The rows of one point's samples. */
static int
point_rows(FILE *f, const gr_sweep_point *pt, const gr_gearsys *base, const char *path)
{
    size_t n = pt->samples.count;
    double *dte = malloc((n + 1) * sizeof *dte), *rate = malloc((n + 1) * sizeof *rate);
    int rc = dte && rate ? gr_gearsys_poincare_dte(base, pt->param, &pt->samples, dte, rate)
                         : gr_error(GR_ENOMEM, "out of memory: '%s'", path);
    for (size_t k = 0; rc == GR_OK && k < n; k++) {
        const double *y = pt->samples.pts + k * pt->samples.n;
        double tau = pt->samples.t_first + (double)k * pt->samples.period;
        fprintf(f, "%.17g,%s,%zu,%.17g,%.17g,%.17g", pt->param, pt->direction > 0 ? "up" : "down",
                k, tau, dte[k], rate[k]);
        for (size_t j = 0; j < pt->samples.n; j++)
            fprintf(f, ",%.17g", y[j]);
        fputc('\n', f);
    }
    free(dte);
    free(rate);
    return rc;
}

int
gr_sweep_out_points(const char *path, const gr_sweep *s, const gr_gearsys *base)
{
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    fprintf(f, "%s,direction,k,tau,dte_bar,dte_bar_dot", gr_gearsys_param_label(base->param));
    for (size_t i = 0; i < s->sys->n; i++)
        fprintf(f, ",%s", s->sys->state_names[i]);
    fputc('\n', f);
    int rc = GR_OK;
    for (size_t i = 0; i < s->count && rc == GR_OK; i++)
        rc = point_rows(f, &s->pts[i], base, path);
    if (rc != GR_OK) {
        gr_outfile_abort(o);
        return rc;
    }
    return gr_outfile_commit(o);
}

enum { OUT_JOURNAL, OUT_CSV, OUT_POINTS };

/* One output written, a full disk waited out (the policy of gr_sweep_out_write). */
static int
room_for(const gr_sweep_out_files *f, const gr_sweep *s, int which, int *waited_s)
{
    for (int delay_s = 1;; delay_s = delay_s < 32 ? 2 * delay_s : 60) {
        int rc = which == OUT_JOURNAL ? gr_sweep_journal_flush(f->journal)
                 : which == OUT_CSV   ? gr_sweep_write_csv(s, f->csv)
                                      : gr_sweep_out_points(f->points, s, f->base);
        int e = errno;
        if (rc == GR_OK || (e != ENOSPC && e != EDQUOT) || *waited_s + delay_s > f->wait_max_s)
            return rc;
        if (f->warn) {
            char msg[1536];
            snprintf(msg, sizeof msg,
                     "%s; the disk is full, retrying in %d s (giving up after "
                     "%d s in all)",
                     gr_error_msg(), delay_s, f->wait_max_s);
            f->warn(msg, f->warn_ctx);
        }
        sleep((unsigned)delay_s);
        *waited_s += delay_s;
    }
}

int
gr_sweep_out_write(const gr_sweep_out_files *f, const gr_sweep *s, int run_rc)
{
    int rc = run_rc, jrc = GR_OK, waited_s = 0;
    char jmsg[1024] = "";
    if (f->journal) {
        if (rc == GR_OK && gr_sweep_journal_pending(f->journal))
            room_for(f, s, OUT_JOURNAL, &waited_s); /* the close tries again and tells */
        jrc = gr_sweep_journal_close(f->journal);
        if (jrc != GR_OK)
            snprintf(jmsg, sizeof jmsg, "%s", gr_error_msg());
    }
    if (rc == GR_OK && f->csv)
        rc = room_for(f, s, OUT_CSV, &waited_s);
    if (rc == GR_OK && f->points)
        rc = room_for(f, s, OUT_POINTS, &waited_s);
    if (rc == GR_OK && jrc != GR_OK)
        rc = gr_error(jrc, "%s", jmsg); /* the tables are written; the journal is not whole */
    return rc;
}

bool
gr_sweep_out_failed(const gr_sweep_out_info *in, const gr_sweep *s, char *msg, size_t cap)
{
    msg[0] = '\0';
    if (s->failed == 0)
        return false;
    const gr_sweep_point *first = NULL;
    for (size_t i = 0; i < s->count && !first; i++)
        if (s->pts[i].cls.motion == GR_MOTION_FAILED)
            first = &s->pts[i];
    snprintf(msg, cap, "%zu of %zu sweep points failed, the first at %s = %g (%s): '%s'", s->failed,
             s->count, in->param, first ? first->param : NAN,
             first && first->error ? first->error : "no message", in->config);
    return true;
}

bool
gr_sweep_out_point_unresolved(const gr_sweep_point *pt)
{
    return pt->status == GR_OK && pt->cls.motion == GR_MOTION_UNRESOLVED;
}

bool
gr_sweep_out_unresolved(const gr_sweep_out_info *in, const gr_sweep *s, char *msg, size_t cap)
{
    size_t unresolved = 0;
    const gr_sweep_point *first = NULL;
    for (size_t i = 0; i < s->count; i++) {
        const gr_sweep_point *pt = &s->pts[i];
        if (gr_sweep_out_point_unresolved(pt)) {
            unresolved++;
            if (!first)
                first = pt;
        }
    }
    msg[0] = '\0';
    if (unresolved == 0)
        return false;
    snprintf(msg, cap,
             "%zu of %zu sweep points unresolved (lambda_max clearly negative, no period up to "
             "%d within the measured same-point tolerance), the first at %s = %g (%.4g per "
             "period); lengthen --transient-periods or add --floquet: '%s'",
             unresolved, s->count, GR_PERIOD_MAX_SINK, in->param, first->param,
             first->has_lyap ? first->lyap.per_period : NAN, in->config);
    return true;
}

void
gr_sweep_out_progress(size_t done, size_t total, void *ctx)
{
    gr_progress *p = ctx;
    double s = gr_progress_elapsed_s(p);
    double rate = s > 0.0 ? (double)done / s : 0.0;
    double left = rate > 0.0 ? (double)(total - done) / rate : 0.0;
    gr_progress_show(p, "sweep: %zu of %zu points, %.2f points/s, %.0f s left", done, total, rate,
                     left);
    if (done == total)
        gr_progress_end(p);
}
