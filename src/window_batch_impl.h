/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The batched middle-derivative solver, written once over W lanes with the
 * compiler's vector extensions and included by one file per SIMD path
 * (window_portable.c, window_avx2.c, window_avx512.c), each compiled for its
 * instruction set. The includer defines:
 *
 *   WB_LANES         lanes per vector (2, 4 or 8)
 *   WB_FUNC          the name of the batch function to define
 *   WB_SLOPES_FUNC   the name of the slope function to define
 *   wb_sqrt(vd)      lane-wise correctly rounded square root
 *
 * Why the bits are the scalar solver's (src/window.c, docs/method.md
 * section 4): the scalar walk visits the distinct breakpoints beyond the
 * tie-break target m in order and stops at the first one where F' reaches 0
 * (or crosses it just before). Here F' is evaluated at every breakpoint
 * with the same expressions on the same operands (so the same rounded
 * values), and the first stopping breakpoint is found by a masked minimum
 * (or maximum, walking left); ties between equal breakpoints are broken as
 * the walk breaks them, so even the sign of a zero matches. The zero inside
 * the piece uses the scalar formulas. Lanes the scalar solver rescales, or
 * with a non-finite slope, are solved by l1s_window_b3 itself.
 */
#ifndef WB_LANES
#error "define WB_LANES, WB_FUNC and wb_sqrt before including window_batch_impl.h"
#endif

#include <math.h>
#include <string.h>

#include "window.h"
#include "window_batch.h"

typedef double vd __attribute__((vector_size(WB_LANES * 8)));
typedef long long vm __attribute__((vector_size(WB_LANES * 8)));

#define WB_CH 1.5497035468911724427 /* 8K/3, the clamped-high constant */
#define WB_FIVE3 (5.0 / 3.0)
#define WB_TWO3 (2.0 / 3.0)
#define WB_BP_HI 1.3874258867227931107 /* (sqrt(10) + 1) / 3 */

static inline vd splat(double c)
{
    vd v = {0}; /* every lane is set below */
    for (int i = 0; i < WB_LANES; i++)
        v[i] = c;
    return v;
}

#ifndef WB_NATIVE_MASKS
/* Masks as vectors of all-ones / all-zero lanes. An includer with mask
 * registers (AVX-512) defines wb_mask, lt, le, eq, sel, mask_lane, mand,
 * mor, mandn, mask_any, mlt and mle. */
typedef vm wb_mask;
static inline vm lt(vd a, vd b)
{
    return (vm)(a < b);
}
static inline vm le(vd a, vd b)
{
    return (vm)(a <= b);
}
static inline vm eq(vd a, vd b)
{
    return (vm)(a == b);
}
static inline int mask_lane(vm m, int k)
{
    return m[k] != 0;
}
static inline vm mand(vm a, vm b)
{
    return a & b;
}
static inline vm mor(vm a, vm b)
{
    return a | b;
}
static inline vm mandn(vm a, vm b)
{
    return ~a & b;
} /* !a && b */
static inline int mask_any(vm m)
{
    long long any = 0;
    for (int k = 0; k < WB_LANES; k++)
        any |= m[k];
    return any != 0;
}
/* m && a < b, m && a <= b. */
static inline vm mlt(vm m, vd a, vd b)
{
    return m & (vm)(a < b);
}
static inline vm mle(vm m, vd a, vd b)
{
    return m & (vm)(a <= b);
}
#if defined(__AVX__) && WB_LANES == 4
/* m ? a : b, lane-wise (one blend instruction). */
static inline vd sel(vm m, vd a, vd b)
{
    return (vd)_mm256_blendv_pd((__m256d)b, (__m256d)a, (__m256d)m);
}
#else
/* m ? a : b, lane-wise. */
static inline vd sel(vm m, vd a, vd b)
{
    return (vd)(((vm)a & m) | ((vm)b & ~m));
}
#endif
#endif

static inline int mask_count(wb_mask m)
{
#ifdef WB_NATIVE_MASKS
    return __builtin_popcount((unsigned)m);
#else
    int c = 0;
    for (int k = 0; k < WB_LANES; k++)
        c += mask_lane(m, k);
    return c;
#endif
}

