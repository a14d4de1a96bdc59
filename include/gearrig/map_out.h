/* include/gearrig/map_out.h: the outputs of a two-parameter map of the gear model (`gearrig
 * map`, the report's coarse map): its CSV (gearmap.h) and its heat-map figure, lambda_max
 * per mesh period above and the motion class below, one column per design side by side
 * (gr_plot_heatmaps), with the figure's JSON description beside it.
 */
#ifndef GEARRIG_MAP_OUT_H
#define GEARRIG_MAP_OUT_H

#include "gearrig/gearmap.h"

#include <stddef.h>

/* The classes the figure tells apart, in the order of its legend. */
#define GR_MAP_OUT_NCLASS 8
extern const char *const gr_map_out_class_names[GR_MAP_OUT_NCLASS];
/* A grid point's category: period-1, period-2, period-3 or more, quasi-periodic, chaotic,
 * unsettled, unresolved, failed (0..7). */
int gr_map_out_class_of(const gr_sweep_point *pt);

/* The figure of m at png (and svg beside when not NULL), its description at describe (NULL:
 * none); title and note (NULL: none) above it. The cells are centred on the grid's values
 * (the outer edges half a step beyond the first and last; a one-value axis gets a width of
 * 10 % of its value, or 0.1). A cell without an exponent is grey. */
int gr_map_out_figure(const gr_gearmap *m, const char *png, const char *svg, const char *describe,
                      const char *title, const char *note);

/* `gearrig map`: compute (gr_gearmap_compute), then on rank 0 the CSV (cfg->csv) and, when
 * plot is not NULL, the figure there with its description at plot's name with .json for its
 * extension (.png replaced, else appended). *failed (may be NULL): the failed grid points.
 * warning (cap bytes, may be NULL): "" or, on rank 0, what the user should know of the
 * result: how many grid points are unresolved (gr_sweep_out_point_unresolved), as sweep
 * notes them. */
int gr_map_out_run(const gr_gearmap_cfg *cfg, const char *plot, size_t *failed, char *warning,
                   size_t cap);

#endif
