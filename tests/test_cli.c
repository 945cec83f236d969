/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The command-line program, run as a user would (posix_spawn of $L1S_CLI)
 * on files written to a mkdtemp directory: exit statuses, the exact one-line
 * diagnostics, atomic output, and the numbers, which must read back to the
 * input's bits (D^0) and to the library's own bits (D^1.., called directly).
 */
#include "test_cli_support.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <spawn.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "l1spline/l1spline.h"

/* ---- CSV of numbers back ---- */

typedef struct table {
    size_t rows, cols;
    double *v;
    char **text; /* every field's text (rows x cols) */
    char *header;
} table;

static void table_free(table *t)
{
    for (size_t i = 0; i < t->rows * t->cols; i++)
        free(t->text[i]);
    free(t->text);
    free(t->v);
    free(t->header);
}

/* Parses the CLI's output: a header line, then comma-separated numbers. */
static void parse_output(const char *s, table *t)
{
    memset(t, 0, sizeof *t);
    const char *nl = strchr(s, '\n');
    assert_non_null(nl);
    t->header = strndup(s, (size_t)(nl - s));
    t->cols = 1;
    for (const char *p = s; p < nl; p++)
        t->cols += *p == ',';
    size_t cap = 1024;
    t->v = malloc(cap * t->cols * sizeof(double));
    t->text = malloc(cap * t->cols * sizeof(char *));
    for (const char *p = nl + 1; *p; t->rows++) {
        if (t->rows == cap) {
            cap *= 2;
            t->v = realloc(t->v, cap * t->cols * sizeof(double));
            t->text = realloc(t->text, cap * t->cols * sizeof(char *));
        }
        for (size_t c = 0; c < t->cols; c++) {
            size_t len = strcspn(p, ",\n");
            char *end;
            t->text[t->rows * t->cols + c] = strndup(p, len);
            t->v[t->rows * t->cols + c] = strtod(p, &end);
            assert_ptr_equal(end, p + len);
            p += len;
            assert_int_equal(*p, c + 1 < t->cols ? ',' : '\n');
            p++;
        }
    }
}

/* ---- deterministic data ---- */

static uint64_t rng = 0x2545F4914F6CDD1Dull;
static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}
static double uniform(void)
{
    return (double)(next_u64() >> 11) * 0x1p-53;
}

