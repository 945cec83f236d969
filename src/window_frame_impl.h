/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The batched local frame's body (window_batch_impl.h), for at most
 * FRAME_DIM coordinates: included once per array size, so that the arrays
 * of d = 2, 3 and 4 are exactly d wide (the compiler keeps them in
 * registers; arrays wider than the loops that use them stay in memory).
 * The includer defines FRAME_DIM, FRAME_STEP, FRAME_OUT and FRAME_LANES
 * (the names).
 */
#ifndef FRAME_DIM
#error                                                                                             \
    "define FRAME_DIM, FRAME_STEP, FRAME_OUT and FRAME_LANES before including window_frame_impl.h"
#endif

/* Step i of the Gram-Schmidt (vector i) for each group, given the slots
 * some lane may hold (filled); returns them after the step. *dense: every
 * lane of every group has taken every vector so far (so each holds i), and
 * still after this step. n0_in: the vectors' norms if known (step 0).
 * Inlined with a constant i, so that every array index is a constant. */
static inline __attribute__((always_inline)) size_t
FRAME_STEP(size_t i, size_t d, size_t filled, vd (*wv)[4][FRAME_DIM], vd (*e)[4][FRAME_DIM], vd *k,
           const vd *noise, const vd *n0_in, int *dense)
{
    enum { G = FRAME_G };
    const size_t kmax = d < 4 ? d : 4;
    vd n0[G], nr[G];
    wb_mask take[G];
    int any = 0;
    for (int g = 0; g < G; g++) {
        take[g] = lt(k[g], splat((double)kmax));
        any |= i < kmax || mask_any(take[g]); /* before step kmax every lane has room */
    }
    if (!any) { /* every lane full */
        *dense = 0;
        return filled;
    }
    any = 0;
    for (int g = 0; g < G; g++) {
        n0[g] = n0_in ? n0_in[g] : wb_sqrt(dot_sq(wv[g][i], d));
        take[g] = mand(take[g], lt(noise[g], n0[g]));
        any |= mask_any(take[g]);
    }
    if (!any) {
        *dense = 0;
        return filled;
    }
    for (int pass = 0; pass < 2; pass++)
        for (size_t j = 0; j < i && j < kmax; j++)
            if (j < filled)
                for (int g = 0; g < G; g++) {
                    vd *r = wv[g][i];
                    vd p = dot_lanes(r, e[g][j], d);
                    for (size_t c = 0; c < d; c++)
                        r[c] = r[c] - p * e[g][j][c];
                }
    any = 0;
    for (int g = 0; g < G; g++) {
        vd *r = wv[g][i];
        nr[g] = filled ? wb_sqrt(dot_sq(r, d)) : n0[g];
        take[g] = mand(take[g], mand(lt(1e-12 * n0[g], nr[g]), lt(noise[g], nr[g])));
        any |= mask_any(take[g]);
    }
    if (!any) {
        *dense = 0;
        return filled;
    }
    int all = 1;
    for (int g = 0; g < G; g++) {
        vd *r = wv[g][i];
        vd t[FRAME_DIM];
        for (size_t c = 0; c < d; c++)
            t[c] = r[c] / nr[g];
        if (*dense) { /* every lane holds i vectors: only slot i */
            for (size_t c = 0; c < d; c++)
                e[g][i][c] = sel(take[g], t[c], e[g][i][c]);
        } else if (filled == 0) { /* every lane is empty: slot 0 */
            for (size_t c = 0; c < d; c++)
                e[g][0][c] = sel(take[g], t[c], e[g][0][c]);
        } else {
            for (size_t f = 0; f <= i && f < kmax; f++)
                if (f <= filled) {
                    wb_mask into = mand(take[g], eq(k[g], splat((double)f)));
                    for (size_t c = 0; c < d; c++)
                        e[g][f][c] = sel(into, t[c], e[g][f][c]);
                }
        }
        k[g] = sel(take[g], k[g] + 1.0, k[g]);
        all &= !mask_any(mandn(take[g], eq(k[g], k[g]))); /* no lane left out */
    }
    *dense &= all;
    return filled < kmax ? filled + 1 : filled;
}

/* Frame vector f of one group of windows w.. (lanes of them): its
 * coordinates into E and the window's slopes along it into hs
 * (frame_slopes: z[j] = q[j] . e, z[2] = +0, h[j] = (z[j+1] - z[j]) /
 * du[j]); a slot no lane holds (f >= filled) gets slopes 0. */
