/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Integrals of the spline object: l1s_curve_integral against exact
 * antiderivatives of polynomial curves (which the Hermite segments
 * reproduce) and of linear data (which the local method reproduces), and
 * against composite Gauss-Legendre quadrature of l1s_curve_eval on fitted
 * open and closed curves; l1s_curve_antiderivative by its derivative and its
 * values; l1s_curve_area against Gauss-Legendre quadrature of
 * (x y' - y x') / 2, the shoelace formula of a dense sample and the circle.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "curve_ref.h"
#include "geom_ref.h"
#include "l1spline/l1spline.h"

#define PI 3.14159265358979323846
#define GL_POINTS 20

static double gl_x[GL_POINTS], gl_w[GL_POINTS];

static int setup(void **state)
{
    (void)state;
    geom_gauss_rule(GL_POINTS, gl_x, gl_w);
    return 0;
}

static double *xmalloc(size_t count)
{
    double *p = malloc((count ? count : 1) * sizeof(double));
    assert_non_null(p);
    return p;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Gauss-Legendre over [t0, t1] (t0 <= t1), split at every knot and its
 * periodic images: the integrand is a polynomial between them. */
static void reference_integral(const l1s_curve *cv, double t0, double t1, double *out)
{
    size_t n = l1s_curve_knots(cv), d = l1s_curve_dim(cv);
    const double *u = l1s_curve_params(cv);
    double start = l1s_curve_start(cv), period = l1s_curve_end(cv) - start;
    size_t cap = 64 + 8 * n, nb = 0;
    double *br = xmalloc(cap);
    br[nb++] = t0;
    br[nb++] = t1;
    long kmin = l1s_curve_closed(cv) ? (long)floor((t0 - start) / period) - 1 : 0;
    long kmax = l1s_curve_closed(cv) ? (long)floor((t1 - start) / period) + 1 : 0;
    for (long k = kmin; k <= kmax; k++)
        for (size_t i = 0; i < n; i++) {
            double b = u[i] + (double)k * period;
            if (b > t0 && b < t1) {
                assert_true(nb < cap);
                br[nb++] = b;
            }
        }
    qsort(br, nb, sizeof *br, cmp_double);
    double val[3];
    long double acc[3] = {0, 0, 0};
    for (size_t j = 0; j + 1 < nb; j++) {
        double a = br[j], b = br[j + 1];
        for (int g = 0; g < GL_POINTS; g++) {
            double t = a + (b - a) * gl_x[g];
            assert_int_equal(l1s_curve_eval(cv, 1, &t, 0, val, NULL), L1S_OK);
            for (size_t c = 0; c < d; c++)
                acc[c] += (long double)(b - a) * gl_w[g] * val[c];
        }
    }
    for (size_t c = 0; c < d; c++)
        out[c] = (double)acc[c];
    free(br);
}

static l1s_curve *fitted_curve(curve_rng *r, size_t n, size_t d, int order, int closed,
                               double offset)
{
    l1s_curve *cv = curve_walk_fit(r, n, d, order, closed, offset);
    assert_non_null(cv);
    return cv;
}

/* Polynomial curves of degree 2K+1: the exact antiderivative of the
 * monomial form, in long double. */
static void test_polynomial_exact(void **state)
{
    (void)state;
    curve_rng r = {11};
    for (int K = 1; K <= 5; K++) {
        int deg = 2 * K + 1;
        size_t n = 9, d = 2;
        double u[9], coef[2 * 12], center = 1.5, scale = 2.0;
        u[0] = -1.0;
        for (size_t i = 1; i < n; i++)
            u[i] = u[i - 1] + curve_rng_uniform(&r, 0.2, 1.0);
        for (int k = 0; k < 2 * (deg + 1); k++)
            coef[k] = curve_rng_uniform(&r, -1, 1);
        double *der = xmalloc((size_t)(K + 1) * n * d);
        curve_poly_data(deg, coef, center, scale, n, d, K, u, der);
        l1s_curve *cv = NULL;
        assert_int_equal(l1s_curve_from_derivs(&cv, n, d, K, 0, u, 0.0, der), L1S_OK);
        for (int trial = 0; trial < 20; trial++) {
            double t0 = curve_rng_uniform(&r, u[0], u[n - 1]);
            double t1 = trial == 0 ? u[n - 1] : curve_rng_uniform(&r, u[0], u[n - 1]);
            if (trial == 1)
                t0 = u[0];
            double got[2];
            assert_int_equal(l1s_curve_integral(cv, t0, t1, got), L1S_OK);
            for (size_t c = 0; c < d; c++) {
                long double exact = 0;
                for (int k = 0; k <= deg; k++) {
                    long double a = coef[c * (size_t)(deg + 1) + (size_t)k];
                    long double x1 = ((long double)t1 - center) / scale;
                    long double x0 = ((long double)t0 - center) / scale;
                    exact += a * scale / (k + 1) * (powl(x1, k + 1) - powl(x0, k + 1));
                }
                if (!(fabs(got[c] - (double)exact) <= 1e-13 * (1.0 + fabs((double)exact))))
                    fail_msg("K=%d [%g, %g]: %.17g vs %.17Lg", K, t0, t1, got[c], exact);
            }
        }
        l1s_curve_free(cv);
        free(der);
    }
}

/* Linear functional data y = 3x - 2 (the local method reproduces it): the
 * integral is x^2 (3/2) - 2x between the ends. */
static void test_linear_fit(void **state)
{
    (void)state;
    curve_rng r = {5};
    size_t n = 50;
    double *x = xmalloc(n), *y = xmalloc(n);
    x[0] = 0.0;
    for (size_t i = 1; i < n; i++)
        x[i] = x[i - 1] + curve_rng_uniform(&r, 0.1, 2.0);
    for (size_t i = 0; i < n; i++)
        y[i] = 3.0 * x[i] - 2.0;
    for (int K = 1; K <= 3; K++) {
        l1s_options o;
        l1s_options_init(&o);
        o.order = K;
        l1s_curve *cv = NULL;
        assert_int_equal(l1s_curve_fit_functional(&cv, n, 1, x, y, &o, NULL), L1S_OK);
        for (int trial = 0; trial < 10; trial++) {
            double a = curve_rng_uniform(&r, x[0], x[n - 1]);
            double b = curve_rng_uniform(&r, x[0], x[n - 1]), got;
            assert_int_equal(l1s_curve_integral(cv, a, b, &got), L1S_OK);
            double exact = 1.5 * (b * b - a * a) - 2.0 * (b - a);
            assert_true(fabs(got - exact) <= 1e-12 * (1.0 + fabs(exact)));
        }
        l1s_curve_free(cv);
    }
    free(x);
    free(y);
}

static void test_against_quadrature(void **state)
{
    (void)state;
    curve_rng r = {99};
    for (int K = 1; K <= 4; K++)
        for (int closed = 0; closed <= 1; closed++)
            for (size_t d = 1; d <= 3; d++) {
                l1s_curve *cv = fitted_curve(&r, 60, d, K, closed, 100.0);
                double start = l1s_curve_start(cv), end = l1s_curve_end(cv);
                double period = end - start;
                for (int trial = 0; trial < 12; trial++) {
                    double t0, t1;
                    if (closed && trial >= 6) {
                        /* Whole periods and a wrap. */
                        t0 = start + curve_rng_uniform(&r, -1.3, 0.5) * period;
                        t1 = t0 + curve_rng_uniform(&r, 0.1, 2.7) * period;
                    } else {
                        t0 = curve_rng_uniform(&r, start, end);
                        t1 = trial % 3 == 0 ? t0 + 1e-3 * (end - t0)
                                            : curve_rng_uniform(&r, start, end);
                    }
                    double got[3], ref[3], back[3];
                    assert_int_equal(l1s_curve_integral(cv, t0, t1, got), L1S_OK);
                    assert_int_equal(l1s_curve_integral(cv, t1, t0, back), L1S_OK);
                    reference_integral(cv, t0 <= t1 ? t0 : t1, t0 <= t1 ? t1 : t0, ref);
                    double sign = t0 <= t1 ? 1.0 : -1.0;
                    for (size_t c = 0; c < d; c++) {
                        /* Relative to the integral of |y| ~ 100 |t1 - t0|. */
                        double tol = 1e-12 * 200.0 * (fabs(t1 - t0) + period * 1e-3);
                        if (!(fabs(got[c] - sign * ref[c]) <= tol))
                            fail_msg("K=%d d=%zu closed=%d [%.17g, %.17g]: %.17g vs %.17g", K, d,
                                     closed, t0, t1, got[c], sign * ref[c]);
                        assert_true(fabs(got[c] + back[c]) <= tol);
                    }
                }
                l1s_curve_free(cv);
            }
}

static void test_domain_and_errors(void **state)
{
    (void)state;
    curve_rng r = {3};
    l1s_curve *cv = fitted_curve(&r, 10, 2, 2, 0, 0.0);
    double out[2], end = l1s_curve_end(cv);
    assert_int_equal(l1s_curve_integral(cv, 0.0, end * 1.01, out), L1S_ERR_DOMAIN);
    assert_int_equal(l1s_curve_integral(cv, -0.1, end, out), L1S_ERR_DOMAIN);
    assert_int_equal(l1s_curve_integral(cv, 0.0, NAN, out), L1S_ERR_NOT_FINITE);
    assert_int_equal(l1s_curve_integral(cv, 0.0, end, NULL), L1S_ERR_NULL);
    assert_int_equal(l1s_curve_integral(cv, 0.3, 0.3, out), L1S_OK);
    assert_true(out[0] == 0.0 && out[1] == 0.0);
    double area;
    assert_int_equal(l1s_curve_area(cv, &area), L1S_ERR_STATE);
    l1s_curve_free(cv);
    cv = fitted_curve(&r, 10, 3, 2, 1, 0.0);
    assert_int_equal(l1s_curve_area(cv, &area), L1S_ERR_DIM);
    l1s_curve_free(cv);
    assert_int_equal(l1s_curve_area(NULL, &area), L1S_ERR_NULL);
    /* K = 16 has no room for the antiderivative's order. */
    double u[2] = {0, 1}, der[17 * 2] = {0};
    assert_int_equal(l1s_curve_from_derivs(&cv, 2, 1, 16, 0, u, 0.0, der), L1S_OK);
    l1s_curve *anti = (l1s_curve *)&area;
    assert_int_equal(l1s_curve_antiderivative(cv, &anti), L1S_ERR_ORDER);
    assert_null(anti);
    l1s_curve_free(cv);
}

/* Integrals and areas beyond the range of double are L1S_ERR_NOT_FINITE:
 * the compensated sum of overflowed segments was NaN, returned as OK. */
static void test_overflow(void **state)
{
    (void)state;
    /* A segment of length 1e300 at height 1e300 (C^1, slopes 0): its
     * integral is 1e600. */
    double u[2] = {0, 1e300}, der[2 * 2 * 2] = {1e300, 1e300, 1e300, -1e300, 0, 0, 0, 0};
    l1s_curve *cv;
    assert_int_equal(l1s_curve_from_derivs(&cv, 2, 2, 1, 0, u, 0.0, der), L1S_OK);
    double out[2];
    assert_int_equal(l1s_curve_integral(cv, 0.0, 1e300, out), L1S_ERR_NOT_FINITE);
    /* A part that stays in range is fine: x = 1e300 over a length of 1e5. */
    assert_int_equal(l1s_curve_integral(cv, 0.0, 1e5, out), L1S_OK);
    assert_true(fabs(out[0] - 1e305) <= 1e-14 * 1e305);
    l1s_curve_free(cv);
    /* A closed triangle of size 1e200 (area 5e399), steps of 1 in u. */
    double uc[3] = {0, 1, 2}, tri[3 * 2 * 2] = {0, 0, 1e200, 0, 0, 1e200, 0, 0, 0, 0, 0, 0};
    assert_int_equal(l1s_curve_from_derivs(&cv, 3, 2, 1, 1, uc, 3.0, tri), L1S_OK);
    double area = 0;
    assert_int_equal(l1s_curve_area(cv, &area), L1S_ERR_NOT_FINITE);
    l1s_curve_free(cv);
    /* The same at 1e100 is in range: (1/2) 1e200, to rounding. */
    for (int k = 0; k < 6; k++)
        tri[k] *= 1e-100;
    assert_int_equal(l1s_curve_from_derivs(&cv, 3, 2, 1, 1, uc, 3.0, tri), L1S_OK);
    assert_int_equal(l1s_curve_area(cv, &area), L1S_OK);
    assert_true(fabs(area - 0.5e200) <= 1e-14 * 0.5e200);
    l1s_curve_free(cv);
}

static void test_antiderivative(void **state)
{
    (void)state;
    curve_rng r = {123};
    for (int K = 1; K <= 4; K++)
        for (int closed = 0; closed <= 1; closed++) {
            size_t d = 2;
            l1s_curve *cv = fitted_curve(&r, 40, d, K, closed, 10.0);
            l1s_curve *anti = NULL;
            assert_int_equal(l1s_curve_antiderivative(cv, &anti), L1S_OK);
            assert_int_equal(l1s_curve_order(anti), K + 1);
            assert_int_equal(l1s_curve_closed(anti), 0);
            assert_int_equal(l1s_curve_knots(anti), l1s_curve_knots(cv) + (closed ? 1 : 0));
            double start = l1s_curve_start(cv), end = l1s_curve_end(cv);
            assert_true(l1s_curve_start(anti) == start && l1s_curve_end(anti) == end);
            for (int trial = 0; trial < 40; trial++) {
                double t = trial == 0 ? end : curve_rng_uniform(&r, start, end);
                double a[4], y[2], ref[2];
                assert_int_equal(l1s_curve_eval(anti, 1, &t, 1, a, NULL), L1S_OK);
                assert_int_equal(l1s_curve_eval(cv, 1, &t, 0, y, NULL), L1S_OK);
                reference_integral(cv, start, t, ref);
                for (size_t c = 0; c < d; c++) {
                    /* Derivative of the antiderivative: the curve. */
                    if (!(fabs(a[d + c] - y[c]) <= 1e-12 * 50.0))
                        fail_msg("K=%d closed=%d t=%g: F' %.17g vs %.17g", K, closed, t, a[d + c],
                                 y[c]);
                    /* Its value: the integral from the start. */
                    assert_true(fabs(a[c] - ref[c]) <= 1e-12 * 50.0 * (t - start + 1.0));
                }
            }
            l1s_curve_free(anti);
            l1s_curve_free(cv);
        }
}

/* The area by Gauss-Legendre of (x y' - y x') / 2 on every segment. */
static double reference_area(const l1s_curve *cv)
{
    size_t n = l1s_curve_knots(cv);
    const double *u = l1s_curve_params(cv);
    long double acc = 0;
    for (size_t i = 0; i < n; i++) {
        double a = u[i], b = i + 1 < n ? u[i + 1] : l1s_curve_end(cv), v[4];
        for (int g = 0; g < GL_POINTS; g++) {
            double t = a + (b - a) * gl_x[g];
            assert_int_equal(l1s_curve_eval(cv, 1, &t, 1, v, NULL), L1S_OK);
            acc += 0.5L * (b - a) * gl_w[g] * ((long double)v[0] * v[3] - (long double)v[1] * v[2]);
        }
    }
    return (double)acc;
}

static void test_area(void **state)
{
    (void)state;
    curve_rng r = {77};
    size_t n = 48;
    double pts[2 * 48];
    for (int K = 1; K <= 4; K++)
        for (int dir = -1; dir <= 1; dir += 2)
            for (int shifted = 0; shifted <= 1; shifted++) {
                /* A circle of radius 3 (counter-clockwise for dir = 1),
                 * its centre far from the origin when shifted. */
                double cx = shifted ? 1000.0 : 0.0, cy = shifted ? -250.0 : 0.0;
                for (size_t i = 0; i < n; i++) {
                    double a = dir * 2.0 * PI * (double)i / (double)n;
                    pts[2 * i] = cx + 3.0 * cos(a);
                    pts[2 * i + 1] = cy + 3.0 * sin(a);
                }
                l1s_options o;
                l1s_options_init(&o);
                o.order = K;
                o.closed = 1;
                l1s_curve *cv = NULL;
                assert_int_equal(l1s_curve_fit(&cv, n, 2, pts, NULL, &o, NULL), L1S_OK);
                double area;
                assert_int_equal(l1s_curve_area(cv, &area), L1S_OK);
                double circle = dir * PI * 9.0;
                assert_true(fabs(area - circle) < 1e-3 * fabs(circle));
                double ref = reference_area(cv);
                double tol = shifted ? 1e-9 * fabs(circle) : 1e-13 * fabs(circle);
                if (!(fabs(area - ref) <= tol))
                    fail_msg("K=%d dir=%d shifted=%d: %.17g vs %.17g", K, dir, shifted, area, ref);
                l1s_curve_free(cv);
            }
    /* A random closed curve (it crosses itself: the signed sum of the
     * enclosed parts) against the shoelace formula of a dense sample. */
    for (int K = 1; K <= 3; K++) {
        l1s_curve *cv = NULL;
        double walk[2 * 30];
        for (size_t i = 0; i < 30; i++) {
            walk[2 * i] = 2.0 * cos(2 * PI * (double)i / 30.0) + curve_rng_uniform(&r, -0.5, 0.5);
            walk[2 * i + 1] = sin(2 * PI * (double)i / 30.0) + curve_rng_uniform(&r, -0.5, 0.5);
        }
        l1s_options o;
        l1s_options_init(&o);
        o.order = K;
        o.closed = 1;
        assert_int_equal(l1s_curve_fit(&cv, 30, 2, walk, NULL, &o, NULL), L1S_OK);
        size_t m = 200000;
        double *t = xmalloc(m), *p = xmalloc(2 * m);
        assert_int_equal(l1s_curve_sample(cv, m, L1S_BY_PARAM, t), L1S_OK);
        assert_int_equal(l1s_curve_eval(cv, m, t, 0, p, NULL), L1S_OK);
        long double shoe = 0;
        for (size_t k = 0; k < m; k++) {
            size_t j = k + 1 == m ? 0 : k + 1;
            shoe += (long double)p[2 * k] * p[2 * j + 1] - (long double)p[2 * j] * p[2 * k + 1];
        }
        double area;
        assert_int_equal(l1s_curve_area(cv, &area), L1S_OK);
        assert_true(fabs(area - (double)(0.5L * shoe)) < 1e-8 * fabs(area));
        free(t);
        free(p);
        l1s_curve_free(cv);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_polynomial_exact),   cmocka_unit_test(test_linear_fit),
        cmocka_unit_test(test_against_quadrature), cmocka_unit_test(test_domain_and_errors),
        cmocka_unit_test(test_antiderivative),     cmocka_unit_test(test_area),
        cmocka_unit_test(test_overflow),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
