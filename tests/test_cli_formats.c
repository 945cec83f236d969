/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The command line's formats: .npy and raw in both directions (bit-exact
 * round trips against the library called directly), CSV to 17 digits,
 * format choice by extension, option and magic, standard input and output,
 * the progress display, and every bad binary input with its exact message,
 * status 2 and no output file.
 */
#include "test_cli_support.h"
#ifdef L1S_TEST_HAVE_GLOBAL
#include "l1spline/l1spline_global.h"
#endif

enum { N = 1500, D = 3, K = 2, COLS = 1 + (K + 1) * D };

static double *pts;    /* N x D */
static tc_fit_ref fit; /* the oracle: the library's fit of pts */

static double ref(size_t r, size_t c)
{
    return tc_fit_ref_at(&fit, r, c);
}

static int group_setup(void **state)
{
    if (tc_setup(state) != 0)
        return -1;
    pts = tc_walk(N, D);
    return tc_fit_ref_init(&fit, N, D, K, pts);
}

static int group_teardown(void **state)
{
    tc_fit_ref_free(&fit);
    free(pts);
    return tc_teardown(state);
}

static void check_npy_fit(const char *path)
{
    tc_npy a;
    tc_read_npy(path, &a);
    assert_int_equal(a.rows, N);
    assert_int_equal(a.cols, COLS);
    for (size_t r = 0; r < N; r++)
        for (size_t c = 0; c < COLS; c++)
            assert_true(tc_same_bits(a.v[r * COLS + c], ref(r, c)));
    free(a.v);
}

static void check_raw_fit(const char *path)
{
    size_t len;
    char *s = tc_read(path, &len);
    assert_non_null(s);
    assert_int_equal(len, (size_t)N * COLS * 8);
    for (size_t r = 0; r < N; r++)
        for (size_t c = 0; c < COLS; c++) {
            double v;
            memcpy(&v, s + (r * COLS + c) * 8, 8);
            assert_true(tc_same_bits(v, ref(r, c)));
        }
    free(s);
}

static void check_csv_fit(const char *text)
{
    tc_table t;
    tc_parse_csv(text, &t);
    assert_string_equal(t.header, "u,x,y,z,d1_x,d1_y,d1_z,d2_x,d2_y,d2_z");
    assert_int_equal(t.rows, N);
    for (size_t r = 0; r < N; r++)
        for (size_t c = 0; c < COLS; c++)
            assert_true(tc_same_bits(t.v[r * COLS + c], ref(r, c)));
    tc_table_free(&t);
}

/* Every input format to every output format: the same bits. */
static void test_round_trips(void **state)
{
    (void)state;
    const char *npy = tc_write_npy("in.npy", "<f8", 1, N, D, pts);
    const char *npy2 = tc_write_npy("in2.npy", "<f8", 2, N, D, pts);
    const char *be = tc_write_npy("in_be.npy", ">f8", 1, N, D, pts);
    const char *raw = tc_write("in.raw", pts, (size_t)N * D * 8);
    char *csv_text = malloc((size_t)N * D * 32);
    size_t k = 0;
    for (size_t i = 0; i < N; i++)
        for (size_t c = 0; c < D; c++)
            k += (size_t)sprintf(csv_text + k, "%.17g%s", pts[i * D + c], c + 1 < D ? "," : "\n");
    const char *csv = tc_write("in.csv", csv_text, k);
    free(csv_text);
    const char *inputs[] = {npy, npy2, be, raw, csv};
    for (size_t i = 0; i < sizeof inputs / sizeof inputs[0]; i++) {
        const char *in = inputs[i];
        int is_raw = in == raw;
        tc_result r;
        const char *on = tc_path("out.npy"), *orw = tc_path("out.raw");
        if (is_raw)
            TC_RUN(&r, "fit", "--order", "2", "--dim", "3", "-o", on, in);
        else
            TC_RUN(&r, "fit", "--order", "2", "-o", on, in);
        assert_int_equal(r.status, 0);
        assert_string_equal(r.err, "");
        assert_int_equal(r.out_len, 0);
        tc_free(&r);
        check_npy_fit(on);
        if (is_raw)
            TC_RUN(&r, "fit", "--order", "2", "--dim", "3", "-o", orw, in);
        else
            TC_RUN(&r, "fit", "--order", "2", "-o", orw, in);
        assert_int_equal(r.status, 0);
        tc_free(&r);
        check_raw_fit(orw);
        if (is_raw)
            TC_RUN(&r, "fit", "--order", "2", "--dim", "3", in);
        else
            TC_RUN(&r, "fit", "--order", "2", in);
        assert_int_equal(r.status, 0);
        check_csv_fit(r.out);
        tc_free(&r);
    }
}

