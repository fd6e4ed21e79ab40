/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What a live pipeline keeps between edits: D_folds, the warped region map, the regions'
 * maps and the aligned F_sn, each made again when what it reads changes and found again
 * when a stroke is undone. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-facebox.h"
#include "crease-regions.h"
#include "test-live.h"
#include "test-util.h"

/* D_folds is kept while what it reads is unchanged (a dab inside the painted box) and made
 * again when D_src or the box changes; each result equals a cold run's. */
static void
test_folds_kept (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  CreaseInputs in;
  CreaseRect painted;
  CreasePoint *pt;
  guint8 label;
  int x = 0, y = 0;

  folds_inputs (&in, log, &painted);
  run_live (live, &in, TRUE);
  /* An erase and a paint inside a region: the filtered box stays. */
  g_assert_true (interior_pixel (in.labels, &x, &y));
  label = in.labels->data[y * in.labels->width + x];
  test_dab (&in, log, x, y, 2, 0);
  run_live (live, &in, FALSE);
  test_dab (&in, log, x, y, 2, label);
  run_live (live, &in, FALSE);
  /* A source landmark moved after the kept runs: D_src changes. */
  pt = &in.landmarks[CREASE_ROLE_SE]->points[57];
  pt->y += 1.5;
  run_live (live, &in, TRUE);
  /* A dab beyond the filtered box widens it: a kept D_folds would leave the new pixels
   * unfiltered. */
  test_dab (&in, log, painted.x + painted.width + 40, painted.y + painted.height / 2.0, 5, 1);
  run_live (live, &in, TRUE);
  crease_inputs_clear (&in);
}

/* A stroke that grows a region outward: the filtered box moves only when the painted
 * bounds cross into a new cell of its grid, so most dabs keep D_folds; the result equals a
 * cold run's after the stroke. */