/* Writes rows of numbers (%.17g) with a separator, after an optional header. */
static const char *write_numbers(const char *name, const char *header, const char *sep, size_t rows,
                                 size_t cols, const double *v)
{
    const char *p = tc_path(name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    if (header)
        fprintf(f, "%s\n", header);
    for (size_t i = 0; i < rows; i++)
        for (size_t c = 0; c < cols; c++)
            fprintf(f, "%.17g%s", v[i * cols + c], c + 1 < cols ? sep : "\n");
    assert_int_equal(fclose(f), 0);
    return p;
}

/* ---- bad input: exact messages, status 2, no output file ---- */

typedef struct bad_case {
    const char *name;  /* input file name */
    const char *input; /* its contents */
    const char *args[6];
    const char *message; /* %s = the input's path (printf-style) */
} bad_case;

static const bad_case bad_cases[] = {
    {"empty.csv", "", {"fit", "--functional"}, "%s:1:1: no data: the input is empty"},
    {"header_only.csv", "x,y\n", {"fit", "--functional"}, "%s:2:1: no data rows after the header"},
    {"one.csv",
     "x,y\n1,2\n",
     {"fit", "--functional"},
     "%s:2:1: too few points: 1 (at least 2 needed)"},
    {"one_param.csv", "1,2\n", {"fit"}, "%s:1:1: too few points: 1 (at least 2 needed)"},
    {"ragged.csv",
     "x,y\n0,1\n1,2,3\n2,3\n",
     {"fit", "--functional"},
     "%s:3:3: expected 2 fields (as on line 1, the header), found 3"},
    {"short_row.csv", "0,1,2\n1,2\n", {"fit"}, "%s:2:3: expected 3 fields (as on line 1), found 2"},
    {"nonnum.csv", "0,1\n1,abc\n2,3\n", {"fit", "--functional"}, "%s:2:2: not a number: 'abc'"},
    {"trailing.csv", "0,1\n1,2x\n2,3\n", {"fit", "--functional"}, "%s:2:2: not a number: '2x'"},
    {"nan.csv", "0,1\n1,nan\n2,3\n", {"fit", "--functional"}, "%s:2:2: not a finite number: 'nan'"},
    {"inf.csv",
     "0;1\n1;2\n2;-Inf\n",
     {"fit", "--functional"},
     "%s:3:2: not a finite number: '-Inf'"},
    {"inf_x.csv", "0 1\ninf 2\n", {"fit", "--functional"}, "%s:2:1: not a finite number: 'inf'"},
    {"huge.csv", "0,1\n1,1e999\n", {"fit", "--functional"}, "%s:2:2: number out of range: '1e999'"},
    {"empty_cell.csv", "0,1\n1,\n2,3\n", {"fit", "--functional"}, "%s:2:2: empty field"},
    {"empty_mid.csv", "0,,1\n1,2,3\n", {"fit"}, "%s:1:2: empty field"},
    {"not_increasing.csv",
     "x,y\n0,0\n1,1\n1,2\n",
     {"fit", "--functional"},
     "%s:4:1: x is not increasing: 1 after 1 on line 3"},
    {"decreasing.csv",
     "# a comment\n\nx,y\n0,0\n\n2.5,1\n-1,5\n",
     {"fit", "--functional"},
     "%s:7:1: x is not increasing: -1 after 2.5 on line 6"},
    {"dup.csv",
     "0,0\n1,1\n1,1\n2,0\n",
     {"fit"},
     "%s:3:1: duplicate point: equal to the previous point on line 2 (use --drop-duplicates to "
     "drop it)"},
    {"period.csv",
     "t,a,b\n0,0,1\n1,1,1\n2,3,2\n3,0,1.5\n",
     {"fit", "--functional", "--closed"},
     "%s:5:3: --closed: the last row must repeat the first (line 2): b = 1.5 here, 1 there"},
    {"closed_two.csv",
     "0,1\n1,1\n",
     {"fit", "--functional", "--closed"},
     "%s:2:1: too few points: 2 (at least 3 needed for --closed functional data)"},
    {"one_column.csv",
     "1\n2\n3\n",
     {"fit", "--functional"},
     "%s:1:2: functional data need an x column and at least one y column, found 1 field"},
};

static void test_bad_inputs(void **state)
{
    (void)state;
    const char *out = tc_path("out.csv");
    for (size_t k = 0; k < sizeof bad_cases / sizeof bad_cases[0]; k++) {
        const bad_case *c = &bad_cases[k];
        const char *in = tc_write_text(c->name, c->input);
        const char *args[12];
        int n = 0;
        for (; c->args[n]; n++)
            args[n] = c->args[n];
        args[n++] = "-o";
        args[n++] = out;
        args[n++] = in;
        args[n] = NULL;
        tc_result r;
        tc_run_io(&r, NULL, NULL, args);
        char want[1024] = "l1spline: ";
        size_t k0 = strlen(want);
        snprintf(want + k0, sizeof want - k0 - 1, c->message, in);
        strcat(want, "\n");
        if (strcmp(r.err, want) != 0 || r.status != 2)
            print_error("case %s: status %d, stderr '%s', wanted '%s'\n", c->name, r.status, r.err,
                        want);
        assert_int_equal(r.status, 2);
        assert_string_equal(r.err, want);
        assert_int_equal(r.out_len, 0);
        assert_false(tc_exists(out));
        assert_false(tc_temp_left());
        tc_free(&r);
    }
}

/* Usage errors: status 2 and the exact line. */
static void test_bad_usage(void **state)
{
    (void)state;
    const char *in = tc_write_text("ok.csv", "0,0\n1,1\n2,0\n3,1\n");
    const char *out = tc_path("out.csv");
    static const struct {
        const char *args[6];
        const char *message;
    } cases[] = {
        {{"fit", "--order", "0"}, "l1spline: --order: expected an integer from 1 to 16, got '0'"},
        {{"fit", "--order", "99"}, "l1spline: --order: expected an integer from 1 to 16, got '99'"},
        {{"fit", "--order=x"}, "l1spline: --order: expected an integer from 1 to 16, got 'x'"},
        {{"fit", "--bogus"}, "l1spline: fit: unknown option '--bogus' (see 'l1spline fit --help')"},
        {{"sample", "-z"}, "l1spline: sample: unknown option '-z' (see 'l1spline sample --help')"},
        {{"fit", "--frame", "global"},
         "l1spline: --frame: expected 'local' or 'axes', got 'global'"},
        {{"fit", "--closed=1"}, "l1spline: option '--closed' takes no value"},
        {{"fit", "--functional", "--frame", "axes"},
         "l1spline: fit: --frame applies to parametric curves, not with --functional"},
        {{"sample", "--order", "2"},
         "l1spline: sample: give one of --count M, --step S or --at FILE (see 'l1spline sample "
         "--help')"},
        {{"sample", "--count", "3", "--step", "1"},
         "l1spline: sample: give only one of --count, --step and --at"},
        {{"sample", "--count", "3", "--derivs", "4"},
         "l1spline: --derivs: at most 2K+1 = 3 for --order 1, got 4"},
        {{"frobnicate"}, "l1spline: unknown command 'frobnicate' (see 'l1spline --help')"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *args[12] = {NULL};
        int n = 0;
        for (; cases[k].args[n]; n++)
            args[n] = cases[k].args[n];
        if (strcmp(args[0], "frobnicate") != 0) {
            args[n++] = "-o";
            args[n++] = out;
            args[n++] = in;
        }
        args[n] = NULL;
        tc_result r;
        tc_run_io(&r, NULL, NULL, args);
        char want[512];
        snprintf(want, sizeof want, "%s\n", cases[k].message);
        assert_string_equal(r.err, want);
        assert_int_equal(r.status, 2);
        assert_false(tc_exists(out));
        tc_free(&r);
    }
    /* A missing value, with nothing after the option. */
    tc_result r;
    TC_RUN(&r, "fit", in, "--order");
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, "l1spline: option '--order' needs a value\n");
    tc_free(&r);
    tc_run_io(&r, NULL, NULL, (const char *const[]){NULL});
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, "l1spline: missing command: fit, sample, plot, export, cut, "
                               "measure, demo or info (see 'l1spline --help')\n");
    tc_free(&r);
    TC_RUN(&r, "fit", in, "other.csv");
    assert_int_equal(r.status, 2);
    char want[1024];
    snprintf(want, sizeof want, "l1spline: fit: more than one input ('%s' and 'other.csv')\n", in);
    assert_string_equal(r.err, want);
    tc_free(&r);
    /* An input that does not exist. */
    TC_RUN(&r, "fit", tc_path("missing.csv"));
    snprintf(want, sizeof want, "l1spline: cannot open '%s': No such file or directory\n",
             tc_path("missing.csv"));
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, want);
    tc_free(&r);
}

