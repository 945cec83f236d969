/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Arc length of the spline object, and parameters at given arc lengths
 * (sampling uniform in arc length).
 *
 * Per segment, the speed |dp/ds| is the norm of the hodograph, whose
 * Bernstein coefficients come straight from the row's differences. Each
 * coordinate's hodograph is evaluated in the Volk-Schumaker form (Horner in
 * s / (1 - s), or in (1 - s) / s past the middle): one pass of 2K steps
 * instead of de Casteljau's triangle, with the same kind of error bound.
 * All coordinates are brought to the segment's largest row exponent, so the
 * sums of squares neither overflow nor underflow and every length scales
 * exactly with the curve. The speeds are computed in vectors of four lanes,
 * each lane alone (so a node's speed does not depend on its neighbours),
 * and are asked for in batches: a segment's four quarter panels at once,
 * the two halves of a split, a panel and the next Newton iterate.
 *
 * d >= 2: adaptive Gauss-Kronrod (7, 15) quadrature with QUADPACK's error
 * estimate; a panel is accepted when the estimate is at most the
 * tolerance's share of the panel. On rough curves the actual errors measured
 * some 100 times below the tolerance.
 * Segments where only one coordinate moves, and every segment of a 1-D
 * curve, are exact instead: the length is the sum of |p(c_{k+1}) - p(c_k)|
 * over the pieces between the zeros c_k of the hodograph, which Bernstein
 * sign changes isolate (a quadrature of |p'| would have to resolve a kink
 * at every zero).
 *
 * The lengths of all segments and their compensated running sums form a
 * table, built by the worker team on first need and kept in the curve
 * (published with an atomic compare-and-swap, so concurrent first calls
 * stay safe). A parameter at arc length s: bisection in the table for the
 * segment, then a safeguarded Newton iteration on F(sigma) = length over
 * [0, sigma] from the linear guess, F updated by short quadratures between
 * iterates. Every result is a pure function of the curve and its own s, so
 * the team's size never changes a bit.
 */
#include <float.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "curve_internal.h"
#include "threads.h"

/* Gauss-Kronrod (7, 15) on [-1, 1]: Kronrod nodes (xgk[1], [3], [5] and 0
 * are the Gauss nodes) and weights, from QUADPACK's qk15. */
static const double xgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
static const double wgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

#define GK_MAX_DEPTH 48
#define GK_BUDGET 4096 /* panel splits per integral (pathological speeds) */
#define MAX_CRIT 96    /* critical points of one 1-D piece */

/* Tolerances outside this range are clamped: below it the quadrature's
 * rounding noise is larger than the tolerance. */
#define TOL_MIN 1e-15
#define TOL_MAX 1e-2

/* ---------------------------------------------------------------------- */
/* One segment's speed                                                     */

enum { GEOM_POINT, GEOM_LINE, GEOM_QUAD };

typedef struct seg_geom {
    int kind; /* GEOM_POINT (no motion), GEOM_LINE (one coordinate moves),
                 GEOM_QUAD */
    int m;    /* hodograph degree 2K */
    int e;    /* speeds and lengths are values times 2^e */
    size_t d; /* GEOM_QUAD: coordinates in g */
    double tol;
    /* GEOM_QUAD: d x (m + 1) binomial-weighted hodograph coefficients
     * C(m, i) h_i (caller's scratch). GEOM_LINE: h, the hodograph's
     * Bernstein coefficients, and w, the row's control points relative to
     * b_0. */
    double *g;
    double h[L1S_HERMITE_MAX_ROW];
    double w[L1S_HERMITE_MAX_ROW];
} seg_geom;

/* C(m, i), i = 0..m, by Pascal's rule: exact integers (m <= 32, every
 * value below 2^53), the values of the product formula without its
 * divisions. */
static void binomials(int m, double *c)
{
    c[0] = 1.0;
    for (int r = 1; r <= m; r++) {
        c[r] = 1.0;
        for (int i = r - 1; i >= 1; i--)
            c[i] += c[i - 1];
    }
}

/* Sets up segment seg; scratch holds d (2K + 1) doubles. */
static void geom_setup(seg_geom *sg, const l1s_curve *cv, size_t seg, double tol, double *scratch)
{
    size_t d = cv->d, width = (size_t)cv->deg + 1;
    int n = cv->deg, m = n - 1;
    const double *rows = cv->rows + seg * d * width;
    const int *re = cv->row_exp + seg * d;
    sg->m = m;
    sg->tol = tol;
    sg->g = scratch;
    int top = L1S_EXP_ZERO;
    size_t moving = 0, which = 0;
    for (size_t c = 0; c < d; c++) {
        const double *row = rows + c * width;
        int any = 0;
        for (int k = 1; k <= n; k++)
            any |= row[k] != 0.0;
        if (any) {
            moving++;
            which = c;
            top = re[c] > top ? re[c] : top;
        }
    }
    if (moving == 0) {
        sg->kind = GEOM_POINT;
        sg->e = 0;
        return;
    }
    sg->e = top;
    if (moving == 1) {
        const double *row = rows + which * width;
        sg->kind = GEOM_LINE;
        sg->w[0] = 0.0;
        for (int k = 1; k <= n; k++)
            sg->w[k] = row[k];
        for (int i = 0; i < n; i++)
            sg->h[i] = (double)n * (sg->w[i + 1] - sg->w[i]);
        return;
    }
    sg->kind = GEOM_QUAD;
    sg->d = d;
    double binom[L1S_HERMITE_MAX_ROW];
    binomials(m, binom);
    for (size_t c = 0; c < d; c++) {
        const double *row = rows + c * width;
        double *g = scratch + c * (size_t)(m + 1);
        int shift = re[c] - top;
        double prev = 0.0;
        for (int i = 0; i < n; i++) {
            double h = (double)n * (row[i + 1] - prev);
            prev = row[i + 1];
            g[i] = l1s_mul_pow2(binom[i] * h, shift);
        }
    }
}

/* Nodes per call of the vectorised speed loop, and per geom_speed call
 * (four Gauss-Kronrod panels and a spare). */
#define SPEED_LANES 32
#define GEOM_MAX_NODES 64

/* Four lanes in GCC's (and Clang's) vector extension: element-wise IEEE
 * operations, so each lane computes exactly what a scalar loop would, in
 * the same order (no contraction, -ffp-contract=off). One ymm a vector in
 * the AVX2 and AVX-512 clones, two xmm in the default one. */
typedef double speed_vec __attribute__((vector_size(4 * sizeof(double))));
#define SPEED_VEC 4

/* The body over nv vectors of four lanes (4 nv >= count; the lanes past
 * count compute a dummy node). nv is a constant at every call, so the
 * accumulators stay in registers, and the vectors are innermost: their
 * Horner chains are independent and overlap in the pipeline. A short call
 * (the Newton steps ask for one or two speeds) does not pay for more. */
static inline __attribute__((always_inline)) void
quad_speed_lanes(const seg_geom *sg, int count, const double *s, double *v, int low, const int nv)
{
    int m = sg->m;
    size_t d = sg->d;
    const speed_vec one = {1.0, 1.0, 1.0, 1.0};
    speed_vec t[SPEED_LANES / SPEED_VEC], pw[SPEED_LANES / SPEED_VEC], sum[SPEED_LANES / SPEED_VEC];
    for (int q = 0; q < nv; q++) {
        /* A whole vector in one load; the last, partial one from
         * registers (four scalar stores and a vector load would stall on
         * the store forwarding). */
        const double *sq = s + q * SPEED_VEC;
        int left = count - q * SPEED_VEC;
        speed_vec x;
        if (left >= SPEED_VEC)
            memcpy(&x, sq, sizeof x);
        else if (left > 0)
            x = (speed_vec){sq[0], left > 1 ? sq[1] : 0.25, left > 2 ? sq[2] : 0.25, 0.25};
        else
            x = 0.25 * one;
        speed_vec b = low ? one - x : x, p = one;
        t[q] = (low ? x : one - x) / b;
        for (int e = m; e; e >>= 1) {
            if (e & 1)
                p *= b;
            b *= b;
        }
        pw[q] = p;
        sum[q] = one - one;
    }
    for (size_t c = 0; c < d; c++) {
        const double *g = sg->g + c * (size_t)(m + 1);
        speed_vec acc[SPEED_LANES / SPEED_VEC] = {0};
        if (low) {
            for (int q = 0; q < nv; q++)
                acc[q] = one * g[m];
            for (int i = m - 1; i >= 0; i--)
                for (int q = 0; q < nv; q++)
                    acc[q] = acc[q] * t[q] + g[i];
        } else {
            for (int q = 0; q < nv; q++)
                acc[q] = one * g[0];
            for (int i = 1; i <= m; i++)
                for (int q = 0; q < nv; q++)
                    acc[q] = acc[q] * t[q] + g[i];
        }
        for (int q = 0; q < nv; q++)
            sum[q] += acc[q] * acc[q];
    }
    double out[SPEED_LANES], p[SPEED_LANES];
    for (int q = 0; q < nv; q++) {
        memcpy(out + q * SPEED_VEC, &sum[q], sizeof sum[q]);
        memcpy(p + q * SPEED_VEC, &pw[q], sizeof pw[q]);
    }
    for (int k = 0; k < nv * SPEED_VEC; k++)
        out[k] = p[k] * sqrt(out[k]);
    for (int k = 0; k < count; k++)
        v[k] = out[k];
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__) &&         \
    !defined(__SANITIZE_THREAD__)
/* Wider vectors where the CPU has them: every lane is computed alone, in
 * the same order, without contraction (-ffp-contract=off), so each clone
 * gives the same bits. Not under ThreadSanitizer: the clones' ifunc
 * resolver runs at relocation time, before the TSan runtime is up, and its
 * instrumentation crashes the process there. */
#define SPEED_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SPEED_CLONES
#endif

/*
 * The speed (times 2^-e) of a GEOM_QUAD segment at count <= SPEED_LANES
 * local variables s, all <= 1/2 (low) or all > 1/2: Horner in t = s / (1 -
 * s) on the coefficients from the top, or in (1 - s) / s from the bottom,
 * times (1 - s)^m or s^m. Every lane is computed alone (no reduction
 * across lanes), so the bits do not depend on the grouping.
 */
SPEED_CLONES
static void quad_speed(const seg_geom *sg, int count, const double *s, double *v, int low)
{
    if (count <= 4)
        quad_speed_lanes(sg, count, s, v, low, 1);
    else if (count <= 8)
        quad_speed_lanes(sg, count, s, v, low, 2);
    else if (count <= 16)
        quad_speed_lanes(sg, count, s, v, low, 4);
    else
        quad_speed_lanes(sg, count, s, v, low, 8);
}

/* quad_speed on any count, in calls of at most SPEED_LANES. */
static void quad_speed_all(const seg_geom *sg, int count, const double *s, double *v, int low)
{
    for (int k = 0; k < count; k += SPEED_LANES)
        quad_speed(sg, count - k < SPEED_LANES ? count - k : SPEED_LANES, s + k, v + k, low);
}

/* The speed (times 2^-e) at count <= GEOM_MAX_NODES local variables s. */
static void geom_speed(const seg_geom *sg, int count, const double *s, double *v)
{
    int m = sg->m;
    if (sg->kind == GEOM_POINT) {
        for (int k = 0; k < count; k++)
            v[k] = 0.0;
        return;
    }
    if (sg->kind == GEOM_LINE) {
        for (int k = 0; k < count; k++) {
            double w[L1S_HERMITE_MAX_ROW];
            memcpy(w, sg->h, (size_t)(m + 1) * sizeof(double));
            double r = 1.0 - s[k];
            for (int p = m; p >= 1; p--)
                l1s_hermite_level(p, r, s[k], w);
            v[k] = fabs(w[0]);
        }
        return;
    }
    int nlow = 0;
    for (int k = 0; k < count; k++)
        nlow += s[k] <= 0.5;
    if (nlow == count || nlow == 0) {
        quad_speed_all(sg, count, s, v, nlow == count);
        return;
    }
    /* Nodes on both sides of the middle: each side on its own. */
    double sl[GEOM_MAX_NODES], sh[GEOM_MAX_NODES], vl[GEOM_MAX_NODES], vh[GEOM_MAX_NODES];
    int il[GEOM_MAX_NODES], ih[GEOM_MAX_NODES], nl = 0, nh = 0;
    for (int k = 0; k < count; k++) {
        if (s[k] <= 0.5) {
            il[nl] = k;
            sl[nl++] = s[k];
        } else {
            ih[nh] = k;
            sh[nh++] = s[k];
        }
    }
    quad_speed_all(sg, nl, sl, vl, 1);
    quad_speed_all(sg, nh, sh, vh, 0);
    for (int k = 0; k < nl; k++)
        v[il[k]] = vl[k];
    for (int k = 0; k < nh; k++)
        v[ih[k]] = vh[k];
}

/* np <= 4 (7, 15) panels [a[p], b[p]], their speeds in one geom_speed
 * call (with nx <= 1 extra node x, whose speed goes to *vx): each panel's
 * Kronrod value and error estimate, QUADPACK's: with R the Kronrod
 * integral of |f - mean|, the estimate is R min(1, (200 |K15 - G7| /
 * R)^1.5), the 1.5 power expressing that the 15-point value is much
 * better than the 7-point one it is compared with wherever f is smooth on
 * the panel. Each panel's figures are those of a call on it alone. */
static void gk15_multi(const seg_geom *sg, int np, const double *a, const double *b, double *kron,
                       double *err, int nx, double x, double *vx)
{
    double s[GEOM_MAX_NODES], f[GEOM_MAX_NODES];
    for (int p = 0; p < np; p++) {
        double c = 0.5 * (a[p] + b[p]), hw = 0.5 * (b[p] - a[p]);
        double *sp = s + 15 * p;
        for (int k = 0; k < 7; k++) {
            sp[2 * k] = c - hw * xgk[k];
            sp[2 * k + 1] = c + hw * xgk[k];
        }
        sp[14] = c;
    }
    if (nx)
        s[15 * np] = x;
    /* Rounding is monotone, so a panel's nodes lie between its first two,
     * c -+ hw xgk[0]: whole panels are on one side of the middle. Panels
     * below it, then panels (and x) above it (a segment's quarters, the
     * halves of a split) go to the vector loop as they are; anything else
     * is sorted node by node. */
    int total = 15 * np + nx, split = 0, sorted = 1;
    if (sg->kind == GEOM_QUAD) {
        while (split < np && s[15 * split + 1] <= 0.5)
            split++;
        for (int p = split; p < np; p++)
            sorted &= s[15 * p] > 0.5;
        if (nx && x <= 0.5)
            sorted &= split == np;
        split = nx && x <= 0.5 ? total : 15 * split;
    }
    if (sg->kind == GEOM_QUAD && sorted) {
        quad_speed_all(sg, split, s, f, 1);
        quad_speed_all(sg, total - split, s + split, f + split, 0);
    } else {
        geom_speed(sg, total, s, f);
    }
    if (nx)
        *vx = f[15 * np];
    for (int p = 0; p < np; p++) {
        const double *fp = f + 15 * p;
        double hw = 0.5 * (b[p] - a[p]);
        double rk = wgk[7] * fp[14], rg = wg[3] * fp[14];
        for (int k = 0; k < 7; k++) {
            double pair = fp[2 * k] + fp[2 * k + 1];
            rk += wgk[k] * pair;
            if (k % 2 == 1)
                rg += wg[k / 2] * pair;
        }
        double mean = 0.5 * rk, asc = wgk[7] * fabs(fp[14] - mean);
        for (int k = 0; k < 7; k++)
            asc += wgk[k] * (fabs(fp[2 * k] - mean) + fabs(fp[2 * k + 1] - mean));
        asc *= hw;
        double e = fabs(rk - rg) * hw;
        if (asc != 0.0 && e != 0.0) {
            double r = 200.0 * e / asc;
            e = r < 1.0 ? asc * (r * sqrt(r)) : asc;
        }
        kron[p] = rk * hw;
        err[p] = e;
    }
}

static double gk_adapt(const seg_geom *sg, double a, double b, double kron, double err,
                       double tol_unit, int depth, long *budget)
{
    double mid = 0.5 * (a + b);
    if (err <= tol_unit * (b - a) || depth >= GK_MAX_DEPTH || *budget <= 0 || !(mid > a && mid < b))
        return kron;
    --*budget;
    double pa[2] = {a, mid}, pb[2] = {mid, b}, k[2], e[2];
    gk15_multi(sg, 2, pa, pb, k, e, 0, 0.0, NULL);
    return gk_adapt(sg, a, mid, k[0], e[0], tol_unit, depth + 1, budget) +
           gk_adapt(sg, mid, b, k[1], e[1], tol_unit, depth + 1, budget);
}

/* The line case: p(s) - b_0 in the row's units. */
static double line_pos(const seg_geom *sg, double s)
{
    double w[L1S_HERMITE_MAX_ROW];
    int n = sg->m + 1;
    memcpy(w, sg->w, (size_t)(n + 1) * sizeof(double));
    double r = 1.0 - s;
    for (int p = n; p >= 1; p--)
        l1s_hermite_level(p, r, s, w);
    return w[0];
}

/* The hodograph on [a, b] of [0, 1], in the local variable of [a, b]:
 * two de Casteljau subdivisions. */
static void restrict_to(const double *h, int m, double a, double b, double *out)
{
    double w[L1S_HERMITE_MAX_ROW];
    memcpy(w, h, (size_t)(m + 1) * sizeof(double));
    if (a > 0.0) {
        /* The right part of a split at a: the last point of each level. */
        double r = 1.0 - a;
        /* In place, de Casteljau leaves the right part's control points:
         * w[k] ends as the last point of level m - k. */
        for (int p = m; p >= 1; p--)
            l1s_hermite_level(p, r, a, w);
    }
    double t = a > 0.0 ? (b - a) / (1.0 - a) : b;
    if (t < 1.0) {
        /* The left part of a split at t: the first point of each level. */
        double q[L1S_HERMITE_MAX_ROW];
        double r = 1.0 - t;
        q[0] = w[0];
        for (int p = m; p >= 1; p--) {
            l1s_hermite_level(p, r, t, w);
            q[m - p + 1] = w[0];
        }
        memcpy(w, q, (size_t)(m + 1) * sizeof(double));
    }
    memcpy(out, w, (size_t)(m + 1) * sizeof(double));
}

static int sign_changes(const double *h, int m)
{
    int count = 0, prev = 0;
    for (int i = 0; i <= m; i++) {
        int sg = (h[i] > 0.0) - (h[i] < 0.0);
        if (sg != 0) {
            if (prev != 0 && sg != prev)
                count++;
            prev = sg;
        }
    }
    return count;
}

/* The polynomial with Bernstein coefficients h at t (de Casteljau). */
static double bern_at(const double *h, int m, double t)
{
    double w[L1S_HERMITE_MAX_ROW];
    memcpy(w, h, (size_t)(m + 1) * sizeof(double));
    double r = 1.0 - t;
    for (int p = m; p >= 1; p--)
        l1s_hermite_level(p, r, t, w);
    return w[0];
}

/* Zeros of the polynomial h (Bernstein on [lo, hi] of the outer variable)
 * into crit: a single sign change with opposite end signs brackets exactly
 * one zero, found by bisection; more are split at the middle. An extra
 * point never changes the sum of |p(c_{k+1}) - p(c_k)| over monotone
 * pieces, so the depth limit records the middle. */
static void isolate(const double *h, int m, double lo, double hi, int depth, double *crit, int *nc)
{
    if (*nc >= MAX_CRIT)
        return;
    int var = sign_changes(h, m);
    if (var == 0)
        return;
    if (var == 1 && h[0] != 0.0 && h[m] != 0.0) {
        /* A zero's error moves the length only to second order: bisect
         * down to 2^-40 of the piece. */
        double a = 0.0, b = 1.0;
        int neg = h[0] < 0.0;
        for (int it = 0; it < 40; it++) {
            double mid = 0.5 * (a + b);
            double v = bern_at(h, m, mid);
            if ((v < 0.0) == neg && v != 0.0)
                a = mid;
            else
                b = mid;
        }
        crit[(*nc)++] = lo + (hi - lo) * (0.5 * (a + b));
        return;
    }
    double mid = 0.5 * (lo + hi);
    if (depth >= 60 || !(mid > lo && mid < hi)) {
        crit[(*nc)++] = mid;
        return;
    }
    double left[L1S_HERMITE_MAX_ROW], right[L1S_HERMITE_MAX_ROW], w[L1S_HERMITE_MAX_ROW];
    memcpy(w, h, (size_t)(m + 1) * sizeof(double));
    left[0] = w[0];
    right[m] = w[m];
    for (int p = m; p >= 1; p--) {
        l1s_hermite_level(p, 0.5, 0.5, w);
        left[m - p + 1] = w[0];
        right[p - 1] = w[p - 1];
    }
    isolate(left, m, lo, mid, depth + 1, crit, nc);
    isolate(right, m, mid, hi, depth + 1, crit, nc);
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* Exact length over [a, b] of a line segment: sum of |Delta p| between the
 * hodograph's zeros. */
static double line_length(const seg_geom *sg, double a, double b)
{
    double h[L1S_HERMITE_MAX_ROW], crit[MAX_CRIT + 2];
    restrict_to(sg->h, sg->m, a, b, h);
    int nc = 0;
    crit[0] = a;
    isolate(h, sg->m, a, b, 0, crit + 1, &nc);
    qsort(crit + 1, (size_t)nc, sizeof(double), cmp_double);
    crit[nc + 1] = b;
    double sum = 0.0, prev = line_pos(sg, a);
    for (int k = 1; k <= nc + 1; k++) {
        double x = crit[k] < a ? a : crit[k] > b ? b : crit[k];
        double p = line_pos(sg, x);
        sum += fabs(p - prev);
        prev = p;
    }
    return sum;
}

/* Length (times 2^-e) over [a, b] of [0, 1]. tol_abs > 0: that absolute
 * tolerance (times 2^-e); else sg->tol relative to the piece's length.
 * nx = 1: also the speed at x, into *vx (with the panel's nodes where
 * there is a panel). */
static double geom_length_x(const seg_geom *sg, double a, double b, double tol_abs, int nx,
                            double x, double *vx)
{
    if (sg->kind == GEOM_QUAD && b > a) {
        double kron, err;
        gk15_multi(sg, 1, &a, &b, &kron, &err, nx, x, vx);
        double tol = tol_abs > 0.0 ? tol_abs : sg->tol * fabs(kron);
        long budget = GK_BUDGET;
        return gk_adapt(sg, a, b, kron, err, tol / (b - a), 0, &budget);
    }
    if (nx)
        geom_speed(sg, 1, &x, vx);
    if (!(b > a) || sg->kind == GEOM_POINT)
        return 0.0;
    return line_length(sg, a, b);
}

static double geom_length(const seg_geom *sg, double a, double b, double tol_abs)
{
    return geom_length_x(sg, a, b, tol_abs, 0, 0.0, NULL);
}

/* ---------------------------------------------------------------------- */
/* The length table                                                        */

typedef struct ksum {
    double s, c;
} ksum;

/* Neumaier's compensated sum: long curves add millions of segment lengths. */
static void ksum_add(ksum *k, double x)
{
    double t = k->s + x;
    k->c += fabs(k->s) >= fabs(x) ? (k->s - t) + x : (x - t) + k->s;
    k->s = t;
}

static double ksum_value(const ksum *k)
{
    return k->s + k->c;
}

static double tol_of(const l1s_curve *cv)
{
    return cv->length_tol;
}

/* Scratch for geom_setup: d (2K + 1) doubles. */
static double *geom_scratch(const l1s_curve *cv, double *local, size_t local_size)
{
    size_t need = cv->d * (size_t)cv->deg;
    return need <= local_size ? local : malloc(need * sizeof(double));
}

/* The length of whole segment seg, a pure function of the segment: the sum
 * of its quarters, each adaptive with the tolerance's share of the whole.
 * parts (3 doubles, may be NULL) receives the lengths from the segment's
 * start to s = 1/4, 1/2 and 3/4, so that a parameter at a given length
 * starts within an eighth of the segment. */
static double full_length(const l1s_curve *cv, size_t seg, double *scratch, double *parts)
{
    seg_geom sg;
    geom_setup(&sg, cv, seg, tol_of(cv), scratch);
    double q[4] = {0.0, 0.0, 0.0, 0.0};
    if (sg.kind == GEOM_LINE) {
        for (int j = 0; j < 4; j++)
            q[j] = line_length(&sg, 0.25 * j, 0.25 * (j + 1));
    } else if (sg.kind == GEOM_QUAD) {
        static const double qa[4] = {0.0, 0.25, 0.5, 0.75}, qb[4] = {0.25, 0.5, 0.75, 1.0};
        double kron[4], err[4], est = 0.0;
        gk15_multi(&sg, 4, qa, qb, kron, err, 0, 0.0, NULL);
        for (int j = 0; j < 4; j++)
            est += kron[j];
        double tol_unit = sg.tol * fabs(est);
        for (int j = 0; j < 4; j++) {
            long budget = GK_BUDGET;
            q[j] = gk_adapt(&sg, 0.25 * j, 0.25 * (j + 1), kron[j], err[j], tol_unit, 0, &budget);
        }
    }
    double f1 = q[0], f2 = f1 + q[1], f3 = f2 + q[2], total = f3 + q[3];
    if (parts) {
        parts[0] = l1s_mul_pow2(f1, sg.e);
        parts[1] = l1s_mul_pow2(f2, sg.e);
        parts[2] = l1s_mul_pow2(f3, sg.e);
    }
    return l1s_mul_pow2(total, sg.e);
}

/* Length over [a, b] of segment seg (0 <= a <= b <= 1). */
static double piece_length(const l1s_curve *cv, size_t seg, double a, double b, double *scratch)
{
    if (a == 0.0 && b == 1.0)
        return full_length(cv, seg, scratch, NULL);
    seg_geom sg;
    geom_setup(&sg, cv, seg, tol_of(cv), scratch);
    return l1s_mul_pow2(geom_length(&sg, a, b, 0.0), sg.e);
}

/* body(ctx, c, scratch) for the chunks c of [0, nc) on a team of `team`
 * threads, each with its geometry scratch; dynamic: rough segments need
 * more panels than smooth ones. -1 when a scratch could not be had. */
typedef void (*chunk_fn)(void *ctx, size_t c, double *scratch);

static int each_chunk(const l1s_curve *cv, size_t nc, int team, chunk_fn body, void *ctx)
{
    atomic_int nomem; /* shared, not a reduction (see l1s_curve_from_derivs) */
    atomic_init(&nomem, 0);
    l1s_gomp_sync_release();
#pragma omp parallel num_threads(team) if (team > 1)
    {
        l1s_gomp_sync_acquire();
        double local[3 * L1S_HERMITE_MAX_ROW];
        double *scratch = geom_scratch(cv, local, sizeof local / sizeof local[0]);
        if (!scratch)
            atomic_store_explicit(&nomem, 1, memory_order_relaxed);
#pragma omp for schedule(dynamic, 1) nowait
        for (size_t c = 0; c < nc; c++)
            if (scratch)
                body(ctx, c, scratch);
        if (scratch != local)
            free(scratch);
        l1s_gomp_sync_release();
    }
    l1s_gomp_sync_acquire();
    return atomic_load(&nomem) ? -1 : 0;
}

#define TABLE_CHUNK 512

typedef struct table_job {
    const l1s_curve *cv;
    double *len, *part;
} table_job;

static void table_chunk(void *ctx, size_t c, double *scratch)
{
    const table_job *j = ctx;
    size_t nseg = j->cv->nseg;
    size_t hi = (c + 1) * TABLE_CHUNK < nseg ? (c + 1) * TABLE_CHUNK : nseg;
    for (size_t i = c * TABLE_CHUNK; i < hi; i++)
        j->len[i] = full_length(j->cv, i, scratch, j->part + 3 * i);
}

static l1s_status get_table(const l1s_curve *cv, const l1s_length_table **out)
{
    l1s_curve *mut = (l1s_curve *)cv; /* only the atomic cache is written */
    l1s_length_table *lt = atomic_load_explicit(&mut->lengths, memory_order_acquire);
    if (lt) {
        *out = lt;
        return L1S_OK;
    }
    size_t nseg = cv->nseg;
    lt = malloc(sizeof *lt);
    double *len = malloc(nseg * sizeof(double));
    double *cum = malloc((nseg + 1) * sizeof(double));
    double *part = l1s_curve_alloc(3 * nseg * sizeof(double));
    if (!lt || !len || !cum || !part) {
        free(lt);
        free(len);
        free(cum);
        free(part);
        return L1S_ERR_NOMEM;
    }
    lt->tol = cv->length_tol;
    lt->len = len;
    lt->cum = cum;
    lt->part = part;
    size_t nc = (nseg + TABLE_CHUNK - 1) / TABLE_CHUNK;
    table_job job = {cv, len, part};
    if (each_chunk(cv, nc, l1s_curve_team(nseg * 8), table_chunk, &job) < 0) {
        free(len);
        free(cum);
        free(part);
        free(lt);
        return L1S_ERR_NOMEM;
    }
    ksum k = {0.0, 0.0};
    cum[0] = 0.0;
    for (size_t i = 0; i < nseg; i++) {
        ksum_add(&k, len[i]);
        cum[i + 1] = ksum_value(&k);
    }
    l1s_length_table *expected = NULL;
    if (!atomic_compare_exchange_strong_explicit(&mut->lengths, &expected, lt, memory_order_acq_rel,
                                                 memory_order_acquire)) {
        /* Another thread published the same table first. */
        free(len);
        free(cum);
        free(part);
        free(lt);
        lt = expected;
    }
    *out = lt;
    return L1S_OK;
}

l1s_status l1s_curve_length_tol(l1s_curve *curve, double rel_tol)
{
    if (!curve)
        return L1S_ERR_NULL;
    if (!(rel_tol >= 0.0) || !isfinite(rel_tol))
        return L1S_ERR_ARG;
    double tol = rel_tol == 0.0      ? L1S_LENGTH_TOL_DEFAULT
                 : rel_tol < TOL_MIN ? TOL_MIN
                 : rel_tol > TOL_MAX ? TOL_MAX
                                     : rel_tol;
    if (tol == curve->length_tol)
        return L1S_OK;
    l1s_length_table *lt = atomic_exchange(&curve->lengths, NULL);
    if (lt) {
        free(lt->len);
        free(lt->cum);
        free(lt->part);
        free(lt);
    }
    curve->length_tol = tol;
    return L1S_OK;
}

/* ---------------------------------------------------------------------- */
/* Length between parameters                                               */

/* Spans over more segments than this use (and build) the table. */
#define SPAN_TABLE_MIN 64

/* Length between x0 <= x1, both in [start, end]. */
static l1s_status span_length(const l1s_curve *cv, double x0, double x1, double *out)
{
    size_t i0 = l1s_curve_find_seg(cv, x0, 0), i1 = l1s_curve_find_seg(cv, x1, i0);
    double s0 = l1s_curve_local_s(cv, i0, x0), s1 = l1s_curve_local_s(cv, i1, x1);
    double local[3 * L1S_HERMITE_MAX_ROW];
    double *scratch = geom_scratch(cv, local, sizeof local / sizeof local[0]);
    if (!scratch)
        return L1S_ERR_NOMEM;
    const l1s_length_table *lt = NULL;
    l1s_status st = L1S_OK;
    if (i1 > i0 + SPAN_TABLE_MIN)
        st = get_table(cv, &lt);
    if (st == L1S_OK) {
        if (i0 == i1) {
            *out = piece_length(cv, i0, s0, s1, scratch);
        } else {
            ksum k = {0.0, 0.0};
            ksum_add(&k, piece_length(cv, i0, s0, 1.0, scratch));
            for (size_t i = i0 + 1; i < i1; i++)
                ksum_add(&k, lt ? lt->len[i] : full_length(cv, i, scratch, NULL));
            ksum_add(&k, piece_length(cv, i1, 0.0, s1, scratch));
            *out = ksum_value(&k);
        }
    }
    if (scratch != local)
        free(scratch);
    return st;
}

l1s_status l1s_curve_length(const l1s_curve *curve, double t0, double t1, double *length)
{
    if (!curve || !length)
        return L1S_ERR_NULL;
    double x0, x1;
    if (!l1s_curve_map_param(curve, t0, &x0) || !l1s_curve_map_param(curve, t1, &x1))
        return L1S_ERR_DOMAIN;
    if (!(t0 <= t1))
        return L1S_ERR_ARG;
    if (!curve->closed)
        return span_length(curve, t0, t1, length);
    double a = curve->u[0], b = curve->u[curve->nseg], period = b - a;
    double span = t1 - t0;
    if (!isfinite(span))
        return L1S_ERR_DOMAIN;
    /* Whole periods, then the rest from x0 forward (across the seam if it
     * must). */
    double full = floor(span / period);
    double rest = span - full * period;
    if (rest < 0.0) {
        full -= 1.0;
        rest += period;
    } else if (rest >= period) {
        full += 1.0;
        rest -= period;
    }
    ksum k = {0.0, 0.0};
    double part;
    l1s_status st;
    if (full > 0.0) {
        const l1s_length_table *lt;
        if ((st = get_table(curve, &lt)) != L1S_OK)
            return st;
        ksum_add(&k, full * lt->cum[curve->nseg]);
    }
    double stop = x0 + rest;
    if (stop <= b) {
        if ((st = span_length(curve, x0, stop, &part)) != L1S_OK)
            return st;
        ksum_add(&k, part);
    } else {
        if ((st = span_length(curve, x0, b, &part)) != L1S_OK)
            return st;
        ksum_add(&k, part);
        if ((st = span_length(curve, a, fmin(a + (stop - b), b), &part)) != L1S_OK)
            return st;
        ksum_add(&k, part);
    }
    *length = ksum_value(&k);
    return L1S_OK;
}

/* ---------------------------------------------------------------------- */
/* Parameters at arc lengths                                               */

/* The local variable in segment seg where the length from the segment's
 * start is goal (absolute units, 0 <= goal <= seg_len; parts: the table's
 * lengths to the quarters). */
static double solve_in_segment(const l1s_curve *cv, size_t seg, double goal, double seg_len,
                               const double *parts, double *scratch)
{
    seg_geom sg;
    geom_setup(&sg, cv, seg, tol_of(cv), scratch);
    if (sg.kind == GEOM_POINT)
        return 0.0;
    double total = l1s_mul_pow2(seg_len, -sg.e), g = l1s_mul_pow2(goal, -sg.e);
    if (!(total > 0.0) || !(g > 0.0))
        return 0.0;
    if (g >= total)
        return 1.0;
    double tol = sg.tol * total, tol_int = 0.1 * tol;
    /* The quarter holding the goal brackets it; the linear guess in it, and
     * its F from the nearer end of the quarter. */
    double fq[5] = {0.0, l1s_mul_pow2(parts[0], -sg.e), l1s_mul_pow2(parts[1], -sg.e),
                    l1s_mul_pow2(parts[2], -sg.e), total};
    int j = 0;
    while (j < 3 && fq[j + 1] <= g)
        j++;
    double lo = 0.25 * j, hi = 0.25 * (j + 1);
    double span = fq[j + 1] - fq[j];
    double s = span > 0.0 ? lo + 0.25 * ((g - fq[j]) / span) : lo;
    s = s < lo ? lo : s > hi ? hi : s;
    if (span > 0.0) {
        /* A better start: the cubic Hermite model of F on the quarter from
         * F and the speed at its ends, inverted by a few Newton steps on
         * the model (no quadrature). Only the start: the iteration below
         * is on the true F. */
        double ends[2] = {lo, hi}, v[2];
        geom_speed(&sg, 2, ends, v);
        double h0 = 0.25 * v[0] / span, h1 = 0.25 * v[1] / span, y = (g - fq[j]) / span;
        double x = (s - lo) * 4.0;
        for (int it = 0; it < 4; it++) {
            /* H(x) = (h0 + h1 - 2) x^3 + (3 - 2 h0 - h1) x^2 + h0 x. */
            double a3 = h0 + h1 - 2.0, a2 = 3.0 - 2.0 * h0 - h1;
            double hx = ((a3 * x + a2) * x + h0) * x, dh = (3.0 * a3 * x + 2.0 * a2) * x + h0;
            if (!(dh > 0.0))
                break;
            double xn = x - (hx - y) / dh;
            if (!(xn >= 0.0 && xn <= 1.0))
                break;
            x = xn;
        }
        s = lo + 0.25 * x;
        s = s < lo ? lo : s > hi ? hi : s;
    }
    /* The speed at each iterate comes with the nodes of the panel that
     * reaches it (one vector call instead of two). */
    double f, vs;
    if (s - lo <= hi - s)
        f = fq[j] + geom_length_x(&sg, lo, s, tol_int, 1, s, &vs);
    else
        f = fq[j + 1] - geom_length_x(&sg, s, hi, tol_int, 1, s, &vs);
    for (int it = 0; it < 100; it++) {
        double r = f - g;
        if (fabs(r) <= tol)
            break;
        if (r < 0.0)
            lo = s;
        else
            hi = s;
        if (!(hi - lo > 4.0 * DBL_EPSILON))
            break;
        double v = vs;
        double sn = v > 0.0 ? s - r / v : 0.5 * (lo + hi);
        if (!(sn > lo && sn < hi))
            sn = 0.5 * (lo + hi);
        f += sn > s ? geom_length_x(&sg, s, sn, tol_int, 1, sn, &vs)
                    : -geom_length_x(&sg, sn, s, tol_int, 1, sn, &vs);
        s = sn;
    }
    return s;
}

/* The parameter at arc length r (0 <= r <= total) with the table lt. */
static double param_at(const l1s_curve *cv, const l1s_length_table *lt, double r, double *scratch)
{
    size_t nseg = cv->nseg;
    const double *cum = lt->cum;
    /* The largest i < nseg with cum[i] <= r. */
    size_t lo = 0, hi = nseg - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo + 1) / 2;
        if (cum[mid] <= r)
            lo = mid;
        else
            hi = mid - 1;
    }
    double goal = r - cum[lo];
    double len = lt->len[lo];
    goal = goal < 0.0 ? 0.0 : goal > len ? len : goal;
    double s = solve_in_segment(cv, lo, goal, len, lt->part + 3 * lo, scratch);
    return l1s_curve_param_at(cv, lo, s);
}