static inline vd vabs(vd a)
{
    vm sign = (vm)splat(-0.0);
    return (vd)((vm)a & ~sign);
}

static inline vd load(const double *p)
{
    vd v;
    memcpy(&v, p, sizeof v);
    return v;
}

/* The first `lanes` lanes from p, the others `fill`: one vector load for a
 * full vector (a variable-length copy becomes a slow string move). */
static inline vd load_lanes(const double *p, size_t lanes, double fill)
{
    if (lanes == WB_LANES)
        return load(p);
    vd v = splat(fill);
    for (size_t k = 0; k < lanes; k++)
        v[k] = p[k];
    return v;
}

/* Stores the first `lanes` lanes of v to p. */
static inline void store_lanes(double *p, vd v, size_t lanes)
{
    if (lanes == WB_LANES) {
        memcpy(p, &v, sizeof v);
        return;
    }
    for (size_t k = 0; k < lanes; k++)
        p[k] = v[k];
}

/* One side's phi' (src/window.c, side_phi) in every lane: breakpoints p0..p4
 * in order (a zero delta: five copies of h), and the per-lane constants of
 * the regime tables POS / NEG / ZERO. */
typedef struct vside {
    vd p[5];
    vd y0, delta;
    wb_mask neg, zer;
    vd c1, c4;               /* the constant regimes 1 and 4 */
    vd lo2, lo5;             /* phi' just right of breakpoints 1 and 4 */
    vd hi0, hi3;             /* phi' just left of breakpoints 0 and 3 */
    vd own_up[5], own_dn[5]; /* phi' just right / left of each breakpoint */
} vside;

static inline void vside_init(vside *s, vd h, vd delta)
{
    wb_mask neg = lt(delta, splat(0.0));
    wb_mask zer = eq(delta, splat(0.0));
    vd m2 = h - 2.0 * delta, mh = h - 0.5 * delta;
    vd r = h + L1S_R * delta, hi = h + WB_BP_HI * delta;
    s->p[0] = sel(zer, h, sel(neg, hi, m2));
    s->p[1] = sel(zer, h, sel(neg, h, mh));
    s->p[2] = sel(zer, h, r);
    s->p[3] = sel(zer, h, sel(neg, mh, h));
    s->p[4] = sel(zer, h, sel(neg, m2, hi));
    s->y0 = h - delta;
    s->delta = delta;
    s->neg = neg;
    s->zer = zer;
    s->c1 = sel(neg, splat(-WB_CH), splat(-1.0));
    s->c4 = sel(neg, splat(1.0), splat(WB_CH));
    s->lo2 = sel(neg, splat(0.0), splat(-1.0));
    s->lo5 = sel(zer, splat(WB_FIVE3), sel(neg, splat(1.0), splat(WB_CH)));
    s->hi0 = sel(zer, splat(-WB_FIVE3), sel(neg, splat(-WB_CH), splat(-1.0)));
    s->hi3 = sel(neg, splat(1.0), splat(0.0));
}

/* The rational regimes' magnitude at x: 5/3 - 2/3 (delta / (x - y0))^2,
 * the expression of src/window.c (rational). */
static inline vd vrational(const vside *s, vd x)
{
    vd t = s->delta / (x - s->y0);
    return WB_FIVE3 - WB_TWO3 * (t * t);
}

/* phi' of side s just right / left of its own breakpoint j (x == p[j]):
 * exact constants only, so no division. */
static inline void side_own(const vside *s, int j, vd *fp, vd *fm)
{
    vd x = s->p[j];
    const vd lo[6] = {splat(0.0), s->c1, s->lo2, splat(0.0), s->c4, s->lo5};
    const vd hi[5] = {s->hi0, s->c1, splat(0.0), s->hi3, s->c4};
    vd up = lo[5];
#pragma GCC unroll 8
    for (int k = 4; k > j; k--)
        up = sel(lt(x, s->p[k]), lo[k], up);
    vd dn = hi[j];
#pragma GCC unroll 8
    for (int k = j - 1; k >= 0; k--)
        dn = sel(le(x, s->p[k]), hi[k], dn);
    *fp = up;
    *fm = dn;
}

