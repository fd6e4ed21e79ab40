/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline as the editor drives it: random sequences of landmark moves, brush dabs,
 * erases, parameter changes and undos, previewed and exact, end equal to a cold run; a
 * drag previews DaWF alone, the warped colour is reused, a release shows its result first;
 * runs cancelled part-way leave it whole, and none waits for the factorisation made while
 * idle; a non-finite DaWF result is refused on every run, its Y off BM stays the target's
 * plane, and compact photos give float photos' outputs to the bit. What it keeps between
 * edits: test-live-kept.c; the factorisation made while idle: test-live-idle.c. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-dawf-private.h"
#include "crease-error.h"
#include "crease-pipeline.h"
#include "crease-pipeline-private.h"
#include "crease-regions.h"
#include "crease-tsan.h"
#include "test-live.h"
#include "test-util.h"

#define N_SEQUENCES 4
#define N_EDITS 24
#define GREY_TOLERANCE 0.5
#define CORD_TOLERANCE 1e-4

/* One random edit of @in, as a tool makes it. */
static void
random_edit (GRand *rand, CreaseInputs *in, CreaseLabelsLog *log, const CreaseRect *painted)
{
  switch (g_rand_int_range (rand, 0, 4))
    {
    case 0:
      {
        /* A mouth landmark of the source expression, a pixel or so (no fold). */
        CreasePoint *pt = &in->landmarks[CREASE_ROLE_SE]->points[g_rand_int_range (rand, 48, 68)];

        pt->x += g_rand_double_range (rand, -1.5, 1.5);
        pt->y += g_rand_double_range (rand, -1.5, 1.5);
        break;
      }
    case 1:
    case 2:
      {
        /* A dab near the painted regions: paint a region (1..3) or erase (0). */
        double x = painted->x + g_rand_double_range (rand, -4, painted->width + 4);
        double y = painted->y + g_rand_double_range (rand, -4, painted->height + 4);
        double r = g_rand_double_range (rand, 2, 6);

        test_dab (in, log, x, y, r, (guint8) g_rand_int_range (rand, 0, 4));
        break;
      }
    default:
      if (g_rand_boolean (rand))
        in->params.d0 = g_rand_double_range (rand, 0, 12);
      else
        {
          int r = g_rand_int_range (rand, 1, 4);

          in->params.lambda_override[r] = g_rand_boolean (rand) ? NAN
                                                                : g_rand_double_range (rand, 0.2, 3);
        }
      break;
    }
}

static void
assert_close (const CreaseImage *a, const CreaseImage *b, const char *what)
{
  double worst = 0;

  g_assert_nonnull (a);
  g_assert_nonnull (b);
  g_assert_cmpint (a->width, ==, b->width);
  g_assert_cmpint (a->height, ==, b->height);
  for (gsize i = 0; i < crease_image_n_pixels (a) * a->channels; i++)
    worst = MAX (worst, fabs (a->data[i] - b->data[i]));
  if (g_test_verbose ())
    g_printerr ("  %s: worst difference %.2g grey levels\n", what, worst);
  g_assert_cmpfloat (worst, <=, GREY_TOLERANCE);
}

static void
assert_cord_close (const CreaseCord *a, const CreaseCord *b)
{
  g_assert_cmpfloat (fabs (a->overall - b->overall), <=, CORD_TOLERANCE);
}

/* After idle (an exact run), the pipeline that lived through the edits gives the same
 * result as a fresh one. */
static void
assert_same (const CreaseImage *a, const CreaseImage *b)
{
  g_assert_cmpint (a->width, ==, b->width);
  g_assert_cmpint (a->height, ==, b->height);
  g_assert_cmpmem (a->data, crease_image_n_pixels (a) * a->channels * sizeof (float), b->data,
                   crease_image_n_pixels (b) * b->channels * sizeof (float));
}

/* Off BM, DaWF's Y is the target's plane to the bit, however few times it was copied. */
static void
assert_off_bm_is_tn (CreasePipeline *live)
{
  for (gsize i = 0; i < crease_image_n_pixels (live->y_dawf); i++)
    if (live->labels_te->data[i] == 0)
      g_assert_cmpfloat (crease_image_plane (live->y_dawf, 0)[i], ==,
                         crease_image_plane (live->plane[CREASE_ROLE_TN], 0)[i]);
}

