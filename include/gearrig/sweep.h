/* include/gearrig/sweep.h: parameter sweeps with continuation, in parallel (OpenMP).
 *
 * One parameter of a system (gearrig/poincare.h) goes from `from` to `to` in `steps`
 * values, p_i = from + (to - from) i / (steps - 1), computed from i (never accumulated) so
 * that the upward and the downward sweep meet the very same values. Each point continues
 * from the final state of its neighbour: its transient starts where the previous point's
 * last Poincare sample left off (or its transient, see continue_from), at t = t0 (the
 * system is T-periodic, so the forcing phase matches). Sweeping up and down shows
 * hysteresis (coexisting attractors).
 *
 * Parallel work, and why the result does not depend on the thread count: continuation makes
 * each chain of points sequential, so the threads share out (a) the chains: the upward and
 * the downward sweep, and `chains` contiguous blocks of the range per direction, each
 * started from y0 (a setting of the sweep, never derived from the thread count), (b) the
 * Lyapunov estimates, one piece of work per point, ready as soon as its chain has passed the
 * point's transient, and (c) with continue_from = GR_CONTINUE_TRANSIENT, each point's
 * Poincare sampling, the chain then carrying only the transients. A thread runs a chain
 * alone until it ends; the others take the pieces the chains hand on, the dearest first.
 * None of these pieces feeds anything back into the chain. Every piece works on its own
 * copy of the user struct and writes only its own point, and the classification runs after
 * all pieces, in order. So 1 or 16 threads compute the same numbers, bit for bit.
 *
 * A point whose integration fails is kept as GR_MOTION_FAILED with its message; its chain
 * goes on from the last good state. Outputs are CSV through gr_outfile (temp + rename).
 */
#ifndef GEARRIG_SWEEP_H
#define GEARRIG_SWEEP_H

#include "gearrig/floquet.h"
#include "gearrig/lyapunov.h"
#include "gearrig/poincare.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef enum {
    GR_SWEEP_UP = 1,   /* from `from` to `to` */
    GR_SWEEP_DOWN = 2, /* from `to` back to `from` */
    GR_SWEEP_BOTH = 3  /* both, as two independent chains */
} gr_sweep_dir;

/* Where the next point of a chain starts. */
typedef enum {
    GR_CONTINUE_SAMPLES = 0, /* from this point's last Poincare sample (its final state) */
    GR_CONTINUE_TRANSIENT    /* from the end of its transient (its first sample): the chain
                              * then runs transients only, and each point's sampling is a
                              * task of its own beside it (more parallel work) */
} gr_sweep_continue;

typedef struct {
    double param;  /* p_i */
    int direction; /* +1 on the way up, -1 on the way down */
    long index;    /* i in p_i */
    double period; /* forcing period T at p_i [units of t] */
    gr_class cls;  /* the classification (motion FAILED when status != GR_OK) */
    bool has_lyap;
    gr_lyap lyap;        /* valid when has_lyap */
    gr_poincare samples; /* the Poincare samples (empty after a failure) */
    double *outputs;     /* samples.count x sys->nout derived outputs (NULL when nout = 0) */
    double *y_end;       /* the state the next point of the chain starts from (n values) */
    /* With cfg.floquet: the orbit found by Newton from the last sample and its multipliers
     * (gearrig/floquet.h), and the period the samples alone gave (sampled_period; the class
     * may have been corrected from it, see gr_sweep_cfg.floquet). */
    bool has_floquet;
    gr_floquet_summary floquet;
    int sampled_period;
    int status;  /* GR_OK, or the failure's code */
    char *error; /* the failure's message, else NULL */
} gr_sweep_point;

/* The most threads a sweep takes. The parallel work is the chains and one task per point,
 * so more threads than cores only wait; libgomp cannot start tens of thousands of threads
 * (a stack each) and crashes trying. 1024 is more than the largest shared-memory machine
 * has cores. */
#define GR_SWEEP_THREADS_MAX 1024

