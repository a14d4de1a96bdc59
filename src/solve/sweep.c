/* src/solve/sweep.c: the sweep engine (continuation chains and the work they hand on, on
 * OpenMP's threads).
 *
 * Each chain walks its points in order: copy of the user struct, set the parameter,
 * transient and Poincare samples from the previous point's last state; what is left of a
 * point (its Lyapunov estimate, from the first sample, and with GR_CONTINUE_TRANSIENT its
 * sampling) is handed on to the work list, which the threads share out (the chains first,
 * then that work, the dearest first). Each piece works on its own copy of the user struct
 * and writes only its own point; a point is classified by whichever piece finishes it (it
 * needs its exponent), from its own data alone. Why this makes the output independent of
 * the thread count is argued in include/gearrig/sweep.h. A point the caller resumes from an
 * earlier run is taken as given and its y_end continues the chain.
 */
#include "gearrig/sweep.h"

#include "gearrig/error.h"
#include "gearrig/hash.h"
#include "gearrig/outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef GR_MPI
#include <mpi.h>
#endif

typedef struct worklist worklist;

typedef struct {
    const gr_system *sys;
    const void *user;
    const gr_sweep_cfg *cfg;
    gr_poincare_cfg pc;
    gr_lyap_cfg lc;
    gr_sweep *out;
    size_t done, total;
    worklist *wl; /* where the chains hand on their points' remaining work */
} job;

/* The team size asked for: `threads`, or OpenMP's default when 0 (1 without OpenMP). */
static int
team_size(int threads)
{
#ifdef _OPENMP
    return threads > 0 ? threads : omp_get_max_threads();
#else
    (void)threads;
    return 1;
#endif
}

double
gr_sweep_param(const gr_sweep_cfg *cfg, long i)
{
    if (cfg->steps <= 1)
        return cfg->from;
    if (i == cfg->steps - 1)
        return cfg->to;
    return cfg->from + (cfg->to - cfg->from) * ((double)i / (double)(cfg->steps - 1));
}

static void
tick(job *j)
{
#pragma omp critical(gr_sweep_progress)
    {
        j->done++;
        if (j->cfg->progress)
            j->cfg->progress(j->done, j->total, j->cfg->progress_ctx);
    }
}

static void
fail_point(gr_sweep_point *pt, int rc)
{
    pt->status = rc;
    pt->cls.motion = GR_MOTION_FAILED;
    free(pt->error);
    pt->error = strdup(gr_error_msg());
}

/* ---- the work list: the chains first, then the points' own work, the dearest first ----
 *
 * Every thread takes work from one list: a chain that has not started (in sweep order),
 * else the dearest piece of work the chains have handed on (a point's sampling or its
 * exponent), else it waits for one. A thread running a chain never runs anything else
 * until the chain is done, so the chains (the sweep's critical path) go at full speed
 * while the other threads do what they leave behind. OpenMP tasks did not: libgomp runs a
 * new task at once, in the thread that makes it, when more than 64 per thread are queued,
 * so a 400-point sweep's chains ran a share of their own sampling inline and the longest
 * chain was late by that much (issue 19: 81 % efficiency on 2 threads). What runs where
 * changes the order of the work, never its numbers: each piece writes only its own point,
 * from its own inputs. */
typedef enum { WORK_CHAIN, WORK_SAMPLE, WORK_LYAP } work_kind;

typedef struct {
    work_kind kind;
    double cost;         /* the estimate: time to integrate [units of t] */
    size_t first, count; /* WORK_CHAIN: out->pts[first .. first + count) */
    gr_sweep_point *pt;  /* WORK_SAMPLE, WORK_LYAP */
} work_item;

struct worklist {
    pthread_mutex_t mu;
    pthread_cond_t more; /* signalled when work is added, or when the last piece is done */
    work_item *chains;   /* this rank's, in sweep order */
    size_t nchain, next_chain;
    work_item *heap; /* handed-on work, a max-heap on cost; one piece per point at most */
    size_t nheap;
    int busy; /* threads running a piece, which may hand on more */
};

/* a before b in the heap: dearer, or as dear and earlier in the sweep */
static bool
work_before(const work_item *a, const work_item *b)
{
    if (a->cost != b->cost)
        return a->cost > b->cost;
    return a->pt < b->pt;
}

/* The time a point's remaining work integrates, its cost's estimate (only the order of the
 * work depends on it): the gear model's steps are set by its natural frequencies more than
 * by the forcing, so its cost grows with the time integrated (at Omega 0.5 a mesh period, 6
 * times as long as at Omega 3, takes about 590 steps against 140). */
static double
work_cost(const job *j, work_kind kind, const gr_sweep_point *pt)
{
    double periods = kind == WORK_LYAP ? 2.0 * (double)j->lc.periods : (double)j->pc.sample_periods;
    return periods * (pt->period > 0.0 ? pt->period : 1.0);
}

/* Hand on a point's remaining work (never fails: the heap holds one piece per point). */
static void
work_hand_on(job *j, work_kind kind, gr_sweep_point *pt)
{
    worklist *wl = j->wl;
    work_item w = {.kind = kind, .cost = work_cost(j, kind, pt), .pt = pt};
    pthread_mutex_lock(&wl->mu);
    size_t i = wl->nheap++;
    while (i > 0 && work_before(&w, &wl->heap[(i - 1) / 2])) {
        wl->heap[i] = wl->heap[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    wl->heap[i] = w;
    pthread_cond_signal(&wl->more);
    pthread_mutex_unlock(&wl->mu);
}

/* The dearest handed-on piece (the list not empty; mu held). */
static work_item
work_take(worklist *wl)
{
    work_item top = wl->heap[0], last = wl->heap[--wl->nheap];
    size_t i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= wl->nheap)
            break;
        if (c + 1 < wl->nheap && work_before(&wl->heap[c + 1], &wl->heap[c]))
            c++;
        if (!work_before(&wl->heap[c], &last))
            break;
        wl->heap[i] = wl->heap[c];
        i = c;
    }
    if (wl->nheap)
        wl->heap[i] = last;
    return top;
}

/* A fresh copy of the user struct with the point's parameter set (NULL: failed, with a
 * message). */
static void *
user_for(const job *j, double param)
{
    void *u = malloc(j->sys->user_size);
    if (!u) {
        gr_error(GR_ENOMEM, "out of memory for a copy of the system: '%zu'", j->sys->user_size);
        return NULL;
    }
    memcpy(u, j->user, j->sys->user_size);
    int rc = j->sys->set_param(u, param);
    if (rc != GR_OK) {
        gr_error_prefix(rc, "%s = %.17g", j->sys->param_name ? j->sys->param_name : "param", param);
        free(u);
        return NULL;
    }
    return u;
}

/* The most the measured scatter may widen a state's same-point tolerance to: 1e-3 of the
 * state's size, one pixel of a bifurcation diagram (docs/sweeps.md). Noise coarser than that
 * resolves nothing. */
#define GR_SCATTER_TOL_MAX 1e-3

/* An unresolved point (a sink whose samples repeat at no period within the tolerance, see
 * gr_poincare_classify): measure the integrator's scatter on its own orbit
 * (gr_poincare_scatter, sample_periods more periods from its last sample) and re-test the
 * period with state i's tolerance widened to max(tol_i, 4 sigma_i): a return distance is
 * the difference of two samples' errors, each up to sigma_i, and the samples' errors are
 * another realisation of the measured ones (another factor 2). Found where it was asked for
 * (issue 15): the fixed 1e-5 of a small velocity component's size is below the noise it
 * inherits from the large ones (OSG at Omega 3: 4 sigma = 2 tol on the five velocities).
 * First on the point's own samples, then on the measuring run's samples at the point's own
 * tolerances, which are the same orbit sample_periods periods further on (a sink still
 * closing in, more sampled periods). The point stays unresolved when the scatter exceeds
 * GR_SCATTER_TOL_MAX or no period fits either; residual_tol is then the later samples'
 * distance in units of the widened tolerance. Depends on the point alone, so the result is
 * the same on any thread. */
static void
resolve_point(const job *j, gr_sweep_point *pt)
{
    const gr_poincare *p = &pt->samples;
    const size_t n = p->n, m = p->count;
    if (m < 2)
        return;
    double *tol = malloc((2 * n + m * n) * sizeof *tol);
    void *u = tol ? user_for(j, pt->param) : NULL;
    if (!u) {
        free(tol);
        gr_error_clear();
        return;
    }
    double *sigma = tol + n, *later = tol + 2 * n;
    const double t = p->t_first + (double)(m - 1) * p->period;
    int rc =
        gr_poincare_scatter(j->sys, u, t, p->pts + (m - 1) * n, p->period, (long)m, sigma, later);
    bool usable = rc == GR_OK;
    if (usable) {
        gr_poincare_tolerance(p, j->sys, &j->pc, tol);
        for (size_t i = 0; i < n; i++) {
            double w = 4.0 * sigma[i];
            if (!(w <= GR_SCATTER_TOL_MAX * fmax(p->extent[i], p->peak[i])) && w > tol[i])
                usable = false;
            tol[i] = fmax(tol[i], w);
        }
    }
    double res = NAN;
    int q = usable ? gr_poincare_period_within(p, tol, GR_PERIOD_MAX_SINK, &res) : 0;
    if (usable && q == 0) {
        gr_poincare on = *p; /* the same orbit further on: its extent and peak are p's */
        on.pts = later;
        on.t_first = t + p->period;
        q = gr_poincare_period_within(&on, tol, GR_PERIOD_MAX_SINK, &res);
    }
    if (q > 0) {
        pt->cls.motion = GR_MOTION_PERIODIC;
        pt->cls.period = q;
    }
    if (usable)
        pt->cls.residual = res;
    gr_error_clear();
    free(u);
    free(tol);
}

/* A point with all its work done: classify it (it needs its exponent), then hand it to
 * on_point. Classification depends on the point alone, so where it runs does not matter. */
static void
finish_point(job *j, gr_sweep_point *pt)
{
    if (pt->status == GR_OK) {
        double lam = pt->has_lyap ? pt->lyap.per_period : NAN;
        double se = pt->has_lyap ? pt->lyap.se_per_period : NAN;
        int rc = gr_poincare_classify(&pt->samples, j->sys, &j->pc, lam, se, &pt->cls);
        if (rc != GR_OK)
            fail_point(pt, rc);
        else if (pt->cls.motion == GR_MOTION_UNRESOLVED)
            resolve_point(j, pt);
    }
    if (j->cfg->on_point) {
#pragma omp critical(gr_sweep_on_point)
        j->cfg->on_point(j->sys, pt, j->cfg->on_point_ctx);
    }
    tick(j);
}

static void
run_lyapunov(job *j, gr_sweep_point *pt)
{
    void *u = user_for(j, pt->param);
    int rc = u ? gr_lyapunov(j->sys, u, pt->samples.t_first, pt->samples.pts, &j->lc, &pt->lyap)
               : GR_ENOMEM;
    if (rc == GR_OK)
        pt->has_lyap = true;
    else
        fail_point(pt, rc);
    free(u);
    finish_point(j, pt);
}

/* Ask the caller for a point finished in an earlier run; true when it filled it in. */
static bool
resumed(job *j, gr_sweep_point *pt)
{
    bool have = false;
    if (j->cfg->resume) {
#pragma omp critical(gr_sweep_resume)
        have = j->cfg->resume(j->sys, pt, j->cfg->resume_ctx);
    }
    return have;
}

