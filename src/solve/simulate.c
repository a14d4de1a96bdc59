/* src/solve/simulate.c: the time loop of the gear model: switches, roots, transient, record.
 *
 * The integration always stops exactly at the next of: a switching time of the mesh
 * (t = (n + s_k) T_mesh for the phases of gr_dynamics_switch_fractions), a sample time, the end
 * of the current stretch. At a switching time the solver restarts (its multistep history
 * would otherwise straddle the jump); at a root (a clearance boundary) ode.c restarts it.
 *
 * Divergence: without damping or friction nothing takes energy out, and the parametric
 * excitation of the mesh can pump it in without bound. The state then grows until CVODE
 * gives up (too much work, after a long run, with a state of 1e300). Instead, after every
 * stretch of integration the displacements are compared with the static equilibrium: one
 * beyond cfg->diverge_m (many tooth depths) plus ten times the largest static displacement
 * stops the run at once and says so. The second term: the start uses the mean stiffness, so
 * under a huge load the first swing about the true equilibrium is of the order of the
 * static deflection itself, and that is no divergence.
 */
#include "gearrig/simulate.h"

#include "gearrig/error.h"
#include "gearrig/units.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SWITCHES 4

typedef struct {
    const gr_dyn_params *p;
    const gr_sim_cfg *cfg;
    gr_ode *ode;
    double wn;                      /* time scale of the dimensionless form (1 when dimensional) */
    double t;                       /* physical time [s] */
    double y[GR_DYN_NSTATE];        /* physical state */
    double y_static[GR_DYN_NSTATE]; /* the static equilibrium it started from */
    double diverge_m;               /* divergence bound of check_divergence [m]; 0: none */
    double switches[MAX_SWITCHES];
    size_t nswitch;
    double t_mesh;
    long backlash_roots, bearing_roots;
    double t_limit;        /* the next switch, in the integrator's time */
    bool probed;           /* the work bound of gr_sim_cfg has been checked */
    double steps_estimate; /* its estimate, once made */
} run;

/* The right-hand side seen from the left of the next switch: a step that ends exactly on
 * the switch must be computed with the stiffness and friction of the piece it belongs to,
 * not the next one's (at t = t_limit the mesh already reads the new contact state). */
/* The root functions, on the physical state (the dimensionless one scaled back). */
static int
roots_of(double t, const double *y, double *g, void *user)
{
    const run *r = user;
    if (!r->cfg->nondimensional)
        return gr_dynamics_roots(t, y, g, (void *)(uintptr_t)r->p);
    double yp[GR_DYN_NSTATE];
    gr_dynamics_from_nd(r->p, y, yp);
    return gr_dynamics_roots(t / r->wn, yp, g, (void *)(uintptr_t)r->p);
}

static int
rhs_left(double t, const double *y, double *ydot, void *user)
{
    const run *r = user;
    double te = t < r->t_limit ? t : nextafter(r->t_limit, -INFINITY);
    return r->cfg->nondimensional ? gr_dynamics_rhs_nd(te, y, ydot, (void *)(uintptr_t)r->p)
                                  : gr_dynamics_rhs(te, y, ydot, (void *)(uintptr_t)r->p);
}

/* A restart costs about 20-50 steps (the climb from order 1 back to 5, docs/performance.md);
 * where a pair passes P the right-hand side does not jump unless friction makes it
 * (gr_dynamics_jumps_at_pitch_point), so that phase is no switch then: the solver steps
 * across it on its error control. The phase is the one gr_dynamics_switch_fractions puts
 * last, -path_start / p_b (mod 1). */
static void
drop_pitch_point_switch(const gr_dyn_params *p, run *r)
{
    const gr_pair_geom *g = &p->geom;
    if (gr_dynamics_jumps_at_pitch_point(p) || !(g->path_start_m < 0.0 && g->path_end_m > 0.0))
        return;
    double cross = -g->path_start_m / g->base_pitch_m;
    cross -= floor(cross);
    double leave = (g->path_end_m - g->path_start_m) / g->base_pitch_m;
    leave -= floor(leave);
    if (fabs(cross) < 1e-12 || fabs(cross - leave) < 1e-12)
        return; /* P where a pair enters or leaves: that switch stays */
    size_t out = 0;
    for (size_t i = 0; i < r->nswitch; i++)
        if (!(fabs(r->switches[i] - cross) < 1e-12))
            r->switches[out++] = r->switches[i];
    r->nswitch = out;
}

