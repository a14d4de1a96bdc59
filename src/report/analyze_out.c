/* src/report/analyze_out.c: `gearrig analyze`'s analysis and outputs, as library calls.
 *
 * One recording: opened by its sidecar, its mesh and shaft frequencies resolved (vsensor.h,
 * where gear models meet recordings), analysed (analysis.h) and written as text, JSON or
 * the spectrum CSV. Several: each analysed on its own (OpenMP), the summary CSV written
 * from one field table (batch_fields), in the order given. The text, JSON and CSV here are
 * the bytes `gearrig analyze` wrote before they moved out of src/cli (mk/same-bytes.sh).
 */
#include "gearrig/analyze_out.h"

#include "gearrig/alloc.h"
#include "gearrig/denoise.h"
#include "gearrig/detect.h"
#include "gearrig/error.h"
#include "gearrig/harmonics.h"
#include "gearrig/outfile.h"
#include "gearrig/units.h"
#include "gearrig/vsensor.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- one recording ---- */

int
gr_analyze_out_run(const char *sidecar, const gr_analysis_cfg *cfg, gr_analyze_out *out)
{
    memset(out, 0, sizeof *out);
    out->cfg = *cfg;
    if (!(out->rec = gr_calloc(1, sizeof *out->rec)))
        return gr_error(GR_ENOMEM, "out of memory: '%s'", sidecar);
    int rc = gr_recording_load(sidecar, out->rec);
    if (rc == GR_OK)
        rc = gr_vsensor_recording_speed(out->rec, &out->teeth, &out->rpm);
    if (rc != GR_OK)
        return rc;
    out->shaft_hz = gr_rpm_to_hz(out->rpm);
    out->mesh_hz = gr_rpm_to_mesh_hz(out->teeth, out->rpm);
    out->cfg.mesh_hz = out->mesh_hz;
    out->cfg.shaft_hz = out->shaft_hz;
    if (out->cfg.tsa
        && (rc = gr_vsensor_recording_wheel_teeth(out->rec, &out->cfg.wheel_teeth)) != GR_OK)
        return rc;
    if ((rc = gr_analysis_create(out->rec, &out->cfg, &out->an)) != GR_OK)
        return rc;
    out->a = gr_analysis_get(out->an);
    return GR_OK;
}

void
gr_analyze_out_free(gr_analyze_out *r)
{
    gr_analysis_destroy(r->an);
    free(r->rec);
    r->an = NULL;
    r->rec = NULL;
    r->a = NULL;
}

static const char *
speed_source(int s)
{
    return s == GR_ORDERS_FROM_TACHO      ? "tacho"
           : s == GR_ORDERS_FROM_ESTIMATE ? "estimate"
           : s == GR_ORDERS_FROM_RIDGE    ? "ridge"
                                          : "nominal";
}

static const char *
dominant_name(int d)
{
    return d == 1 ? "1x" : d == 2 ? "2x" : NULL;
}

/* ---- JSON ---- */

/* Every acceleration twice for one release: in m/s^2 under its `_m_s2` key, and under the old
 * key in the channel's own unit (`amp_unit`), an alias that claims files and scripts still
 * read (README, "JSON keys"). A velocity channel's values go under `_m_s` keys in m/s
 * instead, never under an acceleration's (docs/signal.md, "Velocity channels"). */
static void
add_accel(gr_json *o, const char *key, gr_accel_unit u, double v)
{
    char k[64];
    snprintf(k, sizeof k, "%s_%s", key, gr_recording_unit_si_suffix(u));
    gr_json_add_number(o, k, gr_recording_unit_to_si(u, v));
    gr_json_add_number(o, key, v);
}

