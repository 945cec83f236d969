/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Pictures: a self-contained SVG of the data points, up to four curves
 * (the L1 spline, a cubic spline, a global L1 spline) and their curvature
 * combs, with axes, a legend and a title. plot_scene.c computes what is
 * drawn (geometry in screen space, plot_geom.c), svg.c writes it.
 */
#ifndef L1S_CLI_PLOT_H
#define L1S_CLI_PLOT_H

#include <stddef.h>

#include "cubic.h"
#include "l1spline/l1spline.h"

typedef struct cli_out cli_out;

typedef struct cli_curve_view {
    const char *label;  /* legend text */
    const char *colour; /* stroke colour */
    int dashed;
    /* Either an l1spline curve or a cubic spline (exactly one set). */
    const l1s_curve *curve;
    const cli_cubic *cubic;
    int comb; /* draw its curvature comb */
} cli_curve_view;

#define CLI_PLOT_MAX_CURVES 4

typedef struct cli_plot {
    const char *title;
    const char *xlabel, *ylabel;
    int equal_axes;  /* same scale on both axes (parametric) */
    size_t n, d;     /* data points, n x d */
    const double *x; /* functional: abscissae (then the drawn point is (x, y[c0])) */
    const double *p;
    int c0, c1; /* the coordinates drawn (functional: c0 only) */
    int zoom_set;
    double zoom[4]; /* x0, x1, y0, y1: drawn exactly, blank space around */
    cli_curve_view curves[CLI_PLOT_MAX_CURVES];
    int ncurves;
    size_t max_vertices; /* per curve polyline */
    size_t max_markers;
    size_t max_teeth;
    /* Further l1spline curves drawn as part of curves[0], in its style
     * (plot --corners/--gaps: the pieces after the first; no comb). */
    const l1s_curve *const *more;
    size_t nmore;
} cli_plot;

/* Writes the picture to out: CLI_OK, or the exit status after a one-line
 * diagnostic. */
int cli_plot_svg(cli_out *out, const cli_plot *pl);

#endif
