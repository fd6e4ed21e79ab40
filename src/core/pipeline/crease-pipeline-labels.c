/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The region map on the te grid: warped whole, or after a dab only on the tiles that read
 * where the dab changed it. */
#include "config.h"

#include <string.h>

#include "crease-pipeline-private.h"

/* Which source pixels each tile reads, found again only for a new map. */
static void
find_reach (CreasePipeline *p)
{
  const CreaseLabels *src = p->labels_local;

  if (p->labels_reach != NULL && p->reach_map == p->map_stage[CREASE_ROLE_SE].out
      && p->reach_src_width == src->width && p->reach_src_height == src->height)
    return;
  g_free (p->labels_reach);
  p->labels_reach = crease_warp_labels_reach (p->map[CREASE_ROLE_SE], src->width, src->height,
                                              &p->reach_tiles_x, &p->reach_tiles_y);
  p->reach_map = p->map_stage[CREASE_ROLE_SE].out;
  p->reach_src_width = src->width;
  p->reach_src_height = src->height;
}

static gboolean
boxes_meet (const CreaseBox *a, const CreaseBox *b)
{
  return !crease_box_empty (a) && !crease_box_empty (b) && a->x0 <= b->x1 && b->x0 <= a->x1
         && a->y0 <= b->y1 && b->y0 <= a->y1;
}

/* labels_te warped again on the tiles that read inside @changed; returns how many of its
 * pixels changed. A tile that reads nothing there reads only pixels left as they were. */
static gsize
patch_labels (CreasePipeline *p, const CreaseBox *changed)
{
  const CreaseWarpMap *map = p->map[CREASE_ROLE_SE];
  gsize count = 0;

  find_reach (p);
  /* Results share the map (crease_pipeline_run_outputs()): a copy before it is written. */
  crease_labels_writable (&p->labels_te);
  for (int ty = 0; ty < p->reach_tiles_y; ty++)
    for (int tx = 0; tx < p->reach_tiles_x; tx++)
      {
        CreaseRect tile = { tx * CREASE_WARP_TILE, ty * CREASE_WARP_TILE, CREASE_WARP_TILE,
                            CREASE_WARP_TILE };

        if (!boxes_meet (&p->labels_reach[ty * p->reach_tiles_x + tx], changed))
          continue;
        tile.width = MIN (tile.width, map->width - tile.x);
        tile.height = MIN (tile.height, map->height - tile.y);
        count += crease_warp_labels_rect (p->labels_local, map, p->labels_te, &tile);
      }
  return count;
}

/* The BM pixels of labels_te in raster order; zero words are skipped. */
static void
list_bm (CreasePipeline *p)
{
  const guint8 *data = p->labels_te->data;
  int n = p->labels_te->width * p->labels_te->height;
  guint len = 0;

  /* Grown in doublings and written through a pointer: a g_array_append_val() a pixel
   * was most of this loop. */
  g_array_set_size (p->bm_pixels, 0);
  for (int i = crease_next_nonzero (data, 0, n); i < n; i = crease_next_nonzero (data, i + 1, n))
    {
      if (len == p->bm_pixels->len)
        g_array_set_size (p->bm_pixels, MAX (4096u, 2 * len));
      ((guint32 *) p->bm_pixels->data)[len++] = (guint32) i;
    }
  g_array_set_size (p->bm_pixels, len);
}

/* labels_te came from labels_warped_from through the map that is still map[SE]. */
static gboolean
can_patch (CreasePipeline *p, guint64 warped_map)
{
  const CreaseWarpMap *map = p->map[CREASE_ROLE_SE];

  return !p->aligned && p->labels_te != NULL && p->labels_warped_from != NULL
         && p->labels_stage.out != 0 && warped_map == p->map_stage[CREASE_ROLE_SE].out
         && p->labels_warped_from->width == p->labels_local->width
         && p->labels_warped_from->height == p->labels_local->height
         && p->labels_te->width == map->width && p->labels_te->height == map->height;
}

/* Held during a drag: only the map moved, the painting did not (see CreaseRunFlags). */
gboolean
crease_pipeline_labels_held (const CreasePipeline *p, CreaseRunFlags flags)
{
  return (flags & CREASE_RUN_PREVIEW) && p->labels_te && !p->aligned
         && p->labels_stage.keys[1] == p->labels_local_stage.out
         && p->labels_te->width == p->box[CREASE_ROLE_TN].width
         && p->labels_te->height == p->box[CREASE_ROLE_TN].height;
}

