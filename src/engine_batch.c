/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The batch engine: an OpenMP team over chunks of windows, for sequences in
 * memory. Every row is computed by l1s_order_step, whose row i depends only
 * on rows i-2..i+2 of the previous order (and on the end windows for the
 * first and last two rows), so the result is the serial reference's, bit for
 * bit, whatever the team size, chunk size or schedule.
 *
 * Stage by stage: order j over all chunks, a barrier, then order j+1. A
 * fused schedule (each chunk computing every order with its 2K halo while
 * in cache, halo rows recomputed into per-thread buffers) was measured
 * against it and lost by 0-2 % (n = 1e6, d = 3, K = 2 and 4; n = 2e6, d = 1,
 * axes; 1 and 2 threads): the kernel is compute-bound (50-250 ns per window
 * against a few ns to stream a window's row in and out), so fusion only adds
 * the halo work. Hence the simpler schedule.
 */
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>

#include "engine.h"
#include "threads.h"

static l1s_status stage_by_stage(const l1s_seq *s, int order, const double *p, double *deriv,
                                 int team, size_t chunk, double *work, size_t wsize,
                                 l1s_side_task *side)
{
    size_t n = s->n, block = n * s->d, nc = l1s_chunk_count(n, chunk);
    l1s_gomp_sync_release();
#pragma omp parallel num_threads(team) if (team > 1)
    {
        l1s_gomp_sync_acquire();
        double *w = work + (size_t)omp_get_thread_num() * wsize;
        /* The side task on one thread; the others take chunks meanwhile
         * (dynamic schedule: its thread joins in when done). */
        if (side) {
#pragma omp single nowait
            {
                side->fn(side->ctx);
                side->done = 1;
            }
        }
        for (int j = 1; j <= order; j++) {
            const double *in = j == 1 ? p : deriv + (size_t)(j - 2) * block;
            double *out = deriv + (size_t)(j - 1) * block;
            /* Dynamic: a window costs more or less with its data (the
             * length of the piece walk). */
#pragma omp for schedule(dynamic) nowait
            for (size_t c = 0; c < nc; c++) {
                l1s_order_step(s, in, out, c * chunk, l1s_chunk_end(n, chunk, c), w);
            }
            /* Order j + 1 reads rows of order j from every chunk. */
            l1s_gomp_sync_release();
#pragma omp barrier
            l1s_gomp_sync_acquire();
        }
    }
    l1s_gomp_sync_acquire();
    return L1S_OK;
}

static l1s_status batch_checks(const l1s_seq *s, int order, const double *p, double *deriv)
{
    if (!s || !p || !deriv)
        return L1S_ERR_NULL;
    if (order < 1 || order > L1S_MAX_ORDER)
        return L1S_ERR_ORDER;
    if (s->n < 2)
        return L1S_ERR_TOO_FEW;
    return L1S_OK;
}

/* The team size for n rows in chunks of chunk (both clamped as run). */
static int batch_team(size_t n, size_t *chunk, int threads)
{
    if (*chunk < 1)
        *chunk = 1;
    if (*chunk > n)
        *chunk = n;
    size_t nc = l1s_chunk_count(n, *chunk);
    int team = threads < 1 ? 1 : threads;
    team = (size_t)team > nc ? (int)nc : team;
    return team < 1 ? 1 : team; /* nc >= 1 (n >= 2), for the analyzer */
}

l1s_status l1s_engine_batch_team(const l1s_seq *s, int order, const double *p, double *deriv,
                                 int team, size_t chunk, l1s_side_task *side)
{
    l1s_status st = batch_checks(s, order, p, deriv);
    if (st != L1S_OK)
        return st;
    team = batch_team(s->n, &chunk, team); /* at most the probed team */
    size_t wsize = l1s_scratch_stride(s->d);
    if (wsize > SIZE_MAX / sizeof(double) / (size_t)team)
        return L1S_ERR_OVERFLOW;
    double *work = aligned_alloc(L1S_SCRATCH_ALIGN, (size_t)team * wsize * sizeof(double));
    if (!work)
        return L1S_ERR_NOMEM;
    st = stage_by_stage(s, order, p, deriv, team, chunk, work, wsize, side);
    free(work);
    return st;
}

l1s_status l1s_engine_batch(const l1s_seq *s, int order, const double *p, double *deriv,
                            int threads, size_t chunk)
{
    l1s_status st = batch_checks(s, order, p, deriv);
    if (st != L1S_OK)
        return st;
    /* libgomp aborts when it cannot start a thread: run with the threads
     * that can start (the same bits with any team size). */
    int team = l1s_threads_available(batch_team(s->n, &chunk, threads));
    return l1s_engine_batch_team(s, order, p, deriv, team, chunk, NULL);
}
