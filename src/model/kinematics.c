/* src/model/kinematics.c: rolling, sliding, curvature, load and pressure of a tooth contact.
 *
 * The kinematics of two involutes in mesh (any gear text; Litvin, Gear Geometry and Applied
 * Theory, ch. 10): the contact point moves along the line of action N1N2 at w_1 r_b1; the
 * flanks' radii of curvature there are its distances from N1 and N2, rho_1 = N1P + u and
 * rho_2 = N1N2 - rho_1; each flank moves along the common tangent at w_i rho_i, so that
 * the sliding speed v_s = w_1 rho_1 - w_2 rho_2 = (w_1 + w_2) u vanishes only at P
 * (w_1 N1P = w_2 N2P). The paper uses these in Eqs. (3)-(8) (the models' inputs), (16)
 * (the direction coefficient lambda) and (17) (the friction arms, Fig. 10; the printed
 * Eq. 17 is garbled, and the arms are derived here from the geometry: kinematics.h).
 * The maximum Hertzian pressure is that of two cylinders of radii rho_1, rho_2 in plane
 * strain (Johnson, Contact Mechanics, Sect. 4.2): p_h = sqrt(w E* / (pi R)) with
 * 1/E* = 2 (1 - nu^2) / E for one material.
 */
#include "gearrig/kinematics.h"

#include "gearrig/error.h"
#include "gearrig/units.h"

#include <math.h>
#include <stddef.h>

int
gr_kinematics_operating_point_from_torque(const gr_pair_geom *g, double torque_n_m,
                                          double speed_rpm, gr_operating_point *out)
{
    if (!(torque_n_m > 0.0) || !isfinite(torque_n_m))
        return gr_error(GR_EINVAL, "input torque must be positive [N*m]: '%g'", torque_n_m);
    if (!(speed_rpm > 0.0) || !isfinite(speed_rpm))
        return gr_error(GR_EINVAL, "input speed must be positive [rpm]: '%g'", speed_rpm);
    out->pinion_speed_rad_s = gr_rpm_to_rad_s(speed_rpm);
    out->wheel_speed_rad_s =
        out->pinion_speed_rad_s * g->pinion.base_radius_m / g->wheel.base_radius_m;
    out->pinion_torque_n_m = torque_n_m;
    out->normal_load_n = torque_n_m / g->pinion.base_radius_m;
    out->tangential_load_n = torque_n_m / g->pinion.pitch_radius_m;
    return GR_OK;
}

int
gr_kinematics_operating_point_from_power(const gr_pair_geom *g, double power_w, double speed_rpm,
                                         gr_operating_point *out)
{
    if (!(power_w > 0.0) || !isfinite(power_w))
        return gr_error(GR_EINVAL, "transmitted power must be positive [W]: '%g'", power_w);
    if (!(speed_rpm > 0.0) || !isfinite(speed_rpm))
        return gr_error(GR_EINVAL, "input speed must be positive [rpm]: '%g'", speed_rpm);
    return gr_kinematics_operating_point_from_torque(g, power_w / gr_rpm_to_rad_s(speed_rpm),
                                                     speed_rpm, out);
}

int
gr_kinematics_operating_point_from_gearset(const gr_gearset *gs, const char *condition_id,
                                           gr_operating_point *out)
{
    if (!condition_id)
        return gr_kinematics_operating_point_from_power(&gs->geom, gs->power_w, gs->speed_rpm, out);
    const gr_condition *k = gr_gearset_condition(gs, condition_id);
    if (!k)
        return gr_error(GR_EINVAL, "%s has no [condition.%s]: '%s'", gs->name, condition_id,
                        condition_id);
    return gr_kinematics_operating_point_from_torque(&gs->geom, k->torque_n_m, k->speed_rpm, out);
}

gr_contact_material
gr_kinematics_material_of(const gr_gearset *gs)
{
    gr_contact_material m = {gs->youngs_modulus_pa, gs->poisson_ratio, gs->spec.face_width_m};
    return m;
}

