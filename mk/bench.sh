#!/bin/sh
# mk/bench.sh: the speed figures the issues name, printed, never asserted (`make bench`).
#
# Each section times one capability on this machine and prints its figure with units.
# Timing uses the shell's clock or GNU time around whole commands; figures vary with the
# machine and its load, which is why no test ever fails on them. The script ends with the
# speed table of issue 19 (and the other issues' speed goals): each figure beside its
# anchor (scipy, measured in the same run), its limit and its goal, with the load average
# at the time it was measured. A section adds its line with `row` (below); the table is
# printed once, after every section, so new figures only need a `row` call.
set -eu
GEARRIG=${GEARRIG:-./gearrig}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearrig-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# row TASK GEARRIG ANCHOR LIMIT GOAL: one line of the final table (Markdown, so that it can
# go into an issue as it is); an empty ANCHOR or LIMIT prints as "-". The last column is the
# 1-minute load average when the row was added: on a shared machine it says how much the
# wall times (and, less, the CPU times) were stretched.
table="$tmp/table.txt"
: >"$table"
row() {
    printf '| %s | %s | %s | %s | %s | %s |\n' "$1" "$2" "${3:--}" "${4:--}" "$5" \
        "$(cut -d' ' -f1 /proc/loadavg)" >>"$table"
}
# timed FILE CMD...: run CMD, leave "wall user sys max_rss_kB" in FILE
timed() {
    out=$1; shift
    /usr/bin/time -f '%e %U %S %M' -o "$out" "$@"
}
# median3 FILE CMD...: CMD three times in a row; FILE gets the timing line (as timed's) of
# the run whose CPU time (user + system) is the median of the three.
median3() {
    m3=$1; shift # not $out: timed sets that one (sh has no local variables)
    for k in 1 2 3; do
        timed "$m3.$k" "$@" || return 1
    done
    cat "$m3.1" "$m3.2" "$m3.3" | awk '{ print $2 + $3, $0 }' | sort -n | sed -n 2p |
        cut -d' ' -f2- >"$m3"
}

now_ns() { date +%s%N; }

# section: geometry of both designs, the whole program run (start-up included)
t0=$(now_ns)
i=0
while [ $i -lt 100 ]; do
    "$GEARRIG" geometry --json configs/gmbp.ini configs/osg.ini >/dev/null
    i=$((i + 1))
done
t1=$(now_ns)
echo "geometry: $(( (t1 - t0) / 100000 )) us per run of 'gearrig geometry' on both designs (100 runs)"

# section: mesh stiffness tables of both designs (issue 3), the whole program run: the pair
# stiffness along the path, the mesh over one period with load sharing and the Fourier fit,
# at the configs' 720 samples, start-up and JSON output included
t0=$(now_ns)
i=0
while [ $i -lt 20 ]; do
    "$GEARRIG" stiffness --json configs/gmbp.ini >/dev/null
    "$GEARRIG" stiffness --json configs/osg.ini >/dev/null
    i=$((i + 1))
done
t1=$(now_ns)
echo "stiffness: $(( (t1 - t0) / 20000 )) us per pair of 'gearrig stiffness' runs," \
     "both designs' tables at 720 samples (20 runs)"

# section: sweeps and Lyapunov exponents (src/solve: poincare, lyapunov, sweep). No command
# exposes the generic engine yet (`gearrig sweep` waits for the gear model), so a small
# program is compiled here against libgearrig.a: Lorenz's exponent over 1000 time units, and
# a 100-point sweep of Ueda's oscillator x'' + 0.05 x' + x^3 = B cos t over B = 5..12 (100
# transient and 100 sampled periods per point, lambda_max over 100 periods) on 1 and 2
# threads, continuing each point from its neighbour's last sample (one chain: only the
# exponents run beside it) and from its transient (the sampling runs beside it too). The
# output must not depend on the threads, so the bench checks that too.
# OMP_WAIT_POLICY=passive: an idle thread sleeps instead of spinning. On a machine shared
# with other jobs, a spinning thread takes CPU from the busy one; here 2 threads were then
# slower than 1 (32 % efficiency against 77 % passive, same load).
# The link flags of the helper programs: the Makefile's (`make bench` passes LIBS), else
# pkg-config's for the pc:MODULE entries of mk/deps.txt and the written ones.
libs=${LIBS:-$(awk '!/^[ \t]*#/ && NF && $2 == "build" { for (i = 4; i <= NF; i++) \
           if ($i != "-") printf "%s ", $i }' mk/deps.txt | tr ' ' '\n' |
           while read -r f; do case "$f" in pc:*) pkg-config --libs "${f#pc:}";; *) echo "$f";; esac; done |
           tr '\n' ' ')}
