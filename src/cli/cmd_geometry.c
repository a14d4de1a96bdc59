/* src/cli/cmd_geometry.c: `gearrig geometry`, the derived geometry of one or more pairs.
 *
 * With several configs the designs are printed side by side (the README's main job does
 * this for the GMBP and the OSG). --json writes one document: an object for one config,
 * an array of them for several. --csv writes each gear's tooth thickness from its root
 * (or base circle) to its tip. --schema lists every key a gear config may hold.
 */
#include "cli.h"
#include "options.h"

#include "gearrig/error.h"
#include "gearrig/gearset.h"
#include "gearrig/json.h"
#include "gearrig/outfile.h"
#include "gearrig/units.h"

#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_CONFIGS 8

typedef struct {
    bool json, schema;
    const char *csv;
} options;

static int usage(int status);

static const cli_option geometry_opts[] = {
    {.name = "json", .kind = CLI_FLAG, .offset = offsetof(options, json), .label = "--json",
     .help = "one JSON document on stdout (an array when several CONFIGs)"},
    CLI_OPT_CSV(options, csv, "tooth thickness against radius for every gear; '-': stdout, which\n"
                "then holds the CSV alone (no table; not with --json)"),
    {.name = "schema", .kind = CLI_FLAG, .offset = offsetof(options, schema),
     .help = "list every key a gear config may hold, with units and ranges (alone:\n"
             "no CONFIG, --json or --csv)"},
    {.kind = CLI_HELP_ONLY, .label = "--help", .help = "this help"},
    {.kind = CLI_HELP_ONLY, .label = "--version", .help = "the program's version"},
};

static const cli_command geometry_cmd = {"geometry", geometry_opts,
                                         sizeof geometry_opts / sizeof geometry_opts[0], usage};

static int
usage(int status)
{
    if (status != CLI_EXIT_OK)
        return cli_usage_error("geometry", "expected one or more CONFIG files");
    printf("usage: gearrig geometry [--json] [--csv FILE] CONFIG...\n"
           "       gearrig geometry --schema\n\n"
           "Derive the geometry of each gear pair: radii, working pressure angle, path of\n"
           "contact (signed mm from the pitch point P, positive the way contact travels with\n"
           "the pinion driving), contact ratio, contact zones, backlash, interference, and the\n"
           "conditions a)-e) of a gear with meshing beyond the pitch point. Several CONFIGs are\n"
           "shown side by side.\n\n");
    cli_opts_help(&geometry_cmd, 13);
    return CLI_EXIT_OK;
}

static const char *
yes_no(bool b)
{
    return b ? "yes" : "no";
}

static const char *
verdict(int holds)
{
    return holds < 0 ? "not evaluated" : holds ? "holds" : "fails";
}

/* ---- the side-by-side table ---- */

typedef struct {
    const gr_gearset *sets;
    size_t n;
} table;

#define LABEL_W 32
#define COL_W 12

/* A row with one value per gear: fmt is applied to get(gear). */
static void
gear_row(const table *t, const char *label, const char *fmt,
         double (*get)(const gr_gear_geom *, const gr_gear_spec *))
{
    printf("%-*s", LABEL_W, label);
    for (size_t i = 0; i < t->n; i++) {
        const gr_gearset *g = &t->sets[i];
        printf(fmt, COL_W, get(&g->geom.pinion, &g->spec.pinion));
        printf(fmt, COL_W, get(&g->geom.wheel, &g->spec.wheel));
    }
    printf("\n");
}

static void
gear_text_row(const table *t, const char *label, const char *(*get)(const gr_gear_geom *))
{
    printf("%-*s", LABEL_W, label);
    for (size_t i = 0; i < t->n; i++)
        printf("%*s%*s", COL_W, get(&t->sets[i].geom.pinion), COL_W, get(&t->sets[i].geom.wheel));
    printf("\n");
}

/* A row with one text per pair, spanning its two gear columns. */
static void
pair_text_row(const char *label, const char *const *cells, size_t n)
{
    printf("%-*s", LABEL_W, label);
    for (size_t i = 0; i < n; i++)
        printf("%*s", 2 * COL_W, cells[i]);
    printf("\n");
}