static void
harmonics_json(gr_json *o, const gr_harmonics *h, double rms, gr_accel_unit u)
{
    add_accel(o, "rms", u, rms);
    gr_json *arr = gr_json_add_array(o, "harmonics");
    for (size_t k = 0; k < h->n; k++) {
        const gr_harmonic *g = &h->h[k];
        gr_json *e = gr_json_add_object(arr, NULL);
        gr_json_add_int(e, "order", g->order);
        gr_json_add_number(e, "nominal_freq_hz", g->nominal_hz);
        /* found: a line above the local noise floor; below it the values are the largest
         * bin of the window (an upper bound), beyond fs/2 they are null. */
        gr_json_add_bool(e, "found", g->found && g->above_floor);
        gr_json_add_bool(e, "beyond_nyquist", !g->found);
        gr_json_add_bool(e, "in_rolloff", g->found && g->in_rolloff);
        add_accel(e, "noise_floor", u, g->found ? g->floor_amp : NAN);
        gr_json_add_number(e, "detect_ratio", g->found ? g->detect_ratio : NAN);
        gr_json_add_number(e, "freq_hz", g->found ? g->freq_hz : NAN);
        add_accel(e, "amp_peak", u, g->found ? g->amp_peak : NAN);
        add_accel(e, "amp_rms", u, g->found ? g->amp_rms : NAN);
        add_accel(e, "amp_band_rms", u, g->found ? g->amp_band_rms : NAN);
        add_accel(e, "amp_order_peak", u, g->amp_order_peak);
        gr_json_add_number(e, "band_lo_hz", g->found ? g->band_lo_hz : NAN);
        gr_json_add_number(e, "band_hi_hz", g->found ? g->band_hi_hz : NAN);
        gr_json *sb = gr_json_add_array(e, "sidebands");
        for (size_t j = 0; j < g->nsb; j++) {
            gr_json *s = gr_json_add_object(sb, NULL);
            gr_json_add_int(s, "shaft_order", g->sb[j].offset);
            gr_json_add_bool(s, "found", g->sb[j].found && g->sb[j].above_floor);
            add_accel(s, "noise_floor", u, g->sb[j].found ? g->sb[j].floor_amp : NAN);
            gr_json_add_number(s, "freq_hz", g->sb[j].found ? g->sb[j].freq_hz : NAN);
            add_accel(s, "amp_peak", u, g->sb[j].found ? g->sb[j].amp_peak : NAN);
        }
    }
    gr_json_add_int(o, "speed_reference_order", h->reference_order);
    gr_json_add_number(o, "speed_ratio", h->speed_ratio);
    gr_json_add_number(o, "band_hz", h->band_hz);
    add_accel(o, "band_rms", u, h->band_rms);
    gr_json_add_number(o, "share_1x_2x", h->share_1x_2x);
    gr_json_add_string(o, "dominant", dominant_name(h->dominant));
}

static void
tsa_json(gr_json *o, const gr_shaft_tsa *t)
{
    static const char *names[2] = {"pinion", "wheel"};
    for (int k = 0; k < 2; k++) {
        if (!t[k].done) {
            gr_json_add_null(o, names[k]);
            continue;
        }
        gr_json *s = gr_json_add_object(o, names[k]);
        gr_json_add_int(s, "teeth", t[k].teeth);
        gr_json_add_number(s, "shaft_freq_hz", t[k].shaft_hz);
        gr_json_add_int(s, "points_per_rev", (long)t[k].points);
        gr_json_add_int(s, "revolutions", (long)t[k].revolutions);
        gr_json_add_int(s, "max_order", t[k].max_order);
        gr_json_add_number(s, "fm0", t[k].ind.fm0);
        gr_json_add_number(s, "fm4", t[k].ind.fm4);
        gr_json_add_number(s, "na4", t[k].ind.na4);
        gr_json_add_number(s, "m6a", t[k].ind.m6a);
        gr_json_add_number(s, "m8a", t[k].ind.m8a);
        gr_json_add_number(s, "er", t[k].ind.er);
        gr_json_add_number(s, "slf", t[k].ind.slf);
    }
}

/* The ridge's bookkeeping (speed.h), null when no ridge was followed: its frames, how many
 * were kept and why the others were not, and what the profile is at the recording's ends
 * (the kept frames' middle times first_s..last_s, continued as straight lines over
 * from_s..first_s and last_s..to_s; from_s and to_s null when no profile came of it). */
static void
ridge_json(gr_json *sj, const gr_speed_info *sp)
{
    if (!sp->ridge) {
        gr_json_add_null(sj, "ridge");
        return;
    }
    gr_json *o = gr_json_add_object(sj, "ridge");
    gr_json_add_number(o, "frame_revolutions", sp->ridge_frame_revs);
    gr_json_add_number(o, "frame_s", sp->ridge_frame_s);
    gr_json_add_number(o, "hop_s", sp->ridge_hop_s);
    gr_json_add_int(o, "frames", (long)sp->ridge_frames);
    gr_json_add_int(o, "frames_used", (long)sp->ridge_kept);
    gr_json_add_int(o, "frames_outliers", (long)sp->ridge_outliers);
    gr_json_add_int(o, "frames_no_comb", (long)sp->ridge_no_comb);
    gr_json_add_number(o, "first_frame_mid_s", sp->ridge_first_s);
    gr_json_add_number(o, "last_frame_mid_s", sp->ridge_last_s);
    gr_json_add_number(o, "profile_from_s", sp->ridge_from_s);
    gr_json_add_number(o, "profile_to_s", sp->ridge_to_s);
    gr_json_add_number(o, "duration_s", sp->ridge_duration_s);
    gr_json_add_string(o, "ends", "straight line at the profile's end slope");
}

#define PROFILE_JSON_MAX 2048

/* The speed profile that drives the order spectrum or the TSA (analysis.h), null without:
 * its source (the tachometer's revolutions or the ridge's frames) and the pinion's rpm at
 * each time (every `every`-th of them). */
