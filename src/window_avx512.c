/* SPDX-License-Identifier: BSD-3-Clause */
/* The batched window solver, 8 lanes of AVX-512 (compiled with -mavx512f
 * -mavx512dq): comparisons into mask registers, blends from them. */
#include "window_batch.h"

#if defined(__AVX512F__) && defined(__AVX512DQ__)
#include <immintrin.h>

#define WB_LANES 8
#define WB_FUNC l1s_b3_avx512
#define WB_SLOPES_FUNC l1s_slopes_avx512
#define WB_FRAME_FUNC l1s_frame5_avx512
#define WB_NATIVE_MASKS

typedef double wb_vd __attribute__((vector_size(WB_LANES * 8)));
typedef __mmask8 wb_mask;

static inline wb_vd wb_sqrt(wb_vd v)
{
    return (wb_vd)_mm512_sqrt_pd((__m512d)v);
}

static inline wb_mask lt(wb_vd a, wb_vd b)
{
    return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_LT_OQ);
}

static inline wb_mask le(wb_vd a, wb_vd b)
{
    return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_LE_OQ);
}

static inline wb_mask eq(wb_vd a, wb_vd b)
{
    return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_EQ_OQ);
}

/* m ? a : b, lane-wise. */
static inline wb_vd sel(wb_mask m, wb_vd a, wb_vd b)
{
    return (wb_vd)_mm512_mask_mov_pd((__m512d)b, m, (__m512d)a);
}

static inline int mask_lane(wb_mask m, int k)
{
    return (m >> k) & 1;
}
static inline wb_mask mand(wb_mask a, wb_mask b)
{
    return _kand_mask8(a, b);
}
static inline wb_mask mor(wb_mask a, wb_mask b)
{
    return _kor_mask8(a, b);
}
static inline wb_mask mandn(wb_mask a, wb_mask b)
{
    return _kandn_mask8(a, b);
}
static inline int mask_any(wb_mask m)
{
    return m != 0;
}
/* m && a < b, m && a <= b: one masked compare. */
static inline wb_mask mlt(wb_mask m, wb_vd a, wb_vd b)
{
    return _mm512_mask_cmp_pd_mask(m, (__m512d)a, (__m512d)b, _CMP_LT_OQ);
}
static inline wb_mask mle(wb_mask m, wb_vd a, wb_vd b)
{
    return _mm512_mask_cmp_pd_mask(m, (__m512d)a, (__m512d)b, _CMP_LE_OQ);
}

/* Lane-wise minimum and maximum of finite or infinite values. */
#define WB_MIN(a, b) ((wb_vd)_mm512_min_pd((__m512d)(a), (__m512d)(b)))
#define WB_MAX(a, b) ((wb_vd)_mm512_max_pd((__m512d)(a), (__m512d)(b)))
/* Fused a b + c (the fast path's sign tests only). */
#define WB_FMA(a, b, c) ((wb_vd)_mm512_fmadd_pd((__m512d)(a), (__m512d)(b), (__m512d)(c)))
/* k ? a b - c : a, fused. */
#define WB_MASK_FMS(a, k, b, c)                                                                    \
    ((wb_vd)_mm512_mask_fmsub_pd((__m512d)(a), (k), (__m512d)(b), (__m512d)(c)))
#include "window_batch_impl.h"

const int l1s_b3_avx512_built = 1;
#else
const int l1s_b3_avx512_built = 0;

void l1s_b3_avx512(size_t n, const double *h1, const double *h2, const double *h3, const double *h4,
                   double *out)
{
    l1s_b3_portable(n, h1, h2, h3, h4, out);
}

void l1s_slopes_avx512(size_t n, const double *z, const double *du, double *h)
{
    l1s_slopes_portable(n, z, du, h);
}

void l1s_frame5_avx512(size_t nw, size_t d, const double *X, size_t ld, const double *du, double *E,
                       double *hs, size_t stride, int *nb)
{
    l1s_frame5_portable(nw, d, X, ld, du, E, hs, stride, nb);
}
#endif
