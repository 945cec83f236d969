/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Pieces: the input cut at sharp corners and at dropouts (the header's
 * "Pieces" section states the rules). One walk over the rows decides every
 * cut with the tests the stream makes as its points arrive (pieces.h), so
 * the stream's pieces are these pieces.
 */
#include "pieces.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fit.h"
#include "kernel.h"
#include "options.h"
#include "report.h"

int l1s_row_has_nan(const double *p, size_t d)
{
    for (size_t c = 0; c < d; c++)
        if (isnan(p[c]))
            return 1;
    return 0;
}

double l1s_turn_angle(const double *prev, const double *p, const double *next, size_t d)
{
    double na = l1s_chord(prev, p, d), nb = l1s_chord(p, next, d);
    if (!(na > 0) || !(nb > 0) || isinf(na) || isinf(nb))
        return 0;
    double dif = 0, sum = 0;
    for (size_t c = 0; c < d; c++) {
        double a = (p[c] - prev[c]) / na, b = (next[c] - p[c]) / nb;
        dif += (a - b) * (a - b);
        sum += (a + b) * (a + b);
    }
    double t = 2 * atan2(sqrt(dif), sqrt(sum));
    return isnan(t) ? 0 : t;
}

int l1s_is_corner(const double *prev, const double *p, const double *next, size_t d, double angle)
{
    return angle > 0 && l1s_turn_angle(prev, p, next, d) > angle;
}

/* The rows as the walk sees them: curves (x NULL) or functional data. */
typedef struct rows {
    size_t n, N, d;  /* N: rows of the cycle (closed: without the closing repeat) */
    const double *x; /* functional abscissae, or NULL */
    const double *y; /* n x d */
    size_t start;    /* row at walk position 0 */
    int nan_gaps;    /* NaN rows are gaps */
    double gap;      /* distance gaps: > 0, else 0 */
    double angle;    /* corners: > 0, else 0 */
    int drop;        /* drop_duplicates */
    /* output */
    l1s_piece *pieces;
    size_t capacity, count, skipped, best;
    l1s_report *report;
} rows;

static size_t row_at(const rows *w, size_t k)
{
    return (w->start + k) % w->N;
}

static const double *val(const rows *w, size_t r)
{
    return w->y + r * w->d;
}

static int nan_row(const rows *w, size_t r)
{
    return (w->x && isnan(w->x[r])) || l1s_row_has_nan(val(w, r), w->d);
}

/* A distance gap between consecutive rows a, b (both without NaN). */
static int gap_between(const rows *w, size_t a, size_t b)
{
    if (!(w->gap > 0))
        return 0;
    if (w->x)
        return w->x[b] - w->x[a] > w->gap;
    return l1s_chord(val(w, a), val(w, b), w->d) > w->gap;
}

static int equal_rows(const rows *w, size_t a, size_t b)
{
    return !w->x && l1s_points_equal(val(w, a), val(w, b), w->d);
}

/* The piece at walk positions first..last (distinct points in it). */
static void close_piece(rows *w, size_t first, size_t last, size_t distinct, int corner)
{
    if (distinct > w->best)
        w->best = distinct;
    if (distinct < 2) {
        w->skipped += distinct;
        return;
    }
    if (w->count < w->capacity)
        w->pieces[w->count] = (l1s_piece){row_at(w, first), last - first + 1, 0, corner};
    w->count++;
}

/* The walk over positions 0..end (inclusive), a piece open at position 0
 * from the start when `corner` (the cycle's corner at its start). */
static l1s_status walk(rows *w, size_t end, int corner)
{
    const size_t none = SIZE_MAX;
    size_t cur = none, distinct = 0, lastd = 0, prevd = 0;
    int cur_corner = 0;
    for (size_t k = 0; k <= end; k++) {
        size_t r = row_at(w, k);
        if (w->nan_gaps && nan_row(w, r)) {
            if (cur != none)
                close_piece(w, cur, k - 1, distinct, cur_corner);
            cur = none;
            w->skipped++;
            continue;
        }
        if (cur == none || (k > 0 && gap_between(w, row_at(w, k - 1), r))) {
            if (cur != none)
                close_piece(w, cur, k - 1, distinct, cur_corner);
            cur = k, distinct = 1, lastd = k, cur_corner = k == 0 && corner;
            continue;
        }
        if (equal_rows(w, row_at(w, k - 1), r)) {
            if (!w->drop)
                return l1s_fail(w->report, L1S_ERR_DUPLICATE, r, 0);
            continue;
        }
        if (distinct >= 2 && !w->x &&
            l1s_is_corner(val(w, row_at(w, prevd)), val(w, row_at(w, lastd)), val(w, r), w->d,
                          w->angle)) {
            close_piece(w, cur, lastd, distinct, cur_corner);
            cur = lastd, distinct = 1, cur_corner = 1;
        }
        prevd = lastd, lastd = k, distinct++;
    }
    if (cur != none)
        close_piece(w, cur, end, distinct, cur_corner);
    return L1S_OK;
}

