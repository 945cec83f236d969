/* SPDX-License-Identifier: BSD-3-Clause */
/* The first event of a chunked scan over a team (team.h). */
#include "team.h"

#include <stdlib.h>

#include "threads.h" /* l1s_gomp_sync_* (TSan and libgomp) */

size_t l1s_team_first(size_t nc, int team, l1s_chunk_fn chunk, void *ctx, size_t none)
{
    size_t *first = team > 1 ? malloc(nc * sizeof(size_t)) : NULL;
    if (!first) {
        for (size_t c = 0; c < nc; c++) {
            size_t k = chunk(c, ctx);
            if (k != none)
                return k;
        }
        return none;
    }
    l1s_gomp_sync_release();
    /* Dynamic: a scan has few chunks (13 at n = 2e5), so a static split
     * leaves one thread a chunk more, and a thread that wakes late holds
     * the region for its whole share; the results do not depend on it. */
#pragma omp parallel for num_threads(team) schedule(dynamic)
    for (size_t c = 0; c < nc; c++) {
        l1s_gomp_sync_acquire();
        first[c] = chunk(c, ctx);
        l1s_gomp_sync_release();
    }
    l1s_gomp_sync_acquire();
    size_t k = none;
    for (size_t c = 0; c < nc && k == none; c++)
        k = first[c];
    free(first);
    return k;
}
