/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The distributed fit: validation in the whole fit's order with collective
 * errors, duplicates across rank boundaries, the chain of chordal
 * parameters, the halo exchange and the block fit (docs/method.md section
 * 5). Every collective below is reached by every rank in the same order:
 * a local failure is carried to the next agreement, never returned early,
 * so no rank waits for one that has given up.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "l1spline/l1spline_mpi.h"

/* The benchmark (bench/mpi/) compiles this file with L1S_MPI_PROFILE to
 * time the halo exchange, the chain and the block fit apart. */
#ifdef L1S_MPI_PROFILE
double l1s_mpi_profile[4]; /* seconds: halo exchange, chain wait, block fit, chain sums */
#define PROFILED(slot, stmt)                                                                       \
    do {                                                                                           \
        double t0_ = MPI_Wtime();                                                                  \
        stmt;                                                                                      \
        l1s_mpi_profile[slot] += MPI_Wtime() - t0_;                                                \
    } while (0)
#else
#define PROFILED(slot, stmt) stmt
#endif

#define TAG_ROWS 0x4c31  /* halo and boundary rows */
#define TAG_CHAIN 0x4c32 /* the running chordal parameter */

/* Validation phases, in the order the whole fit checks (l1s_fit_curve). */
enum phase {
    PH_ARGS = 0,  /* pointers, dimension, options, agreement of the ranks */
    PH_FINITE,    /* a value not finite */
    PH_PARAMS,    /* caller parameters: not finite, not increasing */
    PH_DUPS,      /* equal consecutive points (chordal) */
    PH_CHAIN,     /* the chordal sum: a step lost or overflowing */
    PH_CLOSE,     /* the closing chord or repeat */
    PH_FIT,       /* the block fit (sub: the order of a bad derivative) */
    PH_NONE = 255 /* no failure */
};

/* A rank's first failure: compared by (phase, sub, index, column). */
typedef struct fault {
    uint64_t status, phase, sub, index, column;
} fault;

#define FAULT_WORDS 5

static fault no_fault(void)
{
    return (fault){L1S_OK, PH_NONE, 0, 0, 0};
}

static void set_fault(fault *f, l1s_status st, int phase, uint64_t sub, uint64_t index,
                      uint64_t column)
{
    fault g = {(uint64_t)st, (uint64_t)phase, sub, index, column};
    if (f->status == L1S_OK || g.phase < f->phase ||
        (g.phase == f->phase &&
         (g.sub < f->sub || (g.sub == f->sub && (g.index < f->index ||
                                                 (g.index == f->index && g.column < f->column))))))
        *f = g;
}

/* The ranks' shared view of one call. */
typedef struct ctx {
    MPI_Comm comm;
    int rank, size;
    size_t d;          /* values per point */
    int functional;    /* x and y */
    const double *par; /* caller parameters / abscissae of the local rows, or NULL */
    l1s_options o;
    uint64_t *off;  /* size + 1 offsets of the input slices */
    uint64_t *koff; /* size + 1 offsets after dropping duplicates */
    uint64_t *wide; /* size * (FAULT_WORDS + 1) words gathered */
} ctx;

/* Every rank's fault (and one more word, e.g. a count) to every rank; the
 * winner is the first in the whole fit's order. Returns its status and
 * fills the report. */
static l1s_status agree(ctx *c, fault f, uint64_t extra, uint64_t *extras, l1s_report *r)
{
    uint64_t mine[FAULT_WORDS + 1] = {f.status, f.phase, f.sub, f.index, f.column, extra};
    MPI_Allgather(mine, FAULT_WORDS + 1, MPI_UINT64_T, c->wide, FAULT_WORDS + 1, MPI_UINT64_T,
                  c->comm);
    fault best = no_fault();
    for (int s = 0; s < c->size; s++) {
        const uint64_t *w = c->wide + (size_t)s * (FAULT_WORDS + 1);
        if (w[0] != L1S_OK)
            set_fault(&best, (l1s_status)w[0], (int)w[1], w[2], w[3], w[4]);
        if (extras)
            extras[s] = w[FAULT_WORDS];
    }
    if (best.status != L1S_OK && r) {
        r->index = (size_t)best.index;
        r->column = (size_t)best.column;
    }
    return (l1s_status)best.status;
}

/* Rows [lo, lo + len) of a sequence of rows distributed by off (modulo mod
 * when mod > 0: the indices of a closed sequence wrap). */
typedef struct span {
    uint64_t lo, len;
} span;

