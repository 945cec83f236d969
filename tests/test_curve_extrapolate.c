/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Extrapolation of open curves (l1s_curve_set_extrapolate): EXTEND against
 * the end segment's polynomial rebuilt from the Hermite data in long double
 * by the reference of curve_ref.h (a confluent Vandermonde solve and
 * Horner: no Bernstein form, no de Casteljau), near the ends and very far
 * out (no NaN, overflow as +-inf); CLAMP against the end knots' data;
 * ERROR, closed curves and non-finite parameters as before.
 */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "curve_ref.h"
#include "l1spline/l1spline.h"

static double *xmalloc(size_t count)
{
    double *p = malloc((count ? count : 1) * sizeof(double));
    assert_non_null(p);
    return p;
}

typedef struct data {
    size_t n, d;
    int order;
    double *u, *der;
    l1s_curve *cv;
} data;

static void make(data *g, curve_rng *r, size_t n, size_t d, int order, int closed)
{
    g->n = n;
    g->d = d;
    g->order = order;
    g->u = xmalloc(n);
    g->der = xmalloc((size_t)(order + 1) * n * d);
    curve_random_data(r, n, d, order, -3.0, 0.05, 4.0, 2.0, 1, g->u, g->der);
    g->cv = NULL;
    assert_int_equal(
        l1s_curve_from_derivs(&g->cv, n, d, order, closed, g->u, g->u[n - 1] + 1.0, g->der),
        L1S_OK);
}

static void unmake(data *g)
{
    l1s_curve_free(g->cv);
    free(g->u);
    free(g->der);
}

/* The end segment's monomial coefficients of coordinate c (left: the first
 * segment, else the last). */
static double seg_coef(const data *g, int left, size_t c, long double *coef)
{
    size_t i = left ? 0 : g->n - 2;
    long double a[L1S_MAX_ORDER + 1], b[L1S_MAX_ORDER + 1];
    curve_ref_gather(g->order, g->n, g->d, g->der, i, c, a);
    curve_ref_gather(g->order, g->n, g->d, g->der, i + 1, c, b);
    double du = g->u[i + 1] - g->u[i];
    assert_int_equal(curve_ref_solve(g->order, du, a, b, coef), 0);
    return du;
}

/* The tolerance of derivative j at local variable s: de Casteljau outside
 * [0, 1] is a combination with weights of total size (|1 - s| + |s|)^(N -
 * j), so rounding grows with it; m is the derivative's size on the
 * segment. */
static double tol_of(int deg, int j, long double s, long double m)
{
    long double w = fabsl(1.0L - s) + fabsl(s);
    return (double)(1e-12L * powl(w, (long double)(deg - j)) * (m + 1e-300L));
}

/* Compares l1s_curve_eval at t (outside) with the oracle, every
 * derivative 0..2K+1. */
static void check_extend(const data *g, double t)
{
    int deg = 2 * g->order + 1, nd = deg;
    size_t d = g->d;
    double *out = xmalloc((size_t)(nd + 1) * d);
    size_t bad = 99;
    assert_int_equal(l1s_curve_eval(g->cv, 1, &t, nd, out, &bad), L1S_OK);
    int left = t < g->u[0];
    size_t i = left ? 0 : g->n - 2;
    for (size_t c = 0; c < d; c++) {
        long double coef[2 * L1S_MAX_ORDER + 2];
        double du = seg_coef(g, left, c, coef);
        long double s = ((long double)t - (long double)g->u[i]) / (long double)du;
        for (int j = 0; j <= nd; j++) {
            long double ref = curve_ref_eval(g->order, coef, du, s, j);
            long double m = 0;
            for (int k = 0; k <= 10; k++) {
                long double v = fabsl(curve_ref_eval(g->order, coef, du, k / 10.0L, j));
                m = v > m ? v : m;
            }
            double got = out[(size_t)j * d + c];
            assert_false(isnan(got));
            if (fabsl(ref) > (long double)DBL_MAX) {
                assert_true(isinf(got));
                assert_true((got > 0) == (ref > 0));
                continue;
            }
            double err = (double)fabsl((long double)got - ref), tol = tol_of(deg, j, s, m);
            if (!(err <= tol))
                fail_msg("K=%d d=%zu t=%.17g s=%.6Lg coord %zu deriv %d: got %.17g, oracle "
                         "%.17Lg (error %.3g > %.3g)",
                         g->order, d, t, s, c, j, got, ref, err, tol);
        }
    }
    free(out);
}

