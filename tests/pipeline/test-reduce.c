/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Inputs reduced for drag previews: box averages, centre labels, pixel-centre landmark
 * maps, the reducer's cache, and the factor clamped so that a small face stays above
 * the IOD limit. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-reduce.h"
#include "crease-repair.h"
#include "test-util.h"

/* 5 x 3 by 2: full 2 x 2 blocks, a 1-wide right column, a 1-high bottom row, a corner. */
static void
test_image_box_average (void)
{
  g_autoptr (CreaseImage) image = crease_image_new (5, 3, 3);
  g_autoptr (CreaseImage) small = NULL;

  for (int c = 0; c < 3; c++)
    for (int y = 0; y < 3; y++)
      for (int x = 0; x < 5; x++)
        crease_image_plane (image, c)[y * 5 + x] = 100 * c + 10 * y + x * x;
  small = crease_image_reduce (image, 2);
  g_assert_cmpint (small->width, ==, 3);
  g_assert_cmpint (small->height, ==, 2);
  g_assert_cmpint (small->channels, ==, 3);
  for (int c = 0; c < 3; c++)
    {
      const float *p = crease_image_plane (small, c);

      /* (0..1, 0..1): x² 0, 1 on rows 0 and 10 */
      g_assert_cmpfloat_with_epsilon (p[0], 100 * c + (0 + 1 + 10 + 11) / 4.0, 1e-4);
      /* (2..3, 0..1): x² 4, 9 */
      g_assert_cmpfloat_with_epsilon (p[1], 100 * c + (4 + 9 + 14 + 19) / 4.0, 1e-4);
      /* (4, 0..1): one column */
      g_assert_cmpfloat_with_epsilon (p[2], 100 * c + (16 + 26) / 2.0, 1e-4);
      /* (0..1, 2): one row */
      g_assert_cmpfloat_with_epsilon (p[3], 100 * c + (20 + 21) / 2.0, 1e-4);
      /* (4, 2): the corner pixel alone */
      g_assert_cmpfloat_with_epsilon (p[5], 100 * c + 36, 1e-4);
    }
  /* The editor's compact photo of the same pixels reduces to the same floats, to the bit. */
  {
    g_autoptr (CreaseImage) compact = crease_image_crop_compact (image, &(CreaseRect) { 0, 0, 5, 3 });
    g_autoptr (CreaseImage) from_compact = crease_image_reduce (compact, 2);

    g_assert_true (crease_image_is_compact (compact));
    g_assert_cmpmem (from_compact->data, 3 * 3 * 2 * sizeof (float), small->data,
                     3 * 3 * 2 * sizeof (float));
  }
}

/* Each block takes the label at its centre pixel, clamped to the map. */
static void
test_labels_centre (void)
{
  g_autoptr (CreaseLabels) labels = crease_labels_new (7, 4);
  g_autoptr (CreaseLabels) small = NULL;

  for (int y = 0; y < 4; y++)
    for (int x = 0; x < 7; x++)
      labels->data[y * 7 + x] = 10 * y + x;
  small = crease_labels_reduce (labels, 3);
  g_assert_cmpint (small->width, ==, 3);
  g_assert_cmpint (small->height, ==, 2);
  g_assert_cmpint (small->data[0], ==, 11);          /* (1, 1) */
  g_assert_cmpint (small->data[1], ==, 14);          /* (4, 1) */
  g_assert_cmpint (small->data[2], ==, 16);          /* (7 -> 6, 1) */
  g_assert_cmpint (small->data[3], ==, 31);          /* (1, 4 -> 3) */
  g_assert_cmpint (small->data[5], ==, 36);          /* (6, 3) */
}

