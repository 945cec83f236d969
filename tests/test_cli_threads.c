/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * fit in blocks over the --threads team (src/cli/fitblocks.c): a large
 * open curve into a file. The bytes are the same with 1, 2 and 3 threads,
 * the same as the whole-input path's (--engine serial takes it) and, for
 * CSV, the stream's (--stream); every value is the library's whole fit
 * (l1s_fit_curve with the serial engine, read back here by the helpers'
 * own .npy and CSV readers); a failure deep in the input is the whole path's message and
 * leaves no output, and an existing output is replaced whole. The name
 * carries "thread": the TSan build runs it.
 */
#include "test_cli_support.h"

#define N_NPY 50000 /* three blocks of 16384, the last with the rest */
#define N_CSV 40000

/* The oracle: the library's fit of the same points by its serial
 * reference engine (no team: the blocks use the batch engine, and the
 * test process stays free of OpenMP regions under TSan). 0, or -1. */
static int serial_ref(tc_fit_ref *f, size_t n, size_t d, const double *pts)
{
    l1s_options o;
    l1s_options_init(&o);
    o.order = 2;
    o.engine = L1S_ENGINE_SERIAL;
    *f = (tc_fit_ref){n, d, pts, malloc(n * sizeof(double)), malloc(2 * n * d * sizeof(double))};
    return f->u && f->deriv && l1s_fit_curve(n, d, pts, NULL, &o, f->u, f->deriv, NULL) == L1S_OK
               ? 0
               : -1;
}

/* The rows of a fit table against the library's fit of the same points. */
static void expect_fit(const double *v, size_t rows, size_t cols, const tc_fit_ref *ref)
{
    assert_int_equal(rows, ref->n);
    assert_int_equal(cols, 1 + 3 * ref->d); /* K = 2 */
    size_t bad = 0;
    for (size_t r = 0; r < rows; r++)
        for (size_t c = 0; c < cols; c++)
            bad += !tc_same_bits(v[r * cols + c], tc_fit_ref_at(ref, r, c));
    assert_int_equal(bad, 0);
}

static char *run_out(const char *in, const char *out, const char *threads, const char *extra)
{
    tc_result r;
    if (extra)
        TC_RUN(&r, "fit", "--order", "2", "--threads", threads, extra, "-o", out, in);
    else
        TC_RUN(&r, "fit", "--order", "2", "--threads", threads, "-o", out, in);
    if (r.status != 0)
        print_error("%s\n", r.err);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    tc_free(&r);
    size_t len;
    char *bytes = tc_read(out, &len);
    assert_non_null(bytes);
    return bytes;
}

static void expect_same_file(const char *a, const char *b)
{
    size_t la, lb;
    char *x = tc_read(a, &la), *y = tc_read(b, &lb);
    assert_non_null(x);
    assert_non_null(y);
    assert_int_equal(la, lb);
    assert_memory_equal(x, y, la);
    free(x);
    free(y);
}

/* .npy in, .npy and raw out: one set of bytes for every team and path. */
static void test_npy_same_bytes(void **state)
{
    (void)state;
    size_t n = N_NPY, d = 3;
    double *pts = tc_walk(n, d);
    const char *in = tc_write_npy("walk.npy", "<f8", 1, n, d, pts);
    tc_fit_ref ref;
    assert_int_equal(serial_ref(&ref, n, d, pts), 0);
    const char *t[] = {"1", "2", "3"};
    for (int k = 0; k < 3; k++) {
        char name[32];
        snprintf(name, sizeof name, "fit%s.npy", t[k]);
        free(run_out(in, tc_path(name), t[k], NULL));
        snprintf(name, sizeof name, "fit%s.raw", t[k]);
        free(run_out(in, tc_path(name), t[k], NULL));
    }
    free(run_out(in, tc_path("whole.npy"), "2", "--engine=serial"));
    for (int k = 1; k < 3; k++) {
        char a[32], b[32];
        snprintf(a, sizeof a, "fit%s.npy", t[k]);
        snprintf(b, sizeof b, "fit%s.raw", t[k]);
        expect_same_file(tc_path("fit1.npy"), tc_path(a));
        expect_same_file(tc_path("fit1.raw"), tc_path(b));
    }
    expect_same_file(tc_path("fit1.npy"), tc_path("whole.npy"));
    tc_npy a;
    tc_read_npy(tc_path("fit2.npy"), &a);
    expect_fit(a.v, a.rows, a.cols, &ref);
    /* raw: the .npy's data, nothing else */
    size_t len;
    char *raw = tc_read(tc_path("fit2.raw"), &len);
    assert_int_equal(len, a.rows * a.cols * 8);
    assert_memory_equal(raw, a.v, len);
    free(raw);
    free(a.v);
    tc_fit_ref_free(&ref);
    free(pts);
    assert_false(tc_temp_left());
}

