/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Result pictures as grids of tile textures, made on the worker thread: a new result
 * makes again only the tiles whose pixels changed (GTK 4.8 has no partial texture
 * update), and the view draws the grid. */
#pragma once

#include <gtk/gtk.h>

#include "crease-image.h"
#include "crease-labels.h"
#include "crease-view-transform.h"

G_BEGIN_DECLS

/* Te pixels a side of a tile: a multiple of the pyramid's coarsest pixel (32). */
#define CREASE_TILE_SIZE 256

/* The worker's state of one kind of picture (a method's RGB, a heat map, the region
 * map) between results: each level of its pyramid whole, the last tiles and what they
 * were made from. Worker thread only. */
typedef struct _CreaseTiler CreaseTiler;

CreaseTiler *crease_tiler_new (void);
void crease_tiler_free (CreaseTiler *tiler);

/* (transfer full) A texture standing for the frame of @base (crease_texture_get_base())
 * with @image (1 or 3 channels) drawn over it at (@x, @y), as a grid of tiles. Tiles
 * whose pixels are those of the last call's are the last call's; when none changed, the
 * texture is the last one. @image is kept (a reference) to compare the next one with. */
GdkTexture *crease_tiler_image (CreaseTiler *tiler, GdkTexture *base, CreaseImage *image,
                                int x, int y);
/* The same for the heat map of @plane saturating at @scale (crease_texture_heat_at()). */
GdkTexture *crease_tiler_heat (CreaseTiler *tiler, GdkTexture *base, CreaseImage *plane,
                               double scale, int x, int y);
/* The same, told that only the pixels of @changed (of @image; NULL: any) can differ from
 * the last call's: the other tiles are not looked at, and @image is not kept. */
GdkTexture *crease_tiler_image_in (CreaseTiler *tiler, GdkTexture *base, CreaseImage *image,
                                   int x, int y, const CreaseRect *changed);
GdkTexture *crease_tiler_heat_in (CreaseTiler *tiler, GdkTexture *base, CreaseImage *plane,
                                  double scale, int x, int y, const CreaseRect *changed);
/* The region map of the te grid @labels at (@x, @y) of a frame of @frame_width ×
 * @frame_height, transparent elsewhere (crease_texture_from_labels() of the pasted map). */
GdkTexture *crease_tiler_labels (CreaseTiler *tiler, CreaseLabels *labels, int x, int y,
                                 int frame_width, int frame_height);
/* Asked before each tile is made: TRUE stops the call, which returns NULL and leaves the
 * tiler as it was (the next call makes what this one would have). @stop NULL: never. */
typedef gboolean (*CreaseTilerStop) (gpointer data);
void crease_tiler_set_stop (CreaseTiler *tiler, CreaseTilerStop stop, gpointer data);
/* How many tiles the last call made anew. */
guint crease_tiler_get_made (CreaseTiler *tiler);

/* TRUE for a texture of crease_tiler_*(). */
gboolean crease_texture_is_tiled (GdkTexture *texture);
/* The frame a tiled texture stands for, with where its grid lies in it. */
void crease_tiles_get_frame (GdkTexture *texture, int *frame_width, int *frame_height);
/* The number of tiles, and the (transfer none) surface of tile @i at pyramid @level
 * (tiles of nothing but transparent pixels are NULL): for tests. */
int crease_tiles_get_n (GdkTexture *texture);
cairo_surface_t *crease_tiles_get_surface (GdkTexture *texture, int i, int level);
/* (transfer full) Level @level of the grid as one surface (the tiles without their
 * borders of their neighbours' pixels), and its place in the frame in @x, @y. */
cairo_surface_t *crease_tiles_flatten (GdkTexture *texture, int level, int *x, int *y);

/* Draws the grid under the view transform @vt, as the canvas draws a texture: each tile
 * clipped to its own device pixels, sampling a border of its neighbours' pixels, so that
 * no seam shows at any zoom. */
void crease_tiles_draw (GdkTexture *texture, cairo_t *cr, const CreaseViewTransform *vt,
                        double alpha);
/* The same with texture nodes, for GPU renderers. */
void crease_tiles_append (GdkTexture *texture, GtkSnapshot *snapshot,
                          const CreaseViewTransform *vt, double alpha);

G_END_DECLS
