/* src/solve/poincare.c: one trajectory of a forced system, its Poincare samples at
 * t = t0 + k T, and the classification of the motion from them.
 *
 * The flow drives the CVODE wrapper through the system's root functions (it restarts
 * there by itself) and through the known break times, where it stops exactly and restarts
 * at order 1 so that no step straddles a jump in f. Samples are stop times of the
 * integrator, so each is the state at t0 + k T to the integrator's tolerance, not an
 * interpolation between steps. The classification rules are stated in
 * include/gearrig/poincare.h and argued in docs/sweeps.md.
 */
#include "gearrig/poincare.h"

#include "gearrig/error.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* Roots found at one time without the time moving: a trajectory sliding along a switching
 * surface (or a Zeno sequence) would otherwise stop the integrator forever. */
#define GR_FLOW_MAX_STILL_ROOTS 100

struct gr_flow {
    const gr_system *sys;
    void *user;
    gr_ode *ode;
    double *y;    /* the state at the current time */
    double t_end; /* end of the current piece of f (the next break), or INFINITY */
};

/* CVODE's last step before a stop time evaluates f at the stop time itself. At a break that
 * is the first instant of the next piece (pieces are [t_k, t_k+1)), so f would be the
 * wrong side's; each step ending there then fails its error test until it is tiny (tens
 * of failures per break, measured). Within a piece, f is evaluated at most one ulp before
 * its end: the left limit. */
static double
in_piece(const gr_flow *f, double t)
{
    return t >= f->t_end ? nextafter(f->t_end, -INFINITY) : t;
}

static int
flow_rhs(double t, const double *y, double *ydot, void *data)
{
    gr_flow *f = data;
    return f->sys->rhs(in_piece(f, t), y, ydot, f->user);
}

static int
flow_roots(double t, const double *y, double *g, void *data)
{
    gr_flow *f = data;
    return f->sys->roots(in_piece(f, t), y, g, f->user);
}

double
gr_poincare_system_period(const gr_system *sys, const void *user)
{
    return sys->period_of ? sys->period_of(user) : sys->period;
}

const char *
gr_poincare_motion_name(gr_motion m)
{
    switch (m) {
    case GR_MOTION_PERIODIC: return "periodic";
    case GR_MOTION_QUASIPERIODIC: return "quasi-periodic";
    case GR_MOTION_CHAOTIC: return "chaotic";
    case GR_MOTION_UNSETTLED: return "unsettled";
    case GR_MOTION_UNRESOLVED: return "unresolved";
    case GR_MOTION_FAILED: return "failed";
    }
    return "unknown";
}

gr_flow *
gr_poincare_flow_create(const gr_system *sys, void *user, double t0, const double *y0)
{
    if (sys->n == 0 || !sys->rhs) {
        gr_error(GR_EINVAL, "a system needs states and a right-hand side: '%zu'", sys->n);
        return NULL;
    }
    if (sys->nroots && !sys->roots) {
        gr_error(GR_EINVAL, "root functions missing for %zu roots: '%s'", sys->nroots, "roots");
        return NULL;
    }
    gr_flow *f = calloc(1, sizeof *f);
    double *y = calloc(sys->n, sizeof *y);
    if (!f || !y) {
        free(f);
        free(y);
        gr_error(GR_ENOMEM, "out of memory for a flow of %zu states: '%s'", sys->n, "flow");
        return NULL;
    }
    f->sys = sys;
    f->user = user;
    f->y = y;
    memcpy(f->y, y0, sys->n * sizeof *y0);
    f->t_end = INFINITY;
    gr_ode_cfg oc = sys->ode;
    if (!oc.time_name)
        oc.time_name = sys->time_unit; /* a failure names the system's own time */
    f->ode = gr_ode_create(sys->n, flow_rhs, f, &oc, t0, y0);
    if (!f->ode || (sys->nroots && gr_ode_set_roots(f->ode, sys->nroots, flow_roots) != GR_OK)) {
        gr_poincare_flow_destroy(f);
        return NULL;
    }
    return f;
}

