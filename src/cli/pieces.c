/* SPDX-License-Identifier: BSD-3-Clause */
/* --corners and --gaps: the input's pieces fitted one by one (pieces.h). */
#include "pieces.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "method.h"

void cli_pieces_free(cli_pieces *p)
{
    for (size_t i = 0; p->p && i < p->count; i++) {
        free(p->p[i].src);
        free(p->p[i].u);
        free(p->p[i].deriv);
    }
    free(p->p);
    free(p->row);
    memset(p, 0, sizeof *p);
}

static int nan_row(const cli_data *dt, size_t r)
{
    if (dt->x && isnan(dt->x[r]))
        return 1;
    for (size_t c = 0; c < dt->dim; c++)
        if (isnan(dt->y[r * dt->dim + c]))
            return 1;
    return 0;
}

/* A row in no piece that the table shows: not a repeat of the row before
 * it (prev, or SIZE_MAX: none), which is a dropped duplicate. */
static int shown_loose(const cli_data *dt, size_t r, size_t prev)
{
    if (dt->x || prev == SIZE_MAX || nan_row(dt, r) || nan_row(dt, prev))
        return 1;
    return memcmp(dt->y + r * dt->dim, dt->y + prev * dt->dim, dt->dim * sizeof(double)) != 0;
}

/* Fits piece i: the piece's rows, their input rows, u and derivatives. */
static l1s_status fit_one(const cli_opts *o, const cli_data *dt, const l1s_options *lib,
                          cli_piece_fit *f, double u0, l1s_report *rep)
{
    size_t n = dt->n, m = dt->dim, K = (size_t)o->order, cnt = f->piece.count;
    if (cnt > SIZE_MAX / sizeof(double) / m / K)
        return L1S_ERR_OVERFLOW;
    f->src = malloc(cnt * sizeof(size_t));
    f->u = malloc(cnt * sizeof(double));
    f->deriv = malloc(K * cnt * m * sizeof(double));
    if (!f->src || !f->u || !f->deriv)
        return L1S_ERR_NOMEM;
    const l1s_piece *pc = &f->piece;
    l1s_status st;
    if (dt->x) {
        l1s_options one = *lib;
        one.closed = pc->closed;
        st = l1s_fit_functional(cnt, m, dt->x + pc->first, dt->y + pc->first * m, &one, f->deriv,
                                rep);
        if (st != L1S_OK) {
            if (st != L1S_ERR_TOO_FEW)
                rep->index += pc->first;
            return st;
        }
        for (size_t k = 0; k < cnt; k++)
            f->src[k] = pc->first + k, f->u[k] = dt->x[pc->first + k];
        f->rows = cnt;
        return L1S_OK;
    }
    st = l1s_fit_piece(n, m, dt->y, pc, u0, lib, f->u, f->deriv, rep);
    if (st != L1S_OK)
        return st;
    f->rows = rep->points;
    /* The kept rows: in order, all but a repeat of the row before. */
    size_t N = n;
    if (lib->closed && !pc->closed && n >= 2 &&
        memcmp(dt->y, dt->y + (n - 1) * m, m * sizeof(double)) == 0)
        N = n - 1;
    size_t k = 0, prev = SIZE_MAX;
    for (size_t j = 0; j < cnt && k < f->rows; j++) {
        size_t r = pc->closed ? j : (pc->first + j) % N;
        if (prev == SIZE_MAX || memcmp(dt->y + r * m, dt->y + prev * m, m * sizeof(double)) != 0)
            f->src[k++] = r;
        prev = r;
    }
    if (pc->closed && k < f->rows) /* closed, the closing repeat among the rows */
        f->src[k++] = n - 1;
    return k == f->rows ? L1S_OK : L1S_ERR_STATE;
}

/* The table layout: pieces in order, the rows in no piece between them. */
static int layout(const cli_opts *o, const cli_data *dt, cli_pieces *p)
{
    size_t n = dt->n, cap = n;
    for (size_t i = 0; i < p->count; i++)
        cap += p->p[i].rows;
    if (!(p->row = malloc(cap * sizeof *p->row)))
        return CLI_INTERNAL;
    size_t N = n, start = 0;
    int cyclic = o->closed && !(p->count == 1 && p->p[0].piece.closed);
    if (cyclic) {
        if (n >= 2 && !nan_row(dt, 0) &&
            memcmp(dt->y, dt->y + (n - 1) * dt->dim, dt->dim * sizeof(double)) == 0)
            N = n - 1;
        start = p->p[0].piece.first;
    }
    size_t at = 0, k = 0; /* positions from start */
    for (size_t i = 0; i <= p->count; i++) {
        size_t to = N;
        if (i < p->count)
            to = (p->p[i].piece.first + N - start) % N;
        for (; at < to; at++) {
            size_t r = (start + at) % N, prev = at ? (start + at - 1) % N : SIZE_MAX;
            if (cyclic && !at)
                prev = (start + N - 1) % N;
            if (shown_loose(dt, r, prev))
                p->row[k++] = (cli_piece_row){-1, r};
            else
                p->dropped++; /* a repeat of a point in no piece */
        }
        if (i == p->count)
            break;
        for (size_t j = 0; j < p->p[i].rows; j++)
            p->row[k++] = (cli_piece_row){(long)i, j};
        at = to + p->p[i].piece.count;
    }
    p->nrows = k;
    return CLI_OK;
}

