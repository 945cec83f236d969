/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * From a table to the library's arrays, column names, and a failed fit's
 * status and report turned back into a diagnostic at the input's line and
 * field (or record and column).
 */
#ifndef L1S_CLI_DATA_H
#define L1S_CLI_DATA_H

#include <stddef.h>

#include "cli.h"
#include "input.h"

typedef struct cli_data {
    cli_table t;
    size_t n;     /* points */
    size_t dim;   /* m (functional) or d (parametric) */
    double *x;    /* functional: n abscissae; else NULL */
    double *y;    /* n x dim: values (functional) or points */
    char **names; /* 1 + dim column names: parameter (x or u), then values */
    void *map;    /* y lies in this mapping of the input (see cli_table) */
    size_t map_len;
    /* A saved fit as input (fitfile.h): the Hermite data of the spline. */
    int fitted;     /* the input is a saved fit: the fields below are set */
    int order;      /* its K */
    size_t knots;   /* n, or n - 1 for a closed fit (its closing repeat) */
    double *u;      /* n parameters: the knots', then (closed) the period end */
    double *derivs; /* K + 1 blocks of knots x dim: D^0..D^K */
} cli_data;

/* Column names for data of `dim` values: header names where there are
 * any, else x, y.. / u, x, y, z... (1 + dim strings, malloc'ed). */
char **cli_column_names(const cli_opts *o, char *const *header, size_t dim);
/* Frees n names (NULL-safe). */
void cli_names_free(char **names, size_t n);

/* Reads the input of o and checks its shape (columns, point count). */
int cli_data_load(const cli_opts *o, cli_data *data, cli_progress *prog);
void cli_data_free(cli_data *data);

/* Prints the diagnostic of a failed fit, mapped to the input line, and
 * returns the exit status. */
int cli_fit_failed(const cli_opts *o, const cli_data *data, l1s_status st, const l1s_report *rep,
                   const cli_method *method);

/* The names of the output columns: the parameter's name, the value
 * columns, then dJ_NAME for J = 1..derivs, then "curvature" if asked.
 * *n receives the count; free with cli_names_free. */
char **cli_output_names(const cli_data *dt, int derivs, int curvature, size_t *n);

/* Fits the curve of o's data (functional or parametric): *curve; on
 * failure the diagnostic is printed. A saved fit (dt->fitted) is not
 * refitted but built from its derivatives, unless o->from_fit < 0 (a
 * comparison's refit of the same points). */
int cli_fit_curve(const cli_opts *o, cli_data *dt, l1s_curve **curve, l1s_report *rep,
                  cli_progress *prog);

#endif
