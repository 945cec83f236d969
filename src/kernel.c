/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The per-window kernel (docs/method.md section 6): a local orthonormal
 * frame per window, the univariate window per frame coordinate, and the
 * middle derivative rotated back; plus one order step over a sequence
 * (section 5: interior windows, first and last two points, short and closed
 * sequences).
 */
#include "kernel.h"

#include <math.h>
#include <string.h>

#include "window.h"
#include "window_batch.h"

/* Squares of numbers in this range neither overflow nor lose bits to
 * underflow; outside it the chord and the frame rescale by a power of two,
 * which is exact, so ordinary data keep the plain (fast) arithmetic. */
#define SAFE_BIG 0x1p+500
#define SAFE_SMALL 0x1p-500

double l1s_chord(const double *a, const double *b, size_t d)
{
    double s = 0;
    for (size_t c = 0; c < d; c++) {
        double t = b[c] - a[c];
        s += t * t;
    }
    if (s <= SAFE_BIG && s >= SAFE_SMALL)
        return sqrt(s);
    double big = 0;
    for (size_t c = 0; c < d; c++) {
        double t = fabs(b[c] - a[c]);
        big = t > big ? t : big;
    }
    if (!(big > 0) || isinf(big))
        return big == 0 ? 0 : big;
    int e = ilogb(big);
    double sum = 0;
    for (size_t c = 0; c < d; c++) {
        double t = ldexp(b[c] - a[c], -e);
        sum += t * t;
    }
    return ldexp(sqrt(sum), e);
}

double l1s_param_step(const double *a, const double *b, size_t d, int param)
{
    if (param == L1S_PARAM_UNIFORM)
        return 1;
    double c = l1s_chord(a, b, d);
    return param == L1S_PARAM_CENTRIPETAL ? sqrt(c) : c;
}

static double dot(const double *a, const double *b, size_t d)
{
    double s = 0;
    for (size_t c = 0; c < d; c++)
        s += a[c] * b[c];
    return s;
}

/*
 * Gram-Schmidt (two passes, so the basis is orthonormal to rounding even
 * when a residual is small) over the nw vectors in w, in order, into E.
 * A vector is skipped when it is rounding noise, shorter than noise (about
 * 2^-42 of the window's largest value |v|: a chord that is zero in exact
 * arithmetic comes out at that size), or when its residual after the
 * earlier vectors is below 1e-12 of its own length (it lies in their span
 * to rounding). Genuine small features well above the noise keep their
 * direction, so the frame is continuous in the data except where the
 * tangent chord itself vanishes (README "Design"). Returns the basis size.
 * Rotating or reflecting the data rotates or reflects every vector, hence
 * the basis: the construction is equivariant.
 */
static int build_frame(size_t d, double *w, int nw, double noise, double *E)
{
    int k = 0;
    int kmax = d < 4 ? (int)d : 4;
    for (int i = 0; i < nw && k < kmax; i++) {
        double *r = w + (size_t)i * d;
        double n0 = sqrt(dot(r, r, d));
        if (!(n0 > noise))
            continue;
        for (int pass = 0; pass < 2; pass++)
            for (int j = 0; j < k; j++) {
                const double *e = E + (size_t)j * d;
                double p = dot(r, e, d);
                for (size_t c = 0; c < d; c++)
                    r[c] -= p * e[c];
            }
        double nr = sqrt(dot(r, r, d));
        if (!(nr > 1e-12 * n0 && nr > noise))
            continue;
        double *e = E + (size_t)k * d;
        for (size_t c = 0; c < d; c++)
            e[c] = r[c] / nr;
        k++;
    }
    return k;
}

/* The window's frame vectors, symmetric (+-) under reversal of the points,
 * so the frame of the reversed window is the same up to signs:
 *   m = 5: v4 - v2, v4 + v2 - 2 v3, v5 - v1, v5 + v1 - 2 v3 (1-based)
 *   m = 4: v3 - v2, v4 + v1 - v2 - v3, v4 - v1
 *   m = 3: v3 - v1, v3 + v1 - 2 v2
 * The first follows the tangent, the second the curvature direction. */
