/* tests/test_config.c: the INI schema reader refuses every kind of bad input, naming it.
 *
 * Each test writes a small file against a small schema and checks either the values read
 * or that the load fails with the file name, the line number and the key or section in the
 * message. The expected line numbers are counted in the test's own text. The number and
 * choice readers, which the command-line options use too, are tested on their own.
 */
#include "testutil.h"

#include "gearrig/config.h"
#include "gearrig/error.h"

#include <math.h>

static const gr_key_spec schema[] = {
    {"gear", "teeth", GR_KEY_INT, GR_KEY_REQUIRED, 4, 1000, NULL, "number of teeth"},
    {"gear", "module_mm", GR_KEY_REAL, GR_KEY_REQUIRED | GR_KEY_MIN_OPEN, 0, 100, NULL, "module"},
    {"gear", "tip_diameter_mm", GR_KEY_REAL, GR_KEY_MIN_OPEN, 0, 1e5, NULL, "tip diameter"},
    {"gear", "rule", GR_KEY_CHOICE, 0, 0, 0, "standard|constant-clearance", "tip rule"},
    {"gear", "name", GR_KEY_TEXT, 0, 0, 0, NULL, "name"},
    {"condition.*", "torque_Nm", GR_KEY_REAL, GR_KEY_REQUIRED | GR_KEY_MIN_OPEN, 0, 1e6, NULL,
     "torque"},
};
#define NSCHEMA (sizeof schema / sizeof schema[0])

typedef struct {
    char *dir;
    const char *path;
} fixture;

static int
setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    f->dir = tu_tempdir();
    f->path = strdup(tu_path(f->dir, "t.ini"));
    *state = f;
    return 0;
}

static int
teardown(void **state)
{
    fixture *f = *state;
    free((char *)(uintptr_t)f->path);
    tu_rmdir(f->dir);
    free(f);
    return 0;
}

/* Load text and expect a failure whose message holds "path:line:" and each needle. */
static void
expect_refusal(fixture *f, const char *text, int line, const char *needle)
{
    tu_write(f->path, text);
    gr_error_clear();
    gr_config *c = gr_config_create(f->path, schema, NSCHEMA);
    if (c) {
        gr_config_destroy(c);
        fail_msg("accepted a file it should refuse:\n%s", text);
    }
    char where[600];
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d: ", f->path, line);
    else
        snprintf(where, sizeof where, "%s: ", f->path);
    tu_assert_contains(gr_error_msg(), where);
    tu_assert_contains(gr_error_msg(), needle);
}

static void
test_valid_file_reads_typed_values_and_families_in_order(void **state)
{
    fixture *f = *state;
    tu_write(f->path, "; a comment\n# another\n\n[gear]\nteeth = 30 ; inline comment\n"
                      "module_mm = 2.804\nrule = constant-clearance\nname = GMBP pinion\n"
                      "[condition.2]\ntorque_Nm = 85\n[condition.1]\ntorque_Nm = 62\n");
    gr_config *c = gr_config_create(f->path, schema, NSCHEMA);
    assert_non_null(c);
    int z, rule;
    double m, t;
    const char *name;
    assert_int_equal(gr_config_int(c, "gear", "teeth", &z), GR_OK);
    assert_int_equal(z, 30);
    assert_int_equal(gr_config_real(c, "gear", "module_mm", &m), GR_OK);
    tu_assert_near(m, 2.804, 0.0);
    assert_int_equal(gr_config_choice(c, "gear", "rule", &rule), GR_OK);
    assert_int_equal(rule, 1);
    assert_int_equal(gr_config_text(c, "gear", "name", &name), GR_OK);
    assert_string_equal(name, "GMBP pinion");
    assert_false(gr_config_has(c, "gear", "tip_diameter_mm"));
    assert_int_equal(gr_config_line(c, "gear", "module_mm"), 6);
    const char *names[4];
    assert_int_equal(gr_config_family(c, "condition.*", names, 4), 2);
    assert_string_equal(names[0], "condition.2");
    assert_string_equal(names[1], "condition.1");
    assert_int_equal(gr_config_real(c, "condition.1", "torque_Nm", &t), GR_OK);
    tu_assert_near(t, 62.0, 0.0);
    /* An absent key is an error that names it, not a silent zero. */
    assert_int_equal(gr_config_real(c, "gear", "tip_diameter_mm", &t), GR_EINVAL);
    tu_assert_contains(gr_error_msg(), "tip_diameter_mm");
    gr_config_destroy(c);
}

