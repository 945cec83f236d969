/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline export, cut, measure and sample --extrapolate, run as a user
 * would. The exported B-splines (JSON, .npy) are read back by a parser here
 * and evaluated by de Boor's algorithm in long double, written here from
 * the definition (no Bernstein form, no library call); they must equal
 * `l1spline sample` to 1e-12 of the curve's size. The SVG of an order-1 fit
 * is parsed and its cubic Beziers evaluated by the Bernstein sums, against
 * sample at the segments' parameters; at order 2 every cubic must stay
 * within the stated tolerance of a dense sampling of the curve. cut is
 * checked against sign changes of a dense sampling, measure against the
 * trapezoidal rule and the shoelace formula on one.
 */
#include "test_cli_support.h"

#include <float.h>

static const char *write_csv(const char *name, size_t n, size_t d, const double *p)
{
    size_t cap = n * d * 26 + 16, k = 0;
    char *s = malloc(cap);
    assert_non_null(s);
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < d; c++)
            k += (size_t)snprintf(s + k, cap - k, "%.17g%c", p[i * d + c], c + 1 < d ? ',' : '\n');
    const char *path = tc_write(name, s, k);
    free(s);
    return path;
}

/* Points on a wavy closed-able loop in R^d (d = 2 or 3). */
static double *loop_points(size_t n, size_t d, int closed)
{
    double *p = malloc(n * d * sizeof(double));
    assert_non_null(p);
    for (size_t i = 0; i < n; i++) {
        double a = 6.283185307179586 * (double)i / (double)(closed ? n : n + 3);
        double r = 2 + 0.3 * cos(3 * a) + 0.05 * (double)(i % 3);
        p[i * d] = r * cos(a);
        p[i * d + 1] = r * sin(a);
        if (d == 3)
            p[i * d + 2] = sin(2 * a) + 0.1 * a;
    }
    return p;
}

/* ---- the B-spline read back ---- */

typedef struct bsp {
    int degree;
    size_t dim, nk, nc;
    int closed;
    double *knots, *ctrl;
} bsp;

static void bsp_free(bsp *b)
{
    free(b->knots);
    free(b->ctrl);
}

/* Numbers of a JSON array starting at s ('['), nested arrays flattened. */
static double *json_numbers(const char *s, size_t *count)
{
    assert_int_equal(*s, '[');
    size_t cap = 64, n = 0;
    double *v = malloc(cap * sizeof(double));
    int depth = 0;
    for (const char *p = s;; p++) {
        if (*p == '[')
            depth++;
        else if (*p == ']') {
            if (--depth == 0)
                break;
        } else if (*p == '-' || (*p >= '0' && *p <= '9')) {
            char *end;
            double x = strtod(p, &end);
            assert_true(end > p);
            if (n == cap) {
                double *g = realloc(v, (cap *= 2) * sizeof(double));
                assert_non_null(g);
                v = g;
            }
            v[n++] = x;
            p = end - 1;
        } else {
            assert_true(*p == ',' || *p == ' ' || *p == '\n');
        }
    }
    *count = n;
    return v;
}

static void read_json(const char *path, bsp *b)
{
    char *s = tc_read(path, NULL);
    assert_non_null(s);
    const char *p = strstr(s, "\"degree\": ");
    assert_non_null(p);
    b->degree = atoi(p + 10);
    assert_non_null(p = strstr(s, "\"dim\": "));
    b->dim = (size_t)atoi(p + 7);
    assert_non_null(p = strstr(s, "\"closed\": "));
    b->closed = strncmp(p + 10, "true", 4) == 0;
    assert_non_null(p = strstr(s, "\"knots\": "));
    b->knots = json_numbers(p + 9, &b->nk);
    assert_non_null(p = strstr(s, "\"control_points\": "));
    size_t m;
    b->ctrl = json_numbers(p + 18, &m);
    assert_int_equal(m % b->dim, 0);
    b->nc = m / b->dim;
    assert_int_equal(b->nk, b->nc + (size_t)b->degree + 1);
    free(s);
}

static void read_npy_bsp(const char *path, bsp *b)
{
    size_t len;
    char *s = tc_read(path, &len);
    assert_non_null(s);
    assert_memory_equal(s, "\x93NUMPY\x01\x00", 8);
    size_t hl = (size_t)(unsigned char)s[8] | (size_t)(unsigned char)s[9] << 8;
    assert_int_equal((10 + hl) % 64, 0);
    char *hdr = strndup(s + 10, hl);
    assert_non_null(strstr(hdr, "'descr': '<f8'"));
    size_t total;
    char *sh = strstr(hdr, "'shape': (");
    assert_non_null(sh);
    assert_int_equal(sscanf(sh, "'shape': (%zu,)", &total), 1);
    free(hdr);
    assert_int_equal(len, 10 + hl + total * 8);
    double *v = malloc(total * 8);
    memcpy(v, s + 10 + hl, total * 8);
    free(s);
    b->degree = (int)v[0];
    b->dim = (size_t)v[1];
    b->closed = v[2] != 0;
    b->nk = (size_t)v[3];
    b->nc = (size_t)v[4];
    assert_int_equal(total, 5 + b->nk + b->nc * b->dim);
    b->knots = malloc(b->nk * 8);
    b->ctrl = malloc(b->nc * b->dim * 8);
    memcpy(b->knots, v + 5, b->nk * 8);
    memcpy(b->ctrl, v + 5 + b->nk, b->nc * b->dim * 8);
    free(v);
}

