/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The staged job from the document to the result, each stage cached by what it read. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-eri.h"
#include "crease-folds.h"
#include "crease-facebox.h"
#include "crease-parallel.h"
#include "crease-pipeline-private.h"
#include "crease-range.h"
#include "crease-tent.h"
#include "crease-transfer.h"

CreasePipeline *
crease_pipeline_new (void)
{
  CreasePipeline *p = g_new0 (CreasePipeline, 1);

  p->folded = g_array_new (FALSE, FALSE, sizeof (int));
  p->bm_pixels = g_array_new (FALSE, FALSE, sizeof (guint32));
  crease_folds_params_init (&p->folds_params);
  return p;
}

static void
drop_geometry (CreasePipeline *p)
{
  g_clear_pointer (&p->landmarks_te, crease_landmarks_free);
  g_clear_pointer (&p->transfer_warnings, g_ptr_array_unref);
  g_clear_pointer (&p->topology, crease_topology_free);
  g_clear_pointer (&p->warp_topology, crease_topology_free);
  crease_stage_invalidate (&p->flip_stage);
  for (int i = 0; i < CREASE_N_ROLES; i++)
    g_clear_pointer (&p->mesh[i], crease_mesh_free);
  crease_pipeline_drop_repairs (p);
  for (int i = 0; i < 3; i++)
    g_clear_pointer (&p->map[i], crease_warp_map_free);
  for (int i = 0; i < CREASE_N_ROLES; i++)
    {
      g_clear_pointer (&p->local[i], crease_landmarks_free);
      crease_stage_invalidate (&p->local_stage[i]);
    }
}

void
crease_pipeline_free (CreasePipeline *p)
{
  if (p == NULL)
    return;
  drop_geometry (p);
  for (int i = 0; i < 3; i++)
    {
      g_clear_pointer (&p->image[i], crease_image_unref);
      g_clear_pointer (&p->landmarks[i], crease_landmarks_free);
      g_clear_pointer (&p->yuv[i], crease_image_unref);
      g_clear_pointer (&p->plane[i], crease_image_unref);
      g_clear_pointer (&p->warped[i], crease_image_unref);
    }
  crease_pipeline_refine_free (p);
  g_clear_pointer (&p->labels, crease_labels_free);
  crease_labels_before_clear (&p->labels_before);
  g_clear_pointer (&p->labels_local, crease_labels_free);
  crease_pipeline_labels_free (p);
  crease_pipeline_regions_free (p);
  crease_pipeline_range_free (p);
  g_clear_pointer (&p->solver, crease_dawf_solver_free);
  crease_pipeline_folds_forget (p);
  g_clear_pointer (&p->folds_d, g_free);
  crease_folds_scratch_clear (&p->folds_scratch);
  g_clear_pointer (&p->y_dawf, crease_image_unref);
  g_clear_pointer (&p->y_eri, crease_image_unref);
  crease_pipeline_rivals_free (p);
  crease_pipeline_outputs_forget (p);
  g_array_unref (p->folded);
  g_array_unref (p->bm_pixels);
  g_free (p);
}

const GArray *
crease_pipeline_folded (CreasePipeline *p, CreaseRole *role)
{
  if (p->folded->len == 0)
    return NULL;
  if (role)
    *role = p->folded_role;
  return p->folded;
}

void
crease_pipeline_factorise_idle (CreasePipeline *p, GCancellable *cancellable)
{
  g_return_if_fail (p != NULL);
  if (p->solver != NULL)
    crease_dawf_solver_factorise_idle (p->solver, cancellable);
}

/* A changed map: a new stamp, and the bounds, when @bounds_known, follow the change's
 * rectangle without a scan of a frame-sized map. */
static void
labels_changed (CreasePipeline *p, gboolean bounds_known)
{
  crease_stage_produced (p, &p->input_labels);
  if (bounds_known)
    {
      p->labels_bounds_stage.keys[0] = p->input_labels.out;
      crease_stage_produced (p, &p->labels_bounds_stage);
    }
}

static gboolean
bounds_were_known (CreasePipeline *p)
{
  return p->labels_bounds_stage.out != 0
         && p->labels_bounds_stage.keys[0] == p->input_labels.out;
}

/* The map of the last run is brought up to @in's: by the rectangle its log says changed
 * since (a brush dab's), else compared and copied whole. */