/* Output written by the program is read back by it: .npy (10 columns, a
 * curve in R^10) and raw (--dim 10) give the same text. */
static void test_output_reads_back(void **state)
{
    (void)state;
    const char *npy = tc_write_npy("rb.npy", "<f8", 1, N, D, pts);
    tc_result r;
    const char *on = tc_path("rb_out.npy"), *orw = tc_path("rb_out.raw");
    TC_RUN(&r, "sample", "--count", "777", "--derivs", "1", "-o", on, npy);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    TC_RUN(&r, "sample", "--count", "777", "--derivs", "1", "--output-format", "raw", "-o", orw,
           npy);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    TC_RUN(&r, "sample", "--count", "777", "--derivs", "1", npy);
    assert_int_equal(r.status, 0);
    tc_table t;
    tc_parse_csv(r.out, &t);
    tc_free(&r);
    tc_npy a;
    tc_read_npy(on, &a);
    assert_int_equal(a.rows, 777);
    assert_int_equal(a.cols, 1 + 2 * D);
    assert_int_equal(t.cols, a.cols);
    size_t len;
    char *s = tc_read(orw, &len);
    assert_int_equal(len, 777 * a.cols * 8);
    for (size_t i = 0; i < 777 * a.cols; i++) {
        double v;
        memcpy(&v, s + i * 8, 8);
        assert_true(tc_same_bits(v, a.v[i]));
        assert_true(tc_same_bits(t.v[i], a.v[i])); /* 17 digits: the same bits */
    }
    free(s);
    /* The first samples' positions are the curve's, from the library. */
    l1s_curve *cv;
    l1s_options o;
    l1s_options_init(&o);
    assert_int_equal(l1s_curve_fit(&cv, N, D, pts, NULL, &o, NULL), L1S_OK);
    double tt[777], pos[777 * D];
    assert_int_equal(l1s_curve_sample(cv, 777, L1S_BY_PARAM, tt), L1S_OK);
    assert_int_equal(l1s_curve_eval(cv, 777, tt, 0, pos, NULL), L1S_OK);
    for (size_t i = 0; i < 777; i++) {
        assert_true(tc_same_bits(a.v[i * a.cols], tt[i]));
        for (size_t c = 0; c < D; c++)
            assert_true(tc_same_bits(a.v[i * a.cols + 1 + c], pos[i * D + c]));
    }
    l1s_curve_free(cv);
    free(a.v);
    tc_table_free(&t);
    /* The program's own .npy as input: a 7-column curve, D^0 its bits. */
    const char *o2 = tc_path("again.npy");
    TC_RUN(&r, "fit", "-o", o2, on);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    tc_npy b;
    tc_read_npy(o2, &b);
    tc_read_npy(on, &a);
    assert_int_equal(b.rows, 777);
    assert_int_equal(b.cols, 1 + 2 * 7);
    for (size_t i = 0; i < 777; i++)
        for (size_t c = 0; c < 7; c++)
            assert_true(tc_same_bits(b.v[i * b.cols + 1 + c], a.v[i * 7 + c]));
    free(a.v);
    free(b.v);
}