/* de Boor's algorithm at t, in long double, on the knot span that holds t
 * (the last non-empty one for t at or beyond the end, the first for t
 * before the start: the end polynomials continued). */
static void de_boor(const bsp *b, double t, long double *out)
{
    int p = b->degree;
    size_t span = (size_t)p;
    while (span + 1 < b->nc && b->knots[span + 1] <= t)
        span++;
    long double dpt[34 * 4] = {0};
    assert_true(b->dim <= 4 && p <= 33);
    for (int j = 0; j <= p; j++)
        for (size_t c = 0; c < b->dim; c++)
            dpt[(size_t)j * b->dim + c] = b->ctrl[(span - (size_t)p + (size_t)j) * b->dim + c];
    for (int r = 1; r <= p; r++)
        for (int j = p; j >= r; j--) {
            size_t i = span - (size_t)p + (size_t)j;
            long double lo = b->knots[i], hi = b->knots[i + (size_t)p + 1 - (size_t)r];
            long double a = ((long double)t - lo) / (hi - lo);
            for (size_t c = 0; c < b->dim; c++)
                dpt[(size_t)j * b->dim + c] =
                    (1 - a) * dpt[(size_t)(j - 1) * b->dim + c] + a * dpt[(size_t)j * b->dim + c];
        }
    for (size_t c = 0; c < b->dim; c++)
        out[c] = dpt[(size_t)p * b->dim + c];
}

/* sample --at the parameters t of the input (with extra args); the table
 * back. */
static void sample_at(const char *input, const double *t, size_t m, const char *const *extra,
                      tc_table *tab)
{
    size_t cap = m * 26 + 1, k = 0;
    char *s = malloc(cap);
    for (size_t i = 0; i < m; i++)
        k += (size_t)snprintf(s + k, cap - k, "%.17g\n", t[i]);
    const char *at = tc_write("at.txt", s, k);
    free(s);
    const char *args[24] = {"sample", "--at", at, "-q"};
    size_t n = 4;
    for (; extra && *extra; extra++)
        args[n++] = *extra;
    args[n++] = input;
    args[n] = NULL;
    tc_result r;
    tc_run_io(&r, NULL, NULL, args);
    if (r.status != 0)
        print_error("%s", r.err);
    assert_int_equal(r.status, 0);
    tc_parse_csv(r.out, tab);
    tc_free(&r);
}

/* The curve's size: the largest |coordinate| of the data. */
static double scale_of(const double *p, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s = fabs(p[i]) > s ? fabs(p[i]) : s;
    return s;
}

/* Exports input with the fit options, reads the B-spline back (JSON or
 * .npy), checks it against sample at 301 parameters over the domain. */
static void round_trip(const char *input, const char *out_name, const char *const *fit,
                       double scale, int functional)
{
    const char *out = tc_path(out_name);
    const char *args[24] = {"export", "-q", "-o", out};
    size_t n = 4;
    for (const char *const *f = fit; f && *f; f++)
        args[n++] = *f;
    args[n++] = input;
    args[n] = NULL;
    tc_result r;
    tc_run_io(&r, NULL, NULL, args);
    if (r.status != 0)
        print_error("%s", r.err);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    tc_free(&r);
    bsp b;
    if (strstr(out_name, ".json"))
        read_json(out, &b);
    else
        read_npy_bsp(out, &b);
    double a = b.knots[0], e = b.knots[b.nk - 1];
    enum { M = 301 };
    double t[M];
    for (int k = 0; k < M; k++)
        t[k] = k + 1 == M ? e : a + (e - a) * k / (M - 1);
    tc_table tab;
    sample_at(input, t, M, fit, &tab);
    assert_int_equal(tab.rows, M);
    size_t d = functional ? b.dim - 1 : b.dim;
    assert_int_equal(tab.cols, 1 + d);
    for (int k = 0; k < M; k++) {
        long double p[4];
        de_boor(&b, t[k], p);
        for (size_t c = 0; c < b.dim; c++) {
            /* Functional: the graph, x first. */
            double want = functional ? (c == 0 ? t[k] : tab.v[k * tab.cols + c])
                                     : tab.v[k * tab.cols + 1 + c];
            double err = (double)fabsl(p[c] - want);
            if (!(err <= 1e-12 * scale))
                fail_msg("%s: t = %.17g coord %zu: de Boor %.17Lg, sample %.17g", out_name, t[k], c,
                         p[c], want);
        }
    }
    tc_table_free(&tab);
    bsp_free(&b);
}

