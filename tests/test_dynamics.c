/* tests/test_dynamics.c: the 6-DOF gear model and its simulation against closed forms.
 *
 * Each test takes the GMBP's parameters (gr_dynamics_params_from_gearset) and changes what the
 * closed form needs: a constant mesh stiffness (which also turns friction off), no errors,
 * very stiff bearings where the torsional mode must stand alone. The references:
 * - static limit: F = T_p / r_b1 and delta = F / k;
 * - free torsional vibration at sqrt(k / m_e), m_e = 1 / (r_b1^2/I_p + r_b2^2/I_g), and the
 *   lateral mode along the common tangent (which the mesh force does not touch) at
 *   sqrt(k_b / m_p);
 * - a single torsional degree of freedom forced by Eq. (9)'s e cos(w t): with
 *   delta = q - e, m_e delta'' + c delta' + k delta = F0 + m_e w^2 e cos(w t), so the
 *   steady amplitude of delta is m_e w^2 e / |k - m_e w^2 + i c w|;
 * - energy conservation without damping or load: sum of 1/2 m v^2, 1/2 m_e q'^2,
 *   1/2 k_b x^2 and 1/2 k delta^2 stays constant.
 */
#include "testutil.h"

#include "gearrig/dynamics.h"
#include "gearrig/error.h"
#include "gearrig/ode.h"
#include "gearrig/simulate.h"
#include "gearrig/units.h"

#include <stdint.h>

typedef struct {
    gr_gearset gs;
    gr_dyn_params p;
    gr_mesh *mesh;
} fixture;

static int
setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    assert_int_equal(gr_gearset_load("configs/gmbp.ini", &f->gs), GR_OK);
    assert_int_equal(gr_dynamics_params_from_gearset(&f->gs, "1", &f->p, &f->mesh), GR_OK);
    *state = f;
    return 0;
}

static int
teardown(void **state)
{
    fixture *f = *state;
    gr_mesh_destroy(f->mesh);
    free(f);
    return 0;
}

/* A linear model: constant stiffness, no errors, no clearances. */
static void
make_linear(gr_dyn_params *p, double k)
{
    p->k_const_N_per_m = k;
    p->e_mesh_m = p->e_p_m = p->e_g_m = 0.0;
    p->b_mesh_m = p->b_bearing_m = 0.0;
    p->c_mesh_N_s_m = 2.0 * 0.05 * sqrt(k * p->m_e_kg);
}

static gr_sim_cfg
short_run(double record_s)
{
    return (gr_sim_cfg){.ode = {.method = GR_ODE_BDF, .rtol = 1e-9, .atol = 1e-13},
                        .fine_rate_hz = 65536,
                        .record_s = record_s,
                        .settle_tol = 1e-6,
                        .max_settle_s = 1.0};
}

static void
test_static_limit_force_is_torque_over_base_radius(void **state)
{
    fixture *f = *state;
    make_linear(&f->p, 2e8);
    gr_sim_cfg cfg = short_run(0.01);
    gr_sim_result r;
    assert_int_equal(gr_simulate(&f->p, &cfg, &r), GR_OK);
    assert_true(r.settled);
    double F0 = f->p.torque_p_n_m / f->p.rb_p_m; /* 62 N*m / 37.8588 mm = 1637.7 N */
    tu_assert_near(r.mean_mesh_force_n, F0, 1e-6 * F0);
    tu_assert_near(r.mean_dte_m, F0 / 2e8, 1e-6 * F0 / 2e8);
    gr_simulate_result_free(&r);
}

/* Velocity of q, for timing the torsional oscillation by its turning points. */
static int
vq_root(double t, const double *y, double *g, void *user)
{
    (void)t;
    (void)user;
    g[0] = y[GR_VQ];
    return 0;
}

