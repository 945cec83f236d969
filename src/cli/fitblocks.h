/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * fit's batch path for a large open parametric fit into a file: the points
 * fitted block by block (l1s_fit_block_curve) over the --threads team, each
 * block's rows written as soon as the blocks before it are, while the
 * device already writes the earlier ones back (fitblocks.c).
 */
#ifndef L1S_CLI_FITBLOCKS_H
#define L1S_CLI_FITBLOCKS_H

#include "data.h"
#include "opts.h"
#include "out.h"
#include "progress.h"

/* Returned by cli_fit_blocks when the whole-input path must run instead:
 * the fit is not one the blocks serve, memory for them is short, or the
 * points fail (a duplicate, a parameter step lost, a non-finite
 * derivative), and the whole-input fit words that failure as always.
 * Nothing is left in out then (it is rewound). */
#define CLI_FIT_WHOLE (-1)

/* Points per block; inputs of fewer than two blocks take the whole-input
 * path. */
#define CLI_FIT_BLOCK ((size_t)16384)

/* Fits the points of dt (loaded by cli_data_load) and writes the table of
 * cmd_fit.c's batch path, the same bytes, into out (format ofmt): CLI_OK,
 * an exit status (its message printed), or CLI_FIT_WHOLE. */
int cli_fit_blocks(const cli_opts *o, const cli_data *dt, cli_format ofmt, cli_out *out,
                   cli_progress *prog);

#endif