double
gr_kinematics_hertz_line_pressure(double load_per_width_n_m, double equivalent_radius_m,
                                  double youngs_modulus_pa, double poisson_ratio)
{
    double e_star = youngs_modulus_pa / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
    return sqrt(load_per_width_n_m * e_star / (GR_PI * equivalent_radius_m));
}

static int
contact_at(const gr_pair_geom *g, const gr_operating_point *op, const gr_contact_material *mat,
           double u_m, double normal_load_n, bool radii, gr_contact *out)
{
    double rho1 = g->pitch_from_n1_m + u_m;
    double rho2 = g->line_of_action_m - rho1;
    if (!isfinite(u_m) || !(rho1 > 0.0) || !(rho2 > 0.0))
        return gr_error(GR_EINVAL,
                        "contact position %.6g mm is not between the tangency points N1 and N2 "
                        "(%.6g mm to %.6g mm from P): '%.6g'",
                        gr_m_to_mm(u_m), gr_m_to_mm(-g->pitch_from_n1_m),
                        gr_m_to_mm(g->line_of_action_m - g->pitch_from_n1_m), gr_m_to_mm(u_m));
    if (!(normal_load_n >= 0.0) || !isfinite(normal_load_n))
        return gr_error(GR_EINVAL, "normal load must be finite and >= 0 [N]: '%g'", normal_load_n);

    out->u_m = u_m;
    if (radii)
        gr_geometry_contact_radii(g, u_m, &out->radius_pinion_m, &out->radius_wheel_m);
    else
        out->radius_pinion_m = out->radius_wheel_m = NAN;
    out->curvature_pinion_m = rho1;
    out->curvature_wheel_m = rho2;
    out->equivalent_radius_m = rho1 * rho2 / (rho1 + rho2);
    out->rolling_pinion_m_s = op->pinion_speed_rad_s * rho1;
    out->rolling_wheel_m_s = op->wheel_speed_rad_s * rho2;
    /* v_1 - v_2 in its closed form (w_1 + w_2) u: the difference itself leaves a rounding
     * residue of about 1e-16 m/s at P, which would give lambda a random sign there. The
     * tests check the two forms agree. */
    out->sliding_m_s = (op->pinion_speed_rad_s + op->wheel_speed_rad_s) * u_m;
    out->entraining_m_s = 0.5 * (out->rolling_pinion_m_s + out->rolling_wheel_m_s);
    out->slide_roll_ratio = out->sliding_m_s / out->entraining_m_s;
    out->direction = u_m > 0.0 ? 1 : u_m < 0.0 ? -1 : 0;
    out->normal_load_n = normal_load_n;
    out->load_per_width_n_m = normal_load_n / mat->face_width_m;
    out->hertz_pressure_pa =
        gr_kinematics_hertz_line_pressure(out->load_per_width_n_m, out->equivalent_radius_m,
                                          mat->youngs_modulus_pa, mat->poisson_ratio);
    out->hertz_half_width_m = out->hertz_pressure_pa > 0.0
                                  ? 2.0 * out->load_per_width_n_m / (GR_PI * out->hertz_pressure_pa)
                                  : 0.0;
    out->arm_pinion_m = rho1;
    out->arm_wheel_m = rho2;
    return GR_OK;
}

int
gr_kinematics_contact_at(const gr_pair_geom *g, const gr_operating_point *op,
                         const gr_contact_material *mat, double u_m, double normal_load_n,
                         gr_contact *out)
{
    return contact_at(g, op, mat, u_m, normal_load_n, true, out);
}

int
gr_kinematics_contact_at_no_radii(const gr_pair_geom *g, const gr_operating_point *op,
                                  const gr_contact_material *mat, double u_m, double normal_load_n,
                                  gr_contact *out)
{
    return contact_at(g, op, mat, u_m, normal_load_n, false, out);
}

void
gr_kinematics_friction_moments(const gr_contact *c, double mu, double *pinion_n_m,
                               double *wheel_n_m)
{
    double f = fabs(mu) * c->normal_load_n * c->direction;
    *pinion_n_m = -f * c->arm_pinion_m;
    *wheel_n_m = f * c->arm_wheel_m;
}
