/* src/solve/ode.c: the CVODE wrapper (the one file that includes SUNDIALS' headers).
 *
 * CVODE 6.x: a SUNContext per integrator, a serial N_Vector, the dense SUNMatrix and
 * linear solver for the Newton iteration (the gear models have 12 states or fewer, where a
 * dense Jacobian by difference quotients is cheap), or for non-stiff problems integrated
 * with Adams, fixed-point iteration with no Jacobian at all. CVODE's error messages are caught by
 * an error handler and put into gearrig's message on failure, instead of going to stderr.
 * Statistics are read before each re-initialisation (CVodeReInit zeroes them) and added up.
 *
 * Vector operations: Debian's SUNDIALS 6.4 is built without optimisation (its serial
 * N_Vector kernels keep every loop index on the stack), and with 10 states CVODE's own
 * vector arithmetic cost more than the model's right-hand side (57 % of the instructions of
 * a `simulate` run, callgrind). So the vectors made here carry the hot operations compiled
 * with gearrig's flags, in place of the serial ones (CVODE's clones inherit them). They
 * follow nvector_serial.c's special cases (a = 1, b = -1, z aliasing x, ...) operation for
 * operation, so the results are the same to the bit; test_ode.c checks them against the
 * serial kernels.
 */
#include "gearrig/ode.h"

#include "gearrig/error.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GR_ODE_DEFAULT_MAX_STEPS 100000L

struct gr_ode {
    SUNContext ctx;
    void *cv;
    N_Vector y;
    N_Vector atol;
    N_Vector dky; /* gr_ode_state_at's result */
    SUNMatrix a;
    SUNLinearSolver ls;
    SUNNonlinearSolver nls; /* fixed-point iteration, when asked */
    size_t n;
    gr_ode_rhs_fn f;
    gr_ode_root_fn g;
    void *user;
    double rtol;
    size_t nroots;
    int *roots;
    double t;
    /* Roots while gr_ode_step steps (see watch_roots): g at the start of the step (g_lo),
     * at its end (g_hi) and inside it (g_mid); a component that was exactly 0 at a restart
     * is not watched until it leaves 0 (a contact at rest), as CVODE does. */
    bool own_roots;
    bool g_lo_valid;
    double *g_lo, *g_hi, *g_mid;
    bool *g_active;
    long own_root_evals;   /* since the last (re)initialisation */
    long nge_kept;         /* CVODE's root evaluations before it stopped watching */
    long nge_base;         /* CVODE's count of them when it (re)started watching */
    bool restart_due;      /* gr_ode_step stopped at a root: restart there before stepping */
    gr_ode_stats done;     /* statistics of the runs before the last (re)initialisation */
    char cvmsg[512];       /* CVODE's last error message */
    const char *time_name; /* gr_ode_cfg.time_name, for the failure message */
};

/* ---- the hot vector kernels (see the header comment) ---- */

#define VLEN(v) ((size_t)NV_LENGTH_S(v))
#define VDATA(v) NV_DATA_S(v)

/* Two elements at a time in a vector of two (gcc's -O2 leaves these loops scalar): element
 * by element, each a multiplication and an addition rounded as in the scalar loop, so the
 * values are the same to the bit (no contraction into fused multiply-adds under -std=c11). */
typedef double v2d __attribute__((vector_size(2 * sizeof(double)))); /* gcc and clang */

#define V2_LOAD(v, p) memcpy(&(v), (p), sizeof(v2d))
#define V2_STORE(p, v) memcpy((p), &(v), sizeof(v2d))

/* y += a x (a = 1: y += x; a = -1: y -= x, as nvector_serial.c distinguishes them) */
static inline void
axpy_in_place(realtype a, const realtype *x, realtype *y, size_t n)
{
    size_t i = 0;
    if (a == 1.0) {
        for (; i + 2 <= n; i += 2) {
            v2d xv, yv;
            V2_LOAD(xv, x + i);
            V2_LOAD(yv, y + i);
            yv += xv;
            V2_STORE(y + i, yv);
        }
        for (; i < n; i++)
            y[i] += x[i];
    } else if (a == -1.0) {
        for (; i + 2 <= n; i += 2) {
            v2d xv, yv;
            V2_LOAD(xv, x + i);
            V2_LOAD(yv, y + i);
            yv -= xv;
            V2_STORE(y + i, yv);
        }
        for (; i < n; i++)
            y[i] -= x[i];
    } else {
        for (; i + 2 <= n; i += 2) {
            v2d xv, yv;
            V2_LOAD(xv, x + i);
            V2_LOAD(yv, y + i);
            yv += a * xv;
            V2_STORE(y + i, yv);
        }
        for (; i < n; i++)
            y[i] += a * x[i];
    }
}

/* z = c v1 + v2 */
static inline void
scale_add(realtype c, const realtype *v1, const realtype *v2, realtype *z, size_t n)
{
    size_t i = 0;
    for (; i + 2 <= n; i += 2) {
        v2d a, b;
        V2_LOAD(a, v1 + i);
        V2_LOAD(b, v2 + i);
        a = c * a + b;
        V2_STORE(z + i, a);
    }
    for (; i < n; i++)
        z[i] = c * v1[i] + v2[i];
}