static void
note_labels_copied (CreasePipeline *p, const CreaseInputs *in)
{
  CreaseRect box;

  if (p->labels != NULL && in->labels_stamp != 0 && in->labels_stamp == p->labels_stamp)
    return;
  if (p->labels != NULL && p->labels_stamp != 0 && p->labels->width == in->labels->width
      && p->labels->height == in->labels->height
      && crease_labels_log_since (in->labels_log, p->labels_stamp, in->labels_stamp, &box))
    {
      if (box.width > 0 && !crease_labels_equal_in (p->labels, in->labels, &box))
        {
          gboolean known = bounds_were_known (p)
                           && crease_labels_bounds_after (p->labels, in->labels, &box,
                                                          &p->labels_bounds, &p->labels_bounds);

          /* Shared, the map is another holder's too: @in's replaces it below. */
          if (!p->labels_shared)
            crease_labels_copy_rect (p->labels, in->labels, &box);
          labels_changed (p, known);
        }
    }
  else if (p->labels == NULL || !crease_labels_equal (p->labels, in->labels))
    {
      g_clear_pointer (&p->labels, crease_labels_free);
      p->labels = p->labels_shared ? crease_labels_ref (in->labels)
                                   : crease_labels_copy (in->labels);
      crease_stage_produced (p, &p->input_labels);
    }
}

/* The caller's map itself, written in place since the last run: only the tiles kept
 * before their writes can differ. */
static void
note_labels_in_place (CreasePipeline *p, const CreaseInputs *in)
{
  const CreaseRect *box = &p->labels_before.box;
  g_autoptr (CreaseLabels) was = NULL;
  gboolean known;

  if (box->width <= 0)
    return;
  was = crease_labels_before_crop (&p->labels_before, in->labels, box);
  if (crease_labels_equal_crop (was, in->labels, box))
    return;
  known = bounds_were_known (p)
          && crease_labels_bounds_after_crop (was, in->labels, box, &p->labels_bounds,
                                              &p->labels_bounds);
  labels_changed (p, known);
}

static void
note_labels (CreasePipeline *p, const CreaseInputs *in)
{
  if (p->labels != NULL && p->labels == in->labels)
    note_labels_in_place (p, in);
  else
    note_labels_copied (p, in);
  /* Shared, the map seen is @in's own from here on, and what was kept of it is past. */
  if (p->labels_shared && p->labels != in->labels)
    {
      g_clear_pointer (&p->labels, crease_labels_free);
      p->labels = crease_labels_ref (in->labels);
    }
  crease_labels_before_clear (&p->labels_before);
  p->labels_stamp = in->labels_stamp;
}

/* Change detection: a new stamp for every input that differs from the last run. */
static void
note_inputs (CreasePipeline *p, const CreaseInputs *in)
{
  for (int i = 0; i < 3; i++)
    {
      if (p->image[i] != in->image[i])
        {
          if (p->image[i] != NULL)
            crease_pipeline_folds_forget (p);
          if (p->image[i] != NULL && i == CREASE_ROLE_TN)
            crease_pipeline_outputs_forget (p);
          g_clear_pointer (&p->image[i], crease_image_unref);
          p->image[i] = crease_image_ref (in->image[i]);
          crease_stage_produced (p, &p->input_image[i]);
        }
      if (p->input_landmarks[i].out == 0
          || (p->landmarks[i] == NULL) != (in->landmarks[i] == NULL)
          || (p->landmarks[i] && !crease_landmarks_equal (p->landmarks[i], in->landmarks[i])))
        {
          g_clear_pointer (&p->landmarks[i], crease_landmarks_free);
          if (in->landmarks[i])
            p->landmarks[i] = crease_landmarks_copy (in->landmarks[i]);
          crease_stage_produced (p, &p->input_landmarks[i]);
        }
    }
  note_labels (p, in);
  if (p->aligned != crease_inputs_aligned (in))
    {
      p->aligned = crease_inputs_aligned (in);
      drop_geometry (p);
      memset (&p->labels_stage, 0, sizeof p->labels_stage);
      for (int i = 0; i < 3; i++)
        {
          memset (&p->plane_stage[i], 0, sizeof p->plane_stage[i]);
          memset (&p->warped_stage[i], 0, sizeof p->warped_stage[i]);
        }
    }
}

/* Face boxes: each image is used only inside its box, the te grid is the TN box, and the
 * result is pasted back into the untouched F_tn (crease-facebox.c says why the margin).
 * Only the box's pixels are ever converted to float, so that time and memory follow the
 * face, not the frame. */

static void
set_box (CreasePipeline *p, int i, CreaseRect box)
{
  if (p->box_stage[i].out != 0 && crease_rect_equal (&p->box[i], &box))
    return;
  p->box[i] = box;
  crease_stage_produced (p, &p->box_stage[i]);
}

static void
set_local (CreasePipeline *p, CreaseRole role, const CreaseLandmarks *landmarks, int box)
{
  g_autoptr (CreaseLandmarks) local = crease_landmarks_to_box (landmarks, &p->box[box]);

  if (p->local_stage[role].out != 0 && p->local[role] != NULL
      && crease_landmarks_equal (p->local[role], local))
    return;
  g_clear_pointer (&p->local[role], crease_landmarks_free);
  p->local[role] = g_steal_pointer (&local);
  crease_stage_produced (p, &p->local_stage[role]);
}

