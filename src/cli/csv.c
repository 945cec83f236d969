/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * CSV lines (the rule is in csv.h): data rows into doubles, strictly, and
 * the header row's names. Every function works on a line [ls, le) that is
 * not NUL-terminated (it lies in input.c's block buffer), so nothing here
 * may read past le.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "csv.h"
#include "num.h"

#define WS CLI_CSV_BLANKS

int cli_csv_content(const char *ls, const char *le)
{
    while (ls < le && (*ls == ' ' || *ls == '\t'))
        ls++;
    return ls < le && *ls != '#';
}

char cli_csv_sep(const char *ls, const char *le)
{
    size_t n = (size_t)(le - ls);
    if (memchr(ls, ',', n))
        return ',';
    if (memchr(ls, ';', n))
        return ';';
    if (memchr(ls, '\t', n))
        return '\t';
    return WS;
}

static int is_blank(char c, char sep)
{
    return c == ' ' || (c == '\t' && sep != '\t');
}

static const char *skip_blanks(const char *p, const char *le, char sep)
{
    while (p < le && is_blank(*p, sep))
        p++;
    return p;
}

/* The end of the field that starts at p: the next separator (or blank,
 * in a blank-separated line) or the line's end, trailing blanks trimmed. */
static const char *field_end(const char *p, const char *le, char sep)
{
    const char *e = p;
    if (sep == WS) {
        while (e < le && !is_blank(*e, sep))
            e++;
        return e;
    }
    while (e < le && *e != sep)
        e++;
    while (e > p && is_blank(e[-1], sep))
        e--;
    return e;
}

size_t cli_csv_fields(const char *ls, const char *le, char sep)
{
    size_t k = 0;
    const char *p = ls;
    if (sep != WS) {
        for (k = 1; p < le; p++)
            k += *p == sep;
        return k;
    }
    for (;;) {
        p = skip_blanks(p, le, sep);
        if (p == le)
            return k;
        k++;
        p = field_end(p, le, sep);
    }
}

static const char *sep_name(char sep)
{
    return sep == ',' ? "','" : sep == ';' ? "';'" : sep == '\t' ? "a tab" : "blanks";
}

/* A field that is not one number. When it holds something that looks like
 * another separator (or a blank between two tokens), the message says
 * which separator the file has, so that a mixed row is explained. */
static int bad_field(const cli_csv_ctx *c, size_t lineno, size_t field, const char *fs,
                     const char *fe)
{
    if (c->quiet)
        return CLI_INPUT;
    char tok[64];
    cli_token(fs, (size_t)(fe - fs), tok);
    int mixed = 0;
    for (const char *q = fs; q < fe; q++)
        mixed |= *q == ',' || *q == ';' || *q == '\t' || *q == ' ';
    if (mixed)
        cli_error_at(c->name, lineno, field,
                     "not one number: '%s' (the separator is %s, as on line %zu)", tok,
                     sep_name(c->sep), c->sep_line);
    else
        cli_error_at(c->name, lineno, field, "not a number: '%s'", tok);
    return CLI_INPUT;
}

static int not_finite(const cli_csv_ctx *c, size_t lineno, size_t field, const char *fs,
                      const char *fe)
{
    if (c->quiet)
        return CLI_INPUT;
    char tok[64];
    const char *q = fs + (fs < fe && (*fs == '+' || *fs == '-'));
    cli_token(fs, (size_t)(fe - fs), tok);
    if (q < fe && ((*q >= '0' && *q <= '9') || *q == '.'))
        cli_error_at(c->name, lineno, field, "number out of range: '%s'", tok);
    else
        cli_error_at(c->name, lineno, field, "not a finite number: '%s'", tok);
    return CLI_INPUT;
}

int cli_csv_row(const cli_csv_ctx *c, size_t lineno, const char *ls, const char *le, double *out)
{
    const char sep = c->sep;
    const char *p = ls;
    size_t k = 0;
    for (;;) {
        p = skip_blanks(p, le, sep);
        if (sep == WS && p == le)
            break;
        if (p == le || *p == sep) {
            if (!c->quiet)
                cli_error_at(c->name, lineno, k + 1, "empty field");
            return CLI_INPUT;
        }
        if (k == c->expect)
            break; /* one field too many: counted below */
        const char *fs = p, *fe = field_end(p, le, sep);
        double v;
        const char *q = cli_parse_double(fs, fe, &v);
        if (q != fe)
            return bad_field(c, lineno, k + 1, fs, fe);
        if (!isfinite(v) && !(c->allow_nan && isnan(v)))
            return not_finite(c, lineno, k + 1, fs, fe);
        out[k++] = v;
        p = skip_blanks(fe, le, sep);
        if (p == le)
            break;
        if (sep != WS)
            p++; /* field_end stopped at the separator */
    }
    if ((k != c->expect || p != le) && c->quiet)
        return CLI_INPUT;
    if (k != c->expect || p != le) {
        size_t found = cli_csv_fields(ls, le, sep);
        size_t col = found > c->expect ? c->expect + 1 : found + 1;
        cli_error_at(c->name, lineno, col, "expected %zu field%s (as on line %zu%s), found %zu",
                     c->expect, c->expect == 1 ? "" : "s", c->expect_line,
                     c->expect_header ? ", the header" : "", found);
        return CLI_INPUT;
    }
    return CLI_OK;
}

/* ---- the header row ---- */

typedef struct span {
    const char *s;
    size_t len;
    int quoted;
} span;

/* After a field's text: past anything up to the next separator. */
static const char *to_separator(const char *p, const char *le, char sep)
{
    while (p < le && !(sep == WS ? is_blank(*p, sep) : *p == sep))
        p++;
    return p;
}

/* Splits a line into fields, honouring "double quotes" ("" inside = ").
 * Returns the count, fills at most max spans. */
static size_t split_fields(const char *ls, const char *le, char sep, span *f, size_t max)
{
    size_t k = 0;
    const char *p = ls;
    for (;;) {
        p = skip_blanks(p, le, sep);
        if (sep == WS && p == le)
            return k;
        span sp = {p, 0, 0};
        if (p < le && *p == '"') {
            const char *q = p + 1;
            while (q < le && !(*q == '"' && !(q + 1 < le && q[1] == '"')))
                q += (*q == '"') ? 2 : 1;
            if (q > le)
                q = le;
            sp.s = p + 1;
            sp.len = (size_t)(q - p - 1);
            sp.quoted = 1;
            p = to_separator(q < le ? q + 1 : le, le, sep);
        } else {
            const char *e = field_end(p, le, sep);
            sp.len = (size_t)(e - p);
            p = to_separator(e, le, sep);
        }
        if (k < max)
            f[k] = sp;
        k++;
        p = skip_blanks(p, le, sep);
        if (p == le)
            return k;
        if (sep != WS)
            p++;
        if (sep != WS && p == le) {
            if (k < max)
                f[k] = (span){p, 0, 0};
            return k + 1;
        }
    }
}

static int is_number(const span *f)
{
    double v;
    return !f->quoted && f->len > 0 && cli_parse_double(f->s, f->s + f->len, &v) == f->s + f->len;
}

static char *copy_name(const span *f)
{
    char *s = malloc(f->len + 1);
    if (!s)
        return NULL;
    size_t k = 0;
    for (size_t i = 0; i < f->len; i++) {
        s[k++] = f->s[i];
        if (f->quoted && f->s[i] == '"' && i + 1 < f->len && f->s[i + 1] == '"')
            i++;
    }
    s[k] = '\0';
    return s;
}

int cli_csv_header(const char *ls, const char *le, char sep, int decide, char ***names_out,
                   size_t *n_out)
{
    *names_out = NULL;
    size_t n = split_fields(ls, le, sep, NULL, 0);
    span *f = malloc((n ? n : 1) * sizeof *f);
    if (!f)
        return CLI_INTERNAL;
    split_fields(ls, le, sep, f, n);
    for (size_t i = 0; decide && i < n; i++)
        if (is_number(&f[i])) {
            free(f);
            return CLI_OK;
        }
    char **names = calloc(n ? n : 1, sizeof *names);
    if (!names) {
        free(f);
        return CLI_INTERNAL;
    }
    for (size_t i = 0; i < n; i++)
        if (!(names[i] = copy_name(&f[i]))) {
            for (size_t k = 0; k < i; k++)
                free(names[k]);
            free(names);
            free(f);
            return CLI_INTERNAL;
        }
    free(f);
    *names_out = names;
    *n_out = n;
    return CLI_OK;
}
