/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tables of doubles out: CSV (a header row, then %.17g, which reads back to
 * the same bits), NumPy .npy (format 1.0, '<f8', C order, the data at a
 * multiple of 64 bytes) or raw little-endian float64. Binary rows are
 * assembled in blocks straight in memory: no text, one copy.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "writer.h"

#include "diag.h"
#include "npy.h"
#include "num.h"

#define BIN_BLOCK ((size_t)1 << 16) /* doubles per binary block (512 kB, reused) */
#define NPY_STREAM_HEADER 128       /* room for any row count, patched at the end */

cli_format cli_output_format(const cli_opts *o)
{
    cli_format f = o->out_fmt != CLI_FMT_AUTO ? o->out_fmt : cli_format_of_path(o->output);
    if (f == CLI_FMT_AUTO)
        f = CLI_FMT_CSV;
    if (f == CLI_FMT_SVG) {
        cli_error("%s: writes tables (CSV, .npy or raw), not SVG; pictures come from "
                  "'l1spline plot'",
                  o->command);
        return CLI_FMT_AUTO;
    }
    return f;
}

int cli_writer_begin(cli_writer *w, cli_out *out, cli_format fmt, size_t ncols,
                     const char *const *names, size_t nrows, int threads, cli_progress *prog)
{
    memset(w, 0, sizeof *w);
    w->out = out;
    w->fmt = fmt;
    w->ncols = ncols;
    w->expect = nrows;
    w->threads = threads;
    w->prog = prog;
    if (fmt == CLI_FMT_CSV) {
        cli_out_header(out, ncols, names);
    } else if (fmt == CLI_FMT_NPY) {
        char h[256];
        if (nrows == SIZE_MAX && !cli_out_seekable(out)) {
            cli_error("cannot write a .npy stream of unknown length to standard output or a "
                      "pipe (use -o FILE.npy, or CSV or raw output)");
            return CLI_INPUT;
        }
        w->header_len = cli_npy_header(h, sizeof h, nrows == SIZE_MAX ? 0 : nrows, ncols,
                                       nrows == SIZE_MAX ? NPY_STREAM_HEADER : 0);
        if (w->header_len == 0) {
            cli_error("internal error: .npy header too long");
            return CLI_INTERNAL;
        }
        cli_out_write(out, h, w->header_len);
    }
    return CLI_OK;
}

void cli_le_doubles(double *v, size_t n)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    for (size_t i = 0; i < n; i++) {
        unsigned char b[8], t[8];
        memcpy(b, &v[i], 8);
        for (int k = 0; k < 8; k++)
            t[k] = b[7 - k];
        memcpy(&v[i], t, 8);
    }
#else
    (void)v;
    (void)n;
#endif
}

int cli_writer_rows(cli_writer *w, size_t nrows, cli_row_fn fn, const void *ctx)
{
    if (w->fmt == CLI_FMT_CSV) {
        int rc = cli_out_rows(w->out, nrows, w->ncols, fn, ctx, w->threads, w->prog);
        w->rows += nrows;
        return rc;
    }
    size_t per = BIN_BLOCK / w->ncols ? BIN_BLOCK / w->ncols : 1;
    double *blk = malloc(per * w->ncols * sizeof(double));
    if (!blk) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    for (size_t r = 0; r < nrows && !cli_out_failed(w->out); r += per) {
        size_t here = nrows - r < per ? nrows - r : per;
        for (size_t k = 0; k < here; k++)
            fn(ctx, r + k, blk + k * w->ncols);
        cli_le_doubles(blk, here * w->ncols);
        cli_out_write(w->out, blk, here * w->ncols * sizeof(double));
        cli_progress_add(w->prog, (double)here);
    }
    free(blk);
    w->rows += nrows;
    return CLI_OK;
}

void cli_writer_row(cli_writer *w, const double *vals)
{
    if (w->fmt == CLI_FMT_CSV) {
        char line[4096];
        size_t k = 0;
        for (size_t c = 0; c < w->ncols; c++) {
            if (k + 33 > sizeof line) {
                cli_out_write(w->out, line, k);
                k = 0;
            }
            k += cli_fmt17(vals[c], line + k);
            line[k++] = c + 1 < w->ncols ? ',' : '\n';
        }
        cli_out_write(w->out, line, k);
    } else {
        double tmp[64];
        for (size_t c = 0; c < w->ncols; c += 64) {
            size_t here = w->ncols - c < 64 ? w->ncols - c : 64;
            memcpy(tmp, vals + c, here * sizeof(double));
            cli_le_doubles(tmp, here);
            cli_out_write(w->out, tmp, here * sizeof(double));
        }
    }
    w->rows++;
}

int cli_writer_end(cli_writer *w)
{
    if (w->fmt != CLI_FMT_NPY || w->expect == w->rows)
        return CLI_OK;
    if (w->expect != SIZE_MAX) {
        cli_error("internal error: %zu rows written, %zu announced", w->rows, w->expect);
        return CLI_INTERNAL;
    }
    char h[256];
    size_t len = cli_npy_header(h, sizeof h, w->rows, w->ncols, w->header_len);
    if (len != w->header_len) {
        cli_error("internal error: the .npy header grew");
        return CLI_INTERNAL;
    }
    return cli_out_patch(w->out, 0, h, len);
}