int
gr_poincare_flow_advance(gr_flow *f, double tout, double *y)
{
    const gr_system *sys = f->sys;
    double t = gr_ode_time(f->ode);
    if (tout < t)
        return gr_error(GR_EINVAL, "output time %.17g is before the current time %.17g: '%s'", tout,
                        t, "gr_poincare_flow_advance");
    int still = 0;
    while (t < tout) {
        double stop = tout;
        bool at_break = false;
        if (sys->next_break) {
            double tb = sys->next_break(f->user, t);
            if (!(tb > t))
                return gr_error(GR_EINVAL, "next break time %.17g is not after t = %.17g: '%s'", tb,
                                t, "next_break");
            if (tb <= tout) {
                stop = tb;
                at_break = true;
            }
            f->t_end = tb;
        }
        bool root = false;
        double tr = t;
        int rc = gr_ode_advance(f->ode, stop, &tr, f->y, &root);
        if (rc != GR_OK)
            return rc;
        still = (root && tr == t) ? still + 1 : 0;
        if (still > GR_FLOW_MAX_STILL_ROOTS)
            return gr_error(GR_ESOLVER,
                            "stuck on a switching surface at t = %.17g (sliding or "
                            "Zeno motion): '%s'",
                            tr, "roots");
        t = tr;
        /* At a root the wrapper has restarted already; at a break (tout included) the jump
         * in f is just ahead, so restart now and no step straddles it. */
        if (at_break && !root && t == stop) {
            rc = gr_ode_reinit(f->ode, t, f->y);
            if (rc != GR_OK)
                return rc;
        }
    }
    memcpy(y, f->y, sys->n * sizeof *y);
    return GR_OK;
}

int
gr_poincare_flow_reset(gr_flow *f, double t, const double *y)
{
    memcpy(f->y, y, f->sys->n * sizeof *y);
    return gr_ode_reinit(f->ode, t, y);
}

double
gr_poincare_flow_time(const gr_flow *f)
{
    return gr_ode_time(f->ode);
}

void
gr_poincare_flow_get_stats(const gr_flow *f, gr_ode_stats *out)
{
    gr_ode_get_stats(f->ode, out);
}

void
gr_poincare_flow_destroy(gr_flow *f)
{
    if (!f)
        return;
    gr_ode_destroy(f->ode);
    free(f->y);
    free(f);
}

/* ---- sampling ---- */

int
gr_poincare_cfg_check(gr_poincare_cfg *cfg)
{
    if (cfg->period_max == 0)
        cfg->period_max = GR_PERIOD_MAX_DEFAULT;
    if (cfg->period_rtol == 0.0)
        cfg->period_rtol = 1e-5;
    if (cfg->period_atol_factor == 0.0)
        cfg->period_atol_factor = 100.0;
    if (cfg->settle_ratio == 0.0)
        cfg->settle_ratio = 0.1;
    if (cfg->lambda_zero_per_period == 0.0)
        cfg->lambda_zero_per_period = 0.01;
    if (cfg->nu_chaos == 0.0)
        cfg->nu_chaos = 0.1;
    if (cfg->period_max < 1 || cfg->period_max > 64)
        return gr_error(GR_EINVAL, "longest period out of range [1, 64]: '%d'", cfg->period_max);
    if (cfg->transient_periods < 0)
        return gr_error(GR_EINVAL, "transient periods must not be negative: '%ld'",
                        cfg->transient_periods);
    if (cfg->sample_periods < 2L * cfg->period_max)
        return gr_error(GR_EINVAL,
                        "sample periods must be at least twice the longest period "
                        "looked for (%d): '%ld'",
                        cfg->period_max, cfg->sample_periods);
    if (cfg->transient_periods > GR_POINCARE_MAX_PERIODS - cfg->sample_periods
        || cfg->sample_periods > GR_POINCARE_MAX_PERIODS)
        return gr_error(GR_EINVAL,
                        "transient and sample periods together exceed %.0e per point "
                        "(the gear model integrates about 600 periods per second here: %.0e "
                        "periods would take about %.2g hours per point): '%ld + %ld'",
                        (double)GR_POINCARE_MAX_PERIODS,
                        (double)cfg->transient_periods + (double)cfg->sample_periods,
                        ((double)cfg->transient_periods + (double)cfg->sample_periods) / 600.0
                            / 3600.0,
                        cfg->transient_periods, cfg->sample_periods);
    if (!(cfg->period_rtol > 0.0 && cfg->period_rtol < 1.0))
        return gr_error(GR_EINVAL, "period tolerance out of range (0, 1): '%g'", cfg->period_rtol);
    if (!(cfg->period_atol_factor >= 0.0 && isfinite(cfg->period_atol_factor)))
        return gr_error(GR_EINVAL,
                        "period absolute tolerance factor must not be negative: "
                        "'%g'",
                        cfg->period_atol_factor);
    if (!(cfg->settle_ratio > 0.0 && cfg->settle_ratio < 1.0))
        return gr_error(GR_EINVAL, "settle ratio out of range (0, 1): '%g'", cfg->settle_ratio);
    if (!(cfg->lambda_zero_per_period > 0.0 && isfinite(cfg->lambda_zero_per_period)))
        return gr_error(GR_EINVAL, "zero-exponent threshold must be positive: '%g'",
                        cfg->lambda_zero_per_period);
    if (!(cfg->nu_chaos > 0.0 && isfinite(cfg->nu_chaos)))
        return gr_error(GR_EINVAL, "neighbour stretching threshold must be positive: '%g'",
                        cfg->nu_chaos);
    return GR_OK;
}