static void
fast_linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *yd = VDATA(y), *zd = VDATA(z);
    if (b == 1.0 && z == y) { /* y += a x */
        axpy_in_place(a, xd, yd, n);
        return;
    }
    if (a == 1.0 && z == x) { /* x += b y */
        axpy_in_place(b, yd, xd, n);
        return;
    }
    if (a == 1.0 && b == 1.0) {
        size_t i = 0;
        for (; i + 2 <= n; i += 2) {
            v2d xv, yv;
            V2_LOAD(xv, xd + i);
            V2_LOAD(yv, yd + i);
            xv += yv;
            V2_STORE(zd + i, xv);
        }
        for (; i < n; i++)
            zd[i] = xd[i] + yd[i];
        return;
    }
    bool t;
    if ((t = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {
        realtype *v1 = t ? yd : xd, *v2 = t ? xd : yd;
        size_t i = 0;
        for (; i + 2 <= n; i += 2) {
            v2d p1, p2;
            V2_LOAD(p1, v1 + i);
            V2_LOAD(p2, v2 + i);
            p2 -= p1;
            V2_STORE(zd + i, p2);
        }
        for (; i < n; i++)
            zd[i] = v2[i] - v1[i];
        return;
    }
    if ((t = (a == 1.0)) || b == 1.0) {
        realtype c = t ? b : a, *v1 = t ? yd : xd, *v2 = t ? xd : yd;
        scale_add(c, v1, v2, zd, n);
        return;
    }
    if ((t = (a == -1.0)) || b == -1.0) {
        realtype c = t ? b : a, *v1 = t ? yd : xd, *v2 = t ? xd : yd;
        size_t i = 0;
        for (; i + 2 <= n; i += 2) {
            v2d p1, p2;
            V2_LOAD(p1, v1 + i);
            V2_LOAD(p2, v2 + i);
            p1 = c * p1 - p2;
            V2_STORE(zd + i, p1);
        }
        for (; i < n; i++)
            zd[i] = c * v1[i] - v2[i];
        return;
    }
    if (a == b) {
        for (size_t i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
        return;
    }
    if (a == -b) {
        for (size_t i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
        return;
    }
    size_t i = 0;
    for (; i + 2 <= n; i += 2) {
        v2d xv, yv;
        V2_LOAD(xv, xd + i);
        V2_LOAD(yv, yd + i);
        xv = a * xv + b * yv;
        V2_STORE(zd + i, xv);
    }
    for (; i < n; i++)
        zd[i] = a * xd[i] + b * yd[i];
}

static void
fast_const(realtype c, N_Vector z)
{
    size_t n = VLEN(z);
    realtype *zd = VDATA(z);
    for (size_t i = 0; i < n; i++)
        zd[i] = c;
}

static void
fast_prod(N_Vector x, N_Vector y, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *yd = VDATA(y), *zd = VDATA(z);
    for (size_t i = 0; i < n; i++)
        zd[i] = xd[i] * yd[i];
}

static void
fast_div(N_Vector x, N_Vector y, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *yd = VDATA(y), *zd = VDATA(z);
    for (size_t i = 0; i < n; i++)
        zd[i] = xd[i] / yd[i];
}

static void
fast_scale(realtype c, N_Vector x, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *zd = VDATA(z);
    if (z == x) {
        size_t i = 0;
        for (; i + 2 <= n; i += 2) {
            v2d v;
            V2_LOAD(v, xd + i);
            v *= c;
            V2_STORE(xd + i, v);
        }
        for (; i < n; i++)
            xd[i] *= c;
    } else if (c == 1.0)
        for (size_t i = 0; i < n; i++)
            zd[i] = xd[i];
    else if (c == -1.0)
        for (size_t i = 0; i < n; i++)
            zd[i] = -xd[i];
    else
        for (size_t i = 0; i < n; i++)
            zd[i] = c * xd[i];
}

static void
fast_abs(N_Vector x, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *zd = VDATA(z);
    for (size_t i = 0; i < n; i++)
        zd[i] = fabs(xd[i]);
}

static void
fast_inv(N_Vector x, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *zd = VDATA(z);
    for (size_t i = 0; i < n; i++)
        zd[i] = 1.0 / xd[i];
}

static void
fast_addconst(N_Vector x, realtype b, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *zd = VDATA(z);
    for (size_t i = 0; i < n; i++)
        zd[i] = xd[i] + b;
}

static realtype
fast_maxnorm(N_Vector x)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), m = 0.0;
    for (size_t i = 0; i < n; i++)
        if (fabs(xd[i]) > m)
            m = fabs(xd[i]);
    return m;
}

static realtype
fast_wsqrsum(N_Vector x, N_Vector w)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *wd = VDATA(w), sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        realtype p = xd[i] * wd[i];
        sum += p * p;
    }
    return sum;
}

static realtype
fast_wrmsnorm(N_Vector x, N_Vector w)
{
    return sqrt(fast_wsqrsum(x, w) / (realtype)VLEN(x));
}

