/* tests/test_recording.c: sidecars, readers, calibration and the writer of recordings.
 *
 * References, none of them this code's output:
 * - a PCM WAV built byte by byte here (RIFF header and 16-bit samples), whose integers q
 *   must read q / 32768 * scale (libsndfile's normalisation, DESIGN.md);
 * - quantisation worked here: a value v written at full scale F as b-bit PCM is
 *   round(v / F 2^(b-1)) / 2^(b-1) F, within half a step of v;
 * - the accelerometer calibration: 0.1 V at 100 mV/g is 1 g = 9.80665 m/s^2;
 * - the same signal in every format must give the same samples within the format's
 *   quantisation step.
 */
#include "testutil.h"
#include "sigutil.h"

#include "gearrig/error.h"
#include "gearrig/recording.h"

#include <math.h>

/* A sidecar text; the caller fills the channel sections. */
static void
write_sidecar(const char *path, const char *file, const char *extra, const char *channels)
{
    char buf[4096];
    snprintf(buf, sizeof buf,
             "[recording]\nfile = %s\nprovenance = synthetic\nsource = tests/test_recording.c\n"
             "pinion_teeth = 30\nspeed_rpm = 750\n%s\n%s",
             file, extra, channels);
    tu_write(path, buf);
}

static const char one_channel[] =
    "[channel.1]\nname = a\nlocation = base\ndirection = y\nunit = m/s^2\nscale = 1\n";

static void
signal2(double *x, size_t n, double fs)
{
    for (size_t i = 0; i < n; i++) {
        x[2 * i] = 3.0 * cos(6.283185307179586 * 375.0 * (double)i / fs) + 0.5;
        x[2 * i + 1] = -1.5 * sin(6.283185307179586 * 750.3 * (double)i / fs);
    }
}

/* Write frames through the writer in a given format, with full scale 10 (integer formats). */
static void
write_rec(const char *dir, const char *ini, const char *audio, gr_rec_format fmt, const double *x,
          size_t n, double fs)
{
    gr_channel_desc ch[2] = {
        {1, "in-y", "input-bearing-cover", "y", GR_UNIT_M_S2, 10.0},
        {2, "out-x", "output-bearing-cover", "x", GR_UNIT_G, 10.0},
    };
    gr_rec_write_cfg c = {
        fmt, GR_PROVENANCE_SYNTHETIC, "test_recording", fs, NULL, NULL, 30, 750, 2, ch};
    gr_rec_writer *w = gr_recording_writer_open(tu_path(dir, ini), audio, &c);
    if (!w)
        fail_msg("%s", gr_error_msg());
    /* In uneven pieces, as a simulation would write. */
    for (size_t i = 0; i < n;) {
        size_t k = n - i < 777 ? n - i : 777;
        assert_int_equal(gr_recording_writer_write(w, x + 2 * i, k), GR_OK);
        i += k;
    }
    if (gr_recording_writer_commit(w) != GR_OK)
        fail_msg("%s", gr_error_msg());
}

static double *
read_all(const char *ini, gr_recording *rec, size_t *n)
{
    if (gr_recording_load(ini, rec) != GR_OK)
        fail_msg("%s", gr_error_msg());
    gr_rec_reader *r = gr_recording_reader_open(rec);
    assert_non_null(r);
    double *x = malloc((size_t)rec->frames * rec->nch * sizeof *x);
    assert_non_null(x);
    size_t got = 0, total = 0;
    do {
        if (gr_recording_reader_read(
                r, x + total * rec->nch,
                1000 < (size_t)rec->frames - total ? 1000 : (size_t)rec->frames - total, &got)
            != GR_OK)
            fail_msg("%s", gr_error_msg());
        total += got;
    } while (got > 0 && total < (size_t)rec->frames);
    assert_int_equal(total, rec->frames);
    gr_recording_reader_close(r);
    *n = total;
    return x;
}

static void
test_float_wav_written_by_gearrig_reads_back_with_its_sidecar(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    size_t n = 5000;
    double *x = malloc(2 * n * sizeof *x);
    signal2(x, n, 4096);
    write_rec(dir, "sim.ini", "sim.wav", GR_REC_FLOAT_WAV, x, n, 4096);
    gr_recording rec;
    size_t m;
    double *y = read_all(tu_path(dir, "sim.ini"), &rec, &m);
    assert_int_equal(rec.fs_hz, 4096);
    assert_int_equal(rec.nch, 2);
    assert_int_equal(rec.file_channels, 2);
    assert_int_equal(rec.provenance, GR_PROVENANCE_SYNTHETIC);
    /* The name read back is the sidecar's word (both words of its schema). */
    assert_string_equal(gr_recording_provenance_name(rec.provenance), "synthetic");
    assert_string_equal(gr_recording_provenance_name(GR_PROVENANCE_MEASURED), "measured");
    assert_int_equal(rec.pinion_teeth, 30);
    assert_string_equal(rec.ch[1].name, "out-x");
    assert_string_equal(rec.ch[1].location, "output-bearing-cover");
    assert_int_equal(rec.ch[1].unit, GR_UNIT_G);
    /* RF64 with auto-downgrade writes a WAVE_FORMAT_EXTENSIBLE header when it fits. */
    tu_assert_contains(rec.format, "WAVEX, 32-bit float");
    /* Float stores physical units: the read-back is the value rounded to float. */
    for (size_t i = 0; i < 2 * n; i++)
        assert_true(y[i] == (double)(float)x[i]);
    free(x);
    free(y);
    tu_rmdir(dir);
}

