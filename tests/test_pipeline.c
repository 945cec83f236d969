/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The pipeline's scheduler (l1s_pipeline_run in src/pipeline.c) with test
 * tasks: every (stage, chunk) task runs exactly once, and only after every
 * row its windows read at the previous stage is done (the rows are derived
 * here from docs/method.md section 5: two on each side, the end windows for
 * the first and last two rows, wrapping on closed curves). A failing task
 * makes the run return its status without starting any task that needs it,
 * joins every worker and never hangs.
 */
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "engine.h"
#include "engine_support.h"

typedef struct tracker {
    pthread_mutex_t mu;
    size_t n;
    int closed, stages, threads;
    unsigned char *done; /* stages x n: row finished */
    unsigned *runs;      /* stages x n: times a row was computed */
    int violations;      /* a row started before a row it reads was done */
    int bad_worker;
    /* failure injection: the task holding row fail_row of fail_stage */
    int fail_stage;
    size_t fail_row;
    size_t tasks_run;
} tracker;

/* Rows of the previous stage read by row i (section 5). */
static size_t reads(const tracker *t, size_t i, size_t out[5])
{
    size_t n = t->n;
    if (t->closed) {
        for (size_t k = 0; k < 5; k++)
            out[k] = (i + 2 * n + k - 2) % n;
        return 5;
    }
    if (n < 5) {
        for (size_t k = 0; k < n; k++)
            out[k] = k;
        return n;
    }
    size_t first = i < 2 ? 0 : i + 3 > n ? n - 5 : i - 2;
    for (size_t k = 0; k < 5; k++)
        out[k] = first + k;
    return 5;
}

static l1s_status track(void *ctx, int stage, size_t lo, size_t hi, int worker)
{
    tracker *t = ctx;
    pthread_mutex_lock(&t->mu);
    if (worker < 0 || worker >= (t->threads < 1 ? 1 : t->threads))
        t->bad_worker = 1;
    int fail = 0;
    for (size_t i = lo; i < hi; i++) {
        size_t r[5], k = reads(t, i, r);
        if (stage > 1)
            for (size_t a = 0; a < k; a++)
                if (!t->done[(size_t)(stage - 2) * t->n + r[a]])
                    t->violations++;
        t->runs[(size_t)(stage - 1) * t->n + i]++;
        if (stage == t->fail_stage && i == t->fail_row)
            fail = 1;
    }
    t->tasks_run++;
    pthread_mutex_unlock(&t->mu);
    if (fail)
        return L1S_ERR_CALLBACK; /* any status: the run must return it */
    /* Some work outside the lock, so tasks overlap. */
    volatile double x = 0;
    for (size_t i = 0; i < (hi - lo) * 200; i++)
        x += (double)i;
    pthread_mutex_lock(&t->mu);
    for (size_t i = lo; i < hi; i++)
        t->done[(size_t)(stage - 1) * t->n + i] = 1;
    pthread_mutex_unlock(&t->mu);
    return L1S_OK;
}

static void tracker_init(tracker *t, size_t n, int closed, int stages, int threads)
{
    memset(t, 0, sizeof *t);
    pthread_mutex_init(&t->mu, NULL);
    t->n = n;
    t->closed = closed;
    t->stages = stages;
    t->threads = threads;
    t->done = calloc((size_t)stages * n, 1);
    t->runs = calloc((size_t)stages * n, sizeof *t->runs);
    assert_non_null(t->done);
    assert_non_null(t->runs);
    t->fail_stage = 0;
}

static void tracker_free(tracker *t)
{
    pthread_mutex_destroy(&t->mu);
    free(t->done);
    free(t->runs);
}