static void
fast_compare(realtype c, N_Vector x, N_Vector z)
{
    size_t n = VLEN(x);
    realtype *xd = VDATA(x), *zd = VDATA(z);
    for (size_t i = 0; i < n; i++)
        zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static int
fast_linearcombination(int nvec, realtype *c, N_Vector *x, N_Vector z)
{
    if (nvec < 1)
        return -1;
    if (nvec == 1) {
        fast_scale(c[0], x[0], z);
        return 0;
    }
    if (nvec == 2) {
        fast_linearsum(c[0], x[0], c[1], x[1], z);
        return 0;
    }
    size_t n = VLEN(z);
    realtype *zd = VDATA(z);
    if (x[0] == z && c[0] == 1.0) {
        for (int j = 1; j < nvec; j++) {
            realtype *xd = VDATA(x[j]);
            for (size_t i = 0; i < n; i++)
                zd[i] += c[j] * xd[i];
        }
        return 0;
    }
    if (x[0] == z) {
        for (size_t i = 0; i < n; i++)
            zd[i] *= c[0];
    } else {
        realtype *xd = VDATA(x[0]);
        for (size_t i = 0; i < n; i++)
            zd[i] = c[0] * xd[i];
    }
    for (int j = 1; j < nvec; j++) {
        realtype *xd = VDATA(x[j]);
        for (size_t i = 0; i < n; i++)
            zd[i] += c[j] * xd[i];
    }
    return 0;
}

static int
fast_scaleaddmulti(int nvec, realtype *a, N_Vector x, N_Vector *y, N_Vector *z)
{
    if (nvec < 1)
        return -1;
    if (nvec == 1) {
        fast_linearsum(a[0], x, 1.0, y[0], z[0]);
        return 0;
    }
    size_t n = VLEN(x);
    realtype *xd = VDATA(x);
    for (int j = 0; j < nvec; j++) {
        realtype *yd = VDATA(y[j]), *zd = VDATA(z[j]);
        if (y == z) {
            size_t i = 0; /* yd[i] += a[j] * xd[i], as axpy_in_place's general case */
            for (; i + 2 <= n; i += 2) {
                v2d xv, yv;
                V2_LOAD(xv, xd + i);
                V2_LOAD(yv, yd + i);
                yv += a[j] * xv;
                V2_STORE(yd + i, yv);
            }
            for (; i < n; i++)
                yd[i] += a[j] * xd[i];
        } else {
            scale_add(a[j], xd, yd, zd, n);
        }
    }
    return 0;
}

/* Put the kernels above in v's operations table (its clones copy the table). */
static void
use_fast_ops(N_Vector v)
{
    N_Vector_Ops ops = v->ops;
    ops->nvlinearsum = fast_linearsum;
    ops->nvconst = fast_const;
    ops->nvprod = fast_prod;
    ops->nvdiv = fast_div;
    ops->nvscale = fast_scale;
    ops->nvabs = fast_abs;
    ops->nvinv = fast_inv;
    ops->nvaddconst = fast_addconst;
    ops->nvmaxnorm = fast_maxnorm;
    ops->nvmaxnormlocal = fast_maxnorm;
    ops->nvwrmsnorm = fast_wrmsnorm;
    ops->nvwsqrsumlocal = fast_wsqrsum;
    ops->nvcompare = fast_compare;
    ops->nvlinearcombination = fast_linearcombination;
    ops->nvscaleaddmulti = fast_scaleaddmulti;
}

static int error_weights(N_Vector y, N_Vector w, void *data);

int
gr_ode_vector_ops_check(size_t n)
{
    SUNContext ctx = NULL;
    if (n == 0 || SUNContext_Create(NULL, &ctx) != 0)
        return -1;
    enum { NV = 4 };
    N_Vector a[NV] = {NULL}, b[NV] = {NULL};
    int bad = 0;
    for (int k = 0; k < NV; k++) {
        a[k] = N_VNew_Serial((sunindextype)n, ctx);
        b[k] = N_VNew_Serial((sunindextype)n, ctx);
        if (!a[k] || !b[k])
            bad = -1;
    }
    if (bad)
        goto out;
    for (int k = 0; k < NV; k++)
        use_fast_ops(b[k]);
    /* Values of every sign and magnitude, the same in both sets, and the coefficients
     * that select each special case of nvector_serial.c. */
    const realtype coef[] = {1.0, -1.0, 0.5, -0.5, 3.0, 0.0, 1e-300, -7.25};
    const size_t nc = sizeof coef / sizeof *coef;
    unsigned long long seed = 0x9E3779B97F4A7C15ULL;
#define FILL()                                                                                     \
    for (int k = 0; k < NV; k++)                                                                   \
        for (size_t e_ = 0; e_ < n; e_++) {                                                        \
            seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;                             \
            realtype v =                                                                           \
                ((realtype)(seed >> 11) / 9007199254740992.0 - 0.3) * 1e3 / (double)(1 + e_);      \
            NV_Ith_S(a[k], e_) = NV_Ith_S(b[k], e_) = v;                                           \
        }
#define SAME()                                                                                     \
    for (int k = 0; k < NV; k++)                                                                   \
        bad += memcmp(NV_DATA_S(a[k]), NV_DATA_S(b[k]), n * sizeof(realtype)) != 0;
    for (size_t i = 0; i < nc; i++)
        for (size_t j = 0; j < nc; j++)
            for (int alias = 0; alias < 3; alias++) { /* z apart, z = x, z = y */
                FILL();
                int z = alias == 0 ? 2 : alias == 1 ? 0 : 1;
                N_VLinearSum_Serial(coef[i], a[0], coef[j], a[1], a[z]);
                N_VLinearSum(coef[i], b[0], coef[j], b[1], b[z]);
                SAME();
            }
    for (size_t i = 0; i < nc; i++)
        for (int alias = 0; alias < 2; alias++) {
            FILL();
            N_VScale_Serial(coef[i], a[0], a[alias ? 0 : 1]);
            N_VScale(coef[i], b[0], b[alias ? 0 : 1]);
            N_VConst_Serial(coef[i], a[2]);
            N_VConst(coef[i], b[2]);
            N_VAddConst_Serial(a[3], coef[i], a[3]);
            N_VAddConst(b[3], coef[i], b[3]);
            SAME();
            N_VCompare_Serial(fabs(coef[i]), a[1], a[2]);
            N_VCompare(fabs(coef[i]), b[1], b[2]);
            SAME();
        }
    FILL();
    N_VProd_Serial(a[0], a[1], a[2]);
    N_VProd(b[0], b[1], b[2]);
    N_VDiv_Serial(a[1], a[0], a[3]);
    N_VDiv(b[1], b[0], b[3]);
    SAME();
    N_VAbs_Serial(a[0], a[1]);
    N_VAbs(b[0], b[1]);
    N_VInv_Serial(a[2], a[3]);
    N_VInv(b[2], b[3]);
    SAME();
    FILL();
    realtype r1[3] = {N_VWrmsNorm_Serial(a[0], a[1]), N_VMaxNorm_Serial(a[2]),
                      N_VWSqrSumLocal_Serial(a[3], a[0])};
    realtype r2[3] = {N_VWrmsNorm(b[0], b[1]), N_VMaxNorm(b[2]), N_VWSqrSumLocal(b[3], b[0])};
    bad += memcmp(r1, r2, sizeof r1) != 0;
    for (int nvec = 1; nvec <= NV; nvec++)
        for (int alias = 0; alias < 2; alias++) {
            realtype c[NV] = {coef[nvec % nc], -0.75, 2.5, 1.0};
            if (alias)
                c[0] = nvec == 3 ? 1.0 : c[0]; /* z = x[0] with c[0] = 1 */
            FILL();
            N_Vector za = alias ? a[0] : a[NV - 1], zb = alias ? b[0] : b[NV - 1];
            if (nvec < NV || alias) {
                N_VLinearCombination_Serial(nvec, c, a, za);
                N_VLinearCombination(nvec, c, b, zb);
                SAME();
            }
            FILL();
            int ny = nvec < NV ? nvec : NV - 1;
            N_Vector *ya = a + 1, *yb = b + 1;
            N_Vector za3[NV] = {a[1], a[2], a[3]}, zb3[NV] = {b[1], b[2], b[3]};
            N_VScaleAddMulti_Serial(ny, c, a[0], ya, alias ? ya : za3);
            N_VScaleAddMulti(ny, c, b[0], yb, alias ? yb : zb3);
            SAME();
        }
    /* error_weights against cvEwtSetSV's sequence of serial operations: |y|, rtol |y| +
     * atol, the inverse. */
    for (int r = 0; r < 2; r++) {
        FILL();
        N_VAbs_Serial(a[2], a[2]);
        N_VAddConst_Serial(a[2], 1e-3, a[2]); /* atol > 0 */
        realtype rtol = r == 0 ? 1e-7 : 0.3;
        N_VAbs_Serial(a[0], a[1]);
        N_VLinearSum_Serial(rtol, a[1], 1.0, a[2], a[1]);
        N_VInv_Serial(a[1], a[3]);
        struct gr_ode fake = {.n = n, .rtol = rtol, .atol = a[2]};
        bad += error_weights(a[0], b[3], &fake) != 0;
        bad += memcmp(NV_DATA_S(a[3]), NV_DATA_S(b[3]), n * sizeof(realtype)) != 0;
    }
#undef FILL
#undef SAME
out:
    for (int k = 0; k < NV; k++) {
        N_VDestroy(a[k]);
        N_VDestroy(b[k]);
    }
    SUNContext_Free(&ctx);
    return bad;
}

static int
rhs_thunk(realtype t, N_Vector y, N_Vector ydot, void *data)
{
    gr_ode *o = data;
    return o->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), o->user);
}

