/* src/signal/recording.c: sidecars, calibration and block reading of rig recordings.
 *
 * The sidecar is read with gr_config against the schema below; the checks the schema
 * cannot express (one way of naming the gear, one way of calibrating, channels the file
 * has, a stated rate that matches the file's) follow with the line of the key concerned.
 * Calibration is one factor per channel: physical value = file value * scale, the file
 * value of integer PCM being libsndfile's normalised q / 2^(b-1) (full scale 1), so that
 * `scale` is what full scale means. With a sensitivity instead of a scale,
 * scale = full_scale_V / (sensitivity_mV_per_g / 1000) g, times 9.80665 for m/s^2.
 */
#include "gearrig/alloc.h"
#include "gearrig/recording.h"

#include "gearrig/error.h"
#include "gearrig/outfile.h"
#include "gearrig/path.h"
#include "source.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define REQ GR_KEY_REQUIRED
#define OPEN_LO GR_KEY_MIN_OPEN

const gr_key_spec gr_recording_schema[] = {
    {"recording", "file", GR_KEY_TEXT, REQ, 0, 0, NULL,
     "the recording file, relative to this sidecar (WAV, FLAC, W64, RF64, AIFF, CSV/TXT)"},
    {"recording", "provenance", GR_KEY_CHOICE, REQ, 0, 0, "measured|synthetic",
     "measured on a rig, or synthetic (made by a program)"},
    {"recording", "source", GR_KEY_TEXT, REQ, 0, 0, NULL,
     "where it was measured, or the command that made it"},
    {"recording", "description", GR_KEY_TEXT, 0, 0, 0, NULL, "free text"},
    {"recording", "fs_hz", GR_KEY_REAL, OPEN_LO, 0, 1e7, NULL,
     "sample rate [Hz]: required for text without a time column, else checked against the file"},
    {"recording", "gear", GR_KEY_TEXT, 0, 0, 0, NULL,
     "gear config of the pair (relative to this sidecar); needs condition"},
    {"recording", "condition", GR_KEY_TEXT, 0, 0, 0, NULL,
     "the N of the gear config's [condition.N] the recording was made at"},
    {"recording", "pinion_teeth", GR_KEY_INT, 0, 4, 10000, NULL,
     "teeth of the input (pinion) gear, instead of gear; needs speed_rpm"},
    {"recording", "speed_rpm", GR_KEY_REAL, OPEN_LO, 0, 1e6, NULL,
     "input (pinion) shaft speed [rpm], with pinion_teeth"},
    {"channel.*", "name", GR_KEY_TEXT, REQ, 0, 0, NULL, "the channel's name"},
    {"channel.*", "location", GR_KEY_TEXT, REQ, 0, 0, NULL,
     "where the sensor sits: input-bearing-cover, output-bearing-cover, base, or free text"},
    {"channel.*", "direction", GR_KEY_CHOICE, REQ, 0, 0, "x|y|z", "measuring direction"},
    {"channel.*", "unit", GR_KEY_CHOICE, REQ, 0, 0, "m/s^2|g",
     "physical unit of the calibrated signal"},
    {"channel.*", "scale", GR_KEY_REAL, 0, -1e12, 1e12, NULL,
     "unit per file unit (integer PCM: the value at full scale; 1 for files in physical units)"},
    {"channel.*", "sensitivity_mV_per_g", GR_KEY_REAL, OPEN_LO, 0, 1e6, NULL,
     "accelerometer sensitivity [mV/g], instead of scale; needs full_scale_V"},
    {"channel.*", "full_scale_V", GR_KEY_REAL, OPEN_LO, 0, 1e6, NULL,
     "volts one file unit stands for (integer PCM: the converter's full scale) [V]"},
    {"channel.*", "skip", GR_KEY_CHOICE, 0, 0, 0, "no|yes", "yes: described but not analysed"},
};
const size_t gr_recording_schema_len = sizeof gr_recording_schema / sizeof gr_recording_schema[0];

const char *
gr_accel_unit_name(gr_accel_unit u)
{
    return u == GR_UNIT_G ? "g" : "m/s^2";
}

double
gr_accel_to_m_s2(gr_accel_unit u, double v)
{
    return u == GR_UNIT_G ? v * GR_STANDARD_GRAVITY_M_S2 : v;
}