/* float32 input widens exactly; 1-D arrays are one column. */
static void test_float32_and_1d(void **state)
{
    (void)state;
    enum { M = 200 };
    double x[M], xy[M * 2];
    for (size_t i = 0; i < M; i++) {
        x[i] = (double)i * 0.5 + tc_uniform() * 0.25;
        xy[2 * i] = x[i];
        xy[2 * i + 1] = sin(0.1 * (double)i);
    }
    const char *f4 = tc_write_npy("f4.npy", "<f4", 1, M, 2, xy);
    tc_result r;
    const char *on = tc_path("f4_out.npy");
    TC_RUN(&r, "fit", "--functional", "-o", on, f4);
    assert_int_equal(r.status, 0);
    tc_free(&r);
    tc_npy a;
    tc_read_npy(on, &a);
    assert_int_equal(a.rows, M);
    assert_int_equal(a.cols, 3);
    double fx[M], fy[M], d1[M];
    for (size_t i = 0; i < M; i++) {
        fx[i] = (double)(float)xy[2 * i];
        fy[i] = (double)(float)xy[2 * i + 1];
    }
    assert_int_equal(l1s_fit_functional(M, 1, fx, fy, NULL, d1, NULL), L1S_OK);
    for (size_t i = 0; i < M; i++) {
        assert_true(tc_same_bits(a.v[i * 3], fx[i]));
        assert_true(tc_same_bits(a.v[i * 3 + 1], fy[i]));
        assert_true(tc_same_bits(a.v[i * 3 + 2], d1[i]));
    }
    free(a.v);
    /* 1-D: a curve in R^1 (u = |dx| summed), or too few columns. */
    const char *one = tc_write_npy("oned.npy", "<f8", 1, M, 0, x);
    TC_RUN(&r, "fit", one);
    assert_int_equal(r.status, 0);
    tc_table t;
    tc_parse_csv(r.out, &t);
    assert_string_equal(t.header, "u,x,d1_x");
    assert_int_equal(t.rows, M);
    for (size_t i = 0; i < M; i++)
        assert_true(tc_same_bits(t.v[i * 3 + 1], x[i]));
    tc_table_free(&t);
    tc_free(&r);
    TC_RUN(&r, "fit", "--functional", one);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r,
                  "%s: functional data need an x column and at least one y column, found 1 "
                  "column",
                  one);
    tc_free(&r);
}

/* Choosing formats: options over extensions, the magic and --dim on
 * standard input, '-' for standard output. */
static void test_format_choice(void **state)
{
    (void)state;
    const char *bin = tc_write_npy("data.bin", "<f8", 1, N, D, pts); /* .bin: raw by name */
    tc_result r;
    TC_RUN(&r, "fit", "--order", "2", "--input-format", "npy", bin);
    assert_int_equal(r.status, 0);
    check_csv_fit(r.out);
    tc_free(&r);
    const char *npy = tc_write_npy("data2.npy", "<f8", 1, N, D, pts);
    TC_RUN_IN(&r, npy, "fit", "--order", "2", "-"); /* the magic on standard input */
    assert_int_equal(r.status, 0);
    check_csv_fit(r.out);
    tc_free(&r);
    const char *raw = tc_write("data.f64", pts, (size_t)N * D * 8);
    TC_RUN_IN(&r, raw, "fit", "--order", "2", "--dim", "3"); /* --dim: raw */
    assert_int_equal(r.status, 0);
    check_csv_fit(r.out);
    tc_free(&r);
    const char *o = tc_path("stdout.raw");
    tc_run_io(&r, NULL, o,
              (const char *const[]){"fit", "--order", "2", "--output-format", "raw", "-o", "-", npy,
                                    NULL});
    assert_int_equal(r.status, 0);
    check_raw_fit(o);
    tc_free(&r);
    tc_run_io(&r, NULL, tc_path("stdout.npy"),
              (const char *const[]){"fit", "--order", "2", "--output-format", "npy", npy, NULL});
    assert_int_equal(r.status, 0);
    check_npy_fit(tc_path("stdout.npy"));
    tc_free(&r);
    /* An unknown extension is CSV (by content) unless it starts with the magic. */
    const char *noext = tc_write_npy("noext", "<f8", 1, N, D, pts);
    TC_RUN(&r, "fit", "--order", "2", noext);
    assert_int_equal(r.status, 0);
    check_csv_fit(r.out);
    tc_free(&r);
}

/* --progress: phase lines on stderr, standard output unchanged; --quiet
 * silences it; a stderr that is not a terminal shows nothing by default. */
