/* include/gearrig/dynamics.h: the 6-DOF lateral-torsional model of a spur pair (Eqs. 9-16).
 *
 * Pinion and wheel each move in x, y on their bearings and rotate (Fig. 3). The rigid-body
 * rotation is eliminated (the paper does so before Eq. 15): the torsional coordinate is
 * q = r_b1 theta_p + r_b2 theta_g, the vibratory part of the relative rotation along the
 * line of action, so the state has 10 values,
 *     y = [x_p, y_p, x_g, y_g, q, x_p', y_p', x_g', y_g', q']            [m, m/s]
 * Frame: n = (sin a', -cos a') is the line of action in the direction the contact travels,
 * t = (cos a', sin a') the common tangent, a' the working pressure angle; theta_p and
 * theta_g are both positive counter-clockwise, the wheel turning the negative way.
 *   delta = (x_p - x_g) sin a' - (y_p - y_g) cos a' + q - e(t)              (Eq. 11)
 *   e(t)  = e cos(w_m t) + e_p cos(w_p t + phi_p) + e_g cos(w_g t + phi_g)    (Eq. 9)
 *   F     = c_m delta' + K_m(t) f(delta, b)                                   (Eq. 12, 13)
 *   F_j   = share_j F, f_j = -lambda_j mu_j F_j on the pinion along t         (Eq. 16)
 *   m_p x_p'' + c_b x_p' + k_b f(x_p, b_b) = -F sin a' + f cos a'           (Eq. 10)
 *   m_p y_p'' + c_b y_p' + k_b f(y_p, b_b) =  F cos a' + f sin a'
 *   m_g x_g'' + c_b x_g' + k_b f(x_g, b_b) =  F sin a' - f cos a'
 *   m_g y_g'' + c_b y_g' + k_b f(y_g, b_b) = -F cos a' - f sin a'
 *   q'' = (F0 - F) / m_e + (r_b1 / I_p) sum f_j H_pj + (r_b2 / I_g) sum f_j H_gj
 * with f = sum_j f_j, F0 = T_p / r_b1, 1/m_e = r_b1^2 / I_p + r_b2^2 / I_g, the load torque
 * in balance T_g = T_p r_b2 / r_b1, and the friction arms H_p = rho_1, H_g = rho_2
 * (kinematics.h). lambda_j = sign of pair j's sliding speed, so that friction always
 * dissipates (docs/dynamics.md derives the signs; the printed Eq. 16-17 are garbled).
 *
 * The dimensionless form of Eqs. (14)-(15): tau = w_n t, w_n = sqrt(k_mean / m_e),
 * x = x_bar b_c, b_c = 1e-5 m, Omega = w_m / w_n; gr_dynamics_rhs_nd() integrates it with its own
 * coefficients (docs/dynamics.md), and the tests check that both forms agree.
 */
#ifndef GEARRIG_DYNAMICS_H
#define GEARRIG_DYNAMICS_H

#include "gearrig/friction.h"
#include "gearrig/gearset.h"
#include "gearrig/kinematics.h"
#include "gearrig/mesh.h"

#include <stdbool.h>
#include <stddef.h>

#define GR_DYN_NSTATE 10
#define GR_DYN_NROOTS 10
#define GR_DYN_BC_M 1e-5 /* b_c of Eq. (14), the length scale [m] */

/* Indices into the state. */
enum { GR_XP, GR_YP, GR_XG, GR_YG, GR_Q, GR_VXP, GR_VYP, GR_VXG, GR_VYG, GR_VQ };

typedef struct {
    double m_p_kg, m_g_kg;       /* masses */
    double i_p_kg_m2, i_g_kg_m2; /* polar moments of inertia */
    double rb_p_m, rb_g_m;       /* base radii */
    double alpha_w_rad;          /* working pressure angle a' */
    double m_e_kg;               /* equivalent mass of the torsional mode */
    double k_bearing_N_per_m;    /* k_b, each bearing, x and y */
    double c_bearing_p_N_s_m;    /* c_b of the pinion's bearing directions */
    double c_bearing_g_N_s_m;
    double b_bearing_m;            /* bearing clearance of Eq. (13) */
    double b_mesh_m;               /* backlash b of Eq. (13), the half gap */
    double k_mean_N_per_m;         /* mean mesh stiffness over a period */
    double c_mesh_N_s_m;           /* c_m = 2 zeta sqrt(k_mean m_e) */
    double k_const_N_per_m;        /* > 0: a constant K_m instead of the mesh (tests) */
    bool damping_contact_only;     /* c_m acts only while |delta| > b */
    double dead_zone_eps_m;        /* > 0: smoothed dead zones of this width (comparison) */
    double torque_p_n_m;           /* input torque T_p */
    double f0_n;                   /* F0 = T_p / r_b1 */
    double w_p_rad_s, w_g_rad_s;   /* shaft speeds */
    double w_mesh_rad_s;           /* 2 pi f_mesh, f_mesh = z1 n1 / 60 */
    double e_mesh_m, e_p_m, e_g_m; /* Eq. (9) amplitudes */
    double phi_p_rad, phi_g_rad;
    bool friction_on;
    gr_friction_model friction_model;
    gr_friction_params friction;
    gr_operating_point op;
    gr_contact_material material;
    gr_pair_geom geom;
    const gr_mesh *mesh; /* K_m(t) and the load share; NULL with k_const */
    int teeth_p, teeth_g;
} gr_dyn_params;

