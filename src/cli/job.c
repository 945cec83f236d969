/* SPDX-License-Identifier: BSD-3-Clause */
/* The frame of a command on loaded data (job.h). */
#include "job.h"

#include "cli.h"

int cli_run_job(const cli_opts *o, cli_job_fn job, void *ctx)
{
    cli_out *out;
    cli_out_input_name(o->input);
    int rc = cli_out_open(&out, o->output);
    if (rc != CLI_OK)
        return rc;
    cli_progress *prog = cli_progress_new(o);
    cli_data dt;
    if ((rc = cli_data_load(o, &dt, prog)) == CLI_OK) {
        rc = job(o, out, &dt, prog, ctx);
        cli_data_free(&dt);
    }
    cli_progress_free(prog);
    if (rc == CLI_OK || cli_out_failed(out))
        return cli_out_commit(out);
    cli_out_abort(out);
    return rc;
}
