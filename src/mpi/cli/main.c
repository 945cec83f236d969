/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline-mpi fit: `mpirun -np P l1spline-mpi fit [options] IN -o OUT`.
 * The options and the diagnostics are `l1spline fit`'s; the input is a .npy
 * or raw float64 file read with MPI-IO (rank 0 parses the header once; each
 * rank reads its slice of records, and one record before it for the
 * duplicate rule), the fit is l1s_mpi_fit_*, and the output is written
 * collectively at the offsets `l1spline fit` would use, so the two files
 * are the same bytes. CSV input is refused (one line, exit 2): text has no
 * record offsets to slice by. Only rank 0 prints; every rank exits with the
 * same status, and a failed run leaves no output file.
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mpi.h>

#include "fitmsg.h"
#include "l1spline/l1spline_mpi.h"
#include "mpi_cli.h"

/* Bytes per collective read or write round (MPI counts are ints). */
#define IO_ROUND ((size_t)1 << 26)

typedef struct run {
    int rank, size;
    cli_opts o;
    cli_format in_fmt, out_fmt;
    const char *name; /* the input as messages name it */
    MPI_File in;
    int in_open;
    uint64_t rows, cols, data_start;
    int itemsize, swap;
    char *tmp; /* rank 0: the temporary output file */
    double t_read, t_fit, t_write;
} run;

/* Rank 0 prints; every rank returns the same status. */
#define SAY(R, ...)                                                                                \
    do {                                                                                           \
        if ((R)->rank == 0)                                                                        \
            cli_error(__VA_ARGS__);                                                                \
    } while (0)

static int bcast_int(int v)
{
    MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return v;
}

/* The worst status over the ranks (CLI_INTERNAL = 1 < CLI_INPUT = 2, so a
 * maximum would prefer bad input; any failure is a failure). */
static int all_ok(int rc)
{
    int bad = rc != CLI_OK, any = 0;
    MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return !any && rc == CLI_OK; /* rc == CLI_OK is implied; it shows the analyzer so */
}

/* A byte offset in a file (computed in 64-bit unsigned) as MPI-IO's type. */
static MPI_Offset file_offset(uint64_t bytes)
{
    return (MPI_Offset)bytes;
}

static void help(void)
{
    printf("Usage: mpirun -np P l1spline-mpi fit [options] IN -o OUT\n"
           "\n"
           "The derivatives D^1..D^K at every point of IN, computed over P MPI ranks (each\n"
           "with its own threads): the same bytes as 'l1spline fit' writes for the same\n"
           "file and options. IN is a .npy file (float64 or float32) or raw little-endian\n"
           "float64 (--dim D); OUT is .npy or raw (by extension or --output-format).\n"
           "CSV input and standard input or output are not supported (MPI-IO reads and\n"
           "writes records at offsets).\n"
           "\n"
           "Options (as 'l1spline fit'): --functional, --order K, --closed,\n"
           "--frame local|axes, --drop-duplicates, --engine auto|serial|batch|pipeline,\n"
           "--threads T (per rank), --pin, --input-format npy|raw, --output-format npy|raw,\n"
           "--dim D, -o OUT, -q/--quiet. Only --method local.\n"
           "L1S_MPI_TIMING=1 prints the read, fit and write times (slowest rank).\n");
}

/* ---- input ---- */

static void swap_bytes(unsigned char *b, size_t n)
{
    for (size_t i = 0; i < n / 2; i++) {
        unsigned char t = b[i];
        b[i] = b[n - 1 - i];
        b[n - 1 - i] = t;
    }
}

/* Records [first, first + count) as doubles (rows x cols), collective:
 * every rank calls it with its own range, the same number of rounds. */