const char *
gr_provenance_name(gr_provenance p)
{
    return p == GR_PROVENANCE_SYNTHETIC ? "synthetic" : "measured";
}

static void
warn(gr_recording *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void
warn(gr_recording *r, const char *fmt, ...)
{
    if (r->nwarnings == GR_REC_MAX_WARNINGS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->warnings[r->nwarnings++], sizeof r->warnings[0], fmt, ap);
    va_end(ap);
}

static gr_source *
open_source(const char *path)
{
    gr_outfile_protect(path); /* the recording itself: never an output of this run */
    return gr_source_is_text(path) ? gr_text_source_open(path) : gr_sndfile_source_open(path);
}

static int
copy_text(const gr_config *c, const char *sec, const char *key, char *dst, size_t n)
{
    const char *s = NULL;
    int rc = gr_config_text(c, sec, key, &s);
    if (rc == GR_OK)
        snprintf(dst, n, "%s", s);
    return rc;
}

/* The channel's calibration factor, by one of the two ways the schema allows. */
static int
channel_scale(const gr_config *c, const char *sec, gr_accel_unit unit, double *scale)
{
    bool has_scale = gr_config_has(c, sec, "scale");
    bool has_sens = gr_config_has(c, sec, "sensitivity_mV_per_g");
    bool has_fs = gr_config_has(c, sec, "full_scale_V");
    const char *path = gr_config_path(c);
    if (has_scale && (has_sens || has_fs))
        return gr_error(GR_EINVAL, "%s:%d: give scale or sensitivity_mV_per_g with full_scale_V, "
                        "not both, in [%s]: 'scale'", path, gr_config_line(c, sec, "scale"), sec);
    if (has_scale) {
        gr_config_real(c, sec, "scale", scale);
        if (*scale == 0)
            return gr_error(GR_EINVAL, "%s:%d: scale in [%s] must not be 0: 'scale'", path,
                            gr_config_line(c, sec, "scale"), sec);
        return GR_OK;
    }
    if (has_sens != has_fs)
        return gr_error(GR_EINVAL, "%s:%d: sensitivity_mV_per_g and full_scale_V go together in "
                        "[%s]: '%s'", path,
                        gr_config_line(c, sec, has_sens ? "sensitivity_mV_per_g" : "full_scale_V"),
                        sec, has_sens ? "full_scale_V" : "sensitivity_mV_per_g");
    if (!has_sens)
        return gr_error(GR_EINVAL, "%s:%d: [%s] needs scale, or sensitivity_mV_per_g and "
                        "full_scale_V: '[%s]'", path, gr_config_line(c, sec, "name"), sec, sec);
    double sens, fsv;
    gr_config_real(c, sec, "sensitivity_mV_per_g", &sens);
    gr_config_real(c, sec, "full_scale_V", &fsv);
    double g_per_unit = fsv / (sens * 1e-3); /* V / (V/g) */
    *scale = unit == GR_UNIT_G ? g_per_unit : g_per_unit * GR_STANDARD_GRAVITY_M_S2;
    return GR_OK;
}

static int
read_sidecar(const gr_config *c, gr_recording *r)
{
    const char *path = gr_config_path(c);
    const char *file = NULL;
    int prov = 0;
    gr_config_text(c, "recording", "file", &file);
    gr_config_choice(c, "recording", "provenance", &prov);
    r->provenance = prov == 1 ? GR_PROVENANCE_SYNTHETIC : GR_PROVENANCE_MEASURED;
    copy_text(c, "recording", "source", r->source, sizeof r->source);
    int rc = gr_path_beside(path, file, r->path, sizeof r->path);
    if (rc != GR_OK)
        return rc;
    /* fopen opens a folder for reading on Linux, which then reads as an empty file; a FIFO
     * blocks and a device never ends. The source's open refuses them too (path.h), since the
     * file may change after this check; here the message can name the line. */
    struct stat st;
    if (stat(r->path, &st) == 0 && !S_ISREG(st.st_mode))
        return gr_error(GR_EINVAL, "%s:%d: file names %s, not a recording: '%s'", path,
                        gr_config_line(c, "recording", "file"),
                        S_ISDIR(st.st_mode)    ? "a directory"
                        : S_ISFIFO(st.st_mode) ? "a FIFO"
                        : S_ISCHR(st.st_mode)  ? "a character device"
                                               : "something other than a regular file",
                        r->path);

    bool gear = gr_config_has(c, "recording", "gear");
    bool cond = gr_config_has(c, "recording", "condition");
    bool teeth = gr_config_has(c, "recording", "pinion_teeth");
    bool speed = gr_config_has(c, "recording", "speed_rpm");
    if ((gear || cond) && (teeth || speed))
        return gr_error(GR_EINVAL, "%s:%d: give gear with condition, or pinion_teeth with "
                        "speed_rpm, not both: '%s'", path,
                        gr_config_line(c, "recording", teeth ? "pinion_teeth" : "speed_rpm"),
                        teeth ? "pinion_teeth" : "speed_rpm");
    if (gear != cond)
        return gr_error(GR_EINVAL, "%s:%d: gear and condition go together in [recording]: '%s'",
                        path, gr_config_line(c, "recording", gear ? "gear" : "condition"),
                        gear ? "condition" : "gear");
    if (teeth != speed)
        return gr_error(GR_EINVAL, "%s:%d: pinion_teeth and speed_rpm go together in "
                        "[recording]: '%s'", path,
                        gr_config_line(c, "recording", teeth ? "pinion_teeth" : "speed_rpm"),
                        teeth ? "speed_rpm" : "pinion_teeth");
    if (!gear && !teeth)
        return gr_error(GR_EINVAL, "%s: [recording] needs gear with condition, or pinion_teeth "
                        "with speed_rpm (the mesh frequency comes from them): '%s'", path,
                        "[recording]");
    if (gear) {
        const char *g = NULL;
        gr_config_text(c, "recording", "gear", &g);
        if ((rc = gr_path_beside(path, g, r->gear, sizeof r->gear)) != GR_OK)
            return rc;
        copy_text(c, "recording", "condition", r->condition, sizeof r->condition);
    } else {
        gr_config_int(c, "recording", "pinion_teeth", &r->pinion_teeth);
        gr_config_real(c, "recording", "speed_rpm", &r->speed_rpm);
    }
    return GR_OK;
}

/* A channel name becomes a CSV column (`<name>_amp_peak_<unit>`) written without quoting,
 * so a comma, a double quote or a line break would shift or split the columns. Spaces and
 * other characters are kept: RFC 4180 needs no quotes for them, and names like "driven y"
 * read well. Control bytes are refused too: no terminal or spreadsheet shows them. */
static int
check_channel_name(const gr_config *c, const char *sec, const char *name)
{
    for (const char *p = name; *p; p++)
        if (*p == ',' || *p == '"' || (unsigned char)*p < 0x20 || *p == 0x7f)
            return gr_error(GR_EINVAL, "%s:%d: the name in [%s] holds %s, which a CSV column "
                            "name cannot: '%s'", gr_config_path(c), gr_config_line(c, sec, "name"),
                            sec, *p == ',' ? "a comma" : *p == '"' ? "a double quote"
                            : "a control character", name);
    return GR_OK;
}

/* The channels, checked against the file's channel count. */
static int
read_channels(const gr_config *c, gr_recording *r, bool *described)
{
    const char *path = gr_config_path(c);
    const char *names[GR_REC_MAX_CHANNELS + 1];
    size_t n = gr_config_family(c, "channel.*", names, GR_REC_MAX_CHANNELS + 1);
    if (n > GR_REC_MAX_CHANNELS)
        return gr_error(GR_EINVAL, "%s:%d: more than %d channels: '[%s]'", path,
                        gr_config_line(c, names[GR_REC_MAX_CHANNELS], "name"), GR_REC_MAX_CHANNELS,
                        names[GR_REC_MAX_CHANNELS]);
    for (size_t i = 0; i < n; i++) {
        const char *sec = names[i];
        long idx = strtol(sec + strlen("channel."), NULL, 10);
        if (idx > r->file_channels)
            return gr_error(GR_EINVAL, "%s:%d: [%s] names channel %ld, but the file has %d "
                            "channel%s: '%s'", path, gr_config_line(c, sec, "name"), sec, idx,
                            r->file_channels, r->file_channels == 1 ? "" : "s", r->path);
        described[idx - 1] = true;
        /* Every section's name, skipped or not: two channels of one name could only be
         * told apart by their index, and the CSV would hold two columns of one name. */
        const char *name = NULL;
        gr_config_text(c, sec, "name", &name);
        int rc = check_channel_name(c, sec, name);
        if (rc != GR_OK)
            return rc;
        for (size_t j = 0; j < i; j++) {
            const char *other = NULL;
            gr_config_text(c, names[j], "name", &other);
            if (strcmp(name, other) == 0)
                return gr_error(GR_EINVAL, "%s:%d: [%s] has the name of [%s] (line %d): '%s'",
                                path, gr_config_line(c, sec, "name"), sec, names[j],
                                gr_config_line(c, names[j], "name"), name);
        }
        int skip = 0;
        if (gr_config_has(c, sec, "skip"))
            gr_config_choice(c, sec, "skip", &skip);
        if (skip)
            continue;
        gr_channel_desc d;
        memset(&d, 0, sizeof d);
        d.index = (int)idx;
        copy_text(c, sec, "name", d.name, sizeof d.name);
        copy_text(c, sec, "location", d.location, sizeof d.location);
        int dir = 0, unit = 0;
        gr_config_choice(c, sec, "direction", &dir);
        gr_config_choice(c, sec, "unit", &unit);
        d.direction[0] = (char)('x' + dir);
        d.unit = unit == 1 ? GR_UNIT_G : GR_UNIT_M_S2;
        rc = channel_scale(c, sec, d.unit, &d.scale);
        if (rc != GR_OK)
            return rc;
        r->ch[r->nch++] = d;
    }
    /* In file order, whatever order the sidecar lists them in. */
    for (size_t i = 1; i < r->nch; i++)
        for (size_t j = i; j > 0 && r->ch[j - 1].index > r->ch[j].index; j--) {
            gr_channel_desc t = r->ch[j];
            r->ch[j] = r->ch[j - 1];
            r->ch[j - 1] = t;
        }
    if (r->nch == 0)
        return gr_error(GR_EINVAL, "%s: no channel to analyse (add a [channel.N] section): '%s'",
                        path, r->path);
    return GR_OK;
}

int
gr_recording_open(const char *sidecar, gr_recording *r)
{
    memset(r, 0, sizeof *r);
    snprintf(r->sidecar, sizeof r->sidecar, "%s", sidecar);
    /* Say what is missing in the recording's own words ("config" would mislead). */
    FILE *probe = strcmp(sidecar, "-") == 0 ? stdin : gr_file_open(sidecar, "the recording's sidecar");
    if (!probe)
        return gr_errcode();
    if (probe != stdin)
        fclose(probe);
    gr_config *c = gr_config_load(sidecar, gr_recording_schema, gr_recording_schema_len);
    if (!c)
        return gr_errcode(); /* GR_EIO, GR_EFORMAT, GR_EINVAL or GR_ENOMEM, as the loader said */
    gr_source *src = NULL;
    int rc = read_sidecar(c, r);
    if (rc == GR_OK && !(src = open_source(r->path)))
        rc = gr_errcode(); /* GR_EIO, GR_EFORMAT or GR_ENOMEM, as the source said */
    if (rc == GR_OK) {
        const gr_source_info *in = &src->info;
        r->file_channels = in->channels;
        r->frames = in->frames;
        r->integer_pcm = in->integer_pcm;
        snprintf(r->format, sizeof r->format, "%s", in->format);
        bool given = gr_config_has(c, "recording", "fs_hz");
        double fs_given = 0;
        if (given)
            gr_config_real(c, "recording", "fs_hz", &fs_given);
        int line = gr_config_line(c, "recording", "fs_hz");
        if (in->fs_hz == 0 && !given) {
            rc = gr_error(GR_EINVAL, "%s: the file states no sample rate (text without a time "
                          "column): give fs_hz in [recording]: '%s'", sidecar, r->path);
        } else if (in->fs_hz == 0) {
            r->fs_hz = fs_given;
        } else {
            r->fs_hz = in->fs_hz;
            /* A header rate is exact; a rate from a text time column carries the rounding of
             * the times (6 decimals on 1/4096 s is 0.4 % per step, far less over the span):
             * 0.1 % tells a wrong fs_hz from rounding. */
            double tol = gr_source_is_text(r->path) ? 1e-3 : 1e-9;
            if (given && fabs(fs_given - in->fs_hz) > tol * in->fs_hz)
                rc = gr_error(GR_EINVAL, "%s:%d: fs_hz %.10g does not match the file's rate "
                              "%.10g Hz: '%s'", sidecar, line, fs_given, in->fs_hz, r->path);
        }
    }
    bool described[GR_REC_MAX_CHANNELS > 64 ? GR_REC_MAX_CHANNELS : 64] = {false};
    if (rc == GR_OK && r->file_channels > 64)
        rc = gr_error(GR_EFORMAT, "%s: more than 64 channels in the file: '%d'", r->path,
                      r->file_channels);
    if (rc == GR_OK)
        rc = read_channels(c, r, described);
    if (rc == GR_OK) {
        for (int i = 0; i < r->file_channels; i++)
            if (!described[i])
                warn(r, "channel %d of the file has no [channel.%d] section: not analysed",
                     i + 1, i + 1);
        if (r->provenance == GR_PROVENANCE_SYNTHETIC)
            warn(r, "synthetic recording (%s), not a measurement", r->source);
    }
    if (src)
        src->close(src);
    gr_config_free(c);
    return rc;
}

/* ---- reading ---- */

#define READ_BLOCK 4096

struct gr_rec_reader {
    const gr_recording *rec;
    gr_source *src;
    double *buf;             /* READ_BLOCK frames of the file's channels */
    double clip_level;       /* normalised largest positive code; INFINITY: no full scale */
    double clip_lsb;         /* one code, 2^-(b-1): the most negative code is -clip_level - lsb */
    long long clipped[GR_REC_MAX_CHANNELS];
    long long frames_read;
    double *file_scale;      /* per file channel, 0 where not analysed: the source's bound */
};

gr_rec_reader *
gr_rec_reader_open(const gr_recording *rec)
{
    gr_rec_reader *r = gr_calloc(1, sizeof *r);
    if (!r) {
        gr_error(GR_ENOMEM, "out of memory: '%s'", rec->path);
        return NULL;
    }
    r->rec = rec;
    if (!(r->src = open_source(rec->path))) {
        free(r);
        return NULL;
    }
    if (r->src->info.channels != rec->file_channels || r->src->info.frames != rec->frames) {
        gr_error(GR_EFORMAT, "recording changed since its sidecar was read: '%s'", rec->path);
        gr_rec_reader_close(r);
        return NULL;
    }
    if (!(r->buf = gr_malloc(READ_BLOCK * (size_t)rec->file_channels * sizeof *r->buf))
        || !(r->file_scale = gr_calloc((size_t)rec->file_channels, sizeof *r->file_scale))) {
        gr_error(GR_ENOMEM, "out of memory: '%s'", rec->path);
        gr_rec_reader_close(r);
        return NULL;
    }
    for (size_t k = 0; k < rec->nch; k++)
        r->file_scale[rec->ch[k].index - 1] = rec->ch[k].scale;
    r->src->scale = r->file_scale;
    /* Integer full scale: the largest positive code is (2^(b-1) - 1) / 2^(b-1) normalised,
     * the most negative -1. Anything at or beyond either is a clipped sample. */
    int b = r->src->info.bits;
    r->clip_level = b ? (ldexp(1.0, b - 1) - 1) / ldexp(1.0, b - 1) : INFINITY;
    r->clip_lsb = b ? ldexp(1.0, -(b - 1)) : 0.0;
    return r;
}

int
gr_rec_reader_read(gr_rec_reader *r, double *frames, size_t max, size_t *got)
{
    const gr_recording *rec = r->rec;
    size_t done = 0;
    *got = 0;
    int fc = rec->file_channels;
    /* The channels' places and scales in locals: through rec the compiler must reload them
     * for every sample, since the frames written might alias them. */
    size_t nch = rec->nch, idx[GR_REC_MAX_CHANNELS];
    double scale[GR_REC_MAX_CHANNELS], hi = r->clip_level, lo = -r->clip_level - r->clip_lsb;
    long long clipped[GR_REC_MAX_CHANNELS] = {0};
    for (size_t k = 0; k < nch; k++) {
        idx[k] = (size_t)(rec->ch[k].index - 1);
        scale[k] = rec->ch[k].scale;
    }
    while (done < max) {
        size_t want = max - done < READ_BLOCK ? max - done : READ_BLOCK, n = 0;
        int rc = r->src->read(r->src, r->buf, want, &n);
        if (rc != GR_OK)
            return rc;
        if (n == 0)
            break;
        for (size_t i = 0; i < n; i++) {
            const double *in = r->buf + i * (size_t)fc;
            double *out = frames + (done + i) * nch;
            for (size_t k = 0; k < nch; k++) {
                double v = in[idx[k]];
                clipped[k] += v >= hi || v <= lo;
                out[k] = v * scale[k];
            }
        }
        done += n;
    }
    for (size_t k = 0; k < nch; k++)
        r->clipped[k] += clipped[k];
    r->frames_read += (long long)done;
    *got = done;
    return GR_OK;
}

long long
gr_rec_reader_clipped(const gr_rec_reader *r, size_t i)
{
    return i < r->rec->nch ? r->clipped[i] : 0;
}

void
gr_rec_reader_close(gr_rec_reader *r)
{
    if (!r)
        return;
    if (r->src)
        r->src->close(r->src);
    free(r->file_scale);
    free(r->buf);
    free(r);
}

/* ---- writing ---- */

struct gr_rec_writer {
    gr_outfile *audio_out, *ini_out;
    gr_sink *sink;
    char audio_path[GR_REC_PATH_MAX];
    char audio_name[GR_REC_PATH_MAX];
    gr_rec_write_cfg cfg;
    gr_channel_desc ch[GR_REC_MAX_CHANNELS];
    double *buf;
    size_t cap;
    bool integer;
};

void
gr_rec_writer_abort(gr_rec_writer *w)
{
    if (!w)
        return;
    gr_sndfile_sink_close(w->sink);
    gr_outfile_abort(w->audio_out);
    gr_outfile_abort(w->ini_out);
    free(w->buf);
    free(w);
}

gr_rec_writer *
gr_rec_writer_open(const char *sidecar, const char *audio, const gr_rec_write_cfg *cfg)
{
    if (strchr(audio, '/') || !*audio) {
        gr_error(GR_EINVAL, "the recording is written beside its sidecar; give a bare file "
                 "name: '%s'", audio);
        return NULL;
    }
    if (cfg->nch < 1 || cfg->nch > GR_REC_MAX_CHANNELS) {
        gr_error(GR_EINVAL, "a recording needs 1 to %d channels: '%zu'", GR_REC_MAX_CHANNELS,
                 cfg->nch);
        return NULL;
    }
    gr_rec_writer *w = gr_calloc(1, sizeof *w);
    if (!w) {
        gr_error(GR_ENOMEM, "out of memory: '%s'", sidecar);
        return NULL;
    }
    w->cfg = *cfg;
    memcpy(w->ch, cfg->ch, cfg->nch * sizeof *cfg->ch);
    w->cfg.ch = w->ch;
    snprintf(w->audio_name, sizeof w->audio_name, "%s", audio);
    if (gr_path_beside(sidecar, audio, w->audio_path, sizeof w->audio_path) != GR_OK) {
        gr_rec_writer_abort(w);
        return NULL;
    }
    static const gr_sink_format sink_of[] = {
        [GR_REC_FLOAT_WAV] = GR_SINK_WAV_FLOAT, [GR_REC_PCM16_WAV] = GR_SINK_WAV_PCM16,
        [GR_REC_PCM24_WAV] = GR_SINK_WAV_PCM24, [GR_REC_PCM32_WAV] = GR_SINK_WAV_PCM32,
        [GR_REC_DOUBLE_WAV] = GR_SINK_WAV_DOUBLE, [GR_REC_PCM16_FLAC] = GR_SINK_FLAC_PCM16,
        [GR_REC_PCM24_FLAC] = GR_SINK_FLAC_PCM24, [GR_REC_PCM16_AIFF] = GR_SINK_AIFF_PCM16,
        [GR_REC_FLOAT_W64] = GR_SINK_W64_FLOAT, [GR_REC_FLOAT_RF64] = GR_SINK_RF64_FLOAT,
    };
    if ((int)cfg->format < 0 || (size_t)cfg->format >= sizeof sink_of / sizeof sink_of[0]) {
        gr_error(GR_EINVAL, "unknown recording format: '%d'", (int)cfg->format);
        gr_rec_writer_abort(w);
        return NULL;
    }
    gr_rec_format f = cfg->format;
    w->integer = f == GR_REC_PCM16_WAV || f == GR_REC_PCM24_WAV || f == GR_REC_PCM32_WAV
                 || f == GR_REC_PCM16_FLAC || f == GR_REC_PCM24_FLAC || f == GR_REC_PCM16_AIFF;
    if (!w->integer)
        for (size_t i = 0; i < cfg->nch; i++)
            w->ch[i].scale = 1.0; /* floats are stored in physical units */
    for (size_t i = 0; i < cfg->nch; i++)
        if (!(w->ch[i].scale != 0 && isfinite(w->ch[i].scale))) {
            gr_error(GR_EINVAL, "channel %zu needs a finite, non-zero scale: '%g'", i + 1,
                     w->ch[i].scale);
            gr_rec_writer_abort(w);
            return NULL;
        }
    if (!(w->audio_out = gr_outfile_open(w->audio_path)) || !(w->ini_out = gr_outfile_open(sidecar))
        || !(w->sink = gr_sndfile_sink_open(gr_outfile_stream(w->audio_out), w->audio_path,
                                            sink_of[f], (int)cfg->nch, cfg->fs_hz))) {
        gr_rec_writer_abort(w);
        return NULL;
    }
    return w;
}

int
gr_rec_writer_write(gr_rec_writer *w, const double *frames, size_t n)
{
    if (!w->integer)
        return gr_sndfile_sink_write(w->sink, frames, n);
    size_t nch = w->cfg.nch;
    if (w->cap < n) {
        double *p = gr_realloc(w->buf, n * nch * sizeof *p);
        if (!p)
            return gr_error(GR_ENOMEM, "out of memory writing: '%s'", w->audio_path);
        w->buf = p;
        w->cap = n;
    }
    for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < nch; k++)
            w->buf[i * nch + k] = frames[i * nch + k] / w->ch[k].scale;
    return gr_sndfile_sink_write(w->sink, w->buf, n);
}

