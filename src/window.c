/*
 * The five-point window (shared/docs/window-math.md, sections 2 to 4).
 *
 * The middle derivative minimises F(b) = phi_left(b) + phi_right(b), a convex
 * function whose derivative F' is the sum of the two sides' phi'. Each side's
 * phi' is piecewise: constant regimes with exact values (0, +-1, +-8K/3,
 * +-5/3) and rational regimes
 *
 *     phi'(b) = sign(y) (5/3 - (2/3) (delta / y)^2),   y = b - h + delta,
 *
 * (the table of section 3 rewritten in one formula). Every finite end of a
 * rational regime touches a constant regime, so F' at every piece end is a
 * sum of exact constants: flat bottoms come out exactly flat and the
 * tie-break clamp((h2 + h3) / 2, alpha1, alpha2) is decided without
 * rounding (the trap of section 4). Inside a piece the zero of F' has a
 * closed form unless both sides are rational with the same sign of y; that
 * one case runs a bracketed Newton-bisection to adjacent doubles.
 */
#include "window.h"

#include <math.h>

#define K_CH 1.5497035468911724427 /* 8K/3, clamped high (section 3) */
#define K_FIVE3 (5.0 / 3.0)        /* the slope of phi far away, and at delta = 0 */
#define K_TWO3 (2.0 / 3.0)
#define K_BP_HI 1.3874258867227931107 /* (sqrt(10) + 1) / 3: clamped high ends */
#define K_Y_HI 0.72075922005612644400 /* 1/K - 1: y* clamp, upper factor */
#define K_Y_LO 2.7207592200561264440  /* 1/K + 1: y* clamp, lower factor */

/* One side's phi' as a function of b: nb sorted breakpoints p, regime r
 * between p[r-1] and p[r]. lo/hi: exact value at the regime's left/right end
 * (the value itself for a constant regime); sg: 0 for constant, else the sign
 * of y in that rational regime. */
typedef struct side {
    int nb;
    double p[5];
    double lo[6], hi[6];
    signed char sg[6];
    double y0;    /* y = b - y0 */
    double delta; /* rational regimes: phi' = sg (5/3 - 2/3 (delta/y)^2) */
} side;

static void set_regime(side *s, int r, double lo, double hi, int sg)
{
    s->lo[r] = lo;
    s->hi[r] = hi;
    s->sg[r] = (signed char)sg;
}

/* phi'(b - h; delta) of section 3 (regime table from its five regimes and
 * the symmetry phi(x; delta) = phi(-x; -delta)). */
static void side_phi(side *s, double h, double delta)
{
    s->y0 = h - delta;
    s->delta = delta;
    if (delta > 0) {
        s->nb = 5;
        s->p[0] = h - 2 * delta;
        s->p[1] = h - 0.5 * delta;
        s->p[2] = h + L1S_R * delta;
        s->p[3] = h;
        s->p[4] = h + K_BP_HI * delta;
        set_regime(s, 0, -K_FIVE3, -1, -1);
        set_regime(s, 1, -1, -1, 0);
        set_regime(s, 2, -1, 0, 1);
        set_regime(s, 3, 0, 0, 0);
        set_regime(s, 4, K_CH, K_CH, 0);
        set_regime(s, 5, K_CH, K_FIVE3, 1);
    } else if (delta < 0) {
        s->nb = 5;
        s->p[0] = h + K_BP_HI * delta;
        s->p[1] = h;
        s->p[2] = h + L1S_R * delta;
        s->p[3] = h - 0.5 * delta;
        s->p[4] = h - 2 * delta;
        set_regime(s, 0, -K_FIVE3, -K_CH, -1);
        set_regime(s, 1, -K_CH, -K_CH, 0);
        set_regime(s, 2, 0, 0, 0);
        set_regime(s, 3, 0, 1, -1);
        set_regime(s, 4, 1, 1, 0);
        set_regime(s, 5, 1, K_FIVE3, 1);
    } else { /* phi = (5/3) |x| */
        s->nb = 1;
        s->p[0] = h;
        set_regime(s, 0, -K_FIVE3, -K_FIVE3, 0);
        set_regime(s, 1, K_FIVE3, K_FIVE3, 0);
    }
}

/* The one-interval side c |b - h| (a free end next to the middle). */
static void side_abs(side *s, double h)
{
    s->nb = 1;
    s->p[0] = h;
    s->y0 = h;
    s->delta = 0;
    set_regime(s, 0, -L1S_C, -L1S_C, 0);
    set_regime(s, 1, L1S_C, L1S_C, 0);
}

