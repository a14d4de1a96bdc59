/* include/gearrig/kinematics.h: the state of one tooth contact along the path of contact.
 *
 * At an operating point (pinion speed and torque) and a contact position u (signed from the
 * pitch point P, geometry.h), this module gives what the friction models and the dynamics
 * need about that contact: each flank's rolling speed, the sliding and entraining speeds,
 * the slide-to-roll ratio, the radii of curvature and the equivalent radius, the pair's
 * normal load per unit face width, the maximum Hertzian pressure, the direction coefficient
 * of Eq. (16) and the friction moment arms of Eq. (17) (Fig. 10).
 *
 * Conventions (SI throughout; see docs/friction.md for the derivations):
 * - rho_1 = N1P + u and rho_2 = N1N2 - rho_1 are the involutes' radii of curvature at the
 *   contact, its distances from the tangency points N1 (pinion) and N2 (wheel);
 * - the flanks' speeds along the common tangent are v_1 = w_1 rho_1 and v_2 = w_2 rho_2,
 *   both in the direction the surfaces move (w_2 = w_1 r_b1 / r_b2);
 * - sliding speed v_s = v_1 - v_2, the pinion flank's speed relative to the wheel's: < 0
 *   before P (approach), 0 at P, > 0 after P (recess); in closed form (w_1 + w_2) u;
 * - entraining speed v_e = (v_1 + v_2) / 2, and SR = v_s / v_e = 2 (v_1 - v_2)/(v_1 + v_2);
 * - direction coefficient lambda = sign(v_s) (Eq. 16): the friction force on the pinion
 *   flank is -lambda mu F along the surfaces' motion, so its moment on the pinion, taken
 *   positive in the pinion's sense of rotation, is -lambda mu F H_p and that on the wheel
 *   +lambda mu F H_g. Their power is -mu F |v_s| <= 0 whatever u: friction only dissipates.
 *   (The paper's text says lambda = -1 for the GMBP, whose path lies after P; with its
 *   Eq. (10), I_p theta_p'' = T_p - F R_p - f_p H_p, that sign would make friction drive the
 *   pinion. gearrig keeps the dissipative sign; docs/friction.md.)
 * - friction arms: the friction force lies along the common tangent through the contact,
 *   perpendicular to the line of action, so its arm about O1 is the distance from N1 to
 *   the contact, H_p = rho_1, and about O2 H_g = rho_2; H_p + H_g = N1N2 everywhere.
 * - maximum Hertzian pressure of a line contact in plane strain, both gears of the same
 *   material: p_h = sqrt(w E / (2 pi (1 - nu^2) R)), w the pair's normal load per unit
 *   face width, R = rho_1 rho_2 / (rho_1 + rho_2).
 */
#ifndef GEARRIG_KINEMATICS_H
#define GEARRIG_KINEMATICS_H

#include "gearrig/gearset.h"
#include "gearrig/geometry.h"

/* Speeds and the transmitted load: the input of every contact state. */
typedef struct {
    double pinion_speed_rad_s; /* w_1 > 0, the input speed */
    double wheel_speed_rad_s;  /* w_2 = w_1 r_b1 / r_b2: z1/z2 but for Table 1's rounding
                                  (7e-6 relative for the GMBP), and the ratio that puts
                                  v_s = 0 exactly at the geometry's P */
    double pinion_torque_n_m;  /* T_1 > 0, the input torque */
    double normal_load_n;      /* F_n = T_1 / r_b1, shared among the pairs in contact [N] */
    double tangential_load_n;  /* F_t = T_1 / r'_1, at the operating pitch circle [N] */
} gr_operating_point;

/* From the input torque [N*m] and speed [rpm], both > 0. GR_EINVAL otherwise. */
int gr_kinematics_operating_point_from_torque(const gr_pair_geom *g, double torque_n_m,
                                              double speed_rpm, gr_operating_point *out);

/* From the transmitted power [W] and the input speed [rpm]: T_1 = P / w_1. */
int gr_kinematics_operating_point_from_power(const gr_pair_geom *g, double power_w,
                                             double speed_rpm, gr_operating_point *out);