static double
next_switch(const run *r, double t)
{
    double n = floor(t / r->t_mesh);
    double best = INFINITY;
    for (int k = 0; k <= 1; k++)
        for (size_t i = 0; i < r->nswitch; i++) {
            double ts = (n + k + r->switches[i]) * r->t_mesh;
            /* Strictly ahead, by more than rounding, so that a switch is passed once. */
            if (ts > t * (1.0 + 1e-13) + 1e-15 && ts < best)
                best = ts;
        }
    return best;
}

static int
fail_with_state(const run *r, int rc)
{
    gr_dyn_out o;
    gr_dynamics_evaluate(r->p, r->t, r->y, &o);
    char why[1024];
    snprintf(why, sizeof why, "%s", gr_error_msg()); /* gr_error overwrites the buffer */
    return gr_error(rc,
                    "%s; state at t = %.9g s: x_p %.6g um, y_p %.6g um, x_g %.6g um, "
                    "y_g %.6g um, delta %.6g um, mesh force %.6g N",
                    why, r->t, r->y[GR_XP] * 1e6, r->y[GR_YP] * 1e6, r->y[GR_XG] * 1e6,
                    r->y[GR_YG] * 1e6, o.delta_m * 1e6, o.mesh_force_n);
}

/* GR_OK, or GR_ESOLVER when a displacement has left the static equilibrium by more than
 * cfg->diverge_m. The rotation q (index GR_Q) is a relative displacement along the line of
 * action [m] like the others. */
static int
check_divergence(const run *r)
{
    if (!(r->diverge_m > 0.0))
        return GR_OK;
    static const char *const names[GR_VXP] = {"x_p", "y_p", "x_g", "y_g", "q"};
    for (int i = 0; i < GR_VXP; i++) {
        double dev = fabs(r->y[i] - r->y_static[i]);
        if (dev > r->diverge_m || !isfinite(dev))
            return gr_error(GR_ESOLVER,
                            "the response diverges at t = %.6g s (undamped?): %s is "
                            "%.3g mm from the static equilibrium, beyond %.3g mm; damping, "
                            "bearing damping and friction are what remove energy: '%s'",
                            r->t, names[i], dev * 1e3, r->diverge_m * 1e3, names[i]);
    }
    return GR_OK;
}

/* Integrate to the physical time target, stopping at each switch on the way and
 * restarting there; between switches the target is an output time the solver may step
 * past (interpolated), with the next switch as its hard stop. */
static int
advance_to(run *r, double target)
{
    /* Times closer than this are one: a switch that falls on a sample time to within
     * rounding is taken at that time (CVODE refuses a step too short to start). */
    const double eps = 1e-9 * r->t_mesh;
    while (r->t < target - eps) {
        double ts = next_switch(r, r->t);
        bool at_switch = ts <= target + eps;
        double stop = at_switch && fabs(ts - target) > eps ? ts : target;
        double ybuf[GR_DYN_NSTATE], tr;
        if (stop - r->t <= eps) { /* a switch right where we stand: restart only */
            if (r->cfg->nondimensional)
                gr_dynamics_to_nd(r->p, r->y, ybuf);
            else
                memcpy(ybuf, r->y, sizeof ybuf);
            int rc = gr_ode_reinit(r->ode, gr_ode_time(r->ode), ybuf);
            if (rc != GR_OK)
                return fail_with_state(r, rc);
            r->t = stop;
            continue;
        }
        bool root;
        r->t_limit = ts * r->wn;
        int rc = at_switch ? gr_ode_advance(r->ode, stop * r->wn, &tr, ybuf, &root)
                           : gr_ode_advance_to(r->ode, stop * r->wn, ts * r->wn, &tr, ybuf, &root);
        if (r->cfg->nondimensional)
            gr_dynamics_from_nd(r->p, ybuf, r->y);
        else
            memcpy(r->y, ybuf, sizeof ybuf);
        r->t = tr / r->wn;
        if (rc != GR_OK && check_divergence(r) != GR_OK)
            return GR_ESOLVER; /* the failure is the divergence's doing: say that */
        if (rc != GR_OK)
            return fail_with_state(r, rc);
        if ((rc = check_divergence(r)) != GR_OK)
            return rc;
        if (root) {
            const int *which = gr_ode_roots_found(r->ode);
            for (int i = 0; i < GR_DYN_NROOTS; i++)
                if (which[i] && i < 2)
                    r->backlash_roots++;
                else if (which[i])
                    r->bearing_roots++;
            continue; /* ode.c restarted at the root */
        }
        r->t = stop; /* exact, whatever the scaling rounded */
        if (at_switch && (rc = gr_ode_reinit(r->ode, tr, ybuf)) != GR_OK)
            return fail_with_state(r, rc);
    }
    return GR_OK;
}

