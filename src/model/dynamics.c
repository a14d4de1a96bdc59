/* src/model/dynamics.c: the right-hand side of the 6-DOF gear model (Eqs. 9-16), both forms.
 *
 * The equations are in include/gearrig/dynamics.h; their derivation (the frame, the signs of
 * the friction forces and moments, the elimination of the rigid rotation, the dimensionless
 * coefficients) is in docs/dynamics.md. Nothing here integrates: K_m(t) and the load shares
 * come from the tables of mesh.h, friction from the closed-form models of friction.h
 * evaluated at each pair's contact with its share of the dynamic mesh force.
 *
 * Dimensionless form (Eq. 14-15, derived again; the printed Eq. 15 drops terms): with
 * tau = w_n t, a bar for a length over b_c and ' for d/dtau,
 *   x_p'' = -2 z_p W_p x_p' - W_p^2 f(x_p, b_b) + (-F sin a' + f cos a') / r_p
 *   (likewise y_p, x_g, y_g with their signs of Eq. 10)
 *   q''   = F0 - F + (m_e / m_ep) sum f_j rho1_j / r_b1 + (m_e / m_eg) sum f_j rho2_j / r_b2
 *   F     = 2 zeta_m delta' + (K_m / k_mean) f(delta, b)
 * where W_p = w_bearing_p / w_n, z_p the bearing damping ratio (c_b = 2 z_p sqrt(k_b m_p)),
 * r_p = m_p / m_e, forces over k_mean b_c, m_ep = I_p / r_b1^2, and time in e(tau) and in
 * the mesh phase scaled by w_n. Coefficients are computed here from the same parameters
 * but by a separate path, so that the tests comparing the forms compare two derivations.
 */
#include "gearrig/dynamics.h"

#include "gearrig/error.h"
#include "gearrig/units.h"

#include <math.h>
#include <string.h>

double
gr_dynamics_clearance(double x, double b)
{
    return x > b ? x - b : x < -b ? x + b : 0.0;
}

double
gr_dynamics_clearance_smooth(double x, double b, double eps)
{
    if (!(eps > 0.0))
        return gr_dynamics_clearance(x, b);
    double up = x - b, dn = -x - b;
    return 0.5 * (up + sqrt(up * up + eps * eps)) - 0.5 * (dn + sqrt(dn * dn + eps * eps));
}

/* The dead zone the model uses: exact, or smoothed when the config asks (eps in the units
 * of x). */
static double
dead_zone(const gr_dyn_params *p, double x, double b, double eps)
{
    return p->dead_zone_eps_m > 0.0 ? gr_dynamics_clearance_smooth(x, b, eps)
                                    : gr_dynamics_clearance(x, b);
}

void
gr_dynamics_disc_mass_inertia(double density_kg_m3, double r_o_m, double r_i_m, double width_m,
                              double *mass_kg, double *inertia_kg_m2)
{
    double m = density_kg_m3 * GR_PI * (r_o_m * r_o_m - r_i_m * r_i_m) * width_m;
    *mass_kg = m;
    *inertia_kg_m2 = 0.5 * m * (r_o_m * r_o_m + r_i_m * r_i_m);
}

/* One term of Eq. (9), a cos(w t + phi), and its rate. A zero amplitude costs nothing (the
 * usual case for the eccentricities): its terms are exact zeros, which add nothing to the
 * sums, so skipping the sine and cosine leaves the result the same to the bit. */
static void
error_term(double a_m, double w_rad_s, double phase_rad, double t, double *e, double *rate)
{
    if (a_m == 0.0)
        return;
    double arg = w_rad_s * t + phase_rad;
    *e += a_m * cos(arg);
    if (rate)
        *rate -= a_m * w_rad_s * sin(arg);
}

