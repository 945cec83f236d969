/* SPDX-License-Identifier: BSD-3-Clause */
/* Help texts (standard output); the man page src/cli/l1spline.1 says more. */
#include <stdio.h>

#include "help.h"

void cli_help_main(void)
{
    fputs("Usage: l1spline COMMAND [OPTIONS] [INPUT | -]\n"
          "\n"
          "Local L1 C^k spline interpolation of large point sets: shape-preserving,\n"
          "no overshoot at steps, exact on flat and linear parts.\n"
          "\n"
          "Commands:\n"
          "  fit      derivatives D^1..D^K at every input point (streams from pipes)\n"
          "  sample   evaluate the spline: uniform samples, a step, or given parameters\n"
          "  plot     an SVG picture: data, spline, curvature comb, cubic spline\n"
          "  export   the spline for CAD: DXF SPLINE, SVG path, JSON or .npy B-spline\n"
          "  cut      where one coordinate equals a value (a plane cut): points, intervals\n"
          "  measure  arc length, integral of every coordinate, enclosed area\n"
          "  demo     fit a built-in 1,000,000-point 3D scan of a machined part\n"
          "  info     versions, the machine's topology, engines, methods, formats\n"
          "\n"
          "Options:\n"
          "  -h, --help     this help; 'l1spline COMMAND --help' for a command's\n"
          "  --version      program and library versions\n"
          "\n"
          "Formats: CSV (optional header row; comma, semicolon, tab or blank separated),\n"
          "NumPy .npy (float64 or float32, C order, 1-D or 2-D; written as float64) and\n"
          "raw little-endian float64 (--dim D values per record), chosen by the file's\n"
          "extension (.csv .npy .raw/.f64/.bin) or --input-format / --output-format;\n"
          "'-' is standard input or output. Errors: one line 'l1spline: FILE:LINE:COL:\n"
          "message' (binary input: 'FILE: record R, column C: message', from 0);\n"
          "exit status 0 ok, 1 internal failure, 2 bad input or usage.\n"
          "\n"
          "Examples:\n"
          "  l1spline fit --functional --order 2 -o derivs.csv data.csv\n"
          "  l1spline plot --order 2 --curvature --compare cubic -o path.svg path.npy\n",
          stdout);
}

#define FIT_OPTIONS                                                                                \
    "  --functional       rows are x, y1..ym (x strictly increasing); default:\n"                  \
    "                     parametric, columns are coordinates (chordal parameter u)\n"             \
    "  --order K          derivative order, 1 to 16 (default 1): a C^K spline\n"                   \
    "  --method M         local (default), global (Lavery's L1 C^1 cubic, order 1),\n"             \
    "                     global-c2 or global-two-step (L1 C^2 quintic, order 2):\n"               \
    "                     the global methods solve linear programs (GLPK), slowly\n"               \
    "  --closed           closed curve / periodic data. Parametric: the closing\n"                 \
    "                     repeat of the first point at the end is optional (fit\n"                 \
    "                     writes it as the last row either way, where the period\n"                \
    "                     ends); functional: the last row must repeat the first,\n"                \
    "                     one period on\n"                                                         \
    "  --frame local|axes parametric window frame (default local: rotation invariant)\n"           \
    "  --param P          parametric steps: chordal (default; the distance between\n"              \
    "                     points), centripetal (its square root) or uniform (1)\n"                 \
    "  --drop-duplicates  parametric: drop repeated consecutive points (a note on\n"               \
    "                     stderr counts them)\n"                                                   \
    "  --corners ANGLE    parametric: cut the curve at points turning by more than\n"              \
    "                     ANGLE degrees (0 to 180; 0: off); the pieces share the\n"                \
    "                     corner point (G0 there, C^K elsewhere), u continues\n"                   \
    "  --gaps nan|DIST    cut at rows holding a NaN (nan), and with DIST also where\n"             \
    "                     consecutive points (functional: x) are more than DIST\n"                 \
    "                     apart; every piece is fitted on its own, pieces of one\n"                \
    "                     point are skipped (a note on stderr counts them)\n"                      \
    "  --threads N        worker threads (default: physical cores or OMP_NUM_THREADS)\n"           \
    "  --engine E         auto, serial, batch or pipeline (same results, to the bit)\n"            \
    "  --pin              pipeline engine: pin its workers to distinct cores\n"                    \
    "  --input-format F   csv, npy or raw (default: by INPUT's extension; standard\n"              \
    "                     input: .npy by its magic, raw with --dim, else CSV)\n"                   \
    "  --dim D            raw input: D float64 values per record (the columns)\n"                  \
    "  -q, --quiet        no notes and no progress on standard error\n"                            \
    "  --progress         progress on standard error even when it is not a terminal\n"             \
    "                     (--quiet wins over it)\n"

