/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fit front end: validation, duplicates, chordal parameters, closed curves,
 * and the choice of engine (or of the caller's derivative method).
 */
#include "fit.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "kernel.h"
#include "options.h"
#include "report.h"
#include "team.h"
#include "threads.h"

/* A prepared problem: the sequence to run and how its rows map to output. */
typedef struct prep {
    l1s_seq seq;
    const double *u;   /* the knots' parameters */
    const double *pts; /* D^0 of the knots: caller's array or owned copy */
    double *owned_pts; /* compacted copy (drop_duplicates), or NULL */
    double *owned_u;   /* chordal parameters when the caller gave no u_out */
    double *owned_du;  /* the sequence's steps (seq.du) */
    int team;          /* the front end's threads (prep_team), 0 until probed */
    int team_want;     /* the count that probe asked for */
    /* The chordal parameters' running sum when the engine runs it (u_sum
     * != NULL, prepare_curve on a team): u_sum[k] = u_sum[k-1] + du[k-1]
     * for k < rows, checked; sum_status / sum_index its first failure. */
    double *u_sum;
    l1s_status sum_status;
    size_t sum_index;
    int repeat;  /* closed: the last row is the closing repeat */
    size_t rows; /* output rows: knots, plus the closing repeat row */
    double period_end;
    size_t *rows_of; /* input row of each knot when rows were dropped */
    l1s_options opt;
} prep;

static void prep_free(prep *p)
{
    free(p->owned_pts);
    free(p->owned_u);
    free(p->owned_du);
    free(p->rows_of);
}

/* Steps of caller parameters: du[i] = u[i+1] - u[i] for i < n - 1. */
static double *param_steps(const double *u, size_t n)
{
    double *du = malloc((n > 1 ? n - 1 : 1) * sizeof(double));
    if (du)
        for (size_t i = 0; i + 1 < n; i++)
            du[i] = u[i + 1] - u[i];
    return du;
}

int l1s_points_equal(const double *a, const double *b, size_t d)
{
    for (size_t c = 0; c < d; c++)
        if (a[c] != b[c])
            return 0;
    return 1;
}

/* The front end's checks and steps run over the team in chunks of this
 * many rows, for fits of at least PREP_MIN_ROWS rows (below, a team's
 * start costs more than it saves) and not with the serial engine; the
 * team is the engine's thread count, probed once a fit. Each chunk reports
 * its first event, and the first in row order wins: the serial loop's
 * result, whatever the team. */
#define PREP_CHUNK 16384
#define PREP_MIN_ROWS (2 * PREP_CHUNK)

static int prep_team(prep *p, size_t rows)
{
    if (p->team == 0) {
        int want = p->opt.threads > 0 ? p->opt.threads : l1s_default_threads();
        size_t most = rows / PREP_CHUNK;
        want = (size_t)want > most ? (int)most : want;
        p->team_want = want;
        p->team = rows < PREP_MIN_ROWS || p->opt.engine == L1S_ENGINE_SERIAL || want < 2
                      ? 1
                      : l1s_threads_available(want);
    }
    return p->team;
}

/* The first index in [0, count) whose value is not finite, or count. */
typedef struct finite_scan {
    const double *v;
    size_t count;
} finite_scan;

/* The scans below have no branch inside a chunk (so they vectorise with
 * plain 64-bit integer operations): with e the exponent bits of a double,
 * e + 2^52 reaches the sign bit exactly when e is all ones (an infinity or
 * a NaN). */
#define SCAN_EXP 0x7ff0000000000000u
#define SCAN_ULP 0x0010000000000000u

static uint64_t scan_bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

/* 1 if v[lo..hi) holds an infinity or a NaN; the caller finds the index. */
static int any_not_finite(const double *v, size_t lo, size_t hi)
{
    uint64_t acc = 0;
    for (size_t i = lo; i < hi; i++)
        acc |= (scan_bits(v[i]) & SCAN_EXP) + SCAN_ULP;
    return (acc >> 63) != 0;
}

static size_t finite_chunk(size_t c, void *ctx)
{
    const finite_scan *f = ctx;
    size_t lo = c * PREP_CHUNK, hi = lo + PREP_CHUNK < f->count ? lo + PREP_CHUNK : f->count;
    if (!any_not_finite(f->v, lo, hi))
        return f->count;
    for (size_t i = lo; i < hi; i++)
        if (!isfinite(f->v[i]))
            return i;
    return f->count;
}

static size_t first_not_finite(const double *v, size_t count, int team)
{
    finite_scan f = {v, count};
    return l1s_team_first((count + PREP_CHUNK - 1) / PREP_CHUNK, team, finite_chunk, &f, count);
}

/* Steps du[i-1] from point i-1 to point i for 1 <= i < n over the team;
 * returns the first i whose point equals the one before (its step is not
 * computed), or n. */
typedef struct step_scan {
    size_t n, d;
    const double *pts;
    int param;
    double *du;
} step_scan;

static size_t step_chunk(size_t c, void *ctx)
{
    const step_scan *s = ctx;
    size_t lo = 1 + c * PREP_CHUNK, hi = lo + PREP_CHUNK < s->n ? lo + PREP_CHUNK : s->n,
           dup = s->n;
    for (size_t i = lo; i < hi; i++) {
        const double *pi = s->pts + i * s->d;
        if (l1s_points_equal(pi, pi - s->d, s->d)) {
            dup = dup == s->n ? i : dup;
            continue;
        }
        s->du[i - 1] = l1s_param_step(pi - s->d, pi, s->d, s->param);
    }
    return dup;
}

static size_t team_steps(size_t n, size_t d, const double *pts, int param, double *du, int team)
{
    step_scan s = {n, d, pts, param, du};
    return l1s_team_first((n - 1 + PREP_CHUNK - 1) / PREP_CHUNK, team, step_chunk, &s, n);
}

/* Common checks of sizes and options (copied as l1s_options_read reads them). */
static l1s_status check_common(size_t n, size_t d, const double *values, const l1s_options *options,
                               l1s_report *r, prep *p)
{
    memset(p, 0, sizeof *p);
    l1s_status st = l1s_options_read(options, &p->opt);
    if (!values)
        return l1s_fail(r, L1S_ERR_NULL, 0, 0);
    if (d == 0)
        return l1s_fail(r, L1S_ERR_DIM, 0, 0);
    if (st != L1S_OK)
        return l1s_fail(r, st, 0, 0);
    if (n < 2)
        return l1s_fail(r, L1S_ERR_TOO_FEW, n, 0);
    /* Output: (K + 1) blocks of n x d doubles must be addressable. */
    size_t k1 = (size_t)p->opt.order + 1;
    if (d > SIZE_MAX / n || n * d > SIZE_MAX / k1 / sizeof(double))
        return l1s_fail(r, L1S_ERR_OVERFLOW, 0, 0);
    size_t k = first_not_finite(values, n * d, prep_team(p, n));
    if (k < n * d)
        return l1s_fail(r, L1S_ERR_NOT_FINITE, k / d, k % d);
    return L1S_OK;
}

/* The caller's parameters (or abscissae) u: finite and increasing. Over
 * the team in chunks; a chunk tests all its rows without a branch and only
 * a chunk with a fault is walked row by row, which gives the serial loop's
 * first fault (row i: not finite before not increasing). The event is
 * 2 i + kind, kind 0 not finite, 1 not increasing; 2 n for none. */
typedef struct param_scan {
    const double *u;
    size_t n;
} param_scan;

static size_t param_chunk(size_t c, void *ctx)
{
    const param_scan *ps = ctx;
    const double *u = ps->u;
    size_t lo = c * PREP_CHUNK, hi = lo + PREP_CHUNK < ps->n ? lo + PREP_CHUNK : ps->n;
    /* Each t = u[i] - u[i-1] (i >= 1) is positive and finite where the
     * rows are finite and increasing (no step of increasing doubles rounds
     * to 0); t <= 0 sets the sign bit of t's bits (t < 0, -0) or of the
     * bits minus 1 (+0), a non-finite t that of its exponent plus 2^52.
     * A flag from an overflowing step of finite rows only sends the chunk
     * to the row-by-row walk. */
    uint64_t acc = lo == 0 ? (scan_bits(u[0]) & SCAN_EXP) + SCAN_ULP : 0;
    for (size_t i = lo > 0 ? lo : 1; i < hi; i++) {
        uint64_t t = scan_bits(u[i] - u[i - 1]);
        acc |= t | (t - 1) | ((t & SCAN_EXP) + SCAN_ULP);
    }
    if (!(acc >> 63))
        return 2 * ps->n;
    for (size_t i = lo; i < hi; i++) {
        if (!isfinite(u[i]))
            return 2 * i;
        if (i > 0 && !(u[i] > u[i - 1]))
            return 2 * i + 1;
    }
    return 2 * ps->n;
}

static l1s_status check_params(size_t n, const double *u, int team, l1s_report *r)
{
    param_scan ps = {u, n};
    size_t e = l1s_team_first((n + PREP_CHUNK - 1) / PREP_CHUNK, team, param_chunk, &ps, 2 * n);
    if (e == 2 * n)
        return L1S_OK;
    return l1s_fail(r, e % 2 ? L1S_ERR_NOT_INCREASING : L1S_ERR_NOT_FINITE, e / 2, 0);
}

static l1s_status prepare_functional(size_t n, size_t m, const double *x, const double *y,
                                     const l1s_options *options, l1s_report *r, prep *p)
{
    l1s_status st = check_common(n, m, y, options, r, p);
    if (st != L1S_OK)
        return st;
    if (!x)
        return l1s_fail(r, L1S_ERR_NULL, 0, 0);
    if ((st = check_params(n, x, prep_team(p, n), r)) != L1S_OK)
        return st;
    size_t knots = n;
    if (p->opt.closed) {
        /* GSL-style periodic data: the last row is the first, one period on. */
        if (n < 3)
            return l1s_fail(r, L1S_ERR_TOO_FEW, n, 0);
        for (size_t c = 0; c < m; c++)
            if (y[(n - 1) * m + c] != y[c])
                return l1s_fail(r, L1S_ERR_PERIOD, n - 1, c);
        knots = n - 1;
    }
    /* The steps are x's differences, taken where the kernel reads them (no
     * array of n steps: the fit's memory stays input + output). Closed: the
     * n - 1 steps include the closing one, x[n-1] - x[n-2]. */
    p->pts = y;
    p->u = x;
    p->rows = n;
    p->period_end = x[n - 1];
    p->seq = (l1s_seq){knots, m, NULL, p->opt.closed != 0, L1S_FRAME_AXES, x};
    return L1S_OK;
}

/* A chordal step: a chord can overflow, or be lost next to a large u (the
 * same checks as the stream makes, so both paths agree). */
static l1s_status check_step(double u0, double u1, size_t index, l1s_report *r)
{
    if (!isfinite(u1))
        return l1s_fail(r, L1S_ERR_NOT_FINITE, index, 0);
    if (!(u1 > u0))
        return l1s_fail(r, L1S_ERR_NOT_INCREASING, index, 0);
    return L1S_OK;
}

/* u_buf: n doubles for the chordal parameters, or NULL to allocate. */
static l1s_status prepare_curve(size_t n, size_t d, const double *points, const double *u,
                                const l1s_options *options, l1s_report *r, double *u_buf, prep *p)
{
    l1s_status st = check_common(n, d, points, options, r, p);
    if (st != L1S_OK)
        return st;
    if (u && (st = check_params(n, u, prep_team(p, n), r)) != L1S_OK)
        return st;
    size_t m = n;
    const double *pts = points;
    int chordal = u == NULL;
    int team = chordal ? prep_team(p, n) : 1;
    if (team > 1) {
        /* The steps over the team, then their running sum (in order: the
         * serial loop's bits); with a duplicate point the serial path below
         * (the error, or the compaction of drop_duplicates). */
        if (!(p->owned_du = malloc(n * sizeof(double))))
            return l1s_fail(r, L1S_ERR_NOMEM, 0, 0);
        size_t dup = team_steps(n, d, points, p->opt.param, p->owned_du, team);
        if (dup == n) {
            if (!u_buf && !(u_buf = p->owned_u = malloc(n * sizeof(double))))
                return l1s_fail(r, L1S_ERR_NOMEM, 0, 0);
            /* The running sum waits for the engine, which runs it on one of
             * its threads beside the windows (run_sum, finish_sum). */
            p->u_sum = u_buf;
            u = u_buf;
            chordal = 2; /* done */
        } else {
            free(p->owned_du);
            p->owned_du = NULL;
        }
    }
    if (chordal == 1) {
        /* Chordal parameters need distinct consecutive points (du = 0). */
        size_t dups = 0;
        for (size_t i = 1; i < n; i++)
            if (l1s_points_equal(points + i * d, points + (i - 1) * d, d)) {
                if (!p->opt.drop_duplicates)
                    return l1s_fail(r, L1S_ERR_DUPLICATE, i, 0);
                dups++;
            }
        m = n - dups;
        if (m < 2)
            return l1s_fail(r, L1S_ERR_TOO_FEW, m, 0);
        double *cp = NULL;
        if (dups && (!(cp = p->owned_pts = malloc(m * d * sizeof(double))) ||
                     !(p->rows_of = malloc(m * sizeof(size_t)))))
            return l1s_fail(r, L1S_ERR_NOMEM, 0, 0);
        if (!u_buf && !(u_buf = p->owned_u = malloc(m * sizeof(double))))
            return l1s_fail(r, L1S_ERR_NOMEM, 0, 0);
        /* m steps: m - 1 chords, and room for the closing chord. */
        if (!(p->owned_du = malloc(m * sizeof(double))))
            return l1s_fail(r, L1S_ERR_NOMEM, 0, 0);
        if (r)
            r->dropped = dups;
        /* Parameters over the kept points; errors name the input row. */
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            const double *pi = points + i * d;
            if (i > 0 && l1s_points_equal(pi, pi - d, d))
                continue;
            if (cp) {
                memcpy(cp + k * d, pi, d * sizeof(double));
                p->rows_of[k] = i;
            }
            if (k == 0) {
                u_buf[0] = 0;
            } else {
                const double *prev = cp ? cp + (k - 1) * d : pi - d;
                p->owned_du[k - 1] = l1s_param_step(prev, pi, d, p->opt.param);
                u_buf[k] = u_buf[k - 1] + p->owned_du[k - 1];
                if ((st = check_step(u_buf[k - 1], u_buf[k], i, r)) != L1S_OK)
                    return st;
            }
            k++;
        }
        pts = cp ? cp : points;
        u = u_buf;
    } else if (!chordal) {
        if (u_buf)
            memcpy(u_buf, u, n * sizeof(double));
        /* The caller's parameters: their differences are the steps, taken
         * where they are read (as for functional data). */
    }
    size_t knots = m;
    /* u holds m >= 2 values here (the caller's, or the chordal ones above;
     * with u_sum, once the engine has run). */
    double period_end = p->u_sum ? 0 : u[m - 1]; // NOLINT(clang-analyzer-core.uninitialized.Assign)
    if (p->opt.closed) {
        if (l1s_points_equal(pts + (m - 1) * d, pts, d)) {
            knots = m - 1; /* the closing repeat */
            p->repeat = 1;
        } else if (chordal) {
            p->owned_du[m - 1] = l1s_param_step(pts + (m - 1) * d, pts, d, p->opt.param);
            if (!p->u_sum) {
                period_end = u[m - 1] + p->owned_du[m - 1];
                if ((st = check_step(u[m - 1], period_end, n - 1, r)) != L1S_OK)
                    return st;
            }
        } else {
            /* Caller's parameters: the closing repeat carries the period. */
            return l1s_fail(r, L1S_ERR_PERIOD, n - 1, 0);
        }
        if (knots < 2)
            return l1s_fail(r, L1S_ERR_TOO_FEW, knots, 0);
    }
    p->pts = pts;
    p->rows = m;
    p->period_end = period_end;
    p->seq =
        (l1s_seq){knots, d, p->owned_du, p->opt.closed != 0, p->opt.frame, p->owned_du ? NULL : u};
    p->u = u;
    return L1S_OK;
}