/* Maps s to [0, total] (closed: modulo the total); 0 if out of the domain. */
static int map_length(const l1s_curve *cv, double total, double s, double *r)
{
    if (!isfinite(s))
        return 0;
    if (!cv->closed) {
        if (!(s >= 0.0 && s <= total))
            return 0;
        *r = s;
        return 1;
    }
    if (!(total > 0.0)) {
        *r = 0.0;
        return 1;
    }
    double x = fmod(s, total);
    if (x < 0.0)
        x += total;
    *r = x < total ? x : 0.0;
    return 1;
}

/* Parameters at arc lengths s[k0..k1); 0 or the failing index + 1. */
static size_t params_range(const l1s_curve *cv, const l1s_length_table *lt, size_t k0, size_t k1,
                           const double *s, double *t, double *scratch)
{
    double total = lt->cum[cv->nseg];
    for (size_t k = k0; k < k1; k++) {
        double r;
        if (!map_length(cv, total, s[k], &r))
            return k + 1;
        if (!(total > 0.0) || r == 0.0)
            t[k] = cv->u[0];
        else if (!cv->closed && r == total)
            t[k] = cv->u[cv->nseg];
        else
            t[k] = param_at(cv, lt, r, scratch);
    }
    return 0;
}

static void note_bad(atomic_size_t *first, size_t k)
{
    size_t cur = atomic_load_explicit(first, memory_order_relaxed);
    while (k < cur && !atomic_compare_exchange_weak_explicit(first, &cur, k, memory_order_relaxed,
                                                             memory_order_relaxed)) {
    }
}