void cli_help_fit(void)
{
    fputs("Usage: l1spline fit [OPTIONS] [INPUT | -]\n"
          "\n"
          "Fits the local L1 spline and writes, per input point, a row: the parameter\n"
          "(x, or chordal u), then for j = 0..K the columns of D^j (j = 0: the point\n"
          "itself). CSV numbers have 17 significant digits, so they read back exactly;\n"
          ".npy and raw output are the bits themselves. INPUT '-' or none: standard input.\n"
          "\n"
          "Streaming: an open parametric local fit read from a pipe (not a regular\n"
          "file), with any --engine, goes through the library's stream:\n"
          "rows are parsed as they arrive and each point is written as soon as it is\n"
          "final (2K points later), in bounded memory, with the batch fit's bits.\n"
          "Files, --functional, --closed and the global methods are fitted in batch.\n"
          "\n"
          "Pieces (--corners, --gaps): one row per input row and a last column 'piece'\n"
          "(0, 1, ...): a corner row twice (the end of one piece, the start of the\n"
          "next), a row in no piece (a NaN row, a piece of one point) as NaN with piece\n"
          "-1, after a gap u starts again at 0. Streams cut the same pieces.\n"
          "\n"
          "Options:\n" FIT_OPTIONS
          "  -o, --output OUT   write OUT atomically (default: standard output)\n"
          "  --output-format F  csv, npy or raw (default: by OUT's extension, else CSV)\n"
          "  --stream           stream whatever the input (open parametric, local only)\n"
          "  --no-stream        read the whole input first, whatever it is\n"
          "\n"
          "Examples:\n"
          "  l1spline fit --functional --order 2 data.csv > derivs.csv\n"
          "  l1spline fit --order 2 -o derivs.npy scan.npy\n"
          "  l1spline fit --order 2 --corners 30 --gaps nan part.csv > pieces.csv\n"
          "  generate | l1spline fit --dim 3 - | consume        (raw float64 in, CSV out)\n",
          stdout);
}

#define FROM_FIT_OPTIONS                                                                           \
    "  --from-fit         INPUT is a saved fit: the rows of 'l1spline fit' (the\n"                 \
    "                     parameter, then D^0..D^K), built into the spline as they\n"              \
    "                     are. A CSV whose header names a fit's columns (u, x..,\n"                \
    "                     d1_x.., .. dK_x..) is one without the flag; without a\n"                 \
    "                     header (.npy, raw) give --order K (raw: --dim is the\n"                  \
    "                     record, 1 + (K+1) d). --closed: the fit ends with its\n"                 \
    "                     closing repeat (fit writes it), --functional as for the\n"               \
    "                     fit; other fit options unused. A fit with a column\n"                    \
    "                     'piece' (--corners, --gaps) is refused: give the points\n"               \
    "  --no-from-fit      INPUT is points, whatever its header\n"

