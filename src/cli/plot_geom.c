/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Plot geometry (plot_geom.h): pure functions, each loop bounded by the
 * size of its input (no loop steps a floating-point value towards a limit,
 * which never ends once the step is below the value's rounding).
 */
#include "plot_geom.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- axes ---- */

/* The exponent e with |v| < 2^e for the largest |v| (0 for zeros). */
static int exponent_of(double a, double b)
{
    double m = fmax(fabs(a), fabs(b));
    int e = 0;
    if (m > 0)
        frexp(m, &e);
    return e;
}

int plot_axis_init(plot_axis *a, double lo, double hi, double s0, double s1, int flip)
{
    memset(a, 0, sizeof *a);
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi) || !isfinite(s0) || !isfinite(s1) ||
        !(s0 < s1))
        return -1;
    a->lo = lo;
    a->hi = hi;
    a->s0 = s0;
    a->s1 = s1;
    a->flip = flip;
    /* Scaled so that the larger end lies in [0.5, 1): the width cannot
     * overflow, and subnormal ends become normal (scaling up is exact). */
    a->exp2 = exponent_of(lo, hi);
    a->ls = ldexp(lo, -a->exp2);
    a->w = ldexp(hi, -a->exp2) - a->ls;
    a->span = s1 - s0;
    return 0;
}

double plot_axis_px(const plot_axis *a, double v)
{
    double f = (ldexp(v, -a->exp2) - a->ls) / a->w * a->span;
    return a->flip ? a->s1 - f : a->s0 + f;
}

double plot_axis_dpx(const plot_axis *a, double dv)
{
    double f = ldexp(dv, -a->exp2) / a->w * a->span;
    return a->flip ? -f : f;
}

double plot_axis_dpx_exp(const plot_axis *a, double dv, int k)
{
    double f = ldexp(dv, -a->exp2 - k) / a->w * a->span;
    return a->flip ? -f : f;
}

int plot_axis_speed_exp(const plot_axis *a, double dv)
{
    if (dv == 0 || !isfinite(dv))
        return INT_MIN;
    int e, f;
    frexp(dv, &e);
    frexp(a->span / a->w, &f);
    return e - a->exp2 + f;
}

double plot_axis_scale(const plot_axis *a)
{
    return ldexp(a->span / a->w, -a->exp2);
}

double plot_axis_times_scale(const plot_axis *a, double v)
{
    return ldexp(v * (a->span / a->w), -a->exp2);
}

/* ---- the view ---- */

/* lo - pad and hi + pad, kept finite. */
static void widen(double *lo, double *hi, double pad)
{
    *lo = fmax(*lo - pad, -DBL_MAX);
    *hi = fmin(*hi + pad, DBL_MAX);
}

/* Data bounds with a margin: 4 % of the range, or for a single value 5 %
 * of it (0.5 for zero). */
static void pad_bounds(double *lo, double *hi)
{
    double range_h = *hi * 0.5 - *lo * 0.5;
    double pad = range_h > 0 ? range_h * 0.08 : *lo != 0 ? fabs(*lo) * 0.05 : 0.5;
    double l = *lo, h = *hi;
    widen(lo, hi, pad);
    /* At least one unit in the last place, where the pad is below the
     * values' rounding. */
    *lo = fmax(fmin(*lo, nextafter(l, -INFINITY)), -DBL_MAX);
    *hi = fmin(fmax(*hi, nextafter(h, INFINITY)), DBL_MAX);
}

/* The window of an axis, centre c and half-width hw in units of 2^e, back
 * to data units, kept finite. */
static void window_of(double c, double hw, int e, double *lo, double *hi)
{
    *lo = fmax(ldexp(c - hw, e), -DBL_MAX);
    *hi = fmin(ldexp(c + hw, e), DBL_MAX);
}