/* The running sum of the steps (a side task of the engine: the kernel
 * reads only the steps). In order, the serial loop's bits; stops at the
 * first failing check. */
static void run_sum(void *ctx)
{
    prep *p = ctx;
    double *u = p->u_sum;
    const double *du = p->owned_du;
    u[0] = 0;
    for (size_t k = 1; k < p->rows; k++) {
        u[k] = u[k - 1] + du[k - 1];
        l1s_status st = check_step(u[k - 1], u[k], k, NULL);
        if (st != L1S_OK) {
            p->sum_status = st;
            p->sum_index = k;
            return;
        }
    }
}

/* After the engine (side->done: it ran the sum; else here): the sum's
 * failure, then the closing step's check, which come before any of the
 * engine's own failures (input order). Sets period_end. */
static l1s_status finish_sum(prep *p, const l1s_side_task *side, l1s_report *r)
{
    if (!p->u_sum)
        return L1S_OK;
    if (!side->done)
        run_sum(p);
    if (p->sum_status != L1S_OK)
        return l1s_fail(r, p->sum_status, p->sum_index, 0);
    size_t m = p->rows;
    const double *u = p->u_sum;
    p->period_end = u[m - 1];
    if (p->opt.closed && !p->repeat) {
        p->period_end = u[m - 1] + p->owned_du[m - 1];
        l1s_status st = check_step(u[m - 1], p->period_end, m - 1, r);
        if (st != L1S_OK)
            return st;
    }
    return L1S_OK;
}

