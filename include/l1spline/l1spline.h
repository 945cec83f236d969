/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline: local L1 C^k spline interpolation of large point sets.
 *
 * The method is that of Eric Nyiri, Olivier Gibaru and Philippe Auquiert,
 * "Fast L^k_1 C^k polynomial spline interpolation algorithm with
 * shape-preserving properties", Computer Aided Geometric Design 28(1), 2011,
 * pp. 65-74; docs/method.md in the source tree states it as implemented. For
 * every point the five-point window around it is solved exactly for the
 * derivative that minimises the L1 norm of the second derivative of the C1
 * cubic Hermite interpolant; iterating the method on the derivatives K times
 * gives a C^K spline of degree 2K+1. Lines are reproduced, plateaus of three
 * or more points stay flat and straight runs of a curve (chordal parameters)
 * stay straight; monotone data are not kept monotone in general (README.md,
 * "What the method guarantees").
 *
 * Conventions used by every call below:
 *  - Arrays are caller-owned, row-major `double`. A set of n points in R^d is
 *    n x d: point i, coordinate c is at [i * d + c].
 *  - Derivative output of a fit is K blocks of n x d, block j-1 holding D^j
 *    (j = 1..K): D^j of point i, coordinate c is at [(j-1)*n*d + i*d + c].
 *  - Every fallible call returns an l1s_status. On failure, outputs are
 *    unspecified (but never written out of bounds) and, where a report is
 *    passed, report->index names the first offending point (0-based; for
 *    L1S_ERR_TOO_FEW it holds the number of usable points).
 *  - Inputs and outputs must not overlap. Inputs are only read during the
 *    call; nothing is retained unless a call says it copies.
 *  - The library never prints, never aborts and never exits.
 *  - Thread safety: every function is reentrant. A curve is immutable after
 *    it is built (but for l1s_curve_length_tol and
 *    l1s_curve_set_extrapolate), so any number of threads may evaluate one
 *    curve at once.
 *    A stream must be used by one thread at a time. Fits may use worker
 *    threads (options.engine, options.threads): pipeline workers are joined
 *    before the call returns; the batch engine's OpenMP team stays in
 *    libgomp's pool, as OpenMP does.
 *  - hwloc is loaded once per process for the default thread count; a
 *    broken OS topology can make hwloc itself print a warning on stderr
 *    (set HWLOC_HIDE_ERRORS=1 to silence it).
 */
#ifndef L1SPLINE_L1SPLINE_H
#define L1SPLINE_L1SPLINE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define L1S_VERSION_MAJOR 0
#define L1S_VERSION_MINOR 2
#define L1S_VERSION_PATCH 0
/* "MAJOR.MINOR.PATCH" of the header a program was compiled with (compare
 * with l1s_version_string(), the library it runs with). */
#define L1S_VERSION_STR_(x) #x
#define L1S_VERSION_XSTR_(x) L1S_VERSION_STR_(x)
#define L1S_VERSION_STRING                                                                         \
    L1S_VERSION_XSTR_(L1S_VERSION_MAJOR)                                                           \
    "." L1S_VERSION_XSTR_(L1S_VERSION_MINOR) "." L1S_VERSION_XSTR_(L1S_VERSION_PATCH)

#if defined(L1S_BUILDING) && defined(__GNUC__)
#define L1S_API __attribute__((visibility("default")))
#else
#define L1S_API
#endif

/* The library's version as "MAJOR.MINOR.PATCH". Static storage. */
L1S_API const char *l1s_version_string(void);

/* Highest supported derivative order K. */
#define L1S_MAX_ORDER 16

/* Status of every fallible call. */
typedef enum l1s_status {
    L1S_OK = 0,
    L1S_ERR_NULL,           /* a required pointer argument is NULL */
    L1S_ERR_TOO_FEW,        /* too few points (open: n >= 2; closed: 2 distinct) */
    L1S_ERR_DIM,            /* dimension or column count is 0 */
    L1S_ERR_ORDER,          /* order K outside 1..L1S_MAX_ORDER */
    L1S_ERR_NOT_FINITE,     /* a NaN or an infinity in the input */
    L1S_ERR_NOT_INCREASING, /* abscissae / parameters not strictly increasing */
    L1S_ERR_DUPLICATE,      /* two consecutive equal points (parametric) */
    L1S_ERR_PERIOD,         /* closed functional data: last row != first row */
    L1S_ERR_OVERFLOW,       /* n * d * (K + 1) doubles do not fit in size_t bytes */
    L1S_ERR_NOMEM,          /* an allocation failed */
    L1S_ERR_DOMAIN,         /* evaluation outside [u_1, u_n] of an open curve */
    L1S_ERR_ARG,            /* another argument is out of range */
    L1S_ERR_CALLBACK,       /* a user callback returned non-zero */
    L1S_ERR_STATE,          /* call not allowed in the object's state */
    L1S_ERR_THREAD,         /* a thread could not be created */
    L1S_ERR_SOLVER,         /* another method's solver (l1spline_global.h:
                               the LP solver) did not reach an optimum */
    L1S_ERR_UNSUPPORTED     /* the feature was not built in */
} l1s_status;

/* A short English sentence for a status (static storage, never NULL). */
L1S_API const char *l1s_status_message(l1s_status status);

/* How each window of a parametric curve is oriented before the univariate
 * method runs per coordinate. */