static double rational(const side *s, int r, double b)
{
    double t = s->delta / (b - s->y0);
    double v = K_FIVE3 - K_TWO3 * (t * t);
    return s->sg[r] > 0 ? v : -v;
}

/* Value of phi' in regime r at b, the piece's end; own: b is this side's own
 * breakpoint bounding regime r, where the exact end value is used. */
static double value_at(const side *s, int r, double b, int own, int right)
{
    if (own || s->sg[r] == 0)
        return right ? s->hi[r] : s->lo[r];
    return rational(s, r, b);
}

static double bp_right(const side *s, int r) { return r < s->nb ? s->p[r] : INFINITY; }
static double bp_left(const side *s, int r) { return r > 0 ? s->p[r - 1] : -INFINITY; }

static double f_prime(const side *a, int ra, const side *b, int rb, double x)
{
    return value_at(a, ra, x, 0, 0) + value_at(b, rb, x, 0, 0);
}

/* Zero of F' inside the piece (lo, hi), where F'(lo+) < 0 < F'(hi-). */
static double piece_root(const side *a, int ra, const side *b, int rb, double lo,
                         double hi, double vlo)
{
    const side *ratl = a;
    int rr = ra;
    double c = 0;
    if (a->sg[ra] == 0) { /* a constant, b rational */
        c = a->lo[ra];
        ratl = b;
        rr = rb;
    } else if (b->sg[rb] == 0) {
        c = b->lo[rb];
    } else if (a->sg[ra] != b->sg[rb]) {
        /* Opposite signs: |delta_a / y_a| = |delta_b / y_b|, linear in b. */
        double da = fabs(a->delta), db = fabs(b->delta);
        double x = (da * b->y0 + db * a->y0) / (da + db);
        return x < lo ? lo : x > hi ? hi : x;
    } else {
        /* Same signs: F' is smooth and increasing on the piece; Newton steps
         * inside the bracket, bisection when one does not halve it. Ends
         * when the bracket holds adjacent doubles (at most a few thousand
         * halvings even over the whole double range). */
        double x = 0.5 * lo + 0.5 * hi, width = hi - lo;
        (void)vlo;
        for (int it = 0; it < 10000; it++) {
            double f = f_prime(a, ra, b, rb, x);
            if (f == 0)
                return x;
            if (f < 0)
                lo = x;
            else
                hi = x;
            double ya = x - a->y0, yb = x - b->y0;
            double ta = a->delta / ya, tb = b->delta / yb;
            /* d/db phi' = (4/3) delta^2 / |y|^3 */
            double fp = 2 * K_TWO3 * (ta * ta / fabs(ya) + tb * tb / fabs(yb));
            double nx = x - f / fp;
            if (!(nx > lo && nx < hi) || ((it & 3) == 3 && hi - lo > 0.5 * width)) {
                nx = 0.5 * lo + 0.5 * hi;
                width = hi - lo;
            }
            if (nx <= lo || nx >= hi || nx == x)
                return x;
            x = nx;
        }
        return x;
    }
    /* One rational side with sign s against a constant c:
     * s (5/3 - 2/3 (delta/y)^2) = -c  =>  |y| = |delta| sqrt(2 / (5 + 3 s c)). */
    double s = ratl->sg[rr];
    double y = s * fabs(ratl->delta) * sqrt(2.0 / (5.0 + 3.0 * s * c));
    double x = ratl->y0 + y;
    return x < lo ? lo : x > hi ? hi : x;
}

