/* src/signal/sndfile_io.c: recordings through libsndfile (the one file that includes it).
 *
 * Reading: every container and encoding libsndfile knows (WAV, FLAC, W64, RF64, AIFF; 8-32
 * bit PCM, float, double). Samples are read as doubles with libsndfile's normalisation on,
 * so an integer q of a b-bit file reads q / 2^(b-1): full scale is 1 whatever the bits, and
 * the sidecar's scale says what full scale means physically. Float files come back as
 * stored, beyond +-1 included (up to GR_REC_SAMPLE_MAX_ABS after the channel's scale). The
 * frame count of the header is checked against what can be read, so a truncated file is
 * refused, not analysed short; a FLAC that states no length is counted by decoding it.
 *
 * Writing: sf_open_fd on a gr_outfile's temporary file, so that the caller renames it into
 * place. Float WAV is written as RF64 with auto-downgrade: a plain WAV unless the data
 * outgrow 4 GiB, which a WAV header cannot describe. Integer formats are written from ints
 * that we round ourselves (libsndfile scales doubles by 2^(b-1) - 1 on writing but divides
 * by 2^(b-1) on reading, a 3e-5 mismatch we avoid).
 */
#include "source.h"

#include "gearrig/alloc.h"
#include "gearrig/error.h"
#include "gearrig/path.h"
#include "gearrig/recording.h"

#include <sndfile.h>

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    gr_source base;
    SNDFILE *sf;
    char *path;
    long long left; /* frames the header promises that are not read yet */
    bool is_float;  /* 32-bit float samples: read as floats (below) */
    float *fbuf;    /* their block, fcap frames */
    size_t fcap;
} sf_source;

static const char *
major_name(int major)
{
    switch (major) {
    case SF_FORMAT_WAV: return "WAV";
    case SF_FORMAT_WAVEX: return "WAVEX";
    case SF_FORMAT_AIFF: return "AIFF";
    case SF_FORMAT_FLAC: return "FLAC";
    case SF_FORMAT_W64: return "W64";
    case SF_FORMAT_RF64: return "RF64";
    case SF_FORMAT_CAF: return "CAF";
    case SF_FORMAT_OGG: return "OGG";
    default: return "audio";
    }
}

/* Bits of an integer PCM subtype; 0 for float, double and compressed encodings. */
static int
pcm_bits(int sub)
{
    switch (sub) {
    case SF_FORMAT_PCM_S8:
    case SF_FORMAT_PCM_U8: return 8;
    case SF_FORMAT_PCM_16: return 16;
    case SF_FORMAT_PCM_24: return 24;
    case SF_FORMAT_PCM_32: return 32;
    default: return 0;
    }
}

/* libsndfile opens a WAV, W64, RF64 or AIFF whose data chunk is cut short, shrinking the
 * frame count to what is there and noting "data : 2000 (should be 600)" in its log. A cut
 * recording must not pass for a short one, so that note is an error. */
static bool
header_overstates_data(SNDFILE *sf)
{
    char log[16384];
    log[0] = '\0';
    sf_command(sf, SFC_GET_LOG_INFO, log, sizeof log);
    for (const char *line = log; line && *line; line = strchr(line, '\n')) {
        if (*line == '\n')
            line++;
        const char *p = line;
        while (*p == ' ')
            p++;
        const char *end = strchr(p, '\n');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        bool data = strncmp(p, "data", 4) == 0 || strncmp(p, "SSND", 4) == 0;
        for (size_t i = 0; data && i + 9 <= len; i++)
            if (strncmp(p + i, "should be", 9) == 0)
                return true;
    }
    return false;
}

/* " (libsndfile's reason)", or "" where it has none ("No Error." would only mislead). */
static const char *
sf_reason(SNDFILE *sf, char *buf, size_t n)
{
    if (sf_error(sf) == SF_ERR_NO_ERROR)
        return "";
    snprintf(buf, n, " (%s)", sf_strerror(sf));
    return buf;
}

/* A WAV whose data chunk states 0 bytes while samples follow (a recorder stopped before it
 * wrote the size back): libsndfile notes "data : 0" and then fails to parse those samples as
 * the next chunk ("*** Unknown chunk marker ..."). An empty file with a proper chunk after
 * its data chunk gives no such note. */
