/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * fit in blocks (fitblocks.h). The whole-input path runs one library fit,
 * then writes its 56 MB (1e6 x 3, K = 2, .npy) in one serial stretch,
 * which the commit's fsync then waits for. Here every thread of the team
 * takes the next block of CLI_FIT_BLOCK points, fits it with its halos
 * (l1s_fit_block_curve: the whole fit's rows, bit for bit), assembles its
 * rows in a buffer of its own and writes them: binary rows at their offset
 * at once (cli_out_pwrite), CSV text in block order (the thread whose turn
 * it is). A syncer thread (cli_out_sync_begin) makes the bytes durable
 * meanwhile, so that writing, the device's work and the fitting overlap;
 * the derivatives live in a few cache-sized buffers instead of K n d
 * doubles; the bytes are the whole path's for every team size.
 *
 * Before the blocks: the parameter steps, in chunks over the team (the
 * library's l1s_steps, as every fit computes them), and then, on one
 * thread, their running sum in order, u_0 = 0, u_{i+1} = u_i + du_i (the
 * whole fit's bits), keeping each block's first parameter; a block sums
 * its own from there, the same additions in the same order. A duplicate
 * point, a step that is not finite and > 0, a parameter that does not
 * increase, or a failed block fit stops the team: the output is rewound
 * and the whole-input fit runs and words the failure (the first in input
 * order) as it always has.
 */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fitblocks.h"

#include "diag.h"
#include "num.h"
#include "writer.h"

#define STEP_CHUNK ((size_t)1 << 16) /* steps per chunk of the step pass */
#define MAX_TEAM 16
#define MAX_COLS 64 /* a thread's buffers stay below 40 MB (CSV text) */
#define NUM_MAX 32  /* cli_fmt17's at most 24 characters and a separator */

typedef struct job {
    const double *pts;
    size_t n, d, ncols, nblocks, nchunks, halo;
    int order;
    int csv;
    l1s_options lib; /* one thread a block fit */
    double *du;      /* n - 1 steps */
    double *u0;      /* each block's first parameter */
    cli_out *out;
    cli_progress *prog;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    size_t next_chunk, chunks_done; /* the step pass */
    int u_ready;                    /* u0 is summed */
    size_t next_block;              /* the next block to fit */
    size_t turn;                    /* the next block to write */
    int failed;                     /* the points fail: the whole path words it */
    int write_err;                  /* errno of a failed pwrite */
    uint64_t base;                  /* binary: the offset of row 0 (after the header) */
    int stop;                       /* failed, or a write failed */
} job;

typedef struct worker {
    job *j;
    double *deriv; /* K blocks of rows x d */
    double *u;     /* the block's parameters */
    double *vals;  /* binary: rows x ncols; CSV: one row */
    char *text;    /* CSV: the block's text */
} worker;

/* Blocks of CLI_FIT_BLOCK rows, but the last two blocks' worth and the
 * rest (2 to 3 of them) cut in quarters, so that the team ends within a
 * quarter block of each other; the last block takes what is left (fewer
 * than two quarters). Every block but the last has a full halo after it
 * (a quarter is 4096 rows). */
#define TAIL_BLOCK (CLI_FIT_BLOCK / 4)

static size_t big_blocks(size_t n)
{
    return n / CLI_FIT_BLOCK - 2; /* n >= 2 CLI_FIT_BLOCK (applies) */
}

static size_t block_count(size_t n)
{
    return big_blocks(n) + (n - big_blocks(n) * CLI_FIT_BLOCK) / TAIL_BLOCK;
}

static size_t block_lo(const job *j, size_t b)
{
    size_t big = big_blocks(j->n);
    return b <= big ? b * CLI_FIT_BLOCK : big * CLI_FIT_BLOCK + (b - big) * TAIL_BLOCK;
}

static size_t block_hi(const job *j, size_t b)
{
    return b + 1 == j->nblocks ? j->n : block_lo(j, b + 1);
}

static void stop_failed(job *j)
{
    pthread_mutex_lock(&j->mu);
    j->failed = j->stop = 1;
    pthread_cond_broadcast(&j->cv);
    pthread_mutex_unlock(&j->mu);
}

/* Steps [lo, hi): 1 when one is refused (a duplicate: equal coordinates,
 * which the whole fit refuses before any step, whatever --param). */
static int steps_chunk(const job *j, size_t c)
{
    size_t lo = c * STEP_CHUNK, hi = lo + STEP_CHUNK < j->n - 1 ? lo + STEP_CHUNK : j->n - 1;
    size_t d = j->d;
    l1s_steps(hi - lo + 1, d, j->pts + lo * d, j->lib.param, j->du + lo);
    for (size_t i = lo; i < hi; i++) {
        const double *p = j->pts + i * d, *q = p + d;
        size_t k = 0;
        while (k < d && p[k] == q[k])
            k++;
        if (k == d || !isfinite(j->du[i]) || !(j->du[i] > 0))
            return 1;
    }
    return 0;
}

/* The running sum of the steps, in order; u0[b] = u at block b's first
 * point. 1 when a parameter is not finite or does not increase (a step
 * lost next to a large u), as the whole fit checks. */
static int sum_steps(job *j)
{
    double u = 0;
    for (size_t b = 0; b < j->nblocks; b++) {
        size_t lo = block_lo(j, b), hi = block_hi(j, b);
        j->u0[b] = u;
        for (size_t i = lo; i < hi && i + 1 < j->n; i++) {
            double next = u + j->du[i];
            if (!isfinite(next) || !(next > u))
                return 1;
            u = next;
        }
    }
    return 0;
}

/* The step pass: chunks claimed in turn; the thread that finishes the last
 * one sums them. Returns 0 when the team stopped. */
static int step_pass(job *j)
{
    pthread_mutex_lock(&j->mu);
    while (!j->stop && j->next_chunk < j->nchunks) {
        size_t c = j->next_chunk++;
        pthread_mutex_unlock(&j->mu);
        int bad = steps_chunk(j, c);
        pthread_mutex_lock(&j->mu);
        if (bad)
            j->failed = j->stop = 1;
        if (++j->chunks_done == j->nchunks && !j->stop) {
            pthread_cond_broadcast(&j->cv); /* the blocks may start */
            pthread_mutex_unlock(&j->mu);
            bad = sum_steps(j);
            pthread_mutex_lock(&j->mu);
            if (bad)
                j->failed = j->stop = 1;
            j->u_ready = 1;
        }
        pthread_cond_broadcast(&j->cv);
    }
    while (!j->stop && j->chunks_done < j->nchunks)
        pthread_cond_wait(&j->cv, &j->mu);
    int go = !j->stop;
    pthread_mutex_unlock(&j->mu);
    return go;
}

/* Block b's rows into w's buffer; its byte count. */
static size_t assemble(const job *j, worker *w, size_t b)
{
    size_t lo = block_lo(j, b), rows = block_hi(j, b) - lo, d = j->d, nc = j->ncols;
    const double *pts = j->pts + lo * d;
    w->u[0] = j->u0[b];
    for (size_t k = 1; k < rows; k++)
        w->u[k] = w->u[k - 1] + j->du[lo + k - 1];
    if (!w->text) { /* binary */
        for (size_t k = 0; k < rows; k++) {
            double *v = w->vals + k * nc;
            v[0] = w->u[k];
            memcpy(v + 1, pts + k * d, d * sizeof(double));
            for (int o = 1; o <= j->order; o++)
                memcpy(v + 1 + (size_t)o * d, w->deriv + ((size_t)(o - 1) * rows + k) * d,
                       d * sizeof(double));
        }
        cli_le_doubles(w->vals, rows * nc);
        return rows * nc * sizeof(double);
    }
    char *p = w->text;
    for (size_t k = 0; k < rows; k++) {
        double *v = w->vals;
        v[0] = w->u[k];
        memcpy(v + 1, pts + k * d, d * sizeof(double));
        for (int o = 1; o <= j->order; o++)
            memcpy(v + 1 + (size_t)o * d, w->deriv + ((size_t)(o - 1) * rows + k) * d,
                   d * sizeof(double));
        for (size_t c = 0; c < nc; c++) {
            p += cli_fmt17(v[c], p);
            *p++ = c + 1 < nc ? ',' : '\n';
        }
    }
    return (size_t)(p - w->text);
}

/* Block b fitted and assembled: 0 when it fails. */
static int fit_block(const job *j, worker *w, size_t b)
{
    size_t lo = block_lo(j, b), hi = block_hi(j, b);
    size_t left = lo > 0 ? j->halo : 0, right = hi < j->n ? j->halo : 0;
    unsigned flags = (lo == 0 ? L1S_BLOCK_FIRST : 0u) | (hi == j->n ? L1S_BLOCK_LAST : 0u);
    l1s_report rep;
    l1s_status st = l1s_fit_block_curve(left, hi - lo, right, j->d, j->pts + (lo - left) * j->d,
                                        j->du + (lo - left), flags, &j->lib, w->deriv, &rep);
    return st == L1S_OK;
}

static void *run_worker(void *arg)
{
    worker *w = arg;
    job *j = w->j;
    if (!step_pass(j))
        return NULL;
    for (;;) {
        pthread_mutex_lock(&j->mu);
        size_t b = j->stop || j->next_block >= j->nblocks ? SIZE_MAX : j->next_block++;
        pthread_mutex_unlock(&j->mu);
        if (b == SIZE_MAX)
            return NULL;
        if (!fit_block(j, w, b)) {
            stop_failed(j);
            return NULL;
        }
        pthread_mutex_lock(&j->mu);
        while (!j->stop && !j->u_ready)
            pthread_cond_wait(&j->cv, &j->mu);
        pthread_mutex_unlock(&j->mu);
        size_t bytes = assemble(j, w, b);
        if (!j->csv) {
            /* Binary rows have their place: written at once, in any order. */
            int e = cli_out_pwrite(j->out, w->vals, bytes,
                                   j->base + (uint64_t)block_lo(j, b) * j->ncols * sizeof(double));
            cli_progress_add(j->prog, (double)(block_hi(j, b) - block_lo(j, b)));
            if (e) {
                pthread_mutex_lock(&j->mu);
                j->write_err = j->write_err ? j->write_err : e;
                j->stop = 1;
                pthread_cond_broadcast(&j->cv);
                pthread_mutex_unlock(&j->mu);
                return NULL;
            }
            continue;
        }
        pthread_mutex_lock(&j->mu);
        while (!j->stop && j->turn != b)
            pthread_cond_wait(&j->cv, &j->mu);
        int go = !j->stop;
        pthread_mutex_unlock(&j->mu);
        if (!go)
            return NULL;
        /* CSV: in order; only the thread whose turn it is touches out. */
        cli_out_write_now(j->out, j->csv ? (const void *)w->text : (const void *)w->vals, bytes);
        cli_out_writeback(j->out);
        cli_progress_add(j->prog, (double)(block_hi(j, b) - block_lo(j, b)));
        pthread_mutex_lock(&j->mu);
        j->turn++;
        if (cli_out_failed(j->out))
            j->stop = 1;
        pthread_cond_broadcast(&j->cv);
        pthread_mutex_unlock(&j->mu);
    }
}

static void worker_free(worker *w)
{
    free(w->deriv);
    free(w->u);
    free(w->vals);
    free(w->text);
}

static int worker_alloc(worker *w, job *j)
{
    size_t rows = CLI_FIT_BLOCK; /* a block's bound (the last: < 2 TAIL_BLOCK) */
    w->j = j;
    w->deriv = malloc((size_t)j->order * rows * j->d * sizeof(double));
    w->u = malloc(rows * sizeof(double));
    w->vals = malloc((j->csv ? 1 : rows) * j->ncols * sizeof(double));
    w->text = j->csv ? malloc(rows * j->ncols * NUM_MAX) : NULL;
    return w->deriv && w->u && w->vals && (!j->csv || w->text);
}

/* The fits the blocks serve: open, parametric, the local method, the
 * batch engine (the default), no duplicates to drop, at least two blocks,
 * at most MAX_COLS columns, into a temporary file (rewound when the whole
 * path must run after all). */
static int applies(const cli_opts *o, const cli_data *dt, const cli_out *out)
{
    return !o->functional && !o->closed && !o->drop_duplicates && !cli_cuts(o) &&
           o->method == CLI_METHOD_LOCAL &&
           (o->engine == L1S_ENGINE_AUTO || o->engine == L1S_ENGINE_BATCH) && !dt->fitted &&
           dt->n >= 2 * CLI_FIT_BLOCK && dt->dim > 0 && dt->dim <= MAX_COLS && o->order >= 1 &&
           1 + ((size_t)o->order + 1) * dt->dim <= MAX_COLS && cli_out_seekable(out);
}

int cli_fit_blocks(const cli_opts *o, const cli_data *dt, cli_format ofmt, cli_out *out,
                   cli_progress *prog)
{
    if (!applies(o, dt, out))
        return CLI_FIT_WHOLE;
    job j = {.pts = dt->y, .n = dt->n, .d = dt->dim, .order = o->order, .out = out, .prog = prog};
    j.ncols = 1 + ((size_t)o->order + 1) * j.d;
    j.nblocks = block_count(j.n);
    j.nchunks = (j.n - 1 + STEP_CHUNK - 1) / STEP_CHUNK;
    j.halo = L1S_BLOCK_HALO(o->order);
    j.csv = ofmt == CLI_FMT_CSV;
    cli_lib_options(o, &j.lib);
    j.lib.threads = 1;
    size_t team = (size_t)cli_threads(o);
    if (team > j.nblocks)
        team = j.nblocks;
    if (team > MAX_TEAM)
        team = MAX_TEAM;
    if (team < 1)
        team = 1;
    worker w[MAX_TEAM];
    memset(w, 0, sizeof w);
    size_t nnames = 0;
    char **names = cli_output_names(dt, o->order, 0, &nnames);
    j.du = malloc((j.n - 1) * sizeof(double));
    j.u0 = malloc((j.nblocks + 1) * sizeof(double)); /* nblocks >= 2 (applies) */
    int ok = names && nnames == j.ncols && j.du && j.u0;
    for (size_t t = 0; t < team && ok; t++)
        ok = worker_alloc(&w[t], &j);
    int rc = CLI_FIT_WHOLE;
    if (!ok)
        goto done;
    char what[600];
    snprintf(what, sizeof what, "fitting %zu points into %s", j.n, o->output);
    cli_writer wr;
    if ((rc = cli_writer_begin(&wr, out, ofmt, nnames, (const char *const *)names, j.n, 1, NULL)) !=
        CLI_OK)
        goto done;
    cli_progress_begin(prog, what, (double)j.n, CLI_UNIT_POINTS);
    if (!j.csv) {
        cli_out_flush(out); /* the header, then the rows at their offsets */
        j.base = wr.header_len;
    }
    pthread_mutex_init(&j.mu, NULL);
    pthread_cond_init(&j.cv, NULL);
    cli_out_sync_begin(out);
    pthread_t tid[MAX_TEAM];
    size_t started = 0;
    /* Helpers that cannot start leave their blocks to the others. */
    for (size_t t = 1; t < team; t++)
        if (pthread_create(&tid[started], NULL, run_worker, &w[started + 1]) == 0)
            started++;
    run_worker(&w[0]);
    for (size_t t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    pthread_cond_destroy(&j.cv);
    pthread_mutex_destroy(&j.mu);
    /* The syncer goes on: the commit's fsync joins it. */
    if (j.write_err)
        cli_out_fail(out, j.write_err);
    if (cli_out_failed(out)) {
        cli_progress_cancel(prog);
        rc = CLI_OK; /* the commit reports the write error */
    } else if (j.failed) {
        cli_progress_cancel(prog);
        rc = cli_out_rewind(out) == CLI_OK ? CLI_FIT_WHOLE : CLI_OK;
    } else {
        wr.rows = j.n;
        rc = cli_writer_end(&wr);
        cli_progress_end(prog);
    }
done:
    for (size_t t = 0; t < team; t++)
        worker_free(&w[t]);
    free(j.du);
    free(j.u0);
    cli_names_free(names, nnames);
    return rc;
}
