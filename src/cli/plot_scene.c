/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The scene of a picture (plot_scene.h), phase by phase: the view and its
 * ticks; every curve sampled per segment in proportion to its length on
 * the screen (1 to 64 samples, about one a pixel), refined by bisection
 * where samples near the view lie far apart on the screen (a spline that
 * swings far between distant knots), clipped to the plot area and
 * simplified (linear time, 0.15 px, the tolerance grown until the polyline
 * fits max_vertices); the curvature combs (the paper's Figs. 11 and 12);
 * the data markers thinned on a screen grid; the legend's place.
 *
 * Combs: teeth at equal screen arc length along the outward normal, of
 * length proportional to the curvature of the curve as drawn. One scale
 * for all combs: the 90th percentile of |curvature| becomes a tooth of
 * 4.5 % of the plot area's smaller side, teeth are clipped at three times
 * that, and at most max_teeth are drawn (at least 3 px apart), their tips
 * joined. When that leaves fewer than four teeth a segment in view (a
 * whole outline of a million points), the teeth are samples of a curvature that
 * changes between them: 3 % and clipped at 1.5 times that, tips not
 * joined, so that the curve stays visible under its comb.
 */
#include "plot_scene.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define MAX_PER_SEG 64
#define CLIP_PAD 4.0             /* px around the plot area where curves are kept */
#define SPLIT_PX 2.0             /* samples near the view farther apart than this are refined */
#define REFINE_ROUNDS 52         /* bisections of one interval at most */
#define REFINE_BUDGET 65536      /* extra samples at most, per curve */
#define SIMPLIFY_TOL 0.15        /* px */
#define TOOTH_REF_FRACTION 0.045 /* of the plot area's smaller side */
#define TOOTH_CLIP 3.0           /* teeth longer than this many reference teeth are clipped */
/* Thinned combs (fewer teeth than segments): shorter, clipped sooner, so
 * that the curvature at the scale of the points does not hide the curve. */
#define TEETH_PER_SEGMENT 4
#define TOOTH_MIN_SIDE 300.0 /* px: a narrow window's teeth are scaled as for this side */
#define THIN_REF_FRACTION 0.03
#define THIN_CLIP 1.5
#define TOOTH_MIN_GAP 3.0 /* px */
#define COMB_QUANTILE 0.9
#define FOOT_TOLERANCE 2.0 /* px between a tooth's curve point and the polyline */

/* ---- evaluation of either kind of curve ---- */

static int eval_curve(const cli_curve_view *cv, size_t count, const double *t, int nderiv,
                      double *out, size_t d)
{
    if (cv->curve)
        return l1s_curve_eval(cv->curve, count, t, nderiv, out, NULL) == L1S_OK ? 0 : -1;
    for (size_t k = 0; k < count; k++)
        cli_cubic_eval(cv->cubic, t[k], nderiv, out + k * ((size_t)nderiv + 1) * d);
    return 0;
}

/* The drawn coordinates of a curve's row (position or a derivative j):
 * functional data draw (t, value); parametric curves two coordinates. */
static void project(const cli_plot *pl, double t, const double *row, int j, double *X, double *Y)
{
    if (pl->x) {
        *X = j == 0 ? t : j == 1 ? 1 : 0;
        *Y = row[pl->c0];
    } else {
        *X = row[pl->c0];
        *Y = row[pl->c1];
    }
}

static void data_xy(const cli_plot *pl, size_t i, double *x, double *y)
{
    const double *r = pl->p + i * pl->d;
    if (pl->x) {
        *x = pl->x[i];
        *y = r[pl->c0];
    } else {
        *x = r[pl->c0];
        *y = r[pl->c1];
    }
}

static void to_screen(const plot_view *v, double x, double y, double *X, double *Y)
{
    *X = plot_axis_px(&v->x, x);
    *Y = plot_axis_px(&v->y, y);
}

/* ---- phase 1: the view ---- */

static int make_view(const cli_plot *pl, plot_view *v)
{
    plot_view_spec s = {{PLOT_ML, PLOT_MT, PLOT_W - PLOT_ML - PLOT_MR, PLOT_H - PLOT_MT - PLOT_MB},
                        INFINITY,
                        -INFINITY,
                        INFINITY,
                        -INFINITY,
                        0,
                        pl->equal_axes,
                        0};
    if (pl->zoom_set) {
        s.x0 = pl->zoom[0];
        s.x1 = pl->zoom[1];
        s.y0 = pl->zoom[2];
        s.y1 = pl->zoom[3];
        s.window = 1;
    } else {
        for (size_t i = 0; i < pl->n; i++) {
            double x, y;
            data_xy(pl, i, &x, &y);
            s.x0 = fmin(s.x0, x);
            s.x1 = fmax(s.x1, x);
            s.y0 = fmin(s.y0, y);
            s.y1 = fmax(s.y1, y);
        }
        for (int i = 0; i < pl->ncurves; i++)
            if (pl->curves[i].comb)
                s.inset = 40; /* room for the teeth around the data */
    }
    return plot_view_make(v, &s);
}

/* ---- phase 2: curves ---- */

/* Knots of a curve view: count (open: n, closed: n + 1 with the end). */
typedef struct knots {
    size_t count, n;
    const double *u;
    double end;
    const double *p; /* rows; closed: knot n is row 0 */
} knots;

static void get_knots(const cli_curve_view *cv, knots *k)
{
    int closed;
    if (cv->curve) {
        k->n = l1s_curve_knots(cv->curve);
        closed = l1s_curve_closed(cv->curve);
        k->u = l1s_curve_params(cv->curve);
        k->end = l1s_curve_end(cv->curve);
        k->p = l1s_curve_derivs(cv->curve, 0);
    } else {
        k->n = cv->cubic->n;
        closed = cv->cubic->closed;
        k->u = cv->cubic->u;
        k->end = cv->cubic->u[closed ? k->n : k->n - 1];
        k->p = cv->cubic->p;
    }
    k->count = closed ? k->n + 1 : k->n;
}

static double knot_u(const knots *k, size_t i)
{
    return i < k->n ? k->u[i] : k->end;
}

static void knot_screen(const cli_plot *pl, const plot_view *v, const knots *k, size_t i, double *X,
                        double *Y)
{
    double x, y;
    project(pl, knot_u(k, i), k->p + (i < k->n ? i : 0) * pl->d, 0, &x, &y);
    to_screen(v, x, y, X, Y);
}

/* The segment between two screen points may reach the box (grown by its
 * own length: a segment of a smooth curve stays near its chord). */
static int near_box(double xa, double ya, double xb, double yb, plot_box b)
{
    int fa = isfinite(xa) && isfinite(ya), fb = isfinite(xb) && isfinite(yb);
    if (!fa || !fb)
        return fa || fb;
    double m = hypot(xb - xa, yb - ya) + 1;
    return fmax(xa, xb) + m >= b.x0 && fmin(xa, xb) - m <= b.x1 && fmax(ya, yb) + m >= b.y0 &&
           fmin(ya, yb) - m <= b.y1;
}

/* Screen positions of samples t[0..n) (pieces kept as they are). */
static int eval_screen(const cli_plot *pl, const plot_view *v, const cli_curve_view *cv,
                       const double *t, size_t n, double *X, double *Y)
{
    enum { B = 4096, SMALL = 256 };
    size_t d = pl->d;
    /* Single points (the refinement's) without an allocation each. */
    double small[SMALL], *out = n * d <= SMALL ? small : malloc(B * d * sizeof(double));
    if (!out)
        return -1;
    for (size_t i = 0; i < n; i += B) {
        size_t here = n - i < B ? n - i : B;
        if (eval_curve(cv, here, t + i, 0, out, d) < 0) {
            if (out != small)
                free(out);
            return -1;
        }
        for (size_t j = 0; j < here; j++) {
            double x, y;
            project(pl, t[i + j], out + j * d, 0, &x, &y);
            to_screen(v, x, y, &X[i + j], &Y[i + j]);
        }
    }
    if (out != small)
        free(out);
    return 0;
}

/* The parameters of the first samples: every segment near the view in
 * 1..64 steps by its screen chord; far segments break the polyline. */
static int initial_samples(const cli_plot *pl, const plot_view *v, const cli_curve_view *cv,
                           plot_box box, plot_poly *p, size_t *segments)
{
    *segments = 0;
    knots k;
    get_knots(cv, &k);
    if (plot_poly_reserve(p, k.count + 16) < 0)
        return -1;
    double xa, ya, xb, yb;
    knot_screen(pl, v, &k, 0, &xa, &ya);
    for (size_t i = 0; i + 1 < k.count; i++) {
        knot_screen(pl, v, &k, i + 1, &xb, &yb);
        double ua = knot_u(&k, i), ub = knot_u(&k, i + 1);
        if (near_box(xa, ya, xb, yb, box)) {
            ++*segments;
            double chord = hypot(xb - xa, yb - ya);
            int s = !(chord < MAX_PER_SEG) ? MAX_PER_SEG : chord < 1 ? 1 : (int)ceil(chord);
            for (int j = 0; j < s; j++)
                if (plot_poly_add(p, 0, 0, ua + (ub - ua) * ((double)j / s)) < 0)
                    return -1;
            if (i + 2 == k.count && plot_poly_add(p, 0, 0, ub) < 0)
                return -1;
        } else if (p->open) {
            if (plot_poly_add(p, 0, 0, ua) < 0 || plot_poly_break(p) < 0)
                return -1;
        }
        xa = xb;
        ya = yb;
    }
    if (plot_poly_finish(p) < 0)
        return -1;
    return eval_screen(pl, v, cv, p->t, p->n, p->X, p->Y);
}

/* Whether the interval between two samples is to be halved. */
static int wants_split(double ta, double xa, double ya, double tb, double xb, double yb,
                       plot_box box)
{
    double tm = ta + (tb - ta) * 0.5;
    if (!(tm > ta && tm < tb))
        return 0; /* no parameter in between */
    int fa = isfinite(xa) && isfinite(ya), fb = isfinite(xb) && isfinite(yb);
    if (fa != fb)
        return 1; /* find where the curve leaves the representable */
    if (!fa)
        return 0;
    return hypot(xb - xa, yb - ya) > SPLIT_PX && near_box(xa, ya, xb, yb, box);
}

typedef struct refiner {
    const cli_plot *pl;
    const plot_view *v;
    const cli_curve_view *cv;
    plot_box box;
    size_t budget; /* samples still to be added */
    plot_poly *out;
} refiner;

/* Appends the samples strictly between a and b, halving depth-first (at
 * most REFINE_ROUNDS deep), so each interval is refined in one pass. */
static int subdivide(refiner *r, double ta, double xa, double ya, double tb, double xb, double yb,
                     int depth)
{
    if (depth >= REFINE_ROUNDS || r->budget == 0 || !wants_split(ta, xa, ya, tb, xb, yb, r->box))
        return 0;
    double tm = ta + (tb - ta) * 0.5, xm, ym;
    if (eval_screen(r->pl, r->v, r->cv, &tm, 1, &xm, &ym) < 0)
        return -1;
    r->budget--;
    if (subdivide(r, ta, xa, ya, tm, xm, ym, depth + 1) < 0 ||
        plot_poly_add(r->out, xm, ym, tm) < 0)
        return -1;
    return subdivide(r, tm, xm, ym, tb, xb, yb, depth + 1);
}

/* Halves the intervals that want it, within a budget of samples: one
 * pass over the samples. */
static int refine(const cli_plot *pl, const plot_view *v, const cli_curve_view *cv, plot_box box,
                  plot_poly *p)
{
    /* Most curves need nothing: then no copy at all. */
    int any = 0;
    for (size_t k = 0; k < p->npieces && !any; k++)
        for (size_t i = p->start[k]; i + 1 < p->start[k + 1] && !any; i++)
            any =
                wants_split(p->t[i], p->X[i], p->Y[i], p->t[i + 1], p->X[i + 1], p->Y[i + 1], box);
    if (!any)
        return 0;
    plot_poly q = {0};
    refiner r = {pl, v, cv, box, REFINE_BUDGET, &q};
    if (plot_poly_reserve(&q, p->n + 16) < 0)
        goto fail;
    for (size_t k = 0; k < p->npieces; k++) {
        for (size_t i = p->start[k]; i < p->start[k + 1]; i++) {
            if (plot_poly_add(&q, p->X[i], p->Y[i], p->t[i]) < 0)
                goto fail;
            if (i + 1 < p->start[k + 1] && subdivide(&r, p->t[i], p->X[i], p->Y[i], p->t[i + 1],
                                                     p->X[i + 1], p->Y[i + 1], 0) < 0)
                goto fail;
        }
        if (plot_poly_break(&q) < 0)
            goto fail;
    }
    if (plot_poly_finish(&q) < 0)
        goto fail;
    plot_poly_free(p);
    *p = q;
    return 0;
fail:
    plot_poly_free(&q);
    return -1;
}

/* Samples, refines and clips one curve: art->line. */
static int draw_curve(const cli_plot *pl, const plot_view *v, const cli_curve_view *cv,
                      plot_curve_art *art)
{
    plot_box pad = {v->L - CLIP_PAD, v->T - CLIP_PAD, v->L + v->PW + CLIP_PAD,
                    v->T + v->PH + CLIP_PAD};
    plot_poly raw = {0};
    int rc = -1;
    art->segments = 0;
    /* The curve, then for curves[0] every further piece (pl->more), into
     * one line. */
    size_t nmore = cv == &pl->curves[0] ? pl->nmore : 0;
    for (size_t m = 0; m <= nmore; m++) {
        cli_curve_view one = *cv;
        size_t segments;
        if (m > 0)
            one.curve = pl->more[m - 1];
        plot_poly_free(&raw);
        if (initial_samples(pl, v, &one, pad, &raw, &segments) < 0 ||
            refine(pl, v, &one, pad, &raw) < 0)
            goto done;
        art->segments += segments;
        for (size_t k = 0; k < raw.npieces; k++) {
            size_t a = raw.start[k], b = raw.start[k + 1];
            if (plot_clip_polyline(raw.X + a, raw.Y + a, raw.t + a, b - a, pad, &art->line) < 0)
                goto done;
        }
    }
    if (plot_poly_finish(&art->line) < 0)
        goto done;
    if (!(art->keep = malloc(art->line.n + 1)))
        goto done;
    art->vertices = plot_simplify_cap(&art->line, SIMPLIFY_TOL,
                                      pl->max_vertices ? pl->max_vertices : 4000, art->keep);
    rc = 0;
done:
    plot_poly_free(&raw);
    return rc;
}

/* ---- phase 3: combs ---- */

/* Curvature vectors on the screen (1/px) and feet of the teeth along the
 * part of each curve inside the plot area; the comb's tips come later. */
typedef struct comb_raw {
    size_t n;
    double *fx, *fy, *kx, *ky;
    size_t *piece;
} comb_raw;

static void comb_raw_free(comb_raw *c)
{
    free(c->fx);
    free(c->fy);
    free(c->kx);
    free(c->ky);
    free(c->piece);
    memset(c, 0, sizeof *c);
}

/* The curvature vector of a screen curve with derivatives (a1, b1),
 * (a2, b2): the normal part of the second derivative over the squared
 * speed, computed without overflow (0 where it is not finite). */
static void screen_curvature(double a1, double b1, double a2, double b2, double *kx, double *ky)
{
    double sp = hypot(a1, b1);
    *kx = *ky = 0;
    if (!(sp > 0) || !isfinite(sp))
        return;
    double ux = a1 / sp, uy = b1 / sp, along = a2 * ux + b2 * uy;
    double nx = (a2 - along * ux) / sp / sp, ny = (b2 - along * uy) / sp / sp;
    if (isfinite(nx) && isfinite(ny))
        *kx = nx, *ky = ny;
}

static int comb_feet(const cli_plot *pl, const plot_view *v, const cli_curve_view *cv,
                     const plot_curve_art *art, double gap, comb_raw *c)
{
    plot_box area = {v->L, v->T, v->L + v->PW, v->T + v->PH};
    double *t = NULL, *out = NULL;
    int rc = -1;
    size_t max = (pl->max_teeth ? pl->max_teeth : 800) + 16, d = pl->d;
    t = malloc(max * sizeof(double));
    c->piece = malloc(max * sizeof(size_t));
    c->fx = malloc(max * sizeof(double));
    c->fy = malloc(max * sizeof(double));
    c->kx = malloc(max * sizeof(double));
    c->ky = malloc(max * sizeof(double));
    out = malloc(max * 3 * d * sizeof(double));
    if (!t || !c->piece || !c->fx || !c->fy || !c->kx || !c->ky || !out)
        goto done;
    /* Along the drawn polyline (clipped to the padded area); teeth whose
     * foot falls in the pad are left out. */
    size_t n = plot_teeth(&art->line, gap, max, c->fx, c->fy, t, c->piece);
    if (eval_curve(cv, n, t, 2, out, d) < 0)
        goto done;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(c->fx[i] >= area.x0 && c->fx[i] <= area.x1 && c->fy[i] >= area.y0 &&
              c->fy[i] <= area.y1))
            continue;
        const double *r = out + i * 3 * d;
        double x, y, x1, y1, x2, y2;
        project(pl, t[i], r, 0, &x, &y);
        project(pl, t[i], r + d, 1, &x1, &y1);
        project(pl, t[i], r + 2 * d, 2, &x2, &y2);
        /* The foot on the polyline; a tooth whose curve point is not
         * where the polyline is (a curve that swings between samples
         * finer than the drawing could follow) is left out. */
        double X, Y;
        to_screen(v, x, y, &X, &Y);
        if (!(hypot(X - c->fx[i], Y - c->fy[i]) <= FOOT_TOLERANCE))
            continue;
        c->fx[m] = c->fx[i];
        c->fy[m] = c->fy[i];
        c->piece[m] = c->piece[i];
        /* Derivatives for a parameter rescaled by 2^-k so that the screen
         * speed is near 1 px per unit: the curvature is the same, and no
         * step overflows whatever the scales of data and window. */
        int kx = plot_axis_speed_exp(&v->x, x1), ky = plot_axis_speed_exp(&v->y, y1);
        int k = kx > ky ? kx : ky;
        if (k == INT_MIN)
            k = 0;
        screen_curvature(plot_axis_dpx_exp(&v->x, x1, k), plot_axis_dpx_exp(&v->y, y1, k),
                         plot_axis_dpx_exp(&v->x, x2, 2 * k), plot_axis_dpx_exp(&v->y, y2, 2 * k),
                         &c->kx[m], &c->ky[m]);
        m++;
    }
    c->n = m;
    rc = 0;