void cli_help_sample(void)
{
    fputs("Usage: l1spline sample [FIT OPTIONS] (--count M | --step S | --at FILE)\n"
          "                       [--by param|arclength] [--derivs J] [--curvature]\n"
          "                       [--extrapolate error|extend|clamp] [-o OUT] [INPUT | -]\n"
          "\n"
          "Builds the spline and writes rows: the parameter, the position, the\n"
          "derivatives 1..J, with --curvature the curvature and, with --by arclength,\n"
          "last, the column 'arclength': the arc length from the start at which the\n"
          "sample was placed (CSV, .npy or raw).\n"
          "\n"
          "The spline comes from the points, or from a saved fit (the output of\n"
          "'l1spline fit', in any format) without fitting again, to the same bits.\n"
          "\n"
          "Sampling:\n"
          "  --count M          M samples from start to end (closed curves: end excluded)\n"
          "  --step S           every S from the start (in arc length with --by arclength:\n"
          "                     at arc lengths 0, S, 2S, .. up to the length, exactly\n"
          "                     these in the arclength column)\n"
          "  --at FILE          at the values in FILE, one a line (parameters, or arc\n"
          "                     lengths with --by arclength); '-' for standard input\n"
          "  --by param|arclength  uniform in the parameter (default) or in arc length\n"
          "  --derivs J         derivatives 1..J as well (J <= 2K+1; default 0)\n"
          "  --curvature        a curvature column (functional: of the graph (x, y(x)))\n"
          "  --extrapolate error|extend|clamp  --at parameters outside an open curve:\n"
          "                     an error (default), the end polynomials continued, or\n"
          "                     the end point with derivatives and curvature 0\n"
          "  -o, --output OUT   write OUT atomically (default: standard output)\n"
          "  --output-format F  csv, npy or raw (default: by OUT's extension, else CSV)\n"
          /* the saved fit */
          FROM_FIT_OPTIONS "\n"
          "With --corners or --gaps every piece is sampled as a curve of its own\n"
          "(--count: M samples a piece; --step: from each piece's start; no --at),\n"
          "in one table with a last column 'piece'.\n"
          "\n",
          stdout);
    fputs("Fit options:\n" FIT_OPTIONS "\n"
          "Examples:\n"
          "  l1spline sample --order 2 --count 1000 --by arclength --curvature path.csv\n"
          "  l1spline fit --order 2 -o fit.csv path.csv        (fit once)\n"
          "  l1spline sample --step 0.1 --by arclength fit.csv (then sample, plot, ...)\n",
          stdout);
}

void cli_help_plot(void)
{
    fputs("Usage: l1spline plot [FIT OPTIONS] [--curvature] [--compare cubic|global]\n"
          "                     [--plane xy|xz|yz] [--zoom X0,X1,Y0,Y1] [--title T]\n"
          "                     [--xlabel X] [--ylabel Y] [-o OUT.svg] [INPUT | -]\n"
          "\n"
          "Fits the spline and draws a self-contained SVG: the data points, the curve,\n"
          "axes, a legend and a title stating the order and the point count. Large\n"
          "inputs are drawn from a decimated sampling (at most 4000 vertices a curve\n"
          "and 2500 data markers), so the file stays small.\n"
          "\n"
          "Options:\n"
          "  --curvature        curvature combs: teeth along the outward normal, of length\n"
          "                     proportional to the curvature of the curve as drawn; the\n"
          "                     90th percentile of |curvature| is a tooth of 4.5 % of the\n"
          "                     plot area's smaller side, teeth are clipped at three\n"
          "                     times that, at most 800 teeth (the legend says what a\n"
          "                     tooth means)\n"
          "  --compare cubic    also the natural cubic spline through the same points\n"
          "                     (periodic with --closed), on the same parameters\n"
          "  --compare global   also the global L1 spline (C^1 for order 1, else C^2);\n"
          "                     both: --compare cubic,global\n"
          "  --plane P          parametric curves in 3 or more dimensions: the coordinates\n"
          "                     drawn, xy (default), xz or yz\n"
          "  --zoom X0,X1,Y0,Y1 draw exactly this window (in data units); with equal\n"
          "                     scales the plot area takes the window's shape, blank around\n"
          "  --title T          the title (default: the method, order and point count)\n"
          "  --xlabel X, --ylabel Y  the axis labels (default: the column names)\n"
          "  -o, --output OUT   write OUT atomically (default: standard output)\n",
          stdout);
    fputs(FROM_FIT_OPTIONS
          "Functional data draw the first value column against x; curves in the plane\n"
          "and in space are drawn with equal scales on both axes. With --corners or\n"
          "--gaps the pieces are drawn (without --curvature and --compare).\n"
          "\n",
          stdout);
    fputs("Fit options:\n" FIT_OPTIONS "\n"
          "Example:\n"
          "  l1spline plot --order 2 --curvature --compare cubic -o outline.svg outline.csv\n",
          stdout);
}