static void
test_folds_stroke (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  CreaseInputs in;
  CreaseRect painted;
  int ran = 0, n_dabs = 16;

  folds_inputs (&in, log, &painted);
  g_assert_true (preview_ran_folds (live, &in));
  for (int k = 0; k < n_dabs; k++)
    {
      test_dab (&in, log, painted.x + painted.width - 1 + 1.5 * k, painted.y + painted.height / 2.0,
           3, 1);
      ran += preview_ran_folds (live, &in);
    }
  g_test_message ("%d of %d dabs ran folds", ran, n_dabs);
  g_assert_true (crease_labels_bounds (in.labels, &painted));
  g_assert_cmpint (ran, <=, n_dabs / 4);
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* labels_te against the whole warp of the map it was made from, to the bit. */
static void
assert_labels_warped (CreasePipeline *live)
{
  g_autoptr (CreaseLabels) whole = crease_warp_labels (live->labels_local,
                                                       live->map[CREASE_ROLE_SE]);

  g_assert_true (crease_labels_equal (live->labels_te, whole));
}

/* The source expression's landmark nearest to @at. */
static CreasePoint *
nearest_landmark (CreaseLandmarks *landmarks, double x, double y)
{
  CreasePoint *best = &landmarks->points[0];

  for (int i = 1; i < landmarks->n; i++)
    if (hypot (landmarks->points[i].x - x, landmarks->points[i].y - y)
        < hypot (best->x - x, best->y - y))
      best = &landmarks->points[i];
  return best;
}

/* After a dab, only the tiles of the te grid that read where it painted are warped again;
 * a dab with a landmark moved beside the regions (a new warp) warps it whole. Each time
 * labels_te is the whole warp's, to the bit. */
static void
test_labels_patched (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (97);
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  CreaseInputs in;
  CreaseRect painted;

  folds_inputs (&in, log, &painted);
  preview_ran_folds (live, &in);
  assert_labels_warped (live);
  for (int k = 0; k < 30; k++)
    {
      /* drawn one by one: the order of a call's arguments is the compiler's */
      double x = painted.x + g_rand_double_range (rand, -6, painted.width + 6);
      double y = painted.y + g_rand_double_range (rand, -6, painted.height + 6);
      double r = g_rand_double_range (rand, 1, 6);
      guint8 value = (guint8) g_rand_int_range (rand, 0, 4);

      if (k == 20)
        {
          /* A dab that changes the map: one that changed nothing, beside a landmark's
           * move, is a drag's preview, which keeps labels_te (crease_pipeline_labels_held). */
          x = painted.x + painted.width / 2;
          y = painted.y + painted.height / 2;
          value = in.labels->data[(int) y * in.labels->width + (int) x] == 3 ? 2 : 3;
          nearest_landmark (in.landmarks[CREASE_ROLE_SE], x, y)->x += 3.0;
        }
      test_dab (&in, log, x, y, r, value);
      preview_ran_folds (live, &in);
      assert_labels_warped (live);
    }
  g_assert_nonnull (live->labels_reach);
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* A dab written in place on a map @live shares, told first as the worker does. */
static void
shared_dab (CreasePipeline *live, CreaseInputs *in, CreaseLabelsLog *log, double cx, double cy,
            double radius, guint8 value)
{
  int x0 = MAX (0, (int) (cx - radius)), y0 = MAX (0, (int) (cy - radius));
  int x1 = MIN (in->labels->width - 1, (int) (cx + radius));
  int y1 = MIN (in->labels->height - 1, (int) (cy + radius));

  if (x0 <= x1 && y0 <= y1)
    crease_pipeline_labels_will_change (live, in->labels,
                                        &(CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 });
  test_dab (in, log, cx, cy, radius, value);
}

/* Both pipelines run @in: whether each saw the map change, the same for both, and the
 * same bounds. */
static void
run_both (CreasePipeline *live, CreasePipeline *copied, const CreaseInputs *in)
{
  guint64 was[2] = { live->input_labels.out, copied->input_labels.out };

  preview_ran_folds (live, in);
  preview_ran_folds (copied, in);
  g_assert_true (live->labels == in->labels);
  g_assert_cmpint (live->input_labels.out != was[0], ==, copied->input_labels.out != was[1]);
  g_assert_true (crease_rect_equal (&live->labels_bounds, &copied->labels_bounds));
  g_assert_null (live->labels_before.tiles);
}

/* A pipeline that shares its caller's map (crease_pipeline_share_labels(), the editor's
 * worker) keeps no copy of it, and tells each change as a copying pipeline does: dabs
 * one or several between runs (a run skipped or cancelled), a dab that changes nothing,
 * one undone before the next run, erasing to the painted bounds' edge, a new map. */
static void
test_labels_shared (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (41);
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreasePipeline) copied = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  CreaseInputs in;
  CreaseRect painted;

  crease_pipeline_share_labels (live);
  folds_inputs (&in, log, &painted);
  run_both (live, copied, &in);
  for (int k = 0; k < 24; k++)
    {
      for (int n = 0; n <= k % 3; n++)
        {
          double x = painted.x + g_rand_double_range (rand, -6, painted.width + 6);
          double y = painted.y + g_rand_double_range (rand, -6, painted.height + 6);
          double r = g_rand_double_range (rand, 1, 6);
          guint8 value = (guint8) g_rand_int_range (rand, 0, 4);

          shared_dab (live, &in, log, x, y, r, value);
        }
      run_both (live, copied, &in);
    }
  /* Nothing changed: a dab of the value there. */
  {
    int x = painted.x + painted.width / 2, y = painted.y + painted.height / 2;

    shared_dab (live, &in, log, x, y, 0, in.labels->data[y * in.labels->width + x]);
    run_both (live, copied, &in);
  }
  /* A dab undone before the next run: the same map. */
  {
    CreaseRect box = { painted.x, painted.y, 12, 12 };
    g_autoptr (CreaseLabels) kept = crease_labels_crop (in.labels, &box);

    shared_dab (live, &in, log, box.x + 6, box.y + 6, 5, 3);
    crease_pipeline_labels_will_change (live, in.labels, &box);
    crease_labels_put (in.labels, kept, &box);
    in.labels_stamp = crease_labels_stamp_new ();
    crease_labels_log_add (log, in.labels_stamp, &box);
    run_both (live, copied, &in);
  }
  /* The painted bounds' left column erased. */
  for (int y = painted.y; y < painted.y + painted.height; y += 4)
    shared_dab (live, &in, log, painted.x, y, 3, 0);
  run_both (live, copied, &in);
  /* A new map: the pipeline takes a reference to it. */
  {
    CreaseLabels *other = crease_labels_copy (in.labels);

    memset (other->data + (gsize) (painted.y + 4) * other->width, 2, other->width);
    crease_labels_free (in.labels);
    in.labels = other;
    in.labels_stamp = crease_labels_stamp_new ();
    crease_labels_log_add (log, in.labels_stamp, NULL);
    run_both (live, copied, &in);
    g_assert_false (crease_labels_is_shared (copied->labels));
  }
  shared_dab (live, &in, log, painted.x + 8, painted.y + 8, 4, 1);
  run_both (live, copied, &in);
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* The distance map, lambda_r (and their warnings) and the lambda map against those made
 * whole from labels_te, to the bit. */
static void
assert_regions_whole (CreasePipeline *live)
{
  const CreaseLabels *l = live->labels_te;
  gsize n = (gsize) l->width * l->height;
  g_autofree float *dist = g_new (float, n);
  g_autofree float *map = g_new (float, n);
  g_autoptr (GPtrArray) warnings = g_ptr_array_new_with_free_func (g_free);
  double lambda[CREASE_MAX_REGIONS], used[CREASE_MAX_REGIONS];
  const CreaseParams *params = &live->lambda_params;

  crease_distance_transform (l, dist);
  g_assert_cmpmem (dist, n * sizeof (float), live->dist, n * sizeof (float));
  crease_region_lambdas (l, crease_image_plane (live->plane[CREASE_ROLE_SN], 0),
                         crease_image_plane (live->plane[CREASE_ROLE_TN], 0), lambda, warnings);
  g_assert_cmpmem (lambda, sizeof lambda, live->lambda_r, sizeof lambda);
  g_assert_cmpuint (warnings->len, ==, live->lambda_warnings->len);
  for (guint i = 0; i < warnings->len; i++)
    g_assert_cmpstr (g_ptr_array_index (warnings, i), ==,
                     g_ptr_array_index (live->lambda_warnings, i));
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    used[r] = isnan (params->lambda_override[r]) ? lambda[r] : params->lambda_override[r];
  crease_lambda_map (l, dist, used, params->d0, map);
  g_assert_cmpmem (map, n * sizeof (float), live->lambda_map, n * sizeof (float));
}

/* After each dab or erase the maps of the regions it did not touch are kept, and those of
 * the labels it changed made again: every run's maps are the whole ones, whether the dab
 * grows a region into another, takes one away, or paints a new one; a landmark move (a
 * new warp), an exact run (aligned planes), d0 and a lambda_r override in between. */
static void
test_regions_kept (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (4242);
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  CreaseInputs in;
  CreaseRect painted;

  test_demo_inputs (&in, 256);
  in.labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in.labels_stamp, NULL);
  in.labels_log = log;
  g_assert_true (crease_labels_bounds (in.labels, &painted));
  for (int k = 0; k < 48; k++)
    {
      g_autoptr (CreaseResult) result = NULL;
      double x = painted.x + g_rand_double_range (rand, -8, painted.width + 8);
      double y = painted.y + g_rand_double_range (rand, -8, painted.height + 8);

      if (k == 30)
        /* A region of its own, away from the others, then taken away. */
        test_dab (&in, log, painted.x + painted.width + 12, painted.y + 4, 3, 5);
      else if (k == 31)
        test_dab (&in, log, painted.x + painted.width + 12, painted.y + 4, 4, 0);
      else
        {
          double r = g_rand_double_range (rand, 1, 7);

          test_dab (&in, log, x, y, r, (guint8) g_rand_int_range (rand, 0, 5));
        }
      if (k == 12)
        nearest_landmark (in.landmarks[CREASE_ROLE_SE], x, y)->x += 1.0;
      if (k == 20)
        in.params.d0 = 4.5;
      if (k == 24)
        in.params.lambda_override[2] = 1.5;
      result = run_flags (live, &in, k % 7 == 6 ? CREASE_RUN_EXACT : CREASE_RUN_PREVIEW);
      assert_regions_whole (live);
    }
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* A preview after a landmark move cannot use the kept aligned F_sn; the exact run after it
 * aligns again and equals a cold run (a kept plane would not: se_folds is compared to the
 * bit). */
static void
landmark_moved (CreasePipeline *live, CreaseInputs *in, CreaseRole role, int k)
{
  g_autoptr (CreaseResult) preview = NULL;

  in->landmarks[role]->points[k].x += 1.0;
  in->landmarks[role]->points[k].y -= 0.5;
  preview = run_flags (live, in, CREASE_RUN_PREVIEW);
  g_assert_cmpint (preview->align_source, ==, CREASE_ALIGN_OFF);
  g_assert_false (ran_stage (preview, "align"));
  compare_with_cold (live, in);
  g_assert_cmpint (live->align_boxes_run, ==, live->n_align_boxes);
}

/* A dab at (@x, @y) that grows region @label out of its box: the preview cannot use the
 * kept plane, the exact run aligns that box alone and equals a cold run. */
static void
grown (CreasePipeline *live, CreaseInputs *in, CreaseLabelsLog *log, double x, double y,
       guint8 label)
{
  g_autoptr (CreaseResult) preview = NULL;
  g_autoptr (CreaseResult) exact = NULL;

  test_dab (in, log, x, y, 6, label);
  preview = run_flags (live, in, CREASE_RUN_PREVIEW);
  g_assert_cmpint (preview->align_source, ==, CREASE_ALIGN_OFF);
  exact = run_flags (live, in, CREASE_RUN_EXACT);
  g_assert_true (ran_stage (exact, "align"));
  compare_with_cold (live, in);
  g_assert_cmpint (live->n_align_boxes, ==, 2);
  g_assert_cmpint (live->align_boxes_run, ==, 1);
}

/* The dense alignment runs only in exact runs. A dab or an erase inside a region, or a d0
 * change, leaves what it read alone: the previews after it show the aligned plane, and the
 * exact run on release aligns nothing and filters no D_folds. A region grown out of its
 * box is aligned again alone; a landmark move of either source or of the target makes
 * every box align again. */
static void
test_align_kept (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  g_autoptr (CreaseResult) first = NULL;
  CreaseInputs in;
  CreaseRect painted;
  guint8 label;
  int x = 0, y = 0;

  folds_inputs (&in, log, &painted);
  in.params.align_source = CREASE_ALIGN_ON;
  first = run_flags (live, &in, CREASE_RUN_EXACT);
  g_assert_true (ran_stage (first, "align"));
  g_assert_true (interior_pixel (in.labels, &x, &y));
  label = in.labels->data[y * in.labels->width + x];
  for (int k = 0; k < 3; k++)
    {
      g_autoptr (CreaseResult) preview = NULL;
      g_autoptr (CreaseResult) exact = NULL;

      if (k == 0)
        test_dab (&in, log, x, y, 2, 0);
      else if (k == 1)
        test_dab (&in, log, x, y, 2, label);
      else
        in.params.d0 += 1.5;
      preview = run_flags (live, &in, CREASE_RUN_PREVIEW);
      g_assert_cmpint (preview->align_source, ==, CREASE_ALIGN_ON);
      g_assert_false (ran_stage (preview, "align"));
      g_assert_false (ran_stage (preview, "folds"));
      exact = run_flags (live, &in, CREASE_RUN_EXACT);
      g_assert_false (ran_stage (exact, "align"));
      g_assert_false (ran_stage (exact, "folds"));
      compare_with_cold (live, &in);
    }
  /* The eyes' regions gone, a small one far from the mouth's: two boxes. Growing one of
   * them aligns that box alone; the other is copied. */
  for (gsize i = 0; i < (gsize) in.labels->width * in.labels->height; i++)
    if (in.labels->data[i] >= 3)
      in.labels->data[i] = 0;
  in.labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in.labels_stamp, NULL);
  test_dab (&in, log, 60, 82, 6, 3);
  g_clear_pointer (&first, crease_result_free);
  first = run_flags (live, &in, CREASE_RUN_EXACT);
  g_assert_cmpint (live->n_align_boxes, ==, 2);
  grown (live, &in, log, 66, 82, 3);
  grown (live, &in, log, painted.x + painted.width + 3, painted.y + painted.height / 2.0, 1);
  landmark_moved (live, &in, CREASE_ROLE_SE, 57);
  landmark_moved (live, &in, CREASE_ROLE_SN, 50);
  landmark_moved (live, &in, CREASE_ROLE_TN, 48);
  crease_inputs_clear (&in);
}

/* @labels as the region map, as an undo or a redo sets it: a new stamp, the whole map. */
static void
set_labels (CreaseInputs *in, CreaseLabelsLog *log, const CreaseLabels *labels)
{
  g_clear_pointer (&in->labels, crease_labels_free);
  in->labels = crease_labels_copy (labels);
  in->labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in->labels_stamp, NULL);
}

