/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The batch (OpenMP) and pipeline (pthreads) engines give the serial
 * reference's bits (memcmp), for orders K = 1..4, dimensions 1..4, chunk
 * sizes 1, 2, 3, 7, 64, 4096, thread counts 1, 2, 3, 8, open and closed
 * curves, both frames; through the engine functions and through the public
 * fit calls. The reference is l1s_engine_serial (order by order over the
 * whole array); nothing here is computed by the engine under test.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "engine.h"
#include "engine_support.h"

#if defined(__SANITIZE_THREAD__)
/* libgomp is not instrumented: TSan does not see a team's start, so the
 * workers' reads of the region's shared-variable block (top frame: the
 * outlined *_omp_fn) look racy. The engine restates libgomp's barriers
 * with atomics under TSan, so every other access is still checked. */
const char *__tsan_default_suppressions(void);
const char *__tsan_default_suppressions(void)
{
    return "race_top:_omp_fn\n";
}
#endif

static const size_t chunks[] = {1, 2, 3, 7, 64, 4096};
static const int thread_counts[] = {1, 2, 3, 8};
#define NCHUNKS (sizeof chunks / sizeof chunks[0])
#define NTHREADS (sizeof thread_counts / sizeof thread_counts[0])

typedef struct problem {
    l1s_seq s;
    int order;
    double *pts, *u, *ref, *out;
} problem;

static void problem_make(problem *p, eng_rng *r, eng_kind kind, size_t n, size_t d, int order,
                         int closed, l1s_frame frame)
{
    p->pts = malloc(n * d * sizeof(double));
    p->u = malloc(n * sizeof(double));
    p->ref = malloc((size_t)order * n * d * sizeof(double));
    p->out = malloc((size_t)order * n * d * sizeof(double));
    assert_non_null(p->pts);
    assert_non_null(p->u);
    assert_non_null(p->ref);
    assert_non_null(p->out);
    eng_curve(r, kind, n, d, p->pts);
    eng_chords(n, d, p->pts, p->u);
    p->s = (l1s_seq){n, d, p->u, closed, frame, NULL};
    p->order = order;
    assert_int_equal(l1s_engine_serial(&p->s, order, p->pts, p->ref), L1S_OK);
}

static void problem_free(problem *p)
{
    free(p->pts);
    free(p->u);
    free(p->ref);
    free(p->out);
}

/* Fills out with a pattern no engine writes, so unwritten rows show. */
static void poison(problem *p)
{
    size_t count = (size_t)p->order * p->s.n * p->s.d;
    for (size_t i = 0; i < count; i++)
        p->out[i] = -1234.5678;
}

/* 1 if out == ref to the bit; else prints the first difference. */
static int same_bits(const problem *p, const char *engine, size_t chunk, int threads)
{
    size_t n = p->s.n, d = p->s.d, count = (size_t)p->order * n * d;
    if (memcmp(p->out, p->ref, count * sizeof(double)) == 0)
        return 1;
    for (size_t i = 0; i < count; i++)
        if (memcmp(&p->out[i], &p->ref[i], sizeof(double)) != 0) {
            print_message("%s differs: n=%zu d=%zu K=%d closed=%d frame=%d chunk=%zu threads=%d:"
                          " D^%zu row %zu coord %zu: %.17g vs %.17g\n",
                          engine, n, d, p->order, p->s.closed, (int)p->s.frame, chunk, threads,
                          i / (n * d) + 1, (i % (n * d)) / d, i % d, p->out[i], p->ref[i]);
            break;
        }
    return 0;
}

