/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Input: one reader over read(2) blocks for CSV, .npy and raw, row by row
 * (streams) or a whole table at once. Whatever sizes the reads arrive in,
 * the rows, their values and the first error are the same, and a file
 * gives the same message as the same bytes through a pipe.
 */
#ifndef L1S_CLI_INPUT_H
#define L1S_CLI_INPUT_H

#include <stddef.h>
#include <stdint.h>

#include "cli.h"

typedef struct cli_reader cli_reader;

/* Opens path (NULL or "-": standard input) in format o->in_fmt (AUTO: by
 * extension; standard input: .npy when it starts with the .npy magic, raw
 * when --dim is given, else CSV) and reads up to the first data row. */
int cli_reader_open(cli_reader **r, const cli_opts *o, const char *path, cli_progress *prog);
const char *cli_reader_name(const cli_reader *r);
cli_format cli_reader_format(const cli_reader *r);
/* Values per row; 0 for an input without rows. */
size_t cli_reader_cols(const cli_reader *r);
/* Header names (cols of them; CSV with a header row) or NULL; owned by r. */
char **cli_reader_names(const cli_reader *r);
/* Line of the header row, 0 without one. */
size_t cli_reader_header_line(const cli_reader *r);
/* Input size in bytes when known (regular files), else 0. */
uint64_t cli_reader_size(const cli_reader *r);
/* The next rows available: *rows rows of cols values (valid until the next
 * call); *lines their input lines (CSV) or NULL (binary: the rows are
 * records *first.. of the input). *rows = 0 at the end. Blocks only until
 * some complete row has arrived, so that streams flow. Binary input from a
 * pipe reports a bad value only after reading to the end, so that a size
 * mismatch is reported first, as it is for a file. */
int cli_reader_next(cli_reader *r, const double **v, const size_t **lines, size_t *first,
                    size_t *rows);
/* From now on, a bad data row (CSV) or value (binary) is not reported:
 * cli_reader_next returns CLI_INPUT and cli_reader_held_row names the row,
 * so that the caller can report an error it finds before that row first,
 * or cli_reader_report_held the row's own message. Errors that are not
 * about one row (header, size, reading) are reported as always. */
void cli_reader_hold(cli_reader *r);
/* The data row (from 0) of the held error, SIZE_MAX if none. */
size_t cli_reader_held_row(const cli_reader *r);
/* Prints the held error's message; CLI_INPUT. */
int cli_reader_report_held(cli_reader *r);
/* Reads the rest of the input and reports its first error, as reading it
 * all would (for a stream that stopped early on another error, so that it
 * names the error a batch read names first). CLI_OK when the rest is
 * good. */
int cli_reader_drain(cli_reader *r);
void cli_reader_close(cli_reader *r);
/* Standard input that is not a regular file (a pipe, a terminal, a socket). */
int cli_input_is_stream(const char *path);

/* The test hook of the read size: when the environment variable
 * L1S_READ_BLOCK is a number from 1 to 1048576, every read(2) asks for at
 * most that many bytes, the block buffer starts that small, and binary
 * files are read rather than mapped. The result must not change. */
size_t cli_read_block(void);

typedef struct cli_table {
    const char *name;   /* path, or "<stdin>": the FILE of diagnostics */
    int binary;         /* .npy or raw: positions are records and columns */
    size_t rows;        /* data rows */
    size_t cols;        /* values per row */
    double *v;          /* rows x cols, row-major */
    size_t *line;       /* text: 1-based input line of every data row; else NULL */
    char **names;       /* cols header names, or NULL without a header row */
    size_t header_line; /* 0 without a header */
    void *map;          /* v lies in this private file mapping (else malloc'ed) */
    size_t map_len;
} cli_table;

/* Reads a whole input (see cli_reader_open). */
int cli_table_read(const cli_opts *o, const char *path, cli_table *t, cli_progress *prog);
/* An error before data row `rows` of t (whose rows [0, rows) are read):
 * reported, with its exit status, or -1 when there is none. */
typedef int (*cli_table_earlier)(const void *ctx, const cli_table *t, size_t rows);
/* cli_table_read, but at a bad row or value, earlier(ctx, t, row) first
 * looks for an error before it, which is then the one reported (the first
 * error in input order). */
int cli_table_read_first(const cli_opts *o, const char *path, cli_table *t, cli_progress *prog,
                         cli_table_earlier earlier, const void *ctx);
void cli_table_free(cli_table *t);
/* Frees values that came from a table (v, with its map if any). */
void cli_values_free(double *v, void *map, size_t map_len);
/* A diagnostic at data row `row`, column col (from 0; CLI_NO_COL: the row):
 * FILE:LINE:COL for text (COL 1 for a row), record and column for binary. */
void cli_table_error(const cli_table *t, size_t row, size_t col, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* "on line 12" or "at record 11": where a row is, for messages. */
const char *cli_table_where(const cli_table *t, size_t row, char buf[48]);

/* One number per line (e.g. the parameters of sample --at), read as CSV
 * of one column by the same reader (a header row, blank lines and #
 * comments allowed). *line receives every value's 1-based line, *name the
 * FILE of diagnostics. */
int cli_values_read(const char *path, const char **name, double **v, size_t **line, size_t *n);

#endif
