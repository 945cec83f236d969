/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * One CSV data row against an independent reading of the rule (csv.h):
 * split by the separator (or runs of blanks), blanks trimmed, every field
 * a whole decimal number read by strtod. The row parser must accept
 * exactly the rows this accepts, with the same bits, and print one line
 * for every row it refuses. The first byte picks the separator and the
 * field count; the rest is the line.
 */
#include <math.h>

#include "csv.h"
#include "fuzz_util.h"

static const char seps[] = {',', ';', '\t', CLI_CSV_BLANKS};

static int blank(char c, char sep)
{
    return c == ' ' || (c == '\t' && sep != '\t');
}

/* [s, e) is one whole decimal number: sign, digits with a point, exponent. */
static int decimal(const char *s, const char *e)
{
    const char *p = s;
    if (p < e && (*p == '+' || *p == '-'))
        p++;
    size_t digits = 0;
    while (p < e && *p >= '0' && *p <= '9')
        p++, digits++;
    if (p < e && *p == '.') {
        p++;
        while (p < e && *p >= '0' && *p <= '9')
            p++, digits++;
    }
    if (digits == 0)
        return 0;
    if (p < e && (*p == 'e' || *p == 'E')) {
        p++;
        if (p < e && (*p == '+' || *p == '-'))
            p++;
        if (p == e || *p < '0' || *p > '9')
            return 0;
        while (p < e && *p >= '0' && *p <= '9')
            p++;
    }
    return p == e;
}

/* The oracle: 1 and want[] when the row reads, else 0. */
static int oracle(const char *ls, const char *le, char sep, size_t expect, double *want)
{
    size_t k = 0;
    const char *p = ls;
    for (;;) {
        const char *fs, *fe;
        if (sep == CLI_CSV_BLANKS) {
            while (p < le && blank(*p, sep))
                p++;
            if (p == le)
                break;
            fs = p;
            while (p < le && !blank(*p, sep))
                p++;
            fe = p;
        } else {
            fs = p;
            while (p < le && *p != sep)
                p++;
            fe = p;
            while (fs < fe && blank(*fs, sep))
                fs++;
            while (fe > fs && blank(fe[-1], sep))
                fe--;
        }
        if (k == expect || !decimal(fs, fe))
            return 0;
        char tmp[4096];
        size_t n = (size_t)(fe - fs);
        if (n >= sizeof tmp)
            return -1; /* too long for the oracle: not compared */
        memcpy(tmp, fs, n);
        tmp[n] = '\0';
        want[k] = strtod(tmp, NULL);
        if (!isfinite(want[k]))
            return 0;
        k++;
        if (sep != CLI_CSV_BLANKS) {
            if (p == le)
                break;
            p++; /* the separator */
        }
    }
    return k == expect;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    char sep = seps[data[0] & 3];
    size_t expect = 1 + (data[0] >> 2) % 8;
    const char *ls = (const char *)data + 1, *le = (const char *)data + size;
    cli_csv_ctx c = {
        .name = "row.csv", .sep = sep, .sep_line = 1, .expect = expect, .expect_line = 1};
    double got[8], want[8];
    fuzz_stderr_capture();
    int rc = cli_csv_row(&c, 7, ls, le, got);
    char msg[1200];
    fuzz_stderr_take(msg, sizeof msg);
    int ok = oracle(ls, le, sep, expect, want);
    if (ok < 0)
        return 0;
    FUZZ_CHECK((rc == CLI_OK) == (ok == 1));
    if (rc == CLI_OK) {
        FUZZ_CHECK(msg[0] == '\0');
        FUZZ_CHECK(memcmp(got, want, expect * sizeof(double)) == 0);
    } else {
        FUZZ_CHECK(rc == CLI_INPUT);
        FUZZ_CHECK(strncmp(msg, "l1spline: row.csv:7:", 20) == 0);
        FUZZ_CHECK(strchr(msg, '\n') == msg + strlen(msg) - 1);
    }
    return 0;
}