static void
profile_json(gr_json *sj, const gr_analysis_result *a)
{
    if (!a->profile_t_s) {
        gr_json_add_null(sj, "profile");
        return;
    }
    gr_json *o = gr_json_add_object(sj, "profile");
    gr_json_add_string(o, "source", speed_source(a->profile_source));
    gr_json_add_string(o, "shaft", "pinion");
    gr_json_add_string(o, "at",
                       a->profile_source == GR_ORDERS_FROM_TACHO
                           ? "each whole revolution's middle time (its mean speed)"
                           : "each kept frame's middle time");
    /* At most PROFILE_JSON_MAX points, every step-th: a document of a whole profile grows
     * with the recording (an hour's tachometer, 45000 revolutions, made it 12 MB more). */
    size_t step = (a->profile_n + PROFILE_JSON_MAX - 1) / PROFILE_JSON_MAX;
    gr_json_add_int(o, "points", (long)((a->profile_n + step - 1) / step));
    gr_json_add_int(o, "every", (long)step);
    gr_json *ts = gr_json_add_array(o, "t_s"), *rpm = gr_json_add_array(o, "rpm");
    for (size_t i = 0; i < a->profile_n; i += step) {
        gr_json_add_number(ts, NULL, a->profile_t_s[i]);
        gr_json_add_number(rpm, NULL, a->profile_rpm[i]);
    }
}

/* The recording, the analysis parameters and the speed: the document's first keys. */
static void
recording_json(gr_json *root, const gr_analyze_out *r)
{
    const gr_recording *rec = r->rec;
    gr_json_add_string(root, "recording", rec->sidecar);
    gr_json_add_string(root, "file", rec->path);
    gr_json_add_string(root, "format", rec->format);
    gr_json_add_string(root, "provenance", gr_recording_provenance_name(rec->provenance));
    gr_json_add_string(root, "source", rec->source);
    gr_json_add_number(root, "file_fs_hz", rec->fs_hz);
    gr_json_add_int(root, "file_frames", (long)rec->frames);
    gr_json_add_number(root, "duration_s", (double)rec->frames / rec->fs_hz);
    gr_json_add_number(root, "fs_hz", r->a->fs_hz);
    gr_json_add_int(root, "nfft", (long)r->a->nfft);
    gr_json_add_int(root, "lines", (long)r->a->lines);
    gr_json_add_number(root, "df_hz", r->a->df_hz);
    gr_json_add_int(root, "averages", (long)r->a->averages);
    gr_json_add_number(root, "overlap", r->a->overlap);
    gr_json_add_number(root, "noise_dof", r->a->dof);
    gr_json_add_number(root, "false_alarm_per_line", GR_DETECT_ALPHA);
    gr_json_add_string(root, "window", "hann");
    gr_json_add_string(root, "averaging", "linear");
    gr_json_add_bool(root, "resampled", r->a->resampled);
    gr_json_add_int(root, "pinion_teeth", r->teeth);
    gr_json_add_number(root, "speed_rpm", r->rpm);
    gr_json_add_number(root, "mesh_freq_hz", r->mesh_hz);
    gr_json_add_number(root, "shaft_freq_hz", r->shaft_hz);
    const gr_speed_info *sp = &r->a->speed;
    gr_json *sj = gr_json_add_object(root, "speed");
    gr_json_add_string(sj, "source", speed_source(sp->source));
    gr_json_add_number(sj, "rpm_mean", sp->rpm_mean);
    gr_json_add_number(sj, "rpm_min", sp->rpm_min);
    gr_json_add_number(sj, "rpm_max", sp->rpm_max);
    gr_json_add_number(sj, "nominal_rpm", sp->nominal_rpm);
    gr_json_add_number(sj, "deviation_rel", sp->deviation_rel);
    gr_json_add_number(sj, "search_rel", sp->search);
    gr_json_add_int(sj, "lines", sp->lines);
    gr_json_add_bool(sj, "orders_labelled", sp->labelled);
    gr_json_add_string(sj, "reason", sp->labelled ? NULL : sp->reason);
    ridge_json(sj, sp);
    profile_json(sj, r->a);
    if (rec->gear[0]) {
        gr_json_add_string(root, "gear", rec->gear);
        gr_json_add_string(root, "condition", rec->condition);
    }
    if (r->cfg.denoise) {
        gr_json *d = gr_json_add_object(root, "denoise");
        gr_json_add_string(d, "wavelet", gr_denoise_wavelet_name(r->cfg.dcfg.family));
        gr_json_add_int(d, "order", r->cfg.dcfg.order);
        gr_json_add_string(d, "threshold", r->cfg.dcfg.rule == GR_THRESHOLD_SOFT ? "soft" : "hard");
        gr_json_add_string(d, "rule", "universal, sigma = median PSD over fs/4..fs/2 (Welch)");
        gr_json_add_int(d, "segment_samples", GR_DENOISE_SEGMENT);
    }
}