done:
    free(t);
    free(out);
    return rc;
}

/* Teeth of one comb: outward (against the curvature vector), scale px per
 * (1/px), clipped at max_px. */
static int comb_tips(const comb_raw *c, double scale, double max_px, plot_comb *out)
{
    size_t n = c->n;
    out->fx = malloc((n + 1) * sizeof(double));
    out->fy = malloc((n + 1) * sizeof(double));
    out->tx = malloc((n + 1) * sizeof(double));
    out->ty = malloc((n + 1) * sizeof(double));
    out->piece = malloc((n + 1) * sizeof(size_t));
    if (!out->fx || !out->fy || !out->tx || !out->ty || !out->piece)
        return -1;
    for (size_t i = 0; i < n; i++) {
        double dx = -c->kx[i] * scale, dy = -c->ky[i] * scale, l = hypot(dx, dy);
        if (!isfinite(l))
            dx = dy = 0, l = 0;
        if (l > max_px) {
            dx *= max_px / l;
            dy *= max_px / l;
        }
        out->fx[i] = c->fx[i];
        out->fy[i] = c->fy[i];
        out->tx[i] = c->fx[i] + dx;
        out->ty[i] = c->fy[i] + dy;
        out->piece[i] = c->piece[i];
    }
    out->n = n;
    return 0;
}