static void test_dependencies(void **state)
{
    (void)state;
    static const size_t lengths[] = {2, 3, 4, 5, 6, 9, 13, 29, 57, 64, 65, 200};
    static const size_t chunks[] = {1, 2, 3, 4, 7, 64};
    static const int threads[] = {1, 2, 3, 8};
    double du[256]; /* the scheduler never reads the steps */
    for (size_t i = 0; i < 256; i++)
        du[i] = 1;
    int problems = 0;
    for (size_t a = 0; a < sizeof lengths / sizeof lengths[0]; a++)
        for (size_t b = 0; b < sizeof chunks / sizeof chunks[0]; b++)
            for (size_t c = 0; c < sizeof threads / sizeof threads[0]; c++)
                for (int closed = 0; closed <= 1; closed++) {
                    size_t n = lengths[a];
                    int stages = 1 + (int)((a + b + c) % 4);
                    l1s_seq s = {n, 1, du, closed, L1S_FRAME_AXES, NULL};
                    tracker t;
                    tracker_init(&t, n, closed, stages, threads[c]);
                    l1s_status st = l1s_pipeline_run(&s, stages, chunks[b], threads[c],
                                                     (int)(b % 2), track, &t);
                    int ok = st == L1S_OK && t.violations == 0 && !t.bad_worker;
                    for (size_t i = 0; i < (size_t)stages * n; i++)
                        ok &= t.runs[i] == 1;
                    if (!ok && problems++ < 10)
                        print_message("n=%zu chunk=%zu threads=%d closed=%d stages=%d: st=%d "
                                      "violations=%d\n",
                                      n, chunks[b], threads[c], closed, stages, (int)st,
                                      t.violations);
                    tracker_free(&t);
                }
    assert_int_equal(problems, 0);
}

/* A task fails: the run returns its status, no task that needs it starts,
 * all workers are joined, no hang (the watchdog in main). */
static void test_failure(void **state)
{
    (void)state;
    double du[400]; /* the scheduler never reads the steps */
    for (size_t i = 0; i < 400; i++)
        du[i] = 1;
    int base = eng_thread_count();
    assert_true(base >= 1);
    static const int threads[] = {1, 2, 3, 8};
    int problems = 0;
    for (int closed = 0; closed <= 1; closed++)
        for (size_t c = 0; c < sizeof threads / sizeof threads[0]; c++)
            for (int fs = 1; fs <= 3; fs++)
                for (size_t row = 0; row < 400; row += 133) {
                    size_t n = 400;
                    l1s_seq s = {n, 1, du, closed, L1S_FRAME_AXES, NULL};
                    tracker t;
                    tracker_init(&t, n, closed, 3, threads[c]);
                    t.fail_stage = fs;
                    t.fail_row = row;
                    l1s_status st = l1s_pipeline_run(&s, 3, 7, threads[c], 0, track, &t);
                    int ok = st == L1S_ERR_CALLBACK && t.violations == 0;
                    /* The failed task's rows are never done, so a task that
                     * reads them would count as a violation; nothing ran twice. */
                    for (size_t i = 0; i < 3 * n; i++)
                        ok &= t.runs[i] <= 1;
                    ok &= t.runs[(size_t)(fs - 1) * n + row] == 1;
                    ok &= eng_wait_thread_count(base) == base;
                    if (!ok && problems++ < 10)
                        print_message("fail at stage %d row %zu, threads %d closed %d: st=%d "
                                      "violations=%d\n",
                                      fs, row, threads[c], closed, (int)st, t.violations);
                    tracker_free(&t);
                }
    assert_int_equal(problems, 0);
}

/* The first task of all fails: nothing else of stage 2 or 3 can run. */
static void test_failure_first(void **state)
{
    (void)state;
    double du[100]; /* the scheduler never reads the steps */
    for (size_t i = 0; i < 100; i++)
        du[i] = 1;
    l1s_seq s = {100, 1, du, 0, L1S_FRAME_AXES, NULL};
    tracker t;
    tracker_init(&t, 100, 0, 3, 1);
    t.fail_stage = 1;
    t.fail_row = 0;
    assert_int_equal(l1s_pipeline_run(&s, 3, 10, 1, 0, track, &t), L1S_ERR_CALLBACK);
    /* One thread: the failing task was the first; nothing ran after it. */
    assert_int_equal(t.tasks_run, 1);
    tracker_free(&t);
}

static void test_arguments(void **state)
{
    (void)state;
    double du[4] = {1, 1, 1, 1};
    l1s_seq s = {4, 1, du, 0, L1S_FRAME_AXES, NULL};
    tracker t;
    tracker_init(&t, 4, 0, 1, 1);
    assert_int_equal(l1s_pipeline_run(NULL, 1, 1, 1, 0, track, &t), L1S_ERR_NULL);
    assert_int_equal(l1s_pipeline_run(&s, 1, 1, 1, 0, NULL, &t), L1S_ERR_NULL);
    assert_int_equal(l1s_pipeline_run(&s, 0, 1, 1, 0, track, &t), L1S_ERR_ARG);
    assert_int_equal(t.tasks_run, 0);
    tracker_free(&t);
}

int main(void)
{
    eng_watchdog(300);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dependencies),
        cmocka_unit_test(test_failure),
        cmocka_unit_test(test_failure_first),
        cmocka_unit_test(test_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
