/*
 * The batch engine: an OpenMP team over chunks of windows, for sequences in
 * memory. Every row is computed by l1s_order_step, whose row i depends only
 * on rows i-2..i+2 of the previous order (and on the end windows for the
 * first and last two rows), so the result is the serial reference's, bit for
 * bit, whatever the team size, chunk size or schedule.
 *
 * Two schedules:
 *  - stage by stage: order j over all chunks, a barrier, then order j+1;
 *  - fused: each chunk computes every order while its data are in cache,
 *    carrying the halo its later orders need (recomputed by the neighbour
 *    chunks too; the halo rows go to per-thread buffers, only the chunk's
 *    own rows are written to the shared output).
 * L1S_BATCH_FUSED selects the default; see the README's measurements.
 */
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"

#ifndef L1S_BATCH_FUSED
#define L1S_BATCH_FUSED 0
#endif

#if defined(__SANITIZE_THREAD__)
#define L1S_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define L1S_TSAN 1
#endif
#endif

#ifdef L1S_TSAN
#include <stdatomic.h>
/* libgomp is not instrumented, so TSan cannot see its barriers. These
 * atomics restate each barrier (release before, acquire after) so that the
 * TSan build still checks every access of the engine itself. */
static atomic_uint gomp_sync;
static void sync_release(void) { atomic_fetch_add_explicit(&gomp_sync, 1, memory_order_release); }
static void sync_acquire(void) { (void)atomic_load_explicit(&gomp_sync, memory_order_acquire); }
#else
#define sync_release() ((void)0)
#define sync_acquire() ((void)0)
#endif

typedef struct range {
    size_t lo, hi;
} range;

static size_t chunk_count(size_t n, size_t chunk) { return n / chunk + (n % chunk != 0); }

static range chunk_rows(size_t n, size_t chunk, size_t c)
{
    size_t lo = c * chunk;
    return (range){lo, n - lo > chunk ? lo + chunk : n};
}

static l1s_status stage_by_stage(const l1s_seq *s, int order, const double *p, double *deriv,
                                 int team, size_t chunk, double *work, size_t wsize)
{
    size_t n = s->n, block = n * s->d, nc = chunk_count(n, chunk);
    sync_release();
#pragma omp parallel num_threads(team) if (team > 1)
    {
        sync_acquire();
        double *w = work + (size_t)omp_get_thread_num() * wsize;
        for (int j = 1; j <= order; j++) {
            const double *in = j == 1 ? p : deriv + (size_t)(j - 2) * block;
            double *out = deriv + (size_t)(j - 1) * block;
            /* Dynamic: window costs vary (the bracketed Newton case). */
#pragma omp for schedule(dynamic) nowait
            for (size_t c = 0; c < nc; c++) {
                range r = chunk_rows(n, chunk, c);
                l1s_order_step(s, in, out, r.lo, r.hi, w);
            }
            /* Order j + 1 reads rows of order j from every chunk. */
            sync_release();
#pragma omp barrier
            sync_acquire();
        }
    }
    sync_acquire();
    return L1S_OK;
}

/* Rows of the previous order that rows [lo, hi) of an open sequence of
 * n >= 5 knots read: two on each side, and the whole end window for the
 * first and last two rows. */
static range needs(range r, size_t n)
{
    range q = {r.lo >= 2 ? r.lo - 2 : 0, n - r.hi >= 2 ? r.hi + 2 : n};
    if (r.lo < 2 && q.hi < 5)
        q.hi = 5;
    if (r.hi > n - 2 && q.lo > n - 5)
        q.lo = n - 5;
    return q;
}

/* Rows per fused buffer: the largest needs() range of a chunk's halo. */
static size_t fused_rows(size_t chunk, int order)
{
    return chunk + 4 * (size_t)order + 8;
}

/*
 * One chunk [a, b), every order. need[j] (rows of D^j the chunk needs) is
 * needs() iterated down from need[K] = [a, b). D^j is computed on need[j]
 * as rows of the sub-sequence need[j-1] (a window of the sequence: same
 * parameters, same values), whose interior rows are the sequence's own and
 * whose ends coincide with the sequence's ends wherever they are used (see
 * needs()). buf[j % 2] holds D^j from row need[j-1].lo on.
 */
