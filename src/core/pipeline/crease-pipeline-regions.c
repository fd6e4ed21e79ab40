/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The region analysis on the te grid (doc/algorithm.md §5): the distance map, λ_r and the
 * λ map, made again after a dab only for the labels it changed. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-pipeline-private.h"
#include "crease-regions.h"

static gboolean
params_differ (const CreaseParams *a, const CreaseParams *b)
{
  if (a->d0 != b->d0)
    return TRUE;
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    if (isnan (a->lambda_override[r]) != isnan (b->lambda_override[r])
        || (!isnan (a->lambda_override[r]) && a->lambda_override[r] != b->lambda_override[r]))
      return TRUE;
  return FALSE;
}

static void
box_add (CreaseBox *box, const CreaseBox *other)
{
  if (crease_box_empty (other))
    return;
  box->x0 = MIN (box->x0, other->x0);
  box->y0 = MIN (box->y0, other->y0);
  box->x1 = MAX (box->x1, other->x1);
  box->y1 = MAX (box->y1, other->y1);
}

/* The boxes of @set's labels in labels_te, found in set->box (which holds them all). */
static void
find_boxes (CreasePipeline *p, const CreaseRegionSet *set)
{
  const CreaseLabels *l = p->labels_te;
  const CreaseBox *box = &set->box;
  int end = box->x1 + 1;

  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (set->in[r])
      p->regions_boxes[r] = (CreaseBox) { G_MAXINT, G_MAXINT, -1, -1 };
  for (int y = box->y0; y <= box->y1; y++)
    {
      const guint8 *row = l->data + (gsize) y * l->width;

      for (int x = crease_next_nonzero (row, box->x0, end); x < end;
           x = crease_next_nonzero (row, x + 1, end))
        if (set->in[row[x]])
          box_add (&p->regions_boxes[row[x]], &(CreaseBox) { x, y, x, y });
    }
}

/* What changed in labels_te since the maps were made from regions_from: the labels on
 * either side of a change, and a box holding all their pixels then and now (their old
 * boxes and the changed box). regions_from becomes labels_te. FALSE when nothing changed. */
static gboolean
find_changes (CreasePipeline *p, CreaseRegionSet *set)
{
  CreaseLabels *was = p->regions_from;
  const CreaseLabels *now = p->labels_te;
  CreaseBox changed;

  memset (set->in, 0, sizeof set->in);
  changed = crease_labels_diff (was, now, set->in);
  if (crease_box_empty (&changed))
    return FALSE;
  set->box = changed;
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (set->in[r])
      box_add (&set->box, &p->regions_boxes[r]);
  find_boxes (p, set);
  for (int y = changed.y0; y <= changed.y1; y++)
    memcpy (was->data + (gsize) y * was->width + changed.x0,
            now->data + (gsize) y * now->width + changed.x0, changed.x1 - changed.x0 + 1);
  return TRUE;
}

/* The maps are made from labels_te as a whole: it becomes what they were made from. */
static void
keep_source (CreasePipeline *p)
{
  g_clear_pointer (&p->regions_from, crease_labels_free);
  p->regions_from = crease_labels_copy (p->labels_te);
  crease_labels_boxes (p->labels_te, p->regions_boxes, NULL);
}

static void
list_warnings (CreasePipeline *p)
{
  g_clear_pointer (&p->lambda_warnings, g_ptr_array_unref);
  p->lambda_warnings = g_ptr_array_new_with_free_func (g_free);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (p->region_warnings[r] != NULL)
      g_ptr_array_add (p->lambda_warnings, g_strdup (p->region_warnings[r]));
}

/* Whether dist, lambda_r and lambda_map are those of regions_from, whole. */
static gboolean
maps_kept (const CreasePipeline *p, gsize n)
{
  return p->regions_from != NULL && p->regions_from->width == p->labels_te->width
         && p->regions_from->height == p->labels_te->height && p->dist_stage.out != 0
         && p->lambda_stage.out != 0 && p->lambda_map_stage.out != 0 && p->dist_len == n
         && p->lambda_map_len == n;
}

