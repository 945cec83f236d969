/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline fit: the derivatives D^1..D^K at every input point. Two paths
 * with the same bits out: batch (the whole input, then one library fit on
 * all cores) and stream (l1s_stream: rows are parsed block by block as they
 * arrive and every finished point is written as the stream delivers it, in
 * bounded memory). Streaming is the default for open parametric local fits
 * read from a pipe, whatever --engine says (the engines give the same bits,
 * and the stream runs on the reading thread); --stream / --no-stream decide
 * explicitly. Both paths word a failure at a point with fitmsg.c.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "data.h"
#include "diag.h"
#include "fitblocks.h"
#include "fitmsg.h"
#include "help.h"
#include "opts.h"
#include "out.h"
#include "pieces.h"
#include "progress.h"
#include "writer.h"

static const char *shown(const char *path)
{
    return cli_is_stdio(path) ? "<stdout>" : path;
}

static void dropped_note(const cli_opts *o, size_t dropped)
{
    if (o->drop_duplicates && !o->quiet)
        cli_error("dropped %zu duplicate point%s", dropped, dropped == 1 ? "" : "s");
}

/* ---- batch ---- */

typedef struct fit_rows {
    const double *u;     /* rows */
    const double *d0;    /* the input points, n x dim */
    const size_t *kept;  /* input row of each output row (NULL: the same) */
    const double *deriv; /* K blocks of rows x dim */
    size_t rows, dim;
    int order;
    int closing;       /* one more row: the closing repeat of a closed curve */
    double period_end; /* its parameter */
} fit_rows;

static void fit_row(const void *ctx, size_t r, double *vals)
{
    const fit_rows *f = ctx;
    size_t dim = f->dim, block = f->rows * dim;
    if (r == f->rows) { /* the closing repeat: row 0 where the period ends */
        fit_row(ctx, 0, vals);
        vals[0] = f->period_end;
        return;
    }
    vals[0] = f->u[r];
    memcpy(vals + 1, f->d0 + (f->kept ? f->kept[r] : r) * dim, dim * sizeof(double));
    for (int j = 1; j <= f->order; j++)
        memcpy(vals + 1 + (size_t)j * dim, f->deriv + (size_t)(j - 1) * block + r * dim,
               dim * sizeof(double));
}

typedef struct batch {
    const cli_opts *o;
    cli_data dt;
    double *deriv, *u;
    size_t *kept;
    fit_rows rows;
} batch;

/* A closed curve's rows end with the closing repeat, whose parameter is
 * where the period ends (so that the fit can be read back: fitfile.h).
 * When the input had none, the row is added: the first row again at
 * u[last] + the closing step, the library's own sum (l1s_steps). */
static int close_rows(batch *b, const l1s_options *lib)
{
    fit_rows *f = &b->rows;
    size_t dim = f->dim, last = f->rows - 1;
    if (!b->o->closed || b->o->functional)
        return CLI_OK;
    const double *p0 = f->d0 + (f->kept ? f->kept[0] : 0) * dim;
    const double *pl = f->d0 + (f->kept ? f->kept[last] : last) * dim;
    size_t c = 0;
    while (c < dim && pl[c] == p0[c])
        c++;
    if (c == dim)
        return CLI_OK;
    double *ends = malloc(2 * dim * sizeof(double)), du;
    if (!ends)
        return CLI_INTERNAL;
    memcpy(ends, pl, dim * sizeof(double));
    memcpy(ends + dim, p0, dim * sizeof(double));
    l1s_steps(2, dim, ends, lib->param, &du);
    free(ends);
    f->closing = 1;
    f->period_end = f->u[last] + du;
    return CLI_OK;
}