void
gr_poincare_free(gr_poincare *p)
{
    if (!p)
        return;
    free(p->pts);
    free(p->extent);
    free(p->peak);
    p->pts = p->extent = p->peak = NULL;
    p->count = 0;
}

static void
widen(double *lo, double *hi, const double *y, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (y[i] < lo[i])
            lo[i] = y[i];
        if (y[i] > hi[i])
            hi[i] = y[i];
    }
}

/* The stops inside period k - 1 (k >= 1, before the sample at t1 + k T): the quarters
 * that measure the extent, merged with the dense samples j / per_period (a stop that is
 * both is made once). Quarter times are computed as without dense sampling, so that a
 * sweep's numbers do not depend on whether dense sampling exists. */
static int
stops_inside(gr_flow *f, double t1, double period, size_t k, const gr_poincare_dense *dense,
             double *lo, double *hi, double *y)
{
    const size_t n = f->sys->n;
    long per = dense ? dense->per_period : 4, j = 1;
    int q = 1, rc = GR_OK;
    while (rc == GR_OK && (q < 4 || (dense && j < per))) {
        /* compare j / per with q / 4 exactly: j * 4 against q * per */
        bool quarter = q < 4 && (!dense || j >= per || (long)q * per <= j * 4);
        bool sample = dense && j < per && (q >= 4 || j * 4 <= (long)q * per);
        double frac = quarter ? q / 4.0 : (double)j / (double)per;
        rc = gr_poincare_flow_advance(f, t1 + ((double)(k - 1) + frac) * period, y);
        if (rc == GR_OK && quarter)
            widen(lo, hi, y, n);
        if (rc == GR_OK && sample)
            rc = dense->sample(gr_poincare_flow_time(f), y, dense->ctx);
        q += quarter;
        j += sample;
    }
    return rc;
}

/* With dense sampling: the period after the last sample, so that the record holds whole
 * periods. */
static int
dense_tail(gr_flow *f, double t1, double period, size_t m, const gr_poincare_dense *dense,
           double *y)
{
    int rc = GR_OK;
    for (long j = 1; j < dense->per_period && rc == GR_OK; j++) {
        rc = gr_poincare_flow_advance(
            f, t1 + ((double)(m - 1) + (double)j / (double)dense->per_period) * period, y);
        if (rc == GR_OK)
            rc = dense->sample(gr_poincare_flow_time(f), y, dense->ctx);
    }
    return rc;
}

int
gr_poincare_run(gr_flow *f, double period, const gr_poincare_cfg *cfg, gr_poincare *out)
{
    return gr_poincare_run_dense(f, period, cfg, NULL, out);
}