/* The exact run of @in after a preview of it: whether it aligned and so filtered D_folds
 * again (with the alignment off, the previews filter what the exact run reads), against a
 * cold run. The preview's solve may have started from the last solution, so the exact run
 * solves. */
static void
released (CreasePipeline *live, const CreaseInputs *in, gboolean aligns)
{
  g_autoptr (CreaseResult) preview = run_flags (live, in, CREASE_RUN_PREVIEW);
  g_autoptr (CreaseResult) exact = run_flags (live, in, CREASE_RUN_EXACT);

  aligns = aligns && in->params.align_source == CREASE_ALIGN_ON;
  g_assert_false (ran_stage (preview, "align"));
  g_assert_cmpint (ran_stage (exact, "align"), ==, aligns);
  g_assert_cmpint (ran_stage (exact, "folds"), ==, aligns);
  g_assert_true (ran_stage (exact, "solve"));
  compare_with_cold (live, in);
}

/* A stroke of dabs of region 1 from (@x, @y) by (@dx, 0) each, previewed. */
static void
stroke (CreasePipeline *live, CreaseInputs *in, CreaseLabelsLog *log, double x, double y,
        double dx)
{
  for (int k = 0; k <= 8; k++)
    {
      g_autoptr (CreaseResult) preview = NULL;

      test_dab (in, log, x + dx * k, y, 4, 1);
      preview = run_flags (live, in, CREASE_RUN_PREVIEW);
    }
}

