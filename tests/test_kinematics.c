/* tests/test_kinematics.c: contact kinematics, Hertzian pressure and friction arms.
 *
 * References, none of them this code's output:
 * - hand-worked closed forms for a standard pair (z 20/40, m 2 mm, 20 deg, a' = 60 mm,
 *   B = 20 mm, steel E = 206 GPa, nu = 0.3, 100 N*m at 1000 rpm), the working beside each
 *   test (done on a calculator to 10 digits);
 * - a second construction of the friction arms in plane coordinates (the perpendicular
 *   distance from each centre to the friction force's line), independent of rho = N1P + u;
 * - Johnson, Contact Mechanics (1985), Eq. (4.45): the half width b = sqrt(4 w R / (pi E*))
 *   of two cylinders in line contact, a formula the code does not use;
 * - the energy balance of sliding friction: its power on the two gears is -mu F |v_s|.
 * Tolerances: quantities computed from 10-digit hand values are held to 1e-9 relative
 * (the hand working keeps 10 to 12 digits); identities that hold in exact arithmetic are
 * held to a few ulps of their largest term.
 */
#include "testutil.h"

#include "gearrig/error.h"
#include "gearrig/gearset.h"
#include "gearrig/geometry.h"
#include "gearrig/kinematics.h"
#include "gearrig/units.h"

#include <math.h>

#define REL(a, b, tol) assert_float_equal((a), (b), fabs(b) * (tol) + 1e-300)

/* A gear config at its own operating point, with its contact material. */
typedef struct {
    gr_gearset gs;
    gr_operating_point op;
    gr_contact_material mat;
} rig;

static void
load_rig(const char *config, rig *r)
{
    assert_int_equal(gr_gearset_load(config, &r->gs), GR_OK);
    assert_int_equal(gr_kinematics_operating_point_from_gearset(&r->gs, NULL, &r->op), GR_OK);
    r->mat = gr_kinematics_material_of(&r->gs);
}

static gr_gear_spec
gear(int z, double m_mm, double alpha_deg)
{
    return (gr_gear_spec){z, gr_mm_to_m(m_mm), gr_deg_to_rad(alpha_deg), 0.0, 1.0, 0.25, 0.0};
}

/* z 20/40, m 2 mm, 20 deg, at the standard centre distance 60 mm. */
static gr_pair_geom
standard_geom(void)
{
    gr_pair_spec s = {gear(20, 2, 20), gear(40, 2, 20), gr_mm_to_m(60), gr_mm_to_m(20),
                      GR_TIP_STANDARD};
    gr_pair_geom g;
    assert_int_equal(gr_geometry_compute(&s, &g), GR_OK);
    return g;
}

static const gr_contact_material steel = {206e9, 0.3, 20e-3};

static void
test_operating_point_from_power_is_torque_over_speed(void **state)
{
    (void)state;
    gr_pair_geom g = standard_geom();
    gr_operating_point op;
    /* 200 kW at 5000 rpm: w_1 = 5000 * 2 pi / 60 = 523.5987756 rad/s,
     * T = 200000 / 523.5987756 = 381.9718634 N*m; F_n = T / r_b1 with
     * r_b1 = 20 cos 20 deg = 18.79385242 mm: 20324.29834 N. */
    assert_int_equal(gr_kinematics_operating_point_from_power(&g, 200e3, 5000, &op), GR_OK);
    REL(op.pinion_speed_rad_s, 523.5987756, 1e-9);
    REL(op.pinion_torque_n_m, 381.9718634, 1e-9);
    REL(op.normal_load_n, 20324.29834, 1e-9);
    /* w_2 = w_1 z1 / z2 = 261.7993878 rad/s; at the standard centre distance the pitch
     * circle is the reference one, F_t = T / 20 mm = 19098.59317 N. */
    REL(op.wheel_speed_rad_s, 261.7993878, 1e-9);
    REL(op.tangential_load_n, 19098.59317, 1e-9);
}

static void
test_operating_point_refuses_what_cannot_run(void **state)
{
    (void)state;
    gr_pair_geom g = standard_geom();
    gr_operating_point op;
    assert_int_equal(gr_kinematics_operating_point_from_torque(&g, 0.0, 1000, &op), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "torque");
    assert_int_equal(gr_kinematics_operating_point_from_power(&g, 1e3, -5, &op), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "speed");
}