static void
test_every_format_reads_the_same_samples_within_its_quantisation(void **state)
{
    (void)state;
    static const struct {
        gr_rec_format fmt;
        const char *name;
        int bits; /* 0: float */
        const char *format;
    } cases[] = {
        {GR_REC_FLOAT_WAV, "a.wav", 0, "WAVEX, 32-bit float"},
        {GR_REC_DOUBLE_WAV, "b.wav", 0, "WAV, 64-bit float"},
        {GR_REC_PCM16_WAV, "c.wav", 16, "WAV, 16-bit PCM"},
        {GR_REC_PCM24_WAV, "d.wav", 24, "WAV, 24-bit PCM"},
        {GR_REC_PCM32_WAV, "e.wav", 32, "WAV, 32-bit PCM"},
        {GR_REC_PCM16_FLAC, "f.flac", 16, "FLAC, 16-bit PCM"},
        {GR_REC_PCM24_FLAC, "g.flac", 24, "FLAC, 24-bit PCM"},
        {GR_REC_PCM16_AIFF, "h.aiff", 16, "AIFF, 16-bit PCM"},
        {GR_REC_FLOAT_W64, "i.w64", 0, "W64, 32-bit float"},
        {GR_REC_FLOAT_RF64, "j.rf64", 0, "RF64, 32-bit float"},
    };
    char *dir = tu_tempdir();
    size_t n = 3000;
    double *x = malloc(2 * n * sizeof *x);
    signal2(x, n, 5120);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char ini[64];
        snprintf(ini, sizeof ini, "%s.ini", cases[c].name);
        write_rec(dir, ini, cases[c].name, cases[c].fmt, x, n, 5120);
        gr_recording rec;
        size_t m;
        double *y = read_all(tu_path(dir, ini), &rec, &m);
        assert_int_equal(rec.fs_hz, 5120);
        tu_assert_contains(rec.format, cases[c].format);
        /* Half a quantisation step at full scale 10; float: its relative rounding. */
        double tol = cases[c].bits ? 0.5 * 10.0 / ldexp(1.0, cases[c].bits - 1) + 1e-12 : 0;
        for (size_t i = 0; i < 2 * n; i++) {
            double t = cases[c].bits ? tol : fabs(x[i]) * 6e-8;
            if (fabs(y[i] - x[i]) > t)
                fail_msg("%s: sample %zu reads %.12g, written %.12g", cases[c].name, i, y[i], x[i]);
        }
        free(y);
    }
    /* Text with %.17g: exact. */
    FILE *f = fopen(tu_path(dir, "k.csv"), "w");
    fprintf(f, "# exported by a rig\nch1,ch2\n");
    for (size_t i = 0; i < n; i++)
        fprintf(f, "%.17g,%.17g\n", x[2 * i], x[2 * i + 1]);
    fclose(f);
    write_sidecar(tu_path(dir, "k.ini"), "k.csv", "fs_hz = 5120",
                  "[channel.1]\nname = a\nlocation = base\ndirection = y\nunit = m/s^2\n"
                  "scale = 1\n[channel.2]\nname = b\nlocation = base\ndirection = x\n"
                  "unit = g\nscale = 1\n");
    gr_recording rec;
    size_t m;
    double *y = read_all(tu_path(dir, "k.ini"), &rec, &m);
    for (size_t i = 0; i < 2 * n; i++)
        assert_true(y[i] == x[i]);
    free(y);
    free(x);
    tu_rmdir(dir);
}

