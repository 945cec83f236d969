/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The readers as a user meets them: the CSV separator rule (every mixed or
 * ambiguous row is an error naming its line and field, never a misread),
 * the same table whatever sizes the reads arrive in (read blocks of 1 to 7
 * bytes and more, files and pipes, CSV, .npy and raw), files over 1 MiB
 * without a final newline, and .npy/raw defects that give one message
 * whether the bytes come from a file or a pipe.
 *
 * The oracle for every table is the library fitting the points that the
 * test itself wrote (printf's %.17g for CSV, the .npy format's definition
 * for binary): the program's output must be those bits.
 */
#include "test_cli_support.h"

#include <signal.h>

enum { N = 300, D = 3, K = 2, COLS = 1 + (K + 1) * D };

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
    signal(SIGPIPE, SIG_IGN); /* a child that stops reading early */
    pts = tc_walk(N, D);
    for (size_t i = 0; i < N * D; i++) /* every kind of exponent and sign */
        pts[i] = ldexp(pts[i], (int)(tc_next() % 40) - 20) * (i % 7 == 3 ? -1 : 1);
    return tc_fit_ref_init(&fit, N, D, K, pts);
}

static int group_teardown(void **state)
{
    tc_fit_ref_free(&fit);
    free(pts);
    return tc_teardown(state);
}

/* ---- running with standard input from a pipe ---- */

/* Runs the program with args; standard input is a pipe into which `data`
 * is written in pieces of `piece` bytes (0: at once); L1S_READ_BLOCK is
 * `block` (0: unset). Standard output goes to out_path (NULL: r->out). */
