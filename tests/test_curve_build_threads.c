/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Building the spline object over the team (src/curve.c): one pass in which
 * each task checks and copies its knots and builds their rows.
 *
 * - The rows are the Hermite segments: each stored row, read as the
 *   Bernstein control points it stands for and evaluated by the Bernstein
 *   basis in long double, matches the segment of the reference evaluator
 *   (tests/curve_ref.c: a confluent Vandermonde solve, no Bernstein form).
 * - On 1 and 2 threads (OMP_NUM_THREADS) every array of the curve has the
 *   same bits, and so do the two ways of building it: l1s_curve_fit (the
 *   fit's own arrays, no copy) and l1s_fit_curve + l1s_curve_from_derivs
 *   (the caller's arrays, copied by the team).
 * - Bad data anywhere in the caller's arrays, in any task, give the status
 *   of the serial checks (a parameter that is not finite, then one out of
 *   order, then a derivative that is not finite), no curve, and leave the
 *   caller's arrays alone.
 * - l1s_curve_alloc gives whole, aligned huge pages from 2 MiB up.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "curve_internal.h"
#include "curve_ref.h"
#include "l1spline/l1spline.h"

#if defined(__SANITIZE_THREAD__)
/* libgomp is not instrumented (see test_curve_threads.c). */
const char *__tsan_default_suppressions(void);
const char *__tsan_default_suppressions(void)
{
    return "race_top:_omp_fn\n";
}
#endif

/* Restores OMP_NUM_THREADS at the end of a test. */
typedef struct env_keep {
    char *value;
} env_keep;

static env_keep env_save(void)
{
    const char *s = getenv("OMP_NUM_THREADS");
    env_keep k = {s ? strdup(s) : NULL};
    return k;
}

static void env_restore(env_keep *k)
{
    if (k->value) {
        setenv("OMP_NUM_THREADS", k->value, 1);
        free(k->value);
    } else {
        unsetenv("OMP_NUM_THREADS");
    }
}

static void set_threads(const char *t)
{
    assert_int_equal(setenv("OMP_NUM_THREADS", t, 1), 0);
}

/* Every array of two curves, bit for bit. */
static void assert_same_curve(const l1s_curve *a, const l1s_curve *b)
{
    assert_int_equal(a->n, b->n);
    assert_int_equal(a->d, b->d);
    assert_int_equal(a->nseg, b->nseg);
    assert_int_equal(a->order, b->order);
    assert_int_equal(a->closed, b->closed);
    size_t n = a->n, d = a->d, nseg = a->nseg, width = (size_t)a->deg + 1;
    assert_memory_equal(a->u, b->u, (n + 1) * sizeof(double));
    assert_memory_equal(a->derivs, b->derivs, ((size_t)a->order + 1) * n * d * sizeof(double));
    assert_memory_equal(a->inv_du, b->inv_du, nseg * sizeof(double));
    assert_memory_equal(a->du_exp, b->du_exp, nseg * sizeof(int));
    assert_memory_equal(a->rows, b->rows, nseg * d * width * sizeof(double));
    assert_memory_equal(a->row_exp, b->row_exp, nseg * d * sizeof(int));
    assert_memory_equal(a->grid, b->grid, (nseg + 1) * sizeof(size_t));
    assert_memory_equal(&a->grid_scale, &b->grid_scale, sizeof(double));
}

static long double binom(int n, int k)
{
    long double c = 1;
    for (int i = 1; i <= k; i++)
        c = c * (n - k + i) / i;
    return c;
}

/*
 * Row c of segment seg against the reference segment from the knots' data:
 * the control points b_0 = row[0], b_k = b_0 + row[k] 2^E, evaluated by the
 * Bernstein basis at several s (as offsets from b_0: the basis sums to 1).
 * Returns the largest error over the row's variation max |b_k - b_0|, so a
 * large common offset of the points cannot hide an error.
 */
static double row_error(const l1s_curve *cv, const double *u, double period_end,
                        const double *derivs, size_t seg, size_t c)
{
    int K = cv->order, N = 2 * K + 1;
    size_t n = cv->n, d = cv->d, width = (size_t)N + 1;
    size_t right = seg + 1 == n ? 0 : seg + 1;
    double du = (seg + 1 == n ? period_end : u[seg + 1]) - u[seg];
    long double left_d[L1S_MAX_ORDER + 1], right_d[L1S_MAX_ORDER + 1];
    long double coef[2 * L1S_MAX_ORDER + 2];
    curve_ref_gather(K, n, d, derivs, seg, c, left_d);
    curve_ref_gather(K, n, d, derivs, right, c, right_d);
    assert_int_equal(curve_ref_solve(K, du, left_d, right_d, coef), 0);
    const double *row = cv->rows + (seg * d + c) * width;
    /* b_0 is D^0 of the left knot, exactly. */
    assert_memory_equal(&row[0], &derivs[seg * d + c], sizeof(double));
    long double scale = ldexpl(1.0L, cv->row_exp[seg * d + c]);
    long double off[2 * L1S_MAX_ORDER + 2], var = 0;
    off[0] = 0;
    for (int k = 1; k <= N; k++) {
        off[k] = (long double)row[k] * scale;
        var = fmaxl(var, fabsl(off[k]));
    }
    static const long double ss[] = {0.0L, 0.125L, 0.37L, 0.5L, 0.81L, 1.0L};
    double worst = 0.0;
    for (size_t k = 0; k < sizeof ss / sizeof ss[0]; k++) {
        long double s = ss[k], p = 0;
        for (int m = 1; m <= N; m++)
            p += binom(N, m) * powl(s, m) * powl(1 - s, N - m) * off[m];
        long double ref = curve_ref_eval(K, coef, du, s, 0) - (long double)row[0];
        double e = (double)(fabsl(p - ref) / (var > 0 ? var : 1));
        worst = e > worst ? e : worst;
    }
    return worst;
}

/* The rows of curves built on 1 and 2 threads: the same bits, and every
 * row (of every 5th segment, and the last ones) the reference segment.
 * Sizes cross the tasks' 2048-segment boundaries, and each curve has
 * enough items for a team (L1S_CURVE_PAR_MIN). */
static void test_rows_match_reference(void **state)
{
    (void)state;
    env_keep keep = env_save();
    static const struct {
        int order;
        size_t d, n;
    } cases[] = {{1, 1, 16385}, {2, 3, 6146}, {3, 2, 8193}, {5, 3, 6145}, {2, 1, 20001}};
    curve_rng g = {77};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        int K = cases[k].order;
        size_t n = cases[k].n, d = cases[k].d;
        double *u = malloc(n * sizeof(double));
        double *D = malloc((size_t)(K + 1) * n * d * sizeof(double));
        assert_non_null(u);
        assert_non_null(D);
        curve_random_data(&g, n, d, K, -3.0, 0.25, 2.0, 1e3, 1, u, D);
        for (int closed = 0; closed <= 1; closed++) {
            double end = closed ? u[n - 1] + 0.9 : u[n - 1];
            l1s_curve *one = NULL, *two = NULL;
            set_threads("1");
            assert_int_equal(l1s_curve_from_derivs(&one, n, d, K, closed, u, end, D), L1S_OK);
            set_threads("2");
            assert_int_equal(l1s_curve_from_derivs(&two, n, d, K, closed, u, end, D), L1S_OK);
            assert_same_curve(one, two);
            double worst = 0.0;
            for (size_t seg = 0; seg < one->nseg; seg++) {
                if (seg % 5 != 0 && seg + 3 < one->nseg)
                    continue;
                for (size_t c = 0; c < d; c++) {
                    double e = row_error(one, u, end, D, seg, c);
                    worst = e > worst ? e : worst;
                }
            }
            /* Rounding of degree 2K+1 conversions: far below 1e-12 of the
             * row's variation (a wrong weight or exponent is off by O(1),
             * a control point off by a factor 1 + 1e-9 shows). */
            if (!(worst < 1e-12))
                fail_msg("K = %d, d = %zu, closed %d: error %g of the row", K, d, closed, worst);
            l1s_curve_free(one);
            l1s_curve_free(two);
        }
        free(u);
        free(D);
    }
    env_restore(&keep);
}

/* l1s_curve_fit (the fit's arrays taken over) and l1s_fit_curve +
 * l1s_curve_from_derivs (copied) give the same curve, on 1 and 2 threads,
 * and evaluate to the same bits. */
static void test_fit_and_from_derivs_agree(void **state)
{
    (void)state;
    env_keep keep = env_save();
    enum { N = 20000, D3 = 3, K = 2, COUNT = 5000 };
    curve_rng g = {5};
    double *p = malloc((size_t)N * D3 * sizeof(double));
    double *u = malloc(N * sizeof(double));
    double *D = malloc((size_t)(K + 1) * N * D3 * sizeof(double));
    double *t = malloc(COUNT * sizeof(double));
    double *o1 = malloc((size_t)COUNT * 2 * D3 * sizeof(double));
    double *o2 = malloc((size_t)COUNT * 2 * D3 * sizeof(double));
    assert_non_null(p);
    assert_non_null(u);
    assert_non_null(D);
    assert_non_null(t);
    assert_non_null(o1);
    assert_non_null(o2);
    /* A random walk: its last point is not its first, so a closed fit has
     * N knots and N rows, and closes with the chord back to the start. */
    for (size_t i = 0; i < (size_t)N * D3; i++)
        p[i] = (i >= D3 ? p[i - D3] : 0.0) + curve_rng_uniform(&g, -1, 1);
    for (int closed = 0; closed <= 1; closed++) {
        l1s_options o;
        l1s_options_init(&o);
        o.order = K;
        o.closed = closed;
        set_threads("1");
        l1s_curve *ref = NULL;
        assert_int_equal(l1s_curve_fit(&ref, N, D3, p, NULL, &o, NULL), L1S_OK);
        memcpy(D, p, (size_t)N * D3 * sizeof(double));
        assert_int_equal(l1s_fit_curve(N, D3, p, NULL, &o, u, D + (size_t)N * D3, NULL), L1S_OK);
        double end = l1s_curve_end(ref);
        for (int k = 0; k < COUNT; k++)
            t[k] = curve_rng_uniform(&g, u[0], end);
        assert_int_equal(l1s_curve_eval(ref, COUNT, t, 1, o1, NULL), L1S_OK);
        const char *teams[] = {"1", "2"};
        for (int tm = 0; tm < 2; tm++) {
            set_threads(teams[tm]);
            l1s_curve *a = NULL, *b = NULL;
            assert_int_equal(l1s_curve_fit(&a, N, D3, p, NULL, &o, NULL), L1S_OK);
            assert_int_equal(l1s_curve_from_derivs(&b, N, D3, K, closed, u, end, D), L1S_OK);
            assert_same_curve(ref, a);
            assert_same_curve(ref, b);
            assert_int_equal(l1s_curve_eval(b, COUNT, t, 1, o2, NULL), L1S_OK);
            assert_memory_equal(o1, o2, (size_t)COUNT * 2 * D3 * sizeof(double));
            l1s_curve_free(a);
            l1s_curve_free(b);
        }
        l1s_curve_free(ref);
    }
    free(p);
    free(u);
    free(D);
    free(t);
    free(o1);
    free(o2);
    env_restore(&keep);
}

/* l1s_curve_from_derivs of data with one or two bad values, on 1 and 2
 * threads: the status, no curve, the caller's arrays untouched. */
enum { BAD_N = 20000, BAD_K = 2 };

typedef struct bad_case {
    const char *what;
    int closed;
    long u_nan;      /* index of a NaN parameter, or -1 */
    long u_inf;      /* index of an infinite parameter, or -1 */
    long u_repeat;   /* u[i] = u[i - 1], or -1 */
    long d_nan;      /* index into D of a NaN, or -1 */
    double end_step; /* period_end - u[n-1] (closed) */
    l1s_status want;
} bad_case;

static void test_bad_data_any_task(void **state)
{
    (void)state;
    env_keep keep = env_save();
    const size_t n = BAD_N, d = 1, total = (BAD_K + 1) * (size_t)BAD_N;
    const bad_case cases[] = {
        {"NaN parameter in a middle task", 0, 15000, -1, -1, -1, 1.0, L1S_ERR_NOT_FINITE},
        {"infinite last parameter", 0, -1, BAD_N - 1, -1, -1, 1.0, L1S_ERR_NOT_FINITE},
        {"repeat early, infinity late", 0, -1, 17000, 3000, -1, 1.0, L1S_ERR_NOT_FINITE},
        {"repeat late, NaN derivative early", 0, -1, -1, 19000, 100, 1.0, L1S_ERR_NOT_INCREASING},
        {"repeat at a task's first knot", 0, -1, -1, 4096, -1, 1.0, L1S_ERR_NOT_INCREASING},
        {"NaN D^1 at a task boundary", 0, -1, -1, -1, BAD_N + 2048, 1.0, L1S_ERR_NOT_FINITE},
        {"NaN D^2 at the last knot", 0, -1, -1, -1, 3 * BAD_N - 1, 1.0, L1S_ERR_NOT_FINITE},
        {"NaN D^0 at the last knot, closed", 1, -1, -1, -1, BAD_N - 1, 1.0, L1S_ERR_NOT_FINITE},
        {"closed, period ends at the last knot", 1, -1, -1, -1, -1, 0.0, L1S_ERR_NOT_INCREASING},
        {"closed, period ends before the last knot", 1, -1, -1, -1, 2 * BAD_N, -1.0,
         L1S_ERR_NOT_INCREASING},
        {"closed, NaN period end", 1, -1, -1, -1, -1, NAN, L1S_ERR_NOT_FINITE},
    };
    double *u = malloc(n * sizeof(double)), *D = malloc(total * sizeof(double));
    double *u0 = malloc(n * sizeof(double)), *D0 = malloc(total * sizeof(double));
    assert_non_null(u);
    assert_non_null(D);
    assert_non_null(u0);
    assert_non_null(D0);
    curve_rng g = {31};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const bad_case *bc = &cases[k];
        curve_random_data(&g, n, d, BAD_K, 0.0, 0.5, 1.5, 0.0, 1, u, D);
        if (bc->u_repeat >= 0)
            u[bc->u_repeat] = u[bc->u_repeat - 1];
        if (bc->u_nan >= 0)
            u[bc->u_nan] = NAN;
        if (bc->u_inf >= 0)
            u[bc->u_inf] = INFINITY;
        if (bc->d_nan >= 0)
            D[bc->d_nan] = NAN;
        memcpy(u0, u, n * sizeof(double));
        memcpy(D0, D, total * sizeof(double));
        double end = u[n - 2] + 1.0; /* u[n - 1] may be the bad one */
        end = bc->u_inf == BAD_N - 1 ? end : u[n - 1] + bc->end_step;
        const char *teams[] = {"1", "2"};
        for (int tm = 0; tm < 2; tm++) {
            set_threads(teams[tm]);
            l1s_curve *cv = NULL;
            l1s_status st = l1s_curve_from_derivs(&cv, n, d, BAD_K, bc->closed, u, end, D);
            if (st != bc->want)
                fail_msg("%s (threads %s): status %d, want %d", bc->what, teams[tm], (int)st,
                         (int)bc->want);
            assert_null(cv);
            assert_memory_equal(u, u0, n * sizeof(double));
            assert_memory_equal(D, D0, total * sizeof(double));
        }
    }
    free(u);
    free(D);
    free(u0);
    free(D0);
    env_restore(&keep);
}

/* Whole huge pages, aligned, from 2 MiB up; every byte asked for is
 * usable (ASan checks the writes). */
static void test_alloc_sizes(void **state)
{
    (void)state;
    const size_t mib2 = (size_t)2 << 20;
    const size_t sizes[] = {0, 1, 4096, mib2 - 8, mib2, mib2 + 8, 5 * mib2 + 3};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        unsigned char *p = l1s_curve_alloc(sizes[k]);
        assert_non_null(p);
#if defined(__linux__)
        if (sizes[k] >= mib2)
            assert_int_equal((uintptr_t)p % mib2, 0);
#endif
        memset(p, 0xa5, sizes[k]);
        if (sizes[k])
            assert_int_equal(p[sizes[k] - 1], 0xa5);
        free(p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rows_match_reference),
        cmocka_unit_test(test_fit_and_from_derivs_agree),
        cmocka_unit_test(test_bad_data_any_task),
        cmocka_unit_test(test_alloc_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
