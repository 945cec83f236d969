/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The fit front end shared by the array API, the curve object and the CLI:
 * validation, duplicate dropping, chordal parameters, closed curves, engine
 * choice.
 */
#ifndef L1S_FIT_H
#define L1S_FIT_H

#include "l1spline/l1spline.h"
#include "report.h"

/* Exact equality of two points of R^d (duplicates, closing repeats). */
int l1s_points_equal(const double *a, const double *b, size_t d);

/* Hermite data of a fit: D^0..D^K at the knots. */
typedef struct l1s_hermite_data {
    size_t knots;      /* distinct knots m (closed: without the closing
                          repeat; drop_duplicates: duplicates removed) */
    int order;         /* K, as the fit used it */
    int closed;        /* 0 or 1, as the fit used it */
    double *u;         /* m parameters (malloc'ed) */
    double *derivs;    /* K+1 blocks of m x d, D^0 = the knots' points
                          (functional: the y rows); malloc'ed */
    double period_end; /* closed: u[0] + period; open: u[m-1] */
} l1s_hermite_data;

/*
 * Fits and returns freshly allocated Hermite data in *out (the caller frees
 * out->u and out->derivs with free()). Both come from alloc (memory that
 * free() releases), out->u with room for knots + 1 values, out->derivs
 * written first by the team and the engine.
 * functional != 0: values = y (n x d), params = x (required), and the AXES
 * frame is used whatever options->frame says. Else values = points, params
 * = u or NULL for chordal. method: NULL for the local method, else the
 * caller's (l1s_method_fn).
 */
l1s_status l1s_fit_hermite(int functional, size_t n, size_t d, const double *values,
                           const double *params, const l1s_options *options, l1s_method_fn method,
                           void *ctx, l1s_report *report, void *(*alloc)(size_t),
                           l1s_hermite_data *out);

#endif
