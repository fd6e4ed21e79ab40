/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the face box: the pipeline works on the face and pastes it back into the photo. */
#include "config.h"

#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

#include "crease-facebox.h"
#include "crease-pipeline.h"
#include "facebox-util.h"
#include "test-util.h"

/* Outside the face box the saved result is the target photo, byte for byte; inside it is
 * the te grid's image. Compact photos (as crease-cli loads them) in, PNG and JPEG out. */
static void
test_pasted_outside (void)
{
  g_autoptr (CreaseResult) result = NULL;
  g_autoptr (CreaseImage) back = NULL, whole = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-facebox-XXXXXX", NULL);
  g_autofree char *png = g_build_filename (dir, "out.png", NULL);
  g_autoptr (GError) error = NULL;
  g_autofree guint8 *want = NULL, *got = NULL, *patch = NULL;
  const CreaseImage *tn;
  CreaseInputs in;
  gsize changed = 0;

  if (!load_pair (&in, TRUE))
    return;
  tn = in.image[CREASE_ROLE_TN];
  g_assert_true (crease_image_is_compact (tn));
  result = run (&in, CREASE_RUN_EXACT);
  /* The box is the face's, not the frame: smaller than the photo on every side here. */
  g_assert_cmpint (result->frame_width, ==, tn->width);
  g_assert_cmpint (result->frame_x, >, 0);
  g_assert_cmpint (result->frame_y, >, 0);
  g_assert_cmpint (result->frame_x + result->width, <, tn->width);
  g_assert_cmpint (result->width, <, tn->width);
  g_assert_true (crease_result_save (result, result->dawf, png, &error));
  g_assert_no_error (error);
  back = crease_image_load_compact (png, &error);
  g_assert_no_error (error);
  g_assert_cmpint (back->width, ==, tn->width);
  g_assert_cmpint (back->height, ==, tn->height);
  want = g_malloc ((gsize) tn->width * 3);
  got = g_malloc ((gsize) tn->width * 3);
  patch = g_malloc ((gsize) result->width * 3);
  for (int y = 0; y < tn->height; y++)
    {
      gboolean in_rows = y >= result->frame_y && y < result->frame_y + result->height;

      crease_image_get_row (tn, y, want);
      crease_image_get_row (back, y, got);
      if (in_rows)
        {
          crease_image_get_row (result->dawf, y - result->frame_y, patch);
          g_assert_cmpmem (got + 3 * result->frame_x, result->width * 3, patch, result->width * 3);
          changed += memcmp (want + 3 * result->frame_x, patch, result->width * 3) != 0;
          g_assert_cmpmem (got, 3 * result->frame_x, want, 3 * result->frame_x);
          g_assert_cmpmem (got + 3 * (result->frame_x + result->width),
                           3 * (tn->width - result->frame_x - result->width),
                           want + 3 * (result->frame_x + result->width),
                           3 * (tn->width - result->frame_x - result->width));
        }
      else
        g_assert_cmpmem (got, tn->width * 3, want, tn->width * 3);
    }
  g_assert_cmpuint (changed, >, 100);     /* the face did change */
  /* The float paste (the editor's view) agrees with the saved file. */
  whole = crease_result_paste (result, result->dawf);
  for (int y = 0; y < tn->height; y += 97)
    {
      crease_image_get_row (whole, y, want);
      crease_image_get_row (back, y, got);
      g_assert_cmpmem (got, tn->width * 3, want, tn->width * 3);
    }
  g_unlink (png);
  g_rmdir (dir);
  crease_inputs_clear (&in);
}

/* Inside the face box the result is close to what the whole-frame pipeline (as before
 * face boxes) gives, but not equal, and cannot be: the meshes' frame vertices sit on the
 * box's edge rather than the photo's, so the elastic (non-landmark) vertices between face
 * and frame are placed differently (doc/algorithm.md §3), and with them the resampling of
 * every photo moves by a fraction of a pixel wherever no landmark pins it (the forehead,
 * the cheeks). On textured skin that is a few grey levels. Measured on 136 -> 002: mean
 * |difference| 2.4 grey levels over the box, 3.1 inside the regions, V_te identical, CorD
 * 0.9570 (box) and 0.9564 (whole frame). Asserted: V_te equal, means under 4 and 5 grey
 * levels, CorD within 0.01, so that a real change of the mapping (a wrong offset, a lost
 * region) fails. */
