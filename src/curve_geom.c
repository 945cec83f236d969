/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Exact queries on the spline object (docs/method.md, section 6: the
 * Hermite segment in Bernstein form): the roots of one coordinate, integrals,
 * the antiderivative as a new curve and the area of a closed planar curve.
 * Everything works on a segment's stored control points (hermite.h): b_0 and
 * the differences w_k = (b_k - b_0) 2^-E, so that a large common offset of
 * the points does not swamp the shape.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "curve_internal.h"

/* Subdivision stops at this depth (intervals of 2^-50 of a segment): the
 * rest is rounding, and what remains is reported as one root. */
#define SOLVE_MAX_DEPTH 50

/* (a - b) 2^-e, also where a - b overflows. */
static double scaled_diff(double a, double b, int e)
{
    double diff = a - b;
    if (isfinite(diff))
        return l1s_mul_pow2(diff, -e);
    return l1s_mul_pow2(0.5 * a - 0.5 * b, 1 - e);
}

static const double *row_of(const l1s_curve *cv, size_t seg, size_t c)
{
    return cv->rows + (seg * cv->d + c) * (size_t)(cv->deg + 1);
}

static size_t right_knot(const l1s_curve *cv, size_t seg)
{
    return seg + 1 == cv->n ? 0 : seg + 1;
}

/* ---------------------------------------------------------------------- */
/* Roots                                                                   */

typedef enum item_kind { ITEM_POINT, ITEM_CLUSTER, ITEM_INTERVAL } item_kind;

/* A root found on one segment, in t: a polished point (t0 = t = t1), a
 * cluster [t0, t1] where the polynomial is within rounding of the value
 * (represented by t), or an interval on the value. reach: the end of
 * everything merged into it, for the test whether the next item touches
 * (an interval keeps its own ends, the knots, when clusters of its
 * neighbours' tangential contact touch it). */
typedef struct solve_item {
    item_kind kind;
    double t0, t1, t, reach;
} solve_item;

/* Collects the items of all segments in parameter order, merging those that
 * touch (a root at a shared knot, a cluster split by a subdivision point,
 * a run of segments on the value), and writes the results. */
typedef struct solve_out {
    l1s_root *roots;
    size_t capacity, count;
    int pending_set, first_set;
    solve_item pending, first;
} solve_out;

static solve_item merge_items(solve_item a, solve_item b)
{
    solve_item m;
    m.t0 = a.t0 < b.t0 ? a.t0 : b.t0;
    m.t1 = a.t1 > b.t1 ? a.t1 : b.t1;
    m.reach = a.reach > b.reach ? a.reach : b.reach;
    if (a.kind == ITEM_INTERVAL && b.kind == ITEM_INTERVAL) {
        m.kind = ITEM_INTERVAL;
        m.t = m.t0;
    } else if (a.kind == ITEM_INTERVAL || b.kind == ITEM_INTERVAL) {
        m = a.kind == ITEM_INTERVAL ? a : b;
        m.reach = a.reach > b.reach ? a.reach : b.reach;
    } else if (a.kind == ITEM_POINT || b.kind == ITEM_POINT) {
        /* A polished root is the better representative of a cluster. */
        m.kind = ITEM_POINT;
        m.t = a.kind == ITEM_POINT ? a.t : b.t;
    } else {
        m.kind = ITEM_CLUSTER;
        m.t = m.t0 + 0.5 * (m.t1 - m.t0);
    }
    return m;
}

static void write_item(solve_out *so, solve_item it)
{
    if (!so->first_set) {
        so->first = it;
        so->first_set = 1;
    }
    if (so->count < so->capacity) {
        l1s_root *r = &so->roots[so->count];
        if (it.kind == ITEM_INTERVAL) {
            r->t0 = it.t0;
            r->t1 = it.t1;
            r->kind = L1S_ROOT_INTERVAL;
        } else {
            r->t0 = r->t1 = it.t;
            r->kind = L1S_ROOT_POINT;
        }
    }
    so->count++;
}

