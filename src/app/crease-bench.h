/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease --bench-responsiveness: landmark move -> result on screen, and main-loop stalls. */
#pragma once

#include "crease-window.h"

G_BEGIN_DECLS

/* Loads the 136 -> 002 pair from CREASE_FACES_DIR into @window, moves a landmark through
 * the drag code path, prints the figures and quits the application. */
void crease_bench_start (CreaseWindow *window);

G_END_DECLS
