/* src/signal/analysis.c: one recording through spectra, denoising and harmonics, in blocks.
 *
 * The recording is read READ_FRAMES frames at a time; the frames go (through the
 * resampler when the rate needs it) to every channel's spectrum, RMS sums and denoiser,
 * and the denoiser's output to a second spectrum. After the last block the denoisers and
 * the resampler are drained, and the harmonics are read off each averaged spectrum. See
 * analysis.h for the choice of rate.
 */
#include "gearrig/analysis.h"

#include "gearrig/alloc.h"
#include "gearrig/error.h"
#include "gearrig/resample.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DF_HZ (GR_SPECTRUM_FS_HZ / GR_SPECTRUM_NFFT) /* 0.5 Hz, the paper's line spacing */
#define READ_FRAMES 4096
/* Spectrum points held at once over all channels (raw and denoised), about 36 bytes each
 * (block, window, FFT input, half-spectrum output and sums): 2^26, ~2.4 GB, the most one
 * spectrum may have (spectrum.c), so that what one channel may do, all channels together may.
 * Without it a header could ask for blocks that the machine cannot hold: 8 channels at
 * 2^25 Hz (blocks of 2 fs points) would want 8 x 2.4 GB before the first sample is read. */
#define MAX_POINTS_HELD ((size_t)1 << 26)

typedef struct {
    double n, sum, sumsq, shift; /* sums of x - shift (the first sample): no cancellation */
} moments;

static void
moments_add(moments *m, const double *x, size_t n, size_t stride)
{
    if (m->n == 0 && n > 0)
        m->shift = x[0];
    double s = 0, q = 0;
    for (size_t i = 0; i < n; i++) {
        double d = x[i * stride] - m->shift;
        s += d;
        q += d * d;
    }
    m->n += (double)n;
    m->sum += s;
    m->sumsq += q;
}

/* RMS about the mean (accelerometers carry offsets that are not vibration). */
static double
moments_rms(const moments *m)
{
    if (m->n == 0)
        return NAN;
    double mean = m->sum / m->n, var = m->sumsq / m->n - mean * mean;
    return sqrt(var > 0 ? var : 0);
}

typedef struct {
    gr_analysis *a;
    size_t ch;
} den_ctx;

struct gr_analysis {
    gr_analysis_result r;
    gr_spectrum *raw[GR_REC_MAX_CHANNELS], *den[GR_REC_MAX_CHANNELS];
    gr_denoiser *dn[GR_REC_MAX_CHANNELS];
    den_ctx ctx[GR_REC_MAX_CHANNELS];
    moments m_raw[GR_REC_MAX_CHANNELS], m_den[GR_REC_MAX_CHANNELS];
    gr_resampler *rs;
};

