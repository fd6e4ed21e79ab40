/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The range bound on an automatic lambda_r (doc/algorithm.md §5): an amplified source fold
 * on a low-contrast target stays within the target's own range, an explicit lambda is never
 * bounded, and a region left outside is named in a warning. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-demo.h"
#include "crease-error.h"
#include "crease-pipeline.h"
#include "crease-range.h"
#include "test-util.h"

/* One region, a plain target of low contrast, a source whose fold in F_se is deep. */
static void
fold_labels_and_planes (CreaseLabels **labels, float **tn, float **y, int w, int h)
{
  *labels = crease_labels_new (w, h);
  *tn = g_new (float, w * h);
  *y = g_new (float, w * h);
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++)
      {
        gsize k = (gsize) j * w + i;

        (*tn)[k] = 120 + 20 * sin (0.3 * i) * cos (0.2 * j);
        (*labels)->data[k] = i >= 20 && i < 60 && j >= 20 && j < 60;
        (*y)[k] = (*tn)[k] - ((*labels)->data[k] && abs (i - j) < 3 ? 150 : 0);
      }
}

/* The scale brings the region back under the allowed share outside (it aims at half of it,
 * float rounding aside), and is the largest that does. */
static void
test_scales (void)
{
  int w = 80, h = 80;
  CreaseLabels *labels;
  float *tn, *y, *scaled = g_new (float, w * h);
  CreaseRanges ranges;
  double scale[CREASE_MAX_REGIONS], outside[CREASE_MAX_REGIONS];

  fold_labels_and_planes (&labels, &tn, &y, w, h);
  crease_region_ranges (labels, tn, &ranges);
  g_assert_true (ranges.present[1]);
  g_assert_false (ranges.present[2]);
  g_assert_cmpfloat (ranges.lo[1], >, 98);
  g_assert_cmpfloat (ranges.hi[1], <, 142);
  crease_region_outside (labels, tn, y, &ranges, outside);
  g_assert_cmpfloat (outside[1], >, 0.05);
  crease_region_bound_scales (labels, tn, y, &ranges, scale);
  g_assert_cmpfloat (scale[1], >, 0.01);
  g_assert_cmpfloat (scale[1], <, 0.5);
  g_assert_cmpfloat (scale[2], ==, 1.0);
  for (double f = 1.0; f <= 1.05; f += 0.05)
    {
      for (int k = 0; k < w * h; k++)
        scaled[k] = tn[k] + f * scale[1] * (y[k] - tn[k]);
      crease_region_outside (labels, tn, scaled, &ranges, outside);
      if (f == 1.0)
        g_assert_cmpfloat (outside[1], <=, CREASE_RANGE_ALLOWED);
      else
        g_assert_cmpfloat (outside[1], >, CREASE_RANGE_ALLOWED / 2);
    }
  /* A result inside its range is left alone. */
  crease_region_bound_scales (labels, tn, tn, &ranges, scale);
  g_assert_cmpfloat (scale[1], ==, 1.0);
  crease_labels_free (labels);
  g_free (tn);
  g_free (y);
  g_free (scaled);
}

static gboolean
has_warning (const CreaseResult *r, const char *text)
{
  for (guint i = 0; i < r->warnings->len; i++)
    if (strstr (r->warnings->pdata[i], text))
      return TRUE;
  return FALSE;
}

static CreaseResult *
run (CreasePipeline *p, const CreaseInputs *in)
{
  g_autoptr (GError) error = NULL;
  CreaseResult *r = crease_pipeline_run ((CreasePipeline *) p, in, CREASE_METHOD_DAWF,
                                         CREASE_RUN_EXACT, NULL, &error);

  g_assert_no_error (error);
  return r;
}

/* 030 onto 092 (a smooth source's smile line on a bearded target): eq. 6 gives region 1
 * λ 2.1, and 0.5 % of it leaves the target's range. Bounded, it is inside, λ still at
 * least 1 and each region's CorD as it was (CorD is a cosine: a region scaled alone keeps
 * it). Given by hand, the same λ is used as given and the region is named in a warning. */