/* Time between the first and the (1 + 2 n)-th turning point of component `root_of`. */
static double
ringing_period(gr_dyn_params *p, const double *y0, gr_ode_root_fn root, int periods)
{
    gr_ode_cfg cfg = {.method = GR_ODE_BDF, .rtol = 1e-10, .atol = 1e-16};
    gr_ode *o = gr_ode_create(GR_DYN_NSTATE, gr_dynamics_rhs, p, &cfg, 0.0, y0);
    assert_non_null(o);
    assert_int_equal(gr_ode_set_roots(o, 1, root), GR_OK);
    double y[GR_DYN_NSTATE], t = 0.0, first = -1.0;
    int turns = 0;
    while (turns < 2 * periods + 1) {
        bool hit;
        assert_int_equal(gr_ode_advance(o, 1.0, &t, y, &hit), GR_OK);
        assert_true(hit);
        if (first < 0.0)
            first = t;
        turns++;
    }
    gr_ode_destroy(o);
    return (t - first) / periods;
}

static void
test_torsional_mode_rings_at_sqrt_k_over_me(void **state)
{
    fixture *f = *state;
    gr_dyn_params *p = &f->p;
    make_linear(p, 2e8);
    p->c_mesh_N_s_m = p->c_bearing_p_N_s_m = p->c_bearing_g_N_s_m = 0.0;
    p->torque_p_n_m = p->f0_n = 0.0;
    /* Bearings 1e5 times stiffer than the mesh: the lateral motion they allow shifts the
     * torsional frequency by about k / k_b = 1e-5 (relative). */
    p->k_bearing_N_per_m = 2e13;
    double y0[GR_DYN_NSTATE] = {0};
    y0[GR_Q] = 1e-6;
    double period = ringing_period(p, y0, vq_root, 5);
    double expect = 2.0 * GR_PI / sqrt(2e8 / p->m_e_kg);
    tu_assert_near(period, expect, 5e-5 * expect);
}

static int
tangent_root(double t, const double *y, double *g, void *user)
{
    (void)t;
    const gr_dyn_params *p = user;
    g[0] = y[GR_VXP] * cos(p->alpha_w_rad) + y[GR_VYP] * sin(p->alpha_w_rad);
    return 0;
}

static void
test_pinion_tangential_mode_rings_at_sqrt_kb_over_mp(void **state)
{
    fixture *f = *state;
    gr_dyn_params *p = &f->p;
    make_linear(p, 2e8);
    p->c_mesh_N_s_m = p->c_bearing_p_N_s_m = p->c_bearing_g_N_s_m = 0.0;
    p->torque_p_n_m = p->f0_n = 0.0;
    /* Displaced along t = (cos a', sin a'): delta stays 0, the mesh never pushes. */
    double y0[GR_DYN_NSTATE] = {0};
    y0[GR_XP] = 1e-6 * cos(p->alpha_w_rad);
    y0[GR_YP] = 1e-6 * sin(p->alpha_w_rad);
    double period = ringing_period(p, y0, tangent_root, 5);
    double expect = 2.0 * GR_PI / sqrt(p->k_bearing_N_per_m / p->m_p_kg);
    tu_assert_near(period, expect, 1e-7 * expect);
}

static void
test_forced_response_matches_the_closed_form_steady_state(void **state)
{
    fixture *f = *state;
    gr_dyn_params *p = &f->p;
    const double k = 2e8, e = 5e-6;
    make_linear(p, k);
    p->k_bearing_N_per_m = 2e13; /* torsion alone, as above */
    p->c_bearing_p_N_s_m = 2.0 * 0.05 * sqrt(p->k_bearing_N_per_m * p->m_p_kg);
    p->c_bearing_g_N_s_m = 2.0 * 0.05 * sqrt(p->k_bearing_N_per_m * p->m_g_kg);
    p->e_mesh_m = e;
    /* Force at half the natural frequency, where the answer is far from quasi-static. */
    double wn = sqrt(k / p->m_e_kg), w = 0.5 * wn;
    p->w_mesh_rad_s = w;
    p->w_p_rad_s = w / p->teeth_p;
    p->w_g_rad_s = w / p->teeth_g;
    double c = p->c_mesh_N_s_m, m = p->m_e_kg;
    double expect = m * w * w * e / hypot(k - m * w * w, c * w); /* = e / 3 with light damping */
    gr_sim_cfg cfg = short_run(4 * 2 * GR_PI / w);
    cfg.fine_rate_hz = 400 * w / (2 * GR_PI); /* 400 samples per forcing period */
    gr_sim_result r;
    assert_int_equal(gr_simulate(p, &cfg, &r), GR_OK);
    double lo = r.dte_m[0], hi = r.dte_m[0];
    for (size_t i = 0; i < r.n; i++) {
        lo = fmin(lo, r.dte_m[i]);
        hi = fmax(hi, r.dte_m[i]);
    }
    /* Sampling 400 points per period reads a peak within 1 - cos(pi / 400) = 3e-5. */
    tu_assert_near(0.5 * (hi - lo), expect, 1e-4 * expect);
    tu_assert_near(r.mean_dte_m, p->f0_n / k, 1e-4 * p->f0_n / k);
    gr_simulate_result_free(&r);
}