/* Both engines, every chunk size and thread count, on one problem. */
static int check_all(problem *p, size_t nchunk, const size_t *chunk_list, size_t nthread,
                     const int *thread_list)
{
    int bad = 0;
    for (size_t a = 0; a < nchunk; a++)
        for (size_t b = 0; b < nthread; b++) {
            size_t chunk = chunk_list[a];
            int threads = thread_list[b];
            poison(p);
            assert_int_equal(l1s_engine_batch(&p->s, p->order, p->pts, p->out, threads, chunk),
                             L1S_OK);
            bad += !same_bits(p, "batch", chunk, threads);
            poison(p);
            assert_int_equal(
                l1s_engine_pipeline(&p->s, p->order, p->pts, p->out, threads, chunk, (int)(a % 2)),
                L1S_OK);
            bad += !same_bits(p, "pipeline", chunk, threads);
        }
    return bad;
}

/* Lengths around chunk multiples (a short last chunk of 1 row matters on
 * closed curves, whose first chunk reads it). */
static const size_t lengths[] = {50, 57, 64, 65, 100, 129, 200, 257, 300};

static void matrix(int closed)
{
    eng_rng r = {closed ? 77u : 11u};
    int bad = 0;
    for (int order = 1; order <= 4; order++)
        for (size_t d = 1; d <= 4; d++) {
            problem p;
            size_t n = lengths[eng_below(&r, sizeof lengths / sizeof lengths[0])];
            eng_kind kind = (eng_kind)eng_below(&r, ENG_KINDS);
            l1s_frame frame = (order + (int)d) % 2 ? L1S_FRAME_LOCAL : L1S_FRAME_AXES;
            problem_make(&p, &r, kind, n, d, order, closed, frame);
            bad += check_all(&p, NCHUNKS, chunks, NTHREADS, thread_counts);
            problem_free(&p);
        }
    assert_int_equal(bad, 0);
}

static void test_matrix_open(void **state)
{
    (void)state;
    matrix(0);
}

static void test_matrix_closed(void **state)
{
    (void)state;
    matrix(1);
}

/* Sequences of 2..9 knots: l1s_kernel_short below 5 (open), windows that
 * wrap several times (closed), end windows that overlap. */
static void test_short_sequences(void **state)
{
    (void)state;
    static const size_t small_chunks[] = {1, 2, 3, 4096};
    static const int small_threads[] = {1, 2, 3};
    eng_rng r = {5};
    int bad = 0;
    for (int closed = 0; closed <= 1; closed++)
        for (size_t n = 2; n <= 9; n++)
            for (int order = 1; order <= 3; order++) {
                problem p;
                size_t d = 1 + eng_below(&r, 3);
                problem_make(&p, &r, (eng_kind)(n % ENG_KINDS), n, d, order, closed,
                             n % 2 ? L1S_FRAME_LOCAL : L1S_FRAME_AXES);
                bad += check_all(&p, 4, small_chunks, 3, small_threads);
                problem_free(&p);
            }
    assert_int_equal(bad, 0);
}

/* A few larger sequences: many chunks per worker. */
static void test_large(void **state)
{
    (void)state;
    static const size_t big_chunks[] = {7, 64, 4096};
    static const int big_threads[] = {2, 3};
    eng_rng r = {99};
    int bad = 0;
    for (int closed = 0; closed <= 1; closed++) {
        problem p;
        problem_make(&p, &r, ENG_WALK, closed ? 20003 : 20001, 3, 2 + closed, closed,
                     L1S_FRAME_LOCAL);
        bad += check_all(&p, 3, big_chunks, 2, big_threads);
        problem_free(&p);
    }
    assert_int_equal(bad, 0);
}

/* The public calls dispatch options.engine, threads (0 = default) and
 * chunk (0 = default) to the same bits. */
