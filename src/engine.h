/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Engines: compute D^1..D^K of a prepared sequence. D^0 = p (s->n x s->d);
 * deriv = K blocks of s->n x s->d (block j-1 = D^j). Every engine calls
 * l1s_order_step / l1s_kernel_window and gives the same bits as the serial
 * reference, for any thread count and chunk size.
 */
#ifndef L1S_ENGINE_H
#define L1S_ENGINE_H

#include "kernel.h"

/* The single-threaded reference (engine_serial.c): order by order. */
l1s_status l1s_engine_serial(const l1s_seq *s, int order, const double *p, double *deriv);

/* OpenMP team over chunks (engine_batch.c). threads >= 1, chunk >= 1. */
l1s_status l1s_engine_batch(const l1s_seq *s, int order, const double *p, double *deriv,
                            int threads, size_t chunk);

/* pipeline over (order, chunk) tasks, one stage per order (pipeline.c):
 * its workers are an OpenMP team, or pthreads of its own with pin. */
l1s_status l1s_engine_pipeline(const l1s_seq *s, int order, const double *p, double *deriv,
                               int threads, size_t chunk, int pin);

/* Work that one thread of an engine's team runs once, while the others
 * start on the windows (the front end's running sum of the chordal steps:
 * the kernel reads only the steps). done is set once fn has run; an engine
 * that fails before running it leaves done 0 (the caller then runs it). */
typedef struct l1s_side_task {
    void (*fn)(void *ctx);
    void *ctx;
    int done;
} l1s_side_task;

/* The engines after the probe: team threads, already checked with
 * l1s_threads_available (the front end probed them for its own scans),
 * and side (or NULL) run on one of them. The same bits as above. */
l1s_status l1s_engine_batch_team(const l1s_seq *s, int order, const double *p, double *deriv,
                                 int team, size_t chunk, l1s_side_task *side);
l1s_status l1s_engine_pipeline_team(const l1s_seq *s, int order, const double *p, double *deriv,
                                    int team, size_t chunk, int pin, l1s_side_task *side);

/* The pipeline's scheduler (pipeline.c): runs fn on every (stage, chunk)
 * task, stage j >= 2 of a chunk only once stage j-1 has finished every row
 * that chunk's windows read (two rows each side, the end windows for the
 * first and last two rows, wrapped if closed). Rows [lo, hi) of stage
 * (1-based) on worker (0-based). A failing task stops the pool: every
 * worker is joined and its status returned. */
typedef l1s_status (*l1s_task_fn)(void *ctx, int stage, size_t lo, size_t hi, int worker);
l1s_status l1s_pipeline_run(const l1s_seq *s, int stages, size_t chunk, int threads, int pin,
                            l1s_task_fn fn, void *ctx);

/* Chunks of rows: chunk c holds rows [c chunk, l1s_chunk_end(n, chunk, c)). */
static inline size_t l1s_chunk_count(size_t n, size_t chunk)
{
    return n / chunk + (n % chunk != 0);
}
static inline size_t l1s_chunk_end(size_t n, size_t chunk, size_t c)
{
    size_t lo = c * chunk;
    return n - lo > chunk ? lo + chunk : n;
}

/* Per-thread kernel scratch: L1S_KERNEL_WORK(d) doubles rounded up to
 * L1S_SCRATCH_ALIGN bytes (two cache lines, the unit of the adjacent-line
 * prefetcher), in an allocation aligned to it, so that no two threads'
 * scratch share a line (at d = 1 they did: 112 bytes each, written per
 * window by both threads). */
#define L1S_SCRATCH_ALIGN 128
static inline size_t l1s_scratch_stride(size_t d)
{
    size_t per = L1S_SCRATCH_ALIGN / sizeof(double);
    return (L1S_KERNEL_WORK(d) + per - 1) / per * per;
}

/* Defaults, set from the tuning sweeps of the benchmarks (README). */
#define L1S_DEFAULT_CHUNK 4096

#endif