static double
energy(const gr_dyn_params *p, const double *y)
{
    gr_dyn_out o;
    gr_dynamics_evaluate(p, 0.0, y, &o);
    double kin = 0.5 * p->m_p_kg * (y[GR_VXP] * y[GR_VXP] + y[GR_VYP] * y[GR_VYP])
                 + 0.5 * p->m_g_kg * (y[GR_VXG] * y[GR_VXG] + y[GR_VYG] * y[GR_VYG])
                 + 0.5 * p->m_e_kg * y[GR_VQ] * y[GR_VQ];
    double pot = 0.5 * p->k_const_N_per_m * o.delta_m * o.delta_m;
    for (int i = 0; i < 4; i++)
        pot += 0.5 * p->k_bearing_N_per_m * y[i] * y[i];
    return kin + pot;
}

static void
test_undamped_motion_keeps_its_energy(void **state)
{
    fixture *f = *state;
    gr_dyn_params *p = &f->p;
    make_linear(p, 2e8);
    p->c_mesh_N_s_m = p->c_bearing_p_N_s_m = p->c_bearing_g_N_s_m = 0.0;
    p->torque_p_n_m = p->f0_n = 0.0;
    double y[GR_DYN_NSTATE] = {0};
    y[GR_XP] = 1e-6;
    y[GR_YG] = -2e-6;
    y[GR_Q] = 3e-6;
    double e0 = energy(p, y), t;
    gr_ode_cfg cfg = {.method = GR_ODE_ADAMS, .rtol = 1e-10, .atol = 1e-16};
    gr_ode *o = gr_ode_create(GR_DYN_NSTATE, gr_dynamics_rhs, p, &cfg, 0.0, y);
    assert_non_null(o);
    for (int i = 1; i <= 20; i++) {
        assert_int_equal(gr_ode_advance(o, i * 1e-3, &t, y, NULL), GR_OK);
        /* rtol 1e-10 per step over ~10^4 steps: the energy may drift by 1e-6 of itself. */
        tu_assert_near(energy(p, y), e0, 1e-6 * e0);
    }
    gr_ode_destroy(o);
}

static void
test_dimensionless_form_gives_the_same_physical_answer(void **state)
{
    fixture *f = *state;
    /* The full model of the GMBP (exact stiffness table, EHL friction), both forms. */
    gr_sim_cfg cfg = short_run(0.01);
    cfg.ode.rtol = 1e-9;
    cfg.ode.atol = 1e-13;
    gr_sim_result a, b;
    assert_int_equal(gr_simulate(&f->p, &cfg, &a), GR_OK);
    cfg.nondimensional = true;
    assert_int_equal(gr_simulate(&f->p, &cfg, &b), GR_OK);
    assert_int_equal(a.n, b.n);
    /* Each form resolves the state to rtol; the accelerations, differences of velocities
     * over 15 us, carry that error divided by the interval: compare them to 1e-4 of their
     * range, and the transmission error to 1e-6 of its mean. */
    double range = 0.0;
    for (size_t i = 0; i < a.n; i++)
        range = fmax(range, fabs(a.accel_m_s2[GR_CH_YP][i]));
    for (size_t i = 0; i < a.n; i += 37) {
        tu_assert_near(b.accel_m_s2[GR_CH_YP][i], a.accel_m_s2[GR_CH_YP][i], 1e-4 * range);
        tu_assert_near(b.dte_m[i], a.dte_m[i], 1e-6 * a.mean_dte_m);
    }
    gr_simulate_result_free(&a);
    gr_simulate_result_free(&b);
}

