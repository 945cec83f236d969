/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * --param chordal|centripetal|uniform on the command line: the parameters
 * written are the running sums of the chosen steps (checked against the
 * steps computed here in long double, and exactly for uniform steps: the
 * row index), the derivatives are the library's own fit with options.param
 * (bits), sample and plot take the option too, and misuse is a one-line
 * error with exit status 2.
 */
#include "test_cli_support.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "l1spline/l1spline.h"

enum { N = 300, D = 3, K = 2 };

static const char *const names[3] = {"chordal", "centripetal", "uniform"};

/* The step from point a to point b under param, in long double. */
static long double step_ref(const double *a, const double *b, int param)
{
    long double s = 0;
    for (size_t c = 0; c < D; c++)
        s += ((long double)b[c] - a[c]) * ((long double)b[c] - a[c]);
    s = sqrtl(s);
    return param == 2 ? 1.0L : param == 1 ? sqrtl(s) : s;
}

static void test_fit_param(void **state)
{
    (void)state;
    double *p = tc_walk(N, D);
    static double u[N + 1], deriv[K * (N + 1) * D];
    const char *in = tc_write_npy("walk.npy", "<f8", 1, N, D, p);
    for (int closed = 0; closed <= 1; closed++) {
        for (int param = 0; param < 3; param++) {
            tc_result r;
            if (closed)
                TC_RUN(&r, "fit", "--order", "2", "--closed", "--param", names[param], in);
            else
                TC_RUN(&r, "fit", "--order", "2", "--param", names[param], in);
            assert_int_equal(r.status, 0);
            tc_table t;
            tc_parse_csv(r.out, &t);
            /* closed: a closing-repeat row may follow the N knots */
            assert_true(t.rows == N || (closed && t.rows == N + 1));
            assert_int_equal(t.cols, 1 + (K + 1) * D);
            /* the parameters: the running sum of this parameterisation's steps */
            long double sum = 0;
            for (size_t i = 0; i < N; i++) {
                double ui = t.v[i * t.cols];
                if (param == 2)
                    assert_true(ui == (double)i); /* uniform: exactly the index */
                else
                    assert_true(fabsl(ui - sum) <= 1e-13L * (sum + 1));
                if (i + 1 < N)
                    sum += step_ref(p + i * D, p + (i + 1) * D, param);
            }
            /* the derivatives: the library's fit with options.param */
            l1s_options o;
            l1s_options_init(&o);
            o.order = K;
            o.closed = closed;
            o.param = (l1s_param)param;
            l1s_report rep;
            assert_int_equal(l1s_fit_curve(N, D, p, NULL, &o, u, deriv, &rep), L1S_OK);
            assert_int_equal(rep.points, N);
            for (size_t i = 0; i < N; i++) {
                const double *row = t.v + i * t.cols;
                assert_true(tc_same_bits(row[0], u[i]));
                for (size_t j = 1; j <= K; j++)
                    for (size_t c = 0; c < D; c++)
                        assert_true(
                            tc_same_bits(row[1 + j * D + c], deriv[(j - 1) * N * D + i * D + c]));
            }
            tc_table_free(&t);
            tc_free(&r);
        }
    }
    /* Another parameterisation gives other derivatives (the option arrives). */
    tc_result a, b;
    TC_RUN(&a, "fit", "--param", "chordal", in);
    TC_RUN(&b, "fit", "--param", "uniform", in);
    assert_int_equal(a.status, 0);
    assert_int_equal(b.status, 0);
    assert_true(strcmp(a.out, b.out) != 0);
    tc_free(&a);
    tc_free(&b);
    /* chordal is the default: the same bytes without the option */
    TC_RUN(&a, "fit", "--param", "chordal", "--order", "3", in);
    TC_RUN(&b, "fit", "--order", "3", in);
    assert_int_equal(a.status, 0);
    assert_string_equal(a.out, b.out);
    tc_free(&a);
    tc_free(&b);
    free(p);
}

/* sample: uniform steps put the open curve on [0, N - 1], whose end is
 * sampled exactly; the positions are the library's curve. */
static void test_sample_param(void **state)
{
    (void)state;
    double *p = tc_walk(N, D);
    const char *in = tc_write_npy("walk.npy", "<f8", 1, N, D, p);
    tc_result r;
    TC_RUN(&r, "sample", "--param", "uniform", "--order", "2", "--count", "7", in);
    assert_int_equal(r.status, 0);
    tc_table t;
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.rows, 7);
    assert_int_equal(t.cols, 1 + D);
    assert_true(t.v[0] == 0.0);
    assert_true(t.v[6 * t.cols] == (double)(N - 1));
    l1s_options o;
    l1s_options_init(&o);
    o.order = K;
    o.param = L1S_PARAM_UNIFORM;
    l1s_curve *c = NULL;
    assert_int_equal(l1s_curve_fit(&c, N, D, p, NULL, &o, NULL), L1S_OK);
    for (size_t k = 0; k < 7; k++) {
        double pos[D];
        assert_int_equal(l1s_curve_eval(c, 1, &t.v[k * t.cols], 0, pos, NULL), L1S_OK);
        for (size_t j = 0; j < D; j++)
            assert_true(tc_same_bits(t.v[k * t.cols + 1 + j], pos[j]));
    }
    /* the knots: at t = i the curve passes through point i */
    assert_true(tc_same_bits(t.v[6 * t.cols + 1], p[(N - 1) * D]));
    l1s_curve_free(c);
    tc_table_free(&t);
    tc_free(&r);
    /* plot accepts it too */
    const char *svg = tc_path("p.svg");
    TC_RUN(&r, "plot", "--param", "centripetal", "-q", in, "-o", svg);
    assert_int_equal(r.status, 0);
    assert_true(tc_size(svg) > 0);
    tc_free(&r);
    free(p);
}

static void test_param_misuse(void **state)
{
    (void)state;
    const char *in = tc_write_text("ok.csv", "0,0\n1,1\n2,0\n3,1\n");
    const char *out = tc_path("out.csv");
    tc_result r;
    TC_RUN(&r, "fit", "--param", "arclength", in, "-o", out);
    assert_int_equal(r.status, 2);
    assert_string_equal(
        r.err,
        "l1spline: --param: expected 'chordal', 'centripetal' or 'uniform', got 'arclength'\n");
    assert_false(tc_exists(out));
    tc_free(&r);
    TC_RUN(&r, "sample", "--functional", "--param", "uniform", "--count", "3", in, "-o", out);
    assert_int_equal(r.status, 2);
    assert_string_equal(
        r.err, "l1spline: sample: --param applies to parametric curves, not with --functional\n");
    assert_false(tc_exists(out));
    tc_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_param),
        cmocka_unit_test(test_sample_param),
        cmocka_unit_test(test_param_misuse),
    };
    return cmocka_run_group_tests(tests, tc_setup, tc_teardown);
}
