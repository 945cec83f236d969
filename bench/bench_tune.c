/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tuning sweeps, so that a user can pick options.chunk and options.threads
 * for a machine: a parametric fit (d = 3, K = 2, open, n = 1e6) per engine,
 * over chunk sizes 16..65536 windows (x4; quick: x64) on the largest thread
 * count, and over thread counts 1, 2, 4, ... (up to the cores;
 * --l1s_max_threads=N to change) with the default chunk. README.md tells how to re-run them.
 * And the pipeline's question (issue: does it win where the data leave the
 * cache?): n = 1e7, d = 3, K = 1..8, batch against pipeline on the largest
 * thread count ('tune_large/'; the input alone is 240 MB, D^1..D^8 1.9 GB).
 */
#include <stdio.h>

#include "bench.h"

enum { TUNE_N = 1000000, TUNE_LARGE_N = 10000000, MAX_TUNE = 128 };

static fit_case tune_cases[MAX_TUNE];
static size_t ntune;

static void bm_tune(gb_state *st, void *user)
{
    bench_fit_curve_run(st, user, TUNE_N);
}

static void bm_tune_large(gb_state *st, void *user)
{
    bench_fit_curve_run(st, user, TUNE_LARGE_N);
}

static void add_order(const char *name, l1s_engine e, int threads, size_t chunk, int order,
                      void (*fn)(gb_state *, void *))
{
    if (ntune == MAX_TUNE)
        return; /* more thread counts than anyone has cores */
    fit_case *fc = &tune_cases[ntune++];
    *fc = (fit_case){e, threads, order, 0, chunk};
    gb_unit_set(bench_common(gb_register(name, fn, fc), 0), GB_MS);
}

static void add(const char *name, l1s_engine e, int threads, size_t chunk)
{
    add_order(name, e, threads, chunk, 2, bm_tune);
}

void bench_register_tune(void)
{
    const l1s_engine engines[] = {L1S_ENGINE_BATCH, L1S_ENGINE_PIPELINE};
    int threads[32];
    size_t nt = bench_thread_counts(threads, 32);
    char name[128];
    for (size_t e = 0; e < 2; e++) {
        const char *en = bench_engine_name(engines[e]);
        for (size_t chunk = 16; chunk <= 65536; chunk *= bench_cfg.quick ? 64 : 4) {
            snprintf(name, sizeof name, "tune_chunk/d:3/K:2/engine:%s/threads:%d/chunk:%zu/n:%d",
                     en, bench_cfg.max_threads, chunk, TUNE_N);
            add(name, engines[e], bench_cfg.max_threads, chunk);
        }
        for (size_t k = 0; k < nt; k++) {
            snprintf(name, sizeof name, "tune_threads/d:3/K:2/engine:%s/threads:%d/n:%d", en,
                     threads[k], TUNE_N);
            add(name, engines[e], threads[k], 0);
        }
        for (int K = 1; K <= 8; K++) {
            snprintf(name, sizeof name, "tune_large/d:3/K:%d/engine:%s/threads:%d/n:%d", K, en,
                     bench_cfg.max_threads, TUNE_LARGE_N);
            add_order(name, engines[e], bench_cfg.max_threads, 0, K, bm_tune_large);
        }
    }
}
