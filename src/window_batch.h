/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The middle derivative of many five-point windows at once
 * (docs/method.md section 4): out[i] = l1s_window_b3(h1[i], h2[i], h3[i],
 * h4[i]) for i < n, to the bit, on every path. The arrays may overlap each
 * other (a sliding window passes h1 = s, h2 = s + 1, ...) but not out.
 *
 * Paths, one file each: scalar (window.c itself), portable (the vector
 * algorithm on the compiler's generic 2-lane vectors, any CPU; a reference,
 * slower than scalar), avx2 (4 lanes) and avx512 (8 lanes). The best one the
 * CPU supports (avx512, else avx2, else scalar) is chosen once, at the first
 * call (__builtin_cpu_supports). The environment variable
 * L1S_SIMD=scalar|portable|avx2|avx512 forces one; a forced path the CPU (or
 * the build) lacks falls back to the best supported one, and an unknown
 * value is ignored. Every path gives the same bits.
 */
#ifndef L1S_WINDOW_BATCH_H
#define L1S_WINDOW_BATCH_H

#include <stddef.h>

typedef enum l1s_simd {
    L1S_SIMD_SCALAR,
    L1S_SIMD_PORTABLE,
    L1S_SIMD_AVX2,
    L1S_SIMD_AVX512,
    L1S_SIMD_COUNT
} l1s_simd;

/* The batch on the selected path. */
void l1s_window_b3_batch(size_t n, const double *h1, const double *h2, const double *h3,
                         const double *h4, double *out);

/* The batch on a given path (for tests and benchmarks); an unsupported path
 * runs the best supported one. */
void l1s_window_b3_batch_on(l1s_simd path, size_t n, const double *h1, const double *h2,
                            const double *h3, const double *h4, double *out);

/* Selects the path for every later l1s_window_b3_batch call, resolved as the
 * environment variable is (tests and benchmarks compare paths in one
 * process); returns the path now in use. */
l1s_simd l1s_simd_set(l1s_simd want);

/* 1 (the default): lanes go through the fast path first (window_fast_impl.h),
 * the lanes it doubts through the scalar solver (up to half a vector) or the
 * vector through the general vector solver (more, and then the next 8
 * vectors straight through it); 2: the fast path, every
 * doubted lane through the scalar solver; 0: every lane through the general
 * vector solver. Tests compare all three; same bits every way. */
extern int l1s_window_fast;

/* The selected path; the path `want` resolves to on this CPU; its name. */
l1s_simd l1s_simd_selected(void);
l1s_simd l1s_simd_resolve(l1s_simd want);
const char *l1s_simd_name(l1s_simd path);

/*
 * The local frame of nw consecutive five-point windows in R^d, 2 <= d <=
 * L1S_FRAME_BATCH_DMAX, as the kernel's per-window code computes it (same
 * bits): X[c * ld + r] is coordinate c of row r (window w has rows w..w+4),
 * du[r] the step from row r to r + 1. Coordinate c of window w's frame
 * vector f < nb[w] goes to E[(f d + c) * stride + w], its slope j along
 * vector f to hs[(4 f + j) * stride + w], and nb[w] is the frame's size, or
 * -1 where the window needs the per-window code (rescaling, non-finite
 * values). For nb[w] <= f < min(d, 4) the slopes are 0 (where du > 0) and E
 * unspecified. Returns 0 if the selected path has no batched frame
 * (scalar).
 */
#define L1S_FRAME_BATCH_DMAX 8
int l1s_frame5_batch(size_t nw, size_t d, const double *X, size_t ld, const double *du, double *E,
                     double *hs, size_t stride, int *nb);

/* h[j] = (z[j + 1] - z[j]) / du[j] for j < n on the selected path (the same
 * bits on every path: one division per slope, lane by lane). */
void l1s_slopes_batch(size_t n, const double *z, const double *du, double *h);

/* The paths' entry points (window_portable.c, window_avx2.c,
 * window_avx512.c); *_built is 0 when the compiler could not target it. */
void l1s_b3_portable(size_t n, const double *h1, const double *h2, const double *h3,
                     const double *h4, double *out);
void l1s_b3_avx2(size_t n, const double *h1, const double *h2, const double *h3, const double *h4,
                 double *out);
void l1s_b3_avx512(size_t n, const double *h1, const double *h2, const double *h3, const double *h4,
                   double *out);
void l1s_frame5_portable(size_t nw, size_t d, const double *X, size_t ld, const double *du,
                         double *E, double *hs, size_t stride, int *nb);
void l1s_frame5_avx2(size_t nw, size_t d, const double *X, size_t ld, const double *du, double *E,
                     double *hs, size_t stride, int *nb);
void l1s_frame5_avx512(size_t nw, size_t d, const double *X, size_t ld, const double *du, double *E,
                       double *hs, size_t stride, int *nb);
void l1s_slopes_portable(size_t n, const double *z, const double *du, double *h);
void l1s_slopes_avx2(size_t n, const double *z, const double *du, double *h);
void l1s_slopes_avx512(size_t n, const double *z, const double *du, double *h);
extern const int l1s_b3_avx2_built, l1s_b3_avx512_built;

#endif
