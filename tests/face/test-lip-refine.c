/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of crease-lip-refine: a closed mouth drawn open goes back onto its line, an outer
 * lip drawn round a beard back onto the lip's edge; lips detected right are left bit for bit. */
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

/* Open smiles (teeth, a dark inside), closed ones detected closed and every neutral of
 * tests/data, stubble and beard (092, 119) included: not a bit moves, inner lip or outer. */
static void
test_left_alone (void)
{
  const char *ids[] = { "002", "030", "092", "119", "136" }, *kinds[] = { "neutral", "smiling" };

  for (guint k = 0; k < G_N_ELEMENTS (ids) * 2; k++)
    {
      const char *kind = kinds[k % 2], *id = ids[k / 2];
      g_autofree char *pts = g_strdup_printf ("%s/%s.pts", kind, id);
      g_autoptr (CreaseImage) photo = load_photo (kind, id);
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

/* y at column @x of the polyline through the outer lip's landmarks @idx (left to right). */
static double
outer_at (const CreaseLandmarks *l, const int *idx, double x)
{
  for (int k = 0; k + 1 < 7; k++)
    {
      CreasePoint a = l->points[idx[k]], b = l->points[idx[k + 1]];

      if (x >= a.x && x <= b.x && b.x > a.x)
        return a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
    }
  return NAN;
}

static const int outer_upper[] = { 48, 49, 50, 51, 52, 53, 54 };
static const int outer_lower[] = { 48, 59, 58, 57, 56, 55, 54 };

/* A clean face (002's neutral, whose outer lip dlib found) given a beard under the lower
 * lip (@way 1) or a moustache over the upper one (@way -1): grey hair at 0.6 of the skin's
 * luma, from the lip's edge to @depth IOD off it. */
static void
grow_hair (CreaseImage *photo, const CreaseLandmarks *l, int way, double depth)
{
  double iod = crease_landmarks_iod (l);
  float *r = crease_image_plane (photo, 0), *g = crease_image_plane (photo, 1);
  float *b = crease_image_plane (photo, 2);

  for (int x = (int) ceil (l->points[48].x); x <= (int) floor (l->points[54].x); x++)
    {
      double edge = outer_at (l, way > 0 ? outer_lower : outer_upper, x);

      for (int d = 2; d < depth * iod; d++)
        {
          gsize at = (gsize) floor (edge + way * d) * photo->width + x;
          float grey = 0.6f * (0.299f * r[at] + 0.587f * g[at] + 0.114f * b[at]);

          r[at] = g[at] = b[at] = grey;
        }
    }
}

/* The outer lip drawn round a beard (lower) or a moustache (upper) comes back to the
 * lip's edge; nothing else moves; on the same hairy photo, the lip as dlib found it is
 * left alone, bit for bit. */
static void
test_outer_off_hair (gconstpointer data)
{
  int way = GPOINTER_TO_INT (data), first = way > 0 ? 55 : 49;
  g_autoptr (CreaseImage) photo = load_photo ("neutral", "002");
  g_autoptr (CreaseLandmarks) detected = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) l = crease_landmarks_copy (detected);
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  double iod = crease_landmarks_iod (detected), nx, ny;
  const CreaseRepair *r;

  grow_hair (photo, detected, way, 0.10);
  g_assert_false (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_NEUTRAL, repairs));
  g_assert_true (crease_landmarks_equal (l, detected));
  lip_normal (detected, &nx, &ny);
  for (int i = first; i < first + 5; i++)
    {
      l->points[i].x += way * 0.08 * iod * nx;
      l->points[i].y += way * 0.08 * iod * ny;
    }
  g_assert_true (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_NEUTRAL, repairs));
  for (int i = 0; i < l->n; i++)
    {
      double d = hypot (l->points[i].x - detected->points[i].x,
                        l->points[i].y - detected->points[i].y);

      if (i >= first && i < first + 5)
        {
          g_test_message ("outer %d: %.4f IOD from the lip's edge", i, d / iod);
          g_assert_cmpfloat (d, <, 0.02 * iod);
        }
      else
        g_assert_cmpfloat (d, ==, 0);
    }
  g_assert_cmpuint (repairs->len, ==, 1);
  r = &g_array_index (repairs, CreaseRepair, 0);
  g_assert_cmpint (r->image, ==, CREASE_REPAIR_SOURCE_NEUTRAL);
  g_assert_cmpint (r->part, ==, CREASE_PART_MOUTH);
  g_assert_cmpint (r->n_landmarks, ==, 5);
  g_assert_cmpfloat (r->moved_iod, >, 0.06);
  /* On the edge now: a second pass leaves it. */
  crease_landmarks_free (detected);
  detected = crease_landmarks_copy (l);
  g_assert_false (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_NEUTRAL, NULL));
  g_assert_true (crease_landmarks_equal (l, detected));
}