static void
test_table_8_condition_is_read_from_the_config(void **state)
{
    (void)state;
    gr_gearset gs;
    assert_int_equal(gr_gearset_load("configs/osg.ini", &gs), GR_OK);
    gr_operating_point op;
    /* [condition.1] of osg.ini is Table 8's: 62 N*m at 703 rpm (73.61798 rad/s). */
    assert_int_equal(gr_kinematics_operating_point_from_gearset(&gs, "1", &op), GR_OK);
    REL(op.pinion_torque_n_m, 62.0, 1e-15);
    REL(op.pinion_speed_rad_s, 703 * 2 * GR_PI / 60, 1e-15);
    assert_int_equal(gr_kinematics_operating_point_from_gearset(&gs, "9", &op), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "[condition.9]");
    /* No condition: Table 3's 200 kW at 5000 rpm. */
    assert_int_equal(gr_kinematics_operating_point_from_gearset(&gs, NULL, &op), GR_OK);
    REL(op.pinion_torque_n_m, 381.9718634, 1e-9);
}

static void
test_contact_at_pitch_point_matches_hand_worked_values(void **state)
{
    (void)state;
    gr_pair_geom g = standard_geom();
    gr_operating_point op;
    assert_int_equal(gr_kinematics_operating_point_from_torque(&g, 100.0, 1000, &op), GR_OK);
    gr_contact c;
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, 0.0, op.normal_load_n, &c), GR_OK);
    /* rho_1 = r_1 sin 20 = 20 * 0.3420201433 = 6.840402867 mm, rho_2 = 13.68080573 mm,
     * R = rho_1 rho_2 / (rho_1 + rho_2) = 4.560268578 mm. */
    REL(c.curvature_pinion_m, 6.840402867e-3, 1e-9);
    REL(c.curvature_wheel_m, 13.68080573e-3, 1e-9);
    REL(c.equivalent_radius_m, 4.560268578e-3, 1e-9);
    /* v_1 = (1000 * 2 pi / 60) * 6.840402867 mm = 0.7163253131 m/s = v_2 (pure rolling). */
    REL(c.rolling_pinion_m_s, 0.7163253131, 1e-9);
    REL(c.rolling_wheel_m_s, 0.7163253131, 1e-9);
    REL(c.entraining_m_s, 0.7163253131, 1e-9);
    assert_true(c.sliding_m_s == 0.0 && c.slide_roll_ratio == 0.0 && c.direction == 0);
    /* F_n = 100 / 18.79385242 mm = 5320.888862 N, w = F_n / 20 mm = 266044.4431 N/m;
     * E* = E / (2 (1 - nu^2)) = 206e9 / 1.82 = 113.1868132 GPa;
     * p_h = sqrt(w E* / (pi R)) = sqrt(266044.4431 * 113.1868132e9 / (pi * 4.560268578e-3))
     *     = 1.449789217 GPa. */
    REL(c.load_per_width_n_m, 266044.4431, 1e-9);
    REL(c.hertz_pressure_pa, 1.449789217e9, 1e-9);
    /* The contact radii are the pitch radii at P. */
    REL(c.radius_pinion_m, 20e-3, 1e-12);
    REL(c.radius_wheel_m, 40e-3, 1e-12);
}

static void
test_contact_in_recess_matches_hand_worked_values(void **state)
{
    (void)state;
    gr_pair_geom g = standard_geom();
    gr_operating_point op;
    assert_int_equal(gr_kinematics_operating_point_from_torque(&g, 100.0, 1000, &op), GR_OK);
    gr_contact c;
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, 2e-3, 0.5 * op.normal_load_n, &c),
                     GR_OK);
    /* u = +2 mm: rho_1 = 8.840402867 mm, rho_2 = 11.68080573 mm;
     * v_1 = 104.7197551 * 8.840402867e-3 = 0.9257648233 m/s,
     * v_2 = 52.35987756 * 11.68080573e-3 = 0.6116055580 m/s;
     * v_s = 0.3141592654 m/s (= (w_1 + w_2) u = 157.0796327 * 0.002, i.e. pi / 10),
     * v_e = 0.7686851907 m/s, SR = 0.4086969141. */
    REL(c.rolling_pinion_m_s, 0.9257648233, 1e-9);
    REL(c.rolling_wheel_m_s, 0.6116055580, 1e-9);
    REL(c.sliding_m_s, GR_PI / 10, 1e-12);
    REL(c.entraining_m_s, 0.7686851907, 1e-9);
    REL(c.slide_roll_ratio, 0.4086969141, 1e-9);
    assert_int_equal(c.direction, 1);
    /* Half the load: w = 133022.2216 N/m, R = 5.032014951 mm,
     * p_h = sqrt(133022.2216 * 113.1868132e9 / (pi * 5.032014951e-3)) = 0.9759197717 GPa. */
    REL(c.hertz_pressure_pa, 0.9759197717e9, 1e-9);
}