static void
test_photos (void)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  CreaseInputs in;
  CreaseResult *bounded, *by_hand;

  test_load_pair ("030", "092", FALSE, &in);
  /* The paper's detail: with only the folds mapped (§5a), region 1 stays inside. */
  in.params.detail = CREASE_DETAIL_ALL;
  bounded = run (p, &in);
  g_assert_cmpfloat (bounded->lambda_unbounded[1], >, 1.5);
  g_assert_cmpfloat (bounded->outside_unbounded[1], >, 2 * CREASE_RANGE_ALLOWED);
  g_assert_cmpfloat (bounded->lambda[1], <, 0.9 * bounded->lambda_unbounded[1]);
  g_assert_cmpfloat (bounded->lambda[1], >=, 1.0);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (bounded->range.present[r])
      {
        g_assert_cmpfloat (bounded->lambda[r], <=, bounded->lambda_unbounded[r]);
        g_assert_cmpfloat (bounded->outside[r], <=, CREASE_RANGE_ALLOWED);
      }
  g_assert_false (has_warning (bounded, "leaves the target's own range"));

  in.params.lambda_override[1] = bounded->lambda_unbounded[1];
  by_hand = run (p, &in);
  g_assert_cmpfloat (by_hand->lambda[1], ==, bounded->lambda_unbounded[1]);
  g_assert_cmpfloat (by_hand->outside[1], ==, by_hand->outside_unbounded[1]);
  g_assert_cmpfloat (by_hand->outside[1], ==, bounded->outside_unbounded[1]);
  g_assert_true (has_warning (by_hand, "region 1 leaves the target's own range"));
  /* The dip changes the fold's shape, a little, where it lowers λ. */
  g_assert_cmpfloat (fabs (by_hand->cord_dawf.region[1] - bounded->cord_dawf.region[1]), <,
                     bounded->lowered[1] > 0 ? 0.02 : 1e-3);
  g_test_message ("030 -> 092: λ1 %.3f -> %.3f, outside %.2f %% -> %.2f %%, lowered on "
                  "%.2f %%, CorD1 %.4f (by hand %.4f)",
                  bounded->lambda_unbounded[1], bounded->lambda[1],
                  100 * bounded->outside_unbounded[1], 100 * bounded->outside[1],
                  100 * bounded->lowered[1], bounded->cord_dawf.region[1],
                  by_hand->cord_dawf.region[1]);
  crease_result_free (bounded);
  crease_result_free (by_hand);
  crease_inputs_clear (&in);
}

/* The lowest luma of region @r in the DaWF result's RGB (the colour rebuilt included). */
static double
region_min (const CreaseResult *res, int r)
{
  const CreaseLabels *labels = res->labels;
  const float *c[3];
  double lo = G_MAXDOUBLE;

  for (int i = 0; i < 3; i++)
    c[i] = crease_image_plane (res->dawf, i);
  for (gsize k = 0; k < (gsize) labels->width * labels->height; k++)
    if (labels->data[k] == r)
      lo = MIN (lo, 0.299 * c[0][k] + 0.587 * c[1][k] + 0.114 * c[2][k]);
  return lo;
}

/* The drawn demo's region 1: a deep source fold on a darker target, λ 0.99 from eq. 6, and
 * 13 % of it darker than the target's skin around it (a near-black stroke) before the dip.
 * The range is the target's skin (its shadowed cheek, about 41), not its hair and pupils
 * (22); the bound cannot scale a λ under 1, so the dip lowers λ along the stroke only: the
 * region comes inside, λ_r stays eq. 6's, the other regions keep theirs. By hand, the
 * same λ is the paper's, left outside and named in a warning. */
static void
test_drawn_demo (void)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (GError) error = NULL;
  CreaseInputs in;
  CreaseResult *r, *by_hand;

  crease_inputs_init (&in);
  g_assert_true (crease_demo_generate (512, &in, &error));
  r = run (p, &in);
  g_assert_cmpfloat (r->lambda_unbounded[1], <, 1.0);
  g_assert_cmpfloat (r->lambda[1], ==, r->lambda_unbounded[1]);
  g_assert_cmpfloat (r->range.lo[1], >, 35);
  g_assert_cmpfloat (r->outside_unbounded[1], >, 20 * CREASE_RANGE_ALLOWED);
  g_assert_cmpfloat (r->outside[1], <=, CREASE_RANGE_ALLOWED);
  g_assert_cmpfloat (r->lowered[1], >, 0.0);
  g_assert_cmpfloat (r->lowered[1], <, 1.0);
  g_assert_cmpfloat (r->cord_dawf.region[1], >, 0.85);
  g_assert_cmpfloat (region_min (r, 1), >, 0.5 * r->range.lo[1]);
  g_assert_false (has_warning (r, "leaves the target's own range"));
  for (int k = 2; k < CREASE_MAX_REGIONS; k++)
    if (r->range.present[k])
      g_assert_cmpfloat (r->lowered[k], ==, 0.0);

  in.params.lambda_override[1] = r->lambda_unbounded[1];
  by_hand = run (p, &in);
  g_assert_cmpfloat (by_hand->outside[1], ==, by_hand->outside_unbounded[1]);
  g_assert_cmpfloat (by_hand->outside[1], >, 20 * CREASE_RANGE_ALLOWED);
  g_assert_cmpfloat (by_hand->lowered[1], ==, 0.0);
  g_assert_true (has_warning (by_hand, "region 1 leaves the target's own range"));
  g_test_message ("drawn demo region 1: range %.0f..%.0f, outside %.2f %% -> %.2f %%, λ "
                  "lowered on %.1f %%, darkest %.1f (by hand %.1f), CorD1 %.4f (by hand %.4f)",
                  r->range.lo[1], r->range.hi[1], 100 * r->outside_unbounded[1],
                  100 * r->outside[1], 100 * r->lowered[1], region_min (r, 1),
                  region_min (by_hand, 1), r->cord_dawf.region[1],
                  by_hand->cord_dawf.region[1]);
  crease_result_free (r);
  crease_result_free (by_hand);
  crease_inputs_clear (&in);
}

