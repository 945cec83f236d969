/* SPDX-License-Identifier: BSD-3-Clause */
/* Messages for fits that fail at an input point, worded once for the batch
 * and the streaming paths, so that one input gives one message. */
#ifndef L1S_CLI_FITMSG_H
#define L1S_CLI_FITMSG_H

#include <stddef.h>

#include "l1spline/l1spline.h"

/* Where the input points are: a FILE name and, for text, the line of a
 * point. */
typedef struct cli_where {
    const char *name;
    int binary; /* records and columns from 0; else lines and columns from 1 */
    /* Text: the 1-based line of input point `point`, or 0 if it is not known
     * (the message then names the point by its number). */
    size_t (*line)(const void *ctx, size_t point);
    const void *ctx;
} cli_where;

/* "FILE:LINE:COL: message" or "FILE: record R[, column C]: message" for
 * input point `point`; col from 0, CLI_NO_COL for the whole row. */
void cli_where_error(const cli_where *w, size_t point, size_t col, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* "on line 12", "at record 11" or "at point 11": where a point is. */
const char *cli_where_text(const cli_where *w, size_t point, char buf[48]);

/* The message of a parametric fit that failed with st at input point
 * `index` (duplicate, chordal parameter lost, overflow); returns the exit
 * status, or -1 when st is not about one point (the caller words it). */
int cli_point_failed(const cli_where *w, l1s_status st, size_t index);

/* The message of a fit that failed with st for a reason not about the
 * input's values (the options, memory, threads, sizes): "COMMAND: ..." and
 * CLI_INPUT for an option, else "fit failed: ..." and CLI_INTERNAL. */
int cli_fit_other_failed(const char *command, l1s_status st);

/* The first failing point in input order of an open parametric local fit
 * of the n x d points p with options lib, found by the library's stream
 * (which meets the points in order, as a streamed fit does): *st and
 * *index. Returns 0 when the stream could not run (out of memory). */
int cli_first_point_error(const l1s_options *lib, size_t n, size_t d, const double *p,
                          l1s_status *st, size_t *index);

struct cli_opts;
struct cli_data;
struct cli_table;
struct l1s_report;

/* The cli_table_earlier of an open parametric local fit (opts: its
 * cli_opts): the first failing point among rows [0, rows) of t, reported,
 * or -1. So a batch fit names a duplicate before a bad row, as a stream
 * that meets the rows in order does. */
int cli_table_point_earlier(const void *opts, const struct cli_table *t, size_t rows);

/* cli_point_failed for a batch fit of a loaded table: a parametric fit's
 * failure at a point, located first in input order (as a stream would);
 * returns -1 when the failure is not about one point of parametric data. */
int cli_data_point_failed(const struct cli_opts *o, const struct cli_data *dt, l1s_status st,
                          const struct l1s_report *rep);

#endif