typedef struct {
    double from, to; /* parameter range [the system's unit of the parameter] */
    long steps;      /* parameter values, >= 1 (both ends included when >= 2) */
    gr_sweep_dir direction;
    long chains;                     /* continuation chains per direction, 1..steps (0: 1) */
    gr_sweep_continue continue_from; /* default GR_CONTINUE_SAMPLES */
    gr_poincare_cfg poincare;        /* transient, samples, classification tolerances */
    bool lyapunov;                   /* estimate lambda_max at every point */
    gr_lyap_cfg lyap;                /* its settings (periods: 0 means sample_periods) */
    /* Floquet check of every point that is not failed or chaotic by its exponent, after
     * all points are done (from each point's own samples, so resumed sweeps and any thread
     * count give the same): Newton on P^d from the last sample for d = each divisor of the
     * sampled period p in increasing order (d = 1, 2 for a point that is not periodic), and
     * the first orbit found that is stable or weakly stable, and lies among the samples
     * (every component within their range, widened by the same-point tolerance; for samples
     * that did not repeat, also closing in on it), gives the point its period. The columns
     * settled, residual_tol and trend stay the samples'. So a slowly converging period-1 orbit (a
     * multiplier near -1) that the samples read as period-2 is period-1 with the verdict
     * weakly-stable and the crossing period-doubling, and a period-2 orbit past the doubling stays
     * period-2 (its period-1 orbit is unstable). Without such an orbit the class stays the samples'
     * and the summary is that of period p (unstable or undecided). Periods above floquet_period_max
     * (0: 4) are not checked. Costs about 1 + 4 n (+ (1 + 2 n) per Newton step) maps of d periods
     * per candidate. */
    bool floquet;
    gr_floquet_cfg floquet_cfg; /* fd_step, near_band, newton_max; scale and tol: the point's */
    int floquet_period_max;
    int threads;      /* OpenMP threads, 0..GR_SWEEP_THREADS_MAX (0: OpenMP's default) */
    bool mpi_off;     /* with MPI running: compute everything on this rank alone */
    const double *y0; /* start of every chain (n values) */
    /* What else decides the numbers that these settings cannot see: the caller's model (a
     * hash of its config, its load, its base point). Written into the journal's first line
     * and compared on reopening; one line, no newline. NULL: nothing. */
    const char *journal_tag;
    /* Called after each finished point (resumed ones included), serialised: done of total
     * (with MPI, of the points this rank computes). NULL: none. For a progress bar; it must
     * not touch the sweep. */
    void (*progress)(size_t done, size_t total, void *ctx);
    void *progress_ctx;
    /* Called once per point when all its work is done (classified, exponent included),
     * serialised, in completion order (which varies with the threads): the hook to write
     * finished points as they come. Not called for resumed points. NULL: none. */
    void (*on_point)(const gr_system *sys, const gr_sweep_point *pt, void *ctx);
    void *on_point_ctx;
    /* Resuming: called, serialised, before each point is computed. Return true after
     * filling in a point finished in an earlier run: period, samples (malloc'd arrays,
     * freed by gr_sweep_free), outputs (malloc'd, or NULL without outputs), cls, has_lyap
     * and lyap, and y_end (n values, already allocated); the chain continues from y_end.
     * With y_end kept to 17 digits the resumed sweep equals an uninterrupted one, bit for
     * bit. NULL: compute everything. */
    bool (*resume)(const gr_system *sys, gr_sweep_point *pt, void *ctx);
    void *resume_ctx;
    /* The chain's part of a point, for a journal that keeps work as soon as it is final.
     * on_chain (with on_point_ctx) is called, serialised, when a chain has passed a point
     * whose remaining work runs as a task of its own (its exponent; with GR_CONTINUE_TRANSIENT
     * its sampling too, and again once sampled): period, y_end and, when computed, samples
     * and outputs are final; cls and lyap are not yet. Not called for a point finished on the
     * chain (no exponent, continued from the samples): on_point comes at once then.
     * resume_chain (with resume_ctx) is asked when resume returned false; return true after
     * filling in period, y_end and, if the chain had computed them, samples and outputs
     * (samples.count 0 otherwise): the chain continues from y_end and the rest of the point
     * is computed. NULL: none. */
    void (*on_chain)(const gr_system *sys, const gr_sweep_point *pt, void *ctx);
    bool (*resume_chain)(const gr_system *sys, gr_sweep_point *pt, void *ctx);
} gr_sweep_cfg;