/* A knot index a method reported, as the input row it came from. */
static l1s_status knot_failure(const prep *p, l1s_status st, l1s_report *r)
{
    if (r && p->rows_of && r->index < p->seq.n)
        r->index = p->rows_of[r->index];
    return st;
}

static l1s_status run_method(const prep *p, l1s_method_fn method, void *ctx, double *deriv,
                             l1s_report *r)
{
    const l1s_seq *s = &p->seq;
    /* A method takes the steps as an array (l1s_sequence). */
    double *du = s->du ? NULL : param_steps(s->x, s->n + (s->closed != 0));
    if (!s->du && !du)
        return l1s_fail(r, L1S_ERR_NOMEM, 0, 0);
    l1s_sequence seq = {s->n, s->d, s->du ? s->du : du, s->closed, s->frame};
    l1s_status st = method(ctx, &seq, p->pts, p->opt.order, deriv, r);
    free(du);
    return st == L1S_OK ? st : knot_failure(p, st, r);
}

/* The sum on the calling thread, for a fit that fails before its engine
 * runs: its failure comes first (input order). */
static l1s_status sum_now(prep *p, l1s_report *r)
{
    l1s_side_task none = {run_sum, p, 0};
    return finish_sum(p, &none, r);
}

/* The engine's team: the front end's probed team when it covers what the
 * engine wants (the probe had that many threads alive at once, and
 * libgomp keeps them), or when that probe found fewer threads than it
 * asked for; else a probe of its own. */