static void test_fit_api(void **state)
{
    (void)state;
    eng_rng r = {123};
    static const l1s_engine engines[] = {L1S_ENGINE_AUTO, L1S_ENGINE_BATCH, L1S_ENGINE_PIPELINE};
    for (int closed = 0; closed <= 1; closed++) {
        size_t n = 9000, d = 3;
        int order = 3;
        double *pts = malloc(n * d * sizeof(double));
        double *ref = malloc((size_t)order * n * d * sizeof(double));
        double *out = malloc((size_t)order * n * d * sizeof(double));
        double *u_ref = malloc(n * sizeof(double)), *u_out = malloc(n * sizeof(double));
        assert_true(pts && ref && out && u_ref && u_out);
        eng_curve(&r, ENG_SMOOTH, n, d, pts);
        l1s_options o;
        l1s_options_init(&o);
        o.order = order;
        o.closed = closed;
        o.engine = L1S_ENGINE_SERIAL;
        assert_int_equal(l1s_fit_curve(n, d, pts, NULL, &o, u_ref, ref, NULL), L1S_OK);
        for (size_t e = 0; e < sizeof engines / sizeof engines[0]; e++)
            for (int t = 0; t <= 3; t += 3) {
                o.engine = engines[e];
                o.threads = t;
                o.chunk = t ? 100 : 0;
                o.pin = t != 0;
                memset(out, 0, (size_t)order * n * d * sizeof(double));
                assert_int_equal(l1s_fit_curve(n, d, pts, NULL, &o, u_out, out, NULL), L1S_OK);
                assert_memory_equal(u_out, u_ref, n * sizeof(double));
                assert_memory_equal(out, ref, (size_t)order * n * d * sizeof(double));
            }
        free(pts);
        free(ref);
        free(out);
        free(u_ref);
        free(u_out);
    }
}

/* Functional fits and fits on caller parameters take their steps as the
 * differences of x (or u) where the kernel reads them (kernel.h), without
 * an array: the same bits as every engine given the array of those steps,
 * open and closed (periodic), d = 1..3, K = 1..3, sizes across the short,
 * end and batched paths. */
static void test_steps_from_x(void **state)
{
    (void)state;
    eng_rng r = {77};
    static const size_t sizes[] = {2, 3, 4, 5, 6, 9, 300, 5000};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++)
        for (size_t d = 1; d <= 3; d++)
            for (int closed = 0; closed <= 1; closed++)
                for (int order = 1; order <= 3; order++) {
                    size_t n = sizes[si];
                    if (closed && n < 3)
                        continue;
                    size_t knots = closed ? n - 1 : n, cells = (size_t)order * n * d;
                    double *x = malloc(n * sizeof(double)), *y = malloc(n * d * sizeof(double));
                    double *du = malloc(n * sizeof(double)), *ref = malloc(cells * sizeof(double));
                    double *out = malloc(cells * sizeof(double));
                    assert_true(x && y && du && ref && out);
                    x[0] = eng_uniform(&r, -3, 3);
                    for (size_t i = 1; i < n; i++)
                        x[i] = x[i - 1] + eng_uniform(&r, 0.01, 2);
                    eng_curve(&r, ENG_WALK, n, d, y);
                    if (closed)
                        memcpy(y + (n - 1) * d, y, d * sizeof(double));
                    for (size_t i = 0; i + 1 < n; i++)
                        du[i] = x[i + 1] - x[i];
                    l1s_seq s = {knots, d, du, closed, L1S_FRAME_AXES, NULL};
                    assert_int_equal(l1s_engine_serial(&s, order, y, ref), L1S_OK);
                    l1s_options o;
                    l1s_options_init(&o);
                    o.order = order;
                    o.closed = closed;
                    static const l1s_engine engines[] = {L1S_ENGINE_SERIAL, L1S_ENGINE_BATCH,
                                                         L1S_ENGINE_PIPELINE};
                    for (size_t e = 0; e < 3; e++) {
                        o.engine = engines[e];
                        o.threads = e ? 2 : 0;
                        memset(out, 0xff, cells * sizeof(double));
                        assert_int_equal(l1s_fit_functional(n, d, x, y, &o, out, NULL), L1S_OK);
                        /* Rows: knots, then (closed) the repeat row, D^j of knot 0. */
                        for (int j = 0; j < order; j++) {
                            assert_memory_equal(out + (size_t)j * n * d,
                                                ref + (size_t)j * knots * d,
                                                knots * d * sizeof(double));
                            if (closed)
                                assert_memory_equal(out + (size_t)j * n * d + knots * d,
                                                    ref + (size_t)j * knots * d,
                                                    d * sizeof(double));
                        }
                        if (closed)
                            continue; /* caller parameters need the repeat's period: below */
                        o.frame = L1S_FRAME_AXES;
                        memset(out, 0xff, cells * sizeof(double));
                        assert_int_equal(l1s_fit_curve(n, d, y, x, &o, NULL, out, NULL), L1S_OK);
                        assert_memory_equal(out, ref, cells * sizeof(double));
                        o.frame = L1S_FRAME_LOCAL;
                    }
                    free(x);
                    free(y);
                    free(du);
                    free(ref);
                    free(out);
                }
}

