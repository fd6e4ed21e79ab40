/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Whole-image work: one parallel-for over a shared thread pool, allocating planes. */
#include "config.h"

#include <malloc.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "crease-parallel.h"
#include "crease-tsan.h"

#define HUGE_PAGE (2u << 20)
#define LARGE_BUFFER (4u << 20)

/* Below this many pixels a loop is not split: on 1350 x 1350 grids more threads pay
 * (measured on the warp), below 2^18 pixels handing out the work does not. */
#define PARALLEL_PIXELS (1 << 18)

/* One parallel-for: its indexes are handed out by an atomic counter to the caller and to
 * the pool's threads alike, so the caller never waits on work that has not started (a
 * nested parallel-for cannot deadlock), and the job lives until its last holder drops it. */
typedef struct ParallelJob ParallelJob;
struct ParallelJob {
  CreaseParallelFunc func;
  gpointer data;
  guint n;
  gint next;          /* atomic: the next index to run */
  gint left;          /* atomic: indexes not yet finished */
  gint refs;          /* atomic */
  GMutex lock;
  GCond done;
  guint wanted;       /* under pool_lock: pool threads still to join it */
  ParallelJob *queued; /* under pool_lock: the next job in the queue */
};

/* The pool: threads of its own on a queue of its own rather than a GThreadPool, whose
 * hand-off inside libglib ThreadSanitizer cannot see (crease-tsan.h); this one it sees. */
static GMutex pool_lock;
static GCond pool_wake;
static ParallelJob *queue_head, *queue_tail;
static guint n_threads;
static GOnce pool_once = G_ONCE_INIT;

static void
job_unref (ParallelJob *job)
{
  if (!g_atomic_int_dec_and_test (&job->refs))
    return;
  g_mutex_clear (&job->lock);
  g_cond_clear (&job->done);
  g_free (job);
}

static void
job_work (ParallelJob *job)
{
  for (;;)
    {
      guint i = (guint) g_atomic_int_add (&job->next, 1);

      if (i >= job->n)
        return;
      job->func (i, job->n, job->data);
      if (g_atomic_int_dec_and_test (&job->left))
        {
          g_mutex_lock (&job->lock);
          g_cond_signal (&job->done);
          g_mutex_unlock (&job->lock);
        }
    }
}

/* Called with pool_lock held. */
static ParallelJob *
queue_take (void)
{
  ParallelJob *job = queue_head;

  if (--job->wanted == 0)
    {
      queue_head = job->queued;
      if (queue_head == NULL)
        queue_tail = NULL;
    }
  return job;
}

static gpointer
pool_thread (gpointer data)
{
  crease_mutex_lock (&pool_lock);
  for (;;)
    {
      ParallelJob *job;

      while (queue_head == NULL)
        crease_cond_wait (&pool_wake, &pool_lock);
      job = queue_take ();
      crease_mutex_unlock (&pool_lock);
      job_work (job);
      job_unref (job);
      crease_mutex_lock (&pool_lock);
    }
  return NULL;
}

static void
queue_push (ParallelJob *job, guint helpers)
{
  crease_mutex_lock (&pool_lock);
  job->wanted = helpers;
  if (queue_tail != NULL)
    queue_tail->queued = job;
  else
    queue_head = job;
  queue_tail = job;
  if (helpers > 1)
    g_cond_broadcast (&pool_wake);
  else
    g_cond_signal (&pool_wake);
  crease_mutex_unlock (&pool_lock);
}

static gpointer
pool_init (gpointer data)
{
  /* One thread per core. The caller works too, so that a parallel-for of three loads
   * or conversions on two cores runs all three at once, as three threads of their own
   * did before the pool. */
  n_threads = MAX (1, g_get_num_processors ());
  for (guint k = 0; k < n_threads; k++)
    g_thread_unref (g_thread_new ("crease-pool", pool_thread, NULL));
  /* GOnce's own order is inside libglib too. */
  crease_tsan_release (&pool_once);
  return NULL;
}

guint
crease_parallel_threads (void)
{
  g_once (&pool_once, pool_init, NULL);
  crease_tsan_acquire (&pool_once);
  return n_threads;
}