static int engine_team(const prep *p, int threads, size_t chunk)
{
    size_t nc = l1s_chunk_count(p->seq.n, chunk < 1 ? 1 : chunk);
    int want = (size_t)threads > nc ? (int)nc : threads;
    if (want < 2)
        return 1;
    if (p->team > 1 && want <= p->team)
        return want;
    if (p->team > 1 && p->team < p->team_want)
        return p->team; /* the probe found fewer threads than it asked for */
    return l1s_threads_available(want);
}

static l1s_status run_engine(prep *p, l1s_method_fn method, void *ctx, double *deriv, l1s_report *r)
{
    l1s_side_task side = {run_sum, p, 0};
    l1s_status st;
    if (method) {
        if ((st = finish_sum(p, &side, r)) != L1S_OK)
            return st;
        return run_method(p, method, ctx, deriv, r);
    }
    const l1s_seq *s = &p->seq;
    int order = p->opt.order;
    l1s_engine e = p->opt.engine;
    l1s_side_task *sp = p->u_sum ? &side : NULL;
    if (e == L1S_ENGINE_SERIAL) {
        st = l1s_engine_serial(s, order, p->pts, deriv);
    } else {
        int threads = p->opt.threads > 0 ? p->opt.threads : l1s_default_threads();
        size_t chunk = p->opt.chunk > 0 ? p->opt.chunk : L1S_DEFAULT_CHUNK;
        if (e == L1S_ENGINE_PIPELINE)
            st = l1s_engine_pipeline_team(s, order, p->pts, deriv,
                                          p->opt.pin ? (threads < 1 ? 1 : threads)
                                                     : engine_team(p, threads, chunk),
                                          chunk, p->opt.pin, sp);
        else
            st = l1s_engine_batch_team(s, order, p->pts, deriv, engine_team(p, threads, chunk),
                                       chunk, sp);
    }
    /* The parameters' failures come first (input order). */
    l1s_status sum = finish_sum(p, &side, r);
    if (sum != L1S_OK)
        return sum;
    if (st != L1S_OK)
        return st;
    /* Finite data can still give slopes beyond the double range (huge
     * values over tiny gaps): the window then yields NaN, reported here. */
    size_t cells = s->n * s->d, total = (size_t)order * cells;
    size_t k = first_not_finite(deriv, total, p->team > 1 ? p->team : 1); /* probed */
    if (k < total)
        return knot_failure(p, l1s_fail(r, L1S_ERR_NOT_FINITE, (k % cells) / s->d, k % s->d), r);
    return L1S_OK;
}