static void run_pipe(tc_result *r, const void *data, size_t len, size_t piece, size_t block,
                     const char *out_path, const char *const *args)
{
    memset(r, 0, sizeof *r);
    const char *argv[32];
    int n = 0;
    argv[n++] = tc_cli;
    for (; args[n - 1]; n++)
        argv[n] = args[n - 1];
    argv[n] = NULL;
    char blk[32];
    if (block) {
        snprintf(blk, sizeof blk, "%zu", block);
        setenv("L1S_READ_BLOCK", blk, 1);
    }
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    const char *so = out_path ? out_path : tc_path("stdout.txt");
    const char *se = tc_path("stderr.txt");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fd[0], 0);
    posix_spawn_file_actions_addclose(&fa, fd[0]);
    posix_spawn_file_actions_addclose(&fa, fd[1]);
    posix_spawn_file_actions_addopen(&fa, 1, so, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, se, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid;
    int rc = posix_spawnp(&pid, tc_cli, &fa, NULL, (char *const *)argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    unsetenv("L1S_READ_BLOCK");
    assert_int_equal(rc, 0);
    close(fd[0]);
    const char *p = data;
    size_t step = piece ? piece : len;
    for (size_t off = 0; off < len;) {
        size_t want = len - off < step ? len - off : step;
        ssize_t k = write(fd[1], p + off, want);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            break; /* the program stopped reading (EPIPE): its message says why */
        off += (size_t)k;
    }
    close(fd[1]);
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    r->status = WEXITSTATUS(st);
    r->out = out_path ? NULL : tc_read(so, &r->out_len);
    r->err = tc_read(se, NULL);
    assert_non_null(r->err);
}

/* The program on a file (standard input /dev/null), with a read block. */
static void run_file(tc_result *r, size_t block, const char *const *args)
{
    char blk[32];
    if (block) {
        snprintf(blk, sizeof blk, "%zu", block);
        setenv("L1S_READ_BLOCK", blk, 1);
    }
    tc_run_io(r, NULL, NULL, args);
    unsetenv("L1S_READ_BLOCK");
}

/* ---- inputs written here ---- */

typedef struct buf {
    char *s;
    size_t len, cap;
} buf;

static void put(buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(buf *b, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
        va_end(ap);
        assert_true(k >= 0);
        if ((size_t)k < b->cap - b->len) {
            b->len += (size_t)k;
            return;
        }
        b->cap = b->cap * 2 + (size_t)k + 64;
        b->s = realloc(b->s, b->cap);
        assert_non_null(b->s);
    }
}

/* The points as CSV in one of several dialects: separator sep (' ' for
 * blanks), blank padding, comments, blank lines, a header, CRLF, no final
 * newline; all of them must read back as the same table. */
static buf csv_text(char sep, int variant)
{
    buf b = {0};
    const char *eol = variant & 1 ? "\r\n" : "\n";
    const char *pad = variant & 2 ? " \t" : "";
    if (sep == '\t' || sep == ' ') /* a tab in the first row would make it the separator */
        pad = variant & 2 ? "  " : "";
    if (variant & 4)
        put(&b, "# written by test_cli_readers%s%s", eol, eol);
    if (variant & 8)
        put(&b, "a%cb%c\"c\"%s", sep, sep, eol);
    for (size_t i = 0; i < N; i++) {
        for (size_t c = 0; c < D; c++)
            put(&b, "%s%s%.17g%s", c ? (char[2]){sep, 0} : "", c ? pad : "", pts[i * D + c], pad);
        if (i + 1 < N || !(variant & 16))
            put(&b, "%s", eol);
        if (variant & 4 && i % 97 == 5)
            put(&b, "%s  # a comment%s", eol, eol);
    }
    return b;
}

static void check_npy_out(const char *path)
{
    tc_npy a;
    tc_read_npy(path, &a);
    assert_int_equal(a.rows, N);
    assert_int_equal(a.cols, COLS);
    for (size_t r = 0; r < N; r++)
        for (size_t c = 0; c < COLS; c++)
            if (!tc_same_bits(a.v[r * COLS + c], ref(r, c))) {
                print_error("row %zu column %zu: %.17g, expected %.17g\n", r, c, a.v[r * COLS + c],
                            ref(r, c));
                fail();
            }
    free(a.v);
}

static const size_t blocks[] = {1, 2, 3, 4, 5, 6, 7, 64, 4093, 0};
#define NBLOCKS (sizeof blocks / sizeof blocks[0])

static size_t inputs_checked; /* rotates the read sizes over the inputs */

/* One input through several read sizes (1 byte, one of 2..7, 4093 and the
 * default, rotating over the inputs so that all of 1..7 are used), from a
 * file and from a pipe fed in pieces of 1..7 bytes: the fit's output is
 * the library's, to the bit, every time. */
static void check_every_block(const char *file_path, const char *data, size_t len,
                              const char *const *extra)
{
    char file[512]; /* tc_path's ring is reused by every run */
    snprintf(file, sizeof file, "%s", file_path);
    const char *out = tc_path("blocks_out.npy");
    size_t mine[] = {1, 2 + inputs_checked++ % 6, 4093, 0};
    for (size_t k = 0; k < sizeof mine / sizeof mine[0]; k++)
        for (int pipe_in = 0; pipe_in < 2; pipe_in++) {
            const char *args[16];
            int n = 0;
            args[n++] = "fit";
            args[n++] = "--order";
            args[n++] = "2";
            for (size_t e = 0; extra && extra[e]; e++)
                args[n++] = extra[e];
            args[n++] = "-o";
            args[n++] = out;
            args[n++] = pipe_in ? "-" : file;
            args[n] = NULL;
            tc_result r;
            if (pipe_in)
                run_pipe(&r, data, len, mine[k] ? (mine[k] + k) % 7 + 1 : 0, mine[k], NULL, args);
            else
                run_file(&r, mine[k], args);
            if (r.status != 0)
                print_error("%s, block %zu, %s: %s", file, mine[k], pipe_in ? "pipe" : "file",
                            r.err);
            assert_int_equal(r.status, 0);
            check_npy_out(out);
            tc_free(&r);
        }
}

static void test_csv_every_block(void **state)
{
    (void)state;
    static const char seps[] = {',', ';', '\t', ' '};
    static const int variants[] = {0, 31, 5, 18, 10};
    for (size_t s = 0; s < sizeof seps; s++)
        for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
            if (seps[s] == ' ' && variants[v] & 8)
                continue; /* a header of blank-separated names: covered below */
            buf b = csv_text(seps[s], variants[v]);
            const char *p = tc_write("blocks.csv", b.s, b.len);
            check_every_block(p, b.s, b.len, NULL);
            free(b.s);
        }
}

/* The .npy writer of the test support, into memory. */
static char *npy_mem(const char *name, const char *descr, int version, size_t *len)
{
    const char *p = tc_write_npy(name, descr, version, N, D, pts);
    return tc_read(p, len);
}

