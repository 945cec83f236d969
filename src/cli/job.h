/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The frame of every command that reads INPUT into a table and writes OUT
 * (sample, export, cut, measure): the output opened (atomically: a
 * temporary file renamed at the end), the input loaded, the command's job
 * run, then the output committed if the job succeeded, removed if not.
 */
#ifndef L1S_CLI_JOB_H
#define L1S_CLI_JOB_H

#include "data.h"
#include "opts.h"
#include "out.h"
#include "progress.h"

/* A command's work on the loaded data; returns a CLI_* status (the
 * diagnostic printed). */
typedef int (*cli_job_fn)(const cli_opts *o, cli_out *out, cli_data *dt, cli_progress *prog,
                          void *ctx);

/* Opens o->output, loads o->input, runs job(o, out, data, progress, ctx)
 * and commits or removes the output; the exit status. */
int cli_run_job(const cli_opts *o, cli_job_fn job, void *ctx);

#endif