/* The minimiser of F = side a + side b closest to m: clamp(m, alpha1, alpha2). */
static double solve_mid(const side *a, const side *b, double m)
{
    /* alpha1: walk the pieces upwards to the first point with F'_+ >= 0. */
    int ra = 0, rb = 0;
    double left = -INFINITY, alpha1;
    for (;;) {
        double pa = bp_right(a, ra), pb = bp_right(b, rb);
        double right = pa < pb ? pa : pb;
        double vl = value_at(a, ra, left, left == bp_left(a, ra), 0) +
                    value_at(b, rb, left, left == bp_left(b, rb), 0);
        if (vl >= 0) {
            alpha1 = left;
            break;
        }
        double vr = value_at(a, ra, right, right == pa, 1) +
                    value_at(b, rb, right, right == pb, 1);
        if (vr > 0) {
            /* Unique zero inside a strictly increasing piece: the answer. */
            return piece_root(a, ra, b, rb, left, right, vl);
        }
        left = right;
        while (ra < a->nb && a->p[ra] == left)
            ra++;
        while (rb < b->nb && b->p[rb] == left)
            rb++;
    }
    if (m <= alpha1)
        return alpha1;
    /* alpha2: walk downwards to the last point with F'_- <= 0. */
    ra = a->nb;
    rb = b->nb;
    double right = INFINITY, alpha2;
    for (;;) {
        double pa = bp_left(a, ra), pb = bp_left(b, rb);
        double lft = pa > pb ? pa : pb;
        double vr = value_at(a, ra, right, right == bp_right(a, ra), 1) +
                    value_at(b, rb, right, right == bp_right(b, rb), 1);
        if (vr <= 0) {
            alpha2 = right;
            break;
        }
        double vl = value_at(a, ra, lft, lft == pa, 0) + value_at(b, rb, lft, lft == pb, 0);
        if (vl < 0) {
            alpha2 = piece_root(a, ra, b, rb, lft, right, vl);
            break;
        }
        right = lft;
        while (ra > 0 && a->p[ra - 1] == right)
            ra--;
        while (rb > 0 && b->p[rb - 1] == right)
            rb--;
    }
    return m < alpha2 ? m : alpha2;
}

double l1s_side_y(double x, double delta)
{
    if (x > 0) {
        double lo = -K_Y_LO * x, hi = K_Y_HI * x;
        return delta < lo ? lo : delta > hi ? hi : delta;
    }
    if (x < 0) { /* y*(x, delta) = -y*(-x, -delta) */
        double lo = K_Y_HI * x, hi = -K_Y_LO * x;
        return delta < lo ? lo : delta > hi ? hi : delta;
    }
    return 0;
}

double l1s_window_b3(double h1, double h2, double h3, double h4)
{
    side a, b;
    side_phi(&a, h2, h1 - h2);
    side_phi(&b, h3, h4 - h3);
    return solve_mid(&a, &b, 0.5 * h2 + 0.5 * h3);
}

void l1s_window5(const double h[4], double b[5])
{
    double b3 = l1s_window_b3(h[0], h[1], h[2], h[3]);
    double b2 = h[1] + l1s_side_y(b3 - h[1], h[0] - h[1]);
    double b4 = h[2] + l1s_side_y(b3 - h[2], h[3] - h[2]);
    b[0] = h[0] + L1S_R * (b2 - h[0]);
    b[1] = b2;
    b[2] = b3;
    b[3] = b4;
    b[4] = h[3] + L1S_R * (b4 - h[3]);
}

void l1s_window3(const double h[2], double b[3])
{
    /* c|b2 - h1| + c|b2 - h2| is flat between the slopes: take the mean. */
    double b2 = 0.5 * h[0] + 0.5 * h[1];
    b[0] = h[0] + L1S_R * (b2 - h[0]);
    b[1] = b2;
    b[2] = h[1] + L1S_R * (b2 - h[1]);
}

void l1s_window4(const double h[3], double b[4])
{
    /* Solve once with b2 as the middle (tie-break to (h1+h2)/2) and once with
     * b3 (tie-break to (h2+h3)/2), and average the two minimisers: the
     * minimiser set is convex, and the average is exactly mirror symmetric. */
    side a, s;
    side_abs(&a, h[0]);
    side_phi(&s, h[1], h[2] - h[1]);
    double b2l = solve_mid(&a, &s, 0.5 * h[0] + 0.5 * h[1]);
    double b3l = h[1] + l1s_side_y(b2l - h[1], h[2] - h[1]);
    side_phi(&s, h[1], h[0] - h[1]);
    side_abs(&a, h[2]);
    double b3r = solve_mid(&s, &a, 0.5 * h[1] + 0.5 * h[2]);
    double b2r = h[1] + l1s_side_y(b3r - h[1], h[0] - h[1]);
    double b2 = 0.5 * b2l + 0.5 * b2r, b3 = 0.5 * b3l + 0.5 * b3r;
    b[0] = h[0] + L1S_R * (b2 - h[0]);
    b[1] = b2;
    b[2] = b3;
    b[3] = h[2] + L1S_R * (b3 - h[2]);
}