static bool
header_hides_data(SNDFILE *sf)
{
    char log[16384];
    log[0] = '\0';
    sf_command(sf, SFC_GET_LOG_INFO, log, sizeof log);
    const char *data = NULL;
    for (const char *line = log; line && *line; line = strchr(line, '\n')) {
        if (*line == '\n')
            line++;
        while (*line == ' ')
            line++;
        if (strncmp(line, "data : 0", 8) == 0 && (line[8] == '\n' || line[8] == '\0'))
            data = line;
        else if (data && strncmp(line, "***", 3) == 0)
            return true;
    }
    return false;
}

/* Frames of a file whose header does not say, by decoding it whole, then opening it again
 * at its start (libFLAC cannot always seek in a stream of unknown length); -1 with a
 * message. */
static long long
count_frames(sf_source *s, const SF_INFO *info)
{
    double buf[4096];
    sf_count_t per = (sf_count_t)(sizeof buf / sizeof buf[0]) / info->channels, n;
    long long total = 0;
    char why[300];
    if (per < 1) {
        gr_error(GR_EFORMAT, "recording has too many channels to count its frames: '%s'", s->path);
        return -1;
    }
    while ((n = sf_readf_double(s->sf, buf, per)) > 0)
        total += n;
    if (sf_error(s->sf) != SF_ERR_NO_ERROR) {
        gr_error(GR_EFORMAT,
                 "recording of unknown length is truncated or damaged after %lld "
                 "frames%s: '%s'",
                 total, sf_reason(s->sf, why, sizeof why), s->path);
        return -1;
    }
    sf_close(s->sf);
    SF_INFO again;
    memset(&again, 0, sizeof again);
    if (!(s->sf = sf_open(s->path, SFM_READ, &again)) || again.channels != info->channels
        || again.samplerate != info->samplerate || again.format != info->format) {
        gr_error(GR_EIO,
                 "recording of unknown length changed or vanished while it was read: "
                 "'%s'",
                 s->path);
        return -1;
    }
    return total;
}

typedef float v4f __attribute__((vector_size(4 * sizeof(float)))); /* gcc and clang */
typedef double v4d __attribute__((vector_size(4 * sizeof(double))));
typedef int32_t v4i __attribute__((vector_size(4 * sizeof(int32_t))));

/* d = f widened (exact), four at a time; true when every f is finite (a float is a NaN or an
 * infinity exactly when its exponent bits are all set, an integer test that vectorises). */
static bool
widen_finite(const float *restrict f, double *restrict d, size_t n)
{
    const v4i exponent = {0x7f800000, 0x7f800000, 0x7f800000, 0x7f800000};
    v4i bad = {0, 0, 0, 0};
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        v4f x;
        v4i bits;
        memcpy(&x, f + i, sizeof x);
        memcpy(&bits, f + i, sizeof bits);
        bad |= (bits & exponent) == exponent;
        v4d y = __builtin_convertvector(x, v4d);
        memcpy(d + i, &y, sizeof y);
    }
    bool ok = !(bad[0] | bad[1] | bad[2] | bad[3]);
    for (; i < n; i++) {
        d[i] = (double)f[i];
        ok &= fabsf(f[i]) <= FLT_MAX;
    }
    return ok;
}