/* CVODE's error weights 1 / (rtol |y_i| + atol_i), computed at every step: the same
 * operations as its own cvEwtSetSV (an absolute value, rtol times it plus atol, the inverse,
 * each rounded alike, so the same weights to the bit) without its five calls into SUNDIALS'
 * unoptimised vector layer (2.2 % of a simulation's instructions). */
static int
error_weights(N_Vector y, N_Vector w, void *data)
{
    const gr_ode *o = data;
    const realtype *yd = NV_DATA_S(y), *ad = NV_DATA_S(o->atol);
    realtype *wd = NV_DATA_S(w);
    for (size_t i = 0; i < o->n; i++) {
        realtype d = o->rtol * fabs(yd[i]) + ad[i];
        if (!(d > 0.0))
            return -1; /* as CVODE: a weight must be positive */
        wd[i] = 1.0 / d;
    }
    return 0;
}

static int
root_thunk(realtype t, N_Vector y, realtype *g, void *data)
{
    gr_ode *o = data;
    return o->g(t, N_VGetArrayPointer(y), g, o->user);
}

static void
err_handler(int code, const char *module, const char *function, char *msg, void *data)
{
    gr_ode *o = data;
    (void)code;
    (void)module;
    snprintf(o->cvmsg, sizeof o->cvmsg, "%s: %s", function, msg);
}

/* CVODE's name of a return flag, copied: CVodeGetReturnFlagName() returns a string the
 * caller must free. */
static void
flag_name(int flag, char *out, size_t n)
{
    char *name = CVodeGetReturnFlagName(flag);
    snprintf(out, n, "%s", name ? name : "unknown flag");
    free(name);
}

/* A CVODE set-up call that failed: name it. */
static int
check(gr_ode *o, int flag, const char *fn)
{
    if (flag >= 0)
        return GR_OK;
    char name[64];
    flag_name(flag, name, sizeof name);
    return gr_error(GR_ESOLVER, "%s failed (%s%s%s): '%s'", fn, name, o->cvmsg[0] ? ", " : "",
                    o->cvmsg, fn);
}