void cli_help_demo(void)
{
    fputs("Usage: l1spline demo [--out DIR] [--points N] [--order K] [--threads N]\n"
          "                     [--engine E] [--pin] [--quiet | --progress]\n"
          "\n"
          "Generates a deterministic 3D scan of a machined part (default 1,000,000\n"
          "points along the outline of a stepped plate: straight edges, circular arcs,\n"
          "a notch, a chamfer, steps and sharp corners), fits it with the local L1\n"
          "spline (default order 2: C^2 quintic), samples it, and writes into DIR\n"
          "(default ./l1spline-demo, created): fit.npy, samples.npy, overview.svg,\n"
          "corner.svg (a corner, beside the natural cubic spline) and corners.svg (the\n"
          "same corner uncut and cut by fit --corners 30). Prints the time and\n"
          "throughput of every stage and shape checks measured on both splines: how\n"
          "many straight runs stay straight, and the largest deviation at corners,\n"
          "also with the fit cut at its corners.\n"
          "\n"
          "Options:\n"
          "  -o, --out DIR      the output directory (default l1spline-demo)\n"
          "  --points N         points of the scan (at least 5000; default 1000000)\n"
          "  --order K          the order (default 2)\n"
          "  --threads N, --engine E, --pin   as for fit\n"
          "  -q, --quiet        no progress;  --progress: progress even off a terminal\n"
          "\n"
          "Example:\n"
          "  l1spline demo --out /tmp/demo\n",
          stdout);
}

void cli_help_info(void)
{
    fputs("Usage: l1spline info\n"
          "\n"
          "Prints the program and library versions, the machine as hwloc sees it\n"
          "(packages, cores, caches, the allowed cpuset, the default thread count),\n"
          "the engines, whether the global methods were built in, and the formats.\n"
          "\n"
          "Example:\n"
          "  l1spline info\n",
          stdout);
}

