/* src/model/friction.c: the friction coefficient of a tooth contact, Eqs. (3)-(8) and (16).
 *
 * Four models, each in its authors' units (friction.h gives the formulas and the units):
 * Coulomb with the ISO/TR 13989-2 mu_0 of Eq. (4), Buckingham's Eq. (5), Benedict & Kelly's
 * Eq. (6) bounded where its logarithm diverges, and the EHL regression of Xu, Kahraman,
 * Anderson & Maddock (2007), Eqs. (7)-(8) with Table 2. gr_friction_mu() converts the SI
 * contact state into each model's units in one place and signs the result by the sliding
 * direction (lambda of Eq. 16). Why each unit and bound is what it is: docs/friction.md.
 */
#include "gearrig/friction.h"

#include "gearrig/error.h"
#include "gearrig/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const model_names[GR_FRICTION_NMODELS] = {
    "coulomb",
    "buckingham",
    "benedict_kelly",
    "ehl",
};

/* Table 2 of the paper, as Xu et al. (2007) give them to six decimals (the paper rounds to
 * four); b1 .. b9. */
const double gr_xu_coefficients[9] = {
    -8.916465, 1.03303, 1.036077, -0.354068, 2.812084, -0.100601, 0.752755, -0.390958, 0.620305,
};

const char *
gr_friction_model_name(gr_friction_model m)
{
    return (unsigned)m < GR_FRICTION_NMODELS ? model_names[m] : "?";
}

int
gr_friction_model_parse(const char *name, gr_friction_model *out)
{
    for (int i = 0; i < GR_FRICTION_NMODELS; i++)
        if (name && strcmp(name, model_names[i]) == 0) {
            *out = (gr_friction_model)i;
            return GR_OK;
        }
    return gr_error(GR_EINVAL,
                    "unknown friction model (coulomb, buckingham, benedict_kelly "
                    "or ehl): '%s'",
                    name ? name : "(null)");
}

/* ---- the models, authors' units ---- */

double
gr_friction_coulomb_authors(double w_t_n_per_mm, double ra_um, double eta_mpa_s, double v_sum_m_s,
                            double rho_red_mm)
{
    return 0.12 * pow(w_t_n_per_mm * ra_um / (eta_mpa_s * v_sum_m_s * rho_red_mm), 0.25);
}

double
gr_friction_buckingham_authors(double v_s_in_s)
{
    double v = fabs(v_s_in_s);
    return 0.05 * exp(-0.125 * v) + 0.002 * sqrt(v);
}

double
gr_friction_benedict_kelly_authors(double w_lbf_per_in, double eta_cp, double v_s_in_s,
                                   double v_r_in_s, double s_uin)
{
    return 0.0127 * (50.0 / (50.0 - s_uin))
           * log10(3.17e8 * w_lbf_per_in / (eta_cp * fabs(v_s_in_s) * v_r_in_s * v_r_in_s));
}

double
gr_friction_xu_authors(double p_h_gpa, double sr, double eta_mpa_s, double v_e_m_s, double r_m,
                       double s_um)
{
    const double *b = gr_xu_coefficients;
    /* The factors of the viscosity and the roughness, kept from the last call while those
     * stay the same (the dynamics calls this for every loaded pair at every right-hand
     * side, with one lubricant and one surface): the same values, so the same result to
     * the bit, for a third fewer transcendental calls. One cache per thread. */
    static _Thread_local double eta_c = NAN, log10_eta_c, pow_eta_c, s_c = NAN, exp_s_c;
    if (!(eta_mpa_s == eta_c)) {
        eta_c = eta_mpa_s;
        log10_eta_c = log10(eta_mpa_s);
        pow_eta_c = pow(eta_mpa_s, b[6]);
    }
    if (!(s_um == s_c)) {
        s_c = s_um;
        exp_s_c = exp(s_um);
    }
    /* The factors of the contact's position (SR, V_e and R depend on where the contact is,
     * not on its load), kept for the last few positions: the corrector evaluates the
     * right-hand side two or three times at the same time, so at the same positions (one
     * a loaded pair), and three of Xu's four powers come back unchanged. Same calls, same
     * values. One cache per thread. */
    enum { NPOS = 4 };
    static _Thread_local struct {
        double sr, v_e, r, pow_sr, pow_ve, pow_r;
    } pos[NPOS];
    static _Thread_local unsigned pos_next, pos_used;
    unsigned k = 0;
    while (k < pos_used && !(pos[k].sr == sr && pos[k].v_e == v_e_m_s && pos[k].r == r_m))
        k++;
    if (k == pos_used) {
        k = pos_next;
        pos_next = (pos_next + 1) % NPOS;
        pos_used += pos_used < NPOS;
        pos[k].sr = sr;
        pos[k].v_e = v_e_m_s;
        pos[k].r = r_m;
        pos[k].pow_sr = pow(fabs(sr), b[2]);
        pos[k].pow_ve = pow(v_e_m_s, b[5]);
        pos[k].pow_r = pow(r_m, b[7]);
    }
    double x = fabs(sr) * p_h_gpa * log10_eta_c;
    double f = b[0] + b[3] * x + b[4] * exp(-x) + b[8] * exp_s_c;
    return exp(f) * pow(p_h_gpa, b[1]) * pos[k].pow_sr * pos[k].pow_ve * pow_eta_c * pos[k].pow_r;
}

