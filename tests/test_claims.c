/* tests/test_claims.c: claims files that would check nothing are refused at load.
 *
 * A claims file with no claim, a claim with no expectation, and a sweep metric expected on
 * the test recordings (which have no sweeps) would each end in "0 verdicts" or a late
 * "missing": gr_claims_load() refuses them naming the file and the line, and
 * `gearrig claims` exits 1. The shipped configs/claims.ini still loads.
 */
#include "testutil.h"

#include "gearrig/claims.h"
#include "gearrig/error.h"
#include "gearrig/json.h"

#define HEAD "[claims]\nsummary = s.json\ngmbp = GMBP\nosg = OSG\n"

/* Load text as a claims file in dir; the status, with gr_errmsg() for the message. */
static int
load_text(const char *dir, const char *text, gr_claims *c)
{
    tu_write(tu_path(dir, "c.ini"), text);
    return gr_claims_load(tu_path(dir, "c.ini"), c);
}

static void
test_a_claims_file_without_claims_is_refused(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    gr_claims *c = calloc(1, sizeof *c);
    assert_int_equal(load_text(dir, HEAD, c), GR_EINVAL);
    tu_assert_contains(gr_errmsg(), "c.ini:2: a claims file needs at least one [claim.N]");
    /* and the program: exit 1 before any summary is read (s.json does not exist) */
    tu_result r = tu_run("claims", tu_path(dir, "c.ini"), NULL);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "needs at least one [claim.N]");
    tu_run_free(&r);
    free(c);
    tu_rmdir(dir);
}

static void
test_a_claim_without_an_expectation_is_refused_naming_its_line(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    gr_claims *c = calloc(1, sizeof *c);
    /* The metric is on line 8 (4 lines of [claims], the section, statement, where). */
    int rc = load_text(dir, HEAD "[claim.1]\nstatement = s\nwhere = w\n"
                                 "metric = gmbp_2x_dominates\nlocation = a\ndirection = y\n"
                                 "note = n\n", c);
    assert_int_equal(rc, GR_EINVAL);
    tu_assert_contains(gr_errmsg(), "c.ini:8: a claim needs expect_simulation or expect_test");
    tu_assert_contains(gr_errmsg(), "'[claim.1]'");
    free(c);
    tu_rmdir(dir);
}

static void
test_a_sweep_metric_expected_on_the_test_is_refused_naming_its_line(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    gr_claims *c = calloc(1, sizeof *c);
    /* expect_test is on line 10. */
    int rc = load_text(dir, HEAD "[claim.5]\nstatement = s\nwhere = w\n"
                                 "metric = gmbp_chaos_narrower\nexpect_simulation = fails\n"
                                 "expect_test = holds\nnote = n\n", c);
    assert_int_equal(rc, GR_EINVAL);
    tu_assert_contains(gr_errmsg(), "c.ini:10: gmbp_chaos_narrower is judged on the "
                                    "simulation only: 'expect_test'");
    /* The same claim on the simulation alone is fine. */
    rc = load_text(dir, HEAD "[claim.5]\nstatement = s\nwhere = w\n"
                             "metric = gmbp_chaos_narrower\nexpect_simulation = fails\n"
                             "note = n\n", c);
    assert_int_equal(rc, GR_OK);
    assert_int_equal(c->n, 1);
    free(c);
    tu_rmdir(dir);
}

static void
test_the_shipped_claims_file_loads(void **state)
{
    (void)state;
    gr_claims *c = calloc(1, sizeof *c);
    assert_int_equal(gr_claims_load("configs/claims.ini", c), GR_OK);
    assert_true(c->n >= 1);
    free(c);
}

/* The verdicts read the accelerations in m/s^2 (band_rms_m_s2) and, from a summary written
 * before the keys carried their unit, the old band_rms. Each summary below is built so that
 * the two keys give opposite verdicts: the _m_s2 one must win where both are there. */
static void
test_verdicts_read_the_m_s2_keys_and_the_old_ones_only_without_them(void **state)
{
    (void)state;
    char *dir = tu_tempdir();
    gr_claims *c = calloc(1, sizeof *c);
    assert_int_equal(load_text(dir, HEAD "[claim.1]\nstatement = s\nwhere = w\n"
                                          "metric = gmbp_rms_below_osg\nlocation = L\n"
                                          "direction = y\nexpect_simulation = holds\nnote = n\n",
                               c),
                     GR_OK);
    static const char *const summaries[] = {
        /* both keys: GMBP 1 < OSG 2 m/s^2 holds; the aliases (5, 3) would say fails */
        "{\"setups\": [{\"design\": \"GMBP\", \"condition\": \"1\", \"simulation\": "
        "{\"channels\": [{\"location\": \"L\", \"direction\": \"y\", \"band_rms_m_s2\": 1, "
        "\"band_rms\": 5}]}}, {\"design\": \"OSG\", \"condition\": \"1\", \"simulation\": "
        "{\"channels\": [{\"location\": \"L\", \"direction\": \"y\", \"band_rms_m_s2\": 2, "
        "\"band_rms\": 3}]}}]}",
        /* the old key alone: 1 < 2 holds */
        "{\"setups\": [{\"design\": \"GMBP\", \"condition\": \"1\", \"simulation\": "
        "{\"channels\": [{\"location\": \"L\", \"direction\": \"y\", \"band_rms\": 1}]}}, "
        "{\"design\": \"OSG\", \"condition\": \"1\", \"simulation\": {\"channels\": "
        "[{\"location\": \"L\", \"direction\": \"y\", \"band_rms\": 2}]}}]}",
    };
    for (size_t k = 0; k < 2; k++) {
        gr_json *doc = gr_json_parse(summaries[k]);
        assert_non_null(doc);
        gr_claim_result r[4];
        memset(r, 0, sizeof r);
        size_t n = gr_claims_evaluate(c, doc, r, 4);
        assert_int_equal(n, 1);
        assert_int_equal(r[0].verdict, 1);
        assert_true(r[0].values[0] == 1.0 && r[0].values[1] == 2.0);
        gr_json_free(doc);
    }
    free(c);
    tu_rmdir(dir);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_claims_file_without_claims_is_refused),
        cmocka_unit_test(test_a_claim_without_an_expectation_is_refused_naming_its_line),
        cmocka_unit_test(test_a_sweep_metric_expected_on_the_test_is_refused_naming_its_line),
        cmocka_unit_test(test_the_shipped_claims_file_loads),
        cmocka_unit_test(test_verdicts_read_the_m_s2_keys_and_the_old_ones_only_without_them),
    };
    return cmocka_run_group_tests_name("claims", tests, NULL, NULL);
}