/* The end constants at every breakpoint of side s, once per window. With
 * distinct breakpoints (distinct = 1) they are the regime table's: phi'
 * just right of p[j] is the lo of regime j + 1, just left the hi of regime
 * j, which is what side_own finds when no other breakpoint equals p[j]. */
static inline __attribute__((always_inline)) void side_ends(vside *s, int distinct)
{
    if (distinct) {
        const vd lo[6] = {splat(0.0), s->c1, s->lo2, splat(0.0), s->c4, s->lo5};
        const vd hi[5] = {s->hi0, s->c1, splat(0.0), s->hi3, s->c4};
        for (int j = 0; j < 5; j++) {
            s->own_up[j] = lo[j + 1];
            s->own_dn[j] = hi[j];
        }
        return;
    }
#pragma GCC unroll 8
    for (int j = 0; j < 5; j++)
        side_own(s, j, &s->own_up[j], &s->own_dn[j]);
}

/* phi' of side s just right (*fp) and just left (*fm) of x, for any x:
 * the regime's value, or, where x is one of the side's breakpoints, the
 * exact end constants own_up / own_dn computed once per side (side_own).
 * distinct = 1: the caller knows x equals none of the side's breakpoints in
 * any lane (both are then the regime's value). */
static inline __attribute__((always_inline)) void side_at(const vside *s, vd x, vd *fp, vd *fm,
                                                          int distinct)
{
    vd r = vrational(s, x);
    vd negr = -r;
    vd r3 = sel(s->neg, negr, splat(0.0)); /* regime 3: rational (NEG) or 0 (POS) */
    vd r2 = sel(s->neg, splat(0.0), r);    /* regime 2: 0 (NEG) or rational (POS) */
    vd v = r;
    v = sel(lt(x, s->p[4]), s->c4, v);
    v = sel(lt(x, s->p[3]), r3, v);
    v = sel(lt(x, s->p[2]), r2, v);
    v = sel(lt(x, s->p[1]), s->c1, v);
    v = sel(lt(x, s->p[0]), negr, v);
    vd up = v, dn = v;
    if (distinct) {
        *fp = *fm = v;
        return;
    }
#pragma GCC unroll 8
    for (int k = 0; k < 5; k++) {
        wb_mask e = eq(x, s->p[k]); /* equal breakpoints have equal end values */
        up = sel(e, s->own_up[k], up);
        dn = sel(e, s->own_dn[k], dn);
    }
    *fp = up;
    *fm = dn;
}

/* The regime of side s on the piece ending at x (from_left) or starting at
 * x: its sign (0 for a constant regime) and constant, as piece_root needs. */
static inline void side_regime(const vside *s, vd x, wb_mask from_left, wb_mask from_right, vd *sg,
                               vd *c)
{
    wb_mask q[5];
#pragma GCC unroll 8
    for (int k = 0; k < 5; k++)
        q[k] = mor(mle(from_left, x, s->p[k]), mlt(from_right, x, s->p[k]));
    vd one = splat(1.0), zero = splat(0.0);
    vd g = one, k = splat(WB_FIVE3);
    g = sel(q[4], zero, g);
    k = sel(q[4], s->c4, k);
    g = sel(q[3], sel(s->neg, splat(-1.0), zero), g);
    k = sel(q[3], zero, k);
    g = sel(q[2], sel(s->neg, zero, one), g);
    k = sel(q[2], zero, k);
    g = sel(q[1], zero, g);
    k = sel(q[1], s->c1, k);
    g = sel(q[0], splat(-1.0), g);
    k = sel(q[0], splat(-WB_FIVE3), k);
    *sg = sel(s->zer, zero, g); /* a zero delta: both regimes constant */
    *c = k;
}

/* Lanes whose slopes src/window.c solves without rescaling (all finite,
 * largest magnitude in [2^-500, 2^500] or all zero). */
