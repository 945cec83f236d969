/* SPDX-License-Identifier: BSD-3-Clause */
/* Thread creation checked before an OpenMP region (threads.c). */
#ifndef L1S_THREADS_H
#define L1S_THREADS_H

/* libgomp prints and aborts the process when it cannot create a thread of
 * a team. Before the batch engine opens a region of want >= 2 threads it
 * starts want - 1 threads (default attributes, as libgomp's own, all alive
 * at once) and joins them: the return value is how many threads, the
 * caller included, could run (1..want). A region of that size then finds
 * the resources that were just free. Never prints or aborts. */
int l1s_threads_available(int want);

/* Built with ThreadSanitizer (gcc or clang). */
#if defined(__SANITIZE_THREAD__)
#define L1S_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define L1S_TSAN 1
#endif
#endif

/* libgomp is not instrumented, so TSan cannot see a parallel region's start
 * and end, nor its barriers. A release before a region (and by each worker
 * at its end or before a barrier) and an acquire by each worker at its
 * start (and after the region or the barrier) restate them, on one atomic
 * shared by every file that opens a region; no-ops outside TSan. */
void l1s_gomp_sync_release(void);
void l1s_gomp_sync_acquire(void);

#endif
