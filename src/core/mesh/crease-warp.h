/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3 resampling: each image from its own mesh onto the te mesh, triangle by
 * triangle. */
#pragma once

#include "crease-labels.h"
#include "crease-mesh.h"

G_BEGIN_DECLS

/* For every pixel (x, y) of the destination grid, the position in the source image that
 * the source mesh puts under it: (sx, sy) = sum of barycentric weights in the dst
 * triangle covering (x, y) times that triangle's source vertices. Pixels that no dst
 * triangle covers get NAN. Built in time linear in pixels + triangles. */
typedef struct {
  int width;
  int height;
  float *sx;
  float *sy;
} CreaseWarpMap;

/* Returns (transfer full) the map from @dst (on a @width x @height grid) to @src.
 * Both meshes are placements of @topology. */
CreaseWarpMap *crease_warp_map_new (const CreaseTopology *topology, const CreaseMesh *src,
                                    const CreaseMesh *dst, int width, int height);
/* The map from the @width x @height grid of @grid (placed on it by @topology, built on
 * @grid) to the image of @moved, whose mesh is placed on its own rest and unfolded by at
 * most CREASE_MESH_UNFOLD_LIMIT_IOD of @moved's eye distance. NULL where either mesh
 * folds beyond that, failing as crease_mesh_place() and crease_mesh_unfold() do with
 * @grid_what and @moved_what. */
CreaseWarpMap *crease_warp_map_unfolded (CreaseTopology *topology, const CreaseLandmarks *grid,
                                         const char *grid_what, const CreaseLandmarks *moved,
                                         const char *moved_what, int width, int height,
                                         GError **error);
void crease_warp_map_free (CreaseWarpMap *map);
/* Returns (transfer full) a map of that size whose content is undefined until updated. */
CreaseWarpMap *crease_warp_map_alloc (int width, int height);
/* Rewrites @map in place for new meshes on the same grid: a drag re-warps without the
 * page faults of fresh buffers. */
void crease_warp_map_update (CreaseWarpMap *map, const CreaseTopology *topology,
                             const CreaseMesh *src, const CreaseMesh *dst);
/* The same for @n_maps (1..3) maps of one size at once, map i from @srcs[i] to @dst:
 * the dst mesh is rasterised once for all of them. */
void crease_warp_maps_update (CreaseWarpMap *const *maps, const CreaseMesh *const *srcs,
                              int n_maps, const CreaseTopology *topology,
                              const CreaseMesh *dst);
/* The same, map i only inside @areas[i] (NULL, or a NULL entry: the whole grid; each
 * inside the grid); the other pixels of each map are left as they are. Every pixel
 * written holds what crease_warp_maps_update() gives it. */
void crease_warp_maps_update_in (CreaseWarpMap *const *maps, const CreaseMesh *const *srcs,
                                 int n_maps, const CreaseTopology *topology,
                                 const CreaseMesh *dst, const CreaseRect *const *areas);

/* Resamples every channel of @src through @map, bilinear, clamping at the source border;
 * uncovered pixels get 0. Returns (transfer full). */
CreaseImage *crease_warp_image (const CreaseImage *src, const CreaseWarpMap *map);
/* The same into @out (the map's size, @src's channel count), every pixel written. */
void crease_warp_image_into (const CreaseImage *src, const CreaseWarpMap *map,
                             CreaseImage *out);
/* The same inside @box only; the other pixels of @out are left as they are. */
void crease_warp_image_rect (const CreaseImage *src, const CreaseWarpMap *map,
                             CreaseImage *out, const CreaseRect *box);
/* Resamples a label map through @map, nearest neighbour; uncovered pixels get 0. */
CreaseLabels *crease_warp_labels (const CreaseLabels *src, const CreaseWarpMap *map);
/* The same into @out (the map's size) inside @box only; returns how many of its pixels
 * changed. */
gsize crease_warp_labels_rect (const CreaseLabels *src, const CreaseWarpMap *map,
                               CreaseLabels *out, const CreaseRect *box);

/* The side of the tiles of crease_warp_labels_reach(). */
#define CREASE_WARP_TILE 16
/* For each tile of CREASE_WARP_TILE² map pixels (raster order, @tiles_x × @tiles_y of
 * them), the box of the pixels of a @src_width × @src_height label map that
 * crease_warp_labels() reads for it; empty where it reads none. A change of the source
 * map outside a tile's box leaves that tile's labels as they are. Returns (transfer
 * full). */
CreaseBox *crease_warp_labels_reach (const CreaseWarpMap *map, int src_width, int src_height,
                                     int *tiles_x, int *tiles_y);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseWarpMap, crease_warp_map_free)

G_END_DECLS
