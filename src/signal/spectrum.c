/* src/signal/spectrum.c: Hann-windowed, averaged spectra (the one file that includes FFTW).
 *
 * Scaling, for the periodic Hann window of N points: S1 = sum w = N / 2 (coherent gain
 * 0.5) and S2 = sum w^2 = 3 N / 8. A sine A cos(2 pi k0 n / N + phi) on bin k0 gives
 * |X[k0]| = A S1 / 2, so the one-sided peak amplitude is 2 |X| / S1 (DC and Nyquist:
 * |X| / S1, their energy is not split with a mirror bin). The PSD is 2 |X|^2 / (fs S2)
 * (DC and Nyquist without the 2): its ENBW N S2 / S1^2 = 1.5 bins. Averaging is of |X|^2
 * (power), so noise does not bias amplitudes the way averaging magnitudes would.
 *
 * Blocks: a linear buffer of RING nfft samples with the block being filled at `start`; when
 * full it is transformed and the next block begins hop later, its last nfft - hop samples
 * moved to the front only when the next block would not fit. hop = nfft - round(overlap
 * nfft), at least 1.
 *
 * Each sample is touched as few times as the arithmetic allows (issue 19): the block mean
 * is four running sums of the samples at positions 0, 1, 2, 3 (mod 4) of the block, and
 * where nfft and hop are multiples of 4 and a sample lies in at most two blocks (overlap
 * <= 50 %) those sums are kept as the samples pass anyway: a new sample is added to its
 * block's sums as it is copied in, and a sample of the overlap to the next block's sums as
 * the window is applied to the present block. Each sum takes the same samples in the same
 * order as a loop over the finished block would, so the mean is the same to the bit; other
 * shapes sum the finished block in that loop.
 */
#include "gearrig/spectrum.h"

#include "gearrig/alloc.h"
#include "gearrig/error.h"
#include "gearrig/units.h"

#include <fftw3.h>

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* Blocks the input buffer holds: the overlap is moved to its front once every RING blocks
 * of input (at 50 % overlap) instead of after every block. */
#define RING 4

typedef double v2d __attribute__((vector_size(2 * sizeof(double)))); /* gcc and clang */

struct gr_spectrum {
    gr_spectrum_cfg cfg;
    size_t hop;
    size_t start; /* where in buf the block being filled begins */
    size_t fill;  /* samples of it in buf */
    size_t navg;
    bool fused;        /* the mean's sums kept as samples pass (the header) */
    double part[4];    /* fused: the sums of the block being filled so far */
    double s1, s2;     /* sum w, sum w^2 */
    double *buf;       /* RING * nfft samples: the block being filled, at start */
    double *win;       /* the window */
    double *in;        /* FFTW input (aligned) */
    fftw_complex *out; /* nfft / 2 + 1 */
    double *acc;       /* sum of |X|^2 per bin */
    fftw_plan plan;
};

void
gr_spectrum_destroy(gr_spectrum *s)
{
    if (!s)
        return;
    if (s->plan) {
        /* FFTW's planner is not thread-safe; `gearrig analyze A.ini B.ini` runs analyses
         * in parallel (only fftw_execute may run beside another call). */
#pragma omp critical(gr_fftw_planner)
        fftw_destroy_plan(s->plan);
    }
    fftw_free(s->in);
    fftw_free(s->out);
    free(s->buf);
    free(s->win);
    free(s->acc);
    free(s);
}

