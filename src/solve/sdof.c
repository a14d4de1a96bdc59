/* src/solve/sdof.c: the single-degree-of-freedom spur pair with backlash (Kahraman & Singh,
 * J. Sound Vib. 142 (1990) 49-75) as a forced system for the sweep engine: the equation,
 * its switching surfaces x = +-1, the swept parameter (gearrig/sdof.h), and the measures of
 * the motion between Poincare samples (extremes, time in the gap and on the back flank),
 * found from roots, not read off a sampling grid. */
#include "gearrig/sdof.h"

#include "gearrig/error.h"
#include "gearrig/ode.h"
#include "gearrig/units.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

double
gr_sdof_restoring(double x)
{
    return x > 1.0 ? x - 1.0 : x < -1.0 ? x + 1.0 : 0.0;
}

int
gr_sdof_rhs(double tau, const double *y, double *ydot, void *user)
{
    const gr_sdof *s = user;
    double k = 1.0 + s->k_amp * cos(s->omega * tau + s->phi_k);
    ydot[0] = y[1];
    ydot[1] = s->f_mean + s->f_amp * cos(s->omega * tau) - 2.0 * s->zeta * y[1]
              - k * gr_sdof_restoring(y[0]);
    return 0;
}

/* x = +1 and x = -1: where f's slope changes (contact is lost or made). */
static int
sdof_roots(double tau, const double *y, double *g, void *user)
{
    (void)tau;
    (void)user;
    g[0] = y[0] - 1.0;
    g[1] = y[0] + 1.0;
    return 0;
}

static double
sdof_period(const void *user)
{
    return 2.0 * GR_PI / ((const gr_sdof *)user)->omega;
}

int
gr_sdof_set(gr_sdof *s, gr_sdof_param which, double value)
{
    switch (which) {
    case GR_SDOF_OMEGA:
        if (!(value > 0.0 && value < 100.0))
            return gr_error(GR_EINVAL, "Omega must be in (0, 100): '%g'", value);
        s->omega = value;
        return GR_OK;
    case GR_SDOF_FORCE_AMP:
        if (!(value >= 0.0 && isfinite(value)))
            return gr_error(GR_EINVAL, "F_a must be finite and >= 0: '%g'", value);
        s->f_amp = value;
        return GR_OK;
    case GR_SDOF_ZETA:
        if (!(value >= 0.0 && value < 1.0))
            return gr_error(GR_EINVAL, "zeta must be in [0, 1): '%g'", value);
        s->zeta = value;
        return GR_OK;
    case GR_SDOF_STIFF_AMP:
        if (!(value >= 0.0 && value < 1.0))
            return gr_error(GR_EINVAL, "k_a must be in [0, 1): '%g'", value);
        s->k_amp = value;
        return GR_OK;
    }
    return gr_error(GR_EINVAL, "unknown parameter of the SDOF pair: '%d'", (int)which);
}

static int
sdof_set_param(void *user, double value)
{
    gr_sdof *s = user;
    return gr_sdof_set(s, s->param, value);
}

static const char *const sdof_state_names[] = {"x_bar", "x_bar_dot"};
static const char *const param_words[] = {"omega", "force-amp", "zeta", "stiff-amp"};
static const char *const param_labels[] = {"Omega", "F_a", "zeta", "k_a"};

int
gr_sdof_param_parse(const char *word, gr_sdof_param *out)
{
    for (int i = 0; i < 4; i++)
        if (word && strcmp(word, param_words[i]) == 0) {
            *out = (gr_sdof_param)i;
            return GR_OK;
        }
    return gr_error(GR_EINVAL,
                    "unknown parameter of the SDOF model (omega, force-amp, zeta or "
                    "stiff-amp): '%s'",
                    word ? word : "");
}

const char *
gr_sdof_param_word(gr_sdof_param p)
{
    return (unsigned)p < 4 ? param_words[p] : "param";
}

const char *
gr_sdof_param_label(gr_sdof_param p)
{
    return (unsigned)p < 4 ? param_labels[p] : "param";
}

double
gr_sdof_get(const gr_sdof *s, gr_sdof_param which)
{
    switch (which) {
    case GR_SDOF_OMEGA: return s->omega;
    case GR_SDOF_FORCE_AMP: return s->f_amp;
    case GR_SDOF_ZETA: return s->zeta;
    case GR_SDOF_STIFF_AMP: return s->k_amp;
    }
    return NAN;
}

/* ---- measures ---- */

enum { ON_DRIVE, IN_GAP, ON_BACK };

/* x = +1, x = -1 (the region changes), x' = 0 (an extreme of x). */
static int
measure_roots(double tau, const double *y, double *g, void *user)
{
    (void)tau;
    (void)user;
    g[0] = y[0] - 1.0;
    g[1] = y[0] + 1.0;
    g[2] = y[1];
    return 0;
}

/* The region the motion is in or about to enter from (x, x'): on a boundary the velocity
 * says which side it goes to. */
static int
region_of(double x, double v)
{
    if (x > 1.0 || (x == 1.0 && v > 0.0))
        return ON_DRIVE;
    if (x < -1.0 || (x == -1.0 && v < 0.0))
        return ON_BACK;
    return IN_GAP;
}

int
gr_sdof_measure(const gr_sdof *s, double tau0, const double *y0, double span,
                double out[GR_SDOF_NMEASURE])
{
    if (!(span > 0.0 && isfinite(span)))
        return gr_error(GR_EINVAL, "the span of a measure must be positive: '%g'", span);
    /* gr_ode_create takes a mutable user; the right-hand side only reads it */
    gr_ode *o = gr_ode_create(2, gr_sdof_rhs, (void *)(uintptr_t)s, &s->ode, tau0, y0);
    if (!o)
        return gr_error_code();
    int rc = gr_ode_set_roots(o, 3, measure_roots);
    double t = tau0, tend = tau0 + span, y[2] = {y0[0], y0[1]}, in[3] = {0.0, 0.0, 0.0};
    double lo = y0[0], hi = y0[0];
    int region = region_of(y0[0], y0[1]);
    while (rc == GR_OK && t < tend) {
        double t1;
        bool root = false;
        if ((rc = gr_ode_advance(o, tend, &t1, y, &root)) != GR_OK)
            break;
        in[region] += t1 - t;
        lo = fmin(lo, y[0]);
        hi = fmax(hi, y[0]);
        if (root) {
            const int *r = gr_ode_roots_found(o);
            if (r[0])
                region = r[0] > 0 ? ON_DRIVE : IN_GAP;
            else if (r[1])
                region = r[1] > 0 ? IN_GAP : ON_BACK;
        }
        t = t1;
    }
    gr_ode_destroy(o);
    out[GR_SDOF_X_MIN] = lo;
    out[GR_SDOF_X_MAX] = hi;
    out[GR_SDOF_GAP] = in[IN_GAP] / span;
    out[GR_SDOF_BACK] = in[ON_BACK] / span;
    return rc;
}

void
gr_sdof_init(gr_sdof *s, const gr_ode_cfg *ode, gr_system *sys)
{
    s->ode = *ode;
    *sys = (gr_system){.n = 2,
                       .rhs = gr_sdof_rhs,
                       .nroots = 2,
                       .roots = sdof_roots,
                       .period_of = sdof_period,
                       .period = 2.0 * GR_PI / s->omega,
                       .set_param = sdof_set_param,
                       .user_size = sizeof *s,
                       .param_name = gr_sdof_param_label(s->param),
                       .time_unit = "tau",
                       .state_names = sdof_state_names,
                       .ode = *ode};
}