void
compare_with_cold (CreasePipeline *live, const CreaseInputs *in)
{
  CreaseMethods both = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  g_autoptr (CreasePipeline) fresh = crease_pipeline_new ();
  g_autoptr (CreaseResult) warm = NULL;
  g_autoptr (CreaseResult) cold = NULL;
  g_autoptr (GError) error = NULL;

  warm = crease_pipeline_run (live, in, both, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  cold = crease_pipeline_run (fresh, in, both, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  /* The warp, re-made only where triangles moved, is the whole warp to the bit. */
  assert_same (warm->warp, cold->warp);
  g_assert_true (crease_labels_equal (warm->labels, cold->labels));
  assert_close (warm->dawf, cold->dawf, "DaWF");
  assert_close (warm->eri, cold->eri, "ERI");
  assert_cord_close (&warm->cord_dawf, &cold->cord_dawf);
  assert_cord_close (&warm->cord_eri, &cold->cord_eri);
  /* Under --detail folds, the kept sn + D_folds is a cold run's to the bit. */
  g_assert_cmpint (warm->detail, ==, cold->detail);
  if (warm->detail == CREASE_DETAIL_FOLDS)
    assert_same (live->se_folds, fresh->se_folds);
  /* So is the F_sn plane the methods read (aligned or not). */
  assert_same (live->plane[CREASE_ROLE_SN], fresh->plane[CREASE_ROLE_SN]);
  assert_cord_close (&warm->cord_mapped_dawf, &cold->cord_mapped_dawf);
  assert_cord_close (&warm->cord_mapped_eri, &cold->cord_mapped_eri);
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    g_assert_cmpfloat (fabs (warm->lambda[r] - cold->lambda[r]), <=, 1e-9);
  assert_off_bm_is_tn (live);
  /* The ranges, measured again only for a new map or target plane, are a cold run's. */
  g_assert_cmpmem (&warm->range, sizeof warm->range, &cold->range, sizeof cold->range);
  /* The lip line's figures, kept while no mesh moves, are a cold run's to the bit. */
  g_assert_cmpmem (&warm->lip_line, sizeof warm->lip_line, &cold->lip_line,
                   sizeof cold->lip_line);
}

static void
test_random_edits (void)
{
  for (int seq = 0; seq < N_SEQUENCES; seq++)
    {
      g_autoptr (GRand) rand = g_rand_new_with_seed (1000 + seq);
      g_autoptr (CreasePipeline) live = crease_pipeline_new ();
      g_autoptr (GPtrArray) history = g_ptr_array_new ();
      g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
      /* As the editor does, odd sequences hold each result until the next is shown: the
       * pipeline then writes its other output buffer. */
      g_autoptr (CreaseResult) shown = NULL;
      CreaseInputs in;
      CreaseRect painted;

      test_demo_inputs (&in, 256);
      /* The editor's default detail (the demo's is all of D_src): D_folds is kept
       * between runs and must follow the edits. */
      in.params.detail = CREASE_DETAIL_FOLDS;
      in.labels_stamp = crease_labels_stamp_new ();
      crease_labels_log_add (log, in.labels_stamp, NULL);
      in.labels_log = log;
      g_assert_true (crease_labels_bounds (in.labels, &painted));
      for (int k = 0; k < N_EDITS; k++)
        {
          g_autoptr (CreaseResult) result = NULL;
          g_autoptr (GError) error = NULL;
          CreaseInputs *before = g_new0 (CreaseInputs, 1);

          crease_inputs_copy (&in, before);
          g_ptr_array_add (history, before);
          if (k > 2 && g_rand_int_range (rand, 0, 6) == 0)
            {
              /* Undo: back to the inputs of a few edits ago. */
              CreaseInputs *back = g_ptr_array_index (history, history->len - 3);

              crease_inputs_clear (&in);
              crease_inputs_copy (back, &in);
              in.labels_stamp = crease_labels_stamp_new ();
              crease_labels_log_add (log, in.labels_stamp, NULL);
              in.labels_log = log;
            }
          else
            random_edit (rand, &in, log, &painted);
          /* Mostly previews, as during a drag or stroke; now and then a release. */
          result = crease_pipeline_run (live, &in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI,
                                        g_rand_int_range (rand, 0, 4) ? CREASE_RUN_PREVIEW
                                                                      : CREASE_RUN_EXACT,
                                        NULL, &error);
          g_assert_no_error (error);
          g_assert_nonnull (result);
          if (seq % 2 == 1)
            {
              g_clear_pointer (&shown, crease_result_free);
              shown = g_steal_pointer (&result);
            }
        }
      compare_with_cold (live, &in);
      for (guint i = 0; i < history->len; i++)
        {
          crease_inputs_clear (g_ptr_array_index (history, i));
          g_free (g_ptr_array_index (history, i));
        }
      crease_inputs_clear (&in);
    }
}

gboolean
ran_stage (const CreaseResult *result, const char *stage)
{
  for (guint i = 0; i < result->timings->len; i++)
    if (g_str_equal (g_array_index (result->timings, CreaseTiming, i).stage, stage))
      return TRUE;
  return FALSE;
}

gboolean
preview_ran_folds (CreasePipeline *live, const CreaseInputs *in)
{
  g_autoptr (CreaseResult) result = NULL;
  g_autoptr (GError) error = NULL;

  result = crease_pipeline_run (live, in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI,
                                CREASE_RUN_PREVIEW, NULL, &error);
  g_assert_no_error (error);
  return ran_stage (result, "folds");
}

/* A preview of @in, then its exact result against a cold run's. */
void
run_live (CreasePipeline *live, const CreaseInputs *in, gboolean folds_expected)
{
  g_assert_cmpint (preview_ran_folds (live, in), ==, folds_expected);
  compare_with_cold (live, in);
}

/* A painted pixel with only its own region's pixels within 4 px. */
gboolean
interior_pixel (const CreaseLabels *labels, int *px, int *py)
{
  for (int y = 4; y < labels->height - 4; y++)
    for (int x = 4; x < labels->width - 4; x++)
      {
        guint8 l = labels->data[y * labels->width + x];
        gboolean inside = l != 0;

        for (int dy = -4; dy <= 4 && inside; dy++)
          for (int dx = -4; dx <= 4 && inside; dx++)
            inside = labels->data[(y + dy) * labels->width + x + dx] == l;
        if (inside)
          {
            *px = x;
            *py = y;
            return TRUE;
          }
      }
  return FALSE;
}

/* The drawn demo at 256 px mapping its folds, its region map logged for dabs; @painted
 * gets the painted bounds. */
void
folds_inputs (CreaseInputs *in, CreaseLabelsLog *log, CreaseRect *painted)
{
  test_demo_inputs (in, 256);
  in->params.detail = CREASE_DETAIL_FOLDS;
  /* An exact run aligns F_sn by the regions' boxes and a preview does not: without the
   * alignment, D_src is the same in both, and a region map changes only the box. */
  in->params.align_source = CREASE_ALIGN_OFF;
  in->labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in->labels_stamp, NULL);
  in->labels_log = log;
  g_assert_true (crease_labels_bounds (in->labels, painted));
}

static CreaseResult *
live_run (CreasePipeline *live, const CreaseInputs *in, CreaseMethods methods,
          CreaseRunFlags flags)
{
  g_autoptr (GError) error = NULL;
  CreaseResult *result = crease_pipeline_run (live, in, methods, flags, NULL, &error);

  g_assert_no_error (error);
  return result;
}

CreaseResult *
run_flags (CreasePipeline *live, const CreaseInputs *in, CreaseRunFlags flags)
{
  g_autoptr (GError) error = NULL;
  CreaseResult *result = crease_pipeline_run (live, in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI,
                                              flags, NULL, &error);

  g_assert_no_error (error);
  return result;
}

typedef struct {
  GCancellable *cancellable;
  int delay_us;
} Canceller;

static gpointer
cancel_later (gpointer data)
{
  Canceller *c = data;

  g_usleep (c->delay_us);
  g_cancellable_cancel (c->cancellable);
  return NULL;
}

/* A drag previewed with DaWF alone filters D_folds only for BM and next to it; its DaWF and
 * CorD are those of a run that filters the whole box, to the bit, and the exact run on
 * release, which all methods read, equals a cold run. */
static void
test_drag_dawf_only (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreasePipeline) whole = crease_pipeline_new ();
  CreaseMethods all = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  CreaseInputs in;
  CreasePoint *corner;

  test_load_pair ("136", "002", FALSE, &in);
  in.params.detail = CREASE_DETAIL_FOLDS;
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  crease_result_free (live_run (whole, &in, all, CREASE_RUN_EXACT));
  corner = &in.landmarks[CREASE_ROLE_SE]->points[48];
  for (int k = 0; k < 3; k++)
    {
      g_autoptr (CreaseResult) part = NULL;
      g_autoptr (CreaseResult) full = NULL;
      gsize n, outside = 0;

      corner->x += k == 1 ? -1.5 : 2.0;
      corner->y += 1.0;
      part = live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW);
      full = live_run (whole, &in, all, CREASE_RUN_PREVIEW);
      g_assert_true (ran_stage (part, "folds"));
      g_assert_cmpuint (live->folds_read_on, !=, 0);
      g_assert_cmpuint (whole->folds_read_on, ==, 0);
      assert_same (live->y_dawf, whole->y_dawf);
      g_assert_cmpmem (&part->cord_mapped_dawf, sizeof part->cord_mapped_dawf,
                       &full->cord_mapped_dawf, sizeof full->cord_mapped_dawf);
      /* Not the whole filtering: away from BM its plane is left as it comes. */
      n = crease_image_n_pixels (live->se_folds);
      for (gsize i = 0; i < n; i++)
        outside += crease_image_plane (live->se_folds, 0)[i]
                   != crease_image_plane (whole->se_folds, 0)[i];
      g_assert_cmpuint (outside, >, 1000);
    }
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* D_src on the painted pixels, where the heat map shows it. */
static void
assert_same_on_bm (const CreaseImage *a, const CreaseImage *b, const CreaseLabels *labels)
{
  for (gsize i = 0; i < crease_image_n_pixels (a); i++)
    if (labels->data[i] != 0)
      g_assert_cmpmem (&a->data[i], sizeof (float), &b->data[i], sizeof (float));
}