static int
sf_source_read(gr_source *base, double *buf, size_t max, size_t *got)
{
    sf_source *s = (sf_source *)base;
    *got = 0;
    if (s->left <= 0)
        return GR_OK;
    sf_count_t want = (sf_count_t)(max < (size_t)s->left ? max : (size_t)s->left);
    int ch = base->info.channels;
    if (s->is_float && s->fcap < (size_t)want) {
        float *p = gr_realloc(s->fbuf, (size_t)want * (size_t)ch * sizeof *p);
        if (!p)
            return gr_error(GR_ENOMEM, "out of memory reading recording: '%s'", s->path);
        s->fbuf = p;
        s->fcap = (size_t)want;
    }
    sf_count_t n =
        s->is_float ? sf_readf_float(s->sf, s->fbuf, want) : sf_readf_double(s->sf, buf, want);
    char why[300];
    if (n <= 0)
        return gr_error(GR_EFORMAT,
                        "recording is truncated: its header promises %lld more "
                        "frames than it holds%s: '%s'",
                        s->left, sf_reason(s->sf, why, sizeof why), s->path);
    long long first = base->info.frames - s->left; /* frame of buf[0], from 0 */
    /* The check of every sample, in one pass without a division per sample (it was a fifth
     * of `analyze`'s time); only a block that fails it is walked again to name the sample. */
    double lim[GR_REC_MAX_CHANNELS]; /* a bound on |v| a little inside the exact test's */
    bool wide = true;                /* every bound holds any finite float */
    for (int c = 0; c < ch && c < GR_REC_MAX_CHANNELS; c++) {
        double k = base->scale ? fabs(base->scale[c]) : 0;
        lim[c] = k == 0 ? DBL_MAX : GR_REC_SAMPLE_MAX_ABS / k * (1.0 - 1e-9);
        wide &= lim[c] >= FLT_MAX;
    }
    bool ok = ch <= GR_REC_MAX_CHANNELS;
    if (ok && s->is_float && wide) {
        /* The float-to-double conversion libsndfile would make (exact), and the check,
         * which for these bounds is "finite", in one pass over the block. */
        ok = widen_finite(s->fbuf, buf, (size_t)n * (size_t)ch);
    } else {
        if (s->is_float)
            for (size_t i = 0; i < (size_t)n * (size_t)ch; i++)
                buf[i] = (double)s->fbuf[i];
        for (sf_count_t f = 0; f < n && ok; f++) {
            const double *v = buf + f * ch;
            bool fine = true;
            for (int c = 0; c < ch; c++)
                fine &= fabs(v[c]) <= lim[c]; /* false for a NaN or an infinity too */
            ok = fine;
        }
    }
    for (sf_count_t i = 0; !ok && i < n * ch; i++) {
        long long frame = first + (long long)(i / ch);
        if (!isfinite(buf[i]))
            return gr_error(GR_EFORMAT,
                            "recording holds a non-finite sample at frame %lld "
                            "(from 0): '%s'",
                            frame, s->path);
        double k = base->scale ? base->scale[i % ch] : 0;
        if (k != 0 && !(fabs(buf[i] * k) <= GR_REC_SAMPLE_MAX_ABS))
            return gr_error(GR_EFORMAT,
                            "recording holds a sample beyond +-%g after its scale "
                            "%g (no accelerometer reads that) at frame %lld (from 0, %.6f s), "
                            "channel %d, %.17g: '%s'",
                            GR_REC_SAMPLE_MAX_ABS, k, frame, (double)frame / base->info.fs_hz,
                            (int)(i % ch) + 1, buf[i], s->path);
    }
    s->left -= n;
    *got = (size_t)n;
    return GR_OK;
}

static void
sf_source_close(gr_source *base)
{
    sf_source *s = (sf_source *)base;
    if (!s)
        return;
    if (s->sf)
        sf_close(s->sf);
    free(s->fbuf);
    free(s->path);
    free(s);
}

