/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The spline object: an immutable chain of Hermite segments (hermite.h) with
 * evaluation and curvature (arc length and sampling: curve_length.c).
 * Nothing in a built curve is written again except its lazily built length
 * table (published atomically), so concurrent evaluation needs no locking;
 * the "sorted input" guess of l1s_curve_eval lives on the caller's stack.
 *
 * Building and evaluating many parameters run on an OpenMP team
 * (l1s_default_threads() workers). Every output value is a pure function of
 * the curve and its own parameter, so the team's size and schedule never
 * change a bit.
 */
/* madvise and MADV_HUGEPAGE (Linux) are outside POSIX. */
#define _DEFAULT_SOURCE 1 // NOLINT(bugprone-reserved-identifier): glibc's feature macro

#include <float.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "curve_internal.h"
#include "fit.h"
#include "threads.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

int l1s_curve_team(size_t count)
{
    if (count < L1S_CURVE_PAR_MIN)
        return 1;
    int t = l1s_default_threads();
    size_t most = count / (L1S_CURVE_PAR_MIN / 4);
    t = t < 1 ? 1 : (size_t)t > most ? (int)most : t;
    /* libgomp aborts when it cannot start a team's thread: ask first. */
    return t > 1 ? l1s_threads_available(t) : 1;
}

/* Arrays of this size and above are aligned to 2 MiB and marked for
 * transparent huge pages: first-touch page faults of 4 KiB pages were most
 * of the time of building a curve (one fault per 4 KiB, about 0.5 s for the
 * 200 MiB of a 1e6-point curve in R^3 at K = 2, on the development VM).
 * From one huge page up, in whole huge pages: with a threshold of 8 MiB
 * and the exact size, the parameters, steps, exponents and grid of that
 * curve (4-8 MB each) and the arrays' last partial pages still took about
 * 8000 faults a build. */
#define HUGE_MIN ((size_t)2 << 20)
#define HUGE_ALIGN ((size_t)2 << 20)

void *l1s_curve_alloc(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= HUGE_MIN && bytes <= SIZE_MAX - HUGE_ALIGN) {
        /* Whole huge pages: the last one, partly used, would otherwise
         * reach past the mapping and fault in 4 KiB at a time. */
        size_t whole = (bytes + HUGE_ALIGN - 1) & ~(HUGE_ALIGN - 1);
        void *p = NULL;
        if (posix_memalign(&p, HUGE_ALIGN, whole) != 0)
            return NULL;
        (void)madvise(p, whole, MADV_HUGEPAGE); /* advice only: ignore failure */
        return p;
    }
#endif
    return malloc(bytes ? bytes : 1);
}

/* Items per task of the parallel loops: small enough to balance, large
 * enough that each task's first touch covers whole pages. */
#define CHUNK 2048

static size_t chunks_of(size_t count)
{
    return (count + CHUNK - 1) / CHUNK;
}

void l1s_curve_free(l1s_curve *curve)
{
    if (!curve)
        return;
    l1s_length_table *lt = atomic_load_explicit(&curve->lengths, memory_order_acquire);
    if (lt) {
        free(lt->len);
        free(lt->cum);
        free(lt->part);
        free(lt);
    }
    free(curve->u);
    free(curve->inv_du);
    free(curve->du_exp);
    free(curve->derivs);
    free(curve->rows);
    free(curve->row_exp);
    free(curve->grid);
    free(curve);
}

/* Rows of segments lo..hi-1 from the knots' parameters u and D^0..D^K in
 * derivs (the caller's arrays or the curve's own: the same values).
 * Inlined with a constant order (build_rows), which unrolls the row's
 * loops; the operations and their order are the same for every order. */
static L1S_HERMITE_INLINE void build_rows_k(l1s_curve *cv, int order, const double *w,
                                            const double *u, const double *derivs, size_t lo,
                                            size_t hi)
{
    size_t n = cv->n, d = cv->d, block = n * d, width = (size_t)cv->deg + 1;
    double *rows = cv->rows;
    int *row_exp = cv->row_exp;
    for (size_t i = lo; i < hi; i++) {
        size_t j = i + 1 == n ? 0 : i + 1;
        int q;
        double m = l1s_split_diff(u[i], i + 1 == n ? cv->u[n] : u[i + 1], &q);
        double fpow[L1S_MAX_ORDER + 1];
        l1s_hermite_powers(order, m, fpow);
        cv->inv_du[i] = 1.0 / m;
        cv->du_exp[i] = q;
        for (size_t c = 0; c < d; c++)
            row_exp[i * d + c] =
                l1s_hermite_row(order, w, fpow, q, derivs + i * d + c, derivs + j * d + c, block,
                                rows + (i * d + c) * width);
    }
}

