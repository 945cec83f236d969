/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Helpers of the command-line tests (test_cli_*.c): a scratch directory,
 * files, running $L1S_CLI as a user would (posix_spawn), CSV and .npy read
 * back by code independent of the program's own readers, and xmllint.
 * Header-only (static inline) so that every test file takes what it uses.
 */
#ifndef L1S_TEST_CLI_SUPPORT_H
#define L1S_TEST_CLI_SUPPORT_H

/* wait4 (the child's peak memory); include this header first. */
#define _DEFAULT_SOURCE

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "l1spline/l1spline.h"

extern char **environ;

static char tc_dir[256];
static const char *tc_cli;

/* ---- files ---- */

static inline const char *tc_path(const char *name)
{
    static char buf[64][512]; /* a ring: paths stay valid for a while */
    static int k;
    char *p = buf[k++ % 64];
    snprintf(p, 512, "%s/%s", tc_dir, name);
    return p;
}

static inline const char *tc_write(const char *name, const void *data, size_t len)
{
    const char *p = tc_path(name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
    return p;
}

static inline const char *tc_write_text(const char *name, const char *text)
{
    return tc_write(name, text, strlen(text));
}

static inline char *tc_read(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, n = 0, got;
    char *s = malloc(cap);
    assert_non_null(s);
    while ((got = fread(s + n, 1, cap - n - 1, f)) > 0) {
        n += got;
        if (cap - n < 2) {
            cap *= 2;
            char *g = realloc(s, cap);
            assert_non_null(g);
            s = g;
        }
    }
    fclose(f);
    s[n] = '\0';
    if (len)
        *len = n;
    return s;
}

static inline int tc_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static inline long tc_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* No temporary output file left anywhere in the directory. */
static inline int tc_temp_left(void)
{
    DIR *d = opendir(tc_dir);
    assert_non_null(d);
    int found = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        found |= strstr(e->d_name, ".tmp.") != NULL;
    closedir(d);
    return found;
}

static inline void tc_rm_tree(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char p[2048];
        if ((size_t)snprintf(p, sizeof p, "%.1000s/%.1000s", dir, e->d_name) >= sizeof p)
            continue;
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
            tc_rm_tree(p);
        else
            unlink(p);
    }
    closedir(d);
    rmdir(dir);
}

static inline int tc_setup(void **state)
{
    (void)state;
    tc_cli = getenv("L1S_CLI");
    if (!tc_cli || !*tc_cli)
        return -1;
    const char *tmp = getenv("TMPDIR");
    snprintf(tc_dir, sizeof tc_dir, "%s/l1s_cli_XXXXXX", tmp && *tmp ? tmp : "/tmp");
    return mkdtemp(tc_dir) ? 0 : -1;
}

static inline int tc_teardown(void **state)
{
    (void)state;
    tc_rm_tree(tc_dir);
    return 0;
}

/* ---- processes ---- */

typedef struct tc_result {
    int status;
    char *out, *err;
    size_t out_len;
    long maxrss_kb;
} tc_result;

static inline void tc_free(tc_result *r)
{
    free(r->out);
    free(r->err);
    memset(r, 0, sizeof *r);
}

/* Runs prog with args (NULL-terminated, without argv[0]); standard input
 * from in_path (NULL: /dev/null), standard output to out_path (NULL: read
 * back into r->out). */