/* The chain has passed pt and what is left of it (its sampling, its exponent) runs as a task
 * that may start much later: hand the chain's part to on_chain, so that a journal keeps it
 * at once (issue 18: OpenMP ran the exponent tasks after the chains, and a point journalled
 * only when whole was journalled near the end of the run). */
static void
chain_passed(job *j, const gr_sweep_point *pt)
{
    if (j->cfg->on_chain) {
#pragma omp critical(gr_sweep_on_point)
        j->cfg->on_chain(j->sys, pt, j->cfg->on_point_ctx);
    }
}

/* The chain's part of a point done in an earlier run (resume_chain); true when filled in. */
static bool
resumed_chain(job *j, gr_sweep_point *pt)
{
    bool have = false;
    if (j->cfg->resume_chain) {
#pragma omp critical(gr_sweep_resume)
        have = j->cfg->resume_chain(j->sys, pt, j->cfg->resume_ctx);
    }
    return have;
}

/* The system's derived outputs at each sample, for the parameter set in u. */
static int
derive(const gr_system *sys, const void *u, gr_sweep_point *pt)
{
    const gr_poincare *p = &pt->samples;
    pt->outputs = malloc(p->count * sys->nout * sizeof *pt->outputs);
    if (!pt->outputs)
        return gr_error(GR_ENOMEM, "out of memory for %zu outputs: '%s'", p->count, "outputs");
    for (size_t m = 0; m < p->count; m++) {
        double t = p->t_first + (double)m * p->period;
        if (sys->outputs(t, p->pts + m * p->n, pt->outputs + m * sys->nout, u) != 0)
            return gr_error(GR_EINVAL, "derived outputs failed at t = %.9g: '%s'", t, "outputs");
    }
    return GR_OK;
}

/* A point's samples from its post-transient state (y_end, at t0 + transient T), on its
 * own flow and copy of the user struct, then its exponent: the task that continue_from =
 * GR_CONTINUE_TRANSIENT splits off the chain. */
static void
sample_point(job *j, gr_sweep_point *pt)
{
    gr_poincare_cfg pc = j->pc;
    pc.transient_periods = 0;
    const double t1 = j->sys->t0 + (double)j->pc.transient_periods * pt->period;
    void *u = user_for(j, pt->param);
    gr_flow *f = u ? gr_poincare_flow_create(j->sys, u, t1, pt->y_end) : NULL;
    int rc = f ? gr_poincare_run(f, pt->period, &pc, &pt->samples) : u ? GR_ESOLVER : GR_EINVAL;
    if (rc == GR_OK && j->sys->nout)
        rc = derive(j->sys, u, pt);
    gr_poincare_flow_destroy(f);
    free(u);
    if (rc != GR_OK) {
        fail_point(pt, rc);
        finish_point(j, pt);
    } else if (j->cfg->lyapunov) {
        chain_passed(j, pt); /* now with its samples */
        work_hand_on(j, WORK_LYAP, pt);
    } else {
        finish_point(j, pt);
    }
}

/* Points first..first + count of out->pts, in that order, each from the end of the one
 * before: the end of its samples, or of its transient (GR_CONTINUE_TRANSIENT). */
static void
run_chain(job *j, size_t first, size_t count)
{
    const gr_system *sys = j->sys;
    const size_t n = sys->n;
    const bool split = j->cfg->continue_from == GR_CONTINUE_TRANSIENT;
    double *y = malloc(n * sizeof *y);
    if (!y) {
        for (size_t k = 0; k < count; k++) {
            gr_error(GR_ENOMEM, "out of memory for a chain: '%zu'", n);
            fail_point(&j->out->pts[first + k], GR_ENOMEM);
            finish_point(j, &j->out->pts[first + k]);
        }
        return;
    }
    memcpy(y, j->cfg->y0, n * sizeof *y);
    for (size_t k = 0; k < count; k++) {
        gr_sweep_point *pt = &j->out->pts[first + k];
        if (resumed(j, pt)) {
            pt->status = GR_OK;
            memcpy(y, pt->y_end, n * sizeof *y);
            tick(j);
            continue;
        }
        if (resumed_chain(j, pt)) {
            /* the chain goes on at once; the point's own remaining work is a task as usual */
            pt->status = GR_OK;
            memcpy(y, pt->y_end, n * sizeof *y);
            if (split && pt->samples.count == 0) {
                work_hand_on(j, WORK_SAMPLE, pt);
            } else if (j->cfg->lyapunov) {
                work_hand_on(j, WORK_LYAP, pt);
            } else {
                finish_point(j, pt);
            }
            continue;
        }
        void *u = user_for(j, pt->param);
        gr_flow *f = NULL;
        int rc = u ? GR_OK : GR_EINVAL;
        if (rc == GR_OK) {
            pt->period = gr_poincare_system_period(sys, u);
            f = gr_poincare_flow_create(sys, u, sys->t0, y);
            rc = f ? GR_OK : GR_ESOLVER;
        }
        if (rc == GR_OK && split) {
            /* the transient alone, one stop per period as in gr_poincare_run */
            for (long q = 1; q <= j->pc.transient_periods && rc == GR_OK; q++)
                rc = gr_poincare_flow_advance(f, sys->t0 + (double)q * pt->period, pt->y_end);
            if (rc == GR_OK && j->pc.transient_periods == 0)
                memcpy(pt->y_end, y, n * sizeof *y);
        } else if (rc == GR_OK) {
            rc = gr_poincare_run(f, pt->period, &j->pc, &pt->samples);
            if (rc == GR_OK && sys->nout)
                rc = derive(sys, u, pt);
            if (rc == GR_OK)
                memcpy(pt->y_end, pt->samples.pts + (pt->samples.count - 1) * n, n * sizeof *y);
        }
        gr_poincare_flow_destroy(f);
        free(u);
        if (rc != GR_OK) {
            fail_point(pt, rc);
            memcpy(pt->y_end, y, n * sizeof *y); /* the chain goes on from the last good one */
            finish_point(j, pt);
            continue;
        }
        memcpy(y, pt->y_end, n * sizeof *y);
        if (split || j->cfg->lyapunov)
            chain_passed(j, pt);
        if (split) {
            work_hand_on(j, WORK_SAMPLE, pt);
        } else if (j->cfg->lyapunov) {
            work_hand_on(j, WORK_LYAP, pt);
        } else {
            finish_point(j, pt);
        }
    }
    free(y);
}

/* One thread's share of the work list: pieces until none is left and none is running (a
 * running piece may hand on more). */
static void
work_loop(job *j)
{
    worklist *wl = j->wl;
    pthread_mutex_lock(&wl->mu);
    for (;;) {
        work_item w;
        if (wl->next_chain < wl->nchain) {
            w = wl->chains[wl->next_chain++];
        } else if (wl->nheap) {
            w = work_take(wl);
        } else if (wl->busy == 0) {
            break;
        } else {
            pthread_cond_wait(&wl->more, &wl->mu);
            continue;
        }
        wl->busy++;
        pthread_mutex_unlock(&wl->mu);
        switch (w.kind) {
        case WORK_CHAIN: run_chain(j, w.first, w.count); break;
        case WORK_SAMPLE: sample_point(j, w.pt); break;
        case WORK_LYAP: run_lyapunov(j, w.pt); break;
        }
        pthread_mutex_lock(&wl->mu);
        if (--wl->busy == 0 && wl->next_chain == wl->nchain && wl->nheap == 0)
            pthread_cond_broadcast(&wl->more); /* all done: wake the waiting threads */
    }
    pthread_mutex_unlock(&wl->mu);
}

/* The work list of this rank's chains (those c with c % ranks == rank), in sweep order.
 * They are not costed: that would set each point's parameter before its chain comes to it,
 * and a system may count on set_param being called in chain order (the journal test does). */
static int
work_plan(job *j, worklist *wl, size_t chains, size_t steps, size_t nchain, int rank, int ranks)
{
    memset(wl, 0, sizeof *wl);
    wl->chains = malloc(nchain * sizeof *wl->chains);
    wl->heap = malloc(j->out->count * sizeof *wl->heap);
    if (!wl->chains || !wl->heap) {
        free(wl->chains);
        free(wl->heap);
        return gr_error(GR_ENOMEM, "out of memory for the work of %zu chains: '%s'", nchain,
                        "sweep");
    }
    for (size_t c = 0; c < nchain; c++) {
        if ((int)(c % (size_t)ranks) != rank)
            continue;
        size_t d = c / chains, b = c % chains;
        size_t lo = b * steps / chains, hi = (b + 1) * steps / chains;
        wl->chains[wl->nchain++] =
            (work_item){.kind = WORK_CHAIN, .first = d * steps + lo, .count = hi - lo};
    }
    pthread_mutex_init(&wl->mu, NULL);
    pthread_cond_init(&wl->more, NULL);
    return GR_OK;
}

static void
work_done(worklist *wl)
{
    pthread_cond_destroy(&wl->more);
    pthread_mutex_destroy(&wl->mu);
    free(wl->chains);
    free(wl->heap);
}

/* ---- the Floquet check (gr_sweep_cfg.floquet) ---- */

/* true when every component of x is within the samples' range widened by tol */
static bool
among_samples(const gr_poincare *p, const double *x, const double *tol)
{
    for (size_t i = 0; i < p->n; i++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t k = 0; k < p->count; k++) {
            lo = fmin(lo, p->pts[k * p->n + i]);
            hi = fmax(hi, p->pts[k * p->n + i]);
        }
        if (!(x[i] >= lo - tol[i] && x[i] <= hi + tol[i]))
            return false;
    }
    return true;
}

/* true when the samples close in on the period-d orbit through x, x being its point at the
 * phase of the last sample: over the samples at that phase (every d-th, counted back from
 * the last), the median scaled distance to x over the last third is below that over the
 * first third, or within two tolerances (the samples of a point whose return distances
 * stand just above the tolerance, at the integrator's noise). For samples that did not
 * repeat, the evidence that the orbit is their attractor and not a coexisting one that
 * merely lies within their range. */
static bool
approaching(const gr_poincare *p, const double *x, const double *tol, int d)
{
    size_t m = (p->count + (size_t)d - 1) / (size_t)d, third = m / 3;
    if (third == 0)
        return false;
    double *e = malloc(third * sizeof *e);
    if (!e)
        return false;
    double med[2];
    for (int part = 0; part < 2; part++) {
        for (size_t k = 0; k < third; k++) {
            /* the j-th of the phase's samples, j from the oldest (part 0) or newest third */
            size_t j = part == 0 ? m - 1 - k : k; /* steps of d back from the last sample */
            size_t idx = p->count - 1 - j * (size_t)d;
            double s2 = 0.0;
            for (size_t i = 0; i < p->n; i++) {
                double q = (p->pts[idx * p->n + i] - x[i]) / tol[i];
                s2 += q * q;
            }
            e[k] = s2;
        }
        for (size_t a = 1; a < third; a++) /* insertion sort: a third of the samples */
            for (size_t b = a; b > 0 && e[b] < e[b - 1]; b--) {
                double t = e[b];
                e[b] = e[b - 1];
                e[b - 1] = t;
            }
        med[part] = e[third / 2]; /* squared distances */
    }
    free(e);
    return med[1] < med[0] || med[1] <= 4.0;
}

/* One point's check: see gr_sweep_cfg.floquet. A failure of the integration leaves the
 * point as it was, without a summary (the check adds information, it never fails a point). */