double
gr_dynamics_error(const gr_dyn_params *p, double t, double *rate)
{
    double e = 0.0, r = 0.0;
    error_term(p->e_mesh_m, p->w_mesh_rad_s, 0.0, t, &e, rate ? &r : NULL);
    error_term(p->e_p_m, p->w_p_rad_s, p->phi_p_rad, t, &e, rate ? &r : NULL);
    error_term(p->e_g_m, p->w_g_rad_s, p->phi_g_rad, t, &e, rate ? &r : NULL);
    if (rate)
        *rate = r;
    return e;
}

double
gr_dynamics_mesh_fraction(const gr_dyn_params *p, double t)
{
    double cycles = p->w_mesh_rad_s * t / (2.0 * GR_PI);
    double s = cycles - floor(cycles);
    return s >= 1.0 ? 0.0 : s;
}

static double
mesh_stiffness(const gr_dyn_params *p, double s)
{
    return p->k_const_N_per_m > 0.0 ? p->k_const_N_per_m : gr_mesh_stiffness(p->mesh, s);
}

/* Friction on the pinion along t [N] and the two moment sums sum f_j rho1_j, sum f_j rho2_j
 * [N*m], for the mesh force F at mesh phase s. */
static void
friction_forces_of(const gr_dyn_params *p, double s, double force_n, bool friction, double *f_n,
                   double *m1, double *m2, int *loaded)
{
    *f_n = *m1 = *m2 = 0.0;
    double load = fabs(force_n);
    if (p->k_const_N_per_m > 0.0 || !(load > 0.0)) {
        *loaded = load > 0.0;
        return;
    }
    gr_mesh_state st;
    if (gr_mesh_state_at(p->mesh, s, load, &st) != GR_OK) {
        *loaded = 0;
        return;
    }
    *loaded = st.nloaded;
    if (!p->friction_on || !friction)
        return;
    for (int j = 0; j < st.npairs; j++) {
        if (!st.pair[j].loaded)
            continue;
        double fj_load = st.pair[j].share * force_n; /* signed like F */
        gr_contact c;
        if (gr_kinematics_contact_at_no_radii(&p->geom, &p->op, &p->material, st.pair[j].u_m,
                                              fabs(fj_load), &c)
            != GR_OK)
            continue;
        double mu = gr_friction_mu(p->friction_model, &p->friction, &c); /* lambda |mu| */
        double fj = -mu * fj_load;
        *f_n += fj;
        *m1 += fj * c.arm_pinion_m;
        *m2 += fj * c.arm_wheel_m;
    }
}

static void
friction_forces(const gr_dyn_params *p, double s, double force_n, double *f_n, double *m1,
                double *m2, int *loaded)
{
    friction_forces_of(p, s, force_n, true, f_n, m1, m2, loaded);
}

/* The mesh force of Eq. (12) with the damping rule of the config. */
static double
mesh_force(const gr_dyn_params *p, double k, double delta, double delta_dot)
{
    double elastic = k * dead_zone(p, delta, p->b_mesh_m, p->dead_zone_eps_m);
    bool contact = fabs(delta) > p->b_mesh_m || p->b_mesh_m == 0.0;
    double damping = (!p->damping_contact_only || contact) ? p->c_mesh_N_s_m * delta_dot : 0.0;
    return elastic + damping;
}

/* sin and cos of the working pressure angle, kept from the last call while it stays the
 * same (they were 2 % of a `simulate`, at every right-hand side and output sample): the same
 * calls, so the same values to the bit. One cache per thread. */
static void
pressure_angle_sincos(double alpha_rad, double *sa, double *ca)
{
    static _Thread_local double alpha_c = NAN, sa_c, ca_c;
    if (!(alpha_rad == alpha_c)) {
        sa_c = sin(alpha_rad);
        ca_c = cos(alpha_rad);
        alpha_c = alpha_rad;
    }
    *sa = sa_c;
    *ca = ca_c;
}