int
gr_poincare_run_dense(gr_flow *f, double period, const gr_poincare_cfg *cfg,
                      const gr_poincare_dense *dense, gr_poincare *out)
{
    const size_t n = f->sys->n;
    memset(out, 0, sizeof *out);
    if (!(period > 0.0 && isfinite(period)))
        return gr_error(GR_EINVAL, "forcing period must be positive: '%g'", period);
    if (cfg->sample_periods < 1 || cfg->transient_periods < 0)
        return gr_error(GR_EINVAL,
                        "sample periods must be positive and transient periods not "
                        "negative: '%ld'",
                        cfg->sample_periods);
    if (dense && (dense->per_period < 1 || !dense->sample))
        return gr_error(GR_EINVAL,
                        "dense sampling needs samples per period and a callback: "
                        "'%ld'",
                        dense->per_period);
    const size_t m = (size_t)cfg->sample_periods;
    out->n = n;
    out->period = period;
    out->pts = malloc(m * n * sizeof *out->pts);
    out->extent = malloc(n * sizeof *out->extent);
    out->peak = malloc(n * sizeof *out->peak);
    double *lo = malloc(2 * n * sizeof *lo);
    double *y = malloc(n * sizeof *y);
    if (!out->pts || !out->extent || !out->peak || !lo || !y) {
        free(lo);
        free(y);
        gr_poincare_free(out);
        return gr_error(GR_ENOMEM, "out of memory for %zu Poincare samples: '%s'", m, "samples");
    }
    double *hi = lo + n;
    const double ts = gr_poincare_flow_time(f);
    int rc = GR_OK;
    memcpy(y, f->y, n * sizeof *y);
    /* One stop per period: every advance stays well inside the integrator's step limit. */
    for (long k = 1; k <= cfg->transient_periods && rc == GR_OK; k++)
        rc = gr_poincare_flow_advance(f, ts + (double)k * period, y);
    const double t1 = ts + (double)cfg->transient_periods * period;
    out->t_first = t1;
    for (size_t i = 0; i < n; i++)
        lo[i] = hi[i] = y[i];
    for (size_t k = 0; k < m && rc == GR_OK; k++) {
        if (k > 0) {
            /* Three stops inside the period measure the orbit's extent, which sets the
             * scale of the same-point tolerance (a period-1 orbit has one sample). */
            rc = stops_inside(f, t1, period, k, dense, lo, hi, y);
            if (rc == GR_OK)
                rc = gr_poincare_flow_advance(f, t1 + (double)k * period, y);
        }
        if (rc == GR_OK && dense)
            rc = dense->sample(gr_poincare_flow_time(f), y, dense->ctx);
        widen(lo, hi, y, n);
        memcpy(out->pts + k * n, y, n * sizeof *y);
        out->count = k + 1;
    }
    if (rc == GR_OK && dense)
        rc = dense_tail(f, t1, period, m, dense, y);
    for (size_t i = 0; i < n; i++) {
        out->extent[i] = hi[i] - lo[i];
        out->peak[i] = fmax(fabs(hi[i]), fabs(lo[i]));
    }
    free(lo);
    free(y);
    if (rc != GR_OK)
        gr_poincare_free(out);
    return rc;
}

/* ---- classification ---- */

static int
cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of v[0..n) (n >= 1); reorders v. */
static double
median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Return distance of sample k after p periods, in units of the same-point tolerance. */
static double
return_distance(const gr_poincare *p, const double *tol, size_t k, size_t lag)
{
    const double *a = p->pts + k * p->n, *b = p->pts + (k + lag) * p->n;
    double worst = 0.0;
    for (size_t i = 0; i < p->n; i++) {
        double d = fabs(b[i] - a[i]) / tol[i];
        if (d > worst || isnan(d))
            worst = d;
    }
    return worst;
}

static double
distance(const gr_poincare *p, const double *tol, size_t a, size_t b)
{
    double s = 0.0;
    for (size_t i = 0; i < p->n; i++) {
        double d = (p->pts[a * p->n + i] - p->pts[b * p->n + i]) / tol[i];
        s += d * d;
    }
    return sqrt(s);
}