static inline wb_mask plain_lanes(vd h1, vd h2, vd h3, vd h4)
{
    vd a1 = vabs(h1), a2 = vabs(h2), a3 = vabs(h3), a4 = vabs(h4);
    vd big = splat(0x1p+500);
    wb_mask fin = mand(mand(le(a1, big), le(a2, big)), mand(le(a3, big), le(a4, big)));
#ifdef WB_MAX
    /* (a NaN drops out of the maximum; fin has failed such a lane) */
    vd mx = WB_MAX(WB_MAX(a1, a2), WB_MAX(a3, a4));
#else
    vd mx = sel(lt(a1, a2), a2, a1);
    mx = sel(lt(mx, a3), a3, mx);
    mx = sel(lt(mx, a4), a4, mx);
#endif
    return mand(fin, mor(le(splat(0x1p-500), mx), eq(mx, splat(0.0))));
}

/* Any lane where two of the ten breakpoints, or m and a breakpoint, are
 * equal: only there do the exact end constants at a breakpoint differ from
 * the regime values (side_ends, side_at). */
static inline wb_mask any_equal(const vside *a, const vside *b, vd m)
{
    wb_mask t = mor(eq(a->p[0], a->p[1]), eq(b->p[0], b->p[1]));
#pragma GCC unroll 8
    for (int k = 1; k < 4; k++)
        t = mor(t, mor(eq(a->p[k], a->p[k + 1]), eq(b->p[k], b->p[k + 1])));
#pragma GCC unroll 8
    for (int k = 0; k < 5; k++) {
        t = mor(t, mor(eq(m, a->p[k]), eq(m, b->p[k])));
#pragma GCC unroll 8
        for (int j = 0; j < 5; j++)
            t = mor(t, eq(a->p[j], b->p[k]));
    }
    return t;
}

/* The walks' stops with equal breakpoints possible: F' just right and left
 * of every breakpoint, then the right walk's stop *best_r (and F' just left
 * of it, *fm_r) and the left walk's *best_l (F' just right of it, *fp_l). */
static inline __attribute__((always_inline)) void solve_walks(const vside *a, const vside *b, vd m,
                                                              vd *best_r_out, vd *fm_r_out,
                                                              vd *best_l_out, vd *fp_l_out)
{
    vd zero = splat(0.0);
    vd best_r = *best_r_out, best_l = *best_l_out, fm_r = *fm_r_out, fp_l = *fp_l_out;
    vd fp[10], fm[10];
#pragma GCC unroll 8
    for (int j = 0; j < 5; j++) {
        vd tp, tm;
        side_at(b, a->p[j], &tp, &tm, 0);
        fp[j] = a->own_up[j] + tp;
        fm[j] = a->own_dn[j] + tm;
        side_at(a, b->p[j], &tp, &tm, 0);
        fp[5 + j] = tp + b->own_up[j];
        fm[5 + j] = tm + b->own_dn[j];
    }
    /* Walking right the scalar stops at the first breakpoint x > m with
     * F'(x-) > 0 (a zero inside the piece before x) or F'(x+) >= 0 (at x);
     * F'(x-) <= F'(x+) (exact end constants, or one regime value on both
     * sides), so the stop is the first x with F'(x+) >= 0, and its F'(x-)
     * tells which. Among equal breakpoints the scalar takes side b's
     * first, else side a's first; walking left side b's last, else a's
     * last: the order of the updates below reproduces that. */
#pragma GCC unroll 16
    for (int i = 0; i < 10; i++) {
        int j = i < 5 ? 4 - i : 14 - i; /* a4..a0, b4..b0 */
        vd x = j < 5 ? a->p[j] : b->p[j - 5];
        wb_mask upd = mle(mle(lt(m, x), zero, fp[j]), x, best_r);
        best_r = sel(upd, x, best_r);
        fm_r = sel(upd, fm[j], fm_r);
    }
#pragma GCC unroll 16
    for (int j = 0; j < 10; j++) { /* a0..a4, b0..b4 */
        vd x = j < 5 ? a->p[j] : b->p[j - 5];
        wb_mask upd = mle(mle(lt(x, m), fm[j], zero), best_l, x);
        best_l = sel(upd, x, best_l);
        fp_l = sel(upd, fp[j], fp_l);
    }
    *best_r_out = best_r;
    *fm_r_out = fm_r;
    *best_l_out = best_l;
    *fp_l_out = fp_l;
}

/* The lanes' middle derivatives from their sides a, b and target m.
 * distinct = 1 when any_equal found no equal values in any lane. */