cat >"$tmp/bench_sweep.c" <<'CEOF'
#include "gearrig/sweep.h"
#include "gearrig/error.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
typedef struct { double b; } ueda;
static int lorenz(double t, const double *y, double *f, void *u)
{
    (void)t; (void)u;
    f[0] = 10.0 * (y[1] - y[0]); f[1] = y[0] * (28.0 - y[2]) - y[1];
    f[2] = y[0] * y[1] - 8.0 / 3.0 * y[2];
    return 0;
}
static int ueda_rhs(double t, const double *y, double *f, void *u)
{
    f[0] = y[1]; f[1] = ((ueda *)u)->b * cos(t) - 0.05 * y[1] - y[0] * y[0] * y[0];
    return 0;
}
static int ueda_set(void *u, double v) { ((ueda *)u)->b = v; return GR_OK; }
static double now(void)
{
    struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
int main(int argc, char **argv)
{
    (void)argc;
    gr_system lz = {.n = 3, .rhs = lorenz, .period = 1.0,
                    .ode = {.method = GR_ODE_ADAMS, .rtol = 1e-9, .atol = 1e-9}};
    double y0[3] = {1.0, 1.0, 1.0};
    gr_flow *fl = gr_poincare_flow_create(&lz, NULL, 0.0, y0); /* 50 units onto the attractor */
    if (!fl || gr_poincare_flow_advance(fl, 50.0, y0) != GR_OK) { puts(gr_error_msg()); return 1; }
    gr_poincare_flow_destroy(fl);
    gr_lyap_cfg lc = {.periods = 1000};
    gr_lyap r;
    double t0 = now();
    if (gr_lyapunov(&lz, NULL, 50.0, y0, &lc, &r) != GR_OK) { puts(gr_error_msg()); return 1; }
    printf("lyapunov: Lorenz lambda_max %.4f +- %.4f per unit time over 1000 units after 50 "
           "(Sprott 0.9056) in %.0f ms\n", r.per_time, r.se_per_time, 1e3 * (now() - t0));
    ueda u = {.b = 7.5};
    gr_system sys = {.n = 2, .rhs = ueda_rhs, .period = 2.0 * 3.14159265358979323846,
                     .set_param = ueda_set, .user_size = sizeof u, .param_name = "B",
                     .ode = {.method = GR_ODE_ADAMS, .rtol = 1e-8, .atol = 1e-8}};
    double s0[2] = {2.5, 0.0};
    static const char *mode_name[2] = {"from the last sample", "from the transient"};
    for (int mode = 0; mode < 2; mode++) {
    double wall[3] = {0};
    for (int th = 1; th <= 2; th++) {
        gr_sweep_cfg cfg = {.from = 5.0, .to = 12.0, .steps = 100, .direction = GR_SWEEP_UP,
                            .poincare = {.transient_periods = 100, .sample_periods = 100},
                            .lyapunov = true, .lyap = {.periods = 100}, .threads = th,
                            .y0 = s0, .continue_from = (gr_sweep_continue)mode};
        gr_sweep s;
        t0 = now();
        if (gr_sweep_run(&sys, &u, &cfg, &s) != GR_OK) { puts(gr_error_msg()); return 1; }
        wall[th] = now() - t0;
        char path[600];
        snprintf(path, sizeof path, "%s/sweep%d%d.csv", argv[1], mode, th);
        if (gr_sweep_write_csv(&s, path) != GR_OK) { puts(gr_error_msg()); return 1; }
        size_t chaotic = 0;
        for (size_t k = 0; k < s.count; k++)
            chaotic += s.pts[k].cls.motion == GR_MOTION_CHAOTIC;
        printf("sweep: Ueda B = 5..12, 100 points continued %s, %ld thread(s): %.2f s wall, "
               "%.1f points/s (%zu chaotic)\n", mode_name[mode], s.threads_used, wall[th],
               100.0 / wall[th], chaotic);
        gr_sweep_free(&s);
    }
    printf("sweep: parallel efficiency on 2 threads, continued %s: %.0f %% (T1 / (2 T2))\n",
           mode_name[mode], 100.0 * wall[1] / (2.0 * wall[2]));
    }
    return 0;
}
CEOF
if cc -std=c11 -O2 -fopenmp -D_POSIX_C_SOURCE=200809L -Iinclude "$tmp/bench_sweep.c" \
        libgearrig.a $libs -lm -o "$tmp/bench_sweep" \
        && OMP_WAIT_POLICY=passive "$tmp/bench_sweep" "$tmp"; then
    for m in 0 1; do
        if cmp -s "$tmp/sweep${m}1.csv" "$tmp/sweep${m}2.csv"; then
            echo "sweep: mode $m: the 1- and 2-thread tables are byte-identical"
        else
            echo "sweep: WARNING: mode $m: the 1- and 2-thread tables differ"
        fi
    done
fi

# section: the neighbour rule of the classification (issue 18, item 8): the stretching rate
# of a section of m samples, through the k-d tree (gr_poincare_neighbour_stretching) and by all pairs
# (the code before 2026-12-19, kept here as the reference; only up to 20,000, since 200,000
# takes minutes). The section: the Henon map (a = 1.4, b = 0.3), a chaotic attractor of
# dimension 1.26, delay-embedded in 6 states as a gear section of 6 states would be.
cat >"$tmp/bench_nn.c" <<'CEOF'
#include "gearrig/poincare.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double now(void)
{
    struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static double brute(const gr_poincare *p, const double *tol)
{
    size_t m = p->count, n = p->n, used = 0;
    double sum = 0.0;
    for (size_t k = 0; k + 1 < m; k++) {
        size_t best = m; double db = INFINITY;
        for (size_t j = 0; j + 1 < m; j++) {
            if (j == k) continue;
            double s = 0.0;
            for (size_t i = 0; i < n; i++) { double d = (p->pts[k*n+i] - p->pts[j*n+i]) / tol[i]; s += d*d; }
            double d = sqrt(s);
            if (d > 1.0 && d < db) { db = d; best = j; }
        }
        if (best == m) continue;
        double s = 0.0;
        for (size_t i = 0; i < n; i++) { double d = (p->pts[(k+1)*n+i] - p->pts[(best+1)*n+i]) / tol[i]; s += d*d; }
        if (sqrt(s) > 0.0) { sum += log(sqrt(s) / db); used++; }
    }
    return used ? sum / (double)used : NAN;
}
int main(int argc, char **argv)
{
    size_t brute_max = argc > 1 ? (size_t)atol(argv[1]) : 20000;
    const size_t sizes[3] = {5000, 20000, 200000};
    for (int s = 0; s < 3; s++) {
        size_t m = sizes[s], n = 6;
        gr_poincare p = {.n = n, .count = m};
        p.pts = malloc(m * n * sizeof *p.pts);
        double x = 0.1, y = 0.0, hist[6] = {0};
        for (size_t k = 0; k < m + 1000; k++) {
            double xn = 1.0 - 1.4 * x * x + y; y = 0.3 * x; x = xn;
            for (int i = 5; i > 0; i--) hist[i] = hist[i - 1];
            hist[0] = x;
            if (k >= 1000) for (size_t i = 0; i < n; i++) p.pts[(k - 1000) * n + i] = hist[i];
        }
        double tol[6]; for (int i = 0; i < 6; i++) tol[i] = 1e-5 * 2.5;
        double t0 = now(), fast = gr_poincare_neighbour_stretching(&p, tol), t1 = now();
        printf("classify: neighbour rule, %zu samples of 6 states (Henon, embedded): k-d tree %.3f s", m, t1 - t0);
        if (m <= brute_max) {
            double ref = brute(&p, tol), t2 = now();
            printf(", all pairs %.3f s, %s", t2 - t1, fast == ref ? "same result" : "RESULTS DIFFER");
        }
        printf(" (nu %.4f per period)\n", fast);
        free(p.pts);
    }
    return 0;
}
CEOF
if cc -std=c11 -O2 -fopenmp -D_POSIX_C_SOURCE=200809L -Iinclude "$tmp/bench_nn.c" \
        libgearrig.a $libs -lm -o "$tmp/bench_nn"; then
    "$tmp/bench_nn" "${BENCH_NN_BRUTE_MAX:-20000}"
fi

# section: tooth friction (issue 4), the whole program run on both designs at Table 3 (mesh
# built, 201 positions, four models, JSON out), then the cost of one more position along the
# path (load share lookup, contact state, the four models; the text output prints 20 rows
# whatever the count, so formatting is left out) from runs of 100000 and 2 points
t0=$(now_ns)
i=0
while [ $i -lt 20 ]; do
    "$GEARRIG" friction --json configs/gmbp.ini >/dev/null
    "$GEARRIG" friction --json configs/osg.ini >/dev/null
    i=$((i + 1))
done
t1=$(now_ns)
echo "friction: $(( (t1 - t0) / 20000 )) us per pair of 'gearrig friction --json' runs, both designs, 201 positions (20 runs)"
t0=$(now_ns)
"$GEARRIG" friction --points 2 configs/osg.ini >/dev/null
t1=$(now_ns)
"$GEARRIG" friction --points 100000 configs/osg.ini >/dev/null
t2=$(now_ns)
per=$(( ((t2 - t1) - (t1 - t0)) / 99998 ))
echo "friction: ${per} ns per position along the path (load share, contact, four models), OSG, from 100000 vs 2 positions"

# ---- the speed table of issue 19: each figure beside its anchor and its goal ----
#
# Figures are CPU time (user + system, GNU time) where the goal is per core, and wall time
# where it is per run; on a machine shared with other jobs the wall times stretch, the CPU
# times much less, and the instruction counts in the README not at all. The anchors in
# scipy (Debian's python3-scipy, run with /usr/bin/python3) are measured here in the same
# run; `make bench` installs it where it can (mk/deps.txt, role bench).
PY=/usr/bin/python3
have_scipy=no
if [ -x "$PY" ] && "$PY" -c 'import scipy.signal, scipy.integrate, scipy.io.wavfile' 2>/dev/null; then
    have_scipy=yes
fi
libs_all=$libs

# section: analyze of a 1 h, 4-channel float WAV at 4096 Hz (59 M samples: mesh lines and
# noise, 236 MB, written through gearrig's own recording writer); samples per second per
# core over the whole process's CPU time (the median of three runs), and its peak resident
# memory. Anchor: scipy.signal.welch with the same window, block and overlap on the same
# file (one run: it needs about 1.7 GB). Limit: FFTW's r2c transform of 8192 points alone
# (mk/bench_fftw.c), at a hop of 4096 new samples per transform.
cat >"$tmp/bench_rec.c" <<'CEOF'
#include "gearrig/error.h"
#include "gearrig/recording.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
int
main(int argc, char **argv)
{
    (void)argc;
    gr_channel_desc ch[4] = {
        {1, "pinion-x", "input-bearing-cover", "x", GR_UNIT_M_S2, 1.0},
        {2, "pinion-y", "input-bearing-cover", "y", GR_UNIT_M_S2, 1.0},
        {3, "wheel-x", "output-bearing-cover", "x", GR_UNIT_M_S2, 1.0},
        {4, "wheel-y", "output-bearing-cover", "y", GR_UNIT_M_S2, 1.0},
    };
    gr_rec_write_cfg c = {GR_REC_FLOAT_WAV, GR_PROVENANCE_SYNTHETIC, "mk/bench.sh", 4096, NULL,
                          NULL, 30, 750, 4, ch};
    char ini[1024];
    snprintf(ini, sizeof ini, "%s/hour.ini", argv[1]);
    gr_rec_writer *w = gr_recording_writer_open(ini, "hour.wav", &c);
    if (!w) { fprintf(stderr, "%s\n", gr_error_msg()); return 1; }
    static double x[4096 * 4];
    unsigned long long s = 88172645463325252ULL;
    for (long b = 0; b < 3600; b++) {
        for (int i = 0; i < 4096; i++) {
            double t = (double)(b * 4096 + i) / 4096.0;
            for (int k = 0; k < 4; k++) {
                s ^= s << 13; s ^= s >> 7; s ^= s << 17;
                x[i * 4 + k] = (k + 1) * cos(2 * 3.14159265358979 * 375.3 * t)
                               + 2.0 * cos(2 * 3.14159265358979 * 750.6 * t)
                               + 0.1 * ((double)(s >> 11) / 9007199254740992.0 - 0.5);
            }
        }
        if (gr_recording_writer_write(w, x, 4096) != GR_OK) { fprintf(stderr, "%s\n", gr_error_msg()); return 1; }
    }
    if (gr_recording_writer_commit(w) != GR_OK) { fprintf(stderr, "%s\n", gr_error_msg()); return 1; }
    return 0;
}
CEOF
cat >"$tmp/welch.py" <<'PYEOF'
# The anchor of `gearrig analyze`: the same spectra (Hann, 8192 points, 50 % overlap,
# block mean removed) by scipy.signal.welch on the same file; CPU time and peak memory.
import resource, sys, time
import scipy.io.wavfile, scipy.signal
t0 = time.process_time()
fs, x = scipy.io.wavfile.read(sys.argv[1], mmap=False)
f, p = scipy.signal.welch(x, fs=fs, window="hann", nperseg=8192, noverlap=4096,
                          detrend="constant", scaling="spectrum", axis=0)
cpu = time.process_time() - t0
rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
print("%.3f %.1f %d" % (cpu, rss_mb, x.size))
PYEOF
samples=$((3600 * 4096 * 4))
if cc -std=c11 -O2 -D_POSIX_C_SOURCE=200809L -Iinclude "$tmp/bench_rec.c" libgearrig.a \
        $libs_all -fopenmp -lm -o "$tmp/bench_rec" && "$tmp/bench_rec" "$tmp"; then
    median3 "$tmp/an.t" "$GEARRIG" analyze --json "$tmp/hour.ini" >/dev/null
    read -r wall user sys rss <"$tmp/an.t"
    an=$(awk -v n=$samples -v u="$user" -v s="$sys" -v w="$wall" -v m="$rss" 'BEGIN {
        c = u + s; if (c <= 0) c = 0.01
        printf "%.0f M samples/s per core, %.1f MB (%.2f s CPU, %.2f s wall; median of 3)", n / c / 1e6, m / 1024, c, w }')
    echo "analyze: $an"
    anchor="not run (no /usr/bin/python3 with scipy)"
    if [ $have_scipy = yes ] && "$PY" "$tmp/welch.py" "$tmp/hour.wav" >"$tmp/welch.out" 2>"$tmp/welch.err"; then
        read -r wcpu wrss _ <"$tmp/welch.out"
        anchor=$(awk -v n=$samples -v c="$wcpu" -v m="$wrss" -v u="$user" -v s="$sys" 'BEGIN {
            printf "welch %.0f M/s, %.0f MB: %.1fx slower", n / c / 1e6, m, c / (u + s) }')
    elif [ $have_scipy = yes ]; then
        anchor="welch failed: $(tail -1 "$tmp/welch.err")"
    fi
    echo "analyze: anchor scipy.signal.welch: $anchor"
    limit="not measured (mk/bench_fftw.c did not build)"
    if cc -std=c11 -O2 -D_POSIX_C_SOURCE=200809L mk/bench_fftw.c $libs_all -lm \
            -o "$tmp/bench_fftw"; then
        limit=$("$tmp/bench_fftw")
    fi
    echo "analyze: limit: $limit"
    row "analyze, 1 h 4-ch float WAV (59 M samples)" "$an" "$anchor" "$limit" \
        ">= 150 M samples/s per core, < 64 MB"
    rm -f "$tmp/hour.wav" "$tmp/hour.ini"
fi

# section: order tracking (issue 13): a 4-channel recording at 4096 Hz with a tachometer
# channel (mk/bench_order.c: 12.5 rev/s with +-1 % ripple, one pulse a revolution, written
# first, not timed) through `analyze --json --orders-from tacho`, whose order tracking streams
# over the recording (order.h: chunks of samples, windows of pulses). The figure: the four
# channels' samples over the CPU time the tracking adds (the tachometer's pass, the
# resampling at 320 points a revolution and the order spectra), i.e. the run with the
# tachometer less the same analysis without it (--orders-from estimate), and the whole run's
# rate beside it; peak memory at 10 min and at 1 h, to show it flat in the length. Then
# `--tsa` on the same files (time-synchronous averages of every channel for the pinion,
# along the tachometer's pulses: tsa.h, streamed): its CPU time and peak memory at both
# lengths. BENCH_ORDER_S sets the long run's seconds (default 3600).
order_long=${BENCH_ORDER_S:-3600}
if cc -std=c11 -O2 -D_POSIX_C_SOURCE=200809L -Iinclude mk/bench_order.c libgearrig.a \
        $libs_all -fopenmp -lm -o "$tmp/bench_order"; then
    ord_rss=""
    tsa_rss=""
    for secs in 600 "$order_long"; do
        mkdir -p "$tmp/ord"
        if ! "$tmp/bench_order" "$tmp/ord" "$secs"; then
            echo "order tracking: could not write the ${secs} s recording"
            break
        fi
        timed "$tmp/ord0.t" "$GEARRIG" analyze --json --orders-from estimate "$tmp/ord/order.ini" >/dev/null
        timed "$tmp/ord1.t" "$GEARRIG" analyze --json --orders-from tacho "$tmp/ord/order.ini" >/dev/null
        read -r _ u0 s0 _ <"$tmp/ord0.t"
        read -r w1 u1 s1 m1 <"$tmp/ord1.t"
        ord=$(awk -v n=$((secs * 4096 * 4)) -v u0="$u0" -v s0="$s0" -v u1="$u1" -v s1="$s1" \
                  -v w="$w1" -v m="$m1" -v secs="$secs" 'BEGIN {
            c0 = u0 + s0; c1 = u1 + s1; d = c1 - c0; if (d <= 0) d = 0.01; if (c1 <= 0) c1 = 0.01
            printf "%d s: %.1f M samples/s per core for the tracking (%.2f s CPU of %.2f s), %.1f M/s the whole run, %.1f MB, %.1f s wall",
                   secs, n / d / 1e6, d, c1, n / c1 / 1e6, m / 1024, w }')
        echo "order tracking: $ord"
        ord_rss="$ord_rss $(awk -v m="$m1" 'BEGIN { printf "%.1f", m / 1024 }')"
        timed "$tmp/ord2.t" "$GEARRIG" analyze --json --tsa --orders-from tacho "$tmp/ord/order.ini" >/dev/null
        read -r w2 u2 s2 m2 <"$tmp/ord2.t"
        echo "order tracking: --tsa at $secs s: $(awk -v u="$u2" -v s="$s2" -v w="$w2" -v m="$m2" 'BEGIN {
            printf "%.2f s CPU, %.1f s wall, %.1f MB", u + s, w, m / 1024 }')"
        tsa_rss="$tsa_rss $(awk -v m="$m2" 'BEGIN { printf "%.1f", m / 1024 }')"
        rm -rf "$tmp/ord"
    done
    echo "order tracking: peak memory at 600 s and ${order_long} s:$ord_rss MB; with --tsa:$tsa_rss MB" \
         "(load average $(cut -d' ' -f1 /proc/loadavg): the machine is shared, CPU times stretch)"
    row "order tracking, ${order_long} s 4-ch + tacho" "$(echo "$ord" | sed 's/^[0-9]* s: //; s/ (.*//')" \
        "" "peak MB at 600 s /${order_long} s:$ord_rss (--tsa:$tsa_rss)" ">= 30 M samples/s per core, flat memory"
else
    echo "order tracking: could not build mk/bench_order.c"
fi

# section: simulate, the four CL-100 records (two designs x two conditions of Table 8, each
# 2 s at 4096 Hz after its transient), one core. The figure is simulated seconds (records
# and transients) per CPU second and per wall second of the two whole runs, the median of
# three rounds by CPU time. Anchor: scipy's RK45 on the same kind of model (the 10 states,
# the config's masses, bearings, damping and exact mesh stiffness table, no friction; a
# program built here prints them), over 0.02 s. Limit: the right-hand side alone (the same
# program times gearrig's, friction included, over a mesh period at the static state),
# times the right-hand sides the runs took.
simdir="$tmp/sim"
mkdir -p "$simdir"
for k in 1 2 3; do
    timed "$tmp/sim1.t.$k" "$GEARRIG" simulate configs/gmbp.ini -o "$simdir" >"$tmp/sim-gmbp.txt"
    timed "$tmp/sim2.t.$k" "$GEARRIG" simulate configs/osg.ini -o "$simdir" >"$tmp/sim-osg.txt"
done
kmed=$(for k in 1 2 3; do
           cat "$tmp/sim1.t.$k" "$tmp/sim2.t.$k" | awk -v k=$k '{ c += $2 + $3 } END { print c, k }'
       done | sort -n | sed -n 2p | cut -d' ' -f2)
simulated=$(cat "$tmp/sim-gmbp.txt" "$tmp/sim-osg.txt" |
            sed -n 's/.*transient \([0-9.]*\) s.*/\1/p' | awk '{ s += $1 + 2 } END { print s }')
read -r w1 u1 s1 _ <"$tmp/sim1.t.$kmed"
read -r w2 u2 s2 _ <"$tmp/sim2.t.$kmed"
counts=$(cat "$tmp/sim-gmbp.txt" "$tmp/sim-osg.txt" |
         sed -n 's/.*solver: \([0-9]*\) steps, \([0-9]*\) rhs evaluations, \([0-9]*\) restarts.*/\1 \2 \3/p' |
         awk '{ a += $1; b += $2; c += $3 } END { printf "%d k steps, %d k RHS, %d restarts", a / 1000, b / 1000, c }')
sim=$(awk -v t="$simulated" -v u="$u1 $u2" -v s="$s1 $s2" -v w="$w1 $w2" 'BEGIN {
    split(u, U, " "); split(s, S, " "); split(w, W, " ")
    c = U[1] + U[2] + S[1] + S[2]; ww = W[1] + W[2]
    printf "%.2f sim s per CPU s (%.2f per wall s; %.2f s CPU, median of 3)", t / c, t / ww, c }')
echo "simulate: $sim; $counts for the four"
cat >"$tmp/bench_params.c" <<'CEOF'
/* The GMBP's model at condition 1 for the scipy anchor: parameters, then the mesh table.
 * With the argument "rhs": the CPU time of one right-hand side of gearrig's model [ns]
 * (friction included, at the static state, over a mesh period) and w_n [rad/s]. */
#include "gearrig/dynamics.h"
#include "gearrig/error.h"
#include <stdio.h>
#include <string.h>
#include <time.h>
static double
cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
int
main(int argc, char **argv)
{
    static gr_gearset gs;
    gr_dyn_params p;
    gr_mesh *m;
    if (gr_gearset_load("configs/gmbp.ini", &gs) != GR_OK
        || gr_dynamics_params_from_gearset(&gs, "1", &p, &m) != GR_OK) {
        fprintf(stderr, "%s\n", gr_error_msg());
        return 1;
    }
    double y[GR_DYN_NSTATE];
    gr_dynamics_static_state(&p, y);
    if (argc > 1 && strcmp(argv[1], "rhs") == 0) {
        const long n = 400000;
        double f[GR_DYN_NSTATE], sum = 0.0, t_mesh = 2.0 * 3.14159265358979323846 / p.w_mesh_rad_s;
        double t0 = cpu_s();
        for (long i = 0; i < n; i++) {
            gr_dynamics_rhs(t_mesh * (double)(i % 1000) / 1000.0, y, f, &p);
            sum += f[GR_DYN_NSTATE - 1];
        }
        double c = cpu_s() - t0;
        printf("%.1f %.9g %d\n", 1e9 * c / (double)n, gr_dynamics_wn(&p), sum != sum);
        gr_mesh_destroy(m);
        return 0;
    }
    printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", p.m_p_kg,
           p.m_g_kg, p.m_e_kg, p.k_bearing_N_per_m, p.c_bearing_p_N_s_m, p.c_bearing_g_N_s_m,
           p.c_mesh_N_s_m, p.alpha_w_rad, p.f0_n, p.w_mesh_rad_s, gs.solver.rtol,
           gs.solver.atol_m);
    for (int i = 0; i < GR_DYN_NSTATE; i++)
        printf("%.17g ", y[i]);
    printf("\n");
    const gr_mesh_table *t = gr_mesh_get_table(m);
    for (size_t i = 0; i < t->n; i++)
        printf("%.17g\n", t->state[i].mesh_stiffness_N_per_m);
    gr_mesh_destroy(m);
    return 0;
}
CEOF
cat >"$tmp/rk45.py" <<'PYEOF'
# The anchor of `gearrig simulate`: the 10-state lateral-torsional model (Eqs. 10-12, no
# friction, no errors) with the config's parameters and exact mesh stiffness table,
# integrated by scipy's RK45 at the config's tolerances over 0.02 s; simulated s per CPU s.
import sys, time
import numpy as np
from scipy.integrate import solve_ivp
rows = open(sys.argv[1]).read().split("\n")
mp, mg, me, kb, cbp, cbg, cm, a, f0, wm, rtol, atol = map(float, rows[0].split())
y0 = np.array(list(map(float, rows[1].split())))
k = np.array([float(r) for r in rows[2:] if r.strip()])
n, tm = len(k), 2 * np.pi / wm
sa, ca = np.sin(a), np.cos(a)
def rhs(t, y):
    s = (t / tm) % 1.0
    i = int(s * n) % n
    f = s * n - int(s * n)
    km = (1 - f) * k[i] + f * k[(i + 1) % n]
    d = (y[0] - y[2]) * sa - (y[1] - y[3]) * ca + y[4]
    dd = (y[5] - y[7]) * sa - (y[6] - y[8]) * ca + y[9]
    F = km * d + cm * dd
    return [y[5], y[6], y[7], y[8], y[9],
            (-kb * y[0] - cbp * y[5] - F * sa) / mp, (-kb * y[1] - cbp * y[6] + F * ca) / mp,
            (-kb * y[2] - cbg * y[7] + F * sa) / mg, (-kb * y[3] - cbg * y[8] - F * ca) / mg,
            (f0 - F) / me]
