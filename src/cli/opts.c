/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Argument parsing of the subcommands: getopt_long over one option table
 * per subcommand. Long and short forms, "--name value" and "--name=value",
 * grouped short flags, "--" ends the options. Long names must be spelled in
 * full: getopt_long's unambiguous prefixes are refused, so that a new
 * option can never change what an existing command line means.
 */
#include <errno.h>
#include <getopt.h> /* getopt_long: glibc declares it without _GNU_SOURCE */
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "opts.h"

#include "diag.h"

typedef struct cli_optdef cli_optdef;

/* Stores the value of one option (val is NULL for an option without one);
 * returns CLI_OK, CLI_INPUT after printing why, or -1 for --help. */
typedef int (*opt_set_fn)(cli_opts *o, const cli_optdef *d, const char *val);

struct cli_optdef {
    const char *name; /* long form, without "--" */
    int shrt;         /* short form, or 0 */
    int has_arg;      /* no_argument or required_argument */
    opt_set_fn set;
    size_t field; /* set_flag, set_string: offsetof the cli_opts member written */
    int value;    /* set_flag: the value written */
};

typedef struct cli_choice {
    const char *word;
    int value;
} cli_choice;

static int bad_value(const cli_optdef *d, const char *what, const char *val)
{
    cli_error("--%s: expected %s, got '%s'", d->name, what, val);
    return CLI_INPUT;
}

/* The index of val among the words of choices (NULL-terminated), or -1
 * after the message "expected 'a', 'b' or 'c'". */
static int choose(const cli_optdef *d, const cli_choice *choices, const char *val)
{
    size_t n = 0;
    for (; choices[n].word; n++)
        if (strcmp(val, choices[n].word) == 0)
            return (int)n;
    char what[256];
    size_t k = 0;
    for (size_t i = 0; i < n && k < sizeof what; i++)
        k += (size_t)snprintf(what + k, sizeof what - k, "%s'%s'",
                              i == 0       ? ""
                              : i + 1 == n ? " or "
                                           : ", ",
                              choices[i].word);
    bad_value(d, what, val);
    return -1;
}