/* An output path that cannot be written: status 2, named; an existing OUT
 * survives a failed run untouched. */
static void test_output_atomic(void **state)
{
    (void)state;
    const char *good = tc_write_text("good.csv", "0,0\n1,1\n2,0\n3,1\n");
    const char *bad = tc_write_text("bad.csv", "0,0\n1,1\n1,x\n");
    const char *nowhere = tc_path("no/such/tc_dir/out.csv");
    tc_result r;
    TC_RUN(&r, "fit", "-o", nowhere, good);
    char want[1024];
    snprintf(want, sizeof want, "l1spline: cannot write '%s': No such file or directory\n",
             nowhere);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, want);
    tc_free(&r);

    TC_RUN(&r, "fit", "-o", tc_dir, good); /* a directory */
    snprintf(want, sizeof want, "l1spline: cannot write '%s': Is a directory\n", tc_dir);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, want);
    tc_free(&r);

    const char *out = tc_write_text("kept.csv", "OLD\n");
    TC_RUN(&r, "fit", "--output", out, bad);
    assert_int_equal(r.status, 2);
    char *s = tc_read(out, NULL);
    assert_string_equal(s, "OLD\n");
    free(s);
    assert_false(tc_temp_left());
    tc_free(&r);

    /* Success replaces it, and prints nothing on stdout or stderr. */
    TC_RUN(&r, "fit",
           "--output="
           "",
           good);
    assert_int_equal(r.status, 2); /* an empty file name */
    tc_free(&r);
    TC_RUN(&r, "fit", "-o", out, good);
    assert_int_equal(r.status, 0);
    assert_int_equal(r.out_len, 0);
    assert_string_equal(r.err, "");
    s = tc_read(out, NULL);
    assert_true(strncmp(s, "u,x,y,d1_x,d1_y\n0,0,0,", 22) == 0);
    free(s);
    assert_false(tc_temp_left());
    tc_free(&r);
}