static void fused_chunk(const l1s_seq *s, int order, const double *p, double *deriv, range rows,
                        double *buf[2], double *w)
{
    size_t n = s->n, d = s->d, block = n * d;
    range need[L1S_MAX_ORDER + 1];
    need[order] = rows;
    for (int j = order; j >= 1; j--)
        need[j - 1] = needs(need[j], n);
    const double *in = p + need[0].lo * d; /* D^{j-1} from row need[j-1].lo */
    for (int j = 1; j <= order; j++) {
        range sub = need[j - 1];
        l1s_seq view = {sub.hi - sub.lo, d, s->u + sub.lo, 0, 0, s->frame};
        if (j == order) {
            l1s_order_step(&view, in, deriv + (size_t)(j - 1) * block + sub.lo * d,
                           rows.lo - sub.lo, rows.hi - sub.lo, w);
            break;
        }
        double *out = buf[j % 2];
        l1s_order_step(&view, in, out, need[j].lo - sub.lo, need[j].hi - sub.lo, w);
        /* The chunk's own rows of D^j are final output. */
        memcpy(deriv + (size_t)(j - 1) * block + rows.lo * d, out + (rows.lo - sub.lo) * d,
               (rows.hi - rows.lo) * d * sizeof(double));
        in = out + (need[j].lo - sub.lo) * d;
    }
}

static l1s_status fused(const l1s_seq *s, int order, const double *p, double *deriv, int team,
                        size_t chunk, double *work, size_t wsize)
{
    size_t n = s->n, nc = chunk_count(n, chunk);
    sync_release();
#pragma omp parallel num_threads(team) if (team > 1)
    {
        sync_acquire();
        double *w = work + (size_t)omp_get_thread_num() * wsize;
        double *buf[2] = {w + L1S_KERNEL_WORK(s->d), w + L1S_KERNEL_WORK(s->d) +
                                                         fused_rows(chunk, order) * s->d};
#pragma omp for schedule(dynamic)
        for (size_t c = 0; c < nc; c++)
            fused_chunk(s, order, p, deriv, chunk_rows(n, chunk, c), buf, w);
        sync_release();
    }
    sync_acquire();
    return L1S_OK;
}

l1s_status l1s_engine_batch(const l1s_seq *s, int order, const double *p, double *deriv,
                            int threads, size_t chunk)
{
    if (!s || !p || !deriv)
        return L1S_ERR_NULL;
    if (order < 1 || order > L1S_MAX_ORDER)
        return L1S_ERR_ORDER;
    size_t n = s->n, d = s->d;
    if (chunk < 1)
        chunk = 1;
    if (chunk > n)
        chunk = n;
    size_t nc = chunk_count(n, chunk);
    int team = threads < 1 ? 1 : threads;
    if ((size_t)team > nc)
        team = (int)nc;
    /* Fused needs an open sequence with full windows; closed and short
     * sequences are cheap enough stage by stage. */
    int fuse = L1S_BATCH_FUSED && !s->closed && n >= 5;
    size_t wsize = L1S_KERNEL_WORK(d);
    if (fuse) {
        size_t rows = fused_rows(chunk, order);
        if (d > (SIZE_MAX / sizeof(double) - wsize) / 2 / rows)
            return L1S_ERR_OVERFLOW;
        wsize += 2 * rows * d;
    }
    if (wsize > SIZE_MAX / sizeof(double) / (size_t)team)
        return L1S_ERR_OVERFLOW;
    double *work = malloc((size_t)team * wsize * sizeof(double));
    if (!work)
        return L1S_ERR_NOMEM;
    l1s_status st = fuse ? fused(s, order, p, deriv, team, chunk, work, wsize)
                         : stage_by_stage(s, order, p, deriv, team, chunk, work, wsize);
    free(work);
    return st;
}