/* Aligned mode is the paper: measured, never bounded. */
static void
test_aligned (void)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (GError) error = NULL;
  CreaseInputs in, aligned;
  CreaseResult *r;

  crease_inputs_init (&in);
  g_assert_true (crease_demo_generate (384, &in, &error));
  crease_inputs_init (&aligned);
  for (int i = 0; i < 3; i++)
    aligned.image[i] = crease_image_ref (in.image[i]);
  aligned.labels = crease_labels_copy (in.labels);
  /* On one grid already (the demo's faces are not): only what is measured matters here. */
  r = crease_pipeline_run (p, &aligned, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  for (int k = 1; k < CREASE_MAX_REGIONS; k++)
    if (r->range.present[k])
      {
        g_assert_cmpfloat (r->lambda[k], ==, r->lambda_unbounded[k]);
        g_assert_cmpfloat (r->outside[k], ==, r->outside_unbounded[k]);
      }
  crease_result_free (r);
  crease_inputs_clear (&in);
  crease_inputs_clear (&aligned);
}

static void
assert_ranges_equal (const CreaseRanges *a, const CreaseRanges *b)
{
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    {
      g_assert_cmpint (a->present[r], ==, b->present[r]);
      g_assert_cmpuint (a->count[r], ==, b->count[r]);
      g_assert_cmpfloat (a->lo[r], ==, b->lo[r]);
      g_assert_cmpfloat (a->hi[r], ==, b->hi[r]);
    }
}

/* Ranges kept from the last map: a region whose box stayed keeps its range, one whose box
 * grew or that appeared is measured again, and each equals a fresh measure. */
static void
test_ranges_kept (void)
{
  int w = 160, h = 120;
  CreaseLabels *labels;
  float *tn, *y;
  CreaseRanges last, kept, fresh;

  fold_labels_and_planes (&labels, &tn, &y, w, h);
  for (int k = 0; k < w * h; k++)
    tn[k] += (float) (k % w) * 0.5f;
  for (int j = 70; j < 80; j++)
    for (int i = 90; i < 100; i++)
      labels->data[j * w + i] = 2;
  crease_region_ranges (labels, tn, &last);
  /* A dab inside region 1, region 2 grown to the right, region 3 new. */
  labels->data[30 * w + 30] = 0;
  for (int j = 72; j < 76; j++)
    for (int i = 100; i < 112; i++)
      labels->data[j * w + i] = 2;
  labels->data[100 * w + 20] = 3;
  crease_region_ranges_from (labels, tn, NULL, &last, &kept);
  crease_region_ranges (labels, tn, &fresh);
  assert_ranges_equal (&kept, &fresh);
  /* Region 2's range did move: a kept one would be wrong. */
  g_assert_cmpfloat (fresh.hi[2], !=, last.hi[2]);
  g_assert_cmpfloat (fresh.lo[1], ==, last.lo[1]);
  /* In place, as the pipeline calls it. */
  crease_region_ranges_from (labels, tn, NULL, &last, &last);
  assert_ranges_equal (&last, &fresh);
  crease_labels_free (labels);
  g_free (tn);
  g_free (y);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/range/scales", test_scales);
  g_test_add_func ("/range/photos", test_photos);
  g_test_add_func ("/range/drawn-demo", test_drawn_demo);
  g_test_add_func ("/range/aligned", test_aligned);
  g_test_add_func ("/range/ranges-kept", test_ranges_kept);
  return g_test_run ();
}