/* A drag's preview of DaWF alone warps sn and se only on what it reads of them (the folds'
 * box and BM with its neighbours): what it shows is the whole warp's to the bit, and the
 * release warps them whole again. Under both details (all: BM's neighbours alone). */
static void
test_drag_sources_area (void)
{
  CreaseMethods shown = CREASE_METHOD_DAWF | CREASE_METHOD_WARP;

  for (int detail = 0; detail < 2; detail++)
    {
      g_autoptr (CreasePipeline) live = crease_pipeline_new ();
      g_autoptr (CreasePipeline) whole = crease_pipeline_new ();
      CreaseInputs in;
      CreasePoint *corner;

      test_load_pair ("136", "002", FALSE, &in);
      in.params.detail = detail ? CREASE_DETAIL_FOLDS : CREASE_DETAIL_ALL;
      crease_result_free (live_run (live, &in, shown, CREASE_RUN_EXACT));
      crease_result_free (live_run (whole, &in, shown | CREASE_METHOD_ERI, CREASE_RUN_EXACT));
      corner = &in.landmarks[CREASE_ROLE_SE]->points[48];
      for (int k = 0; k < 3; k++)
        {
          g_autoptr (CreaseResult) part = NULL;
          g_autoptr (CreaseResult) full = NULL;
          const CreaseRect *a = &live->sources_area;

          corner->x += k == 1 ? -1.5 : 2.0;
          corner->y += 1.0;
          part = live_run (live, &in, shown, CREASE_RUN_PREVIEW);
          full = live_run (whole, &in, shown | CREASE_METHOD_ERI, CREASE_RUN_PREVIEW);
          g_assert_cmpint (whole->sources_area.width, ==, 0);
          g_assert_cmpint (a->width, >, 0);
          g_assert_cmpint ((gint64) a->width * a->height, <, crease_image_n_pixels (part->warp) / 2);
          assert_same (live->y_dawf, whole->y_dawf);
          assert_same (part->dawf, full->dawf);
          assert_same (part->d_syn_dawf, full->d_syn_dawf);
          assert_same (part->warp, full->warp);
          assert_same_on_bm (part->d_src, full->d_src, part->labels);
          g_assert_cmpmem (&part->cord_dawf, sizeof part->cord_dawf, &full->cord_dawf,
                           sizeof full->cord_dawf);
          g_assert_cmpmem (&part->cord0_dawf, sizeof part->cord0_dawf, &full->cord0_dawf,
                           sizeof full->cord0_dawf);
          g_assert_cmpmem (&part->cord_mapped_dawf, sizeof part->cord_mapped_dawf,
                           &full->cord_mapped_dawf, sizeof full->cord_mapped_dawf);
          g_assert_cmpmem (part->lambda, sizeof part->lambda, full->lambda, sizeof full->lambda);
          g_assert_cmpmem (&part->range, sizeof part->range, &full->range, sizeof full->range);
        }
      {
        g_autoptr (CreasePipeline) fresh = crease_pipeline_new ();
        g_autoptr (CreaseResult) released = live_run (live, &in, shown, CREASE_RUN_EXACT);
        g_autoptr (CreaseResult) cold = live_run (fresh, &in, shown, CREASE_RUN_EXACT);

        g_assert_cmpint (live->sources_area.width, ==, 0);
        assert_same (released->d_src, cold->d_src);
        assert_same (live->plane[CREASE_ROLE_SE], fresh->plane[CREASE_ROLE_SE]);
        assert_same (released->dawf, cold->dawf);
      }
      compare_with_cold (live, &in);
      crease_inputs_clear (&in);
    }
}