static void build_rows(l1s_curve *cv, const double *w, const double *u, const double *derivs,
                       size_t lo, size_t hi)
{
    switch (cv->order) {
    case 1:
        build_rows_k(cv, 1, w, u, derivs, lo, hi);
        break;
    case 2:
        build_rows_k(cv, 2, w, u, derivs, lo, hi);
        break;
    case 3:
        build_rows_k(cv, 3, w, u, derivs, lo, hi);
        break;
    default:
        build_rows_k(cv, cv->order, w, u, derivs, lo, hi);
    }
}

/* The bucket edge g of the lookup grid over [a, b]. */
static double grid_edge(const l1s_curve *cv, double a, double b, size_t g)
{
    return g == cv->nseg ? b : a + (b - a) * ((double)g / (double)cv->nseg);
}

/* Grid entries g0..g1-1: grid[g] is the largest seg < nseg with u[seg] <=
 * edge g (0 if none), so bucket g's parameters lie in segments
 * grid[g]..grid[g+1]. u: the knots' parameters (u[0..nseg-1] are read),
 * a = u[0] and b the end. */
static void build_grid(l1s_curve *cv, const double *u, double a, double b, size_t g0, size_t g1)
{
    size_t last = cv->nseg - 1;
    double e = grid_edge(cv, a, b, g0);
    size_t lo = 0, hi = last; /* the largest seg <= last with u[seg] <= e */
    while (lo < hi) {
        size_t mid = lo + (hi - lo + 1) / 2;
        if (u[mid] <= e)
            lo = mid;
        else
            hi = mid - 1;
    }
    size_t seg = lo;
    for (size_t g = g0; g < g1; g++) {
        e = grid_edge(cv, a, b, g);
        while (seg < last && u[seg + 1] <= e)
            seg++;
        cv->grid[g] = seg;
    }
}

/* Copies x[0..count) to y and returns 1 if every value is finite. On the
 * bits, so that the loop vectorises: a double is infinite or NaN when its
 * exponent field is all ones, and only then does adding 1 to the field
 * carry into the sign bit. */
static int copy_finite(double *restrict y, const double *restrict x, size_t count)
{
    const uint64_t field = (uint64_t)0x7ff << 52, one = (uint64_t)1 << 52;
    uint64_t acc = 0;
    for (size_t i = 0; i < count; i++) {
        uint64_t b;
        memcpy(&b, x + i, sizeof b);
        memcpy(y + i, &b, sizeof b);
        acc |= (b & field) + one;
    }
    return (acc >> 63) == 0;
}

/* What a task of l1s_curve_from_derivs found wrong in the caller's data. */
enum { BAD_U_FINITE = 1, BAD_U_ORDER = 2, BAD_DERIVS = 4 };

/* The caller's data of segments lo..hi-1 (l1s_curve_from_derivs): checks
 * the parameters u[lo..hi] of these segments (finite, increasing; u[n] is
 * the curve's end, already checked) and copies and checks knots lo..khi-1
 * of every block (khi = hi, and n for the last task of an open curve), so
 * that each part of the curve's arrays is first touched by the worker that
 * builds the rows next to it. Returns the BAD_ flags. */
static int take_knots(l1s_curve *cv, const double *u, const double *derivs, size_t lo, size_t hi)
{
    size_t n = cv->n, d = cv->d, block = n * d, khi = hi == cv->nseg ? n : hi;
    size_t top = hi < n ? hi : n - 1; /* closed: the last segment ends at u[n] */
    int inc = top == hi || cv->u[n] > u[n - 1];
    for (size_t i = lo; i < top; i++)
        inc &= u[i + 1] > u[i];
    int bad =
        (copy_finite(cv->u + lo, u + lo, khi - lo) ? 0 : BAD_U_FINITE) | (inc ? 0 : BAD_U_ORDER);
    for (size_t j = 0; j <= (size_t)cv->order; j++) {
        size_t o = j * block + lo * d;
        if (!copy_finite(cv->derivs + o, derivs + o, (khi - lo) * d))
            bad |= BAD_DERIVS;
    }
    return bad;
}

/* The curve's fixed fields, with u (n + 1 doubles, u[n] unset) and derivs
 * (K + 1 blocks of n x d) taken over; NULL without memory (then u and
 * derivs are freed). Sizes were checked against overflow. */
