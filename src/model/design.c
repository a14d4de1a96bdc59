/* src/model/design.c: the minimum-mass search for a GMBP (Section 3) and its design spec.
 *
 * The search is a full grid over the box of free variables followed by one Nelder-Mead
 * refinement (numeric.h) of the best feasible grid point. The constraints a)-e) are
 * discontinuous (a tooth becomes pointed, a rating formula stops applying), so the grid
 * carries the global part and the simplex only polishes inside the feasible region: it
 * minimises f + P v with v the summed violation (an exact L1 penalty: any P above the
 * largest Lagrange multiplier makes the constrained optimum a minimum of it), in variables
 * scaled to [0, 1] with the box as a wall. Its result is kept only when it is feasible and
 * lighter than the grid's, so the answer is never worse than the grid. design.h states the
 * gear problem; docs/design.md the choices. The spec's tooth pairs (fixed, or ranges and a
 * ratio with a tolerance) are enumerated here; design_out.c searches each pair in turn.
 */
#include "gearrig/design.h"

#include "gearrig/config.h"
#include "gearrig/error.h"
#include "gearrig/numeric.h"
#include "gearrig/units.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

/* ---- the generic search ---- */

typedef struct {
    const gr_design_box *box;
    gr_design_fn fn;
    void *ctx;
    double penalty;
    size_t nfree, free_var[GR_DESIGN_MAXVAR]; /* the variables with a range (hi > lo) */
} refine_ctx;

static void
unscale(const gr_design_box *b, const double *u, double *x)
{
    for (size_t i = 0; i < b->n; i++)
        x[i] = b->lo[i] + u[i] * (b->hi[i] - b->lo[i]);
}

static double
refine_objective(const double *v, void *vctx)
{
    const refine_ctx *r = vctx;
    double x[GR_DESIGN_MAXVAR], u[GR_DESIGN_MAXVAR] = {0}, wall = 0.0;
    for (size_t k = 0; k < r->nfree; k++) {
        u[r->free_var[k]] = v[k];
        if (v[k] < 0.0)
            wall += -v[k];
        else if (v[k] > 1.0)
            wall += v[k] - 1.0;
    }
    if (wall > 0.0)
        return 1e30 * (1.0 + wall); /* outside the box: worse than any point inside */
    unscale(r->box, u, x);
    double viol = 0.0, f = r->fn(x, r->ctx, &viol);
    return f + r->penalty * viol;
}

