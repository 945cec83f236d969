/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Help, version and the man page: every command has --help with a usage
 * line and an example, on standard output only; every option that a help
 * text names is documented in src/cli/l1spline.1, which groff accepts
 * without warnings; info prints the machine summary.
 */
#include "test_cli_support.h"

static const char *const commands[] = {"fit",  "sample", "plot", "demo",
                                       "info", "export", "cut",  "measure"};
#define NCMD (sizeof commands / sizeof commands[0])

/* The man page's text with groff's escapes of '-' undone. */
static char *man_text(void)
{
    const char *src = getenv("L1S_SOURCE_DIR");
    assert_non_null(src);
    char path[1024];
    snprintf(path, sizeof path, "%s/src/cli/l1spline.1", src);
    char *s = tc_read(path, NULL);
    assert_non_null(s);
    char *w = s;
    for (const char *r = s; *r; r++) {
        if (r[0] == '\\' && r[1] == '-')
            continue;
        *w++ = *r;
    }
    *w = '\0';
    return s;
}

/* Every "--name" in text must appear in man. */
static void options_documented(const char *text, const char *man, const char *where)
{
    for (const char *p = text; (p = strstr(p, "--")); p += 2) {
        if (p > text && p[-1] != ' ' && p[-1] != '[' && p[-1] != '(' && p[-1] != '|' &&
            p[-1] != '\n' && p[-1] != '\'')
            continue;
        size_t n = 2;
        while ((p[n] >= 'a' && p[n] <= 'z') || p[n] == '-')
            n++;
        if (n <= 3)
            continue;
        char opt[64];
        snprintf(opt, sizeof opt, "%.*s", (int)n, p);
        /* The man page spells options in bold: the name followed by a
         * non-name character. */
        int found = 0;
        for (const char *q = man; (q = strstr(q, opt)); q++)
            if (!((q[n] >= 'a' && q[n] <= 'z') || q[n] == '-'))
                found = 1;
        if (!found)
            print_error("%s: option %s not in the man page\n", where, opt);
        assert_true(found);
    }
}

static void test_help(void **state)
{
    (void)state;
    char *man = man_text();
    tc_result r;
    TC_RUN(&r, "--help");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, "Usage: l1spline COMMAND", 23) == 0);
    assert_non_null(strstr(r.out, "Examples:\n"));
    assert_string_equal(r.err, "");
    for (size_t k = 0; k < NCMD; k++) { /* every command is listed */
        char line[32];
        snprintf(line, sizeof line, "\n  %s ", commands[k]);
        assert_non_null(strstr(r.out, line));
    }
    options_documented(r.out, man, "--help");
    tc_free(&r);
    for (size_t k = 0; k < NCMD; k++) {
        char usage[64];
        snprintf(usage, sizeof usage, "Usage: l1spline %s", commands[k]);
        TC_RUN(&r, commands[k], "--help");
        assert_int_equal(r.status, 0);
        assert_string_equal(r.err, "");
        assert_true(strncmp(r.out, usage, strlen(usage)) == 0);
        assert_non_null(strstr(r.out, "\nExample"));
        options_documented(r.out, man, commands[k]);
        tc_result h;
        TC_RUN(&h, "help", commands[k]);
        assert_int_equal(h.status, 0);
        assert_string_equal(h.out, r.out);
        tc_free(&h);
        TC_RUN(&h, commands[k], "-h");
        assert_string_equal(h.out, r.out);
        tc_free(&h);
        /* The man page has a paragraph for the command. */
        char tp[64];
        snprintf(tp, sizeof tp, ".TP\n.B %s\n", commands[k]);
        assert_non_null(strstr(man, tp));
        tc_free(&r);
    }
    free(man);
}

static void test_version_info(void **state)
{
    (void)state;
    tc_result r;
    TC_RUN(&r, "--version");
    assert_int_equal(r.status, 0);
    char want[128];
    snprintf(want, sizeof want, "l1spline %s (library %s)\n", l1s_version_string(),
             l1s_version_string());
    assert_string_equal(r.out, want);
    tc_free(&r);
    TC_RUN(&r, "info");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, want, strlen(want)) == 0);
    char threads[64];
    snprintf(threads, sizeof threads, "default threads: %d ", l1s_default_threads());
    assert_non_null(strstr(r.out, threads));
    assert_non_null(strstr(r.out, "\nengines: serial"));
    assert_non_null(strstr(r.out, "\nmethods: local; global, global-c2, global-two-step: "));
    assert_non_null(strstr(r.out, "\nformats: csv, npy"));
    tc_free(&r);
    TC_RUN(&r, "info", "extra");
    assert_int_equal(r.status, 2);
    assert_string_equal(
        r.err, "l1spline: info: unexpected argument 'extra' (see 'l1spline info --help')\n");
    tc_free(&r);
}

/* groff reads the page without a warning (when groff is there). */
static void test_man_page(void **state)
{
    (void)state;
    if (!tc_exists("/usr/bin/groff"))
        skip();
    char path[1024];
    snprintf(path, sizeof path, "%s/src/cli/l1spline.1", getenv("L1S_SOURCE_DIR"));
    tc_result r;
    tc_spawn(&r, "/usr/bin/groff", NULL, NULL,
             (const char *const[]){"-man", "-ww", "-z", path, NULL});
    assert_int_equal(r.status, 0);
    if (r.err[0])
        print_error("groff: %s\n", r.err);
    assert_string_equal(r.err, "");
    tc_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_version_info),
        cmocka_unit_test(test_man_page),
    };
    return cmocka_run_group_tests(tests, tc_setup, tc_teardown);
}