/* ---- SI boundary ---- */

int
gr_friction_coulomb_mu0(const gr_pair_geom *g, const gr_operating_point *op,
                        const gr_contact_material *mat, double viscosity_pa_s, double ra_m,
                        double *mu0)
{
    gr_contact p;
    /* The load only sets the pressure, which Eq. (4) does not use: any value will do. */
    int rc = gr_kinematics_contact_at(g, op, mat, 0.0, op->normal_load_n, &p);
    if (rc != GR_OK)
        return rc;
    double w_t_n_per_mm = op->tangential_load_n / gr_m_to_mm(mat->face_width_m);
    double v_sum = p.rolling_pinion_m_s + p.rolling_wheel_m_s;
    *mu0 =
        gr_friction_coulomb_authors(w_t_n_per_mm, gr_m_to_um(ra_m), gr_pa_s_to_cp(viscosity_pa_s),
                                    v_sum, gr_m_to_mm(p.equivalent_radius_m));
    return GR_OK;
}

int
gr_friction_params_from_gearset(const gr_gearset *gs, const gr_operating_point *op,
                                gr_friction_params *out)
{
    int rc = gr_friction_model_parse(gs->friction_model, &out->model);
    if (rc != GR_OK)
        return gr_error_prefix(rc, "%s [friction] model", gs->name);
    out->viscosity_pa_s = gs->viscosity_pa_s;
    out->roughness_rms_m = gs->roughness_rms_m;
    out->bk_min_sliding_m_s = gs->friction_bk_min_sliding_m_s;
    if (!(out->bk_min_sliding_m_s > 0.0))
        return gr_error(GR_EINVAL,
                        "%s: the Benedict & Kelly sliding floor must be > 0 [m/s]: "
                        "'%g'",
                        gs->name, out->bk_min_sliding_m_s);
    gr_contact_material mat = gr_kinematics_material_of(gs);
    return gr_friction_coulomb_mu0(&gs->geom, op, &mat, gs->viscosity_pa_s, gs->roughness_rms_m,
                                   &out->coulomb_mu0);
}

/* |mu| of model m at c; the sign is put on by the caller. */
static double
magnitude(gr_friction_model m, const gr_friction_params *p, const gr_contact *c)
{
    double eta_cp = gr_pa_s_to_cp(p->viscosity_pa_s);
    switch (m) {
    case GR_FRICTION_COULOMB: return p->coulomb_mu0;
    case GR_FRICTION_BUCKINGHAM:
        return gr_friction_buckingham_authors(gr_m_s_to_in_s(fabs(c->sliding_m_s)));
    case GR_FRICTION_BENEDICT_KELLY: {
        if (!(c->load_per_width_n_m > 0.0))
            return 0.0; /* an unloaded pair carries no friction (log10 of 0 is -inf) */
        double v_s = fmax(fabs(c->sliding_m_s), p->bk_min_sliding_m_s);
        double mu = gr_friction_benedict_kelly_authors(
            gr_n_per_m_to_lbf_per_in(c->load_per_width_n_m), eta_cp, gr_m_s_to_in_s(v_s),
            gr_m_s_to_in_s(c->rolling_pinion_m_s + c->rolling_wheel_m_s),
            gr_m_to_uin(p->roughness_rms_m));
        return fmax(mu, 0.0);
    }
    case GR_FRICTION_EHL:
        if (!(c->hertz_pressure_pa > 0.0))
            return 0.0; /* P_h^b2 -> 0 with the load */
        return gr_friction_xu_authors(c->hertz_pressure_pa * 1e-9, c->slide_roll_ratio, eta_cp,
                                      c->entraining_m_s, c->equivalent_radius_m,
                                      gr_m_to_um(p->roughness_rms_m));
    }
    return NAN;
}

double
gr_friction_mu(gr_friction_model m, const gr_friction_params *p, const gr_contact *c)
{
    if (c->direction == 0)
        return 0.0;
    return c->direction * magnitude(m, p, c);
}

double
gr_friction_mu_magnitude(gr_friction_model m, const gr_friction_params *p, const gr_contact *c)
{
    return magnitude(m, p, c);
}

/* ---- along the path ---- */

void
gr_friction_profile_destroy(gr_friction_profile *fp)
{
    if (!fp)
        return;
    free(fp->contact);
    free(fp->load_share);
    for (int m = 0; m < GR_FRICTION_NMODELS; m++)
        free(fp->mu[m]);
    free(fp);
}

static gr_friction_profile *
profile_alloc(size_t n)
{
    gr_friction_profile *fp = calloc(1, sizeof *fp);
    if (!fp)
        return NULL;
    fp->n = n;
    fp->contact = calloc(n, sizeof *fp->contact);
    fp->load_share = calloc(n, sizeof *fp->load_share);
    bool ok = fp->contact && fp->load_share;
    for (int m = 0; m < GR_FRICTION_NMODELS; m++)
        ok = (fp->mu[m] = calloc(n, sizeof *fp->mu[m])) != NULL && ok;
    if (!ok) {
        gr_friction_profile_destroy(fp);
        return NULL;
    }
    return fp;
}

