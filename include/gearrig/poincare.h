/* include/gearrig/poincare.h: periodically forced systems, their Poincare section and the
 * classification of the motion (period-n, quasi-periodic, chaotic).
 *
 * A system is a generic ODE dy/dt = f(t, y) of n states, T-periodic in t (a forcing period
 * T: the mesh period of the gear model, or any stroboscopic interval of an autonomous
 * system), given as a struct of callbacks and a user pointer so that the gear dynamics plugs
 * in as one more system beside the test systems (docs/sweeps.md). Optional parts:
 * - root functions of switching surfaces (a clearance boundary |x| = b): the integrator
 *   stops there and restarts at order 1 (gearrig/ode.h);
 * - next_break: times known in advance where f jumps in t (a contact change at a known
 *   mesh phase): the integrator stops exactly there and restarts;
 * - set_param and user_size: one parameter to sweep. The sweep engine copies the user
 *   struct (user_size bytes, a shallow copy: what it points to must stay read-only) for
 *   each chain and each Lyapunov estimate, then sets the parameter on the copy, so threads
 *   never share mutable state.
 *
 * A gr_flow is one trajectory of a system (the CVODE wrapper plus roots and breaks);
 * gr_poincare_flow_advance() lands exactly at tout. gr_poincare_run() integrates a transient of
 * whole periods, then samples the state exactly at t = t0 + k T (stop times, never the
 * nearest step) and classifies the samples (gr_poincare_classify): see the rules beside the
 * functions below and in docs/sweeps.md.
 */
#ifndef GEARRIG_POINCARE_H
#define GEARRIG_POINCARE_H

#include "gearrig/ode.h"

#include <stdbool.h>
#include <stddef.h>

/* The longest period gr_poincare_classify() looks for by default (the issue asks for at least 16).
 */
#define GR_PERIOD_MAX_DEFAULT 16

typedef struct {
    size_t n;             /* number of states, >= 1 */
    gr_ode_rhs_fn rhs;    /* f(t, y) */
    size_t nroots;        /* switching surfaces watched (0: none) */
    gr_ode_root_fn roots; /* g_i(t, y), nroots values; NULL when nroots = 0 */
    /* The next time strictly after t where f jumps in t, or INFINITY (NULL: none). The
     * pieces are [t_k, t_k+1): f at t_k is the new piece's; the flow evaluates f no later
     * than one ulp before t_k+1 while integrating the piece that ends there. */
    double (*next_break)(const void *user, double t);
    /* The forcing period T [units of t] for the parameter set in user; NULL: `period`. */
    double (*period_of)(const void *user);
    double period; /* T when period_of is NULL, > 0 */
    double t0;     /* phase of the section: samples at t0 + k T */
    /* Set the swept parameter in a (copied) user struct; GR_OK or an error (out of range). */
    int (*set_param)(void *user, double value);
    size_t user_size;       /* bytes of *user, copied per chain/estimate (0: no sweeps) */
    const char *param_name; /* CSV header of the parameter, with its unit ("Omega") */
    /* The unit of t as it ends a CSV header ("s"; "tau" for dimensionless time), giving
     * lambda_max_per_<unit>, forcing_period_<unit>, t_<unit>; NULL: "time". */
    const char *time_unit;
    const char *const *state_names; /* n CSV headers with units ("x_m"); NULL: y0, y1, ... */
    const double *scale;            /* n typical magnitudes for distances (Lyapunov); NULL: all 1 */
    /* Derived outputs written beside the states in a sweep's points CSV (the gear model's
     * DTE of Eq. 11, which is not a state): nout values of outputs(t, y) for the parameter
     * set in user; 0 / NULL: none. They are not used to classify. */
    size_t nout;
    int (*outputs)(double t, const double *y, double *out, const void *user);
    const char *const *output_names; /* nout CSV headers with units; NULL: out0, ... */
    gr_ode_cfg ode;                  /* integrator settings */
} gr_system;

/* The period for the parameter currently set in user. */
double gr_poincare_system_period(const gr_system *sys, const void *user);

/* ---- one trajectory ---- */

typedef struct gr_flow gr_flow;

/* NULL with a message on a bad system or an integrator set-up failure. user is borrowed. */
gr_flow *gr_poincare_flow_create(const gr_system *sys, void *user, double t0, const double *y0);

/* Integrate to tout (>= the current time; equal is a no-op), through any roots and breaks,
 * and leave the state there in y (n values). GR_ESOLVER names the time reached. */
int gr_poincare_flow_advance(gr_flow *f, double tout, double *y);

/* Restart at (t, y) after a jump the caller made (a renormalisation, a new parameter). */
int gr_poincare_flow_reset(gr_flow *f, double t, const double *y);