static void
pair_row(const table *t, const char *label, const char *fmt, double (*get)(const gr_gearset *))
{
    char cells[MAX_CONFIGS][48];
    const char *ptr[MAX_CONFIGS];
    for (size_t i = 0; i < t->n; i++) {
        double v = get(&t->sets[i]);
        if (isnan(v))
            snprintf(cells[i], sizeof cells[i], "-");
        else
            snprintf(cells[i], sizeof cells[i], fmt, v);
        ptr[i] = cells[i];
    }
    pair_text_row(label, ptr, t->n);
}

#define GEAR_GET(fn, expr)                                                                      \
    static double fn(const gr_gear_geom *g, const gr_gear_spec *s)                              \
    {                                                                                           \
        (void)g; (void)s;                                                                       \
        return (expr);                                                                          \
    }
GEAR_GET(g_teeth, s->teeth)
GEAR_GET(g_module, gr_m_to_mm(s->module_m))
GEAR_GET(g_alpha, gr_rad_to_deg(s->pressure_angle_rad))
GEAR_GET(g_shift, s->profile_shift)
GEAR_GET(g_ha, s->addendum_coef)
GEAR_GET(g_c, s->clearance_coef)
GEAR_GET(g_ref, gr_m_to_mm(g->ref_radius_m))
GEAR_GET(g_base, gr_m_to_mm(g->base_radius_m))
GEAR_GET(g_pitch, gr_m_to_mm(g->pitch_radius_m))
GEAR_GET(g_tip, gr_m_to_mm(g->tip_radius_m))
GEAR_GET(g_root, gr_m_to_mm(g->root_radius_m))
GEAR_GET(g_form, gr_m_to_mm(g->form_radius_m))
GEAR_GET(g_lowest, gr_m_to_mm(g->lowest_contact_radius_m))
GEAR_GET(g_sref, gr_m_to_mm(g->ref_thickness_m))
GEAR_GET(g_stip, gr_m_to_mm(g->tip_thickness_m))
GEAR_GET(g_stip_m, g->tip_thickness_m / g->module_m)
GEAR_GET(g_clear, gr_m_to_mm(g->tip_clearance_m))
GEAR_GET(g_xmin, g->min_shift_no_undercut)

static const char *
t_rule(const gr_gear_geom *g)
{
    return g->tip_source == GR_TIP_CONSTANT_CLEARANCE ? "clearance"
                                                      : gr_tip_rule_name(g->tip_source);
}
static const char *t_rootb(const gr_gear_geom *g) { return yes_no(g->root_below_base); }
static const char *t_under(const gr_gear_geom *g) { return yes_no(g->undercut); }
static const char *t_interf(const gr_gear_geom *g) { return yes_no(g->involute_interference); }

#define PAIR_GET(fn, expr)                                                                      \
    static double fn(const gr_gearset *s)                                                       \
    {                                                                                           \
        const gr_pair_geom *p = &s->geom;                                                       \
        (void)p;                                                                                \
        return (expr);                                                                          \
    }
PAIR_GET(p_pb, gr_m_to_mm(p->base_pitch_m))
PAIR_GET(p_aw, gr_rad_to_deg(p->working_pressure_angle_rad))
PAIR_GET(p_a, gr_m_to_mm(p->center_distance_m))
PAIR_GET(p_a0, gr_m_to_mm(p->ref_center_distance_m))
PAIR_GET(p_b, gr_m_to_mm(p->face_width_m))
PAIR_GET(p_loa, gr_m_to_mm(p->line_of_action_m))
PAIR_GET(p_start, gr_m_to_mm(p->path_start_m))
PAIR_GET(p_end, gr_m_to_mm(p->path_end_m))
PAIR_GET(p_len, gr_m_to_mm(p->path_length_m))
PAIR_GET(p_eps, p->contact_ratio)
PAIR_GET(p_lambda, p->beyond_pitch_coefficient)
PAIR_GET(p_lambda_pub, s->beyond_pitch_published)
PAIR_GET(p_jt, gr_m_to_um(p->backlash_circ_m))
PAIR_GET(p_jn, gr_m_to_um(p->backlash_normal_m))

