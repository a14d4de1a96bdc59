/* tests/test_spectrum.c: the averaged Hann spectrum and the harmonic readings against
 * closed forms.
 *
 * References, none of them this code's output:
 * - a sine of peak amplitude A exactly on bin k0 gives |X| = A sum(w) / 2 with sum(w) =
 *   N / 2 for the periodic Hann window, so its peak-scaled line reads A exactly, and its
 *   neighbours A / 2 (the window's spectrum is 1/4, 1/2, 1/4 at -1, 0, 1 bins);
 * - off bin, the true amplitude and frequency of the generated tone (the scalloping loss
 *   of Hann at half a bin is 1 - 1 / ((pi / 2) (1 - 1/4)) = 15.1 %, 1.42 dB);
 * - Parseval's theorem for one block: sum_k |X_k|^2 = N sum_n (w x)^2, computed here
 *   directly in the time domain;
 * - white noise of variance s^2 has the one-sided PSD 2 s^2 / fs;
 * - the energy of tones: a tone of peak A has mean square A^2 / 2.
 */
#include "testutil.h"
#include "sigutil.h"

#include "gearrig/error.h"
#include "gearrig/harmonics.h"
#include "gearrig/spectrum.h"

#include <math.h>

static gr_spectrum *
make(double fs, size_t nfft)
{
    gr_spectrum_cfg c = {fs, nfft, 0.5};
    gr_spectrum *s = gr_spectrum_create(&c);
    assert_non_null(s);
    return s;
}

static double *
tone_signal(size_t n, double fs, double f, double a)
{
    double *x = calloc(n, sizeof *x);
    assert_non_null(x);
    su_add_tone(x, n, fs, f, a, 0.3);
    return x;
}

static double *
peak_spectrum(gr_spectrum *s)
{
    size_t nb = gr_spectrum_bins(s);
    double *a = malloc(nb * sizeof *a);
    assert_non_null(a);
    assert_int_equal(gr_spectrum_result(s, GR_SPEC_AMP_PEAK, a, nb), GR_OK);
    return a;
}

static void
test_hann_sine_on_bin_reads_its_peak_amplitude(void **state)
{
    (void)state;
    /* 375 Hz at 4096 Hz / 8192 points is bin 750 exactly; 4 blocks with 50 % overlap. */
    size_t n = 8192 + 3 * 4096;
    double *x = tone_signal(n, 4096, 375.0, 2.5);
    gr_spectrum *s = make(4096, 8192);
    assert_int_equal(gr_spectrum_push(s, x, n, 1), GR_OK);
    assert_int_equal(gr_spectrum_averages(s), 4);
    assert_float_equal(gr_spectrum_df_hz(s), 0.5, 1e-15);
    double *a = peak_spectrum(s);
    assert_true(fabs(a[750] - 2.5) < 0.001 * 2.5);
    assert_true(fabs(a[749] - 1.25) < 0.001 * 1.25);
    assert_true(fabs(a[751] - 1.25) < 0.001 * 1.25);
    double rms[751];
    assert_int_equal(gr_spectrum_result(s, GR_SPEC_AMP_RMS, rms, 751), GR_OK);
    assert_true(fabs(rms[750] - 2.5 / sqrt(2.0)) < 0.001 * 2.5);
    double f = 0, amp = 0;
    assert_int_equal(gr_harmonics_hann_tone(a, gr_spectrum_bins(s), 0.5, 370, 380, &f, &amp),
                     GR_OK);
    assert_true(fabs(amp - 2.5) < 0.001 * 2.5);
    assert_true(fabs(f - 375.0) < 0.05);
    free(a);
    free(x);
    gr_spectrum_destroy(s);
}

