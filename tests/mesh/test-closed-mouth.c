/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests that a result's closed mouth keeps its mesh whole (doc/algorithm.md §2 and §3): a
 * closed smile onto a closed target mouth, whose small change of gap would close the
 * target's line between the lips into slivers inside the mouth. */
#include "config.h"

#include <math.h>

#include "crease-mesh.h"
#include "crease-repair.h"
#include "crease-tent.h"
#include "crease-transfer.h"
#include "test-util.h"

#define SIDE TEST_FACE_SIDE

typedef CreaseLandmarks *(*TransferFunc) (const CreaseLandmarks *, const CreaseLandmarks *,
                                          const CreaseLandmarks *, GPtrArray *, GError **);

/* The distance between @upper and @lower across the axis 60 → 64 (positive: open). */
static double
inner_gap (const CreaseLandmarks *l, int upper, int lower)
{
  const CreasePoint *p = l->points;
  double ax = p[64].x - p[60].x, ay = p[64].y - p[60].y, len = hypot (ax, ay);

  return ((p[lower].x - p[upper].x) * -ay + (p[lower].y - p[upper].y) * ax) / len;
}

/* 136's smile keeps its lips closed, 0.016 IOD apart where its neutral's are 0.018 (dlib's
 * landmarks, repaired as the pipeline does): that small closing, added to the closed
 * mouths of 030 and 119 (held 0.01 IOD apart), put the result's inner lip pairs nearly on
 * each other, and the triangles inside the mouth between the inner lip's two chains of
 * vertices became needles: 0.78° and 0.76° on these pairs in the pipeline. Every form of
 * eq. 1 must leave the result's pairs at least the closed gap apart, and the result's
 * mesh without a triangle under 1°. */
static void
test_closed_onto_closed (void)
{
  static const char *const targets[] = { "neutral/030.pts", "neutral/119.pts" };
  static const TransferFunc transfers[] = {
    crease_transfer_motion, crease_transfer, crease_tent_transfer,
  };
  static const int pairs[][2] = { { 61, 67 }, { 62, 66 }, { 63, 65 } };
  g_autoptr (CreaseLandmarks) sn = load_face_repaired ("neutral/136.pts", CREASE_REPAIR_SOURCE_NEUTRAL);
  g_autoptr (CreaseLandmarks) se = load_face_repaired ("smiling/136.pts",
                                             CREASE_REPAIR_SOURCE_EXPRESSION);

  for (guint t = 0; t < G_N_ELEMENTS (targets); t++)
    {
      g_autoptr (CreaseLandmarks) tn = load_face_repaired (targets[t], CREASE_REPAIR_TARGET_NEUTRAL);
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseTopology) topo = crease_topology_build (tn, SIDE, SIDE, &error);
      double gap = CREASE_CLOSED_GAP * crease_landmarks_iod (tn);

      g_assert_no_error (error);
      for (guint f = 0; f < G_N_ELEMENTS (transfers); f++)
        {
          g_autoptr (CreaseLandmarks) te = transfers[f] (sn, se, tn, NULL, &error);
          g_autoptr (CreaseMesh) mesh = NULL;
          double least;
          int inverted;

          g_assert_no_error (error);
          for (guint k = 0; k < G_N_ELEMENTS (pairs); k++)
            {
              double d = inner_gap (te, pairs[k][0], pairs[k][1]);

              g_test_message ("136 onto %s, transfer %u: pair %d/%d %.3f px apart (gap %.3f)",
                              targets[t], f, pairs[k][0], pairs[k][1], d, gap);
              g_assert_cmpfloat (d, >=, gap * (1 - 1e-9));
            }
          mesh = crease_mesh_place (topo, te, CREASE_MESH_TARGET_GRID, "result", &error);
          g_assert_no_error (error);
          crease_mesh_quality (topo, mesh, &inverted, &least);
          g_test_message ("136 onto %s, transfer %u: smallest angle %.3f deg", targets[t], f,
                          least);
          g_assert_cmpint (inverted, ==, 0);
          g_assert_cmpfloat (least, >=, 1.0);
        }
    }
}

/* Where @i lies across the outer lip of @l at its place along the axis 48 -> 54, in px
 * from the outer upper lip (@up) and from the outer lower lip (@down); positive inside. */
static gboolean
across_outer_lip (const CreaseLandmarks *l, int i, double *up, double *down)
{
  const CreasePoint *p = l->points;
  double ax = p[54].x - p[48].x, ay = p[54].y - p[48].y, len = hypot (ax, ay);
  double ux = ax / len, uy = ay / len;
  double u = (p[i].x - p[48].x) * ux + (p[i].y - p[48].y) * uy;
  double v = (p[i].y - p[48].y) * ux - (p[i].x - p[48].x) * uy;
  gboolean found[2] = { FALSE, FALSE };

  for (int side = 0; side < 2; side++)
    {
      const int *chain = side == 0 ? crease_ibug_outer_upper_lip : crease_ibug_outer_lower_lip;

      for (int k = 0; k + 1 < 7 && !found[side]; k++)
        {
          CreasePoint a = p[chain[k]], b = p[chain[k + 1]];
          double ua = (a.x - p[48].x) * ux + (a.y - p[48].y) * uy;
          double ub = (b.x - p[48].x) * ux + (b.y - p[48].y) * uy;
          double va = (a.y - p[48].y) * ux - (a.x - p[48].x) * uy;
          double vb = (b.y - p[48].y) * ux - (b.x - p[48].x) * uy;
          double vs;

          if ((ua - u) * (ub - u) > 0 || ua == ub)
            continue;
          vs = va + (u - ua) / (ub - ua) * (vb - va);
          if (side == 0)
            *up = v - vs;
          else
            *down = vs - v;
          found[side] = TRUE;
        }
    }
  return found[0] && found[1];
}