atols = np.array([atol] * 5 + [atol * wm] * 5)
t0 = time.process_time()
r = solve_ivp(rhs, (0.0, 0.02), y0, method="RK45", rtol=rtol, atol=atols, max_step=tm / 8)
cpu = time.process_time() - t0
print("%.4f %d %d" % (0.02 / cpu, r.nfev, r.t.size))
PYEOF
anchor="not run (no /usr/bin/python3 with scipy)"
rk45_rate=
limit="not measured (the helper did not build)"
wn_rad_s=
if cc -std=c11 -O2 -D_POSIX_C_SOURCE=200809L -Iinclude "$tmp/bench_params.c" libgearrig.a \
        $libs_all -fopenmp -lm -o "$tmp/bench_params" \
        && "$tmp/bench_params" rhs >"$tmp/rhs.txt"; then
    read -r rhs_ns wn_rad_s _ <"$tmp/rhs.txt"
    nrhs=$(cat "$tmp/sim-gmbp.txt" "$tmp/sim-osg.txt" |
           sed -n 's/.*solver: [0-9]* steps, \([0-9]*\) rhs evaluations.*/\1/p' |
           awk '{ s += $1 } END { print s }')
    limit=$(awk -v ns="$rhs_ns" -v n="$nrhs" -v t="$simulated" 'BEGIN {
        printf "RHS %.0f ns: the RHS alone is %.1f sim s per CPU s at these counts", ns, t / (n * ns * 1e-9) }')