/* The front end's checks and chordal steps run over the team above two
 * chunks of rows (fit.c): the same parameters and bits as the serial
 * engine's serial front end, and the same first error (row and column) for
 * a non-finite value, a duplicate point and a lost chord wherever they sit,
 * with or without drop_duplicates. */
static void test_front_end_team(void **state)
{
    (void)state;
    eng_rng r = {5};
    size_t n = 70001, d = 2;
    double *pts = malloc(n * d * sizeof(double)), *bad = malloc(n * d * sizeof(double));
    double *u1 = malloc(n * sizeof(double)), *u2 = malloc(n * sizeof(double));
    double *o1 = malloc(2 * n * d * sizeof(double)), *o2 = malloc(2 * n * d * sizeof(double));
    assert_true(pts && bad && u1 && u2 && o1 && o2);
    eng_curve(&r, ENG_WALK, n, d, pts);
    l1s_options a, b;
    l1s_options_init(&a);
    a.order = 2;
    a.engine = L1S_ENGINE_SERIAL;
    b = a;
    b.engine = L1S_ENGINE_BATCH;
    b.threads = 2;
    for (int closed = 0; closed <= 1; closed++) {
        a.closed = b.closed = closed;
        assert_int_equal(l1s_fit_curve(n, d, pts, NULL, &a, u1, o1, NULL), L1S_OK);
        assert_int_equal(l1s_fit_curve(n, d, pts, NULL, &b, u2, o2, NULL), L1S_OK);
        assert_memory_equal(u1, u2, n * sizeof(double));
        assert_memory_equal(o1, o2, 2 * n * d * sizeof(double));
    }
    a.closed = b.closed = 0;
    static const size_t rows[] = {0, 1, 16383, 16384, 16385, 40000, 70000};
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++)
        for (int kind = 0; kind < 4; kind++) {
            size_t i = rows[k];
            if (kind >= 1 && i == 0)
                continue;
            memcpy(bad, pts, n * d * sizeof(double));
            if (kind == 0) {
                bad[i * d + 1] = NAN; /* and a duplicate later: the NaN wins */
                if (i + 2 < n)
                    memcpy(bad + (n - 1) * d, bad + (n - 2) * d, d * sizeof(double));
            } else if (kind <= 2) {
                memcpy(bad + i * d, bad + (i - 1) * d, d * sizeof(double));
            } else {
                bad[i * d] = bad[(i - 1) * d] + 1e300; /* a chord of 1e300, then back */
                bad[i * d + 1] = 1e300;
            }
            a.drop_duplicates = b.drop_duplicates = kind == 2;
            l1s_report ra, rb;
            l1s_status sa = l1s_fit_curve(n, d, bad, NULL, &a, u1, o1, &ra);
            l1s_status sb = l1s_fit_curve(n, d, bad, NULL, &b, u2, o2, &rb);
            assert_int_equal(sa, sb);
            assert_int_equal(ra.index, rb.index);
            assert_int_equal(ra.column, rb.column);
            assert_int_equal(ra.dropped, rb.dropped);
            if (kind == 0)
                assert_int_equal(sa, L1S_ERR_NOT_FINITE);
            if (kind == 1)
                assert_int_equal(sa, L1S_ERR_DUPLICATE);
            if (sa == L1S_OK) {
                assert_memory_equal(u1, u2, (n - ra.dropped) * sizeof(double));
                assert_memory_equal(o1, o2, 2 * (n - ra.dropped) * d * sizeof(double));
            }
        }
    free(pts);
    free(bad);
    free(u1);
    free(u2);
    free(o1);
    free(o2);
}