static void test_json_npy_round_trip(void **state)
{
    (void)state;
    for (size_t d = 2; d <= 3; d++)
        for (int closed = 0; closed <= 1; closed++) {
            size_t n = 37;
            double *p = loop_points(n, d, closed);
            const char *in = write_csv("loop.csv", n, d, p);
            double scale = scale_of(p, n * d);
            static const char *const orders[] = {"1", "2", "3"};
            for (int k = 0; k < 3; k++) {
                const char *fit[] = {"--order", orders[k], closed ? "--closed" : NULL, NULL};
                round_trip(in, "c.json", fit, scale, 0);
                round_trip(in, "c.npy", fit, scale, 0);
            }
            free(p);
        }
}

static void test_functional_graph(void **state)
{
    (void)state;
    size_t n = 25;
    double *xy = malloc(2 * n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
        xy[2 * i] = (double)i + 0.3 * (double)(i % 4);
        xy[2 * i + 1] = sin(0.5 * (double)i) + (i > 12 ? 1.0 : 0.0);
    }
    const char *in = write_csv("fn.csv", n, 2, xy);
    const char *fit[] = {"--functional", "--order", "2", NULL};
    round_trip(in, "f.json", fit, scale_of(xy, 2 * n), 1);
    free(xy);
}

/* The numbers of an SVG path's d attribute after its first 'M'. */
static double *svg_path(const char *svg, size_t *count, int *closed)
{
    const char *p = strstr(svg, " d=\"M");
    assert_non_null(p);
    p += 5;
    size_t cap = 1024, n = 0;
    double *v = malloc(cap * sizeof(double));
    *closed = 0;
    while (*p != '"') {
        if (*p == 'C' || *p == ' ') {
            p++;
            continue;
        }
        if (*p == 'Z') {
            *closed = 1;
            p++;
            continue;
        }
        char *end;
        double x = strtod(p, &end);
        assert_true(end > p);
        if (n == cap) {
            double *g = realloc(v, (cap *= 2) * sizeof(double));
            assert_non_null(g);
            v = g;
        }
        v[n++] = x;
        p = end;
    }
    *count = n;
    return v;
}

/* The local frame an SVG states for curves viewers could not draw, "(x -
 * OX) 2^S and (y - OY) 2^S": 1 and the frame, or 0 (the curve's own
 * coordinates). */
static int svg_local_frame(const char *svg, double *ox, double *oy, int *s)
{
    const char *p = strstr(svg, "the path's coordinates are (x - ");
    if (!p)
        return 0;
    int s2;
    assert_int_equal(
        sscanf(p, "the path's coordinates are (x - %lf) 2^%d and (y - %lf) 2^%d", ox, s, oy, &s2),
        4);
    assert_int_equal(*s, s2);
    return 1;
}

static void test_svg_order1_exact(void **state)
{
    (void)state;
    for (int closed = 0; closed <= 1; closed++) {
        size_t n = 21;
        double *p = loop_points(n, 2, closed);
        const char *in = write_csv("plane.csv", n, 2, p);
        const char *svg = tc_path("plane.svg");
        tc_result r;
        if (closed)
            TC_RUN(&r, "export", "--closed", "-o", svg, in);
        else
            TC_RUN(&r, "export", "-o", svg, in);
        assert_int_equal(r.status, 0);
        tc_free(&r);
        assert_int_not_equal(tc_xml_ok(svg), 0);
        /* The knots' parameters: fit's first column. */
        if (closed)
            TC_RUN(&r, "fit", "--closed", in);
        else
            TC_RUN(&r, "fit", in);
        assert_int_equal(r.status, 0);
        tc_table fitted;
        tc_parse_csv(r.out, &fitted);
        tc_free(&r);
        char *text = tc_read(svg, NULL);
        size_t cnt;
        int z;
        double *v = svg_path(text, &cnt, &z);
        free(text);
        size_t nseg = closed ? n : n - 1;
        assert_int_equal(z, closed);
        assert_int_equal(cnt, 2 + 6 * nseg);
        double period_end = 0;
        if (closed) {
            /* The closing segment ends at u_n = u_{n-1} + |P_0 - P_{n-1}|. */
            double dx = p[0] - p[(n - 1) * 2], dy = p[1] - p[(n - 1) * 2 + 1];
            period_end = fitted.v[(n - 1) * fitted.cols] + sqrt(dx * dx + dy * dy);
        }
        enum { Q = 5 };
        double t[Q * 64];
        assert_true(nseg * Q <= Q * 64);
        for (size_t s = 0; s < nseg; s++) {
            double a = fitted.v[s * fitted.cols];
            double e = s + 1 < n ? fitted.v[(s + 1) * fitted.cols] : period_end;
            for (int q = 0; q < Q; q++)
                t[s * Q + (size_t)q] = a + (e - a) * (q + 0.5) / Q;
        }
        tc_table tab;
        const char *fit[] = {closed ? "--closed" : NULL, NULL};
        sample_at(in, t, nseg * Q, fit, &tab);
        double scale = scale_of(p, 2 * n);
        for (size_t s = 0; s < nseg; s++) {
            const double *b = v + 6 * s; /* b[0..1] the start, then 3 points */
            for (int q = 0; q < Q; q++) {
                /* The local variable of t in the segment (uniform in t). */
                long double x = (q + 0.5L) / Q, y = 1 - x;
                for (int c = 0; c < 2; c++) {
                    long double val = y * y * y * b[c] + 3 * y * y * x * b[2 + c] +
                                      3 * y * x * x * b[4 + c] + x * x * x * b[6 + c];
                    double want = tab.v[(s * Q + (size_t)q) * tab.cols + 1 + (size_t)c];
                    if (!(fabsl(val - want) <= 1e-12L * scale))
                        fail_msg("segment %zu q %d: Bezier %.17Lg, sample %.17g", s, q, val, want);
                }
            }
        }
        tc_table_free(&tab);
        tc_table_free(&fitted);
        free(v);
        free(p);
    }
}