#define PARAM_CHUNK 256

typedef struct params_job {
    const l1s_curve *cv;
    const l1s_length_table *lt;
    size_t count;
    const double *s;
    double *t;
    atomic_size_t *first;
} params_job;

static void params_chunk(void *ctx, size_t c, double *scratch)
{
    const params_job *j = ctx;
    size_t lo = c * PARAM_CHUNK, hi = lo + PARAM_CHUNK < j->count ? lo + PARAM_CHUNK : j->count;
    size_t f = params_range(j->cv, j->lt, lo, hi, j->s, j->t, scratch);
    if (f)
        note_bad(j->first, f - 1);
}

static l1s_status params_at(const l1s_curve *cv, const l1s_length_table *lt, size_t count,
                            const double *s, double *t, size_t *bad_index)
{
    atomic_size_t first;
    atomic_init(&first, SIZE_MAX);
    size_t nc = (count + PARAM_CHUNK - 1) / PARAM_CHUNK;
    params_job job = {cv, lt, count, s, t, &first};
    if (each_chunk(cv, nc, l1s_curve_team(count * 16), params_chunk, &job) < 0)
        return L1S_ERR_NOMEM;
    size_t k = atomic_load(&first);
    if (k != SIZE_MAX) {
        if (bad_index)
            *bad_index = k;
        return L1S_ERR_DOMAIN;
    }
    return L1S_OK;
}

