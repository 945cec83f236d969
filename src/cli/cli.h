/*
 * The command-line program's internal interface: diagnostics, argument
 * parsing, CSV input, atomic buffered output and the subcommands.
 * Conventions: functions that can fail print their own one-line diagnostic
 * and return an exit status (CLI_OK, CLI_INPUT for bad input or usage,
 * CLI_INTERNAL for allocation and I/O failures).
 */
#ifndef L1S_CLI_H
#define L1S_CLI_H

#include <stddef.h>

#include "l1spline/l1spline.h"

#ifndef L1S_VERSION_STRING
#define L1S_VERSION_STRING "unknown"
#endif

enum { CLI_OK = 0, CLI_INTERNAL = 1, CLI_INPUT = 2 };

/* ---- diag.c: every diagnostic is one line on stderr ---- */

/* "l1spline: message". */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* "l1spline: FILE:LINE:COL: message". */
void cli_error_at(const char *file, size_t line, size_t col, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* The shortest of %.15g, %.16g, %.17g that reads back as v (for messages). */
const char *cli_num(double v, char buf[32]);
/* Copies a field's text for a message: at most ~40 printable characters. */
const char *cli_token(const char *s, size_t len, char buf[64]);
/* num.c: strtod's result for s (and its end), faster on plain decimals. */
double cli_strtod(const char *s, char **end);
/* num.c: v as printf's "%.17g" would write it, into buf (32 bytes, not
 * NUL-terminated); returns the length. Thread-safe. */
size_t cli_fmt17(double v, char *buf);

/* Monotonic clock in seconds. */
double cli_now(void);

/* ---- opts.c ---- */

enum cli_mode { CLI_SAMPLE_NONE = 0, CLI_SAMPLE_COUNT, CLI_SAMPLE_STEP, CLI_SAMPLE_AT };

typedef struct cli_opts {
    const char *command; /* "fit", "sample", "demo": names the command in messages */
    int functional;
    int order;
    int closed;
    l1s_frame frame;
    int frame_set;
    int drop_duplicates;
    l1s_engine engine;
    int threads; /* 0: the library's default */
    int quiet;
    const char *output; /* NULL: standard output */
    const char *input;  /* NULL or "-": standard input */
    /* sample */
    enum cli_mode mode;
    int modes; /* how many of --count, --step, --at were given */
    size_t count;
    double step;
    const char *at;
    l1s_sample_by by;
    int derivs;
    int curvature;
    /* demo */
    size_t points;
} cli_opts;

/* Option sets accepted by each command. */
enum { CLI_CMD_FIT = 1, CLI_CMD_SAMPLE = 2, CLI_CMD_DEMO = 4 };

/* Parses argv[1..] of a subcommand into *o. Returns CLI_OK, CLI_INPUT (after
 * printing the message) or -1 when --help was asked (help printed). */
int cli_parse(int cmd, int argc, char **argv, cli_opts *o);

/* Fills library options from the parsed ones. */
void cli_lib_options(const cli_opts *o, l1s_options *lib);

/* ---- help.c ---- */

void cli_help_main(void);
void cli_help_fit(void);
void cli_help_sample(void);
void cli_help_demo(void);
void cli_help_info(void);

/* ---- csv.c ---- */

typedef struct cli_table {
    const char *name;   /* path, or "<stdin>": the FILE of diagnostics */
    size_t rows;        /* data rows */
    size_t cols;        /* fields per row */
    double *v;          /* rows x cols, row-major */
    size_t *line;       /* 1-based input line of every data row */
    char **names;       /* cols header names, or NULL without a header row */
    size_t header_line; /* 0 without a header */
    size_t lines;       /* number of lines in the input */
} cli_table;

/* Reads a whole CSV input (path NULL or "-": standard input). */
int cli_table_read(const char *path, cli_table *t);
void cli_table_free(cli_table *t);

/* Reads one number per line (blank lines and # comments skipped), e.g. the
 * parameters of sample --at. *line receives every value's 1-based line. */
int cli_values_read(const char *path, const char **name, double **v, size_t **line, size_t *n);

/* ---- out.c: buffered output, atomic when writing to a file ---- */

typedef struct cli_out cli_out;

/* path NULL or "-": standard output. Else a temporary file next to path,
 * renamed over path by cli_out_commit. An unwritable path is CLI_INPUT. */
int cli_out_open(cli_out **out, const char *path);
void cli_out_str(cli_out *o, const char *s);
/* Flushes, closes and renames. Frees o whatever happens. */
int cli_out_commit(cli_out *o);
/* Discards: closes and removes the temporary file. NULL-safe. */
void cli_out_abort(cli_out *o);

/* Fills vals[0..ncols) with the values of row r; called from several
 * threads at once, so it must only read shared data. */
typedef void (*cli_row_fn)(const void *ctx, size_t r, double *vals);

/* Writes rows [0, nrows) as %.17g, comma separated, one line each; the
 * formatting runs on up to `threads` threads, the output order is kept. */
int cli_out_rows(cli_out *o, size_t nrows, size_t ncols, cli_row_fn fn, const void *ctx,
                 int threads);

/* Writes one header line: names joined by commas, quoted where needed. */
void cli_out_header(cli_out *o, size_t n, const char *const *names);

/* ---- data.c: from a table to the library, and errors back to lines ---- */

typedef struct cli_data {
    cli_table t;
    size_t n;     /* points */
    size_t dim;   /* m (functional) or d (parametric) */
    double *x;    /* functional: n abscissae; else NULL */
    double *y;    /* n x dim: values (functional) or points */
    char **names; /* 1 + dim column names: parameter (x or u), then values */
} cli_data;

/* Reads the input of o and checks its shape (columns, point count). */
int cli_data_load(const cli_opts *o, cli_data *data);
void cli_data_free(cli_data *data);

/* Prints the diagnostic of a failed fit, mapped to the input line, and
 * returns the exit status. */
int cli_fit_failed(const cli_opts *o, const cli_data *data, l1s_status st, const l1s_report *rep);

/* Writes the header row: the parameter's name, the value columns, then
 * dJ_NAME for J = 1..derivs, then "curvature" if asked. */
int cli_data_header(cli_out *out, const cli_data *dt, int derivs, int curvature);

/* The formatting thread count: --threads, else the library's default. */
int cli_threads(const cli_opts *o);

/* ---- commands ---- */

int cli_cmd_fit(int argc, char **argv);
int cli_cmd_sample(int argc, char **argv);
int cli_cmd_demo(int argc, char **argv);
int cli_cmd_info(int argc, char **argv);

#endif
