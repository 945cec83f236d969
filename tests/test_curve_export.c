/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Export of the spline object: the Bezier control points of every segment
 * (evaluated in the explicit Bernstein power form) and the clamped B-spline
 * (evaluated by an independent Cox-de Boor recursion) agree with
 * l1s_curve_eval at many parameters, K = 1..4, d = 1..3, open and closed,
 * on fitted curves and on random Hermite data with uneven knots.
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

static double *xmalloc(size_t count)
{
    double *p = malloc((count ? count : 1) * sizeof(double));
    assert_non_null(p);
    return p;
}

/* A fitted curve through a random walk of n points in R^d. */
static l1s_curve *fitted_curve(curve_rng *r, size_t n, size_t d, int order, int closed)
{
    l1s_curve *cv = curve_walk_fit(r, n, d, order, closed, 0.0);
    assert_non_null(cv);
    return cv;
}

/* Random Hermite data with knot spacings from 0.01 to 10 (ratios up to
 * 1000 between neighbours), stressing the blossoms' extrapolation. */
static l1s_curve *uneven_curve(curve_rng *r, size_t n, size_t d, int order, int closed)
{
    double *u = xmalloc(n), *der = xmalloc((size_t)(order + 1) * n * d);
    curve_random_data(r, n, d, order, -3.0, 0.01, 10.0, 5.0, 1, u, der);
    l1s_curve *cv = NULL;
    double period_end = u[n - 1] + 1.5;
    assert_int_equal(l1s_curve_from_derivs(&cv, n, d, order, closed, u, period_end, der), L1S_OK);
    free(u);
    free(der);
    return cv;
}

static size_t segments(const l1s_curve *cv)
{
    size_t n = l1s_curve_knots(cv);
    return l1s_curve_closed(cv) ? n : n - 1;
}

/* The knot parameters u_0..u_nseg (the period's end last when closed). */
static double knot_at(const l1s_curve *cv, size_t i)
{
    return i < l1s_curve_knots(cv) ? l1s_curve_params(cv)[i] : l1s_curve_end(cv);
}

/* Scale of a curve's coordinates: the largest |point| at the knots. */
static double curve_scale(const l1s_curve *cv)
{
    return geom_max_abs(l1s_curve_knots(cv) * l1s_curve_dim(cv), l1s_curve_derivs(cv, 0)) + 1.0;
}

static void check_bezier(const l1s_curve *cv, curve_rng *r)
{
    size_t d = l1s_curve_dim(cv), nseg = segments(cv);
    int p = 2 * l1s_curve_order(cv) + 1;
    double *ctrl = xmalloc((size_t)(p + 1) * d), ref[3], got[3];
    double tol = 1e-12 * curve_scale(cv);
    for (size_t seg = 0; seg < nseg; seg++) {
        assert_int_equal(l1s_curve_bezier(cv, seg, ctrl), L1S_OK);
        double a = knot_at(cv, seg), b = knot_at(cv, seg + 1);
        for (int k = 0; k < 4; k++) {
            double s = k == 0 ? 0.0 : k == 3 ? 0.999 : curve_rng_uniform(r, 0, 1);
            double t = a + s * (b - a);
            geom_bezier_eval(p, d, ctrl, (t - a) / (b - a), ref);
            assert_int_equal(l1s_curve_eval(cv, 1, &t, 0, got, NULL), L1S_OK);
            for (size_t c = 0; c < d; c++)
                assert_true(fabs(ref[c] - got[c]) <= tol);
        }
    }
    assert_int_equal(l1s_curve_bezier(cv, nseg, ctrl), L1S_ERR_ARG);
    free(ctrl);
}

static void check_bspline(const l1s_curve *cv, curve_rng *r)
{
    size_t d = l1s_curve_dim(cv), nseg = segments(cv);
    int K = l1s_curve_order(cv), p = 2 * K + 1;
    size_t nk = 0, nc = 0;
    assert_int_equal(l1s_curve_bspline(cv, NULL, &nk, NULL, &nc), L1S_OK);
    /* The counts from the knot structure, independently. */
    assert_int_equal(nk, 2 * (size_t)(p + 1) + (nseg - 1) * (size_t)(K + 1));
    assert_int_equal(nc, nk - (size_t)p - 1);
    double *knots = xmalloc(nk), *ctrl = xmalloc(nc * d), ref[3], got[3];
    assert_int_equal(l1s_curve_bspline(cv, knots, &nk, ctrl, &nc), L1S_OK);
    for (size_t k = 1; k < nk; k++)
        assert_true(knots[k] >= knots[k - 1]);
    assert_true(knots[0] == l1s_curve_start(cv) && knots[p] == knots[0]);
    assert_true(knots[nk - 1] == l1s_curve_end(cv));
    if (l1s_curve_closed(cv))
        for (size_t c = 0; c < d; c++)
            assert_true(ctrl[c] == ctrl[(nc - 1) * d + c]);
    double tol = 1e-12 * curve_scale(cv);
    double t0 = l1s_curve_start(cv), t1 = l1s_curve_end(cv);
    for (size_t seg = 0; seg < nseg; seg++) {
        double a = knot_at(cv, seg), b = knot_at(cv, seg + 1);
        for (int k = 0; k < 3; k++) {
            double t = k == 0 ? a : a + curve_rng_uniform(r, 0, 1) * (b - a);
            geom_deboor(p, nk, knots, d, ctrl, t, ref);
            assert_int_equal(l1s_curve_eval(cv, 1, &t, 0, got, NULL), L1S_OK);
            for (size_t c = 0; c < d; c++)
                if (!(fabs(ref[c] - got[c]) <= tol))
                    fail_msg("K=%d d=%zu seg %zu t=%.17g: %.17g vs %.17g", K, d, seg, t, ref[c],
                             got[c]);
        }
    }
    /* The very end of an open curve (the last span). */
    if (!l1s_curve_closed(cv)) {
        geom_deboor(p, nk, knots, d, ctrl, t1, ref);
        assert_int_equal(l1s_curve_eval(cv, 1, &t1, 0, got, NULL), L1S_OK);
        for (size_t c = 0; c < d; c++)
            assert_true(fabs(ref[c] - got[c]) <= tol);
    }
    (void)t0;
    free(knots);
    free(ctrl);
}

