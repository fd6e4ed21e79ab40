/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The lip line through the whole geometry (doc/algorithm.md §1, §9): a closed mouth whose
 * inner lip a detector lost under a moustache gives no W-shaped lip on a clean target. */
#include "config.h"

#include <math.h>

#include "crease-pipeline.h"
#include "test-util.h"

/* The warp of @source onto @target, with the source's lower inner lip moved up by
 * @pulled IOD at 65, 66, 67 in both source photos (0 leaves them as given). */
static CreaseResult *
warp (const char *source, const char *target, const double *pulled)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (GError) error = NULL;
  CreaseInputs in;
  CreaseResult *r;

  test_load_pair (source, target, FALSE, &in);
  for (int i = 0; i < 2; i++)
    {
      double iod = crease_landmarks_iod (in.landmarks[i]);

      for (int k = 0; k < 3; k++)
        in.landmarks[i]->points[65 + k].y -= pulled[k] * iod;
    }
  r = crease_pipeline_run (p, &in, CREASE_METHOD_WARP, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  crease_inputs_clear (&in);
  return r;
}

/* As given, 092's lips turn at most 14 degrees more in the result than 002's own. With
 * the lower inner lip found 0.10-0.16 IOD up (a repair of 0.05-0.08 IOD by midlines), the
 * midlines bent the lips into a W, 28 degrees at the right corner; drawn again from the
 * outer lip, the line is within 5 degrees of the one the landmarks give. */
static void
test_lost_lip (void)
{
  const double none[3] = { 0, 0, 0 }, lost[3] = { 0.10, 0.16, 0.10 };
  g_autoptr (CreaseResult) given = warp ("092", "002", none);
  g_autoptr (CreaseResult) found = warp ("092", "002", lost);
  double largest = 0;

  for (guint i = 0; i < found->repairs->len; i++)
    largest = MAX (largest, g_array_index (found->repairs, CreaseRepair, i).moved_iod);
  g_test_message ("092 -> 002 lip kink: as given %.1f deg (near %d), lower inner lip lost "
                  "%.1f deg (near %d), largest repair %.3f IOD", given->lip_line.kink_deg,
                  given->lip_line.kink_near, found->lip_line.kink_deg,
                  found->lip_line.kink_near, largest);
  g_assert_cmpfloat (largest, >, 0.08);
  g_assert_cmpint (found->mesh_inverted, ==, 0);
  g_assert_cmpfloat (given->lip_line.kink_deg, <, 20);
  g_assert_cmpfloat (found->lip_line.kink_deg, <, given->lip_line.kink_deg + 5);
}

/* 002's open smile onto 092 and 119 (the Cupid's bow of one mouth on another's lips):
 * the piecewise affine warp drew the target's upper lip with a corner where it crossed
 * a triangle edge at the bow, 87 and 66 degrees sharper than the target's own (a tent
 * of skin over the lip's middle). With the outer lips' edges drawn along vertices of
 * the mesh (doc/algorithm.md §3) they turn at most 9 degrees more than the target's,
 * the worst of it now on the inner lip, and nothing folds. With the inner lip's ring
 * kept as mesh edges (§3), no triangle spans 092's closed mouth: such needles went down
 * to 0.47 degrees as the smile opened it, and now every angle is over 1 degree. */
static void
test_outer_lip (void)
{
  const double none[3] = { 0, 0, 0 };
  const char *targets[] = { "092", "119" };

  for (guint i = 0; i < G_N_ELEMENTS (targets); i++)
    {
      g_autoptr (CreaseResult) r = warp ("002", targets[i], none);

      g_test_message ("002 -> %s lip kink %.1f deg (near %d), smallest angle %.2f deg",
                      targets[i], r->lip_line.kink_deg, r->lip_line.kink_near,
                      r->mesh_min_angle_deg);
      g_assert_cmpint (r->mesh_inverted, ==, 0);
      g_assert_cmpfloat (r->lip_line.kink_deg, <, 15);
      g_assert_cmpfloat (r->mesh_min_angle_deg, >, 1);
    }
}

/* 030's open smile onto 002 and 136, and 002's onto 136 (closed mouths): the result
 * fills the opened mouth from the source. Filled inside te's inner-lip polygon, the
 * opening's edge had corners at the landmarks, 10-15 degrees sharper than the target's
 * own lips (near 67, the lower lip's middle). Filled inside the curve through them
 * (doc/algorithm.md §10), and measured on that curve (§9), it turns at most 8 degrees
 * more, and the fill reaches past the straight runs between the landmarks. */
static void
test_inner_lip (void)
{
  const double none[3] = { 0, 0, 0 };
  const char *pairs[][2] = { { "030", "002" }, { "030", "136" }, { "002", "136" } };

  for (guint i = 0; i < G_N_ELEMENTS (pairs); i++)
    {
      g_autoptr (CreaseResult) r = warp (pairs[i][0], pairs[i][1], none);
      const CreaseLabels *mask = r->mouth_mask;
      const CreaseLandmarks *te = r->landmarks_te;
      gsize outside = 0;

      g_assert_nonnull (mask);
      g_assert_cmpint (mask->width, ==, r->width);
      /* The mask is on the te grid, the landmarks in F_tn's frame. */
      for (int y = 0; y < mask->height; y++)
        for (int x = 0; x < mask->width; x++)
          outside += mask->data[(gsize) y * mask->width + x]
                     && !crease_point_in_polygon (te->points + 60, 8, x + r->frame_x,
                                                  y + r->frame_y);
      g_test_message ("%s -> %s lip kink %.1f deg (near %d), %" G_GSIZE_FORMAT " px filled "
                      "outside the inner landmarks' polygon", pairs[i][0], pairs[i][1],
                      r->lip_line.kink_deg, r->lip_line.kink_near, outside);
      g_assert_cmpint (r->mesh_inverted, ==, 0);
      g_assert_cmpfloat (r->lip_line.kink_deg, <, 8);
      g_assert_cmpuint (outside, >, 50);
    }
}