/* The engine wrote K blocks of knots x d; spread them to blocks of rows x d
 * (in place, last block first) and give the closing repeat row the first
 * knot's derivatives. */
static void spread_repeat(const prep *p, double *deriv)
{
    size_t knots = p->seq.n, rows = p->rows, d = p->seq.d;
    if (rows == knots)
        return;
    for (int j = p->opt.order - 1; j >= 0; j--) {
        double *src = deriv + (size_t)j * knots * d, *dst = deriv + (size_t)j * rows * d;
        memmove(dst, src, knots * d * sizeof(double));
        memcpy(dst + knots * d, dst, d * sizeof(double));
    }
}

/* A fit after its preparation (status st): the engine, the closing row,
 * the report; frees p. */
static l1s_status fit_prepared(prep *p, l1s_status st, l1s_method_fn method, void *ctx,
                               double *deriv, l1s_report *report)
{
    if (st == L1S_OK && !deriv && (st = sum_now(p, report)) == L1S_OK)
        st = l1s_fail(report, L1S_ERR_NULL, 0, 0);
    if (st == L1S_OK && (st = run_engine(p, method, ctx, deriv, report)) == L1S_OK) {
        spread_repeat(p, deriv);
        l1s_report_ok(report, p->rows);
    }
    prep_free(p);
    return st;
}

