/* tests/test_sdof.c: the single-degree-of-freedom spur pair with backlash (gearrig/sdof.h)
 * against closed forms:
 *
 * - the linear limit: while x > 1 throughout (the drive flank never separates), y = x - 1
 *   obeys y'' + 2 zeta y' + y = F_m + F_a cos(Omega tau), so the periodic response is
 *   x = 1 + F_m + F_a cos(Omega tau - phi) / D, D = sqrt((1 - Omega^2)^2 + (2 zeta Omega)^2),
 *   sampled at tau = k T as x = 1 + F_m + F_a (1 - Omega^2) / D^2, x' = F_a 2 zeta Omega^2 / D^2
 *   (as tests/test_poincare.c works out), with the Floquet multipliers
 *   exp((-zeta +- i sqrt(1 - zeta^2)) T);
 * - the impact threshold: that response reaches the backlash (min x = 1) at
 *   F_a* = F_m D. Below it the linear response is the solution; above it the linear
 *   solution would enter the gap, where the field differs, so the true response must leave
 *   it: the flanks separate and the Poincare point leaves the linear one;
 * - the energy balance over one period of any trajectory, impacts included:
 *   E = x'^2 / 2 + k(tau) V(x), V the potential of f (V = (x -+ 1)^2 / 2 in contact, 0 in
 *   the gap), dE/dtau = (F_m + F_a cos Omega tau) x' - 2 zeta x'^2 + k'(tau) V(x), so
 *   E(T) - E(0) = W - D + P over the integrals of the three terms.
 */
#include "testutil.h"

#include "gearrig/error.h"
#include "gearrig/floquet.h"
#include "gearrig/sdof.h"
#include "gearrig/units.h"

#include <math.h>

static const gr_ode_cfg ode = {.method = GR_ODE_ADAMS, .rtol = 1e-10, .atol = 1e-12};

static double
dyn_factor(const gr_sdof *s)
{
    double w2 = s->omega * s->omega;
    return sqrt((1.0 - w2) * (1.0 - w2) + 4.0 * s->zeta * s->zeta * w2);
}

/* The linear limit's periodic point at tau = k T. */
static void
linear_point(const gr_sdof *s, double *y)
{
    double d = dyn_factor(s), w2 = s->omega * s->omega;
    y[0] = 1.0 + s->f_mean + s->f_amp * (1.0 - w2) / (d * d);
    y[1] = s->f_amp * 2.0 * s->zeta * w2 / (d * d);
}

/* Sample the pair after a transient from rest or from the linear limit's point (a backlash
 * pair has coexisting responses: from rest, F_a 2 % below the threshold lands on an
 * impacting one (x down to -0.27) although the linear one exists, so the start is chosen);
 * the lowest x over the last period into *xmin. */
static void
run(gr_sdof *s, bool from_rest, gr_poincare *p, gr_class *c, double *xmin)
{
    gr_system sys;
    gr_sdof_init(s, &ode, &sys);
    gr_poincare_cfg cfg = {.transient_periods = 400, .sample_periods = 32};
    assert_int_equal(gr_poincare_cfg_check(&cfg), GR_OK);
    double y0[2] = {1.0 + s->f_mean, 0.0}; /* at rest on the drive flank */
    if (!from_rest)
        linear_point(s, y0);
    gr_flow *f = gr_poincare_flow_create(&sys, s, 0.0, y0);
    assert_non_null(f);
    double T = gr_poincare_system_period(&sys, s);
    assert_int_equal(gr_poincare_run(f, T, &cfg, p), GR_OK);
    assert_int_equal(gr_poincare_classify(p, &sys, &cfg, NAN, NAN, c), GR_OK);
    double t = gr_poincare_flow_time(f), y[2];
    *xmin = INFINITY;
    for (int k = 1; k <= 2000; k++) {
        assert_int_equal(gr_poincare_flow_advance(f, t + T * k / 2000.0, y), GR_OK);
        *xmin = fmin(*xmin, y[0]);
    }
    gr_poincare_flow_destroy(f);
}