/* Standard output that fails (a full disk): status 1, one line. */
static void test_write_failure(void **state)
{
    (void)state;
    if (!tc_exists("/dev/full"))
        skip();
    const char *good = tc_write_text("good.csv", "0,0\n1,1\n2,0\n3,1\n");
    tc_result r;
    tc_run_io(&r, NULL, "/dev/full", (const char *const[]){"fit", good, NULL});
    assert_int_equal(r.status, 1);
    assert_string_equal(r.err, "l1spline: write error on '<stdout>': No space left on device\n");
    tc_free(&r);
}

/* ---- good fits: the numbers ---- */

/* Functional data with a header: D^0 reads back to the input's bits and is
 * printed exactly as printf's %.17g; D^1..D^3 are the library's bits. */
static void test_functional_bits(void **state)
{
    (void)state;
    enum { N = 3000, M = 2, K = 3 };
    static double x[N], y[N * M], rows[N * (M + 1)], deriv[K * N * M];
    double xi = -5;
    for (size_t i = 0; i < N; i++) {
        xi += 1e-3 + uniform();
        x[i] = xi;
        y[i * M] = (i / 50) % 2 ? 10 : -3 + 1e-9 * (double)i; /* steps */
        y[i * M + 1] = sin(0.01 * (double)i) * 1e5 + uniform();
        rows[i * 3] = x[i];
        rows[i * 3 + 1] = y[i * M];
        rows[i * 3 + 2] = y[i * M + 1];
    }
    const char *in = write_numbers("func.csv", "time,volt,amp", ",", N, 3, rows);
    tc_result r;
    TC_RUN(&r, "fit", "--functional", "--order", "3", in);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    table t;
    parse_output(r.out, &t);
    assert_string_equal(t.header, "time,volt,amp,d1_volt,d1_amp,d2_volt,d2_amp,d3_volt,d3_amp");
    assert_int_equal(t.rows, N);
    assert_int_equal(t.cols, 1 + (K + 1) * M);

    l1s_options o;
    l1s_options_init(&o);
    o.order = K;
    l1s_report rep;
    assert_int_equal(l1s_fit_functional(N, M, x, y, &o, deriv, &rep), L1S_OK);
    char buf[64];
    for (size_t i = 0; i < N; i++) {
        const double *row = t.v + i * t.cols;
        assert_true(tc_same_bits(row[0], x[i]));
        for (size_t c = 0; c < M; c++) {
            assert_true(tc_same_bits(row[1 + c], y[i * M + c]));
            snprintf(buf, sizeof buf, "%.17g", y[i * M + c]);
            assert_string_equal(t.text[i * t.cols + 1 + c], buf);
            for (size_t j = 1; j <= K; j++) {
                double lib = deriv[(j - 1) * N * M + i * M + c];
                assert_true(tc_same_bits(row[1 + j * M + c], lib));
                snprintf(buf, sizeof buf, "%.17g", lib);
                assert_string_equal(t.text[i * t.cols + 1 + j * M + c], buf);
            }
        }
    }
    table_free(&t);
    tc_free(&r);
}

/* Values across the whole double range (random bit patterns, subnormals,
 * signed zeros): printed as printf prints them, and read back exactly. */
static void test_number_text(void **state)
{
    (void)state;
    enum { N = 20000 };
    static double rows[N * 2];
    for (size_t i = 0; i < N; i++) {
        double v;
        do {
            uint64_t b = next_u64();
            if (i % 7 == 0)
                b &= 0x800FFFFFFFFFFFFFull; /* subnormals */
            memcpy(&v, &b, sizeof v);
        } while (!isfinite(v));
        if (i % 101 == 0)
            v = i % 2 ? -0.0 : 0.0;
        if (i % 13 == 0)
            v = (double)(next_u64() % 100000) / 1000; /* short decimals */
        rows[i * 2] = (double)i;
        rows[i * 2 + 1] = v;
    }
    const char *in = write_numbers("wide.csv", NULL, " ", N, 2, rows);
    tc_result r;
    TC_RUN(&r, "fit", "--functional", "--engine", "serial", in);
    assert_int_equal(r.status, 0);
    table t;
    parse_output(r.out, &t);
    assert_int_equal(t.rows, N);
    char buf[64];
    for (size_t i = 0; i < N; i++) {
        assert_true(tc_same_bits(t.v[i * 3 + 1], rows[i * 2 + 1]));
        snprintf(buf, sizeof buf, "%.17g", rows[i * 2 + 1]);
        assert_string_equal(t.text[i * 3 + 1], buf);
        snprintf(buf, sizeof buf, "%.17g", rows[i * 2]);
        assert_string_equal(t.text[i * 3], buf);
        /* D^1 may be huge, inf or nan here: still printf's spelling. */
        snprintf(buf, sizeof buf, "%.17g", t.v[i * 3 + 2]);
        if (!isnan(t.v[i * 3 + 2]))
            assert_string_equal(t.text[i * 3 + 2], buf);
    }
    table_free(&t);
    tc_free(&r);
}