gr_spectrum *
gr_spectrum_create(const gr_spectrum_cfg *cfg)
{
    if (!(cfg->fs_hz > 0 && isfinite(cfg->fs_hz))) {
        gr_error(GR_EINVAL, "spectrum: sample rate must be positive: '%g'", cfg->fs_hz);
        return NULL;
    }
    if (cfg->nfft < 16 || cfg->nfft > (1u << 26)) {
        gr_error(GR_EINVAL, "spectrum: block length must be 16 to 2^26 samples: '%zu'", cfg->nfft);
        return NULL;
    }
    if (!(cfg->overlap >= 0 && cfg->overlap <= 0.9)) {
        gr_error(GR_EINVAL, "spectrum: overlap must be 0 to 0.9: '%g'", cfg->overlap);
        return NULL;
    }
    gr_spectrum *s = gr_calloc(1, sizeof *s);
    if (!s) {
        gr_error(GR_ENOMEM, "out of memory for a spectrum of %zu points: '%s'", cfg->nfft, "fft");
        return NULL;
    }
    size_t n = cfg->nfft, nb = n / 2 + 1;
    s->cfg = *cfg;
    size_t keep = (size_t)llround(cfg->overlap * (double)n);
    s->hop = n - keep > 0 ? n - keep : 1;
    s->fused = n % 4 == 0 && s->hop % 4 == 0 && 2 * s->hop >= n;
    s->buf = gr_malloc(RING * n * sizeof *s->buf);
    s->win = gr_malloc(n * sizeof *s->win);
    s->acc = gr_calloc(nb, sizeof *s->acc);
    s->in = fftw_malloc(n * sizeof *s->in);
    s->out = fftw_malloc(nb * sizeof *s->out);
    if (!s->buf || !s->win || !s->acc || !s->in || !s->out) {
        gr_error(GR_ENOMEM, "out of memory for a spectrum of %zu points: '%s'", n, "fft");
        gr_spectrum_destroy(s);
        return NULL;
    }
    /* FFTW_ESTIMATE: no trial runs, so creating a spectrum costs microseconds, and the
     * plan does not depend on the machine's load (MEASURE gains about 10 % at 8192). */
#pragma omp critical(gr_fftw_planner)
    s->plan = fftw_plan_dft_r2c_1d((int)n, s->in, s->out, FFTW_ESTIMATE);
    if (!s->plan) {
        gr_error(GR_ENOMEM, "FFTW could not plan a transform of %zu points: '%s'", n, "fft");
        gr_spectrum_destroy(s);
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        s->win[i] = 0.5 - 0.5 * cos(2.0 * GR_PI * (double)i / (double)n); /* periodic */
        s->s1 += s->win[i];
        s->s2 += s->win[i] * s->win[i];
    }
    return s;
}

/* |X|^2 of each bin added to its sum, two bins at a time (re^2 + im^2, then the sum: the
 * scalar order). */
static void
add_power(double *restrict acc, const fftw_complex *restrict o, size_t nb)
{
    size_t k = 0;
    for (; k + 2 <= nb; k += 2) {
        v2d a, b, sum;
        memcpy(&a, o[k], sizeof a);
        memcpy(&b, o[k + 1], sizeof b);
        a *= a; /* re^2, im^2 of bin k */
        b *= b;
        v2d re = {a[0], b[0]}, im = {a[1], b[1]};
        memcpy(&sum, acc + k, sizeof sum);
        sum += re + im;
        memcpy(acc + k, &sum, sizeof sum);
    }
    for (; k < nb; k++) {
        v2d z;
        memcpy(&z, o[k], sizeof z);
        z *= z;
        acc[k] += z[0] + z[1];
    }
}

/* in = (x - mean) w, two at a time in a vector of two (gcc's -O2 does not vectorise this loop
 * itself): element by element, each value the scalar loop's to the bit. With next, the
 * samples at hop and after are also added to the next block's four sums (hop a multiple
 * of 4, so a sample's place mod 4 is the same in both blocks). */
static void
window(double *restrict in, const double *restrict x, const double *restrict w, double mean,
       size_t n, size_t hop, double *restrict next)
{
    size_t first = next ? hop : n - n % 2; /* where the pairs end and the fours begin */
    for (size_t i = 0; i < first; i += 2) {
        v2d xv, wv;
        memcpy(&xv, x + i, sizeof xv); /* unaligned loads: start may be odd */
        memcpy(&wv, w + i, sizeof wv);
        xv = (xv - mean) * wv;
        memcpy(in + i, &xv, sizeof xv);
    }
    if (!next) {
        for (size_t i = first; i < n; i++)
            in[i] = (x[i] - mean) * w[i];
        return;
    }
    v2d p01 = {0, 0}, p23 = {0, 0};
    for (size_t i = hop; i < n; i += 4) {
        v2d a, b, wa, wb;
        memcpy(&a, x + i, sizeof a);
        memcpy(&b, x + i + 2, sizeof b);
        memcpy(&wa, w + i, sizeof wa);
        memcpy(&wb, w + i + 2, sizeof wb);
        p01 += a;
        p23 += b;
        a = (a - mean) * wa;
        b = (b - mean) * wb;
        memcpy(in + i, &a, sizeof a);
        memcpy(in + i + 2, &b, sizeof b);
    }
    next[0] = p01[0];
    next[1] = p01[1];
    next[2] = p23[0];
    next[3] = p23[1];
}