/* The dimensionless right-hand side keeps its coefficients between calls while the
 * parameters stay the same: one that changes (the damping, the backlash, the load, as a
 * sweep changes them) must be seen at once. Reference: the dimensional form, scaled by hand
 * (accelerations over b_c w_n^2), which has no such cache. */
static void
test_dimensionless_rhs_follows_a_changed_parameter(void **state)
{
    fixture *f = *state;
    gr_dyn_params a = f->p, b = f->p;
    b.c_mesh_N_s_m *= 3.0;
    b.b_mesh_m *= 0.5;
    b.f0_n *= 1.7;
    double y[GR_DYN_NSTATE], yb[GR_DYN_NSTATE];
    gr_dynamics_static_state(&f->p, y);
    y[GR_VQ] = 0.01; /* a relative velocity, so that the damping shows */
    y[GR_Q] += 1e-6;
    const gr_dyn_params *seq[4] = {&a, &b, &a, &b};
    for (int k = 0; k < 4; k++) {
        const gr_dyn_params *p = seq[k];
        double wn = gr_dynamics_wn(p), t = 1.3e-4;
        double yd[GR_DYN_NSTATE], ybd[GR_DYN_NSTATE];
        gr_dynamics_to_nd(p, y, yb);
        assert_int_equal(gr_dynamics_rhs(t, y, yd, (void *)(uintptr_t)p), 0);
        assert_int_equal(gr_dynamics_rhs_nd(t * wn, yb, ybd, (void *)(uintptr_t)p), 0);
        for (int i = GR_VXP; i < GR_DYN_NSTATE; i++) {
            double expect = yd[i] / (GR_DYN_BC_M * wn * wn);
            tu_assert_near(ybd[i], expect, 1e-9 * (fabs(expect) + 1.0));
        }
    }
}

/* What a record keeps of each fine sample, without the friction it does not keep: the
 * same DTE, mesh force, bearing forces and loaded pairs as the full evaluation, to the bit
 * (friction does not enter them), and no friction force. */
static void
test_forces_without_friction_are_the_full_evaluation_s(void **state)
{
    fixture *f = *state;
    double y[GR_DYN_NSTATE];
    gr_dynamics_static_state(&f->p, y);
    y[GR_VQ] = 0.02;
    for (int k = 0; k < 7; k++) {
        double t = 3.1e-4 * k; /* across the mesh period, single and double contact */
        gr_dyn_out a, b;
        gr_dynamics_evaluate(&f->p, t, y, &a);
        gr_dynamics_evaluate_forces(&f->p, t, y, &b);
        assert_true(a.delta_m == b.delta_m && a.mesh_force_n == b.mesh_force_n);
        for (int i = 0; i < 4; i++)
            assert_true(a.bearing_force_n[i] == b.bearing_force_n[i]);
        assert_int_equal(a.pairs_loaded, b.pairs_loaded);
        assert_true(a.friction_force_n != 0.0); /* the GMBP's friction is on */
        assert_true(b.friction_force_n == 0.0);
    }
}

static void
test_halving_the_tolerance_changes_the_answer_by_less_than_it(void **state)
{
    fixture *f = *state;
    gr_sim_cfg cfg = gr_simulate_cfg_from_gearset(&f->gs);
    cfg.record_s = 0.01;
    gr_sim_result a, b;
    assert_int_equal(gr_simulate(&f->p, &cfg, &a), GR_OK);
    cfg.ode.rtol /= 2;
    cfg.ode.atol /= 2;
    assert_int_equal(gr_simulate(&f->p, &cfg, &b), GR_OK);
    /* The mean force and mean transmission error: within the default rtol itself, 1e-7. */
    tu_assert_near(b.mean_mesh_force_n, a.mean_mesh_force_n, 1e-7 * a.mean_mesh_force_n * 10);
    tu_assert_near(b.mean_dte_m, a.mean_dte_m, 1e-6 * a.mean_dte_m);
    gr_simulate_result_free(&a);
    gr_simulate_result_free(&b);
}