int plot_view_make(plot_view *v, const plot_view_spec *s)
{
    memset(v, 0, sizeof *v);
    double x0 = s->x0, x1 = s->x1, y0 = s->y0, y1 = s->y1;
    if (!isfinite(x0) || !isfinite(x1) || !isfinite(y0) || !isfinite(y1) || x1 < x0 || y1 < y0)
        return -1;
    double L = s->area[0], T = s->area[1], PW = s->area[2], PH = s->area[3];
    if (!(PW > 0) || !(PH > 0))
        return -1;
    double inset = 0;
    if (s->window) {
        if (!(x0 < x1) || !(y0 < y1))
            return -1;
    } else {
        pad_bounds(&x0, &x1);
        pad_bounds(&y0, &y1);
        inset = s->inset > 0 && 2 * s->inset < 0.5 * fmin(PW, PH) ? s->inset : 0;
    }
    /* Centres and half-widths in units of 2^e (one e for both axes when
     * the scales are equal), so that no step overflows. */
    int ex = exponent_of(x0, x1), ey = exponent_of(y0, y1);
    if (s->equal)
        ex = ey = ex > ey ? ex : ey;
    double cx = ldexp(x0, -ex) * 0.5 + ldexp(x1, -ex) * 0.5;
    double hx = ldexp(x1, -ex) * 0.5 - ldexp(x0, -ex) * 0.5;
    double cy = ldexp(y0, -ey) * 0.5 + ldexp(y1, -ey) * 0.5;
    double hy = ldexp(y1, -ey) * 0.5 - ldexp(y0, -ey) * 0.5;
    /* Screen half-spans for the data (inside the inset). */
    double ax = PW / 2 - inset, ay = PH / 2 - inset;
    if (s->equal) {
        /* px per 2^e: the smaller of the two fits. */
        double kx = hx > 0 ? ax / hx : INFINITY, ky = hy > 0 ? ay / hy : INFINITY;
        double k = fmin(kx, ky);
        if (!isfinite(k) || !(k > 0))
            return -1;
        if (s->window) {
            /* Exactly the window; the area shrinks to its shape. */
            double pw = fmin(PW, 2 * hx * k), ph = fmin(PH, 2 * hy * k);
            L += (PW - pw) / 2;
            T += (PH - ph) / 2;
            PW = pw;
            PH = ph;
        } else {
            /* The whole area at that scale; the window widens. */
            hx = (PW / 2) / k;
            hy = (PH / 2) / k;
            window_of(cx, hx, ex, &x0, &x1);
            window_of(cy, hy, ey, &y0, &y1);
            /* Clamped at the end of double: the area shrinks instead. */
            double wx = ldexp(x1, -ex) * 0.5 - ldexp(x0, -ex) * 0.5;
            double wy = ldexp(y1, -ey) * 0.5 - ldexp(y0, -ey) * 0.5;
            if (wx < hx) {
                double pw = 2 * wx * k;
                L += (PW - pw) / 2;
                PW = pw;
            }
            if (wy < hy) {
                double ph = 2 * wy * k;
                T += (PH - ph) / 2;
                PH = ph;
            }
        }
    } else if (inset > 0) {
        /* Room for the inset at each axis's own scale. */
        window_of(cx, hx * (PW / 2) / ax, ex, &x0, &x1);
        window_of(cy, hy * (PH / 2) / ay, ey, &y0, &y1);
    }
    if (!(PW >= 1) || !(PH >= 1)) {
        /* A window of extreme shape: a line of one pixel at least. */
        double pw = fmax(PW, 1), ph = fmax(PH, 1);
        L -= (pw - PW) / 2;
        T -= (ph - PH) / 2;
        PW = pw;
        PH = ph;
    }
    v->L = L;
    v->T = T;
    v->PW = PW;
    v->PH = PH;
    if (plot_axis_init(&v->x, x0, x1, L, L + PW, 0) < 0 ||
        plot_axis_init(&v->y, y0, y1, T, T + PH, 1) < 0)
        return -1;
    return 0;
}

/* ---- ticks ---- */

