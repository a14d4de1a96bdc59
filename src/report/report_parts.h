/* src/report/report_parts.h: what the files of the report share (not a public header).
 *
 * The session as loaded (session.c), the state of a run kept in it (report_run.c), and
 * the writers of its figures (report_figures.c), summary.json (report_json.c) and HTML
 * (report_html.c). The public face is include/gearrig/report.h.
 */
#ifndef GEARRIG_REPORT_PARTS_H
#define GEARRIG_REPORT_PARTS_H

#include "gearrig/analysis.h"
#include "gearrig/bifurcation.h"
#include "gearrig/claims.h"
#include "gearrig/compare.h"
#include "gearrig/gearset.h"
#include "gearrig/harmonics.h"
#include "gearrig/json.h"
#include "gearrig/plot.h"
#include "gearrig/recording.h"
#include "gearrig/report.h"
#include "gearrig/vsensor.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#define MAX_SETUPS 16
#define MAX_EXAMPLES 4
#define MAX_RUNUPS 4
#define MAX_SWEEPS 8
#define MAX_DESIGNS 4
#define EXAMPLE_ORDERS 4
/* Room for the verdicts: each claim for every source and setup. */
#define MAX_CLAIM_RESULTS (4 * GR_MAX_CLAIMS * 8)
/* Inputs of a session at most (gr_session_inputs): the session file; per setup its gear,
 * test sidecar, recording and the sidecar's gear; per example its sidecar, recording and
 * gear; per run-up its sidecar, recording and gear; the claims and sweeps files; the
 * sweeps' gear configs. */
#define MAX_INPUTS (1 + 4 * MAX_SETUPS + 3 * MAX_EXAMPLES + 3 * MAX_RUNUPS + 2 + MAX_DESIGNS)

/* The Floquet crossings a study's figure marks, per design (report_floquet.c). */
#define REPORT_MAX_CROSSINGS 32

/* One sweep of one design, as the report keeps it. */
typedef struct {
    size_t n;
    double *param, *lambda, *dte_lo, *dte_hi; /* per point */
    int *motion, *period;
    double *pts_x, *pts_y; /* every Poincare sample: param, DTE */
    size_t npts;
    double chaotic_width; /* total parameter width classified chaotic */
    size_t unresolved;    /* points classified unresolved (never counted as chaotic) */
    /* The Floquet check (report_floquet.c): the sweep's CSV in the report folder, the
     * points with a multiplier summary, the crossings (gr_bifurcation_find; ncross_all may
     * exceed the REPORT_MAX_CROSSINGS kept) and where each is drawn: the DTE at the last
     * point of the orbit before it crosses. */
    char csv[96];
    size_t nfloquet;
    gr_bifurcation cross[REPORT_MAX_CROSSINGS];
    double cross_y[REPORT_MAX_CROSSINGS];
    size_t ncross, ncross_all;
} sweep_run;

typedef struct {
    char label[200];
    int param;
    double from, to, omega;
    double static_error_um; /* e of Eq. (9) set for this sweep; NAN: the gear configs' */
    long steps;             /* as run: coarse_steps, or dense_steps when dense */
    long coarse_steps;      /* the sweeps file's `steps` */
    long dense_steps;       /* its `dense_steps`, 0 when absent (the same at any density) */
    sweep_run run[MAX_DESIGNS];
} sweep_def;

typedef struct {
    long transient, samples;
    bool lyapunov;
    bool floquet;    /* the Floquet check at every point ([sweeps] floquet, default yes) */
    bool dense;      /* as run: [sweeps] density = dense, or gr_report_cfg.dense */
    bool dense_file; /* what the sweeps file says */
    char gear[MAX_DESIGNS][1024];
    int gear_line[MAX_DESIGNS]; /* of each design's gear key in the sweeps file */
    char name[MAX_DESIGNS][64];
    size_t ndesigns;
    sweep_def sw[MAX_SWEEPS];
    size_t n;
} sweeps;

/* A measured recording from another rig, shown for what a real spectrum looks like. Its
 * rate may be undocumented (fs_hz = 1: cycles per sample), so it is analysed here in one
 * Hann block of the largest power of two it holds, over the whole band to fs/2, rather
 * than by the 4096 Hz path of the setups. */
typedef struct {
    char label[200], path[1024];
    int line; /* of its recording key in the session file */
    gr_recording rec;
    size_t nfft;
    double df, mesh, shaft;
    gr_harmonics h[GR_REC_MAX_CHANNELS];
    double *spec; /* nch x (nfft / 2 + 1) peak amplitudes */
} example;

/* report_directions.c: a recording's accelerations along the line of action (n) and its
 * tangent (t), the friction direction, at each location that has x and y, as a recording
 * of their own, analysed as the others are. */
typedef struct {
    bool made; /* some location had both x and y */
    gr_recording rec;
    gr_analysis *an;
} report_dirs;

/* A recording whose speed varies ([runup.N] of the session): its order map
 * (report_ordermap.c). */