/* Order 2: every cubic's points at 1/4, 1/2, 3/4 lie within the tolerance
 * (plus the dense sampling's own chord error) of the curve. */
static void test_svg_order2_tolerance(void **state)
{
    (void)state;
    size_t n = 15;
    double *p = loop_points(n, 2, 0);
    const char *in = write_csv("plane2.csv", n, 2, p);
    const char *svg = tc_path("plane2.svg");
    tc_result r;
    TC_RUN(&r, "export", "--order", "2", "--svg-tolerance", "1e-4", "-o", svg, in);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "cubic pieces within 0.0001 of the curve"));
    tc_free(&r);
    assert_int_not_equal(tc_xml_ok(svg), 0);
    TC_RUN(&r, "sample", "--order", "2", "--count", "200001", in);
    assert_int_equal(r.status, 0);
    tc_table dense;
    tc_parse_csv(r.out, &dense);
    tc_free(&r);
    char *text = tc_read(svg, NULL);
    assert_non_null(strstr(text, "within 0.0001 of the curve"));
    size_t cnt;
    int z;
    double *v = svg_path(text, &cnt, &z);
    free(text);
    assert_int_equal((cnt - 2) % 6, 0);
    size_t pieces = (cnt - 2) / 6;
    assert_true(pieces >= n - 1);
    /* Ends: the first and last data points. */
    assert_true(fabs(v[0] - p[0]) <= 1e-15 && fabs(v[1] - p[1]) <= 1e-15);
    assert_true(fabs(v[cnt - 2] - p[(n - 1) * 2]) <= 1e-14);
    double worst = 0;
    for (size_t s = 0; s < pieces; s++) {
        const double *b = v + 6 * s;
        for (int q = 1; q <= 3; q++) {
            double x = q / 4.0, y = 1 - x, pt[2];
            for (int c = 0; c < 2; c++)
                pt[c] = y * y * y * b[c] + 3 * y * y * x * b[2 + c] + 3 * y * x * x * b[4 + c] +
                        x * x * x * b[6 + c];
            double best = INFINITY;
            for (size_t k = 0; k < dense.rows; k++) {
                double dx = dense.v[k * 3 + 1] - pt[0], dy = dense.v[k * 3 + 2] - pt[1];
                double dd = dx * dx + dy * dy;
                best = dd < best ? dd : best;
            }
            worst = sqrt(best) > worst ? sqrt(best) : worst;
        }
    }
    /* Samples about 2e-4 apart: within 1e-4 of a sample point, plus the tolerance. */
    assert_true(worst <= 1e-4 + 2e-4);
    tc_table_free(&dense);
    free(v);
    free(p);
}

/* Coordinates near 1e17 (steps of 16 between doubles): no cubic can be
 * closer to the curve than that rounding, so the SVG check discounts it
 * (with the default tolerance, 1e-6 of the drawing's size, every segment
 * failed with "needs more than 4096 cubic pieces"); the path stays within
 * a few such steps of the curve, whatever the tolerance. */
