/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The first event of a scan in chunks, over a team (team.c): every chunk
 * reports its first event, and the first in chunk order wins, so the
 * answer is the serial scan's whatever the team. Used by the fit's front
 * end (fit.c); the CLI's check of a binary table (src/cli/input.c) runs on
 * pthreads instead (no OpenMP pool spinning next to fit's own team).
 */
#ifndef L1S_TEAM_H
#define L1S_TEAM_H

#include <stddef.h>

/* chunk(c, ctx): scans chunk c, returns its first event or `none`. */
typedef size_t (*l1s_chunk_fn)(size_t c, void *ctx);

/* Runs chunk(0..nc-1, ctx) on `team` threads (team > 1: already probed
 * with l1s_threads_available) and returns the first result that is not
 * `none`, in chunk order, or none. team <= 1, or no memory for the
 * per-chunk results: in order on the calling thread, stopping at the
 * first event. Every chunk runs on the team (they may have side effects,
 * such as steps written). */
size_t l1s_team_first(size_t nc, int team, l1s_chunk_fn chunk, void *ctx, size_t none);

#endif