/* ---- nearest neighbours outside the same-point ball ----
 *
 * The neighbour rule needs, for each sample k < m - 1, the sample j < m - 1, j != k,
 * nearest to it in tolerance units among those farther than 1 (nearer ones are the same
 * point), the smallest j among equal distances. Searching all pairs is O(m^2): 200,000
 * samples took 786 s. A k-d tree gives the same j in O(log m) per query for the sets a
 * section holds (points on a curve, a torus, a strange attractor: of low dimension).
 *
 * The tree is implicit: idx holds the samples, each range [lo, hi) is a node whose point
 * is idx[mid], mid = lo + (hi - lo) / 2, split on dimension dim[mid] at that point's
 * coordinate, with [lo, mid) no greater and (mid, hi) no smaller along it. The search
 * (Friedman, Bentley and Finkel, ACM TOMS 3 (1977) 209, with Arya and Mount's incremental
 * distance) keeps, per dimension, how far the query lies outside the current cell, and
 * enters the far side of a split only when that bound does not exceed the best distance so
 * far. Each candidate's distance is computed by distance() itself, and each bound from the
 * same per-component terms, (a_i - b_i) / tol_i: rounding is monotonic, so a term of a
 * point beyond the split is never smaller than the split's own term, and only the order of
 * the sums differs, by a few ulps, which the margin of the prune test covers. The pair
 * chosen, hence the sum below, is the brute force's bit for bit (tested against it in
 * test_poincare.c).
 *
 * Worst case: the points within distance 1 of a query are visited though never chosen, so
 * a section of m samples all within a few tolerances of one another costs O(m^2) still;
 * such a section is periodic and never reaches this rule. */

typedef struct {
    const gr_poincare *p;
    const double *tol;
    size_t *idx;        /* samples 0 .. m - 2 in tree order */
    unsigned char *dim; /* dim[mid]: the split dimension of the node whose point is idx[mid] */
    double *off;        /* per dimension: how far the query lies outside the cell, scaled */
    size_t k;           /* the query */
    size_t best;        /* its nearest so far (m: none) */
    double dbest;
} nn_tree;

static double
key(const nn_tree *t, size_t i, size_t d)
{
    return t->p->pts[i * t->p->n + d];
}

static void
swap_idx(size_t *a, size_t *b)
{
    size_t x = *a;
    *a = *b;
    *b = x;
}

/* Reorder idx[lo, hi) so that idx[kth] holds the element of that rank along d, with no
 * greater key before it and no smaller after (quickselect with a three-way partition, so
 * that runs of equal keys cannot stall it). */
static void
select_kth(nn_tree *t, size_t lo, size_t hi, size_t kth, size_t d)
{
    size_t *idx = t->idx;
    while (hi - lo > 1) {
        double a = key(t, idx[lo], d), b = key(t, idx[lo + (hi - lo) / 2], d),
               c = key(t, idx[hi - 1], d);
        double pv = a < b ? (b < c ? b : a < c ? c : a) : (a < c ? a : b < c ? c : b);
        size_t lt = lo, i = lo, gt = hi;
        while (i < gt) {
            double v = key(t, idx[i], d);
            if (v < pv)
                swap_idx(&idx[lt++], &idx[i++]);
            else if (v > pv)
                swap_idx(&idx[i], &idx[--gt]);
            else
                i++;
        }
        if (kth < lt)
            hi = lt;
        else if (kth >= gt)
            lo = gt;
        else
            return;
    }
}

static void
build(nn_tree *t, size_t lo, size_t hi)
{
    const size_t n = t->p->n;
    while (hi - lo >= 2) {
        size_t d = 0;
        double widest = -1.0;
        for (size_t i = 0; i < n; i++) { /* split where the cell is widest, in tolerances */
            double lo_v = INFINITY, hi_v = -INFINITY;
            for (size_t r = lo; r < hi; r++) {
                double v = key(t, t->idx[r], i);
                lo_v = fmin(lo_v, v);
                hi_v = fmax(hi_v, v);
            }
            double w = (hi_v - lo_v) / t->tol[i];
            if (w > widest) {
                widest = w;
                d = i;
            }
        }
        size_t mid = lo + (hi - lo) / 2;
        select_kth(t, lo, hi, mid, d);
        t->dim[mid] = (unsigned char)d;
        build(t, lo, mid);
        lo = mid + 1; /* the right half by iteration */
    }
}

