/* SPDX-License-Identifier: BSD-3-Clause */
/* The Hermite segment in Bernstein form: the conversion weights (the row
 * itself and the powers of du are inline in hermite.h, for the build loop). */
#include "hermite.h"

static double binomial(int n, int k)
{
    /* Exact in double for n <= 33: every partial product is an integer
     * below 2^53. */
    double c = 1.0;
    for (int i = 1; i <= k; i++)
        c = c * (double)(n - k + i) / (double)i;
    return c;
}

void l1s_hermite_weights(int order, double *w)
{
    int n = 2 * order + 1, k1 = order + 1;
    for (int j = 0; j <= order; j++)
        for (int i = 0; i <= order; i++)
            w[j * k1 + i] = i <= j ? binomial(j, i) / binomial(n, i) : 0.0;
}