static inline __attribute__((always_inline)) vd solve_sides(vside *a, vside *b, vd m, int distinct)
{
    side_ends(a, distinct);
    side_ends(b, distinct);
    vd ap, am, bp, bm;
    side_at(a, m, &ap, &am, distinct);
    side_at(b, m, &bp, &bm, distinct);
    vd fpm = ap + bp, fmm = am + bm;

    /* Every breakpoint: F' just left and right, the stops of both walks. */
    vd inf = splat(INFINITY), zero = splat(0.0);
    vd best_r = inf, best_l = -inf, fm_r = zero, fp_l = zero;
    if (distinct) {
        /* No two breakpoints are equal in any lane, so the order of the
         * updates is free: F' at each breakpoint goes straight into both
         * walks (below), and nothing of it stays live. */
#pragma GCC unroll 16
        for (int j = 0; j < 10; j++) {
            vd x = j < 5 ? a->p[j] : b->p[j - 5], tp, tm, fpj, fmj;
            if (j < 5) {
                side_at(b, x, &tp, &tm, 1);
                fpj = a->own_up[j] + tp;
                fmj = a->own_dn[j] + tm;
            } else {
                side_at(a, x, &tp, &tm, 1);
                fpj = tp + b->own_up[j - 5];
                fmj = tm + b->own_dn[j - 5];
            }
            wb_mask upd = mle(mle(lt(m, x), zero, fpj), x, best_r);
            best_r = sel(upd, x, best_r);
            fm_r = sel(upd, fmj, fm_r);
            upd = mle(mle(lt(x, m), fmj, zero), best_l, x);
            best_l = sel(upd, x, best_l);
            fp_l = sel(upd, fpj, fp_l);
        }
    } else {
        solve_walks(a, b, m, &best_r, &fm_r, &best_l, &fp_l);
    }

    wb_mask root_r = lt(zero, fm_r), root_l = lt(fp_l, zero);
    /* The piece before the right stop and after the left stop. */
    vd prev_r = -inf, next_l = inf;
#pragma GCC unroll 16
    for (int i = 0; i < 10; i++) {
        vd x = i < 5 ? a->p[4 - i] : b->p[9 - i]; /* a4..a0, b4..b0: last wins */
        wb_mask upd = mle(lt(x, best_r), prev_r, x);
        prev_r = sel(upd, x, prev_r);
        x = i < 5 ? a->p[i] : b->p[i - 5]; /* a0..a4, b0..b4: last wins */
        upd = mle(lt(best_l, x), x, next_l);
        next_l = sel(upd, x, next_l);
    }
    wb_mask go_r = lt(fpm, splat(0.0));
    wb_mask go_m = mandn(go_r, le(fmm, splat(0.0)));
    vd stop_x = sel(go_r, best_r, best_l);
    wb_mask is_root = mor(mand(go_r, root_r), mandn(go_r, root_l));
    vd lo = sel(go_r, sel(lt(m, prev_r), prev_r, m), best_l);
    vd hi = sel(go_r, best_r, sel(lt(next_l, m), next_l, m));

    /* piece_root of src/window.c on that piece. */
    vd sa, ca, sb, cb;
    wb_mask not_r = mandn(go_r, eq(zero, zero)); /* !go_r */
    side_regime(a, stop_x, go_r, not_r, &sa, &ca);
    side_regime(b, stop_x, go_r, not_r, &sb, &cb);
    wb_mask aconst = eq(sa, zero), bconst = eq(sb, zero);
    vd c = sel(aconst, ca, cb);
    vd sr = sel(aconst, sb, sa);
    vd dr = sel(aconst, b->delta, a->delta);
    vd y0r = sel(aconst, b->y0, a->y0);
    vd y = sr * vabs(dr) * wb_sqrt(2.0 / (5.0 + 3.0 * sr * c));
    vd x_one = y0r + y;
    vd da = vabs(a->delta), db = vabs(b->delta);
    vd wa = da / (da + db);
    vd x_opp = wa * b->y0 + (1.0 - wa) * a->y0;
    vd x_same = 0.5 * lo + 0.5 * hi;
    vd xr = sel(mor(aconst, bconst), x_one, sel(eq(sa, sb), x_same, x_opp));
    xr = sel(lt(xr, lo), lo, sel(lt(hi, xr), hi, xr));

    return sel(go_m, m, sel(is_root, xr, stop_x));
}