/* A drag's warp RGB and D_src are written into the last image but one once no result
 * holds it: a held one stays as it was, each warp is a cold run's to the bit, and each
 * D_src on BM the one of a pipeline that warps the sources whole (ERI asked too). */
static void
test_warp_rgb_reused (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreasePipeline) whole = crease_pipeline_new ();
  CreaseMethods shown = CREASE_METHOD_DAWF | CREASE_METHOD_WARP;
  g_autoptr (CreaseResult) held = NULL;
  g_autoptr (CreaseImage) held_copy = NULL;
  g_autoptr (CreaseImage) held_d_src = NULL;
  const CreaseImage *storage, *d_storage;
  CreaseInputs in;
  CreasePoint *corner;

  test_load_pair ("136", "002", FALSE, &in);
  held = live_run (live, &in, shown, CREASE_RUN_EXACT);
  crease_result_free (live_run (whole, &in, shown | CREASE_METHOD_ERI, CREASE_RUN_EXACT));
  held_copy = crease_image_copy (held->warp);
  held_d_src = crease_image_copy (held->d_src);
  storage = held->warp;
  d_storage = held->d_src;
  corner = &in.landmarks[CREASE_ROLE_SE]->points[48];
  for (int k = 0; k < 4; k++)
    {
      g_autoptr (CreasePipeline) fresh = crease_pipeline_new ();
      g_autoptr (CreaseResult) moved = NULL;
      g_autoptr (CreaseResult) full = NULL;
      g_autoptr (CreaseResult) cold = NULL;

      corner->x += k % 2 ? -2.0 : 3.0;
      corner->y += 1.0;
      moved = live_run (live, &in, shown, CREASE_RUN_PREVIEW);
      full = live_run (whole, &in, shown | CREASE_METHOD_ERI, CREASE_RUN_PREVIEW);
      cold = live_run (fresh, &in, shown, CREASE_RUN_EXACT);
      assert_same (moved->warp, cold->warp);
      g_assert_cmpint (live->sources_area.width, >, 0);
      assert_same_on_bm (moved->d_src, full->d_src, moved->labels);
      g_assert_cmpint (memcmp (moved->warp->data, held_copy->data,
                               crease_image_n_pixels (held_copy) * 3 * sizeof (float)), !=, 0);
      if (k < 2)
        {
          assert_same (held->warp, held_copy);
          assert_same (held->d_src, held_d_src);
        }
      if (k == 1)
        g_clear_pointer (&held, crease_result_free);
      /* the images the first result held, the run after it let them go */
      if (k == 2)
        {
          g_assert_true (moved->warp == storage);
          g_assert_true (moved->d_src == d_storage);
        }
    }
  crease_inputs_clear (&in);
}