static void test_progress(void **state)
{
    (void)state;
    const char *npy = tc_write_npy("p.npy", "<f8", 1, N, D, pts);
    tc_result a, b, c;
    TC_RUN(&a, "fit", "--order", "2", npy);
    TC_RUN(&b, "fit", "--order", "2", "--progress", npy);
    TC_RUN(&c, "fit", "--order", "2", "--progress", "--quiet", npy);
    assert_int_equal(a.status, 0);
    assert_int_equal(b.status, 0);
    assert_int_equal(c.status, 0);
    assert_string_equal(a.err, "");
    assert_string_equal(c.err, "");
    assert_string_equal(a.out, b.out);
    assert_string_equal(a.out, c.out);
    char want[1024];
    snprintf(want, sizeof want, "l1spline: reading %s: ", npy);
    assert_true(strncmp(b.err, want, strlen(want)) == 0);
    assert_non_null(strstr(b.err, "\nl1spline: fitting 1500 points: 1.50 k points in "));
    assert_non_null(strstr(b.err, "\nl1spline: writing <stdout>: 1.50 k rows in "));
    /* Off a terminal: whole lines only, no carriage returns or escapes. */
    assert_null(strchr(b.err, '\r'));
    assert_null(strchr(b.err, '\033'));
    tc_free(&a);
    tc_free(&b);
    tc_free(&c);
}

/* ---- bad binary input ---- */

static const char *npy_bytes(const char *name, const char *dict, int version, size_t data,
                             int pad64)
{
    size_t pre = version == 1 ? 10 : 12, hl = strlen(dict) + 1;
    while (pad64 && (pre + hl) % 64)
        hl++;
    size_t len = pre + hl + data;
    unsigned char *b = calloc(len, 1);
    memcpy(b, "\x93NUMPY", 6);
    b[6] = (unsigned char)version;
    b[8] = (unsigned char)(hl & 0xFF);
    b[9] = (unsigned char)(hl >> 8);
    memset(b + pre, ' ', hl);
    memcpy(b + pre, dict, strlen(dict));
    b[pre + hl - 1] = '\n';
    for (size_t i = 0; i < data / 8; i++) {
        double v = (double)i * (i % 2 ? 1.5 : -0.5); /* distinct rows */
        memcpy(b + pre + hl + i * 8, &v, 8);
    }
    const char *p = tc_write(name, b, len);
    free(b);
    return p;
}

#define F8(shape) "{'descr': '<f8', 'fortran_order': False, 'shape': " shape ", }"

typedef struct bad {
    const char *name;
    const char *args[6];
    const char *message; /* %s: the input's path */
} bad;