/* 136's closed smile onto 002's and 030's closed mouths: the result does not fill the
 * mouth, so the line between its lips is the target's own, warped. Between the inner
 * landmarks it ran along the straight edges of the ring, and the target's curved line
 * came out with corners at them (the measure carries that curve through the mesh, §9):
 * 13.5 and 7.3 degrees sharper than the target's own. With the ring drawn along
 * vertices on the curve (doc/algorithm.md §3) it turns at most 4 degrees more. */
static void
test_closed_lip (void)
{
  const double none[3] = { 0, 0, 0 };
  const char *targets[] = { "002", "030" };

  for (guint i = 0; i < G_N_ELEMENTS (targets); i++)
    {
      g_autoptr (CreaseResult) r = warp ("136", targets[i], none);
      gsize filled = 0;

      for (gsize k = 0; r->mouth_mask && k < (gsize) r->mouth_mask->width
                                               * r->mouth_mask->height; k++)
        filled += r->mouth_mask->data[k] != 0;
      g_test_message ("136 -> %s lip kink %.1f deg (near %d), %" G_GSIZE_FORMAT " px "
                      "filled, smallest angle %.2f deg", targets[i], r->lip_line.kink_deg,
                      r->lip_line.kink_near, filled, r->mesh_min_angle_deg);
      g_assert_cmpuint (filled, ==, 0);
      g_assert_cmpint (r->mesh_inverted, ==, 0);
      g_assert_cmpfloat (r->lip_line.kink_deg, <, 4);
    }
}

/* The mean thickness of @l's upper lip at 50-52 across the axis 60 -> 64 (to the inner
 * lip's points 61-63), times @iod. */
static double
upper_lip (const CreaseLandmarks *l, double iod)
{
  double dx = l->points[64].x - l->points[60].x, dy = l->points[64].y - l->points[60].y;
  double len = hypot (dx, dy), sum = 0;

  for (int k = 0; k < 3; k++)
    sum += ((l->points[61 + k].x - l->points[50 + k].x) * -dy
            + (l->points[61 + k].y - l->points[50 + k].y) * dx) / len;
  return sum / 3 / iod;
}

/* 136's smile onto 002 with the smile's outer upper lip 49-53 drawn 0.07 IOD too high
 * (as dlib drew London 140's, on the skin under his moustache): the warp gave 002 an upper
 * lip 0.07 IOD thicker than with 136's own landmarks. Held to 136's neutral thickness
 * (doc/algorithm.md §1), the result's upper lip is within 0.015 IOD of the one the
 * landmarks as given make, and the report names the repair. */
static void
test_upper_held (void)
{
  const double none[3] = { 0, 0, 0 };
  g_autoptr (CreaseResult) given = warp ("136", "002", none);
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (CreaseResult) r = NULL;
  g_autoptr (GError) error = NULL;
  CreaseInputs in;
  CreaseLandmarks *se;
  double iod, dx, dy, len, tn_iod;
  gboolean named = FALSE;

  test_load_pair ("136", "002", FALSE, &in);
  se = in.landmarks[CREASE_ROLE_SE];
  iod = crease_landmarks_iod (se);
  dx = se->points[64].x - se->points[60].x;
  dy = se->points[64].y - se->points[60].y;
  len = hypot (dx, dy);
  for (int i = 49; i <= 53; i++)
    {
      se->points[i].x -= 0.07 * iod * -dy / len;
      se->points[i].y -= 0.07 * iod * dx / len;
    }
  tn_iod = crease_landmarks_iod (in.landmarks[CREASE_ROLE_TN]);
  r = crease_pipeline_run (p, &in, CREASE_METHOD_WARP, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  crease_inputs_clear (&in);
  for (guint i = 0; i < r->repairs->len; i++)
    {
      const CreaseRepair *rep = &g_array_index (r->repairs, CreaseRepair, i);

      named |= rep->image == CREASE_REPAIR_SOURCE_EXPRESSION && rep->part == CREASE_PART_MOUTH
               && rep->n_landmarks == 5 && rep->landmarks[0] == 49;
    }
  g_test_message ("136 -> 002 upper lip: %.3f IOD as given, %.3f with 49-53 drawn high",
                  upper_lip (given->landmarks_te, tn_iod), upper_lip (r->landmarks_te, tn_iod));
  g_assert_true (named);
  g_assert_cmpint (r->mesh_inverted, ==, 0);
  g_assert_cmpfloat (fabs (upper_lip (r->landmarks_te, tn_iod)
                           - upper_lip (given->landmarks_te, tn_iod)), <, 0.015);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/lips/lost-lip", test_lost_lip);
  g_test_add_func ("/lips/outer-lip", test_outer_lip);
  g_test_add_func ("/lips/inner-lip", test_inner_lip);
  g_test_add_func ("/lips/closed-lip", test_closed_lip);
  g_test_add_func ("/lips/upper-held", test_upper_held);
  return g_test_run ();
}
