/* SPDX-License-Identifier: BSD-3-Clause */
/* Buffered output, atomic when writing to a file: a temporary file next
 * to the target, renamed over it only once everything is written. */
#ifndef L1S_CLI_OUT_H
#define L1S_CLI_OUT_H

#include <stddef.h>
#include <stdint.h>

#include "progress.h"

typedef struct cli_out cli_out;

/* path NULL or "-": standard output. Else a temporary file next to path,
 * renamed over path by cli_out_commit. An unwritable path is CLI_INPUT. */
int cli_out_open(cli_out **out, const char *path);
void cli_out_write(cli_out *o, const void *p, size_t n);
/* Writes the buffer, then p itself (no copy into the buffer: large blocks). */
void cli_out_write_now(cli_out *o, const void *p, size_t n);
/* A temporary file: starts writing back what was written since the last
 * call (Linux: sync_file_range), so that the device works while the
 * program computes and the commit's fsync waits less. Else nothing. */
void cli_out_writeback(cli_out *o);
/* A temporary file: starts a thread that, while the program goes on,
 * makes what cli_out_writeback announces durable (fdatasync), so that the
 * commit's fsync waits only for the rest; its errors reach the commit.
 * Ended by cli_out_sync_end, the abort, the rewind, or the commit (after
 * its fsync, which its last fdatasync then overlaps). Nothing
 * (and no error) when the thread cannot start or out is not a temporary
 * file. */
void cli_out_sync_begin(cli_out *o);
void cli_out_sync_end(cli_out *o);
/* From any thread, for writers that know where their bytes go (after
 * cli_out_flush): n bytes at offset off (pwrite). 0, or the errno of the
 * failure, which the caller hands to cli_out_fail. */
int cli_out_pwrite(cli_out *o, const void *p, size_t n, uint64_t off);
/* A write failed with errno err: the commit reports it (the first stays). */
void cli_out_fail(cli_out *o, int err);
/* A temporary file without a write error: discards everything written
 * (the file is empty again). CLI_INTERNAL otherwise or on failure. */
int cli_out_rewind(cli_out *o);
void cli_out_str(cli_out *o, const char *s);
void cli_out_printf(cli_out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Writes the buffer out now (streams: rows reach the reader promptly). */
void cli_out_flush(cli_out *o);
/* 1 when cli_out_patch can rewrite earlier bytes (a temporary file). */
int cli_out_seekable(const cli_out *o);
/* Rewrites n bytes at offset off (after a flush). */
int cli_out_patch(cli_out *o, uint64_t off, const void *p, size_t n);
/* A write already failed (errno kept for the commit's message). */
int cli_out_failed(const cli_out *o);
/* Names the input in the message of a mapped input file that shrinks
 * while it is read (SIGBUS; from cli_out_open on, the program then removes
 * its temporary file and exits with status 2). */
void cli_out_input_name(const char *name);
/* Bytes that can still be written before the file system or the
 * file-size limit (RLIMIT_FSIZE) refuses them; UINT64_MAX when not known
 * (standard output to a pipe or a terminal, a device). */
uint64_t cli_out_room(const cli_out *o);
/* Flushes, closes and renames. Frees o whatever happens. */
int cli_out_commit(cli_out *o);
/* Discards: closes and removes the temporary file. NULL-safe. */
void cli_out_abort(cli_out *o);

/* Fills vals[0..ncols) with the values of row r; called from several
 * threads at once, so it must only read shared data. */
typedef void (*cli_row_fn)(const void *ctx, size_t r, double *vals);

/* Writes rows [0, nrows) as %.17g, comma separated, one line each; the
 * formatting runs on up to `threads` threads, the output order is kept. */
int cli_out_rows(cli_out *o, size_t nrows, size_t ncols, cli_row_fn fn, const void *ctx,
                 int threads, cli_progress *prog);

/* Writes one header line: names joined by commas, quoted where needed. */
void cli_out_header(cli_out *o, size_t n, const char *const *names);

#endif