/* The centre of a block lands on the centre of its reduced pixel, and expand undoes it. */
static void
test_landmarks_pixel_centres (void)
{
  g_autoptr (CreaseLandmarks) lm = crease_landmarks_new (CREASE_N_IBUG);
  g_autoptr (CreaseLandmarks) copy = NULL;

  for (int i = 0; i < lm->n; i++)
    lm->points[i] = (CreasePoint) { 3.7 * i + 0.25, 1000.0 - 5.1 * i };
  lm->points[0] = (CreasePoint) { 0.5, 2.5 };   /* centre of the block (0..1, 2..3) */
  copy = crease_landmarks_copy (lm);
  crease_landmarks_reduce (copy, 2);
  g_assert_cmpfloat_with_epsilon (copy->points[0].x, 0.0, 1e-12);
  g_assert_cmpfloat_with_epsilon (copy->points[0].y, 1.0, 1e-12);
  g_assert_cmpfloat_with_epsilon (copy->points[1].x, (3.95 + 0.5) / 2 - 0.5, 1e-12);
  crease_landmarks_expand (copy, 2);
  for (int i = 0; i < lm->n; i++)
    {
      g_assert_cmpfloat_with_epsilon (copy->points[i].x, lm->points[i].x, 1e-9);
      g_assert_cmpfloat_with_epsilon (copy->points[i].y, lm->points[i].y, 1e-9);
    }
}

static void
inputs_of (CreaseInputs *in, int w, int h)
{
  crease_inputs_init (in);
  for (int r = 0; r < 3; r++)
    {
      in->image[r] = crease_image_new (w, h, 3);
      for (gsize i = 0; i < 3 * crease_image_n_pixels (in->image[r]); i++)
        in->image[r]->data[i] = (float) ((i * 7 + r * 13) % 256);
      in->landmarks[r] = crease_landmarks_new (CREASE_N_IBUG);
      for (int k = 0; k < CREASE_N_IBUG; k++)
        in->landmarks[r]->points[k] = (CreasePoint) { k + r, 2.0 * k };
    }
  in->labels = crease_labels_new (w, h);
  in->labels->data[w + 1] = 2;
  in->params.d0 = 3.5;
}

/* The reducer reduces a photo once while its pointer stays, redoes the map when it
 * changes, reduces landmarks every time, and starts over at another factor. */
static void
test_reducer_cache (void)
{
  g_autoptr (CreaseReducer) reducer = crease_reducer_new ();
  CreaseInputs in, a, b;
  CreaseImage *replaced;

  inputs_of (&in, 9, 6);
  crease_reducer_reduce (reducer, &in, 2, &a);
  g_assert_cmpint (a.image[0]->width, ==, 5);
  g_assert_cmpint (a.labels->height, ==, 3);
  g_assert_cmpint (a.labels->data[0], ==, 2);
  g_assert_cmpfloat (a.params.d0, ==, 3.5);
  g_assert_cmpfloat (a.landmarks[1]->points[3].x, ==, (4 + 0.5) / 2 - 0.5);

  /* the same photos: the same reduced ones; a moved landmark and a new map follow */
  in.landmarks[1]->points[3].x = 8;
  in.labels->data[9 + 1] = 0;
  crease_reducer_reduce (reducer, &in, 2, &b);
  for (int r = 0; r < 3; r++)
    g_assert_true (b.image[r] == a.image[r]);
  g_assert_cmpfloat (b.landmarks[1]->points[3].x, ==, (8 + 0.5) / 2 - 0.5);
  g_assert_cmpint (b.labels->data[0], ==, 0);
  crease_inputs_clear (&b);

  /* a new photo is reduced anew, the others kept */
  replaced = crease_image_new (9, 6, 3);
  g_clear_pointer (&in.image[2], crease_image_unref);
  in.image[2] = replaced;
  crease_reducer_reduce (reducer, &in, 2, &b);
  g_assert_true (b.image[0] == a.image[0]);
  g_assert_true (b.image[2] != a.image[2]);
  g_assert_cmpfloat (b.image[2]->data[0], ==, 0);
  crease_inputs_clear (&b);

  /* another factor: every size follows */
  crease_reducer_reduce (reducer, &in, 3, &b);
  g_assert_cmpint (b.image[0]->width, ==, 3);
  g_assert_cmpint (b.image[0]->height, ==, 2);
  g_assert_cmpint (b.labels->width, ==, 3);
  crease_inputs_clear (&b);
  crease_inputs_clear (&a);
  crease_inputs_clear (&in);
}