static void
channel_json(gr_json *o, const gr_analyze_out *r, size_t c)
{
    const gr_channel_desc *d = &r->rec->ch[c];
    gr_json_add_string(o, "name", d->name);
    gr_json_add_int(o, "channel", d->index);
    gr_json_add_string(o, "location", d->location);
    gr_json_add_string(o, "direction", d->direction);
    gr_json_add_string(o, "unit", gr_recording_accel_unit_name(d->unit));
    gr_json_add_string(o, "amp_unit", gr_recording_accel_unit_name(d->unit));
    gr_json_add_string(o, "quantity",
                       gr_recording_unit_is_velocity(d->unit) ? "velocity" : "acceleration");
    gr_json_add_number(o, "mesh_freq_hz", r->mesh_hz);
    gr_json_add_int(o, "clipped_samples", (long)r->a->clipped[c]);
    if (r->cfg.tsa)
        tsa_json(gr_json_add_object(o, "tsa"), r->a->tsa[c]);
    if (r->a->order_spectrum) {
        gr_json *os = gr_json_add_object(o, "order_spectrum");
        gr_json_add_int(os, "points_per_rev", (long)r->a->order_points_per_rev);
        gr_json_add_int(os, "revolutions_per_block", (long)r->a->order_revs_per_block);
        gr_json_add_number(os, "orders_per_line", 1.0 / (double)r->a->order_revs_per_block);
        gr_json_add_int(os, "averages", (long)r->a->order_averages);
        gr_json_add_string(os, "shaft", r->rec->tacho_shaft ? "wheel" : "pinion");
    }
    harmonics_json(o, &r->a->raw[c], r->a->rms_raw[c], d->unit);
    if (r->cfg.denoise) {
        gr_json *dn = gr_json_add_object(o, "denoised");
        add_accel(dn, "noise_sigma", d->unit, r->a->sigma[c]);
        harmonics_json(dn, &r->a->den[c], r->a->rms_den[c], d->unit);
    }
}

gr_json *
gr_analyze_out_json(const gr_analyze_out *r)
{
    gr_json *root = gr_json_object();
    if (!root)
        return NULL;
    recording_json(root, r);
    gr_json *chs = gr_json_add_array(root, "channels");
    for (size_t c = 0; c < r->rec->nch; c++)
        channel_json(gr_json_add_object(chs, NULL), r, c);
    gr_json *wa = gr_json_add_array(root, "warnings");
    for (size_t i = 0; i < r->a->nwarnings; i++)
        gr_json_add_string(wa, NULL, r->a->warnings[i]);
    return root;
}

int
gr_analyze_out_write_json(const gr_analyze_out *r, FILE *f)
{
    gr_json *root = gr_analyze_out_json(r);
    if (!root)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", r->rec->sidecar);
    int rc = gr_json_write(root, f);
    gr_json_destroy(root);
    return rc;
}

/* ---- text ---- */

/* One pass (raw, or denoised) of channel c: its RMS, the harmonics table, share, dominance. */
static void
pass_text(FILE *f, const gr_analyze_out *r, size_t c, int pass)
{
    const gr_recording *rec = r->rec;
    const char *u = gr_recording_accel_unit_name(rec->ch[c].unit);
    const gr_harmonics *h = pass ? &r->a->den[c] : &r->a->raw[c];
    fprintf(f, "%s (%s, %s)%s: RMS %.5g %s, 0-%g Hz RMS %.5g %s\n", rec->ch[c].name,
            rec->ch[c].location, rec->ch[c].direction, pass ? " denoised" : "",
            pass ? r->a->rms_den[c] : r->a->rms_raw[c], u, h->band_hz, h->band_rms, u);
    fprintf(f, "  %-5s %12s %14s %14s %14s\n", "order", "freq [Hz]", "peak", "rms", "band rms");
    for (size_t k = 0; k < h->n; k++) {
        const gr_harmonic *g = &h->h[k];
        if (g->found)
            fprintf(f, "  %-5d %12.3f %14.6g %14.6g %14.6g%s%s\n", g->order, g->freq_hz,
                    g->amp_peak, g->amp_rms, g->amp_band_rms,
                    g->above_floor         ? ""
                    : r->a->speed.labelled ? "  not above the noise floor"
                                           : "  not labelled",
                    g->in_rolloff ? "  (in the anti-alias roll-off, above fs/2.56)" : "");
        else
            fprintf(f, "  %-5d %12s %14s %14s %14s\n", g->order, "beyond fs/2", "-", "-", "-");
    }
    /* Never "nan": a share or a verdict that cannot be had is said in words. */
    if (isfinite(h->share_1x_2x))
        fprintf(f, "  1x+2x share of the 0-%g Hz energy %.3f", h->band_hz, h->share_1x_2x);
    else
        fprintf(f, "  1x+2x share of the 0-%g Hz energy: none (%s)", h->band_hz,
                h->band_rms > 0 ? "1x and 2x outside the band" : "no energy in the band");
    fprintf(f, "; dominant %s\n",
            h->dominant ? dominant_name(h->dominant) : "unknown (no line above the noise floor)");
    if (!pass && r->a->order_spectrum) {
        fprintf(f, "  peak from the order spectrum (%s):", speed_source(r->a->speed.source));
        for (size_t k = 0; k < h->n; k++)
            fprintf(f, " %dx %.6g", h->h[k].order, h->h[k].amp_order_peak);
        fprintf(f, "\n");
    }
}

