/* src/solve/sdof_model.c: an SDOF config as a swept system (gearrig/sdof.h), for what
 * `gearrig sweep`, `gearrig orbit` and `gearrig map` do with the single-degree-of-freedom
 * pair beside the 6-DOF gear model.
 *
 * The kind of a config is read from the file (`[model] kind = sdof`), not from a command's
 * flag: a file that holds the SDOF keys cannot be run as a gear pair by a forgotten option,
 * and a gear config stays as it was (it has no [model] section). The file is then loaded
 * against the SDOF schema, so that a bad key is refused naming file, line and key as any
 * config is (config.h). The defaults below are assumptions, stated in the schema's help
 * and in docs/sweeps.md: no stiffness variation (k_a = 0, its phase 0), and the integrator
 * of tests/test_sdof.c (Adams, rtol 1e-10, atol 1e-12 in units of half the backlash),
 * tight because the period test compares Poincare samples at 1e-5 of their extent.
 */
#include "gearrig/sdof.h"

#include "gearrig/config.h"
#include "gearrig/error.h"
#include "gearrig/hash.h"
#include "gearrig/units.h"

#include <math.h>
#include <string.h>

#define REQ GR_KEY_REQUIRED

static const gr_key_spec schema[] = {
    {"model", "kind", GR_KEY_CHOICE, REQ, 0, 0, "sdof",
     "the model: sdof (a gear config has no [model] section)"},
    {"model", "name", GR_KEY_TEXT, 0, 0, 0, NULL, "the name outputs give it (default SDOF)"},
    {"sdof", "zeta", GR_KEY_REAL, REQ | GR_KEY_MAX_OPEN, 0, 1, NULL, "damping ratio zeta"},
    {"sdof", "f_mean", GR_KEY_REAL, REQ, -1e3, 1e3, NULL,
     "mean load F_m (over k_mean times half the backlash)"},
    {"sdof", "f_amp", GR_KEY_REAL, REQ, 0, 1e3, NULL, "alternating excitation F_a"},
    {"sdof", "omega", GR_KEY_REAL, REQ | GR_KEY_MIN_OPEN | GR_KEY_MAX_OPEN, 0, 100, NULL,
     "excitation over natural frequency Omega"},
    {"sdof", "k_amp", GR_KEY_REAL, GR_KEY_MAX_OPEN, 0, 1, NULL,
     "stiffness harmonic k_a (default 0, assumed: constant stiffness)"},
    {"sdof", "phi_k_rad", GR_KEY_REAL, 0, -10, 10, NULL,
     "phase of the stiffness harmonic [rad] (default 0, assumed)"},
    {"integrator", "method", GR_KEY_CHOICE, 0, 0, 0, "adams|bdf", "CVODE's method (default adams)"},
    {"integrator", "rtol", GR_KEY_REAL, 0, 1e-14, 1e-2, NULL, "relative tolerance (default 1e-10)"},
    {"integrator", "atol", GR_KEY_REAL, GR_KEY_MIN_OPEN, 0, 1, NULL,
     "absolute tolerance, in half backlashes (default 1e-12)"},
};

#define NSCHEMA (sizeof schema / sizeof schema[0])

void
gr_sdof_schema_write(FILE *f)
{
    for (size_t i = 0; i < NSCHEMA; i++) {
        const gr_key_spec *k = &schema[i];
        char sec[32];
        snprintf(sec, sizeof sec, "[%s]", k->section);
        fprintf(f, "%-12s %-10s %-8s", sec, k->key, k->flags & REQ ? "required" : "optional");
        if (k->type == GR_KEY_CHOICE)
            fprintf(f, " %-22s", k->choices);
        else if (k->type == GR_KEY_REAL) {
            char range[64];
            snprintf(range, sizeof range, "%c%g, %g%c", k->flags & GR_KEY_MIN_OPEN ? '(' : '[',
                     k->min, k->max, k->flags & GR_KEY_MAX_OPEN ? ')' : ']');
            fprintf(f, " %-22s", range);
        } else
            fprintf(f, " %-22s", "text");
        fprintf(f, "  %s\n", k->help);
    }
}

int
gr_model_kind_of(const char *config, gr_model_kind *out)
{
    char kind[64];
    int line;
    *out = GR_MODEL_GEAR;
    if (gr_config_peek(config, "model", "kind", kind, sizeof kind, &line) != GR_OK)
        return GR_OK; /* the gear loader opens it again and says why it cannot */
    if (line == 0)
        return GR_OK;
    if (strcmp(kind, "sdof") != 0)
        return gr_error(GR_EINVAL,
                        "%s:%d: kind in [model] must be sdof (a gear config has no [model] "
                        "section): '%s'",
                        config, line, kind);
    *out = GR_MODEL_SDOF;
    return GR_OK;
}

