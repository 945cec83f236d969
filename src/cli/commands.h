/* SPDX-License-Identifier: BSD-3-Clause */
/* The subcommands: each takes its argv (argv[0] is the command's name)
 * and returns the exit status. */
#ifndef L1S_CLI_COMMANDS_H
#define L1S_CLI_COMMANDS_H

int cli_cmd_fit(int argc, char **argv);
int cli_cmd_sample(int argc, char **argv);
int cli_cmd_plot(int argc, char **argv);
int cli_cmd_demo(int argc, char **argv);
int cli_cmd_info(int argc, char **argv);
int cli_cmd_export(int argc, char **argv);
int cli_cmd_cut(int argc, char **argv);
int cli_cmd_measure(int argc, char **argv);

#endif
