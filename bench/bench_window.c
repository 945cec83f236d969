/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The five-point window solver alone (src/window.h): nanoseconds per window
 * on random windows and on the degenerate mixes where the tie-break and the
 * exact constants decide (docs/method.md, sections 3 and 4). And one order
 * step of the per-window kernel (src/kernel.h) over a whole sequence, single
 * thread, without the fit's front end: where a fit's time goes.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "kernel.h"
#include "window.h"
#include "window_batch.h"

enum { WINDOWS = 4096, FRESH = 1 << 20 };

typedef enum mix {
    MIX_RANDOM, /* gaps uniform in [0.5, 1.5], values Gaussian */
    MIX_WALK,   /* gaps uniform in [0.5, 1.5], steps uniform in [-0.5, 0.5] */
    MIX_FLAT,   /* plateau in the middle (h2 = h3), Lemma 2 a-d shapes */
    MIX_TIES,   /* integer data on unit gaps: slopes in {-1, 0, 1} */
    MIX_STEPS,  /* Heaviside steps and spikes of random height */
    MIX_COUNT
} mix;

static const char *const mix_names[MIX_COUNT] = {"random", "walk", "flat", "ties", "steps"};

/* Box-Muller, one value per call (speed is irrelevant here). */
static double gaussian(uint64_t *s)
{
    double a = bench_uniform(s), b = bench_uniform(s);
    return sqrt(-2.0 * log(1.0 - a)) * cos(6.283185307179586 * b);
}

static void make_windows(mix m, double *h)
{
    uint64_t s = 0xd1ce0000u + (uint64_t)m;
    for (size_t w = 0; w < WINDOWS; w++) {
        double *hw = h + 4 * w;
        switch (m) {
        case MIX_RANDOM:
        case MIX_WALK: {
            double z[5], u[5];
            u[0] = 0.0;
            z[0] = m == MIX_RANDOM ? gaussian(&s) : 0.0;
            for (int i = 1; i < 5; i++) {
                u[i] = u[i - 1] + 0.5 + bench_uniform(&s);
                z[i] = m == MIX_RANDOM ? gaussian(&s) : z[i - 1] + bench_uniform(&s) - 0.5;
            }
            for (int i = 0; i < 4; i++)
                hw[i] = (z[i + 1] - z[i]) / (u[i + 1] - u[i]);
            break;
        }
        case MIX_FLAT: {
            double c = bench_uniform(&s) < 0.5 ? 0.0 : gaussian(&s);
            double a = gaussian(&s);
            int shape = (int)(bench_rand(&s) % 4);
            hw[1] = hw[2] = c;
            /* (0,0,0,a), (a,0,0,-a), (a,0,0,a), and random outer slopes. */
            hw[0] = shape == 0 ? c : c + a;
            hw[3] = shape == 1 ? c - a : shape == 3 ? c + gaussian(&s) : c + a;
            break;
        }
        case MIX_TIES:
            for (int i = 0; i < 4; i++)
                hw[i] = (double)((int)(bench_rand(&s) % 3) - 1);
            break;
        case MIX_STEPS: {
            double a = (bench_uniform(&s) < 0.5 ? -1.0 : 1.0) * (0.1 + 10.0 * bench_uniform(&s));
            int at = (int)(bench_rand(&s) % 5);
            for (int i = 0; i < 4; i++)
                hw[i] = 0.0;
            if (at < 4)
                hw[at] = a; /* a step on interval `at` */
            else {
                hw[1] = a; /* a spike at the middle point */
                hw[2] = -a;
            }
            break;
        }
        case MIX_COUNT:
            break;
        }
    }
}

static void bm_b3(gb_state *st, void *user)
{
    double *h = malloc(WINDOWS * 4 * sizeof *h);
    if (!h) {
        gb_skip_with_error(st, "out of memory");
        return;
    }
    make_windows((mix)(intptr_t)user, h);
    while (gb_keep_running(st)) {
        double acc = 0.0;
        for (size_t w = 0; w < WINDOWS; w++) {
            const double *hw = h + 4 * w;
            acc += l1s_window_b3(hw[0], hw[1], hw[2], hw[3]);
        }
        gb_do_not_optimize(&acc);
    }
    gb_set_items_processed(st, gb_iterations(st) * WINDOWS);
    gb_counter(st, "s_per_window", (double)(gb_iterations(st) * WINDOWS), GB_COUNTER_INV_RATE);
    free(h);
}

static void bm_window5(gb_state *st, void *user)
{
    double *h = malloc(WINDOWS * 4 * sizeof *h);
    if (!h) {
        gb_skip_with_error(st, "out of memory");
        return;
    }
    make_windows((mix)(intptr_t)user, h);
    while (gb_keep_running(st)) {
        double acc = 0.0, b[5];
        for (size_t w = 0; w < WINDOWS; w++) {
            l1s_window5(h + 4 * w, b);
            acc += b[0] + b[1] + b[2] + b[3] + b[4];
        }
        gb_do_not_optimize(&acc);
    }
    gb_set_items_processed(st, gb_iterations(st) * WINDOWS);
    gb_counter(st, "s_per_window", (double)(gb_iterations(st) * WINDOWS), GB_COUNTER_INV_RATE);
    free(h);
}

