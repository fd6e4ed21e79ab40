/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Hand-offs between threads made visible to ThreadSanitizer; nothing in other builds. */
#pragma once

#include <glib.h>

/* GLib 2.74 is not built with TSan: its thread pool's queue, GMutex, GCond, GOnce, main
 * context sources and reference counts run on atomics and futexes inside libglib, so TSan
 * sees no order between what one thread writes before a hand-off and what another reads
 * after it, and reports every such read. gcc defines __SANITIZE_THREAD__, clang has
 * __has_feature (thread_sanitizer). */
#if defined(__SANITIZE_THREAD__)
#define CREASE_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CREASE_TSAN 1
#endif
#endif

#ifdef CREASE_TSAN
#include <sanitizer/tsan_interface.h>
#endif

G_BEGIN_DECLS

/* What the calling thread did before crease_tsan_release (@addr) happens, for TSan,
 * before what a thread does after its next crease_tsan_acquire (@addr). */
static inline void
crease_tsan_release (const void *addr)
{
#ifdef CREASE_TSAN
  __tsan_release ((void *) addr);
#else
  (void) addr;
#endif
}

static inline void
crease_tsan_acquire (const void *addr)
{
#ifdef CREASE_TSAN
  __tsan_acquire ((void *) addr);
#else
  (void) addr;
#endif
}

/* g_mutex_lock(), g_mutex_unlock() and g_cond_wait() that TSan sees as a mutex: the
 * order they make, the locks held in its reports, lock-order inversions. */
static inline void
crease_mutex_lock (GMutex *mutex)
{
#ifdef CREASE_TSAN
  __tsan_mutex_pre_lock (mutex, 0);
#endif
  g_mutex_lock (mutex);
#ifdef CREASE_TSAN
  __tsan_mutex_post_lock (mutex, 0, 0);
#endif
}

static inline void
crease_mutex_unlock (GMutex *mutex)
{
#ifdef CREASE_TSAN
  __tsan_mutex_pre_unlock (mutex, 0);
#endif
  g_mutex_unlock (mutex);
#ifdef CREASE_TSAN
  __tsan_mutex_post_unlock (mutex, 0);
#endif
}

static inline void
crease_cond_wait (GCond *cond, GMutex *mutex)
{
#ifdef CREASE_TSAN
  __tsan_mutex_pre_unlock (mutex, 0);
  __tsan_mutex_post_unlock (mutex, 0);
#endif
  g_cond_wait (cond, mutex);
#ifdef CREASE_TSAN
  __tsan_mutex_pre_lock (mutex, 0);
  __tsan_mutex_post_lock (mutex, 0, 0);
#endif
}

/* g_cond_wait_until(), seen so. */
static inline gboolean
crease_cond_wait_until (GCond *cond, GMutex *mutex, gint64 end_time)
{
  gboolean signalled;

#ifdef CREASE_TSAN
  __tsan_mutex_pre_unlock (mutex, 0);
  __tsan_mutex_post_unlock (mutex, 0);
#endif
  signalled = g_cond_wait_until (cond, mutex, end_time);
#ifdef CREASE_TSAN
  __tsan_mutex_pre_lock (mutex, 0);
  __tsan_mutex_post_lock (mutex, 0, 0);
#endif
  return signalled;
}

G_END_DECLS