/* What a tooth's length means: in data units when both axes have the same
 * scale, else of the curve as drawn (1/px). */
static void comb_legend(plot_scene *s, const cli_plot *pl)
{
    if (!s->combs) {
        snprintf(s->comb_text[0], sizeof s->comb_text[0],
                 "curvature comb: none, the curves are straight at this scale");
        snprintf(s->comb_text[1], sizeof s->comb_text[1], "(radius of curvature above 10^7 px)");
        return;
    }
    double k = s->comb_ref_kappa;
    if (pl->equal_axes)
        k = plot_axis_times_scale(&s->view.x, k);
    snprintf(s->comb_text[0], sizeof s->comb_text[0],
             "curvature comb: a tooth of %.1f px = curvature %.3g%s (radius %.3g)", s->comb_ref_px,
             k, pl->equal_axes ? "" : " 1/px", 1 / k);
    snprintf(s->comb_text[1], sizeof s->comb_text[1],
             "(length proportional to curvature; teeth %.0f px apart, clipped at %.0f px)",
             s->comb_gap, s->comb_max_px);
}

static int make_combs(plot_scene *s, const cli_plot *pl)
{
    const plot_view *v = &s->view;
    comb_raw raw[CLI_PLOT_MAX_CURVES];
    memset(raw, 0, sizeof raw);
    double *k = NULL;
    int rc = -1;
    /* One spacing for all combs: at most max_teeth on the longest. */
    double longest = 0;
    for (int i = 0; i < s->ncurves; i++)
        if (pl->curves[i].comb)
            longest = fmax(longest, plot_poly_length(&s->art[i].line));
    double gap = fmax(longest / (double)(pl->max_teeth ? pl->max_teeth : 800), TOOTH_MIN_GAP);
    s->comb_gap = gap;
    size_t total = 0, segments = 0;
    for (int i = 0; i < s->ncurves; i++) {
        if (!pl->curves[i].comb)
            continue;
        if (comb_feet(pl, v, &pl->curves[i], &s->art[i], gap, &raw[i]) < 0)
            goto done;
        total += raw[i].n;
        segments += s->art[i].segments;
    }
    /* The envelope through the tips shows the curvature's course when
     * there are a few teeth on every segment; thinned to fewer (a whole
     * outline of many points), the tips are samples of a curvature that
     * changes in between, and only the teeth are drawn. */
    s->comb_envelope = total >= TEETH_PER_SEGMENT * segments;
    if (!(k = malloc((total + 1) * sizeof(double))))
        goto done;
    size_t m = 0;
    double kmax = 0;
    for (int i = 0; i < s->ncurves; i++)
        for (size_t j = 0; j < raw[i].n; j++) {
            k[m] = hypot(raw[i].kx[j], raw[i].ky[j]);
            kmax = fmax(kmax, k[m++]);
        }
    /* Curvatures below 1e-7 / px (radii beyond 10^7 px) are rounding noise
     * of a straight curve at this scale, not a shape to draw. */
    double q = plot_quantile_above(k, m, COMB_QUANTILE, fmax(1e-9 * kmax, 1e-7));
    s->comb_ref_px = (s->comb_envelope ? TOOTH_REF_FRACTION : THIN_REF_FRACTION) *
                     fmax(fmin(v->PW, v->PH), TOOTH_MIN_SIDE);
    s->comb_max_px = (s->comb_envelope ? TOOTH_CLIP : THIN_CLIP) * s->comb_ref_px;
    s->comb_ref_kappa = q;
    s->combs = q > 0;
    for (int i = 0; i < s->ncurves && s->combs; i++)
        if (raw[i].n && comb_tips(&raw[i], s->comb_ref_px / q, s->comb_max_px, &s->art[i].comb) < 0)
            goto done;
    comb_legend(s, pl);
    rc = 0;
done:
    /* Every slot (the unused ones are zero): what was allocated does not
     * depend on s->ncurves staying as it was. */
    for (int i = 0; i < CLI_PLOT_MAX_CURVES; i++)
        comb_raw_free(&raw[i]);
    free(k);
    return rc;
}

