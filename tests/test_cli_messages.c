/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * One input, one message, whatever the path: a fit that fails at a point
 * gives the same line from the batch fit, the stream and sample, naming
 * the first failing point in input order by its line (never line 0) or
 * record; a bad row or value after that point does not change it, one
 * before it is the message. The inputs are built so that the failing point
 * is known.
 */
#include "test_cli_support.h"

static int group_setup(void **state)
{
    return tc_setup(state);
}

/* Runs every path on `path`; all must fail with status 2 and one identical
 * line, which is returned (malloc'ed). */
static char *same_message(const char *path)
{
    static const char *const paths[][6] = {
        {"fit", "--stream", NULL},
        {"fit", "--no-stream", NULL},
        {"fit", "--no-stream", "--engine", "serial", NULL},
        {"sample", "--count", "5", NULL},
    };
    char *first = NULL;
    for (size_t i = 0; i < sizeof paths / sizeof paths[0]; i++) {
        const char *args[8];
        size_t k = 0;
        for (; paths[i][k]; k++)
            args[k] = paths[i][k];
        args[k++] = "-o";
        args[k++] = tc_path("out.csv");
        args[k++] = path;
        args[k] = NULL;
        tc_result r;
        tc_run_io(&r, NULL, NULL, args);
        assert_int_equal(r.status, 2);
        assert_false(tc_exists(tc_path("out.csv")));
        assert_false(tc_temp_left());
        /* One line, never line 0 nor a message without a place. */
        assert_non_null(strchr(r.err, '\n'));
        assert_true(strchr(r.err, '\n')[1] == '\0');
        assert_null(strstr(r.err, ":0:"));
        assert_non_null(strstr(r.err, path));
        if (!first) {
            first = strdup(r.err);
        } else if (strcmp(first, r.err) != 0) {
            print_error("%s %s: '%s', first path: '%s'\n", paths[i][0], paths[i][1], r.err, first);
            fail();
        }
        tc_free(&r);
    }
    return first;
}

/* text: the file's content, or NULL for a file already written. */
static void expect(const char *name, const char *text, const char *fmt)
{
    const char *path = text ? tc_write_text(name, text) : tc_path(name);
    char *got = same_message(path);
    char want[1024] = "l1spline: ";
    size_t k = strlen(want);
    snprintf(want + k, sizeof want - k - 1, fmt, path);
    strcat(want, "\n");
    assert_string_equal(got, want);
    free(got);
}

#define LOST "the chordal parameter does not increase: the chord from the point "

/* A chord lost in rounding next to a huge parameter names its point and
 * the previous one. */
static void test_lost_chord(void **state)
{
    (void)state;
    expect("lost.csv", "0,0\n1e17,0\n1e17,1\n1e17,2\n",
           "%s:3:1: " LOST "on line 2 is lost in rounding next to a parameter this large");
    /* Comments, blank lines and a header move the lines, not the points. */
    expect("lost_lines.csv", "# scan\nx,y\n0,0\n# gap\n1e17,0\n\n1e17,1\n1e17,2\n",
           "%s:7:1: " LOST "on line 5 is lost in rounding next to a parameter this large");
}

/* The first failing point in input order wins: the batch fit finds all
 * duplicates before it sums the chords, a stream meets the points in order. */
static void test_first_in_order(void **state)
{
    (void)state;
    expect("lost_then_dup.csv", "0,0\n1e17,0\n1e17,1\n1e17,1\n5,5\n",
           "%s:3:1: " LOST "on line 2 is lost in rounding next to a parameter this large");
    expect("dup_then_lost.csv", "0,0\n1,0\n1,0\n1e17,0\n1e17,1\n",
           "%s:3:1: duplicate point: equal to the previous point on line 2 (use "
           "--drop-duplicates to drop it)");
}