/* The ridge's frames and what the profile is at the ends, in words. */
static void
ridge_text(FILE *f, const gr_speed_info *sp)
{
    fprintf(f,
            "ridge: frames of %.3g revolutions (%.4g s, every %.4g s): %zu of %zu used, %zu "
            "dropped as outliers, %zu without a consistent comb\n",
            sp->ridge_frame_revs, sp->ridge_frame_s, sp->ridge_hop_s, sp->ridge_kept,
            sp->ridge_frames, sp->ridge_outliers, sp->ridge_no_comb);
    if (isfinite(sp->ridge_from_s))
        fprintf(f,
                "ridge: profile %.4g-%.4g s of %.4g s, frames' middles %.4g-%.4g s, continued "
                "as straight lines at the end slopes over %.4g s and %.4g s\n\n",
                sp->ridge_from_s, sp->ridge_to_s, sp->ridge_duration_s, sp->ridge_first_s,
                sp->ridge_last_s, sp->ridge_first_s - sp->ridge_from_s,
                sp->ridge_to_s - sp->ridge_last_s);
    else
        fprintf(f, "ridge: no profile\n\n");
}

void
gr_analyze_out_text(const gr_analyze_out *r, FILE *f)
{
    const gr_recording *rec = r->rec;
    fprintf(f, "%s: %s, %s, %lld frames at %g Hz (%.1f s)\n", rec->sidecar, rec->format,
            gr_recording_provenance_name(rec->provenance), rec->frames, rec->fs_hz,
            (double)rec->frames / rec->fs_hz);
    fprintf(f, "analysis: %g Hz%s, N %zu, %zu lines of %g Hz, Hann, %zu averages (%g %% overlap)\n",
            r->a->fs_hz, r->a->resampled ? " (resampled)" : "", r->a->nfft, r->a->lines,
            r->a->df_hz, r->a->averages, 100 * r->a->overlap);
    fprintf(f, "mesh: %d teeth at %g rpm, f_mesh %.4f Hz, f_shaft %.4f Hz\n", r->teeth, r->rpm,
            r->mesh_hz, r->shaft_hz);
    const gr_speed_info *sp = &r->a->speed;
    if (!sp->labelled)
        fprintf(f, "speed: orders not labelled (%s)\n\n", sp->reason);
    else
        fprintf(f, "speed: %.2f rpm (%s, %+.2f %% from the sidecar's), f_mesh %.4f Hz\n\n",
                sp->rpm_mean, speed_source(sp->source), 100 * sp->deviation_rel,
                gr_rpm_to_mesh_hz(r->teeth, sp->rpm_mean));
    if (sp->ridge)
        ridge_text(f, sp);
    if (r->a->profile_t_s) { /* its own range: with the ridge for the TSA alone, sp is not it */
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < r->a->profile_n; i++) {
            lo = fmin(lo, r->a->profile_rpm[i]);
            hi = fmax(hi, r->a->profile_rpm[i]);
        }
        fprintf(f,
                "speed profile (%s): %zu points, %.2f-%.2f rpm over %.4g-%.4g s (in --json: "
                "speed.profile)\n\n",
                speed_source(r->a->profile_source), r->a->profile_n, lo, hi, r->a->profile_t_s[0],
                r->a->profile_t_s[r->a->profile_n - 1]);
    }
    for (size_t c = 0; c < rec->nch; c++) {
        for (int pass = 0; pass < (r->cfg.denoise ? 2 : 1); pass++)
            pass_text(f, r, c, pass);
        for (int k = 0; r->cfg.tsa && k < 2; k++) {
            const gr_shaft_tsa *t = &r->a->tsa[c][k];
            if (t->done)
                fprintf(f,
                        "  TSA %s (%d teeth, %zu revolutions): FM0 %.4g, FM4 %.4g, NA4 %.4g, "
                        "M6A %.4g, M8A %.4g, ER %.4g, SLF %.4g\n",
                        k ? "wheel" : "pinion", t->teeth, t->revolutions, t->ind.fm0, t->ind.fm4,
                        t->ind.na4, t->ind.m6a, t->ind.m8a, t->ind.er, t->ind.slf);
        }
    }
    for (size_t i = 0; i < r->a->nwarnings; i++) {
        fputs("warning: ", f);
        gr_error_fputs_escaped(r->a->warnings[i], f);
        fputc('\n', f);
    }
}

/* ---- CSV ---- */