void
crease_pipeline_run_labels (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result)
{
  guint64 keys[] = { p->aligned ? 0 : p->map_stage[CREASE_ROLE_SE].out,
                     p->labels_local_stage.out };
  guint64 warped_map = p->labels_stage.keys[0];
  gint64 start = g_get_monotonic_time ();
  gboolean patch;

  if (crease_pipeline_labels_held (p, flags))
    return;
  patch = can_patch (p, warped_map);
  if (!crease_stage_stale (&p->labels_stage, keys, 2))
    return;
  if (patch)
    {
      CreaseBox changed = crease_labels_diff (p->labels_warped_from, p->labels_local, NULL);
      gsize count = crease_box_empty (&changed) ? 0 : patch_labels (p, &changed);

      g_clear_pointer (&p->labels_warped_from, crease_labels_free);
      p->labels_warped_from = crease_labels_ref (p->labels_local);
      /* The same map on the te grid: what was made from it stands. */
      if (count == 0)
        return;
    }
  else
    {
      g_clear_pointer (&p->labels_te, crease_labels_free);
      g_clear_pointer (&p->labels_warped_from, crease_labels_free);
      /* Shared: labels_te is written only through crease_labels_writable(). */
      if (p->aligned)
        p->labels_te = crease_labels_ref (p->labels_local);
      else
        {
          p->labels_te = crease_warp_labels (p->labels_local, p->map[CREASE_ROLE_SE]);
          p->labels_warped_from = crease_labels_ref (p->labels_local);
        }
    }
  list_bm (p);
  crease_stage_produced (p, &p->labels_stage);
  crease_result_add_timing (result, "labels", crease_ms_since (start));
}

void
crease_pipeline_labels_free (CreasePipeline *p)
{
  g_clear_pointer (&p->labels_te, crease_labels_free);
  g_clear_pointer (&p->labels_warped_from, crease_labels_free);
  g_clear_pointer (&p->labels_reach, g_free);
}

#define TILE CREASE_LABELS_BEFORE_TILE

void
crease_labels_before_clear (CreaseLabelsBefore *b)
{
  for (int i = 0; b->tiles != NULL && i < b->tiles_x * b->tiles_y; i++)
    g_free (b->tiles[i]);
  g_clear_pointer (&b->tiles, g_free);
  *b = (CreaseLabelsBefore) { 0 };
}

static void
grow_box (CreaseRect *box, int x, int y, int w, int h)
{
  int x1, y1;

  if (box->width <= 0)
    {
      *box = (CreaseRect) { x, y, w, h };
      return;
    }
  x1 = MAX (box->x + box->width, x + w);
  y1 = MAX (box->y + box->height, y + h);
  box->x = MIN (box->x, x);
  box->y = MIN (box->y, y);
  box->width = x1 - box->x;
  box->height = y1 - box->y;
}

static void
save_tile (CreaseLabelsBefore *b, const CreaseLabels *labels, int tx, int ty)
{
  guint8 **tile = &b->tiles[ty * b->tiles_x + tx];
  int x0 = tx * TILE, y0 = ty * TILE;
  int w = MIN (TILE, labels->width - x0), h = MIN (TILE, labels->height - y0);

  if (*tile != NULL)
    return;
  *tile = g_malloc ((gsize) TILE * TILE);
  for (int j = 0; j < h; j++)
    memcpy (*tile + (gsize) j * TILE, labels->data + (gsize) (y0 + j) * labels->width + x0, w);
  grow_box (&b->box, x0, y0, w, h);
}

void
crease_pipeline_share_labels (CreasePipeline *p)
{
  g_return_if_fail (p != NULL);
  p->labels_shared = TRUE;
}

void
crease_pipeline_labels_will_change (CreasePipeline *p, const CreaseLabels *labels,
                                    const CreaseRect *box)
{
  CreaseLabelsBefore *b = &p->labels_before;

  g_return_if_fail (p != NULL && labels != NULL && box != NULL);
  if (p->labels != labels || box->width <= 0 || box->height <= 0)
    return;
  g_return_if_fail (box->x >= 0 && box->y >= 0 && box->x + box->width <= labels->width
                    && box->y + box->height <= labels->height);
  if (b->tiles == NULL)
    {
      b->tiles_x = (labels->width + TILE - 1) / TILE;
      b->tiles_y = (labels->height + TILE - 1) / TILE;
      b->tiles = g_new0 (guint8 *, (gsize) b->tiles_x * b->tiles_y);
    }
  for (int ty = box->y / TILE; ty <= (box->y + box->height - 1) / TILE; ty++)
    for (int tx = box->x / TILE; tx <= (box->x + box->width - 1) / TILE; tx++)
      save_tile (b, labels, tx, ty);
}

CreaseLabels *
crease_labels_before_crop (const CreaseLabelsBefore *b, const CreaseLabels *labels,
                           const CreaseRect *box)
{
  CreaseLabels *crop = crease_labels_crop (labels, box);

  for (int ty = box->y / TILE; ty <= (box->y + box->height - 1) / TILE; ty++)
    for (int tx = box->x / TILE; tx <= (box->x + box->width - 1) / TILE; tx++)
      {
        const guint8 *tile = b->tiles[ty * b->tiles_x + tx];
        int x0 = MAX (box->x, tx * TILE), x1 = MIN (box->x + box->width, (tx + 1) * TILE);
        int y0 = MAX (box->y, ty * TILE), y1 = MIN (box->y + box->height, (ty + 1) * TILE);

        for (int y = y0; tile != NULL && y < y1; y++)
          memcpy (crop->data + (gsize) (y - box->y) * box->width + (x0 - box->x),
                  tile + (gsize) (y - ty * TILE) * TILE + (x0 - tx * TILE), x1 - x0);
      }
  return crop;
}