/* Parametric 3-D points: u and D^1, D^2 as l1s_fit_curve gives them. */
static void test_parametric_bits(void **state)
{
    (void)state;
    enum { N = 2000, D = 3, K = 2 };
    static double p[N * D], u[N], deriv[K * N * D];
    for (size_t i = 0; i < N; i++)
        for (size_t c = 0; c < D; c++)
            p[i * D + c] = (i ? p[(i - 1) * D + c] : 0) + uniform() - 0.3 * (double)c;
    const char *in = write_numbers("curve.csv", NULL, "\t", N, D, p);
    tc_result r;
    TC_RUN(&r, "fit", "--order", "2", "--frame", "local", in);
    assert_int_equal(r.status, 0);
    table t;
    parse_output(r.out, &t);
    assert_string_equal(t.header, "u,x,y,z,d1_x,d1_y,d1_z,d2_x,d2_y,d2_z");
    assert_int_equal(t.rows, N);
    l1s_options o;
    l1s_options_init(&o);
    o.order = K;
    l1s_report rep;
    assert_int_equal(l1s_fit_curve(N, D, p, NULL, &o, u, deriv, &rep), L1S_OK);
    for (size_t i = 0; i < N; i++) {
        const double *row = t.v + i * t.cols;
        assert_true(tc_same_bits(row[0], u[i]));
        for (size_t c = 0; c < D; c++) {
            assert_true(tc_same_bits(row[1 + c], p[i * D + c]));
            for (size_t j = 1; j <= K; j++)
                assert_true(tc_same_bits(row[1 + j * D + c], deriv[(j - 1) * N * D + i * D + c]));
        }
    }
    table_free(&t);
    tc_free(&r);

    /* The axes frame and the closed option reach the library too. */
    TC_RUN(&r, "fit", "--frame", "axes", "--closed", in);
    assert_int_equal(r.status, 0);
    parse_output(r.out, &t);
    o.order = 1;
    o.frame = L1S_FRAME_AXES;
    o.closed = 1;
    assert_int_equal(l1s_fit_curve(N, D, p, NULL, &o, u, deriv, &rep), L1S_OK);
    /* The closing repeat follows: the first row where the period ends. */
    assert_int_equal(t.rows, rep.points + 1);
    for (size_t i = 0; i <= N; i++)
        for (size_t c = 0; c < D; c++)
            assert_true(tc_same_bits(t.v[i * t.cols + 1 + D + c], deriv[(i % N) * D + c]));
    double chord = 0;
    for (size_t c = 0; c < D; c++)
        chord += (p[(N - 1) * D + c] - p[c]) * (p[(N - 1) * D + c] - p[c]);
    assert_true(fabs(t.v[N * t.cols] - (u[N - 1] + sqrt(chord))) <= 1e-15 * t.v[N * t.cols]);
    table_free(&t);
    tc_free(&r);
}

/* --drop-duplicates: the repeats go, a note says how many, the rest is the
 * fit of the input without them. */
