/* l1spline fit: the derivatives D^1..D^K at every input point. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

typedef struct fit_rows {
    const double *u;     /* rows */
    const double *d0;    /* rows x dim */
    const double *deriv; /* K blocks of rows x dim */
    size_t rows, dim;
    int order;
} fit_rows;

static void fit_row(const void *ctx, size_t r, double *vals)
{
    const fit_rows *f = ctx;
    size_t dim = f->dim, block = f->rows * dim;
    vals[0] = f->u[r];
    memcpy(vals + 1, f->d0 + r * dim, dim * sizeof(double));
    for (int j = 1; j <= f->order; j++)
        memcpy(vals + 1 + (size_t)j * dim, f->deriv + (size_t)(j - 1) * block + r * dim,
               dim * sizeof(double));
}

/* Drops consecutive repeats in place, the library's rule (a row equal to
 * the input row before it); returns the rows kept. */
static size_t compact(double *p, size_t n, size_t d)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (i > 0) {
            size_t c = 0;
            while (c < d && p[i * d + c] == p[(i - 1) * d + c])
                c++;
            if (c == d)
                continue;
        }
        if (m != i)
            memcpy(p + m * d, p + i * d, d * sizeof(double));
        m++;
    }
    return m;
}

int cli_cmd_fit(int argc, char **argv)
{
    cli_opts o = {.command = "fit", .order = 1};
    int rc = cli_parse(CLI_CMD_FIT, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_fit(), CLI_OK) : rc;
    cli_out *out;
    if ((rc = cli_out_open(&out, o.output)) != CLI_OK)
        return rc;
    cli_data dt;
    if ((rc = cli_data_load(&o, &dt)) != CLI_OK) {
        cli_out_abort(out);
        return rc;
    }
    size_t n = dt.n, dim = dt.dim, K = (size_t)o.order;
    double *deriv = NULL, *u = NULL;
    if (n > SIZE_MAX / sizeof(double) / dim / K)
        goto nomem;
    deriv = malloc(K * n * dim * sizeof(double));
    if (!deriv)
        goto nomem;
    l1s_options lib;
    cli_lib_options(&o, &lib);
    l1s_report rep;
    l1s_status st;
    fit_rows f = {NULL, dt.y, deriv, n, dim, o.order};
    if (o.functional) {
        st = l1s_fit_functional(n, dim, dt.x, dt.y, &lib, deriv, &rep);
        f.u = dt.x;
    } else {
        if (!(u = malloc(n * sizeof(double))))
            goto nomem;
        st = l1s_fit_curve(n, dim, dt.y, NULL, &lib, u, deriv, &rep);
        f.u = u;
    }
    if (st != L1S_OK) {
        rc = cli_fit_failed(&o, &dt, st, &rep);
        goto fail;
    }
    f.rows = rep.points;
    if (!o.functional && rep.dropped) {
        /* D^0 of the rows written: the input without its repeats. */
        if (compact(dt.y, n, dim) != rep.points) {
            cli_error("internal error: the duplicate count disagrees with the library");
            rc = CLI_INTERNAL;
            goto fail;
        }
    }
    if (o.drop_duplicates && !o.quiet)
        cli_error("dropped %zu duplicate point%s", rep.dropped, rep.dropped == 1 ? "" : "s");
    if ((rc = cli_data_header(out, &dt, o.order, 0)) != CLI_OK)
        goto fail;
    rc = cli_out_rows(out, f.rows, 1 + (K + 1) * dim, fit_row, &f, cli_threads(&o));
    if (rc != CLI_OK)
        goto fail;
    free(deriv);
    free(u);
    cli_data_free(&dt);
    return cli_out_commit(out);
nomem:
    cli_error("out of memory");
    rc = CLI_INTERNAL;
fail:
    free(deriv);
    free(u);
    cli_data_free(&dt);
    cli_out_abort(out);
    return rc;
}
