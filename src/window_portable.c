/* SPDX-License-Identifier: BSD-3-Clause */
/* The batched window solver on the compiler's generic vectors, 2 lanes (SSE2, NEON, or plain code).
 */
#include <math.h>

#define WB_LANES 2
#define WB_FUNC l1s_b3_portable
#define WB_SLOPES_FUNC l1s_slopes_portable
#define WB_FRAME_FUNC l1s_frame5_portable

typedef double wb_vd __attribute__((vector_size(WB_LANES * 8)));

static inline wb_vd wb_sqrt(wb_vd v)
{
    for (int i = 0; i < WB_LANES; i++)
        v[i] = sqrt(v[i]);
    return v;
}

#include "window_batch_impl.h"