static int frame_vectors(size_t m, size_t d, const double *const *v, double *w)
{
    double *a = w, *b = w + d, *c3 = w + 2 * d, *e = w + 3 * d;
    for (size_t c = 0; c < d; c++) {
        if (m == 5) {
            a[c] = v[3][c] - v[1][c];
            b[c] = (v[3][c] - v[2][c]) + (v[1][c] - v[2][c]);
            c3[c] = v[4][c] - v[0][c];
            e[c] = (v[4][c] - v[2][c]) + (v[0][c] - v[2][c]);
        } else if (m == 4) {
            a[c] = v[2][c] - v[1][c];
            b[c] = (v[3][c] - v[2][c]) + (v[0][c] - v[1][c]);
            c3[c] = v[3][c] - v[0][c];
        } else {
            /* m = 3: v[0..2] are set by every caller (kernel.h contract). */
            // NOLINTNEXTLINE(clang-analyzer-core.NullDereference)
            a[c] = v[2][c] - v[0][c];
            b[c] = (v[2][c] - v[1][c]) + (v[0][c] - v[1][c]);
        }
    }
    return m == 5 ? 4 : m == 4 ? 3 : 2;
}

/* Slopes of coordinate c of the m values (raw axes). */
static void axis_slopes(size_t m, const double *du, const double *const *v, size_t c, double *h)
{
    for (size_t j = 0; j + 1 < m; j++)
        h[j] = (v[j + 1][c] - v[j][c]) / du[j];
}

/* Slopes along direction e of the centred values q (m x d, q_j = v_j - v_mid:
 * coordinates relative to the middle point keep cancellation small). */
static void frame_slopes(size_t m, size_t d, const double *du, const double *q, const double *e,
                         double *h)
{
    double z[5];
    for (size_t j = 0; j < m; j++)
        z[j] = dot(q + j * d, e, d);
    for (size_t j = 0; j + 1 < m; j++)
        h[j] = (z[j + 1] - z[j]) / du[j];
}

/* Solves the m-point problem for one coordinate: b[0..m-1]. */
static void solve_coord(size_t m, const double *h, double *b, int mid_only)
{
    switch (m) {
    case 5:
        if (mid_only)
            b[2] = l1s_window_b3(h[0], h[1], h[2], h[3]);
        else
            l1s_window5(h, b);
        break;
    case 4:
        l1s_window4(h, b);
        break;
    case 3:
        l1s_window3(h, b);
        break;
    default: /* m = 2: one slope, h[0], set by every caller */
        // NOLINTNEXTLINE(clang-analyzer-core.uninitialized.Assign)
        b[0] = b[1] = h[0];
        break;
    }
}

/*
 * The local frame of an m-point window (d >= 2) and the slopes along each of
 * its nb vectors: E (nb x d) and hs[f * 4 + j]. Returns nb. work: 9 d
 * doubles. The first half of solve_points, shared with the batched interior
 * (frame_interior), so both give the same bits.
 */
static int frame_and_slopes(size_t m, size_t d, const double *du, const double *const *v, double *E,
                            double *hs, double *work)
{
    double *w = work, *q = work + 4 * d;
    /* 2 <= m <= 5 points, v[0..m-1] set by every caller (kernel.h). */
    // NOLINTNEXTLINE(clang-analyzer-core.uninitialized.Assign)
    const double *o = v[m / 2];
    double vmax = 0;
    for (size_t j = 0; j < m; j++)
        for (size_t c = 0; c < d; c++) {
            q[j * d + c] = v[j][c] - o[c];
            double a = fabs(v[j][c]);
            vmax = a > vmax ? a : vmax;
        }
    int nw = frame_vectors(m, d, v, w);
    /* Rounding noise of differences of values up to vmax (2^-42 = 1024 eps). */
    double noise = 0x1p-42 * vmax;
    double wmax = 0;
    for (size_t i = 0; i < (size_t)nw * d; i++) {
        double a = fabs(w[i]);
        wmax = a > wmax ? a : wmax;
    }
    if (wmax > 0 && isfinite(wmax) && !(wmax <= SAFE_BIG && wmax >= SAFE_SMALL)) {
        /* Squares would overflow or underflow: rescale (exactly) first. */
        int e = ilogb(wmax);
        for (size_t i = 0; i < (size_t)nw * d; i++)
            w[i] = ldexp(w[i], -e);
        noise = ldexp(noise, -e);
    }
    int nb = build_frame(d, w, nw, noise, E);
    for (int f = 0; f < nb; f++)
        frame_slopes(m, d, du, q, E + (size_t)f * d, hs + 4 * f);
    return nb;
}