/* Landmarks at arbitrary doubles (a drag, a detector) reduced and expanded again are not
 * all themselves; expanded from their originals, those left alone are, to the bit, and
 * a moved one is expanded as before. */
static void
test_expand_from_original (void)
{
  g_autoptr (CreaseLandmarks) original = crease_landmarks_new (CREASE_N_IBUG);
  GRand *rand = g_rand_new_with_seed (3);
  int inexact = 0;

  for (int round = 0; round < 200; round++)
    for (int factor = 2; factor <= 4; factor *= 2)
      {
        g_autoptr (CreaseLandmarks) plain = NULL, used = NULL;

        for (int i = 0; i < original->n; i++)
          {
            original->points[i].x = g_rand_double_range (rand, 0, 1350);
            original->points[i].y = g_rand_double_range (rand, 0, 1800);
          }
        plain = crease_landmarks_copy (original);
        crease_landmarks_reduce (plain, factor);
        used = crease_landmarks_copy (plain);
        used->points[7].x += 2.5;          /* a repair moved this one */
        crease_landmarks_expand (plain, factor);
        for (int i = 0; i < original->n; i++)
          inexact += plain->points[i].x != original->points[i].x
                     || plain->points[i].y != original->points[i].y;
        crease_landmarks_expand_from (used, original, factor);
        for (int i = 0; i < original->n; i++)
          if (i != 7)
            {
              g_assert_true (used->points[i].x == original->points[i].x);
              g_assert_true (used->points[i].y == original->points[i].y);
            }
        g_assert_cmpfloat_with_epsilon (used->points[7].x, original->points[7].x + 2.5 * factor,
                                        1e-9);
      }
  g_test_message ("%d of %d points not themselves after the plain round trip", inexact,
                  200 * 2 * CREASE_N_IBUG);
  g_assert_cmpint (inexact, >, 0);
  g_rand_free (rand);
}

/* The demo's landmarks scaled about the origin so that the target's IOD is @iod px, with
 * the sources' a quarter larger; no images (the factor reads only landmarks). */
static void
scaled_landmarks (CreaseInputs *out, double iod)
{
  CreaseInputs demo;

  test_demo_inputs (&demo, 256);
  crease_inputs_init (out);
  for (int r = 0; r < 3; r++)
    {
      double k = (r == CREASE_ROLE_TN ? iod : 1.25 * iod)
                 / crease_landmarks_iod (demo.landmarks[CREASE_ROLE_TN]);

      out->landmarks[r] = crease_landmarks_copy (demo.landmarks[CREASE_ROLE_TN]);
      for (int i = 0; i < out->landmarks[r]->n; i++)
        {
          out->landmarks[r]->points[i].x *= k;
          out->landmarks[r]->points[i].y *= k;
        }
    }
  crease_inputs_clear (&demo);
}

/* The largest power of two that keeps the smallest face at 10 px or more. */
static void
test_factor_clamped_by_iod (void)
{
  static const struct { double iod; int asked, expected; } cases[] = {
    { 200, 4, 4 }, { 45, 4, 4 }, { 40, 4, 4 }, { 39.9, 4, 2 }, { 25, 4, 2 }, { 20, 4, 2 },
    { 19.9, 4, 1 }, { 12, 4, 1 }, { 10.5, 2, 1 }, { 30, 2, 2 }, { 30, 1, 1 }, { 200, 8, 8 },
    { 90, 8, 8 }, { 60, 8, 4 },
  };
  CreaseInputs in;

  for (guint k = 0; k < G_N_ELEMENTS (cases); k++)
    {
      scaled_landmarks (&in, cases[k].iod);
      g_assert_cmpfloat_with_epsilon (crease_landmarks_iod (in.landmarks[CREASE_ROLE_TN]),
                                      cases[k].iod, 1e-9);
      g_assert_cmpint (crease_reduction_for (&in, cases[k].asked), ==, cases[k].expected);
      crease_inputs_clear (&in);
    }
  /* The smallest face decides, whichever image it is in. */
  scaled_landmarks (&in, 100);
  g_assert_cmpint (crease_reduction_for (&in, 4), ==, 4);
  for (int i = 0; i < in.landmarks[CREASE_ROLE_SE]->n; i++)
    in.landmarks[CREASE_ROLE_SE]->points[i].x *= 0.3;
  g_assert_cmpint (crease_reduction_for (&in, 4), ==, 2);
  crease_inputs_clear (&in);
  /* Aligned mode has no faces: the factor asked. */
  crease_inputs_init (&in);
  g_assert_cmpint (crease_reduction_for (&in, 4), ==, 4);
}

