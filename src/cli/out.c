/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Output: a large buffer over write(2); -o OUT goes to a temporary file in
 * OUT's directory that is renamed over OUT only once everything is written,
 * so a failure (or an interrupt) never leaves a half-written OUT. Rows of
 * numbers are formatted (cli_fmt17) on several threads and written in
 * order. readlink, fchmod and fstatvfs are POSIX.1-2008 (the build's
 * _POSIX_C_SOURCE); sync_file_range (cli_out_writeback) is Linux's.
 */
#if defined(__linux__) && !defined(_GNU_SOURCE)
#define _GNU_SOURCE /* sync_file_range */ /* NOLINT(bugprone-reserved-identifier) */
#endif
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "out.h"

#include "diag.h"
#include "num.h"

#define BUF_CAP ((size_t)1 << 20)
#define NUM_MAX 32 /* cli_fmt17's buffer (it writes at most 24) and a separator */

struct cli_out {
    int fd;
    char *path; /* final path (for messages if direct); NULL: standard output */
    char *tmp;  /* the temporary file being written */
    char *buf;
    size_t len;
    int err;         /* errno of the first write failure */
    int direct;      /* path is a device or a pipe: written in place */
    uint64_t pos;    /* bytes written to fd by raw_write */
    uint64_t kicked; /* bytes whose writeback cli_out_writeback started */
    /* The syncer (cli_out_sync_begin): a thread that makes the bytes
     * written so far durable while the program goes on. */
    int syncing;
    pthread_t syncer;
    pthread_mutex_t smu;
    pthread_cond_t scv;
    uint64_t sync_want; /* bytes written: what the syncer may make durable */
    int sync_quit;
    int sync_err; /* errno of a failed fdatasync, for the commit */
};

/* The temporary file to remove if a signal ends the program. */
static char sig_tmp[4096];
static volatile sig_atomic_t sig_armed;

/* Every signal whose default action ends the process and that a user, a
 * terminal or a resource limit may send. SIGXFSZ is not among them: it is
 * ignored, so that a file-size limit makes write(2) fail with EFBIG, which
 * is reported as a write error. */
static const int fatal_signals[] = {SIGHUP,  SIGINT,  SIGQUIT, SIGTERM,   SIGUSR1, SIGUSR2,
                                    SIGALRM, SIGPIPE, SIGXCPU, SIGVTALRM, SIGPROF};

/* Removes the temporary file, then dies of the same signal (default action
 * restored, the signal raised again once the handler returns), so that the
 * exit status names it. Only async-signal-safe calls. */
static void on_signal(int sig)
{
    if (sig_armed)
        unlink(sig_tmp);
    struct sigaction dfl;
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, NULL);
    raise(sig);
}

/* The input's name for the SIGBUS message (set by the commands). */
static char bus_input[1024];

/* SIGBUS is what reading a mapped input file gives once the file has
 * shrunk under the mapping: remove the temporary file and end with one
 * line, the status of an unreadable input. */
static void on_bus(int sig)
{
    (void)sig;
    if (sig_armed)
        unlink(sig_tmp);
    static const char head[] = "l1spline: ", tail[] = ": the input file shrank while it was "
                                                      "being read (it must not change during the "
                                                      "run)\n";
    const char *name = bus_input[0] ? bus_input : "input";
    int ok = write(STDERR_FILENO, head, sizeof head - 1) >= 0;
    ok = ok && write(STDERR_FILENO, name, strlen(name)) >= 0;
    ok = ok && write(STDERR_FILENO, tail, sizeof tail - 1) >= 0;
    (void)ok; /* nothing more to do when standard error is gone */
    _exit(CLI_INPUT);
}

void cli_out_input_name(const char *name)
{
    snprintf(bus_input, sizeof bus_input, "%s", cli_is_stdio(name) ? "<stdin>" : name);
}

static void arm_bus(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_bus;
    sigfillset(&sa.sa_mask);
    sigaction(SIGBUS, &sa, NULL);
}