l1s_status l1s_fit_functional_with(size_t n, size_t m, const double *x, const double *y,
                                   const l1s_options *options, l1s_method_fn method, void *ctx,
                                   double *deriv, l1s_report *report)
{
    prep p;
    l1s_report_init(report);
    l1s_status st = prepare_functional(n, m, x, y, options, report, &p);
    return fit_prepared(&p, st, method, ctx, deriv, report);
}

l1s_status l1s_fit_functional(size_t n, size_t m, const double *x, const double *y,
                              const l1s_options *options, double *deriv, l1s_report *report)
{
    return l1s_fit_functional_with(n, m, x, y, options, NULL, NULL, deriv, report);
}

l1s_status l1s_fit_curve_with(size_t n, size_t d, const double *points, const double *u,
                              const l1s_options *options, l1s_method_fn method, void *ctx,
                              double *u_out, double *deriv, l1s_report *report)
{
    prep p;
    l1s_report_init(report);
    l1s_status st = prepare_curve(n, d, points, u, options, report, u_out, &p);
    return fit_prepared(&p, st, method, ctx, deriv, report);
}

l1s_status l1s_fit_curve(size_t n, size_t d, const double *points, const double *u,
                         const l1s_options *options, double *u_out, double *deriv,
                         l1s_report *report)
{
    return l1s_fit_curve_with(n, d, points, u, options, NULL, NULL, u_out, deriv, report);
}

