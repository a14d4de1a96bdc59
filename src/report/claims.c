/* src/report/claims.c: claims files and their verdicts over a report's summary.json.
 *
 * The summary is read back as JSON (json.h), so that the claims check the very numbers the
 * report shows and nothing else: summary.setups[] each with design, condition and, per
 * source, channels[] of {location, direction, band_rms_m_s2, harmonics[] {order,
 * amp_peak_m_s2}, share_1x_2x}; a summary of the release before has band_rms and amp_peak
 * instead, which are read when the _m_s2 keys are absent.
 */
#include "gearrig/claims.h"

#include "gearrig/config.h"
#include "gearrig/error.h"
#include "gearrig/path.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#define REQ GR_KEY_REQUIRED

static const gr_key_spec schema[] = {
    {"claims", "summary", GR_KEY_TEXT, REQ, 0, 0, NULL,
     "the report's summary.json, relative to this file"},
    {"claims", "gmbp", GR_KEY_TEXT, REQ, 0, 0, NULL, "name of the GMBP design ([pair] name)"},
    {"claims", "osg", GR_KEY_TEXT, REQ, 0, 0, NULL, "name of the OSG design ([pair] name)"},
    {"claim.*", "statement", GR_KEY_TEXT, REQ, 0, 0, NULL, "the paper's words"},
    {"claim.*", "where", GR_KEY_TEXT, REQ, 0, 0, NULL, "where the paper says it"},
    {"claim.*", "metric", GR_KEY_CHOICE, REQ, 0, 0,
     "gmbp_rms_below_osg|osg_1x_dominates|gmbp_2x_dominates|mesh_lines_share|"
     "gmbp_chaos_narrower", "what is measured (claims.h)"},
    {"claim.*", "location", GR_KEY_TEXT, 0, 0, 0, NULL,
     "the channel's location (every metric but gmbp_chaos_narrower)"},
    {"claim.*", "direction", GR_KEY_CHOICE, 0, 0, 0, "x|y|z", "the channel's direction"},
    {"claim.*", "threshold", GR_KEY_REAL, 0, 0, 1, NULL,
     "mesh_lines_share: the least share of the band's energy in 1x and 2x"},
    {"claim.*", "expect_simulation", GR_KEY_CHOICE, 0, 0, 0, "holds|fails",
     "the verdict expected on the simulation (absent: not checked there)"},
    {"claim.*", "expect_test", GR_KEY_CHOICE, 0, 0, 0, "holds|fails",
     "the verdict expected on the test recordings (absent: not checked there)"},
    {"claim.*", "note", GR_KEY_TEXT, REQ, 0, 0, NULL, "why the expectation is what it is"},
};

static const char *const metric_names[] = {"gmbp_rms_below_osg", "osg_1x_dominates",
                                           "gmbp_2x_dominates", "mesh_lines_share",
                                           "gmbp_chaos_narrower"};

const char *
gr_claim_source_name(int s)
{
    return s == GR_SOURCE_SIMULATION ? "simulation" : "test";
}

const char *
gr_claim_verdict_name(int v)
{
    return v == 1 ? "holds" : v == 0 ? "fails" : "missing";
}

static void
copy_text(const gr_config *c, const char *sec, const char *key, char *out, size_t n)
{
    const char *t = "";
    if (gr_config_has(c, sec, key))
        gr_config_text(c, sec, key, &t);
    snprintf(out, n, "%s", t);
}