/* ---- phase 4: markers and the legend ---- */

static int make_markers(plot_scene *s, const cli_plot *pl)
{
    size_t n = pl->n;
    s->mx = malloc((n + 1) * sizeof(double));
    s->my = malloc((n + 1) * sizeof(double));
    s->mark = malloc(n + 1);
    if (!s->mx || !s->my || !s->mark)
        return -1;
    for (size_t i = 0; i < n; i++) {
        double x, y;
        data_xy(pl, i, &x, &y);
        to_screen(&s->view, x, y, &s->mx[i], &s->my[i]);
    }
    const plot_view *v = &s->view;
    plot_box area = {v->L, v->T, v->L + v->PW, v->T + v->PH};
    s->markers = plot_thin_markers(s->mx, s->my, n, area, pl->max_markers ? pl->max_markers : 2500,
                                   s->mark, &s->visible);
    return s->markers == SIZE_MAX ? -1 : 0;
}

/* The legend: data, one line per curve, the comb's scale; in the place of
 * the plot area that hides the fewest curve samples and markers. */
static void place_legend(plot_scene *s, const cli_plot *pl)
{
    int entries = 1 + s->ncurves + (s->comb_text[0][0] ? 2 : 0);
    size_t chars = 40; /* about 6.2 px a character at 12 px */
    for (int i = 0; i < s->ncurves; i++)
        if (strlen(pl->curves[i].label) + 16 > chars)
            chars = strlen(pl->curves[i].label) + 16;
    for (int i = 0; i < 2; i++)
        if (strlen(s->comb_text[i]) > chars)
            chars = strlen(s->comb_text[i]);
    const plot_view *v = &s->view;
    plot_box whole = {PLOT_ML, PLOT_MT, PLOT_W - PLOT_MR, PLOT_H - PLOT_MB};
    plot_box frame = {v->L, v->T, v->L + v->PW, v->T + v->PH};
    s->lw = fmin(50 + 6.2 * (double)chars, whole.x1 - whole.x0 - 20);
    s->lh = 10 + 18 * entries;
    plot_points sets[CLI_PLOT_MAX_CURVES + 1];
    int k = 0;
    for (int i = 0; i < s->ncurves; i++)
        sets[k++] = (plot_points){s->art[i].line.X, s->art[i].line.Y, s->art[i].line.n, NULL};
    sets[k++] = (plot_points){s->mx, s->my, pl->n, s->mark};
    /* Inside the frame; where the frame is too narrow or too low for the
     * legend (a window of another shape), anywhere in the picture's area,
     * avoiding the frame as far as it can. */
    plot_box area = frame, avoid = {0, 0, 0, 0};
    if (v->PW < s->lw + 20 || v->PH < s->lh + 20) {
        area = whole;
        avoid = frame;
        s->lw = fmin(s->lw, whole.x1 - whole.x0 - 20);
    }
    plot_place_box(area, avoid, s->lw, s->lh, 10, sets, k, &s->lx, &s->ly);
}