/* Owner of row k: the last rank s with off[s] <= k (empty ranks own none). */
static int owner_of(const ctx *c, const uint64_t *off, uint64_t k)
{
    int lo = 0, hi = c->size - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (off[mid] <= k)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* Calls fn for every maximal run of one span that one rank owns: rows
 * [k, k + len) of owner `o`, landing at row `at` of the span. */
typedef void (*run_fn)(void *user, int o, uint64_t k, uint64_t len, uint64_t at);

static void each_run(const ctx *c, const uint64_t *off, uint64_t mod, span sp, run_fn fn,
                     void *user)
{
    uint64_t at = 0;
    while (at < sp.len) {
        uint64_t k = mod ? (sp.lo + at) % mod : sp.lo + at;
        int o = owner_of(c, off, k);
        uint64_t end = off[o + 1];
        if (mod && end > mod)
            end = mod;
        uint64_t len = end - k < sp.len - at ? end - k : sp.len - at;
        fn(user, o, k, len, at);
        at += len;
    }
}

/* The rows exchanged: d values, then the parameter when there is one. */
typedef struct rows_src {
    const double *v;   /* local rows, d wide */
    const double *par; /* local parameters, or NULL */
    size_t d;
    uint64_t first; /* global index of the local row 0 */
} rows_src;

static size_t row_width(const rows_src *s)
{
    return s->d + (s->par != NULL);
}

static void pack_rows(const rows_src *s, uint64_t k, uint64_t len, double *out)
{
    size_t w = row_width(s);
    for (uint64_t t = 0; t < len; t++) {
        size_t i = (size_t)(k + t - s->first);
        memcpy(out + t * w, s->v + i * s->d, s->d * sizeof(double));
        if (s->par)
            out[t * w + s->d] = s->par[i];
    }
}

/* One exchange: every rank's spans (spans[2 s], spans[2 s + 1]) are known
 * to every rank, so each sender knows what to send without being asked.
 * Messages between two ranks are posted in the same order on both sides
 * (MPI's non-overtaking rule matches them). recv: this rank's two spans'
 * rows, concatenated. Planned (counted and allocated) before the agreement
 * that precedes it, so that an allocation failure is agreed on before any
 * message is posted. */
typedef struct xchg {
    const ctx *c;
    const uint64_t *off;
    uint64_t mod;
    const span *spans;
    const rows_src *src;
    double *recv, *send;
    MPI_Request *req;
    int owned;   /* recv, send and req are malloc'ed here */
    size_t used; /* doubles of send in use */
    int nreq, counting;
    size_t nsend, nrecv; /* doubles (counting pass) */
    int nmsg;            /* messages (counting pass) */
    uint64_t span_base;  /* row of the current span in recv */
    int peer;            /* the receiving rank of the sends being posted */
} xchg;

static void recv_run(void *user, int o, uint64_t k, uint64_t len, uint64_t at)
{
    xchg *x = user;
    size_t w = row_width(x->src);
    if (x->counting) {
        x->nmsg += o != x->c->rank;
        x->nrecv += len * w;
        return;
    }
    double *dst = x->recv + (x->span_base + at) * w;
    if (o == x->c->rank)
        pack_rows(x->src, k, len, dst);
    else
        MPI_Irecv(dst, (int)(len * w), MPI_DOUBLE, o, TAG_ROWS, x->c->comm, &x->req[x->nreq++]);
}

static void send_run(void *user, int o, uint64_t k, uint64_t len, uint64_t at)
{
    xchg *x = user;
    (void)at;
    if (o != x->c->rank)
        return;
    size_t w = row_width(x->src);
    if (x->counting) {
        x->nsend += len * w;
        x->nmsg++;
        return;
    }
    double *buf = x->send + x->used;
    pack_rows(x->src, k, len, buf);
    x->used += len * w;
    MPI_Isend(buf, (int)(len * w), MPI_DOUBLE, x->peer, TAG_ROWS, x->c->comm, &x->req[x->nreq++]);
}

static void post_all(xchg *x)
{
    const ctx *c = x->c;
    x->span_base = 0;
    for (int t = 0; t < 2; t++) {
        each_run(c, x->off, x->mod, x->spans[2 * c->rank + t], recv_run, x);
        x->span_base += x->spans[2 * c->rank + t].len;
    }
    for (int s = 0; s < c->size; s++) {
        if (s == c->rank)
            continue;
        x->peer = s;
        for (int t = 0; t < 2; t++)
            each_run(c, x->off, x->mod, x->spans[2 * s + t], send_run, x);
    }
}

/* Counts the exchange, over the caller's buffers x->recv, x->send and
 * x->req (large enough: the caller's bound). */
static void xcount(xchg *x)
{
    x->counting = 1;
    x->nsend = x->nrecv = 0;
    x->nmsg = 0;
    post_all(x);
    x->counting = 0;
}

/* Counts the exchange and allocates its buffers. Local: returns
 * L1S_ERR_NOMEM for the next agreement to spread. */
static l1s_status xplan(xchg *x)
{
    xcount(x);
    x->owned = 1;
    x->recv = malloc((x->nrecv ? x->nrecv : 1) * sizeof(double));
    x->send = malloc((x->nsend ? x->nsend : 1) * sizeof(double));
    x->req = malloc((size_t)(x->nmsg ? x->nmsg : 1) * sizeof(MPI_Request));
    return x->recv && x->send && x->req ? L1S_OK : L1S_ERR_NOMEM;
}

/* Posts every message and waits for them (after an agreement that every
 * rank's xplan succeeded). */
static void xrun(xchg *x)
{
    x->used = 0;
    x->nreq = 0;
    post_all(x);
    /* post_all's MPI_Irecv and MPI_Isend calls filled x->req[0, nreq). */
    // NOLINTNEXTLINE(clang-analyzer-optin.mpi.MPI-Checker)
    MPI_Waitall(x->nreq, x->req, MPI_STATUSES_IGNORE);
}

static void xfree(xchg *x)
{
    if (x->owned) {
        free(x->recv);
        free(x->send);
        free(x->req);
    }
}

/* Options as the core library reads them (struct_size honoured). */
static l1s_status read_options(const l1s_options *in, l1s_options *out)
{
    return l1s_options_check(in, out);
}

static int points_equal(const double *a, const double *b, size_t d)
{
    for (size_t c = 0; c < d; c++)
        if (a[c] != b[c])
            return 0;
    return 1;
}

/* One parameter step (chord, its root or 1), as every fit computes it. */
static double step(const double *a, const double *b, size_t d, l1s_param param, double *pair)
{
    double du;
    memcpy(pair, a, d * sizeof(double));
    memcpy(pair + d, b, d * sizeof(double));
    l1s_steps(2, d, pair, param, &du);
    return du;
}

/* The halos of rows [a, b) of a sequence of N knots: 2K at a cut, the end
 * rule of l1s_fit_block_* near the true ends (open), all wrapped (closed). */
static void halos_of(uint64_t N, uint64_t a, uint64_t b, int K, int closed, span sp[2],
                     unsigned *flags)
{
    uint64_t H = 2 * (uint64_t)K;
    if (b == a) {
        sp[0] = sp[1] = (span){0, 0};
        *flags = 0;
        return;
    }
    if (closed) {
        sp[0] = (span){(a % N + N * (H / N + 1) - H) % N, H};
        sp[1] = (span){b % N, H};
        *flags = 0;
        return;
    }
    uint64_t l = a < H ? a : H, r = N - b < H ? N - b : H;
    for (int round = 0; round < 2; round++) {
        int first = l == a, last = r == N - b;
        if (first && !last && l + (b - a) < 3) {
            uint64_t want = H + 3 - (l + (b - a));
            r = N - b < want ? N - b : want;
        }
        if (last && !first && (b - a) + r < 3) {
            uint64_t want = H + 3 - ((b - a) + r);
            l = a < want ? a : want;
        }
    }
    sp[0] = (span){a - l, l};
    sp[1] = (span){b, r};
    *flags = (l == a ? L1S_BLOCK_FIRST : 0u) | (r == N - b ? L1S_BLOCK_LAST : 0u);
}

/* The last rank holding rows (after dropping), or -1. */
static int last_holder(const ctx *c, const uint64_t *off)
{
    for (int s = c->size - 1; s >= 0; s--)
        if (off[s + 1] > off[s])
            return s;
    return -1;
}

/* Rank holding rows before this rank's first row (the previous holder). */
static int prev_holder(const ctx *c, const uint64_t *off)
{
    for (int s = c->rank - 1; s >= 0; s--)
        if (off[s + 1] > off[s])
            return s;
    return -1;
}

static int next_holder(const ctx *c, const uint64_t *off)
{
    for (int s = c->rank + 1; s < c->size; s++)
        if (off[s + 1] > off[s])
            return s;
    return -1;
}

typedef struct call {
    size_t n;          /* local input rows */
    const double *v;   /* local values (points or y) */
    const double *par; /* local caller parameters / abscissae, or NULL */
    double *u_out;     /* parameters out, or NULL */
    double *deriv;
} call;

/* Words per rank gathered by round C: a fault, the kept count, and the
 * first and last kept rows (d values and the parameter each). */
static size_t wide_words(size_t d)
{
    return FAULT_WORDS + 1 + 2 * (d + 1);
}

/* Round C: every rank's fault, kept count and end rows. */
static l1s_status agree_rows(ctx *c, fault f, uint64_t kept, const double *first,
                             const double *last, uint64_t *counts, double *first_row,
                             double *last_row, l1s_report *r)
{
    size_t d = c->d, W = wide_words(d);
    uint64_t *mine = c->wide + (size_t)c->size * W; /* the scratch row after the table */
    uint64_t head[FAULT_WORDS + 1] = {f.status, f.phase, f.sub, f.index, f.column, kept};
    memcpy(mine, head, sizeof head);
    memset(mine + FAULT_WORDS + 1, 0, 2 * (d + 1) * sizeof(uint64_t));
    if (kept) {
        memcpy(mine + FAULT_WORDS + 1, first, (d + 1) * sizeof(double));
        memcpy(mine + FAULT_WORDS + 1 + d + 1, last, (d + 1) * sizeof(double));
    }
    MPI_Allgather(mine, (int)W, MPI_UINT64_T, c->wide, (int)W, MPI_UINT64_T, c->comm);
    fault best = no_fault();
    int got_first = 0;
    for (int s = 0; s < c->size; s++) {
        const uint64_t *w = c->wide + (size_t)s * W;
        if (w[0] != L1S_OK)
            set_fault(&best, (l1s_status)w[0], (int)w[1], w[2], w[3], w[4]);
        counts[s] = w[FAULT_WORDS];
        if (counts[s] && !got_first) {
            memcpy(first_row, w + FAULT_WORDS + 1, (d + 1) * sizeof(double));
            got_first = 1;
        }
        if (counts[s])
            memcpy(last_row, w + FAULT_WORDS + 1 + d + 1, (d + 1) * sizeof(double));
    }
    if (best.status != L1S_OK && r) {
        r->index = (size_t)best.index;
        r->column = (size_t)best.column;
    }
    return (l1s_status)best.status;
}

/* Buffers of one call, allocated before its first collective. */
typedef struct bufs {
    uint64_t *counts;      /* size */
    span *spans;           /* 2 size */
    double *ends;          /* first and last rows: 2 (d + 1) */
    double *brecv, *bsend; /* round B: one row each way */
    MPI_Request breq[2];
    double *pair; /* two points, for one chord */
} bufs;

static l1s_status fit(ctx *c, call *a, fault f, bufs *B, l1s_report *r)
{
    const size_t d = c->d;
    const int K = c->o.order, closed = c->o.closed != 0;
    const int chordal = !c->functional && !a->par;
    const int drop = chordal && c->o.drop_duplicates;
    const int rank = c->rank, P = c->size;
    l1s_status st;
    double *kept = NULL, *ext = NULL, *edu = NULL, *epar = NULL, *own_steps = NULL;
    size_t *kept_in = NULL;
    xchg hx = {0};
    int hx_planned = 0;

    /* Round A: the slices' sizes and the first argument error. */
    if ((st = agree(c, f, (uint64_t)a->n, B->counts, r)) != L1S_OK)
        goto out;
    c->off[0] = 0;
    for (int s = 0; s < P; s++)
        c->off[s + 1] = c->off[s] + B->counts[s];
    const uint64_t n_all = c->off[P], g = c->off[rank];
    if (n_all < 2) {
        st = L1S_ERR_TOO_FEW;
        if (r)
            r->index = (size_t)n_all;
        goto out;
    }

    /* Round B: the row before this slice, from the previous holder (each
     * rank sends and receives at most one row: buffers made beforehand). */
    rows_src in = {a->v, a->par, d, g};
    for (int s = 0; s < P; s++) {
        int wants = c->off[s + 1] > c->off[s] && c->off[s] > 0;
        B->spans[2 * s] = (span){wants ? c->off[s] - 1 : 0, wants ? 1 : 0};
        B->spans[2 * s + 1] = (span){0, 0};
    }
    xchg bx = {.c = c,
               .off = c->off,
               .spans = B->spans,
               .src = &in,
               .recv = B->brecv,
               .send = B->bsend,
               .req = B->breq};
    xcount(&bx);
    xrun(&bx);
    const double *prev = a->n && g > 0 ? B->brecv : NULL;

    f = no_fault();
    for (size_t i = 0; i < a->n && f.status == L1S_OK; i++)
        for (size_t k = 0; k < d; k++)
            if (!isfinite(a->v[i * d + k])) {
                set_fault(&f, L1S_ERR_NOT_FINITE, PH_FINITE, 0, g + i, k);
                break;
            }
    for (size_t i = 0; a->par && i < a->n; i++) {
        double before = i ? a->par[i - 1] : prev ? prev[d] : 0;
        if (!isfinite(a->par[i])) {
            set_fault(&f, L1S_ERR_NOT_FINITE, PH_PARAMS, 0, g + i, 0);
            break;
        }
        if ((i || prev) && !(a->par[i] > before)) {
            set_fault(&f, L1S_ERR_NOT_INCREASING, PH_PARAMS, 0, g + i, 0);
            break;
        }
    }
    /* Equal consecutive points (chordal): fail, or drop them here. */
    size_t m_local = a->n, dropped = 0;
    const double *kv = a->v;
    for (size_t i = 0; chordal && i < a->n; i++) {
        const double *before = i ? a->v + (i - 1) * d : prev;
        if (before && points_equal(a->v + i * d, before, d)) {
            if (!drop) {
                set_fault(&f, L1S_ERR_DUPLICATE, PH_DUPS, 0, g + i, 0);
                break;
            }
            dropped++;
        }
    }
    if (dropped) {
        m_local = a->n - dropped;
        kept = malloc((m_local ? m_local : 1) * d * sizeof(double));
        kept_in = malloc((m_local ? m_local : 1) * sizeof(size_t));
        if (!kept || !kept_in) {
            set_fault(&f, L1S_ERR_NOMEM, PH_DUPS, 0, 0, 0);
            m_local = 0;
        } else {
            size_t k = 0;
            for (size_t i = 0; i < a->n; i++) {
                const double *before = i ? a->v + (i - 1) * d : prev;
                if (before && points_equal(a->v + i * d, before, d))
                    continue;
                memcpy(kept + k * d, a->v + i * d, d * sizeof(double));
                kept_in[k++] = i;
            }
            kv = kept;
        }
    }
    if (r)
        r->dropped = dropped;
    /* The chords, before the chain (the chain itself only adds): in u_out
     * when the caller gave it, else in a buffer of ours. */
    double *steps = NULL;
    if (chordal && m_local > 0) {
        steps = a->u_out ? a->u_out : (own_steps = malloc(m_local * sizeof(double)));
        if (!steps) {
            set_fault(&f, L1S_ERR_NOMEM, PH_DUPS, 0, 0, 0);
        } else {
            /* Before the first kept row: input row g - 1, equal to the last
             * kept row before it (the same chord). */
            steps[0] = g > 0 ? step(B->brecv, kv, d, c->o.param, B->pair) : 0;
            if (m_local > 1)
                l1s_steps(m_local, d, kv, c->o.param, steps + 1);
        }
    }

    /* Round C: the first data error, the slices' sizes after dropping, and
     * the sequence's first and last rows (closing checks, the wrap). */
    double *first_row = B->ends, *last_row = B->ends + (d + 1);
    double mine_first[65], mine_last[65];
    double *f_row = d < 65 ? mine_first : first_row, *l_row = d < 65 ? mine_last : last_row;
    if (m_local) {
        memcpy(f_row, kv, d * sizeof(double));
        f_row[d] = a->par ? a->par[0] : 0;
        memcpy(l_row, kv + (m_local - 1) * d, d * sizeof(double));
        l_row[d] = a->par ? a->par[a->n - 1] : 0;
    }
    if ((st = agree_rows(c, f, m_local, f_row, l_row, B->counts, first_row, last_row, r)) != L1S_OK)
        goto out;
    c->koff[0] = 0;
    for (int s = 0; s < P; s++)
        c->koff[s + 1] = c->koff[s] + B->counts[s];
    const uint64_t M = c->koff[P], kg = c->koff[rank];
    if (M < 2) { /* only after dropping duplicates */
        st = L1S_ERR_TOO_FEW;
        if (r)
            r->index = (size_t)M;
        goto out;
    }

    /* The chain: u is the sequential sum of the chords, rank after rank. */
    f = no_fault();
    if (chordal) {
        double u = 0;
        int from = prev_holder(c, c->koff), to = next_holder(c, c->koff);
        if (m_local > 0) {
            if (from >= 0)
                PROFILED(1,
                         MPI_Recv(&u, 1, MPI_DOUBLE, from, TAG_CHAIN, c->comm, MPI_STATUS_IGNORE));
#ifdef L1S_MPI_PROFILE
            double t_sums = MPI_Wtime();
#endif
            for (size_t k = 0; k < m_local; k++) {
                if (k > 0 || kg > 0) {
                    double next = u + steps[k];
                    size_t in_row = kept_in ? kept_in[k] : k;
                    if (f.status == L1S_OK && !isfinite(next))
                        set_fault(&f, L1S_ERR_NOT_FINITE, PH_CHAIN, 0, g + in_row, 0);
                    else if (f.status == L1S_OK && !(next > u))
                        set_fault(&f, L1S_ERR_NOT_INCREASING, PH_CHAIN, 0, g + in_row, 0);
                    u = next;
                }
                if (a->u_out)
                    a->u_out[k] = u;
            }
#ifdef L1S_MPI_PROFILE
            l1s_mpi_profile[3] += MPI_Wtime() - t_sums;
#endif
            if (to >= 0)
                MPI_Send(&u, 1, MPI_DOUBLE, to, TAG_CHAIN, c->comm);
        }
        /* Closed without the repeat: the closing chord ends the period. */
        if (closed && rank == last_holder(c, c->koff) && !points_equal(last_row, first_row, d)) {
            double end = u + step(last_row, first_row, d, c->o.param, B->pair);
            if (!isfinite(end))
                set_fault(&f, L1S_ERR_NOT_FINITE, PH_CLOSE, 0, n_all - 1, 0);
            else if (!(end > u))
                set_fault(&f, L1S_ERR_NOT_INCREASING, PH_CLOSE, 0, n_all - 1, 0);
        }
    } else if (a->u_out && a->par) {
        memcpy(a->u_out, a->par, a->n * sizeof(double));
    }
    int repeat = closed && points_equal(last_row, first_row, d);
    if (closed && c->functional && n_all < 3) {
        set_fault(&f, L1S_ERR_TOO_FEW, PH_CLOSE, 0, n_all, 0);
    } else if (closed && !chordal && !repeat) {
        /* Caller parameters and functional data need the closing repeat
         * (functional: the first column that differs). */
        size_t col = 0;
        while (c->functional && col + 1 < d && last_row[col] == first_row[col])
            col++;
        set_fault(&f, L1S_ERR_PERIOD, PH_CLOSE, 0, n_all - 1, col);
    }
    const uint64_t N = repeat ? M - 1 : M; /* knots */
    if (closed && N < 2)
        set_fault(&f, L1S_ERR_TOO_FEW, PH_CLOSE, 1, N, 0);

    /* The halos' spans (every rank's, computed alike), the exchange and the
     * block planned: their allocations are agreed on in round D. */
    unsigned my_flags = 0;
    for (int s = 0; s < P && f.status == L1S_OK; s++) {
        unsigned fl;
        halos_of(N, c->koff[s], c->koff[s + 1], K, closed, B->spans + 2 * s, &fl);
        if (s == rank)
            my_flags = fl;
    }
    rows_src ks = {kv, a->par, d, kg};
    size_t left = 0, right = 0, rows = 0, w = row_width(&ks);
    if (f.status == L1S_OK) {
        hx = (xchg){.c = c, .off = c->koff, .mod = closed ? N : 0, .spans = B->spans, .src = &ks};
        hx_planned = 1;
        left = (size_t)B->spans[2 * rank].len;
        right = (size_t)B->spans[2 * rank + 1].len;
        rows = left + m_local + right;
        /* d >= 1: d == 0 is an argument error, spread in round A. */
        // NOLINTNEXTLINE(clang-analyzer-optin.portability.UnixAPI)
        ext = malloc((rows ? rows : 1) * d * sizeof(double));
        edu = malloc((rows ? rows : 1) * sizeof(double));
        epar = malloc((rows ? rows : 1) * sizeof(double));
        if (xplan(&hx) != L1S_OK || !ext || !edu || !epar)
            set_fault(&f, L1S_ERR_NOMEM, PH_FIT, 0, 0, 0);
    }
    /* Round D: chain and closing errors, allocations. */
    if ((st = agree(c, f, 0, NULL, r)) != L1S_OK)
        goto out;
    PROFILED(0, xrun(&hx));

    /* The block: halos and own rows; the closing repeat is knot 0 again. */
    f = no_fault();
    if (m_local > 0) {
        const double *halo = hx.recv;
        for (size_t t = 0; t < rows; t++) {
            const double *src;
            double p = 0;
            if (t < left || t >= left + m_local) {
                src = halo + (t < left ? t : t - m_local) * w;
                p = a->par ? src[d] : 0;
            } else if (closed && kg + (t - left) == N) {
                src = first_row; /* its bits, its parameter */
                p = first_row[d];
            } else {
                src = kv + (t - left) * d;
                p = a->par ? a->par[t - left] : 0;
            }
            memcpy(ext + t * d, src, d * sizeof(double));
            epar[t] = p;
        }
        /* Steps of caller parameters: differences; at the wrap (the step
         * into knot 0) the closing step, from knot N-1 to the repeat. */
        for (size_t t = 0; a->par && t + 1 < rows; t++)
            edu[t] = epar[t + 1] - epar[t];
        if (a->par && closed) {
            uint64_t k = (kg % N + N * ((uint64_t)left / N + 1) - left) % N; /* row 0's knot */
            for (size_t t = 0; t + 1 < rows; t++) {
                uint64_t nk = k + 1 == N ? 0 : k + 1;
                if (nk == 0)
                    edu[t] = last_row[d] - epar[t];
                k = nk;
            }
        }
        l1s_report br;
        l1s_status bs;
        PROFILED(2, bs = c->functional ? l1s_fit_block_functional(left, m_local, right, d, edu, ext,
                                                                  my_flags, &c->o, a->deriv, &br)
                                       : l1s_fit_block_curve(left, m_local, right, d, ext,
                                                             a->par ? edu : NULL, my_flags, &c->o,
                                                             a->deriv, &br));
        if (bs == L1S_ERR_NOT_FINITE && br.index >= left && br.index < left + m_local) {
            /* A derivative: the whole fit reports the first in the order
             * (D^j, knot, coordinate), so find this rank's first. */
            size_t cells = m_local * d;
            for (size_t q = 0; q < (size_t)K * cells; q++)
                if (!isfinite(a->deriv[q])) {
                    /* Named by its input row, as the whole fit does. */
                    size_t k = (q % cells) / d;
                    uint64_t knot = kg + k, row = g + (kept_in ? kept_in[k] : k);
                    set_fault(&f, bs, PH_FIT, q / cells, closed && knot == N ? 0 : row, q % d);
                    break;
                }
        } else if (bs != L1S_OK) {
            set_fault(&f, bs, PH_FIT, 0, 0, 0);
        }
    }
    /* Round E: the fit's errors. */
    if ((st = agree(c, f, 0, NULL, r)) != L1S_OK)
        goto out;
    if (r) {
        r->index = 0;
        r->column = 0;
        r->points = m_local;
    }
out:
    if (hx_planned)
        xfree(&hx);
    free(kept);
    free(kept_in);
    free(own_steps);
    free(ext);
    free(edu);
    free(epar);
    return st;
}

/* The library's own communicator: a duplicate of the caller's, made once
 * and cached on it (freed with it), so that no library message can match a
 * receive of the caller's. */
static int dup_keyval = MPI_KEYVAL_INVALID;

static int free_dup(MPI_Comm comm, int keyval, void *value, void *extra)
{
    (void)comm;
    (void)keyval;
    (void)extra;
    MPI_Comm *dup = value;
    MPI_Comm_free(dup);
    free(dup);
    return MPI_SUCCESS;
}

static MPI_Comm library_comm(MPI_Comm comm)
{
    if (dup_keyval == MPI_KEYVAL_INVALID)
        MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, free_dup, &dup_keyval, NULL);
    MPI_Comm *dup = NULL;
    int found = 0;
    MPI_Comm_get_attr(comm, dup_keyval, &dup, &found);
    if (found)
        return *dup;
    /* Collective on first use; an allocation failure falls back on a
     * duplicate that is not cached (the caller's comm is never used). */
    dup = malloc(sizeof *dup); // NOLINT(bugprone-sizeof-expression): MPI_Comm, a pointer handle
    MPI_Comm fresh;
    MPI_Comm_dup(comm, &fresh);
    if (!dup)
        return fresh;
    *dup = fresh;
    MPI_Comm_set_attr(comm, dup_keyval, dup);
    return fresh;
}

