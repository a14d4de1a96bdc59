/* src/base/config.c: INI files checked against a schema (the one file that includes inih).
 *
 * inih does the tokenising; this file supplies its line reader, which counts lines (so that
 * every message can name one), refuses binary data and over-long lines, and sees every
 * section header (so that an unknown section is refused even when it is empty). The
 * handler checks each key against the schema as it arrives, parses its value once, and
 * stores it with its line. Missing required keys are found after the whole file is read.
 * Parsing stops at the first error: that is the one the user needs, and the rest may
 * be its consequences.
 */
#include "gearrig/alloc.h"
#include "gearrig/config.h"

#include "gearrig/error.h"
#include "gearrig/outfile.h"
#include "gearrig/path.h"

#include <ini.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Far more than any config needs; a bound, so that a runaway file cannot eat memory. */
#define GR_CONFIG_MAX_ENTRIES 4096

typedef struct {
    char *section;
    char *key;
    char *text; /* the value as written */
    double num; /* REAL and INT values, parsed at load */
    int choice; /* CHOICE values: index among the choices */
    int line;
    const gr_key_spec *spec;
} entry;

typedef struct {
    char *name;
    int line;
} section_rec;

struct gr_config {
    char *path;
    entry *entries;
    size_t nentries, cap_entries;
    section_rec *sections;
    size_t nsections, cap_sections;
    const gr_key_spec *schema;
    size_t nschema;
};

/* State shared by the reader and the handler during one load. */
typedef struct {
    gr_config *c;
    FILE *f;
    int line; /* the line the reader returned last */
    int err;  /* GR_OK until the first error */
    int err_line;
} load_ctx;

static char *
dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = gr_malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

/* Does a section name match a schema section (exact, or a "family.*" with an integer)? */
static bool
section_matches(const char *pattern, const char *name)
{
    size_t n = strlen(pattern);
    if (n >= 2 && strcmp(pattern + n - 2, ".*") == 0) {
        if (strncmp(pattern, name, n - 1) != 0)
            return false;
        const char *suffix = name + n - 1;
        if (!*suffix || *suffix == '0')
            return false;
        for (const char *p = suffix; *p; p++)
            if (!isdigit((unsigned char)*p))
                return false;
        return true;
    }
    return strcmp(pattern, name) == 0;
}

static bool
section_known(const gr_config *c, const char *name)
{
    for (size_t i = 0; i < c->nschema; i++)
        if (section_matches(c->schema[i].section, name))
            return true;
    return false;
}

static const gr_key_spec *
find_spec(const gr_config *c, const char *section, const char *key)
{
    for (size_t i = 0; i < c->nschema; i++)
        if (section_matches(c->schema[i].section, section) && strcmp(c->schema[i].key, key) == 0)
            return &c->schema[i];
    return NULL;
}