static void
consider(nn_tree *t, size_t j)
{
    if (j == t->k)
        return;
    double d = distance(t->p, t->tol, t->k, j);
    if (d > 1.0 && (d < t->dbest || (d == t->dbest && j < t->best))) {
        t->dbest = d;
        t->best = j;
    }
}

/* rd: the squared lower bound on the distance from the query to the cell [lo, hi). */
static void
search(nn_tree *t, size_t lo, size_t hi, double rd)
{
    if (lo >= hi)
        return;
    size_t mid = lo + (hi - lo) / 2, j = t->idx[mid];
    consider(t, j);
    if (hi - lo == 1)
        return;
    size_t d = t->dim[mid];
    double diff = (t->p->pts[t->k * t->p->n + d] - t->p->pts[j * t->p->n + d]) / t->tol[d];
    bool left = diff < 0.0; /* the query is before the split: [lo, mid) is the near side */
    search(t, left ? lo : mid + 1, left ? mid : hi, rd);
    double old = t->off[d];
    double far = rd - old * old + diff * diff;
    /* A relative margin of 1e-9 on the squared distance: far more than the few ulps by which
     * a sum in another order can differ, so no equal or nearer point is pruned. */
    if (!(far <= t->dbest * t->dbest * (1.0 + 1e-9)))
        return;
    t->off[d] = diff;
    search(t, left ? mid + 1 : lo, left ? hi : mid, far);
    t->off[d] = old;
}

/* The same choice by trying every pair: for sections holding a non-finite value, which
 * the tree's ordering cannot take, and when memory for the tree runs out. */
static size_t
nearest_brute(const gr_poincare *p, const double *tol, size_t k, double *dbest)
{
    const size_t m = p->count;
    size_t best = m;
    *dbest = INFINITY;
    for (size_t j = 0; j + 1 < m; j++) {
        if (j == k)
            continue;
        double d = distance(p, tol, k, j);
        if (d > 1.0 && d < *dbest) {
            *dbest = d;
            best = j;
        }
    }
    return best;
}

/* Mean log stretching over one period of nearest-neighbour pairs of samples (distances in
 * tolerance units; pairs within the same-point tolerance are skipped): an estimate of the
 * largest exponent per period from the section alone, after Rosenstein et al., Physica D
 * 65 (1993) 117, with a look-ahead of one period. NaN when no pair qualifies. */
double
gr_poincare_neighbour_stretching(const gr_poincare *p, const double *tol)
{
    const size_t m = p->count, n = p->n;
    if (m < 2)
        return NAN;
    bool finite = n <= 255; /* dim[] holds a dimension in a byte */
    for (size_t i = 0; finite && i < m * n; i++)
        finite = isfinite(p->pts[i]);
    nn_tree t = {.p = p, .tol = tol};
    if (finite) {
        t.idx = malloc((m - 1) * sizeof *t.idx);
        t.dim = malloc(m - 1);
        t.off = calloc(n, sizeof *t.off);
    }
    bool tree = finite && t.idx && t.dim && t.off;
    if (tree) {
        for (size_t i = 0; i + 1 < m; i++)
            t.idx[i] = i;
        build(&t, 0, m - 1);
    }
    double sum = 0.0;
    size_t used = 0;
    for (size_t k = 0; k + 1 < m; k++) {
        size_t best;
        double dbest;
        if (tree) {
            t.k = k;
            t.best = m;
            t.dbest = INFINITY;
            search(&t, 0, m - 1, 0.0);
            best = t.best;
            dbest = t.dbest;
        } else {
            best = nearest_brute(p, tol, k, &dbest);
        }
        if (best == m)
            continue;
        double next = distance(p, tol, k + 1, best + 1);
        if (next > 0.0) {
            sum += log(next / dbest);
            used++;
        }
    }
    free(t.idx);
    free(t.dim);
    free(t.off);
    return used ? sum / (double)used : NAN;
}

/* The same-point tolerance of each state (gr_poincare_cfg): rtol times the size of its
 * motion plus a multiple of the integrator's absolute tolerance. */
