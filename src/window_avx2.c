/* SPDX-License-Identifier: BSD-3-Clause */
/* The batched window solver, 4 lanes of AVX2 (compiled with -mavx2). */
#include "window_batch.h"

#if defined(__AVX2__)
#include <immintrin.h>

#define WB_LANES 4
#define WB_FUNC l1s_b3_avx2
#define WB_SLOPES_FUNC l1s_slopes_avx2
#define WB_FRAME_FUNC l1s_frame5_avx2

typedef double wb_vd __attribute__((vector_size(WB_LANES * 8)));

static inline wb_vd wb_sqrt(wb_vd v)
{
    return (wb_vd)_mm256_sqrt_pd((__m256d)v);
}

/* Lane-wise minimum and maximum of finite or infinite values. */
#define WB_MIN(a, b) ((wb_vd)_mm256_min_pd((__m256d)(a), (__m256d)(b)))
#define WB_MAX(a, b) ((wb_vd)_mm256_max_pd((__m256d)(a), (__m256d)(b)))
/* Fused a b + c (the fast path's sign tests only). */
#define WB_FMA(a, b, c) ((wb_vd)_mm256_fmadd_pd((__m256d)(a), (__m256d)(b), (__m256d)(c)))
#include "window_batch_impl.h"

const int l1s_b3_avx2_built = 1;
#else
const int l1s_b3_avx2_built = 0;

void l1s_b3_avx2(size_t n, const double *h1, const double *h2, const double *h3, const double *h4,
                 double *out)
{
    l1s_b3_portable(n, h1, h2, h3, h4, out);
}

void l1s_slopes_avx2(size_t n, const double *z, const double *du, double *h)
{
    l1s_slopes_portable(n, z, du, h);
}

void l1s_frame5_avx2(size_t nw, size_t d, const double *X, size_t ld, const double *du, double *E,
                     double *hs, size_t stride, int *nb)
{
    l1s_frame5_portable(nw, d, X, ld, du, E, hs, stride, nb);
}
#endif
