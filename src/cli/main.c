/* SPDX-License-Identifier: BSD-3-Clause */
/* l1spline: command dispatch, --help, --version, info. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "l1spline/l1spline.h"

#include "commands.h"
#include "diag.h"
#include "help.h"
#include "method.h"

int cli_cmd_info(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            cli_help_info();
            return CLI_OK;
        }
        cli_error("info: unexpected argument '%s' (see 'l1spline info --help')", argv[i]);
        return CLI_INPUT;
    }
    printf("l1spline %s (library %s)\n", L1S_VERSION_STRING, l1s_version_string());
    size_t need = l1s_topology_summary(NULL, 0);
    char *text = malloc(need + 1);
    if (!text) {
        cli_error("out of memory");
        return CLI_INTERNAL;
    }
    l1s_topology_summary(text, need + 1);
    fputs(text, stdout);
    free(text);
    printf("methods: local; global, global-c2, global-two-step: %s\n", cli_method_build());
    printf("formats: csv, npy (float64/float32 in; float64 out), raw (float64, --dim)\n");
    return CLI_OK;
}

static const struct command {
    const char *name;
    int (*run)(int argc, char **argv);
} commands[] = {
    {"fit", cli_cmd_fit},   {"sample", cli_cmd_sample},   {"plot", cli_cmd_plot},
    {"demo", cli_cmd_demo}, {"info", cli_cmd_info},       {"export", cli_cmd_export},
    {"cut", cli_cmd_cut},   {"measure", cli_cmd_measure},
};

/* Help and version text goes to stdout: check it really went out. */
static int finish(int rc)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error("write error on standard output");
        return rc == CLI_OK ? CLI_INTERNAL : rc;
    }
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        cli_error("missing command: fit, sample, plot, export, cut, measure, demo or info (see "
                  "'l1spline --help')");
        return CLI_INPUT;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        if (argc > 2 && strcmp(cmd, "help") == 0) {
            char *sub[] = {argv[2], "--help", NULL};
            for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
                if (strcmp(argv[2], commands[i].name) == 0)
                    return finish(commands[i].run(2, sub));
            cli_error("help: unknown command '%s'", argv[2]);
            return CLI_INPUT;
        }
        cli_help_main();
        return finish(CLI_OK);
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
        printf("l1spline %s (library %s)\n", L1S_VERSION_STRING, l1s_version_string());
        return finish(CLI_OK);
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(cmd, commands[i].name) == 0)
            return finish(commands[i].run(argc - 1, argv + 1));
    if (cmd[0] == '-')
        cli_error("unknown option '%s' (see 'l1spline --help')", cmd);
    else
        cli_error("unknown command '%s' (see 'l1spline --help')", cmd);
    return CLI_INPUT;
}