/* Fresh windows (FRESH of them, 32 MiB, so neither the caches nor the branch
 * predictor learn them): the scalar solver against the batch on one path.
 * user: path * MIX_COUNT + mix. */
static void bm_b3_fresh(gb_state *st, void *user)
{
    int code = (int)(intptr_t)user;
    l1s_simd path = (l1s_simd)(code / MIX_COUNT);
    mix m = (mix)(code % MIX_COUNT);
    double *h = malloc(WINDOWS * 4 * sizeof *h), *g = malloc(5 * (size_t)FRESH * sizeof *g);
    if (!h || !g) {
        free(h);
        free(g);
        gb_skip_with_error(st, "out of memory");
        return;
    }
    double *h1 = g, *h2 = g + FRESH, *h3 = g + 2 * FRESH, *h4 = g + 3 * FRESH, *out = g + 4 * FRESH;
    uint64_t seed = 0x5eedu;
    for (size_t w = 0; w < FRESH; w += WINDOWS) {
        make_windows(m, h);
        for (size_t k = 0; k < WINDOWS; k++) {
            /* Shuffle the 4096 windows' order per block: no replayed sequence. */
            size_t j = bench_rand(&seed) % WINDOWS;
            h1[w + k] = h[4 * j];
            h2[w + k] = h[4 * j + 1];
            h3[w + k] = h[4 * j + 2];
            h4[w + k] = h[4 * j + 3];
        }
    }
    while (gb_keep_running(st)) {
        l1s_window_b3_batch_on(path, FRESH, h1, h2, h3, h4, out);
        gb_do_not_optimize(out);
    }
    gb_set_items_processed(st, gb_iterations(st) * FRESH);
    gb_counter(st, "s_per_window", (double)(gb_iterations(st) * FRESH), GB_COUNTER_INV_RATE);
    free(h);
    free(g);
}

/* user: 1 = functional (d = 1, raw axes), 3 = R^3 curve (local frame). */
static void bm_order_step(gb_state *st, void *user)
{
    const size_t d = (size_t)(intptr_t)user, n = 1000000;
    const double *x = bench_abscissae(n);
    const double *v = d == 1 ? bench_values(n) : bench_points3(n);
    double *u = malloc(n * sizeof *u), *out = malloc(n * d * sizeof *out);
    double work[L1S_KERNEL_WORK(3)];
    if (!x || !v || !u || !out) {
        free(u);
        free(out);
        gb_skip_with_error(st, "out of memory");
        return;
    }
    /* Steps: of the abscissae (functional), chords (curve). */
    for (size_t i = 0; i + 1 < n; i++)
        u[i] = d == 1 ? x[i + 1] - x[i] : l1s_chord(v + 3 * i, v + 3 * (i + 1), 3);
    l1s_seq s = {n, d, u, 0, d == 1 ? L1S_FRAME_AXES : L1S_FRAME_LOCAL, NULL};
    l1s_order_step(&s, v, out, 0, n, work);
    while (gb_keep_running(st)) {
        l1s_order_step(&s, v, out, 0, n, work);
        gb_do_not_optimize(out);
    }
    gb_set_items_processed(st, gb_iterations(st) * (int64_t)n);
    gb_counter(st, "s_per_point", (double)(gb_iterations(st) * (int64_t)n), GB_COUNTER_INV_RATE);
    free(u);
    free(out);
}

void bench_register_window(void)
{
    char name[64];
    for (int m = 0; m < MIX_COUNT; m++) {
        snprintf(name, sizeof name, "window_b3/mix:%s", mix_names[m]);
        bench_common(gb_register(name, bm_b3, (void *)(intptr_t)m), 0);
        snprintf(name, sizeof name, "window5/mix:%s", mix_names[m]);
        bench_common(gb_register(name, bm_window5, (void *)(intptr_t)m), 0);
        for (int p = 0; p < L1S_SIMD_COUNT; p++) {
            if (l1s_simd_resolve((l1s_simd)p) != (l1s_simd)p)
                continue; /* not on this CPU */
            snprintf(name, sizeof name, "window_b3_fresh/path:%s/mix:%s",
                     l1s_simd_name((l1s_simd)p), mix_names[m]);
            bench_common(gb_register(name, bm_b3_fresh, (void *)(intptr_t)(p * MIX_COUNT + m)), 1);
        }
    }
    gb_unit_set(bench_common(gb_register("order_step/functional/d:1/n:1000000", bm_order_step,
                                         (void *)(intptr_t)1),
                             0),
                GB_MS);
    gb_unit_set(bench_common(gb_register("order_step/curve_local/d:3/n:1000000", bm_order_step,
                                         (void *)(intptr_t)3),
                             0),
                GB_MS);
}