/* The exact run of what the editor shows (DaWF) after @in's edits: its DaWF and CorD are a
 * cold run's to the bit, with D_folds filtered for BM only; after previews that @resolved
 * the same BM (a drag) within the tolerances only, as the live solver factorised the
 * regions that the cold run solves by multigrid. Then the exact run of every method
 * filters the whole box for the same BM: the plane keeps its stamp, so DaWF is not solved
 * again, and the result equals a cold run. */
static void
released_shown_first (CreasePipeline *live, const CreaseInputs *in, gboolean resolved)
{
  CreaseMethods all = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  g_autoptr (CreasePipeline) fresh = crease_pipeline_new ();
  g_autoptr (CreaseResult) preview = live_run (live, in, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW);
  g_autoptr (CreaseResult) shown = live_run (live, in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT);
  g_autoptr (CreaseResult) cold = live_run (fresh, in, all, CREASE_RUN_EXACT);
  g_autoptr (CreaseResult) rest = NULL;

  g_assert_false (ran_stage (preview, "align"));
  g_assert_true (ran_stage (shown, "align"));
  g_assert_true (ran_stage (shown, "folds"));
  g_assert_cmpuint (live->folds_read_on, !=, 0);
  if (resolved)
    {
      assert_close (live->y_dawf, fresh->y_dawf, "Y");
      assert_close (shown->dawf, cold->dawf, "DaWF");
      assert_cord_close (&shown->cord_dawf, &cold->cord_dawf);
      assert_cord_close (&shown->cord_mapped_dawf, &cold->cord_mapped_dawf);
    }
  else
    {
      assert_same (live->y_dawf, fresh->y_dawf);
      assert_same (shown->dawf, cold->dawf);
      g_assert_cmpmem (&shown->cord_dawf, sizeof shown->cord_dawf, &cold->cord_dawf,
                       sizeof cold->cord_dawf);
      g_assert_cmpmem (&shown->cord_mapped_dawf, sizeof shown->cord_mapped_dawf,
                       &cold->cord_mapped_dawf, sizeof cold->cord_mapped_dawf);
    }
  rest = live_run (live, in, all, CREASE_RUN_EXACT);
  g_assert_true (ran_stage (rest, "folds"));
  g_assert_false (ran_stage (rest, "solve"));
  g_assert_true (ran_stage (rest, "eri"));
  g_assert_cmpuint (live->folds_read_on, ==, 0);
  assert_same (live->se_folds, fresh->se_folds);
  compare_with_cold (live, in);
}

