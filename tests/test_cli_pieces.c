/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline fit --corners / --gaps: one row per input row plus a piece
 * column (a corner twice, a row in no piece NaN with piece -1); a corner
 * kept sharp (each side's derivative the unit direction of its own straight
 * run, exactly); every piece bit-identical to fitting its rows alone; the
 * stream's bytes equal the batch's; usage errors name the option.
 */
#include "test_cli_support.h"

/* Runs fit with args on the text in, into a table. */
static void fit_table(const char *in_text, const char *const *args, tc_table *t, int *status)
{
    const char *in = tc_write_text("in.csv", in_text);
    tc_result r;
    tc_run_io(&r, in, NULL, args);
    *status = r.status;
    if (r.status == 0)
        tc_parse_csv(r.out, t);
    else
        print_message("stderr: %s", r.err);
    tc_free(&r);
}

static double at(const tc_table *t, size_t r, size_t c)
{
    return t->v[r * t->cols + c];
}

static void test_corner_sharp(void **state)
{
    (void)state;
    const char *L = "0,0\n1,0\n2,0\n3,0\n4,0\n4,1\n4,2\n4,3\n4,4\n";
    tc_table t;
    int st;
    fit_table(L, (const char *const[]){"fit", "--order", "2", "--corners", "30", "-", NULL}, &t,
              &st);
    assert_int_equal(st, 0);
    assert_string_equal(t.header, "u,x,y,d1_x,d1_y,d2_x,d2_y,piece");
    assert_int_equal(t.rows, 10); /* the corner twice */
    for (size_t r = 0; r < 10; r++) {
        int second = r >= 5;
        assert_true(at(&t, r, 7) == second);
        /* u continues across the corner: the chordal sum, 0..8. */
        assert_true(at(&t, r, 0) == (double)(r - second));
        /* Each piece's tangent is its run's direction, D^2 zero: straight. */
        assert_true(at(&t, r, 3) == (second ? 0 : 1) && at(&t, r, 4) == (second ? 1 : 0));
        assert_true(at(&t, r, 5) == 0 && at(&t, r, 6) == 0);
    }
    assert_true(at(&t, 4, 1) == 4 && at(&t, 4, 2) == 0 && at(&t, 5, 1) == 4 && at(&t, 5, 2) == 0);
    tc_table_free(&t);
    /* Uncut, the corner gets the tie-break's mean direction. */
    fit_table(L, (const char *const[]){"fit", "--order", "2", "-", NULL}, &t, &st);
    assert_int_equal(st, 0);
    assert_int_equal(t.rows, 9);
    assert_null(strstr(t.header, "piece"));
    assert_true(at(&t, 4, 3) > 0 && at(&t, 4, 4) > 0);
    tc_table_free(&t);
}

/* The fit of rows [first, first + count) of text rows on their own. */
static void piece_alone(const char *const *rows, size_t first, size_t count, tc_table *t)
{
    char buf[4096] = "";
    for (size_t i = 0; i < count; i++)
        strcat(buf, rows[first + i]);
    int st;
    fit_table(buf, (const char *const[]){"fit", "--order", "2", "-", NULL}, t, &st);
    assert_int_equal(st, 0);
}

