/* SPDX-License-Identifier: BSD-3-Clause */
/* Test support for the spline object (see curve_ref.h). */
#include "curve_ref.h"
#include "geom_ref.h"
#include "l1spline/l1spline.h"

#include <math.h>
#include <stdlib.h>

uint64_t curve_rng_next(curve_rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double curve_rng_uniform(curve_rng *r, double lo, double hi)
{
    double x = (double)(curve_rng_next(r) >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * x;
}

void curve_random_data(curve_rng *r, size_t n, size_t d, int order, double u0, double du_lo,
                       double du_hi, double offset, int balanced, double *u, double *derivs)
{
    u[0] = u0;
    for (size_t i = 1; i < n; i++)
        u[i] = u[i - 1] + curve_rng_uniform(r, du_lo, du_hi);
    for (size_t c = 0; c < d; c++)
        derivs[c] = offset + curve_rng_uniform(r, -1, 1);
    for (size_t i = 1; i < n; i++)
        for (size_t c = 0; c < d; c++)
            derivs[i * d + c] = derivs[(i - 1) * d + c] + curve_rng_uniform(r, -1, 1);
    for (size_t i = 0; i < n; i++) {
        /* Balanced: D^j ~ j! / h^j, h the mean spacing around knot i, so the
         * Taylor coefficients h^j D^j / j! are all of order 1. */
        double h = i == 0       ? u[1] - u[0]
                   : i + 1 == n ? u[i] - u[i - 1]
                                : 0.5 * (u[i + 1] - u[i - 1]);
        double f = 1.0;
        for (int j = 1; j <= order; j++) {
            f = balanced ? f * (double)j / h : 1.0;
            for (size_t c = 0; c < d; c++)
                derivs[(size_t)j * n * d + i * d + c] = f * curve_rng_uniform(r, -1, 1);
        }
    }
}

#define REF_MAX 34

static long double falling(int k, int j)
{
    long double f = 1;
    for (int i = 0; i < j; i++)
        f *= (long double)(k - i);
    return f;
}

int curve_ref_solve(int order, double du, const long double *left, const long double *right,
                    long double *coef)
{
    int m = 2 * order + 2;
    long double a[REF_MAX][REF_MAX + 1];
    /* Rows 0..K: p^(j)(0) = du^j D^j_left; rows K+1..2K+1: p^(j)(1) = du^j
     * D^j_right. The j-th derivative of s^k is k!/(k-j)! s^{k-j}. */
    for (int j = 0; j <= order; j++) {
        long double scale = powl((long double)du, (long double)j);
        for (int k = 0; k < m; k++) {
            a[j][k] = k == j ? falling(k, j) : 0.0L;
            a[order + 1 + j][k] = k >= j ? falling(k, j) : 0.0L;
        }
        a[j][m] = scale * left[j];
        a[order + 1 + j][m] = scale * right[j];
    }
    for (int col = 0; col < m; col++) {
        int piv = col;
        for (int r = col + 1; r < m; r++)
            if (fabsl(a[r][col]) > fabsl(a[piv][col]))
                piv = r;
        if (a[piv][col] == 0.0L)
            return -1;
        if (piv != col)
            for (int k = 0; k <= m; k++) {
                long double t = a[col][k];
                a[col][k] = a[piv][k];
                a[piv][k] = t;
            }
        for (int r = col + 1; r < m; r++) {
            long double f = a[r][col] / a[col][col];
            for (int k = col; k <= m; k++)
                a[r][k] -= f * a[col][k];
        }
    }
    for (int r = m - 1; r >= 0; r--) {
        long double s = a[r][m];
        for (int k = r + 1; k < m; k++)
            s -= a[r][k] * coef[k];
        coef[r] = s / a[r][r];
    }
    return 0;
}

long double curve_ref_eval(int order, const long double *coef, double du, long double s, int j)
{
    int deg = 2 * order + 1;
    if (j > deg)
        return 0.0L;
    long double acc = 0.0L;
    for (int k = deg; k >= j; k--)
        acc = acc * s + coef[k] * falling(k, j);
    return acc / powl((long double)du, (long double)j);
}

void curve_ref_gather(int order, size_t n, size_t d, const double *derivs, size_t i, size_t c,
                      long double *out)
{
    for (int j = 0; j <= order; j++)
        out[j] = derivs[(size_t)j * n * d + i * d + c];
}

long double curve_poly_eval(int deg, const double *coef, double center, double scale, long double u,
                            int j)
{
    if (j > deg)
        return 0.0L;
    long double x = (u - (long double)center) / (long double)scale, acc = 0.0L;
    for (int k = deg; k >= j; k--)
        acc = acc * x + (long double)coef[k] * falling(k, j);
    return acc / powl((long double)scale, (long double)j);
}

void curve_poly_data(int deg, const double *coef, double center, double scale, size_t n, size_t d,
                     int order, const double *u, double *derivs)
{
    for (int j = 0; j <= order; j++)
        for (size_t i = 0; i < n; i++)
            for (size_t c = 0; c < d; c++)
                derivs[(size_t)j * n * d + i * d + c] = (double)curve_poly_eval(
                    deg, coef + c * (size_t)(deg + 1), center, scale, u[i], j);
}

l1s_curve *curve_walk_fit(curve_rng *r, size_t n, size_t d, int order, int closed, double offset)
{
    double *pts = malloc((n * d > 0 ? n * d : 1) * sizeof(double));
    if (!pts)
        return NULL;
    for (size_t c = 0; c < d; c++)
        pts[c] = offset + curve_rng_uniform(r, -1, 1);
    for (size_t i = 1; i < n; i++)
        for (size_t c = 0; c < d; c++)
            pts[i * d + c] = pts[(i - 1) * d + c] + curve_rng_uniform(r, -1, 1);
    l1s_options o;
    l1s_options_init(&o);
    o.order = order;
    o.closed = closed;
    l1s_curve *cv = NULL;
    if (l1s_curve_fit(&cv, n, d, pts, NULL, &o, NULL) != L1S_OK)
        cv = NULL;
    free(pts);
    return cv;
}

#define REF_GL 20
#define REF_SAMPLES 512

/* |dp/ds| of one segment (coef: d x (2K + 2) monomial coefficients). */
static long double ref_speed(int order, size_t d, const long double *coef, long double s)
{
    long double sum = 0.0L;
    for (size_t c = 0; c < d; c++) {
        long double v = curve_ref_eval(order, coef + c * (size_t)(2 * order + 2), 1.0, s, 1);
        sum += v * v;
    }
    return sqrtl(sum);
}

/* Zeros in (a, b) of d/ds of coordinate c, by sign changes on a grid. */
static int ref_zeros(int order, const long double *coef, long double a, long double b,
                     long double *z, int cap)
{
    int nz = 0;
    long double prev_s = a, prev = curve_ref_eval(order, coef, 1.0, a, 1);
    for (int k = 1; k <= REF_SAMPLES && nz < cap; k++) {
        long double s = a + (b - a) * k / REF_SAMPLES;
        long double v = curve_ref_eval(order, coef, 1.0, s, 1);
        if ((prev < 0.0L && v > 0.0L) || (prev > 0.0L && v < 0.0L)) {
            long double lo = prev_s, hi = s, flo = prev;
            for (int it = 0; it < 200 && hi - lo > 0.0L; it++) {
                long double mid = 0.5L * (lo + hi);
                if (!(mid > lo && mid < hi))
                    break;
                long double fm = curve_ref_eval(order, coef, 1.0, mid, 1);
                if ((fm < 0.0L) == (flo < 0.0L)) {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            z[nz++] = 0.5L * (lo + hi);
        }
        prev = v;
        prev_s = s;
    }
    return nz;
}

static int cmp_ld(const void *x, const void *y)
{
    long double a = *(const long double *)x, b = *(const long double *)y;
    return (a > b) - (a < b);
}

long double curve_ref_length(int order, size_t n, size_t d, const double *u, const double *derivs,
                             int closed, double period_end, double t0, double t1, int panels)
{
    long double gx[REF_GL], gw[REF_GL];
    geom_gauss_rule_ld(REF_GL, gx, gw);
    size_t nseg = closed ? n : n - 1, k2 = (size_t)(2 * order + 2);
    long double *coef = malloc(d * k2 * sizeof(long double));
    long double total = 0.0L;
    if (!coef)
        return NAN;
    for (size_t i = 0; i < nseg; i++) {
        double ua = u[i], ub = i + 1 < n ? u[i + 1] : period_end;
        if (ub <= t0 || ua >= t1)
            continue;
        size_t j = i + 1 < n ? i + 1 : 0;
        double du = ub - ua;
        for (size_t c = 0; c < d; c++) {
            long double left[REF_MAX], right[REF_MAX];
            curve_ref_gather(order, n, d, derivs, i, c, left);
            curve_ref_gather(order, n, d, derivs, j, c, right);
            if (curve_ref_solve(order, du, left, right, coef + c * k2) != 0) {
                free(coef);
                return NAN;
            }
        }
        long double sa = t0 > ua ? ((long double)t0 - ua) / du : 0.0L;
        long double sb = t1 < ub ? ((long double)t1 - ua) / du : 1.0L;
        long double cut[2 + 64 * 8];
        int nc = 0;
        cut[nc++] = sa;
        for (size_t c = 0; c < d && c < 8; c++)
            nc += ref_zeros(order, coef + c * k2, sa, sb, cut + nc, 64);
        cut[nc++] = sb;
        qsort(cut, (size_t)nc, sizeof cut[0], cmp_ld);
        for (int q = 0; q + 1 < nc; q++) {
            long double a = cut[q], b = cut[q + 1], h = (b - a) / panels;
            for (int p = 0; p < panels; p++) {
                long double pa = a + h * p, mid = pa + 0.5L * h, sum = 0.0L;
                for (int g = 0; g < REF_GL; g++)
                    sum += gw[g] * ref_speed(order, d, coef, mid + 0.5L * h * gx[g]);
                total += 0.5L * h * sum;
            }
        }
    }
    free(coef);
    return total;
}