typedef struct {
    char label[200], path[1024];
    int line; /* of its recording key in the session file */
    gr_recording rec;
    double rpm_min, rpm_max, rpm_mean; /* the speed profile's (tacho or ridge) */
    int speed_source;                  /* GR_ORDERS_FROM_TACHO or _RIDGE; 0: none */
    char reason[320];                  /* why there is no map, "" when there is one */
    bool made;                         /* ordermap-<i>.png was written */
} runup;

typedef struct {
    char label[200], gear[1024], condition[64], test[1024];
    char section[32];                         /* "setup.N" */
    int gear_line, condition_line, test_line; /* of those keys in the session file */
    gr_gearset gs;
    char hash[17];
    gr_vsensor_run sim;
    gr_recording rec_sim, rec_test;
    gr_analysis *an_sim, *an_test;
    gr_comparison cmp;
    double mesh_hz;
    bool has_time;                 /* its time-signal figure was made */
    report_dirs dir_sim, dir_test; /* n and t of each recording (report_directions.c) */
} setup;

/* The report's coarse map of Omega x static error (report_map.c), what the page and
 * summary.json say of it. */
#define REPORT_MAP_NCLASS 8
typedef struct {
    bool done;
    size_t nx, ny, ndesigns;
    double x_from, x_to, y_from, y_to;
    long transient, samples;
    bool lyapunov;
    char design[2][64];
    size_t count[2][REPORT_MAP_NCLASS]; /* grid points per class (map_out.h's order) */
    double lambda_max[2];               /* the largest exponent on the grid (NaN: none) */
    double cpu_s; /* its process CPU time, for the progress line only: summary.json and the
                   * page hold no times, so that a report is the same bytes on every run */
} report_map_summary;

/* A setup simulated again under an assumed value of a claim's `vary` (report_assumed.c). */
typedef struct {
    size_t setup; /* index into the session's setups */
    double value; /* of the assumption (static_error_um) */
    bool same;    /* the setup's own value: its simulation stands for this one */
    gr_vsensor_run sim;
    gr_analysis *an;
    report_dirs dirs;
    char dir[64]; /* its folder under the report: assumed/static_error_um-<value> */
} assumed_run;

struct gr_session {
    char *path; /* as given */
    char name[200], title[200], claims[1024];
    int claims_line, sweeps_line; /* of those keys in the session file, 0 when absent */
    setup s[MAX_SETUPS];
    size_t n;
    example ex[MAX_EXAMPLES];
    size_t nex;
    runup ru[MAX_RUNUPS];
    size_t nru;
    runup su[MAX_SETUPS]; /* each setup's test recording, checked for a varying speed too */
    char sweeps_path[1024];
    sweeps *sw;            /* NULL without a sweeps file */
    bool synthetic;        /* some test recording is synthetic */
    gr_claims *claims_set; /* loaded when claims[0] */
    gr_claim_result *cr;   /* the verdicts, once judged */
    size_t ncr;
    assumed_run *as; /* the setups under the claims' assumed values (report_assumed.c) */
    size_t nas;
    /* Of the run under way (gr_report_cfg): */
    bool svg;               /* SVG figures beside the PNG */
    FILE *progress;         /* a line per long step, NULL: none */
    const char *dir;        /* the folder being built */
    double t0_s;            /* when the run began (monotonic clock) */
    report_map_summary map; /* the coarse map, once run */
};
typedef struct gr_session session;

/* session.c */
/* <design>-<condition>, lower case: the name of a setup's outputs. */
void report_setup_slug(const setup *s, char *out, size_t n);

/* report_figures.c: each writes its PNG into dir, and its SVG beside it when svg_too. */
int report_spectra(const char *dir, const setup *s, const char *slug, bool svg_too);
int report_time_figure(const char *dir, const setup *s, const char *slug, bool svg_too, bool *made);
int report_bars_figure(const char *dir, const session *ss, bool svg_too);
int report_sweep_figures(const char *dir, const sweeps *w, size_t i, bool svg_too);
int report_example_figure(const char *dir, const example *e, size_t index, bool svg_too);

/* report_floquet.c: the Floquet side of the studies (docs/report.md). */
/* Each study's steps for this run: dense_steps where it has them and the run is dense. */
void report_sweeps_density(sweeps *w, bool dense);
/* After a design's sweep of study `study`: its CSV into dir (sweep-<study>-<design>.csv)
 * and its crossings into r (whose points and DTE ranges are filled). */
int report_sweep_floquet(const char *dir, size_t study, const char *design, const gr_sweep *s,
                         sweep_run *r);
/* The note of a bifurcation figure with crossing markers: the key to the glyphs. */
#define REPORT_FLOQUET_NOTE                                                                        \
    "Floquet crossings: square fold (+1), triangle flip = period doubling (-1), circle N-S pair"
/* The crossing markers of study i, one series per design and type, into out (at most max),
 * their colours (the designs') into colours and glyphs into marks; how many. */
