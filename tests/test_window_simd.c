/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The batched window solver (src/window_batch.h) on every SIMD path against
 * the scalar reference l1s_window_b3 (itself checked against the independent
 * oracle by test_window_oracle), bit for bit: random data mixes, exhaustive
 * tables of special slopes (ties, equal breakpoints, zero deltas, -0,
 * subnormals, the rescaled extremes, NaN and inf), and windows built so that
 * a breakpoint of one side lands on the zero of F' (the decisions that a
 * rounding error would flip), plus the oracle itself on a sample.
 *
 * About 1e6 windows in the default run; L1S_LONG_TESTS=1 runs 1e7 windows
 * per data mix and path (scripts/bench.sh-style deliberate runs).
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

#include "oracle.h"
#include "window.h"
#include "window_batch.h"

#define BLOCK 4099 /* not a multiple of any lane count: the tails run too */

static const l1s_simd vector_paths[] = {L1S_SIMD_PORTABLE, L1S_SIMD_AVX2, L1S_SIMD_AVX512};
#define NPATHS (sizeof vector_paths / sizeof vector_paths[0])

static int long_run(void)
{
    const char *e = getenv("L1S_LONG_TESTS");
    return e && strcmp(e, "0") != 0 && *e;
}

static uint64_t bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

/* Runs n windows (h: n x 4) through every path and the scalar solver;
 * returns the number of mismatches and prints the first few. */
static size_t compare_windows(const char *what, size_t n, const double *h)
{
    double *h1 = malloc(4 * n * sizeof *h1);
    double *ref = malloc(n * sizeof *ref), *got = malloc(n * sizeof *got);
    assert_non_null(h1);
    assert_non_null(ref);
    assert_non_null(got);
    double *h2 = h1 + n, *h3 = h2 + n, *h4 = h3 + n;
    for (size_t i = 0; i < n; i++) {
        h1[i] = h[4 * i];
        h2[i] = h[4 * i + 1];
        h3[i] = h[4 * i + 2];
        h4[i] = h[4 * i + 3];
        ref[i] = l1s_window_b3(h1[i], h2[i], h3[i], h4[i]);
    }
    size_t bad = 0;
    /* Each path with its fast path (window_fast_impl.h) as the library
     * runs it, with every lane the fast path decides kept (doubted lanes
     * one by one to the scalar solver), and without it (the general vector
     * solver on every lane). */
    for (int fast = 2; fast >= 0; fast--)
        for (size_t p = 0; p < NPATHS; p++) {
            l1s_window_fast = fast;
            l1s_window_b3_batch_on(vector_paths[p], n, h1, h2, h3, h4, got);
            l1s_window_fast = 1;
            for (size_t i = 0; i < n; i++)
                if (bits(got[i]) != bits(ref[i])) {
                    if (bad < 8)
                        print_message("%s, path %s%s: h = %.17g %.17g %.17g %.17g: scalar %.17g, "
                                      "batch %.17g\n",
                                      what, l1s_simd_name(l1s_simd_resolve(vector_paths[p])),
                                      fast == 2 ? " (fast only)"
                                      : fast    ? ""
                                                : " (general)",
                                      h1[i], h2[i], h3[i], h4[i], ref[i], got[i]);
                    bad++;
                }
        }
    free(h1);
    free(ref);
    free(got);
    return bad;
}

enum {
    MIX_GAUSS,
    MIX_WALK,
    MIX_INTEGER,
    MIX_STEPS,
    MIX_NEARLINEAR,
    MIX_SCALES,
    MIX_ROOTS,
    MIX_EDGES, /* the fast path's own boundaries (window_fast_impl.h): a delta
                  near 2^-40 |h|, h3 a few ulps from h2, a breakpoint of one
                  side on the other's kink, scales near 2^+-500, mirrored */
    MIX_MIXED, /* each window from one of the above: lanes with and without
                  equal breakpoints share a vector (the solver's two paths) */
    MIX_COUNT
};
static const char *const mix_name[MIX_COUNT] = {
    "gauss", "walk", "integer", "steps", "near-linear", "scales", "roots", "edges", "mixed"};