typedef enum l1s_frame {
    L1S_FRAME_LOCAL = 0, /* orthonormal frame of the window's own points
                            (rotation invariant; README "Design") */
    L1S_FRAME_AXES = 1   /* the raw axes: the paper's coordinate-wise method */
} l1s_frame;

/* How chordal-type parameters step from one point to the next (u = NULL in
 * l1s_fit_curve and the curve and stream calls): the step is |P[i+1]-P[i]|
 * to the power 1, 1/2 or 0. Straight runs stay straight under each
 * (README, "Design"). */
typedef enum l1s_param {
    L1S_PARAM_CHORDAL = 0,     /* the chord length (default) */
    L1S_PARAM_CENTRIPETAL = 1, /* the square root of the chord length */
    L1S_PARAM_UNIFORM = 2      /* 1 per step */
} l1s_param;

/* Which engine computes the derivatives. All give bit-identical results. */
typedef enum l1s_engine {
    L1S_ENGINE_AUTO = 0,    /* batch when built with OpenMP, else serial */
    L1S_ENGINE_SERIAL = 1,  /* the single-threaded reference */
    L1S_ENGINE_BATCH = 2,   /* OpenMP team over chunks of windows */
    L1S_ENGINE_PIPELINE = 3 /* task pipeline, one stage per order */
} l1s_engine;

/* Options of a fit. Always initialise with l1s_options_init, then change the
 * fields you need: fields may be added at the end in later versions. The
 * library reads only the first struct_size bytes (fields beyond them take
 * their defaults), so a program built against an older header keeps
 * working. */
typedef struct l1s_options {
    size_t struct_size;  /* sizeof(l1s_options); set by l1s_options_init */
    int order;           /* K >= 1: derivatives D^1..D^K (default 1) */
    int closed;          /* non-zero: closed curve / periodic data (default 0) */
    l1s_frame frame;     /* parametric only (default L1S_FRAME_LOCAL) */
    int drop_duplicates; /* parametric: drop repeated consecutive points
                            instead of failing with L1S_ERR_DUPLICATE */
    l1s_engine engine;   /* default L1S_ENGINE_AUTO */
    int threads;         /* worker threads; 0 = default (physical cores,
                            or OMP_NUM_THREADS when set) */
    size_t chunk;        /* windows per task; 0 = default */
    int pin;             /* pipeline: pin workers to distinct cores */
    l1s_param param;     /* parametric, u = NULL: the parameter step
                            (default L1S_PARAM_CHORDAL) */
    /* Pieces (l1s_split_pieces, l1s_fit_piece, streams; the whole-input fits
     * l1s_fit_* and l1s_curve_fit* ignore these three fields): */
    double corner_angle; /* radians in [0, pi]: a point whose turning angle
                            exceeds it is a corner; 0 = no corners
                            (default). Parametric data only */
    int gaps;            /* l1s_gaps: where the input is cut (default
                            L1S_GAPS_NONE) */
    double gap_distance; /* L1S_GAPS_DISTANCE: cut where consecutive points
                            are further apart than this (> 0, finite) */
} l1s_options;

/* Dropouts: how l1s_split_pieces cuts the input (options->gaps). A row holding a
 * NaN is a gap row under both cutting modes: it belongs to no piece. */
typedef enum l1s_gaps {
    L1S_GAPS_NONE = 0,    /* no gaps: a NaN is L1S_ERR_NOT_FINITE */
    L1S_GAPS_NAN = 1,     /* cut at rows holding a NaN */
    L1S_GAPS_DISTANCE = 2 /* NaN rows, and between consecutive points
                             further apart than options->gap_distance
                             (curves: the Euclidean distance; functional
                             data: the step of x) */
} l1s_gaps;

/* Fills *options with the defaults documented above. NULL-safe. */
L1S_API void l1s_options_init(l1s_options *options);

/* The caller's options as every fit reads them: *out gets the defaults for
 * NULL and for the fields beyond options->struct_size, then the ranges are
 * checked: L1S_OK, L1S_ERR_ORDER, L1S_ERR_ARG (L1S_ERR_NULL for out NULL).
 * For layers built on the library (bindings, distributed drivers) that
 * must refuse exactly what a fit refuses. */
L1S_API l1s_status l1s_options_check(const l1s_options *options, l1s_options *out);

/* What a fit tells back besides its status. */
typedef struct l1s_report {
    size_t index;   /* first offending point (0-based) on failure; else 0 */
    size_t column;  /* offending coordinate / column where it applies */
    size_t points;  /* rows written (n minus dropped points) */
    size_t dropped; /* consecutive duplicates dropped (drop_duplicates) */
} l1s_report;

/*
 * Functional data: abscissae x (n, strictly increasing) and values y (n x m,
 * row-major, every column independent). Writes D^1..D^K of every column into
 * deriv (K blocks of n x m; see the conventions above). With options->closed
 * the data are one period: y's last row must equal its first (period
 * x[n-1] - x[0]), and windows wrap around. options may be NULL (defaults);
 * report may be NULL.
 * Errors: L1S_ERR_NULL, _TOO_FEW (n < 2; closed: n < 3), _DIM (m == 0),
 * _ORDER, _NOT_FINITE, _NOT_INCREASING, _PERIOD, _OVERFLOW, _NOMEM, _THREAD.
 */
L1S_API l1s_status l1s_fit_functional(size_t n, size_t m, const double *x, const double *y,
                                      const l1s_options *options, double *deriv,
                                      l1s_report *report);