static void
print_table(const table *t)
{
    printf("%-*s", LABEL_W, "");
    for (size_t i = 0; i < t->n; i++)
        printf("%*s", 2 * COL_W, t->sets[i].name);
    printf("\n%-*s", LABEL_W, "");
    for (size_t i = 0; i < t->n; i++)
        printf("%*s%*s", COL_W, "pinion", COL_W, "wheel");
    printf("\n");
    gear_row(t, "teeth z", "%*.0f", g_teeth);
    gear_row(t, "module m [mm]", "%*.4f", g_module);
    gear_row(t, "pressure angle alpha [deg]", "%*.4f", g_alpha);
    gear_row(t, "profile shift x", "%*.4f", g_shift);
    gear_row(t, "addendum coefficient h_a*", "%*.3f", g_ha);
    gear_row(t, "clearance coefficient c*", "%*.3f", g_c);
    gear_row(t, "reference radius [mm]", "%*.4f", g_ref);
    gear_row(t, "base radius [mm]", "%*.4f", g_base);
    gear_row(t, "operating pitch radius [mm]", "%*.4f", g_pitch);
    gear_row(t, "tip radius [mm]", "%*.4f", g_tip);
    gear_text_row(t, "  tip set by", t_rule);
    gear_row(t, "root radius [mm]", "%*.4f", g_root);
    gear_text_row(t, "  root inside base circle", t_rootb);
    gear_row(t, "form radius (involute start) [mm]", "%*.4f", g_form);
    gear_row(t, "lowest contact radius [mm]", "%*.4f", g_lowest);
    gear_row(t, "thickness at reference [mm]", "%*.4f", g_sref);
    gear_row(t, "tip thickness [mm]", "%*.4f", g_stip);
    gear_row(t, "tip thickness / module", "%*.3f", g_stip_m);
    gear_row(t, "tip-to-root clearance [mm]", "%*.4f", g_clear);
    gear_row(t, "x for no undercut, at least", "%*.4f", g_xmin);
    gear_text_row(t, "undercut", t_under);
    gear_text_row(t, "involute interference", t_interf);
    printf("\n");
    pair_row(t, "base pitch p_b [mm]", "%.4f", p_pb);
    pair_row(t, "working pressure angle [deg]", "%.4f", p_aw);
    pair_row(t, "centre distance a' [mm]", "%.4f", p_a);
    pair_row(t, "reference centre distance [mm]", "%.4f", p_a0);
    pair_row(t, "face width [mm]", "%.2f", p_b);
    pair_row(t, "line of action N1N2 [mm]", "%.4f", p_loa);
    pair_row(t, "path start, from P [mm]", "%+.4f", p_start);
    pair_row(t, "path end, from P [mm]", "%+.4f", p_end);
    pair_row(t, "path length [mm]", "%.4f", p_len);
    pair_row(t, "contact ratio", "%.4f", p_eps);
    const char *cells[MAX_CONFIGS];
    for (size_t i = 0; i < t->n; i++)
        cells[i] = yes_no(t->sets[i].geom.beyond_pitch_point);
    pair_text_row(t->n ? "meshing beyond pitch point" : "", cells, t->n);
    pair_row(t, "lambda, this definition (*)", "%.4f", p_lambda);
    pair_row(t, "lambda, published", "%.3f", p_lambda_pub);
    pair_row(t, "backlash, circular [um]", "%.2f", p_jt);
    pair_row(t, "backlash, normal [um]", "%.2f", p_jn);
    static const char *const check_label[5] = {
        "a) lambda >= 0", "b) contact ratio >= 1", "c) tip thickness >= 0.25 m",
        "d) no interference", "e) strength",
    };
    printf("\nconditions of a GMBP (Section 3)\n");
    for (int k = 0; k < 5; k++) {
        const char *label = check_label[k];
        for (size_t i = 0; i < t->n; i++)
            cells[i] = verdict(t->sets[i].geom.checks[k].holds);
        pair_text_row(label, cells, t->n);
    }
    printf("\ncontact zones, position of one pair from P [mm]: pairs in contact\n");
    for (size_t i = 0; i < t->n; i++) {
        const gr_pair_geom *p = &t->sets[i].geom;
        printf("  %-8s", t->sets[i].name);
        for (size_t z = 0; z < p->nzones; z++)
            printf(" [%+.3f, %+.3f]: %d", gr_m_to_mm(p->zones[z].from_m),
                   gr_m_to_mm(p->zones[z].to_m), p->zones[z].pairs);
        printf("\n");
    }
    printf("\ntip set by: standard r + (h_a* + x) m; clearance: c* m (the mate's) short of the "
           "mating root circle at a'; given: tip_diameter_mm.\n");
    printf("(*) %s.\n", gr_beyond_pitch_definition);
    for (size_t i = 0; i < t->n; i++) {
        const gr_gmbp_check *c = &t->sets[i].geom.checks[2];
        printf("%s: c) %s; e) %s.\n", t->sets[i].name, c->note, t->sets[i].geom.checks[4].note);
    }
}