static void test_svg_large_offset(void **state)
{
    (void)state;
    size_t n = 15;
    double *p = loop_points(n, 2, 0);
    for (size_t i = 0; i < 2 * n; i++)
        p[i] = 1e17 + 4096.0 * p[i];
    const char *in = write_csv("far.csv", n, 2, p);
    const char *svg = tc_path("far.svg");
    tc_result r;
    TC_RUN(&r, "export", "--order", "2", "-o", svg, in);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "cubic pieces within"));
    tc_free(&r);
    TC_RUN(&r, "sample", "--order", "2", "--count", "100001", in);
    assert_int_equal(r.status, 0);
    tc_table dense;
    tc_parse_csv(r.out, &dense);
    tc_free(&r);
    char *text = tc_read(svg, NULL);
    size_t cnt;
    int z, fs;
    double *v = svg_path(text, &cnt, &z), fx, fy;
    /* Offsets of 1e13 times the size: the path is in a stated local frame,
     * mapped back here (exactly: the frame's steps are powers of 2). */
    assert_true(svg_local_frame(text, &fx, &fy, &fs));
    free(text);
    for (size_t i = 0; i < cnt; i++)
        v[i] = (double)((long double)(i % 2 ? fy : fx) + ldexpl(v[i], -fs));
    assert_int_equal((cnt - 2) % 6, 0);
    size_t pieces = (cnt - 2) / 6;
    assert_true(pieces >= n - 1);
    /* In long double relative to 1e17: the Bernstein sums are exact
     * enough there, so what is measured is the path's own error. */
    long double worst = 0;
    for (size_t s = 0; s < pieces; s++) {
        const double *b = v + 6 * s;
        for (int q = 1; q <= 3; q++) {
            long double x = q / 4.0L, y = 1 - x, pt[2];
            for (int c = 0; c < 2; c++)
                pt[c] = y * y * y * ((long double)b[c] - 1e17L) +
                        3 * y * y * x * ((long double)b[2 + c] - 1e17L) +
                        3 * y * x * x * ((long double)b[4 + c] - 1e17L) +
                        x * x * x * ((long double)b[6 + c] - 1e17L);
            long double best = INFINITY;
            for (size_t k = 0; k < dense.rows; k++) {
                long double dx = ((long double)dense.v[k * 3 + 1] - 1e17L) - pt[0];
                long double dy = ((long double)dense.v[k * 3 + 2] - 1e17L) - pt[1];
                long double dd = dx * dx + dy * dy;
                best = dd < best ? dd : best;
            }
            worst = sqrtl(best) > worst ? sqrtl(best) : worst;
        }
    }
    /* Samples about 1 apart (length 7e4); doubles here 16 apart. */
    assert_true(worst <= 4 * 16 + 1);
    TC_RUN(&r, "export", "--order", "2", "--svg-tolerance", "1e-9", "-o", tc_path("far1.svg"), in);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    assert_int_not_equal(tc_xml_ok(tc_path("far1.svg")), 0);
    /* A functional fit with x near 1e17: its parameter is x, so the
     * pieces' parameters round to steps of 16 too (the check compared the
     * cubic at l / 8 of a piece with the curve at the rounded parameter). */
    char fun[40 * 64];
    size_t len = 0;
    for (int i = 0; i < 40; i++)
        len += (size_t)snprintf(fun + len, sizeof fun - len, "%.17g,%.17g\n", 1e17 + 64.0 * i,
                                sin(i / 3.0));
    const char *fin = tc_write_text("farfun.csv", fun);
    const char *fsvg = tc_path("farfun.svg");
    TC_RUN(&r, "export", "--functional", "--order", "2", "-o", fsvg, fin);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    text = tc_read(fsvg, NULL);
    double *fv = svg_path(text, &cnt, &z);
    assert_true(svg_local_frame(text, &fx, &fy, &fs));
    free(text);
    for (size_t i = 0; i < cnt; i++)
        fv[i] = (double)((long double)(i % 2 ? fy : fx) + ldexpl(fv[i], -fs));
    /* Every piece's end is a point of the graph: y(x) at the end's x. */
    char *at = malloc(cnt * 16 + 1);
    assert_non_null(at);
    size_t alen = 0, ends = 0;
    for (size_t k = 0; k + 1 < cnt; k += k == 0 ? 2 : 6) {
        size_t e = k == 0 ? 0 : k + 4;
        if (e + 1 >= cnt)
            break;
        alen += (size_t)snprintf(at + alen, cnt * 16 + 1 - alen, "%.17g\n", fv[e]);
        ends++;
    }
    (void)alen;
    const char *atf = tc_write_text("farfun_at.txt", at);
    free(at);
    TC_RUN(&r, "sample", "--functional", "--order", "2", "--at", atf, fin);
    assert_int_equal(r.status, 0);
    tc_table ys;
    tc_parse_csv(r.out, &ys);
    tc_free(&r);
    assert_int_equal(ys.rows, ends);
    for (size_t k = 0, j = 0; j < ends; k += k == 0 ? 2 : 6, j++) {
        size_t e = k == 0 ? 0 : k + 4;
        assert_true(fabs(fv[e + 1] - ys.v[j * 2 + 1]) <= 1e-12);
    }
    tc_table_free(&ys);
    free(fv);
    tc_table_free(&dense);
    free(v);
    free(p);
}

/* Curves of 1e300 and 1e-3: librsvg drew nothing for either (numbers
 * beyond single precision; a viewBox narrower than 1/256). The viewBox is
 * now about 1000 wide; the 1e-3 curve keeps its own coordinates under the
 * group's transform, the 1e300 one is written in a stated frame. */