static double rsign(oracle_rng *g)
{
    return (oracle_rng_next(g) >> 63) ? -1.0 : 1.0;
}

/* A window whose side-b breakpoint sits where side a's rational regime
 * meets the constant c of side b: F' there is 0 up to rounding. */
static void root_window(oracle_rng *g, double *h)
{
    static const double cfac[5] = {-2.0, -0.5, -0.36754446796632413360, 0.0, 1.3874258867227931107};
    static const double consts[7] = {
        0.0, 1.0, -1.0, 1.5497035468911724427, -1.5497035468911724427, 5.0 / 3.0, -5.0 / 3.0};
    double h2 = oracle_rng_gauss(g), da = rsign(g) * pow(10.0, oracle_rng_range(g, -3, 1));
    double s = rsign(g), c = consts[oracle_rng_int(g, 0, 6)];
    double q = 2.0 / (5.0 + 3.0 * s * c);
    double root = (h2 - da) + s * fabs(da) * sqrt(q);
    double db =
        oracle_rng_int(g, 0, 4) == 0 ? 0.0 : rsign(g) * pow(10.0, oracle_rng_range(g, -3, 1));
    int k = oracle_rng_int(g, 0, 4);
    h[0] = h2 + da;
    h[1] = h2;
    h[2] = root - cfac[k] * db;
    h[3] = h[2] + db;
    if (oracle_rng_next(g) & 1) { /* the mirror image: side a's breakpoint on b's root */
        double t0 = h[0], t1 = h[1];
        h[0] = h[3];
        h[1] = h[2];
        h[2] = t1;
        h[3] = t0;
    }
}

/* Near the fast path's decisions: the within-side threshold
 * |delta| = 2^-40 |h|, m between h2 and h3 a few ulps apart, a breakpoint
 * h + c delta of one side on the other side's kink, the rescaling limits,
 * then a random mirror (negation) and reversal. */
static void edge_window(oracle_rng *g, double *h)
{
    static const double cfac[5] = {-2.0, -0.5, -0.36754446796632413360, 0.0, 1.3874258867227931107};
    double h2 = oracle_rng_gauss(g), h3 = oracle_rng_gauss(g);
    double da = oracle_rng_gauss(g), db = oracle_rng_gauss(g);
    switch (oracle_rng_int(g, 0, 4)) {
    case 0: /* delta at the threshold, a few ulps either side */
        da = ldexp(fabs(h2), -40) * (1.0 + ldexp((double)oracle_rng_int(g, -4, 4), -52)) * rsign(g);
        break;
    case 1: /* h3 a few ulps from h2 */
        h3 = h2;
        for (int k = oracle_rng_int(g, 1, 3); k > 0; k--)
            h3 = nextafter(h3, INFINITY);
        break;
    case 2: /* side a's breakpoint on side b's kink */
        h3 = h2 + cfac[oracle_rng_int(g, 0, 4)] * da;
        break;
    case 3: { /* near the rescaling limits */
        double sc = ldexp(1.0, oracle_rng_int(g, 0, 1) ? oracle_rng_int(g, 495, 500)
                                                       : oracle_rng_int(g, -500, -495));
        h2 *= sc;
        h3 *= sc;
        da *= sc;
        db *= sc;
        break;
    }
    default: /* side b's breakpoint on side a's kink */
        h2 = h3 + cfac[oracle_rng_int(g, 0, 4)] * db;
        break;
    }
    h[0] = h2 + da;
    h[1] = h2;
    h[2] = h3;
    h[3] = h3 + db;
    if (oracle_rng_next(g) & 1)
        for (int i = 0; i < 4; i++)
            h[i] = -h[i];
    if (oracle_rng_next(g) & 1) {
        double t0 = h[0], t1 = h[1];
        h[0] = h[3];
        h[1] = h[2];
        h[2] = t1;
        h[3] = t0;
    }
}

