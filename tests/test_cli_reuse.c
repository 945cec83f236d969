/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fit once, use many times: sample, plot, export, cut and measure read a saved fit (the output of
 * fit as CSV, .npy or raw) and give, byte for byte, what they give from the
 * points (functional and parametric, open and closed, K = 1..4, d = 1..3,
 * with derivatives, curvature and arc length); a closed fit ends with its
 * closing repeat, open fits are written as before; malformed fits are one
 * line naming the place, exit 2, no output file. sample --by arclength
 * writes the arc length column, and --step S places samples at exactly
 * k S of arc length, checked against an independent long double
 * Gauss-Legendre length of the Hermite data (curve_ref.c).
 */
#include "test_cli_support.h"

#include "curve_ref.h"

/* Points as CSV with a header (1 + m columns functional, d parametric). */
static const char *write_points(const char *name, const char *header, size_t n, size_t cols,
                                const double *v)
{
    size_t cap = 64 + n * cols * 26;
    char *s = malloc(cap);
    assert_non_null(s);
    size_t k = (size_t)snprintf(s, cap, "%s\n", header);
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < cols; c++)
            k += (size_t)snprintf(s + k, cap - k, "%.17g%c", v[i * cols + c],
                                  c + 1 < cols ? ',' : '\n');
    const char *p = tc_write(name, s, k);
    free(s);
    return p;
}

/* Data of one case: parametric (d coordinates; closed: a loop, with the
 * closing repeat when `repeat`) or functional (x increasing, m values;
 * closed: the last row repeats the first one period on). */
static const char *case_points(int functional, int closed, int repeat, size_t n, size_t d)
{
    char header[64] = "";
    double *v;
    size_t cols = functional ? 1 + d : d;
    if (functional) {
        v = malloc(n * cols * sizeof(double));
        assert_non_null(v);
        double x = 0;
        for (size_t i = 0; i < n; i++) {
            x += 0.25 + tc_uniform();
            v[i * cols] = x;
            for (size_t c = 0; c < d; c++)
                v[i * cols + 1 + c] = closed && i == n - 1 ? v[1 + c] : tc_uniform() * 4 - 2;
        }
        /* The names .npy and raw fits get by default, so that their
         * samples' headers agree. */
        strcpy(header, d == 1 ? "x,y" : "x");
        for (size_t c = 0; c < d && d > 1; c++)
            snprintf(header + strlen(header), sizeof header - strlen(header), ",y%zu", c + 1);
    } else {
        v = tc_walk(n, d);
        if (closed)
            for (size_t i = 0; i < n; i++) { /* a loop: around a circle, jittered */
                double a = 6.283185307179586 * (double)i / (double)n;
                for (size_t c = 0; c < d; c++)
                    v[i * d + c] =
                        (c % 2 ? sin(a) : cos(a)) * (1 + 0.2 * (double)c) + 0.05 * tc_uniform();
            }
        if (closed && repeat)
            memcpy(v + (n - 1) * d, v, d * sizeof(double));
        snprintf(header, sizeof header, "%s", d == 1 ? "x" : d == 2 ? "x,y" : "x,y,z");
    }
    const char *p = write_points("points.csv", header, n, cols, v);
    free(v);
    return p;
}

/* Runs args (NULL-terminated, at most 24) with extra arguments appended. */
static void run_with(tc_result *r, const char *const *args, const char *const *extra)
{
    const char *argv[40];
    size_t k = 0;
    for (size_t i = 0; args[i]; i++)
        argv[k++] = args[i];
    for (size_t i = 0; extra && extra[i]; i++)
        argv[k++] = extra[i];
    argv[k] = NULL;
    tc_run_io(r, NULL, NULL, argv);
}