static vd solve_lanes(vd h1, vd h2, vd h3, vd h4)
{
    vside a, b;
    vside_init(&a, h2, h1 - h2);
    vside_init(&b, h3, h4 - h3);
    vd m = 0.5 * h2 + 0.5 * h3;
    if (mask_any(any_equal(&a, &b, m)))
        return solve_sides(&a, &b, m, 0);
    return solve_sides(&a, &b, m, 1);
}

#include "window_fast_impl.h"

void WB_SLOPES_FUNC(size_t n, const double *z, const double *du, double *h)
{
    size_t j = 0;
    for (; j + WB_LANES <= n; j += WB_LANES) {
        vd hj = (load(z + j + 1) - load(z + j)) / load(du + j);
        memcpy(h + j, &hj, sizeof hj);
    }
    for (; j < n; j++)
        h[j] = (z[j + 1] - z[j]) / du[j];
}

void WB_FUNC(size_t n, const double *h1, const double *h2, const double *h3, const double *h4,
             double *out)
{
    size_t i = 0;
    const int fast = l1s_window_fast;
    /* Doubted lanes of a vector up to `few` go to the scalar solver one by
     * one, more to the general vector solver (2: always one by one, so that
     * tests see every lane the fast path decides). */
    const int few = fast == 2 ? WB_LANES : WB_LANES / 2;
    /* After a vector with many doubted lanes the next ones go straight to
     * the general solver (data with long runs of ties, zeros or steps),
     * until the fast path is tried again (never with fast == 2). */
    enum { SKIP = 8 };
    int skip = 0;
    const vd zero_v = splat(0.0);
    for (; i + WB_LANES <= n; i += WB_LANES) {
        vd g1 = load(h1 + i), g2 = load(h2 + i), g3 = load(h3 + i), g4 = load(h4 + i);
        wb_mask ok = plain_lanes(g1, g2, g3, g4), doubt = ok;
        vd r = zero_v;
        int tried = fast && !skip;
        skip -= skip > 0;
        if (tried)
            r = solve_fast(g1, g2, g3, g4, ok, &doubt);
        int nd = mask_count(doubt);
        if (tried && nd > few && fast == 1)
            skip = SKIP;
        if (nd > few) /* many: the general vector solver */
            r = solve_lanes(g1, g2, g3, g4);
        memcpy(out + i, &r, sizeof r);
        if (nd && nd <= few) /* few: the scalar solver */
            for (int k = 0; k < WB_LANES; k++)
                if (mask_lane(doubt, k))
                    out[i + k] = l1s_window_b3(h1[i + k], h2[i + k], h3[i + k], h4[i + k]);
        if (mask_any(mandn(ok, eq(splat(0.0), splat(0.0))))) /* some lane not ok */
            for (int k = 0; k < WB_LANES; k++)
                if (!mask_lane(ok, k))
                    out[i + k] = l1s_window_b3(h1[i + k], h2[i + k], h3[i + k], h4[i + k]);
    }
    for (; i < n; i++)
        out[i] = l1s_window_b3(h1[i], h2[i], h3[i], h4[i]);
}

/*
 * The local frame of five-point windows across lanes (kernel.c,
 * frame_and_slopes with m = 5, to the bit): the same differences, the same
 * dot products in the same order, and the two-pass Gram-Schmidt with a
 * lane's unfilled frame vectors held at zero (projecting on a zero vector
 * subtracts +0: an exact no-op). Lanes whose window the scalar code would
 * rescale, or with a non-finite value, get nb = -1 (the caller solves them
 * itself).
 *
 * What is left out is exact to leave out: a step no lane can take (every
 * lane full, or every lane's vector at the noise floor) changes nothing;
 * the projections run over the slots some lane of the groups may hold, not
 * over all earlier steps' slots (the others are zero); at the first kept
 * vector no projection has run, so its residual norm is its norm; and the
 * middle value's centred coordinate is +0 (x - x), so z_3 = +0.
 */