static void push_item(solve_out *so, solve_item it)
{
    if (!so->pending_set) {
        so->pending = it;
        so->pending_set = 1;
    } else if (so->pending.reach >= it.t0) {
        so->pending = merge_items(so->pending, it);
    } else {
        write_item(so, so->pending);
        so->pending = it;
    }
}

static void push_local(solve_out *so, const l1s_curve *cv, size_t seg, item_kind kind, double s0,
                       double s1, double s)
{
    solve_item it;
    it.kind = kind;
    it.t0 = l1s_curve_param_at(cv, seg, s0);
    it.t1 = s1 == s0 ? it.t0 : l1s_curve_param_at(cv, seg, s1);
    it.t = s == s0 ? it.t0 : s == s1 ? it.t1 : l1s_curve_param_at(cv, seg, s);
    it.reach = it.t1;
    push_item(so, it);
}

/* Closes the list: the last item, and on a closed curve the seam (a root
 * set running through the end is the one at the start). */
static void finish_items(solve_out *so, const l1s_curve *cv)
{
    if (!so->pending_set)
        return;
    double start = cv->u[0], end = cv->u[cv->nseg];
    solve_item last = so->pending;
    if (cv->closed && so->first_set && last.reach >= end && so->first.t0 <= start) {
        /* The same root set: a point or cluster at the end is the first
         * result already; an interval at the end replaces the first result
         * (running on through it if that is an interval too) and goes last,
         * where its start puts it. */
        if (last.kind != ITEM_INTERVAL)
            return;
        if (so->first.kind == ITEM_INTERVAL)
            last.t1 = so->first.t1 + (end - start);
        size_t written = so->count < so->capacity ? so->count : so->capacity;
        if (written > 0)
            memmove(so->roots, so->roots + 1, (written - 1) * sizeof(l1s_root));
        so->count--;
        write_item(so, last);
        return;
    }
    write_item(so, last);
}

/* The value and the s-derivative of the Bernstein polynomial c_0..c_p at s
 * (de Casteljau; the derivative is p times the last level's difference). */
static double bern_eval(const double *c, int p, double s, double *deriv)
{
    double w[L1S_HERMITE_MAX_ROW];
    memcpy(w, c, (size_t)(p + 1) * sizeof(double));
    double r = 1.0 - s;
    for (int level = p; level >= 2; level--)
        l1s_hermite_level(level, r, s, w);
    *deriv = (double)p * (w[1] - w[0]);
    return r * w[0] + s * w[1];
}

/* The simple root of the segment's polynomial c in [a, b], where the
 * subdivided control points show one sign change: Newton steps inside the
 * bracket, bisection whenever a step leaves it or does not halve it. If the
 * polynomial's own values at a and b agree in sign, the subdivision's
 * rounding hid that the root is at one end: the end nearer to zero. */
static void polish_root(const double *c, int p, double a, double b, double *root)
{
    double dummy;
    double pa = bern_eval(c, p, a, &dummy), pb = bern_eval(c, p, b, &dummy);
    if (pa == 0.0 || pb == 0.0 || (pa < 0.0) == (pb < 0.0)) {
        *root = fabs(pa) <= fabs(pb) ? a : b;
        return;
    }
    double x = a + 0.5 * (b - a), width = b - a;
    for (int it = 0; it < 200; it++) {
        double dp, px = bern_eval(c, p, x, &dp);
        if (px == 0.0)
            break;
        if ((px < 0.0) == (pa < 0.0)) {
            a = x;
            pa = px;
        } else {
            b = x;
            pb = px;
        }
        double mid = a + 0.5 * (b - a);
        if (mid <= a || mid >= b) {
            /* No double between the ends: the nearer to zero wins. */
            x = fabs(pa) <= fabs(pb) ? a : b;
            break;
        }
        double next = dp != 0.0 ? x - px / dp : mid;
        double prev_width = width;
        width = b - a;
        if (!(next > a && next < b) || width > 0.5 * prev_width) {
            next = mid;
        } else if (fabs(next - x) <= 2.0 * DBL_EPSILON * fabs(x)) {
            x = next;
            break;
        }
        x = next;
    }
    *root = x;
}