static int read_records(run *R, uint64_t first, uint64_t count, double *out)
{
    size_t rec = (size_t)R->cols * (size_t)R->itemsize;
    uint64_t bytes = count * rec, mine_rounds = (bytes + IO_ROUND - 1) / IO_ROUND, rounds = 0;
    MPI_Allreduce(&mine_rounds, &rounds, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
    unsigned char *raw = R->itemsize == 8 ? (unsigned char *)out : NULL;
    if (!raw && count > 0)
        raw = malloc((size_t)bytes);
    int bad = count > 0 && !raw, err = 0;
    if (!all_ok(bad ? CLI_INTERNAL : CLI_OK)) {
        if (raw != (unsigned char *)out)
            free(raw);
        SAY(R, "out of memory");
        return CLI_INTERNAL;
    }
    MPI_Offset at = file_offset(R->data_start + first * rec);
    uint64_t done = 0;
    for (uint64_t k = 0; k < rounds; k++) {
        size_t here = bytes - done < IO_ROUND ? (size_t)(bytes - done) : IO_ROUND;
        MPI_Status ms;
        if (MPI_File_read_at_all(R->in, at + (MPI_Offset)done, raw + done, (int)here, MPI_BYTE,
                                 &ms) != MPI_SUCCESS)
            err = 1;
        int got = 0;
        MPI_Get_count(&ms, MPI_BYTE, &got);
        if ((size_t)got != here)
            err = 1;
        done += here;
    }
    if (done != bytes)
        err = 1;
    for (uint64_t i = 0; !err && i < bytes / (uint64_t)R->itemsize; i++) { /* count * cols */
        unsigned char *b = raw + i * (size_t)R->itemsize;
        if (R->swap)
            swap_bytes(b, (size_t)R->itemsize);
        if (R->itemsize == 4) {
            float f;
            memcpy(&f, b, 4);
            out[i] = (double)f;
        } else {
            memcpy(&out[i], b, 8);
        }
    }
    if (raw != (unsigned char *)out)
        free(raw);
    if (!all_ok(err ? CLI_INTERNAL : CLI_OK)) {
        SAY(R, "%s: read error", R->name);
        return CLI_INTERNAL;
    }
    return CLI_OK;
}

/* One record read by rank 0 alone (for a message). */
static void read_one(run *R, uint64_t record, double *out)
{
    size_t rec = (size_t)R->cols * (size_t)R->itemsize;
    unsigned char b[8 * 64];
    for (uint64_t c = 0; c < R->cols && c < 64; c++)
        out[c] = NAN;
    if (R->cols > 64)
        return;
    MPI_Status ms;
    if (MPI_File_read_at(R->in, file_offset(R->data_start + record * rec), b, (int)rec, MPI_BYTE,
                         &ms) != MPI_SUCCESS)
        return;
    for (uint64_t c = 0; c < R->cols; c++) {
        unsigned char *p = b + c * (size_t)R->itemsize;
        if (R->swap)
            swap_bytes(p, (size_t)R->itemsize);
        if (R->itemsize == 4) {
            float f;
            memcpy(&f, p, 4);
            out[c] = (double)f;
        } else {
            memcpy(&out[c], p, 8);
        }
    }
}

/* Opens the input, finds its format and shape (rank 0 parses the header and
 * broadcasts it). */
static int open_input(run *R)
{
    const char *path = R->o.input;
    int rc = CLI_OK;
    if (R->rank == 0) {
        struct stat st;
        if (stat(path, &st) != 0) {
            cli_error("cannot open '%s': %s", path, strerror(errno));
            rc = CLI_INPUT;
        } else if (S_ISDIR(st.st_mode)) {
            cli_error("cannot read '%s': %s", path, strerror(EISDIR));
            rc = CLI_INPUT;
        }
    }
    if ((rc = bcast_int(rc)) != CLI_OK)
        return rc;
    int mrc = MPI_File_open(MPI_COMM_WORLD, path, MPI_MODE_RDONLY, MPI_INFO_NULL, &R->in);
    if (!all_ok(mrc == MPI_SUCCESS ? CLI_OK : CLI_INPUT)) {
        if (mrc == MPI_SUCCESS)
            MPI_File_close(&R->in);
        SAY(R, "cannot read '%s': MPI-IO cannot open it", path);
        return CLI_INPUT;
    }
    R->in_open = 1;
    MPI_Offset size = 0;
    MPI_File_get_size(R->in, &size);
    uint64_t info[6] = {0}; /* rc, rows, cols, itemsize, swap, data_start */
    if (R->rank == 0) {
        cli_format f = R->in_fmt;
        unsigned char head[256];
        size_t have = (size_t)size < sizeof head ? (size_t)size : sizeof head;
        MPI_Status ms;
        if (have)
            MPI_File_read_at(R->in, 0, head, (int)have, MPI_BYTE, &ms);
        if (f == CLI_FMT_AUTO)
            f = R->o.dim                                         ? CLI_FMT_RAW
                : have >= 6 && memcmp(head, "\x93NUMPY", 6) == 0 ? CLI_FMT_NPY
                                                                 : CLI_FMT_CSV;
        rc = CLI_OK;
        if (f == CLI_FMT_CSV) {
            cli_error("%s: CSV input is not read by l1spline-mpi (MPI-IO reads binary records "
                      "at offsets): convert it to .npy or raw float64, or use 'l1spline fit'",
                      R->name);
            rc = CLI_INPUT;
        } else if (f == CLI_FMT_SVG) {
            cli_error("%s: cannot read SVG input (use CSV, .npy or raw)", R->name);
            rc = CLI_INPUT;
        } else if (R->o.dim && f != CLI_FMT_RAW) {
            cli_error("%s: --dim applies to raw input, not to %s", R->o.command,
                      cli_format_name(f));
            rc = CLI_INPUT;
        } else if (f == CLI_FMT_RAW && !R->o.dim) {
            cli_error("%s: raw input needs --dim D (float64 values per record)", R->o.command);
            rc = CLI_INPUT;
        } else if (f == CLI_FMT_RAW) {
            uint64_t rec = 8 * (uint64_t)R->o.dim;
            if ((uint64_t)size % rec != 0) {
                cli_error("%s: size %" PRIu64 " bytes is not a multiple of %" PRIu64
                          " (a record of %zu float64 value%s, --dim %zu)",
                          R->name, (uint64_t)size, rec, R->o.dim, R->o.dim == 1 ? "" : "s",
                          R->o.dim);
                rc = CLI_INPUT;
            }
            info[1] = (uint64_t)size / rec;
            info[2] = R->o.dim;
            info[3] = 8;
        } else {
            mpi_npy h;
            size_t more = 0;
            rc = mpi_npy_parse(R->name, head, have, (uint64_t)size, &h, &more);
            if (rc == CLI_OK && more) {
                unsigned char *big = malloc(more);
                if (!big) {
                    cli_error("out of memory");
                    rc = CLI_INTERNAL;
                } else {
                    MPI_File_read_at(R->in, 0, big, (int)more, MPI_BYTE, &ms);
                    rc = mpi_npy_parse(R->name, big, more, (uint64_t)size, &h, &more);
                    free(big);
                }
            }
            info[1] = h.rows;
            info[2] = h.cols;
            info[3] = (uint64_t)h.itemsize;
            info[4] = (uint64_t)h.swap;
            info[5] = h.data_start;
        }
        info[0] = (uint64_t)rc;
    }
    MPI_Bcast(info, 6, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    R->rows = info[1];
    R->cols = info[2];
    R->itemsize = (int)info[3];
    R->swap = (int)info[4];
    R->data_start = info[5];
    return (int)info[0];
}

/* ---- output ---- */

/* Rank 0 makes the temporary file next to the output (as `l1spline`: a
 * failed run leaves nothing; the mode is an existing output's, else 0666
 * less the umask); every rank opens it. */
static int open_output(run *R, MPI_File *out)
{
    const char *path = R->o.output;
    int rc = CLI_OK;
    char name[4096] = "";
    if (R->rank == 0) {
        struct stat st;
        int exists = stat(path, &st) == 0;
        const char *slash = strrchr(path, '/');
        int dirlen = slash ? (int)(slash - path) + 1 : 0;
        if (exists && S_ISDIR(st.st_mode)) {
            cli_error("cannot write '%s': %s", path, strerror(EISDIR));
            rc = CLI_INPUT;
        } else if (exists && !S_ISREG(st.st_mode)) {
            cli_error("cannot write '%s': not a regular file (l1spline-mpi writes files with "
                      "MPI-IO)",
                      path);
            rc = CLI_INPUT;
        } else if ((size_t)snprintf(name, sizeof name, "%.*s.%s.tmp.XXXXXX", dirlen, path,
                                    path + dirlen) >= sizeof name) {
            cli_error("cannot write '%s': %s", path, strerror(ENAMETOOLONG));
            rc = CLI_INPUT;
        } else {
            int fd = mkstemp(name);
            if (fd < 0) {
                cli_error("cannot write '%s': %s", path, strerror(errno));
                rc = CLI_INPUT;
            } else {
                mode_t mask = umask(0);
                umask(mask);
                if (fchmod(fd, exists ? st.st_mode & 07777 : 0666 & ~mask) != 0) {
                    /* The mode is a nicety; the data are what matter. */
                }
                close(fd);
                R->tmp = malloc(strlen(name) + 1);
                if (R->tmp)
                    memcpy(R->tmp, name, strlen(name) + 1);
                else {
                    unlink(name);
                    cli_error("out of memory");
                    rc = CLI_INTERNAL;
                }
            }
        }
    }
    if ((rc = bcast_int(rc)) != CLI_OK)
        return rc;
    MPI_Bcast(name, (int)sizeof name, MPI_CHAR, 0, MPI_COMM_WORLD);
    int mrc = MPI_File_open(MPI_COMM_WORLD, name, MPI_MODE_WRONLY, MPI_INFO_NULL, out);
    if (!all_ok(mrc == MPI_SUCCESS ? CLI_OK : CLI_INTERNAL)) {
        if (mrc == MPI_SUCCESS)
            MPI_File_close(out);
        SAY(R, "cannot write '%s': MPI-IO cannot open its temporary file", path);
        return CLI_INTERNAL;
    }
    return CLI_OK;
}

static void drop_output(run *R)
{
    if (R->rank == 0 && R->tmp)
        unlink(R->tmp);
    free(R->tmp);
    R->tmp = NULL;
}

/* Host doubles to little-endian bytes (the .npy '<f8' and raw layouts). */
static void to_le(double *v, size_t n)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    for (size_t i = 0; i < n; i++)
        swap_bytes((unsigned char *)&v[i], 8);
#else
    (void)v;
    (void)n;
#endif
}

/* What a row of the output holds: u (or x), D^0, D^1..D^K. */
typedef struct table {
    size_t rows, dim;
    int order;
    const double *u, *d0, *deriv;
    const double *extra; /* one more whole row after the rows (the closing repeat), or NULL */
} table;

/* The closing repeat of a closed curve whose points do not end with it:
 * the first row (rank 0's) again, at u_last + the closing chord (the
 * library's step, l1s_steps), as `l1spline fit` adds it. *row (a whole
 * row, malloc'ed) is set on the rank holding the last row, when the row
 * is needed; NULL elsewhere. Collective. */
static int closing_row(run *R, const l1s_options *lib, size_t rows, size_t dim, const double *u,
                       const double *d0, const double *deriv, double **row)
{
    size_t K = (size_t)R->o.order, ncols = 1 + (K + 1) * dim;
    *row = NULL;
    double *first = malloc(ncols * sizeof(double)), *ends = malloc(2 * dim * sizeof(double));
    if (!all_ok(first && ends ? CLI_OK : CLI_INTERNAL)) {
        free(first);
        free(ends);
        SAY(R, "out of memory");
        return CLI_INTERNAL;
    }
    if (R->rank == 0) { /* rank 0 holds row 0: the first point is never dropped */
        first[0] = u[0];
        memcpy(first + 1, d0, dim * sizeof(double));
        for (size_t j = 1; j <= K; j++)
            memcpy(first + 1 + j * dim, deriv + (j - 1) * rows * dim, dim * sizeof(double));
    }
    MPI_Bcast(first, (int)ncols, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    int me = rows > 0 ? R->rank : -1, last = -1;
    MPI_Allreduce(&me, &last, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (R->rank == last) {
        const double *pl = d0 + (rows - 1) * dim;
        size_t c = 0;
        while (c < dim && pl[c] == first[1 + c])
            c++;
        if (c < dim) {
            double du;
            memcpy(ends, pl, dim * sizeof(double));
            memcpy(ends + dim, first + 1, dim * sizeof(double));
            l1s_steps(2, dim, ends, lib->param, &du);
            first[0] = u[rows - 1] + du;
            *row = first;
            first = NULL;
        }
    }
    free(first);
    free(ends);
    return CLI_OK;
}

/* Writes the table of this rank at global row `first` of `total`, in
 * collective rounds; rank 0 writes the .npy header. */
static int write_table(run *R, MPI_File out, const table *t, uint64_t first, uint64_t total)
{
    size_t ncols = 1 + ((size_t)t->order + 1) * t->dim;
    char header[256];
    size_t hlen = 0;
    int err = 0;
    if (R->out_fmt == CLI_FMT_NPY) {
        hlen = mpi_npy_header(header, sizeof header, total, ncols);
        if (hlen == 0) {
            SAY(R, "internal error: .npy header too long");
            return CLI_INTERNAL;
        }
        if (R->rank == 0) {
            MPI_Status ms;
            if (MPI_File_write_at(out, 0, header, (int)hlen, MPI_BYTE, &ms) != MPI_SUCCESS)
                err = 1;
        }
    }
    size_t per = IO_ROUND / (ncols * sizeof(double));
    per = per ? per : 1;
    size_t nrows = t->rows + (t->extra ? 1 : 0);
    uint64_t mine = (nrows + per - 1) / per, rounds = 0;
    MPI_Allreduce(&mine, &rounds, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
    double *blk = malloc(per * ncols * sizeof(double));
    if (!all_ok(blk ? CLI_OK : CLI_INTERNAL)) {
        free(blk);
        SAY(R, "out of memory");
        return CLI_INTERNAL;
    }
    size_t block = t->rows * t->dim;
    for (uint64_t k = 0; k < rounds; k++) {
        size_t lo = (size_t)k * per, here = lo < nrows ? nrows - lo : 0;
        here = here < per ? here : per;
        for (size_t i = 0; i < here; i++) {
            double *row = blk + i * ncols;
            size_t r = lo + i;
            if (r == t->rows) {
                memcpy(row, t->extra, ncols * sizeof(double));
                continue;
            }
            row[0] = t->u[r];
            memcpy(row + 1, t->d0 + r * t->dim, t->dim * sizeof(double));
            for (int j = 1; j <= t->order; j++)
                memcpy(row + 1 + (size_t)j * t->dim,
                       t->deriv + (size_t)(j - 1) * block + r * t->dim, t->dim * sizeof(double));
        }
        to_le(blk, here * ncols);
        MPI_Offset at = file_offset(hlen + (first + lo) * ncols * sizeof(double));
        MPI_Status ms;
        if (MPI_File_write_at_all(out, at, blk, (int)(here * ncols * sizeof(double)), MPI_BYTE,
                                  &ms) != MPI_SUCCESS)
            err = 1;
    }
    free(blk);
    if (!all_ok(err ? CLI_INTERNAL : CLI_OK)) {
        SAY(R, "cannot write '%s': MPI-IO write failed", R->o.output);
        return CLI_INTERNAL;
    }
    return CLI_OK;
}

/* ---- the fit ---- */

static const char *where(uint64_t record, char buf[48])
{
    snprintf(buf, 48, "at record %" PRIu64, record);
    return buf;
}

/* The exit status of a failed fit (src/cli/data.c's mapping): bad input,
 * or a failure of the machine. Every rank computes it alike. */
static int fit_status(l1s_status st)
{
    switch (st) {
    case L1S_ERR_NOT_INCREASING:
    case L1S_ERR_DUPLICATE:
    case L1S_ERR_PERIOD:
    case L1S_ERR_TOO_FEW:
    case L1S_ERR_NOT_FINITE:
    case L1S_ERR_ORDER:
    case L1S_ERR_ARG:
    case L1S_ERR_DIM:
        return CLI_INPUT;
    default:
        return CLI_INTERNAL;
    }
}

/* The diagnostic of a failed fit, as `l1spline fit` words it for binary
 * input (src/cli/data.c); rank 0 reads the records it quotes. */
static int fit_failed(run *R, l1s_status st, const l1s_report *rep, uint64_t n)
{
    const cli_opts *o = &R->o;
    uint64_t i = rep->index < n ? rep->index : n - 1;
    size_t first = o->functional ? 1 : 0, m = (size_t)R->cols - first;
    char a[32], b[32], w[48];
    double ri[64], rp[64];
    int rc = fit_status(st);
    if (R->rank != 0)
        return rc;
    /* A duplicate, or a parametric fit's failure at a point (a lost chord,
     * an overflow): fitmsg.c's words. */
    if (!o->functional || st == L1S_ERR_DUPLICATE) {
        cli_where at = {R->name, 1, NULL, NULL};
        int point_rc = cli_point_failed(&at, st, (size_t)i);
        if (point_rc >= 0)
            return point_rc;
    }
    switch (st) {
    case L1S_ERR_NOT_INCREASING:
        if (o->functional && i > 0) {
            read_one(R, i, ri);
            read_one(R, i - 1, rp);
            cli_error_rec(R->name, (size_t)i, 0, "x is not increasing: %s after %s %s",
                          cli_num(ri[0], a), cli_num(rp[0], b), where(i - 1, w));
            return CLI_INPUT;
        }
        break;
    case L1S_ERR_DUPLICATE:
        break; /* at point 0: below */
    case L1S_ERR_PERIOD: {
        size_t c = rep->column < m ? rep->column : 0;
        read_one(R, n - 1, ri);
        read_one(R, 0, rp);
        char name[32];
        if (o->functional)
            snprintf(name, sizeof name, m == 1 ? "y" : "y%zu", c + 1);
        else if (m <= 3)
            snprintf(name, sizeof name, "%c", "xyz"[c]);
        else
            snprintf(name, sizeof name, "x%zu", c + 1);
        cli_error_rec(R->name, (size_t)(n - 1), first + c,
                      "--closed: the last row must repeat the first (%s): %s = %s here, %s there",
                      "record 0", name, cli_num(ri[first + c], a), cli_num(rp[first + c], b));
        return CLI_INPUT;
    }
    case L1S_ERR_TOO_FEW:
        cli_error_rec(R->name, (size_t)(n - 1), CLI_NO_COL,
                      "too few distinct points: %zu (a curve needs at least 2%s)", rep->index,
                      o->drop_duplicates ? " after dropping duplicates" : "");
        return CLI_INPUT;
    case L1S_ERR_NOT_FINITE:
        cli_error_rec(R->name, (size_t)i, rep->column < m ? first + rep->column : CLI_NO_COL,
                      "not a finite number");
        return CLI_INPUT;
    default:
        return cli_fit_other_failed(o->command, st);
    }
    cli_error_rec(R->name, (size_t)i, CLI_NO_COL, "fit failed: %s", l1s_status_message(st));
    return rc;
}

/* The first duplicate point (a row equal to the one before it; `before`:
 * the row before v, or NULL) among records [first, min(first + count,
 * end)) of this rank, over all the ranks: UINT64_MAX if none. */
static uint64_t first_duplicate(const run *R, const double *v, const double *before, uint64_t first,
                                uint64_t count, uint64_t end)
{
    size_t cols = (size_t)R->cols;
    uint64_t mine = UINT64_MAX, best = UINT64_MAX;
    for (uint64_t i = 0; i < count && first + i < end && mine == UINT64_MAX; i++) {
        const double *row = v + i * cols, *prev = i ? row - cols : before;
        size_t c = 0;
        while (prev && c < cols && row[c] == prev[c])
            c++;
        if (prev && c == cols)
            mine = first + i;
    }
    MPI_Allreduce(&mine, &best, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    return best;
}

/* The first non-finite input value over the ranks, reported as the reader
 * of `l1spline fit` does: after a duplicate point before it in an open
 * parametric fit, which is then the message (the first error in input
 * order). */
static int check_finite(run *R, const double *v, const double *before, uint64_t first,
                        uint64_t count)
{
    uint64_t mine[3] = {UINT64_MAX, 0, 0};
    for (uint64_t i = 0; i < count * R->cols; i++)
        /* read_records filled these count * cols values (it read count *
         * cols * itemsize bytes); the analyzer does not relate the products. */
        // NOLINTNEXTLINE(clang-analyzer-core.CallAndMessage)
        if (!isfinite(v[i])) {
            mine[0] = first + i / R->cols;
            mine[1] = i % R->cols;
            mine[2] = isnan(v[i]) ? 0 : v[i] > 0 ? 1 : 2;
            break;
        }
    uint64_t best[3] = {UINT64_MAX, 0, 0};
    /* The minimum record, then its column and kind from the rank that has it. */
    MPI_Allreduce(mine, best, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    if (best[0] == UINT64_MAX)
        return CLI_OK;
    int owner = mine[0] == best[0] ? R->rank : R->size, who = R->size;
    MPI_Allreduce(&owner, &who, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (R->rank == who)
        memcpy(best, mine, sizeof best);
    MPI_Bcast(best, 3, MPI_UINT64_T, who, MPI_COMM_WORLD);
    const cli_opts *o = &R->o;
    if (!o->functional && !o->closed && !o->drop_duplicates) {
        uint64_t dup = first_duplicate(R, v, before, first, count, best[0]);
        cli_where at = {R->name, 1, NULL, NULL};
        if (dup != UINT64_MAX &&
            (R->rank != 0 || cli_point_failed(&at, L1S_ERR_DUPLICATE, (size_t)dup) >= 0))
            return CLI_INPUT;
    }
    if (R->rank == 0)
        cli_error_rec(R->name, (size_t)best[0], (size_t)best[1], "not a finite number: %s",
                      best[2] == 0   ? "nan"
                      : best[2] == 1 ? "inf"
                                     : "-inf");
    return CLI_INPUT;
}

/* The library's duplicate rule on the rows read (a row equal to the input
 * row before it is dropped; `before` is that row for the first, or NULL). */
static size_t compact(double *p, size_t n, size_t d, const double *before)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const double *prev = i ? p + (i - 1) * d : before;
        if (prev) {
            size_t c = 0;
            while (c < d && p[i * d + c] == prev[c])
                c++;
            if (c == d)
                continue;
        }
        if (m != i)
            memmove(p + m * d, p + i * d, d * sizeof(double));
        m++;
    }
    return m;
}

static int fit_file(run *R)
{
    const cli_opts *o = &R->o;
    int rc;
    MPI_File out;
    if ((rc = open_output(R, &out)) != CLI_OK)
        return rc;
    int out_open = 1;
    double t0 = MPI_Wtime();
    if ((rc = open_input(R)) != CLI_OK)
        goto fail;
    uint64_t n = R->rows;
    if (n == 0) {
        SAY(R, "%s: no data: the input is empty", R->name);
        rc = CLI_INPUT;
        goto fail;
    }
    if (o->functional && R->cols < 2) {
        SAY(R, "%s: functional data need an x column and at least one y column, found 1 column",
            R->name);
        rc = CLI_INPUT;
        goto fail;
    }
    uint64_t need = o->functional && o->closed ? 3 : 2;
    if (n < need) {
        if (R->rank == 0)
            cli_error_rec(R->name, (size_t)(n - 1), CLI_NO_COL,
                          "too few points: %" PRIu64 " (at least %" PRIu64 " needed%s)", n, need,
                          need == 3 ? " for --closed functional data" : "");
        rc = CLI_INPUT;
        goto fail;
    }
    /* This rank's slice [lo, hi), and the record before it. */
    uint64_t P = (uint64_t)R->size, r = (uint64_t)R->rank, q = n / P, rem = n % P;
    uint64_t lo = r * q + (r < rem ? r : rem), hi = lo + q + (r < rem ? 1 : 0);
    uint64_t from = lo > 0 ? lo - 1 : 0, count = hi - from;
    size_t cols = (size_t)R->cols, local = (size_t)(hi - lo), skip = (size_t)(lo - from);
    const int functional = o->functional;
    size_t dim = functional ? cols - 1 : cols, K = (size_t)o->order;
    double *v = malloc(((size_t)count ? (size_t)count : 1) * cols * sizeof(double));
    double *x = functional ? malloc((local ? local : 1) * sizeof(double)) : NULL;
    double *y = functional ? malloc((local ? local : 1) * dim * sizeof(double)) : NULL;
    double *u = malloc((local ? local : 1) * sizeof(double));
    double *deriv = malloc((local ? local : 1) * dim * K * sizeof(double));
    if (!all_ok(v && u && deriv && (!functional || (x && y)) ? CLI_OK : CLI_INTERNAL)) {
        SAY(R, "out of memory");
        rc = CLI_INTERNAL;
        goto free_fail;
    }
    if ((rc = read_records(R, from, count, v)) != CLI_OK)
        goto free_fail;
    if ((rc = check_finite(R, v + skip * cols, skip ? v : NULL, lo, local)) != CLI_OK)
        goto free_fail;
    R->t_read = MPI_Wtime() - t0;
    t0 = MPI_Wtime();
    l1s_options lib;
    cli_lib_options(o, &lib);
    l1s_report rep;
    l1s_status st;
    const double *pts = v + skip * cols;
    if (functional) {
        for (size_t i = 0; i < local; i++) {
            x[i] = pts[i * cols];
            memcpy(y + i * dim, pts + i * cols + 1, dim * sizeof(double));
        }
        st = l1s_mpi_fit_functional(MPI_COMM_WORLD, local, dim, x, y, &lib, deriv, &rep);
    } else {
        st = l1s_mpi_fit_curve(MPI_COMM_WORLD, local, dim, pts, NULL, &lib, u, deriv, &rep);
    }
    R->t_fit = MPI_Wtime() - t0;
    if (st != L1S_OK) {
        rc = fit_failed(R, st, &rep, n);
        goto free_fail;
    }
    /* D^0 of the rows written: the points without their repeats. */
    size_t rows = rep.points;
    double *d0 = o->functional ? y : v + skip * cols;
    if (!o->functional && o->drop_duplicates &&
        compact(v + skip * cols, local, dim, skip ? v : NULL) != rows) {
        SAY(R, "internal error: the duplicate count disagrees with the library");
        rc = CLI_INTERNAL;
        goto free_fail;
    }
    /* A closed curve's last row is the closing repeat, as fit writes it. */
    double *closing = NULL;
    if (o->closed && !o->functional &&
        (rc = closing_row(R, &lib, rows, dim, u, d0, deriv, &closing)) != CLI_OK)
        goto free_fail;
    uint64_t mine = rows + (closing ? 1 : 0), first = 0, total = 0, dropped = 0,
             mine_dropped = rep.dropped;
    MPI_Exscan(&mine, &first, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (R->rank == 0)
        first = 0;
    MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&mine_dropped, &dropped, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (o->drop_duplicates && !o->quiet)
        SAY(R, "dropped %" PRIu64 " duplicate point%s", dropped, dropped == 1 ? "" : "s");
    t0 = MPI_Wtime();
    table t = {rows, dim, o->order, o->functional ? x : u, d0, deriv, closing};
    rc = write_table(R, out, &t, first, total);
    free(closing);
    out_open = 0;
    if (MPI_File_close(&out) != MPI_SUCCESS && rc == CLI_OK)
        rc = CLI_INTERNAL;
    if (!all_ok(rc)) {
        if (rc == CLI_OK)
            rc = CLI_INTERNAL;
        goto free_fail;
    }
    R->t_write = MPI_Wtime() - t0;
    if (R->rank == 0 && rename(R->tmp, o->output) != 0) {
        cli_error("cannot write '%s': %s", o->output, strerror(errno));
        rc = CLI_INTERNAL;
    }
    rc = bcast_int(rc);
    if (rc == CLI_OK) {
        free(R->tmp);
        R->tmp = NULL;
    }
free_fail:
    free(v);
    free(x);
    free(y);
    free(u);
    free(deriv);
fail:
    if (R->in_open)
        MPI_File_close(&R->in);
    R->in_open = 0;
    if (out_open)
        MPI_File_close(&out);
    if (rc != CLI_OK)
        drop_output(R);
    return rc;
}

static int cmd_fit(run *R, int argc, char **argv)
{
    cli_opts *o = &R->o;
    cli_opts_init(o, "fit");
    /* Rank 0 parses (and prints why not); the others parse the same argv
     * only once it is known to be good, so they print nothing. */
    int rc = R->rank == 0 ? cli_parse(CLI_CMD_FIT, argc, argv, o) : CLI_OK;
    rc = bcast_int(rc);
    if (rc < 0) {
        if (R->rank == 0)
            help();
        return CLI_OK;
    }
    if (rc != CLI_OK)
        return rc;
    if (R->rank != 0)
        cli_parse(CLI_CMD_FIT, argc, argv, o);
    if (o->method != CLI_METHOD_LOCAL) {
        SAY(R, "fit: --method %s is a global method: l1spline-mpi fits --method local only",
            cli_method_name(o->method));
        return CLI_INPUT;
    }
    if (cli_cuts(o)) {
        SAY(R, "fit: --corners and --gaps cut the input into pieces: fit them with l1spline "
               "(l1spline-mpi fits one sequence)");
        return CLI_INPUT;
    }
    if (o->stream > 0) {
        SAY(R, "fit: --stream reads standard input; l1spline-mpi reads a file (leave it out)");
        return CLI_INPUT;
    }
    if (cli_is_stdio(o->input)) {
        SAY(R, "fit: l1spline-mpi reads a file with MPI-IO, not standard input");
        return CLI_INPUT;
    }
    if (cli_is_stdio(o->output)) {
        SAY(R, "fit: l1spline-mpi needs -o FILE (.npy or raw): MPI-IO writes files, not "
               "standard output");
        return CLI_INPUT;
    }
    R->name = o->input;
    R->in_fmt = o->in_fmt != CLI_FMT_AUTO ? o->in_fmt : cli_format_of_path(o->input);
    R->out_fmt = o->out_fmt != CLI_FMT_AUTO ? o->out_fmt : cli_format_of_path(o->output);
    if (R->out_fmt != CLI_FMT_NPY && R->out_fmt != CLI_FMT_RAW) {
        SAY(R,
            "fit: l1spline-mpi writes .npy or raw output, not %s (name the output .npy or "
            "give --output-format npy|raw)",
            R->out_fmt == CLI_FMT_AUTO ? "CSV" : cli_format_name(R->out_fmt));
        return CLI_INPUT;
    }
    rc = fit_file(R);
    if (rc == CLI_OK && getenv("L1S_MPI_TIMING")) {
        double t[3] = {R->t_read, R->t_fit, R->t_write}, worst[3];
        MPI_Reduce(t, worst, 3, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
        if (R->rank == 0)
            fprintf(stderr,
                    "l1spline-mpi: timing (slowest of %d ranks): read %.3f s, fit %.3f s, "
                    "write %.3f s\n",
                    R->size, worst[0], worst[1], worst[2]);
    }
    return rc;
}

int main(int argc, char **argv)
{
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    run R;
    memset(&R, 0, sizeof R);
    MPI_Comm_rank(MPI_COMM_WORLD, &R.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &R.size);
    int rc;
    const char *cmd = argc > 1 ? argv[1] : "";
    if (argc < 2 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        if (R.rank == 0)
            help();
        rc = argc < 2 ? CLI_INPUT : CLI_OK;
    } else if (strcmp(cmd, "--version") == 0) {
        if (R.rank == 0)
            printf("l1spline-mpi %s (library %s)\n", L1S_VERSION_STRING, l1s_version_string());
        rc = CLI_OK;
    } else if (strcmp(cmd, "fit") == 0) {
        rc = cmd_fit(&R, argc - 1, argv + 1);
    } else {
        SAY(&R, "unknown command '%s' (l1spline-mpi has one: fit)", cmd);
        rc = CLI_INPUT;
    }
    fflush(stdout);
    MPI_Finalize();
    return rc;
}
