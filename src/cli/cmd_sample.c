/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline sample: builds the spline and evaluates it at --count uniform
 * samples (in parameter or arc length), every --step S, or at the values of
 * an --at file; rows of u, position, derivatives 1..J, curvature and, by
 * arc length, the arc length. The curve is fitted, or built from a saved
 * fit (fitfile.h).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "data.h"
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "diag.h"
#include "help.h"
#include "job.h"
#include "opts.h"
#include "out.h"
#include "pieces.h"
#include "progress.h"
#include "writer.h"

#define CHUNK 65536             /* samples evaluated and written at a time, at most */
#define CHUNK_VALUES (1u << 22) /* ... and at most this many doubles of rows */

/* Arc length: the library's table (l1s_curve_param_at_length) turns
 * lengths into parameters; the CLI keeps only the total. */
typedef struct arclen {
    const l1s_curve *curve;
    double total;
} arclen;

static int arclen_init(arclen *a, const l1s_curve *curve)
{
    a->curve = curve;
    return l1s_curve_length(curve, l1s_curve_start(curve), l1s_curve_end(curve), &a->total) ==
                   L1S_OK
               ? CLI_OK
               : CLI_INTERNAL;
}

static void arclen_free(arclen *a)
{
    (void)a;
}

/* The parameter at arc length s, clamped to [0, total]. */
static double arclen_param(const arclen *a, double s)
{
    if (s <= 0)
        return l1s_curve_start(a->curve);
    if (s >= a->total)
        return l1s_curve_end(a->curve);
    double t;
    if (l1s_curve_param_at_length(a->curve, 1, &s, &t, NULL) != L1S_OK)
        return l1s_curve_start(a->curve);
    return t;
}

typedef struct sample_rows {
    const double *t, *out, *kappa, *len;
    size_t dim;
    int derivs;
    double piece; /* pieces: the last column; else -1 (no column) */
} sample_rows;

static void sample_row(const void *ctx, size_t r, double *vals)
{
    const sample_rows *s = ctx;
    size_t w = ((size_t)s->derivs + 1) * s->dim;
    vals[0] = s->t[r];
    memcpy(vals + 1, s->out + r * w, w * sizeof(double));
    if (s->kappa)
        vals[1 + w++] = s->kappa[r];
    if (s->len)
        vals[1 + w++] = s->len[r];
    if (s->piece >= 0)
        vals[1 + w] = s->piece;
}

/* Curvature of the graph x -> (x, y(x)) of functional data, from y' and
 * y'' (out: (nd + 1) x m per sample with nd >= 2): signed when m = 1. */
static void graph_curvature(size_t count, size_t m, int nd, const double *out, double *kappa)
{
    for (size_t k = 0; k < count; k++) {
        const double *y1 = out + (k * ((size_t)nd + 1) + 1) * m, *y2 = y1 + m;
        double a = 1, b = 0, ab = 0;
        for (size_t c = 0; c < m; c++) {
            a += y1[c] * y1[c];
            b += y2[c] * y2[c];
            ab += y1[c] * y2[c];
        }
        double num = m == 1 ? y2[0] : sqrt(fmax(0, a * b - ab * ab));
        kappa[k] = num / (a * sqrt(a));
    }
}

typedef struct sampler {
    const cli_opts *o;
    const l1s_curve *curve;
    size_t dim;
    int nd; /* derivatives evaluated: --derivs, at least 2 for a graph's curvature */
    double *t, *out, *kappa;
    double *len;  /* --by arclength: the arc length of every sample (a column) */
    double *targ; /* --step by arc length: len clamped to [0, L] */
    cli_out *out_file;
    cli_format fmt;
    const cli_data *dt;
    cli_writer w;
    int threads;
    cli_progress *prog;
    size_t chunk; /* samples per chunk */
    double piece; /* pieces (sample_pieces): the current one; else -1 */
    int begun;    /* pieces: the table's header is written */
} sampler;

/* names (n of them) and the arc length column after them; NULL (names
 * freed) when out of memory. */