/* Add CVODE's counters since the last (re)initialisation to `into`. */
static void
read_stats(const gr_ode *o, gr_ode_stats *into)
{
    long v = 0;
    *into = o->done;
    if (CVodeGetNumSteps(o->cv, &v) == CV_SUCCESS)
        into->steps += v;
    if (CVodeGetNumRhsEvals(o->cv, &v) == CV_SUCCESS)
        into->rhs_evals += v;
    if (CVodeGetNumLinRhsEvals(o->cv, &v) == CV_SUCCESS)
        into->rhs_evals += v;
    if (CVodeGetNumErrTestFails(o->cv, &v) == CV_SUCCESS)
        into->err_test_fails += v;
    if (CVodeGetNumNonlinSolvConvFails(o->cv, &v) == CV_SUCCESS)
        into->conv_fails += v;
    if (o->nroots && !o->own_roots && CVodeGetNumGEvals(o->cv, &v) == CV_SUCCESS)
        into->root_evals += v - o->nge_base;
    into->root_evals += o->own_root_evals + o->nge_kept;
}

static int
validate(size_t n, const gr_ode_cfg *cfg)
{
    if (n == 0)
        return gr_error(GR_EINVAL, "an ODE needs at least one state: '%zu'", n);
    if (!(cfg->rtol >= 1e-14 && cfg->rtol <= 1e-2))
        return gr_error(GR_EINVAL, "relative tolerance out of range [1e-14, 1e-2]: '%g'",
                        cfg->rtol);
    if (!cfg->atol_vec && !(cfg->atol > 0.0 && isfinite(cfg->atol)))
        return gr_error(GR_EINVAL, "absolute tolerance must be positive: '%g'", cfg->atol);
    for (size_t i = 0; cfg->atol_vec && i < n; i++)
        if (!(cfg->atol_vec[i] > 0.0 && isfinite(cfg->atol_vec[i])))
            return gr_error(GR_EINVAL, "absolute tolerance of state %zu must be positive: '%g'", i,
                            cfg->atol_vec[i]);
    if (cfg->max_steps < 0 || cfg->max_step < 0.0 || cfg->init_step < 0.0)
        return gr_error(GR_EINVAL, "step limits must not be negative: '%ld'", cfg->max_steps);
    return GR_OK;
}

gr_ode *
gr_ode_create(size_t n, gr_ode_rhs_fn f, void *user, const gr_ode_cfg *cfg, double t0,
              const double *y0)
{
    if (validate(n, cfg) != GR_OK)
        return NULL;
    gr_ode *o = calloc(1, sizeof *o);
    if (!o) {
        gr_error(GR_ENOMEM, "out of memory for an ODE of %zu states: '%s'", n, "ode");
        return NULL;
    }
    o->n = n;
    o->f = f;
    o->user = user;
    o->time_name = cfg->time_name;
    o->rtol = cfg->rtol;
    o->t = t0;
    int rc = GR_ESOLVER;
    if (SUNContext_Create(NULL, &o->ctx) != 0) {
        gr_error(GR_ESOLVER, "SUNContext_Create failed: '%s'", "SUNContext_Create");
        free(o);
        return NULL;
    }
    if (!(o->y = N_VNew_Serial((sunindextype)n, o->ctx))
        || !(o->atol = N_VNew_Serial((sunindextype)n, o->ctx))
        || !(o->dky = N_VNew_Serial((sunindextype)n, o->ctx))) {
        gr_error(GR_ENOMEM, "N_VNew_Serial failed for %zu states: '%s'", n, "N_VNew_Serial");
        goto fail;
    }
    use_fast_ops(o->y);
    use_fast_ops(o->atol);
    use_fast_ops(o->dky); /* CVodeGetDky combines into it with its operations */
    memcpy(N_VGetArrayPointer(o->y), y0, n * sizeof *y0);
    for (size_t i = 0; i < n; i++)
        NV_Ith_S(o->atol, i) = cfg->atol_vec ? cfg->atol_vec[i] : cfg->atol;
    if (!(o->cv = CVodeCreate(cfg->method == GR_ODE_ADAMS ? CV_ADAMS : CV_BDF, o->ctx))) {
        gr_error(GR_ESOLVER, "CVodeCreate failed: '%s'", "CVodeCreate");
        goto fail;
    }
    if (check(o, CVodeSetErrHandlerFn(o->cv, err_handler, o), "CVodeSetErrHandlerFn")
        || check(o, CVodeInit(o->cv, rhs_thunk, t0, o->y), "CVodeInit")
        || check(o, CVodeSetUserData(o->cv, o), "CVodeSetUserData")
        || check(o, CVodeSVtolerances(o->cv, cfg->rtol, o->atol), "CVodeSVtolerances")
        || check(o, CVodeWFtolerances(o->cv, error_weights), "CVodeWFtolerances")
        || check(
            o,
            CVodeSetMaxNumSteps(o->cv, cfg->max_steps ? cfg->max_steps : GR_ODE_DEFAULT_MAX_STEPS),
            "CVodeSetMaxNumSteps"))
        goto fail;
    if (cfg->max_step > 0.0 && check(o, CVodeSetMaxStep(o->cv, cfg->max_step), "CVodeSetMaxStep"))
        goto fail;
    if (cfg->init_step > 0.0
        && check(o, CVodeSetInitStep(o->cv, cfg->init_step), "CVodeSetInitStep"))
        goto fail;
    if (cfg->fixed_point) {
        if (cfg->method != GR_ODE_ADAMS) {
            gr_error(GR_EINVAL, "fixed-point iteration is for the Adams method only: '%s'",
                     "fixed_point");
            goto fail;
        }
        if (!(o->nls = SUNNonlinSol_FixedPoint(o->y, 0, o->ctx))) {
            gr_error(GR_ENOMEM, "fixed-point solver set-up failed: '%s'",
                     "SUNNonlinSol_FixedPoint");
            goto fail;
        }
        if (check(o, CVodeSetNonlinearSolver(o->cv, o->nls), "CVodeSetNonlinearSolver"))
            goto fail;
        return o;
    }
    if (!(o->a = SUNDenseMatrix((sunindextype)n, (sunindextype)n, o->ctx))
        || !(o->ls = SUNLinSol_Dense(o->y, o->a, o->ctx))) {
        gr_error(GR_ENOMEM, "dense linear solver set-up failed for %zu states: '%s'", n,
                 "SUNLinSol_Dense");
        goto fail;
    }
    if (check(o, CVodeSetLinearSolver(o->cv, o->ls, o->a), "CVodeSetLinearSolver"))
        goto fail;
    return o;
fail:
    (void)rc;
    gr_ode_destroy(o);
    return NULL;
}