int
gr_design_minimize(const gr_design_box *b, gr_design_fn fn, void *ctx, gr_design_visit visit,
                   void *vctx, gr_design_opt *out)
{
    memset(out, 0, sizeof *out);
    if (b->n < 1 || b->n > GR_DESIGN_MAXVAR)
        return gr_error(GR_EINVAL, "a design search takes 1 to %d variables: '%zu'",
                        GR_DESIGN_MAXVAR, b->n);
    size_t total = 1;
    for (size_t i = 0; i < b->n; i++) {
        if (b->steps[i] < 1 || !(b->hi[i] >= b->lo[i]))
            return gr_error(GR_EINVAL,
                            "variable %zu of the search has an empty range or no "
                            "grid point: '%d'",
                            i, b->steps[i]);
        total *= (size_t)b->steps[i];
        if (total > 50000000)
            return gr_error(GR_EINVAL, "the search grid has more than 5e7 points: '%zu'", total);
    }
    int idx[GR_DESIGN_MAXVAR] = {0};
    double x[GR_DESIGN_MAXVAR], fmax_feasible = 0.0;
    out->f = INFINITY;
    for (size_t k = 0; k < total; k++) {
        for (size_t i = 0; i < b->n; i++)
            x[i] = b->steps[i] == 1 ? b->lo[i]
                                    : b->lo[i] + (b->hi[i] - b->lo[i]) * idx[i] / (b->steps[i] - 1);
        double v = 0.0, f = fn(x, ctx, &v);
        out->evaluated++;
        if (visit)
            visit(x, f, v, vctx);
        if (v <= GR_DESIGN_FEAS_TOL) {
            out->feasible++;
            fmax_feasible = fmax(fmax_feasible, fabs(f));
            if (f < out->f) {
                out->f = f;
                memcpy(out->x, x, b->n * sizeof *x);
            }
        }
        for (size_t i = 0; i < b->n; i++) { /* odometer */
            if (++idx[i] < b->steps[i])
                break;
            idx[i] = 0;
        }
    }
    if (out->feasible == 0)
        return GR_OK;
    out->found = 1;
    out->grid_f = out->f;
    memcpy(out->grid_x, out->x, b->n * sizeof *x);

    /* Refine: start at the best grid point, steps of half a grid cell, over the variables
     * that have a range (a fixed one would only make the simplex degenerate). */
    /* The penalty outweighs any gain in f a unit of violation could buy on this scale. */
    refine_ctx rc = {b, fn, ctx, 1e3 * (1.0 + fmax_feasible), 0, {0}};
    double u[GR_DESIGN_MAXVAR] = {0}, v0[GR_DESIGN_MAXVAR], step[GR_DESIGN_MAXVAR];
    for (size_t i = 0; i < b->n; i++) {
        double w = b->hi[i] - b->lo[i];
        if (!(w > 0.0))
            continue;
        u[i] = (out->x[i] - b->lo[i]) / w;
        v0[rc.nfree] = u[i];
        step[rc.nfree] = b->steps[i] > 1 ? 0.5 / (b->steps[i] - 1) : 0.05;
        rc.free_var[rc.nfree++] = i;
    }
    if (rc.nfree == 0) { /* a single point: nothing to refine */
        out->nm_converged = 1;
        return GR_OK;
    }
    double fu;
    int st = gr_numeric_nelder_mead(refine_objective, &rc, rc.nfree, v0, step, 1e-7, 4000,
                                    &out->nm_iters, &fu);
    out->nm_converged = st == GR_OK;
    double xr[GR_DESIGN_MAXVAR], v = 0.0;
    for (size_t k = 0; k < rc.nfree; k++)
        u[rc.free_var[k]] = fmin(1.0, fmax(0.0, v0[k]));
    unscale(b, u, xr);
    double fr = fn(xr, ctx, &v);
    if (v <= GR_DESIGN_FEAS_TOL && fr < out->f) {
        out->f = fr;
        memcpy(out->x, xr, b->n * sizeof *xr);
        out->refined = 1;
    }
    return GR_OK;
}

/* ---- the gear problem ---- */

double
gr_design_zero_backlash_shift(int z1, int z2, double a1, double a2, double aw, double x1)
{
    return (z1 * (gr_geometry_involute(aw) - gr_geometry_involute(a1))
            + z2 * (gr_geometry_involute(aw) - gr_geometry_involute(a2)) - 2.0 * x1 * tan(a1))
           / (2.0 * tan(a2));
}

static gr_gear_spec
gear_spec(int z, double m, double a, double x, double ha, double c)
{
    return (gr_gear_spec){z, m, a, x, ha, c, 0.0};
}