/* Installs the handlers (before the temporary file exists). */
static void install_handlers(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
        sigaddset(&sa.sa_mask, fatal_signals[i]); /* one handler at a time */
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++) {
        struct sigaction old;
        /* A signal ignored by the caller (nohup: SIGHUP) stays ignored. */
        if (sigaction(fatal_signals[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
            sigaction(fatal_signals[i], &sa, NULL);
    }
}

/* mkstemp(tmp) with the fatal signals blocked until the handlers know the
 * name: a signal at any moment finds either no file or a file it removes. */
static int create_armed(char *tmp)
{
    sigset_t block, old;
    sigemptyset(&block);
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
        sigaddset(&block, fatal_signals[i]);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    int fd = mkstemp(tmp);
    int saved = errno;
    if (fd >= 0 && strlen(tmp) < sizeof sig_tmp) {
        memcpy(sig_tmp, tmp, strlen(tmp) + 1);
        sig_armed = 1;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    errno = saved;
    return fd;
}

static void disarm(void)
{
    sig_armed = 0;
}

static void raw_write(cli_out *o, const char *s, size_t n)
{
    while (n > 0 && !o->err) {
        ssize_t k = write(o->fd, s, n);
        if (k < 0) {
            if (errno == EINTR)
                continue;
            o->err = errno;
            return;
        }
        s += k;
        n -= (size_t)k;
        o->pos += (uint64_t)k;
    }
}

static void flush(cli_out *o)
{
    raw_write(o, o->buf, o->len);
    o->len = 0;
}

static void put(cli_out *o, const char *s, size_t n)
{
    if (n > BUF_CAP - o->len) {
        flush(o);
        if (n >= BUF_CAP) {
            raw_write(o, s, n);
            return;
        }
    }
    memcpy(o->buf + o->len, s, n);
    o->len += n;
}

void cli_out_write(cli_out *o, const void *p, size_t n)
{
    put(o, p, n);
}

void cli_out_write_now(cli_out *o, const void *p, size_t n)
{
    flush(o);
    raw_write(o, p, n);
}

/* The syncer: at every SYNC_STEP bytes written, starts their writeback
 * and waits for them with fdatasync (the device's cache flush included),
 * so that the commit's fsync finds only the last bytes to wait for. It
 * waits on the device, with almost no CPU. */
#define SYNC_STEP ((uint64_t)8 << 20)

static void *syncer_main(void *arg)
{
    cli_out *o = arg;
    uint64_t done = 0;
    pthread_mutex_lock(&o->smu);
    for (;;) {
        while (!o->sync_quit && o->sync_want < done + SYNC_STEP)
            pthread_cond_wait(&o->scv, &o->smu);
        if (o->sync_quit)
            break;
        uint64_t want = o->sync_want;
        pthread_mutex_unlock(&o->smu);
#if defined(__linux__) && defined(SYNC_FILE_RANGE_WRITE)
        /* The whole file (bytes may arrive out of order: cli_out_pwrite). */
        (void)sync_file_range(o->fd, 0, 0, SYNC_FILE_RANGE_WRITE);
#endif
        int r = fdatasync(o->fd), e = errno;
        pthread_mutex_lock(&o->smu);
        /* A write error is seen once per file: kept for the commit. */
        if (r != 0 && e != EINVAL && e != EROFS && !o->sync_err)
            o->sync_err = e;
        done = want;
    }
    pthread_mutex_unlock(&o->smu);
    return NULL;
}

void cli_out_sync_begin(cli_out *o)
{
    if (!cli_out_seekable(o) || o->syncing)
        return;
    pthread_mutex_init(&o->smu, NULL);
    pthread_cond_init(&o->scv, NULL);
    o->sync_want = o->pos;
    o->sync_quit = 0;
    if (pthread_create(&o->syncer, NULL, syncer_main, o) == 0) {
        o->syncing = 1;
        return;
    }
    pthread_cond_destroy(&o->scv);
    pthread_mutex_destroy(&o->smu);
}

void cli_out_sync_end(cli_out *o)
{
    if (!o || !o->syncing)
        return;
    pthread_mutex_lock(&o->smu);
    o->sync_quit = 1;
    pthread_cond_signal(&o->scv);
    pthread_mutex_unlock(&o->smu);
    pthread_join(o->syncer, NULL);
    pthread_cond_destroy(&o->scv);
    pthread_mutex_destroy(&o->smu);
    o->syncing = 0;
    if (o->sync_err && !o->err)
        o->err = o->sync_err;
}

int cli_out_pwrite(cli_out *o, const void *p, size_t n, uint64_t off)
{
    const char *s = p;
    size_t left = n;
    while (left > 0) {
        ssize_t k = pwrite(o->fd, s, left, (off_t)off);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            return errno;
        s += k;
        off += (uint64_t)k;
        left -= (size_t)k;
    }
    if (o->syncing) {
        pthread_mutex_lock(&o->smu);
        o->sync_want += n;
        pthread_cond_signal(&o->scv);
        pthread_mutex_unlock(&o->smu);
    }
    return 0;
}

void cli_out_fail(cli_out *o, int err)
{
    if (!o->err)
        o->err = err;
}

void cli_out_writeback(cli_out *o)
{
    if (o->syncing) {
        pthread_mutex_lock(&o->smu);
        o->sync_want = o->pos;
        pthread_cond_signal(&o->scv);
        pthread_mutex_unlock(&o->smu);
        return;
    }
    if (!cli_out_seekable(o) || o->err || o->pos <= o->kicked)
        return;
#if defined(__linux__) && defined(SYNC_FILE_RANGE_WRITE)
    /* Starts the writeback without waiting for it; the commit's fsync
     * still waits for all of it. A failure here changes nothing. */
    (void)sync_file_range(o->fd, (off_t)o->kicked, (off_t)(o->pos - o->kicked),
                          SYNC_FILE_RANGE_WRITE);
#endif
    o->kicked = o->pos;
}

int cli_out_rewind(cli_out *o)
{
    cli_out_sync_end(o);
    if (!cli_out_seekable(o) || o->err)
        return CLI_INTERNAL;
    o->len = 0;
    if (ftruncate(o->fd, 0) != 0 || lseek(o->fd, 0, SEEK_SET) != 0) {
        o->err = errno;
        return CLI_INTERNAL;
    }
    o->pos = 0;
    o->kicked = 0;
    return CLI_OK;
}

void cli_out_str(cli_out *o, const char *s)
{
    put(o, s, strlen(s));
}

void cli_out_printf(cli_out *o, const char *fmt, ...)
{
    char line[1024];
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (k < 0)
        return;
    if ((size_t)k < sizeof line) {
        put(o, line, (size_t)k);
        return;
    }
    char *big = malloc((size_t)k + 1);
    if (!big) {
        o->err = ENOMEM;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(big, (size_t)k + 1, fmt, ap);
    va_end(ap);
    put(o, big, (size_t)k);
    free(big);
}

void cli_out_flush(cli_out *o)
{
    flush(o);
}

int cli_out_seekable(const cli_out *o)
{
    return o->tmp != NULL && !o->direct;
}

int cli_out_failed(const cli_out *o)
{
    return o->err != 0;
}

int cli_out_patch(cli_out *o, uint64_t off, const void *p, size_t n)
{
    flush(o);
    if (o->err)
        return CLI_INTERNAL;
    const char *s = p;
    while (n > 0) {
        ssize_t k = pwrite(o->fd, s, n, (off_t)off);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0) {
            o->err = errno;
            return CLI_INTERNAL;
        }
        s += k;
        off += (uint64_t)k;
        n -= (size_t)k;
    }
    return CLI_OK;
}

static void free_out(cli_out *o)
{
    free(o->path);
    free(o->tmp);
    free(o->buf);
    free(o);
}

/* A copy of s (NULL when out of memory). */
static char *dup_str(const char *s)
{
    size_t len = strlen(s) + 1;
    char *c = malloc(len);
    if (c)
        memcpy(c, s, len);
    return c;
}

/* The file that writing to path creates or replaces: path itself, or the
 * end of its chain of symbolic links, whether that file exists or not (a
 * dangling link is written through, as the shell's '>' does). NULL with
 * errno set: out of memory or a loop of links (ELOOP). */
static char *link_target(const char *path)
{
    char *cur = dup_str(path);
    for (int hops = 0; cur; hops++) {
        struct stat lst;
        if (lstat(cur, &lst) != 0 || !S_ISLNK(lst.st_mode))
            return cur;
        if (hops == 40) {
            free(cur);
            errno = ELOOP;
            return NULL;
        }
        char link[4096];
        ssize_t k = readlink(cur, link, sizeof link - 1);
        if (k < 0) {
            free(cur);
            return NULL;
        }
        link[k] = '\0';
        /* A relative target is relative to the link's directory. */
        const char *slash = strrchr(cur, '/');
        size_t dirlen = link[0] != '/' && slash ? (size_t)(slash - cur) + 1 : 0;
        char *next = malloc(dirlen + (size_t)k + 1);
        if (next) {
            memcpy(next, cur, dirlen);
            memcpy(next + dirlen, link, (size_t)k + 1);
        }
        free(cur);
        cur = next;
    }
    errno = ENOMEM;
    return NULL;
}

/* A device or a pipe (-o /dev/null, /dev/stdout): written in place, never
 * renamed over. */
static int open_direct(cli_out *o, const char *path)
{
    if ((o->fd = open(path, O_WRONLY | O_APPEND)) < 0) {
        cli_error("cannot write '%s': %s", path, strerror(errno));
        return CLI_INPUT;
    }
    o->direct = 1;
    if (!(o->path = dup_str(path))) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    return CLI_OK;
}

/* A temporary file next to target (the file path names, through its
 * links), renamed over it by the commit. */
static int open_temporary(cli_out *o, const char *shown, const char *target, const struct stat *st,
                          int exists)
{
    const char *slash = strrchr(target, '/');
    size_t dirlen = slash ? (size_t)(slash - target) + 1 : 0;
    const char *base = target + dirlen;
    size_t need = dirlen + 1 + strlen(base) + sizeof ".tmp.XXXXXX";
    o->path = dup_str(target);
    o->tmp = malloc(need);
    if (!o->path || !o->tmp) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    snprintf(o->tmp, need, "%.*s.%s.tmp.XXXXXX", (int)dirlen, target, base);
    install_handlers();
    o->fd = create_armed(o->tmp);
    if (o->fd < 0) {
        if (strcmp(shown, target) != 0)
            cli_error("cannot write '%s' (a link to '%s'): %s", shown, target, strerror(errno));
        else
            cli_error("cannot write '%s': %s", shown, strerror(errno));
        free(o->tmp);
        o->tmp = NULL;
        return CLI_INPUT;
    }
    /* mkstemp makes the file 0600: keep an existing OUT's mode, else give
     * the usual 0666 less the umask. */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(o->fd, exists ? st->st_mode & 07777 : 0666 & ~mask);
    return CLI_OK;
}

int cli_out_open(cli_out **out, const char *path)
{
    *out = NULL;
    /* A file-size limit is a write error (EFBIG), not a silent death. */
    signal(SIGXFSZ, SIG_IGN);
    arm_bus();
    cli_out *o = calloc(1, sizeof *o);
    if (!o || !(o->buf = malloc(BUF_CAP))) {
        free(o);
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    o->fd = -1;
    if (cli_is_stdio(path)) {
        o->fd = STDOUT_FILENO;
        *out = o;
        return CLI_OK;
    }
    struct stat st;
    int exists = stat(path, &st) == 0, rc;
    char *target = NULL;
    if (exists && S_ISDIR(st.st_mode)) {
        cli_error("cannot write '%s': %s", path, strerror(EISDIR));
        rc = CLI_INPUT;
    } else if (exists && (!S_ISREG(st.st_mode) || strncmp(path, "/dev/", 5) == 0 ||
                          strncmp(path, "/proc/", 6) == 0)) {
        rc = open_direct(o, path);
    } else if (!(target = link_target(path))) {
        cli_error("cannot write '%s': %s", path, strerror(errno));
        rc = errno == ENOMEM ? CLI_INTERNAL : CLI_INPUT;
    } else {
        rc = open_temporary(o, path, target, &st, exists);
    }
    free(target);
    if (rc != CLI_OK) {
        cli_out_abort(o);
        return rc;
    }
    *out = o;
    return CLI_OK;
}

uint64_t cli_out_room(const cli_out *o)
{
    uint64_t room = UINT64_MAX;
    struct stat st;
    if (o->fd < 0 || fstat(o->fd, &st) != 0 || !S_ISREG(st.st_mode))
        return room;
    struct statvfs fs;
    if (fstatvfs(o->fd, &fs) == 0 && fs.f_frsize > 0 &&
        (uint64_t)fs.f_bavail <= UINT64_MAX / fs.f_frsize)
        room = (uint64_t)fs.f_bavail * fs.f_frsize;
    struct rlimit lim;
    if (getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY &&
        (uint64_t)lim.rlim_cur < room)
        room = (uint64_t)lim.rlim_cur;
    uint64_t used = (uint64_t)st.st_size + o->len;
    return room > used ? room - used : 0;
}

/* Makes the written bytes durable before the rename publishes them, and
 * the rename itself after it (see the README's Design section). */
static int sync_file(cli_out *o)
{
    return fsync(o->fd) == 0 || errno == EINVAL || errno == EROFS ? 0 : errno;
}

static void sync_dir(const char *path)
{
    const char *slash = strrchr(path, '/');
    char dir[4096];
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if ((size_t)(slash - path) + 1 < sizeof dir)
        snprintf(dir, sizeof dir, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    else
        return;
    int fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        fsync(fd); /* the file's data are safe already; this makes its name so */
        close(fd);
    }
}

int cli_out_commit(cli_out *o)
{
    flush(o);
    const char *name = o->path ? o->path : "<stdout>";
    int rc = CLI_OK;
    if (!o->err && o->tmp)
        o->err = sync_file(o);
    /* The syncer's last fdatasync ran alongside the fsync; its error, if
     * any, is the commit's too (an error is reported once per file). */
    cli_out_sync_end(o);
    if (o->err) {
        cli_error("write error on '%s': %s", name, strerror(o->err));
        rc = CLI_INTERNAL;
    } else if (o->path) {
        int closed = close(o->fd);
        o->fd = -1;
        if (closed != 0) {
            cli_error("write error on '%s': %s", name, strerror(errno));
            rc = CLI_INTERNAL;
        } else if (o->tmp && rename(o->tmp, o->path) != 0) {
            cli_error("cannot write '%s': %s", o->path, strerror(errno));
            rc = CLI_INPUT;
        } else if (o->tmp) {
            disarm();
            sync_dir(o->path);
            free(o->tmp);
            o->tmp = NULL; /* nothing left to remove */
        }
    }
    cli_out_abort(o);
    return rc;
}

void cli_out_abort(cli_out *o)
{
    if (!o)
        return;
    cli_out_sync_end(o);
    if (o->fd >= 0 && o->fd != STDOUT_FILENO)
        close(o->fd);
    if (o->tmp) {
        unlink(o->tmp);
        disarm();
    }
    free_out(o);
}

/* ---- the header ---- */

void cli_out_header(cli_out *o, size_t n, const char *const *names)
{
    for (size_t i = 0; i < n; i++) {
        const char *s = names[i];
        if (i)
            put(o, ",", 1);
        size_t len = strlen(s);
        int quote = len && (s[0] == ' ' || s[len - 1] == ' ');
        for (size_t k = 0; k < len && !quote; k++)
            quote = s[k] == ',' || s[k] == '"' || s[k] == '\n' || s[k] == '\r';
        if (!quote) {
            put(o, s, len);
            continue;
        }
        put(o, "\"", 1);
        for (size_t k = 0; k < len; k++)
            put(o, s[k] == '"' ? "\"\"" : s + k, s[k] == '"' ? 2 : 1);
        put(o, "\"", 1);
    }
    put(o, "\n", 1);
}

/* ---- rows ---- */

/*
 * Rows are cut into blocks, formatted into a ring of text buffers by the
 * calling thread and threads - 1 helpers, and written in order by the
 * calling thread, which formats a block itself whenever the next one to
 * write is not ready: so write(2) (copying into the page cache) overlaps
 * the formatting instead of following it, with `threads` threads in all.
 * One thread: format and write in turn.
 */

#define RING_PER_THREAD 2 /* text buffers per thread */

typedef struct rows_job {
    cli_row_fn fn;
    const void *ctx;
    size_t nrows, ncols, rows_per, nblocks, nslots;
    char **text;    /* nslots buffers */
    size_t *len;    /* the text length of the block in each slot */
    int *ready;     /* the slot's block is formatted */
    double **vals;  /* per thread: one row's values */
    size_t next;    /* next block to format */
    size_t written; /* blocks written (the slot of block b is b % nslots) */
    int stop;       /* a write failed: helpers end */
    pthread_mutex_t mu;
    pthread_cond_t cv;
} rows_job;

static void format_rows(const rows_job *j, size_t block, double *vals, char *text, size_t *len)
{
    size_t lo = block * j->rows_per, hi = lo + j->rows_per < j->nrows ? lo + j->rows_per : j->nrows;
    char *p = text;
    for (size_t r = lo; r < hi; r++) {
        j->fn(j->ctx, r, vals);
        for (size_t c = 0; c < j->ncols; c++) {
            p += cli_fmt17(vals[c], p);
            *p++ = c + 1 < j->ncols ? ',' : '\n';
        }
    }
    *len = (size_t)(p - text);
}

/* Claims the next block whose slot is free (called with mu held); SIZE_MAX
 * when none is left or none can be taken yet (*wait then 1). */
static size_t claim(rows_job *j, int *wait)
{
    *wait = 0;
    if (j->stop || j->next >= j->nblocks)
        return SIZE_MAX;
    if (j->next >= j->written + j->nslots) {
        *wait = 1;
        return SIZE_MAX;
    }
    return j->next++;
}

typedef struct helper {
    rows_job *job;
    double *vals;
} helper;

static void *format_helper(void *arg)
{
    helper *h = arg;
    rows_job *j = h->job;
    pthread_mutex_lock(&j->mu);
    for (;;) {
        int wait;
        size_t b = claim(j, &wait);
        if (b == SIZE_MAX && !wait)
            break;
        if (b == SIZE_MAX) {
            pthread_cond_wait(&j->cv, &j->mu);
            continue;
        }
        size_t slot = b % j->nslots;
        pthread_mutex_unlock(&j->mu);
        format_rows(j, b, h->vals, j->text[slot], &j->len[slot]);
        pthread_mutex_lock(&j->mu);
        j->ready[slot] = 1;
        pthread_cond_broadcast(&j->cv);
    }
    pthread_mutex_unlock(&j->mu);
    return NULL;
}

/* The calling thread: writes block after block, formatting when the next
 * one is not ready and a block can be claimed. */
static void write_rows(cli_out *o, rows_job *j, double *vals, cli_progress *prog)
{
    pthread_mutex_lock(&j->mu);
    while (j->written < j->nblocks && !o->err) {
        size_t slot = j->written % j->nslots;
        if (j->ready[slot]) {
            pthread_mutex_unlock(&j->mu);
            raw_write(o, j->text[slot], j->len[slot]);
            size_t lo = j->written * j->rows_per;
            cli_progress_add(prog,
                             (double)((lo + j->rows_per < j->nrows ? j->rows_per : j->nrows - lo)));
            pthread_mutex_lock(&j->mu);
            j->ready[slot] = 0;
            j->written++;
            pthread_cond_broadcast(&j->cv);
            continue;
        }
        int wait;
        size_t b = claim(j, &wait);
        if (b == SIZE_MAX) {
            pthread_cond_wait(&j->cv, &j->mu);
            continue;
        }
        size_t s = b % j->nslots;
        pthread_mutex_unlock(&j->mu);
        format_rows(j, b, vals, j->text[s], &j->len[s]);
        pthread_mutex_lock(&j->mu);
        j->ready[s] = 1;
    }
    j->stop = 1;
    pthread_cond_broadcast(&j->cv);
    pthread_mutex_unlock(&j->mu);
}

static void rows_job_free(rows_job *j, size_t nthreads)
{
    for (size_t i = 0; j->text && i < j->nslots; i++)
        free(j->text[i]);
    for (size_t i = 0; j->vals && i < nthreads; i++)
        free(j->vals[i]);
    free(j->text);
    free(j->vals);
    free(j->len);
    free(j->ready);
}

int cli_out_rows(cli_out *o, size_t nrows, size_t ncols, cli_row_fn fn, const void *ctx,
                 int threads, cli_progress *prog)
{
    if (nrows == 0 || ncols == 0)
        return CLI_OK;
    rows_job j = {.fn = fn, .ctx = ctx, .nrows = nrows, .ncols = ncols};
    j.rows_per = ((size_t)1 << 15) / ncols < 16 ? 16 : ((size_t)1 << 15) / ncols;
    j.nblocks = (nrows - 1) / j.rows_per + 1; /* nrows >= 1; no overflow */
    size_t t = threads < 1 ? 1 : (size_t)threads;
    if (t > j.nblocks)
        t = j.nblocks;
    j.nslots = t == 1 ? 1 : RING_PER_THREAD * t;
    if (ncols > SIZE_MAX / NUM_MAX / j.rows_per)
        goto nomem;
    /* nslots >= 1 and t >= 1: nblocks >= 1 (nrows >= 1). */
    // NOLINTNEXTLINE(clang-analyzer-optin.portability.UnixAPI)
    j.text = calloc(j.nslots, sizeof *j.text);
    j.len = calloc(j.nslots, sizeof *j.len);
    j.ready = calloc(j.nslots, sizeof *j.ready);
    j.vals = calloc(t, sizeof *j.vals);
    if (!j.text || !j.len || !j.ready || !j.vals)
        goto nomem;
    for (size_t i = 0; i < j.nslots; i++)
        if (!(j.text[i] = malloc(j.rows_per * ncols * NUM_MAX)))
            goto nomem;
    for (size_t i = 0; i < t; i++)
        if (!(j.vals[i] = malloc(ncols * sizeof(double))))
            goto nomem;
    flush(o);
    pthread_t tid[64];
    helper h[64];
    size_t started = 0;
    if (t > 1) {
        pthread_mutex_init(&j.mu, NULL);
        pthread_cond_init(&j.cv, NULL);
        /* Helpers that cannot start leave their share to the others. */
        for (size_t i = 1; i < t && i < 64; i++) {
            h[started] = (helper){&j, j.vals[i]};
            if (pthread_create(&tid[started], NULL, format_helper, &h[started]) == 0)
                started++;
        }
        write_rows(o, &j, j.vals[0], prog);
        for (size_t i = 0; i < started; i++)
            pthread_join(tid[i], NULL);
        pthread_cond_destroy(&j.cv);
        pthread_mutex_destroy(&j.mu);
    } else {
        for (size_t b = 0; b < j.nblocks && !o->err; b++) {
            format_rows(&j, b, j.vals[0], j.text[0], &j.len[0]);
            raw_write(o, j.text[0], j.len[0]);
            size_t lo = b * j.rows_per;
            cli_progress_add(prog, (double)(lo + j.rows_per < nrows ? j.rows_per : nrows - lo));
        }
    }
    rows_job_free(&j, t);
    return CLI_OK;
nomem:
    rows_job_free(&j, t);
    cli_error("out of memory");
    return CLI_INTERNAL;
}
