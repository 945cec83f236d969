/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The input reader: one block buffer over read(2), whatever the source, so
 * that a stream is parsed as it arrives (cli_reader_next returns as soon as
 * a complete row is there) and memory stays bounded. CSV lines go to
 * csv.c, .npy headers to npy.c; binary records (.npy bodies and raw) are
 * decoded here. A whole binary regular file is read straight into the
 * values' array (cli_table_read): mapped, no copy, no conversion for
 * float64.
 *
 * The order of errors is the same for a file and for a pipe: header
 * defects, then (binary) a body of the wrong size, then the first bad row
 * or value. A file's size is known up front; a pipe's only at its end, so
 * a bad binary value from a pipe is reported once the rest has been read.
 */
#define _DEFAULT_SOURCE /* NOLINT(bugprone-reserved-identifier) */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "csv.h"
#include "data.h"
#include "input.h"
#include "npy.h"
#include "raw.h"

#define BLOCK ((size_t)1 << 20)

struct cli_reader {
    const char *name;
    int fd, own;
    int threads; /* cli_threads: the team of the whole table's checks */
    cli_format fmt;
    int regular;
    uint64_t size;
    cli_progress *prog;
    char *buf;
    size_t cap, beg, end;
    size_t scanned; /* buf[beg..scanned) holds no newline */
    size_t block;   /* bytes asked of one read(2) at most */
    int eof;
    uint64_t taken; /* bytes before buf[0] */
    /* CSV */
    size_t lineno; /* number of the next line in buf */
    cli_csv_ctx pc;
    char **names;
    size_t header_line;
    int pending; /* the first data row waits in vals[0..cols) */
    size_t pending_line;
    /* binary */
    cli_npy_info npy;
    size_t itemsize;
    int swap;         /* big-endian data */
    uint64_t expect;  /* .npy: records in the header; raw: UINT64_MAX */
    uint64_t records; /* records delivered */
    uint64_t data_start;
    size_t cols;
    int failed; /* an error was reported: the reader delivers nothing more */
    /* A bad row or value held back (cli_reader_hold): its data row and
     * what its message needs. */
    int hold, held;
    uint64_t held_row;
    const char *held_ls, *held_le; /* CSV: the line, still in buf */
    size_t held_line;
    size_t held_col; /* binary: the value's column, and the value */
    double held_v;
    double *vals;
    size_t *lines;
    size_t vcap; /* rows */
};

size_t cli_read_block(void)
{
    const char *s = getenv("L1S_READ_BLOCK");
    if (!s || !*s)
        return 0;
    char *e;
    unsigned long v = strtoul(s, &e, 10);
    return *e == '\0' && v >= 1 && v <= BLOCK ? (size_t)v : 0;
}

/* ---- bytes ---- */

static int read_error(cli_reader *r)
{
    cli_error("cannot read '%s': %s", r->name, strerror(errno));
    return -1;
}

/* One read(2) into the buffer after moving its content to the front (and
 * growing it when full). Returns the bytes read, 0 at the end, -1 on error. */
static long fill(cli_reader *r)
{
    if (r->eof)
        return 0;
    if (r->beg > 0) {
        memmove(r->buf, r->buf + r->beg, r->end - r->beg);
        r->end -= r->beg;
        r->scanned = r->scanned > r->beg ? r->scanned - r->beg : 0;
        r->taken += r->beg;
        r->beg = 0;
    }
    if (r->end == r->cap) {
        char *nb = r->cap > 0 && r->cap < SIZE_MAX / 2 ? realloc(r->buf, r->cap * 2) : NULL;
        if (!nb) {
            cli_error("out of memory reading '%s' (a line or record longer than %zu bytes)",
                      r->name, r->cap);
            return -1;
        }
        r->buf = nb;
        r->cap *= 2;
    }
    size_t want = r->cap - r->end < r->block ? r->cap - r->end : r->block;
    for (;;) {
        ssize_t k = read(r->fd, r->buf + r->end, want);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            return read_error(r);
        if (k == 0)
            r->eof = 1;
        r->end += (size_t)k;
        cli_progress_add(r->prog, (double)k);
        return (long)k;
    }
}

