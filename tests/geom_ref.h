/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Independent references for the queries and export of the spline object:
 * Gauss-Legendre quadrature, B-spline evaluation by the Cox-de Boor
 * recursion of the basis functions, and Bezier evaluation in the explicit
 * power form of the Bernstein basis. None uses the library's formulas
 * (no de Casteljau, no blossoms).
 */
#ifndef L1S_TEST_GEOM_REF_H
#define L1S_TEST_GEOM_REF_H

#include <stddef.h>

/* Nodes x and weights w of the m-point Gauss-Legendre rule on [0, 1]. */
void geom_gauss_rule(int m, double *x, double *w);
/* The same on [-1, 1], in long double. */
void geom_gauss_rule_ld(int m, long double *x, long double *w);

/* The B-spline of degree p with knots (nknots) and control points ctrl
 * (nctrl x d) at t in [knots[p], knots[nknots - p - 1]]: the sum of the
 * basis functions N_{i,p}(t) (Cox-de Boor recursion, long double) times the
 * control points. out: d values. */
void geom_deboor(int p, size_t nknots, const double *knots, size_t d, const double *ctrl, double t,
                 double *out);

/* sum_k C(p,k) s^k (1-s)^(p-k) ctrl[k*d + c], in long double powers. */
void geom_bezier_eval(int p, size_t d, const double *ctrl, double s, double *out);

/* Largest |x| over count values. */
double geom_max_abs(size_t count, const double *x);

#endif