static void
evaluate(const gr_dyn_params *p, double t, const double *y, bool friction, gr_dyn_out *o)
{
    double sa, ca;
    pressure_angle_sincos(p->alpha_w_rad, &sa, &ca);
    double edot, e = gr_dynamics_error(p, t, &edot);
    double s = gr_dynamics_mesh_fraction(p, t);
    o->error_m = e;
    o->delta_m = (y[GR_XP] - y[GR_XG]) * sa - (y[GR_YP] - y[GR_YG]) * ca + y[GR_Q] - e;
    o->delta_dot_m_s =
        (y[GR_VXP] - y[GR_VXG]) * sa - (y[GR_VYP] - y[GR_VYG]) * ca + y[GR_VQ] - edot;
    o->mesh_stiffness_N_per_m = mesh_stiffness(p, s);
    double F = mesh_force(p, o->mesh_stiffness_N_per_m, o->delta_m, o->delta_dot_m_s);
    o->mesh_force_n = F;
    /* Inside the backlash the flanks are apart: no pair is loaded and there is no friction,
     * whatever force the paper's always-on damping term still gives. */
    bool contact = p->b_mesh_m == 0.0 || fabs(o->delta_m) > p->b_mesh_m;
    double f, m1, m2;
    friction_forces_of(p, s, contact ? F : 0.0, friction, &f, &m1, &m2, &o->pairs_loaded);
    o->friction_force_n = f;

    const double cb[4] = {p->c_bearing_p_N_s_m, p->c_bearing_p_N_s_m, p->c_bearing_g_N_s_m,
                          p->c_bearing_g_N_s_m};
    for (int i = 0; i < 4; i++)
        o->bearing_force_n[i] =
            p->k_bearing_N_per_m * dead_zone(p, y[i], p->b_bearing_m, p->dead_zone_eps_m)
            + cb[i] * y[GR_VXP + i];
    o->accel_m_s2[0] = (-o->bearing_force_n[0] - F * sa + f * ca) / p->m_p_kg;
    o->accel_m_s2[1] = (-o->bearing_force_n[1] + F * ca + f * sa) / p->m_p_kg;
    o->accel_m_s2[2] = (-o->bearing_force_n[2] + F * sa - f * ca) / p->m_g_kg;
    o->accel_m_s2[3] = (-o->bearing_force_n[3] - F * ca - f * sa) / p->m_g_kg;
    o->accel_m_s2[4] =
        (p->f0_n - F) / p->m_e_kg + p->rb_p_m / p->i_p_kg_m2 * m1 + p->rb_g_m / p->i_g_kg_m2 * m2;
}

void
gr_dynamics_evaluate(const gr_dyn_params *p, double t, const double *y, gr_dyn_out *o)
{
    evaluate(p, t, y, true, o);
}

void
gr_dynamics_evaluate_forces(const gr_dyn_params *p, double t, const double *y, gr_dyn_out *o)
{
    evaluate(p, t, y, false, o);
}

int
gr_dynamics_rhs(double t, const double *y, double *ydot, void *params)
{
    const gr_dyn_params *p = params;
    gr_dyn_out o;
    gr_dynamics_evaluate(p, t, y, &o);
    for (int i = 0; i < 5; i++) {
        ydot[i] = y[5 + i];
        ydot[5 + i] = o.accel_m_s2[i];
    }
    for (int i = 0; i < GR_DYN_NSTATE; i++)
        if (!isfinite(ydot[i]))
            return -1;
    return 0;
}

double
gr_dynamics_wn(const gr_dyn_params *p)
{
    double k = p->k_const_N_per_m > 0.0 ? p->k_const_N_per_m : p->k_mean_N_per_m;
    return sqrt(k / p->m_e_kg);
}

void
gr_dynamics_to_nd(const gr_dyn_params *p, const double *y, double *ybar)
{
    double wn = gr_dynamics_wn(p);
    for (int i = 0; i < 5; i++) {
        ybar[i] = y[i] / GR_DYN_BC_M;
        ybar[5 + i] = y[5 + i] / (GR_DYN_BC_M * wn);
    }
}