/* A small face (IOD 20 to 40 px, made from the demo shrunk): the preview reduction asked
 * (4) would take it under 10 px, and the run is refused; at the clamped factor the
 * preview runs and gives a result with no fold. */
static void
test_small_face_preview (void)
{
  g_autoptr (CreaseReducer) shrink = crease_reducer_new ();
  g_autoptr (CreaseReducer) reducer = crease_reducer_new ();
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  g_autoptr (CreaseResult) refused = NULL, previewed = NULL;
  g_autoptr (GError) error = NULL;
  CreaseInputs demo, small, reduced;
  double iod;
  int s = 1, f;

  test_demo_inputs (&demo, 256);
  while (crease_landmarks_iod (demo.landmarks[CREASE_ROLE_TN]) / (s * 2) >= 20)
    s *= 2;
  crease_reducer_reduce (shrink, &demo, s, &small);
  iod = crease_landmarks_iod (small.landmarks[CREASE_ROLE_TN]);
  for (int r = 0; r < 3; r++)
    iod = MIN (iod, crease_landmarks_iod (small.landmarks[r]));
  g_test_message ("the demo shrunk %d times: smallest IOD %.1f px, %d × %d", s, iod,
                  small.image[CREASE_ROLE_TN]->width, small.image[CREASE_ROLE_TN]->height);
  g_assert_cmpfloat (iod, >=, 20);
  g_assert_cmpfloat (iod, <, 40);

  crease_reducer_reduce (reducer, &small, 4, &reduced);
  refused = crease_pipeline_run (pipeline, &reduced, CREASE_METHOD_WARP, CREASE_RUN_PREVIEW,
                                 NULL, &error);
  g_assert_null (refused);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "at least 10 px"));
  g_test_message ("at 1/4: %s", error->message);
  g_clear_error (&error);
  crease_inputs_clear (&reduced);

  f = crease_reduction_for (&small, 4);
  g_assert_cmpint (f, ==, 2);
  crease_reducer_reduce (reducer, &small, f, &reduced);
  previewed = crease_pipeline_run (pipeline, &reduced, CREASE_METHOD_WARP, CREASE_RUN_PREVIEW,
                                   NULL, &error);
  g_assert_no_error (error);
  g_assert_nonnull (previewed);
  g_assert_nonnull (previewed->warp);
  g_assert_cmpint (previewed->mesh_inverted, ==, 0);
  crease_inputs_clear (&reduced);
  crease_inputs_clear (&small);
  crease_inputs_clear (&demo);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/reduce/image-box-average", test_image_box_average);
  g_test_add_func ("/reduce/labels-centre", test_labels_centre);
  g_test_add_func ("/reduce/landmarks-pixel-centres", test_landmarks_pixel_centres);
  g_test_add_func ("/reduce/reducer-cache", test_reducer_cache);
  g_test_add_func ("/reduce/expand-from-original", test_expand_from_original);
  g_test_add_func ("/reduce/factor-clamped-by-iod", test_factor_clamped_by_iod);
  g_test_add_func ("/reduce/small-face-preview", test_small_face_preview);
  return g_test_run ();
}