/* A unit fit for a column name: "m/s^2" -> "m_s2", "mm/s" -> "mm_s". */
static const char *
unit_tag(gr_accel_unit u)
{
    return gr_recording_unit_tag(u);
}

/* The PSD's unit as a column suffix: the unit squared per hertz. */
static const char *
psd_tag(gr_accel_unit u)
{
    return u == GR_UNIT_G      ? "g2_per_hz"
           : u == GR_UNIT_M_S  ? "m2_s2_per_hz"
           : u == GR_UNIT_MM_S ? "mm2_s2_per_hz"
                               : "m2_s4_per_hz";
}

void
gr_analyze_out_csv_write(const gr_analyze_out *r, gr_spec_scaling sc, const double *vals, FILE *f)
{
    const gr_recording *rec = r->rec;
    size_t nl = r->a->lines + 1, ncol = rec->nch * (r->cfg.denoise ? 2 : 1);
    const char *what = sc == GR_SPEC_AMP_RMS ? "amp_rms" : sc == GR_SPEC_PSD ? "psd" : "amp_peak";
    fprintf(f, "freq_hz");
    for (size_t k = 0; k < ncol; k++) {
        const gr_channel_desc *d = &rec->ch[k % rec->nch];
        const char *u = unit_tag(d->unit);
        if (sc == GR_SPEC_PSD) /* (m/s^2)^2/Hz, g^2/Hz, (mm/s)^2/Hz, ... */
            fprintf(f, ",%s%s_%s_%s", d->name, k >= rec->nch ? "_denoised" : "", what,
                    psd_tag(d->unit));
        else
            fprintf(f, ",%s%s_%s_%s", d->name, k >= rec->nch ? "_denoised" : "", what, u);
    }
    fprintf(f, "\n");
    for (size_t i = 0; i < nl; i++) {
        fprintf(f, "%.17g", (double)i * r->a->df_hz);
        for (size_t k = 0; k < ncol; k++)
            fprintf(f, ",%.9g", vals[k * nl + i]);
        fprintf(f, "\n");
    }
}

int
gr_analyze_out_csv(const gr_analyze_out *r, gr_spec_scaling sc, const char *path)
{
    const gr_recording *rec = r->rec;
    size_t nl = r->a->lines + 1, ncol = rec->nch * (r->cfg.denoise ? 2 : 1);
    double *vals = gr_malloc(nl * ncol * sizeof *vals);
    if (!vals)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", path);
    int rc = GR_OK;
    for (size_t c = 0; c < rec->nch && rc == GR_OK; c++) {
        rc = gr_analysis_spectrum(r->an, c, false, sc, vals + c * nl, nl);
        if (rc == GR_OK && r->cfg.denoise)
            rc = gr_analysis_spectrum(r->an, c, true, sc, vals + (rec->nch + c) * nl, nl);
    }
    gr_outfile *o = rc == GR_OK ? gr_outfile_open(path) : NULL;
    if (!o) {
        free(vals);
        return rc == GR_OK ? GR_EIO : rc;
    }
    gr_analyze_out_csv_write(r, sc, vals, gr_outfile_stream(o));
    free(vals);
    return gr_outfile_commit(o);
}

void
gr_analyze_out_schema(FILE *f)
{
    fprintf(f, "%-10s %-23s %-7s %-9s %s\n", "section", "key", "type", "required", "meaning");
    for (size_t i = 0; i < gr_recording_schema_len; i++) {
        const gr_key_spec *k = &gr_recording_schema[i];
        const char *type = k->type == GR_KEY_REAL     ? "real"
                           : k->type == GR_KEY_INT    ? "int"
                           : k->type == GR_KEY_CHOICE ? "choice"
                                                      : "text";
        fprintf(f, "%-10s %-23s %-7s %-9s %s%s%s\n", k->section, k->key, type,
                (k->flags & GR_KEY_REQUIRED) ? "required" : "optional",
                k->type == GR_KEY_CHOICE ? k->choices : "", k->type == GR_KEY_CHOICE ? ": " : "",
                k->help);
    }
}

/* ---- several recordings: the summary CSV ---- */

/* One row of the summary: recording's channel c, or (r NULL) the failure with err. */
typedef struct {
    const char *sidecar;
    const gr_analyze_out *r;
    const char *err;
    size_t c;
} row;

/* A cell's text: NULL for an empty cell, else text (in buf or elsewhere). */
typedef const char *(*cell_fn)(const row *w, char *buf, size_t n);

static const gr_channel_desc *
ch_of(const row *w)
{
    return &w->r->rec->ch[w->c];
}

static const char *
cell_recording(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    return w->sidecar;
}

static const char *
cell_file(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    return w->r ? w->r->rec->path : NULL;
}

static const char *
cell_format(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    return w->r ? w->r->rec->format : NULL;
}

static const char *
cell_channel(const row *w, char *buf, size_t n)
{
    return w->r ? (snprintf(buf, n, "%d", ch_of(w)->index), buf) : NULL;
}