/* The steps and frames of other options: the blocks' bytes are the whole
 * path's. */
static void test_options_same_bytes(void **state)
{
    (void)state;
    size_t n = N_NPY, d = 3;
    double *pts = tc_walk(n, d);
    const char *in = tc_write_npy("walk.npy", "<f8", 1, n, d, pts);
    const char *opts[] = {"--param=uniform", "--param=centripetal", "--frame=axes", "--order=3"};
    for (int k = 0; k < 4; k++) {
        const char *a = tc_path("opt_blocks.npy"), *b = tc_path("opt_whole.npy");
        tc_result r;
        TC_RUN(&r, "fit", "--order", "2", opts[k], "--threads", "2", "-o", a, in);
        assert_int_equal(r.status, 0);
        tc_free(&r);
        TC_RUN(&r, "fit", "--order", "2", opts[k], "--engine", "serial", "-o", b, in);
        assert_int_equal(r.status, 0);
        tc_free(&r);
        expect_same_file(a, b);
    }
    free(pts);
}

/* CSV in, CSV out: the same text with every team, the whole path's and
 * the stream's, and the library's values once read back. */
static void test_csv_same_bytes(void **state)
{
    (void)state;
    size_t n = N_CSV, d = 2;
    double *pts = tc_walk(n, d);
    char *csv = malloc(n * 64 + 16);
    assert_non_null(csv);
    size_t k = (size_t)sprintf(csv, "x,y\n");
    for (size_t i = 0; i < n; i++)
        k += (size_t)sprintf(csv + k, "%.17g,%.17g\n", pts[2 * i], pts[2 * i + 1]);
    const char *in = tc_write("walk.csv", csv, k);
    free(csv);
    /* The library fits what the CSV says (the text's values, read back). */
    double *back = malloc(n * d * sizeof(double));
    for (size_t i = 0; i < n * d; i++) {
        char s[32];
        snprintf(s, sizeof s, "%.17g", pts[i]);
        back[i] = strtod(s, NULL);
    }
    tc_fit_ref ref;
    assert_int_equal(serial_ref(&ref, n, d, back), 0);
    char *one = run_out(in, tc_path("fit1.csv"), "1", NULL);
    free(run_out(in, tc_path("fit2.csv"), "2", NULL));
    free(run_out(in, tc_path("whole.csv"), "2", "--engine=serial"));
    free(run_out(in, tc_path("stream.csv"), "1", "--stream"));
    expect_same_file(tc_path("fit1.csv"), tc_path("fit2.csv"));
    expect_same_file(tc_path("fit1.csv"), tc_path("whole.csv"));
    expect_same_file(tc_path("fit1.csv"), tc_path("stream.csv"));
    tc_table t;
    tc_parse_csv(one, &t);
    assert_string_equal(t.header, "u,x,y,d1_x,d1_y,d2_x,d2_y");
    expect_fit(t.v, t.rows, t.cols, &ref);
    tc_table_free(&t);
    free(one);
    tc_fit_ref_free(&ref);
    free(back);
    free(pts);
    assert_false(tc_temp_left());
}

/* The blocks do run for such a fit (their progress phase), and not for the
 * whole path. */
static void test_blocks_taken(void **state)
{
    (void)state;
    size_t n = N_NPY, d = 3;
    double *pts = tc_walk(n, d);
    const char *in = tc_write_npy("walk.npy", "<f8", 1, n, d, pts);
    const char *out = tc_path("p.npy");
    char want[1024];
    snprintf(want, sizeof want, "\nl1spline: fitting %d points into %s: ", N_NPY, out);
    tc_result r;
    TC_RUN(&r, "fit", "--order", "2", "--threads", "2", "--progress", "-o", out, in);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, want));
    tc_free(&r);
    TC_RUN(&r, "fit", "--order", "2", "--engine", "serial", "--progress", "-o", out, in);
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.err, want));
    assert_non_null(strstr(r.err, "\nl1spline: fitting 50000 points: "));
    tc_free(&r);
    free(pts);
}

/* The failing fit's team: the blocks' second thread. Under TSan one thread:
 * the whole-input fit that words the failure opens the library's OpenMP
 * regions again, and TSan, blind to libgomp's wake-up of its pooled
 * threads, reports their shared variables (src/team.c) as a race. */
#if defined(__SANITIZE_THREAD__)
#define FAIL_THREADS "1"
#else
#define FAIL_THREADS "2"
#endif

/* A duplicate point in the last block, and one in the first: the whole
 * path's message and status, the old output untouched, no temporary. */