fi
echo "simulate: limit: $limit"
if [ $have_scipy = yes ] && [ -x "$tmp/bench_params" ] \
        && "$tmp/bench_params" >"$tmp/params.txt" \
        && "$PY" "$tmp/rk45.py" "$tmp/params.txt" >"$tmp/rk45.out" 2>"$tmp/rk45.err"; then
    read -r rate nfev _ <"$tmp/rk45.out"
    rk45_rate=$rate
    anchor="RK45 $rate sim s per CPU s ($nfev RHS for 0.02 s)"
elif [ $have_scipy = yes ]; then
    anchor="RK45 failed: $(tail -1 "$tmp/rk45.err" 2>/dev/null)"
fi
echo "simulate: anchor scipy: $anchor"
row "simulate, the four CL-100 records" "$sim; $counts" "$anchor" "$limit" \
    ">= 5 simulated s per s, one core"

# section: the gear model's speed sweep (issue 8): 400 points of Omega 0.5-3, 300 transient
# and 100 sampled mesh periods a point, on 1 and on 2 threads (two continuation chains,
# each point continued from its neighbour's transient). Efficiency T1 / (2 T2) in wall
# time: it means something only on an otherwise idle machine.
gear_sweep() {
    timed "$tmp/gs$1.t" env OMP_WAIT_POLICY=passive "$GEARRIG" sweep configs/gmbp.ini \
        --param speed --from 0.5 --to 3 --steps 400 --transient-periods 300 \
        --sample-periods 100 --chains 2 --continue-from-transient --threads "$1" \
        --csv "$tmp/gear-sweep-$1.csv" >/dev/null
}
gear_sweep 1
gear_sweep 2
read -r gw1 gu1 gs1 _ <"$tmp/gs1.t"
read -r gw2 gu2 gs2 _ <"$tmp/gs2.t"
same=differ
cmp -s "$tmp/gear-sweep-1.csv" "$tmp/gear-sweep-2.csv" && same=byte-identical
gsw=$(awk -v w1="$gw1" -v w2="$gw2" -v c1="$gu1 $gs1" -v c2="$gu2 $gs2" -v same="$same" 'BEGIN {
    split(c1, A, " "); split(c2, B, " ")
    printf "%.1f s on 2 threads, %.0f %% eff. (1 thread %.1f s; CPU %.1f / %.1f s), %s", w2,
           100 * w1 / (2 * w2), w1, A[1] + A[2], B[1] + B[2], same }')