static void mix_window(oracle_rng *g, int mix, double *h)
{
    double u[5], z[5];
    u[0] = 0;
    switch (mix) {
    case MIX_GAUSS:
        for (int i = 0; i < 4; i++)
            h[i] = oracle_rng_gauss(g);
        return;
    case MIX_WALK:
        z[0] = 0;
        for (int i = 1; i < 5; i++) {
            u[i] = u[i - 1] + oracle_rng_range(g, 0.5, 1.5);
            z[i] = z[i - 1] + oracle_rng_range(g, -0.5, 0.5);
        }
        break;
    case MIX_INTEGER:
        for (int i = 0; i < 4; i++)
            h[i] = oracle_rng_int(g, -3, 3) * (oracle_rng_next(g) & 1 ? 1.0 : 0.5);
        return;
    case MIX_STEPS: {
        int at = oracle_rng_int(g, 0, 5);
        double a = rsign(g) * pow(10.0, oracle_rng_range(g, -2, 2));
        for (int i = 0; i < 4; i++)
            h[i] = (oracle_rng_next(g) & 3) == 0 ? -0.0 : 0.0;
        if (at < 4)
            h[at] = a;
        else if (at == 4) {
            h[1] = a;
            h[2] = -a;
        } else {
            h[0] = h[1] = a;
        }
        return;
    }
    case MIX_NEARLINEAR: { /* lines with rounding noise: tiny deltas, equal breakpoints */
        double slope = oracle_rng_gauss(g), off = oracle_rng_gauss(g) * 100;
        for (int i = 1; i < 5; i++)
            u[i] = u[i - 1] + 0.1 * oracle_rng_int(g, 1, 5);
        for (int i = 0; i < 5; i++)
            z[i] = off + slope * u[i];
        if ((oracle_rng_next(g) & 7) == 0)
            z[oracle_rng_int(g, 0, 4)] += 1e-9;
        break;
    }
    case MIX_SCALES: { /* up to and beyond the rescaling thresholds 2^+-500 */
        double sc = ldexp(1.0, oracle_rng_int(g, -1074, 1023));
        for (int i = 0; i < 4; i++)
            h[i] = oracle_rng_gauss(g) * sc * ((oracle_rng_next(g) & 7) == 0 ? 0.0 : 1.0);
        return;
    }
    case MIX_ROOTS:
        root_window(g, h);
        return;
    case MIX_EDGES:
        edge_window(g, h);
        return;
    default:
        mix_window(g, oracle_rng_int(g, 0, MIX_EDGES), h);
        return;
    }
    for (int i = 0; i < 4; i++)
        h[i] = (z[i + 1] - z[i]) / (u[i + 1] - u[i]);
}

static void test_mixes(void **state)
{
    (void)state;
    size_t per_mix = long_run() ? 10000000 : 120000;
    double *h = malloc(4 * BLOCK * sizeof *h);
    assert_non_null(h);
    size_t bad = 0;
    for (int mix = 0; mix < MIX_COUNT; mix++) {
        oracle_rng g;
        oracle_rng_seed(&g, 0x51D0ULL + (unsigned long long)mix);
        for (size_t done = 0; done < per_mix; done += BLOCK) {
            for (size_t i = 0; i < BLOCK; i++)
                mix_window(&g, mix, h + 4 * i);
            bad += compare_windows(mix_name[mix], BLOCK, h);
        }
    }
    free(h);
    assert_int_equal(bad, 0);
}

/* compare_windows on every 4-tuple (a, b, c, d) of the nv slopes v. */
static size_t every_tuple(const char *what, size_t nv, const double *v)
{
    size_t n = nv * nv * nv * nv;
    double *h = malloc(4 * n * sizeof *h);
    assert_non_null(h);
    size_t k = 0;
    for (size_t a = 0; a < nv; a++)
        for (size_t b = 0; b < nv; b++)
            for (size_t c = 0; c < nv; c++)
                for (size_t d = 0; d < nv; d++) {
                    h[k++] = v[a];
                    h[k++] = v[b];
                    h[k++] = v[c];
                    h[k++] = v[d];
                }
    size_t bad = compare_windows(what, n, h);
    free(h);
    return bad;
}

