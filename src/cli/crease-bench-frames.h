/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli bench: photos of the frame-size cases (the bench pair padded into a frame). */
#pragma once

#include <glib.h>

G_BEGIN_DECLS

/* Writes into @dir the photos @photos (SN, SE, TN JPEGs with their .pts beside them, and
 * the SE region map) padded by mirroring into a @width × @height frame, the face at the
 * same pixel size, landmarks shifted with it: sn.jpg, se.jpg, tn.jpg, their .pts, and
 * se.labels.png (padded with 0). */
gboolean crease_bench_write_frame (const char *const photos[4], int width, int height,
                                   const char *dir, GError **error);
/* The four paths of a frame written by crease_bench_write_frame() (free each). */
void crease_bench_frame_paths (const char *dir, char *paths[4]);

G_END_DECLS
