/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Streams: open parametric points pushed in batches of any size, finished
 * points delivered in order. The stages run inline, on the thread that
 * pushes or finishes (no worker pool: the callback contract is "from the
 * pushing thread, never concurrently", and a point's whole cascade of orders
 * is a few windows, best done while its rows are in L1).
 *
 * Every order j keeps a ring of the last R rows of D^j (R >= 2K + 8, a power
 * of two), so memory is O(K^2 d) whatever the stream's length. Row i of D^j
 * is computed as soon as rows up to max(i + 2, 4) of D^{j-1} are final, with
 * exactly the kernel calls l1s_order_step makes on the whole array (interior
 * windows, the first and last windows' ends, l1s_kernel_short below 5
 * points), the windows read the chords of l1s_chord as their steps and the
 * parameters are their running sum, as the batch path does: a stream gives
 * the bits of l1s_fit_curve on the same points.
 * Hence D^K row i (i >= 2) is final once 2K more points have arrived; rows
 * 0 and 1 are delivered together with row 2.
 *
 * Pieces (options->corner_angle, ->gaps): the knots above are those of the
 * current piece. A NaN row or a distance gap ends the piece (its last rows
 * computed as at the end of a stream) and the next point starts a new one;
 * a corner, seen when the point after it arrives, ends the piece at the
 * corner, which becomes the first knot of the next piece. The tests are
 * pieces.c's, in the order its walk makes them, so the pieces are those of
 * l1s_split_pieces; the parameters are the piece's own running sum plus
 * the offset u0 of l1s_fit_piece.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fit.h"
#include "kernel.h"
#include "options.h"
#include "pieces.h"

struct l1s_stream {
    size_t d;
    int order;
    l1s_frame frame;
    int param; /* l1s_param */
    int drop_duplicates;
    l1s_point_fn callback;
    void *user;
    size_t mask;     /* R - 1 */
    double *u;       /* R parameters */
    double *du;      /* R steps: du of knot i is the chord to knot i + 1 */
    size_t *source;  /* R input indices (differ from knot indices when dropping) */
    double *rings;   /* (K + 1) rings of R x d: D^j row i at ring(j) + (i & mask) * d */
    double *row;     /* (K + 1) x d: the point handed to the callback */
    double *scratch; /* d: unused outputs of end windows */
    double *work;    /* L1S_KERNEL_WORK(d) */
    size_t pushed;   /* input points seen */
    size_t done[L1S_MAX_ORDER + 1]; /* rows of D^j final; done[0]: knots */
    size_t delivered;
    int finished;
    int in_callback;
    l1s_status status;
    size_t error_index;
    /* pieces */
    int cuts;         /* corners or gaps are on */
    int nan_gaps;     /* NaN rows are gaps */
    double gap;       /* distance gaps: > 0, else 0 */
    double angle;     /* corners: > 0, else 0 */
    double u0;        /* parameter offset of the current piece */
    size_t piece;     /* pieces finished so far: the current piece's number */
    size_t calls;     /* callbacks so far: the next one's index */
    size_t cur_piece; /* of the point being delivered (SIZE_MAX: no piece) */
    size_t cur_row;   /* its input row */
};

static double *ring_row(const l1s_stream *s, int j, size_t i)
{
    return s->rings + ((size_t)j * (s->mask + 1) + (i & s->mask)) * s->d;
}

static l1s_status fail(l1s_stream *s, l1s_status st, size_t index)
{
    s->status = st;
    s->error_index = index;
    return st;
}

L1S_API l1s_status l1s_stream_create(l1s_stream **out, size_t d, const l1s_options *options,
                                     l1s_point_fn callback, void *user)
{
    if (!out)
        return L1S_ERR_NULL;
    *out = NULL;
    if (!callback)
        return L1S_ERR_NULL;
    if (d == 0)
        return L1S_ERR_DIM;
    /* The options as l1s_fit_curve reads them (older, shorter structs too). */
    l1s_options opt;
    l1s_status st = l1s_options_read(options, &opt);
    if (st != L1S_OK)
        return st;
    if (opt.closed)
        return L1S_ERR_ARG;
    size_t rows = 16;
    while (rows < 2 * (size_t)opt.order + 8)
        rows *= 2;
    size_t k1 = (size_t)opt.order + 1;
    if (d > SIZE_MAX / sizeof(double) / (rows * k1 + k1 + 16))
        return L1S_ERR_OVERFLOW;
    size_t wsize = L1S_KERNEL_WORK(d);
    l1s_stream *s = calloc(1, sizeof *s);
    if (!s)
        return L1S_ERR_NOMEM;
    s->d = d;
    s->order = opt.order;
    s->frame = opt.frame;
    s->param = opt.param;
    s->drop_duplicates = opt.drop_duplicates != 0;
    s->nan_gaps = opt.gaps != L1S_GAPS_NONE;
    s->gap = opt.gaps == L1S_GAPS_DISTANCE ? opt.gap_distance : 0;
    s->angle = opt.corner_angle;
    s->cuts = s->nan_gaps || s->angle > 0;
    s->callback = callback;
    s->user = user;
    s->mask = rows - 1;
    s->u = malloc(rows * sizeof(double));
    s->du = malloc(rows * sizeof(double));
    s->source = malloc(rows * sizeof(size_t));
    s->rings = malloc((rows * k1 * d + k1 * d + d + wsize) * sizeof(double));
    if (!s->u || !s->du || !s->source || !s->rings) {
        l1s_stream_free(s);
        return L1S_ERR_NOMEM;
    }
    s->row = s->rings + rows * k1 * d;
    s->scratch = s->row + k1 * d;
    s->work = s->scratch + d;
    s->status = L1S_OK;
    *out = s;
    return L1S_OK;
}