echo "gear sweep: 400 points x (300 + 100) periods: $gsw"
# The anchor, extrapolated rather than run (minutes of CPU more): the physical time the
# sweep integrates (400 mesh periods 2 pi / (Omega w_n) at each of its 400 values of Omega)
# at the rate RK45 showed above on the GMBP's model at condition 1 (Omega about 0.08). A
# lower bound: at the sweep's Omega 0.5-3 the mesh is 6-38 times faster, and RK45's steps
# (an eighth of the mesh period at most, as above) get shorter with it.
anchor="scipy: not run (no rate measured above)"
if [ -n "$rk45_rate" ] && [ -n "$wn_rad_s" ]; then
    anchor=$(awk -v r="$rk45_rate" -v wn="$wn_rad_s" 'BEGIN {
        for (k = 0; k < 400; k++) { om = 0.5 + 2.5 * k / 399; t += 400 * 2 * 3.14159265 / (om * wn) }
        printf "RK45 at its rate above: at least %.0f s CPU for the %.2f s integrated (extrapolated)", t / r, t }')
fi
echo "gear sweep: anchor $anchor"
row "sweep, 400 points x (300 + 100)" "$gsw" "$anchor" "linear in cores" \
    "< 20 s on 2 threads, >= 90 %, identical"

# section: the sweep with its defaults (--lyapunov, 24 points; two chains by default),
# --threads 1 against --threads 2.
lyap_sweep() {
    timed "$tmp/ls$1.t" env OMP_WAIT_POLICY=passive "$GEARRIG" sweep configs/gmbp.ini \
        --param speed --from 0.5 --to 3 --steps 24 --lyapunov --threads "$1" \
        --csv "$tmp/lyap-sweep-$1.csv" >/dev/null
}
lyap_sweep 1
lyap_sweep 2
read -r lw1 lu1 ls1 _ <"$tmp/ls1.t"
read -r lw2 lu2 ls2 _ <"$tmp/ls2.t"
same=differ
cmp -s "$tmp/lyap-sweep-1.csv" "$tmp/lyap-sweep-2.csv" && same=byte-identical
lsw=$(awk -v w1="$lw1" -v w2="$lw2" -v same="$same" 'BEGIN {
    printf "%.2fx (%.1f s against %.1f s wall), %s", w1 / w2, w1, w2, same }')