gr_sim_cfg
gr_simulate_cfg_from_gearset(const gr_gearset *gs)
{
    const gr_solver_settings *s = &gs->solver;
    gr_sim_cfg c = {
        /* Adams runs with fixed-point iteration: between switches the model is non-stiff at
         * the steps its sampling needs, and Newton's dense solves cost more than they save. */
        .ode = {.method = s->method == 1 ? GR_ODE_ADAMS : GR_ODE_BDF,
                .rtol = s->rtol,
                .atol = s->atol_m,
                .fixed_point = s->method == 1,
                .max_steps = s->max_steps},
        .fine_rate_hz = s->fine_rate_hz,
        .record_s = s->record_s,
        .settle_tol = s->settle_tol,
        .max_settle_s = s->max_settle_s,
        .max_steps_estimate = GR_SIM_MAX_STEPS_ESTIMATE,
        .diverge_m = GR_SIM_DIVERGE_DEPTHS
                     * fmax(gs->geom.pinion.tip_radius_m - gs->geom.pinion.root_radius_m,
                            gs->geom.wheel.tip_radius_m - gs->geom.wheel.root_radius_m),
    };
    return c;
}

/* The work bound of gr_sim_cfg, checked once the probe span has passed (in the transient or
 * early in the record, whichever holds it), and the progress call. */
static int
check_work(run *r, double t_max_s)
{
    const gr_sim_cfg *c = r->cfg;
    if (c->progress)
        c->progress(c->progress_ctx, r->t, t_max_s);
    if (r->probed || c->max_steps_estimate <= 0.0 || r->t < GR_SIM_PROBE_MESH_PERIODS * r->t_mesh)
        return GR_OK;
    r->probed = true;
    gr_ode_stats st;
    gr_ode_get_stats(r->ode, &st);
    double per_s = (double)st.steps / r->t;
    double est = per_s * c->record_s;
    r->steps_estimate = est;
    if (est > c->max_steps_estimate)
        return gr_error(GR_EINVAL,
                        "this run would take about %.2g solver steps for its %g s "
                        "record alone (%.3g per simulated second over the first %d mesh periods, "
                        "against about 1.6e5 for the CL-100 configs), beyond the limit of %.2g: "
                        "'%s'",
                        est, c->record_s, per_s, GR_SIM_PROBE_MESH_PERIODS, c->max_steps_estimate,
                        "solver steps");
    return GR_OK;
}