static void
test_unknown_section_is_refused_even_when_empty(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2\n\n[wheel]\n", 5,
                   "unknown section: '[wheel]'");
}

static void
test_unknown_section_gets_a_hint(void **state)
{
    expect_refusal(*state, "[gaer]\nteeth = 30\n", 1, "did you mean '[gear]'?");
}

static void
test_unknown_key_is_refused_with_a_hint(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodul_mm = 2\n", 3, "did you mean 'module_mm'?");
}

static void
test_key_given_twice_is_refused(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2\nteeth = 31\n", 4,
                   "key given twice in [gear] (first at line 2");
}

static void
test_section_given_twice_is_refused(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2\n[gear]\n", 4, "section given twice");
}

static void
test_number_with_a_unit_is_refused(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2.8 mm\n", 3,
                   "module_mm in [gear] is not a number (a unit or text after the number?");
    /* A '#' is not a comment here: the hint says which character is. */
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2.8 # pinion\n", 3,
                   "is not a number (a comment starts with ' ;')");
}

static void
test_nan_inf_hex_and_overflow_are_not_numbers(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = nan\n", 3, "not a number: 'nan'");
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = inf\n", 3, "not a number: 'inf'");
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 0x10\n", 3, "not a number: '0x10'");
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 1e999\n", 3, "not a number");
    expect_refusal(*state, "[gear]\nteeth = 30.5\nmodule_mm = 1\n", 2, "not a whole number");
}

static void
test_value_out_of_range_is_refused_with_the_range(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 3\nmodule_mm = 2\n", 2,
                   "teeth in [gear] is out of range [4, 1000]: '3'");
    /* The lower bound of module_mm is open: 0 itself is refused. */
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 0\n", 3, "out of range (0, 100]");
}

static void
test_word_outside_the_choices_is_refused(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2\nrule = Standard\n", 4,
                   "must be one of standard|constant-clearance: 'Standard'");
}

static void
test_missing_required_key_names_its_section(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\n", 1, "missing required key in [gear]");
    expect_refusal(*state, "[gear]\nteeth = 30\n", 1, "'module_mm'");
}

static void
test_missing_required_section_is_refused(void **state)
{
    expect_refusal(*state, "; nothing but comments\n", 0, "missing required section [gear]");
}

static void
test_family_member_missing_its_required_key_is_refused(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2\n[condition.1]\n", 4,
                   "missing required key in [condition.1]");
}

static void
test_family_suffix_must_be_a_positive_integer(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2\n[condition.0]\ntorque_Nm = 1\n", 4,
                   "unknown section");
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm = 2\n[condition.a]\ntorque_Nm = 1\n", 4,
                   "unknown section");
}

static void
test_line_without_equals_is_a_syntax_error(void **state)
{
    expect_refusal(*state, "[gear]\nteeth = 30\nmodule_mm 2\n", 3,
                   "syntax error, expected '[section]' or 'key = value': 'module_mm 2'");
}

static void
test_key_before_any_section_is_refused(void **state)
{
    expect_refusal(*state, "teeth = 30\n[gear]\n", 1, "key before any [section]");
}

static void
test_empty_value_is_refused(void **state)
{
    expect_refusal(*state, "[gear]\nteeth =\nmodule_mm = 2\n", 2, "missing value for 'teeth'");
}

static void
test_overlong_line_is_refused(void **state)
{
    char text[600];
    snprintf(text, sizeof text, "[gear]\nteeth = 30\nname = %0300d\n", 7);
    expect_refusal(*state, text, 3, "line longer than");
}

static void
test_binary_file_is_refused(void **state)
{
    fixture *f = *state;
    static const unsigned char riff[] = "RIFF\x24\x00\x00\x00WAVEfmt ";
    FILE *fp = fopen(f->path, "wb");
    assert_non_null(fp);
    fwrite(riff, 1, sizeof riff - 1, fp);
    fclose(fp);
    assert_null(gr_config_create(f->path, schema, NSCHEMA));
    tu_assert_contains(gr_error_msg(), "not a text file");
    tu_assert_contains(gr_error_msg(), f->path);
}

