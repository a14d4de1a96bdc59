/* src/signal/detect.c: the false-alarm-controlled detection threshold (detect.h).
 *
 * Derivation. Let the signal be white Gaussian noise. One Hann-windowed block gives, in a
 * bin away from DC and Nyquist, a power sigma_b^2 chi2_2 / 2 (real and imaginary parts
 * Gaussian). The average of K blocks hop samples apart is, to a good approximation
 * (Welch 1967, IEEE Trans. Audio Electroacoust. 15(2), Eq. 11; Percival & Walden 1993,
 * Sec. 6.17), sigma_b^2 chi2_nu / nu with
 *     nu = 2 K / (1 + 2 sum_{j=1}^{K-1} (1 - j / K) rho_j^2),
 *     rho_j = sum_n w[n] w[n + j hop] / sum_n w[n]^2,
 * rho_1 = 1/6 for Hann at 50 % overlap (nu = 2K / (1 + (1 - 1/K) / 18)).
 *
 * The harmonic search takes the largest of M bins around where the line belongs, corrects
 * it for scalloping by at most 1 / W(1/2) = 1.178 (W the Hann kernel), and compares it with
 * the median amplitude of n bins beside it. With P_max the largest power of M bins and m
 * the median power (in units of sigma_b^2, so that P ~ chi2_nu / nu):
 *     P(false claim) <= P(1.178^2 P_max > T^2 m)
 *                    = integral over m of  f_med(m) [1 - (1 - Q_nu(nu T^2 m / 1.178^2))^M] dm,
 * Q_nu the upper tail of chi2_nu. The median of n independent values is their order
 * statistic of rank r = n/2 + 1 (the one harmonics.c takes), so F(m) (F the cdf of
 * chi2_nu / nu) is Beta(r, n - r + 1) distributed: the integral is taken over u = F(m) on a
 * midpoint grid. Neighbouring Hann bins are correlated (complex correlation -2/3), so the n
 * neighbourhood bins count as n / 1.5 independent ones (the window's ENBW), which widens the
 * median's spread, and the M searched bins as M (more than they are: conservative). T is
 * found by bisection so that the bound equals alpha (its steps mostly answered from a
 * bracket that regula falsi finds first: the same T, fewer bounds). The scalloping bound and the
 * independence assumed for the M bins both err on the side of fewer false claims; the
 * measured rate is in tests/test_detect.c.
 */
#include "gearrig/detect.h"

#include "gearrig/numeric.h"
#include "gearrig/units.h"

#include <math.h>
#include <stdbool.h>

#define GRID 400
/* 1 / W(1/2), W(d) = sin(pi d) / (pi d (1 - d^2)): the most the scalloping correction can
 * raise a bin. */
#define SCALLOP_MAX (1.0 / (sin(GR_PI / 2) / (GR_PI / 2 * 0.75)))

double
gr_detect_welch_dof(size_t nfft, size_t hop, size_t blocks)
{
    if (nfft < 2 || hop < 1 || blocks < 1)
        return NAN;
    double sw2 = 0;
    for (size_t i = 0; i < nfft; i++) {
        double w = 0.5 - 0.5 * cos(2 * GR_PI * (double)i / (double)nfft);
        sw2 += w * w;
    }
    double K = (double)blocks, sum = 0;
    for (size_t j = 1; j < blocks && j * hop < nfft; j++) {
        double c = 0;
        for (size_t i = 0; i + j * hop < nfft; i++)
            c += (0.5 - 0.5 * cos(2 * GR_PI * (double)i / (double)nfft))
                 * (0.5 - 0.5 * cos(2 * GR_PI * (double)(i + j * hop) / (double)nfft));
        double rho = c / sw2;
        sum += (1 - (double)j / K) * rho * rho;
    }
    return 2 * K / (1 + 2 * sum);
}

/* The bound on P(false claim) for the ratio t, given the median's quantile grid q[]. */
static double
false_alarm(double t, double nu, double m, const double *q, const double *wt)
{
    double c = nu * (t / SCALLOP_MAX) * (t / SCALLOP_MAX), p = 0;
    for (int i = 0; i < GRID; i++) {
        if (wt[i] == 0)
            continue;
        double one = gr_numeric_chisq_q(c * q[i], nu);
        p += wt[i] * -expm1(m * log1p(-one)); /* 1 - (1 - one)^M without cancellation */
    }
    return p;
}

/* The median's quantile grid of one (nu, n): q[i] the chi2_nu / nu quantile at u_i and wt[i]
 * its Beta(r, n - r + 1) weight. It does not depend on M, and an analysis asks for several
 * M at the same nu and n (each harmonic order searches its own width): 400 quantiles (a
 * root search each, a third of a ratio's cost) are computed once per thread for each. */
typedef struct {
    double nu, n;
    double q[GRID], wt[GRID];
} median_grid;

static const median_grid *
grid_of(double nu, double n)
{
    static _Thread_local median_grid cache[4];
    static _Thread_local size_t used, next;
    for (size_t k = 0; k < used; k++)
        if (cache[k].nu == nu && cache[k].n == n)
            return &cache[k];
    median_grid *g = &cache[next];
    next = (next + 1) % 4;
    if (used < 4)
        used++;
    g->nu = nu;
    g->n = n;
    double r = floor(n / 2) + 1, a = r, b = n - r + 1, sum = 0;
    double lbeta = lgamma(a) + lgamma(b) - lgamma(a + b);
    for (int i = 0; i < GRID; i++) {
        double u = (i + 0.5) / GRID;
        double lw = (a - 1) * log(u) + (b - 1) * log1p(-u) - lbeta;
        g->wt[i] = lw > -40 ? exp(lw) : 0;
        /* F(m) = u: the chi2_nu / nu quantile, from the upper tail 1 - u. */
        g->q[i] = g->wt[i] > 0 ? gr_numeric_chisq_qinv(1 - u, nu) / nu : 0;
        sum += g->wt[i];
    }
    for (int i = 0; i < GRID; i++)
        g->wt[i] /= sum;
    return g;
}