static void test_default_is_error(void **state)
{
    (void)state;
    curve_rng r = {11};
    data g;
    make(&g, &r, 7, 2, 2, 0);
    assert_int_equal(l1s_curve_extrapolate(g.cv), L1S_EXTRAPOLATE_ERROR);
    double t[3] = {g.u[0], g.u[3], g.u[6] + 1e-9};
    double out[3 * 2];
    size_t bad = 0;
    assert_int_equal(l1s_curve_eval(g.cv, 3, t, 0, out, &bad), L1S_ERR_DOMAIN);
    assert_int_equal(bad, 2);
    assert_int_equal(l1s_curve_curvature(g.cv, 3, t, out, &bad), L1S_ERR_DOMAIN);
    assert_int_equal(bad, 2);
    /* The setter checks its arguments. */
    assert_int_equal(l1s_curve_set_extrapolate(NULL, L1S_EXTRAPOLATE_EXTEND), L1S_ERR_NULL);
    assert_int_equal(l1s_curve_set_extrapolate(g.cv, (l1s_extrapolate)3), L1S_ERR_ARG);
    assert_int_equal(l1s_curve_extrapolate(g.cv), L1S_EXTRAPOLATE_ERROR);
    assert_int_equal(l1s_curve_extrapolate(NULL), L1S_EXTRAPOLATE_ERROR);
    unmake(&g);
}

static void test_extend_near(void **state)
{
    (void)state;
    curve_rng r = {2026};
    for (int order = 1; order <= 4; order++)
        for (size_t d = 1; d <= 3; d++)
            for (int rep = 0; rep < 4; rep++) {
                data g;
                make(&g, &r, 5 + (size_t)rep, d, order, 0);
                assert_int_equal(l1s_curve_set_extrapolate(g.cv, L1S_EXTRAPOLATE_EXTEND), L1S_OK);
                assert_int_equal(l1s_curve_extrapolate(g.cv), L1S_EXTRAPOLATE_EXTEND);
                double a = g.u[0], b = g.u[g.n - 1];
                double du0 = g.u[1] - a, du1 = b - g.u[g.n - 2];
                for (int k = 1; k <= 20; k++) {
                    check_extend(&g, a - du0 * 0.1 * k);
                    check_extend(&g, b + du1 * 0.1 * k);
                }
                check_extend(&g, nextafter(a, -INFINITY));
                check_extend(&g, nextafter(b, INFINITY));
                unmake(&g);
            }
}

/* Far out: the pair (r, s) is scaled, nothing overflows inside, the result
 * is the polynomial's to rounding or +-inf, never NaN. */
static void test_extend_far(void **state)
{
    (void)state;
    curve_rng r = {77};
    for (int order = 1; order <= 3; order++) {
        data g;
        make(&g, &r, 6, 2, order, 0);
        assert_int_equal(l1s_curve_set_extrapolate(g.cv, L1S_EXTRAPOLATE_EXTEND), L1S_OK);
        double a = g.u[0], b = g.u[g.n - 1];
        static const double far[] = {1e3, 1e5, 1e6, 1e9, 1e20, 1e60, 1e100, 1e200, 1e300};
        for (size_t k = 0; k < sizeof far / sizeof far[0]; k++) {
            check_extend(&g, b + far[k]);
            check_extend(&g, a - far[k]);
        }
        check_extend(&g, DBL_MAX);
        check_extend(&g, -DBL_MAX);
        unmake(&g);
    }
}

/* Inside the domain the rule changes no bit; non-finite t fail in every
 * rule. */
static void test_inside_and_nonfinite(void **state)
{
    (void)state;
    curve_rng r = {5};
    data g;
    make(&g, &r, 9, 3, 2, 0);
    enum { M = 257 };
    double t[M], ref[M * 6 * 3], got[M * 6 * 3], kr[M], kg[M];
    double a = g.u[0], b = g.u[g.n - 1];
    for (int k = 0; k < M; k++)
        t[k] = a + (b - a) * k / (M - 1);
    assert_int_equal(l1s_curve_eval(g.cv, M, t, 5, ref, NULL), L1S_OK);
    assert_int_equal(l1s_curve_curvature(g.cv, M, t, kr, NULL), L1S_OK);
    for (int mode = 1; mode <= 2; mode++) {
        assert_int_equal(l1s_curve_set_extrapolate(g.cv, (l1s_extrapolate)mode), L1S_OK);
        assert_int_equal(l1s_curve_eval(g.cv, M, t, 5, got, NULL), L1S_OK);
        assert_memory_equal(got, ref, sizeof ref);
        assert_int_equal(l1s_curve_curvature(g.cv, M, t, kg, NULL), L1S_OK);
        assert_memory_equal(kg, kr, sizeof kr);
        double bad_t[4] = {a, NAN, INFINITY, -INFINITY};
        for (int k = 1; k < 4; k++) {
            double two[2] = {bad_t[0], bad_t[k]};
            size_t bad = 0;
            assert_int_equal(l1s_curve_eval(g.cv, 2, two, 1, got, &bad), L1S_ERR_DOMAIN);
            assert_int_equal(bad, 1);
            assert_int_equal(l1s_curve_curvature(g.cv, 2, two, kg, &bad), L1S_ERR_DOMAIN);
            assert_int_equal(bad, 1);
        }
    }
    unmake(&g);
}