static l1s_curve *curve_new(size_t n, size_t d, int order, int closed, double *u, double period_end,
                            double *derivs)
{
    l1s_curve *cv = calloc(1, sizeof *cv);
    if (!cv || !u || !derivs) {
        free(cv);
        free(u);
        free(derivs);
        return NULL;
    }
    cv->n = n;
    cv->d = d;
    cv->nseg = closed ? n : n - 1;
    cv->order = order;
    cv->closed = closed != 0;
    cv->deg = 2 * order + 1;
    cv->u = u;
    cv->derivs = derivs;
    cv->length_tol = L1S_LENGTH_TOL_DEFAULT;
    atomic_init(&cv->lengths, NULL);
    size_t width = (size_t)cv->deg + 1, nseg = cv->nseg;
    /* Not touched here: the workers that fill them fault their pages in. */
    cv->inv_du = l1s_curve_alloc(nseg * sizeof(double));
    cv->du_exp = l1s_curve_alloc(nseg * sizeof(int));
    cv->rows = l1s_curve_alloc(nseg * d * width * sizeof(double));
    cv->row_exp = l1s_curve_alloc(nseg * d * sizeof(int));
    cv->grid = l1s_curve_alloc((nseg + 1) * sizeof(size_t));
    if (!cv->inv_du || !cv->du_exp || !cv->rows || !cv->row_exp || !cv->grid) {
        l1s_curve_free(cv);
        return NULL;
    }
    /* u[n]: the end (closed: of the period). Written before any worker
     * reads it. */
    cv->u[n] = closed ? period_end : NAN;
    return cv;
}

/*
 * Builds the rows and the grid of cv over the team, in one pass over the
 * data. src_u == NULL: cv->u and cv->derivs hold checked data (a fit's).
 * Else they are untouched memory, and each task first takes its part of
 * the caller's src_u and src_derivs (take_knots: checked, copied) and then
 * builds its rows from the caller's arrays, which hold the same values
 * (read there because the next task's knot may not be copied yet).
 * Frees cv on failure. Every value is a function of its own segment's
 * data: the team's size never changes a bit.
 */
static l1s_status build(l1s_curve **out, l1s_curve *cv, const double *src_u,
                        const double *src_derivs)
{
    size_t n = cv->n, nseg = cv->nseg;
    double w[(L1S_MAX_ORDER + 1) * (L1S_MAX_ORDER + 1)];
    l1s_hermite_weights(cv->order, w);
    const double *u = src_u ? src_u : cv->u;
    const double *derivs = src_u ? src_derivs : cv->derivs;
    double a = u[0], b = cv->closed ? cv->u[n] : u[n - 1];
    if (!cv->closed)
        cv->u[n] = b;
    cv->grid_scale = (double)nseg / (b - a);
    size_t nc = chunks_of(nseg), ng = chunks_of(nseg + 1);
    /* Shared atomics, not reduction clauses: the combination of a
     * reduction runs after the worker's last statement, out of sight of the
     * TSan release below. */
    atomic_int bad;
    atomic_init(&bad, 0);
    int team = l1s_curve_team(nseg * cv->d);
    l1s_gomp_sync_release();
#pragma omp parallel num_threads(team) if (team > 1)
    {
        l1s_gomp_sync_acquire();
#pragma omp for schedule(static) nowait
        for (size_t c = 0; c < nc; c++) {
            size_t lo = c * CHUNK, hi = lo + CHUNK < nseg ? lo + CHUNK : nseg;
            int f = src_u ? take_knots(cv, src_u, src_derivs, lo, hi) : 0;
            if (f)
                atomic_fetch_or_explicit(&bad, f, memory_order_relaxed);
            /* Bad data make no rows (the exponent arithmetic assumes
             * du > 0); the curve is not returned. */
            if (!f)
                build_rows(cv, w, u, derivs, lo, hi);
        }
#pragma omp for schedule(static) nowait
        for (size_t c = 0; c < ng; c++) {
            size_t hi = (c + 1) * CHUNK;
            build_grid(cv, u, a, b, c * CHUNK, hi < nseg + 1 ? hi : nseg + 1);
        }
        l1s_gomp_sync_release();
    }
    l1s_gomp_sync_acquire();
    int f = atomic_load(&bad);
    if (f) {
        l1s_curve_free(cv);
        /* The serial checks' order: non-finite parameters, then their
         * order, then the derivatives. */
        return f & BAD_U_FINITE  ? L1S_ERR_NOT_FINITE
               : f & BAD_U_ORDER ? L1S_ERR_NOT_INCREASING
                                 : L1S_ERR_NOT_FINITE;
    }
    *out = cv;
    return L1S_OK;
}

