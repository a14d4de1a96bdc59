/* include/gearrig/design.h: the minimum-mass design of a GMBP (Section 3 of the paper).
 *
 * Fixed data (centre distance, face width, bore, material, the rating's torque and speed, the
 * lubricant), the tooth numbers (fixed, or ranges of z1 and z2 and/or a ratio with a
 * tolerance: the admissible pairs, each searched in turn) and ranges of the free variables
 * come from a design spec (configs/design-gmbp.ini; gr_design_spec_load). The free variables
 * are
 *   x[0] m1 [mm], x[1] alpha1 [deg], x[2] alpha2 [deg], x[3] x1, x[4] h_a*, x[5] c*
 * (both gears share h_a* and c*, as in Table 1); m2 = m1 cos(alpha1) / cos(alpha2) keeps the
 * base pitches equal and x2 is the shift that makes the backlash zero at a' (closed form:
 * gr_design_zero_backlash_shift). A candidate satisfies a)-e) of Section 3 with margins:
 *   a) lambda - its minimum [base pitches] (when the spec asks for meshing beyond the pitch
 *      point; the minimum 0 unless the spec sets a larger one)
 *   b) contact ratio - its minimum (1 unless set),  c) smallest tip thickness / module - its
 *      minimum (0.25 unless set),  d) the smallest of the interference margins of gr_pair_geom
 *      and the undercut margins (x - x_min) m [mm] (limit 0),
 *   e) min(S_F / S_Fmin, S_H / S_Hmin) - 1 (rating.h; S_Fmin 1.4, S_Hmin 1.0 unless set)
 * and its mass is that of two steel blanks: face width x the area of the reference (or tip)
 * circle less the bore, times the density.
 *
 * The search (gr_design_minimize) is generic: a full grid over the box, the best feasible
 * point refined by Nelder-Mead (numeric.h) on the objective plus an exact (L1) penalty of
 * the violations, accepted only when it is feasible (violation <= GR_DESIGN_FEAS_TOL) and
 * lighter. It is tested on problems whose optimum is known by construction.
 */
#ifndef GEARRIG_DESIGN_H
#define GEARRIG_DESIGN_H

#include "gearrig/config.h"
#include "gearrig/geometry.h"
#include "gearrig/rating.h"

#include <stddef.h>

#define GR_DESIGN_MAXVAR 8
#define GR_DESIGN_NVAR 6
#define GR_DESIGN_FEAS_TOL 1e-9 /* a violation this small counts as none (rounding) */
#define GR_DESIGN_MAXPAIRS 256  /* admissible tooth pairs a spec may give */

typedef struct {
    size_t n; /* variables, 1..GR_DESIGN_MAXVAR */
    double lo[GR_DESIGN_MAXVAR], hi[GR_DESIGN_MAXVAR];
    int steps[GR_DESIGN_MAXVAR]; /* grid points per variable, >= 1 (1: lo only) */
} gr_design_box;

/* The objective at x, and *violation >= 0 (0: feasible). */
typedef double (*gr_design_fn)(const double *x, void *ctx, double *violation);
/* Called at every grid point (may be NULL). */
typedef void (*gr_design_visit)(const double *x, double f, double violation, void *ctx);

typedef struct {
    int found;                               /* a feasible point exists on the grid */
    double x[GR_DESIGN_MAXVAR], f;           /* the best point (refined when that helped) */
    double grid_x[GR_DESIGN_MAXVAR], grid_f; /* the best grid point */
    size_t evaluated, feasible;              /* grid points, feasible ones */
    int nm_iters, nm_converged;              /* Nelder-Mead iterations, 1: simplex shrank */
    int refined;                             /* 1: the refined point replaced the grid's */
} gr_design_opt;

int gr_design_minimize(const gr_design_box *box, gr_design_fn fn, void *ctx, gr_design_visit visit,
                       void *vctx, gr_design_opt *out);

typedef struct {
    char name[64];
    int teeth[2]; /* the pair gr_design_evaluate takes: pairs[0] after loading */
    /* The admissible tooth pairs: z1 in [teeth_lo[0], teeth_hi[0]], z2 in its range (or, with
     * no wheel key, every z2 the ratio allows), |z2 / z1 - ratio| <= ratio_tol when a ratio is
     * given; in order of z1, then z2. */
    int teeth_lo[2], teeth_hi[2];
    int wheel_from_ratio; /* 1: no wheel key, z2 from the ratio alone */
    int have_ratio;
    double ratio, ratio_tol;
    size_t npairs;
    int pairs[GR_DESIGN_MAXPAIRS][2];
    double center_distance_m, face_width_m, bore_diameter_m;
    gr_tip_rule tip_rule;
    int blank_tip;                 /* 0: reference circle blanks, 1: tip circle blanks */
    int beyond_pitch;              /* 1: condition a) required */
    double min_beyond_pitch_coef;  /* condition a)'s minimum lambda [base pitches], >= 0 */
    double min_contact_ratio;      /* condition b)'s minimum eps_alpha, >= 1 */
    double min_tip_thickness_coef; /* condition c)'s minimum s_a / m */
    double youngs_modulus_pa, poisson_ratio, density_kg_m3;
    char grade[32];
    double viscosity_cp, roughness_rms_um;
    double power_kw, speed_rpm, damping_ratio, backlash_um, bearing_clearance_um;
    gr_rating_input rating;
    gr_design_box box; /* the six free variables, in their units above */
} gr_design_spec;

/* Read a design spec; GR_OK or an error naming the file, line and key. */
int gr_design_spec_load(const char *path, gr_design_spec *out);

/* The keys a design spec may hold (`gearrig design --schema`), every default stated. */
extern const gr_key_spec gr_design_schema[];
extern const size_t gr_design_schema_len;

/* The index of (z1, z2) among the spec's admissible pairs, or -1. */
int gr_design_pair_index(const gr_design_spec *s, int z1, int z2);

/* x2 for zero circular backlash at a' (equal base pitches, so r_w2 / r_w1 = z2 / z1):
 * x2 = (z1 (inv a_w - inv a1) + z2 (inv a_w - inv a2) - 2 x1 tan a1) / (2 tan a2). */
double gr_design_zero_backlash_shift(int z1, int z2, double alpha1_rad, double alpha2_rad,
                                     double alpha_w_rad, double x1);

typedef struct {
    double x[GR_DESIGN_NVAR];
    gr_pair_spec pair;
    int valid;        /* geometry exists and the rating ran */
    char reason[160]; /* why not, when !valid */
    double mass_kg;
    double value[5];  /* a) .. e): lambda, eps, min s_a / m, d)'s smallest length [mm],
                       * min(S_F / S_Fmin, S_H / S_Hmin) */
    double limit[5];  /* the spec's minimum each is held to (d: 0, e: 1) */
    double margin[5]; /* value - limit, >= 0 holds (a) 0 when not required) */
    double violation; /* sum of the shortfalls, each in its unit above */
    int feasible;
    double lambda, contact_ratio, s_f, s_h;
} gr_design_candidate;

int gr_design_evaluate(const gr_design_spec *s, const double *x, gr_design_candidate *c);

#endif
