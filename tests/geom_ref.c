/* SPDX-License-Identifier: BSD-3-Clause */
#include "geom_ref.h"

#include <math.h>
#include <stdlib.h>

/* Node i of the m-point rule on [-1, 1] and its weight: Newton on P_m. */
static void gauss_node(int m, int i, long double *x, long double *w)
{
    const long double pi = 3.141592653589793238462643383279502884L;
    long double z = cosl(pi * (i + 0.75L) / (m + 0.5L)), dp = 1.0L;
    for (int it = 0; it < 100; it++) {
        long double p0 = 1.0L, p1 = z;
        for (int k = 2; k <= m; k++) {
            long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
            p0 = p1;
            p1 = p2;
        }
        dp = m * (z * p1 - p0) / (z * z - 1.0L);
        long double dz = p1 / dp;
        z -= dz;
        if (fabsl(dz) < 1e-19L)
            break;
    }
    *x = z;
    *w = 2.0L / ((1.0L - z * z) * dp * dp);
}

void geom_gauss_rule_ld(int m, long double *x, long double *w)
{
    for (int i = 0; i < m; i++)
        gauss_node(m, i, &x[i], &w[i]);
}

void geom_gauss_rule(int m, double *x, double *w)
{
    for (int i = 0; i < m; i++) {
        long double z, wz;
        gauss_node(m, i, &z, &wz);
        x[i] = (double)(0.5L * (1.0L - z));
        w[i] = (double)(0.5L * wz);
    }
}

void geom_deboor(int p, size_t nknots, const double *knots, size_t d, const double *ctrl, double t,
                 double *out)
{
    size_t nctrl = nknots - (size_t)p - 1;
    /* The span: knots[span] <= t < knots[span + 1], the last nonempty one at
     * the end. */
    size_t span = (size_t)p;
    while (span + 1 < nctrl && knots[span + 1] <= t)
        span++;
    long double nb[40] = {0};
    nb[0] = 1.0L; /* N_{span,0} */
    /* nb[j] = N_{span - deg + j, deg} for the growing degree. */
    for (int deg = 1; deg <= p; deg++) {
        long double next[40] = {0};
        for (int j = 0; j <= deg; j++) {
            size_t i = span - (size_t)deg + (size_t)j;
            long double v = 0.0L;
            if (j >= 1) { /* N_{i,deg-1} = nb[j-1] */
                long double den = (long double)knots[i + (size_t)deg] - knots[i];
                if (den != 0.0L)
                    v += ((long double)t - knots[i]) / den * nb[j - 1];
            }
            if (j < deg) { /* N_{i+1,deg-1} = nb[j] */
                long double den = (long double)knots[i + (size_t)deg + 1] - knots[i + 1];
                if (den != 0.0L)
                    v += ((long double)knots[i + (size_t)deg + 1] - t) / den * nb[j];
            }
            next[j] = v;
        }
        for (int j = 0; j <= deg; j++)
            nb[j] = next[j];
    }
    for (size_t c = 0; c < d; c++) {
        long double s = 0.0L;
        for (int j = 0; j <= p; j++)
            s += nb[j] * ctrl[(span - (size_t)p + (size_t)j) * d + c];
        out[c] = (double)s;
    }
}

void geom_bezier_eval(int p, size_t d, const double *ctrl, double s, double *out)
{
    for (size_t c = 0; c < d; c++) {
        long double sum = 0.0L, binom = 1.0L;
        for (int k = 0; k <= p; k++) {
            sum += binom * powl(s, k) * powl(1.0L - s, p - k) * ctrl[(size_t)k * d + c];
            binom = binom * (p - k) / (k + 1);
        }
        out[c] = (double)sum;
    }
}

double geom_max_abs(size_t count, const double *x)
{
    double m = 0.0;
    for (size_t k = 0; k < count; k++)
        m = fabs(x[k]) > m ? fabs(x[k]) : m;
    return m;
}