int
gr_design_evaluate(const gr_design_spec *s, const double *x, gr_design_candidate *c)
{
    memset(c, 0, sizeof *c);
    memcpy(c->x, x, sizeof c->x);
    for (int k = 0; k < 5; k++)
        c->value[k] = c->limit[k] = c->margin[k] = NAN;
    double m1 = gr_mm_to_m(x[0]), a1 = gr_deg_to_rad(x[1]), a2 = gr_deg_to_rad(x[2]);
    double m2 = m1 * cos(a1) / cos(a2), ha = x[4], cc = x[5];
    int z1 = s->teeth[0], z2 = s->teeth[1];
    double rb_sum = m1 * cos(a1) * (z1 + z2) / 2.0;
    c->violation = 1e3; /* an invalid candidate: far from feasible */
    if (!(rb_sum < s->center_distance_m)) {
        snprintf(c->reason, sizeof c->reason, "no line of action: r_b1 + r_b2 = %.4f mm >= a'",
                 rb_sum * 1e3);
        return GR_EINVAL;
    }
    double aw = acos(rb_sum / s->center_distance_m);
    double x2 = gr_design_zero_backlash_shift(z1, z2, a1, a2, aw, x[3]);
    c->pair = (gr_pair_spec){gear_spec(z1, m1, a1, x[3], ha, cc), gear_spec(z2, m2, a2, x2, ha, cc),
                             s->center_distance_m, s->face_width_m, s->tip_rule};
    gr_pair_geom g;
    if (gr_geometry_compute(&c->pair, &g) != GR_OK) {
        snprintf(c->reason, sizeof c->reason, "%s", gr_error_msg());
        return GR_EINVAL;
    }
    gr_rating r;
    int rated = gr_rating_compute(&c->pair, &g, &s->rating, &r) == GR_OK;
    if (!rated)
        snprintf(c->reason, sizeof c->reason, "%s", gr_error_msg());
    c->valid = 1;
    c->lambda = g.beyond_pitch_coefficient;
    c->contact_ratio = g.contact_ratio;
    c->value[0] = g.beyond_pitch_coefficient;
    c->limit[0] = s->min_beyond_pitch_coef;
    c->value[1] = g.contact_ratio;
    c->limit[1] = s->min_contact_ratio;
    c->value[2] = fmin(g.pinion.tip_thickness_m / m1, g.wheel.tip_thickness_m / m2);
    c->limit[2] = s->min_tip_thickness_coef;
    c->limit[3] = 0.0;
    c->limit[4] = 1.0;
    double d = gr_m_to_mm(g.checks[3].value);
    d = fmin(d, (x[3] - g.pinion.min_shift_no_undercut) * x[0]);
    d = fmin(d, (x2 - g.wheel.min_shift_no_undercut) * gr_m_to_mm(m2));
    if (!g.checks[3].holds && d >= 0.0)
        d = -1e-6; /* flagged (a tip past a tangency point) with no length to show */
    c->value[3] = d;
    if (rated) {
        gr_gmbp_check e;
        gr_rating_check(&r, &s->rating, &e);
        c->value[4] = e.value;
        c->s_f = r.s_f_min_found;
        c->s_h = r.s_h_min_found;
    } else {
        c->value[4] = 0.0; /* not ratable (a contact ratio of 2 or more): counts as failing */
        c->s_f = c->s_h = NAN;
    }
    for (int k = 0; k < 5; k++)
        c->margin[k] = c->value[k] - c->limit[k];
    if (!s->beyond_pitch)
        c->margin[0] = 0.0; /* a) not asked for */
    double r1 = s->blank_tip ? g.pinion.tip_radius_m : g.pinion.ref_radius_m;
    double r2 = s->blank_tip ? g.wheel.tip_radius_m : g.wheel.ref_radius_m;
    double rb = s->bore_diameter_m / 2.0;
    c->mass_kg = s->density_kg_m3 * s->face_width_m * GR_PI * (r1 * r1 + r2 * r2 - 2.0 * rb * rb);
    c->violation = 0.0;
    for (int k = 0; k < 5; k++)
        c->violation += fmax(0.0, -c->margin[k]);
    c->feasible = c->violation <= GR_DESIGN_FEAS_TOL;
    return GR_OK;
}

/* ---- the spec file ---- */

#define REQ GR_KEY_REQUIRED
#define OPEN_LO GR_KEY_MIN_OPEN

#define RANGE_KEYS(name, lo, hi, what)                                                             \
    {"range", name "_min", GR_KEY_REAL, REQ, lo, hi, NULL, "smallest " what},                      \
        {"range", name "_max", GR_KEY_REAL, REQ, lo, hi, NULL, "largest " what},                   \
    {                                                                                              \
        "range", name "_steps", GR_KEY_INT, REQ, 1, 1000, NULL, "grid points of " what             \
    }