/* The abscissae of a functional fit and the caller's parameters of a curve
 * are checked over the team in chunks too: a fault injected at a known row
 * (NaN, infinity, equal to or below the row before, -0 after +0), alone or followed by
 * another fault later, is reported at that row with that status by the
 * team as by the serial engine. */
static void test_params_team(void **state)
{
    (void)state;
    size_t n = 70001;
    double *x = malloc(n * sizeof(double)), *y = malloc(n * sizeof(double));
    double *o = malloc(n * 2 * sizeof(double));
    assert_true(x && y && o);
    l1s_options a, b;
    l1s_options_init(&a);
    a.engine = L1S_ENGINE_SERIAL;
    b = a;
    b.engine = L1S_ENGINE_BATCH;
    b.threads = 2;
    static const size_t rows[] = {0, 1, 16383, 16384, 16385, 40000, 70000};
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++)
        for (int kind = 0; kind < 6; kind++)
            for (int curve = 0; curve <= 1; curve++) {
                size_t i = rows[k];
                if ((kind >= 2 && i == 0) || (kind == 5 && i != 1))
                    continue;
                for (size_t j = 0; j < n; j++) {
                    x[j] = 0.5 * (double)j + 1e-3 * (double)(j % 7);
                    y[j] = (double)(j % 13);
                }
                l1s_status want = L1S_ERR_NOT_FINITE;
                if (kind == 0)
                    x[i] = NAN;
                else if (kind == 1)
                    x[i] = -INFINITY;
                else {
                    x[i] = kind == 2 ? x[i - 1] : x[i - 1] - 1.0;
                    if (kind == 5) /* +0 then -0: equal (their difference is -0) */
                        x[i] = -0.0;
                    want = L1S_ERR_NOT_INCREASING;
                }
                if (kind == 4 && i + 3 < n)
                    x[i + 3] = NAN; /* a later fault: the first one wins */
                for (int t = 0; t < 2; t++) {
                    l1s_report rep;
                    const l1s_options *o_ = t ? &b : &a;
                    l1s_status st = curve ? l1s_fit_curve(n, 1, y, x, o_, NULL, o, &rep)
                                          : l1s_fit_functional(n, 1, x, y, o_, o, &rep);
                    assert_int_equal(st, want);
                    assert_int_equal(rep.index, i);
                }
            }
    free(x);
    free(y);
    free(o);
}

/* With chordal parameters on a team, the engine runs the parameters'
 * running sum on one of its threads beside the windows (fit.c run_sum):
 * for both engines, 2 and 3 threads, open and closed, fits and curve
 * objects, the same parameters, period and bits as the serial engine, and
 * a failure of the sum or of the closing step reported at its row, before
 * anything the engine computed: expected rows worked out by hand, not
 * taken from the code. */