static void test_binary_every_block(void **state)
{
    (void)state;
    size_t len = 0;
    char *s = npy_mem("blocks.npy", "<f8", 1, &len);
    check_every_block(tc_path("blocks.npy"), s, len, NULL);
    free(s);
    s = npy_mem("blocks2.npy", ">f8", 2, &len);
    check_every_block(tc_path("blocks2.npy"), s, len, NULL);
    free(s);
    /* raw: the points' bytes, little-endian float64 */
    unsigned char *raw = malloc(N * D * 8);
    assert_non_null(raw);
    for (size_t i = 0; i < N * D; i++) {
        uint64_t bits;
        memcpy(&bits, &pts[i], 8);
        for (int k = 0; k < 8; k++)
            raw[i * 8 + k] = (unsigned char)(bits >> (8 * k));
    }
    const char *p = tc_write("blocks.raw", raw, N * D * 8);
    check_every_block(p, (const char *)raw, N * D * 8, (const char *const[]){"--dim", "3", NULL});
    free(raw);
}

/* float32 .npy: the values are the floats, widened exactly. */
static void test_float32_blocks(void **state)
{
    (void)state;
    enum { M = 50 };
    double v[M * 2];
    for (size_t i = 0; i < M; i++) {
        v[2 * i] = (double)i;
        v[2 * i + 1] = (double)(float)(0.1 * (double)i * (double)i - 3.3);
    }
    char p[512];
    snprintf(p, sizeof p, "%s", tc_write_npy("f4.npy", "<f4", 1, M, 2, v));
    size_t len = 0;
    char *s = tc_read(p, &len);
    for (size_t k = 0; k < NBLOCKS; k++)
        for (int pipe_in = 0; pipe_in < 2; pipe_in++) {
            const char *out = tc_path("f4_out.npy");
            const char *const args[] = {"fit", "--functional", "-o", out, pipe_in ? "-" : p, NULL};
            tc_result r;
            if (pipe_in)
                run_pipe(&r, s, len, 3, blocks[k], NULL, args);
            else
                run_file(&r, blocks[k], args);
            assert_int_equal(r.status, 0);
            tc_npy a;
            tc_read_npy(out, &a);
            assert_int_equal(a.rows, M);
            for (size_t i = 0; i < M; i++) {
                assert_true(tc_same_bits(a.v[i * a.cols], v[2 * i]));
                assert_true(tc_same_bits(a.v[i * a.cols + 1], v[2 * i + 1]));
            }
            free(a.v);
            tc_free(&r);
        }
    free(s);
}

/* ---- more than 1 MiB, no final newline ---- */

/* A CSV of exactly `size` bytes of functional rows "i,i/4" with no final
 * newline (the first line padded with blanks to the size), read by fit
 * --functional --order 1: its first columns are the rows read. */
static void check_big_csv(size_t size, size_t block)
{
    size_t rows = size / 16;
    buf b = {0};
    put(&b, "0,0");
    size_t pad_at = b.len;
    for (size_t i = 1; i < rows; i++)
        put(&b, "\n%zu,%.17g", i, (double)i / 4);
    assert_true(b.len <= size);
    size_t pad = size - b.len;
    b.s = realloc(b.s, size + 1);
    memmove(b.s + pad_at + pad, b.s + pad_at, b.len - pad_at);
    memset(b.s + pad_at, ' ', pad);
    b.len = size;
    char p[512];
    snprintf(p, sizeof p, "%s", tc_write("big.csv", b.s, b.len));
    for (int pipe_in = 0; pipe_in < 2; pipe_in++) {
        const char *out = tc_path("big_out.npy");
        const char *const args[] = {"fit", "--functional",    "--order", "1", "-o",
                                    out,   pipe_in ? "-" : p, NULL};
        tc_result r;
        if (pipe_in)
            run_pipe(&r, b.s, b.len, 0, block, NULL, args);
        else
            run_file(&r, block, args);
        if (r.status != 0)
            print_error("size %zu block %zu: %s", size, block, r.err);
        assert_int_equal(r.status, 0);
        tc_npy a;
        tc_read_npy(out, &a);
        assert_int_equal(a.rows, rows);
        assert_int_equal(a.cols, 3);
        for (size_t i = 0; i < rows; i++) {
            assert_true(tc_same_bits(a.v[i * 3], (double)i));
            assert_true(tc_same_bits(a.v[i * 3 + 1], (double)i / 4));
            /* a straight line: the slope is exactly 1/4 */
            assert_true(tc_same_bits(a.v[i * 3 + 2], 0.25));
        }
        free(a.v);
        tc_free(&r);
    }
    free(b.s);
}