/* Only onto hair: an outer lip pushed as far onto clean skin, or into the lip, stays
 * (neither is told from a lip by its colour on these photos: doc/algorithm.md §1). */
static void
test_outer_clean_skin_stays (void)
{
  g_autoptr (CreaseImage) photo = load_photo ("neutral", "002");
  g_autoptr (CreaseLandmarks) detected = load_face ("neutral/002.pts");
  double iod = crease_landmarks_iod (detected);

  for (int way = -1; way <= 1; way += 2)
    {
      g_autoptr (CreaseLandmarks) l = crease_landmarks_copy (detected);
      g_autoptr (CreaseLandmarks) pushed = NULL;

      for (int i = 55; i < 60; i++)
        l->points[i].y += way * 0.04 * iod;
      pushed = crease_landmarks_copy (l);
      g_assert_false (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_NEUTRAL, NULL));
      g_assert_true (crease_landmarks_equal (l, pushed));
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

/* The upper lip's mean thickness at 50-52 across the axis, from the inner lip's polyline
 * 60-64 at their columns, times IOD (the same measure as crease_lips_hold_upper's, here
 * for a face not turned: t is y). */
static double
upper_thickness (const CreaseLandmarks *l)
{
  static const int inner[] = { 60, 61, 62, 63, 64 };
  double sum = 0;

  for (int i = 50; i <= 52; i++)
    for (int k = 0; k < 4; k++)
      {
        CreasePoint a = l->points[inner[k]], b = l->points[inner[k + 1]];

        if (l->points[i].x >= a.x && l->points[i].x <= b.x && b.x > a.x)
          {
            sum += a.y + (b.y - a.y) * (l->points[i].x - a.x) / (b.x - a.x) - l->points[i].y;
            break;
          }
      }
  return sum / 3 / crease_landmarks_iod (l);
}

/* The refined landmarks of one photo of tests/data, as the pipeline has them before the
 * hold. */
static CreaseLandmarks *
refined (const char *kind, const char *id)
{
  g_autofree char *pts = g_strdup_printf ("%s/%s.pts", kind, id);
  g_autoptr (CreaseImage) photo = load_photo (kind, id);
  CreaseLandmarks *l = load_face (pts);

  crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_EXPRESSION, NULL);
  g_assert_true (crease_landmarks_repair (l, photo->width, photo->height,
                                          CREASE_REPAIR_SOURCE_EXPRESSION, NULL, NULL));
  return l;
}

/* Every smile of tests/data (092's beard and 119's stubble among them) keeps its upper
 * lip bit for bit against its own neutral. */