l1s_status l1s_kept_rows(size_t n, size_t d, const double *points, const l1s_options *options,
                         size_t *kept, size_t *count)
{
    l1s_options opt;
    l1s_status st = l1s_options_read(options, &opt);
    if (st != L1S_OK)
        return st;
    if (!points || !kept || !count)
        return L1S_ERR_NULL;
    if (d == 0)
        return L1S_ERR_DIM;
    /* The rule of prepare_curve: a row equal to its predecessor is dropped. */
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (i > 0 && l1s_points_equal(points + i * d, points + (i - 1) * d, d)) {
            if (!opt.drop_duplicates)
                return L1S_ERR_DUPLICATE;
            continue;
        }
        kept[k++] = i;
    }
    *count = k;
    return L1S_OK;
}

/* D^0 of the knots into the output's first block, over the team. */
typedef struct copy_scan {
    double *dst;
    const double *src;
    size_t count;
} copy_scan;

static size_t copy_chunk(size_t c, void *ctx)
{
    const copy_scan *s = ctx;
    size_t lo = c * PREP_CHUNK, hi = lo + PREP_CHUNK < s->count ? lo + PREP_CHUNK : s->count;
    memcpy(s->dst + lo, s->src + lo, (hi - lo) * sizeof(double));
    return s->count;
}

l1s_status l1s_fit_hermite(int functional, size_t n, size_t d, const double *values,
                           const double *params, const l1s_options *options, l1s_method_fn method,
                           void *ctx, l1s_report *report, void *(*alloc)(size_t),
                           l1s_hermite_data *out)
{
    prep p;
    l1s_report_init(report);
    if (!out)
        return l1s_fail(report, L1S_ERR_NULL, 0, 0);
    memset(out, 0, sizeof *out);
    /* The knots' parameters go where the curve keeps them (alloc, room for
     * its end): a curve's preparation writes them there. Without that
     * memory the preparation allocates its own and they are copied. */
    double *ub = !functional && n >= 2 && n < SIZE_MAX / sizeof(double) - 1
                     ? alloc((n + 1) * sizeof(double))
                     : NULL;
    l1s_status st = functional ? prepare_functional(n, d, params, values, options, report, &p)
                               : prepare_curve(n, d, values, params, options, report, ub, &p);
    if (st != L1S_OK) {
        free(ub);
        prep_free(&p);
        return st;
    }
    size_t m = p.seq.n, k1 = (size_t)p.opt.order + 1;
    /* m >= 2 knots after a successful preparation (ub: m <= n). */
    double *u = ub ? ub : alloc((m + 1) * sizeof(double));
    /* The engine and the team write the output: each faults in its part. */
    double *D = alloc(m ? k1 * m * d * sizeof(double) : 1);
    if (!u || !D) {
        if ((st = sum_now(&p, report)) == L1S_OK)
            st = l1s_fail(report, L1S_ERR_NOMEM, 0, 0);
    } else {
        copy_scan cs = {D, p.pts, m * d};
        int team = prep_team(&p, m);
        (void)l1s_team_first((m * d + PREP_CHUNK - 1) / PREP_CHUNK, team, copy_chunk, &cs, m * d);
        st = run_engine(&p, method, ctx, D + m * d, report);
        if (st == L1S_OK && !ub)
            memcpy(u, p.u, m * sizeof(double));
    }
    if (st == L1S_OK) {
        *out = (l1s_hermite_data){m, p.opt.order, p.seq.closed, u, D, p.period_end};
        l1s_report_ok(report, p.rows);
    } else {
        free(u);
        free(D);
    }
    prep_free(&p);
    return st;
}