static void test_big_no_final_newline(void **state)
{
    (void)state;
    const size_t mib = (size_t)1 << 20;
    static const size_t sizes[] = {(1u << 20) - 1, 1u << 20, (1u << 20) + 1, (3u << 20) + 5};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++)
        check_big_csv(sizes[k], 0);
    check_big_csv(mib + 3, 7);
    check_big_csv(mib, 4096);
}

/* ---- the separator rule ---- */

typedef struct csv_case {
    const char *text;
    const char *message; /* NULL: reads as want */
    double want[8];      /* the rows, flattened (functional fit: x, y) */
} csv_case;

static void test_separator_rule(void **state)
{
    (void)state;
    static const csv_case cases[] = {
        /* mixed rows: never a silent misread */
        {"0,1\n1,2 3\n", "%s:2:2: not one number: '2 3' (the separator is ',', as on line 1)", {0}},
        {"0,1,2\n1,2 34,5\n",
         "%s:2:2: not one number: '2 34' (the separator is ',', as on line 1)",
         {0}},
        {"0,1\n1 2\n", "%s:2:1: not one number: '1 2' (the separator is ',', as on line 1)", {0}},
        {"0,1\n12 3,4\n",
         "%s:2:1: not one number: '12 3' (the separator is ',', as on line 1)",
         {0}},
        {"0 1\n1,2\n",
         "%s:2:1: not one number: '1,2' (the separator is blanks, as on line 1)",
         {0}},
        {"0 1\n1 2,3\n",
         "%s:2:2: not one number: '2,3' (the separator is blanks, as on line 1)",
         {0}},
        {"0;1\n1;2,5\n", "%s:2:2: not one number: '2,5' (the separator is ';', as on line 1)", {0}},
        {"0\t1\n1 2\n",
         "%s:2:1: not one number: '1 2' (the separator is a tab, as on line 1)",
         {0}},
        {"x,y\n0,1\n1;2\n",
         "%s:3:1: not one number: '1;2' (the separator is ',', as on line 2)",
         {0}},
        {"0,1\n1,2\n2,3 \t4\n",
         "%s:3:2: not one number: '3 ?4' (the separator is ',', as on line 1)",
         {0}},
        /* fields that are not one number */
        {"0,1\n1,2x\n", "%s:2:2: not a number: '2x'", {0}},
        {"0,1\n1,+-2\n", "%s:2:2: not a number: '+-2'", {0}},
        {"0,1\n1,0x10\n", "%s:2:2: not a number: '0x10'", {0}},
        {"0,1\n1,.\n", "%s:2:2: not a number: '.'", {0}},
        {"0,1\n1,1e\n", "%s:2:2: not a number: '1e'", {0}},
        {"0,1\n1,\"2\"\n", "%s:2:2: not a number: '\"2\"'", {0}},
        {"0,1\n1,2\f\n", "%s:2:2: not a number: '2?'", {0}},
        {"0,1\n1,2,\n", "%s:2:3: empty field", {0}},
        {"0,1\n1,,2\n", "%s:2:2: empty field", {0}},
        {"0,1\n1,2,3\n", "%s:2:3: expected 2 fields (as on line 1), found 3", {0}},
        {"0 1\n1 2 3\n", "%s:2:3: expected 2 fields (as on line 1), found 3", {0}},
        {"0,1\n1,1e999\n", "%s:2:2: number out of range: '1e999'", {0}},
        {"0,1\n1,-Infinity\n", "%s:2:2: not a finite number: '-Infinity'", {0}},
        /* what the rule allows, read exactly */
        {" 0 , 1 \n\t1 ,\t2\n", NULL, {0, 1, 1, 2}},
        {"0\t 1\n1 \t2\n", NULL, {0, 1, 1, 2}},
        {"0   1\n1\t\t2\n", NULL, {0, 1, 1, 2}},
        {"0;1\r\n+1.5;-.25\r\n", NULL, {0, 1, 1.5, -0.25}},
        {"x;y\n0;1e-3\n2.;1E+3", NULL, {0, 1e-3, 2, 1e3}},
        {"\xEF\xBB\xBF# c\n\n0,1\n  # c\n1,4.9e-324\n", NULL, {0, 1, 1, 4.9e-324}},
        {"0,-0\n1,1e-400\n", NULL, {0, -0.0, 1, 0}},
        {"0,0.1\n1,0.30000000000000004\n", NULL, {0, 0.1, 1, 0.30000000000000004}},
        {"0,1\n1,17976931348623157081452742373170435679807056752584499659891747680315726078002"
         "853876058955863276687817154045895351438246423432132688946418276846754670353751698604"
         "991057655128207624549009038932894407586850845513394230458323690322294816580855933212"
         "3348274797826204144723168738177180919299881250404026184124858368\n",
         NULL,
         {0, 1, 1, 1.7976931348623157e308}},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const csv_case *c = &cases[k];
        char p[512];
        snprintf(p, sizeof p, "%s", tc_write("sep.csv", c->text, strlen(c->text)));
        const char *out = tc_path("sep_out.npy");
        tc_result r;
        TC_RUN(&r, "fit", "--functional", "--order", "1", "-o", out, p);
        if (c->message) {
            if (r.status != 2)
                print_error("case %zu: status %d, stderr '%s'\n", k, r.status, r.err);
            assert_int_equal(r.status, 2);
            tc_expect_err(&r, c->message, p);
            assert_false(tc_exists(out));
        } else {
            if (r.status != 0)
                print_error("case %zu: %s", k, r.err);
            assert_int_equal(r.status, 0);
            tc_npy a;
            tc_read_npy(out, &a);
            assert_int_equal(a.rows, 2);
            for (size_t i = 0; i < 2; i++)
                for (size_t j = 0; j < 2; j++)
                    assert_true(tc_same_bits(a.v[i * a.cols + j], c->want[2 * i + j]));
            free(a.v);
        }
        tc_free(&r);
        /* The same bytes through a pipe, read a byte at a time: the same. */
        run_pipe(
            &r, c->text, strlen(c->text), 1, 1, NULL,
            (const char *const[]){"fit", "--functional", "--order", "1", "-o", out, "-", NULL});
        if (c->message) {
            char want[512];
            snprintf(want, sizeof want, c->message, "<stdin>");
            tc_expect_err(&r, "%s", want);
        } else {
            assert_int_equal(r.status, 0);
        }
        tc_free(&r);
    }
}