static void
test_upper_left_alone (void)
{
  const char *ids[] = { "002", "030", "092", "119", "136" };

  for (guint k = 0; k < G_N_ELEMENTS (ids); k++)
    {
      g_autoptr (CreaseLandmarks) sn = refined ("neutral", ids[k]);
      g_autoptr (CreaseLandmarks) se = refined ("smiling", ids[k]);
      g_autoptr (CreaseLandmarks) l = crease_landmarks_copy (se);
      g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));

      g_test_message ("%s: upper lip %.3f IOD in the neutral, %.3f in the smile", ids[k],
                      upper_thickness (sn), upper_thickness (se));
      g_assert_false (crease_lips_hold_upper (sn, l, CREASE_REPAIR_SOURCE_EXPRESSION, repairs));
      g_assert_cmpuint (repairs->len, ==, 0);
      g_assert_true (crease_landmarks_equal (l, se));
    }
}

/* 136's smile with its outer upper lip 49-53 drawn 0.07 IOD too high (as dlib drew London
 * 140's on the skin under his moustache): the points go back down across the axis to the
 * neutral's thickness, within 0.02 IOD of where dlib put them; nothing else moves; a
 * second pass leaves them. */
static void
test_upper_held (void)
{
  g_autoptr (CreaseLandmarks) sn = refined ("neutral", "136");
  g_autoptr (CreaseLandmarks) se = refined ("smiling", "136");
  g_autoptr (CreaseLandmarks) l = crease_landmarks_copy (se);
  g_autoptr (CreaseLandmarks) once = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  double iod = crease_landmarks_iod (se), nx, ny, dx, dy;
  const CreaseRepair *r;

  lip_normal (se, &nx, &ny);
  for (int i = 49; i <= 53; i++)
    {
      l->points[i].x -= 0.07 * iod * nx;
      l->points[i].y -= 0.07 * iod * ny;
    }
  g_test_message ("upper lip: neutral %.3f, smile %.3f, pushed %.3f IOD", upper_thickness (sn),
                  upper_thickness (se), upper_thickness (l));
  g_assert_true (crease_lips_hold_upper (sn, l, CREASE_REPAIR_SOURCE_EXPRESSION, repairs));
  g_test_message ("held: %.4f IOD", upper_thickness (l));
  g_assert_cmpfloat (fabs (upper_thickness (l) - upper_thickness (sn)), <, 0.002);
  for (int i = 0; i < l->n; i++)
    {
      dx = l->points[i].x - se->points[i].x;
      dy = l->points[i].y - se->points[i].y;
      if (i >= 49 && i <= 53)
        {
          g_assert_cmpfloat (hypot (dx, dy), <, 0.02 * iod);
          g_assert_cmpfloat (fabs (dx * ny - dy * nx), <, 1e-6 * iod);   /* across only */
        }
      else
        g_assert_true (dx == 0 && dy == 0);
    }
  g_assert_cmpuint (repairs->len, ==, 1);
  r = &g_array_index (repairs, CreaseRepair, 0);
  g_assert_cmpint (r->part, ==, CREASE_PART_MOUTH);
  g_assert_cmpint (r->n_landmarks, ==, 5);
  g_assert_cmpfloat (r->moved_iod, >, 0.05);
  once = crease_landmarks_copy (l);
  g_assert_false (crease_lips_hold_upper (sn, l, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  g_assert_true (crease_landmarks_equal (l, once));
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/lip-refine/closed-pushed-back", test_closed_pushed_back);
  g_test_add_func ("/lip-refine/compact-same", test_compact_same);
  g_test_add_func ("/lip-refine/open-left-alone", test_left_alone);
  g_test_add_data_func ("/lip-refine/outer-off-beard", GINT_TO_POINTER (1), test_outer_off_hair);
  g_test_add_data_func ("/lip-refine/outer-off-moustache", GINT_TO_POINTER (-1),
                        test_outer_off_hair);
  g_test_add_func ("/lip-refine/outer-clean-skin-stays", test_outer_clean_skin_stays);
  g_test_add_func ("/lip-refine/unusable", test_unusable);
  g_test_add_func ("/lip-refine/upper-left-alone", test_upper_left_alone);
  g_test_add_func ("/lip-refine/upper-held", test_upper_held);
  return g_test_run ();
}
