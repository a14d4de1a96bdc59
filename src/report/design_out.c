/* src/report/design_out.c: the search of `gearrig design`, its fronts and its outputs.
 *
 * The search itself is design.h's; this file keeps its record: at every grid point the
 * candidate is evaluated again (gr_design_evaluate) to count, per condition, the failures
 * and the closest miss, and to keep the feasible points, from which the two Pareto fronts
 * are drawn. Then the text, the JSON, the gear config of the best design and the figure.
 */
#include "gearrig/design_out.h"

#include "gearrig/alloc.h"
#include "gearrig/config.h"
#include "gearrig/error.h"
#include "gearrig/gearset.h"
#include "gearrig/json.h"
#include "gearrig/outfile.h"
#include "gearrig/plot.h"
#include "gearrig/units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const cond_name[5] = {"a) lambda", "b) contact ratio", "c) tip thickness",
                                         "d) no interference", "e) strength (ISO 6336)"};
static const char *const cond_unit[5] = {"base pitches", "", "module", "mm", "S / S_min"};
static const char *const var_name[GR_DESIGN_NVAR] = {"m1_mm", "alpha1_deg",    "alpha2_deg",
                                                     "x1",    "addendum_coef", "clearance_coef"};

const char *
gr_design_out_unit(int k)
{
    return k >= 0 && k < 5 ? cond_unit[k] : "";
}

/* ---- the search ---- */

typedef struct {
    gr_design_out_result *r;
    gr_design_spec spec;      /* the result's, with the tooth pair being searched */
    gr_design_out_point *pts; /* the feasible grid points */
    size_t npts, cap;
    int oom;
} search;

static double
evaluate(const double *x, void *ctx, double *violation)
{
    search *s = ctx;
    gr_design_candidate c;
    gr_design_evaluate(&s->spec, x, &c);
    *violation = c.violation;
    return c.valid ? c.mass_kg : 1e6;
}

static void
visit(const double *x, double f, double violation, void *ctx)
{
    search *s = ctx;
    gr_design_out_result *r = s->r;
    (void)f;
    (void)violation;
    gr_design_candidate c;
    gr_design_evaluate(&s->spec, x, &c);
    if (!c.valid) {
        r->invalid++;
        snprintf(r->invalid_reason, sizeof r->invalid_reason, "%s", c.reason);
        return;
    }
    for (int k = 0; k < 5; k++)
        if (c.margin[k] < 0.0) {
            r->fail[k]++;
            r->closest[k] = fmin(r->closest[k], -c.margin[k]);
        }
    if (!c.feasible)
        return;
    if (s->npts == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 256;
        gr_design_out_point *p = gr_realloc(s->pts, cap * sizeof *p);
        if (!p) {
            s->oom = 1;
            return;
        }
        s->pts = p;
        s->cap = cap;
    }
    gr_design_out_point *p = &s->pts[s->npts++];
    p->teeth[0] = s->spec.teeth[0];
    p->teeth[1] = s->spec.teeth[1];
    p->mass_kg = c.mass_kg;
    p->lambda = c.lambda;
    p->contact_ratio = c.contact_ratio;
    memcpy(p->x, x, sizeof p->x);
}

static double
value_of(const gr_design_out_point *p, int which)
{
    return which ? p->contact_ratio : p->lambda;
}

/* By mass; ties: the best value of `which` first. */
static int
by_mass(const gr_design_out_point *p, const gr_design_out_point *q, int which)
{
    if (p->mass_kg != q->mass_kg)
        return p->mass_kg < q->mass_kg ? -1 : 1;
    double d = value_of(q, which) - value_of(p, which);
    return d < 0 ? -1 : d > 0;
}
static int
by_mass_lambda(const void *a, const void *b)
{
    return by_mass(a, b, 0);
}
static int
by_mass_eps(const void *a, const void *b)
{
    return by_mass(a, b, 1);
}

