/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1s_bench: the benchmark program. Own flags (removed before Google
 * Benchmark sees argv):
 *   --l1s_quick            one repetition, shorter sweeps (smoke runs)
 *   --l1s_reps=N           repetitions of the figures the checks use (3)
 *   --l1s_max_threads=N    largest thread count of the sweeps (default: the
 *                          library's default thread count, at least 2)
 *   --l1s_mem=SPEC         measure one fit's peak memory and exit (bench_mem.c)
 *   --l1s_global           also the global L1 (GLPK) baselines of bench_global.c
 *                          (minutes: not part of the default suite)
 * Everything else is Google Benchmark's: --benchmark_filter=REGEX,
 * --benchmark_min_time=S, --benchmark_out=FILE, --benchmark_list_tests, ...
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

static int int_flag(const char *arg, const char *name, int *value)
{
    size_t len = strlen(name);
    if (strncmp(arg, name, len) != 0 || arg[len] != '=')
        return 0;
    char *end;
    long v = strtol(arg + len + 1, &end, 10);
    if (*end != '\0' || v < 1 || v > 4096) {
        fprintf(stderr, "l1s_bench: bad value in %s\n", arg);
        exit(2);
    }
    *value = (int)v;
    return 1;
}

int main(int argc, char **argv)
{
    /* First, before anything allocates: the peak-memory mode. */
    for (int k = 1; k < argc; k++)
        if (strncmp(argv[k], "--l1s_mem=", 10) == 0)
            return bench_memcheck(argv[k] + 10);

    /* The library's default (physical cores or OMP_NUM_THREADS), at least 2
     * so that the 2-thread figures exist everywhere. */
    int def = l1s_default_threads();
    bench_cfg.max_threads = def > 2 ? def : 2;

    int kept = 1, global = 0;
    for (int k = 1; k < argc; k++) {
        const char *a = argv[k];
        if (strcmp(a, "--l1s_quick") == 0)
            bench_cfg.quick = 1;
        else if (strcmp(a, "--l1s_global") == 0)
            global = 1;
        else if (int_flag(a, "--l1s_reps", &bench_cfg.repetitions) ||
                 int_flag(a, "--l1s_max_threads", &bench_cfg.max_threads))
            ;
        else
            argv[kept++] = argv[k];
    }
    argc = kept;
    argv[argc] = NULL;
    if (bench_cfg.quick)
        bench_cfg.repetitions = 1;

    bench_register_window();
    bench_register_fit();
    bench_register_gsl();
    bench_register_eval();
    bench_register_tune();
    bench_register_scaling();
    bench_register_geom();
    bench_register_export();
    if (global)
        bench_register_global();
    return gb_main(argc, argv);
}
