/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The batched local frame (window_batch.h, l1s_frame5_batch) against the
 * kernel's per-window frame (kernel.h, l1s_frame5_window), bit for bit, on
 * every SIMD path that has one (portable, avx2, avx512): nb, the frame
 * vectors E and the slopes hs of every window, d = 2..8, on adversarial data
 * (near-collinear windows to both sides of the 1e-12 residual test, rank 1
 * and rank 2 point sets in R^d, features near the 2^-42 noise floor, scales
 * across the 2^+-500 rescaling bounds, integer grids with repeated points,
 * subnormals, infinities and NaN), batches of 1..70 windows (partial groups
 * and several chunks) with padded strides. Which windows the batch leaves to
 * the per-window code (nb = -1) is checked against the rule, computed here:
 * exactly the non-finite windows and those whose frame vectors the scalar
 * code rescales. The per-window frame itself is checked against long
 * double: orthonormal, and its slopes the projections of the chords.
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

enum {
    KIND_WALK,      /* random walk */
    KIND_COLLINEAR, /* a line, with offsets of 2^-20 .. 2^-60 of the step */
    KIND_RANK1,     /* exactly on a line through the origin (integer steps) */
    KIND_RANK2,     /* on a plane through two random directions */
    KIND_NOISE,     /* a line plus features near the 2^-42 noise floor */
    KIND_SCALED,    /* a walk times 2^s, s across the 2^+-500 bounds */
    KIND_MIXED,     /* coordinates of very different magnitudes, subnormals */
    KIND_GRID,      /* integer steps of -1, 0, 1: repeated points, ties */
    KIND_SPECIAL,   /* a walk with NaN, infinities and 1e308 here and there */
    KIND_ZIGZAG,    /* +-A, A near 2^498: |w| up to 4 max |v|, across 2^500 */
    KIND_COUNT
};

static const char *const kind_names[KIND_COUNT] = {
    "walk", "collinear", "rank1", "rank2", "noise", "scaled", "mixed", "grid", "special", "zigzag"};

static void make_points(oracle_rng *g, int kind, size_t n, size_t d, double *p)
{
    double dir[L1S_FRAME_BATCH_DMAX], dir2[L1S_FRAME_BATCH_DMAX];
    for (size_t c = 0; c < d; c++) {
        dir[c] = oracle_rng_gauss(g);
        dir2[c] = oracle_rng_gauss(g);
    }
    int s = oracle_rng_int(g, -620, 620);
    for (size_t i = 0; i < n; i++) {
        double a = oracle_rng_gauss(g), b = oracle_rng_gauss(g);
        double t = (double)oracle_rng_int(g, -3, 3);
        for (size_t c = 0; c < d; c++) {
            double prev = i ? p[(i - 1) * d + c] : 0.0, v;
            switch (kind) {
            case KIND_COLLINEAR:
                v = prev + dir[c] * (1.0 + 0.25 * t) +
                    ldexp(oracle_rng_gauss(g), -oracle_rng_int(g, 20, 60));
                break;
            case KIND_RANK1:
                v = dir[c] * (double)i * (1.0 + (double)(i % 3));
                break;
            case KIND_RANK2:
                v = prev + a * dir[c] + b * dir2[c];
                break;
            case KIND_NOISE:
                v = dir[c] * (double)i + ldexp(oracle_rng_gauss(g), -oracle_rng_int(g, 38, 46));
                break;
            case KIND_SCALED:
                v = prev + ldexp(oracle_rng_range(g, -0.5, 0.5), s + oracle_rng_int(g, -3, 3));
                break;
            case KIND_MIXED:
                v = c == 0 ? prev + oracle_rng_gauss(g)
                           : ldexp(oracle_rng_gauss(g), -oracle_rng_int(g, 0, 1070));
                break;
            case KIND_GRID:
                v = prev + (double)oracle_rng_int(g, -1, 1);
                break;
            case KIND_SPECIAL: {
                int r = oracle_rng_int(g, 0, 199);
                v = r == 0   ? NAN
                    : r == 1 ? INFINITY
                    : r == 2 ? -INFINITY
                    : r == 3 ? 1e308
                    : r == 4 ? -1e308
                             : (isfinite(prev) && fabs(prev) < 1e300 ? prev : 0.0) +
                                   oracle_rng_range(g, -0.5, 0.5);
                break;
            }
            case KIND_ZIGZAG:
                v = ldexp(((i + c) % 2 ? 1.0 : -1.0) * oracle_rng_range(g, 1.0, 2.0),
                          497 + oracle_rng_int(g, 0, 2));
                break;
            default:
                v = prev + oracle_rng_range(g, -0.5, 0.5);
                break;
            }
            p[i * d + c] = v;
        }
    }
}