/* The Pareto front of mass (less is better) against `which` (more is better): sorted by
 * mass, a point is on it when it beats every lighter point by more than rounding (1e-9). */
static size_t
front(gr_design_out_point *p, size_t n, int which, gr_design_out_point *out)
{
    if (n == 0) /* no feasible point: p may be NULL, which qsort may not be given */
        return 0;
    qsort(p, n, sizeof *p, which ? by_mass_eps : by_mass_lambda);
    size_t k = 0;
    double best = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double v = value_of(&p[i], which);
        if (k == 0 || v > best + 1e-9 * fmax(1.0, fabs(best))) {
            out[k++] = p[i];
            best = v;
        }
    }
    return k;
}

int
gr_design_out_run(const gr_design_spec *spec, const char *path, gr_design_out_result *r)
{
    memset(r, 0, sizeof *r);
    r->spec = spec;
    r->spec_path = path;
    for (int k = 0; k < 2; k++)
        r->front_dmass_kg[k] = r->front_dvalue[k] = NAN;
    for (int k = 0; k < 5; k++)
        r->closest[k] = INFINITY;
    if (spec->npairs < 1)
        return gr_error(GR_EINVAL, "the spec admits no tooth pair: '%s'", path);
    search *s = gr_calloc(1, sizeof *s);
    if (!s || !(r->pair = gr_calloc(spec->npairs, sizeof *r->pair))) {
        free(s);
        return gr_error(GR_ENOMEM, "out of memory: '%s'", path);
    }
    s->r = r;
    s->spec = *spec;
    r->npairs = spec->npairs;
    int rc = GR_OK;
    size_t evaluated = 0, feasible = 0;
    /* Each admissible pair is a search of its own; the best is the lightest of their best. */
    for (size_t i = 0; i < spec->npairs && rc == GR_OK; i++) {
        gr_design_out_pair *pr = &r->pair[i];
        s->spec.teeth[0] = pr->teeth[0] = spec->pairs[i][0];
        s->spec.teeth[1] = pr->teeth[1] = spec->pairs[i][1];
        rc = gr_design_minimize(&spec->box, evaluate, s, visit, s, &pr->opt);
        evaluated += pr->opt.evaluated;
        feasible += pr->opt.feasible;
        if (rc == GR_OK && pr->opt.found
            && (!r->pair[r->best_pair].opt.found || pr->opt.f < r->pair[r->best_pair].opt.f))
            r->best_pair = i;
    }
    r->opt = r->pair[r->best_pair].opt;
    r->opt.evaluated = evaluated;
    r->opt.feasible = feasible;
    if (rc == GR_OK && s->oom)
        rc = gr_error(GR_ENOMEM, "out of memory for the feasible designs: '%s'", path);
    for (int w = 0; w < 2 && rc == GR_OK; w++)
        if (!(r->front[w] = gr_calloc(s->npts + 1, sizeof *r->front[w])))
            rc = gr_error(GR_ENOMEM, "out of memory: '%s'", "design");
    for (int w = 0; w < 2 && rc == GR_OK; w++)
        r->nfront[w] = front(s->pts, s->npts, w, r->front[w]);
    free(s->pts);
    if (rc == GR_OK && r->opt.found) {
        s->spec.teeth[0] = r->pair[r->best_pair].teeth[0];
        s->spec.teeth[1] = r->pair[r->best_pair].teeth[1];
        gr_design_evaluate(&s->spec, r->opt.x, &r->best);
    }
    free(s);
    if (rc != GR_OK) {
        gr_design_out_free(r);
        return rc;
    }
    return GR_OK;
}

/* Where a given design stands against a front: the lightest front point at least as good
 * (its mass less the design's: < 0 means the front is lighter) and the best value among
 * front points no heavier (less the design's: > 0 means the front does better). */