/*
 * Parametric curve through points (n x d). Parameters: u = NULL for chordal
 * parameters (u_0 = 0, u_{i+1} = u_i + |P_{i+1} - P_i|; options->param
 * chooses the step: the chord, its square root, or 1), else the caller's n
 * strictly increasing values. u_out (n, may be NULL) receives the parameters
 * used; deriv receives D^1..D^K (K blocks of n x d). With drop_duplicates,
 * report->points rows are written, compacted, and the blocks are of
 * report->points x d. Closed curves: the closing segment joins the last point
 * to the first; a last point equal to the first is the closing repeat: its
 * row gets the first point's derivatives and u_out[n-1] is the period end.
 * With the caller's u, a closed curve must end with the closing repeat (its
 * parameter is where the period ends), else L1S_ERR_PERIOD at index n-1.
 * Equal consecutive points are allowed with the caller's u (du > 0).
 * Errors: as l1s_fit_functional, plus L1S_ERR_DUPLICATE (with the index of
 * the second of the two equal points).
 */
L1S_API l1s_status l1s_fit_curve(size_t n, size_t d, const double *points, const double *u,
                                 const l1s_options *options, double *u_out, double *deriv,
                                 l1s_report *report);

/* The rows of points (n x d) that l1s_fit_curve with chordal parameters
 * keeps: every row but a repeat of its predecessor (with
 * options->drop_duplicates; without it a repeat is L1S_ERR_DUPLICATE and
 * every row is kept). kept (n entries) receives the input indices of the
 * kept rows in order, *count their number (report->points of the fit; for
 * a closed curve the closing repeat, when present, is among them). So a
 * caller can pair the fit's output rows with its input rows. */
L1S_API l1s_status l1s_kept_rows(size_t n, size_t d, const double *points,
                                 const l1s_options *options, size_t *kept, size_t *count);

/* ---------------------------------------------------------------------- */
/* Pieces: sharp corners and dropouts                                      */

/*
 * The input cut into pieces that are fitted on their own (README, "After
 * the fit"). Two kinds of cut:
 *  - Corners (options->corner_angle > 0, curves only). The turning angle at
 *    point i is the angle in [0, pi] between P_i - P_{i-1} and P_{i+1} - P_i,
 *    computed as 2 atan2(|a - b|, |a + b|) of the two unit vectors. Repeated
 *    points: a repeat is never a corner, and the angle at the first row of a
 *    run of repeats takes P_{i+1} as the next row different from P_i. A point
 *    is a corner when both neighbours exist in its piece (not the first or
 *    last row of an open input, no gap next to it) and its angle exceeds
 *    corner_angle. A corner row ends one piece and starts the next: the two
 *    pieces share it (G0 there, C^K inside each piece).
 *  - Gaps (options->gaps): a NaN row belongs to no piece; with
 *    L1S_GAPS_DISTANCE consecutive rows further apart than gap_distance
 *    are cut apart too. Infinities stay L1S_ERR_NOT_FINITE.
 * A piece with fewer than 2 distinct points is skipped: its rows belong to
 * no piece and are counted in *skipped (without drop_duplicates a repeated
 * point is still L1S_ERR_DUPLICATE, as in a fit). Closed curves: the rows
 * wrap (the closing repeat, a last row equal to the first, is not a row of
 * its own); without any cut the whole input is one closed piece, with one
 * it becomes open pieces from cut to cut, and the piece through the seam
 * lists rows first .. N-1, 0, 1, ... (N: rows without the closing repeat).
 * Functional data: gaps only (a NaN in x or in y; x steps longer than
 * gap_distance); corners are L1S_ERR_ARG, and so are cuts of closed data.
 */
typedef struct l1s_piece {
    size_t first; /* input row of the piece's first point */
    size_t count; /* its rows (>= 2): first, first + 1, ..., modulo N for a
                     piece of a closed curve through the seam */
    int closed;   /* 1: the whole closed input, uncut (count = n) */
    int corner;   /* 1: the piece starts at a corner it shares with the
                     piece before it (closed input: the last piece for the
                     first) */
} l1s_piece;

/*
 * Cuts points (n x d; functional data: x and y, n x m, through
 * l1s_split_pieces_functional) into pieces by options->corner_angle and ->gaps.
 * *count receives the number of pieces, written to pieces when they fit
 * (*count <= capacity; pieces may be NULL with capacity 0, so a first call
 * sizes the array; at most n pieces). The pieces come in input
 * order (closed: by first row, the piece through the seam last). *skipped
 * (may be NULL) receives the number of rows in no piece, NaN rows included.
 * Without cutting options the whole input is one piece. Errors:
 * L1S_ERR_NULL, _DIM, _ORDER, _ARG (options; corners of functional data;
 * cuts of closed functional data), _NOT_FINITE (an infinity, or a NaN
 * without gaps: report->index its row), _DUPLICATE (without
 * drop_duplicates; the second of the two rows), _TOO_FEW (no piece of 2
 * distinct points; also n < 2). The rows of a piece are not checked
 * further (functional x increasing, say): its fit does that. report may
 * be NULL. O(n), no allocation.
 */
L1S_API l1s_status l1s_split_pieces(size_t n, size_t d, const double *points,
                                    const l1s_options *options, size_t capacity, l1s_piece *pieces,
                                    size_t *count, size_t *skipped, l1s_report *report);