/* ---- the scene ---- */

int plot_scene_build(plot_scene *s, const cli_plot *pl)
{
    memset(s, 0, sizeof *s);
    if (make_view(pl, &s->view) < 0) {
        cli_error("plot: cannot draw: the window is not a finite, non-empty range");
        return CLI_INPUT;
    }
    /* About one tick per 100 px across, 85 px up (8 and 7 on the whole
     * area), fewer on a narrow window. */
    plot_ticks_make(&s->xt, s->view.x.lo, s->view.x.hi, (int)(s->view.PW / 100 + 0.5));
    plot_ticks_make(&s->yt, s->view.y.lo, s->view.y.hi, (int)(s->view.PH / 85 + 0.5));
    s->ncurves = pl->ncurves > CLI_PLOT_MAX_CURVES ? CLI_PLOT_MAX_CURVES : pl->ncurves;
    int comb = 0;
    for (int i = 0; i < s->ncurves; i++) {
        if (draw_curve(pl, &s->view, &pl->curves[i], &s->art[i]) < 0)
            goto fail;
        comb |= pl->curves[i].comb;
    }
    if ((comb && make_combs(s, pl) < 0) || make_markers(s, pl) < 0)
        goto fail;
    place_legend(s, pl);
    return CLI_OK;
fail:
    cli_error("plot: out of memory (or a curve could not be evaluated) drawing the picture");
    plot_scene_free(s);
    return CLI_INTERNAL;
}

void plot_scene_free(plot_scene *s)
{
    for (int i = 0; i < CLI_PLOT_MAX_CURVES; i++) {
        plot_curve_art *a = &s->art[i];
        plot_poly_free(&a->line);
        free(a->keep);
        free(a->comb.fx);
        free(a->comb.fy);
        free(a->comb.tx);
        free(a->comb.ty);
        free(a->comb.piece);
    }
    free(s->mx);
    free(s->my);
    free(s->mark);
    memset(s, 0, sizeof *s);
}