/* A 16-bit mono PCM WAV, byte by byte (little-endian RIFF). */
static void
write_pcm16_wav(const char *path, const short *q, size_t n, int rate)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    unsigned data = (unsigned)(n * 2);
    unsigned char h[44] = {'R', 'I', 'F', 'F', 0,  0, 0,   0,   'W', 'A', 'V', 'E', 'f', 'm', 't',
                           ' ', 16,  0,   0,   0,  1, 0,   1,   0,   0,   0,   0,   0,   0,   0,
                           0,   0,   2,   0,   16, 0, 'd', 'a', 't', 'a', 0,   0,   0,   0};
    unsigned riff = 36 + data, br = (unsigned)rate * 2;
    for (int i = 0; i < 4; i++) {
        h[4 + i] = (unsigned char)(riff >> (8 * i));
        h[24 + i] = (unsigned char)((unsigned)rate >> (8 * i));
        h[28 + i] = (unsigned char)(br >> (8 * i));
        h[40 + i] = (unsigned char)(data >> (8 * i));
    }
    fwrite(h, 1, 44, f);
    for (size_t i = 0; i < n; i++) {
        unsigned short u = (unsigned short)q[i];
        fputc(u & 0xff, f);
        fputc(u >> 8, f);
    }
    assert_int_equal(fclose(f), 0);
}

static void
test_pcm_is_calibrated_against_integer_full_scale_and_clipping_counted(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    short q[6] = {0, 16384, -16384, 32767, -32768, 1};
    write_pcm16_wav(tu_path(dir, "h.wav"), q, 6, 4096);
    /* scale = 2 m/s^2 at full scale: q / 32768 * 2. */
    write_sidecar(tu_path(dir, "h.ini"), "h.wav", "",
                  "[channel.1]\nname = a\nlocation = base\ndirection = z\nunit = m/s^2\n"
                  "scale = 2\n");
    gr_recording rec;
    assert_int_equal(gr_recording_load(tu_path(dir, "h.ini"), &rec), GR_OK);
    assert_true(rec.integer_pcm);
    gr_rec_reader *r = gr_recording_reader_open(&rec);
    double y[6];
    size_t got;
    assert_int_equal(gr_recording_reader_read(r, y, 6, &got), GR_OK);
    assert_int_equal(got, 6);
    for (int i = 0; i < 6; i++)
        assert_float_equal(y[i], q[i] / 32768.0 * 2.0, 1e-15);
    assert_int_equal(gr_recording_reader_clipped(r, 0), 2); /* 32767 and -32768 */
    assert_int_equal(gr_recording_reader_read(r, y, 6, &got), GR_OK);
    assert_int_equal(got, 0);
    gr_recording_reader_close(r);
    tu_rmdir(dir);
}

static void
test_sensitivity_and_full_scale_volts_calibrate_like_a_scale(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    tu_write(tu_path(dir, "v.txt"), "time_s\tvolts\tother\n0\t0.1\t1\n0.001\t-0.05\t2\n"
                                    "0.002\t0\t3\n");
    /* 100 mV/g, file in volts (full_scale_V 1): 0.1 V = 1 g = 9.80665 m/s^2. */
    write_sidecar(tu_path(dir, "v.ini"), "v.txt", "",
                  "[channel.1]\nname = a\nlocation = base\ndirection = z\nunit = m/s^2\n"
                  "sensitivity_mV_per_g = 100\nfull_scale_V = 1\n"
                  "[channel.2]\nname = b\nlocation = base\ndirection = z\nunit = g\n"
                  "scale = 1\nskip = yes\n");
    gr_recording rec;
    size_t n;
    double *y = read_all(tu_path(dir, "v.ini"), &rec, &n);
    assert_int_equal(n, 3);
    assert_int_equal(rec.nch, 1);
    assert_float_equal(rec.fs_hz, 1000.0, 1e-9);
    tu_assert_contains(rec.format, "tab-separated, time column");
    assert_float_equal(y[0], 9.80665, 1e-12);
    assert_float_equal(y[1], -9.80665 / 2, 1e-12);
    free(y);
    tu_rmdir(dir);
}

static void
test_text_with_comments_blank_lines_and_crlf_reads_its_rows(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    tu_write(tu_path(dir, "c.csv"), "# rig export\r\n\r\na1;a2\r\n1.5;2\r\n# pause\r\n\r\n"
                                    "-3e-1;4\r\n");
    write_sidecar(tu_path(dir, "c.ini"), "c.csv", "fs_hz = 100",
                  "[channel.2]\nname = b\nlocation = base\ndirection = x\nunit = g\nscale = 2\n");
    gr_recording rec;
    size_t n;
    double *y = read_all(tu_path(dir, "c.ini"), &rec, &n);
    assert_int_equal(n, 2);
    assert_float_equal(y[0], 4.0, 0);
    assert_float_equal(y[1], 8.0, 0);
    /* Channel 1 has no section: not analysed, and said so. */
    assert_true(rec.nwarnings >= 1);
    tu_assert_contains(rec.warnings[0], "channel 1");
    free(y);
    /* Semicolons with decimal commas, as a German export writes them. */
    tu_write(tu_path(dir, "de.csv"), "time_s;a1;a2\n0,000;1,25;-0,5\n0,010;2,5e-1;3\n"
                                     "0,020;0;0\n");
    write_sidecar(tu_path(dir, "de.ini"), "de.csv", "",
                  "[channel.1]\nname = a\nlocation = base\ndirection = x\nunit = g\nscale = 1\n"
                  "[channel.2]\nname = b\nlocation = base\ndirection = x\nunit = g\nscale = 1\n");
    y = read_all(tu_path(dir, "de.ini"), &rec, &n);
    assert_int_equal(n, 3);
    assert_float_equal(y[0], 1.25, 0);
    assert_float_equal(y[1], -0.5, 0);
    assert_float_equal(y[2], 0.25, 0);
    assert_float_equal(rec.fs_hz, 100, 1e-9);
    free(y);
    tu_rmdir(dir);
}