static char **with_arclength(char **names, size_t *n)
{
    char **more = realloc(names, (*n + 1) * sizeof *names);
    if (!more) {
        cli_names_free(names, *n);
        return NULL;
    }
    if (!(more[*n] = malloc(sizeof "arclength"))) {
        cli_names_free(more, *n);
        return NULL;
    }
    memcpy(more[*n], "arclength", sizeof "arclength");
    (*n)++;
    return more;
}

/* The table's header, once the number of samples is known. */
static int begin(sampler *s, size_t count)
{
    size_t n;
    if (s->begun)
        return CLI_OK; /* pieces: one table, begun by the first */
    char **names = cli_output_names(s->dt, s->o->derivs, s->o->curvature, &n);
    if (names && s->o->by == L1S_BY_ARCLENGTH)
        names = with_arclength(names, &n);
    if (names && s->piece >= 0) {
        names = cli_pieces_names(names, &n);
        count = SIZE_MAX; /* the pieces' rows: known at the end */
        s->begun = 1;
    }
    if (!names) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    char what[600];
    snprintf(what, sizeof what, "sampling into %s",
             cli_is_stdio(s->o->output) ? "<stdout>" : s->o->output);
    cli_progress_begin(s->prog, what, (double)count, CLI_UNIT_ROWS);
    int rc = cli_writer_begin(&s->w, s->out_file, s->fmt, n, (const char *const *)names, count,
                              s->threads, s->prog);
    cli_names_free(names, n);
    return rc;
}

/* Evaluates and writes samples t[0..count). */
static int emit(sampler *s, size_t count)
{
    const cli_opts *o = s->o;
    if (l1s_curve_eval(s->curve, count, s->t, s->nd, s->out, NULL) != L1S_OK) {
        cli_error("sample: evaluation failed");
        return CLI_INTERNAL;
    }
    if (o->curvature) {
        if (o->functional)
            graph_curvature(count, s->dim, s->nd, s->out, s->kappa);
        else if (l1s_curve_curvature(s->curve, count, s->t, s->kappa, NULL) != L1S_OK) {
            cli_error("sample: curvature failed");
            return CLI_INTERNAL;
        }
    }
    /* Rows carry derivatives 0..--derivs; drop the extra ones evaluated for
     * the curvature by compacting in place. */
    size_t dim = s->dim, have = ((size_t)s->nd + 1) * dim, want = ((size_t)o->derivs + 1) * dim;
    if (have != want)
        for (size_t k = 0; k < count; k++)
            memmove(s->out + k * want, s->out + k * have, want * sizeof(double));
    const double *kappa = o->curvature ? s->kappa : NULL;
    const double *len = o->by == L1S_BY_ARCLENGTH ? s->len : NULL;
    sample_rows r = {s->t, s->out, kappa, len, dim, o->derivs, s->piece};
    return cli_writer_rows(&s->w, count, sample_row, &r);
}

/* "1.5 GiB": a byte count for messages. */
static const char *bytes_text(double b, char buf[32])
{
    static const char *const units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (b >= 1024 && u < 6) {
        b /= 1024;
        u++;
    }
    snprintf(buf, 32, u ? "%.1f %s" : "%.0f %s", b, units[u]);
    return buf;
}

/* --count M keeps M parameters in memory (the library samples them all at
 * once): refused up front when that exceeds the machine's memory. */
static int check_count_memory(const cli_opts *o)
{
    if (o->mode != CLI_SAMPLE_COUNT)
        return CLI_OK;
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    double mem = pages > 0 && page > 0 ? (double)pages * (double)page : 0;
    double need = (double)o->count * (double)sizeof(double);
    if (o->count > SIZE_MAX / sizeof(double) || (mem > 0 && need > mem)) {
        char b1[32], b2[32];
        cli_error("--count: %zu samples need %s for their parameters alone, more than this "
                  "machine's %s of memory",
                  o->count, bytes_text(need, b1), bytes_text(mem, b2));
        return CLI_INPUT;
    }
    return CLI_OK;
}

/* Refuses up front a table of `count` rows that cannot fit where it goes
 * (free space, file-size limit): at least 2 bytes a value in CSV, 8 in
 * binary. */