double gr_poincare_flow_time(const gr_flow *f);
void gr_poincare_flow_get_stats(const gr_flow *f, gr_ode_stats *out);
void gr_poincare_flow_destroy(gr_flow *f); /* NULL is a no-op */

/* ---- sampling and classification ---- */

typedef enum {
    GR_MOTION_PERIODIC = 0,  /* the samples repeat with a period p <= period_max */
    GR_MOTION_QUASIPERIODIC, /* bounded, not repeating, not chaotic (see gr_poincare_classify) */
    GR_MOTION_CHAOTIC,       /* positive largest Lyapunov exponent (or the neighbour rule) */
    GR_MOTION_UNSETTLED,     /* the samples were still converging: lengthen the transient */
    /* lambda_max clearly negative (below -max(lambda_zero, 3 se)), so not a torus, but no
     * period p <= the longest looked for within the same-point tolerance (issue 15): an orbit
     * whose period or noise the window cannot resolve. Never written quasi-periodic. */
    GR_MOTION_UNRESOLVED,
    GR_MOTION_FAILED /* the integration failed (message kept by the caller) */
} gr_motion;

/* "periodic", "quasi-periodic", "chaotic", "unsettled", "unresolved", "failed" */
const char *gr_poincare_motion_name(gr_motion m);

typedef struct {
    long transient_periods; /* periods integrated and discarded first, >= 0 */
    long sample_periods;    /* Poincare samples taken, >= 2 * period_max */
    int period_max;         /* longest period looked for, 1..64; 0: GR_PERIOD_MAX_DEFAULT */
    /* Two samples are the same point when every component differs by at most
     * period_rtol * (the size of that component's motion over the sampled periods: its
     * peak-to-peak extent, or its largest magnitude where that is larger, since a state
     * resting at a fixed point has no extent)
     * + period_atol_factor * (the integrator's absolute tolerance of that component).
     * 0: the defaults 1e-5 and 100 (docs/sweeps.md gives the reasoning). */
    double period_rtol;
    double period_atol_factor;
    /* Unsettled when the return distance shrank by more than this factor between the first
     * and the last third of the samples (0: 0.1). */
    double settle_ratio;
    /* Chaotic when the largest Lyapunov exponent per period exceeds this and three of its
     * standard errors (0: 0.01, e^1 of growth over 100 periods); without an exponent, when
     * the nearest-neighbour stretching rate per period exceeds nu_chaos (0: 0.1). */
    double lambda_zero_per_period;
    double nu_chaos;
} gr_poincare_cfg;

typedef struct {
    gr_motion motion;
    int period;           /* p for GR_MOTION_PERIODIC, else 0 */
    bool settled;         /* false: the return distances were still shrinking */
    double residual;      /* largest return distance at `period` (or the best p tried),
                           * in units of the same-point tolerance: <= 1 means repeating */
    double trend;         /* return distance, last third over first third (median ratio) */
    double nu_per_period; /* nearest-neighbour stretching rate [1/period] (NaN if unused) */
    bool lambda_used;     /* a Lyapunov exponent decided chaotic vs quasi-periodic */
} gr_class;

/* Samples of one run: count x n values, row-major, taken at t0 + (transient + k) T, and
 * the peak-to-peak extent and largest magnitude of each state over the sampled periods
 * (from the samples and 3 more stops per period, at T/4, T/2 and 3T/4), which scale the
 * tolerances. */
typedef struct {
    size_t n, count;
    double *pts;    /* count * n */
    double *extent; /* n: peak to peak */
    double *peak;   /* n: largest magnitude */
    double t_first; /* time of the first sample */
    double period;  /* T used */
} gr_poincare;

/* The most periods one point may integrate, transient and samples together: the gear model
 * runs about 600 mesh periods per CPU second on the 2026 test machine (20,000 periods of
 * `gearrig sweep` took 32 s), so 1e6 is about half an hour per point, three orders of
 * magnitude beyond the defaults (300 + 100); more is refused rather than left running for
 * days (`--transient-periods 1e9`). */
#define GR_POINCARE_MAX_PERIODS 1000000L

/* Fill in the defaults of zero fields and check the ranges (GR_EINVAL names the field;
 * transient + sample periods at most GR_POINCARE_MAX_PERIODS). */
int gr_poincare_cfg_check(gr_poincare_cfg *cfg);

/* From the flow's current state, at a time t0 + j T: the transient, then the samples
 * into *out (allocated here; free with gr_poincare_free). The flow is left at the last
 * sample (the last row of pts), where the next point of a sweep continues. */
int gr_poincare_run(gr_flow *f, double period, const gr_poincare_cfg *cfg, gr_poincare *out);

