/*
 * The fit front end shared by the array API, the curve object and the CLI:
 * validation, duplicate dropping, chordal parameters, closed curves, engine
 * choice.
 */
#ifndef L1S_FIT_H
#define L1S_FIT_H

#include "l1spline/l1spline.h"

/*
 * Fits and returns freshly allocated Hermite data (free both with free()):
 *   *knots: number of distinct knots m (closed: the closing repeat, if any,
 *           is not a knot; drop_duplicates: duplicates removed);
 *   *u_out: m parameters;  *derivs: K+1 blocks of m x d, D^0 = the knots'
 *           points (functional: the y rows), D^j in block j;
 *   *period_end: closed: parameter where the closing segment ends (u_out[0]
 *           + period); open: u_out[m-1].
 * functional != 0: values = y (n x d), params = x (required); the AXES frame
 * is used whatever options->frame says. Else values = points, params = u or
 * NULL for chordal.
 */
l1s_status l1s_fit_hermite(int functional, size_t n, size_t d, const double *values,
                           const double *params, const l1s_options *options,
                           l1s_report *report, size_t *knots, double **u_out,
                           double **derivs, double *period_end);

#endif
