/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The hwloc layer (src/topology.c): the physical core count of the allowed
 * cpuset, checked against Linux's own view (sched_getaffinity and
 * /sys/devices/system/cpu/cpuN/topology); the affinity mask is respected; the
 * OMP_NUM_THREADS rules of l1s_default_threads; pinning binds a worker to one
 * core and leaves the caller alone; the summary text and its truncation.
 */
#define _GNU_SOURCE
#include <pthread.h>
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "engine.h"
#include "engine_support.h"
#include "topology.h"

/* (package, core) of a CPU from sysfs, or -1. */
static long core_key(int cpu)
{
    char path[128];
    long core = -1, pkg = -1;
    snprintf(path, sizeof path, "/sys/devices/system/cpu/cpu%d/topology/core_id", cpu);
    FILE *f = fopen(path, "r");
    if (f) {
        if (fscanf(f, "%ld", &core) != 1)
            core = -1;
        fclose(f);
    }
    snprintf(path, sizeof path, "/sys/devices/system/cpu/cpu%d/topology/physical_package_id", cpu);
    f = fopen(path, "r");
    if (f) {
        if (fscanf(f, "%ld", &pkg) != 1)
            pkg = -1;
        fclose(f);
    }
    return core < 0 || pkg < 0 ? -1 : pkg * 100000 + core;
}

/* Distinct physical cores among the CPUs of a mask (sysfs), or -1. */
static int cores_of(const cpu_set_t *set)
{
    long keys[CPU_SETSIZE];
    int n = 0;
    for (int cpu = 0; cpu < CPU_SETSIZE; cpu++) {
        if (!CPU_ISSET(cpu, set))
            continue;
        long k = core_key(cpu);
        if (k < 0)
            return -1;
        int seen = 0;
        for (int i = 0; i < n; i++)
            seen |= keys[i] == k;
        if (!seen)
            keys[n++] = k;
    }
    return n;
}

/* Runs fn in a child process (fresh topology state) and returns its exit
 * status (0 = passed). */
static int in_child(int (*fn)(void))
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0)
        _exit(fn());
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int child_one_cpu(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) != 0)
        return 10;
    int first = -1;
    for (int cpu = 0; cpu < CPU_SETSIZE && first < 0; cpu++)
        if (CPU_ISSET(cpu, &set))
            first = cpu;
    CPU_ZERO(&set);
    CPU_SET(first, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0)
        return 11;
    unsetenv("OMP_NUM_THREADS");
    if (l1s_topology_cores() != 1)
        return 12;
    if (l1s_default_threads() != 1)
        return 13;
    return 0;
}

/* A process bound to one CPU has one core available (taskset -c N). */
static void test_affinity_respected(void **state)
{
    (void)state;
    assert_int_equal(in_child(child_one_cpu), 0);
}

static void test_cores_match_linux(void **state)
{
    (void)state;
    cpu_set_t set;
    assert_int_equal(sched_getaffinity(0, sizeof set, &set), 0);
    int expect = cores_of(&set);
    int cores = l1s_topology_cores();
    assert_true(cores >= 1);
    assert_true(cores <= CPU_COUNT(&set));
    if (expect > 0)
        assert_int_equal(cores, expect);
    else
        print_message("no sysfs topology: only the bounds were checked\n");
}

static void test_default_threads_env(void **state)
{
    (void)state;
    int cores = l1s_topology_cores();
    static const struct {
        const char *value;
        int threads; /* 0: the core count */
    } cases[] = {
        {"3", 3},  {"5,2", 5}, {" 4 ", 4}, {"1", 1},  {"0", 0},
        {"-2", 0}, {"abc", 0}, {"", 0},    {"2x", 0}, {"100000", 1024},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        assert_int_equal(setenv("OMP_NUM_THREADS", cases[k].value, 1), 0);
        int expect = cases[k].threads ? cases[k].threads : cores;
        if (l1s_default_threads() != expect)
            fail_msg("OMP_NUM_THREADS=\"%s\": %d threads, expected %d", cases[k].value,
                     l1s_default_threads(), expect);
    }
    assert_int_equal(unsetenv("OMP_NUM_THREADS"), 0);
    assert_int_equal(l1s_default_threads(), cores);
}