int
gr_claims_load(const char *path, gr_claims *out)
{
    memset(out, 0, sizeof *out);
    gr_config *c = gr_config_load(path, schema, sizeof schema / sizeof schema[0]);
    if (!c)
        return GR_EFORMAT;
    char rel[200];
    copy_text(c, "claims", "summary", rel, sizeof rel);
    int rc = gr_path_beside(path, rel, out->summary, sizeof out->summary);
    copy_text(c, "claims", "gmbp", out->gmbp, sizeof out->gmbp);
    copy_text(c, "claims", "osg", out->osg, sizeof out->osg);
    const char *names[GR_MAX_CLAIMS];
    size_t n = gr_config_family(c, "claim.*", names, GR_MAX_CLAIMS);
    if (rc == GR_OK && n > GR_MAX_CLAIMS)
        rc = gr_error(GR_EINVAL, "%s: more than %d claims: '%s'", path, GR_MAX_CLAIMS, "claim");
    /* A file that checks nothing would pass CI with "0 verdicts": refuse it. */
    if (rc == GR_OK && n == 0)
        rc = gr_error(GR_EINVAL, "%s:%d: a claims file needs at least one [claim.N]: '%s'",
                      path, gr_config_line(c, "claims", "summary"), "[claims]");
    for (size_t i = 0; i < n && rc == GR_OK; i++) {
        gr_claim *k = &out->claim[i];
        snprintf(k->id, sizeof k->id, "%s", names[i] + strlen("claim."));
        copy_text(c, names[i], "statement", k->statement, sizeof k->statement);
        copy_text(c, names[i], "where", k->where, sizeof k->where);
        copy_text(c, names[i], "location", k->location, sizeof k->location);
        copy_text(c, names[i], "note", k->note, sizeof k->note);
        int m, d = 0;
        gr_config_choice(c, names[i], "metric", &m);
        snprintf(k->metric, sizeof k->metric, "%s", metric_names[m]);
        bool channel =
            gr_config_has(c, names[i], "location") && gr_config_has(c, names[i], "direction");
        if (m != 4 && !channel)
            rc = gr_error(GR_EINVAL, "%s:%d: %s needs location and direction: '[%s]'", path,
                          gr_config_line(c, names[i], "metric"), metric_names[m], names[i]);
        if (channel)
            gr_config_choice(c, names[i], "direction", &d);
        snprintf(k->direction, sizeof k->direction, "%c", "xyz"[d]);
        k->threshold = NAN;
        if (gr_config_has(c, names[i], "threshold"))
            gr_config_real(c, names[i], "threshold", &k->threshold);
        if (rc == GR_OK && m == 3 && isnan(k->threshold))
            rc = gr_error(GR_EINVAL, "%s:%d: mesh_lines_share needs a threshold: '[%s]'", path,
                          gr_config_line(c, names[i], "metric"), names[i]);
        const char *ek[GR_NSOURCES] = {"expect_simulation", "expect_test"};
        for (int s = 0; s < GR_NSOURCES; s++) {
            k->expect[s] = -1;
            int e;
            if (gr_config_has(c, names[i], ek[s]) && gr_config_choice(c, names[i], ek[s], &e) == 0)
                k->expect[s] = e == 0 ? 1 : 0;
        }
        /* A claim without an expectation yields no verdict, so it would pass unchecked; a
         * sweep metric has no test data to be judged on, so expect_test could only read
         * "missing" at the end: both are refused here, where the line is known. */
        if (rc == GR_OK && k->expect[GR_SOURCE_SIMULATION] < 0 && k->expect[GR_SOURCE_TEST] < 0)
            rc = gr_error(GR_EINVAL, "%s:%d: a claim needs expect_simulation or expect_test: "
                          "'[%s]'", path, gr_config_line(c, names[i], "metric"), names[i]);
        if (rc == GR_OK && m == 4 && k->expect[GR_SOURCE_TEST] >= 0)
            rc = gr_error(GR_EINVAL, "%s:%d: %s is judged on the simulation only: '%s'", path,
                          gr_config_line(c, names[i], "expect_test"), metric_names[m],
                          "expect_test");
    }
    out->n = n > GR_MAX_CLAIMS ? GR_MAX_CLAIMS : n;
    gr_config_free(c);
    return rc;
}

