/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Whole-image work, private to the core: a parallel-for on one shared pool, big planes. */
#pragma once

#include <glib.h>

G_BEGIN_DECLS

/* The work of index @index out of @n. */
typedef void (*CreaseParallelFunc) (guint index, guint n, gpointer data);

/* The size of the thread pool that the whole process shares: g_get_num_processors().
 * A parallel-for runs on the pool and on its caller. */
guint crease_parallel_threads (void);

/* How many pieces to cut a loop over @n_pixels into: crease_parallel_threads() on large
 * grids, 1 below 2^18 pixels, where handing out the pieces costs more than it saves. */
guint crease_parallel_chunks (gsize n_pixels);

/* Runs @func (i, @n, @data) for every i in [0, @n), on the calling thread and the shared
 * pool, and returns when all have finished. @func must be safe to run concurrently. */
void crease_parallel_for (guint n, CreaseParallelFunc func, gpointer data);

/* Returns (transfer full, free with g_free) @n_floats zeroed floats. Large buffers are
 * backed by transparent huge pages where the kernel offers them on request: here a
 * fresh 4 KiB page costs ~2 µs to fault in, so a cold 1350 x 1350 run spent tens of ms
 * faulting in its planes. */
float *crease_alloc_floats (gsize n_floats);
/* The same, not cleared: for a buffer whose every float is written before it is read
 * (clearing a fresh huge page costs as much as the kernel's own clearing of it). */
float *crease_alloc_floats_unset (gsize n_floats);
/* @n bytes, not cleared, on huge pages when large (as crease_alloc_floats()): a decoded
 * 12 MP photo otherwise takes 9000 page faults. NULL when out of memory. Free with
 * g_free(). */
guint8 *crease_try_alloc_bytes (gsize n);

/* For a program's main(), before any thread starts: malloc's heap reserved and on huge
 * pages (glibc; elsewhere nothing), so that a cold run's fresh planes fault in by 2 MiB. */
void crease_heap_on_huge_pages (void);

G_END_DECLS
