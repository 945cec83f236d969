/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The library's entry points on small data, for the allocation-failure
 * loop of test_fault_alloc: `fault_lib fit|curve|stream|pieces ENGINE` exits 0 on
 * success, 10 when the library returned L1S_ERR_NOMEM (or L1S_ERR_THREAD:
 * a thread could not be made, which a failed allocation in pthread_create
 * gives), 3 for any other status; everything is freed on every path, so
 * that LeakSanitizer sees a leak the library makes.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "l1spline/l1spline.h"

enum { N = 300, D = 3 };

static int verdict(l1s_status st)
{
    if (st == L1S_OK)
        return 0;
    if (st == L1S_ERR_NOMEM || st == L1S_ERR_THREAD)
        return 10;
    fprintf(stderr, "fault_lib: unexpected status: %s\n", l1s_status_message(st));
    return 3;
}

static int ignore(void *user, size_t index, double u, const double *derivs)
{
    (void)user, (void)index, (void)u, (void)derivs;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3)
        return 4;
    static double p[N * D], x[N], y[N], deriv[2 * N * D], u[N];
    for (int i = 0; i < N; i++) {
        double t = 0.05 * i;
        x[i] = t;
        y[i] = sin(t) + (i % 17 == 0 ? 1 : 0);
        p[i * D] = cos(t);
        p[i * D + 1] = sin(t);
        p[i * D + 2] = floor(t);
    }
    l1s_options o;
    l1s_options_init(&o);
    o.order = 2;
    o.threads = 2;
    o.engine = strcmp(argv[2], "pipeline") == 0 ? L1S_ENGINE_PIPELINE
               : strcmp(argv[2], "batch") == 0  ? L1S_ENGINE_BATCH
                                                : L1S_ENGINE_SERIAL;
    l1s_status st;
    if (strcmp(argv[1], "fit") == 0) {
        st = l1s_fit_functional(N, 1, x, y, &o, deriv, NULL);
        if (st == L1S_OK)
            st = l1s_fit_curve(N, D, p, NULL, &o, u, deriv, NULL);
    } else if (strcmp(argv[1], "curve") == 0) {
        l1s_curve *c = NULL;
        st = l1s_curve_fit(&c, N, D, p, NULL, &o, NULL);
        double t[16], len;
        if (st == L1S_OK)
            st = l1s_curve_sample(c, 16, L1S_BY_ARCLENGTH, t);
        if (st == L1S_OK)
            st = l1s_curve_length(c, l1s_curve_start(c), l1s_curve_end(c), &len);
        l1s_curve_free(c);
    } else if (strcmp(argv[1], "stream") == 0) {
        l1s_stream *s = NULL;
        st = l1s_stream_create(&s, D, &o, ignore, NULL);
        for (int i = 0; i < N && st == L1S_OK; i += 50)
            st = l1s_stream_push(s, 50, p + i * D);
        if (st == L1S_OK)
            st = l1s_stream_finish(s);
        l1s_stream_free(s);
    } else if (strcmp(argv[1], "pieces") == 0) {
        /* Cut at the steps of z (corners), closed: the seam's piece is
         * gathered; then a stream with a NaN row cut at corners and gaps. */
        static l1s_piece pc[N];
        size_t count = 0;
        o.corner_angle = 0.5;
        o.closed = 1;
        st = l1s_split_pieces(N, D, p, &o, N, pc, &count, NULL, NULL);
        double u0 = 0;
        for (size_t k = 0; k < count && st == L1S_OK; k++) {
            st = l1s_fit_piece(N, D, p, &pc[k], pc[k].corner ? u0 : 0, &o, u, deriv, NULL);
            u0 = u[pc[k].count - 1];
        }
        o.closed = 0;
        o.gaps = L1S_GAPS_NAN;
        p[100 * D + 1] = NAN;
        l1s_stream *s = NULL;
        if (st == L1S_OK)
            st = l1s_stream_create(&s, D, &o, ignore, NULL);
        for (int i = 0; i < N && st == L1S_OK; i += 50)
            st = l1s_stream_push(s, 50, p + i * D);
        if (st == L1S_OK)
            st = l1s_stream_finish(s);
        l1s_stream_free(s);
    } else {
        return 4;
    }
    return verdict(st);
}