void
crease_pipeline_run_regions (CreasePipeline *p, const CreaseParams *params,
                             CreaseResult *result)
{
  gsize n = (gsize) p->labels_te->width * p->labels_te->height;
  guint64 dist_keys[] = { p->labels_stage.out };
  guint64 lambda_keys[] = { p->labels_stage.out, p->plane_stage[CREASE_ROLE_SN].out,
                            p->plane_stage[CREASE_ROLE_TN].out };
  gboolean same_planes = p->lambda_stage.keys[1] == lambda_keys[1]
                         && p->lambda_stage.keys[2] == lambda_keys[2];
  gboolean kept = maps_kept (p, n), changed = FALSE, some;
  gboolean dist_stale = crease_stage_stale (&p->dist_stage, dist_keys, 1);
  gboolean lambda_stale = crease_stage_stale (&p->lambda_stage, lambda_keys, 3);
  const float *sn = crease_image_plane (p->plane[CREASE_ROLE_SN], 0);
  const float *tn = crease_image_plane (p->plane[CREASE_ROLE_TN], 0);
  guint64 map_keys[2];
  gint64 start = g_get_monotonic_time ();
  CreaseRegionSet set;

  if (kept && (dist_stale || lambda_stale))
    changed = find_changes (p, &set);
  /* Only the labels on either side of a change can have other distances or λ_r. */
  if (dist_stale && (!kept || changed))
    {
      crease_pipeline_floats (&p->dist, &p->dist_len, n);
      if (kept)
        crease_distance_transform_some (p->labels_te, &set, p->dist);
      else
        crease_distance_transform (p->labels_te, p->dist);
      crease_stage_produced (p, &p->dist_stage);
    }
  some = kept && same_planes;
  if (lambda_stale && (!some || changed))
    {
      crease_region_lambdas_some (p->labels_te, sn, tn, some ? &set : NULL, p->lambda_r,
                                  p->region_warnings);
      list_warnings (p);
      crease_stage_produced (p, &p->lambda_stage);
    }
  map_keys[0] = p->dist_stage.out;
  map_keys[1] = p->lambda_stage.out;
  if (crease_stage_stale (&p->lambda_map_stage, map_keys, 2)
      || params_differ (&p->lambda_params, params))
    {
      /* A new d0 or override, or new λ_r everywhere: every pixel. */
      some = some && changed && !params_differ (&p->lambda_params, params);
      for (int r = 0; r < CREASE_MAX_REGIONS; r++)
        p->lambda_used[r] = isnan (params->lambda_override[r]) ? p->lambda_r[r]
                                                               : params->lambda_override[r];
      crease_pipeline_floats (&p->lambda_map, &p->lambda_map_len, n);
      if (some)
        crease_lambda_map_some (p->labels_te, p->dist, p->lambda_used, params->d0, &set,
                                p->lambda_map);
      else
        crease_lambda_map (p->labels_te, p->dist, p->lambda_used, params->d0, p->lambda_map);
      p->lambda_params = *params;
      crease_stage_produced (p, &p->lambda_map_stage);
      crease_result_add_timing (result, "regions", crease_ms_since (start));
    }
  if (!kept)
    keep_source (p);
  for (guint i = 0; p->lambda_warnings != NULL && i < p->lambda_warnings->len; i++)
    g_ptr_array_add (result->warnings, g_strdup (g_ptr_array_index (p->lambda_warnings, i)));
  memcpy (result->lambda, p->lambda_used, sizeof result->lambda);
}

void
crease_pipeline_regions_free (CreasePipeline *p)
{
  g_clear_pointer (&p->dist, g_free);
  g_clear_pointer (&p->lambda_map, g_free);
  g_clear_pointer (&p->lambda_warnings, g_ptr_array_unref);
  g_clear_pointer (&p->regions_from, crease_labels_free);
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    g_clear_pointer (&p->region_warnings[r], g_free);
}
