/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The per-window kernel shared by every engine, and one order step over a
 * range of points. A "sequence" is n values in R^d (D^{j-1} at the knots)
 * with parameters u; the kernel computes D^j. Functional data are the
 * L1S_FRAME_AXES case (every column independent).
 */
#ifndef L1S_KERNEL_H
#define L1S_KERNEL_H

#include <stddef.h>

#include "l1spline/l1spline.h"

typedef struct l1s_seq {
    size_t n;         /* distinct knots (closed: without the closing repeat) */
    size_t d;         /* coordinates per value */
    const double *du; /* parameter steps, all > 0: du[i] from knot i to i+1
                         (n - 1 open; closed: n, du[n-1] the closing step).
                         Chords for chordal parameters: a window reads only
                         its own steps, never the accumulated parameters, so
                         D^j at knot i depends only on the points of its
                         window (docs/method.md section 5), wherever a block
                         of the sequence starts. */
    int closed;       /* windows wrap around */
    l1s_frame frame;  /* local frame or raw axes */
    const double *x;  /* with du == NULL: the steps are x[i+1] - x[i] (n - 1
                         open, n closed: x has n + closed entries), computed
                         where they are read, with du's bits (functional
                         fits: the abscissae, so a fit needs no step array) */
} l1s_seq;

/* Doubles of scratch the kernel needs for dimension d (per thread). */
#define L1S_KERNEL_WORK(d) (14 * (size_t)(d))
/* The last d doubles of that work are free for the caller's scratch row. */
#define L1S_KERNEL_SCRATCH(d) (13 * (size_t)(d))

/*
 * One five-point window: du[0..3] > 0 its parameter steps, v[0..4] the five values
 * (each d doubles). Writes the middle derivative to mid (d doubles). If ends
 * is not NULL, ends[0], ends[1], ends[2], ends[3] (each d doubles, or NULL to
 * skip) receive b1, b2, b4, b5 of the same window (used at the sequence's
 * first and last two points). work: L1S_KERNEL_WORK(d) doubles.
 * Pure and thread-safe; the only per-window function every engine calls.
 */
void l1s_kernel_window(size_t d, l1s_frame frame, const double du[4], const double *const v[5],
                       double *mid, double *const ends[4], double *work);

/*
 * A whole short open sequence, m = 2, 3 or 4 points with m - 1 steps du:
 * out[k] (d doubles) receives the derivative at point k. work as above.
 */
void l1s_kernel_short(size_t m, size_t d, l1s_frame frame, const double *du, const double *const *v,
                      double *const *out, double *work);

/*
 * The local frame of one five-point window in R^d (d >= 2) as the order step
 * computes it (docs/method.md section 6): the nb frame vectors in E (nb x d)
 * and the slopes of the window's values along frame vector f in
 * hs[4 f + j], j = 0..3; returns nb. work: 9 d doubles. The batched frame
 * (window_batch.h, l1s_frame5_batch) gives the same bits; the tests compare
 * the two.
 */
int l1s_frame5_window(size_t d, const double du[4], const double *const v[5], double *E, double *hs,
                      double *work);

/* Row i of an open sequence of n >= 5 rows comes from the window that starts
 * at the returned row; *slot is -1 for its middle, else the ends[] slot of
 * l1s_kernel_window (0, 1: b1, b2 of the first window; 2, 3: b4, b5 of the
 * last). n may be SIZE_MAX while the end of a stream is not known. */
static inline size_t l1s_window_of(size_t i, size_t n, int *slot)
{
    if (i < 2) {
        *slot = (int)i;
        return 0;
    }
    if (i + 2 >= n) {
        *slot = (int)(i + 4 - n);
        return n - 5;
    }
    *slot = -1;
    return i - 2;
}

/*
 * One order step for the points lo <= i < hi: out (n x d) row i receives the
 * derivative at knot i of the sequence in (n x d). Rows outside [lo, hi) are
 * not touched. Requires n >= 2 (closed: n >= 2 distinct knots).
 * Deterministic: row i depends only on in's rows i-2..i+2 (wrapped if
 * closed), never on lo or hi.
 */
void l1s_order_step(const l1s_seq *s, const double *in, double *out, size_t lo, size_t hi,
                    double *work);

/* |b - a| for two points of R^d: the chordal parameter step. Every engine
 * and the stream use this one function, so parameters agree to the bit. */
double l1s_chord(const double *a, const double *b, size_t d);

/* The parameter step from a to b under param (l1s_param): the chord, its
 * square root, or 1. The one definition for the fit, the stream and the
 * block fit, so they agree to the bit. */
double l1s_param_step(const double *a, const double *b, size_t d, int param);

#endif