/* A closed cycle's first cut: a walk position to start from (a row after a
 * NaN row or a distance gap: *corner 0; a corner: *corner 1), or SIZE_MAX. */
static size_t first_cut(rows *w, int *corner)
{
    size_t N = w->N;
    *corner = 0;
    for (size_t r = 0; r < N; r++) {
        size_t p = (r + N - 1) % N;
        if (w->nan_gaps && nan_row(w, r))
            return (r + 1) % N;
        if (!(w->nan_gaps && nan_row(w, p)) && gap_between(w, p, r))
            return r;
    }
    if (!(w->angle > 0) || w->x)
        return SIZE_MAX;
    for (size_t r = 0; r < N; r++) {
        size_t p = (r + N - 1) % N, q = (r + 1) % N;
        if (equal_rows(w, p, r))
            continue; /* a repeat is never a corner */
        while (q != r && equal_rows(w, r, q))
            q = (q + 1) % N;
        if (q != r && q != p && l1s_is_corner(val(w, p), val(w, r), val(w, q), w->d, w->angle)) {
            *corner = 1;
            return r;
        }
    }
    return SIZE_MAX;
}

static void reverse(l1s_piece *p, size_t a, size_t b)
{
    for (; a + 1 < b; a++, b--) {
        l1s_piece t = p[a];
        p[a] = p[b - 1];
        p[b - 1] = t;
    }
}

static l1s_status split(rows *w, const l1s_options *options, size_t *count, size_t *skipped)
{
    l1s_options opt;
    l1s_status st = l1s_options_read(options, &opt);
    if (st != L1S_OK)
        return l1s_fail(w->report, st, 0, 0);
    if (w->x && opt.corner_angle > 0)
        return l1s_fail(w->report, L1S_ERR_ARG, 0, 0);
    w->nan_gaps = opt.gaps != L1S_GAPS_NONE;
    w->gap = opt.gaps == L1S_GAPS_DISTANCE ? opt.gap_distance : 0;
    w->angle = opt.corner_angle;
    w->drop = opt.drop_duplicates != 0;
    size_t n = w->n, d = w->d;
    for (size_t r = 0; r < n; r++) {
        double xv = w->x ? w->x[r] : 0;
        if (isinf(xv) || (!w->nan_gaps && isnan(xv)))
            return l1s_fail(w->report, L1S_ERR_NOT_FINITE, r, 0);
        for (size_t c = 0; c < d; c++) {
            double v = w->y[r * d + c];
            if (isinf(v) || (!w->nan_gaps && isnan(v)))
                return l1s_fail(w->report, L1S_ERR_NOT_FINITE, r, c);
        }
    }
    int cuts = w->nan_gaps || w->angle > 0;
    w->N = n;
    if (opt.closed && cuts && n >= 2 && !l1s_row_has_nan(w->y, d) &&
        l1s_points_equal(w->y, w->y + (n - 1) * d, d))
        w->N = n - 1; /* the closing repeat */
    if (!cuts || n < 2) {
        /* Uncut: the whole input, one piece (the fit judges it). */
        *count = 1;
        if (w->capacity)
            w->pieces[0] = (l1s_piece){0, n, opt.closed != 0, 0};
        *skipped = 0;
        return n < 2 ? l1s_fail(w->report, L1S_ERR_TOO_FEW, n, 0) : L1S_OK;
    }
    if (opt.closed) {
        int corner;
        size_t s = first_cut(w, &corner);
        if (s != SIZE_MAX && w->x)
            return l1s_fail(w->report, L1S_ERR_ARG, 0, 0);
        if (s == SIZE_MAX) {
            *count = 1, *skipped = 0;
            if (w->capacity)
                w->pieces[0] = (l1s_piece){0, n, 1, 0};
            return L1S_OK;
        }
        w->start = s;
        st = walk(w, corner ? w->N : w->N - 1, corner);
        if (st == L1S_OK && w->count <= w->capacity && w->count > 1) {
            /* Walk order from s to input order: rotate at the smallest first row. */
            size_t m = 0;
            for (size_t i = 1; i < w->count; i++)
                if (w->pieces[i].first < w->pieces[m].first)
                    m = i;
            reverse(w->pieces, 0, m);
            reverse(w->pieces, m, w->count);
            reverse(w->pieces, 0, w->count);
        }
    } else {
        st = walk(w, n - 1, 0);
    }
    if (st != L1S_OK)
        return st;
    *count = w->count;
    *skipped = w->skipped;
    if (w->count == 0)
        return l1s_fail(w->report, L1S_ERR_TOO_FEW, w->best, 0);
    return L1S_OK;
}