int l1s_frame5_window(size_t d, const double du[4], const double *const v[5], double *E, double *hs,
                      double *work)
{
    return frame_and_slopes(5, d, du, v, E, hs, work);
}

/*
 * The shared core: m points (2..5), writes the derivative at point k to
 * out[k] for every k with out[k] != NULL (mid_only: only out[m/2] is asked).
 */
static void solve_points(size_t m, size_t d, l1s_frame frame, const double *du,
                         const double *const *v, double *const *out, int mid_only, double *work)
{
    double h[4], b[5];
    if (frame == L1S_FRAME_AXES || d == 1 || m == 2) {
        /* d = 1: the frame is +-1 and the method is odd, so axes are exact. */
        for (size_t c = 0; c < d; c++) {
            axis_slopes(m, du, v, c, h);
            solve_coord(m, h, b, mid_only);
            for (size_t k = 0; k < m; k++)
                if (out[k])
                    out[k][c] = b[k];
        }
        return;
    }
    double *E = work + 9 * d, hs[16];
    int nb = frame_and_slopes(m, d, du, v, E, hs, work);
    for (size_t k = 0; k < m; k++)
        if (out[k])
            memset(out[k], 0, d * sizeof(double));
    for (int f = 0; f < nb; f++) {
        const double *e = E + (size_t)f * d;
        solve_coord(m, hs + 4 * f, b, mid_only);
        for (size_t k = 0; k < m; k++)
            if (out[k])
                for (size_t c = 0; c < d; c++)
                    out[k][c] += b[k] * e[c];
    }
}

void l1s_kernel_window(size_t d, l1s_frame frame, const double du[4], const double *const v[5],
                       double *mid, double *const ends[4], double *work)
{
    double *out[5] = {NULL, NULL, mid, NULL, NULL};
    if (ends) {
        out[0] = ends[0];
        out[1] = ends[1];
        out[3] = ends[2];
        out[4] = ends[3];
    }
    solve_points(5, d, frame, du, v, out, ends == NULL, work);
}

void l1s_kernel_short(size_t m, size_t d, l1s_frame frame, const double *du, const double *const *v,
                      double *const *out, double *work)
{
    solve_points(m, d, frame, du, v, out, 0, work);
}

/* Step q of s (kernel.h: du, or the differences of x). */
static inline double seq_step(const l1s_seq *s, size_t q)
{
    return s->du ? s->du[q] : s->x[q + 1] - s->x[q];
}

/* Steps first..first+count-1 of s: du itself, or their differences of x in
 * buf (count doubles). */
static const double *seq_steps(const l1s_seq *s, size_t first, size_t count, double *buf)
{
    if (s->du)
        return s->du + first;
    for (size_t j = 0; j < count; j++)
        buf[j] = s->x[first + j + 1] - s->x[first + j];
    return buf;
}

/* Window of knot i of a closed sequence: indices and steps wrap. */
static void closed_window(const l1s_seq *s, const double *in, size_t i, double du4[4],
                          const double *v5[5])
{
    size_t n = s->n;
    /* Knot i - 2 modulo n (n >= 2, so one or two additions of n suffice). */
    size_t q = (i + 2 * n - 2) % n;
    for (int j = 0; j < 5; j++) {
        v5[j] = in + q * s->d;
        if (j < 4)
            du4[j] = seq_step(s, q);
        q = q + 1 == n ? 0 : q + 1;
    }
}

/* Rows [lo, hi) of an open sequence of n >= 5 rows, window by window. */
static void window_rows(const l1s_seq *s, const double *in, double *out, size_t lo, size_t hi,
                        double *work)
{
    size_t n = s->n, d = s->d;
    const double *v5[5];
    for (size_t i = lo; i < hi; i++) {
        int slot;
        size_t first = l1s_window_of(i, n, &slot);
        for (int j = 0; j < 5; j++)
            v5[j] = in + (first + (size_t)j) * d;
        double buf4[4];
        const double *du4 = seq_steps(s, first, 4, buf4);
        if (slot < 0) {
            l1s_kernel_window(d, s->frame, du4, v5, out + i * d, NULL, work);
        } else {
            /* First two / last two points: b1, b2 or b4, b5 of the end window. */
            double *ends[4] = {NULL, NULL, NULL, NULL};
            ends[slot] = out + i * d;
            l1s_kernel_window(d, s->frame, du4, v5, work + L1S_KERNEL_SCRATCH(d), ends, work);
        }
    }
}