/* ---- JSON ---- */

static void
gear_json(gr_json *o, const gr_gear_spec *s, const gr_gear_geom *g)
{
    gr_json_add_int(o, "teeth", s->teeth);
    gr_json_add_number(o, "module_mm", gr_m_to_mm(s->module_m));
    gr_json_add_number(o, "pressure_angle_deg", gr_rad_to_deg(s->pressure_angle_rad));
    gr_json_add_number(o, "profile_shift_coef", s->profile_shift);
    gr_json_add_number(o, "addendum_coef", s->addendum_coef);
    gr_json_add_number(o, "clearance_coef", s->clearance_coef);
    gr_json_add_number(o, "reference_radius_mm", gr_m_to_mm(g->ref_radius_m));
    gr_json_add_number(o, "base_radius_mm", gr_m_to_mm(g->base_radius_m));
    gr_json_add_number(o, "pitch_radius_mm", gr_m_to_mm(g->pitch_radius_m));
    gr_json_add_number(o, "tip_radius_mm", gr_m_to_mm(g->tip_radius_m));
    gr_json_add_string(o, "tip_source", gr_tip_rule_name(g->tip_source));
    gr_json_add_number(o, "root_radius_mm", gr_m_to_mm(g->root_radius_m));
    gr_json_add_bool(o, "root_below_base", g->root_below_base);
    gr_json_add_number(o, "form_radius_mm", gr_m_to_mm(g->form_radius_m));
    gr_json_add_number(o, "lowest_contact_radius_mm", gr_m_to_mm(g->lowest_contact_radius_m));
    gr_json_add_number(o, "reference_thickness_mm", gr_m_to_mm(g->ref_thickness_m));
    gr_json_add_number(o, "pitch_thickness_mm", gr_m_to_mm(g->pitch_thickness_m));
    gr_json_add_number(o, "tip_thickness_mm", gr_m_to_mm(g->tip_thickness_m));
    gr_json_add_number(o, "tip_thickness_per_module", g->tip_thickness_m / g->module_m);
    gr_json_add_number(o, "tip_clearance_mm", gr_m_to_mm(g->tip_clearance_m));
    gr_json_add_number(o, "min_profile_shift_no_undercut", g->min_shift_no_undercut);
    gr_json_add_bool(o, "undercut", g->undercut);
    gr_json_add_bool(o, "involute_interference", g->involute_interference);
}

