/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * A saved fit as input (sample, plot and every command that reads its
 * curve through cli_data_load and cli_fit_curve): the table `l1spline fit`
 * writes (the parameter, then D^0..D^K of every point) read back as the
 * spline's Hermite data and built with l1s_curve_from_derivs, so that the
 * spline is the one a refit gives, to the bit, without the fit.
 *
 * Recognised by --from-fit, or by a CSV header that names a fit's columns
 * (P, C1..Cd, d1_C1..d1_Cd, ..., dK_C1..dK_Cd); --no-from-fit reads every
 * input as points. Without column names (.npy, raw, a headerless CSV)
 * --from-fit needs --order K, and the columns must number 1 + (K + 1) d.
 * Closed fits (--closed) end with the closing repeat: a row equal to the
 * first in every D^j, whose parameter is where the period ends.
 */
#ifndef L1S_CLI_FITFILE_H
#define L1S_CLI_FITFILE_H

#include "cli.h"

/* Called by cli_data_load once the table of o's input is read (and has
 * rows): when it holds a saved fit (see above), checks it and fills dt's
 * fit fields, its points and names, and sets *taken; else leaves dt alone
 * (*taken = 0). A malformed fit: one diagnostic at its line and column,
 * CLI_INPUT. */
int cli_fitfile_take(const cli_opts *o, cli_data *dt, int *taken);

/* The spline of a saved fit (dt->fitted): l1s_curve_from_derivs. */
int cli_fitfile_curve(const cli_opts *o, const cli_data *dt, l1s_curve **curve, cli_progress *prog);

#endif