/* The editor's release: a stroke that grows a region out of its boxes, then a landmark
 * drag, each followed by the run of DaWF alone and then by the run of every method. */
static void
test_release_shown_first (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  g_autoptr (CreaseResult) first = NULL;
  CreaseInputs in;
  CreaseRect painted;

  folds_inputs (&in, log, &painted);
  in.params.align_source = CREASE_ALIGN_ON;
  first = live_run (live, &in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI, CREASE_RUN_EXACT);
  for (int k = 0; k <= 8; k++)
    {
      g_autoptr (CreaseResult) preview = NULL;

      test_dab (&in, log, painted.x + painted.width + 5 * k, painted.y + painted.height / 2.0, 4, 1);
      preview = live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW);
    }
  released_shown_first (live, &in, FALSE);
  for (int k = 0; k < 3; k++)
    {
      g_autoptr (CreaseResult) preview = NULL;

      in.landmarks[CREASE_ROLE_SE]->points[48].x += 1.0;
      preview = live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW);
    }
  released_shown_first (live, &in, TRUE);
  crease_inputs_clear (&in);
}

/* Aligned photos with one region of 48 000 unknowns: a multigrid solve of some tens of
 * milliseconds, cancelled from another thread at whatever point it has reached. */
static void
test_cancel (void)
{
  CreaseMethods both = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  int w = 300, h = 260, cancelled = 0;
  CreaseInputs in;

  crease_inputs_init (&in);
  for (int r = 0; r < 3; r++)
    {
      in.image[r] = crease_image_new (w, h, 3);
      for (gsize i = 0; i < crease_image_n_pixels (in.image[r]) * 3; i++)
        in.image[r]->data[i] = (float) (100 + 60 * sin (0.05 * (i / 3 % w) * (r + 1))
                                        + 30 * cos (0.07 * (i / 3 / w) + r));
    }
  in.labels = crease_labels_new (w, h);
  for (int y = 20; y < 220; y++)
    for (int x = 20; x < 260; x++)
      in.labels->data[y * w + x] = 1;
  for (int k = 0; k < 12; k++)
    {
      g_autoptr (GCancellable) cancellable = g_cancellable_new ();
      g_autoptr (CreaseResult) result = NULL;
      g_autoptr (GError) error = NULL;
      Canceller c = { cancellable, 3000 * k * k };
      GThread *thread;

      in.params.d0 = 1 + k;   /* a new right-hand side: a solve each run */
      thread = g_thread_new ("cancel", cancel_later, &c);
      result = crease_pipeline_run (live, &in, both, CREASE_RUN_EXACT, cancellable, &error);
      g_thread_join (thread);
      if (result == NULL)
        {
          g_assert_error (error, G_IO_ERROR, G_IO_ERROR_CANCELLED);
          cancelled++;
        }
      else
        g_assert_no_error (error);
    }
  g_test_message ("%d of 12 runs cancelled", cancelled);
  g_assert_cmpint (cancelled, >, 0);
  /* Whatever was cut short, the next run is whole. */
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* A synthetic aligned triple (no landmarks) with one painted rectangle. */
static void
flat_inputs (CreaseInputs *in, int w, int h)
{
  crease_inputs_init (in);
  for (int r = 0; r < 3; r++)
    {
      in->image[r] = crease_image_new (w, h, 3);
      for (gsize i = 0; i < crease_image_n_pixels (in->image[r]) * 3; i++)
        in->image[r]->data[i] = (float) (100 + 40 * sin (0.09 * (i / 3 % w) * (r + 1))
                                         + 20 * cos (0.05 * (i / 3 / w) + r));
    }
  in->labels = crease_labels_new (w, h);
  for (int y = 20; y < 60; y++)
    for (int x = 30; x < 90; x++)
      in->labels->data[y * w + x] = 1;
}

/* @in's photo @role replaced by a copy with pixel (@x, @y) not a number. */
static void
spoil_pixel (CreaseInputs *in, CreaseRole role, int x, int y)
{
  CreaseImage *copy = crease_image_copy (in->image[role]);

  for (int c = 0; c < 3; c++)
    copy->data[(gsize) c * crease_image_n_pixels (copy) + (gsize) y * copy->width + x] = NAN;
  crease_image_unref (in->image[role]);
  in->image[role] = copy;
}

static void
assert_not_finite (CreasePipeline *live, const CreaseInputs *in, const char *where)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseResult) result = crease_pipeline_run (live, in, CREASE_METHOD_DAWF,
                                                         CREASE_RUN_EXACT, NULL, &error);

  g_assert_null (result);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FAILED);
  g_assert_nonnull (strstr (error->message, "DaWF gave a value that is not a finite number"));
  g_assert_nonnull (strstr (error->message, where));
}