/* At least need bytes buffered, unless the input ends first. */
static int ensure(cli_reader *r, size_t need)
{
    while (r->end - r->beg < need && !r->eof)
        if (fill(r) < 0)
            return -1;
    return 0;
}

/* Reads and drops everything up to the end; *count: the bytes dropped
 * (the buffered ones included). */
static int skip_rest(cli_reader *r, uint64_t *count)
{
    *count = 0;
    for (;;) {
        *count += r->end - r->beg;
        r->beg = r->end;
        r->scanned = r->end;
        long k = fill(r);
        if (k < 0)
            return -1;
        if (k == 0)
            return 0;
    }
}

static int nomem(const cli_reader *r)
{
    cli_error("out of memory reading '%s'", r->name);
    return CLI_INTERNAL;
}

static int grow_rows(cli_reader *r, size_t rows)
{
    if (rows <= r->vcap)
        return 0;
    size_t cap = r->vcap ? r->vcap : 1024;
    while (cap < rows)
        cap *= 2;
    size_t width = r->cols ? r->cols : 1;
    if (cap > SIZE_MAX / sizeof(double) / width)
        return -1;
    double *v = realloc(r->vals, cap * width * sizeof(double));
    if (!v)
        return -1;
    r->vals = v;
    size_t *l = realloc(r->lines, cap * sizeof(size_t));
    if (!l)
        return -1;
    r->lines = l;
    r->vcap = cap;
    return 0;
}

/* ---- CSV ---- */

/* The next line with content: [*ls, *le) without the newline and a
 * trailing CR (valid until the buffer is next filled). may_read: read more
 * when no complete line is buffered; else return 0 then. Returns 1, 0 (at
 * the end of the input, or nothing complete buffered), -1 on error. */
static int csv_line(cli_reader *r, int may_read, const char **ls, const char **le, size_t *lineno)
{
    for (;;) {
        char *s = r->buf + r->beg;
        char *from = r->buf + (r->scanned > r->beg ? r->scanned : r->beg);
        char *nl = memchr(from, '\n', (size_t)(r->buf + r->end - from));
        if (!nl && !r->eof) {
            r->scanned = r->end;
            if (!may_read)
                return 0;
            if (fill(r) < 0)
                return -1;
            continue;
        }
        if (!nl && r->beg == r->end)
            return 0;
        char *e = nl ? nl : r->buf + r->end;
        r->beg = nl ? (size_t)(nl + 1 - r->buf) : r->end;
        r->scanned = r->beg;
        size_t no = r->lineno++;
        if (e > s && e[-1] == '\r')
            e--;
        if (!cli_csv_content(s, e))
            continue;
        *ls = s;
        *le = e;
        *lineno = no;
        return 1;
    }
}

/* Header and first data row (which waits in vals as the pending row). */
static int csv_open(cli_reader *r)
{
    if (ensure(r, 3) < 0)
        return CLI_INPUT;
    /* Past a UTF-8 byte order mark, which some spreadsheets write. */
    if (r->end - r->beg >= 3 && memcmp(r->buf + r->beg, "\xEF\xBB\xBF", 3) == 0)
        r->beg += 3;
    r->scanned = r->beg;
    const char *ls, *le;
    size_t lineno;
    int k = csv_line(r, 1, &ls, &le, &lineno);
    if (k <= 0)
        return k < 0 ? CLI_INPUT : CLI_OK; /* no data: the caller says what it needed */
    char **names;
    size_t n = 0;
    if (cli_csv_header(ls, le, cli_csv_sep(ls, le), 1, &names, &n) != CLI_OK)
        return nomem(r);
    if (names) {
        /* The data's separator rules: split the header again with it. */
        size_t hlen = (size_t)(le - ls), hline = lineno;
        char *head = malloc(hlen + 1);
        cli_names_free(names, n);
        if (!head)
            return nomem(r);
        memcpy(head, ls, hlen);
        k = csv_line(r, 1, &ls, &le, &lineno);
        r->pc.sep = k > 0 ? cli_csv_sep(ls, le) : cli_csv_sep(head, head + hlen);
        r->pc.sep_line = k > 0 ? lineno : hline;
        int rc = cli_csv_header(head, head + hlen, r->pc.sep, 0, &r->names, &n);
        free(head);
        if (rc != CLI_OK)
            return nomem(r);
        r->header_line = hline;
        r->pc.expect = n;
        r->pc.expect_line = hline;
        r->pc.expect_header = 1;
        r->cols = n;
        if (k <= 0)
            return k < 0 ? CLI_INPUT : CLI_OK;
    } else {
        r->pc.sep = cli_csv_sep(ls, le);
        r->pc.sep_line = lineno;
        r->cols = r->pc.expect = cli_csv_fields(ls, le, r->pc.sep);
        r->pc.expect_line = lineno;
    }
    if (r->cols == 0) {
        cli_error_at(r->name, lineno, 1, "empty field");
        return CLI_INPUT;
    }
    if (grow_rows(r, 1) < 0)
        return nomem(r);
    if (cli_csv_row(&r->pc, lineno, ls, le, r->vals) != CLI_OK)
        return CLI_INPUT;
    r->pending = 1;
    r->pending_line = lineno;
    return CLI_OK;
}