/* The library fit of the loaded data into b->rows. */
static int batch_fit(batch *b, cli_progress *prog)
{
    const cli_opts *o = b->o;
    cli_data *dt = &b->dt;
    size_t n = dt->n, dim = dt->dim, K = (size_t)o->order;
    if (n > SIZE_MAX / sizeof(double) / dim / K)
        goto nomem;
    if (!(b->deriv = malloc(K * n * dim * sizeof(double))))
        goto nomem;
    if (!o->functional && !(b->u = malloc(n * sizeof(double))))
        goto nomem;
    l1s_options lib;
    cli_lib_options(o, &lib);
    cli_method m;
    int rc = cli_method_begin(o->command, o->method, &m);
    if (rc != CLI_OK)
        return rc;
    l1s_report rep;
    l1s_status st;
    char what[64];
    snprintf(what, sizeof what, "fitting %zu points", n);
    cli_progress_begin(prog, what, 0, CLI_UNIT_POINTS);
    if (o->functional)
        st = l1s_fit_functional_with(n, dim, dt->x, dt->y, &lib, m.fn, m.ctx, b->deriv, &rep);
    else
        st = l1s_fit_curve_with(n, dim, dt->y, NULL, &lib, m.fn, m.ctx, b->u, b->deriv, &rep);
    cli_progress_add(prog, (double)n);
    cli_progress_end(prog);
    if (st != L1S_OK)
        return cli_fit_failed(o, dt, st, &rep, &m);
    b->rows = (fit_rows){
        o->functional ? dt->x : b->u, dt->y, NULL, b->deriv, rep.points, dim, o->order, 0, 0};
    /* D^0 of the rows written: the input rows the library kept. */
    if (!o->functional && rep.dropped) {
        size_t count = 0;
        if (!(b->kept = malloc(n * sizeof(size_t))))
            goto nomem;
        st = l1s_kept_rows(n, dim, dt->y, &lib, b->kept, &count);
        if (st == L1S_ERR_NOMEM)
            goto nomem;
        if (st != L1S_OK || count != rep.points) {
            cli_error("internal error: the kept rows disagree with the fit");
            return CLI_INTERNAL;
        }
        b->rows.kept = b->kept;
    }
    if (close_rows(b, &lib) != CLI_OK)
        goto nomem;
    dropped_note(o, rep.dropped);
    return CLI_OK;
nomem:
    cli_error("out of memory");
    return CLI_INTERNAL;
}

static int batch_write(batch *b, cli_format ofmt, cli_out *out, cli_progress *prog)
{
    const cli_opts *o = b->o;
    size_t nnames = 0;
    char **names = cli_output_names(&b->dt, o->order, 0, &nnames);
    if (!names) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    char what[600];
    snprintf(what, sizeof what, "writing %s", shown(o->output));
    size_t rows = b->rows.rows + (size_t)b->rows.closing;
    cli_progress_begin(prog, what, (double)rows, CLI_UNIT_ROWS);
    cli_writer w;
    int rc = cli_writer_begin(&w, out, ofmt, nnames, (const char *const *)names, rows,
                              cli_threads(o), prog);
    if (rc == CLI_OK)
        rc = cli_writer_rows(&w, rows, fit_row, &b->rows);
    if (rc == CLI_OK)
        rc = cli_writer_end(&w);
    cli_progress_end(prog);
    cli_names_free(names, nnames);
    return rc;
}

/* ---- pieces (--corners, --gaps): the table of src/cli/pieces.h ---- */

typedef struct piece_rows {
    const cli_pieces *p;
    const cli_data *dt;
} piece_rows;

static void piece_row(const void *ctx, size_t r, double *vals)
{
    const piece_rows *f = ctx;
    cli_pieces_table_row(f->p, f->dt, r, vals);
}

static int fit_pieces(const cli_opts *o, cli_data *dt, cli_format ofmt, cli_out *out,
                      cli_progress *prog)
{
    cli_pieces p;
    int rc = cli_fit_pieces(o, dt, &p, prog);
    size_t nnames = 0;
    char **names = NULL;
    if (rc == CLI_OK) {
        names = cli_output_names(dt, o->order, 0, &nnames);
        if (names)
            names = cli_pieces_names(names, &nnames);
        if (!names) {
            cli_error("out of memory");
            rc = CLI_INTERNAL;
        }
    }
    if (rc == CLI_OK) {
        char what[600];
        snprintf(what, sizeof what, "writing %s", shown(o->output));
        cli_progress_begin(prog, what, (double)p.nrows, CLI_UNIT_ROWS);
        cli_writer w;
        piece_rows ctx = {&p, dt};
        rc = cli_writer_begin(&w, out, ofmt, nnames, (const char *const *)names, p.nrows,
                              cli_threads(o), prog);
        if (rc == CLI_OK)
            rc = cli_writer_rows(&w, p.nrows, piece_row, &ctx);
        if (rc == CLI_OK)
            rc = cli_writer_end(&w);
        cli_progress_end(prog);
        if (rc == CLI_OK)
            cli_pieces_note(o, &p);
    }
    cli_names_free(names, nnames);
    cli_pieces_free(&p);
    return rc;
}