static void
test_linear_limit_matches_the_closed_form_response_and_multipliers(void **state)
{
    (void)state;
    /* Omega 0.8, zeta 0.05, F_m 0.5, F_a 0.1: D = 0.36878, amplitude 0.2712 < F_m, so
     * x >= 1.2288 > 1: no separation. Transient 400 T, e^{-0.05 * 400 * 7.85}: nil. */
    gr_sdof s = {.zeta = 0.05, .f_mean = 0.5, .f_amp = 0.1, .omega = 0.8};
    gr_poincare p;
    gr_class c;
    double xmin;
    run(&s, true, &p, &c, &xmin);
    double d = dyn_factor(&s), w2 = s.omega * s.omega;
    assert_int_equal(c.motion, GR_MOTION_PERIODIC);
    assert_int_equal(c.period, 1);
    tu_assert_near(p.pts[0], 1.0 + s.f_mean + s.f_amp * (1.0 - w2) / (d * d), 1e-8);
    tu_assert_near(p.pts[1], s.f_amp * 2.0 * s.zeta * w2 / (d * d), 1e-8);
    /* the lowest point: 1 + F_m - F_a / D, to the 2000-point grid's cos(pi / 2000) */
    tu_assert_near(xmin, 1.0 + s.f_mean - s.f_amp / d, 2e-6);
    /* multipliers exp((-zeta +- i w_d) T), a pair of modulus e^{-zeta T} */
    gr_system sys;
    gr_sdof_init(&s, &ode, &sys);
    gr_floquet f;
    assert_int_equal(gr_floquet_orbit(&sys, &s, p.t_first, p.pts, 1, NULL, &f), GR_OK);
    double T = 2.0 * GR_PI / s.omega, wd = sqrt(1.0 - s.zeta * s.zeta);
    tu_assert_near(f.s.max_modulus, exp(-s.zeta * T), 1e-6);
    tu_assert_near(f.mult_re[0], exp(-s.zeta * T) * cos(wd * T), 1e-6);
    assert_int_equal(f.s.verdict, GR_FLOQUET_STABLE);
    gr_floquet_free(&f);
    gr_poincare_free(&p);
}

static void
test_flanks_separate_just_above_the_impact_threshold(void **state)
{
    (void)state;
    gr_sdof s = {.zeta = 0.05, .f_mean = 0.5, .omega = 0.8};
    const double fa_star = s.f_mean * dyn_factor(&s); /* 0.18439 */
    double d = dyn_factor(&s), w2 = s.omega * s.omega;
    gr_poincare p;
    gr_class c;
    double xmin;
    /* 2 % below: the linear response, its lowest point 1 + 0.02 F_m = 1.01 */
    assert_int_equal(gr_sdof_set(&s, GR_SDOF_FORCE_AMP, 0.98 * fa_star), GR_OK);
    run(&s, false, &p, &c, &xmin);
    assert_int_equal(c.period, 1);
    tu_assert_near(xmin, 1.01, 2e-6);
    tu_assert_near(p.pts[0], 1.0 + s.f_mean + s.f_amp * (1.0 - w2) / (d * d), 1e-8);
    gr_poincare_free(&p);
    /* 2 % above: the linear response would dip to 0.99, into the gap; the true one
     * separates (x < 1 somewhere) and is no longer the linear one. */
    assert_int_equal(gr_sdof_set(&s, GR_SDOF_FORCE_AMP, 1.02 * fa_star), GR_OK);
    run(&s, false, &p, &c, &xmin);
    assert_true(xmin < 1.0);
    double lin = 1.0 + s.f_mean + s.f_amp * (1.0 - w2) / (d * d);
    assert_true(fabs(p.pts[0] - lin) > 1e-6);
    gr_poincare_free(&p);
}

/* ---- energy balance ---- */

static double
potential(double x)
{
    double f = gr_sdof_restoring(x);
    return 0.5 * f * f;
}

/* x, x', W, D, P (see the file's comment) */
static int
energy_rhs(double tau, const double *y, double *f, void *user)
{
    const gr_sdof *s = user;
    gr_sdof_rhs(tau, y, f, user);
    double dk = -s->k_amp * s->omega * sin(s->omega * tau + s->phi_k);
    f[2] = (s->f_mean + s->f_amp * cos(s->omega * tau)) * y[1];
    f[3] = 2.0 * s->zeta * y[1] * y[1];
    f[4] = dk * potential(y[0]);
    return 0;
}

static int
energy_roots(double tau, const double *y, double *g, void *user)
{
    (void)tau;
    (void)user;
    g[0] = y[0] - 1.0;
    g[1] = y[0] + 1.0;
    return 0;
}

static double
energy(const gr_sdof *s, double tau, const double *y)
{
    double k = 1.0 + s->k_amp * cos(s->omega * tau + s->phi_k);
    return 0.5 * y[1] * y[1] + k * potential(y[0]);
}