echo "default sweep (--lyapunov, 24 points): $lsw"
row "sweep defaults, --lyapunov 24 points" "$lsw" "" "linear in cores" ">= 1.8x on 2 threads"

# section: the report (`make report` after the build: the four setups, the sweeps of Tables
# 4-7, the claims), into a temporary folder.
if timed "$tmp/rep.t" "$GEARRIG" report configs/cl100.ini -o "$tmp/report" >/dev/null 2>"$tmp/rep.err"; then
    read -r rw ru rs _ <"$tmp/rep.t"
    rep=$(awk -v w="$rw" -v u="$ru" -v s="$rs" 'BEGIN { printf "%.0f s wall, %.0f s CPU", w, u + s }')
    replim=$(awk -v u="$ru" -v s="$rs" 'BEGIN { printf "CPU / 2 = %.0f s wall on 2 idle cores", (u + s) / 2 }')
else
    rep="failed: $(tail -1 "$tmp/rep.err")"
    replim=
fi
echo "report: $rep"
row "report (configs/cl100.ini)" "$rep" "the paper: hand-run MATLAB" "$replim" \
    "< 60 s wall on 2 cores"


# section: ingest of what rigs export (issue 14): each reader opens a recording of 2 channels
# at 51.2 kHz and delivers every sample (mk/bench_ingest.c; the file is written first, not
# timed). Text: a CSV with a time column, "%.6f" fields, read twice (a checking pass on
# open, then the reading), as values (time column included) per second of CPU; at 60 s and
# at 120 s to show that peak memory does not grow with the length, and the 1 h figure
# extrapolated (BENCH_TEXT_S=3600 runs the whole hour: a 6 GB file). TDMS (f32, a segment
# a second), UFF 58b (real single) and MAT v5 (a double matrix, read whole by libmatio),
# as samples per second. Targets: text >= 20 M values/s per core (a 1 h CSV in < 20 s),
# the binary formats >= 100 M samples/s.
ingest_libs=$(awk '!/^[ \t]*#/ && NF && $2 == "build" { for (i = 4; i <= NF; i++) \
                   if ($i != "-") print $i }' mk/deps.txt | while read -r l; do
                  case $l in pc:*) pkg-config --libs "${l#pc:}" ;; *) printf '%s\n' "$l" ;; esac
              done | tr '\n' ' ')