static void
test_time_column_with_six_decimals_gives_the_rate_and_gear_paths_resolve(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    /* Times rounded to 1 us at 4096 Hz (a step of 244.140625 us): each step is off by at
     * most 1 us (0.4 %), the span of 20000 rows by at most 1 us in 4.88 s, so the rate
     * comes out within 1 us / 4.88 s = 2e-7 relative. */
    FILE *f = fopen(tu_path(dir, "six.csv"), "w");
    fprintf(f, "Time [s];acc\n");
    for (int i = 0; i < 20000; i++)
        fprintf(f, "%.6f;%.4f\n", i / 4096.0, sin(i * 0.1));
    fclose(f);
    write_sidecar(tu_path(dir, "six.ini"), "six.csv", "fs_hz = 4096", one_channel);
    gr_recording rec;
    if (gr_recording_load(tu_path(dir, "six.ini"), &rec) != GR_OK)
        fail_msg("%s", gr_error_msg());
    assert_true(fabs(rec.fs_hz - 4096) < 2e-7 * 4096);
    assert_int_equal(rec.frames, 20000);
    tu_assert_contains(rec.format, "semicolon-separated, time column");
    /* A gear config named relative to the sidecar is resolved against its folder. */
    tu_write(tu_path(dir, "g.ini"),
             "[recording]\nfile = six.csv\nprovenance = measured\n"
             "source = t\ngear = ../configs/gmbp.ini\ncondition = 2\n[channel.1]\nname = a\n"
             "location = base\ndirection = y\nunit = g\nscale = 1\n");
    assert_int_equal(gr_recording_load(tu_path(dir, "g.ini"), &rec), GR_OK);
    char expect[600];
    snprintf(expect, sizeof expect, "%s/../configs/gmbp.ini", dir);
    assert_string_equal(rec.gear, expect);
    assert_string_equal(rec.condition, "2");
    assert_int_equal(rec.pinion_teeth, 0);
    tu_rmdir(dir);
}

/* The sidecar (or its file) is refused with a message holding every needle. */
static void
refused(const char *dir, const char *file_name, const char *file_text, const char *extra,
        const char *channels, const char *needle1, const char *needle2)
{
    if (file_text)
        tu_write(tu_path(dir, file_name), file_text);
    write_sidecar(tu_path(dir, "bad.ini"), file_name, extra, channels ? channels : one_channel);
    gr_recording rec;
    gr_error_clear();
    int rc = gr_recording_load(tu_path(dir, "bad.ini"), &rec);
    if (rc == GR_OK) {
        /* Some faults show only on reading (a truncated file). */
        gr_rec_reader *r = gr_recording_reader_open(&rec);
        double buf[4096];
        size_t got = 1;
        while (r && rc == GR_OK && got > 0)
            rc = gr_recording_reader_read(r, buf, 4096 / rec.nch, &got);
        gr_recording_reader_close(r);
        if (!r)
            rc = GR_EIO;
    }
    if (rc == GR_OK)
        fail_msg("accepted %s with '%s'", file_name, file_text ? file_text : "");
    tu_assert_contains(gr_error_msg(), needle1);
    if (needle2)
        tu_assert_contains(gr_error_msg(), needle2);
}