/* An off-bin tone: raw bin reading low by the scalloping loss, corrected within 1 %. */
static void
check_off_bin(double fs, size_t nfft, double f0, double a0)
{
    size_t n = nfft * 4;
    double *x = tone_signal(n, fs, f0, a0);
    gr_spectrum *s = make(fs, nfft);
    assert_int_equal(gr_spectrum_push(s, x, n, 1), GR_OK);
    double *a = peak_spectrum(s);
    double df = gr_spectrum_df_hz(s), f = 0, amp = 0;
    assert_int_equal(gr_harmonics_hann_tone(a, gr_spectrum_bins(s), df, f0 - 5, f0 + 5, &f, &amp),
                     GR_OK);
    if (fabs(amp - a0) >= 0.01 * a0 || fabs(f - f0) >= 0.05)
        fail_msg("fs %g, tone %.4f Hz amplitude %g read %.4f Hz amplitude %.6g", fs, f0, a0, f,
                 amp);
    free(a);
    free(x);
    gr_spectrum_destroy(s);
}

static void
test_off_bin_tones_read_within_one_percent_at_4096_hz(void **state)
{
    (void)state;
    check_off_bin(4096, 8192, 374.93, 1.0); /* the OSG's mesh: 0.86 bins off */
    check_off_bin(4096, 8192, 375.25, 3.0); /* half a bin: the worst scalloping */
    check_off_bin(4096, 8192, 750.1, 0.2);
    check_off_bin(4096, 8192, 1499.87, 7.0);
}

static void
test_off_bin_tones_read_within_one_percent_at_another_rig_rate(void **state)
{
    (void)state;
    /* 10240 Hz, a common analyser rate, with the same 0.5 Hz line spacing. */
    check_off_bin(10240, 20480, 1234.56, 1.0);
    check_off_bin(10240, 20480, 374.75, 0.5);
}

static void
test_half_bin_tone_is_low_by_the_scalloping_loss_before_correction(void **state)
{
    (void)state;
    /* At half a bin, Hann's kernel reads sin(pi/2) / (pi/2 (1 - 1/4)) = 0.8488 of A. */
    size_t n = 8192 * 2;
    double *x = tone_signal(n, 4096, 375.25, 1.0);
    gr_spectrum *s = make(4096, 8192);
    gr_spectrum_push(s, x, n, 1);
    double *a = peak_spectrum(s);
    assert_true(fabs(a[750] - 0.8488) < 0.001);
    free(a);
    free(x);
    gr_spectrum_destroy(s);
}

static void
test_parseval_psd_sums_to_the_windowed_mean_square(void **state)
{
    (void)state;
    size_t n = 1024;
    su_rng r = {12345};
    double x[1024], w2x2 = 0, s2 = 0, mean = 0;
    for (size_t i = 0; i < n; i++) {
        x[i] = su_normal(&r) + 0.7 * cos(0.3 * (double)i) + 3.0;
        mean += x[i];
    }
    mean /= (double)n;
    for (size_t i = 0; i < n; i++) {
        double w = 0.5 - 0.5 * cos(6.283185307179586 * (double)i / (double)n);
        w2x2 += w * w * (x[i] - mean) * (x[i] - mean);
        s2 += w * w;
    }
    gr_spectrum *s = make(1000.0, n);
    gr_spectrum_push(s, x, n, 1);
    double psd[513], sum = 0;
    assert_int_equal(gr_spectrum_result(s, GR_SPEC_PSD, psd, 513), GR_OK);
    for (size_t k = 0; k < 513; k++)
        sum += psd[k] * gr_spectrum_df_hz(s);
    /* Exact up to rounding: 1e-12 relative is a few hundred ulps over 1024 terms. */
    assert_true(fabs(sum - w2x2 / s2) < 1e-12 * (w2x2 / s2));
    gr_spectrum_destroy(s);
}