/* The same run with dense samples beside the Poincare ones, for a close look at one point
 * (`gearrig orbit`: time history, phase portrait, spectrum): per_period samples a period at
 * t1 + (k + j / per_period) T, j = 0 being the Poincare sample k, over sample_periods
 * whole periods (the record goes on per_period - 1 samples past the last Poincare sample,
 * where the flow is then left). sample(t, y, ctx) is called at each in time order; its
 * error stops the run. The Poincare samples, their extent and so the classification's
 * tolerances are those gr_poincare_run gives on the same flow. */
typedef struct {
    long per_period; /* >= 1 */
    int (*sample)(double t, const double *y, void *ctx);
    void *ctx;
} gr_poincare_dense;

int gr_poincare_run_dense(gr_flow *f, double period, const gr_poincare_cfg *cfg,
                          const gr_poincare_dense *dense, gr_poincare *out);
void gr_poincare_free(gr_poincare *p);

/* Classify samples. lambda_per_period / lambda_se_per_period: the largest Lyapunov
 * exponent and its standard error per period when computed, NaN otherwise. The rules, in
 * order: (1) periodic with the smallest p <= period_max whose every return distance
 * |y_{k+p} - y_k| is within the same-point tolerance; (2) unsettled when the smallest
 * median return distance over p still falls by more than settle_ratio across the window;
 * (3) with an exponent: chaotic if lambda > bar = max(lambda_zero, 3 se); below -bar (a
 * sink, no torus) periodic with the smallest p <= count / 2 (at most 64) that repeats
 * within the tolerance, else unresolved; quasi-periodic only when |lambda| <= bar;
 * (4) without: the nearest-neighbour rule, chaotic if the mean log stretching of
 * nearest sample pairs over one period exceeds nu_chaos, else quasi-periodic (which
 * includes periods longer than period_max, which a window without an exponent cannot
 * tell apart). The sweep engine re-tests an unresolved point's period with the tolerance
 * widened to the integrator's measured scatter on the orbit (gr_poincare_scatter). */
int gr_poincare_classify(const gr_poincare *p, const gr_system *sys, const gr_poincare_cfg *cfg,
                         double lambda_per_period, double lambda_se_per_period, gr_class *out);

/* The same-point tolerance of each state (n values into tol) that gr_classify uses:
 * period_rtol * max(extent_i, peak_i) + period_atol_factor * atol_i (cfg checked). */
void gr_poincare_tolerance(const gr_poincare *p, const gr_system *sys, const gr_poincare_cfg *cfg,
                           double *tol);

/* The longest lag rule (3) tries on a sink: half the samples (so that every point of the
 * cycle is compared with its return at least once), at most this. */
#define GR_PERIOD_MAX_SINK 64

/* The smallest lag p, 1 <= p <= lag_max (<= count / 2), at which every return distance
 * |y_{k+p},i - y_k,i| is within tol_i; 0 when none is. *residual (may be NULL): the largest
 * return distance at p in units of tol (at the lag with the smallest median when none
 * repeats). */
int gr_poincare_period_within(const gr_poincare *p, const double *tol, int lag_max,
                              double *residual);

/* The integrator's scatter on an orbit, measured: from (t, x0), `periods` periods on two
 * flows, one at the system's tolerances and one at a tenth of them (rtol at least 1e-14),
 * and per state the largest difference between the two at the samples t + k T, into
 * sigma (n values). The finer flow's error is about a tenth of the coarser one's, so sigma
 * is the coarser flow's own error on this orbit to about 10 %: the scatter of its Poincare
 * samples about the orbit, which no fixed fraction of a state's size can know (a small
 * velocity component inherits the error of the large ones). GR_EINVAL when rtol is already
 * 1e-14; GR_ESOLVER when a flow fails. user is borrowed (the parameter already set).
 * later (periods x n values, may be NULL): the coarser flow's samples, the orbit's next
 * `periods` Poincare samples at the system's own tolerances. */
int gr_poincare_scatter(const gr_system *sys, void *user, double t, const double *x0, double period,
                        long periods, double *sigma, double *later);

/* The nearest-neighbour stretching rate of rule (4) [1/period]: for each sample k < count - 1,
 * its nearest sample j < count - 1 (j != k, the smallest j among equal distances) among
 * those farther than 1 in the scaled distance sqrt(sum_i ((y_k,i - y_j,i) / tol_i)^2), and
 * the mean of log(|y_k+1 - y_j+1| / |y_k - y_j|) over the pairs whose later distance is
 * positive; NaN when none is. tol: n positive scales. O(count log count) for the sets a
 * section holds (a k-d tree; poincare.c). */
double gr_poincare_neighbour_stretching(const gr_poincare *p, const double *tol);

#endif