/* The channel object of design/condition/source, or NULL. */
static const gr_json *
find_channel(const gr_json *summary, const char *design, const char *condition, int source,
             const char *location, const char *direction)
{
    const gr_json *setups = gr_json_get(summary, "setups");
    for (size_t i = 0; i < gr_json_size(setups); i++) {
        const gr_json *s = gr_json_at(setups, i);
        const char *d = gr_json_string(gr_json_get(s, "design"));
        const char *c = gr_json_string(gr_json_get(s, "condition"));
        if (!d || !c || strcmp(d, design) || strcmp(c, condition))
            continue;
        const gr_json *chs = gr_json_get(gr_json_get(s, gr_claim_source_name(source)), "channels");
        for (size_t k = 0; k < gr_json_size(chs); k++) {
            const gr_json *ch = gr_json_at(chs, k);
            const char *loc = gr_json_string(gr_json_get(ch, "location"));
            const char *dir = gr_json_string(gr_json_get(ch, "direction"));
            if (loc && dir && !strcmp(loc, location) && !strcmp(dir, direction))
                return ch;
        }
    }
    return NULL;
}

/* An acceleration of the summary in m/s^2 under key_m_s2, or, from a summary written before
 * the keys carried their unit, under its old key (one release; README, "JSON keys"). */
static bool
accel(const gr_json *o, const char *key_m_s2, const char *old_key, double *v)
{
    const gr_json *j = gr_json_get(o, key_m_s2);
    return gr_json_number(j ? j : gr_json_get(o, old_key), v);
}

static bool
harmonic(const gr_json *ch, int order, double *amp)
{
    const gr_json *hs = gr_json_get(ch, "harmonics");
    for (size_t i = 0; i < gr_json_size(hs); i++) {
        double o;
        if (gr_json_number(gr_json_get(gr_json_at(hs, i), "order"), &o) && (int)o == order)
            return accel(gr_json_at(hs, i), "amp_peak_m_s2", "amp_peak", amp);
    }
    return false;
}

/* The conditions of the summary, in order of first appearance. */
static size_t
conditions(const gr_json *summary, const char *out[], size_t max)
{
    size_t n = 0;
    const gr_json *setups = gr_json_get(summary, "setups");
    for (size_t i = 0; i < gr_json_size(setups); i++) {
        const char *c = gr_json_string(gr_json_get(gr_json_at(setups, i), "condition"));
        bool seen = false;
        for (size_t k = 0; c && k < n; k++)
            seen = seen || strcmp(out[k], c) == 0;
        if (c && !seen && n < max)
            out[n++] = c;
    }
    return n;
}

static void
add_value(gr_claim_result *r, const char *name, double v)
{
    if (r->nvalues < 4) {
        snprintf(r->value_names[r->nvalues], sizeof r->value_names[0], "%s", name);
        r->values[r->nvalues++] = v;
    }
}

static int
judge(const gr_claims *c, const gr_claim *k, const gr_json *summary, const char *cond, int src,
      gr_claim_result *r)
{
    const gr_json *g = find_channel(summary, c->gmbp, cond, src, k->location, k->direction);
    const gr_json *o = find_channel(summary, c->osg, cond, src, k->location, k->direction);
    double a, b, a2, b2;
    if (strcmp(k->metric, "gmbp_rms_below_osg") == 0) {
        if (!g || !o || !accel(g, "band_rms_m_s2", "band_rms", &a)
            || !accel(o, "band_rms_m_s2", "band_rms", &b))
            return -1;
        add_value(r, "gmbp_band_rms", a);
        add_value(r, "osg_band_rms", b);
        return a < b;
    }
    if (strcmp(k->metric, "osg_1x_dominates") == 0 || strcmp(k->metric, "gmbp_2x_dominates") == 0) {
        bool osg = k->metric[0] == 'o';
        const gr_json *ch = osg ? o : g;
        if (!ch || !harmonic(ch, 1, &a) || !harmonic(ch, 2, &b))
            return -1;
        add_value(r, "amp_1x", a);
        add_value(r, "amp_2x", b);
        return osg ? a > b : b > a;
    }
    /* mesh_lines_share */
    if (!g || !o || !gr_json_number(gr_json_get(g, "share_1x_2x"), &a2)
        || !gr_json_number(gr_json_get(o, "share_1x_2x"), &b2))
        return -1;
    add_value(r, "gmbp_share_1x_2x", a2);
    add_value(r, "osg_share_1x_2x", b2);
    add_value(r, "threshold", k->threshold);
    return a2 >= k->threshold && b2 >= k->threshold;
}

