/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Splitting a whole-image loop over the machine's two cores (private to the core). */
#pragma once

#include <glib.h>

G_BEGIN_DECLS

/* TRUE when a loop over @n_pixels is worth a second thread: on 1350 x 1350 grids two
 * threads pay (measured on the warp), below 2^18 pixels the thread start does not. */
gboolean crease_use_two_threads (gsize n_pixels);

/* Runs @func on @job0 here and on @job1 in a second thread (or here too, should the
 * thread not start). */
void crease_run_halves (GThreadFunc func, gpointer job0, gpointer job1);

G_END_DECLS