static void
floquet_point(const job *j, gr_sweep_point *pt)
{
    const gr_poincare *p = &pt->samples;
    gr_motion m = pt->cls.motion;
    pt->sampled_period = pt->cls.period;
    /* chaotic by an exponent above its error bar is left alone; chaotic by the neighbour
     * rule alone is checked (a slow final approach reads as stretching there: docs) */
    if (pt->status != GR_OK || p->count == 0 || m == GR_MOTION_FAILED
        || (m == GR_MOTION_CHAOTIC && pt->cls.lambda_used))
        return;
    const int pmax = j->cfg->floquet_period_max > 0 ? j->cfg->floquet_period_max : 4;
    const int ps = m == GR_MOTION_PERIODIC ? pt->cls.period : 2;
    const size_t n = p->n;
    double *tol = malloc(2 * n * sizeof *tol);
    void *u = tol ? user_for(j, pt->param) : NULL;
    if (!u) {
        free(tol);
        gr_error_clear();
        return;
    }
    double *scale = tol + n;
    gr_poincare_tolerance(p, j->sys, &j->pc, tol);
    for (size_t i = 0; i < n; i++) {
        scale[i] = fmax(p->extent[i], p->peak[i]);
        if (!(scale[i] > 0.0))
            scale[i] = j->sys->scale ? j->sys->scale[i] : 1.0;
    }
    gr_floquet_cfg fc = j->cfg->floquet_cfg;
    fc.scale = scale;
    fc.tol = tol;
    const double *x0 = p->pts + (p->count - 1) * n;
    const double t = p->t_first + (double)(p->count - 1) * p->period;
    const double band = fc.near_band > 0.0 ? fc.near_band : 0.05;
    /* low: the lowest-period orbit found among the samples that is not stable; at_ps: the
     * result at the sampled period */
    gr_floquet_summary low = {0}, at_ps = {0};
    bool have_low = false, have_ps = false, accepted = false;
    double *xlow = malloc(n * sizeof *xlow);
    for (int d = 1; xlow && d <= ps && d <= pmax && !accepted; d++) {
        if (m == GR_MOTION_PERIODIC && ps % d != 0)
            continue;
        gr_floquet f;
        if (gr_floquet_orbit(j->sys, u, t, x0, d, &fc, &f) != GR_OK)
            break;
        bool in = f.s.converged && among_samples(p, f.x, tol);
        bool again = in && have_low; /* a lower-period orbit seen again as one of period d */
        for (size_t i = 0; again && i < n; i++)
            again = fabs(f.x[i] - xlow[i]) <= tol[i];
        if (in && !again && (m == GR_MOTION_PERIODIC || approaching(p, f.x, tol, d))
            && (f.s.verdict == GR_FLOQUET_STABLE || f.s.verdict == GR_FLOQUET_NEAR)) {
            accepted = true;
            pt->has_floquet = true;
            pt->floquet = f.s;
            pt->cls.motion = GR_MOTION_PERIODIC;
            pt->cls.period = d;
        } else if (in && !have_low) {
            have_low = true;
            low = f.s;
            memcpy(xlow, f.x, n * sizeof *xlow);
        }
        if (d == ps && !again) {
            have_ps = true;
            at_ps = f.s;
        }
        gr_floquet_free(&f);
    }
    if (!accepted && m == GR_MOTION_PERIODIC && have_ps) {
        pt->has_floquet = true; /* the class stays the samples'; its orbit's multipliers */
        pt->floquet = at_ps;
    } else if (!accepted && have_low) {
        /* Not periodic by the samples, and no stable orbit among them, but an orbit with a
         * multiplier within the band of the unit circle: the samples are still leaving (or
         * nearing) it, at a rate a finite window cannot tell from a torus. Unsettled, not
         * quasi-periodic: a longer transient decides it. */
        pt->has_floquet = true;
        pt->floquet = low;
        if (fabs(low.max_modulus - 1.0) < band)
            pt->cls.motion = GR_MOTION_UNSETTLED;
    }
    free(xlow);
    gr_error_clear();
    free(u);
    free(tol);
}

static int
check_cfg(const gr_system *sys, const gr_sweep_cfg *cfg, job *j)
{
    if (!sys->set_param || sys->user_size == 0)
        return gr_error(GR_EINVAL, "the system has no parameter to sweep: '%s'",
                        sys->param_name ? sys->param_name : "param");
    if (cfg->steps < 1)
        return gr_error(GR_EINVAL, "a sweep needs at least one step: '%ld'", cfg->steps);
    if (!(isfinite(cfg->from) && isfinite(cfg->to)))
        return gr_error(GR_EINVAL, "sweep range must be finite: '%g'", cfg->from);
    if (cfg->direction < GR_SWEEP_UP || cfg->direction > GR_SWEEP_BOTH)
        return gr_error(GR_EINVAL, "unknown sweep direction: '%d'", (int)cfg->direction);
    if (cfg->chains < 0 || cfg->chains > cfg->steps)
        return gr_error(GR_EINVAL, "chains out of range [1, steps = %ld]: '%ld'", cfg->steps,
                        cfg->chains);
    if (cfg->continue_from != GR_CONTINUE_SAMPLES && cfg->continue_from != GR_CONTINUE_TRANSIENT)
        return gr_error(GR_EINVAL, "unknown continuation point: '%d'", (int)cfg->continue_from);
    if (cfg->threads < 0 || cfg->threads > GR_SWEEP_THREADS_MAX)
        return gr_error(GR_EINVAL, "threads out of range [0, %d]: '%d'", GR_SWEEP_THREADS_MAX,
                        cfg->threads);
    if (sys->nout && !sys->outputs)
        return gr_error(GR_EINVAL, "outputs missing for %zu derived outputs: '%s'", sys->nout,
                        "outputs");
    if (!cfg->y0)
        return gr_error(GR_EINVAL, "a sweep needs an initial state: '%s'", "y0");
    j->pc = cfg->poincare;
    int rc = gr_poincare_cfg_check(&j->pc);
    if (rc != GR_OK)
        return rc;
    j->lc = cfg->lyap;
    if (j->lc.periods == 0)
        j->lc.periods = j->pc.sample_periods;
    if (!cfg->lyapunov)
        return GR_OK;
    /* The exponent integrates two trajectories (the twin system) over its periods: they
     * count twice in the work bound of a point (poincare.h), beside its transient and
     * samples, so that --lyapunov-periods 1e9 is refused as --transient-periods 1e9 is. */
    double work = (double)j->pc.transient_periods + (double)j->pc.sample_periods
                  + 2.0 * (double)j->lc.periods;
    if (work > (double)GR_POINCARE_MAX_PERIODS)
        return gr_error(GR_EINVAL,
                        "transient, sample and twice the Lyapunov periods together "
                        "exceed %.0e per point (the gear model integrates about 600 periods "
                        "per second here: %.2g hours per point): '%ld + %ld + 2 x %ld'",
                        (double)GR_POINCARE_MAX_PERIODS, work / 600.0 / 3600.0,
                        j->pc.transient_periods, j->pc.sample_periods, j->lc.periods);
    return gr_lyapunov_cfg_check(&j->lc);
}

/* ---- MPI: ranks split the chains, then every rank gets every point ---- */

#ifdef GR_MPI
static int mpi_started_here;

/* A growing byte buffer for one point. */
typedef struct {
    unsigned char *b;
    size_t len, cap, at;
} pack;

static int
put(pack *p, const void *v, size_t n)
{
    if (p->len + n > p->cap) {
        size_t cap = 2 * (p->len + n) + 256;
        unsigned char *b = realloc(p->b, cap);
        if (!b)
            return GR_ENOMEM;
        p->b = b;
        p->cap = cap;
    }
    if (n)
        memcpy(p->b + p->len, v, n);
    p->len += n;
    return GR_OK;
}

static void
get(pack *p, void *v, size_t n)
{
    if (n)
        memcpy(v, p->b + p->at, n);
    p->at += n;
}

/* Everything a point carries; every rank runs the same binary, so structs go as bytes. */
static int
pack_point(const gr_system *sys, const gr_sweep_point *pt, pack *p)
{
    const gr_poincare *q = &pt->samples;
    size_t elen = pt->error ? strlen(pt->error) : 0;
    unsigned char has_out = pt->outputs != NULL;
    int rc = put(p, &has_out, 1) | put(p, &pt->status, sizeof pt->status)
             | put(p, &pt->period, sizeof pt->period) | put(p, &pt->cls, sizeof pt->cls)
             | put(p, &pt->has_lyap, sizeof pt->has_lyap) | put(p, &pt->lyap, sizeof pt->lyap)
             | put(p, q, sizeof *q) | put(p, pt->y_end, sys->n * sizeof *pt->y_end)
             | put(p, &elen, sizeof elen) | put(p, pt->error, elen);
    if (q->pts)
        rc |= put(p, q->pts, q->count * q->n * sizeof *q->pts)
              | put(p, q->extent, q->n * sizeof *q->extent)
              | put(p, q->peak, q->n * sizeof *q->peak);
    if (pt->outputs)
        rc |= put(p, pt->outputs, q->count * sys->nout * sizeof *pt->outputs);
    return rc ? GR_ENOMEM : GR_OK;
}

static int
unpack_point(const gr_system *sys, gr_sweep_point *pt, pack *p)
{
    size_t elen;
    unsigned char has_out;
    get(p, &has_out, 1);
    get(p, &pt->status, sizeof pt->status);
    get(p, &pt->period, sizeof pt->period);
    get(p, &pt->cls, sizeof pt->cls);
    get(p, &pt->has_lyap, sizeof pt->has_lyap);
    get(p, &pt->lyap, sizeof pt->lyap);
    get(p, &pt->samples, sizeof pt->samples);
    get(p, pt->y_end, sys->n * sizeof *pt->y_end);
    get(p, &elen, sizeof elen);
    gr_poincare *q = &pt->samples;
    bool had_pts = q->pts != NULL; /* the owner's pointer: only whether it had samples */
    q->pts = q->extent = q->peak = NULL;
    pt->outputs = NULL;
    pt->error = NULL;
    if (elen) {
        if (!(pt->error = malloc(elen + 1)))
            return GR_ENOMEM;
        get(p, pt->error, elen);
        pt->error[elen] = '\0';
    }
    if (had_pts) {
        q->pts = malloc(q->count * q->n * sizeof *q->pts);
        q->extent = malloc(q->n * sizeof *q->extent);
        q->peak = malloc(q->n * sizeof *q->peak);
        if (!q->pts || !q->extent || !q->peak)
            return GR_ENOMEM;
        get(p, q->pts, q->count * q->n * sizeof *q->pts);
        get(p, q->extent, q->n * sizeof *q->extent);
        get(p, q->peak, q->n * sizeof *q->peak);
    }
    if (has_out) {
        if (!(pt->outputs = malloc(q->count * sys->nout * sizeof *pt->outputs)))
            return GR_ENOMEM;
        get(p, pt->outputs, q->count * sys->nout * sizeof *pt->outputs);
    }
    return GR_OK;
}

/* Broadcast one point from owner to every rank; with_floquet adds the Floquet part, which a
 * map row computes inside its own sweep. Every rank takes part in every broadcast, even one
 * that cannot store the point (then *rc becomes GR_ENOMEM and the point is dropped). Returns
 * 1 on every rank when the owner could not pack it. */
