/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Whole-image work: splitting loops over two threads, allocating planes. */
#include "config.h"

#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "crease-parallel.h"

#define HUGE_PAGE (2u << 20)
#define LARGE_BUFFER (4u << 20)

#define PARALLEL_PIXELS (1 << 18)

gboolean
crease_use_two_threads (gsize n_pixels)
{
  return n_pixels >= PARALLEL_PIXELS && g_get_num_processors () > 1;
}

void
crease_run_halves (GThreadFunc func, gpointer job0, gpointer job1)
{
  GThread *thread = g_thread_try_new ("crease-half", func, job1, NULL);

  func (job0);
  if (thread)
    g_thread_join (thread);
  else
    func (job1);
}

float *
crease_alloc_floats (gsize n_floats)
{
  gsize bytes = n_floats * sizeof (float);
  void *memory = NULL;

  g_return_val_if_fail (n_floats <= G_MAXSIZE / sizeof (float), NULL);
  if (bytes < LARGE_BUFFER || posix_memalign (&memory, HUGE_PAGE, bytes) != 0)
    return g_new0 (float, n_floats);
#ifdef MADV_HUGEPAGE
  madvise (memory, bytes, MADV_HUGEPAGE);
#endif
  memset (memory, 0, bytes);
  return memory;
}