static void test_fitted(void **state)
{
    (void)state;
    curve_rng r = {42};
    for (int K = 1; K <= 4; K++)
        for (size_t d = 1; d <= 3; d++)
            for (int closed = 0; closed <= 1; closed++) {
                l1s_curve *cv = fitted_curve(&r, 40, d, K, closed);
                check_bezier(cv, &r);
                check_bspline(cv, &r);
                l1s_curve_free(cv);
            }
}

static void test_uneven_knots(void **state)
{
    (void)state;
    curve_rng r = {7};
    for (int K = 1; K <= 4; K++)
        for (size_t d = 1; d <= 3; d++)
            for (int closed = 0; closed <= 1; closed++) {
                l1s_curve *cv = uneven_curve(&r, 30, d, K, closed);
                check_bezier(cv, &r);
                check_bspline(cv, &r);
                l1s_curve_free(cv);
            }
}

/* High orders (degree up to 33): every blossom is taken from the side
 * where rounding grows the less, so the B-spline stays within 1e-12 of the
 * curve's size (one fixed side gave 1.5e-11 at K = 16 on equal chords). */
static void test_high_orders(void **state)
{
    (void)state;
    curve_rng r = {1616};
    static const int orders[] = {8, 12, 16};
    for (size_t k = 0; k < 3; k++)
        for (size_t d = 2; d <= 3; d++)
            for (int closed = 0; closed <= 1; closed++) {
                l1s_curve *cv = fitted_curve(&r, 40, d, orders[k], closed);
                check_bspline(cv, &r);
                l1s_curve_free(cv);
                cv = uneven_curve(&r, 30, d, orders[k], closed);
                check_bspline(cv, &r);
                l1s_curve_free(cv);
            }
}

/* Two knots: one segment, the B-spline is the Bezier segment itself. */
static void test_single_segment(void **state)
{
    (void)state;
    double u[2] = {1.0, 3.0};
    /* K = 1, d = 1: points 0 and 2, slopes 3 and -1: Bezier points 0,
     * 0 + 2*3/3 = 2, 2 + 2*1/3, 2. */
    double der[4] = {0.0, 2.0, 3.0, -1.0};
    l1s_curve *cv = NULL;
    assert_int_equal(l1s_curve_from_derivs(&cv, 2, 1, 1, 0, u, 0.0, der), L1S_OK);
    double ctrl[4], knots[8];
    assert_int_equal(l1s_curve_bezier(cv, 0, ctrl), L1S_OK);
    assert_true(ctrl[0] == 0.0 && ctrl[1] == 2.0 && fabs(ctrl[2] - 8.0 / 3.0) < 1e-15 &&
                ctrl[3] == 2.0);
    size_t nk, nc;
    double bs[4];
    assert_int_equal(l1s_curve_bspline(cv, knots, &nk, bs, &nc), L1S_OK);
    assert_int_equal(nk, 8);
    assert_int_equal(nc, 4);
    for (int k = 0; k < 4; k++) {
        assert_true(knots[k] == 1.0 && knots[k + 4] == 3.0);
        assert_true(fabs(bs[k] - ctrl[k]) < 1e-15);
    }
    assert_int_equal(l1s_curve_bspline(cv, knots, &nk, NULL, &nc), L1S_ERR_NULL);
    assert_int_equal(l1s_curve_bspline(NULL, NULL, &nk, NULL, &nc), L1S_ERR_NULL);
    assert_int_equal(l1s_curve_bezier(NULL, 0, ctrl), L1S_ERR_NULL);
    l1s_curve_free(cv);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fitted),
        cmocka_unit_test(test_uneven_knots),
        cmocka_unit_test(test_single_segment),
        cmocka_unit_test(test_high_orders),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