void
gr_dynamics_from_nd(const gr_dyn_params *p, const double *ybar, double *y)
{
    double wn = gr_dynamics_wn(p);
    for (int i = 0; i < 5; i++) {
        y[i] = ybar[i] * GR_DYN_BC_M;
        y[5 + i] = ybar[5 + i] * GR_DYN_BC_M * wn;
    }
}

/* The dimensionless coefficients of gr_dynamics_rhs_nd, computed from the parameters they
 * depend on and kept for the next call while those stay the same (6 square roots, 2
 * trigonometric calls and a dozen divisions that were repeated at every right-hand side
 * of a sweep). The key is the parameters themselves, compared exactly, so a caller that changes
 * one (a sweep setting Omega, the damping, a clearance) gets new coefficients, and the
 * formulas are the same ones, so the results are too, to the bit. One cache per thread. */
typedef struct {
    double key[17];
    bool valid;
    double k_mean, wn, sa, ca, r_p, r_g, wb_p, wb_g, zb_p, zb_g, zeta_m, bb, b, F0, mep, meg;
} nd_coefs;

static _Thread_local nd_coefs nd_cache;

static void
nd_coefs_of(const gr_dyn_params *p)
{
    const double key[17] = {p->k_const_N_per_m,
                            p->k_mean_N_per_m,
                            p->m_e_kg,
                            p->alpha_w_rad,
                            p->m_p_kg,
                            p->m_g_kg,
                            p->k_bearing_N_per_m,
                            p->c_bearing_p_N_s_m,
                            p->c_bearing_g_N_s_m,
                            p->c_mesh_N_s_m,
                            p->b_bearing_m,
                            p->b_mesh_m,
                            p->f0_n,
                            p->i_p_kg_m2,
                            p->rb_p_m,
                            p->i_g_kg_m2,
                            p->rb_g_m};
    nd_coefs *C = &nd_cache;
    if (C->valid && memcmp(C->key, key, sizeof key) == 0)
        return;
    memcpy(C->key, key, sizeof key);
    const double bc = GR_DYN_BC_M;
    double k_mean = p->k_const_N_per_m > 0.0 ? p->k_const_N_per_m : p->k_mean_N_per_m;
    double wn = sqrt(k_mean / p->m_e_kg);
    C->k_mean = k_mean;
    C->wn = wn;
    C->sa = sin(p->alpha_w_rad);
    C->ca = cos(p->alpha_w_rad);
    C->r_p = p->m_p_kg / p->m_e_kg;
    C->r_g = p->m_g_kg / p->m_e_kg;
    C->wb_p = sqrt(p->k_bearing_N_per_m / p->m_p_kg) / wn; /* W_p */
    C->wb_g = sqrt(p->k_bearing_N_per_m / p->m_g_kg) / wn;
    C->zb_p = p->c_bearing_p_N_s_m / (2.0 * sqrt(p->k_bearing_N_per_m * p->m_p_kg));
    C->zb_g = p->c_bearing_g_N_s_m / (2.0 * sqrt(p->k_bearing_N_per_m * p->m_g_kg));
    C->zeta_m = p->c_mesh_N_s_m / (2.0 * sqrt(k_mean * p->m_e_kg));
    C->bb = p->b_bearing_m / bc;
    C->b = p->b_mesh_m / bc;
    C->F0 = p->f0_n / (k_mean * bc);
    C->mep = p->i_p_kg_m2 / (p->rb_p_m * p->rb_p_m);
    C->meg = p->i_g_kg_m2 / (p->rb_g_m * p->rb_g_m);
    C->valid = true;
}

