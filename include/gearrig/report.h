/* include/gearrig/report.h: the simulation-versus-test report of a session.
 *
 * A session (session.h) names setups, measured examples, a claims file and bifurcation
 * studies. gr_report_run() builds its report: each setup's condition simulated into a
 * recording by the virtual sensor (vsensor.h), both recordings analysed alike
 * (analysis.h) and compared channel by channel (compare.h), the examples' spectra, the
 * bifurcation studies for each design (sweep.h), and the claims judged on the numbers
 * (claims.h). The folder gets index.html (self-contained: figures embedded),
 * summary.json (every number of the report), one spectra CSV per setup, the simulated
 * recordings under sim/, and the figures as PNG (and SVG with cfg.svg). It is written into a
 * temporary folder beside the destination, which replaces the previous report only when complete
 * and only when the destination may be replaced (replace.h): an interrupted or failed
 * run leaves the previous report as it was.
 *
 * Every gr_report_run must be matched by gr_report_free.
 */
#ifndef GEARRIG_REPORT_H
#define GEARRIG_REPORT_H

#include "gearrig/json.h"
#include "gearrig/session.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *dest;    /* the report folder; NULL: reports/<session name>, reports/
                          * made when absent */
    const char *command; /* how the report was made, recorded in summary.json and the HTML */
    bool svg;            /* each figure as SVG too, beside its PNG (the page embeds PNG) */
    FILE *progress;      /* a line per long step (setup, example, study, with the seconds
                          * since the start); NULL: silent */
    bool dense;          /* the studies at their dense_steps, whatever the sweeps file's
                          * density (docs/report.md) */
} gr_report_cfg;

typedef struct {
    char *dest;        /* the folder written (a trailing slash dropped) */
    gr_json *summary;  /* summary.json's document */
    const char *title; /* the session's title (the session's: valid while it lives) */
    bool synthetic;    /* some test recording is a synthetic stand-in */
    size_t nsetups;
    size_t nclaims;       /* verdicts */
    size_t claims_differ; /* verdicts that differ from their expectation */
    size_t page_bytes;    /* index.html's size */
    double elapsed_s;     /* the run's time, wall clock */
} gr_report;

/* Build the report of a loaded session (see above). On failure the previous report is
 * untouched and *out holds nothing to use (free it anyway). */
int gr_report_run(gr_session *s, const gr_report_cfg *cfg, gr_report *out);
void gr_report_free(gr_report *r);

/* `gearrig report` as a whole (report_job.c): the session at path, the report run with cfg
 * (cfg->command ignored: the command is made here from path, dest, svg and dense, each
 * word shell-quoted so that it can be pasted back), the closing line on cfg->progress, and
 * on stdout summary.json (json) or two lines: the page written and the claims' count. */
int gr_report_command(const char *path, const gr_report_cfg *cfg, bool json);

#endif
