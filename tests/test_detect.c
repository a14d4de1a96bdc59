/* tests/test_detect.c: the detection threshold keeps false claims on pure noise at or below
 * the stated rate (GR_DETECT_ALPHA, 0.5 % per line) at 1, 3 and 30 averages; the
 * equivalent degrees of freedom of a Welch estimate; the band-power amplitude of a line
 * smeared by a speed ripple.
 *
 * References, none of them this code's output:
 * - Welch's closed form for Hann at 50 % overlap: rho_1 = 1/6 (sum w[n] w[n + N/2] over
 *   sum w^2 for w = sin^2: 1/16 over 3/8), so nu = 2K / (1 + (1 - 1/K) / 18);
 * - the false-alarm rate counted on generated white noise (a deterministic generator);
 * - a tone whose frequency wanders by +-0.2 % over the record keeps its mean square A^2/2
 *   (a slow frequency modulation moves power, never changes it);
 * - the threshold as its definition states it, computed here the plain way: the false-alarm
 *   bound of detect.c's header on its 400-point median grid, bisected 36 times in ratio
 *   from [1, 1000] (detect.c finds the crossing with fewer bounds and must give the same
 *   ratio to the bit).
 */
#include "testutil.h"
#include "sigutil.h"

#include "gearrig/detect.h"
#include "gearrig/error.h"
#include "gearrig/harmonics.h"
#include "gearrig/numeric.h"
#include "gearrig/spectrum.h"

#include <math.h>

#define PI 3.14159265358979323846

static void
test_welch_dof_matches_the_closed_form_for_hann_at_half_overlap(void **state)
{
    (void)state;
    size_t ks[] = {1, 2, 3, 30};
    for (size_t i = 0; i < 4; i++) {
        double K = (double)ks[i], want = 2 * K / (1 + (1 - 1 / K) / 18);
        tu_assert_near(gr_detect_welch_dof(8192, 4096, ks[i]), want, 1e-6 * want);
    }
    /* No overlap: independent blocks, 2 per block. */
    tu_assert_near(gr_detect_welch_dof(4096, 4096, 7), 14.0, 1e-12);
    /* More averages, a lower threshold; never below 1. */
    double t1 = gr_detect_ratio(2.0, 7, 18, 0.005), t30 = gr_detect_ratio(57.0, 7, 18, 0.005);
    assert_true(t1 > t30 && t30 > 1);
}

/* Claims among lines and sidebands of noise-only spectra of K averages at 50 % overlap:
 * orders 1..16 of a 50 Hz "mesh" with 12.5 Hz shaft sidebands (fs 2048 Hz, N 4096, 0.5 Hz
 * lines, as at 4096 Hz and N 8192), so every line is searched as gr_harmonics_find searches
 * the real ones. Returns the rate of claimed main lines; *sb_rate that of sidebands. */
static double
false_alarm_rate(size_t K, int spectra, double *sb_rate, size_t *lines)
{
    size_t nfft = 4096, n = nfft / 2 * (K + 1);
    double *x = malloc(n * sizeof *x), *a = malloc((nfft / 2 + 1) * sizeof *a);
    su_rng r = {1000 + K};
    gr_spectrum_cfg sc = {2048, nfft, 0.5};
    gr_spectrum *s = gr_spectrum_create(&sc);
    gr_harmonics_cfg hc = GR_HARMONICS_DEFAULTS(50.0, 12.5);
    hc.orders = 16;
    hc.sidebands = 1;
    hc.speed_tol = 0;
    hc.dof = gr_detect_welch_dof(nfft, nfft / 2, K);
    size_t claims = 0, nl = 0, sbc = 0, nsb = 0;
    for (int t = 0; t < spectra; t++) {
        for (size_t i = 0; i < n; i++)
            x[i] = su_normal(&r);
        gr_spectrum_reset(s);
        gr_spectrum_push(s, x, n, 1);
        assert_int_equal(gr_spectrum_averages(s), K);
        gr_spectrum_result(s, GR_SPEC_AMP_PEAK, a, nfft / 2 + 1);
        gr_harmonics h;
        assert_int_equal(gr_harmonics_find(a, nfft / 2 + 1, 0.5, &hc, &h), GR_OK);
        for (size_t k = 0; k < h.n; k++) {
            if (!h.h[k].found)
                continue;
            nl++;
            claims += h.h[k].above_floor;
            for (size_t j = 0; j < h.h[k].nsb; j++)
                if (h.h[k].sb[j].found) {
                    nsb++;
                    sbc += h.h[k].sb[j].above_floor;
                }
        }
    }
    gr_spectrum_destroy(s);
    free(x);
    free(a);
    *sb_rate = (double)sbc / (double)nsb;
    *lines = nl;
    return (double)claims / (double)nl;
}

