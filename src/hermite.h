/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The Hermite segment (docs/method.md, section 6): on [u_i,
 * u_{i+1}] the polynomial of degree N = 2K+1 that matches D^0..D^K at both
 * ends, stored per coordinate as Bernstein (Bezier) control points in the
 * local variable s = (u - u_i) / du in [0, 1].
 *
 * A row holds one coordinate of one segment, N + 1 doubles, and an exponent
 * E (an int beside the row):
 *   row[0] = b_0 (the left point), row[k] = (b_k - b_0) 2^-E for k = 1..N.
 * Derivatives are differences of control points; keeping b_k - b_0 instead
 * of b_k means a large common offset of the points (coordinates around 1e6,
 * say) does not swamp the small differences that carry them. The exponent
 * keeps the differences near 1 whatever the curve's scale: differences of
 * coordinates near 1e308 overflow and the Taylor terms du^j D^j / j! of
 * order 16 at 1e21 overflow or underflow in plain doubles. It is chosen
 * from the data's own exponents, so scaling the data by 2^k leaves the
 * stored differences bit for bit as they were and shifts E by k: every
 * result scales exactly. In the ordinary range the stored values are the
 * plain computation's, times an exact power of two.
 * Pure functions: no allocation, no state.
 */
#ifndef L1S_HERMITE_H
#define L1S_HERMITE_H

#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "l1spline/l1spline.h"

/* Highest degree 2K+1 and row length. */
#define L1S_HERMITE_MAX_DEG (2 * L1S_MAX_ORDER + 1)
#define L1S_HERMITE_MAX_ROW (L1S_HERMITE_MAX_DEG + 1)

/* The exponent of zero: below every finite double's. */
#define L1S_EXP_ZERO (INT_MIN / 4)

/* 2^e for -1022 <= e <= 1023 (a normal double), built from its bits. */
static inline double l1s_pow2(int e)
{
    uint64_t bits = (uint64_t)(e + 1023) << 52;
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* x 2^e, rounded once (exact unless the result overflows or is
 * subnormal). */
static inline double l1s_mul_pow2(double x, int e)
{
    if (e >= -1022 && e <= 1023)
        return x * l1s_pow2(e);
    if (e < L1S_EXP_ZERO / 2)
        return 0.0 * x;
    return scalbn(x, e > 4000 ? 4000 : e < -4000 ? -4000 : e);
}

/* Splits a finite x into m 2^e with 1 <= |m| < 2, exactly; returns m and
 * sets *e. Zero gives 0 and L1S_EXP_ZERO. */
static inline double l1s_split(double x, int *e)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    int field = (int)((bits >> 52) & 0x7ff);
    if (field == 0) {
        if (x == 0.0) {
            *e = L1S_EXP_ZERO;
            return 0.0;
        }
        /* Subnormal: 2^64 x is normal and exact. */
        double y = x * 0x1p64;
        memcpy(&bits, &y, sizeof bits);
        field = (int)((bits >> 52) & 0x7ff);
        *e = field - 1023 - 64;
        return y * l1s_pow2(1023 - field);
    }
    *e = field - 1023;
    /* 2^(1023 - field) is normal except for the top binade (2^-1023). */
    return field == 2046 ? (0.5 * x) * l1s_pow2(-1022) : x * l1s_pow2(1023 - field);
}

/* b - a as m 2^e (1 <= |m| < 2, or 0), the correctly rounded difference
 * even where b - a itself overflows. */
static inline double l1s_split_diff(double a, double b, int *e)
{
    double diff = b - a;
    if (isfinite(diff))
        return l1s_split(diff, e);
    /* Both are huge, so halving them is exact. */
    double m = l1s_split(0.5 * b - 0.5 * a, e);
    *e += 1;
    return m;
}

/* Conversion weights C(j, i) / C(N, i) for 0 <= i <= j <= K, row-major in a
 * (K+1) x (K+1) table: the monomial-to-Bernstein map of the first K+1
 * control points from each end. */
void l1s_hermite_weights(int order, double *w);

/* Inline where it is hot (curve.c builds every row with it): a caller that
 * passes a constant order gets the loops unrolled. */
#if defined(__GNUC__)
#define L1S_HERMITE_INLINE inline __attribute__((always_inline))
#else
#define L1S_HERMITE_INLINE inline
#endif

/* The scaled powers of a segment's length du = m 2^q (1 <= m < 2):
 * fpow[i] = m^i / i!, i = 0..K, so that du^i / i! = fpow[i] 2^(i q). */
static L1S_HERMITE_INLINE void l1s_hermite_powers(int order, double m, double *fpow)
{
    /* The same operations as du^i / i! built up in plain doubles, on the
     * mantissa: the results differ from those by exactly 2^(i q). */
    fpow[0] = 1.0;
    double f = 1.0;
    for (int i = 1; i <= order; i++) {
        f = f * m / (double)i;
        fpow[i] = f;
    }
}

/*
 * One coordinate of one segment: left[j * stride] and right[j * stride] are
 * D^j at the two ends (j = 0..K), du = m 2^q the segment's length (fpow from
 * l1s_hermite_powers of m), w the table of l1s_hermite_weights. Writes the
 * N + 1 doubles of row and returns its exponent E.
 */