static void same_output(const tc_result *a, const tc_result *b, const char *what)
{
    if (a->status != 0 || b->status != 0)
        print_error("%s: status %d and %d: %s / %s\n", what, a->status, b->status, a->err, b->err);
    assert_int_equal(a->status, 0);
    assert_int_equal(b->status, 0);
    if (a->out_len != b->out_len || memcmp(a->out, b->out, a->out_len) != 0)
        print_error("%s: the outputs differ:\n%s\n----\n%s\n", what, a->out, b->out);
    assert_int_equal(a->out_len, b->out_len);
    assert_memory_equal(a->out, b->out, a->out_len);
}

/* sample from the points, then from the fit in CSV, .npy and raw: the same
 * bytes, for every mode given. */
static void check_case(int functional, int closed, int repeat, int K, size_t d)
{
    size_t n = closed && !functional ? 23 : 24;
    const char *pts = case_points(functional, closed, repeat, n, d);
    char order[16], derivs[16], rawdim[24];
    snprintf(order, sizeof order, "%d", K);
    snprintf(derivs, sizeof derivs, "%d", K + 1);
    snprintf(rawdim, sizeof rawdim, "%zu", 1 + ((size_t)K + 1) * d);
    const char *shape[4] = {NULL, NULL, NULL, NULL};
    size_t ns = 0;
    if (functional)
        shape[ns++] = "--functional";
    if (closed)
        shape[ns++] = "--closed";
    const char *fcsv = tc_path("fit.csv"), *fnpy = tc_path("fit.npy"), *fraw = tc_path("fit.raw");
    const char *outs[3] = {fcsv, fnpy, fraw};
    tc_result r;
    for (int f = 0; f < 3; f++) {
        const char *args[12] = {"fit", "--order", order, "-o", outs[f], pts};
        run_with(&r, args, shape);
        if (r.status != 0)
            print_error("fit: %s\n", r.err);
        assert_int_equal(r.status, 0);
        tc_free(&r);
    }
    /* Rows: one per point; a closed curve without its repeat gets it. */
    size_t len;
    char *text = tc_read(fcsv, &len);
    tc_table t;
    tc_parse_csv(text, &t);
    free(text);
    assert_int_equal(t.rows, n + (closed && !functional && !repeat ? 1 : 0));
    assert_int_equal(t.cols, 1 + ((size_t)K + 1) * d);
    if (closed) /* the closing repeat: the first row where the period ends */
        for (size_t c = 1; c < t.cols; c++)
            assert_true(tc_same_bits(t.v[(t.rows - 1) * t.cols + c], t.v[c]));
    tc_table_free(&t);

    /* Every mode from the CSV fit; the binary fits (the same values) with
     * the first two. */
    const char *modes[][10] = {
        {"--count", "37", "--derivs", derivs, "--curvature", NULL},
        {"--step", "0.3", "--by", "arclength", "--derivs", "1", "--curvature", NULL},
        {"--count", "29", "--by", "arclength", NULL},
    };
    for (size_t m = 0; m < sizeof modes / sizeof *modes; m++) {
        const char *base[24] = {"sample"};
        size_t k = 1;
        for (size_t i = 0; i < ns; i++)
            base[k++] = shape[i];
        for (size_t i = 0; modes[m][i]; i++)
            base[k++] = modes[m][i];
        tc_result ref, got;
        run_with(&ref, base, (const char *const[]){"--order", order, pts, NULL});
        assert_true(ref.out_len > 0);
        /* CSV: the order from the header, no flag. */
        run_with(&got, base, (const char *const[]){fcsv, NULL});
        same_output(&ref, &got, "csv");
        tc_free(&got);
        if (m >= 2) {
            tc_free(&ref);
            continue;
        }
        run_with(&got, base, (const char *const[]){"--from-fit", "--order", order, fnpy, NULL});
        same_output(&ref, &got, "npy");
        tc_free(&got);
        run_with(
            &got, base,
            (const char *const[]){"--from-fit", "--order", order, "--dim", rawdim, fraw, NULL});
        same_output(&ref, &got, "raw");
        tc_free(&got);
        tc_free(&ref);
    }
}