typedef struct solve_seg {
    const l1s_curve *cv;
    size_t seg;
    int p;
    const double *c; /* the segment's control points minus the value */
    double tol;      /* |control points| below this are rounding */
    solve_out *out;
} solve_seg;

/* Roots of the polynomial in [a, b] whose control points there are q. */
static void isolate(const solve_seg *ss, const double *q, double a, double b, int depth)
{
    int p = ss->p;
    double tol = ss->tol;
    int small = 1, above = 1, below = 1, changes = 0, last_sign = 0;
    for (int k = 0; k <= p; k++) {
        small &= fabs(q[k]) <= tol;
        int sg = q[k] > 0.0 ? 1 : q[k] < 0.0 ? -1 : 0;
        /* Clearly one side, the ends also when exactly on the value. */
        int end_zero = (k == 0 || k == p) && q[k] == 0.0;
        above &= q[k] > tol || end_zero;
        below &= q[k] < -tol || end_zero;
        if (sg != 0) {
            if (last_sign != 0 && sg != last_sign)
                changes++;
            last_sign = sg;
        }
    }
    if (small) {
        /* A knot exactly on the value is the best representative. */
        if (q[0] == 0.0)
            push_local(ss->out, ss->cv, ss->seg, ITEM_POINT, a, a, a);
        push_local(ss->out, ss->cv, ss->seg, ITEM_CLUSTER, a, b, a + 0.5 * (b - a));
        if (q[p] == 0.0)
            push_local(ss->out, ss->cv, ss->seg, ITEM_POINT, b, b, b);
        return;
    }
    if (above || below) {
        /* Clear of the value inside (the basis is positive on the open
         * interval): roots only at an end exactly on it. */
        if (q[0] == 0.0)
            push_local(ss->out, ss->cv, ss->seg, ITEM_POINT, a, a, a);
        if (q[p] == 0.0)
            push_local(ss->out, ss->cv, ss->seg, ITEM_POINT, b, b, b);
        return;
    }
    if (changes == 1 && fabs(q[0]) > tol && fabs(q[p]) > tol) {
        double root;
        polish_root(ss->c, p, a, b, &root);
        push_local(ss->out, ss->cv, ss->seg, ITEM_POINT, root, root, root);
        return;
    }
    double m = a + 0.5 * (b - a);
    if (depth >= SOLVE_MAX_DEPTH || m <= a || m >= b) {
        push_local(ss->out, ss->cv, ss->seg, ITEM_CLUSTER, a, b, m);
        return;
    }
    /* De Casteljau at 1/2: the left half's points are the first of each
     * level, the right half's the last. */
    double left[L1S_HERMITE_MAX_ROW], right[L1S_HERMITE_MAX_ROW], w[L1S_HERMITE_MAX_ROW];
    memcpy(w, q, (size_t)(p + 1) * sizeof(double));
    left[0] = w[0];
    right[p] = w[p];
    for (int level = p; level >= 1; level--) {
        for (int k = 0; k < level; k++)
            w[k] = 0.5 * w[k] + 0.5 * w[k + 1];
        left[p - level + 1] = w[0];
        right[level - 1] = w[level - 1];
    }
    isolate(ss, left, a, m, depth + 1);
    isolate(ss, right, m, b, depth + 1);
}