static void
against_front(const gr_design_out_point *f, size_t n, int which, double mass, double value,
              double *dmass, double *dvalue)
{
    *dmass = NAN, *dvalue = NAN;
    for (size_t i = 0; i < n; i++) {
        if (value_of(&f[i], which) >= value && isnan(*dmass))
            *dmass = f[i].mass_kg - mass;
        if (f[i].mass_kg <= mass)
            *dvalue = value_of(&f[i], which) - value;
    }
}

int
gr_design_out_against(gr_design_out_result *r, const char *config)
{
    gr_gearset *gs = gr_calloc(1, sizeof *gs);
    if (!gs)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", config);
    int rc = gr_gearset_load_geometry(config, gs);
    if (rc != GR_OK) {
        free(gs);
        return rc;
    }
    int z1 = gs->spec.pinion.teeth, z2 = gs->spec.wheel.teeth;
    double xr[GR_DESIGN_NVAR] = {gr_m_to_mm(gs->spec.pinion.module_m),
                                 gr_rad_to_deg(gs->spec.pinion.pressure_angle_rad),
                                 gr_rad_to_deg(gs->spec.wheel.pressure_angle_rad),
                                 gs->spec.pinion.profile_shift,
                                 gs->spec.pinion.addendum_coef,
                                 gs->spec.pinion.clearance_coef};
    free(gs);
    r->against = config;
    if (gr_design_pair_index(r->spec, z1, z2) < 0) {
        memset(&r->ref, 0, sizeof r->ref);
        snprintf(r->ref.reason, sizeof r->ref.reason,
                 "its tooth pair %d/%d is not one the spec admits", z1, z2);
        r->have_ref = 0;
        return GR_OK;
    }
    gr_design_spec *one = gr_malloc(sizeof *one);
    if (!one)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", config);
    *one = *r->spec;
    one->teeth[0] = z1;
    one->teeth[1] = z2;
    gr_design_evaluate(one, xr, &r->ref);
    free(one);
    r->have_ref = r->ref.valid;
    if (r->have_ref) {
        against_front(r->front[0], r->nfront[0], 0, r->ref.mass_kg, r->ref.lambda,
                      &r->front_dmass_kg[0], &r->front_dvalue[0]);
        against_front(r->front[1], r->nfront[1], 1, r->ref.mass_kg, r->ref.contact_ratio,
                      &r->front_dmass_kg[1], &r->front_dvalue[1]);
    }
    return GR_OK;
}

void
gr_design_out_free(gr_design_out_result *r)
{
    for (int w = 0; w < 2; w++) {
        free(r->front[w]);
        r->front[w] = NULL;
        r->nfront[w] = 0;
    }
    free(r->pair);
    r->pair = NULL;
    r->npairs = 0;
}

/* ---- the gear config of the best design ---- */

