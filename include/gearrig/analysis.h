/* include/gearrig/analysis.h: the whole analysis of one recording, as `gearrig analyze` does it.
 *
 * Read in blocks, each analysed channel streamed through its averaged Hann spectrum (and,
 * when asked, a wavelet denoiser and a second spectrum), then the mesh harmonics read off
 * both. Memory does not grow with the recording's length. The comparison of simulation
 * and test (issue 7) calls this rather than the program.
 *
 * The rate. The block length follows the resolution asked (0.5 Hz by default): at a rate
 * fs for which fs / resolution is a whole number of samples the recording is analysed at
 * its own rate with N = fs / resolution, the lines falling on the same frequencies without
 * touching the data; otherwise (or with force_resample) it is converted to 4096 Hz with
 * libsamplerate first, N = 4096 / resolution rounded.
 *
 * The speed. Unless told otherwise (orders_from), the orders are labelled at the speed
 * read from the mesh comb of all channels (speed.h), searched within +-speed_search of the
 * nominal one; a warning gives both speeds when they differ by more than 0.5 %. When no
 * consistent estimate exists the lines are still read at the nominal speed but none is
 * claimed (speed.labelled false, speed.reason says why): a sideband is never labelled as
 * an order. With GR_ORDERS_FROM_RIDGE the speed is followed through the recording from the
 * mesh line (speed.h, a second pass) and, like a tachometer's profile, drives the order
 * spectrum and the TSA; with the TSA asked and no tachometer, the ridge's profile drives
 * the TSA whatever labels the orders (a steady speed when the ridge cannot be followed).
 * A recording shorter than one block is refused: zero padding would read its tones low.
 * So is one below 16 Hz without whole 0.5 Hz lines (libsamplerate converts by at most 256;
 * fs_hz = 1, cycles per sample, is the report's example, read there its own way).
 *
 * The mesh and shaft frequencies are inputs: the signal layer knows no gear models, so the
 * caller resolves the sidecar's gear config and condition (or takes pinion_teeth and
 * speed_rpm) into f_mesh = z1 n1 / 60 and f_shaft = n1 / 60.
 *
 * Ownership: gr_analysis_create() hands back a result that gr_analysis_destroy() releases.
 */
#ifndef GEARRIG_ANALYSIS_H
#define GEARRIG_ANALYSIS_H

#include "gearrig/denoise.h"
#include "gearrig/harmonics.h"
#include "gearrig/recording.h"
#include "gearrig/spectrum.h"
#include "gearrig/tsa.h"

#include <stdbool.h>
#include <stddef.h>

#define GR_ANALYSIS_MAX_WARNINGS 48
/* Pulses a pinion revolution of the virtual tachometer the ridge's profile gives. */
#define GR_RIDGE_PULSES_PER_REV 8

/* Where the speed that labels the orders comes from. */
typedef enum {
    GR_ORDERS_FROM_AUTO = 0, /* a tachometer channel when there is one, else the estimate */
    GR_ORDERS_FROM_ESTIMATE, /* the speed read from the mesh comb (speed.h) */
    GR_ORDERS_FROM_NOMINAL,  /* the sidecar's speed, each order searched within speed_tol */
    GR_ORDERS_FROM_TACHO,    /* the sidecar's tachometer channel (kind = tacho) */
    GR_ORDERS_FROM_RIDGE     /* a tacho-less speed profile, the mesh line's ridge (speed.h) */
} gr_orders_from;

typedef struct {
    int source;         /* GR_ORDERS_FROM_ESTIMATE, _NOMINAL, _TACHO or _RIDGE: used */
    double nominal_rpm; /* the sidecar's speed (60 shaft_hz) */
    double rpm_mean, rpm_min, rpm_max; /* the speed used (a steady estimate: all three equal) */
    double deviation_rel;              /* rpm_mean / nominal_rpm - 1 */
    bool labelled;    /* false: no consistent speed, so no line is claimed as an order */
    int lines;        /* lines the estimate rests on (0 for nominal) */
    double search;    /* the estimate's search range, +- fraction */
    char reason[240]; /* why the estimate was refused, "" when it was not */
    /* The tacho-less profile (speed.h) when one was followed (--orders-from ridge, or for
     * the TSA without a tachometer): frames analysed, kept, without a consistent comb and
     * dropped as outliers; their length and step; the kept frames' first and last middle
     * times, and the span the profile covers once continued at the ends (speed.h). */
    bool ridge;
    size_t ridge_frames, ridge_kept, ridge_no_comb, ridge_outliers;
    double ridge_frame_s, ridge_frame_revs, ridge_hop_s;
    double ridge_first_s, ridge_last_s, ridge_from_s, ridge_to_s, ridge_duration_s;
} gr_speed_info;

/* The TSA of one channel for one shaft (tsa.h): along the speed profile (a tachometer's or
 * the ridge's) when there is one, else at the steady speed the orders are labelled at. */
typedef struct {
    bool done;       /* false: not asked, no speed, or too short (a warning says) */
    int teeth;       /* of the gear on that shaft */
    double shaft_hz; /* the shaft's frequency used [Hz] */
    size_t points, revolutions;
    int max_order; /* orders used, below the recording's Nyquist frequency */
    int profile;   /* GR_ORDERS_FROM_TACHO or _RIDGE: along that profile; 0 steady */
    gr_tsa_indicators ind;
} gr_shaft_tsa;

