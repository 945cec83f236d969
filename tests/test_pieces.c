/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Pieces (corners and dropouts): the cutting rules of l1s_split_pieces
 * against hand-written piece lists; the turning angle against acos of the
 * long double dot product; G0 at a corner (the corner interpolated, both
 * pieces straight where the input is, measured on dense samples against the
 * input's own lines) where the uncut fit bends; l1s_fit_piece bit-identical
 * (memcmp) to fitting the piece's rows as an array of their own, on every
 * engine and thread count; the stream's deliveries bit-identical to the
 * pieces fitted one by one, in input order, whatever the batch sizes.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "engine_support.h"
#include "l1spline/l1spline.h"

#define DEG (3.14159265358979323846 / 180.0)

static l1s_options opts(int order, double angle_deg, int gaps, double dist)
{
    l1s_options o;
    l1s_options_init(&o);
    o.order = order;
    o.corner_angle = angle_deg * DEG;
    o.gaps = gaps;
    o.gap_distance = dist;
    return o;
}

typedef struct want {
    size_t first, count;
    int closed, corner;
} want;

/* Splits and compares with the expected list. */
static void expect_split(size_t n, size_t d, const double *p, const l1s_options *o, size_t nwant,
                         const want *w, size_t skipped)
{
    size_t count = 99, skip = 99;
    /* A first call with capacity 0 sizes the array. */
    assert_int_equal(l1s_split_pieces(n, d, p, o, 0, NULL, &count, &skip, NULL), L1S_OK);
    assert_int_equal(count, nwant);
    l1s_piece got[32];
    assert_true(nwant <= 32);
    assert_int_equal(l1s_split_pieces(n, d, p, o, 32, got, &count, &skip, NULL), L1S_OK);
    assert_int_equal(count, nwant);
    assert_int_equal(skip, skipped);
    for (size_t i = 0; i < nwant; i++) {
        if (got[i].first != w[i].first || got[i].count != w[i].count ||
            got[i].closed != w[i].closed || got[i].corner != w[i].corner)
            print_message("piece %zu: got %zu+%zu c%d k%d, want %zu+%zu c%d k%d\n", i, got[i].first,
                          got[i].count, got[i].closed, got[i].corner, w[i].first, w[i].count,
                          w[i].closed, w[i].corner);
        assert_int_equal(got[i].first, w[i].first);
        assert_int_equal(got[i].count, w[i].count);
        assert_int_equal(got[i].closed, w[i].closed);
        assert_int_equal(got[i].corner, w[i].corner);
    }
}

static void test_split_corners(void **state)
{
    (void)state;
    /* An L: the corner at row 2 (90 degrees) ends piece 0 and starts piece 1. */
    static const double L[] = {0, 0, 1, 0, 2, 0, 2, 1, 2, 2};
    l1s_options o = opts(1, 30, 0, 0);
    expect_split(5, 2, L, &o, 2, (const want[]){{0, 3, 0, 0}, {2, 3, 0, 1}}, 0);
    /* A threshold above the angle: one piece. */
    o = opts(1, 90.0001, 0, 0);
    expect_split(5, 2, L, &o, 1, (const want[]){{0, 5, 0, 0}}, 0);
    o = opts(1, 89.9, 0, 0);
    expect_split(5, 2, L, &o, 2, (const want[]){{0, 3, 0, 0}, {2, 3, 0, 1}}, 0);
    /* No cutting options: the whole input. */
    o = opts(1, 0, 0, 0);
    expect_split(5, 2, L, &o, 1, (const want[]){{0, 5, 0, 0}}, 0);
    /* Two corners in a row (a U of 4 points): rows 1 and 2. */
    static const double U[] = {0, 1, 0, 0, 1, 0, 1, 1};
    o = opts(1, 45, 0, 0);
    expect_split(4, 2, U, &o, 3, (const want[]){{0, 2, 0, 0}, {1, 2, 0, 1}, {2, 2, 0, 1}}, 0);
    /* A repeated corner (drop_duplicates): the first row of the run is the
     * corner, its repeat goes with the next piece. */
    static const double R[] = {0, 0, 1, 0, 2, 0, 2, 0, 2, 1, 2, 2};
    o = opts(1, 30, 0, 0);
    o.drop_duplicates = 1;
    expect_split(6, 2, R, &o, 2, (const want[]){{0, 3, 0, 0}, {2, 4, 0, 1}}, 0);
    o.drop_duplicates = 0;
    l1s_report rep;
    size_t count;
    assert_int_equal(l1s_split_pieces(6, 2, R, &o, 0, NULL, &count, NULL, &rep), L1S_ERR_DUPLICATE);
    assert_int_equal(rep.index, 3);
    /* A reversal (180 degrees) is a corner at any angle below 180. */
    static const double B[] = {0, 0, 1, 0, 2, 0, 1, 0};
    o = opts(1, 179, 0, 0);
    expect_split(4, 2, B, &o, 2, (const want[]){{0, 3, 0, 0}, {2, 2, 0, 1}}, 0);
}

static void test_split_closed(void **state)
{
    (void)state;
    /* A square of 8 points, corners at rows 0, 2, 4, 6. */
    static const double S[] = {0, 0, 1, 0, 2, 0, 2, 1, 2, 2, 1, 2, 0, 2, 0, 1, 0, 0};
    l1s_options o = opts(2, 30, 0, 0);
    o.closed = 1;
    const want w[] = {{0, 3, 0, 1}, {2, 3, 0, 1}, {4, 3, 0, 1}, {6, 3, 0, 1}};
    expect_split(8, 2, S, &o, 4, w, 0);
    /* With the closing repeat: the same pieces. */
    expect_split(9, 2, S, &o, 4, w, 0);
    /* Corners at rows 2, 4, 6 only (row 0 straight): the piece through the
     * seam is last and starts at row 6. */
    static const double Q[] = {1, 0, 2, 0, 2, 1, 2, 2, 1, 2, 0, 2, 0, 1, 0, 0};
    /* Q: corners at rows 1 (2,0), 3 (2,2), 5 (0,2), 7 (0,0). */
    expect_split(8, 2, Q, &o, 4,
                 (const want[]){{1, 3, 0, 1}, {3, 3, 0, 1}, {5, 3, 0, 1}, {7, 3, 0, 1}}, 0);
    /* No corner (a regular 12-gon turns 30 degrees per point, not above 30). */
    double g[24];
    for (int i = 0; i < 12; i++) {
        g[2 * i] = cos(i * 30 * DEG);
        g[2 * i + 1] = sin(i * 30 * DEG);
    }
    o = opts(1, 31, 0, 0);
    o.closed = 1;
    expect_split(12, 2, g, &o, 1, (const want[]){{0, 12, 1, 0}}, 0);
    /* A NaN row in a closed curve: one open piece through the seam. */
    g[2 * 4] = NAN;
    o.gaps = L1S_GAPS_NAN;
    expect_split(12, 2, g, &o, 1, (const want[]){{5, 11, 0, 0}}, 1);
}

static void test_split_gaps(void **state)
{
    (void)state;
    const double N = NAN;
    /* rows: a b NaN c d e NaN NaN f (f alone: skipped) */
    const double P[] = {0, 0, 1, 0, N, 0, 2, 0, 3, 0, 4, 0, 0, N, N, N, 9, 9};
    l1s_options o = opts(1, 0, L1S_GAPS_NAN, 0);
    expect_split(9, 2, P, &o, 2, (const want[]){{0, 2, 0, 0}, {3, 3, 0, 0}}, 4);
    /* Without gaps a NaN is not finite; an infinity always is. */
    o = opts(1, 0, L1S_GAPS_NONE, 0);
    o.corner_angle = 30 * DEG;
    l1s_report rep;
    size_t count;
    assert_int_equal(l1s_split_pieces(9, 2, P, &o, 0, NULL, &count, NULL, &rep),
                     L1S_ERR_NOT_FINITE);
    assert_int_equal(rep.index, 2);
    double I[] = {0, 0, 1, 0, INFINITY, 0};
    o = opts(1, 0, L1S_GAPS_NAN, 0);
    assert_int_equal(l1s_split_pieces(3, 2, I, &o, 0, NULL, &count, NULL, &rep),
                     L1S_ERR_NOT_FINITE);
    assert_int_equal(rep.index, 2);
    /* Distance: steps 1, 1, 5, 1, 1, 7: cut where the step exceeds 2. */
    static const double X[] = {0, 1, 2, 7, 8, 9, 16};
    o = opts(1, 0, L1S_GAPS_DISTANCE, 2);
    expect_split(7, 1, X, &o, 2, (const want[]){{0, 3, 0, 0}, {3, 3, 0, 0}}, 1);
    o.gap_distance = 5; /* 5 is not further than 5 */
    expect_split(7, 1, X, &o, 1, (const want[]){{0, 6, 0, 0}}, 1);
    /* Nothing left: too few. */
    const double Z[] = {0, N, 1, N};
    o = opts(1, 0, L1S_GAPS_NAN, 0);
    assert_int_equal(l1s_split_pieces(4, 1, Z, &o, 0, NULL, &count, NULL, &rep), L1S_ERR_TOO_FEW);
    /* Functional data: NaN in x or y, x steps; corners refused. */
    const double fx[] = {0, 1, 2, N, 4, 5, 10, 11};
    const double fy[] = {0, 1, 0, 1, 0, N, 0, 1};
    size_t skip;
    l1s_piece got[8];
    o = opts(1, 0, L1S_GAPS_DISTANCE, 3);
    assert_int_equal(l1s_split_pieces_functional(8, 1, fx, fy, &o, 8, got, &count, &skip, NULL),
                     L1S_OK);
    assert_int_equal(count, 2);
    assert_int_equal(got[0].first, 0);
    assert_int_equal(got[0].count, 3);
    assert_int_equal(got[1].first, 6);
    assert_int_equal(got[1].count, 2);
    assert_int_equal(skip, 3); /* NaN x, NaN y, the lone x = 4 */
    o.corner_angle = DEG;
    assert_int_equal(l1s_split_pieces_functional(8, 1, fx, fy, &o, 8, got, &count, &skip, NULL),
                     L1S_ERR_ARG);
}

static void test_options(void **state)
{
    (void)state;
    l1s_options o, out;
    const double bad_angle[] = {-1e-300, 3.1415926535897936, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++) {
        o = opts(1, 0, 0, 0);
        o.corner_angle = bad_angle[i];
        assert_int_equal(l1s_options_check(&o, &out), L1S_ERR_ARG);
    }
    o = opts(1, 0, 0, 0);
    o.corner_angle = 3.14159265358979323846;
    assert_int_equal(l1s_options_check(&o, &out), L1S_OK);
    o = opts(1, 0, 3, 0);
    assert_int_equal(l1s_options_check(&o, &out), L1S_ERR_ARG);
    o = opts(1, 0, -1, 0);
    assert_int_equal(l1s_options_check(&o, &out), L1S_ERR_ARG);
    const double bad_dist[] = {0, -1, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++) {
        o = opts(1, 0, L1S_GAPS_DISTANCE, bad_dist[i]);
        assert_int_equal(l1s_options_check(&o, &out), L1S_ERR_ARG);
    }
    o = opts(1, 0, L1S_GAPS_NAN, 0); /* the distance matters only for DISTANCE */
    assert_int_equal(l1s_options_check(&o, &out), L1S_OK);
    /* An older, shorter struct: the new fields take their defaults. */
    l1s_options_init(&o);
    o.struct_size = offsetof(l1s_options, corner_angle);
    o.corner_angle = -5;
    assert_int_equal(l1s_options_check(&o, &out), L1S_OK);
    assert_true(out.corner_angle == 0 && out.gaps == L1S_GAPS_NONE);
}

/* The turning angle through the pieces it cuts: random triples in R^3,
 * thresholds just below and above acos(a.b / |a||b|) in long double. */
static void test_turn_angle(void **state)
{
    (void)state;
    eng_rng r = {42};
    int checked = 0;
    for (int t = 0; t < 2000; t++) {
        double p[9];
        for (int c = 0; c < 9; c++)
            p[c] = eng_uniform(&r, -1, 1);
        long double dot = 0, na = 0, nb = 0;
        for (int c = 0; c < 3; c++) {
            long double a = (long double)p[3 + c] - p[c], b = (long double)p[6 + c] - p[3 + c];
            dot += a * b, na += a * a, nb += b * b;
        }
        long double cosv = dot / sqrtl(na * nb);
        double ang = (double)acosl(cosv > 1 ? 1 : cosv < -1 ? -1 : cosv);
        if (ang < 1e-3 || ang > 3.14)
            continue;
        size_t count;
        l1s_options lo = opts(1, 0, 0, 0), hi = lo;
        lo.corner_angle = ang * (1 - 1e-9);
        hi.corner_angle = ang * (1 + 1e-9);
        assert_int_equal(l1s_split_pieces(3, 3, p, &lo, 0, NULL, &count, NULL, NULL), L1S_OK);
        assert_int_equal(count, 2);
        assert_int_equal(l1s_split_pieces(3, 3, p, &hi, 0, NULL, &count, NULL, NULL), L1S_OK);
        assert_int_equal(count, 1);
        checked++;
    }
    assert_true(checked > 1500);
}

/* Max distance of the curve over [t0, t1] (dense samples) from the line
 * through a and b (2-D). */
static double off_line(const l1s_curve *c, double t0, double t1, const double a[2],
                       const double b[2])
{
    double ex = b[0] - a[0], ey = b[1] - a[1], len = hypot(ex, ey), worst = 0;
    for (int k = 0; k <= 2000; k++) {
        double t = t0 + (t1 - t0) * k / 2000.0, q[2];
        if (k == 2000)
            t = t1;
        assert_int_equal(l1s_curve_eval(c, 1, &t, 0, q, NULL), L1S_OK);
        double dist = fabs((q[0] - a[0]) * ey - (q[1] - a[1]) * ex) / len;
        worst = dist > worst ? dist : worst;
    }
    return worst;
}

/* An L of 5 + 5 points sharing the corner (4, 0): cut at the corner, both
 * pieces are exactly straight and meet at the corner; uncut, the segments
 * next to the corner bend. */
static void test_corner_g0(void **state)
{
    (void)state;
    double p[18];
    for (int i = 0; i < 5; i++) {
        p[2 * i] = i, p[2 * i + 1] = 0;
        p[2 * (4 + i)] = 4, p[2 * (4 + i) + 1] = i;
    }
    const double a[2] = {0, 0}, corner[2] = {4, 0}, b[2] = {4, 4};
    for (int K = 1; K <= 3; K++) {
        l1s_options o = opts(K, 30, 0, 0);
        l1s_piece pc[4];
        size_t count;
        assert_int_equal(l1s_split_pieces(9, 2, p, &o, 4, pc, &count, NULL, NULL), L1S_OK);
        assert_int_equal(count, 2);
        double u0 = 0, ends[2] = {0, 0};
        l1s_curve *c[2];
        for (int k = 0; k < 2; k++) {
            double u[5], D[(L1S_MAX_ORDER + 1) * 10];
            l1s_report rep;
            assert_int_equal(l1s_fit_piece(9, 2, p, &pc[k], u0, &o, u, D + 10, &rep), L1S_OK);
            assert_int_equal(rep.points, 5);
            memcpy(D, p + 2 * pc[k].first, 10 * sizeof(double));
            assert_int_equal(l1s_curve_from_derivs(&c[k], 5, 2, K, 0, u, 0, D), L1S_OK);
            ends[k] = u[0];
            u0 = u[4];
        }
        /* Parameters continue: piece 1 starts at the corner's u = 4. */
        assert_true(ends[0] == 0 && ends[1] == 4);
        /* The corner is interpolated by both pieces. */
        double q0[2], q1[2], t0 = 4;
        assert_int_equal(l1s_curve_eval(c[0], 1, &t0, 0, q0, NULL), L1S_OK);
        assert_int_equal(l1s_curve_eval(c[1], 1, &t0, 0, q1, NULL), L1S_OK);
        assert_true(q0[0] == 4 && q0[1] == 0 && q1[0] == 4 && q1[1] == 0);
        assert_true(off_line(c[0], 0, 4, a, corner) < 1e-12);
        assert_true(off_line(c[1], 4, 8, corner, b) < 1e-12);
        l1s_curve_free(c[0]);
        l1s_curve_free(c[1]);
        /* Uncut: the segment before the corner leaves its line. */
        l1s_curve *whole;
        o.corner_angle = 0;
        assert_int_equal(l1s_curve_fit(&whole, 9, 2, p, NULL, &o, NULL), L1S_OK);
        assert_true(off_line(whole, 3, 4, a, corner) > 0.05);
        l1s_curve_free(whole);
    }
}

/* A random polyline with corners, NaN rows and far jumps. */
static void hostile_curve(eng_rng *r, size_t n, size_t d, double *p, size_t rate)
{
    if (rate < 100) {
        eng_curve(r, ENG_SMOOTH, n, d, p);
    } else { /* a helix of small steps: no corner of its own */
        double t = 0;
        for (size_t i = 0; i < n; i++, t += eng_uniform(r, 0.01, 0.05))
            for (size_t c = 0; c < d; c++)
                p[i * d + c] = c == 0 ? cos(t) : c == 1 ? sin(t) : 0.1 * t;
    }
    for (size_t i = 0; i < n; i++) {
        size_t k = eng_below(r, 10 * rate);
        if (k == 0)
            p[i * d + eng_below(r, d)] = NAN;
        else if (k == 1)
            for (size_t c = 0; c < d; c++)
                p[i * d + c] += 50; /* a jump there and back */
        else if (k < 5 && i > 0)
            for (size_t c = 0; c < d; c++)
                p[i * d + c] = p[(i - 1) * d + c] + eng_uniform(r, -1, 1); /* a kink */
    }
}

typedef struct item {
    size_t piece, row;
    double u;
    double *D; /* (K + 1) x d or NULL */
} item;

typedef struct list {
    size_t count, cap, d;
    int order;
    item *it;
    const l1s_stream *st;
    int bad;
} list;

static void list_add(list *l, size_t piece, size_t row, double u, const double *D)
{
    assert_true(l->count < l->cap);
    size_t w = ((size_t)l->order + 1) * l->d;
    item *t = &l->it[l->count++];
    *t = (item){piece, row, u, NULL};
    if (D) {
        t->D = malloc(w * sizeof(double));
        assert_non_null(t->D);
        memcpy(t->D, D, w * sizeof(double));
    }
}

static void list_free(list *l)
{
    for (size_t i = 0; i < l->count; i++)
        free(l->it[i].D);
    free(l->it);
}

static int on_point(void *user, size_t index, double u, const double *derivs)
{
    list *l = user;
    size_t piece, row;
    if (index != l->count || l1s_stream_current(l->st, &piece, &row) != L1S_OK ||
        (derivs == NULL) != (piece == SIZE_MAX)) {
        l->bad = 1;
        return 1;
    }
    list_add(l, piece, row, u, derivs);
    return 0;
}

static int nan_row(const double *p, size_t d)
{
    for (size_t c = 0; c < d; c++)
        if (isnan(p[c]))
            return 1;
    return 0;
}

/* Rows [from, to) in no piece, as the stream hands them: every one but a
 * repeat of the row before it. */
static void add_loose(list *l, const double *p, size_t d, size_t from, size_t to)
{
    for (size_t q = from; q < to; q++)
        if (q == 0 || nan_row(p + q * d, d) || nan_row(p + (q - 1) * d, d) ||
            memcmp(p + q * d, p + (q - 1) * d, d * sizeof(double)) != 0)
            list_add(l, SIZE_MAX, q, NAN, NULL);
}

/* The pieces fitted one by one with l1s_fit_piece, in the stream's order. */
static void expected(list *l, size_t n, size_t d, const double *p, const l1s_options *o,
                     size_t *npieces)
{
    size_t count, K = (size_t)o->order;
    assert_int_equal(l1s_split_pieces(n, d, p, o, 0, NULL, &count, NULL, NULL), L1S_OK);
    l1s_piece *pc = malloc(count * sizeof *pc);
    double *u = malloc(n * sizeof(double)), *D = malloc(K * n * d * sizeof(double));
    double *row = malloc((K + 1) * d * sizeof(double));
    size_t *kept = malloc(n * sizeof(size_t));
    assert_true(pc && u && D && row && kept);
    assert_int_equal(l1s_split_pieces(n, d, p, o, count, pc, &count, NULL, NULL), L1S_OK);
    size_t at = 0;
    double u0 = 0;
    for (size_t k = 0; k < count; k++) {
        add_loose(l, p, d, at, pc[k].first);
        l1s_report rep;
        if (!pc[k].corner)
            u0 = 0;
        assert_int_equal(l1s_fit_piece(n, d, p, &pc[k], u0, o, u, D, &rep), L1S_OK);
        size_t nk;
        assert_int_equal(l1s_kept_rows(pc[k].count, d, p + pc[k].first * d, o, kept, &nk), L1S_OK);
        assert_int_equal(nk, rep.points);
        for (size_t i = 0; i < rep.points; i++) {
            size_t src = pc[k].first + kept[i];
            memcpy(row, p + src * d, d * sizeof(double));
            for (size_t j = 1; j <= K; j++)
                memcpy(row + j * d, D + (j - 1) * rep.points * d + i * d, d * sizeof(double));
            list_add(l, k, src, u[i], row);
        }
        u0 = u[rep.points - 1];
        at = pc[k].first + pc[k].count;
    }
    add_loose(l, p, d, at, n);
    *npieces = count;
    free(pc), free(u), free(D), free(row), free(kept);
}

static void same_lists(const list *a, const list *b)
{
    assert_int_equal(a->count, b->count);
    size_t w = ((size_t)a->order + 1) * a->d;
    for (size_t i = 0; i < a->count; i++) {
        const item *x = &a->it[i], *y = &b->it[i];
        assert_int_equal(x->piece, y->piece);
        assert_int_equal(x->row, y->row);
        assert_true((x->D == NULL) == (y->D == NULL));
        if (x->D) {
            assert_memory_equal(&x->u, &y->u, sizeof(double));
            assert_memory_equal(x->D, y->D, w * sizeof(double));
        }
    }
}

static void test_stream_matches_pieces(void **state)
{
    (void)state;
    eng_rng r = {7};
    for (int trial = 0; trial < 60; trial++) {
        size_t d = 1 + eng_below(&r, 3), n = 5 + eng_below(&r, 300);
        int K = 1 + (int)eng_below(&r, 3);
        double *p = malloc(n * d * sizeof(double));
        assert_non_null(p);
        hostile_curve(&r, n, d, p, 4);
        l1s_options o = opts(K, trial % 3 == 2 ? 0 : 20 + (double)eng_below(&r, 60),
                             trial % 3 == 1 ? L1S_GAPS_NAN : L1S_GAPS_DISTANCE, 10);
        list want = {0, 3 * n, d, K, calloc(3 * n, sizeof(item)), NULL, 0};
        size_t npieces;
        expected(&want, n, d, p, &o, &npieces);
        for (int mode = 0; mode < 3; mode++) {
            list got = {0, 3 * n, d, K, calloc(3 * n, sizeof(item)), NULL, 0};
            l1s_stream *st;
            assert_int_equal(l1s_stream_create(&st, d, &o, on_point, &got), L1S_OK);
            got.st = st;
            size_t i = 0;
            while (i < n) {
                size_t k = mode == 0 ? 1 : mode == 2 ? n : 1 + eng_below(&r, 40);
                k = k > n - i ? n - i : k;
                assert_int_equal(l1s_stream_push(st, k, p + i * d), L1S_OK);
                i += k;
            }
            assert_int_equal(l1s_stream_finish(st), L1S_OK);
            assert_false(got.bad);
            assert_int_equal(l1s_stream_current(st, NULL, NULL), L1S_ERR_STATE);
            same_lists(&got, &want);
            l1s_stream_free(st);
            list_free(&got);
        }
        if (trial == 0)
            print_message("trial 0: n %zu, %zu pieces, %zu deliveries\n", n, npieces, want.count);
        list_free(&want);
        free(p);
    }
}

/* Repeated points in a stream with pieces: dropped as in l1s_fit_piece. */
static void test_stream_repeats(void **state)
{
    (void)state;
    const double N = NAN;
    const double p[] = {0, 0, 1, 0, 2, 0, 2, 0, 2, 1, 2, 2, N,
                        N, 5, 5, 5, 5, N, 0, 7, 0, 8, 0, 9, 0};
    size_t n = sizeof p / sizeof p[0] / 2;
    l1s_options o = opts(2, 30, L1S_GAPS_NAN, 0);
    o.drop_duplicates = 1;
    list want = {0, 64, 2, 2, calloc(64, sizeof(item)), NULL, 0};
    size_t npieces;
    expected(&want, n, 2, p, &o, &npieces);
    assert_int_equal(npieces, 3);
    list got = {0, 64, 2, 2, calloc(64, sizeof(item)), NULL, 0};
    l1s_stream *st;
    assert_int_equal(l1s_stream_create(&st, 2, &o, on_point, &got), L1S_OK);
    got.st = st;
    assert_int_equal(l1s_stream_push(st, n, p), L1S_OK);
    assert_int_equal(l1s_stream_finish(st), L1S_OK);
    same_lists(&got, &want);
    /* 3 + 3 (the corner twice, its repeat dropped), a NaN row, the lone
     * (5, 5) once (its repeat dropped), a NaN row, 3 points. */
    assert_int_equal(got.count, 12);
    l1s_stream_free(st);
    list_free(&got);
    list_free(&want);
    /* All gaps: too few. */
    const double z[] = {N, 0, 1, 1, N, 0};
    list none = {0, 8, 2, 2, calloc(8, sizeof(item)), NULL, 0};
    assert_int_equal(l1s_stream_create(&st, 2, &o, on_point, &none), L1S_OK);
    none.st = st;
    assert_int_equal(l1s_stream_push(st, 3, z), L1S_OK);
    assert_int_equal(l1s_stream_finish(st), L1S_ERR_TOO_FEW);
    assert_int_equal(none.count, 3);
    l1s_stream_free(st);
    list_free(&none);
}

/* Every engine and thread count: the same bits for every piece. */
static void test_engines(void **state)
{
    (void)state;
    eng_rng r = {11};
    size_t n = 20000, d = 3;
    double *p = malloc(n * d * sizeof(double));
    assert_non_null(p);
    hostile_curve(&r, n, d, p, 400); /* pieces of about a thousand points */
    l1s_options base = opts(2, 120, L1S_GAPS_DISTANCE, 10);
    base.engine = L1S_ENGINE_SERIAL;
    list ref = {0, 3 * n, d, 2, calloc(3 * n, sizeof(item)), NULL, 0};
    size_t np;
    expected(&ref, n, d, p, &base, &np);
    print_message("%zu pieces\n", np);
    assert_true(np > 5 && np < 100);
    const l1s_engine eng[] = {L1S_ENGINE_BATCH, L1S_ENGINE_PIPELINE, L1S_ENGINE_AUTO};
    for (int e = 0; e < 3; e++) {
        if ((eng[e] == L1S_ENGINE_BATCH && !l1s_has_feature(L1S_FEATURE_OPENMP)) ||
            (eng[e] == L1S_ENGINE_PIPELINE && !l1s_has_feature(L1S_FEATURE_PIPELINE)))
            continue;
        for (int t = 1; t <= 3; t++) {
            l1s_options o = base;
            o.engine = eng[e];
            o.threads = t;
            o.chunk = (size_t)t * 7;
            list got = {0, 3 * n, d, 2, calloc(3 * n, sizeof(item)), NULL, 0};
            expected(&got, n, d, p, &o, &np);
            same_lists(&got, &ref);
            list_free(&got);
        }
    }
    /* And one piece by hand: its rows as an array of their own. */
    l1s_piece pc[2];
    size_t count;
    assert_int_equal(l1s_split_pieces(n, d, p, &base, 2, pc, &count, NULL, NULL), L1S_OK);
    size_t m = pc[1].count;
    double *copy = malloc(m * d * sizeof(double)), *u1 = malloc(m * sizeof(double)),
           *u2 = malloc(m * sizeof(double)), *D1 = malloc(2 * m * d * sizeof(double)),
           *D2 = malloc(2 * m * d * sizeof(double));
    assert_true(copy && u1 && u2 && D1 && D2);
    memcpy(copy, p + pc[1].first * d, m * d * sizeof(double));
    assert_int_equal(l1s_fit_curve(m, d, copy, NULL, &base, u1, D1, NULL), L1S_OK);
    assert_int_equal(l1s_fit_piece(n, d, p, &pc[1], 0, &base, u2, D2, NULL), L1S_OK);
    assert_memory_equal(u1, u2, m * sizeof(double));
    assert_memory_equal(D1, D2, 2 * m * d * sizeof(double));
    free(copy), free(u1), free(u2), free(D1), free(D2);
    list_free(&ref);
    free(p);
}

/* A closed square cut at its corners: the piece through the seam is the
 * rows gathered in order, fitted as an array of their own. */
static void test_closed_seam(void **state)
{
    (void)state;
    static const double Q[] = {1, 0, 2, 0, 2, 1, 2, 2, 1, 2, 0, 2, 0, 1, 0, 0};
    l1s_options o = opts(2, 30, 0, 0);
    o.closed = 1;
    l1s_piece pc[4];
    size_t count;
    assert_int_equal(l1s_split_pieces(8, 2, Q, &o, 4, pc, &count, NULL, NULL), L1S_OK);
    assert_int_equal(count, 4);
    const double rows[] = {0, 0, 1, 0, 2, 0}; /* rows 7, 0, 1 */
    double u1[3], u2[3], D1[12], D2[12];
    l1s_options open = o;
    open.closed = 0;
    assert_int_equal(l1s_fit_curve(3, 2, rows, NULL, &open, u1, D1, NULL), L1S_OK);
    l1s_report rep;
    assert_int_equal(l1s_fit_piece(8, 2, Q, &pc[3], 0, &o, u2, D2, &rep), L1S_OK);
    assert_memory_equal(u1, u2, sizeof u1);
    assert_memory_equal(D1, D2, sizeof D1);
    /* A piece outside the input is refused. */
    l1s_piece bad = {9, 2, 0, 0};
    assert_int_equal(l1s_fit_piece(8, 2, Q, &bad, 0, &o, u2, D2, &rep), L1S_ERR_ARG);
    assert_int_equal(l1s_fit_piece(8, 2, Q, &pc[0], NAN, &o, u2, D2, &rep), L1S_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_split_corners),
        cmocka_unit_test(test_split_closed),
        cmocka_unit_test(test_split_gaps),
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_turn_angle),
        cmocka_unit_test(test_corner_g0),
        cmocka_unit_test(test_stream_matches_pieces),
        cmocka_unit_test(test_stream_repeats),
        cmocka_unit_test(test_engines),
        cmocka_unit_test(test_closed_seam),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