static void test_clamp(void **state)
{
    (void)state;
    curve_rng r = {99};
    for (int order = 1; order <= 3; order++) {
        data g;
        make(&g, &r, 6, 2, order, 0);
        assert_int_equal(l1s_curve_set_extrapolate(g.cv, L1S_EXTRAPOLATE_CLAMP), L1S_OK);
        size_t n = g.n, d = 2;
        int nd = 2 * order + 1;
        double t[4] = {g.u[0] - 0.5, g.u[0] - 1e300, g.u[n - 1] + 1e-12, g.u[n - 1] + 7};
        double *out = xmalloc(4 * (size_t)(nd + 1) * d), kappa[4];
        assert_int_equal(l1s_curve_eval(g.cv, 4, t, nd, out, NULL), L1S_OK);
        assert_int_equal(l1s_curve_curvature(g.cv, 4, t, kappa, NULL), L1S_OK);
        for (int k = 0; k < 4; k++) {
            const double *p = out + (size_t)k * (size_t)(nd + 1) * d;
            const double *end = g.der + (k < 2 ? 0 : (n - 1) * d);
            for (size_t c = 0; c < d; c++) {
                assert_true(p[c] == end[c]);
                for (int j = 1; j <= nd; j++)
                    assert_true(p[(size_t)j * d + c] == 0.0);
            }
            assert_true(kappa[k] == 0.0);
        }
        free(out);
        unmake(&g);
    }
}

/* Curvature of the extended curve (d = 2, signed) against the oracle's
 * first and second derivatives. */
static void test_extend_curvature(void **state)
{
    (void)state;
    curve_rng r = {123};
    data g;
    make(&g, &r, 6, 2, 2, 0);
    assert_int_equal(l1s_curve_set_extrapolate(g.cv, L1S_EXTRAPOLATE_EXTEND), L1S_OK);
    double b = g.u[g.n - 1], a = g.u[0];
    for (int k = 1; k <= 10; k++) {
        double t = k % 2 ? b + 0.3 * k : a - 0.3 * k;
        int left = t < a;
        long double d1[2], d2[2];
        size_t i = left ? 0 : g.n - 2;
        for (size_t c = 0; c < 2; c++) {
            long double coef[2 * L1S_MAX_ORDER + 2];
            double du = seg_coef(&g, left, c, coef);
            long double s = ((long double)t - (long double)g.u[i]) / (long double)du;
            d1[c] = curve_ref_eval(2, coef, du, s, 1);
            d2[c] = curve_ref_eval(2, coef, du, s, 2);
        }
        long double q = d1[0] * d1[0] + d1[1] * d1[1];
        long double ref = (d1[0] * d2[1] - d1[1] * d2[0]) / (q * sqrtl(q));
        double got;
        assert_int_equal(l1s_curve_curvature(g.cv, 1, &t, &got, NULL), L1S_OK);
        assert_true(fabsl((long double)got - ref) <= 1e-9L * fabsl(ref) + 1e-12L);
    }
    unmake(&g);
}

/* Closed curves wrap whatever the rule: the same bits as without it. */
static void test_closed_wraps(void **state)
{
    (void)state;
    curve_rng r = {8};
    data g;
    make(&g, &r, 6, 2, 2, 1);
    double p = l1s_curve_end(g.cv) - l1s_curve_start(g.cv);
    double t[4] = {g.u[0] - 0.3 * p, g.u[0] + 2.7 * p, g.u[2] - 5 * p, g.u[5] + 0.5};
    double ref[4 * 3 * 2], got[4 * 3 * 2];
    assert_int_equal(l1s_curve_eval(g.cv, 4, t, 2, ref, NULL), L1S_OK);
    for (int mode = 1; mode <= 2; mode++) {
        assert_int_equal(l1s_curve_set_extrapolate(g.cv, (l1s_extrapolate)mode), L1S_OK);
        assert_int_equal(l1s_curve_eval(g.cv, 4, t, 2, got, NULL), L1S_OK);
        assert_memory_equal(got, ref, sizeof ref);
    }
    unmake(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_is_error),
        cmocka_unit_test(test_extend_near),
        cmocka_unit_test(test_extend_far),
        cmocka_unit_test(test_inside_and_nonfinite),
        cmocka_unit_test(test_clamp),
        cmocka_unit_test(test_extend_curvature),
        cmocka_unit_test(test_closed_wraps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