static l1s_status split_entry(size_t n, size_t d, const double *x, const double *y,
                              const l1s_options *options, size_t capacity, l1s_piece *pieces,
                              size_t *count, size_t *skipped, l1s_report *report)
{
    l1s_report_init(report);
    size_t skip_dummy;
    if (!skipped)
        skipped = &skip_dummy;
    if (!count || !y || (capacity && !pieces))
        return l1s_fail(report, L1S_ERR_NULL, 0, 0);
    *count = 0;
    *skipped = 0;
    if (d == 0)
        return l1s_fail(report, L1S_ERR_DIM, 0, 0);
    rows w = {
        .n = n, .d = d, .x = x, .y = y, .pieces = pieces, .capacity = capacity, .report = report};
    return split(&w, options, count, skipped);
}

L1S_API l1s_status l1s_split_pieces(size_t n, size_t d, const double *points,
                                    const l1s_options *options, size_t capacity, l1s_piece *pieces,
                                    size_t *count, size_t *skipped, l1s_report *report)
{
    return split_entry(n, d, NULL, points, options, capacity, pieces, count, skipped, report);
}

L1S_API l1s_status l1s_split_pieces_functional(size_t n, size_t m, const double *x, const double *y,
                                               const l1s_options *options, size_t capacity,
                                               l1s_piece *pieces, size_t *count, size_t *skipped,
                                               l1s_report *report)
{
    if (!x) {
        l1s_report_init(report);
        return L1S_ERR_NULL;
    }
    return split_entry(n, m, x, y, options, capacity, pieces, count, skipped, report);
}

L1S_API l1s_status l1s_fit_piece(size_t n, size_t d, const double *points, const l1s_piece *piece,
                                 double u0, const l1s_options *options, double *u_out,
                                 double *deriv, l1s_report *report)
{
    l1s_report_init(report);
    if (!points || !piece || !deriv)
        return l1s_fail(report, L1S_ERR_NULL, 0, 0);
    if (d == 0)
        return l1s_fail(report, L1S_ERR_DIM, 0, 0);
    l1s_options opt;
    l1s_status st = l1s_options_read(options, &opt);
    if (st != L1S_OK)
        return l1s_fail(report, st, 0, 0);
    if (!isfinite(u0))
        return l1s_fail(report, L1S_ERR_ARG, 0, 0);
    if (n < 2)
        return l1s_fail(report, L1S_ERR_TOO_FEW, n, 0);
    size_t N = n, first = piece->first, count = piece->count;
    if (piece->closed) {
        if (!opt.closed || first != 0 || count != n)
            return l1s_fail(report, L1S_ERR_ARG, 0, 0);
    } else if (opt.closed) {
        if (n >= 2 && l1s_points_equal(points, points + (n - 1) * d, d))
            N = n - 1;
        if (first >= N || count > N + 1)
            return l1s_fail(report, L1S_ERR_ARG, 0, 0);
    } else if (first > n || count > n - first) {
        return l1s_fail(report, L1S_ERR_ARG, 0, 0);
    }
    const double *rows_p = points + first * d;
    double *gathered = NULL;
    if (!piece->closed && first + count > N) {
        /* Through the seam of a closed input: the rows in order. */
        if (count > SIZE_MAX / sizeof(double) / d)
            return l1s_fail(report, L1S_ERR_OVERFLOW, 0, 0);
        if (!(gathered = malloc(count * d * sizeof(double))))
            return l1s_fail(report, L1S_ERR_NOMEM, 0, 0);
        for (size_t k = 0; k < count; k++)
            memcpy(gathered + k * d, points + ((first + k) % N) * d, d * sizeof(double));
        rows_p = gathered;
    }
    opt.closed = piece->closed;
    l1s_report rep;
    st = l1s_fit_curve(count, d, rows_p, NULL, &opt, u_out, deriv, &rep);
    free(gathered);
    if (report) {
        *report = rep;
        if (st != L1S_OK && st != L1S_ERR_TOO_FEW)
            report->index = (first + rep.index) % (piece->closed ? n : N);
    }
    if (st == L1S_OK && u_out)
        for (size_t k = 0; k < rep.points; k++)
            u_out[k] = u0 + u_out[k];
    return st;
}