static void
pair_json(gr_json *o, const gr_gearset *s, const char *path)
{
    const gr_pair_geom *p = &s->geom;
    gr_json_add_string(o, "name", s->name);
    gr_json_add_string(o, "config", path);
    gr_json_add_string(o, "tip_rule", gr_tip_rule_name(s->spec.tip_rule));
    gr_json_add_number(o, "base_pitch_mm", gr_m_to_mm(p->base_pitch_m));
    gr_json_add_number(o, "base_pitch_mismatch_um", gr_m_to_um(p->base_pitch_mismatch_m));
    gr_json_add_number(o, "working_pressure_angle_deg",
                       gr_rad_to_deg(p->working_pressure_angle_rad));
    gr_json_add_number(o, "center_distance_mm", gr_m_to_mm(p->center_distance_m));
    gr_json_add_number(o, "reference_center_distance_mm", gr_m_to_mm(p->ref_center_distance_m));
    gr_json_add_number(o, "face_width_mm", gr_m_to_mm(p->face_width_m));
    gr_json_add_number(o, "line_of_action_mm", gr_m_to_mm(p->line_of_action_m));
    gr_json_add_number(o, "path_start_mm", gr_m_to_mm(p->path_start_m));
    gr_json_add_number(o, "path_end_mm", gr_m_to_mm(p->path_end_m));
    gr_json_add_number(o, "path_length_mm", gr_m_to_mm(p->path_length_m));
    gr_json_add_number(o, "contact_ratio", p->contact_ratio);
    gr_json_add_bool(o, "beyond_pitch_point", p->beyond_pitch_point);
    gr_json_add_number(o, "beyond_pitch_coefficient", p->beyond_pitch_coefficient);
    gr_json_add_string(o, "beyond_pitch_coefficient_definition", gr_beyond_pitch_definition);
    gr_json_add_number(o, "beyond_pitch_coefficient_published", s->beyond_pitch_published);
    gr_json_add_number(o, "backlash_circ_um", gr_m_to_um(p->backlash_circ_m));
    gr_json_add_number(o, "backlash_normal_um", gr_m_to_um(p->backlash_normal_m));
    gr_json *zones = gr_json_add_array(o, "contact_zones");
    for (size_t z = 0; z < p->nzones; z++) {
        gr_json *zo = gr_json_add_object(zones, NULL);
        gr_json_add_number(zo, "from_mm", gr_m_to_mm(p->zones[z].from_m));
        gr_json_add_number(zo, "to_mm", gr_m_to_mm(p->zones[z].to_m));
        gr_json_add_int(zo, "pairs", p->zones[z].pairs);
    }
    gear_json(gr_json_add_object(o, "pinion"), &s->spec.pinion, &p->pinion);
    gear_json(gr_json_add_object(o, "wheel"), &s->spec.wheel, &p->wheel);
    gr_json *checks = gr_json_add_array(o, "gmbp_conditions");
    for (int k = 0; k < 5; k++) {
        const gr_gmbp_check *c = &p->checks[k];
        gr_json *co = gr_json_add_object(checks, NULL);
        char id[2] = {c->id, '\0'};
        gr_json_add_string(co, "id", id);
        gr_json_add_string(co, "statement", c->statement);
        gr_json_add_string(co, "metric", c->metric);
        gr_json_add_number(co, "value", c->value);
        gr_json_add_number(co, "limit", c->limit);
        gr_json_add_string(co, "verdict", verdict(c->holds));
        gr_json_add_string(co, "note", c->note);
    }
}

static int
write_json(const gr_gearset *sets, char *const *paths, size_t n)
{
    gr_json *root = n == 1 ? gr_json_object() : gr_json_array();
    for (size_t i = 0; i < n; i++)
        pair_json(n == 1 ? root : gr_json_add_object(root, NULL), &sets[i], paths[i]);
    int rc = gr_json_write(root, stdout);
    gr_json_free(root);
    return rc;
}

/* ---- CSV: thickness against radius ---- */

#define CSV_STEPS 64

static void
thickness_rows(FILE *f, const char *design, const char *gear, const gr_gear_geom *g)
{
    double r0 = fmax(g->root_radius_m, g->base_radius_m), r1 = g->tip_radius_m;
    for (int i = 0; i <= CSV_STEPS; i++) {
        double r = r0 + (r1 - r0) * i / CSV_STEPS;
        double alpha = acos(fmin(1.0, g->base_radius_m / r));
        fprintf(f, "%s,%s,%.17g,%.17g,%.17g\n", design, gear, gr_m_to_mm(r),
                gr_rad_to_deg(alpha), gr_m_to_mm(gr_gear_thickness_at(g, r)));
    }
}