int
gr_dynamics_rhs_nd(double tau, const double *yb, double *ybd, void *params)
{
    const gr_dyn_params *p = params;
    const double bc = GR_DYN_BC_M;
    nd_coefs_of(p);
    const nd_coefs *C = &nd_cache;
    double k_mean = C->k_mean, wn = C->wn;
    double t = tau / wn; /* physical time, for the mesh phase and Eq. (9) */
    double sa = C->sa, ca = C->ca;
    double r_p = C->r_p, r_g = C->r_g, wb_p = C->wb_p, wb_g = C->wb_g, zb_p = C->zb_p,
           zb_g = C->zb_g, zeta_m = C->zeta_m, bb = C->bb, b = C->b, F0 = C->F0, mep = C->mep,
           meg = C->meg;

    double edot_dim, ebar = gr_dynamics_error(p, t, &edot_dim) / bc;
    double ebar_dot = edot_dim / (bc * wn);
    double delta = (yb[GR_XP] - yb[GR_XG]) * sa - (yb[GR_YP] - yb[GR_YG]) * ca + yb[GR_Q] - ebar;
    double ddelta =
        (yb[GR_VXP] - yb[GR_VXG]) * sa - (yb[GR_VYP] - yb[GR_VYG]) * ca + yb[GR_VQ] - ebar_dot;
    double s = gr_dynamics_mesh_fraction(p, t);
    double kbar = mesh_stiffness(p, s) / k_mean;
    bool contact = fabs(delta) > b || b == 0.0;
    double eps = p->dead_zone_eps_m / bc;
    double F = kbar * dead_zone(p, delta, b, eps)
               + ((!p->damping_contact_only || contact) ? 2.0 * zeta_m * ddelta : 0.0);
    /* Friction is computed on physical quantities (its models are empirical laws in their
     * own units) and scaled: forces over k_mean b_c, arms over the base radii. */
    double f_n, m1, m2;
    int loaded;
    friction_forces(p, s, contact ? F * k_mean * bc : 0.0, &f_n, &m1, &m2, &loaded);
    double f = f_n / (k_mean * bc);
    double m1bar = m1 / (k_mean * bc * p->rb_p_m), m2bar = m2 / (k_mean * bc * p->rb_g_m);

    for (int i = 0; i < 5; i++)
        ybd[i] = yb[5 + i];
    ybd[GR_VXP] = -2 * zb_p * wb_p * yb[GR_VXP] - wb_p * wb_p * dead_zone(p, yb[GR_XP], bb, eps)
                  + (-F * sa + f * ca) / r_p;
    ybd[GR_VYP] = -2 * zb_p * wb_p * yb[GR_VYP] - wb_p * wb_p * dead_zone(p, yb[GR_YP], bb, eps)
                  + (F * ca + f * sa) / r_p;
    ybd[GR_VXG] = -2 * zb_g * wb_g * yb[GR_VXG] - wb_g * wb_g * dead_zone(p, yb[GR_XG], bb, eps)
                  + (F * sa - f * ca) / r_g;
    ybd[GR_VYG] = -2 * zb_g * wb_g * yb[GR_VYG] - wb_g * wb_g * dead_zone(p, yb[GR_YG], bb, eps)
                  + (-F * ca - f * sa) / r_g;
    ybd[GR_VQ] = F0 - F + p->m_e_kg / mep * m1bar + p->m_e_kg / meg * m2bar;
    for (int i = 0; i < GR_DYN_NSTATE; i++)
        if (!isfinite(ybd[i]))
            return -1;
    return 0;
}

int
gr_dynamics_roots(double t, const double *y, double *g, void *params)
{
    const gr_dyn_params *p = params;
    double sa, ca;
    pressure_angle_sincos(p->alpha_w_rad, &sa, &ca); /* the same values, once per step */
    double e = gr_dynamics_error(p, t, NULL);
    double delta = (y[GR_XP] - y[GR_XG]) * sa - (y[GR_YP] - y[GR_YG]) * ca + y[GR_Q] - e;
    bool mesh = p->b_mesh_m > 0.0, bearing = p->b_bearing_m > 0.0;
    g[0] = mesh ? delta - p->b_mesh_m : 1.0;
    g[1] = mesh ? delta + p->b_mesh_m : 1.0;
    for (int i = 0; i < 4; i++) {
        g[2 + 2 * i] = bearing ? y[i] - p->b_bearing_m : 1.0;
        g[3 + 2 * i] = bearing ? y[i] + p->b_bearing_m : 1.0;
    }
    return 0;
}