static void
run_labels_bounds (CreasePipeline *p)
{
  guint64 keys[] = { p->input_labels.out };

  if (!crease_stage_stale (&p->labels_bounds_stage, keys, 1))
    return;
  if (!crease_labels_bounds (p->labels, &p->labels_bounds))
    p->labels_bounds = (CreaseRect) { 0, 0, 0, 0 };
  crease_stage_produced (p, &p->labels_bounds_stage);
}

/* The painted regions' box carried from F_se to another image by the landmarks. */
static CreaseRect
carried_labels (CreasePipeline *p, const CreaseLandmarks *to)
{
  if (p->labels_bounds.width == 0)
    return p->labels_bounds;
  return crease_rect_carry (&p->labels_bounds, p->repaired[CREASE_ROLE_SE], to);
}

static void
run_labels_local (CreasePipeline *p)
{
  guint64 keys[] = { p->input_labels.out, p->box_stage[CREASE_ROLE_SE].out };

  if (!crease_stage_stale (&p->labels_local_stage, keys, 2))
    return;
  g_clear_pointer (&p->labels_local, crease_labels_free);
  p->labels_local = crease_labels_crop (p->labels, &p->box[CREASE_ROLE_SE]);
  crease_stage_produced (p, &p->labels_local_stage);
}

static void
set_whole_boxes (CreasePipeline *p)
{
  for (int i = 0; i < 3; i++)
    set_box (p, i, (CreaseRect) { 0, 0, p->image[i]->width, p->image[i]->height });
}

/* Each image's own box; the target's holds V_te too. */
static void
set_face_boxes (CreasePipeline *p)
{
  const CreaseLandmarks *tn_te[] = { p->repaired[CREASE_ROLE_TN], p->landmarks_te };
  CreaseRect extra;

  run_labels_bounds (p);
  for (int i = 0; i < 2; i++)
    set_box (p, i, crease_source_box (p->repaired[i], p->repaired[CREASE_ROLE_SE],
                                      &p->labels_bounds, p->image[i]->width,
                                      p->image[i]->height));
  extra = carried_labels (p, p->landmarks_te);
  set_box (p, CREASE_ROLE_TN, crease_face_box (tn_te, 2, &extra,
                                               p->image[CREASE_ROLE_TN]->width,
                                               p->image[CREASE_ROLE_TN]->height));
}

/* In aligned mode DaWF reads the photos only on BM, next to it and on the boxes its range
 * is measured on (crease_region_range_box(), which hold the next pixels): the union of
 * those boxes gives the same result to the bit, at a cost that follows the regions, not
 * the frame. ERI's and its rivals' blurs, the folds' filter and the dense alignment read
 * farther; a preview's dab may paint past it. */
static gboolean
wants_region_box (const CreasePipeline *p, CreaseMethods methods, CreaseRunFlags flags)
{
  return p->aligned && p->labels != NULL
         && !(flags & (CREASE_RUN_WHOLE_FRAME | CREASE_RUN_PREVIEW))
         && !(methods & (CREASE_METHOD_ERI | CREASE_METHOD_VTC | CREASE_METHOD_MD))
         && p->align_used == CREASE_ALIGN_OFF && p->detail_used != CREASE_DETAIL_FOLDS;
}

#define REGION_BOX_ALIGN 64

static CreaseRect
aligned_region_box (CreasePipeline *p)
{
  guint64 keys[] = { p->input_labels.out };
  int w = p->labels->width, h = p->labels->height;
  CreaseBox boxes[CREASE_MAX_REGIONS], all = { w, h, -1, -1 };

  if (!crease_stage_stale (&p->region_box_stage, keys, 1))
    return p->region_box;
  crease_labels_boxes (p->labels, boxes, NULL);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      CreaseBox grown;

      if (crease_box_empty (&boxes[r]))
        continue;
      crease_region_range_box (&boxes[r], w, h, &grown);
      all = (CreaseBox) { MIN (all.x0, grown.x0), MIN (all.y0, grown.y0),
                          MAX (all.x1, grown.x1), MAX (all.y1, grown.y1) };
    }
  /* Multigrid coarsens on even grid coordinates, at each level: from a multiple of
   * 2^6 its grids are the frame's for components up to about a million unknowns. */
  all.x0 &= ~(REGION_BOX_ALIGN - 1);
  all.y0 &= ~(REGION_BOX_ALIGN - 1);
  p->region_box = crease_box_empty (&all)
                  ? (CreaseRect) { 0, 0, w, h }
                  : (CreaseRect) { all.x0, all.y0, all.x1 - all.x0 + 1, all.y1 - all.y0 + 1 };
  crease_stage_produced (p, &p->region_box_stage);
  return p->region_box;
}