typedef struct {
    double mesh_hz;             /* nominal mesh frequency, > 0 [Hz] */
    double shaft_hz;            /* nominal input shaft frequency, > 0 [Hz] */
    int orders;                 /* mesh harmonics 1..orders (default 5) */
    int sidebands;              /* shaft-order sidebands +-1..sidebands (default 3) */
    double speed_tol;           /* fraction the speed may be off (default 0.01) */
    bool denoise;               /* also analyse the denoised signal */
    gr_denoise_cfg dcfg;        /* the denoiser (default GR_DENOISE_DEFAULTS) */
    bool force_resample;        /* convert to 4096 Hz even when the own rate would do */
    double overlap;             /* of successive blocks, 0..0.9 (default 0.5) */
    size_t lines;               /* lines shown and the energy band, 1..nfft/2; 0: up to 1600 Hz */
    double resolution_hz;       /* line spacing asked, > 0 (default 0.5); the block is fs / it */
    gr_orders_from orders_from; /* default GR_ORDERS_FROM_AUTO */
    double speed_search;        /* the estimate's search range, +- fraction (default 0.10) */
    bool tsa;                   /* also time-synchronous averages and condition indicators */
    int wheel_teeth;            /* z2 for the wheel's TSA; 0: unknown, no wheel TSA */
    double ridge_frame_revs;    /* the ridge's frame in nominal pinion revolutions, 1..64;
                                 * 0: GR_RIDGE_FRAME_REVS (hop a quarter frame) */
} gr_analysis_cfg;

#define GR_RIDGE_FRAME_REVS 4.0

#define GR_ANALYSIS_DEFAULTS(mesh, shaft)                                                          \
    {                                                                                              \
        (mesh), (shaft), 5, 3, 0.01, false, GR_DENOISE_DEFAULTS, false, 0.5, 0, 0.5,               \
            GR_ORDERS_FROM_AUTO, 0.10, false, 0, 0                                                 \
    }

typedef struct gr_analysis gr_analysis;

/* What the analysis found; all arrays are indexed by analysed channel (rec->ch[]). */
typedef struct {
    double fs_hz;       /* the rate analysed [Hz] */
    size_t nfft, lines; /* block length; lines shown (3200: 0-1600 Hz) */
    double df_hz;       /* line spacing, fs / nfft [Hz] */
    size_t averages;    /* blocks averaged */
    double dof;         /* degrees of freedom of a noise bin (gr_detect_welch_dof) */
    double overlap;     /* their overlap */
    bool resampled;
    long long frames; /* frames analysed, at fs_hz */
    size_t nch;
    gr_harmonics raw[GR_REC_MAX_CHANNELS], den[GR_REC_MAX_CHANNELS];
    gr_speed_info speed;
    double rms_raw[GR_REC_MAX_CHANNELS];      /* RMS about the mean, over the recording at its
                                               * own rate (not after resampling) [channel unit] */
    double rms_den[GR_REC_MAX_CHANNELS];      /* NaN without denoising */
    double sigma[GR_REC_MAX_CHANNELS];        /* the denoiser's noise level, NaN without */
    long long clipped[GR_REC_MAX_CHANNELS];   /* samples at integer full scale */
    gr_shaft_tsa tsa[GR_REC_MAX_CHANNELS][2]; /* [c][0] pinion, [c][1] wheel */
    bool order_spectrum; /* harmonics' amp_order_peak read from a tracked order spectrum */
    double *tacho_times; /* the tachometer's pulse times [s] (owned), NULL without; with
                          * the ridge's profile a virtual tachometer's, 8 a pinion
                          * revolution (GR_RIDGE_PULSES_PER_REV) */
    size_t tacho_count;
    /* The speed profile that drives the order spectrum or the TSA, the pinion's [rpm] against
     * time [s] (owned, profile_n values, NULL without): the tachometer's mean over each
     * whole revolution (pulses k ppr to (k + 1) ppr) at its middle time, or the ridge's kept
     * frames at their middle times. profile_source names it: GR_ORDERS_FROM_TACHO or
     * GR_ORDERS_FROM_RIDGE, GR_ORDERS_FROM_AUTO (0) when there is none. */
    gr_orders_from profile_source;
    double *profile_t_s, *profile_rpm;
    size_t profile_n;
    size_t order_points_per_rev, order_revs_per_block, order_averages;
    size_t order_tracker_bytes; /* the streamed tracker's working memory (order.h) */
    char warnings[GR_ANALYSIS_MAX_WARNINGS][320];
    size_t nwarnings; /* the recording's own warnings first */
} gr_analysis_result;

/* Analyse rec (from gr_recording_load). GR_OK with *out set, or an error naming the file. */
int gr_analysis_create(const gr_recording *rec, const gr_analysis_cfg *cfg, gr_analysis **out);

const gr_analysis_result *gr_analysis_get(const gr_analysis *a);

/* The first n (<= nfft / 2 + 1) values of channel ch's spectrum, raw or denoised. */
int gr_analysis_spectrum(const gr_analysis *a, size_t ch, bool denoised, gr_spec_scaling sc,
                         double *out, size_t n);

void gr_analysis_destroy(gr_analysis *a); /* NULL is a no-op */

#endif