/* Whether the per-window code must take the window (the batch's contract):
 * a non-finite value, or frame vectors it rescales (largest |coordinate|
 * nonzero and outside [2^-500, 2^500]); the vectors as docs/method.md
 * section 6 defines them. */
static int needs_window_code(size_t d, const double *const v[5])
{
    double wmax = 0.0;
    for (size_t c = 0; c < d; c++) {
        for (int j = 0; j < 5; j++)
            if (!isfinite(v[j][c]))
                return 1;
        double w[4] = {v[3][c] - v[1][c], (v[3][c] - v[2][c]) + (v[1][c] - v[2][c]),
                       v[4][c] - v[0][c], (v[4][c] - v[2][c]) + (v[0][c] - v[2][c])};
        for (int k = 0; k < 4; k++)
            wmax = fabs(w[k]) > wmax ? fabs(w[k]) : wmax;
    }
    return wmax > 0.0 && !(wmax <= 0x1p+500 && wmax >= 0x1p-500);
}

/* The per-window frame against long double: E orthonormal, hs the
 * projections of the chords divided by the steps. Returns 1 if it holds. */
static int frame_is_sound(size_t d, const double du[4], const double *const v[5], int nb,
                          const double *E, const double *hs)
{
    for (int f = 0; f < nb; f++)
        for (int h = 0; h <= f; h++) {
            long double s = 0.0L;
            for (size_t c = 0; c < d; c++)
                s += (long double)E[(size_t)f * d + c] * (long double)E[(size_t)h * d + c];
            if (fabsl(s - (f == h ? 1.0L : 0.0L)) > 1e-13L)
                return 0;
        }
    for (int f = 0; f < nb; f++)
        for (int j = 0; j < 4; j++) {
            long double s = 0.0L, len = 0.0L;
            for (size_t c = 0; c < d; c++) {
                long double t = (long double)v[j + 1][c] - (long double)v[j][c];
                s += t * (long double)E[(size_t)f * d + c];
                len += t * t;
            }
            long double want = s / (long double)du[j],
                        tol = 1e-12L * sqrtl(len) / (long double)du[j];
            if (fabsl((long double)hs[4 * f + j] - want) > tol)
                return 0;
        }
    return 1;
}

typedef struct counts {
    size_t windows, bad, fallback, unsound, by_nb[5];
} counts;

/* n points of kind `kind` in R^d through the batch on the selected path,
 * in batches of random sizes, every window compared with the per-window
 * code. */