static void
test_sliding_speed_closed_form_equals_the_flank_speed_difference(void **state)
{
    (void)state;
    rig r;
    load_rig("configs/osg.ini", &r);
    const gr_pair_geom *g = &r.gs.geom;
    const gr_operating_point op = r.op;
    const gr_contact_material mat = r.mat;
    for (int i = 0; i <= 100; i++) {
        double u = g->path_start_m + (g->path_end_m - g->path_start_m) * i / 100.0;
        gr_contact c;
        assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, u, op.normal_load_n, &c), GR_OK);
        /* v_1 - v_2 and (w_1 + w_2) u agree to the rounding of v_1 (about 8 m/s here). */
        assert_float_equal(c.sliding_m_s, c.rolling_pinion_m_s - c.rolling_wheel_m_s, 1e-13);
        assert_float_equal(c.slide_roll_ratio,
                           2 * (c.rolling_pinion_m_s - c.rolling_wheel_m_s)
                               / (c.rolling_pinion_m_s + c.rolling_wheel_m_s),
                           1e-13);
    }
}

/* The contact without the radii from the gear centres (the dynamics' right-hand side) is
 * the full one to the bit in every other field, along the whole OSG path and off it. */
static void
test_contact_without_radii_is_the_full_contact_in_every_other_field(void **state)
{
    (void)state;
    rig r;
    load_rig("configs/osg.ini", &r);
    const gr_pair_geom *g = &r.gs.geom;
    for (int i = 0; i <= 50; i++) {
        double u = g->path_start_m + (g->path_end_m - g->path_start_m) * (i - 5) / 40.0;
        gr_contact a, b;
        memset(&a, 0, sizeof a); /* the padding too, for the byte comparison below */
        memset(&b, 0, sizeof b);
        assert_int_equal(gr_kinematics_contact_at(g, &r.op, &r.mat, u, 700.0, &a), GR_OK);
        assert_int_equal(gr_kinematics_contact_at_no_radii(g, &r.op, &r.mat, u, 700.0, &b), GR_OK);
        assert_true(isnan(b.radius_pinion_m) && isnan(b.radius_wheel_m));
        assert_true(a.radius_pinion_m > 0.0 && a.radius_wheel_m > 0.0);
        b.radius_pinion_m = a.radius_pinion_m;
        b.radius_wheel_m = a.radius_wheel_m;
        assert_memory_equal(&a, &b, sizeof a);
    }
}

static void
test_direction_changes_exactly_at_the_pitch_point_on_the_osg(void **state)
{
    (void)state;
    rig r;
    load_rig("configs/osg.ini", &r);
    const gr_pair_geom *g = &r.gs.geom;
    const gr_operating_point op = r.op;
    const gr_contact_material mat = r.mat;
    assert_true(g->path_start_m < 0.0 && g->path_end_m > 0.0);
    int before = 0, after = 0;
    for (int i = 0; i <= 1000; i++) {
        double u = g->path_start_m + (g->path_end_m - g->path_start_m) * i / 1000.0;
        gr_contact c;
        assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, u, op.normal_load_n, &c), GR_OK);
        /* lambda follows the sign of v_1 - v_2, computed from the flank speeds; away from
         * P by more than 1 nm the difference (>= 1e-6 m/s) is far above its rounding. */
        double diff = c.rolling_pinion_m_s - c.rolling_wheel_m_s;
        if (fabs(u) > 1e-9)
            assert_int_equal(c.direction, diff > 0 ? 1 : -1);
        before += c.direction < 0;
        after += c.direction > 0;
    }
    assert_true(before > 0 && after > 0);
    /* And at the pitch point itself, from either side at 1 nm and 1 pm. */
    gr_contact c;
    const double eps[] = {1e-9, 1e-12};
    for (int k = 0; k < 2; k++) {
        assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, -eps[k], op.normal_load_n, &c),
                         GR_OK);
        assert_int_equal(c.direction, -1);
        assert_true(c.sliding_m_s < 0.0);
        assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, eps[k], op.normal_load_n, &c),
                         GR_OK);
        assert_int_equal(c.direction, 1);
        assert_true(c.sliding_m_s > 0.0);
    }
    assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, 0.0, op.normal_load_n, &c), GR_OK);
    assert_int_equal(c.direction, 0);
}