static void test_sample_bits(void **state)
{
    (void)state;
    for (int functional = 0; functional < 2; functional++)
        for (int closed = 0; closed < 2; closed++)
            for (int K = 1; K <= 4; K++)
                for (size_t d = 1; d <= 3; d++)
                    check_case(functional, closed, 0, K, d);
    /* A closed curve whose input has its closing repeat already. */
    for (int K = 1; K <= 3; K++)
        check_case(0, 1, 1, K, 2);
}

/* plot: the same SVG from the points and from the fit (CSV and .npy). */
static void test_plot_bits(void **state)
{
    (void)state;
    for (int closed = 0; closed < 2; closed++)
        for (int functional = 0; functional < 2; functional++) {
            const char *pts = case_points(functional, closed, 0, 30, functional ? 1 : 2);
            const char *fcsv = tc_path("pfit.csv"), *fnpy = tc_path("pfit.npy");
            const char *shape[3] = {NULL, NULL, NULL};
            size_t ns = 0;
            if (functional)
                shape[ns++] = "--functional";
            if (closed)
                shape[ns++] = "--closed";
            tc_result r, ref, got;
            run_with(&r, (const char *const[]){"fit", "--order", "2", "-o", fcsv, pts, NULL},
                     shape);
            assert_int_equal(r.status, 0);
            tc_free(&r);
            run_with(&r, (const char *const[]){"fit", "--order", "2", "-o", fnpy, pts, NULL},
                     shape);
            assert_int_equal(r.status, 0);
            tc_free(&r);
            const char *base[12] = {"plot", "--curvature", "--compare", "cubic"};
            size_t k = 4;
            for (size_t i = 0; i < ns; i++)
                base[k++] = shape[i];
            run_with(&ref, base, (const char *const[]){"--order", "2", pts, NULL});
            assert_non_null(strstr(ref.out, "</svg>"));
            assert_non_null(strstr(ref.out, "order 2"));
            run_with(&got, base, (const char *const[]){fcsv, NULL});
            same_output(&ref, &got, "plot csv");
            tc_free(&got);
            run_with(&got, base, (const char *const[]){"--from-fit", "--order", "2", fnpy, NULL});
            same_output(&ref, &got, "plot npy");
            tc_free(&got);
            tc_free(&ref);
        }
}

/* export (JSON and .npy B-splines), cut and measure from a saved fit (CSV
 * and .npy): the bytes they give from the points. */
static void test_queries_bits(void **state)
{
    (void)state;
    for (int closed = 0; closed < 2; closed++) {
        const char *pts = case_points(0, closed, 0, 27, 2);
        const char *fcsv = tc_path("qfit.csv"), *fnpy = tc_path("qfit.npy");
        const char *shape[2] = {closed ? "--closed" : NULL, NULL};
        tc_result r, ref, got;
        run_with(&r, (const char *const[]){"fit", "--order", "3", "-o", fcsv, pts, NULL}, shape);
        assert_int_equal(r.status, 0);
        tc_free(&r);
        run_with(&r, (const char *const[]){"fit", "--order", "3", "-o", fnpy, pts, NULL}, shape);
        assert_int_equal(r.status, 0);
        tc_free(&r);
        const char *const cmds[4][6] = {
            {"export", "--export-format", "json", "-o", "-", NULL},
            {"export", "--export-format", "npy", "-o", "-", NULL},
            {"cut", "--coord", "y", "--value", "0.25", NULL},
            {"measure", NULL},
        };
        for (int c = 0; c < 4; c++) {
            const char *base[12];
            size_t k = 0;
            for (size_t i = 0; cmds[c][i]; i++)
                base[k++] = cmds[c][i];
            if (closed)
                base[k++] = "--closed";
            base[k] = NULL;
            run_with(&ref, base, (const char *const[]){"--order", "3", pts, NULL});
            assert_true(ref.out_len > 0);
            run_with(&got, base, (const char *const[]){fcsv, NULL});
            same_output(&ref, &got, cmds[c][0]);
            tc_free(&got);
            run_with(&got, base, (const char *const[]){"--from-fit", "--order", "3", fnpy, NULL});
            same_output(&ref, &got, cmds[c][0]);
            tc_free(&got);
            tc_free(&ref);
        }
    }
}