static void test_front_end_sum_overlap(void **state)
{
    (void)state;
    eng_rng r = {11};
    size_t n = 50001, d = 3;
    double *pts = malloc(n * d * sizeof(double)), *bad = malloc(n * d * sizeof(double));
    double *u1 = malloc(n * sizeof(double)), *u2 = malloc(n * sizeof(double));
    double *o1 = malloc(3 * n * d * sizeof(double)), *o2 = malloc(3 * n * d * sizeof(double));
    assert_true(pts && bad && u1 && u2 && o1 && o2);
    eng_curve(&r, ENG_WALK, n, d, pts);
    const l1s_engine engines[] = {L1S_ENGINE_BATCH, L1S_ENGINE_PIPELINE};
    l1s_options a, b;
    l1s_options_init(&a);
    a.order = 3;
    a.engine = L1S_ENGINE_SERIAL;
    for (int closed = 0; closed <= 1; closed++) {
        a.closed = closed;
        assert_int_equal(l1s_fit_curve(n, d, pts, NULL, &a, u1, o1, NULL), L1S_OK);
        l1s_curve *ca = NULL;
        assert_int_equal(l1s_curve_fit(&ca, n, d, pts, NULL, &a, NULL), L1S_OK);
        for (int e = 0; e < 2; e++)
            for (int t = 2; t <= 3; t++) {
                b = a;
                b.engine = engines[e];
                b.threads = t;
                memset(u2, 0, n * sizeof(double));
                assert_int_equal(l1s_fit_curve(n, d, pts, NULL, &b, u2, o2, NULL), L1S_OK);
                assert_memory_equal(u1, u2, n * sizeof(double));
                assert_memory_equal(o1, o2, 3 * n * d * sizeof(double));
                l1s_curve *cb = NULL;
                assert_int_equal(l1s_curve_fit(&cb, n, d, pts, NULL, &b, NULL), L1S_OK);
                assert_memory_equal(l1s_curve_params(ca), l1s_curve_params(cb), n * sizeof(double));
                double ea = l1s_curve_end(ca), eb = l1s_curve_end(cb);
                assert_memory_equal(&ea, &eb, sizeof ea);
                for (int j = 1; j <= 3; j++)
                    assert_memory_equal(l1s_curve_derivs(ca, j), l1s_curve_derivs(cb, j),
                                        n * d * sizeof(double));
                l1s_curve_free(cb);
            }
        l1s_curve_free(ca);
    }
    /* Failures of the sum: kind 0, two chords of 1.5e308 (each finite, their
     * sum is not): NOT_FINITE at the row after the far point; kind 1, a
     * chord of 1e300 and back: the next unit-size chord is lost next to
     * u ~ 2e300, NOT_INCREASING two rows after the far point; kind 2
     * (closed), the last point 1.5e308 away: the closing step makes the
     * period infinite, NOT_FINITE at the last row. */
    static const size_t rows[] = {1, 16384, 30000, 49998};
    for (int kind = 0; kind < 3; kind++)
        for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
            size_t i = kind == 2 ? n - 1 : rows[k];
            memcpy(bad, pts, n * d * sizeof(double));
            bad[i * d] += kind == 1 ? 1e300 : 1.5e308;
            size_t want_row = kind == 0 ? i + 1 : kind == 1 ? i + 2 : n - 1;
            l1s_status want = kind == 1 ? L1S_ERR_NOT_INCREASING : L1S_ERR_NOT_FINITE;
            for (int e = 0; e < 2; e++)
                for (int t = 2; t <= 3; t++) {
                    b = a;
                    b.closed = kind == 2;
                    b.engine = engines[e];
                    b.threads = t;
                    l1s_report rb;
                    assert_int_equal(l1s_fit_curve(n, d, bad, NULL, &b, u2, o2, &rb), want);
                    assert_int_equal(rb.index, want_row);
                    assert_int_equal(rb.column, 0);
                    l1s_curve *cb = NULL;
                    assert_int_equal(l1s_curve_fit(&cb, n, d, bad, NULL, &b, &rb), want);
                    assert_null(cb);
                    assert_int_equal(rb.index, want_row);
                    /* A null output: still the sum's failure first. */
                    assert_int_equal(l1s_fit_curve(n, d, bad, NULL, &b, u2, NULL, &rb), want);
                    assert_int_equal(rb.index, want_row);
                }
            if (kind == 2)
                break;
        }
    free(pts);
    free(bad);
    free(u1);
    free(u2);
    free(o1);
    free(o2);
}

