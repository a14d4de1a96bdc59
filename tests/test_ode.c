/* tests/test_ode.c: the CVODE wrapper against closed-form solutions.
 *
 * - x'' = -w^2 x, x(0) = 1: x = cos(w t); its zeros at t_k = (k + 1/2) pi / w.
 * - The dead-zone oscillator x'' = -w^2 f(x, b) (Eq. 13's clearance function): released at
 *   rest from x = b + A it rings half a period pi/w in contact on each side and crosses the
 *   gap 2b at the contact speed A w twice, so its period is T = 2 pi / w + 4 b / (A w).
 * Tolerances: the solver runs at rtol 1e-10; errors of a few 1e-8 relative are allowed for
 * the accumulation over ten oscillations and for root location (CVODE locates roots to
 * about 100 ulp of t, far below the tolerances here).
 */
#include "testutil.h"

#include "gearrig/error.h"
#include "gearrig/ode.h"
#include "gearrig/units.h"

#include <math.h>

#define W (2.0 * GR_PI * 50.0) /* 50 Hz */

static int
harmonic(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    (void)user;
    ydot[0] = y[1];
    ydot[1] = -W * W * y[0];
    return 0;
}

static int
position_root(double t, const double *y, double *g, void *user)
{
    (void)t;
    (void)user;
    g[0] = y[0];
    return 0;
}

static gr_ode_cfg
tight(gr_ode_method method)
{
    return (gr_ode_cfg){.method = method, .rtol = 1e-10, .atol = 1e-12};
}

static void
run_harmonic(gr_ode_method method)
{
    const double y0[2] = {1.0, 0.0};
    gr_ode_cfg cfg = tight(method);
    gr_ode *o = gr_ode_create(2, harmonic, NULL, &cfg, 0.0, y0);
    assert_non_null(o);
    double y[2], t;
    for (int i = 1; i <= 20; i++) {
        double tout = i * 0.005;
        assert_int_equal(gr_ode_advance(o, tout, &t, y, NULL), GR_OK);
        /* A stop time is reached exactly, not approximately. */
        assert_true(t == tout);
        tu_assert_near(y[0], cos(W * t), 2e-7);
        tu_assert_near(y[1], -W * sin(W * t), 2e-7 * W);
    }
    gr_ode_stats st;
    gr_ode_get_stats(o, &st);
    assert_true(st.steps > 0 && st.rhs_evals >= st.steps);
    gr_ode_destroy(o);
}

static void
test_bdf_follows_the_cosine(void **state)
{
    (void)state;
    run_harmonic(GR_ODE_BDF);
}

static void
test_adams_follows_the_cosine(void **state)
{
    (void)state;
    run_harmonic(GR_ODE_ADAMS);
}

static void
test_roots_are_found_once_each_at_the_closed_form_times(void **state)
{
    (void)state;
    const double y0[2] = {1.0, 0.0};
    gr_ode_cfg cfg = tight(GR_ODE_ADAMS);
    gr_ode *o = gr_ode_create(2, harmonic, NULL, &cfg, 0.0, y0);
    assert_non_null(o);
    assert_int_equal(gr_ode_set_roots(o, 1, position_root), GR_OK);
    double y[2], t = 0.0;
    int found = 0;
    /* 0.1 s at 50 Hz: zeros at (k + 1/2) / 100 s, k = 0..9. */
    while (t < 0.1) {
        bool root;
        assert_int_equal(gr_ode_advance(o, 0.1, &t, y, &root), GR_OK);
        if (!root)
            break;
        double expect = (found + 0.5) * GR_PI / W;
        tu_assert_near(t, expect, 1e-10);
        /* cos falls through zero first, then rises: directions alternate. */
        assert_int_equal(gr_ode_roots_found(o)[0], found % 2 == 0 ? -1 : +1);
        found++;
    }
    assert_int_equal(found, 10);
    assert_true(t == 0.1);
    gr_ode_stats st;
    gr_ode_get_stats(o, &st);
    assert_int_equal(st.roots_found, 10);
    assert_int_equal(st.reinits, 10);
    gr_ode_destroy(o);
}

