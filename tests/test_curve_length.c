/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Arc length of the spline object against an independent quadrature
 * (curve_ref_length: monomial Hermite solve, long double composite
 * Gauss-Legendre split at the derivative's zeros) in d = 1, 2, 3 and 5,
 * orders 1..5, open and closed; a cusp against its closed form; the
 * parameter at given arc lengths (accuracy, domain errors, closed wrap);
 * the length tolerance; the length table giving the bits of the direct
 * computation; sampling by arc length against the reference.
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
#include "l1spline/l1spline.h"

static double *xmalloc(size_t count)
{
    double *p = malloc((count ? count : 1) * sizeof(double));
    assert_non_null(p);
    return p;
}

typedef struct rc {
    size_t n, d;
    int order, closed;
    double *u, *D, pend;
    l1s_curve *cv;
} rc;

static void rc_make(rc *r, uint64_t seed, size_t n, size_t d, int order, int closed, int balanced)
{
    curve_rng g = {seed};
    r->n = n;
    r->d = d;
    r->order = order;
    r->closed = closed;
    r->u = xmalloc(n);
    r->D = xmalloc((size_t)(order + 1) * n * d);
    curve_random_data(&g, n, d, order, 0.25, 0.5, 2.0, 0.0, balanced, r->u, r->D);
    r->pend = r->u[n - 1] + 1.25;
    assert_int_equal(l1s_curve_from_derivs(&r->cv, n, d, order, closed, r->u, r->pend, r->D),
                     L1S_OK);
}

static void rc_free(rc *r)
{
    l1s_curve_free(r->cv);
    free(r->u);
    free(r->D);
}

static long double rc_ref(const rc *r, double t0, double t1, int panels)
{
    return curve_ref_length(r->order, r->n, r->d, r->u, r->D, r->closed, r->pend, t0, t1, panels);
}

/* Whole length and random spans against the reference, relative rel. */
static void check_lengths(rc *r, curve_rng *g, double rel)
{
    double a = l1s_curve_start(r->cv), b = l1s_curve_end(r->cv);
    long double ref = rc_ref(r, a, b, 24), ref2 = rc_ref(r, a, b, 48);
    /* The reference itself has converged. */
    assert_true(fabsl(ref - ref2) <= 1e-15L * ref2);
    double len;
    assert_int_equal(l1s_curve_length(r->cv, a, b, &len), L1S_OK);
    if (!(fabsl((long double)len - ref2) <= (long double)rel * ref2))
        print_message("d=%zu K=%d closed=%d len=%.17g ref=%.17Lg ref24=%.17Lg rel=%Lg\n", r->d,
                      r->order, r->closed, len, ref2, ref, (len - ref2) / ref2);
    assert_true(fabsl((long double)len - ref2) <= (long double)rel * ref2);
    for (int k = 0; k < 6; k++) {
        double t0 = curve_rng_uniform(g, a, b), t1 = curve_rng_uniform(g, a, b);
        if (t0 > t1) {
            double x = t0;
            t0 = t1;
            t1 = x;
        }
        long double rs = rc_ref(r, t0, t1, 24);
        assert_int_equal(l1s_curve_length(r->cv, t0, t1, &len), L1S_OK);
        assert_true(fabsl((long double)len - rs) <= (long double)rel * rs + 1e-300L);
    }
}

static void test_length_vs_quadrature(void **state)
{
    (void)state;
    curve_rng g = {41};
    static const size_t dims[] = {1, 2, 3, 5};
    static const int orders[] = {1, 2, 3, 5};
    for (size_t di = 0; di < 4; di++)
        for (size_t oi = 0; oi < 4; oi++)
            for (int closed = 0; closed <= 1; closed++) {
                rc r;
                rc_make(&r, 100 + 10 * di + oi + 100 * (uint64_t)closed, 9, dims[di], orders[oi],
                        closed, 1);
                check_lengths(&r, &g, 1e-12);
                rc_free(&r);
            }
}

/* 1-D curves with unbalanced derivatives: many turning points inside the
 * segments (the speed |p'| has a kink at each), where a quadrature of the
 * speed converges slowly; the length is exact. */
static void test_length_1d_turns(void **state)
{
    (void)state;
    curve_rng g = {5};
    for (int order = 1; order <= 6; order++) {
        rc r;
        rc_make(&r, 300 + (uint64_t)order, 12, 1, order, 0, 0);
        check_lengths(&r, &g, 1e-13);
        rc_free(&r);
    }
    /* A 3-D curve moving along one axis only: the same exact path. */
    double u[3] = {0.0, 1.0, 2.0};
    double D[2 * 3 * 3] = {0, 5, 0, 1,  5, 0, 0, 5, 0, /* D^0 */
                           4, 0, 0, -4, 0, 0, 4, 0, 0 /* D^1 */};
    l1s_curve *cv;
    assert_int_equal(l1s_curve_from_derivs(&cv, 3, 3, 1, 0, u, 0, D), L1S_OK);
    long double ref = curve_ref_length(1, 3, 3, u, D, 0, 0, 0.0, 2.0, 48);
    double len;
    assert_int_equal(l1s_curve_length(cv, 0.0, 2.0, &len), L1S_OK);
    assert_true(fabsl(len - ref) <= 1e-14L * ref);
    l1s_curve_free(cv);
}

/* The semicubical parabola (t^2, t^3) on [-1, 1]: a cusp at 0, where the
 * speed |t| sqrt(4 + 9 t^2) has a kink; length 2 (13^1.5 - 8) / 27. A cubic
 * (K = 1) reproduces it exactly. */
static void test_length_cusp(void **state)
{
    (void)state;
    double u[3] = {-1.0, 0.0, 1.0};
    double D[2 * 3 * 2];
    for (int i = 0; i < 3; i++) {
        double t = u[i];
        D[i * 2] = t * t;
        D[i * 2 + 1] = t * t * t;
        D[6 + i * 2] = 2 * t;
        D[6 + i * 2 + 1] = 3 * t * t;
    }
    l1s_curve *cv;
    assert_int_equal(l1s_curve_from_derivs(&cv, 3, 2, 1, 0, u, 0, D), L1S_OK);
    double len;
    assert_int_equal(l1s_curve_length(cv, -1.0, 1.0, &len), L1S_OK);
    long double exact = 2.0L * (powl(13.0L, 1.5L) - 8.0L) / 27.0L;
    assert_true(fabsl(len - exact) <= 1e-12L * exact);
    /* Across the cusp only. */
    assert_int_equal(l1s_curve_length(cv, -0.5, 0.25, &len), L1S_OK);
    long double f = (powl(4.0L + 9.0L * 0.25L, 1.5L) - 8.0L) / 27.0L +
                    (powl(4.0L + 9.0L / 16.0L, 1.5L) - 8.0L) / 27.0L;
    assert_true(fabsl(len - f) <= 1e-12L * f);
    l1s_curve_free(cv);
}

static void test_param_at_length(void **state)
{
    (void)state;
    curve_rng g = {77};
    static const size_t dims[] = {1, 2, 3};
    for (size_t di = 0; di < 3; di++)
        for (int closed = 0; closed <= 1; closed++) {
            rc r;
            rc_make(&r, 500 + di + 10 * (uint64_t)closed, 10, dims[di], 2, closed, 1);
            double a = l1s_curve_start(r.cv), b = l1s_curve_end(r.cv), total;
            assert_int_equal(l1s_curve_length(r.cv, a, b, &total), L1S_OK);
            enum { M = 40 };
            double s[M], t[M];
            for (int k = 0; k < M; k++)
                s[k] = curve_rng_uniform(&g, 0.0, total);
            s[0] = 0.0;
            s[1] = closed ? 0.999999 * total : total;
            size_t bad = 99;
            assert_int_equal(l1s_curve_param_at_length(r.cv, M, s, t, &bad), L1S_OK);
            assert_true(t[0] == a);
            if (!closed)
                assert_true(t[1] == b);
            for (int k = 0; k < M; k++) {
                assert_true(t[k] >= a && t[k] <= b);
                long double ref = rc_ref(&r, a, t[k], 24);
                assert_true(fabsl(ref - s[k]) <= 1e-11L * total);
            }
            if (!closed) {
                /* Outside [0, total]: the first bad index. */
                double sb[4] = {0.5 * total, -1e-9 * total, total * 1.0001, NAN};
                assert_int_equal(l1s_curve_param_at_length(r.cv, 4, sb, t, &bad), L1S_ERR_DOMAIN);
                assert_int_equal(bad, 1);
                sb[1] = 0.25 * total;
                assert_int_equal(l1s_curve_param_at_length(r.cv, 4, sb, t, &bad), L1S_ERR_DOMAIN);
                assert_int_equal(bad, 2);
            } else {
                /* Wraps modulo the total length. */
                double sw[3] = {s[5] + total, s[5] - 2.0 * total, s[5]}, tw[3];
                assert_int_equal(l1s_curve_param_at_length(r.cv, 3, sw, tw, &bad), L1S_OK);
                assert_true(fabs(tw[0] - tw[2]) <= 1e-9 * (b - a));
                assert_true(fabs(tw[1] - tw[2]) <= 1e-9 * (b - a));
                double inf = INFINITY;
                assert_int_equal(l1s_curve_param_at_length(r.cv, 1, &inf, tw, &bad),
                                 L1S_ERR_DOMAIN);
                assert_int_equal(bad, 0);
            }
            rc_free(&r);
        }
    /* Arguments. */
    rc r;
    rc_make(&r, 9, 5, 2, 1, 0, 1);
    double s0 = 0.0, t0;
    assert_int_equal(l1s_curve_param_at_length(NULL, 1, &s0, &t0, NULL), L1S_ERR_NULL);
    assert_int_equal(l1s_curve_param_at_length(r.cv, 1, NULL, &t0, NULL), L1S_ERR_NULL);
    assert_int_equal(l1s_curve_param_at_length(r.cv, 1, &s0, NULL, NULL), L1S_ERR_NULL);
    assert_int_equal(l1s_curve_param_at_length(r.cv, 0, NULL, NULL, NULL), L1S_OK);
    rc_free(&r);
}

/* A curve that stops: zero-length segments in the middle and a curve of
 * zero length. */
static void test_param_at_length_stops(void **state)
{
    (void)state;
    double u[4] = {0.0, 1.0, 2.0, 3.0};
    /* Knots 1 and 2 equal with zero derivatives: segment 1 has length 0. */
    double D[2 * 4 * 2] = {0, 0, 1, 0, 1, 0, 2, 0, 1, 0, 0, 0, 0, 0, 1, 0};
    l1s_curve *cv;
    assert_int_equal(l1s_curve_from_derivs(&cv, 4, 2, 1, 0, u, 0, D), L1S_OK);
    double total;
    assert_int_equal(l1s_curve_length(cv, 0.0, 3.0, &total), L1S_OK);
    double s[3] = {1.0, 0.5, 1.5}, t[3];
    assert_int_equal(l1s_curve_param_at_length(cv, 3, s, t, NULL), L1S_OK);
    /* Length 1 is reached at u = 1 and held until u = 2. */
    assert_true(t[0] >= 1.0 - 1e-12 && t[0] <= 2.0);
    assert_true(t[1] > 0.0 && t[1] < 1.0);
    assert_true(t[2] > 2.0 && t[2] < 3.0);
    l1s_curve_free(cv);
    double Z[2 * 3 * 2] = {1, 2, 1, 2, 1, 2, 0, 0, 0, 0, 0, 0};
    assert_int_equal(l1s_curve_from_derivs(&cv, 3, 2, 1, 0, u, 0, Z), L1S_OK);
    double z = 0.0, tz, one = 1.0;
    size_t bad;
    assert_int_equal(l1s_curve_param_at_length(cv, 1, &z, &tz, NULL), L1S_OK);
    assert_true(tz == 0.0);
    assert_int_equal(l1s_curve_param_at_length(cv, 1, &one, &tz, &bad), L1S_ERR_DOMAIN);
    l1s_curve_free(cv);
}

static void test_length_tolerance(void **state)
{
    (void)state;
    rc r;
    rc_make(&r, 61, 12, 3, 3, 0, 1);
    double a = l1s_curve_start(r.cv), b = l1s_curve_end(r.cv), l12, l6, l0;
    long double ref = rc_ref(&r, a, b, 48);
    assert_int_equal(l1s_curve_length(r.cv, a, b, &l12), L1S_OK);
    assert_int_equal(l1s_curve_length_tol(r.cv, 1e-6), L1S_OK);
    assert_int_equal(l1s_curve_length(r.cv, a, b, &l6), L1S_OK);
    assert_true(fabsl(l6 - ref) <= 1e-6L * ref);
    assert_true(fabsl(l12 - ref) <= 1e-12L * ref);
    /* 0 restores the default: the same bits as before. */
    assert_int_equal(l1s_curve_length_tol(r.cv, 0.0), L1S_OK);
    assert_int_equal(l1s_curve_length(r.cv, a, b, &l0), L1S_OK);
    assert_memory_equal(&l0, &l12, sizeof l0);
    /* Clamped, not rejected: 1e-30 works like 1e-15. */
    assert_int_equal(l1s_curve_length_tol(r.cv, 1e-30), L1S_OK);
    assert_int_equal(l1s_curve_length(r.cv, a, b, &l0), L1S_OK);
    assert_true(fabsl(l0 - ref) <= 1e-13L * ref);
    assert_int_equal(l1s_curve_length_tol(r.cv, -1.0), L1S_ERR_ARG);
    assert_int_equal(l1s_curve_length_tol(r.cv, NAN), L1S_ERR_ARG);
    assert_int_equal(l1s_curve_length_tol(r.cv, INFINITY), L1S_ERR_ARG);
    assert_int_equal(l1s_curve_length_tol(NULL, 1e-9), L1S_ERR_NULL);
    rc_free(&r);
}

/* Spans over many segments use the cached table; short ones compute
 * directly. Both give the same bits, whether or not the table exists. */
static void test_length_table_bits(void **state)
{
    (void)state;
    rc r;
    rc_make(&r, 71, 400, 2, 2, 0, 1);
    double a = l1s_curve_start(r.cv), b = l1s_curve_end(r.cv);
    double t0 = r.u[3] + 0.3, t1 = r.u[350] + 0.2, t2 = r.u[20] + 0.1;
    double short1, long1, whole1, short2, long2, whole2;
    assert_int_equal(l1s_curve_length(r.cv, t0, t2, &short1), L1S_OK); /* no table */
    assert_int_equal(l1s_curve_length(r.cv, t0, t1, &long1), L1S_OK);  /* builds it */
    assert_int_equal(l1s_curve_length(r.cv, a, b, &whole1), L1S_OK);
    assert_int_equal(l1s_curve_length(r.cv, t0, t2, &short2), L1S_OK);
    l1s_curve *fresh;
    assert_int_equal(l1s_curve_from_derivs(&fresh, r.n, r.d, r.order, 0, r.u, 0, r.D), L1S_OK);
    assert_int_equal(l1s_curve_length(fresh, a, b, &whole2), L1S_OK);
    assert_int_equal(l1s_curve_length(fresh, t0, t1, &long2), L1S_OK);
    assert_memory_equal(&short1, &short2, sizeof short1);
    assert_memory_equal(&long1, &long2, sizeof long1);
    assert_memory_equal(&whole1, &whole2, sizeof whole1);
    long double ref = rc_ref(&r, t0, t1, 16);
    assert_true(fabsl(long1 - ref) <= 1e-12L * ref);
    /* The sum of consecutive spans is the whole, to the tolerance. */
    double p1, p2;
    assert_int_equal(l1s_curve_length(r.cv, a, t0, &p1), L1S_OK);
    assert_int_equal(l1s_curve_length(r.cv, t0, b, &p2), L1S_OK);
    assert_true(fabs(p1 + p2 - whole1) <= 1e-12 * whole1);
    l1s_curve_free(fresh);
    rc_free(&r);
}

/* Sampling by arc length against the independent quadrature: on curves
 * in d = 2, 3 and 5 at orders 1 to 3, open and closed, with balanced and
 * unbalanced derivatives (rough speeds: split panels, quarters on both
 * sides of a segment's middle), 37 samples on 24 segments. Sample k
 * sits where the reference length from the start is k / (count - 1) (open)
 * or k / count (closed) of the reference total, to the documented 1e-12 of
 * the whole length (1e-8 after l1s_curve_length_tol(1e-8)); the samples
 * are ordered, the open ends are the domain's; l1s_curve_length to every
 * sixth sample agrees with the reference to 1e-12 of the whole. */
static void check_samples(rc *r, size_t count, double rel)
{
    double a = l1s_curve_start(r->cv), b = l1s_curve_end(r->cv);
    long double total = rc_ref(r, a, b, 48);
    double *t = xmalloc(count);
    assert_int_equal(l1s_curve_sample(r->cv, count, L1S_BY_ARCLENGTH, t), L1S_OK);
    size_t den = r->closed ? count : count - 1;
    assert_true(t[0] == a);
    if (!r->closed)
        assert_true(t[count - 1] == b);
    long double worst = 0.0L, ref = 0.0L;
    for (size_t k = 0; k < count; k++) {
        assert_true(t[k] >= a && t[k] <= b);
        if (k > 0) {
            assert_true(t[k] >= t[k - 1]);
            ref += rc_ref(r, t[k - 1], t[k], 48); /* the reference to t[k] */
        }
        long double want = total * (long double)k / (long double)den;
        long double err = fabsl(ref - want);
        worst = err > worst ? err : worst;
        if (k % 6 == 5) {
            double len;
            assert_int_equal(l1s_curve_length(r->cv, a, t[k], &len), L1S_OK);
            assert_true(fabsl((long double)len - ref) <= (long double)rel * total);
        }
    }
    /* The reference has converged, 100 times below what is checked: the
     * sum of its pieces between the samples (48 panels a piece) is its
     * whole (48 panels a segment; near-cusps of a d = 2 curve make it
     * converge slowly). */
    ref += rc_ref(r, t[count - 1], b, 48);
    assert_true(fabsl(ref - total) <= 1e-14L * total);
    if (!(worst <= (long double)rel * total))
        print_message("d=%zu K=%d closed=%d worst %Lg of the total\n", r->d, r->order, r->closed,
                      worst / total);
    assert_true(worst <= (long double)rel * total);
    free(t);
}

static void test_sample_arclength_vs_quadrature(void **state)
{
    (void)state;
    static const size_t dims[] = {2, 3, 5};
    for (size_t di = 0; di < 3; di++)
        for (int order = 1; order <= 3; order++)
            for (int closed = 0; closed <= 1; closed++)
                for (int balanced = 0; balanced <= 1; balanced++) {
                    rc r;
                    rc_make(&r,
                            900 + 10 * di + (uint64_t)order + 100 * (uint64_t)closed +
                                1000 * (uint64_t)balanced,
                            24, dims[di], order, closed, balanced);
                    check_samples(&r, 37, 1e-12);
                    rc_free(&r);
                }
    /* A looser tolerance holds too (fewer panels, fewer Newton steps). */
    rc r;
    rc_make(&r, 977, 24, 3, 2, 0, 0);
    assert_int_equal(l1s_curve_length_tol(r.cv, 1e-8), L1S_OK);
    check_samples(&r, 37, 1e-8);
    rc_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_length_vs_quadrature),
        cmocka_unit_test(test_length_1d_turns),
        cmocka_unit_test(test_length_cusp),
        cmocka_unit_test(test_param_at_length),
        cmocka_unit_test(test_param_at_length_stops),
        cmocka_unit_test(test_length_tolerance),
        cmocka_unit_test(test_length_table_bits),
        cmocka_unit_test(test_sample_arclength_vs_quadrature),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
