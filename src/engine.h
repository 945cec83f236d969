/*
 * Engines: compute D^1..D^K of a prepared sequence. D^0 = p (s->n x s->d);
 * deriv = K blocks of s->n x s->d (block j-1 = D^j). Every engine calls
 * l1s_order_step / l1s_kernel_window and gives the same bits as the serial
 * reference, for any thread count and chunk size.
 */
#ifndef L1S_ENGINE_H
#define L1S_ENGINE_H

#include "kernel.h"

/* The single-threaded reference (fit.c): order by order over all points. */
l1s_status l1s_engine_serial(const l1s_seq *s, int order, const double *p, double *deriv);

/* OpenMP team over chunks (engine_batch.c). threads >= 1, chunk >= 1. */
l1s_status l1s_engine_batch(const l1s_seq *s, int order, const double *p, double *deriv,
                            int threads, size_t chunk);

/* pthread pipeline, one stage per order (pipeline.c). */
l1s_status l1s_engine_pipeline(const l1s_seq *s, int order, const double *p, double *deriv,
                               int threads, size_t chunk, int pin);

/* Defaults, set from the tuning sweeps of the benchmarks (README). */
#define L1S_DEFAULT_CHUNK 4096

#endif