/* An optional real, its default when absent. */
static double
real_or(const gr_config *c, const char *section, const char *key, double dflt)
{
    double v = dflt;
    if (gr_config_has(c, section, key))
        gr_config_real(c, section, key, &v);
    return v;
}

static int
sdof_outputs(double tau, const double *y, double *out, const void *user)
{
    const gr_sdof *s = user;
    return gr_sdof_measure(s, tau, y, 2.0 * GR_PI / s->omega, out);
}

static const char *const output_names[GR_SDOF_NMEASURE] = {
    "x_bar_min_next_period", "x_bar_max_next_period", "gap_fraction_next_period",
    "back_flank_fraction_next_period"};

int
gr_sdof_model_load(const char *config, gr_sdof_param which, gr_sdof_model *out)
{
    memset(out, 0, sizeof *out);
    if ((unsigned)which > GR_SDOF_STIFF_AMP)
        return gr_error(GR_EINVAL, "unknown parameter of the SDOF model: '%d'", (int)which);
    gr_config *c = gr_config_create(config, schema, NSCHEMA);
    if (!c)
        return gr_error_code();
    gr_sdof *s = &out->s;
    const char *name = "SDOF";
    if (gr_config_has(c, "model", "name"))
        gr_config_text(c, "model", "name", &name);
    snprintf(out->name, sizeof out->name, "%s", name);
    /* required keys are there (the load checked), in range */
    gr_config_real(c, "sdof", "zeta", &s->zeta);
    gr_config_real(c, "sdof", "f_mean", &s->f_mean);
    gr_config_real(c, "sdof", "f_amp", &s->f_amp);
    gr_config_real(c, "sdof", "omega", &s->omega);
    s->k_amp = real_or(c, "sdof", "k_amp", 0.0);
    s->phi_k = real_or(c, "sdof", "phi_k_rad", 0.0);
    s->param = which;
    int method = 0;
    if (gr_config_has(c, "integrator", "method"))
        gr_config_choice(c, "integrator", "method", &method);
    gr_ode_cfg ode = {.method = method == 1 ? GR_ODE_BDF : GR_ODE_ADAMS,
                      .rtol = real_or(c, "integrator", "rtol", 1e-10),
                      .atol = real_or(c, "integrator", "atol", 1e-12),
                      .time_name = "tau"};
    gr_config_destroy(c);
    gr_sdof_init(s, &ode, &out->sys);
    out->sys.nout = GR_SDOF_NMEASURE;
    out->sys.outputs = sdof_outputs;
    out->sys.output_names = output_names;
    return GR_OK;
}

void
gr_sdof_model_start(const gr_sdof_model *m, double *y0)
{
    y0[0] = 1.0 + m->s.f_mean;
    y0[1] = 0.0;
}

int
gr_sdof_model_check_range(const gr_sdof_model *m, const gr_sweep_cfg *cfg)
{
    char first_error[512] = "";
    for (long i = 0; i < cfg->steps; i++) {
        gr_sdof probe = m->s;
        if (gr_sdof_set(&probe, m->s.param, gr_sweep_param(cfg, i)) == GR_OK)
            return GR_OK;
        if (i == 0)
            snprintf(first_error, sizeof first_error, "%s", gr_error_msg());
    }
    return gr_error(GR_EINVAL, "%s", first_error);
}

int
gr_sdof_model_tag(const gr_sdof_model *m, const char *config, char *tag, size_t cap)
{
    char hex[17];
    if (gr_hash_file(config, hex) != GR_OK)
        return gr_error_code();
    const gr_sdof *s = &m->s;
    snprintf(tag, cap,
             "model=sdof config_fnv1a64=%s omega_base=%.17g zeta_base=%.17g f_mean=%.17g "
             "f_amp_base=%.17g k_amp_base=%.17g phi_k_rad=%.17g rtol=%.17g atol=%.17g",
             hex, s->omega, s->zeta, s->f_mean, s->f_amp, s->k_amp, s->phi_k, s->ode.rtol,
             s->ode.atol);
    return GR_OK;
}

gr_sweep_journal *
gr_sdof_model_journal_open(const gr_sdof_model *m, const char *config, const char *path,
                           gr_sweep_cfg *cfg, char *used, size_t cap)
{
    char tag[1024];
    if (gr_sdof_model_tag(m, config, tag, sizeof tag) != GR_OK)
        return NULL;
    if (gr_sweep_mpi_size() > 1)
        snprintf(used, cap, "%s.%d", path, gr_sweep_mpi_rank());
    else
        snprintf(used, cap, "%s", path);
    cfg->journal_tag = tag;
    gr_sweep_journal *jr = gr_sweep_journal_open(used, &m->sys, cfg);
    cfg->journal_tag = NULL;
    return jr;
}
