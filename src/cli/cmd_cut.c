/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline cut and l1spline measure: the library's exact queries from the
 * command line. cut: every parameter where one coordinate equals a value
 * (l1s_curve_solve), as rows kind (0 a point, 1 an interval), t0, t1, the
 * position at t0 and at t1. measure: the domain, the arc length and the
 * integral of every coordinate over [--from, --to], and the enclosed area
 * of a closed plane curve.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "job.h"

/* The coordinate --coord names: a column name, or a 0-based index. */
static int coord_index(const cli_opts *o, const cli_data *dt, size_t *coord)
{
    for (size_t c = 0; c < dt->dim; c++)
        if (strcmp(o->coord, dt->names[1 + c]) == 0) {
            *coord = c;
            return CLI_OK;
        }
    char *end;
    unsigned long long k = strtoull(o->coord, &end, 10);
    if (*o->coord >= '0' && *o->coord <= '9' && !*end && k < dt->dim) {
        *coord = (size_t)k;
        return CLI_OK;
    }
    char list[256];
    size_t len = 0;
    for (size_t c = 0; c < dt->dim && len < sizeof list; c++)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s'%s'", c ? ", " : "",
                                dt->names[1 + c]);
    cli_error("--coord: expected a value column (%s) or an index from 0 to %zu, got '%s'", list,
              dt->dim - 1, o->coord);
    return CLI_INPUT;
}

typedef struct cut_rows {
    const l1s_root *roots;
    const double *pos; /* 2 x dim per root: at t0, at t1 */
    size_t dim;
} cut_rows;

static void cut_row(const void *ctx, size_t r, double *vals)
{
    const cut_rows *c = ctx;
    vals[0] = c->roots[r].kind == L1S_ROOT_INTERVAL ? 1.0 : 0.0;
    vals[1] = c->roots[r].t0;
    vals[2] = c->roots[r].t1;
    memcpy(vals + 3, c->pos + r * 2 * c->dim, 2 * c->dim * sizeof(double));
}

static int cut_curve(const cli_opts *o, cli_format fmt, cli_out *out, cli_data *dt,
                     cli_progress *prog)
{
    size_t coord;
    int rc = coord_index(o, dt, &coord);
    if (rc != CLI_OK)
        return rc;
    l1s_report rep;
    l1s_curve *curve = NULL;
    if ((rc = cli_fit_curve(o, dt, &curve, &rep, prog)) != CLI_OK)
        return rc;
    size_t count = 0, dim = dt->dim;
    l1s_root *roots = NULL;
    double *t = NULL, *pos = NULL;
    char **names = NULL;
    size_t ncols = 3 + 2 * dim;
    l1s_status st = l1s_curve_solve(curve, coord, o->value, 0, NULL, &count);
    if (st == L1S_OK) {
        roots = malloc((count ? count : 1) * sizeof *roots);
        t = malloc((2 * count + 1) * sizeof(double));
        pos = malloc((2 * count * dim + 1) * sizeof(double));
        names = calloc(ncols, sizeof *names);
        if (!roots || !t || !pos || !names)
            st = L1S_ERR_NOMEM;
        else
            st = l1s_curve_solve(curve, coord, o->value, count, roots, &count);
    }
    /* Intervals through a closed curve's seam end past the end: wrapped
     * by the evaluation. */
    for (size_t k = 0; st == L1S_OK && k < count; k++) {
        t[2 * k] = roots[k].t0;
        t[2 * k + 1] = roots[k].t1;
    }
    if (st == L1S_OK && count)
        st = l1s_curve_eval(curve, 2 * count, t, 0, pos, NULL);
    static const char *const fixed[] = {"kind", "t0", "t1"};
    for (size_t c = 0; st == L1S_OK && c < ncols; c++) {
        char buf[300];
        if (c < 3)
            snprintf(buf, sizeof buf, "%s", fixed[c]);
        else
            snprintf(buf, sizeof buf, "%.280s_%s", dt->names[1 + (c - 3) % dim],
                     c - 3 < dim ? "t0" : "t1");
        if (!(names[c] = strdup(buf)))
            st = L1S_ERR_NOMEM;
    }
    if (st != L1S_OK) {
        cli_error("cut: %s", l1s_status_message(st));
        rc = CLI_INTERNAL;
    } else {
        cli_writer w;
        cut_rows r = {roots, pos, dim};
        rc = cli_writer_begin(&w, out, fmt, ncols, (const char *const *)names, count,
                              cli_threads(o), prog);
        if (rc == CLI_OK)
            rc = cli_writer_rows(&w, count, cut_row, &r);
        if (rc == CLI_OK)
            rc = cli_writer_end(&w);
    }
    cli_names_free(names, names ? ncols : 0);
    free(roots);
    free(t);
    free(pos);
    l1s_curve_free(curve);
    return rc;
}

