/* SPDX-License-Identifier: BSD-3-Clause */
/* Options: the defaults, and the one reading of a caller's struct that every
 * entry (fits, curves, streams) uses. */
#include "options.h"

#include <math.h>
#include <string.h>

#include "sized.h"

void l1s_options_init(l1s_options *o)
{
    if (!o)
        return;
    memset(o, 0, sizeof *o);
    o->struct_size = sizeof *o;
    o->order = 1;
    o->closed = 0;
    o->frame = L1S_FRAME_LOCAL;
    o->engine = L1S_ENGINE_AUTO;
    o->param = L1S_PARAM_CHORDAL;
}

l1s_status l1s_options_read(const l1s_options *in, l1s_options *out)
{
    l1s_options_init(out);
    if (in) {
        l1s_read_sized(out, sizeof *out, in, in->struct_size);
        out->struct_size = sizeof *out;
    }
    if (out->order < 1 || out->order > L1S_MAX_ORDER)
        return L1S_ERR_ORDER;
    if (out->frame != L1S_FRAME_LOCAL && out->frame != L1S_FRAME_AXES)
        return L1S_ERR_ARG;
    if (out->engine < L1S_ENGINE_AUTO || out->engine > L1S_ENGINE_PIPELINE || out->threads < 0)
        return L1S_ERR_ARG;
    if (out->param < L1S_PARAM_CHORDAL || out->param > L1S_PARAM_UNIFORM)
        return L1S_ERR_ARG;
    /* Pieces: an angle in [0, pi] (pi as a double literal), a gap mode, and
     * its distance. */
    if (!(out->corner_angle >= 0 && out->corner_angle <= 3.14159265358979323846))
        return L1S_ERR_ARG;
    if (out->gaps < L1S_GAPS_NONE || out->gaps > L1S_GAPS_DISTANCE)
        return L1S_ERR_ARG;
    if (out->gaps == L1S_GAPS_DISTANCE && !(out->gap_distance > 0 && isfinite(out->gap_distance)))
        return L1S_ERR_ARG;
    return L1S_OK;
}

l1s_status l1s_options_check(const l1s_options *options, l1s_options *out)
{
    if (!out)
        return L1S_ERR_NULL;
    return l1s_options_read(options, out);
}