/* Open fits keep their bytes: one row per point, nothing added, the rows
 * those of the library's fit. */
static void test_open_fit_unchanged(void **state)
{
    (void)state;
    const size_t n = 12, d = 2;
    double *p = tc_walk(n, d);
    memcpy(p + (n - 1) * d, p, d * sizeof(double)); /* ends where it starts: still open */
    const char *pts = write_points("open.csv", "x,y", n, d, p);
    tc_result r;
    TC_RUN(&r, "fit", "--order", "2", pts);
    assert_int_equal(r.status, 0);
    tc_table t;
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.rows, n);
    double u[12], deriv[2 * 12 * 2];
    l1s_options o;
    l1s_options_init(&o);
    o.order = 2;
    assert_int_equal(l1s_fit_curve(n, d, p, NULL, &o, u, deriv, NULL), L1S_OK);
    for (size_t i = 0; i < n; i++) {
        assert_true(tc_same_bits(t.v[i * t.cols], u[i]));
        for (size_t c = 0; c < d; c++)
            assert_true(tc_same_bits(t.v[i * t.cols + 3 + c], deriv[i * d + c]));
    }
    tc_table_free(&t);
    tc_free(&r);
    free(p);
}

/* The reading side: fit never takes its input for a saved fit,
 * --no-from-fit reads a fit's CSV as points, standard input works. */
static void test_recognition(void **state)
{
    (void)state;
    const char *pts = tc_write_text("sq.csv", "x,y\n0,0\n1,0\n1,1\n0,1\n0,2\n");
    const char *fit = tc_path("sq_fit.csv");
    tc_result r, ref;
    TC_RUN(&r, "fit", "-o", fit, pts);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    /* fit: a 5-column table of points (1 + 2 * 5 columns out). */
    TC_RUN(&r, "fit", fit);
    assert_int_equal(r.status, 0);
    tc_table t;
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.cols, 11);
    tc_table_free(&t);
    tc_free(&r);
    /* --no-from-fit: points of 5 coordinates. */
    TC_RUN(&r, "sample", "--no-from-fit", "--count", "3", fit);
    assert_int_equal(r.status, 0);
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.cols, 6);
    assert_string_equal(t.header, "u,u,x,y,d1_x,d1_y");
    tc_table_free(&t);
    tc_free(&r);
    /* From standard input, recognised by the header. */
    TC_RUN(&ref, "sample", "--count", "9", "--derivs", "2", pts);
    TC_RUN_IN(&r, fit, "sample", "--count", "9", "--derivs", "2", "-");
    same_output(&ref, &r, "stdin");
    tc_free(&r);
    tc_free(&ref);
    /* --derivs up to 2K + 1 of the header's K (1 here: 3). */
    TC_RUN(&r, "sample", "--count", "3", "--derivs", "4", fit);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, "l1spline: --derivs: at most 2K+1 = 3 for the saved fit's order 1, "
                               "got 4\n");
    tc_free(&r);
    /* A closed fit read without --closed: read as open, with a note. */
    const char *ring = tc_write_text("ring.csv", "0,0\n1,0\n1,1\n0,1\n");
    const char *ring_fit = tc_path("ring_fit.csv");
    TC_RUN(&r, "fit", "--closed", "-o", ring_fit, ring);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    TC_RUN(&r, "sample", "--count", "3", ring_fit);
    assert_int_equal(r.status, 0);
    tc_expect_err(&r,
                  "%s: the saved fit's last row repeats its first in every column: a closed fit? "
                  "(--closed reads it as one; read as open)",
                  ring_fit);
    tc_free(&r);
    TC_RUN(&r, "sample", "--closed", "--count", "3", ring_fit);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    tc_free(&r);
    /* A header's names with the fit's column count but other names: points. */
    const char *other = tc_write_text("other.csv", "u,x,y,e1_x,e1_y\n0,0,0,1,0\n1,1,0,1,0\n");
    TC_RUN(&r, "sample", "--count", "2", other);
    assert_int_equal(r.status, 0);
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.cols, 6); /* five coordinates */
    tc_table_free(&t);
    tc_free(&r);
}