/* Run response periods until one changes the state by less than tol times its range. */
static int
settle(run *r, gr_sim_result *out)
{
    double period = gr_dynamics_response_period(r->p);
    out->response_period_s = period;
    double prev[GR_DYN_NSTATE];
    memcpy(prev, r->y, sizeof prev);
    for (int chunk = 0;; chunk++) {
        double lo[GR_DYN_NSTATE], hi[GR_DYN_NSTATE];
        for (int i = 0; i < GR_DYN_NSTATE; i++)
            lo[i] = hi[i] = r->y[i];
        /* Sample the range at 32 points of the period (the stops at switches come too). */
        double t_end = r->t + period;
        for (int k = 1; k <= 32; k++) {
            int rc = advance_to(r, k == 32 ? t_end : r->t + (t_end - r->t) / (33 - k));
            if (rc == GR_OK)
                rc = check_work(r, r->cfg->max_settle_s + r->cfg->record_s);
            if (rc != GR_OK)
                return rc;
            for (int i = 0; i < GR_DYN_NSTATE; i++) {
                lo[i] = fmin(lo[i], r->y[i]);
                hi[i] = fmax(hi[i], r->y[i]);
            }
        }
        /* worst: the largest change over the period, as a fraction of what may change.
         * A component may change by settle_tol of its range, or by what the solver itself
         * resolves (100 times its local tolerance: the error accumulated over a period),
         * whichever is larger; otherwise a component that hardly moves about a large mean
         * (a journal resting on its bearing) would demand more than the solver can give. */
        double worst = 0.0;
        for (int i = 0; i < GR_DYN_NSTATE; i++) {
            double unit = i < 5 ? 1.0 : r->p->w_mesh_rad_s;
            double noise = 100.0 * (r->cfg->ode.rtol * fabs(r->y[i]) + r->cfg->ode.atol * unit);
            double allowed = fmax(r->cfg->settle_tol * (hi[i] - lo[i]), noise);
            worst = fmax(worst, fabs(r->y[i] - prev[i]) / allowed);
        }
        memcpy(prev, r->y, sizeof prev);
        if (chunk >= 1 && worst <= 1.0) {
            out->settled = true;
            out->settle_s = r->t;
            return GR_OK;
        }
        if (r->t > r->cfg->max_settle_s) {
            /* Not periodic (impacts, chaos): record anyway, and say so. */
            out->settled = false;
            out->settle_s = r->t;
            out->unsettled_change = worst * r->cfg->settle_tol;
            return GR_OK;
        }
    }
}

/* The outputs of fine sample i, taken at its start from the physical state y there. */
static void
observe(run *r, gr_sim_result *out, size_t i, double t, const double *y, double *sum_f,
        double *sum_d)
{
    gr_dyn_out o;
    gr_dynamics_evaluate_forces(r->p, t, y, &o); /* no friction: the record keeps none of it */
    out->dte_m[i] = o.delta_m;
    out->mesh_force_n[i] = o.mesh_force_n;
    for (int c = 0; c < GR_NCH; c++)
        out->bearing_force_n[c][i] = o.bearing_force_n[c];
    out->contact_losses += o.pairs_loaded == 0;
    *sum_f += o.mesh_force_n;
    *sum_d += o.delta_m;
}

/* The record: the solver steps freely between switches (each one a stop time and a
 * restart) and the fine samples are read from its dense output between steps, instead of
 * stopping it at each of them (65536 a second). The virtual accelerometer of sample i is
 * the change of velocity over [t_i, t_i+1] divided by dt: the mean acceleration over the
 * interval (DESIGN.md: point samples of the jumping acceleration would alias). */