gr_source *
gr_sndfile_source_open(const char *path)
{
    /* libsndfile's message for a missing file is "System error"; fopen's errno is clearer,
     * and a FIFO or a device is refused before libsndfile blocks on it or reads it forever. */
    FILE *probe = gr_path_open(path, "recording");
    if (!probe)
        return NULL;
    int c = fgetc(probe);
    fclose(probe);
    if (c == EOF) {
        gr_error(GR_EFORMAT, "recording is empty: '%s'", path);
        return NULL;
    }
    sf_source *s = gr_calloc(1, sizeof *s);
    if (!s || !(s->path = gr_strdup(path))) {
        free(s);
        gr_error(GR_ENOMEM, "out of memory: '%s'", path);
        return NULL;
    }
    SF_INFO info;
    memset(&info, 0, sizeof info);
    s->sf = sf_open(path, SFM_READ, &info);
    if (!s->sf) {
        gr_error(GR_EFORMAT, "not a recording libsndfile can read (%s): '%s'", sf_strerror(NULL),
                 path);
        sf_source_close(&s->base);
        return NULL;
    }
    /* Before the count: a file cut right after its header has 0 frames left of its promise. */
    if (header_overstates_data(s->sf)) {
        gr_error(GR_EFORMAT,
                 "recording is truncated: its header promises more data than the "
                 "file holds: '%s'",
                 path);
        sf_source_close(&s->base);
        return NULL;
    }
    if (info.frames == 0 && header_hides_data(s->sf)) {
        gr_error(GR_EFORMAT,
                 "recording is truncated or its header unfinished: the data chunk "
                 "states 0 bytes, yet bytes follow it: '%s'",
                 path);
        sf_source_close(&s->base);
        return NULL;
    }
    /* A FLAC streamed without its length (STREAMINFO total samples 0, which is legal) reads
     * as SF_COUNT_MAX frames: count them by decoding to the end, then start again, so that
     * the frame count is as exact as a header's and the reader's truncation check holds. */
    if (info.frames == SF_COUNT_MAX && info.channels >= 1
        && (info.frames = count_frames(s, &info)) < 0) {
        sf_source_close(&s->base);
        return NULL;
    }
    if (info.channels < 1 || info.samplerate < 1 || info.frames < 1) {
        gr_error(GR_EFORMAT, "recording holds no samples (%d channels, %lld frames): '%s'",
                 info.channels, (long long)info.frames, path);
        sf_source_close(&s->base);
        return NULL;
    }
    sf_command(s->sf, SFC_SET_NORM_DOUBLE, NULL, SF_TRUE);
    int sub = info.format & SF_FORMAT_SUBMASK;
    gr_source_info *gi = &s->base.info;
    gi->channels = info.channels;
    gi->fs_hz = info.samplerate;
    gi->frames = (long long)info.frames;
    gi->bits = pcm_bits(sub);
    gi->integer_pcm = gi->bits > 0;
    const char *enc = sub == SF_FORMAT_FLOAT    ? "32-bit float"
                      : sub == SF_FORMAT_DOUBLE ? "64-bit float"
                      : gi->bits                ? "PCM"
                                                : "compressed";
    if (gi->bits)
        snprintf(gi->format, sizeof gi->format, "%s, %d-bit PCM",
                 major_name(info.format & SF_FORMAT_TYPEMASK), gi->bits);
    else
        snprintf(gi->format, sizeof gi->format, "%s, %s",
                 major_name(info.format & SF_FORMAT_TYPEMASK), enc);
    /* Floats are read as floats and widened here: libsndfile widens them in pieces of 8 KB,
     * a read(2) each (29 000 calls for a 1 h, 4-channel file at 4096 Hz, a fifth of
     * `analyze`'s time in the kernel), while a float read goes straight into our block,
     * one call for it. The values are the same: a float widened to double is exact, and
     * libsndfile scales floats by nothing when it reads them as doubles. */
    s->is_float = sub == SF_FORMAT_FLOAT;
    s->left = gi->frames;
    s->base.read = sf_source_read;
    s->base.close = sf_source_close;
    return &s->base;
}

/* ---- writing ---- */

struct gr_sink {
    SNDFILE *sf;
    char *path;
    int channels;
    int bits;    /* integer formats: 16, 24, 32; 0 for float */
    int *ibuf;   /* conversion buffer for integer formats */
    size_t icap; /* frames it holds */
};

int
gr_sndfile_sink_close(gr_sink *k)
{
    if (!k)
        return GR_OK;
    int rc = GR_OK;
    if (k->sf && sf_close(k->sf) != 0)
        rc = gr_error(GR_EIO, "cannot finish writing recording: '%s'", k->path);
    free(k->ibuf);
    free(k->path);
    free(k);
    return rc;
}