/* One bad saved fit: status 2, exactly the message, no output file. */
static void expect_bad(const char *const *args, const char *fmt, const char *path)
{
    const char *argv[24];
    size_t k = 0;
    for (; args[k]; k++)
        argv[k] = args[k];
    const char *out = tc_path("never.csv");
    argv[k++] = "-o";
    argv[k++] = out;
    argv[k] = NULL;
    tc_result r;
    tc_run_io(&r, NULL, NULL, argv);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, fmt, path);
    assert_false(tc_exists(out));
    assert_false(tc_temp_left());
    tc_free(&r);
}

static void test_errors(void **state)
{
    (void)state;
    const char *good = tc_write_text("good.csv", "u,x,y,d1_x,d1_y\n"
                                                 "0,0,0,1,0\n"
                                                 "1,1,0,1,0\n"
                                                 "2,1,1,0,1\n"
                                                 "3,0,1,-1,0\n");
    /* The order disagrees with the header's. */
    expect_bad((const char *const[]){"sample", "--order", "2", "--count", "3", good, NULL},
               "%s:1:5: the saved fit's columns hold D^0..D^1 (order 1), not --order 2", good);
    /* --closed without the closing repeat. */
    expect_bad((const char *const[]){"sample", "--closed", "--count", "3", good, NULL},
               "%s:5:3: --closed: a saved closed fit ends with the closing repeat, the first row "
               "again where the period ends (line 2): column 3 is 1 here, 0 there",
               good);
    const char *bad_u = tc_write_text("bad_u.csv", "u,x,y,d1_x,d1_y\n"
                                                   "0,0,0,1,0\n"
                                                   "2,1,0,1,0\n"
                                                   "1,1,1,0,1\n");
    expect_bad((const char *const[]){"plot", bad_u, NULL},
               "%s:4:1: u is not increasing: 1 after 2 on line 3", bad_u);
    const char *nan = tc_write_text("nan.csv", "u,x,y,d1_x,d1_y\n"
                                               "0,0,0,1,0\n"
                                               "1,1,0,nan,0\n");
    tc_result r;
    TC_RUN(&r, "sample", "--count", "3", nan);
    assert_int_equal(r.status, 2);
    char want[512];
    snprintf(want, sizeof want, "l1spline: %s:3:", nan);
    assert_true(strncmp(r.err, want, strlen(want)) == 0); /* the reader's line and field */
    assert_non_null(strstr(r.err, ":3:4:"));
    tc_free(&r);
    const char *one = tc_write_text("one.csv", "u,x,y,d1_x,d1_y\n0,0,0,1,0\n");
    expect_bad((const char *const[]){"sample", "--count", "3", one, NULL},
               "%s:2:1: too few rows: 1 (a saved fit has at least 2)", one);
    /* Headerless: --from-fit needs --order; the columns must fit it. */
    const char *bare = tc_write_text("bare.csv", "0,0,0,1,0\n1,1,0,1,0\n");
    expect_bad((const char *const[]){"sample", "--from-fit", "--count", "3", bare, NULL},
               "%s:1:1: --from-fit: the input does not name its columns: give --order K (the "
               "columns are the parameter, then D^0..D^K)",
               bare);
    expect_bad(
        (const char *const[]){"sample", "--from-fit", "--order", "2", "--count", "3", bare, NULL},
        "%s:1:1: --from-fit: 5 columns are not a fit of order 2 (1 + 3 d: the parameter, then "
        "D^0..D^2 of d coordinates)",
        bare);
    static const double v[12] = {0, 0, 0, 1, 0, 1, 1, 1, 0, 1, 1, 1};
    const char *npy = tc_write_npy("six.npy", "<f8", 1, 2, 6, v);
    expect_bad((const char *const[]){"sample", "--from-fit", "--count", "3", npy, NULL},
               "%s: --from-fit: the input does not name its columns: give --order K (the "
               "columns are the parameter, then D^0..D^K)",
               npy);
    expect_bad(
        (const char *const[]){"sample", "--from-fit", "--order", "1", "--count", "3", npy, NULL},
        "%s: --from-fit: 6 columns are not a fit of order 1 (1 + 2 d: the parameter, then "
        "D^0..D^1 of d coordinates)",
        npy);
    /* A binary fit whose parameter goes back: the record and column. */
    static const double w[10] = {1, 0, 0, 1, 0, 0.5, 1, 0, 1, 0};
    const char *back = tc_write_npy("back.npy", "<f8", 1, 2, 5, w);
    expect_bad(
        (const char *const[]){"sample", "--from-fit", "--order", "1", "--count", "3", back, NULL},
        "%s: record 1, column 0: u is not increasing: 0.5 after 1 at record 0", back);
    /* A closed functional fit: the last row repeats the first. */
    const char *fun = tc_write_text("fun.csv", "x,y,d1_y\n0,0,1\n1,1,0\n2,0,-1\n3,0,2\n");
    expect_bad(
        (const char *const[]){"sample", "--functional", "--closed", "--count", "3", fun, NULL},
        "%s:5:3: --closed: a saved closed fit ends with the closing repeat, the first row again "
        "where the period ends (line 2): column 3 is 2 here, 1 there",
        fun);
}