static void test_svg_frames(void **state)
{
    (void)state;
    size_t n = 15;
    const double scales[2] = {1e300, 1e-3};
    for (int k = 0; k < 2; k++) {
        double *p = loop_points(n, 2, 1);
        for (size_t i = 0; i < 2 * n; i++)
            p[i] *= scales[k];
        const char *in = write_csv(k ? "milli.csv" : "huge300.csv", n, 2, p);
        const char *svg = tc_path("frame.svg");
        for (int order = 1; order <= 2; order++) {
            tc_result r;
            TC_RUN(&r, "export", "-q", "--closed", "--order", order == 1 ? "1" : "2", "-o", svg,
                   in);
            assert_int_equal(r.status, 0);
            tc_free(&r);
            char *text = tc_read(svg, NULL);
            const char *vb = strstr(text, "viewBox=\"");
            assert_non_null(vb);
            double box[4];
            assert_int_equal(
                sscanf(vb, "viewBox=\"%lf %lf %lf %lf", box, box + 1, box + 2, box + 3), 4);
            assert_true(box[2] > 400 && box[2] < 2100 && box[3] > 400 && box[3] < 2100);
            size_t cnt;
            int z, fs = 0;
            double fx = 0, fy = 0, *v = svg_path(text, &cnt, &z);
            int local = svg_local_frame(text, &fx, &fy, &fs);
            assert_int_equal(local, k == 0);
            if (!local)
                assert_non_null(strstr(text, "<g transform=\"matrix("));
            free(text);
            double worst = 0;
            for (size_t i = 0; i < cnt; i++) {
                if (local) {
                    assert_true(fabs(v[i]) < 1e4);
                    v[i] = (i % 2 ? fy : fx) + ldexp(v[i], -fs);
                }
                worst = fmax(worst, fabs(v[i]));
            }
            /* The path starts at the first point and stays in the curve's
             * range. */
            assert_true(fabs(v[0] - p[0]) <= 1e-15 * scales[k]);
            assert_true(fabs(v[1] - p[1]) <= 1e-15 * scales[k]);
            assert_true(worst < 3 * scales[k]);
            free(v);
        }
        free(p);
    }
}

/* Tiny coordinates overflow the high derivatives (D^K grows as
 * 1/step^(K-1)): the message said only "the coordinates are too large". */
static void test_tiny_overflow_message(void **state)
{
    (void)state;
    size_t n = 12;
    double *p = loop_points(n, 2, 0);
    for (size_t i = 0; i < 2 * n; i++)
        p[i] *= 1e-300;
    const char *in = write_csv("tiny.csv", n, 2, p);
    tc_result r;
    TC_RUN(&r, "export", "--order", "2", "-o", tc_path("tiny2.json"), in);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    TC_RUN(&r, "export", "--order", "5", "-o", tc_path("tiny5.json"), in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "the fit overflows here"));
    assert_non_null(strstr(r.err, "or the steps between points too small"));
    tc_free(&r);
    assert_false(tc_exists(tc_path("tiny5.json")));
    free(p);
}

static void test_errors(void **state)
{
    (void)state;
    size_t n = 12;
    double *p = loop_points(n, 3, 0);
    const char *in = write_csv("e3.csv", n, 3, p);
    tc_result r;
    const char *svg = tc_path("e3.svg");
    TC_RUN(&r, "export", "-o", svg, in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "SVG draws plane curves, this one has 3 coordinates"));
    tc_free(&r);
    assert_false(tc_exists(svg));
    assert_false(tc_temp_left());
    TC_RUN(&r, "export", "-o", tc_path("e3.txt"), in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "cannot tell the format"));
    tc_free(&r);
    TC_RUN(&r, "export", in);
    assert_int_equal(r.status, 2);
    tc_free(&r);
    /* A 4-D curve has no DXF. */
    double *q = tc_walk(9, 4);
    const char *in4 = write_csv("e4.csv", 9, 4, q);
    TC_RUN(&r, "export", "-o", tc_path("e4.dxf"), in4);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "DXF holds curves in 2-D or 3-D"));
    tc_free(&r);
    assert_false(tc_exists(tc_path("e4.dxf")));
    /* To standard output with --export-format. */
    TC_RUN(&r, "export", "--export-format", "json", "-o", "-", in4);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\"dim\": 4"));
    tc_free(&r);
    TC_RUN(&r, "export", "--export-format", "pdf", "-o", "-", in4);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--export-format: expected 'dxf', 'svg', 'json' or 'npy'"));
    tc_free(&r);
    /* A bad input: the usual diagnostic, no output. */
    const char *bad = tc_write_text("bad.csv", "0,0\n1,x\n2,2\n");
    TC_RUN(&r, "export", "-o", tc_path("bad.dxf"), bad);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "bad.csv:2:"));
    tc_free(&r);
    assert_false(tc_exists(tc_path("bad.dxf")));
    free(q);
    free(p);
}

/* sample --extrapolate: extend is the end polynomial (de Boor on the last
 * span of the exported B-spline, continued), clamp the end point, error
 * names the line. */