static void test_bad_binary(void **state)
{
    (void)state;
    double nan_rows[] = {0, 0, 1, 1, NAN, 2, 3, 3};
    double inf_rows[] = {0, 0, 1, 1, 2, 2, 3, INFINITY};
    double dup_rows[] = {0, 0, 1, 1, 1, 1, 2, 0};
    double dec_rows[] = {0, 0, 1, 1, 0.5, 2};
    double one_row[] = {4, 5};
    tc_write("empty.npy", "", 0);
    tc_write("magic.npy", "NUMPY\x01\x00\x10\x00{}", 12);
    tc_write("short_header.npy", "\x93NUMPY\x01\x00", 8);
    npy_bytes("cut_header.npy", F8("(2, 2)"), 1, 0, 1);
    { /* the header claims more bytes than the file has */
        char b[32] = "\x93NUMPY\x01\x00\xff\x00{'descr'";
        tc_write("trunc_header.npy", b, 17);
    }
    npy_bytes("version.npy", F8("(2, 2)"), 4, 32, 1);
    npy_bytes("nodict.npy", "'descr': '<f8'", 1, 32, 1);
    npy_bytes("noshape.npy", "{'descr': '<f8', 'fortran_order': False}", 1, 32, 1);
    npy_bytes("badshape.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (2, x)}", 1, 32,
              1);
    npy_bytes("badfortran.npy", "{'descr': '<f8', 'fortran_order': 0, 'shape': (2, 2)}", 1, 32, 1);
    npy_bytes("i8.npy", "{'descr': '<i8', 'fortran_order': False, 'shape': (2, 2), }", 1, 32, 1);
    npy_bytes("c16.npy", "{'descr': '<c16', 'fortran_order': False, 'shape': (2, 2), }", 1, 64, 1);
    npy_bytes("fortran.npy", "{'descr': '<f8', 'fortran_order': True, 'shape': (3, 2), }", 1, 48,
              1);
    npy_bytes("3d.npy", F8("(2, 2, 2)"), 1, 64, 1);
    npy_bytes("0d.npy", F8("()"), 1, 8, 1);
    npy_bytes("small.npy", F8("(4, 2)"), 1, 56, 1);
    npy_bytes("large.npy", F8("(4, 2)"), 1, 72, 1);
    npy_bytes("zero.npy", F8("(0, 3)"), 1, 0, 1);
    tc_write_npy("nan.npy", "<f8", 1, 4, 2, nan_rows);
    tc_write_npy("dup.npy", "<f8", 1, 4, 2, dup_rows);
    tc_write_npy("dec.npy", "<f8", 1, 3, 2, dec_rows);
    tc_write_npy("one.npy", "<f8", 1, 1, 2, one_row);
    tc_write("inf.raw", inf_rows, sizeof inf_rows);
    tc_write("odd.raw", inf_rows, 20);
    tc_write("empty.raw", "", 0);
    tc_write("ok.raw", dup_rows, sizeof dup_rows);
    tc_write_text("ok.csv", "0,0\n1,1\n2,0\n");
    static const bad cases[] = {
        {"empty.npy", {"fit"}, "%s: no data: the input is empty"},
        {"magic.npy", {"fit"}, "%s: not a .npy file (bad magic: it must start with \\x93NUMPY)"},
        {"short_header.npy", {"fit"}, "%s: truncated .npy header (8 bytes)"},
        {"cut_header.npy",
         {"fit"},
         "%s: wrong size: the header's shape (2, 2) needs 32 bytes of "
         "data, found 0"},
        {"trunc_header.npy", {"fit"}, "%s: truncated .npy header (17 of 265 bytes)"},
        {"version.npy",
         {"fit"},
         "%s: unsupported .npy format version 4.0 (1.0, 2.0 or 3.0 needed)"},
        {"nodict.npy", {"fit"}, "%s: malformed .npy header: expected '{'"},
        {"noshape.npy", {"fit"}, "%s: malformed .npy header: no 'shape'"},
        {"badshape.npy",
         {"fit"},
         "%s: malformed .npy header: 'shape' holds something other than non-negative integers"},
        {"badfortran.npy",
         {"fit"},
         "%s: malformed .npy header: 'fortran_order' is neither True nor False"},
        {"i8.npy",
         {"fit"},
         "%s: unsupported dtype '<i8' (float64 or float32 needed: '<f8' or "
         "'<f4')"},
        {"c16.npy",
         {"fit"},
         "%s: unsupported dtype '<c16' (float64 or float32 needed: '<f8' or "
         "'<f4')"},
        {"fortran.npy",
         {"fit"},
         "%s: Fortran-order arrays are not supported (shape (3, 2); save it in C order, e.g. "
         "numpy.ascontiguousarray)"},
        {"3d.npy", {"fit"}, "%s: unsupported .npy shape: 3 dimensions (1-D or 2-D needed)"},
        {"0d.npy", {"fit"}, "%s: unsupported .npy shape: 0 dimensions (1-D or 2-D needed)"},
        {"small.npy",
         {"fit"},
         "%s: wrong size: the header's shape (4, 2) needs 64 bytes of data, "
         "found 56"},
        {"large.npy",
         {"fit"},
         "%s: wrong size: the header's shape (4, 2) needs 64 bytes of data, "
         "found 72"},
        {"zero.npy", {"fit"}, "%s: no data: the input is empty"},
        {"nan.npy", {"fit"}, "%s: record 2, column 0: not a finite number: nan"},
        {"inf.raw", {"fit", "--dim", "2"}, "%s: record 3, column 1: not a finite number: inf"},
        {"dup.npy",
         {"fit"},
         "%s: record 2: duplicate point: equal to the previous point at record 1 (use "
         "--drop-duplicates to drop it)"},
        {"dec.npy",
         {"fit", "--functional"},
         "%s: record 2, column 0: x is not increasing: 0.5 after 1 at record 1"},
        {"one.npy", {"fit"}, "%s: record 0: too few points: 1 (at least 2 needed)"},
        {"odd.raw",
         {"fit", "--dim", "2"},
         "%s: size 20 bytes is not a multiple of 16 (a record of 2 float64 values, --dim 2)"},
        {"empty.raw", {"fit", "--dim", "2"}, "%s: no data: the input is empty"},
        {"ok.raw",
         {"sample", "--count", "5"},
         "sample: raw input needs --dim D (float64 values "
         "per record)"},
        {"ok.csv", {"fit", "--dim", "2"}, "fit: --dim applies to raw input, not to csv"},
        {"ok.csv", {"fit", "--order", "0"}, "--order: expected an integer from 1 to 16, got '0'"},
        {"ok.csv", {"fit", "--order", "17"}, "--order: expected an integer from 1 to 16, got '17'"},
        {"ok.csv",
         {"fit", "--output-format", "svg"},
         "--output-format: expected 'csv', 'npy' or 'raw', got 'svg'"},
        {"ok.csv",
         {"fit", "--input-format", "json"},
         "--input-format: expected 'csv', 'npy' or 'raw', got 'json'"},
        {"ok.csv",
         {"fit", "--dim", "0"},
         "--dim: expected a positive integer (values per "
         "record), got '0'"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const bad *c = &cases[k];
        const char *in = tc_path(c->name);
        /* Every output format: none may leave a file behind. */
        static const char *const outs[] = {"bad_out.npy", "bad_out.raw", "bad_out.csv"};
        for (size_t f = 0; f < 3; f++) {
            const char *args[16];
            int n = 0;
            for (; c->args[n]; n++)
                args[n] = c->args[n];
            const char *out = tc_path(outs[f]);
            args[n++] = "-o";
            args[n++] = out;
            args[n++] = in;
            args[n] = NULL;
            tc_result r;
            tc_run_io(&r, NULL, NULL, args);
            if (r.status != 2)
                print_error("case %s: status %d, stderr '%s'\n", c->name, r.status, r.err);
            assert_int_equal(r.status, 2);
            tc_expect_err(&r, c->message, in);
            assert_int_equal(r.out_len, 0);
            assert_false(tc_exists(out));
            assert_false(tc_temp_left());
            tc_free(&r);
        }
    }
    /* The same on standard input (a regular file there: batch). */
    tc_result r;
    TC_RUN_IN(&r, tc_path("nan.npy"), "fit", "-o", tc_path("o.npy"));
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, "l1spline: <stdin>: record 2, column 0: not a finite number: nan\n");
    assert_false(tc_exists(tc_path("o.npy")));
    tc_free(&r);
    /* An unwritable output path: status 2, named, before any reading. */
    const char *nowhere = tc_path("no/such/dir/out.npy");
    TC_RUN(&r, "fit", "-o", nowhere, tc_path("missing.npy"));
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, "cannot write '%s': No such file or directory", nowhere);
    tc_free(&r);
}