static int not_finite(const cli_reader *r, uint64_t record, size_t col, double v);

/* The message of the bad row or value at r->held_*. */
static int report_row(cli_reader *r)
{
    r->held = 0;
    if (r->fmt != CLI_FMT_CSV)
        return not_finite(r, r->held_row, r->held_col, r->held_v);
    r->pc.quiet = 0;
    int rc = cli_csv_row(&r->pc, r->held_line, r->held_ls, r->held_le, r->vals);
    r->pc.quiet = 1;
    return rc == CLI_OK ? CLI_INTERNAL : CLI_INPUT;
}

/* A bad row or value at r->held_*: reported now, or held back. */
static int hold_or_report(cli_reader *r)
{
    if (!r->hold)
        return report_row(r);
    r->held = 1;
    return CLI_INPUT;
}

static int csv_next(cli_reader *r, size_t *rows)
{
    size_t k = 0, cols = r->cols;
    if (r->pending) {
        r->lines[k++] = r->pending_line;
        r->pending = 0;
    }
    if (cols == 0) {
        *rows = 0;
        return CLI_OK;
    }
    r->pc.quiet = 1; /* a bad row is reported after the good rows before it */
    for (;;) {
        /* Every complete line now in the buffer, without reading more. */
        const char *s, *e;
        size_t no, beg = r->beg, lineno = r->lineno;
        int got;
        while ((got = csv_line(r, 0, &s, &e, &no)) > 0) {
            if (grow_rows(r, k + 1) < 0)
                return nomem(r);
            if (cli_csv_row(&r->pc, no, s, e, r->vals + k * cols) != CLI_OK) {
                if (k > 0) {
                    /* The good rows now, the bad one next time (the line
                     * is read again: the buffer was not refilled). */
                    r->beg = r->scanned = beg;
                    r->lineno = lineno;
                    break;
                }
                r->held_row = r->records;
                r->held_ls = s;
                r->held_le = e;
                r->held_line = no;
                return hold_or_report(r);
            }
            r->lines[k++] = no;
            beg = r->beg;
            lineno = r->lineno;
        }
        if (got < 0)
            return CLI_INPUT;
        if (k > 0 || r->eof)
            break;
        if (fill(r) < 0)
            return CLI_INPUT;
    }
    *rows = k;
    r->records += k;
    return CLI_OK;
}

/* ---- binary: .npy and raw ---- */

static void npy_fail(const cli_reader *r, const char *why)
{
    cli_error("%s: %s", r->name, why);
}

static int npy_open(cli_reader *r)
{
    size_t need = 12;
    cli_npy_info *info = &r->npy;
    char why[256];
    for (;;) {
        if (ensure(r, need) < 0)
            return CLI_INPUT;
        size_t have = r->end - r->beg;
        if (have == 0)
            return CLI_OK; /* empty: the caller's "no data" */
        int k = cli_npy_parse((const unsigned char *)r->buf + r->beg, have, r->eof, info, &need,
                              why, sizeof why);
        if (k == CLI_NPY_OK)
            break;
        if (k == CLI_NPY_BAD) {
            npy_fail(r, why);
            return CLI_INPUT;
        }
    }
    r->itemsize = info->itemsize;
    r->swap = info->swap;
    r->cols = (size_t)info->cols;
    r->expect = info->rows;
    r->data_start = info->data_start;
    r->beg += info->data_start;
    uint64_t body = info->rows * info->cols * info->itemsize;
    uint64_t found = body;
    if (r->regular)
        found = r->size > r->data_start ? r->size - r->data_start : 0;
    else if (info->rows == 0 && skip_rest(r, &found) < 0)
        return CLI_INPUT;
    if (found != body) {
        cli_npy_size_message(info, found, why, sizeof why);
        npy_fail(r, why);
        return CLI_INPUT;
    }
    if (info->rows == 0)
        r->cols = 0; /* no rows: the caller's "no data" */
    return CLI_OK;
}