static void
test_energy_balances_over_a_period_with_impacts(void **state)
{
    (void)state;
    /* Light load, strong excitation: double-sided impacts (x crosses -1 and +1), with a
     * stiffness harmonic, after 100 periods from rest at the drive flank. */
    gr_sdof s = {
        .zeta = 0.05, .f_mean = 0.1, .f_amp = 0.6, .k_amp = 0.2, .phi_k = 0.3, .omega = 1.2};
    gr_system sys = {.n = 5,
                     .rhs = energy_rhs,
                     .nroots = 2,
                     .roots = energy_roots,
                     .period = 2.0 * GR_PI / s.omega,
                     .ode = ode};
    double y[5] = {1.1, 0.0, 0.0, 0.0, 0.0};
    gr_flow *f = gr_poincare_flow_create(&sys, &s, 0.0, y);
    assert_non_null(f);
    const double T = sys.period;
    assert_int_equal(gr_poincare_flow_advance(f, 100.0 * T, y), GR_OK);
    double lo = INFINITY, hi = -INFINITY;
    for (int period = 0; period < 3; period++) {
        double t0 = gr_poincare_flow_time(f), e0 = energy(&s, t0, y);
        y[2] = y[3] = y[4] = 0.0;
        assert_int_equal(gr_poincare_flow_reset(f, t0, y), GR_OK);
        for (int k = 1; k <= 200; k++) {
            assert_int_equal(gr_poincare_flow_advance(f, t0 + T * k / 200.0, y), GR_OK);
            lo = fmin(lo, y[0]);
            hi = fmax(hi, y[0]);
        }
        double e1 = energy(&s, t0 + T, y);
        /* each term is O(1); the integrator's 1e-10 over ~1000 steps: 1e-7 allowed */
        tu_assert_near(e1 - e0, y[2] - y[3] + y[4], 1e-7);
        assert_true(y[3] > 0.01); /* damping did work: the check is not 0 = 0 */
    }
    assert_true(lo < -1.0 && hi > 1.0); /* both flanks struck */
    gr_poincare_flow_destroy(f);
}

/* No load, no damping, no excitation: from x = 0 at x' = 1/2 the pair flies through the gap
 * (x'' = 0) to x = 1 in tau = 2, rides the drive flank for half a cycle (x - 1 = sin(tau) / 2,
 * tau in [0, pi]), flies back across the whole gap (4), rides the back flank (pi) and returns
 * to x = 0 (2): over 8 + 2 pi the gap holds 8, each flank pi, and x spans -1.5 to 1.5. */
static void
test_measures_time_the_gap_and_the_flanks_of_a_free_impact_cycle(void **state)
{
    (void)state;
    gr_sdof s = {.omega = 1.0};
    gr_system sys;
    gr_sdof_init(&s, &ode, &sys);
    double y0[2] = {0.0, 0.5}, m[GR_SDOF_NMEASURE];
    const double span = 8.0 + 2.0 * GR_PI;
    assert_int_equal(gr_sdof_measure(&s, 0.0, y0, span, m), GR_OK);
    /* the roots are located to about 1e-12 in tau; the extremes at x' = 0 to rtol */
    tu_assert_near(m[GR_SDOF_GAP], 8.0 / span, 1e-9);
    tu_assert_near(m[GR_SDOF_BACK], GR_PI / span, 1e-9);
    tu_assert_near(m[GR_SDOF_X_MAX], 1.5, 1e-9);
    tu_assert_near(m[GR_SDOF_X_MIN], -1.5, 1e-9);
    assert_int_equal(gr_sdof_measure(&s, 0.0, y0, 0.0, m), GR_EINVAL);
}

static void
test_bad_parameters_are_refused(void **state)
{
    (void)state;
    gr_sdof s = {.zeta = 0.05, .omega = 1.0};
    assert_int_equal(gr_sdof_set(&s, GR_SDOF_OMEGA, 0.0), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "Omega");
    assert_int_equal(gr_sdof_set(&s, GR_SDOF_ZETA, 1.0), GR_EINVAL);
    assert_int_equal(gr_sdof_set(&s, GR_SDOF_STIFF_AMP, -0.1), GR_EINVAL);
    assert_int_equal(gr_sdof_set(&s, GR_SDOF_FORCE_AMP, NAN), GR_EINVAL);
    assert_int_equal(gr_sdof_set(&s, GR_SDOF_OMEGA, 2.0), GR_OK);
    tu_assert_near(s.omega, 2.0, 0.0);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_limit_matches_the_closed_form_response_and_multipliers),
        cmocka_unit_test(test_flanks_separate_just_above_the_impact_threshold),
        cmocka_unit_test(test_energy_balances_over_a_period_with_impacts),
        cmocka_unit_test(test_measures_time_the_gap_and_the_flanks_of_a_free_impact_cycle),
        cmocka_unit_test(test_bad_parameters_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