static inline void tc_spawn(tc_result *r, const char *prog, const char *in_path,
                            const char *out_path, const char *const *args)
{
    memset(r, 0, sizeof *r);
    const char *argv[64];
    int n = 0;
    argv[n++] = prog;
    for (; args[n - 1]; n++) {
        assert_true(n < 63);
        argv[n] = args[n - 1];
    }
    argv[n] = NULL;
    const char *so = out_path ? out_path : tc_path("stdout.txt");
    const char *se = tc_path("stderr.txt");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, in_path ? in_path : "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, so, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, se, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid;
    int rc = posix_spawnp(&pid, prog, &fa, NULL, (char *const *)argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    assert_int_equal(rc, 0);
    int st;
    struct rusage ru;
    assert_int_equal(wait4(pid, &st, 0, &ru), pid);
    assert_true(WIFEXITED(st));
    r->status = WEXITSTATUS(st);
    r->maxrss_kb = ru.ru_maxrss;
    r->out = out_path ? NULL : tc_read(so, &r->out_len);
    r->err = tc_read(se, NULL);
    assert_non_null(r->err);
}

static inline void tc_run_io(tc_result *r, const char *in_path, const char *out_path,
                             const char *const *args)
{
    tc_spawn(r, tc_cli, in_path, out_path, args);
}

#define TC_RUN(r, ...) tc_run_io(r, NULL, NULL, (const char *const[]){__VA_ARGS__, NULL})
#define TC_RUN_IN(r, in, ...) tc_run_io(r, in, NULL, (const char *const[]){__VA_ARGS__, NULL})

/* A child started by tc_start, for tests of limits and signals. */
typedef struct tc_child {
    pid_t pid;
    int in; /* write end of its standard input when piped, else -1 */
} tc_child;

/* Starts $L1S_CLI with args (NULL-terminated, without argv[0]); standard
 * input a pipe (pipe_in) or /dev/null, standard output and error into
 * stdout.txt and stderr.txt; fsize_limit > 0: RLIMIT_FSIZE in the child
 * (bytes). The child gets the default action of every signal. */
static inline tc_child tc_start(const char *const *args, int pipe_in, long fsize_limit)
{
    const char *argv[64];
    int n = 0;
    argv[n++] = tc_cli;
    for (; args[n - 1]; n++) {
        assert_true(n < 63);
        argv[n] = args[n - 1];
    }
    argv[n] = NULL;
    const char *so = tc_path("stdout.txt"), *se = tc_path("stderr.txt");
    int p[2] = {-1, -1};
    if (pipe_in)
        assert_int_equal(pipe(p), 0);
    tc_child c = {fork(), -1};
    assert_true(c.pid >= 0);
    if (c.pid == 0) {
        for (int sig = 1; sig < 32; sig++)
            signal(sig, SIG_DFL);
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, NULL);
        int in = pipe_in ? p[0] : open("/dev/null", O_RDONLY);
        int out = open(so, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int err = open(se, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || out < 0 || err < 0 || dup2(in, 0) < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0)
            _exit(126);
        if (pipe_in)
            close(p[1]);
        if (fsize_limit > 0) {
            struct rlimit lim = {(rlim_t)fsize_limit, (rlim_t)fsize_limit};
            if (setrlimit(RLIMIT_FSIZE, &lim) != 0)
                _exit(126);
        }
        execv(tc_cli, (char *const *)argv);
        _exit(127);
    }
    if (pipe_in) {
        close(p[0]);
        c.in = p[1];
    }
    return c;
}

/* Waits for the child; returns its raw wait status. */
static inline int tc_wait(tc_child *c)
{
    if (c->in >= 0)
        close(c->in);
    c->in = -1;
    int st;
    assert_int_equal(waitpid(c->pid, &st, 0), c->pid);
    return st;
}

/* The size of the temporary output file in the directory, -1 if none. */
static inline long tc_temp_size(void)
{
    DIR *d = opendir(tc_dir);
    assert_non_null(d);
    long size = -1;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp."))
            size = tc_size(tc_path(e->d_name));
    closedir(d);
    return size;
}

/* 1 when xmllint accepts the file as well-formed XML (skips when absent). */
static inline int tc_xml_ok(const char *path)
{
    if (!tc_exists("/usr/bin/xmllint"))
        return -1;
    tc_result r;
    tc_spawn(&r, "/usr/bin/xmllint", NULL, NULL, (const char *const[]){"--noout", path, NULL});
    int ok = r.status == 0 && r.err[0] == '\0';
    if (!ok)
        print_error("xmllint %s: %s\n", path, r.err);
    tc_free(&r);
    return ok;
}

/* ---- numbers ---- */

static inline int tc_same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static uint64_t tc_rng = 0x9E3779B97F4A7C15ull;
static inline uint64_t tc_next(void)
{
    tc_rng ^= tc_rng << 13;
    tc_rng ^= tc_rng >> 7;
    tc_rng ^= tc_rng << 17;
    return tc_rng;
}
static inline double tc_uniform(void)
{
    return (double)(tc_next() >> 11) * 0x1p-53;
}

/* A random walk in R^d (no two consecutive points equal). */
static inline double *tc_walk(size_t n, size_t d)
{
    double *p = malloc(n * d * sizeof(double));
    assert_non_null(p);
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < d; c++)
            p[i * d + c] = (i ? p[(i - 1) * d + c] : 0) + tc_uniform() - 0.3 * (double)c + 0.01;
    return p;
}

/* What `l1spline fit --order k` writes for n x d points, as the library
 * computes it: row r, column c (u, then D^0 = the points, D^1..D^k). */
typedef struct tc_fit_ref {
    size_t n, d;
    const double *pts;
    double *u, *deriv;
} tc_fit_ref;

/* 0, or -1 when the fit fails. */
static inline int tc_fit_ref_init(tc_fit_ref *f, size_t n, size_t d, int k, const double *pts)
{
    l1s_options o;
    l1s_options_init(&o);
    o.order = k;
    *f = (tc_fit_ref){n, d, pts, malloc(n * sizeof(double)),
                      malloc((size_t)k * n * d * sizeof(double))};
    return f->u && f->deriv && l1s_fit_curve(n, d, pts, NULL, &o, f->u, f->deriv, NULL) == L1S_OK
               ? 0
               : -1;
}

static inline double tc_fit_ref_at(const tc_fit_ref *f, size_t r, size_t c)
{
    if (c == 0)
        return f->u[r];
    c--;
    size_t j = c / f->d, q = c % f->d;
    return j == 0 ? f->pts[r * f->d + q] : f->deriv[(j - 1) * f->n * f->d + r * f->d + q];
}

static inline void tc_fit_ref_free(tc_fit_ref *f)
{
    free(f->u);
    free(f->deriv);
}

/* ---- CSV back ---- */