/* Windows per batch of the interior paths: the slopes, frames and results of
 * one batch stay in the L1 cache. */
#define AXES_BATCH 256
#define FRAME_BATCH 32
/* Largest d of the batched frame path (its per-batch frames live on the
 * stack); larger d go window by window. */
#define FRAME_BATCH_DMAX L1S_FRAME_BATCH_DMAX

/* Interior rows [lo, hi) (2 <= lo, hi <= n - 2, no wrap) in the raw axes:
 * window i's slopes are h_{i-2..i+1}, h_q = (z_{q+1} - z_q) / du_q (the
 * expression of axis_slopes), computed a batch at a time and solved by the
 * batched solver (window_batch.h; the scalar bits on every path). */
static void axes_interior(const l1s_seq *s, const double *in, double *out, size_t lo, size_t hi)
{
    size_t d = s->d;
    double h[AXES_BATCH + 3], b[AXES_BATCH], dub[AXES_BATCH + 3];
    for (size_t i0 = lo; i0 < hi; i0 += AXES_BATCH) {
        size_t nw = hi - i0 < AXES_BATCH ? hi - i0 : AXES_BATCH;
        /* The batch's steps once, for every coordinate. */
        const double *du = seq_steps(s, i0 - 2, nw + 3, dub); /* steps i0-2.. */
        for (size_t c = 0; c < d; c++) {
            if (d == 1) {
                l1s_slopes_batch(nw + 3, in + i0 - 2, du, h);
            } else {
                for (size_t j = 0; j < nw + 3; j++) {
                    size_t q = i0 - 2 + j;
                    h[j] = (in[(q + 1) * d + c] - in[q * d + c]) / du[j];
                }
            }
            /* b is written by the batch before it is read. */
            // cppcheck-suppress legacyUninitvar
            double *dst = d == 1 ? out + i0 : b;
            l1s_window_b3_batch(nw, h, h + 1, h + 2, h + 3, dst);
            if (d != 1)
                for (size_t k = 0; k < nw; k++)
                    out[(i0 + k) * d + c] = b[k];
        }
    }
}

/* Interior rows [lo, hi) (no wrap) in the local frame, 2 <= d <=
 * FRAME_BATCH_DMAX: each window's frame and slopes as solve_points computes
 * them, the middle derivatives of a batch of windows per frame vector in one
 * call, and the same rotation back (same order of the sums: same bits). */
static inline __attribute__((always_inline)) void frame_interior_d(const l1s_seq *s, size_t d,
                                                                   const double *in, double *out,
                                                                   size_t lo, size_t hi,
                                                                   double *work)
{
    /* E[(f d + c) FRAME_BATCH + w]: coordinate c of window w's vector f. */
    double E[FRAME_BATCH * 4 * FRAME_BATCH_DMAX], Ew[4 * FRAME_BATCH_DMAX];
    double hs[4][4][FRAME_BATCH], res[4][FRAME_BATCH], one[16];
    double X[FRAME_BATCH_DMAX * (FRAME_BATCH + 4)]; /* the block's rows, by coordinate */
    int nbw[FRAME_BATCH];
    for (size_t i0 = lo; i0 < hi; i0 += FRAME_BATCH) {
        size_t nw = hi - i0 < FRAME_BATCH ? hi - i0 : FRAME_BATCH;
        /* The frames across windows on the vector paths (same bits); the
         * windows they leave (nb = -1), or all on the scalar path, here. */
        for (size_t r = 0; r < nw + 4; r++)
            for (size_t c = 0; c < d; c++)
                X[c * (FRAME_BATCH + 4) + r] = in[(i0 - 2 + r) * d + c];
        double dub[FRAME_BATCH + 4];
        const double *duw = seq_steps(s, i0 - 2, nw + 3, dub); /* steps i0-2.. */
        int vec =
            l1s_frame5_batch(nw, d, X, FRAME_BATCH + 4, duw, E, &hs[0][0][0], FRAME_BATCH, nbw);
        int maxnb = 0;
        for (size_t w = 0; w < nw; w++) {
            if (!vec || nbw[w] < 0) {
                size_t first = i0 + w - 2;
                const double *v5[5];
                for (int j = 0; j < 5; j++)
                    v5[j] = in + (first + (size_t)j) * d;
                int nb = frame_and_slopes(5, d, duw + (first - (i0 - 2)), v5, Ew, one, work);
                nbw[w] = nb;
                for (int f = 0; f < 4; f++)
                    for (int j = 0; j < 4; j++)
                        hs[f][j][w] = f < nb ? one[4 * f + j] : 0.0;
                for (int f = 0; f < nb; f++)
                    for (size_t c = 0; c < d; c++)
                        E[((size_t)f * d + c) * FRAME_BATCH + w] = Ew[(size_t)f * d + c];
            }
            maxnb = nbw[w] > maxnb ? nbw[w] : maxnb;
        }
        for (int f = 0; f < maxnb; f++)
            l1s_window_b3_batch(nw, hs[f][0], hs[f][1], hs[f][2], hs[f][3], res[f]);
        /* The same sums as solve_points (0, then + b_f e_f in the order of
         * f), in a register: accumulating in the output row made each term
         * wait for the store of the previous one. */
        for (size_t w = 0; w < nw; w++) {
            double *o = out + (i0 + w) * d;
            int nb = nbw[w];
            for (size_t c = 0; c < d; c++) {
                double acc = 0.0;
                for (int f = 0; f < nb; f++)
                    acc += res[f][w] * E[((size_t)f * d + c) * FRAME_BATCH + w];
                o[c] = acc;
            }
        }
    }
}

