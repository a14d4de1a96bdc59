/* include/gearrig/tsa.h: time-synchronous averages per shaft and the gear condition
 * indicators of Lebold et al.
 *
 * The time-synchronous average (TSA) of a channel for a shaft turning at a steady
 * frequency f_shaft: the samples are resampled at `points` equal steps of shaft angle per
 * revolution (natural cubic splines through the samples, numeric.h's GSL wrapper), and
 * the revolutions averaged point by point. What is synchronous with the shaft stays; what
 * is not (noise, the other shaft's components) falls as 1 / sqrt(revolutions). The speed
 * is either steady (shaft_hz) or a profile: the times of pulses at equal steps of the
 * shaft's angle (a tachometer's, order.h, or a virtual one from the mesh line's ridge,
 * speed.h), through which a natural cubic spline of time against angle gives the time of
 * every angle point, so that a run-up averages as cleanly as a steady run. Streaming: memory
 * does not grow with the recording's length, with a profile too (its spline is taken over
 * windows of pulses, order.h's gr_angle_clock; the pulse times are the caller's array).
 *
 * The indicators (Lebold, McClintic, Campbell, Byington and Maynard, "Review of vibration
 * analysis methods for gearbox diagnostics and prognostics", Proc. 54th Meeting of the
 * Society for Machinery Failure Prevention Technology, Virginia Beach, 2000, pp. 623-634),
 * on a TSA x of N points of one revolution of a gear with z teeth, in shaft orders:
 *   regular meshing components y: the mesh orders k z (k >= 1), their first-order
 *     sidebands k z +- 1, and the shaft orders 1 and 2 (every TSA component is a shaft
 *     order; "the shaft frequency and its harmonics" is taken as its two lowest, a decision);
 *   difference signal d = x - y;  residual signal r = x - (mesh orders and shaft orders 1, 2);
 *   FM0 = (max x - min x) / sum_k A_{kz}          (A: amplitude of an order in x)
 *   FM4 = N sum (d - dbar)^4 / (sum (d - dbar)^2)^2
 *   M6A = N^2 sum (d - dbar)^6 / (sum (d - dbar)^2)^3
 *   M8A = N^3 sum (d - dbar)^8 / (sum (d - dbar)^2)^4
 *   NA4 = N sum (r - rbar)^4 / (sum (r - rbar)^2)^2   (Lebold's NA4 divides by the mean
 *     variance of the residuals of the runs up to now; for one recording, one run, it is
 *     the residual's kurtosis)
 *   ER  = RMS(d) / RMS(y)                         (energy ratio)
 *   SLF = (A_{z-1} + A_{z+1}) / std(x)            (sideband level factor)
 * Orders are taken up to max_order (below N / 2 and below the recording's Nyquist frequency
 * in shaft orders). Gaussian noise gives FM4 = 3, M6A = 15, M8A = 105 (its 4th, 6th and
 * 8th standardised moments); a sine, kurtosis 1.5.
 */
#ifndef GEARRIG_TSA_H
#define GEARRIG_TSA_H

#include <stddef.h>

typedef struct {
    double fs_hz;    /* sample rate, > 0 [Hz] */
    double shaft_hz; /* shaft frequency, 0 < shaft_hz < fs_hz / 4 [Hz] */
    size_t points;   /* per revolution, >= 16 */
    /* A speed profile, or NULL for a steady shaft_hz (shaft_hz is then the mean, for the
     * checks): pulse k at times[k] [s] marks k * revs_per_pulse revolutions of this shaft
     * (for the wheel of a pinion tachometer, z1 / (z2 ppr)). The caller's array, kept
     * until destroy (not copied). */
    const double *times;
    size_t count;          /* pulses, >= 3 when times is given */
    double revs_per_pulse; /* > 0 */
} gr_tsa_cfg;

typedef struct gr_tsa gr_tsa;

gr_tsa *gr_tsa_create(const gr_tsa_cfg *cfg); /* NULL + gr_error_msg() */
/* n samples read from x[0], x[stride], ... */
int gr_tsa_push(gr_tsa *t, const double *x, size_t n, size_t stride);
/* The average over the whole revolutions so far into avg[points]; *revs their number.
 * GR_EINVAL before one revolution. */
int gr_tsa_result(const gr_tsa *t, double *avg, size_t *revs);
void gr_tsa_destroy(gr_tsa *t); /* NULL is a no-op */

typedef struct {
    double fm0, fm4, na4, m6a, m8a, er, slf;
} gr_tsa_indicators;

/* The indicators of the TSA x[n] of a gear of `teeth` teeth, orders up to max_order
 * (2 <= max_order < n / 2). GR_EINVAL for bad sizes. A value that cannot be had (a constant
 * signal, no mesh order below max_order) is NaN. */
int gr_tsa_indicators_of(const double *x, size_t n, int teeth, int max_order,
                         gr_tsa_indicators *out);

#endif