static void test_drop_duplicates(void **state)
{
    (void)state;
    static const double p[] = {0, 0, 1, 0, 1, 0, 2, 1, 3, 1, 3, 1, 3, 1, 4, 0};
    static const double q[] = {0, 0, 1, 0, 2, 1, 3, 1, 4, 0}; /* without the repeats */
    const char *in = write_numbers("dups.csv", "a,b", ",", 8, 2, p);
    tc_result r;
    TC_RUN(&r, "fit", "--drop-duplicates", in);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "l1spline: dropped 3 duplicate points\n");
    table t;
    parse_output(r.out, &t);
    assert_string_equal(t.header, "u,a,b,d1_a,d1_b");
    assert_int_equal(t.rows, 5);
    double u[5], deriv[10];
    l1s_report rep;
    assert_int_equal(l1s_fit_curve(5, 2, q, NULL, NULL, u, deriv, &rep), L1S_OK);
    for (size_t i = 0; i < 5; i++) {
        assert_true(tc_same_bits(t.v[i * 5], u[i]));
        for (size_t c = 0; c < 2; c++) {
            assert_true(tc_same_bits(t.v[i * 5 + 1 + c], q[i * 2 + c]));
            assert_true(tc_same_bits(t.v[i * 5 + 3 + c], deriv[i * 2 + c]));
        }
    }
    table_free(&t);
    tc_free(&r);
    TC_RUN(&r, "fit", "--drop-duplicates", "--quiet", in);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    tc_free(&r);
}

/* Separators, blanks, CRLF, comments, a byte order mark and standard input
 * all give the same bytes out; the header's names are used, quoted where needed. */
static void test_formats(void **state)
{
    (void)state;
    const char *comma = tc_write_text("c.csv", "x,y\n0,1\n0.5,2\n1.25,2\n2,-1e-3\n3,7\n");
    const char *semi = tc_write_text("s.csv", "x;y\n0;1\n0.5;2\n1.25;2\n2;-1e-3\n3;7\n");
    const char *tab = tc_write_text("t.csv", "x\ty\n0\t1\n0.5\t 2\n1.25 \t2\n2\t-1e-3\n3\t7\n");
    const char *ws = tc_write_text("w.csv", "  x   y\n0 1\n  0.5\t\t2  \n1.25 2\n2 -1e-3\n3 7\n");
    const char *spaced =
        tc_write_text("sp.csv", "x , y\n 0 , 1\n0.5,  2\n1.25 ,2 \n2,-1e-3\n3,7\n");
    const char *crlf =
        tc_write_text("crlf.csv", "x,y\r\n0,1\r\n0.5,2\r\n1.25,2\r\n2,-1e-3\r\n3,7\r\n");
    const char *comm =
        tc_write_text("comm.csv", "# made by hand\nx,y\n\n0,1\n0.5,2\n# mid\n1.25,2\n2,-1e-3\n3,7");
    const char *bom =
        tc_write_text("bom.csv", "\xEF\xBB\xBFx,y\n0,1\n0.5,2\n1.25,2\n2,-1e-3\n3,7\n");
    const char *plus =
        tc_write_text("plus.csv", "x,y\n+0,1.0\n.5,2e0\n1.25,0.2E1\n2,-.001\n3,7.\n");
    tc_result ref;
    TC_RUN(&ref, "fit", "--functional", comma);
    assert_int_equal(ref.status, 0);
    assert_true(strncmp(ref.out, "x,y,d1_y\n0,1,", 13) == 0);
    const char *others[] = {semi, tab, ws, spaced, crlf, comm, bom, plus};
    for (size_t k = 0; k < sizeof others / sizeof others[0]; k++) {
        tc_result r;
        TC_RUN(&r, "fit", "--functional", others[k]);
        if (r.status != 0 || strcmp(r.out, ref.out) != 0)
            print_error("input %s: status %d, err '%s', out '%s'\n", others[k], r.status, r.err,
                        r.out);
        assert_int_equal(r.status, 0);
        assert_string_equal(r.out, ref.out);
        tc_free(&r);
    }
    /* Standard input, named '-' or not named at all. */
    tc_result r;
    TC_RUN_IN(&r, comma, "fit", "--functional", "-");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, ref.out);
    tc_free(&r);
    TC_RUN_IN(&r, comma, "fit", "--functional");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, ref.out);
    tc_free(&r);
    /* Errors on standard input name <stdin>. */
    const char *bad = tc_write_text("bad_stdin.csv", "0,1\n1,2\n2,zz\n");
    TC_RUN_IN(&r, bad, "fit", "--functional");
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, "l1spline: <stdin>:3:2: not a number: 'zz'\n");
    tc_free(&r);

    /* Without a header: default names; quoted names with separators. */
    const char *nohead = tc_write_text("nohead.csv", "0,1,5\n1,2,6\n2,0,7\n");
    TC_RUN(&r, "fit", "--functional", nohead);
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, "x,y1,y2,d1_y1,d1_y2\n", 20) == 0);
    tc_free(&r);
    const char *quoted =
        tc_write_text("quoted.csv", "\"t, s\",\"say \"\"hi\"\"\"\n0,1\n1,2\n2,0\n");
    TC_RUN(&r, "fit", "--functional", quoted);
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, "\"t, s\",\"say \"\"hi\"\"\",\"d1_say \"\"hi\"\"\"\n", 36) == 0);
    tc_free(&r);
    tc_free(&ref);
}