static void test_sample_extrapolate(void **state)
{
    (void)state;
    size_t n = 14;
    double *p = loop_points(n, 2, 0);
    const char *in = write_csv("x2.csv", n, 2, p);
    double scale = scale_of(p, 2 * n);
    const char *fit[] = {"--order", "2", NULL};
    const char *js = tc_path("x2.json");
    tc_result r;
    TC_RUN(&r, "export", "--order", "2", "-o", js, in);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    bsp b;
    read_json(js, &b);
    double a = b.knots[0], e = b.knots[b.nk - 1];
    double t[6] = {a - 0.7, a - 0.01, e + 1e-9, e + 0.05, e + 0.4, e + 1.3};
    tc_table tab;
    const char *ext[] = {"--order", "2", "--extrapolate", "extend", NULL};
    sample_at(in, t, 6, ext, &tab);
    assert_int_equal(tab.rows, 6);
    for (int k = 0; k < 6; k++) {
        long double ref[4];
        de_boor(&b, t[k], ref);
        /* Rounding grows with the distance from the segment, as
         * (|1 - s| + |s|)^5 at local variable s (about 2 here). */
        for (int c = 0; c < 2; c++)
            assert_true(fabsl(ref[c] - tab.v[k * 3 + 1 + (size_t)c]) <= 1e-10L * scale);
    }
    tc_table_free(&tab);
    const char *cl[] = {"--order", "2", "--extrapolate", "clamp", "--derivs", "1", NULL};
    sample_at(in, t, 6, cl, &tab);
    for (int k = 0; k < 6; k++) {
        const double *end = p + (k < 2 ? 0 : (n - 1) * 2);
        assert_true(tab.v[k * 5 + 1] == end[0] && tab.v[k * 5 + 2] == end[1]);
        assert_true(tab.v[k * 5 + 3] == 0 && tab.v[k * 5 + 4] == 0);
    }
    tc_table_free(&tab);
    const char *at = tc_write_text("out.txt", "0\n-1\n");
    TC_RUN(&r, "sample", "--order", "2", "--at", at, in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "out.txt:2:1: parameter -1 outside the curve's domain"));
    tc_free(&r);
    TC_RUN(&r, "sample", "--extrapolate", "extend", "--by", "arclength", "--at", at, in);
    assert_int_equal(r.status, 2);
    tc_free(&r);
    (void)fit;
    bsp_free(&b);
    free(p);
}