static int fit_batch(const cli_opts *o, cli_format ofmt, cli_out *out, cli_progress *prog)
{
    batch b = {.o = o};
    int rc = cli_data_load(o, &b.dt, prog);
    if (rc != CLI_OK)
        return rc;
    if (cli_cuts(o)) {
        rc = fit_pieces(o, &b.dt, ofmt, out, prog);
        cli_data_free(&b.dt);
        return rc;
    }
    /* Large open curves into a file: in blocks, the same bytes. */
    if ((rc = cli_fit_blocks(o, &b.dt, ofmt, out, prog)) != CLI_FIT_WHOLE) {
        cli_data_free(&b.dt);
        return rc;
    }
    if ((rc = batch_fit(&b, prog)) == CLI_OK)
        rc = batch_write(&b, ofmt, out, prog);
    free(b.deriv);
    free(b.u);
    free(b.kept);
    cli_data_free(&b.dt);
    return rc;
}

/* ---- streaming ---- */

/* Input lines of the last points pushed, by point index modulo the size:
 * a failure is found at most a few windows (2K + 4 points) behind the
 * newest point, far inside this (points are pushed LINE_RING / 2 at most
 * at a time). */
#define LINE_RING 4096

typedef struct streamer {
    const cli_opts *o;
    cli_reader *r;
    const char *name;
    int binary;
    size_t d;
    l1s_stream *st;
    cli_writer w;
    double *row; /* 1 + (K + 1) d */
    size_t delivered, pushed;
    size_t distinct; /* distinct points so far, counted up to 2 (--drop-duplicates) */
    double *last;    /* the last point pushed */
    size_t ring[LINE_RING];
    int checking; /* finishing only to find a failing point: nothing is written */
    /* pieces: the last row delivered, corners (rows delivered twice) */
    size_t last_row, corners;
    size_t pieces, loose; /* pieces seen, rows in no piece */
    int cuts;             /* cli_cuts(o): a piece column */
} streamer;

static size_t ring_line(const void *ctx, size_t point)
{
    const streamer *s = ctx;
    if (point >= s->pushed || s->pushed - point > LINE_RING)
        return 0;
    return s->ring[point % LINE_RING];
}

static cli_where stream_where(const streamer *s)
{
    return (cli_where){s->name, s->binary, ring_line, s};
}

static int deliver(void *user, size_t index, double u, const double *derivs)
{
    streamer *s = user;
    if (s->checking)
        return 0;
    size_t w = ((size_t)s->o->order + 1) * s->d;
    s->row[0] = u;
    if (s->cuts) {
        /* The piece column; a row in no piece is NaN but its piece, -1. */
        size_t piece = SIZE_MAX, row = 0;
        (void)l1s_stream_current(s->st, &piece, &row);
        s->row[1 + w] = piece == SIZE_MAX ? -1.0 : (double)piece;
        if (index > 0 && row == s->last_row)
            s->corners++;
        if (piece != SIZE_MAX && piece + 1 > s->pieces)
            s->pieces = piece + 1;
        s->loose += piece == SIZE_MAX;
        s->last_row = row;
        if (!derivs)
            for (size_t c = 0; c < w; c++)
                s->row[1 + c] = NAN;
    }
    if (derivs)
        memcpy(s->row + 1, derivs, w * sizeof(double));
    cli_writer_row(&s->w, s->row);
    s->delivered++;
    return cli_out_failed(s->w.out) ? 1 : 0;
}

/* A stream that ended before its first data row. */
static void no_data(const streamer *s)
{
    if (s->binary)
        cli_error("%s: no data: the input is empty", s->name);
    else if (cli_reader_header_line(s->r))
        cli_error_at(s->name, cli_reader_header_line(s->r) + 1, 1, "no data rows after the header");
    else
        cli_error_at(s->name, 1, 1, "no data: the input is empty");
}