/* frame_interior_d with d a constant for the usual d (its loops over
 * coordinates unrolled). */
static void frame_interior(const l1s_seq *s, const double *in, double *out, size_t lo, size_t hi,
                           double *work)
{
    switch (s->d) {
    case 2:
        frame_interior_d(s, 2, in, out, lo, hi, work);
        break;
    case 3:
        frame_interior_d(s, 3, in, out, lo, hi, work);
        break;
    default:
        frame_interior_d(s, s->d, in, out, lo, hi, work);
        break;
    }
}

/* Interior rows [lo, hi) (2 <= lo, hi <= n - 2) by the batched path of the
 * sequence's frame; 0 if it has none (the caller goes window by window). */
static int batch_interior(const l1s_seq *s, const double *in, double *out, size_t lo, size_t hi,
                          double *work)
{
    if (s->frame == L1S_FRAME_AXES || s->d == 1) {
        axes_interior(s, in, out, lo, hi);
        return 1;
    }
    if (s->d <= FRAME_BATCH_DMAX) {
        frame_interior(s, in, out, lo, hi, work);
        return 1;
    }
    return 0;
}

void l1s_order_step(const l1s_seq *s, const double *in, double *out, size_t lo, size_t hi,
                    double *work)
{
    size_t n = s->n, d = s->d;
    const double *v5[5];
    double du4[4];
    if (s->closed) {
        /* Knots 2..n-3 have windows that do not wrap: the open interior's. */
        size_t ilo = lo > 2 ? lo : 2, ihi = n > 2 && hi > n - 2 ? n - 2 : hi;
        int batched = ilo < ihi && batch_interior(s, in, out, ilo, ihi, work);
        for (size_t i = lo; i < hi; i++) {
            if (batched && i == ilo)
                i = ihi;
            if (i >= hi)
                break;
            closed_window(s, in, i, du4, v5);
            l1s_kernel_window(d, s->frame, du4, v5, out + i * d, NULL, work);
        }
        return;
    }
    if (n < 5) {
        /* One short window: rows outside [lo, hi) go to a scratch row. */
        double *scratch = work + L1S_KERNEL_SCRATCH(d);
        const double *v[4];
        double *o[4];
        for (size_t k = 0; k < n; k++) {
            v[k] = in + k * d;
            o[k] = (k >= lo && k < hi) ? out + k * d : scratch;
        }
        double buf4[4];
        l1s_kernel_short(n, d, s->frame, seq_steps(s, 0, n - 1 + (s->closed != 0), buf4), v, o,
                         work);
        return;
    }
    /* The interior in batches, the first and last two rows window by window. */
    size_t ilo = lo > 2 ? lo : 2, ihi = hi < n - 2 ? hi : n - 2;
    if (ilo < ihi && (s->frame == L1S_FRAME_AXES || d == 1 || d <= FRAME_BATCH_DMAX)) {
        window_rows(s, in, out, lo, ilo, work);
        batch_interior(s, in, out, ilo, ihi, work);
        window_rows(s, in, out, ihi, hi, work);
        return;
    }
    window_rows(s, in, out, lo, hi, work);
}