/* Far into a long input (many read blocks, many stream deliveries). */
static void test_far_point(void **state)
{
    (void)state;
    enum { N = 300000 };
    size_t cap = (size_t)N * 24 + 64, len = 0;
    char *text = malloc(cap);
    assert_non_null(text);
    for (int i = 0; i < N; i++)
        len += (size_t)snprintf(text + len, cap - len, "%d,%d\n", i, (i * 7) % 13);
    len += (size_t)snprintf(text + len, cap - len, "1e17,0\n1e17,1\n");
    char want[256];
    snprintf(want, sizeof want,
             "%%s:%d:1: " LOST "on line %d is lost in rounding next to a parameter this large",
             N + 2, N + 1);
    expect("far.csv", text, want);
    free(text);
}

/* Coordinates whose chords overflow: wherever that is reported, every path
 * reports it at the same point (a library that rescales may fit it). */
static void test_overflow(void **state)
{
    (void)state;
    const char *path =
        tc_write_text("overflow.csv", "0,0\n1,0\n1e308,0\n-1e308,0\n2,0\n2,0\n3,0\n");
    tc_result r;
    TC_RUN(&r, "fit", "--no-stream", path);
    int fails = r.status != 0;
    tc_free(&r);
    if (!fails)
        return;
    char *got = same_message(path);
    char want[600];
    snprintf(want, sizeof want, "l1spline: %s:4:1: ", path);
    assert_memory_equal(got, want, strlen(want));
    free(got);
}

/* `cat path | l1spline fit - -o out` (a pipe: the stream) must fail with
 * status 2 and the line want_fmt with "<stdin>" for %s, in every read size. */
static void expect_pipe(const char *path, const char *want_fmt)
{
    static const char *const blocks[] = {NULL, "1", "7", "64", "4096"};
    char cmd[1600], want[1024] = "l1spline: ";
    size_t k = strlen(want);
    snprintf(want + k, sizeof want - k - 1, want_fmt, "<stdin>");
    strcat(want, "\n");
    snprintf(cmd, sizeof cmd, "cat '%s' | '%s' fit - -o '%s'", path, tc_cli, tc_path("out.csv"));
    for (size_t i = 0; i < sizeof blocks / sizeof blocks[0]; i++) {
        if (blocks[i])
            setenv("L1S_READ_BLOCK", blocks[i], 1);
        tc_result r;
        tc_spawn(&r, "/bin/sh", NULL, NULL, (const char *const[]){"-c", cmd, NULL});
        unsetenv("L1S_READ_BLOCK");
        assert_int_equal(r.status, 2);
        assert_false(tc_exists(tc_path("out.csv")));
        if (strcmp(r.err, want) != 0) {
            print_error("read block %s: '%s', expected '%s'\n", blocks[i] ? blocks[i] : "default",
                        r.err, want);
            fail();
        }
        tc_free(&r);
    }
}

#define DUP3                                                                                       \
    "%s:3:1: duplicate point: equal to the previous point on line 2 (use --drop-duplicates "       \
    "to drop it)"

/* A failing point and a bad row: the first in input order wins, from a
 * file (batch, stream, sample) and from a pipe, whatever the read size. */
static void test_point_then_row(void **state)
{
    (void)state;
    const char *dup_then_x = "0,0\n1,0.5\n1,0.5\n2,1\n3,0\n4,x\n5,2\n6,1\n";
    expect("dup_then_x.csv", dup_then_x, DUP3);
    expect_pipe(tc_path("dup_then_x.csv"), DUP3);
    const char *x_then_dup = "0,0\n1,0.5\n2,1\n3,x\n4,2\n4,2\n6,1\n";
    expect("x_then_dup.csv", x_then_dup, "%s:4:2: not a number: 'x'");
    expect_pipe(tc_path("x_then_dup.csv"), "%s:4:2: not a number: 'x'");
    /* A bad row of another kind (a field too many), far from the point. */
    enum { N = 20000 };
    size_t cap = (size_t)N * 24 + 64, len = 0;
    char *text = malloc(cap);
    assert_non_null(text);
    for (int i = 0; i < N; i++) {
        int x = i == 5001 ? 5000 : i; /* line 5002 repeats line 5001 */
        len += (size_t)snprintf(text + len, cap - len, i == 15000 ? "%d,%d,1\n" : "%d,%d\n", x,
                                i == 5001 ? (5000 * 7) % 13 : (i * 7) % 13);
    }
    const char *far = "%s:5002:1: duplicate point: equal to the previous point on line 5001 (use "
                      "--drop-duplicates to drop it)";
    expect("far_dup_then_row.csv", text, far);
    expect_pipe(tc_path("far_dup_then_row.csv"), far);
    free(text);
}