static int
bcast_point(const gr_system *sys, gr_sweep_point *pt, int owner, bool with_floquet, int *rc)
{
    const int rank = gr_sweep_mpi_rank();
    pack p = {0};
    unsigned long long len = 0;
    int bad = 0;
    if (rank == owner) {
        bad = pack_point(sys, pt, &p) != GR_OK;
        if (with_floquet && !bad)
            bad = put(&p, &pt->has_floquet, sizeof pt->has_floquet) != GR_OK
                  || put(&p, &pt->floquet, sizeof pt->floquet) != GR_OK
                  || put(&p, &pt->sampled_period, sizeof pt->sampled_period) != GR_OK;
        len = p.len;
    }
    MPI_Bcast(&bad, 1, MPI_INT, owner, MPI_COMM_WORLD);
    if (bad) {
        free(p.b);
        return 1;
    }
    MPI_Bcast(&len, 1, MPI_UNSIGNED_LONG_LONG, owner, MPI_COMM_WORLD);
    if (rank != owner && !(p.b = malloc(len ? len : 1)))
        *rc = GR_ENOMEM;
    unsigned char dummy = 0;
    MPI_Bcast(p.b ? p.b : &dummy, p.b ? (int)len : 0, MPI_BYTE, owner, MPI_COMM_WORLD);
    /* a receiving map rank without its row's layout (no y_end) has nowhere to put it */
    if (rank != owner && p.b && *rc == GR_OK && pt->y_end) {
        p.len = len;
        *rc = unpack_point(sys, pt, &p);
        if (with_floquet) {
            get(&p, &pt->has_floquet, sizeof pt->has_floquet);
            get(&p, &pt->floquet, sizeof pt->floquet);
            get(&p, &pt->sampled_period, sizeof pt->sampled_period);
        }
    }
    free(p.b);
    return 0;
}

/* Broadcast each point from the rank that computed it, in point order. */
static int
share_points(gr_sweep *out, size_t chains, size_t steps, int ranks)
{
    int rc = GR_OK;
    for (size_t k = 0; k < out->count; k++) {
        size_t d = k / steps, pos = k % steps, b = 0;
        while ((b + 1) * steps / chains <= pos)
            b++;
        int owner = (int)((d * chains + b) % (size_t)ranks);
        if (bcast_point(out->sys, &out->pts[k], owner, false, &rc))
            return gr_error(GR_ENOMEM, "out of memory packing sweep point %zu: '%s'", k, "MPI");
    }
    return rc == GR_OK ? GR_OK
                       : gr_error(GR_ENOMEM, "out of memory receiving sweep points: '%s'", "MPI");
}

static int row_layout(const gr_system *sys, const gr_sweep_cfg *x, gr_sweep *r);

/* A map's rows from the ranks that computed them (row j on rank j % ranks) to every rank,
 * point by point with their Floquet parts. */
static int
share_rows(const gr_system *sys, const gr_sweep_map_cfg *cfg, gr_sweep_map *out, int ranks)
{
    const int rank = gr_sweep_mpi_rank();
    int rc = GR_OK;
    for (size_t j = 0; j < out->rows; j++) {
        int owner = (int)(j % (size_t)ranks);
        gr_sweep *r = &out->row[j];
        int bad = 0;
        if (rank != owner && row_layout(sys, &cfg->x, r) != GR_OK)
            rc = GR_ENOMEM;
        if (rank == owner && !r->pts)
            bad = 1; /* the owner's row could not be made (its error is the owner's) */
        MPI_Bcast(&bad, 1, MPI_INT, owner, MPI_COMM_WORLD);
        if (bad)
            return gr_error(GR_ENOMEM, "a map row could not be computed on rank %d: '%zu'", owner,
                            j);
        for (size_t k = 0; k < r->count; k++)
            if (bcast_point(sys, &r->pts[k], owner, true, &rc))
                return gr_error(GR_ENOMEM, "out of memory packing map row %zu: '%s'", j, "MPI");
        if (rank != owner)
            for (size_t k = 0; k < r->count; k++)
                r->failed += r->pts[k].status != GR_OK;
    }
    return rc == GR_OK ? GR_OK
                       : gr_error(GR_ENOMEM, "out of memory receiving map rows: '%s'", "MPI");
}
#else
static int
share_rows(const gr_system *sys, const gr_sweep_map_cfg *cfg, gr_sweep_map *out, int ranks)
{
    (void)sys;
    (void)cfg;
    (void)out;
    (void)ranks;
    return GR_OK;
}

static int
share_points(gr_sweep *out, size_t chains, size_t steps, int ranks)
{
    (void)out;
    (void)chains;
    (void)steps;
    (void)ranks;
    return GR_OK;
}
#endif

int
gr_sweep_mpi_init(int *argc, char ***argv)
{
#ifdef GR_MPI
    int started = 0, provided = 0;
    MPI_Initialized(&started);
    if (started)
        return GR_OK;
    /* Only the thread that called gr_sweep_run talks to MPI (after its parallel region). */
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return gr_error(GR_EINVAL, "MPI_Init_thread failed: '%s'", "MPI");
    mpi_started_here = 1;
#else
    (void)argc;
    (void)argv;
#endif
    return GR_OK;
}

void
gr_sweep_mpi_finalize(void)
{
#ifdef GR_MPI
    int done = 0;
    MPI_Finalized(&done);
    if (mpi_started_here && !done)
        MPI_Finalize();
#endif
}

int
gr_sweep_mpi_rank(void)
{
#ifdef GR_MPI
    int started = 0, r = 0;
    MPI_Initialized(&started);
    if (started)
        MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
#else
    return 0;
#endif
}

int
gr_sweep_mpi_size(void)
{
#ifdef GR_MPI
    int started = 0, n = 1;
    MPI_Initialized(&started);
    if (started)
        MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
#else
    return 1;
#endif
}

int
gr_sweep_run(const gr_system *sys, const void *user, const gr_sweep_cfg *cfg, gr_sweep *out)
{
    memset(out, 0, sizeof *out);
    job j = {.sys = sys, .user = user, .cfg = cfg, .out = out};
    int rc = check_cfg(sys, cfg, &j);
    if (rc != GR_OK)
        return rc;
    const size_t steps = (size_t)cfg->steps;
    const size_t chains = cfg->chains ? (size_t)cfg->chains : 1;
    const int ndir = cfg->direction == GR_SWEEP_BOTH ? 2 : 1;
    out->sys = sys;
    out->count = steps * (size_t)ndir;
    out->pts = calloc(out->count, sizeof *out->pts);
    if (!out->pts)
        return gr_error(GR_ENOMEM, "out of memory for %zu sweep points: '%s'", out->count, "sweep");
    for (size_t k = 0; k < out->count; k++) {
        gr_sweep_point *pt = &out->pts[k];
        bool down = cfg->direction == GR_SWEEP_DOWN || k >= steps;
        size_t pos = k % steps;
        pt->index = down ? (long)(steps - 1 - pos) : (long)pos;
        pt->direction = down ? -1 : +1;
        pt->param = gr_sweep_param(cfg, pt->index);
        if (!(pt->y_end = malloc(sys->n * sizeof *pt->y_end))) {
            gr_sweep_free(out);
            return gr_error(GR_ENOMEM, "out of memory for %zu sweep points: '%s'", out->count,
                            "sweep");
        }
    }

    /* Chains: per direction, `chains` contiguous blocks of its points in sweep order; with
     * MPI, rank r runs the chains c with c % ranks == r. */
    const size_t nchain = chains * (size_t)ndir;
    const int rank = cfg->mpi_off ? 0 : gr_sweep_mpi_rank();
    const int ranks = cfg->mpi_off ? 1 : gr_sweep_mpi_size();
    /* progress counts the points this rank computes */
    for (size_t c = 0; c < nchain; c++)
        if ((int)(c % (size_t)ranks) == rank)
            j.total += ((c % chains) + 1) * steps / chains - (c % chains) * steps / chains;
    worklist wl;
    if ((rc = work_plan(&j, &wl, chains, steps, nchain, rank, ranks)) != GR_OK) {
        gr_sweep_free(out);
        return rc;
    }
    j.wl = &wl;
    long team = 1;
#pragma omp parallel num_threads(team_size(cfg->threads)) default(none) shared(j, team)
    {
#ifdef _OPENMP
        if (omp_get_thread_num() == 0)
            team = omp_get_num_threads();
#endif
        work_loop(&j);
    }
    work_done(&wl);
    j.wl = NULL;
    out->threads_used = team;
    if (ranks > 1) {
        rc = share_points(out, chains, steps, ranks);
        if (rc != GR_OK) {
            gr_sweep_free(out);
            return rc;
        }
    }

    if (cfg->floquet) {
        /* after the sharing, so every rank holds every point: each computes all of them */
        const long count = (long)out->count;
#pragma omp parallel for schedule(dynamic, 1) num_threads(team_size(cfg->threads)) default(none)   \
    shared(j, out) firstprivate(count)
        for (long k = 0; k < count; k++)
            floquet_point(&j, &out->pts[k]);
    } else {
        for (size_t k = 0; k < out->count; k++)
            out->pts[k].sampled_period = out->pts[k].cls.period;
    }
    for (size_t k = 0; k < out->count; k++)
        if (out->pts[k].status != GR_OK)
            out->failed++;
    gr_error_clear();
    return GR_OK;
}

void
gr_sweep_free(gr_sweep *s)
{
    if (!s)
        return;
    for (size_t k = 0; s->pts && k < s->count; k++) {
        gr_poincare_free(&s->pts[k].samples);
        free(s->pts[k].outputs);
        free(s->pts[k].y_end);
        free(s->pts[k].error);
    }
    free(s->pts);
    memset(s, 0, sizeof *s);
}

/* ---- CSV ---- */

