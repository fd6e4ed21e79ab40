/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Splitting a whole-image loop over two threads. */
#include "config.h"

#include "crease-parallel.h"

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
