/* include/gearrig/config.h: INI files read against a schema.
 *
 * Every section and key a file may hold is listed in a schema: its type, its unit (in
 * its name), its valid range and whether it is required. Loading refuses, with the file
 * name, the line number and the key, anything the schema does not allow: an unknown
 * section or key, a key given twice, a number that does not parse or is out of range, a
 * word that is not one of the allowed choices, a missing required key. Nothing the user
 * wrote wrongly is silently replaced by a default.
 *
 * A schema section name ending in ".*" matches a family of sections, "condition.*"
 * matching [condition.1], [condition.2], ... (the suffix: a positive integer). A
 * required key of a family is required in each member present.
 *
 * Ownership: gr_config_create() returns a config that gr_config_destroy() releases; the
 * schema must outlive it. Strings returned by the getters belong to the config.
 */
#ifndef GEARRIG_CONFIG_H
#define GEARRIG_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef enum {
    GR_KEY_REAL,   /* a finite decimal number */
    GR_KEY_INT,    /* a whole number */
    GR_KEY_CHOICE, /* one word of choices, a '|'-separated list */
    GR_KEY_TEXT    /* free text, 1 to 199 characters */
} gr_key_type;

enum {
    GR_KEY_REQUIRED = 1u << 0,
    GR_KEY_MIN_OPEN = 1u << 1, /* the range excludes min */
    GR_KEY_MAX_OPEN = 1u << 2  /* the range excludes max */
};

typedef struct {
    const char *section; /* "pinion", or a family "condition.*" */
    const char *key;     /* with its unit in its name: "module_mm" */
    gr_key_type type;
    unsigned flags;      /* GR_KEY_* */
    double min, max;     /* valid range of REAL and INT values (inclusive unless _OPEN) */
    const char *choices; /* GR_KEY_CHOICE: "standard|constant-clearance" */
    const char *help;    /* one line: what it is */
} gr_key_spec;

typedef struct gr_config gr_config;

/* Read and check the INI file at path ("-" is standard input) against the schema of
 * nkeys entries. NULL on failure, with gr_error_msg() naming the file, line and key. */
gr_config *gr_config_create(const char *path, const gr_key_spec *schema, size_t nkeys);

void gr_config_destroy(gr_config *c); /* NULL is a no-op */

const char *gr_config_path(const gr_config *c);

/* True when the file gives section/key. */
bool gr_config_has(const gr_config *c, const char *section, const char *key);

/* The line of section/key in the file, 0 when absent: for messages about values that
 * pass the schema but not a later check ("base pitches differ"). */
int gr_config_line(const gr_config *c, const char *section, const char *key);

/* Typed getters. A key that is absent leaves *out untouched and returns GR_EINVAL with
 * a message naming the file and key, unless it is optional and the caller checked
 * gr_config_has() first; the value was range-checked at load. */
int gr_config_real(const gr_config *c, const char *section, const char *key, double *out);
int gr_config_int(const gr_config *c, const char *section, const char *key, int *out);
/* The index of the value among the key's choices. */
int gr_config_choice(const gr_config *c, const char *section, const char *key, int *out);
int gr_config_text(const gr_config *c, const char *section, const char *key, const char **out);

/* A number as a config's value and a command's option are written: decimal digits, sign,
 * point and exponent only (hex, "inf", "nan" and blanks, which strtod takes, are refused as
 * the typos they are), finite in double. True with the value in *out, else false. */
bool gr_config_parse_real(const char *text, double *out);
/* The index of word among choices "a|b|c" (whole words only), or -1. */
int gr_config_choice_index(const char *choices, const char *word);

/* The value of one key as written (value, cap bytes; "" when absent) and its line (0 when
 * absent), read without a schema: for telling the kind of a file before loading it with the
 * schema of that kind (gearrig/sdof.h). A syntax error ends the reading silently (the load
 * that follows names it); "-" (stdin, which can be read only once) reads as absent. GR_EIO
 * when the file cannot be opened. */
int gr_config_peek(const char *path, const char *section, const char *key, char *value, size_t cap,
                   int *line);

/* A schema as a table on f, a key a line: section, key, type, required or optional, the range
 * (or the choices) and the help text, which states each optional key's default. */
void gr_config_schema_write(FILE *f, const gr_key_spec *schema, size_t nkeys);

/* The sections of a family ("condition.*") in the order the file gives them: returns how
 * many there are; the first max names go to names[] (they belong to the config). */
size_t gr_config_family(const gr_config *c, const char *family, const char **names, size_t max);

#endif