void plot_shortest(char *buf, double v)
{
    if (v == 0) {
        snprintf(buf, PLOT_LABEL_CAP, "0");
        return;
    }
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, PLOT_LABEL_CAP, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* "1.5e+17" -> "1.5e17", "2e-07" -> "2e-7". */
static void tidy_exponent(char *s)
{
    char *e = strchr(s, 'e');
    if (!e)
        return;
    char *src = e + 1, *dst = e + 1;
    if (*src == '+')
        src++;
    else if (*src == '-')
        *dst++ = *src++;
    while (*src == '0' && src[1])
        src++;
    memmove(dst, src, strlen(src) + 1);
}

/* v with the digits of a step 10^k: fixed notation for moderate values,
 * else scientific with the digits down to 10^k. */
static void format_tick(char *buf, double v, int k)
{
    int lead = v == 0 ? 0 : (int)floor(log10(fabs(v)));
    if (k >= -5 && lead < 7 && lead >= -5) {
        snprintf(buf, PLOT_LABEL_CAP, "%.*f", k < 0 ? -k : 0, v);
    } else {
        int dec = lead - k;
        if (dec < 0)
            dec = 0;
        if (dec > 16)
            dec = 16;
        if (v == 0)
            snprintf(buf, PLOT_LABEL_CAP, "0");
        else
            snprintf(buf, PLOT_LABEL_CAP, "%.*e", dec, v);
        tidy_exponent(buf);
    }
}

/* "1.500000e17" -> "1.5e17", "2.000e17" -> "2e17" (fixed: unchanged). */
static void trim_mantissa(char *s)
{
    char *e = strchr(s, 'e'), *dot = strchr(s, '.');
    if (!e || !dot || dot > e)
        return;
    char *z = e;
    while (z > dot + 1 && z[-1] == '0')
        z--;
    if (z == dot + 1)
        z = dot;
    memmove(z, e, strlen(e) + 1);
}

static int labels_distinct(const plot_ticks *t)
{
    for (int i = 1; i < t->n; i++)
        if (strcmp(t->label[i], t->label[i - 1]) == 0)
            return 0;
    return 1;
}

/* Labels of the ticks' own values with the fewest significant digits that
 * keep them distinct and within a tenth of the closest spacing of their
 * ticks (17 digits always do: they read back exactly). */
static void exact_labels(plot_ticks *t)
{
    t->offset[0] = '\0';
    double gap = INFINITY;
    for (int i = 1; i < t->n; i++)
        gap = fmin(gap, t->v[i] - t->v[i - 1]);
    for (int prec = 1; prec <= 17; prec++) {
        int ok = 1;
        for (int i = 0; i < t->n && ok; i++) {
            if (t->v[i] == 0)
                strcpy(t->label[i], "0");
            else
                snprintf(t->label[i], PLOT_LABEL_CAP, "%.*g", prec, t->v[i]);
            tidy_exponent(t->label[i]);
            ok = fabs(strtod(t->label[i], NULL) - t->v[i]) <= 0.1 * gap;
        }
        if (ok && labels_distinct(t))
            return;
    }
    for (int i = 0; i < t->n; i++)
        plot_shortest(t->label[i], t->v[i]);
}

/* A round step (f * 10^k, f in {1, 2, 5}) near raw (> 0, finite), at
 * least min_step: *k receives the power. */
static double round_step(double raw, double min_step, int *k)
{
    static const double f[] = {1, 2, 5, 10};
    double target = fmax(raw, min_step);
    int p = (int)floor(log10(target));
    double unit = pow(10, p);
    if (!(unit > 0))
        unit = DBL_TRUE_MIN;
    double r = target / unit; /* in [1, 10) up to rounding */
    int j = raw >= min_step ? (r < 1.5 ? 0 : r < 3.5 ? 1 : r < 7.5 ? 2 : 3) : 0;
    if (raw < min_step) /* the smallest round step at or above min_step */
        while (j < 3 && f[j] * unit < min_step)
            j++;
    double step = f[j] * unit;
    if (j == 3)
        p++, step = pow(10, p);
    if (!isfinite(step)) /* 1e308 and above: only 1e308 itself */
        p = 308, step = 1e308;
    *k = p;
    return step;
}

void plot_ticks_make(plot_ticks *t, double lo, double hi, int target)
{
    memset(t, 0, sizeof *t);
    if (target < 2)
        target = 2;
    if (target > 10)
        target = 10;
    double mag = fmax(fabs(lo), fabs(hi));
    /* Multiples of the step must be told apart in double: the step is at
     * least 2^-50 of the largest value, four units in its last place (so
     * the multiple m of a tick, |m| < 2^50, is exact, and m * step rounds
     * once, to within a unit of the round value its label shows), and 16
     * subnormal units. */
    double min_step = fmax(mag * 0x1p-50, 16 * DBL_TRUE_MIN);
    double raw = (hi * 0.5 - lo * 0.5) * (2.0 / target);
    int k = 0;
    double step = round_step(raw > 0 ? raw : min_step, min_step, &k);
    double m0 = ceil(lo / step), m1 = floor(hi / step);
    int n = 0;
    double mult[PLOT_MAX_TICKS]; /* each tick's multiple of the step */
    if (m1 >= m0 && m1 - m0 < PLOT_MAX_TICKS) {
        /* An integer counter: m0 + i is exact (|m| < 2^50). */
        int count = (int)(m1 - m0);
        for (int i = 0; i <= count; i++) {
            double m = m0 + i;
            double v = m * step;
            if (v == 0)
                v = 0; /* no "-0" */
            if (v >= lo && v <= hi && (n == 0 || v > t->v[n - 1])) {
                mult[n] = m;
                t->v[n++] = v;
            }
        }
    }
    if (n < 2 || step < DBL_MIN) {
        /* Too narrow for two round ticks (or a subnormal step, whose
         * multiples are not the round values): the window's ends, or the
         * ticks themselves, labelled exactly. */
        if (n >= 2) {
            t->n = n;
            exact_labels(t);
            return;
        }
        t->n = 2;
        t->v[0] = lo;
        t->v[1] = hi;
        exact_labels(t);
        /* Long labels of ends of one sign within a factor two (so that
         * hi - lo is exact): the width from the first end. */
        if (strlen(t->label[0]) > 10 && (lo > 0 ? hi <= 2 * lo : hi < 0 && lo >= 2 * hi)) {
            snprintf(t->offset, sizeof t->offset, "%s%s", lo < 0 ? "" : "+", t->label[0]);
            strcpy(t->label[0], "0");
            plot_shortest(t->label[1], hi - lo);
        }
        return;
    }
    t->n = n;
    double big = fmax(fabs(t->v[0]), fabs(t->v[n - 1]));
    int sig = (int)floor(log10(big)) - k + 1;
    if (sig <= 6) {
        for (int i = 0; i < n; i++)
            format_tick(t->label[i], t->v[i], k);
    } else {
        /* Long values: the offset once, the ticks relative to it (an
         * integer multiple of the step, computed exactly so). */
        char off[PLOT_LABEL_CAP];
        format_tick(off, t->v[0], k);
        trim_mantissa(off);
        snprintf(t->offset, sizeof t->offset, "%s%s", t->v[0] < 0 ? "" : "+", off);
        for (int i = 0; i < n; i++)
            format_tick(t->label[i], (mult[i] - mult[0]) * step, k);
    }
    if (!labels_distinct(t))
        exact_labels(t);
}

/* ---- polylines ---- */

void plot_poly_free(plot_poly *p)
{
    free(p->X);
    free(p->Y);
    free(p->t);
    free(p->start);
    memset(p, 0, sizeof *p);
}

int plot_poly_reserve(plot_poly *p, size_t n)
{
    if (n <= p->cap)
        return 0;
    size_t cap = n > 2 * p->cap ? n : 2 * p->cap; /* geometric: appends stay linear */
    double *x = realloc(p->X, cap * sizeof(double));
    if (!x)
        return -1;
    p->X = x;
    double *y = realloc(p->Y, cap * sizeof(double));
    if (!y)
        return -1;
    p->Y = y;
    double *t = realloc(p->t, cap * sizeof(double));
    if (!t)
        return -1;
    p->t = t;
    p->cap = cap;
    return 0;
}

static int poly_reserve(plot_poly *p)
{
    if (p->n < p->cap)
        return 0;
    return plot_poly_reserve(p, p->cap ? p->cap * 2 : 1024);
}

/* Room for one more piece start and the final end marker. */
static int piece_reserve(plot_poly *p)
{
    if (p->npieces + 2 <= p->pcap)
        return 0;
    size_t cap = p->pcap ? p->pcap * 2 : 64;
    size_t *s = realloc(p->start, cap * sizeof(size_t));
    if (!s)
        return -1;
    p->start = s;
    p->pcap = cap;
    return 0;
}

int plot_poly_add(plot_poly *p, double X, double Y, double t)
{
    if (!p->open) {
        if (piece_reserve(p) < 0)
            return -1;
        p->start[p->npieces++] = p->n;
        p->open = 1;
    }
    if (poly_reserve(p) < 0)
        return -1;
    p->X[p->n] = X;
    p->Y[p->n] = Y;
    p->t[p->n] = t;
    p->n++;
    return 0;
}

int plot_poly_break(plot_poly *p)
{
    if (!p->open)
        return 0;
    p->open = 0;
    if (p->n - p->start[p->npieces - 1] < 2) { /* a lone point: dropped */
        p->n = p->start[p->npieces - 1];
        p->npieces--;
    }
    return 0;
}

int plot_poly_finish(plot_poly *p)
{
    plot_poly_break(p);
    if (piece_reserve(p) < 0)
        return -1;
    p->start[p->npieces] = p->n;
    return 0;
}

/* Liang-Barsky: the part [*a, *b] of the segment P + s D, s in [0, 1],
 * inside the box; 0 when none. */
static int clip_segment(double px, double py, double dx, double dy, plot_box b, double *a,
                        double *e)
{
    double s0 = 0, s1 = 1;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {px - b.x0, b.x1 - px, py - b.y0, b.y1 - py};
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0)
                return 0;
            continue;
        }
        double r = q[i] / p[i];
        if (p[i] < 0) {
            if (r > s1)
                return 0;
            if (r > s0)
                s0 = r;
        } else {
            if (r < s0)
                return 0;
            if (r < s1)
                s1 = r;
        }
    }
    *a = s0;
    *e = s1;
    return 1;
}

