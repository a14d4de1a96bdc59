/* tests/test_order.c: tachometer pulses, the speed profile and computed order tracking.
 *
 * References, none of them this code's output: a run-up whose shaft angle is known in
 * closed form, theta(t) = n0 t + (n1 - n0) t^2 / (2 T) revolutions (speed n0 -> n1 rev/s
 * linearly over T), 600 -> 900 rpm over 20 s: 250 revolutions. The vibration is tied to the
 * shaft: orders 30 (amplitude 1.0), 60 (0.5) and 7 (0.3), cos(2 pi k theta(t)), in white
 * noise of sigma 0.01. In time its lines sweep 300-450 Hz and 600-900 Hz, so an ordinary
 * spectrum smears them; tracked at constant angle they must read their amplitudes within
 * 1 %. The tachometer gives a smooth pulse per 1/ppr revolution (a magnetic pickup's
 * near-sine), 0-5 V, at 1 and at 60 pulses a revolution. Its profile (the mean speed over
 * each revolution) must read n0 + (n1 - n0) t / T within 0.1 % at the revolution's middle
 * time (for a linear ramp in speed the time-mean over a revolution differs from the value
 * at the middle time by about (dn/dt dt)^2 / (12 n^2) ~ 1e-5 here).
 */
#include "testutil.h"
#include "sigutil.h"

#include "gearrig/error.h"
#include "gearrig/harmonics.h"
#include "gearrig/order.h"
#include "gearrig/spectrum.h"

#include <math.h>

#define TWO_PI 6.283185307179586
#define FS 4096.0
#define T_S 20.0
#define N0 10.0 /* rev/s, 600 rpm */
#define N1 15.0 /* 900 rpm */

static double
theta(double t)
{
    return N0 * t + (N1 - N0) * t * t / (2 * T_S);
}

static void
check_run_up(int ppr)
{
    size_t n = (size_t)(FS * T_S);
    double *x = malloc(n * sizeof *x), *tach = malloc(n * sizeof *tach);
    su_rng r = {(uint64_t)ppr + 3};
    const int ord[3] = {30, 60, 7};
    const double amp[3] = {1.0, 0.5, 0.3};
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / FS, th = theta(t);
        double v = 0.01 * su_normal(&r);
        for (int k = 0; k < 3; k++)
            v += amp[k] * cos(TWO_PI * ord[k] * th);
        x[i] = v;
        tach[i] = 2.5 - 2.5 * cos(TWO_PI * ppr * th); /* rises through 2.5 V at each 1/ppr */
    }
    gr_tacho_cfg tc = {NAN, NAN, ppr};
    double *times = NULL;
    size_t count = 0;
    assert_int_equal(gr_tacho_pulses(tach, n, FS, &tc, &times, &count), GR_OK);
    /* Pulses at theta = (k + 1/4) / ppr (the rising middle of 1 - cos): 250 ppr of them. */
    assert_true(count >= (size_t)(249 * ppr) && count <= (size_t)(250 * ppr));
    double *tm = malloc(count * sizeof *tm), *rpm = malloc(count * sizeof *rpm), worst = 0;
    size_t np = gr_tacho_profile(times, count, ppr, tm, rpm);
    assert_int_equal(np, count - (size_t)ppr);
    for (size_t i = 0; i < np; i++) {
        double want = 60 * (N0 + (N1 - N0) * tm[i] / T_S);
        worst = fmax(worst, fabs(rpm[i] / want - 1));
    }
    print_message("ppr %d: %zu pulses, speed profile within %.2e\n", ppr, count, worst);
    assert_true(worst < 1e-3);
    double *y = NULL;
    size_t ny = 0, P = 256;
    assert_int_equal(gr_order_track(x, n, FS, times, count, ppr, P, &y, &ny), GR_OK);
    /* Order spectrum: 16 revolutions a block (1/16 order lines), 50 % overlap. */
    gr_spectrum_cfg sc = {(double)P, P * 16, 0.5};
    gr_spectrum *s = gr_spectrum_create(&sc);
    assert_int_equal(gr_spectrum_push(s, y, ny, 1), GR_OK);
    size_t nb = gr_spectrum_bins(s);
    double *a = malloc(nb * sizeof *a), df = gr_spectrum_df_hz(s);
    assert_int_equal(gr_spectrum_result(s, GR_SPEC_AMP_PEAK, a, nb), GR_OK);
    for (int k = 0; k < 3; k++) {
        double f, A;
        assert_int_equal(gr_hann_tone(a, nb, df, ord[k] - 0.25, ord[k] + 0.25, &f, &A), GR_OK);
        print_message("ppr %d: order %d reads %.4f at order %.4f (true %.3f)\n", ppr, ord[k], A, f,
                      amp[k]);
        if (fabs(A / amp[k] - 1) > 0.01 || fabs(f - ord[k]) > 0.01)
            fail_msg("ppr %d, order %d: %.5f at %.4f, expected %.3f", ppr, ord[k], A, f, amp[k]);
    }
    gr_spectrum_destroy(s);
    free(a);
    free(y);
    free(tm);
    free(rpm);
    free(times);
    free(x);
    free(tach);
}

static void
test_run_up_with_one_pulse_a_revolution_reads_its_orders_within_1_percent(void **state)
{
    (void)state;
    check_run_up(1);
}

static void
test_run_up_with_60_pulses_a_revolution_reads_its_orders_within_1_percent(void **state)
{
    (void)state;
    check_run_up(60);
}

static void
test_a_flat_tacho_gives_no_speed(void **state)
{
    (void)state;
    double x[4096] = {0};
    gr_tacho_cfg tc = {NAN, NAN, 1};
    double *t = NULL;
    size_t c = 0;
    assert_int_equal(gr_tacho_pulses(x, 4096, FS, &tc, &t, &c), GR_EINVAL);
    tu_assert_contains(gr_errmsg(), "pulses");
    assert_null(t);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_run_up_with_one_pulse_a_revolution_reads_its_orders_within_1_percent),
        cmocka_unit_test(test_run_up_with_60_pulses_a_revolution_reads_its_orders_within_1_percent),
        cmocka_unit_test(test_a_flat_tacho_gives_no_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