static L1S_HERMITE_INLINE int l1s_hermite_row(int order, const double *w, const double *fpow, int q,
                                              const double *left, const double *right,
                                              size_t stride, double *row)
{
    int n = 2 * order + 1, k1 = order + 1;
    /* Two-point Taylor data in s: a_i = du^i D^i / i! at the left end, and
     * c_i = (-du)^i D^i / i! at the right end (in the variable 1 - s), each
     * as a mantissa and an exponent: their plain products may overflow or
     * underflow where the row itself is representable. */
    double am[L1S_MAX_ORDER + 1], cm[L1S_MAX_ORDER + 1];
    int ae[L1S_MAX_ORDER + 1], ce[L1S_MAX_ORDER + 1];
    int je;
    double jm = l1s_split_diff(left[0], right[0], &je);
    int top = je;
    for (int i = 1; i <= order; i++) {
        int el, er;
        double ml = l1s_split(left[(size_t)i * stride], &el);
        double mr = l1s_split(right[(size_t)i * stride], &er);
        am[i] = fpow[i] * ml;
        cm[i] = (i % 2 ? -fpow[i] : fpow[i]) * mr;
        /* fpow[i] * m lies in [2^-45, 2^18): its exponent is e + i q +
         * ilogb, bounded by i q + e + 17 (a cheap, scale-free bound). */
        ae[i] = ml != 0.0 ? el + i * q : L1S_EXP_ZERO;
        ce[i] = mr != 0.0 ? er + i * q : L1S_EXP_ZERO;
        top = ae[i] > top ? ae[i] : top;
        top = ce[i] > top ? ce[i] : top;
    }
    if (top == L1S_EXP_ZERO)
        top = 0; /* a constant row: all differences are zero */
    double jump = l1s_mul_pow2(jm, je - top);
    double a[L1S_MAX_ORDER + 1], c[L1S_MAX_ORDER + 1];
    for (int i = 1; i <= order; i++) {
        a[i] = l1s_mul_pow2(am[i], ae[i] - top);
        c[i] = l1s_mul_pow2(cm[i], ce[i] - top);
    }
    row[0] = left[0];
    row[n] = jump;
    /* b_j = sum_{i <= j} C(j,i)/C(N,i) a_i from each end; the a_0 term is
     * b_0 and drops out of b_j - b_0, the c_0 term is b_N = b_0 + jump. */
    for (int j = 1; j <= order; j++) {
        double sl = 0.0, sr = 0.0;
        for (int i = 1; i <= j; i++) {
            sl += w[j * k1 + i] * a[i];
            sr += w[j * k1 + i] * c[i];
        }
        row[j] = sl;
        row[n - j] = jump + sr;
    }
    return top;
}

/* Evaluation is inline: it is the hot loop of l1s_curve_eval. */

/* The control points relative to b_0 (w[0] = 0), scaled by 2^-E. */
static inline void l1s_hermite_load(int order, const double *row, double *w)
{
    int n = 2 * order + 1;
    w[0] = 0.0;
    for (int k = 1; k <= n; k++)
        w[k] = row[k];
}

/* One de Casteljau level: w[k] = r w[k] + s w[k+1], k < p. The right
 * neighbour rides in a register: written as the plain in-place loop,
 * compilers vectorise it with pairs of loads that straddle the previous
 * level's pair stores, and every such load stalls on store forwarding (three
 * times slower in measurements). */
static inline void l1s_hermite_level(int p, double r, double s, double *w)
{
    double right = w[p];
    for (int k = p - 1; k >= 0; k--) {
        double left = w[k];
        w[k] = r * left + s * right;
        right = left;
    }
}

/*
 * Evaluates one row at s in [0, 1] in the row's scaled units:
 * res[j * res_stride] receives the j-th derivative in s, times scale[j],
 * divided by 2^E, j = 1..nderiv (nderiv <= N); res[0] receives the offset
 * from b_0 divided by 2^E (the position is row[0] + res[0] 2^E). De
 * Casteljau; the j-th derivative is N!/(N-j)! times the j-th forward
 * difference of the j + 1 points left at level N - j.
 */
static inline void l1s_hermite_eval_rs(int order, const double *row, double r, double s, int nderiv,
                                       const double *scale, double *res, size_t res_stride);
static inline void l1s_hermite_eval(int order, const double *row, double s, int nderiv,
                                    const double *scale, double *res, size_t res_stride)
{
    l1s_hermite_eval_rs(order, row, 1.0 - s, s, nderiv, scale, res, res_stride);
}

/*
 * The same at the pair (r, s) in place of (1 - s, s). The polynomial is
 * homogeneous in (r, s): at (r, s) 2^-k, r = 1 - s, the results are the
 * ones at s times 2^-k(N - j) for derivative j (position: 2^-kN), exactly,
 * which keeps the triangle's values near 1 far outside [0, 1]
 * (extrapolation, curve.c). Outside [0, 1] de Casteljau is still the
 * polynomial, without the convex combinations' stability.
 */
static inline void l1s_hermite_eval_rs(int order, const double *row, double r, double s, int nderiv,
                                       const double *scale, double *res, size_t res_stride)
{
    int n = 2 * order + 1;
    double w[L1S_HERMITE_MAX_ROW], q[L1S_HERMITE_MAX_ROW];
    l1s_hermite_load(order, row, w);
    for (int p = n; p >= 1; p--) {
        /* p + 1 points are left: they give the p-th derivative. */
        if (p <= nderiv) {
            memcpy(q, w, (size_t)(p + 1) * sizeof(double));
            for (int l = p; l >= 1; l--) {
                /* q[k] = q[k+1] - q[k], k < l, the same way as a level. */
                double right = q[l];
                for (int k = l - 1; k >= 0; k--) {
                    double left = q[k];
                    q[k] = right - left;
                    right = left;
                }
            }
            res[(size_t)p * res_stride] = q[0] * scale[p];
        }
        l1s_hermite_level(p, r, s, w);
    }
    res[0] = w[0];
}

#endif
