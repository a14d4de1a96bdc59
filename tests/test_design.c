/* tests/test_design.c: the minimum-mass search of Section 3 (src/model/design.c) and its
 * command (gearrig design).
 *
 * Known by construction: Nelder-Mead (numeric.c) on Rosenbrock's function (minimum at
 * (1, 1)); the grid plus refinement on a quadratic with a linear constraint, whose optimum is
 * the projection of the free minimum on the constraint; a feasible set of one grid point. The
 * gear problem: the closed-form zero-backlash shift against Table 1's x2 and against the
 * geometry's own backlash, and a candidate's mass against a hand-worked value.
 */
#include "testutil.h"

#include "gearrig/design.h"
#include "gearrig/design_out.h"
#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/rating.h"
#include "gearrig/gearset.h"
#include "gearrig/numeric.h"
#include "gearrig/units.h"

#include <math.h>

static double
rosenbrock(const double *x, void *ctx)
{
    (void)ctx;
    return (1 - x[0]) * (1 - x[0]) + 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
}

static void
test_nelder_mead_finds_the_rosenbrock_minimum(void **state)
{
    (void)state;
    double x[2] = {-1.2, 1.0}, step[2] = {0.5, 0.5}, f;
    int it;
    assert_int_equal(gr_numeric_nelder_mead(rosenbrock, NULL, 2, x, step, 1e-10, 10000, &it, &f),
                     GR_OK);
    /* The simplex shrinks to 1e-10; the valley's flatness leaves x within ~1e-5 of (1, 1). */
    tu_assert_near(x[0], 1.0, 1e-4);
    tu_assert_near(x[1], 1.0, 2e-4);
    assert_true(f < 1e-8);
    assert_true(it > 0 && it < 10000);
}

/* min (x0 - 0.3)^2 + (x1 - 0.7)^2 subject to x0 + x1 >= 1.25 on [0, 1]^2: the free minimum
 * (0.3, 0.7) violates it, so the optimum is its projection on x0 + x1 = 1.25, (0.425, 0.825),
 * f = 2 * 0.125^2 = 0.03125. On the 0.1 grid the best feasible points have f = 0.05. */
static double
quadratic(const double *x, void *ctx, double *v)
{
    (void)ctx;
    *v = fmax(0.0, 1.25 - x[0] - x[1]);
    return (x[0] - 0.3) * (x[0] - 0.3) + (x[1] - 0.7) * (x[1] - 0.7);
}

static void
test_grid_and_refinement_find_the_constrained_optimum(void **state)
{
    (void)state;
    gr_design_box b = {2, {0, 0}, {1, 1}, {11, 11}};
    gr_design_opt o;
    assert_int_equal(gr_design_minimize(&b, quadratic, NULL, NULL, NULL, &o), GR_OK);
    assert_true(o.found);
    assert_int_equal(o.evaluated, 121);
    tu_assert_near(o.grid_f, 0.05, 1e-12);
    assert_true(o.refined);
    tu_assert_near(o.x[0], 0.425, 1e-4);
    tu_assert_near(o.x[1], 0.825, 1e-4);
    tu_assert_near(o.f, 0.03125, 1e-5);
    assert_true(o.x[0] + o.x[1] >= 1.25 - GR_DESIGN_FEAS_TOL);
}

/* Feasible only within 1e-9 of (0.3, 0.6), a grid point; the objective x0 + x1 would rather be
 * anywhere else. */
static double
one_point(const double *x, void *ctx, double *v)
{
    (void)ctx;
    *v = fmax(0.0, hypot(x[0] - 0.3, x[1] - 0.6) - 1e-9);
    return x[0] + x[1];
}

static void
test_the_only_feasible_grid_point_is_found(void **state)
{
    (void)state;
    gr_design_box b = {2, {0, 0}, {1, 1}, {11, 11}};
    gr_design_opt o;
    assert_int_equal(gr_design_minimize(&b, one_point, NULL, NULL, NULL, &o), GR_OK);
    assert_true(o.found);
    assert_int_equal(o.feasible, 1);
    tu_assert_near(o.x[0], 0.3, 2e-9);
    tu_assert_near(o.x[1], 0.6, 2e-9);
}

static double
never(const double *x, void *ctx, double *v)
{
    (void)ctx;
    *v = 1.0;
    return x[0];
}