int
gr_design_out_config(const char *path, const gr_design_spec *s, const gr_design_candidate *c)
{
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    const gr_gear_spec *g[2] = {&c->pair.pinion, &c->pair.wheel};
    static const char *const sec[2] = {"pinion", "wheel"};
    fprintf(f, "; written by gearrig design: the least-mass design of its spec (docs/design.md).\n"
               "; The wheel's module keeps the base pitches equal; its profile shift makes the\n"
               "; backlash zero at the centre distance.\n\n");
    fprintf(f,
            "[pair]\nname = %s\ncenter_distance_mm = %.17g\nface_width_mm = %.17g\n"
            "tip_rule = %s\n\n",
            s->name, gr_m_to_mm(s->center_distance_m), gr_m_to_mm(s->face_width_m),
            gr_geometry_tip_rule_name(s->tip_rule));
    for (int i = 0; i < 2; i++)
        fprintf(f,
                "[%s]\nteeth = %d\nmodule_mm = %.17g\npressure_angle_deg = %.17g\n"
                "profile_shift_coef = %.17g\naddendum_coef = %.17g\nclearance_coef = %.17g\n\n",
                sec[i], g[i]->teeth, gr_m_to_mm(g[i]->module_m),
                gr_rad_to_deg(g[i]->pressure_angle_rad), g[i]->profile_shift, g[i]->addendum_coef,
                g[i]->clearance_coef);
    fprintf(f,
            "[material]\nyoungs_modulus_GPa = %.17g\npoisson_ratio = %.17g\n"
            "density_kg_m3 = %.17g\ngrade = %s\nsigma_Hlim_MPa = %.17g\nsigma_Flim_MPa = %.17g\n\n",
            s->youngs_modulus_pa * 1e-9, s->poisson_ratio, s->density_kg_m3, s->grade,
            s->rating.sigma_hlim_pa * 1e-6, s->rating.sigma_flim_pa * 1e-6);
    fprintf(f, "[lubricant]\nviscosity_cP = %.17g\n\n[surface]\nroughness_rms_um = %.17g\n\n",
            s->viscosity_cp, s->roughness_rms_um);
    fprintf(f,
            "[operating]\npower_kW = %.17g\nspeed_rpm = %.17g\ndamping_ratio = %.17g\n"
            "backlash_um = %.17g\nbearing_clearance_um = %.17g\n\n",
            s->power_kw, s->speed_rpm, s->damping_ratio, s->backlash_um, s->bearing_clearance_um);
    const gr_rating_input *r = &s->rating;
    fprintf(f,
            "[rating]\ntorque_Nm = %.17g\nspeed_rpm = %.17g\napplication_factor = %.17g\n"
            "dynamic_factor = %.17g\nface_load_factor = %.17g\ntransverse_load_factor = %.17g\n"
            "pinion_rack_tip_radius_coef = %.17g\nwheel_rack_tip_radius_coef = %.17g\n"
            "min_safety_bending = %.17g\nmin_safety_contact = %.17g\n\n",
            r->torque_n_m, r->speed_rpm, r->k_a, r->k_v, r->k_hbeta, r->k_halpha,
            r->rack_tip_radius_coef[0], r->rack_tip_radius_coef[1], r->s_fmin, r->s_hmin);
    fprintf(f, "[stiffness]\npinion_bore_diameter_mm = %.17g\nwheel_bore_diameter_mm = %.17g\n",
            gr_m_to_mm(s->bore_diameter_m), gr_m_to_mm(s->bore_diameter_m));
    return gr_outfile_commit(o);
}

/* ---- the figure ---- */

int
gr_design_out_plot(const char *png, const gr_design_out_result *r)
{
    size_t nl = r->nfront[0], ne = r->nfront[1];
    const gr_design_out_point *fl = r->front[0], *fe = r->front[1];
    double *buf = gr_calloc(2 * (nl + ne), sizeof *buf);
    if (!buf)
        return gr_error(GR_ENOMEM, "out of memory: '%s'", png);
    double *ml = buf, *vl = buf + nl, *me = buf + 2 * nl, *ve = buf + 2 * nl + ne;
    for (size_t i = 0; i < nl; i++)
        ml[i] = fl[i].mass_kg, vl[i] = fl[i].lambda;
    for (size_t i = 0; i < ne; i++)
        me[i] = fe[i].mass_kg, ve[i] = fe[i].contact_ratio - 1.0;
    gr_plot_series s[2] = {{ml, vl, nl, "lambda [base pitches]", false},
                           {me, ve, ne, "contact ratio - 1", false}};
    gr_plot_cfg cfg = {.title = "Pareto fronts of the feasible designs (gearrig design)",
                       .xlabel = "mass of the two blanks [kg]",
                       .ylabel = "lambda, contact ratio - 1 [-]",
                       .xmin = NAN,
                       .xmax = NAN,
                       .ymin = NAN,
                       .ymax = NAN};
    int rc = gr_plot_lines(png, NULL, &cfg, s, 2);
    free(buf);
    return rc;
}

/* ---- the schema ---- */