if cc -std=c11 -O2 -D_POSIX_C_SOURCE=200809L -Iinclude mk/bench_ingest.c libgearrig.a \
        $ingest_libs -fopenmp -lm -o "$tmp/bench_ingest"; then
    for s in ${BENCH_TEXT_S:-60 120}; do
        "$tmp/bench_ingest" "$tmp" text "$s" | tee "$tmp/ingest-text.txt" | sed 's/^/ingest /'
    done
    row "ingest: CSV, 2 ch at 51.2 kHz (issue 14)" \
        "$(sed -n 's/^text: [^:]*: \(.* per core\).*peak RSS \([0-9.]* MB\).*/\1, \2/p' "$tmp/ingest-text.txt")" \
        "" "" ">= 20 M values/s per core, memory flat"
    for k in tdms uff mat; do
        "$tmp/bench_ingest" "$tmp" "$k" 60 | tee "$tmp/ingest-$k.txt" | sed 's/^/ingest /'
        row "ingest: $k, 2 ch at 51.2 kHz (issue 14)" \
            "$(sed -n "s/^$k: [^:]*: \(.* per core\).*/\1/p" "$tmp/ingest-$k.txt")" \
            "" "" ">= 100 M samples/s per core"
    done
else
    echo "ingest: could not build mk/bench_ingest.c"
fi