int plot_clip_polyline(const double *X, const double *Y, const double *t, size_t n, plot_box box,
                       plot_poly *out)
{
    if (plot_poly_break(out) < 0 || plot_poly_reserve(out, out->n + n + 16) < 0)
        return -1;
    for (size_t i = 0; i + 1 < n; i++) {
        double ax = X[i], ay = Y[i], bx = X[i + 1], by = Y[i + 1];
        double dx = bx - ax, dy = by - ay;
        double a, e;
        if (!isfinite(dx) || !isfinite(dy) || !clip_segment(ax, ay, dx, dy, box, &a, &e)) {
            if (plot_poly_break(out) < 0)
                return -1;
            continue;
        }
        double ta = t[i], dt = t[i + 1] - t[i];
        /* The ends: exact where the segment's end is inside. */
        double sx = a == 0 ? ax : ax + a * dx, sy = a == 0 ? ay : ay + a * dy;
        double ex = e == 1 ? bx : ax + e * dx, ey = e == 1 ? by : ay + e * dy;
        double st = a == 0 ? ta : ta + a * dt, et = e == 1 ? t[i + 1] : ta + e * dt;
        /* Keep the clipped ends on the box despite rounding. */
        sx = fmin(fmax(sx, box.x0), box.x1);
        sy = fmin(fmax(sy, box.y0), box.y1);
        ex = fmin(fmax(ex, box.x0), box.x1);
        ey = fmin(fmax(ey, box.y0), box.y1);
        if (!out->open || a > 0) {
            if (plot_poly_break(out) < 0 || plot_poly_add(out, sx, sy, st) < 0)
                return -1;
        }
        if (plot_poly_add(out, ex, ey, et) < 0)
            return -1;
        if (e < 1 && plot_poly_break(out) < 0)
            return -1;
    }
    return plot_poly_finish(out);
}