static void
test_bad_text_is_refused_naming_the_file_and_line(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    refused(dir, "n.csv", "a\n1\n2\nnan\n3\n", "fs_hz = 10", NULL, "n.csv:4:", "finite");
    refused(dir, "p.csv", "a,b\n1,2\n3,x7\n", "fs_hz = 10", NULL, "p.csv:3:", "not a number");
    refused(dir, "r.csv", "a,b\n1,2\n\n3\n", "fs_hz = 10", NULL, "r.csv:4:", "ragged");
    refused(dir, "e.csv", "", "fs_hz = 10", NULL, "e.csv", "no data rows");
    refused(dir, "h.csv", "a,b\n# nothing\n", "fs_hz = 10", NULL, "h.csv", "no data rows");
    refused(dir, "f.csv", "a\n1\n2\n", "", NULL, "bad.ini", "fs_hz");
    /* At the sidecar's rate a dropped sample is a whole sample off the grid. (From the time
     * column alone, four rows would put the rate at 75 Hz and each time within half a
     * sample of it: a short file cannot show its own gap.) */
    refused(dir, "t.csv", "time,a\n0,1\n0.01,2\n0.03,3\n0.04,4\n", "fs_hz = 100", NULL,
            "t.csv:4:", "dropped");
    refused(dir, "d.csv", "time,a\n0,1\n0.01,2\n0.01,3\n", "", NULL, "d.csv:4:", "increase");
    /* The sidecar's rate is the rate: the times are checked against it, naming both. */
    refused(dir, "s.csv", "time,a\n0,1\n0.01,2\n0.02,3\n", "fs_hz = 50", NULL,
            "s.csv:4:", "(fs_hz, ");
    tu_assert_contains(gr_error_msg(), "bad.ini:7)");
    refused(dir, "b.csv", "a\n1\n\x01\x02\n", "fs_hz = 10", NULL, "b.csv:3:", "not a text");
    tu_rmdir(dir);
}

static void
test_bad_audio_and_bad_sidecars_are_refused(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    /* A missing sidecar is named as the recording's, not as some config. */
    gr_recording none;
    assert_int_equal(gr_recording_load(tu_path(dir, "nosuch.ini"), &none), GR_EIO);
    tu_assert_contains(gr_error_msg(), "cannot open the recording's sidecar (");
    tu_assert_contains(gr_error_msg(), "nosuch.ini'");
    refused(dir, "missing.wav", NULL, "", NULL, "missing.wav", "cannot open");
    refused(dir, "empty.wav", "", "", NULL, "empty.wav", "empty");
    refused(dir, "text.wav", "this is not audio\n", "", NULL, "text.wav", "libsndfile");
    /* A sidecar naming a channel the file lacks: the line of [channel.3]'s name. */
    refused(dir, "one.csv", "a\n1\n2\n", "fs_hz = 10",
            "[channel.3]\nname = c\nlocation = base\ndirection = y\nunit = g\nscale = 1\n",
            "bad.ini:9:", "the file has 1 channel");
    refused(dir, "one.csv", NULL, "fs_hz = 10",
            "[channel.1]\nname = c\nlocation = base\ndirection = y\nunit = g\n", "bad.ini",
            "needs scale");
    refused(dir, "one.csv", NULL, "fs_hz = 10",
            "[channel.1]\nname = c\nlocation = base\ndirection = w\nunit = g\nscale = 1\n",
            "bad.ini:11:", "x|y|z");
    refused(dir, "one.csv", NULL, "fs_hz = 10\ngear = g.ini", NULL, "bad.ini", "condition");
    refused(dir, "one.csv", NULL, "fs_hz = 10\nscale = 3", NULL, "bad.ini:8:", "unknown key");
    /* Truncated: a float WAV cut short after its header was written. */
    size_t n = 4096;
    double *x = calloc(2 * n, sizeof *x);
    signal2(x, n, 4096);
    write_rec(dir, "cut.ini", "cut.wav", GR_REC_FLOAT_WAV, x, n, 4096);
    double *x_keep = x;
    assert_int_equal(truncate(tu_path(dir, "cut.wav"), 44 + 8 * 1000), 0);
    refused(dir, "cut.wav", NULL, "", NULL, "cut.wav", "truncated");
    /* A float WAV holding a NaN: refused with the frame. */
    double nan_frames[6] = {0.1, 0.2, 0.3, NAN, 0.5, 0.6};
    write_rec(dir, "nan.ini", "nan.wav", GR_REC_FLOAT_WAV, nan_frames, 3, 4096);
    refused(dir, "nan.wav", NULL, "", NULL, "nan.wav", "non-finite sample at frame 1");
    /* A stated rate that is not the header's: the line of fs_hz. */
    write_rec(dir, "r.ini", "r.wav", GR_REC_FLOAT_WAV, x_keep, 4096, 4096);
    refused(dir, "r.wav", NULL, "fs_hz = 4000", NULL, "bad.ini:7:", "does not match");
    /* The same for a hand-made 16-bit WAV and for FLAC (whose frame count is in its
     * STREAMINFO block, so the cut shows on reading). */
    short q[2000] = {0};
    write_pcm16_wav(tu_path(dir, "cut16.wav"), q, 2000, 4096);
    assert_int_equal(truncate(tu_path(dir, "cut16.wav"), 44 + 1000), 0);
    refused(dir, "cut16.wav", NULL, "", NULL, "cut16.wav", "truncated");
    free(x_keep);
    x = calloc(2 * 20000, sizeof *x);
    su_rng r = {7};
    for (size_t i = 0; i < 2 * 20000; i++)
        x[i] = su_normal(&r);
    write_rec(dir, "cut.ini", "cut.flac", GR_REC_PCM16_FLAC, x, 20000, 4096);
    free(x);
    assert_int_equal(truncate(tu_path(dir, "cut.flac"), 20000), 0);
    refused(dir, "cut.flac", NULL, "", NULL, "cut.flac", "truncated");
    tu_rmdir(dir);
}