/* A DaWF result is checked for non-finite values once, and after a first whole check
 * only on BM while the target plane stays: a spoilt target off BM, or a spoilt source
 * on BM, is still refused, again on every run. */
static void
test_finite_checked (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  CreaseInputs in, spoilt;

  flat_inputs (&in, 120, 80);
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  crease_inputs_copy (&in, &spoilt);
  spoil_pixel (&spoilt, CREASE_ROLE_TN, 5, 70);
  assert_not_finite (live, &spoilt, "(5, 70)");
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  crease_inputs_clear (&spoilt);
  crease_inputs_copy (&in, &spoilt);
  spoil_pixel (&spoilt, CREASE_ROLE_SE, 50, 40);
  for (int k = 0; k < 2; k++)
    assert_not_finite (live, &spoilt, "DaWF");
  crease_inputs_clear (&spoilt);
  crease_inputs_clear (&in);
}

/* DaWF's Y is written off BM only when the target's plane or BM changed: a new target
 * with the same map, an erase, then a d0 step, each leave it the plane there. */
static void
test_off_bm_copied (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  CreaseInputs in;
  CreaseImage *brighter;

  flat_inputs (&in, 120, 80);
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  brighter = crease_image_copy (in.image[CREASE_ROLE_TN]);
  for (gsize i = 0; i < crease_image_n_pixels (brighter) * 3; i++)
    brighter->data[i] += 10;
  crease_image_unref (in.image[CREASE_ROLE_TN]);
  in.image[CREASE_ROLE_TN] = brighter;
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  assert_off_bm_is_tn (live);
  for (int y = 20; y < 60; y++)
    for (int x = 30; x < 50; x++)
      in.labels->data[y * in.labels->width + x] = 0;
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  assert_off_bm_is_tn (live);
  in.params.d0 = 2;
  crease_result_free (live_run (live, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT));
  assert_off_bm_is_tn (live);
  crease_inputs_clear (&in);
}