static void
test_direction_never_changes_on_the_gmbp(void **state)
{
    (void)state;
    rig r;
    load_rig("configs/gmbp.ini", &r);
    const gr_pair_geom *g = &r.gs.geom;
    const gr_operating_point op = r.op;
    const gr_contact_material mat = r.mat;
    for (int i = 0; i <= 1000; i++) {
        double u = g->path_start_m + (g->path_end_m - g->path_start_m) * i / 1000.0;
        gr_contact c;
        assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, u, op.normal_load_n, &c), GR_OK);
        /* The whole path lies in recess: the pinion flank always slides ahead. */
        assert_int_equal(c.direction, 1);
        assert_true(c.rolling_pinion_m_s > c.rolling_wheel_m_s);
    }
}

/* The arms in plane coordinates: O1 at the origin, O2 at (a', 0), P at (r'_1, 0), the line
 * of action through P along d = (sin a', cos a'); the contact is C = P + u d and the
 * friction force acts along the normal n = (cos a', -sin a') through C. The arm about a
 * centre O is the distance from O to that line, |(C - O) x n| = |(C - O) . d|. */
static void
plane_arms(double r1_pitch, double a, double alpha, double u, double *h1, double *h2,
           double *radius1)
{
    double dx = sin(alpha), dy = cos(alpha);
    double cx = r1_pitch + u * dx, cy = u * dy;
    *h1 = fabs(cx * dx + cy * dy);
    *h2 = fabs((cx - a) * dx + cy * dy);
    *radius1 = hypot(cx, cy);
}

static void
arms_check(const char *config)
{
    rig r;
    load_rig(config, &r);
    const gr_pair_geom *g = &r.gs.geom;
    const gr_operating_point op = r.op;
    const gr_contact_material mat = r.mat;
    /* N1N2 from the config's numbers alone: the common internal tangent of the base
     * circles, sqrt(a'^2 - (r_b1 + r_b2)^2), r_b = m z cos(alpha) / 2. */
    const gr_gear_spec *p = &r.gs.spec.pinion, *w = &r.gs.spec.wheel;
    double rb1 = p->module_m * p->teeth * cos(p->pressure_angle_rad) / 2;
    double rb2 = w->module_m * w->teeth * cos(w->pressure_angle_rad) / 2;
    double a = r.gs.spec.center_distance_m;
    double n1n2 = sqrt(a * a - (rb1 + rb2) * (rb1 + rb2));
    double alpha = acos((rb1 + rb2) / a), r1_pitch = rb1 / cos(alpha);
    for (int i = 0; i <= 50; i++) {
        double u = g->path_start_m + (g->path_end_m - g->path_start_m) * i / 50.0;
        gr_contact c;
        assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, u, op.normal_load_n, &c), GR_OK);
        /* 1e-12 m: a few ulps of the 90 mm coordinates. */
        assert_float_equal(c.arm_pinion_m + c.arm_wheel_m, n1n2, 1e-12);
        double h1, h2, radius1;
        plane_arms(r1_pitch, a, alpha, u, &h1, &h2, &radius1);
        assert_float_equal(c.arm_pinion_m, h1, 1e-12);
        assert_float_equal(c.arm_wheel_m, h2, 1e-12);
        assert_float_equal(c.radius_pinion_m, radius1, 1e-12);
    }
}