static inline vd dot_lanes(const vd *a, const vd *b, size_t d)
{
    vd s = splat(0.0);
    for (size_t c = 0; c < d; c++)
        s = s + a[c] * b[c];
    return s;
}

/* The same sum of squares without the leading +0: a square is never -0, so
 * 0 + a0 a0 = a0 a0 and the rest of the sum is the same. */
static inline vd dot_sq(const vd *a, size_t d)
{
    vd s = a[0] * a[0];
    for (size_t c = 1; c < d; c++)
        s = s + a[c] * a[c];
    return s;
}

/* a > b ? a : b, lane-wise (b where either is NaN): one instruction where
 * the path has it. */
static inline vd max_lanes(vd a, vd b)
{
#if defined(__AVX512F__) && WB_LANES == 8
    return (vd)_mm512_max_pd((__m512d)a, (__m512d)b);
#elif defined(__AVX__) && WB_LANES == 4
    return (vd)_mm256_max_pd((__m256d)a, (__m256d)b);
#else
    return sel(lt(b, a), a, b);
#endif
}

/* Groups of WB_LANES windows that go through each step together (the loops
 * over g), so that the chains of square roots and divisions of one group
 * overlap the other's; each group's arithmetic is the one-group code's, in
 * the same order. Windows per chunk: the rows' keys of a chunk are computed
 * once for the five windows that share each row. */
enum { FRAME_G = 4, FRAME_CHUNK = 32 };

#define FRAME_DIM 2
#define FRAME_STEP frame_step_2
#define FRAME_OUT frame_out_2
#define FRAME_LANES frame_lanes_2
#include "window_frame_impl.h"
#undef FRAME_DIM
#undef FRAME_STEP
#undef FRAME_OUT
#undef FRAME_LANES
#define FRAME_DIM 3
#define FRAME_STEP frame_step_3
#define FRAME_OUT frame_out_3
#define FRAME_LANES frame_lanes_3
#include "window_frame_impl.h"
#undef FRAME_DIM
#undef FRAME_STEP
#undef FRAME_OUT
#undef FRAME_LANES
#define FRAME_DIM 4
#define FRAME_STEP frame_step_4
#define FRAME_OUT frame_out_4
#define FRAME_LANES frame_lanes_4
#include "window_frame_impl.h"
#undef FRAME_DIM
#undef FRAME_STEP
#undef FRAME_OUT
#undef FRAME_LANES
#define FRAME_DIM L1S_FRAME_BATCH_DMAX
#define FRAME_STEP frame_step_n
#define FRAME_OUT frame_out_n
#define FRAME_LANES frame_lanes_n
#include "window_frame_impl.h"
#undef FRAME_DIM
#undef FRAME_STEP
#undef FRAME_OUT
#undef FRAME_LANES

/* One function per d (each compiled on its own: in one function the four
 * bodies' register allocation made d = 3 about 10 % slower). */
#define FRAME_FIXED(name, body, dim)                                                               \
    static __attribute__((noinline)) void name(size_t nw, const double *X, size_t ld,              \
                                               const double *du, double *E, double *hs,            \
                                               size_t stride, int *nb)                             \
    {                                                                                              \
        body(nw, dim, X, ld, du, E, hs, stride, nb);                                               \
    }
FRAME_FIXED(frame_d2, frame_lanes_2, 2)
FRAME_FIXED(frame_d3, frame_lanes_3, 3)
FRAME_FIXED(frame_d4, frame_lanes_4, 4)
#undef FRAME_FIXED

void WB_FRAME_FUNC(size_t nw, size_t d, const double *X, size_t ld, const double *du, double *E,
                   double *hs, size_t stride, int *nb)
{
    switch (d) {
    case 2:
        frame_d2(nw, X, ld, du, E, hs, stride, nb);
        break;
    case 3:
        frame_d3(nw, X, ld, du, E, hs, stride, nb);
        break;
    case 4:
        frame_d4(nw, X, ld, du, E, hs, stride, nb);
        break;
    default:
        frame_lanes_n(nw, d, X, ld, du, E, hs, stride, nb);
        break;
    }
}