static void
test_missing_file_is_an_io_error_naming_it(void **state)
{
    (void)state;
    assert_null(gr_config_create("/nonexistent/dir/x.ini", schema, NSCHEMA));
    tu_assert_contains(gr_error_msg(), "cannot open config");
    tu_assert_contains(gr_error_msg(), "'/nonexistent/dir/x.ini'");
}

static void
test_loading_never_modifies_the_file(void **state)
{
    fixture *f = *state;
    const char *text = "[gear]\nteeth = 30\nmodule_mm = 2\nteeth = 3\n";
    tu_write(f->path, text);
    assert_null(gr_config_create(f->path, schema, NSCHEMA));
    char *after = tu_read(f->path);
    assert_string_equal(after, text);
    free(after);
}

/* The number and choice readers that options share with configs: what they take and what
 * they refuse, by construction. */
static void
test_the_number_and_choice_readers_take_only_whole_words(void **state)
{
    (void)state;
    double v = 0.0;
    assert_true(gr_config_parse_real("1e3", &v));
    assert_true(v == 1000.0);
    assert_true(gr_config_parse_real("-0.25", &v));
    assert_true(v == -0.25);
    const char *bad[] = {"", "0x10", "inf", "nan", " 1", "1 ", "1e999", "1,5", "2mm"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 7.0;
        assert_false(gr_config_parse_real(bad[i], &v));
        assert_true(v == 7.0); /* untouched */
    }
    assert_int_equal(gr_config_choice_index("peak|rms|psd", "peak"), 0);
    assert_int_equal(gr_config_choice_index("peak|rms|psd", "psd"), 2);
    assert_int_equal(gr_config_choice_index("peak|rms|psd", "pea"), -1);
    assert_int_equal(gr_config_choice_index("peak|rms|psd", "rmsx"), -1);
    assert_int_equal(gr_config_choice_index("peak|rms|psd", ""), -1);
}

/* gr_config_peek: one key without a schema, its line counted from the file's first. */
static void
test_peek_reads_one_key_and_its_line_without_a_schema(void **state)
{
    fixture *f = *state;
    char v[32];
    int line = -1;
    tu_write(f->path, "; comment\n[pinion]\nteeth = 7\n\n[model]\nkind = sdof ; note\n");
    assert_int_equal(gr_config_peek(f->path, "model", "kind", v, sizeof v, &line), GR_OK);
    assert_string_equal(v, "sdof");
    assert_int_equal(line, 6);
    assert_int_equal(gr_config_peek(f->path, "model", "name", v, sizeof v, &line), GR_OK);
    assert_string_equal(v, "");
    assert_int_equal(line, 0);
    /* binary bytes end the reading: nothing found, no error (the load names it) */
    tu_write(f->path, "[model]\n\x01kind = sdof\n");
    assert_int_equal(gr_config_peek(f->path, "model", "kind", v, sizeof v, &line), GR_OK);
    assert_int_equal(line, 0);
    assert_int_equal(
        gr_config_peek(tu_path(f->dir, "absent.ini"), "model", "kind", v, sizeof v, &line), GR_EIO);
}

int
main(void)
{
#define T(name) cmocka_unit_test_setup_teardown(name, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_valid_file_reads_typed_values_and_families_in_order),
        T(test_unknown_section_is_refused_even_when_empty),
        T(test_unknown_section_gets_a_hint),
        T(test_unknown_key_is_refused_with_a_hint),
        T(test_key_given_twice_is_refused),
        T(test_section_given_twice_is_refused),
        T(test_number_with_a_unit_is_refused),
        T(test_nan_inf_hex_and_overflow_are_not_numbers),
        T(test_value_out_of_range_is_refused_with_the_range),
        T(test_word_outside_the_choices_is_refused),
        T(test_missing_required_key_names_its_section),
        T(test_missing_required_section_is_refused),
        T(test_family_member_missing_its_required_key_is_refused),
        T(test_family_suffix_must_be_a_positive_integer),
        T(test_line_without_equals_is_a_syntax_error),
        T(test_key_before_any_section_is_refused),
        T(test_empty_value_is_refused),
        T(test_overlong_line_is_refused),
        T(test_binary_file_is_refused),
        T(test_missing_file_is_an_io_error_naming_it),
        T(test_loading_never_modifies_the_file),
        T(test_peek_reads_one_key_and_its_line_without_a_schema),
        cmocka_unit_test(test_the_number_and_choice_readers_take_only_whole_words),
    };
    return cmocka_run_group_tests_name("config", tests, NULL, NULL);
}