L1S_API l1s_status l1s_split_pieces_functional(size_t n, size_t m, const double *x, const double *y,
                                               const l1s_options *options, size_t capacity,
                                               l1s_piece *pieces, size_t *count, size_t *skipped,
                                               l1s_report *report);

/*
 * Fits one piece of points (n x d, as l1s_split_pieces cut them with the same
 * options): its rows gathered in order and fitted by l1s_fit_curve with the
 * parameters of options->param, so D^1..D^K are bit-identical to fitting the
 * piece's rows as an array of their own (with any engine and thread count).
 * Parameters: u_out[k] = u0 + v_k, v the piece's own (v_0 = 0). Pass u0 = 0
 * for the first piece and a piece after a gap, and the previous piece's last
 * u_out for a piece that starts at a corner (piece->corner), so the whole is
 * one parametrised G0 curve (the stream does exactly this). u_out (may be
 * NULL) and deriv (K blocks of rows x d) hold report->points rows
 * (piece->count minus dropped duplicates); report->index of an error is an
 * input row. Errors: those of l1s_fit_curve, and L1S_ERR_ARG (a piece
 * outside the input, or u0 not finite).
 */
L1S_API l1s_status l1s_fit_piece(size_t n, size_t d, const double *points, const l1s_piece *piece,
                                 double u0, const l1s_options *options, double *u_out,
                                 double *deriv, l1s_report *report);

/* ---------------------------------------------------------------------- */
/* Other derivative methods over the same front end                        */

/* The sequence a fit's front end hands to a derivative method, after
 * validation, duplicate dropping, parameters and closing: n knots of
 * dimension d (closed: without the closing repeat) and their steps. */
typedef struct l1s_sequence {
    size_t n;         /* knots, >= 2 */
    size_t d;         /* coordinates per knot */
    const double *du; /* parameter steps, all > 0 and finite: du[i] from knot
                         i to knot i + 1; n - 1 of them, closed n (du[n-1]
                         from the last knot back to the first) */
    int closed;       /* the knots close up */
    l1s_frame frame;  /* options->frame (functional data: L1S_FRAME_AXES) */
} l1s_sequence;

/* A derivative method: writes D^1..D^order of the sequence whose D^0 is
 * values (seq->n x seq->d) into deriv (order blocks of seq->n x seq->d).
 * On failure it returns the status and may set report->index (a knot) and
 * report->column; report may be NULL. ctx is the caller's. */
typedef l1s_status (*l1s_method_fn)(void *ctx, const l1s_sequence *seq, const double *values,
                                    int order, double *deriv, l1s_report *report);

/* l1s_fit_functional and l1s_fit_curve with another derivative method in
 * place of the local one (NULL: the local method): the same validation,
 * errors, parameters, duplicates, closing and output layout. Knot indices a
 * method reports are turned into input rows. The optional global L1
 * baseline (l1spline_global.h) is such a method. */
L1S_API l1s_status l1s_fit_functional_with(size_t n, size_t m, const double *x, const double *y,
                                           const l1s_options *options, l1s_method_fn method,
                                           void *ctx, double *deriv, l1s_report *report);
L1S_API l1s_status l1s_fit_curve_with(size_t n, size_t d, const double *points, const double *u,
                                      const l1s_options *options, l1s_method_fn method, void *ctx,
                                      double *u_out, double *deriv, l1s_report *report);

/* ---------------------------------------------------------------------- */
/* The spline object                                                       */

/* An immutable piecewise polynomial of degree 2K+1 in R^d, Hermite on every
 * segment [u_i, u_{i+1}] (and, closed, on the closing segment). */
typedef struct l1s_curve l1s_curve;

/* Fits points like l1s_fit_curve and builds the spline. *out receives a new
 * curve (free with l1s_curve_free) or NULL on failure. */
L1S_API l1s_status l1s_curve_fit(l1s_curve **out, size_t n, size_t d, const double *points,
                                 const double *u, const l1s_options *options, l1s_report *report);

/* Fits functional data like l1s_fit_functional and builds the spline
 * x -> y (dimension m). */
L1S_API l1s_status l1s_curve_fit_functional(l1s_curve **out, size_t n, size_t m, const double *x,
                                            const double *y, const l1s_options *options,
                                            l1s_report *report);

/* The two above with another derivative method (see l1s_method_fn; NULL is
 * the local method). */
L1S_API l1s_status l1s_curve_fit_with(l1s_curve **out, size_t n, size_t d, const double *points,
                                      const double *u, const l1s_options *options,
                                      l1s_method_fn method, void *ctx, l1s_report *report);
L1S_API l1s_status l1s_curve_fit_functional_with(l1s_curve **out, size_t n, size_t m,
                                                 const double *x, const double *y,
                                                 const l1s_options *options, l1s_method_fn method,
                                                 void *ctx, l1s_report *report);

/* Builds a curve from given Hermite data: n knots u (strictly increasing),
 * derivs = K+1 blocks of n x d holding D^0 (the points) .. D^K. Closed: the
 * closing segment runs from knot n-1 to knot 0 over [u[n-1], period_end]
 * with period_end > u[n-1]; ignored when closed == 0. Data are copied. */
L1S_API l1s_status l1s_curve_from_derivs(l1s_curve **out, size_t n, size_t d, int order, int closed,
                                         const double *u, double period_end, const double *derivs);

/* Frees a curve. NULL-safe. */
L1S_API void l1s_curve_free(l1s_curve *curve);

