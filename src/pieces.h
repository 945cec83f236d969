/* SPDX-License-Identifier: BSD-3-Clause */
/* The cutting rules of pieces.c, shared with the stream so both decide
 * every corner and gap with the same operations. */
#ifndef L1S_PIECES_H
#define L1S_PIECES_H

#include <stddef.h>

/* 1 if a row of d values holds a NaN. */
int l1s_row_has_nan(const double *p, size_t d);

/* The turning angle at p between p - prev and next - p, in [0, pi]:
 * 2 atan2(|ua - ub|, |ua + ub|) of the unit vectors; 0 when a chord is 0
 * or not finite. */
double l1s_turn_angle(const double *prev, const double *p, const double *next, size_t d);

/* 1 if p is a corner under angle (> 0): its turning angle exceeds it. */
int l1s_is_corner(const double *prev, const double *p, const double *next, size_t d, double angle);

#endif
