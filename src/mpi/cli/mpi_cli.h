/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline-mpi: the fit command over MPI ranks. Its option parser and
 * diagnostics are the single-process program's (src/cli/opts.c, diag.c);
 * the readers and writers are MPI-IO's.
 */
#ifndef L1S_MPI_CLI_H
#define L1S_MPI_CLI_H

#include <stddef.h>
#include <stdint.h>

#include "cli.h"

/* A parsed .npy header. */
typedef struct mpi_npy {
    uint64_t rows, cols;
    int itemsize; /* 8 or 4 */
    int swap;     /* big-endian data */
    uint64_t data_start;
} mpi_npy;

/* Parses the first `have` bytes b of a .npy file of file_size bytes into *h
 * (rows 0 for an empty file). If the header is longer than `have`, sets
 * *need_more to the bytes needed and returns CLI_OK: read them and call
 * again. Prints the diagnostic and returns CLI_INPUT on a bad header or a
 * size that does not match the shape. */
int mpi_npy_parse(const char *name, const unsigned char *b, size_t have, uint64_t file_size,
                  mpi_npy *h, size_t *need_more);

/* The .npy header of a rows x cols float64 array exactly as the
 * single-process program writes it; its length (0 if cap is too small). */
size_t mpi_npy_header(char *buf, size_t cap, uint64_t rows, uint64_t cols);

#endif