/* The config's [operating] point (condition_id NULL: Table 3, 200 kW at 5000 rpm in the
 * shipped configs) or its [condition.ID] (Table 8: torque and speed). GR_EINVAL naming the
 * condition when the config has none with that id. */
int gr_kinematics_operating_point_from_gearset(const gr_gearset *gs, const char *condition_id,
                                               gr_operating_point *out);

/* The elastic constants the Hertzian pressure needs (one material for both gears). */
typedef struct {
    double youngs_modulus_pa; /* E > 0 [Pa] */
    double poisson_ratio;     /* 0 <= nu < 0.5 */
    double face_width_m;      /* B > 0 [m] */
} gr_contact_material;

gr_contact_material gr_kinematics_material_of(const gr_gearset *gs);

/* One tooth contact. */
typedef struct {
    double u_m;             /* position, signed from P [m] */
    double radius_pinion_m; /* radius of the contact point on the pinion [m] */
    double radius_wheel_m;
    double curvature_pinion_m;  /* rho_1 = N1P + u [m] */
    double curvature_wheel_m;   /* rho_2 = N1N2 - rho_1 [m] */
    double equivalent_radius_m; /* R = rho_1 rho_2 / (rho_1 + rho_2) [m] */
    double rolling_pinion_m_s;  /* v_1 = w_1 rho_1 [m/s] */
    double rolling_wheel_m_s;   /* v_2 = w_2 rho_2 [m/s] */
    double sliding_m_s;         /* v_s = v_1 - v_2, signed [m/s] */
    double entraining_m_s;      /* v_e = (v_1 + v_2) / 2 [m/s] */
    double slide_roll_ratio;    /* SR = v_s / v_e, signed [-] */
    double normal_load_n;       /* this pair's normal load [N] */
    double load_per_width_n_m;  /* w = normal load / B [N/m] */
    double hertz_pressure_pa;   /* p_h, maximum Hertzian pressure [Pa] */
    double hertz_half_width_m;  /* b = 2 w / (pi p_h), half the contact band [m] */
    int direction;              /* lambda of Eq. (16): sign(v_s), 0 exactly at P */
    double arm_pinion_m;        /* H_p = rho_1, friction arm about O1 [m] */
    double arm_wheel_m;         /* H_g = rho_2, friction arm about O2 [m] */
} gr_contact;

/* The contact of the pair whose contact point is at u_m, carrying normal_load_n (>= 0; the
 * load share of that pair times op->normal_load_n, or a dynamic mesh force). u_m may lie
 * anywhere strictly between N1 and N2, not only on the active path (tests use that).
 * GR_EINVAL for a position at or beyond N1 or N2, a negative or non-finite load. */
int gr_kinematics_contact_at(const gr_pair_geom *g, const gr_operating_point *op,
                             const gr_contact_material *mat, double u_m, double normal_load_n,
                             gr_contact *out);

/* The same but for radius_pinion_m and radius_wheel_m (NaN): no friction model uses them,
 * and their two square roots were 2.6 % of a simulation, at every loaded pair of every
 * right-hand side. Every other field is gr_kinematics_contact_at's to the bit. */
int gr_kinematics_contact_at_no_radii(const gr_pair_geom *g, const gr_operating_point *op,
                                      const gr_contact_material *mat, double u_m,
                                      double normal_load_n, gr_contact *out);

/* Maximum Hertzian pressure of a line contact in plane strain [Pa]; w [N/m], R [m]. */
double gr_kinematics_hertz_line_pressure(double load_per_width_n_m, double equivalent_radius_m,
                                         double youngs_modulus_pa, double poisson_ratio);

/* The friction moments of a contact on each gear, positive in that gear's sense of
 * rotation [N*m], for the friction coefficient mu (its magnitude is used; the direction
 * comes from c->direction): pinion -lambda |mu| F H_p, wheel +lambda |mu| F H_g. */
void gr_kinematics_friction_moments(const gr_contact *c, double mu, double *pinion_n_m,
                                    double *wheel_n_m);

#endif