static void
test_writer_abort_leaves_nothing_behind(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    gr_channel_desc ch = {1, "a", "base", "y", GR_UNIT_M_S2, 1.0};
    gr_rec_write_cfg c = {
        GR_REC_FLOAT_WAV, GR_PROVENANCE_SYNTHETIC, "t", 4096, "../gmbp.ini", "1", 0, 0, 1, &ch};
    gr_rec_writer *w = gr_recording_writer_open(tu_path(dir, "x.ini"), "x.wav", &c);
    assert_non_null(w);
    double v[3] = {1, 2, 3};
    gr_recording_writer_write(w, v, 3);
    gr_recording_writer_abort(w);
    char *listing = NULL;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "ls -A '%s' > '%s.ls'", dir, dir);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s.ls", dir);
    listing = tu_read(cmd);
    assert_string_equal(listing, "");
    free(listing);
    unlink(cmd);
    /* A folder in the audio name is refused: the sidecar names its file relative to itself. */
    assert_null(gr_recording_writer_open(tu_path(dir, "x.ini"), "sub/x.wav", &c));
    tu_rmdir(dir);
}

/* Overwrite bytes of a file in place (a header field the writer would not produce). */
static void
patch_bytes(const char *path, long at, const unsigned char *bytes, size_t n)
{
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    assert_int_equal(fseek(f, at, SEEK_SET), 0);
    assert_int_equal(fwrite(bytes, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

static const char two_channels[] =
    "[channel.1]\nname = a\nlocation = base\ndirection = y\nunit = m/s^2\nscale = 1\n"
    "[channel.2]\nname = b\nlocation = base\ndirection = y\nunit = m/s^2\nscale = 1\n";

static void
test_samples_beyond_the_bound_are_refused_with_their_line_or_frame(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    /* 1e300 is finite, but its square is not: refused at its line, column 2 (time first). */
    refused(dir, "h.csv", "time,a\n0,1\n0.01,1e300\n0.02,3\n", "", NULL, "h.csv:3:", "beyond");
    /* The bound is on the calibrated value: 1e90 times a scale of 1e11 is 1e101. */
    refused(dir, "k.csv", "a\n1\n1e90\n", "fs_hz = 10",
            "[channel.1]\nname = a\nlocation = base\ndirection = y\nunit = g\nscale = 1e11\n",
            "k.csv:3:", "beyond");
    /* A channel not analysed is not checked; the analysed one reads its large value as is. */
    tu_write(tu_path(dir, "s.csv"), "a,b\n1e300,1e99\n2,-1e99\n");
    write_sidecar(tu_path(dir, "s.ini"), "s.csv", "fs_hz = 10",
                  "[channel.2]\nname = b\nlocation = base\ndirection = y\nunit = g\nscale = 1\n");
    gr_recording rec;
    size_t n;
    double *y = read_all(tu_path(dir, "s.ini"), &rec, &n);
    assert_true(y[0] == 1e99 && y[1] == -1e99);
    free(y);
    /* A double WAV (stored in physical units): refused with its frame and time. */
    double x[8] = {0, 0, 1, 1, 2, -1e300, 3, 3};
    write_rec(dir, "d.ini", "d.wav", GR_REC_DOUBLE_WAV, x, 4, 4096);
    refused(dir, "d.wav", NULL, "", two_channels, "d.wav", "beyond");
    tu_assert_contains(gr_error_msg(), "frame 2 (from 0, 0.000488 s), channel 2");
    /* A float WAV (read as floats and widened by the reader itself): every finite float is
     * within the bound (3.4e38 times the largest scale a sidecar may give, 1e12) and read
     * exactly; an infinity is refused at its frame. */
    double xf[8] = {0, 0, 1, 0.1, 2, 2e20, 3, -3.25};
    write_rec(dir, "f.ini", "f.wav", GR_REC_FLOAT_WAV, xf, 4, 4096);
    write_sidecar(tu_path(dir, "fa.ini"), "f.wav", "", two_channels);
    y = read_all(tu_path(dir, "fa.ini"), &rec, &n);
    assert_int_equal(n, 4);
    for (size_t i = 0; i < 8; i++)
        assert_true(y[i] == (double)(float)xf[i]); /* the float stored, widened exactly */
    free(y);
    xf[3] = INFINITY;
    write_rec(dir, "i.ini", "i.wav", GR_REC_FLOAT_WAV, xf, 4, 4096);
    refused(dir, "i.wav", NULL, "", two_channels, "i.wav", "non-finite sample at frame 1");
    tu_rmdir(dir);
}

static void
test_flac_of_unknown_length_reads_to_its_end(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    size_t n = 5000;
    double *x = malloc(2 * n * sizeof *x);
    signal2(x, n, 4096);
    write_rec(dir, "u.ini", "u.flac", GR_REC_PCM16_FLAC, x, n, 4096);
    /* STREAMINFO total samples (36 bits from the low nibble of byte 21) set to 0, "unknown",
     * as a streamed FLAC leaves it. */
    FILE *f = fopen(tu_path(dir, "u.flac"), "rb");
    unsigned char b21[1];
    assert_non_null(f);
    assert_int_equal(fseek(f, 21, SEEK_SET), 0);
    assert_int_equal(fread(b21, 1, 1, f), 1);
    fclose(f);
    unsigned char zero[5] = {(unsigned char)(b21[0] & 0xF0), 0, 0, 0, 0};
    patch_bytes(tu_path(dir, "u.flac"), 21, zero, 5);
    gr_recording rec;
    size_t m;
    double *y = read_all(tu_path(dir, "u.ini"), &rec, &m);
    assert_int_equal(rec.frames, n);
    double tol = 0.5 * 10.0 / 32768 + 1e-12; /* half a 16-bit step at full scale 10 */
    for (size_t i = 0; i < 2 * n; i++)
        if (fabs(y[i] - x[i]) > tol)
            fail_msg("sample %zu reads %.12g, written %.12g", i, y[i], x[i]);
    free(y);
    /* Cut short, it is still refused, and without libsndfile's "(No Error.)". */
    assert_int_equal(truncate(tu_path(dir, "u.flac"), 4000), 0);
    refused(dir, "u.flac", NULL, "", NULL, "u.flac", "truncated");
    assert_null(strstr(gr_error_msg(), "No Error"));
    write_rec(dir, "c.ini", "c.flac", GR_REC_PCM16_FLAC, x, n, 4096);
    assert_int_equal(truncate(tu_path(dir, "c.flac"), 4000), 0);
    refused(dir, "c.flac", NULL, "", NULL, "c.flac", "truncated");
    assert_null(strstr(gr_error_msg(), "No Error"));
    /* Its metadata alone (cut before the first audio frame), length still "unknown": it
     * holds no samples. Blocks after "fLaC": 1 byte (bit 7: last, low 7: type), 3 bytes of
     * length (big-endian), then the block. */
    write_rec(dir, "e.ini", "e.flac", GR_REC_PCM16_FLAC, x, n, 4096);
    patch_bytes(tu_path(dir, "e.flac"), 21, zero, 5);
    f = fopen(tu_path(dir, "e.flac"), "rb");
    assert_non_null(f);
    long end = 4;
    for (int last = 0; !last;) {
        unsigned char h[4];
        assert_int_equal(fseek(f, end, SEEK_SET), 0);
        assert_int_equal(fread(h, 1, 4, f), 4);
        last = h[0] & 0x80;
        end += 4 + ((long)h[1] << 16 | (long)h[2] << 8 | h[3]);
    }
    fclose(f);
    assert_int_equal(truncate(tu_path(dir, "e.flac"), end), 0);
    refused(dir, "e.flac", NULL, "", NULL, "e.flac", "holds no samples");
    free(x);
    tu_rmdir(dir);
}

static void
test_text_with_a_utf8_byte_order_mark_reads_its_header(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    /* Excel's "CSV UTF-8": EF BB BF before the time column's name. */
    tu_write(tu_path(dir, "b.csv"), "\xEF\xBB\xBFtime_s,a\n0,1.5\n0.01,2\n0.02,-3\n");
    write_sidecar(tu_path(dir, "b.ini"), "b.csv", "", one_channel);
    gr_recording rec;
    size_t n;
    double *y = read_all(tu_path(dir, "b.ini"), &rec, &n);
    assert_float_equal(rec.fs_hz, 100, 1e-9);
    assert_int_equal(n, 3);
    assert_true(y[0] == 1.5 && y[1] == 2 && y[2] == -3);
    free(y);
    /* Without a header the first number follows the mark. */
    tu_write(tu_path(dir, "c.csv"), "\xEF\xBB\xBF"
                                    "1.5\n2\n");
    write_sidecar(tu_path(dir, "c.ini"), "c.csv", "fs_hz = 10", one_channel);
    y = read_all(tu_path(dir, "c.ini"), &rec, &n);
    assert_int_equal(n, 2);
    assert_true(y[0] == 1.5 && y[1] == 2);
    free(y);
    tu_rmdir(dir);
}

static void
test_a_recording_that_names_a_directory_is_refused_as_one(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    refused(dir, ".", NULL, "", NULL, "bad.ini:2:", "directory");
    assert_int_equal(mkdir(tu_path(dir, "d.csv"), 0700), 0);
    refused(dir, "d.csv", NULL, "fs_hz = 10", NULL, "directory", "d.csv'");
    tu_rmdir(dir);
}

static void
test_channel_names_must_be_unique_and_fit_a_csv_header(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    tu_write(tu_path(dir, "two.csv"), "a,b\n1,2\n3,4\n");
    /* [channel.2]'s name is line 15 of the sidecar, [channel.1]'s line 9. */
    char chans[600];
    snprintf(chans, sizeof chans, "%s", two_channels);
    *strstr(chans, "name = b") = '\0';
    snprintf(chans + strlen(chans), sizeof chans - strlen(chans),
             "name = a\nlocation = base\ndirection = y\nunit = m/s^2\nscale = 1\nskip = yes\n");
    refused(dir, "two.csv", NULL, "fs_hz = 10", chans, "bad.ini:15:", "[channel.1] (line 9)");
    static const char *const bad[] = {"a,b", "a \"x\"", "a,b \"x\""};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(chans, sizeof chans,
                 "[channel.1]\nname = %s\nlocation = base\ndirection = y\n"
                 "unit = g\nscale = 1\n",
                 bad[i]);
        refused(dir, "two.csv", NULL, "fs_hz = 10", chans, "bad.ini:9:", "CSV");
    }
    /* Spaces need no quotes in CSV: kept. */
    snprintf(chans, sizeof chans,
             "[channel.1]\nname = driven y\nlocation = base\n"
             "direction = y\nunit = g\nscale = 1\n");
    write_sidecar(tu_path(dir, "ok.ini"), "two.csv", "fs_hz = 10", chans);
    gr_recording rec;
    assert_int_equal(gr_recording_load(tu_path(dir, "ok.ini"), &rec), GR_OK);
    assert_string_equal(rec.ch[0].name, "driven y");
    tu_rmdir(dir);
}

static void
test_wav_cut_after_its_header_or_with_an_unfinished_size_is_truncated(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    short q[2000] = {0};
    for (int i = 0; i < 2000; i++)
        q[i] = (short)(1000 + i);
    /* Header promising 4000 bytes, nothing after it. */
    write_pcm16_wav(tu_path(dir, "h.wav"), q, 2000, 4096);
    assert_int_equal(truncate(tu_path(dir, "h.wav"), 44), 0);
    refused(dir, "h.wav", NULL, "", NULL, "h.wav", "truncated");
    /* Data size left at 0 (a recorder that never wrote it back), the samples after it. */
    write_pcm16_wav(tu_path(dir, "z.wav"), q, 2000, 4096);
    static const unsigned char zero[4] = {0, 0, 0, 0};
    patch_bytes(tu_path(dir, "z.wav"), 40, zero, 4);
    refused(dir, "z.wav", NULL, "", NULL, "z.wav", "truncated");
    tu_rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_float_wav_written_by_gearrig_reads_back_with_its_sidecar),
        cmocka_unit_test(test_every_format_reads_the_same_samples_within_its_quantisation),
        cmocka_unit_test(test_pcm_is_calibrated_against_integer_full_scale_and_clipping_counted),
        cmocka_unit_test(test_sensitivity_and_full_scale_volts_calibrate_like_a_scale),
        cmocka_unit_test(test_text_with_comments_blank_lines_and_crlf_reads_its_rows),
        cmocka_unit_test(test_time_column_with_six_decimals_gives_the_rate_and_gear_paths_resolve),
        cmocka_unit_test(test_bad_text_is_refused_naming_the_file_and_line),
        cmocka_unit_test(test_bad_audio_and_bad_sidecars_are_refused),
        cmocka_unit_test(test_writer_abort_leaves_nothing_behind),
        cmocka_unit_test(test_samples_beyond_the_bound_are_refused_with_their_line_or_frame),
        cmocka_unit_test(test_flac_of_unknown_length_reads_to_its_end),
        cmocka_unit_test(test_text_with_a_utf8_byte_order_mark_reads_its_header),
        cmocka_unit_test(test_a_recording_that_names_a_directory_is_refused_as_one),
        cmocka_unit_test(test_channel_names_must_be_unique_and_fit_a_csv_header),
        cmocka_unit_test(test_wav_cut_after_its_header_or_with_an_unfinished_size_is_truncated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