void
gr_poincare_tolerance(const gr_poincare *p, const gr_system *sys, const gr_poincare_cfg *cfg,
                      double *tol)
{
    for (size_t i = 0; i < p->n; i++) {
        double atol = sys->ode.atol_vec ? sys->ode.atol_vec[i] : sys->ode.atol;
        tol[i] = cfg->period_rtol * fmax(p->extent[i], p->peak[i]) + cfg->period_atol_factor * atol;
        if (!(tol[i] > 0.0))
            tol[i] = cfg->period_rtol; /* a state that never moved, with no atol factor */
    }
}

/* Rule (2): the first and the last third of the return distances at the best lag; true
 * when they still shrink by more than settle_ratio. Sets out->residual and out->trend;
 * e is room for count values. */
static bool
still_converging(const gr_poincare *p, const double *tol, size_t best_p, double settle_ratio,
                 double *e, gr_class *out)
{
    size_t ne = p->count - best_p, third = ne / 3 ? ne / 3 : 1;
    double worst = 0.0;
    for (size_t k = 0; k < ne; k++) {
        e[k] = return_distance(p, tol, k, best_p);
        if (e[k] > worst || isnan(e[k]))
            worst = e[k];
    }
    out->residual = worst;
    double first = median(e, third);
    for (size_t k = 0; k < third; k++)
        e[k] = return_distance(p, tol, ne - third + k, best_p);
    double last = median(e, third);
    out->trend = first > 0.0 ? last / first : (last > 0.0 ? INFINITY : 1.0);
    return !(out->trend >= settle_ratio);
}

int
gr_poincare_period_within(const gr_poincare *p, const double *tol, int lag_max, double *residual)
{
    const size_t m = p->count;
    size_t lmax = lag_max > 0 ? (size_t)lag_max : 0;
    if (lmax > m / 2)
        lmax = m / 2;
    double *e = malloc((m + 1) * sizeof *e);
    if (!e) {
        if (residual)
            *residual = NAN;
        return 0;
    }
    double best_median = INFINITY, best_worst = NAN;
    int found = 0;
    for (size_t lag = 1; lag <= lmax && !found; lag++) {
        double worst = 0.0;
        size_t ne = m - lag;
        for (size_t k = 0; k < ne; k++) {
            e[k] = return_distance(p, tol, k, lag);
            if (e[k] > worst || isnan(e[k]))
                worst = e[k];
        }
        if (worst <= 1.0) {
            found = (int)lag;
            best_worst = worst;
            break;
        }
        double med = median(e, ne);
        if (med < best_median || lag == 1) {
            best_median = med;
            best_worst = worst;
        }
    }
    free(e);
    if (residual)
        *residual = best_worst;
    return found;
}

int
gr_poincare_scatter(const gr_system *sys, void *user, double t, const double *x0, double period,
                    long periods, double *sigma, double *later)
{
    const size_t n = sys->n;
    if (!(sys->ode.rtol > 1e-14))
        return gr_error(GR_EINVAL, "cannot measure the scatter below rtol 1e-14: '%g'",
                        sys->ode.rtol);
    gr_system fine = *sys;
    fine.ode.rtol = fmax(sys->ode.rtol / 10.0, 1e-14);
    fine.ode.atol = sys->ode.atol / 10.0;
    double *atol = sys->ode.atol_vec ? malloc(n * sizeof *atol) : NULL;
    double *ya = malloc(2 * n * sizeof *ya);
    gr_flow *a = NULL, *b = NULL;
    int rc = GR_ENOMEM;
    if (!ya || (sys->ode.atol_vec && !atol)) {
        gr_error(GR_ENOMEM, "out of memory measuring the scatter: '%zu'", n);
        goto out;
    }
    if (atol) {
        for (size_t i = 0; i < n; i++)
            atol[i] = sys->ode.atol_vec[i] / 10.0;
        fine.ode.atol_vec = atol;
    }
    rc = GR_ESOLVER;
    if (!(a = gr_poincare_flow_create(sys, user, t, x0))
        || !(b = gr_poincare_flow_create(&fine, user, t, x0)))
        goto out;
    for (size_t i = 0; i < n; i++)
        sigma[i] = 0.0;
    rc = GR_OK;
    for (long k = 1; k <= periods && rc == GR_OK; k++) {
        double tk = t + (double)k * period;
        rc = gr_poincare_flow_advance(a, tk, ya);
        if (rc == GR_OK)
            rc = gr_poincare_flow_advance(b, tk, ya + n);
        for (size_t i = 0; rc == GR_OK && i < n; i++)
            sigma[i] = fmax(sigma[i], fabs(ya[i] - ya[n + i]));
        if (rc == GR_OK && later)
            memcpy(later + (size_t)(k - 1) * n, ya, n * sizeof *ya);
    }
out:
    gr_poincare_flow_destroy(a);
    gr_poincare_flow_destroy(b);
    free(atol);
    free(ya);
    return rc;
}

