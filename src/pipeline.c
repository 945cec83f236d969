/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The pipeline engine: one stage per derivative order, a pool of pthread
 * workers taking ready (stage, chunk) tasks. Task (j, c) computes rows of
 * chunk c of D^j with l1s_order_step; it is ready once stage j-1 has
 * finished every chunk holding a row those windows read (two rows to each
 * side, the whole end window for the first and last two rows, wrapping on
 * closed curves). Ready tasks go on a LIFO stack and are preferred to new
 * stage-1 chunks, so a chunk climbs the orders while its rows are in cache.
 *
 * One mutex and one condition variable (zstd's pool.c, simplified). A
 * failed task sets the pool's status and wakes everyone: workers stop taking
 * tasks, so nobody waits on a result that will not come, and every worker
 * is joined before the run returns.
 *
 * The engine's workers are an OpenMP team (the threads the fit's front end
 * just used for its scans, so no thread is created per fit and no idle
 * OpenMP thread spins beside the workers), the calling thread among them;
 * with pin, pthreads of its own (l1s_pipeline_run), which it binds to
 * cores. The pool's state is under its mutex either way.
 */
#include <omp.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>

#include "engine.h"
#include "threads.h"
#include "topology.h"

#ifdef L1S_TSAN
/* The region's captured values (q, side, team) go into libgomp's argument
 * block on this thread's stack after the release (l1s_gomp_sync_release,
 * threads.h), inside the parallel construct, and a pooled thread reads
 * them before its acquire: a race only in TSan's view (libgomp's own
 * wake-up orders them), so pool_run_team's own accesses, those two
 * pointers, are not instrumented; everything the workers touch through
 * them is (work_loop, the tasks). */
#define NO_TSAN __attribute__((no_sanitize_thread))
#else
#define NO_TSAN
#endif

/* A chunk's reads span at most chunk + 4 consecutive rows (cyclic), so at
 * most ceil((chunk + 4) / chunk) + 1 <= 6 chunks. */
#define MAX_NEED 8

typedef struct pool {
    /* The graph: the same at every stage. */
    size_t n, chunk, nc;
    int closed, stages;
    l1s_task_fn fn;
    void *ctx;
    int pin;
    /* Shared state, under mu. */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    unsigned *missing; /* (stages - 1) x nc: unfinished inputs of (j >= 2, c) */
    size_t *ready;     /* stack of task ids (j - 1) * nc + c */
    size_t nready, cap;
    size_t next1; /* next stage-1 chunk to hand out */
    size_t left;  /* tasks not finished */
    l1s_status status;
} pool;

/* Chunks (of the previous stage) read by chunk c; returns their count. */
static int need_chunks(const pool *q, size_t c, size_t out[MAX_NEED])
{
    size_t n = q->n, chunk = q->chunk;
    size_t lo = c * chunk, hi = l1s_chunk_end(n, chunk, c);
    size_t first, len; /* cyclic row interval [first, first + len) */
    if (q->closed) {
        len = hi - lo + 4;
        first = (lo + n - 2) % n;
        if (len >= n) {
            first = 0;
            len = n;
        }
        /* n < 2 cannot happen (l1s_order_step needs 2 knots). */
    } else if (n < 5) {
        first = 0;
        len = n;
    } else {
        size_t a = lo >= 2 ? lo - 2 : 0, b = n - hi >= 2 ? hi + 2 : n;
        if (lo < 2 && b < 5)
            b = 5;
        if (hi > n - 2 && a > n - 5)
            a = n - 5;
        first = a;
        len = b - a;
    }
    int k = 0;
    size_t r = first, covered = 0;
    while (covered < len) {
        size_t cc = r / chunk, end = l1s_chunk_end(n, chunk, cc);
        int seen = 0;
        for (int i = 0; i < k; i++)
            seen |= out[i] == cc;
        if (!seen && k < MAX_NEED)
            out[k++] = cc;
        covered += end - r;
        r = end == n ? 0 : end;
    }
    return k;
}

static int needs_chunk(const pool *q, size_t c, size_t prev)
{
    size_t list[MAX_NEED];
    int k = need_chunks(q, c, list);
    for (int i = 0; i < k; i++)
        if (list[i] == prev)
            return 1;
    return 0;
}

static int push_ready(pool *q, size_t id)
{
    if (q->nready == q->cap) {
        size_t cap = q->cap ? 2 * q->cap : 64;
        size_t *r = realloc(q->ready, cap * sizeof *r);
        if (!r)
            return -1;
        q->ready = r;
        q->cap = cap;
    }
    q->ready[q->nready++] = id;
    return 0;
}

/* Task (stage, c) is done (mu held): release the next stage's chunks that
 * were waiting for it. Returns how many became ready. */