static void test_gaps_nan(void **state)
{
    (void)state;
    static const char *const rows[] = {"0,0\n",     "1,0.5\n", "2,0\n", "3,1\n",   "nan,nan\n",
                                       "5,1\n",     "6,3\n",   "7,2\n", "nan,4\n", "9,9\n",
                                       "nan,nan\n", "11,0\n",  "12,1\n"};
    size_t n = sizeof rows / sizeof rows[0];
    char text[4096] = "";
    for (size_t i = 0; i < n; i++)
        strcat(text, rows[i]);
    tc_table t;
    int st;
    fit_table(text, (const char *const[]){"fit", "--order", "2", "--gaps", "nan", "-", NULL}, &t,
              &st);
    assert_int_equal(st, 0);
    assert_int_equal(t.rows, n); /* one row per input row */
    /* Pieces: rows 0-3, 5-7, 11-12; rows 4, 8, 10 NaN, row 9 alone. */
    static const int piece[] = {0, 0, 0, 0, -1, 1, 1, 1, -1, -1, -1, 2, 2};
    static const size_t first[] = {0, 5, 11}, count[] = {4, 3, 2};
    for (size_t r = 0; r < n; r++) {
        assert_true(at(&t, r, 7) == piece[r]);
        if (piece[r] < 0)
            for (size_t c = 0; c < 7; c++)
                assert_true(isnan(at(&t, r, c)));
    }
    /* Each piece: the bits of its rows fitted alone. */
    for (size_t k = 0; k < 3; k++) {
        tc_table a;
        piece_alone(rows, first[k], count[k], &a);
        assert_int_equal(a.rows, count[k]);
        for (size_t i = 0; i < count[k]; i++)
            for (size_t c = 0; c < 7; c++)
                assert_true(tc_same_bits(at(&a, i, c), at(&t, first[k] + i, c)));
        tc_table_free(&a);
    }
    tc_table_free(&t);
    /* The note counts pieces and rows in no piece. */
    tc_result r;
    const char *in = tc_write_text("g.csv", text);
    TC_RUN(&r, "fit", "--gaps", "nan", in, "-o", tc_path("g.out.csv"));
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "l1spline: 3 pieces (0 corners); 4 rows in no piece\n");
    tc_free(&r);
    /* Repeats dropped in pieces and in no piece: stream and batch agree,
     * bytes and notes (2 dropped: one in a piece, one of the lone point). */
    const char *dd = tc_write_text("dd.csv", "0,0\n1,0\n1,0\nnan,nan\n5,5\n5,5\nnan,nan\n"
                                             "7,0\n8,0\n8,1\n");
    tc_result b, s;
    TC_RUN(&b, "fit", "--drop-duplicates", "--gaps", "nan", "--corners", "30", dd);
    TC_RUN_IN(&s, dd, "fit", "--stream", "--drop-duplicates", "--gaps", "nan", "--corners", "30",
              "-");
    assert_int_equal(b.status, 0);
    assert_int_equal(s.status, 0);
    assert_string_equal(b.out, s.out);
    assert_string_equal(b.err, s.err);
    assert_string_equal(b.err, "l1spline: 3 pieces (1 corner); 3 rows in no piece\n"
                               "l1spline: dropped 2 duplicate points\n");
    tc_free(&b);
    tc_free(&s);
    /* Without --gaps a NaN is an error at its line. */
    TC_RUN(&r, "fit", in);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "g.csv:5:1: not a finite number"));
    tc_free(&r);
}

/* The stream (a pipe, --stream) writes the batch's bytes, CSV and .npy. */
static void test_stream_equals_batch(void **state)
{
    (void)state;
    enum { N = 3000 };
    double *p = tc_walk(N, 3);
    char *text = malloc((size_t)N * 100);
    assert_non_null(text);
    size_t k = 0;
    for (size_t i = 0; i < N; i++) {
        if (i % 97 == 13)
            k += (size_t)sprintf(text + k, "nan,nan,nan\n");
        else if (i % 89 == 7)
            k += (size_t)sprintf(text + k, "%.17g,%.17g,%.17g\n", p[3 * i] + 40, p[3 * i + 1],
                                 p[3 * i + 2]);
        else
            k += (size_t)sprintf(text + k, "%.17g,%.17g,%.17g\n", p[3 * i], p[3 * i + 1],
                                 p[3 * i + 2]);
    }
    const char *in = tc_write_text("w.csv", text);
    static const char *const fmts[] = {"b.csv", "b.npy"};
    static const char *const sfmts[] = {"s.csv", "s.npy"};
    for (int f = 0; f < 2; f++) {
        tc_result b, s;
        const char *bo = tc_path(fmts[f]), *so = tc_path(sfmts[f]);
        TC_RUN(&b, "fit", "--order", "2", "--corners", "60", "--gaps", "5", "--no-stream", in, "-o",
               bo);
        assert_int_equal(b.status, 0);
        TC_RUN_IN(&s, in, "fit", "--order", "2", "--corners", "60", "--gaps", "5", "--stream", "-",
                  "-o", so);
        assert_int_equal(s.status, 0);
        assert_string_equal(b.err, s.err);
        size_t lb, ls;
        char *cb = tc_read(bo, &lb), *cs = tc_read(so, &ls);
        assert_int_equal(lb, ls);
        assert_memory_equal(cb, cs, lb);
        if (f == 0)
            print_message("%s", b.err);
        free(cb), free(cs);
        tc_free(&b), tc_free(&s);
    }
    free(text);
    free(p);
}

