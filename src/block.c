/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The block fit: D^1..D^K of a contiguous block of a sequence from the block
 * and its halos alone (docs/method.md section 5). The halo rows and the
 * block are run as one open sequence by the ordinary engines; a row computed
 * next to a cut uses a window that the whole sequence would not use, but
 * rows at distance 2j or more from a cut only read, at order j, rows at
 * distance 2(j-1) or more at order j-1. So with 2K halo points the block's
 * own rows are the whole fit's, bit for bit, since every window reads only
 * its own values and steps (l1s_seq.du). Next to a true end the end window
 * of the first (last) two points reaches 2K + 2 rows inward, hence the
 * extra halo rule of the header.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "fit.h"
#include "kernel.h"
#include "options.h"
#include "report.h"

void l1s_steps(size_t n, size_t d, const double *points, l1s_param param, double *du)
{
    if (!points || !du)
        return;
    for (size_t i = 0; i + 1 < n; i++)
        du[i] = l1s_param_step(points + i * d, points + (i + 1) * d, d, (int)param);
}

/* Halo a side needs: 2K at a cut, more when the opposite side is a true end
 * that leaves fewer than three rows between it and this side's cut. */
static size_t halo_needed(int order, int opposite_is_end, size_t rows_to_opposite)
{
    size_t need = 2 * (size_t)order;
    if (opposite_is_end && rows_to_opposite < 3)
        need += 3 - rows_to_opposite;
    return need;
}

static l1s_status check_layout(size_t left, size_t n, size_t right, unsigned flags,
                               const l1s_options *o, l1s_report *r)
{
    int first = (flags & L1S_BLOCK_FIRST) != 0, last = (flags & L1S_BLOCK_LAST) != 0;
    if ((flags & ~(L1S_BLOCK_FIRST | L1S_BLOCK_LAST)) || (o->closed && flags))
        return l1s_fail(r, L1S_ERR_ARG, 0, 0);
    if (!first && left < halo_needed(o->order, last, n + right))
        return l1s_fail(r, L1S_ERR_ARG, 0, 0);
    if (!last && right < halo_needed(o->order, first, left + n))
        return l1s_fail(r, L1S_ERR_ARG, 0, 0);
    if (first && last && left + n + right < 2)
        return l1s_fail(r, L1S_ERR_TOO_FEW, left + n + right, 0);
    return L1S_OK;
}

/* The steps of the array: the caller's (checked), or chords. */
static l1s_status block_steps(size_t rows, size_t d, const double *v, const double *du_in,
                              l1s_param param, double *du, l1s_report *r)
{
    for (size_t i = 0; i + 1 < rows; i++) {
        double s;
        if (du_in) {
            s = du_in[i];
        } else {
            if (l1s_points_equal(v + i * d, v + (i + 1) * d, d))
                return l1s_fail(r, L1S_ERR_DUPLICATE, i + 1, 0);
            s = l1s_param_step(v + i * d, v + (i + 1) * d, d, (int)param);
        }
        if (!isfinite(s))
            return l1s_fail(r, L1S_ERR_NOT_FINITE, i + 1, 0);
        if (!(s > 0))
            return l1s_fail(r, L1S_ERR_NOT_INCREASING, i + 1, 0);
        du[i] = s;
    }
    return L1S_OK;
}

/* One order over every row of the array, with the engine the options ask. */
static l1s_status one_order(const l1s_seq *s, const l1s_options *o, const double *in, double *out)
{
    if (o->engine == L1S_ENGINE_SERIAL)
        return l1s_engine_serial(s, 1, in, out);
    int threads = o->threads > 0 ? o->threads : l1s_default_threads();
    size_t chunk = o->chunk > 0 ? o->chunk : L1S_DEFAULT_CHUNK;
    return o->engine == L1S_ENGINE_PIPELINE
               ? l1s_engine_pipeline(s, 1, in, out, threads, chunk, o->pin)
               : l1s_engine_batch(s, 1, in, out, threads, chunk);
}

static l1s_status block_fit(int functional, size_t left, size_t n, size_t right, size_t d,
                            const double *v, const double *du_in, unsigned flags,
                            const l1s_options *options, double *deriv, l1s_report *r)
{
    l1s_report_init(r);
    l1s_options o;
    l1s_status st = l1s_options_read(options, &o);
    if (!v || !deriv || (functional && !du_in))
        return l1s_fail(r, L1S_ERR_NULL, 0, 0);
    if (d == 0)
        return l1s_fail(r, L1S_ERR_DIM, 0, 0);
    if (st != L1S_OK)
        return l1s_fail(r, st, 0, 0);
    if ((st = check_layout(left, n, right, flags, &o, r)) != L1S_OK)
        return st;
    size_t rows = left + n + right, k = (size_t)o.order;
    if (rows < left || d > SIZE_MAX / rows || rows * d > SIZE_MAX / (k + 2) / sizeof(double))
        return l1s_fail(r, L1S_ERR_OVERFLOW, 0, 0);
    for (size_t i = 0; i < rows; i++)
        for (size_t c = 0; c < d; c++)
            if (!isfinite(v[i * d + c]))
                return l1s_fail(r, L1S_ERR_NOT_FINITE, i, c);
    if (n == 0)
        return L1S_OK;
    double *du = malloc(rows * sizeof(double));
    double *buf = malloc((k > 1 ? 2 : 1) * rows * d * sizeof(double));
    if (!du || !buf) {
        st = l1s_fail(r, L1S_ERR_NOMEM, 0, 0);
        goto done;
    }
    if ((st = block_steps(rows, d, v, du_in, o.param, du, r)) != L1S_OK)
        goto done;
    l1s_seq s = {rows, d, du, 0, functional ? L1S_FRAME_AXES : o.frame, NULL};
    const double *in = v;
    size_t own = n * d;
    for (size_t j = 1; j <= k && st == L1S_OK; j++) {
        double *out = buf + (j % 2 == 1 ? 0 : rows * d);
        if ((st = one_order(&s, &o, in, out)) != L1S_OK)
            break;
        memcpy(deriv + (j - 1) * own, out + left * d, own * sizeof(double));
        in = out;
    }
    /* As the whole fit: the first non-finite derivative, order by order. */
    for (size_t q = 0; st == L1S_OK && q < k * own; q++)
        if (!isfinite(deriv[q]))
            st = l1s_fail(r, L1S_ERR_NOT_FINITE, left + (q % own) / d, q % d);
    if (st == L1S_OK && r)
        r->points = n;
done:
    free(du);
    free(buf);
    return st;
}

l1s_status l1s_fit_block_curve(size_t left, size_t n, size_t right, size_t d, const double *points,
                               const double *du, unsigned flags, const l1s_options *options,
                               double *deriv, l1s_report *report)
{
    return block_fit(0, left, n, right, d, points, du, flags, options, deriv, report);
}

l1s_status l1s_fit_block_functional(size_t left, size_t n, size_t right, size_t m, const double *du,
                                    const double *y, unsigned flags, const l1s_options *options,
                                    double *deriv, l1s_report *report)
{
    return block_fit(1, left, n, right, m, y, du, flags, options, deriv, report);
}
