/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline demo: a deterministic synthetic 3D scan of a machined part, a
 * stepped plate scanned level by level along its outline (straight edges, a
 * tangent fillet, a rectangular notch, a chamfer, a semicircular bite,
 * vertical steps between levels, sharp corners), fitted with the local L1
 * spline (order 2 by default), sampled, written out (.npy) and drawn (an
 * overview and a zoom on a corner beside the natural cubic spline through
 * the same points). The summary measures what the method promises on the
 * result itself: straight runs stay straight; at a corner between two
 * straight runs only the two segments touching it bend (the tie-break of
 * the paper's Lemma 2 d: the derivative there is the mean of the two
 * slopes), where the cubic spline overshoots and rings for many segments.
 * Cut at its corners (the library's pieces, as `fit --corners 30` does),
 * the spline keeps every corner sharp: the summary measures the bend with
 * and without the cut, and corners.svg draws both.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

#define LEVELS 5
#define LEVEL_DZ 5.0  /* mm between levels */
#define PER_SEG 4     /* samples per segment of the straightness check */
#define CORNER_SEGS 8 /* segments either side of a corner in its check */
#define CORNER_PER 32 /* samples per segment there */
#define MIN_POINTS 5000
#define CORNER_DEG 30 /* the cut of the pieces' fit: --corners 30 */

enum { LINE, ARC };

typedef struct run {
    int kind;
    double a[3], b[3];        /* LINE: end points */
    double c[3], r, th0, th1; /* ARC: centre, radius, angles (plane z = c[2]) */
    double len;
    size_t m;      /* segments */
    size_t i0, i1; /* first and last point (i1 = i0 + m) */
} run;

typedef struct part {
    run *runs;
    size_t nruns, cap;
    size_t n;
    double *p; /* n x 3 */
    double h;  /* nominal spacing */
} part;

static int add_run(part *pt, run r)
{
    if (pt->nruns == pt->cap) {
        size_t cap = pt->cap ? pt->cap * 2 : 64;
        run *nr = realloc(pt->runs, cap * sizeof *nr);
        if (!nr)
            return -1;
        pt->runs = nr;
        pt->cap = cap;
    }
    pt->runs[pt->nruns++] = r;
    return 0;
}

static int line(part *pt, double x0, double y0, double z0, double x1, double y1, double z1)
{
    run r = {LINE, {x0, y0, z0}, {x1, y1, z1}, {0}, 0, 0, 0, 0, 0, 0, 0};
    r.len = sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
    return add_run(pt, r);
}

static int arc(part *pt, double cx, double cy, double z, double rad, double th0, double th1)
{
    run r = {ARC, {0}, {0}, {cx, cy, z}, rad, th0, th1, fabs(th1 - th0) * rad, 0, 0, 0};
    return add_run(pt, r);
}

/* The path: per level the outline, counter-clockwise from the bottom edge,
 * then a vertical step up and a short diagonal in to the next level. */
static int outline(part *pt)
{
    const double g = 4, pi = acos(-1.0);
    for (int k = 0; k < LEVELS; k++) {
        double hw = (120 - 14 * k) / 2.0, hh = (80 - 9 * k) / 2.0, z = LEVEL_DZ * k;
        double R = 10 - k, nw = 12 - k, nd = 6, C = 10, rb = 8 - 0.5 * k;
        int e = 0;
        e |= line(pt, -2 * g, -hh, z, hw - R, -hh, z);
        e |= arc(pt, hw - R, -hh + R, z, R, -pi / 2, 0); /* fillet, tangent */
        e |= line(pt, hw, -hh + R, z, hw, hh, z);
        e |= line(pt, hw, hh, z, nw, hh, z);
        e |= line(pt, nw, hh, z, nw, hh - nd, z); /* the notch */
        e |= line(pt, nw, hh - nd, z, -nw, hh - nd, z);
        e |= line(pt, -nw, hh - nd, z, -nw, hh, z);
        e |= line(pt, -nw, hh, z, -hw + C, hh, z);
        e |= line(pt, -hw + C, hh, z, -hw, hh - C, z); /* chamfer */
        e |= line(pt, -hw, hh - C, z, -hw, rb, z);
        e |= arc(pt, -hw, 0, z, rb, pi / 2, -pi / 2); /* the bite, sharp at both ends */
        e |= line(pt, -hw, -rb, z, -hw, -hh, z);
        e |= line(pt, -hw, -hh, z, -3 * g, -hh, z);
        if (k + 1 < LEVELS) {
            double hh2 = (80 - 9 * (k + 1)) / 2.0;
            e |= line(pt, -3 * g, -hh, z, -3 * g, -hh, z + LEVEL_DZ); /* the step */
            e |= line(pt, -3 * g, -hh, z + LEVEL_DZ, -2 * g, -hh2, z + LEVEL_DZ);
        }
        if (e)
            return -1;
    }
    return 0;
}

/* Points at equal steps along every run (about h apart), the runs' ends
 * shared; exactly n points. */
static int generate(part *pt, size_t n)
{
    memset(pt, 0, sizeof *pt);
    if (outline(pt) < 0)
        return -1;
    double total = 0;
    for (size_t r = 0; r < pt->nruns; r++)
        total += pt->runs[r].len;
    pt->h = total / (double)(n - 1);
    size_t segs = 0, longest = 0;
    for (size_t r = 0; r < pt->nruns; r++) {
        run *q = &pt->runs[r];
        q->m = (size_t)llround(q->len / pt->h);
        if (q->m < 3)
            q->m = 3;
        segs += q->m;
        if (q->len > pt->runs[longest].len)
            longest = r;
    }
    /* The rounding's difference goes to the longest run. */
    pt->runs[longest].m += (n - 1) - segs;
    pt->n = n;
    if (!(pt->p = malloc(n * 3 * sizeof(double))))
        return -1;
    size_t i = 0;
    for (size_t r = 0; r < pt->nruns; r++) {
        run *q = &pt->runs[r];
        q->i0 = i ? i - 1 : 0;
        q->i1 = q->i0 + q->m;
        for (size_t j = r ? 1 : 0; j <= q->m; j++, i++) {
            double f = (double)j / (double)q->m, *o = pt->p + i * 3;
            if (q->kind == LINE) {
                for (int c = 0; c < 3; c++)
                    o[c] = j == q->m ? q->b[c] : q->a[c] + (q->b[c] - q->a[c]) * f;
            } else {
                double th = q->th0 + (q->th1 - q->th0) * f;
                o[0] = q->c[0] + q->r * cos(th);
                o[1] = q->c[1] + q->r * sin(th);
                o[2] = q->c[2];
            }
        }
    }
    return i == n ? 0 : -1;
}

/* ---- measurements ---- */

/* The spline cut at its corners: one curve per piece, on the pieces'
 * parameters (continued across the corners). */
typedef struct cut {
    size_t count;
    l1s_piece *pc;
    l1s_curve **curve;
} cut;

/* A curve to measure: the L1 spline, the cubic, or the pieces. */
typedef struct meas {
    const l1s_curve *curve;
    const cli_cubic *cubic;
    const cut *pieces;
} meas;

/* The piece that holds segment seg (from point seg to seg + 1). */
static size_t piece_of(const cut *c, size_t seg)
{
    size_t lo = 0, hi = c->count;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (c->pc[mid].first <= seg)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* The position at fraction f of segment seg (u: the knots' parameters). */
static void eval_seg(const meas *m, const double *u, size_t seg, double f, double *out)
{
    if (!m->pieces) {
        double t = u[seg] + (u[seg + 1] - u[seg]) * f;
        if (m->curve)
            l1s_curve_eval(m->curve, 1, &t, 0, out, NULL);
        else
            cli_cubic_eval(m->cubic, t, 0, out);
        return;
    }
    size_t k = piece_of(m->pieces, seg), i = seg - m->pieces->pc[k].first;
    const double *up = l1s_curve_params(m->pieces->curve[k]);
    double t = up[i] + (up[i + 1] - up[i]) * f;
    l1s_curve_eval(m->pieces->curve[k], 1, &t, 0, out, NULL);
}

static void eval_pos(const meas *m, size_t count, const double *t, double *out)
{
    if (m->curve) {
        l1s_curve_eval(m->curve, count, t, 0, out, NULL);
        return;
    }
    for (size_t k = 0; k < count; k++)
        cli_cubic_eval(m->cubic, t[k], 0, out + 3 * k);
}

static double seg_dist(const double *p, const double *a, const double *b)
{
    double ab[3], ap[3], l2 = 0, s = 0;
    for (int c = 0; c < 3; c++) {
        ab[c] = b[c] - a[c];
        ap[c] = p[c] - a[c];
        l2 += ab[c] * ab[c];
        s += ap[c] * ab[c];
    }
    s = l2 > 0 ? s / l2 : 0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    double d2 = 0;
    for (int c = 0; c < 3; c++) {
        double e = ap[c] - s * ab[c];
        d2 += e * e;
    }
    return sqrt(d2);
}

typedef struct straight {
    size_t runs, straight;
    double worst;     /* largest deviation / run length over interior segments */
    double end_worst; /* largest deviation on the end segments, in units of h */
} straight;

/* Every straight run: the curve on its interior segments (all but the first
 * and the last) against the segment between the run's end points. */
static int check_straight(const part *pt, const double *u, const meas *m, straight *s)
{
    memset(s, 0, sizeof *s);
    enum { B = 8192 };
    double *t = malloc(B * sizeof(double)), *v = malloc(B * 3 * sizeof(double));
    if (!t || !v) {
        free(t);
        free(v);
        return -1;
    }
    for (size_t r = 0; r < pt->nruns; r++) {
        const run *q = &pt->runs[r];
        if (q->kind != LINE)
            continue;
        const double *a = pt->p + q->i0 * 3, *b = pt->p + q->i1 * 3;
        double worst = 0;
        for (size_t i = q->i0; i < q->i1;) {
            size_t k = 0, first = i;
            for (; i < q->i1 && k + PER_SEG <= B; i++)
                for (int j = 1; j < PER_SEG; j++)
                    t[k++] = u[i] + (u[i + 1] - u[i]) * ((double)j / PER_SEG);
            eval_pos(m, k, t, v);
            for (size_t e = 0; e < k; e++) {
                size_t seg = first + e / (PER_SEG - 1);
                double dd = seg_dist(v + 3 * e, a, b);
                if (seg == q->i0 || seg + 1 == q->i1)
                    s->end_worst = fmax(s->end_worst, dd / pt->h);
                else
                    worst = fmax(worst, dd);
            }
        }
        s->runs++;
        s->straight += worst <= 1e-9 * q->len;
        s->worst = fmax(s->worst, worst / q->len);
    }
    free(t);
    free(v);
    return 0;
}

typedef struct corners {
    size_t count;
    double worst;      /* largest distance from the two runs, units of h */
    size_t at;         /* its corner point */
    double near_worst; /* on the segments touching a corner */
    double far_worst;  /* on the others, 2..CORNER_SEGS away */
} corners;

/* Corners between two straight runs: the curve over CORNER_SEGS segments
 * either side against the two runs' segments. */
static void check_corners(const part *pt, const double *u, const meas *m, corners *cs,
                          size_t *ncorner)
{
    memset(cs, 0, sizeof *cs);
    double v[2 * CORNER_SEGS * CORNER_PER * 3];
    size_t nc = 0;
    for (size_t r = 0; r + 1 < pt->nruns; r++) {
        const run *qa = &pt->runs[r], *qb = &pt->runs[r + 1];
        if (qa->kind != LINE || qb->kind != LINE)
            continue;
        size_t c = qa->i1, lo = c - CORNER_SEGS, hi = c + CORNER_SEGS;
        if (qa->m < CORNER_SEGS)
            lo = qa->i0;
        if (qb->m < CORNER_SEGS)
            hi = qb->i1;
        size_t k = 0;
        for (size_t i = lo; i < hi; i++)
            for (int j = 0; j < CORNER_PER; j++, k++)
                eval_seg(m, u, i, (double)j / CORNER_PER, v + 3 * k);
        const double *pa = pt->p + qa->i0 * 3, *pc = pt->p + c * 3, *pb = pt->p + qb->i1 * 3;
        for (size_t e = 0; e < k; e++) {
            size_t seg = lo + e / CORNER_PER;
            double dd = fmin(seg_dist(v + 3 * e, pa, pc), seg_dist(v + 3 * e, pc, pb)) / pt->h;
            if (dd > cs->worst)
                cs->worst = dd, cs->at = c;
            if (seg + 1 == c || seg == c)
                cs->near_worst = fmax(cs->near_worst, dd);
            else
                cs->far_worst = fmax(cs->far_worst, dd);
        }
        nc++;
    }
    cs->count = nc;
    if (ncorner)
        *ncorner = nc;
}

/* ---- output files ---- */

static char *join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s/%s", dir, name);
    return s;
}

typedef struct knot_rows {
    const double *u, *d[3];
    size_t n, d_dim;
    int nblocks; /* D^0..D^(nblocks-1) */
} knot_rows;

static void knot_row(const void *ctx, size_t r, double *vals)
{
    const knot_rows *k = ctx;
    vals[0] = k->u[r];
    for (int j = 0; j < k->nblocks; j++)
        memcpy(vals + 1 + (size_t)j * k->d_dim, k->d[j] + r * k->d_dim, k->d_dim * sizeof(double));
}

typedef struct sample_ctx {
    const double *t, *v;
} sample_ctx;

static void sample_row(const void *ctx, size_t r, double *vals)
{
    const sample_ctx *s = ctx;
    vals[0] = s->t[r];
    memcpy(vals + 1, s->v + 3 * r, 3 * sizeof(double));
}

static int write_table(const char *path, size_t rows, size_t cols, cli_row_fn fn, const void *ctx,
                       cli_progress *prog, double *secs, double *bytes)
{
    double t0 = cli_now();
    cli_out *out;
    int rc = cli_out_open(&out, path);
    if (rc != CLI_OK)
        return rc;
    char what[600];
    snprintf(what, sizeof what, "writing %s", path);
    cli_progress_begin(prog, what, (double)rows, CLI_UNIT_ROWS);
    cli_writer w;
    rc = cli_writer_begin(&w, out, CLI_FMT_NPY, cols, NULL, rows, 1, prog);
    if (rc == CLI_OK)
        rc = cli_writer_rows(&w, rows, fn, ctx);
    if (rc == CLI_OK)
        rc = cli_writer_end(&w);
    cli_progress_end(prog);
    *bytes = (double)(w.header_len + rows * cols * sizeof(double));
    if (rc == CLI_OK || cli_out_failed(out))
        rc = cli_out_commit(out);
    else
        cli_out_abort(out);
    *secs = cli_now() - t0;
    return rc;
}

static int write_svg(const char *path, const cli_plot *pl, double *secs, double *bytes)
{
    double t0 = cli_now();
    cli_out *out;
    int rc = cli_out_open(&out, path);
    if (rc != CLI_OK)
        return rc;
    rc = cli_plot_svg(out, pl);
    rc = rc == CLI_OK || cli_out_failed(out) ? cli_out_commit(out) : (cli_out_abort(out), rc);
    *secs = cli_now() - t0;
    struct stat st;
    *bytes = stat(path, &st) == 0 ? (double)st.st_size : 0;
    return rc;
}

static void stage(const char *what, double secs, double amount, const char *unit)
{
    char rate[64] = "";
    if (amount > 0 && secs > 0) {
        double r = amount / secs;
        const char *pre = r >= 1e9 ? "G" : r >= 1e6 ? "M" : r >= 1e3 ? "k" : "";
        double sc = r >= 1e9 ? 1e9 : r >= 1e6 ? 1e6 : r >= 1e3 ? 1e3 : 1;
        snprintf(rate, sizeof rate, "%8.2f %s%s/s", r / sc, pre, unit);
    }
    printf("  %-44s %8.3f s  %s\n", what, secs, rate);
}

/* ---- the command, phase by phase ---- */

/* Everything the demo makes, with the time of each stage. */
typedef struct demo {
    cli_opts o;
    cli_progress *prog;
    char *f_fit, *f_samples, *f_over, *f_corner, *f_corners;
    size_t n, nsamples;
    part pt;
    l1s_curve *curve;
    cli_cubic cubic;
    int nblocks; /* D^0..D^(nblocks-1) in fit.npy */
    straight sl, scub;
    corners cl, ccub, ccut;
    size_t ncorner;
    cut pieces; /* the fit cut at corners of more than CORNER_DEG degrees */
    double t_gen, t_fit, t_build, t_wfit, b_wfit, t_sample, t_wsamp, b_wsamp, t_cubic, t_meas;
    double t_over, b_over, t_corner, b_corner, t_cut, t_corners, b_corners;
} demo;

static void demo_free(demo *dm)
{
    cli_progress_free(dm->prog);
    cli_cubic_free(&dm->cubic);
    l1s_curve_free(dm->curve);
    free(dm->pt.runs);
    free(dm->pt.p);
    free(dm->f_fit);
    free(dm->f_samples);
    free(dm->f_over);
    free(dm->f_corner);
    free(dm->f_corners);
    for (size_t k = 0; dm->pieces.curve && k < dm->pieces.count; k++)
        l1s_curve_free(dm->pieces.curve[k]);
    free(dm->pieces.curve);
    free(dm->pieces.pc);
}

/* Options, the output directory and the files' names. */
static int demo_prepare(demo *dm, int argc, char **argv)
{
    cli_opts *o = &dm->o;
    cli_opts_init(o, "demo");
    int rc = cli_parse(CLI_CMD_DEMO, argc, argv, o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_demo(), -1) : rc;
    if (o->points < MIN_POINTS) {
        cli_error("--points: at least %d for the demo's part, got %zu", MIN_POINTS, o->points);
        return CLI_INPUT;
    }
    if (mkdir(o->outdir, 0777) != 0 && errno != EEXIST) {
        cli_error("cannot create '%s': %s", o->outdir, strerror(errno));
        return CLI_INPUT;
    }
    struct stat dst;
    if (stat(o->outdir, &dst) != 0 || !S_ISDIR(dst.st_mode)) {
        cli_error("cannot write into '%s': %s", o->outdir, strerror(ENOTDIR));
        return CLI_INPUT;
    }
    dm->prog = cli_progress_new(o);
    dm->n = dm->nsamples = o->points;
    dm->f_fit = join(o->outdir, "fit.npy");
    dm->f_samples = join(o->outdir, "samples.npy");
    dm->f_over = join(o->outdir, "overview.svg");
    dm->f_corner = join(o->outdir, "corner.svg");
    dm->f_corners = join(o->outdir, "corners.svg");
    if (!dm->f_fit || !dm->f_samples || !dm->f_over || !dm->f_corner || !dm->f_corners) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    return CLI_OK;
}

/* 1-2. The part, its fit D^1..D^K, and the spline (which copies them). */
static int demo_fit(demo *dm)
{
    size_t n = dm->n, K = (size_t)dm->o.order;
    double t0 = cli_now();
    cli_progress_begin(dm->prog, "generating the part", 0, CLI_UNIT_NONE);
    if (generate(&dm->pt, n) < 0) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    cli_progress_end(dm->prog);
    dm->t_gen = cli_now() - t0;
    double *u = malloc(n * sizeof(double)), *all = malloc((K + 1) * n * 3 * sizeof(double));
    if (!u || !all) {
        free(u);
        free(all);
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    memcpy(all, dm->pt.p, n * 3 * sizeof(double));
    l1s_options lib;
    cli_lib_options(&dm->o, &lib);
    l1s_report rep;
    char what[128];
    snprintf(what, sizeof what, "fitting %zu points", n);
    cli_progress_begin(dm->prog, what, 0, CLI_UNIT_POINTS);
    t0 = cli_now();
    l1s_status st = l1s_fit_curve(n, 3, dm->pt.p, NULL, &lib, u, all + n * 3, &rep);
    dm->t_fit = cli_now() - t0;
    cli_progress_add(dm->prog, (double)n);
    cli_progress_end(dm->prog);
    int rc = CLI_OK;
    if (st != L1S_OK) {
        cli_error("demo: fit failed: %s", l1s_status_message(st));
        rc = CLI_INTERNAL;
    } else {
        cli_progress_begin(dm->prog, "building the spline", 0, CLI_UNIT_NONE);
        t0 = cli_now();
        st = l1s_curve_from_derivs(&dm->curve, n, 3, dm->o.order, 0, u, 0, all);
        dm->t_build = cli_now() - t0;
        cli_progress_end(dm->prog);
        if (st != L1S_OK) {
            cli_error("demo: building the spline failed: %s", l1s_status_message(st));
            rc = CLI_INTERNAL;
        }
    }
    free(u);
    free(all);
    return rc;
}

/* 3-4. fit.npy (u, D^0, D^1, D^2 per point, from the curve) and
 * samples.npy (uniform in the parameter). */
static int demo_files(demo *dm)
{
    knot_rows kr = {l1s_curve_params(dm->curve), {NULL}, dm->n, 3, dm->o.order + 1};
    for (int j = 0; j <= dm->o.order && j < 3; j++)
        kr.d[j] = l1s_curve_derivs(dm->curve, j);
    if (kr.nblocks > 3)
        kr.nblocks = 3; /* the file holds D^0..D^2 at most */
    dm->nblocks = kr.nblocks;
    int rc = write_table(dm->f_fit, dm->n, 1 + (size_t)kr.nblocks * 3, knot_row, &kr, dm->prog,
                         &dm->t_wfit, &dm->b_wfit);
    if (rc != CLI_OK)
        return rc;
    size_t m = dm->nsamples;
    double *ts = malloc(m * sizeof(double)), *vs = malloc(m * 3 * sizeof(double));
    if (!ts || !vs) {
        free(ts);
        free(vs);
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    cli_progress_begin(dm->prog, "sampling", 0, CLI_UNIT_NONE);
    double t0 = cli_now();
    if (l1s_curve_sample(dm->curve, m, L1S_BY_PARAM, ts) != L1S_OK ||
        l1s_curve_eval(dm->curve, m, ts, 0, vs, NULL) != L1S_OK) {
        cli_progress_cancel(dm->prog);
        cli_error("demo: sampling failed");
        rc = CLI_INTERNAL;
    } else {
        dm->t_sample = cli_now() - t0;
        cli_progress_end(dm->prog);
        sample_ctx sc = {ts, vs};
        rc =
            write_table(dm->f_samples, m, 4, sample_row, &sc, dm->prog, &dm->t_wsamp, &dm->b_wsamp);
    }
    free(ts);
    free(vs);
    return rc;
}

/* 5b. The fit cut at the corners (l1s_split_pieces, l1s_fit_piece): one
 * curve per piece, each piece's u0 the corner's parameter. */
static int demo_cut(demo *dm)
{
    size_t n = dm->n, K = (size_t)dm->o.order;
    cli_opts co = dm->o;
    co.corners = CORNER_DEG;
    l1s_options lib;
    cli_lib_options(&co, &lib);
    cut *c = &dm->pieces;
    cli_progress_begin(dm->prog, "fitting the pieces", 0, CLI_UNIT_POINTS);
    double t0 = cli_now();
    l1s_status st = l1s_split_pieces(n, 3, dm->pt.p, &lib, 0, NULL, &c->count, NULL, NULL);
    double *u = malloc(n * sizeof(double)), *D = malloc((K + 1) * n * 3 * sizeof(double));
    if (st == L1S_OK && (!(c->pc = malloc(c->count * sizeof *c->pc)) ||
                         // NOLINTNEXTLINE(bugprone-sizeof-expression): an array of pointers
                         !(c->curve = calloc(c->count, sizeof *c->curve)) || !u || !D))
        st = L1S_ERR_NOMEM;
    if (st == L1S_OK)
        st = l1s_split_pieces(n, 3, dm->pt.p, &lib, c->count, c->pc, &c->count, NULL, NULL);
    double u0 = 0;
    for (size_t k = 0; st == L1S_OK && k < c->count; k++) {
        size_t m = c->pc[k].count;
        st = l1s_fit_piece(n, 3, dm->pt.p, &c->pc[k], c->pc[k].corner ? u0 : 0, &lib, u, D + m * 3,
                           NULL);
        if (st != L1S_OK)
            break;
        memcpy(D, dm->pt.p + c->pc[k].first * 3, m * 3 * sizeof(double));
        st = l1s_curve_from_derivs(&c->curve[k], m, 3, dm->o.order, 0, u, 0, D);
        u0 = u[m - 1];
    }
    dm->t_cut = cli_now() - t0;
    cli_progress_add(dm->prog, (double)n);
    cli_progress_end(dm->prog);
    free(u);
    free(D);
    if (st != L1S_OK) {
        cli_error("demo: the fit of the pieces failed: %s", l1s_status_message(st));
        return st == L1S_ERR_NOMEM ? CLI_INTERNAL : CLI_INPUT;
    }
    return CLI_OK;
}

/* 5-6. The cubic spline through the same points, and both measured. */
static int demo_measure(demo *dm)
{
    cli_progress_begin(dm->prog, "cubic spline", 0, CLI_UNIT_NONE);
    double t0 = cli_now();
    const double *uk = l1s_curve_params(dm->curve);
    if (cli_cubic_build(&dm->cubic, dm->n, 3, uk, dm->pt.p, 0, 0) < 0) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    dm->t_cubic = cli_now() - t0;
    cli_progress_end(dm->prog);
    cli_progress_begin(dm->prog, "measuring", 0, CLI_UNIT_NONE);
    t0 = cli_now();
    meas ml = {dm->curve, NULL, NULL}, mc = {NULL, &dm->cubic, NULL},
         mp = {NULL, NULL, &dm->pieces};
    if (check_straight(&dm->pt, uk, &ml, &dm->sl) < 0 ||
        check_straight(&dm->pt, uk, &mc, &dm->scub) < 0) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    check_corners(&dm->pt, uk, &ml, &dm->cl, &dm->ncorner);
    check_corners(&dm->pt, uk, &mc, &dm->ccub, NULL);
    check_corners(&dm->pt, uk, &mp, &dm->ccut, NULL);
    dm->t_meas = cli_now() - t0;
    cli_progress_end(dm->prog);
    return CLI_OK;
}

/* 7. Pictures: the whole part from above, and the first level's top right
 * corner (the fourth run's start) with the cubic spline and both combs. */
static int demo_pictures(demo *dm)
{
    const cli_opts *o = &dm->o;
    cli_progress_begin(dm->prog, "drawing", 0, CLI_UNIT_NONE);
    char title[256], l1[128];
    snprintf(l1, sizeof l1, "local L1 spline C^%d (order %d)", o->order, o->order);
    snprintf(title, sizeof title, "l1spline demo: machined part, %zu points, %s", dm->n, l1);
    cli_plot pl;
    memset(&pl, 0, sizeof pl);
    pl.title = title;
    pl.xlabel = "x (mm)";
    pl.ylabel = "y (mm)";
    pl.equal_axes = 1;
    pl.n = dm->n;
    pl.d = 3;
    pl.p = dm->pt.p;
    pl.c0 = 0;
    pl.c1 = 1;
    pl.max_vertices = 4000;
    pl.max_markers = 1500;
    pl.max_teeth = 600;
    pl.curves[0] = (cli_curve_view){l1, "#1f5fbf", 0, dm->curve, NULL, 0};
    pl.ncurves = 1;
    int rc = write_svg(dm->f_over, &pl, &dm->t_over, &dm->b_over);
    if (rc != CLI_OK)
        return rc;
    const double *pc = dm->pt.p + dm->pt.runs[3].i0 * 3, h = dm->pt.h; /* (hw, hh), level 0 */
    pl.zoom_set = 1;
    pl.zoom[0] = pc[0] - 4.2 * h;
    pl.zoom[1] = pc[0] + 0.6 * h;
    pl.zoom[2] = pc[1] - 3.4 * h;
    pl.zoom[3] = pc[1] + 0.45 * h;
    char title2[256];
    snprintf(title2, sizeof title2, "corner zoom: %s vs natural cubic spline (%zu points)", l1,
             dm->n);
    pl.title = title2;
    pl.curves[0].comb = 1;
    pl.curves[1] = (cli_curve_view){"natural cubic spline C^2", "#d62728", 1, NULL, &dm->cubic, 1};
    pl.ncurves = 2;
    pl.max_teeth = 160;
    rc = write_svg(dm->f_corner, &pl, &dm->t_corner, &dm->b_corner);
    if (rc != CLI_OK)
        return rc;
    /* The same corner without and with the cut: the two pieces that meet
     * there, sharp, over the uncut spline's bend. */
    size_t c = dm->pt.runs[3].i0, k = piece_of(&dm->pieces, c);
    char title3[256], lcut[128], lnext[64];
    snprintf(title3, sizeof title3, "corner zoom: %s, uncut and cut at corners (%zu points)", l1,
             dm->n);
    snprintf(lcut, sizeof lcut, "--corners %d: the pieces, G0 at the corner", CORNER_DEG);
    snprintf(lnext, sizeof lnext, "--corners %d: the next piece", CORNER_DEG);
    pl.title = title3;
    pl.curves[0] = (cli_curve_view){
        "uncut (one piece): the tie-break's bend", "#7f7f7f", 1, dm->curve, NULL, 0};
    pl.curves[1] =
        (cli_curve_view){lcut, "#1f5fbf", 0, k > 0 ? dm->pieces.curve[k - 1] : NULL, NULL, 0};
    pl.curves[2] = (cli_curve_view){lnext, "#1f5fbf", 0, dm->pieces.curve[k], NULL, 0};
    pl.ncurves = k > 0 ? 3 : 1;
    rc = write_svg(dm->f_corners, &pl, &dm->t_corners, &dm->b_corners);
    if (rc == CLI_OK)
        cli_progress_end(dm->prog);
    return rc;
}

/* The summary on standard output. */
static int demo_summary(const demo *dm)
{
    const cli_opts *o = &dm->o;
    const part *pt = &dm->pt;
    size_t n = dm->n;
    int threads = o->engine == L1S_ENGINE_SERIAL ? 1
                  : o->threads > 0               ? o->threads
                                                 : l1s_default_threads();
    static const char *const engines[] = {"auto", "serial", "batch", "pipeline"};
    size_t nlines = 0, narcs = 0;
    for (size_t r = 0; r < pt->nruns; r++)
        pt->runs[r].kind == LINE ? nlines++ : narcs++;
    char what[128];
    printf("l1spline demo: a synthetic 3D scan of a machined part (deterministic)\n");
    printf("  %zu points along the outline of a stepped plate, %d levels %g mm apart: %zu "
           "straight runs,\n  %zu circular arcs, %zu sharp corners between straight runs; "
           "point spacing h = %.3g mm\n",
           n, LEVELS, LEVEL_DZ, nlines, narcs, dm->ncorner, pt->h);
    printf("  fit: local L1 spline C^%d (order %d, degree %d), chordal parameters, engine %s, "
           "%d thread%s\n\n",
           o->order, o->order, 2 * o->order + 1, engines[o->engine], threads,
           threads == 1 ? "" : "s");
    printf("stage                                              time     throughput\n");
    stage("generate the points", dm->t_gen, (double)n, "points");
    snprintf(what, sizeof what, "fit D^1..D^%d", o->order);
    stage(what, dm->t_fit, (double)n, "points");
    stage("build the spline (Hermite segments)", dm->t_build, (double)n, "points");
    snprintf(what, sizeof what, "write fit.npy (%.1f MB)", dm->b_wfit * 1e-6);
    stage(what, dm->t_wfit, dm->b_wfit, "B");
    snprintf(what, sizeof what, "sample %zu parameters", dm->nsamples);
    stage(what, dm->t_sample, (double)dm->nsamples, "samples");
    snprintf(what, sizeof what, "write samples.npy (%.1f MB)", dm->b_wsamp * 1e-6);
    stage(what, dm->t_wsamp, dm->b_wsamp, "B");
    stage("natural cubic spline (tridiagonal solve)", dm->t_cubic, (double)n, "points");
    stage("shape checks (both splines)", dm->t_meas, 0, "");
    snprintf(what, sizeof what, "overview.svg (%.0f kB)", dm->b_over * 1e-3);
    stage(what, dm->t_over, 0, "");
    snprintf(what, sizeof what, "corner.svg (%.0f kB)", dm->b_corner * 1e-3);
    stage(what, dm->t_corner, 0, "");
    snprintf(what, sizeof what, "fit cut at corners (%zu pieces)", dm->pieces.count);
    stage(what, dm->t_cut, (double)n, "points");
    snprintf(what, sizeof what, "corners.svg (%.0f kB)", dm->b_corners * 1e-3);
    stage(what, dm->t_corners, 0, "");
    printf("\nstraight runs: the spline sampled at %d points per segment on every interior "
           "segment of a\nrun (all but the first and the last), its largest distance from the "
           "straight segment\nbetween the run's end points; \"straight\" when below 1e-9 x the "
           "run's length.\n",
           PER_SEG - 1);
    printf("  L1 spline:    %zu of %zu runs straight (largest distance %.2g x run length)\n",
           dm->sl.straight, dm->sl.runs, dm->sl.worst);
    printf("  cubic spline: %zu of %zu runs straight (largest distance %.2g x run length)\n",
           dm->scub.straight, dm->scub.runs, dm->scub.worst);
    printf("\ncorners: the spline sampled at %d points per segment over the %d segments either "
           "side of\neach corner between two straight runs, its largest distance from the two "
           "runs, in h:\n",
           CORNER_PER, CORNER_SEGS);
    printf("  L1 spline:    %.3g h, all of it on the two segments touching a corner (the "
           "others: %.2g h)\n",
           dm->cl.worst, dm->cl.far_worst);
    printf("  cubic spline: %.3g h, and still %.2g h on the segments 2 to %d away from the "
           "corner\n",
           dm->ccub.worst, dm->ccub.far_worst, CORNER_SEGS);
    printf("  The L1 spline's bend is the paper's tie-break (Lemma 2 d): at a corner point the\n"
           "  derivative is the mean of the two slopes, so the two segments touching the corner\n"
           "  bulge outwards by up to %.0f %% of a segment; the runs beyond stay straight.\n"
           "  The cubic spline's deviation is %.2g times as large and rings along both runs.\n",
           dm->cl.worst * 100, dm->cl.worst > 0 ? dm->ccub.worst / dm->cl.worst : 0.0);
    printf("  Cut at corners (fit --corners %d: %zu pieces, each fitted on its own, sharing\n"
           "  its corner points): %.2g h, the corners kept sharp (G0 there, C^%d elsewhere).\n",
           CORNER_DEG, dm->pieces.count, dm->ccut.worst, o->order);
    printf("\nfiles in %s/: fit.npy (u, x, y, z, D^1%s per point), samples.npy (u, x, y, z),\n"
           "  overview.svg (from above), corner.svg (a corner, with the cubic spline and both "
           "curvature combs),\n  corners.svg (the same corner without and with --corners %d)\n",
           o->outdir, dm->nblocks > 2 ? ", D^2" : "", CORNER_DEG);
    fflush(stdout);
    return ferror(stdout) ? CLI_INTERNAL : CLI_OK;
}

int cli_cmd_demo(int argc, char **argv)
{
    demo dm;
    memset(&dm, 0, sizeof dm);
    int rc = demo_prepare(&dm, argc, argv);
    if (rc < 0)
        rc = CLI_OK; /* --help */
    else if (rc == CLI_OK && (rc = demo_fit(&dm)) == CLI_OK && (rc = demo_files(&dm)) == CLI_OK &&
             (rc = demo_cut(&dm)) == CLI_OK && (rc = demo_measure(&dm)) == CLI_OK &&
             (rc = demo_pictures(&dm)) == CLI_OK)
        rc = demo_summary(&dm);
    demo_free(&dm);
    return rc;
}