void
gr_design_out_schema(FILE *f)
{
    gr_config_schema_write(f, gr_design_schema, gr_design_schema_len);
}

/* ---- JSON ---- */

static void
candidate_json(gr_json *o, const gr_design_candidate *c, const gr_design_spec *spec)
{
    gr_json *v = gr_json_add_object(o, "variables");
    gr_json_add_int(v, "pinion_teeth", c->pair.pinion.teeth);
    gr_json_add_int(v, "wheel_teeth", c->pair.wheel.teeth);
    for (int i = 0; i < GR_DESIGN_NVAR; i++)
        gr_json_add_number(v, var_name[i], c->x[i]);
    gr_json_add_number(v, "m2_mm", gr_m_to_mm(c->pair.wheel.module_m));
    gr_json_add_number(v, "x2", c->pair.wheel.profile_shift);
    gr_json_add_number(o, "mass_kg", c->mass_kg);
    gr_json_add_number(o, "beyond_pitch_coefficient", c->lambda);
    gr_json_add_number(o, "contact_ratio", c->contact_ratio);
    gr_json_add_number(o, "safety_bending_S_F", c->s_f);
    gr_json_add_number(o, "safety_contact_S_H", c->s_h);
    gr_json *m = gr_json_add_array(o, "conditions");
    for (int k = 0; k < 5; k++) {
        gr_json *e = gr_json_add_object(m, NULL);
        char id[2] = {(char)('a' + k), '\0'};
        gr_json_add_string(e, "id", id);
        gr_json_add_bool(e, "required", k != 0 || spec->beyond_pitch);
        gr_json_add_number(e, "value", c->value[k]);
        gr_json_add_number(e, "limit", c->limit[k]); /* the spec's minimum (design.h) */
        gr_json_add_number(e, "margin", c->margin[k]);
        gr_json_add_string(e, "margin_unit", cond_unit[k]);
        gr_json_add_bool(e, "holds", c->margin[k] >= 0.0);
        if (k == 4) { /* the two safeties against their own minimums */
            gr_json_add_number(e, "safety_bending_S_F", c->s_f);
            gr_json_add_number(e, "min_safety_bending_S_Fmin", spec->rating.s_fmin);
            gr_json_add_number(e, "safety_contact_S_H", c->s_h);
            gr_json_add_number(e, "min_safety_contact_S_Hmin", spec->rating.s_hmin);
        }
    }
}

static void
fronts_json(gr_json *fronts, const gr_design_out_result *r)
{
    for (int w = 0; w < 2; w++) {
        gr_json *a = gr_json_add_array(fronts, w ? "mass_vs_contact_ratio"
                                                 : "mass_vs_beyond_pitch_coefficient");
        const gr_design_out_point *ix = r->front[w];
        for (size_t i = 0; i < r->nfront[w]; i++) {
            gr_json *e = gr_json_add_object(a, NULL);
            gr_json_add_int(e, "pinion_teeth", ix[i].teeth[0]);
            gr_json_add_int(e, "wheel_teeth", ix[i].teeth[1]);
            gr_json_add_number(e, "mass_kg", ix[i].mass_kg);
            gr_json_add_number(e, w ? "contact_ratio" : "beyond_pitch_coefficient",
                               value_of(&ix[i], w));
            gr_json_add_numbers(e, "variables", ix[i].x, GR_DESIGN_NVAR);
        }
    }
}

static void
against_json(gr_json *a, const gr_design_out_result *r)
{
    gr_json_add_string(a, "config", r->against);
    candidate_json(a, &r->ref, r->spec);
    gr_json_add_bool(a, "feasible", r->ref.feasible);
    gr_json_add_number(a, "front_lambda_mass_difference_kg", r->front_dmass_kg[0]);
    gr_json_add_number(a, "front_lambda_difference", r->front_dvalue[0]);
    gr_json_add_number(a, "front_contact_ratio_mass_difference_kg", r->front_dmass_kg[1]);
    gr_json_add_number(a, "front_contact_ratio_difference", r->front_dvalue[1]);
}