static void
test_an_infeasible_problem_reports_nothing_found(void **state)
{
    (void)state;
    gr_design_box b = {1, {0}, {1}, {5}};
    gr_design_opt o;
    assert_int_equal(gr_design_minimize(&b, never, NULL, NULL, NULL, &o), GR_OK);
    assert_false(o.found);
    assert_int_equal(o.feasible, 0);
    b.steps[0] = 0;
    assert_int_equal(gr_design_minimize(&b, never, NULL, NULL, NULL, &o), GR_EINVAL);
}

static void
test_zero_backlash_shift_gives_table_1_and_no_backlash(void **state)
{
    (void)state;
    /* A standard pair at its standard centre distance needs no shift: x1 = 0 -> x2 = 0. */
    double a = gr_deg_to_rad(20);
    tu_assert_near(gr_design_zero_backlash_shift(20, 40, a, a, a, 0.0), 0.0, 1e-15);
    /* Table 1's GMBP: x1 = 0.7606 at a' = 91.5 mm gives x2 = -0.6095 to Table 1's rounding
     * (4 decimals of x, 5 figures of m and alpha). */
    gr_gearset gs;
    assert_int_equal(gr_gearset_load("configs/gmbp.ini", &gs), GR_OK);
    const gr_gear_spec *p = &gs.spec.pinion, *w = &gs.spec.wheel;
    double x2 = gr_design_zero_backlash_shift(p->teeth, w->teeth, p->pressure_angle_rad,
                                              w->pressure_angle_rad,
                                              gs.geom.working_pressure_angle_rad, p->profile_shift);
    tu_assert_near(x2, -0.6095, 5e-4);
    /* The geometry module's thicknesses, another computation, then leave no backlash: to
     * 1e-12 m once the base pitches are made exactly equal (m2 = m1 cos a1 / cos a2), and to
     * 0.1 um with Table 1's printed m2 (the base pitches 0.05 um apart move it 0.013 um). */
    gr_pair_spec s = gs.spec;
    s.wheel.profile_shift = x2;
    gr_pair_geom g;
    assert_int_equal(gr_geometry_compute(&s, &g), GR_OK);
    tu_assert_near(g.backlash_circ_m, 0.0, 1e-7);
    s.wheel.module_m = p->module_m * cos(p->pressure_angle_rad) / cos(w->pressure_angle_rad);
    gr_pair_geom g2;
    assert_int_equal(gr_geometry_compute(&s, &g2), GR_OK);
    double x2e = gr_design_zero_backlash_shift(p->teeth, w->teeth, p->pressure_angle_rad,
                                               w->pressure_angle_rad, g2.working_pressure_angle_rad,
                                               p->profile_shift);
    s.wheel.profile_shift = x2e;
    assert_int_equal(gr_geometry_compute(&s, &g2), GR_OK);
    tu_assert_near(g2.backlash_circ_m, 0.0, 1e-12);
}

static void
test_table_1_candidate_mass_and_margins(void **state)
{
    (void)state;
    gr_design_spec s;
    assert_int_equal(gr_design_spec_load("configs/design-gmbp.ini", &s), GR_OK);
    double x[GR_DESIGN_NVAR] = {2.8040, 25.8268, 20.3259, 0.7606, 0.8, 0.3};
    gr_design_candidate c;
    assert_int_equal(gr_design_evaluate(&s, x, &c), GR_OK);
    assert_true(c.valid);
    /* m2 = 2.8040 cos 25.8268 / cos 20.3259 = 2.8040 * 0.900108 / 0.937742 = 2.69147 mm
     * (Table 1: 2.6915). Reference blanks less a 30 mm bore, B = 20 mm, 7850 kg/m^3:
     * r1 = 42.060 mm, r2 = 48.446 mm, mass = 7850 * 0.02 * pi * (0.042060^2 + 0.048446^2
     * - 2 * 0.015^2) = 493.2 * 0.0036660 = 1.808 kg. */
    tu_assert_near(gr_m_to_mm(c.pair.wheel.module_m), 2.69147, 1e-4);
    tu_assert_near(c.mass_kg, 1.808, 1e-3);
    /* a) and b) are the geometry's own numbers. */
    gr_pair_geom g;
    assert_int_equal(gr_geometry_compute(&c.pair, &g), GR_OK);
    tu_assert_near(c.margin[0], g.beyond_pitch_coefficient, 1e-15);
    tu_assert_near(c.margin[1], g.contact_ratio - 1.0, 1e-15);
    /* x1 outside the zero-undercut limit shows in d) as (x - x_min) m. */
    x[3] = -1.5;
    assert_int_equal(gr_design_evaluate(&s, x, &c), c.valid ? GR_OK : GR_EINVAL);
    assert_false(c.feasible);
}