static void
run_boxes (CreasePipeline *p, CreaseRunFlags flags)
{
  if (p->aligned && p->region_box_wanted)
    {
      CreaseRect box = aligned_region_box (p);

      for (int i = 0; i < 3; i++)
        set_box (p, i, box);
    }
  else if (p->aligned || (flags & CREASE_RUN_WHOLE_FRAME))
    set_whole_boxes (p);
  else
    set_face_boxes (p);
  if (!p->aligned)
    {
      for (int i = 0; i < 3; i++)
        set_local (p, i, p->repaired[i], i);
      set_local (p, CREASE_ROLE_TE, p->landmarks_te, CREASE_ROLE_TN);
    }
  run_labels_local (p);
}

/* Each conversion in bands of rows: three of unequal size (TN's has three planes) left a
 * core idle for a third of the stage. */
#define YUV_BANDS 8

typedef struct {
  const CreaseImage *rgb[3];
  CreaseRect box[3];
  CreaseImage *out[3];
  guint bands;
} YuvJob;

static void
yuv_job (guint index, guint n, gpointer data)
{
  YuvJob *job = data;
  guint k = index / job->bands, band = index % job->bands;
  int height = job->box[k].height;

  crease_image_crop_yuv_rows (job->rgb[k], &job->box[k],
                              (int) ((gint64) height * band / job->bands),
                              (int) ((gint64) height * (band + 1) / job->bands), job->out[k]);
}

/* The three conversions are independent: each new photo's, in bands, on the pool. */
static void
run_yuv (CreasePipeline *p, CreaseResult *result)
{
  gint64 start = g_get_monotonic_time ();
  YuvJob job = { { 0 } };
  int role[3];
  guint n = 0;

  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->input_image[i].out, p->box_stage[i].out };
      if (!crease_stage_stale (&p->yuv_stage[i], keys, 2))
        continue;
      job.rgb[n] = p->image[i];
      job.box[n] = p->box[i];
      job.out[n] = crease_image_new_unset (p->box[i].width, p->box[i].height,
                                           i == CREASE_ROLE_TN ? 3 : 1);
      role[n++] = i;
    }
  if (n == 0)
    return;
  job.bands = crease_parallel_chunks ((gsize) job.box[0].width * job.box[0].height) > 1
              ? YUV_BANDS : 1;
  crease_parallel_for (n * job.bands, yuv_job, &job);
  for (guint k = 0; k < n; k++)
    {
      g_clear_pointer (&p->yuv[role[k]], crease_image_unref);
      p->yuv[role[k]] = job.out[k];
      crease_stage_produced (p, &p->yuv_stage[role[k]]);
    }
  crease_result_add_timing (result, "yuv", crease_ms_since (start));
}

static void
copy_warnings (GPtrArray *from, GPtrArray *to)
{
  for (guint i = 0; from && i < from->len; i++)
    g_ptr_array_add (to, g_strdup (g_ptr_array_index (from, i)));
}

/* doc/algorithm.md §15: V_te moved back towards V_tn, each point by the share @a of its
 * motion. At a = 1 the set is left exactly as eq. 1 gave it. */
static void
scale_motion (CreaseLandmarks *te, const CreaseLandmarks *tn, double a)
{
  if (a == 1.0)
    return;
  for (int i = 0; i < te->n; i++)
    {
      te->points[i].x = tn->points[i].x + a * (te->points[i].x - tn->points[i].x);
      te->points[i].y = tn->points[i].y + a * (te->points[i].y - tn->points[i].y);
    }
}

static gboolean
run_transfer (CreasePipeline *p, CreaseResult *result, GError **error)
{
  guint64 keys[] = { p->repair_stage[0].out, p->repair_stage[1].out,
                     p->repair_stage[2].out, crease_pipeline_intensity_key (p), p->geometry };
  gint64 start = g_get_monotonic_time ();
  CreaseLandmarks *(*transfer) (const CreaseLandmarks *, const CreaseLandmarks *,
                                const CreaseLandmarks *, GPtrArray *, GError **)
    = p->geometry == CREASE_GEOMETRY_TENT     ? crease_tent_transfer
      : p->geometry == CREASE_GEOMETRY_MOTION ? crease_transfer_motion
                                              : crease_transfer;

  if (crease_stage_stale (&p->transfer_stage, keys, 5))
    {
      g_clear_pointer (&p->landmarks_te, crease_landmarks_free);
      g_clear_pointer (&p->transfer_warnings, g_ptr_array_unref);
      p->transfer_warnings = g_ptr_array_new_with_free_func (g_free);
      p->landmarks_te = transfer (p->repaired[CREASE_ROLE_SN], p->repaired[CREASE_ROLE_SE],
                                  p->repaired[CREASE_ROLE_TN], p->transfer_warnings, error);
      if (p->landmarks_te == NULL)
        {
          crease_stage_invalidate (&p->transfer_stage);
          return FALSE;
        }
      /* The result's points are computed, none placed by hand (a transfer may start from
       * a copy of F_tn's). */
      crease_landmarks_clear_hand (p->landmarks_te);
      scale_motion (p->landmarks_te, p->repaired[CREASE_ROLE_TN], p->intensity);
      crease_stage_produced (p, &p->transfer_stage);
      crease_result_add_timing (result, "transfer", crease_ms_since (start));
    }
  copy_warnings (p->transfer_warnings, result->warnings);
  return TRUE;
}

