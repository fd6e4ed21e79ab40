/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline's warp stage: the maps from the te mesh to each photo's mesh, and the
 * planes resampled through them. */
#include "config.h"

#include <string.h>

#include "crease-pipeline-private.h"

/* A rectangle as a stage key, never 0; 0 stands for the whole grid. */
static guint64
area_key (const CreaseRect *area)
{
  if (area == NULL)
    return 0;
  return ((guint64) area->x | (guint64) area->y << 16 | (guint64) area->width << 32
          | (guint64) area->height << 48) + 1;
}

/* Whether @stage, made whole from what @keys' first @n name, serves a run that reads
 * only @area of it. */
static gboolean
whole_serves (const Stage *stage, const guint64 *keys, int n, const CreaseRect *area)
{
  return area != NULL && stage->out != 0 && stage->keys[n] == 0
         && memcmp (stage->keys, keys, n * sizeof (guint64)) == 0;
}

/* The maps whose meshes changed, together (one rasterisation of te), F_tn's on the whole
 * grid and the sources' on @area (NULL: whole). The whole grid every time: the mesh
 * placement is global (a least-squares similarity onto all the landmarks, then an
 * elastic solve), so one landmark moved moves nearly every vertex. */
static void
run_maps (CreasePipeline *p, const CreaseRect *area)
{
  const CreaseRect *tn = &p->box[CREASE_ROLE_TN];
  CreaseWarpMap *maps[3];
  const CreaseMesh *srcs[3];
  const CreaseRect *areas[3];
  int which[3], n = 0;

  for (int i = 0; i < 3; i++)
    {
      const CreaseRect *a = i == CREASE_ROLE_TN ? NULL : area;
      guint64 keys[] = { p->mesh_stage[i].out, p->mesh_stage[CREASE_ROLE_TE].out,
                         p->flip_stage.out, area_key (a) };

      if (whole_serves (&p->map_stage[i], keys, 3, a)
          || !crease_stage_stale (&p->map_stage[i], keys, 4))
        continue;
      if (p->map[i] == NULL || p->map[i]->width != tn->width || p->map[i]->height != tn->height)
        {
          g_clear_pointer (&p->map[i], crease_warp_map_free);
          p->map[i] = crease_warp_map_alloc (tn->width, tn->height);
        }
      maps[n] = p->map[i];
      srcs[n] = p->mesh[i];
      areas[n] = a;
      which[n++] = i;
    }
  if (n == 0)
    return;
  crease_warp_maps_update_in (maps, srcs, n, crease_pipeline_warp_topology (p),
                              p->mesh[CREASE_ROLE_TE], areas);
  for (int k = 0; k < n; k++)
    crease_stage_produced (p, &p->map_stage[which[k]]);
}

/* Plane @i warped through its map, on @area only (NULL: the whole grid). */
static gboolean
warp_one (CreasePipeline *p, int i, const CreaseRect *area)
{
  const CreaseRect *tn = &p->box[CREASE_ROLE_TN];
  guint64 identity = p->intensity == 0.0;
  guint64 keys[] = { p->map_stage[i].out, p->yuv_stage[i].out, identity, area_key (area) };
  Stage *stage = &p->warped_stage[i];
  CreaseImage *plane;

  if (identity && i == CREASE_ROLE_TN)
    {
      /* At intensity 0, V_te is V_tn: F_tn's warp is the identity, taken as such so
       * that the result is F_tn to the bit. */
      if (crease_stage_stale (stage, keys, 4))
        {
          if (p->plane[i] == p->warped[i])
            g_clear_pointer (&p->plane[i], crease_image_unref);
          g_clear_pointer (&p->warped[i], crease_image_unref);
          p->warped[i] = crease_image_ref (p->yuv[i]);
          crease_stage_produced (p, stage);
        }
      return FALSE;
    }
  if (whole_serves (stage, keys, 3, area) || !crease_stage_stale (stage, keys, 4))
    return FALSE;
  /* The plane used is rebuilt from this one: let go of it so that the buffer can be
   * rewritten in place. */
  if (p->plane[i] == p->warped[i])
    g_clear_pointer (&p->plane[i], crease_image_unref);
  plane = crease_pipeline_writable (&p->warped[i], tn->width, tn->height, p->yuv[i]->channels);
  if (area != NULL)
    crease_warp_image_rect (p->yuv[i], p->map[i], plane, area);
  else
    crease_warp_image_into (p->yuv[i], p->map[i], plane);
  crease_stage_produced (p, stage);
  return TRUE;
}

/* What a drag's preview of DaWF alone reads of sn and se on the te grid: the folds' box,
 * and BM with two pixels round it (the solve, λ_r and CorD read BM and its neighbours;
 * the range reads tn alone). Only while labels_te is held, so that it is known before
 * the maps and map[SE] stays whole for any run that warps the labels. NULL (the whole
 * grid) for any other run, or with nothing painted. */
static const CreaseRect *
sources_area (CreasePipeline *p, CreaseRunFlags flags, CreaseRect *area)
{
  const CreaseRect *folds;
  CreaseRect bm;
  int x0, y0, x1, y1;

  if (!p->folds_bm_only || !crease_pipeline_labels_held (p, flags)
      || !crease_labels_bounds (p->labels_te, &bm))
    return NULL;
  x0 = MAX (bm.x - 2, 0);
  y0 = MAX (bm.y - 2, 0);
  x1 = MIN (bm.x + bm.width + 2, p->labels_te->width);
  y1 = MIN (bm.y + bm.height + 2, p->labels_te->height);
  folds = crease_pipeline_folds_box (p);
  if (folds != NULL)
    {
      x0 = MIN (x0, folds->x);
      y0 = MIN (y0, folds->y);
      x1 = MAX (x1, folds->x + folds->width);
      y1 = MAX (y1, folds->y + folds->height);
    }
  *area = (CreaseRect) { x0, y0, x1 - x0, y1 - y0 };
  return area;
}

void
crease_pipeline_run_warps (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result)
{
  gint64 start = g_get_monotonic_time ();
  CreaseRect rect = { 0, 0, 0, 0 };
  const CreaseRect *area = sources_area (p, flags, &rect);
  gboolean ran;
  double ms;

  run_maps (p, area);
  ran = warp_one (p, CREASE_ROLE_TN, NULL);
  ms = crease_ms_since (start);
  crease_pipeline_run_labels (p, flags, result);
  start = g_get_monotonic_time ();
  ran |= warp_one (p, CREASE_ROLE_SN, area);
  ran |= warp_one (p, CREASE_ROLE_SE, area);
  p->sources_area = (CreaseRect) { 0, 0, 0, 0 };
  if (p->warped_stage[CREASE_ROLE_SN].keys[3] != 0 || p->warped_stage[CREASE_ROLE_SE].keys[3] != 0)
    p->sources_area = rect;
  if (ran)
    crease_result_add_timing (result, "warp", ms + crease_ms_since (start));
}