/* Accessors. knots: n distinct points; closed curves have n segments. */
L1S_API size_t l1s_curve_knots(const l1s_curve *curve);
L1S_API size_t l1s_curve_dim(const l1s_curve *curve);
L1S_API int l1s_curve_order(const l1s_curve *curve);
L1S_API int l1s_curve_closed(const l1s_curve *curve);
/* Parameter domain [start, end]; closed: end = start + period. */
L1S_API double l1s_curve_start(const l1s_curve *curve);
L1S_API double l1s_curve_end(const l1s_curve *curve);
/* The knots' parameters (n values), owned by the curve and valid until
 * l1s_curve_free. Accessors return 0 / NULL / NaN for a NULL curve. */
L1S_API const double *l1s_curve_params(const l1s_curve *curve);
/* D^j at the knots (n x d, owned by the curve), j = 0..K; NULL otherwise. */
L1S_API const double *l1s_curve_derivs(const l1s_curve *curve, int j);

/*
 * Evaluates position and derivatives 1..nderiv (nderiv <= 2K+1; those above
 * K are the polynomial's own and are not continuous at knots) at count
 * parameters t. out: count blocks of (nderiv + 1) x d: derivative j of
 * coordinate c at t[k] is out[(k*(nderiv+1) + j)*d + c].
 * Outside the domain: open curves fail with L1S_ERR_DOMAIN (bad_index, if
 * not NULL, gets the first such k) unless l1s_curve_set_extrapolate chose
 * another rule; closed curves wrap modulo the period. A t that is NaN or
 * infinite fails with L1S_ERR_DOMAIN whatever the rule.
 * Safe to call from several threads on one curve.
 *
 * Threads (this call and l1s_curve_curvature, l1s_curve_length,
 * l1s_curve_sample, l1s_curve_param_at_length, and the building calls
 * above): large requests (a few thousand points or segments) run on an
 * OpenMP team of l1s_default_threads() workers (OMP_NUM_THREADS when set).
 * Every output is a pure function of the curve and its own argument: the
 * results are the same bits for every thread count.
 *
 * Scale: the stored segments carry their own power-of-two exponents, so
 * scaling a curve's points (and parameters) by 2^k scales positions by 2^k,
 * derivative j by 2^(k(1-j)) (2^k when the parameters are not scaled),
 * curvature by 2^-k and lengths by 2^k, exactly, wherever the results and
 * the knot data are normal doubles; coordinates near 1e308 whose
 * differences overflow, subnormal data and orders up to 16 at 1e21 work.
 * A result whose magnitude exceeds DBL_MAX is reported as +-inf, one below
 * DBL_MIN is rounded to a subnormal or zero; no NaN arises from finite
 * curves.
 */
L1S_API l1s_status l1s_curve_eval(const l1s_curve *curve, size_t count, const double *t, int nderiv,
                                  double *out, size_t *bad_index);

/* Curvature at count parameters: d = 2 signed (counter-clockwise positive),
 * d = 1 zero, d >= 3 unsigned (Gram determinant). Where the tangent is
 * exactly zero the curvature is reported as 0; a tiny but nonzero tangent
 * gives the true (large, possibly infinite) curvature. Domain policy as
 * l1s_curve_eval. */
L1S_API l1s_status l1s_curve_curvature(const l1s_curve *curve, size_t count, const double *t,
                                       double *kappa, size_t *bad_index);

/* What l1s_curve_eval and l1s_curve_curvature give at a finite t outside
 * [start, end] of an open curve (closed curves wrap; the rule is kept but
 * has no effect). Everything else (integrals, lengths, solving, sampling)
 * keeps to the domain. */
typedef enum l1s_extrapolate {
    L1S_EXTRAPOLATE_ERROR = 0,  /* L1S_ERR_DOMAIN (the default) */
    L1S_EXTRAPOLATE_EXTEND = 1, /* the end segment's polynomial continued
                                   (SciPy's extrapolate=True): position and
                                   every derivative, curvature from them */
    L1S_EXTRAPOLATE_CLAMP = 2   /* the end point; every derivative and the
                                   curvature 0 (the curve at the clamped
                                   parameter, held still: numpy.interp's
                                   rule, the derivatives of p(clamp(t))) */
} l1s_extrapolate;

/* Sets the extrapolation rule of a curve (a new curve has
 * L1S_EXTRAPOLATE_ERROR; l1s_curve_antiderivative's result too). Like
 * l1s_curve_length_tol this changes the curve: not while other threads use
 * it. Errors: L1S_ERR_NULL, L1S_ERR_ARG (not one of the three). */
L1S_API l1s_status l1s_curve_set_extrapolate(l1s_curve *curve, l1s_extrapolate mode);

/* The curve's extrapolation rule (L1S_EXTRAPOLATE_ERROR for NULL). */
L1S_API l1s_extrapolate l1s_curve_extrapolate(const l1s_curve *curve);

/* Arc length between t0 <= t1 (both inside the domain; closed curves: t1 -
 * t0 may exceed the period), with a relative accuracy of the curve's length
 * tolerance (1e-12 by default; l1s_curve_length_tol). Adaptive
 * Gauss-Kronrod quadrature of the speed; exact (to rounding) on 1-D curves
 * and on segments where one coordinate moves. Spans of more than 64
 * segments build the curve's table of segment lengths on first use (kept
 * until l1s_curve_free, 40 bytes a segment), so later calls cost a sum. A
 * length above DBL_MAX is +inf. */