static void solve_segment(const l1s_curve *cv, size_t seg, size_t coord, double value,
                          solve_out *out)
{
    int p = cv->deg;
    const double *row = row_of(cv, seg, coord);
    int e = cv->row_exp[seg * cv->d + coord];
    double b0 = row[0];
    double bn = cv->derivs[right_knot(cv, seg) * cv->d + coord];
    double c[L1S_HERMITE_MAX_ROW];
    /* The ends are the knots' own values, so that a knot on the value is an
     * exact zero for both segments that share it. */
    c[0] = scaled_diff(b0, value, e);
    c[p] = scaled_diff(bn, value, e);
    double own = fmax(fabs(c[0]), fabs(c[p]));
    for (int k = 1; k < p; k++) {
        c[k] = row[k] + c[0];
        own = fmax(own, fmax(fabs(row[k]), fabs(c[k])));
    }
    double unit = 16.0 * (double)p * DBL_EPSILON;
    /* The whole segment is on the value when its control points are within
     * rounding of the value, measured on the magnitudes of the data too. */
    double full = fmax(own, fmax(fabs(l1s_mul_pow2(b0, -e)), fabs(l1s_mul_pow2(value, -e))));
    int on_value = 1;
    for (int k = 0; k <= p && on_value; k++)
        on_value = fabs(c[k]) <= unit * full;
    if (on_value) {
        push_local(out, cv, seg, ITEM_INTERVAL, 0.0, 1.0, 0.0);
        return;
    }
    solve_seg ss = {cv, seg, p, c, unit * own, out};
    isolate(&ss, c, 0.0, 1.0, 0);
}

l1s_status l1s_curve_solve(const l1s_curve *curve, size_t coord, double value, size_t capacity,
                           l1s_root *roots, size_t *count)
{
    if (!curve || !count || (capacity > 0 && !roots))
        return L1S_ERR_NULL;
    *count = 0;
    if (coord >= curve->d)
        return L1S_ERR_ARG;
    if (!isfinite(value))
        return L1S_ERR_NOT_FINITE;
    solve_out so;
    memset(&so, 0, sizeof so);
    so.roots = roots;
    so.capacity = capacity;
    for (size_t seg = 0; seg < curve->nseg; seg++)
        solve_segment(curve, seg, coord, value, &so);
    finish_items(&so, curve);
    *count = so.count;
    return L1S_OK;
}

/* ---------------------------------------------------------------------- */
/* Integrals                                                               */

/* Neumaier's compensated sum. */
typedef struct comp_sum {
    double sum, comp;
} comp_sum;

static void comp_add(comp_sum *cs, double x)
{
    double t = cs->sum + x;
    if (fabs(cs->sum) >= fabs(x))
        cs->comp += (cs->sum - t) + x;
    else
        cs->comp += (x - t) + cs->sum;
    cs->sum = t;
}

static double comp_value(const comp_sum *cs)
{
    return cs->sum + cs->comp;
}

/* The integral in t of one coordinate over the local [s0, s1] of a segment:
 * du (b_0 (s1 - s0) + 2^E (W(s1) - W(s0))), W the antiderivative of the
 * scaled differences, a Bernstein polynomial of degree p + 1 whose
 * coefficients are the running sums of the differences divided by p + 1. */
static double segment_integral(const l1s_curve *cv, size_t seg, size_t c, double s0, double s1)
{
    int p = cv->deg, q;
    const double *row = row_of(cv, seg, c);
    int e = cv->row_exp[seg * cv->d + c];
    double m = l1s_split_diff(cv->u[seg], cv->u[seg + 1], &q);
    double diff;
    if (s0 == 0.0 && s1 == 1.0) {
        double sum = 0.0;
        for (int k = 1; k <= p; k++)
            sum += row[k];
        diff = sum / (double)(p + 1);
    } else {
        double run[L1S_HERMITE_MAX_ROW + 1], w[L1S_HERMITE_MAX_ROW + 1];
        run[0] = 0.0;
        run[1] = 0.0; /* w_0 = 0 */
        for (int k = 1; k <= p; k++)
            run[k + 1] = run[k] + row[k];
        double vals[2];
        const double ss[2] = {s0, s1};
        for (int i = 0; i < 2; i++) {
            memcpy(w, run, (size_t)(p + 2) * sizeof(double));
            double s = ss[i], r = 1.0 - s;
            for (int level = p + 1; level >= 1; level--)
                l1s_hermite_level(level, r, s, w);
            vals[i] = w[0];
        }
        diff = (vals[1] - vals[0]) / (double)(p + 1);
    }
    return l1s_mul_pow2(m * row[0] * (s1 - s0), q) + l1s_mul_pow2(m * diff, q + e);
}