static int cut_job(const cli_opts *o, cli_out *out, cli_data *dt, cli_progress *prog, void *ctx)
{
    return cut_curve(o, *(const cli_format *)ctx, out, dt, prog);
}

int cli_cmd_cut(int argc, char **argv)
{
    cli_opts o;
    cli_opts_init(&o, "cut");
    int rc = cli_parse(CLI_CMD_CUT, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_cut(), CLI_OK) : rc;
    cli_format fmt = cli_output_format(&o);
    if (fmt == CLI_FMT_AUTO)
        return CLI_INPUT;
    return cli_run_job(&o, cut_job, &fmt);
}

/* ---- measure ---- */

static int measure_curve(const cli_opts *o, cli_out *out, cli_data *dt, cli_progress *prog)
{
    l1s_report rep;
    l1s_curve *curve = NULL;
    int rc = cli_fit_curve(o, dt, &curve, &rep, prog);
    if (rc != CLI_OK)
        return rc;
    double start = l1s_curve_start(curve), end = l1s_curve_end(curve);
    double t0 = o->from_set ? o->from : start, t1 = o->to_set ? o->to : end;
    int closed = l1s_curve_closed(curve);
    char b1[32], b2[32], b3[32], b4[32];
    if (!closed && (t0 < start || t1 > end || t0 > end || t1 < start)) {
        cli_error("measure: [%s, %s] is not inside the curve's domain [%s, %s]", cli_num(t0, b1),
                  cli_num(t1, b2), cli_num(start, b3), cli_num(end, b4));
        l1s_curve_free(curve);
        return CLI_INPUT;
    }
    if (!(t0 <= t1)) {
        cli_error("measure: --from %s is after the end %s", cli_num(t0, b1), cli_num(t1, b2));
        l1s_curve_free(curve);
        return CLI_INPUT;
    }
    size_t dim = dt->dim;
    double *integral = malloc(dim * sizeof(double)), length = 0, area = 0;
    l1s_status st = integral ? l1s_curve_integral(curve, t0, t1, integral) : L1S_ERR_NOMEM;
    const char *what = "integral";
    if (st == L1S_OK && !o->functional) {
        what = "length";
        st = l1s_curve_length(curve, t0, t1, &length);
    }
    int has_area = closed && dim == 2 && !o->functional;
    if (st == L1S_OK && has_area) {
        what = "area";
        st = l1s_curve_area(curve, &area);
    }
    if (st == L1S_ERR_NOT_FINITE) {
        /* Integrals of coordinates of 1e300 over parameters of 1e300. */
        cli_error("measure: the %s exceeds the range of double (the coordinates are too large)",
                  what);
        rc = CLI_INPUT;
    } else if (st != L1S_OK) {
        cli_error("measure: %s", l1s_status_message(st));
        rc = CLI_INTERNAL;
    } else {
        cli_out_str(out, "quantity,value\n");
        cli_out_printf(out, "start,%.17g\nend,%.17g\nfrom,%.17g\nto,%.17g\n", start, end, t0, t1);
        if (!o->functional) /* a functional fit's length would be y's, not the graph's */
            cli_out_printf(out, "length,%.17g\n", length);
        for (size_t c = 0; c < dim; c++)
            cli_out_printf(out, "integral_%s,%.17g\n", dt->names[1 + c], integral[c]);
        if (has_area)
            cli_out_printf(out, "area,%.17g\n", area);
    }
    free(integral);
    l1s_curve_free(curve);
    return rc;
}

static int measure_job(const cli_opts *o, cli_out *out, cli_data *dt, cli_progress *prog, void *ctx)
{
    (void)ctx;
    return measure_curve(o, out, dt, prog);
}

int cli_cmd_measure(int argc, char **argv)
{
    cli_opts o;
    cli_opts_init(&o, "measure");
    int rc = cli_parse(CLI_CMD_MEASURE, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_measure(), CLI_OK) : rc;
    return cli_run_job(&o, measure_job, NULL);
}