static void
test_white_noise_reads_its_psd_level(void **state)
{
    (void)state;
    /* sigma 0.3 at 4096 Hz: PSD 2 * 0.09 / 4096 = 4.3945e-5 per Hz. Averaged over 100
     * blocks and 4000 bins the estimate's relative standard deviation is about
     * 1 / sqrt(4e5 / 2) = 0.2 % (adjacent Hann bins are correlated, about halving the
     * independent count): 2 % is 10 standard deviations. */
    size_t n = 8192 + 99 * 4096;
    double *x = malloc(n * sizeof *x);
    assert_non_null(x);
    su_rng r = {987654321};
    for (size_t i = 0; i < n; i++)
        x[i] = 0.3 * su_normal(&r);
    gr_spectrum *s = make(4096, 8192);
    gr_spectrum_push(s, x, n, 1);
    assert_int_equal(gr_spectrum_averages(s), 100);
    double *psd = malloc(4097 * sizeof *psd);
    gr_spectrum_result(s, GR_SPEC_PSD, psd, 4097);
    double mean = 0;
    for (size_t k = 50; k < 4050; k++)
        mean += psd[k];
    mean /= 4000;
    double expect = 2 * 0.09 / 4096;
    if (fabs(mean - expect) > 0.02 * expect)
        fail_msg("white noise PSD %.6g, expected %.6g", mean, expect);
    free(psd);
    free(x);
    gr_spectrum_destroy(s);
}

static void
test_dc_and_nyquist_are_not_doubled(void **state)
{
    (void)state;
    /* A (-1)^n at Nyquist: X[N/2] = A sum(w), so its line reads A, not 2A. A constant is
     * removed by the block detrend: DC reads 0. */
    size_t n = 256;
    double x[256];
    for (size_t i = 0; i < n; i++)
        x[i] = 5.0 + ((i % 2) ? -0.8 : 0.8);
    gr_spectrum *s = make(256, n);
    gr_spectrum_push(s, x, n, 1);
    double a[129];
    gr_spectrum_result(s, GR_SPEC_AMP_PEAK, a, 129);
    assert_true(fabs(a[128] - 0.8) < 1e-12);
    assert_true(fabs(a[0]) < 1e-12);
    double rms[129];
    gr_spectrum_result(s, GR_SPEC_AMP_RMS, rms, 129);
    assert_true(fabs(rms[128] - 0.8) < 1e-12);
    gr_spectrum_destroy(s);
}

static void
test_streaming_in_pieces_equals_one_push(void **state)
{
    (void)state;
    size_t n = 8192 * 5 + 1234;
    su_rng r = {42};
    double *x = malloc(n * 2 * sizeof *x);
    assert_non_null(x);
    for (size_t i = 0; i < 2 * n; i++)
        x[i] = su_normal(&r);
    gr_spectrum *whole = make(4096, 8192), *parts = make(4096, 8192);
    gr_spectrum_push(whole, x, n, 2); /* channel 1 of interleaved pairs */
    for (size_t i = 0; i < n;) {
        size_t piece = 1 + (size_t)(su_uniform(&r) * 5000);
        if (piece > n - i)
            piece = n - i;
        gr_spectrum_push(parts, x + 2 * i, piece, 2);
        i += piece;
    }
    assert_int_equal(gr_spectrum_averages(whole), 9);
    assert_int_equal(gr_spectrum_averages(parts), 9);
    double *a = peak_spectrum(whole), *b = peak_spectrum(parts);
    for (size_t k = 0; k < 4097; k++)
        assert_true(a[k] == b[k]); /* the same blocks, the same arithmetic */
    free(a);
    free(b);
    free(x);
    gr_spectrum_destroy(whole);
    gr_spectrum_destroy(parts);
}

/* Many overlapped blocks (the input buffer moves its overlap to the front every few blocks):
 * each averaged line against Welch's average computed here directly, block by block, with
 * the mean removed, the periodic Hann window and a DFT summed in long double. The FFT's
 * rounding (about 1e-16 times log2 N of the largest line) bounds the agreement: 1e-12 of
 * the largest line. The shapes: 50 % and no overlap with nfft and hop multiples of 4 (the
 * block mean's sums kept as the samples are copied in, spectrum.c), 75 % overlap (a sample
 * in four blocks) and an odd hop (both summed over the finished block). */