typedef struct {
    const gr_system *sys;
    size_t count; /* points: the upward ones (increasing p), then the downward ones */
    gr_sweep_point *pts;
    size_t failed;     /* points with status != GR_OK */
    long threads_used; /* for the record: the team size OpenMP gave */
} gr_sweep;

/* MPI (a build with `make MPI=1`): gr_sweep_mpi_init() starts MPI unless it is running
 * already; gr_sweep_run() then runs the chains c with c % ranks == rank on each rank
 * (threads within it as usual) and broadcasts every point to every rank, so that all of
 * them return the whole sweep. The numbers are the same as one process's: each point
 * depends only on its start state and parameter. Give at least as many chains as ranks
 * (two directions count as two), or some ranks have nothing to do. on_point is called on
 * the rank that computed the point. Without MPI these are no-ops (rank 0 of 1). */
int gr_sweep_mpi_init(int *argc, char ***argv);
void gr_sweep_mpi_finalize(void); /* only when gr_sweep_mpi_init started MPI */
int gr_sweep_mpi_rank(void);
int gr_sweep_mpi_size(void);

/* The parameter value i of a sweep (0 <= i < steps). */
double gr_sweep_param(const gr_sweep_cfg *cfg, long i);

/* Run the sweep. user is the system's user struct with everything but the parameter set;
 * it is only read (copied per task). GR_OK even when points failed (see out->failed);
 * an error only for a bad configuration or memory. Free out with gr_sweep_free. */
int gr_sweep_run(const gr_system *sys, const void *user, const gr_sweep_cfg *cfg, gr_sweep *out);
void gr_sweep_free(gr_sweep *s); /* NULL is a no-op */

/* One row per parameter value: the parameter (headed by the system's param_name),
 * direction, class, period, lambda_max_per_<u>, lambda_max_per_period,
 * lambda_max_se_per_<u>, settled, residual_tol, trend, nu_per_period, sampled_period,
 * floquet_max_modulus, floquet_modulus_err, floquet_crossing, floquet_verdict,
 * floquet_period (of the orbit the multipliers are of), forcing_period_<u>, error, with <u>
 * the system's time_unit. Doubles as %.17g; an exponent or multiplier not computed is an
 * empty field. */
int gr_sweep_write_csv(const gr_sweep *s, const char *path);

/* The same with more columns after error, for a model with quantities of its own (the SDOF
 * pair's extremes and time in the gap, sdof_out.h): header (",a,b": the names, each led by
 * a comma) ends the header line, row() writes each row's fields the same way. */
typedef struct {
    const char *header;
    void (*row)(FILE *f, const gr_sweep_point *pt, void *ctx);
    void *ctx;
} gr_sweep_csv_more;
int gr_sweep_write_csv_more(const gr_sweep *s, const char *path, const gr_sweep_csv_more *more);

/* One row per Poincare sample: the parameter, direction, k, t_<u>, the states (headed by
 * the system's state_names) and the derived outputs (output_names). */
int gr_sweep_write_points_csv(const gr_sweep *s, const char *path);

typedef struct gr_sweep_journal gr_sweep_journal;

/* Two-parameter maps: a sweep of x (cfg.x, any direction and chains) repeated at each of
 * y_steps values y_j = y_from + (y_to - y_from) j / (y_steps - 1) of a second parameter,
 * which set_y sets in a copy of the user struct (the first, x, through the system's
 * set_param as usual). The rows run in parallel (cfg.threads, rows spread over the threads,
 * each row on one thread), each row's numbers those of gr_sweep_run alone at that y: the
 * map is the same for any thread count. With MPI running (gr_sweep_mpi_init), rank r
 * computes the rows j with j % ranks == r and every rank then holds every row: the same
 * numbers as one process (give at least as many rows as ranks). With a journal
 * (gr_sweep_map_journal_open), finished work is kept as it comes and read back, so an
 * interrupted map resumes to the same numbers. A row whose y set_y refuses is a row of
 * failed points. */
