/* Help texts (standard output); the man page src/cli/l1spline.1 says more. */
#include <stdio.h>

#include "cli.h"

void cli_help_main(void)
{
    fputs("Usage: l1spline COMMAND [OPTIONS] [INPUT | -]\n"
          "\n"
          "Local L1 C^k spline interpolation of large point sets: shape-preserving,\n"
          "no overshoot at steps, exact on flat and linear parts.\n"
          "\n"
          "Commands:\n"
          "  fit      derivatives D^1..D^K at every input point (CSV out)\n"
          "  sample   evaluate the spline: uniform samples, a step, or given parameters\n"
          "  demo     fit a built-in 1,000,000-point signal and print shape checks\n"
          "  info     library version and engines\n"
          "\n"
          "Options:\n"
          "  -h, --help     this help; 'l1spline COMMAND --help' for a command's\n"
          "  --version      program and library versions\n"
          "\n"
          "Input: CSV, one row per point (optional header row; comma, semicolon, tab\n"
          "or blank separated). Errors: one line 'l1spline: FILE:LINE:COL: message';\n"
          "exit status 0 ok, 1 internal failure, 2 bad input or usage.\n"
          "\n"
          "Example:\n"
          "  l1spline fit --functional --order 2 -o derivs.csv data.csv\n",
          stdout);
}

#define FIT_OPTIONS                                                                                \
    "  --functional       rows are x, y1..ym (x strictly increasing); default:\n"                  \
    "                     parametric, columns are coordinates (chordal parameter u)\n"             \
    "  --order K          derivative order, 1 to 16 (default 1): a C^K spline\n"                   \
    "  --closed           closed curve / periodic data (functional: the last row\n"                \
    "                     must repeat the first, one period on)\n"                                 \
    "  --frame local|axes parametric window frame (default local: rotation invariant)\n"           \
    "  --drop-duplicates  parametric: drop repeated consecutive points (note on stderr)\n"         \
    "  --threads N        worker threads (default: physical cores or OMP_NUM_THREADS)\n"           \
    "  --engine E         auto, serial, batch or pipeline (same results, to the bit)\n"            \
    "  -o, --output OUT   write OUT atomically (default: standard output)\n"                       \
    "  -q, --quiet        no notes on standard error\n"

void cli_help_fit(void)
{
    fputs("Usage: l1spline fit [OPTIONS] [INPUT | -]\n"
          "\n"
          "Fits the local L1 spline and writes, per input point, a CSV row: the\n"
          "parameter (x, or chordal u), then for j = 0..K the columns of D^j (j = 0:\n"
          "the point itself). Numbers have 17 significant digits, so they read back\n"
          "exactly. INPUT '-' or none: standard input.\n"
          "\n"
          "Options:\n" FIT_OPTIONS "\n"
          "Examples:\n"
          "  l1spline fit --functional --order 2 data.csv > derivs.csv\n"
          "  l1spline fit --closed --drop-duplicates -o d.csv outline.csv\n",
          stdout);
}

void cli_help_sample(void)
{
    fputs("Usage: l1spline sample [FIT OPTIONS] (--count M | --step S | --at FILE)\n"
          "                       [--by param|arclength] [--derivs J] [--curvature]\n"
          "                       [-o OUT] [INPUT | -]\n"
          "\n"
          "Builds the spline and writes CSV rows: the parameter, the position, the\n"
          "derivatives 1..J and, with --curvature, the curvature.\n"
          "\n"
          "Sampling:\n"
          "  --count M          M samples from start to end (closed curves: end excluded)\n"
          "  --step S           every S from the start (in arc length with --by arclength)\n"
          "  --at FILE          at the values in FILE, one a line (parameters, or arc\n"
          "                     lengths with --by arclength); '-' for standard input\n"
          "  --by param|arclength  uniform in the parameter (default) or in arc length\n"
          "  --derivs J         derivatives 1..J as well (J <= 2K+1; default 0)\n"
          "  --curvature        a curvature column (functional: of the graph (x, y(x)))\n"
          "\n"
          "Fit options:\n" FIT_OPTIONS "\n"
          "Example:\n"
          "  l1spline sample --order 2 --count 1000 --by arclength --curvature path.csv\n",
          stdout);
}

void cli_help_demo(void)
{
    fputs("Usage: l1spline demo [--points N] [--order K] [--threads N] [--engine E]\n"
          "\n"
          "Generates a deterministic functional signal (default 1,000,000 points) of\n"
          "plateaus, steps, ramps and corners, fits it (default K = 2) and prints the\n"
          "time, the throughput and shape checks computed from the result: the largest\n"
          "overshoot around steps, and how many interior plateau and ramp points have\n"
          "exactly the data's derivatives.\n"
          "\n"
          "Example:\n"
          "  l1spline demo --engine pipeline\n",
          stdout);
}

void cli_help_info(void)
{
    fputs("Usage: l1spline info\n"
          "\n"
          "Prints the library version and the available engines.\n"
          "\n"
          "Example:\n"
          "  l1spline info\n",
          stdout);
}
