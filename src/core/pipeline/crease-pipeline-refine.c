/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Beyond the paper, between the warp and the regions: the source pair densely aligned, the opened mouth filled. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-flow.h"
#include "crease-mouth.h"
#include "crease-pipeline-private.h"

/* Only D_src on and next to the regions is used (the mapping, λ, CorD): the flow is found
 * on their boxes widened by this much (its fade, 16 px, and context for the band). */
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
  p->detail_used = params->detail != CREASE_DETAIL_AUTO ? params->detail
                  : p->aligned ? CREASE_DETAIL_ALL : CREASE_DETAIL_FOLDS;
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
  result->detail = p->detail_used;
}

void
crease_pipeline_refine_free (CreasePipeline *p)
{
  g_clear_pointer (&p->mouth_mask, crease_labels_free);
  g_clear_pointer (&p->mouth_solver, crease_dawf_solver_free);
  g_clear_pointer (&p->mouth_source, crease_image_unref);
  g_clear_pointer (&p->sn_aligned, crease_image_unref);
  g_clear_pointer (&p->sn_aligned_prev, crease_image_unref);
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
  double bx0, by0, bx1, by1, m;

  if (p->aligned || te == NULL)
    {
      *x0 = *y0 = 0;
      *x1 = w;
      *y1 = h;
      return;
    }
  crease_points_bounds (te->points, te->n, &bx0, &by0, &bx1, &by1);
  m = FACE_MARGIN_IOD * crease_landmarks_iod (te);
  *x0 = CLAMP ((int) floor (bx0 - m), 0, w);
  *y0 = CLAMP ((int) floor (by0 - m), 0, h);
  *x1 = CLAMP ((int) ceil (bx1 + m), 0, w);
  *y1 = CLAMP ((int) ceil (by1 + m), 0, h);
}

typedef struct {
  int x0, y0, x1, y1;
} Box;

static gboolean
boxes_overlap (const Box *a, const Box *b)
{
  return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 && b->y0 < a->y1;
}

/* The boxes of the regions inside @face on the te grid, one per label widened by
 * REGION_MARGIN_PX, overlapping ones merged: the flow is found only there (a smile's
 * regions, the folds, the eyes' corners and the brows, cover about half of their common
 * box). Returns their number, 0 without regions. */
static int
region_boxes (const CreaseLabels *labels, const Box *face, Box boxes[CREASE_MAX_REGIONS])
{
  Box by_label[CREASE_MAX_REGIONS];
  int n = 0;
  gboolean merged = TRUE;

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    by_label[r] = (Box) { G_MAXINT, G_MAXINT, -1, -1 };
  /* By runs of one label: most of the grid is 0, which is skipped a word at a time. */
  for (int y = face->y0; labels && y < face->y1; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;

      for (int x = crease_next_nonzero (row, face->x0, face->x1); x < face->x1;)
        {
          int end = crease_run_end (row, x, face->x1);
          Box *b = &by_label[row[x]];

          b->x0 = MIN (b->x0, x);
          b->x1 = MAX (b->x1, end);
          b->y0 = MIN (b->y0, y);
          b->y1 = MAX (b->y1, y + 1);
          x = crease_next_nonzero (row, end, face->x1);
        }
    }
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (by_label[r].x1 >= 0)
      boxes[n++] = (Box) { MAX (face->x0, by_label[r].x0 - REGION_MARGIN_PX),
                           MAX (face->y0, by_label[r].y0 - REGION_MARGIN_PX),
                           MIN (face->x1, by_label[r].x1 + REGION_MARGIN_PX),
                           MIN (face->y1, by_label[r].y1 + REGION_MARGIN_PX) };
  while (merged)
    {
      merged = FALSE;
      for (int i = 0; i < n && !merged; i++)
        for (int j = i + 1; j < n && !merged; j++)
          if (boxes_overlap (&boxes[i], &boxes[j]))
            {
              boxes[i] = (Box) { MIN (boxes[i].x0, boxes[j].x0), MIN (boxes[i].y0, boxes[j].y0),
                                 MAX (boxes[i].x1, boxes[j].x1), MAX (boxes[i].y1, boxes[j].y1) };
              boxes[j] = boxes[--n];
              merged = TRUE;
            }
    }
  return n;
}