/* Periodic functional data are one period: the library refuses to cut
 * them. The first cut (a NaN, an x step over the --gaps distance) named at
 * its row and column: 1 if found (the diagnostic is printed). */
static int closed_functional_cut(const cli_opts *o, const cli_data *dt)
{
    size_t m = dt->dim;
    char a[32], b[32];
    for (size_t r = 0; r < dt->n; r++) {
        for (size_t c = 0; c <= m; c++)
            if (isnan(c ? dt->y[r * m + c - 1] : dt->x[r])) {
                cli_table_error(&dt->t, r, c,
                                "--gaps: periodic (--closed) functional data are one period "
                                "and cannot be cut, and this row holds a NaN");
                return 1;
            }
        if (r && o->gaps == L1S_GAPS_DISTANCE && dt->x[r] - dt->x[r - 1] > o->gap_distance) {
            cli_table_error(&dt->t, r, 0,
                            "--gaps: periodic (--closed) functional data are one period and "
                            "cannot be cut, and x steps by %s here, more than %s",
                            cli_num(dt->x[r] - dt->x[r - 1], a), cli_num(o->gap_distance, b));
            return 1;
        }
    }
    return 0;
}

int cli_fit_pieces(const cli_opts *o, cli_data *dt, cli_pieces *out, cli_progress *prog)
{
    memset(out, 0, sizeof *out);
    if (dt->fitted) { /* its rows are derivatives already: nothing to cut */
        cli_error("%s: --corners and --gaps cut the points when fitting; a saved fit is one "
                  "curve",
                  o->command);
        return CLI_INPUT;
    }
    out->order = o->order;
    out->dim = dt->dim;
    l1s_options lib;
    cli_lib_options(o, &lib);
    cli_method m;
    int rc = cli_method_begin(o->command, CLI_METHOD_LOCAL, &m);
    if (rc != CLI_OK)
        return rc;
    l1s_report rep;
    size_t count = 0, n = dt->n, dim = dt->dim;
    l1s_status st =
        dt->x ? l1s_split_pieces_functional(n, dim, dt->x, dt->y, &lib, 0, NULL, &count, NULL, &rep)
              : l1s_split_pieces(n, dim, dt->y, &lib, 0, NULL, &count, NULL, &rep);
    l1s_piece *pcs = NULL;
    if (st == L1S_OK) {
        if (!(pcs = malloc(count * sizeof *pcs)) || !(out->p = calloc(count, sizeof *out->p))) {
            free(pcs);
            goto nomem;
        }
        st = dt->x ? l1s_split_pieces_functional(n, dim, dt->x, dt->y, &lib, count, pcs, &count,
                                                 &out->skipped, &rep)
                   : l1s_split_pieces(n, dim, dt->y, &lib, count, pcs, &count, &out->skipped, &rep);
    }
    if (st == L1S_ERR_TOO_FEW) {
        free(pcs);
        cli_table_error(&dt->t, n - 1, CLI_NO_COL,
                        "no piece of 2 distinct points: every piece between the gaps has one "
                        "point or none");
        return CLI_INPUT;
    }
    if (st == L1S_ERR_ARG && dt->x && o->closed && closed_functional_cut(o, dt)) {
        free(pcs);
        return CLI_INPUT;
    }
    if (st != L1S_OK) {
        free(pcs);
        return cli_fit_failed(o, dt, st, &rep, &m);
    }
    char what[96];
    snprintf(what, sizeof what, "fitting %zu points in %zu pieces", n, count);
    cli_progress_begin(prog, what, 0, CLI_UNIT_POINTS);
    double u0 = 0;
    for (size_t i = 0; i < count; i++) {
        cli_piece_fit *f = &out->p[i];
        f->piece = pcs[i];
        out->count = i + 1;
        st = fit_one(o, dt, &lib, f, f->piece.corner ? u0 : 0, &rep);
        if (st != L1S_OK)
            break;
        u0 = f->u[f->rows - 1];
        out->dropped += f->piece.count - f->rows;
        cli_progress_add(prog, (double)f->piece.count);
    }
    free(pcs);
    cli_progress_end(prog);
    if (st == L1S_ERR_NOMEM)
        goto nomem;
    if (st != L1S_OK)
        return cli_fit_failed(o, dt, st, &rep, &m);
    if (layout(o, dt, out) != CLI_OK)
        goto nomem;
    return CLI_OK;
nomem:
    cli_error("out of memory");
    return CLI_INTERNAL;
}

