/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Colours of regions and landmark parts, and textures built from core images (region
 * overlays, heat maps). Texture builders are safe on the worker thread. */
#pragma once

#include <gtk/gtk.h>

#include "crease-labels.h"
#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Colour of region @r (1..8; others cycle). */
void crease_region_color (int r, GdkRGBA *color);
/* Replaces the colour of region @r (1..8), e.g. from the preferences; main thread, before
 * the windows that use it are made. */
void crease_region_color_set (int r, const GdkRGBA *color);
/* Colour of the outline of the mouth filled from the source (mint: apart from the
 * region colours and from lips, teeth and skin). */
void crease_mouth_color (GdkRGBA *color);
/* Colour of a landmark part. */
void crease_part_color (CreasePart part, GdkRGBA *color);

/* Textures for the views. Each is a GdkTexture (built with gdk_memory_texture_new in
 * GDK_MEMORY_DEFAULT, cairo's ARGB32 layout) whose pixels are shared with a cairo image
 * surface, plus half, quarter, ... size copies (a mipmap pyramid) attached to it. GSK's
 * cairo renderer converts a texture node to a surface on every frame and scales it with
 * a box filter, which for four 1350x1350 views took most of a second per frame; the
 * canvas draws the pyramid level nearest its scale from these surfaces instead. Safe to
 * build on the worker thread (nothing is shared until handed over). */

/* Returns (transfer full) a texture of @image (1 or 3 channels, values rounded, clamped). */
GdkTexture *crease_texture_from_image (const CreaseImage *image);
/* The same for a photo, which must not change: the one texture of @image while any
 * holder keeps it (either thread). */
GdkTexture *crease_texture_from_photo (CreaseImage *image);
/* Returns (transfer full) region colours where label > 0, transparent elsewhere. */
GdkTexture *crease_texture_from_labels (const CreaseLabels *labels);
/* Returns (transfer full) a diverging heat map of a 1-channel image: blue below 0, white
 * at 0, red above, saturating at +-@scale. */
GdkTexture *crease_texture_heat (const CreaseImage *plane, double scale);
/* The heat map of a zero plane of this size (white), its pixels 8-bit RGB and its
 * levels made as shown, as a photo's. */
GdkTexture *crease_texture_white (int width, int height);
/* A texture of @image (resp. the heat map of @plane) that stands for the whole frame of
 * @base (made by these functions), drawn over it at (@x, @y), inside it: only the te grid
 * is converted per result. crease_texture_get_base() tells; the frame's size is @base's. */
GdkTexture *crease_texture_from_image_at (GdkTexture *base, const CreaseImage *image, int x,
                                          int y);
GdkTexture *crease_texture_heat_at (GdkTexture *base, const CreaseImage *plane, double scale,
                                    int x, int y);
/* (transfer none) The frame @texture is drawn over, with its place in @x, @y (in the
 * texture's own pixels), or NULL (and 0, 0) for a texture of a whole frame. */
GdkTexture *crease_texture_get_base (GdkTexture *texture, int *x, int *y);
/* The size of the frame @texture stands for: its base's, else its own. */
int crease_texture_get_frame_width (GdkTexture *texture);
int crease_texture_get_frame_height (GdkTexture *texture);
/* The same heat map as a cairo image surface (transfer full), for drawing sheets. */
cairo_surface_t *crease_surface_heat (const CreaseImage *plane, double scale);

/* Marks @texture as made from an image reduced @factor times (a drag preview): it is
 * shown at @factor times its size. */
void crease_texture_set_reduction (GdkTexture *texture, int factor);
int crease_texture_get_reduction (GdkTexture *texture);

/* (transfer none) The surface to draw @texture with at view scale @scale (view pixels
 * per image pixel), and in @level_scale how many image pixels one of its pixels covers
 * (1, 2, 4, ...; times the reduction). Builds the pyramid on first use for a texture made elsewhere. */
cairo_surface_t *crease_texture_get_surface (GdkTexture *texture, double scale,
                                             int *level_scale);

/* (transfer none) The same level as a texture, for GPU renderers, which scale textures
 * themselves but without mipmaps. */
GdkTexture *crease_texture_get_level (GdkTexture *texture, double scale, int *level_scale);
/* The level scale crease_texture_get_surface() would give, without making anything. */
int crease_texture_get_level_scale (GdkTexture *texture, double scale);
/* (transfer none) A surface of that level covering at least its pixels [@x0, @x1) ×
 * [@y0, @y1) and their neighbours, its pixel (0, 0) at level pixel (@x, @y): the whole
 * level, or of a photo's level 0 a part (made on the main thread, kept until the next
 * part asked for is elsewhere). */
cairo_surface_t *crease_texture_get_part (GdkTexture *texture, double scale, double x0,
                                          double y0, double x1, double y1, int *x, int *y);

/* Writes premultiplied ARGB32 region colours of @labels into @surface in the rectangle
 * given (map coordinates; a surface over part of the map is placed by its device offset),
 * and marks it dirty. */
void crease_labels_paint_surface (const CreaseLabels *labels, cairo_surface_t *surface, int x,
                                  int y, int width, int height);

/* For pictures built piecewise (crease-tiles.h): one row of @n pixels from (@x, @y) of
 * an image, a heat map or a region map, as these textures' pixels. */
void crease_image_row_argb (const CreaseImage *image, int x, int y, int n, guint32 *out);
void crease_heat_row_argb (const CreaseImage *plane, double scale, int x, int y, int n,
                           guint32 *out);
void crease_labels_row_argb (const CreaseLabels *labels, int x, int y, int n, guint32 *out);
/* The pixels [@x0, @x1) × [@y0, @y1) of a pyramid level from the level above it, of
 * @width × @height: the 2x2 box averages of premultiplied ARGB32 pixels, whose last column
 * and row repeat where that level is odd. @src holds the level above from its pixel
 * (@sx, @sy), @dst this level from (@dx, @dy): a whole picture's at (0, 0), or a tile's. */
void crease_surface_half_region (cairo_surface_t *src, int sx, int sy, int width, int height,
                                 cairo_surface_t *dst, int dx, int dy, int x0, int y0, int x1,
                                 int y1);
/* How many levels the pyramid of a @width × @height picture has (level 0 included). */
#define CREASE_PYRAMID_MAX_LEVELS 6
int crease_pyramid_levels (int width, int height);
/* A texture sharing @surface's pixels, which are never modified again. */
GdkTexture *crease_texture_wrap_surface (cairo_surface_t *surface);

G_END_DECLS