static int raw_open(cli_reader *r, size_t dim)
{
    r->cols = dim;
    r->itemsize = 8;
    r->expect = UINT64_MAX;
    char why[256];
    if (r->regular && cli_raw_size_message(r->size, dim, why, sizeof why)) {
        npy_fail(r, why);
        return CLI_INPUT;
    }
    if (r->regular && r->size == 0)
        r->cols = 0;
    return CLI_OK;
}

static double load(const unsigned char *b, size_t itemsize, int swap)
{
    unsigned char t[8];
    if (swap) {
        for (size_t i = 0; i < itemsize; i++)
            t[i] = b[itemsize - 1 - i];
        b = t;
    }
    if (itemsize == 8) {
        double v;
        memcpy(&v, b, 8);
        return v;
    }
    float f;
    memcpy(&f, b, 4);
    return (double)f;
}

/* Index of the first value that is not finite (a NaN is, unless allowed:
 * --gaps), or n. */
static size_t first_not_finite(const double *v, size_t n, int allow_nan)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]) && !(allow_nan && isnan(v[i])))
            return i;
    return n;
}

static int not_finite(const cli_reader *r, uint64_t record, size_t col, double v)
{
    cli_error_rec(r->name, (size_t)record, col, "not a finite number: %s",
                  isnan(v) ? "nan"
                  : v > 0  ? "inf"
                           : "-inf");
    return CLI_INPUT;
}

/* The body's size against the header (.npy) or the record size (raw),
 * once `rest` more bytes after the delivered records are known to end the
 * input. CLI_OK or the message. */
static int check_size(cli_reader *r, uint64_t rest)
{
    char why[256];
    uint64_t rec = r->cols * r->itemsize;
    if (r->fmt == CLI_FMT_NPY) {
        uint64_t found = r->records * rec + rest;
        if (found == r->expect * rec)
            return CLI_OK;
        cli_npy_size_message(&r->npy, found, why, sizeof why);
    } else if (!cli_raw_size_message(r->records * rec + rest, r->cols, why, sizeof why)) {
        return CLI_OK;
    }
    npy_fail(r, why);
    return CLI_INPUT;
}

/* At the end of the records (or of the input): nothing may be left over. */
static int binary_end(cli_reader *r)
{
    uint64_t rest;
    if (skip_rest(r, &rest) < 0)
        return CLI_INPUT;
    return check_size(r, rest);
}

static int binary_next(cli_reader *r, size_t *rows)
{
    size_t rec = r->cols * r->itemsize;
    *rows = 0;
    if (r->cols == 0)
        return CLI_OK;
    size_t avail;
    for (;;) {
        avail = (r->end - r->beg) / rec;
        if (r->expect != UINT64_MAX && avail > r->expect - r->records)
            avail = (size_t)(r->expect - r->records);
        if (avail > 0 || r->eof || r->records == r->expect)
            break;
        if (fill(r) < 0)
            return CLI_INPUT;
    }
    if (avail == 0)
        return binary_end(r);
    if (grow_rows(r, avail) < 0)
        return nomem(r);
    const unsigned char *b = (const unsigned char *)r->buf + r->beg;
    if (r->itemsize == 8 && !r->swap)
        memcpy(r->vals, b, avail * rec);
    else
        for (size_t i = 0; i < avail * r->cols; i++)
            r->vals[i] = load(b + i * r->itemsize, r->itemsize, r->swap);
    size_t bad = first_not_finite(r->vals, avail * r->cols, r->pc.allow_nan);
    if (bad < r->cols) {
        /* The first record has a bad value. A file's size was checked when
         * it was opened; a pipe's is known only at its end, and a wrong
         * size is the first error. */
        double v = r->vals[bad];
        uint64_t rest;
        if (!r->regular && (skip_rest(r, &rest) < 0 || check_size(r, rest) != CLI_OK))
            return CLI_INPUT;
        r->held_row = r->records;
        r->held_col = bad;
        r->held_v = v;
        return hold_or_report(r);
    }
    if (bad < avail * r->cols)
        avail = bad / r->cols; /* the good records now, the bad one next time */
    r->beg += avail * rec;
    r->records += avail;
    *rows = avail;
    return CLI_OK;
}

