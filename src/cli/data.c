/*
 * From a parsed table to the library's arrays (functional: x and y split,
 * parametric: the table itself), column names, and a failed fit's status
 * and report turned back into a diagnostic at the input's line and field.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* Column names: the header's where it has one (and it is not empty), else
 * x, y (or y1..ym) for functional data and u, x, y, z (or x1..xd). */
static int make_names(const cli_opts *o, cli_data *dt)
{
    size_t dim = dt->dim;
    dt->names = calloc(dim + 1, sizeof *dt->names);
    if (!dt->names)
        return CLI_INTERNAL;
    const cli_table *t = &dt->t;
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
        if (t->names && (o->functional || c > 0))
            h = t->names[o->functional ? c : c - 1];
        if (!(dt->names[c] = dup_str(h && *h ? h : def)))
            return CLI_INTERNAL;
    }
    return CLI_OK;
}

int cli_data_load(const cli_opts *o, cli_data *dt)
{
    memset(dt, 0, sizeof *dt);
    int rc = cli_table_read(o->input, &dt->t);
    if (rc != CLI_OK)
        return rc;
    cli_table *t = &dt->t;
    rc = CLI_INPUT;
    if (t->rows == 0) {
        if (t->header_line)
            cli_error_at(t->name, t->header_line + 1, 1, "no data rows after the header");
        else
            cli_error_at(t->name, 1, 1, "no data: the input is empty");
        goto fail;
    }
    size_t last = t->line[t->rows - 1];
    if (o->functional && t->cols < 2) {
        cli_error_at(t->name, t->line[0], 2,
                     "functional data need an x column and at least one y column, found 1 "
                     "field");
        goto fail;
    }
    size_t need = o->functional && o->closed ? 3 : 2;
    if (t->rows < need) {
        cli_error_at(t->name, last, 1, "too few points: %zu (at least %zu needed%s)", t->rows, need,
                     need == 3 ? " for --closed functional data" : "");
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
        free(t->v);
        t->v = NULL;
    } else {
        dt->dim = t->cols;
        dt->y = t->v;
        t->v = NULL;
    }
    if (make_names(o, dt) != CLI_OK)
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
    if (dt->names)
        for (size_t c = 0; c <= dt->dim; c++)
            free(dt->names[c]);
    free(dt->names);
    free(dt->x);
    free(dt->y);
    cli_table_free(&dt->t);
    memset(dt, 0, sizeof *dt);
}

int cli_fit_failed(const cli_opts *o, const cli_data *dt, l1s_status st, const l1s_report *rep)
{
    const cli_table *t = &dt->t;
    size_t n = dt->n, m = dt->dim;
    size_t i = rep->index < n ? rep->index : n - 1;
    size_t line = t->line[i];
    size_t first = o->functional ? 2 : 1; /* field of the first value column */
    char a[32], b[32];
    switch (st) {
    case L1S_ERR_NOT_INCREASING:
        if (o->functional && i > 0) {
            cli_error_at(t->name, line, 1, "x is not increasing: %s after %s on line %zu",
                         cli_num(dt->x[i], a), cli_num(dt->x[i - 1], b), t->line[i - 1]);
            return CLI_INPUT;
        }
        break;
    case L1S_ERR_DUPLICATE:
        if (i > 0) {
            cli_error_at(t->name, line, 1,
                         "duplicate point: equal to the previous point on line %zu (use "
                         "--drop-duplicates to drop it)",
                         t->line[i - 1]);
            return CLI_INPUT;
        }
        break;
    case L1S_ERR_PERIOD: {
        size_t c = rep->column;
        const double *yl = dt->y + (n - 1) * m;
        if (c >= m || yl[c] == dt->y[c])
            for (c = 0; c + 1 < m && yl[c] == dt->y[c]; c++)
                ;
        cli_error_at(t->name, t->line[n - 1], first + c,
                     "--closed: the last row must repeat the first (line %zu): %s = %s here, %s "
                     "there",
                     t->line[0], dt->names[c + 1], cli_num(yl[c], a), cli_num(dt->y[c], b));
        return CLI_INPUT;
    }
    case L1S_ERR_TOO_FEW:
        cli_error_at(t->name, t->line[n - 1], 1,
                     "too few distinct points: %zu (a curve needs at least 2%s)", rep->index,
                     o->drop_duplicates ? " after dropping duplicates" : "");
        return CLI_INPUT;
    case L1S_ERR_NOT_FINITE:
        cli_error_at(t->name, line, rep->column < m ? first + rep->column : 1,
                     "not a finite number");
        return CLI_INPUT;
    case L1S_ERR_NOMEM:
    case L1S_ERR_THREAD:
    case L1S_ERR_OVERFLOW:
        cli_error("fit failed: %s", l1s_status_message(st));
        return CLI_INTERNAL;
    case L1S_ERR_ORDER:
    case L1S_ERR_ARG:
    case L1S_ERR_DIM:
        cli_error("%s: %s", o->command, l1s_status_message(st));
        return CLI_INPUT;
    default:
        cli_error("fit failed: %s", l1s_status_message(st));
        return CLI_INTERNAL;
    }
    cli_error_at(t->name, line, 1, "fit failed: %s", l1s_status_message(st));
    return CLI_INPUT;
}

int cli_data_header(cli_out *out, const cli_data *dt, int derivs, int curvature)
{
    size_t dim = dt->dim, total = 1 + ((size_t)derivs + 1) * dim + 1;
    char **names = calloc(total, sizeof *names);
    int rc = CLI_OK;
    size_t k = 0;
    if (!names)
        goto nomem;
    names[k++] = dt->names[0];
    for (size_t c = 0; c < dim; c++)
        names[k++] = dt->names[c + 1];
    for (int j = 1; j <= derivs; j++)
        for (size_t c = 0; c < dim; c++) {
            size_t len = strlen(dt->names[c + 1]) + 16;
            if (!(names[k] = malloc(len)))
                goto nomem;
            snprintf(names[k++], len, "d%d_%s", j, dt->names[c + 1]);
        }
    if (curvature)
        names[k++] = "curvature";
    cli_out_header(out, k, (const char *const *)names);
    goto done;
nomem:
    cli_error("out of memory");
    rc = CLI_INTERNAL;
done:
    for (size_t i = 1 + dim; names && i < k && i < 1 + ((size_t)derivs + 1) * dim; i++)
        free(names[i]);
    free(names);
    return rc;
}
