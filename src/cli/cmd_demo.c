/*
 * l1spline demo: a deterministic functional data set of plateaus joined by
 * steps, ramps and corners (no noise), fitted with K = 2; prints the time
 * and a few shape checks computed from the result: the L1 spline does not
 * overshoot at steps, is exactly flat inside plateaus and exactly linear
 * inside ramps.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

enum { PLATEAU = 0, RAMP = 1 };

typedef struct demo_set {
    size_t n;
    double *x, *y;
    unsigned char *kind; /* PLATEAU or RAMP: the segment the point belongs to */
    size_t *seg_lo;      /* first point of each point's segment */
    size_t *seg_hi;      /* last point of each point's segment */
    double *slope;       /* the ramp's slope (0 on plateaus) */
    size_t *steps;       /* indices j where y jumps between j-1 and j */
    size_t nsteps;
} demo_set;

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double unit(uint64_t *s)
{
    return (double)(splitmix(s) >> 11) * 0x1p-53;
}

static void demo_free(demo_set *g)
{
    free(g->x);
    free(g->y);
    free(g->kind);
    free(g->seg_lo);
    free(g->seg_hi);
    free(g->slope);
    free(g->steps);
}

/* Segments of 12..211 points; abscissae with spacing in [0.5, 1.5) (on a
 * dyadic grid so that ramps are exact in floating point). A plateau starts
 * with a jump (a step) or continues the previous value (a corner); a ramp
 * always continues the previous value (a corner at either end). */
static int generate(demo_set *g, size_t n)
{
    memset(g, 0, sizeof *g);
    g->n = n;
    g->x = malloc(n * sizeof(double));
    g->y = malloc(n * sizeof(double));
    g->kind = malloc(n);
    g->seg_lo = malloc(n * sizeof(size_t));
    g->seg_hi = malloc(n * sizeof(size_t));
    g->slope = malloc(n * sizeof(double));
    g->steps = malloc((n / 12 + 1) * sizeof(size_t));
    if (!g->x || !g->y || !g->kind || !g->seg_lo || !g->seg_hi || !g->slope || !g->steps)
        return CLI_INTERNAL;
    uint64_t seed = 20240601;
    double x = 0, level = 0;
    size_t i = 0;
    int prev = RAMP;
    while (i < n) {
        size_t len = 12 + (size_t)(splitmix(&seed) % 200);
        if (len > n - i)
            len = n - i;
        int kind = prev == RAMP ? PLATEAU : (splitmix(&seed) % 3 == 0 ? PLATEAU : RAMP);
        double slope = 0;
        if (kind == PLATEAU && i > 0 && splitmix(&seed) % 4 != 0) {
            level += (unit(&seed) < 0.5 ? -1 : 1) * (1 + floor(unit(&seed) * 64)) / 8;
            g->steps[g->nsteps++] = i;
        }
        if (kind == RAMP)
            slope = (unit(&seed) < 0.5 ? -1 : 1) * (1 + floor(unit(&seed) * 16)) / 64;
        double x0 = i > 0 ? g->x[i - 1] : 0, y0 = level;
        for (size_t k = 0; k < len; k++, i++) {
            if (i > 0)
                x += 0.5 + floor(unit(&seed) * 1024) / 1024;
            g->x[i] = x;
            g->y[i] = kind == RAMP ? y0 + slope * (x - x0) : level;
            g->kind[i] = (unsigned char)kind;
            g->seg_lo[i] = i - k;
            g->slope[i] = slope;
        }
        for (size_t k = i - len; k < i; k++)
            g->seg_hi[k] = i - 1;
        if (kind == RAMP)
            level = g->y[i - 1];
        prev = kind;
    }
    return CLI_OK;
}