/* The editor's photos are compact (crease_image_load_rgb8()): landmark moves, dabs, an
 * erase and d0 changes, previewed and exact, give every output of float photos to the
 * bit, through the stages each edit re-runs. */
static void
test_compact_photos (void)
{
  const char *kinds[3] = { "neutral", "smiling", "neutral" }, *ids[3] = { "136", "136", "002" };
  g_autoptr (CreasePipeline) floats = crease_pipeline_new ();
  g_autoptr (CreasePipeline) compact = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  CreaseMethods all = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  CreaseImage *bytes[3];
  CreaseInputs in;
  CreaseRect painted;

  test_load_pair ("136", "002", FALSE, &in);
  in.params.detail = CREASE_DETAIL_FOLDS;
  in.labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in.labels_stamp, NULL);
  in.labels_log = log;
  g_assert_true (crease_labels_bounds (in.labels, &painted));
  for (int i = 0; i < 3; i++)
    {
      g_autofree char *jpg = test_face_path (kinds[i], ids[i], ".jpg");
      g_autoptr (GError) error = NULL;

      bytes[i] = crease_image_load_rgb8 (jpg, &error);
      g_assert_no_error (error);
      g_assert_true (crease_image_is_compact (bytes[i]));
      assert_images_same_bytes (bytes[i], in.image[i], jpg);
    }
  for (int k = 0; k < 8; k++)
    {
      CreaseRunFlags flags = k % 4 == 3 ? CREASE_RUN_EXACT : CREASE_RUN_PREVIEW;
      g_autoptr (CreaseResult) a = NULL;
      g_autoptr (CreaseResult) b = NULL;
      CreaseInputs c;

      if (k % 4 == 0)
        in.landmarks[CREASE_ROLE_SE]->points[50 + k].y += 1.5;
      else if (k % 4 == 1)
        test_dab (&in, log, painted.x + painted.width / 2.0, painted.y + k, 5, k < 4 ? 1 : 0);
      else
        in.params.d0 += 1.5;
      crease_inputs_copy (&in, &c);
      for (int i = 0; i < 3; i++)
        {
          crease_image_unref (c.image[i]);
          c.image[i] = crease_image_ref (bytes[i]);
        }
      a = live_run (floats, &in, all, flags);
      b = live_run (compact, &c, all, flags);
      crease_inputs_clear (&c);
      assert_same (a->dawf, b->dawf);
      assert_same (a->eri, b->eri);
      assert_same (a->warp, b->warp);
      g_assert_cmpmem (&a->cord_dawf, sizeof a->cord_dawf, &b->cord_dawf, sizeof b->cord_dawf);
      g_assert_cmpmem (&a->cord_eri, sizeof a->cord_eri, &b->cord_eri, sizeof b->cord_eri);
      g_assert_cmpmem (&a->cord_mapped_dawf, sizeof a->cord_mapped_dawf, &b->cord_mapped_dawf,
                       sizeof b->cord_mapped_dawf);
      g_assert_cmpmem (a->lambda, sizeof a->lambda, b->lambda, sizeof b->lambda);
      g_assert_cmpmem (&a->range, sizeof a->range, &b->range, sizeof b->range);
    }
  for (int i = 0; i < 3; i++)
    crease_image_unref (bytes[i]);
  crease_inputs_clear (&in);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/live/random-edits", test_random_edits);
  live_add_kept_tests ();
  g_test_add_func ("/live/drag-dawf-only", test_drag_dawf_only);
  g_test_add_func ("/live/drag-sources-area", test_drag_sources_area);
  g_test_add_func ("/live/warp-rgb-reused", test_warp_rgb_reused);
  g_test_add_func ("/live/release-shown-first", test_release_shown_first);
  g_test_add_func ("/live/cancel", test_cancel);
  live_add_idle_tests ();
  g_test_add_func ("/live/finite-checked", test_finite_checked);
  g_test_add_func ("/live/off-bm-copied", test_off_bm_copied);
  g_test_add_func ("/live/compact-photos", test_compact_photos);
  return g_test_run ();
}