/* The triangulation on F_tn's face box, @width × @height, with @tn in its coordinates.
 * Where the box is clamped at the photo's edge, so that the face lies nearer to the box's
 * side than CREASE_FACE_MARGIN times its size, the frame is put that far out anyway,
 * past the te grid (whose pixels the rasteriser clips): else the triangles between the
 * profile and a frame a few pixels from it are slivers, and the sources' meshes, whose
 * faces are shaped otherwise, fold there (a target 5 px from its left side folded both
 * sources' meshes, unfolded by moving their profile points up to 15.6 px, 0.076 IOD).
 * doc/algorithm.md §3 puts the frame on the image's frame; it is silent on a face at the
 * frame's edge. Sets p->topology_dx, _dy. */
static CreaseTopology *
build_topology (CreasePipeline *p, const CreaseLandmarks *tn, int width, int height,
                GError **error)
{
  g_autoptr (CreaseLandmarks) shifted = crease_landmarks_copy (tn);
  double x0, y0, x1, y1, margin;
  int left, top, right, bottom;

  crease_points_bounds (tn->points, tn->n, &x0, &y0, &x1, &y1);
  margin = CREASE_FACE_MARGIN * MAX (x1 - x0, y1 - y0);
  /* Landmarks outside the box are refused by the build, with its message. */
  left = isfinite (x0) ? (int) ceil (CLAMP (margin - x0, 0, margin)) : 0;
  top = isfinite (y0) ? (int) ceil (CLAMP (margin - y0, 0, margin)) : 0;
  right = isfinite (x1) ? (int) ceil (CLAMP (x1 + margin - (width - 1), 0, margin)) : 0;
  bottom = isfinite (y1) ? (int) ceil (CLAMP (y1 + margin - (height - 1), 0, margin)) : 0;
  p->topology_dx = left;
  p->topology_dy = top;
  crease_landmarks_from_box (shifted, &(CreaseRect) { left, top, 0, 0 });
  return crease_topology_build (shifted, width + left + right, height + top + bottom, error);
}

static gboolean
run_topology (CreasePipeline *p, CreaseResult *result, GError **error)
{
  const CreaseRect *tn = &p->box[CREASE_ROLE_TN];
  guint64 keys[] = { p->local_stage[CREASE_ROLE_TN].out, tn->width, tn->height };
  gint64 start = g_get_monotonic_time ();

  if (!crease_stage_stale (&p->topology_stage, keys, 3))
    return TRUE;
  g_clear_pointer (&p->topology, crease_topology_free);
  g_clear_pointer (&p->warp_topology, crease_topology_free);
  crease_stage_invalidate (&p->flip_stage);
  p->topology = build_topology (p, p->local[CREASE_ROLE_TN], tn->width, tn->height, error);
  if (p->topology == NULL)
    {
      crease_stage_invalidate (&p->topology_stage);
      return FALSE;
    }
  crease_stage_produced (p, &p->topology_stage);
  crease_result_add_timing (result, "triangulate", crease_ms_since (start));
  return TRUE;
}

/* The triangulation is the target neutral's, so a target landmark placed far from where a
 * face has it folds the source meshes, and their unfolding names a source photo. When the
 * target is clearly the odd one (its worst landmark over 0.3 eye distances off the mean
 * shape, and twice as far off as the folding photo's), the message names the target. */
static void
blame_target (CreasePipeline *p, CreaseRole role, GError **error)
{
  double own, target;
  int k;

  if (error == NULL || !g_error_matches (*error, CREASE_ERROR, CREASE_ERROR_FOLD))
    return;
  crease_landmarks_most_misplaced (p->local[role], &own);
  k = crease_landmarks_most_misplaced (p->local[CREASE_ROLE_TN], &target);
  if (target < 0.3 || target < 2 * own)
    return;
  g_clear_error (error);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
               _("In the target neutral, landmark %d (%s) is %.2f eye distances from where a "
                 "face has it, and the mesh built on the target's landmarks folds in the %s: "
                 "place it again."),
               k, crease_part_name (crease_part_of (k)), target, crease_role_name (role));
}

