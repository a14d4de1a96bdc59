/* include/gearrig/report.h: the simulation-versus-test report of a session.
 *
 * A session file (configs/cl100.ini) names setups (a gear config, a condition, the rig
 * recording of the same setup), measured examples from other rigs, a claims file and a
 * file of bifurcation studies (configs/sweeps.ini). gr_session_load() reads it and opens
 * and checks everything it names before anything is computed (a full session takes
 * minutes), naming the session file and line of what is missing or wrong.
 *
 * gr_report_run() then builds the report: each setup's condition simulated into a
 * recording by the virtual sensor (vsensor.h), both recordings analysed alike
 * (analysis.h) and compared channel by channel (compare.h), the examples' spectra, the
 * bifurcation studies for each design (sweep.h), and the claims judged on the numbers
 * (claims.h). The folder gets index.html (self-contained: figures embedded),
 * summary.json (every number of the report), one spectra CSV per setup, the simulated
 * recordings under sim/, and the figures as PNG (and SVG with cfg.svg). It is written into a temporary
 * folder beside the destination, which replaces the previous report only when complete
 * and only when the destination may be replaced (replace.h): an interrupted or failed
 * run leaves the previous report as it was.
 *
 * Every gr_session_load must be matched by gr_session_free (also after a failure), and
 * every gr_report_run by gr_report_free.
 */
#ifndef GEARRIG_REPORT_H
#define GEARRIG_REPORT_H

#include "gearrig/json.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef struct gr_session gr_session; /* opaque */

/* Load the session at path and everything it names; GR_OK, or an error naming the file
 * and line. *out is set either way (free it with gr_session_free). */
int gr_session_load(const char *path, gr_session **out);
void gr_session_free(gr_session *s); /* NULL is a no-op */

/* [session] name: the default report folder is reports/<name>. */
const char *gr_session_name(const gr_session *s);

/* The files the session reads, in the order a refusal names them: the session file, per
 * setup its gear config, test sidecar, recording and the gear config the sidecar names
 * ("" when none), per example its sidecar, recording and gear config (""), the claims
 * file, the sweeps file and its gear configs. Up to max paths into paths; returns how many
 * were stored. */
size_t gr_session_inputs(const gr_session *s, const char **paths, size_t max);

typedef struct {
    const char *dest;    /* the report folder; NULL: reports/<session name>, reports/
                          * made when absent */
    const char *command; /* how the report was made, recorded in summary.json and the HTML */
    bool svg;            /* each figure as SVG too, beside its PNG (the page embeds PNG) */
    FILE *progress;      /* a line per long step (setup, example, study, with the seconds
                          * since the start); NULL: silent */
} gr_report_cfg;

typedef struct {
    char *dest;          /* the folder written (a trailing slash dropped) */
    gr_json *summary;    /* summary.json's document */
    const char *title;   /* the session's title (the session's: valid while it lives) */
    bool synthetic;      /* some test recording is a synthetic stand-in */
    size_t nsetups;
    size_t nclaims;      /* verdicts */
    size_t claims_differ; /* verdicts that differ from their expectation */
    size_t page_bytes;   /* index.html's size */
    double elapsed_s;    /* the run's time, wall clock */
} gr_report;

/* Build the report of a loaded session (see above). On failure the previous report is
 * untouched and *out holds nothing to use (free it anyway). */
int gr_report_run(gr_session *s, const gr_report_cfg *cfg, gr_report *out);
void gr_report_free(gr_report *r);

#endif