/* Every 4-tuple of a set of special slopes: ties, zero deltas of both signs,
 * equal breakpoints across sides, both scale limits, subnormals, inf, NaN. */
static void test_special_table(void **state)
{
    (void)state;
    static const double v[] = {0.0,        -0.0,     1.0,      -1.0,      2.0,
                               -2.0,       0.5,      3.0,      -0.25,     1.0 / 3,
                               0x1p-500,   0x1p+500, 0x1p-501, 0x1p+501,  0x1p-1074,
                               -0x1p-1060, 1e300,    INFINITY, -INFINITY, NAN};
    enum { NV = sizeof v / sizeof v[0] };
    assert_int_equal(every_tuple("special table", NV, v), 0);
}

/* Small dyadic slopes: many breakpoints of the two sides coincide exactly
 * (h - 2 delta, h - delta / 2, h), so the walk's tie rules decide. */
static void test_dyadic_grid(void **state)
{
    (void)state;
    enum { NV = 18 };
    double v[NV];
    for (int i = 0; i < 17; i++)
        v[i] = (i - 8) * 0.25;
    v[17] = -0.0; /* a breakpoint -0 against another side's +0 */
    assert_int_equal(every_tuple("dyadic grid", NV, v), 0);
}

/* A sliding window over one slope array (the kernel's use), and the batch
 * against the independent oracle where the oracle is exact. */
static void test_sliding_and_oracle(void **state)
{
    (void)state;
    enum { N = 20000 };
    double *s = malloc((N + 3) * sizeof *s), *got = malloc(N * sizeof *got);
    assert_non_null(s);
    assert_non_null(got);
    oracle_rng g;
    oracle_rng_seed(&g, 0xABCDEFULL);
    for (size_t i = 0; i < N + 3; i++)
        s[i] = (oracle_rng_next(&g) & 3) == 0 ? 0.0 : oracle_rng_gauss(&g);
    size_t worst = 0;
    for (size_t p = 0; p < NPATHS; p++) {
        l1s_window_b3_batch_on(vector_paths[p], N, s, s + 1, s + 2, s + 3, got);
        for (size_t i = 0; i < N; i++) {
            assert_true(bits(got[i]) == bits(l1s_window_b3(s[i], s[i + 1], s[i + 2], s[i + 3])));
            long double o = oracle_window_b3(s + i);
            long double err = fabsl(o - got[i]) / (1 + fabsl(o));
            if (err > 1e-12L)
                worst++;
        }
    }
    assert_int_equal(worst, 0);
    free(s);
    free(got);
}

/* The selected path exists, forcing resolves to a supported path, and an
 * unsupported request never crashes. */
static void test_dispatch(void **state)
{
    (void)state;
    l1s_simd sel = l1s_simd_selected();
    assert_true(sel >= L1S_SIMD_SCALAR && sel < L1S_SIMD_COUNT);
    assert_int_equal(l1s_simd_resolve(L1S_SIMD_SCALAR), L1S_SIMD_SCALAR);
    assert_int_equal(l1s_simd_resolve(L1S_SIMD_PORTABLE), L1S_SIMD_PORTABLE);
    const char *env = getenv("L1S_SIMD");
    if (env)
        for (int p = 0; p < L1S_SIMD_COUNT; p++)
            if (strcmp(env, l1s_simd_name((l1s_simd)p)) == 0)
                assert_int_equal(sel, l1s_simd_resolve((l1s_simd)p));
    double h[4] = {1, 2, 3, 5}, out = 0;
    l1s_window_b3_batch_on(L1S_SIMD_COUNT, 1, h, h + 1, h + 2, h + 3, &out);
    assert_true(bits(out) == bits(l1s_window_b3(1, 2, 3, 5)));
    print_message("selected SIMD path: %s\n", l1s_simd_name(sel));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dispatch),    cmocka_unit_test(test_special_table),
        cmocka_unit_test(test_dyadic_grid), cmocka_unit_test(test_sliding_and_oracle),
        cmocka_unit_test(test_mixes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