static void
welch_matches_a_direct_average(size_t nfft, double overlap, size_t nblocks, unsigned seed)
{
    size_t hop = nfft - (size_t)llround(overlap * (double)nfft), n = hop * (nblocks - 1) + nfft + 7;
    su_rng r = {seed};
    double *x = malloc(n * sizeof *x);
    assert_non_null(x);
    for (size_t i = 0; i < n; i++)
        x[i] = su_normal(&r) + 3.0 + sin(0.37 * (double)i);
    gr_spectrum_cfg c = {64.0, nfft, overlap};
    gr_spectrum *s = gr_spectrum_create(&c);
    assert_non_null(s);
    for (size_t i = 0; i < n;) { /* in pieces of 1 to 100 samples */
        size_t piece = 1 + (size_t)(su_uniform(&r) * 100);
        if (piece > n - i)
            piece = n - i;
        assert_int_equal(gr_spectrum_push(s, x + i, piece, 1), GR_OK);
        i += piece;
    }
    assert_int_equal(gr_spectrum_averages(s), nblocks);
    double *a = peak_spectrum(s);
    size_t nb = nfft / 2 + 1;
    long double *ref = calloc(nb, sizeof *ref), s1 = 0;
    assert_non_null(ref);
    const long double pi = 3.141592653589793238462643383279502884L;
    for (size_t j = 0; j < nfft; j++)
        s1 += 0.5L - 0.5L * cosl(2 * pi * (long double)j / (long double)nfft);
    for (size_t b = 0; b < nblocks; b++) {
        const double *blk = x + b * hop;
        long double mean = 0;
        for (size_t j = 0; j < nfft; j++)
            mean += blk[j];
        mean /= (long double)nfft;
        for (size_t k = 0; k < nb; k++) {
            long double re = 0, im = 0;
            for (size_t j = 0; j < nfft; j++) {
                long double w = 0.5L - 0.5L * cosl(2 * pi * (long double)j / (long double)nfft);
                long double v = (blk[j] - mean) * w,
                            ph = 2 * pi * (long double)(k * j % nfft) / (long double)nfft;
                re += v * cosl(ph);
                im -= v * sinl(ph);
            }
            ref[k] += re * re + im * im;
        }
    }
    double top = 0;
    for (size_t k = 0; k < nb; k++) {
        bool edge = k == 0 || (nfft % 2 == 0 && k == nfft / 2);
        ref[k] = (edge ? 1 : 2) * sqrtl(ref[k] / (long double)nblocks) / s1;
        top = fmax(top, (double)ref[k]);
    }
    for (size_t k = 0; k < nb; k++)
        assert_true(fabs(a[k] - (double)ref[k]) <= 1e-12 * top);
    free(ref);
    free(a);
    free(x);
    gr_spectrum_destroy(s);
}

static void
test_overlapped_blocks_match_a_direct_welch_average(void **state)
{
    (void)state;
    welch_matches_a_direct_average(64, 0.5, 41, 7);
    welch_matches_a_direct_average(64, 0.0, 13, 8);
    welch_matches_a_direct_average(64, 0.75, 29, 9);
    welch_matches_a_direct_average(66, 0.5, 17, 10); /* hop 33 */
}

static void
test_fewer_samples_than_a_block_give_no_spectrum(void **state)
{
    (void)state;
    gr_spectrum *s = make(4096, 8192);
    double x[100] = {0};
    gr_spectrum_push(s, x, 100, 1);
    double a[10];
    assert_int_equal(gr_spectrum_result(s, GR_SPEC_AMP_PEAK, a, 10), GR_EINVAL);
    gr_spectrum_destroy(s);
    gr_spectrum_cfg bad = {4096, 8192, 0.95};
    assert_null(gr_spectrum_create(&bad));
    tu_assert_contains(gr_error_msg(), "overlap");
}