/* Opens the reader, the output table and the library stream. */
static int stream_open(streamer *s, cli_format ofmt, cli_out *out, cli_progress *prog)
{
    const cli_opts *o = s->o;
    int rc = cli_reader_open(&s->r, o, o->input, prog);
    if (rc != CLI_OK)
        return rc;
    s->d = cli_reader_cols(s->r);
    s->name = cli_reader_name(s->r);
    s->binary = cli_reader_format(s->r) != CLI_FMT_CSV;
    if (s->d == 0) {
        no_data(s);
        return CLI_INPUT;
    }
    char **cols = cli_column_names(o, cli_reader_names(s->r), s->d), **names = NULL;
    size_t nnames = 0;
    cli_data dt = {.dim = s->d, .names = cols};
    if (cols)
        names = cli_output_names(&dt, o->order, 0, &nnames);
    if (names && cli_cuts(o))
        names = cli_pieces_names(names, &nnames);
    if (names)
        s->row = malloc(nnames * sizeof(double));
    s->last = malloc(s->d * sizeof(double));
    if (!names || !s->row || !s->last) {
        cli_error("out of memory");
        rc = CLI_INTERNAL;
    } else {
        rc = cli_writer_begin(&s->w, out, ofmt, nnames, (const char *const *)names, SIZE_MAX, 1,
                              NULL);
    }
    cli_names_free(names, nnames);
    cli_names_free(cols, s->d + 1);
    if (rc != CLI_OK)
        return rc;
    l1s_options lib;
    cli_lib_options(o, &lib);
    l1s_status ls = l1s_stream_create(&s->st, s->d, &lib, deliver, s);
    if (ls != L1S_OK) {
        cli_error("fit: cannot start the stream: %s", l1s_status_message(ls));
        return ls == L1S_ERR_NOMEM ? CLI_INTERNAL : CLI_INPUT;
    }
    return CLI_OK;
}

/* Counts distinct points (up to 2), for a "too few" message with
 * --drop-duplicates, and keeps the block's last point. */
static void count_distinct(streamer *s, const double *v, size_t rows)
{
    size_t d = s->d;
    for (size_t i = 0; i < rows && s->distinct < 2; i++) {
        const double *row = v + i * d, *prev = i ? row - d : s->last;
        size_t c = 0;
        while (s->pushed + i > 0 && c < d && row[c] == prev[c])
            c++;
        s->distinct += c < d || s->pushed + i == 0;
    }
    memcpy(s->last, v + (rows - 1) * d, d * sizeof(double));
}

/* A bad row after the points pushed: a point that fails before it is the
 * first error in input order (the batch fit names it too), else the row. */
static int stream_bad_row(streamer *s, l1s_status *ls)
{
    s->checking = 1; /* the last points' rows would be those of a shorter input */
    l1s_status fs = l1s_stream_finish(s->st);
    size_t at = l1s_stream_error_index(s->st);
    if (fs != L1S_OK && fs != L1S_ERR_TOO_FEW && at < s->pushed) {
        *ls = fs;
        return CLI_OK; /* stream_failed words it */
    }
    return cli_reader_report_held(s->r);
}

/* Reads and pushes every block; *ls: the library's status. Returns the
 * reader's status (its message printed). */
static int stream_pump(streamer *s, cli_out *out, l1s_status *ls)
{
    size_t flushed = 0;
    *ls = L1S_OK;
    for (;;) {
        const double *v;
        const size_t *lines;
        size_t first, rows;
        int rc = cli_reader_next(s->r, &v, &lines, &first, &rows);
        if (rc != CLI_OK && cli_reader_held_row(s->r) != SIZE_MAX)
            return stream_bad_row(s, ls);
        if (rc != CLI_OK || rows == 0)
            return rc;
        /* In pieces of half the line ring, so that a failure is found
         * within the ring's reach of the newest point pushed. */
        for (size_t done = 0; done < rows;) {
            size_t m = rows - done < LINE_RING / 2 ? rows - done : LINE_RING / 2;
            for (size_t i = 0; i < m && lines; i++)
                s->ring[(s->pushed + i) % LINE_RING] = lines[done + i];
            if (s->o->drop_duplicates)
                count_distinct(s, v + done * s->d, m);
            *ls = l1s_stream_push(s->st, m, v + done * s->d);
            s->pushed += m;
            done += m;
            if (*ls != L1S_OK)
                return CLI_OK;
        }
        if (s->delivered > flushed) {
            cli_out_flush(out); /* what is finished reaches the reader now */
            flushed = s->delivered;
        }
        if (cli_out_failed(out))
            return CLI_OK;
    }
}

