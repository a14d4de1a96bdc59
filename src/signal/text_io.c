/* src/signal/text_io.c: delimited text recordings, as rig software exports them.
 *
 * Accepted: '#' comment lines and blank lines anywhere; an optional header row (a first
 * content line that is not all numbers) whose first name "time", "t" or "time_s" (or
 * starting "time", any case) marks a time column in seconds; fields separated by
 * semicolons, else commas, else tabs, else runs of spaces (decided on the first content
 * line); LF or CRLF endings; a UTF-8 byte order mark at the start is skipped. Every data
 * row must have the header's field count. Where the separator is not a comma, a comma in a
 * number is its decimal point ("1,25;-0,5", as exports in German or French locales write it).
 *
 * The file is read twice: on open a first pass checks every line and keeps only counts
 * (rows, first and last time), so that a NaN, an unparsable number or a ragged row is
 * refused with its line before any analysis, in constant memory; reading then parses the
 * same lines again in blocks, and refuses a value beyond GR_REC_SAMPLE_MAX_ABS after its
 * channel's scale (which only the reader knows) with its line. With a time column the rate
 * is (rows - 1) / (t_last - t_first), and on the second pass every step must be within a
 * quarter of a sample of 1 / fs and every time within half a sample of the grid
 * t_first + i / fs (a dropped or repeated sample is refused, with its line).
 */
#include "source.h"

#include "gearrig/alloc.h"
#include "gearrig/error.h"
#include "gearrig/path.h"
#include "gearrig/recording.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define TEXT_LINE_MAX 65536
#define TEXT_MAX_COLUMNS 64

typedef struct {
    gr_source base;
    FILE *f;
    char *path;
    char *line;
    char delim;       /* ',', ';', '\t', or ' ' for runs of blanks */
    int ncols;        /* fields a row, time included */
    bool has_time;
    bool has_header;
    long lineno;
    long long row;    /* data rows read on this pass */
    double t0_s;      /* first time [s] */
    double t_prev_s;  /* time of the row before [s] */
    double fs_hz;
} text_source;

bool
gr_source_is_text(const char *path)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash))
        return false;
    static const char *const ext[] = {".csv", ".txt", ".tsv", ".dat"};
    for (size_t i = 0; i < sizeof ext / sizeof ext[0]; i++)
        if (strcasecmp(dot, ext[i]) == 0)
            return true;
    return false;
}

/* The next line, without its end; 0 at the end of the file, 1 for a line, or an error. */
static int
next_line(text_source *t, int *status)
{
    *status = GR_OK;
    /* Byte by byte rather than fgets, whose length strlen would take: a NUL byte in a line
     * would hide the rest of it (and the length check with it) instead of being refused
     * below as a control byte. */
    size_t n = 0;
    int ch;
    while (n < TEXT_LINE_MAX - 1 && (ch = getc_unlocked(t->f)) != EOF) {
        t->line[n++] = (char)ch;
        if (ch == '\n')
            break;
    }
    t->line[n] = '\0';
    if (n == 0) {
        if (ferror(t->f))
            *status = gr_error(GR_EIO, "%s: read error after line %ld", t->path, t->lineno);
        return 0;
    }
    t->lineno++;
    /* Excel's "CSV UTF-8" starts with a byte order mark, which would hide the time column's
     * name (or make the first number unparsable): drop it from the first line. */
    if (t->lineno == 1 && n >= 3 && memcmp(t->line, "\xEF\xBB\xBF", 3) == 0) {
        memmove(t->line, t->line + 3, n - 2); /* the NUL too */
        n -= 3;
        if (n == 0)
            return 1;
    }
    if (n == TEXT_LINE_MAX - 1 && t->line[n - 1] != '\n') {
        *status = gr_error(GR_EFORMAT, "%s:%ld: line longer than %d characters", t->path,
                           t->lineno, TEXT_LINE_MAX - 2);
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        unsigned char u = (unsigned char)t->line[i];
        if (u == 0 || (u < 0x20 && u != '\t' && u != '\r' && u != '\n') || u == 0x7f) {
            *status = gr_error(GR_EFORMAT, "%s:%ld: not a text file (control byte 0x%02x)",
                               t->path, t->lineno, u);
            return 0;
        }
    }
    while (n > 0 && (t->line[n - 1] == '\n' || t->line[n - 1] == '\r'))
        t->line[--n] = '\0';
    return 1;
}

static bool
is_blank_or_comment(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return *s == '\0' || *s == '#';
}

/* Split the line in place into at most max fields; returns the count (max + 1 if more). */
static int
split(char *s, char delim, char **fields, int max)
{
    int n = 0;
    if (delim == ' ') {
        char *p = s;
        for (;;) {
            while (*p == ' ' || *p == '\t')
                p++;
            if (!*p)
                break;
            if (n == max)
                return max + 1;
            fields[n++] = p;
            while (*p && *p != ' ' && *p != '\t')
                p++;
            if (*p)
                *p++ = '\0';
        }
        return n;
    }
    char *p = s;
    for (;;) {
        if (n == max)
            return max + 1;
        fields[n++] = p;
        char *d = strchr(p, delim);
        if (!d)
            break;
        *d = '\0';
        p = d + 1;
    }
    return n;
}

