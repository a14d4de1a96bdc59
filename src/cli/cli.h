/* src/cli/cli.h: what the subcommands of the gearrig program share.
 *
 * Each subcommand is a function cmd_NAME(argc, argv) in its own file, argv[0] being the
 * subcommand's name; it returns the exit status: 0 success, 1 a runtime error (message
 * printed as "gearrig: <what went wrong>: '<subject>'"), 2 a usage error.
 */
#ifndef GEARRIG_CLI_H
#define GEARRIG_CLI_H

#include "gearrig/gearsys.h"
#include "gearrig/recording.h"
#include "gearrig/simulate.h"

#include <limits.h>
#include <stdbool.h>

#define CLI_EXIT_OK 0
#define CLI_EXIT_FAIL 1
#define CLI_EXIT_USAGE 2

int cmd_geometry(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_claims(int argc, char **argv);
int cmd_orbit(int argc, char **argv);
int cmd_stiffness(int argc, char **argv);
int cmd_friction(int argc, char **argv);
int cmd_analyze(int argc, char **argv);

/* Print gr_errmsg() as a runtime error and return CLI_EXIT_FAIL. */
int cli_fail(void);

/* Print a usage error for subcommand cmd (printf-style) and a hint to stderr; returns
 * CLI_EXIT_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Print "gearrig VERSION" to stdout and return CLI_EXIT_OK. */
int cli_version(void);

/* Flush a report printed to stdout: GR_OK, or GR_EIO when it could not be written. */
int cli_flush_stdout(void);

/* Output options, checked before any work (outputs_cli.c). cli_check_csv: --csv "" and
 * --csv - with --json are usage errors (CLI_EXIT_USAGE printed), else CLI_EXIT_OK. */
int cli_check_csv(const char *cmd, const char *csv, bool json);
/* Whether --csv writes stdout, which must then hold the CSV alone. */
bool cli_csv_on_stdout(const char *csv);
/* Whether two output paths name one file (by device and inode when both exist, else by
 * the resolved folder and name); "-" never matches. */
bool cli_same_output(const char *a, const char *b);
/* GR_OK when dir is an existing folder, else GR_EIO saying whether it is missing or not
 * a folder. */
int cli_check_outdir(const char *dir);
/* The folder an output file goes in exists, is a folder and takes files, and the file is
 * not a folder: GR_OK or GR_EIO naming the path. NULL and "-" (stdout) pass. */
int cli_check_output_file(const char *path);

/* The gear model as a swept system (gearsys_cli.c): config, model, system, base Omega
 * (NaN: from [operating] speed_rpm). cli_gearsys_close() frees the mesh. */
typedef struct {
    gr_gearset gs;
    gr_dyn_params p;
    gr_mesh *mesh;
    gr_gearsys g;
    gr_system sys;
} cli_gearsys;

extern const gr_ode_cfg cli_gearsys_ode;

/* One condition simulated and written as a recording (cmd_simulate.c), for `simulate`
 * and `report`. */
typedef struct {
    const char *config, *outdir, *csv;
    bool json, nondim, rig;
    char hash[17];                  /* the config's FNV-1a, hex */
    char command[512];              /* what made it, for the sidecar */
} cli_sim_options;

typedef struct {
    char id[24];
    char wav[PATH_MAX], ini[PATH_MAX];
    size_t n;                       /* output samples at 4096 Hz */
    double *accel[GR_NCH];          /* decimated, n each [m/s^2] */
    double rms[GR_NCH];
    double mesh_freq_hz;
    gr_sim_result sim;
    size_t factor, delay;
    double wall_s;
} cli_sim_run;

int cli_simulate_condition(const gr_gearset *gs, const cli_sim_options *o, const char *id,
                           cli_sim_run *r);
void cli_sim_run_free(cli_sim_run *r);

/* The warnings of a run (not settled, 2x-mesh line aliased, mean DTE beyond a tooth's whole
 * depth), up to max of them into msg; returns how many. */
#define CLI_WARNING_LEN 320
#define CLI_SIM_MAX_WARNINGS 4
size_t cli_sim_warnings(const gr_gearset *gs, const cli_sim_run *r, char msg[][CLI_WARNING_LEN],
                        size_t max);

/* The pinion's teeth and speed [rpm] of a recording: from its sidecar's gear config and
 * condition, or its pinion_teeth and speed_rpm (recording_cli.c). */
int cli_recording_speed(const gr_recording *rec, int *teeth, double *rpm);
/* hold_power: keep [operating] power_kW and let the torque follow the speed (Tables 4-7
 * give a power); else keep the [operating] torque. */
int cli_gearsys_open(const char *config, gr_gearsys_param which, double omega, bool hold_power,
                     cli_gearsys *out);
void cli_gearsys_close(cli_gearsys *s);

#endif