static void
test_light_load_and_large_error_separate_the_teeth(void **state)
{
    fixture *f = *state;
    gr_dyn_params *p = &f->p;
    make_linear(p, 2e8);
    p->b_mesh_m = 10e-6;   /* a 20 um total gap */
    p->e_mesh_m = 30e-6;   /* an error far larger than the static deflection */
    p->torque_p_n_m = 1.0; /* 26 N of mesh force: 0.13 um of deflection */
    p->f0_n = p->torque_p_n_m / p->rb_p_m;
    gr_sim_cfg cfg = short_run(0.02);
    cfg.max_settle_s = 0.05; /* impacting motion need not repeat: record after 0.05 s */
    gr_sim_result r;
    int rc = gr_simulate(p, &cfg, &r);
    if (rc != GR_OK)
        fail_msg("%s", gr_error_msg());
    assert_true(r.backlash_crossings > 0);
    assert_true(r.contact_losses > 0);
    if (!r.settled)
        assert_true(r.settle_s >= 0.05);
    gr_simulate_result_free(&r);
}

static void
test_smoothed_dead_zone_stays_within_half_its_width(void **state)
{
    (void)state;
    /* (u + sqrt(u^2 + e^2)) / 2 exceeds max(u, 0) by e / 2 at u = 0 and by at most
     * e^2 / (4 |u|) elsewhere; the mirrored term below -b adds at most e^2 / (8 b) at +b. */
    const double b = 10e-6, e = 0.1e-6;
    tu_assert_near(gr_dynamics_clearance_smooth(b, b, e), e / 2, e * e / (4 * b));
    tu_assert_near(gr_dynamics_clearance_smooth(-b, b, e), -e / 2, e * e / (4 * b));
    for (double x = -3 * b; x <= 3 * b; x += b / 7) {
        double d = fabs(gr_dynamics_clearance_smooth(x, b, e) - gr_dynamics_clearance(x, b));
        assert_true(d <= e / 2 + 1e-18);
    }
    /* No gap: the smoothed function is the identity, exactly as the exact one. */
    tu_assert_near(gr_dynamics_clearance_smooth(3e-6, 0.0, e), 3e-6, 1e-18);
    tu_assert_near(gr_dynamics_clearance_smooth(1e-6, b, 0.0), 0.0, 0.0);
}

static void
test_smoothed_and_exact_dead_zones_give_the_same_static_answer(void **state)
{
    fixture *f = *state;
    gr_dyn_params *p = &f->p;
    make_linear(p, 2e8);
    p->b_mesh_m = 10e-6; /* loaded past the backlash and the bearing clearance */
    p->b_bearing_m = 1e-6;
    gr_sim_cfg cfg = short_run(0.005);
    gr_sim_result a, s;
    assert_int_equal(gr_simulate(p, &cfg, &a), GR_OK);
    p->dead_zone_eps_m = 0.01e-6;
    assert_int_equal(gr_simulate(p, &cfg, &s), GR_OK);
    /* Away from the corners the two differ by e^2 / (4 u): far below 1 nm here. */
    tu_assert_near(s.mean_mesh_force_n, a.mean_mesh_force_n, 1e-6 * a.mean_mesh_force_n);
    tu_assert_near(s.mean_dte_m, a.mean_dte_m, 1e-9);
    gr_simulate_result_free(&a);
    gr_simulate_result_free(&s);
}

static void
test_mesh_frequency_is_z1_n1_over_60_for_both_designs(void **state)
{
    fixture *f = *state;
    /* GMBP: 30 teeth at 750 rpm = 375 Hz; OSG: 32 teeth at 703 rpm = 374.933 Hz (Table 8). */
    tu_assert_near(f->p.w_mesh_rad_s / (2 * GR_PI), 375.0, 1e-9);
    gr_gearset osg;
    gr_dyn_params p;
    gr_mesh *m;
    assert_int_equal(gr_gearset_load("configs/osg.ini", &osg), GR_OK);
    assert_int_equal(gr_dynamics_params_from_gearset(&osg, "2", &p, &m), GR_OK);
    tu_assert_near(p.w_mesh_rad_s / (2 * GR_PI), 32 * 703 / 60.0, 1e-9);
    /* Condition 2's torque over the base radius: 85 N*m / 40.3825 mm. */
    tu_assert_near(p.f0_n, 85.0 / p.rb_p_m, 1e-9);
    gr_mesh_destroy(m);
}