static const char spec_text[] =
    "[design]\nname = T\npinion_teeth = 30\nwheel_teeth = 36\ncenter_distance_mm = 91.5\n"
    "face_width_mm = 20\nbore_diameter_mm = 30\ntip_rule = constant-clearance\n"
    "mass_blank = reference\nbeyond_pitch = yes\nmin_tip_thickness_coef = 0.25\n"
    "[material]\nyoungs_modulus_GPa = 206\npoisson_ratio = 0.3\ndensity_kg_m3 = 7850\n"
    "grade = case-hardened-MQ\nsigma_Hlim_MPa = 1500\nsigma_Flim_MPa = 425\n"
    "[lubricant]\nviscosity_cP = 27.4365\n[surface]\nroughness_rms_um = 0.06\n"
    "[operating]\npower_kW = 200\nspeed_rpm = 5000\ndamping_ratio = 0.05\nbacklash_um = 40\n"
    "bearing_clearance_um = 20\n"
    "[rating]\ntorque_Nm = 85\nspeed_rpm = 750\napplication_factor = 1\ndynamic_factor = 1.1\n"
    "face_load_factor = 1.15\ntransverse_load_factor = 1\nrack_tip_radius_coef = 0.25\n"
    "min_safety_bending = 1.4\nmin_safety_contact = 1\n"
    "[range]\nmodule_mm_min = 2.6\nmodule_mm_max = 3.0\nmodule_mm_steps = 5\n"
    "pinion_pressure_angle_deg_min = 22\npinion_pressure_angle_deg_max = 28\n"
    "pinion_pressure_angle_deg_steps = 4\nwheel_pressure_angle_deg_min = 18\n"
    "wheel_pressure_angle_deg_max = 22\nwheel_pressure_angle_deg_steps = 3\n"
    "pinion_shift_min = 0.4\npinion_shift_max = 1.0\npinion_shift_steps = 4\n"
    "addendum_coef_min = 0.8\naddendum_coef_max = 0.8\naddendum_coef_steps = 1\n"
    "clearance_coef_min = 0.3\nclearance_coef_max = 0.3\nclearance_coef_steps = 1\n";

static void
test_design_command_writes_a_config_the_model_loads(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *spec = tu_path(dir, "spec.ini"), *out = tu_path(dir, "best.ini");
    const char *png = tu_path(dir, "front.png");
    tu_write(spec, spec_text);
    tu_result r = tu_run("design", spec, "-o", out, "--plot", png, "--json", NULL);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "\"pareto_front\"");
    tu_assert_contains(r.out, "\"mass_vs_beyond_pitch_coefficient\"");
    tu_assert_contains(r.out, "\"mass_kg\"");
    tu_assert_contains(r.out, "\"rejections\"");
    tu_run_free(&r);
    struct stat st;
    assert_int_equal(stat(png, &st), 0);
    /* The config written passes the model's checks and holds a)-e). */
    gr_gearset gs;
    assert_int_equal(gr_gearset_load(out, &gs), GR_OK);
    for (int k = 0; k < 5; k++)
        assert_int_equal(gs.geom.checks[k].holds, 1);
    tu_assert_near(gs.geom.backlash_circ_m, 0.0, 1e-9);
    /* A range upside down is refused naming its key. */
    char bad[sizeof spec_text + 16];
    snprintf(bad, sizeof bad, "%s", spec_text);
    char *p = strstr(bad, "module_mm_max = 3.0");
    memcpy(p, "module_mm_max = 2.0", 19);
    tu_write(spec, bad);
    r = tu_run("design", spec, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "module_mm_max in [range]");
    tu_run_free(&r);
    tu_rmdir(dir);
}

/* A spec whose bending safety asked for (S_F,min 10, the key's largest) no candidate of
 * the grid reaches: with -o or --plot the command says on stderr that nothing is written,
 * exits 1 and leaves no file; without them the summary says so and the exit is 0. */