static const char *
cell_name(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    return w->r ? ch_of(w)->name : NULL;
}

static const char *
cell_unit(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    return w->r ? gr_recording_accel_unit_name(ch_of(w)->unit) : NULL;
}

static const char *
cell_fs(const row *w, char *buf, size_t n)
{
    return w->r ? (snprintf(buf, n, "%.17g", w->r->a->fs_hz), buf) : NULL;
}

static const char *
cell_frames(const row *w, char *buf, size_t n)
{
    return w->r ? (snprintf(buf, n, "%lld", w->r->rec->frames), buf) : NULL;
}

static const char *
cell_mesh(const row *w, char *buf, size_t n)
{
    return w->r ? (snprintf(buf, n, "%.17g", w->r->mesh_hz), buf) : NULL;
}

/* The `_m_s2` columns hold accelerations only, the `_m_s` ones velocities only (in m/s): a
 * channel's values go to the pair of its quantity, the other pair stays empty. */
static bool
in_quantity(const row *w, bool velocity)
{
    return w->r && gr_recording_unit_is_velocity(ch_of(w)->unit) == velocity;
}

static const char *
rms_cell(const row *w, bool velocity, char *buf, size_t n)
{
    if (!in_quantity(w, velocity))
        return NULL;
    snprintf(buf, n, "%.9g", gr_recording_unit_to_si(ch_of(w)->unit, w->r->a->rms_raw[w->c]));
    return buf;
}

static const char *
cell_rms(const row *w, char *buf, size_t n)
{
    return rms_cell(w, false, buf, n);
}

static const char *
cell_rms_v(const row *w, char *buf, size_t n)
{
    return rms_cell(w, true, buf, n);
}

/* Mesh order k (1 or 2) when it was found: its peak amplitude [m/s^2, or m/s for a
 * velocity] or frequency [Hz]. */
static const char *
harmonic_cell(const row *w, int k, bool amp, char *buf, size_t n)
{
    if (!w->r)
        return NULL;
    const gr_harmonics *h = &w->r->a->raw[w->c];
    const gr_harmonic *g = k <= (int)h->n ? &h->h[k - 1] : NULL;
    if (!g || !g->found)
        return NULL;
    snprintf(buf, n, "%.9g",
             amp ? gr_recording_unit_to_si(ch_of(w)->unit, g->amp_peak) : g->freq_hz);
    return buf;
}

static const char *
cell_amp_1x(const row *w, char *buf, size_t n)
{
    return in_quantity(w, false) ? harmonic_cell(w, 1, true, buf, n) : NULL;
}

static const char *
cell_amp_1x_v(const row *w, char *buf, size_t n)
{
    return in_quantity(w, true) ? harmonic_cell(w, 1, true, buf, n) : NULL;
}

static const char *
cell_amp_2x_v(const row *w, char *buf, size_t n)
{
    return in_quantity(w, true) ? harmonic_cell(w, 2, true, buf, n) : NULL;
}

static const char *
cell_freq_1x(const row *w, char *buf, size_t n)
{
    return harmonic_cell(w, 1, false, buf, n);
}

static const char *
cell_amp_2x(const row *w, char *buf, size_t n)
{
    return in_quantity(w, false) ? harmonic_cell(w, 2, true, buf, n) : NULL;
}

static const char *
cell_freq_2x(const row *w, char *buf, size_t n)
{
    return harmonic_cell(w, 2, false, buf, n);
}

static const char *
cell_share(const row *w, char *buf, size_t n)
{
    if (!w->r || !isfinite(w->r->a->raw[w->c].share_1x_2x))
        return NULL;
    snprintf(buf, n, "%.6g", w->r->a->raw[w->c].share_1x_2x);
    return buf;
}

static const char *
cell_dominant(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    if (!w->r)
        return NULL;
    int d = w->r->a->raw[w->c].dominant;
    return d ? dominant_name(d) : "unknown";
}

static const char *
cell_status(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    return w->r ? "ok" : "failed";
}

static const char *
cell_error(const row *w, char *buf, size_t n)
{
    (void)buf, (void)n;
    return w->r ? NULL : w->err;
}

/* The summary's columns: the header and every row come from here. */
static const struct {
    const char *name;
    bool quoted; /* in double quotes (paths and messages hold commas and quotes) */
    cell_fn cell;
} batch_fields[] = {
    {"recording", true, cell_recording},
    {"file", true, cell_file},
    {"format", true, cell_format},
    {"channel", false, cell_channel},
    {"name", false, cell_name},
    {"unit", false, cell_unit},
    {"fs_hz", false, cell_fs},
    {"frames", false, cell_frames},
    {"mesh_freq_hz", false, cell_mesh},
    {"rms_m_s2", false, cell_rms},
    {"amp_1x_m_s2", false, cell_amp_1x},
    {"freq_1x_hz", false, cell_freq_1x},
    {"amp_2x_m_s2", false, cell_amp_2x},
    {"freq_2x_hz", false, cell_freq_2x},
    {"share_1x_2x", false, cell_share},
    {"dominant", false, cell_dominant},
    {"status", false, cell_status},
    {"error", true, cell_error},
    {"rms_m_s", false, cell_rms_v},
    {"amp_1x_m_s", false, cell_amp_1x_v},
    {"amp_2x_m_s", false, cell_amp_2x_v},
};
#define NFIELDS (sizeof batch_fields / sizeof batch_fields[0])

