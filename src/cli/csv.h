/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * CSV, one line at a time: the separator rule, data rows and the header
 * row (input.c cuts its blocks into lines and calls these).
 *
 * The separator rule: one separator per file, decided by the first data
 * row: a comma if it has one, else a semicolon, else a tab, else runs of
 * blanks. Blanks (spaces, and tabs when the separator is not a tab) are
 * allowed around every field. Every field is exactly one number; a row
 * that has anything else in a field (a second number, another separator,
 * a stray character) is an error naming its line and field, never a
 * silent misread. A header row is split with the data's separator.
 */
#ifndef L1S_CLI_CSV_H
#define L1S_CLI_CSV_H

#include <stddef.h>

#define CLI_CSV_BLANKS ' ' /* the "separator" of blank-separated input */

typedef struct cli_csv_ctx {
    const char *name;   /* FILE of diagnostics */
    char sep;           /* ',', ';', '\t' or CLI_CSV_BLANKS */
    size_t sep_line;    /* the line that decided it */
    size_t expect;      /* fields per row */
    size_t expect_line; /* the line that set it */
    int expect_header;  /* ... and whether that line is the header */
    int allow_nan;      /* --gaps: a NaN field is a value (a gap row) */
    int quiet;          /* cli_csv_row only checks: no message */
} cli_csv_ctx;

/* 1 for a line with content (not blank, not a # comment). */
int cli_csv_content(const char *ls, const char *le);
/* The separator that a first data row [ls, le) decides (see the top). */
char cli_csv_sep(const char *ls, const char *le);
/* Number of fields of a line split by sep. */
size_t cli_csv_fields(const char *ls, const char *le, char sep);
/* Parses the data row [ls, le) (line lineno) into out[0..c->expect), or
 * prints why not (unless c->quiet) and returns CLI_INPUT. Reads nothing
 * outside [ls, le). */
int cli_csv_row(const cli_csv_ctx *c, size_t lineno, const char *ls, const char *le, double *out);
/* The names of a header row split by sep; with decide, only if none of its
 * fields is a number (else *names = NULL: the line is data). Returns CLI_OK
 * or CLI_INTERNAL (out of memory). */
int cli_csv_header(const char *ls, const char *le, char sep, int decide, char ***names, size_t *n);
#endif