static gboolean
run_meshes (CreasePipeline *p, CreaseResult *result, GError **error)
{
  gint64 start = g_get_monotonic_time ();
  guint64 te_keys[] = { p->topology_stage.out, p->local_stage[CREASE_ROLE_TE].out,
                        p->box_stage[CREASE_ROLE_TN].out };

  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->topology_stage.out, p->local_stage[i].out, p->box_stage[i].out };
      if (!crease_pipeline_place_mesh (p, i, p->local[i], keys, error))
        {
          blame_target (p, i, error);
          return FALSE;
        }
    }
  if (!crease_pipeline_place_mesh (p, CREASE_ROLE_TE, p->local[CREASE_ROLE_TE], te_keys, error))
    return FALSE;
  crease_pipeline_flip_slivers (p);
  crease_result_add_timing (result, "mesh", crease_ms_since (start));
  return TRUE;
}

/* In aligned mode the planes are the images' own Y (and U, V) planes. */
static void
run_aligned_planes (CreasePipeline *p)
{
  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->yuv_stage[i].out };
      if (!crease_stage_stale (&p->warped_stage[i], keys, 1))
        continue;
      g_clear_pointer (&p->warped[i], crease_image_unref);
      p->warped[i] = crease_image_ref (p->yuv[i]);
      crease_stage_produced (p, &p->warped_stage[i]);
    }
}

static gboolean
solver_stale (const CreasePipeline *p)
{
  /* BM is compared only when the map is new. */
  return p->solver == NULL
         || (p->solver_labels != p->labels_stage.out
             && !crease_dawf_solver_matches (p->solver, p->labels_te));
}

/* Reads only the labels and the last solver: it may run beside the regions stage. */
static CreaseDawfSolver *
build_solver (CreasePipeline *p, GError **error)
{
  return p->solver ? crease_dawf_solver_new_from (p->labels_te, p->solver, TRUE, error)
                   : crease_dawf_solver_new (p->labels_te, error);
}

static gboolean
install_solver (CreasePipeline *p, CreaseDawfSolver *solver, double ms, CreaseResult *result)
{
  g_clear_pointer (&p->solver, crease_dawf_solver_free);
  p->solver = solver;
  if (p->solver == NULL)
    return FALSE;
  crease_stage_produced (p, &p->solver_stage);
  crease_result_add_timing (result, "factorise", ms);
  p->solver_labels = p->labels_stage.out;
  return TRUE;
}

/* A new region map keeps the factors of the regions it left alone; the changed ones are
 * solved by multigrid instead of factorised: in a run after an edit that is 2-4 times
 * faster than a new factorisation (the release after a drag, whose BM moved: 40-55 ms
 * against 100-150 ms for 136 -> 002's 45 000 unknowns). A re-solve of the same BM (d0,
 * λ, a drag's previews) on multigrid took 14-19 ms, not CHOLMOD's 1.5-7, so run_dawf()
 * has the solver factorise then (crease_dawf_solver_set_factorise). A first run
 * builds each component as crease_dawf_solver_new() chooses: multigrid above a few
 * hundred unknowns, where its cold build and solve beat a factorisation. Only previews
 * start from the last solution: the stop is relative to ‖b‖, and on a large component a
 * warm start that meets it can still be a grey level from a cold one, so an exact run
 * solves from 0, as a cold run does. */
static gboolean
run_solver (CreasePipeline *p, CreaseRunFlags flags, gboolean *reused, CreaseResult *result,
            GError **error)
{
  gint64 start = g_get_monotonic_time ();

  if (solver_stale (p))
    {
      CreaseDawfSolver *solver = build_solver (p, error);

      if (!install_solver (p, solver, crease_ms_since (start), result))
        return FALSE;
      *reused = FALSE;
    }
  else if (p->solver_fresh)
    *reused = FALSE;   /* built beside the regions stage, for this run */
  p->solver_fresh = FALSE;
  p->solver_labels = p->labels_stage.out;
  crease_dawf_solver_set_warm_starts (p->solver, (flags & CREASE_RUN_PREVIEW) != 0);
  return TRUE;
}