void
gr_dynamics_static_state(const gr_dyn_params *p, double *y)
{
    double sa = sin(p->alpha_w_rad), ca = cos(p->alpha_w_rad);
    double F = p->f0_n, k = p->k_bearing_N_per_m, b = p->b_bearing_m;
    memset(y, 0, GR_DYN_NSTATE * sizeof *y);
    /* Each journal rests where its bearing carries the mesh force's component. */
    const double load[4] = {-F * sa, F * ca, F * sa, -F * ca};
    for (int i = 0; i < 4; i++)
        y[i] = load[i] / k + (load[i] > 0 ? b : load[i] < 0 ? -b : 0.0);
    double kmean = p->k_const_N_per_m > 0.0 ? p->k_const_N_per_m : p->k_mean_N_per_m;
    double delta = F / kmean + p->b_mesh_m;
    y[GR_Q] = delta - ((y[GR_XP] - y[GR_XG]) * sa - (y[GR_YP] - y[GR_YG]) * ca)
              + gr_dynamics_error(p, 0.0, NULL);
}

size_t
gr_dynamics_switch_fractions(const gr_dyn_params *p, double *s, size_t max)
{
    const gr_pair_geom *g = &p->geom;
    double pb = g->base_pitch_m;
    double cand[3];
    size_t n = 0;
    cand[n++] = 0.0; /* a pair enters at path_start */
    double leave = (g->path_end_m - g->path_start_m) / pb;
    cand[n++] = leave - floor(leave); /* the oldest pair leaves at path_end */
    if (g->path_start_m < 0.0 && g->path_end_m > 0.0) {
        double cross = -g->path_start_m / pb; /* a pair's contact point passes P */
        cand[n++] = cross - floor(cross);
    }
    size_t out = 0;
    for (size_t i = 0; i < n && out < max; i++) {
        bool dup = false;
        for (size_t j = 0; j < out; j++)
            dup = dup || fabs(s[j] - cand[i]) < 1e-12;
        if (!dup)
            s[out++] = cand[i];
    }
    return out;
}

bool
gr_dynamics_jumps_at_pitch_point(const gr_dyn_params *p)
{
    return p->friction_on && p->k_const_N_per_m <= 0.0 && p->friction_model != GR_FRICTION_EHL;
}

static long
gcd_long(long a, long b)
{
    while (b) {
        long t = a % b;
        a = b;
        b = t;
    }
    return a;
}

double
gr_dynamics_response_period(const gr_dyn_params *p)
{
    double t_mesh = 2.0 * GR_PI / p->w_mesh_rad_s;
    if (p->e_p_m == 0.0 && p->e_g_m == 0.0)
        return t_mesh;
    long z1 = p->teeth_p, z2 = p->teeth_g;
    return t_mesh * (double)(z1 * z2 / gcd_long(z1, z2));
}