static void test_closed_and_functional(void **state)
{
    (void)state;
    /* A closed square of 8 points cut at its 4 corners (rows 1, 3, 5, 7):
     * the piece through the seam (rows 7, 0, 1) last. */
    const char *Q = "1,0\n2,0\n2,1\n2,2\n1,2\n0,2\n0,1\n0,0\n";
    tc_table t;
    int st;
    fit_table(Q, (const char *const[]){"fit", "--closed", "--corners", "30", "-", NULL}, &t, &st);
    assert_int_equal(st, 0);
    assert_int_equal(t.rows, 12);
    static const double xs[] = {2, 2, 2, 2, 1, 0, 0, 0, 0, 0, 1, 2};
    static const double ys[] = {0, 1, 2, 2, 2, 2, 2, 1, 0, 0, 0, 0};
    for (size_t r = 0; r < 12; r++) {
        assert_true(at(&t, r, 5) == (double)(r / 3));
        assert_true(at(&t, r, 1) == xs[r] && at(&t, r, 2) == ys[r]);
    }
    tc_table_free(&t);
    /* Functional data: gaps in x. */
    fit_table("0,0\n1,1\n2,0\n10,1\n11,0\n12,2\n",
              (const char *const[]){"fit", "--functional", "--gaps", "3", "-", NULL}, &t, &st);
    assert_int_equal(st, 0);
    assert_string_equal(t.header, "x,y,d1_y,piece");
    assert_int_equal(t.rows, 6);
    for (size_t r = 0; r < 6; r++)
        assert_true(at(&t, r, 3) == (r < 3 ? 0 : 1));
    tc_table_free(&t);
    /* Periodic functional data are one period, never cut: a cut is named
     * at its row and column (once "an argument is out of range", no
     * place), exit 2, no output. */
    const char *per = tc_write_text("per.csv", "0,0\n1,1\n2,nan\n3,1\n4,0\n");
    const char *out = tc_path("per.out.csv");
    tc_result r;
    TC_RUN(&r, "fit", "--functional", "--closed", "--gaps", "nan", "-o", out, per);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "%s:3:2: --gaps: periodic (--closed) functional data are one period and "
                  "cannot be cut, and this row holds a NaN",
                  per);
    assert_false(tc_exists(out));
    tc_free(&r);
    const char *wide = tc_write_text("wide.csv", "0,0\n1,1\n5,2\n6,0\n");
    TC_RUN(&r, "sample", "--functional", "--closed", "--gaps", "2", "--count", "3", wide);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "%s:3:1: --gaps: periodic (--closed) functional data are one period and "
                  "cannot be cut, and x steps by 4 here, more than 2",
                  wide);
    tc_free(&r);
    /* No cut: the period is fitted whole. */
    TC_RUN(&r, "fit", "--functional", "--closed", "--gaps", "5", "-q", wide);
    assert_int_equal(r.status, 0);
    tc_free(&r);
}

static void test_usage_errors(void **state)
{
    (void)state;
    const char *in = tc_write_text("u.csv", "0,0\n1,0\n2,1\n");
    tc_result r;
    TC_RUN(&r, "fit", "--corners", "200", in);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "--corners: expected an angle in degrees from 0 (no corners) to 180, got "
                  "'200'%s",
                  "");
    tc_free(&r);
    TC_RUN(&r, "fit", "--gaps", "0", in);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, "--gaps: expected 'nan' or a positive finite distance, got '0'%s", "");
    tc_free(&r);
    TC_RUN(&r, "fit", "--functional", "--corners", "30", in);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, "fit: --corners applies to parametric curves, not with --functional%s", "");
    tc_free(&r);
    const char *z = tc_write_text("z.csv", "nan,1\n2,2\nnan,3\n");
    TC_RUN(&r, "fit", "--gaps", "nan", z, "-o", tc_path("z.out.csv"));
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "%s:3:1: no piece of 2 distinct points: every piece between the gaps has one "
                  "point or none",
                  z);
    assert_false(tc_exists(tc_path("z.out.csv"))); /* no half-written output */
    tc_free(&r);
    /* A single row, cut: the file (batch) and the stream say the same,
     * not "too few points" for one and "no piece" for the other. */
    const char *single = tc_write_text("single.csv", "1,2\n");
    const char *const msg = "%s:1:1: no piece of 2 distinct points: every piece between the "
                            "gaps has one point or none";
    TC_RUN(&r, "fit", "--gaps", "nan", single);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, msg, single);
    tc_free(&r);
    TC_RUN_IN(&r, single, "fit", "--gaps", "nan", "--stream", "-");
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, msg, "<stdin>");
    tc_free(&r);
    TC_RUN(&r, "sample", "--corners", "30", "--count", "3", single);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, msg, single);
    tc_free(&r);
    /* export writes the pieces as DXF or JSON (tests/test_export_dxf.py),
     * not as one SVG path or .npy vector; cut and measure fit one curve:
     * the options are refused, not ignored; a saved fit is one curve too. */
    TC_RUN(&r, "export", "--corners", "30", "-o", tc_path("u.svg"), in);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "export: --corners and --gaps write .dxf (a SPLINE entity a piece) or .json (a "
                  "list of pieces), not .svg%s",
                  "");
    assert_false(tc_exists(tc_path("u.svg")));
    tc_free(&r);
    TC_RUN(&r, "export", "-q", "--corners", "30", "-o", tc_path("u.json"), in);
    assert_int_equal(r.status, 0);
    assert_true(tc_exists(tc_path("u.json")));
    tc_free(&r);
    TC_RUN(&r, "cut", "--corners", "30", "--coord", "x", "--value", "1", in);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "cut: --corners and --gaps are for fit, sample, plot and export; cut fits one "
                  "curve%s",
                  "");
    tc_free(&r);
    TC_RUN(&r, "measure", "--gaps", "nan", in);
    assert_int_equal(r.status, 2);
    tc_free(&r);
    const char *f = tc_path("u.fit.csv");
    TC_RUN(&r, "fit", "-o", f, in);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    TC_RUN(&r, "sample", "--count", "5", "--corners", "30", f);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "sample: --corners and --gaps cut the points when fitting; a saved fit is "
                  "one curve%s",
                  "");
    tc_free(&r);
}