l1s_status l1s_curve_from_derivs(l1s_curve **out, size_t n, size_t d, int order, int closed,
                                 const double *u, double period_end, const double *derivs)
{
    if (!out)
        return L1S_ERR_NULL;
    *out = NULL;
    if (!u || !derivs)
        return L1S_ERR_NULL;
    if (n < 2)
        return L1S_ERR_TOO_FEW;
    if (d == 0)
        return L1S_ERR_DIM;
    if (order < 1 || order > L1S_MAX_ORDER)
        return L1S_ERR_ORDER;
    /* The rows take 2 (K + 1) n d doubles: twice the data. */
    size_t k1 = (size_t)order + 1;
    if (d > SIZE_MAX / n || n * d > SIZE_MAX / (2 * k1 * sizeof(double)) || n == SIZE_MAX)
        return L1S_ERR_OVERFLOW;
    /* The end of a closed curve, which no task owns, is checked here; the
     * rest of the caller's data by the team (build, take_knots), with the
     * statuses of the serial checks: a parameter that is not finite first,
     * then one out of order, then a derivative that is not finite. */
    if (closed && !isfinite(period_end))
        return L1S_ERR_NOT_FINITE;
    l1s_curve *cv = curve_new(n, d, order, closed, l1s_curve_alloc((n + 1) * sizeof(double)),
                              period_end, l1s_curve_alloc(k1 * n * d * sizeof(double)));
    if (!cv)
        return L1S_ERR_NOMEM;
    return build(out, cv, u, derivs);
}

static l1s_status fit_and_build(l1s_curve **out, int functional, size_t n, size_t d,
                                const double *values, const double *params,
                                const l1s_options *options, l1s_method_fn method, void *ctx,
                                l1s_report *report)
{
    if (!out)
        return L1S_ERR_NULL;
    *out = NULL;
    l1s_hermite_data h;
    l1s_status st = l1s_fit_hermite(functional, n, d, values, params, options, method, ctx, report,
                                    l1s_curve_alloc, &h);
    if (st != L1S_OK)
        return st;
    /* The rows take 2 (K + 1) n d doubles, twice the data. */
    size_t k1 = (size_t)h.order + 1;
    if (h.knots * d > SIZE_MAX / (2 * k1 * sizeof(double)) || h.knots == SIZE_MAX) {
        free(h.u);
        free(h.derivs);
        return L1S_ERR_OVERFLOW;
    }
    /* h.u has room for the end, u[n]. */
    l1s_curve *cv = curve_new(h.knots, d, h.order, h.closed, h.u, h.period_end, h.derivs);
    return cv ? build(out, cv, NULL, NULL) : L1S_ERR_NOMEM;
}

l1s_status l1s_curve_fit_with(l1s_curve **out, size_t n, size_t d, const double *points,
                              const double *u, const l1s_options *options, l1s_method_fn method,
                              void *ctx, l1s_report *report)
{
    return fit_and_build(out, 0, n, d, points, u, options, method, ctx, report);
}

l1s_status l1s_curve_fit_functional_with(l1s_curve **out, size_t n, size_t m, const double *x,
                                         const double *y, const l1s_options *options,
                                         l1s_method_fn method, void *ctx, l1s_report *report)
{
    return fit_and_build(out, 1, n, m, y, x, options, method, ctx, report);
}

l1s_status l1s_curve_fit(l1s_curve **out, size_t n, size_t d, const double *points, const double *u,
                         const l1s_options *options, l1s_report *report)
{
    return fit_and_build(out, 0, n, d, points, u, options, NULL, NULL, report);
}

l1s_status l1s_curve_fit_functional(l1s_curve **out, size_t n, size_t m, const double *x,
                                    const double *y, const l1s_options *options, l1s_report *report)
{
    return fit_and_build(out, 1, n, m, y, x, options, NULL, NULL, report);
}

size_t l1s_curve_knots(const l1s_curve *curve)
{
    return curve ? curve->n : 0;
}
size_t l1s_curve_dim(const l1s_curve *curve)
{
    return curve ? curve->d : 0;
}
int l1s_curve_order(const l1s_curve *curve)
{
    return curve ? curve->order : 0;
}
int l1s_curve_closed(const l1s_curve *curve)
{
    return curve ? curve->closed : 0;
}
double l1s_curve_start(const l1s_curve *curve)
{
    return curve ? curve->u[0] : NAN;
}
double l1s_curve_end(const l1s_curve *curve)
{
    return curve ? curve->u[curve->nseg] : NAN;
}
const double *l1s_curve_params(const l1s_curve *curve)
{
    return curve ? curve->u : NULL;
}

const double *l1s_curve_derivs(const l1s_curve *curve, int j)
{
    if (!curve || j < 0 || j > curve->order)
        return NULL;
    return curve->derivs + (size_t)j * curve->n * curve->d;
}

/* ---------------------------------------------------------------------- */
/* Locating a parameter                                                    */