int
gr_ode_set_roots(gr_ode *o, size_t nroots, gr_ode_root_fn g)
{
    free(o->roots);
    free(o->g_lo);
    free(o->g_active);
    o->roots = NULL;
    o->g_lo = o->g_hi = o->g_mid = NULL;
    o->g_active = NULL;
    o->nroots = 0;
    o->g = NULL;
    o->own_roots = o->g_lo_valid = false;
    if (nroots && !g)
        return gr_error(GR_EINVAL, "root functions missing for %zu roots: '%s'", nroots, "roots");
    if (nroots) {
        o->roots = calloc(nroots, sizeof *o->roots);
        o->g_lo = calloc(3 * nroots, sizeof *o->g_lo);
        o->g_active = calloc(nroots, sizeof *o->g_active);
        if (!o->roots || !o->g_lo || !o->g_active)
            return gr_error(GR_ENOMEM, "out of memory for %zu roots: '%s'", nroots, "roots");
        o->g_hi = o->g_lo + nroots;
        o->g_mid = o->g_hi + nroots;
    }
    o->nroots = nroots;
    o->g = g;
    long v = 0;
    o->nge_base = CVodeGetNumGEvals(o->cv, &v) == CV_SUCCESS ? v : 0;
    int rc =
        check(o, CVodeRootInit(o->cv, (int)nroots, nroots ? root_thunk : NULL), "CVodeRootInit");
    /* A root function that starts at exactly zero is normal here (a contact at rest). */
    if (rc == GR_OK && nroots)
        rc = check(o, CVodeSetNoInactiveRootWarn(o->cv), "CVodeSetNoInactiveRootWarn");
    return rc;
}

int
gr_ode_reinit(gr_ode *o, double t, const double *y)
{
    read_stats(o, &o->done);
    o->own_root_evals = o->nge_kept = 0; /* now in o->done */
    o->done.reinits++;
    o->restart_due = false;
    o->g_lo_valid = false;
    if (y != N_VGetArrayPointer(o->y)) /* gr_ode_step restarts from the state it holds */
        memcpy(N_VGetArrayPointer(o->y), y, o->n * sizeof *y);
    o->t = t;
    int rc = check(o, CVodeReInit(o->cv, t, o->y), "CVodeReInit");
    long v = 0;
    if (o->nroots && CVodeGetNumGEvals(o->cv, &v) == CV_SUCCESS)
        o->nge_base = v;
    return rc;
}

/* ---- roots watched by gr_ode_step itself ----
 *
 * CVODE looks for roots after every step, in code that Debian builds without optimisation:
 * 8.6 % of the instructions of a `simulate` run went to it (cvRcheck3 and cvRootfind with 10
 * root functions), for a record in which no root is ever crossed. gr_ode_step therefore
 * switches CVODE's rootfinding off and does the same work compiled here: g at the end of
 * each step against g at its start, and only where a watched component changed sign (or
 * reached 0), the earliest crossing located on the step's interpolant (CVodeGetDky) by the
 * Illinois variant of the secant method, to CVODE's tolerance 100 u (|t| + |h|). As with
 * CVODE, the step then ends at the right end of the final bracket, where the sign has
 * changed, so that the restart there does not find the same root again. The steps are the
 * ones CVODE takes either way (rootfinding never changes them); gr_ode_advance() hands the
 * roots back to CVODE. */

static int
eval_roots(gr_ode *o, double t, double *y, double *g)
{
    o->own_root_evals++;
    return o->g(t, y, g, o->user) == 0
               ? GR_OK
               : gr_error(GR_ESOLVER, "a root function failed at %s = %.9g: '%s'",
                          o->time_name ? o->time_name : "t", t, "roots");
}

/* CVODE's rootfinding on (for gr_ode_advance) or off (gr_ode_step watches the roots). */
static int
cvode_watches_roots(gr_ode *o, bool on)
{
    if (!o->nroots || on == !o->own_roots)
        return GR_OK;
    int rc;
    long v = 0;
    if (on) {
        /* CVODE initialises its root values only at its first step: restart (at order 1)
         * from where gr_ode_step left off. Not needed by simulate, which steps last. */
        o->own_roots = false;
        rc = check(o, CVodeRootInit(o->cv, (int)o->nroots, root_thunk), "CVodeRootInit");
        if (rc == GR_OK)
            rc = check(o, CVodeSetNoInactiveRootWarn(o->cv), "CVodeSetNoInactiveRootWarn");
        if (rc == GR_OK && CVodeGetNumGEvals(o->cv, &v) == CV_SUCCESS)
            o->nge_base = v;
        if (rc == GR_OK)
            rc = gr_ode_reinit(o, o->t, N_VGetArrayPointer(o->y));
    } else {
        if (CVodeGetNumGEvals(o->cv, &v) == CV_SUCCESS)
            o->nge_kept += v - o->nge_base;
        rc = check(o, CVodeRootInit(o->cv, 0, NULL), "CVodeRootInit");
        o->own_roots = true;
        o->g_lo_valid = false;
    }
    return rc;
}