static void
test_design_command_says_when_no_design_is_written(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *spec = tu_path(dir, "spec.ini"), *out = tu_path(dir, "best.ini");
    const char *png = tu_path(dir, "front.png");
    char bad[sizeof spec_text + 16];
    snprintf(bad, sizeof bad, "%s", spec_text);
    char *p = strstr(bad, "min_safety_bending = 1.4");
    assert_non_null(p);
    memcpy(p, "min_safety_bending = 10 ", 24);
    tu_write(spec, bad);
    tu_result r = tu_run("design", spec, "-o", out, NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.out, "no candidate satisfies a)-e) on the grid");
    tu_assert_contains(r.err, "no design is written");
    tu_assert_contains(r.err, out);
    tu_run_free(&r);
    struct stat st;
    assert_int_not_equal(stat(out, &st), 0);
    r = tu_run("design", spec, "--plot", png, "--json", NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.out, "\"found\":\tfalse");
    tu_assert_contains(r.err, "no front is plotted");
    tu_run_free(&r);
    assert_int_not_equal(stat(png, &st), 0);
    r = tu_run("design", spec, NULL);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "no candidate satisfies a)-e) on the grid");
    tu_run_free(&r);
    tu_rmdir(dir);
}

/* ---- tooth pairs from ranges and a ratio; the minimums of a)-e) ---- */

/* A spec of standard gears around z1 30, z2 36 (m 2.5 mm, 20 deg, h_a* 1, c* 0.25, standard
 * tips, x1 = 0) whose free variables are one point, so that each tooth pair is one
 * candidate; a' = 82.5 mm is the standard distance of z1 + z2 = 66. TEETH and EXTRA are
 * spliced into [design], RATING_EXTRA into [rating]. Lightly loaded (pair_torque_nm, 10 N*m
 * unless a test sets it), no meshing beyond P asked for. */
static double pair_torque_nm = 10;

static void
pair_spec(const char *path, const char *teeth, const char *extra, const char *rating_extra)
{
    char text[4096];
    snprintf(text, sizeof text,
             "[design]\nname = P\n%scenter_distance_mm = 82.5\nface_width_mm = 20\n"
             "bore_diameter_mm = 20\ntip_rule = standard\nmass_blank = reference\n"
             "beyond_pitch = no\n%s"
             "[material]\nyoungs_modulus_GPa = 206\npoisson_ratio = 0.3\ndensity_kg_m3 = 7850\n"
             "grade = case-hardened-MQ\nsigma_Hlim_MPa = 1500\nsigma_Flim_MPa = 425\n"
             "[lubricant]\nviscosity_cP = 27.4365\n[surface]\nroughness_rms_um = 0.06\n"
             "[operating]\npower_kW = 1\nspeed_rpm = 1000\ndamping_ratio = 0.05\n"
             "backlash_um = 40\nbearing_clearance_um = 20\n"
             "[rating]\ntorque_Nm = %g\nspeed_rpm = 1000\napplication_factor = 1\n"
             "dynamic_factor = 1.1\nface_load_factor = 1.15\ntransverse_load_factor = 1\n"
             "rack_tip_radius_coef = 0.25\n%s"
             "[range]\nmodule_mm_min = 2.5\nmodule_mm_max = 2.5\nmodule_mm_steps = 1\n"
             "pinion_pressure_angle_deg_min = 20\npinion_pressure_angle_deg_max = 20\n"
             "pinion_pressure_angle_deg_steps = 1\nwheel_pressure_angle_deg_min = 20\n"
             "wheel_pressure_angle_deg_max = 20\nwheel_pressure_angle_deg_steps = 1\n"
             "pinion_shift_min = 0\npinion_shift_max = 0\npinion_shift_steps = 1\n"
             "addendum_coef_min = 1\naddendum_coef_max = 1\naddendum_coef_steps = 1\n"
             "clearance_coef_min = 0.25\nclearance_coef_max = 0.25\nclearance_coef_steps = 1\n",
             teeth, extra, pair_torque_nm, rating_extra);
    tu_write(path, text);
}

static double
inv(double a)
{
    return tan(a) - a;
}

/* The closed forms of a standard-tipped pair of pair_spec at a' = 82.5 mm, x1 = 0, with x2
 * for zero backlash, written here from the textbook (not geometry.c, which builds the path
 * from the tips' intersections with N1N2): the working angle cos a_w = (r_b1 + r_b2) / a',
 * x2 from inv a_w = inv a + 2 tan a (x1 + x2) / (z1 + z2), r_a = r + (1 + x) m,
 * eps = (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a' sin a_w) / (pi m cos a), the tip
 * thickness s_a = 2 r_a ((pi / 2 + 2 x tan a) / z + inv a - inv a_a), and the mass of the
 * reference blanks less the 20 mm bore. */
typedef struct {
    double x2, eps, sa_min_m, mass_kg;
} pair_closed;