int l1s_curve_map_param(const l1s_curve *cv, double t, double *x)
{
    double a = cv->u[0], b = cv->u[cv->nseg];
    if (t >= a && (t < b || (t == b && !cv->closed))) {
        *x = t;
        return 1;
    }
    if (!cv->closed)
        return 0;
    double off = t - a;
    if (!isfinite(off))
        return 0;
    double p = b - a;
    double r = fmod(off, p); /* exact */
    if (r < 0)
        r += p;
    double y = a + r;
    /* a + r may round up to b, which is a again. */
    *x = y < b ? y : a;
    return 1;
}

/* hint is tried first, then its successor: sorted input costs O(1) per
 * point. Else the grid bucket of x narrows the range (to a few segments
 * unless the knots are very unevenly spaced) before a bisection. */
size_t l1s_curve_find_seg(const l1s_curve *cv, double x, size_t hint)
{
    const double *u = cv->u;
    size_t last = cv->nseg - 1;
    if (hint <= last && u[hint] <= x) {
        if (hint == last || x < u[hint + 1])
            return hint;
        if (hint + 1 == last || x < u[hint + 2])
            return hint + 1;
    }
    /* (Tests, not casts, bound the bucket: gb may be NaN or infinite when
     * the domain is subnormally short or overflows.) */
    double gb = (x - u[0]) * cv->grid_scale;
    size_t g = gb > 0.0 ? (gb < (double)last ? (size_t)gb : last) : 0;
    size_t lo = cv->grid[g], hi = cv->grid[g + 1];
    /* Rounding of the bucket may be off by one: widen if so. */
    if (u[lo] > x)
        lo = 0;
    if (hi < last && u[hi + 1] <= x)
        hi = last;
    /* Branch-free bisection (conditional moves): random parameters would
     * mispredict half of the branches of the textbook loop. Invariant:
     * u[base] <= x, the answer lies in [base, base + len). */
    const double *base = u + lo;
    size_t len = hi - lo + 1;
    while (len > 1) {
        size_t half = len / 2;
        base = base[half] <= x ? base + half : base;
        len -= half;
    }
    return (size_t)(base - u);
}

/* ---------------------------------------------------------------------- */
/* Evaluation                                                              */

/*
 * Position and derivatives 0..nd of segment seg at local variable s into
 * out ((nd + 1) x d), evaluated at (r, s) 2^-k with r = 1 - s (k = 0 inside
 * the segment; extrapolation far out, hermite.h). With ex == NULL the
 * values themselves. Otherwise derivative j >= 1 of coordinate c is out[j d
 * + c] 2^ex[j d + c] (a mantissa that cannot have overflowed or
 * underflowed, for curvature) and out[c] is the position.
 */
#if defined(__GNUC__)
#define EVAL_INLINE inline __attribute__((always_inline))
#define EVAL_NOINLINE __attribute__((noinline))
#else
#define EVAL_INLINE inline
#define EVAL_NOINLINE
#endif

/* Inlined into eval_at with k = 0, so the inside evaluation pays nothing
 * for the scaled pair of extrapolation. */
static EVAL_INLINE void eval_seg(const l1s_curve *cv, size_t seg, double r, double s, int k, int nd,
                                 double *out, int *ex)
{
    size_t d = cv->d, width = (size_t)cv->deg + 1;
    int q = cv->du_exp[seg];
    double scale[L1S_HERMITE_MAX_ROW];
    scale[0] = 1.0;
    for (int j = 1; j <= nd; j++)
        scale[j] = scale[j - 1] * (double)(cv->deg - j + 1) * cv->inv_du[seg];
    const double *row = cv->rows + seg * d * width;
    /* Constant orders let the compiler unroll the common low-order cases. */
    switch (cv->order) {
    case 1:
        for (size_t c = 0; c < d; c++)
            l1s_hermite_eval_rs(1, row + c * width, r, s, nd, scale, out + c, d);
        break;
    case 2:
        for (size_t c = 0; c < d; c++)
            l1s_hermite_eval_rs(2, row + c * width, r, s, nd, scale, out + c, d);
        break;
    case 3:
        for (size_t c = 0; c < d; c++)
            l1s_hermite_eval_rs(3, row + c * width, r, s, nd, scale, out + c, d);
        break;
    default:
        for (size_t c = 0; c < d; c++)
            l1s_hermite_eval_rs(cv->order, row + c * width, r, s, nd, scale, out + c, d);
    }
    const int *re = cv->row_exp + seg * d;
    for (size_t c = 0; c < d; c++) {
        int e0 = re[c] + k * cv->deg;
        double b0 = row[c * width], off = l1s_mul_pow2(out[c], e0);
        double p = b0 + off;
        if (!isfinite(p)) /* the offset overflowed, the point need not */
            p = l1s_mul_pow2(l1s_mul_pow2(b0, -e0) + out[c], e0);
        out[c] = p;
        for (int j = 1; j <= nd; j++) {
            size_t o = (size_t)j * d + c;
            int e = re[c] - j * q + k * (cv->deg - j);
            if (ex)
                ex[o] = e;
            else
                out[o] = l1s_mul_pow2(out[o], e);
        }
    }
    if (k == 0 && (s == 0.0 || s == 1.0)) {
        /* At a knot the Hermite data are the exact answer; the difference
         * triangle would only add rounding. */
        size_t kn = s == 0.0 ? seg : (seg + 1 == cv->n ? 0 : seg + 1);
        int jmax = nd < cv->order ? nd : cv->order;
        for (int j = 0; j <= jmax; j++) {
            const double *src = cv->derivs + ((size_t)j * cv->n + kn) * d;
            for (size_t c = 0; c < d; c++) {
                size_t o = (size_t)j * d + c;
                if (ex && j > 0)
                    out[o] = l1s_split(src[c], &ex[o]);
                else
                    out[o] = src[c];
            }
        }
    }
}

