/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The order step's batched interior (src/kernel.c: raw axes and the local
 * frame fed to the batched solver) against the unbatched per-window kernel
 * l1s_kernel_window with the scalar solver, bit for bit, on every SIMD path:
 * d = 1..9 (9 is beyond the batched frame's limit), axes and frame, open and
 * closed, short and long sequences, data with ties, plateaus, straight runs,
 * corners and extreme scales, and random chunk bounds.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kernel.h"
#include "oracle.h"
#include "window_batch.h"

enum { KIND_WALK, KIND_INTEGER, KIND_RUNS, KIND_PLATEAU, KIND_SCALED, KIND_COUNT };

static void make_points(oracle_rng *g, int kind, size_t n, size_t d, double *p)
{
    double scale = kind == KIND_SCALED ? ldexp(1.0, oracle_rng_int(g, -1000, 1000)) : 1.0;
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < d; c++) {
            double prev = i ? p[(i - 1) * d + c] : 0.0;
            double step;
            switch (kind) {
            case KIND_INTEGER:
                step = (double)oracle_rng_int(g, -1, 1);
                break;
            case KIND_RUNS: /* straight runs of 6 with corners between */
                step = (double)((i / 6) % 3) - 1.0 + (c == 0 ? 1.0 : 0.0);
                break;
            case KIND_PLATEAU:
                step = (oracle_rng_next(g) & 1) ? 0.0 : oracle_rng_gauss(g);
                break;
            default:
                step = oracle_rng_range(g, -0.5, 0.5) * scale;
                break;
            }
            p[i * d + c] = prev + step;
        }
    if (kind == KIND_RUNS || kind == KIND_INTEGER)
        for (size_t c = 0; c < d; c++)
            p[c] += 0.25; /* a first point off the grid */
}

/* The per-window reference for row i. */
static void reference_row(const l1s_seq *s, const double *in, size_t i, double *row, double *work)
{
    size_t n = s->n, d = s->d;
    const double *v5[5];
    double du4[4];
    if (s->closed) {
        size_t q = (i + 2 * n - 2) % n;
        for (int j = 0; j < 5; j++) {
            v5[j] = in + q * d;
            if (j < 4)
                du4[j] = s->du[q];
            q = q + 1 == n ? 0 : q + 1;
        }
        l1s_kernel_window(d, s->frame, du4, v5, row, NULL, work);
        return;
    }
    int slot;
    size_t first = l1s_window_of(i, n, &slot);
    for (int j = 0; j < 5; j++)
        v5[j] = in + (first + (size_t)j) * d;
    if (slot < 0) {
        l1s_kernel_window(d, s->frame, s->du + first, v5, row, NULL, work);
    } else {
        double *ends[4] = {NULL, NULL, NULL, NULL};
        ends[slot] = row;
        l1s_kernel_window(d, s->frame, s->du + first, v5, work + L1S_KERNEL_SCRATCH(d), ends, work);
    }
}

static size_t check_sequence(const l1s_seq *s, const double *in, oracle_rng *g)
{
    size_t n = s->n, d = s->d, bad = 0;
    double *out = malloc(n * d * sizeof *out), *chunked = malloc(n * d * sizeof *chunked);
    double *row = malloc(d * sizeof *row), *work = malloc(L1S_KERNEL_WORK(d) * sizeof *work);
    assert_non_null(out);
    assert_non_null(chunked);
    assert_non_null(row);
    assert_non_null(work);
    l1s_order_step(s, in, out, 0, n, work);
    for (size_t lo = 0; lo < n;) {
        size_t hi = lo + 1 + (size_t)oracle_rng_int(g, 0, 70);
        hi = hi > n ? n : hi;
        l1s_order_step(s, in, chunked, lo, hi, work);
        lo = hi;
    }
    for (size_t i = 0; i < n; i++) {
        reference_row(s, in, i, row, work);
        if (memcmp(row, out + i * d, d * sizeof *row) != 0 ||
            memcmp(row, chunked + i * d, d * sizeof *row) != 0) {
            if (bad < 5)
                print_message("path %s, n %zu, d %zu, %s, %s: row %zu differs (%.17g vs %.17g)\n",
                              l1s_simd_name(l1s_simd_selected()), n, d,
                              s->frame == L1S_FRAME_AXES ? "axes" : "frame",
                              s->closed ? "closed" : "open", i, row[0], out[i * d]);
            bad++;
        }
    }
    free(out);
    free(chunked);
    free(row);
    free(work);
    return bad;
}

static void test_interior_matches_windows(void **state)
{
    (void)state;
    static const size_t sizes[] = {5, 6, 7, 9, 40, 333};
    size_t bad = 0, sequences = 0;
    l1s_simd before = l1s_simd_selected();
    for (int path = 0; path < L1S_SIMD_COUNT; path++) {
        l1s_simd_set((l1s_simd)path);
        oracle_rng g;
        oracle_rng_seed(&g, 0xC0FFEEULL);
        for (size_t d = 1; d <= 9; d++)
            for (int kind = 0; kind < KIND_COUNT; kind++)
                for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++)
                    for (int closed = 0; closed < 2; closed++)
                        for (int frame = 0; frame < 2; frame++) {
                            size_t n = sizes[si];
                            double *p = malloc(n * d * sizeof *p), *du = malloc(n * sizeof *du);
                            assert_non_null(p);
                            assert_non_null(du);
                            make_points(&g, kind, n, d, p);
                            /* Chords, with a zero chord (a repeated point) replaced by
                             * one, or uneven abscissa steps. */
                            size_t steps = closed ? n : n - 1;
                            for (size_t i = 0; i < steps; i++) {
                                double c = l1s_chord(p + i * d, p + ((i + 1) % n) * d, d);
                                du[i] = (frame && c > 0) ? c : oracle_rng_range(&g, 0.5, 1.5);
                            }
                            l1s_seq s = {
                                n, d, du, closed, frame ? L1S_FRAME_LOCAL : L1S_FRAME_AXES, NULL};
                            bad += check_sequence(&s, p, &g);
                            sequences++;
                            free(p);
                            free(du);
                        }
    }
    l1s_simd_set(before);
    print_message("%zu sequences on %d paths\n", sequences / L1S_SIMD_COUNT, L1S_SIMD_COUNT);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_interior_matches_windows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