/* The admissible tooth pairs and each one's search: which pairs were searched and how each
 * fared. */
static void
tooth_pairs_json(gr_json *root, const gr_design_out_result *r)
{
    const gr_design_spec *sp = r->spec;
    gr_json *t = gr_json_add_object(root, "tooth_pairs");
    if (sp->have_ratio) {
        gr_json_add_number(t, "ratio", sp->ratio);
        gr_json_add_number(t, "ratio_tol", sp->ratio_tol);
    }
    gr_json_add_int(t, "pinion_teeth_min", sp->teeth_lo[0]);
    gr_json_add_int(t, "pinion_teeth_max", sp->teeth_hi[0]);
    if (!sp->wheel_from_ratio) {
        gr_json_add_int(t, "wheel_teeth_min", sp->teeth_lo[1]);
        gr_json_add_int(t, "wheel_teeth_max", sp->teeth_hi[1]);
    }
    gr_json *a = gr_json_add_array(t, "admissible");
    for (size_t i = 0; i < r->npairs; i++) {
        const gr_design_out_pair *p = &r->pair[i];
        gr_json *e = gr_json_add_object(a, NULL);
        gr_json_add_int(e, "pinion_teeth", p->teeth[0]);
        gr_json_add_int(e, "wheel_teeth", p->teeth[1]);
        gr_json_add_number(e, "ratio", (double)p->teeth[1] / p->teeth[0]);
        gr_json_add_int(e, "grid_points", (long)p->opt.evaluated);
        gr_json_add_int(e, "feasible_points", (long)p->opt.feasible);
        gr_json_add_bool(e, "found", p->opt.found);
        gr_json_add_number(e, "best_mass_kg", p->opt.found ? p->opt.f : NAN);
        gr_json_add_bool(e, "best", p->opt.found && i == r->best_pair);
    }
}

int
gr_design_out_json(FILE *f, const gr_design_out_result *r)
{
    const gr_design_opt *opt = &r->opt;
    gr_json *root = gr_json_object();
    gr_json_add_string(root, "spec", r->spec_path);
    gr_json_add_string(root, "name", r->spec->name);
    gr_json_add_string(root, "mass_blank", r->spec->blank_tip ? "tip" : "reference");
    gr_json_add_int(root, "grid_points", (long)opt->evaluated);
    gr_json_add_int(root, "feasible_points", (long)opt->feasible);
    gr_json_add_int(root, "nelder_mead_iterations", opt->nm_iters);
    gr_json_add_bool(root, "nelder_mead_converged", opt->nm_converged);
    gr_json_add_bool(root, "refined", opt->refined);
    gr_json_add_bool(root, "found", opt->found);
    if (opt->found) {
        candidate_json(gr_json_add_object(root, "best"), &r->best, r->spec);
        gr_json_add_number(root, "grid_best_mass_kg", opt->grid_f);
    }
    tooth_pairs_json(root, r);
    fronts_json(gr_json_add_object(root, "pareto_front"), r);
    gr_json *rej = gr_json_add_array(root, "rejections");
    for (int k = 0; k < 5; k++) {
        gr_json *e = gr_json_add_object(rej, NULL);
        gr_json_add_string(e, "condition", cond_name[k]);
        gr_json_add_int(e, "candidates_failing", (long)r->fail[k]);
        gr_json_add_number(e, "closest_miss", r->fail[k] ? r->closest[k] : NAN);
        gr_json_add_string(e, "unit", cond_unit[k]);
    }
    gr_json_add_int(root, "candidates_invalid", (long)r->invalid);
    if (r->have_ref)
        against_json(gr_json_add_object(root, "against"), r);
    int rc = gr_json_write(root, f);
    gr_json_destroy(root);
    return rc;
}

/* ---- text ---- */