/* A CSV field from free text: quoted, with quotes doubled. */
static void
put_text(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void
put_double(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
}

static int
finish(gr_outfile *o, const char *path)
{
    FILE *f = gr_outfile_stream(o);
    if (ferror(f)) {
        gr_outfile_abort(o);
        return gr_error(GR_EIO, "cannot write: '%s'", path);
    }
    return gr_outfile_commit(o);
}

int
gr_sweep_write_csv(const gr_sweep *s, const char *path)
{
    return gr_sweep_write_csv_more(s, path, NULL);
}

int
gr_sweep_write_csv_more(const gr_sweep *s, const char *path, const gr_sweep_csv_more *more)
{
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    const char *pname = s->sys->param_name ? s->sys->param_name : "param";
    const char *tu = s->sys->time_unit ? s->sys->time_unit : "time";
    fprintf(f,
            "%s,direction,class,period,lambda_max_per_%s,lambda_max_per_period,"
            "lambda_max_se_per_%s,settled,residual_tol,trend,nu_per_period,sampled_period,"
            "floquet_max_modulus,floquet_modulus_err,floquet_crossing,floquet_verdict,"
            "floquet_period,forcing_period_%s,error%s\n",
            pname, tu, tu, tu, more ? more->header : "");
    for (size_t k = 0; k < s->count; k++) {
        const gr_sweep_point *pt = &s->pts[k];
        put_double(f, pt->param);
        fprintf(f, ",%s,%s,%d,", pt->direction > 0 ? "up" : "down",
                gr_poincare_motion_name(pt->cls.motion), pt->cls.period);
        if (pt->has_lyap) {
            put_double(f, pt->lyap.per_time);
            fputc(',', f);
            put_double(f, pt->lyap.per_period);
            fputc(',', f);
            put_double(f, pt->lyap.se_per_time);
        } else {
            fputs(",,", f);
        }
        fprintf(f, ",%d,", pt->status == GR_OK && pt->cls.settled);
        if (pt->status == GR_OK) {
            put_double(f, pt->cls.residual);
            fputc(',', f);
            put_double(f, pt->cls.trend);
            fputc(',', f);
            put_double(f, pt->cls.nu_per_period);
        } else {
            fputs(",,", f);
        }
        fprintf(f, ",%d,", pt->sampled_period);
        if (pt->has_floquet) {
            put_double(f, pt->floquet.max_modulus);
            fputc(',', f);
            put_double(f, pt->floquet.modulus_err);
            fprintf(f, ",%s,%s,%d", gr_floquet_crossing_name(pt->floquet.crossing),
                    gr_floquet_verdict_name(pt->floquet.verdict), pt->floquet.period);
        } else {
            fputs(",,,,", f);
        }
        fputc(',', f);
        put_double(f, pt->period);
        fputc(',', f);
        if (pt->error)
            put_text(f, pt->error);
        if (more)
            more->row(f, pt, more->ctx);
        fputc('\n', f);
    }
    return finish(o, path);
}

/* ---- two-parameter maps ---- */

static void journal_hooks(gr_sweep_journal *jr, size_t row, gr_sweep_cfg *cfg);

/* Row r of a map laid out without computing it: indices, directions, parameters and
 * y_end allocated, status GR_OK (filled by a failure or by another rank's points). */
static int
row_layout(const gr_system *sys, const gr_sweep_cfg *x, gr_sweep *r)
{
    memset(r, 0, sizeof *r);
    size_t ndir = x->direction == GR_SWEEP_BOTH ? 2 : 1, steps = (size_t)x->steps;
    r->sys = sys;
    r->count = steps * ndir;
    r->threads_used = 1;
    if (!(r->pts = calloc(r->count, sizeof *r->pts)))
        return GR_ENOMEM;
    for (size_t k = 0; k < r->count; k++) {
        gr_sweep_point *pt = &r->pts[k];
        bool down = x->direction == GR_SWEEP_DOWN || k >= steps;
        size_t pos = k % steps;
        pt->index = down ? (long)(steps - 1 - pos) : (long)pos;
        pt->direction = down ? -1 : +1;
        pt->param = gr_sweep_param(x, pt->index);
        if (!(pt->y_end = malloc(sys->n * sizeof *pt->y_end)))
            return GR_ENOMEM;
    }
    return GR_OK;
}

/* Row j: a copy of user with y_j set, then the row's sweep on one thread. A refused y gives
 * a row of failed points (the sweep of a user struct that cannot be made). */
static int
map_row(const gr_system *sys, const void *user, const gr_sweep_map_cfg *cfg, size_t j,
        gr_sweep_map *out)
{
    void *u = malloc(sys->user_size);
    if (!u)
        return gr_error(GR_ENOMEM, "out of memory for a map row: '%zu'", j);
    memcpy(u, user, sys->user_size);
    gr_sweep_cfg rc_cfg = cfg->x;
    rc_cfg.threads = 1;
    rc_cfg.mpi_off = true;
    rc_cfg.on_point = NULL;
    rc_cfg.on_chain = NULL;
    rc_cfg.resume = NULL;
    rc_cfg.resume_chain = NULL;
    rc_cfg.progress = NULL;
    if (cfg->journal)
        journal_hooks(cfg->journal, j, &rc_cfg);
    int rc = cfg->set_y(u, out->y[j], cfg->set_y_ctx);
    char why[256] = "";
    if (rc != GR_OK) {
        snprintf(why, sizeof why, "%s", gr_error_msg());
    }
    rc = rc == GR_OK ? gr_sweep_run(sys, u, &rc_cfg, &out->row[j]) : GR_EINVAL;
    if (rc == GR_EINVAL && why[0]) {
        /* lay the row out as failed points so the grid stays whole */
        gr_sweep *r = &out->row[j];
        rc = row_layout(sys, &rc_cfg, r);
        for (size_t k = 0; rc == GR_OK && k < r->count; k++) {
            gr_sweep_point *pt = &r->pts[k];
            pt->status = GR_EINVAL;
            pt->cls.motion = GR_MOTION_FAILED;
            pt->error = strdup(why);
        }
        r->failed = r->count;
        if (rc != GR_OK)
            rc = gr_error(GR_ENOMEM, "out of memory for a map row: '%zu'", j);
    }
    free(u);
    return rc;
}

int
gr_sweep_map_run(const gr_system *sys, const void *user, const gr_sweep_map_cfg *cfg,
                 gr_sweep_map *out)
{
    memset(out, 0, sizeof *out);
    if (!cfg->set_y)
        return gr_error(GR_EINVAL, "a map needs a setter of its second parameter: '%s'",
                        cfg->y_name ? cfg->y_name : "y");
    if (cfg->y_steps < 1 || cfg->y_steps > 1000000 || !(cfg->y_from <= cfg->y_to))
        return gr_error(GR_EINVAL,
                        "a map's y range must have from <= to and 1 to 1e6 steps: "
                        "'%ld'",
                        cfg->y_steps);
    if (cfg->threads < 0 || cfg->threads > GR_SWEEP_THREADS_MAX)
        return gr_error(GR_EINVAL, "threads must be from 0 to %d: '%d'", GR_SWEEP_THREADS_MAX,
                        cfg->threads);
    /* the row settings checked once, before any work (a bad x range is not a failed row) */
    {
        job probe = {.sys = sys, .user = user, .cfg = &cfg->x};
        int rc = check_cfg(sys, &cfg->x, &probe);
        if (rc != GR_OK)
            return rc;
    }
    const size_t rows = (size_t)cfg->y_steps;
    out->rows = rows;
    out->y_name = cfg->y_name ? cfg->y_name : "y";
    out->y = calloc(rows, sizeof *out->y);
    out->row = calloc(rows, sizeof *out->row);
    if (!out->y || !out->row) {
        gr_sweep_map_free(out);
        return gr_error(GR_ENOMEM, "out of memory for a map of %zu rows: '%s'", rows, "map");
    }
    /* every rank knows every row's y (the rows it does not compute come from others) */
    for (size_t j = 0; j < rows; j++)
        out->y[j] = cfg->y_steps <= 1 ? cfg->y_from
                    : j == rows - 1   ? cfg->y_to
                                      : cfg->y_from
                                          + (cfg->y_to - cfg->y_from)
                                                * ((double)j / (double)(cfg->y_steps - 1));
    int first_rc = GR_OK;
    char first_msg[512] = "";
    /* With MPI, rank r computes the rows j with j % ranks == r, then every rank gets every
     * row (each row's numbers depend on its y alone, so the split changes nothing). */
    const int rank = cfg->mpi_off ? 0 : gr_sweep_mpi_rank();
    const int ranks = cfg->mpi_off ? 1 : gr_sweep_mpi_size();
    const long nrows = (long)rows;
#pragma omp parallel for schedule(dynamic, 1) num_threads(team_size(cfg->threads)) default(none)   \
    shared(sys, user, cfg, out, first_rc, first_msg) firstprivate(nrows, rank, ranks)
    for (long j = 0; j < nrows; j++) {
        if ((int)(j % ranks) != rank)
            continue;
        int rc = map_row(sys, user, cfg, (size_t)j, out);
        if (rc != GR_OK) {
#pragma omp critical(gr_sweep_map_error)
            if (first_rc == GR_OK) {
                first_rc = rc;
                snprintf(first_msg, sizeof first_msg, "%s", gr_error_msg());
            }
        }
    }
    if (ranks > 1) {
        /* every rank takes part in the sharing, even one whose rows failed */
        int rc = share_rows(sys, cfg, out, ranks);
        if (first_rc == GR_OK && rc != GR_OK) {
            first_rc = rc;
            snprintf(first_msg, sizeof first_msg, "%s", gr_error_msg());
        }
    }
    if (first_rc != GR_OK) {
        gr_sweep_map_free(out);
        return gr_error(first_rc, "%s", first_msg);
    }
    gr_error_clear();
    return GR_OK;
}

void
gr_sweep_map_free(gr_sweep_map *m)
{
    if (!m)
        return;
    for (size_t j = 0; m->row && j < m->rows; j++)
        gr_sweep_free(&m->row[j]);
    free(m->row);
    free(m->y);
    memset(m, 0, sizeof *m);
}

size_t
gr_sweep_map_failed(const gr_sweep_map *m)
{
    size_t n = 0;
    for (size_t j = 0; j < m->rows; j++)
        n += m->row[j].failed;
    return n;
}

int
gr_sweep_map_write_csv(const gr_sweep_map *m, const char *path)
{
    return gr_sweep_map_write_csv_labelled(m, NULL, 1, NULL, path);
}

int
gr_sweep_map_write_csv_labelled(const gr_sweep_map *maps, const char *const *labels, size_t n,
                                const char *label_name, const char *path)
{
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    const gr_sweep_map *m = &maps[0];
    const gr_system *sys = m->rows ? m->row[0].sys : NULL;
    const char *xname = sys && sys->param_name ? sys->param_name : "param";
    if (label_name)
        fprintf(f, "%s,", label_name);
    fprintf(f,
            "%s,%s,direction,class,period,lambda_max_per_period,lambda_max_se_per_period,"
            "floquet_max_modulus,floquet_crossing,floquet_verdict,error\n",
            m->y_name, xname);
    for (size_t i = 0; i < n; i++) {
        m = &maps[i];
        for (size_t j = 0; j < m->rows; j++)
            for (size_t k = 0; k < m->row[j].count; k++) {
                const gr_sweep_point *pt = &m->row[j].pts[k];
                if (label_name)
                    fprintf(f, "%s,", labels[i]);
                put_double(f, m->y[j]);
                fputc(',', f);
                put_double(f, pt->param);
                fprintf(f, ",%s,%s,%d,", pt->direction > 0 ? "up" : "down",
                        gr_poincare_motion_name(pt->cls.motion), pt->cls.period);
                if (pt->has_lyap) {
                    put_double(f, pt->lyap.per_period);
                    fputc(',', f);
                    put_double(f, pt->lyap.se_per_period);
                } else {
                    fputc(',', f);
                }
                fputc(',', f);
                if (pt->has_floquet) {
                    put_double(f, pt->floquet.max_modulus);
                    fprintf(f, ",%s,%s,", gr_floquet_crossing_name(pt->floquet.crossing),
                            gr_floquet_verdict_name(pt->floquet.verdict));
                } else {
                    fputs(",,,", f);
                }
                if (pt->error)
                    put_text(f, pt->error);
                fputc('\n', f);
            }
    }
    return finish(o, path);
}

int
gr_sweep_write_points_csv(const gr_sweep *s, const char *path)
{
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    const gr_system *sys = s->sys;
    fprintf(f, "%s,direction,k,t_%s", sys->param_name ? sys->param_name : "param",
            sys->time_unit ? sys->time_unit : "time");
    for (size_t i = 0; i < sys->n; i++) {
        if (sys->state_names)
            fprintf(f, ",%s", sys->state_names[i]);
        else
            fprintf(f, ",y%zu", i);
    }
    for (size_t i = 0; i < sys->nout; i++) {
        if (sys->output_names)
            fprintf(f, ",%s", sys->output_names[i]);
        else
            fprintf(f, ",out%zu", i);
    }
    fputc('\n', f);
    for (size_t k = 0; k < s->count; k++) {
        const gr_sweep_point *pt = &s->pts[k];
        const gr_poincare *p = &pt->samples;
        for (size_t m = 0; m < p->count; m++) {
            put_double(f, pt->param);
            fprintf(f, ",%s,%zu,", pt->direction > 0 ? "up" : "down", m);
            put_double(f, p->t_first + (double)m * p->period);
            for (size_t i = 0; i < p->n; i++) {
                fputc(',', f);
                put_double(f, p->pts[m * p->n + i]);
            }
            for (size_t i = 0; pt->outputs && i < sys->nout; i++) {
                fputc(',', f);
                put_double(f, pt->outputs[m * sys->nout + i]);
            }
            fputc('\n', f);
        }
    }
    return finish(o, path);
}

/* ---- the journal: finished work as it comes, and resuming from it ----
 *
 * One text line per record, every double as %.17g (strtod reads it back exactly), each line
 * ending in " #" and the FNV-1a hash (16 hex digits) of what precedes it, so that a line
 * changed or damaged in a way that still parses is refused, naming it. The first line records
 * the settings that decide the numbers; a journal written with other settings is refused.
 * Records: `chain` (the part of a point its chain computed: period, y_end and, when the chain
 * sampled it, the samples), written as soon as the chain has passed the point, and `point`
 * (the whole point, classified, exponent included). A point resumes whole from its `point`
 * line; from a `chain` line its chain goes on at once and only the rest is computed again.
 *
 * Each line is formatted in memory and written whole with pwrite at the end of the last whole
 * line (so a line can never fuse with the next one); a write that fails (a full disk) is
 * truncated back, and the line stays in memory and is tried again before the next line and by
 * gr_sweep_journal_flush. The file is opened once and locked whole for the run (an open file
 * description lock where the kernel has one, else a POSIX record lock), so that a second
 * sweep on it is refused, and read through the same descriptor: closing any descriptor of the
 * file would drop a POSIX record lock. It is appended to in place, not through
 * gr_outfile: it is a log that must survive an interruption, not an output that appears
 * whole; gr_outfile_claim makes it an output of the run all the same, so no other output of
 * the run (a --csv of the same name) can replace it.
 *
 * GEARRIG_JOURNAL_STOP_AFTER=K (for tests, as GEARRIG_FAIL_ALLOC_AFTER): the process stops
 * itself (SIGSTOP) right after writing its K-th line, inside the lock that serialises the
 * writers, so a test can interrupt a sweep at a known point without racing it. */

#define JOURNAL_MAGIC "gearrig-sweep-journal 2"
#if !defined(F_OFD_SETLK) && defined(__linux__)
#define F_OFD_SETLK 37 /* <fcntl.h> defines it only under _GNU_SOURCE; Linux's value */
#endif
#ifndef F_OFD_SETLK
#define F_OFD_SETLK F_SETLK
#endif

/* A growing text line. */
typedef struct {
    char *s;
    size_t len, cap;
    bool oom;
} linebuf;

static void
lb_printf(linebuf *b, const char *fmt, ...)
{
    if (b->oom)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(b->s ? b->s + b->len : NULL, b->s ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->oom = true;
            return;
        }
        if (b->s && b->len + (size_t)n < b->cap) {
            b->len += (size_t)n;
            return;
        }
        size_t cap = 2 * (b->len + (size_t)n + 1) + 256;
        char *ns = realloc(b->s, cap);
        if (!ns) {
            b->oom = true;
            return;
        }
        b->s = ns;
        b->cap = cap;
    }
}