static int
record(run *r, gr_sim_result *out)
{
    size_t n = (size_t)llround(r->cfg->record_s * r->cfg->fine_rate_hz);
    double dt = 1.0 / r->cfg->fine_rate_hz;
    out->n = n;
    out->fs_hz = r->cfg->fine_rate_hz;
    out->t0_s = r->t;
    for (int c = 0; c < GR_NCH; c++) {
        out->accel_m_s2[c] = malloc(n * sizeof(double));
        out->bearing_force_n[c] = malloc(n * sizeof(double));
        if (!out->accel_m_s2[c] || !out->bearing_force_n[c])
            return gr_error(GR_ENOMEM, "out of memory for %zu samples: '%s'", n, "record");
    }
    out->dte_m = malloc(n * sizeof(double));
    out->mesh_force_n = malloc(n * sizeof(double));
    if (!out->dte_m || !out->mesh_force_n)
        return gr_error(GR_ENOMEM, "out of memory for %zu samples: '%s'", n, "record");
    long roots0 = r->backlash_roots, broots0 = r->bearing_roots;
    double t0 = r->t, sum_f = 0.0, sum_d = 0.0;
    double t_end = t0 + (double)n * dt;
    const double eps = 1e-9 * r->t_mesh; /* as in advance_to */
    double v0[GR_NCH];
    for (int c = 0; c < GR_NCH; c++)
        v0[c] = r->y[GR_VXP + c];
    observe(r, out, 0, t0, r->y, &sum_f, &sum_d);
    size_t i = 0; /* the sample whose interval ends next */
    while (i < n) {
        double ts = next_switch(r, r->t);
        bool at_switch = ts < t_end - eps; /* one within rounding of the end: stop there */
        double stop = at_switch ? ts : t_end;
        double ybuf[GR_DYN_NSTATE], tr = gr_ode_time(r->ode);
        bool root = false, reached = true;
        int rc = GR_OK;
        if (stop - r->t <= eps && at_switch) { /* a switch right where we stand: restart */
            if (r->cfg->nondimensional)
                gr_dynamics_to_nd(r->p, r->y, ybuf);
            else
                memcpy(ybuf, r->y, sizeof ybuf);
            if ((rc = gr_ode_reinit(r->ode, tr, ybuf)) != GR_OK)
                return fail_with_state(r, rc);
            r->t = stop;
            continue;
        }
        if (stop - r->t > eps) {
            r->t_limit = ts * r->wn;
            rc = gr_ode_step(r->ode, stop * r->wn, &tr, ybuf, &root);
            reached = !root && tr >= stop * r->wn;
        } else if (r->cfg->nondimensional) { /* at the end already, to rounding */
            gr_dynamics_to_nd(r->p, r->y, ybuf);
        } else {
            memcpy(ybuf, r->y, sizeof ybuf);
        }
        /* Every sample boundary the step passed; at the end, the last one too. */
        while (rc == GR_OK && i < n) {
            double tb = i + 1 == n ? t_end : t0 + (double)(i + 1) * dt;
            if (tb * r->wn > tr && !(reached && stop == t_end))
                break;
            double yb[GR_DYN_NSTATE], yp[GR_DYN_NSTATE];
            if ((rc = gr_ode_state_at(r->ode, fmin(tb * r->wn, tr), yb)) != GR_OK)
                break;
            if (r->cfg->nondimensional)
                gr_dynamics_from_nd(r->p, yb, yp);
            else
                memcpy(yp, yb, sizeof yp);
            for (int c = 0; c < GR_NCH; c++) {
                out->accel_m_s2[c][i] = (yp[GR_VXP + c] - v0[c]) / dt;
                v0[c] = yp[GR_VXP + c];
            }
            if (++i < n)
                observe(r, out, i, tb, yp, &sum_f, &sum_d);
        }
        if (r->cfg->nondimensional)
            gr_dynamics_from_nd(r->p, ybuf, r->y);
        else
            memcpy(r->y, ybuf, sizeof ybuf);
        r->t = tr / r->wn;
        if (rc == GR_OK)
            rc = check_work(r, t_end); /* the work bound, if the transient was too short */
        if (rc != GR_OK && check_divergence(r) != GR_OK)
            return GR_ESOLVER; /* the failure is the divergence's doing: say that */
        if (rc != GR_OK)
            return fail_with_state(r, rc);
        if ((rc = check_divergence(r)) != GR_OK)
            return rc;
        if (root) {
            const int *which = gr_ode_roots_found(r->ode);
            for (int k = 0; k < GR_DYN_NROOTS; k++)
                if (which[k] && k < 2)
                    r->backlash_roots++;
                else if (which[k])
                    r->bearing_roots++;
            continue; /* gr_ode_step restarts at the root */
        }
        if (reached) {
            r->t = stop; /* exact, whatever the scaling rounded */
            if (at_switch && (rc = gr_ode_reinit(r->ode, tr, ybuf)) != GR_OK)
                return fail_with_state(r, rc);
        }
    }
    out->mean_mesh_force_n = sum_f / (double)n;
    out->mean_dte_m = sum_d / (double)n;
    out->backlash_crossings = r->backlash_roots - roots0;
    out->bearing_crossings = r->bearing_roots - broots0;
    return GR_OK;
}

