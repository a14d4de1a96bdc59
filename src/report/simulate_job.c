/* src/report/simulate_job.c: the conditions of one `gearrig simulate` run (simulate_job.h).
 *
 * Moved out of src/cli/cmd_simulate.c unchanged in what it writes (mk/same-bytes.sh): per
 * condition the progress line, the run, the CSV, the JSON member or the text summary (not
 * when the CSV has stdout) and the warnings; the JSON document is written once at the end.
 */
#include "gearrig/simulate_job.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/outfile.h"
#include "gearrig/simulate_out.h"

#include <stdio.h>

/* Text mode: each warning, naming the config and condition. */
static void
warn_text(const gr_simulate_job *job, const gr_gearset *gs, const gr_vsensor_cfg *v,
          const gr_vsensor_run *r)
{
    char msg[GR_VSENSOR_MAX_WARNINGS][GR_VSENSOR_WARNING_LEN], line[4096];
    size_t nw = gr_vsensor_warnings(gs, r, msg, GR_VSENSOR_MAX_WARNINGS);
    for (size_t i = 0; i < nw; i++) {
        snprintf(line, sizeof line, "%s [condition.%s]: %s", gr_simulate_out_config_name(v), r->id,
                 msg[i]);
        job->say("gearrig: warning: ", line);
    }
}

int
gr_simulate_job_run(const gr_simulate_job *job, const gr_gearset *gs, gr_vsensor_cfg *v,
                    const char *const *ids, size_t n, bool *too_long)
{
    gr_simulate_out_watch prog = {0};
    v->progress = gr_simulate_out_progress;
    v->progress_ctx = &prog;
    *too_long = false;
    gr_json *root = job->json ? (n == 1 ? gr_json_object() : gr_json_array()) : NULL;
    int rc = GR_OK;
    for (size_t i = 0; i < n && rc == GR_OK; i++) {
        gr_vsensor_run r;
        prog.id = ids[i];
        gr_progress_start(&prog.line, job->watch, 2.0, 0.25);
        rc = gr_vsensor_simulate(gs, v, ids[i], &r);
        gr_progress_end(&prog.line);
        *too_long = rc != GR_OK && r.sim.steps_estimate > GR_SIM_MAX_STEPS_ESTIMATE;
        if (rc == GR_OK && job->csv)
            rc = gr_simulate_out_csv(job->csv, &r);
        if (rc == GR_OK && job->json)
            gr_simulate_out_json(n == 1 ? root : gr_json_add_object(root, NULL), gs, v, &r);
        if (rc == GR_OK && !job->json && !gr_outfile_is_stdout(job->csv)) /* CSV alone */
            gr_simulate_out_text(stdout, gs, &r);
        if (rc == GR_OK && !job->json)
            warn_text(job, gs, v, &r);
        gr_vsensor_run_free(&r);
    }
    if (rc == GR_OK && job->json)
        rc = gr_json_write(root, stdout);
    gr_json_destroy(root);
    v->progress = NULL;
    v->progress_ctx = NULL; /* this call's own */
    return rc;
}