void cli_help_export(void)
{
    fputs("Usage: l1spline export [FIT OPTIONS] [--export-format dxf|svg|json|npy]\n"
          "                       [--svg-tolerance T] -o OUT [INPUT | -]\n"
          "\n"
          "Fits the spline and writes it, by OUT's extension or --export-format:\n"
          "  .dxf   ASCII DXF (AC1015) with one SPLINE entity: the clamped B-spline of\n"
          "         degree 2K+1 (end knots 2K+2 times, interior knots K+1 times) and\n"
          "         its control points; curves in 2-D (planar, z = 0) or 3-D\n"
          "  .svg   a path of a plane curve: at order 1 its segments as exact cubic\n"
          "         Beziers; at order K >= 2 every segment split into 2^k equal pieces,\n"
          "         each the cubic with the curve's position and tangent at its ends,\n"
          "         k the least for which every piece is within T of the curve at 7\n"
          "         points (a note on stderr says how many pieces); the curve's own\n"
          "         coordinates, scaled by the group's transform to a view about 1000\n"
          "         wide, or beyond single precision (1e30, 1e-30, offsets of 2^20\n"
          "         sizes) in a local frame that a comment states\n"
          "  .json  {\"degree\", \"dim\", \"closed\", \"functional\", \"knots\",\n"
          "         \"control_points\"}\n"
          "  .npy   one float64 vector: degree, dim, closed, nknots, nctrl, the knots,\n"
          "         then the control points row by row\n"
          "Functional fits (--functional) are written as their graph (x, y1..ym): x's\n"
          "control points are the Greville abscissae. Closed curves: the B-spline over\n"
          "one period, its first control point equal to its last. With --corners or\n"
          "--gaps: .dxf holds a SPLINE entity a piece, .json the object {\"format\":\n"
          "\"l1spline-bspline-pieces\", \"pieces\": [...]}, one B-spline a piece, in\n"
          "order (.svg and .npy hold one curve: refused).\n"
          "\n"
          "Options:\n"
          "  -o, --output OUT   write OUT atomically ('-': standard output, with\n"
          "                     --export-format)\n"
          "  --export-format F  dxf, svg, json or npy (default: by OUT's extension)\n"
          "  --svg-tolerance T  order >= 2: the SVG cubics' distance to the curve\n"
          "                     (default 1e-6 of the control points' bounding box;\n"
          "                     beyond each coordinate's rounding, 8 ulps)\n"
          "\n" FROM_FIT_OPTIONS "\n",
          stdout);
    fputs("Fit options:\n" FIT_OPTIONS "\n"
          "Example:\n"
          "  l1spline export --order 2 -o part.dxf scan.csv\n",
          stdout);
}

void cli_help_cut(void)
{
    fputs("Usage: l1spline cut [FIT OPTIONS] --coord NAME --value V [--output-format F]\n"
          "                    [-o OUT] [INPUT | -]\n"
          "\n"
          "Fits the spline and writes every parameter where coordinate NAME equals V\n"
          "(a plane cut), solved exactly on the Bernstein coefficients, in parameter\n"
          "order: rows kind (0: the curve crosses or touches at t0 = t1; 1: it lies\n"
          "on the plane over [t0, t1]), t0, t1, the position at t0, the position at\n"
          "t1 (CSV, .npy or raw). Tangent touches and roots at knots are one row;\n"
          "on a closed curve an interval through the seam comes last, t1 > end.\n"
          "\n"
          "Options:\n"
          "  --coord NAME       the coordinate: a column name (x, y, z, a header name)\n"
          "                     or its index from 0\n"
          "  --value V          the plane's value\n"
          "  -o, --output OUT   write OUT atomically (default: standard output)\n"
          "  --output-format F  csv, npy or raw (default: by OUT's extension, else CSV)\n"
          "\n" FROM_FIT_OPTIONS "\n",
          stdout);
    fputs("Fit options:\n" FIT_OPTIONS "\n"
          "Example:\n"
          "  l1spline cut --order 2 --coord z --value 0.5 scan.csv\n",
          stdout);
}

void cli_help_measure(void)
{
    fputs("Usage: l1spline measure [FIT OPTIONS] [--from T0] [--to T1] [-o OUT] [INPUT | -]\n"
          "\n"
          "Fits the spline and writes lines 'quantity,value': the domain (start, end),\n"
          "the interval measured (from, to; default the whole domain), the arc length\n"
          "over it (parametric curves, to 1e-12 relative), the integral over it of\n"
          "every coordinate in the parameter (integral_NAME, exact on the Bernstein\n"
          "coefficients) and, for a closed plane curve, the signed enclosed area\n"
          "(counter-clockwise positive; of the whole curve, whatever the interval).\n"
          "\n"
          "Options:\n"
          "  --from T0, --to T1 the interval (inside the domain of an open curve)\n"
          "  -o, --output OUT   write OUT atomically (default: standard output)\n"
          "\n" FROM_FIT_OPTIONS "\n",
          stdout);
    fputs("Fit options:\n" FIT_OPTIONS "\n"
          "Example:\n"
          "  l1spline measure --closed --order 2 outline.csv\n",
          stdout);
}