static int
write_csv(const char *path, const gr_gearset *sets, size_t n)
{
    gr_outfile *o = gr_outfile_open(path);
    if (!o)
        return GR_EIO;
    FILE *f = gr_outfile_stream(o);
    fprintf(f, "design,gear,radius_mm,pressure_angle_deg,thickness_mm\n");
    for (size_t i = 0; i < n; i++) {
        thickness_rows(f, sets[i].name, "pinion", &sets[i].geom.pinion);
        thickness_rows(f, sets[i].name, "wheel", &sets[i].geom.wheel);
    }
    return gr_outfile_commit(o);
}

static void
print_schema(void)
{
    printf("%-14s %-36s %-7s %-10s %s\n", "section", "key", "type", "required",
           "range and meaning");
    for (size_t i = 0; i < gr_gearset_schema_len; i++) {
        const gr_key_spec *k = &gr_gearset_schema[i];
        const char *type = k->type == GR_KEY_REAL ? "real" : k->type == GR_KEY_INT ? "int"
                           : k->type == GR_KEY_CHOICE ? "choice" : "text";
        char range[96] = "";
        if (k->type == GR_KEY_REAL || k->type == GR_KEY_INT)
            snprintf(range, sizeof range, "%c%g, %g%c ", (k->flags & GR_KEY_MIN_OPEN) ? '(' : '[',
                     k->min, k->max, (k->flags & GR_KEY_MAX_OPEN) ? ')' : ']');
        else if (k->type == GR_KEY_CHOICE)
            snprintf(range, sizeof range, "%s ", k->choices);
        printf("%-14s %-36s %-7s %-10s %s%s\n", k->section, k->key, type,
               (k->flags & GR_KEY_REQUIRED) ? "required" : "optional", range, k->help);
    }
}

int
cmd_geometry(int argc, char **argv)
{
    options o = {0};
    int first, st = cli_opts_parse(&geometry_cmd, argc, argv, &o, &first);
    if (st != CLI_OPTS_GO)
        return st;
    bool json = o.json, schema = o.schema;
    const char *csv = o.csv;
    if (schema) {
        /* The schema is a fixed text table: --json or --csv would be silently dropped. */
        if (json || csv || first < argc)
            return cli_usage_error("geometry", "--schema takes no CONFIG, --json or --csv: "
                                   "'%s'", first < argc ? argv[first] : json ? "--json"
                                                                                : "--csv");
        print_schema();
        return cli_flush_stdout() == GR_OK ? CLI_EXIT_OK : cli_fail();
    }
    size_t n = (size_t)(argc - first);
    if (n == 0)
        return usage(CLI_EXIT_USAGE);
    if (cli_check_csv("geometry", csv, json) != CLI_EXIT_OK)
        return CLI_EXIT_USAGE;
    if (n > MAX_CONFIGS)
        return cli_usage_error("geometry", "at most %d configs at once: '%s'", MAX_CONFIGS,
                               argv[first + MAX_CONFIGS]);
    gr_gearset *sets = calloc(n, sizeof *sets);
    if (!sets) {
        gr_error(GR_ENOMEM, "out of memory: '%s'", "geometry");
        return cli_fail();
    }
    int rc = GR_OK;
    for (size_t i = 0; i < n && rc == GR_OK; i++)
        rc = gr_gearset_load_geometry(argv[first + (int)i], &sets[i]); /* any pair */
    if (rc == GR_OK && csv)
        rc = write_csv(csv, sets, n);
    if (rc == GR_OK) {
        if (json) {
            rc = write_json(sets, argv + first, n);
        } else if (!cli_csv_on_stdout(csv)) { /* stdout holds the CSV alone */
            table t = {sets, n};
            print_table(&t);
            rc = cli_flush_stdout();
        }
    }
    free(sets);
    return rc == GR_OK ? CLI_EXIT_OK : cli_fail();
}