gr_friction_profile *
gr_friction_profile_from_loads(const gr_pair_geom *g, const gr_operating_point *op,
                               const gr_contact_material *mat, const gr_friction_params *p,
                               const double *u_m, const double *load_n, size_t n)
{
    if (n < 2) {
        gr_error(GR_EINVAL, "a friction profile needs at least 2 positions: '%zu'", n);
        return NULL;
    }
    gr_friction_profile *fp = profile_alloc(n);
    if (!fp) {
        gr_error(GR_ENOMEM, "out of memory for a friction profile of %zu positions: '%zu'", n, n);
        return NULL;
    }
    bool neg = false, pos = false;
    for (size_t i = 0; i < n; i++) {
        gr_contact *c = &fp->contact[i];
        if (gr_kinematics_contact_at(g, op, mat, u_m[i], load_n[i], c) != GR_OK) {
            gr_error_prefix(GR_EINVAL, "position %zu of the friction profile", i);
            gr_friction_profile_destroy(fp);
            return NULL;
        }
        fp->load_share[i] = load_n[i] / op->normal_load_n;
        neg = neg || c->direction < 0;
        pos = pos || c->direction > 0;
        for (int m = 0; m < GR_FRICTION_NMODELS; m++) {
            fp->mu[m][i] = gr_friction_mu((gr_friction_model)m, p, c);
            double a = gr_friction_mu_magnitude((gr_friction_model)m, p, c);
            fp->max_abs_mu[m] = fmax(fp->max_abs_mu[m], a);
            /* The trapezoid rule on |mu| over u; at P the magnitude is the limit, so one
             * sample landing exactly on P does not pull a mean down. */
            if (i > 0) {
                double a0 = gr_friction_mu_magnitude((gr_friction_model)m, p, &fp->contact[i - 1]);
                fp->mean_abs_mu[m] += 0.5 * (a + a0) * (u_m[i] - u_m[i - 1]);
            }
        }
    }
    double len = u_m[n - 1] - u_m[0];
    for (int m = 0; m < GR_FRICTION_NMODELS; m++)
        fp->mean_abs_mu[m] = len != 0.0 ? fp->mean_abs_mu[m] / len : fp->max_abs_mu[m];
    fp->reverses = neg && pos;
    return fp;
}

int
gr_friction_load_share_at(const gr_mesh *mesh, const gr_pair_geom *g, double u_m, double load_n,
                          double *share)
{
    double t = (u_m - g->path_start_m) / g->base_pitch_m;
    double j = floor(t);
    gr_mesh_state st;
    int rc = gr_mesh_state_at(mesh, t - j, load_n, &st);
    if (rc != GR_OK)
        return rc;
    /* The pair nearest u: pair[j] itself, unless rounding at a zone's edge moved it. */
    int best = -1;
    double best_d = INFINITY;
    for (int k = 0; k < st.npairs; k++) {
        double d = fabs(st.pair[k].u_m - u_m);
        if (d < best_d) {
            best_d = d;
            best = k;
        }
    }
    /* 1e-9 of a base pitch: rounding only; further means u is not on the path. */
    if (best < 0 || best_d > 1e-9 * g->base_pitch_m)
        return gr_error(GR_EINVAL, "no pair is in contact at %.6g mm from P: '%.6g'",
                        gr_m_to_mm(u_m), gr_m_to_mm(u_m));
    *share = st.pair[best].share;
    return GR_OK;
}

gr_friction_profile *
gr_friction_profile_create(const gr_gearset *gs, const gr_operating_point *op,
                           const gr_friction_params *p, const gr_mesh *mesh, size_t n)
{
    const gr_pair_geom *g = &gs->geom;
    if (n < 2) {
        gr_error(GR_EINVAL, "a friction profile needs at least 2 positions: '%zu'", n);
        return NULL;
    }
    double *u = calloc(n, sizeof *u), *load = calloc(n, sizeof *load);
    gr_friction_profile *fp = NULL;
    if (!u || !load) {
        gr_error(GR_ENOMEM, "out of memory for a friction profile of %zu positions: '%zu'", n, n);
        goto out;
    }
    for (size_t i = 0; i < n; i++) {
        /* The last position is path_end itself, not a rounded sum. */
        u[i] = i + 1 == n ? g->path_end_m
                          : g->path_start_m
                                + (g->path_end_m - g->path_start_m) * (double)i / (double)(n - 1);
        double share;
        if (gr_friction_load_share_at(mesh, g, u[i], op->normal_load_n, &share) != GR_OK) {
            gr_error_prefix(GR_EINVAL, "%s", gs->name);
            goto out;
        }
        load[i] = share * op->normal_load_n;
    }
    gr_contact_material mat = gr_kinematics_material_of(gs);
    fp = gr_friction_profile_from_loads(g, op, &mat, p, u, load, n);
out:
    free(u);
    free(load);
    return fp;
}
