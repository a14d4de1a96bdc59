/* src/cli/options.c: table-driven option parsing for the subcommands (options.h).
 *
 * getopt_long does the scanning (GNU permutation, unique prefixes of long names, "--"
 * ends the options); this file turns a command's table into getopt's, checks every value
 * against its entry, and writes it into the command's options struct. Each value is checked
 * as text first (gr_config_parse_real: a number is written as in a config) and as a double
 * against the range second, so no value is ever cast before it is known to fit.
 */
#include "options.h"

#include "cli.h"

#include "gearrig/config.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define MAX_OPTS 64

static bool
in_range(const cli_option *o, double v)
{
    bool lo = (o->flags & CLI_MIN_OPEN) ? v > o->min : v >= o->min;
    bool hi = (o->flags & CLI_MAX_OPEN) ? v < o->max : v <= o->max;
    return lo && hi;
}

/* "hard|soft" as "hard or soft", "peak|rms|psd" as "peak, rms or psd". */
static void
choice_words(const char *choices, char *buf, size_t cap)
{
    size_t n = 0, bars = 0;
    for (const char *p = choices; *p; p++)
        bars += *p == '|';
    buf[0] = '\0';
    for (const char *p = choices; *p && n + 4 < cap; p++) {
        if (*p != '|') {
            buf[n++] = *p;
            continue;
        }
        const char *sep = --bars ? ", " : " or ";
        for (; *sep && n + 1 < cap; sep++)
            buf[n++] = *sep;
    }
    buf[n] = '\0';
}

/* The value of option o as text: checked and stored at base + o->offset. */
static int
store(const char *cmd, const cli_option *o, const char *text, char *base)
{
    void *field = base + o->offset;
    double v = 0.0;
    switch (o->kind) {
    case CLI_FLAG: *(bool *)field = true; return CLI_EXIT_OK;
    case CLI_STRING: *(const char **)field = text; return CLI_EXIT_OK;
    case CLI_CHOICE: {
        int i = gr_config_choice_index(o->choices, text);
        if (i < 0) {
            char words[256];
            choice_words(o->choices, words, sizeof words);
            return cli_usage_error(cmd, "--%s must be %s: '%s'", o->name, words, text);
        }
        *(int *)field = i;
        return CLI_EXIT_OK;
    }
    case CLI_INT:
        /* The range is checked on the double, so 4294967297 never reaches a cast; every
         * range is far inside 2^53, where a double holds each whole number exactly. */
        if (!gr_config_parse_real(text, &v) || v != floor(v) || !in_range(o, v)) {
            if (isinf(o->max))
                return cli_usage_error(cmd, "--%s must be a whole number of at least %.0f: '%s'",
                                       o->name, o->min, text);
            return cli_usage_error(cmd, "--%s must be a whole number from %.0f to %.0f: '%s'",
                                   o->name, o->min, o->max, text);
        }
        *(long *)field = (long)v;
        return CLI_EXIT_OK;
    case CLI_REAL:
        if (!gr_config_parse_real(text, &v))
            return cli_usage_error(cmd, "--%s needs a number: '%s'", o->name, text);
        if (!in_range(o, v))
            return cli_usage_error(cmd, "--%s must be a number in %c%g, %g%c: '%s'", o->name,
                                   (o->flags & CLI_MIN_OPEN) ? '(' : '[', o->min, o->max,
                                   (o->flags & CLI_MAX_OPEN) ? ')' : ']', text);
        *(double *)field = v;
        return CLI_EXIT_OK;
    case CLI_HELP_ONLY: break;
    }
    return CLI_EXIT_OK;
}