/* A table that is almost a saved fit is not read as points: a fit with
 * --corners/--gaps (its piece column), a fit with a column lost or moved,
 * or without its parameter column (read as points, each would be a curve
 * in the wrong dimension, silently). --no-from-fit still reads it. */
static void test_not_quite_a_fit(void **state)
{
    (void)state;
    const char *sq = tc_write_text("square.csv", "x,y\n0,0\n1,0\n2,0\n2,1\n2,2\n1,2\n0,2\n");
    const char *cut = tc_path("cut.csv");
    tc_result r;
    TC_RUN(&r, "fit", "--order", "2", "--corners", "30", "-q", "-o", cut, sq);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    const char *pieces_msg = "%s:1:8: the saved fit has a piece column (fit --corners/--gaps): "
                             "its pieces are curves of their own, which a saved fit cannot give "
                             "back; give the points with the same --corners/--gaps instead";
    expect_bad((const char *const[]){"sample", "--count", "5", cut, NULL}, pieces_msg, cut);
    expect_bad((const char *const[]){"plot", cut, NULL}, pieces_msg, cut);
    expect_bad(
        (const char *const[]){"sample", "--from-fit", "--order", "2", "--count", "5", cut, NULL},
        pieces_msg, cut);
    const char *lost = tc_write_text("lost.csv", "u,x,y,d1_y\n0,0,0,1\n1,1,0,1\n2,1,1,0\n");
    expect_bad((const char *const[]){"sample", "--count", "3", lost, NULL},
               "%s:1:4: the header names a saved fit's columns but column 4 is 'd1_y', not "
               "'d1_x' (u, the coordinates, d1_ of each, ..., dK_ of each): a column lost or "
               "moved? --no-from-fit reads the table as points",
               lost);
    const char *tail =
        tc_write_text("tail.csv", "u,x,y,d1_x,d1_y,d2_x\n0,0,0,1,0,0\n1,1,0,1,0,0\n");
    expect_bad((const char *const[]){"sample", "--count", "3", tail, NULL},
               "%s:1:6: the header names a saved fit's columns but ends after 6 columns, not a "
               "whole D^2 block of 2 coordinates (next: 'd2_y'): a column lost? --no-from-fit "
               "reads the table as points",
               tail);
    const char *nou = tc_write_text("nou.csv", "x,y,d1_x,d1_y\n0,0,1,0\n1,0,1,0\n");
    expect_bad((const char *const[]){"plot", nou, NULL},
               "%s:1:1: the header names a saved fit's columns but column 1 is 'x', a "
               "coordinate ('d1_x' names its derivative): the parameter column (u, or x) is "
               "missing? --no-from-fit reads the table as points",
               nou);
    /* sample's output with derivatives and its arclength column. */
    const char *smp = tc_path("smp.csv");
    TC_RUN(&r, "sample", "--order", "1", "--count", "9", "--derivs", "1", "--by", "arclength", "-o",
           smp, sq);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    expect_bad((const char *const[]){"sample", "--count", "3", smp, NULL},
               "%s:1:6: column 6 is 'arclength', which sample writes, not a saved fit's: a fit "
               "is the parameter and D^0..D^K only (without the column, the rest is read as "
               "one); --no-from-fit reads the table as points",
               smp);
    /* --no-from-fit: the same table as points of 4 coordinates. */
    TC_RUN(&r, "sample", "--no-from-fit", "--count", "2", lost);
    assert_int_equal(r.status, 0);
    /* Points (0,0,0,1), (1,1,0,1), (2,1,1,0): chordal u ends at sqrt 2 + sqrt 3. */
    const char *head = "u,u,x,y,d1_y\n0,0,0,0,1\n";
    assert_true(strncmp(r.out, head, strlen(head)) == 0);
    char *end = NULL;
    double uend = strtod(r.out + strlen(head), &end);
    assert_string_equal(end, ",2,1,1,0\n");
    assert_true(fabsl((long double)uend - (sqrtl(2.0L) + sqrtl(3.0L))) < 1e-15L);
    tc_free(&r);
}