guint
crease_parallel_chunks (gsize n_pixels)
{
  return n_pixels >= PARALLEL_PIXELS ? crease_parallel_threads () : 1;
}

void
crease_parallel_for (guint n, CreaseParallelFunc func, gpointer data)
{
  ParallelJob *job;
  guint helpers;

  g_return_if_fail (func != NULL);
  helpers = n > 0 ? MIN (n - 1, crease_parallel_threads ()) : 0;
  if (helpers == 0)
    {
      for (guint i = 0; i < n; i++)
        func (i, n, data);
      return;
    }
  job = g_new0 (ParallelJob, 1);
  *job = (ParallelJob) { func, data, n, 0, n, 1 + helpers };
  g_mutex_init (&job->lock);
  g_cond_init (&job->done);
  queue_push (job, helpers);
  job_work (job);
  g_mutex_lock (&job->lock);
  while (g_atomic_int_get (&job->left) > 0)
    g_cond_wait (&job->done, &job->lock);
  g_mutex_unlock (&job->lock);
  job_unref (job);
}

guint8 *
crease_try_alloc_bytes (gsize n)
{
  void *memory = NULL;

  if (n < LARGE_BUFFER)
    return g_try_malloc (n);
  if (posix_memalign (&memory, HUGE_PAGE, n) != 0)
    return NULL;
#ifdef MADV_HUGEPAGE
  madvise (memory, n, MADV_HUGEPAGE);
#endif
  return memory;
}

static float *
alloc_floats (gsize n_floats, gboolean zeroed)
{
  gsize bytes = n_floats * sizeof (float);
  void *memory = NULL;

  g_return_val_if_fail (n_floats <= G_MAXSIZE / sizeof (float), NULL);
  if (bytes < LARGE_BUFFER || posix_memalign (&memory, HUGE_PAGE, bytes) != 0)
    return zeroed ? g_new0 (float, n_floats) : g_new (float, n_floats);
#ifdef MADV_HUGEPAGE
  madvise (memory, bytes, MADV_HUGEPAGE);
#endif
  if (zeroed)
    memset (memory, 0, bytes);
  return memory;
}

float *
crease_alloc_floats (gsize n_floats)
{
  return alloc_floats (n_floats, TRUE);
}

float *
crease_alloc_floats_unset (gsize n_floats)
{
  return alloc_floats (n_floats, FALSE);
}

/* A cold run touches some 20 MB of fresh planes from malloc. On this VM each 4 KiB page
 * fault costs several µs (a cold aligned map spent three quarters of its CPU on 5000 of
 * them), so the heap is grown once to HEAP_RESERVE (address space only, committed as
 * touched) and put on huge pages: one fault per 2 MiB. All threads allocate from it (one
 * arena), planes up to 32 MiB come from it rather than from mmap, and it is not trimmed. */
#define HEAP_RESERVE (256u << 20)
#define HEAP_MMAP_THRESHOLD (32u << 20)

void
crease_heap_on_huge_pages (void)
{
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  void *volatile block;   /* volatile: the compiler drops a malloc that is only freed */
  uintptr_t lo, hi;

  mallopt (M_ARENA_MAX, 1);
  mallopt (M_MMAP_THRESHOLD, HEAP_MMAP_THRESHOLD);
  mallopt (M_TRIM_THRESHOLD, 2 * HEAP_RESERVE);
  mallopt (M_TOP_PAD, HEAP_RESERVE);
  lo = (uintptr_t) sbrk (0);
  block = malloc (HEAP_MMAP_THRESHOLD / 2);
  hi = (uintptr_t) sbrk (0);
  free (block);
  mallopt (M_TOP_PAD, HEAP_MMAP_THRESHOLD);
  lo = (lo + HUGE_PAGE - 1) & ~(uintptr_t) (HUGE_PAGE - 1);
  hi &= ~(uintptr_t) (HUGE_PAGE - 1);
  if (hi > lo)
    madvise ((void *) lo, hi - lo, MADV_HUGEPAGE);
#endif
}