L1S_API void l1s_stream_free(l1s_stream *stream)
{
    if (!stream)
        return;
    free(stream->u);
    free(stream->du);
    free(stream->source);
    free(stream->rings);
    free(stream);
}

L1S_API size_t l1s_stream_error_index(const l1s_stream *stream)
{
    if (!stream)
        return 0;
    return stream->status != L1S_OK ? stream->error_index : stream->pushed;
}

/* The window of D^{j-1} rows first..first+4. */
static void window(const l1s_stream *s, int j, size_t first, double du4[4], const double *v5[5])
{
    for (size_t k = 0; k < 5; k++) {
        if (k < 4)
            du4[k] = s->du[(first + k) & s->mask];
        v5[k] = ring_row(s, j - 1, first + k);
    }
}

/* Row i of D^j of a sequence of at least 5 knots, n of them known (the end
 * window is used only when the sequence is complete): the kernel calls of
 * l1s_order_step. */
static void compute_row(l1s_stream *s, int j, size_t i, size_t n)
{
    double du4[4];
    const double *v5[5];
    int slot;
    window(s, j, l1s_window_of(i, n, &slot), du4, v5);
    if (slot < 0) {
        l1s_kernel_window(s->d, s->frame, du4, v5, ring_row(s, j, i), NULL, s->work);
        return;
    }
    double *ends[4] = {NULL, NULL, NULL, NULL};
    ends[slot] = ring_row(s, j, i);
    l1s_kernel_window(s->d, s->frame, du4, v5, s->scratch, ends, s->work);
}

/* A whole sequence of 2..4 knots: one short window per order. */
static void compute_short(l1s_stream *s, int j, size_t n)
{
    double du[3];
    const double *v[4];
    double *o[4];
    for (size_t k = 0; k < n; k++) {
        if (k + 1 < n)
            du[k] = s->du[k & s->mask];
        v[k] = ring_row(s, j - 1, k);
        o[k] = ring_row(s, j, k);
    }
    l1s_kernel_short(n, s->d, s->frame, du, v, o, s->work);
}

/* Computes every row that became final, order by order, then hands the
 * points final at every order to the callback. complete: no more points. */
static l1s_status advance(l1s_stream *s, int complete)
{
    size_t n = s->done[0];
    for (int j = 1; j <= s->order; j++) {
        size_t have = s->done[j - 1]; /* final rows of D^{j-1} */
        size_t i = s->done[j];
        if (complete && n < 5) {
            compute_short(s, j, n);
            i = n;
        } else if (complete) {
            for (; i < n; i++)
                compute_row(s, j, i, n);
        } else if (have >= 5) {
            for (; i + 2 < have; i++)
                compute_row(s, j, i, SIZE_MAX);
        }
        s->done[j] = i;
    }
    size_t k1 = (size_t)s->order + 1, d = s->d;
    for (; s->delivered < s->done[s->order]; s->delivered++) {
        size_t i = s->delivered;
        for (size_t j = 0; j < k1; j++)
            memcpy(s->row + j * d, ring_row(s, (int)j, i), d * sizeof(double));
        /* Finite points can still give slopes beyond the double range; the
         * window then yields NaN (as in l1s_fit_curve's final check). */
        for (size_t c = 0; c < k1 * d; c++)
            if (!isfinite(s->row[c]))
                return fail(s, L1S_ERR_NOT_FINITE, s->source[i & s->mask]);
        s->in_callback = 1;
        s->cur_piece = s->piece;
        s->cur_row = s->source[i & s->mask];
        int stop = s->callback(s->user, s->calls++, s->u0 + s->u[i & s->mask], s->row);
        s->in_callback = 0;
        if (stop)
            return fail(s, L1S_ERR_CALLBACK, s->source[i & s->mask]);
    }
    return L1S_OK;
}

/* Hands input row `row` to the callback as a row of no piece. */
static l1s_status skip_row(l1s_stream *s, size_t row)
{
    s->in_callback = 1;
    s->cur_piece = SIZE_MAX;
    s->cur_row = row;
    int stop = s->callback(s->user, s->calls++, NAN, NULL);
    s->in_callback = 0;
    return stop ? fail(s, L1S_ERR_CALLBACK, row) : L1S_OK;
}

/* Ends the current piece: its last rows, or its one point as a row of no
 * piece. The next piece starts empty. */
