/* include/gearrig/sdof_out.h: `gearrig sweep`, `orbit` and `map` on an SDOF config
 * (gearrig/sdof.h), run through the same sweep, Poincare, Lyapunov, Floquet and map engine
 * as the gear model, with the same CSV columns where they mean the same.
 *
 * The commands parse their options and, when gr_model_kind_of says the config is an SDOF
 * one, hand them here. What is the SDOF model's own, and why (docs/sweeps.md):
 * - the gear outputs' DTE (delta / b_c at the Poincare samples) has no meaning here; the
 *   state x is itself the relative displacement over half the backlash, so the columns are
 *   named x_bar;
 * - the sweep CSV keeps every column of gr_sweep_write_csv, in order, and adds after error:
 *   x_bar_min, x_bar_max (the extremes over the sampled periods, found at the roots of
 *   x' = 0, not at the samples), gap_fraction (the fraction of those periods with
 *   |x| <= 1: the teeth apart, the SDOF equivalent of contact loss) and
 *   back_flank_fraction (x < -1: the back flank struck);
 * - options of the gear model alone (--constant-torque; map's static-error and backlash,
 *   a second config, --plot) are usage errors here, as the SDOF words are for a gear
 *   config.
 * Failures set *usage when the command line is at fault (exit 2), else it is a runtime
 * error (exit 1); the message is gr_error_msg()'s.
 */
#ifndef GEARRIG_SDOF_OUT_H
#define GEARRIG_SDOF_OUT_H

#include "gearrig/gearmap.h"
#include "gearrig/sdof.h"
#include "gearrig/sweep.h"
#include "gearrig/sweep_out.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* A point's measures over its sampled periods (from its derived outputs): NaN for a point
 * without samples. */
void gr_sdof_out_point_measures(const gr_sweep_point *pt, double out[GR_SDOF_NMEASURE]);

/* The sweep CSV: gr_sweep_write_csv's columns, then x_bar_min, x_bar_max, gap_fraction,
 * back_flank_fraction. */
int gr_sdof_out_csv(const gr_sweep *s, const char *path);

typedef struct {
    const char *config;
    const char *param; /* omega|force-amp|zeta|stiff-amp */
    double omega;      /* the base Omega, NaN: the config's */
    const char *csv, *points, *journal;
    bool json;
    bool constant_torque; /* given: refused (a gear option) */
    FILE *progress;       /* the progress line and resume note; NULL: none */
    FILE *out;            /* the text table or the JSON (stdout) */
} gr_sdof_sweep_opts;

/* Load the config into *m, check the range, run the sweep of cfg (its y0 set here: at rest
 * on the drive flank), write the CSV and points (rank 0), and the table or JSON unless
 * stdout holds a CSV. s (free with gr_sweep_free; it points at m->sys) and in (for
 * gr_sweep_out_failed and gr_sweep_out_unresolved: design, config and param; it points
 * into m) are filled even on failure. */
int gr_sdof_out_sweep(const gr_sdof_sweep_opts *o, gr_sweep_cfg *cfg, gr_sdof_model *m, gr_sweep *s,
                      gr_sweep_out_info *in, bool *usage);

typedef struct {
    const char *config, *param, *dir;
    double value, omega; /* omega NaN: the config's */
    long transient, periods, per_period;
    bool json, constant_torque;
    FILE *out;
} gr_sdof_orbit_opts;

/* `gearrig orbit` on an SDOF config: into dir orbit.csv (tau, x_bar, x_bar_dot),
 * poincare.csv (k, x_bar, x_bar_dot), spectrum.csv (mesh_order, x_bar_amp_peak: the
 * excitation's period is the mesh period) and the figures time, phase, poincare, spectrum;
 * the summary (class, period, x_bar_min/max, gap_fraction, back_flank_fraction over the
 * recorded periods) as a line or JSON on out. */
int gr_sdof_out_orbit(const gr_sdof_orbit_opts *o, bool *usage);

/* `gearrig map` on an SDOF config: Omega along x, along y (cfg->y, the index of map's
 * choices static-error|backlash|damping|force-amp|stiff-amp) zeta, F_a or k_a; the CSV of
 * gr_sweep_map_write_csv. plot: refused (not drawn for the SDOF model yet). */
#define GR_SDOF_MAP_Y_FORCE_AMP 3
#define GR_SDOF_MAP_Y_STIFF_AMP 4
int gr_sdof_out_map(const gr_gearmap_cfg *cfg, const char *plot, size_t *failed, bool *usage);

#endif