/* ---- simplification: the sleeve (cone) algorithm ---- */

size_t plot_simplify(const double *X, const double *Y, size_t n, double tol, unsigned char *keep)
{
    if (n == 0)
        return 0;
    memset(keep, 0, n);
    keep[0] = 1;
    size_t kept = 1, a = 0;
    const double pi = 3.14159265358979323846;
    while (a + 1 < n) {
        /* From anchor a: the directions that pass within tol of every
         * point so far form the cone [lo, hi] (angles relative to the
         * first point farther than tol); a point can end the run when its
         * direction lies in the cone and it is at least as far as every
         * point before it (so each projects inside the segment). */
        double lo = -INFINITY, hi = INFINITY, ref = 0, farthest = 0;
        int have_ref = 0;
        size_t last = a + 1;
        for (size_t j = a + 1; j < n; j++) {
            double dx = X[j] - X[a], dy = Y[j] - Y[a], r = hypot(dx, dy);
            double rel = 0;
            if (r > tol) {
                double th = atan2(dy, dx);
                if (!have_ref)
                    ref = th, have_ref = 1;
                rel = th - ref;
                if (rel > pi)
                    rel -= 2 * pi;
                else if (rel < -pi)
                    rel += 2 * pi;
            }
            int ok = r >= farthest && (r <= tol ? farthest <= tol : rel >= lo && rel <= hi);
            if (!ok)
                break;
            last = j;
            if (r > tol) {
                double half = asin(tol / r);
                lo = fmax(lo, rel - half);
                hi = fmin(hi, rel + half);
                farthest = r;
                if (lo > hi)
                    break;
            }
        }
        keep[last] = 1;
        kept++;
        a = last;
    }
    return kept;
}