l1s_status l1s_curve_param_at_length(const l1s_curve *curve, size_t count, const double *s,
                                     double *t, size_t *bad_index)
{
    if (!curve)
        return L1S_ERR_NULL;
    if (count == 0)
        return L1S_OK;
    if (!s || !t)
        return L1S_ERR_NULL;
    const l1s_length_table *lt;
    l1s_status st = get_table(curve, &lt);
    if (st != L1S_OK)
        return st;
    return params_at(curve, lt, count, s, t, bad_index);
}

/* ---------------------------------------------------------------------- */
/* Sampling                                                                */

static l1s_status sample_arclength(const l1s_curve *cv, size_t count, double *t_out)
{
    const l1s_length_table *lt;
    l1s_status st = get_table(cv, &lt);
    if (st != L1S_OK)
        return st;
    double total = lt->cum[cv->nseg];
    double a = cv->u[0], b = cv->u[cv->nseg];
    size_t den = cv->closed ? count : count - 1;
    if (!(total > 0.0) || !isfinite(total)) {
        /* A curve of zero length (all knots equal), or one whose length
         * overflows: uniform in parameter. */
        for (size_t j = 0; j < count; j++)
            t_out[j] = a + (b - a) * (double)j / (double)den;
        if (!cv->closed)
            t_out[count - 1] = b;
        return L1S_OK;
    }
    /* The targets go into t_out first, then are replaced in place (each
     * element is read before it is written, by the same worker). */
    for (size_t j = 0; j < count; j++) {
        double target = total * ((double)j / (double)den);
        t_out[j] = target < total ? target : total;
    }
    st = params_at(cv, lt, count, t_out, t_out, NULL);
    if (st != L1S_OK)
        return st;
    t_out[0] = a;
    if (!cv->closed)
        t_out[count - 1] = b;
    else if (t_out[count - 1] >= b)
        t_out[count - 1] = nextafter(b, a);
    return L1S_OK;
}

l1s_status l1s_curve_sample(const l1s_curve *curve, size_t count, l1s_sample_by by, double *t_out)
{
    if (!curve || !t_out)
        return L1S_ERR_NULL;
    if (by != L1S_BY_PARAM && by != L1S_BY_ARCLENGTH)
        return L1S_ERR_ARG;
    if (count < (curve->closed ? 1u : 2u))
        return L1S_ERR_ARG;
    if (by == L1S_BY_ARCLENGTH)
        return sample_arclength(curve, count, t_out);
    double a = curve->u[0], b = curve->u[curve->nseg];
    size_t den = curve->closed ? count : count - 1;
    for (size_t j = 0; j < count; j++)
        t_out[j] = fmin(a + (b - a) * (double)j / (double)den, b);
    if (!curve->closed)
        t_out[count - 1] = b;
    return L1S_OK;
}