static void
write_sidecar(FILE *f, const gr_rec_writer *w)
{
    const gr_rec_write_cfg *c = &w->cfg;
    fprintf(f, "; sidecar written by gearrig: what the recording beside it is\n[recording]\n");
    fprintf(f, "file = %s\n", w->audio_name);
    fprintf(f, "provenance = %s\n", gr_provenance_name(c->provenance));
    fprintf(f, "source = %s\n", c->source && *c->source ? c->source : "gearrig");
    fprintf(f, "fs_hz = %.17g\n", c->fs_hz);
    if (c->gear)
        fprintf(f, "gear = %s\ncondition = %s\n", c->gear, c->condition ? c->condition : "1");
    else
        fprintf(f, "pinion_teeth = %d\nspeed_rpm = %.17g\n", c->pinion_teeth, c->speed_rpm);
    for (size_t i = 0; i < c->nch; i++) {
        const gr_channel_desc *d = &w->ch[i];
        fprintf(f, "\n[channel.%zu]\nname = %s\nlocation = %s\ndirection = %s\nunit = %s\n"
                "scale = %.17g\n", i + 1, d->name, d->location,
                d->direction[0] ? d->direction : "y",
                gr_accel_unit_name(d->unit), d->scale);
    }
}

int
gr_rec_writer_commit(gr_rec_writer *w)
{
    int rc = gr_sndfile_sink_close(w->sink);
    w->sink = NULL;
    if (rc != GR_OK) {
        gr_rec_writer_abort(w);
        return rc;
    }
    write_sidecar(gr_outfile_stream(w->ini_out), w);
    rc = gr_outfile_commit(w->audio_out);
    w->audio_out = NULL;
    if (rc == GR_OK) {
        rc = gr_outfile_commit(w->ini_out);
        w->ini_out = NULL;
        if (rc != GR_OK)
            remove(w->audio_path); /* neither, rather than a recording without its sidecar */
    }
    gr_rec_writer_abort(w);
    return rc;
}
