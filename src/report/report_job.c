/* src/report/report_job.c: `gearrig report` as one library call (report.h's
 * gr_report_command).
 *
 * The session loaded (session.h), the report run (report_run.c), and what the command
 * prints: the closing line with the time and the page's weight on the progress stream, then
 * summary.json or the two summary lines on stdout. The command recorded in summary.json and
 * the page is made from the options here, shell-quoted (gr_path_shell_append). Moved out of
 * src/cli/cmd_report.c unchanged in what it writes (mk/same-bytes.sh).
 */
#include "gearrig/report.h"

#include "gearrig/error.h"
#include "gearrig/json.h"
#include "gearrig/path.h"
#include "gearrig/session.h"

#include <stdbool.h>
#include <stdio.h>

int
gr_report_command(const char *path, const gr_report_cfg *cfg_in, bool json)
{
    char command[8192] = "";
    gr_path_shell_append(command, sizeof command, "gearrig");
    gr_path_shell_append(command, sizeof command, "report");
    gr_path_shell_append(command, sizeof command, path);
    if (cfg_in->dest) {
        gr_path_shell_append(command, sizeof command, "-o");
        gr_path_shell_append(command, sizeof command, cfg_in->dest);
    }
    if (cfg_in->svg)
        gr_path_shell_append(command, sizeof command, "--svg");
    if (cfg_in->dense)
        gr_path_shell_append(command, sizeof command, "--dense");
    gr_report_cfg cfg = *cfg_in;
    cfg.command = command;
    gr_session *ss = NULL;
    gr_report r = {0};
    int rc = gr_session_create(path, &ss);
    if (rc == GR_OK)
        rc = gr_report_run(ss, &cfg, &r);
    if (rc == GR_OK && cfg.progress)
        fprintf(cfg.progress, "gearrig report: done in %.1f s; index.html %.2f MB\n", r.elapsed_s,
                (double)r.page_bytes / 1e6);
    if (rc == GR_OK && json)
        rc = gr_json_write(r.summary, stdout);
    if (rc == GR_OK && !json) {
        /* The page's weight: what a reader downloads (its height needs a browser:
         * mk/report-measure.sh). */
        printf("%s%s: %zu setups -> %s/index.html (%zu bytes, %.2f MB)\n",
               r.synthetic ? "SYNTHETIC STAND-IN: " : "", r.title, r.nsetups, r.dest, r.page_bytes,
               (double)r.page_bytes / 1e6);
        printf("claims: %zu verdicts, %zu differ from their expectation (gearrig claims)\n",
               r.nclaims, r.claims_differ);
    }
    gr_report_free(&r);
    gr_session_destroy(ss);
    return rc;
}