static void
lb_values(linebuf *b, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        lb_printf(b, " %.17g", v[i]);
}

/* End the line: " #<hash of what precedes>\n". */
static void
lb_seal(linebuf *b)
{
    uint64_t h = gr_hash_fnv1a(GR_FNV_OFFSET, b->s ? b->s : "", b->len);
    lb_printf(b, " #%016" PRIx64 "\n", h);
}

/* The context the hooks get: the journal and the map row the sweep is (0 for a sweep). */
typedef struct {
    gr_sweep_journal *jr;
    size_t row;
} journal_row;

struct gr_sweep_journal {
    int fd;
    char *path;
    const gr_system *sys;
    size_t steps;
    size_t rows;            /* 1 for a sweep; a map's y_steps */
    bool map;               /* records carry "row J " first (a map's journal) */
    journal_row *row_ctx;   /* rows of them */
    gr_sweep_point *loaded; /* rows * 2 * steps slots: per row (up, index), then (down, index) */
    bool *have;
    gr_sweep_point *part; /* chain parts, the same slots */
    bool *have_part;
    size_t nloaded, nparts;
    off_t end;      /* the end of the last whole line: where the next one goes */
    char **pending; /* sealed lines not yet written (a full disk), oldest first */
    size_t npending, cappending;
    int write_errno; /* errno of the last failed write, 0 when none */
    bool lost;       /* a line could not even be kept in memory */
    long written;    /* lines this run wrote */
    long stop_after; /* GEARRIG_JOURNAL_STOP_AFTER, 0: none */
};

static size_t
journal_slot(const gr_sweep_journal *jr, size_t row, const gr_sweep_point *pt)
{
    return row * 2 * jr->steps + (pt->direction > 0 ? 0 : jr->steps) + (size_t)pt->index;
}