/* Does a watched component change sign from g_lo to g (or reach 0)? */
static bool
any_crossing(const gr_ode *o, const double *g)
{
    for (size_t i = 0; i < o->nroots; i++)
        if (o->g_active[i] && (g[i] == 0.0 || (g[i] < 0.0) != (o->g_lo[i] < 0.0)))
            return true;
    return false;
}

/* After a step from t_lo to *t (the state in o->y): look for a root in (t_lo, *t]. With
 * one, *t becomes its time, o->y the interpolated state there, *flag CV_ROOT_RETURN and
 * o->roots its directions. */
static int
watch_roots(gr_ode *o, double t_lo, realtype *t, int *flag)
{
    size_t n = o->nroots;
    double tb = *t;
    int rc = eval_roots(o, tb, N_VGetArrayPointer(o->y), o->g_hi);
    if (rc != GR_OK)
        return rc;
    if (!any_crossing(o, o->g_hi)) {
        for (size_t i = 0; i < n; i++) {
            o->g_active[i] = o->g_active[i] || o->g_hi[i] != 0.0;
            o->g_lo[i] = o->g_hi[i];
            o->roots[i] = 0;
        }
        return GR_OK;
    }
    /* Bracket [ta, tb]: no sign change from g_lo at ta, one at tb. ga/gb: the values at
     * the bracket's ends (g_lo is kept as the reference side). */
    realtype h = 0.0;
    (void)CVodeGetLastStep(o->cv, &h);
    const double ttol = (fabs(tb) + fabs(h)) * 100.0 * 2.220446049250313e-16;
    double ta = t_lo, *gb = o->g_hi, *gm = o->g_mid;
    double ga_scale = 1.0, gb_scale = 1.0;
    int last_side = 0;
    double *ga = malloc(n * sizeof *ga);
    if (!ga)
        return gr_error(GR_ENOMEM, "out of memory for %zu roots: '%s'", n, "roots");
    memcpy(ga, o->g_lo, n * sizeof *ga);
    double *ym = N_VGetArrayPointer(o->dky);
    for (int it = 0; tb - ta > ttol && it < 200; it++) {
        /* The earliest secant estimate over the components that cross in the bracket
         * (Illinois: the end kept twice in a row has its values halved in the estimate). */
        double tm = tb;
        for (size_t i = 0; i < n; i++) {
            if (!o->g_active[i] || !(gb[i] == 0.0 || (gb[i] < 0.0) != (ga[i] < 0.0)))
                continue;
            double fa = ga_scale * ga[i], fb = gb_scale * gb[i];
            double ti = fb == fa ? tb : tb - fb * (tb - ta) / (fb - fa);
            tm = fmin(tm, ti);
        }
        if (it % 4 == 3) /* every fourth try a bisection, whatever the estimates */
            tm = 0.5 * (ta + tb);
        tm = fmin(fmax(tm, ta + 0.5 * ttol), tb - 0.5 * ttol);
        int fl = CVodeGetDky(o->cv, tm, 0, o->dky);
        if (fl < 0 || (rc = eval_roots(o, tm, ym, gm)) != GR_OK) {
            free(ga);
            return rc != GR_OK ? rc
                               : gr_error(GR_ESOLVER, "root search outside the last step: '%s'",
                                          "CVodeGetDky");
        }
        if (any_crossing(o, gm)) { /* the crossing is in [ta, tm] */
            tb = tm;
            memcpy(gb, gm, n * sizeof *gb);
            gb_scale = 1.0;
            ga_scale = last_side == 1 ? 0.5 * ga_scale : 1.0;
            last_side = 1;
        } else {
            ta = tm;
            memcpy(ga, gm, n * sizeof *ga);
            ga_scale = 1.0;
            gb_scale = last_side == -1 ? 0.5 * gb_scale : 1.0;
            last_side = -1;
        }
    }
    free(ga);
    for (size_t i = 0; i < n; i++)
        o->roots[i] = o->g_active[i] && (gb[i] == 0.0 || (gb[i] < 0.0) != (o->g_lo[i] < 0.0))
                          ? (o->g_lo[i] < 0.0 ? 1 : -1)
                          : 0;
    if (tb != *t) { /* the state at the root, from the step's interpolant */
        int fl = CVodeGetDky(o->cv, tb, 0, o->y);
        if (fl < 0)
            return gr_error(GR_ESOLVER, "the state at the root is outside the last step: '%s'",
                            "CVodeGetDky");
    }
    *t = tb;
    *flag = CV_ROOT_RETURN;
    return GR_OK;
}

int
gr_ode_advance(gr_ode *o, double tout, double *t, double *y, bool *root)
{
    return gr_ode_advance_to(o, tout, tout, t, y, root);
}

