/* src/report/report_json.c: summary.json, every number of the report.
 *
 * The title (marked when the test data are synthetic stand-ins), what made it, the
 * summary the page opens with (report_summary.c), and per setup its design, condition, config hash
 * and mesh frequency, its simulated and test recordings (provenance, analysis settings, each
 * channel's RMS, band RMS, 1x+2x share, dominant line and harmonics) and their comparison; the
 * bifurcation studies; the measured examples; the claims' verdicts. The claims (claims.h) read this
 * document, so its keys are kept stable: accelerations are given in m/s^2 under keys ending _m_s2,
 * and for one release also under their old keys in the channel's unit (`amp_unit`; README, "JSON
 * keys").
 */
#include "report_parts.h"

#include "gearrig/error.h"
#include "gearrig/gearsys.h"
#include "gearrig/outfile.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* An acceleration twice for one release, as `gearrig analyze` gives it: in m/s^2 under
 * key_m_s2, and under the old key in the channel's own unit (named by `amp_unit`), an
 * alias that claims files and scripts still read (README, "JSON keys"). */
static void
add_accel(gr_json *o, const char *key, gr_accel_unit u, double v)
{
    char k[64];
    snprintf(k, sizeof k, "%s_m_s2", key);
    gr_json_add_number(o, k, gr_recording_accel_to_m_s2(u, v));
    gr_json_add_number(o, key, v);
}

void
report_channel_json(gr_json *o, const gr_recording *rec, const gr_analysis_result *a, size_t ch)
{
    const gr_harmonics *h = &a->raw[ch];
    gr_accel_unit u = rec->ch[ch].unit;
    gr_json_add_string(o, "name", rec->ch[ch].name);
    gr_json_add_string(o, "location", rec->ch[ch].location);
    gr_json_add_string(o, "direction", rec->ch[ch].direction);
    gr_json_add_string(o, "unit", gr_recording_accel_unit_name(u)); /* old name of amp_unit */
    gr_json_add_string(o, "amp_unit", gr_recording_accel_unit_name(u));
    add_accel(o, "rms", u, a->rms_raw[ch]);
    add_accel(o, "band_rms", u, h->band_rms);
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
        add_accel(e, "amp_peak", u, h->h[k].found ? h->h[k].amp_peak : NAN);
        /* What the comparison reads a line by (compare.h): band power where found. */
        add_accel(e, "amp_band_rms", u, h->h[k].found ? h->h[k].amp_band_rms : NAN);
        gr_json_add_bool(e, "found", h->h[k].found && h->h[k].above_floor);
    }
}

static void
source_json(gr_json *o, const gr_recording *rec, const gr_analysis *an, const report_dirs *dirs,
            const char *tmp, const char *dest)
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
    gr_compare_analysis_params_json(gr_json_add_object(o, "analysis"), a);
    gr_json *chs = gr_json_add_array(o, "channels");
    for (size_t c = 0; c < rec->nch; c++)
        report_channel_json(gr_json_add_object(chs, NULL), rec, a, c);
    report_directions_json(chs, dirs); /* n and t, derived from x and y */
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
        gr_json_add_int(o, "steps", d->steps);
        if (!isnan(d->static_error_um)) /* the assumption a claim's `vary` reads */
            gr_json_add_number(gr_json_add_object(o, "assumptions"), "static_error_um",
                               d->static_error_um);
        gr_json *ds = gr_json_add_array(o, "designs");
        for (size_t k = 0; k < w->ndesigns; k++) {
            const sweep_run *r = &d->run[k];
            gr_json *e = gr_json_add_object(ds, NULL);
            gr_json_add_string(e, "design", w->name[k]);
            gr_json_add_number(e, "chaotic_width", r->chaotic_width);
            gr_json_add_int(e, "unresolved_points", (long)r->unresolved);
            report_floquet_json(e, r);
            gr_json *pts = gr_json_add_array(e, "points");
            for (size_t j = 0; j < r->n; j++) {
                gr_json *p = gr_json_add_object(pts, NULL);
                gr_json_add_number(p, "param", r->param[j]);
                gr_json_add_string(p, "class", gr_poincare_motion_name((gr_motion)r->motion[j]));
                gr_json_add_int(p, "period", r->period[j]);
                gr_json_add_number(p, "lambda_max_per_period", r->lambda[j]);
                gr_json_add_number(p, "dte_bar_min", r->dte_lo[j]);
                gr_json_add_number(p, "dte_bar_max", r->dte_hi[j]);
            }
        }
    }
}