/* The settings line (without its hash): everything that changes a point's numbers. */
static char *
journal_header(const gr_system *sys, const gr_sweep_cfg *cfg)
{
    gr_poincare_cfg pc = cfg->poincare;
    gr_lyap_cfg lc = cfg->lyap;
    if (gr_poincare_cfg_check(&pc) != GR_OK)
        return NULL;
    /* periods 0 means sample_periods (sweep.h), as gr_sweep_run reads it; checked as such
     * (found by QA: --lyapunov --journal failed with the default periods) */
    if (lc.periods == 0)
        lc.periods = pc.sample_periods;
    if (cfg->lyapunov && gr_lyapunov_cfg_check(&lc) != GR_OK)
        return NULL;
    const char *tag = cfg->journal_tag ? cfg->journal_tag : "";
    if (strchr(tag, '\n') || strchr(tag, '#'))
        return NULL; /* the header is one line, and '#' starts its hash */
    linebuf b = {0};
    /* sinks=scatter: a clearly contracting point is resolved through the measured scatter or
     * unresolved (resolve_point); a journal of the rule before it, which wrote such points
     * quasi-periodic, is refused at this field rather than resumed with the old classes. */
    lb_printf(&b,
              "%s n=%zu nout=%zu param=%s from=%.17g to=%.17g steps=%ld direction=%d "
              "chains=%ld continue=%d transient=%ld samples=%ld period_max=%d "
              "period_rtol=%.17g period_atol_factor=%.17g settle_ratio=%.17g "
              "lambda_zero=%.17g nu_chaos=%.17g sinks=scatter lyapunov=%d lyap_periods=%ld "
              "renorm=%ld d0=%.17g batches=%ld rtol=%.17g atol=%.17g y0=",
              JOURNAL_MAGIC, sys->n, sys->nout, sys->param_name ? sys->param_name : "", cfg->from,
              cfg->to, cfg->steps, (int)cfg->direction, cfg->chains ? cfg->chains : 1,
              (int)cfg->continue_from, pc.transient_periods, pc.sample_periods, pc.period_max,
              pc.period_rtol, pc.period_atol_factor, pc.settle_ratio, pc.lambda_zero_per_period,
              pc.nu_chaos, (int)cfg->lyapunov, cfg->lyapunov ? lc.periods : 0L,
              cfg->lyapunov ? lc.renorm_periods : 0L, cfg->lyapunov ? lc.d0 : 0.0,
              cfg->lyapunov ? lc.batches : 0L, sys->ode.rtol, sys->ode.atol);
    for (size_t i = 0; i < sys->n; i++)
        lb_printf(&b, "%s%.17g", i ? "," : "", cfg->y0[i]);
    /* The caller's part comes last, so that the settings above keep their place. */
    if (*tag)
        lb_printf(&b, " %s", tag);
    if (b.oom) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

/* The first field (up to a space) where two header lines differ, for the message: its
 * name, the part before '='. A field that only one line has counts as the difference. */
static void
journal_first_difference(const char *a, const char *b, char *name, size_t cap)
{
    size_t i = 0, field = 0;
    for (; a[i] && a[i] == b[i]; i++)
        if (a[i] == ' ')
            field = i + 1;
    const char *f = a + field;
    if (!a[i] && b[i] == ' ')
        f = b + i + 1;
    else if (!b[i] && a[i] == ' ')
        f = a + i + 1;
    size_t n = strcspn(f, " =");
    snprintf(name, cap, "%.*s", (int)(n < cap ? n : cap - 1), f);
}

/* The samples and outputs of a point: count, then (when count > 0) t_first, period, the
 * samples, extent, peak, and the outputs behind a flag. */
static void
put_samples(linebuf *b, const gr_system *sys, const gr_sweep_point *pt)
{
    const gr_poincare *p = &pt->samples;
    lb_printf(b, " %zu", p->pts ? p->count : (size_t)0);
    if (!p->pts || p->count == 0)
        return;
    lb_printf(b, " %.17g %.17g", p->t_first, p->period);
    lb_values(b, p->pts, p->count * p->n);
    lb_values(b, p->extent, p->n);
    lb_values(b, p->peak, p->n);
    lb_printf(b, " %d", pt->outputs != NULL);
    if (pt->outputs)
        lb_values(b, pt->outputs, p->count * sys->nout);
}

/* Write one sealed line whole at jr->end; on failure cut back what got written. */
static int
write_whole(gr_sweep_journal *jr, const char *line)
{
    size_t len = strlen(line), done = 0;
    while (done < len) {
        ssize_t w = pwrite(jr->fd, line + done, len - done, jr->end + (off_t)done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            jr->write_errno = w < 0 ? errno : EIO;
            /* Cut the part that got written: a later line starts at jr->end anyway (pwrite,
             * not append), and this one is written again whole. */
            if (done > 0 && ftruncate(jr->fd, jr->end) != 0)
                (void)0; /* the next line overwrites the part from jr->end on */
            return GR_EIO;
        }
        done += (size_t)w;
    }
    jr->end += (off_t)len;
    if (++jr->written == jr->stop_after)
        raise(SIGSTOP); /* GEARRIG_JOURNAL_STOP_AFTER: see above */
    return GR_OK;
}

/* The pending lines, oldest first; GR_OK when none is left. */
static int
write_pending(gr_sweep_journal *jr)
{
    size_t k = 0;
    while (k < jr->npending && write_whole(jr, jr->pending[k]) == GR_OK)
        free(jr->pending[k++]);
    if (k) /* (pending is NULL until a line has had to wait) */
        memmove(jr->pending, jr->pending + k, (jr->npending - k) * sizeof *jr->pending);
    jr->npending -= k;
    return jr->npending ? GR_EIO : GR_OK;
}

/* Journal one line (taken over): now, or kept for later when the disk refuses it. */
static void
journal_emit(gr_sweep_journal *jr, linebuf *b)
{
    lb_seal(b);
    if (b->oom) {
        free(b->s);
        jr->lost = true;
        return;
    }
    if (write_pending(jr) == GR_OK && write_whole(jr, b->s) == GR_OK) {
        free(b->s);
        return;
    }
    if (jr->npending == jr->cappending) {
        size_t cap = jr->cappending ? 2 * jr->cappending : 16;
        char **more = realloc(jr->pending, cap * sizeof *more);
        if (!more) {
            free(b->s);
            jr->lost = true;
            return;
        }
        jr->pending = more;
        jr->cappending = cap;
    }
    jr->pending[jr->npending++] = b->s;
}

/* A map's records start with their row. */
static void
lb_row(linebuf *b, const journal_row *r)
{
    if (r->jr->map)
        lb_printf(b, "row %zu ", r->row);
}

static void
journal_write(const gr_system *sys, const gr_sweep_point *pt, void *ctx)
{
    const journal_row *r = ctx;
    gr_sweep_journal *jr = r->jr;
    if (pt->status != GR_OK)
        return; /* failed points are computed again on resuming */
    linebuf b = {0};
    lb_row(&b, r);
    lb_printf(&b, "point %d %ld %.17g %d %d %d %.17g %.17g %.17g %d %d", pt->direction, pt->index,
              pt->period, (int)pt->cls.motion, pt->cls.period, (int)pt->cls.settled,
              pt->cls.residual, pt->cls.trend, pt->cls.nu_per_period, (int)pt->cls.lambda_used,
              (int)pt->has_lyap);
    const gr_lyap *l = &pt->lyap;
    lb_printf(&b, " %.17g %.17g %.17g %.17g %ld %.17g", l->per_time, l->per_period, l->se_per_time,
              l->se_per_period, l->intervals, l->span);
    put_samples(&b, sys, pt);
    lb_values(&b, pt->y_end, sys->n);
    journal_emit(jr, &b);
}

static void
journal_chain(const gr_system *sys, const gr_sweep_point *pt, void *ctx)
{
    const journal_row *r = ctx;
    gr_sweep_journal *jr = r->jr;
    linebuf b = {0};
    lb_row(&b, r);
    lb_printf(&b, "chain %d %ld %.17g", pt->direction, pt->index, pt->period);
    put_samples(&b, sys, pt);
    lb_values(&b, pt->y_end, sys->n);
    journal_emit(jr, &b);
}

/* Read numbers from a line; ok turns false when it runs out or a field is not a number. */
typedef struct {
    const char *s;
    bool ok;
} cursor;

static double
next_double(cursor *c)
{
    char *end;
    double v = strtod(c->s, &end);
    if (end == c->s)
        c->ok = false;
    c->s = end;
    return v;
}

static long
next_long(cursor *c)
{
    char *end;
    long v = strtol(c->s, &end, 10);
    if (end == c->s)
        c->ok = false;
    c->s = end;
    return v;
}

static bool
next_values(cursor *c, double *v, size_t n)
{
    for (size_t i = 0; i < n && c->ok; i++)
        v[i] = next_double(c);
    return c->ok;
}

/* The samples part (see put_samples) into pt; false when malformed. */
static bool
parse_samples(const gr_sweep_journal *jr, cursor *c, gr_sweep_point *pt, bool required)
{
    const size_t n = jr->sys->n, nout = jr->sys->nout;
    long count = next_long(c);
    if (!c->ok || count < (required ? 1 : 0) || count > 100000000L)
        return false;
    if (count == 0)
        return true;
    /* Every value takes two characters of the line at least (a digit and a space): a count
     * the rest of the line cannot hold is refused before its memory is asked for (a
     * fuzzer's finding: 88888888 samples claimed in a 38-byte journal). */
    const size_t room = strlen(c->s) / 2;
    if ((size_t)count > room / (n ? n : 1))
        return false;
    gr_poincare *p = &pt->samples;
    p->t_first = next_double(c);
    p->period = next_double(c);
    p->n = n;
    p->count = (size_t)count;
    p->pts = malloc(p->count * n * sizeof *p->pts);
    p->extent = malloc(n * sizeof *p->extent);
    p->peak = malloc(n * sizeof *p->peak);
    if (!c->ok || !p->pts || !p->extent || !p->peak)
        return false;
    if (!next_values(c, p->pts, p->count * n) || !next_values(c, p->extent, n)
        || !next_values(c, p->peak, n))
        return false;
    long has_out = next_long(c);
    if (!c->ok || (has_out != 0 && has_out != 1))
        return false;
    if (has_out) {
        if (!nout || !(pt->outputs = malloc(p->count * nout * sizeof *pt->outputs))
            || !next_values(c, pt->outputs, p->count * nout))
            return false;
    }
    return true;
}

/* One record (its hash already checked and cut off) into *pt, its arrays allocated here;
 * *whole tells a `point` from a `chain`. False on a malformed line. */
static bool
journal_parse(const gr_sweep_journal *jr, const char *line, gr_sweep_point *pt, bool *whole,
              size_t *row)
{
    const size_t n = jr->sys->n;
    memset(pt, 0, sizeof *pt);
    cursor c = {.ok = true};
    *row = 0;
    if (jr->map) {
        if (strncmp(line, "row ", 4) != 0 || !(line[4] >= '0' && line[4] <= '9'))
            return false;
        c.s = line + 4;
        long j = next_long(&c);
        if (!c.ok || j < 0 || (size_t)j >= jr->rows || *c.s != ' ')
            return false;
        *row = (size_t)j;
        line = c.s + 1;
    }
    if (strncmp(line, "point ", 6) == 0)
        *whole = true;
    else if (strncmp(line, "chain ", 6) == 0)
        *whole = false;
    else
        return false;
    c.s = line + 6;
    pt->direction = (int)next_long(&c);
    pt->index = next_long(&c);
    pt->period = next_double(&c);
    if (!c.ok || (pt->direction != 1 && pt->direction != -1) || pt->index < 0
        || (size_t)pt->index >= jr->steps)
        return false;
    if (*whole) {
        long motion = next_long(&c);
        pt->cls.motion = (gr_motion)motion;
        pt->cls.period = (int)next_long(&c);
        pt->cls.settled = next_long(&c) != 0;
        pt->cls.residual = next_double(&c);
        pt->cls.trend = next_double(&c);
        pt->cls.nu_per_period = next_double(&c);
        pt->cls.lambda_used = next_long(&c) != 0;
        pt->has_lyap = next_long(&c) != 0;
        pt->lyap.per_time = next_double(&c);
        pt->lyap.per_period = next_double(&c);
        pt->lyap.se_per_time = next_double(&c);
        pt->lyap.se_per_period = next_double(&c);
        pt->lyap.intervals = next_long(&c);
        pt->lyap.span = next_double(&c);
        if (!c.ok || motion < 0 || motion >= GR_MOTION_FAILED)
            return false;
    }
    if (!parse_samples(jr, &c, pt, *whole))
        return false;
    if (!(pt->y_end = malloc(n * sizeof *pt->y_end)) || !next_values(&c, pt->y_end, n))
        return false;
    while (*c.s == ' ')
        c.s++;
    return c.ok && *c.s == '\0';
}

static void
point_free(gr_sweep_point *pt)
{
    gr_poincare_free(&pt->samples);
    free(pt->outputs);
    free(pt->y_end);
    free(pt->error);
    memset(pt, 0, sizeof *pt);
}

static double *
copy_of(const double *v, size_t n)
{
    double *c = v ? malloc(n * sizeof *c) : NULL;
    if (c)
        memcpy(c, v, n * sizeof *c);
    return c;
}

/* Copy a loaded record's samples and outputs into pt; false when memory runs out. */
static bool
copy_samples(const gr_system *sys, gr_sweep_point *pt, const gr_sweep_point *from)
{
    const gr_poincare *p = &from->samples;
    if (!p->pts)
        return true; /* a chain part without samples (GR_CONTINUE_TRANSIENT) */
    gr_poincare q = *p;
    q.pts = copy_of(p->pts, p->count * p->n);
    q.extent = copy_of(p->extent, p->n);
    q.peak = copy_of(p->peak, p->n);
    double *outputs = from->outputs ? copy_of(from->outputs, p->count * sys->nout) : NULL;
    if (!q.pts || !q.extent || !q.peak || (from->outputs && !outputs)) {
        gr_poincare_free(&q);
        free(outputs);
        return false;
    }
    pt->samples = q;
    pt->outputs = outputs;
    return true;
}

static bool
journal_resume(const gr_system *sys, gr_sweep_point *pt, void *ctx)
{
    const journal_row *r = ctx;
    gr_sweep_journal *jr = r->jr;
    size_t k = journal_slot(jr, r->row, pt);
    if (!jr->have[k])
        return false;
    const gr_sweep_point *from = &jr->loaded[k];
    if (!copy_samples(sys, pt, from))
        return false; /* out of memory: compute it again instead */
    pt->period = from->period;
    pt->cls = from->cls;
    pt->has_lyap = from->has_lyap;
    pt->lyap = from->lyap;
    memcpy(pt->y_end, from->y_end, sys->n * sizeof *pt->y_end);
    return true;
}

static bool
journal_resume_chain(const gr_system *sys, gr_sweep_point *pt, void *ctx)
{
    const journal_row *r = ctx;
    gr_sweep_journal *jr = r->jr;
    size_t k = journal_slot(jr, r->row, pt);
    if (!jr->have_part[k])
        return false;
    const gr_sweep_point *from = &jr->part[k];
    if (!copy_samples(sys, pt, from))
        return false;
    pt->period = from->period;
    memcpy(pt->y_end, from->y_end, sys->n * sizeof *pt->y_end);
    return true;
}

/* Check a line's hash and cut it off (line is modified); false when it does not match. */
static bool
unseal(char *line)
{
    size_t len = strlen(line);
    if (len < 18 || line[len - 18] != ' ' || line[len - 17] != '#')
        return false;
    char *end;
    errno = 0;
    unsigned long long want = strtoull(line + len - 16, &end, 16);
    if (errno || *end != '\0' || strspn(line + len - 16, "0123456789abcdef") != 16)
        return false;
    line[len - 18] = '\0';
    return gr_hash_fnv1a(GR_FNV_OFFSET, line, len - 18) == (uint64_t)want;
}

/* The whole file behind fd into a NUL-terminated buffer (caller frees); NULL on error. */
static char *
read_all(int fd, size_t *len)
{
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n + 1 == cap) {
            char *nb = realloc(buf, 2 * cap);
            if (!nb)
                break;
            buf = nb;
            cap *= 2;
        }
        ssize_t r = pread(fd, buf + n, cap - n - 1, (off_t)n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            break;
        if (r == 0) {
            buf[n] = '\0';
            *len = n;
            return buf;
        }
        n += (size_t)r;
    }
    free(buf);
    return NULL;
}

/* Keep a parsed record in its slot (a later line of the same kind replaces an earlier one;
 * a chain part with samples is worth more than one without). */
static void
keep_record(gr_sweep_journal *jr, size_t row, gr_sweep_point *pt, bool whole)
{
    size_t k = journal_slot(jr, row, pt);
    gr_sweep_point *slots = whole ? jr->loaded : jr->part;
    bool *have = whole ? jr->have : jr->have_part;
    if (have[k] && !whole && slots[k].samples.pts && !pt->samples.pts) {
        point_free(pt);
        return;
    }
    if (have[k])
        point_free(&slots[k]);
    else if (whole)
        jr->nloaded++;
    else
        jr->nparts++;
    slots[k] = *pt;
    have[k] = true;
}

