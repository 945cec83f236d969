/* SPDX-License-Identifier: BSD-3-Clause */
/* The layout of the header's structs, for the Fortran module's bind(c)
 * twins (layout.f90 prints the same from Fortran): size and field offsets. */
#include <stddef.h>
#include <stdio.h>

#include <l1spline/l1spline.h>

#define FIELD(type, f) printf(#type "." #f ",%zu\n", offsetof(type, f))

int main(void)
{
    printf("l1s_options,%zu\n", sizeof(l1s_options));
    FIELD(l1s_options, struct_size);
    FIELD(l1s_options, order);
    FIELD(l1s_options, closed);
    FIELD(l1s_options, frame);
    FIELD(l1s_options, drop_duplicates);
    FIELD(l1s_options, engine);
    FIELD(l1s_options, threads);
    FIELD(l1s_options, chunk);
    FIELD(l1s_options, pin);
    FIELD(l1s_options, param);
    FIELD(l1s_options, corner_angle);
    FIELD(l1s_options, gaps);
    FIELD(l1s_options, gap_distance);
    printf("l1s_report,%zu\n", sizeof(l1s_report));
    FIELD(l1s_report, index);
    FIELD(l1s_report, column);
    FIELD(l1s_report, points);
    FIELD(l1s_report, dropped);
    return 0;
}
