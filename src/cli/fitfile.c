/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * A saved fit as input: recognition (--from-fit, or a CSV header naming a
 * fit's columns), checks (columns, order, increasing parameters, the
 * closing repeat of a closed fit), and the spline built from the file's
 * derivatives (see fitfile.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "data.h"
#include "fitfile.h"

/* Whether name is "dJ_" followed by base. */
static int is_deriv_name(const char *name, int j, const char *base)
{
    char prefix[16];
    int k = snprintf(prefix, sizeof prefix, "d%d_", j);
    return k > 0 && strncmp(name, prefix, (size_t)k) == 0 && strcmp(name + k, base) == 0;
}

/* Whether the header names the columns of a fit of dimension d and order
 * K: P, C1..Cd, then dJ_C1..dJ_Cd for J = 1..K (C nonempty). */
static int names_match(char *const *names, size_t d, int K)
{
    for (size_t c = 1; c <= d; c++)
        if (!names[c][0])
            return 0;
    for (int j = 1; j <= K; j++)
        for (size_t c = 1; c <= d; c++)
            if (!is_deriv_name(names[(size_t)j * d + c], j, names[c]))
                return 0;
    return 1;
}

/* The layout of a CSV header that names a fit's columns: *d and *K; 0 if
 * it names none (the smallest d that fits is taken). */
static int names_layout(const cli_table *t, size_t *d, int *K)
{
    if (t->binary || !t->names || t->cols < 3)
        return 0;
    for (size_t dd = 1; 1 + 2 * dd <= t->cols; dd++) {
        if ((t->cols - 1) % dd)
            continue;
        size_t k1 = (t->cols - 1) / dd;
        if (k1 - 1 > L1S_MAX_ORDER)
            continue;
        if (names_match(t->names, dd, (int)(k1 - 1))) {
            *d = dd;
            *K = (int)(k1 - 1);
            return 1;
        }
    }
    return 0;
}

/* Whether name is "dJ_" (J >= 1) followed by something: a derivative
 * column's name as fit writes it. */
static int deriv_like(const char *name)
{
    if (name[0] != 'd' || name[1] < '1' || name[1] > '9')
        return 0;
    const char *s = name + 2;
    while (*s >= '0' && *s <= '9')
        s++;
    return s[0] == '_' && s[1];
}

/* A header that is a fit's with a last column "piece" (fit --corners or
 * --gaps wrote it). */
static int piece_layout(const cli_table *t)
{
    if (t->binary || !t->names || t->cols < 4 || strcmp(t->names[t->cols - 1], "piece") != 0)
        return 0;
    cli_table head = *t;
    head.cols--;
    size_t d;
    int K;
    return names_layout(&head, &d, &K);
}

/* A diagnostic about the table as a whole: at its header (CSV with one),
 * its first data row (CSV), or the file (binary). */
static void table_note(const cli_table *t, size_t col, const char *msg)
{
    if (t->binary)
        cli_error("%s: %s", t->name, msg);
    else if (t->header_line)
        cli_error_at(t->name, t->header_line, col + 1, "%s", msg);
    else
        cli_error_at(t->name, t->line[0], 1, "%s", msg);
}

/* The fit's layout: from the header's names, else from --order. */
static int layout(const cli_opts *o, const cli_table *t, size_t *d, int *K)
{
    char msg[512];
    if (names_layout(t, d, K)) {
        if (o->order_set && o->order != *K) {
            snprintf(msg, sizeof msg,
                     "the saved fit's columns hold D^0..D^%d (order %d), not --order %d", *K, *K,
                     o->order);
            table_note(t, t->cols - 1, msg);
            return CLI_INPUT;
        }
        return CLI_OK;
    }
    if (!o->order_set) {
        table_note(t, 0,
                   t->names ? "--from-fit: the header does not name a fit's columns (u, x.., "
                              "d1_x.., ..): give --order K"
                            : "--from-fit: the input does not name its columns: give --order K "
                              "(the columns are the parameter, then D^0..D^K)");
        return CLI_INPUT;
    }
    size_t k1 = (size_t)o->order + 1;
    if (t->cols < 1 + k1 || (t->cols - 1) % k1) {
        snprintf(msg, sizeof msg,
                 "--from-fit: %zu columns are not a fit of order %d (1 + %zu d: the parameter, "
                 "then D^0..D^%d of d coordinates)",
                 t->cols, o->order, k1, o->order);
        table_note(t, 0, msg);
        return CLI_INPUT;
    }
    *d = (t->cols - 1) / k1;
    *K = o->order;
    return CLI_OK;
}

/* Increasing parameters, enough rows, and a closed fit's closing repeat. */
static int check_rows(const cli_opts *o, const cli_table *t, char *const *names)
{
    size_t n = t->rows, w = t->cols;
    const double *v = t->v;
    size_t need = o->closed ? 3 : 2;
    if (n < need) {
        cli_table_error(
            t, n - 1, CLI_NO_COL, "too few rows: %zu (a saved%s fit has at least %zu%s)", n,
            o->closed ? " closed" : "", need, o->closed ? ", the closing repeat included" : "");
        return CLI_INPUT;
    }
    char a[32], b[32], where[48];
    for (size_t i = 1; i < n; i++)
        if (!(v[i * w] > v[(i - 1) * w])) {
            cli_table_error(t, i, 0, "%s is not increasing: %s after %s %s", names[0],
                            cli_num(v[i * w], a), cli_num(v[(i - 1) * w], b),
                            cli_table_where(t, i - 1, where));
            return CLI_INPUT;
        }
    const double *last = v + (n - 1) * w;
    if (!o->closed) {
        /* Read open, a closed fit would lose its closing segment's shape. */
        size_t c = 1;
        while (c < w && last[c] == v[c])
            c++;
        if (c == w && !o->quiet)
            cli_error("%s: the saved fit's last row repeats its first in every column: a closed "
                      "fit? (--closed reads it as one; read as open)",
                      t->name);
        return CLI_OK;
    }
    for (size_t c = 1; c < w; c++)
        if (last[c] != v[c]) {
            cli_table_error(t, n - 1, c,
                            "--closed: a saved closed fit ends with the closing repeat, the "
                            "first row again where the period ends (%s): column %zu is %s "
                            "here, %s there",
                            cli_table_where(t, 0, where) + 3 /* past "on " or "at " */, c + 1,
                            cli_num(last[c], a), cli_num(v[c], b));
            return CLI_INPUT;
        }
    return CLI_OK;
}

/* Names of the parameter and the d value columns: the header's where it
 * has them (field c names column c), else the defaults. */
static char **fit_names(const cli_opts *o, const cli_table *t, size_t d)
{
    char **names = cli_column_names(o, NULL, d);
    if (!names || !t->names)
        return names;
    for (size_t c = 0; c <= d; c++) {
        const char *h = t->names[c];
        if (!*h)
            continue;
        size_t len = strlen(h) + 1;
        char *s = malloc(len);
        if (!s) {
            cli_names_free(names, d + 1);
            return NULL;
        }
        memcpy(s, h, len);
        free(names[c]);
        names[c] = s;
    }
    return names;
}

/* Whether columns c.. of the header are all ones that sample adds after
 * the derivatives (arclength, curvature). */
static int sample_tail(const cli_table *t, size_t c)
{
    for (; c < t->cols; c++)
        if (strcmp(t->names[c], "arclength") != 0 && strcmp(t->names[c], "curvature") != 0)
            return 0;
    return 1;
}

/* A header naming derivative columns (d1_x, ...) that is not a fit's:
 * read as points, a saved fit with a column lost or moved would be a
 * curve in the wrong dimension, silently. The first column that breaks
 * the layout: 1 if so (the diagnostic is printed), else 0. */
static int broken_layout(const cli_table *t)
{
    if (t->binary || !t->names || t->cols < 3)
        return 0;
    size_t w = t->cols, first = 0;
    for (size_t c = 1; c < w && !first; c++)
        if (deriv_like(t->names[c]))
            first = c;
    if (!first)
        return 0;
    char msg[512];
    size_t d = first - 1;
    if (is_deriv_name(t->names[first], 1, t->names[0])) {
        snprintf(msg, sizeof msg,
                 "the header names a saved fit's columns but column 1 is '%s', a coordinate "
                 "('%s' names its derivative): the parameter column (u, or x) is missing? "
                 "--no-from-fit reads the table as points",
                 t->names[0], t->names[first]);
        table_note(t, 0, msg);
        return 1;
    }
    if (d == 0) {
        snprintf(msg, sizeof msg,
                 "the header names a derivative column ('%s') but no coordinates before it: not "
                 "a saved fit's columns (u, the coordinates, d1_ of each, ..., dK_ of each); "
                 "--no-from-fit reads the table as points",
                 t->names[first]);
        table_note(t, first, msg);
        return 1;
    }
    for (size_t c = first; c < w; c++) {
        size_t j = (c - 1) / d, base = (c - 1) % d + 1;
        if (c == w - 1 && strcmp(t->names[c], "piece") == 0 && (c - 1) % d == 0)
            break; /* a fit of pieces: piece_layout's message */
        if ((c - 1) % d == 0 && sample_tail(t, c)) {
            snprintf(msg, sizeof msg,
                     "column %zu is '%s', which sample writes, not a saved fit's: a fit is the "
                     "parameter and D^0..D^K only (without the column, the rest is read as "
                     "one); --no-from-fit reads the table as points",
                     c + 1, t->names[c]);
            table_note(t, c, msg);
            return 1;
        }
        if (j > L1S_MAX_ORDER || !is_deriv_name(t->names[c], (int)j, t->names[base])) {
            snprintf(msg, sizeof msg,
                     "the header names a saved fit's columns but column %zu is '%s', not "
                     "'d%zu_%s' (u, the coordinates, d1_ of each, ..., dK_ of each): a column "
                     "lost or moved? --no-from-fit reads the table as points",
                     c + 1, t->names[c], j, t->names[base]);
            table_note(t, c, msg);
            return 1;
        }
    }
    if ((w - 1) % d) {
        size_t c = w - 1, j = c / d, base = c % d + 1;
        snprintf(msg, sizeof msg,
                 "the header names a saved fit's columns but ends after %zu columns, not a "
                 "whole D^%zu block of %zu coordinates (next: 'd%zu_%s'): a column lost? "
                 "--no-from-fit reads the table as points",
                 w, j, d, j, t->names[base]);
        table_note(t, w - 1, msg);
        return 1;
    }
    return 0;
}

int cli_fitfile_take(const cli_opts *o, cli_data *dt, int *taken)
{
    *taken = 0;
    cli_table *t = &dt->t;
    size_t d = 0;
    int K = 0;
    if (o->from_fit >= 0 && piece_layout(t)) {
        table_note(t, t->cols - 1,
                   "the saved fit has a piece column (fit --corners/--gaps): its pieces are "
                   "curves of their own, which a saved fit cannot give back; give the points "
                   "with the same --corners/--gaps instead");
        return CLI_INPUT;
    }
    if (o->from_fit == 0 && !names_layout(t, &d, &K) && broken_layout(t))
        return CLI_INPUT;
    if (o->from_fit < 0 || (o->from_fit == 0 && !names_layout(t, &d, &K)))
        return CLI_OK;
    int rc = layout(o, t, &d, &K);
    if (rc != CLI_OK)
        return rc;
    char **names = fit_names(o, t, d);
    if (!names)
        goto nomem;
    if ((rc = check_rows(o, t, names)) != CLI_OK) {
        cli_names_free(names, d + 1);
        return rc;
    }
    size_t n = t->rows, w = t->cols, k1 = (size_t)K + 1;
    size_t knots = o->closed ? n - 1 : n;
    dt->names = names;
    dt->n = n;
    dt->dim = d;
    dt->fitted = 1;
    dt->order = K;
    dt->knots = knots;
    dt->u = malloc(n * sizeof(double));
    dt->y = malloc(n * d * sizeof(double));
    dt->derivs = malloc(k1 * knots * d * sizeof(double));
    if (o->functional)
        dt->x = malloc(n * sizeof(double));
    if (!dt->u || !dt->y || !dt->derivs || (o->functional && !dt->x))
        goto nomem;
    const double *v = t->v;
    for (size_t i = 0; i < n; i++) {
        const double *row = v + i * w;
        dt->u[i] = row[0];
        memcpy(dt->y + i * d, row + 1, d * sizeof(double));
        if (i < knots)
            for (size_t j = 0; j < k1; j++)
                memcpy(dt->derivs + (j * knots + i) * d, row + 1 + j * d, d * sizeof(double));
    }
    if (dt->x)
        memcpy(dt->x, dt->u, n * sizeof(double));
    cli_values_free(t->v, t->map, t->map_len);
    t->v = NULL;
    t->map = NULL;
    *taken = 1;
    return CLI_OK;
nomem:
    cli_error("out of memory");
    return CLI_INTERNAL;
}

int cli_fitfile_curve(const cli_opts *o, const cli_data *dt, l1s_curve **curve, cli_progress *prog)
{
    char what[96];
    snprintf(what, sizeof what, "building the spline of %zu knots", dt->knots);
    cli_progress_begin(prog, what, 0, CLI_UNIT_POINTS);
    l1s_status st = l1s_curve_from_derivs(curve, dt->knots, dt->dim, dt->order, o->closed, dt->u,
                                          dt->u[dt->n - 1], dt->derivs);
    cli_progress_add(prog, (double)dt->knots);
    cli_progress_end(prog);
    if (st == L1S_OK)
        return CLI_OK;
    cli_error("%s: the saved fit: %s", o->command, l1s_status_message(st));
    return st == L1S_ERR_NOMEM || st == L1S_ERR_OVERFLOW ? CLI_INTERNAL : CLI_INPUT;
}
