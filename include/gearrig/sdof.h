/* include/gearrig/sdof.h: the single-degree-of-freedom spur pair with backlash as a forced
 * system for sweeps (gearrig/poincare.h), the benchmark of the gear-dynamics literature
 * (Kahraman & Singh, J. Sound Vib. 142 (1990) 49-75), beside the 6-DOF model of gearsys.h.
 *
 * In dimensionless form, with the relative displacement x along the line of action over
 * half the backlash b, time tau = w_n t, w_n^2 = k_mean / m_e:
 *
 *     x'' + 2 zeta x' + k(tau) f(x) = F_m + F_a cos(Omega tau),
 *     k(tau) = 1 + k_a cos(Omega tau + phi_k),
 *     f(x) = x - 1 (x > 1, drive flank in contact), 0 (|x| <= 1, in the gap),
 *            x + 1 (x < -1, back flank in contact),
 *
 * F_m the mean load, F_a the alternating excitation (static transmission error times the
 * stiffness, as a force), k_a the mesh stiffness's first harmonic. The field is continuous
 * (f is), its derivative jumps at x = +-1: those are root functions, so the integrator
 * restarts there. The forcing period is T = 2 pi / Omega. The states are x and x'.
 */
#ifndef GEARRIG_SDOF_H
#define GEARRIG_SDOF_H

#include "gearrig/poincare.h"
#include "gearrig/sweep.h"

#include <stdio.h>

typedef enum {
    GR_SDOF_OMEGA = 0, /* Omega, the excitation over the natural frequency, > 0 */
    GR_SDOF_FORCE_AMP, /* F_a, >= 0 */
    GR_SDOF_ZETA,      /* zeta, [0, 1) */
    GR_SDOF_STIFF_AMP  /* k_a, [0, 1) so that k stays positive */
} gr_sdof_param;

typedef struct {
    double zeta;         /* damping ratio, [0, 1) */
    double f_mean;       /* F_m */
    double f_amp;        /* F_a */
    double k_amp;        /* k_a */
    double phi_k;        /* phase of the stiffness harmonic [rad] */
    double omega;        /* Omega */
    gr_sdof_param param; /* the swept one */
    gr_ode_cfg ode;      /* the integrator settings of gr_sdof_measure (set by gr_sdof_init) */
} gr_sdof;

/* The system of s (sweep parameter s->param, "Omega", "F_a", "zeta" or "k_a"), integrator
 * settings ode (Adams at 1e-10 is what the tests use), also copied into s->ode. Without
 * derived outputs; gr_sdof_model_load adds the measures below as outputs. */
void gr_sdof_init(gr_sdof *s, const gr_ode_cfg *ode, gr_system *sys);
/* Set one parameter, checking its range (GR_EINVAL naming it). */
int gr_sdof_set(gr_sdof *s, gr_sdof_param which, double value);
/* f(x), the backlash's piecewise-linear restoring function. */
double gr_sdof_restoring(double x);
/* The right-hand side (gr_ode_rhs_fn; user is a const gr_sdof). */
int gr_sdof_rhs(double tau, const double *y, double *ydot, void *user);

/* "omega", "force-amp", "zeta", "stiff-amp" (the words of `gearrig sweep --param`) -> the
 * enum; GR_EINVAL naming the word otherwise. */
int gr_sdof_param_parse(const char *word, gr_sdof_param *out);
const char *gr_sdof_param_word(gr_sdof_param p);  /* "omega", ... */
const char *gr_sdof_param_label(gr_sdof_param p); /* "Omega", "F_a", "zeta", "k_a" */
double gr_sdof_get(const gr_sdof *s, gr_sdof_param which);

/* ---- what the motion does between the Poincare samples ----
 * Over a span of tau from (tau0, y0): the lowest and highest x (at the roots of x' = 0 and
 * the ends, so exact to the integrator's tolerance, not to a sampling grid), the fraction
 * of the span with |x| <= 1 (the teeth apart, in the gap: the SDOF model's contact loss)
 * and the fraction with x < -1 (the back flank struck), the switching times found as roots
 * of x = +-1. Integrated with s->ode. */
enum { GR_SDOF_X_MIN, GR_SDOF_X_MAX, GR_SDOF_GAP, GR_SDOF_BACK, GR_SDOF_NMEASURE };
int gr_sdof_measure(const gr_sdof *s, double tau0, const double *y0, double span,
                    double out[GR_SDOF_NMEASURE]);

/* ---- an SDOF config as a swept system (sdof_model.c) ----
 * A config is an SDOF one when it says so: `[model] kind = sdof`; a gear config has no
 * [model] section. The keys (docs/sweeps.md; gr_sdof_schema):
 *   [model]      kind = sdof (required), name (text; default "SDOF")
 *   [sdof]       zeta, f_mean, f_amp, omega (required); k_amp, phi_k_rad (default 0)
 *   [integrator] method = adams|bdf (default adams), rtol (default 1e-10), atol (1e-12)
 * Every chain of a sweep starts at rest on the drive flank, x = 1 + F_m, x' = 0. */
typedef enum { GR_MODEL_GEAR = 0, GR_MODEL_SDOF } gr_model_kind;

/* The kind of config: GR_MODEL_GEAR without a [model] section (and for "-", which can be
 * read only once, and a file that cannot be opened: the gear loader then says why);
 * GR_MODEL_SDOF with `[model] kind = sdof`; GR_EINVAL naming file, line and value for
 * another kind. */
int gr_model_kind_of(const char *config, gr_model_kind *out);

/* The schema's keys, one line each with its range and default, for --schema and docs. */
void gr_sdof_schema_write(FILE *f);

typedef struct {
    char name[64]; /* [model] name */
    gr_sdof s;     /* the base point, its swept parameter set by which */
    gr_system sys; /* with the measures as its derived outputs over each sampled period */
} gr_sdof_model;

/* Load config and build the swept system of parameter which; GR_EINVAL naming the file,
 * line and key of a bad value. */
int gr_sdof_model_load(const char *config, gr_sdof_param which, gr_sdof_model *out);
/* At rest on the drive flank: y0 = (1 + F_m, 0). */
void gr_sdof_model_start(const gr_sdof_model *m, double *y0);
/* GR_OK when one value of cfg's range lies in the domain of m's swept parameter, else
 * GR_EINVAL with the first value's message (gr_gearsys_model_check_range's rule). */
int gr_sdof_model_check_range(const gr_sdof_model *m, const gr_sweep_cfg *cfg);
/* A sweep's journal (sweep.h) at path (path.RANK under MPI with more than one rank; the path
 * used into used), its first line holding the config's FNV-1a hash and the base point
 * beside cfg's settings: a journal of another config or base point is refused. */
gr_sweep_journal *gr_sdof_model_journal_open(const gr_sdof_model *m, const char *config,
                                             const char *path, gr_sweep_cfg *cfg, char *used,
                                             size_t cap);
/* The tag of that journal's first line (and of a map's): the config's hash and base point. */
int gr_sdof_model_tag(const gr_sdof_model *m, const char *config, char *tag, size_t cap);

#endif
