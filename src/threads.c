/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The check behind l1s_threads_available: the threads wait, all alive, until
 * the last one has been created (so the probe needs what a team needs at
 * once), then exit and are joined. It cannot rule out another process
 * taking the same resources between the check and libgomp's own creation:
 * the README (Design, "never aborts") says so.
 */
#include "threads.h"

#include <pthread.h>
#include <stdlib.h>

#ifdef L1S_TSAN
#include <stdatomic.h>
static atomic_uint gomp_sync;
void l1s_gomp_sync_release(void)
{
    atomic_fetch_add_explicit(&gomp_sync, 1, memory_order_release);
}
void l1s_gomp_sync_acquire(void)
{
    (void)atomic_load_explicit(&gomp_sync, memory_order_acquire);
}
#else
void l1s_gomp_sync_release(void) {}
void l1s_gomp_sync_acquire(void) {}
#endif

typedef struct probe {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int released;
} probe;

static void *wait_release(void *arg)
{
    probe *p = arg;
    pthread_mutex_lock(&p->mu);
    while (!p->released)
        pthread_cond_wait(&p->cv, &p->mu);
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

int l1s_threads_available(int want)
{
    if (want < 2)
        return 1;
    pthread_t *tid = malloc((size_t)(want - 1) * sizeof *tid);
    if (!tid)
        return 1;
    probe p = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, 0};
    int started = 0;
    while (started < want - 1 && pthread_create(&tid[started], NULL, wait_release, &p) == 0)
        started++;
    pthread_mutex_lock(&p.mu);
    p.released = 1;
    pthread_cond_broadcast(&p.cv);
    pthread_mutex_unlock(&p.mu);
    for (int i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    free(tid);
    return started + 1;
}