static size_t publish_done(pool *q, int stage, size_t c)
{
    if (stage >= q->stages)
        return 0;
    size_t nc = q->nc, woken = 0;
    /* Readers of chunk c are rows at most 4 away, so chunks at most
     * ceil(4 / chunk) away, one more when a closed curve's short last chunk
     * lies in between. needs_chunk() decides exactly. */
    size_t reach = (4 + q->chunk - 1) / q->chunk + 1;
    size_t span = 2 * reach + 1;
    long long from = (long long)c - (long long)reach;
    if (span >= nc) {
        span = nc;
        from = 0;
    }
    for (size_t k = 0; k < span; k++) {
        long long t = from + (long long)k;
        if (q->closed)
            t = ((t % (long long)nc) + (long long)nc) % (long long)nc;
        else if (t < 0 || t >= (long long)nc)
            continue;
        size_t c2 = (size_t)t;
        if (!needs_chunk(q, c2, c))
            continue;
        size_t id = (size_t)stage * nc + c2;
        unsigned *m = &q->missing[id - nc];
        if (--*m == 0) {
            if (push_ready(q, id) != 0) {
                q->status = L1S_ERR_NOMEM;
                return woken;
            }
            woken++;
        }
    }
    return woken;
}

typedef struct worker_arg {
    pool *q;
    int index;
} worker_arg;

static void work_loop(pool *q, int index)
{
    pthread_mutex_lock(&q->mu);
    for (;;) {
        while (q->status == L1S_OK && q->left > 0 && q->nready == 0 && q->next1 >= q->nc)
            pthread_cond_wait(&q->cv, &q->mu);
        if (q->status != L1S_OK || q->left == 0)
            break;
        size_t id = q->nready > 0 ? q->ready[--q->nready] : q->next1++;
        pthread_mutex_unlock(&q->mu);

        int stage = (int)(id / q->nc) + 1;
        size_t c = id % q->nc, lo = c * q->chunk, hi = l1s_chunk_end(q->n, q->chunk, c);
        l1s_status st = q->fn(q->ctx, stage, lo, hi, index);

        pthread_mutex_lock(&q->mu);
        q->left--;
        if (st != L1S_OK && q->status == L1S_OK)
            q->status = st;
        size_t woken = q->status == L1S_OK ? publish_done(q, stage, c) : 0;
        if (q->status != L1S_OK || q->left == 0 || woken > 1)
            pthread_cond_broadcast(&q->cv);
        else if (woken == 1)
            pthread_cond_signal(&q->cv);
    }
    pthread_mutex_unlock(&q->mu);
}

static void *worker_main(void *arg)
{
    worker_arg *a = arg;
    if (a->q->pin)
        (void)l1s_topology_pin_self(a->index); /* best effort */
    work_loop(a->q, a->index);
    return NULL;
}

/* The pool of a run, without its threads (q's mutex initialised last, in
 * place); *team: the workers to use (threads capped at the task count). */
static l1s_status pool_init(pool *q, const l1s_seq *s, int stages, size_t chunk, int threads,
                            int pin, l1s_task_fn fn, void *ctx, size_t *team)
{
    if (!s || !fn)
        return L1S_ERR_NULL;
    if (stages < 1 || s->n < 1)
        return L1S_ERR_ARG;
    *q = (pool){0};
    q->n = s->n;
    q->chunk = chunk < 1 ? 1 : chunk > s->n ? s->n : chunk;
    q->nc = l1s_chunk_count(q->n, q->chunk);
    q->closed = s->closed;
    q->stages = stages;
    q->fn = fn;
    q->ctx = ctx;
    q->pin = pin;
    q->status = L1S_OK;
    if (q->nc > SIZE_MAX / (size_t)stages)
        return L1S_ERR_OVERFLOW;
    q->left = q->nc * (size_t)stages;
    if (stages > 1) {
        q->missing = malloc((size_t)(stages - 1) * q->nc * sizeof *q->missing);
        if (!q->missing)
            return L1S_ERR_NOMEM;
        size_t list[MAX_NEED];
        for (size_t c = 0; c < q->nc; c++) {
            unsigned k = (unsigned)need_chunks(q, c, list);
            for (int j = 0; j < stages - 1; j++)
                q->missing[(size_t)j * q->nc + c] = k;
        }
    }
    *team = threads < 1 ? 1 : (size_t)threads;
    if (*team > q->left)
        *team = q->left;
    pthread_mutex_init(&q->mu, NULL);
    pthread_cond_init(&q->cv, NULL);
    return L1S_OK;
}

/* Frees an initialised pool; returns its status. */
static l1s_status pool_end(pool *q)
{
    pthread_cond_destroy(&q->cv);
    pthread_mutex_destroy(&q->mu);
    free(q->missing);
    free(q->ready);
    return q->status;
}

static void run_side(l1s_side_task *side)
{
    if (side) {
        side->fn(side->ctx);
        side->done = 1;
    }
}

/* The run on pthreads of its own (team <= 1: on the calling thread); side
 * (or NULL) on the calling thread while they work, unless a thread could
 * not be created. */
