/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Primitives on one plane or mask: bilinear sampling and 8-connected components. */
#pragma once

#include <glib.h>

G_BEGIN_DECLS

/* @plane (@width × @height, row-major) at (@x, @y), bilinear, (@x, @y) clamped into the
 * plane first (±inf to the edge); computed in double, or (bilinearf) in float. A NaN @x
 * or @y gives NaN. */
double crease_plane_bilinear (const float *plane, int width, int height, double x, double y);
float crease_plane_bilinearf (const float *plane, int width, int height, float x, float y);

/* Labels the 8-connected components of the non-zero pixels of @mask (@width wide).
 * @pixels lists those pixels' indices in raster order, @count of them. @comp (as large as
 * @mask) gets for each listed pixel its component, 0.., numbered in raster order of each
 * component's first pixel; its other entries are neither read nor written. Returns the
 * number of components. */
int crease_mask_components (const guint8 *mask, int width, const int *pixels, gsize count,
                            int *comp);

G_END_DECLS