size_t plot_simplify_cap(const plot_poly *p, double tol, size_t cap, unsigned char *keep)
{
    size_t total = 0;
    for (int round = 0; round < 48; round++, tol *= 1.6) {
        total = 0;
        for (size_t k = 0; k < p->npieces; k++) {
            size_t a = p->start[k], b = p->start[k + 1];
            total += plot_simplify(p->X + a, p->Y + a, b - a, tol, keep + a);
        }
        if (total <= cap)
            break;
    }
    return total;
}

/* ---- combs ---- */

double plot_poly_length(const plot_poly *p)
{
    double len = 0;
    for (size_t k = 0; k < p->npieces; k++)
        for (size_t i = p->start[k] + 1; i < p->start[k + 1]; i++)
            len += hypot(p->X[i] - p->X[i - 1], p->Y[i] - p->Y[i - 1]);
    return len;
}

size_t plot_teeth(const plot_poly *p, double gap, size_t max, double *X, double *Y, double *t,
                  size_t *piece)
{
    size_t n = 0;
    if (!(gap > 0))
        return 0;
    for (size_t k = 0; k < p->npieces && n < max; k++) {
        double next = 0, s = 0; /* arc length of the next tooth, and so far */
        for (size_t i = p->start[k] + 1; i < p->start[k + 1] && n < max; i++) {
            double l = hypot(p->X[i] - p->X[i - 1], p->Y[i] - p->Y[i - 1]);
            /* The teeth on this segment, counted rather than stepped. */
            if (s + l >= next) {
                double first = next - s, room = (double)(max - n);
                double fits = floor((l - first) / gap) + 1;
                size_t count = fits < room ? (size_t)fits : max - n;
                for (size_t j = 0; j < count && n < max; j++) {
                    double f = l > 0 ? (first + (double)j * gap) / l : 0;
                    f = f > 1 ? 1 : f;
                    X[n] = p->X[i - 1] + f * (p->X[i] - p->X[i - 1]);
                    Y[n] = p->Y[i - 1] + f * (p->Y[i] - p->Y[i - 1]);
                    t[n] = p->t[i - 1] + f * (p->t[i] - p->t[i - 1]);
                    piece[n++] = k;
                }
                next += (double)count * gap;
            }
            s += l;
        }
    }
    return n;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double plot_quantile_above(double *v, size_t n, double q, double floor_value)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (v[i] > floor_value && isfinite(v[i]))
            v[m++] = v[i];
    if (m == 0)
        return 0;
    qsort(v, m, sizeof(double), cmp_double);
    q = q < 0 ? 0 : q > 1 ? 1 : q;
    return v[(size_t)(q * (double)(m - 1) + 0.5)];
}