/* Integrals of every coordinate over [x0, x1] inside [start, end], x0 <= x1. */
static void integral_span(const l1s_curve *cv, double x0, double x1, double *out)
{
    size_t d = cv->d;
    size_t seg0 = l1s_curve_find_seg(cv, x0, 0);
    size_t seg1 = l1s_curve_find_seg(cv, x1, seg0);
    double s0 = l1s_curve_local_s(cv, seg0, x0), s1 = l1s_curve_local_s(cv, seg1, x1);
    for (size_t c = 0; c < d; c++) {
        if (seg0 == seg1) {
            out[c] = segment_integral(cv, seg0, c, s0, s1);
            continue;
        }
        comp_sum cs = {0.0, 0.0};
        comp_add(&cs, segment_integral(cv, seg0, c, s0, 1.0));
        for (size_t seg = seg0 + 1; seg < seg1; seg++)
            comp_add(&cs, segment_integral(cv, seg, c, 0.0, 1.0));
        if (s1 > 0.0)
            comp_add(&cs, segment_integral(cv, seg1, c, 0.0, s1));
        out[c] = comp_value(&cs);
    }
}

l1s_status l1s_curve_integral(const l1s_curve *curve, double t0, double t1, double *out)
{
    if (!curve || !out)
        return L1S_ERR_NULL;
    if (!isfinite(t0) || !isfinite(t1))
        return L1S_ERR_NOT_FINITE;
    double x0, x1;
    if (!l1s_curve_map_param(curve, t0, &x0) || !l1s_curve_map_param(curve, t1, &x1))
        return L1S_ERR_DOMAIN;
    size_t d = curve->d;
    double lo = x0 <= x1 ? x0 : x1, hi = x0 <= x1 ? x1 : x0, sign = x0 <= x1 ? 1.0 : -1.0;
    integral_span(curve, lo, hi, out);
    for (size_t c = 0; c < d; c++)
        out[c] *= sign;
    if (curve->closed) {
        double start = curve->u[0], end = curve->u[curve->nseg], period = end - start;
        double periods = nearbyint((t1 - x1) / period) - nearbyint((t0 - x0) / period);
        if (periods != 0.0) {
            double *total = malloc((d ? d : 1) * sizeof *total); /* d >= 1 */
            if (!total)
                return L1S_ERR_NOMEM;
            integral_span(curve, start, end, total);
            for (size_t c = 0; c < d; c++)
                out[c] += periods * total[c];
            free(total);
        }
    }
    /* An integral beyond the range of double (coordinates times the
     * parameter's range, 1e300 * 1e300): the compensated sum of infinities
     * is NaN, so no value is returned for it. */
    for (size_t c = 0; c < d; c++)
        if (!isfinite(out[c]))
            return L1S_ERR_NOT_FINITE;
    return L1S_OK;
}

l1s_status l1s_curve_antiderivative(const l1s_curve *curve, l1s_curve **out)
{
    if (!out)
        return L1S_ERR_NULL;
    *out = NULL;
    if (!curve)
        return L1S_ERR_NULL;
    if (curve->order >= L1S_MAX_ORDER)
        return L1S_ERR_ORDER;
    size_t n = curve->n, d = curve->d, nk = curve->closed ? n + 1 : n;
    size_t k2 = (size_t)curve->order + 2, block = nk * d;
    if (block > SIZE_MAX / sizeof(double) / k2)
        return L1S_ERR_OVERFLOW;
    double *derivs = l1s_curve_alloc(k2 * block * sizeof(double));
    comp_sum *cs = calloc(d, sizeof *cs);
    if (!derivs || !cs) {
        free(derivs);
        free(cs);
        return L1S_ERR_NOMEM;
    }
    /* D^0: the running integrals at the knots, compensated. */
    for (size_t c = 0; c < d; c++)
        derivs[c] = 0.0;
    for (size_t seg = 0; seg < curve->nseg; seg++)
        for (size_t c = 0; c < d; c++) {
            comp_add(&cs[c], segment_integral(curve, seg, c, 0.0, 1.0));
            derivs[(seg + 1) * d + c] = comp_value(&cs[c]);
        }
    /* D^j: the curve's D^(j-1); the closing knot repeats knot 0. */
    for (size_t j = 1; j < k2; j++) {
        const double *src = curve->derivs + (j - 1) * n * d;
        double *dst = derivs + j * block;
        memcpy(dst, src, n * d * sizeof(double));
        if (curve->closed)
            memcpy(dst + n * d, src, d * sizeof(double));
    }
    l1s_status s = l1s_curve_from_derivs(out, nk, d, curve->order + 1, 0, curve->u, 0.0, derivs);
    free(derivs);
    free(cs);
    return s;
}

