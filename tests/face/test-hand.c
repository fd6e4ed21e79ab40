/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Points placed by hand (doc/algorithm.md §1): each repair that would move one leaves it
 * where the user put it and does not list it; what cannot stay is refused, naming it. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-lip-refine.h"
#include "crease-repair.h"
#include "repair-util.h"
#include "test-util.h"

/* Whether a repair of @image (any, when negative) lists @landmark. */
static gboolean
listed_in (const GArray *repairs, int image, int landmark)
{
  for (guint i = 0; i < repairs->len; i++)
    {
      const CreaseRepair *r = &g_array_index (repairs, CreaseRepair, i);

      if (image >= 0 && (int) r->image != image)
        continue;
      for (int k = 0; k < r->n_landmarks; k++)
        if (r->landmarks[k] == landmark)
          return TRUE;
    }
  return FALSE;
}

static gboolean
listed (const GArray *repairs, int landmark)
{
  return listed_in (repairs, -1, landmark);
}

static gboolean
same_point (const CreaseLandmarks *a, const CreaseLandmarks *b, int i)
{
  return a->points[i].x == b->points[i].x && a->points[i].y == b->points[i].y;
}

/* The unit normal of the inner lip's axis 60 -> 64, down the face. */
static void
lip_normal (const CreaseLandmarks *l, double *nx, double *ny)
{
  double dx = l->points[64].x - l->points[60].x, dy = l->points[64].y - l->points[60].y;
  double len = hypot (dx, dy);

  *nx = -dy / len;
  *ny = dx / len;
}

static void
push (CreaseLandmarks *l, int i, double across)
{
  double nx, ny;

  lip_normal (l, &nx, &ny);
  l->points[i].x += across * nx;
  l->points[i].y += across * ny;
}

/* The mask: copied, compared, cleared when the last mark goes. */
static void
test_mask (void)
{
  g_autoptr (CreaseLandmarks) a = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) b = crease_landmarks_copy (a);
  g_autoptr (CreaseLandmarks) c = NULL;

  g_assert_null (a->hand);
  crease_landmarks_set_hand (a, 57, TRUE);
  g_assert_false (crease_landmarks_equal (a, b));
  c = crease_landmarks_copy (a);
  g_assert_true (crease_landmarks_equal (a, c));
  g_assert_true (crease_landmarks_is_hand (c, 57) && !crease_landmarks_is_hand (c, 56));
  crease_landmarks_set_hand (a, 57, FALSE);
  g_assert_null (a->hand);
  g_assert_true (crease_landmarks_equal (a, b));
}

/* 136's closed smile drawn open (each inner pair 0.09 IOD off the line each way), 62
 * placed there by hand: its pair stays, the two others go onto the line between the lips. */
static void
test_refine_closed (void)
{
  g_autoptr (CreaseImage) photo = load_photo ("smiling", "136");
  g_autoptr (CreaseLandmarks) l = load_face ("smiling/136.pts");
  g_autoptr (CreaseLandmarks) drawn = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  double iod = crease_landmarks_iod (l);

  for (int k = 0; k < 3; k++)
    {
      push (l, 61 + k, -0.09 * iod);
      push (l, 67 - k, 0.09 * iod);
    }
  crease_landmarks_set_hand (l, 62, TRUE);
  drawn = crease_landmarks_copy (l);
  g_assert_true (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_EXPRESSION, repairs));
  g_assert_true (same_point (l, drawn, 62));
  g_assert_false (listed (repairs, 62));
  g_assert_true (listed (repairs, 61) && listed (repairs, 63));
}

/* A hairy 002 (beard under the lower lip) with its outer lower lip drawn 0.08 IOD onto
 * the beard, 57 placed there by hand: the four others come back, 57 stays. */
static void
test_refine_outer (void)
{
  g_autoptr (CreaseImage) photo = load_photo ("neutral", "002");
  g_autoptr (CreaseLandmarks) l = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) drawn = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  float *r = crease_image_plane (photo, 0), *g = crease_image_plane (photo, 1);
  float *b = crease_image_plane (photo, 2);
  double iod = crease_landmarks_iod (l);

  /* Grey hair at 0.6 of the skin's luma, 2 px to 0.10 IOD below the lower lip. */
  for (int x = (int) ceil (l->points[48].x); x <= (int) floor (l->points[54].x); x++)
    {
      static const int lower[] = { 54, 55, 56, 57, 58, 59, 48 };
      double edge = 0;

      for (int k = 0; k + 1 < 7; k++)
        {
          CreasePoint p = l->points[lower[k]], q = l->points[lower[k + 1]];

          if (x <= p.x && x >= q.x && p.x > q.x)
            edge = q.y + (p.y - q.y) * (x - q.x) / (p.x - q.x);
        }
      for (int d = 2; d < 0.10 * iod; d++)
        {
          gsize at = (gsize) floor (edge + d) * photo->width + x;
          float grey = 0.6f * (0.299f * r[at] + 0.587f * g[at] + 0.114f * b[at]);

          r[at] = g[at] = b[at] = grey;
        }
    }
  for (int i = 55; i < 60; i++)
    push (l, i, 0.08 * iod);
  crease_landmarks_set_hand (l, 57, TRUE);
  drawn = crease_landmarks_copy (l);
  g_assert_true (crease_lips_refine (l, photo, CREASE_REPAIR_SOURCE_NEUTRAL, repairs));
  g_assert_true (same_point (l, drawn, 57));
  g_assert_false (listed (repairs, 57));
  g_assert_true (listed (repairs, 55) && listed (repairs, 59));
}