/* ---- markers and boxes ---- */

static int in_box(plot_box b, double X, double Y)
{
    return X >= b.x0 && X <= b.x1 && Y >= b.y0 && Y <= b.y1;
}

size_t plot_thin_markers(const double *X, const double *Y, size_t n, plot_box box, size_t max,
                         unsigned char *mark, size_t *inside_n)
{
    double cell = 3, w = box.x1 - box.x0, h = box.y1 - box.y0;
    size_t count = 0;
    for (int round = 0; round < 40; round++, cell *= 1.3) {
        size_t gw = (size_t)(w / cell) + 2, gh = (size_t)(h / cell) + 2;
        unsigned char *grid = calloc(gw * gh, 1);
        if (!grid)
            return SIZE_MAX;
        count = 0;
        *inside_n = 0;
        for (size_t i = 0; i < n; i++) {
            mark[i] = 0;
            if (!in_box(box, X[i], Y[i]))
                continue;
            ++*inside_n;
            size_t gx = (size_t)((X[i] - box.x0) / cell), gy = (size_t)((Y[i] - box.y0) / cell);
            if (!grid[gy * gw + gx]) {
                grid[gy * gw + gx] = 1;
                mark[i] = 1;
                count++;
            }
        }
        free(grid);
        if (count <= max && (count == *inside_n || cell >= 8))
            break;
        /* Thinned at all: a sample of the points, at most one per 8 px. */
        if (count < *inside_n && cell < 8)
            cell = 8 / 1.3;
    }
    return count;
}

void plot_place_box(plot_box area, plot_box avoid, double w, double h, double m,
                    const plot_points *sets, int nsets, double *bx, double *by)
{
    static const int order[25][2] = {{4, 0}, {0, 0}, {4, 4}, {0, 4}, {2, 0}, {2, 4}, {0, 2},
                                     {4, 2}, {2, 2}, {1, 0}, {3, 0}, {1, 4}, {3, 4}, {0, 1},
                                     {0, 3}, {4, 1}, {4, 3}, {1, 1}, {3, 1}, {1, 3}, {3, 3},
                                     {1, 2}, {3, 2}, {2, 1}, {2, 3}};
    size_t hidden[25] = {0};
    double px[25], py[25];
    double fw = area.x1 - area.x0 - w - 2 * m, fh = area.y1 - area.y0 - h - 2 * m;
    for (int c = 0; c < 25; c++) {
        px[c] = area.x0 + m + fw * order[c][0] / 4;
        py[c] = area.y0 + m + fh * order[c][1] / 4;
        double ox = fmin(px[c] + w, avoid.x1) - fmax(px[c], avoid.x0);
        double oy = fmin(py[c] + h, avoid.y1) - fmax(py[c], avoid.y0);
        if (ox > 0 && oy > 0)
            hidden[c] = (size_t)(ox * oy / 64);
    }
    for (int k = 0; k < nsets; k++) {
        const plot_points *s = &sets[k];
        for (size_t i = 0; i < s->n; i++) {
            if (s->only && !s->only[i])
                continue;
            double X = s->X[i], Y = s->Y[i];
            for (int c = 0; c < 25; c++)
                hidden[c] += X >= px[c] && X <= px[c] + w && Y >= py[c] && Y <= py[c] + h;
        }
    }
    int best = 0;
    for (int c = 1; c < 25; c++)
        if (hidden[c] < hidden[best])
            best = c;
    *bx = px[best];
    *by = py[best];
}