/* Levenshtein distance, for "did you mean" hints; names are short, so O(n*m) is fine. */
static size_t
edit_distance(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    if (na > 63 || nb > 63)
        return (size_t)-1;
    size_t row[64];
    for (size_t j = 0; j <= nb; j++)
        row[j] = j;
    for (size_t i = 1; i <= na; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= nb; j++) {
            size_t up = row[j];
            size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            size_t best = diag + cost;
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[nb];
}

/* The closest known key of a section (or section name, when key is NULL), if close. */
static const char *
closest_name(const gr_config *c, const char *section, const char *key)
{
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    for (size_t i = 0; i < c->nschema; i++) {
        const char *cand;
        if (key) {
            if (!section_matches(c->schema[i].section, section))
                continue;
            cand = c->schema[i].key;
        } else {
            cand = c->schema[i].section;
        }
        size_t d = edit_distance(key ? key : section, cand);
        if (d < best_d) {
            best_d = d;
            best = cand;
        }
    }
    size_t len = strlen(key ? key : section);
    return best && best_d > 0 && best_d <= 2 && best_d < len ? best : NULL;
}

/* Whether a message may quote the file's lines. A config, sidecar, session or claims file
 * is named *.ini; any other file reached through a sidecar's `gear =` or a session's line
 * may be no config at all (/etc/shadow), and its lines are nobody's business on a terminal
 * or in a CI log. stdin is the user's own. */
static bool
may_quote(const char *path)
{
    size_t n = strlen(path);
    return strcmp(path, "<stdin>") == 0 || (n >= 4 && strcmp(path + n - 4, ".ini") == 0);
}

/* Record the first error; later ones are usually its consequences. */
static int fail(load_ctx *x, int code, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* The start of line `line` of path (1-based) for a message, printable bytes only; "" for
 * stdin, which cannot be read again, or a file that cannot. */
static void
line_text(const char *path, int line, char *out, size_t n)
{
    out[0] = '\0';
    FILE *f = strcmp(path, "-") == 0 ? NULL : gr_path_open(path, "config");
    if (!f)
        return;
    size_t k = 0;
    bool cut = false;
    for (int c, at = 1; (c = fgetc(f)) != EOF && at <= line;) {
        if (c == '\n')
            at++;
        else if (at != line || c == '\r')
            continue;
        else if (k + 4 < n) /* room for "..." and the NUL */
            out[k++] = (char)(c >= 0x20 && c < 0x7f ? c : '?');
        else
            cut = true;
    }
    if (cut) {
        memcpy(out + k, "...", 3);
        k += 3;
    }
    out[k] = '\0';
    fclose(f);
}

static int
fail(load_ctx *x, int code, int line, const char *fmt, ...)
{
    if (x->err != GR_OK)
        return 0;
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0)
        gr_error(code, "%s:%d: %s", x->c->path, line, msg);
    else
        gr_error(code, "%s: %s", x->c->path, msg);
    x->err = code;
    x->err_line = line;
    return 0;
}

static void
range_text(const gr_key_spec *s, char *buf, size_t n)
{
    snprintf(buf, n, "%c%.10g, %.10g%c", (s->flags & GR_KEY_MIN_OPEN) ? '(' : '[', s->min, s->max,
             (s->flags & GR_KEY_MAX_OPEN) ? ')' : ']');
}

static bool
in_range(const gr_key_spec *s, double v)
{
    bool lo = (s->flags & GR_KEY_MIN_OPEN) ? v > s->min : v >= s->min;
    bool hi = (s->flags & GR_KEY_MAX_OPEN) ? v < s->max : v <= s->max;
    return lo && hi;
}

bool
gr_config_parse_real(const char *text, double *out)
{
    if (!*text)
        return false;
    for (const char *p = text; *p; p++)
        if (!isdigit((unsigned char)*p) && !strchr("+-.eE", *p))
            return false;
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (*end || errno == ERANGE || !isfinite(v))
        return false;
    *out = v;
    return true;
}

static bool
parse_int(const char *text, double *out)
{
    if (!*text)
        return false;
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (*end || errno == ERANGE || v < -2147483647L || v > 2147483647L)
        return false;
    *out = (double)v;
    return true;
}

int
gr_config_choice_index(const char *choices, const char *word)
{
    size_t wn = strlen(word);
    int i = 0;
    for (const char *p = choices; *p; i++) {
        const char *bar = strchr(p, '|');
        size_t n = bar ? (size_t)(bar - p) : strlen(p);
        if (n == wn && strncmp(p, word, n) == 0)
            return i;
        if (!bar)
            break;
        p = bar + 1;
    }
    return -1;
}

static entry *
find_entry(const gr_config *c, const char *section, const char *key)
{
    for (size_t i = 0; i < c->nentries; i++)
        if (strcmp(c->entries[i].section, section) == 0 && strcmp(c->entries[i].key, key) == 0)
            return &c->entries[i];
    return NULL;
}

static int
handler(void *user, const char *section, const char *key, const char *value)
{
    load_ctx *x = user;
    gr_config *c = x->c;
    if (x->err != GR_OK)
        return 0;
    if (!*section)
        return fail(x, GR_EFORMAT, x->line, "key before any [section]: '%s'", key);
    /* Section headers were checked by the reader; this guards keys all the same. */
    if (!section_known(c, section))
        return fail(x, GR_EFORMAT, x->line, "unknown section: '[%s]'", section);
    const gr_key_spec *s = find_spec(c, section, key);
    if (!s) {
        const char *hint = closest_name(c, section, key);
        if (hint)
            return fail(x, GR_EFORMAT, x->line, "unknown key in [%s] (did you mean '%s'?): '%s'",
                        section, hint, key);
        return fail(x, GR_EFORMAT, x->line, "unknown key in [%s]: '%s'", section, key);
    }
    entry *prev = find_entry(c, section, key);
    if (prev)
        return fail(x, GR_EFORMAT, x->line,
                    "key given twice in [%s] (first at line %d; an indented line continues "
                    "the key above it): '%s'",
                    section, prev->line, key);
    if (!*value)
        return fail(x, GR_EFORMAT, x->line, "missing value for '%s' in [%s]: '%s ='", key, section,
                    key);

    entry e = {.line = x->line, .spec = s, .choice = -1};
    char range[96];
    switch (s->type) {
    case GR_KEY_REAL:
    case GR_KEY_INT:
        if (s->type == GR_KEY_REAL ? !gr_config_parse_real(value, &e.num)
                                   : !parse_int(value, &e.num)) {
            /* A '#' comment or a unit after the number is the usual cause: say which. */
            const char *hint = strchr(value, '#')      ? " (a comment starts with ' ;')"
                               : strpbrk(value, " \t") ? " (a unit or text after the number? "
                                                         "units go in the key's name)"
                                                       : "";
            return fail(x, GR_EFORMAT, x->line, "%s in [%s] is not %s%s: '%s'", key, section,
                        s->type == GR_KEY_REAL ? "a number" : "a whole number", hint, value);
        }
        if (!in_range(s, e.num)) {
            range_text(s, range, sizeof range);
            return fail(x, GR_EINVAL, x->line, "%s in [%s] is out of range %s: '%s'", key, section,
                        range, value);
        }
        break;
    case GR_KEY_CHOICE:
        e.choice = gr_config_choice_index(s->choices, value);
        if (e.choice < 0)
            return fail(x, GR_EINVAL, x->line, "%s in [%s] must be one of %s: '%s'", key, section,
                        s->choices, value);
        break;
    case GR_KEY_TEXT: break;
    }
    if (c->nentries == GR_CONFIG_MAX_ENTRIES)
        return fail(x, GR_EFORMAT, x->line, "more than %d keys: '%s'", GR_CONFIG_MAX_ENTRIES, key);
    if (c->nentries == c->cap_entries) {
        size_t cap = c->cap_entries ? 2 * c->cap_entries : 32;
        entry *p = gr_realloc(c->entries, cap * sizeof *p);
        if (!p)
            return fail(x, GR_ENOMEM, x->line, "out of memory: '%s'", key);
        c->entries = p;
        c->cap_entries = cap;
    }
    e.section = dup_str(section);
    e.key = dup_str(key);
    e.text = dup_str(value);
    if (!e.section || !e.key || !e.text) {
        free(e.section);
        free(e.key);
        free(e.text);
        return fail(x, GR_ENOMEM, x->line, "out of memory: '%s'", key);
    }
    c->entries[c->nentries++] = e;
    return 1;
}

static int
add_section(load_ctx *x, const char *name)
{
    gr_config *c = x->c;
    for (size_t i = 0; i < c->nsections; i++)
        if (strcmp(c->sections[i].name, name) == 0)
            return fail(x, GR_EFORMAT, x->line, "section given twice (first at line %d): '[%s]'",
                        c->sections[i].line, name);
    if (c->nsections == GR_CONFIG_MAX_ENTRIES)
        return fail(x, GR_EFORMAT, x->line, "more than %d sections: '[%s]'", GR_CONFIG_MAX_ENTRIES,
                    name);
    if (c->nsections == c->cap_sections) {
        size_t cap = c->cap_sections ? 2 * c->cap_sections : 16;
        section_rec *p = gr_realloc(c->sections, cap * sizeof *p);
        if (!p)
            return fail(x, GR_ENOMEM, x->line, "out of memory: '[%s]'", name);
        c->sections = p;
        c->cap_sections = cap;
    }
    char *copy = dup_str(name);
    if (!copy)
        return fail(x, GR_ENOMEM, x->line, "out of memory: '[%s]'", name);
    c->sections[c->nsections].name = copy;
    c->sections[c->nsections].line = x->line;
    c->nsections++;
    return 1;
}

/* A section header as inih reads it: '[' after leading space, the name up to ']'. */
static void
check_section_header(load_ctx *x, const char *line)
{
    while (*line == ' ' || *line == '\t')
        line++;
    if (*line != '[')
        return;
    const char *end = strchr(line + 1, ']');
    if (!end)
        return; /* inih reports the syntax error */
    char name[256];
    size_t n = (size_t)(end - line - 1);
    if (n >= sizeof name)
        n = sizeof name - 1;
    memcpy(name, line + 1, n);
    name[n] = '\0';
    if (!section_known(x->c, name)) {
        const char *hint = closest_name(x->c, name, NULL);
        if (hint)
            fail(x, GR_EFORMAT, x->line, "unknown section (did you mean '[%s]'?): '[%s]'", hint,
                 name);
        else
            fail(x, GR_EFORMAT, x->line, "unknown section: '[%s]'", name);
        return;
    }
    add_section(x, name);
}

/* inih's line reader: one line per call, at most num - 1 characters with its newline.
 * Returning NULL ends the parse; that is how an error here stops it. */
static char *
reader(char *str, int num, void *stream)
{
    load_ctx *x = stream;
    if (x->err != GR_OK)
        return NULL;
    int n = 0, ch = EOF;
    while (n < num - 1 && (ch = getc(x->f)) != EOF) {
        unsigned char u = (unsigned char)ch;
        if (u == '\0' || (u < 0x20 && u != '\t' && u != '\r' && u != '\n') || u == 0x7f) {
            fail(x, GR_EFORMAT, x->line + 1, "not a text file (control byte 0x%02x): '%s'", u,
                 x->c->path);
            return NULL;
        }
        str[n++] = (char)ch;
        if (ch == '\n')
            break;
    }
    if (n == 0) {
        if (ferror(x->f))
            fail(x, GR_EIO, x->line, "read error: '%s'", x->c->path);
        return NULL;
    }
    str[n] = '\0';
    x->line++;
    if (ch != '\n' && ch != EOF && n == num - 1) {
        int next = getc(x->f);
        if (next != EOF && next != '\n') {
            if (may_quote(x->c->path))
                fail(x, GR_EFORMAT, x->line, "line longer than %d characters: '%.20s...'", num - 2,
                     str);
            else
                fail(x, GR_EFORMAT, x->line,
                     "line longer than %d characters (not shown: the "
                     "file is not named *.ini): '%s'",
                     num - 2, x->c->path);
            return NULL;
        }
    }
    check_section_header(x, str);
    return x->err == GR_OK ? str : NULL;
}

static int
check_required(load_ctx *x)
{
    gr_config *c = x->c;
    for (size_t i = 0; i < c->nschema; i++) {
        const gr_key_spec *s = &c->schema[i];
        if (!(s->flags & GR_KEY_REQUIRED))
            continue;
        bool family = strchr(s->section, '*') != NULL;
        bool seen = false;
        for (size_t k = 0; k < c->nsections; k++) {
            const section_rec *sec = &c->sections[k];
            if (!section_matches(s->section, sec->name))
                continue;
            seen = true;
            if (!find_entry(c, sec->name, s->key)) {
                fail(x, GR_EINVAL, sec->line, "missing required key in [%s] (%s): '%s'", sec->name,
                     s->help ? s->help : "", s->key);
                return x->err;
            }
        }
        if (!seen && !family) {
            fail(x, GR_EINVAL, 0, "missing required section [%s] (it holds '%s'): '[%s]'",
                 s->section, s->key, s->section);
            return x->err;
        }
    }
    return GR_OK;
}

gr_config *
gr_config_create(const char *path, const gr_key_spec *schema, size_t nkeys)
{
    gr_config *c = gr_calloc(1, sizeof *c);
    if (!c) {
        gr_error(GR_ENOMEM, "out of memory: '%s'", path);
        return NULL;
    }
    c->schema = schema;
    c->nschema = nkeys;
    c->path = dup_str(strcmp(path, "-") == 0 ? "<stdin>" : path);
    if (!c->path) {
        free(c);
        gr_error(GR_ENOMEM, "out of memory: '%s'", path);
        return NULL;
    }
    load_ctx x = {.c = c};
    /* Only a regular file (path.h): a FIFO or a device would never end. stdin is the
     * user's choice; the reader bounds each line, and a byte outside text ends the parse. */
    x.f = strcmp(path, "-") == 0 ? stdin : gr_path_open(path, "config");
    if (!x.f) {
        gr_config_destroy(c);
        return NULL;
    }
    if (x.f != stdin)
        gr_outfile_protect(path); /* read by this run: no output may replace it */
    int rc = ini_parse_stream(reader, &x, handler, &x);
    if (x.f != stdin)
        fclose(x.f);
    if (rc == -2 && x.err == GR_OK)
        fail(&x, GR_ENOMEM, x.line, "out of memory while parsing: '%s'", path);
    /* inih reports the line of its first error; ours came later only if inih's is smaller. */
    if (rc > 0 && (x.err == GR_OK || rc < x.err_line)) {
        x.err = GR_OK;
        char text[84];
        if (may_quote(c->path)) {
            line_text(path, rc, text, sizeof text);
            fail(&x, GR_EFORMAT, rc, "syntax error, expected '[section]' or 'key = value': '%s'",
                 text);
        } else {
            fail(&x, GR_EFORMAT, rc,
                 "syntax error, expected '[section]' or 'key = value' (the "
                 "line is not shown: the file is not named *.ini, so it may be no config at "
                 "all): '%s'",
                 path);
        }
    }
    if (x.err == GR_OK)
        check_required(&x);
    if (x.err != GR_OK) {
        gr_config_destroy(c);
        return NULL;
    }
    return c;
}

/* ---- one key read without a schema (gr_config_peek) ---- */

typedef struct {
    FILE *f;
    const char *section, *key;
    char *value;
    size_t cap;
    int line, lines; /* the key's line; the lines read so far */
} peek_ctx;

static char *
peek_reader(char *str, int num, void *stream)
{
    peek_ctx *p = stream;
    int n = 0, ch = EOF;
    while (n < num - 1 && (ch = getc(p->f)) != EOF) {
        unsigned char u = (unsigned char)ch;
        /* no text file: the load that follows says so; reading on would only take time */
        if (u == '\0' || (u < 0x20 && u != '\t' && u != '\r' && u != '\n') || u == 0x7f)
            return NULL;
        str[n++] = (char)ch;
        if (ch == '\n')
            break;
    }
    if (n == 0)
        return NULL;
    str[n] = '\0';
    p->lines++;
    return str;
}

static int
peek_handler(void *user, const char *section, const char *key, const char *value)
{
    peek_ctx *p = user;
    if (p->line == 0 && strcmp(section, p->section) == 0 && strcmp(key, p->key) == 0) {
        snprintf(p->value, p->cap, "%s", value);
        p->line = p->lines;
    }
    return 1;
}

int
gr_config_peek(const char *path, const char *section, const char *key, char *value, size_t cap,
               int *line)
{
    value[0] = '\0';
    *line = 0;
    if (strcmp(path, "-") == 0)
        return GR_OK; /* a stream is read once, by the load that follows */
    peek_ctx p = {.section = section, .key = key, .value = value, .cap = cap};
    if (!(p.f = gr_path_open(path, "config")))
        return gr_error_code();
    /* a syntax error is the load's to report, with its line; what came before it counts */
    ini_parse_stream(peek_reader, &p, peek_handler, &p);
    fclose(p.f);
    *line = p.line;
    return GR_OK;
}

void
gr_config_destroy(gr_config *c)
{
    if (!c)
        return;
    for (size_t i = 0; i < c->nentries; i++) {
        free(c->entries[i].section);
        free(c->entries[i].key);
        free(c->entries[i].text);
    }
    for (size_t i = 0; i < c->nsections; i++)
        free(c->sections[i].name);
    free(c->entries);
    free(c->sections);
    free(c->path);
    free(c);
}

const char *
gr_config_path(const gr_config *c)
{
    return c->path;
}

bool
gr_config_has(const gr_config *c, const char *section, const char *key)
{
    return find_entry(c, section, key) != NULL;
}

int
gr_config_line(const gr_config *c, const char *section, const char *key)
{
    const entry *e = find_entry(c, section, key);
    return e ? e->line : 0;
}

/* The entry for a getter, checked for presence and type. */
static int
get(const gr_config *c, const char *section, const char *key, gr_key_type type, const entry **out)
{
    const entry *e = find_entry(c, section, key);
    if (!e)
        return gr_error(GR_EINVAL, "%s: missing key in [%s]: '%s'", c->path, section, key);
    if (e->spec->type != type)
        return gr_error(GR_EINVAL, "%s:%d: internal error, key read as the wrong type: '%s'",
                        c->path, e->line, key);
    *out = e;
    return GR_OK;
}

int
gr_config_real(const gr_config *c, const char *section, const char *key, double *out)
{
    const entry *e = NULL;
    int rc = get(c, section, key, GR_KEY_REAL, &e);
    if (rc == GR_OK)
        *out = e->num;
    return rc;
}

int
gr_config_int(const gr_config *c, const char *section, const char *key, int *out)
{
    const entry *e = NULL;
    int rc = get(c, section, key, GR_KEY_INT, &e);
    if (rc == GR_OK)
        *out = (int)e->num;
    return rc;
}

int
gr_config_choice(const gr_config *c, const char *section, const char *key, int *out)
{
    const entry *e = NULL;
    int rc = get(c, section, key, GR_KEY_CHOICE, &e);
    if (rc == GR_OK)
        *out = e->choice;
    return rc;
}

int
gr_config_text(const gr_config *c, const char *section, const char *key, const char **out)
{
    const entry *e = NULL;
    int rc = get(c, section, key, GR_KEY_TEXT, &e);
    if (rc == GR_OK)
        *out = e->text;
    return rc;
}

size_t
gr_config_family(const gr_config *c, const char *family, const char **names, size_t max)
{
    size_t n = 0;
    for (size_t i = 0; i < c->nsections; i++) {
        if (!section_matches(family, c->sections[i].name))
            continue;
        if (n < max)
            names[n] = c->sections[i].name;
        n++;
    }
    return n;
}

void
gr_config_schema_write(FILE *f, const gr_key_spec *schema, size_t nkeys)
{
    fprintf(f, "%-14s %-36s %-7s %-10s %s\n", "section", "key", "type", "required",
            "range and meaning");
    for (size_t i = 0; i < nkeys; i++) {
        const gr_key_spec *k = &schema[i];
        const char *type = k->type == GR_KEY_REAL     ? "real"
                           : k->type == GR_KEY_INT    ? "int"
                           : k->type == GR_KEY_CHOICE ? "choice"
                                                      : "text";
        char range[96] = "";
        if (k->type == GR_KEY_REAL || k->type == GR_KEY_INT)
            snprintf(range, sizeof range, "%c%g, %g%c ", (k->flags & GR_KEY_MIN_OPEN) ? '(' : '[',
                     k->min, k->max, (k->flags & GR_KEY_MAX_OPEN) ? ')' : ']');
        else if (k->type == GR_KEY_CHOICE)
            snprintf(range, sizeof range, "%s ", k->choices);
        fprintf(f, "%-14s %-36s %-7s %-10s %s%s\n", k->section, k->key, type,
                (k->flags & GR_KEY_REQUIRED) ? "required" : "optional", range, k->help);
    }
}
