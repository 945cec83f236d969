/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline export's writers (export.h). Every number is written with 17
 * significant digits, so a reader gets the doubles back exactly.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "export.h"
#include "num.h"

void cli_bspline_free(cli_bspline *b)
{
    free(b->knots);
    free(b->ctrl);
    b->knots = b->ctrl = NULL;
}

int cli_bspline_build(const l1s_curve *cv, int functional, cli_bspline *b)
{
    memset(b, 0, sizeof *b);
    size_t nk, nc, d = l1s_curve_dim(cv);
    if (l1s_curve_bspline(cv, NULL, &nk, NULL, &nc) != L1S_OK) {
        cli_error("export: the B-spline's size overflows");
        return CLI_INPUT;
    }
    size_t dim = functional ? d + 1 : d;
    double *raw = malloc(nc * d * sizeof(double));
    b->knots = malloc(nk * sizeof(double));
    b->ctrl = malloc(nc * dim * sizeof(double));
    if (!raw || !b->knots || !b->ctrl || l1s_curve_bspline(cv, b->knots, &nk, raw, &nc) != L1S_OK) {
        free(raw);
        cli_bspline_free(b);
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    b->degree = 2 * l1s_curve_order(cv) + 1;
    b->dim = dim;
    b->nknots = nk;
    b->nctrl = nc;
    b->closed = l1s_curve_closed(cv) && !functional;
    if (!functional) {
        free(b->ctrl);
        b->ctrl = raw;
        return CLI_OK;
    }
    /* The graph: x(t) = t has the Greville abscissae (the means of the
     * degree knots after the first of each basis function) as its control
     * points. */
    size_t p = (size_t)b->degree;
    for (size_t i = 0; i < nc; i++) {
        double sum = 0;
        for (size_t k = 1; k <= p; k++)
            sum += b->knots[i + k];
        b->ctrl[i * dim] = sum / (double)p;
        memcpy(b->ctrl + i * dim + 1, raw + i * d, d * sizeof(double));
    }
    /* The ends exactly: the mean of equal knots can round. */
    b->ctrl[0] = b->knots[0];
    b->ctrl[(nc - 1) * dim] = b->knots[nk - 1];
    free(raw);
    return CLI_OK;
}

/* v as "%.17g" (cli_fmt17: nine times as fast as printf), -0 as 0. */
static void put_num(cli_out *o, double v)
{
    char b[32];
    cli_out_write(o, b, cli_fmt17(v == 0 ? 0.0 : v, b));
}

/* ---- DXF ---- */

static void dxf_pair(cli_out *o, int code, const char *value)
{
    cli_out_printf(o, "%d\n%s\n", code, value);
}

static void dxf_num(cli_out *o, int code, double v)
{
    char b[16];
    int n = snprintf(b, sizeof b, "%d\n", code);
    cli_out_write(o, b, (size_t)n);
    put_num(o, v);
    cli_out_write(o, "\n", 1);
}

static void dxf_int(cli_out *o, int code, long v)
{
    cli_out_printf(o, "%d\n%ld\n", code, v);
}

int cli_export_dxf(cli_out *o, const cli_bspline *b)
{
    if (b->dim != 2 && b->dim != 3) {
        cli_error("export: DXF holds curves in 2-D or 3-D, this one has %zu coordinates (write "
                  ".json or .npy instead)",
                  b->dim);
        return CLI_INPUT;
    }
    dxf_pair(o, 999, "l1spline export: a clamped B-spline (SPLINE entity)");
    dxf_pair(o, 0, "SECTION");
    dxf_pair(o, 2, "HEADER");
    dxf_pair(o, 9, "$ACADVER");
    dxf_pair(o, 1, "AC1015");
    dxf_pair(o, 9, "$HANDSEED");
    dxf_pair(o, 5, "FFFF");
    dxf_pair(o, 0, "ENDSEC");
    dxf_pair(o, 0, "SECTION");
    dxf_pair(o, 2, "ENTITIES");
    dxf_pair(o, 0, "SPLINE");
    dxf_pair(o, 5, "100");
    dxf_pair(o, 100, "AcDbEntity");
    dxf_pair(o, 8, "0");
    dxf_pair(o, 100, "AcDbSpline");
    int planar = b->dim == 2;
    if (planar) {
        dxf_num(o, 210, 0);
        dxf_num(o, 220, 0);
        dxf_num(o, 230, 1);
    }
    dxf_int(o, 70, planar ? 8 : 0);
    dxf_int(o, 71, b->degree);
    dxf_int(o, 72, (long)b->nknots);
    dxf_int(o, 73, (long)b->nctrl);
    dxf_int(o, 74, 0);
    dxf_num(o, 42, 1e-10);
    dxf_num(o, 43, 1e-10);
    for (size_t i = 0; i < b->nknots; i++)
        dxf_num(o, 40, b->knots[i]);
    for (size_t i = 0; i < b->nctrl; i++) {
        const double *p = b->ctrl + i * b->dim;
        dxf_num(o, 10, p[0]);
        dxf_num(o, 20, p[1]);
        dxf_num(o, 30, planar ? 0.0 : p[2]);
    }
    dxf_pair(o, 0, "ENDSEC");
    dxf_pair(o, 0, "EOF");
    return CLI_OK;
}

/* ---- JSON and .npy ---- */

int cli_export_json(cli_out *o, const cli_bspline *b, int functional)
{
    cli_out_printf(o,
                   "{\n  \"format\": \"l1spline-bspline\",\n  \"degree\": %d,\n  \"dim\": %zu,\n"
                   "  \"closed\": %s,\n  \"functional\": %s,\n  \"knots\": [",
                   b->degree, b->dim, b->closed ? "true" : "false", functional ? "true" : "false");
    for (size_t i = 0; i < b->nknots; i++) {
        if (i)
            cli_out_write(o, ", ", 2);
        put_num(o, b->knots[i]);
    }
    cli_out_str(o, "],\n  \"control_points\": [");
    for (size_t i = 0; i < b->nctrl; i++) {
        cli_out_str(o, i ? ",\n    [" : "\n    [");
        for (size_t c = 0; c < b->dim; c++) {
            if (c)
                cli_out_write(o, ", ", 2);
            put_num(o, b->ctrl[i * b->dim + c]);
        }
        cli_out_str(o, "]");
    }
    cli_out_str(o, "\n  ]\n}\n");
    return CLI_OK;
}

int cli_export_npy(cli_out *o, const cli_bspline *b)
{
    size_t total = 5 + b->nknots + b->nctrl * b->dim;
    char dict[160];
    int len = snprintf(dict, sizeof dict,
                       "{'descr': '<f8', 'fortran_order': False, 'shape': (%zu,), }", total);
    /* magic (6), version (2), header length (2), then the dictionary padded
     * with blanks and a newline to a multiple of 64 bytes. */
    size_t hlen = 10 + (size_t)len + 1;
    size_t pad = (64 - hlen % 64) % 64;
    size_t dlen = (size_t)len + pad + 1;
    unsigned char head[10] = {0x93,
                              'N',
                              'U',
                              'M',
                              'P',
                              'Y',
                              1,
                              0,
                              (unsigned char)(dlen & 0xff),
                              (unsigned char)(dlen >> 8)};
    cli_out_write(o, head, sizeof head);
    cli_out_write(o, dict, (size_t)len);
    for (size_t i = 0; i < pad; i++)
        cli_out_write(o, " ", 1);
    cli_out_write(o, "\n", 1);
    double meta[5] = {(double)b->degree, (double)b->dim, (double)b->closed, (double)b->nknots,
                      (double)b->nctrl};
    /* Little-endian float64: the byte order of the machines the program
     * builds on (the .npy writer of tables assumes it as well). */
    cli_out_write(o, meta, sizeof meta);
    cli_out_write(o, b->knots, b->nknots * sizeof(double));
    cli_out_write(o, b->ctrl, b->nctrl * b->dim * sizeof(double));
    return CLI_OK;
}

/* ---- SVG ---- */

/* Position and tangent of the planar curve (the graph (t, y(t)) of a
 * functional fit) at count parameters: pt[k] (x, y), tg[k] (x', y'). */
static int plane_eval(const l1s_curve *cv, int functional, size_t count, const double *t,
                      double *buf, double *pt, double *tg)
{
    if (l1s_curve_eval(cv, count, t, 1, buf, NULL) != L1S_OK)
        return 0;
    for (size_t k = 0; k < count; k++) {
        const double *r = buf + k * (functional ? 2 : 4);
        if (functional) {
            pt[2 * k] = t[k];
            pt[2 * k + 1] = r[0];
            tg[2 * k] = 1.0;
            tg[2 * k + 1] = r[1];
        } else {
            pt[2 * k] = r[0];
            pt[2 * k + 1] = r[1];
            tg[2 * k] = r[2];
            tg[2 * k + 1] = r[3];
        }
    }
    return 1;
}

/* Where the path's numbers are: the curve's own coordinates, or (local)
 * (x - ox) 2^s, (y - oy) 2^s when viewers could not draw those. */
typedef struct svg_frame {
    int local;
    double ox, oy;
    int s;
} svg_frame;

static void svg_point(cli_out *o, const svg_frame *f, const char *cmd, const double *p)
{
    cli_out_str(o, cmd);
    put_num(o, f->local ? ldexp(p[0] - f->ox, f->s) : p[0]);
    cli_out_write(o, " ", 1);
    put_num(o, f->local ? ldexp(p[1] - f->oy, f->s) : p[1]);
}

/* The 4 control points of cubic segment seg (order 1) into c (4 x 2). */
static int exact_cubic(const l1s_curve *cv, int functional, size_t seg, double *c)
{
    double raw[8];
    if (l1s_curve_bezier(cv, seg, raw) != L1S_OK)
        return 0;
    if (!functional) {
        memcpy(c, raw, sizeof raw);
        return 1;
    }
    const double *u = l1s_curve_params(cv);
    double a = u[seg], b = seg + 1 < l1s_curve_knots(cv) ? u[seg + 1] : l1s_curve_end(cv);
    for (int k = 0; k < 4; k++) {
        c[2 * k] = k == 0 ? a : k == 3 ? b : a + (b - a) * (double)k / 3.0;
        c[2 * k + 1] = raw[k];
    }
    return 1;
}

/* The pieces per segment are 2^k, k at most this. */
#define SVG_MAX_SPLIT 12
/* Interior points per piece where the cubic is checked. */
#define SVG_CHECKS 7

int cli_export_svg(cli_out *o, const l1s_curve *cv, int functional, const cli_bspline *b,
                   double tol, size_t *pieces, double *tol_used)
{
    if (b->dim != 2) {
        cli_error("export: SVG draws plane curves, this one has %zu coordinates (write .dxf, "
                  ".json or .npy instead)",
                  b->dim);
        return CLI_INPUT;
    }
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, big[2] = {0, 0};
    for (size_t i = 0; i < b->nctrl; i++)
        for (int c = 0; c < 2; c++) {
            double v = b->ctrl[i * 2 + (size_t)c];
            lo[c] = v < lo[c] ? v : lo[c];
            hi[c] = v > hi[c] ? v : hi[c];
            big[c] = fabs(v) > big[c] ? fabs(v) : big[c];
        }
    double w = hi[0] - lo[0], h = hi[1] - lo[1], diag = hypot(w, h);
    if (!(diag > 0) || !isfinite(diag))
        diag = 1;
    if (!(tol > 0))
        tol = 1e-6 * diag;
    *tol_used = tol;
    /* The coordinates are rounded to a few units in the last place of
     * their largest value (x near 1e17: steps of 16), so no cubic can be
     * closer than that to the curve: the check discounts it per axis. */
    const double slack[2] = {8 * DBL_EPSILON * big[0], 8 * DBL_EPSILON * big[1]};
    /* The viewBox is the drawing in a frame of size about 1000, (x - ox)
     * 2^s, (y - oy) 2^s with (ox, oy) its lower left corner: librsvg draws
     * nothing in a viewBox narrower than 1/256, and viewers work in single
     * precision or near it. The path keeps the curve's own coordinates,
     * mapped by the group's transform (y up), unless even that cannot be
     * drawn (beyond 1e30, below 1e-30, or offsets of 2^20 times the size:
     * librsvg drew nothing at 1e38, 1e-30 or 1e10 times): then the path is
     * in the frame itself, stated in a comment. */
    int e2 = 0;
    if (isfinite(w) && isfinite(h) && hypot(w, h) > 0 && isfinite(hypot(w, h)))
        (void)frexp(diag, &e2);
    else
        e2 = 10;
    double bigxy = fmax(big[0], big[1]);
    svg_frame fr = {bigxy > 1e30 || diag < 1e-30 || bigxy > 1048576.0 * diag, lo[0], lo[1],
                    10 - e2};
    double vw = ldexp(w, fr.s), vh = ldexp(h, fr.s), vdiag = ldexp(diag, fr.s);
    double margin = 0.02 * vdiag;
    int order = l1s_curve_order(cv);
    cli_out_str(o, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    cli_out_printf(o,
                   "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"%.17g %.17g %.17g %.17g\" "
                   "width=\"800\" height=\"%.0f\">\n",
                   -margin, -vh - margin, vw + 2 * margin, vh + 2 * margin,
                   fmin(8000.0, fmax(1.0, 800.0 * (vh + 2 * margin) / (vw + 2 * margin))));
    if (fr.local)
        cli_out_printf(o,
                       "<!-- l1spline export: the path's coordinates are (x - %.17g) 2^%d and "
                       "(y - %.17g) 2^%d: the curve's own are beyond what SVG viewers draw "
                       "(single precision) -->\n",
                       fr.ox, fr.s, fr.oy, fr.s);
    if (order == 1)
        cli_out_str(o, "<!-- l1spline export: order 1, the cubic segments as exact cubic Bezier "
                       "curves; y up (the group flips it) -->\n");
    else
        cli_out_printf(o,
                       "<!-- l1spline export: order %d (degree %d) drawn as cubic pieces: each "
                       "segment split into 2^k equal parameter pieces, each the cubic with the "
                       "curve's position and tangent at its ends, k the least for which the "
                       "cubics are within %.3g of the curve at %d points of every piece (beyond "
                       "8 ulps of each coordinate's largest value: their rounding); y up (the "
                       "group flips it) -->\n",
                       order, 2 * order + 1, tol, SVG_CHECKS);
    if (fr.local) {
        cli_out_str(o, "<g transform=\"scale(1,-1)\">\n");
    } else {
        /* X = 2^s x - 2^s ox, Y = -2^s y + 2^s oy: exact products. */
        double k = ldexp(1.0, fr.s);
        cli_out_printf(o, "<g transform=\"matrix(%.17g 0 0 %.17g %.17g %.17g)\">\n", k, -k,
                       -ldexp(fr.ox, fr.s) + 0.0, ldexp(fr.oy, fr.s) + 0.0);
    }
    cli_out_printf(o, "<path fill=\"none\" stroke=\"black\" stroke-width=\"%.6g\" d=\"",
                   0.002 * (fr.local ? vdiag : diag));
    size_t nseg = l1s_curve_closed(cv) ? l1s_curve_knots(cv) : l1s_curve_knots(cv) - 1;
    const double *u = l1s_curve_params(cv);
    size_t count = 0;
    int rc = CLI_OK;
    if (order == 1) {
        for (size_t s = 0; s < nseg && rc == CLI_OK; s++) {
            double c[8];
            if (!exact_cubic(cv, functional, s, c)) {
                rc = CLI_INTERNAL;
                break;
            }
            if (s == 0)
                svg_point(o, &fr, "M", c);
            svg_point(o, &fr, " C", c + 2);
            svg_point(o, &fr, " ", c + 4);
            svg_point(o, &fr, " ", c + 6);
            count++;
        }
    } else {
        size_t maxm = (size_t)1 << SVG_MAX_SPLIT, maxn = maxm * (SVG_CHECKS + 1) + 1;
        double *t = malloc(maxn * sizeof(double)), *buf = malloc(maxn * 4 * sizeof(double));
        double *pt = malloc(maxn * 2 * sizeof(double)), *tg = malloc(maxn * 2 * sizeof(double));
        if (!t || !buf || !pt || !tg)
            rc = CLI_INTERNAL;
        int k = 0;
        for (size_t s = 0; s < nseg && rc == CLI_OK; s++) {
            double a = u[s], e = s + 1 < l1s_curve_knots(cv) ? u[s + 1] : l1s_curve_end(cv);
            /* Start one below the last segment's split: neighbours are alike. */
            k = k > 0 ? k - 1 : 0;
            for (;; k++) {
                size_t m = (size_t)1 << k, per = SVG_CHECKS + 1, n = m * per + 1;
                for (size_t j = 0; j < n; j++)
                    t[j] = j + 1 == n ? e : a + (e - a) * ((double)j / (double)(n - 1));
                if (!plane_eval(cv, functional, n, t, buf, pt, tg)) {
                    rc = CLI_INTERNAL;
                    break;
                }
                double worst = 0;
                for (size_t j = 0; j < m; j++) {
                    size_t i0 = j * per, i1 = i0 + per;
                    /* The cubic relative to its first point (c[0..1] = 0): no
                     * rounding of products of large coordinates. */
                    double hh = t[i1] - t[i0], c[8];
                    for (int q = 0; q < 2; q++) {
                        double p0 = pt[2 * i0 + (size_t)q];
                        c[q] = 0;
                        c[2 + q] = (p0 + hh / 3 * tg[2 * i0 + (size_t)q]) - p0;
                        c[4 + q] = (pt[2 * i1 + (size_t)q] - hh / 3 * tg[2 * i1 + (size_t)q]) - p0;
                        c[6 + q] = pt[2 * i1 + (size_t)q] - p0;
                    }
                    for (size_t l = 1; l < per; l++) {
                        /* At the check point's own parameter: with t near 1e17
                         * the grid rounds to steps of 16. */
                        double v = hh > 0 ? (t[i0 + l] - t[i0]) / hh : 0.0, r = 1 - v;
                        double dx = 0, dy = 0;
                        double b1 = 3 * r * r * v, b2 = 3 * r * v * v, b3 = v * v * v;
                        dx = b1 * c[2] + b2 * c[4] + b3 * c[6] - (pt[2 * (i0 + l)] - pt[2 * i0]);
                        dy = b1 * c[3] + b2 * c[5] + b3 * c[7] -
                             (pt[2 * (i0 + l) + 1] - pt[2 * i0 + 1]);
                        double dist =
                            hypot(fmax(fabs(dx) - slack[0], 0.0), fmax(fabs(dy) - slack[1], 0.0));
                        worst = dist > worst ? dist : worst;
                    }
                }
                if (worst <= tol || k == SVG_MAX_SPLIT) {
                    if (!(worst <= tol)) {
                        cli_error("export: segment %zu needs more than %zu cubic pieces for the "
                                  "SVG tolerance %g (give a larger --svg-tolerance)",
                                  s, maxm, tol);
                        rc = CLI_INPUT;
                        break;
                    }
                    for (size_t j = 0; j < m; j++) {
                        size_t i0 = j * per, i1 = i0 + per;
                        double hh = t[i1] - t[i0], c[6];
                        for (int q = 0; q < 2; q++) {
                            c[q] = pt[2 * i0 + (size_t)q] + hh / 3 * tg[2 * i0 + (size_t)q];
                            c[2 + q] = pt[2 * i1 + (size_t)q] - hh / 3 * tg[2 * i1 + (size_t)q];
                            c[4 + q] = pt[2 * i1 + (size_t)q];
                        }
                        if (s == 0 && j == 0)
                            svg_point(o, &fr, "M", pt);
                        svg_point(o, &fr, " C", c);
                        svg_point(o, &fr, " ", c + 2);
                        svg_point(o, &fr, " ", c + 4);
                        count++;
                    }
                    break;
                }
            }
        }
        free(t);
        free(buf);
        free(pt);
        free(tg);
        if (rc == CLI_INTERNAL)
            cli_error("export: out of memory or evaluation failed");
    }
    if (rc != CLI_OK)
        return rc;
    if (l1s_curve_closed(cv) && !functional)
        cli_out_str(o, " Z");
    cli_out_str(o, "\"/>\n</g>\n</svg>\n");
    *pieces = count;
    return CLI_OK;
}