static void
test_matches_whole_frame (void)
{
  g_autoptr (CreaseResult) boxed = NULL, whole = NULL;
  CreaseInputs in;
  double sum = 0, sum_bm = 0;
  gsize n = 0, n_bm = 0;

  if (!load_pair (&in, FALSE))
    return;
  boxed = run (&in, CREASE_RUN_EXACT);
  whole = run (&in, CREASE_RUN_WHOLE_FRAME);
  g_assert_cmpint (whole->width, ==, in.image[CREASE_ROLE_TN]->width);
  g_assert_cmpint (whole->frame_x, ==, 0);
  g_assert_cmpint (boxed->width, <, whole->width);
  for (int c = 0; c < 3; c++)
    for (int y = 0; y < boxed->height; y++)
      for (int x = 0; x < boxed->width; x++)
        {
          float a = crease_image_plane (boxed->dawf, c)[(gsize) y * boxed->width + x];
          float b = crease_image_plane (whole->dawf, c)[(gsize) (y + boxed->frame_y) * whole->width
                                                        + x + boxed->frame_x];
          sum += fabs (a - b);
          n++;
          if (boxed->labels->data[(gsize) y * boxed->width + x])
            {
              sum_bm += fabs (a - b);
              n_bm++;
            }
        }
  g_test_message ("box vs whole frame: mean |difference| %.3f grey levels (%.3f in BM); "
                  "CorD %.4f / %.4f", sum / n, sum_bm / n_bm, boxed->cord_dawf.overall,
                  whole->cord_dawf.overall);
  for (int i = 0; i < boxed->landmarks_te->n; i++)
    {
      g_assert_cmpfloat (fabs (boxed->landmarks_te->points[i].x
                               - whole->landmarks_te->points[i].x), <, 1e-6);
      g_assert_cmpfloat (fabs (boxed->landmarks_te->points[i].y
                               - whole->landmarks_te->points[i].y), <, 1e-6);
    }
  g_assert_cmpfloat (sum / n, <, 4.0);
  g_assert_cmpfloat (sum_bm / n_bm, <, 5.0);
  g_assert_cmpfloat (fabs (boxed->cord_dawf.overall - whole->cord_dawf.overall), <, 0.01);
  g_assert_cmpfloat (fabs (boxed->cord_eri.overall - whole->cord_eri.overall), <, 0.01);
  crease_inputs_clear (&in);
}

/* The same photos padded into other frames, at offsets that keep the boxes' 16-pixel grid:
 * the result on the face is the small frame's, translated. A strong test of generality:
 * any frame size, aspect ratio (16:9, portrait, 12 MP) and face position. Differences can
 * only come from rounding of the translated coordinates: at most 1 grey level, rarely. */
static void
check_translated (const CreaseResult *small, int w, int h, const int offsets[3][2])
{
  g_autoptr (CreaseResult) big = NULL;
  CreaseInputs in;
  gsize n_differ;
  float worst;

  if (!load_pair (&in, FALSE))
    return;
  for (int i = 0; i < 3; i++)
    pad_role (&in, i, w, h, offsets[i][0], offsets[i][1]);
  big = run (&in, CREASE_RUN_EXACT);
  g_assert_cmpint (big->frame_width, ==, w);
  g_assert_cmpint (big->width, ==, small->width);
  g_assert_cmpint (big->height, ==, small->height);
  g_assert_cmpint (big->frame_x, ==, small->frame_x + offsets[CREASE_ROLE_TN][0]);
  g_assert_cmpint (big->frame_y, ==, small->frame_y + offsets[CREASE_ROLE_TN][1]);
  worst = max_difference (big->dawf, small->dawf, 0, 0, 0, 0, small->width, small->height,
                          &n_differ);
  g_test_message ("%d×%d: %" G_GSIZE_FORMAT " values differ, by at most %.0f", w, h,
                  n_differ, worst);
  g_assert_cmpfloat (worst, <=, 1.0);
  g_assert_cmpuint (n_differ, <, crease_image_n_pixels (small->dawf) / 1000);
  g_assert_cmpfloat (fabs (big->cord_dawf.overall - small->cord_dawf.overall), <, 1e-4);
  for (int i = 0; i < big->landmarks_te->n; i++)
    {
      g_assert_cmpfloat (fabs (big->landmarks_te->points[i].x - offsets[2][0]
                               - small->landmarks_te->points[i].x), <, 1e-6);
      g_assert_cmpfloat (fabs (big->landmarks_te->points[i].y - offsets[2][1]
                               - small->landmarks_te->points[i].y), <, 1e-6);
    }
  crease_inputs_clear (&in);
}