static l1s_status end_piece(l1s_stream *s)
{
    size_t m = s->done[0];
    l1s_status st = L1S_OK;
    if (m >= 2) {
        st = advance(s, 1);
        s->piece++;
    } else if (m == 1) {
        st = skip_row(s, s->source[0]);
    }
    memset(s->done, 0, sizeof s->done);
    s->delivered = 0;
    s->u0 = 0;
    return st;
}

/* Ends the current piece at its last knot, a corner, which becomes the
 * first knot of the next piece (u0: the corner's parameter). */
static l1s_status corner_cut(l1s_stream *s)
{
    size_t m = s->done[0], d = s->d;
    l1s_status st = advance(s, 1);
    if (st != L1S_OK)
        return st;
    s->piece++;
    double u = s->u0 + s->u[(m - 1) & s->mask];
    size_t src = s->source[(m - 1) & s->mask];
    if (((m - 1) & s->mask) != 0)
        memcpy(ring_row(s, 0, 0), ring_row(s, 0, m - 1), d * sizeof(double));
    memset(s->done, 0, sizeof s->done);
    s->done[0] = 1;
    s->delivered = 0;
    s->u0 = u;
    s->u[0] = 0;
    s->source[0] = src;
    return L1S_OK;
}

/* Checks and stores one input point as knot done[0], or drops it. */
static l1s_status accept(l1s_stream *s, const double *p)
{
    size_t d = s->d, m = s->done[0], index = s->pushed;
    for (size_t c = 0; c < d; c++)
        if (!isfinite(p[c]) && !(s->nan_gaps && isnan(p[c])))
            return fail(s, L1S_ERR_NOT_FINITE, index);
    l1s_status st;
    if (s->nan_gaps && l1s_row_has_nan(p, d)) {
        s->pushed++;
        if ((st = end_piece(s)) != L1S_OK)
            return st;
        return skip_row(s, index);
    }
    double u = 0;
    if (m > 0) {
        const double *prev = ring_row(s, 0, m - 1);
        if (l1s_points_equal(prev, p, d)) {
            if (!s->drop_duplicates)
                return fail(s, L1S_ERR_DUPLICATE, index);
            s->pushed++;
            return L1S_OK;
        }
        if (s->cuts && s->gap > 0 && l1s_chord(prev, p, d) > s->gap) {
            if ((st = end_piece(s)) != L1S_OK)
                return st;
            return accept(s, p); /* the first knot of the next piece */
        }
        if (s->angle > 0 && m >= 2 && l1s_is_corner(ring_row(s, 0, m - 2), prev, p, d, s->angle)) {
            if ((st = corner_cut(s)) != L1S_OK)
                return st;
            return accept(s, p); /* the corner's successor, in the new piece */
        }
        double up = s->u[(m - 1) & s->mask], chord = l1s_param_step(prev, p, d, s->param);
        u = up + chord;
        /* A chord that overflows, or one too short to move u. */
        if (!isfinite(u))
            return fail(s, L1S_ERR_NOT_FINITE, index);
        if (!(u > up))
            return fail(s, L1S_ERR_NOT_INCREASING, index);
        s->du[(m - 1) & s->mask] = chord;
    }
    memcpy(ring_row(s, 0, m), p, d * sizeof(double));
    s->u[m & s->mask] = u;
    s->source[m & s->mask] = index;
    s->done[0] = m + 1;
    s->pushed++;
    return L1S_OK;
}

static l1s_status usable(const l1s_stream *s)
{
    if (s->status != L1S_OK)
        return s->status;
    if (s->finished || s->in_callback)
        return L1S_ERR_STATE;
    return L1S_OK;
}

L1S_API l1s_status l1s_stream_push(l1s_stream *stream, size_t count, const double *points)
{
    if (!stream)
        return L1S_ERR_NULL;
    l1s_status st = usable(stream);
    if (st != L1S_OK)
        return st;
    if (count > 0 && !points)
        return L1S_ERR_NULL;
    for (size_t k = 0; k < count; k++) {
        size_t m = stream->done[0], piece = stream->piece;
        if ((st = accept(stream, points + k * stream->d)) != L1S_OK)
            return st;
        if ((stream->done[0] != m || stream->piece != piece) && (st = advance(stream, 0)) != L1S_OK)
            return st;
    }
    return L1S_OK;
}

L1S_API l1s_status l1s_stream_finish(l1s_stream *stream)
{
    if (!stream)
        return L1S_ERR_NULL;
    l1s_status st = usable(stream);
    if (st != L1S_OK)
        return st;
    if (stream->cuts) {
        stream->finished = 1;
        if ((st = end_piece(stream)) != L1S_OK)
            return st;
        return stream->piece ? L1S_OK : fail(stream, L1S_ERR_TOO_FEW, stream->pushed);
    }
    if (stream->done[0] < 2)
        return fail(stream, L1S_ERR_TOO_FEW, stream->pushed);
    stream->finished = 1;
    return advance(stream, 1);
}

L1S_API l1s_status l1s_stream_current(const l1s_stream *stream, size_t *piece, size_t *row)
{
    if (!stream)
        return L1S_ERR_NULL;
    if (!stream->in_callback)
        return L1S_ERR_STATE;
    if (piece)
        *piece = stream->cur_piece;
    if (row)
        *row = stream->cur_row;
    return L1S_OK;
}