static l1s_status run(MPI_Comm comm, int functional, size_t n, size_t d, const double *v,
                      const double *par, const l1s_options *options, double *u_out, double *deriv,
                      l1s_report *report)
{
    if (report)
        memset(report, 0, sizeof *report);
    ctx c = {.d = d, .functional = functional, .par = par};
    l1s_status ost = read_options(options, &c.o);
    c.comm = library_comm(comm);
    MPI_Comm_rank(c.comm, &c.rank);
    MPI_Comm_size(c.comm, &c.size);
    int level = MPI_THREAD_SINGLE;
    MPI_Query_thread(&level);
    if (level < MPI_THREAD_FUNNELED) {
        /* No other thread may run under MPI_THREAD_SINGLE: one thread, same bits. */
        c.o.engine = L1S_ENGINE_SERIAL;
        c.o.threads = 1;
    }
    fault f = no_fault();
    /* The whole fit's order: NULL, dimension, options. */
    if ((n > 0 && (!v || !deriv)) || (functional && n > 0 && !par))
        set_fault(&f, L1S_ERR_NULL, PH_ARGS, 0, 0, 0);
    else if (d == 0)
        set_fault(&f, L1S_ERR_DIM, PH_ARGS, 0, 0, 0);
    else if (ost != L1S_OK)
        set_fault(&f, ost, PH_ARGS, 0, 0, 0);
    else if (n > 0 && d > SIZE_MAX / n / ((size_t)c.o.order + 2) / sizeof(double))
        set_fault(&f, L1S_ERR_OVERFLOW, PH_ARGS, 0, 0, 0);
    if (d > (SIZE_MAX >> 8))
        d = 1; /* buffers only: the error is reported */
    /* Every buffer whose size does not depend on the data, first. */
    size_t P = (size_t)c.size, w = d + 1;
    c.off = malloc((P + 1) * sizeof(uint64_t));
    c.koff = malloc((P + 1) * sizeof(uint64_t));
    c.wide = malloc((P + 1) * wide_words(d) * sizeof(uint64_t));
    bufs B = {malloc(P * sizeof(uint64_t)),   malloc(2 * P * sizeof(span)),
              malloc(2 * w * sizeof(double)), malloc(w * sizeof(double)),
              malloc(w * sizeof(double)),     {MPI_REQUEST_NULL, MPI_REQUEST_NULL},
              malloc(2 * w * sizeof(double))};
    int bad = !c.off || !c.koff || !c.wide || !B.counts || !B.spans || !B.ends || !B.brecv ||
              !B.bsend || !B.pair;
    /* One reduction checks the allocations and that every rank passed the
     * same d and options: a word agrees when its maximum and the maximum of
     * its complement match it. */
    const int chordal = !functional && !par;
    uint64_t sig[7] = {
        (uint64_t)c.d,       (uint64_t)c.o.order, (uint64_t)(c.o.closed != 0),
        (uint64_t)c.o.frame, (uint64_t)chordal,   (uint64_t)(c.o.drop_duplicates != 0),
        (uint64_t)c.o.param};
    uint64_t both[15], top[15];
    for (int k = 0; k < 7; k++) {
        both[k] = sig[k];
        both[7 + k] = ~sig[k];
    }
    both[14] = (uint64_t)bad;
    MPI_Allreduce(both, top, 15, MPI_UINT64_T, MPI_MAX, c.comm);
    for (int k = 0; k < 7; k++)
        if (top[k] != sig[k] || ~top[7 + k] != sig[k])
            set_fault(&f, L1S_ERR_ARG, PH_ARGS, 0, 0, 0);
    l1s_status st;
    if (top[14]) {
        st = L1S_ERR_NOMEM;
    } else {
        call a = {n, v, par, u_out, deriv};
        st = fit(&c, &a, f, &B, report);
    }
    free(c.off);
    free(c.koff);
    free(c.wide);
    free(B.counts);
    free(B.spans);
    free(B.ends);
    free(B.brecv);
    free(B.bsend);
    free(B.pair);
    return st;
}

l1s_status l1s_mpi_fit_curve(MPI_Comm comm, size_t local_n, size_t d, const double *local_points,
                             const double *local_u, const l1s_options *options, double *local_u_out,
                             double *local_deriv, l1s_report *report)
{
    return run(comm, 0, local_n, d, local_points, local_u, options, local_u_out, local_deriv,
               report);
}

l1s_status l1s_mpi_fit_functional(MPI_Comm comm, size_t local_n, size_t m, const double *local_x,
                                  const double *local_y, const l1s_options *options,
                                  double *local_deriv, l1s_report *report)
{
    return run(comm, 1, local_n, m, local_y, local_x, options, NULL, local_deriv, report);
}