/* A key for @size bytes of values (FNV-1a). */
static guint64
bytes_key (const void *data, gsize size)
{
  const guint8 *b = data;
  guint64 h = 14695981039346656037ull;

  for (gsize i = 0; i < size; i++)
    {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  return h;
}

/* A key for a set of boxes. */
static guint64
boxes_key (const Box *boxes, int n)
{
  return bytes_key (boxes, (gsize) n * sizeof *boxes) ^ (guint64) n;
}

static gboolean
had_box (const CreaseRect *had, int n_had, const Box *b)
{
  CreaseRect r = { b->x0, b->y0, b->x1 - b->x0, b->y1 - b->y0 };

  for (int i = 0; i < n_had; i++)
    if (crease_rect_equal (&had[i], &r))
      return TRUE;
  return FALSE;
}

/* The aligned plane and the one before trade places, with their keys, stamps and boxes. */
static void
swap_aligned (CreasePipeline *p)
{
  CreaseRect boxes[CREASE_MAX_REGIONS];
  CreaseImage *image = p->sn_aligned;
  Stage stage = p->align_stage;
  int n = p->n_align_boxes;

  p->sn_aligned = p->sn_aligned_prev;
  p->sn_aligned_prev = image;
  p->align_stage = p->align_prev_stage;
  p->align_prev_stage = stage;
  memcpy (boxes, p->align_boxes, sizeof boxes);
  memcpy (p->align_boxes, p->align_prev_boxes, sizeof boxes);
  memcpy (p->align_prev_boxes, boxes, sizeof boxes);
  p->n_align_boxes = p->n_align_prev_boxes;
  p->n_align_prev_boxes = n;
}

/* Whether the plane in @image with @stage and @had read @keys and was aligned on @boxes. */
static gboolean
aligned_on (const CreaseImage *image, const Stage *stage, const CreaseRect *had, int n_had,
            const guint64 *keys, gsize keys_size, const Box *boxes, int n_boxes)
{
  if (image == NULL || stage->out == 0 || memcmp (stage->keys, keys, keys_size) != 0
      || n_had != n_boxes)
    return FALSE;
  for (int i = 0; i < n_boxes; i++)
    if (!had_box (had, n_had, &boxes[i]))
      return FALSE;
  return TRUE;
}

/* The flow of one box reads the pair inside it and writes only inside it. */
static void
copy_box (const CreaseImage *from, CreaseImage *to, const Box *b)
{
  for (int y = b->y0; y < b->y1; y++)
    memcpy (crease_image_plane (to, 0) + (gsize) y * to->width + b->x0,
            crease_image_plane (from, 0) + (gsize) y * from->width + b->x0,
            (gsize) (b->x1 - b->x0) * sizeof (float));
}

/* F_sn as the methods read it: the warped plane, or (--align-source) that plane aligned
 * onto F_se's by the dense flow on the regions' boxes. The flow runs only in exact runs,
 * but its plane is kept, by what it read, for the previews after it: a dab, an erase or a
 * parameter leaves the warped pair and the boxes alone, so the preview shows the aligned
 * plane and the exact run on release finds everything downstream (D_folds, λ, the solve)
 * as the preview left it. A stroke that grows one region aligns only its box again; the
 * plane before it is kept, so that the stroke undone, or erased back to the boxes it
 * started from, aligns nothing. The plane's stamp goes with it, so that a preview in between
 * that could not use it (a drag, a region grown out of its box) costs no new stamp when it
 * comes back. */
static void
run_align (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result)
{
  gboolean on = p->align_used == CREASE_ALIGN_ON;
  const CreaseImage *sn = p->warped[CREASE_ROLE_SN];
  gint64 start = g_get_monotonic_time ();
  CreaseImage *out;
  Box face, boxes[CREASE_MAX_REGIONS];
  int n_boxes = 0;
  double iod;

  face_box (p, &face.x0, &face.y0, &face.x1, &face.y1);
  if (on)
    n_boxes = region_boxes (p->labels_te, &face, boxes);
  /* The boxes, not the painting, are the key: a stroke inside them re-aligns nothing. */
  guint64 keys[] = { p->warped_stage[CREASE_ROLE_SN].out, p->warped_stage[CREASE_ROLE_SE].out,
                     p->aligned ? 0 : p->mesh_stage[CREASE_ROLE_TE].out,
                     boxes_key (boxes, n_boxes) };
  gboolean kept = on && p->sn_aligned != NULL && p->align_stage.out != 0
                  && memcmp (p->align_stage.keys, keys, sizeof keys) == 0;

  if (on && !kept
      && aligned_on (p->sn_aligned_prev, &p->align_prev_stage, p->align_prev_boxes,
                     p->n_align_prev_boxes, keys, sizeof keys, boxes, n_boxes))
    {
      swap_aligned (p);
      kept = TRUE;
    }

  if (on && !kept && (flags & CREASE_RUN_PREVIEW))
    on = FALSE;
  if (!on)
    {
      guint64 pass_keys[] = { p->warped_stage[CREASE_ROLE_SN].out };

      result->align_source = CREASE_ALIGN_OFF;
      if (crease_stage_stale (&p->pass_stage, pass_keys, 1))
        crease_stage_produced (p, &p->pass_stage);
      if (p->plane[CREASE_ROLE_SN] != p->warped[CREASE_ROLE_SN])
        pass_through (p, CREASE_ROLE_SN);
      p->plane_stage[CREASE_ROLE_SN].out = p->pass_stage.out;
      return;
    }
  if (!kept)
    {
      /* Same pair, same te mesh: a box the last plane was aligned on is copied from it. */
      g_autoptr (CreaseImage) last
        = p->sn_aligned && p->align_stage.out != 0
              && memcmp (p->align_stage.keys, keys, 3 * sizeof (guint64)) == 0
            ? crease_image_ref (p->sn_aligned) : NULL;

      /* The plane before becomes the one written (in place when nothing holds it). */
      swap_aligned (p);
      if (p->plane[CREASE_ROLE_SN] == p->sn_aligned)
        g_clear_pointer (&p->plane[CREASE_ROLE_SN], crease_image_unref);
      out = crease_pipeline_writable (&p->sn_aligned, sn->width, sn->height, 1);
      memcpy (crease_image_plane (out, 0), crease_image_plane (sn, 0),
              crease_image_n_pixels (sn) * sizeof (float));
      iod = p->aligned ? MIN (sn->width, sn->height) / 4.0
                       : crease_landmarks_iod (p->mesh_landmarks[CREASE_ROLE_TE]);
      p->align_boxes_run = 0;
      for (int i = 0; i < n_boxes; i++)
        if (last != NULL && had_box (p->align_prev_boxes, p->n_align_prev_boxes, &boxes[i]))
          copy_box (last, out, &boxes[i]);
        else
          {
            crease_flow_align_box (crease_image_plane (p->warped[CREASE_ROLE_SE], 0),
                                   crease_image_plane (sn, 0), crease_image_plane (out, 0),
                                   sn->width, sn->height, boxes[i].x0, boxes[i].y0,
                                   boxes[i].x1, boxes[i].y1, CREASE_FLOW_ALPHA,
                                   MAX (CREASE_FLOW_MIN_PX, CREASE_FLOW_MAX_IOD * iod));
            p->align_boxes_run++;
          }
      for (int i = 0; i < n_boxes; i++)
        p->align_boxes[i] = (CreaseRect) { boxes[i].x0, boxes[i].y0, boxes[i].x1 - boxes[i].x0,
                                           boxes[i].y1 - boxes[i].y0 };
      p->n_align_boxes = n_boxes;
      memcpy (p->align_stage.keys, keys, sizeof keys);
      crease_stage_produced (p, &p->align_stage);
      crease_result_add_timing (result, "align", crease_ms_since (start));
    }
  if (p->plane[CREASE_ROLE_SN] != p->sn_aligned)
    {
      g_clear_pointer (&p->plane[CREASE_ROLE_SN], crease_image_unref);
      p->plane[CREASE_ROLE_SN] = crease_image_ref (p->sn_aligned);
    }
  p->plane_stage[CREASE_ROLE_SN].out = p->align_stage.out;
}

/* A key for landmarks @from to @to of @landmarks (the points a measure reads). */
static guint64
points_key (const CreaseLandmarks *landmarks, int from, int to)
{
  return bytes_key (landmarks->points + from, (gsize) (to - from + 1) * sizeof *landmarks->points);
}

/* The measures crease_mouth_fill_gain() reads, each of one photo. */
static const struct {
  CreaseRole role;
  CreaseMouthMeasure measure;
  gsize offset;
} gain_figures[CREASE_MOUTH_GAIN_FIGURES] = {
  { CREASE_ROLE_SN, CREASE_MOUTH_WHITE, G_STRUCT_OFFSET (CreaseMouthGainFigures, white_sn) },
  { CREASE_ROLE_TN, CREASE_MOUTH_WHITE, G_STRUCT_OFFSET (CreaseMouthGainFigures, white_tn) },
  { CREASE_ROLE_SN, CREASE_MOUTH_NOSE, G_STRUCT_OFFSET (CreaseMouthGainFigures, nose_sn) },
  { CREASE_ROLE_SE, CREASE_MOUTH_NOSE, G_STRUCT_OFFSET (CreaseMouthGainFigures, nose_se) },
  { CREASE_ROLE_SE, CREASE_MOUTH_TEETH, G_STRUCT_OFFSET (CreaseMouthGainFigures, teeth_se) },
  { CREASE_ROLE_SE, CREASE_MOUTH_LIPS, G_STRUCT_OFFSET (CreaseMouthGainFigures, lips_se) },
  { CREASE_ROLE_TN, CREASE_MOUTH_LIPS, G_STRUCT_OFFSET (CreaseMouthGainFigures, lips_tn) },
};

/* The gain's measures, each kept while its photo, box and the landmarks it reads stay:
 * a drag of a mouth corner on F_se measures F_se's lips again, and only them. */
static void
mouth_gain_figures (CreasePipeline *p, const CreaseMouthPhoto photo[3])
{
  for (int i = 0; i < CREASE_MOUTH_GAIN_FIGURES; i++)
    {
      CreaseRole r = gain_figures[i].role;
      int first, last;
      guint64 keys[3];

      crease_mouth_measure_points (gain_figures[i].measure, &first, &last);
      keys[0] = p->input_image[r].out;
      keys[1] = p->box_stage[r].out;
      keys[2] = points_key (p->mesh_landmarks[r], first, last);
      if (!crease_stage_stale (&p->mouth_gain_stage[i], keys, G_N_ELEMENTS (keys)))
        continue;
      *(double *) G_STRUCT_MEMBER_P (&p->mouth_figures, gain_figures[i].offset)
        = crease_mouth_measure (&photo[r], gain_figures[i].measure);
      crease_stage_produced (p, &p->mouth_gain_stage[i]);
    }
}

/* crease_mouth_fill_gain(), crease_mouth_target_colour() and crease_mouth_source_colour()
 * of the three photos, each with its face box's landmarks. The colours read F_tn's and
 * F_se's whole faces: each is kept while its photo, box and the landmarks it reads stay
 * (a drag on the other photo, or of a mouth landmark: F_tn's reads its face's outline
 * 0..26 and its eyes 36..47, F_se's the outline), where F_tn's cost ~5 ms a move; the
 * gain's measures likewise (mouth_gain_figures()). */
static void
mouth_light (CreasePipeline *p, CreaseMouthLight *light)
{
  const CreaseLandmarks *tn = p->mesh_landmarks[CREASE_ROLE_TN];
  const CreaseLandmarks *se = p->mesh_landmarks[CREASE_ROLE_SE];
  guint64 keys[] = { p->input_image[CREASE_ROLE_TN].out, p->box_stage[CREASE_ROLE_TN].out,
                     points_key (tn, 0, 26), points_key (tn, 36, 47) };
  guint64 se_keys[] = { p->input_image[CREASE_ROLE_SE].out, p->box_stage[CREASE_ROLE_SE].out,
                        points_key (se, 0, 26) };
  CreaseMouthPhoto photo[3];

  for (int r = 0; r < 3; r++)
    photo[r] = (CreaseMouthPhoto) { p->image[r], &p->box[r], p->mesh_landmarks[r] };
  if (crease_stage_stale (&p->mouth_colour_stage, keys, G_N_ELEMENTS (keys)))
    {
      crease_mouth_target_colour (&photo[CREASE_ROLE_TN], light);
      crease_stage_produced (p, &p->mouth_colour_stage);
    }
  if (crease_stage_stale (&p->mouth_source_colour_stage, se_keys, G_N_ELEMENTS (se_keys)))
    {
      light->source_colour = crease_mouth_source_colour (&photo[CREASE_ROLE_SE]);
      crease_stage_produced (p, &p->mouth_source_colour_stage);
    }
  mouth_gain_figures (p, photo);
  light->gain = crease_mouth_fill_gain (&p->mouth_figures, &light->lips);
}

/* F_se's face box in floats, what the fill samples: kept while neither the photo nor its
 * box changes, as in a drag, where converting the box again cost as much as the fill. */
static const CreaseImage *
mouth_source (CreasePipeline *p)
{
  guint64 keys[] = { p->input_image[CREASE_ROLE_SE].out, p->box_stage[CREASE_ROLE_SE].out };
  g_autoptr (CreaseImage) compact = NULL;

  if (!crease_stage_stale (&p->mouth_source_stage, keys, G_N_ELEMENTS (keys)))
    return p->mouth_source;
  compact = crease_image_crop_compact (p->image[CREASE_ROLE_SE], &p->box[CREASE_ROLE_SE]);
  g_clear_pointer (&p->mouth_source, crease_image_unref);
  p->mouth_source = crease_image_to_float (compact);
  crease_stage_produced (p, &p->mouth_source_stage);
  return p->mouth_source;
}

/* A mouth no longer filled (closed, or the switch off) keeps nothing: F_se's face box
 * in floats is a frame-sized buffer at 4000 × 3000. */
static void
forget_mouth (CreasePipeline *p)
{
  g_clear_pointer (&p->mouth_source, crease_image_unref);
  g_clear_pointer (&p->mouth_solver, crease_dawf_solver_free);
  crease_stage_invalidate (&p->mouth_source_stage);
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
                     p->input_image[CREASE_ROLE_SE].out, p->input_image[CREASE_ROLE_SN].out };
  const CreaseImage *tn = p->warped[CREASE_ROLE_TN];
  gint64 start = g_get_monotonic_time ();
  CreaseImage *out;

  if (!crease_stage_stale (&p->plane_stage[CREASE_ROLE_TN], keys, G_N_ELEMENTS (keys)))
    goto done;
  g_clear_pointer (&p->mouth_mask, crease_labels_free);
  if (on)
    p->mouth_mask = crease_mouth_mask (p->mesh_landmarks[CREASE_ROLE_TE],
                                       p->mesh_landmarks[CREASE_ROLE_TN], tn->width, tn->height);
  if (p->mouth_mask == NULL)
    {
      forget_mouth (p);
      pass_through (p, CREASE_ROLE_TN);
      crease_stage_produced (p, &p->plane_stage[CREASE_ROLE_TN]);
      goto done;
    }
  if (p->plane[CREASE_ROLE_TN] == p->warped[CREASE_ROLE_TN])
    g_clear_pointer (&p->plane[CREASE_ROLE_TN], crease_image_unref);
  out = crease_pipeline_writable (&p->plane[CREASE_ROLE_TN], tn->width, tn->height, 3);
  memcpy (out->data, tn->data, 3 * crease_image_n_pixels (tn) * sizeof (float));
  /* The meshes' landmarks are in the face boxes' coordinates: F_se's box, as floats. */
  mouth_light (p, &p->mouth_light);
  if (!crease_mouth_fill (p->mouth_mask, mouth_source (p),
                          p->mesh_landmarks[CREASE_ROLE_SE], p->mesh_landmarks[CREASE_ROLE_TE],
                          p->mesh_landmarks[CREASE_ROLE_TN], &p->mouth_light, out,
                          &p->mouth_solver, error))
    {
      crease_stage_invalidate (&p->plane_stage[CREASE_ROLE_TN]);
      return FALSE;
    }
  crease_stage_produced (p, &p->plane_stage[CREASE_ROLE_TN]);
  crease_result_add_timing (result, "mouth", crease_ms_since (start));
done:
  if (p->mouth_mask)
    {
      result->mouth_mask = crease_labels_copy (p->mouth_mask);
      result->mouth_gain = p->mouth_light.gain;
      result->mouth_colour = p->mouth_light.keep_colour * p->mouth_light.source_colour;
      result->mouth_source_colour = p->mouth_light.source_colour;
    }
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
