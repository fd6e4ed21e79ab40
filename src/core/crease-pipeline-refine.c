/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Beyond the paper, between the warp and the regions: the source pair densely aligned, the opened mouth filled. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-flow.h"
#include "crease-mouth.h"
#include "crease-pipeline-private.h"

/* Only D_src on and next to the regions is used (the mapping, λ, CorD): the flow is found
 * on their box widened by this much (its fade, 16 px, and context for the band). */
#define REGION_MARGIN_PX 24
/* The face box: the landmarks' bounding box, widened by this share of the IOD. */
#define FACE_MARGIN_IOD 0.3

void
crease_pipeline_resolve_switches (CreasePipeline *p, const CreaseParams *params,
                                  CreaseResult *result)
{
  p->mouth_used = params->mouth != CREASE_MOUTH_AUTO ? params->mouth
                  : p->aligned ? CREASE_MOUTH_TARGET : CREASE_MOUTH_SOURCE;
  p->align_used = params->align_source != CREASE_ALIGN_AUTO ? params->align_source
                  : p->aligned ? CREASE_ALIGN_OFF : CREASE_ALIGN_ON;
  p->colour_used = params->colour != CREASE_COLOUR_AUTO ? params->colour
                   : p->aligned ? CREASE_COLOUR_LUMA : CREASE_COLOUR_KEEP_CHROMA;
  /* Without landmarks there is no inner lip to fill. */
  if (p->aligned && p->mouth_used == CREASE_MOUTH_SOURCE)
    {
      g_ptr_array_add (result->warnings,
                       g_strdup ("the mouth is filled from the source only when the "
                                 "photos have landmarks: in aligned mode it is the target's"));
      p->mouth_used = CREASE_MOUTH_TARGET;
    }
  result->mouth = p->mouth_used;
  result->align_source = p->align_used;
  result->colour = p->colour_used;
}

void
crease_pipeline_refine_free (CreasePipeline *p)
{
  g_clear_pointer (&p->mouth_mask, crease_labels_free);
  g_clear_pointer (&p->mouth_solver, crease_dawf_solver_free);
}

static void
pass_through (CreasePipeline *p, CreaseRole role)
{
  g_clear_pointer (&p->plane[role], crease_image_unref);
  p->plane[role] = crease_image_ref (p->warped[role]);
}

/* The face box on the te grid: V_te's bounding box with a margin, or the whole grid. */
static void
face_box (CreasePipeline *p, int *x0, int *y0, int *x1, int *y1)
{
  const CreaseLandmarks *te = p->mesh_landmarks[CREASE_ROLE_TE];
  int w = p->warped[CREASE_ROLE_SN]->width, h = p->warped[CREASE_ROLE_SN]->height;
  double bx0 = G_MAXDOUBLE, by0 = G_MAXDOUBLE, bx1 = -G_MAXDOUBLE, by1 = -G_MAXDOUBLE, m;

  if (p->aligned || te == NULL)
    {
      *x0 = *y0 = 0;
      *x1 = w;
      *y1 = h;
      return;
    }
  for (int i = 0; i < te->n; i++)
    {
      bx0 = MIN (bx0, te->points[i].x);
      bx1 = MAX (bx1, te->points[i].x);
      by0 = MIN (by0, te->points[i].y);
      by1 = MAX (by1, te->points[i].y);
    }
  m = FACE_MARGIN_IOD * crease_landmarks_iod (te);
  *x0 = CLAMP ((int) floor (bx0 - m), 0, w);
  *y0 = CLAMP ((int) floor (by0 - m), 0, h);
  *x1 = CLAMP ((int) ceil (bx1 + m), 0, w);
  *y1 = CLAMP ((int) ceil (by1 + m), 0, h);
}

/* The box of the regions on the te grid, widened by REGION_MARGIN_PX, inside @x0..@y1;
 * an empty box if there are no regions. */
static void
region_box (const CreaseLabels *labels, int *x0, int *y0, int *x1, int *y1)
{
  int bx0 = G_MAXINT, by0 = G_MAXINT, bx1 = -1, by1 = -1;

  for (int y = *y0; labels && y < *y1; y++)
    for (int x = *x0; x < *x1; x++)
      if (labels->data[(gsize) y * labels->width + x])
        {
          bx0 = MIN (bx0, x);
          bx1 = MAX (bx1, x);
          by0 = MIN (by0, y);
          by1 = MAX (by1, y);
        }
  if (bx1 < 0)
    {
      *x1 = *x0;
      *y1 = *y0;
      return;
    }
  *x0 = MAX (*x0, bx0 - REGION_MARGIN_PX);
  *y0 = MAX (*y0, by0 - REGION_MARGIN_PX);
  *x1 = MIN (*x1, bx1 + 1 + REGION_MARGIN_PX);
  *y1 = MIN (*y1, by1 + 1 + REGION_MARGIN_PX);
}

