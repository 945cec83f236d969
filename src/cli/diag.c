/* SPDX-License-Identifier: BSD-3-Clause */
/* One-line diagnostics on standard error, and small message helpers. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "diag.h"

/* The whole line goes out in one write so that concurrent writers to the
 * same terminal cannot interleave inside it. */
static void emit(const char *prefix, const char *fmt, va_list ap)
{
    char line[1024];
    int k = snprintf(line, sizeof line, "l1spline: %s", prefix);
    if (k < 0 || (size_t)k >= sizeof line)
        k = 0;
    /* ap is the callers' va_start: the analyzer of clang 14 loses it when
     * a va_list is passed on to an inlined function. */
    // NOLINTNEXTLINE(clang-analyzer-valist.Uninitialized)
    int m = vsnprintf(line + k, sizeof line - (size_t)k, fmt, ap);
    if (m < 0)
        m = 0;
    size_t len = (size_t)k + (size_t)m;
    if (len > sizeof line - 2)
        len = sizeof line - 2;
    line[len++] = '\n';
    fwrite(line, 1, len, stderr);
    fflush(stderr);
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    emit("", fmt, ap);
    va_end(ap);
}

void cli_error_at(const char *file, size_t line, size_t col, const char *fmt, ...)
{
    char prefix[512];
    snprintf(prefix, sizeof prefix, "%s:%zu:%zu: ", file, line, col);
    va_list ap;
    va_start(ap, fmt);
    emit(prefix, fmt, ap);
    va_end(ap);
}

void cli_error_rec(const char *file, size_t record, size_t col, const char *fmt, ...)
{
    char prefix[512];
    if (col == CLI_NO_COL)
        snprintf(prefix, sizeof prefix, "%s: record %zu: ", file, record);
    else
        snprintf(prefix, sizeof prefix, "%s: record %zu, column %zu: ", file, record, col);
    va_list ap;
    va_start(ap, fmt);
    emit(prefix, fmt, ap);
    va_end(ap);
}

const char *cli_num(double v, char buf[32])
{
    for (int p = 15; p <= 17; p++) {
        snprintf(buf, 32, "%.*g", p, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    return buf;
}

const char *cli_token(const char *s, size_t len, char buf[64])
{
    size_t k = 0, i = 0;
    for (; i < len && k < 40; i++) {
        unsigned char c = (unsigned char)s[i];
        buf[k++] = (c >= 32 && c < 127) ? (char)c : '?';
    }
    if (i < len)
        buf[k++] = '.', buf[k++] = '.', buf[k++] = '.';
    buf[k] = '\0';
    return buf;
}

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_is_stdio(const char *path)
{
    return !path || strcmp(path, "-") == 0;
}

const char *cli_format_name(cli_format f)
{
    switch (f) {
    case CLI_FMT_CSV:
        return "csv";
    case CLI_FMT_NPY:
        return "npy";
    case CLI_FMT_RAW:
        return "raw";
    case CLI_FMT_SVG:
        return "svg";
    default:
        return "auto";
    }
}

cli_format cli_format_of_path(const char *path)
{
    static const struct {
        const char *ext;
        cli_format f;
    } exts[] = {{".csv", CLI_FMT_CSV}, {".txt", CLI_FMT_CSV}, {".tsv", CLI_FMT_CSV},
                {".npy", CLI_FMT_NPY}, {".raw", CLI_FMT_RAW}, {".f64", CLI_FMT_RAW},
                {".bin", CLI_FMT_RAW}, {".svg", CLI_FMT_SVG}};
    if (cli_is_stdio(path))
        return CLI_FMT_AUTO;
    const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    if (!dot)
        return CLI_FMT_AUTO;
    for (size_t i = 0; i < sizeof exts / sizeof exts[0]; i++) {
        const char *a = dot, *b = exts[i].ext;
        while (*a && *b && (*a | 0x20) == *b)
            a++, b++;
        if (!*a && !*b)
            return exts[i].f;
    }
    return CLI_FMT_AUTO;
}