/* The same in binary: a duplicate record before a NaN, and after one. */
static void test_point_then_value(void **state)
{
    (void)state;
    enum { N = 100 };
    double v[2 * N];
    for (int i = 0; i < N; i++) {
        v[2 * i] = i;
        v[2 * i + 1] = (i * 7) % 13;
    }
    v[2 * 20] = v[2 * 19];
    v[2 * 20 + 1] = v[2 * 19 + 1]; /* record 20 repeats record 19 */
    v[2 * 50 + 1] = NAN;
    const char *dn = tc_write_npy("dup_then_nan.npy", "<f8", 1, N, 2, v);
    const char *dup20 = "%s: record 20: duplicate point: equal to the previous point at record 19 "
                        "(use --drop-duplicates to drop it)";
    expect("dup_then_nan.npy", NULL, dup20);
    (void)dn;
    expect_pipe(tc_path("dup_then_nan.npy"), dup20);
    v[2 * 20] = 20; /* no duplicate there, one after the NaN */
    v[2 * 60] = v[2 * 59];
    v[2 * 60 + 1] = v[2 * 59 + 1];
    tc_write_npy("nan_then_dup.npy", "<f8", 1, N, 2, v);
    const char *nan50 = "%s: record 50, column 1: not a finite number: nan";
    expect("nan_then_dup.npy", NULL, nan50);
    expect_pipe(tc_path("nan_then_dup.npy"), nan50);
}

/* From a pipe to standard output: the rows written before the message of
 * a bad row are final rows, the bits of a fit of the rows before it (whose
 * last 2K rows a longer input would change: none of those is written). */
static void test_rows_before_bad_row(void **state)
{
    (void)state;
    enum { R = 3000, D = 2, K = 2 };
    double *pts = tc_walk(R, D);
    size_t cap = (size_t)R * 64 + 64, len = 0;
    char *text = malloc(cap);
    assert_non_null(text);
    for (size_t i = 0; i < R; i++)
        len += (size_t)snprintf(text + len, cap - len, "%.17g,%.17g\n", pts[2 * i], pts[2 * i + 1]);
    snprintf(text + len, cap - len, "1,2,3\n");
    const char *path = tc_write_text("rows_then_bad.csv", text);
    free(text);
    tc_fit_ref fit;
    assert_int_equal(tc_fit_ref_init(&fit, R, D, K, pts), 0);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "cat '%s' | '%s' fit --order 2 -", path, tc_cli);
    tc_result r;
    tc_spawn(&r, "/bin/sh", NULL, NULL, (const char *const[]){"-c", cmd, NULL});
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, "l1spline: <stdin>:3001:3: expected 2 fields (as on line 1), "
                               "found 3\n");
    tc_table t;
    tc_parse_csv(r.out, &t);
    assert_int_equal(t.cols, 1 + (K + 1) * D);
    assert_true(t.rows <= R - 2 * K);
    assert_true(t.rows >= R / 2); /* what was final, in the blocks read */
    for (size_t i = 0; i < t.rows; i++)
        for (size_t c = 0; c < t.cols; c++)
            assert_true(tc_same_bits(t.v[i * t.cols + c], tc_fit_ref_at(&fit, i, c)));
    tc_table_free(&t);
    tc_free(&r);
    tc_fit_ref_free(&fit);
    free(pts);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lost_chord),          cmocka_unit_test(test_first_in_order),
        cmocka_unit_test(test_far_point),           cmocka_unit_test(test_overflow),
        cmocka_unit_test(test_point_then_row),      cmocka_unit_test(test_point_then_value),
        cmocka_unit_test(test_rows_before_bad_row),
    };
    return cmocka_run_group_tests(tests, group_setup, tc_teardown);
}