/* A target with thin lips and a bent line between its closed lips, as the London set's
 * 140: 030's neutral, the middle of its inner lip (both lips, 0.7 / 1 / 0.7 of @bend)
 * moved across the axis 48 -> 54 (negative: up), then its outer lip drawn in to @keep of
 * its distance from the inner lip (the corners 48, 54 stay). Its mouth's box is then
 * flat while its inner lip's box, the bend of the line, is taller than most faces'. */
static CreaseLandmarks *
thin_lipped_target (double keep, double bend)
{
  CreaseLandmarks *tn = load_face_repaired ("neutral/030.pts", CREASE_REPAIR_TARGET_NEUTRAL);
  g_autoptr (CreaseLandmarks) was = NULL;
  CreasePoint *p = tn->points;
  double ax = p[54].x - p[48].x, ay = p[54].y - p[48].y, len = hypot (ax, ay);
  double nx = -ay / len, ny = ax / len;
  static const double share[3] = { 0.7, 1, 0.7 };

  for (int k = 0; k < 3; k++)
    for (int side = 0; side < 2; side++)
      {
        int i = side == 0 ? 61 + k : 67 - k;

        p[i].x += bend * share[k] * nx;
        p[i].y += bend * share[k] * ny;
      }
  was = crease_landmarks_copy (tn);
  for (int i = 49; i <= 59; i++)
    {
      double best = G_MAXDOUBLE, off = 0;

      if (i == 54)
        continue;
      /* from the inner-lip point of the same lip nearest along the axis */
      for (int j = 60; j <= 67; j++)
        {
          double dx = was->points[i].x - was->points[j].x;
          double dy = was->points[i].y - was->points[j].y;
          gboolean same = i <= 53 ? j <= 64 : (j >= 64 || j == 60);

          if (same && fabs (dx * ny - dy * nx) < best)
            {
              best = fabs (dx * ny - dy * nx);
              off = dx * nx + dy * ny;
            }
        }
      p[i].x -= (1 - keep) * off * nx;
      p[i].y -= (1 - keep) * off * ny;
    }
  return tn;
}

/* 002's smile onto a thin-lipped target with a bent line between its closed lips: the
 * inner lip's height ratio (the bend's, target over source: 1.38) is over three times
 * the mouth's (the lips': 0.41), and eq. 1's motion form, part by part, moved the
 * smile's upper inner lip up three times as far as the outer one, out through the
 * target's thin upper lip (64 0.07 px outside it at a bend of -14, the mesh folded at 60
 * at -10). In the pipeline the unfolding then left the inner corners a fraction of a
 * pixel from the outer lip: needles under 1°, as 002, 061 and 005 onto the London set's
 * 140 (doc/algorithm.md §2 step 8). Every inner-lip point must stay inside the outer lip
 * and the result's mesh whole, with no triangle under 1°. */
static void
test_thin_lip_corner (void)
{
  g_autoptr (CreaseLandmarks) sn = load_face_repaired ("neutral/002.pts", CREASE_REPAIR_SOURCE_NEUTRAL);
  g_autoptr (CreaseLandmarks) se = load_face_repaired ("smiling/002.pts",
                                             CREASE_REPAIR_SOURCE_EXPRESSION);
  g_autoptr (GError) error = NULL;

  for (int bend = -10; bend >= -14; bend -= 4)
    {
      g_autoptr (CreaseLandmarks) tn = thin_lipped_target (0.35, bend);
      g_autoptr (CreaseTopology) topo = crease_topology_build (tn, SIDE, SIDE, &error);
      g_autoptr (CreaseLandmarks) te = NULL;
      g_autoptr (CreaseMesh) mesh = NULL;
      double least, up, down;
      int inverted;

      g_assert_no_error (error);
      te = crease_transfer_motion (sn, se, tn, NULL, &error);
      g_assert_no_error (error);
      for (int i = 60; i <= 67; i++)
        {
          g_assert_true (across_outer_lip (tn, i, &up, &down));
          g_assert_true (across_outer_lip (te, i, &up, &down));
          g_test_message ("bend %d: result %d %.2f / %.2f px inside", bend, i, up, down);
          g_assert_cmpfloat (MIN (up, down), >, 0.0);
        }
      mesh = crease_mesh_place (topo, te, CREASE_MESH_TARGET_GRID, "result", &error);
      g_assert_no_error (error);
      crease_mesh_quality (topo, mesh, &inverted, &least);
      g_test_message ("bend %d: smallest angle %.3f deg", bend, least);
      g_assert_cmpint (inverted, ==, 0);
      g_assert_cmpfloat (least, >=, 1.0);
    }
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/closed-mouth/closed-onto-closed", test_closed_onto_closed);
  g_test_add_func ("/closed-mouth/thin-lip-corner", test_thin_lip_corner);
  return g_test_run ();
}