typedef struct pin_result {
    int worker, status;
    cpu_set_t set;
} pin_result;

static void *pin_thread(void *arg)
{
    pin_result *r = arg;
    r->status = l1s_topology_pin_self(r->worker);
    if (pthread_getaffinity_np(pthread_self(), sizeof r->set, &r->set) != 0)
        r->status = -2;
    return NULL;
}

/* A pinned worker runs on one core; workers 0 and 1 on different cores;
 * the calling thread's mask does not change. */
static void test_pin(void **state)
{
    (void)state;
    cpu_set_t before, after;
    assert_int_equal(sched_getaffinity(0, sizeof before, &before), 0);
    pin_result r[2];
    for (int w = 0; w < 2; w++) {
        pthread_t t;
        r[w].worker = w;
        assert_int_equal(pthread_create(&t, NULL, pin_thread, &r[w]), 0);
        assert_int_equal(pthread_join(t, NULL), 0);
        assert_int_equal(r[w].status, 0);
        assert_true(CPU_COUNT(&r[w].set) >= 1);
        if (cores_of(&before) > 0)
            assert_int_equal(cores_of(&r[w].set), 1);
        cpu_set_t inside;
        CPU_AND(&inside, &r[w].set, &before);
        assert_true(CPU_EQUAL(&inside, &r[w].set)); /* within the allowed set */
    }
    if (l1s_topology_cores() >= 2) {
        cpu_set_t both;
        CPU_AND(&both, &r[0].set, &r[1].set);
        assert_int_equal(CPU_COUNT(&both), 0);
    }
    /* A pinned pipeline leaves its caller unbound. */
    double du[200], p[200], out[400];
    for (int i = 0; i < 200; i++) {
        du[i] = 1;
        p[i] = (double)((i * 7919) % 13);
    }
    l1s_seq s = {200, 1, du, 0, L1S_FRAME_AXES, NULL};
    assert_int_equal(l1s_engine_pipeline(&s, 2, p, out, 3, 16, 1), L1S_OK);
    assert_int_equal(sched_getaffinity(0, sizeof after, &after), 0);
    assert_true(CPU_EQUAL(&before, &after));
}

static void test_summary(void **state)
{
    (void)state;
    size_t len = l1s_topology_summary(NULL, 0);
    assert_true(len > 0 && len < 4096);
    char full[4096], small[16];
    assert_int_equal(l1s_topology_summary(full, sizeof full), len);
    assert_int_equal(strlen(full), len);
    char line[64];
    snprintf(line, sizeof line, "default threads: %d ", l1s_default_threads());
    assert_non_null(strstr(full, line));
    snprintf(line, sizeof line, "allowed: %d core(s)", l1s_topology_cores());
    assert_non_null(strstr(full, line));
    assert_non_null(strstr(full, "package"));
    assert_non_null(strstr(full, "PU"));
    assert_non_null(strstr(full, "caches:"));
    assert_non_null(strstr(full, "pipeline"));
    memset(small, 'x', sizeof small);
    assert_int_equal(l1s_topology_summary(small, sizeof small), len);
    assert_int_equal(small[sizeof small - 1], '\0');
    assert_memory_equal(small, full, sizeof small - 1);
    small[0] = 'x';
    assert_int_equal(l1s_topology_summary(small, 1), len);
    assert_int_equal(small[0], '\0');
}

int main(void)
{
    eng_watchdog(120);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_affinity_respected),
        cmocka_unit_test(test_cores_match_linux),
        cmocka_unit_test(test_default_threads_env),
        cmocka_unit_test(test_pin),
        cmocka_unit_test(test_summary),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