typedef struct {
    double b; /* half gap [m] */
} deadzone;

static double
clearance(double x, double b)
{
    return x > b ? x - b : x < -b ? x + b : 0.0;
}

static int
deadzone_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    const deadzone *d = user;
    ydot[0] = y[1];
    ydot[1] = -W * W * clearance(y[0], d->b);
    return 0;
}

/* Roots: the two contact boundaries x = +-b, and the velocity (turning points). */
static int
deadzone_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    const deadzone *d = user;
    g[0] = y[0] - d->b;
    g[1] = y[0] + d->b;
    g[2] = y[1];
    return 0;
}

static void
test_dead_zone_oscillator_has_the_closed_form_period(void **state)
{
    (void)state;
    deadzone d = {.b = 1e-5};
    const double amp = 2e-5;
    const double y0[2] = {d.b + amp, 0.0};
    gr_ode_cfg cfg = tight(GR_ODE_ADAMS);
    cfg.atol = 1e-16;
    gr_ode *o = gr_ode_create(2, deadzone_rhs, &d, &cfg, 0.0, y0);
    assert_non_null(o);
    assert_int_equal(gr_ode_set_roots(o, 3, deadzone_roots), GR_OK);
    const double period = 2.0 * GR_PI / W + 4.0 * d.b / (amp * W);
    double y[2], t = 0.0, last_max = 0.0;
    int maxima = 0, boundary_crossings = 0;
    while (maxima < 5) {
        bool root;
        assert_int_equal(gr_ode_advance(o, 1.0, &t, y, &root), GR_OK);
        assert_true(root);
        const int *r = gr_ode_roots_found(o);
        if (r[0] || r[1])
            boundary_crossings++;
        if (r[2] == -1) { /* velocity falling through zero: a maximum of x */
            if (maxima > 0)
                if (fabs(t - last_max - period) > 1e-8 * period)
                    fail_msg("period %.12g s, closed form %.12g s", t - last_max, period);
            /* No energy lost or gained: the local error is held at 1e-10 relative, and over
             * the ~10^4 steps and 4 restarts per period the peak may drift by 1e-7. */
            tu_assert_near(y[0], d.b + amp, 1e-7 * amp);
            last_max = t;
            maxima++;
        }
    }
    /* Released at a maximum (a root at t = 0 is not reported), the fifth maximum found is
     * five periods later: four boundary crossings in each. */
    assert_int_equal(boundary_crossings, 20);
    gr_ode_destroy(o);
}

static void
test_step_limit_failure_names_the_time_and_cvode_message(void **state)
{
    (void)state;
    const double y0[2] = {1.0, 0.0};
    gr_ode_cfg cfg = tight(GR_ODE_BDF);
    cfg.max_steps = 5;
    gr_ode *o = gr_ode_create(2, harmonic, NULL, &cfg, 0.0, y0);
    assert_non_null(o);
    double y[2], t;
    assert_int_equal(gr_ode_advance(o, 10.0, &t, y, NULL), GR_ESOLVER);
    tu_assert_contains(gr_error_msg(), "integration failed at t = ");
    tu_assert_contains(gr_error_msg(), "CV_TOO_MUCH_WORK");
    assert_true(t > 0.0 && t < 10.0);
    gr_ode_destroy(o);
}

static int
failing_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)user;
    ydot[0] = -y[0];
    return t > 0.5 ? -1 : 0;
}

static void
test_rhs_failure_stops_the_integration(void **state)
{
    (void)state;
    const double y0[1] = {1.0};
    gr_ode_cfg cfg = tight(GR_ODE_BDF);
    gr_ode *o = gr_ode_create(1, failing_rhs, NULL, &cfg, 0.0, y0);
    assert_non_null(o);
    double y[1], t;
    assert_int_equal(gr_ode_advance(o, 1.0, &t, y, NULL), GR_ESOLVER);
    tu_assert_contains(gr_error_msg(), "CV_RHSFUNC_FAIL");
    gr_ode_destroy(o);
}