/* sample: every piece a curve of its own, its samples those of its rows
 * sampled alone (a piece after a gap starts at u = 0); plot: the pieces. */
static void test_sample_and_plot(void **state)
{
    (void)state;
    const char *G = "0,0\n1,0.5\n2,0\n3,1\nnan,nan\n5,1\n6,3\n7,2\n";
    tc_table t, a;
    int st;
    fit_table(G,
              (const char *const[]){"sample", "--order", "2", "--gaps", "nan", "--count", "7",
                                    "--derivs", "1", "-", NULL},
              &t, &st);
    assert_int_equal(st, 0);
    assert_string_equal(t.header, "u,x,y,d1_x,d1_y,piece");
    assert_int_equal(t.rows, 14);
    fit_table(
        "5,1\n6,3\n7,2\n",
        (const char *const[]){"sample", "--order", "2", "--count", "7", "--derivs", "1", "-", NULL},
        &a, &st);
    assert_int_equal(st, 0);
    for (size_t r = 0; r < 7; r++) {
        assert_true(at(&t, r, 5) == 0 && at(&t, 7 + r, 5) == 1);
        for (size_t c = 0; c < 5; c++)
            assert_true(tc_same_bits(at(&t, 7 + r, c), at(&a, r, c)));
    }
    tc_table_free(&t);
    tc_table_free(&a);
    tc_result r;
    const char *in = tc_write_text("p.csv", G), *svg = tc_path("p.svg");
    TC_RUN(&r, "plot", "--gaps", "nan", in, "-o", svg);
    assert_int_equal(r.status, 0);
    assert_true(tc_xml_ok(svg));
    char *text = tc_read(svg, NULL);
    assert_non_null(strstr(text, "data: 7 points"));
    free(text);
    tc_free(&r);
    TC_RUN(&r, "plot", "--gaps", "nan", "--curvature", in, "-o", svg);
    assert_int_equal(r.status, 2);
    tc_free(&r);
    TC_RUN(&r, "sample", "--gaps", "nan", "--at", in, in);
    assert_int_equal(r.status, 2);
    tc_free(&r);
}

/* The demo measures the corner bend without and with the cut. */
static void test_demo_corners(void **state)
{
    (void)state;
    tc_result r;
    const char *dir = tc_path("demo");
    TC_RUN(&r, "demo", "--points", "5000", "--out", dir, "-q");
    assert_int_equal(r.status, 0);
    const char *uncut = strstr(r.out, "  L1 spline:    "), *cut = strstr(r.out, "corner points): ");
    assert_non_null(uncut);
    uncut = strstr(uncut + 1, "  L1 spline:    "); /* the corners' line, after the runs' */
    assert_non_null(uncut);
    assert_non_null(cut);
    double bend = strtod(uncut + strlen("  L1 spline:    "), NULL),
           kept = strtod(cut + strlen("corner points): "), NULL);
    print_message("corner bend: uncut %g h, cut %g h\n", bend, kept);
    assert_true(bend > 0.05 && bend < 0.2);
    assert_true(kept < 1e-9);
    char path[600];
    snprintf(path, sizeof path, "%s/corners.svg", dir);
    assert_true(tc_xml_ok(path));
    char *svg = tc_read(path, NULL);
    assert_non_null(strstr(svg, "--corners 30: the pieces, G0 at the corner"));
    free(svg);
    tc_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_corner_sharp),        cmocka_unit_test(test_gaps_nan),
        cmocka_unit_test(test_stream_equals_batch), cmocka_unit_test(test_closed_and_functional),
        cmocka_unit_test(test_usage_errors),        cmocka_unit_test(test_sample_and_plot),
        cmocka_unit_test(test_demo_corners),
    };
    return cmocka_run_group_tests(tests, tc_setup, tc_teardown);
}
