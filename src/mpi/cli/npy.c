/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The .npy header, parsed once by rank 0 with the single-process program's
 * parser (src/cli/npy.c: the same formats, the same messages), and the
 * header that program writes, so that the output files are the same bytes.
 */
#include <stdio.h>
#include <string.h>

#include "mpi_cli.h"
#include "npy.h"

int mpi_npy_parse(const char *name, const unsigned char *b, size_t have, uint64_t file_size,
                  mpi_npy *h, size_t *need_more)
{
    memset(h, 0, sizeof *h);
    *need_more = 0;
    if (have == 0)
        return CLI_OK; /* empty: the caller's "no data" */
    cli_npy_info info;
    size_t need = 0;
    char why[512];
    int k = cli_npy_parse(b, have, have >= file_size, &info, &need, why, sizeof why);
    if (k == CLI_NPY_MORE) {
        if (need <= file_size) {
            *need_more = need; /* read that much and call again */
            return CLI_OK;
        }
        /* A header longer than the file: its message, as at the end. */
        k = cli_npy_parse(b, have, 1, &info, &need, why, sizeof why);
    }
    if (k != CLI_NPY_OK) {
        cli_error("%s: %s", name, why);
        return CLI_INPUT;
    }
    uint64_t found = file_size - info.data_start;
    if (found != info.rows * info.cols * info.itemsize) {
        cli_npy_size_message(&info, found, why, sizeof why);
        cli_error("%s: %s", name, why);
        return CLI_INPUT;
    }
    h->rows = info.rows;
    h->cols = info.cols;
    h->itemsize = (int)info.itemsize;
    h->swap = info.swap;
    h->data_start = info.data_start;
    return CLI_OK;
}

size_t mpi_npy_header(char *buf, size_t cap, uint64_t rows, uint64_t cols)
{
    return cli_npy_header(buf, cap, (size_t)rows, (size_t)cols, 0);
}
