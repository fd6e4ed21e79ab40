/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Whole-image work: splitting loops over two cores, allocating planes (private to the core). */
#pragma once

#include <glib.h>

G_BEGIN_DECLS

/* TRUE when a loop over @n_pixels is worth a second thread: on 1350 x 1350 grids two
 * threads pay (measured on the warp), below 2^18 pixels the thread start does not. */
gboolean crease_use_two_threads (gsize n_pixels);

/* Returns (transfer full, free with g_free) @n_floats zeroed floats. Large buffers are
 * backed by transparent huge pages where the kernel offers them on request: here a
 * fresh 4 KiB page costs ~2 µs to fault in, so a cold 1350 x 1350 run spent tens of ms
 * faulting in its planes. */
float *crease_alloc_floats (gsize n_floats);

/* Runs @func on @job0 here and on @job1 in a second thread (or here too, should the
 * thread not start). */
void crease_run_halves (GThreadFunc func, gpointer job0, gpointer job1);

G_END_DECLS