static void test_cut(void **state)
{
    (void)state;
    size_t n = 41;
    double *p = loop_points(n, 3, 0);
    const char *in = write_csv("cut.csv", n, 3, p);
    const double value = 0.25;
    tc_result r;
    TC_RUN(&r, "cut", "--order", "2", "--coord", "z", "--value", "0.25", in);
    assert_int_equal(r.status, 0);
    tc_table cut;
    tc_parse_csv(r.out, &cut);
    tc_free(&r);
    assert_string_equal(cut.header, "kind,t0,t1,x_t0,y_t0,z_t0,x_t1,y_t1,z_t1");
    TC_RUN(&r, "sample", "--order", "2", "--count", "100001", in);
    assert_int_equal(r.status, 0);
    tc_table dense;
    tc_parse_csv(r.out, &dense);
    tc_free(&r);
    size_t changes = 0;
    for (size_t k = 1; k < dense.rows; k++)
        changes += (dense.v[(k - 1) * 4 + 3] - value) * (dense.v[k * 4 + 3] - value) < 0;
    assert_true(changes >= 2);
    assert_int_equal(cut.rows, changes);
    for (size_t k = 0; k < cut.rows; k++) {
        const double *row = cut.v + k * 9;
        assert_true(row[0] == 0 && row[1] == row[2]);
        assert_true(fabs(row[5] - value) <= 1e-12);
        if (k)
            assert_true(row[1] > cut.v[(k - 1) * 9 + 1]);
        /* The crossing lies between the dense samples that straddle it. */
        size_t j = 1;
        while (j < dense.rows && dense.v[j * 4] < row[1])
            j++;
        assert_true(j < dense.rows);
        assert_true((dense.v[(j - 1) * 4 + 3] - value) * (dense.v[j * 4 + 3] - value) <= 0);
    }
    /* A coordinate by index, and a bad one. */
    TC_RUN(&r, "cut", "--order", "2", "--coord", "2", "--value", "0.25", in);
    assert_int_equal(r.status, 0);
    tc_table again;
    tc_parse_csv(r.out, &again);
    assert_int_equal(again.rows, cut.rows);
    tc_table_free(&again);
    tc_free(&r);
    TC_RUN(&r, "cut", "--coord", "w", "--value", "1", in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--coord: expected a value column ('x', 'y', 'z')"));
    tc_free(&r);
    TC_RUN(&r, "cut", "--coord", "z", in);
    assert_int_equal(r.status, 2);
    tc_free(&r);
    /* A straight run lying on the plane is one interval. */
    const char *flat = tc_write_text("flat.csv", "0,1\n1,0\n2,0\n3,0\n4,0\n5,0\n6,1\n7,2\n");
    TC_RUN(&r, "cut", "--coord", "y", "--value", "0", flat);
    assert_int_equal(r.status, 0);
    tc_table fl;
    tc_parse_csv(r.out, &fl);
    tc_free(&r);
    int intervals = 0;
    for (size_t k = 0; k < fl.rows; k++)
        if (fl.v[k * 7] == 1) {
            intervals++;
            assert_true(fl.v[k * 7 + 2] > fl.v[k * 7 + 1]);
            assert_true(fl.v[k * 7 + 4] == 0 && fl.v[k * 7 + 6] == 0);
        }
    assert_int_equal(intervals, 1);
    tc_table_free(&fl);
    tc_table_free(&cut);
    tc_table_free(&dense);
    free(p);
}

/* "name,value" lines: the value of name. */
static double measure_value(const char *out, const char *name)
{
    char key[64];
    snprintf(key, sizeof key, "\n%s,", name);
    const char *p = strstr(out, key);
    assert_non_null(p);
    return strtod(p + strlen(key), NULL);
}

static void test_measure(void **state)
{
    (void)state;
    size_t n = 30;
    double *p = loop_points(n, 2, 1);
    const char *in = write_csv("m.csv", n, 2, p);
    tc_result r;
    TC_RUN(&r, "measure", "--closed", "--order", "2", in);
    assert_int_equal(r.status, 0);
    double area = measure_value(r.out, "area"), len = measure_value(r.out, "length");
    double ix = measure_value(r.out, "integral_x"), end = measure_value(r.out, "end");
    tc_free(&r);
    TC_RUN(&r, "sample", "--closed", "--order", "2", "--count", "200000", in);
    assert_int_equal(r.status, 0);
    tc_table dense;
    tc_parse_csv(r.out, &dense);
    tc_free(&r);
    long double sa = 0, sl = 0, si = 0;
    for (size_t k = 0; k < dense.rows; k++) {
        size_t j = (k + 1) % dense.rows;
        const double *a = dense.v + k * 3, *b = dense.v + j * 3;
        double dt = (j ? b[0] : end) - a[0];
        sa += 0.5L * ((long double)a[1] * b[2] - (long double)b[1] * a[2]);
        sl += hypotl(b[1] - a[1], b[2] - a[2]);
        si += 0.5L * dt * ((long double)a[1] + b[1]);
    }
    assert_true(fabsl(area - sa) <= 1e-8L * fabsl(sa));
    assert_true(fabsl(len - sl) <= 1e-8L * sl);
    assert_true(fabsl(ix - si) <= 1e-8L * len);
    /* A part of an open curve; outside the domain is an error. */
    TC_RUN(&r, "measure", "--from", "0.5", "--to", "1.5", in);
    assert_int_equal(r.status, 0);
    assert_true(measure_value(r.out, "from") == 0.5 && measure_value(r.out, "to") == 1.5);
    assert_null(strstr(r.out, "area"));
    tc_free(&r);
    TC_RUN(&r, "measure", "--from", "-1", in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "not inside the curve's domain"));
    /* The message names the domain's end (it named --from's value). */
    const char *dom = strstr(r.err, "domain [0, ");
    assert_non_null(dom);
    double said = strtod(dom + strlen("domain [0, "), NULL);
    tc_free(&r);
    TC_RUN(&r, "measure", in);
    assert_int_equal(r.status, 0);
    assert_true(said == measure_value(r.out, "end"));
    tc_free(&r);
    tc_table_free(&dense);
    free(p);
}

/* Integrals beyond the range of double: a one-line error and exit 2, no
 * output (measure printed integral_x,nan). */
static void test_measure_overflow(void **state)
{
    (void)state;
    size_t n = 12;
    double *p = loop_points(n, 2, 0);
    for (size_t i = 0; i < 2 * n; i++)
        p[i] *= 1e300;
    const char *in = write_csv("huge.csv", n, 2, p);
    const char *out = tc_path("huge.txt");
    tc_result r;
    TC_RUN(&r, "measure", "-o", out, in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "measure: the integral exceeds the range of double"));
    assert_null(strstr(r.err, "nan"));
    tc_free(&r);
    assert_false(tc_exists(out));
    /* The same points at 1e150 measure fine. */
    for (size_t i = 0; i < 2 * n; i++)
        p[i] *= 1e-150;
    in = write_csv("big.csv", n, 2, p);
    TC_RUN(&r, "measure", in);
    assert_int_equal(r.status, 0);
    assert_true(isfinite(measure_value(r.out, "integral_x")));
    tc_free(&r);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_json_npy_round_trip),
        cmocka_unit_test(test_functional_graph),
        cmocka_unit_test(test_svg_order1_exact),
        cmocka_unit_test(test_svg_order2_tolerance),
        cmocka_unit_test(test_svg_large_offset),
        cmocka_unit_test(test_svg_frames),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_tiny_overflow_message),
        cmocka_unit_test(test_sample_extrapolate),
        cmocka_unit_test(test_cut),
        cmocka_unit_test(test_measure),
        cmocka_unit_test(test_measure_overflow),
    };
    return cmocka_run_group_tests(tests, tc_setup, tc_teardown);
}