static void check_points(oracle_rng *g, int kind, size_t n, size_t d, counts *ct)
{
    enum { MAXB = 70, PAD = 3 };
    double *p = malloc(n * d * sizeof *p), *du = malloc(n * sizeof *du);
    double *X = malloc(d * (MAXB + 4 + PAD) * sizeof *X);
    double *E = malloc(4 * d * (MAXB + PAD) * sizeof *E),
           *hs = malloc(16 * (MAXB + PAD) * sizeof *hs);
    double *work = malloc(9 * d * sizeof *work), Ew[4 * L1S_FRAME_BATCH_DMAX], hw[16];
    int nb[MAXB];
    assert_non_null(p);
    assert_non_null(du);
    assert_non_null(X);
    assert_non_null(E);
    assert_non_null(hs);
    assert_non_null(work);
    make_points(g, kind, n, d, p);
    for (size_t i = 0; i + 1 < n; i++) {
        double c = l1s_chord(p + i * d, p + (i + 1) * d, d);
        /* Chords where they are usable steps, else a random step. */
        du[i] = isfinite(c) && c > 0.0 ? c : oracle_rng_range(g, 0.5, 1.5);
    }
    for (size_t i0 = 0; i0 + 5 <= n;) {
        size_t nw = (size_t)oracle_rng_int(g, 1, MAXB);
        nw = nw > n - 4 - i0 ? n - 4 - i0 : nw;
        size_t ld = nw + 4 + (size_t)oracle_rng_int(g, 0, PAD);
        size_t stride = nw + (size_t)oracle_rng_int(g, 0, PAD);
        for (size_t r = 0; r < nw + 4; r++)
            for (size_t c = 0; c < d; c++)
                X[c * ld + r] = p[(i0 + r) * d + c];
        memset(E, 0x5a, 4 * d * (MAXB + PAD) * sizeof *E);
        memset(hs, 0x5a, 16 * (MAXB + PAD) * sizeof *hs);
        assert_int_equal(l1s_frame5_batch(nw, d, X, ld, du + i0, E, hs, stride, nb), 1);
        for (size_t w = 0; w < nw; w++) {
            const double *v[5];
            for (int j = 0; j < 5; j++)
                v[j] = p + (i0 + w + (size_t)j) * d;
            const double *duw = du + i0 + w;
            int ref = l1s_frame5_window(d, duw, v, Ew, hw, work);
            int fallback = needs_window_code(d, v), wrong = 0;
            ct->windows++;
            if (fallback) {
                ct->fallback++;
                wrong = nb[w] != -1;
            } else if (nb[w] != ref) {
                wrong = 1;
            } else {
                ct->by_nb[ref]++;
                for (int f = 0; f < ref; f++) {
                    for (size_t c = 0; c < d; c++)
                        if (memcmp(&E[((size_t)f * d + c) * stride + w], &Ew[(size_t)f * d + c],
                                   sizeof(double)) != 0)
                            wrong = 1;
                    for (size_t j = 0; j < 4; j++)
                        if (memcmp(&hs[((size_t)f * 4 + j) * stride + w], &hw[4 * f + (int)j],
                                   sizeof(double)) != 0)
                            wrong = 1;
                }
                for (size_t f = (size_t)ref; f < (d < 4 ? d : 4); f++)
                    for (size_t j = 0; j < 4; j++)
                        if (hs[(f * 4 + j) * stride + w] != 0.0)
                            wrong = 1;
                if (!frame_is_sound(d, duw, v, ref, Ew, hw))
                    ct->unsound++;
            }
            if (wrong) {
                if (ct->bad < 5)
                    print_message("path %s, d %zu, %s, window %zu: nb %d, per-window %d%s\n",
                                  l1s_simd_name(l1s_simd_selected()), d, kind_names[kind], i0 + w,
                                  nb[w], ref, fallback ? " (needs the window code)" : "");
                ct->bad++;
            }
        }
        i0 += nw;
    }
    free(p);
    free(du);
    free(X);
    free(E);
    free(hs);
    free(work);
}

static void test_batch_matches_window_frame(void **state)
{
    (void)state;
    static const l1s_simd paths[] = {L1S_SIMD_PORTABLE, L1S_SIMD_AVX2, L1S_SIMD_AVX512};
    l1s_simd before = l1s_simd_selected();
    counts ct = {0};
    int tested = 0;
    for (size_t pi = 0; pi < sizeof paths / sizeof paths[0]; pi++) {
        if (l1s_simd_resolve(paths[pi]) != paths[pi])
            continue; /* not on this CPU: it would run another path */
        l1s_simd_set(paths[pi]);
        tested++;
        oracle_rng g;
        oracle_rng_seed(&g, 0xF4A3E5ULL);
        for (size_t d = 2; d <= L1S_FRAME_BATCH_DMAX; d++)
            for (int kind = 0; kind < KIND_COUNT; kind++)
                for (int rep = 0; rep < 6; rep++)
                    check_points(&g, kind, 5 + (size_t)oracle_rng_int(&g, 0, 300), d, &ct);
    }
    l1s_simd_set(before);
    print_message("%d paths, %zu windows: nb 0/1/2/3/4 %zu/%zu/%zu/%zu/%zu, %zu for the window "
                  "code, %zu differ, %zu unsound\n",
                  tested, ct.windows, ct.by_nb[0], ct.by_nb[1], ct.by_nb[2], ct.by_nb[3],
                  ct.by_nb[4], ct.fallback, ct.bad, ct.unsound);
    assert_true(tested >= 1);
    assert_int_equal(ct.bad, 0);
    assert_int_equal(ct.unsound, 0);
    /* The data reach every frame size and both sides of the batch's rule. */
    for (int k = 0; k <= 4; k++)
        assert_true(ct.by_nb[k] > 0);
    assert_true(ct.fallback > 0);
}

/* The scalar path has no batched frame: the kernel goes window by window. */
static void test_scalar_path_has_none(void **state)
{
    (void)state;
    l1s_simd before = l1s_simd_selected();
    l1s_simd_set(L1S_SIMD_SCALAR);
    double X[3 * 5] = {0}, du[4] = {1, 1, 1, 1}, E[12], hs[16];
    int nb[1];
    assert_int_equal(l1s_frame5_batch(1, 3, X, 5, du, E, hs, 1, nb), 0);
    l1s_simd_set(before);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batch_matches_window_frame),
        cmocka_unit_test(test_scalar_path_has_none),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