/* Closed functional data: the period row repeats the first derivatives. */
static void test_closed_functional(void **state)
{
    (void)state;
    static const double x[] = {0, 1, 2.5, 3, 4}, y[] = {0, 1, 3, 0.5, 0};
    double rows[10], deriv[10];
    for (int i = 0; i < 5; i++)
        rows[2 * i] = x[i], rows[2 * i + 1] = y[i];
    const char *in = write_numbers("closed.csv", NULL, ",", 5, 2, rows);
    tc_result r;
    TC_RUN(&r, "fit", "--functional", "--closed", "--order", "2", in);
    assert_int_equal(r.status, 0);
    table t;
    parse_output(r.out, &t);
    assert_int_equal(t.rows, 5);
    l1s_options o;
    l1s_options_init(&o);
    o.order = 2;
    o.closed = 1;
    assert_int_equal(l1s_fit_functional(5, 1, x, y, &o, deriv, NULL), L1S_OK);
    for (int i = 0; i < 5; i++)
        for (int j = 1; j <= 2; j++)
            assert_true(tc_same_bits(t.v[i * 4 + 1 + j], deriv[(j - 1) * 5 + i]));
    assert_true(tc_same_bits(t.v[4 * 4 + 2], t.v[2])); /* periodic: D^1 at the end = at the start */
    table_free(&t);
    tc_free(&r);
}

/* ---- sample ---- */