static int check_output_room(const sampler *s, size_t count, const char *option)
{
    size_t ncols = 1 + ((size_t)s->o->derivs + 1) * s->dim + (s->o->curvature ? 1 : 0) +
                   (s->o->by == L1S_BY_ARCLENGTH ? 1 : 0);
    double least = (double)count * (double)ncols * (s->fmt == CLI_FMT_CSV ? 2.0 : 8.0);
    uint64_t room = cli_out_room(s->out_file);
    if (room == UINT64_MAX || least <= (double)room)
        return CLI_OK;
    char b1[32], b2[32];
    cli_error("%s: %zu samples make at least %s of output, more than the %s that '%s' can take "
              "(free space or file-size limit)",
              option, count, bytes_text(least, b1), bytes_text((double)room, b2),
              cli_is_stdio(s->o->output) ? "<stdout>" : s->o->output);
    return CLI_INPUT;
}

/* --count: the library's samples, written chunk by chunk; by arc length
 * with the arc length each was placed at, k L / (M - 1) (closed: k L / M;
 * the last of an open curve L itself). */
static int run_count(sampler *s, const arclen *a)
{
    size_t count = s->o->count; /* its memory and room were checked before the fit */
    int rc = CLI_OK;
    double *t = malloc(count * sizeof(double));
    if (!t) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    l1s_status st = l1s_curve_sample(s->curve, count, s->o->by, t);
    if (st == L1S_ERR_ARG) {
        cli_error("--count: an open curve needs at least 2 samples, got %zu", count);
        rc = CLI_INPUT;
    } else if (st != L1S_OK) {
        cli_error("sample: %s", l1s_status_message(st));
        rc = st == L1S_ERR_NOMEM ? CLI_INTERNAL : CLI_INPUT;
    } else {
        rc = begin(s, count);
    }
    double *keep = s->t;
    size_t den = l1s_curve_closed(s->curve) ? count : count - 1;
    for (size_t k = 0; k < count && rc == CLI_OK; k += s->chunk) {
        size_t here = count - k < s->chunk ? count - k : s->chunk;
        s->t = t + k;
        for (size_t i = 0; i < here && s->o->by == L1S_BY_ARCLENGTH; i++) {
            double v = a->total * ((double)(k + i) / (double)den);
            s->len[i] = v < a->total ? v : a->total;
        }
        rc = emit(s, here);
    }
    s->t = keep;
    free(t);
    return rc;
}

/* --step by arc length: the parameters at arc lengths len[0..count)
 * (each k S, inside [0, L] but for rounding): the start at 0, the end at
 * L and beyond, else l1s_curve_param_at_length (one call a chunk). */
static int step_params(sampler *s, const arclen *a, size_t count)
{
    for (size_t i = 0; i < count; i++)
        s->targ[i] = s->len[i] < a->total ? s->len[i] : a->total;
    if (l1s_curve_param_at_length(s->curve, count, s->targ, s->t, NULL) != L1S_OK) {
        cli_error("sample: arc length failed");
        return CLI_INTERNAL;
    }
    for (size_t i = 0; i < count; i++)
        if (s->len[i] <= 0)
            s->t[i] = l1s_curve_start(s->curve);
        else if (s->len[i] >= a->total)
            s->t[i] = l1s_curve_end(s->curve);
    return CLI_OK;
}

static int run_step(sampler *s, const arclen *a)
{
    int closed = l1s_curve_closed(s->curve);
    double start = l1s_curve_start(s->curve), end = l1s_curve_end(s->curve);
    int by_len = s->o->by == L1S_BY_ARCLENGTH;
    double span = by_len ? a->total : end - start;
    double step = s->o->step, q = span / step;
    if (!(q < 1e12)) {
        cli_error("--step: %g gives more than 1e12 samples", step);
        return CLI_INPUT;
    }
    /* k * step <= span (open) or < span (closed: the end is the start). */
    size_t count = (size_t)floor(q) + 1;
    if (closed && (double)(count - 1) * step >= span && count > 1)
        count--;
    int rc = check_output_room(s, count, "--step");
    if (rc == CLI_OK)
        rc = begin(s, count);
    for (size_t k = 0; k < count && rc == CLI_OK; k += s->chunk) {
        size_t here = count - k < s->chunk ? count - k : s->chunk;
        for (size_t i = 0; i < here; i++) {
            double v = (double)(k + i) * step;
            if (by_len)
                s->len[i] = v;
            else
                s->t[i] = start + v > end ? end : start + v;
        }
        if (by_len)
            rc = step_params(s, a, here);
        if (rc == CLI_OK)
            rc = emit(s, here);
    }
    return rc;
}

