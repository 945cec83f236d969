/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline export's writers: the fitted curve as a clamped B-spline
 * (l1s_curve_bspline) in DXF (SPLINE entity), JSON or .npy, and as an SVG
 * path (exact cubic Beziers at order 1, cubic pieces within a tolerance
 * above). Functional fits are written as their graph (x, y1..ym): x's
 * control points are the Greville abscissae, which represent x(t) = t
 * exactly.
 */
#ifndef L1S_CLI_EXPORT_H
#define L1S_CLI_EXPORT_H

#include <stddef.h>

#include "l1spline/l1spline.h"
#include "out.h"

typedef struct cli_bspline {
    int degree;    /* 2K + 1 */
    size_t dim;    /* coordinates of a control point (functional: 1 + m) */
    size_t nknots; /* degree + 1 + nctrl */
    size_t nctrl;  /* control points */
    int closed;    /* a closed curve (first control point = last) */
    double *knots; /* nknots */
    double *ctrl;  /* nctrl x dim, row-major */
} cli_bspline;

/* The B-spline of the curve (functional: of its graph). Prints the
 * diagnostic on failure. */
int cli_bspline_build(const l1s_curve *cv, int functional, cli_bspline *b);
void cli_bspline_free(cli_bspline *b);

/* ASCII DXF (AC1015: HEADER and ENTITIES sections) with one SPLINE entity
 * of the B-spline; dim 2 (z = 0, planar flag and normal) or 3, else
 * CLI_INPUT with a message. */
int cli_export_dxf(cli_out *out, const cli_bspline *b);
/* {"degree", "dim", "closed", "functional", "knots", "control_points"}. */
int cli_export_json(cli_out *out, const cli_bspline *b, int functional);
/* One 1-D float64 .npy: degree, dim, closed, nknots, nctrl, then the
 * knots, then the control points row-major. */
int cli_export_npy(cli_out *out, const cli_bspline *b);
/* An SVG path of a planar curve (dim 2 after the graph): order 1 exact
 * cubic Beziers, else cubic Hermite pieces within tol (0: 1e-6 of the
 * control points' bounding-box diagonal); *pieces receives the number of
 * cubics written and *tol_used the tolerance. */
int cli_export_svg(cli_out *out, const l1s_curve *cv, int functional, const cli_bspline *b,
                   double tol, size_t *pieces, double *tol_used);

#endif