static l1s_status pool_run_pthreads(pool *q, size_t team, l1s_side_task *side)
{
    if (team <= 1) {
        /* The synchronous fallback: same scheduler, no threads. */
        run_side(side);
        work_loop(q, 0);
        return pool_end(q);
    }
    /* team >= 2 here. */
    pthread_t *tid = malloc(team * sizeof *tid); // NOLINT(clang-analyzer-optin.portability.UnixAPI)
    worker_arg *arg =
        malloc(team * sizeof *arg); // NOLINT(clang-analyzer-optin.portability.UnixAPI)
    if (!tid || !arg) {
        free(tid);
        free(arg);
        q->status = L1S_ERR_NOMEM;
        return pool_end(q);
    }
    size_t started = 0;
    for (; started < team; started++) {
        arg[started] = (worker_arg){q, (int)started};
        if (pthread_create(&tid[started], NULL, worker_main, &arg[started]) != 0) {
            pthread_mutex_lock(&q->mu);
            if (q->status == L1S_OK)
                q->status = L1S_ERR_THREAD;
            pthread_cond_broadcast(&q->cv);
            pthread_mutex_unlock(&q->mu);
            break;
        }
    }
    if (started == team)
        run_side(side);
    for (size_t i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    free(tid);
    free(arg);
    return pool_end(q);
}

/* The run on an OpenMP team of `team` threads (probed), the calling
 * thread worker 0, which runs side (or NULL) first. */
NO_TSAN static l1s_status pool_run_team(pool *q, size_t team, l1s_side_task *side)
{
    l1s_gomp_sync_release();
#pragma omp parallel num_threads((int)team) if (team > 1)
    {
        l1s_gomp_sync_acquire();
        int w = omp_get_thread_num();
        if (w == 0)
            run_side(side);
        work_loop(q, w);
        l1s_gomp_sync_release();
    }
    l1s_gomp_sync_acquire();
    return pool_end(q);
}

/*
 * Runs every (stage, chunk) task of a sequence once, in dependency order.
 * threads <= 1 runs them on the calling thread; otherwise `threads` workers
 * (capped at the task count) are created and joined. Returns the first
 * failing task's status (later tasks are not started), or L1S_ERR_THREAD /
 * L1S_ERR_NOMEM.
 */
l1s_status l1s_pipeline_run(const l1s_seq *s, int stages, size_t chunk, int threads, int pin,
                            l1s_task_fn fn, void *ctx)
{
    pool q;
    size_t team;
    l1s_status st = pool_init(&q, s, stages, chunk, threads, pin, fn, ctx, &team);
    return st != L1S_OK ? st : pool_run_pthreads(&q, team, NULL);
}

/* The engine's task: one l1s_order_step on one worker's scratch. */
typedef struct engine_ctx {
    const l1s_seq *s;
    const double *p;
    double *deriv;
    double *work;
    size_t wsize;
} engine_ctx;

static l1s_status order_task(void *ctx, int stage, size_t lo, size_t hi, int worker)
{
    engine_ctx *e = ctx;
    size_t block = e->s->n * e->s->d;
    const double *in = stage == 1 ? e->p : e->deriv + (size_t)(stage - 2) * block;
    l1s_order_step(e->s, in, e->deriv + (size_t)(stage - 1) * block, lo, hi,
                   e->work + (size_t)worker * e->wsize);
    return L1S_OK;
}

l1s_status l1s_engine_pipeline_team(const l1s_seq *s, int order, const double *p, double *deriv,
                                    int team, size_t chunk, int pin, l1s_side_task *side)
{
    if (!s || !p || !deriv)
        return L1S_ERR_NULL;
    if (order < 1 || order > L1S_MAX_ORDER)
        return L1S_ERR_ORDER;
    if (s->n < 2)
        return L1S_ERR_TOO_FEW;
    if (team < 1)
        team = 1;
    size_t wsize = l1s_scratch_stride(s->d);
    if (wsize > SIZE_MAX / sizeof(double) / (size_t)team)
        return L1S_ERR_OVERFLOW;
    engine_ctx e = {s, p, deriv,
                    aligned_alloc(L1S_SCRATCH_ALIGN, (size_t)team * wsize * sizeof(double)), wsize};
    if (!e.work)
        return L1S_ERR_NOMEM;
    pool q;
    size_t workers;
    l1s_status st = pool_init(&q, s, order, chunk, team, pin, order_task, &e, &workers);
    if (st == L1S_OK)
        st = pin ? pool_run_pthreads(&q, workers, side) : pool_run_team(&q, workers, side);
    free(e.work);
    return st;
}

l1s_status l1s_engine_pipeline(const l1s_seq *s, int order, const double *p, double *deriv,
                               int threads, size_t chunk, int pin)
{
    if (threads < 1)
        threads = 1;
    /* The OpenMP team (without pin) needs its threads checked: libgomp
     * aborts when it cannot start one. */
    int team = pin ? threads : l1s_threads_available(threads);
    return l1s_engine_pipeline_team(s, order, p, deriv, team, chunk, pin, NULL);
}