static void
test_harmonics_read_mesh_orders_sidebands_and_the_energy_share(void **state)
{
    (void)state;
    /* 30 teeth at 750 rpm: f_mesh 375 Hz, f_shaft 12.5 Hz; the rig runs 0.3 % fast. */
    double fs = 4096, ratio = 1.003, fm = 375 * ratio, fsh = 12.5 * ratio;
    size_t n = 8192 * 8;
    double amps[5] = {1.0, 1.6, 0.4, 0.25, 0.1};
    double *x = calloc(n, sizeof *x);
    assert_non_null(x);
    double ms_band = 0; /* the mean square of every tone below 1600 Hz: sum A^2 / 2 */
    for (int k = 1; k <= 5; k++) {
        su_add_tone(x, n, fs, k * fm, amps[k - 1], 0.1 * k);
        if (k * fm <= 1600)
            ms_band += amps[k - 1] * amps[k - 1] / 2;
    }
    su_add_tone(x, n, fs, fm - fsh, 0.05, 1.0);
    su_add_tone(x, n, fs, fm + fsh, 0.08, 2.0);
    ms_band += (0.05 * 0.05 + 0.08 * 0.08) / 2;
    gr_spectrum *s = make(fs, 8192);
    gr_spectrum_push(s, x, n, 1);
    double *a = peak_spectrum(s);
    gr_harmonics_cfg cfg = GR_HARMONICS_DEFAULTS(375.0, 12.5);
    gr_harmonics h;
    assert_int_equal(gr_harmonics_find(a, 4097, 0.5, &cfg, &h), GR_OK);
    assert_int_equal(h.n, 5);
    for (int k = 1; k <= 5; k++) {
        const gr_harmonic *g = &h.h[k - 1];
        assert_true(g->found);
        if (fabs(g->amp_peak - amps[k - 1]) > 0.01 * amps[k - 1]
            || fabs(g->freq_hz - k * fm) > 0.05)
            fail_msg("order %d read %.4f Hz %.5g, expected %.4f Hz %.5g", k, g->freq_hz,
                     g->amp_peak, k * fm, amps[k - 1]);
        assert_true(fabs(g->amp_rms - g->amp_peak / sqrt(2.0)) < 1e-12);
    }
    /* The +-1 shaft-order sidebands of 1x (sb[] runs -3..-1, 1..3). */
    const gr_harmonic *h1 = &h.h[0];
    assert_int_equal(h1->nsb, 6);
    assert_int_equal(h1->sb[2].offset, -1);
    assert_int_equal(h1->sb[3].offset, 1);
    assert_true(fabs(h1->sb[2].amp_peak - 0.05) < 0.01 * 0.05 + 1e-4);
    assert_true(fabs(h1->sb[3].amp_peak - 0.08) < 0.01 * 0.08 + 1e-4);
    assert_true(fabs(h1->sb[3].freq_hz - (fm + fsh)) < 0.05);
    /* Share: (1 + 1.6^2) / 2 over the band's mean square; the band sum is exact for tones
     * (Parseval over the kernel), so 0.5 % covers the tones' mutual leakage. */
    double share = (1.0 + 1.6 * 1.6) / 2 / ms_band;
    assert_true(fabs(h.share_1x_2x - share) < 0.005 * share);
    assert_true(fabs(h.band_rms - sqrt(ms_band)) < 0.005 * sqrt(ms_band));
    assert_int_equal(h.dominant, 2);
    free(a);
    free(x);
    gr_spectrum_destroy(s);
}

