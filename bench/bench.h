/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Shared pieces of the benchmark program: run settings, deterministic data
 * sets (cached, so that every benchmark of one size times the same points,
 * GSL's baselines included), and the registration functions of each
 * bench_*.c file.
 *
 * Names: every benchmark is named family/key:value/... so that
 * bench/bench_summary.py can pair each figure with its baseline; Google
 * Benchmark appends the arguments ("/n:1000000") and "/real_time".
 */
#ifndef L1S_BENCH_H
#define L1S_BENCH_H

#include <stddef.h>
#include <stdint.h>

#include "gbench_c.h"
#include "l1spline/l1spline.h"

/* Settings from main's own flags (read before registration). */
typedef struct bench_config {
    int quick;       /* --l1s_quick: one repetition, short sweeps */
    int repetitions; /* repetitions of the benchmarks the checks use */
    int max_threads; /* largest thread count of the sweeps */
} bench_config;
extern bench_config bench_cfg;

/* Thread counts of the sweeps: 1, 2, 4, ... and max_threads. Returns the
 * count written to out (at most cap). */
size_t bench_thread_counts(int *out, size_t cap);

/* Applies the common options: real time (fits run on worker threads, and
 * the GSL baselines must be timed the same way), repetitions with the
 * min/median aggregates when `checked` (figures that a check uses). */
gb_bench *bench_common(gb_bench *b, int checked);

/* Deterministic data, cached by (kind, n); valid until the next call with
 * another size (a few sets are kept). NULL on allocation failure. */
const double *bench_abscissae(size_t n); /* x: gaps uniform in [0.5, 1.5] */
const double *bench_values(size_t n);    /* y: random walk, steps in [-0.5, 0.5] */
const double *bench_points3(size_t n);   /* n x 3 random walk, steps in [-0.5, 0.5]^3 */

/* The splitmix64 generator and a uniform double in [0, 1). */
uint64_t bench_rand(uint64_t *state);
double bench_uniform(uint64_t *state);

/* Engine names for benchmark names. */
const char *bench_engine_name(l1s_engine e);

/* One fit configuration (a benchmark's user pointer). */
typedef struct fit_case {
    l1s_engine engine;
    int threads;
    int order;
    int closed;
    size_t chunk; /* 0: the library's default */
} fit_case;

/* The body of a parametric fit benchmark on bench_points3(n), d = 3,
 * chordal parameters (bench_fit.c; the tuning sweeps use it too). */
void bench_fit_curve_run(gb_state *st, const fit_case *fc, size_t n);

/* Evaluation parameters: count values in [lo, hi], an even grid (sorted)
 * or uniform random (seeded), shared by l1s_curve_eval and GSL's eval. */
enum { EVAL_KNOTS = 100000, EVAL_COUNT = 1000000 };
void bench_eval_params(int sorted, double lo, double hi, size_t count, double *t);

/* Registration, one per file. */
void bench_register_window(void);
void bench_register_fit(void);
void bench_register_eval(void);
void bench_register_tune(void);
void bench_register_geom(void);   /* bench_geom.c */
void bench_register_export(void); /* bench_export.c */
void bench_register_gsl(void);
void bench_register_scaling(void); /* bench_scaling.c */
void bench_register_global(void);  /* bench_global.c, with --l1s_global */

/* --l1s_mem=...: the peak-memory measurement (bench_mem.c); returns the
 * process exit code. */
int bench_memcheck(const char *spec);

#endif