static void
test_arms_add_up_to_the_line_of_action_on_both_designs(void **state)
{
    (void)state;
    arms_check("configs/osg.ini");
    arms_check("configs/gmbp.ini");
}

static void
test_hertz_half_width_matches_johnson(void **state)
{
    (void)state;
    gr_pair_geom g = standard_geom();
    gr_operating_point op;
    assert_int_equal(gr_kinematics_operating_point_from_torque(&g, 100.0, 1000, &op), GR_OK);
    gr_contact c;
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, -3e-3, op.normal_load_n, &c), GR_OK);
    /* Johnson (4.45): b = sqrt(4 w R / (pi E*)). */
    double e_star = 206e9 / (2 * (1 - 0.09));
    double b = sqrt(4 * c.load_per_width_n_m * c.equivalent_radius_m / (GR_PI * e_star));
    REL(c.hertz_half_width_m, b, 1e-12);
    /* At P the hand working above gives b = 0.1168232946 mm. */
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, 0.0, op.normal_load_n, &c), GR_OK);
    REL(c.hertz_half_width_m, 0.1168232946e-3, 1e-9);
}

static void
test_friction_power_only_dissipates(void **state)
{
    (void)state;
    rig r;
    load_rig("configs/osg.ini", &r);
    const gr_pair_geom *g = &r.gs.geom;
    const gr_operating_point op = r.op;
    const gr_contact_material mat = r.mat;
    const double mu = 0.05;
    for (int i = 0; i <= 40; i++) {
        double u = g->path_start_m + (g->path_end_m - g->path_start_m) * i / 40.0;
        gr_contact c;
        assert_int_equal(gr_kinematics_contact_at(g, &op, &mat, u, op.normal_load_n, &c), GR_OK);
        double mp, mw;
        gr_kinematics_friction_moments(&c, mu, &mp, &mw);
        /* Power of the moments, each with its gear's speed: -mu F |v_s| exactly. */
        double power = mp * op.pinion_speed_rad_s + mw * op.wheel_speed_rad_s;
        double loss = mu * c.normal_load_n * fabs(c.rolling_pinion_m_s - c.rolling_wheel_m_s);
        assert_float_equal(power, -loss, 1e-9 * mu * c.normal_load_n * 10.0);
        /* In approach friction helps the driving pinion round, in recess it brakes it. */
        if (u < 0)
            assert_true(mp > 0.0);
        else if (u > 0)
            assert_true(mp < 0.0);
    }
}

static void
test_contact_outside_the_tangency_points_is_refused(void **state)
{
    (void)state;
    gr_pair_geom g = standard_geom();
    gr_operating_point op;
    assert_int_equal(gr_kinematics_operating_point_from_torque(&g, 100.0, 1000, &op), GR_OK);
    gr_contact c;
    /* N1 is 6.840 mm before P, N2 13.681 mm after it. */
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, -6.9e-3, 1.0, &c), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "N1 and N2");
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, 13.7e-3, 1.0, &c), GR_EINVAL);
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, 0.0, -1.0, &c), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "normal load");
    assert_int_equal(gr_kinematics_contact_at(&g, &op, &steel, NAN, 1.0, &c), GR_EINVAL);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_operating_point_from_power_is_torque_over_speed),
        cmocka_unit_test(test_operating_point_refuses_what_cannot_run),
        cmocka_unit_test(test_table_8_condition_is_read_from_the_config),
        cmocka_unit_test(test_contact_at_pitch_point_matches_hand_worked_values),
        cmocka_unit_test(test_contact_in_recess_matches_hand_worked_values),
        cmocka_unit_test(test_sliding_speed_closed_form_equals_the_flank_speed_difference),
        cmocka_unit_test(test_contact_without_radii_is_the_full_contact_in_every_other_field),
        cmocka_unit_test(test_direction_changes_exactly_at_the_pitch_point_on_the_osg),
        cmocka_unit_test(test_direction_never_changes_on_the_gmbp),
        cmocka_unit_test(test_arms_add_up_to_the_line_of_action_on_both_designs),
        cmocka_unit_test(test_hertz_half_width_matches_johnson),
        cmocka_unit_test(test_friction_power_only_dissipates),
        cmocka_unit_test(test_contact_outside_the_tangency_points_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