int
gr_dynamics_params_from_gearset(const gr_gearset *gs, const char *condition_id, gr_dyn_params *p,
                                gr_mesh **mesh_out)
{
    memset(p, 0, sizeof *p);
    *mesh_out = NULL;
    const gr_dynamics_settings *d = &gs->dynamics;
    const gr_pair_geom *g = &gs->geom;
    int rc = gr_kinematics_operating_point_from_gearset(gs, condition_id, &p->op);
    if (rc != GR_OK)
        return rc;
    if (condition_id) {
        const gr_condition *c = gr_gearset_condition(gs, condition_id);
        p->b_mesh_m = c->backlash_m;
        p->b_bearing_m = c->bearing_clearance_m;
    } else {
        p->b_mesh_m = gs->backlash_m;
        p->b_bearing_m = gs->bearing_clearance_m;
    }
    p->geom = *g;
    p->teeth_p = gs->spec.pinion.teeth;
    p->teeth_g = gs->spec.wheel.teeth;
    p->rb_p_m = g->pinion.base_radius_m;
    p->rb_g_m = g->wheel.base_radius_m;
    p->alpha_w_rad = g->working_pressure_angle_rad;

    /* Masses and inertias: given, or steel discs of the reference circle with the bore of
     * [stiffness] (a solid disc when no bore is given). */
    const double r_ref[2] = {g->pinion.ref_radius_m, g->wheel.ref_radius_m};
    double mass[2], inertia[2];
    for (int i = 0; i < 2; i++) {
        double bore = gs->stiffness.bore_radius_m[i];
        double dm, di;
        gr_dynamics_disc_mass_inertia(gs->density_kg_m3, r_ref[i], isnan(bore) ? 0.0 : bore,
                                      gs->spec.face_width_m, &dm, &di);
        mass[i] = isnan(d->mass_kg[i]) ? dm : d->mass_kg[i];
        inertia[i] = isnan(d->inertia_kg_m2[i]) ? di : d->inertia_kg_m2[i];
    }
    p->m_p_kg = mass[0];
    p->m_g_kg = mass[1];
    p->i_p_kg_m2 = inertia[0];
    p->i_g_kg_m2 = inertia[1];
    p->m_e_kg = 1.0 / (p->rb_p_m * p->rb_p_m / p->i_p_kg_m2 + p->rb_g_m * p->rb_g_m / p->i_g_kg_m2);

    p->k_bearing_N_per_m = d->bearing_stiffness_N_per_m;
    p->c_bearing_p_N_s_m =
        2.0 * d->bearing_damping_ratio * sqrt(d->bearing_stiffness_N_per_m * p->m_p_kg);
    p->c_bearing_g_N_s_m =
        2.0 * d->bearing_damping_ratio * sqrt(d->bearing_stiffness_N_per_m * p->m_g_kg);
    p->damping_contact_only = d->mesh_damping_in_contact_only;
    p->dead_zone_eps_m = d->dead_zone_eps_m;
    p->friction_on = d->friction_on;
    p->e_mesh_m = d->static_error_m;
    p->e_p_m = d->eccentricity_m[0];
    p->e_g_m = d->eccentricity_m[1];
    p->phi_p_rad = d->eccentricity_phase_rad[0];
    p->phi_g_rad = d->eccentricity_phase_rad[1];

    p->torque_p_n_m = p->op.pinion_torque_n_m;
    p->f0_n = p->torque_p_n_m / p->rb_p_m;
    p->w_p_rad_s = p->op.pinion_speed_rad_s;
    p->w_g_rad_s = p->op.wheel_speed_rad_s;
    p->w_mesh_rad_s = p->w_p_rad_s * p->teeth_p;
    p->material = gr_kinematics_material_of(gs);

    rc = gr_friction_model_parse(gs->friction_model, &p->friction_model);
    if (rc == GR_OK)
        rc = gr_friction_params_from_gearset(gs, &p->op, &p->friction);
    if (rc != GR_OK)
        return rc;

    gr_mesh *mesh = gr_mesh_create(gs);
    if (!mesh)
        return GR_EINVAL;
    p->mesh = mesh;
    p->k_mean_N_per_m = gr_mesh_get_table(mesh)->mean_N_per_m;
    p->c_mesh_N_s_m = 2.0 * gs->damping_ratio * sqrt(p->k_mean_N_per_m * p->m_e_kg);
    *mesh_out = mesh;
    return GR_OK;
}
