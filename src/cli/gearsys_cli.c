/* src/cli/gearsys_cli.c: what `gearrig sweep` and `gearrig orbit` share.
 *
 * Both load a gear config, build the dimensionless model at its [operating] point (Table 4)
 * and set Omega when --omega is given; both integrate at the tolerances that Poincare
 * classification needs. Measured on both designs at Table 4, Omega 0.5-2.5 in 9 points
 * (constant torque): at rtol 1e-7 every point read quasi-periodic (return distances 1.5-6
 * times the same-point tolerance: solver noise); at 1e-8 one period-1 orbit read period-2
 * (residuals up to 0.96); at 1e-9 all period-1 with residuals below 0.31, in 0.25 s a point
 * (1e-10: 1.3 s, residuals below 0.3).
 */
#include "cli.h"

#include "gearrig/error.h"

#include <math.h>
#include <stdlib.h>

const gr_ode_cfg cli_gearsys_ode = {.method = GR_ODE_ADAMS, .rtol = 1e-9, .atol = 1e-9,
                                    .fixed_point = true};

int
cli_gearsys_open(const char *config, gr_gearsys_param which, double omega, bool hold_power,
                 cli_gearsys *out)
{
    out->mesh = NULL;
    if (gr_gearset_load(config, &out->gs) != GR_OK)
        return GR_EINVAL;
    int rc = gr_dyn_params_from_gearset(&out->gs, NULL, &out->p, &out->mesh);
    if (rc != GR_OK) {
        gr_mesh_destroy(out->mesh);
        out->mesh = NULL;
        return gr_error_prefix(rc, "%s", config);
    }
    gr_gearsys_init(&out->g, &out->p, which, &cli_gearsys_ode, &out->sys);
    if (hold_power && (rc = gr_gearsys_set_power(&out->g, out->gs.power_w)) != GR_OK) {
        gr_mesh_destroy(out->mesh);
        out->mesh = NULL;
        return rc;
    }
    if (!isnan(omega) && (rc = gr_gearsys_set(&out->g, GR_GEARSYS_SPEED, omega)) != GR_OK) {
        gr_mesh_destroy(out->mesh);
        out->mesh = NULL;
        return rc;
    }
    return GR_OK;
}

void
cli_gearsys_close(cli_gearsys *s)
{
    gr_mesh_destroy(s->mesh);
    s->mesh = NULL;
}