static inline __attribute__((always_inline)) void FRAME_OUT(size_t d, vd (*q)[FRAME_DIM],
                                                            const vd *ef, const vd *duv, int held,
                                                            size_t f, double *E, double *hs,
                                                            size_t stride, size_t w, size_t lanes)
{
    vd h[4];
    if (held) {
        vd z[5];
        z[2] = splat(0.0);
        for (int j = 0; j < 5; j++)
            if (j != 2)
                z[j] = dot_lanes(q[j], ef, d);
        for (int j = 0; j < 4; j++)
            h[j] = (z[j + 1] - z[j]) / duv[j];
        for (size_t c = 0; c < d; c++)
            store_lanes(E + (f * d + c) * stride + w, ef[c], lanes);
    } else {
        for (int j = 0; j < 4; j++)
            h[j] = splat(0.0);
    }
    for (int j = 0; j < 4; j++)
        store_lanes(hs + (f * 4 + (size_t)j) * stride + w, h[j], lanes);
}

static inline __attribute__((always_inline)) void FRAME_LANES(size_t nw, size_t d, const double *X,
                                                              size_t ld, const double *du,
                                                              double *E, double *hs, size_t stride,
                                                              int *nb)
{
    enum { DMAX = FRAME_DIM, G = FRAME_G, CH = FRAME_CHUNK };
    enum { ROWS = (CH + 4 + 2 * WB_LANES - 1) / WB_LANES * WB_LANES };
    const size_t kmax = d < 4 ? d : 4;
    /* Per row: the largest |coordinate| and a sum that is +0 when the row is
     * finite, NaN otherwise. */
    double rmax[ROWS], rbad[ROWS];
    for (size_t c0 = 0; c0 < nw; c0 += CH) {
        size_t cnt = nw - c0 < CH ? nw - c0 : CH, rows = cnt + 4;
        for (size_t r0 = 0; r0 < rows; r0 += WB_LANES) {
            /* The last vector overlaps the one before rather than load part
             * of one (a short copy is a slow string move). */
            size_t r = rows - r0 < WB_LANES && rows >= WB_LANES ? rows - WB_LANES : r0;
            size_t lanes = rows - r < WB_LANES ? rows - r : WB_LANES;
            vd m = splat(0.0), bad = splat(0.0);
            for (size_t c = 0; c < d; c++) {
                vd x = load_lanes(X + c * ld + c0 + r, lanes, 0.0);
                m = max_lanes(vabs(x), m);
                bad = bad + (x - x);
            }
            memcpy(rmax + r, &m, sizeof m);
            memcpy(rbad + r, &bad, sizeof bad);
        }
        /* A short chunk's last group reads these in its unused lanes. */
        if (cnt < CH)
            for (size_t r = rows; r < ROWS; r++)
                rmax[r] = rbad[r] = 0.0;
        for (size_t w00 = 0; w00 < cnt; w00 += G * WB_LANES) {
            vd q[G][5][DMAX], wv[G][4][DMAX], e[G][4][DMAX];
            vd noise[G], k[G], vmax[G], n00[G];
            wb_mask ok[G];
            size_t lanes[G], w0[G];
            for (int g = 0; g < G; g++) {
                w0[g] = w00 + (size_t)g * WB_LANES; /* in the chunk */
                lanes[g] = w0[g] >= cnt ? 0 : cnt - w0[g] < WB_LANES ? cnt - w0[g] : WB_LANES;
            }
            for (int g = 0; g < G; g++) {
                vmax[g] = load(rmax + w0[g]);
                vd bad = load(rbad + w0[g]);
                for (size_t j = 1; j < 5; j++) {
                    vmax[g] = max_lanes(load(rmax + w0[g] + j), vmax[g]);
                    bad = bad + load(rbad + w0[g] + j);
                }
                noise[g] = 0x1p-42 * vmax[g];
                ok[g] = eq(bad, splat(0.0));
            }
            for (size_t c = 0; c < d; c++)
                for (int g = 0; g < G; g++) {
                    const double *x = X + c * ld + c0 + w0[g];
                    vd x0 = load_lanes(x, lanes[g], 0.0), x1 = load_lanes(x + 1, lanes[g], 0.0);
                    vd x2 = load_lanes(x + 2, lanes[g], 0.0), x3 = load_lanes(x + 3, lanes[g], 0.0);
                    vd x4 = load_lanes(x + 4, lanes[g], 0.0);
                    q[g][0][c] = x0 - x2;
                    q[g][1][c] = x1 - x2;
                    q[g][3][c] = x3 - x2;
                    q[g][4][c] = x4 - x2;
                    wv[g][0][c] = x3 - x1;
                    wv[g][1][c] = q[g][3][c] + q[g][1][c]; /* (v4 - v3) + (v2 - v3) */
                    wv[g][2][c] = x4 - x0;
                    wv[g][3][c] = q[g][4][c] + q[g][0][c];
                }
            /* The scalar code rescales when 0 < wmax outside [2^-500, 2^500]
             * (wmax: the largest |coordinate| of the four vectors). Since
             * |w| <= 4 vmax and the largest |coordinate| of w1 is at least
             * |w1| / sqrt(8) > |w1| / 4, a lane with vmax <= 2^498 and
             * |w1| >= 2^-498 is plain; only a group with other lanes takes
             * wmax itself. */
            for (int g = 0; g < G; g++) {
                n00[g] = wb_sqrt(dot_sq(wv[g][0], d));
                wb_mask plain = mand(le(vmax[g], splat(0x1p+498)), le(splat(0x1p-498), n00[g]));
                if (mask_any(mandn(plain, eq(n00[g], n00[g])))) {
                    vd big = splat(0.0);
                    for (int i = 0; i < 4; i++)
                        for (size_t c = 0; c < d; c++)
                            big = max_lanes(vabs(wv[g][i][c]), big);
                    plain = mor(eq(big, splat(0.0)),
                                mand(le(big, splat(0x1p+500)), le(splat(0x1p-500), big)));
                }
                ok[g] = mand(ok[g], plain);
                k[g] = splat(0.0);
                for (size_t f = 0; f < 4; f++)
                    for (size_t c = 0; c < DMAX; c++)
                        e[g][f][c] = splat(0.0);
            }
            /* Slots some lane of the groups may hold: each step that some
             * lane takes fills at most one more. */
            size_t filled = 0;
            int dense = 1;
            filled = FRAME_STEP(0, d, filled, wv, e, k, noise, n00, &dense);
            filled = FRAME_STEP(1, d, filled, wv, e, k, noise, NULL, &dense);
            filled = FRAME_STEP(2, d, filled, wv, e, k, noise, NULL, &dense);
            filled = FRAME_STEP(3, d, filled, wv, e, k, noise, NULL, &dense);
            int full = 1;
            for (int g = 0; g < G; g++)
                full &= lanes[g] == WB_LANES;
            if (full) {
                /* Every group full (the usual case): the same arithmetic,
                 * straight-line over the groups. */
#pragma GCC unroll 4
                for (size_t f = 0; f < kmax; f++)
#pragma GCC unroll 8
                    for (int g = 0; g < G; g++) {
                        size_t w = c0 + w0[g];
                        const vd duv[4] = {load(du + w), load(du + w + 1), load(du + w + 2),
                                           load(du + w + 3)};
                        FRAME_OUT(d, q[g], e[g][f], duv, f < filled, f, E, hs, stride, w, WB_LANES);
                    }
#pragma GCC unroll 8
                for (int g = 0; g < G; g++) {
                    vd nbv = sel(ok[g], k[g], splat(-1.0));
                    for (size_t l = 0; l < WB_LANES; l++)
                        nb[c0 + w0[g] + l] = (int)nbv[l];
                }
                continue;
            }
            for (int g = 0; g < G; g++) {
                if (!lanes[g])
                    continue;
                size_t w = c0 + w0[g];
                vd duv[4];
                for (int j = 0; j < 4; j++)
                    duv[j] = load_lanes(du + w + (size_t)j, lanes[g], 1.0);
                for (size_t f = 0; f < kmax; f++)
                    FRAME_OUT(d, q[g], e[g][f], duv, f < filled, f, E, hs, stride, w, lanes[g]);
                vd nbv = sel(ok[g], k[g], splat(-1.0));
                for (size_t l = 0; l < lanes[g]; l++)
                    nb[w + l] = (int)nbv[l];
            }
        }
    }
}