int
cli_opts_parse(const cli_command *c, int argc, char **argv, void *dest, int *first)
{
    struct option lo[MAX_OPTS + 3];
    char shorts[2 * MAX_OPTS + 4] = ":h";
    size_t nl = 0, ns = 2;
    for (size_t i = 0; i < c->nopts && nl < MAX_OPTS; i++) {
        const cli_option *o = &c->opts[i];
        if (o->kind == CLI_HELP_ONLY)
            continue;
        int arg = o->kind == CLI_FLAG ? no_argument : required_argument;
        lo[nl++] = (struct option){o->name, arg, NULL, 256 + (int)i};
        if (o->short_name) {
            shorts[ns++] = o->short_name;
            if (arg == required_argument)
                shorts[ns++] = ':';
        }
    }
    shorts[ns] = '\0';
    lo[nl++] = (struct option){"help", no_argument, NULL, 'h'};
    lo[nl++] = (struct option){"version", no_argument, NULL, 256 + MAX_OPTS};
    lo[nl] = (struct option){NULL, 0, NULL, 0};
    optind = 1;
    opterr = 0;
    int ch;
    while ((ch = getopt_long(argc, argv, shorts, lo, NULL)) != -1) {
        const cli_option *o = NULL;
        if (ch == 'h')
            return cli_usage(c, CLI_EXIT_OK);
        if (ch == 256 + MAX_OPTS)
            return cli_version();
        if (ch == ':')
            return cli_usage_error(c->name, "option needs a value: '%s'", argv[optind - 1]);
        if (ch >= 256 && ch < 256 + (int)c->nopts)
            o = &c->opts[ch - 256];
        for (size_t i = 0; !o && ch != '?' && i < c->nopts; i++)
            if (c->opts[i].short_name == ch && c->opts[i].kind != CLI_HELP_ONLY)
                o = &c->opts[i];
        if (!o)
            return cli_usage_error(c->name, "unknown option: '%s'", argv[optind - 1]);
        int rc = store(c->name, o, optarg, dest);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    *first = optind;
    return CLI_OPTS_GO;
}

void
cli_opts_help(const cli_command *c, int width)
{
    for (size_t i = 0; i < c->nopts; i++) {
        const cli_option *o = &c->opts[i];
        if (o->flags & CLI_HIDDEN)
            continue;
        char label[128];
        if (o->label)
            snprintf(label, sizeof label, "%s", o->label);
        else
            snprintf(label, sizeof label, "--%s", o->name);
        int len = (int)strlen(label);
        if (!o->help || !*o->help) {
            printf("  %s\n", label);
            continue;
        }
        printf("  %s%*s", label, len + 2 > width ? 2 : width - len, "");
        for (const char *p = o->help; *p; p++) {
            putchar(*p);
            if (*p == '\n' && p[1])
                printf("  %*s", width, "");
        }
        putchar('\n');
    }
}

/* The option's --name stands as a word in another entry's label ("--from A --to B"). */
static bool
shown_by_another(const cli_command *c, const cli_option *o)
{
    char flag[64];
    size_t n = (size_t)snprintf(flag, sizeof flag, "--%s", o->name);
    for (size_t i = 0; i < c->nopts; i++) {
        const char *l = c->opts[i].label;
        for (const char *p = l; &c->opts[i] != o && p && (p = strstr(p, flag)); p += n)
            if ((p == l || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
                return true;
    }
    return false;
}

/* The option as the synopsis shows it: "--name VALUE" from its label ("-o DIR" for "-o,
 * --output DIR"), a choice's words, a flag's long name. */
static void
synopsis_word(const cli_option *o, char *buf, size_t cap)
{
    static const char *const metavar[] = {[CLI_INT] = "N", [CLI_REAL] = "X", [CLI_STRING] = "S"};
    const char *label = o->label ? o->label : "";
    if (o->kind == CLI_FLAG)
        snprintf(buf, cap, "--%s", o->name);
    else if (o->short_name && strchr(label, ' '))
        snprintf(buf, cap, "-%c%s", o->short_name, strrchr(label, ' '));
    else if (o->kind == CLI_CHOICE)
        snprintf(buf, cap, "--%s %s", o->name, o->choices);
    else if (strchr(label, ' '))
        snprintf(buf, cap, "%s", label);
    else
        snprintf(buf, cap, "--%s %s", o->name, metavar[o->kind]);
}

void
cli_opts_synopsis(const cli_command *c)
{
    int indent = printf("usage: gearrig %s", c->name) + 1, col = indent - 1;
    if (c->operands)
        col += printf(" %s", c->operands);
    for (size_t i = 0; i < c->nopts; i++) {
        const cli_option *o = &c->opts[i];
        if (o->kind == CLI_HELP_ONLY || shown_by_another(c, o))
            continue;
        char word[160], text[164];
        synopsis_word(o, word, sizeof word);
        int len = snprintf(text, sizeof text, (o->flags & CLI_REQUIRED) ? "%s" : "[%s]", word);
        if (col + 1 + len > 88)
            col = printf("\n%*s", indent - 1, "") - 1;
        col += printf(" %s", text);
    }
    putchar('\n');
    for (const char *p = c->forms; p && *p;) {
        const char *end = strchr(p, '\n');
        int len = end ? (int)(end - p) : (int)strlen(p);
        printf("       gearrig %s %.*s\n", c->name, len, p);
        p += len + (end != NULL);
    }
}

int
cli_usage(const cli_command *c, int status)
{
    if (status != CLI_EXIT_OK)
        return cli_usage_error(c->name, "%s", c->expected);
    cli_opts_synopsis(c);
    printf("\n%s\n", c->about);
    cli_opts_help(c, c->width);
    return CLI_EXIT_OK;
}

int
cli_check_csv(const char *cmd, const char *csv, bool json)
{
    if (!csv)
        return CLI_EXIT_OK;
    if (csv[0] == '\0')
        return cli_usage_error(cmd, "--csv needs a file name ('-' for stdout): '%s'", csv);
    if (json && gr_outfile_is_stdout(csv))
        return cli_usage_error(cmd, "--csv - and --json both want stdout: '%s'", csv);
    return CLI_EXIT_OK;
}