/* The one line for a failed stream. */
static int stream_failed(streamer *s, l1s_status ls)
{
    cli_where w = stream_where(s);
    if (ls == L1S_ERR_TOO_FEW) {
        size_t at = s->pushed ? s->pushed - 1 : 0;
        if (cli_cuts(s->o)) {
            cli_where_error(&w, at, CLI_NO_COL,
                            "no piece of 2 distinct points: every piece between the gaps has "
                            "one point or none");
            return CLI_INPUT;
        }
        if (s->o->drop_duplicates && s->pushed >= 2)
            cli_where_error(&w, at, CLI_NO_COL,
                            "too few distinct points: %zu (a curve needs at least 2 after "
                            "dropping duplicates)",
                            s->distinct);
        else
            cli_where_error(&w, at, CLI_NO_COL, "too few points: %zu (at least 2 needed)",
                            s->pushed);
        return CLI_INPUT;
    }
    int rc = cli_point_failed(&w, ls, l1s_stream_error_index(s->st));
    if (rc >= 0)
        return rc;
    cli_error("fit: %s", l1s_status_message(ls));
    return ls == L1S_ERR_NOMEM || ls == L1S_ERR_THREAD ? CLI_INTERNAL : CLI_INPUT;
}

static int fit_stream(const cli_opts *o, cli_format ofmt, cli_out *out, cli_progress *prog)
{
    streamer *s = calloc(1, sizeof *s);
    if (!s) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    s->o = o;
    s->cuts = cli_cuts(o);
    l1s_status ls = L1S_OK;
    int rc = stream_open(s, ofmt, out, prog);
    if (rc == CLI_OK) {
        cli_reader_hold(s->r);
        rc = stream_pump(s, out, &ls);
    }
    if (rc == CLI_OK && ls == L1S_OK && s->pushed == 0) {
        no_data(s);
        rc = CLI_INPUT;
    }
    if (rc == CLI_OK && ls == L1S_OK && !cli_out_failed(out))
        ls = l1s_stream_finish(s->st);
    if (rc == CLI_OK && ls == L1S_OK)
        cli_progress_end(prog);
    else
        cli_progress_cancel(prog);
    /* A failed write is reported by the output's commit. */
    if (rc == CLI_OK && ls != L1S_OK && !(ls == L1S_ERR_CALLBACK && cli_out_failed(out)))
        rc = stream_failed(s, ls);
    if (rc == CLI_OK && !cli_out_failed(out))
        rc = cli_writer_end(&s->w);
    if (rc == CLI_OK && cli_cuts(o) && !o->quiet)
        cli_error("%zu piece%s (%zu corner%s); %zu row%s in no piece", s->pieces,
                  s->pieces == 1 ? "" : "s", s->corners, s->corners == 1 ? "" : "s", s->loose,
                  s->loose == 1 ? "" : "s");
    if (rc == CLI_OK)
        dropped_note(o, s->pushed + s->corners - s->delivered);
    free(s->last);
    l1s_stream_free(s->st);
    free(s->row);
    cli_reader_close(s->r);
    free(s);
    return rc;
}

/* Streaming by default: open parametric local fits from a pipe. */
static int use_stream(const cli_opts *o, cli_format ofmt, const cli_out *out)
{
    if (o->stream)
        return o->stream > 0;
    return !o->functional && !o->closed && o->method == CLI_METHOD_LOCAL &&
           cli_input_is_stream(o->input) && (ofmt != CLI_FMT_NPY || cli_out_seekable(out));
}

int cli_cmd_fit(int argc, char **argv)
{
    cli_opts o;
    cli_opts_init(&o, "fit");
    int rc = cli_parse(CLI_CMD_FIT, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_fit(), CLI_OK) : rc;
    cli_format ofmt = cli_output_format(&o);
    if (ofmt == CLI_FMT_AUTO)
        return CLI_INPUT;
    cli_out *out;
    cli_out_input_name(o.input);
    if ((rc = cli_out_open(&out, o.output)) != CLI_OK)
        return rc;
    cli_progress *prog = cli_progress_new(&o);
    rc = use_stream(&o, ofmt, out) ? fit_stream(&o, ofmt, out, prog)
                                   : fit_batch(&o, ofmt, out, prog);
    cli_progress_free(prog);
    /* A failed write is reported by the commit (which then removes the
     * temporary file), whatever else went wrong after it. */
    if (rc == CLI_OK || cli_out_failed(out))
        return cli_out_commit(out);
    cli_out_abort(out);
    return rc;
}