/* ---- arc length ---- */

typedef struct hermite {
    int order, closed;
    size_t n, d;
    double *u, *D, pend;
} hermite;

/* The Hermite data of a fit's CSV (closed: the last row is the closing
 * repeat, its u the period end). */
static void hermite_of(const tc_table *t, int order, int closed, hermite *h)
{
    size_t d = (t->cols - 1) / ((size_t)order + 1);
    h->order = order;
    h->closed = closed;
    h->d = d;
    h->n = closed ? t->rows - 1 : t->rows;
    h->pend = t->v[(t->rows - 1) * t->cols];
    h->u = malloc(h->n * sizeof(double));
    h->D = malloc(((size_t)order + 1) * h->n * d * sizeof(double));
    assert_non_null(h->u);
    assert_non_null(h->D);
    for (size_t i = 0; i < h->n; i++) {
        h->u[i] = t->v[i * t->cols];
        for (int j = 0; j <= order; j++)
            for (size_t c = 0; c < d; c++)
                h->D[((size_t)j * h->n + i) * d + c] = t->v[i * t->cols + 1 + (size_t)j * d + c];
    }
}

static long double ref_length(const hermite *h, double t0, double t1)
{
    return curve_ref_length(h->order, h->n, h->d, h->u, h->D, h->closed, h->pend, t0, t1, 24);
}

/* --step S and --count M by arc length against the reference length: the
 * column holds k S (k L / (M - 1)), the parameter is where the reference
 * length from the start is that, to the documented 1e-12 of L. */
