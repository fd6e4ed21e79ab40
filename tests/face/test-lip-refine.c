/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of crease-lip-refine: a closed mouth drawn open goes back onto its line, open
 * mouths are left bit for bit. */
#include "config.h"

#include <math.h>

#include "crease-lip-refine.h"
#include "test-util.h"

static const int upper[] = { 61, 62, 63 }, lower[] = { 67, 66, 65 };

/* The unit normal of the inner lip's axis 60 -> 64, down the face. */
static void
lip_normal (const CreaseLandmarks *l, double *nx, double *ny)
{
  double dx = l->points[64].x - l->points[60].x, dy = l->points[64].y - l->points[60].y;
  double len = hypot (dx, dy);

  *nx = -dy / len;
  *ny = dx / len;
}

/* The largest distance across the axis between an inner pair, times IOD. */
static double
largest_gap (const CreaseLandmarks *l)
{
  double nx, ny, most = -G_MAXDOUBLE;

  lip_normal (l, &nx, &ny);
  for (int k = 0; k < 3; k++)
    most = MAX (most, ((l->points[lower[k]].x - l->points[upper[k]].x) * nx
                       + (l->points[lower[k]].y - l->points[upper[k]].y) * ny));
  return most / crease_landmarks_iod (l);
}

/* 136's smile is closed and detected closed; pushed 0.09 IOD off the line each way it
 * is a closed mouth drawn open, as dlib drew London 140's. */
static void
test_closed_pushed_back (void)
{
  g_autoptr (CreaseImage) photo = load_photo ("smiling", "136");
  g_autoptr (CreaseLandmarks) detected = load_face ("smiling/136.pts");
  g_autoptr (CreaseLandmarks) l = crease_landmarks_copy (detected);
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  double iod = crease_landmarks_iod (detected), nx, ny;
  const CreaseRepair *r;

  g_assert_cmpfloat (largest_gap (detected), <, 0.02);
  lip_normal (detected, &nx, &ny);
  for (int k = 0; k < 3; k++)
    {
      l->points[upper[k]].x -= 0.09 * iod * nx;
      l->points[upper[k]].y -= 0.09 * iod * ny;
      l->points[lower[k]].x += 0.09 * iod * nx;
      l->points[lower[k]].y += 0.09 * iod * ny;
    }
  g_assert_cmpfloat (largest_gap (l), >, 0.18);
  g_assert_true (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_EXPRESSION, repairs));
  g_test_message ("gap after: %.4f IOD", largest_gap (l));
  g_assert_cmpfloat (largest_gap (l), <, 0.02);
  /* On the photo's line: each pair's middle near the detected (closed) pair's middle,
   * which dlib put 4-7 px (up to 0.034 IOD) under the dark line seen in the photo; the
   * pushed points were 0.09 IOD off it. */
  for (int k = 0; k < 3; k++)
    {
      double mx = (l->points[upper[k]].x + l->points[lower[k]].x) / 2;
      double my = (l->points[upper[k]].y + l->points[lower[k]].y) / 2;
      double dx = (detected->points[upper[k]].x + detected->points[lower[k]].x) / 2;
      double dy = (detected->points[upper[k]].y + detected->points[lower[k]].y) / 2;

      g_test_message ("pair %d: %.2f px from the detected line", k, hypot (mx - dx, my - dy));
      g_assert_cmpfloat (hypot (mx - dx, my - dy), <, 0.04 * iod);
    }
  for (int i = 0; i < l->n; i++)
    if (i != 61 && i != 62 && i != 63 && i != 65 && i != 66 && i != 67)
      {
        g_assert_true (l->points[i].x == detected->points[i].x);
        g_assert_true (l->points[i].y == detected->points[i].y);
      }
  g_assert_cmpuint (repairs->len, ==, 1);
  r = &g_array_index (repairs, CreaseRepair, 0);
  g_assert_cmpint (r->image, ==, CREASE_REPAIR_SOURCE_EXPRESSION);
  g_assert_cmpint (r->part, ==, CREASE_PART_LIP);
  g_assert_cmpint (r->n_landmarks, ==, 6);
  g_assert_cmpfloat (r->moved_iod, >, 0.05);
  /* A refined set is closed: a second pass leaves it alone. */
  crease_landmarks_free (detected);
  detected = crease_landmarks_copy (l);
  g_assert_false (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  g_assert_true (crease_landmarks_equal (l, detected));
}