static void
run_align (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result)
{
  gboolean on = p->align_used == CREASE_ALIGN_ON && !(flags & CREASE_RUN_PREVIEW);
  const CreaseImage *sn = p->warped[CREASE_ROLE_SN];
  gint64 start = g_get_monotonic_time ();
  CreaseImage *out;
  int x0, y0, x1, y1;
  double iod;

  face_box (p, &x0, &y0, &x1, &y1);
  if (on)
    region_box (p->labels_te, &x0, &y0, &x1, &y1);
  /* The box, not the painting, is the key: a stroke inside it re-aligns nothing. */
  guint64 keys[] = { p->warped_stage[CREASE_ROLE_SN].out, p->warped_stage[CREASE_ROLE_SE].out,
                     on, p->aligned ? 0 : p->mesh_stage[CREASE_ROLE_TE].out,
                     (guint64) x0 << 32 | (guint32) y0, (guint64) x1 << 32 | (guint32) y1 };

  if (!on)
    result->align_source = CREASE_ALIGN_OFF;
  if (!crease_stage_stale (&p->plane_stage[CREASE_ROLE_SN], keys, 6))
    return;
  if (!on)
    {
      pass_through (p, CREASE_ROLE_SN);
      crease_stage_produced (p, &p->plane_stage[CREASE_ROLE_SN]);
      return;
    }
  if (p->plane[CREASE_ROLE_SN] == p->warped[CREASE_ROLE_SN])
    g_clear_pointer (&p->plane[CREASE_ROLE_SN], crease_image_unref);
  out = crease_pipeline_writable (&p->plane[CREASE_ROLE_SN], sn->width, sn->height, 1);
  iod = p->aligned ? MIN (sn->width, sn->height) / 4.0
                   : crease_landmarks_iod (p->mesh_landmarks[CREASE_ROLE_TE]);
  crease_flow_align (crease_image_plane (p->warped[CREASE_ROLE_SE], 0),
                     crease_image_plane (sn, 0), crease_image_plane (out, 0), sn->width,
                     sn->height, x0, y0, x1, y1, CREASE_FLOW_ALPHA,
                     MAX (CREASE_FLOW_MIN_PX, CREASE_FLOW_MAX_IOD * iod));
  crease_stage_produced (p, &p->plane_stage[CREASE_ROLE_SN]);
  crease_result_add_timing (result, "align", crease_ms_since (start));
}

static gboolean
run_mouth (CreasePipeline *p, CreaseResult *result, GError **error)
{
  gboolean on = p->mouth_used == CREASE_MOUTH_SOURCE && !p->aligned;
  /* The landmarks the meshes were placed on: repaired (doc/algorithm.md §1) and unfolded
   * (§3), so that the inner lip filled is the one the warp moved. */
  guint64 keys[] = { p->warped_stage[CREASE_ROLE_TN].out, on,
                     p->aligned ? 0 : p->mesh_stage[CREASE_ROLE_TE].out,
                     p->aligned ? 0 : p->mesh_stage[CREASE_ROLE_TN].out,
                     p->aligned ? 0 : p->mesh_stage[CREASE_ROLE_SE].out,
                     p->input_image[CREASE_ROLE_SE].out };
  const CreaseImage *tn = p->warped[CREASE_ROLE_TN];
  gint64 start = g_get_monotonic_time ();
  g_autoptr (CreaseImage) se_compact = NULL, se_box = NULL;
  CreaseImage *out;

  if (!crease_stage_stale (&p->plane_stage[CREASE_ROLE_TN], keys, 6))
    goto done;
  g_clear_pointer (&p->mouth_mask, crease_labels_free);
  if (on)
    p->mouth_mask = crease_mouth_mask (p->mesh_landmarks[CREASE_ROLE_TE],
                                       p->mesh_landmarks[CREASE_ROLE_TN], tn->width, tn->height);
  if (p->mouth_mask == NULL)
    {
      pass_through (p, CREASE_ROLE_TN);
      crease_stage_produced (p, &p->plane_stage[CREASE_ROLE_TN]);
      goto done;
    }
  if (p->plane[CREASE_ROLE_TN] == p->warped[CREASE_ROLE_TN])
    g_clear_pointer (&p->plane[CREASE_ROLE_TN], crease_image_unref);
  out = crease_pipeline_writable (&p->plane[CREASE_ROLE_TN], tn->width, tn->height, 3);
  memcpy (out->data, tn->data, 3 * crease_image_n_pixels (tn) * sizeof (float));
  /* The meshes' landmarks are in the face boxes' coordinates: F_se's box, as floats. */
  se_compact = crease_image_crop_compact (p->image[CREASE_ROLE_SE], &p->box[CREASE_ROLE_SE]);
  se_box = crease_image_to_float (se_compact);
  if (!crease_mouth_fill (p->mouth_mask, se_box,
                          p->mesh_landmarks[CREASE_ROLE_SE], p->mesh_landmarks[CREASE_ROLE_TE],
                          out, &p->mouth_solver,
                          error))
    {
      crease_stage_invalidate (&p->plane_stage[CREASE_ROLE_TN]);
      return FALSE;
    }
  crease_stage_produced (p, &p->plane_stage[CREASE_ROLE_TN]);
  crease_result_add_timing (result, "mouth", crease_ms_since (start));
done:
  if (p->mouth_mask)
    result->mouth_mask = crease_labels_copy (p->mouth_mask);
  return TRUE;
}

gboolean
crease_pipeline_run_refine (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result,
                            GError **error)
{
  guint64 keys[] = { p->warped_stage[CREASE_ROLE_SE].out };

  if (crease_stage_stale (&p->plane_stage[CREASE_ROLE_SE], keys, 1))
    {
      pass_through (p, CREASE_ROLE_SE);
      crease_stage_produced (p, &p->plane_stage[CREASE_ROLE_SE]);
    }
  run_align (p, flags, result);
  return run_mouth (p, result, error);
}
