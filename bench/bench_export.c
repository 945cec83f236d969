/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline export's writers (src/cli/export.c) at two sizes, to show they
 * are O(n): the B-spline of the curve (l1s_curve_bspline and, for the
 * graph, nothing more) written as DXF, JSON and .npy (d = 3, K = 2) and as
 * an SVG path (the x-y projection of the same points, d = 2, K = 1 exact
 * Beziers and K = 2 cubic pieces within the default tolerance), on fits of
 * bench_points3(n). The fit is set-up, not timed; every iteration writes a
 * temporary file in $TMPDIR (or /tmp) and discards it, so the time
 * includes formatting and the write, as `l1spline export` spends it after
 * the fit. Seconds per knot should match between the sizes.
 */
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "export.h"
#include "out.h"

typedef enum export_op { EXP_DXF, EXP_JSON, EXP_NPY, EXP_SVG1, EXP_SVG2, EXP_OPS } export_op;

static l1s_status fit_points(size_t n, size_t d, int order, l1s_curve **out)
{
    const double *p = bench_points3(n);
    if (!p)
        return L1S_ERR_NOMEM;
    double *q = malloc(n * d * sizeof(double));
    if (!q)
        return L1S_ERR_NOMEM;
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < d; c++)
            q[i * d + c] = p[i * 3 + c];
    l1s_options o;
    l1s_options_init(&o);
    o.order = order;
    o.drop_duplicates = 1; /* a projection may repeat a point */
    l1s_status s = l1s_curve_fit(out, n, d, q, NULL, &o, NULL);
    free(q);
    return s;
}

/* One export into a temporary file, discarded. */
static int export_once(export_op op, const l1s_curve *c, const char *path)
{
    cli_out *out;
    if (cli_out_open(&out, path) != 0)
        return 1;
    cli_bspline b;
    int rc = cli_bspline_build(c, 0, &b);
    if (rc == 0) {
        size_t pieces;
        double tol;
        switch (op) {
        case EXP_DXF:
            rc = cli_export_dxf(out, &b);
            break;
        case EXP_JSON:
            rc = cli_export_json(out, &b, 0);
            break;
        case EXP_NPY:
            rc = cli_export_npy(out, &b);
            break;
        default:
            rc = cli_export_svg(out, c, 0, &b, 0, &pieces, &tol);
        }
        cli_bspline_free(&b);
    }
    cli_out_flush(out);
    rc |= cli_out_failed(out);
    cli_out_abort(out);
    return rc;
}

static void bm_export(gb_state *st, void *user)
{
    export_op op = (export_op)(size_t)user;
    size_t n = (size_t)gb_range(st, 0);
    int svg = op == EXP_SVG1 || op == EXP_SVG2;
    l1s_curve *c = NULL;
    l1s_status s = fit_points(n, svg ? 2 : 3, op == EXP_SVG1 ? 1 : 2, &c);
    static const char *const ext[] = {"dxf", "json", "npy", "svg", "svg"};
    const char *tmp = getenv("TMPDIR");
    char path[512];
    snprintf(path, sizeof path, "%s/l1s_bench_export.%s", tmp && *tmp ? tmp : "/tmp", ext[op]);
    if (s != L1S_OK) {
        gb_skip_with_error(st, l1s_status_message(s));
    } else {
        while (gb_keep_running(st)) {
            if (export_once(op, c, path) != 0) {
                gb_skip_with_error(st, "export failed");
                break;
            }
        }
        gb_set_items_processed(st, gb_iterations(st) * (int64_t)n);
        gb_counter(st, "s_per_knot", (double)(gb_iterations(st) * (int64_t)n), GB_COUNTER_INV_RATE);
    }
    l1s_curve_free(c);
}

void bench_register_export(void)
{
    static const char *const names[] = {"export/dxf/curve_d3/K:2", "export/json/curve_d3/K:2",
                                        "export/npy/curve_d3/K:2", "export/svg/curve_d2/K:1",
                                        "export/svg/curve_d2/K:2"};
    for (size_t op = 0; op < EXP_OPS; op++) {
        gb_bench *b = bench_common(gb_register(names[op], bm_export, (void *)op), 0);
        gb_unit_set(gb_arg(gb_arg(b, 100000), 1000000), GB_MS);
    }
}