int
gr_simulate(const gr_dyn_params *p, const gr_sim_cfg *cfg, gr_sim_result *out)
{
    memset(out, 0, sizeof *out);
    if (!(cfg->fine_rate_hz > 0.0) || !(cfg->record_s > 0.0) || !(cfg->settle_tol > 0.0))
        return gr_error(GR_EINVAL,
                        "sampling rate, record length and settling tolerance must "
                        "be positive: '%g'",
                        cfg->fine_rate_hz);
    run r = {.p = p, .cfg = cfg, .wn = cfg->nondimensional ? gr_dynamics_wn(p) : 1.0};
    r.t_mesh = 2.0 * GR_PI / p->w_mesh_rad_s;
    r.nswitch = gr_dynamics_switch_fractions(p, r.switches, MAX_SWITCHES);
    if (p->k_const_N_per_m > 0.0)
        r.nswitch = 0; /* a constant stiffness has nothing to switch */
    drop_pitch_point_switch(p, &r);
    gr_dynamics_static_state(p, r.y);
    memcpy(r.y_static, r.y, sizeof r.y_static);
    double y_max = 0.0;
    for (int i = 0; i < GR_VXP; i++)
        y_max = fmax(y_max, fabs(r.y[i]));
    r.diverge_m = cfg->diverge_m > 0.0 ? cfg->diverge_m + 10.0 * y_max : 0.0;

    /* Tolerances per component: displacements atol, velocities atol * w_mesh (the fastest
     * forcing), both scaled like the state in the dimensionless form. */
    double atol[GR_DYN_NSTATE], y0[GR_DYN_NSTATE];
    double wn = gr_dynamics_wn(p);
    for (int i = 0; i < GR_DYN_NSTATE; i++) {
        double a = cfg->ode.atol * (i < 5 ? 1.0 : p->w_mesh_rad_s);
        atol[i] = cfg->nondimensional ? a / (GR_DYN_BC_M * (i < 5 ? 1.0 : wn)) : a;
    }
    gr_ode_cfg oc = cfg->ode;
    oc.atol_vec = atol;
    if (cfg->nondimensional)
        oc.time_name = "tau"; /* w_n t of Eq. (14) */
    /* Keep steps within a fraction of the mesh period so that no excitation is stepped over. */
    oc.max_step = r.t_mesh / 8.0 * r.wn;
    if (cfg->nondimensional)
        gr_dynamics_to_nd(p, r.y, y0);
    else
        memcpy(y0, r.y, sizeof y0);
    r.t_limit = INFINITY;
    /* Up front, before a step: the record alone takes at least 8 steps a mesh period
     * (max_step above), whatever the stiffness; the probe in check_work sees the rest. */
    double floor_steps = cfg->record_s * 8.0 / r.t_mesh;
    if (cfg->max_steps_estimate > 0.0 && floor_steps > cfg->max_steps_estimate) {
        out->steps_estimate = floor_steps;
        return gr_error(GR_EINVAL,
                        "this run would take at least %.2g solver steps for its %g s "
                        "record alone (8 a mesh period at %.6g Hz), beyond the limit of %.2g: "
                        "'%s'",
                        floor_steps, cfg->record_s, 1.0 / r.t_mesh, cfg->max_steps_estimate,
                        "solver steps");
    }
    r.ode = gr_ode_create(GR_DYN_NSTATE, rhs_left, &r, &oc, 0.0, y0);
    if (!r.ode)
        return GR_ESOLVER;
    int rc = gr_ode_set_roots(r.ode, GR_DYN_NROOTS, roots_of);
    if (rc == GR_OK)
        rc = settle(&r, out);
    if (rc == GR_OK)
        rc = record(&r, out);
    gr_ode_get_stats(r.ode, &out->stats);
    gr_ode_destroy(r.ode);
    out->steps_estimate = r.steps_estimate;
    if (rc != GR_OK)
        gr_simulate_result_free(out);
    return rc;
}

void
gr_simulate_result_free(gr_sim_result *r)
{
    for (int c = 0; c < GR_NCH; c++) {
        free(r->accel_m_s2[c]);
        free(r->bearing_force_n[c]);
        r->accel_m_s2[c] = r->bearing_force_n[c] = NULL;
    }
    free(r->dte_m);
    free(r->mesh_force_n);
    r->dte_m = r->mesh_force_n = NULL;
}