/* sample --at reads its parameters with the same CSV reader. */
static void test_values_file(void **state)
{
    (void)state;
    const char *data = tc_write_text("line.csv", "0,0\n1,2\n2,4\n3,6\n");
    const char *at = tc_write_text("at.csv", "t\r\n0.5\r\n# c\r\n\r\n 2.25 \r\n3");
    tc_result r;
    TC_RUN(&r, "sample", "--functional", "--at", at, data);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "x,y\n0.5,1\n2.25,4.5\n3,6\n");
    tc_free(&r);
    const char *two = tc_write_text("at2.csv", "0.5\n1 2\n");
    TC_RUN(&r, "sample", "--functional", "--at", two, data);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, "%s:2:2: expected 1 field (as on line 1), found 2", two);
    tc_free(&r);
    const char *wide = tc_write_text("at3.csv", "0.5,1\n");
    TC_RUN(&r, "sample", "--functional", "--at", wide, data);
    assert_int_equal(r.status, 2);
    tc_expect_err(&r, "%s:1:2: expected one number per line, found 2 fields", wide);
    tc_free(&r);
}

/* ---- binary defects: one message, file or pipe ---- */

/* A .npy of a header dictionary (version 1 or 2) and `data` bytes of
 * values v[i] = i + 0.5, with NaN at value nan_at (SIZE_MAX: none). */
static buf npy_raw(const char *dict, int version, size_t data, size_t nan_at)
{
    size_t pre = version == 1 ? 10 : 12, hl = strlen(dict) + 1;
    while ((pre + hl) % 64)
        hl++;
    buf b = {calloc(pre + hl + data + 1, 1), pre + hl + data, pre + hl + data + 1};
    memcpy(b.s, "\x93NUMPY", 6);
    b.s[6] = (char)version;
    for (int k = 0; k < (version == 1 ? 2 : 4); k++)
        b.s[8 + k] = (char)(hl >> (8 * k));
    memset(b.s + pre, ' ', hl);
    memcpy(b.s + pre, dict, strlen(dict));
    b.s[pre + hl - 1] = '\n';
    for (size_t i = 0; i * 8 + 8 <= data; i++) {
        double v = i == nan_at ? NAN : (double)i + 0.5;
        memcpy(b.s + pre + hl + i * 8, &v, 8);
    }
    return b;
}