gr_sink *
gr_sndfile_sink_open(FILE *f, const char *path, gr_sink_format fmt, int channels, double fs_hz)
{
    static const struct {
        int format, bits;
    } table[] = {
        [GR_SINK_WAV_FLOAT] = {SF_FORMAT_RF64 | SF_FORMAT_FLOAT, 0},
        [GR_SINK_WAV_PCM16] = {SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16},
        [GR_SINK_WAV_PCM24] = {SF_FORMAT_WAV | SF_FORMAT_PCM_24, 24},
        [GR_SINK_WAV_PCM32] = {SF_FORMAT_WAV | SF_FORMAT_PCM_32, 32},
        [GR_SINK_WAV_DOUBLE] = {SF_FORMAT_WAV | SF_FORMAT_DOUBLE, 0},
        [GR_SINK_FLAC_PCM16] = {SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 16},
        [GR_SINK_FLAC_PCM24] = {SF_FORMAT_FLAC | SF_FORMAT_PCM_24, 24},
        [GR_SINK_AIFF_PCM16] = {SF_FORMAT_AIFF | SF_FORMAT_PCM_16, 16},
        [GR_SINK_W64_FLOAT] = {SF_FORMAT_W64 | SF_FORMAT_FLOAT, 0},
        [GR_SINK_RF64_FLOAT] = {SF_FORMAT_RF64 | SF_FORMAT_FLOAT, 0},
    };
    if ((int)fmt < 0 || (size_t)fmt >= sizeof table / sizeof table[0]) {
        gr_error(GR_EINVAL, "unknown recording format: '%d'", (int)fmt);
        return NULL;
    }
    /* libsndfile stores an integer rate; a fractional one would be silently changed. */
    if (!(fs_hz >= 1 && fs_hz <= INT_MAX) || fs_hz != floor(fs_hz)) {
        gr_error(GR_EINVAL, "an audio recording needs a whole sample rate in Hz: '%g'", fs_hz);
        return NULL;
    }
    gr_sink *k = gr_calloc(1, sizeof *k);
    if (!k || !(k->path = gr_strdup(path))) {
        free(k);
        gr_error(GR_ENOMEM, "out of memory: '%s'", path);
        return NULL;
    }
    k->channels = channels;
    k->bits = table[fmt].bits;
    SF_INFO info;
    memset(&info, 0, sizeof info);
    info.samplerate = (int)fs_hz;
    info.channels = channels;
    info.format = table[fmt].format;
    if (fflush(f) != 0 || !(k->sf = sf_open_fd(fileno(f), SFM_WRITE, &info, SF_FALSE))) {
        gr_error(GR_EIO, "cannot write recording (%s): '%s'", sf_strerror(NULL), path);
        gr_sndfile_sink_close(k);
        return NULL;
    }
    if (fmt == GR_SINK_WAV_FLOAT)
        sf_command(k->sf, SFC_RF64_AUTO_DOWNGRADE, NULL, SF_TRUE);
    return k;
}

int
gr_sndfile_sink_write(gr_sink *k, const double *frames, size_t n)
{
    if (n == 0)
        return GR_OK;
    if (!k->bits) {
        sf_count_t w = sf_writef_double(k->sf, frames, (sf_count_t)n);
        return w == (sf_count_t)n ? GR_OK
                                  : gr_error(GR_EIO, "cannot write recording (%s): '%s'",
                                             sf_strerror(k->sf), k->path);
    }
    if (k->icap < n) {
        int *p = gr_realloc(k->ibuf, n * (size_t)k->channels * sizeof *p);
        if (!p)
            return gr_error(GR_ENOMEM, "out of memory writing recording: '%s'", k->path);
        k->ibuf = p;
        k->icap = n;
    }
    /* q = round(v 2^(b-1)) clipped to [-2^(b-1), 2^(b-1) - 1], stored left-aligned in an
     * int, which libsndfile shifts down to b bits exactly. */
    double full = ldexp(1.0, k->bits - 1);
    for (size_t i = 0; i < n * (size_t)k->channels; i++) {
        double q = nearbyint(frames[i] * full);
        if (q > full - 1)
            q = full - 1;
        if (q < -full)
            q = -full;
        k->ibuf[i] = (int)((long long)q * (1LL << (32 - k->bits)));
    }
    sf_count_t w = sf_writef_int(k->sf, k->ibuf, (sf_count_t)n);
    return w == (sf_count_t)n
               ? GR_OK
               : gr_error(GR_EIO, "cannot write recording (%s): '%s'", sf_strerror(k->sf), k->path);
}