/* The same on the compact photo the pipeline usually holds. */
static void
test_compact_same (void)
{
  g_autofree char *path = test_face_path ("smiling", "136", ".jpg");
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseImage) photo = load_photo ("smiling", "136");
  g_autoptr (CreaseImage) compact = crease_image_load_compact (path, &error);
  g_autoptr (CreaseLandmarks) a = load_face ("smiling/136.pts");
  g_autoptr (CreaseLandmarks) b = NULL;
  double iod = crease_landmarks_iod (a);

  g_assert_no_error (error);
  for (int k = 0; k < 3; k++)
    {
      a->points[upper[k]].y -= 0.09 * iod;
      a->points[lower[k]].y += 0.09 * iod;
    }
  b = crease_landmarks_copy (a);
  g_assert_true (crease_lips_refine (a, photo, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  g_assert_true (crease_lips_refine (b, compact, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  g_assert_true (crease_landmarks_equal (a, b));
}

/* Open smiles (teeth, a dark inside) and a closed one detected closed: not a bit moves. */
static void
test_left_alone (void)
{
  const char *ids[] = { "002", "030", "119", "136" };

  for (guint k = 0; k < G_N_ELEMENTS (ids); k++)
    {
      g_autofree char *pts = g_strdup_printf ("smiling/%s.pts", ids[k]);
      g_autoptr (CreaseImage) photo = load_photo ("smiling", ids[k]);
      g_autoptr (CreaseLandmarks) detected = load_face (pts);
      g_autoptr (CreaseLandmarks) l = crease_landmarks_copy (detected);
      g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
      g_autoptr (GBytes) a = NULL, b = NULL;

      g_assert_false (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_EXPRESSION, repairs));
      g_assert_cmpuint (repairs->len, ==, 0);
      a = crease_landmarks_to_bytes (detected);
      b = crease_landmarks_to_bytes (l);
      g_assert_true (g_bytes_equal (a, b));
      g_assert_true (crease_landmarks_equal (l, detected));
    }
}

/* Landmarks the repairs would refuse are not touched (nor read outside the photo). */
static void
test_unusable (void)
{
  g_autoptr (CreaseImage) photo = load_photo ("smiling", "136");
  g_autoptr (CreaseLandmarks) l = load_face ("smiling/136.pts");
  g_autoptr (CreaseLandmarks) shifted = crease_landmarks_copy (l);
  g_autoptr (CreaseLandmarks) wide = NULL;

  for (int i = 0; i < shifted->n; i++)
    shifted->points[i].x += 10 * photo->width;
  g_assert_false (crease_lips_refine (shifted, photo, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  /* A "mouth" from edge to edge of the photo (136: 6.5 IOD wide), its inner lip pushed
   * open: not read. */
  wide = crease_landmarks_copy (l);
  g_assert_cmpfloat (photo->width, >, 4 * crease_landmarks_iod (l));
  wide->points[48].x = 0;
  wide->points[54].x = photo->width - 1;
  wide->points[62].y -= 20;
  wide->points[66].y += 20;
  g_assert_false (crease_lips_refine (wide, photo, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  l->points[62].y = NAN;
  g_assert_false (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  g_assert_true (isnan (l->points[62].y));
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/lip-refine/closed-pushed-back", test_closed_pushed_back);
  g_test_add_func ("/lip-refine/compact-same", test_compact_same);
  g_test_add_func ("/lip-refine/open-left-alone", test_left_alone);
  g_test_add_func ("/lip-refine/unusable", test_unusable);
  return g_test_run ();
}