#define F8(shape) "{'descr': '<f8', 'fortran_order': False, 'shape': " shape ", }"

static void check_binary_case(const char *name, const buf *b, const char *message,
                              const char *const *extra)
{
    char p[512]; /* tc_path's ring is reused by every run */
    snprintf(p, sizeof p, "%s", tc_write(name, b->s, b->len));
    /* parametric (from a pipe: a stream) at 1 byte and the default block;
     * functional (a batch read) at 3 bytes */
    static const struct {
        int functional;
        size_t block;
    } runs[] = {{0, 1}, {0, 0}, {1, 3}};
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++)
        for (int pipe_in = 0; pipe_in < 2; pipe_in++) {
            int functional = runs[k].functional;
            size_t block = runs[k].block;
            const char *out = tc_path("bin_out.csv");
            const char *args[16];
            int n = 0;
            args[n++] = "fit";
            if (functional)
                args[n++] = "--functional";
            for (size_t e = 0; extra && extra[e]; e++)
                args[n++] = extra[e];
            args[n++] = "-o";
            args[n++] = out;
            args[n++] = pipe_in ? "-" : p;
            args[n] = NULL;
            tc_result r;
            if (pipe_in)
                run_pipe(&r, b->s, b->len, block % 5 + 1, block, NULL, args);
            else
                run_file(&r, block, args);
            char want[1024];
            snprintf(want, sizeof want, message, pipe_in ? "<stdin>" : p);
            if (r.status != 2)
                print_error("%s block %zu %s: status %d\n", name, block, pipe_in ? "pipe" : "file",
                            r.status);
            assert_int_equal(r.status, 2);
            tc_expect_err(&r, "%s", want);
            assert_false(tc_exists(out));
            tc_free(&r);
        }
}