static void
test_a_weak_1x_does_not_misplace_the_other_orders(void **state)
{
    (void)state;
    /* The GMBP's picture: no 1x to speak of, 2x and 4x strong, the rig 0.6 % fast. A speed
     * read from the 1x window (noise) would put 4x up to 15 Hz off; read from the most
     * prominent line it lands within 0.05 Hz. Amplitudes within 2 %: white noise of sigma
     * 0.05 reads 2 sigma sqrt(3 N / 8) / (N / 2) = 1.4e-3 per bin, 0.5 % of the weakest
     * line (0.3), and adds in power, so under 0.01 % to it. */
    double fs = 4096, ratio = 1.006, fm = 375 * ratio;
    size_t n = 8192 * 8;
    double *x = calloc(n, sizeof *x);
    su_rng r = {11};
    for (size_t i = 0; i < n; i++)
        x[i] = 0.05 * su_normal(&r);
    su_add_tone(x, n, fs, 2 * fm, 1.5, 0.0);
    su_add_tone(x, n, fs, 3 * fm, 0.3, 1.0);
    su_add_tone(x, n, fs, 4 * fm, 0.9, 2.0);
    gr_spectrum *s = make(fs, 8192);
    gr_spectrum_push(s, x, n, 1);
    double *a = peak_spectrum(s);
    gr_harmonics_cfg cfg = GR_HARMONICS_DEFAULTS(375.0, 12.5);
    gr_harmonics h;
    assert_int_equal(gr_harmonics_find(a, 4097, 0.5, &cfg, &h), GR_OK);
    assert_int_equal(h.reference_order, 2);
    assert_true(fabs(h.speed_ratio - ratio) < 1e-4);
    const double want[3] = {1.5, 0.3, 0.9};
    for (int k = 2; k <= 4; k++) {
        const gr_harmonic *g = &h.h[k - 1];
        if (fabs(g->freq_hz - k * fm) > 0.05
            || fabs(g->amp_peak - want[k - 2]) > 0.02 * want[k - 2])
            fail_msg("order %d: %.3f Hz %.4f, expected %.3f Hz %.4f", k, g->freq_hz, g->amp_peak,
                     k * fm, want[k - 2]);
    }
    assert_int_equal(h.dominant, 2);
    free(a);
    free(x);
    gr_spectrum_destroy(s);
}

static void
test_harmonics_beyond_nyquist_are_marked_not_found(void **state)
{
    (void)state;
    /* 500 Hz mesh at 2048 Hz: 1x 500, 2x 1000 are below Nyquist (1024); 3x-5x are not. */
    size_t n = 4096 * 4;
    double *x = tone_signal(n, 2048, 500, 1.0);
    gr_spectrum *s = make(2048, 4096);
    gr_spectrum_push(s, x, n, 1);
    double *a = peak_spectrum(s);
    gr_harmonics_cfg cfg = GR_HARMONICS_DEFAULTS(500.0, 20.0);
    gr_harmonics h;
    assert_int_equal(gr_harmonics_find(a, gr_spectrum_bins(s), 0.5, &cfg, &h), GR_OK);
    assert_true(h.h[0].found && h.h[1].found);
    assert_false(h.h[2].found || h.h[3].found || h.h[4].found);
    assert_int_equal(h.dominant, 1);
    free(a);
    free(x);
    gr_spectrum_destroy(s);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hann_sine_on_bin_reads_its_peak_amplitude),
        cmocka_unit_test(test_off_bin_tones_read_within_one_percent_at_4096_hz),
        cmocka_unit_test(test_off_bin_tones_read_within_one_percent_at_another_rig_rate),
        cmocka_unit_test(test_half_bin_tone_is_low_by_the_scalloping_loss_before_correction),
        cmocka_unit_test(test_parseval_psd_sums_to_the_windowed_mean_square),
        cmocka_unit_test(test_white_noise_reads_its_psd_level),
        cmocka_unit_test(test_dc_and_nyquist_are_not_doubled),
        cmocka_unit_test(test_streaming_in_pieces_equals_one_push),
        cmocka_unit_test(test_overlapped_blocks_match_a_direct_welch_average),
        cmocka_unit_test(test_fewer_samples_than_a_block_give_no_spectrum),
        cmocka_unit_test(test_harmonics_read_mesh_orders_sidebands_and_the_energy_share),
        cmocka_unit_test(test_a_weak_1x_does_not_misplace_the_other_orders),
        cmocka_unit_test(test_harmonics_beyond_nyquist_are_marked_not_found),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