/* ---- the reader ---- */

int cli_input_is_stream(const char *path)
{
    struct stat st;
    return cli_is_stdio(path) && fstat(STDIN_FILENO, &st) == 0 && !S_ISREG(st.st_mode);
}

int cli_reader_open(cli_reader **out, const cli_opts *o, const char *path, cli_progress *prog)
{
    *out = NULL;
    size_t hook = cli_read_block();
    cli_reader *r = calloc(1, sizeof *r);
    if (!r) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    r->block = hook ? hook : SIZE_MAX;
    r->lineno = 1;
    r->prog = prog;
    r->name = cli_is_stdio(path) ? "<stdin>" : path;
    r->pc.name = r->name;
    r->pc.allow_nan = o->gaps != L1S_GAPS_NONE;
    r->threads = cli_threads(o);
    if (cli_is_stdio(path)) {
        r->fd = STDIN_FILENO;
    } else if ((r->fd = open(path, O_RDONLY)) < 0) {
        cli_error("cannot open '%s': %s", path, strerror(errno));
        free(r);
        return CLI_INPUT;
    } else {
        r->own = 1;
    }
    struct stat st;
    if (fstat(r->fd, &st) == 0 && S_ISREG(st.st_mode)) {
        r->regular = 1;
        r->size = (uint64_t)st.st_size;
    }
    /* A block, or a small file whole (the buffer grows for a long line). */
    r->cap = hook ? hook : r->regular && r->size < BLOCK ? (size_t)r->size + 64 : BLOCK;
    if (!(r->buf = malloc(r->cap))) {
        cli_reader_close(r);
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    /* The phase ends with the reading (cli_table_read) or the stream. */
    char what[600];
    snprintf(what, sizeof what, "reading %s", r->name);
    cli_progress_begin(prog, what, (double)r->size, CLI_UNIT_BYTES);
    int rc = CLI_INPUT;
    if (fstat(r->fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        cli_error("cannot read '%s': %s", r->name, strerror(EISDIR));
        goto fail;
    }
    cli_format f = o->in_fmt != CLI_FMT_AUTO ? o->in_fmt : cli_format_of_path(path);
    if (f == CLI_FMT_AUTO) {
        if (o->dim) {
            f = CLI_FMT_RAW;
        } else {
            if (ensure(r, 6) < 0)
                goto fail;
            f = r->end - r->beg >= 6 && memcmp(r->buf + r->beg, CLI_NPY_MAGIC, 6) == 0
                    ? CLI_FMT_NPY
                    : CLI_FMT_CSV;
        }
    }
    if (f == CLI_FMT_SVG) {
        cli_error("%s: cannot read SVG input (use CSV, .npy or raw)", r->name);
        goto fail;
    }
    if (o->dim && f != CLI_FMT_RAW) {
        cli_error("%s: --dim applies to raw input, not to %s", o->command, cli_format_name(f));
        goto fail;
    }
    if (f == CLI_FMT_RAW && !o->dim) {
        cli_error("%s: raw input needs --dim D (float64 values per record)", o->command);
        goto fail;
    }
    r->fmt = f;
    rc = f == CLI_FMT_CSV ? csv_open(r) : f == CLI_FMT_NPY ? npy_open(r) : raw_open(r, o->dim);
    if (rc != CLI_OK)
        goto fail;
    *out = r;
    return CLI_OK;
fail:
    cli_progress_cancel(prog);
    cli_reader_close(r);
    return rc;
}

const char *cli_reader_name(const cli_reader *r)
{
    return r->name;
}

cli_format cli_reader_format(const cli_reader *r)
{
    return r->fmt;
}

size_t cli_reader_cols(const cli_reader *r)
{
    return r->cols;
}

char **cli_reader_names(const cli_reader *r)
{
    return r->names;
}

size_t cli_reader_header_line(const cli_reader *r)
{
    return r->header_line;
}

uint64_t cli_reader_size(const cli_reader *r)
{
    return r->regular ? r->size : 0;
}

int cli_reader_next(cli_reader *r, const double **v, const size_t **lines, size_t *first,
                    size_t *rows)
{
    int rc;
    *first = (size_t)r->records;
    *rows = 0;
    *v = r->vals;
    *lines = NULL;
    if (r->failed)
        return CLI_INPUT;
    if (r->fmt == CLI_FMT_CSV) {
        rc = csv_next(r, rows);
        *lines = r->lines;
    } else {
        rc = binary_next(r, rows);
    }
    *v = r->vals;
    if (rc != CLI_OK) {
        r->failed = 1;
        *rows = 0;
    }
    return rc;
}

void cli_reader_hold(cli_reader *r)
{
    r->hold = 1;
}

size_t cli_reader_held_row(const cli_reader *r)
{
    return r->held ? (size_t)r->held_row : SIZE_MAX;
}

int cli_reader_report_held(cli_reader *r)
{
    return r->held ? report_row(r) : CLI_INPUT;
}

int cli_reader_drain(cli_reader *r)
{
    for (;;) {
        const double *v;
        const size_t *lines;
        size_t first, rows;
        int rc = cli_reader_next(r, &v, &lines, &first, &rows);
        if (rc != CLI_OK || rows == 0)
            return rc;
    }
}

void cli_reader_close(cli_reader *r)
{
    if (!r)
        return;
    if (r->own)
        close(r->fd);
    cli_names_free(r->names, r->cols);
    free(r->buf);
    free(r->vals);
    free(r->lines);
    free(r);
}

/* ---- whole tables ---- */

/* Little-endian float64 at an aligned offset: the file's pages are the
 * values (a private mapping: writes stay in memory), no copy at all. */
static int map_binary_file(cli_reader *r, cli_table *t, size_t rows)
{
    if (r->itemsize != 8 || r->swap || r->data_start % 8 != 0 || r->size > SIZE_MAX ||
        r->block != SIZE_MAX)
        return 0;
    /* Not MAP_POPULATE: on a writable private mapping it copies every page
     * (breaking copy-on-write in advance), serially: 55 ms for the 24 MB
     * of a 1e6 x 3 file here, against 5 ms for the first touch by the
     * check below (a read maps the file's cached pages, over the team). */
    void *m = mmap(NULL, (size_t)r->size, PROT_READ | PROT_WRITE, MAP_PRIVATE, r->fd, 0);
    if (m == MAP_FAILED)
        return 0;
    t->map = m;
    t->map_len = (size_t)r->size;
    t->v = (double *)(void *)((char *)m + r->data_start);
    t->rows = rows;
    r->records = rows;
    cli_progress_add(r->prog, (double)(r->size - (r->taken + r->end)));
    return 1;
}

/* first_not_finite over a team, for a whole binary table (the first touch
 * of a mapped file's pages, its page faults, is most of the work): thread
 * t scans the t-th of `team` contiguous ranges, and the first bad value of
 * the first range that has one is the serial scan's answer, whatever the
 * team. pthreads, not an OpenMP region: libgomp's pooled thread would spin
 * for milliseconds after the region, next to fit's own team
 * (fitblocks.c), 3 % of a two-thread fit's CPU time. */
#define TEAM_CHUNK ((size_t)1 << 16) /* values a thread at least */
#define TEAM_MAX 16
typedef struct finite_part {
    const double *v;
    size_t lo, hi, first; /* first: the first bad index, or hi */
    int allow_nan;
} finite_part;

static void *finite_part_run(void *arg)
{
    finite_part *p = arg;
    p->first = p->lo + first_not_finite(p->v + p->lo, p->hi - p->lo, p->allow_nan);
    return NULL;
}

static size_t team_first_not_finite(const double *v, size_t n, int allow_nan, int threads)
{
    size_t team = threads > 1 ? (size_t)threads : 1;
    if (team > TEAM_MAX)
        team = TEAM_MAX;
    if (team > n / TEAM_CHUNK)
        team = n / TEAM_CHUNK ? n / TEAM_CHUNK : 1;
    finite_part part[TEAM_MAX] = {{NULL, 0, 0, 0, 0}};
    pthread_t tid[TEAM_MAX];
    int started[TEAM_MAX] = {0};
    size_t each = n / team;
    for (size_t t = 0; t < team; t++)
        part[t] = (finite_part){v, t * each, t + 1 == team ? n : (t + 1) * each, 0, allow_nan};
    for (size_t t = 1; t < team; t++)
        started[t] = pthread_create(&tid[t], NULL, finite_part_run, &part[t]) == 0;
    finite_part_run(&part[0]);
    for (size_t t = 1; t < team; t++) {
        if (started[t])
            pthread_join(tid[t], NULL);
        else
            finite_part_run(&part[t]); /* a thread that could not start: here */
    }
    for (size_t t = 0; t < team; t++)
        if (part[t].first < part[t].hi)
            return part[t].first;
    return n;
}

/* The first value of t that is not finite, reported (or held). */
static int check_finite(cli_reader *r, const cli_table *t)
{
    size_t bad = team_first_not_finite(t->v, t->rows * t->cols, r->pc.allow_nan, r->threads);
    if (bad == t->rows * t->cols)
        return CLI_OK;
    r->held_row = bad / t->cols;
    r->held_col = bad % t->cols;
    r->held_v = t->v[bad];
    return hold_or_report(r);
}

/* A binary regular file (its size checked by the open) straight into
 * t->v: mapped, or the buffered bytes then read(2) into the array itself. */
static int read_binary_file(cli_reader *r, cli_table *t)
{
    size_t rec = r->cols * r->itemsize;
    uint64_t rows64 = r->fmt == CLI_FMT_NPY ? r->expect : (r->size - r->data_start) / rec;
    size_t rows = (size_t)rows64;
    if (rows64 <= SIZE_MAX / sizeof(double) / r->cols && map_binary_file(r, t, rows))
        return check_finite(r, t);
    if (rows64 > SIZE_MAX / sizeof(double) / r->cols || !(t->v = malloc(rows * r->cols * 8)))
        return nomem(r);
    size_t bytes = rows * rec;
    /* float32 is read into the array's upper half and widened upwards. */
    unsigned char *dst = (unsigned char *)t->v + (r->itemsize == 4 ? bytes : 0);
    size_t have = r->end - r->beg < bytes ? r->end - r->beg : bytes;
    memcpy(dst, r->buf + r->beg, have);
    r->beg += have;
    size_t piece = r->block < ((size_t)16 << 20) ? r->block : (size_t)16 << 20;
    while (have < bytes) {
        size_t want = bytes - have < piece ? bytes - have : piece;
        ssize_t k = read(r->fd, dst + have, want);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            return read_error(r), CLI_INPUT;
        if (k == 0) {
            cli_error("%s: the file shrank while it was read", r->name);
            return CLI_INPUT;
        }
        have += (size_t)k;
        cli_progress_add(r->prog, (double)k);
    }
    if (r->itemsize == 4 || r->swap)
        for (size_t i = 0; i < rows * r->cols; i++)
            t->v[i] = load(dst + i * r->itemsize, r->itemsize, r->swap);
    t->rows = rows;
    r->records = rows;
    return check_finite(r, t);
}

int cli_table_read(const cli_opts *o, const char *path, cli_table *t, cli_progress *prog)
{
    return cli_table_read_first(o, path, t, prog, NULL, NULL);
}

int cli_table_read_first(const cli_opts *o, const char *path, cli_table *t, cli_progress *prog,
                         cli_table_earlier earlier, const void *ctx)
{
    memset(t, 0, sizeof *t);
    cli_reader *r;
    int rc = cli_reader_open(&r, o, path, prog);
    if (rc != CLI_OK)
        return rc;
    if (earlier)
        cli_reader_hold(r);
    t->name = r->name;
    t->binary = r->fmt != CLI_FMT_CSV;
    t->cols = r->cols;
    t->header_line = r->header_line;
    t->names = r->names;
    r->names = NULL;
    size_t cap = 0;
    if (t->binary && r->regular && r->cols) {
        rc = read_binary_file(r, t);
        goto done;
    }
    for (;;) {
        const double *v;
        const size_t *lines;
        size_t first, rows;
        if ((rc = cli_reader_next(r, &v, &lines, &first, &rows)) != CLI_OK)
            goto done;
        if (rows == 0 || !v)
            break;
        if (t->rows + rows > cap) {
            /* A first guess from the file size, then doubling. */
            size_t want = cap ? cap * 2 : 4096;
            if (!cap && r->regular && r->taken + r->beg > 0)
                want = (size_t)((double)r->size / (double)(r->taken + r->beg) *
                                (double)(t->rows + rows) * 1.05) +
                       64;
            if (want < t->rows + rows)
                want = t->rows + rows;
            if (want > SIZE_MAX / sizeof(double) / t->cols) {
                rc = nomem(r);
                goto done;
            }
            double *nv = realloc(t->v, want * t->cols * sizeof(double));
            if (!nv) {
                rc = nomem(r);
                goto done;
            }
            t->v = nv;
            if (!t->binary) {
                size_t *nl = realloc(t->line, want * sizeof(size_t));
                if (!nl) {
                    rc = nomem(r);
                    goto done;
                }
                t->line = nl;
            }
            cap = want;
        }
        memcpy(t->v + t->rows * t->cols, v, rows * t->cols * sizeof(double));
        if (!t->binary && lines)
            memcpy(t->line + t->rows, lines, rows * sizeof(size_t));
        t->rows += rows;
    }
done:
    if (rc == CLI_INPUT && r->held) {
        /* A bad row: an error that earlier() finds before it comes first. */
        int e = earlier ? earlier(ctx, t, (size_t)r->held_row) : -1;
        rc = e >= 0 ? e : report_row(r);
    }
    if (t->binary && t->rows == 0)
        t->cols = 0; /* a stream's width is known before its end: the same as a file's */
    cli_reader_close(r);
    if (rc == CLI_OK)
        cli_progress_end(prog);
    else
        cli_progress_cancel(prog);
    if (rc != CLI_OK)
        cli_table_free(t);
    return rc;
}

void cli_values_free(double *v, void *map, size_t map_len)
{
    if (map)
        munmap(map, map_len);
    else
        free(v);
}

void cli_table_free(cli_table *t)
{
    cli_names_free(t->names, t->cols);
    cli_values_free(t->v, t->map, t->map_len);
    free(t->line);
    t->map = NULL;
    t->names = NULL;
    t->v = NULL;
    t->line = NULL;
    t->rows = 0;
}

void cli_table_error(const cli_table *t, size_t row, size_t col, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (t->binary)
        cli_error_rec(t->name, row, col, "%s", msg);
    else
        cli_error_at(t->name, t->line[row], col == CLI_NO_COL ? 1 : col + 1, "%s", msg);
}

const char *cli_table_where(const cli_table *t, size_t row, char buf[48])
{
    if (t->binary)
        snprintf(buf, 48, "at record %zu", row);
    else
        snprintf(buf, 48, "on line %zu", t->line[row]);
    return buf;
}

int cli_values_read(const char *path, const char **name, double **v, size_t **line, size_t *n)
{
    *name = cli_is_stdio(path) ? "<stdin>" : path;
    *v = NULL;
    *line = NULL;
    *n = 0;
    cli_opts o;
    memset(&o, 0, sizeof o);
    o.command = "sample";
    o.in_fmt = CLI_FMT_CSV;
    cli_table t;
    int rc = cli_table_read(&o, path, &t, NULL);
    if (rc != CLI_OK)
        return rc;
    if (t.rows > 0 && t.line && t.cols != 1) {
        cli_error_at(t.name, t.line[0], 2, "expected one number per line, found %zu fields",
                     t.cols);
        cli_table_free(&t);
        return CLI_INPUT;
    }
    *v = t.v;
    *line = t.line;
    *n = t.rows;
    t.v = NULL;
    t.line = NULL;
    cli_table_free(&t);
    return CLI_OK;
}