const gr_key_spec gr_design_schema[] = {
    {"design", "name", GR_KEY_TEXT, REQ, 0, 0, NULL, "name of the design written"},
    {"design", "pinion_teeth", GR_KEY_INT, 0, 4, 10000, NULL,
     "z1, fixed; or give pinion_teeth_min and _max"},
    {"design", "pinion_teeth_min", GR_KEY_INT, 0, 4, 10000, NULL, "smallest z1 searched"},
    {"design", "pinion_teeth_max", GR_KEY_INT, 0, 4, 10000, NULL, "largest z1 searched"},
    {"design", "wheel_teeth", GR_KEY_INT, 0, 4, 10000, NULL,
     "z2, fixed; or give wheel_teeth_min and _max, or only a ratio"},
    {"design", "wheel_teeth_min", GR_KEY_INT, 0, 4, 10000, NULL, "smallest z2 searched"},
    {"design", "wheel_teeth_max", GR_KEY_INT, 0, 4, 10000, NULL, "largest z2 searched"},
    {"design", "ratio", GR_KEY_REAL, OPEN_LO, 0, 100, NULL,
     "gear ratio z2 / z1 asked for, with ratio_tol: only pairs with |z2 / z1 - ratio| <= "
     "ratio_tol are searched; without a wheel key, every such z2 of each z1"},
    {"design", "ratio_tol", GR_KEY_REAL, 0, 0, 10, NULL,
     "the ratio's tolerance, absolute (z2 / z1 units); needed with ratio"},
    {"design", "center_distance_mm", GR_KEY_REAL, REQ | OPEN_LO, 0, 1e5, NULL, "a' [mm]"},
    {"design", "face_width_mm", GR_KEY_REAL, REQ | OPEN_LO, 0, 1e4, NULL, "B [mm]"},
    {"design", "bore_diameter_mm", GR_KEY_REAL, REQ, 0, 1e5, NULL,
     "bore of both blanks, for the mass and the stiffness's gear body [mm]"},
    {"design", "tip_rule", GR_KEY_CHOICE, REQ, 0, 0, "standard|constant-clearance",
     "how tips are set (as in a gear config)"},
    {"design", "mass_blank", GR_KEY_CHOICE, REQ, 0, 0, "reference|tip",
     "the blank whose mass is minimised: the reference or the tip circle, less the bore"},
    {"design", "beyond_pitch", GR_KEY_CHOICE, REQ, 0, 0, "yes|no",
     "require condition a), the whole path on one side of P (no: an ordinary spur gear)"},
    {"design", "min_beyond_pitch_coef", GR_KEY_REAL, 0, 0, 1, NULL,
     "condition a)'s minimum lambda [base pitches]; 0 when absent (the paper's a): a margin "
     "beyond it is the designer's choice)"},
    {"design", "min_contact_ratio", GR_KEY_REAL, GR_KEY_MAX_OPEN, 1, 2, NULL,
     "condition b)'s minimum contact ratio; 1.0 when absent (the paper's b), no margin: "
     "assumption)"},
    {"design", "min_tip_thickness_coef", GR_KEY_REAL, 0, 0, 2, NULL,
     "condition c)'s minimum tip thickness / module; 0.25 when absent (assumption: the lower "
     "end of the paper's 0.25 to 0.4)"},
    {"material", "youngs_modulus_GPa", GR_KEY_REAL, REQ, 1, 1000, NULL, "E [GPa]"},
    {"material", "poisson_ratio", GR_KEY_REAL, REQ | GR_KEY_MAX_OPEN, 0, 0.5, NULL, "nu"},
    {"material", "density_kg_m3", GR_KEY_REAL, REQ, 500, 25000, NULL, "rho [kg/m^3]"},
    {"material", "grade", GR_KEY_CHOICE, REQ, 0, 0,
     "case-hardened-ML|case-hardened-MQ|case-hardened-ME", "ISO 6336-5 grade (gearset.c's values)"},
    {"material", "sigma_Hlim_MPa", GR_KEY_REAL, REQ | OPEN_LO, 0, 5000, NULL, "sigma_Hlim [MPa]"},
    {"material", "sigma_Flim_MPa", GR_KEY_REAL, REQ | OPEN_LO, 0, 2000, NULL, "sigma_Flim [MPa]"},
    {"lubricant", "viscosity_cP", GR_KEY_REAL, REQ | OPEN_LO, 0, 1e5, NULL,
     "dynamic viscosity [cP], carried into the config written"},
    {"surface", "roughness_rms_um", GR_KEY_REAL, REQ | OPEN_LO, 0, 100, NULL, "RMS roughness [um]"},
    {"operating", "power_kW", GR_KEY_REAL, REQ | OPEN_LO, 0, 1e5, NULL, "as a gear config's"},
    {"operating", "speed_rpm", GR_KEY_REAL, REQ | OPEN_LO, 0, 1e6, NULL, "as a gear config's"},
    {"operating", "damping_ratio", GR_KEY_REAL, REQ, 0, 1, NULL, "as a gear config's"},
    {"operating", "backlash_um", GR_KEY_REAL, REQ, 0, 1e4, NULL, "as a gear config's"},
    {"operating", "bearing_clearance_um", GR_KEY_REAL, REQ, 0, 1e4, NULL, "as a gear config's"},
    {"rating", "torque_Nm", GR_KEY_REAL, REQ | OPEN_LO, 0, 1e6, NULL, "rating torque [N*m]"},
    {"rating", "speed_rpm", GR_KEY_REAL, REQ | OPEN_LO, 0, 1e6, NULL, "rating speed [rpm]"},
    {"rating", "application_factor", GR_KEY_REAL, REQ, 1, 10, NULL, "K_A"},
    {"rating", "dynamic_factor", GR_KEY_REAL, REQ, 1, 10, NULL, "K_v"},
    {"rating", "face_load_factor", GR_KEY_REAL, REQ, 1, 10, NULL, "K_Hbeta"},
    {"rating", "transverse_load_factor", GR_KEY_REAL, REQ, 1, 10, NULL, "K_Halpha"},
    {"rating", "rack_tip_radius_coef", GR_KEY_REAL, REQ, 0, 1, NULL, "rho_fP / m, both gears"},
    {"rating", "min_safety_bending", GR_KEY_REAL, OPEN_LO, 0, 10, NULL,
     "S_Fmin; 1.4 when absent (assumption: a usual minimum, ISO fixes none)"},
    {"rating", "min_safety_contact", GR_KEY_REAL, OPEN_LO, 0, 10, NULL,
     "S_Hmin; 1.0 when absent (assumption: a usual minimum, ISO fixes none)"},
    RANGE_KEYS("module_mm", 0.01, 100, "pinion module m1 [mm]"),
    RANGE_KEYS("pinion_pressure_angle_deg", 5, 45, "pinion pressure angle alpha1 [deg]"),
    RANGE_KEYS("wheel_pressure_angle_deg", 5, 45, "wheel pressure angle alpha2 [deg]"),
    RANGE_KEYS("pinion_shift", -3, 3, "pinion profile shift x1 (x2 gives zero backlash)"),
    RANGE_KEYS("addendum_coef", 0.1, 2, "addendum coefficient h_a*, both gears"),
    RANGE_KEYS("clearance_coef", 0, 1, "clearance coefficient c*, both gears"),
};
const size_t gr_design_schema_len = sizeof gr_design_schema / sizeof gr_design_schema[0];