/* Point cfg's hooks at the journal, for map row `row` (0 for a sweep). */
static void
journal_hooks(gr_sweep_journal *jr, size_t row, gr_sweep_cfg *cfg)
{
    cfg->on_point = journal_write;
    cfg->on_chain = journal_chain;
    cfg->on_point_ctx = &jr->row_ctx[row];
    cfg->resume = journal_resume;
    cfg->resume_chain = journal_resume_chain;
    cfg->resume_ctx = &jr->row_ctx[row];
}

/* Read the journal in buf (len bytes): the header line (with its hash) must be `want`; the
 * records go into their slots. *keep gets the length of the whole lines to keep (a last
 * line cut short by an interruption is dropped), or -1 when the file holds no whole first
 * line but the beginning of `want` (a header cut before its newline): start afresh. */
static int
journal_read(gr_sweep_journal *jr, char *buf, size_t len, const char *want, const char *body,
             long *keep)
{
    const char *path = jr->path;
    char *nl = memchr(buf, '\n', len);
    *keep = 0;
    if (!nl) {
        if (len <= strlen(want) && memcmp(buf, want, len) == 0) {
            *keep = -1; /* empty, or the header cut short: nothing was journalled */
            return GR_OK;
        }
        return gr_error(GR_EFORMAT, "%s:1: not a sweep journal (no whole first line): '%s'", path,
                        path);
    }
    *nl = '\0';
    if (strncmp(buf, "gearrig-sweep-journal 1 ", 24) == 0)
        return gr_error(GR_EFORMAT,
                        "%s:1: journal of an older gearrig (format 1, without "
                        "checksums): '%s'",
                        path, path);
    if (strlen(buf) + 1 != strlen(want) || memcmp(buf, want, strlen(buf)) != 0) {
        char field[64];
        char *h = buf;
        bool sealed = unseal(h);
        journal_first_difference(h, body, field, sizeof field);
        return gr_error(GR_EFORMAT,
                        "%s:1: journal written by a sweep with other settings "
                        "(or not a journal%s; first difference at %s): '%s'",
                        path, sealed ? "" : ", or a damaged first line", field, path);
    }
    char *line = nl + 1;
    long lineno = 1;
    *keep = (long)(line - buf);
    while ((size_t)(line - buf) < len) {
        lineno++;
        nl = memchr(line, '\n', len - (size_t)(line - buf));
        if (!nl)
            break; /* cut short by an interruption: that record is computed again */
        *nl = '\0';
        if (!unseal(line))
            return gr_error(GR_EFORMAT,
                            "%s:%ld: journal line fails its checksum (changed or "
                            "damaged): '%s'",
                            path, lineno, path);
        gr_sweep_point pt;
        bool whole;
        size_t row;
        if (!journal_parse(jr, line, &pt, &whole, &row)) {
            point_free(&pt);
            return gr_error(GR_EFORMAT, "%s:%ld: malformed journal line: '%s'", path, lineno, path);
        }
        keep_record(jr, row, &pt, whole);
        line = nl + 1;
        *keep = (long)(line - buf);
    }
    return GR_OK;
}

/* The journal of a sweep (rows 1, map false) or of a map's rows; body is the header line
 * without its hash (taken over). */
static gr_sweep_journal *
journal_open(const char *path, const gr_system *sys, gr_sweep_cfg *cfg, char *body, size_t rows,
             bool map)
{
    /* Settings the run would refuse are refused before the file is made: a journal made
     * for them would refuse the corrected run that follows ("other settings"). */
    job check = {0};
    if (check_cfg(sys, cfg, &check) != GR_OK) {
        free(body);
        return NULL;
    }
    gr_sweep_journal *jr = calloc(1, sizeof *jr);
    size_t steps = cfg->steps > 0 ? (size_t)cfg->steps : 1;
    if (!body || !jr) {
        free(body);
        free(jr);
        gr_error(GR_EINVAL, "cannot start a journal for these sweep settings: '%s'", path);
        return NULL;
    }
    jr->fd = -1;
    jr->sys = sys;
    jr->steps = steps;
    jr->rows = rows;
    jr->map = map;
    jr->path = strdup(path);
    jr->row_ctx = calloc(rows, sizeof *jr->row_ctx);
    for (size_t r = 0; jr->row_ctx && r < rows; r++)
        jr->row_ctx[r] = (journal_row){.jr = jr, .row = r};
    jr->loaded = calloc(rows * 2 * steps, sizeof *jr->loaded);
    jr->have = calloc(rows * 2 * steps, sizeof *jr->have);
    jr->part = calloc(rows * 2 * steps, sizeof *jr->part);
    jr->have_part = calloc(rows * 2 * steps, sizeof *jr->have_part);
    linebuf header = {0};
    lb_printf(&header, "%s", body);
    lb_seal(&header);
    char *buf = NULL;
    size_t len = 0;
    long keep = 0;
    int rc = GR_OK;
    if (!jr->path || !jr->row_ctx || !jr->loaded || !jr->have || !jr->part || !jr->have_part
        || header.oom) {
        rc = gr_error(GR_ENOMEM, "out of memory for a journal: '%s'", path);
        goto out;
    }
    /* An output of this run: never an input, never the place of another output. */
    if ((rc = gr_outfile_claim(path)) != GR_OK)
        goto out;
    jr->fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NONBLOCK, 0666);
    struct stat st;
    if (jr->fd < 0 || fstat(jr->fd, &st) != 0) {
        rc = gr_error(GR_EIO, "cannot open the journal (%s): '%s'", strerror(errno), path);
        goto out;
    }
    if (!S_ISREG(st.st_mode)) {
        rc = gr_error(GR_EIO, "the journal is not a regular file: '%s'", path);
        goto out;
    }
    /* An open file description lock where the kernel has one (Linux 3.15): it conflicts
     * with a second open even in the same process, and closing another descriptor of the
     * file does not drop it. Else a POSIX record lock, per process. */
    struct flock lk = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
    int locked = fcntl(jr->fd, F_OFD_SETLK, &lk);
    if (locked != 0 && errno == EINVAL)
        locked = fcntl(jr->fd, F_SETLK, &lk);
    if (locked != 0) {
        if (errno == EACCES || errno == EAGAIN)
            rc = gr_error(GR_EIO,
                          "the journal is in use by another sweep (it holds the lock): "
                          "'%s'",
                          path);
        else
            rc = gr_error(GR_EIO, "cannot lock the journal (%s): '%s'", strerror(errno), path);
        goto out;
    }
    if (!(buf = read_all(jr->fd, &len))) {
        rc = gr_error(GR_EIO, "cannot read the journal (%s): '%s'", strerror(errno), path);
        goto out;
    }
    if ((rc = journal_read(jr, buf, len, header.s, body, &keep)) != GR_OK)
        goto out;
    /* Drop a cut line (or a cut header), so that appending starts on a line of its own. */
    if ((keep < 0 ? 0 : (size_t)keep) != len && ftruncate(jr->fd, keep < 0 ? 0 : keep) != 0) {
        rc = gr_error(GR_EIO, "cannot cut the partial last line of the journal (%s): '%s'",
                      strerror(errno), path);
        goto out;
    }
    jr->end = keep < 0 ? 0 : keep;
    if (keep <= 0 && write_whole(jr, header.s) != GR_OK) {
        rc = gr_error(GR_EIO, "cannot write the journal (%s): '%s'", strerror(jr->write_errno),
                      path);
        if (ftruncate(jr->fd, 0) != 0)
            (void)0; /* a cut header is started afresh by the next run */
        goto out;
    }
    /* Records only count for GEARRIG_JOURNAL_STOP_AFTER, so it is read after the header. */
    const char *stop = getenv("GEARRIG_JOURNAL_STOP_AFTER");
    jr->stop_after = stop ? strtol(stop, NULL, 10) : 0;
    jr->written = 0;
    if (!map)
        journal_hooks(jr, 0, cfg);
out:
    free(buf);
    free(body);
    free(header.s);
    if (rc != GR_OK) {
        gr_sweep_journal_close(jr);
        return NULL;
    }
    return jr;
}

gr_sweep_journal *
gr_sweep_journal_open(const char *path, const gr_system *sys, gr_sweep_cfg *cfg)
{
    return journal_open(path, sys, cfg, cfg->y0 ? journal_header(sys, cfg) : NULL, 1, false);
}

gr_sweep_journal *
gr_sweep_map_journal_open(const char *path, const gr_system *sys, gr_sweep_map_cfg *cfg)
{
    char *x = cfg->x.y0 && cfg->y_steps >= 1 ? journal_header(sys, &cfg->x) : NULL;
    const char *yn = cfg->y_name ? cfg->y_name : "y";
    char *body = NULL;
    if (x && !strpbrk(yn, " #\n")) {
        linebuf b = {0};
        lb_printf(&b, "%s map y=%s y_from=%.17g y_to=%.17g y_steps=%ld", x, yn, cfg->y_from,
                  cfg->y_to, cfg->y_steps);
        body = b.oom ? NULL : b.s;
        if (b.oom)
            free(b.s);
    }
    free(x);
    gr_sweep_journal *jr =
        journal_open(path, sys, &cfg->x, body, body ? (size_t)cfg->y_steps : 1, true);
    cfg->journal = jr;
    return jr;
}

size_t
gr_sweep_journal_resumed(const gr_sweep_journal *jr)
{
    return jr->nloaded;
}

size_t
gr_sweep_journal_resumed_parts(const gr_sweep_journal *jr)
{
    size_t n = 0;
    for (size_t k = 0; k < jr->rows * 2 * jr->steps; k++)
        n += jr->have_part[k] && !jr->have[k];
    return n;
}

size_t
gr_sweep_journal_pending(const gr_sweep_journal *jr)
{
    return jr->npending;
}

int
gr_sweep_journal_flush(gr_sweep_journal *jr)
{
    if (write_pending(jr) == GR_OK)
        return GR_OK;
    int e = jr->write_errno;
    gr_error(GR_EIO, "cannot write %zu lines of the journal (%s): '%s'", jr->npending, strerror(e),
             jr->path);
    errno = e;
    return GR_EIO;
}

int
gr_sweep_journal_close(gr_sweep_journal *jr)
{
    if (!jr)
        return GR_OK;
    int rc = GR_OK;
    if (jr->fd >= 0 && jr->npending && gr_sweep_journal_flush(jr) != GR_OK)
        rc = gr_error(GR_EIO,
                      "%zu records not journalled, a write to the journal failed (%s): "
                      "'%s'",
                      jr->npending, strerror(jr->write_errno), jr->path);
    else if (jr->lost)
        rc = gr_error(GR_ENOMEM, "out of memory for a journal line: '%s'", jr->path);
    if (jr->fd >= 0 && close(jr->fd) != 0 && rc == GR_OK)
        rc = gr_error(GR_EIO, "cannot close the journal (%s): '%s'", strerror(errno), jr->path);
    for (size_t k = 0; jr->loaded && jr->have && k < jr->rows * 2 * jr->steps; k++)
        if (jr->have[k])
            point_free(&jr->loaded[k]);
    for (size_t k = 0; jr->part && jr->have_part && k < jr->rows * 2 * jr->steps; k++)
        if (jr->have_part[k])
            point_free(&jr->part[k]);
    for (size_t k = 0; k < jr->npending; k++)
        free(jr->pending[k]);
    free(jr->pending);
    free(jr->loaded);
    free(jr->have);
    free(jr->part);
    free(jr->have_part);
    free(jr->row_ctx);
    free(jr->path);
    free(jr);
    return rc;
}