/* eval_seg out of line, for extrapolation (rare: kept out of the loops). */
static EVAL_NOINLINE void eval_seg_outside(const l1s_curve *cv, size_t seg, double r, double s,
                                           int k, int nd, double *out, int *ex)
{
    eval_seg(cv, seg, r, s, k, nd, out, ex);
}

/* Position and derivatives 0..nd at x in segment seg (eval_seg). */
static void eval_at(const l1s_curve *cv, size_t seg, double x, int nd, double *out, int *ex)
{
    double s = l1s_curve_local_s(cv, seg, x);
    eval_seg(cv, seg, 1.0 - s, s, 0, nd, out, ex);
}

/* ---------------------------------------------------------------------- */
/* Extrapolation (l1s_curve_set_extrapolate)                               */

l1s_status l1s_curve_set_extrapolate(l1s_curve *curve, l1s_extrapolate mode)
{
    if (!curve)
        return L1S_ERR_NULL;
    if (mode != L1S_EXTRAPOLATE_ERROR && mode != L1S_EXTRAPOLATE_EXTEND &&
        mode != L1S_EXTRAPOLATE_CLAMP)
        return L1S_ERR_ARG;
    curve->extrapolate = mode;
    return L1S_OK;
}

l1s_extrapolate l1s_curve_extrapolate(const l1s_curve *curve)
{
    return curve ? curve->extrapolate : L1S_EXTRAPOLATE_ERROR;
}

/* Below this |s| the local variable of an extended segment is used as it
 * is; beyond it the pair (r, s) is scaled (eval_seg), so the triangle
 * cannot overflow. */
#define EXTEND_PLAIN 65536.0

/*
 * eval_at for t outside the domain of an open curve, by the curve's
 * extrapolation mode: 0 (nothing written) when t is not finite or the mode
 * is ERROR. EXTEND: the end segment's polynomial at its local variable s <
 * 0 or s > 1. CLAMP: the end point, derivatives 0.
 */
static EVAL_NOINLINE int eval_outside(const l1s_curve *cv, double t, int nd, double *out, int *ex)
{
    if (!isfinite(t) || cv->extrapolate == L1S_EXTRAPOLATE_ERROR)
        return 0;
    int left = t < cv->u[0];
    size_t seg = left ? 0 : cv->nseg - 1, d = cv->d;
    if (cv->extrapolate == L1S_EXTRAPOLATE_CLAMP) {
        const double *src = cv->derivs + (left ? 0 : (cv->n - 1)) * d;
        for (size_t c = 0; c < d; c++)
            out[c] = src[c];
        for (size_t o = d; o < ((size_t)nd + 1) * d; o++) {
            out[o] = 0.0;
            if (ex)
                ex[o] = 0;
        }
        return 1;
    }
    /* s = off / du, off = t - u[seg] = mo 2^eo (the halves where the
     * difference overflows), du = m 2^q, 1 / m = inv_du. */
    int eo;
    double mo = l1s_split_diff(cv->u[seg], t, &eo);
    double sm = mo * cv->inv_du[seg];
    long es = (long)eo - (long)cv->du_exp[seg];
    double s = es < 1000 && es > -1000 ? l1s_mul_pow2(sm, (int)es) : (es > 0 ? INFINITY : 0.0);
    if (fabs(s) < EXTEND_PLAIN) {
        eval_seg_outside(cv, seg, 1.0 - s, s, 0, nd, out, ex);
    } else {
        /* (r, s) 2^-es = (2^-es - sm, sm); es is at most a few thousand. */
        int k = (int)es;
        eval_seg_outside(cv, seg, l1s_mul_pow2(1.0, -k) - sm, sm, k, nd, out, ex);
    }
    return 1;
}