/* 136's smile with its upper lip drawn 0.07 IOD thicker (a pout), 51 placed by hand:
 * the hold leaves the whole upper lip as drawn. */
static void
test_hold_upper (void)
{
  g_autoptr (CreaseLandmarks) sn = load_face_repaired ("neutral/136.pts",
                                                       CREASE_REPAIR_SOURCE_NEUTRAL);
  g_autoptr (CreaseLandmarks) l = load_face_repaired ("smiling/136.pts",
                                                      CREASE_REPAIR_SOURCE_EXPRESSION);
  g_autoptr (CreaseLandmarks) drawn = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  double iod = crease_landmarks_iod (l);

  for (int i = 49; i <= 53; i++)
    push (l, i, -0.07 * iod);
  drawn = crease_landmarks_copy (l);
  /* Unmarked, the hold fires. */
  g_assert_true (crease_lips_hold_upper (sn, l, CREASE_REPAIR_SOURCE_EXPRESSION, NULL));
  memcpy (l->points, drawn->points, sizeof (CreasePoint) * l->n);
  crease_landmarks_set_hand (l, 51, TRUE);
  crease_landmarks_set_hand (drawn, 51, TRUE);
  g_assert_false (crease_lips_hold_upper (sn, l, CREASE_REPAIR_SOURCE_EXPRESSION, repairs));
  g_assert_true (crease_landmarks_equal (l, drawn));
  g_assert_cmpuint (repairs->len, ==, 0);
}

/* 002's neutral inner lip with 67 dragged 3 px above 61: marked, 67 stays and 61 goes
 * above it, the gap apart; both marked, the set is refused, naming them. */
static void
test_crossed (void)
{
  g_autoptr (CreaseImage) photo = load_photo ("neutral", "002");
  g_autoptr (CreaseLandmarks) l = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) drawn = NULL, fixed = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  g_autoptr (GError) error = NULL;
  double iod = crease_landmarks_iod (l), nx, ny, sep;

  l->points[67] = l->points[61];
  push (l, 67, -3);
  crease_landmarks_set_hand (l, 67, TRUE);
  drawn = crease_landmarks_copy (l);
  fixed = repaired (l, photo->width, photo->height, CREASE_REPAIR_SOURCE_NEUTRAL, repairs);
  g_assert_true (same_point (fixed, drawn, 67));
  g_assert_false (listed (repairs, 67));
  g_assert_true (listed (repairs, 61));
  lip_normal (fixed, &nx, &ny);
  sep = (fixed->points[67].x - fixed->points[61].x) * nx
        + (fixed->points[67].y - fixed->points[61].y) * ny;
  g_assert_cmpfloat (fabs (sep - CREASE_CLOSED_GAP * iod), <, 1e-6 * iod);
  crease_landmarks_set_hand (l, 61, TRUE);
  crease_landmarks_set_hand (drawn, 61, TRUE);
  g_assert_false (crease_landmarks_repair (l, photo->width, photo->height,
                                           CREASE_REPAIR_SOURCE_NEUTRAL, NULL, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_test_message ("%s", error->message);
  g_assert_nonnull (strstr (error->message, "61 and 67"));
  g_assert_nonnull (strstr (error->message, "by hand"));
  g_assert_true (crease_landmarks_equal (l, drawn));
}

/* 092's lost inner lip (its lower inner lip 0.10-0.16 IOD up in the upper lip), 66
 * placed there by hand: the lip is drawn again round it, 66 stays. */
static void
test_lost_lip (void)
{
  g_autoptr (CreaseLandmarks) l = load_face ("neutral/092.pts");
  g_autoptr (CreaseLandmarks) drawn = NULL, fixed = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  const double pulled[3] = { 0.10, 0.16, 0.10 };
  double iod = crease_landmarks_iod (l);

  for (int k = 0; k < 3; k++)
    push (l, 67 - k, -pulled[k] * iod);
  crease_landmarks_set_hand (l, 66, TRUE);
  drawn = crease_landmarks_copy (l);
  fixed = repaired (l, 4000, 4000, CREASE_REPAIR_SOURCE_NEUTRAL, repairs);
  g_assert_true (same_point (fixed, drawn, 66));
  g_assert_false (listed (repairs, 66));
  g_assert_true (listed (repairs, 67) && listed (repairs, 65) && listed (repairs, 62));
}

/* 32 dragged onto 31 by hand: 31 goes, 32 stays; both by hand, refused. */
static void
test_coincident (void)
{
  g_autoptr (CreaseLandmarks) l = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) drawn = NULL, fixed = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  g_autoptr (GError) error = NULL;

  l->points[32] = l->points[31];
  crease_landmarks_set_hand (l, 32, TRUE);
  drawn = crease_landmarks_copy (l);
  fixed = repaired (l, 4000, 4000, CREASE_REPAIR_TARGET_NEUTRAL, repairs);
  g_assert_true (same_point (fixed, drawn, 32));
  g_assert_false (same_point (fixed, drawn, 31));
  g_assert_false (listed (repairs, 32));
  g_assert_true (listed (repairs, 31));
  crease_landmarks_set_hand (l, 31, TRUE);
  g_assert_false (crease_landmarks_repair (l, 4000, 4000, CREASE_REPAIR_TARGET_NEUTRAL, NULL,
                                           &error));
  g_assert_nonnull (error);
  g_assert_nonnull (strstr (error->message, "31 and 32"));
}