static void
test_bad_configuration_is_refused(void **state)
{
    (void)state;
    const double y0[1] = {1.0};
    gr_ode_cfg cfg = tight(GR_ODE_BDF);
    cfg.rtol = 0.0;
    assert_null(gr_ode_create(1, failing_rhs, NULL, &cfg, 0.0, y0));
    tu_assert_contains(gr_error_msg(), "relative tolerance");
    cfg = tight(GR_ODE_BDF);
    cfg.atol = -1.0;
    assert_null(gr_ode_create(1, failing_rhs, NULL, &cfg, 0.0, y0));
    cfg = tight(GR_ODE_BDF);
    gr_ode *o = gr_ode_create(1, failing_rhs, NULL, &cfg, 0.0, y0);
    double y[1], t;
    /* Going backwards is a caller's error, not a solver failure. */
    assert_int_equal(gr_ode_advance(o, 0.0, &t, y, NULL), GR_EINVAL);
    gr_ode_destroy(o);
}

/* ode.c's vector kernels give the serial kernels' results to the bit, for the sizes the
 * models use and for odd ones. */
static void
test_vector_kernels_match_the_serial_ones_bit_for_bit(void **state)
{
    (void)state;
    const size_t sizes[] = {1, 2, 3, 10, 12, 17};
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++)
        assert_int_equal(gr_ode_vector_ops_check(sizes[k]), 0);
}

/* One step at a time to a stop time, reading the dense output between steps: the state at
 * any time inside the last step is cos(w t) to the solver's tolerance, and the stop time is
 * reached exactly. */
static void
test_step_and_dense_output_follow_the_cosine(void **state)
{
    (void)state;
    const double y0[2] = {1.0, 0.0};
    gr_ode_cfg cfg = tight(GR_ODE_ADAMS);
    gr_ode *o = gr_ode_create(2, harmonic, NULL, &cfg, 0.0, y0);
    assert_non_null(o);
    double tstop = 0.1, t = 0.0, tprev = 0.0, y[2], yd[2];
    long steps = 0;
    while (t < tstop) {
        assert_int_equal(gr_ode_step(o, tstop, &t, y, NULL), GR_OK);
        assert_true(t > tprev && t <= tstop);
        steps++;
        for (int k = 1; k <= 3; k++) { /* inside the step just taken */
            double tk = tprev + (t - tprev) * k / 3.0;
            assert_int_equal(gr_ode_state_at(o, tk, yd), GR_OK);
            tu_assert_near(yd[0], cos(W * tk), 2e-7);
            tu_assert_near(yd[1], -W * sin(W * tk), 2e-7 * W);
        }
        tprev = t;
    }
    assert_true(t == tstop);
    assert_true(steps > 10); /* it did step, not jump to the end */
    /* Outside the last step there is no dense output. */
    assert_int_equal(gr_ode_state_at(o, 0.01, yd), GR_ESOLVER);
    tu_assert_contains(gr_error_msg(), "CVodeGetDky");
    gr_ode_destroy(o);
}

/* A root ends the step there; the next step restarts from it and finds it no more. */
static void
test_step_stops_at_a_root_and_restarts(void **state)
{
    (void)state;
    const double y0[2] = {1.0, 0.0};
    gr_ode_cfg cfg = tight(GR_ODE_BDF);
    gr_ode *o = gr_ode_create(2, harmonic, NULL, &cfg, 0.0, y0);
    assert_non_null(o);
    assert_int_equal(gr_ode_set_roots(o, 1, position_root), GR_OK);
    double t = 0.0, y[2];
    int found = 0;
    while (t < 0.05) { /* x = cos(w t) is zero at (k + 1/2) / 100 s: 5 times */
        bool root;
        assert_int_equal(gr_ode_step(o, 0.05, &t, y, &root), GR_OK);
        if (root) {
            double expect = (found + 0.5) / 100.0;
            tu_assert_near(t, expect, 1e-9);
            found++;
        }
    }
    assert_int_equal(found, 5);
    gr_ode_stats st;
    gr_ode_get_stats(o, &st);
    assert_int_equal(st.roots_found, 5);
    gr_ode_destroy(o);
}