int
gr_ode_advance_to(gr_ode *o, double tout, double tstop, double *t, double *y, bool *root)
{
    if (root)
        *root = false;
    if (!(tout > o->t) || !(tstop >= tout))
        return gr_error(GR_EINVAL,
                        "output time %.17g s is not after the current time %.17g s, "
                        "or the stop time %.17g s is before it: '%s'",
                        tout, o->t, tstop, "gr_ode_advance");
    /* An output time within rounding of the current one (a break computed as k T + s T
     * that lands on a sample t0 + k T) is the current time: CVODE refuses to start a step
     * that short (CV_TOO_CLOSE), and the state there is the state here to rounding. */
    if (tout - o->t <= 1e-14 * fmax(1.0, fabs(tout))) {
        memcpy(y, N_VGetArrayPointer(o->y), o->n * sizeof *y);
        *t = o->t = tout;
        return GR_OK;
    }
    int rc = cvode_watches_roots(o, true);
    if (rc == GR_OK)
        rc = check(o, CVodeSetStopTime(o->cv, tstop), "CVodeSetStopTime");
    if (rc != GR_OK)
        return rc;
    realtype tret = o->t;
    o->cvmsg[0] = '\0';
    int flag = CVode(o->cv, tout, o->y, &tret, CV_NORMAL);
    memcpy(y, N_VGetArrayPointer(o->y), o->n * sizeof *y);
    *t = tret;
    if (flag < 0) {
        o->t = tret;
        char name[64];
        flag_name(flag, name, sizeof name);
        return gr_error(GR_ESOLVER, "integration failed at %s = %.9g%s (%s%s%s): '%s'",
                        o->time_name ? o->time_name : "t", tret, o->time_name ? "" : " s", name,
                        o->cvmsg[0] ? ": " : "", o->cvmsg, "CVode");
    }
    if (flag == CV_ROOT_RETURN) {
        rc = check(o, CVodeGetRootInfo(o->cv, o->roots), "CVodeGetRootInfo");
        if (rc != GR_OK)
            return rc;
        o->done.roots_found++;
        if (root)
            *root = true;
        /* Restart at order 1 from the root: the vector field has just changed. */
        rc = gr_ode_reinit(o, tret, y);
        if (rc != GR_OK)
            return rc;
    } else {
        for (size_t i = 0; i < o->nroots; i++)
            o->roots[i] = 0;
    }
    o->t = tret;
    return GR_OK;
}

int
gr_ode_step(gr_ode *o, double tstop, double *t, double *y, bool *root)
{
    if (root)
        *root = false;
    if (o->restart_due) {
        o->restart_due = false;
        int rc = gr_ode_reinit(o, o->t, N_VGetArrayPointer(o->y));
        if (rc != GR_OK)
            return rc;
    }
    if (!(tstop > o->t))
        return gr_error(GR_EINVAL,
                        "stop time %.17g s is not after the current time %.17g s: "
                        "'%s'",
                        tstop, o->t, "gr_ode_step");
    int rc = cvode_watches_roots(o, false);
    if (rc == GR_OK)
        rc = check(o, CVodeSetStopTime(o->cv, tstop), "CVodeSetStopTime");
    if (rc != GR_OK)
        return rc;
    if (o->nroots && !o->g_lo_valid) { /* the roots at the start: after a (re)start */
        if ((rc = eval_roots(o, o->t, N_VGetArrayPointer(o->y), o->g_lo)) != GR_OK)
            return rc;
        for (size_t i = 0; i < o->nroots; i++)
            o->g_active[i] = o->g_lo[i] != 0.0;
        o->g_lo_valid = true;
    }
    realtype tret = o->t, t_lo = o->t;
    o->cvmsg[0] = '\0';
    /* CVODE takes its step towards a target beyond the stop time, which bounds it. */
    int flag = CVode(o->cv, tstop, o->y, &tret, CV_ONE_STEP);
    if (flag >= 0 && o->nroots)
        rc = watch_roots(o, t_lo, &tret, &flag);
    memcpy(y, N_VGetArrayPointer(o->y), o->n * sizeof *y);
    *t = tret;
    o->t = tret;
    if (rc != GR_OK)
        return rc;
    if (flag < 0) {
        char name[64];
        flag_name(flag, name, sizeof name);
        return gr_error(GR_ESOLVER, "integration failed at %s = %.9g%s (%s%s%s): '%s'",
                        o->time_name ? o->time_name : "t", tret, o->time_name ? "" : " s", name,
                        o->cvmsg[0] ? ": " : "", o->cvmsg, "CVode");
    }
    if (flag == CV_ROOT_RETURN && o->own_roots) { /* watch_roots filled o->roots */
        o->done.roots_found++;
        o->restart_due = true;
        if (root)
            *root = true;
    } else if (flag == CV_ROOT_RETURN) {
        rc = check(o, CVodeGetRootInfo(o->cv, o->roots), "CVodeGetRootInfo");
        if (rc != GR_OK)
            return rc;
        o->done.roots_found++;
        o->restart_due = true;
        if (root)
            *root = true;
    } else {
        for (size_t i = 0; i < o->nroots; i++)
            o->roots[i] = 0;
    }
    return GR_OK;
}

int
gr_ode_state_at(gr_ode *o, double t, double *y)
{
    int flag = CVodeGetDky(o->cv, t, 0, o->dky);
    memcpy(y, N_VGetArrayPointer(o->dky), o->n * sizeof *y);
    if (flag < 0) {
        char name[64];
        flag_name(flag, name, sizeof name);
        return gr_error(GR_ESOLVER,
                        "the state at %s = %.17g is outside the last step (%s): "
                        "'%s'",
                        o->time_name ? o->time_name : "t", t, name, "CVodeGetDky");
    }
    return GR_OK;
}

const int *
gr_ode_roots_found(const gr_ode *o)
{
    return o->roots;
}

double
gr_ode_time(const gr_ode *o)
{
    return o->t;
}

void
gr_ode_get_stats(const gr_ode *o, gr_ode_stats *out)
{
    read_stats(o, out);
}

void
gr_ode_destroy(gr_ode *o)
{
    if (!o)
        return;
    SUNNonlinSolFree(o->nls);
    SUNLinSolFree(o->ls);
    SUNMatDestroy(o->a);
    N_VDestroy(o->dky);
    N_VDestroy(o->atol);
    N_VDestroy(o->y);
    CVodeFree(&o->cv);
    SUNContext_Free(&o->ctx);
    free(o->roots);
    free(o->g_lo);
    free(o->g_active);
    free(o);
}