L1S_API l1s_status l1s_curve_length(const l1s_curve *curve, double t0, double t1, double *length);

/* Sets the relative accuracy of l1s_curve_length, l1s_curve_sample (by arc
 * length) and l1s_curve_param_at_length: rel_tol in [1e-15, 1e-2] (values
 * outside are clamped; 0 restores the default 1e-12). The time of a length
 * grows slowly as the tolerance tightens (README, "Arc length": on a rough
 * 3-D curve about 1.8 x from 1e-8 to 1e-12 and 1.6 x again to 1e-15).
 * This is the one call that changes a curve: do not call it while other
 * threads use the curve. Errors: L1S_ERR_NULL, L1S_ERR_ARG (negative or not
 * finite). */
L1S_API l1s_status l1s_curve_length_tol(l1s_curve *curve, double rel_tol);

/* Parameters t[k] at arc lengths s[k] measured from the curve's start
 * (count values, any order). Open curves: s outside [0, total length] fails
 * with L1S_ERR_DOMAIN (bad_index, if not NULL, gets the first such k);
 * closed curves wrap modulo the total length. The arc length at t[k]
 * matches s[k] to the length tolerance times the total length (1e-12 by
 * default). Where the curve stops (zero speed over an interval) any
 * parameter of the stop may be returned. Builds the length table on first
 * use (see l1s_curve_length). */
L1S_API l1s_status l1s_curve_param_at_length(const l1s_curve *curve, size_t count, const double *s,
                                             double *t, size_t *bad_index);

typedef enum l1s_sample_by {
    L1S_BY_PARAM = 0,    /* uniform in the parameter */
    L1S_BY_ARCLENGTH = 1 /* uniform in arc length */
} l1s_sample_by;

/* count >= 2 parameters from start to end inclusive (closed curves: end
 * excluded, count >= 1), uniform in parameter or in arc length (the arc
 * lengths match their targets to 1e-10 of the total length or better: to
 * the length tolerance, 1e-12 by default). */
L1S_API l1s_status l1s_curve_sample(const l1s_curve *curve, size_t count, l1s_sample_by by,
                                    double *t_out);

/* ---------------------------------------------------------------------- */
/* Queries and export                                                      */

/* One solution of l1s_curve_solve: a point (t0 == t1) or an interval
 * [t0, t1] on which the coordinate equals the value. */
typedef enum l1s_root_kind {
    L1S_ROOT_POINT = 0,   /* an isolated root t0 == t1 */
    L1S_ROOT_INTERVAL = 1 /* the curve lies on the value over [t0, t1] */
} l1s_root_kind;

typedef struct l1s_root {
    double t0, t1;
    l1s_root_kind kind;
} l1s_root;

/*
 * All parameters t where coordinate coord (< d) of the curve equals value,
 * in parameter order: Bernstein root isolation on every segment (sign
 * changes of the control points, de Casteljau subdivision), then a
 * safeguarded Newton / bisection polish. Sets *count to the number of
 * results and writes them to roots when they fit (*count <= capacity;
 * otherwise the array's contents are partial); roots may be NULL when
 * capacity is 0, so a first call with capacity 0 sizes the array. The call
 * costs O(segments + roots) either way.
 * Multiplicities: a tangent touch or a root of higher multiplicity is
 * reported once; a root at a knot is reported once; a segment, or a run of
 * segments, on the value is one interval. Closed curves: roots in [start,
 * end), the closing segment included; an interval through the seam ends
 * past the end (t1 > end) and comes last.
 * Precision: a simple root is the parameter at which the segment's
 * polynomial changes sign, to about one unit of roundoff of the local
 * variable (a few ulps of t); a root of multiplicity m is located to where
 * the polynomial is within rounding of the value (|t - t*| about
 * (eps / |p^(m)|)^(1/m)). A segment lies on the value when all its control
 * points are within 16 (2K+1) eps of it, relative to the magnitudes of the
 * value and the points; inside a segment, values within 16 (2K+1) eps of
 * the segment's own variation count as equal.
 * Errors: L1S_ERR_NULL, L1S_ERR_ARG (coord >= d), L1S_ERR_NOT_FINITE.
 */
L1S_API l1s_status l1s_curve_solve(const l1s_curve *curve, size_t coord, double value,
                                   size_t capacity, l1s_root *roots, size_t *count);

/* The integral over [t0, t1] of every coordinate in t (out: d values),
 * exact on the Bernstein coefficients (the integral of a segment is its
 * length times the mean of its control points; partial segments by the
 * Bernstein antiderivative), summed with compensation. t1 < t0 gives the
 * negative. Open curves: both inside the domain (else L1S_ERR_DOMAIN);
 * closed curves: any t, whole periods included. O(segments spanned).
 * L1S_ERR_NOT_FINITE: a bound is not finite, or an integral exceeds the
 * range of double (then out's values are unspecified). */
L1S_API l1s_status l1s_curve_integral(const l1s_curve *curve, double t0, double t1, double *out);

/* The antiderivative in t of every coordinate, from the curve's start, as a
 * new curve of order K + 1 on the same knots (it represents the degree
 * 2K + 2 pieces exactly): D^0 the integrals at the knots, D^j the curve's
 * D^(j-1). Closed curves give an open curve over one period with the knot
 * of the start repeated at the end (n + 1 knots). K = 16 gives
 * L1S_ERR_ORDER; integrals beyond the range of double L1S_ERR_NOT_FINITE.
 * Free with l1s_curve_free. */