static pair_closed
closed_forms(int z1, int z2)
{
    double m = 2.5, a = gr_deg_to_rad(20), ap = 82.5;
    double rb1 = m * z1 / 2 * cos(a), rb2 = m * z2 / 2 * cos(a);
    double aw = acos((rb1 + rb2) / ap);
    pair_closed p;
    p.x2 = (z1 + z2) * (inv(aw) - inv(a)) / (2 * tan(a));
    double ra1 = m * z1 / 2 + m, ra2 = m * z2 / 2 + (1 + p.x2) * m;
    p.eps = (sqrt(ra1 * ra1 - rb1 * rb1) + sqrt(ra2 * ra2 - rb2 * rb2) - ap * sin(aw))
            / (GR_PI * m * cos(a));
    double sa1 = 2 * ra1 * (GR_PI / 2 / z1 + inv(a) - inv(acos(rb1 / ra1)));
    double sa2 = 2 * ra2 * ((GR_PI / 2 + 2 * p.x2 * tan(a)) / z2 + inv(a) - inv(acos(rb2 / ra2)));
    p.sa_min_m = fmin(sa1, sa2) / m;
    double r1 = m * z1 / 2e3, r2 = m * z2 / 2e3, rb = 0.010;
    p.mass_kg = 7850 * 0.020 * GR_PI * (r1 * r1 + r2 * r2 - 2 * rb * rb);
    return p;
}

/* Ranges and a ratio with a tolerance admit the pairs worked out by hand; a spec that admits
 * none, or gives a key and its range, or a ratio without its tolerance, is refused naming
 * the key. */