/* A stroke that grows a region out of its align box and its filtered box, then undone and
 * done again: the aligned F_sn and the D_folds of the map before and after it are kept,
 * so the runs after the undo and the redo align and filter nothing, and equal a cold run
 * to the bit (se_folds, F_sn). A third map, and kept planes whose warped pair changed,
 * find nothing kept. With the alignment off, the kept D_folds differ by their box alone. */
static void
test_stroke_undone (void)
{
  for (int on = 0; on < 2; on++)
    {
      g_autoptr (CreasePipeline) live = crease_pipeline_new ();
      g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
      g_autoptr (CreaseResult) first = NULL;
      g_autoptr (CreaseLabels) before = NULL;
      g_autoptr (CreaseLabels) after = NULL;
      CreaseInputs in;
      CreaseRect painted;

      folds_inputs (&in, log, &painted);
      in.params.align_source = on ? CREASE_ALIGN_ON : CREASE_ALIGN_OFF;
      first = run_flags (live, &in, CREASE_RUN_EXACT);
      g_assert_true (ran_stage (first, "folds"));
      before = crease_labels_copy (in.labels);
      stroke (live, &in, log, painted.x + painted.width, painted.y + painted.height / 2.0, 5);
      after = crease_labels_copy (in.labels);
      released (live, &in, TRUE);
      set_labels (&in, log, before);
      released (live, &in, FALSE);
      set_labels (&in, log, after);
      released (live, &in, FALSE);
      /* Another stroke, out of the other side. */
      stroke (live, &in, log, painted.x, painted.y + painted.height / 2.0, -5);
      released (live, &in, TRUE);
      set_labels (&in, log, after);
      released (live, &in, FALSE);
      /* A source landmark moved, then the stroke undone: the kept planes read the old
       * warp. */
      in.landmarks[CREASE_ROLE_SE]->points[57].y += 1.0;
      set_labels (&in, log, before);
      released (live, &in, TRUE);
      crease_inputs_clear (&in);
    }
}