/* The first bad index found by any worker (SIZE_MAX: none). */
static void note_bad(atomic_size_t *first, size_t k)
{
    size_t cur = atomic_load_explicit(first, memory_order_relaxed);
    while (k < cur && !atomic_compare_exchange_weak_explicit(first, &cur, k, memory_order_relaxed,
                                                             memory_order_relaxed)) {
    }
}

/* Points k0..k1-1 of l1s_curve_eval; 0 or the failing point + 1. */
static size_t eval_range(const l1s_curve *curve, size_t k0, size_t k1, const double *t, int nderiv,
                         double *out)
{
    size_t block = ((size_t)nderiv + 1) * curve->d, hint = 0;
    size_t width = (size_t)curve->deg + 1;
    /* Batches: locate all points of a batch first (and prefetch their
     * segments), then evaluate, so the cache misses of random parameters
     * overlap instead of queueing behind each evaluation. */
    enum { BATCH = 32 };
    double xs[BATCH];
    size_t segs[BATCH];
    for (size_t b0 = k0; b0 < k1; b0 += BATCH) {
        size_t m = k1 - b0 < BATCH ? k1 - b0 : BATCH;
        for (size_t k = 0; k < m; k++) {
            if (!l1s_curve_map_param(curve, t[b0 + k], &xs[k])) {
                if (!eval_outside(curve, t[b0 + k], nderiv, out + (b0 + k) * block, NULL))
                    return b0 + k + 1;
                segs[k] = SIZE_MAX; /* done */
                continue;
            }
            segs[k] = hint = l1s_curve_find_seg(curve, xs[k], hint);
#if defined(__GNUC__)
            const double *row = curve->rows + hint * curve->d * width;
            __builtin_prefetch(row);
            __builtin_prefetch(row + curve->d * width - 1);
            __builtin_prefetch(curve->inv_du + hint);
#endif
        }
        for (size_t k = 0; k < m; k++)
            if (segs[k] != SIZE_MAX)
                eval_at(curve, segs[k], xs[k], nderiv, out + (b0 + k) * block, NULL);
    }
    return 0;
}

l1s_status l1s_curve_eval(const l1s_curve *curve, size_t count, const double *t, int nderiv,
                          double *out, size_t *bad_index)
{
    if (!curve)
        return L1S_ERR_NULL;
    if (nderiv < 0 || nderiv > curve->deg)
        return L1S_ERR_ARG;
    if (count == 0)
        return L1S_OK;
    if (!t || !out)
        return L1S_ERR_NULL;
    int team = l1s_curve_team(count * curve->d);
    size_t fail;
    if (team == 1) {
        fail = eval_range(curve, 0, count, t, nderiv, out);
    } else {
        atomic_size_t first;
        atomic_init(&first, SIZE_MAX);
        size_t nc = chunks_of(count);
        l1s_gomp_sync_release();
#pragma omp parallel num_threads(team)
        {
            l1s_gomp_sync_acquire();
#pragma omp for schedule(dynamic, 4) nowait
            for (size_t c = 0; c < nc; c++) {
                size_t lo = c * CHUNK, hi = lo + CHUNK < count ? lo + CHUNK : count;
                size_t f = eval_range(curve, lo, hi, t, nderiv, out);
                if (f)
                    note_bad(&first, f - 1);
            }
            l1s_gomp_sync_release();
        }
        l1s_gomp_sync_acquire();
        size_t k = atomic_load(&first);
        fail = k == SIZE_MAX ? 0 : k + 1;
    }
    if (fail) {
        if (bad_index)
            *bad_index = fail - 1;
        return L1S_ERR_DOMAIN;
    }
    return L1S_OK;
}

/* ---------------------------------------------------------------------- */
/* Curvature                                                               */

/*
 * Curvature from p' and p'' given as mantissas m1, m2 and exponents e1, e2
 * per coordinate (each d). Both vectors are brought to a common exponent
 * and normalised by powers of two, so squares neither overflow nor
 * underflow and the result scales exactly: kappa of the curve scaled by
 * 2^k is 2^-k kappa.
 */