static void
test_ratio_with_a_tolerance_admits_the_pairs_worked_by_hand(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *path = tu_path(dir, "spec.ini");
    gr_design_spec s;
    /* z1 28..32, z2 / z1 within 1.2 +- 0.02, i.e. z2 in [1.18 z1, 1.22 z1]: 28 -> [33.04,
     * 34.16]: 34; 29 -> [34.22, 35.38]: 35; 30 -> [35.4, 36.6]: 36; 31 -> [36.58, 37.82]: 37;
     * 32 -> [37.76, 39.04]: 38 and 39. */
    pair_spec(path, "pinion_teeth_min = 28\npinion_teeth_max = 32\nratio = 1.2\nratio_tol = 0.02\n",
              "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_OK);
    const int want[6][2] = {{28, 34}, {29, 35}, {30, 36}, {31, 37}, {32, 38}, {32, 39}};
    assert_int_equal(s.npairs, 6);
    for (int i = 0; i < 6; i++) {
        assert_int_equal(s.pairs[i][0], want[i][0]);
        assert_int_equal(s.pairs[i][1], want[i][1]);
    }
    /* Both ranges and the ratio bound: z2 / z1 in [1.15, 1.21] of 30..31 x 35..37:
     * 35/30 = 1.1667, 36/30 = 1.2, 36/31 = 1.1613, 37/31 = 1.1935 pass; 37/30 = 1.2333 and
     * 35/31 = 1.1290 do not. */
    pair_spec(path,
              "pinion_teeth_min = 30\npinion_teeth_max = 31\nwheel_teeth_min = 35\n"
              "wheel_teeth_max = 37\nratio = 1.18\nratio_tol = 0.03\n",
              "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_OK);
    const int want2[4][2] = {{30, 35}, {30, 36}, {31, 36}, {31, 37}};
    assert_int_equal(s.npairs, 4);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(s.pairs[i][0], want2[i][0]);
        assert_int_equal(s.pairs[i][1], want2[i][1]);
    }
    /* A tolerance of 0 keeps exact ratios only: 36/30 = 1.2 exactly in decimal. */
    pair_spec(path, "pinion_teeth_min = 29\npinion_teeth_max = 31\nratio = 1.2\nratio_tol = 0\n",
              "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_OK);
    assert_int_equal(s.npairs, 1);
    assert_int_equal(s.pairs[0][1], 36);
    /* Refusals. */
    pair_spec(path, "pinion_teeth_min = 31\npinion_teeth_max = 31\nratio = 1.2\nratio_tol = 0\n",
              "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "no tooth pair");
    tu_assert_contains(gr_error_msg(), "'1.2'");
    pair_spec(path,
              "pinion_teeth = 30\npinion_teeth_min = 28\npinion_teeth_max = 32\n"
              "wheel_teeth = 36\n",
              "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "'pinion_teeth_min'");
    pair_spec(path, "pinion_teeth = 30\nratio = 1.2\n", "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "needs ratio_tol");
    pair_spec(path, "pinion_teeth = 30\n", "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "'wheel_teeth'");
    tu_rmdir(dir);
}

static gr_design_out_result
run_spec(const char *path, gr_design_spec *s)
{
    assert_int_equal(gr_design_spec_load(path, s), GR_OK);
    gr_design_out_result r;
    assert_int_equal(gr_design_out_run(s, path, &r), GR_OK);
    return r;
}

/* Known by construction: z1 29..30, z2 35..36, z2 / z1 within 1.2 +- 0.04 ([1.16, 1.24]):
 * 35/29 = 1.2069, 35/30 = 1.1667 and 36/30 = 1.2 pass, 36/29 = 1.2414 does not. The masses,
 * shifts, contact ratios and tip thicknesses are the closed forms above: eps 1.515, 1.572,
 * 1.673, min s_a / m 0.368, 0.602, 0.737, z1^2 + z2^2 = 2066, 2125, 2196. The lightest, 29/35
 * (x2 = +1.107), meshes with interference: its wheel's tip reaches the pinion's flank below
 * its form circle, as the geometry's own check d) says (asserted below); e) holds for all at
 * 10 N*m. So the answer is 30/35 with the defaults (not the first pair searched), and 30/36
 * once the minimum contact ratio is 1.6 (30/35 rejected by eps - 1.6 = -0.028) or the
 * minimum tip thickness 0.65 m (rejected by 0.602 - 0.65 = -0.048). */
static void
test_the_lightest_admissible_pair_is_found_and_a_tightened_minimum_rejects_it(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *path = tu_path(dir, "spec.ini");
    const char *teeth = "pinion_teeth_min = 29\npinion_teeth_max = 30\nwheel_teeth_min = 35\n"
                        "wheel_teeth_max = 36\nratio = 1.2\nratio_tol = 0.04\n";
    const int zz[3][2] = {{29, 35}, {30, 35}, {30, 36}};
    pair_closed cf[3];
    for (int i = 0; i < 3; i++)
        cf[i] = closed_forms(zz[i][0], zz[i][1]);
    gr_design_spec s;
    pair_spec(path, teeth, "", "");
    gr_design_out_result r = run_spec(path, &s);
    assert_int_equal(r.npairs, 3);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(r.pair[i].teeth[0], zz[i][0]);
        assert_int_equal(r.pair[i].teeth[1], zz[i][1]);
    }
    assert_true(r.opt.found);
    assert_int_equal(r.opt.evaluated, 3); /* one candidate per pair */
    gr_design_candidate c;
    for (int i = 0; i < 3; i++) { /* each pair's one candidate: its closed forms */
        s.teeth[0] = zz[i][0], s.teeth[1] = zz[i][1];
        assert_int_equal(gr_design_evaluate(&s, s.box.lo, &c), GR_OK);
        tu_assert_near(c.mass_kg, cf[i].mass_kg, 1e-12 * cf[i].mass_kg);
        tu_assert_near(c.pair.wheel.profile_shift, cf[i].x2, 1e-12);
        tu_assert_near(c.contact_ratio, cf[i].eps, 1e-9);
        tu_assert_near(c.value[2], cf[i].sa_min_m, 1e-9);
        gr_pair_geom g;
        assert_int_equal(gr_geometry_compute(&c.pair, &g), GR_OK);
        assert_int_equal(g.checks[3].holds, i != 0); /* 29/35 interferes */
        assert_true(c.margin[4] > 0);
    }
    assert_int_equal(r.opt.feasible, 2);
    assert_false(r.pair[0].opt.found);
    assert_int_equal(r.best_pair, 1);
    assert_int_equal(r.best.pair.pinion.teeth, 30);
    assert_int_equal(r.best.pair.wheel.teeth, 35);
    tu_assert_near(r.best.mass_kg, cf[1].mass_kg, 1e-12 * cf[1].mass_kg);
    tu_assert_near(r.pair[2].opt.f, cf[2].mass_kg, 1e-12 * cf[2].mass_kg);
    /* The defaults, stated in the schema: b) against 1, c) against 0.25. */
    tu_assert_near(r.best.limit[1], 1.0, 0.0);
    tu_assert_near(r.best.limit[2], 0.25, 0.0);
    tu_assert_near(r.best.margin[1], cf[1].eps - 1.0, 1e-9);
    tu_assert_near(r.best.margin[2], cf[1].sa_min_m - 0.25, 1e-9);
    gr_design_out_free(&r);

    /* min_contact_ratio = 1.6 lies between 30/35's 1.572 and 30/36's 1.673. */
    pair_spec(path, teeth, "min_contact_ratio = 1.6\n", "");
    r = run_spec(path, &s);
    assert_int_equal(r.opt.feasible, 1);
    assert_false(r.pair[1].opt.found);
    assert_int_equal(r.best_pair, 2);
    assert_int_equal(r.best.pair.pinion.teeth, 30);
    assert_int_equal(r.best.pair.wheel.teeth, 36);
    tu_assert_near(r.best.mass_kg, cf[2].mass_kg, 1e-12 * cf[2].mass_kg);
    tu_assert_near(r.best.margin[1], cf[2].eps - 1.6, 1e-9);
    assert_int_equal(r.fail[1], 2); /* 29/35 and 30/35 */
    tu_assert_near(r.closest[1], 1.6 - cf[1].eps, 1e-9);
    s.teeth[0] = 30, s.teeth[1] = 35;
    assert_int_equal(gr_design_evaluate(&s, s.box.lo, &c), GR_OK);
    assert_false(c.feasible);
    tu_assert_near(c.margin[1], cf[1].eps - 1.6, 1e-9);
    gr_design_out_free(&r);

    /* min_tip_thickness_coef = 0.65 lies between 30/35's 0.602 and 30/36's 0.737. */
    pair_spec(path, teeth, "min_tip_thickness_coef = 0.65\n", "");
    r = run_spec(path, &s);
    assert_false(r.pair[1].opt.found);
    assert_int_equal(r.best_pair, 2);
    assert_int_equal(r.fail[2], 2);
    tu_assert_near(r.closest[2], 0.65 - cf[1].sa_min_m, 1e-9);
    s.teeth[0] = 30, s.teeth[1] = 35;
    assert_int_equal(gr_design_evaluate(&s, s.box.lo, &c), GR_OK);
    tu_assert_near(c.margin[2], cf[1].sa_min_m - 0.65, 1e-9);
    gr_design_out_free(&r);
    tu_rmdir(dir);
}

/* e)'s minimums: 30/36 alone at 100 N*m and the defaults (S_Fmin 1.4, S_Hmin 1.0) holds e).
 * Asking 5 % more bending safety than its own S_F (from a separate rating of the same pair),
 * or 10 % more contact safety than its S_H, rejects it with the margin that ratio gives:
 * S / (1.05 S) - 1 = -0.0476 and S / (1.1 S) - 1 = -0.0909, the other safety staying above
 * its minimum by more than that (asserted). */
static void
test_a_tightened_safety_minimum_rejects_a_design_the_default_accepts(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *path = tu_path(dir, "spec.ini");
    const char *teeth = "pinion_teeth = 30\nwheel_teeth = 36\n";
    gr_design_spec s;
    pair_torque_nm = 100;
    pair_spec(path, teeth, "", "");
    assert_int_equal(gr_design_spec_load(path, &s), GR_OK);
    tu_assert_near(s.rating.s_fmin, 1.4, 0.0);
    tu_assert_near(s.rating.s_hmin, 1.0, 0.0);
    double x[GR_DESIGN_NVAR] = {2.5, 20, 20, 0, 1, 0.25};
    gr_design_candidate c;
    assert_int_equal(gr_design_evaluate(&s, x, &c), GR_OK);
    assert_true(c.feasible);
    gr_pair_geom g;
    gr_rating rt;
    assert_int_equal(gr_geometry_compute(&c.pair, &g), GR_OK);
    assert_int_equal(gr_rating_compute(&c.pair, &g, &s.rating, &rt), GR_OK);
    double sf = rt.s_f_min_found, sh = rt.s_h_min_found;
    /* Each safety over its default minimum beats the other's tightened ratio. */
    assert_true(sh / 1.0 > 1 / 1.05 && sf / 1.4 > 1 / 1.1 && sf * 1.05 <= 10 && sh * 1.1 <= 10);
    char extra[128];
    snprintf(extra, sizeof extra, "min_safety_bending = %.17g\n", 1.05 * sf);
    pair_spec(path, teeth, "", extra);
    assert_int_equal(gr_design_spec_load(path, &s), GR_OK);
    assert_int_equal(gr_design_evaluate(&s, x, &c), GR_OK);
    assert_false(c.feasible);
    tu_assert_near(c.margin[4], 1 / 1.05 - 1, 1e-12);
    snprintf(extra, sizeof extra, "min_safety_contact = %.17g\n", 1.1 * sh);
    pair_spec(path, teeth, "", extra);
    assert_int_equal(gr_design_spec_load(path, &s), GR_OK);
    assert_int_equal(gr_design_evaluate(&s, x, &c), GR_OK);
    assert_false(c.feasible);
    tu_assert_near(c.margin[4], 1 / 1.1 - 1, 1e-12);
    pair_torque_nm = 10;
    tu_rmdir(dir);
}

/* The command says which pairs were admissible and how each fared, gives every condition's
 * value against the configured minimum, and --schema states the defaults. */
static void
test_design_command_lists_the_admissible_pairs_and_the_limits(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    const char *path = tu_path(dir, "spec.ini");
    pair_spec(path,
              "pinion_teeth_min = 29\npinion_teeth_max = 30\nwheel_teeth_min = 35\n"
              "wheel_teeth_max = 36\nratio = 1.2\nratio_tol = 0.04\n",
              "min_contact_ratio = 1.6\n", "");
    tu_result r = tu_run("design", path, NULL);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "tooth pairs admissible (z1 29-30, ratio 1.2 +- 0.04): 3");
    tu_assert_contains(r.out, " 30/35   ratio 1.1667: 0 feasible of 1, none feasible");
    tu_assert_contains(r.out, "(the best design)");
    tu_assert_contains(r.out, "against 1.6)");
    tu_run_free(&r);
    r = tu_run("design", path, "--json", NULL);
    assert_int_equal(r.status, 0);
    gr_json *j = gr_json_parse(r.out);
    assert_non_null(j);
    const gr_json *adm = gr_json_get(gr_json_get(j, "tooth_pairs"), "admissible");
    assert_int_equal(gr_json_size(adm), 3);
    double v;
    assert_true(gr_json_number(gr_json_get(gr_json_at(adm, 2), "wheel_teeth"), &v));
    tu_assert_near(v, 36, 0);
    const gr_json *cond = gr_json_get(gr_json_get(j, "best"), "conditions");
    assert_true(gr_json_number(gr_json_get(gr_json_at(cond, 1), "limit"), &v));
    tu_assert_near(v, 1.6, 0);
    assert_true(gr_json_number(gr_json_get(gr_json_at(cond, 4), "min_safety_bending_S_Fmin"), &v));
    tu_assert_near(v, 1.4, 0);
    gr_json_destroy(j);
    tu_run_free(&r);
    r = tu_run("design", "--schema", NULL);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "min_contact_ratio");
    tu_assert_contains(r.out, "1.0 when absent");
    tu_assert_contains(r.out, "0.25 when absent");
    tu_run_free(&r);
    r = tu_run("design", "--schema", path, NULL);
    assert_int_equal(r.status, 2);
    tu_run_free(&r);
    /* A config whose tooth pair the spec does not admit is placed nowhere, with the reason. */
    pair_spec(path, "pinion_teeth = 29\nwheel_teeth = 35\n", "", "");
    r = tu_run("design", path, "--against", "configs/gmbp.ini", NULL);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "its tooth pair 30/36 is not one the spec admits");
    tu_run_free(&r);
    tu_rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nelder_mead_finds_the_rosenbrock_minimum),
        cmocka_unit_test(test_grid_and_refinement_find_the_constrained_optimum),
        cmocka_unit_test(test_the_only_feasible_grid_point_is_found),
        cmocka_unit_test(test_an_infeasible_problem_reports_nothing_found),
        cmocka_unit_test(test_zero_backlash_shift_gives_table_1_and_no_backlash),
        cmocka_unit_test(test_table_1_candidate_mass_and_margins),
        cmocka_unit_test(test_design_command_writes_a_config_the_model_loads),
        cmocka_unit_test(test_design_command_says_when_no_design_is_written),
        cmocka_unit_test(test_ratio_with_a_tolerance_admits_the_pairs_worked_by_hand),
        cmocka_unit_test(
            test_the_lightest_admissible_pair_is_found_and_a_tightened_minimum_rejects_it),
        cmocka_unit_test(test_a_tightened_safety_minimum_rejects_a_design_the_default_accepts),
        cmocka_unit_test(test_design_command_lists_the_admissible_pairs_and_the_limits),
    };
    return cmocka_run_group_tests_name("design", tests, NULL, NULL);
}
