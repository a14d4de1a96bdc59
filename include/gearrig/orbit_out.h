/* include/gearrig/orbit_out.h: the files and the summary of `gearrig orbit` (orbit.h).
 *
 * Into a folder: orbit.csv (tau, dte_bar, dte_bar_rate per sample), poincare.csv (k, the
 * DTE, its rate and the states per period), spectrum.csv (mesh_order, dte_bar_amp_peak) and
 * the figures time, phase, poincare and spectrum as PNG and SVG (plot.h), each file whole or
 * not at all (outfile.h). The spectrum is the DTE's over the whole record: one block,
 * periodic Hann, amplitude-corrected (a sine of peak A reads A), in mesh orders, so its line
 * spacing is 1 / periods. The summary is one line or one JSON document.
 */
#ifndef GEARRIG_ORBIT_OUT_H
#define GEARRIG_ORBIT_OUT_H

#include "gearrig/orbit.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* The DTE's amplitude spectrum: nbins lines at orders k / o->nper (malloc'd, the caller
 * frees both). */
int gr_orbit_out_spectrum(const gr_orbit *o, double **amp, double **order, size_t *nbins);

/* The title of the figures: "<design>, Omega = V" for a speed, else "<design>, <label> = V
 * (Omega W)". */
void gr_orbit_out_title(const gr_gearsys_model *m, gr_gearsys_param which, double value,
                        char *title, size_t cap);

/* spectrum.csv into dir: mesh_order (or excitation order) and the amplitude column named
 * amp_column. */
int gr_orbit_out_spectrum_csv(const char *dir, const char *amp_column, const double *order,
                              const double *amp, size_t nbins);

/* The words of an orbit's figures: the series name, the value and rate axes, the spectrum's
 * series, its order axis and its amplitude axis. */
typedef struct {
    const char *name, *value, *rate, *spectrum, *order, *amp;
} gr_orbit_out_labels;

/* The figures time (the last 8 periods at most), phase (the trajectory with the Poincare
 * points), poincare and spectrum (orders 0 to 4, floored at 1e-12) into dir, as PNG and SVG.
 * The Poincare points are pk[k * stride] and pk[k * stride + 1], k < o->nper; the gear
 * orbit's are o->poincare with GR_ORBIT_PSTRIDE. */
int gr_orbit_out_plots(const char *dir, const char *title, const gr_orbit_out_labels *l,
                       const gr_orbit *o, const double *pk, size_t stride, const double *order,
                       const double *spec, size_t nbins);

/* The three CSVs and the figures into dir (an existing folder); state_names heads the
 * states of poincare.csv. */
int gr_orbit_out_files(const char *dir, const char *title, const gr_system *sys, const gr_orbit *o);

typedef struct {
    const char *design, *param, *dir, *title;
    double value, omega;
    long periods;
} gr_orbit_out_info;

/* The summary: the class, its period and the DTE's extent, as one line or (json) as one
 * JSON document with keys design, param, value, omega, class, period, dte_bar_min,
 * dte_bar_max, periods, samples, output. */
int gr_orbit_out_summary(FILE *f, bool json, const gr_orbit_out_info *in, const gr_orbit *o,
                         const gr_class *cls);

/* `gearrig orbit` on a model at its base point: the orbit at param = value (gr_orbit_run:
 * transient, periods recorded, per_period samples a period), its files into dir, and its
 * summary on stdout (json: one document). GR_OK or the error (gr_error_msg()). */
int gr_orbit_out_command(gr_gearsys_model *m, gr_gearsys_param which, const char *param,
                         double value, const char *dir, bool json, long transient, long periods,
                         long per_period);

#endif
