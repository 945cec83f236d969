/* SPDX-License-Identifier: BSD-3-Clause */
/* A table of doubles written as CSV, .npy or raw. */
#ifndef L1S_CLI_WRITER_H
#define L1S_CLI_WRITER_H

#include "out.h"

typedef struct cli_writer {
    cli_out *out;
    cli_format fmt;
    size_t ncols;
    size_t rows;       /* rows written */
    size_t expect;     /* rows announced in the .npy header (SIZE_MAX: patched at the end) */
    size_t header_len; /* .npy header bytes */
    int threads;
    cli_progress *prog;
} cli_writer;

/* The output format for o: --output-format, else o->output's extension,
 * else CSV. Prints a usage error for SVG (fit/sample) and returns AUTO. */
cli_format cli_output_format(const cli_opts *o);

/* Starts a table of ncols columns (names: CSV header) and nrows rows
 * (SIZE_MAX: unknown; .npy output then needs a seekable file). */
int cli_writer_begin(cli_writer *w, cli_out *out, cli_format fmt, size_t ncols,
                     const char *const *names, size_t nrows, int threads, cli_progress *prog);
/* Rows [0, nrows) from fn. */
int cli_writer_rows(cli_writer *w, size_t nrows, cli_row_fn fn, const void *ctx);
/* One row (streams). */
void cli_writer_row(cli_writer *w, const double *vals);
/* Completes the table (.npy: the header's row count). */
int cli_writer_end(cli_writer *w);
/* Host doubles to little-endian bytes, in place. */
void cli_le_doubles(double *v, size_t n);
/* The .npy header of a rows x cols float64 array, padded so that the data
 * start at a multiple of 64 (min_len: pad to at least that). Returns its
 * length (at most 256), or 0 if buf is too small. */
size_t cli_npy_header(char *buf, size_t cap, size_t rows, size_t cols, size_t min_len);

#endif