int cli_cmd_demo(int argc, char **argv)
{
    cli_opts o = {.command = "demo", .order = 2, .points = 1000000};
    int rc = cli_parse(CLI_CMD_DEMO, argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? (cli_help_demo(), CLI_OK) : rc;
    demo_set g;
    size_t n = o.points, K = (size_t)o.order;
    double *all = NULL;
    l1s_curve *curve = NULL;
    if (generate(&g, n) != CLI_OK || !(all = malloc((K + 1) * n * sizeof(double)))) {
        cli_error("out of memory");
        rc = CLI_INTERNAL;
        goto end;
    }
    memcpy(all, g.y, n * sizeof(double));
    l1s_options lib;
    cli_lib_options(&o, &lib);
    l1s_report rep;
    double t0 = cli_now();
    l1s_status st = l1s_fit_functional(n, 1, g.x, g.y, &lib, all + n, &rep);
    double dt = cli_now() - t0;
    if (st != L1S_OK) {
        cli_error("demo: fit failed: %s", l1s_status_message(st));
        rc = CLI_INTERNAL;
        goto end;
    }
    st = l1s_curve_from_derivs(&curve, n, 1, o.order, 0, g.x, 0, all);
    if (st != L1S_OK) {
        cli_error("demo: building the spline failed: %s", l1s_status_message(st));
        rc = CLI_INTERNAL;
        goto end;
    }

    /* Overshoot (the Heaviside property): at every step between two
     * plateaus, the spline on the four intervals either side of the jump
     * against the two levels. */
    double worst = 0;
    size_t at_worst = 0, heaviside = 0;
    enum { PER = 32 };
    for (size_t s = 0; s < g.nsteps; s++) {
        size_t j = g.steps[s];
        if (g.kind[j - 1] != PLATEAU || g.kind[j] != PLATEAU || j - 1 < g.seg_lo[j - 1] + 4 ||
            j + 4 > g.seg_hi[j])
            continue;
        heaviside++;
        size_t lo = j - 5, hi = j + 4;
        double dmin = INFINITY, dmax = -INFINITY;
        for (size_t i = lo; i <= hi; i++) {
            dmin = fmin(dmin, g.y[i]);
            dmax = fmax(dmax, g.y[i]);
        }
        double t[PER], v[PER];
        for (size_t i = lo; i < hi; i++) {
            for (int k = 0; k < PER; k++)
                t[k] = g.x[i] + (g.x[i + 1] - g.x[i]) * (k + 0.5) / PER;
            if (l1s_curve_eval(curve, PER, t, 0, v, NULL) != L1S_OK)
                continue;
            double jump = fabs(g.y[j] - g.y[j - 1]);
            for (int k = 0; k < PER; k++) {
                double over = fmax(v[k] - dmax, dmin - v[k]) / jump;
                if (over > worst)
                    worst = over, at_worst = j;
            }
        }
    }

    /* Flat and linear parts: D^1..D^K at points 2K inside their segment
     * (their windows, iterated K times, see only that segment). */
    size_t flat = 0, flat_exact = 0, lin = 0, lin_exact = 0;
    double lin_err = 0;
    const double *d1 = all + n;
    for (size_t i = 0; i < n; i++) {
        if (i < g.seg_lo[i] + 2 * K || i + 2 * K > g.seg_hi[i])
            continue;
        int zero_higher = 1;
        for (size_t j = 2; j <= K; j++)
            zero_higher &= all[j * n + i] == 0;
        if (g.kind[i] == PLATEAU) {
            flat++;
            flat_exact += d1[i] == 0 && zero_higher;
        } else {
            lin++;
            lin_exact += d1[i] == g.slope[i] && zero_higher;
            lin_err = fmax(lin_err, fabs(d1[i] - g.slope[i]) / fabs(g.slope[i]));
        }
    }
    int threads = o.engine == L1S_ENGINE_SERIAL ? 1
                  : o.threads > 0               ? o.threads
                                                : l1s_default_threads();
    static const char *const engines[] = {"auto", "serial", "batch", "pipeline"};
    char all_d[32], high_d[32];
    snprintf(all_d, sizeof all_d, K == 1 ? "D^1" : "D^1..D^%d", o.order);
    snprintf(high_d, sizeof high_d, K == 2 ? ", D^2" : ", D^2..D^%d", o.order);
    printf("l1spline demo: %zu points (plateaus, steps, ramps, corners; no noise), K = %d\n", n,
           o.order);
    printf("fit:       %.3f s, %.2f million points/s (engine %s, %d thread%s)\n", dt,
           dt > 0 ? (double)n / dt * 1e-6 : 0.0, engines[o.engine], threads,
           threads == 1 ? "" : "s");
    printf("steps:     %zu, %zu between plateaus: largest overshoot %.3g of the step%s\n", g.nsteps,
           heaviside, worst, worst > 0 ? "" : " (none)");
    if (worst > 0)
        printf("           (at x = %.17g)\n", g.x[at_worst]);
    printf("plateaus:  %zu of %zu interior points have %s exactly 0\n", flat_exact, flat, all_d);
    printf("ramps:     %zu of %zu interior points have D^1 exactly the slope%s%s (largest "
           "relative D^1 error %.3g)\n",
           lin_exact, lin, K > 1 ? high_d : "", K > 1 ? " exactly 0" : "", lin_err);
    fflush(stdout);
    rc = ferror(stdout) ? CLI_INTERNAL : CLI_OK;
end:
    l1s_curve_free(curve);
    free(all);
    demo_free(&g);
    return rc;
}
