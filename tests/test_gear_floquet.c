/* tests/test_gear_floquet.c: the Floquet check on the gear model (gearsys.h, sweep.h).
 *
 * The OSG of configs/osg.ini at Table 4's point (e = 0) above Omega 2.4: its slowest
 * multipliers lie at 0.95-0.97 per mesh period, so after 300 transient periods a deviation
 * is still about the same-point tolerance (0.963^300 = 1.2e-5) and the class read from the
 * samples depends on where the transient began (measured: "period" 2, 4, 5 and
 * quasi-periodic at some of these points, docs/sweeps.md). A period-1 orbit is known here
 * not from this code's earlier output but by definition: Newton finds x* with
 * |P(x*) - x*| within the same-point tolerance and every multiplier of P at x* inside the
 * unit circle beyond its error estimate. Two sweeps over different ranges and steps (so
 * different continuation starts) must then give period-1 at every point, with the check,
 * and agree where their Omega values coincide.
 */
#include "testutil.h"

#include "gearrig/error.h"
#include "gearrig/gearsys.h"
#include "gearrig/sweep.h"

#include <math.h>

static void
run_with(double from, double to, long steps, bool lyapunov, bool floquet, gr_sweep *s)
{
    gr_gearsys_model m;
    assert_int_equal(gr_gearsys_model_load("configs/osg.ini", GR_GEARSYS_SPEED, NAN, true, &m),
                     GR_OK);
    double y0[GR_DYN_NSTATE];
    gr_gearsys_start(&m.g, y0);
    gr_sweep_cfg c = {.from = from,
                      .to = to,
                      .steps = steps,
                      .direction = GR_SWEEP_UP,
                      .chains = 1,
                      .continue_from = GR_CONTINUE_TRANSIENT,
                      .poincare = {.transient_periods = 300, .sample_periods = 100},
                      .lyapunov = lyapunov,
                      .threads = 2,
                      .y0 = y0,
                      .floquet = floquet};
    assert_int_equal(gr_sweep_run(&m.sys, &m.g, &c, s), GR_OK);
    gr_gearsys_model_free(&m);
}

static void
run(double from, double to, long steps, gr_sweep *s)
{
    run_with(from, to, steps, false, true, s);
}

static void
check_period_one(const gr_sweep *s, size_t *misread)
{
    for (size_t k = 0; k < s->count; k++) {
        const gr_sweep_point *pt = &s->pts[k];
        assert_int_equal(pt->status, GR_OK);
        assert_true(pt->has_floquet);
        assert_true(pt->floquet.converged);
        assert_true(pt->floquet.residual <= 1.0);
        assert_true(pt->floquet.verdict == GR_FLOQUET_STABLE
                    || pt->floquet.verdict == GR_FLOQUET_NEAR);
        assert_true(pt->floquet.max_modulus + 3.0 * pt->floquet.modulus_err < 1.0);
        assert_int_equal(pt->cls.motion, GR_MOTION_PERIODIC);
        assert_int_equal(pt->cls.period, 1);
        *misread += pt->sampled_period != 1;
    }
}

static void
test_osg_period_one_orbits_above_omega_2_4_whatever_the_sweep_range(void **state)
{
    (void)state;
    gr_sweep a, b;
    run(2.45, 3.0, 12, &a); /* Omega 2.45, 2.5, ..., 3.0 */
    run(2.65, 2.95, 7, &b); /* 2.65, 2.7, ..., 2.95: other starts */
    size_t misread = 0;
    check_period_one(&a, &misread);
    check_period_one(&b, &misread);
    print_message("points whose samples alone did not read period 1: %zu of %zu\n", misread,
                  a.count + b.count);
    /* where the grids meet, the same orbit: multipliers equal within their errors */
    size_t met = 0;
    for (size_t i = 0; i < a.count; i++)
        for (size_t j = 0; j < b.count; j++)
            if (fabs(a.pts[i].param - b.pts[j].param) < 1e-9) {
                met++;
                tu_assert_near(a.pts[i].floquet.max_modulus, b.pts[j].floquet.max_modulus,
                               3.0 * (a.pts[i].floquet.modulus_err + b.pts[j].floquet.modulus_err)
                                   + 1e-6);
            }
    assert_true(met >= 5);
    gr_sweep_free(&a);
    gr_sweep_free(&b);
}

/* The OSG at Omega 3 (e = 0, 300 + 100 periods): its exponent is clearly negative
 * (lambda_max about -0.05 per period, se 0.005: docs/sweeps.md), so its motion is a sink,
 * no torus, and its samples read quasi-periodic under the old rule (the fixed same-point
 * tolerance, 1e-5 of each state's size, lay below the integrator's scatter on the five
 * small velocity components). The period is known independently: Newton on P finds a
 * period-1 orbit with every multiplier inside the unit circle (the check's run below). The
 * class from the samples and the exponent alone, with the tolerance widened to the measured
 * scatter, must be that period-1 or unresolved, never quasi-periodic. */
static void
test_osg_at_omega_3_contracting_is_period_one_or_unresolved_never_quasi_periodic(void **state)
{
    (void)state;
    gr_sweep plain, checked;
    run_with(3.0, 3.0, 1, true, false, &plain);
    run_with(3.0, 3.0, 1, false, true, &checked);
    const gr_sweep_point *pt = &plain.pts[0], *ck = &checked.pts[0];
    assert_int_equal(pt->status, GR_OK);
    assert_true(pt->has_lyap);
    if (!(pt->lyap.per_period < -fmax(0.01, 3.0 * pt->lyap.se_per_period)))
        fail_msg("no longer clearly contracting (%g +- %g): choose another point",
                 pt->lyap.per_period, pt->lyap.se_per_period);
    /* the independent answer: Newton's stable period-1 orbit */
    assert_true(ck->has_floquet && ck->floquet.converged && ck->floquet.period == 1);
    assert_true(ck->floquet.max_modulus + 3.0 * ck->floquet.modulus_err < 1.0);
    print_message("OSG Omega 3: lambda %.4g +- %.2g per period, class %s, period %d\n",
                  pt->lyap.per_period, pt->lyap.se_per_period,
                  gr_poincare_motion_name(pt->cls.motion), pt->cls.period);
    assert_int_not_equal(pt->cls.motion, GR_MOTION_QUASIPERIODIC);
    assert_true(pt->cls.motion == GR_MOTION_UNRESOLVED
                || (pt->cls.motion == GR_MOTION_PERIODIC && pt->cls.period == 1));
    gr_sweep_free(&plain);
    gr_sweep_free(&checked);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_osg_period_one_orbits_above_omega_2_4_whatever_the_sweep_range),
        cmocka_unit_test(
            test_osg_at_omega_3_contracting_is_period_one_or_unresolved_never_quasi_periodic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