static int
real_key(const gr_config *c, const char *sec, const char *key, double scale, double *out)
{
    double v;
    int rc = gr_config_real(c, sec, key, &v);
    if (rc == GR_OK)
        *out = v * scale;
    return rc;
}

/* An optional real key: *out keeps its default when the key is absent. */
static int
opt_real(const gr_config *c, const char *sec, const char *key, double scale, double *out)
{
    return gr_config_has(c, sec, key) ? real_key(c, sec, key, scale, out) : GR_OK;
}

/* One gear's tooth numbers, [lo, hi]: its fixed key or its _min and _max, not both. *given 0
 * when neither is there and that is allowed (the wheel, with a ratio). */
static int
teeth_range(const gr_config *c, const char *gear, int optional, int *lo, int *hi, int *given)
{
    char kfix[32], kmin[32], kmax[32];
    snprintf(kfix, sizeof kfix, "%s_teeth", gear);
    snprintf(kmin, sizeof kmin, "%s_teeth_min", gear);
    snprintf(kmax, sizeof kmax, "%s_teeth_max", gear);
    const char *path = gr_config_path(c);
    bool fix = gr_config_has(c, "design", kfix), mn = gr_config_has(c, "design", kmin),
         mx = gr_config_has(c, "design", kmax);
    *given = 0;
    if (fix && (mn || mx))
        return gr_error(GR_EINVAL, "%s:%d: [design] gives %s and a range of it: '%s'", path,
                        gr_config_line(c, "design", mn ? kmin : kmax), kfix, mn ? kmin : kmax);
    if (mn != mx)
        return gr_error(GR_EINVAL, "%s:%d: [design] %s needs %s beside it: '%s'", path,
                        gr_config_line(c, "design", mn ? kmin : kmax), mn ? kmin : kmax,
                        mn ? kmax : kmin, mn ? kmin : kmax);
    if (!fix && !mn) {
        if (optional)
            return GR_OK;
        return gr_error(GR_EINVAL, "%s: [design] needs %s, or %s and %s: '%s'", path, kfix, kmin,
                        kmax, kfix);
    }
    int rc = gr_config_int(c, "design", fix ? kfix : kmin, lo);
    if (rc == GR_OK)
        rc = gr_config_int(c, "design", fix ? kfix : kmax, hi);
    if (rc == GR_OK && *hi < *lo)
        return gr_error(GR_EINVAL, "%s:%d: %s in [design] is below its _min: '%d'", path,
                        gr_config_line(c, "design", kmax), kmax, *hi);
    *given = rc == GR_OK;
    return rc;
}