static gboolean
run_dawf (CreasePipeline *p, const CreaseParams *params, CreaseRunFlags flags,
          GCancellable *cancellable, CreaseResult *result, GError **error)
{
  guint64 keys[6];
  const CreaseImage *se;
  gint64 start;
  gboolean reused = TRUE, stale, handover;

  if (!run_solver (p, flags, &reused, result, error))
    return FALSE;
  se = crease_pipeline_run_folds (p, result);
  keys[0] = p->solver_stage.out;
  keys[1] = p->lambda_map_stage.out;
  for (int i = 0; i < 3; i++)
    keys[2 + i] = p->plane_stage[i].out;
  keys[5] = se == p->se_folds ? p->folds_stage.out : 0;
  start = g_get_monotonic_time ();
  stale = crease_stage_stale (&p->dawf_stage, keys, 6);
  handover = p->dawf_warm && !p->previewing;
  /* A preview's solve may have started warm: an exact run solves again from 0. */
  if (stale || handover)
    {
      const float *sn = crease_image_plane (p->plane[CREASE_ROLE_SN], 0);
      const float *se_y = crease_image_plane (se, 0);
      const float *tn = crease_image_plane (p->plane[CREASE_ROLE_TN], 0);
      gboolean ok, kept;
      CreaseImage *y = crease_pipeline_writable_kept (&p->y_dawf, p->labels_te->width,
                                                      p->labels_te->height, 1, &kept);

      /* Off BM the last solve's Y is tn: copied again only when tn or BM changed. */
      kept = kept && p->y_dawf_tn == p->plane_stage[CREASE_ROLE_TN].out
             && p->y_dawf_labels == p->labels_stage.out;
      crease_dawf_solver_set_cancellable (p->solver, cancellable);
      /* a re-solve: not the exact run that ends a stroke's previews */
      crease_dawf_solver_set_factorise (p->solver, reused && stale && !handover);
      ok = (kept ? crease_dawf_solve_on_bm : crease_dawf_solve) (p->solver, sn, se_y, tn,
                                                                 p->lambda_map,
                                                                 crease_image_plane (y, 0),
                                                                 error)
           && crease_pipeline_bound_range (p, params, sn, se_y, tn, y, error);
      crease_dawf_solver_set_cancellable (p->solver, NULL);
      p->y_dawf_tn = ok ? p->plane_stage[CREASE_ROLE_TN].out : 0;
      p->y_dawf_labels = ok ? p->labels_stage.out : 0;
      if (!ok)
        {
          crease_stage_invalidate (&p->dawf_stage);
          return FALSE;
        }
      p->dawf_warm = p->previewing;
      crease_stage_produced (p, &p->dawf_stage);
      crease_result_add_timing (result, "solve", crease_ms_since (start));
    }
  crease_pipeline_report_range (p, result);
  result->unknowns = crease_dawf_solver_unknowns (p->solver);
  result->components = crease_dawf_solver_components (p->solver);
  return TRUE;
}

static void
run_eri (CreasePipeline *p, const CreaseParams *params, CreaseResult *result)
{
  const CreaseImage *se = crease_pipeline_run_folds (p, result);
  guint64 keys[] = { p->labels_stage.out, p->plane_stage[0].out, p->plane_stage[1].out,
                     p->plane_stage[2].out, se == p->se_folds ? p->folds_stage.out : 0 };
  gint64 start = g_get_monotonic_time ();

  if (!crease_stage_stale (&p->eri_stage, keys, 5) && p->eri_sigma == params->eri_sigma
      && p->eri_epsilon == params->eri_epsilon)
    return;
  g_clear_pointer (&p->y_eri, crease_image_unref);
  p->y_eri = crease_image_new (p->labels_te->width, p->labels_te->height, 1);
  crease_eri (p->labels_te, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
              crease_image_plane (se, 0),
              crease_image_plane (p->plane[CREASE_ROLE_TN], 0), params->eri_sigma,
              params->eri_epsilon, crease_image_plane (p->y_eri, 0));
  p->eri_sigma = params->eri_sigma;
  p->eri_epsilon = params->eri_epsilon;
  crease_stage_produced (p, &p->eri_stage);
  crease_result_add_timing (result, "eri", crease_ms_since (start));
}

typedef struct {
  CreasePipeline *p;
  const CreaseParams *params;
  CreaseResult *result;
  CreaseDawfSolver *solver;
  GError *error;
  double ms, ranges_ms;
} RegionsJob;

static void
regions_job (guint index, guint n, gpointer data)
{
  RegionsJob *job = data;
  gint64 start = g_get_monotonic_time ();

  if (index == 1)
    crease_pipeline_run_regions (job->p, job->params, job->result);
  else if (index == 2)
    {
      crease_pipeline_measure_ranges (job->p);
      job->ranges_ms = crease_ms_since (start);
    }
  else
    {
      job->solver = build_solver (job->p, &job->error);
      job->ms = crease_ms_since (start);
    }
}

/* The regions stage and a new solver both need only the labels (and the planes for λ):
 * on a cold run the solver's build runs beside the stage, on the pool, and so does the
 * measure of the ranges that the bound after the solve reads (the labels and TN only;
 * its time is the stage's). The solver's stamp is taken after the stage's, as it was
 * when they ran one after the other. */