static void test_sample(void **state)
{
    (void)state;
    /* Points on a line: the L1 spline reproduces it, so uniform samples in
     * the (chordal) parameter are uniform along the line. */
    const char *line = tc_write_text("line.csv", "0,0\n1,2\n2,4\n3,6\n5,10\n");
    tc_result r;
    TC_RUN(&r, "sample", "--count", "6", "--derivs", "1", "--curvature", line);
    assert_int_equal(r.status, 0);
    table t;
    parse_output(r.out, &t);
    assert_string_equal(t.header, "u,x,y,d1_x,d1_y,curvature");
    assert_int_equal(t.rows, 6);
    double len = 5 * sqrt(5.0);
    for (size_t k = 0; k < 6; k++) {
        const double *row = t.v + k * t.cols;
        assert_true(fabs(row[0] - len * (double)k / 5) < 1e-12 * len);
        assert_true(fabs(row[1] - (double)k) < 1e-12);
        assert_true(fabs(row[2] - 2.0 * (double)k) < 1e-12);
        assert_true(fabs(row[3] - 1 / sqrt(5.0)) < 1e-12); /* unit speed */
        assert_true(fabs(row[4] - 2 / sqrt(5.0)) < 1e-12);
        assert_true(fabs(row[5]) < 1e-9);
    }
    table_free(&t);
    tc_free(&r);
    /* ... and in arc length, the same. */
    TC_RUN(&r, "sample", "--count", "6", "--by", "arclength", line);
    assert_int_equal(r.status, 0);
    parse_output(r.out, &t);
    assert_string_equal(t.header, "u,x,y,arclength"); /* the arc length last */
    for (size_t k = 0; k < 6; k++) {
        assert_true(fabs(t.v[k * 4 + 1] - (double)k) < 1e-9);
        assert_true(fabs(t.v[k * 4 + 3] - len * (double)k / 5) < 1e-12 * len);
    }
    table_free(&t);
    tc_free(&r);
    TC_RUN(&r, "sample", "--step", "1.5", "--by", "arclength", line);
    assert_int_equal(r.status, 0);
    parse_output(r.out, &t);
    assert_int_equal(t.rows, (size_t)floor(len / 1.5) + 1);
    for (size_t k = 0; k < t.rows; k++) {
        assert_true(fabs(t.v[k * 4 + 1] - 1.5 * (double)k / sqrt(5.0)) < 1e-9);
        assert_true(t.v[k * 4 + 3] == 1.5 * (double)k); /* exactly k S */
    }
    table_free(&t);
    tc_free(&r);

    /* Functional data: --step from the start, every S; --at: given x. */
    const char *f = tc_write_text("f.csv", "x,y\n0,0\n1,1\n2,4\n3,9\n");
    TC_RUN(&r, "sample", "--functional", "--step", "0.5", f);
    assert_int_equal(r.status, 0);
    parse_output(r.out, &t);
    assert_string_equal(t.header, "x,y");
    assert_int_equal(t.rows, 7);
    for (size_t k = 0; k < 7; k++)
        assert_true(tc_same_bits(t.v[k * 2], 0.5 * (double)k));
    for (size_t k = 0; k < 7; k += 2) /* an interpolant: the data at the knots */
        assert_true(fabs(t.v[k * 2 + 1] - (double)(k * k) / 4) < 1e-12);
    table_free(&t);
    tc_free(&r);
    const char *at = tc_write_text("at.txt", "# x values\n0.25\n\n3\n");
    TC_RUN(&r, "sample", "--functional", "--at", at, f);
    assert_int_equal(r.status, 0);
    parse_output(r.out, &t);
    assert_int_equal(t.rows, 2);
    assert_true(tc_same_bits(t.v[0], 0.25));
    assert_true(tc_same_bits(t.v[2], 3));
    assert_true(fabs(t.v[3] - 9) < 1e-12);
    table_free(&t);
    tc_free(&r);
    const char *far = tc_write_text("far.txt", "1\n99\n");
    TC_RUN(&r, "sample", "--functional", "--at", far, "-o", tc_path("sample_out.csv"), f);
    char want[1024];
    snprintf(want, sizeof want,
             "l1spline: %s:2:1: parameter 99 outside the curve's domain [0, 3]\n", far);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, want);
    assert_false(tc_exists(tc_path("sample_out.csv")));
    tc_free(&r);
    /* Fit errors are reported the same way as by fit. */
    const char *dup = tc_write_text("sdup.csv", "0,0\n1,1\n1,1\n");
    TC_RUN(&r, "sample", "--count", "3", dup);
    snprintf(want, sizeof want,
             "l1spline: %s:3:1: duplicate point: equal to the previous point on line 2 (use "
             "--drop-duplicates to drop it)\n",
             dup);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, want);
    tc_free(&r);
}

/* ---- the other commands ---- */

static void test_help_version_info_demo(void **state)
{
    (void)state;
    tc_result r;
    TC_RUN(&r, "--version");
    assert_int_equal(r.status, 0);
    char want[128];
    snprintf(want, sizeof want, "(library %s)\n", l1s_version_string());
    assert_true(strncmp(r.out, "l1spline ", 9) == 0);
    assert_non_null(strstr(r.out, want));
    tc_free(&r);
    static const char *const cmds[] = {"fit",  "sample", "plot", "demo",
                                       "info", "export", "cut",  "measure"};
    TC_RUN(&r, "--help");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, "Usage: l1spline", 15) == 0);
    assert_non_null(strstr(r.out, "Example"));
    tc_free(&r);
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++) {
        TC_RUN(&r, cmds[k], "--help");
        assert_int_equal(r.status, 0);
        assert_non_null(strstr(r.out, "Usage: l1spline"));
        assert_non_null(strstr(r.out, "Example"));
        assert_string_equal(r.err, "");
        tc_free(&r);
    }
    TC_RUN(&r, "info");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "engines: serial"));
    assert_non_null(strstr(r.out, "default threads: "));
    tc_free(&r);
    /* The demo itself: test_cli_demo.c. */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_inputs),      cmocka_unit_test(test_bad_usage),
        cmocka_unit_test(test_output_atomic),   cmocka_unit_test(test_write_failure),
        cmocka_unit_test(test_functional_bits), cmocka_unit_test(test_number_text),
        cmocka_unit_test(test_parametric_bits), cmocka_unit_test(test_drop_duplicates),
        cmocka_unit_test(test_formats),         cmocka_unit_test(test_closed_functional),
        cmocka_unit_test(test_sample),          cmocka_unit_test(test_help_version_info_demo),
    };
    return cmocka_run_group_tests(tests, tc_setup, tc_teardown);
}