void cli_pieces_note(const cli_opts *o, const cli_pieces *p)
{
    if (o->quiet)
        return;
    size_t corners = 0;
    for (size_t i = 0; i < p->count; i++)
        corners += p->p[i].piece.corner;
    cli_error("%zu piece%s (%zu corner%s); %zu row%s in no piece", p->count,
              p->count == 1 ? "" : "s", corners, corners == 1 ? "" : "s", p->skipped,
              p->skipped == 1 ? "" : "s");
    if (o->drop_duplicates)
        cli_error("dropped %zu duplicate point%s", p->dropped, p->dropped == 1 ? "" : "s");
}

void cli_pieces_table_row(const cli_pieces *p, const cli_data *dt, size_t k, double *vals)
{
    size_t dim = p->dim, K = (size_t)p->order, w = 1 + (K + 1) * dim;
    const cli_piece_row *e = &p->row[k];
    if (e->piece < 0) {
        for (size_t c = 0; c < w; c++)
            vals[c] = NAN;
        vals[w] = -1;
        return;
    }
    const cli_piece_fit *f = &p->p[e->piece];
    vals[0] = f->u[e->r];
    memcpy(vals + 1, dt->y + f->src[e->r] * dim, dim * sizeof(double));
    for (size_t j = 1; j <= K; j++)
        memcpy(vals + 1 + j * dim, f->deriv + (j - 1) * f->rows * dim + e->r * dim,
               dim * sizeof(double));
    vals[w] = (double)e->piece;
}

int cli_piece_curve(const cli_opts *o, const cli_pieces *p, const cli_data *dt, size_t i,
                    l1s_curve **curve)
{
    const cli_piece_fit *f = &p->p[i];
    size_t dim = p->dim, rows = f->rows, K = (size_t)p->order;
    l1s_status st;
    if (f->piece.closed) {
        /* The whole closed input, uncut: the curve of the plain fit. */
        l1s_options lib;
        cli_lib_options(o, &lib);
        st = dt->x ? l1s_curve_fit_functional(curve, dt->n, dim, dt->x, dt->y, &lib, NULL)
                   : l1s_curve_fit(curve, dt->n, dim, dt->y, NULL, &lib, NULL);
    } else {
        double *D = malloc((K + 1) * (rows ? rows : 1) * dim * sizeof(double));
        if (!D) {
            cli_error("out of memory");
            return CLI_INTERNAL;
        }
        for (size_t k = 0; k < rows; k++)
            memcpy(D + k * dim, dt->y + f->src[k] * dim, dim * sizeof(double));
        memcpy(D + rows * dim, f->deriv, K * rows * dim * sizeof(double));
        st = l1s_curve_from_derivs(curve, rows, dim, p->order, 0, f->u, 0, D);
        free(D);
    }
    if (st != L1S_OK) {
        cli_error("%s: cannot build the curve of piece %zu: %s", o->command, i,
                  l1s_status_message(st));
        return st == L1S_ERR_NOMEM ? CLI_INTERNAL : CLI_INPUT;
    }
    return CLI_OK;
}

char **cli_pieces_names(char **names, size_t *n)
{
    char **more = realloc(names, (*n + 1) * sizeof *names);
    if (!more) {
        cli_names_free(names, *n);
        return NULL;
    }
    if (!(more[*n] = malloc(sizeof "piece"))) {
        cli_names_free(more, *n);
        return NULL;
    }
    memcpy(more[*n], "piece", sizeof "piece");
    ++*n;
    return more;
}

void cli_piece_curves_free(cli_piece_curves *c)
{
    for (size_t k = 0; c->curve && k < c->p.count; k++)
        l1s_curve_free(c->curve[k]);
    free(c->curve);
    free(c->pts);
    free(c->u);
    cli_pieces_free(&c->p);
    memset(c, 0, sizeof *c);
}

int cli_fit_piece_curves(const cli_opts *o, cli_data *dt, cli_piece_curves *out, cli_progress *prog)
{
    memset(out, 0, sizeof *out);
    int rc = cli_fit_pieces(o, dt, &out->p, prog);
    if (rc != CLI_OK)
        return rc;
    const cli_pieces *p = &out->p;
    size_t dim = p->dim, rows = 0;
    for (size_t k = 0; k < p->count; k++)
        rows += p->p[k].rows;
    /* An array of pointers to the (opaque) curves: the pointer size is wanted. */
    size_t ncurves = p->count ? p->count : 1;
    out->curve = calloc(ncurves, sizeof *out->curve); // NOLINT(bugprone-sizeof-expression)
    out->pts = malloc((rows ? rows : 1) * dim * sizeof(double));
    out->u = malloc((rows ? rows : 1) * sizeof(double));
    if (!out->curve || !out->pts || !out->u) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    for (size_t k = 0; k < p->count && rc == CLI_OK; k++) {
        const cli_piece_fit *f = &p->p[k];
        /* A corner row once: the first row of a piece after a corner is the
         * last of the one before. */
        for (size_t i = f->piece.corner && k > 0 ? 1 : 0; i < f->rows; i++, out->rows++) {
            memcpy(out->pts + out->rows * dim, dt->y + f->src[i] * dim, dim * sizeof(double));
            out->u[out->rows] = f->u[i];
        }
        rc = cli_piece_curve(o, p, dt, k, &out->curve[k]);
    }
    return rc;
}