/* What the bisection below needs of the bound: is it above alpha at t? [a, b] brackets the
 * crossing: the bound was computed above alpha at a and at most alpha at b. The bound falls
 * as t grows (each term does: a larger ratio, a smaller tail), so a t at or below a is above
 * alpha and one at or above b is not, without computing it again. */
typedef struct {
    double nu, m, alpha;
    const median_grid *g;
    double a, b;   /* the bracket */
    double fa, fb; /* z(bound) - z(alpha) at a and b (NAN: bound 0 or 1), Illinois-halved */
} crossing;

/* sqrt(-2 log p): nearly the normal quantile of a small tail probability p, so nearly linear
 * in t where the bound is a tail; NAN at p = 0 or 1, which say nothing of the slope. */
static double
tail_z(double p)
{
    return p > 0 && p < 1 ? sqrt(-2 * log(p)) : NAN;
}

static bool
above(crossing *c, double t)
{
    if (t <= c->a)
        return true;
    if (t >= c->b)
        return false;
    double p = false_alarm(t, c->nu, c->m, c->g->q, c->g->wt);
    double f = tail_z(p) - tail_z(c->alpha);
    if (p > c->alpha) {
        c->a = t;
        c->fa = f;
    } else {
        c->b = t;
        c->fb = f;
    }
    return p > c->alpha;
}

/* Narrows the bracket by the Illinois variant of regula falsi on tail_z (a halving step while
 * an end has no value), so that the bisection's 36 steps, whose result this does not change,
 * find almost every answer already known: about 12 bounds computed instead of 37. It stops
 * at a relative width of 1e-11 (the bisection ends 1e-10 wide, so it seldom needs a bound
 * inside) or where the bound is alpha to 1e-12, rounding's level, below which a secant
 * points nowhere: then one bound just beside it closes the bracket. */
static void
narrow(crossing *c)
{
    int kept = 0; /* +1: a was replaced last, -1: b */
    double t = 2; /* the ratio is 1.2-5 in practice: a first step nearer than sqrt(1000) */
    for (int k = 0; k < 60 && c->b - c->a > 1e-11 * c->a; k++) {
        if (k > 0) {
            t = sqrt(c->a * c->b);
            if (isfinite(c->fa) && isfinite(c->fb) && c->fa < 0 && c->fb > 0)
                t = c->a - c->fa * (c->b - c->a) / (c->fb - c->fa);
            if (!(t > c->a && t < c->b))
                t = sqrt(c->a * c->b);
        }
        if (!(t > c->a && t < c->b))
            break; /* nothing representable between them */
        bool up = above(c, t);
        double f = up ? c->fa : c->fb;
        if (fabs(f) <= 1e-12 * tail_z(c->alpha)) {
            /* At the crossing to rounding: the other side just beside it closes the bracket. */
            above(c, up ? t * (1 + 2e-11) : t * (1 - 2e-11));
            break;
        }
        /* Illinois: an end kept twice in a row has its value halved for the next secant. */
        if (up && kept == 1)
            c->fb /= 2;
        if (!up && kept == -1)
            c->fa /= 2;
        kept = up ? 1 : -1;
    }
}

static double
detect_ratio(double nu, size_t m_search, size_t n_floor, double alpha)
{
    double n = floor((double)n_floor / 1.5);
    if (n < 1)
        n = 1;
    const median_grid *g = grid_of(nu, n);
    double lo = 1, hi = 1e3, m = (double)m_search;
    double p1 = false_alarm(lo, nu, m, g->q, g->wt);
    if (p1 <= alpha)
        return lo;
    /* hi is never computed: no mid reaches it, so it needs no value at b. */
    crossing c = {nu, m, alpha, g, lo, hi, tail_z(p1) - tail_z(alpha), NAN};
    narrow(&c);
    for (int it = 0; it < 36; it++) { /* 1000^(2^-36): the ratio to 1e-10 */
        double mid = sqrt(lo * hi);
        if (above(&c, mid))
            lo = mid;
        else
            hi = mid;
    }
    return hi;
}

/* Each ratio costs a few milliseconds (400 tail probabilities per bisection step), and an
 * analysis asks for the same few again and again: remembered per thread. */
#define MEMO 64
typedef struct {
    double nu, alpha, t;
    size_t m, n;
} memo;

double
gr_detect_ratio(double nu, size_t m_search, size_t n_floor, double alpha)
{
    static _Thread_local memo cache[MEMO];
    static _Thread_local size_t used, next;
    if (!(nu > 0) || m_search < 1 || n_floor < 1 || !(alpha > 0 && alpha < 1))
        return NAN;
    for (size_t i = 0; i < used; i++)
        if (cache[i].nu == nu && cache[i].alpha == alpha && cache[i].m == m_search
            && cache[i].n == n_floor)
            return cache[i].t;
    double t = detect_ratio(nu, m_search, n_floor, alpha);
    cache[next] = (memo){nu, alpha, t, m_search, n_floor};
    next = (next + 1) % MEMO;
    if (used < MEMO)
        used++;
    return t;
}
