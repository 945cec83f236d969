/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * libFuzzer harness of the option parser (src/cli/opts.c): the input is a
 * subcommand byte and NUL-separated arguments. Every command line must
 * parse to CLI_OK, CLI_INPUT or -1 (--help), never crash nor leak; an
 * accepted one must satisfy the cross-option rules the commands rely on,
 * and parsing it again must give the same options. Links with l1spline_cli.
 * The parser's messages go to stderr: run with -close_fd_mask=2.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "opts.h"

enum { MAX_ARGS = 48 };

static const int commands[] = {CLI_CMD_FIT,    CLI_CMD_SAMPLE, CLI_CMD_PLOT,   CLI_CMD_DEMO,
                               CLI_CMD_EXPORT, CLI_CMD_CUT,    CLI_CMD_MEASURE};
static const char *const names[] = {"fit", "sample", "plot", "demo", "export", "cut", "measure"};

/* Splits the bytes after the first into argv (the parser may permute it). */
static int split(const uint8_t *data, size_t size, char *buf, char **argv)
{
    memcpy(buf, data, size);
    buf[size] = '\0';
    int argc = 1;
    for (size_t i = 0; i < size && argc < MAX_ARGS; i++) {
        argv[argc++] = buf + i;
        i += strlen(buf + i);
    }
    argv[argc] = NULL;
    return argc;
}

static void check_rules(int cmd, const cli_opts *o)
{
    if (o->order < 1 || o->order > L1S_MAX_ORDER || o->threads < 0 || o->threads > 4096)
        abort();
    if (o->functional && (o->frame_set || o->drop_duplicates))
        abort();
    if (cmd == CLI_CMD_SAMPLE &&
        (o->modes != 1 || o->mode == CLI_SAMPLE_NONE || o->derivs > 2 * L1S_MAX_ORDER + 1))
        abort();
    /* --derivs J <= 2K + 1 at parse time when K is known then; else a saved
     * fit's header may give K, and sample checks it after reading. */
    if (cmd == CLI_CMD_SAMPLE && (o->order_set || o->from_fit < 0) && o->derivs > 2 * o->order + 1)
        abort();
    if (cmd == CLI_CMD_SAMPLE && o->mode == CLI_SAMPLE_COUNT && o->count == 0)
        abort();
    if (o->zoom_set && !(o->zoom[0] < o->zoom[1] && o->zoom[2] < o->zoom[3]))
        abort();
    if (cmd == CLI_CMD_CUT && (!o->coord || !o->value_set))
        abort();
    if (cmd == CLI_CMD_MEASURE && o->from_set && o->to_set && !(o->from <= o->to))
        abort();
    if (cmd == CLI_CMD_SAMPLE && o->extrapolate != L1S_EXTRAPOLATE_ERROR &&
        o->by == L1S_BY_ARCLENGTH)
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > 4096)
        return 0;
    int which = data[0] % (int)(sizeof commands / sizeof commands[0]), cmd = commands[which];
    char *buf = malloc(size), *buf2 = malloc(size);
    char *argv[MAX_ARGS + 1], *argv2[MAX_ARGS + 1];
    if (!buf || !buf2)
        abort();
    argv[0] = argv2[0] = (char *)names[which];
    int argc = split(data + 1, size - 1, buf, argv);
    split(data + 1, size - 1, buf2, argv2);
    cli_opts o, again;
    cli_opts_init(&o, names[which]);
    int rc = cli_parse(cmd, argc, argv, &o);
    if (rc != CLI_OK && rc != CLI_INPUT && rc != -1)
        abort();
    if (rc == CLI_OK) {
        check_rules(cmd, &o);
        /* Deterministic: the same arguments parse to the same options. */
        cli_opts_init(&again, names[which]);
        if (cli_parse(cmd, argc, argv2, &again) != CLI_OK)
            abort();
        if ((o.input == NULL) != (again.input == NULL) || o.order != again.order ||
            o.count != again.count || o.mode != again.mode || o.frame != again.frame ||
            o.engine != again.engine || o.quiet != again.quiet)
            abort();
    }
    free(buf);
    free(buf2);
    return 0;
}