/* Each setup: what it is, its two recordings and their comparison. */
static void
setups_json(gr_json *setups, const session *ss, const char *tmp, const char *dest)
{
    for (size_t i = 0; i < ss->n; i++) {
        const setup *s = &ss->s[i];
        gr_json *o = gr_json_add_object(setups, NULL);
        char slug[96];
        report_setup_slug(s, slug, sizeof slug);
        gr_json_add_string(o, "name", slug);
        gr_json_add_string(o, "label", s->label);
        gr_json_add_string(o, "design", s->gs.name);
        gr_json_add_string(o, "condition", s->condition);
        gr_json_add_string(o, "config", s->gear);
        gr_json_add_string(o, "config_fnv1a64", s->hash);
        gr_json_add_number(o, "mesh_freq_hz", s->mesh_hz);
        source_json(gr_json_add_object(o, "simulation"), &s->rec_sim, s->an_sim, &s->dir_sim, tmp,
                    dest);
        source_json(gr_json_add_object(o, "test"), &s->rec_test, s->an_test, &s->dir_test, tmp,
                    dest);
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
}

/* Each measured example: its recording and mesh lines. */
static void
examples_json(gr_json *exs, const session *ss)
{
    for (size_t i = 0; i < ss->nex; i++) {
        const example *e = &ss->ex[i];
        gr_json *o = gr_json_add_object(exs, NULL);
        gr_json_add_string(o, "label", e->label);
        gr_json_add_string(o, "recording", e->rec.sidecar);
        gr_json_add_string(o, "provenance", e->rec.provenance ? "synthetic" : "measured");
        gr_json_add_string(o, "source", e->rec.source);
        gr_json_add_number(o, "fs_hz", e->rec.fs_hz);
        gr_json_add_int(o, "nfft", (long)e->nfft);
        gr_json_add_number(o, "mesh_freq_hz", e->mesh);
        gr_json_add_number(o, "shaft_freq_hz", e->shaft);
        gr_json_add_number(o, "mesh_freq", e->mesh);   /* old key, one release */
        gr_json_add_number(o, "shaft_freq", e->shaft); /* old key, one release */
        gr_json *chs = gr_json_add_array(o, "channels");
        for (size_t c = 0; c < e->rec.nch; c++) {
            gr_json *cj = gr_json_add_object(chs, NULL);
            gr_json_add_string(cj, "name", e->rec.ch[c].name);
            gr_accel_unit u = e->rec.ch[c].unit;
            gr_json_add_string(cj, "unit",
                               gr_recording_accel_unit_name(u)); /* old name of amp_unit */
            gr_json_add_string(cj, "amp_unit", gr_recording_accel_unit_name(u));
            gr_json *hs = gr_json_add_array(cj, "harmonics");
            for (size_t k = 0; k < e->h[c].n; k++) {
                const gr_harmonic *g = &e->h[c].h[k];
                gr_json *h = gr_json_add_object(hs, NULL);
                gr_json_add_int(h, "order", g->order);
                gr_json_add_number(h, "freq_hz", g->found ? g->freq_hz : NAN);
                gr_json_add_number(h, "freq", g->found ? g->freq_hz : NAN); /* old key */
                add_accel(h, "amp_peak", u, g->found ? g->amp_peak : NAN);
            }
        }
    }
}

void
report_summary(gr_json *root, const session *ss, const char *command, const char *tmp,
               const char *dest)
{
    char title[300];
    snprintf(title, sizeof title, "%s%s", ss->synthetic ? "SYNTHETIC STAND-IN: " : "", ss->title);
    gr_json_add_string(root, "title", title);
    gr_json_add_bool(root, "synthetic", ss->synthetic);
    gr_json_add_string(root, "generated_by", "gearrig " GR_VERSION);
    gr_json_add_string(root, "command", command);
    gr_json_add_string(root, "session", ss->path);
    report_summary_json(gr_json_add_object(root, "summary"), ss);
    setups_json(gr_json_add_array(root, "setups"), ss, tmp, dest);
    if (ss->sw)
        sweeps_json(gr_json_add_array(root, "sweeps"), ss->sw);
    report_map_json(root, ss); /* report_map.c */
    report_assumed_json(root, ss, tmp, dest);
    examples_json(gr_json_add_array(root, "examples"), ss);
    report_order_maps_json(gr_json_add_array(root, "speed_profiles"), ss);
}

void
report_claims(gr_json *root, session *ss)
{
    if (!ss->claims[0]) /* no claims file: no claims key */
        return;
    ss->ncr = gr_claims_evaluate(ss->claims_set, root, ss->cr, MAX_CLAIM_RESULTS);
    gr_claims_json(gr_json_add_array(root, "claims"), ss->cr, ss->ncr);
}

int
report_write_summary(const char *dir, const gr_json *root)
{
    char sp[4200];
    snprintf(sp, sizeof sp, "%s/summary.json", dir);
    gr_outfile *f = gr_outfile_open(sp);
    int rc = f ? gr_json_write_named(root, gr_outfile_stream(f), sp) : GR_EIO;
    if (f && rc == GR_OK)
        rc = gr_outfile_commit(f);
    else if (f)
        gr_outfile_abort(f);
    return rc;
}