static CreaseResult *
run_all (CreasePipeline *live, const CreaseInputs *in)
{
  CreaseMethods all = CREASE_METHOD_DAWF | CREASE_METHOD_ERI | CREASE_METHOD_VTC
                      | CREASE_METHOD_MD | CREASE_METHOD_WARP;
  g_autoptr (GError) error = NULL;
  CreaseResult *result = crease_pipeline_run (live, in, all, CREASE_RUN_EXACT, NULL, &error);

  g_assert_no_error (error);
  return result;
}

static void
hold (GPtrArray *held, CreaseImage *image)
{
  g_assert_nonnull (image);
  g_ptr_array_add (held, crease_image_ref (image));
}

/* A new target photo (a second project opened) while the editor still shows the first
 * one's result: once that result is gone, nothing of the first target is kept, neither
 * the outputs nor their spares nor the D_folds planes, each of which a drag would write
 * into; and the new target's result is a cold run's. */
static void
test_new_target_forgets (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  g_autoptr (GPtrArray) held = g_ptr_array_new_with_free_func ((GDestroyNotify) crease_image_unref);
  g_autoptr (CreaseResult) first = NULL;
  g_autoptr (CreaseResult) moved = NULL;
  g_autoptr (CreaseResult) second = NULL;
  CreaseImage *target;
  CreaseInputs in;
  CreaseRect painted;

  folds_inputs (&in, log, &painted);
  first = run_all (live, &in);
  hold (held, live->se_folds);
  /* D_src changes: a new D_folds, the first one kept. */
  in.landmarks[CREASE_ROLE_SE]->points[57].y += 1.5;
  moved = run_all (live, &in);
  hold (held, live->se_folds);
  g_assert_true (live->folds_kept[0].plane != NULL || live->folds_kept[1].plane != NULL);
  for (int k = 0; k < 2; k++)
    {
      CreaseResult *r = k ? moved : first;
      CreaseImage *images[] = { r->warp, r->d_src, r->dawf, r->eri, r->vtc, r->md,
                                r->d_syn_dawf, r->d_syn_eri, r->d_syn_vtc, r->d_syn_md };

      for (guint i = 0; i < G_N_ELEMENTS (images); i++)
        hold (held, images[i]);
    }
  target = crease_image_copy (in.image[CREASE_ROLE_TN]);
  crease_image_unref (in.image[CREASE_ROLE_TN]);
  in.image[CREASE_ROLE_TN] = target;
  second = run_all (live, &in);
  g_clear_pointer (&first, crease_result_free);
  g_clear_pointer (&moved, crease_result_free);
  for (guint i = 0; i < held->len; i++)
    {
      CreaseImage *image = g_ptr_array_index (held, i);

      if (!g_atomic_ref_count_compare (&image->ref_count, 1))
        g_error ("image %u of the first target is still kept", i);
    }
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

static CreaseResult *
dawf_run (CreasePipeline *p, const CreaseInputs *in, CreaseRunFlags flags)
{
  g_autoptr (GError) error = NULL;
  CreaseResult *result = crease_pipeline_run (p, in, CREASE_METHOD_DAWF, flags, NULL, &error);

  g_assert_no_error (error);
  return result;
}

/* @live's preview of DaWF alone fills the mouth again; its filled F_tn is a fresh
 * pipeline's to the bit. */
static void
mouth_preview (CreasePipeline *live, const CreaseInputs *in)
{
  g_autoptr (CreasePipeline) fresh = crease_pipeline_new ();
  g_autoptr (CreaseResult) preview = dawf_run (live, in, CREASE_RUN_PREVIEW);

  crease_result_free (dawf_run (fresh, in, CREASE_RUN_EXACT));
  g_assert_true (ran_stage (preview, "mouth"));
  g_assert_nonnull (preview->mouth_mask);
  assert_images_same_bytes (live->plane[CREASE_ROLE_TN], fresh->plane[CREASE_ROLE_TN], "F_tn filled");
}

/* 030's open smile onto 002: a drag of a mouth corner fills the mouth on every move (all it
 * reads moved) from F_se's face box converted once; a jaw point moved out widens the box,
 * which is converted again. */
static void
test_mouth_source_kept (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  CreaseRect box;
  CreaseInputs in;
  guint64 stamp;

  test_load_pair ("030", "002", FALSE, &in);
  in.params.detail = CREASE_DETAIL_FOLDS;
  crease_result_free (dawf_run (live, &in, CREASE_RUN_EXACT));
  stamp = live->mouth_source_stage.out;
  g_assert_nonnull (live->mouth_source);
  for (int k = 0; k < 2; k++)
    {
      in.landmarks[CREASE_ROLE_SE]->points[48].x += k ? -1.5 : 2.0;
      in.landmarks[CREASE_ROLE_SE]->points[48].y += 1.0;
      mouth_preview (live, &in);
      g_assert_cmpuint (live->mouth_source_stage.out, ==, stamp);
    }
  box = live->box[CREASE_ROLE_SE];
  in.landmarks[CREASE_ROLE_SE]->points[0].x -= 3 * CREASE_FACE_SNAP;
  mouth_preview (live, &in);
  g_assert_false (crease_rect_equal (&live->box[CREASE_ROLE_SE], &box));
  g_assert_cmpuint (live->mouth_source_stage.out, >, stamp);
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* A mouth no longer filled (the switch off) keeps neither F_se's face box in floats nor
 * the fill's solver; turned on again, it fills as a fresh pipeline does. */
static void
test_mouth_source_forgotten (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  CreaseInputs in;

  test_load_pair ("030", "002", FALSE, &in);
  crease_result_free (dawf_run (live, &in, CREASE_RUN_EXACT));
  g_assert_nonnull (live->mouth_source);
  g_assert_nonnull (live->mouth_solver);
  in.params.mouth = CREASE_MOUTH_TARGET;
  crease_result_free (dawf_run (live, &in, CREASE_RUN_EXACT));
  g_assert_null (live->mouth_mask);
  g_assert_null (live->mouth_source);
  g_assert_null (live->mouth_solver);
  in.params.mouth = CREASE_MOUTH_AUTO;
  mouth_preview (live, &in);
  g_assert_nonnull (live->mouth_source);
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* The fill's colour (crease_mouth_target_colour(), the chromaticity over F_tn's face) is
 * read again only when F_tn or its landmarks change: a drag on F_se keeps it, a target
 * landmark moved or a new target photo (greyscale) measures it again, and each preview's
 * filled F_tn is a fresh pipeline's to the bit (mouth_preview()). */
static void
test_mouth_colour_kept (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  CreaseInputs in;
  CreaseImage *grey;
  guint64 stamp, source;
  gsize n;

  test_load_pair ("030", "002", FALSE, &in);
  crease_result_free (dawf_run (live, &in, CREASE_RUN_EXACT));
  stamp = live->mouth_colour_stage.out;
  source = live->mouth_source_colour_stage.out;
  g_assert_cmpuint (stamp, !=, 0);
  g_assert_cmpfloat (live->mouth_light.keep_colour, ==, 1.0);
  in.landmarks[CREASE_ROLE_SE]->points[48].x += 2.0;
  mouth_preview (live, &in);
  g_assert_cmpuint (live->mouth_colour_stage.out, ==, stamp);
  g_assert_cmpuint (live->mouth_source_colour_stage.out, ==, source);
  /* F_se's face (its jaw) read again for the share of colour it shows. */
  in.landmarks[CREASE_ROLE_SE]->points[8].y += 1.0;
  mouth_preview (live, &in);
  g_assert_cmpuint (live->mouth_source_colour_stage.out, >, source);
  g_assert_cmpfloat (live->mouth_light.source_colour, ==, 1.0);
  in.landmarks[CREASE_ROLE_TN]->points[8].y += 1.0;
  mouth_preview (live, &in);
  g_assert_cmpuint (live->mouth_colour_stage.out, >, stamp);
  stamp = live->mouth_colour_stage.out;
  /* A target's lip corrected by hand: its face and eyes, all the colour reads, stay. */
  in.landmarks[CREASE_ROLE_TN]->points[48].x -= 1.5;
  mouth_preview (live, &in);
  g_assert_cmpuint (live->mouth_colour_stage.out, ==, stamp);
  in.landmarks[CREASE_ROLE_TN]->points[37].y -= 1.0;
  mouth_preview (live, &in);
  g_assert_cmpuint (live->mouth_colour_stage.out, >, stamp);
  stamp = live->mouth_colour_stage.out;
  grey = crease_image_copy (in.image[CREASE_ROLE_TN]);
  n = crease_image_n_pixels (grey);
  for (gsize i = 0; i < n; i++)
    grey->data[i] = grey->data[n + i] = grey->data[2 * n + i] = grey->data[n + i];
  crease_image_unref (in.image[CREASE_ROLE_TN]);
  in.image[CREASE_ROLE_TN] = grey;
  mouth_preview (live, &in);
  g_assert_cmpuint (live->mouth_colour_stage.out, >, stamp);
  g_assert_cmpfloat (live->mouth_light.keep_colour, ==, 0.0);
  crease_inputs_clear (&in);
}

/* The stamps of the fill's gain's measures (mouth_gain_figures(), in its order: the white
 * of F_sn's and F_tn's eyes, F_sn's and F_se's noses, F_se's teeth, F_se's and F_tn's
 * lips), and whether each is @kept[i]. */
static void
assert_gain_kept (const CreasePipeline *live, guint64 stamps[CREASE_MOUTH_GAIN_FIGURES],
                  const char *kept)
{
  for (int i = 0; i < CREASE_MOUTH_GAIN_FIGURES; i++)
    {
      if (kept[i] == 'k')
        g_assert_cmpuint (live->mouth_gain_stage[i].out, ==, stamps[i]);
      else
        g_assert_cmpuint (live->mouth_gain_stage[i].out, >, stamps[i]);
      stamps[i] = live->mouth_gain_stage[i].out;
    }
}

/* The fill's gain reads polygons of the three photos' landmarks: a drag of a mouth corner
 * on F_se measures F_se's lips again and keeps the rest, a target's eyelid point its
 * eyes' white, a relit target its eyes and lips; each preview's filled F_tn is a fresh
 * pipeline's to the bit (mouth_preview()). */
static void
test_mouth_gain_kept (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  guint64 stamps[CREASE_MOUTH_GAIN_FIGURES];
  CreaseInputs in;
  CreaseImage *dim;
  double gain;

  test_load_pair ("030", "002", FALSE, &in);
  crease_result_free (dawf_run (live, &in, CREASE_RUN_EXACT));
  for (int i = 0; i < CREASE_MOUTH_GAIN_FIGURES; i++)
    stamps[i] = live->mouth_gain_stage[i].out;
  g_assert_cmpuint (stamps[0], !=, 0);
  in.landmarks[CREASE_ROLE_SE]->points[48].x += 2.0;
  mouth_preview (live, &in);
  assert_gain_kept (live, stamps, "kkkkkmk");
  in.landmarks[CREASE_ROLE_TN]->points[37].y -= 1.0;
  mouth_preview (live, &in);
  assert_gain_kept (live, stamps, "kmkkkkk");
  gain = live->mouth_light.gain;
  dim = crease_image_copy (in.image[CREASE_ROLE_TN]);
  for (gsize i = 0; i < 3 * crease_image_n_pixels (dim); i++)
    dim->data[i] = roundf (0.8f * dim->data[i]);
  crease_image_unref (in.image[CREASE_ROLE_TN]);
  in.image[CREASE_ROLE_TN] = dim;
  mouth_preview (live, &in);
  assert_gain_kept (live, stamps, "kmkkkkm");
  g_assert_cmpfloat (live->mouth_light.gain, !=, gain);
  crease_inputs_clear (&in);
}

void
live_add_kept_tests (void)
{
  g_test_add_func ("/live/folds-kept", test_folds_kept);
  g_test_add_func ("/live/folds-stroke", test_folds_stroke);
  g_test_add_func ("/live/labels-patched", test_labels_patched);
  g_test_add_func ("/live/labels-shared", test_labels_shared);
  g_test_add_func ("/live/regions-kept", test_regions_kept);
  g_test_add_func ("/live/align-kept", test_align_kept);
  g_test_add_func ("/live/stroke-undone", test_stroke_undone);
  g_test_add_func ("/live/new-target-forgets", test_new_target_forgets);
  g_test_add_func ("/live/mouth-source-kept", test_mouth_source_kept);
  g_test_add_func ("/live/mouth-colour-kept", test_mouth_colour_kept);
  g_test_add_func ("/live/mouth-source-forgotten", test_mouth_source_forgotten);
  g_test_add_func ("/live/mouth-gain-kept", test_mouth_gain_kept);
}