void
gr_analyze_out_batch_header(FILE *f)
{
    for (size_t i = 0; i < NFIELDS; i++)
        fprintf(f, "%s%s", i ? "," : "", batch_fields[i].name);
    fprintf(f, "\n");
}

/* A CSV field in double quotes, quotes inside doubled, newlines as blanks. */
static void
put_quoted(FILE *f, const char *s)
{
    fputc('"', f);
    for (const char *p = s; *p; p++) {
        if (*p == '"')
            fputc('"', f);
        fputc(*p == '\n' ? ' ' : *p, f);
    }
    fputc('"', f);
}

static void
put_row(FILE *f, const row *w)
{
    char buf[64];
    for (size_t i = 0; i < NFIELDS; i++) {
        const char *s = batch_fields[i].cell(w, buf, sizeof buf);
        if (i)
            fputc(',', f);
        if (s && batch_fields[i].quoted)
            put_quoted(f, s);
        else if (s)
            fputs(s, f);
    }
    fputc('\n', f);
}

void
gr_analyze_out_batch_rows(FILE *f, const char *sidecar, const gr_analyze_out *r, const char *err)
{
    row w = {sidecar, r, err, 0};
    if (!r) {
        put_row(f, &w);
        return;
    }
    for (w.c = 0; w.c < r->rec->nch; w.c++)
        put_row(f, &w);
}

typedef struct {
    char *rows; /* the recording's CSV rows (open_memstream) */
    size_t len;
    int rc;
    char err[1024]; /* gr_error_msg() of a failure */
} batch_slot;

struct gr_analyze_out_batch {
    size_t n;
    batch_slot *slot;
};

/* One recording's analysis into its slot: a row per channel, or the failure's message. */
static void
batch_one(const char *sidecar, const gr_analysis_cfg *cfg, batch_slot *b)
{
    gr_analyze_out r;
    b->rc = gr_analyze_out_run(sidecar, cfg, &r);
    if (b->rc != GR_OK)
        snprintf(b->err, sizeof b->err, "%s", gr_error_msg());
    FILE *f = open_memstream(&b->rows, &b->len);
    if (f) {
        gr_analyze_out_batch_rows(f, sidecar, b->rc == GR_OK ? &r : NULL, b->err);
        if (fclose(f) != 0) {
            free(b->rows);
            f = NULL;
        }
    }
    if (!f) {
        b->rows = NULL;
        b->len = 0;
        b->rc = gr_error(GR_ENOMEM, "out of memory for the summary: '%s'", sidecar);
        snprintf(b->err, sizeof b->err, "%s", gr_error_msg());
    }
    gr_analyze_out_free(&r);
}

int
gr_analyze_out_batch_run(char *const *sidecars, size_t n, const gr_analysis_cfg *cfg,
                         gr_analyze_out_batch **out)
{
    gr_analyze_out_batch *b = gr_calloc(1, sizeof *b);
    if (b)
        b->slot = gr_calloc(n ? n : 1, sizeof *b->slot);
    if (!b || !b->slot) {
        free(b);
        *out = NULL;
        return gr_error(GR_ENOMEM, "out of memory for %zu recordings", n);
    }
    b->n = n;
#pragma omp parallel for schedule(dynamic, 1)
    for (long i = 0; i < (long)n; i++)
        batch_one(sidecars[i], cfg, &b->slot[i]);
    *out = b;
    return GR_OK;
}

size_t
gr_analyze_out_batch_failed(const gr_analyze_out_batch *b)
{
    size_t failed = 0;
    for (size_t i = 0; i < b->n; i++)
        failed += b->slot[i].rc != GR_OK;
    return failed;
}

const char *
gr_analyze_out_batch_error(const gr_analyze_out_batch *b, size_t i)
{
    return b->slot[i].rc == GR_OK ? NULL : b->slot[i].err;
}

void
gr_analyze_out_batch_csv(const gr_analyze_out_batch *b, FILE *f)
{
    gr_analyze_out_batch_header(f);
    for (size_t i = 0; i < b->n; i++)
        if (b->slot[i].rows)
            fwrite(b->slot[i].rows, 1, b->slot[i].len, f);
}

void
gr_analyze_out_batch_destroy(gr_analyze_out_batch *b)
{
    if (!b)
        return;
    for (size_t i = 0; i < b->n; i++)
        free(b->slot[i].rows);
    free(b->slot);
    free(b);
}