int
gr_poincare_classify(const gr_poincare *p, const gr_system *sys, const gr_poincare_cfg *cfg,
                     double lambda_per_period, double lambda_se_per_period, gr_class *out)
{
    const size_t n = p->n, m = p->count;
    const size_t pmax = (size_t)cfg->period_max;
    memset(out, 0, sizeof *out);
    out->nu_per_period = NAN;
    if (m < 2 * pmax)
        return gr_error(GR_EINVAL,
                        "%zu samples are too few to look for periods up to %zu: "
                        "'%s'",
                        m, pmax, "samples");
    double *tol = malloc(n * sizeof *tol);
    double *e = malloc(m * sizeof *e);
    if (!tol || !e) {
        free(tol);
        free(e);
        return gr_error(GR_ENOMEM, "out of memory classifying %zu samples: '%s'", m, "classify");
    }
    gr_poincare_tolerance(p, sys, cfg, tol);
    int rc = GR_OK;
    /* (1) the smallest repeating period */
    double best_median = INFINITY;
    size_t best_p = 1;
    for (size_t lag = 1; lag <= pmax; lag++) {
        double worst = 0.0;
        size_t ne = m - lag;
        for (size_t k = 0; k < ne; k++) {
            e[k] = return_distance(p, tol, k, lag);
            if (e[k] > worst || isnan(e[k]))
                worst = e[k];
        }
        if (worst <= 1.0) {
            out->motion = GR_MOTION_PERIODIC;
            out->period = (int)lag;
            out->settled = true;
            out->residual = worst;
            out->trend = 1.0;
            goto done;
        }
        double med = median(e, ne);
        if (med < best_median || lag == 1) {
            best_median = med;
            best_p = lag;
        }
    }
    /* (2) still converging? */
    if (still_converging(p, tol, best_p, cfg->settle_ratio, e, out)) {
        out->motion = GR_MOTION_UNSETTLED;
        out->settled = false;
        goto done;
    }
    out->settled = true;
    /* (3) the exponent decides where it was computed, (4) else the neighbour rule */
    if (isfinite(lambda_per_period)) {
        double se = isfinite(lambda_se_per_period) ? lambda_se_per_period : 0.0;
        double bar = fmax(cfg->lambda_zero_per_period, 3.0 * se);
        out->lambda_used = true;
        if (lambda_per_period > bar) {
            out->motion = GR_MOTION_CHAOTIC;
        } else if (lambda_per_period < -bar) {
            /* A sink: every neighbouring orbit falls onto it, so it is a periodic orbit and
             * no torus (whose exponent is 0). Its period may lie beyond period_max: look as
             * far as the window compares every point with its return. */
            double res = NAN;
            int q = gr_poincare_period_within(p, tol, GR_PERIOD_MAX_SINK, &res);
            if (q > 0) {
                out->motion = GR_MOTION_PERIODIC;
                out->period = q;
                out->residual = res;
            } else {
                out->motion = GR_MOTION_UNRESOLVED;
            }
        } else {
            out->motion = GR_MOTION_QUASIPERIODIC;
        }
    } else {
        out->nu_per_period = gr_poincare_neighbour_stretching(p, tol);
        out->motion =
            out->nu_per_period > cfg->nu_chaos ? GR_MOTION_CHAOTIC : GR_MOTION_QUASIPERIODIC;
    }
done:
    free(tol);
    free(e);
    return rc;
}