/* gmbp_chaos_narrower: one result per sweep of the summary, on the simulation. */
static size_t
judge_sweeps(const gr_claims *c, const gr_claim *k, const gr_json *summary, int src,
             gr_claim_result *out, size_t max)
{
    const gr_json *sw = gr_json_get(summary, "sweeps");
    size_t n = 0;
    for (size_t i = 0; i < gr_json_size(sw) && n < max; i++) {
        const gr_json *s = gr_json_at(sw, i);
        gr_claim_result *r = &out[n++];
        memset(r, 0, sizeof *r);
        r->claim = k;
        r->source = src;
        r->expect = k->expect[src];
        const char *label = gr_json_string(gr_json_get(s, "label"));
        snprintf(r->setup, sizeof r->setup, "%.31s", label ? label : "sweep");
        double wg = NAN, wo = NAN;
        const gr_json *ds = gr_json_get(s, "designs");
        for (size_t j = 0; j < gr_json_size(ds); j++) {
            const gr_json *d = gr_json_at(ds, j);
            const char *name = gr_json_string(gr_json_get(d, "design"));
            double w;
            if (!name || !gr_json_number(gr_json_get(d, "chaotic_width"), &w))
                continue;
            if (!strcmp(name, c->gmbp))
                wg = w;
            else if (!strcmp(name, c->osg))
                wo = w;
        }
        add_value(r, "gmbp_chaotic_width", wg);
        add_value(r, "osg_chaotic_width", wo);
        r->verdict = isnan(wg) || isnan(wo) || src != GR_SOURCE_SIMULATION ? -1 : wg < wo;
    }
    return n;
}

size_t
gr_claims_evaluate(const gr_claims *c, const gr_json *summary, gr_claim_result *out, size_t max)
{
    const char *conds[16];
    size_t nc = conditions(summary, conds, 16), n = 0;
    for (size_t i = 0; i < c->n; i++) {
        const gr_claim *k = &c->claim[i];
        for (int s = 0; s < GR_NSOURCES; s++) {
            if (k->expect[s] < 0)
                continue;
            bool any = false;
            /* A sweep metric is judged per sweep, the others per condition. */
            bool per_sweep = strcmp(k->metric, "gmbp_chaos_narrower") == 0;
            if (per_sweep) {
                size_t got = judge_sweeps(c, k, summary, s, out + n, max - n);
                n += got;
                any = got > 0;
            }
            for (size_t j = 0; !per_sweep && j < nc && n < max; j++) {
                gr_claim_result *r = &out[n];
                memset(r, 0, sizeof *r);
                r->claim = k;
                r->source = s;
                r->expect = k->expect[s];
                snprintf(r->setup, sizeof r->setup, "condition %s", conds[j]);
                r->verdict = judge(c, k, summary, conds[j], s, r);
                n++;
                any = true;
            }
            if (!any && n < max) { /* nothing to judge it on at all */
                memset(&out[n], 0, sizeof out[n]);
                out[n].claim = k;
                out[n].source = s;
                out[n].expect = k->expect[s];
                out[n].verdict = -1;
                snprintf(out[n].setup, sizeof out[n].setup, "none");
                n++;
            }
        }
    }
    return n;
}

void
gr_claims_json(gr_json *arr, const gr_claim_result *r, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        gr_json *o = gr_json_add_object(arr, NULL);
        gr_json_add_string(o, "id", r[i].claim->id);
        gr_json_add_string(o, "statement", r[i].claim->statement);
        gr_json_add_string(o, "where", r[i].claim->where);
        gr_json_add_string(o, "metric", r[i].claim->metric);
        gr_json_add_string(o, "source", gr_claim_source_name(r[i].source));
        gr_json_add_string(o, "setup", r[i].setup);
        gr_json *v = gr_json_add_object(o, "values");
        for (size_t k = 0; k < r[i].nvalues; k++)
            gr_json_add_number(v, r[i].value_names[k], r[i].values[k]);
        gr_json_add_string(o, "verdict", gr_claim_verdict_name(r[i].verdict));
        gr_json_add_string(o, "expect", gr_claim_verdict_name(r[i].expect));
        gr_json_add_string(o, "note", r[i].claim->note);
    }
}
