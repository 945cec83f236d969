/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The spline object's representation, shared by curve.c (building,
 * evaluation, curvature) and curve_length.c (arc length, sampling): the
 * struct, locating a parameter, the local variable of a segment, and the
 * worker-team helpers.
 */
#ifndef L1S_CURVE_INTERNAL_H
#define L1S_CURVE_INTERNAL_H

#include <math.h>
#include <stdatomic.h>
#include <stddef.h>

#include "hermite.h"

/* Arc lengths of every segment and their running sums, built on first use
 * (curve_length.c). */
typedef struct l1s_length_table {
    double tol;   /* the relative tolerance the lengths were computed with */
    double *len;  /* nseg segment lengths */
    double *cum;  /* nseg + 1 running sums (compensated), cum[0] = 0 */
    double *part; /* nseg x 3: lengths from a segment's start to its
                     quarters s = 1/4, 1/2, 3/4 */
} l1s_length_table;

struct l1s_curve {
    size_t n;          /* knots */
    size_t d;          /* coordinates */
    size_t nseg;       /* segments: n - 1 open, n closed */
    int order;         /* K */
    int closed;        /* the closing segment runs from knot n-1 to knot 0 */
    int deg;           /* 2K + 1 */
    double *u;         /* n + 1: the knots' parameters, then u[nseg] = end */
    double *inv_du;    /* nseg: 1 / du = inv_du[i] 2^-du_exp[i] */
    int *du_exp;       /* nseg: the exponent q of du = m 2^q, 1 <= m < 2 */
    double *derivs;    /* K + 1 blocks of n x d: D^0..D^K at the knots */
    double *rows;      /* nseg x d rows of deg + 1 doubles (hermite.h) */
    int *row_exp;      /* nseg x d: each row's exponent E */
    size_t *grid;      /* nseg + 1: the segment of start + b * (end - start) / nseg */
    double grid_scale; /* nseg / (end - start) */
    double length_tol; /* relative accuracy of lengths and sampling */
    _Atomic(l1s_length_table *) lengths; /* NULL until first needed */
    l1s_extrapolate extrapolate;         /* open curves outside [start, end] */
};

/* Default relative accuracy of arc lengths. */
#define L1S_LENGTH_TOL_DEFAULT 1e-12

/* Parallel loops start a team only above this many items: below it the
 * team's start-up costs more than the work. */
#define L1S_CURVE_PAR_MIN 16384

/* malloc, or for large arrays memory aligned for transparent huge pages
 * (free with free()). */
void *l1s_curve_alloc(size_t bytes);

/* The worker count for a loop of count items (1 below L1S_CURVE_PAR_MIN):
 * l1s_default_threads(), at most one per L1S_CURVE_PAR_MIN / 4 items, and
 * no more than can be started (threads.h). */
int l1s_curve_team(size_t count);

/* Maps t into [start, end] (closed: [start, end), modulo the period).
 * Returns 0 if t is outside an open curve's domain or not finite. */
int l1s_curve_map_param(const l1s_curve *cv, double t, double *x);

/* The segment of x in [start, end]: the largest i < nseg with u[i] <= x (at
 * a knot the segment to its right, at the end the last segment); hint is
 * tried first, then its successor. */
size_t l1s_curve_find_seg(const l1s_curve *cv, double x, size_t hint);

/* The local variable of x in segment seg, in [0, 1]. */
static inline double l1s_curve_local_s(const l1s_curve *cv, size_t seg, double x)
{
    if (x >= cv->u[seg + 1])
        return 1.0; /* du * (1 / du) need not round to 1 */
    double off = x - cv->u[seg];
    double s;
    if (isfinite(off)) {
        s = l1s_mul_pow2(off, -cv->du_exp[seg]) * cv->inv_du[seg];
    } else {
        /* Only where du itself overflows: both ends are huge, so halving
         * them is exact. */
        s = l1s_mul_pow2(0.5 * x - 0.5 * cv->u[seg], 1 - cv->du_exp[seg]) * cv->inv_du[seg];
    }
    return s > 0.0 ? (s < 1.0 ? s : 1.0) : 0.0;
}

/* The parameter at local variable s of segment seg, within the segment. */
static inline double l1s_curve_param_at(const l1s_curve *cv, size_t seg, double s)
{
    double a = cv->u[seg], b = cv->u[seg + 1];
    /* s du = s m 2^q with du = m 2^q: 1 / inv_du is m up to rounding, so
     * recompute m from the knots. */
    int q;
    double m = l1s_split_diff(a, b, &q);
    double x = a + l1s_mul_pow2(s * m, q);
    if (!isfinite(x))
        x = 2.0 * (0.5 * a + l1s_mul_pow2(s * m, q - 1));
    return x < a ? a : x > b ? b : x;
}

#endif
