/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline export: fits the input as sample does and writes the spline for
 * CAD and plotting: DXF (a SPLINE entity), SVG (a path), JSON or .npy (the
 * clamped B-spline). Writers: export.c.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "export.h"
#include "job.h"
#include "pieces.h"

/* The format of o: --export-format, else OUT's extension. */
static int export_format(const cli_opts *o)
{
    if (o->export_fmt != CLI_EXPORT_AUTO)
        return o->export_fmt;
    const char *dot = o->output && !cli_is_stdio(o->output) ? strrchr(o->output, '.') : NULL;
    static const struct {
        const char *ext;
        int fmt;
    } exts[] = {{".dxf", CLI_EXPORT_DXF},
                {".svg", CLI_EXPORT_SVG},
                {".json", CLI_EXPORT_JSON},
                {".npy", CLI_EXPORT_NPY}};
    if (dot)
        for (size_t i = 0; i < sizeof exts / sizeof exts[0]; i++)
            if (strcasecmp(dot, exts[i].ext) == 0)
                return exts[i].fmt;
    if (!o->output || cli_is_stdio(o->output))
        cli_error("export: give -o OUT.dxf, .svg, .json or .npy, or --export-format F for "
                  "standard output");
    else
        cli_error("export: cannot tell the format of '%s' from its extension (.dxf, .svg, "
                  ".json or .npy; or give --export-format)",
                  o->output);
    return CLI_EXPORT_AUTO;
}

/* --corners, --gaps: every piece's B-spline, in order, into one DXF file
 * (a SPLINE entity a piece) or one JSON object (a list of pieces). */
static int write_pieces(const cli_opts *o, int fmt, cli_out *out, cli_data *dt, cli_progress *prog)
{
    if (fmt != CLI_EXPORT_DXF && fmt != CLI_EXPORT_JSON) {
        cli_error("export: --corners and --gaps write .dxf (a SPLINE entity a piece) or .json "
                  "(a list of pieces), not %s",
                  fmt == CLI_EXPORT_SVG ? ".svg" : ".npy");
        return CLI_INPUT;
    }
    cli_pieces p;
    int rc = cli_fit_pieces(o, dt, &p, prog);
    cli_bspline *b = rc == CLI_OK ? calloc(p.count, sizeof *b) : NULL;
    if (rc == CLI_OK && !b) {
        cli_error("out of memory");
        rc = CLI_INTERNAL;
    }
    size_t built = 0;
    for (; rc == CLI_OK && built < p.count; built++) {
        l1s_curve *curve = NULL;
        if ((rc = cli_piece_curve(o, &p, dt, built, &curve)) != CLI_OK)
            break;
        rc = cli_bspline_build(curve, o->functional, &b[built]);
        l1s_curve_free(curve);
    }
    if (rc == CLI_OK)
        rc = fmt == CLI_EXPORT_DXF ? cli_export_dxf(out, b, p.count)
                                   : cli_export_json(out, b, p.count, o->functional, 1);
    for (size_t k = 0; b && k < p.count; k++)
        cli_bspline_free(&b[k]);
    free(b);
    if (rc == CLI_OK)
        cli_pieces_note(o, &p);
    cli_pieces_free(&p);
    return rc;
}

static int write_export(const cli_opts *o, int fmt, cli_out *out, cli_data *dt, cli_progress *prog)
{
    if (cli_cuts(o))
        return write_pieces(o, fmt, out, dt, prog);
    l1s_report rep;
    l1s_curve *curve = NULL;
    int rc = cli_fit_curve(o, dt, &curve, &rep, prog);
    if (rc != CLI_OK)
        return rc;
    cli_bspline b;
    if ((rc = cli_bspline_build(curve, o->functional, &b)) == CLI_OK) {
        switch (fmt) {
        case CLI_EXPORT_DXF:
            rc = cli_export_dxf(out, &b, 1);
            break;
        case CLI_EXPORT_JSON:
            rc = cli_export_json(out, &b, 1, o->functional, 0);
            break;
        case CLI_EXPORT_NPY:
            rc = cli_export_npy(out, &b);
            break;
        default: {
            size_t pieces = 0;
            double tol = 0;
            rc = cli_export_svg(out, curve, o->functional, &b, o->svg_tolerance, &pieces, &tol);
            if (rc == CLI_OK && !o->quiet && l1s_curve_order(curve) > 1)
                cli_error("export: order %d drawn as %zu cubic pieces within %g of the curve",
                          l1s_curve_order(curve), pieces, tol);
        }
        }
        cli_bspline_free(&b);
    }
    l1s_curve_free(curve);
    return rc;
}

static int export_job(const cli_opts *o, cli_out *out, cli_data *dt, cli_progress *prog, void *ctx)
{
    return write_export(o, *(const int *)ctx, out, dt, prog);
}

int cli_cmd_export(int argc, char **argv)
{
    cli_opts o;
    cli_opts_init(&o, "export");
    int rc = cli_parse(CLI_CMD_EXPORT, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_export(), CLI_OK) : rc;
    int fmt = export_format(&o);
    if (fmt == CLI_EXPORT_AUTO)
        return CLI_INPUT;
    return cli_run_job(&o, export_job, &fmt);
}