/* Quantities derived from a state (for outputs and tests). */
typedef struct {
    double delta_m; /* dynamic transmission error of Eq. (11) */
    double delta_dot_m_s;
    double mesh_stiffness_N_per_m; /* K_m at t */
    double mesh_force_n;           /* F of Eq. (12) */
    double friction_force_n;       /* f = sum f_j, on the pinion along t */
    double bearing_force_n[4];     /* k_b f(.) + c_b (.)' of x_p, y_p, x_g, y_g */
    double accel_m_s2[5];          /* x_p'', y_p'', x_g'', y_g'', q'' */
    double error_m;                /* e(t) of Eq. (9) */
    int pairs_loaded;              /* pairs carrying load, 0 when separated */
} gr_dyn_out;

/* The model of a loaded config under one of its conditions ("1", "2"), or under its
 * [operating] point when condition_id is NULL: torque and speed, backlash and bearing
 * clearance from there; masses, bearings, errors, damping, friction from [dynamics]. The
 * mesh (stiffness table, load share) is built and owned by *mesh_out, which the caller
 * frees with gr_mesh_destroy() after the params are no longer used. */
int gr_dynamics_params_from_gearset(const gr_gearset *gs, const char *condition_id,
                                    gr_dyn_params *out, gr_mesh **mesh_out);

/* Mass and polar inertia of a steel disc of outer radius r_o, bore radius r_i and width b. */
void gr_dynamics_disc_mass_inertia(double density_kg_m3, double r_o_m, double r_i_m, double width_m,
                                   double *mass_kg, double *inertia_kg_m2);

/* The clearance function of Eq. (13): x - b above b, x + b below -b, 0 between. */
double gr_dynamics_clearance(double x, double b);

/* A smoothed dead zone, for comparison only ([dynamics] dead_zone = smooth): each corner
 * rounded over a width eps, (u + sqrt(u^2 + eps^2)) / 2 with u = x - b (and its mirror
 * below -b), which differs from gr_dynamics_clearance by at most eps / 2 (at the corners) and has a
 * continuous slope. eps = 0 gives gr_dynamics_clearance exactly. */
double gr_dynamics_clearance_smooth(double x, double b, double eps);

/* Eq. (9) and its time derivative. */
double gr_dynamics_error(const gr_dyn_params *p, double t_s, double *rate_m_s);

/* Position in the mesh period at time t, in [0, 1): 0 where a pair enters contact. */
double gr_dynamics_mesh_fraction(const gr_dyn_params *p, double t_s);

/* The right-hand sides, gr_ode_rhs_fn-compatible (user = const gr_dyn_params *). */
int gr_dynamics_rhs(double t_s, const double *y, double *ydot, void *params);
int gr_dynamics_rhs_nd(double tau, const double *ybar, double *ybar_dot, void *params);

/* Scale a dimensional state to the dimensionless one and back (tau = w_n t). */
double gr_dynamics_wn(const gr_dyn_params *p);
void gr_dynamics_to_nd(const gr_dyn_params *p, const double *y, double *ybar);
void gr_dynamics_from_nd(const gr_dyn_params *p, const double *ybar, double *y);

/* Root functions at the clearance boundaries: delta -+ b, and each bearing coordinate -+
 * b_b (GR_DYN_NROOTS values; boundaries of a zero clearance are not watched: their value is
 * held at 1). */
int gr_dynamics_roots(double t_s, const double *y, double *g, void *params);

/* Everything derived from (t, y). */
void gr_dynamics_evaluate(const gr_dyn_params *p, double t_s, const double *y, gr_dyn_out *out);

/* The same without tooth friction: friction_force_n is 0 and the accelerations leave it
 * out; delta, the mesh force, the bearing forces and pairs_loaded are gr_dynamics_evaluate's to
 * the bit. What a simulation keeps of every fine sample, at a third of the cost. */
void gr_dynamics_evaluate_forces(const gr_dyn_params *p, double t_s, const double *y,
                                 gr_dyn_out *out);

/* The static equilibrium under F0 at t = 0 with the mean stiffness: a good start. */
void gr_dynamics_static_state(const gr_dyn_params *p, double *y);

/* The phases s in [0, 1) at which K_m or a friction sign switches (pairs entering or
 * leaving, a pair crossing the pitch point); returns how many (at most max). */
size_t gr_dynamics_switch_fractions(const gr_dyn_params *p, double *s, size_t max);

/* Whether the right-hand side jumps where a pair's contact passes the pitch point P: only
 * through the friction force -lambda mu F_j, whose sign lambda flips there. With friction off,
 * or with the EHL law (Xu's mu carries |SR|^b3, b3 = 1.036, so mu F_j goes to 0 at P from both
 * sides, continuous with its first derivative), nothing jumps; with Coulomb, Buckingham
 * (0.05 at zero sliding) and Benedict & Kelly (floored) it does. A caller that restarts its
 * integrator at switches need not restart at P when this is false. */
bool gr_dynamics_jumps_at_pitch_point(const gr_dyn_params *p);

/* The period of the steady response [s]: the mesh period, or with eccentricities the
 * hunting period z2 / gcd(z1, z2) pinion revolutions, after which every excitation repeats. */
double gr_dynamics_response_period(const gr_dyn_params *p);

#endif