/* Decimal integer in [lo, hi], the whole string. */
static int parse_long(const char *s, long long lo, long long hi, long long *out)
{
    if (!*s)
        return 0;
    errno = 0;
    char *end;
    long long v = strtoll(s, &end, 10);
    if (*end || errno == ERANGE || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

/* ---- setters shared by several options ---- */

static int set_help(cli_opts *o, const cli_optdef *d, const char *val)
{
    (void)o, (void)d, (void)val;
    return -1;
}

static int set_flag(cli_opts *o, const cli_optdef *d, const char *val)
{
    (void)val;
    *(int *)(void *)((char *)o + d->field) = d->value;
    return CLI_OK;
}

static int set_string(cli_opts *o, const cli_optdef *d, const char *val)
{
    *(const char **)(void *)((char *)o + d->field) = val;
    return CLI_OK;
}

static int set_format(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const cli_choice formats[] = {
        {"csv", CLI_FMT_CSV}, {"npy", CLI_FMT_NPY}, {"raw", CLI_FMT_RAW}, {NULL, 0}};
    int i = choose(d, formats, val);
    if (i < 0)
        return CLI_INPUT;
    *(cli_format *)(void *)((char *)o + d->field) = (cli_format)formats[i].value;
    return CLI_OK;
}

/* ---- setters of one option each ---- */

static const cli_choice methods[] = {{"local", CLI_METHOD_LOCAL},
                                     {"global", CLI_METHOD_GLOBAL_C1},
                                     {"global-c2", CLI_METHOD_GLOBAL_C2},
                                     {"global-two-step", CLI_METHOD_GLOBAL_TWO_STEP},
                                     {NULL, 0}};

const char *cli_method_name(cli_method_id m)
{
    for (size_t i = 0; methods[i].word; i++)
        if (methods[i].value == (int)m)
            return methods[i].word;
    return "?";
}

static int set_method(cli_opts *o, const cli_optdef *d, const char *val)
{
    int i = choose(d, methods, val);
    if (i < 0)
        return CLI_INPUT;
    o->method = (cli_method_id)methods[i].value;
    return CLI_OK;
}

static int set_frame(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const cli_choice frames[] = {
        {"local", L1S_FRAME_LOCAL}, {"axes", L1S_FRAME_AXES}, {NULL, 0}};
    int i = choose(d, frames, val);
    if (i < 0)
        return CLI_INPUT;
    o->frame = (l1s_frame)frames[i].value;
    o->frame_set = 1;
    return CLI_OK;
}

static int set_param(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const cli_choice params[] = {{"chordal", L1S_PARAM_CHORDAL},
                                        {"centripetal", L1S_PARAM_CENTRIPETAL},
                                        {"uniform", L1S_PARAM_UNIFORM},
                                        {NULL, 0}};
    int i = choose(d, params, val);
    if (i < 0)
        return CLI_INPUT;
    o->param = (l1s_param)params[i].value;
    o->param_set = 1;
    return CLI_OK;
}

static int set_engine(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const cli_choice engines[] = {{"auto", L1S_ENGINE_AUTO},
                                         {"serial", L1S_ENGINE_SERIAL},
                                         {"batch", L1S_ENGINE_BATCH},
                                         {"pipeline", L1S_ENGINE_PIPELINE},
                                         {NULL, 0}};
    int i = choose(d, engines, val);
    if (i < 0)
        return CLI_INPUT;
    o->engine = (l1s_engine)engines[i].value;
    o->engine_set = 1;
    return CLI_OK;
}

static int set_by(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const cli_choice bys[] = {
        {"param", L1S_BY_PARAM}, {"arclength", L1S_BY_ARCLENGTH}, {NULL, 0}};
    int i = choose(d, bys, val);
    if (i < 0)
        return CLI_INPUT;
    o->by = (l1s_sample_by)bys[i].value;
    return CLI_OK;
}

static int set_order(cli_opts *o, const cli_optdef *d, const char *val)
{
    long long k;
    if (!parse_long(val, 1, L1S_MAX_ORDER, &k)) {
        char what[64];
        snprintf(what, sizeof what, "an integer from 1 to %d", L1S_MAX_ORDER);
        return bad_value(d, what, val);
    }
    o->order = (int)k;
    o->order_set = 1;
    return CLI_OK;
}

static int set_threads(cli_opts *o, const cli_optdef *d, const char *val)
{
    long long k;
    if (!parse_long(val, 0, 4096, &k))
        return bad_value(d, "an integer from 0 (default) to 4096", val);
    o->threads = (int)k;
    return CLI_OK;
}

static int set_dim(cli_opts *o, const cli_optdef *d, const char *val)
{
    long long k;
    if (!parse_long(val, 1, 1 << 20, &k))
        return bad_value(d, "a positive integer (values per record)", val);
    o->dim = (size_t)k;
    return CLI_OK;
}

static int set_derivs(cli_opts *o, const cli_optdef *d, const char *val)
{
    long long k;
    if (!parse_long(val, 0, 2 * L1S_MAX_ORDER + 1, &k))
        return bad_value(d, "a non-negative integer", val);
    o->derivs = (int)k;
    return CLI_OK;
}

static int set_points(cli_opts *o, const cli_optdef *d, const char *val)
{
    long long k;
    if (!parse_long(val, 2, 1000000000LL, &k))
        return bad_value(d, "an integer from 2 to 1000000000", val);
    o->points = (size_t)k;
    return CLI_OK;
}

static int set_outdir(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (!*val)
        return bad_value(d, "a directory name", val);
    o->outdir = val;
    return CLI_OK;
}

static int set_output(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (!*val)
        return bad_value(d, "a file name", val);
    o->output = val;
    return CLI_OK;
}

static int set_count(cli_opts *o, const cli_optdef *d, const char *val)
{
    long long k;
    if (!parse_long(val, 1, (long long)(SIZE_MAX / 2 < LLONG_MAX ? SIZE_MAX / 2 : LLONG_MAX), &k))
        return bad_value(d, "a positive integer", val);
    o->count = (size_t)k;
    o->mode = CLI_SAMPLE_COUNT;
    o->modes++;
    return CLI_OK;
}

static int set_step(cli_opts *o, const cli_optdef *d, const char *val)
{
    char *end;
    double s = strtod(val, &end);
    if (!*val || *end || !isfinite(s) || !(s > 0))
        return bad_value(d, "a positive finite number", val);
    o->step = s;
    o->mode = CLI_SAMPLE_STEP;
    o->modes++;
    return CLI_OK;
}

static int set_at(cli_opts *o, const cli_optdef *d, const char *val)
{
    (void)d;
    o->at = val;
    o->mode = CLI_SAMPLE_AT;
    o->modes++;
    return CLI_OK;
}

/* A comma-separated list, or the option repeated. */
static int set_compare(cli_opts *o, const cli_optdef *d, const char *val)
{
    const char *p = val;
    do {
        size_t len = strcspn(p, ",");
        if (len == 5 && strncmp(p, "cubic", 5) == 0)
            o->compare |= CLI_COMPARE_CUBIC;
        else if (len == 6 && strncmp(p, "global", 6) == 0)
            o->compare |= CLI_COMPARE_GLOBAL;
        else
            return bad_value(d, "'cubic', 'global' or 'cubic,global'", val);
        p += len;
    } while (*p++ == ',');
    return CLI_OK;
}

static int set_plane(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (strlen(val) != 2 || !strchr("xyz", val[0]) || !strchr("xyz", val[1]) || val[0] >= val[1])
        return bad_value(d, "'xy', 'xz' or 'yz'", val);
    o->plane[0] = val[0] - 'x';
    o->plane[1] = val[1] - 'x';
    o->plane_set = 1;
    return CLI_OK;
}

static int set_zoom(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const char what[] = "X0,X1,Y0,Y1 (four numbers, X0 < X1, Y0 < Y1)";
    const char *p = val;
    for (int i = 0; i < 4; i++) {
        char *end;
        o->zoom[i] = strtod(p, &end);
        if (end == p || !isfinite(o->zoom[i]) || (i < 3 && *end != ',') || (i == 3 && *end))
            return bad_value(d, what, val);
        p = end + 1;
    }
    if (!(o->zoom[0] < o->zoom[1]) || !(o->zoom[2] < o->zoom[3]))
        return bad_value(d, what, val);
    o->zoom_set = 1;
    return CLI_OK;
}

static int set_extrapolate(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const cli_choice modes[] = {{"error", L1S_EXTRAPOLATE_ERROR},
                                       {"extend", L1S_EXTRAPOLATE_EXTEND},
                                       {"clamp", L1S_EXTRAPOLATE_CLAMP},
                                       {NULL, 0}};
    int i = choose(d, modes, val);
    if (i < 0)
        return CLI_INPUT;
    o->extrapolate = (l1s_extrapolate)modes[i].value;
    return CLI_OK;
}

static int set_export_format(cli_opts *o, const cli_optdef *d, const char *val)
{
    static const cli_choice formats[] = {{"dxf", CLI_EXPORT_DXF},
                                         {"svg", CLI_EXPORT_SVG},
                                         {"json", CLI_EXPORT_JSON},
                                         {"npy", CLI_EXPORT_NPY},
                                         {NULL, 0}};
    int i = choose(d, formats, val);
    if (i < 0)
        return CLI_INPUT;
    o->export_fmt = formats[i].value;
    return CLI_OK;
}

/* A finite number, the whole string. */
static int parse_number(const char *val, double *out)
{
    char *end;
    double v = strtod(val, &end);
    if (!*val || *end || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

static int set_svg_tolerance(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (!parse_number(val, &o->svg_tolerance) || !(o->svg_tolerance > 0))
        return bad_value(d, "a positive finite number", val);
    return CLI_OK;
}

static int set_value(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (!parse_number(val, &o->value))
        return bad_value(d, "a finite number", val);
    o->value_set = 1;
    return CLI_OK;
}

static int set_from(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (!parse_number(val, &o->from))
        return bad_value(d, "a finite number", val);
    o->from_set = 1;
    return CLI_OK;
}

static int set_to(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (!parse_number(val, &o->to))
        return bad_value(d, "a finite number", val);
    o->to_set = 1;
    return CLI_OK;
}

/* --corners ANGLE: degrees in [0, 180]. */
static int set_corners(cli_opts *o, const cli_optdef *d, const char *val)
{
    char *end;
    double a = strtod(val, &end);
    if (!*val || *end || !(a >= 0 && a <= 180))
        return bad_value(d, "an angle in degrees from 0 (no corners) to 180", val);
    o->corners = a;
    return CLI_OK;
}

/* --gaps nan|DISTANCE */
static int set_gaps(cli_opts *o, const cli_optdef *d, const char *val)
{
    if (strcmp(val, "nan") == 0) {
        o->gaps = L1S_GAPS_NAN;
        return CLI_OK;
    }
    char *end;
    double g = strtod(val, &end);
    if (!*val || *end || !isfinite(g) || !(g > 0))
        return bad_value(d, "'nan' or a positive finite distance", val);
    o->gaps = L1S_GAPS_DISTANCE;
    o->gap_distance = g;
    return CLI_OK;
}

int cli_cuts(const cli_opts *o)
{
    return o->corners > 0 || o->gaps != L1S_GAPS_NONE;
}

/* ---- the tables ---- */

#define FLAG(name, member, value)                                                                  \
    {                                                                                              \
        name, 0, no_argument, set_flag, offsetof(cli_opts, member), value                          \
    }
#define VALUE(name, shrt, fn)                                                                      \
    {                                                                                              \
        name, shrt, required_argument, fn, 0, 0                                                    \
    }

/* Options of every command. */
#define COMMON_OPTS                                                                                \
    {"help", 'h', no_argument, set_help, 0, 0}, VALUE("order", 0, set_order),                      \
        VALUE("threads", 0, set_threads), VALUE("engine", 0, set_engine), FLAG("pin", pin, 1),     \
        {"quiet", 'q', no_argument, set_flag, offsetof(cli_opts, quiet), 1},                       \
        FLAG("progress", progress, 1)

/* Options of the commands that fit an input: fit, sample, plot. */
#define CURVE_OPTS                                                                                 \
    FLAG("functional", functional, 1), FLAG("closed", closed, 1), VALUE("frame", 0, set_frame),    \
        FLAG("drop-duplicates", drop_duplicates, 1), VALUE("method", 0, set_method),               \
        VALUE("output", 'o', set_output),                                                          \
        {"input-format", 0, required_argument, set_format, offsetof(cli_opts, in_fmt), 0},         \
        VALUE("dim", 0, set_dim), VALUE("param", 0, set_param), VALUE("corners", 0, set_corners),  \
        VALUE("gaps", 0, set_gaps)

/* Options of the commands that build a curve and may take a saved fit
 * instead of points (fitfile.h): sample, plot, export, cut, measure. */
#define FROM_FIT_OPTS FLAG("from-fit", from_fit, 1), FLAG("no-from-fit", from_fit, -1)

#define OUT_FORMAT_OPT                                                                             \
    {                                                                                              \
        "output-format", 0, required_argument, set_format, offsetof(cli_opts, out_fmt), 0          \
    }

static const cli_optdef fit_opts[] = {
    COMMON_OPTS,
    CURVE_OPTS,
    OUT_FORMAT_OPT,
    FLAG("stream", stream, 1),
    FLAG("no-stream", stream, -1),
    {NULL, 0, 0, NULL, 0, 0},
};

static const cli_optdef sample_opts[] = {
    COMMON_OPTS,
    CURVE_OPTS,
    OUT_FORMAT_OPT,
    VALUE("count", 0, set_count),
    VALUE("step", 0, set_step),
    VALUE("at", 0, set_at),
    VALUE("by", 0, set_by),
    VALUE("derivs", 0, set_derivs),
    FLAG("curvature", curvature, 1),
    VALUE("extrapolate", 0, set_extrapolate),
    FROM_FIT_OPTS,
    {NULL, 0, 0, NULL, 0, 0},
};

static const cli_optdef export_opts[] = {
    COMMON_OPTS,
    CURVE_OPTS,
    FROM_FIT_OPTS,
    VALUE("export-format", 0, set_export_format),
    VALUE("svg-tolerance", 0, set_svg_tolerance),
    {NULL, 0, 0, NULL, 0, 0},
};

static const cli_optdef cut_opts[] = {
    COMMON_OPTS,
    CURVE_OPTS,
    FROM_FIT_OPTS,
    OUT_FORMAT_OPT,
    {"coord", 0, required_argument, set_string, offsetof(cli_opts, coord), 0},
    VALUE("value", 0, set_value),
    {NULL, 0, 0, NULL, 0, 0},
};

static const cli_optdef measure_opts[] = {
    COMMON_OPTS,
    CURVE_OPTS,
    FROM_FIT_OPTS,
    VALUE("from", 0, set_from),
    VALUE("to", 0, set_to),
    {NULL, 0, 0, NULL, 0, 0},
};

static const cli_optdef plot_opts[] = {
    COMMON_OPTS,
    CURVE_OPTS,
    FLAG("curvature", curvature, 1),
    VALUE("compare", 0, set_compare),
    VALUE("plane", 0, set_plane),
    VALUE("zoom", 0, set_zoom),
    {"title", 0, required_argument, set_string, offsetof(cli_opts, title), 0},
    {"xlabel", 0, required_argument, set_string, offsetof(cli_opts, xlabel), 0},
    {"ylabel", 0, required_argument, set_string, offsetof(cli_opts, ylabel), 0},
    FROM_FIT_OPTS,
    {NULL, 0, 0, NULL, 0, 0},
};

static const cli_optdef demo_opts[] = {
    COMMON_OPTS,
    VALUE("out", 'o', set_outdir),
    VALUE("points", 0, set_points),
    {NULL, 0, 0, NULL, 0, 0},
};

static const cli_optdef *table_of(int cmd)
{
    switch (cmd) {
    case CLI_CMD_FIT:
        return fit_opts;
    case CLI_CMD_SAMPLE:
        return sample_opts;
    case CLI_CMD_PLOT:
        return plot_opts;
    case CLI_CMD_EXPORT:
        return export_opts;
    case CLI_CMD_CUT:
        return cut_opts;
    case CLI_CMD_MEASURE:
        return measure_opts;
    default:
        return demo_opts;
    }
}

void cli_opts_init(cli_opts *o, const char *command)
{
    memset(o, 0, sizeof *o);
    o->command = command;
    o->order = strcmp(command, "demo") == 0 ? 2 : 1;
    o->frame = L1S_FRAME_LOCAL;
    o->param = L1S_PARAM_CHORDAL;
    o->engine = L1S_ENGINE_AUTO;
    o->method = CLI_METHOD_LOCAL;
    o->by = L1S_BY_PARAM;
    o->plane[0] = 0;
    o->plane[1] = 1;
    o->points = 1000000;
    o->outdir = "l1spline-demo";
    /* fit reads points, never a saved fit */
    o->from_fit = strcmp(command, "fit") == 0 ? -1 : 0;
}

/* ---- parsing ---- */

/* getopt_long's value for a table entry reached by its long name (above
 * every character, so it never collides with a short form). */
#define LONG_BASE 256
#define MAX_OPTS 64

static int positional(cli_opts *o, const char *arg)
{
    if (o->input) {
        cli_error("%s: more than one input ('%s' and '%s')", o->command, o->input, arg);
        return CLI_INPUT;
    }
    o->input = arg;
    return CLI_OK;
}

static int unknown(const cli_opts *o, const char *arg)
{
    cli_error("%s: unknown option '%s' (see 'l1spline %s --help')", o->command, arg, o->command);
    return CLI_INPUT;
}

static const cli_optdef *by_short(const cli_optdef *table, int c)
{
    for (size_t i = 0; table[i].name; i++)
        if (table[i].shrt && table[i].shrt == c)
            return &table[i];
    return NULL;
}

/* The entry getopt_long reported in optopt (a long or a short value). */
static const cli_optdef *by_value(const cli_optdef *table, int v)
{
    return v >= LONG_BASE ? &table[v - LONG_BASE] : by_short(table, v);
}

/* The argv element that held the long option just parsed: the one before
 * its separate value, if it has one. */
static const char *long_text(char **argv, const char *val)
{
    return val && val == argv[optind - 1] ? argv[optind - 2] : argv[optind - 1];
}

/* Whether the long option text ("--name" or "--name=value") spells name in
 * full (getopt_long also accepts unambiguous prefixes). */
static int spelled_out(const char *text, const char *name)
{
    size_t len = strcspn(text + 2, "=");
    return strlen(name) == len && memcmp(text + 2, name, len) == 0;
}

/* getopt_long's error returns as one line each. */
static int parse_error(const cli_opts *o, const cli_optdef *table, char **argv, int c)
{
    const cli_optdef *d = by_value(table, optopt);
    if (c == ':' && d) {
        cli_error("option '--%s' needs a value", d->name);
        return CLI_INPUT;
    }
    const char *arg = argv[optind - 1];
    if (d && optopt >= LONG_BASE && arg && strncmp(arg, "--", 2) == 0 && strchr(arg, '=')) {
        cli_error("option '--%s' takes no value", d->name);
        return CLI_INPUT;
    }
    if (optopt > 0 && optopt < LONG_BASE) {
        char shown[3] = {'-', (char)optopt, '\0'};
        return unknown(o, shown);
    }
    return unknown(o, arg ? arg : "?");
}

/* Cross-option rules, once everything is parsed. */
static int check(int cmd, cli_opts *o)
{
    if (cmd == CLI_CMD_DEMO && o->input) {
        cli_error("demo: unexpected argument '%s'", o->input);
        return CLI_INPUT;
    }
    if (o->functional && o->frame_set) {
        cli_error("%s: --frame applies to parametric curves, not with --functional", o->command);
        return CLI_INPUT;
    }
    if (o->functional && o->param_set) {
        cli_error("%s: --param applies to parametric curves, not with --functional", o->command);
        return CLI_INPUT;
    }
    if (o->functional && o->drop_duplicates) {
        cli_error("%s: --drop-duplicates applies to parametric curves, not with --functional",
                  o->command);
        return CLI_INPUT;
    }
    if (o->functional && o->corners > 0) {
        cli_error("%s: --corners applies to parametric curves, not with --functional", o->command);
        return CLI_INPUT;
    }
    if (cmd == CLI_CMD_PLOT && cli_cuts(o) && (o->curvature || o->compare)) {
        cli_error("plot: --corners and --gaps draw the pieces only, without --curvature or "
                  "--compare");
        return CLI_INPUT;
    }
    if (cli_cuts(o) && o->method != CLI_METHOD_LOCAL) {
        cli_error("%s: --corners and --gaps work with --method local only", o->command);
        return CLI_INPUT;
    }
    if (o->method != CLI_METHOD_LOCAL) {
        int need = o->method == CLI_METHOD_GLOBAL_C1 ? 1 : 2;
        if (o->order_set && o->order != need) {
            cli_error("%s: --method %s computes a C%d spline: --order must be %d (or left out), "
                      "got %d",
                      o->command, cli_method_name(o->method), need, need, o->order);
            return CLI_INPUT;
        }
        o->order = need;
        if (o->stream > 0) {
            cli_error("fit: --stream works with --method local only");
            return CLI_INPUT;
        }
    }
    if (o->stream > 0 && (o->functional || o->closed)) {
        cli_error("fit: --stream fits open parametric curves only (not %s)",
                  o->functional ? "--functional" : "--closed");
        return CLI_INPUT;
    }
    if (cmd == CLI_CMD_PLOT && o->plane_set && o->functional) {
        cli_error("plot: --plane applies to parametric curves, not with --functional");
        return CLI_INPUT;
    }
    if (cmd == CLI_CMD_CUT && (!o->coord || !o->value_set)) {
        cli_error("cut: give the plane as --coord NAME --value V (see 'l1spline cut --help')");
        return CLI_INPUT;
    }
    if (cmd == CLI_CMD_MEASURE && o->from_set && o->to_set && !(o->from <= o->to)) {
        cli_error("measure: --from %g is after --to %g", o->from, o->to);
        return CLI_INPUT;
    }
    if (cmd != CLI_CMD_SAMPLE)
        return CLI_OK;
    if (o->extrapolate != L1S_EXTRAPOLATE_ERROR && o->by == L1S_BY_ARCLENGTH) {
        cli_error("sample: --extrapolate applies to parameters, not with --by arclength");
        return CLI_INPUT;
    }
    if (o->modes > 1) {
        cli_error("sample: give only one of --count, --step and --at");
        return CLI_INPUT;
    }
    if (o->mode == CLI_SAMPLE_NONE) {
        cli_error("sample: give one of --count M, --step S or --at FILE (see 'l1spline sample "
                  "--help')");
        return CLI_INPUT;
    }
    /* A saved fit's order may come from its header: checked after reading
     * it (cmd_sample.c) unless --order fixes it. */
    if ((o->order_set || o->from_fit < 0) && o->derivs > 2 * o->order + 1) {
        cli_error("--derivs: at most 2K+1 = %d for --order %d, got %d", 2 * o->order + 1, o->order,
                  o->derivs);
        return CLI_INPUT;
    }
    int at_stdin = o->at && strcmp(o->at, "-") == 0;
    if (at_stdin && (!o->input || strcmp(o->input, "-") == 0)) {
        cli_error("sample: --at - and the input cannot both be standard input");
        return CLI_INPUT;
    }
    return CLI_OK;
}

int cli_parse(int cmd, int argc, char **argv, cli_opts *o)
{
    const cli_optdef *table = table_of(cmd);
    struct option longopts[MAX_OPTS + 1];
    /* "-": positionals come back in order (as value 1); ":": a missing
     * value is reported as ':' rather than '?'. */
    char shorts[2 + 3 * MAX_OPTS + 1] = "-:";
    size_t n = 0, k = 2;
    for (; n < MAX_OPTS && table[n].name; n++) {
        longopts[n] = (struct option){table[n].name, table[n].has_arg, NULL, LONG_BASE + (int)n};
        if (table[n].shrt) {
            shorts[k++] = (char)table[n].shrt;
            if (table[n].has_arg)
                shorts[k++] = ':';
        }
    }
    shorts[k] = '\0';
    longopts[n] = (struct option){NULL, 0, NULL, 0};
    opterr = 0;
    optind = 0; /* glibc: a full reset, so that parsing can run more than once */
    int c, rc;
    while ((c = getopt_long(argc, argv, shorts, longopts, NULL)) != -1) {
        const char *val = optarg;
        if (c == 1) {
            rc = positional(o, val);
        } else if (c == '?' || c == ':') {
            rc = parse_error(o, table, argv, c);
        } else {
            const cli_optdef *d = by_value(table, c);
            if (c >= LONG_BASE && !spelled_out(long_text(argv, val), d->name))
                rc = unknown(o, long_text(argv, val));
            else
                rc = d->set(o, d, val);
        }
        if (rc != CLI_OK)
            return rc;
    }
    for (; optind < argc; optind++) /* after "--" */
        if ((rc = positional(o, argv[optind])) != CLI_OK)
            return rc;
    return check(cmd, o);
}

void cli_lib_options(const cli_opts *o, l1s_options *lib)
{
    l1s_options_init(lib);
    lib->order = o->order;
    lib->closed = o->closed;
    lib->frame = o->frame;
    lib->param = o->param;
    lib->drop_duplicates = o->drop_duplicates;
    lib->engine = o->engine;
    lib->threads = o->threads;
    lib->pin = o->pin;
    /* (deg / 180) pi: 180 degrees is pi exactly, never above it. */
    lib->corner_angle = o->corners / 180.0 * 3.14159265358979323846;
    lib->gaps = o->gaps;
    lib->gap_distance = o->gap_distance;
}

int cli_threads(const cli_opts *o)
{
    int t = o->threads > 0 ? o->threads : l1s_default_threads();
    if (t < 1)
        t = 1;
    return t > 16 ? 16 : t;
}