/* gr_ode_step watches the roots itself (ode.c: CVODE's rootfinding is off while it steps):
 * the dead-zone oscillator again, stepped, its maxima (velocity falling through zero) one
 * closed-form period apart and its boundary crossings four a period; then gr_ode_advance,
 * which hands the roots back to CVODE, finds the next maximum a period later still. */
static void
test_stepping_finds_the_dead_zone_roots_at_the_closed_form_period(void **state)
{
    (void)state;
    deadzone d = {.b = 1e-5};
    const double amp = 2e-5;
    const double y0[2] = {d.b + amp, 0.0};
    gr_ode_cfg cfg = tight(GR_ODE_ADAMS);
    cfg.atol = 1e-16;
    gr_ode *o = gr_ode_create(2, deadzone_rhs, &d, &cfg, 0.0, y0);
    assert_non_null(o);
    assert_int_equal(gr_ode_set_roots(o, 3, deadzone_roots), GR_OK);
    const double period = 2.0 * GR_PI / W + 4.0 * d.b / (amp * W);
    double y[2], t = 0.0, last_max = 0.0;
    int maxima = 0, boundary_crossings = 0, steps = 0;
    while (maxima < 5) {
        bool root;
        assert_int_equal(gr_ode_step(o, 1.0, &t, y, &root), GR_OK);
        steps++;
        if (!root)
            continue;
        const int *r = gr_ode_roots_found(o);
        if (r[0] || r[1])
            boundary_crossings++;
        if (r[2] == -1) {
            if (maxima > 0 && fabs(t - last_max - period) > 1e-8 * period)
                fail_msg("period %.12g s, closed form %.12g s", t - last_max, period);
            tu_assert_near(y[0], d.b + amp, 1e-7 * amp);
            last_max = t;
            maxima++;
        }
        if (r[2] == 1) /* a minimum: x at -(b + amp) */
            tu_assert_near(y[0], -(d.b + amp), 1e-7 * amp);
    }
    assert_int_equal(boundary_crossings, 4 * 5); /* five periods from the release at a maximum */
    assert_true(steps > 100); /* it stepped between the roots, not from root to root */
    for (;;) {
        bool root;
        assert_int_equal(gr_ode_advance(o, 1.0, &t, y, &root), GR_OK);
        assert_true(root);
        if (gr_ode_roots_found(o)[2] == -1)
            break;
    }
    if (fabs(t - last_max - period) > 1e-8 * period)
        fail_msg("period after gr_ode_advance %.12g s, closed form %.12g s", t - last_max, period);
    gr_ode_stats st;
    gr_ode_get_stats(o, &st);
    assert_true(st.root_evals >= steps);
    gr_ode_destroy(o);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bdf_follows_the_cosine),
        cmocka_unit_test(test_adams_follows_the_cosine),
        cmocka_unit_test(test_roots_are_found_once_each_at_the_closed_form_times),
        cmocka_unit_test(test_dead_zone_oscillator_has_the_closed_form_period),
        cmocka_unit_test(test_step_limit_failure_names_the_time_and_cvode_message),
        cmocka_unit_test(test_rhs_failure_stops_the_integration),
        cmocka_unit_test(test_bad_configuration_is_refused),
        cmocka_unit_test(test_vector_kernels_match_the_serial_ones_bit_for_bit),
        cmocka_unit_test(test_step_and_dense_output_follow_the_cosine),
        cmocka_unit_test(test_step_stops_at_a_root_and_restarts),
        cmocka_unit_test(test_stepping_finds_the_dead_zone_roots_at_the_closed_form_period),
    };
    return cmocka_run_group_tests_name("ode", tests, NULL, NULL);
}