static gboolean
run_regions (CreasePipeline *p, const CreaseParams *params, CreaseMethods methods,
             CreaseResult *result, GError **error)
{
  RegionsJob job = { p, params, result, NULL, NULL, 0, 0 };

  if (!(methods & CREASE_METHOD_DAWF) || !solver_stale (p))
    {
      crease_pipeline_run_regions (p, params, result);
      return TRUE;
    }
  crease_parallel_for (3, regions_job, &job);
  crease_result_add_timing (result, "regions", job.ranges_ms);
  p->solver_fresh = install_solver (p, job.solver, job.ms, result);
  if (p->solver_fresh)
    return TRUE;
  g_propagate_error (error, job.error);
  return FALSE;
}

static gboolean
run_geometry (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result,
              GCancellable *cancellable, GError **error)
{
  if (p->aligned)
    {
      run_boxes (p, flags);
      run_yuv (p, result);
      run_aligned_planes (p);
      crease_pipeline_run_labels (p, flags, result);
      return crease_pipeline_run_refine (p, flags, result, error);
    }
  if (!crease_pipeline_run_repairs (p, result, error) || !run_transfer (p, result, error))
    return FALSE;
  run_boxes (p, flags);
  run_yuv (p, result);
  if (!run_topology (p, result, error))
    return FALSE;
  if (g_cancellable_set_error_if_cancelled (cancellable, error)
      || !run_meshes (p, result, error))
    return FALSE;
  if (g_cancellable_set_error_if_cancelled (cancellable, error))
    return FALSE;
  crease_pipeline_run_warps (p, flags, result);
  return crease_pipeline_run_refine (p, flags, result, error);
}

CreaseResult *
crease_pipeline_run (CreasePipeline *p, const CreaseInputs *inputs, CreaseMethods methods,
                     CreaseRunFlags flags, GCancellable *cancellable, GError **error)
{
  g_autoptr (CreaseResult) result = crease_result_new ();

  g_return_val_if_fail (p != NULL && inputs != NULL, NULL);
  g_array_set_size (p->folded, 0);
  p->previewing = (flags & CREASE_RUN_PREVIEW) != 0;
  if (!crease_pipeline_check_inputs (inputs, error))
    return NULL;
  note_inputs (p, inputs);
  for (int role = 0; role < 3; role++)
    if (inputs->image[role]->warning != NULL)
      g_ptr_array_add (result->warnings, g_strdup (inputs->image[role]->warning));
  result->methods = methods | CREASE_METHOD_WARP;
  p->intensity = result->intensity = inputs->params.intensity;
  p->geometry = result->geometry = inputs->params.geometry;
  crease_pipeline_resolve_switches (p, &inputs->params, result);
  p->folds_bm_only = !(methods & (CREASE_METHOD_ERI | CREASE_METHOD_VTC | CREASE_METHOD_MD));
  p->region_box_wanted = wants_region_box (p, methods, flags);
  if (!run_geometry (p, flags, result, cancellable, error))
    return NULL;
  result->width = p->box[CREASE_ROLE_TN].width;
  result->height = p->box[CREASE_ROLE_TN].height;
  result->frame_x = p->box[CREASE_ROLE_TN].x;
  result->frame_y = p->box[CREASE_ROLE_TN].y;
  result->frame_width = p->image[CREASE_ROLE_TN]->width;
  result->frame_height = p->image[CREASE_ROLE_TN]->height;
  result->target = crease_image_ref (p->image[CREASE_ROLE_TN]);
  if (g_cancellable_set_error_if_cancelled (cancellable, error))
    return NULL;
  if (!run_regions (p, &inputs->params, methods, result, error))
    return NULL;
  if ((methods & CREASE_METHOD_DAWF)
      && (!run_dawf (p, &inputs->params, flags, cancellable, result, error) || !crease_pipeline_check_finite (p, 0, p->y_dawf, p->dawf_stage.out, "DaWF", error)))
    return NULL;
  if (g_cancellable_set_error_if_cancelled (cancellable, error))
    return NULL;
  if (methods & CREASE_METHOD_ERI)
    {
      run_eri (p, &inputs->params, result);
      if (!crease_pipeline_check_finite (p, 1, p->y_eri, p->eri_stage.out, "ERI", error))
        return NULL;
    }
  if ((methods & (CREASE_METHOD_VTC | CREASE_METHOD_MD))
      && !crease_pipeline_run_rivals (p, methods, &inputs->params, crease_pipeline_run_folds (p, result),
                                      result, error))
    return NULL;
  if (flags & CREASE_RUN_IMAGE_ONLY)
    crease_pipeline_run_image_only_outputs (p, methods, result);
  else
    crease_pipeline_run_outputs (p, result);
  crease_pipeline_report_geometry (p, result);
  return g_steal_pointer (&result);
}