typedef struct {
    gr_sweep_cfg x;      /* the sweep of each row; its threads and journal hooks unused */
    double y_from, y_to; /* y_from <= y_to */
    long y_steps;        /* >= 1 */
    int (*set_y)(void *user, double y, void *ctx);
    void *set_y_ctx;
    const char *y_name;        /* CSV header of y, with its unit */
    int threads;               /* 0..GR_SWEEP_THREADS_MAX (0: OpenMP's default) */
    bool mpi_off;              /* with MPI running: compute every row on this rank alone */
    gr_sweep_journal *journal; /* set by gr_sweep_map_journal_open; NULL: none */
} gr_sweep_map_cfg;

typedef struct {
    size_t rows;
    double *y;     /* rows values */
    gr_sweep *row; /* rows sweeps */
    const char *y_name;
} gr_sweep_map;

int gr_sweep_map_run(const gr_system *sys, const void *user, const gr_sweep_map_cfg *cfg,
                     gr_sweep_map *out);
void gr_sweep_map_free(gr_sweep_map *m); /* NULL is a no-op */
/* One row per grid point: y, x, direction, class, period, lambda_max_per_period,
 * lambda_max_se_per_period, floquet_max_modulus, floquet_crossing, floquet_verdict, error;
 * empty fields where not computed. */
int gr_sweep_map_write_csv(const gr_sweep_map *m, const char *path);
/* The same for n maps of one grid, a first column headed label_name (e.g. "design") giving
 * labels[i] on the rows of maps[i]; n = 1 with label_name NULL is gr_sweep_map_write_csv. */
int gr_sweep_map_write_csv_labelled(const gr_sweep_map *maps, const char *const *labels, size_t n,
                                    const char *label_name, const char *path);
/* The points of the map that failed. */
size_t gr_sweep_map_failed(const gr_sweep_map *m);

/* A journal: finished work appended to a text file as it comes, and read back on the next
 * run so that an interrupted sweep resumes where it stopped, with output identical to an
 * uninterrupted run. Each line is a record with its own checksum: a point's chain part as
 * soon as its chain has passed it (on_chain), the whole point when it is finished
 * (on_point). gr_sweep_journal_open() locks path for the run (a second sweep on it is
 * refused), reads the records already there (creating it if absent), checks its first line
 * against the settings that decide the numbers (GR_EFORMAT naming path:1 when they differ,
 * path:N for a malformed line or one whose checksum fails; a last line cut short by the
 * interruption is dropped, and a file holding only the start of the header is started
 * afresh), and sets cfg's hooks to it. With the output guard on it is an output of the run
 * (gr_outfile_claim). Call gr_sweep_run(), then gr_sweep_journal_close(). A line the disk
 * refuses is never left half written: it is cut back and kept in memory, written before the
 * next line, and by gr_sweep_journal_flush() (GR_EIO with errno set to the cause while lines
 * are still pending; retry when the disk has room). gr_sweep_journal_close() tries once
 * more and returns GR_EIO if lines were lost. It is appended in place, not through
 * gr_outfile: it must survive the interruption it is for. With MPI, each rank journals (and
 * resumes) the points it computes: give each rank its own path. */
gr_sweep_journal *gr_sweep_journal_open(const char *path, const gr_system *sys, gr_sweep_cfg *cfg);
/* A map's journal: the same records, each led by its row ("row J "), under a first line of
 * the row sweep's settings (cfg->x, its journal_tag included) and the y range; each row's
 * sweep journals and resumes its own points. Sets cfg->journal. Call gr_sweep_map_run(),
 * then gr_sweep_journal_close(). With MPI, each rank journals the rows it computes: give
 * each rank its own path (a journal resumes the rows of the rank count it was made with;
 * with another count the rows are computed again and journalled beside). */
gr_sweep_journal *gr_sweep_map_journal_open(const char *path, const gr_system *sys,
                                            gr_sweep_map_cfg *cfg);
size_t gr_sweep_journal_resumed(const gr_sweep_journal *jr);       /* whole points read back */
size_t gr_sweep_journal_resumed_parts(const gr_sweep_journal *jr); /* chain parts only */
size_t gr_sweep_journal_pending(const gr_sweep_journal *jr);       /* lines not yet written */
int gr_sweep_journal_flush(gr_sweep_journal *jr);
int gr_sweep_journal_close(gr_sweep_journal *jr); /* NULL is a no-op */

#endif
