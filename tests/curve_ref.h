/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Test support for the spline object: a deterministic PRNG, random Hermite
 * data, and an independent reference evaluation of a Hermite segment.
 *
 * The reference shares no formula with src/hermite.c: no Bernstein basis, no
 * Taylor-to-Bernstein weights, no de Casteljau. It writes the 2K+2 Hermite
 * conditions on the monomials 1, s, ..., s^{2K+1} of the local variable
 * s = (u - u_i) / du as a confluent Vandermonde system, solves it by Gaussian
 * elimination with partial pivoting in long double, and evaluates the
 * polynomial and its derivatives by Horner's rule.
 */
#ifndef L1S_TEST_CURVE_REF_H
#define L1S_TEST_CURVE_REF_H

#include <stddef.h>
#include <stdint.h>

/* splitmix64 */
typedef struct curve_rng {
    uint64_t s;
} curve_rng;

uint64_t curve_rng_next(curve_rng *r);
/* Uniform in [lo, hi). */
double curve_rng_uniform(curve_rng *r, double lo, double hi);

struct l1s_curve;
/* The fit (order, closed, other options the defaults) of a random walk of
 * n points in R^d from offset + U(-1, 1) by steps U(-1, 1); NULL if it
 * fails. */
struct l1s_curve *curve_walk_fit(curve_rng *r, size_t n, size_t d, int order, int closed,
                                 double offset);

/* Random Hermite data: n knots, du in [du_lo, du_hi], u_0 = u0; D^0 a random
 * walk with steps in [-1, 1] per coordinate from offset; D^j (j >= 1) in
 * [-1, 1], times j! / h^j if balanced (h: the local knot spacing), as a fit
 * of data with features at the knot spacing gives. derivs: (K + 1) blocks of
 * n x d (caller-allocated). */
void curve_random_data(curve_rng *r, size_t n, size_t d, int order, double u0, double du_lo,
                       double du_hi, double offset, int balanced, double *u, double *derivs);

/* The Hermite segment of one coordinate: left[j], right[j] = D^j at the two
 * ends (j = 0..K), du the segment's length. coef receives the 2K+2 monomial
 * coefficients in s. Returns 0 on success, -1 if the system is singular. */
int curve_ref_solve(int order, double du, const long double *left, const long double *right,
                    long double *coef);

/* d^j/du^j of the monomial polynomial at s (Horner on the j-th derivative's
 * coefficients, divided by du^j). */
long double curve_ref_eval(int order, const long double *coef, double du, long double s, int j);

/* Gathers D^0..D^K of knot i, coordinate c, from a (K+1)-block array. */
void curve_ref_gather(int order, size_t n, size_t d, const double *derivs, size_t i, size_t c,
                      long double *out);

/* A polynomial q(u) = sum_k coef[k] ((u - center) / scale)^k of degree deg:
 * its j-th derivative in u at u (Horner, long double). */
long double curve_poly_eval(int deg, const double *coef, double center, double scale, long double u,
                            int j);

/* Hermite data of the polynomial curve whose coordinate c is curve_poly_eval
 * with coefficients coef + c * (deg + 1): derivs (K + 1 blocks of n x d)
 * receives D^0..D^K at the n knots u. */
void curve_poly_data(int deg, const double *coef, double center, double scale, size_t n, size_t d,
                     int order, const double *u, double *derivs);

/* Arc length over [t0, t1] (start <= t0 <= t1 <= end) of the Hermite curve
 * with n knots u, Hermite data derivs (K + 1 blocks of n x d), open or
 * closed (closing segment over [u[n-1], period_end]), by the reference
 * evaluator: each segment's monomial coefficients from curve_ref_solve, the
 * piece split at every zero of every coordinate's derivative (located by
 * sampling and bisection), each part integrated by composite
 * Gauss-Legendre with `panels` panels of 20 points, in long double (the
 * nodes from Newton's method on the Legendre polynomial). No Bernstein
 * form, no Kronrod rule, no adaptivity. */
long double curve_ref_length(int order, size_t n, size_t d, const double *u, const double *derivs,
                             int closed, double period_end, double t0, double t1, int panels);

#endif