static char *
trim(char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '"')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '"'))
        s[--n] = '\0';
    return s;
}

typedef enum { NUM_OK, NUM_BAD, NUM_NONFINITE } num_status;

static num_status
parse_number(char *field, char delim, double *out)
{
    char *s = trim(field);
    if (delim != ',')
        for (char *p = s; *p; p++)
            if (*p == ',')
                *p = '.';
    if (!*s)
        return NUM_BAD;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end)
        return NUM_BAD;
    if (!isfinite(v))
        return NUM_NONFINITE;
    *out = v;
    return NUM_OK;
}

static bool
is_time_name(const char *name)
{
    return strcasecmp(name, "t") == 0 || strncasecmp(name, "time", 4) == 0;
}

/* Parse one data row (t->line) into vals[ncols]; an error names the line and column. */
static int
parse_row(text_source *t, double *vals)
{
    char *fields[TEXT_MAX_COLUMNS + 1];
    int n = split(t->line, t->delim, fields, TEXT_MAX_COLUMNS);
    if (n != t->ncols)
        return gr_error(GR_EFORMAT, "%s:%ld: ragged row: %s%d fields where the %s has %d",
                        t->path, t->lineno, n > TEXT_MAX_COLUMNS ? "more than " : "",
                        n > TEXT_MAX_COLUMNS ? TEXT_MAX_COLUMNS : n,
                        t->has_header ? "header" : "first row", t->ncols);
    for (int i = 0; i < n; i++) {
        num_status st = parse_number(fields[i], t->delim, &vals[i]);
        if (st == NUM_NONFINITE)
            return gr_error(GR_EFORMAT, "%s:%ld: column %d is not a finite number: '%s'",
                            t->path, t->lineno, i + 1, trim(fields[i]));
        if (st == NUM_BAD)
            return gr_error(GR_EFORMAT, "%s:%ld: column %d is not a number: '%s'", t->path,
                            t->lineno, i + 1, trim(fields[i]));
    }
    return GR_OK;
}

/* The first content line decides the delimiter, the columns and whether there is a
 * header; returns GR_OK with t->ncols set and, when it is data, *first_is_data. */
static int
read_layout(text_source *t, bool *first_is_data)
{
    int st;
    for (;;) {
        if (!next_line(t, &st)) {
            if (st != GR_OK)
                return st;
            return gr_error(GR_EFORMAT, "%s: no data rows (the file is empty or all comments)",
                            t->path);
        }
        if (!is_blank_or_comment(t->line))
            break;
    }
    t->delim = strchr(t->line, ';') ? ';' : strchr(t->line, ',') ? ','
               : strchr(t->line, '\t') ? '\t' : ' ';
    char copy[TEXT_LINE_MAX];
    memcpy(copy, t->line, strlen(t->line) + 1);
    char *fields[TEXT_MAX_COLUMNS + 1];
    int n = split(copy, t->delim, fields, TEXT_MAX_COLUMNS);
    if (n > TEXT_MAX_COLUMNS)
        return gr_error(GR_EFORMAT, "%s:%ld: more than %d columns", t->path, t->lineno,
                        TEXT_MAX_COLUMNS);
    bool all_numbers = true;
    for (int i = 0; i < n; i++) {
        double v;
        if (parse_number(fields[i], t->delim, &v) == NUM_BAD)
            all_numbers = false;
    }
    t->ncols = n;
    *first_is_data = all_numbers;
    t->has_header = !all_numbers;
    t->has_time = !all_numbers && is_time_name(trim(fields[0]));
    if (t->has_time && n < 2)
        return gr_error(GR_EFORMAT, "%s:%ld: a time column and no data column", t->path,
                        t->lineno);
    return GR_OK;
}