typedef struct tc_table {
    size_t rows, cols;
    double *v;
    char *header;
} tc_table;

static inline void tc_table_free(tc_table *t)
{
    free(t->v);
    free(t->header);
    memset(t, 0, sizeof *t);
}

/* A header line, then comma-separated numbers (strtod). */
static inline void tc_parse_csv(const char *s, tc_table *t)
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
    for (const char *p = nl + 1; *p; t->rows++) {
        if (t->rows == cap) {
            cap *= 2;
            t->v = realloc(t->v, cap * t->cols * sizeof(double));
        }
        for (size_t c = 0; c < t->cols; c++) {
            char *end;
            t->v[t->rows * t->cols + c] = strtod(p, &end);
            assert_true(end > p);
            p = end;
            assert_int_equal(*p, c + 1 < t->cols ? ',' : '\n');
            p++;
        }
    }
}

/* ---- .npy, written and read here from the format's definition ---- */

/* A .npy file of rows x cols values: descr '<f8', '<f4' or '>f8';
 * version 1 or 2; shape 1-D when cols == 0 (then rows values). */
static inline const char *tc_write_npy(const char *name, const char *descr, int version,
                                       size_t rows, size_t cols, const double *v)
{
    char dict[256];
    if (cols == 0)
        snprintf(dict, sizeof dict, "{'descr': '%s', 'fortran_order': False, 'shape': (%zu,), }",
                 descr, rows);
    else
        snprintf(dict, sizeof dict,
                 "{'descr': '%s', 'fortran_order': False, 'shape': (%zu, %zu), }", descr, rows,
                 cols);
    size_t pre = version == 1 ? 10 : 12, hl = strlen(dict) + 1;
    while ((pre + hl) % 64)
        hl++;
    size_t count = rows * (cols ? cols : 1), item = descr[2] == '4' ? 4 : 8;
    size_t len = pre + hl + count * item;
    unsigned char *b = calloc(len, 1);
    assert_non_null(b);
    memcpy(b, "\x93NUMPY", 6);
    b[6] = (unsigned char)version;
    b[7] = 0;
    if (version == 1) {
        b[8] = (unsigned char)(hl & 0xFF);
        b[9] = (unsigned char)(hl >> 8);
    } else {
        for (int k = 0; k < 4; k++)
            b[8 + k] = (unsigned char)(hl >> (8 * k));
    }
    memset(b + pre, ' ', hl);
    memcpy(b + pre, dict, strlen(dict));
    b[pre + hl - 1] = '\n';
    for (size_t i = 0; i < count; i++) {
        unsigned char x[8];
        if (item == 4) {
            float f = (float)v[i];
            memcpy(x, &f, 4);
        } else {
            memcpy(x, &v[i], 8);
        }
        for (size_t k = 0; k < item; k++)
            b[pre + hl + i * item + k] = descr[0] == '>' ? x[item - 1 - k] : x[k];
    }
    const char *p = tc_write(name, b, len);
    free(b);
    return p;
}

typedef struct tc_npy {
    size_t rows, cols;
    size_t data_offset;
    double *v;
} tc_npy;

/* Reads a float64 .npy as the CLI must write it: version 1.0, '<f8', C
 * order, 2-D, the data at a multiple of 64. */
static inline void tc_read_npy(const char *path, tc_npy *a)
{
    size_t len;
    char *s = tc_read(path, &len);
    assert_non_null(s);
    assert_true(len >= 10);
    assert_memory_equal(s, "\x93NUMPY\x01\x00", 8);
    size_t hl = (size_t)(unsigned char)s[8] | (size_t)(unsigned char)s[9] << 8;
    a->data_offset = 10 + hl;
    assert_int_equal(a->data_offset % 64, 0);
    assert_true(a->data_offset <= len);
    assert_int_equal(s[a->data_offset - 1], '\n');
    char *hdr = strndup(s + 10, hl);
    assert_non_null(strstr(hdr, "'descr': '<f8'"));
    assert_non_null(strstr(hdr, "'fortran_order': False"));
    char *sh = strstr(hdr, "'shape': (");
    assert_non_null(sh);
    assert_int_equal(sscanf(sh, "'shape': (%zu, %zu)", &a->rows, &a->cols), 2);
    free(hdr);
    assert_int_equal(len - a->data_offset, a->rows * a->cols * 8);
    a->v = malloc(a->rows * a->cols * 8 + 8);
    assert_non_null(a->v);
    memcpy(a->v, s + a->data_offset, a->rows * a->cols * 8);
    free(s);
}

/* The expected message line: "l1spline: " + printf(fmt, path) + "\n". */
static inline void tc_expect_err(const tc_result *r, const char *fmt, const char *path)
{
    char want[2048] = "l1spline: ";
    size_t k = strlen(want);
    snprintf(want + k, sizeof want - k - 1, fmt, path);
    strcat(want, "\n");
    if (strcmp(r->err, want) != 0)
        print_error("stderr: '%s'\nwanted: '%s'\n", r->err, want);
    assert_string_equal(r->err, want);
}

#endif
