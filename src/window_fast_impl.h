/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The fast path of the batched window solver (included by
 * window_batch_impl.h, after solve_lanes): the scalar solver's bits on
 * every lane it can decide, and a doubt mask for the others, which the
 * caller solves with l1s_window_b3 or solve_lanes (both exact on every
 * lane). docs/method.md section 4 has the mathematics; the argument in
 * short:
 *
 * - Mirroring. A window with h2 > h3 is negated (every operation of the
 *   solver is odd, so the negated window's answer is the negated answer
 *   to the bit, except for the sign of a zero answer: see the end of
 *   solve_fast). Then
 *   h2 < h3, m = (h2 + h3) / 2 lies between them, and on [h2, h3] side a's
 *   phi' is >= 0 and side b's <= 0. So F'(h2-) <= 0 <= F'(h3+): the walk
 *   to the right stops at h3 at the latest, the walk to the left at h2.
 *   The only breakpoints the walks can visit are side a's from h2 up
 *   (h2 itself, and for delta_a > 0 one more, for delta_a < 0 three) and
 *   side b's up to h3: at most eight candidates. A lane with fewer fills
 *   the free slots with copies of one of its candidates (a copy changes no
 *   minimum).
 * - One walk. A lane walking left is solved as its reversed negated
 *   window (-h4, -h3, -h2, -h1), whose sides are the original ones swapped
 *   and negated to the bit, so every lane walks right over seven
 *   candidates (the walk right never stops at side a's kink).
 * - Decisions without division. At a candidate x, F'(x+-) is a constant
 *   of x's own side (exact) plus the other side's phi'(x): a constant of
 *   its regime (then the sum's sign is exact), or rational,
 *   s (5/3 - 2/3 (delta / y)^2) with y = x - y0 rounded as the scalar
 *   rounds it. The scalar's sign of own + that is the sign of
 *   G = (own + s 5/3) y^2 - s 2/3 delta^2 whenever |G| exceeds a margin of
 *   2^-46 (4 y^2 + delta^2) + 2^-1020 (the scalar's rounding and ours stay
 *   far below it); inside the margin the lane is doubted.
 * - Exact ends. Each regime boundary between a rational and a constant
 *   regime is assigned to the constant side (x == p picks the constant),
 *   which is the value the scalar takes there (its table's end values
 *   equal the neighbouring constant); the kinks h2 and h3 have their own
 *   left and right constants. So equal breakpoints of different sides
 *   need no special case. Equal breakpoints within a side (0 < |delta|
 *   below 2^-40 |h|; delta = 0 is the one-kink side (5/3) |b - h|) and m
 *   not strictly between h2 and h3 are doubted, except h2 == h3 == m,
 *   whose answer is m.
 * - The walk is then a masked minimum over the candidates, the stopping
 *   rule and the root test the scalar's, at m the scalar's own expressions
 *   (with its two divisions), and inside the piece the scalar's closed
 *   forms on the same operands.
 */

#define WF_MARGIN 0x1p-46
#define WF_FLOOR 0x1p-1020 /* above every absolute rounding error near underflow */

/* a b + c (fused where the path has it: only signs within the margin
 * depend on it, and those lanes are doubted); k ? a b - c : a. */
static inline vd wf_fma(vd a, vd b, vd c)
{
#ifdef WB_FMA
    return WB_FMA(a, b, c);
#else
    return a * b + c;
#endif
}

static inline vd wf_mask_fms(vd a, wb_mask k, vd b, vd c)
{
#ifdef WB_MASK_FMS
    return WB_MASK_FMS(a, k, b, c);
#else
    return sel(k, a * b - c, a);
#endif
}

static inline vd wf_min(vd a, vd b)
{
#ifdef WB_MIN
    return WB_MIN(a, b);
#else
    return sel(lt(b, a), b, a);
#endif
}

static inline vd wf_max(vd a, vd b)
{
#ifdef WB_MAX
    return WB_MAX(a, b);
#else
    return sel(lt(a, b), b, a);
#endif
}

/* One side as seen from the other: A (x >= h2): x <= q1 -> c1, x < q2 ->
 * rational with sign -1, x <= q3 -> c3, else rational +1. B (x <= h3):
 * x < q1 -> rational -1, x <= q2 -> c1, x < q3 -> rational +1, else c3. */
typedef struct wf_side {
    vd q1, q2, q3, c1, c3;
    vd y0, delta;
    vd w;   /* 2/3 delta^2 */
    vd d2m; /* the margin's delta part */
} wf_side;

/* The walk (every lane walks right, see solve_fast): best is the first
 * candidate x > mz with F'(x+) >= 0. */
typedef struct wf_walk {
    vd mz, best;
    wb_mask doubt;
} wf_walk;

/* The other side at x, for G = (own + k1) Y2 - k2: a constant regime has
 * k1 = its constant, and G = own + k1 (rat clear); a rational one
 * k1 = +-5/3, Y2 = y^2, k2 = +-2/3 delta^2 and the margin M. */
typedef struct wf_val {
    wb_mask rat;
    vd k1, k2, Y2, M;
} wf_val;

/* Side A (x >= h2 matters): x <= q1 -> c1, x < q2 -> rational -1,
 * x <= q3 -> c3, else rational +1. */
static inline __attribute__((always_inline)) wf_val wf_val_a(const wf_side *s, vd x)
{
    wf_val v;
    vd Y = x - s->y0, Y2 = Y * Y;
    wb_mask m1 = le(x, s->q1), m2 = lt(x, s->q2), n3 = lt(s->q3, x);
    v.k1 = sel(m1, s->c1, sel(m2, splat(-WB_FIVE3), sel(n3, splat(WB_FIVE3), s->c3)));
    v.rat = mandn(m1, mor(m2, n3));
    v.k2 = sel(m2, -s->w, s->w);
    v.Y2 = Y2;
    v.M = wf_fma(Y2, splat(4.0 * WF_MARGIN), s->d2m);
    return v;
}

/* Side B (x <= h3 matters): x < q1 -> rational -1, x <= q2 -> c1,
 * x < q3 -> rational +1, else c3. */
static inline __attribute__((always_inline)) wf_val wf_val_b(const wf_side *s, vd x)
{
    wf_val v;
    vd Y = x - s->y0, Y2 = Y * Y;
    wb_mask n1 = lt(x, s->q1), n2 = le(x, s->q2), n3 = lt(x, s->q3);
    v.k1 = sel(n1, splat(-WB_FIVE3), sel(n2, s->c1, sel(n3, splat(WB_FIVE3), s->c3)));
    v.rat = mor(n1, mandn(n2, n3));
    v.k2 = sel(n1, -s->w, s->w);
    v.Y2 = Y2;
    v.M = wf_fma(Y2, splat(4.0 * WF_MARGIN), s->d2m);
    return v;
}

/* One candidate x, the other side's value o there, oc its own constant
 * just right of x. */
static inline __attribute__((always_inline)) void wf_step(wf_walk *w, vd x, vd oc, wf_val o)
{
    vd gc = wf_mask_fms(oc + o.k1, o.rat, o.Y2, o.k2);
    w->doubt = mor(w->doubt, mle(o.rat, vabs(gc), o.M));
    wb_mask stops = mle(lt(w->mz, x), splat(0.0), gc);
    w->best = wf_min(w->best, sel(stops, x, splat(INFINITY)));
}

/* The scalar's phi' at m (not a kink of either side): the regime wf_val
 * finds there, its constant, or its rational expression with the scalar's
 * division (k1 = +-5/3 gives the sign). */
static inline vd wf_at_m(const wf_side *s, wf_val v, vd m)
{
    vd t = s->delta / (m - s->y0);
    vd r = WB_FIVE3 - WB_TWO3 * (t * t);
    return sel(v.rat, sel(lt(v.k1, splat(0.0)), -r, r), v.k1);
}

static inline void wf_side_common(wf_side *s, vd h, vd delta)
{
    s->y0 = h - delta;
    s->delta = delta;
    vd d2 = delta * delta;
    s->w = WB_TWO3 * d2;
    s->d2m = d2 * WF_MARGIN + WF_FLOOR;
}

/* The lanes' middle derivatives where *doubt is clear (lanes of `ok`
 * only; others are left to the caller). */
static inline __attribute__((always_inline)) vd solve_fast(vd g1, vd g2, vd g3, vd g4, wb_mask ok,
                                                           wb_mask *doubt_out)
{
    const vd zero = splat(0.0), inf = splat(INFINITY);
    const vd ch = splat(WB_CH), five3 = splat(WB_FIVE3);
    wb_mask flip = lt(g3, g2);
    vm fm = (vm)sel(flip, splat(-0.0), zero);
    vd h1 = (vd)((vm)g1 ^ fm), h2 = (vd)((vm)g2 ^ fm), h3 = (vd)((vm)g3 ^ fm),
       h4 = (vd)((vm)g4 ^ fm);
    vd da = h1 - h2, db = h4 - h3;
    vd m = 0.5 * h2 + 0.5 * h3;
    /* The weight of the root between two rational regimes of opposite
     * signs (piece_root), first: a division off the critical path. */
    vd ada = vabs(da), adb = vabs(db);
    vd wa = ada / (ada + adb);
    wb_mask nega = lt(da, zero), negb = lt(db, zero);
    wb_mask zera = eq(da, zero), zerb = eq(db, zero); /* (5/3) |b - h|: one kink */
    /* Doubted: a side with (nearly) equal breakpoints, m on a kink. */
    wb_mask doubt = mor(mandn(mor(zera, lt(0x1p-40 * vabs(h2), vabs(da))), ok),
                        mandn(mor(zerb, lt(0x1p-40 * vabs(h3), vabs(db))), ok));
    /* m strictly inside (h2, h3) (not so for h2 == h3, nor where the
     * halves of subnormals round). */
    doubt = mor(doubt, mandn(mand(lt(h2, m), lt(m, h3)), ok));

    /* Side a from h2 up (its breakpoints as src/window.c computes them). */
    wf_side A, B;
    wf_side_common(&A, h2, da);
    vd a_hi = h2 + WB_BP_HI * da;
    A.q1 = sel(zera, inf, sel(nega, h2 + L1S_R * da, a_hi));
    A.q2 = sel(zera, inf, sel(nega, h2 - 0.5 * da, a_hi));
    A.q3 = sel(zera, inf, sel(nega, h2 - 2.0 * da, a_hi));
    A.c1 = sel(zera, five3, sel(nega, zero, ch));
    A.c3 = sel(zera, five3, sel(nega, splat(1.0), ch));
    /* Side b up to h3. */
    wf_side_common(&B, h3, db);
    vd b_hi = h3 + WB_BP_HI * db, b_m2 = h3 - 2.0 * db;
    vd b_mh = h3 - 0.5 * db, b_r = h3 + L1S_R * db;
    B.q1 = sel(zerb, -inf, sel(negb, b_hi, b_m2));
    B.q2 = sel(mor(zerb, negb), h3, b_mh);
    B.q3 = sel(mor(zerb, negb), h3, b_r);
    B.c1 = sel(zerb, -five3, sel(negb, -ch, splat(-1.0)));
    B.c3 = sel(zerb, -five3, sel(negb, -ch, zero));

    /* F' at m: right, left, or m itself. */
    vd fmv = wf_at_m(&A, wf_val_a(&A, m), m) + wf_at_m(&B, wf_val_b(&B, m), m);
    wb_mask go_r = lt(fmv, zero), go_m = eq(fmv, zero);

    /* Every lane walks right: a lane walking left (sg = -0.0) is solved as
     * the window (-h4, -h3, -h2, -h1), whose side a (P) is side b negated
     * and side b (Q) side a negated (each breakpoint the negated one, to
     * the bit; the regimes' order and their inclusive ends carry over), and
     * its answer negated back. */
    wb_mask go_l = mandn(go_r, eq(zero, zero));
    vm sg = (vm)sel(go_l, splat(-0.0), zero);
#define WF_PICK(l, r) ((vd)((vm)sel(go_l, (l), (r)) ^ sg))
    wf_side P, Q;
    P.q1 = WF_PICK(B.q3, A.q1);
    P.q2 = WF_PICK(B.q2, A.q2);
    P.q3 = WF_PICK(B.q1, A.q3);
    P.c1 = WF_PICK(B.c3, A.c1);
    P.c3 = WF_PICK(B.c1, A.c3);
    P.y0 = WF_PICK(B.y0, A.y0);
    P.delta = WF_PICK(B.delta, A.delta);
    P.w = sel(go_l, B.w, A.w);
    P.d2m = sel(go_l, B.d2m, A.d2m);
    Q.q1 = WF_PICK(A.q3, B.q1);
    Q.q2 = WF_PICK(A.q2, B.q2);
    Q.q3 = WF_PICK(A.q1, B.q3);
    Q.c1 = WF_PICK(A.c3, B.c1);
    Q.c3 = WF_PICK(A.c1, B.c3);
    Q.y0 = WF_PICK(A.y0, B.y0);
    Q.delta = WF_PICK(A.delta, B.delta);
    Q.w = sel(go_l, A.w, B.w);
    Q.d2m = sel(go_l, A.d2m, B.d2m);
    /* Q's kink (the right walk's last stop) and the constant just right of
     * it: h3 and b's, or -h2 and minus a's just left of h2. */
    vd a_dn = sel(zera, -five3, sel(nega, -ch, zero));
    vd b_up = sel(zerb, five3, sel(negb, zero, ch));
    vd qk = WF_PICK(h2, h3), qk_up = WF_PICK(a_dn, b_up);
    vd mz = (vd)((vm)m ^ sg);
#undef WF_PICK

    /* The candidates beyond m: P's breakpoints from its kink up (its kink
     * is below m), Q's up to its kink, each with its own constant just
     * right of it. A lane with fewer has copies (a copy of Q's kink with
     * another constant may stop there too, never elsewhere); a zero side's
     * are at infinity. */
    wf_walk w;
    w.mz = mz;
    w.best = inf;
    w.doubt = doubt;
    wf_step(&w, P.q1, P.c1, wf_val_b(&Q, P.q1));
    wf_step(&w, P.q2, P.c3, wf_val_b(&Q, P.q2));
    wf_step(&w, P.q3, P.c3, wf_val_b(&Q, P.q3));
    wf_step(&w, Q.q1, Q.c1, wf_val_a(&P, Q.q1));
    wf_step(&w, Q.q2, Q.c1, wf_val_a(&P, Q.q2));
    wf_step(&w, Q.q3, Q.c3, wf_val_a(&P, Q.q3));
    wf_step(&w, qk, qk_up, wf_val_a(&P, qk));
    doubt = w.doubt;
    vd stop = w.best;
    /* The root test at the stop, F'(stop-) > 0. The stop is a breakpoint
     * of one side, whose value there is a constant (just left of it too:
     * at Q's kink the generic value is the one left of it); the other
     * side's may be rational. */
    wf_val va = wf_val_a(&P, stop), vb = wf_val_b(&Q, stop);
    wb_mask srat = mor(va.rat, vb.rat);
    vd gs = wf_mask_fms(va.k1 + vb.k1, srat, sel(va.rat, va.Y2, vb.Y2), sel(va.rat, va.k2, vb.k2));
    doubt = mor(doubt, mor(mand(va.rat, vb.rat), mle(srat, vabs(gs), sel(va.rat, va.M, vb.M))));
    wb_mask root = lt(zero, gs);
    /* The piece before the stop starts at the last breakpoint before it
     * (each side's are in order) or at m. */
    vd pp = sel(lt(P.q3, stop), P.q3, sel(lt(P.q2, stop), P.q2, sel(lt(P.q1, stop), P.q1, -inf)));
    vd pq = sel(lt(Q.q3, stop), Q.q3, sel(lt(Q.q2, stop), Q.q2, sel(lt(Q.q1, stop), Q.q1, -inf)));
    vd lo = wf_max(mz, wf_max(pp, pq)), hi = stop;

    /* The regimes on that piece, left of the stop. */
    wb_mask qa1 = le(stop, P.q1), qa2 = le(stop, P.q2), qa3 = le(stop, P.q3);
    wb_mask qb1 = le(stop, Q.q1), qb2 = le(stop, Q.q2), qb3 = le(stop, Q.q3);
    vd one = splat(1.0), mone = splat(-1.0);
    vd sa = sel(qa1, zero, sel(qa2, mone, sel(qa3, zero, one)));
    vd ca = sel(qa1, P.c1, P.c3);
    vd sb = sel(qb1, mone, sel(qb2, zero, sel(qb3, one, zero)));
    vd cb = sel(qb2, Q.c1, Q.c3);

    /* piece_root of src/window.c. */
    wb_mask aconst = eq(sa, zero), bconst = eq(sb, zero);
    vd c = sel(aconst, ca, cb);
    vd sr = sel(aconst, sb, sa);
    vd dr = sel(aconst, Q.delta, P.delta);
    vd y0r = sel(aconst, Q.y0, P.y0);
    /* sqrt(2 / (5 + 3 s c)) for the seven values s c can take: the
     * scalar's expression, folded by the compiler (correctly rounded, so
     * the same bits), picked by comparisons instead of a division and a
     * square root at the end of the dependency chain. 5 + 3 s c = 0 (a
     * rational +1 regime against the constant -5/3) has no root. */
    vd sc = sr * c;
    vd q = sel(eq(sc, splat(1.0)), splat(sqrt(2.0 / (5.0 + 3.0 * 1.0))), splat(sqrt(2.0 / 5.0)));
    q = sel(eq(sc, splat(-1.0)), splat(sqrt(2.0 / (5.0 + 3.0 * -1.0))), q);
    q = sel(eq(sc, ch), splat(sqrt(2.0 / (5.0 + 3.0 * WB_CH))), q);
    q = sel(eq(sc, -ch), splat(sqrt(2.0 / (5.0 + 3.0 * -WB_CH))), q);
    q = sel(eq(sc, five3), splat(sqrt(2.0 / (5.0 + 3.0 * WB_FIVE3))), q);
    vd y = sr * vabs(dr) * q;
    vd x_one = y0r + y;
    /* (not symmetric in the sides: in the original orientation) */
    vd x_opp = (vd)((vm)(wa * B.y0 + (1.0 - wa) * A.y0) ^ sg);
    vd x_same = 0.5 * lo + 0.5 * hi;
    vd xr = sel(mor(aconst, bconst), x_one, sel(eq(sa, sb), x_same, x_opp));
    xr = sel(lt(xr, lo), lo, sel(lt(hi, xr), hi, xr));

    vd res = (vd)((vm)sel(root, xr, stop) ^ sg);
    res = sel(go_m, m, res);
    /* A zero answer: its sign is the scalar's where it is m itself and the
     * lane was not mirrored, and where the walk stopped at Q's kink (not a
     * root) and no other breakpoint is a zero: the answer is then that
     * slope's own input bits, which the scalar returns too. (Another zero
     * breakpoint may carry the other sign, which mirroring does not keep,
     * and the scalar may stop at it; Q's slots 2 and 3 of a lane walking
     * right with delta_b <= 0 are copies of the kink.) Otherwise the lane
     * is doubted. */
    wb_mask zbad = mandn(mandn(flip, go_m), eq(res, zero));
    if (mask_any(zbad)) {
        wb_mask copies = mand(go_r, mor(negb, zerb));
        wb_mask other =
            mor(mor(eq(P.q1, zero), eq(P.q2, zero)), mor(eq(P.q3, zero), eq(Q.q1, zero)));
        other = mor(other, mandn(copies, mor(eq(Q.q2, zero), eq(Q.q3, zero))));
        wb_mask kink_ok = mandn(mor(root, mor(go_m, other)), eq(stop, qk));
        zbad = mandn(kink_ok, zbad);
    }
    doubt = mor(doubt, zbad);
    /* h2 == h3 == m: F'(m+) is a sum of two constants >= 0 and F'(m-) of
     * two <= 0 (the kinks' own constants), so the scalar answers m, for
     * any sides (no mirroring: h2 > h3 is false). */
    wb_mask flat = mand(eq(h2, h3), eq(m, h2));
    res = sel(flat, m, res);
    *doubt_out = mandn(flat, mand(doubt, ok));
    return (vd)((vm)res ^ fm);
}