static int
text_read(gr_source *base, double *buf, size_t max, size_t *got)
{
    text_source *t = (text_source *)base;
    int nd = base->info.channels, st;
    double vals[TEXT_MAX_COLUMNS];
    size_t n = 0;
    while (n < max && next_line(t, &st)) {
        if (is_blank_or_comment(t->line))
            continue;
        if ((st = parse_row(t, vals)) != GR_OK)
            return st;
        int off = t->has_time ? 1 : 0;
        for (int i = 0; base->scale && i < nd; i++)
            if (base->scale[i] != 0 && !(fabs(vals[off + i] * base->scale[i])
                                         <= GR_REC_SAMPLE_MAX_ABS))
                return gr_error(GR_EFORMAT, "%s:%ld: column %d is beyond +-%g after its scale "
                                "%g (no accelerometer reads that): '%.17g'", t->path, t->lineno,
                                off + i + 1, GR_REC_SAMPLE_MAX_ABS, base->scale[i], vals[off + i]);
        if (t->has_time) {
            /* A step a quarter of a sample off the mean step is a dropped or repeated sample
             * (rounding the times to 6 decimals at 4096 Hz moves a step by 0.4 %), and half
             * a sample off the uniform grid is a drift no rounding explains. */
            double expect = t->t0_s + (double)t->row / t->fs_hz;
            if (t->row > 0 && fabs(vals[0] - t->t_prev_s - 1.0 / t->fs_hz) > 0.25 / t->fs_hz)
                return gr_error(GR_EFORMAT, "%s:%ld: time step %.9g s is not the mean step %.9g s "
                                "(%.9g Hz): a dropped or repeated sample?", t->path, t->lineno,
                                vals[0] - t->t_prev_s, 1.0 / t->fs_hz, t->fs_hz);
            t->t_prev_s = vals[0];
            if (fabs(vals[0] - expect) > 0.5 / t->fs_hz)
                return gr_error(GR_EFORMAT, "%s:%ld: time %.9g s is off the uniform grid of "
                                "%.9g Hz (expected %.9g s): a dropped or repeated sample?",
                                t->path, t->lineno, vals[0], t->fs_hz, expect);
        }
        memcpy(buf + n * (size_t)nd, vals + off, (size_t)nd * sizeof *buf);
        n++;
        t->row++;
    }
    if (st != GR_OK)
        return st;
    *got = n;
    return GR_OK;
}

static void
text_close(gr_source *base)
{
    text_source *t = (text_source *)base;
    if (!t)
        return;
    if (t->f)
        fclose(t->f);
    free(t->line);
    free(t->path);
    free(t);
}

gr_source *
gr_text_source_open(const char *path)
{
    text_source *t = gr_calloc(1, sizeof *t);
    if (!t || !(t->path = gr_strdup(path)) || !(t->line = gr_malloc(TEXT_LINE_MAX))) {
        if (t)
            free(t->path);
        free(t);
        gr_error(GR_ENOMEM, "out of memory: '%s'", path);
        return NULL;
    }
    t->base.read = text_read;
    t->base.close = text_close;
    if (!(t->f = gr_file_open(path, "recording"))) {
        text_close(&t->base);
        return NULL;
    }
    /* First pass: check every row, count them, note the first and last time. */
    bool first_is_data = false;
    int st = read_layout(t, &first_is_data);
    long long rows = 0;
    double vals[TEXT_MAX_COLUMNS], t_first = 0, t_prev = 0, step1 = 0;
    long prev_line = 0;
    while (st == GR_OK) {
        if (!(rows == 0 && first_is_data)) {
            if (!next_line(t, &st))
                break;
            if (is_blank_or_comment(t->line))
                continue;
        }
        first_is_data = false;
        if ((st = parse_row(t, vals)) != GR_OK)
            break;
        if (t->has_time) {
            if (rows == 0)
                t_first = vals[0];
            else if (!(vals[0] > t_prev))
                st = gr_error(GR_EFORMAT, "%s:%ld: time %.9g s does not increase (line %ld "
                              "has %.9g s)", path, t->lineno, vals[0], prev_line, t_prev);
            else if (rows == 1)
                step1 = vals[0] - t_prev;
            else if (fabs(vals[0] - t_prev - step1) > 0.25 * step1)
                st = gr_error(GR_EFORMAT, "%s:%ld: time step %.9g s differs from the first "
                              "step %.9g s: a dropped or repeated sample?", path, t->lineno,
                              vals[0] - t_prev, step1);
            t_prev = vals[0];
            prev_line = t->lineno;
        }
        rows++;
    }
    if (st == GR_OK && rows == 0)
        st = gr_error(GR_EFORMAT, "%s: no data rows (a header and nothing else)", path);
    if (st == GR_OK && t->has_time && rows < 2)
        st = gr_error(GR_EFORMAT, "%s: one row cannot give a sample rate from its time", path);
    if (st != GR_OK) {
        text_close(&t->base);
        return NULL;
    }
    gr_source_info *gi = &t->base.info;
    gi->channels = t->ncols - (t->has_time ? 1 : 0);
    gi->frames = rows;
    gi->fs_hz = t->has_time ? (double)(rows - 1) / (t_prev - t_first) : 0.0;
    t->t0_s = t_first;
    t->fs_hz = gi->fs_hz;
    if (t->ncols == 1)
        snprintf(gi->format, sizeof gi->format, "text, one column");
    else
        snprintf(gi->format, sizeof gi->format, "text, %s-separated%s",
                 t->delim == ',' ? "comma" : t->delim == ';' ? "semicolon"
                 : t->delim == '\t' ? "tab" : "space", t->has_time ? ", time column" : "");
    /* Second pass from the top: skip to the first data row. */
    rewind(t->f);
    t->lineno = 0;
    if (t->has_header) {
        while (next_line(t, &st) && is_blank_or_comment(t->line))
            ;
    }
    return &t->base;
}