/* --method reaches the library (the same bits as a direct call); the
 * engines, threads and --pin give the same bits. */
/* A large binary table is checked for non-finite values over the team
 * (input.c, chunks of 65536 values): the first bad value is named, as the
 * serial scan names it, wherever it sits (chunk edges, the last value) and
 * whatever the thread count; NaN is allowed with --gaps. */
static void test_bad_binary_large(void **state)
{
    (void)state;
    size_t rows = 150000, cols = 3, count = rows * cols;
    double *v = malloc(count * sizeof(double));
    assert_non_null(v);
    static const size_t at[] = {0, 65535, 65536, 131071, 262144, 449999};
    for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
        for (size_t i = 0; i < count; i++)
            v[i] = (double)(i / cols) + 0.25 * (double)(i % cols);
        v[at[k]] = k % 2 ? INFINITY : NAN;
        if (at[k] + 70000 < count)
            v[at[k] + 70000] = NAN; /* a later one, in another chunk */
        const char *in = tc_write_npy("big_bad.npy", "<f8", 1, rows, cols, v);
        char want[160];
        snprintf(want, sizeof want,
                 "l1spline: %s: record %zu, column %zu: not a finite number: %s\n", in,
                 at[k] / cols, at[k] % cols, k % 2 ? "inf" : "nan");
        for (int t = 1; t <= 2; t++) {
            tc_result r;
            TC_RUN(&r, "fit", "--threads", t == 1 ? "1" : "2", "-o", tc_path("big_bad.out.npy"),
                   in);
            assert_int_equal(r.status, 2);
            assert_string_equal(r.err, want);
            assert_false(tc_exists(tc_path("big_bad.out.npy")));
            tc_free(&r);
        }
    }
    free(v);
}