static void
process_block(gr_spectrum *s)
{
    size_t n = s->cfg.nfft, nb = n / 2 + 1;
    const double *x = s->buf + s->start;
    double mean;
    if (s->fused) {
        mean = (s->part[0] + s->part[1]) + (s->part[2] + s->part[3]);
    } else {
        /* Four partial sums: one running sum is a chain of dependent additions, and it
         * was the slowest loop of `analyze` (the rest, n mod 4, is summed after). */
        double part[4] = {0, 0, 0, 0};
        size_t n4 = n - n % 4;
        for (size_t i = 0; i < n4; i += 4)
            for (int j = 0; j < 4; j++)
                part[j] += x[i + (size_t)j];
        mean = (part[0] + part[1]) + (part[2] + part[3]);
        for (size_t i = n4; i < n; i++)
            mean += x[i];
    }
    mean /= (double)n;
    window(s->in, x, s->win, mean, n, s->hop, s->fused ? s->part : NULL);
    fftw_execute(s->plan);
    add_power(s->acc, s->out, nb);
    s->navg++;
    /* The block's last nfft - hop samples begin the next one: the buffer holds RING blocks,
     * so that they are moved to its front only when the next block would not fit. */
    s->start += s->hop;
    s->fill = n - s->hop;
    if (s->start + n > RING * n) {
        memmove(s->buf, s->buf + s->start, s->fill * sizeof *s->buf);
        s->start = 0;
    }
}

/* n samples from x (every stride-th) to dst, the place of the block being filled s->fill
 * onwards; fused, each added to the block's sum of its place mod 4. */
static void
copy_in(gr_spectrum *s, double *restrict dst, const double *restrict x, size_t n, size_t stride)
{
    if (!s->fused) {
        if (stride == 1) {
            memcpy(dst, x, n * sizeof *x);
        } else {
            for (size_t i = 0; i < n; i++)
                dst[i] = x[i * stride];
        }
        return;
    }
    size_t i = 0;
    for (; i < n && (s->fill + i) % 4 != 0; i++) {
        dst[i] = x[i * stride];
        s->part[(s->fill + i) % 4] += dst[i];
    }
    double p0 = s->part[0], p1 = s->part[1], p2 = s->part[2], p3 = s->part[3];
    for (; i + 4 <= n; i += 4) {
        double v0 = x[i * stride], v1 = x[(i + 1) * stride], v2 = x[(i + 2) * stride],
               v3 = x[(i + 3) * stride];
        dst[i] = v0;
        dst[i + 1] = v1;
        dst[i + 2] = v2;
        dst[i + 3] = v3;
        p0 += v0;
        p1 += v1;
        p2 += v2;
        p3 += v3;
    }
    s->part[0] = p0;
    s->part[1] = p1;
    s->part[2] = p2;
    s->part[3] = p3;
    for (; i < n; i++) {
        dst[i] = x[i * stride];
        s->part[(s->fill + i) % 4] += dst[i];
    }
}

int
gr_spectrum_push(gr_spectrum *s, const double *x, size_t n, size_t stride)
{
    size_t nfft = s->cfg.nfft;
    if (stride == 0)
        return gr_error(GR_EINVAL, "spectrum: stride must be at least 1: '%zu'", stride);
    while (n > 0) {
        size_t take = nfft - s->fill < n ? nfft - s->fill : n;
        copy_in(s, s->buf + s->start + s->fill, x, take, stride);
        x += take * stride;
        n -= take;
        s->fill += take;
        if (s->fill == nfft)
            process_block(s);
    }
    return GR_OK;
}

size_t
gr_spectrum_averages(const gr_spectrum *s)
{
    return s->navg;
}

size_t
gr_spectrum_bins(const gr_spectrum *s)
{
    return s->cfg.nfft / 2 + 1;
}

double
gr_spectrum_df_hz(const gr_spectrum *s)
{
    return s->cfg.fs_hz / (double)s->cfg.nfft;
}

int
gr_spectrum_result(const gr_spectrum *s, gr_spec_scaling scaling, double *out, size_t nout)
{
    size_t n = s->cfg.nfft, nb = n / 2 + 1;
    if (s->navg == 0)
        return gr_error(GR_EINVAL, "spectrum: fewer samples than one block of %zu: '%s'", n, "fft");
    if (nout > nb)
        return gr_error(GR_EINVAL, "spectrum: %zu bins asked of %zu: '%s'", nout, nb, "fft");
    for (size_t k = 0; k < nout; k++) {
        double p = s->acc[k] / (double)s->navg;           /* mean |X|^2 */
        bool edge = k == 0 || (n % 2 == 0 && k == n / 2); /* DC, Nyquist: not doubled */
        double peak = (edge ? 1.0 : 2.0) * sqrt(p) / s->s1;
        switch (scaling) {
        case GR_SPEC_AMP_PEAK: out[k] = peak; break;
        case GR_SPEC_AMP_RMS: out[k] = edge ? peak : peak / sqrt(2.0); break;
        case GR_SPEC_PSD: out[k] = (edge ? 1.0 : 2.0) * p / (s->cfg.fs_hz * s->s2); break;
        }
    }
    return GR_OK;
}

void
gr_spectrum_reset(gr_spectrum *s)
{
    s->start = 0;
    s->fill = 0;
    s->navg = 0;
    memset(s->part, 0, sizeof s->part);
    memset(s->acc, 0, (s->cfg.nfft / 2 + 1) * sizeof *s->acc);
}