/* The admissible (z1, z2) of the ranges and the ratio (design.h), or an error naming the key
 * that leaves none or too many. */
static int
admissible_pairs(const gr_config *c, gr_design_spec *s)
{
    const char *path = gr_config_path(c);
    /* A ratio z2 / z1 equal to the bound in decimal may differ from it by rounding. */
    double slack = 1e-12 * (1.0 + s->ratio);
    s->npairs = 0;
    for (int z1 = s->teeth_lo[0]; z1 <= s->teeth_hi[0]; z1++) {
        int lo = s->teeth_lo[1], hi = s->teeth_hi[1];
        if (s->wheel_from_ratio) {
            lo = (int)fmax(4.0, ceil(z1 * (s->ratio - s->ratio_tol) - 1e-9));
            hi = (int)fmin(10000.0, floor(z1 * (s->ratio + s->ratio_tol) + 1e-9));
        }
        for (int z2 = lo; z2 <= hi; z2++) {
            if (s->have_ratio && !(fabs((double)z2 / z1 - s->ratio) <= s->ratio_tol + slack))
                continue;
            if (s->npairs == GR_DESIGN_MAXPAIRS)
                return gr_error(GR_EINVAL,
                                "%s: more than %d tooth pairs are admissible; narrow the "
                                "ranges or the ratio's tolerance: '%s'",
                                path, GR_DESIGN_MAXPAIRS, s->have_ratio ? "ratio_tol" : "teeth");
            s->pairs[s->npairs][0] = z1;
            s->pairs[s->npairs][1] = z2;
            s->npairs++;
        }
    }
    if (s->npairs == 0)
        return gr_error(GR_EINVAL,
                        "%s:%d: no tooth pair of the ranges has z2 / z1 within ratio_tol of "
                        "the ratio: '%g'",
                        path, gr_config_line(c, "design", "ratio"), s->ratio);
    s->teeth[0] = s->pairs[0][0];
    s->teeth[1] = s->pairs[0][1];
    return GR_OK;
}

/* [design]'s tooth numbers and ratio, then the admissible pairs. */
static int
load_teeth(const gr_config *c, gr_design_spec *s)
{
    const char *path = gr_config_path(c);
    bool ratio = gr_config_has(c, "design", "ratio"), tol = gr_config_has(c, "design", "ratio_tol");
    if (ratio != tol)
        return gr_error(GR_EINVAL, "%s:%d: [design] %s needs %s beside it: '%s'", path,
                        gr_config_line(c, "design", ratio ? "ratio" : "ratio_tol"),
                        ratio ? "ratio" : "ratio_tol", ratio ? "ratio_tol" : "ratio",
                        ratio ? "ratio" : "ratio_tol");
    s->have_ratio = ratio;
    int given, rc = teeth_range(c, "pinion", 0, &s->teeth_lo[0], &s->teeth_hi[0], &given);
    if (rc == GR_OK)
        rc = teeth_range(c, "wheel", ratio, &s->teeth_lo[1], &s->teeth_hi[1], &given);
    if (rc == GR_OK && ratio)
        rc = real_key(c, "design", "ratio", 1, &s->ratio);
    if (rc == GR_OK && ratio)
        rc = real_key(c, "design", "ratio_tol", 1, &s->ratio_tol);
    if (rc != GR_OK)
        return rc;
    s->wheel_from_ratio = !given;
    return admissible_pairs(c, s);
}