size_t report_floquet_series(const sweeps *w, size_t i, gr_plot_series *out, int *colours,
                             gr_plot_mark *marks, size_t max);
/* summary.json: a design's crossings and CSV (e, an object of a study's designs). */
void report_floquet_json(gr_json *e, const sweep_run *r);
/* index.html: the density the studies ran at (once, before them), and a study's crossings. */
void report_density_html(FILE *f, const sweeps *w);
void report_floquet_html(FILE *f, const sweeps *w, size_t i);

/* report_ordermap.c: the order map of each run-up (ordermap-<i>.png) and of each setup's
 * test recording (ordermap-<slug>.png) whose speed varies by more than
 * REPORT_ORDER_MAP_MIN_VARIATION of its mean, and their section of the page. */
#define REPORT_ORDER_MAP_MIN_VARIATION 0.05
int report_order_maps(const char *dir, session *ss, bool svg_too);
void report_order_maps_html(FILE *f, const char *dir, const session *ss, int *rc);
/* summary.json's `speed_profiles`: each run-up and setup test recording checked. */
void report_order_maps_json(gr_json *arr, const session *ss);
/* "What was run": a row per run-up recording. */
void report_order_maps_run_rows(FILE *f, const session *ss);

/* report_json.c: summary.json's document (root, an object, filled in); tmp is the folder
 * being built, dest where it goes (the paths recorded name dest). */
void report_summary(gr_json *root, const session *ss, const char *command, const char *tmp,
                    const char *dest);
/* Judge the claims on root and add them to it. */
void report_claims(gr_json *root, session *ss);
int report_write_summary(const char *dir, const gr_json *root);

/* report_summary.c: the summary the report opens with, on the reference channel. */
#define REPORT_REF_LOCATION "output-bearing-cover"
#define REPORT_REF_DIRECTION "y"
typedef struct {
    double band_rms_m_s2;
    double amp_peak_m_s2[GR_HARM_MAX_ORDERS];
    int orders;
} report_levels;
typedef struct {
    const char *condition;
    const setup *gmbp, *osg; /* NULL when the session has no such setup */
} report_pair;
/* The GMBP's design name (osg 0) or the OSG's (osg 1). */
const char *report_design_name(const session *ss, int osg);
/* The reference channel's levels in m/s^2, of the simulation (src 0) or the test (1);
 * false when the setup's recordings lack that channel. */
bool report_reference(const setup *s, int src, report_levels *out);
/* The conditions in order of first appearance, each with its GMBP and OSG setups. */
size_t report_conditions(const session *ss, report_pair *out, size_t max);
/* summary.json's `summary` object (o) from those. */
void report_summary_json(gr_json *o, const session *ss);

/* report_json.c: one channel of an analysed recording (o: its object). */
void report_channel_json(gr_json *o, const gr_recording *rec, const gr_analysis_result *a,
                         size_t ch);

/* report_directions.c */
/* Derive n and t from rec's x and y (s gives the angle and the mesh), write them into dir as
 * <base>.wav and .ini, read them back and analyse them; out->made false when no location has
 * both x and y (not an error). */
int report_directions_make(const gr_recording *rec, const setup *s, const char *dir,
                           const char *base, report_dirs *out);
/* Append the derived channels to the JSON array channels (nothing when none were made). */
void report_directions_json(gr_json *channels, const report_dirs *d);
void report_directions_free(report_dirs *d);
/* Both recordings of a setup (simulated, analysed) into <report>/directions. */
int report_setup_directions(setup *s, const char *simdir);
/* The folder name beside simdir (<report>/sim) into out, made when absent. */
int report_subdir(const char *simdir, const char *name, char *out, size_t n);

/* report_assumed.c */
/* Plan the assumed runs the claims ask for (each setup under each value of each `vary` on a
 * channel metric); GR_OK or out of memory. */
int report_assumed_plan(session *ss);
/* Run assumed run i (a job of the report: simulated, analysed, n and t derived) into the
 * report folder tmp. */
int report_assumed_run(session *ss, size_t i, const char *tmp);
/* summary.json's assumed_setups array (what the claims read for such a `vary`). */
void report_assumed_json(gr_json *root, const session *ss, const char *tmp, const char *dest);
/* The HTML tables of each claim judged over an assumption: the verdict at each value and
 * the overall one. */
void report_assumed_claims_html(FILE *f, const session *ss);
void report_assumed_free(session *ss);

/* report_html.c: index.html in dir. */
int report_write_html(const char *dir, const session *ss, const char *command);

/* report_map.c: the coarse Omega x static error map of the first two designs of the sweeps
 * file (map.png, map.csv, map.json in dir), its section of the page and of summary.json. */
int report_map(const char *dir, session *ss);
void report_map_html(FILE *f, const char *dir, const session *ss, int *rc);
void report_map_json(gr_json *root, const session *ss);

#endif