/* The values of --at inside the curve's domain (open curves), or the line
 * of the first one outside. */
static int check_at_domain(const sampler *s, const arclen *a, const char *name, const double *v,
                           const size_t *line, size_t n)
{
    if (n == 0) {
        cli_error_at(name, 1, 1, "no values");
        return CLI_INPUT;
    }
    if (l1s_curve_closed(s->curve) || s->o->extrapolate != L1S_EXTRAPOLATE_ERROR)
        return CLI_OK;
    int by_len = s->o->by == L1S_BY_ARCLENGTH;
    double lo = by_len ? 0 : l1s_curve_start(s->curve),
           hi = by_len ? a->total : l1s_curve_end(s->curve);
    for (size_t i = 0; i < n; i++)
        if (v[i] < lo || v[i] > hi) {
            char b1[32], b2[32], b3[32];
            cli_error_at(name, line[i], 1, "%s %s outside the curve's domain [%s, %s]",
                         by_len ? "arc length" : "parameter", cli_num(v[i], b1), cli_num(lo, b2),
                         cli_num(hi, b3));
            return CLI_INPUT;
        }
    return CLI_OK;
}

static int run_at(sampler *s, const arclen *a)
{
    const char *name;
    double *v;
    size_t *line, n;
    int rc = cli_values_read(s->o->at, &name, &v, &line, &n);
    if (rc != CLI_OK)
        return rc;
    int closed = l1s_curve_closed(s->curve), by_len = s->o->by == L1S_BY_ARCLENGTH;
    if ((rc = check_at_domain(s, a, name, v, line, n)) == CLI_OK)
        rc = begin(s, n);
    for (size_t k = 0; k < n && rc == CLI_OK; k += s->chunk) {
        size_t here = n - k < s->chunk ? n - k : s->chunk;
        for (size_t i = 0; i < here; i++) {
            double x = v[k + i];
            if (by_len) {
                s->len[i] = x;
                if (closed && a->total > 0)
                    x -= floor(x / a->total) * a->total;
                x = arclen_param(a, x);
            }
            s->t[i] = x;
        }
        rc = emit(s, here);
    }
    free(v);
    free(line);
    return rc;
}

/* Work buffers for a chunk of samples: as many rows as fit CHUNK_VALUES
 * doubles (wide rows: fewer), at least one. */
static int sampler_buffers(sampler *s)
{
    size_t width = ((size_t)s->nd + 1) * s->dim;
    s->chunk = CHUNK_VALUES / width;
    s->chunk = s->chunk < 1 ? 1 : s->chunk > CHUNK ? CHUNK : s->chunk;
    s->t = malloc(s->chunk * sizeof(double));
    s->out = malloc(s->chunk * width * sizeof(double));
    s->kappa = malloc(s->chunk * sizeof(double));
    s->len = malloc(s->chunk * sizeof(double));
    s->targ = malloc(s->chunk * sizeof(double));
    if (s->t && s->out && s->kappa && s->len && s->targ)
        return CLI_OK;
    cli_error("out of memory");
    return CLI_INTERNAL;
}

/* --derivs J <= 2K + 1, once K is known (a saved fit's header may give
 * it; the other cases were checked with the options). */
static int check_derivs(const cli_opts *o, const cli_data *dt)
{
    int K = dt->fitted ? dt->order : o->order;
    if (o->derivs <= 2 * K + 1)
        return CLI_OK;
    cli_error("--derivs: at most 2K+1 = %d for %s %d, got %d", 2 * K + 1,
              dt->fitted ? "the saved fit's order" : "--order", K, o->derivs);
    return CLI_INPUT;
}

static int sample_one(sampler *s, l1s_curve *curve);

