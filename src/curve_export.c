/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Export of the spline object: the Bezier control points of a segment and
 * the whole curve as a clamped B-spline of degree 2K+1 whose interior knots
 * have multiplicity K+1 (docs/method.md, section 6: the Hermite segments
 * join with K continuous derivatives, which is exactly that spline space).
 *
 * B-spline control points by blossoming: the control point of the knots
 * (u_{i-1}^a, u_i^{K+1}, u_{i+1}^b), a + b = K, is the polar form of either
 * segment next to u_i at those arguments: of the right segment, a de
 * Casteljau levels at its variable's value x = -du_{i-1} / du_i of
 * u_{i-1}, or of the left one, b levels at 1 + du_i / du_{i-1}. Outside
 * [0, 1] a level's weights sum to |1 - x| + |x| in magnitude, so rounding
 * grows as that to the power of the levels; each control point is taken
 * from the side where that growth is the smaller (computed by products, so
 * the choice is the same on every machine). With equal lengths that is at
 * most 3^(K/2) rather than 3^(K-1) for one fixed side (at K = 16, errors of
 * 1e-15 of the curve's size instead of 1e-11). No error carries from one
 * knot to the next, as it would in a chain of knot removals from the
 * Bezier form.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "curve_internal.h"

/* Position b_0 + w 2^E, also where the offset alone overflows. */
static double position(double b0, double w, int e)
{
    double p = b0 + l1s_mul_pow2(w, e);
    if (!isfinite(p))
        p = l1s_mul_pow2(l1s_mul_pow2(b0, -e) + w, e);
    return p;
}

static size_t right_knot(const l1s_curve *cv, size_t seg)
{
    return seg + 1 == cv->n ? 0 : seg + 1;
}

/* Control point k of segment seg, coordinate c. */
static double bezier_point(const l1s_curve *cv, size_t seg, size_t c, int k)
{
    size_t d = cv->d;
    if (k == 0)
        return cv->derivs[seg * d + c];
    if (k == cv->deg)
        return cv->derivs[right_knot(cv, seg) * d + c];
    const double *row = cv->rows + (seg * d + c) * (size_t)(cv->deg + 1);
    return position(row[0], row[k], cv->row_exp[seg * d + c]);
}

l1s_status l1s_curve_bezier(const l1s_curve *curve, size_t seg, double *ctrl)
{
    if (!curve || !ctrl)
        return L1S_ERR_NULL;
    if (seg >= curve->nseg)
        return L1S_ERR_ARG;
    size_t d = curve->d;
    for (int k = 0; k <= curve->deg; k++)
        for (size_t c = 0; c < d; c++)
            ctrl[(size_t)k * d + c] = bezier_point(curve, seg, c, k);
    return L1S_OK;
}

/* The polar form of segment seg at (x^count, and 0s and 1s that select the
 * Bezier points first..first+count): the de Casteljau combination of those
 * points at x, on the scaled differences. */
static double blossom(const l1s_curve *cv, size_t seg, size_t c, int first, int count, double x)
{
    size_t d = cv->d;
    const double *row = cv->rows + (seg * d + c) * (size_t)(cv->deg + 1);
    double w[L1S_HERMITE_MAX_ROW] = {0.0};
    for (int m = 0; m <= count; m++) {
        int k = first + m;
        w[m] = k == 0 ? 0.0 : row[k];
    }
    for (int level = count; level >= 1; level--)
        l1s_hermite_level(level, 1.0 - x, x, w);
    return position(row[0], w[0], cv->row_exp[seg * d + c]);
}

l1s_status l1s_curve_bspline(const l1s_curve *curve, double *knots, size_t *nknots, double *ctrl,
                             size_t *nctrl)
{
    if (!curve || !nknots || !nctrl)
        return L1S_ERR_NULL;
    size_t nseg = curve->nseg, d = curve->d, k1 = (size_t)curve->order + 1;
    size_t p1 = 2 * k1; /* degree + 1 */
    if (nseg + 1 > SIZE_MAX / k1 || (nseg + 1) * k1 > SIZE_MAX / d / sizeof(double))
        return L1S_ERR_OVERFLOW;
    *nknots = 2 * p1 + (nseg - 1) * k1;
    *nctrl = (nseg + 1) * k1;
    if (!knots && !ctrl)
        return L1S_OK;
    if (!knots || !ctrl)
        return L1S_ERR_NULL;
    size_t o = 0;
    for (size_t r = 0; r < p1; r++)
        knots[o++] = curve->u[0];
    for (size_t i = 1; i < nseg; i++)
        for (size_t r = 0; r < k1; r++)
            knots[o++] = curve->u[i];
    for (size_t r = 0; r < p1; r++)
        knots[o++] = curve->u[nseg];
    int K = curve->order;
    for (size_t i = 0; i <= nseg; i++) {
        /* Knot i's K+1 control points: knots (u_{i-1}^a, u_i^{K+1},
         * u_{i+1}^b), a = K - r, b = r. */
        double lambda = 0.0, mu = 0.0;
        /* Growth of rounding per level on each side (see the top). */
        double grow_right = 1.0, grow_left = 1.0;
        if (i > 0 && i < nseg) {
            int ql, qr;
            double ml = l1s_split_diff(curve->u[i - 1], curve->u[i], &ql);
            double mr = l1s_split_diff(curve->u[i], curve->u[i + 1], &qr);
            /* The left knot in the right segment's variable (< 0), and the
             * right knot in the left segment's (> 1). */
            lambda = -l1s_mul_pow2(ml / mr, ql - qr);
            mu = 1.0 + l1s_mul_pow2(mr / ml, qr - ql);
            grow_right = 1.0 - 2.0 * lambda;
            grow_left = 2.0 * mu - 1.0;
        }
        for (int r = 0; r <= K; r++) {
            int a = K - r, b = r;
            /* grow_right^a against grow_left^b (inf: never chosen). */
            double gr = 1.0, gl = 1.0;
            for (int k = 0; k < a; k++)
                gr *= grow_right;
            for (int k = 0; k < b; k++)
                gl *= grow_left;
            int right_nearer = gr <= gl;
            double *dst = ctrl + (i * k1 + (size_t)r) * d;
            for (size_t c = 0; c < d; c++) {
                double v;
                if (i == 0)
                    v = bezier_point(curve, 0, c, r);
                else if (i == nseg)
                    v = bezier_point(curve, nseg - 1, c, K + 1 + r);
                else if (b == 0)
                    v = bezier_point(curve, i - 1, c, K + 1);
                else if (a == 0)
                    v = bezier_point(curve, i, c, K);
                else if (right_nearer)
                    v = blossom(curve, i, c, b, a, lambda);
                else
                    v = blossom(curve, i - 1, c, K + 1, b, mu);
                dst[c] = v;
            }
        }
    }
    return L1S_OK;
}