# section: Floquet multipliers and two-parameter maps (issue 15). The multipliers' cost on a
# 200-point speed sweep of the GMBP (a one-row map, Omega 0.5-3, 300 + 100 periods) with and
# without --floquet; a 40 x 20 map of the GMBP (Omega 0.5-3 x static error 0-20 um) on 1 and
# 2 threads, its parallel efficiency, and whether the two CSV files are the same bytes.
# Wall and CPU (user + system) time; the efficiency T1 / (2 T2) in wall time means something
# only on an otherwise idle machine (this one is shared by up to 9 engineers: the load
# average is printed with the table). Issue 15 states no goal for these: the goals in the
# table are set from issue 19's sweep goal (400 points in < 20 s on 2 threads, >= 90 %), the
# map being that engine over 800 points, and for the multipliers from their cost argued in
# sweep.h (1 + 4 n maps of p periods, and 1 + 2 n per Newton step, beside 400 a point).
gear_map() { # threads xsteps ysteps csv [--floquet]
    timed "$tmp/map.t" env OMP_WAIT_POLICY=passive "$GEARRIG" map configs/gmbp.ini \
        --x-from 0.5 --x-to 3 --x-steps "$2" --y static-error --y-from 0 --y-to 20 \
        --y-steps "$3" --threads "$1" --csv "$4" ${5:-} >/dev/null 2>&1 || true
    read -r mw mu ms _ <"$tmp/map.t"
    mc=$(awk -v u="$mu" -v s="$ms" 'BEGIN { printf "%.1f", u + s }')
}
gear_map 1 200 1 "$tmp/m0.csv"; f0="$mw"; c0="$mc"
gear_map 1 200 1 "$tmp/m1.csv" --floquet; f1="$mw"; c1="$mc"
fl=$(awk -v a="$f0" -v b="$f1" -v ca="$c0" -v cb="$c1" 'BEGIN {
    printf "%.1f s with, %.1f s without (+%.0f %%); CPU %.1f / %.1f s (+%.0f %%)", b, a,
           100 * (b - a) / a, cb, ca, 100 * (cb - ca) / ca }')
echo "floquet: 200-point sweep of the GMBP, 1 thread: $fl"
row "floquet, 200-point sweep, 1 thread" "$fl" "" "" "set here: <= +25 % of the sweep"
gear_map 1 40 20 "$tmp/map1.csv"; mw1="$mw"; mc1="$mc"
gear_map 2 40 20 "$tmp/map2.csv"; mw2="$mw"; mc2="$mc"
same=differ
cmp -s "$tmp/map1.csv" "$tmp/map2.csv" && same=byte-identical
mp=$(awk -v a="$mw1" -v b="$mw2" -v ca="$mc1" -v cb="$mc2" -v same="$same" 'BEGIN {
    printf "%.1f s on 2 threads, %.0f %% eff. (1 thread %.1f s; CPU %.1f / %.1f s), %s", b,
           100 * a / (2 * b), a, ca, cb, same }')
echo "map 40 x 20 of the GMBP: $mp"
row "map 40 x 20 (800 x (300 + 100))" "$mp" "" "" "set here: < 40 s on 2 threads, >= 90 %, identical"

# section: the sweep across MPI ranks (issue 19, "Scale beyond one machine"): 96 points of
# Omega 0.5-3 (300 + 100 periods, 4 continuation chains, one thread a rank) by the MPI build
# (build/mpi/gearrig, made by `make bench` when mpicc is there) under mpirun -np 1, 2 and 4;
# on 2 cores 4 ranks are oversubscribed (--oversubscribe), so their efficiency T1 / (4 T4)
# can reach 50 % at best. Every run's table must be the 1-rank one byte for byte.
MPIPROG=build/mpi/gearrig
if [ -x "$MPIPROG" ] && command -v mpirun >/dev/null 2>&1; then
    mroot=
    [ "$(id -u)" = 0 ] && mroot=--allow-run-as-root
    for np in 1 2 4; do
        timed "$tmp/mpi$np.t" env OMP_WAIT_POLICY=passive mpirun $mroot --oversubscribe \
            -np "$np" "$MPIPROG" sweep configs/gmbp.ini --param speed --from 0.5 --to 3 \
            --steps 96 --transient-periods 300 --sample-periods 100 --chains 4 \
            --continue-from-transient --threads 1 --csv "$tmp/mpi-$np.csv" >/dev/null 2>&1 || true
    done
    read -r pw1 _ <"$tmp/mpi1.t"
    read -r pw2 _ <"$tmp/mpi2.t"
    read -r pw4 _ <"$tmp/mpi4.t"
    same=byte-identical
    cmp -s "$tmp/mpi-1.csv" "$tmp/mpi-2.csv" && cmp -s "$tmp/mpi-1.csv" "$tmp/mpi-4.csv" || same=differ
    mpi=$(awk -v a="$pw1" -v b="$pw2" -v c="$pw4" -v same="$same" 'BEGIN {
        printf "1 rank %.1f s, 2 ranks %.1f s (%.0f %% eff.), 4 ranks %.1f s (%.0f %%, oversubscribed), %s",
               a, b, 100 * a / (2 * b), c, 100 * a / (4 * c), same }')
else
    mpi="not run: no MPI build (mpicc and mpirun: make deps)"
fi
echo "mpi sweep: 96 points x (300 + 100), 4 chains: $mpi"
row "sweep over MPI ranks, 96 points, 4 chains" "$mpi" "" "linear in cores" \
    "set here: >= 90 % on 2 ranks, identical"

# section: the SDOF backlash pair (issue 15, docs/sweeps.md): a 200-point sweep of Omega
# 0.5-2.5 of configs/sdof-ks.ini, 300 + 100 periods, two chains on 2 threads, the measures
# (extremes, time in the gap) over every sampled period included. No goal is stated for it.
timed "$tmp/sdof.t" "$GEARRIG" sweep configs/sdof-ks.ini --param omega --from 0.5 --to 2.5 \
    --steps 200 --threads 2 --csv "$tmp/sdof.csv" >/dev/null
read -r sw su ss _ <"$tmp/sdof.t"
sdof=$(awk -v w="$sw" -v u="$su" -v s="$ss" 'BEGIN { printf "%.1f s wall, %.1f s CPU", w, u + s }')
echo "sdof sweep: 200 points x (300 + 100) periods on 2 threads: $sdof"
row "SDOF sweep, 200 points, 2 threads" "$sdof" "" "" "none stated"

# ---- the speed table: every row the sections above added, in one piece ----
echo
echo "the speed table (issue 19, and the other issues' speed goals; measured in this run;"
echo "CPU times are user + system of the whole process; load = 1-minute load average):"
echo "| task | gearrig | anchor | limit | goal | load |"
echo "|---|---|---|---|---|---|"
cat "$table"