L1S_API l1s_status l1s_curve_antiderivative(const l1s_curve *curve, l1s_curve **out);

/* The signed area (counter-clockwise positive) enclosed by a closed planar
 * curve (d = 2), (1/2) of the integral of x dy - y dx over one period,
 * exact on products of Bernstein polynomials. Errors: L1S_ERR_NULL,
 * L1S_ERR_DIM (d != 2), L1S_ERR_STATE (an open curve), L1S_ERR_NOT_FINITE
 * (the area exceeds the range of double). */
L1S_API l1s_status l1s_curve_area(const l1s_curve *curve, double *area);

/* The 2K + 2 Bernstein (Bezier) control points of segment seg (< the
 * segment count: n - 1 open, n closed) in R^d, (2K + 2) x d, for the
 * segment's own parameter [u_seg, u_seg+1] (the end point is knot seg + 1's,
 * or knot 0's for the closing segment). Errors: L1S_ERR_NULL, L1S_ERR_ARG. */
L1S_API l1s_status l1s_curve_bezier(const l1s_curve *curve, size_t seg, double *ctrl);

/*
 * The curve as a clamped B-spline of degree 2K + 1: the end knots repeated
 * 2K + 2 times, every interior knot K + 1 times (C^K there), so
 * *nknots = 2 (2K + 2) + (segments - 1)(K + 1) and *nctrl = (segments + 1)
 * (K + 1) control points in R^d (row-major, *nctrl x d). The same curve:
 * de Boor on these agrees with l1s_curve_eval to rounding. Closed curves:
 * the open B-spline over one period [start, end], the closing segment
 * included, its first control point equal to its last. With knots and ctrl
 * both NULL only the sizes are set; else both arrays must hold them.
 * Control points by blossoming (README, Design). O(n). Errors:
 * L1S_ERR_NULL, L1S_ERR_OVERFLOW.
 */
L1S_API l1s_status l1s_curve_bspline(const l1s_curve *curve, double *knots, size_t *nknots,
                                     double *ctrl, size_t *nctrl);

/* ---------------------------------------------------------------------- */
/* Streams                                                                 */

/* Receives one finished point: its index (0-based, in order: the number of
 * earlier calls), parameter u and derivs = D^0..D^K ((K+1) x d, valid only
 * during the call). Return 0 to go on, non-zero to stop the stream with
 * L1S_ERR_CALLBACK. Called from the thread that pushes or finishes, never
 * concurrently; it must not call the stream's functions but
 * l1s_stream_current. With pieces (options->corner_angle or ->gaps), a
 * corner is delivered twice (last point of one piece, first of the next)
 * and a row in no piece (a NaN row, the point of a piece of one distinct
 * point) is delivered in its place in input order with derivs = NULL and
 * u = NaN, so every input row but a dropped duplicate is seen. */
typedef int (*l1s_point_fn)(void *user, size_t index, double u, const double *derivs);

typedef struct l1s_stream l1s_stream;

/* Creates a stream of open parametric points in R^d (chordal parameters,
 * options->closed must be 0; order, frame, drop_duplicates, corner_angle
 * and gaps apply: the stream cuts the pieces of l1s_split_pieces as the
 * points arrive and delivers the bits of l1s_fit_piece on each, its u0 as
 * documented there; a piece ends, and its last points arrive, when the
 * gap after it or the point after its corner is pushed). A
 * point from index 2 on is final once 2K further points have arrived
 * (points 0 and 1 come from the first window, with point 2); memory is
 * O(K^2 d) whatever the length of the stream. The stream runs on the pushing
 * thread and starts no threads (engine, threads, chunk and pin are ignored).
 * Errors: L1S_ERR_NULL, _DIM, _ORDER, _ARG (closed), _NOMEM. */
L1S_API l1s_status l1s_stream_create(l1s_stream **out, size_t d, const l1s_options *options,
                                     l1s_point_fn callback, void *user);

/* Pushes count points (count x d; copied, the array may be reused at once).
 * Finished points are delivered through the callback before the call
 * returns or in later calls. Errors: L1S_ERR_NOT_FINITE, L1S_ERR_DUPLICATE,
 * L1S_ERR_NOT_INCREASING (a chord lost next to a huge parameter;
 * l1s_stream_error_index names the point), L1S_ERR_CALLBACK, L1S_ERR_STATE
 * after finish or from inside the callback. After a failure every later
 * call returns the same status. */
L1S_API l1s_status l1s_stream_push(l1s_stream *stream, size_t count, const double *points);

/* Ends the input and delivers the remaining points. With pieces, fails
 * with L1S_ERR_TOO_FEW when no piece had 2 distinct points. */
L1S_API l1s_status l1s_stream_finish(l1s_stream *stream);

/* From inside the callback: the piece of the point being delivered
 * (0-based, in order; SIZE_MAX for a row in no piece) and its input row
 * (0-based over the whole stream). Either pointer may be NULL. Errors:
 * L1S_ERR_NULL, L1S_ERR_STATE (not inside the callback). */
L1S_API l1s_status l1s_stream_current(const l1s_stream *stream, size_t *piece, size_t *row);

/* Index of the offending point after a failure (0-based, counted over the
 * whole stream), else the number of points pushed. */
