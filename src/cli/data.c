/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * From a table to the library's arrays (functional: x and y split,
 * parametric: the table itself), column names, and a failed fit's status
 * and report turned back into a diagnostic at the input's line and field
 * (or record and column).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "data.h"
#include "fitfile.h"
#include "fitmsg.h"

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

void cli_names_free(char **names, size_t n)
{
    if (!names)
        return;
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

char **cli_column_names(const cli_opts *o, char *const *header, size_t dim)
{
    char **names = calloc(dim + 1, sizeof *names);
    if (!names)
        return NULL;
    for (size_t c = 0; c <= dim; c++) {
        char def[32];
        if (c == 0)
            snprintf(def, sizeof def, "%s", o->functional ? "x" : "u");
        else if (o->functional && dim == 1)
            snprintf(def, sizeof def, "y");
        else if (o->functional)
            snprintf(def, sizeof def, "y%zu", c);
        else if (dim <= 3)
            snprintf(def, sizeof def, "%c", "xyz"[c - 1]);
        else
            snprintf(def, sizeof def, "x%zu", c);
        /* Functional: header field c names column c; parametric: field c-1. */
        const char *h = NULL;
        if (header && (o->functional || c > 0))
            h = header[o->functional ? c : c - 1];
        if (!(names[c] = dup_str(h && *h ? h : def))) {
            cli_names_free(names, c);
            return NULL;
        }
    }
    return names;
}

int cli_data_load(const cli_opts *o, cli_data *dt, cli_progress *prog)
{
    memset(dt, 0, sizeof *dt);
    /* The first error in input order: a failing point before a bad row. */
    int rc = cli_table_read_first(o, o->input, &dt->t, prog, cli_table_point_earlier, o);
    if (rc != CLI_OK)
        return rc;
    cli_table *t = &dt->t;
    rc = CLI_INPUT;
    if (t->rows == 0) {
        if (t->binary)
            cli_error("%s: no data: the input is empty", t->name);
        else if (t->header_line)
            cli_error_at(t->name, t->header_line + 1, 1, "no data rows after the header");
        else
            cli_error_at(t->name, 1, 1, "no data: the input is empty");
        goto fail;
    }
    int taken = 0;
    if ((rc = cli_fitfile_take(o, dt, &taken)) != CLI_OK)
        goto fail;
    if (taken)
        return CLI_OK;
    rc = CLI_INPUT;
    if (o->functional && t->cols < 2) {
        if (t->binary)
            cli_error("%s: functional data need an x column and at least one y column, found 1 "
                      "column",
                      t->name);
        else
            cli_error_at(t->name, t->line[0], 2,
                         "functional data need an x column and at least one y column, found 1 "
                         "field");
        goto fail;
    }
    size_t need = o->functional && o->closed ? 3 : 2;
    /* Cut (--corners, --gaps): the pieces judge a short input, with the
     * stream's message for a pipe's. */
    if (t->rows < need && !(need == 2 && cli_cuts(o))) {
        cli_table_error(t, t->rows - 1, CLI_NO_COL, "too few points: %zu (at least %zu needed%s)",
                        t->rows, need, need == 3 ? " for --closed functional data" : "");
        goto fail;
    }
    dt->n = t->rows;
    if (o->functional) {
        size_t n = dt->n, m = t->cols - 1, w = t->cols;
        dt->dim = m;
        dt->x = malloc(n * sizeof(double));
        dt->y = malloc(n * m * sizeof(double));
        if (!dt->x || !dt->y)
            goto nomem;
        for (size_t i = 0; i < n; i++) {
            dt->x[i] = t->v[i * w];
            memcpy(dt->y + i * m, t->v + i * w + 1, m * sizeof(double));
        }
        cli_values_free(t->v, t->map, t->map_len);
        t->v = NULL;
        t->map = NULL;
    } else {
        /* The points are the table's values: no copy. */
        dt->dim = t->cols;
        dt->y = t->v;
        dt->map = t->map;
        dt->map_len = t->map_len;
        t->v = NULL;
        t->map = NULL;
    }
    if (!(dt->names = cli_column_names(o, t->names, dt->dim)))
        goto nomem;
    return CLI_OK;
nomem:
    cli_error("out of memory");
    rc = CLI_INTERNAL;
fail:
    cli_data_free(dt);
    return rc;
}

void cli_data_free(cli_data *dt)
{
    cli_names_free(dt->names, dt->dim + 1);
    free(dt->x);
    free(dt->u);
    free(dt->derivs);
    cli_values_free(dt->y, dt->map, dt->map_len);
    cli_table_free(&dt->t);
    memset(dt, 0, sizeof *dt);
}

int cli_fit_failed(const cli_opts *o, const cli_data *dt, l1s_status st, const l1s_report *rep,
                   const cli_method *method)
{
    const cli_table *t = &dt->t;
    size_t n = dt->n, m = dt->dim;
    size_t i = rep->index < n ? rep->index : n - 1;
    size_t first = o->functional ? 1 : 0; /* column of the first value */
    char a[32], b[32], w[48];
    int point_rc = cli_data_point_failed(o, dt, st, rep); /* fitmsg.c */
    if (point_rc >= 0)
        return point_rc;
    switch (st) {
    case L1S_ERR_NOT_INCREASING:
        if (o->functional && i > 0) {
            cli_table_error(t, i, 0, "x is not increasing: %s after %s %s", cli_num(dt->x[i], a),
                            cli_num(dt->x[i - 1], b), cli_table_where(t, i - 1, w));
            return CLI_INPUT;
        }
        break;
    case L1S_ERR_DUPLICATE:
        if (i > 0) {
            cli_table_error(t, i, CLI_NO_COL,
                            "duplicate point: equal to the previous point %s (use "
                            "--drop-duplicates to drop it)",
                            cli_table_where(t, i - 1, w));
            return CLI_INPUT;
        }
        break;
    case L1S_ERR_PERIOD: {
        size_t c = rep->column;
        const double *yl = dt->y + (n - 1) * m;
        if (c >= m || yl[c] == dt->y[c])
            for (c = 0; c + 1 < m && yl[c] == dt->y[c]; c++)
                ;
        cli_table_error(t, n - 1, first + c,
                        "--closed: the last row must repeat the first (%s): %s = %s here, %s "
                        "there",
                        cli_table_where(t, 0, w) + 3 /* past "on " or "at " */, dt->names[c + 1],
                        cli_num(yl[c], a), cli_num(dt->y[c], b));
        return CLI_INPUT;
    }
    case L1S_ERR_TOO_FEW:
        cli_table_error(t, n - 1, CLI_NO_COL,
                        "too few distinct points: %zu (a curve needs at least 2%s)", rep->index,
                        o->drop_duplicates ? " after dropping duplicates" : "");
        return CLI_INPUT;
    case L1S_ERR_NOT_FINITE:
        cli_table_error(t, i, rep->column < m ? first + rep->column : CLI_NO_COL,
                        "not a finite number");
        return CLI_INPUT;
    case L1S_ERR_SOLVER: {
        int status;
        long iterations;
        cli_method_solver(method, &status, &iterations);
        cli_error("%s: --method %s: the LP solver did not reach an optimum (GLPK status %d after "
                  "%ld iterations)",
                  o->command, cli_method_name(o->method), status, iterations);
        return CLI_INTERNAL;
    }
    default:
        return cli_fit_other_failed(o->command, st);
    }
    cli_table_error(t, i, CLI_NO_COL, "fit failed: %s", l1s_status_message(st));
    return CLI_INPUT;
}

char **cli_output_names(const cli_data *dt, int derivs, int curvature, size_t *count)
{
    size_t dim = dt->dim, total = 1 + ((size_t)derivs + 1) * dim + (curvature ? 1 : 0);
    char **names = calloc(total, sizeof *names);
    if (!names)
        return NULL;
    size_t k = 0;
    for (size_t c = 0; c <= dim; c++)
        if (!(names[k++] = dup_str(dt->names[c])))
            goto fail;
    for (int j = 1; j <= derivs; j++)
        for (size_t c = 0; c < dim; c++) {
            size_t len = strlen(dt->names[c + 1]) + 16;
            if (!(names[k] = malloc(len)))
                goto fail;
            snprintf(names[k++], len, "d%d_%s", j, dt->names[c + 1]);
        }
    if (curvature && !(names[k++] = dup_str("curvature")))
        goto fail;
    *count = total;
    return names;
fail:
    cli_names_free(names, total);
    return NULL;
}

int cli_fit_curve(const cli_opts *o, cli_data *dt, l1s_curve **curve, l1s_report *rep,
                  cli_progress *prog)
{
    if (cli_cuts(o)) { /* fit, sample, plot, export take the pieces' path (pieces.h) */
        cli_error("%s: --corners and --gaps are for fit, sample, plot and export; %s fits one "
                  "curve",
                  o->command, o->command);
        return CLI_INPUT;
    }
    if (dt->fitted && o->from_fit >= 0) {
        *rep = (l1s_report){0, 0, dt->n, 0};
        return cli_fitfile_curve(o, dt, curve, prog);
    }
    l1s_options lib;
    cli_lib_options(o, &lib);
    cli_method m;
    int rc = cli_method_begin(o->command, o->method, &m);
    if (rc != CLI_OK)
        return rc;
    char what[96];
    snprintf(what, sizeof what, "fitting %zu points", dt->n);
    cli_progress_begin(prog, what, 0, CLI_UNIT_POINTS);
    l1s_status st = o->functional ? l1s_curve_fit_functional_with(curve, dt->n, dt->dim, dt->x,
                                                                  dt->y, &lib, m.fn, m.ctx, rep)
                                  : l1s_curve_fit_with(curve, dt->n, dt->dim, dt->y, NULL, &lib,
                                                       m.fn, m.ctx, rep);
    cli_progress_add(prog, (double)dt->n);
    cli_progress_end(prog);
    if (st != L1S_OK)
        return cli_fit_failed(o, dt, st, rep, &m);
    if (o->drop_duplicates && !o->quiet)
        cli_error("dropped %zu duplicate point%s", rep->dropped, rep->dropped == 1 ? "" : "s");
    return CLI_OK;
}