static void
margins_text(FILE *f, const gr_design_candidate *c, const gr_design_spec *spec)
{
    for (int k = 0; k < 5; k++) {
        if (k == 0 && !spec->beyond_pitch) {
            fprintf(f, "  %-24s not required (beyond_pitch = no)\n", cond_name[k]);
            continue;
        }
        fprintf(f, "  %-24s margin %+.4f %s (%.4f against %.4g)", cond_name[k], c->margin[k],
                cond_unit[k], c->value[k], c->limit[k]);
        if (k == 4)
            fprintf(f, ": S_F %.3f / S_Fmin %.3g, S_H %.3f / S_Hmin %.3g", c->s_f,
                    spec->rating.s_fmin, c->s_h, spec->rating.s_hmin);
        fputc('\n', f);
    }
}

static void
pairs_text(FILE *f, const gr_design_out_result *r)
{
    const gr_design_spec *sp = r->spec;
    if (sp->have_ratio)
        fprintf(f, "\ntooth pairs admissible (z1 %d-%d, ratio %g +- %g): %zu\n", sp->teeth_lo[0],
                sp->teeth_hi[0], sp->ratio, sp->ratio_tol, r->npairs);
    else
        fprintf(f, "\ntooth pairs admissible (z1 %d-%d, z2 %d-%d): %zu\n", sp->teeth_lo[0],
                sp->teeth_hi[0], sp->teeth_lo[1], sp->teeth_hi[1], r->npairs);
    for (size_t i = 0; i < r->npairs; i++) {
        const gr_design_out_pair *p = &r->pair[i];
        fprintf(f, "  %3d/%-4d ratio %.4f: %zu feasible of %zu", p->teeth[0], p->teeth[1],
                (double)p->teeth[1] / p->teeth[0], p->opt.feasible, p->opt.evaluated);
        if (p->opt.found)
            fprintf(f, ", best %.4f kg%s\n", p->opt.f,
                    i == r->best_pair ? " (the best design)" : "");
        else
            fprintf(f, ", none feasible\n");
    }
}

static void
best_text(FILE *f, const gr_design_out_result *r)
{
    const gr_design_opt *opt = &r->opt;
    const gr_design_candidate *b = &r->best;
    fprintf(f,
            "design %s: %zu tooth pair%s, %zu grid points, %zu feasible; Nelder-Mead %d "
            "iterations, %s, %s\n",
            r->spec->name, r->npairs, r->npairs == 1 ? "" : "s", opt->evaluated, opt->feasible,
            opt->nm_iters,
            opt->nm_converged ? "converged (simplex size < 1e-7 of the box)" : "not converged",
            opt->refined ? "improved on the grid" : "no feasible improvement on the grid");
    if (!opt->found) {
        fprintf(f, "\nno candidate satisfies a)-e) on the grid\n");
        return;
    }
    fprintf(f, "\nbest: mass %.4f kg (%s blanks less the bore; grid best %.4f kg)\n", b->mass_kg,
            r->spec->blank_tip ? "tip-circle" : "reference-circle", opt->grid_f);
    fprintf(f,
            "  z1 %d, z2 %d, m1 %.4f mm, alpha1 %.4f deg, m2 %.4f mm, alpha2 %.4f deg, x1 %.4f,"
            " x2 %.4f, h_a* %.3f, c* %.3f\n",
            b->pair.pinion.teeth, b->pair.wheel.teeth, b->x[0], b->x[1],
            gr_m_to_mm(b->pair.wheel.module_m), b->x[2], b->x[3], b->pair.wheel.profile_shift,
            b->x[4], b->x[5]);
    fprintf(f, "  lambda %.4f, contact ratio %.4f, S_F %.3f, S_H %.3f\n", b->lambda,
            b->contact_ratio, b->s_f, b->s_h);
    margins_text(f, b, r->spec);
}

