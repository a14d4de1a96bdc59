/* include/gearrig/ode.h: an ODE integrator with root finding and exact stop times (CVODE).
 *
 * The dynamics, the sweeps and the Lyapunov estimates integrate dy/dt = f(t, y) with this
 * wrapper around SUNDIALS CVODE (BDF or Adams, Newton iteration with a dense linear
 * solver). It is built for non-smooth systems:
 * - gr_ode_advance() never steps past tout (it is CVODE's stop time), so a switching time
 *   known in advance (a contact change, a Poincare sample at t = n T) is reached exactly;
 * - root functions g_i(t, y) locate state-dependent switches (|delta| = b, a bearing
 *   clearance); at a root the solver stops there and is re-initialised, so it restarts at
 *   order 1 on the new side, where the same root is not found again;
 * - gr_ode_reinit() restarts it after any discontinuity the caller makes.
 * Every CVODE return value is checked; a failure is GR_ESOLVER with the time reached and
 * CVODE's own message. Statistics (steps, evaluations, failures, roots) accumulate over
 * re-initialisations.
 *
 * Ownership: gr_ode_create() copies y0 and cfg; free with gr_ode_destroy(). The rhs and
 * root callbacks get `user` back; they return 0 on success, > 0 for a recoverable failure
 * (CVODE retries a smaller step), < 0 to stop the integration.
 */
#ifndef GEARRIG_ODE_H
#define GEARRIG_ODE_H

#include <stdbool.h>
#include <stddef.h>

typedef int (*gr_ode_rhs_fn)(double t, const double *y, double *ydot, void *user);
typedef int (*gr_ode_root_fn)(double t, const double *y, double *g, void *user);

typedef enum {
    GR_ODE_BDF = 0, /* backward differentiation formulas, orders 1-5: stiff problems */
    GR_ODE_ADAMS    /* Adams-Moulton, orders 1-12: smooth non-stiff problems */
} gr_ode_method;

typedef struct {
    gr_ode_method method;
    double rtol;            /* relative tolerance, 1e-14 <= rtol <= 1e-2 */
    double atol;            /* absolute tolerance of every component, > 0 (units of y) */
    const double *atol_vec; /* or one per component (n values, each > 0); NULL: atol */
    long max_steps;         /* steps allowed per gr_ode_advance call; 0: 100000 */
    double max_step;        /* largest step [units of t]; 0: no limit */
    double init_step;       /* first step; 0: CVODE's estimate */
    bool fixed_point;       /* Adams only: fixed-point iteration, no Jacobian or linear
                               solves (non-stiff problems); default Newton + dense solver */
    const char *time_name;  /* what failure messages call t, without a unit ("tau" for a
                               dimensionless time; kept, so it must outlive the
                               solver); NULL: "t", in seconds */
} gr_ode_cfg;

typedef struct {
    long steps;          /* internal steps taken */
    long rhs_evals;      /* right-hand-side evaluations (including those for Jacobians) */
    long err_test_fails; /* local error test failures */
    long conv_fails;     /* nonlinear solver convergence failures */
    long root_evals;     /* root function evaluations */
    long roots_found;    /* stops at a root */
    long reinits;        /* restarts (after roots and by gr_ode_reinit) */
} gr_ode_stats;

typedef struct gr_ode gr_ode;

/* NULL with a message for a bad configuration (n = 0, tolerances out of range) or a CVODE
 * set-up failure (the failing function is named). */
gr_ode *gr_ode_create(size_t n, gr_ode_rhs_fn f, void *user, const gr_ode_cfg *cfg, double t0,
                      const double *y0);

/* Watch nroots root functions g (NULL, 0 to stop watching). */
int gr_ode_set_roots(gr_ode *o, size_t nroots, gr_ode_root_fn g);

/* Integrate from the current time to tout (> current time), stopping exactly at tout or
 * at the first root before it. On GR_OK, *t is the time reached and y (n values) the state
 * there; *root (may be NULL) tells whether a root stopped it, and gr_ode_roots_found()
 * which: +1 where g_i rose through zero, -1 where it fell, 0 elsewhere. On GR_ESOLVER, *t
 * and y hold the last point reached, and the message names that time. */
int gr_ode_advance(gr_ode *o, double tout, double *t, double *y, bool *root);

/* The same, but tout is an output time that the solver may step past (the state there is
 * CVODE's interpolant, accurate to the method's order), while tstop >= tout is a hard stop
 * it never passes (the next switch). Cheaper than stopping at every output. */
int gr_ode_advance_to(gr_ode *o, double tout, double tstop, double *t, double *y, bool *root);

/* One internal step of the solver, never past tstop (> current time): for reading a dense
 * output between steps with gr_ode_state_at() instead of stopping at every output time. On
 * GR_OK, *t is the time reached (tstop when the step got there) and y the state; *root (may
 * be NULL) tells whether a root ended the step at *t. The state of the step's interval
 * stays readable until the next call, which first restarts at a root (order 1). The roots
 * are watched by ode.c itself while it steps (CVODE's own rootfinding, unoptimised in Debian,
 * cost 8.6 % of a simulation); the first gr_ode_advance() after gr_ode_step() hands them
 * back to CVODE, which restarts the solver there (order 1) to set them up. */
int gr_ode_step(gr_ode *o, double tstop, double *t, double *y, bool *root);

/* The state at t within the last step (its interpolating polynomial, CVodeGetDky), into y
 * (n values). */
int gr_ode_state_at(gr_ode *o, double t, double *y);

const int *gr_ode_roots_found(const gr_ode *o); /* nroots values, from the last stop */

/* Restart at (t, y), at order 1, keeping the statistics. */
int gr_ode_reinit(gr_ode *o, double t, const double *y);

double gr_ode_time(const gr_ode *o);

/* The check of ode.c's own vector kernels (its header says why it has them) against the
 * SUNDIALS serial ones on vectors of n values, every special case of coefficients and
 * aliasing, and of its error weights against the serial operations CVODE's own weights are
 * made of: how many results differ in any bit (0 when all agree), or -1 when the check
 * could not be set up. For the tests. */
int gr_ode_vector_ops_check(size_t n);
void gr_ode_get_stats(const gr_ode *o, gr_ode_stats *out);
void gr_ode_destroy(gr_ode *o); /* NULL is a no-op */

#endif
