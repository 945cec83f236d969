/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Messages for fits that fail at an input point. The batch fit checks its
 * input in passes (all duplicates, then all chords), a stream checks each
 * point as it arrives: so a batch failure is located again with the
 * library's stream, and both paths report the first failing point in input
 * order, in the same words.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fitmsg.h"

#include "cli.h" /* cli_data */

#include "diag.h"

static size_t line_of(const cli_where *w, size_t point)
{
    return w->binary || !w->line ? 0 : w->line(w->ctx, point);
}

void cli_where_error(const cli_where *w, size_t point, size_t col, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    size_t line = line_of(w, point);
    if (w->binary)
        cli_error_rec(w->name, point, col, "%s", msg);
    else if (line)
        cli_error_at(w->name, line, col == CLI_NO_COL ? 1 : col + 1, "%s", msg);
    else
        cli_error("%s: point %zu (from 0): %s", w->name, point, msg);
}

const char *cli_where_text(const cli_where *w, size_t point, char buf[48])
{
    size_t line = line_of(w, point);
    if (w->binary)
        snprintf(buf, 48, "at record %zu", point);
    else if (line)
        snprintf(buf, 48, "on line %zu", line);
    else
        snprintf(buf, 48, "at point %zu", point);
    return buf;
}

int cli_point_failed(const cli_where *w, l1s_status st, size_t index)
{
    char prev[48];
    switch (st) {
    case L1S_ERR_DUPLICATE:
        if (index == 0)
            return -1;
        cli_where_error(w, index, CLI_NO_COL,
                        "duplicate point: equal to the previous point %s (use --drop-duplicates "
                        "to drop it)",
                        cli_where_text(w, index - 1, prev));
        return CLI_INPUT;
    case L1S_ERR_NOT_INCREASING:
        if (index == 0)
            return -1;
        cli_where_error(w, index, CLI_NO_COL,
                        "the chordal parameter does not increase: the chord from the point %s is "
                        "lost in rounding next to a parameter this large",
                        cli_where_text(w, index - 1, prev));
        return CLI_INPUT;
    case L1S_ERR_NOT_FINITE:
        /* The readers refuse non-finite input, so this is arithmetic. */
        cli_where_error(w, index, CLI_NO_COL,
                        "the fit overflows here: a chord or a derivative exceeds the range of "
                        "double (the coordinates are too large, or the steps between points too "
                        "small for derivatives of this order: D^K grows as 1/step^(K-1))");
        return CLI_INPUT;
    default:
        return -1;
    }
}

int cli_fit_other_failed(const char *command, l1s_status st)
{
    switch (st) {
    case L1S_ERR_ORDER:
    case L1S_ERR_ARG:
    case L1S_ERR_DIM:
        cli_error("%s: %s", command, l1s_status_message(st));
        return CLI_INPUT;
    default: /* memory, threads, sizes, and what is not foreseen */
        cli_error("fit failed: %s", l1s_status_message(st));
        return CLI_INTERNAL;
    }
}

static int ignore_point(void *user, size_t index, double u, const double *derivs)
{
    (void)user, (void)index, (void)u, (void)derivs;
    return 0;
}

int cli_first_point_error(const l1s_options *lib, size_t n, size_t d, const double *p,
                          l1s_status *st, size_t *index)
{
    l1s_options o = *lib;
    o.closed = 0;
    l1s_stream *s;
    if (l1s_stream_create(&s, d, &o, ignore_point, NULL) != L1S_OK)
        return 0;
    const size_t block = 4096;
    l1s_status ls = L1S_OK;
    for (size_t i = 0; i < n && ls == L1S_OK; i += block)
        ls = l1s_stream_push(s, n - i < block ? n - i : block, p + i * d);
    if (ls == L1S_OK)
        ls = l1s_stream_finish(s);
    *st = ls;
    *index = l1s_stream_error_index(s);
    l1s_stream_free(s);
    return ls != L1S_ERR_NOMEM;
}

static size_t table_line(const void *ctx, size_t point)
{
    const cli_table *t = ctx;
    return point < t->rows && t->line ? t->line[point] : 0;
}

int cli_table_point_earlier(const void *opts, const cli_table *t, size_t rows)
{
    const cli_opts *o = opts;
    if (o->functional || o->closed || o->method != CLI_METHOD_LOCAL || rows < 2)
        return -1;
    l1s_options lib;
    cli_lib_options(o, &lib);
    l1s_status st;
    size_t at;
    if (!cli_first_point_error(&lib, rows, t->cols, t->v, &st, &at) || st == L1S_OK || at >= rows)
        return -1;
    cli_where w = {t->name, t->binary, table_line, t};
    return cli_point_failed(&w, st, at);
}

int cli_data_point_failed(const cli_opts *o, const cli_data *dt, l1s_status st,
                          const l1s_report *rep)
{
    if (o->functional)
        return -1;
    size_t index = rep->index;
    if (!o->closed && o->method == CLI_METHOD_LOCAL) {
        l1s_options lib;
        cli_lib_options(o, &lib);
        l1s_status first;
        size_t at;
        if (cli_first_point_error(&lib, dt->n, dt->dim, dt->y, &first, &at) && first != L1S_OK) {
            st = first;
            index = at;
        }
    }
    cli_where w = {dt->t.name, dt->t.binary, table_line, &dt->t};
    return cli_point_failed(&w, st, index);
}