/* ---------------------------------------------------------------------- */
/* Area                                                                    */

/* C(n, k) as a double (exact up to 2^53, correctly rounded-ish beyond). */
static double binom(int n, int k)
{
    double r = 1.0;
    if (k > n - k)
        k = n - k;
    for (int i = 1; i <= k; i++)
        r = r * (double)(n - k + i) / (double)i;
    return r;
}

l1s_status l1s_curve_area(const l1s_curve *curve, double *area)
{
    if (!curve || !area)
        return L1S_ERR_NULL;
    *area = 0.0;
    if (curve->d != 2)
        return L1S_ERR_DIM;
    if (!curve->closed)
        return L1S_ERR_STATE;
    int p = curve->deg;
    /* g[i][j] = integral over [0, 1] of B_i^p B_j^(p-1) times p, the
     * derivative's factor: C(p,i) C(p-1,j) / (2 C(2p-1, i+j)). */
    static const int max_p = L1S_HERMITE_MAX_DEG;
    double *g = malloc((size_t)(max_p + 1) * (size_t)max_p * sizeof *g);
    if (!g)
        return L1S_ERR_NOMEM;
    for (int i = 0; i <= p; i++)
        for (int j = 0; j < p; j++)
            g[i * p + j] = binom(p, i) * binom(p - 1, j) / (2.0 * binom(2 * p - 1, i + j));
    const double *pts = curve->derivs;
    double ox = pts[0], oy = pts[1];
    comp_sum cs = {0.0, 0.0};
    for (size_t seg = 0; seg < curve->nseg; seg++) {
        const double *rx = row_of(curve, seg, 0), *ry = row_of(curve, seg, 1);
        int ex = curve->row_exp[seg * 2], ey = curve->row_exp[seg * 2 + 1];
        size_t k1 = right_knot(curve, seg);
        /* Integrals of (x - x_0) dy and (y - y_0) dx over the segment, on
         * the scaled differences (w_0 = 0). */
        double xdy = 0.0, ydx = 0.0;
        for (int i = 1; i <= p; i++)
            for (int j = 0; j < p; j++) {
                double dy = ry[j + 1] - (j ? ry[j] : 0.0);
                double dx = rx[j + 1] - (j ? rx[j] : 0.0);
                xdy += rx[i] * dy * g[i * p + j];
                ydx += ry[i] * dx * g[i * p + j];
            }
        double x0 = pts[seg * 2], y0 = pts[seg * 2 + 1];
        double x1 = pts[k1 * 2], y1 = pts[k1 * 2 + 1];
        comp_add(&cs, l1s_mul_pow2(xdy, ex + ey) - l1s_mul_pow2(ydx, ex + ey));
        /* The segment's origin moved to the curve's: (x_0 - o_x) dy - ... */
        comp_add(&cs, (x0 - ox) * (y1 - y0) - (y0 - oy) * (x1 - x0));
    }
    free(g);
    *area = 0.5 * comp_value(&cs);
    /* An area beyond the range of double (coordinates of 1e200). */
    return isfinite(*area) ? L1S_OK : L1S_ERR_NOT_FINITE;
}