static void test_late_failure(void **state)
{
    (void)state;
    size_t n = N_NPY, d = 3;
    size_t at[] = {45001, 3};
    for (int k = 0; k < 2; k++) {
        double *pts = tc_walk(n, d);
        memcpy(pts + at[k] * d, pts + (at[k] - 1) * d, d * sizeof(double));
        const char *in = tc_write_npy("dup.npy", "<f8", 1, n, d, pts);
        const char *out = tc_write_text("old.npy", "old content\n");
        tc_result a, b;
        TC_RUN(&a, "fit", "--order", "2", "--threads", FAIL_THREADS, "-o", out, in);
        TC_RUN(&b, "fit", "--order", "2", "--engine", "serial", "-o", out, in);
        assert_int_equal(a.status, 2);
        assert_int_equal(b.status, 2);
        assert_string_equal(a.err, b.err);
        char want[64];
        snprintf(want, sizeof want, "record %zu", at[k]);
        assert_non_null(strstr(a.err, want));
        assert_non_null(strstr(a.err, "duplicate point"));
        size_t len;
        char *old = tc_read(out, &len);
        assert_string_equal(old, "old content\n");
        free(old);
        assert_false(tc_temp_left());
        tc_free(&a);
        tc_free(&b);
        free(pts);
    }
}

/* An existing output (its page cache dropped early) is replaced whole. */
static void test_replace(void **state)
{
    (void)state;
    size_t n = N_NPY, d = 3;
    double *pts = tc_walk(n, d);
    const char *in = tc_write_npy("walk.npy", "<f8", 1, n, d, pts);
    const char *out = tc_path("re.npy");
    free(run_out(in, out, "2", NULL));
    free(run_out(in, tc_path("fresh.npy"), "1", NULL));
    /* A longer old file: the new one is not its prefix overwritten. */
    char *big = malloc((size_t)tc_size(out) * 2);
    memset(big, 'x', (size_t)tc_size(out) * 2);
    tc_write("re.npy", big, (size_t)tc_size(out) * 2);
    free(big);
    free(run_out(in, out, "2", NULL));
    expect_same_file(out, tc_path("fresh.npy"));
    assert_false(tc_temp_left());
    free(pts);
}

/* A file-size limit in the middle of the blocks (binary rows at their
 * offsets, CSV in order): one line, status 1, nothing left behind. */
static void test_write_limit(void **state)
{
    (void)state;
    size_t n = N_NPY, d = 3;
    double *pts = tc_walk(n, d);
    const char *in = tc_write_npy("walk.npy", "<f8", 1, n, d, pts);
    const char *outs[] = {tc_path("lim.npy"), tc_path("lim.csv")};
    for (int k = 0; k < 2; k++) {
        tc_child c = tc_start(
            (const char *const[]){"fit", "--order", "2", "--threads", "2", "-o", outs[k], in, NULL},
            0, 1000000);
        int st = tc_wait(&c);
        assert_true(WIFEXITED(st));
        assert_int_equal(WEXITSTATUS(st), 1);
        char *err = tc_read(tc_path("stderr.txt"), NULL);
        char want[1024];
        snprintf(want, sizeof want, "l1spline: write error on '%s': File too large\n", outs[k]);
        assert_string_equal(err, want);
        free(err);
        assert_false(tc_exists(outs[k]));
        assert_false(tc_temp_left());
    }
    free(pts);
}

/* Non-finite values in a large binary input: the check over the team
 * reports the first in input order, whichever thread scans it. */
static void test_first_bad_value(void **state)
{
    (void)state;
    size_t n = N_NPY, d = 3;
    double *pts = tc_walk(n, d);
    pts[45000 * d + 2] = NAN;
    const char *in1 = tc_write_npy("bad1.npy", "<f8", 1, n, d, pts);
    pts[10000 * d + 1] = INFINITY;
    const char *in2 = tc_write_npy("bad2.npy", "<f8", 1, n, d, pts);
    const char *t[] = {"1", "2", "3"};
    for (int k = 0; k < 3; k++) {
        tc_result a, b;
        TC_RUN(&a, "fit", "--order", "2", "--threads", t[k], "-o", tc_path("bad.npy"), in1);
        TC_RUN(&b, "fit", "--order", "2", "--threads", t[k], "-o", tc_path("bad.npy"), in2);
        assert_int_equal(a.status, 2);
        assert_int_equal(b.status, 2);
        tc_expect_err(&a, "%s: record 45000, column 2: not a finite number: nan", in1);
        tc_expect_err(&b, "%s: record 10000, column 1: not a finite number: inf", in2);
        assert_false(tc_exists(tc_path("bad.npy")));
        tc_free(&a);
        tc_free(&b);
    }
    free(pts);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_npy_same_bytes),  cmocka_unit_test(test_csv_same_bytes),
        cmocka_unit_test(test_blocks_taken),    cmocka_unit_test(test_late_failure),
        cmocka_unit_test(test_replace),         cmocka_unit_test(test_write_limit),
        cmocka_unit_test(test_first_bad_value), cmocka_unit_test(test_options_same_bytes),
    };
    return cmocka_run_group_tests(tests, tc_setup, tc_teardown);
}
