/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Allocation failure at every allocation: the library's fit, curve build
 * and stream (tests/fault/fault_lib, every engine) and the command line's
 * fit (batch and stream), sample and plot run under an interposed
 * allocator (tests/fault/failalloc.c, LD_PRELOAD) that fails allocation k,
 * for every k the run makes (the command line on one thread, which keeps
 * the count near 40: the library's runs cover its threads). Each run ends
 * normally: the library with
 * L1S_ERR_NOMEM (or success through a fallback), the command line with
 * status 1 and one line, no output file and no temporary file, or with
 * status 0 and exactly the bytes of the run without a failure. In the
 * ASan build LeakSanitizer turns any leak on these paths into a failure.
 */
#include "test_cli_support.h"

static char shim[1024], driver[1024];
static const char *curve_csv, *line_csv;

static int group_setup(void **state)
{
    if (tc_setup(state) != 0)
        return -1;
    const char *bin = getenv("L1S_BINARY_DIR");
    if (!bin)
        return -1;
    snprintf(shim, sizeof shim, "%s/tests/fault/l1s_failalloc.so", bin);
    snprintf(driver, sizeof driver, "%s/tests/fault/l1s_fault_lib", bin);
    char text[4096];
    size_t len = 0;
    for (int i = 0; i < 60; i++)
        len += (size_t)snprintf(text + len, sizeof text - len, "%d,%d,%d\n", i % 9, (i * i) % 11,
                                i / 7);
    curve_csv = strdup(tc_write("curve.csv", text, len));
    line_csv = strdup(tc_write_text("line.csv", "0,0\n1,1\n2,0\n3,2\n4,2\n5,1\n6,4\n"));
    return 0;
}

static int group_teardown(void **state)
{
    free((void *)curve_csv);
    free((void *)line_csv);
    return tc_teardown(state);
}

typedef struct run {
    int status; /* raw wait status */
    char *err;
} run;

/* Runs argv under the shim, failing allocation k (0: none); the number of
 * allocations counted goes to *count when count is not NULL. */
static run run_failing(const char *const *argv, long k, long *count, const char *in, int one_thread)
{
    char fail[64], report[600], asan[1024], preload[1100];
    snprintf(fail, sizeof fail, "L1S_FAULT_ALLOC=%ld", k);
    snprintf(report, sizeof report, "L1S_FAULT_REPORT=%s", tc_path("count.txt"));
    const char *old_asan = getenv("ASAN_OPTIONS");
    /* The shim comes before the sanitizer's runtime in the library list. */
    snprintf(asan, sizeof asan, "ASAN_OPTIONS=%s%sverify_asan_link_order=0",
             old_asan ? old_asan : "", old_asan ? ":" : "");
    snprintf(preload, sizeof preload, "LD_PRELOAD=%s", shim);
    const char *env[256];
    size_t n = 0;
    for (char **e = environ; *e && n < 250; e++)
        if (strncmp(*e, "LD_PRELOAD=", 11) && strncmp(*e, "ASAN_OPTIONS=", 13) &&
            strncmp(*e, "L1S_FAULT_", 10) && strncmp(*e, "OMP_NUM_THREADS=", 16))
            env[n++] = *e;
    env[n++] = fail;
    env[n++] = report;
    env[n++] = asan;
    env[n++] = preload;
    if (one_thread)
        env[n++] = "OMP_NUM_THREADS=1";
    env[n] = NULL;
    unlink(tc_path("count.txt"));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, in ? in : "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, tc_path("stdout.txt"), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_addopen(&fa, 2, tc_path("stderr.txt"), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    pid_t pid;
    assert_int_equal(posix_spawn(&pid, argv[0], &fa, NULL, (char *const *)argv, (char *const *)env),
                     0);
    posix_spawn_file_actions_destroy(&fa);
    run r;
    assert_int_equal(waitpid(pid, &r.status, 0), pid);
    r.err = tc_read(tc_path("stderr.txt"), NULL);
    assert_non_null(r.err);
    if (count) {
        char *c = tc_read(tc_path("count.txt"), NULL);
        assert_non_null(c);
        *count = strtol(c, NULL, 10);
        free(c);
    }
    return r;
}

/* ---- the library ---- */

static void test_library(void **state)
{
    (void)state;
    static const char *const what[] = {"fit", "curve", "stream", "pieces"};
    static const char *const engines[] = {"serial", "batch", "pipeline"};
    for (size_t w = 0; w < 4; w++)
        for (size_t e = 0; e < 3; e++) {
            const char *argv[] = {driver, what[w], engines[e], NULL};
            long total;
            run r = run_failing(argv, 0, &total, NULL, 0);
            assert_true(WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0);
            free(r.err);
            assert_true(total > 0);
            long nomem = 0;
            for (long k = 1; k <= total; k++) {
                r = run_failing(argv, k, NULL, NULL, 0);
                if (!WIFEXITED(r.status) ||
                    (WEXITSTATUS(r.status) != 0 && WEXITSTATUS(r.status) != 10)) {
                    print_error("%s %s, allocation %ld of %ld: status %d: %s\n", what[w],
                                engines[e], k, total, r.status, r.err);
                    fail();
                }
                nomem += WEXITSTATUS(r.status) == 10;
                free(r.err);
            }
            /* The library's allocations are checked, not all survived. */
            assert_true(nomem > 0);
        }
}

/* ---- the command line ---- */

/* Runs a command (args after the program, `-o out` among them when out is
 * set) failing every allocation in turn. */
static void cli_loop(const char *const *args, const char *out_path, const char *in)
{
    /* tc_path's strings are a ring that the runs below reuse: copies. */
    char *out = out_path ? strdup(out_path) : NULL;
    char *stdout_copy = strdup(tc_path("stdout.txt"));
    char *argv[32];
    size_t n = 0;
    argv[n++] = strdup(tc_cli);
    for (; args[n - 1]; n++)
        argv[n] = strdup(args[n - 1]);
    argv[n] = NULL;
    long total;
    run r = run_failing((const char *const *)argv, 0, &total, in, 1);
    if (!WIFEXITED(r.status) || WEXITSTATUS(r.status) != 0)
        print_error("%s %s: %s\n", args[0], args[1], r.err);
    assert_true(WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0);
    free(r.err);
    size_t ref_len = 0;
    char *ref = tc_read(out ? out : stdout_copy, &ref_len);
    assert_non_null(ref);
    long failed = 0;
    for (long k = 1; k <= total; k++) {
        if (out)
            unlink(out);
        r = run_failing((const char *const *)argv, k, NULL, in, 1);
        int ok = WIFEXITED(r.status);
        if (ok && WEXITSTATUS(r.status) == 0) {
            /* Survived (a fallback): the same bytes. */
            size_t len = 0;
            char *got = tc_read(out ? out : stdout_copy, &len);
            ok = got && len == ref_len && memcmp(got, ref, len) == 0 && r.err[0] == '\0';
            free(got);
        } else if (ok) {
            /* One line, status 1, nothing left behind. */
            const char *nl = strchr(r.err, '\n');
            ok = WEXITSTATUS(r.status) == 1 && strncmp(r.err, "l1spline: ", 10) == 0 && nl &&
                 nl[1] == '\0' && (!out || !tc_exists(out)) && !tc_temp_left();
            failed++;
        }
        if (!ok) {
            print_error("%s %s, allocation %ld of %ld: status %d, stderr '%s'%s%s\n", args[0],
                        args[1], k, total, r.status, r.err,
                        out && tc_exists(out) ? " (output file left)" : "",
                        tc_temp_left() ? " (temporary file left)" : "");
            fail();
        }
        free(r.err);
    }
    assert_true(failed > 0);
    free(ref);
    free(out);
    free(stdout_copy);
    for (size_t i = 0; i < n; i++)
        free(argv[i]);
}

static void test_cli_fit(void **state)
{
    (void)state;
    const char *out = tc_path("fit.csv");
    cli_loop((const char *const[]){"fit", "--order", "2", "-o", out, curve_csv, NULL}, out, NULL);
    out = tc_path("fit.npy"); /* a fresh one: the ring of tc_path has turned */
    cli_loop((const char *const[]){"fit", "--functional", "--output-format", "npy", "-o", out,
                                   line_csv, NULL},
             out, NULL);
    /* The stream, from a file given as standard input. */
    cli_loop((const char *const[]){"fit", "--stream", "--order", "2", "-", NULL}, NULL, curve_csv);
    /* Pieces: batch and stream. */
    out = tc_path("pieces.csv");
    cli_loop((const char *const[]){"fit", "-q", "--corners", "30", "--gaps", "nan", "-o", out,
                                   curve_csv, NULL},
             out, NULL);
    cli_loop((const char *const[]){"fit", "-q", "--stream", "--corners", "30", "-", NULL}, NULL,
             curve_csv);
}

static void test_cli_sample(void **state)
{
    (void)state;
    const char *out = tc_path("sample.csv");
    cli_loop((const char *const[]){"sample", "--count", "40", "--by", "arclength", "--curvature",
                                   "-o", out, curve_csv, NULL},
             out, NULL);
}

static void test_cli_plot(void **state)
{
    (void)state;
    const char *out = tc_path("plot.svg");
    cli_loop((const char *const[]){"plot", "--curvature", "--compare", "cubic", "-o", out,
                                   curve_csv, NULL},
             out, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_library),
        cmocka_unit_test(test_cli_fit),
        cmocka_unit_test(test_cli_sample),
        cmocka_unit_test(test_cli_plot),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
