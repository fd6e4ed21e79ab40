/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Colours of regions and landmark parts, and textures built from core images (region
 * overlays, heat maps). Texture builders are safe on the worker thread. */
#pragma once

#include <gtk/gtk.h>

#include "crease-image.h"
#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Colour of region @r (1..8; others cycle). */
void crease_region_color (int r, GdkRGBA *color);
/* Colour of a landmark part. */
void crease_part_color (CreasePart part, GdkRGBA *color);

/* Returns (transfer full) an RGB texture of @image (1 or 3 channels). */
GdkTexture *crease_texture_from_image (const CreaseImage *image);
/* Returns (transfer full) an RGBA texture: region colours where label > 0, transparent
 * elsewhere. */
GdkTexture *crease_texture_from_labels (const CreaseLabels *labels);
/* Updates the RGBA bytes @rgba (4 * width per row) of @labels in the rectangle given. */
void crease_labels_to_rgba (const CreaseLabels *labels, guint8 *rgba, int x, int y, int width,
                            int height);
/* Returns (transfer full) a diverging heat map of a 1-channel image: blue below 0, white
 * at 0, red above, saturating at +-@scale. */
GdkTexture *crease_texture_heat (const CreaseImage *plane, double scale);
/* A heat-map scale for @plane: its 99th percentile of |value|, at least 1. */
double crease_heat_scale (const CreaseImage *plane);

G_END_DECLS