/* The median's grid (detect.c's header): Beta(r, n - r + 1) weights and chi2_nu / nu
 * quantiles at the midpoints of 400 cells of u = F(m), the n floor bins counted as n / 1.5. */
static void
plain_grid(double nu, size_t n_floor, double *q, double *wt)
{
    double n = fmax(1, floor((double)n_floor / 1.5)), r = floor(n / 2) + 1, a = r, b = n - r + 1;
    double sum = 0;
    for (int i = 0; i < 400; i++) {
        double u = (i + 0.5) / 400;
        double lw =
            (a - 1) * log(u) + (b - 1) * log1p(-u) - (lgamma(a) + lgamma(b) - lgamma(a + b));
        wt[i] = lw > -40 ? exp(lw) : 0;
        q[i] = wt[i] > 0 ? gr_numeric_chisq_qinv(1 - u, nu) / nu : 0;
        sum += wt[i];
    }
    for (int i = 0; i < 400; i++)
        wt[i] /= sum;
}

/* The bound P(false claim) at ratio t: the largest of M bins raised by the scalloping bound
 * 1 / W(1/2) against T times the median. */
static double
plain_bound(double t, double nu, size_t m_search, const double *q, const double *wt)
{
    double scallop = 1.0 / (sin(PI / 2) / (PI / 2 * 0.75)), c = nu * (t / scallop) * (t / scallop);
    double p = 0;
    for (int i = 0; i < 400; i++) {
        if (wt[i] == 0)
            continue;
        double one = gr_numeric_chisq_q(c * q[i], nu);
        p += wt[i] * -expm1((double)m_search * log1p(-one));
    }
    return p;
}

static void
test_ratio_is_the_plain_bisection_of_the_false_alarm_bound(void **state)
{
    (void)state;
    double nus[] = {2, 5.5, 57.3, 6819.257619186898}, alphas[] = {0.005, 0.05};
    size_t ms[] = {1, 5, 14}, ns[] = {12, 70};
    double q[400], wt[400];
    for (size_t i = 0; i < 4; i++)
        for (size_t k = 0; k < 2; k++) {
            plain_grid(nus[i], ns[k], q, wt);
            for (size_t j = 0; j < 3; j++)
                for (size_t l = 0; l < 2; l++) {
                    double lo = 1, hi = 1e3, want = 1;
                    if (plain_bound(lo, nus[i], ms[j], q, wt) > alphas[l]) {
                        for (int it = 0; it < 36; it++) {
                            double mid = sqrt(lo * hi);
                            if (plain_bound(mid, nus[i], ms[j], q, wt) > alphas[l])
                                lo = mid;
                            else
                                hi = mid;
                        }
                        want = hi;
                    }
                    double got = gr_detect_ratio(nus[i], ms[j], ns[k], alphas[l]);
                    if (got != want)
                        fail_msg("nu %g, M %zu, n %zu, alpha %g: %.17g, the bisection %.17g",
                                 nus[i], ms[j], ns[k], alphas[l], got, want);
                }
        }
}

static void
test_false_alarms_on_white_noise_stay_at_or_below_the_stated_rate(void **state)
{
    (void)state;
    /* 2400 lines (and 4800 sidebands) each: at a true rate of 0.5 % about 12 claims, so a
     * rate at or below 0.5 % measured here is not luck of one run (and the generator is
     * deterministic). The old fixed 6 dB floor claimed several per cent at one average. */
    size_t ks[] = {1, 3, 30};
    for (size_t i = 0; i < 3; i++) {
        double sb;
        size_t nl;
        double fa = false_alarm_rate(ks[i], 150, &sb, &nl);
        print_message("K = %2zu: %zu lines, false claims %.3f %% (lines), %.3f %% (sidebands)\n",
                      ks[i], nl, 100 * fa, 100 * sb);
        if (fa > GR_DETECT_ALPHA || sb > GR_DETECT_ALPHA)
            fail_msg("K = %zu: false claims %.3f %% of lines, %.3f %% of sidebands, above %.1f %%",
                     ks[i], 100 * fa, 100 * sb, 100 * GR_DETECT_ALPHA);
    }
}

