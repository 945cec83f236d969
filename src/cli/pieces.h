/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * --corners and --gaps for the commands that fit a loaded input (fit,
 * sample, plot, and any command that wants the same pieces): the input cut
 * by l1s_split_pieces, every piece fitted by l1s_fit_piece (functional
 * data: l1s_fit_functional on the piece's rows), and the table layout of
 * "one row per input row": the pieces' rows in order, a corner row twice
 * (the end of one piece, the start of the next), a row in no piece (a NaN
 * row, the point of a piece of one point) once with piece -1, a dropped
 * duplicate not at all.
 */
#ifndef L1S_CLI_PIECES_H
#define L1S_CLI_PIECES_H

#include <stddef.h>

#include "l1spline/l1spline.h"

#include "data.h"
#include "opts.h"
#include "progress.h"

typedef struct cli_piece_fit {
    l1s_piece piece;
    size_t rows;   /* fitted rows (the piece's rows minus dropped duplicates) */
    size_t *src;   /* input row of each */
    double *u;     /* rows parameters (functional: the x values) */
    double *deriv; /* K blocks of rows x dim: D^1..D^K */
} cli_piece_fit;

/* One row of the output table: row r of piece `piece`, or input row r in
 * no piece (piece == -1). */
typedef struct cli_piece_row {
    long piece;
    size_t r;
} cli_piece_row;

typedef struct cli_pieces {
    size_t count;       /* pieces */
    cli_piece_fit *p;   /* count fits, in order */
    size_t nrows;       /* table rows */
    cli_piece_row *row; /* nrows */
    size_t skipped;     /* input rows in no piece (NaN rows included) */
    size_t dropped;     /* duplicates dropped */
    int order;
    size_t dim;
} cli_pieces;

/* Cuts and fits the loaded data of o into *out (freed with
 * cli_pieces_free, also on failure). On failure the diagnostic is printed
 * and the exit status returned. */
int cli_fit_pieces(const cli_opts *o, cli_data *dt, cli_pieces *out, cli_progress *prog);
void cli_pieces_free(cli_pieces *p);

/* Unless o->quiet, the note on stderr that counts the pieces, the corners
 * and the rows in no piece (and the dropped duplicates): after the output
 * is complete, so a failure is one line. */
void cli_pieces_note(const cli_opts *o, const cli_pieces *p);

/* Table row k of p as the fit command writes it (1 + (K + 1) dim + 1
 * values: u or x, D^0..D^K, piece); a row in no piece is NaN but its
 * piece, -1. dt: the data the pieces were fitted from. */
void cli_pieces_table_row(const cli_pieces *p, const cli_data *dt, size_t k, double *vals);

/* The curve of piece i (free with l1s_curve_free) on the piece's
 * parameters (an uncut closed input: the closed curve of the plain fit).
 * On failure the message is printed and the exit status returned. */
int cli_piece_curve(const cli_opts *o, const cli_pieces *p, const cli_data *dt, size_t i,
                    l1s_curve **curve);

/* The pieces as curves, for pictures: every piece's curve, and the points
 * in pieces (each input row once, in table order: rows x dim) with their
 * parameters (functional data: x). */
typedef struct cli_piece_curves {
    cli_pieces p;
    l1s_curve **curve; /* p.count */
    double *pts, *u;
    size_t rows;
} cli_piece_curves;

/* cli_fit_pieces, then the curves and points of *out (freed with
 * cli_piece_curves_free, also on failure). */
int cli_fit_piece_curves(const cli_opts *o, cli_data *dt, cli_piece_curves *out,
                         cli_progress *prog);
void cli_piece_curves_free(cli_piece_curves *c);

/* names (n of them, malloc'ed as cli_output_names makes them) with a last
 * column "piece" appended; NULL when out of memory (names then freed). */
char **cli_pieces_names(char **names, size_t *n);

#endif