L1S_API size_t l1s_stream_error_index(const l1s_stream *stream);

/* Frees a stream. NULL-safe. */
L1S_API void l1s_stream_free(l1s_stream *stream);

/* ---------------------------------------------------------------------- */
/* Machine                                                                 */

/* Default thread count: OMP_NUM_THREADS when set and valid, else the number
 * of physical cores in the process's allowed cpuset (hwloc), at least 1. */
L1S_API int l1s_default_threads(void);

/* What this build of the library has. */
typedef enum l1s_feature {
    L1S_FEATURE_OPENMP = 1,   /* the batch engine (L1S_ENGINE_BATCH) */
    L1S_FEATURE_PIPELINE = 2, /* the task pipeline (L1S_ENGINE_PIPELINE) */
    L1S_FEATURE_HWLOC = 3     /* topology-aware defaults and pinning */
} l1s_feature;

/* 1 if the feature is built in and usable, else 0 (unknown features: 0). */
L1S_API int l1s_has_feature(l1s_feature feature);

/* A multi-line, human-readable summary of the machine as the library sees
 * it (packages, cores, PUs, caches, the allowed cpuset, the default thread
 * count and where it comes from, the engines), written into buf like
 * snprintf (NUL-terminated, truncated to size bytes; buf may be NULL when
 * size is 0). Returns the length of the whole summary, without the NUL. */
L1S_API size_t l1s_topology_summary(char *buf, size_t size);

/* ---------------------------------------------------------------------- */
/* Block fit: one contiguous piece of a longer sequence                    */

/*
 * The building block of distributed and out-of-core fits (the MPI component,
 * file-chunk loops, Dask): a block of n consecutive points of a sequence,
 * given with `left` halo points before it and `right` after it, in one
 * array of left + n + right rows. deriv (K blocks of n x d, as a fit's)
 * receives D^1..D^K of the block's own n points, bit-identical to the same
 * rows of l1s_fit_curve / l1s_fit_functional on the whole sequence with the
 * same options (any engine, thread count or chunk size).
 *
 * flags tell which sides are true ends of an open sequence:
 * L1S_BLOCK_FIRST: the array's first row is the sequence's first point;
 * L1S_BLOCK_LAST: its last row is the sequence's last point. Any other side
 * is a cut and needs at least 2K halo points; near a true end one more rule
 * applies, because the first and last two points take their derivatives
 * from the end window: with L1S_BLOCK_FIRST and left + n < 3 the right side
 * needs 2K + 3 - (left + n) points, and with L1S_BLOCK_LAST and n + right
 * < 3 the left side 2K + 3 - (n + right) (L1S_BLOCK_HALO gives the bound
 * that always suffices). A closed sequence has no ends: pass flags 0 and
 * the halos wrapped around (for a curve of few knots they repeat knots).
 * options->closed is then irrelevant to the block fit and may be either.
 *
 * Steps: du (left + n + right - 1 values, du[i] from row i to row i + 1,
 * all finite and > 0) are the sequence's parameter steps: differences of
 * the abscissae or caller parameters, and across a closed wrap the closing
 * step (x[N-1] - x[N-2] of periodic functional data, whose last row repeats
 * the first). Required for functional data; for a curve, du = NULL means
 * the steps of options->param (chordal by default), computed as l1s_steps
 * does.
 *
 * Indices in the report count rows of the array, from its first halo row.
 * n = 0 is allowed (nothing is written). Duplicates are never dropped here
 * (drop_duplicates is ignored: drop them before cutting the sequence).
 * Errors: L1S_ERR_NULL, _DIM (d == 0), _ORDER, _ARG (a halo too short for
 * its side, ends with options->closed, other options out of range), _TOO_FEW (both
 * ends and fewer than 2 rows), _OVERFLOW, _NOT_FINITE (a point, a step, or
 * a derivative), _NOT_INCREASING (a step not > 0), _DUPLICATE (du NULL:
 * two equal consecutive points; index of the second), _NOMEM, _THREAD.
 */
#define L1S_BLOCK_FIRST 1u
#define L1S_BLOCK_LAST 2u
/* Halo points per side that satisfy every rule above for order K. */
#define L1S_BLOCK_HALO(K) (2 * (size_t)(K) + 2)

L1S_API l1s_status l1s_fit_block_curve(size_t left, size_t n, size_t right, size_t d,
                                       const double *points, const double *du, unsigned flags,
                                       const l1s_options *options, double *deriv,
                                       l1s_report *report);

/* Functional data (values y, rows of m columns; du required): the AXES
 * frame, as l1s_fit_functional. */
L1S_API l1s_status l1s_fit_block_functional(size_t left, size_t n, size_t right, size_t m,
                                            const double *du, const double *y, unsigned flags,
                                            const l1s_options *options, double *deriv,
                                            l1s_report *report);

/* The steps of options->param exactly as every fit computes them: du[i] =
 * |P[i+1] - P[i]| (chordal), its square root (centripetal) or 1 (uniform),
 * for i < n - 1 (points n x d). Distributed drivers sum them for the
 * parameters u, which stay the sequential sums u_0 = 0, u_{i+1} = u_i + du_i
 * of the whole fit. NULL-safe (does nothing). */
L1S_API void l1s_steps(size_t n, size_t d, const double *points, l1s_param param, double *du);

#ifdef __cplusplus
}
#endif

#endif /* L1SPLINE_L1SPLINE_H */
