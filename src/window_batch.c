/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Path selection for the batched window solver (window_batch.h): CPU
 * detection once, the L1S_SIMD override, and the scalar path.
 */
#include "window_batch.h"

#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "window.h"

static void b3_scalar(size_t n, const double *h1, const double *h2, const double *h3,
                      const double *h4, double *out)
{
    for (size_t i = 0; i < n; i++)
        out[i] = l1s_window_b3(h1[i], h2[i], h3[i], h4[i]);
}

typedef void (*b3_fn)(size_t, const double *, const double *, const double *, const double *,
                      double *);

static const b3_fn path_fn[L1S_SIMD_COUNT] = {b3_scalar, l1s_b3_portable, l1s_b3_avx2,
                                              l1s_b3_avx512};
static const char *const path_name[L1S_SIMD_COUNT] = {"scalar", "portable", "avx2", "avx512"};

static int supported(l1s_simd p)
{
    switch (p) {
    case L1S_SIMD_SCALAR:
    case L1S_SIMD_PORTABLE:
        return 1;
#if defined(__x86_64__) || defined(__i386__)
    case L1S_SIMD_AVX2:
        __builtin_cpu_init(); /* in case this runs before libgcc's constructor */
        return l1s_b3_avx2_built && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case L1S_SIMD_AVX512:
        __builtin_cpu_init();
        return l1s_b3_avx512_built && __builtin_cpu_supports("avx512f") &&
               __builtin_cpu_supports("avx512dq");
#endif
    default:
        return 0;
    }
}

l1s_simd l1s_simd_resolve(l1s_simd want)
{
    if ((unsigned)want < L1S_SIMD_COUNT && supported(want))
        return want;
    /* The best: the widest vectors the CPU has. The portable path is the
     * vector algorithm on 2-lane generic vectors, slower than the scalar
     * walk (measured 3.8x on this machine), so it runs only when asked for. */
    for (int p = L1S_SIMD_COUNT - 1; p > L1S_SIMD_PORTABLE; p--)
        if (supported((l1s_simd)p))
            return (l1s_simd)p;
    return L1S_SIMD_SCALAR;
}

const char *l1s_simd_name(l1s_simd path)
{
    return (unsigned)path < L1S_SIMD_COUNT ? path_name[path] : "unknown";
}

/* -1 until the first call; then the path. Every thread computes the same
 * value, so a race only repeats the detection. */
int l1s_window_fast = 1;

static atomic_int selected = -1;

l1s_simd l1s_simd_selected(void)
{
    int p = atomic_load_explicit(&selected, memory_order_relaxed);
    if (p >= 0)
        return (l1s_simd)p;
    l1s_simd want = L1S_SIMD_COUNT; /* the best */
    const char *env = getenv("L1S_SIMD");
    if (env)
        for (int i = 0; i < L1S_SIMD_COUNT; i++)
            if (strcmp(env, path_name[i]) == 0)
                want = (l1s_simd)i;
    l1s_simd got = l1s_simd_resolve(want);
    atomic_store_explicit(&selected, (int)got, memory_order_relaxed);
    return got;
}

l1s_simd l1s_simd_set(l1s_simd want)
{
    l1s_simd got = l1s_simd_resolve(want);
    atomic_store_explicit(&selected, (int)got, memory_order_relaxed);
    return got;
}

void l1s_window_b3_batch_on(l1s_simd path, size_t n, const double *h1, const double *h2,
                            const double *h3, const double *h4, double *out)
{
    path_fn[l1s_simd_resolve(path)](n, h1, h2, h3, h4, out);
}

typedef void (*frame_fn)(size_t, size_t, const double *, size_t, const double *, double *, double *,
                         size_t, int *);
static const frame_fn frame_path_fn[L1S_SIMD_COUNT] = {NULL, l1s_frame5_portable, l1s_frame5_avx2,
                                                       l1s_frame5_avx512};

int l1s_frame5_batch(size_t nw, size_t d, const double *X, size_t ld, const double *du, double *E,
                     double *hs, size_t stride, int *nb)
{
    frame_fn f = frame_path_fn[l1s_simd_selected()];
    if (!f || d < 2 || d > L1S_FRAME_BATCH_DMAX)
        return 0;
    f(nw, d, X, ld, du, E, hs, stride, nb);
    return 1;
}

static void slopes_scalar(size_t n, const double *z, const double *du, double *h)
{
    for (size_t j = 0; j < n; j++)
        h[j] = (z[j + 1] - z[j]) / du[j];
}

typedef void (*slopes_fn)(size_t, const double *, const double *, double *);
static const slopes_fn slopes_path_fn[L1S_SIMD_COUNT] = {slopes_scalar, l1s_slopes_portable,
                                                         l1s_slopes_avx2, l1s_slopes_avx512};

void l1s_slopes_batch(size_t n, const double *z, const double *du, double *h)
{
    slopes_path_fn[l1s_simd_selected()](n, z, du, h);
}

void l1s_window_b3_batch(size_t n, const double *h1, const double *h2, const double *h3,
                         const double *h4, double *out)
{
    path_fn[l1s_simd_selected()](n, h1, h2, h3, h4, out);
}