static void test_methods_engines(void **state)
{
    (void)state;
    enum { M = 40 };
    double x[M], y[M], xy[2 * M], d[2 * M];
    for (size_t i = 0; i < M; i++) {
        x[i] = (double)i + 0.25 * tc_uniform();
        y[i] = (i / 8) % 2 ? 1.0 : 0.1 * (double)i;
        xy[2 * i] = x[i];
        xy[2 * i + 1] = y[i];
    }
    const char *in = tc_write_npy("m.npy", "<f8", 1, M, 2, xy);
    static const struct {
        const char *name;
        int method; /* l1s_global_method, 0 for local */
        int order;
    } methods[] = {
        {"global", 1, 1}, {"global-c2", 2, 2}, {"global-two-step", 3, 2}, {"local", 0, 1}};
    for (size_t k = 0; k < 4; k++) {
        l1s_options o;
        l1s_options_init(&o);
        o.order = methods[k].order;
        l1s_status st = L1S_ERR_UNSUPPORTED;
        if (methods[k].method == 0) {
            st = l1s_fit_functional(M, 1, x, y, &o, d, NULL);
        } else {
#ifdef L1S_TEST_HAVE_GLOBAL
            l1s_global_options g;
            l1s_global_options_init(&g);
            g.method = (l1s_global_method)methods[k].method;
            st = l1s_global_fit_functional(M, 1, x, y, &o, &g, d, NULL, NULL);
#endif
        }
        const char *out = tc_path("m_out.npy");
        tc_result r;
        TC_RUN(&r, "fit", "--functional", "--method", methods[k].name, "-o", out, in);
        if (st == L1S_ERR_UNSUPPORTED) { /* no global component in this build */
            assert_int_equal(r.status, 1);
            assert_non_null(strstr(r.err, "built without GLPK"));
            tc_free(&r);
            continue;
        }
        assert_int_equal(st, L1S_OK);
        assert_int_equal(r.status, 0);
        tc_free(&r);
        tc_npy a;
        tc_read_npy(out, &a);
        assert_int_equal(a.cols, 2 + (size_t)methods[k].order);
        for (size_t i = 0; i < M; i++)
            for (int j = 0; j < methods[k].order; j++)
                assert_true(tc_same_bits(a.v[i * a.cols + 2 + (size_t)j], d[(size_t)j * M + i]));
        free(a.v);
    }
    const char *walk = tc_write_npy("e.npy", "<f8", 1, N, D, pts);
    tc_result ref;
    TC_RUN(&ref, "fit", "--order", "2", "--engine", "serial", walk);
    assert_int_equal(ref.status, 0);
    static const char *const variants[][6] = {
        {"--engine", "batch", "--threads", "2", NULL},
        {"--engine", "pipeline", "--pin", NULL},
        {"--engine", "pipeline", "--threads", "1", NULL},
        {"--engine", "auto", "--threads", "3", NULL},
    };
    for (size_t k = 0; k < 4; k++) {
        const char *args[12] = {"fit", "--order", "2"};
        int n = 3;
        for (int j = 0; variants[k][j]; j++)
            args[n++] = variants[k][j];
        args[n++] = walk;
        args[n] = NULL;
        tc_result r;
        tc_run_io(&r, NULL, NULL, args);
        assert_int_equal(r.status, 0);
        assert_string_equal(r.out, ref.out);
        tc_free(&r);
    }
    tc_free(&ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trips),     cmocka_unit_test(test_output_reads_back),
        cmocka_unit_test(test_float32_and_1d),  cmocka_unit_test(test_format_choice),
        cmocka_unit_test(test_progress),        cmocka_unit_test(test_bad_binary),
        cmocka_unit_test(test_methods_engines), cmocka_unit_test(test_bad_binary_large),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