static void
test_band_power_reads_a_line_smeared_by_speed_ripple(void **state)
{
    (void)state;
    /* 16 s at 4096 Hz, a 30-tooth pinion at 750 rpm whose speed rises and falls by 0.2 %
     * once over the record: line k wanders over k 375 Hz +- 0.75 k Hz, i.e. over +-6 bins at
     * 4x. Amplitudes 1, 0.6, 0.3, 0.5 and a little noise (sigma 0.01). The band-power
     * amplitude must read A / sqrt 2 within 1 % at every order; the peak, spread over the
     * bins, under-reads at 3x and 4x by far more. */
    size_t n = 4096 * 16;
    double *x = malloc(n * sizeof *x), T = 16, fsh = 12.5, eps = 0.002;
    const double amp[4] = {1.0, 0.6, 0.3, 0.5};
    su_rng r = {9};
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / 4096;
        double ang = 2 * PI * fsh * (t - eps * T / (2 * PI) * (cos(2 * PI * t / T) - 1));
        double v = 0.01 * su_normal(&r);
        for (int k = 1; k <= 4; k++)
            v += amp[k - 1] * cos(k * 30 * ang + 0.3 * k);
        x[i] = v;
    }
    gr_spectrum_cfg sc = {4096, 8192, 0.5};
    gr_spectrum *s = gr_spectrum_create(&sc);
    gr_spectrum_push(s, x, n, 1);
    double *a = malloc(4097 * sizeof *a);
    gr_spectrum_result(s, GR_SPEC_AMP_PEAK, a, 4097);
    gr_harmonics_cfg hc = GR_HARMONICS_DEFAULTS(375.0, 12.5);
    hc.orders = 4;
    hc.dof = gr_detect_welch_dof(8192, 4096, gr_spectrum_averages(s));
    gr_harmonics h;
    assert_int_equal(gr_harmonics_find(a, 4097, 0.5, &hc, &h), GR_OK);
    for (int k = 0; k < 4; k++) {
        double want = amp[k] / sqrt(2.0), got = h.h[k].amp_band_rms;
        print_message("%dx: peak rms %.4f, band rms %.4f (%.1f-%.1f Hz), true %.4f\n", k + 1,
                      h.h[k].amp_rms, got, h.h[k].band_lo_hz, h.h[k].band_hi_hz, want);
        if (fabs(got / want - 1) > 0.01)
            fail_msg("%dx: band rms %.5f, expected %.5f", k + 1, got, want);
    }
    assert_true(h.h[3].amp_rms < 0.8 * amp[3] / sqrt(2.0)); /* the peak under-reads */
    gr_spectrum_destroy(s);
    free(a);
    free(x);
}

static void
test_lines_above_fs_over_2_56_are_flagged_in_rolloff(void **state)
{
    (void)state;
    /* fs 4096 Hz: the anti-alias pass band ends at 1600 Hz; 4x of 375 Hz (1500 Hz) is
     * inside, 5x (1875 Hz) beyond. */
    double *a = calloc(4097, sizeof *a);
    for (int k = 1; k <= 5; k++)
        a[750 * k] = 1.0;
    gr_harmonics_cfg hc = GR_HARMONICS_DEFAULTS(375.0, 12.5);
    gr_harmonics h;
    assert_int_equal(gr_harmonics_find(a, 4097, 0.5, &hc, &h), GR_OK);
    for (int k = 0; k < 4; k++)
        assert_false(h.h[k].in_rolloff);
    assert_true(h.h[4].in_rolloff);
    free(a);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_welch_dof_matches_the_closed_form_for_hann_at_half_overlap),
        cmocka_unit_test(test_ratio_is_the_plain_bisection_of_the_false_alarm_bound),
        cmocka_unit_test(test_false_alarms_on_white_noise_stay_at_or_below_the_stated_rate),
        cmocka_unit_test(test_band_power_reads_a_line_smeared_by_speed_ripple),
        cmocka_unit_test(test_lines_above_fs_over_2_56_are_flagged_in_rolloff),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