/* A pair nearer than the coincidence limit, one by hand: the spread moves the other. */
static void
test_spread (void)
{
  g_autoptr (CreaseLandmarks) l = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) drawn = NULL;

  l->points[32] = l->points[31];
  l->points[32].x += 0.001 * crease_landmarks_iod (l);
  crease_landmarks_set_hand (l, 31, TRUE);
  drawn = crease_landmarks_copy (l);
  g_assert_true (crease_landmarks_spread (l));
  g_assert_true (same_point (l, drawn, 31));
  g_assert_false (same_point (l, drawn, 32));
}

/* A source's mouth corner 48 dragged 24 px past the inner lip's corner 60 (136 -> 002)
 * folds its mesh, which unfolding mends by moving 48 and its neighbours. Placed by
 * hand, 48 stays and the mesh is unfolded round it; with its neighbours placed by hand
 * too, the run is refused with a message naming them. */
static void
test_unfold (void)
{
  static const struct { int role, n_hand, hand[4]; gboolean refused; } cases[] = {
    { CREASE_ROLE_SN, 1, { 48 }, FALSE }, { CREASE_ROLE_SE, 1, { 48 }, FALSE },
    { CREASE_ROLE_SN, 4, { 48, 49, 59, 60 }, TRUE },
  };
  CreaseInputs base;

  test_load_pair ("136", "002", FALSE, &base);
  base.params.align_source = CREASE_ALIGN_OFF;
  for (guint k = 0; k < G_N_ELEMENTS (cases); k++)
    {
      g_autoptr (CreaseResult) loose = NULL, held = NULL;
      g_autoptr (CreasePipeline) p = crease_pipeline_new ();
      g_autoptr (GError) error = NULL;
      CreaseLandmarks *l;
      CreaseInputs in;
      CreasePoint q;
      double dx, dy, len;
      int role = cases[k].role;

      crease_inputs_copy (&base, &in);
      l = in.landmarks[role];
      q = l->points[60];
      dx = q.x - l->points[48].x;
      dy = q.y - l->points[48].y;
      len = hypot (dx, dy);
      l->points[48].x = q.x + dx / len * 24;
      l->points[48].y = q.y + dy / len * 24;
      loose = run_ok (&in);
      log_repairs (loose);
      for (int h = 0; h < cases[k].n_hand; h++)
        crease_landmarks_set_hand (l, cases[k].hand[h], TRUE);
      held = crease_pipeline_run (p, &in, CREASE_METHOD_WARP, 0, NULL, &error);
      g_assert_true ((held == NULL) == cases[k].refused);
      if (held == NULL)
        {
          g_test_message ("%s", error->message);
          g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FOLD);
          g_assert_nonnull (strstr (error->message, "landmarks 48, 49, 59, 60,"));
          g_assert_nonnull (strstr (error->message, "by hand"));
        }
      else
        {
          log_repairs (held);
          g_assert_cmpint (held->mesh_inverted, ==, 0);
          g_assert_cmpfloat (moved_most (held->landmarks_used[role], l), >, 0);
          for (int h = 0; h < cases[k].n_hand; h++)
            {
              g_assert_true (same_point (held->landmarks_used[role], l, cases[k].hand[h]));
              g_assert_false (listed_in (held->repairs, role, cases[k].hand[h]));
            }
        }
      crease_inputs_clear (&in);
    }
  crease_inputs_clear (&base);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/hand/mask", test_mask);
  g_test_add_func ("/hand/refine-closed", test_refine_closed);
  g_test_add_func ("/hand/refine-outer", test_refine_outer);
  g_test_add_func ("/hand/hold-upper", test_hold_upper);
  g_test_add_func ("/hand/crossed", test_crossed);
  g_test_add_func ("/hand/lost-lip", test_lost_lip);
  g_test_add_func ("/hand/coincident", test_coincident);
  g_test_add_func ("/hand/spread", test_spread);
  g_test_add_func ("/hand/unfold", test_unfold);
  return g_test_run ();
}