/* Every pipeline worker is joined when the call returns: with pin, its
 * own pthreads; without, its workers are an OpenMP team, whose threads
 * libgomp keeps for the next region (as the batch engine's), so after a
 * first call of the same size the thread count must not grow. */
static void test_pipeline_joins(void **state)
{
    (void)state;
    eng_rng r = {8};
    problem p;
    problem_make(&p, &r, ENG_WALK, 3000, 2, 3, 0, L1S_FRAME_LOCAL);
    int cold = eng_thread_count();
    assert_int_equal(l1s_engine_pipeline(&p.s, 3, p.pts, p.out, 8, 16, 0), L1S_OK);
    int before = eng_thread_count();
    assert_true(before >= cold && before <= cold + 7);
    assert_true(before >= 1);
    for (int k = 0; k < 20; k++) {
        assert_int_equal(l1s_engine_pipeline(&p.s, 3, p.pts, p.out, 8, 16, k % 2), L1S_OK);
        assert_int_equal(eng_wait_thread_count(before), before);
    }
    assert_memory_equal(p.out, p.ref, 3 * 3000 * 2 * sizeof(double));
    problem_free(&p);
}

/* Bad arguments fail with a status, never a crash. */
static void test_arguments(void **state)
{
    (void)state;
    double du[2] = {1, 1}, pts[3] = {0, 1, 0}, out[3];
    l1s_seq s = {3, 1, du, 0, L1S_FRAME_AXES, NULL};
    assert_int_equal(l1s_engine_batch(NULL, 1, pts, out, 2, 1), L1S_ERR_NULL);
    assert_int_equal(l1s_engine_batch(&s, 1, NULL, out, 2, 1), L1S_ERR_NULL);
    assert_int_equal(l1s_engine_pipeline(&s, 1, pts, NULL, 2, 1, 0), L1S_ERR_NULL);
    assert_int_equal(l1s_engine_batch(&s, 0, pts, out, 2, 1), L1S_ERR_ORDER);
    l1s_seq one = {1, 1, du, 0, L1S_FRAME_AXES, NULL};
    assert_int_equal(l1s_engine_batch(&one, 1, pts, out, 2, 1), L1S_ERR_TOO_FEW);
    assert_int_equal(l1s_engine_pipeline(&one, 1, pts, out, 2, 1, 0), L1S_ERR_TOO_FEW);
    assert_int_equal(l1s_engine_pipeline(&s, L1S_MAX_ORDER + 1, pts, out, 2, 1, 0), L1S_ERR_ORDER);
    /* threads < 1 and chunk 0 fall back to 1. */
    double ref[3];
    assert_int_equal(l1s_engine_serial(&s, 1, pts, ref), L1S_OK);
    assert_int_equal(l1s_engine_batch(&s, 1, pts, out, 0, 0), L1S_OK);
    assert_memory_equal(out, ref, sizeof ref);
    memset(out, 0, sizeof out);
    assert_int_equal(l1s_engine_pipeline(&s, 1, pts, out, -3, 0, 0), L1S_OK);
    assert_memory_equal(out, ref, sizeof ref);
}

int main(void)
{
    eng_watchdog(300);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matrix_open),
        cmocka_unit_test(test_matrix_closed),
        cmocka_unit_test(test_short_sequences),
        cmocka_unit_test(test_large),
        cmocka_unit_test(test_fit_api),
        cmocka_unit_test(test_pipeline_joins),
        cmocka_unit_test(test_arguments),
        cmocka_unit_test(test_steps_from_x),
        cmocka_unit_test(test_front_end_team),
        cmocka_unit_test(test_params_team),
        cmocka_unit_test(test_front_end_sum_overlap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
