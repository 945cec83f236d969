/* One-line diagnostics on standard error, and small message helpers. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "cli.h"

/* The whole line goes out in one write so that concurrent writers to the
 * same terminal cannot interleave inside it. */
static void emit(const char *prefix, const char *fmt, va_list ap)
{
    char line[1024];
    int k = snprintf(line, sizeof line, "l1spline: %s", prefix);
    if (k < 0 || (size_t)k >= sizeof line)
        k = 0;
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
