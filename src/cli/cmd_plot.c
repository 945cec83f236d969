/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline plot: the data, the fitted spline and, on request, its
 * curvature comb, a natural cubic spline and a global L1 spline through the
 * same points, as one self-contained SVG (plot_scene.c, svg.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "data.h"
#include "pieces.h"

#define COLOUR_L1 "#1f5fbf"
#define COLOUR_CUBIC "#d62728"
#define COLOUR_GLOBAL "#2a9d3a"

/* "local L1 spline C^2 (order 2)" and the like. */
static void describe(char *buf, size_t cap, cli_method_id m, int order)
{
    if (m == CLI_METHOD_LOCAL)
        snprintf(buf, cap, "local L1 spline C^%d (order %d, degree %d)", order, order,
                 2 * order + 1);
    else if (m == CLI_METHOD_GLOBAL_C1)
        snprintf(buf, cap, "global L1 spline C^1 (cubic)");
    else
        snprintf(buf, cap, "global L1 spline C^2 (quintic%s)",
                 m == CLI_METHOD_GLOBAL_TWO_STEP ? ", two-step" : "");
}

/* The picture of the fitted curve: its points, axes and labels. */
static void describe_plot(cli_plot *pl, const cli_opts *o, const cli_data *dt,
                          const l1s_curve *curve, const char *label)
{
    size_t d = dt->dim;
    memset(pl, 0, sizeof *pl);
    pl->d = d;
    pl->n = l1s_curve_knots(curve);
    pl->p = l1s_curve_derivs(curve, 0); /* the points fitted (repeats dropped) */
    if (o->functional || d == 1) {
        pl->x = l1s_curve_params(curve); /* functional, or a 1-D curve: x against u */
        pl->c0 = 0;
        pl->xlabel = dt->names[0];
        pl->ylabel = dt->names[1];
    } else {
        pl->c0 = o->plane[0];
        pl->c1 = o->plane[1];
        pl->equal_axes = 1;
        pl->xlabel = dt->names[1 + pl->c0];
        pl->ylabel = dt->names[1 + pl->c1];
    }
    if (o->xlabel)
        pl->xlabel = o->xlabel;
    if (o->ylabel)
        pl->ylabel = o->ylabel;
    pl->zoom_set = o->zoom_set;
    memcpy(pl->zoom, o->zoom, sizeof pl->zoom);
    pl->max_vertices = 4000;
    pl->max_markers = 2500;
    pl->max_teeth = 800;
    pl->curves[0] = (cli_curve_view){label, COLOUR_L1, 0, curve, NULL, o->curvature};
    pl->ncurves = 1;
}

/* --compare cubic: the cubic spline through the fitted points. */
static int add_cubic(cli_plot *pl, const cli_opts *o, const l1s_curve *curve, cli_cubic *cubic,
                     cli_progress *prog)
{
    int closed = l1s_curve_closed(curve);
    char what[64];
    snprintf(what, sizeof what, "cubic spline through %zu points", pl->n);
    cli_progress_begin(prog, what, 0, CLI_UNIT_NONE);
    int built = cli_cubic_build(cubic, pl->n, pl->d, l1s_curve_params(curve), pl->p, closed,
                                l1s_curve_end(curve));
    cli_progress_end(prog);
    if (built < 0) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    pl->curves[pl->ncurves++] =
        (cli_curve_view){closed ? "periodic cubic spline C^2" : "natural cubic spline C^2",
                         COLOUR_CUBIC,
                         1,
                         NULL,
                         cubic,
                         o->curvature};
    return CLI_OK;
}

int cli_cmd_plot(int argc, char **argv)
{
    cli_opts o;
    cli_opts_init(&o, "plot");
    int rc = cli_parse(CLI_CMD_PLOT, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_plot(), CLI_OK) : rc;
    cli_out *out;
    if ((rc = cli_out_open(&out, o.output)) != CLI_OK)
        return rc;
    cli_progress *prog = cli_progress_new(&o);
    cli_data dt;
    l1s_curve *curve = NULL, *global = NULL;
    cli_cubic cubic = {0};
    cli_piece_curves pcs = {0};
    if ((rc = cli_data_load(&o, &dt, prog)) != CLI_OK)
        goto end;
    size_t d = dt.dim;
    if (!o.functional && (size_t)o.plane[1] >= d && d >= 2) {
        cli_error("plot: --plane %c%c needs 3 coordinates, the input has %zu", 'x' + o.plane[0],
                  'x' + o.plane[1], d);
        rc = CLI_INPUT;
        goto end;
    }
    l1s_report rep;
    if (cli_cuts(&o) ? (rc = cli_fit_piece_curves(&o, &dt, &pcs, prog)) != CLI_OK
                     : (rc = cli_fit_curve(&o, &dt, &curve, &rep, prog)) != CLI_OK)
        goto end;
    if (o.functional && d > 1 && !o.quiet)
        cli_error("plot: drawing column %s, the first of %zu value columns", dt.names[1], d);

    cli_plot pl;
    char title[512], l1[128], gl[128];
    /* A fit sets curve, the pieces' fit pcs.curve[0.. count >= 1). */
    const l1s_curve *first =
        curve ? curve : pcs.curve[0]; // NOLINT(clang-analyzer-core.NullDereference)
    describe(l1, sizeof l1, o.method, l1s_curve_order(first)); /* a saved fit's own order */
    describe_plot(&pl, &o, &dt, first, l1);
    if (!curve) { /* pieces: all their points, one curve of pieces */
        pl.n = pcs.rows, pl.p = pcs.pts, pl.x = pl.x ? pcs.u : NULL;
        pl.more = (const l1s_curve *const *)pcs.curve + 1;
        pl.nmore = pcs.p.count - 1;
    }
    if ((o.compare & CLI_COMPARE_CUBIC) && (rc = add_cubic(&pl, &o, curve, &cubic, prog)) != CLI_OK)
        goto end;
    if (o.compare & CLI_COMPARE_GLOBAL) {
        cli_opts g = o;
        int K = l1s_curve_order(curve);
        g.method = K >= 2 ? CLI_METHOD_GLOBAL_C2 : CLI_METHOD_GLOBAL_C1;
        g.order = K >= 2 ? 2 : 1;
        g.from_fit = -1; /* a saved fit's points are refitted */
        g.command = "plot --compare global";
        g.quiet = 1;
        describe(gl, sizeof gl, g.method, g.order);
        if ((rc = cli_fit_curve(&g, &dt, &global, &rep, prog)) != CLI_OK)
            goto end;
        pl.curves[pl.ncurves++] = (cli_curve_view){gl, COLOUR_GLOBAL, 1, global, NULL, o.curvature};
    }
    if (o.title)
        snprintf(title, sizeof title, "%s", o.title);
    else
        snprintf(title, sizeof title, "l1spline: %s, %zu points%s", l1, pl.n,
                 o.compare & CLI_COMPARE_CUBIC ? ", with a cubic spline" : "");
    pl.title = title;
    cli_progress_begin(prog, "drawing", 0, CLI_UNIT_NONE);
    rc = cli_plot_svg(out, &pl);
    cli_progress_end(prog);
    if (rc == CLI_OK && !curve)
        cli_pieces_note(&o, &pcs.p);
end:
    cli_progress_free(prog);
    cli_cubic_free(&cubic);
    l1s_curve_free(curve);
    l1s_curve_free(global);
    cli_piece_curves_free(&pcs);
    cli_data_free(&dt);
    if (rc == CLI_OK || cli_out_failed(out))
        return cli_out_commit(out);
    cli_out_abort(out);
    return rc;
}