static void
fronts_text(FILE *f, const gr_design_out_result *r)
{
    fprintf(f, "\nPareto front, mass [kg] against lambda (%zu points):\n", r->nfront[0]);
    for (size_t i = 0; i < r->nfront[0]; i++)
        fprintf(f, "  %.4f  %.4f\n", r->front[0][i].mass_kg, r->front[0][i].lambda);
    fprintf(f, "Pareto front, mass [kg] against contact ratio (%zu points):\n", r->nfront[1]);
    for (size_t i = 0; i < r->nfront[1]; i++)
        fprintf(f, "  %.4f  %.4f\n", r->front[1][i].mass_kg, r->front[1][i].contact_ratio);
    fprintf(f, "\nrejected candidates, by condition (a candidate may fail several):\n");
    for (int k = 0; k < 5; k++) {
        if (r->fail[k])
            fprintf(f, "  %-24s %8zu fail, closest miss %.4g %s\n", cond_name[k], r->fail[k],
                    r->closest[k], cond_unit[k]);
        else
            fprintf(f, "  %-24s %8zu fail\n", cond_name[k], r->fail[k]);
    }
    fprintf(f, "  %-24s %8zu (last: %s)\n", "no valid geometry", r->invalid,
            r->invalid ? r->invalid_reason : "-");
}

static void
against_text(FILE *f, const gr_design_out_result *r)
{
    const gr_design_candidate *ref = &r->ref;
    if (!r->have_ref) {
        fprintf(f, "\n%s: not a valid candidate of this spec (%s)\n", r->against, ref->reason);
        return;
    }
    fprintf(f,
            "\n%s by this spec's rules: mass %.4f kg, lambda %.4f, contact ratio %.4f, "
            "x2 %.4f (zero backlash), %s\n",
            r->against, ref->mass_kg, ref->lambda, ref->contact_ratio,
            ref->pair.wheel.profile_shift, ref->feasible ? "satisfies a)-e)" : "fails a)-e)");
    margins_text(f, ref, r->spec);
    fprintf(f,
            "  against the lambda front: the lightest design with at least its lambda "
            "differs in mass by %+.4f kg (< 0: lighter); the best no heavier differs in "
            "lambda by %+.4f\n",
            r->front_dmass_kg[0], r->front_dvalue[0]);
    fprintf(f, "  against the contact-ratio front: mass %+.4f kg; contact ratio %+.4f\n",
            r->front_dmass_kg[1], r->front_dvalue[1]);
}

void
gr_design_out_text(FILE *f, const gr_design_out_result *r)
{
    best_text(f, r);
    pairs_text(f, r);
    fronts_text(f, r);
    if (r->against)
        against_text(f, r);
}

int
gr_design_out_command(const char *path, const char *against, const char *output, const char *plot,
                      bool json)
{
    gr_design_spec spec;
    gr_design_out_result r;
    int rc = gr_design_spec_load(path, &spec);
    if (rc != GR_OK || (rc = gr_design_out_run(&spec, path, &r)) != GR_OK)
        return rc;
    rc = against ? gr_design_out_against(&r, against) : GR_OK;
    if (rc == GR_OK && r.opt.found && output)
        rc = gr_design_out_config(output, &spec, &r.best);
    if (rc == GR_OK && r.opt.found && plot)
        rc = gr_design_out_plot(plot, &r);
    if (rc == GR_OK && json) {
        rc = gr_design_out_json(stdout, &r);
    } else if (rc == GR_OK) {
        gr_design_out_text(stdout, &r);
        rc = gr_outfile_flush_stdout();
    }
    /* Asked for a design and given none: a script must not take the old file for it. */
    if (rc == GR_OK && !r.opt.found && (output || plot))
        rc = gr_error(GR_EINVAL, "%s: no candidate satisfies a)-e) on the grid, so %s: '%s'", path,
                      output ? "no design is written" : "no front is plotted",
                      output ? output : plot);
    gr_design_out_free(&r);
    return rc;
}
