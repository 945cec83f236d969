/* SPDX-License-Identifier: BSD-3-Clause */
/* The subcommands' options: defaults, parsing (getopt_long over one table
 * per subcommand), and the library options they give. A new option is a
 * member here, an entry in its command's table in opts.c (with a setter:
 * set_flag and set_string serve plain members) and a line of help. */
#ifndef L1S_CLI_OPTS_H
#define L1S_CLI_OPTS_H

#include <stddef.h>

#include "l1spline/l1spline.h"

#include "diag.h"
#include "method.h"

enum cli_mode { CLI_SAMPLE_NONE = 0, CLI_SAMPLE_COUNT, CLI_SAMPLE_STEP, CLI_SAMPLE_AT };

enum { CLI_COMPARE_CUBIC = 1, CLI_COMPARE_GLOBAL = 2 };

typedef struct cli_opts {
    const char *command; /* "fit", "sample", ...: names the command in messages */
    int functional;
    int order;
    int order_set;
    int closed;
    l1s_frame frame;
    int frame_set;
    l1s_param param; /* --param: parametric steps (default chordal) */
    int param_set;
    int drop_duplicates;
    l1s_engine engine;
    int engine_set;
    int threads; /* 0: the library's default */
    int pin;
    cli_method_id method;
    int quiet;
    int progress;       /* --progress: show it even when stderr is not a terminal */
    int stream;         /* fit: 1 --stream, -1 --no-stream, 0 decide */
    const char *output; /* NULL: standard output */
    const char *input;  /* NULL or "-": standard input */
    cli_format in_fmt, out_fmt;
    size_t dim; /* --dim: values per raw record (0: not given) */
    /* sample */
    enum cli_mode mode;
    int modes; /* how many of --count, --step, --at were given */
    size_t count;
    double step;
    const char *at;
    l1s_sample_by by;
    int derivs;
    int curvature; /* sample: a column; plot: the comb */
    int from_fit;  /* sample, plot: 1 --from-fit, -1 --no-from-fit (and fit:
                      points only), 0 a saved fit when its CSV header says so */
    /* plot */
    int compare;  /* CLI_COMPARE_* bits */
    int plane[2]; /* coordinate indices drawn (parametric, d >= 3) */
    int plane_set;
    int zoom_set;
    double zoom[4]; /* x0, x1, y0, y1 */
    const char *title;
    const char *xlabel, *ylabel; /* axis labels (default: the column names) */
    /* demo */
    size_t points;
    const char *outdir;
    /* sample: outside an open curve's domain */
    l1s_extrapolate extrapolate;
    /* export */
    int export_fmt;       /* CLI_EXPORT_* (0: by the output's extension) */
    double svg_tolerance; /* 0: 1e-6 of the data's bounding-box diagonal */
    /* cut */
    const char *coord; /* a column name or a 0-based index */
    double value;
    int value_set;
    /* measure */
    double from, to;
    int from_set, to_set;
    /* pieces (fit, sample, plot): --corners ANGLE (degrees, 0 = off) and
     * --gaps nan|DISTANCE (l1s_gaps) */
    double corners;
    int gaps;
    double gap_distance;
} cli_opts;

/* export formats */
enum { CLI_EXPORT_AUTO = 0, CLI_EXPORT_DXF, CLI_EXPORT_SVG, CLI_EXPORT_JSON, CLI_EXPORT_NPY };

/* 1 if --corners or --gaps cut the input into pieces (src/cli/pieces.h). */
int cli_cuts(const cli_opts *o);

/* Option sets accepted by each command. */
enum {
    CLI_CMD_FIT = 1,
    CLI_CMD_SAMPLE = 2,
    CLI_CMD_DEMO = 4,
    CLI_CMD_PLOT = 8,
    CLI_CMD_EXPORT = 16,
    CLI_CMD_CUT = 32,
    CLI_CMD_MEASURE = 64
};

/* Defaults of a command's options. */
void cli_opts_init(cli_opts *o, const char *command);

/* Parses argv[1..] of a subcommand into *o. Returns CLI_OK, CLI_INPUT (after
 * printing the message) or -1 when --help was asked (help not printed). */
int cli_parse(int cmd, int argc, char **argv, cli_opts *o);

/* Fills library options from the parsed ones. */
void cli_lib_options(const cli_opts *o, l1s_options *lib);

/* The formatting thread count: --threads, else the library's default. */
int cli_threads(const cli_opts *o);

/* The name of a method as the command line spells it. */
const char *cli_method_name(cli_method_id m);

#endif