static void test_npy_one_message(void **state)
{
    (void)state;
    static const struct {
        const char *dict;
        int version;
        size_t data, nan_at;
        const char *message;
    } cases[] = {
        {F8("(0, 3)"), 1, 24, SIZE_MAX,
         "%s: wrong size: the header's shape (0, 3) needs 0 bytes of data, found 24"},
        {F8("(0,)"), 1, 1, SIZE_MAX,
         "%s: wrong size: the header's shape (0,) needs 0 bytes of data, found 1"},
        {F8("(0, 2)"), 1, 0, SIZE_MAX, "%s: no data: the input is empty"},
        {F8("(4, 2)"), 1, 56, SIZE_MAX,
         "%s: wrong size: the header's shape (4, 2) needs 64 bytes of data, found 56"},
        {F8("(4, 2)"), 2, 72, SIZE_MAX,
         "%s: wrong size: the header's shape (4, 2) needs 64 bytes of data, found 72"},
        {F8("(4, 2)"), 1, 63, 1,
         "%s: wrong size: the header's shape (4, 2) needs 64 bytes of data, found 63"},
        {F8("(4, 2)"), 1, 65, 0,
         "%s: wrong size: the header's shape (4, 2) needs 64 bytes of data, found 65"},
        {F8("(4, 2)"), 1, 64, 5, "%s: record 2, column 1: not a finite number: nan"},
        {F8("(4, 2)"), 1, 64, 0, "%s: record 0, column 0: not a finite number: nan"},
        {F8("(18446744073709551615, 2)"), 1, 64, SIZE_MAX,
         "%s: the shape (18446744073709551615, 2) is too large"},
        {F8("(18446744073709551616, 2)"), 1, 64, SIZE_MAX,
         "%s: malformed .npy header: 'shape' holds a number too large"},
        {"{'descr': '<f8', 'fortran_order': False, 'shape': (4, 2), 'shape': (4, 2)}", 1, 64,
         SIZE_MAX, "%s: malformed .npy header: 'shape' given twice"},
        {"{'descr': '<f8', 'fortran_order': Falsey, 'shape': (4, 2)}", 1, 64, SIZE_MAX,
         "%s: malformed .npy header: 'fortran_order' is neither True nor False"},
        {"{'descr': '<f8', 'fortran_order': False, 'shape': (4, 2)} x", 1, 64, SIZE_MAX,
         "%s: malformed .npy header: text after the dictionary"},
        {"{'descr': '<f8\\'', 'fortran_order': False, 'shape': (4, 2)}", 1, 64, SIZE_MAX,
         "%s: malformed .npy header: 'descr' is not a string (structured dtypes are not "
         "supported)"},
        {"{'descr': '<f8', 'fortran_order': False, 'shape': (4, 2), 'x': 1}", 1, 64, SIZE_MAX,
         "%s: malformed .npy header: unknown key (expected 'descr', 'fortran_order' and "
         "'shape')"},
        {"{'descr': '<i4', 'fortran_order': False, 'shape': (4, 2)}", 1, 32, SIZE_MAX,
         "%s: unsupported dtype '<i4' (float64 or float32 needed: '<f8' or '<f4')"},
        {"{'descr': '<f8', 'fortran_order': True, 'shape': (4, 2)}", 1, 64, SIZE_MAX,
         "%s: Fortran-order arrays are not supported (shape (4, 2); save it in C order, e.g. "
         "numpy.ascontiguousarray)"},
        {"{'descr': '<f8', 'fortran_order': False, 'shape': (4, 0)}", 1, 0, SIZE_MAX,
         "%s: the array has no columns (shape (4, 0))"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        buf b = npy_raw(cases[k].dict, cases[k].version, cases[k].data, cases[k].nan_at);
        check_binary_case("case.npy", &b, cases[k].message, NULL);
        free(b.s);
    }
    /* A dtype with a newline or a NUL in it: one line, never '<f8'. */
    static const char *const odd_descr[] = {"\n", "X"};
    for (size_t k = 0; k < 2; k++) {
        char dict[128];
        snprintf(dict, sizeof dict, "{'descr': '<f8%s', 'fortran_order': False, 'shape': (4, 2)}",
                 odd_descr[k]);
        buf b = npy_raw(dict, 1, 64, SIZE_MAX);
        char *x = memchr(b.s, 'X', b.len);
        if (x)
            *x = '\0';
        check_binary_case("descr.npy", &b,
                          "%s: unsupported dtype '<f8?' (float64 or float32 needed: '<f8' or "
                          "'<f4')",
                          NULL);
        free(b.s);
    }
    /* A header length beyond any header (version 2: four bytes). */
    buf b = npy_raw(F8("(4, 2)"), 2, 64, SIZE_MAX);
    memcpy(b.s + 8, "\xff\xff\xff\xff", 4);
    check_binary_case("hlen.npy", &b,
                      "%s: malformed .npy header: length 4294967295 (at most 16777216)", NULL);
    /* The header cut inside its dictionary. */
    b.s[8] = (char)0xf0;
    b.s[9] = b.s[10] = b.s[11] = 0;
    b.len = 40;
    check_binary_case("cut.npy", &b, "%s: truncated .npy header (40 of 252 bytes)", NULL);
    free(b.s);
}

static void test_raw_one_message(void **state)
{
    (void)state;
    buf b = npy_raw(F8("(4, 2)"), 1, 64, SIZE_MAX);
    buf body = {b.s + b.len - 64, 64, 0}; /* the values alone */
    const char *const dim[] = {"--dim", "2", NULL};
    check_binary_case("ok.raw", &body,
                      "%s: size 64 bytes is not a multiple of 24 (a record of 3 "
                      "float64 values, --dim 3)",
                      (const char *const[]){"--dim", "3", NULL});
    body.len = 60;
    check_binary_case("odd.raw", &body,
                      "%s: size 60 bytes is not a multiple of 16 (a record of 2 float64 values, "
                      "--dim 2)",
                      dim);
    free(b.s);
    /* A NaN in a body of the wrong size: the size is the first error. */
    b = npy_raw(F8("(4, 2)"), 1, 64, 2);
    body = (buf){b.s + b.len - 64, 60, 0};
    check_binary_case("nan_odd.raw", &body,
                      "%s: size 60 bytes is not a multiple of 16 (a record of 2 float64 values, "
                      "--dim 2)",
                      dim);
    body.len = 64;
    check_binary_case("nan.raw", &body, "%s: record 1, column 0: not a finite number: nan", dim);
    free(b.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_separator_rule),       cmocka_unit_test(test_values_file),
        cmocka_unit_test(test_big_no_final_newline), cmocka_unit_test(test_csv_every_block),
        cmocka_unit_test(test_binary_every_block),   cmocka_unit_test(test_float32_blocks),
        cmocka_unit_test(test_npy_one_message),      cmocka_unit_test(test_raw_one_message),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