static void
warn(gr_analysis_result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void
warn(gr_analysis_result *r, const char *fmt, ...)
{
    if (r->nwarnings == GR_ANALYSIS_MAX_WARNINGS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->warnings[r->nwarnings++], sizeof r->warnings[0], fmt, ap);
    va_end(ap);
}

static int
den_sink(void *user, const double *y, size_t n)
{
    den_ctx *c = user;
    moments_add(&c->a->m_den[c->ch], y, n, 1);
    return gr_spectrum_push(c->a->den[c->ch], y, n, 1);
}

/* Frames at the analysis rate, interleaved. */
static int
feed(void *user, const double *x, size_t n)
{
    gr_analysis *a = user;
    size_t nch = a->r.nch;
    for (size_t c = 0; c < nch; c++) {
        int rc = gr_spectrum_push(a->raw[c], x + c, n, nch);
        if (rc != GR_OK)
            return rc;
        moments_add(&a->m_raw[c], x + c, n, nch);
        if (a->dn[c] && (rc = gr_denoiser_push(a->dn[c], x + c, n, nch)) != GR_OK)
            return rc;
    }
    a->r.frames += (long long)n;
    return GR_OK;
}

void
gr_analysis_free(gr_analysis *a)
{
    if (!a)
        return;
    for (size_t c = 0; c < GR_REC_MAX_CHANNELS; c++) {
        gr_spectrum_destroy(a->raw[c]);
        gr_spectrum_destroy(a->den[c]);
        gr_denoiser_destroy(a->dn[c]);
    }
    gr_resampler_destroy(a->rs);
    free(a);
}

const gr_analysis_result *
gr_analysis_get(const gr_analysis *a)
{
    return &a->r;
}

int
gr_analysis_spectrum(const gr_analysis *a, size_t ch, bool denoised, gr_spec_scaling sc,
                     double *out, size_t n)
{
    if (ch >= a->r.nch || (denoised && !a->den[ch]))
        return gr_error(GR_EINVAL, "analysis: no %s spectrum for channel %zu: '%s'",
                        denoised ? "denoised" : "raw", ch + 1, "analysis");
    return gr_spectrum_result(denoised ? a->den[ch] : a->raw[ch], sc, out, n);
}

/* The rate, the block and the lines, decided before any sample is read. */
static int
plan(const gr_recording *rec, const gr_analysis_cfg *cfg, gr_analysis_result *r)
{
    double n_own = rec->fs_hz / DF_HZ;
    bool own = !cfg->force_resample && fabs(n_own - nearbyint(n_own)) < 1e-9 * n_own
               && n_own >= 16;
    /* libsamplerate converts by at most 256: below 4096 / 256 = 16 Hz (the SpectraQuest
     * example's fs_hz = 1, cycles per sample) there is no 0.5 Hz analysis to make. The
     * report reads such a recording its own way (src/report/report_run.c). */
    double fs_min_hz = GR_SPECTRUM_FS_HZ / 256.0;
    if (!own && rec->fs_hz < fs_min_hz)
        return gr_error(GR_EINVAL, "sample rate too low to analyse: %g Hz, need >= %g Hz "
                        "(or >= %g Hz with whole %g Hz lines): '%s'", rec->fs_hz, fs_min_hz,
                        16 * DF_HZ, DF_HZ, rec->sidecar);
    r->resampled = !own;
    r->fs_hz = own ? rec->fs_hz : GR_SPECTRUM_FS_HZ;
    r->nfft = own ? (size_t)nearbyint(n_own) : GR_SPECTRUM_NFFT;
    r->df_hz = r->fs_hz / (double)r->nfft;
    if (cfg->lines < 1)
        return gr_error(GR_EINVAL, "analysis: at least one line must be shown: '%zu'", cfg->lines);
    r->lines = cfg->lines;
    r->overlap = cfg->overlap;
    if (r->lines > r->nfft / 2) {
        r->lines = r->nfft / 2;
        warn(r, "the analysis rate %g Hz shows only %zu lines (0-%g Hz), not %zu", r->fs_hz,
             r->lines, (double)r->lines * r->df_hz, cfg->lines);
    }
    if (r->resampled)
        warn(r, "resampled from %g Hz to %g Hz (libsamplerate, best sinc)%s", rec->fs_hz,
             r->fs_hz, cfg->force_resample ? " as asked" : ": fs / 0.5 Hz is not whole");
    size_t spectra = rec->nch * (cfg->denoise ? 2 : 1);
    if ((double)r->nfft * (double)spectra > (double)MAX_POINTS_HELD)
        return gr_error(GR_EINVAL, "analysis: %zu spectra of %zu points (%zu channels at %g Hz) "
                        "would hold %.3g points, more than %zu (about %.1f GB): '%s'", spectra,
                        r->nfft, rec->nch, r->fs_hz, (double)r->nfft * (double)spectra,
                        MAX_POINTS_HELD, 36.0 * (double)MAX_POINTS_HELD / 1e9, rec->path);
    double frames_a = (double)rec->frames * r->fs_hz / rec->fs_hz;
    if (frames_a < (double)r->nfft)
        return gr_error(GR_EINVAL, "recording is shorter than one %zu-point block at %g Hz "
                        "(%lld frames, %.6g s; %.0f frames, %.6g s needed): '%s'", r->nfft,
                        r->fs_hz, rec->frames, (double)rec->frames / rec->fs_hz,
                        ceil((double)r->nfft * rec->fs_hz / r->fs_hz),
                        (double)r->nfft / r->fs_hz, rec->path);
    return GR_OK;
}

static int
read_all(gr_analysis *a, const gr_recording *rec, gr_rec_reader *rd)
{
    double *buf = gr_malloc(READ_FRAMES * rec->nch * sizeof *buf);
    if (!buf)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", rec->path);
    int rc = GR_OK;
    for (;;) {
        size_t got = 0;
        if ((rc = gr_rec_reader_read(rd, buf, READ_FRAMES, &got)) != GR_OK || got == 0)
            break;
        rc = a->rs ? gr_resampler_push(a->rs, buf, got) : feed(a, buf, got);
        if (rc != GR_OK)
            break;
    }
    free(buf);
    if (rc == GR_OK && a->rs)
        rc = gr_resampler_finish(a->rs);
    for (size_t c = 0; c < rec->nch && rc == GR_OK; c++)
        if (a->dn[c])
            rc = gr_denoiser_finish(a->dn[c]);
    return rc;
}

int
gr_analysis_run(const gr_recording *rec, const gr_analysis_cfg *cfg, gr_analysis **out)
{
    *out = NULL;
    gr_analysis *a = gr_calloc(1, sizeof *a);
    if (!a)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", rec->path);
    gr_analysis_result *r = &a->r;
    r->nch = rec->nch;
    for (size_t i = 0; i < rec->nwarnings; i++)
        warn(r, "%s", rec->warnings[i]);
    gr_rec_reader *rd = NULL;
    double *amp = NULL;
    int rc = plan(rec, cfg, r);
    gr_spectrum_cfg sc = {r->fs_hz, r->nfft, cfg->overlap};
    for (size_t c = 0; c < rec->nch && rc == GR_OK; c++) {
        if (!(a->raw[c] = gr_spectrum_create(&sc)))
            rc = GR_ENOMEM;
        if (rc == GR_OK && cfg->denoise) {
            a->ctx[c] = (den_ctx){a, c};
            if (!(a->den[c] = gr_spectrum_create(&sc))
                || !(a->dn[c] = gr_denoiser_create(&cfg->dcfg, den_sink, &a->ctx[c])))
                rc = GR_EINVAL;
        }
    }
    if (rc == GR_OK && r->resampled
        && !(a->rs = gr_resampler_create(rec->fs_hz, r->fs_hz, rec->nch, feed, a)))
        rc = GR_EINVAL;
    if (rc == GR_OK && !(rd = gr_rec_reader_open(rec)))
        rc = GR_EIO;
    if (rc == GR_OK)
        rc = read_all(a, rec, rd);
    size_t nb = r->nfft / 2 + 1;
    if (rc == GR_OK && !(amp = gr_malloc(nb * sizeof *amp)))
        rc = gr_error(GR_ENOMEM, "out of memory: '%s'", rec->path);
    gr_harmonics_cfg hc = GR_HARMONICS_DEFAULTS(cfg->mesh_hz, cfg->shaft_hz);
    hc.orders = cfg->orders;
    hc.sidebands = cfg->sidebands;
    hc.speed_tol = cfg->speed_tol;
    hc.band_hz = (double)r->lines * r->df_hz;
    if (rc == GR_OK)
        r->averages = gr_spectrum_averages(a->raw[0]);
    for (size_t c = 0; c < rec->nch && rc == GR_OK; c++) {
        for (int pass = 0; pass < (cfg->denoise ? 2 : 1) && rc == GR_OK; pass++) {
            rc = gr_spectrum_result(pass ? a->den[c] : a->raw[c], GR_SPEC_AMP_PEAK, amp, nb);
            if (rc == GR_OK)
                rc = gr_harmonics_find(amp, nb, r->df_hz, &hc, pass ? &r->den[c] : &r->raw[c]);
        }
        r->rms_raw[c] = moments_rms(&a->m_raw[c]);
        r->rms_den[c] = cfg->denoise ? moments_rms(&a->m_den[c]) : NAN;
        r->sigma[c] = a->dn[c] ? gr_denoiser_sigma(a->dn[c]) : NAN;
        if (r->rms_raw[c] == 0) /* every sample equal: the sums about the first are 0 */
            warn(r, "channel '%s' is constant (%g %s throughout): a dead sensor or cable? "
                 "no mesh line is claimed", rec->ch[c].name, a->m_raw[c].shift,
                 gr_accel_unit_name(rec->ch[c].unit));
        else if (!r->raw[c].h[0].in_band && !(r->raw[c].n > 1 && r->raw[c].h[1].in_band))
            warn(r, "channel '%s': 1x and 2x lie outside the 0-%g Hz band: no share of its "
                 "energy", rec->ch[c].name, r->raw[c].band_hz);
        else if (r->raw[c].n > 1 && r->raw[c].h[0].in_band != r->raw[c].h[1].in_band)
            warn(r, "channel '%s': %s lies outside the 0-%g Hz band: the share counts %s alone",
                 rec->ch[c].name, r->raw[c].h[0].in_band ? "2x" : "1x", r->raw[c].band_hz,
                 r->raw[c].h[0].in_band ? "1x" : "2x");
        r->clipped[c] = gr_rec_reader_clipped(rd, c);
        if (r->clipped[c] > 0)
            warn(r, "channel '%s': %lld samples at integer full scale (clipped?)",
                 rec->ch[c].name, r->clipped[c]);
    }
    for (size_t k = 0; rc == GR_OK && k < r->raw[0].n; k++)
        if (!r->raw[0].h[k].found) {
            warn(r, "mesh orders %zu and above lie beyond what %g Hz can show (%g Hz)", k + 1,
                 r->fs_hz, r->fs_hz / 2);
            break;
        }
    free(amp);
    gr_rec_reader_close(rd);
    if (rc != GR_OK) {
        gr_analysis_free(a);
        return rc;
    }
    *out = a;
    return GR_OK;
}