/* --corners, --gaps: every piece sampled as a curve of its own (--count M:
 * M samples a piece; --step: from each piece's start), one table with a
 * last column "piece". */
static int sample_pieces(sampler *s)
{
    const cli_opts *o = s->o;
    if (o->mode == CLI_SAMPLE_AT) {
        cli_error("sample: --at with --corners or --gaps: parameters are per piece; use --count "
                  "or --step");
        return CLI_INPUT;
    }
    cli_pieces p;
    int rc = cli_fit_pieces(o, (cli_data *)s->dt, &p, s->prog);
    for (size_t k = 0; rc == CLI_OK && k < p.count; k++) {
        l1s_curve *curve = NULL;
        s->piece = (double)k;
        if ((rc = cli_piece_curve(o, &p, s->dt, k, &curve)) == CLI_OK)
            rc = sample_one(s, curve); /* frees the curve */
    }
    if (rc == CLI_OK)
        rc = cli_writer_end(&s->w);
    cli_progress_end(s->prog);
    if (rc == CLI_OK)
        cli_pieces_note(o, &p);
    cli_pieces_free(&p);
    return rc;
}

/* Fits the loaded data and writes the samples. */
static int sample_curve(sampler *s)
{
    const cli_opts *o = s->o;
    l1s_report rep;
    l1s_curve *curve = NULL;
    if (cli_cuts(o))
        return sample_pieces(s);
    int rc = cli_fit_curve(o, (cli_data *)s->dt, &curve, &rep, s->prog);
    if (rc != CLI_OK)
        return rc;
    if ((rc = sample_one(s, curve)) == CLI_OK)
        rc = cli_writer_end(&s->w);
    cli_progress_end(s->prog);
    return rc;
}

/* Writes the samples of one curve (and frees it); the table's end is the
 * caller's. */
static int sample_one(sampler *s, l1s_curve *curve)
{
    const cli_opts *o = s->o;
    arclen a = {0};
    int rc;
    s->curve = curve;
    (void)l1s_curve_set_extrapolate(curve, o->extrapolate);
    if (o->curvature && o->functional && s->nd < 2)
        s->nd = 2;
    if ((rc = sampler_buffers(s)) != CLI_OK)
        goto end;
    if (o->by == L1S_BY_ARCLENGTH && (rc = arclen_init(&a, curve)) != CLI_OK) {
        cli_error("sample: arc length failed");
        goto end;
    }
    rc = o->mode == CLI_SAMPLE_COUNT  ? run_count(s, &a)
         : o->mode == CLI_SAMPLE_STEP ? run_step(s, &a)
                                      : run_at(s, &a);
end:
    arclen_free(&a);
    free(s->t);
    free(s->out);
    free(s->kappa);
    free(s->len);
    free(s->targ);
    l1s_curve_free(curve);
    return rc;
}

/* The samples of the loaded data (cli_run_job). */
static int sample_job(const cli_opts *o, cli_out *out, cli_data *dt, cli_progress *prog, void *ctx)
{
    int rc = check_derivs(o, dt);
    if (rc != CLI_OK)
        return rc;
    sampler s = {.o = o,
                 .dim = dt->dim,
                 .nd = o->derivs,
                 .out_file = out,
                 .fmt = *(const cli_format *)ctx,
                 .dt = dt,
                 .threads = cli_threads(o),
                 .prog = prog,
                 .piece = -1};
    /* Before the fit: a --count that cannot fit where it goes. */
    if (o->mode == CLI_SAMPLE_COUNT && (rc = check_output_room(&s, o->count, "--count")) != CLI_OK)
        return rc;
    return sample_curve(&s);
}

int cli_cmd_sample(int argc, char **argv)
{
    cli_opts o;
    cli_opts_init(&o, "sample");
    int rc = cli_parse(CLI_CMD_SAMPLE, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_sample(), CLI_OK) : rc;
    cli_format fmt = cli_output_format(&o);
    if (fmt == CLI_FMT_AUTO)
        return CLI_INPUT;
    if ((rc = check_count_memory(&o)) != CLI_OK)
        return rc;
    return cli_run_job(&o, sample_job, &fmt);
}