static void
test_translated_frames (void)
{
  static const int wide[3][2] = { { 320, 48 }, { 160, 0 }, { 800, 48 } };
  static const int huge[3][2] = { { 2400, 1600 }, { 64, 1200 }, { 1600, 960 } };
  static const int portrait[3][2] = { { 0, 0 }, { 0, 0 }, { 0, 400 } };
  g_autoptr (CreaseResult) small = NULL;
  CreaseInputs in;

  if (!load_pair (&in, FALSE))
    return;
  small = run (&in, CREASE_RUN_EXACT);
  crease_inputs_clear (&in);
  check_translated (small, 2560, 1440, wide);      /* 16:9 */
  check_translated (small, 1350, 1800, portrait);
  check_translated (small, 4000, 3000, huge);      /* 12 MP */
}

/* Aligned mode, DaWF alone: the boxes are the regions' with the rings their range reads,
 * smaller than the frame, and the pasted result, CorD and λ are the whole frame's to the
 * bit; also with a region on the frame's corner, where the box is clamped. */
static CreaseResult *
run_aligned (const CreaseInputs *in, CreaseRunFlags flags)
{
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  g_autoptr (GError) error = NULL;
  CreaseResult *result = crease_pipeline_run (pipeline, in, CREASE_METHOD_DAWF, flags, NULL,
                                              &error);

  g_assert_no_error (error);
  return result;
}

static void
check_aligned_box (const CreaseInputs *in, int share)
{
  g_autoptr (CreaseResult) boxed = run_aligned (in, CREASE_RUN_EXACT);
  g_autoptr (CreaseResult) whole = run_aligned (in, CREASE_RUN_WHOLE_FRAME);
  g_autoptr (CreaseImage) a = crease_result_paste (boxed, boxed->dawf);
  g_autoptr (CreaseImage) b = crease_result_paste (whole, whole->dawf);

  g_test_message ("aligned box %d×%d at (%d, %d) in %d×%d", boxed->width, boxed->height,
                  boxed->frame_x, boxed->frame_y, boxed->frame_width, boxed->frame_height);
  g_assert_cmpint (whole->width, ==, whole->frame_width);
  g_assert_cmpint ((gint64) boxed->width * boxed->height, <,
                   (gint64) whole->width * whole->height / share);
  g_assert_cmpmem (a->data, 3 * crease_image_n_pixels (a) * sizeof (float), b->data,
                   3 * crease_image_n_pixels (b) * sizeof (float));
  g_assert_cmpfloat (boxed->cord_dawf.overall, ==, whole->cord_dawf.overall);
  g_assert_cmpmem (boxed->lambda, sizeof boxed->lambda, whole->lambda, sizeof whole->lambda);
  g_assert_cmpmem (boxed->range.lo, sizeof boxed->range.lo, whole->range.lo,
                   sizeof whole->range.lo);
  g_assert_cmpmem (boxed->range.hi, sizeof boxed->range.hi, whole->range.hi,
                   sizeof whole->range.hi);
  g_assert_cmpmem (boxed->outside, sizeof boxed->outside, whole->outside,
                   sizeof whole->outside);
}

static void
test_aligned_region_box (void)
{
  CreaseInputs in;

  load_pair (&in, FALSE);
  for (int i = 0; i < 3; i++)
    g_clear_pointer (&in.landmarks[i], crease_landmarks_free);
  check_aligned_box (&in, 4);
  for (int y = 0; y < 40; y++)
    memset (in.labels->data + (gsize) y * in.labels->width, 6, 30);
  check_aligned_box (&in, 1);
  crease_inputs_clear (&in);
}

/* A face at the frame's edge: the box is clamped, the result is whole and pasted. */
static void
test_face_at_edge (void)
{
  g_autoptr (CreaseResult) result = NULL;
  CreaseInputs in;

  if (!load_pair (&in, FALSE))
    return;
  /* 002's face starts at x = 453: cut 350 columns off the left, 210 rows off the bottom,
   * so that the margin (250 px) is cut on two sides. (With the chin 30 px from the edge
   * the source meshes fold, with or without face boxes: the shared topology's thin
   * triangles at the edge, which a rest mesh of each face's own would avoid.) */
  pad_role (&in, CREASE_ROLE_TN, 1000, 1140, -350, 0);
  result = run (&in, CREASE_RUN_EXACT);
  g_assert_cmpint (result->frame_x, ==, 0);
  g_assert_cmpint (result->frame_y + result->height, ==, 1140);
  g_assert_cmpint (result->frame_x + result->width, <, 1000);
  g_assert_cmpfloat (result->cord_mapped_dawf.overall, >, 0.9);
  crease_inputs_clear (&in);
}