static double curvature_of(size_t d, double *m1, const int *e1, double *m2, const int *e2)
{
    if (d == 1)
        return 0.0;
    int t1 = L1S_EXP_ZERO, t2 = L1S_EXP_ZERO;
    for (size_t c = 0; c < d; c++) {
        int x;
        (void)l1s_split(m1[c], &x);
        if (m1[c] != 0.0 && x + e1[c] > t1)
            t1 = x + e1[c];
        (void)l1s_split(m2[c], &x);
        if (m2[c] != 0.0 && x + e2[c] > t2)
            t2 = x + e2[c];
    }
    if (t1 == L1S_EXP_ZERO)
        return 0.0; /* the tangent vanishes */
    if (t2 == L1S_EXP_ZERO)
        return 0.0;
    /* p' = 2^t1 a, p'' = 2^t2 b with max |a_c|, |b_c| in [1, 2). */
    double qq = 0.0, qr = 0.0;
    for (size_t c = 0; c < d; c++) {
        m1[c] = l1s_mul_pow2(m1[c], e1[c] - t1);
        m2[c] = l1s_mul_pow2(m2[c], e2[c] - t2);
        qq += m1[c] * m1[c];
        qr += m1[c] * m2[c];
    }
    /* kappa = |a x b| / |a|^3 2^(t2 - 2 t1). */
    double k;
    if (d == 2) {
        double cross = m1[0] * m2[1] - m1[1] * m2[0];
        k = cross / (qq * sqrt(qq));
    } else {
        /* sqrt(|a|^2 |b|^2 - (a.b)^2) / |a|^3 (the Gram determinant)
         * equals |b_perp| / |a|^2, b_perp the part of b normal to a; the
         * second form has no cancellation when b is nearly parallel to a. */
        double f = qr / qq;
        int te = L1S_EXP_ZERO;
        for (size_t c = 0; c < d; c++) {
            m2[c] = m2[c] - f * m1[c];
            int x;
            (void)l1s_split(m2[c], &x);
            te = m2[c] != 0.0 && x > te ? x : te;
        }
        if (te == L1S_EXP_ZERO)
            return 0.0;
        /* b_perp may be far shorter than b: normalised again before its
         * squares. */
        double perp = 0.0;
        for (size_t c = 0; c < d; c++) {
            double e = l1s_mul_pow2(m2[c], -te);
            perp += e * e;
        }
        k = sqrt(perp) / qq;
        t2 += te;
    }
    long shift = (long)t2 - 2L * (long)t1;
    int sh = shift > 4000 ? 4000 : shift < -4000 ? -4000 : (int)shift;
    return l1s_mul_pow2(k, sh);
}

/* Points k0..k1-1 of l1s_curve_curvature (buf: 3 d doubles and 3 d ints);
 * 0 or the failing point + 1. */
static size_t curvature_range(const l1s_curve *curve, size_t k0, size_t k1, const double *t,
                              double *kappa, double *buf, int *ex)
{
    size_t d = curve->d, hint = 0;
    for (size_t k = k0; k < k1; k++) {
        double x;
        if (l1s_curve_map_param(curve, t[k], &x)) {
            hint = l1s_curve_find_seg(curve, x, hint);
            eval_at(curve, hint, x, 2, buf, ex);
        } else if (!eval_outside(curve, t[k], 2, buf, ex)) {
            return k + 1;
        }
        kappa[k] = curvature_of(d, buf + d, ex + d, buf + 2 * d, ex + 2 * d);
    }
    return 0;
}

l1s_status l1s_curve_curvature(const l1s_curve *curve, size_t count, const double *t, double *kappa,
                               size_t *bad_index)
{
    if (!curve)
        return L1S_ERR_NULL;
    if (count == 0)
        return L1S_OK;
    if (!t || !kappa)
        return L1S_ERR_NULL;
    size_t d = curve->d;
    int team = l1s_curve_team(count * d);
    atomic_size_t first;
    atomic_init(&first, SIZE_MAX);
    atomic_int nomem; /* shared, not a reduction (see l1s_curve_from_derivs) */
    atomic_init(&nomem, 0);
    size_t nc = chunks_of(count);
    l1s_gomp_sync_release();
#pragma omp parallel num_threads(team) if (team > 1)
    {
        l1s_gomp_sync_acquire();
        double local[3 * 8];
        int local_ex[3 * 8];
        double *buf = d > 8 ? malloc(3 * d * sizeof(double)) : local;
        int *ex = d > 8 ? malloc(3 * d * sizeof(int)) : local_ex;
        if (!buf || !ex)
            atomic_store_explicit(&nomem, 1, memory_order_relaxed);
#pragma omp for schedule(dynamic, 4) nowait
        for (size_t c = 0; c < nc; c++) {
            if (!buf || !ex)
                continue;
            size_t lo = c * CHUNK, hi = lo + CHUNK < count ? lo + CHUNK : count;
            size_t f = curvature_range(curve, lo, hi, t, kappa, buf, ex);
            if (f)
                note_bad(&first, f - 1);
        }
        if (buf != local)
            free(buf);
        if (ex != local_ex)
            free(ex);
        l1s_gomp_sync_release();
    }
    l1s_gomp_sync_acquire();
    if (atomic_load(&nomem))
        return L1S_ERR_NOMEM;
    size_t k = atomic_load(&first);
    if (k != SIZE_MAX) {
        if (bad_index)
            *bad_index = k;
        return L1S_ERR_DOMAIN;
    }
    return L1S_OK;
}