static void check_arclength(int closed, int K, size_t d)
{
    const char *pts = case_points(0, closed, 0, 17, d);
    const char *fit = tc_path("afit.csv");
    char order[16];
    snprintf(order, sizeof order, "%d", K);
    tc_result r;
    run_with(&r, (const char *const[]){"fit", "--order", order, "-o", fit, pts, NULL},
             closed ? (const char *const[]){"--closed", NULL} : NULL);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    char *text = tc_read(fit, NULL);
    tc_table ft;
    tc_parse_csv(text, &ft);
    free(text);
    hermite h;
    hermite_of(&ft, K, closed, &h);
    tc_table_free(&ft);
    double end = closed ? h.pend : h.u[h.n - 1];
    long double L = ref_length(&h, h.u[0], end);
    double tol = 1e-12 * (double)L, S = (double)L / 7.3;
    char step[40];
    snprintf(step, sizeof step, "%.17g", S);
    const char *shape[2] = {closed ? "--closed" : NULL, NULL};
    run_with(&r, (const char *const[]){"sample", "--by", "arclength", "--step", step, fit, NULL},
             shape);
    assert_int_equal(r.status, 0);
    tc_table t;
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.cols, 1 + d + 1);
    assert_true(strstr(t.header, ",arclength") != NULL);
    assert_int_equal(t.rows, 8); /* 0, S, .., 7 S (< L = 7.3 S) */
    double prev_t = h.u[0];
    for (size_t k = 0; k < t.rows; k++) {
        const double *row = t.v + k * t.cols;
        assert_true(row[t.cols - 1] == (double)k * S); /* exactly k S */
        long double s = ref_length(&h, h.u[0], row[0]);
        if (fabsl(s - (long double)k * S) > tol)
            print_error("step: K %d d %zu k %zu: %Lg off\n", K, d, k, s - (long double)k * S);
        assert_true(fabsl(s - (long double)k * S) <= tol);
        if (k > 0) /* between consecutive samples: S */
            assert_true(fabsl(ref_length(&h, prev_t, row[0]) - S) <= 2 * tol);
        prev_t = row[0];
    }
    tc_table_free(&t);
    tc_free(&r);
    /* --count M: at k L / (M - 1) (closed: k L / M). */
    const size_t M = 11;
    run_with(&r, (const char *const[]){"sample", "--by", "arclength", "--count", "11", fit, NULL},
             shape);
    assert_int_equal(r.status, 0);
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.rows, M);
    for (size_t k = 0; k < M; k++) {
        const double *row = t.v + k * t.cols;
        long double want = L * (long double)k / (long double)(closed ? M : M - 1);
        assert_true(fabsl((long double)row[t.cols - 1] - want) <= tol);
        assert_true(fabsl(ref_length(&h, h.u[0], row[0]) - want) <= tol);
    }
    tc_table_free(&t);
    tc_free(&r);
    free(h.u);
    free(h.D);
}

static void test_arclength(void **state)
{
    (void)state;
    for (int closed = 0; closed < 2; closed++)
        for (int K = 1; K <= 3; K++)
            for (size_t d = 2; d <= 3; d++)
                check_arclength(closed, K, d);
}

/* --at by arc length: the column holds the values read. */
static void test_arclength_at(void **state)
{
    (void)state;
    const char *line = tc_write_text("line.csv", "0,0\n3,4\n6,8\n");
    const char *at = tc_write_text("at.txt", "0\n2.5\n10\n");
    tc_result r;
    TC_RUN(&r, "sample", "--by", "arclength", "--at", at, line);
    assert_int_equal(r.status, 0);
    tc_table t;
    tc_parse_csv(r.out, &t);
    assert_string_equal(t.header, "u,x,y,arclength");
    assert_int_equal(t.rows, 3);
    static const double s[3] = {0, 2.5, 10};
    for (size_t k = 0; k < 3; k++) {
        assert_true(t.v[k * 4 + 3] == s[k]);
        assert_true(fabs(t.v[k * 4 + 1] - 0.6 * s[k]) < 1e-12);
        assert_true(fabs(t.v[k * 4 + 2] - 0.8 * s[k]) < 1e-12);
    }
    tc_table_free(&t);
    tc_free(&r);
    /* By parameter: no such column. */
    TC_RUN(&r, "sample", "--count", "3", line);
    assert_int_equal(r.status, 0);
    tc_parse_csv(r.out, &t);
    assert_string_equal(t.header, "u,x,y");
    tc_table_free(&t);
    tc_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sample_bits),     cmocka_unit_test(test_plot_bits),
        cmocka_unit_test(test_queries_bits),    cmocka_unit_test(test_open_fit_unchanged),
        cmocka_unit_test(test_recognition),     cmocka_unit_test(test_errors),
        cmocka_unit_test(test_arclength),       cmocka_unit_test(test_arclength_at),
        cmocka_unit_test(test_not_quite_a_fit),
    };
    return cmocka_run_group_tests(tests, tc_setup, tc_teardown);
}