/* A box-filtered copy of @image, @f times smaller. */
static CreaseImage *
shrink (const CreaseImage *image, int f)
{
  int w = image->width / f, h = image->height / f;
  CreaseImage *out = crease_image_new (w, h, 3);

  for (int c = 0; c < 3; c++)
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++)
        {
          double sum = 0;

          for (int j = 0; j < f; j++)
            for (int i = 0; i < f; i++)
              sum += crease_image_plane (image, c)[(gsize) (y * f + j) * image->width + x * f + i];
          crease_image_plane (out, c)[(gsize) y * w + x] = rint (sum / (f * f));
        }
  return out;
}

/* A tiny target face (IOD about 45 px) in a big 1920×1080 frame. */
static void
test_tiny_face (void)
{
  g_autoptr (CreaseResult) result = NULL;
  g_autoptr (CreaseImage) small = NULL;
  CreaseInputs in;

  if (!load_pair (&in, FALSE))
    return;
  small = shrink (in.image[CREASE_ROLE_TN], 4);
  crease_image_unref (in.image[CREASE_ROLE_TN]);
  in.image[CREASE_ROLE_TN] = pad_image (small, 1920, 1080, 1200, 600);
  for (int i = 0; i < in.landmarks[CREASE_ROLE_TN]->n; i++)
    {
      CreasePoint *p = &in.landmarks[CREASE_ROLE_TN]->points[i];

      p->x = (p->x + 0.5) / 4 - 0.5 + 1200;
      p->y = (p->y + 0.5) / 4 - 0.5 + 600;
    }
  result = run (&in, CREASE_RUN_EXACT);
  g_assert_cmpint (result->width, <, 320);
  g_assert_cmpint (result->height, <, 320);
  g_assert_cmpint (result->frame_x, >, 1200);
  g_assert_cmpfloat (result->cord_mapped_dawf.overall, >, 0.8);
  crease_inputs_clear (&in);
}

/* The box rule itself: margin, snapping, clamping, regions carried in. */
static void
test_box_rule (void)
{
  g_autoptr (CreaseLandmarks) l = crease_landmarks_new (CREASE_N_IBUG);
  const CreaseLandmarks *sets[] = { l };
  CreaseRect box, far = { 1500, 100, 10, 10 };

  for (int i = 0; i < l->n; i++)
    {
      l->points[i].x = 400 + (i % 10) * 20;     /* 400 .. 580: s = 180 */
      l->points[i].y = 300 + (i / 10) * 10;     /* 300 .. 360 */
    }
  box = crease_face_box (sets, 1, NULL, 2000, 1000);
  g_assert_cmpint (box.x, ==, 304);             /* 400 - 90, down to 16 */
  g_assert_cmpint (box.y, ==, 208);             /* 300 - 90 = 210, down to 16 */
  g_assert_cmpint (box.x + box.width, ==, 672); /* 580 + 90 + 1 = 671, up to 16 */
  g_assert_cmpint (box.y + box.height, ==, 464);
  box = crease_face_box (sets, 1, &far, 2000, 1000);
  g_assert_cmpint (box.x + box.width, ==, 1600);   /* the region, with a margin */
  box = crease_face_box (sets, 1, NULL, 600, 400);
  g_assert_cmpint (box.x + box.width, ==, 600);
  g_assert_cmpint (box.y + box.height, ==, 400);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/facebox/rule", test_box_rule);
  g_test_add_func ("/facebox/pasted-outside", test_pasted_outside);
  g_test_add_func ("/facebox/matches-whole-frame", test_matches_whole_frame);
  g_test_add_func ("/facebox/translated-frames", test_translated_frames);
  g_test_add_func ("/facebox/face-at-edge", test_face_at_edge);
  g_test_add_func ("/facebox/aligned-region-box", test_aligned_region_box);
  g_test_add_func ("/facebox/tiny-face", test_tiny_face);
  return g_test_run ();
}
