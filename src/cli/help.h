/* SPDX-License-Identifier: BSD-3-Clause */
/* Help texts of the program and its subcommands (standard output). */
#ifndef L1S_CLI_HELP_H
#define L1S_CLI_HELP_H

void cli_help_main(void);
void cli_help_fit(void);
void cli_help_sample(void);
void cli_help_plot(void);
void cli_help_demo(void);
void cli_help_info(void);
void cli_help_export(void);
void cli_help_cut(void);
void cli_help_measure(void);

#endif