static int
load_spec(const gr_config *c, gr_design_spec *s)
{
    const char *name;
    int rule, blank, beyond, grade;
    int rc = gr_config_text(c, "design", "name", &name);
    if (rc == GR_OK)
        rc = load_teeth(c, s);
    if (rc == GR_OK)
        rc = real_key(c, "design", "center_distance_mm", 1e-3, &s->center_distance_m);
    if (rc == GR_OK)
        rc = real_key(c, "design", "face_width_mm", 1e-3, &s->face_width_m);
    if (rc == GR_OK)
        rc = real_key(c, "design", "bore_diameter_mm", 1e-3, &s->bore_diameter_m);
    if (rc == GR_OK)
        rc = gr_config_choice(c, "design", "tip_rule", &rule);
    if (rc == GR_OK)
        rc = gr_config_choice(c, "design", "mass_blank", &blank);
    if (rc == GR_OK)
        rc = gr_config_choice(c, "design", "beyond_pitch", &beyond);
    /* The minimums of a)-c), defaults as the schema states. */
    s->min_beyond_pitch_coef = 0.0;
    s->min_contact_ratio = 1.0;
    s->min_tip_thickness_coef = 0.25;
    if (rc == GR_OK)
        rc = opt_real(c, "design", "min_beyond_pitch_coef", 1, &s->min_beyond_pitch_coef);
    if (rc == GR_OK)
        rc = opt_real(c, "design", "min_contact_ratio", 1, &s->min_contact_ratio);
    if (rc == GR_OK)
        rc = opt_real(c, "design", "min_tip_thickness_coef", 1, &s->min_tip_thickness_coef);
    if (rc == GR_OK)
        rc = real_key(c, "material", "youngs_modulus_GPa", 1e9, &s->youngs_modulus_pa);
    if (rc == GR_OK)
        rc = real_key(c, "material", "poisson_ratio", 1, &s->poisson_ratio);
    if (rc == GR_OK)
        rc = real_key(c, "material", "density_kg_m3", 1, &s->density_kg_m3);
    if (rc == GR_OK)
        rc = gr_config_choice(c, "material", "grade", &grade);
    if (rc == GR_OK)
        rc = real_key(c, "material", "sigma_Hlim_MPa", 1e6, &s->rating.sigma_hlim_pa);
    if (rc == GR_OK)
        rc = real_key(c, "material", "sigma_Flim_MPa", 1e6, &s->rating.sigma_flim_pa);
    if (rc == GR_OK)
        rc = real_key(c, "lubricant", "viscosity_cP", 1, &s->viscosity_cp);
    if (rc == GR_OK)
        rc = real_key(c, "surface", "roughness_rms_um", 1, &s->roughness_rms_um);
    if (rc == GR_OK)
        rc = real_key(c, "operating", "power_kW", 1, &s->power_kw);
    if (rc == GR_OK)
        rc = real_key(c, "operating", "speed_rpm", 1, &s->speed_rpm);
    if (rc == GR_OK)
        rc = real_key(c, "operating", "damping_ratio", 1, &s->damping_ratio);
    if (rc == GR_OK)
        rc = real_key(c, "operating", "backlash_um", 1, &s->backlash_um);
    if (rc == GR_OK)
        rc = real_key(c, "operating", "bearing_clearance_um", 1, &s->bearing_clearance_um);
    gr_rating_input *r = &s->rating;
    if (rc == GR_OK)
        rc = real_key(c, "rating", "torque_Nm", 1, &r->torque_n_m);
    if (rc == GR_OK)
        rc = real_key(c, "rating", "speed_rpm", 1, &r->speed_rpm);
    if (rc == GR_OK)
        rc = real_key(c, "rating", "application_factor", 1, &r->k_a);
    if (rc == GR_OK)
        rc = real_key(c, "rating", "dynamic_factor", 1, &r->k_v);
    if (rc == GR_OK)
        rc = real_key(c, "rating", "face_load_factor", 1, &r->k_hbeta);
    if (rc == GR_OK)
        rc = real_key(c, "rating", "transverse_load_factor", 1, &r->k_halpha);
    if (rc == GR_OK)
        rc = real_key(c, "rating", "rack_tip_radius_coef", 1, &r->rack_tip_radius_coef[0]);
    r->s_fmin = 1.4;
    r->s_hmin = 1.0;
    if (rc == GR_OK)
        rc = opt_real(c, "rating", "min_safety_bending", 1, &r->s_fmin);
    if (rc == GR_OK)
        rc = opt_real(c, "rating", "min_safety_contact", 1, &r->s_hmin);
    static const char *const var[GR_DESIGN_NVAR] = {"module_mm",
                                                    "pinion_pressure_angle_deg",
                                                    "wheel_pressure_angle_deg",
                                                    "pinion_shift",
                                                    "addendum_coef",
                                                    "clearance_coef"};
    char key[64];
    s->box.n = GR_DESIGN_NVAR;
    for (int i = 0; i < GR_DESIGN_NVAR && rc == GR_OK; i++) {
        snprintf(key, sizeof key, "%s_min", var[i]);
        rc = real_key(c, "range", key, 1, &s->box.lo[i]);
        snprintf(key, sizeof key, "%s_max", var[i]);
        if (rc == GR_OK)
            rc = real_key(c, "range", key, 1, &s->box.hi[i]);
        if (rc == GR_OK && s->box.hi[i] < s->box.lo[i])
            return gr_error(GR_EINVAL, "%s:%d: %s in [range] is below its _min: '%g'",
                            gr_config_path(c), gr_config_line(c, "range", key), key, s->box.hi[i]);
        snprintf(key, sizeof key, "%s_steps", var[i]);
        if (rc == GR_OK)
            rc = gr_config_int(c, "range", key, &s->box.steps[i]);
    }
    if (rc != GR_OK)
        return rc;
    double total = (double)s->npairs;
    for (int i = 0; i < GR_DESIGN_NVAR; i++)
        total *= s->box.steps[i];
    if (total > 5e7)
        return gr_error(GR_EINVAL,
                        "%s: the search has more than 5e7 grid points over its %zu tooth "
                        "pairs: '%.0f'",
                        gr_config_path(c), s->npairs, total);
    static const char *const grade_name[3] = {"case-hardened-ML", "case-hardened-MQ",
                                              "case-hardened-ME"};
    snprintf(s->grade, sizeof s->grade, "%s", grade_name[grade]);
    snprintf(s->name, sizeof s->name, "%s", name);
    r->rack_tip_radius_coef[1] = r->rack_tip_radius_coef[0];
    r->youngs_modulus_pa = s->youngs_modulus_pa;
    r->poisson_ratio = s->poisson_ratio;
    s->tip_rule = rule == 0 ? GR_TIP_STANDARD : GR_TIP_CONSTANT_CLEARANCE;
    s->blank_tip = blank == 1;
    s->beyond_pitch = beyond == 0;
    return GR_OK;
}

int
gr_design_spec_load(const char *path, gr_design_spec *out)
{
    memset(out, 0, sizeof *out);
    gr_config *c = gr_config_create(path, gr_design_schema, gr_design_schema_len);
    if (!c)
        return gr_error_code();
    int rc = load_spec(c, out);
    gr_config_destroy(c);
    return rc;
}

int
gr_design_pair_index(const gr_design_spec *s, int z1, int z2)
{
    for (size_t i = 0; i < s->npairs; i++)
        if (s->pairs[i][0] == z1 && s->pairs[i][1] == z2)
            return (int)i;
    return -1;
}