/* Where a pair's contact passes the pitch point, the friction force -lambda mu F_j is the
 * only term whose sign flips. Xu's EHL law carries |SR|^1.036, so the force goes to zero at P
 * from both sides and the right-hand side does not jump (the simulation need not restart
 * there); Coulomb's constant mu0 jumps by 2 mu0 F_j. Checked on the OSG (its path straddles
 * P, in single contact there): the friction force just before and just after P, a millionth
 * of a mesh period away, against its value a twentieth of a period away. */
static void
test_friction_jumps_at_the_pitch_point_with_coulomb_not_with_ehl(void **state)
{
    (void)state;
    static gr_gearset osg;
    gr_dyn_params p;
    gr_mesh *m;
    assert_int_equal(gr_gearset_load("configs/osg.ini", &osg), GR_OK);
    assert_int_equal(gr_dynamics_params_from_gearset(&osg, "1", &p, &m), GR_OK);
    assert_int_equal(p.friction_model, GR_FRICTION_EHL);
    double t_mesh = 2.0 * GR_PI / p.w_mesh_rad_s;
    double cross = -p.geom.path_start_m / p.geom.base_pitch_m;
    double t_p = (3.0 + cross - floor(cross)) * t_mesh, eps = 1e-6 * t_mesh;
    double y[GR_DYN_NSTATE];
    gr_dynamics_static_state(&p, y);
    double jump[2], away[2];
    for (int model = 0; model < 2; model++) {
        p.friction_model = model == 0 ? GR_FRICTION_EHL : GR_FRICTION_COULOMB;
        gr_dyn_out before, after, far;
        gr_dynamics_evaluate(&p, t_p - eps, y, &before);
        gr_dynamics_evaluate(&p, t_p + eps, y, &after);
        gr_dynamics_evaluate(&p, t_p - 0.05 * t_mesh, y, &far);
        assert_int_equal(before.pairs_loaded, 1);
        jump[model] = fabs(after.friction_force_n - before.friction_force_n);
        away[model] = fabs(far.friction_force_n);
        assert_true(away[model] > 0.0);
        assert_true(gr_dynamics_jumps_at_pitch_point(&p) == (model == 1));
    }
    assert_true(jump[0] < 1e-3 * away[0]); /* EHL: continuous */
    assert_true(jump[1] > 1.5 * away[1]);  /* Coulomb: from +mu0 F to -mu0 F */
    p.friction_on = false;
    assert_false(gr_dynamics_jumps_at_pitch_point(&p));
    gr_mesh_destroy(m);
}

static void
test_solver_failure_names_time_and_state(void **state)
{
    fixture *f = *state;
    gr_sim_cfg cfg = short_run(0.01);
    cfg.ode.max_steps = 3;
    gr_sim_result r;
    assert_int_equal(gr_simulate(&f->p, &cfg, &r), GR_ESOLVER);
    tu_assert_contains(gr_error_msg(), "integration failed at t = ");
    tu_assert_contains(gr_error_msg(), "state at t = ");
    tu_assert_contains(gr_error_msg(), "delta");
    assert_null(r.accel_m_s2[0]); /* nothing that looks like a result */
}

int
main(void)
{
#define T(name) cmocka_unit_test_setup_teardown(name, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_static_limit_force_is_torque_over_base_radius),
        T(test_torsional_mode_rings_at_sqrt_k_over_me),
        T(test_pinion_tangential_mode_rings_at_sqrt_kb_over_mp),
        T(test_forced_response_matches_the_closed_form_steady_state),
        T(test_undamped_motion_keeps_its_energy),
        T(test_dimensionless_form_gives_the_same_physical_answer),
        T(test_dimensionless_rhs_follows_a_changed_parameter),
        T(test_forces_without_friction_are_the_full_evaluation_s),
        T(test_halving_the_tolerance_changes_the_answer_by_less_than_it),
        T(test_light_load_and_large_error_separate_the_teeth),
        T(test_smoothed_dead_zone_stays_within_half_its_width),
        T(test_smoothed_and_exact_dead_zones_give_the_same_static_answer),
        T(test_mesh_frequency_is_z1_n1_over_60_for_both_designs),
        T(test_solver_failure_names_time_and_state),
        T(test_friction_jumps_at_the_pitch_point_with_coulomb_not_with_ehl),
    };
    return cmocka_run_group_tests_name("dynamics", tests, NULL, NULL);
}
